/** @file
 * sprung — urdf.h: loading URDF models.
 *
 * Standard URDF: links with inertials, joints (revolute, continuous, prismatic, fixed) with
 * origin, axis, limit, dynamics and mimic. Unknown elements are ignored with a warning; known
 * elements without effect on the dynamics (`<transmission>`, `<gazebo>`, bullet's `<contact>`, ...)
 * are counted in one summary line. What the loader assumes is printed once per kind:
 *  - a link without mass (no `<inertial>`, or mass 0) is a frame: on a fixed joint it is fused
 *    into its parent (its name still works, e.g. for <sprung:contact link=>); on a moving joint
 *    it stays a massless body when something below it has mass, else the joint is frozen at 0
 *    (fixed) because it moves no inertia. A link with mass on a fixed joint whose own inertia
 *    is singular is fused too (the sum is checked).
 *  - a massless root with one fixed child (e.g. "world") is dropped: the child is the root,
 *    placed at the joint's origin; a "floating" joint from it makes the root floating. A root
 *    welded to the world needs no valid inertia (it cannot move).
 *  - <mimic joint= multiplier= offset=> couples q = multiplier q_leader + offset exactly
 *    (spr_spec_add_coupling). spherical, planar and floating (not from the root) joints are refused.
 *  - an inertia that is not positive definite or violates the triangle inequality is refused,
 *    unless repaired on request (fix_inertia), which prints what it changed link by link.
 * Geometry: `<visual>` and `<collision>` meshes (any format assimp reads: STL, OBJ, DAE, glTF, ...)
 * and box/cylinder/sphere primitives are kept in the model as triangle sets in the link frame
 * (mesh.h: spr_model_visual). package://NAME/path is searched in the folders of
 * sprUrdfOptions.package_path, then ROS_PACKAGE_PATH (both ':'-separated; a folder may be the
 * package itself or hold it), then the URDF's folder and its parents. A missing or unreadable
 * mesh is a warning naming the paths searched, never an error.
 * Namespaced
 * extension elements set what URDF cannot say (the prefix is "sprung"; declare it with
 * xmlns:sprung="https://sprung.dev/urdf"):
 *   <sprung:root type="fixed|slider|planar_xz|planar_xz_pitch|floating" axis="0 0 1"
 *                xyz="0 0 1" rpy="0 0 0" q0="..." qd0="..."/>
 *   <sprung:joint name="knee" stiffness="..." rest="..." damping="..." armature="..."
 *                 limit_stiffness="..." limit_damping="..." q0="..." qd0="..."/>
 *   <sprung:options dt="1e-4" integrator="euler|rk4|dopri5|bdf" backend="bullet|native" rtol="1e-6" atol="1e-8" gravity="0 0 -9.81"
 *                   fix_inertia="false" mesh_density="1000"/>
 *     (mesh_density, kg/m^3: a link without `<inertial>` takes the exact mass properties of its
 *      closed collision meshes at that density; off by default)
 *   <sprung:ground normal="0 0 1" height="0"/>
 *   <sprung:contact link="foot" xyz="..." radius="0" preset="NAME" k="..." .../>  (a registered preset)
 *   <sprung:actuator plugin="spring" joint="knee" k="87" .../>   (joint2="..." for two joints)
 *   <sprung:plugin path="my_actuator.so"/>   (loads a user plugin: refused unless allowed, below)
 * Without <sprung:root> the root link is fixed to the world. Numbers may carry a unit suffix
 * where the quantity allows it: deg, mm, cm, N/mm (converted to SI when read); a unit that does
 * not fit (damping="5cm", armature="90deg") and an attribute the element does not know are errors
 * naming the file, line and attribute. Entity declarations (<!ENTITY>) are refused, and so is a
 * file larger than 2 GiB.
 *
 * Code from model files. <sprung:plugin path=...> loads a shared object, and loading runs its
 * constructors before sprung can check anything: a model file from elsewhere could run any code.
 * spr_urdf_load and spr_urdf_parse therefore refuse it with an error; set allow_plugins in the
 * options of the _opt functions (the CLI: --allow-plugins) to load plugins named by a trusted model. A
 * relative path is taken relative to the model file.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_URDF_H
#define SPRUNG_URDF_H

#include "contact.h"
#include "spec.h"

/// Where a model's contact comes from (sprUrdfOptions.contact).
typedef enum sprUrdfContact {
  SPR_URDF_CONTACT_AUTO = 0,  ///< the file's `<sprung:contact>` declarations; a floating model that declares none
                              ///< gets SPR_URDF_CONTACT_COLLISION, with a one-line note
  SPR_URDF_CONTACT_COLLISION, ///< every link's `<collision>` shapes touch the ground and terrain (ODE), with
                              ///< spr_urdf_collision_params() (links the file gives laws keep theirs)
  SPR_URDF_CONTACT_POINTS,    ///< only the file's `<sprung:contact>` declarations
  SPR_URDF_CONTACT_NONE,      ///< no contact at all: `<sprung:contact>` is ignored, with a note
} sprUrdfContact;

/// sprUrdfOptions.root: keep the root joint the file gives (`<sprung:root>`, or welded to the world).
#define SPR_URDF_ROOT_FILE (-1)
/// sprUrdfOptions.root: the file's root joint, but floating where the file welds the robot to the
/// world (URDF's default, or `<sprung:root type="fixed">`): what a drop or a walk wants.
#define SPR_URDF_ROOT_FLOAT_WELDED (-2)

/// Loader options. Fill with spr_urdf_options_default().
///
/// Repairs: values a rule can mend are mended by default, each with a warning naming the link or
/// joint, the rule and the change: an inertia that violates the triangle inequality or is not
/// positive definite is balanced as MuJoCo's balanceinertia does (its principal moments replaced
/// by their mean; a 1 mm sphere's inertia when that mean is not positive), and a lower limit above
/// the upper is swapped. With strict set they are refused (an error naming the rule), except the
/// inertia repair when fix_inertia (or the file's `fix_inertia="true"`) asks for it. Malformed
/// syntax is always an error.
typedef struct sprUrdfOptions {
  int fix_inertia;          ///< nonzero: repair invalid inertias even under strict (as `fix_inertia="true"`)
  const char* package_path; ///< ':'-separated folders searched first for package://NAME/...; NULL = none
  int no_meshes;       ///< nonzero: keep no geometry, read no mesh file (`<visual>`, `<collision>` count as ignored)
  double mesh_density; ///< kg/m^3, > 0: as mesh_density="..." (the file's value wins); 0 = off
  int allow_plugins;   ///< nonzero: let <sprung:plugin path=...> load (and run) a shared object
  int strict;          ///< nonzero: refuse what a repair rule would mend (see above)
  int root; ///< SPR_URDF_ROOT_FILE, SPR_URDF_ROOT_FLOAT_WELDED, or an sprRootType that replaces the file's root joint
            ///< (e.g. SPR_ROOT_FLOATING for a robot the file welds to the world)
  int contact; ///< an sprUrdfContact; default SPR_URDF_CONTACT_AUTO
} sprUrdfOptions;

/// The contact laws SPR_URDF_CONTACT_COLLISION gives the links' `<collision>` shapes: Hunt-Crossley
/// (n = 1) with k = 1e4 N/m and c = 3e4 N s/m^2, stick-slip friction (mu_s 0.8, mu_k 0.6) with
/// k_t = 1e4 N/m and d_t = 2 N s/m. Change them with --contact-param or per link with
/// `<sprung:contact geometry="collision" ...>`.
SPR_API sprContactParams spr_urdf_collision_params(void);

/// Defaults: every option off (zero), root SPR_URDF_ROOT_FILE, contact SPR_URDF_CONTACT_AUTO.
SPR_API sprUrdfOptions spr_urdf_options_default(void);

/// Name of a contact mode ("auto", "collision", "points", "none"), NULL if out of range.
SPR_API const char* spr_urdf_contact_name(int contact);
/// The contact mode of a name; SPR_ERR_INVALID for an unknown name.
SPR_API sprStatus spr_urdf_contact_from_name(const char* name, int* out);

/// Parse a URDF file into a new spec. NULL on failure; err gets "file:line: `<element>`: reason".
SPR_API sprSpec* spr_urdf_load(const char* path, char* err, size_t errsz);
/// Same, from a string in memory; source names it in messages (relative mesh paths: the current folder).
SPR_API sprSpec* spr_urdf_parse(const char* xml, size_t len, const char* source, char* err, size_t errsz);
/// spr_urdf_load and spr_urdf_parse with options (NULL = the defaults).
SPR_API sprSpec* spr_urdf_load_opt(const char* path, const sprUrdfOptions* opt, char* err, size_t errsz);
/// spr_urdf_parse with options (NULL = the defaults).
SPR_API sprSpec* spr_urdf_parse_opt(const char* xml, size_t len, const char* source, const sprUrdfOptions* opt,
                                    char* err, size_t errsz);

#endif
