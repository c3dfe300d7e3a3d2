/* sprung — actuators/bsea.c: bidirectional series elastic actuator (seed 003's b-SEA robot).
 * The geared motor is an internal coordinate psi (motor position in joint units, psi = theta/z,
 * z = N ratio) coupled to the joint q by a torsional spring k and damper c, both given on the
 * joint side (Spong's elastic joint; docs/biobiped1.md section 4):
 *   tau_s  = k (psi - q) + (c + lambda |psi - q|) (psid - qd)   torque on the joint (lambda: damping
 *            proportional to the deflection, the form of seed 003's contact law; default 0)
 *   tau_m  = clamp(z^2 kp (psi_set - psi) - z^2 kd psid, +-tau_max ratio)   PD in motor space
 *   B psidd = tau_m - tau_s - z^2 b psid + tau_g,   B = z^2 (J_rotor + J_gear)
 *   tau_g   gearbox friction on the spring load (output side), motor.h: -(1/eta - 1)|tau_s| driving,
 *           -(1 - eta_back)|tau_s| backdriven, - tau_c ratio, opposing psid
 *   psi_set = target + hold/k + hold/(z^2 kp)              tau_s = hold at rest at q = target
 * The spring attaches to the gearbox output, so the output shaft carries tau_s / ratio exactly.
 * The motor's kinetic energy is the plugin's own (E_kinetic); there is no armature. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>

#include "motor.h"
#include "plugin_util.h"
#include "sprung/plugin.h"

// the motor rows first (motor.h), in SPR_MP_* order
enum {
  P_N,
  P_JR,
  P_JG,
  P_RATIO,
  P_KP,
  P_KD,
  P_B,
  P_TARGET,
  P_HOLD,
  P_TMAX,
  P_TLIM,
  P_ETA,
  P_ETAB,
  P_TC,
  P_WS,
  P_K,
  P_C,
  P_LAMBDA,
  P_COUNT
};
_Static_assert((int)P_K == (int)SPR_MP_COUNT && (int)P_HOLD == (int)SPR_MP_HOLD,
               "the motor rows come first, in SPR_MP_* order");
enum { X_PSI, X_PSID, X_OVER, X_SAT, X_COUNT };

static const sprParam params[P_COUNT] = {
    SPR_MOTOR_PARAM_ROWS("joint angle at which the actuator delivers hold at rest"),
    {"k", "N*m/rad", NAN, 0, INFINITY, "series spring stiffness, joint side, > 0"},
    {"c", "N*m*s/rad", 0, 0, INFINITY, "damper parallel to the spring, joint side"},
    {"lambda", "N*m*s/rad^2", 0, 0, INFINITY,
     "damping proportional to the deflection: (c + lambda |psi - q|) d/dt(psi - q)"},
};

static const char* const extra_names[X_COUNT] = {"motor_pos", "motor_vel", "over_limit", "saturated"};

static sprMotor motor_of(const double* p) { return spr_motor_of_params(p); }

// motor setpoint in joint units; validate() guarantees kp > 0 when hold != 0
static double setpoint(const double* p, const sprMotor* m) {
  if (p[P_HOLD] == 0) return p[P_TARGET];
  return p[P_TARGET] + p[P_HOLD] / p[P_K] + p[P_HOLD] / spr_motor_kp_joint(m);
}

static int validate(const double* p, int njoint, const sprJointInfo* joints, char* err, size_t errsz) {
  if (joints[0].prismatic)
    return act_fail(err, errsz, "acts on rotary joints only ('%s' is prismatic)", joints[0].name);
  if (spr_motor_check_params(p, err, errsz)) return 1;
  if (!(p[P_JR] + p[P_JG] > 0))
    return act_fail(
        err, errsz,
        "J_rotor + J_gear must be > 0: the motor is a dynamic coordinate (use 'spring' for a massless one)");
  if (!(p[P_K] > 0)) return act_fail(err, errsz, "k must be > 0 N m/rad (got %g)", p[P_K]);
  return 0;
}

// The motor starts at rest where its own forces balance for the initial joint angle q0:
// z^2 kp (psi_set - psi0) = k (psi0 - q0). At q0 = target this is psi0 = target + hold/k.
static void init(const sprActuatorInit* io) {
  const double* p = io->ctx.p;
  sprMotor m = motor_of(p);
  const double kpj = spr_motor_kp_joint(&m), q0 = io->ctx.joint[0].q0;
  io->x[0] = (kpj * setpoint(p, &m) + p[P_K] * q0) / (kpj + p[P_K]);
  io->xd[0] = 0;
}

static void compute(const sprActuatorCompute* io) {
  const double* p = io->ctx.p;
  sprMotor m = motor_of(p);
  const double q = io->ctx.q[0], qd = io->ctx.qd[0], psi = io->x[0], psid = io->xd[0];
  const double k = p[P_K], B = spr_motor_inertia(&m);
  const double e = psi - q, ed = psid - qd;
  const double c = p[P_C] + p[P_LAMBDA] * fabs(e); // lambda = 0: c exactly
  const double ts = k * e + c * ed;
  const double tm = spr_motor_torque(&m, setpoint(p, &m), psi, psid); // joint side, saturated
  const double tf = spr_motor_friction(&m, psid) + spr_motor_gear_friction(&m, ts, 0, psid);
  io->xdd[0] = (tm - ts + tf) / B;
  sprActuatorTelemetry* o = io->out;
  o->tau[0] = ts;
  o->tau_elastic = ts;
  o->tau_gearbox = ts / m.z_e;
  o->tau_motor = tm / m.z_e;
  o->E_elastic = 0.5 * k * e * e;
  o->E_kinetic = 0.5 * B * psid * psid;
  o->P_motor = tm * psid;
  o->P_dissipated = c * ed * ed - tf * psid;
  o->extra[X_PSI] = psi;
  o->extra[X_PSID] = psid;
  o->extra[X_OVER] = fabs(o->tau_gearbox) > p[P_TLIM];
  o->extra[X_SAT] = fabs(tm) >= m.tau_max * m.z_e;
}

const sprActuatorPlugin spr_actuator_bsea = {
    SPR_PLUGIN_TABLE_HEADER,
    .name = "bsea",
    .summary = "bidirectional series elastic actuator: geared motor (internal coordinate) + torsion spring k",
    .njoint = 1,
    .ncoord = 1,
    .nparam = P_COUNT,
    .params = params,
    .nextra = X_COUNT,
    .extra_names = extra_names,
    .validate = validate,
    .init = init,
    .compute = compute,
};
