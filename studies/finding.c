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

void finding_json(FILE* js, const Finding* f, int n) {
  static const char* const kStatus[] = {"holds", "does_not_hold", "cannot_determine"};
  static const char* const kHolds[] = {"true", "false", "null"};
  fputc('[', js);
  for (int i = 0; i < n; i++) {
    fprintf(js, "%s{\"finding\":", i ? "," : "");
    cli_json_str(js, f[i].text);
    fprintf(js, ",\"status\":\"%s\",\"holds\":%s,\"detail\":", kStatus[f[i].status], kHolds[f[i].status]);
    cli_json_str(js, f[i].detail);
    if (f[i].status == FINDING_UNDETERMINED) {
      fputs(",\"reason\":", js);
      cli_json_str(js, f[i].reason);
    }
    fputc('}', js);
  }
  fputc(']', js);
}
