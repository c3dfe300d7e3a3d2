/* sprung — cli/options.h: table-driven command-line options. Each command describes its options
 * once, as rows of a table (name, kind, unit, destination, help, default); the same table parses
 * argv and prints --help, so the two cannot disagree. Shared groups (integrator, outputs, model
 * edits) are tables of their own that a command includes with one CLI_OPT_GROUP row. */
#ifndef SPRUNG_CLI_OPTIONS_H
#define SPRUNG_CLI_OPTIONS_H

#include <stddef.h>
#include <stdio.h>

typedef enum {
  CLI_OPT_END = 0, // ends a table
  CLI_OPT_FLAG,    // no value: the int at off becomes 1
  CLI_OPT_UNFLAG,  // no value: the int at off becomes 0 (--no-critical)
  CLI_OPT_INT,     // a whole number in [lo, hi] into an int
  CLI_OPT_NUMBER,  // a double through the unit code (unit), checked against lim/lo/hi
  CLI_OPT_STRING,  // a string (a path, a name): points into argv
  CLI_OPT_ENUM,    // one of choices: its value into an int
  CLI_OPT_LIST,    // repeatable string: appended to the const char* array at off, count at count_off
  CLI_OPT_CUSTOM,  // parse() does it (values with their own syntax)
  CLI_OPT_GROUP,   // the rows of group, whose struct is at off; help: a note after them
} CliOptKind;

// CLI_OPT_NUMBER limits (bits of lim); the message is the row's why
enum { CLI_GT_LO = 1, CLI_GE_LO = 2, CLI_LE_HI = 4, CLI_LT_HI = 8 };

typedef struct {
  const char* name;
  int value;
  int hidden; // accepted, not listed (aliases such as "1" for model I)
} CliChoice;

typedef struct CliOpt CliOpt;
// a CLI_OPT_CUSTOM row's parser: base is the table's struct. 0, or the exit code after an error
typedef int (*CliParseFn)(const CliOpt* o, const char* value, void* base);

struct CliOpt {
  const char* name; // "--height"
  CliOptKind kind;
  size_t off;               // destination: offset in the table's struct
  size_t seen;              // CLI_SEEN(type, member): an int set to 1 when the option is given; 0: none
  const char* meta;         // the value in help ("H", "FILE.csv"); enums: the choices
  const char* help;         // wrapped to the help's width; '\n' breaks a line
  const char* dflt;         // default shown in help, or NULL
  const char* unit;         // NUMBER: the SI unit (see units.h); "" a plain number, NULL any unit
  int lim;                  // NUMBER: CLI_GT_LO ... bits
  double lo, hi;            // NUMBER: the limits; INT: the range
  const char* why;          // NUMBER/INT: "must be ..." when out of range; ENUM: replaces "is unknown (...)"
  const char* word;         // NUMBER: a word accepted instead of a number ("inf", "auto") ...
  double word_value;        // ... and its value (no limits apply)
  const CliChoice* choices; // ENUM: ends with a NULL name
  size_t count_off;         // LIST: offset of the int count
  int max;                  // LIST: capacity of the array
  CliParseFn parse;         // CUSTOM
  const CliOpt* group;      // GROUP
};
#define CLI_SEEN(type, member) (offsetof(type, member) + 1)

typedef struct {
  const char* name;  // "drop", "study seed001": names the command in messages
  const char* usage; // "usage: ..." line(s)
  const char* about; // the paragraph after usage, or NULL
  const CliOpt* opts;
  const char* positional;       // the one positional argument's name in messages ("model file"), or NULL
  size_t pos_off;               // its const char* in the struct
  const char* epilog;           // text after the options, or NULL
  void (*epilog_fn)(FILE* out); // more text after that (lists built at run time), or NULL
} CliSpec;

// cli_parse's result when --help was printed: the command returns CLI_OK
#define CLI_HELP_SHOWN (-1)
/// Parse argv[1..argc) into base by spec: 0; CLI_HELP_SHOWN after --help / -h; or an exit code
/// after an error. Both --name value and --name=value are accepted.
int cli_parse(const CliSpec* spec, int argc, char** argv, void* base);
/// The whole help: usage, about, every row (groups in place), epilog.
void cli_help(const CliSpec* spec, FILE* out);
/// Only the option rows of a table (the studies' overview).
void cli_help_options(const CliOpt* opts, FILE* out);

/// The edit distance of a and b (insertions, deletions, substitutions and swaps of neighbours
/// each count 1), at most 64 characters of each compared.
int cli_edit_distance(const char* a, const char* b);
/// The known name nearest to typo (close enough to be a likely misspelling), or NULL.
const char* cli_nearest(const char* typo, const char* const* names, int n);
/// Known names for a message: name_at(ctx, i) for i < n, comma-separated, at most 20 (then
/// "and N more"); writes into buf and returns it.
typedef const char* (*CliNameAt)(const void* ctx, int i);
const char* cli_name_list(char* buf, size_t size, CliNameAt name_at, const void* ctx, int n);
/// The same for an array of names.
const char* cli_list_of(char* buf, size_t size, const char* const* names, int n);

#endif
