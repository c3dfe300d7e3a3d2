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
#include "replay.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

static void test_replay(void** state) {
  (void)state;
  int n = replay_dir(SPRUNG_SOURCE_DIR "/tests/hostile/corpus_sweep", ".json", LLVMFuzzerTestOneInput);
  int seeds = replay_dir(SPRUNG_SOURCE_DIR "/tests/fuzz/sweep_seeds", ".json", LLVMFuzzerTestOneInput) +
              replay_dir(SPRUNG_SOURCE_DIR "/examples/sweep", ".json", LLVMFuzzerTestOneInput);
  print_message("replayed %d regression inputs and %d seeds\n", n, seeds);
  assert_true(n >= 1);
  assert_true(seeds >= 5);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_replay)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
