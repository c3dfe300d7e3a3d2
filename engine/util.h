/* sprung — engine/util.h: what every part of libsprung shares and nothing else: messages into
 * error buffers and the log, string duplication, and an arena of zeroed blocks. Depends on no
 * other private header.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_UTIL_H
#define SPRUNG_UTIL_H

#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

#include "sprung/base.h"

#define SPR_UNUSED(x) ((void)(x))

// A loop over arrays compiled twice, plain and for AVX2, the one the CPU has chosen at load time
// (GCC's target_clones on x86-64 ELF; elsewhere nothing). AVX2 without FMA does each element's
// operations as the plain code does, so both give the same bits. Not under ThreadSanitizer: the
// clones' resolver runs while the library is relocated, before TSan's runtime is up.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__ELF__) && !defined(__SANITIZE_THREAD__)
#define SPR__CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SPR__CLONES
#endif

// ---------------------------------------------------------------- messages (engine/log.c)

void spr__log(sprLogLevel level, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
// write a formatted message into err (NULL-safe, always terminated)
void spr__err(char* err, size_t errsz, const char* fmt, ...) __attribute__((format(printf, 3, 4)));
// A failed call: the message goes into err (d->error, s->error, ...) or, where the call has
// no object to hold it (a NULL argument), to the log as an error. Returns status.
sprStatus spr__fail(char* err, size_t errsz, sprStatus status, const char* fmt, ...)
    __attribute__((format(printf, 4, 5)));
// spr__fail into the error buffer of obj (a sprData* or sprSpec*; NULL: the log)
#define SPR__FAIL(obj, status, ...) \
  spr__fail((obj) ? (obj)->error : NULL, (obj) ? sizeof(obj)->error : 0, status, __VA_ARGS__)
char* spr__strdup(const char* s);

// ---------------------------------------------------------------- arena (engine/log.c)

typedef struct sprArena {
  void** blocks;
  int n, cap;
} sprArena;
void* spr__arena_alloc(sprArena* a, size_t bytes); // zeroed; NULL if out of memory
void spr__arena_free(sprArena* a);

#endif
