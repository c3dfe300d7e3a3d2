/* labels: unit;hostile */
/* sprung tests — hostile/test_corpus.c: replays the fuzzers' regression inputs
 * (the .urdf files in tests/hostile/corpus/, inputs that once crashed or hung a fuzz target) and the seed
 * corpus (examples/urdf/) through the URDF fuzz target's code: none may crash, leak or trip a
 * sanitizer (this suite runs under ASan/UBSan in scripts/test). */
#include <dirent.h>
#include <stdlib.h>
#include <string.h>

#include "fixtures.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

static int replay_dir(const char* dir) {
  DIR* d = opendir(dir);
  if (!d) fail_msg("cannot open %s", dir);
  int n = 0;
  for (struct dirent* e; (e = readdir(d));) {
    size_t len = strlen(e->d_name);
    if (len < 5 || strcmp(e->d_name + len - 5, ".urdf") != 0) continue;
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    FILE* f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    long sz = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char* buf = malloc((size_t)sz + 1);
    assert_int_equal(fread(buf, 1, (size_t)sz, f), (size_t)sz);
    fclose(f);
    LLVMFuzzerTestOneInput(buf, (size_t)sz);
    free(buf);
    n++;
  }
  closedir(d);
  return n;
}

static void test_replay(void** state) {
  (void)state;
  spr_set_log_level(SPR_LOG_ERROR); // the inputs' warnings are expected
  int n = replay_dir(SPRUNG_SOURCE_DIR "/tests/hostile/corpus");
  int seeds = replay_dir(SPRUNG_SOURCE_DIR "/examples/urdf");
  print_message("replayed %d regression inputs and %d seeds\n", n, seeds);
  assert_true(n >= 1);
  assert_true(seeds >= 1);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_replay)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
