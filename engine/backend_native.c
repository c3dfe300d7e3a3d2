/* sprung — engine/backend_native.c: sprung's own articulated-body algorithm (Featherstone) as a
 * backend, beside Bullet's btMultiBody (engine/backend_bullet.cpp), with the same inputs and outputs.
 *
 * Every spatial quantity is expressed in world axes about one point O: the root body's origin at
 * the current state. A world frame needs no per-joint transform of the articulated inertias
 * (children add to parents as they are); taking O at the root and not the world origin keeps the
 * lever arms of a robot that has walked far from the origin short. Motion vectors are (omega,
 * velocity of the body point at O), force vectors (moment about O, force).
 *
 * set_state computes the world kinematics (poses, spatial velocities, velocity-product
 * accelerations) once; kinematics() hands them to sprung, forward_dynamics() runs the inertia,
 * backward and forward passes on them. The root joint is one block of 0 (fixed), 1 (slider),
 * 2 (planar xz), 3 (planar xz + pitch) or 6 (floating) DOFs with constant columns S0 at O, its
 * articulated inertia solved by a Cholesky factor kept for minv_column. Bodies welded to their
 * parent by fixed joints are one rigid body with it here (their masses, COMs and inertias summed
 * once per model: engine/fuse.c); the model keeps them as bodies, so their frames, names and kinematics stay.
 * Armature is not in M here, as with Bullet: engine/step.c corrects for it. All scratch is
 * allocated at create, O(n). A model that moves in the xz plane alone (the drop tests, the
 * standard man) takes the same passes on 3-component vectors (the planar section below). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rbd.h"

struct sprBackend {
  int nb, nr;      // bodies; root DOFs
  int planar;      // the model moves in the xz plane: the planar section's functions, on 3-vectors
  double S0[36];   // root columns (6 x nr, column k at S0 + 6k): (omega, velocity at O) per unit qd
  double H0[36];   // Cholesky factor (lower, row-major nr x nr) of S0^T IA0 S0 from the last pass
  double c0[6];    // root velocity-product acceleration
  double proot[3]; // O: the root body's origin, world
  int* dof;        // (nb) the body's DOF, -1 = fixed joint (and the root)
  double* R;       // (nb x 9) body -> world, row-major
  double* p;       // (nb x 3) body origin, world
  double* xcom;    // (nb x 3) COM, world
  double* c;       // (nb x 3) COM - O
  double* S;       // (nb x 6) joint motion per unit qd
  double* v;       // (nb x 6) spatial velocity
  double* cb;      // (nb x 6) velocity-product acceleration of the joint
  double* IA;      // (nb x 36) articulated inertia, column-major (IA + 6 j is column j)
  double* pA;      // (nb x 6) articulated bias force
  double* U;       // (nb x 6) IA S
  double* Dinv;    // (nb) 1 / (S^T IA S)
  double* u;       // (nb) tau - S^T pA
  double* a;       // (nb x 6) spatial acceleration
  int* mark;       // (nb) minv_apply: bodies on the paths of tau's DOFs, marked with stamp
  int stamp;
  int* cpath; // bodies on the paths from the root to the coupled DOFs, parents first
  int ncpath;
  // bodies welded to their parent (fixed joints) move as one rigid body with the nearest body
  // above them that has a DOF (or the root): the model's fusion plan (engine/fuse.c)
  const int* group;       // (nb) the group's head (itself for a body with a DOF and the root)
  const double* gmass;    // (nb) group mass, at the head
  const double* gcom;     // (nb x 3) group COM in the head's frame
  const double* ginertia; // (nb x 9) group inertia about the group COM, the head's axes
};

// o = v x u (motion cross motion)
static inline void crm(double* o, const double* v, const double* u) {
  double t[3];
  v3_cross(o, v, u);
  v3_cross(o + 3, v, u + 3);
  v3_cross(t, v + 3, u);
  v3_add(o + 3, o + 3, t);
}

static inline double dot6(const double* a, const double* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4] + a[5] * b[5];
}

// Pairs of doubles in one register (GCC/Clang vector extensions; plain code where the target
// has no vector unit): the 6 x 6 updates below on pairs of rows. Each lane does the scalar
// code's operations in its order, so the results are the same bits.
typedef double v2d __attribute__((vector_size(16)));
static inline v2d ld2(const double* p) {
  v2d v;
  memcpy(&v, p, sizeof v);
  return v;
}
static inline void st2(double* p, v2d v) { memcpy(p, &v, sizeof v); }

// o = A x, A 6 x 6 column-major: column by column, rows in pairs; each row sums its terms in
// dot6's order (j = 0 .. 5), so the bits are a dot product's
static inline void mul6(double* o, const double* A, const double* x) {
  v2d o0 = ld2(A) * x[0], o1 = ld2(A + 2) * x[0], o2 = ld2(A + 4) * x[0];
  for (int j = 1; j < 6; j++) {
    const double* c = A + 6 * j;
    o0 += ld2(c) * x[j];
    o1 += ld2(c + 2) * x[j];
    o2 += ld2(c + 4) * x[j];
  }
  st2(o, o0);
  st2(o + 2, o1);
  st2(o + 4, o2);
}

// H (lower, row-major nr x nr) replaced by its Cholesky factor; -1 if not positive definite
static int root_cholesky(double* H, int nr) {
  for (int j = 0; j < nr; j++) {
    double d = H[nr * j + j];
    for (int k = 0; k < j; k++) d -= H[nr * j + k] * H[nr * j + k];
    if (!(d > 0)) return -1;
    d = sqrt(d);
    H[nr * j + j] = d;
    for (int r = j + 1; r < nr; r++) {
      double x = H[nr * r + j];
      for (int k = 0; k < j; k++) x -= H[nr * r + k] * H[nr * j + k];
      H[nr * r + j] = x / d;
    }
  }
  return 0;
}

// the root block's solve with the Cholesky factor in H0 (root_factor, pl_root_factor)
static void root_solve(const sprBackend* b, double* x) {
  const int nr = b->nr;
  const double* H = b->H0;
  for (int r = 0; r < nr; r++) {
    double s = x[r];
    for (int k = 0; k < r; k++) s -= H[nr * r + k] * x[k];
    x[r] = s / H[nr * r + r];
  }
  for (int r = nr - 1; r >= 0; r--) {
    double s = x[r];
    for (int k = r + 1; k < nr; k++) s -= H[nr * k + r] * x[k];
    x[r] = s / H[nr * r + r];
  }
}

// The passes that touch no inertia matrix are one code for the general vectors (n = 6) and the
// planar ones (n = 3, below): always inlined with n a constant, so each keeps its fixed-size
// loops, and the dot products sum left to right as dot6 does.
#define NAT_INLINE static inline __attribute__((always_inline))

NAT_INLINE double dotn(const double* a, const double* b, int n) {
  double s = a[0] * b[0];
  for (int k = 1; k < n; k++) s += a[k] * b[k];
  return s;
}

// the root's accelerations from its articulated inertia (factored) and bias force f, tau_r the
// root's generalized forces (NULL = 0); c0 added when bias
NAT_INLINE void root_accel_n(sprBackend* b, const double* tau, const double* f, int bias, double* qdd, int n) {
  const int nr = b->nr;
  double* a0 = b->a;
  double x[6];
  for (int k = 0; k < nr; k++) x[k] = (tau ? tau[k] : 0.0) - dotn(b->S0 + n * k, f, n);
  root_solve(b, x);
  for (int j = 0; j < n; j++) a0[j] = bias ? b->c0[j] : 0.0;
  for (int k = 0; k < nr; k++) {
    qdd[k] = x[k];
    for (int j = 0; j < n; j++) a0[j] += b->S0[n * k + j] * x[k];
  }
}

// the root's acceleration (nr = 0: none), then a_i = a_parent + cb_i, qdd_i = D^-1 (u_i - U_i .
// a_i), a_i += S_i qdd_i; coupled: only on the bodies of the couplings' paths (cpath), no bias
NAT_INLINE void forward_n(sprBackend* b, const sprModel* m, const double* tau, const double* f, int bias, int coupled,
                          double* qdd, int n) {
  if (b->nr)
    root_accel_n(b, tau, f, bias, qdd, n);
  else
    for (int j = 0; j < n; j++) b->a[j] = 0;
  const int nloop = coupled ? b->ncpath : b->nb - 1;
  for (int c = 0; c < nloop; c++) {
    const int i = coupled ? b->cpath[c] : c + 1;
    double* a = b->a + n * i;
    const double* ap = b->a + n * m->body_parent[i];
    const int k = b->dof[i];
    const double* cb = b->cb + n * i;
    if (bias && k >= 0)
      for (int j = 0; j < n; j++) a[j] = ap[j] + cb[j];
    else
      for (int j = 0; j < n; j++) a[j] = ap[j];
    if (k < 0) continue;
    const double* S = b->S + n * i;
    const double x = (b->u[i] - dotn(b->U + n * i, a, n)) * b->Dinv[i];
    qdd[k] = x;
    for (int j = 0; j < n; j++) a[j] += S[j] * x;
  }
}

// column dof of M^-1: unit tau at dof, no velocity, gravity or wrench, on the articulated
// inertias of the last forward_dynamics. The bias forces are non-zero only on dof's path to
// the root, so the backward pass walks that path alone; the forward pass is O(n).
NAT_INLINE void minv_column_n(sprBackend* b, const sprModel* m, int dof, double* out, int n) {
  for (int i = 1; i < b->nb; i++) b->u[i] = 0.0;
  double f[6] = {0, 0, 0, 0, 0, 0};
  double e[6] = {0, 0, 0, 0, 0, 0};
  if (dof < b->nr) {
    e[dof] = 1.0;
  } else {
    int i = m->dof_joint[dof];
    double uD = b->Dinv[i]; // u = 1 at the column's DOF, pA = 0 below it
    b->u[i] = 1.0;
    for (int j = 0; j < n; j++) f[j] = b->U[n * i + j] * uD;
    for (i = m->body_parent[i]; i > 0; i = m->body_parent[i]) {
      if (b->dof[i] < 0) continue;
      const double u = -dotn(b->S + n * i, f, n);
      b->u[i] = u;
      uD = u * b->Dinv[i];
      for (int j = 0; j < n; j++) f[j] += b->U[n * i + j] * uD;
    }
  }
  forward_n(b, m, e, f, 0, 0, out, n);
}

// M^-1 tau's backward pass over the bodies nat_minv_apply marked (the bias forces of tau alone
// on the last pass's articulated inertias), deepest first; then the forward pass
NAT_INLINE void minv_apply_n(sprBackend* b, const sprModel* m, const double* tau, int coupled, double* out, int n) {
  const int st = b->stamp;
  for (int i = b->nb - 1; i > 0; i--) {
    if (b->mark[i] != st) {
      b->u[i] = 0.0;
      continue;
    }
    const double* pA = b->pA + n * i;
    double* pAp = b->pA + n * m->body_parent[i];
    const int k = b->dof[i];
    if (k < 0) {
      for (int j = 0; j < n; j++) pAp[j] += pA[j];
      continue;
    }
    const double u = tau[k] - dotn(b->S + n * i, pA, n);
    const double uD = u * b->Dinv[i];
    const double* U = b->U + n * i;
    b->u[i] = u;
    for (int j = 0; j < n; j++) pAp[j] += pA[j] + U[j] * uD;
  }
  forward_n(b, m, tau, b->pA, 0, coupled, out, n);
}

// ---------------------------------------------------------------- planar models
// A model that moves in the world xz plane whatever q (spr__model_planar: every joint turns
// about y or slides in the plane, on a root that moves in it) needs three components per
// spatial vector: motion (omega_y, v_x, v_z), force (moment_y, f_x, f_z), at O as above, and a
// 3 x 3 inertia per body from its mass, its COM's x and z and its Iyy about the COM (Iyy is the
// same in every frame turned about y). A body's other inertia products and its y offsets load
// only the forces that hold the motion in the plane, which the generalized forces never see, so
// this is the same dynamics as the general pass (equal to round-off: tests/test_backends.c) for
// about two fifths of its instructions (with the kinematics, on a BioBiped drop). The struct's
// arrays hold the 3-vectors with stride 3 and the inertias (3 x 3, row-major) with stride 9; R,
// p, xcom and c are as in the general pass.

static inline double dot3p(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static inline void mul3p(double* o, const double* A, const double* x) {
  o[0] = A[0] * x[0] + A[1] * x[1] + A[2] * x[2];
  o[1] = A[3] * x[0] + A[4] * x[1] + A[5] * x[2];
  o[2] = A[6] * x[0] + A[7] * x[1] + A[8] * x[2];
}

// o = v x u (motion cross motion) in the plane: the angular part is zero
static inline void crm_p(double* o, const double* v, const double* u) {
  o[0] = 0;
  o[1] = v[0] * u[2] - u[0] * v[2];
  o[2] = u[0] * v[1] - v[0] * u[1];
}

// the rotation about y by (c, s) = (cos, sin), row-major
static inline void y_rot(double* R, double c, double s) {
  R[0] = c, R[1] = 0, R[2] = s;
  R[3] = 0, R[4] = 1, R[5] = 0;
  R[6] = -s, R[7] = 0, R[8] = c;
}

// the root's columns (3 x nr, column k at S0 + 3k) at O = the root origin
static void pl_root_columns(sprBackend* b, const sprModel* m) {
  double* S0 = b->S0;
  switch (m->root_type) {
    case SPR_ROOT_SLIDER:
      S0[1] = m->jnt_axis[0];
      S0[2] = m->jnt_axis[2];
      break;
    case SPR_ROOT_PLANAR_XZ_PITCH: S0[6] = 1; /* fall through */
    case SPR_ROOT_PLANAR_XZ:
      S0[1] = 1;
      S0[3 + 2] = 1;
      break;
    default: break;
  }
}

static void pl_set_state(sprBackend* b, const sprModel* m, const double* q, const double* qd) {
  const int nb = b->nb;
  const double* O = b->p;
  // the root (spr__root_pose and spr__root_motion in the plane)
  double c = m->jnt_rot[0], s = m->jnt_rot[2], w = 0, lx = 0, lz = 0;
  v3_copy(b->p, m->jnt_pos);
  switch (m->root_type) {
    case SPR_ROOT_SLIDER:
      v3_addscl(b->p, m->jnt_axis, q[0]);
      lx = m->jnt_axis[0] * qd[0];
      lz = m->jnt_axis[2] * qd[0];
      break;
    case SPR_ROOT_PLANAR_XZ_PITCH: {
      const double cq = cos(q[2]), sq = sin(q[2]), c0 = c;
      c = cq * c0 - sq * s;
      s = sq * c0 + cq * s;
      w = qd[2];
    }
    /* fall through */
    case SPR_ROOT_PLANAR_XZ:
      b->p[0] += q[0];
      b->p[2] += q[1];
      lx = qd[0];
      lz = qd[1];
      break;
    default: break;
  }
  y_rot(b->R, c, s);
  v3_copy(b->proot, b->p);
  b->v[0] = w, b->v[1] = lx, b->v[2] = lz;
  b->c0[0] = 0, b->c0[1] = -w * lz, b->c0[2] = w * lx; // (0, -omega x v of the origin), as above
  for (int i = 0; i < nb; i++) {
    double* R = b->R + 9 * i;
    double* p = b->p + 3 * i;
    if (i > 0) {
      const int pa = m->body_parent[i];
      const double* Rp = b->R + 9 * pa;
      const double* pp = b->p + 3 * pa;
      const double* o = m->jnt_pos + 3 * i;
      const double* Rf = m->jnt_rot + 9 * i;
      const double cp = Rp[0], sp = Rp[2];
      p[0] = pp[0] + (cp * o[0] + sp * o[2]);
      p[1] = pp[1] + o[1];
      p[2] = pp[2] + (cp * o[2] - sp * o[0]);
      c = cp * Rf[0] - sp * Rf[2]; // the joint frame
      s = sp * Rf[0] + cp * Rf[2];
      double* S = b->S + 3 * i;
      double* v = b->v + 3 * i;
      const double* vp = b->v + 3 * pa;
      v[0] = vp[0], v[1] = vp[1], v[2] = vp[2];
      const int k = b->dof[i];
      if (k >= 0) {
        const double qi = q[m->jnt_qadr[i]];
        const double* ax = m->jnt_axis + 3 * i;
        if (m->jnt_type[i] == SPR_JOINT_REVOLUTE) {
          const double a = ax[1], cq = cos(qi), sq = a * sin(qi), cj = c;
          c = cj * cq - s * sq;
          s = s * cq + cj * sq;
          S[0] = a;
          S[1] = -a * (p[2] - O[2]);
          S[2] = a * (p[0] - O[0]);
        } else { // prismatic: the axis in world
          S[0] = 0;
          S[1] = c * ax[0] + s * ax[2];
          S[2] = c * ax[2] - s * ax[0];
          p[0] += S[1] * qi;
          p[2] += S[2] * qi;
        }
        const double sq[3] = {S[0] * qd[k], S[1] * qd[k], S[2] * qd[k]};
        crm_p(b->cb + 3 * i, v, sq);
        v[0] += sq[0], v[1] += sq[1], v[2] += sq[2];
      } else {
        S[0] = S[1] = S[2] = 0;
        b->cb[3 * i] = b->cb[3 * i + 1] = b->cb[3 * i + 2] = 0;
      }
      y_rot(R, c, s);
    }
    const double* com = m->body_com + 3 * i;
    double* x = b->xcom + 3 * i;
    x[0] = p[0] + (R[0] * com[0] + R[2] * com[2]);
    x[1] = p[1] + com[1];
    x[2] = p[2] + (R[8] * com[2] + R[6] * com[0]);
    v3_sub(b->c + 3 * i, x, b->proot);
  }
}

static void pl_kinematics(sprBackend* b, double* xpos, double* xrot, double* xcom, double* omega, double* vcom) {
  const int nb = b->nb;
  memcpy(xpos, b->p, (size_t)nb * 3 * sizeof(double));
  memcpy(xrot, b->R, (size_t)nb * 9 * sizeof(double));
  memcpy(xcom, b->xcom, (size_t)nb * 3 * sizeof(double));
  for (int i = 0; i < nb; i++) {
    const double* v = b->v + 3 * i;
    const double* c = b->c + 3 * i;
    v3_set(omega + 3 * i, 0, v[0], 0);
    v3_set(vcom + 3 * i, v[1] + v[0] * c[2], 0, v[2] - v[0] * c[0]);
  }
}

// group g's planar inertia at O into IA_g and its velocity-product bias force into pA_g
static void pl_body_inertia(sprBackend* b, int g) {
  const double mass = b->gmass[g];
  const double* R = b->R + 9 * g;
  const double* gc = b->gcom + 3 * g;
  const double* p = b->p + 3 * g;
  const double* v = b->v + 3 * g;
  const double cx = (R[0] * gc[0] + R[2] * gc[2]) + p[0] - b->proot[0]; // the group COM - O
  const double cz = (R[8] * gc[2] + R[6] * gc[0]) + p[2] - b->proot[2];
  double* I = b->IA + 9 * g;
  I[0] = b->ginertia[9 * g + 4] + mass * (cx * cx + cz * cz);
  I[1] = I[3] = mass * cz;
  I[2] = I[6] = -mass * cx;
  I[4] = I[8] = mass;
  I[5] = I[7] = 0;
  // momentum h = m (v_O + omega x c); bias = v x* (L, h), of which only (v x h)_y and omega x h
  // lie in the plane
  const double hx = mass * (v[1] + v[0] * cz), hz = mass * (v[2] - v[0] * cx);
  double* pA = b->pA + 3 * g;
  pA[0] = v[2] * hx - v[1] * hz;
  pA[1] = v[0] * hz;
  pA[2] = -v[0] * hx;
}

// root_factor on 3-vectors
static int pl_root_factor(sprBackend* b) {
  const int nr = b->nr;
  double* H = b->H0;
  for (int r = 0; r < nr; r++) {
    double t[3];
    mul3p(t, b->IA, b->S0 + 3 * r);
    for (int k = 0; k <= r; k++) H[nr * r + k] = dot3p(b->S0 + 3 * k, t);
  }
  return root_cholesky(H, nr);
}

static void pl_forward_dynamics(sprBackend* b, const sprModel* m, const double* tau, const double* xfrc, double* qdd) {
  const int nb = b->nb;
  for (int i = 0; i < nb; i++)
    if (b->group[i] == i) pl_body_inertia(b, i);
  for (int i = 0; i < nb; i++) { // minus the applied wrenches, moved to O (body_wrench)
    const double* f = xfrc + 6 * i;
    const double* c = b->c + 3 * i;
    double* pA = b->pA + 3 * b->group[i];
    pA[0] -= f[4] + (c[2] * f[0] - c[0] * f[2]);
    pA[1] -= f[0];
    pA[2] -= f[2];
  }
  for (int i = nb - 1; i > 0; i--) {
    const int k = b->dof[i];
    if (k < 0) continue;
    double* IA = b->IA + 9 * i;
    const double* pA = b->pA + 3 * i;
    const int pa = b->group[m->body_parent[i]];
    double* IAp = b->IA + 9 * pa;
    double* pAp = b->pA + 3 * pa;
    const double* S = b->S + 3 * i;
    double* U = b->U + 3 * i;
    mul3p(U, IA, S);
    const double Dinv = 1.0 / dot3p(S, U);
    const double u = tau[k] - dot3p(S, pA);
    b->Dinv[i] = Dinv;
    b->u[i] = u;
    for (int r = 0; r < 3; r++) {
      const double f = U[r] * Dinv;
      for (int j = 0; j < 3; j++) IA[3 * r + j] -= f * U[j];
    }
    double t[3];
    mul3p(t, IA, b->cb + 3 * i);
    const double uD = u * Dinv;
    for (int r = 0; r < 3; r++) pAp[r] += pA[r] + t[r] + U[r] * uD;
    for (int j = 0; j < 9; j++) IAp[j] += IA[j];
  }
  double f[3] = {0, 0, 0};
  if (b->nr) {
    mul3p(f, b->IA, b->c0);
    for (int j = 0; j < 3; j++) f[j] += b->pA[j];
    if (pl_root_factor(b)) {
      for (int k = 0; k < m->nv; k++) qdd[k] = NAN;
      return;
    }
  }
  forward_n(b, m, tau, f, 1, 0, qdd, 3);
}

static void nat_destroy(sprBackend* b) {
  if (!b) return;
  free(b->dof);
  free(b->mark);
  free(b->cpath);
  free(b->R);
  free(b);
}

static sprBackend* nat_create(const sprModel* m, char* err, size_t errsz) {
  const int nb = m->nbody;
  sprBackend* b = calloc(1, sizeof *b);
  if (!b) goto nomem;
  b->nb = nb;
  b->nr = m->jnt_nv[0];
  b->dof = malloc((size_t)nb * sizeof(int));
  b->mark = calloc((size_t)nb, sizeof(int));
  // one block for every per-body double array
  const size_t per = 9 + 3 + 3 + 3 + 6 + 6 + 6 + 36 + 6 + 6 + 1 + 1 + 6;
  b->R = calloc((size_t)nb * per, sizeof(double));
  b->cpath = malloc((size_t)nb * sizeof(int));
  if (!b->dof || !b->mark || !b->cpath || !b->R) goto nomem;
  {
    const struct sprModelPriv* P = m->priv;
    for (int c = 0; c < 2 * P->ncouple; c++)
      for (int i = m->dof_joint[P->couple_dof[c]]; i > 0 && !b->mark[i]; i = m->body_parent[i]) b->mark[i] = 1;
    for (int i = 1; i < nb; i++)
      if (b->mark[i]) b->cpath[b->ncpath++] = i;
    memset(b->mark, 0, (size_t)nb * sizeof(int));
  }
  double* s = b->R + 9 * (size_t)nb;
#define TAKE(f, k) (b->f = s, s += (size_t)(k)*nb)
  TAKE(p, 3);
  TAKE(xcom, 3);
  TAKE(c, 3);
  TAKE(S, 6);
  TAKE(v, 6);
  TAKE(cb, 6);
  TAKE(IA, 36);
  TAKE(pA, 6);
  TAKE(U, 6);
  TAKE(Dinv, 1);
  TAKE(u, 1);
  TAKE(a, 6);
#undef TAKE
  b->group = m->priv->fuse_group;
  b->gmass = m->priv->fuse_mass;
  b->gcom = m->priv->fuse_com;
  b->ginertia = m->priv->fuse_inertia;
  for (int i = 0; i < nb; i++) b->dof[i] = i > 0 && m->jnt_nv[i] ? m->jnt_dadr[i] : -1;
  b->planar = m->priv->planar;
  if (b->planar) {
    pl_root_columns(b, m);
  } else {
    // root columns at O = the root origin (sprung's root velocities: engine/rbd.h, spr__root_motion)
    double* S0 = b->S0;
    switch (m->root_type) {
      case SPR_ROOT_FIXED: break;
      case SPR_ROOT_SLIDER: v3_copy(S0 + 3, m->jnt_axis); break;
      case SPR_ROOT_PLANAR_XZ_PITCH:
        S0[12 + 1] = 1; // pitch: omega along y; then x, z as planar
      /* fall through */
      case SPR_ROOT_PLANAR_XZ:
        S0[3] = 1;
        S0[6 + 5] = 1;
        break;
      case SPR_ROOT_FLOATING:
        for (int k = 0; k < 3; k++) {
          S0[6 * k + 3 + k] = 1;   // qd[k]: velocity of the origin
          S0[6 * (k + 3) + k] = 1; // qd[3 + k]: omega
        }
        break;
    }
  }
  if (b->nr != spr__root_info[m->root_type].nv) {
    spr__err(err, errsz, "internal error: root has %d DOFs, expected %d", b->nr, spr__root_info[m->root_type].nv);
    nat_destroy(b);
    return NULL;
  }
  return b;
nomem:
  spr__err(err, errsz, "out of memory creating the native backend");
  nat_destroy(b);
  return NULL;
}

static void nat_set_state(sprBackend* b, const sprModel* m, const double* q, const double* qd) {
  if (b->planar) {
    pl_set_state(b, m, q, qd);
    return;
  }
  const int nb = b->nb;
  double w0[3], l0[3];
  spr__root_pose(m, q, b->R, b->p);
  spr__root_motion(m, qd, w0, l0);
  v3_copy(b->proot, b->p);
  // at O = the root origin the spatial velocity is (omega, v of the origin); the origin moves,
  // so the root's spatial acceleration is S0 qdd + (0, -omega x v)
  v3_copy(b->v, w0);
  v3_copy(b->v + 3, l0);
  memset(b->c0, 0, sizeof b->c0);
  v3_cross(b->c0 + 3, l0, w0);
  memset(b->cb, 0, 6 * sizeof(double));
  for (int i = 0; i < nb; i++) {
    double* R = b->R + 9 * i;
    double* p = b->p + 3 * i;
    double* S = b->S + 6 * i;
    double* v = b->v + 6 * i;
    if (i > 0) {
      const int pa = m->body_parent[i];
      double aw[3], r[3];
      spr__child_pose(m, i, q, b->R + 9 * pa, b->p + 3 * pa, R, p, aw);
      memcpy(v, b->v + 6 * pa, 6 * sizeof(double));
      const int k = b->dof[i];
      if (k >= 0) {
        if (m->jnt_type[i] == SPR_JOINT_REVOLUTE) {
          v3_sub(r, p, b->proot);
          v3_copy(S, aw);
          v3_cross(S + 3, r, aw);
        } else {
          v3_set(S, 0, 0, 0);
          v3_copy(S + 3, aw);
        }
        double sq[6];
        for (int j = 0; j < 6; j++) sq[j] = S[j] * qd[k];
        crm(b->cb + 6 * i, v, sq); // parent's velocity x joint motion (= own velocity x it)
        for (int j = 0; j < 6; j++) v[j] += sq[j];
      } else {
        memset(S, 0, 6 * sizeof(double));
        memset(b->cb + 6 * i, 0, 6 * sizeof(double));
      }
    }
    double cw[3];
    m3_mulv(cw, R, m->body_com + 3 * i);
    v3_add(b->xcom + 3 * i, p, cw);
    v3_sub(b->c + 3 * i, b->xcom + 3 * i, b->proot);
  }
}

static void nat_kinematics(sprBackend* b, const sprModel* m, double* xpos, double* xrot, double* xcom, double* omega,
                           double* vcom) {
  (void)m;
  if (b->planar) {
    pl_kinematics(b, xpos, xrot, xcom, omega, vcom);
    return;
  }
  const int nb = b->nb;
  memcpy(xpos, b->p, (size_t)nb * 3 * sizeof(double));
  memcpy(xrot, b->R, (size_t)nb * 9 * sizeof(double));
  memcpy(xcom, b->xcom, (size_t)nb * 3 * sizeof(double));
  for (int i = 0; i < nb; i++) {
    const double* v = b->v + 6 * i;
    double t[3];
    v3_copy(omega + 3 * i, v);
    v3_cross(t, v, b->c + 3 * i);
    v3_add(vcom + 3 * i, v + 3, t);
  }
}

// group g's spatial inertia at O into IA_g and its gyroscopic bias force into pA_g
static void body_inertia(sprBackend* b, int g) {
  const double mass = b->gmass[g];
  const double* R = b->R + 9 * g;
  const double* v = b->v + 6 * g;
  double* I = b->IA + 36 * g;
  double RI[9], Ic[9], c[3];
  m3_mulv(c, R, b->gcom + 3 * g);
  v3_add(c, c, b->p + 3 * g);
  v3_sub(c, c, b->proot); // the group COM - O
  m3_mul(RI, R, b->ginertia + 9 * g);
  m3_mult(Ic, RI, R); // R Ig R^T: the inertia about the COM in world axes
  const double cc = v3_dot(c, c);
  const double mc[3] = {mass * c[0], mass * c[1], mass * c[2]};
  // [[Ic + m (|c|^2 1 - c c^T), m [c]x], [-m [c]x, m 1]], element (r, k) at I[6 k + r]
#define E(r, k) I[6 * (k) + (r)]
  for (int r = 0; r < 3; r++)
    for (int k = 0; k < 3; k++) E(r, k) = Ic[3 * r + k] + (r == k ? mass * cc : 0.0) - mc[r] * c[k];
  const double mcx[9] = {0, -mc[2], mc[1], mc[2], 0, -mc[0], -mc[1], mc[0], 0}; // m [c]x, row-major
  for (int r = 0; r < 3; r++)
    for (int k = 0; k < 3; k++) {
      E(r, 3 + k) = mcx[3 * r + k];
      E(3 + r, k) = mcx[3 * k + r]; // -m [c]x = (m [c]x)^T
      E(3 + r, 3 + k) = r == k ? mass : 0.0;
    }
#undef E
  // momentum: h = m (v_O + omega x c), L = Ic omega + c x h; bias = v x* (L, h)
  double h[3], L[3], t[3];
  v3_cross(t, v, c);
  v3_add(h, v + 3, t);
  v3_scale(h, h, mass);
  m3_mulv(L, Ic, v);
  v3_cross(t, c, h);
  v3_add(L, L, t);
  double* pA = b->pA + 6 * g;
  v3_cross(pA, v, L);
  v3_cross(t, v + 3, h);
  v3_add(pA, pA, t);
  v3_cross(pA + 3, v, h);
}

// minus the wrench applied to body i (force at its COM, moment about it) moved to O, into the
// bias force of its group
static void body_wrench(sprBackend* b, int i, const double* wrench) {
  double* pA = b->pA + 6 * b->group[i];
  double t[3];
  v3_cross(t, b->c + 3 * i, wrench);
  pA[0] -= wrench[3] + t[0];
  pA[1] -= wrench[4] + t[1];
  pA[2] -= wrench[5] + t[2];
  v3_sub(pA + 3, pA + 3, wrench);
}

// the root block: H0 = S0^T IA0 S0 factored into b->H0; 0, or -1 if not positive definite
static int root_factor(sprBackend* b) {
  const int nr = b->nr;
  double* H = b->H0;
  for (int r = 0; r < nr; r++) {
    double t[6];
    mul6(t, b->IA, b->S0 + 6 * r);
    for (int k = 0; k <= r; k++) H[nr * r + k] = dot6(b->S0 + 6 * k, t);
  }
  return root_cholesky(H, nr);
}

static int nat_forward_dynamics(sprBackend* b, const sprModel* m, const double* tau, const double* xfrc, double* qdd) {
  if (b->planar) {
    pl_forward_dynamics(b, m, tau, xfrc, qdd);
    return 0;
  }
  const int nb = b->nb;
  for (int i = 0; i < nb; i++)
    if (b->group[i] == i) body_inertia(b, i);
  for (int i = 0; i < nb; i++) body_wrench(b, i, xfrc + 6 * i);
  // backward: each body's articulated inertia and bias, projected across its joint, into its
  // parent; a welded body is in its group's already
  for (int i = nb - 1; i > 0; i--) {
    const int k = b->dof[i];
    if (k < 0) continue;
    double* IA = b->IA + 36 * i;
    double* pA = b->pA + 6 * i;
    double* IAp = b->IA + 36 * b->group[m->body_parent[i]];
    double* pAp = b->pA + 6 * b->group[m->body_parent[i]];
    const double* S = b->S + 6 * i;
    double* U = b->U + 6 * i;
    mul6(U, IA, S);
    const double Dinv = 1.0 / dot6(S, U);
    const double u = tau[k] - dot6(S, pA);
    b->Dinv[i] = Dinv;
    b->u[i] = u;
    // Ia = IA - U U^T / D; pa = pA + Ia cb + U u / D (element (r, j) less (U_r / D) U_j)
    const v2d f0 = ld2(U) * Dinv, f1 = ld2(U + 2) * Dinv, f2 = ld2(U + 4) * Dinv;
    for (int j = 0; j < 6; j++) {
      double* c = IA + 6 * j;
      st2(c, ld2(c) - f0 * U[j]);
      st2(c + 2, ld2(c + 2) - f1 * U[j]);
      st2(c + 4, ld2(c + 4) - f2 * U[j]);
    }
    double t[6];
    mul6(t, IA, b->cb + 6 * i);
    const double uD = u * Dinv;
    for (int r = 0; r < 6; r += 2) st2(pAp + r, ld2(pAp + r) + (ld2(pA + r) + ld2(t + r) + ld2(U + r) * uD));
    for (int j = 0; j < 36; j += 2) st2(IAp + j, ld2(IAp + j) + ld2(IA + j));
  }
  double f[6] = {0, 0, 0, 0, 0, 0};
  if (b->nr) {
    mul6(f, b->IA, b->c0);
    for (int j = 0; j < 6; j++) f[j] += b->pA[j];
    if (root_factor(b)) {
      // not positive definite (a diverging state): propagate NaN as Bullet does
      for (int k = 0; k < m->nv; k++) qdd[k] = NAN;
      return 0;
    }
  }
  forward_n(b, m, tau, f, 1, 0, qdd, 6);
  return 0;
}

static int nat_minv_column(sprBackend* b, const sprModel* m, int dof, double* out) {
  if (b->planar)
    minv_column_n(b, m, dof, out, 3);
  else
    minv_column_n(b, m, dof, out, 6);
  return 0;
}

// M^-1 tau: the backward pass for the bias forces of tau alone (no velocity, gravity or wrench)
// on the last pass's articulated inertias, then the forward pass. The bias forces are non-zero
// only on the paths from tau's DOFs to the root (a coupling row names two DOFs), so the backward
// pass visits those bodies alone: marked while walking up, then taken deepest first.
static int nat_minv_apply(sprBackend* b, const sprModel* m, const double* tau, int coupled, double* out) {
  const int nb = b->nb;
  int* mark = b->mark;
  if (++b->stamp == 0) { // wrapped: clear the marks once
    memset(mark, 0, (size_t)nb * sizeof(int));
    b->stamp = 1;
  }
  const int st = b->stamp, nf = b->planar ? 3 : 6; // a force's components
  mark[0] = st;
  memset(b->pA, 0, (size_t)nf * sizeof(double));
  for (int k = b->nr; k < m->nv; k++) {
    if (tau[k] == 0) continue;
    for (int i = m->dof_joint[k]; mark[i] != st; i = m->body_parent[i]) {
      mark[i] = st;
      memset(b->pA + nf * i, 0, (size_t)nf * sizeof(double));
    }
  }
  if (b->planar)
    minv_apply_n(b, m, tau, coupled, out, 3);
  else
    minv_apply_n(b, m, tau, coupled, out, 6);
  return 0;
}

const sprBackendClass spr__native_backend = {
    "native",       nat_create,           nat_destroy,     nat_set_state,
    nat_kinematics, nat_forward_dynamics, nat_minv_column, nat_minv_apply,
};
