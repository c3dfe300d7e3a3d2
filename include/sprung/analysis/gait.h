/** @file
 * sprung — analysis/gait.h: periodic gaits as fixed points of a step-to-step (Poincare) map, their
 * stability, and a dense eigenvalue routine for the small matrices involved.
 *
 * The map is the caller's: x (a point on a Poincare section, e.g. the state just after heel
 * strike in reduced coordinates) -> P(x), the same section one step later. spr_fixed_point()
 * solves P(x) - x = 0 by Newton's method with a finite-difference Jacobian and a backtracking
 * line search, then reports the Jacobian of P at the fixed point and its eigenvalues (the
 * Floquet multipliers of the gait on that section): the gait is stable when all have modulus < 1.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_GAIT_H
#define SPRUNG_GAIT_H

#include "../base.h"

/// Largest section dimension spr_fixed_point() handles.
#define SPR_GAIT_MAXDIM 16

/// A step-to-step map: write P(x) into px (both n values). Return SPR_OK, or an error if the step
/// fails (the walker falls): Newton then shortens its step.
typedef sprStatus (*sprStepMapFn)(const double* x, double* px, void* user);

/// Options of spr_fixed_point(). Fill with spr_fixed_point_options_default().
typedef struct sprFixedPointOptions {
  double tol;          ///< stop when |P(x) - x|_inf <= tol (default 1e-10)
  int max_iter;        ///< Newton iterations (default 30)
  double fd_step;      ///< finite-difference step for coordinate i: fd_step * scale_i (default 1e-6)
  const double* scale; ///< per-coordinate scale (n values; NULL: max(1, |x_i|))
  int central;         ///< 1: central differences (default), 0: forward
} sprFixedPointOptions;

/// What spr_fixed_point() found.
typedef struct sprFixedPointResult {
  int n;                                              ///< dimension of the state
  int converged;                                      ///< 1 if the residual reached tol
  int iterations;                                     ///< Newton iterations taken
  int evaluations;                                    ///< map evaluations
  double x[SPR_GAIT_MAXDIM];                          ///< the fixed point
  double residual;                                    ///< |P(x) - x|_inf at x
  double jacobian[SPR_GAIT_MAXDIM * SPR_GAIT_MAXDIM]; ///< dP/dx at x, row-major (n x n)
  ///@{
  double eig_re[SPR_GAIT_MAXDIM], eig_im[SPR_GAIT_MAXDIM]; ///< its eigenvalues
  ///@}
  double eig_abs[SPR_GAIT_MAXDIM]; ///< their moduli, largest first (eig_re/eig_im in the same order)
  double spectral_radius;          ///< largest modulus
  int stable;                      ///< 1 if every modulus is below 1
} sprFixedPointResult;

/// Defaults: tol 1e-10, 30 Newton iterations, central differences with step 1e-6, no scaling.
SPR_API sprFixedPointOptions spr_fixed_point_options_default(void);

/// Find a fixed point of map near x0 (n <= SPR_GAIT_MAXDIM). Returns SPR_OK when converged;
/// SPR_ERR_DIVERGED (message in err) if Newton stalls or the map fails at x0. out holds the last
/// iterate, its residual and (when converged) the Jacobian and eigenvalues.
SPR_API sprStatus spr_fixed_point(sprStepMapFn map, void* user, int n, const double* x0,
                                  const sprFixedPointOptions* opt, sprFixedPointResult* out, char* err, size_t errsz);

/// Finite-difference Jacobian of map at x (row-major n x n); steps h (n values) or NULL (1e-6 max(1, |x_i|));
/// central (1) or forward (0). px (may be NULL) receives P(x).
SPR_API sprStatus spr_map_jacobian(sprStepMapFn map, void* user, int n, const double* x, const double* h, int central,
                                   double* J, double* px);

/// Eigenvalues of a real n x n matrix (row-major, not modified): balancing, reduction to upper
/// Hessenberg form and the shifted (Francis) QR algorithm. re, im receive n values (complex pairs
/// adjacent, positive imaginary part first). SPR_ERR_DIVERGED if QR does not converge.
SPR_API sprStatus spr_eigenvalues(int n, const double* A, double* re, double* im);

#endif
