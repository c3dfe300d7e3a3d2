/* sprung — actuators/motor.h: the geared DC motor shared by the motorised plugins (stiff, bsea,
 * tendon). Header-only; uses nothing but C.
 *
 * Conventions. The motor shaft angle theta drives a gearbox of ratio N; the gearbox output may
 * drive the joint through a further (elastic-side) transmission of ratio z_e ("ratio"), so the
 * combined transmission is z = N z_e. Positions and torques are given on
 * the joint side unless named otherwise: psi = theta / z is the motor position in joint units.
 *   reflected inertia          B   = z^2 (J_rotor + J_gear)                  [kg m^2]
 *   PD in motor space          tau_m = kp (theta_d - theta) - kd theta_dot
 *   reflected to the joint     z tau_m = z^2 kp (psi_d - psi) - z^2 kd psi_dot
 *   viscous motor friction     z^2 b psi_dot (b at the motor shaft)
 *   gearbox output torque      (joint-side torque) / z_e
 * J_gear is the gearbox inertia referred to the motor shaft, as data sheets give it.
 *
 * Gearbox losses (spr_motor_gear_friction; all lossless by default). The meshes pass a torque T
 * between the motor side (T_in) and the output (T_out). Driving the load (power flows from the
 * motor to the output) T_out = eta T_in; backdriven (the load drives the motor) T_in =
 * eta_back T_out. The difference is a friction torque opposing the output velocity, plus a
 * load-independent Coulomb torque tau_c (no-load friction of motor and gearbox, given at the
 * gearbox output). Both are regularised linearly below the output speed w_s (no stiction: a
 * loaded gearbox at rest creeps instead of locking, and the friction stays a continuous
 * function of the state for the integrators). Power dissipated = -friction x velocity >= 0.
 * The loss acts on the torque the plugin knows passes the meshes: the spring or cable load for
 * bsea and tendon (exact: the rotor is upstream of the meshes), the PD torque for stiff (the
 * rotor's inertial reaction B qdd, unknown before the accelerations, passes loss-free). */
#ifndef SPRUNG_ACTUATORS_MOTOR_H
#define SPRUNG_ACTUATORS_MOTOR_H

#include <math.h>
#include <stddef.h>

#include "plugin_util.h"

// The parameter rows every motorised joint plugin declares first, in this order (stiff, bsea);
// TARGET_DOC says what `target` means for the plugin.
enum {
  SPR_MP_N,
  SPR_MP_JR,
  SPR_MP_JG,
  SPR_MP_RATIO,
  SPR_MP_KP,
  SPR_MP_KD,
  SPR_MP_B,
  SPR_MP_TARGET,
  SPR_MP_HOLD,
  SPR_MP_TMAX,
  SPR_MP_TLIM,
  SPR_MP_ETA,
  SPR_MP_ETAB,
  SPR_MP_TC,
  SPR_MP_WS,
  SPR_MP_COUNT
};
// No default names a particular motor: the gearbox, the rotor and the gains are required
// (NAN), the gearbox inertia defaults to 0 (fold it into J_rotor if the data sheet lumps them)
// and no torque limit is flagged unless tau_limit is given.
#define SPR_MOTOR_PARAM_ROWS(TARGET_DOC) \
  {"N", "", NAN, 0, INFINITY, "gearbox ratio (motor turns per output turn), > 0"}, \
      {"J_rotor", "kg*m^2", NAN, 0, INFINITY, "rotor inertia"}, \
      {"J_gear", "kg*m^2", 0, 0, INFINITY, "gearbox inertia referred to the motor shaft"}, \
      {"ratio", "", 1, 0, INFINITY, "transmission between gearbox output and joint, > 0; z = N ratio"}, \
      {"kp", "N*m/rad", NAN, 0, INFINITY, "PD stiffness on the motor position at the motor shaft (joint side: z^2 kp)"}, \
      {"kd", "N*m*s/rad", NAN, 0, INFINITY, "PD damping on the motor velocity at the motor shaft (joint side: z^2 kd)"}, \
      {"b", "N*m*s/rad", 0, 0, INFINITY, "viscous motor friction at the motor shaft (joint side: z^2 b)"}, \
      {"target", "rad", 0, -INFINITY, INFINITY, TARGET_DOC}, \
      {"hold",    "N*m",    0, \
       -INFINITY, INFINITY, "joint torque delivered at rest at q = target (e.g. gravity compensation)"}, \
      {"tau_max", "N*m", INFINITY, 0, INFINITY, "saturation of the motor torque at the gearbox output (default: none)"}, \
      {"tau_limit", "N*m", INFINITY, 0, INFINITY, "gearbox torque above which over_limit is flagged (default: never)"}, \
      SPR_GEAR_LOSS_ROWS("")

// The gearbox-loss rows (motor.h header comment); tendon.c prefixes their docs with "active: ".
#define SPR_GEAR_LOSS_ROWS(PRE) \
  {"eta", "", 1, 0, 1, PRE "gearbox efficiency driving the load (T_out = eta T_in), in (0, 1]; 1: lossless"}, \
      {"eta_back", "", 1, 0, 1, PRE "gearbox efficiency backdriven (T_in = eta_back T_out), in (0, 1]; 1: lossless"}, \
      {"tau_c", "N*m", 0, 0, INFINITY, PRE "no-load Coulomb friction of motor and gearbox, at the gearbox output"}, { \
    "w_s", "rad/s", 0.1, 0, INFINITY, PRE "gearbox output speed below which the friction is regularised linearly, > 0" \
  }

typedef struct sprMotor {
  double N;             // gear ratio
  double z_e;           // transmission between gearbox output and joint
  double J_rotor;       // kg m^2
  double J_gear;        // kg m^2, referred to the motor shaft
  double kp;            // N m/rad at the motor shaft
  double kd;            // N m s/rad at the motor shaft
  double b;             // N m s/rad, viscous friction at the motor shaft
  double tau_max;       // N m, saturation of the gearbox output torque; INFINITY = off
  double eta, eta_back; // gearbox efficiencies, driving and backdriven (1: lossless)
  double tau_c;         // N m, Coulomb friction at the gearbox output
  double w_s;           // rad/s, regularisation speed at the gearbox output
} sprMotor;

static inline double spr_motor_z(const sprMotor* m) { return m->N * m->z_e; }

static inline double spr_motor_inertia(const sprMotor* m) {
  double z = spr_motor_z(m);
  return z * z * (m->J_rotor + m->J_gear);
}

// the motor of a plugin whose parameters start with SPR_MOTOR_PARAM_ROWS
static inline sprMotor spr_motor_of_params(const double* p) {
  sprMotor m = {p[SPR_MP_N], p[SPR_MP_RATIO], p[SPR_MP_JR],  p[SPR_MP_JG],   p[SPR_MP_KP], p[SPR_MP_KD],
                p[SPR_MP_B], p[SPR_MP_TMAX],  p[SPR_MP_ETA], p[SPR_MP_ETAB], p[SPR_MP_TC], p[SPR_MP_WS]};
  return m;
}

// joint-side stiffness and damping of the position loop: z^2 kp and z^2 kd
static inline double spr_motor_kp_joint(const sprMotor* m) {
  double z = spr_motor_z(m);
  return z * z * m->kp;
}
static inline double spr_motor_kd_joint(const sprMotor* m) {
  double z = spr_motor_z(m);
  return z * z * m->kd;
}

// joint-side torque the motor generates (PD on the motor position, saturated at the gearbox
// output), given the motor position psi, its rate and the setpoint psi_d, all in joint units
static inline double spr_motor_torque(const sprMotor* m, double psi_d, double psi, double psi_dot) {
  double t = spr_motor_kp_joint(m) * (psi_d - psi) - spr_motor_kd_joint(m) * psi_dot;
  double lim = m->tau_max * m->z_e;
  if (t > lim) t = lim;
  if (t < -lim) t = -lim;
  return t;
}

// joint-side viscous friction torque of the motor (opposes psi_dot)
static inline double spr_motor_friction(const sprMotor* m, double psi_dot) {
  double z = spr_motor_z(m);
  return -z * z * m->b * psi_dot;
}

static inline int spr_motor_lossless(const sprMotor* m) { return m->eta == 1 && m->eta_back == 1 && m->tau_c == 0; }

// Joint-side gearbox friction torque (opposes v) for the mesh torque T, joint side, and the
// gearbox output velocity v in joint units (both as the plugin's coordinate sees them). T is the
// output-side torque the meshes deliver to the load (input = 0), or the input-side torque the
// motor puts into them (input = 1); driving = T v > 0. Loss magnitude, joint side:
//   output known:  driving (1/eta - 1)|T|,  backdriven (1 - eta_back)|T|
//   input known:   driving (1 - eta)|T|,    backdriven (1/eta_back - 1)|T|
// plus tau_c z_e, times clamp(v / v_s, -1, 1), v_s = w_s / z_e.
static inline double spr_motor_gear_friction(const sprMotor* m, double T, int input, double v) {
  if (spr_motor_lossless(m)) return 0;
  const int driving = T * v > 0;
  double a = fabs(T);
  double f = input ? (driving ? (1 - m->eta) * a : (1 / m->eta_back - 1) * a)
                   : (driving ? (1 / m->eta - 1) * a : (1 - m->eta_back) * a);
  f += m->tau_c * m->z_e;
  double x = v * m->z_e / m->w_s;
  if (x > 1) x = 1;
  if (x < -1) x = -1;
  return -f * x;
}

// the loss rows: efficiencies in (0, 1], a positive regularisation speed
static inline int spr_motor_check_losses(double eta, double eta_back, double w_s, char* err, size_t errsz) {
  if (!(eta > 0 && eta <= 1)) return act_fail(err, errsz, "eta must be in (0, 1] (got %g)", eta);
  if (!(eta_back > 0 && eta_back <= 1)) return act_fail(err, errsz, "eta_back must be in (0, 1] (got %g)", eta_back);
  if (!(w_s > 0 && isfinite(w_s))) return act_fail(err, errsz, "w_s must be a finite speed > 0 rad/s (got %g)", w_s);
  return 0;
}

// The checks every motorised plugin makes of its motor rows (p indexed by SPR_MP_*): 0, or 1
// with err filled. Plugin-specific rows are checked by the plugin.
static inline int spr_motor_check_params(const double* p, char* err, size_t errsz) {
  if (!(p[SPR_MP_N] > 0)) return act_fail(err, errsz, "N must be > 0 (got %g)", p[SPR_MP_N]);
  if (!(p[SPR_MP_RATIO] > 0)) return act_fail(err, errsz, "ratio must be > 0 (got %g)", p[SPR_MP_RATIO]);
  if (!(p[SPR_MP_TMAX] > 0)) return act_fail(err, errsz, "tau_max must be > 0 N m (got %g)", p[SPR_MP_TMAX]);
  if (spr_motor_check_losses(p[SPR_MP_ETA], p[SPR_MP_ETAB], p[SPR_MP_WS], err, errsz)) return 1;
  if (p[SPR_MP_HOLD] != 0 && !(p[SPR_MP_KP] > 0))
    return act_fail(err, errsz, "hold = %g N m needs kp > 0 (the position loop delivers it)", p[SPR_MP_HOLD]);
  if (fabs(p[SPR_MP_HOLD]) > p[SPR_MP_TMAX] * p[SPR_MP_RATIO])
    return act_fail(err, errsz, "hold = %g N m needs %g N m at the gearbox output, above tau_max = %g N m",
                    p[SPR_MP_HOLD], fabs(p[SPR_MP_HOLD]) / p[SPR_MP_RATIO], p[SPR_MP_TMAX]);
  return 0;
}

#endif
