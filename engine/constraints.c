/* sprung — engine/constraints.c: point constraints solved in each evaluation, the rigid
 * perfectly plastic impact, drift and projection (include/sprung/events.h).
 *
 * Rows. A constraint contributes rows J_r (1 x nv) with J_r qd = the velocity it holds at zero:
 *   PIN   e_k . v_P for each held world axis e_k; position error e_k . (P - anchor)
 *   ROLL  n . v_C (normal, holonomic: n . C - height - radius); t_j . (v_C + w x (-r n)) for two
 *         tangents t_j (velocity rows: the contact point of the body does not slip)
 * and the bias Jdot qd = the accelerations those velocities have at qdd = 0. The point
 * Jacobians and biases come from the evaluated kinematics (body frames and velocities) and the
 * joint axes:
 *   revolute j:  Jv = a x (P - o_j), Jw = a,  d/dt: (w_parent x a) x (P - o_j) + a x (v_P - v_oj), w_parent x a
 *   prismatic j: Jv = a,                      d/dt: w_parent x a
 * with a the world axis and o_j the child body origin, plus the root's columns.
 * The inverse mass matrix columns, armature included, are the step's (spr__minv_column): from
 * its factored mass matrix or the backend's columns, whichever the model's corrections use. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hybrid.h"
#include "mathx.h"

// ---------------------------------------------------------------- allocation

sprHybrid* spr__hybrid_new(const sprModel* m) {
  sprHybrid* H = calloc(1, sizeof *H);
  if (!H) return NULL;
  const size_t nv = (size_t)m->nv, R = SPR_HYB_MAXROWS + (size_t)m->priv->ncouple, nv1 = nv ? nv : 1;
  H->nv = m->nv;
  H->nq = m->nq;
  H->nx = m->nx;
  H->ns = m->ns;
  H->nc = m->ncontact;
  H->event_tol = SPR_EVENT_TOL;
  struct {
    double** p;
    size_t n;
  } blocks[] = {{&H->J, R * nv1},
                {&H->W, R * nv1},
                {&H->A, R * R},
                {&H->bias, R},
                {&H->perr, R},
                {&H->dir, 3 * R},
                {&H->rhs, R},
                {&H->lam, R},
                {&H->y, R},
                {&H->jv, 3 * nv1},
                {&H->jw, 3 * nv1},
                {&H->qfrc, nv1},
                {&H->dq, nv1},
                {&H->q0, (size_t)m->nq + 1},
                {&H->qd0, nv1},
                {&H->x0, (size_t)m->nx + 1},
                {&H->xd0, (size_t)m->nx + 1},
                {&H->s0, (size_t)m->ns + 1},
                {&H->anchor0, 6 * (size_t)m->ncontact + 1}};
  for (size_t i = 0; i < sizeof blocks / sizeof blocks[0]; i++)
    if (!(*blocks[i].p = calloc(blocks[i].n, sizeof(double)))) goto fail;
  H->perm = calloc(R, sizeof(int));
  H->rcon = calloc(R, sizeof(int));
  H->need = calloc(nv1, sizeof(int));
  H->mode0 = calloc((size_t)m->ncontact + 1, sizeof(int));
  if (!H->perm || !H->rcon || !H->need || !H->mode0) goto fail;
  // joint couplings (mimic) are rows from the start: their inverse-mass columns too
  if (m->priv->ncouple > 0 && !(H->Minv = calloc(nv * nv + 1, sizeof(double)))) goto fail;
  // follower elimination's scratch whenever the model has the map (the path may be switched)
  const size_t nred = (size_t)m->priv->nred;
  if (nred > 0 && (!(H->Mf = calloc(nv * nv, sizeof(double))) || !(H->Mr = calloc(nred * nred, sizeof(double))) ||
                   !(H->cb = calloc(nv, sizeof(double))) || !(H->br = calloc(nred, sizeof(double))) ||
                   !(H->rwork = calloc(spr__crba_bias_work_size(m), sizeof(double)))))
    goto fail;
  return H;
fail:
  spr__hybrid_free(H);
  return NULL;
}

void spr__hybrid_free(sprHybrid* H) {
  if (!H) return;
  double* arr[] = {H->J,    H->W,       H->A,  H->bias, H->perr, H->dir, H->rhs,  H->lam, H->y,
                   H->Minv, H->jv,      H->jw, H->qfrc, H->dq,   H->q0,  H->qd0,  H->x0,  H->xd0,
                   H->s0,   H->anchor0, H->Mf, H->Mr,   H->cb,   H->br,  H->rwork};
  for (size_t i = 0; i < sizeof arr / sizeof arr[0]; i++) free(arr[i]);
  free(H->perm);
  free(H->rcon);
  free(H->need);
  free(H->mode0);
  free(H);
}

void spr__hybrid_copy(const sprModel* m, sprHybrid* dst, const sprHybrid* src) {
  if (!dst || !src || dst == src) return;
  memcpy(dst->con, src->con, sizeof dst->con);
  dst->ncon = src->ncon;
  dst->baumgarte = src->baumgarte;
  memcpy(dst->guard, src->guard, sizeof dst->guard);
  dst->event_tol = src->event_tol;
  dst->have_qfrc = src->have_qfrc;
  memcpy(dst->qfrc, src->qfrc, (size_t)m->nv * sizeof(double));
  if (src->Minv && !dst->Minv)
    dst->Minv = calloc((size_t)m->nv * (size_t)m->nv + 1, sizeof(double)); // NULL: the step says so
}

void spr__hybrid_reset(sprHybrid* H) {
  if (!H) return;
  memset(H->con, 0, sizeof H->con);
  H->ncon = 0;
  if (H->have_qfrc) memset(H->qfrc, 0, (size_t)H->nv * sizeof(double));
  H->have_qfrc = 0;
}

static sprHybrid* hyb(const sprData* d) { return d && d->priv ? d->priv->hyb : NULL; }

// ---------------------------------------------------------------- point kinematics

static void origin_velocity(const sprData* d, int i, double v[3]) {
  double r[3], t[3];
  v3_sub(r, d->body_xpos + 3 * i, d->body_xcom + 3 * i);
  v3_cross(t, d->body_omega + 3 * i, r);
  v3_add(v, d->body_vcom + 3 * i, t);
}

static void point_world(const sprData* d, int b, const double local[3], double P[3]) {
  double t[3];
  m3_mulv(t, d->body_xrot + 9 * b, local);
  v3_add(P, d->body_xpos + 3 * b, t);
}

static void point_velocity(const sprData* d, int b, const double P[3], double v[3]) {
  double r[3], t[3];
  v3_sub(r, P, d->body_xcom + 3 * b);
  v3_cross(t, d->body_omega + 3 * b, r);
  v3_add(v, d->body_vcom + 3 * b, t);
}

static void set_col(double* J, int nv, int col, const double v[3]) {
  J[col] = v[0];
  J[nv + col] = v[1];
  J[2 * nv + col] = v[2];
}

// Jacobians of the world point P moving with body b: linear jv (3 x nv) and angular jw (3 x nv),
// and the accelerations at qdd = 0: av (of the point) and aw (of the body)
static void point_jacobian(const sprModel* m, const sprData* d, int b, const double P[3], double* jv, double* jw,
                           double av[3], double aw[3]) {
  const int nv = m->nv;
  memset(jv, 0, 3 * (size_t)nv * sizeof(double));
  memset(jw, 0, 3 * (size_t)nv * sizeof(double));
  v3_set(av, 0, 0, 0);
  v3_set(aw, 0, 0, 0);
  double vP[3];
  point_velocity(d, b, P, vP);
  for (int i = b; i > 0; i = m->body_parent[i]) {
    if (m->jnt_nv[i] == 0) continue;
    const int k = m->jnt_dadr[i];
    const double qd = d->qd[k];
    double a[3], adot[3];
    m3_mulv(a, d->body_xrot + 9 * i, m->jnt_axis + 3 * i); // the axis is invariant under its own rotation
    v3_cross(adot, d->body_omega + 3 * m->body_parent[i], a);
    if (m->jnt_type[i] == SPR_JOINT_REVOLUTE) {
      double r[3], c[3], vo[3], dv[3], t1[3], t2[3];
      v3_sub(r, P, d->body_xpos + 3 * i);
      v3_cross(c, a, r);
      set_col(jv, nv, k, c);
      set_col(jw, nv, k, a);
      origin_velocity(d, i, vo);
      v3_sub(dv, vP, vo);
      v3_cross(t1, adot, r);
      v3_cross(t2, a, dv);
      v3_addscl(av, t1, qd);
      v3_addscl(av, t2, qd);
      v3_addscl(aw, adot, qd);
    } else {
      set_col(jv, nv, k, a);
      v3_addscl(av, adot, qd);
    }
  }
  // the root's columns
  static const double ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0}, ez[3] = {0, 0, 1};
  double r0[3], vo0[3], dv0[3], c[3];
  v3_sub(r0, P, d->body_xpos);
  origin_velocity(d, 0, vo0);
  v3_sub(dv0, vP, vo0);
  switch (m->root_type) {
    case SPR_ROOT_FIXED: break;
    case SPR_ROOT_SLIDER: set_col(jv, nv, 0, m->jnt_axis); break;
    case SPR_ROOT_PLANAR_XZ:
      set_col(jv, nv, 0, ex);
      set_col(jv, nv, 1, ez);
      break;
    case SPR_ROOT_PLANAR_XZ_PITCH:
      set_col(jv, nv, 0, ex);
      set_col(jv, nv, 1, ez);
      v3_cross(c, ey, r0);
      set_col(jv, nv, 2, c);
      set_col(jw, nv, 2, ey);
      v3_cross(c, ey, dv0);
      v3_addscl(av, c, d->qd[2]);
      break;
    case SPR_ROOT_FLOATING: {
      const double* e[3] = {ex, ey, ez};
      for (int k = 0; k < 3; k++) {
        set_col(jv, nv, k, e[k]);
        v3_cross(c, e[k], r0);
        set_col(jv, nv, 3 + k, c);
        set_col(jw, nv, 3 + k, e[k]);
      }
      v3_cross(c, d->qd + 3, dv0);
      v3_add(av, av, c);
      break;
    }
  }
}

// ---------------------------------------------------------------- rows

// unit tangents of the ground plane
static void ground_tangents(const double n[3], double t1[3], double t2[3]) {
  static const double ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0};
  const double* e = fabs(n[0]) < 0.9 ? ex : ey;
  double s = v3_dot(e, n);
  v3_copy(t1, e);
  v3_addscl(t1, n, -s);
  v3_scale(t1, t1, 1.0 / v3_norm(t1));
  v3_cross(t2, n, t1);
}

static int add_row(const sprModel* m, sprHybrid* H, int nr, int c, const double dir[3], const double* jv,
                   const double av[3], double perr) {
  const int nv = m->nv;
  double* Jr = H->J + (size_t)nr * nv;
  for (int i = 0; i < nv; i++) Jr[i] = dir[0] * jv[i] + dir[1] * jv[nv + i] + dir[2] * jv[2 * nv + i];
  H->bias[nr] = v3_dot(dir, av);
  H->perr[nr] = perr;
  v3_copy(H->dir + 3 * nr, dir);
  H->rcon[nr] = c;
  return nr + 1;
}

// the rows of every active constraint at the evaluated state; returns their number
static int build_rows(const sprModel* m, sprData* d, sprHybrid* H) {
  const int nv = m->nv;
  int nr = 0;
  for (int c = 0; c < SPR_MAX_CONSTRAINTS; c++) {
    const sprCon* k = &H->con[c];
    if (!k->used) continue;
    double P[3], av[3], aw[3];
    point_world(d, k->body, k->pos, P);
    point_jacobian(m, d, k->body, P, H->jv, H->jw, av, aw);
    if (k->type == SPR_CONSTRAINT_PIN) {
      for (int a = 0; a < 3; a++) {
        if (!(k->axes & (1 << a))) continue;
        double e[3] = {0, 0, 0};
        e[a] = 1;
        nr = add_row(m, H, nr, c, e, H->jv, av, P[a] - k->anchor[a]);
      }
    } else {
      const double* n = m->ground.normal;
      double t[2][3], arm[3], jmp[3 * 64], am[3], tmp[3]; // (a rolling constraint needs nv <= 64: checked on add)
      ground_tangents(n, t[0], t[1]);
      nr = add_row(m, H, nr, c, n, H->jv, av, v3_dot(n, P) - m->ground.height - k->radius);
      // velocity of the body's material point at the contact: v_C + w x (-r n)
      v3_scale(arm, n, -k->radius);
      for (int i = 0; i < nv; i++) {
        double w[3] = {H->jw[i], H->jw[nv + i], H->jw[2 * nv + i]}, x[3];
        v3_cross(x, w, arm);
        jmp[i] = H->jv[i] + x[0];
        jmp[nv + i] = H->jv[nv + i] + x[1];
        jmp[2 * nv + i] = H->jv[2 * nv + i] + x[2];
      }
      v3_cross(tmp, aw, arm);
      v3_add(am, av, tmp);
      for (int j = 0; j < 2; j++) nr = add_row(m, H, nr, c, t[j], jmp, am, NAN);
    }
  }
  // joint couplings (URDF <mimic>): qd_f - mult qd_l = 0, linear in q, so no bias
  const struct sprModelPriv* P = m->priv;
  for (int c = 0; c < P->ncouple; c++) {
    const int f = P->couple_dof[2 * c], l = P->couple_dof[2 * c + 1];
    const double mult = P->couple_coef[2 * c], off = P->couple_coef[2 * c + 1];
    double* Jr = H->J + (size_t)nr * nv;
    for (int i = 0; i < nv; i++) Jr[i] = 0;
    Jr[f] = 1;
    Jr[l] -= mult;
    H->bias[nr] = 0;
    H->perr[nr] = d->q[m->jnt_qadr[m->dof_joint[f]]] - mult * d->q[m->jnt_qadr[m->dof_joint[l]]] - off;
    v3_set(H->dir + 3 * nr, 0, 0, 0);
    H->rcon[nr] = -1; // no point constraint: no force or impulse to report
    nr++;
  }
  return nr;
}

// any rows at all: point constraints or the model's couplings
static int has_rows(const sprModel* m, const sprHybrid* H) { return H->ncon > 0 || m->priv->ncouple > 0; }

// ---------------------------------------------------------------- the solve

// Solve A x = b for a symmetric positive semi-definite A (n x n, row-major, destroyed) by
// Cholesky with diagonal pivoting; rows whose pivot falls below 1e-11 of the largest diagonal
// are dependent and get x = 0. Returns the rank.
static int solve_psd(double* A, const double* b, double* x, int n, int* perm, double* y) {
  double dmax = 0;
  for (int i = 0; i < n; i++) {
    perm[i] = i;
    dmax = fmax(dmax, A[i * n + i]);
  }
  for (int i = 0; i < n; i++) x[i] = 0;
  if (!(dmax > 0)) return 0;
  const double tol = 1e-11 * dmax;
  int k;
  for (k = 0; k < n; k++) {
    int p = k;
    for (int j = k + 1; j < n; j++)
      if (A[j * n + j] > A[p * n + p]) p = j;
    if (!(A[p * n + p] > tol)) break;
    if (p != k) {
      for (int j = 0; j < n; j++) {
        double t = A[k * n + j];
        A[k * n + j] = A[p * n + j];
        A[p * n + j] = t;
      }
      for (int i = 0; i < n; i++) {
        double t = A[i * n + k];
        A[i * n + k] = A[i * n + p];
        A[i * n + p] = t;
      }
      int t = perm[k];
      perm[k] = perm[p];
      perm[p] = t;
    }
    const double l = sqrt(A[k * n + k]);
    A[k * n + k] = l;
    for (int i = k + 1; i < n; i++) A[i * n + k] /= l;
    for (int i = k + 1; i < n; i++)
      for (int j = k + 1; j <= i; j++) {
        A[i * n + j] -= A[i * n + k] * A[j * n + k];
        A[j * n + i] = A[i * n + j];
      }
  }
  const int rank = k;
  for (int i = 0; i < rank; i++) {
    double s = b[perm[i]];
    for (int j = 0; j < i; j++) s -= A[i * n + j] * y[j];
    y[i] = s / A[i * n + i];
  }
  for (int i = rank - 1; i >= 0; i--) {
    double s = y[i];
    for (int j = i + 1; j < rank; j++) s -= A[j * n + i] * y[j];
    y[i] = s / A[i * n + i];
  }
  for (int i = 0; i < rank; i++) x[perm[i]] = y[i];
  return rank;
}

// solve_psd for the couplings' rows, which are independent but for a model that couples one
// DOF twice: plain Cholesky on the lower triangle, the upper one and the diagonal (in y) kept,
// so that a pivot at solve_psd's tolerance restores A and hands it over
static void solve_coupled(sprHybrid* H, int n) {
  double* A = H->A;
  double dmax = 0;
  for (int i = 0; i < n; i++) {
    H->y[i] = A[i * n + i];
    dmax = fmax(dmax, A[i * n + i]);
  }
  const double tol = 1e-11 * dmax;
  for (int j = 0; j < n; j++) {
    double dj = A[j * n + j];
    for (int k = 0; k < j; k++) dj -= A[j * n + k] * A[j * n + k];
    if (!(dj > tol)) { // dependent rows: the pivoting solve
      for (int i = 0; i < n; i++) {
        A[i * n + i] = H->y[i];
        for (int k = 0; k < i; k++) A[i * n + k] = A[k * n + i];
      }
      solve_psd(A, H->rhs, H->lam, n, H->perm, H->y);
      return;
    }
    dj = sqrt(dj);
    A[j * n + j] = dj;
    for (int i = j + 1; i < n; i++) {
      double x = A[j * n + i]; // = A[i][j], from the upper triangle
      for (int k = 0; k < j; k++) x -= A[i * n + k] * A[j * n + k];
      A[i * n + j] = x / dj;
    }
  }
  for (int i = 0; i < n; i++) {
    double x = H->rhs[i];
    for (int k = 0; k < i; k++) x -= A[i * n + k] * H->lam[k];
    H->lam[i] = x / A[i * n + i];
  }
  for (int i = n - 1; i >= 0; i--) {
    double x = H->lam[i];
    for (int k = i + 1; k < n; k++) x -= A[k * n + i] * H->lam[k];
    H->lam[i] = x / A[i * n + i];
  }
}

// W = M^-1 J^T (by rows) and A = J W^T for nr rows; needs the evaluation's backend state
static int form_system(const sprModel* m, sprData* d, sprHybrid* H, int nr) {
  const int nv = m->nv;
  if (!H->Minv) return -1;
  if (H->fd_stale) { // the evaluation was reduced: the backend's columns need its pass first
    if (spr__backend_refresh(m, d, H->dq)) return -1;
    H->fd_stale = 0;
  }
  for (int i = 0; i < nv; i++) H->need[i] = 0;
  for (int r = 0; r < nr; r++)
    for (int i = 0; i < nv; i++)
      if (H->J[(size_t)r * nv + i] != 0) H->need[i] = 1;
  for (int k = 0; k < nv; k++)
    if (H->need[k] && spr__minv_column(m, d, k, H->Minv + (size_t)k * nv)) return -1;
  // M^-1 is symmetric: W_r[i] = sum_k M^-1[i][k] J_r[k] = sum_k column_k[i] J_r[k]
  for (int r = 0; r < nr; r++) {
    double* Wr = H->W + (size_t)r * nv;
    const double* Jr = H->J + (size_t)r * nv;
    for (int i = 0; i < nv; i++) Wr[i] = 0;
    for (int k = 0; k < nv; k++) {
      if (!H->need[k] || Jr[k] == 0) continue;
      const double* col = H->Minv + (size_t)k * nv;
      for (int i = 0; i < nv; i++) Wr[i] += col[i] * Jr[k];
    }
  }
  for (int r = 0; r < nr; r++)
    for (int s = 0; s <= r; s++) {
      const double* Jr = H->J + (size_t)r * nv;
      const double* Ws = H->W + (size_t)s * nv;
      double a = 0;
      for (int i = 0; i < nv; i++) a += Jr[i] * Ws[i];
      H->A[r * nr + s] = H->A[s * nr + r] = a;
    }
  return 0;
}

static double row_velocity(const sprModel* m, const sprHybrid* H, const sprData* d, int r) {
  const double* Jr = H->J + (size_t)r * m->nv;
  double v = 0;
  for (int i = 0; i < m->nv; i++) v += Jr[i] * d->qd[i];
  return v;
}

// The couplings alone (no point constraint) on the factored mass matrix M = L^T D L: with
// Y = L^-T J^T, A = J M^-1 J^T = Y^T D^-1 Y, each column of Y a walk up the two coupled DOFs'
// paths (listed at compile, engine/couplings.c), and the correction M^-1 J^T lambda =
// L^-1 (D^-1 Y lambda) one forward sweep; no inverse-mass column is formed.
static void couplings_factored(const sprModel* m, sprData* d, sprHybrid* H, sprRates* rates) {
  const struct sprModelPriv* P = m->priv;
  const int nv = m->nv, nr = P->ncouple;
  const int* cd = P->couple_dof;
  const int *padr = P->couple_padr, *path = P->couple_path, *par = P->dof_parent;
  const double* L = d->priv->mfac;
  const double w = H->baumgarte;
  double* Dinv = H->jv; // scratch (nv): D^-1 on the coupled paths
  for (int n = 0; n < padr[nr]; n++) Dinv[path[n]] = 1.0 / L[(size_t)path[n] * nv + path[n]];
  for (int r = 0; r < nr; r++) {
    const int f = cd[2 * r], l = cd[2 * r + 1];
    const double mult = P->couple_coef[2 * r], off = P->couple_coef[2 * r + 1];
    double* Y = H->W + (size_t)r * nv; // zero off the row's path
    double* Z = H->J + (size_t)r * nv; // D^-1 Y, on the path only
    memset(Y, 0, (size_t)nv * sizeof(double));
    Y[f] = 1;
    Y[l] -= mult;
    for (int n = padr[r]; n < padr[r + 1]; n++) {
      const int k = path[n];
      const double yk = Y[k];
      Z[k] = yk * Dinv[k];
      if (yk == 0) continue;
      const double* Lk = L + (size_t)k * nv;
      for (int a = par[k]; a >= 0; a = par[a]) Y[a] -= Lk[a] * yk;
    }
    for (int q = 0; q <= r; q++) {
      const double* Yq = H->W + (size_t)q * nv;
      double s = 0;
      for (int n = padr[r]; n < padr[r + 1]; n++) s += Z[path[n]] * Yq[path[n]];
      H->A[r * nr + q] = H->A[q * nr + r] = s;
    }
    double a = d->qdd[f] - mult * d->qdd[l];
    if (w > 0) {
      const double perr = d->q[m->jnt_qadr[m->dof_joint[f]]] - mult * d->q[m->jnt_qadr[m->dof_joint[l]]] - off;
      a += 2 * w * (d->qd[f] - mult * d->qd[l]) + w * w * perr;
    }
    H->rhs[r] = -a;
  }
  solve_coupled(H, nr);
  memset(H->qfrc, 0, (size_t)nv * sizeof(double));
  for (int c = 0; c < SPR_MAX_CONSTRAINTS; c++) v3_set(H->con[c].force, 0, 0, 0);
  double* x = H->W + (size_t)nr * nv; // a free row (R > ncouple)
  memset(x, 0, (size_t)nv * sizeof(double));
  for (int r = 0; r < nr; r++) {
    H->qfrc[cd[2 * r]] += H->lam[r];
    H->qfrc[cd[2 * r + 1]] -= P->couple_coef[2 * r] * H->lam[r];
    const double* Z = H->J + (size_t)r * nv;
    for (int n = padr[r]; n < padr[r + 1]; n++) x[path[n]] += Z[path[n]] * H->lam[r];
  }
  for (int i = 0; i < nv; i++) { // x := L^-1 x
    const double* Li = L + (size_t)i * nv;
    for (int j = par[i]; j >= 0; j = par[j]) x[i] -= Li[j] * x[j];
  }
  double Pw = 0;
  for (int i = 0; i < nv; i++) {
    d->qdd[i] += x[i];
    Pw += H->qfrc[i] * d->qd[i];
  }
  rates->P_applied += Pw; // the work of constraint forces: zero but for drift
  H->have_qfrc = 1;
}

// The couplings alone with a backend that applies M^-1 to a vector: W_r = M^-1 J_r^T at the
// coupled DOFs, one pass per row (not per DOF), A_rq = J_r W_q from the two entries J_r names,
// and the correction M^-1 J^T lambda one full pass. -1 if a pass failed.
static int couplings_rows(const sprModel* m, sprData* d, sprHybrid* H, sprRates* rates) {
  const struct sprModelPriv* P = m->priv;
  const int nv = m->nv, nr = P->ncouple;
  const int* cd = P->couple_dof;
  const double* cc = P->couple_coef;
  const double w = H->baumgarte;
  double* x = H->W + (size_t)nr * nv; // a free row (R > ncouple)
  memset(x, 0, (size_t)nv * sizeof(double));
  for (int r = 0; r < nr; r++) {
    const int f = cd[2 * r], l = cd[2 * r + 1];
    double* Wr = H->W + (size_t)r * nv;
    x[f] = 1;
    x[l] -= cc[2 * r];
    const int bad = spr__minv_apply(m, d, x, 1, Wr);
    x[f] = x[l] = 0;
    if (bad) return -1;
  }
  for (int r = 0; r < nr; r++) {
    const int f = cd[2 * r], l = cd[2 * r + 1];
    const double mult = cc[2 * r];
    for (int q = 0; q <= r; q++) {
      const double* Wq = H->W + (size_t)q * nv;
      H->A[r * nr + q] = H->A[q * nr + r] = Wq[f] - mult * Wq[l];
    }
    double a = d->qdd[f] - mult * d->qdd[l];
    if (w > 0) {
      const double perr =
          d->q[m->jnt_qadr[m->dof_joint[f]]] - mult * d->q[m->jnt_qadr[m->dof_joint[l]]] - cc[2 * r + 1];
      a += 2 * w * (d->qd[f] - mult * d->qd[l]) + w * w * perr;
    }
    H->rhs[r] = -a;
  }
  solve_coupled(H, nr);
  memset(H->qfrc, 0, (size_t)nv * sizeof(double));
  for (int c = 0; c < SPR_MAX_CONSTRAINTS; c++) v3_set(H->con[c].force, 0, 0, 0);
  for (int r = 0; r < nr; r++) {
    H->qfrc[cd[2 * r]] += H->lam[r];
    H->qfrc[cd[2 * r + 1]] -= cc[2 * r] * H->lam[r];
  }
  if (spr__minv_apply(m, d, H->qfrc, 0, x)) return -1;
  double Pw = 0;
  for (int i = 0; i < nv; i++) {
    d->qdd[i] += x[i];
    Pw += H->qfrc[i] * d->qd[i];
  }
  rates->P_applied += Pw; // the work of constraint forces: zero but for drift
  H->have_qfrc = 1;
  return 0;
}

// ---------------------------------------------------------------- follower elimination
//
// With qd = G qd_r (engine/couplings.c) and the couplings linear, qdd = G qdd_r exactly, and the
// coupled dynamics are the reduced system G^T M G qdd_r = G^T (tau - C), M with armature from
// the CRBA and C (Coriolis, gravity, the body wrenches) from Newton-Euler at qdd = 0, both on the
// evaluated poses. G holds one gain per DOF, so G^T M G is a scatter-add of M's entries along
// the DOF tree, factored along its own elimination tree. This replaces the backend's
// articulated-body pass: one mass-matrix pass in place of a forward-dynamics pass plus one.
// The state stays full: the integrators are linear in qdd, so a consistent state stays
// consistent to round-off. The coupling force M qdd + C - tau (at the coupled DOFs; zero
// elsewhere) is kept as the rows' J^T lambda is, for spr_constraint_qfrc and the ledger.

int spr__couplings_reduced(const sprModel* m, sprData* d, sprRates* rates) {
  sprHybrid* H = hyb(d);
  const struct sprModelPriv* P = m->priv;
  if (!P->reduced || !H || !H->Mr || H->ncon > 0 || H->baumgarte > 0) return 1;
  const int nv = m->nv, nr = P->nred;
  const int *par = P->dof_parent, *rpar = P->red_parent, *ro = P->red_of;
  const double* g = P->red_gain;
  const double* tau = d->priv->tau;
  double *M = H->Mf, *Mr = H->Mr, *c = H->cb, *br = H->br;
  spr__crba_bias_poses(m, d->body_xpos, d->body_xrot, d->body_omega, d->qd, d->priv->xfrc, M, c, H->rwork);
  // clear what the factorisation reads: each row's diagonal and its elimination-tree path
  for (int a = 0; a < nr; a++) {
    double* Ra = Mr + (size_t)a * nr;
    Ra[a] = 0;
    for (int b = rpar[a]; b >= 0; b = rpar[b]) Ra[b] = 0;
    br[a] = 0;
  }
  for (int k = 0; k < nv; k++) {
    const int a = ro[k];
    const double gk = g[k];
    double* Mk = M + (size_t)k * nv;
    Mk[k] += m->dof_armature[k];
    br[a] += gk * (tau[k] - c[k]);
    Mr[(size_t)a * nr + a] += gk * gk * Mk[k];
    for (int j = par[k]; j >= 0; j = par[j]) {
      const int b = ro[j];
      const double v = gk * g[j] * Mk[j];
      if (a == b)
        Mr[(size_t)a * nr + a] += 2 * v;
      else if (a > b)
        Mr[(size_t)a * nr + b] += v;
      else
        Mr[(size_t)b * nr + a] += v;
    }
  }
  // LTDL along the reduced elimination tree; a pivot that is not positive (a diverging state)
  // hands over to the ordinary path, which propagates it
  if (spr__ltdl_factor(Mr, rpar, nr)) return 1;
  spr__ltdl_solve(Mr, rpar, nr, br, nr - 1);
  for (int k = 0; k < nv; k++) d->qdd[k] = g[k] * br[ro[k]];
  // the coupling force M qdd + C - tau at the coupled DOFs (y = M qdd in H->dq)
  double* y = H->dq;
  for (int k = 0; k < nv; k++) y[k] = M[(size_t)k * nv + k] * d->qdd[k];
  for (int k = 0; k < nv; k++) {
    const double* Mk = M + (size_t)k * nv;
    for (int j = par[k]; j >= 0; j = par[j]) {
      y[k] += Mk[j] * d->qdd[j];
      y[j] += Mk[j] * d->qdd[k];
    }
  }
  memset(H->qfrc, 0, (size_t)nv * sizeof(double));
  for (int cpl = 0; cpl < 2 * P->ncouple; cpl++) {
    const int k = P->couple_dof[cpl];
    H->qfrc[k] = y[k] + c[k] - tau[k];
  }
  double Pw = 0;
  for (int k = 0; k < nv; k++) Pw += H->qfrc[k] * d->qd[k];
  rates->P_applied += Pw; // the work of the coupling forces: zero but for drift
  for (int i = 0; i < SPR_MAX_CONSTRAINTS; i++) v3_set(H->con[i].force, 0, 0, 0);
  H->have_qfrc = 1;
  H->fd_stale = 1;
  return 0;
}

int spr__constraints_apply(const sprModel* m, sprData* d, sprRates* rates) {
  sprHybrid* H = hyb(d);
  if (!H) return 0;
  H->fd_stale = 0; // the ordinary path: the backend's pass is this evaluation's
  const int nv = m->nv;
  if (!has_rows(m, H)) {
    if (H->have_qfrc) memset(H->qfrc, 0, (size_t)nv * sizeof(double));
    H->have_qfrc = 0;
    return 0;
  }
  if (H->ncon == 0 && spr__mass_factor_current(m, d)) {
    couplings_factored(m, d, H, rates);
    return 0;
  }
  if (H->ncon == 0 && m->priv->backend->minv_apply) return couplings_rows(m, d, H, rates);
  const int nr = build_rows(m, d, H);
  if (form_system(m, d, H, nr)) return -1;
  const double w = H->baumgarte;
  for (int r = 0; r < nr; r++) {
    const double* Jr = H->J + (size_t)r * nv;
    double a = H->bias[r];
    for (int i = 0; i < nv; i++) a += Jr[i] * d->qdd[i];
    if (w > 0) {
      a += 2 * w * row_velocity(m, H, d, r);
      if (isfinite(H->perr[r])) a += w * w * H->perr[r];
    }
    H->rhs[r] = -a;
  }
  solve_psd(H->A, H->rhs, H->lam, nr, H->perm, H->y);
  memset(H->qfrc, 0, (size_t)nv * sizeof(double));
  for (int c = 0; c < SPR_MAX_CONSTRAINTS; c++) v3_set(H->con[c].force, 0, 0, 0);
  for (int r = 0; r < nr; r++) {
    const double l = H->lam[r];
    const double* Wr = H->W + (size_t)r * nv;
    const double* Jr = H->J + (size_t)r * nv;
    for (int i = 0; i < nv; i++) {
      d->qdd[i] += Wr[i] * l;
      H->qfrc[i] += Jr[i] * l;
    }
    if (H->rcon[r] >= 0) v3_addscl(H->con[H->rcon[r]].force, H->dir + 3 * r, l);
  }
  double P = 0;
  for (int i = 0; i < nv; i++) P += H->qfrc[i] * d->qd[i];
  rates->P_applied += P; // the work of constraint forces: zero but for drift
  H->have_qfrc = 1;
  return 0;
}

// ---------------------------------------------------------------- public API

sprConstraintDef spr_constraint_def_default(void) {
  sprConstraintDef c;
  memset(&c, 0, sizeof c);
  c.type = SPR_CONSTRAINT_PIN;
  c.body = SPR_NONE;
  c.anchor[0] = c.anchor[1] = c.anchor[2] = NAN;
  return c;
}

int spr_constraint_add(const sprModel* m, sprData* d, const sprConstraintDef* def) {
  sprHybrid* H = hyb(d);
  // a data call: the reason goes into d->error (or the log, without a data)
  char* err = d ? d->error : NULL;
  const size_t errsz = d ? sizeof d->error : 0;
  if (!m || !H || !def) {
    spr__fail(err, errsz, SPR_ERR_INVALID, "spr_constraint_add: model, data and definition must not be NULL");
    return SPR_NONE;
  }
  if (m->priv->npresc > 0) {
    spr__err(err, errsz, "model '%s' has prescribed joints: point constraints cannot be combined with them", m->name);
    return SPR_NONE;
  }
  if (def->body < 0 || def->body >= m->nbody) {
    spr__err(err, errsz, "constraint body %d does not exist (the model has %d bodies)", def->body, m->nbody);
    return SPR_NONE;
  }
  if (!v3_finite(def->pos)) {
    spr__err(err, errsz, "constraint point on body '%s' is not finite", m->body_name[def->body]);
    return SPR_NONE;
  }
  if (def->type == SPR_CONSTRAINT_ROLL && (!(def->radius > 0) || !isfinite(def->radius) || m->nv > 64)) {
    spr__err(err, errsz,
             "rolling constraint on body '%s': radius %g must be positive and finite (and the model at most 64 DOFs)",
             m->body_name[def->body], def->radius);
    return SPR_NONE;
  }
  if (def->type != SPR_CONSTRAINT_PIN && def->type != SPR_CONSTRAINT_ROLL) {
    spr__err(err, errsz, "unknown constraint type %d", (int)def->type);
    return SPR_NONE;
  }
  if (def->axes < 0 || def->axes > 7) {
    spr__err(err, errsz, "constraint axes %d: use bits 1 (x), 2 (y), 4 (z)", def->axes);
    return SPR_NONE;
  }
  // the inverse-mass columns (nv x nv) only once a constraint needs them: set-up stays O(n)
  if (!H->Minv && !(H->Minv = calloc((size_t)m->nv * (size_t)m->nv + 1, sizeof(double)))) {
    spr__err(err, errsz, "out of memory (%d DOFs)", m->nv);
    return SPR_NONE;
  }
  int c = 0;
  while (c < SPR_MAX_CONSTRAINTS && H->con[c].used) c++;
  if (c == SPR_MAX_CONSTRAINTS) {
    spr__err(err, errsz, "the data already holds %d constraints", SPR_MAX_CONSTRAINTS);
    return SPR_NONE;
  }
  sprStatus st = spr__ensure(m, d);
  if (st != SPR_OK) {
    spr__err(err, errsz, "%s", d->error);
    return SPR_NONE;
  }
  sprCon* k = &H->con[c];
  memset(k, 0, sizeof *k);
  k->used = 1;
  snprintf(k->name, sizeof k->name, "%s", def->name ? def->name : "");
  k->type = def->type;
  k->body = def->body;
  v3_copy(k->pos, def->pos);
  k->axes = def->axes ? def->axes : 7;
  k->radius = def->radius;
  double P[3];
  point_world(d, def->body, def->pos, P);
  for (int a = 0; a < 3; a++) k->anchor[a] = isnan(def->anchor[a]) ? P[a] : def->anchor[a];
  H->ncon++;
  d->priv->valid = 0;
  return c;
}

sprStatus spr_constraint_remove(sprData* d, int c) {
  sprHybrid* H = hyb(d);
  if (!H || c < 0 || c >= SPR_MAX_CONSTRAINTS || !H->con[c].used)
    return SPR__FAIL(d, SPR_ERR_INVALID, "spr_constraint_remove: %s",
                     !H ? "data is NULL" : "no active constraint has this id");
  H->con[c].used = 0;
  H->ncon--;
  d->priv->valid = 0;
  return SPR_OK;
}

void spr_constraint_clear(sprData* d) {
  sprHybrid* H = hyb(d);
  if (!H) return;
  if (H->ncon) d->priv->valid = 0;
  for (int c = 0; c < SPR_MAX_CONSTRAINTS; c++) H->con[c].used = 0;
  H->ncon = 0;
}

int spr_constraint_count(const sprData* d) {
  const sprHybrid* H = hyb(d);
  return H ? H->ncon : 0;
}

int spr_constraint_active(const sprData* d, int c) {
  const sprHybrid* H = hyb(d);
  return H && c >= 0 && c < SPR_MAX_CONSTRAINTS && H->con[c].used;
}

sprStatus spr_constraint_set_baumgarte(sprData* d, double omega) {
  sprHybrid* H = hyb(d);
  if (!H || !(omega >= 0) || !isfinite(omega))
    return SPR__FAIL(d, SPR_ERR_INVALID, "spr_constraint_set_baumgarte: %s",
                     !H ? "data is NULL" : "omega must be finite and >= 0 (1/s)");
  H->baumgarte = omega;
  d->priv->valid = 0;
  return SPR_OK;
}

sprStatus spr_constraint_force(const sprModel* m, sprData* d, int c, double force[3]) {
  sprHybrid* H = hyb(d);
  if (!m || !H || !force || !spr_constraint_active(d, c))
    return SPR__FAIL(d, SPR_ERR_INVALID, "spr_constraint_force: %s",
                     !m || !H || !force ? "model, data or output is NULL" : "no active constraint has this id");
  sprStatus st = spr__ensure(m, d);
  if (st != SPR_OK) return st;
  v3_copy(force, H->con[c].force);
  return SPR_OK;
}

sprStatus spr_constraint_qfrc(const sprModel* m, sprData* d, double* qfrc) {
  sprHybrid* H = hyb(d);
  if (!m || !H || !qfrc) return SPR__FAIL(d, SPR_ERR_INVALID, "spr_constraint_qfrc: model, data or output is NULL");
  sprStatus st = spr__ensure(m, d);
  if (st != SPR_OK) return st;
  memcpy(qfrc, H->qfrc, (size_t)m->nv * sizeof(double));
  return SPR_OK;
}

sprStatus spr_constraint_impulse(const sprData* d, int c, double impulse[3]) {
  const sprHybrid* H = hyb(d);
  if (!H || !impulse || c < 0 || c >= SPR_MAX_CONSTRAINTS)
    return spr__fail(NULL, 0, SPR_ERR_INVALID, "spr_constraint_impulse: %s",
                     !H || !impulse ? "data or output is NULL" : "constraint id out of range");
  v3_copy(impulse, H->con[c].impulse);
  return SPR_OK;
}

void spr_constraint_drift(const sprModel* m, sprData* d, double* pos, double* vel) {
  double ep = 0, ev = 0;
  sprHybrid* H = hyb(d);
  if (!m || !H) {
    SPR__FAIL(d, SPR_ERR_INVALID, "spr_constraint_drift: model or data is NULL");
    ep = ev = NAN;
  } else if (has_rows(m, H) && spr__ensure(m, d) != SPR_OK) {
    ep = ev = NAN; // the evaluation's message is in d->error
  } else if (has_rows(m, H)) {
    const int nr = build_rows(m, d, H);
    for (int r = 0; r < nr; r++) {
      if (isfinite(H->perr[r])) ep = fmax(ep, fabs(H->perr[r]));
      ev = fmax(ev, fabs(row_velocity(m, H, d, r)));
    }
  }
  if (pos) *pos = ep;
  if (vel) *vel = ev;
}

// kinetic energy of the bodies and armature (the part an impulse changes)
static double kinetic(const sprModel* m, sprData* d) {
  sprEnergy e;
  spr_energy(m, d, &e);
  return e.kinetic;
}

// the plastic projection of the velocities onto the active rows; KE lost goes to the ledger
static sprStatus velocity_projection(const sprModel* m, sprData* d, sprImpact* out) {
  sprHybrid* H = hyb(d);
  const int nv = m->nv;
  sprStatus st = spr__evaluate(m, d, 0); // also re-synchronises the backend (e.g. after a copy)
  if (st != SPR_OK) return st;
  const double K0 = kinetic(m, d);
  const int nr = build_rows(m, d, H);
  if (form_system(m, d, H, nr))
    return SPR__FAIL(d, SPR_ERR_BACKEND, "spr_impact: the inverse-mass columns failed at t = %.9g s", d->time);
  for (int r = 0; r < nr; r++) H->rhs[r] = -row_velocity(m, H, d, r);
  const int rank = solve_psd(H->A, H->rhs, H->lam, nr, H->perm, H->y);
  for (int c = 0; c < SPR_MAX_CONSTRAINTS; c++) v3_set(H->con[c].impulse, 0, 0, 0);
  for (int r = 0; r < nr; r++) {
    const double* Wr = H->W + (size_t)r * nv;
    for (int i = 0; i < nv; i++) d->qd[i] += Wr[i] * H->lam[r];
    if (H->rcon[r] >= 0) v3_addscl(H->con[H->rcon[r]].impulse, H->dir + 3 * r, H->lam[r]);
  }
  st = spr__evaluate(m, d, 0);
  if (st != SPR_OK) return st;
  const double K1 = kinetic(m, d);
  d->priv->quad[SPR__Q_DISS_GROUND] += K0 - K1; // plastic impact with the ground: ground dissipation
  if (out) {
    out->kinetic_before = K0;
    out->kinetic_after = K1;
    out->dissipated = K0 - K1;
    out->rows = nr;
    out->rank = rank;
    double res = 0;
    const int nr1 = build_rows(m, d, H);
    for (int r = 0; r < nr1; r++) res = fmax(res, fabs(row_velocity(m, H, d, r)));
    out->residual = res;
  }
  return SPR_OK;
}

sprStatus spr_impact(const sprModel* m, sprData* d, sprImpact* out) {
  sprHybrid* H = hyb(d);
  if (out) memset(out, 0, sizeof *out);
  if (!m || !H) return SPR__FAIL(d, SPR_ERR_INVALID, "spr_impact: model or data is NULL");
  if (H->ncon == 0) {
    snprintf(d->error, sizeof d->error, "spr_impact: no constraint is active");
    return SPR_ERR_INVALID;
  }
  return velocity_projection(m, d, out);
}

sprStatus spr_constraint_project(const sprModel* m, sprData* d, double tol, int maxit) {
  sprHybrid* H = hyb(d);
  if (!m || !H || !(tol > 0))
    return SPR__FAIL(d, SPR_ERR_INVALID, "spr_constraint_project: %s",
                     !m || !H ? "model or data is NULL" : "tol must be > 0");
  if (!has_rows(m, H)) return SPR_OK;
  const int nv = m->nv;
  for (int it = 0; it < maxit; it++) {
    sprStatus st = spr__evaluate(m, d, 0);
    if (st != SPR_OK) return st;
    int nr = build_rows(m, d, H);
    // keep the holonomic rows only
    int nh = 0;
    double emax = 0;
    for (int r = 0; r < nr; r++) {
      if (!isfinite(H->perr[r])) continue;
      if (nh != r) {
        memcpy(H->J + (size_t)nh * nv, H->J + (size_t)r * nv, (size_t)nv * sizeof(double));
        H->perr[nh] = H->perr[r];
        H->rcon[nh] = H->rcon[r];
        v3_copy(H->dir + 3 * nh, H->dir + 3 * r);
      }
      emax = fmax(emax, fabs(H->perr[nh]));
      nh++;
    }
    if (emax <= tol || nh == 0) break;
    if (form_system(m, d, H, nh))
      return SPR__FAIL(d, SPR_ERR_BACKEND, "spr_constraint_project: the inverse-mass columns failed at t = %.9g s",
                       d->time);
    for (int r = 0; r < nh; r++) H->rhs[r] = -H->perr[r];
    solve_psd(H->A, H->rhs, H->lam, nh, H->perm, H->y);
    for (int i = 0; i < nv; i++) H->dq[i] = 0;
    for (int r = 0; r < nh; r++)
      for (int i = 0; i < nv; i++) H->dq[i] += H->W[(size_t)r * nv + i] * H->lam[r];
    spr__integrate_q(m, d->q, H->dq, 1.0, d->q);
  }
  return velocity_projection(m, d, NULL);
}
