/* sprung — cli/sweep_export.h: a sweep's recorded rows out of its database (cli/sweep_export.c). */
#ifndef SPRUNG_CLI_SWEEP_EXPORT_H
#define SPRUNG_CLI_SWEEP_EXPORT_H

#include <stddef.h>

/// Every ok row's parameters (p_...) and metrics (m_...) as CSV, in point order, written
/// atomically to path. 0, or -1 with the reason in err.
int sweep_export_csv(const char* db, const char* path, char* err, size_t errsz);
/// Y against X (parameter or metric names, with or without their p_/m_ prefix), one line per
/// value of by (NULL: one line; at most 24), as SVG or PDF by path's ending. 0, or -1 with the
/// reason in err (empty when the plot writer already said why).
int sweep_export_plot(const char* db, const char* path, const char* x, const char* y, const char* by, char* err,
                      size_t errsz);

#endif
