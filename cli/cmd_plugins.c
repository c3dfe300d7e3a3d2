/* sprung — cli/cmd_plugins.c: `sprung plugins [NAME] [--json]` lists actuator plugins. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "cli.h"

typedef struct {
  const char* name;
  int json;
} PluginsArgs;

// a failed load is a run failure here (exit 1), as before
static int load_plugin(const CliOpt* o, const char* v, void* base) {
  (void)base;
  char msg[512];
  if (spr_plugin_load(v, NULL, msg, sizeof msg) != SPR_OK) {
    cli_error("%s: %s", o->name, msg);
    return CLI_FAIL;
  }
  return 0;
}

static const CliOpt kPluginsOpts[] = {
    {.name = "--json", .kind = CLI_OPT_FLAG, .off = offsetof(PluginsArgs, json), .help = "machine-readable output"},
    {.name = "--plugin", .kind = CLI_OPT_CUSTOM, .parse = load_plugin, .meta = "PATH",
     .help = "load a shared-object plugin first"},
    {.name = NULL}};

static const CliSpec kPlugins = {
    .name = "plugins",
    .usage = "usage: sprung plugins [NAME] [--json] [--plugin PATH.so ...]",
    .about = "Without NAME: every registered actuator plugin with its one-line summary.\n"
             "With NAME: the plugin's parameter table (name, unit, default, allowed range, description).",
    .opts = kPluginsOpts,
    .positional = "plugin name",
    .pos_off = offsetof(PluginsArgs, name),
};

void help_plugins(FILE* out) { cli_help(&kPlugins, out); }

static const char* plugin_name(const void* ctx, int i) {
  (void)ctx;
  return spr_plugin_at(i)->name;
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
  PluginsArgs a = {NULL, 0};
  const int pr = cli_parse(&kPlugins, argc, argv, &a);
  if (pr) return pr == CLI_HELP_SHOWN ? CLI_OK : pr;
  const char* name = a.name;
  const int json = a.json;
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
    char list[1024];
    cli_error("no plugin named '%s' (the plugins: %s; see `sprung plugins`)", name,
              cli_name_list(list, sizeof list, plugin_name, NULL, spr_plugin_count()));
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
