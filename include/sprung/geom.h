/** @file
 * sprung — geom.h: contact geometry of any shape and terrain, found by ODE's collision library.
 *
 * ODE (its dCollide functions, a hash-space broadphase, its trimesh and height-field colliders)
 * only FINDS contacts: points, normals and penetration depths. sprung's own laws (contact.h)
 * turn each contact into forces, exactly as for the point/sphere elements: a normal force
 * clamped at zero and friction with the geom's law. ODE's dynamics is never used.
 *
 * Two kinds of geometry:
 *   link geoms  a sphere, box, capsule, cylinder or triangle mesh fixed on a body, with its own
 *               contact parameters (spr_spec_add_geom, or from URDF `<collision>` elements with
 *               spr_spec_use_collision / <sprung:contact link=... geometry="collision"/>);
 *   terrain     static shapes in the world: planes and slopes, boxes (steps), height fields,
 *               triangle meshes, and the primitive shapes (spr_spec_add_terrain,
 *               spr_spec_load_terrain, <sprung:ground type=...>).
 * A model with terrain or link geoms is a "geometry model": then the model's ground plane
 * (spr_spec_set_ground) is one terrain element (unless spr_spec_set_ground_plane(s, 0)), and the
 * point and sphere contact elements (contact.h) collide with the whole terrain too: a sphere as
 * an ODE sphere, a point as a short ray cast down from `point_reach` above it (the hit's depth is
 * measured along the surface normal). A model with neither keeps the fast special case: point
 * and sphere elements against the one plane, evaluated in closed form; both paths use the same
 * force laws and give identical results for a sphere on a plane. Without the ground plane
 * (spr_spec_set_ground_plane(s, 0), `none`) and without terrain there is no ground at all: the
 * elements take the geometry path and touch nothing.
 *
 * A mesh that is flat pushes like the plane: for a sphere, box, capsule or cylinder on terrain
 * meshes, the contacts that coplanar triangles report (each its own piece of the touch, with
 * extra points along shared edges and vertices) are replaced by the geom's contacts with their
 * plane, over the flat patch, plus ODE's own where the patch ends (its border, a crease); rule in
 * contact/collision.c. Then one touch that several triangles report (a sphere on a crease) is
 * one contact: of contacts of one pair closer than match_distance / 2 with normals within
 * 2.6 deg, the deepest is kept.
 *
 * Stick-slip anchors persist across steps: each step's contacts are matched to the last step's
 * by (geom, terrain element or other body's geom) pair and by position: the nearest previous
 * contact of the same pair within `match_distance` (world frame) inherits its mode and anchor,
 * each previous contact at most once; an unmatched contact is new. See docs/guide/contact-and-terrain.md.
 *
 * Contacts are kept in a buffer sized at compile time (`capacity`); a step that finds more
 * contacts fails with an error saying how many did not fit (never silently). A link mesh with
 * more vertices than the buffer holds is refused at compile time.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_GEOM_H
#define SPRUNG_GEOM_H

#include "contact.h"
#include "model.h"

/// Shape of a link geom or a terrain element.
typedef enum sprShape {
  SPR_SHAPE_SPHERE = 0,      ///< size[0] = radius
  SPR_SHAPE_BOX = 1,         ///< size = full side lengths x, y, z
  SPR_SHAPE_CAPSULE = 2,     ///< size[0] = radius, size[1] = length of the cylinder part, along local z
  SPR_SHAPE_CYLINDER = 3,    ///< size[0] = radius, size[1] = length, along local z
  SPR_SHAPE_MESH = 4,        ///< triangle mesh: file (through the mesh loader) or vert/tri arrays
  SPR_SHAPE_PLANE = 5,       ///< terrain only: {p : normal . p = height}
  SPR_SHAPE_HEIGHTFIELD = 6, ///< terrain only: a grid of heights (file = CSV, or hf_height)
} sprShape;

/// A link geom or a terrain element. Fill with spr_geom_def_default().
typedef struct sprGeomDef {
  const char* name; ///< optional; copied (default "`<body>`:g`<i>`" or "terrain`<i>`")
  int body;         ///< link geoms: body id; ignored for terrain
  sprShape shape;   ///< default SPR_SHAPE_SPHERE
  double pos[3];    ///< position in the body frame (link geom) or the world (terrain), m
  double rpy[3];    ///< orientation, roll-pitch-yaw (URDF convention), rad
  double size[3];   ///< see sprShape; every used entry > 0, m
  double normal[3]; ///< plane: unit normal out of the ground (normalised); default +z
  double height;    ///< plane: offset along the normal, m
  const char* file; ///< mesh file (loaded with spr_mesh_load) or height-field CSV; copied
  double scale[3];  ///< mesh: scale per axis (default 1 1 1)
  ///@{
  int nvert, ntri; ///< mesh given as arrays (when file is NULL): vertex and triangle counts
  ///@}
  const double* vert; ///< (nvert x 3) vertices in the geom frame, m; copied
  const int* tri;     ///< (ntri x 3) vertex indices, counter-clockwise seen from outside; copied
  ///@{
  int hf_nx, hf_ny; ///< height field given as an array: columns (along x) and rows (along y), >= 2
  ///@}
  const double* hf_height; ///< (hf_ny x hf_nx) heights, row i at y = -(ny-1) dy/2 + i dy; copied; m
  ///@{
  double hf_dx, hf_dy; ///< height-field grid spacing, m (the grid is centred on pos; heights add to pos z)
  ///@}
  sprContactParams params; ///< link geoms: force laws (terrain: unused)
} sprGeomDef;

/// Run-time settings of the geometry module.
typedef struct sprGeomOptions {
  int capacity; ///< contact buffer, contacts per data (default 0: 64 + 16 per geom/element, a mesh its vertex count)
  double match_distance; ///< stick-slip matching radius, m (default 0.01)
  double point_reach;    ///< point elements: the ray starts this far above the point, m (default 0.05)
} sprGeomOptions;

/// One contact of the last evaluation (spr_geom_contact).
typedef struct sprGeomContact {
  ///@{
  int body, body2; ///< the body pushed (+force) and, for self-collision, the other body (else -1)
  ///@}
  int geom;         ///< link geom id, or -1 - e for point/sphere element e
  int other;        ///< terrain element id, or the other body's link geom for self-collision
  int self;         ///< 1 for a self-collision contact
  double pos[3];    ///< contact point (where the force acts), world, m
  double normal[3]; ///< unit normal, pointing towards the body pushed, world
  double depth;     ///< penetration, m (> 0)
  double fn;        ///< normal force, N (>= 0)
  double force[3];  ///< total force on `body`, world, N
  int mode;         ///< sprContactMode
} sprGeomContact;

/// Defaults: a sphere on body SPR_NONE (set it), sizes 0 (set them), normal +z, scale 1 1 1,
/// spr_contact_params_default().
SPR_API sprGeomDef spr_geom_def_default(void);
/// Defaults: capacity 0 (64 + 16 per geom or element, a mesh its vertex count), match_distance 0.01 m, point_reach 0.05 m.
SPR_API sprGeomOptions spr_geom_options_default(void);

/// Add a geom on a link. Returns its id or SPR_NONE (spr_spec_error() names the field).
SPR_API int spr_spec_add_geom(sprSpec* s, const sprGeomDef* def);
/// Number of link geoms in the spec.
SPR_API int spr_spec_geom_count(const sprSpec* s);
/// Modifiable link geom (NULL if out of range; change params only); valid until the next add.
SPR_API sprGeomDef* spr_spec_geom(sprSpec* s, int geom);
/// Add a terrain element (plane, box, height field, mesh, sphere, capsule, cylinder). Returns its
/// id or SPR_NONE. Heights and meshes are read and checked here (NaN, holes, non-manifold).
SPR_API int spr_spec_add_terrain(sprSpec* s, const sprGeomDef* def);
/// Number of terrain elements in the spec.
SPR_API int spr_spec_terrain_count(const sprSpec* s);
/// Include the ground plane (spr_spec_set_ground) in a geometry model's terrain: 1 (default) or 0.
SPR_API sprStatus spr_spec_set_ground_plane(sprSpec* s, int on);
/// Read a terrain file (format in docs/guide/contact-and-terrain.md: one element per line, `TYPE key=value ...`).
/// Errors name the file and line (spr_spec_error() gives them).
SPR_API sprStatus spr_spec_load_terrain(sprSpec* s, const char* path);
/// Parse one terrain element from key/value text (the keys of the terrain file and of
/// <sprung:ground>: type, name, xyz, rpy, size, radius, length, normal, height, slope, file, scale,
/// dx, dy). Vectors are numbers separated by commas or spaces; lengths and angles may carry units.
/// name and file are not copied (spr_spec_add_terrain copies them). Used by the URDF loader and
/// the terrain file.
SPR_API sprStatus spr_terrain_def_set(sprGeomDef* g, const char* key, const char* value, char* err, size_t errsz);

/// Remember a URDF `<collision>` shape of a body (the URDF loader calls this); it becomes a link geom
/// only through spr_spec_use_collision. def->params is ignored.
SPR_API sprStatus spr_spec_add_collision_shape(sprSpec* s, const sprGeomDef* def);
/// Turn the stored `<collision>` shapes of body (SPR_NONE = all bodies) into link geoms with the
/// given parameters. Returns the number of geoms made, or -1 (spr_spec_error() says why).
SPR_API int spr_spec_use_collision(sprSpec* s, int body, const sprContactParams* params);
/// Let the geoms of two bodies collide with each other (self-collision is off by default).
SPR_API sprStatus spr_spec_self_collision(sprSpec* s, int body_a, int body_b);
/// Set the geometry module's options (sprGeomOptions).
SPR_API sprStatus spr_spec_set_geom_options(sprSpec* s, const sprGeomOptions* o);
/// The geometry options currently in the spec.
SPR_API sprGeomOptions spr_spec_geom_options(const sprSpec* s);

/// Whether the model uses the geometry module (0: the fast point/sphere-on-plane path).
SPR_API int spr_model_has_geometry(const sprModel* m);
/// Number of link geoms in a compiled model.
SPR_API int spr_model_geom_count(const sprModel* m);
/// Number of terrain elements in a compiled model (0 for a model without geometry).
SPR_API int spr_model_terrain_count(const sprModel* m);
/// Contacts of the last evaluation (0 for the fast path: read sprData's con_* arrays).
SPR_API int spr_geom_contact_count(const sprModel* m, const sprData* d);
/// Contact i of the last evaluation (0 <= i < spr_geom_contact_count); SPR_ERR_INVALID if out of range.
SPR_API sprStatus spr_geom_contact(const sprModel* m, const sprData* d, int i, sprGeomContact* out);

#endif
