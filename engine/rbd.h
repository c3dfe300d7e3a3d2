/* sprung — engine/rbd.h: what sprung's own rigid-body algorithms share (engine/kinematics.c,
 * rnea.c, crba.c): the per-body work layout and the root and joint pose recursions, inline so that
 * each algorithm's inner loop keeps them. Independent of the backend.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_RBD_H
#define SPRUNG_RBD_H

#include <string.h>

#include "internal.h"
#include "mathx.h"

// one body's slots in the algorithms' work array: rotation, origin, angular and linear velocity,
// angular and linear acceleration, force and moment about the origin
enum { W_R = 0, W_P = 9, W_W = 12, W_V = 15, W_AL = 18, W_A = 21, W_F = 24, W_N = 27, W_STRIDE = 30 };

static const double kY[3] = {0, 1, 0}; // the planar root pitches about y

// pose of the root body (body 0) from its coordinates
static inline void spr__root_pose(const sprModel* m, const double* q, double* R, double* p) {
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
static inline void spr__root_motion(const sprModel* m, const double* v, double* w, double* lin) {
  v3_set(w, 0, 0, 0);
  v3_set(lin, 0, 0, 0);
  switch (m->root_type) {
    case SPR_ROOT_FIXED: break;
    case SPR_ROOT_SLIDER: v3_scale(lin, m->jnt_axis, v[0]); break;
    case SPR_ROOT_PLANAR_XZ: v3_set(lin, v[0], 0, v[1]); break;
    case SPR_ROOT_PLANAR_XZ_PITCH:
      v3_set(lin, v[0], 0, v[1]);
      v3_set(w, 0, v[2], 0);
      break;
    case SPR_ROOT_FLOATING:
      v3_copy(lin, v);
      v3_copy(w, v + 3);
      break;
  }
}

// pose of body i from its parent's pose; a_w receives the joint axis in world
static inline void spr__child_pose(const sprModel* m, int i, const double* q, const double* Rp, const double* pp,
                                   double* R, double* p, double* a_w) {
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

#endif
