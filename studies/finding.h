/* sprung — studies/finding.h: a study's check of one published finding. Three answers: the
 * finding holds in sprung's model, it does not, or the paper lacks a quantity the verdict needs
 * (then `why` names it). An unpublished choice that sprung had to make is never by itself a
 * reason for the third answer: the verdict is on the paper's literal model and the choice is a
 * sensitivity row. Each finding carries the source's sentence verbatim and its basis: `fitted`
 * when the quantity (or one derived from the same published number) entered a fit or set a
 * model parameter, so that agreement is partly by construction; else `predicted`. */
#ifndef SPRUNG_FINDING_H
#define SPRUNG_FINDING_H

#include <stdio.h>

#include "json_out.h"

typedef enum { FINDING_HOLDS, FINDING_FAILS, FINDING_UNDETERMINED } FindingStatus;
typedef enum { BASIS_PREDICTED, BASIS_FITTED } FindingBasis;

typedef struct {
  const char* text;    ///< the finding, in the document's terms (short)
  const char* quote;   ///< the source's whole sentence, verbatim
  const char* section; ///< where the sentence stands ("III.A", "6.2", "Table IV")
  FindingBasis basis;
  const char* fitted; ///< BASIS_FITTED: what entered the fit or set the parameter
  const char* model;  ///< optional: the model setting the verdict used (e.g. losses) and why
  FindingStatus status;
  char detail[1400]; ///< sprung's numbers behind the answer
  char reason[256];  ///< FINDING_UNDETERMINED: the quantity the paper lacks, in one line
} Finding;

/// FINDING_HOLDS when holds is non-zero, else FINDING_FAILS.
FindingStatus finding_status(int holds);
/// The status as printed: "holds", "DOES NOT HOLD" or "CANNOT DETERMINE".
const char* finding_label(FindingStatus s);
/// "predicted" or "fitted".
const char* finding_basis(FindingBasis b);
/// "  [status | basis] text\n" then the section and quote, the detail, and the fitted, model and
/// why lines when set.
void finding_print(FILE* out, const Finding* f);
/// Print the heading, every finding and the counts (finding_print_counts).
void finding_print_all(FILE* out, const char* heading, const Finding* f, int n);
/// "  N findings: H hold, F DO NOT HOLD, U CANNOT DETERMINE; P predicted (h/f/u), Q fitted (h/f/u)".
void finding_print_counts(FILE* out, const Finding* f, int n);
/// A JSON array of {"finding","quote","section","basis","status","holds","detail"[,"fitted"]
/// [,"model"][,"why"]}: status is "holds", "does_not_hold" or "cannot_determine"; holds is true,
/// false or null (undetermined); basis "predicted" or "fitted".
void finding_json(FILE* js, const Finding* f, int n);
/// The same array as a new cJSON node (for a study's document; NULL when out of memory).
cJSON* finding_tree(const Finding* f, int n);
/// Add "finding_counts":{"total","holds","does_not_hold","cannot_determine","predicted":{...},
/// "fitted":{...}} to a study's document (the totals of finding_print_counts); the new node.
cJSON* finding_counts_add(cJSON* parent, const Finding* f, int n);

/// One published number against sprung's, for the per-table error distributions.
typedef struct {
  const char* table; ///< "Table II", "Fig. 17", "6.1" ...
  FindingBasis basis;
  double paper, sprung;
} Compared;

/// Per table: how many numbers, median and worst |sprung - paper| / |paper| of the fitted and of
/// the predicted ones separately, printed under heading; `fit` says which data the fit used.
/// Numbers with a NaN side are skipped (counted as missing).
void compared_print(FILE* out, const char* heading, const char* fit, const Compared* c, int n);
/// Add the same as "errors":{"fit":..., "tables":[{"table","basis","n","missing","median_pct",
/// "worst_pct"}]} to a study's document; the new node (NULL when out of memory).
cJSON* compared_add(cJSON* parent, const char* fit, const Compared* c, int n);

#endif
