/* sprung — studies/finding.c: printing a study's findings (finding.h). */
#include "finding.h"

#include "cli.h"

FindingStatus finding_status(int holds) { return holds ? FINDING_HOLDS : FINDING_FAILS; }

const char* finding_label(FindingStatus s) {
  return s == FINDING_HOLDS ? "holds" : s == FINDING_FAILS ? "DOES NOT HOLD" : "CANNOT DETERMINE";
}

void finding_print(FILE* out, const Finding* f) {
  fprintf(out, "  [%s] %s\n        %s\n", finding_label(f->status), f->text, f->detail);
  if (f->status == FINDING_UNDETERMINED) fprintf(out, "        why: %s\n", f->reason);
}

void finding_print_all(FILE* out, const char* heading, const Finding* f, int n) {
  fprintf(out, "%s\n", heading);
  for (int i = 0; i < n; i++) finding_print(out, &f[i]);
}

cJSON* finding_tree(const Finding* f, int n) {
  static const char* const kStatus[] = {"holds", "does_not_hold", "cannot_determine"};
  cJSON* a = cJSON_CreateArray();
  for (int i = 0; i < n; i++) {
    cJSON* o = sj_add_obj(a, NULL);
    sj_add_str(o, "finding", f[i].text);
    sj_add_str(o, "status", kStatus[f[i].status]);
    if (f[i].status == FINDING_UNDETERMINED) sj_add_null(o, "holds");
    else sj_add_bool(o, "holds", f[i].status == FINDING_HOLDS);
    sj_add_str(o, "detail", f[i].detail);
    if (f[i].status == FINDING_UNDETERMINED) sj_add_str(o, "reason", f[i].reason);
  }
  return a;
}

void finding_json(FILE* js, const Finding* f, int n) {
  cJSON* a = finding_tree(f, n);
  if (sj_write(js, a, 0)) fputs("null", js); // out of memory: the document stays valid JSON
  cJSON_Delete(a);
}
