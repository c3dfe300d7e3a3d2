/* sprung tests — fuzz/fuzz_cli.c: libFuzzer target for the command line's option parsers. The
 * input is split into arguments at NUL and newline bytes and given to `sprung sim`, `drop` or
 * `walk` (chosen by the first byte) with a final unknown option (given twice, see below): every command parses its
 * options in order and stops at the first unknown one, so each input exercises the whole parser
 * (numbers with units, counts, bounds, output checks) and returns before anything is loaded or
 * simulated. --plugin (also as --plugin=PATH) and --allow-plugins are dropped: fuzzed text never
 * loads code. The shared parsers (cli_number, cli_count) are fed each argument directly as well. */
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "commands.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
int LLVMFuzzerInitialize(int* argc, char*** argv);

// the parsers print errors and help: silenced around each call, unless SPRUNG_FUZZ_VERBOSE is set
// (rerun a crash input with it to see the sanitizer's report)
static int g_null = -1, g_err = -1;

int LLVMFuzzerInitialize(int* argc, char*** argv) {
  (void)argc;
  (void)argv;
  if (!getenv("SPRUNG_FUZZ_VERBOSE")) {
    g_null = open("/dev/null", O_WRONLY);
    g_err = dup(2);
    if (!freopen("/dev/null", "w", stdout)) return 0;
  }
  return 0;
}

static void quiet(int on) {
  if (g_null < 0 || g_err < 0) return;
  fflush(stderr);
  dup2(on ? g_null : g_err, 2);
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1 || size > 4096) return 0;
  char* buf = malloc(size + 1);
  if (!buf) return 0;
  memcpy(buf, data + 1, size - 1);
  buf[size - 1] = 0;
  char* argv[67];
  int argc = 1;
  static const char* const cmds[3] = {"sim", "drop", "walk"};
  argv[0] = (char*)cmds[data[0] % 3];
  char* p = buf;
  char* end = buf + size - 1;
  while (p <= end && argc < 64) {
    char* q = p;
    while (q < end && *q && *q != '\n') q++;
    *q = 0;
    int drop_next = !strcmp(p, "--plugin");
    if (!drop_next && strcmp(p, "--allow-plugins") != 0 && strncmp(p, "--plugin=", 9) != 0) argv[argc++] = p;
    double v;
    long n;
    quiet(1);
    cli_number("fuzz", p, data[0] & 4 ? "m" : "", &v);
    cli_count("fuzz", p, 1, 1000, &n);
    quiet(0);
    p = q + 1;
    if (drop_next) { // skip the path too
      while (p < end && *p && *p != '\n') p++;
      p++;
    }
  }
  // twice: when the input ends with an option that takes a value, that option swallows the
  // first, and the second still stops the parser before anything runs
  argv[argc++] = (char*)"--fuzz-stop-here";
  argv[argc++] = (char*)"--fuzz-stop-here";
  argv[argc] = NULL;
  quiet(1);
  if (data[0] % 3 == 0)
    cmd_sim(argc, argv);
  else if (data[0] % 3 == 1)
    cmd_drop(argc, argv);
  else
    cmd_walk(argc, argv);
  quiet(0);
  free(buf);
  return 0;
}
