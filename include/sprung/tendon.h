/** @file
 * sprung — tendon.h: muscle-tendon units (plugins "tendon" and "tendon2"): static evaluation
 * and the linearised joint stiffness with the motors fixed. Model and parameters:
 * docs/guide/actuators.md. (A robot's muscle table belongs to its model, e.g.
 * include/sprung/robots/biobiped1_tendons.h.)
 *
 * Conventions: q in rad; the tendon's spring elongation s = dl(q) + pretension/k + takeup (m),
 * where dl is the change of the cable path length from its value at q0 and takeup is the cable
 * the motor has wound in. The tendon pulls only: force = k s for s > 0, else 0. Joint torque
 * tau_j = -force dl/dq_j. Stiffness K = -d tau/dq (positive for a restoring element), N m/rad.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_TENDON_H
#define SPRUNG_TENDON_H

#include "plugin.h"
#include "spec.h"

/// A tendon evaluated in static conditions (joint and motor velocities zero).
typedef struct sprTendonState {
  int njoint;     ///< 1 (tendon) or 2 (tendon2)
  int taut;       ///< 1 if the spring is stretched (s > 0)
  double length;  ///< change of the cable path length from q0 (and q0_2), m
  double stretch; ///< spring elongation s, m (<= 0: slack)
  double force;   ///< cable tension, N (>= 0)
  double takeup;  ///< motor take-up used, m (0 for a passive tendon)
  double tau[2];  ///< joint torques, N m
  double arm[2];  ///< moment arms tau_j / force = -dl/dq_j, m
  double K[4];    ///< stiffness -d tau_i / d q_j with the motor fixed, N m/rad, row-major njoint x njoint
} sprTendonState;

/// Evaluate a "tendon" or "tendon2" instance given its parameter values (in the plugin's
/// declaration order, e.g. m->act_param + m->act_paramadr[a]) at joint angles q (njoint values).
/// takeup: the motor take-up in m (e.g. d->x[m->act_xadr[a]]), or NULL for the static
/// equilibrium take-up of the instance's target/hold (what the motor holds at rest). The
/// parameters are validated first; errors name the parameter.
SPR_API sprStatus spr_tendon_eval(const sprActuatorPlugin* plugin, const double* params, const double* q,
                                  const double* takeup, sprTendonState* out, char* err, size_t errsz);

/// The active tendon's static solution at q = target: the take-up at which the tendon delivers
/// `hold` (takeup_eq, m) and the PD setpoint that holds it there against the cable (takeup_set,
/// m). Either output may be NULL. Both are 0 for a passive tendon.
SPR_API sprStatus spr_tendon_setpoint(const sprActuatorPlugin* plugin, const double* params, double* takeup_eq,
                                      double* takeup_set, char* err, size_t errsz);

/// spr_tendon_eval for actuator `actuator` of a spec (its current parameter values).
SPR_API sprStatus spr_tendon_spec_eval(const sprSpec* s, int actuator, const double* q, const double* takeup,
                                       sprTendonState* out, char* err, size_t errsz);

/// Linearised joint stiffness of one tendon actuator of a spec at joint angles q with the motor
/// fixed (K = -J_tau = -d tau/dq at theta = theta_bar), analytically:
///   K_ij = k (dl/dq_i)(dl/dq_j) + F d2l/dq_i^2 delta_ij  while taut, 0 while slack.
/// K is njoint x njoint, row-major. takeup as in spr_tendon_eval (NULL: motor at its setpoint
/// equilibrium). The stiffness of an antagonistic pair is the sum over its tendons.
SPR_API sprStatus spr_tendon_stiffness(const sprSpec* s, int actuator, const double* q, const double* takeup, double* K,
                                       char* err, size_t errsz);

#endif
