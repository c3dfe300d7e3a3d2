/* sprung tests — fuzz/fuzz_sweep_spec.c: libFuzzer target for the sweep spec parser (cli/sweep.c:
 * sweep_parse_spec, then sweep_check_params against a fixed --help text): the spec's JSON to the
 * parsed sweep, its points' command lines and keys. Nothing is run and no file is read. Each
 * input is parsed without and with SWEEP_ALLOW_PLUGINS and the parse must keep its promises:
 * a refusal says why; without consent no point's command line names code; every point's key
 * reads back (JSON) as its values, and no two of the first points share a key. Without
 * libFuzzer (SPRUNG_FUZZ_REPLAY) this file only provides LLVMFuzzerTestOneInput, for
 * tests/hostile/test_corpus_sweep.c to replay the regression inputs. */
#include <cjson/cJSON.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sweep.h"

// what `sprung sim --help` says of a few options (the parameters' names are checked against it)
static const char kHelp[] =
    "usage: sprung sim MODEL [--duration S] [--dt S] [--set COORD.q=VALUE]\n"
    "  --terrain FILE   a terrain file\n  --plugin PATH.so  a plugin\n"
    "  --allow-plugins  model plugins\n  --height H\n  --rtol X\n";

#define CHECKED_POINTS 64

static void broken(const char* what, const char* detail) {
  fprintf(stderr, "fuzz_sweep_spec: %s: %s\n", what, detail);
  abort();
}

static int names_code(const char* a) {
  return !strncmp(a, "--plugin", 8) && (a[8] == 0 || a[8] == '=')             ? 1
         : !strncmp(a, "--allow-plugins", 15) && (a[15] == 0 || a[15] == '=') ? 1
                                                                              : 0;
}

static void check(const Sweep* sw, int flags) {
  static char keys[CHECKED_POINTS][SWEEP_KEY_MAX];
  char* argv[SWEEP_MAX_ARGS + 2 * SWEEP_MAX_PARAMS + 4];
  const int n = sw->npoint < CHECKED_POINTS ? sw->npoint : CHECKED_POINTS;
  if (sw->npoint < 1 || sw->nparam < 1 || sw->nmetric < 1) broken("parsed", "a sweep with nothing to run");
  for (int i = 0; i < n; i++) {
    sweep_point_argv(sw, i, "sprung", argv);
    for (int k = 2; argv[k]; k++)
      if (!(flags & SWEEP_ALLOW_PLUGINS) && names_code(argv[k])) broken("code without consent", argv[k]);
    sweep_point_key(sw, i, keys[i], SWEEP_KEY_MAX);
    cJSON* o = cJSON_Parse(keys[i]);
    if (!cJSON_IsObject(o)) broken("key is not a JSON object", keys[i]);
    for (int j = 0; j < sw->nparam; j++) {
      const cJSON* v = cJSON_GetObjectItemCaseSensitive(o, sw->param[j].name);
      if (!cJSON_IsString(v) || strcmp(v->valuestring, sw->point_values[(size_t)i * sw->nparam + j]))
        broken("key does not read back as the point's values", keys[i]);
    }
    cJSON_Delete(o);
    for (int k = 0; k < i; k++)
      if (!strcmp(keys[k], keys[i])) broken("two points share a key", keys[i]);
  }
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > (1u << 16)) return 0;
  char* text = malloc(size + 1);
  if (!text) return 0;
  memcpy(text, data, size);
  text[size] = 0;
  for (int flags = 0; flags <= SWEEP_ALLOW_PLUGINS; flags += SWEEP_ALLOW_PLUGINS) {
    static Sweep sw; // large (its fixed tables): not on the stack
    memset(&sw, 0, sizeof sw);
    sw.max_points = 20000; // a fuzzed spec may ask for a million points: keep each input fast
    char err[2048] = "";
    if (sweep_parse_spec(&sw, "fuzz.json", text, flags, err, sizeof err) == 0) {
      if (sweep_check_params(&sw, kHelp, err, sizeof err) == 0) check(&sw, flags);
    } else if (!err[0]) {
      broken("refused", "without a message");
    }
    sweep_free(&sw);
  }
  free(text);
  return 0;
}
