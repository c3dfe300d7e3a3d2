/* sprung — engine/sundials_vector.c: a serial N_Vector for ARKODE compiled with the library.
 *
 * Why: Debian 12's SUNDIALS 6.4.1 libraries are built without optimisation (every local on the
 * stack, one element at a time: about 22 instructions per element of an axpy), and dopri5 on a
 * 30-component state spends a quarter of its instructions in NVECTOR_SERIAL's loops. This
 * vector gives every operation the same arithmetic in the same order as NVECTOR_SERIAL with its
 * fused operations off (SUNDIALS' default), so results stay the same bit for bit:
 *  - linear sum z = a x + b y: NVECTOR_SERIAL's special cases all round like a x + b y, except
 *    a == b (it computes a (x + y)) and a == -b (a (x - y)) for a other than +-1;
 *  - the linear combination is SUNDIALS' own fallback (z = c0 x0, then z += ci xi in turn)
 *    element by element, which rounds the same as vector by vector;
 *  - the reductions accumulate from element 0 up, as NVECTOR_SERIAL does.
 * The content has NVECTOR_SERIAL's layout, but the vector reports itself as custom: vectors of
 * the two kinds are never mixed in one solver. */
#include <math.h>
#include <stdlib.h>

#include <sundials/sundials_nvector.h>

#include "sundials_vector.h"
#include "util.h"

typedef struct {
  sunindextype n;
  booleantype own;
  double* x;
} Content;

#define LEN(v) (((Content*)(v)->content)->n)
#define DATA(v) (((Content*)(v)->content)->x)

static N_Vector_ID vec_id(N_Vector v) {
  (void)v;
  return SUNDIALS_NVEC_CUSTOM;
}

static N_Vector clone_empty(N_Vector w) {
  if (!w) return NULL;
  N_Vector v = N_VNewEmpty(w->sunctx);
  if (!v) return NULL;
  Content* c = calloc(1, sizeof *c);
  if (!c || N_VCopyOps(w, v)) {
    free(c);
    N_VFreeEmpty(v);
    return NULL;
  }
  c->n = LEN(w);
  v->content = c;
  return v;
}

static void destroy(N_Vector v) {
  if (!v) return;
  Content* c = v->content;
  if (c && c->own) free(c->x);
  free(c);
  v->content = NULL;
  N_VFreeEmpty(v);
}

static N_Vector clone(N_Vector w) {
  N_Vector v = clone_empty(w);
  if (!v) return NULL;
  Content* c = v->content;
  if (c->n > 0) {
    c->x = malloc((size_t)c->n * sizeof(double));
    if (!c->x) {
      destroy(v);
      return NULL;
    }
    c->own = SUNTRUE;
  }
  return v;
}

static void space(N_Vector v, sunindextype* lrw, sunindextype* liw) {
  *lrw = LEN(v);
  *liw = 1;
}
static double* get_data(N_Vector v) { return DATA(v); }
static void set_data(double* x, N_Vector v) { DATA(v) = x; }
static sunindextype length(N_Vector v) { return LEN(v); }

SPR__CLONES static void linear_sum(double a, N_Vector X, double b, N_Vector Y, N_Vector Z) {
  const sunindextype n = LEN(X);
  const double *x = DATA(X), *y = DATA(Y);
  double* z = DATA(Z);
  if (a == b && a != 1 && a != -1)
    for (sunindextype i = 0; i < n; i++) z[i] = a * (x[i] + y[i]);
  else if (a == -b && a != 1 && a != -1)
    for (sunindextype i = 0; i < n; i++) z[i] = a * (x[i] - y[i]);
  else
    for (sunindextype i = 0; i < n; i++) z[i] = a * x[i] + b * y[i];
}

static void set_const(double c, N_Vector Z) {
  double* z = DATA(Z);
  for (sunindextype i = 0; i < LEN(Z); i++) z[i] = c;
}

static void prod(N_Vector X, N_Vector Y, N_Vector Z) {
  const double *x = DATA(X), *y = DATA(Y);
  double* z = DATA(Z);
  for (sunindextype i = 0; i < LEN(X); i++) z[i] = x[i] * y[i];
}

static void quot(N_Vector X, N_Vector Y, N_Vector Z) {
  const double *x = DATA(X), *y = DATA(Y);
  double* z = DATA(Z);
  for (sunindextype i = 0; i < LEN(X); i++) z[i] = x[i] / y[i];
}

static void scale(double c, N_Vector X, N_Vector Z) {
  const double* x = DATA(X);
  double* z = DATA(Z);
  for (sunindextype i = 0; i < LEN(X); i++) z[i] = c * x[i];
}

static void vabs(N_Vector X, N_Vector Z) {
  const double* x = DATA(X);
  double* z = DATA(Z);
  for (sunindextype i = 0; i < LEN(X); i++) z[i] = fabs(x[i]);
}

static void inv(N_Vector X, N_Vector Z) {
  const double* x = DATA(X);
  double* z = DATA(Z);
  for (sunindextype i = 0; i < LEN(X); i++) z[i] = 1.0 / x[i];
}

static void add_const(N_Vector X, double b, N_Vector Z) {
  const double* x = DATA(X);
  double* z = DATA(Z);
  for (sunindextype i = 0; i < LEN(X); i++) z[i] = x[i] + b;
}

static double dot(N_Vector X, N_Vector Y) {
  const double *x = DATA(X), *y = DATA(Y);
  double s = 0;
  for (sunindextype i = 0; i < LEN(X); i++) s += x[i] * y[i];
  return s;
}

static double max_norm(N_Vector X) {
  const double* x = DATA(X);
  double m = 0;
  for (sunindextype i = 0; i < LEN(X); i++)
    if (fabs(x[i]) > m) m = fabs(x[i]);
  return m;
}

static double wsqr_sum(N_Vector X, N_Vector W) {
  const double *x = DATA(X), *w = DATA(W);
  double s = 0;
  for (sunindextype i = 0; i < LEN(X); i++) {
    const double p = x[i] * w[i];
    s += p * p;
  }
  return s;
}

static double wsqr_sum_mask(N_Vector X, N_Vector W, N_Vector ID) {
  const double *x = DATA(X), *w = DATA(W), *id = DATA(ID);
  double s = 0;
  for (sunindextype i = 0; i < LEN(X); i++)
    if (id[i] > 0) {
      const double p = x[i] * w[i];
      s += p * p;
    }
  return s;
}

static double root_or_zero(double s) { return s <= 0 ? 0 : sqrt(s); } // SUNRsqrt

static double wrms_norm(N_Vector X, N_Vector W) { return root_or_zero(wsqr_sum(X, W) / (double)LEN(X)); }
static double wrms_norm_mask(N_Vector X, N_Vector W, N_Vector ID) {
  return root_or_zero(wsqr_sum_mask(X, W, ID) / (double)LEN(X));
}
static double wl2_norm(N_Vector X, N_Vector W) { return root_or_zero(wsqr_sum(X, W)); }

static double vmin(N_Vector X) {
  const double* x = DATA(X);
  double m = LEN(X) > 0 ? x[0] : 0;
  for (sunindextype i = 1; i < LEN(X); i++)
    if (x[i] < m) m = x[i];
  return m;
}

static double l1_norm(N_Vector X) {
  const double* x = DATA(X);
  double s = 0;
  for (sunindextype i = 0; i < LEN(X); i++) s += fabs(x[i]);
  return s;
}

static void compare(double c, N_Vector X, N_Vector Z) {
  const double* x = DATA(X);
  double* z = DATA(Z);
  for (sunindextype i = 0; i < LEN(X); i++) z[i] = fabs(x[i]) >= c ? 1.0 : 0.0;
}

static booleantype inv_test(N_Vector X, N_Vector Z) {
  const double* x = DATA(X);
  double* z = DATA(Z);
  booleantype ok = SUNTRUE;
  for (sunindextype i = 0; i < LEN(X); i++) {
    if (x[i] == 0)
      ok = SUNFALSE;
    else
      z[i] = 1.0 / x[i];
  }
  return ok;
}

static booleantype constr_mask(N_Vector C, N_Vector X, N_Vector M) {
  const double *c = DATA(C), *x = DATA(X);
  double* m = DATA(M);
  booleantype ok = SUNTRUE;
  for (sunindextype i = 0; i < LEN(X); i++) {
    m[i] = 0;
    if (c[i] == 0) continue;
    // |c| 2: x > 0 (or < 0) strictly; |c| 1: x >= 0 (or <= 0)
    const int bad = (fabs(c[i]) > 1.5 && x[i] * c[i] <= 0) || (fabs(c[i]) > 0.5 && x[i] * c[i] < 0);
    if (bad) {
      m[i] = 1;
      ok = SUNFALSE;
    }
  }
  return ok;
}

static double min_quotient(N_Vector NUM, N_Vector DEN) {
  const double *a = DATA(NUM), *b = DATA(DEN);
  double m = BIG_REAL;
  int first = 1;
  for (sunindextype i = 0; i < LEN(NUM); i++) {
    if (b[i] == 0) continue;
    const double q = a[i] / b[i];
    m = first || !(m < q) ? q : m; // SUNMIN(m, q)
    first = 0;
  }
  return m;
}

SPR__CLONES static int linear_combination(int nv, double* c, N_Vector* X, N_Vector Z) {
  double* z = DATA(Z);
  const sunindextype n = LEN(Z);
  const double* x0 = DATA(X[0]);
  for (sunindextype i = 0; i < n; i++) z[i] = c[0] * x0[i];
  for (int k = 1; k < nv; k++) {
    const double* xk = DATA(X[k]);
    const double ck = c[k];
    for (sunindextype i = 0; i < n; i++) z[i] = ck * xk[i] + z[i];
  }
  return 0;
}

N_Vector spr__nvector_new(sunindextype n, SUNContext ctx) {
  N_Vector v = N_VNewEmpty(ctx);
  if (!v) return NULL;
  Content* c = calloc(1, sizeof *c);
  double* x = n > 0 ? malloc((size_t)n * sizeof(double)) : NULL;
  if (!c || (n > 0 && !x)) {
    free(c);
    free(x);
    N_VFreeEmpty(v);
    return NULL;
  }
  c->n = n;
  c->own = SUNTRUE;
  c->x = x;
  v->content = c;
  N_Vector_Ops o = v->ops;
  o->nvgetvectorid = vec_id;
  o->nvclone = clone;
  o->nvcloneempty = clone_empty;
  o->nvdestroy = destroy;
  o->nvspace = space;
  o->nvgetarraypointer = get_data;
  o->nvsetarraypointer = set_data;
  o->nvgetlength = length;
  o->nvlinearsum = linear_sum;
  o->nvconst = set_const;
  o->nvprod = prod;
  o->nvdiv = quot;
  o->nvscale = scale;
  o->nvabs = vabs;
  o->nvinv = inv;
  o->nvaddconst = add_const;
  o->nvdotprod = dot;
  o->nvmaxnorm = max_norm;
  o->nvwrmsnorm = wrms_norm;
  o->nvwrmsnormmask = wrms_norm_mask;
  o->nvmin = vmin;
  o->nvwl2norm = wl2_norm;
  o->nvl1norm = l1_norm;
  o->nvcompare = compare;
  o->nvinvtest = inv_test;
  o->nvconstrmask = constr_mask;
  o->nvminquotient = min_quotient;
  o->nvlinearcombination = linear_combination;
  o->nvdotprodlocal = dot;
  o->nvmaxnormlocal = max_norm;
  o->nvminlocal = vmin;
  o->nvl1normlocal = l1_norm;
  o->nvinvtestlocal = inv_test;
  o->nvconstrmasklocal = constr_mask;
  o->nvminquotientlocal = min_quotient;
  o->nvwsqrsumlocal = wsqr_sum;
  o->nvwsqrsummasklocal = wsqr_sum_mask;
  return v;
}
