/* sprung — actuators/rasat.c: Rotary Adjustable Stiffness Artificial Tendon (seed 000 section
 * 2.1, eq. 1-3). Bidirectional: a pair of compression springs on each side of the output link,
 * spring 1 (K1) and spring 2 (K2 = mu K1) offset by l, at an adjustable distance d from the axis.
 * With theta = q - rest and t = tan|theta|, the torque between the links is (eq. 1)
 *   T = K1 d^2 t                              if d t <= l   (spring 1 only)
 *   T = K1 d l + d (K1 + K2)(d t - l)         if d t >  l   (both springs)
 * and acts against the deflection: tau = -sgn(theta) T. The seed's law uses the lever arm d
 * (not d / cos^2 theta); E_elastic is the exact potential of that law at fixed d, so
 * tau = -dE/dq and the ledger closes. Valid for |theta| < 90 deg (NAN beyond: reported as a
 * divergence).
 *
 * The distance d is the first-order state s[0] (zero derivative): a controller changes it
 * between steps with spr_asat_adjust() (include/sprung/asat.h), which refuses while the tendon
 * carries load, as the seed's non-back-drivable ball screw is adjusted unloaded. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>

#include "plugin_util.h"
#include "sprung/plugin.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

enum { P_K1, P_MU, P_L, P_D, P_DMAX, P_REST, P_TOL, P_N };

static const sprParam params[P_N] = {
    {"k1", "N/m", NAN, 0, INFINITY, "stiffness K1 of spring 1 (the soft spring)"},
    {"mu", "", NAN, 0, INFINITY, "stiffness ratio K2 / K1 (e.g. 5 in seed 000 Figs. 2-3)"},
    {"l", "m", NAN, 0, INFINITY, "offset l between spring 1 and spring 2"},
    {"d", "m", NAN, 0, INFINITY, "initial distance d of the springs from the axis (state s[0])"},
    {"d_max", "m", NAN, 0, INFINITY, "largest distance the adjuster reaches"},
    {"rest", "rad", 0, -INFINITY, INFINITY, "joint angle at which input and output links are aligned (T = 0)"},
    {"adjust_tol", "N*m", 0, 0, INFINITY, "spr_asat_adjust accepts a change while |T| <= adjust_tol"},
};

static const char* const extra_names[] = {"theta", "stiffness", "d", "engaged"};

static int validate(const double* p, int nj, const sprJointInfo* joints, char* err, size_t errsz) {
  for (int k = 0; k < P_N; k++)
    if (!isfinite(p[k]) || p[k] < params[k].min || p[k] > params[k].max)
      return act_fail(err, errsz, "parameter '%s' = %g is not a finite number in [%g, %g]", params[k].name, p[k],
                      params[k].min, params[k].max);
  if (joints && joints[0].prismatic)
    return act_fail(err, errsz, "joint '%s' is prismatic; RASAT is rotary", joints[0].name);
  if (!(p[P_K1] > 0)) return act_fail(err, errsz, "parameter 'k1' must be > 0");
  if (!(p[P_DMAX] > 0)) return act_fail(err, errsz, "parameter 'd_max' must be > 0");
  if (p[P_D] > p[P_DMAX]) return act_fail(err, errsz, "parameter 'd' = %g m exceeds 'd_max' = %g m", p[P_D], p[P_DMAX]);
  return 0;
}

static void init(const sprActuatorInit* io) { io->s[0] = io->ctx.p[P_D]; }

static void compute(const sprActuatorCompute* io) {
  const double* p = io->ctx.p;
  const double K1 = p[P_K1], mu = p[P_MU], l = p[P_L];
  const double d = fmin(fmax(io->s[0], 0.0), p[P_DMAX]); // a hand-written state outside the travel is clamped
  double th = io->ctx.q[0] - p[P_REST], a = fabs(th), sg = th < 0 ? -1.0 : 1.0;
  double T, E, kth;
  int engaged = 0;
  if (a >= 0.5 * M_PI) {
    T = E = kth = NAN;
  } else {
    double t = tan(a), sec2 = 1 + t * t, lncos = -0.5 * log1p(t * t);
    if (d * t <= l) {
      T = K1 * d * d * t;
      E = -K1 * d * d * lncos;
      kth = K1 * d * d * sec2;
    } else {
      engaged = 1;
      double le = -0.5 * log1p((l / d) * (l / d)), ae = atan(l / d); // ln cos and angle at engagement
      T = (1 + mu) * K1 * d * d * t - mu * K1 * d * l;
      E = -K1 * d * d * le + (1 + mu) * K1 * d * d * (le - lncos) - mu * K1 * d * l * (a - ae);
      kth = (1 + mu) * K1 * d * d * sec2;
    }
  }
  io->out->tau[0] = -sg * T;
  io->out->tau_elastic = -sg * T;
  io->out->E_elastic = E;
  io->out->extra[0] = th;
  io->out->extra[1] = kth;
  io->out->extra[2] = d;
  io->out->extra[3] = engaged;
  io->sd[0] = 0;
}

const sprActuatorPlugin spr_actuator_rasat = {
    SPR_PLUGIN_TABLE_HEADER,
    .name = "rasat",
    .summary = "rotary adjustable-stiffness artificial tendon: offset spring pairs at adjustable distance d (seed 000)",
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
