/* sprung — contact/contact_switch.c: the stick-slip law's switching functions, for integrators
 * that locate its transitions as events (engine/integrate_sundials.c).
 *
 * contact.c changes an element's mode when an evaluation is asked to apply transitions; the
 * conditions it tests are, per mode,
 *   STICK: breaks away when |f_t| > mu_s F_n            g = mu_s F_n - |f_t|
 *   SLIP:  sticks again when |v_t| < v_trans and the     g = max(|v_t| - v_trans, d_t |v_t| - mu_s F_n)
 *          new stiction (anchor here, force d_t v_t)
 *          holds: d_t |v_t| <= mu_s F_n
 * The second condition of SLIP is the limit of the fixed-step rule for a vanishing step: there a
 * slipping element re-anchors one step after it broke away and breaks again at once if the new
 * stiction cannot hold, so it slips only while it could not stick. g changes sign exactly where
 * a transition is due; it is +1 for elements that are apart (their onset is the penetration's
 * root) and for laws without modes, -1 for an element in penetration that has no mode yet. Needs an evaluation at the current state. */
#include <math.h>

#include "contact_priv.h"
#include "mathx.h"

double spr__contact_switch(const sprModel* m, const sprData* d, int c) {
  const sprContactParams* p = &m->con_params[c];
  const int mode = d->con_mode[c];
  if (p->friction != SPR_FRICTION_STICK_SLIP) return 1.0;
  // an element in penetration without a mode: its onset is due. The rootfinder locates the
  // penetration's zero from either side; located on the near side (depth exactly 0) the onset
  // finds the element apart and leaves it without a mode, and this jump makes the rootfinder
  // stop again just past the zero (else the element would slide on the frozen mode's sign law)
  if (mode == SPR_CONTACT_NONE) return d->con_depth[c] > 0 ? -1.0 : 1.0;
  const double* n = m->ground.normal;
  const double fn = d->con_fn[c];
  const double* F = d->con_force + 3 * c;
  double ft[3];
  for (int k = 0; k < 3; k++) ft[k] = F[k] - fn * n[k];
  if (mode == SPR_CONTACT_STICK) return p->mu_s * fn - v3_norm(ft);
  // tangential velocity of the body's material point at the contact, as contact.c computes it
  double centre[3], pc[3], arm[3], v[3], t[3];
  spr__contact_point(m, d, c, centre, pc, arm, v);
  const double vn = v3_dot(v, n);
  for (int k = 0; k < 3; k++) t[k] = v[k] - vn * n[k];
  const double vts = v3_norm(t);
  return fmax(vts - p->v_trans, p->d_t * vts - p->mu_s * fn);
}
