/* sprung — actuators/stiff.c: a geared DC motor driving a rotary joint rigidly (seed 003's
 * "stiff robot"). With z = N ratio and the motor position psi = q (joint units):
 *   B           = z^2 (J_rotor + J_gear)        reflected inertia, added to M exactly (armature)
 *   tau_m,joint = clamp(z^2 kp (q_set - q) - z^2 kd qd, +-tau_max ratio)   PD in motor space (eq. 2-3)
 *   tau         = tau_m,joint - z^2 b qd + tau_g   torque on the joint
 *   tau_g       gearbox friction on the PD torque (input side), motor.h: -(1 - eta)|tau_m| driving,
 *               -(1/eta_back - 1)|tau_m| backdriven, - tau_c ratio, opposing qd
 *   q_set       = target + hold / (z^2 kp)      so that tau = hold at rest at q = target
 * The rotor's kinetic energy 1/2 B qd^2 is counted by the engine with the armature, so this
 * plugin reports E_kinetic = 0. */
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
  P_COUNT
};
_Static_assert((int)P_COUNT == (int)SPR_MP_COUNT && (int)P_HOLD == (int)SPR_MP_HOLD,
               "the motor rows come first, in SPR_MP_* order");
enum { X_OVER, X_SAT, X_QSET, X_COUNT };

// kp = 0.5 and kd = 2e-3 at the motor shaft give 2178 N m/rad and 8.71 N m s/rad at the joint
// with N = 66: a stiff position hold (damping ratio about 0.75 on the reflected inertia alone)
static const sprParam params[P_COUNT] = {
    SPR_MOTOR_PARAM_ROWS("joint angle the controller holds"),
};

static const char* const extra_names[X_COUNT] = {"over_limit", "saturated", "q_set"};

static sprMotor motor_of(const double* p) { return spr_motor_of_params(p); }

// setpoint in joint units; validate() guarantees kp > 0 when hold != 0
static double setpoint(const double* p, const sprMotor* m) {
  return p[P_HOLD] == 0 ? p[P_TARGET] : p[P_TARGET] + p[P_HOLD] / spr_motor_kp_joint(m);
}

static int validate(const double* p, int njoint, const sprJointInfo* joints, char* err, size_t errsz) {
  if (joints[0].prismatic)
    return act_fail(err, errsz, "acts on rotary joints only ('%s' is prismatic)", joints[0].name);
  return spr_motor_check_params(p, err, errsz);
}

static void armature(const double* p, int njoint, const sprJointInfo* joints, double* out) {
  sprMotor m = motor_of(p);
  out[0] = spr_motor_inertia(&m);
}

static void compute(const sprActuatorCompute* io) {
  const double* p = io->ctx.p;
  sprMotor m = motor_of(p);
  const double q = io->ctx.q[0], qd = io->ctx.qd[0];
  const double qset = setpoint(p, &m);
  const double tm = spr_motor_torque(&m, qset, q, qd); // joint side, saturated
  const double tf = spr_motor_friction(&m, qd) + spr_motor_gear_friction(&m, tm, 1, qd);
  sprActuatorTelemetry* o = io->out;
  o->tau[0] = tm + tf;
  o->tau_motor = tm / m.z_e;
  o->P_motor = tm * qd;
  o->P_dissipated = -tf * qd;
  o->extra[X_SAT] = fabs(tm) >= m.tau_max * m.z_e;
  o->extra[X_QSET] = qset;
}

// The rotor is upstream of the gearbox output: its inertial reaction B qdd is supplied by the
// motor torque before it reaches the output shaft, so the shaft carries the joint torque minus
// B qdd (B qdd is large in an impact even when the PD torque is not).
static void post(const sprActuatorPost* io) {
  sprMotor m = motor_of(io->ctx.p);
  sprActuatorTelemetry* o = io->out;
  o->tau_gearbox = (o->tau[0] - spr_motor_inertia(&m) * io->qdd[0]) / m.z_e;
  o->extra[X_OVER] = fabs(o->tau_gearbox) > io->ctx.p[P_TLIM];
}

const sprActuatorPlugin spr_actuator_stiff = {
    SPR_PLUGIN_TABLE_HEADER,
    .name = "stiff",
    .summary = "geared DC motor, rigid transmission: reflected inertia z^2 J, PD in motor space",
    .njoint = 1,
    .nparam = P_COUNT,
    .params = params,
    .nextra = X_COUNT,
    .extra_names = extra_names,
    .validate = validate,
    .armature = armature,
    .compute = compute,
    .post = post,
};
