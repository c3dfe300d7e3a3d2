/* sprung — trace.h: recording a run to CSV.
 *
 * The header names every column: t, q:<coord>, qd:<dof>, com_x, com_y, com_z, vcom_x, vcom_y,
 * vcom_z, E_kin, E_grav, E_elastic, E_total, W_in, W_diss, E_residual, then per actuator
 * tau:<act>, tau_gearbox:<act>, tau_motor:<act>, tau_elastic:<act>, E_elastic:<act>,
 * P_motor:<act>, P_diss:<act> and its extra channels <channel>:<act>, then per contact
 * fn:<contact>, ft_x:<contact>, depth:<contact>, mode:<contact>, and grf_x, grf_y, grf_z.
 * Units are SI (s, m, rad, N, N m, J, W). A name holding a comma or a double quote is quoted
 * (RFC 4180); one holding a control character (a newline, ...) is refused.
 *
 * The rows go to a temporary file beside path; spr_trace_close renames it to path, so an
 * existing file is replaced only by a complete trace. spr_trace_abort removes it instead (a
 * failed run leaves any existing file untouched and no partial one).
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_TRACE_H
#define SPRUNG_TRACE_H

#include "model.h"

typedef struct sprTrace sprTrace;

/// Open path for writing and write the header. NULL on failure (err says why).
SPR_API sprTrace* spr_trace_open(const sprModel* m, const char* path, char* err, size_t errsz);
/// Append one row for the current state of d.
SPR_API sprStatus spr_trace_write(sprTrace* t, const sprModel* m, sprData* d);
/// Flush, close and give the file its name; SPR_ERR_IO if a write or the rename failed (then no
/// file is left). NULL is allowed.
SPR_API sprStatus spr_trace_close(sprTrace* t);
/// Close and remove the unfinished trace: path stays as it was before spr_trace_open. NULL is allowed.
SPR_API void spr_trace_abort(sprTrace* t);
/// Number of columns, and the name of column i (valid while the trace is open).
SPR_API int spr_trace_ncolumns(const sprTrace* t);
SPR_API const char* spr_trace_column(const sprTrace* t, int i);

#endif
