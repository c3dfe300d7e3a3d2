/* sprung — actuators/spring.c: a passive spring-damper on one joint, rotary or linear.
 *   tau = -k (q - rest) - c qd
 * This is the compliant element K1 of seed 001 when placed on a prismatic joint. */
#include <math.h>

#include "sprung/plugin.h"

enum { P_K, P_C, P_REST, P_N };

static const sprParam params[P_N] = {
    {"k", "N*m/rad | N/m", NAN, 0, INFINITY, "spring stiffness (rotary joint: N m/rad, linear joint: N/m)"},
    {"c", "N*m*s/rad | N*s/m", 0, 0, INFINITY, "viscous damping"},
    {"rest", "rad | m", 0, -INFINITY, INFINITY, "joint position at which the spring is relaxed"},
};

static void compute(const sprActuatorCompute* io) {
  const double* p = io->ctx.p;
  double e = io->ctx.q[0] - p[P_REST];
  double fs = -p[P_K] * e;
  io->out->tau[0] = fs - p[P_C] * io->ctx.qd[0];
  io->out->tau_elastic = fs;
  io->out->E_elastic = 0.5 * p[P_K] * e * e;
  io->out->P_dissipated = p[P_C] * io->ctx.qd[0] * io->ctx.qd[0];
}

const sprActuatorPlugin spr_actuator_spring = {
    SPR_PLUGIN_TABLE_HEADER,
    .name = "spring",
    .summary = "passive spring-damper with rest position on a rotary or linear joint",
    .njoint = 1,
    .nparam = P_N,
    .params = params,
    .compute = compute,
};
