/* sprung — analysis/gait.c: fixed points of step-to-step maps, their Jacobians and a dense
 * eigenvalue routine (include/sprung/gait.h). Uses nothing but C.
 *
 * Eigenvalues: balance the matrix (Parlett-Reinsch, powers of 2), reduce it to upper Hessenberg
 * form by stabilised elementary similarity transformations, then run the shifted double-step
 * (Francis) QR iteration on the Hessenberg matrix, deflating 1x1 and 2x2 blocks (the EISPACK
 * balanc/elmhes/hqr sequence, as described in Press et al., Numerical Recipes, sec. 11.5-11.6). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sprung/linalg.h"
#include "sprung/analysis/gait.h"

// ---------------------------------------------------------------- eigenvalues

#define A_(i, j) a[((i)-1) * n + ((j)-1)] /* 1-based access */

static void balance(double* a, int n) {
  const double radix = 2.0, sqrdx = radix * radix;
  int done = 0;
  while (!done) {
    done = 1;
    for (int i = 1; i <= n; i++) {
      double r = 0, c = 0;
      for (int j = 1; j <= n; j++)
        if (j != i) {
          c += fabs(A_(j, i));
          r += fabs(A_(i, j));
        }
      if (c == 0 || r == 0) continue;
      double g = r / radix, f = 1.0, s = c + r;
      while (c < g) {
        f *= radix;
        c *= sqrdx;
      }
      g = r * radix;
      while (c > g) {
        f /= radix;
        c /= sqrdx;
      }
      if ((c + r) / f < 0.95 * s) {
        done = 0;
        g = 1.0 / f;
        for (int j = 1; j <= n; j++) A_(i, j) *= g;
        for (int j = 1; j <= n; j++) A_(j, i) *= f;
      }
    }
  }
}

static void hessenberg(double* a, int n) {
  for (int m = 2; m < n; m++) {
    double x = 0;
    int i = m;
    for (int j = m; j <= n; j++)
      if (fabs(A_(j, m - 1)) > fabs(x)) {
        x = A_(j, m - 1);
        i = j;
      }
    if (i != m) {
      for (int j = m - 1; j <= n; j++) {
        double t = A_(i, j);
        A_(i, j) = A_(m, j);
        A_(m, j) = t;
      }
      for (int j = 1; j <= n; j++) {
        double t = A_(j, i);
        A_(j, i) = A_(j, m);
        A_(j, m) = t;
      }
    }
    if (x != 0) {
      for (i = m + 1; i <= n; i++) {
        double y = A_(i, m - 1);
        if (y == 0) continue;
        y /= x;
        A_(i, m - 1) = y;
        for (int j = m; j <= n; j++) A_(i, j) -= y * A_(m, j);
        for (int j = 1; j <= n; j++) A_(j, m) += y * A_(j, i);
      }
    }
  }
  // the multipliers left below the subdiagonal are not part of the Hessenberg matrix
  for (int i = 3; i <= n; i++)
    for (int j = 1; j < i - 1; j++) A_(i, j) = 0;
}

static double sign_of(double a, double b) { return b >= 0 ? fabs(a) : -fabs(a); }

// eigenvalues of an upper Hessenberg matrix (destroyed); wr, wi 1-based (n + 1)
static int hqr(double* a, int n, double* wr, double* wi) {
  double anorm = 0, t = 0, p = 0, q = 0, r = 0, s, w, x, y, z;
  for (int i = 1; i <= n; i++)
    for (int j = i > 1 ? i - 1 : 1; j <= n; j++) anorm += fabs(A_(i, j));
  int nn = n, l;
  while (nn >= 1) {
    int its = 0;
    do {
      for (l = nn; l >= 2; l--) {
        s = fabs(A_(l - 1, l - 1)) + fabs(A_(l, l));
        if (s == 0) s = anorm;
        if (fabs(A_(l, l - 1)) + s == s) {
          A_(l, l - 1) = 0;
          break;
        }
      }
      x = A_(nn, nn);
      if (l == nn) { // one root found
        wr[nn] = x + t;
        wi[nn--] = 0;
      } else {
        y = A_(nn - 1, nn - 1);
        w = A_(nn, nn - 1) * A_(nn - 1, nn);
        if (l == nn - 1) { // two roots found
          p = 0.5 * (y - x);
          q = p * p + w;
          z = sqrt(fabs(q));
          x += t;
          if (q >= 0) {
            z = p + sign_of(z, p);
            wr[nn - 1] = wr[nn] = x + z;
            if (z != 0) wr[nn] = x - w / z;
            wi[nn - 1] = wi[nn] = 0;
          } else {
            wr[nn - 1] = wr[nn] = x + p;
            wi[nn - 1] = z;
            wi[nn] = -z;
          }
          nn -= 2;
        } else { // no roots yet: a QR step
          if (its == 60) return -1;
          if (its == 10 || its == 20 || its == 40) { // exceptional shift
            t += x;
            for (int i = 1; i <= nn; i++) A_(i, i) -= x;
            s = fabs(A_(nn, nn - 1)) + fabs(A_(nn - 1, nn - 2));
            y = x = 0.75 * s;
            w = -0.4375 * s * s;
          }
          ++its;
          int m;
          for (m = nn - 2; m >= l; m--) {
            z = A_(m, m);
            r = x - z;
            s = y - z;
            p = (r * s - w) / A_(m + 1, m) + A_(m, m + 1);
            q = A_(m + 1, m + 1) - z - r - s;
            r = A_(m + 2, m + 1);
            s = fabs(p) + fabs(q) + fabs(r);
            p /= s;
            q /= s;
            r /= s;
            if (m == l) break;
            double u = fabs(A_(m, m - 1)) * (fabs(q) + fabs(r));
            double v = fabs(p) * (fabs(A_(m - 1, m - 1)) + fabs(z) + fabs(A_(m + 1, m + 1)));
            if (u + v == v) break;
          }
          for (int i = m + 2; i <= nn; i++) {
            A_(i, i - 2) = 0;
            if (i != m + 2) A_(i, i - 3) = 0;
          }
          for (int k = m; k <= nn - 1; k++) {
            if (k != m) {
              p = A_(k, k - 1);
              q = A_(k + 1, k - 1);
              r = 0;
              if (k != nn - 1) r = A_(k + 2, k - 1);
              if ((x = fabs(p) + fabs(q) + fabs(r)) != 0) {
                p /= x;
                q /= x;
                r /= x;
              }
            }
            if ((s = sign_of(sqrt(p * p + q * q + r * r), p)) != 0) {
              if (k == m) {
                if (l != m) A_(k, k - 1) = -A_(k, k - 1);
              } else {
                A_(k, k - 1) = -s * x;
              }
              p += s;
              x = p / s;
              y = q / s;
              z = r / s;
              q /= p;
              r /= p;
              for (int j = k; j <= nn; j++) {
                p = A_(k, j) + q * A_(k + 1, j);
                if (k != nn - 1) {
                  p += r * A_(k + 2, j);
                  A_(k + 2, j) -= p * z;
                }
                A_(k + 1, j) -= p * y;
                A_(k, j) -= p * x;
              }
              int mmin = nn < k + 3 ? nn : k + 3;
              for (int i = l; i <= mmin; i++) {
                p = x * A_(i, k) + y * A_(i, k + 1);
                if (k != nn - 1) {
                  p += z * A_(i, k + 2);
                  A_(i, k + 2) -= p * r;
                }
                A_(i, k + 1) -= p * q;
                A_(i, k) -= p;
              }
            }
          }
        }
      }
    } while (l < nn - 1);
  }
  return 0;
}

#undef A_

sprStatus spr_eigenvalues(int n, const double* A, double* re, double* im) {
  if (n < 1 || n > SPR_GAIT_MAXDIM || !A || !re || !im) return SPR_ERR_INVALID;
  double a[SPR_GAIT_MAXDIM * SPR_GAIT_MAXDIM], wr[SPR_GAIT_MAXDIM + 1], wi[SPR_GAIT_MAXDIM + 1];
  for (int i = 0; i < n * n; i++) {
    if (!isfinite(A[i])) return SPR_ERR_INVALID;
    a[i] = A[i];
  }
  balance(a, n);
  hessenberg(a, n);
  if (hqr(a, n, wr, wi)) return SPR_ERR_DIVERGED;
  for (int i = 0; i < n; i++) {
    re[i] = wr[i + 1];
    im[i] = wi[i + 1];
  }
  return SPR_OK;
}

// ---------------------------------------------------------------- fixed points

sprFixedPointOptions spr_fixed_point_options_default(void) {
  sprFixedPointOptions o;
  memset(&o, 0, sizeof o);
  o.tol = 1e-10;
  o.max_iter = 30;
  o.fd_step = 1e-6;
  o.scale = NULL;
  o.central = 1;
  return o;
}

static double inf_norm(const double* v, int n) {
  double s = 0;
  for (int i = 0; i < n; i++) s = fmax(s, fabs(v[i]));
  return isfinite(s) ? s : INFINITY;
}

sprStatus spr_map_jacobian(sprStepMapFn map, void* user, int n, const double* x, const double* h, int central,
                           double* J, double* px) {
  if (!map || n < 1 || n > SPR_GAIT_MAXDIM || !x || !J) return SPR_ERR_INVALID;
  double xp[SPR_GAIT_MAXDIM], fp[SPR_GAIT_MAXDIM], fm[SPR_GAIT_MAXDIM], f0[SPR_GAIT_MAXDIM];
  sprStatus st;
  if (px || !central) {
    if ((st = map(x, f0, user)) != SPR_OK) return st;
    if (px) memcpy(px, f0, (size_t)n * sizeof(double));
  }
  for (int j = 0; j < n; j++) {
    const double hj = h ? h[j] : 1e-6 * fmax(1.0, fabs(x[j]));
    memcpy(xp, x, (size_t)n * sizeof(double));
    xp[j] = x[j] + hj;
    if ((st = map(xp, fp, user)) != SPR_OK) return st;
    if (central) {
      xp[j] = x[j] - hj;
      if ((st = map(xp, fm, user)) != SPR_OK) return st;
      for (int i = 0; i < n; i++) J[i * n + j] = (fp[i] - fm[i]) / (2 * hj);
    } else {
      for (int i = 0; i < n; i++) J[i * n + j] = (fp[i] - f0[i]) / hj;
    }
  }
  return SPR_OK;
}

static void steps(int n, const double* x, const sprFixedPointOptions* o, double* h) {
  for (int i = 0; i < n; i++) h[i] = o->fd_step * (o->scale ? o->scale[i] : fmax(1.0, fabs(x[i])));
}

sprStatus spr_fixed_point(sprStepMapFn map, void* user, int n, const double* x0, const sprFixedPointOptions* opt,
                          sprFixedPointResult* out, char* err, size_t errsz) {
  if (!map || !x0 || !out || n < 1 || n > SPR_GAIT_MAXDIM) {
    if (err && errsz) snprintf(err, errsz, "fixed point: bad arguments (n = %d, at most %d)", n, SPR_GAIT_MAXDIM);
    return SPR_ERR_INVALID;
  }
  sprFixedPointOptions o = opt ? *opt : spr_fixed_point_options_default();
  memset(out, 0, sizeof *out);
  out->n = n;
  double x[SPR_GAIT_MAXDIM], px[SPR_GAIT_MAXDIM], r[SPR_GAIT_MAXDIM], h[SPR_GAIT_MAXDIM];
  double J[SPR_GAIT_MAXDIM * SPR_GAIT_MAXDIM], dx[SPR_GAIT_MAXDIM], xt[SPR_GAIT_MAXDIM], rt[SPR_GAIT_MAXDIM];
  memcpy(x, x0, (size_t)n * sizeof(double));
  sprStatus st = map(x, px, user);
  out->evaluations++;
  if (st != SPR_OK) {
    if (err && errsz)
      snprintf(err, errsz, "fixed point: the map fails at the initial guess (%s)", spr_status_string(st));
    memcpy(out->x, x, (size_t)n * sizeof(double));
    out->residual = INFINITY;
    return SPR_ERR_DIVERGED;
  }
  for (int i = 0; i < n; i++) r[i] = px[i] - x[i];
  double res = inf_norm(r, n);
  int it = 0;
  while (res > o.tol && it < o.max_iter) {
    it++;
    steps(n, x, &o, h);
    if ((st = spr_map_jacobian(map, user, n, x, h, o.central, J, NULL)) != SPR_OK) {
      if (err && errsz) snprintf(err, errsz, "fixed point: the map fails next to iterate %d", it);
      break;
    }
    out->evaluations += o.central ? 2 * n : n;
    // Newton: (J - I) dx = -r
    for (int i = 0; i < n; i++) {
      J[i * n + i] -= 1.0;
      dx[i] = -r[i];
    }
    if (spr_solve_linear(J, dx, n)) {
      if (err && errsz) snprintf(err, errsz, "fixed point: J - I is singular at iterate %d", it);
      break;
    }
    // backtracking: accept the first step length that lowers the residual
    double alpha = 1.0, rnew = INFINITY;
    for (int k = 0; k < 12; k++, alpha *= 0.5) {
      for (int i = 0; i < n; i++) xt[i] = x[i] + alpha * dx[i];
      st = map(xt, px, user);
      out->evaluations++;
      if (st != SPR_OK) continue;
      for (int i = 0; i < n; i++) rt[i] = px[i] - xt[i];
      rnew = inf_norm(rt, n);
      if (rnew < res) break;
    }
    if (!(rnew < res)) {
      if (err && errsz) snprintf(err, errsz, "fixed point: Newton stalls at residual %.3g (iterate %d)", res, it);
      break;
    }
    memcpy(x, xt, (size_t)n * sizeof(double));
    memcpy(r, rt, (size_t)n * sizeof(double));
    res = rnew;
  }
  memcpy(out->x, x, (size_t)n * sizeof(double));
  out->residual = res;
  out->iterations = it;
  out->converged = res <= o.tol;
  if (!out->converged) {
    if (err && errsz && it >= o.max_iter)
      snprintf(err, errsz, "fixed point: residual %.3g after %d iterations (tol %.3g)", res, it, o.tol);
    return SPR_ERR_DIVERGED;
  }
  // the Jacobian at the fixed point and its eigenvalues
  steps(n, x, &o, h);
  if ((st = spr_map_jacobian(map, user, n, x, h, 1, out->jacobian, NULL)) != SPR_OK) {
    if (err && errsz) snprintf(err, errsz, "fixed point: the map fails next to the fixed point");
    return st;
  }
  out->evaluations += 2 * n;
  double re[SPR_GAIT_MAXDIM], im[SPR_GAIT_MAXDIM];
  if ((st = spr_eigenvalues(n, out->jacobian, re, im)) != SPR_OK) {
    if (err && errsz) snprintf(err, errsz, "fixed point: eigenvalues did not converge");
    return st;
  }
  // sort by modulus, largest first
  int idx[SPR_GAIT_MAXDIM];
  for (int i = 0; i < n; i++) idx[i] = i;
  for (int i = 1; i < n; i++)
    for (int j = i; j > 0 && hypot(re[idx[j]], im[idx[j]]) > hypot(re[idx[j - 1]], im[idx[j - 1]]); j--) {
      int t = idx[j];
      idx[j] = idx[j - 1];
      idx[j - 1] = t;
    }
  for (int i = 0; i < n; i++) {
    out->eig_re[i] = re[idx[i]];
    out->eig_im[i] = im[idx[i]];
    out->eig_abs[i] = hypot(re[idx[i]], im[idx[i]]);
  }
  out->spectral_radius = out->eig_abs[0];
  out->stable = out->spectral_radius < 1.0;
  return SPR_OK;
}
