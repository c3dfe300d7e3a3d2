/* sprung tests — fuzz/fuzz_terrain.c: libFuzzer target for the terrain file and the height-field
 * CSV reader. The input is written to a private directory twice, as `t.terrain` (loaded with
 * spr_spec_load_terrain) and as `in.csv` (so `heightfield file=in.csv` fuzzes the CSV reader);
 * the directory also holds a small grid (grid.csv) and a mesh sheet (sheet.obj). A terrain that
 * loads is compiled with a small robot on it (a box, a sphere and a point contact on a floating
 * body) and takes a few steps: the fuzzer reaches the limits, ODE's colliders and the step.
 * Inputs naming a path with '/' are skipped (no file outside the directory is read). With
 * SPRUNG_FUZZ_REPLAY (tests/hostile/test_hostile_terrain.c replays the corpus) the entry point is
 * spr_fuzz_terrain_one instead of LLVMFuzzerTestOneInput. */
#define _GNU_SOURCE // mkdtemp
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sprung/sprung.h"

#ifdef SPRUNG_FUZZ_REPLAY
#define LLVMFuzzerTestOneInput spr_fuzz_terrain_one
#endif
int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

static char g_dir[64];

static void put(const char* name, const void* text, size_t n) {
  char p[128];
  snprintf(p, sizeof p, "%s/%s", g_dir, name);
  FILE* f = fopen(p, "wb");
  if (!f) abort();
  if (n && fwrite(text, 1, n, f) != n) abort();
  fclose(f);
}

static void cleanup(void) {
  static const char* const names[] = {"t.terrain", "in.csv", "grid.csv", "sheet.obj"};
  char p[128];
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
    snprintf(p, sizeof p, "%s/%s", g_dir, names[i]);
    unlink(p);
  }
  rmdir(g_dir);
}

static int init(void) {
  snprintf(g_dir, sizeof g_dir, "/tmp/sprung_fuzz_terrain_XXXXXX");
  if (!mkdtemp(g_dir)) return -1;
  static const char grid[] = "0,0,0,0\n0,0.01,0.02,0\n0,0.01,0.01,0\n0,0,0,0\n";
  static const char sheet[] = "v -1 -1 0\nv 1 -1 0\nv 1 1 0.01\nv -1 1 0\nf 1 2 3\nf 1 3 4\n";
  put("grid.csv", grid, sizeof grid - 1);
  put("sheet.obj", sheet, sizeof sheet - 1);
  atexit(cleanup);
  spr_set_log_level(SPR_LOG_ERROR); // the inputs' warnings are expected
  return 0;
}

static sprSpec* robot(void) {
  sprSpec* s = spr_spec_new();
  sprBodyDef b = spr_body_def_default();
  b.name = "body";
  b.mass = 1;
  b.inertia[0] = b.inertia[1] = b.inertia[2] = 1e-2;
  const int id = spr_spec_add_body(s, &b);
  sprRootDef r = spr_root_def_default();
  r.type = SPR_ROOT_FLOATING;
  r.pos[2] = 0.1;
  spr_spec_set_root(s, &r);
  sprGeomDef g = spr_geom_def_default();
  g.body = id;
  g.shape = SPR_SHAPE_BOX;
  g.size[0] = 0.1, g.size[1] = 0.05, g.size[2] = 0.02;
  spr_spec_add_geom(s, &g);
  g.shape = SPR_SHAPE_SPHERE;
  g.pos[0] = 0.1;
  g.size[0] = 0.03;
  spr_spec_add_geom(s, &g);
  sprContactDef c = spr_contact_def_default();
  c.body = id;
  c.pos[0] = -0.1;
  spr_spec_add_contact(s, &c);
  sprOptions o = spr_spec_options(s);
  o.timestep = 1e-3;
  spr_spec_set_options(s, &o);
  return s;
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static int ready = 0;
  if (!ready) {
    if (init()) return 0;
    ready = 1;
  }
  if (memchr(data, '/', size)) return 0;
  put("t.terrain", data, size);
  put("in.csv", data, size);
  char path[128], err[SPR_ERROR_SIZE];
  snprintf(path, sizeof path, "%s/t.terrain", g_dir);
  sprSpec* s = robot();
  if (spr_spec_load_terrain(s, path) != SPR_OK) {
    if (!spr_spec_error(s)[0]) abort(); // a failure always says why
    spr_spec_free(s);
    return 0;
  }
  sprModel* m = spr_compile(s, err, sizeof err);
  spr_spec_free(s);
  if (!m) return 0;
  sprData* d = spr_data_new(m, err, sizeof err);
  for (int k = 0; d && k < 10; k++)
    if (spr_step(m, d) != SPR_OK) break;
  spr_data_free(d);
  spr_model_free(m);
  return 0;
}
