/* sprung — engine/query.c: lookups, kinematic and energy queries, the mass matrix, bias forces,
 * inverse dynamics and the automatic time step. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "contact_priv.h"
#include "mathx.h"
#include "sprung/xmacro.h"

static int find(const char* const* names, int n, const char* name) {
  if (!name) return SPR_NONE;
  for (int i = 0; i < n; i++)
    if (strcmp(names[i], name) == 0) return i;
  return SPR_NONE;
}

int spr_body_id(const sprModel* m, const char* name) { return m ? find(m->body_name, m->nbody, name) : SPR_NONE; }
int spr_joint_id(const sprModel* m, const char* name) { return m ? find(m->jnt_name, m->njoint, name) : SPR_NONE; }
int spr_actuator_id(const sprModel* m, const char* name) { return m ? find(m->act_name, m->nact, name) : SPR_NONE; }
int spr_contact_id(const sprModel* m, const char* name) { return m ? find(m->con_name, m->ncontact, name) : SPR_NONE; }
int spr_coord_id(const sprModel* m, const char* name) { return m ? find(m->q_name, m->nq, name) : SPR_NONE; }
int spr_dof_id(const sprModel* m, const char* name) { return m ? find(m->dof_name, m->nv, name) : SPR_NONE; }

// ---------------------------------------------------------------- kinematic and energy queries
//
// Every query returns SPR_OK, or an error with the reason in d->error (in the log when d is NULL)
// and every requested output set to NaN, so a bad id can never pass for a value.

static void fill_nan(double* v, int n) {
  if (v)
    for (int i = 0; i < n; i++) v[i] = NAN;
}

static sprStatus check_data(const char* fn, const sprModel* m, sprData* d) {
  if (!m || !d) return SPR__FAIL(d, SPR_ERR_INVALID, "%s: %s is NULL", fn, !m ? "model" : "data");
  return SPR_OK;
}

// the model and data are given and the body id is valid; then make the evaluation current
static sprStatus check_body(const char* fn, const sprModel* m, sprData* d, int body) {
  sprStatus st = check_data(fn, m, d);
  if (st != SPR_OK) return st;
  if (body < 0 || body >= m->nbody)
    return SPR__FAIL(d, SPR_ERR_INVALID, "%s: body id %d is out of range (model '%s' has bodies 0 to %d)", fn, body,
                     m->name, m->nbody - 1);
  return spr__ensure(m, d);
}

sprStatus spr_body_pose(const sprModel* m, sprData* d, int body, double pos[3], double rot[9]) {
  sprStatus st = check_body(__func__, m, d, body);
  if (st != SPR_OK) {
    fill_nan(pos, 3);
    fill_nan(rot, 9);
    return st;
  }
  if (pos) v3_copy(pos, d->body_xpos + 3 * body);
  if (rot) memcpy(rot, d->body_xrot + 9 * body, 9 * sizeof(double));
  return SPR_OK;
}

sprStatus spr_point_state(const sprModel* m, sprData* d, int body, const double local[3], double pos[3],
                          double vel[3]) {
  sprStatus st = check_body(__func__, m, d, body);
  if (st == SPR_OK && !local) st = SPR__FAIL(d, SPR_ERR_INVALID, "%s: the local point is NULL", __func__);
  if (st != SPR_OK) {
    fill_nan(pos, 3);
    fill_nan(vel, 3);
    return st;
  }
  double p[3], t[3], arm[3];
  m3_mulv(t, d->body_xrot + 9 * body, local);
  v3_add(p, d->body_xpos + 3 * body, t);
  if (pos) v3_copy(pos, p);
  if (vel) {
    v3_sub(arm, p, d->body_xcom + 3 * body);
    v3_cross(t, d->body_omega + 3 * body, arm);
    v3_add(vel, d->body_vcom + 3 * body, t);
  }
  return SPR_OK;
}

sprStatus spr_body_velocity(const sprModel* m, sprData* d, int body, double omega[3], double v[3]) {
  static const double origin[3] = {0, 0, 0};
  sprStatus st = check_body(__func__, m, d, body);
  if (st != SPR_OK) {
    fill_nan(omega, 3);
    fill_nan(v, 3);
    return st;
  }
  if (omega) v3_copy(omega, d->body_omega + 3 * body);
  return v ? spr_point_state(m, d, body, origin, NULL, v) : SPR_OK;
}

sprStatus spr_com(const sprModel* m, sprData* d, double com[3], double vcom[3]) {
  sprStatus st = check_data(__func__, m, d);
  if (st == SPR_OK) st = spr__ensure(m, d);
  if (st != SPR_OK) {
    fill_nan(com, 3);
    fill_nan(vcom, 3);
    return st;
  }
  double c[3] = {0, 0, 0}, v[3] = {0, 0, 0};
  for (int i = 0; i < m->nbody; i++) {
    v3_addscl(c, d->body_xcom + 3 * i, m->body_mass[i]);
    v3_addscl(v, d->body_vcom + 3 * i, m->body_mass[i]);
  }
  if (com) v3_scale(com, c, 1.0 / m->total_mass);
  if (vcom) v3_scale(vcom, v, 1.0 / m->total_mass);
  return SPR_OK;
}

sprStatus spr_energy(const sprModel* m, sprData* d, sprEnergy* e) {
  sprStatus st = check_data(__func__, m, d);
  if (st == SPR_OK && !e) st = SPR__FAIL(d, SPR_ERR_INVALID, "%s: the output is NULL", __func__);
  if (st == SPR_OK) st = spr__ensure(m, d);
  if (st != SPR_OK) {
    if (e) {
#define X(field) e->field = NAN;
      SPR_ENERGY_FIELDS(X)
#undef X
    }
    return st;
  }
  const struct sprDataPriv* p = d->priv;
  double K = 0, U = 0;
  for (int i = 0; i < m->nbody; i++) {
    const double* w = d->body_omega + 3 * i;
    const double* v = d->body_vcom + 3 * i;
    const double* R = d->body_xrot + 9 * i;
    double wl[3], Iw[3];
    m3_tmulv(wl, R, w); // angular velocity in body axes, where the inertia is given
    m3_mulv(Iw, m->body_inertia + 9 * i, wl);
    K += 0.5 * m->body_mass[i] * v3_dot(v, v) + 0.5 * v3_dot(wl, Iw);
    U -= m->body_mass[i] * v3_dot(m->opt.gravity, d->body_xcom + 3 * i);
  }
  for (int k = 0; k < m->nv; k++) K += 0.5 * m->dof_armature[k] * d->qd[k] * d->qd[k];
  K += p->rates.K_internal;
  e->kinetic = K;
  e->gravity = U;
#define X(stored, field) e->field = p->rates.stored;
  SPR__LEDGER_STORED(X)
#undef X
  e->elastic = e->elastic_joint + e->elastic_actuator + e->elastic_ground;
  e->total = e->kinetic + e->gravity + e->elastic;
  e->total0 = p->have_E0 ? p->E0 : e->total;
#define X(slot, rate, field) e->field = p->quad[SPR__Q_##slot];
  SPR__LEDGER_INTEGRATED(X)
#undef X
  e->work_in = e->work_motor + e->work_applied;
  e->dissipated = e->dissipated_joint + e->dissipated_actuator + e->dissipated_ground;
  e->residual = e->total - e->total0 - e->work_in + e->dissipated;
  return SPR_OK;
}

sprStatus spr_ground_reaction(const sprModel* m, sprData* d, int body, double force[3], double cop[3]) {
  sprStatus st = check_data(__func__, m, d);
  if (st == SPR_OK && body != SPR_NONE && (body < 0 || body >= m->nbody))
    st = SPR__FAIL(d, SPR_ERR_INVALID, "%s: body id %d is out of range (model '%s' has bodies 0 to %d; SPR_NONE = all)",
                   __func__, body, m->name, m->nbody - 1);
  if (st == SPR_OK) st = spr__ensure(m, d);
  if (st != SPR_OK) {
    fill_nan(force, 3);
    fill_nan(cop, 3);
    return st;
  }
  double F[3] = {0, 0, 0}, P[3] = {0, 0, 0}, fn = 0;
  for (int c = 0; c < m->ncontact; c++) {
    if (body != SPR_NONE && m->con_body[c] != body) continue;
    v3_add(F, F, d->con_force + 3 * c);
    v3_addscl(P, d->con_point + 3 * c, d->con_fn[c]);
    fn += d->con_fn[c];
  }
  // the link geoms' terrain contacts (the elements' are in con_force already; self-contacts are internal)
  for (int i = 0, n = spr_geom_contact_count(m, d); i < n; i++) {
    sprGeomContact gc;
    spr_geom_contact(m, d, i, &gc);
    if (gc.geom < 0 || gc.self || (body != SPR_NONE && gc.body != body)) continue;
    v3_add(F, F, gc.force);
    v3_addscl(P, gc.pos, gc.fn);
    fn += gc.fn;
  }
  if (force) v3_copy(force, F);
  if (cop) {
    if (fn > 0)
      v3_scale(cop, P, 1.0 / fn);
    else
      v3_set(cop, NAN, NAN, NAN);
  }
  return SPR_OK;
}

// ---------------------------------------------------------------- inverse dynamics
//
// The scratch is sprDataPriv.dyn_work, allocated with the data: unit vector e, zero velocity,
// one column, then the recursion's own workspace.

size_t spr__dyn_work_size(const sprModel* m) { return 3 * (size_t)m->nv + spr__rnea_work_size(m); }

static sprStatus check_dyn(const char* fn, const sprModel* m, sprData* d, const void* in, const void* out) {
  sprStatus st = check_data(fn, m, d);
  if (st == SPR_OK && (!in || !out)) st = SPR__FAIL(d, SPR_ERR_INVALID, "%s: an input or output array is NULL", fn);
  return st;
}

sprStatus spr_mass_matrix(const sprModel* m, sprData* d, double* M) {
  sprStatus st = check_dyn(__func__, m, d, M, M);
  if (st != SPR_OK) {
    if (m) fill_nan(M, m->nv * m->nv);
    return st;
  }
  const int nv = m->nv;
  double *e = d->priv->dyn_work, *zero = e + nv, *col = zero + nv, *work = col + nv;
  memset(e, 0, 2 * (size_t)nv * sizeof(double));
  // column j = RNEA with unit acceleration j, no velocity, no gravity
  for (int j = 0; j < nv; j++) {
    e[j] = 1.0;
    spr__rnea(m, d->q, zero, e, 0, col, work);
    e[j] = 0.0;
    for (int i = 0; i < nv; i++) M[i * nv + j] = col[i];
    M[j * nv + j] += m->dof_armature[j];
  }
  // symmetrise the round-off
  for (int i = 0; i < nv; i++)
    for (int j = i + 1; j < nv; j++) M[i * nv + j] = M[j * nv + i] = 0.5 * (M[i * nv + j] + M[j * nv + i]);
  return SPR_OK;
}

sprStatus spr_bias_forces(const sprModel* m, sprData* d, double* bias) {
  sprStatus st = check_dyn(__func__, m, d, bias, bias);
  if (st != SPR_OK) {
    if (m) fill_nan(bias, m->nv);
    return st;
  }
  double *zero = d->priv->dyn_work, *work = zero + 3 * m->nv;
  memset(zero, 0, (size_t)m->nv * sizeof(double));
  spr__rnea(m, d->q, d->qd, zero, 1, bias, work);
  return SPR_OK;
}

sprStatus spr_inverse_dynamics(const sprModel* m, sprData* d, const double* qdd, double* tau) {
  sprStatus st = check_dyn(__func__, m, d, qdd, tau);
  if (st != SPR_OK) {
    if (m) fill_nan(tau, m->nv);
    return st;
  }
  spr__rnea(m, d->q, d->qd, qdd, 1, tau, d->priv->dyn_work + 3 * m->nv);
  for (int k = 0; k < m->nv; k++) tau[k] += m->dof_armature[k] * qdd[k];
  return SPR_OK;
}

// ---------------------------------------------------------------- time step

double spr__fastest_frequency(const sprModel* m, const double* Md, char* what, size_t whatsz) {
  double wmax = 0;
  spr__err(what, whatsz, "no stiff element; gravity-driven motion");
  for (int j = 1; j < m->njoint; j++) {
    if (m->jnt_nv[j] == 0) continue;
    double I = Md[m->jnt_dadr[j]];
    if (!(I > 0)) continue;
    double k = m->jnt_stiffness[j], c = m->jnt_damping[j];
    if (m->jnt_limited[j]) {
      k = fmax(k, m->jnt_limit_k[j]);
      c = fmax(c, m->jnt_limit_c[j]);
    }
    double w = fmax(sqrt(k / I), 0.5 * c / I); // critical damping counts as its frequency
    if (w > wmax) {
      wmax = w;
      spr__err(what, whatsz, "joint '%s' spring/limit/damper, %.4g rad/s", m->jnt_name[j], w);
    }
  }
  const char* cname = NULL;
  double wc = spr__contact_max_frequency(m, &cname);
  if (wc > wmax) {
    wmax = wc;
    spr__err(what, whatsz, "contact '%s', %.4g rad/s", cname, wc);
  }
  const char* aname = NULL;
  double wa = spr__actuators_max_frequency(m, Md, &aname);
  if (wa > wmax) {
    wmax = wa;
    spr__err(what, whatsz, "actuator '%s', %.4g rad/s", aname, wa);
  }
  return wmax;
}

double spr_suggest_timestep(const sprModel* m, char* why, size_t whysz) {
  if (!m) return 1e-3;
  double wmax = 0;
  char what[200] = "no stiff element; gravity-driven motion";
  // effective inertia of each DOF at the initial configuration
  double* Md = calloc((size_t)m->nv + 1, sizeof(double));
  if (Md && spr__mass_diag(m, m->q0, Md) == 0) wmax = spr__fastest_frequency(m, Md, what, sizeof what);
  free(Md);
  // about 300 steps per period of the fastest vibration (semi-implicit Euler's energy error is
  // of order omega h), rounded down to 1, 2, 2.5 or 5 x 10^k
  double dt = wmax > 0 ? 0.02 / wmax : 1e-3;
  if (dt > 1e-3) dt = 1e-3;
  double dec = pow(10.0, floor(log10(dt)));
  double mant = dt / dec;
  dt = (mant >= 5 ? 5 : mant >= 2.5 ? 2.5 : mant >= 2 ? 2 : 1) * dec;
  spr__err(why, whysz, "%s", what);
  return dt;
}
