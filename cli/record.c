/* sprung — cli/record.c: the drop-run recorder shared by `sprung drop` and `sprung study`. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "record.h"
#include "sprung/analysis/plot.h"

// the recorder's columns, for cli_columns_grow / cli_columns_free
#define COLUMNS(r) \
  double** const cols[] = {&r->t,     &r->q[0],  &r->q[1],  &r->q[2],  &r->q_set[0], &r->q_set[1], &r->q_set[2], \
                           &r->tm[0], &r->tm[1], &r->tm[2], &r->tj[0], &r->tj[1],    &r->tj[2],    &r->grf}; \
  const int ncol = (int)(sizeof cols / sizeof cols[0])

static int grow(DropRecord* r) {
  COLUMNS(r);
  return cli_columns_grow(cols, ncol, r->n, &r->cap);
}

int drop_record_hook(const sprModel* m, sprData* d, void* user) {
  DropRecord* r = user;
  if (!r->ready) {
    static const char* const jn[3] = {"hip_l", "knee_l", "ankle_l"};
    for (int g = 0; g < 3; g++) {
      int j = spr_joint_id(m, jn[g]);
      r->dof[g] = j >= 0 ? m->jnt_dadr[j] : -1;
      r->qa[g] = j >= 0 ? m->jnt_qadr[j] : -1;
      r->act[g] = -1;
      for (int a = 0; a < m->nact && r->act[g] < 0; a++)
        if (m->act_joint[SPR_ACT_MAXJOINT * a] == j && !isnan(d->act[a].tau_gearbox)) r->act[g] = a;
      r->target[g] = NAN;
      const int a = r->act[g];
      const int pi = a >= 0 ? spr_plugin_param_index(m->act_plugin[a], "target") : -1;
      if (pi >= 0) r->target[g] = m->act_param[m->act_paramadr[a] + pi];
    }
    r->ready = 1;
    if (r->every < 1) r->every = 10;
  }
  // the energy ledger at every step: its worst residual against the peak mechanical energy
  sprEnergy en;
  spr_energy(m, d, &en);
  r->e_peak = fmax(r->e_peak, fabs(en.kinetic) + fabs(en.elastic) + fabs(en.gravity));
  if (!(fabs(en.residual) <= r->e_worst)) r->e_worst = fabs(en.residual); // NaN sticks
  if (r->k++ % r->every) return 0;
  if (r->trace && spr_trace_write(r->trace, m, d) != SPR_OK) r->failed = 1;
  if (grow(r)) {
    r->failed = 1;
    return 0;
  }
  double F[3];
  spr_ground_reaction(m, d, SPR_NONE, F, NULL);
  int i = r->n++;
  r->t[i] = d->time;
  for (int g = 0; g < 3; g++) {
    r->q[g][i] = r->qa[g] >= 0 ? d->q[r->qa[g]] : NAN;
    r->tm[g][i] = r->act[g] >= 0 ? d->act[r->act[g]].tau_gearbox : NAN;
    r->tj[g][i] = r->dof[g] >= 0 ? d->qfrc_actuator[r->dof[g]] : NAN;
    // the desired joint angle q_d: the motorised actuator's `target` (the angle its controller
    // holds; seed 003 Figs. 5-8 draw it dashed), NAN where the joint has none
    r->q_set[g][i] = r->target[g];
  }
  r->grf[i] = F[2];
  return 0;
}

void drop_record_free(DropRecord* r) {
  COLUMNS(r);
  cli_columns_free(cols, ncol);
  r->n = r->cap = 0;
}
