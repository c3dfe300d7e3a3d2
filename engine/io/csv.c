/* sprung — engine/io/csv.c: the one CSV reader (include/sprung/csv.h). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sprung/csv.h"
#include "util.h"

struct sprCsv {
  char* name; // the file, for messages
  int flags, ncol;
  char** col;     // header names (ncol; NULL without a header)
  long nrow, cap; // rows and the room for them
  char** cell;    // text cells, row-major (text mode)
  double* num;    // numbers, row-major (SPR_CSV_NUMBERS)
  long* line;     // the file line of each row
  long header_line;
  int ncomment, comment_cap;
  char** comment;
  long* comment_line;
};

// one line of the file: a growing buffer, so no line is ever cut
typedef struct {
  char* s;
  size_t n, cap;
  int nul, ended; // the line holds a NUL byte; it ended with a line end (not end of file)
} Line;

// read the next line (a line ends at \n, \r\n or a bare \r), or up to a NUL byte; 0 at end of
// file, -1 out of memory
static int read_line(FILE* f, Line* L) {
  L->n = 0;
  L->nul = L->ended = 0;
  int c;
  while ((c = getc(f)) != EOF) {
    if (c == '\n' || c == '\r') {
      if (c == '\r') {
        int d = getc(f);
        if (d != '\n' && d != EOF) ungetc(d, f);
      }
      L->ended = 1;
      break;
    }
    if (L->n + 1 >= L->cap) {
      size_t cap = L->cap ? 2 * L->cap : 256;
      char* s = realloc(L->s, cap);
      if (!s) return -1;
      L->s = s;
      L->cap = cap;
    }
    L->s[L->n++] = (char)c;
    if (c == 0) { // an error: stop here (/dev/zero would be one endless line)
      L->nul = 1;
      break;
    }
  }
  if (c == EOF && L->n == 0) return 0;
  if (!L->s && !(L->s = malloc(L->cap = 16))) return -1; // an empty line before any text
  L->s[L->n] = 0;
  return 1;
}

// Split a line into fields in place (quotes removed, blanks around unquoted fields dropped):
// the fields' starts go to *fields (grown as needed). The count, -1 for an unterminated
// quote, -2 out of memory.
static int split(char* s, char*** fields, int* cap) {
  int n = 0;
  char* p = s;
  for (;;) {
    while (*p == ' ' || *p == '\t') p++;
    char* start = p;
    char* w = p;
    if (*p == '"') {
      p++;
      for (;;) {
        if (!*p) return -1;
        if (*p == '"' && p[1] == '"') {
          *w++ = '"';
          p += 2;
        } else if (*p == '"') {
          p++;
          break;
        } else {
          *w++ = *p++;
        }
      }
      while (*p && *p != ',') p++; // text between the closing quote and the comma is dropped
    } else {
      while (*p && *p != ',') *w++ = *p++;
      while (w > start && (w[-1] == ' ' || w[-1] == '\t')) w--;
    }
    if (n == *cap) {
      int nc = *cap ? 2 * *cap : 16;
      char** g = realloc(*fields, (size_t)nc * sizeof *g);
      if (!g) return -2;
      *fields = g;
      *cap = nc;
    }
    (*fields)[n++] = start;
    const int more = *p == ',';
    *w = 0; // after reading *p: w never passes p, and may sit on the comma
    if (!more) break;
    p++;
  }
  return n;
}

static int add_comment(sprCsv* c, const char* s, long line) {
  if (c->ncomment == c->comment_cap) {
    int nc = c->comment_cap ? 2 * c->comment_cap : 16;
    char** t = realloc(c->comment, (size_t)nc * sizeof *t);
    if (t) c->comment = t;
    long* l = realloc(c->comment_line, (size_t)nc * sizeof *l);
    if (l) c->comment_line = l;
    if (!t || !l) return -1;
    c->comment_cap = nc;
  }
  if (!(c->comment[c->ncomment] = spr__strdup(s))) return -1;
  c->comment_line[c->ncomment++] = line;
  return 0;
}

// "column 3 ('x')" or, without a header, "column 3"
static void column_label(const sprCsv* c, int k, char* out, size_t n) {
  if (c->col)
    snprintf(out, n, "column %d ('%s')", k + 1, c->col[k]);
  else
    snprintf(out, n, "column %d", k + 1);
}

// a row of fields into the table; -1 with the message in err
static int add_row(sprCsv* c, char** f, int n, const char* name, long line, char* err, size_t errsz) {
  if (n != c->ncol) {
    if (c->col)
      spr__err(err, errsz, "%s:%ld: %d fields, but the header (line %ld) names %d columns", name, line, n,
               c->header_line, c->ncol);
    else
      spr__err(err, errsz, "%s:%ld: row has %d cells, but the first row (line %ld) has %d", name, line, n,
               c->nrow ? c->line[0] : line, c->ncol);
    return -1;
  }
  if (c->nrow == c->cap) {
    long cap = c->cap ? 2 * c->cap : 64;
    size_t cells = (size_t)cap * (size_t)c->ncol;
    long* l = realloc(c->line, (size_t)cap * sizeof *l);
    if (l) c->line = l;
    int ok = l != NULL;
    if (ok && (c->flags & SPR_CSV_NUMBERS)) {
      double* v = realloc(c->num, cells * sizeof *v);
      if (v) c->num = v;
      ok = v != NULL;
    } else if (ok) {
      char** t = realloc(c->cell, cells * sizeof *t);
      if (t) c->cell = t;
      ok = t != NULL;
    }
    if (!ok) {
      spr__err(err, errsz, "%s: out of memory", name);
      return -1;
    }
    c->cap = cap;
  }
  size_t base = (size_t)c->nrow * (size_t)c->ncol;
  if (c->flags & SPR_CSV_NUMBERS) {
    for (int k = 0; k < n; k++) {
      char* end;
      double x = strtod(f[k], &end);
      if (!*f[k] || end == f[k] || *end) {
        char lab[300];
        column_label(c, k, lab, sizeof lab);
        if (!*f[k])
          spr__err(err, errsz, "%s:%ld: %s: empty cell", name, line, lab);
        else
          spr__err(err, errsz, "%s:%ld: %s: '%.64s' is not a number", name, line, lab, f[k]);
        return -1;
      }
      c->num[base + (size_t)k] = x;
    }
  } else {
    for (int k = 0; k < n; k++) {
      if (!(c->cell[base + (size_t)k] = spr__strdup(f[k]))) {
        for (int i = 0; i < k; i++) free(c->cell[base + (size_t)i]);
        spr__err(err, errsz, "%s: out of memory", name);
        return -1;
      }
    }
  }
  c->line[c->nrow++] = line;
  return 0;
}

sprCsv* spr_csv_read_stream(FILE* fp, const char* name, int flags, char* err, size_t errsz) {
  if (!name) name = "(stream)";
  sprCsv* c = calloc(1, sizeof *c);
  if (!c) {
    spr__err(err, errsz, "%s: out of memory", name);
    return NULL;
  }
  c->flags = flags;
  c->ncol = -1;
  if (!(c->name = spr__strdup(name))) {
    free(c);
    spr__err(err, errsz, "%s: out of memory", name);
    return NULL;
  }
  Line L = {0};
  char** f = NULL;
  int fcap = 0, r, bad = 0;
  long line = 0;
  while (!bad && (r = read_line(fp, &L)) != 0) {
    if (r < 0) {
      spr__err(err, errsz, "%s: out of memory", name);
      bad = 1;
      break;
    }
    line++;
    if (L.nul) {
      spr__err(err, errsz, "%s:%ld: contains a NUL byte (not a text file)", name, line);
      bad = 1;
      break;
    }
    if (!L.ended && (flags & SPR_CSV_LINE_END)) { // the last line, cut short
      spr__err(err, errsz, "%s:%ld: the last line has no line end (a truncated file?)", name, line);
      bad = 1;
      break;
    }
    const char* s = L.s;
    while (*s == ' ' || *s == '\t') s++;
    if (!*s) continue; // blank
    if (*s == '#') {
      if (add_comment(c, L.s, line)) {
        spr__err(err, errsz, "%s: out of memory", name);
        bad = 1;
      }
      continue;
    }
    int n = split(L.s, &f, &fcap);
    if (n < 0) {
      if (n == -1)
        spr__err(err, errsz, "%s:%ld: unterminated quoted field", name, line);
      else
        spr__err(err, errsz, "%s: out of memory", name);
      bad = 1;
    } else if (c->ncol < 0 && !(flags & SPR_CSV_NO_HEADER)) {
      c->ncol = n;
      c->header_line = line;
      if (!(c->col = calloc((size_t)n, sizeof *c->col))) bad = 1;
      for (int k = 0; k < n && !bad; k++)
        if (!(c->col[k] = spr__strdup(f[k]))) bad = 1;
      if (bad) spr__err(err, errsz, "%s: out of memory", name);
    } else {
      if (c->ncol < 0) c->ncol = n; // the first row sets the count
      bad = add_row(c, f, n, name, line, err, errsz) != 0;
    }
  }
  if (!bad && ferror(fp)) {
    spr__err(err, errsz, "%s: read error", name);
    bad = 1;
  }
  if (!bad && !c->col && !(flags & SPR_CSV_NO_HEADER)) {
    spr__err(err, errsz, "%s: no header line (the file is empty or all comments)", name);
    bad = 1;
  }
  free(L.s);
  free(f);
  if (c->ncol < 0) c->ncol = 0;
  if (bad) {
    spr_csv_free(c);
    return NULL;
  }
  return c;
}

sprCsv* spr_csv_read(const char* path, int flags, char* err, size_t errsz) {
  FILE* fp = path ? fopen(path, "r") : NULL;
  if (!fp) {
    spr__err(err, errsz, "%s: cannot open (%s)", path ? path : "(null)", path ? strerror(errno) : "no file name");
    return NULL;
  }
  sprCsv* c = spr_csv_read_stream(fp, path, flags, err, errsz);
  fclose(fp);
  return c;
}

void spr_csv_free(sprCsv* c) {
  if (!c) return;
  if (c->col)
    for (int i = 0; i < c->ncol; i++) free(c->col[i]);
  if (c->cell)
    for (size_t i = 0; i < (size_t)c->nrow * (size_t)c->ncol; i++) free(c->cell[i]);
  for (int i = 0; i < c->ncomment; i++) free(c->comment[i]);
  free(c->col);
  free(c->cell);
  free(c->num);
  free(c->line);
  free(c->comment);
  free(c->comment_line);
  free(c->name);
  free(c);
}

int spr_csv_ncols(const sprCsv* c) { return c ? c->ncol : 0; }
long spr_csv_nrows(const sprCsv* c) { return c ? c->nrow : 0; }

const char* spr_csv_column(const sprCsv* c, int col) {
  return c && c->col && col >= 0 && col < c->ncol ? c->col[col] : "";
}

int spr_csv_find(const sprCsv* c, const char* name) {
  if (!c || !c->col || !name) return -1;
  for (int i = 0; i < c->ncol; i++)
    if (!strcmp(c->col[i], name)) return i;
  return -1;
}

long spr_csv_line(const sprCsv* c, long row) { return c && row >= 0 && row < c->nrow ? c->line[row] : 0; }
long spr_csv_header_line(const sprCsv* c) { return c ? c->header_line : 0; }

const char* spr_csv_text(const sprCsv* c, long row, int col) {
  if (!c || !c->cell || row < 0 || row >= c->nrow || col < 0 || col >= c->ncol) return NULL;
  return c->cell[(size_t)row * (size_t)c->ncol + (size_t)col];
}

const double* spr_csv_numbers(const sprCsv* c) { return c && (c->flags & SPR_CSV_NUMBERS) ? c->num : NULL; }

sprStatus spr_csv_number(const sprCsv* c, long row, int col, double* v, char* err, size_t errsz) {
  if (!c || !v || row < 0 || row >= c->nrow || col < 0 || col >= c->ncol) {
    spr__err(err, errsz, "spr_csv_number: no cell at row %ld, column %d", row, col);
    return SPR_ERR_INVALID;
  }
  char text[32];
  const char* t = spr_csv_text(c, row, col);
  double x = NAN;
  int ok = 0;
  if (c->num) {
    x = c->num[(size_t)row * (size_t)c->ncol + (size_t)col];
    snprintf(text, sizeof text, "%g", x);
    t = text;
    ok = isfinite(x);
  } else {
    char* end = NULL;
    x = strtod(t, &end);
    ok = *t && end != t && !*end && isfinite(x);
  }
  if (!ok) {
    spr__err(err, errsz, "%s:%ld: column '%s': '%s' is not a number", c->name, c->line[row], spr_csv_column(c, col), t);
    return SPR_ERR_INVALID;
  }
  *v = x;
  return SPR_OK;
}

int spr_csv_ncomments(const sprCsv* c) { return c ? c->ncomment : 0; }

const char* spr_csv_comment(const sprCsv* c, int i, long* line) {
  if (!c || i < 0 || i >= c->ncomment) return NULL;
  if (line) *line = c->comment_line[i];
  return c->comment[i];
}
