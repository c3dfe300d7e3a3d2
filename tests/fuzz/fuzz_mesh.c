/* sprung tests — fuzz/fuzz_mesh.c: libFuzzer target for the mesh loader (assimp behind sprung's
 * pre-scans and confined file access). The first byte picks the format (its extension: stl, obj,
 * ply, off, dae, gltf), the rest is written to a file in a private temporary folder and loaded
 * with spr_mesh_load; a mesh that loads also gets its mass properties. Without libFuzzer
 * (SPRUNG_FUZZ_REPLAY) this file only provides LLVMFuzzerTestOneInput, for
 * tests/hostile/test_hostile_mesh.c to replay the regression inputs (tests/hostile/corpus_mesh/). */
#define _GNU_SOURCE // mkdtemp
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sprung/sprung.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

static const char* const kExt[] = {"stl", "obj", "ply", "off", "dae", "gltf"};

static char dir[64];
static void remove_dir(void) { rmdir(dir); } // empty by then: each input is unlinked

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (!dir[0]) {
    snprintf(dir, sizeof dir, "/tmp/sprung-fuzz-mesh-XXXXXX");
    if (!mkdtemp(dir)) {
      dir[0] = 0;
      return 0;
    }
    atexit(remove_dir);
  }
  if (size < 1) return 0;
  char path[128];
  snprintf(path, sizeof path, "%s/in.%s", dir, kExt[data[0] % 6]);
  FILE* f = fopen(path, "wb");
  if (!f) return 0;
  size_t ok = fwrite(data + 1, 1, size - 1, f) == size - 1;
  if (fclose(f) != 0 || !ok) {
    unlink(path);
    return 0;
  }
  spr_set_log_level(SPR_LOG_ERROR);
  char err[SPR_ERROR_SIZE];
  sprMesh m;
  if (spr_mesh_load(path, NULL, &m, err, sizeof err) == SPR_OK) {
    double mass, com[3], I[9];
    spr_mesh_mass_properties(&m, 1000, &mass, com, I, err, sizeof err);
    spr_mesh_free(&m);
  }
  unlink(path);
  return 0;
}
