/* labels: validation -- sprung tests, test_standard_man.c: the standard man of seed 001 walking
 * and running for 10 s: motion input tracks the profile to round-off, torque input's drift is
 * reported, and seed 001's three findings as they hold in sprung's model. A finding that does not
 * hold is asserted the way it comes out, with the seed's claim beside it in the comment; the
 * study (`sprung study seed001`) prints the full cross analysis and robots/README.md explains.
 * Runs shared by several tests are simulated once. */
#include <stdlib.h>

#include "fixtures.h"
#include "sprung/models/standard_man.h"

#define DEG (M_PI / 180.0)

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
    if (g_cache[i].gait == g && g_cache[i].model == m && g_cache[i].loc == loc && g_cache[i].k == k) return &g_cache[i].r;
  if (g_ncache == 32) fail_msg("cache full");
  Cached* c = &g_cache[g_ncache++];
  *c = (Cached){g, m, loc, k, {0}, 0};
  sprStandardManParams p = spr_standard_man_default();
  p.gait = g;
  p.model = m;
  p.compliance = loc;
  p.stiffness = k;
  char err[512];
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
      double a = power ? c->impact_power[k] : c->impact_torque[k], b = power ? rigid->impact_power[k] : rigid->impact_torque[k];
      s += 100 * (a - b) / b;
    }
  return s / 2;
}

// motion input: the six revolutes follow the profile exactly (the angles are set from it, the
// accelerations met to round-off by the hybrid-dynamics solve), and the ledger closes
static void test_motion_tracks_to_roundoff(void** state) {
  (void)state;
  const sprWalkResult* w = run(SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_KNEE, SPR_SM_KC);
  const sprWalkResult* r = run(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, SPR_SM_KE);
  const sprWalkResult* a[2] = {w, r};
  for (int i = 0; i < 2; i++) {
    printf("  %s: |qdd - prescribed| <= %.3g rad/s^2, |q - profile| <= %.3g rad; ledger residual %.3g J of %.4g J in\n",
           i ? "running, knee Ke" : "walking, knee Kc", a[i]->tracking_error, a[i]->tracking_angle, a[i]->energy.residual,
           a[i]->energy.work_in);
    assert_true(a[i]->tracking_error < 1e-8);
    assert_true(a[i]->tracking_angle == 0);
    assert_true(fabs(a[i]->energy.residual) < 0.01 * a[i]->energy.work_in);
    assert_int_equal(a[i]->steps, i ? 200000 : 100000); // dt 1e-4 s walking, 5e-5 s running
    assert_near(a[i]->t_end, 10.0, 1e-9);
  }
}

// torque input: the motion input's torques replayed open loop. The replay starts on the profile
// (the half-step velocity start keeps the first 50 ms within 1e-3 rad) and then drifts away; the
// run reports the drift and, when the hips drop, falls with a message
static void test_torque_input_drift(void** state) {
  (void)state;
  sprStandardManParams p = spr_standard_man_default();
  p.drive = SPR_SM_TORQUE;
  sprWalkOptions o = spr_walk_options_default();
  o.duration = 0.05;
  sprWalkResult r;
  char err[512];
  assert_int_equal(spr_standard_man_walk(&p, &o, &r, err, sizeof err), SPR_OK);
  printf("  first 50 ms: drift hip %.2g, knee %.2g, ankle %.2g rad\n", r.drift_max[0], r.drift_max[1], r.drift_max[2]);
  for (int k = 0; k < 3; k++) assert_true(r.drift_max[k] < 1e-3);
  o.duration = 10;
  assert_int_equal(spr_standard_man_walk(&p, &o, &r, err, sizeof err), SPR_OK);
  printf("  10 s asked: %s; 5 deg off after %.3f s; drift rms hip %.1f, knee %.1f, ankle %.1f deg\n", r.message, r.t_drift,
         r.drift_rms[0] / DEG, r.drift_rms[1] / DEG, r.drift_rms[2] / DEG);
  assert_true(r.fell);
  assert_contains(r.message, "the robot fell at t = ");
  assert_true(r.t_end < 10);
  assert_true(r.t_drift > 0 && r.t_drift < r.t_end);
  assert_true(r.drift_max[1] > 5 * DEG);
  // the torques replayed are the motion input's: a recording given explicitly gives the same run
  sprStandardManParams pm = spr_standard_man_default();
  sprWalkTorques rec = {0, 0, NULL};
  sprWalkOptions om = spr_walk_options_default();
  om.duration = 1.0;
  om.record = &rec;
  sprWalkResult rm, r2;
  assert_int_equal(spr_standard_man_walk(&pm, &om, &rm, err, sizeof err), SPR_OK);
  assert_int_equal(rec.n, 10000);
  o.replay = &rec;
  assert_int_equal(spr_standard_man_walk(&p, &o, &r2, err, sizeof err), SPR_OK);
  assert_near(r2.t_end, r.t_end, 0);
  assert_near(r2.distance, r.distance, 0);
  spr_walk_torques_free(&rec);
}

// Finding 4.2: "the best location of the compliant element is in the knee joint as it brings
// greater benefits to the other joints by reducing the peaks due to the impact with the ground".
// In sprung's model it holds in walking at Kc (knee compliance lowers the hip and ankle impact
// peaks by about a third, in torque and in power; hip or ankle compliance lowers the other
// joints' torque peaks less and raises their power peaks). It does not hold in running at Kc:
// ankle compliance lowers the hip and knee torque peaks more than knee compliance lowers the hip
// and ankle ones (the same at dt 5e-5 and 2.5e-5 s and at a third and three times the contact
// stiffness; at dt 1e-4 s the bouncing runner's peaks are not converged).
static void test_finding_knee_location(void** state) {
  (void)state;
  for (int g = 0; g < 2; g++) {
    const sprWalkResult* r0 = run((sprGait)g, SPR_SM_MODEL_I, SPR_SM_NONE, SPR_SM_KA);
    double c[2][3] = {{NAN, NAN, NAN}, {NAN, NAN, NAN}};
    for (int pw = 0; pw < 2; pw++)
      for (int loc = 0; loc < 3; loc++) {
        if (g == SPR_GAIT_RUN && loc == SPR_SM_HIP) continue; // not needed for the assertion below
        c[pw][loc] = others(run((sprGait)g, SPR_SM_MODEL_I, (sprSmJoint)loc, SPR_SM_KC), r0, (sprSmJoint)loc, pw);
      }
    printf("  %s, Kc: the other joints' impact peaks change, torque hip %+.1f knee %+.1f ankle %+.1f %%, power hip %+.1f "
           "knee %+.1f ankle %+.1f %%\n",
           g ? "running" : "walking", c[0][0], c[0][1], c[0][2], c[1][0], c[1][1], c[1][2]);
    for (int pw = 0; pw < 2; pw++) {
      assert_true(c[pw][SPR_SM_KNEE] < 0);
      if (g == SPR_GAIT_WALK) {
        assert_true(c[pw][SPR_SM_KNEE] < c[pw][SPR_SM_HIP]);
        assert_true(c[pw][SPR_SM_KNEE] < c[pw][SPR_SM_ANKLE]);
      } else if (pw == 0) {
        // does not hold in running (torque peaks; the power comparison changes with the contact stiffness)
        assert_true(c[pw][SPR_SM_ANKLE] < c[pw][SPR_SM_KNEE]);
      }
    }
  }
}

// Finding 4.3: "the performances of the Model II are inferior respect to the ones of the Model I"
// (walking, Fig. 9: Ka, Kb, Kc). Holds for walking; running with a soft knee (Kd, beyond Fig. 9)
// Model II goes further (the same at dt 2.5e-5 s).
static void test_finding_model_ii(void** state) {
  (void)state;
  const double k[3] = {SPR_SM_KA, SPR_SM_KB, SPR_SM_KC};
  for (int i = 0; i < 3; i++) {
    const sprWalkResult *a = run(SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_KNEE, k[i]),
                        *b = run(SPR_GAIT_WALK, SPR_SM_MODEL_II, SPR_SM_KNEE, k[i]);
    printf("  walking, knee K%c: Model I %.2f m, Model II %.2f m in 10 s\n", 'a' + i, a->distance, b->distance);
    assert_true(b->distance < a->distance);
  }
  const sprWalkResult *a = run(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, SPR_SM_KD),
                      *b = run(SPR_GAIT_RUN, SPR_SM_MODEL_II, SPR_SM_KNEE, SPR_SM_KD);
  printf("  running, knee Kd: Model I %.2f m, Model II %.2f m\n", a->distance, b->distance);
  assert_true(b->distance > a->distance);
}

// Finding 4.4: "a lower stiffness allows the robot to go further": running distance in 10 s rises
// from Kc to Kd (about +54 %) and hardly more to Ke (under 5 %), about 25 m at Ke. Does not hold
// in sprung's model: the distance falls as the knee softens (the same at dt 2.5e-5 s and at a third
// and three times the contact stiffness); at Ke K1 compresses by up to 10 cm and the hips run lower.
// Ke's distance is the seed's 25 m.
static void test_finding_running_knee_stiffness(void** state) {
  (void)state;
  const sprWalkResult *c = run(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, SPR_SM_KC),
                      *d = run(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, SPR_SM_KD),
                      *e = run(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, SPR_SM_KE);
  printf("  running, Model I, knee: Kc %.2f m, Kd %.2f m, Ke %.2f m; K1 compression at Ke %.1f mm, K1 dampers %.0f J\n",
         c->distance, d->distance, e->distance, -1e3 * e->defl_min, e->energy.dissipated_actuator);
  assert_true(d->distance < c->distance);
  assert_true(e->distance < d->distance);
  assert_true(fabs(e->distance - 25.0) < 1.0);
  assert_true(e->defl_min < -0.08);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_motion_tracks_to_roundoff), cmocka_unit_test(test_torque_input_drift),
      cmocka_unit_test(test_finding_knee_location),     cmocka_unit_test(test_finding_model_ii),
      cmocka_unit_test(test_finding_running_knee_stiffness),
  };
  return cmocka_run_group_tests_name("standard_man", tests, NULL, NULL);
}
