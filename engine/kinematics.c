/* sprung — engine/kinematics.c: forward kinematics by sprung's own recursion (body frames and velocities
 * from q, qd; used by inverse dynamics and by the tests that check the backend) and the position
 * update q (+) h v with the floating root's quaternion. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rbd.h"

void spr__kinematics_rbd(const sprModel* m, const double* q, const double* qd, double* xpos, double* xrot,
                         double* omega, double* vorigin) {
  for (int i = 0; i < m->nbody; i++) {
    double* R = xrot + 9 * i;
    double* p = xpos + 3 * i;
    double* w = omega + 3 * i;
    double* v = vorigin + 3 * i;
    if (i == 0) {
      spr__root_pose(m, q, R, p);
      spr__root_motion(m, qd, w, v);
      continue;
    }
    int pa = m->body_parent[i];
    double a_w[3], r[3], t[3];
    spr__child_pose(m, i, q, xrot + 9 * pa, xpos + 3 * pa, R, p, a_w);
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

// R (row-major) turns about y alone: its y row and column are exactly those of the identity
static int y_turn(const double* R) { return R[1] == 0 && R[3] == 0 && R[4] == 1 && R[5] == 0 && R[7] == 0; }

int spr__model_planar(const sprModel* m) {
  switch (m->root_type) {
    case SPR_ROOT_FIXED:
    case SPR_ROOT_PLANAR_XZ:
    case SPR_ROOT_PLANAR_XZ_PITCH: break;
    case SPR_ROOT_SLIDER:
      if (m->jnt_axis[1] != 0) return 0;
      break;
    default: return 0;
  }
  for (int i = 0; i < m->njoint; i++) {
    const double* a = m->jnt_axis + 3 * i;
    if (!y_turn(m->jnt_rot + 9 * i)) return 0;
    if (i > 0 && m->jnt_type[i] == SPR_JOINT_REVOLUTE && !(a[0] == 0 && a[2] == 0 && fabs(a[1]) == 1)) return 0;
    if (i > 0 && m->jnt_type[i] == SPR_JOINT_PRISMATIC && a[1] != 0) return 0;
  }
  return 1;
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
