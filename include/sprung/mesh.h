/* sprung — mesh.h: triangle meshes read with assimp (STL, OBJ, DAE, glTF, ... whatever the
 * installed assimp imports), and the exact mass properties of a closed mesh.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_MESH_H
#define SPRUNG_MESH_H

#include "base.h"

/// A triangle set. Owned by whoever filled it (spr_mesh_load: free with spr_mesh_free).
typedef struct sprMesh {
  int nvert, ntri;
  double* vert;   ///< 3*nvert, m, in the frame the caller asked for (scale applied)
  int* tri;       ///< 3*ntri vertex indices, counter-clockwise seen from outside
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

#endif
