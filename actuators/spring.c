/* sprung — actuators/spring.c: a passive spring-damper on one joint, rotary or linear.
 *   tau = -k e - c qd,   e = q - rest
 * This is the compliant element K1 of seed 001 when placed on a prismatic joint. A real
 * element (seed 001's rubber mount: 8 mm at 700 N) has limited travel and may only push:
 *   one_sided = 1   the spring-damper acts only in compression (e < 0) and never pulls: in
 *                   tension the element lifts off and carries nothing
 *   travel          compression to a hard stop at e = -travel (INFINITY: none)
 *   extension       extension to a hard stop at e = +extension (INFINITY: none; 0 with
 *                   one_sided: the element is held at its free length, like a mount in a cup)
 * The stops are stiff one-sided spring-dampers (stop_k, stop_c) acting only while passed and
 * clamped so they never pull, the law of the engine's joint limits. Their defaults keep the
 * element's damping ratio on the same mass: stop_k = 100 k, stop_c = 10 c.
 * Energy: E = the springs' stored energy; P_dissipated = (power absorbed) - dE/dt, >= 0 also
 * while a clamp is active. */
#include <math.h>

#include "plugin_util.h"
#include "sprung/plugin.h"

enum { P_K, P_C, P_REST, P_TRAVEL, P_EXT, P_ONE, P_SK, P_SC, P_N };

static const sprParam params[P_N] = {
    {"k", "N*m/rad | N/m", NAN, 0, INFINITY, "spring stiffness (rotary joint: N m/rad, linear joint: N/m)"},
    {"c", "N*m*s/rad | N*s/m", 0, 0, INFINITY, "viscous damping"},
    {"rest", "rad | m", 0, -INFINITY, INFINITY, "joint position at which the spring is relaxed"},
    {"travel", "rad | m", INFINITY, 0, INFINITY, "compression (q below rest) to the hard stop; inf: no stop"},
    {"extension", "rad | m", INFINITY, 0, INFINITY, "extension (q above rest) to the hard stop; inf: no stop"},
    {"one_sided", "", 0, 0, 1, "1: the spring-damper acts only in compression and never pulls; 0: linear both ways"},
    {"stop_k", "N*m/rad | N/m", 0, 0, INFINITY, "hard-stop stiffness; 0: 100 k"},
    {"stop_c", "N*m*s/rad | N*s/m", 0, 0, INFINITY, "hard-stop damping (acts only while the stop is passed); 0: 10 c"},
};

static int validate(const double* p, int njoint, const sprJointInfo* joints, char* err, size_t errsz) {
  (void)njoint;
  (void)joints;
  if (p[P_ONE] != 0 && p[P_ONE] != 1) return act_fail(err, errsz, "one_sided must be 0 or 1 (got %g)", p[P_ONE]);
  if ((isfinite(p[P_TRAVEL]) || isfinite(p[P_EXT])) && !(p[P_SK] > 0) && !(p[P_K] > 0))
    return act_fail(err, errsz, "a finite travel or extension needs stop_k > 0 (or k > 0 for the default 100 k)");
  return 0;
}

// a stop passed by v >= 0 (its rate vd): the push, >= 0, and its share of E and D
static double stop(double kl, double cl, double v, double vd, double qd_sign_qd, double* E, double* D) {
  double f = kl * v + cl * vd;
  f = f > 0 ? f : 0;
  *E += 0.5 * kl * v * v;
  *D += f * qd_sign_qd - kl * v * vd; // power absorbed minus the rate of stored energy
  return f;
}

static void compute(const sprActuatorCompute* io) {
  const double* p = io->ctx.p;
  const double q = io->ctx.q[0], qd = io->ctx.qd[0], e = q - p[P_REST];
  double tau = 0, fs = 0, E = 0, D = 0;
  if (!p[P_ONE]) {
    fs = -p[P_K] * e;
    tau = fs - p[P_C] * qd;
    E = 0.5 * p[P_K] * e * e;
    D = p[P_C] * qd * qd;
  } else if (e < 0) {
    // compression only: a push (+) that never turns into a pull
    double f = -p[P_K] * e - p[P_C] * qd;
    tau = f > 0 ? f : 0;
    fs = -p[P_K] * e;
    E = 0.5 * p[P_K] * e * e;
    D = -tau * qd - p[P_K] * e * qd;
  }
  const double sk = p[P_SK] > 0 ? p[P_SK] : 100 * p[P_K], sc = p[P_SC] > 0 ? p[P_SC] : 10 * p[P_C];
  if (e < -p[P_TRAVEL]) { // compressed past the stop: it pushes +
    const double v = -p[P_TRAVEL] - e;
    const double f = stop(sk, sc, v, -qd, -qd, &E, &D);
    tau += f;
    fs += sk * v;
  } else if (e > p[P_EXT]) { // extended past the stop: it pushes -
    const double v = e - p[P_EXT];
    const double f = stop(sk, sc, v, qd, qd, &E, &D);
    tau -= f;
    fs -= sk * v;
  }
  io->out->tau[0] = tau;
  io->out->tau_elastic = fs;
  io->out->E_elastic = E;
  io->out->P_dissipated = D;
}

const sprActuatorPlugin spr_actuator_spring = {
    SPR_PLUGIN_TABLE_HEADER,
    .name = "spring",
    .summary =
        "passive spring-damper with rest position on a rotary or linear joint; optional travel stops, "
        "compression only",
    .njoint = 1,
    .nparam = P_N,
    .params = params,
    .validate = validate,
    .compute = compute,
};
