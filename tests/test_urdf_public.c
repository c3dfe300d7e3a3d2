/* labels: unit;regression */
/* The public URDF corpus (tests/data/urdf-public, MANIFEST.tsv): every file recorded, every
 * checked-in copy loads or is refused with a message that says what to change. The counts are
 * regression values measured on this corpus; the comparison with MuJoCo's URDF import (load
 * counts and dynamics) is bench/urdf_public.c, ctest urdf_public_mujoco. */
#include <dirent.h>
#include <stdlib.h>

#include "fixtures.h"

#define CORPUS SPRUNG_SOURCE_DIR "/tests/data/urdf-public"

static void quiet(sprLogLevel level, const char* msg, void* user) { (void)level, (void)msg, (void)user; }

typedef struct {
  char name[128];
  int checked_in;
} Entry;

static int read_manifest(Entry* e, int cap) {
  FILE* f = fopen(CORPUS "/MANIFEST.tsv", "r");
  assert_non_null(f);
  char line[2048];
  int n = 0;
  while (fgets(line, sizeof line, f) && n < cap) {
    if (line[0] == '#') continue;
    char* col[6] = {0};
    int k = 0;
    for (char* p = strtok(line, "\t\n"); p && k < 6; p = strtok(NULL, "\t\n")) col[k++] = p;
    assert_int_equal(k, 6); // file, repo, path, commit, licence, checked_in
    assert_int_equal(strlen(col[3]), 40);
    snprintf(e[n].name, sizeof e[n].name, "%s", col[0]);
    e[n].checked_in = strcmp(col[5], "yes") == 0;
    n++;
  }
  fclose(f);
  return n;
}

static int load(const char* name, int strict, char* err, size_t errsz) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", CORPUS, name);
  sprUrdfOptions o = spr_urdf_options_default();
  o.strict = strict;
  sprSpec* s = spr_urdf_load_opt(path, &o, err, errsz);
  if (!s) return 0;
  sprModel* m = spr_compile(s, err, errsz);
  spr_spec_free(s);
  if (!m) return 0;
  sprData* d = fx_data(m);
  for (int k = 0; k < 10; k++) assert_int_equal(spr_step(m, d), SPR_OK);
  spr_data_free(d);
  spr_model_free(m);
  return 1;
}

static void test_corpus(void** state) {
  (void)state;
  static Entry e[256];
  int n = read_manifest(e, 256), nin = 0, ok = 0, ok_fixed = 0;
  assert_true(n >= 60); // files collected, each with at least one moving joint
  spr_set_log(quiet, NULL);
  for (int i = 0; i < n; i++) {
    char path[1024];
    snprintf(path, sizeof path, "%s/%.127s", CORPUS, e[i].name);
    FILE* f = fopen(path, "r");
    assert_int_equal(f != NULL, e[i].checked_in); // checked in exactly where the manifest says
    if (f) fclose(f);
    if (!e[i].checked_in) continue;
    nin++;
    char err[SPR_ERROR_SIZE] = "";
    if (load(e[i].name, 1, err, sizeof err)) {
      ok++;
    } else {
      // every refusal under strict here is an invalid inertia, and the message names the repair
      assert_contains(err, "refused under strict");
      assert_contains(err, "fix_inertia=\"true\"");
    }
    // by default the repair rules mend them (each with a warning)
    if (load(e[i].name, 0, err, sizeof err))
      ok_fixed++;
    else
      fail_msg("%s with the default repairs: %s", e[i].name, err);
  }
  spr_set_log(NULL, NULL);
  // regression: measured on this corpus (MuJoCo 2.2.2 loads 24 of these 34)
  assert_int_equal(nin, 34);
  assert_int_equal(ok, 27);       // under strict
  assert_int_equal(ok_fixed, 34); // as published, repaired by default
  // no stray files: every .urdf in the folder is in the manifest
  DIR* dp = opendir(CORPUS);
  assert_non_null(dp);
  struct dirent* de;
  int nfiles = 0;
  while ((de = readdir(dp))) {
    size_t l = strlen(de->d_name);
    if (l > 5 && strcmp(de->d_name + l - 5, ".urdf") == 0) nfiles++;
  }
  closedir(dp);
  assert_int_equal(nfiles, nin);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_corpus)};
  return cmocka_run_group_tests_name("urdf_public", tests, NULL, NULL);
}
