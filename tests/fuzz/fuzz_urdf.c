/* sprung tests — fuzz/fuzz_urdf.c: libFuzzer target for the URDF parser, from memory. A model
 * that loads is compiled, and a model that compiles takes a few steps: the fuzzer reaches the
 * checks of spr_compile and the step as well as the parser's. Without libFuzzer (SPRUNG_FUZZ_REPLAY)
 * this file only provides LLVMFuzzerTestOneInput, for tests/hostile/test_corpus.c to replay the
 * regression inputs. Plugins are never allowed (no code is loaded from fuzzed text). */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "sprung/sprung.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  char err[SPR_ERROR_SIZE];
  spr_set_log_level(SPR_LOG_ERROR); // the inputs' warnings (unknown elements) are expected
  sprSpec* s = spr_urdf_parse((const char*)data, size, "fuzz.urdf", err, sizeof err);
  if (!s) return 0;
  sprModel* m = spr_compile(s, err, sizeof err);
  spr_spec_free(s);
  if (!m) return 0;
  if (m->nbody <= 64) {
    sprData* d = spr_data_new(m, err, sizeof err);
    for (int k = 0; d && k < 20; k++)
      if (spr_step(m, d) != SPR_OK) break;
    spr_data_free(d);
  }
  spr_model_free(m);
  return 0;
}
