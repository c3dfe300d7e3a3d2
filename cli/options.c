/* sprung — cli/options.c: the parser and the help printer behind every command's option table
 * (options.h). */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "options.h"

// help layout: option and value in the first 28 columns, text wrapped at 100
enum { HELP_COL = 28, HELP_WIDTH = 100, MAX_NAMES = 256 };

// ---------------------------------------------------------------- names: lists and suggestions

int cli_edit_distance(const char* a, const char* b) {
  // optimal string alignment distance over three rows of the table (no allocation)
  int n = (int)strnlen(a, 64), m = (int)strnlen(b, 64);
  int r0[65], r1[65], r2[65];
  int *pp = r0, *p = r1, *c = r2;
  for (int j = 0; j <= m; j++) p[j] = j;
  for (int i = 1; i <= n; i++) {
    c[0] = i;
    for (int j = 1; j <= m; j++) {
      int cost = a[i - 1] != b[j - 1];
      int v = p[j - 1] + cost;
      if (p[j] + 1 < v) v = p[j] + 1;
      if (c[j - 1] + 1 < v) v = c[j - 1] + 1;
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] && pp[j - 2] + 1 < v) v = pp[j - 2] + 1;
      c[j] = v;
    }
    int* t = pp;
    pp = p;
    p = c;
    c = t;
  }
  return p[m];
}

static const char* undash(const char* s) {
  while (*s == '-') s++;
  return s;
}

const char* cli_nearest(const char* typo, const char* const* names, int n) {
  const char* t = undash(typo);
  const size_t len = strlen(t);
  // a slip per four characters, at least one, at most three
  int best = (int)(len / 4), pick = -1;
  if (best < 1) best = 1;
  if (best > 3) best = 3;
  for (int i = 0; i < n; i++) {
    int d = cli_edit_distance(t, undash(names[i]));
    if (d <= best && (pick < 0 || d < best)) best = d, pick = i;
  }
  if (pick >= 0 || len < 3) return pick >= 0 ? names[pick] : NULL;
  // else an abbreviation of exactly one name
  for (int i = 0; i < n; i++)
    if (!strncmp(t, undash(names[i]), len)) {
      if (pick >= 0) return NULL;
      pick = i;
    }
  return pick >= 0 ? names[pick] : NULL;
}

const char* cli_name_list(char* buf, size_t size, CliNameAt name_at, const void* ctx, int n) {
  size_t len = 0;
  buf[0] = 0;
  int shown = 0;
  for (; shown < n && shown < 20; shown++) {
    const char* s = name_at(ctx, shown);
    size_t need = strlen(s) + 2;
    if (len + need + 24 >= size) break; // keep room for "and N more"
    len += (size_t)snprintf(buf + len, size - len, "%s%s", shown ? ", " : "", s);
  }
  if (shown < n) snprintf(buf + len, size - len, "%sand %d more", shown ? " " : "", n - shown);
  return buf;
}

static const char* choice_at(const void* ctx, int i) {
  const CliChoice* c = ctx;
  for (int k = 0;; c++)
    if (!c->hidden && k++ == i) return c->name;
}

static int choice_count(const CliChoice* c) {
  int n = 0;
  for (; c->name; c++) n += !c->hidden;
  return n;
}

static const char* str_at(const void* ctx, int i) { return ((const char* const*)ctx)[i]; }

// every option name of a table, groups included
static int collect_names(const CliOpt* o, const char** names, int n) {
  for (; o->kind != CLI_OPT_END && n < MAX_NAMES; o++)
    if (o->kind == CLI_OPT_GROUP)
      n = collect_names(o->group, names, n);
    else
      names[n++] = o->name;
  return n;
}

// ---------------------------------------------------------------- help

// text from column col, words wrapped at HELP_WIDTH onto lines indented by indent
static void wrap(FILE* out, const char* text, int col, int indent) {
  int words = 0; // on this line
  for (const char* s = text; *s;) {
    if (*s == '\n' || *s == ' ') {
      if (*s == '\n') {
        fprintf(out, "\n%*s", indent, "");
        col = indent;
        words = 0;
      }
      s++;
      continue;
    }
    const int w = (int)strcspn(s, " \n");
    if (words && col + 1 + w > HELP_WIDTH) {
      fprintf(out, "\n%*s", indent, "");
      col = indent;
      words = 0;
    } else if (words) {
      fputc(' ', out);
      col++;
    }
    fwrite(s, 1, (size_t)w, out);
    col += w;
    s += w;
    words++;
  }
  fputc('\n', out);
}

static void help_row(const CliOpt* o, FILE* out) {
  char head[160], meta[160] = "";
  if (o->meta) {
    snprintf(meta, sizeof meta, "%s", o->meta);
  } else if (o->kind == CLI_OPT_ENUM) {
    size_t len = 0;
    for (const CliChoice* c = o->choices; c->name && len < sizeof meta; c++)
      if (!c->hidden) len += (size_t)snprintf(meta + len, sizeof meta - len, "%s%s", len ? "|" : "", c->name);
  }
  int col = snprintf(head, sizeof head, "  %s%s%s", o->name, meta[0] ? " " : "", meta);
  fputs(head, out);
  if (col < HELP_COL - 1) {
    fprintf(out, "%*s", HELP_COL - col, "");
    col = HELP_COL;
  } else {
    fputs("  ", out);
    col += 2;
  }
  char text[1024];
  snprintf(text, sizeof text, "%s%s%s%s%s", o->help ? o->help : "", o->dflt ? " (default " : "", o->dflt ? o->dflt : "",
           o->dflt ? ")" : "", o->kind == CLI_OPT_LIST ? " (repeatable)" : "");
  wrap(out, text, col, HELP_COL);
}

void cli_help_options(const CliOpt* o, FILE* out) {
  for (; o->kind != CLI_OPT_END; o++) {
    if (o->kind != CLI_OPT_GROUP) {
      help_row(o, out);
      continue;
    }
    cli_help_options(o->group, out);
    if (o->help) {
      fprintf(out, "%*s", HELP_COL, "");
      wrap(out, o->help, HELP_COL, HELP_COL);
    }
  }
}

void cli_help(const CliSpec* spec, FILE* out) {
  fprintf(out, "%s\n", spec->usage);
  if (spec->about) fprintf(out, "\n%s\n", spec->about);
  fputc('\n', out);
  cli_help_options(spec->opts, out);
  if (spec->epilog) fputs(spec->epilog, out);
  if (spec->epilog_fn) spec->epilog_fn(out);
}

// ---------------------------------------------------------------- parsing

static const CliOpt* find(const CliOpt* o, char* base, const char* name, char** obase) {
  for (; o->kind != CLI_OPT_END; o++) {
    if (o->kind == CLI_OPT_GROUP) {
      const CliOpt* g = find(o->group, base + o->off, name, obase);
      if (g) return g;
    } else if (!strcmp(o->name, name)) {
      *obase = base;
      return o;
    }
  }
  return NULL;
}

static int unknown(const CliSpec* spec, const char* name) {
  const char* names[MAX_NAMES + 1];
  int n = collect_names(spec->opts, names, 0);
  names[n++] = "--help";
  const char* near = cli_nearest(name, names, n);
  if (near)
    cli_error("unknown option '%.80s' for %s: did you mean %s? (see `sprung %s --help`)", name, spec->name, near,
              spec->name);
  else
    cli_error("unknown option '%.80s' for %s (see `sprung %s --help`)", name, spec->name, spec->name);
  return CLI_USAGE;
}

// a whole number in [lo, hi]: digits only, an optional '+'
static int whole(const char* v, long lo, long hi, long* out) {
  const char* p = v + (*v == '+');
  int digits = *p != 0;
  for (const char* q = p; *q; q++) digits &= *q >= '0' && *q <= '9';
  if (!digits) return 0;
  errno = 0;
  long n = strtol(p, NULL, 10);
  if (errno == ERANGE || n < lo || n > hi) return 0;
  *out = n;
  return 1;
}

static int out_of_range(const CliOpt* o, double x) {
  return ((o->lim & CLI_GT_LO) && !(x > o->lo)) || ((o->lim & CLI_GE_LO) && !(x >= o->lo)) ||
         ((o->lim & CLI_LE_HI) && !(x <= o->hi)) || ((o->lim & CLI_LT_HI) && !(x < o->hi));
}

static int apply(const CliOpt* o, char* base, const char* v) {
  void* dst = base + o->off;
  switch (o->kind) {
    case CLI_OPT_INT: {
      long n = 0;
      if (!whole(v, (long)o->lo, (long)o->hi, &n)) {
        if (o->why)
          cli_error("%s %s (got '%.64s')", o->name, o->why, v);
        else
          cli_error("%s needs a whole number from %ld to %ld (got '%.64s')", o->name, (long)o->lo, (long)o->hi, v);
        return CLI_USAGE;
      }
      *(int*)dst = (int)n;
      return 0;
    }
    case CLI_OPT_NUMBER: {
      double x;
      if (o->word && !strcmp(v, o->word)) {
        *(double*)dst = o->word_value;
        return 0;
      }
      if (cli_number(o->name, v, o->unit, &x)) return CLI_USAGE;
      if (out_of_range(o, x)) {
        if (o->unit && o->unit[0])
          cli_error("%s %s (got %g %s)", o->name, o->why, x, o->unit);
        else
          cli_error("%s %s (got '%s')", o->name, o->why, v);
        return CLI_USAGE;
      }
      *(double*)dst = x;
      return 0;
    }
    case CLI_OPT_STRING: *(const char**)dst = v; return 0;
    case CLI_OPT_ENUM: {
      for (const CliChoice* c = o->choices; c->name; c++)
        if (!strcmp(c->name, v)) {
          *(int*)dst = c->value;
          return 0;
        }
      char list[512];
      if (o->why)
        cli_error("%s %s (got '%s')", o->name, o->why, v);
      else
        cli_error("%s '%s' is unknown (%s)", o->name, v,
                  cli_name_list(list, sizeof list, choice_at, o->choices, choice_count(o->choices)));
      return CLI_USAGE;
    }
    case CLI_OPT_LIST: {
      int* n = (int*)(base + o->count_off);
      if (*n >= o->max) {
        cli_error("too many %s options (at most %d)", o->name, o->max);
        return CLI_USAGE;
      }
      ((const char**)dst)[(*n)++] = v;
      return 0;
    }
    case CLI_OPT_CUSTOM: return o->parse(o, v, base);
    default: return 0;
  }
}

int cli_parse(const CliSpec* spec, int argc, char** argv, void* vbase) {
  char* base = vbase;
  for (int i = 1; i < argc; i++) {
    const char* a = argv[i];
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      cli_help(spec, stdout);
      return CLI_HELP_SHOWN;
    }
    if (a[0] != '-' || !a[1]) { // a positional argument ("-" too)
      const char** pos = spec->positional ? (const char**)(base + spec->pos_off) : NULL;
      if (!pos) {
        cli_error("unexpected argument '%s' for %s (see `sprung %s --help`)", a, spec->name, spec->name);
        return CLI_USAGE;
      }
      if (*pos) {
        cli_error("unexpected argument '%s' (one %s only)", a, spec->positional);
        return CLI_USAGE;
      }
      *pos = a;
      continue;
    }
    // --name=value: the name is what precedes the first '='
    char name[64];
    const char* eq = a[1] == '-' ? strchr(a, '=') : NULL;
    const size_t len = eq ? (size_t)(eq - a) : strlen(a);
    if (len >= sizeof name) return unknown(spec, a);
    memcpy(name, a, len);
    name[len] = 0;
    char* obase = NULL;
    const CliOpt* o = find(spec->opts, base, name, &obase);
    if (!o) return unknown(spec, name);
    const char* v = NULL;
    if (o->kind == CLI_OPT_FLAG || o->kind == CLI_OPT_UNFLAG) {
      if (eq) {
        cli_error("option %s takes no value (got '%s')", name, eq + 1);
        return CLI_USAGE;
      }
      *(int*)(obase + o->off) = o->kind == CLI_OPT_FLAG;
    } else {
      if (eq) {
        v = eq + 1;
      } else if (i + 1 < argc) {
        v = argv[++i];
      } else {
        cli_error("option %s needs a value", name);
        return CLI_USAGE;
      }
      if (strlen(v) > CLI_MAX_ARG) {
        cli_error("option %s: the value is %zu characters long (at most %d)", name, strlen(v), CLI_MAX_ARG);
        return CLI_USAGE;
      }
      int rc = apply(o, obase, v);
      if (rc) return rc;
    }
    if (o->seen) *(int*)(obase + o->seen - 1) = 1;
  }
  return 0;
}

const char* cli_list_of(char* buf, size_t size, const char* const* names, int n) {
  return cli_name_list(buf, size, str_at, names, n);
}
