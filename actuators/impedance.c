/* sprung — actuators/impedance.c: an ideal impedance-controlled motor (seed 002):
 *   tau = -Kp (q - q_d(t)) - Kd (qd - qd_d(t)),   Kp = mass kp, Kd = mass kd
 * The equilibrium q_d(t) comes from, in this order of precedence: the instance's C reference
 * function (io->ctx.ref), its table (pairs t0, q0, t1, q1, ... with strictly increasing times,
 * linear interpolation, qd_d = the segment's slope, held constant outside the table unless
 * periodic = 1), else theta_d + amp sin(2 pi freq t + phase). The controller stiffness stores
 * no energy (seed 002: "there is no actual energy storage element"), so all of tau qd is motor
 * power. A malformed table (odd length, times not increasing) gives a NaN torque where it is
 * read, which the step reports as a divergence naming the joint. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>

#include "sprung/plugin.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

enum { P_KP, P_KD, P_MASS, P_THETA, P_AMP, P_FREQ, P_PHASE, P_PERIODIC, P_COUNT };
enum { X_EQ, X_EQ_RATE, X_COUNT };

static const sprParam params[P_COUNT] = {
    {"kp", "N*m/rad/kg | N*m/rad | N/m", NAN, 0, INFINITY, "stiffness per kg of 'mass' (absolute when mass = 1)"},
    {"kd", "N*m*s/rad/kg | N*m*s/rad | N*s/m", 0, 0, INFINITY, "damping per kg of 'mass' (absolute when mass = 1)"},
    {"mass", "kg", 1, 0, INFINITY, "mass that scales kp and kd (seed 002 gives gains per kg), > 0"},
    {"theta_d", "rad | m", 0, -INFINITY, INFINITY,
     "equilibrium (offset of the sine) when no table or reference is given"},
    {"amp", "rad | m", 0, -INFINITY, INFINITY, "amplitude of the sine equilibrium"},
    {"freq", "Hz", 0, 0, INFINITY, "frequency of the sine equilibrium"},
    {"phase", "rad", 0, -INFINITY, INFINITY, "phase of the sine equilibrium"},
    {"periodic", "", 0, 0, 1, "1: repeat the table with period t_last - t_first; 0: hold its end values"},
};

static const char* const extra_names[X_COUNT] = {"theta_d", "theta_d_dot"};

static int validate(const double* p, int njoint, const sprJointInfo* joints, char* err, size_t errsz) {
  if (!(p[P_MASS] > 0)) {
    snprintf(err, errsz, "mass must be > 0 kg (got %g)", p[P_MASS]);
    return 1;
  }
  if (p[P_PERIODIC] != 0 && p[P_PERIODIC] != 1) {
    snprintf(err, errsz, "periodic must be 0 or 1 (got %g)", p[P_PERIODIC]);
    return 1;
  }
  return 0;
}

// equilibrium from a table of (t, value) pairs
static void from_table(const double* tab, int ntab, int periodic, double t, double* v, double* r) {
  const int n = ntab / 2;
  if (ntab % 2 || n < 1) {
    *v = *r = NAN;
    return;
  }
  const double t0 = tab[0], t1 = tab[2 * (n - 1)];
  if (n == 1) {
    *v = tab[1];
    *r = 0;
    return;
  }
  if (periodic) {
    const double T = t1 - t0;
    if (!(T > 0)) {
      *v = *r = NAN;
      return;
    }
    t = t0 + fmod(t - t0, T);
    if (t < t0) t += T;
  }
  if (t < t0 || t >= t1) {
    *v = tab[t < t0 ? 1 : 2 * n - 1];
    *r = 0;
    return;
  }
  int lo = 0, hi = n - 1; // tab time at lo <= t < tab time at hi
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (tab[2 * mid] <= t)
      lo = mid;
    else
      hi = mid;
  }
  const double ta = tab[2 * lo], tb = tab[2 * hi], va = tab[2 * lo + 1], vb = tab[2 * hi + 1];
  if (!(tb > ta) || !(t >= ta && t < tb)) {
    *v = *r = NAN;
    return;
  }
  *r = (vb - va) / (tb - ta);
  *v = va + *r * (t - ta);
}

static void compute(const sprActuatorCompute* io) {
  const double* p = io->ctx.p;
  double eq = 0, rate = 0;
  if (io->ctx.ref) {
    io->ctx.ref(io->ctx.t, io->ctx.ref_user, &eq, &rate);
  } else if (io->ctx.ntable > 0) {
    from_table(io->ctx.table, io->ctx.ntable, p[P_PERIODIC] != 0, io->ctx.t, &eq, &rate);
  } else {
    const double w = 2 * M_PI * p[P_FREQ];
    eq = p[P_THETA] + p[P_AMP] * sin(w * io->ctx.t + p[P_PHASE]);
    rate = p[P_AMP] * w * cos(w * io->ctx.t + p[P_PHASE]);
  }
  const double Kp = p[P_MASS] * p[P_KP], Kd = p[P_MASS] * p[P_KD];
  const double tau = -Kp * (io->ctx.q[0] - eq) - Kd * (io->ctx.qd[0] - rate);
  sprActuatorTelemetry* o = io->out;
  o->tau[0] = tau;
  o->tau_motor = tau; // an ideal direct-drive motor: no gearbox, tau_gearbox stays NAN
  o->P_motor = tau * io->ctx.qd[0];
  o->extra[X_EQ] = eq;
  o->extra[X_EQ_RATE] = rate;
}

const sprActuatorPlugin spr_actuator_impedance = {
    SPR_PLUGIN_TABLE_HEADER,
    .name = "impedance",
    .summary = "ideal motor with impedance control about an equilibrium trajectory (constant, sine, table, callback)",
    .njoint = 1,
    .nparam = P_COUNT,
    .params = params,
    .nextra = X_COUNT,
    .extra_names = extra_names,
    .validate = validate,
    .compute = compute,
};
