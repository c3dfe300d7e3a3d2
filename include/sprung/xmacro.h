/** @file
 * sprung — xmacro.h: the fields of sprModel, sprData and sprEnergy as X-macro lists, in the
 * manner of MuJoCo's mjxmacro.h. The engine allocates, frees and copies the arrays from these
 * lists (engine/compile.c, engine/data.c), and tests/test_abi.c fingerprints the layouts from
 * them, so a field added to model.h without its line here fails that test.
 *
 * Arrays: X(type, name, rows, cols) — element type, field, number of rows, entries per row.
 * rows is one of the counts of sprModel (nbody, njoint, nq, nv, ncontact, nact, nx, ns) or
 * nparam, the total number of resolved actuator parameters (the sum of act_plugin[a]->nparam).
 * A user of the lists defines these names (e.g. `const size_t nbody = m->nbody;`).
 * Scalars (everything that is not an array): X(name), in declaration order.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_XMACRO_H
#define SPRUNG_XMACRO_H

#include "model.h"

// the lists are laid out by hand, a row of fields per line
// clang-format off
/// The scalar fields of sprModel: X(name).
#define SPR_MODEL_SCALARS(X) \
  X(name) X(nbody) X(njoint) X(nq) X(nv) X(ncontact) X(nact) X(nx) X(ns) X(opt) \
  X(timestep_suggested) X(root_type) X(total_mass) X(ground) X(priv)

/// The arrays of sprModel: X(type, name, rows, cols).
#define SPR_MODEL_ARRAYS(X) \
  X(const char*, body_name, nbody, 1) \
  X(int, body_parent, nbody, 1) \
  X(double, body_mass, nbody, 1) \
  X(double, body_com, nbody, 3) \
  X(double, body_inertia, nbody, 9) \
  X(const char*, jnt_name, njoint, 1) \
  X(int, jnt_type, njoint, 1) \
  X(int, jnt_qadr, njoint, 1) \
  X(int, jnt_dadr, njoint, 1) \
  X(int, jnt_nq, njoint, 1) \
  X(int, jnt_nv, njoint, 1) \
  X(double, jnt_pos, njoint, 3) \
  X(double, jnt_rot, njoint, 9) \
  X(double, jnt_axis, njoint, 3) \
  X(int, jnt_limited, njoint, 1) \
  X(double, jnt_range, njoint, 2) \
  X(double, jnt_limit_k, njoint, 1) \
  X(double, jnt_limit_c, njoint, 1) \
  X(double, jnt_stiffness, njoint, 1) \
  X(double, jnt_rest, njoint, 1) \
  X(double, jnt_damping, njoint, 1) \
  X(double, q0, nq, 1) \
  X(double, qd0, nv, 1) \
  X(int, q_joint, nq, 1) \
  X(int, dof_joint, nv, 1) \
  X(double, dof_armature, nv, 1) \
  X(const char*, q_name, nq, 1) \
  X(const char*, dof_name, nv, 1) \
  X(const char*, con_name, ncontact, 1) \
  X(int, con_body, ncontact, 1) \
  X(double, con_pos, ncontact, 3) \
  X(double, con_radius, ncontact, 1) \
  X(sprContactParams, con_params, ncontact, 1) \
  X(const char*, act_name, nact, 1) \
  X(const sprActuatorPlugin*, act_plugin, nact, 1) \
  X(int, act_njoint, nact, 1) \
  X(int, act_joint, nact, SPR_ACT_MAXJOINT) \
  X(int, act_paramadr, nact, 1) \
  X(double, act_param, nparam, 1) \
  X(int, act_xadr, nact, 1) \
  X(int, act_sadr, nact, 1)

/// The scalar fields of sprData: X(name).
#define SPR_DATA_SCALARS(X) X(time) X(prescribed_residual) X(error) X(priv)

// every array of sprData is state or a result of the last evaluation: spr_data_copy copies all
/// The arrays of sprData: X(type, name, rows, cols).
#define SPR_DATA_ARRAYS(X) \
  X(double, q, nq, 1) \
  X(double, qd, nv, 1) \
  X(double, qdd, nv, 1) \
  X(double, x, nx, 1) \
  X(double, xd, nx, 1) \
  X(double, xdd, nx, 1) \
  X(double, s, ns, 1) \
  X(double, sd, ns, 1) \
  X(double, qfrc_applied, nv, 1) \
  X(double, xfrc_applied, nbody, 6) \
  X(double, qfrc_passive, nv, 1) \
  X(double, qfrc_actuator, nv, 1) \
  X(double, qfrc_prescribed, nv, 1) \
  X(double, body_xpos, nbody, 3) \
  X(double, body_xrot, nbody, 9) \
  X(double, body_xcom, nbody, 3) \
  X(double, body_omega, nbody, 3) \
  X(double, body_vcom, nbody, 3) \
  X(double, con_depth, ncontact, 1) \
  X(double, con_point, ncontact, 3) \
  X(double, con_force, ncontact, 3) \
  X(double, con_fn, ncontact, 1) \
  X(int, con_mode, ncontact, 1) \
  X(sprActuatorTelemetry, act, nact, 1)

// sprEnergy: all doubles, J
/// The fields of sprEnergy: X(name).
#define SPR_ENERGY_FIELDS(X) \
  X(kinetic) X(gravity) X(elastic) X(elastic_joint) X(elastic_actuator) X(elastic_ground) X(total) \
  X(total0) X(work_motor) X(work_applied) X(dissipated_joint) X(dissipated_actuator) \
  X(dissipated_ground) X(work_in) X(dissipated) X(residual)

// clang-format on

#endif
