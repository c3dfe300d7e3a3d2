/** @file
 * sprung — simulation of legged robots with compliant actuation.
 * base.h: export macro, version, status codes, the log hook, and the rules every public call
 * follows (written here once; the other headers state only their exceptions).
 *
 * Errors
 *   - A call that can fail returns sprStatus (SPR_OK = 0, an error < 0), an id (SPR_NONE on
 *     failure) or a pointer (NULL on failure), and leaves a message naming the file, line,
 *     element, parameter or joint at fault. Where the message goes depends on the call:
 *       constructors (spr_compile, spr_data_new, spr_urdf_load, spr_trace_open, ..., and every
 *         call with no object to hold it) take (char* err, size_t errsz) as their last two
 *         arguments; a buffer of SPR_ERROR_SIZE bytes always holds the whole message;
 *       spec calls (spr_spec_*) report through the spec: spr_spec_error(s);
 *       data calls (spr_step, the queries, spr_constraint_add, spr_asat_adjust, ...) report
 *         through the data: d->error.
 *     A call given a NULL object reports to the log (spr_set_log) as an error.
 *   - The library never calls exit() or abort() on bad input, and a run that did not run never
 *     returns SPR_OK.
 * Naming
 *   - spr_ engine (libsprung), the same prefix in libsprung_models; spr__ is private.
 *   - NOUN_VERB: spr_spec_add_body, spr_data_new, spr_trace_write; *_default() gives a struct's
 *     defaults; *_free() releases (NULL is allowed); *_count() and *_id() answer by index/name.
 *   - spr_X_from_name(name, &out) maps a name to an enum value (SPR_ERR_INVALID if unknown) and
 *     spr_X_name(value) maps it back; *_parse reads text (a file's contents, a quantity with unit).
 *   - A call that takes an options struct besides the plain form ends in _opt (spr_urdf_load_opt);
 *     NULL options mean the defaults.
 * Units
 *   - SI inside and on every public quantity (m, kg, s, rad, N, N m, J, W); units are converted
 *     at the edges (files, the CLI) only (units.h). Each field's comment names its unit.
 * Ownership
 *   - The caller owns what a *_new, *_load, *_open or *_compile call returns and frees it with the
 *     matching *_free (or *_close); a model must outlive its data. Strings passed in are copied
 *     unless a comment says otherwise; pointers returned into a model, spec or data stay valid
 *     until that object is freed.
 * Threads
 *   - Different objects may be used from different threads at once; one object (a spec, a data,
 *     a trace) must not be used from two threads at the same time. A compiled model is read-only
 *     and may be shared by many data in many threads. The process-wide registries (plugins,
 *     contact presets) are locked, and loading files (URDF, meshes, terrain) is thread-safe;
 *     spr_set_log and spr_set_log_level are not: call them before starting threads.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_BASE_H
#define SPRUNG_BASE_H

#include <stddef.h>

#include "sprung/version.h" /* generated: build/include/sprung, or the installed include/sprung */

#ifdef __cplusplus
/// `extern "C"` when compiled as C++, so the declarations keep C linkage.
#define SPR_EXTERN_C extern "C"
#else
/// Empty in C.
#define SPR_EXTERN_C
#endif

#if defined(SPRUNG_BUILDING) && defined(__GNUC__)
/// Marks the library's exported functions (default visibility while building sprung).
#define SPR_API SPR_EXTERN_C __attribute__((visibility("default")))
#else
/// Marks the library's exported functions (plain C linkage when using the library).
#define SPR_API SPR_EXTERN_C
#endif

/// The version of the library actually loaded, as SPRUNG_VERSION encodes it
/// (MAJOR * 10000 + MINOR * 100 + PATCH); compare with the header's SPRUNG_VERSION.
SPR_API int spr_version(void);
/// The same as a string, e.g. "0.2.0".
SPR_API const char* spr_version_string(void);

/// Unset or invalid index.
#define SPR_NONE (-1)

/// Bytes of every error buffer: sprData.error, the spec's message and an (err, errsz) buffer of
/// this size hold any message the library writes.
#define SPR_ERROR_SIZE 512

/// Result of a fallible call. Zero is success; negative values are errors.
typedef enum sprStatus {
  SPR_OK = 0,
  SPR_ERR_INVALID = -1, ///< bad argument, bad model or bad parameter (message says which)
  SPR_ERR_NOMEM = -2,   ///< allocation failed
  SPR_ERR_PLUGIN = -3,  ///< plugin missing, wrong ABI version, or failed to load
  SPR_ERR_BACKEND = -4, ///< the dynamics backend failed (an exception caught in the shim)
  SPR_ERR_DIVERGED =
      -5, ///< the state became NaN or infinite or exploded within a step (spr_step; message gives time and joint)
  SPR_ERR_IO = -6, ///< a file could not be read or written
} sprStatus;

/// Name of a status code, e.g. "diverged".
SPR_API const char* spr_status_string(sprStatus status);

/// Severity of a library message.
typedef enum sprLogLevel { SPR_LOG_INFO = 0, SPR_LOG_WARNING = 1, SPR_LOG_ERROR = 2 } sprLogLevel;

/// Receives library messages (warnings such as an ignored URDF element).
typedef void (*sprLogFn)(sprLogLevel level, const char* message, void* user);

/// Route library messages to fn. NULL restores the default (warnings and errors to stderr).
SPR_API void spr_set_log(sprLogFn fn, void* user);

/// Minimum level the default handler prints. Default SPR_LOG_WARNING.
SPR_API void spr_set_log_level(sprLogLevel level);

#endif
