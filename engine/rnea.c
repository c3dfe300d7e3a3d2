/* sprung — engine/rnea.c: the recursive Newton-Euler algorithm in world coordinates, forces taken about each
 * body's frame origin: the mass matrix's columns, the bias forces and inverse dynamics, independent
 * of the backend. */
#include <stdlib.h>
#include <string.h>

#include "rbd.h"

size_t spr__rnea_work_size(const sprModel* m) { return (size_t)m->nbody * W_STRIDE; }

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
      spr__root_pose(m, q, R, p);
      spr__root_motion(m, qd, w, v);
      spr__root_motion(m, qdd, al, a);
    } else {
      const double* P = work + W_STRIDE * m->body_parent[i];
      const double *wp = P + W_W, *vp = P + W_V, *alp = P + W_AL, *ap = P + W_A;
      double a_w[3], r[3], t[3], t2[3];
      spr__child_pose(m, i, q, P + W_R, P + W_P, R, p, a_w);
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
        case SPR_ROOT_PLANAR_XZ:
          t0[0] = f[0];
          t0[1] = f[2];
          break;
        case SPR_ROOT_PLANAR_XZ_PITCH:
          t0[0] = f[0];
          t0[1] = f[2];
          t0[2] = n[1];
          break;
        case SPR_ROOT_FLOATING:
          v3_copy(t0, f);
          v3_copy(t0 + 3, n);
          break;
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
