/* sprung — actuators/lasat.c: Linear Adjustable Stiffness Artificial Tendon (seed 000 section
 * 2.2, eq. 4-10). Unidirectional compression tendon: two helical springs in series joined by a
 * coupler; a fraction lambda of the coils is active in the soft spring 2, 1 - lambda in the stiff
 * spring 1 (coil stiffness P1 = rho P2, so K_a1 = rho K_s2 / (1 - lambda), K_a2 = K_s2 / lambda).
 *   K_eq = rho K_s2 / (1 + (rho - 1) lambda)                                (eq. 8)
 *   F = K_eq d                                    d <= d_s = Ls (1 + (rho - 1) lambda) / rho
 *   F = K_s2 Ls + K_a1 (d - d_s)                  d >  d_s (spring 2 at its shut length)  (eq. 9)
 * and F = 0 for d <= 0. The deflection d = sign (q - rest) R on a rotary joint (a pulley of
 * radius R), d = sign (q - rest) on a linear one; the joint gets tau = -sign R F (or -sign F).
 * tau_elastic reports the tendon force F in N.
 *
 * lambda is the first-order state s[0] (zero derivative), changed between steps with
 * spr_asat_adjust() (include/sprung/asat.h), refused while loaded. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>

#include "plugin_util.h"
#include "sprung/plugin.h"

enum { P_KS2, P_RHO, P_LAMBDA, P_LS, P_R, P_REST, P_SIGN, P_TOL, P_N };

static const sprParam params[P_N] = {
    {"k_s2", "N/m", NAN, 0, INFINITY, "stiffness K_s2 of spring 2 with all N_s coils active"},
    {"rho", "", NAN, 0, INFINITY, "coil-stiffness ratio P1 / P2 of spring 1 to spring 2"},
    {"lambda", "", NAN, 0, 1, "initial active-coil fraction of spring 2, in (0, 1) (state s[0])"},
    {"Ls", "m", NAN, 0, INFINITY, "shut length scale: spring 2 is shut when F = K_s2 Ls"},
    {"R", "m", 0, 0, INFINITY, "pulley radius mapping a rotary joint angle to deflection (rotary joints)"},
    {"rest", "rad | m", 0, -INFINITY, INFINITY, "joint position of zero deflection"},
    {"sign", "", 1, -1, 1, "+1: increasing q compresses the tendon; -1: decreasing q does"},
    {"adjust_tol", "N", 0, 0, INFINITY, "spr_asat_adjust accepts a change while F <= adjust_tol"},
};

static const char* const extra_names[] = {"deflection", "stiffness", "lambda", "shut"};

static int validate(const double* p, int nj, const sprJointInfo* joints, char* err, size_t errsz) {
  for (int k = 0; k < P_N; k++)
    if (isnan(p[k]) || (isinf(p[k]) && k != P_LS) || p[k] < params[k].min || p[k] > params[k].max)
      return act_fail(err, errsz, "parameter '%s' = %g is not a finite number in [%g, %g]", params[k].name, p[k],
                      params[k].min, params[k].max);
  if (!(p[P_KS2] > 0)) return act_fail(err, errsz, "parameter 'k_s2' must be > 0");
  if (!(p[P_RHO] > 0)) return act_fail(err, errsz, "parameter 'rho' must be > 0");
  if (!(p[P_LAMBDA] > 0 && p[P_LAMBDA] < 1)) return act_fail(err, errsz, "parameter 'lambda' must be in (0, 1)");
  if (!(p[P_LS] > 0)) return act_fail(err, errsz, "parameter 'Ls' must be > 0");
  if (p[P_SIGN] != 1 && p[P_SIGN] != -1) return act_fail(err, errsz, "parameter 'sign' must be +1 or -1");
  if (joints && !joints[0].prismatic && !(p[P_R] > 0))
    return act_fail(err, errsz, "parameter 'R' must be > 0 on the rotary joint '%s'", joints[0].name);
  return 0;
}

static void init(const sprActuatorInit* io) { io->s[0] = io->ctx.p[P_LAMBDA]; }

static void compute(const sprActuatorCompute* io) {
  const double* p = io->ctx.p;
  const double Ks2 = p[P_KS2], rho = p[P_RHO], Ls = p[P_LS];
  const double lam = fmin(fmax(io->s[0], 1e-9), 1 - 1e-9); // a hand-written state is kept inside (0, 1)
  const double arm = io->ctx.joint[0].prismatic ? p[P_SIGN] : p[P_SIGN] * p[P_R];
  const double d = arm * (io->ctx.q[0] - p[P_REST]);
  const double Keq = rho * Ks2 / (1 + (rho - 1) * lam), Ka1 = rho * Ks2 / (1 - lam);
  const double ds = Ls * (1 + (rho - 1) * lam) / rho; // deflection at which spring 2 shuts
  double F = 0, E = 0, kd = 0;
  int shut = 0;
  if (d > 0 && d <= ds) {
    F = Keq * d;
    E = 0.5 * Keq * d * d;
    kd = Keq;
  } else if (d > ds) {
    shut = 1;
    F = Ks2 * Ls + Ka1 * (d - ds);
    E = 0.5 * Keq * ds * ds + Ks2 * Ls * (d - ds) + 0.5 * Ka1 * (d - ds) * (d - ds);
    kd = Ka1;
  }
  io->out->tau[0] = -arm * F;
  io->out->tau_elastic = F;
  io->out->E_elastic = E;
  io->out->extra[0] = d;
  io->out->extra[1] = kd;
  io->out->extra[2] = lam;
  io->out->extra[3] = shut;
  io->sd[0] = 0;
}

const sprActuatorPlugin spr_actuator_lasat = {
    SPR_PLUGIN_TABLE_HEADER,
    .name = "lasat",
    .summary = "linear adjustable-stiffness artificial tendon: series springs, adjustable active coils (seed 000)",
    .njoint = 1,
    .nstate = 1,
    .nparam = P_N,
    .params = params,
    .nextra = 4,
    .extra_names = extra_names,
    .validate = validate,
    .init = init,
    .compute = compute,
};
