/* sprung — analysis/quasi.c: quasi-stiffness of a trace and an actuator's rendered stiffness
 * (include/sprung/quasi.h). */
#include <math.h>
#include <string.h>

#include "sprung/analysis/quasi.h"

int spr_quasi_stiffness(const double* q, const double* tau, int n, double min_dq, double* kq) {
  if (!q || !tau || !kq || n < 1) return 0;
  int defined = 0;
  for (int i = 0; i < n; i++) {
    int a = i > 0 ? i - 1 : i, b = i < n - 1 ? i + 1 : i;
    double dq = q[b] - q[a];
    if (b == a || !(fabs(dq) >= min_dq) || dq == 0) {
      kq[i] = NAN;
      continue;
    }
    kq[i] = -(tau[b] - tau[a]) / dq;
    defined += isfinite(kq[i]) != 0;
  }
  return defined;
}

void spr_quasi_summary(const double* kq, const double* tau, int n, sprQuasiSummary* out) {
  if (!out) return;
  memset(out, 0, sizeof *out);
  out->min = INFINITY;
  out->max = -INFINITY;
  double sum = 0;
  for (int i = 0; kq && i < n; i++) {
    if (tau) out->max_abs_tau = fmax(out->max_abs_tau, fabs(tau[i]));
    if (!isfinite(kq[i])) continue;
    out->defined++;
    out->min = fmin(out->min, kq[i]);
    out->max = fmax(out->max, kq[i]);
    sum += kq[i];
    out->positive += kq[i] > 0;
    out->negative += kq[i] < 0;
  }
  out->mean = out->defined ? sum / out->defined : NAN;
  if (!out->defined) out->min = out->max = NAN;
}
