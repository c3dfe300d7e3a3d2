/* labels: unit -- the CSV reader (include/sprung/csv.h): the header and the rows with their line
 * numbers, comments and blank lines, quoted fields, "\n", "\r\n" and bare "\r" line ends, lines
 * far longer than any buffer, numbers mode, and errors that name the file, the line and the
 * column. */
#include "fixtures.h"

#include <stdlib.h>

#include "sprung/csv.h"

#define CSV_PATH SPRUNG_BINARY_DIR "/test_csv.csv"

static const char* put(const char* text, size_t n) {
  FILE* f = fopen(CSV_PATH, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(text, 1, n, f), n);
  fclose(f);
  return CSV_PATH;
}
#define PUT(s) put(s, sizeof(s) - 1)

static void expect_error(const char* text, size_t n, int flags, const char* needle) {
  char err[SPR_ERROR_SIZE] = "";
  sprCsv* c = spr_csv_read(put(text, n), flags, err, sizeof err);
  if (c) fail_msg("read '%s' without an error (expected '%s')", text, needle);
  if (!strstr(err, needle)) fail_msg("error '%s' lacks '%s'", err, needle);
}
#define EXPECT_ERROR(s, flags, needle) expect_error(s, sizeof(s) - 1, flags, needle)

static void test_header_rows_comments(void** state) {
  char err[SPR_ERROR_SIZE];
  sprCsv* c = spr_csv_read(PUT("# a comment\n\nname, value ,\"x, y\"\n  # indented comment\n"
                               "first, 1.5, \"say \"\"hi\"\"\"\n   \nsecond,2e3,\n"),
                           0, err, sizeof err);
  if (!c) fail_msg("%s", err);
  assert_int_equal(spr_csv_ncols(c), 3);
  assert_int_equal(spr_csv_nrows(c), 2);
  assert_int_equal(spr_csv_header_line(c), 3);
  assert_string_equal(spr_csv_column(c, 1), "value"); // blanks around a field dropped
  assert_string_equal(spr_csv_column(c, 2), "x, y");
  assert_int_equal(spr_csv_find(c, "x, y"), 2);
  assert_int_equal(spr_csv_find(c, "nope"), -1);
  assert_string_equal(spr_csv_text(c, 0, 2), "say \"hi\"");
  assert_string_equal(spr_csv_text(c, 1, 2), "");
  assert_int_equal(spr_csv_line(c, 0), 5);
  assert_int_equal(spr_csv_line(c, 1), 7);
  double v;
  assert_int_equal(spr_csv_number(c, 1, 1, &v, err, sizeof err), SPR_OK);
  assert_near(v, 2000, 0);
  assert_int_equal(spr_csv_number(c, 0, 0, &v, err, sizeof err), SPR_ERR_INVALID);
  assert_non_null(strstr(err, "test_csv.csv:5: column 'name': 'first' is not a number"));
  assert_int_equal(spr_csv_ncomments(c), 2);
  long line;
  assert_string_equal(spr_csv_comment(c, 0, &line), "# a comment");
  assert_int_equal(line, 1);
  assert_string_equal(spr_csv_comment(c, 1, &line), "  # indented comment");
  assert_int_equal(line, 4);
  assert_null(spr_csv_numbers(c));
  assert_null(spr_csv_text(c, 2, 0)); // out of range
  spr_csv_free(c);
  spr_csv_free(NULL);
}

// "\n", "\r\n" and a bare "\r" each end a line, also mixed; the last line needs no line end
static void test_line_ends(void** state) {
  static const char* const files[] = {"t,x\n0,1\n2,3\n", "t,x\r\n0,1\r\n2,3\r\n", "t,x\r0,1\r2,3\r", "t,x\r0,1\n2,3",
                                      "t,x\r\n\r\n0,1\r2,3"};
  static const long second[] = {3, 3, 3, 3, 4};
  for (int i = 0; i < 5; i++) {
    char err[SPR_ERROR_SIZE];
    sprCsv* c = spr_csv_read(put(files[i], strlen(files[i])), SPR_CSV_NUMBERS, err, sizeof err);
    if (!c) fail_msg("file %d: %s", i, err);
    assert_int_equal(spr_csv_nrows(c), 2);
    assert_int_equal(spr_csv_ncols(c), 2);
    assert_string_equal(spr_csv_column(c, 1), "x"); // no '\r' left in a name
    const double* v = spr_csv_numbers(c);
    assert_near(v[3], 3, 0);
    assert_int_equal(spr_csv_line(c, 1), second[i]);
    spr_csv_free(c);
  }
  // SPR_CSV_LINE_END: a last line without one is a truncated file
  EXPECT_ERROR("t,x\n0,1\n2,", SPR_CSV_NUMBERS | SPR_CSV_LINE_END, "test_csv.csv:3: the last line has no line end");
}

// no line is cut: a 300 000-character cell and a row of 20 000 columns read whole
static void test_long_lines(void** state) {
  const size_t n = 300000;
  char* text = malloc(n + 64);
  assert_non_null(text);
  size_t k = (size_t)sprintf(text, "name,value\n");
  memset(text + k, 'a', n);
  k += n;
  k += (size_t)sprintf(text + k, ",1\n");
  char err[SPR_ERROR_SIZE];
  sprCsv* c = spr_csv_read(put(text, k), 0, err, sizeof err);
  if (!c) fail_msg("%s", err);
  assert_int_equal(strlen(spr_csv_text(c, 0, 0)), n);
  assert_string_equal(spr_csv_text(c, 0, 1), "1");
  spr_csv_free(c);
  const int ncol = 20000;
  char* wide = malloc((size_t)ncol * 16);
  assert_non_null(wide);
  k = 0;
  for (int r = 0; r < 2; r++)
    for (int i = 0; i < ncol; i++) k += (size_t)sprintf(wide + k, "%d%c", r ? i : -i, i + 1 < ncol ? ',' : '\n');
  c = spr_csv_read(put(wide, k), SPR_CSV_NO_HEADER | SPR_CSV_NUMBERS, err, sizeof err);
  if (!c) fail_msg("%s", err);
  assert_int_equal(spr_csv_ncols(c), ncol);
  assert_int_equal(spr_csv_nrows(c), 2);
  assert_near(spr_csv_numbers(c)[2 * ncol - 1], ncol - 1, 0);
  assert_string_equal(spr_csv_column(c, 0), ""); // no header
  spr_csv_free(c);
  free(wide);
  free(text);
}

static void test_numbers(void** state) {
  char err[SPR_ERROR_SIZE];
  sprCsv* c = spr_csv_read(PUT("t, a ,b\n0, 1e-300 ,-0\n1,nan,inf\n"), SPR_CSV_NUMBERS, err, sizeof err);
  if (!c) fail_msg("%s", err);
  const double* v = spr_csv_numbers(c);
  assert_true(v[1] == 1e-300);
  assert_true(v[2] == 0 && signbit(v[2]));
  assert_true(isnan(v[4]) && isinf(v[5])); // read; a caller that needs finite cells says so
  assert_null(spr_csv_text(c, 0, 0));
  double x;
  assert_int_equal(spr_csv_number(c, 0, 1, &x, err, sizeof err), SPR_OK);
  assert_true(x == 1e-300);
  assert_int_equal(spr_csv_number(c, 1, 1, &x, err, sizeof err), SPR_ERR_INVALID);
  assert_non_null(strstr(err, "test_csv.csv:3: column 'a': 'nan' is not a number"));
  spr_csv_free(c);
}

// every error names the file, the line and, where there is one, the column
static void test_errors(void** state) {
  EXPECT_ERROR("a,b\n1,2\n3,4,5\n", 0, "test_csv.csv:3: 3 fields, but the header (line 1) names 2 columns");
  EXPECT_ERROR("a,b\n1,2\n3\n", SPR_CSV_NUMBERS, "test_csv.csv:3: 1 fields, but the header (line 1) names 2 columns");
  EXPECT_ERROR("a,b\n1,2\n3,x4\n", SPR_CSV_NUMBERS, "test_csv.csv:3: column 2 ('b'): 'x4' is not a number");
  EXPECT_ERROR("a,b\n1,\n", SPR_CSV_NUMBERS, "test_csv.csv:2: column 2 ('b'): empty cell");
  EXPECT_ERROR("0,0\n0,abc\n", SPR_CSV_NO_HEADER | SPR_CSV_NUMBERS, "test_csv.csv:2: column 2: 'abc' is not a number");
  EXPECT_ERROR("# grid\n0,0,0\n0,0\n", SPR_CSV_NO_HEADER | SPR_CSV_NUMBERS,
               "test_csv.csv:3: row has 2 cells, but the first row (line 2) has 3");
  EXPECT_ERROR("a,b\n\"open,2\n", 0, "test_csv.csv:2: unterminated quoted field");
  EXPECT_ERROR("a,b\n1,\0002\n", 0, "test_csv.csv:2: contains a NUL byte");
  EXPECT_ERROR("# only comments\n\n", 0, "test_csv.csv: no header line");
  EXPECT_ERROR("", 0, "no header line (the file is empty");
  char err[SPR_ERROR_SIZE];
  assert_null(spr_csv_read(SPRUNG_BINARY_DIR "/no/such/file.csv", 0, err, sizeof err));
  assert_non_null(strstr(err, "file.csv: cannot open ("));
  // a header only, and a grid without rows: tables with no rows, not errors
  sprCsv* c = spr_csv_read(PUT("a,b\n"), 0, err, sizeof err);
  assert_non_null(c);
  assert_int_equal(spr_csv_nrows(c), 0);
  spr_csv_free(c);
  c = spr_csv_read(PUT("# nothing\n"), SPR_CSV_NO_HEADER, err, sizeof err);
  assert_non_null(c);
  assert_int_equal(spr_csv_nrows(c), 0);
  assert_int_equal(spr_csv_ncols(c), 0);
  spr_csv_free(c);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_header_rows_comments),
      cmocka_unit_test(test_line_ends),
      cmocka_unit_test(test_long_lines),
      cmocka_unit_test(test_numbers),
      cmocka_unit_test(test_errors),
  };
  int rc = cmocka_run_group_tests(tests, NULL, NULL);
  remove(CSV_PATH);
  return rc;
}
