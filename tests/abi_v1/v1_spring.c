/* sprung tests — abi_v1/v1_spring.c: a plugin compiled against the frozen ABI 1 header
 * (tests/abi_v1/plugin.h, one sprActuatorIO for every phase, no struct_size), loaded by
 * tests/test_plugin_abi.c through today's loader. It uses every ABI 1 callback:
 *   compute  tau = -k (q - rest) - c qd, the same operations as the built-in "spring"; and a
 *            first-order state s, ds/dt = (q - s) / T (a low-pass of q, no effect on the joint)
 *   init     s = q at the start (from the joint's q0 and the io's q)
 *   post     extra[0] = qdd (the joint acceleration ABI 1 passes only to post), extra[1] = s */
#include <math.h>

#include "plugin.h" /* tests/abi_v1/plugin.h: the old header, not include/sprung/plugin.h */

#ifndef SPRUNG_ABI_V1_PLUGIN_H
#error "v1_spring.c must be compiled against tests/abi_v1/plugin.h"
#endif

enum { P_K, P_C, P_REST, P_T, P_N };

static const sprParam params[P_N] = {
    {"k", "N*m/rad", NAN, 0, INFINITY, "spring stiffness"},
    {"c", "N*m*s/rad", 0, 0, INFINITY, "viscous damping"},
    {"rest", "rad", 0, -INFINITY, INFINITY, "joint position at which the spring is relaxed"},
    {"T", "s", 0.1, 1e-6, INFINITY, "time constant of the low-pass state"},
};
static const char* const extra_names[2] = {"qdd", "lowpass"};

static void init(const sprActuatorIO* io) { io->s_init[0] = io->q[0]; }

static void compute(const sprActuatorIO* io) {
  const double* p = io->p;
  double e = io->q[0] - p[P_REST];
  double fs = -p[P_K] * e;
  io->out->tau[0] = fs - p[P_C] * io->qd[0];
  io->out->tau_elastic = fs;
  io->out->E_elastic = 0.5 * p[P_K] * e * e;
  io->out->P_dissipated = p[P_C] * io->qd[0] * io->qd[0];
  io->sd[0] = (io->q[0] - io->s[0]) / p[P_T];
}

static void post(const sprActuatorIO* io) {
  io->out->extra[0] = io->qdd[0];
  io->out->extra[1] = io->s[0];
}

static const sprActuatorPlugin table = {
    .abi = SPR_PLUGIN_ABI, /* 1: this header's */
    .name = "v1_spring",
    .summary = "test: a spring-damper built against plugin ABI 1",
    .njoint = 1,
    .nstate = 1,
    .nparam = P_N,
    .params = params,
    .nextra = 2,
    .extra_names = extra_names,
    .init = init,
    .compute = compute,
    .post = post,
};

const sprActuatorPlugin* spr_plugin_entry(void);
__attribute__((visibility("default"))) const sprActuatorPlugin* spr_plugin_entry(void) { return &table; }
