/** @file
 * sprung — units.h: reading numbers with unit suffixes at the edge (URDF, CLI).
 * Inside sprung everything is SI; these convert once, when text is read.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_UNITS_H
#define SPRUNG_UNITS_H

#include "base.h"

/// Parse a number with an optional unit suffix and convert it to SI. Suffixes: rad, deg; m, cm,
/// mm; s, ms; N, kN; N*m, Nm; N/m, N/mm; N*m/rad, Nm/rad, N*m/deg; kg*m^2, g*cm^2; kg, g; m/s;
/// rad/s, deg/s. If
/// si_unit is not NULL (e.g. "rad", "m", "N/m", or alternatives "N*m/rad | N/m"), a suffix must
/// convert to one of them; si_unit "" is a plain number (a ratio, a coefficient, or a unit not in
/// the list, such as N*s/m): any suffix is an error. The result must be finite. Returns SPR_OK, or
/// SPR_ERR_INVALID with a message in err.
SPR_API sprStatus spr_parse_quantity(const char* text, const char* si_unit, double* out, char* err, size_t errsz);

#endif
