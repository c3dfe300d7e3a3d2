/* sprung — engine/crba.c: the composite rigid-body algorithm: the joint-space mass matrix (and its diagonal
 * in O(n)) from composite inertias, for reflected inertia and the prescribed joints' corrections. */
#include <stdlib.h>
#include <string.h>

#include "rbd.h"

// ---------------------------------------------------------------- composite rigid bodies
//
// Composite rigid-body inertias, accumulated leaves-first about each body's origin in world
// axes: mass, first moment h = mass (COM - origin) and the inertia about the origin. Acting on
// a twist (w, v_origin) such an inertia gives the momentum (f, n) about the origin:
//   f = mass v + w x h,  n = I w + h x v.
// A joint's motion is the unit twist s = (a, 0) (revolute: the axis passes through the child
// body's origin) or (0, a) (prismatic), a in world axes; the root's are spr__root_motion()'s unit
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
      spr__root_pose(m, q, W + W_R, W + W_P);
      v3_set(W + C_A, 0, 0, 0);
    } else {
      const double* P = work + W_STRIDE * m->body_parent[i];
      spr__child_pose(m, i, q, P + W_R, P + W_P, W + W_R, W + W_P, W + C_A);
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
      P[C_I + 3 * a + k] +=
          I[3 * a + k] + M * ((a == k) * rr - r[a] * r[k]) + 2 * (a == k) * rh - h[a] * r[k] - r[a] * h[k];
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

// the root's unit twists (w, v_origin), one per root velocity, as spr__root_motion() reads them
static int root_twists(const sprModel* m, double S[6][6]) {
  memset(S, 0, 36 * sizeof(double));
  switch (m->root_type) {
    case SPR_ROOT_FIXED: return 0;
    case SPR_ROOT_SLIDER: v3_copy(S[0] + 3, m->jnt_axis); return 1;
    case SPR_ROOT_PLANAR_XZ:
      S[0][3] = 1;
      S[1][5] = 1;
      return 2;
    case SPR_ROOT_PLANAR_XZ_PITCH:
      S[0][3] = 1;
      S[1][5] = 1;
      S[2][1] = 1;
      return 3;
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

// M from the setup in work; full = 0: the lower triangle along the DOF tree only (what a
// factorisation along the tree reads), no clearing
static void crba(const sprModel* m, double* M, double* work, int full) {
  const int nb = m->nbody, nv = m->nv;
  double S0[6][6];
  const int nr = root_twists(m, S0);
  if (full) memset(M, 0, (size_t)nv * nv * sizeof(double));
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
          M[di * nv + dj] = twist_dot(sj, f, n);
          if (full) M[dj * nv + di] = M[di * nv + dj];
        }
      }
      for (int k = 0; k < nr; k++) {
        M[di * nv + k] = twist_dot(S0[k], f, n);
        if (full) M[k * nv + di] = M[di * nv + k];
      }
    }
    crb_to_parent(m, work, i);
  }
  for (int k = 0; k < nr; k++) {
    double f[3], n[3];
    crb_apply(work, S0[k], f, n);
    for (int l = 0; l <= k; l++) {
      M[k * nv + l] = twist_dot(S0[l], f, n);
      if (full) M[l * nv + k] = M[k * nv + l];
    }
  }
}

void spr__crba(const sprModel* m, const double* q, double* M, double* work) {
  crb_setup(m, q, work);
  crba(m, M, work, 1);
}

void spr__crba_poses(const sprModel* m, const double* xpos, const double* xrot, double* M, double* work) {
  crb_setup_poses(m, xpos, xrot, work);
  crba(m, M, work, 1);
}

// ---------------------------------------------------------------- bias forces on the same set-up
//
// Newton-Euler at qdd = 0 on the evaluated poses and angular velocities, each body's own inertia
// about its origin taken from the composite set-up before the CRBA accumulates it. At qdd = 0
// the root does not accelerate (its velocities are world-frame origin velocity and omega) and
//   alpha_i = alpha_p + (w_p x a) qd_i                          (revolute),
//   acc_i   = acc_p + alpha_p x r + w_p x (w_p x r) [+ 2 (w_p x a) qd_i, prismatic],
// r the origin offset from the parent's; the wrench about the origin for body (m, h = m c, I_o):
//   f = m acc + alpha x h + w x (w x h),  n = I_o alpha + w x I_o w + h x acc,
// less the applied wrench (force F at the COM, moment T about it): f -= F, n -= T + c x F.
enum { B_AL = 0, B_A = 3, B_F = 6, B_N = 9, B_STRIDE = 12 };

size_t spr__crba_bias_work_size(const sprModel* m) { return (size_t)m->nbody * (W_STRIDE + B_STRIDE); }

void spr__crba_bias_poses(const sprModel* m, const double* xpos, const double* xrot, const double* omega,
                          const double* qd, const double* xfrc, double* M, double* bias, double* work) {
  const int nb = m->nbody;
  double* B = work + (size_t)W_STRIDE * nb;
  crb_setup_poses(m, xpos, xrot, work);
  for (int i = 0; i < nb; i++) {
    const double* W = work + W_STRIDE * i;
    double* X = B + B_STRIDE * i;
    double *al = X + B_AL, *acc = X + B_A, *f = X + B_F, *n = X + B_N;
    const double* w = omega + 3 * i;
    if (i == 0) {
      v3_set(al, 0, 0, 0);
      v3_set(acc, 0, 0, 0);
    } else {
      const int pa = m->body_parent[i];
      const double* Xp = B + B_STRIDE * pa;
      const double* wp = omega + 3 * pa;
      double r[3], t[3], t2[3];
      v3_sub(r, W + W_P, work + W_STRIDE * pa + W_P);
      v3_copy(al, Xp + B_AL);
      v3_cross(t, Xp + B_AL, r);
      v3_add(acc, Xp + B_A, t);
      v3_cross(t, wp, r);
      v3_cross(t2, wp, t);
      v3_add(acc, acc, t2);
      if (m->jnt_nv[i]) {
        const double qdi = qd[m->jnt_dadr[i]];
        double c[3];
        v3_cross(c, wp, W + C_A);
        if (m->jnt_type[i] == SPR_JOINT_REVOLUTE)
          v3_addscl(al, c, qdi);
        else
          v3_addscl(acc, c, 2.0 * qdi);
      }
    }
    const double mass = W[C_M], *h = W + C_H, *I = W + C_I;
    const double* F = xfrc + 6 * i;
    double t[3], t2[3], Iw[3], c[3];
    v3_scale(f, acc, mass);
    v3_cross(t, al, h);
    v3_add(f, f, t);
    v3_cross(t, w, h);
    v3_cross(t2, w, t);
    v3_add(f, f, t2);
    m3_mulv(n, I, al);
    m3_mulv(Iw, I, w);
    v3_cross(t, w, Iw);
    v3_add(n, n, t);
    v3_cross(t, h, acc);
    v3_add(n, n, t);
    m3_mulv(c, W + W_R, m->body_com + 3 * i);
    v3_cross(t, c, F);
    v3_sub(f, f, F);
    n[0] -= F[3] + t[0];
    n[1] -= F[4] + t[1];
    n[2] -= F[5] + t[2];
  }
  for (int i = nb - 1; i > 0; i--) {
    const double* X = B + B_STRIDE * i;
    const double *f = X + B_F, *n = X + B_N;
    if (m->jnt_nv[i]) {
      const double* a = work + W_STRIDE * i + C_A;
      bias[m->jnt_dadr[i]] = m->jnt_type[i] == SPR_JOINT_REVOLUTE ? v3_dot(a, n) : v3_dot(a, f);
    }
    const int pa = m->body_parent[i];
    double* Xp = B + B_STRIDE * pa;
    double r[3], t[3];
    v3_sub(r, work + W_STRIDE * i + W_P, work + W_STRIDE * pa + W_P);
    v3_add(Xp + B_F, Xp + B_F, f);
    v3_cross(t, r, f);
    v3_add(Xp + B_N, Xp + B_N, n);
    v3_add(Xp + B_N, Xp + B_N, t);
  }
  const double *f0 = B + B_F, *n0 = B + B_N;
  switch (m->root_type) {
    case SPR_ROOT_FIXED: break;
    case SPR_ROOT_SLIDER: bias[0] = v3_dot(m->jnt_axis, f0); break;
    case SPR_ROOT_PLANAR_XZ:
      bias[0] = f0[0];
      bias[1] = f0[2];
      break;
    case SPR_ROOT_PLANAR_XZ_PITCH:
      bias[0] = f0[0];
      bias[1] = f0[2];
      bias[2] = n0[1];
      break;
    case SPR_ROOT_FLOATING:
      v3_copy(bias, f0);
      v3_copy(bias + 3, n0);
      break;
  }
  crba(m, M, work, 0);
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
    case SPR_ROOT_PLANAR_XZ_PITCH:
      Md[0] = Md[1] = M;
      Md[2] = I0[4];
      break;
    case SPR_ROOT_FLOATING:
      Md[0] = Md[1] = Md[2] = M;
      Md[3] = I0[0];
      Md[4] = I0[4];
      Md[5] = I0[8];
      break;
  }
  for (int k = 0; k < m->nv; k++) Md[k] += m->dof_armature[k];
  free(work);
  return 0;
}
