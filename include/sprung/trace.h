/** @file
 * sprung — trace.h: recording a run to CSV.
 *
 * The header names every column: t, q:\<coord>, qd:\<dof>, com_x, com_y, com_z, vcom_x, vcom_y,
 * vcom_z, E_kin, E_grav, E_elastic, E_total, W_in, W_diss, E_residual, then per actuator
 * tau:\<act>, tau_gearbox:\<act>, tau_motor:\<act>, tau_elastic:\<act>, E_elastic:\<act>,
 * P_motor:\<act>, P_diss:\<act> and its extra channels \<channel>:\<act>, then per contact
 * fn:\<contact>, ft_x:\<contact>, depth:\<contact>, mode:\<contact>, and grf_x, grf_y, grf_z (the total
 * ground reaction, spr_ground_reaction: with contacts or link geoms), then per link that has link
 * geoms (collision shapes) the ground reaction on it, grf_x:\<link>, grf_y:\<link>, grf_z:\<link>
 * (its geoms' and contact elements' ground contacts: spr_ground_reaction(m, d, link)); these add
 * up to grf_* when every contact element sits on such a link.
 * Units are SI (s, m, rad, N, N m, J, W). A name holding a comma or a double quote is quoted
 * (RFC 4180); one holding a control character (a newline, ...) is refused.
 *
 * The rows go to a temporary file beside path; spr_trace_close renames it to path, so an
 * existing file is replaced only by a complete trace. spr_trace_abort removes it instead (a
 * failed run leaves any existing file untouched and no partial one).
 *
 * With SPR_TRACE_POSES the rows also carry, per body, the world pose of its frame: px:, py:,
 * pz:\<body> (m) and the unit quaternion qw:, qx:, qy:, qz:\<body>; per contact the ground point
 * cp_x:, cp_y:, cp_z:\<contact> (m) and the force on the body cf_x:, cf_y:, cf_z:\<contact> (N,
 * world); per DOF qfrc:\<dof>, the actuator + prescribed + applied generalized force (N m or N);
 * per link with link geoms its centre of pressure cop_x:, cop_y:, cop_z:\<link> (m, world; the
 * link's origin while it carries no load).
 * The header line is then preceded by `#` lines describing the model, so that a viewer needs no
 * model file (`sprung view`; pandas: comment='#'): `# ground nx ny nz height`, `# planar 0|1`,
 * `# body INDEX PARENT MASS SHAPE D0 D1 D2 CX CY CZ QW QX QY QZ NAME` (SHAPE box: edges D0-D2;
 * capsule: length D0 and radius D1 along the shape's x; sphere: radius D0; none; placed at the
 * COM C with rotation Q in the body frame: the uniform box of the body's principal moments),
 * `# coord root|revolute|prismatic NAME`, `# contact BODY X Y Z RADIUS NAME`, and per visual
 * mesh of the model `# mesh BODY NVERT NTRI R G B A` followed by `# mv` lines (vertices x y z in
 * the body frame, m) and `# mt` lines (triangles, 0-based vertex indices); a mesh of more than
 * 4000 triangles is thinned by vertex clustering first. A name is the rest of its line.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_TRACE_H
#define SPRUNG_TRACE_H

#include "model.h"

/// An open CSV trace (spr_trace_open).
typedef struct sprTrace sprTrace;

/// Open path for writing and write the header. NULL on failure (err says why).
SPR_API sprTrace* spr_trace_open(const sprModel* m, const char* path, char* err, size_t errsz);
enum { SPR_TRACE_POSES = 1 }; ///< flag of spr_trace_open_opt: body poses and the model's geometry

/// spr_trace_open with flags (0 or SPR_TRACE_POSES).
SPR_API sprTrace* spr_trace_open_opt(const sprModel* m, const char* path, int flags, char* err, size_t errsz);
/// Append one row for the current state of d.
SPR_API sprStatus spr_trace_write(sprTrace* t, const sprModel* m, sprData* d);
/// Flush, close and give the file its name; SPR_ERR_IO if a write or the rename failed (then no
/// file is left). NULL is allowed.
SPR_API sprStatus spr_trace_close(sprTrace* t);
/// Close and remove the unfinished trace: path stays as it was before spr_trace_open. NULL is allowed.
SPR_API void spr_trace_abort(sprTrace* t);
/// Number of columns, and the name of column i (valid while the trace is open).
SPR_API int spr_trace_ncolumns(const sprTrace* t);
/// Name of column i, or NULL if out of range.
SPR_API const char* spr_trace_column(const sprTrace* t, int i);

#endif
