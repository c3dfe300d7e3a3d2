/* sprung — urdf.h: loading URDF models.
 *
 * Standard URDF: links with inertials, joints (revolute, continuous, prismatic, fixed) with
 * origin, axis, limit and dynamics. Unknown elements are ignored with a warning. Namespaced
 * extension elements set what URDF cannot say (the prefix is "sprung"; declare it with
 * xmlns:sprung="https://sprung.dev/urdf"):
 *   <sprung:root type="fixed|slider|planar_xz|planar_xz_pitch|floating" axis="0 0 1"
 *                xyz="0 0 1" rpy="0 0 0" q0="..." qd0="..."/>
 *   <sprung:joint name="knee" stiffness="..." rest="..." damping="..." armature="..."
 *                 limit_stiffness="..." limit_damping="..." q0="..." qd0="..."/>
 *   <sprung:options dt="1e-4" integrator="euler|rk4" gravity="0 0 -9.81"/>
 *   <sprung:ground normal="0 0 1" height="0"/>
 *   <sprung:contact link="foot" xyz="..." radius="0" preset="biobiped" k="..." .../>
 *   <sprung:actuator plugin="bsea" joint="knee" k="87" .../>   (joint2="..." for two joints)
 *   <sprung:plugin path="my_actuator.so"/>   (loads a user plugin: refused unless allowed, below)
 * Without <sprung:root> the root link is fixed to the world. Numbers may carry a unit suffix
 * where the quantity allows it: deg, mm, cm, N/mm (converted to SI when read); a unit that does
 * not fit (damping="5cm", armature="90deg") and an attribute the element does not know are errors
 * naming the file, line and attribute. Entity declarations (<!ENTITY>) are refused, and so is a
 * file larger than 2 GiB.
 *
 * Code from model files. <sprung:plugin path=...> loads a shared object, and loading runs its
 * constructors before sprung can check anything: a model file from elsewhere could run any code.
 * spr_urdf_load and spr_urdf_parse therefore refuse it with an error; pass SPR_URDF_ALLOW_PLUGINS
 * to the _ex functions (the CLI: --allow-plugins) to load plugins named by a trusted model. A
 * relative path is taken relative to the model file.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_URDF_H
#define SPRUNG_URDF_H

#include "spec.h"

/// Parse a URDF file into a new spec. NULL on failure; err gets "file:line: <element>: reason".
SPR_API sprSpec* spr_urdf_load(const char* path, char* err, size_t errsz);
/// Same, from a string in memory; source names it in messages.
SPR_API sprSpec* spr_urdf_parse(const char* xml, size_t len, const char* source, char* err, size_t errsz);

/// Flags of the _ex loaders.
enum {
  SPR_URDF_ALLOW_PLUGINS = 1u << 0, ///< let <sprung:plugin path=...> load (and run) a shared object
};
/// spr_urdf_load / spr_urdf_parse with flags (SPR_URDF_*). Thread-safe: several threads may load at once.
SPR_API sprSpec* spr_urdf_load_ex(const char* path, unsigned flags, char* err, size_t errsz);
SPR_API sprSpec* spr_urdf_parse_ex(const char* xml, size_t len, const char* source, unsigned flags, char* err,
                                   size_t errsz);

#endif
