/* sprung — engine/step.c: one evaluation of the whole model, and the integrators.
 *
 * An evaluation computes, at the current state: kinematics (backend), joint passive forces,
 * contact forces, actuator torques and internal derivatives, applied inputs, gravity, the
 * backend's forward dynamics, the exact armature correction, the prescribed-motion solve, the
 * forces of active point constraints (engine/constraints.c) and the actuators' post pass.
 * Each step ends with an evaluation at the new state, which (a) applies the contacts' discrete
 * stick-slip transitions exactly once per step and (b) is reused as the first stage of the next
 * step, so after spr_step every computed quantity in sprData belongs to the state it holds. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "contact_priv.h"
#include "mathx.h"

static void write_stamp(const sprModel* m, const sprData* d, double* st) {
  double* p = st;
  *p++ = d->time;
  memcpy(p, d->q, (size_t)m->nq * sizeof(double));
  p += m->nq;
  memcpy(p, d->qd, (size_t)m->nv * sizeof(double));
  p += m->nv;
  memcpy(p, d->x, (size_t)m->nx * sizeof(double));
  p += m->nx;
  memcpy(p, d->xd, (size_t)m->nx * sizeof(double));
  p += m->nx;
  memcpy(p, d->s, (size_t)m->ns * sizeof(double));
  p += m->ns;
  memcpy(p, d->qfrc_applied, (size_t)m->nv * sizeof(double));
  p += m->nv;
  memcpy(p, d->xfrc_applied, (size_t)6 * m->nbody * sizeof(double));
}

// 0: cache current; 1: only inputs changed; 2: state changed
static int stamp_diff(const sprModel* m, const sprData* d) {
  if (!d->priv->valid) return 2;
  const double* st = d->priv->stamp;
  const double* p = st;
  if (p[0] != d->time) return 2;
  p++;
#define CMP(arr, n) \
  do { \
    if ((n) > 0 && memcmp(p, (arr), (size_t)(n) * sizeof(double)) != 0) return 2; \
    p += (n); \
  } while (0)
  CMP(d->q, m->nq);
  CMP(d->qd, m->nv);
  CMP(d->x, m->nx);
  CMP(d->xd, m->nx);
  CMP(d->s, m->ns);
#undef CMP
  if (m->nv && memcmp(p, d->qfrc_applied, (size_t)m->nv * sizeof(double)) != 0) return 1;
  p += m->nv;
  if (memcmp(p, d->xfrc_applied, (size_t)6 * m->nbody * sizeof(double)) != 0) return 1;
  return 0;
}

// Two ways to the armature and prescribed-motion corrections; the model picks one at compile
// time (sprModelPriv.dense_minv, engine/compile.c). Both leave the backend's articulated-body
// pass as the forward dynamics, qdd0 = M0^-1 (tau - bias) with M0 the mass matrix WITHOUT
// armature A, and correct it; the constraint solve takes its columns of (M0 + A)^-1 from the
// same source (spr__minv_column).
//  - dense: M0 from sprung's composite rigid-body algorithm (engine/rbd.c), M0 + A factored
//    once per evaluation, every column a pair of triangular solves along the DOF tree.
//  - backend columns: each column of M0^-1 is one backend pass (O(nv)), Woodbury adds A.

// ---- dense: factor M0 + A = L^T D L along the DOF tree (Featherstone's LTDL; L unit lower
// triangular, stored below the diagonal, D on it). With par the DOF parents, L has M's
// sparsity, so the factorisation costs sum over DOFs of depth^2 / 2 and a solve 2 x sum of
// depths (a chain is the dense worst case: nv^3 / 6 and nv^2).
int spr__ltdl_factor(double* H, const int* par, int n) {
  for (int k = n - 1; k >= 0; k--) {
    double* Hk = H + (size_t)k * n;
    if (!(Hk[k] > 0)) return -1; // not finite (a diverging state) or not positive definite
    for (int i = par[k]; i >= 0; i = par[i]) {
      const double a = Hk[i] / Hk[k];
      double* Hi = H + (size_t)i * n;
      for (int j = i; j >= 0; j = par[j]) Hi[j] -= Hk[j] * a;
      Hk[i] = a;
    }
  }
  return 0;
}

// b := M^-1 b from the factor, given b[k] = 0 for k > top
void spr__ltdl_solve(const double* H, const int* par, int n, double* b, int top) {
  for (int i = top; i >= 0; i--) {
    const double* Hi = H + (size_t)i * n;
    for (int j = par[i]; j >= 0; j = par[j]) b[j] -= Hi[j] * b[i];
  }
  for (int i = 0; i < n; i++) b[i] /= H[(size_t)i * n + i];
  for (int i = 0; i < n; i++) {
    const double* Hi = H + (size_t)i * n;
    for (int j = par[i]; j >= 0; j = par[j]) b[i] -= Hi[j] * b[j];
  }
}

// ---- sparse work on the factor for the joint couplings (engine/constraints.c): a coupling row
// J = e_f - mult e_l touches f, l and their ancestors along the DOF tree, so L^-T J and the
// products of two such vectors walk those two paths only. Merged walk, deepest index first.
static inline int pair_next(int* i, int* j, const int* par) {
  const int k = *i > *j ? *i : *j;
  if (k < 0) return -1;
  if (*i == k) *i = par[k];
  if (*j == k) *j = par[k];
  return k;
}

int spr__mass_factor_current(const sprModel* m, const sprData* d) { return m->priv->dense_minv && d->priv->mfac_valid; }

void spr__mass_half_pair(const sprModel* m, const sprData* d, double* b, int i, int j) {
  const double* H = d->priv->mfac;
  const int* par = m->priv->dof_parent;
  const size_t n = (size_t)m->nv;
  for (int k; (k = pair_next(&i, &j, par)) >= 0;) {
    const double* Hk = H + (size_t)k * n;
    const double bk = b[k];
    for (int a = par[k]; a >= 0; a = par[a]) b[a] -= Hk[a] * bk;
  }
}

double spr__mass_dot_pair(const sprModel* m, const sprData* d, const double* x, const double* y, int i, int j) {
  const double* H = d->priv->mfac;
  const int* par = m->priv->dof_parent;
  const size_t n = (size_t)m->nv;
  double s = 0;
  for (int k; (k = pair_next(&i, &j, par)) >= 0;) s += x[k] * y[k] / H[(size_t)k * n + k];
  return s;
}

void spr__mass_solve(const sprModel* m, const sprData* d, double* b) {
  spr__ltdl_solve(d->priv->mfac, m->priv->dof_parent, m->nv, b, m->nv - 1);
}

// M0 from the evaluated body poses (the backend's kinematics at this q)
static int mass_factor(const sprModel* m, sprData* d) {
  struct sprDataPriv* p = d->priv;
  const int nv = m->nv;
  spr__crba_poses(m, d->body_xpos, d->body_xrot, p->mfac, p->crb_work);
  for (int k = 0; k < nv; k++) p->mfac[(size_t)k * nv + k] += m->dof_armature[k];
  if (spr__ltdl_factor(p->mfac, m->priv->dof_parent, nv)) return -1;
  p->mfac_valid = 1;
  return 0;
}

// column dof of (M0 + A)^-1 from the factor
static void dense_column(const sprModel* m, const sprData* d, int dof, double* out) {
  memset(out, 0, (size_t)m->nv * sizeof(double));
  out[dof] = 1.0;
  spr__ltdl_solve(d->priv->mfac, m->priv->dof_parent, m->nv, out, dof);
}

// (M0 + A) qdd = M0 qdd0 = tau - bias: qdd = qdd0 - (M0 + A)^-1 A qdd0, one solve
static void dense_armature(const sprModel* m, sprData* d) {
  struct sprModelPriv* mp = m->priv;
  struct sprDataPriv* p = d->priv;
  const int nv = m->nv, na = mp->narm;
  if (na == 0) return;
  double* y = p->mvec;
  memset(y, 0, (size_t)nv * sizeof(double));
  for (int a = 0; a < na; a++) y[mp->arm_dof[a]] = m->dof_armature[mp->arm_dof[a]] * d->qdd[mp->arm_dof[a]];
  spr__ltdl_solve(p->mfac, mp->dof_parent, nv, y, mp->arm_dof[na - 1]);
  for (int k = 0; k < nv; k++) d->qdd[k] -= y[k];
}

// ---- backend columns: exact reflected inertia by Woodbury. With the k armature DOFs P and
// W = M0^-1 P (k backend columns), (M0 + P A P^T)^-1 M0 v = v - W A y with (I + P^T W A) y = P^T v.
// Applied to qdd0 = M0^-1 tau it gives the accelerations; applied to a column of M0^-1 it gives
// the armature-corrected column. The columns must be current (load_armature).
static int load_armature(const sprModel* m, sprData* d) {
  struct sprModelPriv* mp = m->priv;
  for (int a = 0; a < mp->narm; a++)
    if (mp->backend->minv_column(d->priv->be, m, mp->arm_dof[a], d->priv->minv + (size_t)a * m->nv)) return -1;
  return 0;
}

static int armature_apply(const sprModel* m, sprData* d, double* v) {
  struct sprModelPriv* mp = m->priv;
  struct sprDataPriv* p = d->priv;
  const int na = mp->narm, nv = m->nv;
  if (na == 0) return 0;
  for (int a = 0; a < na; a++) {
    for (int b = 0; b < na; b++)
      p->armA[a * na + b] = (a == b) + p->minv[(size_t)b * nv + mp->arm_dof[a]] * m->dof_armature[mp->arm_dof[b]];
    p->army[a] = v[mp->arm_dof[a]];
  }
  if (lin_solve(p->armA, p->army, na)) return -1;
  for (int b = 0; b < na; b++) {
    double f = m->dof_armature[mp->arm_dof[b]] * p->army[b];
    const double* col = p->minv + (size_t)b * nv;
    for (int k = 0; k < nv; k++) v[k] -= col[k] * f;
  }
  return 0;
}

// the armature correction of qdd0 in d->qdd, by the model's path. A state where the factor
// fails (non-finite: a diverging step) takes the backend columns, which propagate what they
// get to qdd for the divergence check to name, as before the dense path existed.
static int armature_correct(const sprModel* m, sprData* d) {
  if (m->priv->dense_minv && mass_factor(m, d) == 0) {
    dense_armature(m, d);
    return 0;
  }
  return load_armature(m, d) || armature_apply(m, d, d->qdd);
}

int spr__backend_refresh(const sprModel* m, sprData* d, double* scratch) {
  struct sprDataPriv* p = d->priv;
  if (m->priv->backend->forward_dynamics(p->be, m, p->tau, p->xfrc, scratch)) return -1;
  return m->priv->dense_minv ? 0 : load_armature(m, d); // the dense path loads its own when needed
}

// Armature-corrected column dof of (M0 + A)^-1 at the state of the last evaluation, for the
// constraint solve and the impact map (engine/constraints.c): from the evaluation's factor when
// it is current, else the backend's column and Woodbury.
int spr__minv_column(const sprModel* m, sprData* d, int dof, double* out) {
  if (m->priv->dense_minv && d->priv->mfac_valid) {
    dense_column(m, d, dof, out);
    return 0;
  }
  if (m->priv->dense_minv && load_armature(m, d)) return -1; // the dense path leaves minv unloaded
  if (m->priv->backend->minv_column(d->priv->be, m, dof, out)) return -1;
  return armature_apply(m, d, out);
}

// (M0 + A)^-1 tau at the state of the last evaluation: from the factor when it is current, else
// from the backend's minv_apply (and Woodbury); -1 if the backend has none. coupled: only the
// entries at the DOFs the couplings name are needed.
int spr__minv_apply(const sprModel* m, sprData* d, const double* tau, int coupled, double* out) {
  if (spr__mass_factor_current(m, d)) {
    memcpy(out, tau, (size_t)m->nv * sizeof(double));
    spr__mass_solve(m, d, out);
    return 0;
  }
  const sprBackendClass* be = m->priv->backend;
  if (!be->minv_apply) return -1;
  if (m->priv->dense_minv && load_armature(m, d)) return -1; // the dense path leaves minv unloaded
  if (m->priv->narm) coupled = 0;                            // Woodbury mixes every armature DOF's entry in
  if (be->minv_apply(d->priv->be, m, tau, coupled, out)) return -1;
  return armature_apply(m, d, out);
}

// Prescribed joints: the accelerations are qdd = qdd0 + W lambda with W the (armature-corrected)
// inverse-mass columns of the prescribed DOFs; lambda, the force that realises the prescribed
// accelerations, solves W_pp lambda = qdd_des - qdd0_p.
static int prescribe(const sprModel* m, sprData* d, sprRates* r) {
  struct sprModelPriv* mp = m->priv;
  struct sprDataPriv* p = d->priv;
  const int np = mp->npresc, nv = m->nv;
  memset(d->qfrc_prescribed, 0, (size_t)nv * sizeof(double));
  d->prescribed_residual = 0;
  if (np == 0) return 0;
  for (int i = 0; i < np; i++)
    if (spr__minv_column(m, d, mp->presc_dof[i], p->pW + (size_t)i * nv)) return -1;
  double des[SPR__MAX_PRESCRIBED];
  for (int i = 0; i < np; i++) des[i] = p->pb[i];
  for (int i = 0; i < np; i++) {
    for (int j = 0; j < np; j++) p->pA[i * np + j] = p->pW[(size_t)j * nv + mp->presc_dof[i]];
    p->pb[i] = des[i] - d->qdd[mp->presc_dof[i]];
  }
  if (lin_solve(p->pA, p->pb, np)) return -1;
  for (int j = 0; j < np; j++) {
    const double* col = p->pW + (size_t)j * nv;
    for (int k = 0; k < nv; k++) d->qdd[k] += col[k] * p->pb[j];
    d->qfrc_prescribed[mp->presc_dof[j]] = p->pb[j];
    r->P_applied += p->pb[j] * d->qd[mp->presc_dof[j]];
  }
  for (int i = 0; i < np; i++)
    d->prescribed_residual = fmax(d->prescribed_residual, fabs(d->qdd[mp->presc_dof[i]] - des[i]));
  return 0;
}

// put prescribed joints where their trajectory says at the current time; keep the desired
// accelerations for prescribe()
void spr__prescribed_state(const sprModel* m, sprData* d) {
  struct sprModelPriv* mp = m->priv;
  for (int i = 0; i < mp->npresc; i++) {
    int dof = mp->presc_dof[i];
    double q, qd, qdd;
    mp->presc_fn[i](d->time, mp->presc_user[i], &q, &qd, &qdd);
    d->q[m->jnt_qadr[m->dof_joint[dof]]] = q;
    d->qd[dof] = qd;
    d->priv->pb[i] = qdd;
  }
}

sprStatus spr__evaluate(const sprModel* m, sprData* d, int update_modes) {
  struct sprDataPriv* p = d->priv;
  const sprBackendClass* be = m->priv->backend;
  const int nb = m->nbody, nv = m->nv;
  p->mfac_valid = 0;
  if (m->priv->npresc) spr__prescribed_state(m, d);
  be->set_state(p->be, m, d->q, d->qd);
  be->kinematics(p->be, m, d->body_xpos, d->body_xrot, d->body_xcom, d->body_omega, d->body_vcom);

  sprRates r;
  memset(&r, 0, sizeof r);
  memset(p->xfrc, 0, (size_t)6 * nb * sizeof(double));
  memset(d->qfrc_passive, 0, (size_t)nv * sizeof(double));
  memset(d->qfrc_actuator, 0, (size_t)nv * sizeof(double));

  spr__passive_compute(m, d, &r);
  if (spr__contact_compute(m, d, &r, update_modes)) { // the message is in d->error
    p->valid = 0;
    return SPR_ERR_INVALID;
  }
  spr__actuators_compute(m, d, &r);

  // applied inputs (force and torque given about the body origin) and gravity. Their power is
  // summed in a local (the same additions in the same order): r's field would make each term
  // wait for the last one's store, as the stores to p->xfrc may alias it.
  double P_applied = r.P_applied;
  for (int k = 0; k < nv; k++) P_applied += d->qfrc_applied[k] * d->qd[k];
  for (int i = 0; i < nb; i++) {
    const double* fa = d->xfrc_applied + 6 * i;
    double* w = p->xfrc + 6 * i;
    double c[3], t[3];
    v3_sub(c, d->body_xcom + 3 * i, d->body_xpos + 3 * i);
    v3_cross(t, c, fa);
    v3_add(w, w, fa);
    w[3] += fa[3] - t[0];
    w[4] += fa[4] - t[1];
    w[5] += fa[5] - t[2];
    P_applied += v3_dot(fa, d->body_vcom + 3 * i) + (fa[3] - t[0]) * d->body_omega[3 * i] +
                 (fa[4] - t[1]) * d->body_omega[3 * i + 1] + (fa[5] - t[2]) * d->body_omega[3 * i + 2];
    v3_addscl(w, m->opt.gravity, m->body_mass[i]);
  }
  r.P_applied = P_applied;
  for (int k = 0; k < nv; k++) p->tau[k] = d->qfrc_passive[k] + d->qfrc_actuator[k] + d->qfrc_applied[k];

  // Hybrid-dynamics hook (engine/constraints.c): the forces of the active point constraints
  // are added to qdd last, after the armature correction and the prescribed-motion solve, so
  // they see the exact accelerations qdd0 of the unconstrained system. No constraints: no-op.
  // Joint couplings on the reduced path (follower elimination) replace all of it.
  if (spr__couplings_reduced(m, d, &r) &&
      (be->forward_dynamics(p->be, m, p->tau, p->xfrc, d->qdd) || armature_correct(m, d) || prescribe(m, d, &r) ||
       spr__constraints_apply(m, d, &r))) {
    p->valid = 0;
    snprintf(d->error, sizeof d->error, "backend '%s' failed at t = %.9g s", be->name, d->time);
    return SPR_ERR_BACKEND;
  }
  spr__actuators_post(m, d);
  p->rates = r;
  write_stamp(m, d, p->stamp);
  p->valid = 1;
  return SPR_OK;
}

sprStatus spr__ensure(const sprModel* m, sprData* d) {
  int diff = stamp_diff(m, d);
  if (diff == 0) return SPR_OK;
  // a state changed by hand is a new initial condition: apply contact transitions to it
  return spr__evaluate(m, d, diff == 2);
}

sprStatus spr_forward(const sprModel* m, sprData* d) {
  if (!m || !d) return SPR__FAIL(d, SPR_ERR_INVALID, "spr_forward: model or data is NULL");
  return spr__ensure(m, d);
}

// ---------------------------------------------------------------- divergence

static void quad_rates(const sprRates* r, double* k) {
#define X(slot, rate, field) k[SPR__Q_##slot] = r->rate;
  SPR__LEDGER_INTEGRATED(X)
#undef X
}

// A step diverged when a value is not finite, or when it changed within one step by more than
// kJump times its own scale: a coordinate by more than kJump lengths (or radians), a velocity by
// enough to move it that far in one step, an internal state by kJump times its size. The scales
// are the model's (its longest joint offset, contact reach, radius of gyration), so neither a
// light stiff model (large accelerations, small steps) nor a huge one trips it while stable;
// an integrator that is unstable at the step grows by orders of magnitude per step and does.
static const double kJump = 1e3;

int spr__divergence_setup(sprModel* m) {
  struct sprModelPriv* mp = m->priv;
  double L = 0;
  for (int i = 0; i < m->nbody; i++) {
    L = fmax(L, v3_norm(m->jnt_pos + 3 * i));
    L = fmax(L, v3_norm(m->body_com + 3 * i));
    const double* I = m->body_inertia + 9 * i;
    L = fmax(L, sqrt((I[0] + I[4] + I[8]) / m->body_mass[i]));
  }
  for (int c = 0; c < m->ncontact; c++) L = fmax(L, v3_norm(m->con_pos + 3 * c) + m->con_radius[c]);
  for (int k = 0; k < m->nq; k++) L = fmax(L, fabs(m->q0[k]));
  if (!(L > 0) || !isfinite(L)) L = 1.0;
  mp->q_scale = spr__arena_alloc(&mp->arena, (size_t)(m->nq + 1) * sizeof(double));
  mp->v_scale = spr__arena_alloc(&mp->arena, (size_t)(m->nv + 1) * sizeof(double));
  double* Md = calloc((size_t)m->nv + 1, sizeof(double));
  if (!mp->q_scale || !mp->v_scale || !Md || spr__mass_diag(m, m->q0, Md)) {
    free(Md);
    return -1;
  }
  char what[200];
  mp->omega_max = spr__fastest_frequency(m, Md, what, sizeof what);
  free(Md);
  // linear coordinates: the root's translations and prismatic joints
  int lin_root = m->root_type == SPR_ROOT_FLOATING ? 3 : m->root_type == SPR_ROOT_PLANAR_XZ_PITCH ? 2 : m->jnt_nq[0];
  for (int k = 0; k < m->nq; k++) {
    int j = m->q_joint[k];
    int lin = j == 0 ? k < lin_root : m->jnt_type[j] == SPR_JOINT_PRISMATIC;
    mp->q_scale[k] = lin ? L : 1.0;
  }
  for (int k = 0; k < m->nv; k++) {
    int j = m->dof_joint[k];
    int lin = j == 0 ? k < lin_root : m->jnt_type[j] == SPR_JOINT_PRISMATIC;
    mp->v_scale[k] = lin ? L : 1.0;
  }
  return 0;
}

static int jumped(double v, double v0, double scale) { return !isfinite(v) || fabs(v - v0) > kJump * scale; }

// name the first value that is non-finite or jumped; 0 if all is well. h: the step just taken.
static int check_state(const sprModel* m, sprData* d, double t, double h) {
  const struct sprModelPriv* mp = m->priv;
  const struct sprDataPriv* p = d->priv;
  const char* what = NULL;
  const char* where = NULL;
  double val = 0;
  for (int k = 0; k < m->nq && !what; k++)
    if (jumped(d->q[k], p->q0[k], mp->q_scale[k])) {
      what = "q";
      where = m->jnt_name[m->q_joint[k]];
      val = d->q[k];
    }
  for (int k = 0; k < m->nv && !what; k++)
    if (jumped(h * d->qd[k], h * p->qd0[k], mp->v_scale[k])) {
      what = "qd";
      where = m->jnt_name[m->dof_joint[k]];
      val = d->qd[k];
    }
  for (int k = 0; k < m->nv && !what; k++)
    if (!isfinite(d->qdd[k])) {
      what = "qdd";
      where = m->jnt_name[m->dof_joint[k]];
      val = d->qdd[k];
    }
  for (int a = 0; a < m->nact && !what; a++) {
    const sprActuatorPlugin* pl = m->act_plugin[a];
    for (int k = 0; k < pl->ncoord && !what; k++) {
      int i = m->act_xadr[a] + k;
      double sc = fmax(1.0, fabs(p->x0[i]));
      if (jumped(d->x[i], p->x0[i], sc) || jumped(h * d->xd[i], h * p->xd0[i], sc)) {
        what = "internal coordinate";
        where = m->act_name[a];
        val = jumped(d->x[i], p->x0[i], sc) ? d->x[i] : d->xd[i];
      }
    }
    for (int k = 0; k < pl->nstate && !what; k++) {
      int i = m->act_sadr[a] + k;
      if (jumped(d->s[i], p->s0[i], kJump * fmax(1.0, fabs(p->s0[i])))) {
        what = "state";
        where = m->act_name[a];
        val = d->s[i];
      }
    }
  }
  if (!what) return 0;
  // advice that fits: beyond semi-implicit Euler's stability limit (omega h < 2) a smaller step
  // helps; within it, something produced a huge force
  const double wh = mp->omega_max * h;
  char advice[128];
  if (wh >= 2.0)
    snprintf(advice, sizeof advice, "reduce the time step: dt %g s > 2/omega = %.3g s of the stiffest element", h,
             2.0 / mp->omega_max);
  else
    snprintf(advice, sizeof advice, "dt %g s is stable for the stiffest element: check the forces (actuators, inputs)",
             h);
  snprintf(d->error, sizeof d->error, "simulation diverged at t = %.9g s: %s of %s '%s' became %g; %s", t, what,
           strcmp(what, "q") && strcmp(what, "qd") && strcmp(what, "qdd") ? "actuator" : "joint", where, val, advice);
  return 1;
}

// ---------------------------------------------------------------- integrators

static void save_start(const sprModel* m, sprData* d) {
  struct sprDataPriv* p = d->priv;
  memcpy(p->q0, d->q, (size_t)m->nq * sizeof(double));
  memcpy(p->qd0, d->qd, (size_t)m->nv * sizeof(double));
  memcpy(p->x0, d->x, (size_t)m->nx * sizeof(double));
  memcpy(p->xd0, d->xd, (size_t)m->nx * sizeof(double));
  memcpy(p->s0, d->s, (size_t)m->ns * sizeof(double));
}

static void restore_start(const sprModel* m, sprData* d, double t0, const double* quad0) {
  struct sprDataPriv* p = d->priv;
  memcpy(d->q, p->q0, (size_t)m->nq * sizeof(double));
  memcpy(d->qd, p->qd0, (size_t)m->nv * sizeof(double));
  memcpy(d->x, p->x0, (size_t)m->nx * sizeof(double));
  memcpy(d->xd, p->xd0, (size_t)m->nx * sizeof(double));
  memcpy(d->s, p->s0, (size_t)m->ns * sizeof(double));
  memcpy(p->quad, quad0, sizeof p->quad);
  d->time = t0;
}

static void step_euler(const sprModel* m, sprData* d, double h) {
  struct sprDataPriv* p = d->priv;
  double k[SPR_NQUAD];
  quad_rates(&p->rates, k);
  for (int i = 0; i < SPR_NQUAD; i++) p->quad[i] += h * k[i];
  // velocities first, then positions with the new velocities (symplectic)
  for (int i = 0; i < m->nv; i++) d->qd[i] += h * d->qdd[i];
  for (int i = 0; i < m->nx; i++) d->xd[i] += h * d->xdd[i];
  for (int i = 0; i < m->ns; i++) d->s[i] += h * d->sd[i];
  spr__integrate_q(m, d->q, d->qd, h, d->q);
  for (int i = 0; i < m->nx; i++) d->x[i] += h * d->xd[i];
}

// store the current derivatives as stage j
static void rk_store(const sprModel* m, sprData* d, int j) {
  struct sprDataPriv* p = d->priv;
  memcpy(p->kqd + (size_t)j * m->nv, d->qd, (size_t)m->nv * sizeof(double));
  memcpy(p->kqdd + (size_t)j * m->nv, d->qdd, (size_t)m->nv * sizeof(double));
  memcpy(p->kxd + (size_t)j * m->nx, d->xd, (size_t)m->nx * sizeof(double));
  memcpy(p->kxdd + (size_t)j * m->nx, d->xdd, (size_t)m->nx * sizeof(double));
  memcpy(p->ksd + (size_t)j * m->ns, d->sd, (size_t)m->ns * sizeof(double));
  quad_rates(&p->rates, p->kquad + SPR_NQUAD * j);
}

// state = start + c h k_j
static void rk_set(const sprModel* m, sprData* d, int j, double ch) {
  struct sprDataPriv* p = d->priv;
  spr__integrate_q(m, p->q0, p->kqd + (size_t)j * m->nv, ch, d->q);
  for (int i = 0; i < m->nv; i++) d->qd[i] = p->qd0[i] + ch * p->kqdd[(size_t)j * m->nv + i];
  for (int i = 0; i < m->nx; i++) {
    d->x[i] = p->x0[i] + ch * p->kxd[(size_t)j * m->nx + i];
    d->xd[i] = p->xd0[i] + ch * p->kxdd[(size_t)j * m->nx + i];
  }
  for (int i = 0; i < m->ns; i++) d->s[i] = p->s0[i] + ch * p->ksd[(size_t)j * m->ns + i];
}

static sprStatus step_rk4(const sprModel* m, sprData* d, double h) {
  struct sprDataPriv* p = d->priv;
  const double t0 = d->time;
  static const double c[4] = {0.0, 0.5, 0.5, 1.0};
  rk_store(m, d, 0);
  for (int j = 1; j < 4; j++) {
    rk_set(m, d, j - 1, c[j] * h);
    d->time = t0 + c[j] * h;
    sprStatus st = spr__evaluate(m, d, 0);
    if (st != SPR_OK) return st;
    rk_store(m, d, j);
  }
  // combine: weights 1/6, 1/3, 1/3, 1/6; the combined velocity increments the coordinates
  const int nv = m->nv, nx = m->nx, ns = m->ns;
  double* vbar = p->kqd; // stage 0 slot is free now: reuse it for the weighted velocity
  for (int i = 0; i < nv; i++)
    vbar[i] = (p->kqd[i] + 2 * p->kqd[nv + i] + 2 * p->kqd[2 * nv + i] + p->kqd[3 * nv + i]) / 6.0;
  spr__integrate_q(m, p->q0, vbar, h, d->q);
  for (int i = 0; i < nv; i++)
    d->qd[i] = p->qd0[i] + h * (p->kqdd[i] + 2 * p->kqdd[nv + i] + 2 * p->kqdd[2 * nv + i] + p->kqdd[3 * nv + i]) / 6.0;
  for (int i = 0; i < nx; i++) {
    d->x[i] = p->x0[i] + h * (p->kxd[i] + 2 * p->kxd[nx + i] + 2 * p->kxd[2 * nx + i] + p->kxd[3 * nx + i]) / 6.0;
    d->xd[i] = p->xd0[i] + h * (p->kxdd[i] + 2 * p->kxdd[nx + i] + 2 * p->kxdd[2 * nx + i] + p->kxdd[3 * nx + i]) / 6.0;
  }
  for (int i = 0; i < ns; i++)
    d->s[i] = p->s0[i] + h * (p->ksd[i] + 2 * p->ksd[ns + i] + 2 * p->ksd[2 * ns + i] + p->ksd[3 * ns + i]) / 6.0;
  for (int i = 0; i < SPR_NQUAD; i++)
    p->quad[i] +=
        h *
        (p->kquad[i] + 2 * p->kquad[SPR_NQUAD + i] + 2 * p->kquad[2 * SPR_NQUAD + i] + p->kquad[3 * SPR_NQUAD + i]) /
        6.0;
  d->time = t0;
  return SPR_OK;
}

sprStatus spr_step(const sprModel* m, sprData* d) {
  if (!m || !d) return SPR__FAIL(d, SPR_ERR_INVALID, "spr_step: model or data is NULL");
  return spr__step_h(m, d, m->opt.timestep);
}

// One step of size h (spr_step uses m->opt.timestep; event location steps shorter, events.c).
sprStatus spr__step_h(const sprModel* m, sprData* d, double h) {
  sprStatus st = spr__ensure(m, d);
  if (st != SPR_OK) return st;
  struct sprDataPriv* p = d->priv;
  const double t0 = d->time;
  double quad0[SPR_NQUAD];
  memcpy(quad0, p->quad, sizeof quad0);
  save_start(m, d);
  if (spr_integrator_adaptive(m->opt.integrator)) {
    st = spr__sundials_step(m, d, h); // engine/integrate_sundials.c
  } else if (m->opt.integrator == SPR_INTEGRATOR_RK4) {
    st = step_rk4(m, d, h);
  } else {
    step_euler(m, d, h);
  }
  d->time = t0 + h;
  if (st == SPR_OK) st = p->sun ? spr__sundials_finish(m, d) : spr__evaluate(m, d, 1);
  if (st == SPR_OK && check_state(m, d, d->time, h)) st = SPR_ERR_DIVERGED;
  if (st != SPR_OK) {
    // keep the message, go back to the last good state
    char msg[sizeof d->error];
    memcpy(msg, d->error, sizeof msg);
    restore_start(m, d, t0, quad0);
    p->valid = 0;
    spr__evaluate(m, d, 0);
    memcpy(d->error, msg, sizeof msg);
    return st;
  }
  if (p->sun) spr__sundials_record(m, d);
  return SPR_OK;
}
