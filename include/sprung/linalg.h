/** @file
 * sprung — linalg.h: the small dense linear algebra that controllers and analyses built on
 * sprung need (the engine uses the same routines internally).
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_LINALG_H
#define SPRUNG_LINALG_H

#include "base.h"

/// Solve A x = b in place by Gaussian elimination with partial pivoting: A (n x n, row-major)
/// is overwritten by its factor, b by x. Returns 0, or -1 if A is singular (a pivot below
/// 1e-300), in which case A and b hold partial results.
SPR_API int spr_solve_linear(double* A, double* b, int n);

#endif
