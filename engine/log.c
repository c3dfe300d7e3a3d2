/* sprung — engine/log.c: status names, the log hook, error buffers and the model arena. */
#include <stdlib.h>
#include <string.h>

#include "internal.h"

static sprLogFn g_log_fn = NULL;
static void* g_log_user = NULL;
static sprLogLevel g_log_level = SPR_LOG_WARNING;

int spr_version(void) { return SPRUNG_VERSION; }
const char* spr_version_string(void) { return SPRUNG_VERSION_STRING; }

const char* spr_status_string(sprStatus status) {
  switch (status) {
    case SPR_OK: return "ok";
    case SPR_ERR_INVALID: return "invalid input";
    case SPR_ERR_NOMEM: return "out of memory";
    case SPR_ERR_PLUGIN: return "plugin error";
    case SPR_ERR_BACKEND: return "backend error";
    case SPR_ERR_DIVERGED: return "diverged";
    case SPR_ERR_IO: return "i/o error";
  }
  return "unknown status";
}

void spr_set_log(sprLogFn fn, void* user) {
  g_log_fn = fn;
  g_log_user = user;
}

void spr_set_log_level(sprLogLevel level) { g_log_level = level; }

void spr__log(sprLogLevel level, const char* fmt, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  if (g_log_fn) {
    g_log_fn(level, buf, g_log_user);
  } else if (level >= g_log_level) {
    fprintf(stderr, "sprung: %s: %s\n",
            level == SPR_LOG_ERROR     ? "error"
            : level == SPR_LOG_WARNING ? "warning"
                                       : "info",
            buf);
  }
}

void spr__err(char* err, size_t errsz, const char* fmt, ...) {
  if (!err || errsz == 0) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, errsz, fmt, ap);
  va_end(ap);
}

sprStatus spr__fail(char* err, size_t errsz, sprStatus status, const char* fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  if (err && errsz)
    snprintf(err, errsz, "%s", buf);
  else
    spr__log(SPR_LOG_ERROR, "%s", buf);
  return status;
}

char* spr__strdup(const char* s) {
  if (!s) return NULL;
  size_t n = strlen(s) + 1;
  char* c = malloc(n);
  if (c) memcpy(c, s, n);
  return c;
}

void* spr__arena_alloc(sprArena* a, size_t bytes) {
  if (a->n == a->cap) {
    int cap = a->cap ? 2 * a->cap : 32;
    void** nb = realloc(a->blocks, (size_t)cap * sizeof(void*));
    if (!nb) return NULL;
    a->blocks = nb;
    a->cap = cap;
  }
  void* p = calloc(1, bytes ? bytes : 1);
  if (!p) return NULL;
  a->blocks[a->n++] = p;
  return p;
}

void spr__arena_free(sprArena* a) {
  for (int i = 0; i < a->n; i++) free(a->blocks[i]);
  free(a->blocks);
  a->blocks = NULL;
  a->n = a->cap = 0;
}
