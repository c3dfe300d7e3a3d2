/* sprung — engine/io/mesh_scan.h: cheap checks of a mesh file's bytes before assimp reads it
 * (nesting depth, node-tree size, the counts its header states). Private to engine/io/mesh.c.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_MESH_SCAN_H
#define SPRUNG_MESH_SCAN_H

#include <stddef.h>
#include <stdint.h>

typedef struct sprMeshScan {
  const char* path;         // the mesh, for messages and to resolve a glTF's relative URIs
  const unsigned char* buf; // its bytes
  size_t len;
  uint64_t budget; // bytes assimp may use for the counts stated (a quarter of physical memory)
  // size in bytes of a file a glTF names (URI already joined to the mesh's folder), through the
  // loader's confinement; -1 and a message in err if refused, -2 if it does not exist
  long long (*res_size)(void* user, const char* path, char* err, size_t errsz);
  void* user;
} sprMeshScan;

// 0 if the file may go to assimp; -1 with a message naming the file, the element and the count
int spr__mesh_scan(const sprMeshScan* in, char* err, size_t errsz);

#endif
