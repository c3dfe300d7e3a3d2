/* sprung — studies/finding.c: printing a study's findings and its error distributions (finding.h). */
#include "finding.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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
  fprintf(
      out,
      "  %d findings: %d hold, %d DO NOT HOLD, %d CANNOT DETERMINE; predicted %d (%d/%d/%d), fitted %d (%d/%d/%d)\n", n,
      s[0], s[1], s[2], c.n[0][0] + c.n[0][1] + c.n[0][2], c.n[0][0], c.n[0][1], c.n[0][2],
      c.n[1][0] + c.n[1][1] + c.n[1][2], c.n[1][0], c.n[1][1], c.n[1][2]);
}

void finding_print_all(FILE* out, const char* heading, const Finding* f, int n) {
  fprintf(out, "%s\n", heading);
  for (int i = 0; i < n; i++) finding_print(out, &f[i]);
  finding_print_counts(out, f, n);
}

static void str_or_null(cJSON* o, const char* key, const char* s) {
  if (s)
    sj_add_str(o, key, s);
  else
    sj_add_null(o, key);
}

cJSON* finding_tree(const Finding* f, int n) {
  static const char* const kStatus[] = {"holds", "does_not_hold", "cannot_determine"};
  cJSON* a = cJSON_CreateArray();
  for (int i = 0; i < n; i++) {
    cJSON* o = sj_add_obj(a, NULL);
    sj_add_str(o, "finding", f[i].text);
    str_or_null(o, "quote", f[i].quote);
    str_or_null(o, "section", f[i].section);
    sj_add_str(o, "basis", finding_basis(f[i].basis));
    sj_add_str(o, "status", kStatus[f[i].status]);
    if (f[i].status == FINDING_UNDETERMINED)
      sj_add_null(o, "holds");
    else
      sj_add_bool(o, "holds", f[i].status == FINDING_HOLDS);
    sj_add_str(o, "detail", f[i].detail);
    if (f[i].basis == BASIS_FITTED && f[i].fitted) sj_add_str(o, "fitted", f[i].fitted);
    if (f[i].model) sj_add_str(o, "model", f[i].model);
    if (f[i].status == FINDING_UNDETERMINED) sj_add_str(o, "why", f[i].reason);
  }
  return a;
}

void finding_json(FILE* js, const Finding* f, int n) {
  cJSON* a = finding_tree(f, n);
  if (sj_write(js, a, 0)) fputs("null", js); // out of memory: the document stays valid JSON
  cJSON_Delete(a);
}

cJSON* finding_counts_add(cJSON* parent, const Finding* f, int n) {
  Counts c = count(f, n);
  static const char* const kB[] = {"predicted", "fitted"};
  cJSON* o = sj_add_obj(parent, "finding_counts");
  sj_add_int(o, "total", n);
  sj_add_int(o, "holds", c.n[0][0] + c.n[1][0]);
  sj_add_int(o, "does_not_hold", c.n[0][1] + c.n[1][1]);
  sj_add_int(o, "cannot_determine", c.n[0][2] + c.n[1][2]);
  for (int b = 0; b < 2; b++) {
    cJSON* k = sj_add_obj(o, kB[b]);
    sj_add_int(k, "holds", c.n[b][0]);
    sj_add_int(k, "does_not_hold", c.n[b][1]);
    sj_add_int(k, "cannot_determine", c.n[b][2]);
  }
  return o;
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
        if (isnan(c[j].paper) || isnan(c[j].sprung) || c[j].paper == 0)
          miss++;
        else
          e[m++] = 100 * fabs(c[j].sprung - c[j].paper) / fabs(c[j].paper);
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
    fprintf(out, "  %-22s %-9s %5d %9.1f %9.1f", r[i].table, finding_basis(r[i].basis), r[i].n, r[i].median,
            r[i].worst);
    if (r[i].missing) fprintf(out, "   (%d sprung lacks)", r[i].missing);
    fputc('\n', out);
  }
  free(r);
}

cJSON* compared_add(cJSON* parent, const char* fit, const Compared* c, int n) {
  Row* r = malloc((size_t)(2 * n + 1) * sizeof *r);
  if (!r) return NULL;
  int nr = rows(c, n, r);
  cJSON* o = sj_add_obj(parent, "errors");
  sj_add_str(o, "fit", fit);
  cJSON* t = sj_add_arr(o, "tables");
  for (int i = 0; i < nr; i++) {
    cJSON* e = sj_add_obj(t, NULL);
    sj_add_str(e, "table", r[i].table);
    sj_add_str(e, "basis", finding_basis(r[i].basis));
    sj_add_int(e, "n", r[i].n);
    sj_add_int(e, "missing", r[i].missing);
    sj_add_num(e, "median_pct", r[i].median);
    sj_add_num(e, "worst_pct", r[i].worst);
  }
  free(r);
  return o;
}
