/* sprung — engine/rbd.c: sprung's own rigid-body algorithms, independent of the backend.
 *
 * Forward kinematics and the recursive Newton-Euler algorithm in world coordinates, with
 * forces taken about each body's frame origin. They give the mass matrix, the bias forces and
 * inverse dynamics, and let the tests check the backend's articulated-body algorithm against
 * an independent computation. */
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "mathx.h"

enum { W_R = 0, W_P = 9, W_W = 12, W_V = 15, W_AL = 18, W_A = 21, W_F = 24, W_N = 27, W_STRIDE = 30 };

size_t spr__rnea_work_size(const sprModel* m) { return (size_t)m->nbody * W_STRIDE; }

static const double kY[3] = {0, 1, 0};

// pose of the root body (body 0) from its coordinates
static void root_pose(const sprModel* m, const double* q, double* R, double* p) {
  const double* R0 = m->jnt_rot;
  const double* p0 = m->jnt_pos;
  switch (m->root_type) {
    case SPR_ROOT_FIXED:
      memcpy(R, R0, 9 * sizeof(double));
      v3_copy(p, p0);
      break;
    case SPR_ROOT_SLIDER:
      memcpy(R, R0, 9 * sizeof(double));
      v3_copy(p, p0);
      v3_addscl(p, m->jnt_axis, q[0]);
      break;
    case SPR_ROOT_PLANAR_XZ:
      memcpy(R, R0, 9 * sizeof(double));
      v3_set(p, p0[0] + q[0], p0[1], p0[2] + q[1]);
      break;
    case SPR_ROOT_PLANAR_XZ_PITCH: {
      double Ry[9];
      m3_from_axis_angle(Ry, kY, q[2]);
      m3_mul(R, Ry, R0);
      v3_set(p, p0[0] + q[0], p0[1], p0[2] + q[1]);
      break;
    }
    case SPR_ROOT_FLOATING:
      quat_to_m3(R, q + 3);
      v3_copy(p, q);
      break;
  }
}

// root angular and origin velocity (or acceleration) from qd (or qdd)
static void root_motion(const sprModel* m, const double* v, double* w, double* lin) {
  v3_set(w, 0, 0, 0);
  v3_set(lin, 0, 0, 0);
  switch (m->root_type) {
    case SPR_ROOT_FIXED: break;
    case SPR_ROOT_SLIDER: v3_scale(lin, m->jnt_axis, v[0]); break;
    case SPR_ROOT_PLANAR_XZ: v3_set(lin, v[0], 0, v[1]); break;
    case SPR_ROOT_PLANAR_XZ_PITCH: v3_set(lin, v[0], 0, v[1]); v3_set(w, 0, v[2], 0); break;
    case SPR_ROOT_FLOATING: v3_copy(lin, v); v3_copy(w, v + 3); break;
  }
}

// pose of body i from its parent's pose; a_w receives the joint axis in world
static void child_pose(const sprModel* m, int i, const double* q, const double* Rp, const double* pp, double* R,
                       double* p, double* a_w) {
  double Rj[9], off[3];
  m3_mul(Rj, Rp, m->jnt_rot + 9 * i);
  m3_mulv(off, Rp, m->jnt_pos + 3 * i);
  v3_add(p, pp, off);
  m3_mulv(a_w, Rj, m->jnt_axis + 3 * i);
  double qi = m->jnt_nq[i] ? q[m->jnt_qadr[i]] : 0.0;
  if (m->jnt_type[i] == SPR_JOINT_REVOLUTE) {
    double Rq[9];
    m3_from_axis_angle(Rq, m->jnt_axis + 3 * i, qi);
    m3_mul(R, Rj, Rq);
  } else {
    memcpy(R, Rj, 9 * sizeof(double));
    if (m->jnt_type[i] == SPR_JOINT_PRISMATIC) v3_addscl(p, a_w, qi);
  }
}

void spr__kinematics_rbd(const sprModel* m, const double* q, const double* qd, double* xpos, double* xrot,
                         double* omega, double* vorigin) {
  for (int i = 0; i < m->nbody; i++) {
    double* R = xrot + 9 * i;
    double* p = xpos + 3 * i;
    double* w = omega + 3 * i;
    double* v = vorigin + 3 * i;
    if (i == 0) {
      root_pose(m, q, R, p);
      root_motion(m, qd, w, v);
      continue;
    }
    int pa = m->body_parent[i];
    double a_w[3], r[3], t[3];
    child_pose(m, i, q, xrot + 9 * pa, xpos + 3 * pa, R, p, a_w);
    const double* wp = omega + 3 * pa;
    v3_sub(r, p, xpos + 3 * pa);
    v3_cross(t, wp, r);
    v3_add(v, vorigin + 3 * pa, t);
    v3_copy(w, wp);
    double qdi = m->jnt_nv[i] ? qd[m->jnt_dadr[i]] : 0.0;
    if (m->jnt_type[i] == SPR_JOINT_REVOLUTE) v3_addscl(w, a_w, qdi);
    if (m->jnt_type[i] == SPR_JOINT_PRISMATIC) v3_addscl(v, a_w, qdi);
  }
}

void spr__rnea(const sprModel* m, const double* q, const double* qd, const double* qdd, int g_on, double* tau,
               double* work) {
  const int nb = m->nbody;
  double g[3] = {0, 0, 0};
  if (g_on) v3_copy(g, m->opt.gravity);

  // forward pass: poses, velocities and accelerations of every body origin
  for (int i = 0; i < nb; i++) {
    double* W = work + W_STRIDE * i;
    double *R = W + W_R, *p = W + W_P, *w = W + W_W, *v = W + W_V, *al = W + W_AL, *a = W + W_A;
    if (i == 0) {
      root_pose(m, q, R, p);
      root_motion(m, qd, w, v);
      root_motion(m, qdd, al, a);
    } else {
      const double* P = work + W_STRIDE * m->body_parent[i];
      const double *wp = P + W_W, *vp = P + W_V, *alp = P + W_AL, *ap = P + W_A;
      double a_w[3], r[3], t[3], t2[3];
      child_pose(m, i, q, P + W_R, P + W_P, R, p, a_w);
      double qdi = m->jnt_nv[i] ? qd[m->jnt_dadr[i]] : 0.0;
      double qddi = m->jnt_nv[i] ? qdd[m->jnt_dadr[i]] : 0.0;
      v3_sub(r, p, P + W_P);
      // rigid transport of the parent's motion to this origin
      v3_cross(t, wp, r);
      v3_add(v, vp, t);
      v3_copy(w, wp);
      v3_copy(al, alp);
      v3_cross(t2, alp, r);
      v3_add(a, ap, t2);
      v3_cross(t2, wp, t);
      v3_add(a, a, t2);
      if (m->jnt_type[i] == SPR_JOINT_REVOLUTE) {
        double c[3];
        v3_addscl(w, a_w, qdi);
        v3_addscl(al, a_w, qddi);
        v3_cross(c, wp, a_w);
        v3_addscl(al, c, qdi);
      } else if (m->jnt_type[i] == SPR_JOINT_PRISMATIC) {
        double c[3];
        v3_addscl(v, a_w, qdi);
        v3_addscl(a, a_w, qddi);
        v3_cross(c, wp, a_w);
        v3_addscl(a, c, 2.0 * qdi);
      }
    }
    // body wrench about the origin needed for this motion (minus gravity)
    double c[3], acom[3], t[3], t2[3], Iw[9], tmp[9], Iwal[3], Iww[3], ncom[3];
    m3_mulv(c, R, m->body_com + 3 * i);
    v3_cross(t, al, c);
    v3_add(acom, a, t);
    v3_cross(t, w, c);
    v3_cross(t2, w, t);
    v3_add(acom, acom, t2);
    double mass = m->body_mass[i];
    double* f = W + W_F;
    double* n = W + W_N;
    v3_sub(t, acom, g);
    v3_scale(f, t, mass);
    m3_mul(tmp, R, m->body_inertia + 9 * i);
    m3_mult(Iw, tmp, R);
    m3_mulv(Iwal, Iw, al);
    m3_mulv(Iww, Iw, w);
    v3_cross(t, w, Iww);
    v3_add(ncom, Iwal, t);
    v3_cross(t, c, f);
    v3_add(n, ncom, t);
  }

  // backward pass: accumulate subtree wrenches and project on the joint axes
  for (int i = nb - 1; i >= 0; i--) {
    double* W = work + W_STRIDE * i;
    double *f = W + W_F, *n = W + W_N;
    if (i == 0) {
      double* t0 = tau;
      switch (m->root_type) {
        case SPR_ROOT_FIXED: break;
        case SPR_ROOT_SLIDER: t0[0] = v3_dot(m->jnt_axis, f); break;
        case SPR_ROOT_PLANAR_XZ: t0[0] = f[0]; t0[1] = f[2]; break;
        case SPR_ROOT_PLANAR_XZ_PITCH: t0[0] = f[0]; t0[1] = f[2]; t0[2] = n[1]; break;
        case SPR_ROOT_FLOATING: v3_copy(t0, f); v3_copy(t0 + 3, n); break;
      }
      break;
    }
    int pa = m->body_parent[i];
    double* P = work + W_STRIDE * pa;
    if (m->jnt_nv[i]) {
      double a_w[3], Rj[9];
      m3_mul(Rj, P + W_R, m->jnt_rot + 9 * i);
      m3_mulv(a_w, Rj, m->jnt_axis + 3 * i);
      tau[m->jnt_dadr[i]] = m->jnt_type[i] == SPR_JOINT_REVOLUTE ? v3_dot(a_w, n) : v3_dot(a_w, f);
    }
    double r[3], t[3];
    v3_sub(r, W + W_P, P + W_P);
    v3_add(P + W_F, P + W_F, f);
    v3_cross(t, r, f);
    v3_add(P + W_N, P + W_N, n);
    v3_add(P + W_N, P + W_N, t);
  }
}

void spr__integrate_q(const sprModel* m, const double* q, const double* v, double h, double* qout) {
  if (qout != q) memcpy(qout, q, (size_t)m->nq * sizeof(double));
  int k0 = 0, d0 = 0;
  if (m->root_type == SPR_ROOT_FLOATING) {
    for (int k = 0; k < 3; k++) qout[k] = q[k] + h * v[k];
    quat_integrate_world(qout + 3, v + 3, h);
    k0 = 7;
    d0 = 6;
  }
  // every other coordinate has its own velocity, in the same order
  for (int k = k0, j = d0; k < m->nq; k++, j++) qout[k] = q[k] + h * v[j];
}

// ---------------------------------------------------------------- composite rigid bodies
//
// Composite rigid-body inertias, accumulated leaves-first about each body's origin in world
// axes: mass, first moment h = mass (COM - origin) and the inertia about the origin. Acting on
// a twist (w, v_origin) such an inertia gives the momentum (f, n) about the origin:
//   f = mass v + w x h,  n = I w + h x v.
// A joint's motion is the unit twist s = (a, 0) (revolute: the axis passes through the child
// body's origin) or (0, a) (prismatic), a in world axes; the root's are root_motion()'s unit
// columns. M_ij = s_j . (I_c,i s_i) for joint j on the path from i to the root, with the
// momentum about body i's origin carried along the path; 0 for unrelated joints.
enum { C_A = W_W, C_M = 15, C_H = 16, C_I = 19 }; // axis; mass, first moment, inertia about the origin

// each body's own inertia about its origin, world axes, from its pose in W
static void crb_body(const sprModel* m, int i, double* W) {
  const double* R = W + W_R;
  double c[3], tmp[9], Ic[9];
  const double mass = m->body_mass[i];
  m3_mulv(c, R, m->body_com + 3 * i);
  m3_mul(tmp, R, m->body_inertia + 9 * i);
  m3_mult(Ic, tmp, R);
  W[C_M] = mass;
  v3_scale(W + C_H, c, mass);
  const double cc = v3_dot(c, c);
  for (int r = 0; r < 3; r++)
    for (int k = 0; k < 3; k++) W[C_I + 3 * r + k] = Ic[3 * r + k] + mass * ((r == k) * cc - c[r] * c[k]);
}

// poses from q, joint axes (world) and each body's own inertia about its origin
static void crb_setup(const sprModel* m, const double* q, double* work) {
  for (int i = 0; i < m->nbody; i++) {
    double* W = work + W_STRIDE * i;
    if (i == 0) {
      root_pose(m, q, W + W_R, W + W_P);
      v3_set(W + C_A, 0, 0, 0);
    } else {
      const double* P = work + W_STRIDE * m->body_parent[i];
      child_pose(m, i, q, P + W_R, P + W_P, W + W_R, W + W_P, W + C_A);
    }
    crb_body(m, i, W);
  }
}

// the same from evaluated poses: a joint's axis is fixed in its child body (the joint's own
// rotation is about it), so a = R_child axis and no trigonometry is needed
static void crb_setup_poses(const sprModel* m, const double* xpos, const double* xrot, double* work) {
  for (int i = 0; i < m->nbody; i++) {
    double* W = work + W_STRIDE * i;
    memcpy(W + W_R, xrot + 9 * i, 9 * sizeof(double));
    v3_copy(W + W_P, xpos + 3 * i);
    if (i == 0)
      v3_set(W + C_A, 0, 0, 0);
    else
      m3_mulv(W + C_A, W + W_R, m->jnt_axis + 3 * i);
    crb_body(m, i, W);
  }
}

// add body i's composite inertia, moved to its parent's origin, to the parent's
static void crb_to_parent(const sprModel* m, double* work, int i) {
  const double* W = work + W_STRIDE * i;
  const double M = W[C_M], *h = W + C_H, *I = W + C_I;
  double* P = work + W_STRIDE * m->body_parent[i];
  double r[3]; // this origin - parent origin
  v3_sub(r, W + W_P, P + W_P);
  const double rr = v3_dot(r, r), rh = v3_dot(r, h);
  for (int a = 0; a < 3; a++)
    for (int k = 0; k < 3; k++)
      P[C_I + 3 * a + k] += I[3 * a + k] + M * ((a == k) * rr - r[a] * r[k]) + 2 * (a == k) * rh - h[a] * r[k] -
                            r[a] * h[k];
  for (int k = 0; k < 3; k++) P[C_H + k] += h[k] + M * r[k];
  P[C_M] += M;
}

// momentum (f, n) about the origin of the composite inertia in W for the twist s = (w, v)
static void crb_apply(const double* W, const double* s, double* f, double* n) {
  double t[3];
  v3_scale(f, s + 3, W[C_M]);
  v3_cross(t, s, W + C_H);
  v3_add(f, f, t);
  m3_mulv(n, W + C_I, s);
  v3_cross(t, W + C_H, s + 3);
  v3_add(n, n, t);
}

// the root's unit twists (w, v_origin), one per root velocity, as root_motion() reads them
static int root_twists(const sprModel* m, double S[6][6]) {
  memset(S, 0, 36 * sizeof(double));
  switch (m->root_type) {
    case SPR_ROOT_FIXED: return 0;
    case SPR_ROOT_SLIDER: v3_copy(S[0] + 3, m->jnt_axis); return 1;
    case SPR_ROOT_PLANAR_XZ: S[0][3] = 1; S[1][5] = 1; return 2;
    case SPR_ROOT_PLANAR_XZ_PITCH: S[0][3] = 1; S[1][5] = 1; S[2][1] = 1; return 3;
    case SPR_ROOT_FLOATING:
      for (int k = 0; k < 3; k++) S[k][3 + k] = S[3 + k][k] = 1;
      return 6;
  }
  return 0;
}

// joint i's unit twist (i > 0, one velocity)
static void joint_twist(const sprModel* m, const double* work, int i, double* s) {
  const double* a = work + W_STRIDE * i + C_A;
  const int rev = m->jnt_type[i] == SPR_JOINT_REVOLUTE;
  v3_set(s, 0, 0, 0);
  v3_set(s + 3, 0, 0, 0);
  v3_copy(rev ? s : s + 3, a);
}

static double twist_dot(const double* s, const double* f, const double* n) { return v3_dot(s, n) + v3_dot(s + 3, f); }

// M from the setup in work
static void crba(const sprModel* m, double* M, double* work) {
  const int nb = m->nbody, nv = m->nv;
  double S0[6][6];
  const int nr = root_twists(m, S0);
  memset(M, 0, (size_t)nv * nv * sizeof(double));
  for (int i = nb - 1; i > 0; i--) {
    if (m->jnt_nv[i]) {
      const int di = m->jnt_dadr[i];
      double s[6], f[3], n[3];
      joint_twist(m, work, i, s);
      crb_apply(work + W_STRIDE * i, s, f, n);
      M[di * nv + di] = twist_dot(s, f, n);
      // up the path to the root, the momentum about each ancestor's origin
      for (int j = i; j > 0;) {
        const int pa = m->body_parent[j];
        double r[3], t[3];
        v3_sub(r, work + W_STRIDE * j + W_P, work + W_STRIDE * pa + W_P);
        v3_cross(t, r, f);
        v3_add(n, n, t);
        j = pa;
        if (j > 0 && m->jnt_nv[j]) {
          const int dj = m->jnt_dadr[j];
          double sj[6];
          joint_twist(m, work, j, sj);
          M[di * nv + dj] = M[dj * nv + di] = twist_dot(sj, f, n);
        }
      }
      for (int k = 0; k < nr; k++) M[di * nv + k] = M[k * nv + di] = twist_dot(S0[k], f, n);
    }
    crb_to_parent(m, work, i);
  }
  for (int k = 0; k < nr; k++) {
    double f[3], n[3];
    crb_apply(work, S0[k], f, n);
    for (int l = 0; l <= k; l++) M[l * nv + k] = M[k * nv + l] = twist_dot(S0[l], f, n);
  }
}

void spr__crba(const sprModel* m, const double* q, double* M, double* work) {
  crb_setup(m, q, work);
  crba(m, M, work);
}

void spr__crba_poses(const sprModel* m, const double* xpos, const double* xrot, double* M, double* work) {
  crb_setup_poses(m, xpos, xrot, work);
  crba(m, M, work);
}

// Diagonal of the joint-space mass matrix (armature included) in O(n): M_jj is the subtree's
// inertia about joint j's axis through the joint origin (revolute) or its mass (prismatic, root
// translations). Equal to the diagonal of spr_mass_matrix (tests/test_engine.c), without its n
// RNEA passes, and without spr__crba's nv x nv matrix.
int spr__mass_diag(const sprModel* m, const double* q, double* Md) {
  const int nb = m->nbody;
  double* work = malloc(spr__rnea_work_size(m) * sizeof(double));
  if (!work) return -1;
  crb_setup(m, q, work);
  for (int i = nb - 1; i > 0; i--) {
    const double* W = work + W_STRIDE * i;
    if (m->jnt_nv[i]) {
      const double* a = W + C_A;
      double Ia[3];
      m3_mulv(Ia, W + C_I, a);
      Md[m->jnt_dadr[i]] = m->jnt_type[i] == SPR_JOINT_REVOLUTE ? v3_dot(a, Ia) : W[C_M];
    }
    crb_to_parent(m, work, i);
  }
  const double M = work[C_M], *I0 = work + C_I;
  switch (m->root_type) {
    case SPR_ROOT_FIXED: break;
    case SPR_ROOT_SLIDER: Md[0] = M; break;
    case SPR_ROOT_PLANAR_XZ: Md[0] = Md[1] = M; break;
    case SPR_ROOT_PLANAR_XZ_PITCH: Md[0] = Md[1] = M; Md[2] = I0[4]; break;
    case SPR_ROOT_FLOATING: Md[0] = Md[1] = Md[2] = M; Md[3] = I0[0]; Md[4] = I0[4]; Md[5] = I0[8]; break;
  }
  for (int k = 0; k < m->nv; k++) Md[k] += m->dof_armature[k];
  free(work);
  return 0;
}
