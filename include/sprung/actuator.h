/** @file
 * sprung — actuator.h: adding actuator plugin instances to a spec.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_ACTUATOR_H
#define SPRUNG_ACTUATOR_H

#include "plugin.h"
#include "spec.h"

/// Add an instance of a registered plugin acting on njoint joints (ids from spr_spec_add_joint or
/// spr_spec_find_joint; 1 or 2 as the plugin declares). name may be NULL ("<plugin>:<joint>");
/// name and joints are copied. The spec and every model compiled from it refer to the registered
/// plugin (sprModel.act_plugin), which must stay registered and loaded while they live.
/// Returns the actuator id or SPR_NONE (spr_spec_error() names the plugin or joint at fault).
SPR_API int spr_spec_add_actuator(sprSpec* s, const char* plugin, const char* name, const int* joints, int njoint);
/// Set a parameter by name, in the plugin's SI unit. Unknown names and out-of-range values fail
/// with a message naming the actuator, the parameter and the allowed range.
SPR_API sprStatus spr_spec_set_actuator_param(sprSpec* s, int actuator, const char* param, double value);
/// Current value of a parameter (its default if never set; NAN if required and unset).
SPR_API double spr_spec_actuator_param(const sprSpec* s, int actuator, const char* param);
/// Give the instance a table of numbers (e.g. a reference trajectory); copied, so values may be
/// freed at once.
SPR_API sprStatus spr_spec_set_actuator_table(sprSpec* s, int actuator, const double* values, int n);
/// Give the instance a C reference function (e.g. the impedance equilibrium theta_d(t)). fn and
/// user are kept, not copied: both must outlive the spec and every model compiled from it (the
/// model passes user to fn at every evaluation of its data). NULL clears.
SPR_API sprStatus spr_spec_set_actuator_reference(sprSpec* s, int actuator, sprReferenceFn fn, void* user);
/// Remove an actuator; ids above it shift down by one.
SPR_API sprStatus spr_spec_remove_actuator(sprSpec* s, int actuator);
/// Joints an actuator acts on (up to SPR_ACT_MAXJOINT written to joints); returns their number.
SPR_API int spr_spec_actuator_joints(const sprSpec* s, int actuator, int* joints);
/// Id of the actuator named name, or SPR_NONE.
SPR_API int spr_spec_find_actuator(const sprSpec* s, const char* name);
/// The plugin an actuator instantiates, or NULL if the id is out of range.
SPR_API const sprActuatorPlugin* spr_spec_actuator_plugin(const sprSpec* s, int actuator);
/// Number of actuators in the spec.
SPR_API int spr_spec_actuator_count(const sprSpec* s);

#endif
