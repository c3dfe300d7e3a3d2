/** @file
 * sprung — robots/olasat_controller.h: seed 000's OLASAT stiffness-adjustment controller
 * (section 5, eq. 26-29), which picks the "olasat" plugin's offset for the next walking step.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_MODELS_OLASAT_CONTROLLER_H
#define SPRUNG_MODELS_OLASAT_CONTROLLER_H

#include "../base.h"

/// Inputs of the OLASAT stiffness-adjustment controller for walking step n+1 (seed 000 sec. 5).
typedef struct sprOlasatInput {
  double theta2_dot_md; ///< rad/s: stance-leg angular velocity at midstance of step n, MD theta2_dot(n)
  double phi0;          ///< rad: phi0(n) = pi/2 - EN theta2(n), stance-leg angle from vertical at the end of step n
  double theta1_hs;     ///< rad: foot angle before heel strike of step n+1, HS theta1(n+1)
  double K_t;           ///< N/m: trailing-leg spring stiffness of step n+1
  double dL_col;        ///< m: trailing-leg spring deformation at foot-touch-down of step n+1
  double dL_dss;        ///< m: trailing-leg spring deformation at heel strike of step n+1
  double m2;            ///< kg: body mass
  double l2;            ///< m: ankle to body COM (leg length)
  double g;             ///< m/s^2
  double K_sp2;         ///< N/m: OLASAT spring 2 (eta K_sp1)
  double R;             ///< m: OLASAT pulley radius
  double K_adjust;      ///< controller gain (dimensionless in eq. 26); NAN: the seed's adaptive 3 l2 |MD theta2_dot|
} sprOlasatInput;

/// What the controller decides for the next step.
typedef struct sprOlasatOutput {
  double a;             ///< m: new offset R (a/R), clamped at 0
  double a_over_R;      ///< rad: eq. 29 before clamping
  double dvartheta;     ///< rad: eq. 28, pulley angle over which spring 2 is to be engaged
  double theta2_dot_en; ///< rad/s: eq. 27, stance-leg angular velocity at the end of step n
  double K_adjust;      ///< gain used
  int clamped;          ///< 1 if a/R < 0 was clamped to a = 0
} sprOlasatOutput;

/// The seed's controller:
///   eq. 27  EN theta2_dot^2 = MD theta2_dot^2 + (2 g / l2)(1 - cos phi0)
///   eq. 28  dvartheta = sqrt(K_adjust / (R^2 K_sp2)) sqrt(m2 (l2 EN theta2_dot sin phi0)^2 - K_t (dL_col^2 - dL_dss^2))
///   eq. 29  a / R = HS theta1 - dvartheta
/// Fails (SPR_ERR_INVALID) for non-finite or non-positive m2, l2, g, K_sp2, R, a negative gain,
/// or a negative radicand in eq. 28 (trailing leg too stiff: seed 000 says to limit K_t).
SPR_API sprStatus spr_olasat_offset(const sprOlasatInput* in, sprOlasatOutput* out, char* err, size_t errsz);

#endif
