/** @file
 * sprung — robots/walkers.h: the walking models of seed 000 (the OLASAT stance-phase biped, sec. 3-6)
 * and seed 002 (the impedance-controlled inverted pendulum and the rocker-foot walker), built
 * with the public API (spec, plugins, events.h, gait.h). Modelling choices and how each number
 * is obtained: docs/guide/robots.md.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_WALKERS_H
#define SPRUNG_WALKERS_H

#include "../analysis/gait.h"
#include "../model.h"

// ================================================================ seed 000: OLASAT stance phase

/// The 2-DOF model of seed 000 Fig. 13: a rigid foot (point mass m1 = beta m2 at d1 = zeta l2
/// from the heel, ankle at l1 = psi l2 from the heel on the sole line), a stance leg with the
/// body point mass m2 at l2, an OLASAT across the ankle through a pulley of radius R (neutral
/// with the foot perpendicular to the leg). Angles theta1 (foot), theta2 (leg) from the
/// horizontal, as the seed. Fill with spr_olasat_biped_default() (Table 2, sec. 6.1).
typedef struct sprOlasatBipedParams {
  ///@{
  double m2, l2, g; ///< kg, m, m/s^2 (1, 1, 9.81)
  ///@}
  ///@{
  double beta, psi, zeta; ///< m1/m2, l1/l2, d1/l2 (Table 2: 0.02, 0.05, 0.07)
  ///@}
  ///@{
  double varsigma, eta; ///< K1 R^2 / (m2 l2 g), K2 / K1 (0.5, 4)
  ///@}
  double nu;          ///< K_t l2 / (m2 g), trailing-leg spring: 0 in every published run (others are refused)
  double R;           ///< pulley radius, m (0.02, assumed: only K1 R^2 enters)
  double a_over_R;    ///< rad, OLASAT offset (6 deg, sec. 6.1); INFINITY: spring 1 alone ("single spring")
  double foot_length; ///< heel to toe, m (0.15, assumed: where the sole touches, no dynamics)
  ///@{
  double theta1_hs, theta2_hs; ///< rad, before heel strike (15 deg, 105 deg)
  ///@}
  ///@{
  double V0, phi0; ///< m/s and rad: the biped moves at V0 along -phi0 before heel strike (1.5, 11.7 deg)
  ///@}
  double transition_loss; ///< fraction in [0, 1) of the biped's kinetic energy lost in each step-to-step
                          ///< transition of spr_olasat_biped_walk, which the seed does not publish: the next
                          ///< stance starts at sqrt(1 - f) x the body's final velocity (0, the default: lossless)
  double point_inertia;   ///< kg m^2 given to the two point masses (a body needs one; 1e-9)
  double dt;              ///< s, RK4 step (1e-4)
  double t_max;           ///< s, longest stance (3)
  sprBackendType backend; ///< dynamics backend (SPR_BACKEND_BULLET; SPR_BACKEND_NATIVE: see sprOptions)
} sprOlasatBipedParams;

/// The default parameters (the values in parentheses above).
SPR_API sprOlasatBipedParams spr_olasat_biped_default(void);

/// Phases of a stance (seed 000 Fig. 14).
typedef enum sprOlasatPhase { SPR_OLASAT_COLLISION = 0, SPR_OLASAT_REBOUND = 1, SPR_OLASAT_PRELOAD = 2 } sprOlasatPhase;

/// One sample of a stance, passed to the hook after every step and at every event.
typedef struct sprOlasatSample {
  double t; ///< s since heel strike
  ///@{
  double theta1, theta2; ///< rad
  ///@}
  ///@{
  double theta1_dot, theta2_dot; ///< rad/s
  ///@}
  ///@{
  double xb, zb; ///< body COM position relative to the heel, m
  ///@}
  ///@{
  double vbx, vbz, vb; ///< body COM velocity and its magnitude, m/s
  ///@}
  double kappa;      ///< kinetic energy / (m2 g l2)
  double tau;        ///< OLASAT ankle torque / (m2 g l2)
  double deflection; ///< pulley angle theta2 - theta1 - 90 deg, rad
  int engaged;       ///< spring 2 engaged
  int phase;         ///< sprOlasatPhase
} sprOlasatSample;

/// Called with every sample of a stance (may be NULL where accepted).
typedef void (*sprOlasatHook)(const sprOlasatSample* s, void* user);

/// The outcome of one stance, heel strike to the end of the preload phase (theta2 = 90 deg - phi0).
typedef struct sprOlasatStep {
  int sustained;     ///< 1 if the leg passed midstance and reached the end angle
  double a_over_R;   ///< rad, the offset used
  double v_start[2]; ///< m/s, (x, z) velocity of the biped before heel strike
  ///@{
  double ke_hs_before, ke_hs_after; ///< J, across heel strike
  ///@}
  ///@{
  double ke_ftd_before, ke_ftd_after; ///< J, across foot-touch-down
  ///@}
  double ke_end; ///< J, at the end of the step
  ///@{
  double v_ftd_before, v_ftd_after; ///< m/s, |v| of the body COM across foot-touch-down
  ///@}
  double theta1_dot_ftd; ///< rad/s, foot angular velocity before foot-touch-down
  double theta2_ftd;     ///< rad, leg angle at foot-touch-down
  double theta2_dot_md;  ///< rad/s, leg angular velocity at midstance (MD theta2_dot; < 0: forward)
  ///@{
  double t_ftd, t_md, t_end; ///< s after heel strike
  ///@}
  ///@{
  double t_A, t_D, t_E; ///< s: spring 2 engages (A), disengages (D), the tendon unloads (E); NAN if not
  ///@}
  double tau_peak; ///< peak ankle torque / (m2 g l2)
  double v_end[2]; ///< m/s, body COM velocity at the end
  ///@{
  double heel_fz_min, toe_fz_min; ///< N, least normal force of the heel and toe pins (< 0: the ground would pull)
  ///@}
  double drift;  ///< m, largest constraint drift
  double ledger; ///< J, change of the energy-ledger residual over the stance (integration error)
} sprOlasatStep;

/// Simulate one stance from the heel-strike configuration with the whole biped moving at
/// v_start (x, z) and the OLASAT offset a_over_R (INFINITY: spring 1 alone). hook may be NULL.
SPR_API sprStatus spr_olasat_biped_step(const sprOlasatBipedParams* p, const double v_start[2], double a_over_R,
                                        sprOlasatHook hook, void* user, sprOlasatStep* out, char* err, size_t errsz);

/// The three five-step cases of seed 000 sec. 6.2.
typedef enum sprOlasatCase {
  SPR_OLASAT_SINGLE_SPRING = 0, ///< spring 1 alone
  SPR_OLASAT_FIXED = 1,         ///< OLASAT with a/R = p->a_over_R in every step
  SPR_OLASAT_CONTROLLED =
      2, ///< a/R = p->a_over_R in step 1, then spr_olasat_offset (eq. 26-29, K_adjust = 3 l2 |MD theta2_dot|)
} sprOlasatCase;

/// Steps a sprOlasatWalk holds.
#define SPR_OLASAT_MAXSTEPS 10

/// Consecutive steps. Reset between steps (sprung's choice, docs/guide/robots.md): the next stance
/// starts from the heel-strike configuration with the whole biped (foot included) moving at the
/// body's velocity at the end of the previous stance, scaled by sqrt(1 - transition_loss).
typedef struct sprOlasatWalk {
  int nsteps;                              ///< steps completed
  sprOlasatStep step[SPR_OLASAT_MAXSTEPS]; ///< (nsteps) each step's metrics
  double ke0;                              ///< J, before the first heel strike
  double dkappa[SPR_OLASAT_MAXSTEPS];      ///< (ke0 - ke_end of step n) / (m2 g l2)
  double mean_ftd_loss;                    ///< mean fraction of the kinetic energy lost at foot-touch-down
  double mean_hs_loss;                     ///< mean fraction lost at heel strike
  double mean_step_loss;                   ///< mean of 1 - ke_end / ke (before heel strike) over the steps
  double mean_speed_loss;                  ///< mean of 1 - |v_end| / |v_start| of the body COM over the steps
  double transition_ke;                    ///< J removed by the step-to-step transition losses, summed over the steps
  double reset_ke;                         ///< J per step the reset adds (the foot is given the body's velocity), mean
  double reset_pe; ///< J per step the reset adds as gravitational energy (configuration change), mean
} sprOlasatWalk;

/// Walk nsteps (1..SPR_OLASAT_MAXSTEPS) consecutive stances of case c; hook sees every sample.
SPR_API sprStatus spr_olasat_biped_walk(const sprOlasatBipedParams* p, sprOlasatCase c, int nsteps, sprOlasatHook hook,
                                        void* user, sprOlasatWalk* out, char* err, size_t errsz);

// ================================================================ seed 002: impedance pendulum

/// The inverted pendulum of seed 002 sec. II: a point mass on a massless rod hinged at the base,
/// with an ideal impedance-controlled motor (plugin "impedance") about an equilibrium
/// trajectory theta_d(t). Angles from the vertical.
typedef struct sprPendulumParams {
  ///@{
  double mass, length, g; ///< kg, m, m/s^2 (80, 1, 9.81)
  ///@}
  ///@{
  double kp, kd; ///< N m/rad/kg, N m s/rad/kg (10, 0: seed 002 eq. 1 has no damping)
  ///@}
  ///@{
  double theta0, omega0; ///< rad, rad/s (0.09, 0)
  ///@}
  ///@{
  double duration, dt; ///< s (0.5, 1e-4)
  ///@}
  double theta_const; ///< rad, case 1 (0.17)
  ///@{
  double amp, freq; ///< rad, Hz, case 3 (0.35, 0.5)
  ///@}
  sprBackendType backend; ///< dynamics backend of spr_pendulum_run (SPR_BACKEND_BULLET; see sprOptions)
} sprPendulumParams;

/// The default parameters (the values in parentheses above).
SPR_API sprPendulumParams spr_pendulum_default(void);

/// Equilibrium trajectories of seed 002: 1 constant, 2 the passive (purely gravitational)
/// trajectory from (theta0, omega0), 3 a sine.
typedef enum sprPendulumCase {
  SPR_PENDULUM_CONSTANT = 1,
  SPR_PENDULUM_PASSIVE = 2,
  SPR_PENDULUM_SINE = 3
} sprPendulumCase;

/// A run, sampled at every step (n samples, allocated; free with spr_pendulum_free).
typedef struct sprPendulumRun {
  int n;            ///< samples
  double* t;        ///< s
  double* theta;    ///< rad
  double* theta_d;  ///< rad, equilibrium
  double* tau;      ///< N m, motor torque on the pendulum
  double* kq;       ///< N m/rad/kg, quasi-stiffness -d tau/d theta / mass (NAN where theta does not move)
  double stiffness; ///< N m/rad/kg, the stiffness the motor renders (spr_actuator_stiffness / mass)
  ///@{
  double kq_min, kq_max; ///< over the defined values
  ///@}
  double tau_max_abs; ///< N m
} sprPendulumRun;

/// Run the pendulum with equilibrium trajectory c; free out with spr_pendulum_free.
SPR_API sprStatus spr_pendulum_run(const sprPendulumParams* p, sprPendulumCase c, sprPendulumRun* out, char* err,
                                   size_t errsz);
/// Free a run's arrays. NULL is allowed.
SPR_API void spr_pendulum_free(sprPendulumRun* r);

/// The two sign readings of seed 002 eq. 1, printed as I theta_dd = k_a (theta - theta_d(t)) - W L sin(theta).
typedef enum sprEq1Reading {
  /// I theta_dd = -k_a (theta - theta_d) + W L sin(theta): the controller restores, gravity topples,
  /// as the text describes (an inverted pendulum whose controller stiffness exceeds "the inherent
  /// small-angle destabilizing torque caused by gravity"). sprung's reading: spr_pendulum_run.
  SPR_EQ1_RESTORING = 0,
  /// The signs as printed: the controller term pushes away from theta_d, gravity restores.
  SPR_EQ1_AS_PRINTED = 1,
} sprEq1Reading;

/// Seed 002 eq. 1 integrated directly under a reading (RK4 at p->dt, no engine; I = mass length^2,
/// W = mass g, k_a = kp mass, the damping kd mass with the controller term's sign), sampled as
/// spr_pendulum_run. tau is the controller's torque on the pendulum; kq the quasi-stiffness
/// k_a (1 - theta_d_dot / theta_dot) / mass, the torque-angle slope whose sign makes case 1 give
/// +kp under both readings; stiffness is kp (restoring) or -kp (as printed: the torque pushes away).
/// Case 2's equilibrium is the passive trajectory of the reading's own gravity. Free with spr_pendulum_free.
SPR_API sprStatus spr_pendulum_eq1(const sprPendulumParams* p, sprPendulumCase c, sprEq1Reading reading,
                                   sprPendulumRun* out, char* err, size_t errsz);

// ================================================================ seed 002: rocker-foot walker

/// The planar biped of seed 002 Fig. 3 (Table I) as sprung models it (docs/guide/robots.md): a
/// compass gait with straight legs (de Leva thigh + shank), the hip mass at the hip, massless
/// circular rocker feet of radius R_f with the ankle at the heel, and the ankle impedance
/// controller u = -Kp (theta_s - theta_s_des) - Kd (theta_s_dot - theta_s_des_dot) with
/// theta_s_des from the effective shape |COP - P_s| = R_s in the shank frame. Each stance: heel
/// contact (ankle pinned, foot flat, u = 0) until the controller's torque would roll the foot,
/// then rolling without slip on the foot's arc, until the swing heel strikes the slope.
typedef struct sprRockerParams {
  ///@{
  double m_hip, m_leg, l; ///< kg, kg, m (31.73, 13.5, 0.856)
  ///@}
  ///@{
  double leg_com, leg_inertia; ///< m below the hip, kg m^2 about the COM (from de Leva 1996, see docs/guide/robots.md)
  ///@}
  double slope;  ///< rad, downhill (0.01)
  double R_f;    ///< m, rocker foot radius (0.26)
  double R_s;    ///< m, effective-shape radius (|P_s|: see docs/guide/robots.md)
  double P_s[2]; ///< m, effective-shape centre in the shank frame (0.005, 0.45)
  ///@{
  double kp, kd; ///< N m/rad/kg, N m s/rad/kg (6, 0.19)
  ///@}
  double gain_mass; ///< kg the per-kg gains are multiplied by (m_hip + 2 m_leg)
  ///@{
  double m_foot, foot_com, foot_inertia; ///< kg, m ahead of the heel, kg m^2 (small: the paper's feet are massless)
  ///@}
  double dt;              ///< s, RK4 step (2e-4)
  double t_max;           ///< s, longest step (2)
  sprBackendType backend; ///< dynamics backend (SPR_BACKEND_BULLET; SPR_BACKEND_NATIVE: see sprOptions)
} sprRockerParams;

/// The default parameters (the values in parentheses above).
SPR_API sprRockerParams spr_rocker_default(void);

/// State on the Poincare section just after heel strike (the new stance ankle pinned, at rest):
/// theta_s (stance leg from vertical, > 0 leaning forward), theta_h (hip: swing minus stance) and
/// their rates.
#define SPR_ROCKER_NX 4

/// One sample of a step (after every integration step and at every event).
typedef struct sprRockerSample {
  double t; ///< s since heel strike
  ///@{
  double theta_s, theta_ns; ///< rad, stance and swing leg from vertical
  ///@}
  ///@{
  double theta_s_dot, theta_ns_dot; ///< rad/s, their rates
  ///@}
  double theta_ank; ///< rad, relative ankle angle (foot - shank, seed 002's theta_ank)
  double cop;       ///< m, COP ahead of the heel-strike point, along the slope
  double u;         ///< N m, ankle torque on the shank
  double u_des;     ///< rad, theta_s_des (NAN during heel contact)
  double k_mech;    ///< N m/rad, the stiffness the controller renders (Kp)
  int rolling;      ///< 0 heel contact, 1 rolling
} sprRockerSample;

/// Called with every sample of a step (may be NULL where accepted).
typedef void (*sprRockerHook)(const sprRockerSample* s, void* user);

/// What one step of the rocker-foot walker did (spr_rocker_step).
typedef struct sprRockerStep {
  double x_next[SPR_ROCKER_NX]; ///< the section state after the next heel strike
  ///@{
  double t_step, t_roll; ///< s: step time, start of rolling
  ///@}
  double step_length; ///< m, along the slope
  double speed;       ///< m/s, step length / step time
  double ke_loss;     ///< J lost at heel strike
  double motor_work;  ///< J done by the ankle over the step
  double trail_lift;  ///< m/s, normal velocity of the trailing ankle just after heel strike (> 0: lifts off)
  double foot_ke;     ///< J, kinetic energy of the trailing foot after heel strike (dropped by the relabelling)
  double drift;       ///< m, largest constraint drift
  int scuffs;         ///< times the swing ankle crossed the ground behind the stance foot (ignored)
} sprRockerStep;

/// The step map: from x (SPR_ROCKER_NX values) to the next section state. SPR_ERR_DIVERGED if
/// the walker falls (hip below half the leg length) or no heel strike happens within t_max.
SPR_API sprStatus spr_rocker_step(const sprRockerParams* p, const double* x, sprRockerHook hook, void* user,
                                  sprRockerStep* out, char* err, size_t errsz);

/// Find a periodic gait: walk from x0 for `warmup` steps (a stable gait attracts), then polish
/// the fixed point with spr_fixed_point to tol. out receives the fixed point, the residual, the
/// Jacobian and its eigenvalues.
SPR_API sprStatus spr_rocker_gait(const sprRockerParams* p, const double* x0, int warmup, double tol,
                                  sprFixedPointResult* out, char* err, size_t errsz);

#endif
