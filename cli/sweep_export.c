/* sprung — cli/sweep_export.c: a sweep's recorded rows as a user wants them: `sprung sweep SPEC
 * --csv FILE` (every ok row's parameters and metrics) and `--plot FILE.svg|pdf --x X --y Y
 * [--by Z]` (Y against X, one line per value of Z), read from the database's table `runs`. */
#include <math.h>
#include <sqlite3.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "commands.h"
#include "json_out.h"
#include "sprung/file.h"
#include "sweep_export.h"

// the ok rows' p_* and m_* columns, as doubles (NAN for a missing or non-numeric value)
typedef struct {
  int ncol;
  char** name; // without the p_ / m_ prefix
  char** full; // as in the table
  long nrow;
  double* v; // nrow x ncol
} Rows;

static void rows_free(Rows* r) {
  for (int i = 0; i < r->ncol; i++) free(r->name[i]), free(r->full[i]);
  free(r->name);
  free(r->full);
  free(r->v);
  memset(r, 0, sizeof *r);
}

static int rows_read(const char* db, Rows* r, char* err, size_t errsz) {
  memset(r, 0, sizeof *r);
  sqlite3* h = NULL;
  if (sqlite3_open_v2(db, &h, SQLITE_OPEN_READONLY, NULL) != SQLITE_OK) {
    snprintf(err, errsz, "%s: cannot open the sweep database: %s", db, h ? sqlite3_errmsg(h) : "out of memory");
    sqlite3_close(h);
    return -1;
  }
  sqlite3_stmt* st = NULL;
  int rc = -1;
  if (sqlite3_prepare_v2(h, "SELECT * FROM runs WHERE status = 'ok' ORDER BY point", -1, &st, NULL) != SQLITE_OK) {
    snprintf(err, errsz, "%s: no table of runs (%s)", db, sqlite3_errmsg(h));
    goto done;
  }
  const int n = sqlite3_column_count(st);
  int* which = calloc((size_t)n + 1, sizeof(int));
  r->name = calloc((size_t)n + 1, sizeof(char*));
  r->full = calloc((size_t)n + 1, sizeof(char*));
  if (!which || !r->name || !r->full) {
    free(which);
    snprintf(err, errsz, "out of memory");
    goto done;
  }
  for (int c = 0; c < n; c++) {
    const char* nm = sqlite3_column_name(st, c);
    if (!nm || !(strncmp(nm, "p_", 2) == 0 || strncmp(nm, "m_", 2) == 0)) continue;
    which[r->ncol] = c;
    r->full[r->ncol] = strdup(nm);
    r->name[r->ncol] = strdup(nm + 2);
    r->ncol++;
  }
  long cap = 0;
  int s;
  while ((s = sqlite3_step(st)) == SQLITE_ROW) {
    if (r->nrow == cap) {
      cap = cap ? 2 * cap : 64;
      double* v = realloc(r->v, (size_t)cap * (size_t)(r->ncol + 1) * sizeof(double));
      if (!v) {
        free(which);
        snprintf(err, errsz, "out of memory (%ld rows)", r->nrow);
        goto done;
      }
      r->v = v;
    }
    for (int k = 0; k < r->ncol; k++) {
      const int t = sqlite3_column_type(st, which[k]);
      r->v[r->nrow * r->ncol + k] =
          t == SQLITE_INTEGER || t == SQLITE_FLOAT ? sqlite3_column_double(st, which[k]) : NAN;
    }
    r->nrow++;
  }
  free(which);
  if (s != SQLITE_DONE) {
    snprintf(err, errsz, "%s: reading the runs failed: %s", db, sqlite3_errmsg(h));
    goto done;
  }
  rc = 0;
done:
  sqlite3_finalize(st);
  sqlite3_close(h);
  if (rc) rows_free(r);
  return rc;
}

// the export is written under a temporary name and renamed: onto the database it would replace it
static int is_database(const char* db, const char* path, char* err, size_t errsz) {
  struct stat a, b;
  if (strcmp(db, path) && !(stat(db, &a) == 0 && stat(path, &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino))
    return 0;
  snprintf(err, errsz, "'%s' is the sweep's database: it would be overwritten; choose another output file", path);
  return 1;
}

int sweep_export_csv(const char* db, const char* path, char* err, size_t errsz) {
  if (is_database(db, path, err, errsz)) return -1;
  Rows r;
  if (rows_read(db, &r, err, errsz)) return -1;
  sprAtomicFile* a = spr_atomic_open(path, err, errsz);
  if (!a) {
    rows_free(&r);
    return -1;
  }
  FILE* f = spr_atomic_stream(a);
  for (int k = 0; k < r.ncol; k++) fprintf(f, "%s%s", k ? "," : "", r.full[k]);
  fputc('\n', f);
  for (long i = 0; i < r.nrow; i++) {
    for (int k = 0; k < r.ncol; k++) {
      const double v = r.v[i * r.ncol + k];
      if (k) fputc(',', f);
      char num[SJ_NUM_MAX];
      sj_num_text(v, num); // the shortest text that reads back as the same double
      if (isfinite(v)) fputs(num, f);
    }
    fputc('\n', f);
  }
  rows_free(&r);
  return spr_atomic_commit(a, err, errsz) == SPR_OK ? 0 : -1;
}

static int column(const Rows* r, const char* name, char* err, size_t errsz) {
  for (int k = 0; k < r->ncol; k++)
    if (strcmp(r->name[k], name) == 0 || strcmp(r->full[k], name) == 0) return k;
  size_t n = (size_t)snprintf(err, errsz, "no parameter or metric named '%s' in the sweep (known:", name);
  for (int k = 0; k < r->ncol && n < errsz; k++) n += (size_t)snprintf(err + n, errsz - n, " %s", r->name[k]);
  if (n < errsz) snprintf(err + n, errsz - n, ")");
  return -1;
}

static int by_x(const void* a, const void* b) {
  const double x = ((const double*)a)[0], y = ((const double*)b)[0];
  return (x > y) - (x < y);
}

int sweep_export_plot(const char* db, const char* path, const char* x, const char* y, const char* by, char* err,
                      size_t errsz) {
  if (is_database(db, path, err, errsz)) return -1;
  Rows r;
  if (rows_read(db, &r, err, errsz)) return -1;
  int cx = column(&r, x, err, errsz), cy = cx < 0 ? -1 : column(&r, y, err, errsz);
  int cz = cy < 0 || !by ? -1 : column(&r, by, err, errsz);
  if (cx < 0 || cy < 0 || (by && cz < 0)) {
    rows_free(&r);
    return -1;
  }
  if (r.nrow == 0) {
    snprintf(err, errsz, "%s: no recorded run to plot", db);
    rows_free(&r);
    return -1;
  }
  // the groups: the distinct values of Z in order of appearance (one group without --by)
  enum { MAXGROUP = 24 };
  double zval[MAXGROUP];
  int ng = 0;
  for (long i = 0; i < r.nrow && cz >= 0; i++) {
    const double z = r.v[i * r.ncol + cz];
    int k = 0;
    while (k < ng && !(zval[k] == z || (isnan(z) && isnan(zval[k])))) k++;
    if (k == ng) {
      if (ng == MAXGROUP) {
        snprintf(err, errsz, "--by %s has more than %d values: choose a coarser grouping", by, MAXGROUP);
        rows_free(&r);
        return -1;
      }
      zval[ng++] = z;
    }
  }
  if (cz < 0) ng = 1;
  double* xy = malloc((size_t)r.nrow * 2 * sizeof(double) + 1);
  double* xs = malloc((size_t)r.nrow * sizeof(double) + 1);
  double* ys = malloc((size_t)r.nrow * sizeof(double) + 1);
  sprSeries series[MAXGROUP];
  char names[MAXGROUP][96];
  int rc = -1;
  if (!xy || !xs || !ys) {
    snprintf(err, errsz, "out of memory");
    goto done;
  }
  long off = 0;
  for (int g = 0; g < ng; g++) {
    long n = 0;
    for (long i = 0; i < r.nrow; i++) {
      const double z = cz >= 0 ? r.v[i * r.ncol + cz] : 0;
      if (cz >= 0 && !(z == zval[g] || (isnan(z) && isnan(zval[g])))) continue;
      xy[2 * n] = r.v[i * r.ncol + cx];
      xy[2 * n + 1] = r.v[i * r.ncol + cy];
      n++;
    }
    qsort(xy, (size_t)n, 2 * sizeof(double), by_x); // a line along x
    for (long i = 0; i < n; i++) xs[off + i] = xy[2 * i], ys[off + i] = xy[2 * i + 1];
    if (cz >= 0)
      snprintf(names[g], sizeof names[g], "%s = %g", by, zval[g]);
    else
      snprintf(names[g], sizeof names[g], "%s", y);
    series[g] = (sprSeries){names[g], xs + off, ys + off, (int)n, SPR_SERIES_MARKERS, 0};
    off += n;
  }
  char title[200];
  snprintf(title, sizeof title, "%s against %s", y, x);
  const sprPanel panel = {title, x, y, series, ng};
  rc = cli_plot(path, title, &panel, 1, SPR_FIGURE_SINGLE) ? -1 : 0;
  if (rc && errsz) err[0] = 0; // cli_plot has said why
done:
  free(xy);
  free(xs);
  free(ys);
  rows_free(&r);
  return rc;
}
