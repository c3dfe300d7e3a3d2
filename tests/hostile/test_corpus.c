/* labels: unit;hostile */
/* sprung tests — hostile/test_corpus.c: replays the fuzzers' regression inputs
 * (the .urdf files in tests/hostile/corpus/, inputs that once crashed or hung a fuzz target) and the seed
 * corpus (examples/urdf/) through the URDF fuzz target's code: none may crash, leak or trip a
 * sanitizer (this suite runs under ASan/UBSan in scripts/test). */
#include <dirent.h>
#include <stdlib.h>
#include <string.h>

#include "fixtures.h"
#include "replay.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

static void test_replay(void** state) {
  (void)state;
  spr_set_log_level(SPR_LOG_ERROR); // the inputs' warnings are expected
  int n = replay_dir(SPRUNG_SOURCE_DIR "/tests/hostile/corpus", ".urdf", LLVMFuzzerTestOneInput);
  int seeds = replay_dir(SPRUNG_SOURCE_DIR "/examples/urdf", ".urdf", LLVMFuzzerTestOneInput);
  print_message("replayed %d regression inputs and %d seeds\n", n, seeds);
  assert_true(n >= 1);
  assert_true(seeds >= 1);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_replay)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
