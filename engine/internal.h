/* sprung — engine/internal.h: the engine's private model, data and spec structures and the
 * functions of its core (spec, compile, step, integrators, rigid-body algorithms). Included by
 * engine/, engine/io/ and contact/ for the structures; the engine core reaches the contact module
 * only through contact/contact_priv.h. Never included by public headers. */
#ifndef SPRUNG_INTERNAL_H
#define SPRUNG_INTERNAL_H

#include <stdarg.h>
#include <stdio.h>

#include "sprung/sprung.h"
#include "util.h"
#include "backend.h"

// ---------------------------------------------------------------- spec

typedef struct sprSpecActuator {
  char* name;
  const sprActuatorPlugin* plugin;
  int njoint;
  int joint[SPR_ACT_MAXJOINT];
  double* param; // (nparam) values; NAN = not set and required
  double* table; // copied table or NULL
  int ntable;
  sprReferenceFn ref;
  void* ref_user;
} sprSpecActuator;

struct sprSpec {
  char* name;
  sprMotionFn* presc_fn; // per joint (cap_joint), NULL = free
  void** presc_user;
  sprOptions opt;
  sprRootDef root;
  int nbody, cap_body;
  sprBodyDef* body; // names owned
  int njoint, cap_joint;
  sprJointDef* joint; // names owned
  int ncontact, cap_contact;
  sprContactDef* contact; // names owned
  sprGroundDef ground;
  int nact, cap_act;
  sprSpecActuator* act;
  struct sprGeomSpec* cgeom; // link geoms, terrain, self-collision pairs (contact/collision.c); NULL = none
  struct sprSpecGeom* geom;  // meshes and joint couplings (engine/couplings.c)
  char** file;               // spr_spec_file: the files read, owned, each once
  int nfile, cap_file;
  char error[SPR_ERROR_SIZE];
  // name indexes (engine/spec.c): open addressing, id + 1 per slot, 0 = empty; O(1) lookups keep
  // building an n-link spec O(n)
  int* body_index;
  int* joint_index;
  int body_index_cap, joint_index_cap;
  int* body_parent_joint; // (cap of body_index) joint whose child the body is, -1 = none, at add time
};

// validate a body definition (shared by the builder and the URDF loader); mass 0 with a zero
// inertia is a massless frame (spr_compile checks where one may be)
int spr__check_body(const sprBodyDef* def, char* err, size_t errsz);
int spr__body_massless(const sprBodyDef* def);

// meshes and joint couplings of a spec and a model (engine/couplings.c)
struct sprSpecGeom;
struct sprModelGeom;
void spr__spec_geom_free(struct sprSpecGeom* g);
// copy them into the model (bodies renumbered by newidx, joints by the child body); 0 on success
int spr__compile_geom(const sprSpec* s, sprModel* m, const int* newidx, char* err, size_t errsz);
// validate one joint's fields against nbody bodies, the root, the whole spec (engine/validate.c);
// 0, or -1 with a message naming the element and parameter
// the fusion plan of a compiled model's bodies into priv->fuse_* (engine/fuse.c)
void spr__fuse_plan(sprModel* m);
int spr__check_joint(const sprJointDef* j, int nbody, char* err, size_t errsz);
int spr__check_root(const sprRootDef* r, char* err, size_t errsz);
int spr__validate_spec(const sprSpec* s, char* err, size_t errsz);

// ---------------------------------------------------------------- model

// One row per sprRootType (engine/spec.c): the root joint's coordinates and their names.
typedef struct sprRootInfo {
  const char* name;       // as the URDF extension <sprung:root type="..."> spells it
  int nq, nv;             // coordinates and velocities
  int nlinear;            // leading coordinates (and velocities) in m (m/s); the rest rad (rad/s)
  const char* qsuffix[7]; // coordinate k is named <root name><qsuffix[k]>
  const char* vsuffix[6]; // velocity k is named <root name><vsuffix[k]>
} sprRootInfo;
enum { SPR__NROOT = SPR_ROOT_FLOATING + 1 };
extern const sprRootInfo spr__root_info[SPR__NROOT];

// prescribed joints per model (compile() refuses more; step.c keeps their targets on the stack)
#define SPR__MAX_PRESCRIBED 64

// The arrays of sprModelPriv, X(type, name, rows, cols) as in sprung/xmacro.h.
#define SPR__MODEL_PRIV_ARRAYS(X) \
  X(int, arm_dof, nv, 1)    /* DOFs with armature (the first narm entries) */ \
  X(int, dof_parent, nv, 1) /* the nearest DOF towards the root whose motion moves this one's, -1 = none */ \
  X(sprJointInfo, act_jinfo, nact, SPR_ACT_MAXJOINT) \
  X(const double*, act_table, nact, 1) \
  X(int, act_ntable, nact, 1) \
  X(sprReferenceFn, act_ref, nact, 1) \
  X(void*, act_ref_user, nact, 1) \
  X(int, presc_dof, npresc, 1) \
  X(sprMotionFn, presc_fn, npresc, 1) \
  X(void*, presc_user, npresc, 1) \
  X(int, fuse_group, nb, 1)      /* fusion plan (engine/fuse.c): the body's group head */ \
  X(int, fuse_members, nb, 1)    /* at a head: bodies welded to it */ \
  X(double, fuse_rot, nb, 9)     /* the body's frame in its head's frame (rotation, row-major) */ \
  X(double, fuse_pos, nb, 3)     /* ... and origin */ \
  X(double, fuse_mass, nb, 1)    /* at a head: the group's mass, kg */ \
  X(double, fuse_com, nb, 3)     /* ... COM in the head frame, m */ \
  X(double, fuse_inertia, nb, 9) /* ... inertia about that COM in head axes, kg m^2 */

struct sprModelPriv {
  sprArena arena;
  const sprBackendClass* backend;
  int narm;       // DOFs with armature
  int npresc;     // prescribed DOFs
  int dense_minv; // armature and prescribed corrections from a factored M (step.c)
#define SPR__X(type, name, rows, cols) type* name;
  SPR__MODEL_PRIV_ARRAYS(SPR__X)
#undef SPR__X
  int nstamp;                 // doubles in the state stamp
  struct sprGeomModel* cgeom; // contact geometry (contact/collision.c); NULL = the plane fast path
  char timestep_reason[256];
  struct sprModelGeom* geom; // meshes (engine/couplings.c), in the arena
  int ncouple;               // joint couplings q[f] = mult q[l] + offset, solved with the constraints
  int* couple_dof;           // (ncouple x 2): follower, leader DOF
  double* couple_coef;       // (ncouple x 2): multiplier, offset
  int* couple_padr;          // (ncouple + 1): coupling c's DOF path starts at couple_path[couple_padr[c]]
  int* couple_path;          // the DOFs on the paths from its two DOFs to the root, deepest first
  // follower elimination (engine/couplings.c, constraints.c): qd = G qd_r with G one gain per
  // DOF, the followers' columns folded into their (ultimate) leader's reduced coordinate
  int reduced;      // the couplings take the reduced system G^T M G (the path rule, compile.c)
  int nred;         // reduced coordinates; 0 = not built (no couplings, or too large)
  int* red_of;      // (nv) the DOF's reduced coordinate
  double* red_gain; // (nv) qd[k] = red_gain[k] qd_r[red_of[k]]
  int* red_parent;  // (nred) elimination tree of G^T M G (-1 = none): its LTDL keeps the sparsity
  double red_flops; // multiply-adds of that factorisation (sum of tree depth^2 / 2)
  double omega_max; // rad/s: the fastest vibration (timestep_reason names its element)
  double* q_scale;  // (nq) m or rad: a coordinate's own scale, for the divergence check
  double* v_scale;  // (nv)
  int nfuse;        // bodies welded into a group head (fuse_* arrays); 0 = none
  int planar;       // every body moves in the world xz plane (spr__model_planar): the native
                    // backend then runs on three-component spatial vectors
};

// ---------------------------------------------------------------- data

// The energy ledger, each term named once. Integrated terms: X(slot, rate field of sprRates
// (W), sprEnergy field (J)); the integrators accumulate the rate into quad[SPR__Q_slot].
#define SPR__LEDGER_INTEGRATED(X) \
  X(MOTOR, P_motor, work_motor) \
  X(APPLIED, P_applied, work_applied) \
  X(DISS_JOINT, D_joint, dissipated_joint) \
  X(DISS_ACTUATOR, D_actuator, dissipated_actuator) \
  X(DISS_GROUND, D_ground, dissipated_ground)
// stored terms: X(field of sprRates (J), sprEnergy field (J))
#define SPR__LEDGER_STORED(X) \
  X(E_joint, elastic_joint) \
  X(E_actuator, elastic_actuator) \
  X(E_ground, elastic_ground)

enum {
#define SPR__X(slot, rate, field) SPR__Q_##slot,
  SPR__LEDGER_INTEGRATED(SPR__X)
#undef SPR__X
      SPR_NQUAD
};

// power and energy of one evaluation, summed over the force elements
typedef struct sprRates {
#define SPR__X(slot, rate, field) double rate; // W; P_ into the mechanism, D_ dissipated (>= 0)
  SPR__LEDGER_INTEGRATED(SPR__X)
#undef SPR__X
#define SPR__X(stored, field) double stored; // J, stored elastic energy
  SPR__LEDGER_STORED(SPR__X)
#undef SPR__X
  double K_internal; // J, kinetic energy of actuator internal inertias
} sprRates;

// The double arrays of sprDataPriv, X(name, rows, cols) as in sprung/xmacro.h (narm, npresc and
// nstamp from sprModelPriv; nmfac, ncrbw, nmvec from engine/data.c). State arrays are copied by spr_data_copy; scratch arrays are not.
#define SPR__DATA_PRIV_STATE(X) \
  X(con_anchor, ncontact, 3) /* stick-slip anchors on the ground, world */ \
  X(con_vt, ncontact, 3)     /* stick-slip: tangential slip velocity at the last mode update, world */ \
  X(stamp, nstamp, 1)        /* the state the cached evaluation belongs to */
#define SPR__DATA_PRIV_SCRATCH(X) \
  X(xfrc, nbody, 6) /* total body wrench at the COM, world */ \
  X(tau, nv, 1)     /* total generalized force */ \
  X(minv, narm, nv) /* inverse mass matrix columns of armature DOFs */ \
  X(armA, narm, narm) \
  X(army, narm, 1) \
  X(pW, npresc, nv) /* armature-corrected M^-1 columns of prescribed DOFs */ \
  X(pA, npresc, npresc) \
  X(pb, npresc, 1) \
  X(mfac, nmfac, 1)     /* dense path: Cholesky factor of M0 + armature (nv x nv) ... */ \
  X(crb_work, ncrbw, 1) /* ... the composite rigid-body recursion's scratch ... */ \
  X(mvec, nmvec, 1)     /* ... and a right-hand side (nv); empty on the backend-column path */ \
  X(q0, nq, 1)          /* integrator: start-of-step state ... */ \
  X(qd0, nv, 1) \
  X(x0, nx, 1) \
  X(xd0, nx, 1) \
  X(s0, ns, 1) \
  X(kqd, 4, nv) /* ... and RK4 stage derivatives */ \
  X(kqdd, 4, nv) \
  X(kxd, 4, nx) \
  X(kxdd, 4, nx) \
  X(ksd, 4, ns) \
  X(dyn_work, ndynwork, 1) /* spr_mass_matrix, spr_bias_forces, spr_inverse_dynamics */
#define SPR__DATA_PRIV_ARRAYS(X) SPR__DATA_PRIV_STATE(X) SPR__DATA_PRIV_SCRATCH(X)

struct sprDataPriv {
  sprBackend* be;
  const sprBackendClass* be_class; // the table be came from: it alone may destroy be
#define SPR__X(name, rows, cols) double* name;
  SPR__DATA_PRIV_ARRAYS(SPR__X)
#undef SPR__X
  sprRates rates;         // from the last evaluation
  double quad[SPR_NQUAD]; // integrated ledger quantities (SPR__Q_*), J
  double E0;              // total energy at time 0
  int have_E0;
  double kquad[4 * SPR_NQUAD]; // RK4 stage rates of the ledger
  int valid;                   // the cached evaluation belongs to stamp
  int mfac_valid;              // mfac belongs to the state of the last evaluation
  // guards, point constraints and their scratch (engine/constraints.c, engine/events.c)
  struct sprHybrid* hyb;
  // plugins' per-instance scratch (engine/actuators.c): instance a at act_user + act_useradr[a]
  unsigned char* act_user;
  size_t* act_useradr; // (nact)
  size_t act_usersize; // bytes
  // compute()'s arguments per instance (engine/actuators.c), made with the data: each
  // evaluation writes only the time and the joints' q and qd (act_qqd: q, then qd, per instance)
  struct sprActuatorCompute* act_io; // (nact)
  double* act_qqd;                   // (nact x 2 SPR_ACT_MAXJOINT)
  // adaptive integrator's solver (engine/integrate_sundials.c); NULL for Euler and RK4
  struct sprSundials* sun;
  struct sprGeomData* cgeom; // ODE geoms and the contact buffers (contact/collision.c), if the model has them
};

// ---------------------------------------------------------------- modules called by the step

// joint springs, dampers and limits (engine/passive.c)
void spr__passive_compute(const sprModel* m, sprData* d, sprRates* r);
// actuator instances (engine/actuators.c)
void spr__actuators_compute(const sprModel* m, sprData* d, sprRates* r);
void spr__actuators_post(const sprModel* m, sprData* d);
int spr__actuators_init(const sprModel* m, sprData* d, char* err, size_t errsz);
// the data's per-instance plugin scratch: allocate (0 or -1), free, copy
int spr__actuators_data_alloc(const sprModel* m, sprData* d);
void spr__actuators_data_free(struct sprDataPriv* p);
void spr__actuators_data_copy(struct sprDataPriv* dst, const struct sprDataPriv* src);
// fastest vibration an actuator adds, from finite differences about the initial state, rad/s
double spr__actuators_max_frequency(const sprModel* m, const double* Mdiag, const char** which);
// evaluate everything at the current state (engine/step.c)
sprStatus spr__evaluate(const sprModel* m, sprData* d, int update_modes);
// prescribed joints' q and qd from their trajectories at d->time (what spr__evaluate starts with)
void spr__prescribed_state(const sprModel* m, sprData* d);
// make the cached evaluation current (re-evaluates if the state was changed by hand)
sprStatus spr__ensure(const sprModel* m, sprData* d);
// the scales the divergence check judges a step by (engine/step.c); 0, or -1 if out of memory
int spr__divergence_setup(sprModel* m);

// independent rigid-body algorithms (engine/rbd.c)
// recursive Newton-Euler: tau = M(q) qdd + C(q, qd) qd + g(q) (no armature); g_on = 0 drops gravity
void spr__rnea(const sprModel* m, const double* q, const double* qd, const double* qdd, int g_on, double* tau,
               double* work);
size_t spr__rnea_work_size(const sprModel* m);
// diagonal of M(q) plus armature (nv) in O(n); 0, or -1 if out of memory
int spr__mass_diag(const sprModel* m, const double* q, double* Md);
// composite rigid-body algorithm: the whole M(q) WITHOUT armature (nv x nv, row-major, both
// triangles) in O(nv x depth); work holds spr__rnea_work_size(m) doubles
void spr__crba(const sprModel* m, const double* q, double* M, double* work);
// the same from body poses already computed at q (sprData's body_xpos, body_xrot)
void spr__crba_poses(const sprModel* m, const double* xpos, const double* xrot, double* M, double* work);
// M (lower triangle along the DOF tree only; other entries untouched, no armature) and the
// bias C(q, qd) - J^T xfrc (nv; xfrc the body wrenches at the COM, world, gravity included)
// from evaluated body poses and angular velocities, in one composite-inertia set-up; work holds
// spr__crba_bias_work_size(m) doubles
size_t spr__crba_bias_work_size(const sprModel* m);
void spr__crba_bias_poses(const sprModel* m, const double* xpos, const double* xrot, const double* omega,
                          const double* qd, const double* xfrc, double* M, double* bias, double* work);
// the model's fastest vibration (rad/s) from the diagonal inertias Md; what names its element
double spr__fastest_frequency(const sprModel* m, const double* Md, char* what, size_t whatsz);
// doubles of sprDataPriv.dyn_work: the scratch of spr_mass_matrix, spr_bias_forces and
// spr_inverse_dynamics, so that a controller calling them each step allocates nothing
size_t spr__dyn_work_size(const sprModel* m);
// body frames and velocities from q, qd by sprung's own recursion (for tests and inverse dynamics)
void spr__kinematics_rbd(const sprModel* m, const double* q, const double* qd, double* xpos, double* xrot,
                         double* omega, double* vorigin);
// 1 if every body of the model moves in the world xz plane whatever q: a root that moves in it
// (fixed, slider with no y part, planar_xz, planar_xz_pitch) turned only about y, every joint
// frame turned only about y, revolute axes along y, prismatic axes with no y part
int spr__model_planar(const sprModel* m);

// ---------------------------------------------------------------- hybrid dynamics

// guards and point constraints of one data (engine/constraints.c); allocated with the data so
// stepping never allocates. reset removes the constraints and keeps the guards.
typedef struct sprHybrid sprHybrid;
sprHybrid* spr__hybrid_new(const sprModel* m);
void spr__hybrid_free(sprHybrid* h);
void spr__hybrid_copy(const sprModel* m, sprHybrid* dst, const sprHybrid* src);
void spr__hybrid_reset(sprHybrid* h);
// the step hook: add the forces of the active constraints to d->qdd (0 on success)
int spr__constraints_apply(const sprModel* m, sprData* d, sprRates* r);
// the couplings by follower elimination (engine/constraints.c): qdd from the reduced system in
// place of the backend's forward dynamics and every correction; 0 when done, else the
// ordinary path must run (not chosen, point constraints, Baumgarte, or a failed factor)
int spr__couplings_reduced(const sprModel* m, sprData* d, sprRates* r);
// after a reduced evaluation: run the backend's forward dynamics (into scratch, nv) so its
// inverse-mass columns are current for the constraint solve (engine/step.c); 0 on success
int spr__backend_refresh(const sprModel* m, sprData* d, double* scratch);
// H := its L^T D L factor along the elimination tree par (Featherstone's LTDL, engine/step.c;
// n x n rows, entries off the tree paths unread): 0, or -1 at a pivot that is not positive
int spr__ltdl_factor(double* H, const int* par, int n);
// b := H^-1 b from that factor, given b[k] = 0 for k > top
void spr__ltdl_solve(const double* H, const int* par, int n, double* b, int top);
// armature-corrected column dof of M^-1 at the state of the last evaluation (engine/step.c)
int spr__minv_column(const sprModel* m, sprData* d, int dof, double* out);
// (M0 + A)^-1 tau likewise, from the factor or the backend's minv_apply; -1 if neither is there
int spr__minv_apply(const sprModel* m, sprData* d, const double* tau, int coupled, double* out);
// the factored M0 + A of the last evaluation (dense path, engine/step.c) for the couplings'
// rows: whether it is current; b := L^-T b for b non-zero only on DOFs i, j and their ancestors;
// sum of x y / D over those DOFs; b := (M0 + A)^-1 b
int spr__mass_factor_current(const sprModel* m, const sprData* d);
void spr__mass_half_pair(const sprModel* m, const sprData* d, double* b, int i, int j);
double spr__mass_dot_pair(const sprModel* m, const sprData* d, const double* x, const double* y, int i, int j);
void spr__mass_solve(const sprModel* m, const sprData* d, double* b);
// advance by a step of size h with m->opt.integrator (engine/step.c)
sprStatus spr__step_h(const sprModel* m, sprData* d, double h);

// adaptive integrators (engine/integrate_sundials.c). One solver (and SUNContext) per data.
typedef struct sprSundials sprSundials;
sprSundials* spr__sundials_new(const sprModel* m, char* err, size_t errsz);
void spr__sundials_free(sprSundials* s);
// forget the solver's history: the next step re-initialises it from the data's state
void spr__sundials_invalidate(sprSundials* s);
// integrate from d->time to d->time + h (contact and limit events located and restarted on);
// leaves the state at the end in d, not yet evaluated (spr__step_h evaluates it)
sprStatus spr__sundials_step(const sprModel* m, sprData* d, double h);
// spr__step_h's final evaluation at the output state (reuses the rootfinder's when it is current)
sprStatus spr__sundials_finish(const sprModel* m, sprData* d);
// after spr__step_h's final evaluation: remember the state the solver may continue from
void spr__sundials_record(const sprModel* m, sprData* d);
// integrate positions: q_out = q (+) h v (handles the floating root's quaternion)
void spr__integrate_q(const sprModel* m, const double* q, const double* v, double h, double* qout);

#endif
