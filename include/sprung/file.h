/* sprung — file.h: writing a file atomically. The text goes to a new temporary file beside the
 * target (same folder, so the rename stays on one file system); committing renames it over the
 * target, aborting removes it, so readers see the old file or the whole new one, never a part,
 * and a failed run leaves an existing file as it was. The temporary is created with mode 0666
 * under the caller's umask (the kernel applies it: no umask() call, which would race with other
 * threads creating files), so the finished file has the mode a plain fopen would give it.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_FILE_H
#define SPRUNG_FILE_H

#include "base.h"

/// A file being written under a temporary name (opaque).
typedef struct sprAtomicFile sprAtomicFile;

/// Create a new, empty temporary file beside path (named PATH.tmp-PID-N-RANDOM, made with
/// O_EXCL: a name that exists is never reused) and open it for writing. Returns the handle,
/// owned by the caller until spr_atomic_commit or spr_atomic_abort; NULL on failure, with
/// "cannot write 'PATH': REASON" in err (no such folder, no permission, path too long, out of
/// memory). Safe to call from several threads at once.
SPR_API sprAtomicFile* spr_atomic_open(const char* path, char* err, size_t errsz);
#ifndef SPR_DECLARATIONS_ONLY // binding generators read the declarations without the C library's headers
#include <stdio.h>
/// The stream to write to (owned by the handle: do not fclose it).
SPR_API FILE* spr_atomic_stream(sprAtomicFile* a);
#endif
/// The temporary file's name, for writers that open a file by name themselves (cairo's PDF);
/// valid until commit or abort.
SPR_API const char* spr_atomic_temp_path(const sprAtomicFile* a);
/// Flush, fsync and close the stream, then rename the temporary over the target. SPR_OK, or
/// SPR_ERR_IO when a write, the flush, the fsync or the rename failed: then the temporary is
/// removed, the target is left as it was, and err says "writing 'PATH' failed: REASON" (or
/// "cannot write 'PATH': REASON" when the rename failed: the target is a folder, ...). The
/// handle is freed either way. NULL is SPR_ERR_INVALID.
SPR_API sprStatus spr_atomic_commit(sprAtomicFile* a, char* err, size_t errsz);
/// Close and remove the temporary: the target is left as it was. Frees the handle; NULL is allowed.
SPR_API void spr_atomic_abort(sprAtomicFile* a);

/* The temporary files in flight, for a program's signal handlers. Every spr_atomic_open
 * registers its temporary in a fixed table of the process until commit or abort; a program
 * registers its own scratch files too. spr_temp_remove_all, called from a handler for SIGINT,
 * SIGTERM, ... (which the program installs: the library installs none), removes them all, so an
 * interrupted run leaves no temporary and, the rename never having happened, every target as
 * it was. A path of SPR_TEMP_PATH_MAX bytes or more, or one more than SPR_TEMP_MAX at once, is
 * not registered (the file is written as usual, only not removed by a handler). */

/// Files the table holds at once.
#define SPR_TEMP_MAX 64
/// Bytes of the longest path it holds, its terminating zero included.
#define SPR_TEMP_PATH_MAX 1024
/// Register a temporary file (the path is copied, as given: relative to the working directory).
/// Returns its slot (>= 0) for spr_temp_unregister, or -1 when the path is NULL, empty or too
/// long or the table is full. Safe to call from several threads at once.
SPR_API int spr_temp_register(const char* path);
/// Forget slot (from spr_temp_register; -1 and out-of-range slots are ignored). The file is not
/// removed.
SPR_API void spr_temp_unregister(int slot);
/// Remove (unlink) every registered file; returns how many were removed. Async-signal-safe: no
/// lock, no allocation, no stdio, only unlink(2) on the table's own copies of the paths. The
/// slots stay registered (a commit after it fails: its temporary is gone).
SPR_API int spr_temp_remove_all(void);
/// How many files are registered now.
SPR_API int spr_temp_count(void);

#endif
