/** @file
 * sprung — analysis/quasi.h: quasi-stiffness (the slope of a joint's torque-angle curve along a run,
 * seed 002) beside the mechanical stiffness an actuator renders.
 *
 * Sign convention (as tendon.h): a stiffness is K = -d tau / d q, positive for a restoring
 * element, where tau is the torque the actuator applies to the joint and q the joint
 * coordinate. A passive spring has quasi-stiffness equal to its stiffness; a powered joint's
 * quasi-stiffness describes the task (seed 002) and may take any value.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_QUASI_H
#define SPRUNG_QUASI_H

#include "../model.h"

/// Quasi-stiffness along a sampled trace of n (angle, torque) pairs: kq[i] = -(tau[i+1] -
/// tau[i-1]) / (q[i+1] - q[i-1]) (one-sided at the ends), NAN where |q[i+1] - q[i-1]| <
/// min_dq (the angle does not move, the slope is undefined). Returns how many values are defined.
SPR_API int spr_quasi_stiffness(const double* q, const double* tau, int n, double min_dq, double* kq);

/// Summary of a quasi-stiffness trace over the defined values.
typedef struct sprQuasiSummary {
  int defined; ///< values that are not NAN
  ///@{
  double min, max; ///< extremes
  ///@}
  double mean;        ///< mean
  int positive;       ///< values > 0
  int negative;       ///< values < 0
  double max_abs_tau; ///< largest |tau| of the trace
} sprQuasiSummary;

/// Summarise n quasi-stiffness values kq (from spr_quasi_stiffness) and their torques tau into *out.
SPR_API void spr_quasi_summary(const double* kq, const double* tau, int n, sprQuasiSummary* out);

/// The stiffness an actuator renders at a state, to set beside a quasi-stiffness:
/// spr_actuator_stiffness() in sprung.h.

#endif
