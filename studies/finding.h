/* sprung — studies/finding.h: a study's check of one published finding. Three answers: the
 * finding holds in sprung's model, it does not, or the published information cannot decide it
 * (a metric the document never defines, a value it never gives); the third carries its reason. */
#ifndef SPRUNG_FINDING_H
#define SPRUNG_FINDING_H

#include <stdio.h>

#include "json_out.h"

typedef enum { FINDING_HOLDS, FINDING_FAILS, FINDING_UNDETERMINED } FindingStatus;

typedef struct {
  const char* text;     ///< the finding, in the document's terms
  FindingStatus status;
  char detail[1400];    ///< sprung's numbers behind the answer
  char reason[256];     ///< FINDING_UNDETERMINED: what the document leaves open, in one line
} Finding;

/// FINDING_HOLDS when holds is non-zero, else FINDING_FAILS.
FindingStatus finding_status(int holds);
/// The status as printed: "holds", "DOES NOT HOLD" or "CANNOT DETERMINE".
const char* finding_label(FindingStatus s);
/// "  [status] text\n        detail\n" (and "        why: reason\n" when undetermined).
void finding_print(FILE* out, const Finding* f);
/// Print the heading and every finding.
void finding_print_all(FILE* out, const char* heading, const Finding* f, int n);
/// A JSON array of {"finding","status","holds","detail"[,"reason"]}: status is "holds",
/// "does_not_hold" or "cannot_determine"; holds is true, false or null (undetermined).
void finding_json(FILE* js, const Finding* f, int n);
/// The same array as a new cJSON node (for a study's document; NULL when out of memory).
cJSON* finding_tree(const Finding* f, int n);

#endif
