/* sprung — engine/passive.c: joint springs, dampers and limits.
 *
 * Limits are stiff one-sided spring-dampers acting only while violated, clamped so they
 * never pull. For the ledger, each element reports its stored energy E and its dissipation
 * D = (power it absorbs) - dE/dt, which is >= 0 whether or not the clamp is active. */
#include "internal.h"

void spr__passive_compute(const sprModel* m, sprData* d, sprRates* r) {
  // the ledger's sums in locals (the same additions in the same order), not through r, which
  // the stores to qfrc_passive may alias
  double E = r->E_joint, D = r->D_joint;
  for (int j = 1; j < m->njoint; j++) {
    if (m->jnt_nv[j] == 0) continue;
    const int a = m->jnt_dadr[j];
    const double q = d->q[m->jnt_qadr[j]], qd = d->qd[a];
    double tau = 0;
    const double k = m->jnt_stiffness[j], c = m->jnt_damping[j];
    if (k != 0 || c != 0) {
      const double e = q - m->jnt_rest[j];
      tau += -k * e - c * qd;
      E += 0.5 * k * e * e;
      D += c * qd * qd;
    }
    if (m->jnt_limited[j]) {
      const double kl = m->jnt_limit_k[j], cl = m->jnt_limit_c[j];
      const double lo = m->jnt_range[2 * j], hi = m->jnt_range[2 * j + 1];
      double v = 0, vd = 0, tl = 0;
      if (q < lo) {
        v = lo - q;
        vd = -qd;
        double f = kl * v + cl * vd;
        tl = f > 0 ? f : 0;
      } else if (q > hi) {
        v = q - hi;
        vd = qd;
        double f = kl * v + cl * vd;
        tl = f > 0 ? -f : 0;
      }
      if (v > 0) {
        tau += tl;
        E += 0.5 * kl * v * v;
        D += -tl * qd - kl * v * vd;
      }
    }
    d->qfrc_passive[a] = tau;
  }
  r->E_joint = E;
  r->D_joint = D;
}
