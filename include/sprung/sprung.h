/** @file
 * sprung — sprung.h: the umbrella header and the simulation API.
 *
 *   sprSpec* s = spr_spec_new();            // or spr_urdf_load("robot.urdf", ...)
 *   ... spr_spec_add_body / add_joint / add_contact / add_actuator ...
 *   sprModel* m = spr_compile(s, err, sizeof err);
 *   sprData* d = spr_data_new(m, err, sizeof err);
 *   while (d->time < 1.0) if (spr_step(m, d) != SPR_OK) { puts(d->error); break; }
 *   spr_data_free(d); spr_model_free(m); spr_spec_free(s);
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_SPRUNG_H
#define SPRUNG_SPRUNG_H

// every engine header (libsprung): one include gives the whole engine API; the analysis and
// robot headers (sprung/analysis/, sprung/robots/) belong to libsprung_models and are included
// on their own. tests/test_api.c checks that this list names every header in include/sprung/.
#include "actuator.h"
#include "asat.h"
#include "base.h"
#include "contact.h"
#include "csv.h"
#include "events.h"
#include "file.h"
#include "geom.h"
#include "linalg.h"
#include "mesh.h"
#include "model.h"
#include "plugin.h"
#include "spec.h"
#include "sprung/version.h" // generated beside the installed headers (base.h includes it the same way)
#include "tendon.h"
#include "trace.h"
#include "units.h"
#include "urdf.h"
#include "xmacro.h"

/// Free a compiled model (after every sprData made from it). NULL is allowed.
SPR_API void spr_model_free(sprModel* m);

/// Allocate data for a model in its initial state (model q0/qd0, actuators initialised, t = 0).
/// NULL on failure, with the reason in err. The model must outlive the data.
SPR_API sprData* spr_data_new(const sprModel* m, char* err, size_t errsz);
/// Free a data. NULL is allowed.
SPR_API void spr_data_free(sprData* d);
/// Back to the initial state; inputs zeroed, ledger restarted.
SPR_API sprStatus spr_data_reset(const sprModel* m, sprData* d);
/// Copy the whole state of src (including contact modes and the ledger) into dst; both must
/// belong to m.
SPR_API sprStatus spr_data_copy(const sprModel* m, sprData* dst, const sprData* src);

/// Advance by m->opt.timestep with m->opt.integrator. On divergence returns SPR_ERR_DIVERGED
/// and d->error says when and in which joint; the state is then left as it was before the step.
/// A step diverged when a value became NaN or infinite, or changed within the step by more than
/// 1e3 times its own scale (a coordinate by 1e3 of the model's length scale, its longest joint
/// offset, contact reach or radius of gyration, or 1e3 rad; a velocity by enough to move that far
/// in one step; an actuator state by 1e6 times its size), so a light, stiff, stable model runs.
/// The message advises a smaller step only when the step exceeds the stiffest element's
/// stability limit 2/omega; otherwise it points at the forces.
/// With an adaptive integrator (SPR_INTEGRATOR_DOPRI5, _BDF) opt.timestep is the output period:
/// one call advances by one output interval with as many error-controlled internal steps as
/// needed, and the state returned is the solver's dense output at the new time; a solver failure
/// (too many steps, step size underflow) returns SPR_ERR_DIVERGED naming the time, the state
/// component and what to change.
SPR_API sprStatus spr_step(const sprModel* m, sprData* d);
/// Advance to t_end (>= d->time, s). Fixed-step integrators take opt.timestep steps, the last one
/// shortened to land on t_end; adaptive ones (dopri5, bdf) integrate to t_end in one output
/// interval, with as many internal steps as the tolerances need. Errors as spr_step.
SPR_API sprStatus spr_integrate_to(const sprModel* m, sprData* d, double t_end);

/// Work of an adaptive integrator over the data's life (zeros for Euler and RK4).
typedef struct sprIntegratorStats {
  long evaluations;       ///< model evaluations by the solver (right-hand sides, root functions, Jacobian columns)
  long events;            ///< contact and joint-limit events located by the rootfinder
  long restarts;          ///< solver (re)initialisations: at the start, after events and after changes by hand
  double last_event_time; ///< s, time the rootfinder located the last event at (NAN if none)
} sprIntegratorStats;
/// The adaptive integrator's statistics of a data, written to *out.
SPR_API sprStatus spr_integrator_stats(const sprData* d, sprIntegratorStats* out);

/// Compute every derived quantity (kinematics, forces, accelerations, telemetry) for the current
/// state without advancing. Needed only after writing to d->q, d->qd, ... by hand.
SPR_API sprStatus spr_forward(const sprModel* m, sprData* d);

/// Ids by name, or SPR_NONE.
SPR_API int spr_body_id(const sprModel* m, const char* name);
/// Id of the joint named name, or SPR_NONE.
SPR_API int spr_joint_id(const sprModel* m, const char* name);
/// Id of the actuator named name, or SPR_NONE.
SPR_API int spr_actuator_id(const sprModel* m, const char* name);
/// Id of the contact element named name, or SPR_NONE.
SPR_API int spr_contact_id(const sprModel* m, const char* name);
/// Index in q of a coordinate name (joint name, or root_x, root_z, ...), or SPR_NONE.
SPR_API int spr_coord_id(const sprModel* m, const char* name);
/// Index in qd of a velocity name, or SPR_NONE.
SPR_API int spr_dof_id(const sprModel* m, const char* name);

/// Queries. Each re-evaluates the data if its state was changed by hand (as spr_forward) and
/// returns SPR_OK, or SPR_ERR_INVALID for a NULL model, data or input, or a body id out of range
/// (SPR_ERR_BACKEND if the evaluation failed). On an error every requested output is set to NaN
/// and the reason is in d->error (in the log, as an error, when d is NULL).

/// World position (m) and rotation (row-major) of a body frame. Either output may be NULL.
SPR_API sprStatus spr_body_pose(const sprModel* m, sprData* d, int body, double pos[3], double rot[9]);
/// Angular velocity (rad/s) and velocity of the body frame origin (m/s), world frame.
SPR_API sprStatus spr_body_velocity(const sprModel* m, sprData* d, int body, double omega[3], double v[3]);
/// World position (m) and velocity (m/s) of a point given in a body's frame (m). Either output
/// may be NULL.
SPR_API sprStatus spr_point_state(const sprModel* m, sprData* d, int body, const double local[3], double pos[3],
                                  double vel[3]);
/// Centre of mass of the whole system (m) and its velocity (m/s). Either may be NULL.
SPR_API sprStatus spr_com(const sprModel* m, sprData* d, double com[3], double vcom[3]);

/// The energy ledger at the current state (every field NaN on an error).
SPR_API sprStatus spr_energy(const sprModel* m, sprData* d, sprEnergy* e);

/// Ground reaction force on one body (or all bodies: body = SPR_NONE), world frame, N, and its
/// centre of pressure on the ground plane, m (NAN if there is no contact force). Either output
/// may be NULL.
SPR_API sprStatus spr_ground_reaction(const sprModel* m, sprData* d, int body, double force[3], double cop[3]);

/// Rigid-body dynamics at the current q (and qd). They use scratch allocated with the data, so a
/// controller may call them every step without allocating; the outputs are NaN on an error (a
/// NULL argument), with the message in d->error. They do not change the state or the cached
/// evaluation.

/// Joint-space mass matrix at the current coordinates, armature included, row-major (nv x nv).
/// Computed by sprung's own recursive Newton-Euler code, independently of the backend.
SPR_API sprStatus spr_mass_matrix(const sprModel* m, sprData* d, double* M);
/// Generalized bias forces b(q, qd) (Coriolis, centrifugal, gravity) with M qdd + b = tau (nv).
SPR_API sprStatus spr_bias_forces(const sprModel* m, sprData* d, double* bias);
/// Inverse dynamics: tau = M qdd + b for the current q, qd and the given qdd (nv each);
/// armature included, contact and actuator forces not.
SPR_API sprStatus spr_inverse_dynamics(const sprModel* m, sprData* d, const double* qdd, double* tau);

/// Mechanical stiffness an actuator renders at the current state of d: K_ij = -d tau_i / d q_j
/// with its internal state, the joint velocities and the time held (central differences of its
/// compute() over the joint positions, step 1e-6 rad or m). K is njoint x njoint, row-major (at
/// most 2 x 2). A plugin whose reference reads the live state (a closure over d) sees it held too.
SPR_API sprStatus spr_actuator_stiffness(const sprModel* m, sprData* d, int actuator, double* K);

/// A time step small enough for the model's stiffest element, with the reason (which element,
/// its natural frequency) written into why (if not NULL). Used when opt.timestep is 0.
SPR_API double spr_suggest_timestep(const sprModel* m, char* why, size_t whysz);

#endif
