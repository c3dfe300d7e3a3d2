/** @file
 * sprung — model.h: the compiled model (immutable) and the per-run data (mutable).
 *
 * One model serves any number of data instances (sweeps, threads). Arrays are documented with
 * their dimensions. After spr_step() or spr_forward(), every computed quantity in sprData
 * (kinematics, forces, telemetry) describes the state (time, q, qd, x, xd, s) it holds.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_MODEL_H
#define SPRUNG_MODEL_H

#include "contact.h"
#include "plugin.h"
#include "spec.h"

struct sprModelPriv;
struct sprDataPriv;
/// The per-run mutable state of a model (struct sprData below).
typedef struct sprData sprData;

/// The compiled model: immutable, shared by any number of sprData (spr_compile; free with
/// spr_model_free). Arrays are sized as noted in parentheses, e.g. (nbody x 3).
struct sprModel {
  const char* name;          ///< model name
  int nbody;                 ///< bodies; body 0 is the root, parents precede children
  int njoint;                ///< joints = nbody: joint i moves body i; joint 0 is the root joint
  int nq;                    ///< generalized coordinates = dim(q)
  int nv;                    ///< degrees of freedom = dim(qd)
  int ncontact;              ///< contact elements
  int nact;                  ///< actuator instances
  int nx;                    ///< actuator internal coordinates (each with a velocity)
  int ns;                    ///< actuator first-order states
  sprOptions opt;            ///< options; opt.timestep is resolved (> 0)
  double timestep_suggested; ///< s: the step spr_suggest_timestep() gave for this model
  sprRootType root_type;     ///< how the root body is attached to the world
  double total_mass;         ///< kg

  // bodies
  const char* const* body_name; ///< (nbody)
  const int* body_parent;       ///< parent body, -1 for the root (nbody)
  const double* body_mass;      ///< kg (nbody)
  const double* body_com;       ///< COM in body frame, m (nbody x 3)
  const double* body_inertia;   ///< inertia about the COM in body axes, kg m^2, row-major (nbody x 9)

  // joints (joint j moves body j; entries of joint 0 describe the root)
  const char* const* jnt_name; ///< (njoint)
  const int* jnt_type;         ///< sprJointType; jnt_type[0] = SPR_JOINT_FIXED, see root_type (njoint)
  const int* jnt_qadr;         ///< first index in q (njoint)
  const int* jnt_dadr;         ///< first index in qd (njoint)
  const int* jnt_nq;           ///< coordinates of the joint (njoint)
  const int* jnt_nv;           ///< velocities of the joint (njoint)
  const double* jnt_pos;       ///< joint frame origin in the parent frame (world for the root), m (njoint x 3)
  const double* jnt_rot;       ///< joint frame rotation in the parent frame, row-major (njoint x 9)
  const double* jnt_axis;      ///< unit axis in the joint frame; root slider: world axis (njoint x 3)
  const int* jnt_limited;      ///< (njoint)
  const double* jnt_range;     ///< lower, upper (njoint x 2)
  const double* jnt_limit_k;   ///< limit spring (njoint)
  const double* jnt_limit_c;   ///< limit damper (njoint)
  const double* jnt_stiffness; ///< passive spring (njoint)
  const double* jnt_rest;      ///< spring rest position (njoint)
  const double* jnt_damping;   ///< passive damper (njoint)
  const double* q0;            ///< initial coordinates (nq)
  const double* qd0;           ///< initial velocities (nv)
  const int* q_joint;          ///< joint of each coordinate (nq)
  const int* dof_joint;        ///< joint of each degree of freedom (nv)
  const double* dof_armature;  ///< total armature per DOF: joint + actuator reflected inertia (nv)
  const char* const* q_name;   ///< coordinate names (nq)
  const char* const* dof_name; ///< velocity names (nv)

  // contacts
  const char* const* con_name;        ///< (ncontact)
  const int* con_body;                ///< (ncontact)
  const double* con_pos;              ///< point or sphere centre in body frame, m (ncontact x 3)
  const double* con_radius;           ///< m (ncontact)
  const sprContactParams* con_params; ///< (ncontact)
  sprGroundDef ground;                ///< the ground plane

  // actuators
  const char* const* act_name;                ///< (nact)
  const sprActuatorPlugin* const* act_plugin; ///< (nact)
  const int* act_njoint;                      ///< (nact)
  const int* act_joint;                       ///< joint ids, -1 if unused (nact x SPR_ACT_MAXJOINT)
  const int* act_paramadr;                    ///< first index in act_param (nact)
  const double* act_param;                    ///< resolved parameter values (sum of nparam)
  const int* act_xadr;                        ///< first internal coordinate in x (nact)
  const int* act_sadr;                        ///< first first-order state in s (nact)

  struct sprModelPriv* priv; ///< the engine's private part; do not touch
};

/// The energy ledger of a run. E_total = kinetic + gravity + elastic; the residual
/// E_total(t) - E_total(0) - W_in + W_dissipated is zero for an exact integrator.
typedef struct sprEnergy {
  double kinetic; ///< bodies, armature and actuator internal inertias, J
  double gravity; ///< gravitational potential, J (zero at z = 0)
  double elastic; ///< joint springs and limits, actuator springs, ground springs, J
  ///@{
  double elastic_joint, elastic_actuator, elastic_ground; ///< parts of elastic, J
  ///@}
  double total;        ///< kinetic + gravity + elastic, J
  double total0;       ///< total at time 0, J
  double work_motor;   ///< work done by actuator motors, J
  double work_applied; ///< work done by user-applied forces and by prescribed joint motion, J
  ///@{
  double dissipated_joint, dissipated_actuator, dissipated_ground; ///< J, each >= 0
  ///@}
  double work_in;    ///< work_motor + work_applied, J
  double dissipated; ///< sum of dissipated_*, J
  double residual;   ///< total - total0 - work_in + dissipated, J
} sprEnergy;

/// One run's mutable state and the results of its last evaluation (spr_data_new; free with
/// spr_data_free). Arrays are sized by the model's counts, as noted in parentheses.
struct sprData {
  double time; ///< s
  double* q;   ///< coordinates (nq)
  double* qd;  ///< velocities (nv)
  double* qdd; ///< accelerations from the last evaluation (nv)
  double* x;   ///< actuator internal coordinates (nx)
  double* xd;  ///< their velocities (nx)
  double* xdd; ///< their accelerations (nx)
  double* s;   ///< actuator first-order states (ns)
  double* sd;  ///< their derivatives (ns)

  // inputs, held constant over a step; zero after creation and reset
  double* qfrc_applied; ///< generalized force (nv)
  double* xfrc_applied; ///< force (N) and torque (N m) about the body origin, world frame (nbody x 6)

  // computed
  double* qfrc_passive;       ///< joint springs, dampers and limits (nv)
  double* qfrc_actuator;      ///< actuator torques (nv)
  double* qfrc_prescribed;    ///< force realising prescribed joint motion, zero on free DOFs (nv)
  double prescribed_residual; ///< largest |qdd - prescribed qdd| of the last evaluation (round-off)
  double* body_xpos;          ///< body frame origin, world, m (nbody x 3)
  double* body_xrot;          ///< body frame rotation, world, row-major (nbody x 9)
  double* body_xcom;          ///< body COM, world, m (nbody x 3)
  double* body_omega;         ///< angular velocity, world, rad/s (nbody x 3)
  double* body_vcom;          ///< COM linear velocity, world, m/s (nbody x 3)
  double* con_depth;          ///< penetration, m; <= 0 when apart (ncontact)
  double* con_point;          ///< contact point on the ground, world, m (ncontact x 3)
  double* con_force;          ///< force on the body, world, N (ncontact x 3)
  double* con_fn;             ///< normal force magnitude, N (ncontact)
  int* con_mode;              ///< sprContactMode (ncontact)
  sprActuatorTelemetry* act;  ///< (nact)

  char error
      [SPR_ERROR_SIZE]; ///< message of the last failed call on this data (a step: divergence with time and joint; a query: the bad id)
  struct sprDataPriv* priv; ///< the engine's private part; do not touch
};

#endif
