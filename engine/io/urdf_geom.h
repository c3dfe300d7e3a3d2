/* sprung — engine/io/urdf_geom.h: the URDF loader's geometry helpers (engine/io/urdf_geom.c). */
#ifndef SPRUNG_URDF_GEOM_H
#define SPRUNG_URDF_GEOM_H

#include <stddef.h>

#include "sprung/mesh.h"

// Resolve a URDF mesh filename (package://NAME/rest, file://abs, absolute or relative to the
// URDF's folder). 1: found, the path in out; 0: not found, searched lists every candidate tried.
int spr__urdf_resolve(const char* uri, const char* urdf_dir, const char* package_path, char* out, size_t outsz,
                      char* searched, size_t searchedsz);

// closed triangle sets of the URDF primitives, centred at the origin (cylinder along z); 0 on success
int spr__mesh_box(const double size[3], sprMesh* out);
int spr__mesh_cylinder(double radius, double length, int segments, sprMesh* out);
int spr__mesh_sphere(double radius, int rings, int segments, sprMesh* out);

#endif
