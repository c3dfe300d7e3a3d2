/** @file
 * sprung — mesh.h: triangle meshes read with assimp (STL, OBJ, DAE, glTF, ... whatever the
 * installed assimp imports), and the exact mass properties of a closed mesh.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_MESH_H
#define SPRUNG_MESH_H

#include "spec.h"

/// A triangle set. Owned by whoever filled it (spr_mesh_load: free with spr_mesh_free).
typedef struct sprMesh {
  ///@{
  int nvert, ntri; ///< vertex and triangle counts
  ///@}
  double* vert; ///< 3*nvert, m, in the frame the caller asked for (scale applied)
  int* tri;     ///< 3*ntri vertex indices, counter-clockwise seen from outside
} sprMesh;

/// Read every mesh of a file into one triangle set: assimp triangulates polygons and joins
/// identical vertices; node transforms are applied, then scale (per axis; NULL = 1 1 1).
/// Lines and points in the file are dropped. On failure out is zeroed and err says why
/// (SPR_ERR_IO: missing or unreadable file; SPR_ERR_INVALID: no triangles, or refused as
/// spr_mesh_load_opt says, with the mesh's own folder as the only root).
SPR_API sprStatus spr_mesh_load(const char* path, const double scale[3], sprMesh* out, char* err, size_t errsz);
/// Deepest nesting a mesh file may have: XML elements (COLLADA), JSON arrays/objects and the node
/// tree (glTF, COLLADA `<node>` and `<instance_node>`), counted from the top; deeper files are refused
/// before assimp reads them (its parsers recurse once per level).
#define SPR_MESH_MAX_DEPTH 256
/// Most nodes a mesh's node tree may expand to (COLLADA `<instance_node>` and glTF children may name
/// one node many times, so a small file can stand for exponentially many).
#define SPR_MESH_MAX_NODES 100000

/// Options of spr_mesh_load_opt. Fill with spr_mesh_options_default().
typedef struct sprMeshOptions {
  /// Folders the files a mesh names (a glTF's .bin, an OBJ's .mtl, a COLLADA image) may lie in,
  /// symbolic links resolved; the mesh's own folder always may. NULL/0 = that folder only.
  const char* const* roots;
  int nroots; ///< entries of roots
  /// When not NULL, every file the mesh reads (itself and its sub-resources) is recorded with
  /// spr_spec_add_file (spr_spec_file lists them).
  sprSpec* spec;
} sprMeshOptions;

/// Defaults: no extra roots, no spec.
SPR_API sprMeshOptions spr_mesh_options_default(void);

/// spr_mesh_load with options. Besides spr_mesh_load's checks, refused with SPR_ERR_INVALID and a
/// message naming the file: anything but a regular file (a FIFO, a device, a folder) as the mesh
/// or one of its sub-resources; a sub-resource outside the mesh's folder and opt->roots; nesting
/// deeper than SPR_MESH_MAX_DEPTH or a node tree of more than SPR_MESH_MAX_NODES nodes (or a
/// cycle); a count a header states (PLY elements, binary STL triangles, OFF vertices and faces,
/// COLLADA count/offset/vcount, glTF accessor counts and buffer lengths) that the file's length
/// cannot hold or that would need more than a quarter of physical memory.
SPR_API sprStatus spr_mesh_load_opt(const char* path, const double scale[3], const sprMeshOptions* opt, sprMesh* out,
                                    char* err, size_t errsz);
/// Free a mesh's arrays and zero it. NULL and a zeroed mesh are allowed.
SPR_API void spr_mesh_free(sprMesh* mesh);
/// Exact polyhedral mass properties of a closed mesh of uniform density (kg/m^3): mass kg,
/// com m, inertia about the com kg m^2 (row-major 3x3); error if not closed/oriented
/// (every edge must be used exactly twice, once in each direction) or if the enclosed volume
/// is not positive (the triangles face inwards).
SPR_API sprStatus spr_mesh_mass_properties(const sprMesh* mesh, double density, double* mass, double com[3],
                                           double inertia[9], char* err, size_t errsz);

// ---------------------------------------------------------------- meshes of a model

/// What a mesh is for: drawing (URDF `<visual>`) or contact geometry (`<collision>`).
typedef enum sprMeshKind { SPR_MESH_VISUAL = 0, SPR_MESH_COLLISION = 1 } sprMeshKind;

/// Attach a copy of mesh to a body: vertices placed in the body frame by (pos m, rpy rad; either
/// NULL = zero); rgba (NULL = opaque grey 0.7) is the colour for drawing. Returns its index
/// among the spec's meshes, or SPR_NONE (see spr_spec_error()). The dynamics never use it.
SPR_API int spr_spec_add_mesh(sprSpec* s, int body, sprMeshKind kind, const sprMesh* mesh, const double pos[3],
                              const double rpy[3], const double rgba[4]);

/// Meshes of a compiled model, visual and collision listed apart, each in the frame of its body
/// (model body ids; vertices in m, scale and the URDF `<origin>` applied, triangles
/// counter-clockwise seen from outside as the file gives them). To draw visual i at a state:
/// x_world = body_xpos[body] + body_xrot[body] * vert.
SPR_API int spr_model_visual_count(const sprModel* m);
/// Visual i: body id, the triangles (borrowed from the model: valid while it lives, never freed
/// or changed by the caller) and rgba in [0, 1]. Any output may be NULL. SPR_ERR_INVALID if out of range.
SPR_API sprStatus spr_model_visual(const sprModel* m, int i, int* body, sprMesh* mesh, double rgba[4]);
/// Number of collision meshes in a compiled model.
SPR_API int spr_model_collision_count(const sprModel* m);
/// Collision mesh i, as spr_model_visual.
SPR_API sprStatus spr_model_collision(const sprModel* m, int i, int* body, sprMesh* mesh);

#endif
