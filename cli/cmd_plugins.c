/* sprung — cli/cmd_plugins.c: `sprung plugins [NAME] [--json]` lists actuator plugins. */
#include <math.h>
#include <string.h>

#include "cli.h"

void help_plugins(FILE* out) {
  fputs("usage: sprung plugins [NAME] [--json] [--plugin PATH.so ...]\n"
        "\n"
        "Without NAME: every registered actuator plugin with its one-line summary.\n"
        "With NAME: the plugin's parameter table (name, unit, default, allowed range, description).\n"
        "  --json          machine-readable output\n"
        "  --plugin PATH   load a shared-object plugin first\n",
        out);
}


static void json_num(double v) {
  if (isnan(v)) fputs("null", stdout);
  else if (isinf(v)) fputs(v > 0 ? "\"inf\"" : "\"-inf\"", stdout);
  else printf("%.17g", v);
}

static void print_value(double v) {
  if (isnan(v)) printf("%-12s", "(required)");
  else printf("%-12g", v);
}

int cmd_plugins(int argc, char** argv) {
  const char* name = NULL;
  int json = 0;
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--json") == 0) json = 1;
    else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      help_plugins(stdout);
      return CLI_OK;
    } else if (strcmp(argv[i], "--plugin") == 0) {
      const char* path = cli_arg(argc, argv, &i);
      char msg[512];
      if (!path) return CLI_USAGE;
      if (spr_plugin_load(path, NULL, msg, sizeof msg) != SPR_OK) {
        cli_error("--plugin: %s", msg);
        return CLI_FAIL;
      }
    } else if (argv[i][0] == '-') {
      cli_error("unknown option '%s' (see `sprung plugins --help`)", argv[i]);
      return CLI_USAGE;
    } else if (!name) name = argv[i];
    else {
      cli_error("unexpected argument '%s'", argv[i]);
      return CLI_USAGE;
    }
  }
  if (!name) {
    int n = spr_plugin_count();
    if (json) putchar('[');
    for (int i = 0; i < n; i++) {
      const sprActuatorPlugin* p = spr_plugin_at(i);
      if (json) {
        printf("%s{\"name\":", i ? "," : "");
        cli_json_str(stdout, p->name);
        printf(",\"summary\":");
        cli_json_str(stdout, p->summary ? p->summary : "");
        printf(",\"joints\":%d,\"internal_coordinates\":%d,\"states\":%d}", p->njoint, p->ncoord, p->nstate);
      } else {
        printf("%-12s %s\n", p->name, p->summary ? p->summary : "");
      }
    }
    if (json) puts("]");
    return CLI_OK;
  }
  const sprActuatorPlugin* p = spr_plugin_find(name);
  if (!p) {
    cli_error("no plugin named '%s' (see `sprung plugins`)", name);
    return CLI_FAIL;
  }
  if (json) {
    printf("{\"name\":");
    cli_json_str(stdout, p->name);
    printf(",\"summary\":");
    cli_json_str(stdout, p->summary ? p->summary : "");
    printf(",\"joints\":%d,\"internal_coordinates\":%d,\"states\":%d,\"parameters\":[", p->njoint, p->ncoord, p->nstate);
    for (int k = 0; k < p->nparam; k++) {
      const sprParam* q = &p->params[k];
      printf("%s{\"name\":", k ? "," : "");
      cli_json_str(stdout, q->name);
      printf(",\"unit\":");
      cli_json_str(stdout, q->unit);
      printf(",\"default\":");
      json_num(q->dflt);
      printf(",\"min\":");
      json_num(q->min);
      printf(",\"max\":");
      json_num(q->max);
      printf(",\"required\":%s,\"doc\":", isnan(q->dflt) ? "true" : "false");
      cli_json_str(stdout, q->doc);
      putchar('}');
    }
    puts("]}");
    return CLI_OK;
  }
  printf("%s: %s\n", p->name, p->summary ? p->summary : "");
  printf("acts on %d joint%s; %d internal coordinate%s, %d first-order state%s\n\n", p->njoint, p->njoint > 1 ? "s" : "",
         p->ncoord, p->ncoord == 1 ? "" : "s", p->nstate, p->nstate == 1 ? "" : "s");
  printf("%-14s %-18s %-12s %-26s %s\n", "parameter", "unit", "default", "range", "description");
  for (int k = 0; k < p->nparam; k++) {
    const sprParam* q = &p->params[k];
    char range[64];
    snprintf(range, sizeof range, "[%g, %g]", q->min, q->max);
    printf("%-14s %-18s ", q->name, q->unit[0] ? q->unit : "-");
    print_value(q->dflt);
    printf(" %-26s %s\n", range, q->doc);
  }
  return CLI_OK;
}
