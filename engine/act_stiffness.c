/* sprung — engine/act_stiffness.c: the stiffness an actuator renders at a state (sprung.h),
 * by central differences of its compute() over the joint positions. */
#include <math.h>
#include <string.h>

#include "internal.h"

sprStatus spr_actuator_stiffness(const sprModel* m, sprData* d, int a, double* K) {
  if (!m || !d || !K)
    return SPR__FAIL(d, SPR_ERR_INVALID, "spr_actuator_stiffness: %s is NULL", !m ? "model" : !d ? "data" : "K");
  if (a < 0 || a >= m->nact)
    return SPR__FAIL(d, SPR_ERR_INVALID, "spr_actuator_stiffness: actuator id %d is out of range (model '%s' has %d)",
                      a, m->name, m->nact);
  sprStatus st = spr__ensure(m, d);
  if (st != SPR_OK) return st;
  const sprActuatorPlugin* p = m->act_plugin[a];
  const struct sprModelPriv* mp = m->priv;
  enum { MAXC = 64 };
  if (p->ncoord > MAXC || p->nstate > MAXC)
    return SPR__FAIL(d, SPR_ERR_INVALID, "spr_actuator_stiffness: actuator '%s' has more than %d internal coordinates or states",
                      m->act_name[a], MAXC);
  double q[SPR_ACT_MAXJOINT], qd[SPR_ACT_MAXJOINT], xdd[MAXC], sd[MAXC];
  const struct sprDataPriv* dp = d->priv;
  const int nj = m->act_njoint[a];
  for (int k = 0; k < nj; k++) {
    int j = m->act_joint[SPR_ACT_MAXJOINT * a + k];
    q[k] = d->q[m->jnt_qadr[j]];
    qd[k] = d->qd[m->jnt_dadr[j]];
  }
  sprActuatorCompute io = {
      .ctx = {.plugin = p,
              .t = d->time,
              .njoint = nj,
              .joint = &mp->act_jinfo[SPR_ACT_MAXJOINT * a],
              .q = q,
              .qd = qd,
              .p = m->act_param + m->act_paramadr[a],
              .table = mp->act_table[a],
              .ntable = mp->act_ntable[a],
              .ref = mp->act_ref[a],
              .ref_user = mp->act_ref_user[a],
              .user = p->instance_size ? dp->act_user + dp->act_useradr[a] : NULL},
      .x = d->x + m->act_xadr[a],
      .xd = d->xd + m->act_xadr[a],
      .s = d->s + m->act_sadr[a],
      .xdd = xdd, // scratch: the data's derivatives are not touched
      .sd = sd,
  };
  sprActuatorTelemetry tp, tm;
  const double eps = 1e-6;
  for (int j = 0; j < nj; j++) {
    const double keep = q[j];
    q[j] = keep + eps;
    memset(&tp, 0, sizeof tp);
    io.out = &tp;
    p->compute(&io);
    q[j] = keep - eps;
    memset(&tm, 0, sizeof tm);
    io.out = &tm;
    p->compute(&io);
    q[j] = keep;
    for (int i = 0; i < nj; i++) K[i * nj + j] = -(tp.tau[i] - tm.tau[i]) / (2 * eps);
  }
  return SPR_OK;
}
