/* sprung — robots/csv.h: a small reader for the data/gait CSV files (private to robots/).
 * Lines starting with '#' and blank lines are skipped; the first other line is the header;
 * fields may be quoted ("a, b" and "" for a quote). Every row keeps its line number so errors
 * can name the file and the line. */
#ifndef SPRUNG_ROBOTS_CSV_H
#define SPRUNG_ROBOTS_CSV_H

#include <stddef.h>

typedef struct SprCsv {
  char* path;
  int ncol;
  char** col;   // header names (ncol)
  int nrow;
  char** cell;  // row-major (nrow x ncol)
  int* line;    // line number of each row in the file (nrow)
  int header_line;
} SprCsv;

// Read a whole file. 0 on success; -1 with "PATH: ..." or "PATH:LINE: ..." in err.
int spr__csv_read(const char* path, SprCsv* out, char* err, size_t errsz);
void spr__csv_free(SprCsv* c);
// Index of a header column, or -1.
int spr__csv_col(const SprCsv* c, const char* name);
// The text of a cell.
const char* spr__csv_text(const SprCsv* c, int row, int col);
// Parse a cell as a finite number; -1 with "PATH:LINE: column 'NAME': 'TEXT' is not a number".
int spr__csv_num(const SprCsv* c, int row, int col, double* v, char* err, size_t errsz);

#endif
