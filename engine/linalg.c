/* sprung — engine/linalg.c: the public face of the engine's dense solvers (include/sprung/linalg.h). */
#include "mathx.h"
#include "sprung/linalg.h"

int spr_solve_linear(double* A, double* b, int n) {
  if (!A || !b || n < 0) return -1;
  return lin_solve(A, b, n);
}
