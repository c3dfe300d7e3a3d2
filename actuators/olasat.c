/* sprung — actuators/olasat.c: Offset Location Adjustable Stiffness Artificial Tendon (seed 000
 * section 2.3, eq. 11-12). Unidirectional: spring 1 (K_sp1) always engaged, spring 2 (K_sp2 =
 * eta K_sp1) in parallel from deflection d = a on (a: the adjustable offset):
 *   F = K_sp1 d                          0 < d < a
 *   F = K_sp1 a + (K_sp1 + K_sp2)(d - a) d >= a              (eq. 11)
 *   F = 0                                d <= 0
 *   E = K_sp1 d^2 / 2 + K_sp2 max(0, d - a)^2 / 2
 * A pulley of radius R maps the joint angle to the deflection, d = sign R (q - neutral); the
 * neutral position is configurable (seed 000: the foot perpendicular to the stance leg). On a
 * linear joint d = sign (q - neutral). The joint gets tau = -sign R F; tau_elastic reports F (N).
 *
 * The offset a is the first-order state s[0] (zero derivative). Seed 000 adjusts it once per
 * step, during swing, while the foot carries no load: spr_asat_adjust() (include/sprung/asat.h)
 * does that between steps and refuses while F > adjust_tol. A controller that picks the next
 * offset is a model's (seed 000's: include/sprung/robots/olasat_controller.h). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>

#include "plugin_util.h"
#include "sprung/plugin.h"

enum { P_K, P_ETA, P_A, P_AMAX, P_R, P_NEUTRAL, P_SIGN, P_TOL, P_N };

static const sprParam params[P_N] = {
    {"k", "N/m", NAN, 0, INFINITY, "stiffness K_sp1 of spring 1 (always engaged)"},
    {"eta", "", NAN, 0, INFINITY, "stiffness ratio K_sp2 / K_sp1 (seed 000 Fig. 11: 5, Table 2: 4)"},
    {"a", "m", NAN, 0, INFINITY, "initial offset a at which spring 2 engages (state s[0])"},
    {"a_max", "m", INFINITY, 0, INFINITY, "largest offset the adjuster reaches"},
    {"R", "m", 0, 0, INFINITY, "pulley radius mapping a rotary joint angle to deflection (rotary joints)"},
    {"neutral", "rad | m", 0, -INFINITY, INFINITY,
     "joint position of zero deflection (seed 000: foot perpendicular to leg)"},
    {"sign", "", 1, -1, 1, "+1: increasing q deflects the tendon; -1: decreasing q does"},
    {"adjust_tol", "N", 0, 0, INFINITY, "spr_asat_adjust accepts a change while F <= adjust_tol"},
};

static const char* const extra_names[] = {"deflection", "stiffness", "a", "engaged"};

static int validate(const double* p, int nj, const sprJointInfo* joints, char* err, size_t errsz) {
  for (int k = 0; k < P_N; k++)
    if (isnan(p[k]) || (isinf(p[k]) && k != P_AMAX) || p[k] < params[k].min || p[k] > params[k].max)
      return act_fail(err, errsz, "parameter '%s' = %g is not a finite number in [%g, %g]", params[k].name, p[k],
                      params[k].min, params[k].max);
  if (!(p[P_K] > 0)) return act_fail(err, errsz, "parameter 'k' must be > 0");
  if (p[P_A] > p[P_AMAX]) return act_fail(err, errsz, "parameter 'a' = %g m exceeds 'a_max' = %g m", p[P_A], p[P_AMAX]);
  if (p[P_SIGN] != 1 && p[P_SIGN] != -1) return act_fail(err, errsz, "parameter 'sign' must be +1 or -1");
  if (joints && !joints[0].prismatic && !(p[P_R] > 0))
    return act_fail(err, errsz, "parameter 'R' must be > 0 on the rotary joint '%s'", joints[0].name);
  return 0;
}

static void init(const sprActuatorInit* io) { io->s[0] = io->ctx.p[P_A]; }

static void compute(const sprActuatorCompute* io) {
  const double* p = io->ctx.p;
  const double K1 = p[P_K], K2 = p[P_ETA] * p[P_K];
  const double a = fmin(fmax(io->s[0], 0.0), p[P_AMAX]); // a hand-written state outside the travel is clamped
  const double arm = io->ctx.joint[0].prismatic ? p[P_SIGN] : p[P_SIGN] * p[P_R];
  const double d = arm * (io->ctx.q[0] - p[P_NEUTRAL]);
  double F = 0, E = 0, kd = 0;
  int engaged = 0;
  if (d > 0) {
    F = K1 * d;
    E = 0.5 * K1 * d * d;
    kd = K1;
    if (d >= a) {
      engaged = 1;
      F = K1 * a + (K1 + K2) * (d - a); // eq. 11 as written (= K1 d + K2 (d - a))
      E += 0.5 * K2 * (d - a) * (d - a);
      kd = K1 + K2;
    }
  }
  io->out->tau[0] = -arm * F;
  io->out->tau_elastic = F;
  io->out->E_elastic = E;
  io->out->extra[0] = d;
  io->out->extra[1] = kd;
  io->out->extra[2] = a;
  io->out->extra[3] = engaged;
  io->sd[0] = 0;
}

const sprActuatorPlugin spr_actuator_olasat = {
    SPR_PLUGIN_TABLE_HEADER,
    .name = "olasat",
    .summary = "offset-location adjustable-stiffness artificial tendon: parallel springs, adjustable offset (seed 000)",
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
