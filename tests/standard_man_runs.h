/* sprung tests -- standard_man_runs.h: the standard man's 10 s motion-input runs, simulated once
 * per configuration and shared by the tests of one executable (test_standard_man.c,
 * test_regression_standard_man.c), and the impact-peak comparison both use. */
#ifndef SPRUNG_TEST_STANDARD_MAN_RUNS_H
#define SPRUNG_TEST_STANDARD_MAN_RUNS_H

#include "fixtures.h"
#include "sprung/robots/standard_man.h"

typedef struct {
  sprGait gait;
  sprSmModel model;
  sprSmJoint loc;
  double k;
  sprWalkResult r;
  int done;
} Cached;

static Cached g_cache[32];
static int g_ncache;

// a 10 s motion-input run, simulated once per configuration
static const sprWalkResult* run(sprGait g, sprSmModel m, sprSmJoint loc, double k) {
  if (!isfinite(k)) loc = SPR_SM_NONE;
  for (int i = 0; i < g_ncache; i++)
    if (g_cache[i].gait == g && g_cache[i].model == m && g_cache[i].loc == loc && g_cache[i].k == k)
      return &g_cache[i].r;
  if (g_ncache == 32) fail_msg("cache full");
  Cached* c = &g_cache[g_ncache++];
  *c = (Cached){g, m, loc, k, {0}, 0};
  sprStandardManParams p = spr_standard_man_default();
  p.gait = g;
  p.model = m;
  p.compliance = loc;
  p.stiffness = k;
  char err[SPR_ERROR_SIZE];
  if (spr_standard_man_walk(&p, NULL, &c->r, err, sizeof err) != SPR_OK) fail_msg("%s", err);
  if (c->r.fell) fail_msg("%s", c->r.message);
  return &c->r;
}

// the mean relative change (%) of the impact peaks at the two joints other than loc, against
// the all-rigid run
static double others(const sprWalkResult* c, const sprWalkResult* rigid, sprSmJoint loc, int power) {
  double s = 0;
  for (int k = 0; k < 3; k++)
    if (k != (int)loc) {
      double a = power ? c->impact_power[k] : c->impact_torque[k],
             b = power ? rigid->impact_power[k] : rigid->impact_torque[k];
      s += 100 * (a - b) / b;
    }
  return s / 2;
}

#endif
