/** @file
 * sprung — robots/report.h: the metrics of a drop or a walk as one JSON object, the same text
 * for the CLI (`sprung drop --json`, `sprung walk --json`), the Python package and the sweep
 * database. Numbers keep every bit (the shortest text that reads back as the same double);
 * NAN and infinities are null.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_MODELS_REPORT_H
#define SPRUNG_MODELS_REPORT_H

#include "robots.h"
#include "standard_man.h"

/// Write the drop's JSON into buf (at most n bytes, always terminated when n > 0). critical is
/// the critical height in m, or NAN when it was not searched. Returns the length the whole text
/// needs (without the terminator), as snprintf does: call again with a larger buffer if >= n.
/// Returns 0 (and "" in buf) when out of memory.
SPR_API size_t spr_drop_json(const sprBioBipedParams* p, const sprDropResult* r, double critical, char* buf, size_t n);

/// The same for a walk of the standard man.
SPR_API size_t spr_walk_json(const sprStandardManParams* p, const sprWalkResult* r, char* buf, size_t n);

#endif
