/* sprung tests — hostile/replay.h: feed every file of a folder (those whose name ends in suffix,
 * or every file not starting with '.' when suffix is "") to a fuzz target's entry point: the
 * regression corpora and seeds replayed in every test run. Returns the number of files fed. */
#ifndef SPRUNG_TESTS_REPLAY_H
#define SPRUNG_TESTS_REPLAY_H
#include <dirent.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fixtures.h"

typedef int (*ReplayFn)(const uint8_t* data, size_t size);

static inline int replay_dir(const char* dir, const char* suffix, ReplayFn fn) {
  DIR* d = opendir(dir);
  if (!d) fail_msg("cannot open %s", dir);
  const size_t ns = strlen(suffix);
  int n = 0;
  for (struct dirent* e; (e = readdir(d));) {
    const size_t len = strlen(e->d_name);
    if (e->d_name[0] == '.' || len < ns || strcmp(e->d_name + len - ns, suffix) != 0) continue;
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    FILE* f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    const long sz = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char* buf = malloc((size_t)sz + 1);
    assert_non_null(buf);
    assert_int_equal(fread(buf, 1, (size_t)sz, f), (size_t)sz);
    fclose(f);
    fn(buf, (size_t)sz);
    free(buf);
    n++;
  }
  closedir(d);
  return n;
}
#endif
