/** @file
 * sprung — events.h: hybrid dynamics. Guards located in time by root finding, point constraints
 * added and removed between steps, and the rigid perfectly plastic impact.
 *
 * Guards. A guard is a function g(state) registered on a data; an event happens when g crosses
 * zero in its direction. spr_step_event() takes one step; if a guard crossed within it, the
 * crossing time is located by root finding on the length of the step taken from its start
 * (modified regula falsi, to SPR_EVENT_TOL by default), and the data is left just past the
 * crossing (g on its new side). Crossings within the same final bracket are reported together
 * (sprEvent.fired). Steps after an event start from the event time. A guard that
 * crosses twice within one step is not seen: choose the step accordingly.
 *
 * Constraints. A constraint holds a point of a body against the world: pinned (PIN: its world
 * position along chosen world axes is fixed) or rolling (ROLL: a circle of the body rolls on the
 * ground plane without slipping). Each evaluation solves, with the rows J of all active
 * constraints, W = M^-1 J^T and
 *     (J W) lambda = -(J qdd0 + Jdot qd + 2 w (J qd) + w^2 e),     qdd = qdd0 + W lambda,
 * where qdd0 are the accelerations of the unconstrained system (armature and prescribed joints
 * included), e the position error and w the Baumgarte frequency (0 = off, the default). Rows that
 * are linearly dependent (a pin along an axis the model cannot move in, a redundant pin) are
 * dropped by a pivoted factorisation. The constraint forces J^T lambda do no work but that of
 * drift, which the energy ledger counts in work_applied. Constraints are part of the run's state:
 * spr_data_copy copies them, spr_data_reset removes them. Models with prescribed joints cannot
 * take constraints.
 *
 * Impacts. spr_impact() applies the impulse that zeroes the velocity of every active constraint,
 *     dqd = -M^-1 J^T (J M^-1 J^T)^-1 J qd-,
 * the rigid perfectly plastic impact: call it right after adding the constraint of the contact
 * that closes. The kinetic energy it removes is reported and added to the ledger's ground
 * dissipation (every constraint is against the ground/world), so E_residual is unchanged.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_EVENTS_H
#define SPRUNG_EVENTS_H

#include "model.h"

/// Guards and constraints a data may hold at once.
#define SPR_MAX_GUARDS 16
/// Point constraints a data may hold at once.
#define SPR_MAX_CONSTRAINTS 16
/// Default event-time tolerance, s: the width of the final bracket.
#define SPR_EVENT_TOL 1e-12

// ---------------------------------------------------------------- guards and event stepping

/// A guard function of the state. d is evaluated (kinematics, forces, accelerations current); the
/// function may call the query functions (spr_point_state, ...) but must not change the state.
typedef double (*sprGuardFn)(const sprModel* m, sprData* d, void* user);

/// Crossing directions of a guard.
typedef enum sprCrossing {
  SPR_CROSS_FALLING = -1, ///< from g > 0 to g <= 0 (e.g. a height reaching the ground)
  SPR_CROSS_ANY = 0,      ///< either way
  SPR_CROSS_RISING = 1,   ///< from g < 0 to g >= 0
} sprCrossing;

/// What spr_step_event() found.
typedef struct sprEvent {
  int guard;        ///< id of the guard that fired first, SPR_NONE if the step had no event
  unsigned fired;   ///< bit i set for every guard i that crossed at this event (ties within the tolerance)
  const char* name; ///< its name ("" if none)
  double time;      ///< s, the event time (the data's time after the step)
  double value;     ///< guard value at the returned state (on the new side, |value| small)
  double bracket;   ///< s, width of the final bracket around the root (<= the tolerance)
  int iterations;   ///< trial steps the root finding took
} sprEvent;

/// Register a guard on d (name is copied, at most 31 characters, may be NULL). Returns its id or
/// SPR_NONE if d already holds SPR_MAX_GUARDS guards or fn is NULL. Guards stay registered
/// through spr_data_reset; spr_data_copy copies them. user is kept, not copied: it must stay valid
/// while the guard is registered on d or on a copy of d.
SPR_API int spr_guard_add(sprData* d, const char* name, sprGuardFn fn, void* user, sprCrossing direction);
/// Enable (on = 1) or disable (0) a guard. A disabled guard is not evaluated.
SPR_API sprStatus spr_guard_enable(sprData* d, int guard, int on);
/// Remove every guard.
SPR_API void spr_guard_clear(sprData* d);
/// Current value of a guard (NAN, with the reason in d->error, if the id is not a guard).
SPR_API double spr_guard_value(const sprModel* m, sprData* d, int guard);
/// Event-time tolerance, s (default SPR_EVENT_TOL; must be > 0).
SPR_API sprStatus spr_event_set_tolerance(sprData* d, double tol);

/// Advance by one step of size h (h <= 0: m->opt.timestep) or less: if an enabled guard crosses
/// within the step, stop just past the first crossing, located by root finding. ev (may be
/// NULL) says which guard fired (ev->guard = SPR_NONE if none). Errors as spr_step.
SPR_API sprStatus spr_step_event(const sprModel* m, sprData* d, double h, sprEvent* ev);
/// 1 if guard crossed at the event ev (the first or a simultaneous one), else 0.
SPR_API int spr_event_fired(const sprEvent* ev, int guard);
/// Step until d->time reaches t_end (the last step is shortened to land on it) or an event fires.
SPR_API sprStatus spr_run_until(const sprModel* m, sprData* d, double t_end, sprEvent* ev);

// ---------------------------------------------------------------- point constraints

/// Kind of a point constraint.
typedef enum sprConstraintType {
  SPR_CONSTRAINT_PIN = 0,  ///< a body point held at a world anchor along chosen world axes
  SPR_CONSTRAINT_ROLL = 1, ///< a circle (centre, radius, in a plane of the body) rolling on the ground without slip
} sprConstraintType;

/// A constraint. Fill with spr_constraint_def_default().
typedef struct sprConstraintDef {
  const char* name;       ///< optional, copied (at most 31 characters)
  sprConstraintType type; ///< SPR_CONSTRAINT_PIN (default) or SPR_CONSTRAINT_ROLL
  int body;               ///< body id
  double pos[3];          ///< PIN: the point; ROLL: the circle's centre; body frame, m
  double anchor[3];       ///< PIN: world position it is held at; NAN (default): its current position
  int axes;               ///< PIN: world axes held, bits 1 = x, 2 = y, 4 = z; 0 (default) = all three
  double radius;          ///< ROLL: circle radius, m (> 0); the contact is the point below the centre
} sprConstraintDef;

/// Defaults: a PIN on body SPR_NONE (set it) at the body origin, anchor NAN (its current
/// position), all three axes.
SPR_API sprConstraintDef spr_constraint_def_default(void);

/// Add a constraint between steps. Returns its id (stable until removed) or SPR_NONE with the
/// reason in d->error: full, bad body or radius, a model with prescribed joints. The data is
/// re-evaluated at the next query or step; call spr_impact() to make the velocities consistent.
SPR_API int spr_constraint_add(const sprModel* m, sprData* d, const sprConstraintDef* def);
/// Remove a constraint (its id may then be reused).
SPR_API sprStatus spr_constraint_remove(sprData* d, int constraint);
/// Remove every constraint.
SPR_API void spr_constraint_clear(sprData* d);
/// Number of active constraints.
SPR_API int spr_constraint_count(const sprData* d);
/// Whether an id is an active constraint (1) or not (0).
SPR_API int spr_constraint_active(const sprData* d, int constraint);
/// Baumgarte stabilisation frequency w, rad/s (0 = off, the default): position and velocity
/// errors decay as a critically damped oscillator of that frequency.
SPR_API sprStatus spr_constraint_set_baumgarte(sprData* d, double omega);
/// Force the constraint exerts on its body at the point (PIN) or at the contact (ROLL), world
/// frame, N, at the current state. SPR_ERR_INVALID for an id that is not active.
SPR_API sprStatus spr_constraint_force(const sprModel* m, sprData* d, int constraint, double force[3]);
/// Generalized constraint force J^T lambda of all constraints at the current state (nv).
SPR_API sprStatus spr_constraint_qfrc(const sprModel* m, sprData* d, double* qfrc);
/// Drift at the current state: the largest position error of a holonomic row (m) and the largest
/// velocity error of any row (m/s). Either may be NULL. NaN (reason in d->error, or the log) if
/// the model or data is NULL or the evaluation failed.
SPR_API void spr_constraint_drift(const sprModel* m, sprData* d, double* pos, double* vel);
/// Project the state back onto the constraints: positions by Gauss-Newton with the M-weighted
/// least correction until the position error is below tol (m) or maxit iterations, then the
/// velocities by the plastic projection (its energy goes to the ground dissipation).
SPR_API sprStatus spr_constraint_project(const sprModel* m, sprData* d, double tol, int maxit);

// ---------------------------------------------------------------- impacts

/// The outcome of a plastic impact.
typedef struct sprImpact {
  double kinetic_before; ///< J
  double kinetic_after;  ///< J
  double dissipated;     ///< kinetic_before - kinetic_after, J (>= 0 up to round-off)
  int rows;              ///< constraint rows taken
  int rank;              ///< independent rows (dependent ones are dropped)
  double residual;       ///< largest |J qd+| after the impulse, m/s
} sprImpact;

/// Apply the rigid perfectly plastic impact onto the active constraints (see the header comment)
/// and re-evaluate. out may be NULL. SPR_ERR_INVALID if no constraint is active.
SPR_API sprStatus spr_impact(const sprModel* m, sprData* d, sprImpact* out);
/// Impulse (N s, world) the last spr_impact applied through a constraint (zero if none).
SPR_API sprStatus spr_constraint_impulse(const sprData* d, int constraint, double impulse[3]);

#endif
