// sprung — engine/backend_bullet.cpp: the Bullet btMultiBody backend (double precision).
//
// Bullet supplies the articulated-body algorithm and the kinematic caches only: no world, no
// constraint solver, no collision. Gravity and all forces come from sprung; integration too.
// Bullet's link frames sit at each link's COM along its principal axes, so every body's inertia
// is diagonalised here and the rotation folded into the joint frames. Bodies welded by fixed
// joints are one link with their group's head (the model's fusion plan, engine/fuse.c): their
// frames and velocities follow from the head's, their wrenches move to the group's COM. Damping is zeroed, the
// velocity clamp is lifted and sleeping is off, so no game-engine default touches a result.
//
// Mapping: the root joint becomes Bullet's base (fixed or floating root) or a chain of massless
// virtual links from a fixed world base (slider: 1, planar xz: 2, planar xz + pitch: 3 links,
// the last carrying the root body). sprung's floating-root velocity is (v of the body origin,
// omega) in the world frame; Bullet's base velocity is (omega, v of the COM): converted here.

#include <new>

#include "BulletDynamics/Featherstone/btMultiBody.h"
#include "BulletDynamics/Featherstone/btMultiBodyLink.h"

extern "C" {
#include "internal.h"
#include "mathx.h"
}

// set_state, kinematics and forward_dynamics are compiled plain and for AVX2 (SPR__CLONES,
// engine/util.h: no FMA, the same bits): their four-lane code (v4d below) is one AVX register
// per vector where the CPU has it, two SSE2 pairs elsewhere.

#if !defined(BT_USE_DOUBLE_PRECISION)
#error "sprung must be built against bullet-float64 (BT_USE_DOUBLE_PRECISION)"
#endif

namespace {

struct BodyMap {
  int link;    // Bullet link index of the body's group (engine/fuse.c), -1 = base
  double P[9]; // a group head: principal axes (columns) of the group's inertia in the body frame
  double lambda[3];
  int P_identity; // inertia already diagonal in body axes: skip the rotation
};

} // namespace

// What set_state needs of each Bullet link, gathered at creation, and the link's rotation from
// its parent as a matrix (Bullet caches the quaternion only). set_state writes Bullet's joint
// caches itself, as btMultibodyLink::updateCacheMultiDof() computes them (the same header
// code, so the same bits), and only when the coordinate changed: the caches are a function of
// q and the link's constants.
struct LinkMap {
  int kind;        // LINK_REVOLUTE, LINK_PRISMATIC or LINK_FIXED (no coordinate)
  int parent;      // parent link, -1 = base
  int qadr, dadr;  // sprung's coordinate and velocity of the link's DOF
  int have_q;      // q holds the coordinate the caches were computed from
  double q;        // last coordinate pushed (compared by bits)
  double axis_len; // |axis top|, as btQuaternion(axis, angle) computes it
  btVector3 d_rot; // prismatic: m_dVector + quatRotate(m_cachedRotParentToThis, m_eVector), fixed
  btScalar* vel;   // Bullet's velocity slot of the DOF (m_realBuf)
  double Z[12];    // btMatrix3x3(m_cachedRotParentToThis) by columns, each padded to 4 (kinematics)
  double r[3];     // m_cachedRVector
  double top[4];   // axis top and bottom of the DOF, padded with 0 (LINK_FIXED: unused)
  double bottom[4];
  // a revolute link's constants of the quaternion products, lane by lane (see rotate_link)
  double ax[3][4]; // the axis top permuted: (x y z x), (y z x y), (z x y z)
  double zr[4][4]; // m_zeroRotParentToThis: (x y z w), (w w w -x), (z x y -y), (-y -z -x -z)
  double e[3][4];  // m_eVector: (x y z -x), (z x y -y), (-y -z -x -z)
  double d[4];     // m_dVector
};

enum { LINK_FIXED = 0, LINK_REVOLUTE = 1, LINK_PRISMATIC = 2 };

struct sprBackend {
  btMultiBody* mb;
  int nlinks;
  int nvirt; // virtual root links
  int floating;
  int ndof;      // Bullet DOFs (excluding a floating base)
  BodyMap* body; // (nbody)
  LinkMap* lmap; // (nlinks)
  int* link_dof; // sprung DOF of each Bullet joint DOF (ndof)
  // kinematics' link frames, every vector and matrix column padded to 4 doubles (v4d)
  double* omega_loc; // link angular velocity in its own frame ((nlinks + 1) x 4)
  double* vel_loc;   // link COM velocity in its own frame ((nlinks + 1) x 4)
  double* rot_wl;    // local -> world rotation per link, by columns ((nlinks + 1) x 12)
  double* pos_com;   // COM world position per link ((nlinks + 1) x 4)
  double base_q[10]; // the base rotation, omega and v rot_wl[0], omega_loc[0], vel_loc[0] are from (bits)
  int have_base;
  btAlignedObjectArray<btScalar> sr, sr2;
  btAlignedObjectArray<btVector3> sv, sv2;
  btAlignedObjectArray<btMatrix3x3> sm;
  double* fvec;     // (6 + ndof)
  double* dvec;     // (6 + ndof)
  double r_root[3]; // floating root: COM - origin, world (from the last set_state)
  double w_root[3]; // floating root: angular velocity, world
  double* lever;    // (nbody x 3) a welded body's COM - its group's COM, world (from kinematics)
  double* rot_body; // (nbody x 12) kinematics: a body's rotation by padded columns (heads with members, welded bodies)
};

static btQuaternion quat_of(const double* R) {
  double q[4];
  m3_to_quat(q, R);
  return btQuaternion(q[1], q[2], q[3], q[0]);
}

// B column by column, each padded to 4 (the padding is left as it is)
static void mat_of_cols(const btMatrix3x3& B, double* R) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) R[4 * j + i] = B[i][j];
}

static btVector3 vec(const double* v) { return btVector3(v[0], v[1], v[2]); }

static void destroy_impl(sprBackend* b) {
  if (!b) return;
  delete b->mb;
  delete[] b->body;
  delete[] b->lmap;
  delete[] b->link_dof;
  delete[] b->omega_loc;
  delete[] b->vel_loc;
  delete[] b->rot_wl;
  delete[] b->pos_com;
  delete[] b->fvec;
  delete[] b->dvec;
  delete[] b->lever;
  delete[] b->rot_body;
  delete b;
}

// Kinematics keeps the links' rotations column by column, each column and each vector padded to
// four doubles, so a product's three rows are one vector (GCC/Clang vector extensions: one AVX
// register, or two SSE2 pairs). Each lane sums its row's terms in m3_mulv's and m3_mult's order
// (column 0, 1, 2), so the bits are the scalar code's; the fourth lane is never read out.
#if defined(__GNUC__)                    // GCC and Clang
#pragma GCC diagnostic ignored "-Wpsabi" // v4d by value only into always-inlined helpers (V4D_INLINE)
#endif
typedef double v4d __attribute__((vector_size(32)));
// The v4d helpers are always inlined: called out of line (a build without optimisation), the
// AVX2 clones would pass v4d in registers to a default-target helper that expects them in memory.
#define V4D_INLINE inline __attribute__((always_inline))
static V4D_INLINE v4d ld4(const double* p) {
  v4d v;
  memcpy(&v, p, sizeof v);
  return v;
}
static V4D_INLINE void st4(double* p, v4d v) { memcpy(p, &v, sizeof v); }
// lanes of a rotated by the indices i0..i3 (GCC's __builtin_shuffle, Clang's __builtin_shufflevector)
#if defined(__clang__)
#define SHUF4(a, i0, i1, i2, i3) __builtin_shufflevector((a), (a), i0, i1, i2, i3)
#else
typedef long long v4i __attribute__((vector_size(32)));
#define SHUF4(a, i0, i1, i2, i3) __builtin_shuffle((a), v4i{i0, i1, i2, i3})
#endif

// A revolute link's rotation from its parent and its vector, as updateCacheMultiDof():
// rot = btQuaternion(axis, -q) * m_zeroRotParentToThis and m_dVector + quatRotate(rot,
// m_eVector), the products four lanes at once. Lane k sums Bullet's terms of component k in
// their order (a - b as a + (-b), exact; the signs ride on the constants), so the bits are its
// scalar code's. sn = sin(-q / 2) / |axis|, cs = cos(-q / 2).
static V4D_INLINE void rotate_link(const LinkMap& L, double sn, double cs, v4d* rot_out, v4d* r_out) {
  // qa * zr with qa = (axis sn, cs)
  const v4d rot = ((cs * ld4(L.zr[0]) + (ld4(L.ax[0]) * sn) * ld4(L.zr[1])) + (ld4(L.ax[1]) * sn) * ld4(L.zr[2])) +
                  (ld4(L.ax[2]) * sn) * ld4(L.zr[3]);
  // t = rot * e (a quaternion times a vector), then t * rot.inverse(), x y z
  const v4d t = (SHUF4(rot, 3, 3, 3, 0) * ld4(L.e[0]) + SHUF4(rot, 1, 2, 0, 1) * ld4(L.e[1])) +
                SHUF4(rot, 2, 0, 1, 2) * ld4(L.e[2]);
  const v4d nr = -rot; // rot.inverse()'s x y z
  const v4d q =
      ((SHUF4(t, 3, 3, 3, 3) * nr + t * SHUF4(rot, 3, 3, 3, 3)) + SHUF4(t, 1, 2, 0, 3) * SHUF4(nr, 2, 0, 1, 3)) -
      SHUF4(t, 2, 0, 1, 3) * SHUF4(nr, 1, 2, 0, 3);
  *rot_out = rot;
  *r_out = ld4(L.d) + q;
}

static sprBackend* create_impl(const sprModel* m, char* err, size_t errsz) {
  const struct sprModelPriv* F = m->priv; // the fusion plan: one Bullet link per group (engine/fuse.c)
  const int* group = F->fuse_group;
  sprBackend* b = new sprBackend();
  b->mb = nullptr;
  b->lever = nullptr;
  b->rot_body = nullptr;
  b->lmap = nullptr;
  b->body = new BodyMap[m->nbody];
  b->floating = m->root_type == SPR_ROOT_FLOATING;
  int nvirt = 0;
  switch (m->root_type) {
    case SPR_ROOT_FIXED:
    case SPR_ROOT_FLOATING:
    case SPR_ROOT_SLIDER: nvirt = 0; break;
    case SPR_ROOT_PLANAR_XZ: nvirt = 1; break;
    case SPR_ROOT_PLANAR_XZ_PITCH: nvirt = 2; break;
  }
  const int root_is_base = m->root_type == SPR_ROOT_FIXED || m->root_type == SPR_ROOT_FLOATING;
  b->nvirt = nvirt;
  b->nlinks = nvirt + (m->nbody - F->nfuse) - (root_is_base ? 1 : 0);

  // principal frames of every group, links numbered by head in body order
  for (int i = 0, h = 0; i < m->nbody; i++) {
    if (group[i] != i) {
      b->body[i] = b->body[group[i]]; // heads come first
      continue;
    }
    const double* I = F->fuse_inertia + 9 * i;
    if (I[1] == 0 && I[2] == 0 && I[5] == 0) {
      // diagonal already: keep the body axes (no rounding from the eigen-solver)
      m3_identity(b->body[i].P);
      v3_set(b->body[i].lambda, I[0], I[4], I[8]);
      b->body[i].P_identity = 1;
    } else {
      m3_sym_eig(I, b->body[i].lambda, b->body[i].P);
      b->body[i].P_identity = 0;
    }
    b->body[i].link = root_is_base ? h - 1 : h + nvirt;
    h++;
  }

  const BodyMap& B0 = b->body[0];
  const double* com0 = F->fuse_com;
  const double mass0 = F->fuse_mass[0];
  double R0P[9], RbT[9];
  m3_mul(R0P, m->jnt_rot, B0.P); // root principal frame in the world at q = 0
  btVector3 I0(B0.lambda[0], B0.lambda[1], B0.lambda[2]);
  if (root_is_base) {
    b->mb = new btMultiBody(b->nlinks, mass0, I0, m->root_type == SPR_ROOT_FIXED, false);
    double c[3], pc[3];
    m3_mulv(c, m->jnt_rot, com0);
    v3_add(pc, m->jnt_pos, c);
    b->mb->setBasePos(vec(pc));
    m3_transpose(RbT, R0P);
    b->mb->setWorldToBaseRot(quat_of(RbT));
  } else {
    // a fixed, massless world base carries the virtual root links
    b->mb = new btMultiBody(b->nlinks, 0.0, btVector3(0, 0, 0), true, false);
  }
  btMultiBody* mb = b->mb;
  btVector3 zero(0, 0, 0);
  btQuaternion ident(0, 0, 0, 1);

  // root joint as virtual links from the world base
  if (!root_is_base) {
    double Z[9], dloc[3], aw[3], athis[3];
    m3_transpose(Z, R0P); // world -> root principal frame
    m3_tmulv(dloc, B0.P, com0);
    btVector3 d = vec(dloc);
    if (m->root_type == SPR_ROOT_SLIDER) {
      v3_copy(aw, m->jnt_axis);
      m3_mulv(athis, Z, aw);
      mb->setupPrismatic(0, mass0, I0, -1, quat_of(Z), vec(athis), vec(m->jnt_pos), d, true);
    } else {
      mb->setupPrismatic(0, 0.0, zero, -1, ident, btVector3(1, 0, 0), vec(m->jnt_pos), zero, true);
      if (m->root_type == SPR_ROOT_PLANAR_XZ) {
        v3_set(aw, 0, 0, 1);
        m3_mulv(athis, Z, aw);
        mb->setupPrismatic(1, mass0, I0, 0, quat_of(Z), vec(athis), zero, d, true);
      } else {
        mb->setupPrismatic(1, 0.0, zero, 0, ident, btVector3(0, 0, 1), zero, zero, true);
        v3_set(aw, 0, 1, 0);
        m3_mulv(athis, Z, aw);
        mb->setupRevolute(2, mass0, I0, 1, quat_of(Z), vec(athis), zero, d, true);
      }
    }
  }

  // the joints of the tree, one per group: the joint frame in the parent group's head frame
  for (int i = 1; i < m->nbody; i++) {
    if (group[i] != i) continue;
    const int pa = m->body_parent[i], gp = group[pa];
    const BodyMap& Bi = b->body[i];
    const BodyMap& Bp = b->body[gp];
    double Rj[9], pj[3], T[9], Z[9], e[3], e_loc[3], d_loc[3], a_loc[3];
    if (pa == gp) {
      memcpy(Rj, m->jnt_rot + 9 * i, sizeof Rj);
      v3_copy(pj, m->jnt_pos + 3 * i);
    } else {
      m3_mul(Rj, F->fuse_rot + 9 * pa, m->jnt_rot + 9 * i);
      m3_mulv(pj, F->fuse_rot + 9 * pa, m->jnt_pos + 3 * i);
      v3_add(pj, pj, F->fuse_pos + 3 * pa);
    }
    // Z maps parent-principal vectors to child-principal vectors at q = 0
    m3_mul(T, Rj, Bi.P);
    m3_tmul(Z, T, Bp.P);
    v3_sub(e, pj, F->fuse_com + 3 * gp);
    m3_tmulv(e_loc, Bp.P, e);
    m3_tmulv(d_loc, Bi.P, F->fuse_com + 3 * i);
    m3_tmulv(a_loc, Bi.P, m->jnt_axis + 3 * i);
    btVector3 I(Bi.lambda[0], Bi.lambda[1], Bi.lambda[2]);
    const double mass = F->fuse_mass[i];
    switch (m->jnt_type[i]) {
      case SPR_JOINT_REVOLUTE:
        mb->setupRevolute(Bi.link, mass, I, Bp.link, quat_of(Z), vec(a_loc), vec(e_loc), vec(d_loc), true);
        break;
      case SPR_JOINT_PRISMATIC:
        mb->setupPrismatic(Bi.link, mass, I, Bp.link, quat_of(Z), vec(a_loc), vec(e_loc), vec(d_loc), true);
        break;
      default: mb->setupFixed(Bi.link, mass, I, Bp.link, quat_of(Z), vec(e_loc), vec(d_loc), true); break;
    }
  }
  mb->finalizeMultiDof();

  // no game-engine defaults may touch the physics
  mb->setLinearDamping(0.0);
  mb->setAngularDamping(0.0);
  mb->setMaxCoordinateVelocity(1e300);
  mb->setUseGyroTerm(true);
  mb->setCanSleep(false);
  mb->setHasSelfCollision(false);

  b->ndof = mb->getNumDofs();
  int expected = m->nv - (b->floating ? 6 : 0);
  if (b->ndof != expected) {
    spr__err(err, errsz, "internal error: backend has %d DOFs, model %d", b->ndof, expected);
    destroy_impl(b);
    return nullptr;
  }
  b->link_dof = new int[b->ndof > 0 ? b->ndof : 1];
  for (int k = 0; k < b->ndof; k++) b->link_dof[k] = k + (b->floating ? 6 : 0);
  b->omega_loc = new double[4 * (b->nlinks + 1)]();
  b->vel_loc = new double[4 * (b->nlinks + 1)]();
  b->rot_wl = new double[12 * (b->nlinks + 1)]();
  b->pos_com = new double[4 * (b->nlinks + 1)]();
  b->fvec = new double[6 + b->ndof];
  b->dvec = new double[6 + b->ndof];
  b->have_base = 0;
  // each link's coordinate (the root's virtual links first, then one per moving group) and the
  // constants of its caches; the caches stay as finalizeMultiDof() left them until set_state
  b->lmap = new LinkMap[b->nlinks > 0 ? b->nlinks : 1];
  for (int l = 0; l < b->nlinks; l++) b->lmap[l].qadr = b->lmap[l].dadr = -1;
  if (!root_is_base)
    for (int k = 0; k < m->jnt_nq[0]; k++) {
      b->lmap[k].qadr = m->jnt_qadr[0] + k;
      b->lmap[k].dadr = m->jnt_dadr[0] + k;
    }
  for (int i = 1; i < m->nbody; i++) {
    if (m->jnt_nq[i] == 0) continue;
    b->lmap[b->body[i].link].qadr = m->jnt_qadr[i];
    b->lmap[b->body[i].link].dadr = m->jnt_dadr[i];
  }
  btScalar* velbuf = const_cast<btScalar*>(mb->getVelocityVector());
  for (int l = 0; l < b->nlinks; l++) {
    LinkMap& L = b->lmap[l];
    const btMultibodyLink& link = mb->getLink(l);
    switch (link.m_jointType) {
      case btMultibodyLink::eRevolute: L.kind = LINK_REVOLUTE; break;
      case btMultibodyLink::ePrismatic: L.kind = LINK_PRISMATIC; break;
      default: L.kind = LINK_FIXED; break;
    }
    if ((L.kind == LINK_FIXED) != (L.qadr < 0) || (L.kind != LINK_FIXED && link.m_dofCount != 1)) {
      spr__err(err, errsz, "internal error: backend link %d does not match the model's coordinates", l);
      destroy_impl(b);
      return nullptr;
    }
    L.parent = link.m_parent;
    L.have_q = 0;
    L.q = 0;
    L.axis_len = link.getAxisTop(0).length();
    L.d_rot = link.m_dVector + quatRotate(link.m_cachedRotParentToThis, link.m_eVector);
    L.vel = velbuf + 6 + link.m_dofOffset;
    const btMatrix3x3 Zm(link.m_cachedRotParentToThis);
    memset(L.Z, 0, sizeof L.Z);
    mat_of_cols(Zm, L.Z);
    v3_set(L.r, link.m_cachedRVector[0], link.m_cachedRVector[1], link.m_cachedRVector[2]);
    const btVector3 &top = link.getAxisTop(0), &bot = link.getAxisBottom(0);
    v3_set(L.top, top[0], top[1], top[2]);
    v3_set(L.bottom, bot[0], bot[1], bot[2]);
    L.top[3] = L.bottom[3] = 0;
    const btQuaternion& z = link.m_zeroRotParentToThis;
    const btVector3 &e = link.m_eVector, &dv = link.m_dVector;
    const double ax[4][4] = {{top[0], top[1], top[2], top[0]},
                             {top[1], top[2], top[0], top[1]},
                             {top[2], top[0], top[1], top[2]},
                             {0, 0, 0, 0}};
    const double zr[4][4] = {{z.x(), z.y(), z.z(), z.w()},
                             {z.w(), z.w(), z.w(), -z.x()},
                             {z.z(), z.x(), z.y(), -z.y()},
                             {-z.y(), -z.z(), -z.x(), -z.z()}};
    const double ev[3][4] = {{e[0], e[1], e[2], -e[0]}, {e[2], e[0], e[1], -e[1]}, {-e[1], -e[2], -e[0], -e[2]}};
    memcpy(L.ax, ax, sizeof L.ax);
    memcpy(L.zr, zr, sizeof L.zr);
    memcpy(L.e, ev, sizeof L.e);
    v3_set(L.d, dv[0], dv[1], dv[2]);
    L.d[3] = 0;
  }
  b->lever = new double[3 * m->nbody]();
  b->rot_body = new double[12 * m->nbody]();
  // size the scratch arrays now, so the step loop never allocates
  b->sr.resize(2 * b->ndof + 7);
  b->sv.resize(8 * b->nlinks + 6);
  b->sm.resize(4 * b->nlinks + 4);
  b->sr2.resize(b->ndof + 1);
  b->sv2.resize(4 * b->nlinks + 4);
  return b;
}

SPR__CLONES static void set_state_impl(sprBackend* b, const sprModel* m, const double* q, const double* qd) {
  btMultiBody* mb = b->mb;
  if (m->root_type == SPR_ROOT_FLOATING) {
    const BodyMap& B0 = b->body[0];
    double R[9], RP[9], RPt[9], c[3], pc[3], vc[3], t[3];
    quat_to_m3(R, q + 3);
    m3_mul(RP, R, B0.P);
    m3_transpose(RPt, RP);
    m3_mulv(c, R, m->priv->fuse_com); // the root group's COM
    v3_add(pc, q, c);
    v3_cross(t, qd + 3, c);
    v3_add(vc, qd, t);
    v3_copy(b->r_root, c);
    v3_copy(b->w_root, qd + 3);
    mb->setBasePos(vec(pc));
    mb->setWorldToBaseRot(quat_of(RPt));
    mb->setBaseVel(vec(vc));
    mb->setBaseOmega(vec(qd + 3));
  }
  // what setJointVel and setJointPos do per link: the velocity into Bullet's vector, the
  // coordinate and updateCacheMultiDof()'s caches (written out with the same header code)
  for (int l = 0; l < b->nlinks; l++) {
    LinkMap& L = b->lmap[l];
    if (L.kind == LINK_FIXED) continue;
    *L.vel = qd[L.dadr];
    const double ql = q[L.qadr];
    if (L.have_q && memcmp(&ql, &L.q, sizeof ql) == 0) continue; // the caches are q's already
    L.q = ql;
    L.have_q = 1;
    btMultibodyLink& link = mb->getLink(l);
    link.m_jointPos[0] = ql;
    btQuaternion rot;
    btVector3 rv;
    if (L.kind == LINK_REVOLUTE) { // btQuaternion(getAxisTop(0), -q) with the axis length hoisted
      const btScalar ang = -ql;
      btScalar s = btSin(ang * btScalar(0.5));
      if (L.axis_len != 1.0) s /= L.axis_len; // x / 1 is x, bit for bit
      v4d rot4, r4;
      rotate_link(L, s, btCos(ang * btScalar(0.5)), &rot4, &r4);
      rot.setValue(rot4[0], rot4[1], rot4[2], rot4[3]);
      rv.setValue(r4[0], r4[1], r4[2]);
      link.m_cachedRotParentToThis = rot;
      // Z column by column, each one store (kinematics loads it whole: pieces would stall it)
      const btMatrix3x3 Zm(rot);
      for (int j = 0; j < 3; j++) st4(L.Z + 4 * j, v4d{Zm[0][j], Zm[1][j], Zm[2][j], 0.0});
    } else {
      // the rotation never changes; m_dVector + quatRotate(rot, m_eVector) is L.d_rot
      rot = link.m_cachedRotParentToThis;
      rv = L.d_rot + ql * link.getAxisBottom(0);
    }
    // the copies from registers, not read back from the stores just made
    link.m_cachedRVector = rv;
    link.m_cachedRotParentToThis_interpolate = rot;
    link.m_cachedRVector_interpolate = rv;
    v3_set(L.r, rv[0], rv[1], rv[2]);
  }
}

static V4D_INLINE void st3(double* p, v4d v) { // the three rows only (p may be a packed sprung array)
  p[0] = v[0];
  p[1] = v[1];
  p[2] = v[2];
}
// M a, M four-padded columns
static V4D_INLINE v4d mulv4(const double* __restrict M, const double* __restrict a) {
  return ld4(M) * a[0] + ld4(M + 4) * a[1] + ld4(M + 8) * a[2];
}
// o = A B^T, A and o four-padded columns: column j of o is A times row j of B (B(j,k) = B[bj * j
// + bk * k]), element (i, j) = A(i,0) B(j,0) + A(i,1) B(j,1) + A(i,2) B(j,2) as m3_mult
template <int bj, int bk>
static V4D_INLINE void mult4(double* __restrict o, const double* __restrict A, const double* __restrict B) {
  const v4d a0 = ld4(A), a1 = ld4(A + 4), a2 = ld4(A + 8);
  for (int j = 0; j < 3; j++) st4(o + 4 * j, a0 * B[bj * j] + a1 * B[bj * j + bk] + a2 * B[bj * j + 2 * bk]);
}
// a four-padded column matrix into sprung's row-major
static inline void store_rows(double* __restrict R, const double* __restrict M) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) R[3 * i + j] = M[4 * j + i];
}

// the world kinematics from Bullet's link caches, on four lanes
SPR__CLONES static void kinematics_impl(sprBackend* b, const sprModel* m, double* xpos, double* xrot, double* xcom,
                                        double* omega, double* vcom) {
  btMultiBody* mb = b->mb;
  double* __restrict rot = b->rot_wl;
  double* __restrict pos = b->pos_com;
  double* __restrict wloc = b->omega_loc;
  double* __restrict vloc = b->vel_loc;
  // link frames in the world, from the parent-to-link rotations and vectors set_state cached,
  // and the link velocities in their own frames. The velocities are
  // btMultiBody::compTreeLinkVelocities()'s, written out here with the same operations in the
  // same order (so the same bits) in the loop that already has each link's rotation matrix.
  // the base (a fixed base never changes)
  const btQuaternion& base_rot = mb->getWorldToBaseRot();
  const btScalar* bv = mb->getVelocityVector(); // omega, v
  const double bq[10] = {base_rot.x(), base_rot.y(), base_rot.z(), base_rot.w(), bv[0],
                         bv[1],        bv[2],        bv[3],        bv[4],        bv[5]};
  if (!b->have_base || memcmp(bq, b->base_q, sizeof bq) != 0) {
    const btMatrix3x3 Mb(base_rot); // world -> base: its rows are the base's columns
    for (int i = 0; i < 3; i++) st4(rot + 4 * i, v4d{Mb[i][0], Mb[i][1], Mb[i][2], 0.0});
    const btVector3 w0 = quatRotate(base_rot, mb->getBaseOmega()), v0 = quatRotate(base_rot, mb->getBaseVel());
    v3_set(wloc, w0[0], w0[1], w0[2]);
    v3_set(vloc, v0[0], v0[1], v0[2]);
    memcpy(b->base_q, bq, sizeof bq);
    b->have_base = 1;
  }
  const btVector3& bp = mb->getBasePos();
  st4(pos, v4d{bp[0], bp[1], bp[2], 0.0}); // one store: the links load it whole
  for (int l = 0; l < b->nlinks; l++) {
    const LinkMap& L = b->lmap[l];
    const int p = L.parent + 1, s = l + 1;
    const double* Z = L.Z;
    const double* r = L.r;
    double* Rl = rot + 12 * s;
    mult4<1, 4>(Rl, rot + 12 * p, Z); // local -> world = parent's local -> world times Z^T
    st4(pos + 4 * s, ld4(pos + 4 * p) + mulv4(Rl, r));
    // btMultiBody::spatialTransform, then + qdot * (axis top, axis bottom)
    v4d w = mulv4(Z, wloc + 4 * p);
    const v4d zv = mulv4(Z, vloc + 4 * p);
    v4d v = {-(r[1] * w[2] - r[2] * w[1]) + zv[0], -(r[2] * w[0] - r[0] * w[2]) + zv[1],
             -(r[0] * w[1] - r[1] * w[0]) + zv[2], 0.0};
    if (L.kind != LINK_FIXED) {
      const double qd = *L.vel;
      w += qd * ld4(L.top);
      v += qd * ld4(L.bottom);
    }
    st4(wloc + 4 * s, w);
    st4(vloc + 4 * s, v);
  }
  // the bodies: a group head from its link, a welded body from its head (heads come first)
  const struct sprModelPriv* F = m->priv;
  const int* group = F->fuse_group;
  const int* members = F->fuse_members;
  const double* body_com = m->body_com;
  for (int i = 0; i < m->nbody; i++) {
    const BodyMap& Bi = b->body[i];
    const int s = Bi.link + 1;
    const double* Rl = rot + 12 * s;
    const double* wl = wloc + 4 * s;
    double* R = xrot + 9 * i;
    double c[3];
    const int g = group[i];
    double* Rc = b->rot_body + 12 * i; // the body's rotation by columns (a welded body's head's is read)
    const double* Rb = Rc;
    if (g == i) {
      // body axes = principal frame * P^T
      if (Bi.P_identity)
        Rb = Rl;
      else
        mult4<3, 1>(Rc, Rl, Bi.P);
      store_rows(R, Rb);
      if (members[i] == 0) {
        const v4d pc = ld4(pos + 4 * s);
        st3(xcom + 3 * i, pc);
        st3(xpos + 3 * i, pc - mulv4(Rb, body_com + 3 * i));
        st3(omega + 3 * i, mulv4(Rl, wl));
        st3(vcom + 3 * i, mulv4(Rl, vloc + 4 * s));
        continue;
      }
      // the link sits at the group's COM
      st3(xpos + 3 * i, ld4(pos + 4 * s) - mulv4(Rb, F->fuse_com + 3 * i));
      if (Rb == Rl) memcpy(Rc, Rl, sizeof(double) * 12); // for its welded bodies
    } else {
      // R = R_head fuse_rot as m3_mul, column by column
      const double* Rg = b->rot_body + 12 * g;
      mult4<1, 3>(Rc, Rg, F->fuse_rot + 9 * i);
      store_rows(R, Rc);
      st3(c, mulv4(Rg, F->fuse_pos + 3 * i));
      v3_add(xpos + 3 * i, xpos + 3 * g, c);
    }
    double vg[3], r[3], t[3];
    st3(c, mulv4(Rb, body_com + 3 * i));
    v3_add(xcom + 3 * i, xpos + 3 * i, c);
    st3(omega + 3 * i, mulv4(Rl, wl));
    st3(vg, mulv4(Rl, vloc + 4 * s));
    v3_sub(r, xcom + 3 * i, pos + 4 * s);
    v3_copy(b->lever + 3 * i, r);
    v3_cross(t, omega + 3 * i, r);
    v3_add(vcom + 3 * i, vg, t);
  }
}

SPR__CLONES static int forward_dynamics_impl(sprBackend* b, const sprModel* m, const double* tau, const double* xfrc,
                                             double* qdd) {
  try {
    btMultiBody* mb = b->mb;
    // The applied forces are written into the links directly: what clearForcesAndTorques() and
    // the add*() calls do (zero, then += each term), without a library call per vector. The
    // explicit 0 + x keeps the results bit-identical to that sequence (it turns -0 into +0).
    // Every group has its own link (or the base); a welded body's wrench moves to its group's
    // COM (the lever from kinematics), after its head's. The virtual root links carry no force.
    const btVector3 zero(0.0, 0.0, 0.0);
    const_cast<btVector3&>(mb->getBaseForce()).setValue(0.0, 0.0, 0.0);
    const_cast<btVector3&>(mb->getBaseTorque()).setValue(0.0, 0.0, 0.0);
    const int* group = m->priv->fuse_group;
    for (int i = 0; i < m->nbody; i++) {
      const double* w = xfrc + 6 * i;
      int l = b->body[i].link;
      btVector3 f = vec(w), n = vec(w + 3);
      if (m->priv->fuse_members[group[i]]) n += vec(b->lever + 3 * i).cross(f); // about the group's COM
      if (l < 0) {
        mb->addBaseForce(f);
        mb->addBaseTorque(n);
      } else if (group[i] == i) {
        btMultibodyLink& link = mb->getLink(l);
        link.m_appliedForce = zero + f;
        link.m_appliedTorque = zero + n;
      } else {
        btMultibodyLink& link = mb->getLink(l);
        link.m_appliedForce += f;
        link.m_appliedTorque += n;
      }
    }
    if (b->floating) {
      // generalized root force = force and torque about the body origin
      double t[3], nc[3];
      v3_cross(t, b->r_root, tau);
      v3_sub(nc, tau + 3, t);
      mb->addBaseForce(vec(tau));
      mb->addBaseTorque(vec(nc));
    }
    // joint DOFs are one per Bullet link with a coordinate, in link order
    int k = 0;
    for (int l = 0; l < b->nlinks; l++) {
      btMultibodyLink& link = mb->getLink(l);
      if (link.m_dofCount == 0) continue;
      link.m_jointTorque[0] = 0.0 + tau[b->link_dof[k]];
      k++;
    }
    mb->computeAccelerationsArticulatedBodyAlgorithmMultiDof(0.0, b->sr, b->sv, b->sm, false, false, false);
    const btScalar* out = &b->sr[b->ndof];
    for (int j = 0; j < b->ndof; j++) qdd[b->link_dof[j]] = out[6 + j];
    if (b->floating) {
      // Bullet gives (omega dot, COM acceleration); sprung wants the origin's acceleration
      double wd[3] = {out[0], out[1], out[2]}, ac[3] = {out[3], out[4], out[5]}, t[3], t2[3];
      v3_cross(t, wd, b->r_root);
      v3_sub(ac, ac, t);
      v3_cross(t, b->w_root, b->r_root);
      v3_cross(t2, b->w_root, t);
      v3_sub(ac, ac, t2);
      v3_copy(qdd, ac);
      v3_copy(qdd + 3, wd);
    }
    return 0;
  } catch (...) { return -1; }
}

static int minv_column_impl(sprBackend* b, const sprModel* m, int dof, double* out) {
  try {
    (void)m;
    int n = 6 + b->ndof;
    for (int k = 0; k < n; k++) b->fvec[k] = 0;
    if (b->floating && dof < 6) {
      // Bullet's base force vector is (torque about the COM, force), world frame
      if (dof < 3) {
        double e[3] = {0, 0, 0}, t[3];
        e[dof] = 1.0;
        v3_cross(t, b->r_root, e);
        b->fvec[0] = -t[0];
        b->fvec[1] = -t[1];
        b->fvec[2] = -t[2];
        b->fvec[3 + dof] = 1.0;
      } else {
        b->fvec[dof - 3] = 1.0;
      }
    } else {
      b->fvec[6 + dof - (b->floating ? 6 : 0)] = 1.0;
    }
    b->mb->calcAccelerationDeltasMultiDof(b->fvec, b->dvec, b->sr2, b->sv2);
    for (int j = 0; j < b->ndof; j++) out[b->link_dof[j]] = b->dvec[6 + j];
    if (b->floating) {
      double wd[3] = {b->dvec[0], b->dvec[1], b->dvec[2]}, ac[3] = {b->dvec[3], b->dvec[4], b->dvec[5]}, t[3];
      v3_cross(t, wd, b->r_root);
      v3_sub(ac, ac, t);
      v3_copy(out, ac);
      v3_copy(out + 3, wd);
    }
    return 0;
  } catch (...) { return -1; }
}

// For tests/test_backends.c: the backend's own copies of Bullet's arithmetic against Bullet's, bit
// for bit, at the state of the last evaluation (spr_forward): (1) every moving link's caches
// against btMultibodyLink::updateCacheMultiDof() at its joint position, (2) kinematics' link
// rotations against the articulated-body pass' rot_from_world (its scratch), (3) kinematics' link
// velocities against btMultiBody::compTreeLinkVelocities(). poke: move link 0's joint position by
// 1e-9 without its caches during the check, which (1) must then report. Returns the number of
// mismatching values (the first named in msg), -1 on a backend that is not Bullet's.
extern "C" int spr__bullet_check(const sprModel* m, sprData* d, int poke, char* msg, size_t msgsz) {
  if (m->priv->backend != &spr__bullet_backend) return -1;
  sprBackend* b = d->priv->be;
  btMultiBody* mb = b->mb;
  const int n = b->nlinks;
  int bad = 0;
  snprintf(msg, msgsz, "bit for bit Bullet's");
  auto mismatch = [&](const char* what, int link, int k, double ours, double bullet) {
    if (memcmp(&ours, &bullet, sizeof ours) == 0) return;
    if (!bad++)
      snprintf(msg, msgsz, "%s of link %d, element %d: %.17g here, %.17g from Bullet", what, link, k, ours, bullet);
  };
  poke = poke && n > 0 && b->lmap[0].kind != LINK_FIXED;
  const double q0 = n > 0 ? mb->getLink(0).m_jointPos[0] : 0;
  if (poke) mb->getLink(0).m_jointPos[0] += 1e-9;
  for (int l = 0; l < n; l++) {
    if (b->lmap[l].kind == LINK_FIXED) continue;
    btMultibodyLink ref = mb->getLink(l); // a copy: Bullet's own update from its joint position
    ref.updateCacheMultiDof();
    const btMultibodyLink& link = mb->getLink(l);
    for (int k = 0; k < 4; k++)
      mismatch("m_cachedRotParentToThis", l, k, link.m_cachedRotParentToThis[k], ref.m_cachedRotParentToThis[k]);
    for (int k = 0; k < 3; k++) mismatch("m_cachedRVector", l, k, link.m_cachedRVector[k], ref.m_cachedRVector[k]);
  }
  const btMatrix3x3* rfw = &b->sm[0]; // the pass' rot_from_world, world -> link, base first
  for (int s = 0; s <= n; s++)
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        mismatch("the link rotation", s - 1, 3 * i + j, b->rot_wl[12 * s + 4 * j + i], rfw[s][j][i]);
  btVector3* w = new btVector3[n + 1];
  btVector3* v = new btVector3[n + 1];
  mb->compTreeLinkVelocities(w, v);
  for (int s = 0; s <= n; s++)
    for (int k = 0; k < 3; k++) {
      mismatch("the link angular velocity", s - 1, k, b->omega_loc[4 * s + k], w[s][k]);
      mismatch("the link velocity", s - 1, k, b->vel_loc[4 * s + k], v[s][k]);
    }
  delete[] w;
  delete[] v;
  if (poke) mb->getLink(0).m_jointPos[0] = q0;
  return bad;
}

extern "C" {

static sprBackend* bt_create(const sprModel* m, char* err, size_t errsz) {
  try {
    return create_impl(m, err, errsz);
  } catch (const std::bad_alloc&) { spr__err(err, errsz, "out of memory creating the Bullet multibody"); } catch (...) {
    spr__err(err, errsz, "Bullet raised an exception while building the multibody");
  }
  return nullptr;
}

static void bt_destroy(sprBackend* b) { destroy_impl(b); }

static void bt_set_state(sprBackend* b, const sprModel* m, const double* q, const double* qd) {
  set_state_impl(b, m, q, qd);
}

static void bt_kinematics(sprBackend* b, const sprModel* m, double* xpos, double* xrot, double* xcom, double* omega,
                          double* vcom) {
  kinematics_impl(b, m, xpos, xrot, xcom, omega, vcom);
}

static int bt_forward_dynamics(sprBackend* b, const sprModel* m, const double* tau, const double* xfrc, double* qdd) {
  return forward_dynamics_impl(b, m, tau, xfrc, qdd);
}

static int bt_minv_column(sprBackend* b, const sprModel* m, int dof, double* out) {
  return minv_column_impl(b, m, dof, out);
}

const sprBackendClass spr__bullet_backend = {
    "bullet", bt_create, bt_destroy, bt_set_state, bt_kinematics, bt_forward_dynamics, bt_minv_column, nullptr,
};

} // extern "C"
