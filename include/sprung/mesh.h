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
/// (SPR_ERR_IO: missing or unreadable file; SPR_ERR_INVALID: no triangles).
SPR_API sprStatus spr_mesh_load(const char* path, const double scale[3], sprMesh* out, char* err, size_t errsz);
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
