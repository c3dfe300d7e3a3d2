/* sprung — csv.h: reading a CSV table (the robots' data files, height-field grids, traces).
 *
 * A line ends at "\n", "\r\n" or a bare "\r"; lines may be of any length. Lines whose first
 * character other than blanks and tabs is '#' are comments (kept, with their line numbers, for
 * readers that give them a meaning, e.g. a trace's model lines); blank lines are skipped. The
 * first other line is the header (unless SPR_CSV_NO_HEADER), the rest are rows, each with as
 * many fields as the header. Fields are separated by commas; blanks around a field are dropped;
 * a field may be quoted ("a, b", with "" for a quote, RFC 4180) but not span lines. Every error
 * names the file and the line, and the column where there is one: "PATH:LINE: column 3 ('x'): ...".
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_CSV_H
#define SPRUNG_CSV_H

#include "base.h"

/// A table read from a CSV file (opaque; free with spr_csv_free).
typedef struct sprCsv sprCsv;

enum {
  SPR_CSV_NO_HEADER = 1, ///< no header line: every line is a row, the first one sets the column count
  /// every cell is a number (as strtod reads it: "nan" and "inf" too): the rows are kept as
  /// doubles (spr_csv_numbers), not as text, and a cell that is no number is an error
  SPR_CSV_NUMBERS = 2,
  SPR_CSV_LINE_END = 4 ///< the last line must end with a line end (without one the file is truncated: an error)
};

/// Read the file at path (flags: SPR_CSV_*). Returns the table, owned by the caller; NULL on
/// failure with the message in err: "PATH: cannot open (REASON)", "PATH:LINE: 3 fields, but the
/// header (line 1) names 4 columns", "PATH:LINE: column 2 ('x'): 'abc' is not a number",
/// "PATH:LINE: unterminated quoted field", "PATH:LINE: contains a NUL byte (not a text file)",
/// "PATH: no header line (the file is empty or all comments)", out of memory, a read error.
SPR_API sprCsv* spr_csv_read(const char* path, int flags, char* err, size_t errsz);
#ifndef SPR_DECLARATIONS_ONLY // binding generators read the declarations without the C library's headers
#include <stdio.h>
/// The same from an open stream (read to its end, not closed); name stands for the file in messages.
SPR_API sprCsv* spr_csv_read_stream(FILE* f, const char* name, int flags, char* err, size_t errsz);
#endif
/// NULL is allowed.
SPR_API void spr_csv_free(sprCsv* c);

/// Columns (the header's fields, or the first row's without a header) and rows.
SPR_API int spr_csv_ncols(const sprCsv* c);
SPR_API long spr_csv_nrows(const sprCsv* c);
/// The header's name of column col (0-based); "" without a header or out of range.
SPR_API const char* spr_csv_column(const sprCsv* c, int col);
/// The first column of that name, or -1.
SPR_API int spr_csv_find(const sprCsv* c, const char* name);
/// The file's line number (1-based) of row (0-based), and of the header (0 without one).
SPR_API long spr_csv_line(const sprCsv* c, long row);
SPR_API long spr_csv_header_line(const sprCsv* c);
/// The text of a cell (unquoted, blanks dropped); NULL with SPR_CSV_NUMBERS or out of range.
SPR_API const char* spr_csv_text(const sprCsv* c, long row, int col);
/// With SPR_CSV_NUMBERS: the cells, row-major (nrows x ncols), owned by the table; else NULL.
SPR_API const double* spr_csv_numbers(const sprCsv* c);
/// A cell as a finite number (either mode). SPR_OK, or SPR_ERR_INVALID with
/// "PATH:LINE: column 'NAME': 'TEXT' is not a number" in err.
SPR_API sprStatus spr_csv_number(const sprCsv* c, long row, int col, double* v, char* err, size_t errsz);
/// The comment lines, in file order: the text of comment i (its line end removed) and, when
/// line is not NULL, its line number.
SPR_API int spr_csv_ncomments(const sprCsv* c);
SPR_API const char* spr_csv_comment(const sprCsv* c, int i, long* line);

#endif
