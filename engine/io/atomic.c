/* sprung — engine/io/atomic.c: atomic file writing (include/sprung/file.h). */
#include <errno.h>
#include <fcntl.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "sprung/file.h"
#include "util.h"

struct sprAtomicFile {
  FILE* f;
  char* path;
  char* tmp;
  int slot; // in the table of temporaries in flight (-1: not registered)
};

// ---- the temporaries in flight (file.h): a fixed table a signal handler can walk. A slot is
// free (0), being filled (1: a handler skips it) or live (2). Only lock-free atomics and the
// slots' own path copies are touched, so spr_temp_remove_all is async-signal-safe.
enum { SLOT_FREE, SLOT_FILLING, SLOT_LIVE };
typedef struct {
  atomic_int state;
  char path[SPR_TEMP_PATH_MAX];
} TempSlot;
_Static_assert(ATOMIC_INT_LOCK_FREE == 2, "the table is read from signal handlers: its atomics must be lock-free");
static TempSlot g_temp[SPR_TEMP_MAX];
static atomic_uint g_temp_next; // where the search for a free slot starts: slots are reused late

int spr_temp_register(const char* path) {
  if (!path || !*path) return -1;
  const size_t n = strlen(path);
  if (n >= SPR_TEMP_PATH_MAX) return -1;
  const unsigned start = atomic_fetch_add(&g_temp_next, 1u);
  for (unsigned k = 0; k < SPR_TEMP_MAX; k++) {
    const int i = (int)((start + k) % SPR_TEMP_MAX);
    int expect = SLOT_FREE;
    if (!atomic_compare_exchange_strong(&g_temp[i].state, &expect, SLOT_FILLING)) continue;
    memcpy(g_temp[i].path, path, n + 1);
    atomic_store(&g_temp[i].state, SLOT_LIVE); // the path is complete before a handler may read it
    return i;
  }
  return -1;
}

void spr_temp_unregister(int slot) {
  if (slot >= 0 && slot < SPR_TEMP_MAX) atomic_store(&g_temp[slot].state, SLOT_FREE);
}

int spr_temp_remove_all(void) {
  int n = 0;
  for (int i = 0; i < SPR_TEMP_MAX; i++)
    if (atomic_load(&g_temp[i].state) == SLOT_LIVE && unlink(g_temp[i].path) == 0) n++;
  return n;
}

int spr_temp_count(void) {
  int n = 0;
  for (int i = 0; i < SPR_TEMP_MAX; i++) n += atomic_load(&g_temp[i].state) == SLOT_LIVE;
  return n;
}

static atomic_uint g_counter; // with the pid and random bits: names unique across threads and processes

// a few random bits; the clock when the kernel has none to give (O_EXCL still keeps it safe)
static unsigned random_bits(void) {
  unsigned r = 0;
  if (getentropy(&r, sizeof r) != 0) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    r = (unsigned)ts.tv_nsec ^ (unsigned)ts.tv_sec * 2654435761u;
  }
  return r;
}

sprAtomicFile* spr_atomic_open(const char* path, char* err, size_t errsz) {
  if (!path || !*path) {
    spr__err(err, errsz, "cannot write a file without a name");
    return NULL;
  }
  sprAtomicFile* a = calloc(1, sizeof *a);
  size_t n = strlen(path) + 64;
  if (a) a->slot = -1;
  if (a) a->path = spr__strdup(path);
  if (a) a->tmp = malloc(n);
  if (!a || !a->path || !a->tmp) {
    spr__err(err, errsz, "cannot write '%s': out of memory", path);
    spr_atomic_abort(a);
    return NULL;
  }
  int fd = -1, e = EEXIST;
  for (int tries = 0; fd < 0 && e == EEXIST && tries < 100; tries++) {
    snprintf(a->tmp, n, "%s.tmp-%ld-%u-%08x", path, (long)getpid(), atomic_fetch_add(&g_counter, 1u), random_bits());
    // mode 0666 less the process's file-creation mask, applied by the kernel as for any new file
    fd = open(a->tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    e = fd < 0 ? errno : 0;
  }
  if (fd >= 0 && !(a->f = fdopen(fd, "w"))) {
    e = errno;
    close(fd);
    unlink(a->tmp);
  }
  if (!a->f) {
    spr__err(err, errsz, "cannot write '%s': %s", path, strerror(e));
    spr_atomic_abort(a); // no stream: nothing of ours to remove
    return NULL;
  }
  // registered once the file is ours (a name that failed with EEXIST is someone else's)
  a->slot = spr_temp_register(a->tmp);
  return a;
}

FILE* spr_atomic_stream(sprAtomicFile* a) { return a ? a->f : NULL; }

const char* spr_atomic_temp_path(const sprAtomicFile* a) { return a ? a->tmp : NULL; }

static void atomic_free(sprAtomicFile* a) {
  spr_temp_unregister(a->slot); // after the rename or unlink: a signal before it still removes the file
  free(a->path);
  free(a->tmp);
  free(a);
}

sprStatus spr_atomic_commit(sprAtomicFile* a, char* err, size_t errsz) {
  if (!a) {
    spr__err(err, errsz, "spr_atomic_commit: the file is NULL");
    return SPR_ERR_INVALID;
  }
  int e = 0;
  if (ferror(a->f)) e = EIO; // a write failed earlier (errno is long gone)
  // the data on disk before the name: a crash after the rename never leaves an empty file
  if (fflush(a->f) != 0 && !e) e = errno;
  if (!e && fsync(fileno(a->f)) != 0 && errno != EINVAL) e = errno; // EINVAL: a file system without fsync
  if (fclose(a->f) != 0 && !e) e = errno;
  a->f = NULL;
  if (e) {
    spr__err(err, errsz, "writing '%s' failed: %s", a->path, strerror(e));
  } else if (rename(a->tmp, a->path) != 0) { // the target is a folder, ...
    e = errno;
    spr__err(err, errsz, "cannot write '%s': %s", a->path, strerror(e));
  }
  if (e) unlink(a->tmp);
  atomic_free(a);
  return e ? SPR_ERR_IO : SPR_OK;
}

void spr_atomic_abort(sprAtomicFile* a) {
  if (!a) return;
  if (a->f) { // open: the temporary exists and is ours
    fclose(a->f);
    unlink(a->tmp);
  }
  atomic_free(a);
}
