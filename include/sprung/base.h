/** @file
 * sprung — simulation of legged robots with compliant actuation.
 * base.h: export macro, version, status codes and the log hook.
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

/// Result of a fallible call. Zero is success; negative values are errors.
typedef enum sprStatus {
  SPR_OK = 0,
  SPR_ERR_INVALID = -1,  ///< bad argument, bad model or bad parameter (message says which)
  SPR_ERR_NOMEM = -2,    ///< allocation failed
  SPR_ERR_PLUGIN = -3,   ///< plugin missing, wrong ABI version, or failed to load
  SPR_ERR_BACKEND = -4,  ///< the dynamics backend failed (an exception caught in the shim)
  SPR_ERR_DIVERGED = -5, ///< the state became NaN or infinite or exploded within a step (spr_step; message gives time and joint)
  SPR_ERR_IO = -6,       ///< a file could not be read or written
} sprStatus;

/// Name of a status code, e.g. "diverged".
SPR_API const char* spr_status_string(sprStatus status);

/// Severity of a library message.
typedef enum sprLogLevel { SPR_LOG_INFO = 0, SPR_LOG_WARNING = 1, SPR_LOG_ERROR = 2 } sprLogLevel;

/// Receives library messages (warnings such as an ignored URDF element).
typedef void (*sprLogFn)(sprLogLevel level, const char* message, void* user);

/// Route library messages to fn. NULL restores the default (warnings and errors to stderr).
/// Not thread-safe: call it before starting threads.
SPR_API void spr_set_log(sprLogFn fn, void* user);

/// Minimum level the default handler prints. Default SPR_LOG_WARNING.
SPR_API void spr_set_log_level(sprLogLevel level);

#endif
