/** @file
 * sprung — spec.h: the mutable model builder.
 *
 * A spec collects bodies, joints, the root joint, contacts and actuators. spr_compile()
 * validates it and produces an immutable sprModel; the spec may then be edited and compiled
 * again (sweeps), or freed. Definitions passed to spr_spec_add_* are copied, never retained.
 *
 * Lifetimes of what a spec keeps. Copied (the caller's memory may go at once): every name, every
 * definition struct, option and ground set, and actuator tables. Kept by reference, and copied
 * into every model compiled from the spec: the user pointers of spr_spec_set_prescribed and
 * spr_spec_set_actuator_reference (and their functions, which must stay loaded), which must stay
 * valid until the last of the spec and those models, and of the data made from them, is freed;
 * and the actuator plugins the instances name (see spr_plugin_register).
 *
 * Frames follow URDF: a joint's frame is placed in its parent body's frame by (pos, rpy);
 * the child body's frame coincides with the joint frame at q = 0 and moves with the joint.
 * World: z up, gravity along -z by default, x forward, pitch about +y.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_SPEC_H
#define SPRUNG_SPEC_H

#include "base.h"

/// The mutable model builder (spr_spec_new, spr_urdf_load); compile it with spr_compile.
typedef struct sprSpec sprSpec;
/// The compiled, immutable model (model.h).
typedef struct sprModel sprModel;

/// Joint between a body and its parent body.
typedef enum sprJointType {
  SPR_JOINT_REVOLUTE = 0,  ///< rotation about axis; q in rad
  SPR_JOINT_PRISMATIC = 1, ///< translation along axis; q in m
  SPR_JOINT_FIXED = 2,     ///< rigid weld; no coordinate
} sprJointType;

/// How the root body is attached to the world.
typedef enum sprRootType {
  SPR_ROOT_FIXED = 0,           ///< welded to the world (URDF default, as MuJoCo's import)
  SPR_ROOT_SLIDER = 1,          ///< 1 DOF translation along a world axis (drop-test guide); q in m
  SPR_ROOT_PLANAR_XZ = 2,       ///< x and z translation, no rotation (trunk on a wall); q = (x, z) in m
  SPR_ROOT_PLANAR_XZ_PITCH = 3, ///< x, z translation and pitch about +y; q = (x, z [m], pitch [rad])
  SPR_ROOT_FLOATING =
      4, ///< 6 DOF; q = (x, y, z [m], qw, qx, qy, qz), qd = (v [m/s], w [rad/s]), both in world frame, v of the body origin
} sprRootType;

/// Time integrator. sprung owns integration; the backend only supplies accelerations.
typedef enum sprIntegrator {
  SPR_INTEGRATOR_EULER = 0, ///< semi-implicit (symplectic) Euler: velocities first, then positions
  SPR_INTEGRATOR_RK4 = 1,   ///< classical 4th-order Runge-Kutta
  /// Adaptive (SUNDIALS, engine/integrate_sundials.c): error-controlled variable steps with the
  /// discontinuities (contact onset and release, stick-slip switches, joint-limit contact)
  /// located as events. opt.timestep is then the output period: spr_step advances by one
  /// output interval, taking as many internal steps as rtol/atol need, and returns the solver's
  /// dense-output state at the output time.
  SPR_INTEGRATOR_DOPRI5 = 2, ///< ARKODE explicit Dormand-Prince 5(4), for non-stiff models
  SPR_INTEGRATOR_BDF = 3,    ///< CVODE variable-order BDF, dense Newton, difference Jacobian: stiff models
} sprIntegrator;

/// Rigid-body dynamics backend: what computes the accelerations from the forces sprung applies.
/// Both give the same equations of motion (tests/test_backends.c checks them against each
/// other); they differ in speed and rounding.
typedef enum sprBackendType {
  SPR_BACKEND_BULLET = 0, ///< Bullet's btMultiBody (Featherstone, double precision); the default
  SPR_BACKEND_NATIVE = 1, ///< sprung's own articulated-body algorithm: allocation-free, O(n) set-up and memory
} sprBackendType;

/// Backend by name ("bullet", "native"): SPR_OK, or SPR_ERR_INVALID for an unknown name.
/// spr_backend_name is the inverse ("?" for a value that is no backend).
SPR_API sprStatus spr_backend_from_name(const char* name, sprBackendType* out);
/// The name of a backend ("bullet", "native"), "?" for a value that is no backend.
SPR_API const char* spr_backend_name(sprBackendType b);
/// The names, comma-separated, for messages.
#define SPR_BACKENDS_LIST "bullet, native"

/// Global options. Fill with spr_options_default().
typedef struct sprOptions {
  double
      timestep; ///< s; 0 = choose from the model's stiffest element (see spr_suggest_timestep). Adaptive integrators: the output period
  sprIntegrator integrator; ///< default SPR_INTEGRATOR_EULER
  double gravity[3];        ///< m/s^2; default (0, 0, -9.81)
  double rtol;              ///< adaptive integrators: relative tolerance (> 0), default 1e-6
  double
      atol; ///< adaptive integrators: absolute tolerance (> 0) in the state's SI units (m, rad, m/s, rad/s, actuator units), default 1e-8; the ledger's energies use atol * total mass * 9.81 m/s^2 * 1 m (J)
  sprBackendType backend; ///< default SPR_BACKEND_BULLET
} sprOptions;

/// Integrator by name ("euler", "rk4", "dopri5", "bdf"): SPR_OK, or SPR_ERR_INVALID for an
/// unknown name. spr_integrator_name is the inverse ("?" for a value that is no integrator).
SPR_API sprStatus spr_integrator_from_name(const char* name, sprIntegrator* out);
/// Name of an integrator ("euler", ...), or "?".
SPR_API const char* spr_integrator_name(sprIntegrator in);
/// The names, comma-separated, for messages: "euler, rk4, dopri5, bdf".
#define SPR_INTEGRATORS_LIST "euler, rk4, dopri5, bdf"
/// 1 for an adaptive (SUNDIALS) integrator, else 0.
SPR_API int spr_integrator_adaptive(sprIntegrator in);

/// A rigid body. Fill with spr_body_def_default().
typedef struct sprBodyDef {
  const char* name;  ///< unique, non-empty; copied
  double mass;       ///< kg, > 0
  double com[3];     ///< centre of mass in the body frame, m
  double inertia[6]; ///< inertia about the COM in body axes, kg m^2: ixx, iyy, izz, ixy, ixz, iyz
} sprBodyDef;

/// A joint connecting child to parent. Fill with spr_joint_def_default().
typedef struct sprJointDef {
  const char* name;  ///< unique among joints (including the root); copied
  sprJointType type; ///< default SPR_JOINT_REVOLUTE
  int parent;        ///< parent body id (from spr_spec_add_body)
  int child;         ///< child body id; each body has at most one parent joint
  double pos[3];     ///< joint frame origin in the parent body frame, m
  double rpy[3];     ///< joint frame orientation in the parent frame: URDF fixed-axis roll, pitch, yaw, rad
  double axis[3];    ///< joint axis in the joint frame (normalised on compile); default (0, 1, 0)
  double q0;         ///< initial position, rad or m
  double qd0;        ///< initial velocity, rad/s or m/s
  int limited;       ///< nonzero: [lower, upper] enforced by a stiff one-sided spring-damper
  ///@{
  double lower, upper; ///< limits, rad or m
  ///@}
  double limit_stiffness; ///< N m/rad or N/m; 0 (default) = automatic: the joint's inertia at q0 times (2 pi 50 Hz)^2
  double
      limit_damping; ///< N m s/rad or N s/m; 0 with automatic stiffness = critical damping. Acts only while violated, never pulls
  double stiffness; ///< passive spring, N m/rad or N/m; default 0
  double rest;      ///< spring rest position, rad or m
  double damping;   ///< passive viscous damping, N m s/rad or N s/m; default 0
  double armature;  ///< inertia added to this joint's diagonal of M (reflected rotor), kg m^2 or kg
} sprJointDef;

/// The root joint (attaches the root body to the world). Fill with spr_root_def_default().
typedef struct sprRootDef {
  const char* name; ///< default "root"; coordinates are named name, or name_x, name_z, name_pitch, ...
  sprRootType type; ///< default SPR_ROOT_FIXED
  double pos[3];    ///< root body frame origin in the world at q = 0, m
  double rpy[3];    ///< root body frame orientation at q = 0, rad
  double axis[3];   ///< slider axis in the world frame (SPR_ROOT_SLIDER); default (0, 0, 1)
  double q0[7];     ///< initial coordinates in the order of sprRootType (floating: x y z qw qx qy qz)
  double qd0[6];    ///< initial velocities
} sprRootDef;

/// Defaults: timestep 0 (automatic), semi-implicit Euler, gravity (0, 0, -9.81) m/s^2,
/// rtol 1e-6, atol 1e-8.
SPR_API sprOptions spr_options_default(void);
/// Defaults: mass 1 kg, COM at the body origin, inertia diag(1e-3, 1e-3, 1e-3) kg m^2.
SPR_API sprBodyDef spr_body_def_default(void);
/// Defaults: revolute, parent and child SPR_NONE (set them), axis (0, 1, 0), no limits, springs
/// or dampers; automatic limit stiffness and damping.
SPR_API sprJointDef spr_joint_def_default(void);
/// Defaults: "root", fixed to the world at the origin; slider axis (0, 0, 1).
SPR_API sprRootDef spr_root_def_default(void);

/// Create an empty spec. NULL only if out of memory.
SPR_API sprSpec* spr_spec_new(void);
/// Free a spec; models compiled from it stay valid. NULL is allowed.
SPR_API void spr_spec_free(sprSpec* s);

/// Name of the model (URDF robot name). Copied.
SPR_API sprStatus spr_spec_set_name(sprSpec* s, const char* name);
/// Add a body. Returns its id (0, 1, ...) or SPR_NONE; spr_spec_error() says why
/// (empty or duplicate name, mass < 0, inertia not symmetric positive definite or violating
/// the triangle inequality, non-finite values). Mass 0 with an all-zero inertia is a massless
/// frame: spr_compile accepts it as a fixed root, on a fixed joint, or on a moving joint with
/// mass somewhere below it (otherwise that joint would move no inertia).
SPR_API int spr_spec_add_body(sprSpec* s, const sprBodyDef* def);
/// Add a joint. Returns its id or SPR_NONE (see spr_spec_error()).
SPR_API int spr_spec_add_joint(sprSpec* s, const sprJointDef* def);
/// Set the root joint (default: fixed to the world at the origin).
SPR_API sprStatus spr_spec_set_root(sprSpec* s, const sprRootDef* def);
/// Set the global options; SPR_ERR_INVALID for a negative or non-finite time step, an unknown
/// integrator or a tolerance that is not positive and finite (spr_spec_error() says which).
SPR_API sprStatus spr_spec_set_options(sprSpec* s, const sprOptions* opt);
/// Place the model at rest in its initial pose with its lowest contact point (contact spheres,
/// link geoms, else the `<collision>` shapes) height m above the ground plane, by moving the root:
/// the floating and planar roots' initial position, the slider's coordinate, a fixed root's weld
/// point. Every initial velocity becomes 0. Compiles the spec once to evaluate the pose.
/// SPR_ERR_INVALID (spr_spec_error() says why) for a negative height or nothing to place.
SPR_API sprStatus spr_spec_place(sprSpec* s, double height);
/// The options currently in the spec (the defaults for NULL).
SPR_API sprOptions spr_spec_options(const sprSpec* s);

/// Ids by name, or SPR_NONE.
SPR_API int spr_spec_find_body(const sprSpec* s, const char* name);
/// Id of the joint named name, or SPR_NONE.
SPR_API int spr_spec_find_joint(const sprSpec* s, const char* name);
/// Number of bodies in the spec.
SPR_API int spr_spec_body_count(const sprSpec* s);
/// Number of joints in the spec.
SPR_API int spr_spec_joint_count(const sprSpec* s);
/// Read or modify a joint already added (e.g. to set q0 after loading a URDF). NULL if out of range.
/// The returned pointer is valid until the next spr_spec_add_joint; its name must not be changed.
SPR_API sprJointDef* spr_spec_joint(sprSpec* s, int joint);
/// The root definition currently in the spec (modifiable; the name must not be changed).
SPR_API sprRootDef* spr_spec_root(sprSpec* s);

/// Set the initial position (velocity = 0) or velocity (velocity = 1) of a coordinate by name:
/// a joint name, or a root coordinate (root, root_x, root_z, root_pitch, root_qw, root_vx, root_wz, ...).
SPR_API sprStatus spr_spec_set_initial(sprSpec* s, const char* coord, int velocity, double value);
/// Whether a named coordinate (or velocity) is linear: 1 (m, m/s), 0 (rad, rad/s), -1 if unknown.
SPR_API int spr_spec_coord_is_linear(const sprSpec* s, const char* coord, int velocity);

/// A prescribed joint trajectory: write the position, velocity and acceleration at time t.
typedef void (*sprMotionFn)(double t, void* user, double* q, double* qd, double* qdd);

/// Prescribe a 1-DOF joint's motion (hybrid dynamics, as a simulator's "motion input"): the joint
/// follows fn exactly and the generalized force that realises it is computed each evaluation
/// (sprData.qfrc_prescribed), while every other coordinate moves under the forces. NULL clears.
/// fn and user are kept, not copied: both must outlive the spec and every model compiled from it
/// (fn is called with user at every evaluation of the data of those models).
SPR_API sprStatus spr_spec_set_prescribed(sprSpec* s, int joint, sprMotionFn fn, void* user);

/// Couple two 1-DOF joints holonomically: q[follower] = multiplier * q[leader] + offset (URDF
/// `<mimic>`), in m or rad as the joints are. Solved with the point constraints (events.h) in every
/// evaluation; spr_compile sets the follower's q0 and qd0 from the leader's. Not combinable
/// with prescribed joints. SPR_ERR_INVALID for fixed or equal joints, a follower coupled twice,
/// a cycle of couplings or a non-finite coefficient.
SPR_API sprStatus spr_spec_add_coupling(sprSpec* s, int follower, int leader, double multiplier, double offset);
/// Number of joint couplings in the spec.
SPR_API int spr_spec_coupling_count(const sprSpec* s);
/// Couplings in a compiled model.
SPR_API int spr_model_coupling_count(const sprModel* m);

/// The files this spec was read from, transitively: the model file, every mesh and every file a
/// mesh names, terrain files and the height-field CSVs and meshes their elements name — each once,
/// in the order first named, as the path the loader opened (relative paths stay relative to the
/// working directory). The command line refuses an output that is one of them; a sweep hashes
/// them all. A file a loader could not open is listed too (it was named, so it is an input).
SPR_API int spr_spec_file_count(const sprSpec* s);
/// File i of that list (borrowed: valid while the spec lives), NULL when i is out of range.
SPR_API const char* spr_spec_file(const sprSpec* s, int i);
/// Add a path to that list (the loaders call it; a program reading its own data files may too).
/// A path already listed is not added again. SPR_ERR_INVALID for NULL or "", SPR_ERR_NOMEM.
SPR_API sprStatus spr_spec_add_file(sprSpec* s, const char* path);

/// Message of the last failed spr_spec_* call ("" if none).
SPR_API const char* spr_spec_error(const sprSpec* s);

/// Validate the spec and build an immutable model. Returns NULL on failure and writes the reason
/// (naming the body, joint or parameter) into err (if err is not NULL, at most errsz bytes).
SPR_API sprModel* spr_compile(const sprSpec* s, char* err, size_t errsz);

#endif
