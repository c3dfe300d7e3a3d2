/* sprung — engine/query.c: lookups, kinematic and energy queries, the mass matrix, bias forces,
 * inverse dynamics and the automatic time step. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "mathx.h"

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

void spr_body_pose(const sprModel* m, sprData* d, int body, double pos[3], double rot[9]) {
  if (!m || !d || body < 0 || body >= m->nbody || spr__ensure(m, d) != SPR_OK) return;
  if (pos) v3_copy(pos, d->body_xpos + 3 * body);
  if (rot) memcpy(rot, d->body_xrot + 9 * body, 9 * sizeof(double));
}

void spr_point_state(const sprModel* m, sprData* d, int body, const double local[3], double pos[3], double vel[3]) {
  if (!m || !d || !local || body < 0 || body >= m->nbody || spr__ensure(m, d) != SPR_OK) return;
  double p[3], t[3], arm[3];
  m3_mulv(t, d->body_xrot + 9 * body, local);
  v3_add(p, d->body_xpos + 3 * body, t);
  if (pos) v3_copy(pos, p);
  if (vel) {
    v3_sub(arm, p, d->body_xcom + 3 * body);
    v3_cross(t, d->body_omega + 3 * body, arm);
    v3_add(vel, d->body_vcom + 3 * body, t);
  }
}

void spr_body_velocity(const sprModel* m, sprData* d, int body, double omega[3], double v[3]) {
  static const double origin[3] = {0, 0, 0};
  if (!m || !d || body < 0 || body >= m->nbody || spr__ensure(m, d) != SPR_OK) return;
  if (omega) v3_copy(omega, d->body_omega + 3 * body);
  if (v) spr_point_state(m, d, body, origin, NULL, v);
}

void spr_com(const sprModel* m, sprData* d, double com[3], double vcom[3]) {
  if (!m || !d || spr__ensure(m, d) != SPR_OK) return;
  double c[3] = {0, 0, 0}, v[3] = {0, 0, 0};
  for (int i = 0; i < m->nbody; i++) {
    v3_addscl(c, d->body_xcom + 3 * i, m->body_mass[i]);
    v3_addscl(v, d->body_vcom + 3 * i, m->body_mass[i]);
  }
  if (com) v3_scale(com, c, 1.0 / m->total_mass);
  if (vcom) v3_scale(vcom, v, 1.0 / m->total_mass);
}

void spr_energy(const sprModel* m, sprData* d, sprEnergy* e) {
  if (!e) return;
  memset(e, 0, sizeof *e);
  if (!m || !d || spr__ensure(m, d) != SPR_OK) return;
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
  e->elastic_joint = p->rates.E_joint;
  e->elastic_actuator = p->rates.E_actuator;
  e->elastic_ground = p->rates.E_ground;
  e->elastic = e->elastic_joint + e->elastic_actuator + e->elastic_ground;
  e->total = e->kinetic + e->gravity + e->elastic;
  e->total0 = p->have_E0 ? p->E0 : e->total;
  e->work_motor = p->quad[0];
  e->work_applied = p->quad[1];
  e->dissipated_joint = p->quad[2];
  e->dissipated_actuator = p->quad[3];
  e->dissipated_ground = p->quad[4];
  e->work_in = e->work_motor + e->work_applied;
  e->dissipated = e->dissipated_joint + e->dissipated_actuator + e->dissipated_ground;
  e->residual = e->total - e->total0 - e->work_in + e->dissipated;
}

// ---------------------------------------------------------------- inverse dynamics

static sprStatus rnea_alloc(const sprModel* m, double** work) {
  *work = malloc(spr__rnea_work_size(m) * sizeof(double));
  return *work ? SPR_OK : SPR_ERR_NOMEM;
}

sprStatus spr_mass_matrix(const sprModel* m, sprData* d, double* M) {
  if (!m || !d || !M) return SPR_ERR_INVALID;
  const int nv = m->nv;
  double *work, *e = calloc((size_t)nv + 1, sizeof(double)), *zero = calloc((size_t)nv + 1, sizeof(double));
  double* col = calloc((size_t)nv + 1, sizeof(double));
  if (!e || !zero || !col || rnea_alloc(m, &work) != SPR_OK) {
    free(e); free(zero); free(col);
    return SPR_ERR_NOMEM;
  }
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
  free(e); free(zero); free(col); free(work);
  return SPR_OK;
}

sprStatus spr_bias_forces(const sprModel* m, sprData* d, double* bias) {
  if (!m || !d || !bias) return SPR_ERR_INVALID;
  double *work, *zero = calloc((size_t)m->nv + 1, sizeof(double));
  if (!zero || rnea_alloc(m, &work) != SPR_OK) {
    free(zero);
    return SPR_ERR_NOMEM;
  }
  spr__rnea(m, d->q, d->qd, zero, 1, bias, work);
  free(zero);
  free(work);
  return SPR_OK;
}

sprStatus spr_inverse_dynamics(const sprModel* m, sprData* d, const double* qdd, double* tau) {
  if (!m || !d || !qdd || !tau) return SPR_ERR_INVALID;
  double* work;
  if (rnea_alloc(m, &work) != SPR_OK) return SPR_ERR_NOMEM;
  spr__rnea(m, d->q, d->qd, qdd, 1, tau, work);
  for (int k = 0; k < m->nv; k++) tau[k] += m->dof_armature[k] * qdd[k];
  free(work);
  return SPR_OK;
}

void spr_ground_reaction(const sprModel* m, const sprData* d, int body, double force[3], double cop[3]) {
  if (!m || !d) return;
  double F[3] = {0, 0, 0}, P[3] = {0, 0, 0}, fn = 0;
  for (int c = 0; c < m->ncontact; c++) {
    if (body != SPR_NONE && m->con_body[c] != body) continue;
    v3_add(F, F, d->con_force + 3 * c);
    v3_addscl(P, d->con_point + 3 * c, d->con_fn[c]);
    fn += d->con_fn[c];
  }
  if (force) v3_copy(force, F);
  if (cop) {
    if (fn > 0)
      v3_scale(cop, P, 1.0 / fn);
    else
      v3_set(cop, NAN, NAN, NAN);
  }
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
