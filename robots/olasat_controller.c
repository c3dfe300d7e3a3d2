/* sprung — robots/olasat_controller.c: seed 000's OLASAT stiffness-adjustment controller
 * (include/sprung/robots/olasat_controller.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sprung/robots/olasat_controller.h"

static void msg(char* err, size_t n, const char* text) {
  if (err && n) snprintf(err, n, "%s", text);
}

sprStatus spr_olasat_offset(const sprOlasatInput* in, sprOlasatOutput* out, char* err, size_t errsz) {
  char buf[256];
  if (!in || !out) {
    msg(err, errsz, "input and output must not be NULL");
    return SPR_ERR_INVALID;
  }
  const struct {
    const char* name;
    double v;
  } pos[] = {{"m2", in->m2}, {"l2", in->l2}, {"g", in->g}, {"K_sp2", in->K_sp2}, {"R", in->R}};
  for (size_t i = 0; i < sizeof pos / sizeof pos[0]; i++)
    if (!(pos[i].v > 0) || !isfinite(pos[i].v)) {
      snprintf(buf, sizeof buf, "OLASAT controller: %s = %g must be a positive number", pos[i].name, pos[i].v);
      msg(err, errsz, buf);
      return SPR_ERR_INVALID;
    }
  const double fin[] = {in->theta2_dot_md, in->phi0, in->theta1_hs, in->K_t, in->dL_col, in->dL_dss};
  for (size_t i = 0; i < sizeof fin / sizeof fin[0]; i++)
    if (!isfinite(fin[i])) {
      msg(err, errsz, "OLASAT controller: an input is not a finite number");
      return SPR_ERR_INVALID;
    }
  memset(out, 0, sizeof *out);
  // adaptive gain of seed 000 section 6.2, K_adjust = 3 l2 MD theta2_dot (taken by magnitude: the
  // leg rotates with theta2_dot < 0 in the seed's frame, and the gain must be positive)
  double K = isnan(in->K_adjust) ? 3.0 * in->l2 * fabs(in->theta2_dot_md) : in->K_adjust;
  if (!(K >= 0) || !isfinite(K)) {
    msg(err, errsz, "OLASAT controller: K_adjust must be >= 0");
    return SPR_ERR_INVALID;
  }
  // eq. 27 (the closed form printed after it divides once more by l2; eq. 27 itself is used)
  double wen2 = in->theta2_dot_md * in->theta2_dot_md + 2.0 * in->g / in->l2 * (1.0 - cos(in->phi0));
  double wen = sqrt(wen2);
  double v = in->l2 * wen * sin(in->phi0); // vertical COM speed at the end of step n
  double rad = in->m2 * v * v - in->K_t * (in->dL_col * in->dL_col - in->dL_dss * in->dL_dss);
  if (rad < 0) {
    snprintf(buf, sizeof buf,
             "OLASAT controller: eq. 28 radicand %g J < 0: the trailing leg (K_t = %g N/m) stores more than the "
             "body's vertical kinetic energy; limit K_t",
             rad, in->K_t);
    msg(err, errsz, buf);
    return SPR_ERR_INVALID;
  }
  out->K_adjust = K;
  out->theta2_dot_en = wen;
  out->dvartheta = sqrt(K / (in->R * in->R * in->K_sp2)) * sqrt(rad); // eq. 28
  out->a_over_R = in->theta1_hs - out->dvartheta;                     // eq. 29
  out->clamped = out->a_over_R < 0;
  out->a = out->clamped ? 0.0 : in->R * out->a_over_R;
  return SPR_OK;
}
