/* sprung — studies/finding.c: printing a study's findings and its error distributions (finding.h). */
#include "finding.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

FindingStatus finding_status(int holds) { return holds ? FINDING_HOLDS : FINDING_FAILS; }

const char* finding_label(FindingStatus s) {
  return s == FINDING_HOLDS ? "holds" : s == FINDING_FAILS ? "DOES NOT HOLD" : "CANNOT DETERMINE";
}

const char* finding_basis(FindingBasis b) { return b == BASIS_FITTED ? "fitted" : "predicted"; }

void finding_print(FILE* out, const Finding* f) {
  fprintf(out, "  [%s | %s] %s\n", finding_label(f->status), finding_basis(f->basis), f->text);
  if (f->quote) fprintf(out, "        %s%s\"%s\"\n", f->section ? f->section : "", f->section ? ": " : "", f->quote);
  fprintf(out, "        %s\n", f->detail);
  if (f->basis == BASIS_FITTED && f->fitted) fprintf(out, "        fitted: %s\n", f->fitted);
  if (f->model) fprintf(out, "        model: %s\n", f->model);
  if (f->status == FINDING_UNDETERMINED) fprintf(out, "        why: %s\n", f->reason);
}

typedef struct {
  int n[2][3]; // [basis][status]
} Counts;

static Counts count(const Finding* f, int n) {
  Counts c;
  memset(&c, 0, sizeof c);
  for (int i = 0; i < n; i++) c.n[f[i].basis][f[i].status]++;
  return c;
}

void finding_print_counts(FILE* out, const Finding* f, int n) {
  Counts c = count(f, n);
  int s[3];
  for (int k = 0; k < 3; k++) s[k] = c.n[0][k] + c.n[1][k];
  fprintf(out, "  %d findings: %d hold, %d DO NOT HOLD, %d CANNOT DETERMINE; predicted %d (%d/%d/%d), fitted %d (%d/%d/%d)\n",
          n, s[0], s[1], s[2], c.n[0][0] + c.n[0][1] + c.n[0][2], c.n[0][0], c.n[0][1], c.n[0][2],
          c.n[1][0] + c.n[1][1] + c.n[1][2], c.n[1][0], c.n[1][1], c.n[1][2]);
}

void finding_print_all(FILE* out, const char* heading, const Finding* f, int n) {
  fprintf(out, "%s\n", heading);
  for (int i = 0; i < n; i++) finding_print(out, &f[i]);
  finding_print_counts(out, f, n);
}

static void str_or_null(FILE* js, const char* s) {
  if (s) cli_json_str(js, s);
  else fputs("null", js);
}

void finding_json(FILE* js, const Finding* f, int n) {
  static const char* const kStatus[] = {"holds", "does_not_hold", "cannot_determine"};
  static const char* const kHolds[] = {"true", "false", "null"};
  fputc('[', js);
  for (int i = 0; i < n; i++) {
    fprintf(js, "%s{\"finding\":", i ? "," : "");
    cli_json_str(js, f[i].text);
    fputs(",\"quote\":", js);
    str_or_null(js, f[i].quote);
    fputs(",\"section\":", js);
    str_or_null(js, f[i].section);
    fprintf(js, ",\"basis\":\"%s\",\"status\":\"%s\",\"holds\":%s,\"detail\":", finding_basis(f[i].basis),
            kStatus[f[i].status], kHolds[f[i].status]);
    cli_json_str(js, f[i].detail);
    if (f[i].basis == BASIS_FITTED && f[i].fitted) {
      fputs(",\"fitted\":", js);
      cli_json_str(js, f[i].fitted);
    }
    if (f[i].model) {
      fputs(",\"model\":", js);
      cli_json_str(js, f[i].model);
    }
    if (f[i].status == FINDING_UNDETERMINED) {
      fputs(",\"why\":", js);
      cli_json_str(js, f[i].reason);
    }
    fputc('}', js);
  }
  fputc(']', js);
}

void finding_counts_json(FILE* js, const Finding* f, int n) {
  Counts c = count(f, n);
  static const char* const kB[] = {"predicted", "fitted"};
  fprintf(js, ",\"finding_counts\":{\"total\":%d,\"holds\":%d,\"does_not_hold\":%d,\"cannot_determine\":%d", n,
          c.n[0][0] + c.n[1][0], c.n[0][1] + c.n[1][1], c.n[0][2] + c.n[1][2]);
  for (int b = 0; b < 2; b++)
    fprintf(js, ",\"%s\":{\"holds\":%d,\"does_not_hold\":%d,\"cannot_determine\":%d}", kB[b], c.n[b][0], c.n[b][1],
            c.n[b][2]);
  fputc('}', js);
}

// ---------------------------------------------------------------- error distributions

static int cmp_double(const void* a, const void* b) {
  double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

typedef struct {
  const char* table;
  FindingBasis basis;
  int n, missing;
  double median, worst; // %
} Row;

// the tables in their first-seen order, each split by basis; returns the row count (<= 2 n)
static int rows(const Compared* c, int n, Row* out) {
  int nr = 0;
  double* e = malloc((size_t)(n ? n : 1) * sizeof *e);
  if (!e) return 0;
  for (int i = 0; i < n; i++) {
    int seen = 0;
    for (int j = 0; j < i && !seen; j++) seen = !strcmp(c[j].table, c[i].table);
    if (seen) continue;
    for (int b = 0; b < 2; b++) {
      int m = 0, miss = 0;
      for (int j = i; j < n; j++) {
        if (strcmp(c[j].table, c[i].table) || (int)c[j].basis != b) continue;
        if (isnan(c[j].paper) || isnan(c[j].sprung) || c[j].paper == 0) miss++;
        else e[m++] = 100 * fabs(c[j].sprung - c[j].paper) / fabs(c[j].paper);
      }
      if (!m && !miss) continue;
      qsort(e, (size_t)m, sizeof *e, cmp_double);
      Row r = {c[i].table, (FindingBasis)b, m, miss, NAN, NAN};
      if (m) {
        r.median = m % 2 ? e[m / 2] : 0.5 * (e[m / 2 - 1] + e[m / 2]);
        r.worst = e[m - 1];
      }
      out[nr++] = r;
    }
  }
  free(e);
  return nr;
}

void compared_print(FILE* out, const char* heading, const char* fit, const Compared* c, int n) {
  Row* r = malloc((size_t)(2 * n + 1) * sizeof *r);
  if (!r) return;
  int nr = rows(c, n, r);
  fprintf(out, "%s\n  the fit: %s\n  %-22s %-9s %5s %9s %9s\n", heading, fit, "table", "basis", "n", "median %",
          "worst %");
  for (int i = 0; i < nr; i++) {
    fprintf(out, "  %-22s %-9s %5d %9.1f %9.1f", r[i].table, finding_basis(r[i].basis), r[i].n, r[i].median, r[i].worst);
    if (r[i].missing) fprintf(out, "   (%d sprung lacks)", r[i].missing);
    fputc('\n', out);
  }
  free(r);
}

void compared_json(FILE* js, const char* fit, const Compared* c, int n) {
  Row* r = malloc((size_t)(2 * n + 1) * sizeof *r);
  if (!r) return;
  int nr = rows(c, n, r);
  fputs(",\"errors\":{\"fit\":", js);
  cli_json_str(js, fit);
  fputs(",\"tables\":[", js);
  for (int i = 0; i < nr; i++) {
    fprintf(js, "%s{\"table\":", i ? "," : "");
    cli_json_str(js, r[i].table);
    fprintf(js, ",\"basis\":\"%s\",\"n\":%d,\"missing\":%d,\"median_pct\":", finding_basis(r[i].basis), r[i].n,
            r[i].missing);
    cli_json_num(js, r[i].median);
    fputs(",\"worst_pct\":", js);
    cli_json_num(js, r[i].worst);
    fputc('}', js);
  }
  fputs("]}", js);
  free(r);
}
