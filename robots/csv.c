/* sprung — robots/csv.c: the CSV reader of robots/csv.h. */
#include "csv.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char* dup_n(const char* s, size_t n) {
  char* o = malloc(n + 1);
  if (o) {
    memcpy(o, s, n);
    o[n] = 0;
  }
  return o;
}

// split one line into fields; returns the count or -1 (unterminated quote / out of memory)
static int split(const char* line, char*** out) {
  int n = 0, cap = 16;
  char** f = malloc((size_t)cap * sizeof *f);
  size_t len = strlen(line);
  char* buf = malloc(len + 1);
  if (!f || !buf) {
    free(f);
    free(buf);
    return -1;
  }
  const char* p = line;
  for (;;) {
    size_t k = 0;
    while (*p == ' ' || *p == '\t') p++;
    if (*p == '"') {
      p++;
      for (;;) {
        if (!*p) {
          for (int i = 0; i < n; i++) free(f[i]);
          free(f);
          free(buf);
          return -1;
        }
        if (*p == '"' && p[1] == '"') {
          buf[k++] = '"';
          p += 2;
        } else if (*p == '"') {
          p++;
          break;
        } else {
          buf[k++] = *p++;
        }
      }
      while (*p && *p != ',') p++;
    } else {
      while (*p && *p != ',') buf[k++] = *p++;
      while (k > 0 && (buf[k - 1] == ' ' || buf[k - 1] == '\t')) k--;
    }
    if (n == cap) {
      cap *= 2;
      char** g = realloc(f, (size_t)cap * sizeof *f);
      if (!g) {
        for (int i = 0; i < n; i++) free(f[i]);
        free(f);
        free(buf);
        return -1;
      }
      f = g;
    }
    f[n++] = dup_n(buf, k);
    if (*p != ',') break;
    p++;
  }
  free(buf);
  *out = f;
  return n;
}

int spr__csv_read(const char* path, SprCsv* c, char* err, size_t errsz) {
  memset(c, 0, sizeof *c);
  FILE* fp = fopen(path, "r");
  if (!fp) {
    snprintf(err, errsz, "%s: cannot open (%s)", path, strerror(errno));
    return -1;
  }
  c->path = dup_n(path, strlen(path));
  char line[8192];
  int lineno = 0, cap = 0;
  while (fgets(line, sizeof line, fp)) {
    lineno++;
    size_t len = strlen(line);
    if (len == sizeof line - 1 && line[len - 1] != '\n') {
      snprintf(err, errsz, "%s:%d: line too long", path, lineno);
      goto fail;
    }
    while (len > 0 && (line[len - 1] == '\n' || line[len - 1] == '\r')) line[--len] = 0;
    const char* s = line;
    while (*s == ' ' || *s == '\t') s++;
    if (!*s || *s == '#') continue;
    char** f = NULL;
    int n = split(line, &f);
    if (n < 0) {
      snprintf(err, errsz, "%s:%d: unterminated quoted field", path, lineno);
      goto fail;
    }
    if (!c->col) {
      c->col = f;
      c->ncol = n;
      c->header_line = lineno;
      continue;
    }
    if (n != c->ncol) {
      snprintf(err, errsz, "%s:%d: %d fields, but the header (line %d) names %d columns", path, lineno, n,
               c->header_line, c->ncol);
      for (int i = 0; i < n; i++) free(f[i]);
      free(f);
      goto fail;
    }
    if (c->nrow == cap) {
      cap = cap ? 2 * cap : 64;
      char** cell = realloc(c->cell, (size_t)cap * (size_t)c->ncol * sizeof *cell);
      int* ln = realloc(c->line, (size_t)cap * sizeof *ln);
      if (cell) c->cell = cell;
      if (ln) c->line = ln;
      if (!cell || !ln) {
        for (int i = 0; i < n; i++) free(f[i]);
        free(f);
        snprintf(err, errsz, "%s: out of memory", path);
        goto fail;
      }
    }
    memcpy(c->cell + (size_t)c->nrow * c->ncol, f, (size_t)n * sizeof *f);
    free(f);
    c->line[c->nrow++] = lineno;
  }
  if (ferror(fp)) {
    snprintf(err, errsz, "%s: read error", path);
    goto fail;
  }
  fclose(fp);
  if (!c->col) {
    snprintf(err, errsz, "%s: no header line (the file is empty or all comments)", path);
    spr__csv_free(c);
    return -1;
  }
  return 0;
fail:
  fclose(fp);
  spr__csv_free(c);
  return -1;
}

void spr__csv_free(SprCsv* c) {
  if (!c) return;
  for (int i = 0; i < c->ncol; i++) free(c->col[i]);
  for (size_t i = 0; i < (size_t)c->nrow * c->ncol; i++) free(c->cell[i]);
  free(c->col);
  free(c->cell);
  free(c->line);
  free(c->path);
  memset(c, 0, sizeof *c);
}

int spr__csv_col(const SprCsv* c, const char* name) {
  for (int i = 0; i < c->ncol; i++)
    if (strcmp(c->col[i], name) == 0) return i;
  return -1;
}

const char* spr__csv_text(const SprCsv* c, int row, int col) { return c->cell[(size_t)row * c->ncol + col]; }

int spr__csv_num(const SprCsv* c, int row, int col, double* v, char* err, size_t errsz) {
  const char* t = spr__csv_text(c, row, col);
  char* end = NULL;
  double x = strtod(t, &end);
  if (!*t || end == t || *end || !isfinite(x)) {
    snprintf(err, errsz, "%s:%d: column '%s': '%s' is not a number", c->path, c->line[row], c->col[col], t);
    return -1;
  }
  *v = x;
  return 0;
}
