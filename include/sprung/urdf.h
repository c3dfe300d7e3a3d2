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
 *   <sprung:options dt="1e-4" integrator="euler|rk4|dopri5|bdf" rtol="1e-6" atol="1e-8" gravity="0 0 -9.81"/>
 *   <sprung:ground normal="0 0 1" height="0"/>
 *   <sprung:contact link="foot" xyz="..." radius="0" preset="biobiped" k="..." .../>
 *   <sprung:actuator plugin="bsea" joint="knee" k="87" .../>   (joint2="..." for two joints)
 * Without <sprung:root> the root link is fixed to the world. Numbers may carry a unit suffix
 * where the quantity allows it: deg, mm, cm, N/mm (converted to SI when read).
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_URDF_H
#define SPRUNG_URDF_H

#include "spec.h"

/// Parse a URDF file into a new spec. NULL on failure; err gets "file:line: <element>: reason".
SPR_API sprSpec* spr_urdf_load(const char* path, char* err, size_t errsz);
/// Same, from a string in memory; source names it in messages.
SPR_API sprSpec* spr_urdf_parse(const char* xml, size_t len, const char* source, char* err, size_t errsz);

#endif
