/* labels: unit;cli */
/* sprung tests — test_cli_options.c: the CLI's table-driven option parser (cli/options.c):
 * both value forms, kinds, limits, groups, suggestions, name lists and the generated help. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "cli.h"
#include "options.h"

typedef struct {
  int level;
  double tol;
} Inner;

typedef struct {
  const char* in;
  int flag, on, count, mode, have_height, nitem;
  double height, speed;
  const char* name;
  const char* item[3];
  Inner inner;
} Args;

static const CliChoice kModes[] = {{"fast", 1, 0}, {"slow", 2, 0}, {"1", 1, 1}, {NULL, 0, 0}};

static const CliOpt kInner[] = {{.name = "--level",
                                 .kind = CLI_OPT_INT,
                                 .off = offsetof(Inner, level),
                                 .meta = "N",
                                 .lo = 0,
                                 .hi = 9,
                                 .help = "a level"},
                                {.name = "--tol",
                                 .kind = CLI_OPT_NUMBER,
                                 .off = offsetof(Inner, tol),
                                 .meta = "X",
                                 .lim = CLI_GT_LO,
                                 .why = "must be positive",
                                 .help = "a tolerance"},
                                {.name = NULL}};

#define OFF(m) offsetof(Args, m)
static const CliOpt kOpts[] = {
    {.name = "--flag", .kind = CLI_OPT_FLAG, .off = OFF(flag), .help = "a flag"},
    {.name = "--no-on", .kind = CLI_OPT_UNFLAG, .off = OFF(on), .help = "clears on"},
    {.name = "--count", .kind = CLI_OPT_INT, .off = OFF(count), .meta = "N", .lo = 1, .hi = 16, .help = "a count"},
    {.name = "--height",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(height),
     .seen = CLI_SEEN(Args, have_height),
     .meta = "H",
     .unit = "m",
     .lim = CLI_GE_LO | CLI_LE_HI,
     .lo = 0,
     .hi = 5,
     .why = "must be between 0 and 5 m",
     .help = "a height",
     .dflt = "none"},
    {.name = "--speed",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(speed),
     .meta = "V|inf",
     .unit = "m/s",
     .word = "inf",
     .word_value = 1e300,
     .help = "a speed"},
    {.name = "--name", .kind = CLI_OPT_STRING, .off = OFF(name), .meta = "S", .help = "a name"},
    {.name = "--mode", .kind = CLI_OPT_ENUM, .off = OFF(mode), .choices = kModes, .help = "a mode"},
    {.name = "--item",
     .kind = CLI_OPT_LIST,
     .off = OFF(item),
     .count_off = OFF(nitem),
     .max = 3,
     .meta = "X",
     .help = "an item"},
    {.kind = CLI_OPT_GROUP, .group = kInner, .off = OFF(inner), .help = "(the inner group)"},
    {.name = NULL}};
#undef OFF

static const CliSpec kSpec = {.name = "test",
                              .usage = "usage: test IN [options]",
                              .opts = kOpts,
                              .positional = "input",
                              .pos_off = offsetof(Args, in)};

// parse a NULL-terminated argument list (argv[0] is the command)
static int parse(Args* a, ...) {
  char* argv[32] = {"test"};
  int argc = 1;
  va_list ap;
  va_start(ap, a);
  for (char* s; argc < 31 && (s = va_arg(ap, char*));) argv[argc++] = s;
  va_end(ap);
  memset(a, 0, sizeof *a);
  a->on = 1;
  return cli_parse(&kSpec, argc, argv, a);
}

static void test_kinds(void** state) {
  (void)state;
  Args a;
  assert_int_equal(parse(&a, "in.txt", "--flag", "--no-on", "--count", "4", "--height", "15cm", "--name", "x", "--mode",
                         "slow", "--item", "a", "--item=b", "--level", "3", "--tol=1e-6", NULL),
                   0);
  assert_string_equal(a.in, "in.txt");
  assert_int_equal(a.flag, 1);
  assert_int_equal(a.on, 0);
  assert_int_equal(a.count, 4);
  assert_true(a.height == 0.15);
  assert_int_equal(a.have_height, 1);
  assert_string_equal(a.name, "x");
  assert_int_equal(a.mode, 2);
  assert_int_equal(a.nitem, 2);
  assert_string_equal(a.item[1], "b");
  assert_int_equal(a.inner.level, 3);
  assert_true(a.inner.tol == 1e-6);
  assert_int_equal(parse(&a, "--mode", "1", "--speed", "inf", NULL), 0); // a hidden alias, a word
  assert_int_equal(a.mode, 1);
  assert_true(a.speed == 1e300);
  assert_int_equal(a.have_height, 0);
}

static void test_both_forms(void** state) {
  (void)state;
  Args a, b;
  assert_int_equal(parse(&a, "--height=0.1", "--count=2", "--name=k=v", NULL), 0);
  assert_int_equal(parse(&b, "--height", "0.1", "--count", "2", "--name", "k=v", NULL), 0);
  assert_true(a.height == b.height);
  assert_int_equal(a.count, b.count);
  assert_string_equal(a.name, "k=v"); // only the first '=' separates
  assert_string_equal(a.name, b.name);
  assert_int_equal(parse(&a, "--name=", NULL), 0); // an empty value is a value
  assert_string_equal(a.name, "");
}

static void test_errors(void** state) {
  (void)state;
  Args a;
  char long_value[CLI_MAX_ARG + 2];
  memset(long_value, '1', sizeof long_value - 1);
  long_value[sizeof long_value - 1] = 0;
  assert_int_equal(parse(&a, "--heigth", "0.1", NULL), CLI_USAGE);
  assert_int_equal(parse(&a, "--height", NULL), CLI_USAGE);      // needs a value
  assert_int_equal(parse(&a, "--height", "6", NULL), CLI_USAGE); // out of range
  assert_int_equal(parse(&a, "--height", "1deg", NULL), CLI_USAGE);
  assert_int_equal(parse(&a, "--count", "17", NULL), CLI_USAGE);
  assert_int_equal(parse(&a, "--count", "3abc", NULL), CLI_USAGE);
  assert_int_equal(parse(&a, "--flag=1", NULL), CLI_USAGE);
  assert_int_equal(parse(&a, "--mode", "medium", NULL), CLI_USAGE);
  assert_int_equal(parse(&a, "--tol", "0", NULL), CLI_USAGE);
  assert_int_equal(parse(&a, "--item", "1", "--item", "2", "--item", "3", "--item", "4", NULL), CLI_USAGE);
  assert_int_equal(parse(&a, "one", "two", NULL), CLI_USAGE);
  assert_int_equal(parse(&a, "--name", long_value, NULL), CLI_USAGE);
  long_value[CLI_MAX_ARG] = 0; // exactly the limit is fine
  assert_int_equal(parse(&a, "--name", long_value, NULL), 0);
  assert_int_equal(parse(&a, "--help", NULL), CLI_HELP_SHOWN);
}

static void test_suggestions(void** state) {
  (void)state;
  static const char* const names[] = {"--height", "--help", "--critical", "--t-max", "--stiffness-scale"};
  assert_int_equal(cli_edit_distance("heigth", "height"), 1); // a swap counts 1
  assert_int_equal(cli_edit_distance("", "abc"), 3);
  assert_int_equal(cli_edit_distance("kitten", "sitting"), 3);
  assert_string_equal(cli_nearest("--heigth", names, 5), "--height");
  assert_string_equal(cli_nearest("--stifness-scale", names, 5), "--stiffness-scale");
  assert_string_equal(cli_nearest("--crit", names, 5), "--critical"); // an abbreviation
  assert_null(cli_nearest("--bogus", names, 5));
  assert_null(cli_nearest("--he", names, 5)); // too short to guess between --height and --help
}

static void test_name_list(void** state) {
  (void)state;
  const char* names[25];
  char text[25][8];
  for (int i = 0; i < 25; i++) {
    snprintf(text[i], sizeof text[i], "n%d", i);
    names[i] = text[i];
  }
  char buf[512];
  assert_string_equal(cli_list_of(buf, sizeof buf, names, 3), "n0, n1, n2");
  const char* s = cli_list_of(buf, sizeof buf, names, 25);
  assert_non_null(strstr(s, "n19 and 5 more"));
  assert_null(strstr(s, "n20"));
  // a small buffer still ends in the count of those left out
  s = cli_list_of(buf, 40, names, 25);
  assert_non_null(strstr(s, "more"));
  assert_true(strlen(s) < 40);
}

static void test_help(void** state) {
  (void)state;
  char text[8192] = "";
  FILE* f = fmemopen(text, sizeof text - 1, "w");
  assert_non_null(f);
  cli_help(&kSpec, f);
  fclose(f);
  const char* rows[] = {"  --flag ",   "  --no-on ",          "  --count N ", "  --height H ", "  --speed V|inf ",
                        "  --name S ", "  --mode fast|slow ", "  --item X ",  "  --level N ",  "  --tol X "};
  for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) assert_non_null(strstr(text, rows[i]));
  assert_null(strstr(text, "|1")); // hidden choices are not shown
  assert_non_null(strstr(text, "(default none)"));
  assert_non_null(strstr(text, "(repeatable)"));
  assert_non_null(strstr(text, "(the inner group)"));
  for (const char* line = text; *line; line = strchr(line, '\n') + 1) { // wrapped at 100 columns
    assert_true(strcspn(line, "\n") <= 100);
    if (!strchr(line, '\n')) break;
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_kinds),       cmocka_unit_test(test_both_forms), cmocka_unit_test(test_errors),
      cmocka_unit_test(test_suggestions), cmocka_unit_test(test_name_list),  cmocka_unit_test(test_help),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
