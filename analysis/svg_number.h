/* sprung — analysis/svg_number.h: a coordinate written as printf's "%.1f" writes it, without
 * printf's exact multi-precision conversion (which was most of a figure's cost: seed 003's four
 * figures hold 72k points). Internal to analysis/plot.c; tests/test_plot.c compares it with
 * snprintf. */
#ifndef SPRUNG_ANALYSIS_SVG_NUMBER_H
#define SPRUNG_ANALYSIS_SVG_NUMBER_H

#include <math.h>
#include <stdio.h>

// x as "%.1f" into w (32 bytes at least); the length, or -1 for NaN, infinities and |x| >= 1e8,
// which the caller prints with printf. printf rounds the exact binary value to one decimal, half
// to even. Below 1e8, 10|x| as computed is within 1e-7 of the exact product, so rounding it to
// an integer gives printf's digits unless its fraction lies within 1e-5 of a half; those go to
// snprintf.
static inline int spr__svg_f1(char* w, double x) {
  const double t = fabs(x) * 10.0;
  if (!(t < 1e9)) return -1;
  const double f = floor(t), frac = t - f;
  if (fabs(frac - 0.5) < 1e-5) return snprintf(w, 32, "%.1f", x);
  unsigned long n = (unsigned long)f + (frac > 0.5);
  char d[16];
  int k = 0;
  d[k++] = (char)('0' + n % 10);
  d[k++] = '.';
  n /= 10;
  do {
    d[k++] = (char)('0' + n % 10);
    n /= 10;
  } while (n);
  int len = 0;
  if (signbit(x)) w[len++] = '-';
  while (k) w[len++] = d[--k];
  w[len] = 0;
  return len;
}

#endif
