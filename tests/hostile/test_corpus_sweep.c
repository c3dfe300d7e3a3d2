/* labels: unit;hostile */
/* sprung tests — hostile/test_corpus_sweep.c: replays the sweep spec fuzzer's regression inputs
 * (the .json files in tests/hostile/corpus_sweep/: inputs that once crashed a target or broke a
 * promise of the parser) and its seeds (tests/fuzz/sweep_seeds/, examples/sweep/) through the
 * fuzz target's code (tests/fuzz/fuzz_sweep_spec.c, which aborts on a broken promise): none may
 * crash, leak or trip a sanitizer (this suite runs under ASan/UBSan in the sanitizer build). */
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
    if (len < 5 || strcmp(e->d_name + len - 5, ".json") != 0) continue;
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
  int n = replay_dir(SPRUNG_SOURCE_DIR "/tests/hostile/corpus_sweep");
  int seeds = replay_dir(SPRUNG_SOURCE_DIR "/tests/fuzz/sweep_seeds") + replay_dir(SPRUNG_SOURCE_DIR "/examples/sweep");
  print_message("replayed %d regression inputs and %d seeds\n", n, seeds);
  assert_true(n >= 1);
  assert_true(seeds >= 5);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_replay)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
