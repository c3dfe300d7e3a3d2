/* sprung — cli/cmd_plugins.c: `sprung plugins [NAME] [--json]` lists actuator plugins. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "cli.h"
#include "json_out.h"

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
    {.name = "--plugin",
     .kind = CLI_OPT_CUSTOM,
     .parse = load_plugin,
     .meta = "PATH",
     .help = "load a shared-object plugin first"},
    {.name = NULL}};

static const CliSpec kPlugins = {
    .name = "plugins",
    .usage = "usage: sprung plugins [NAME] [--json] [--plugin PATH.so ...]",
    .about =
        "Without NAME: every registered actuator plugin with its one-line summary.\n"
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

// a parameter's bound: null when absent (NAN), the strings "inf" / "-inf" for no bound (JSON
// has no infinity), else the number
static void json_bound(cJSON* o, const char* key, double v) {
  if (isinf(v))
    sj_add_str(o, key, v > 0 ? "inf" : "-inf");
  else
    sj_add_num(o, key, v);
}

// one plugin: name, summary, counts and (with params) its parameters; a new object
static cJSON* plugin_json(const sprActuatorPlugin* p, int params) {
  cJSON* o = cJSON_CreateObject();
  sj_add_str(o, "name", p->name);
  sj_add_str(o, "summary", p->summary ? p->summary : "");
  sj_add_int(o, "joints", p->njoint);
  sj_add_int(o, "internal_coordinates", p->ncoord);
  sj_add_int(o, "states", p->nstate);
  if (!params || !o) return o;
  cJSON* ps = sj_add_arr(o, "parameters");
  for (int k = 0; k < p->nparam; k++) {
    const sprParam* q = &p->params[k];
    cJSON* e = sj_add_obj(ps, NULL);
    sj_add_str(e, "name", q->name);
    sj_add_str(e, "unit", q->unit);
    json_bound(e, "default", q->dflt);
    json_bound(e, "min", q->min);
    json_bound(e, "max", q->max);
    sj_add_bool(e, "required", isnan(q->dflt));
    sj_add_str(e, "doc", q->doc);
  }
  return o;
}

// print a document and a line end; CLI_FAIL when out of memory
static int print_json(cJSON* doc) {
  int bad = !doc || sj_write(stdout, doc, 0);
  cJSON_Delete(doc);
  if (bad) {
    cli_error("out of memory writing the plugins' JSON");
    return CLI_FAIL;
  }
  putchar('\n');
  return CLI_OK;
}

static void print_value(double v) {
  if (isnan(v))
    printf("%-12s", "(required)");
  else
    printf("%-12g", v);
}

int cmd_plugins(int argc, char** argv) {
  PluginsArgs a = {NULL, 0};
  const int pr = cli_parse(&kPlugins, argc, argv, &a);
  if (pr) return pr == CLI_HELP_SHOWN ? CLI_OK : pr;
  const char* name = a.name;
  const int json = a.json;
  if (!name) {
    int n = spr_plugin_count();
    cJSON* list = json ? cJSON_CreateArray() : NULL;
    for (int i = 0; i < n; i++) {
      const sprActuatorPlugin* p = spr_plugin_at(i);
      if (json)
        sj_add(list, NULL, plugin_json(p, 0));
      else
        printf("%-12s %s\n", p->name, p->summary ? p->summary : "");
    }
    return json ? print_json(list) : CLI_OK;
  }
  const sprActuatorPlugin* p = spr_plugin_find(name);
  if (!p) {
    char list[1024];
    cli_error("no plugin named '%s' (the plugins: %s; see `sprung plugins`)", name,
              cli_name_list(list, sizeof list, plugin_name, NULL, spr_plugin_count()));
    return CLI_FAIL;
  }
  if (json) { return print_json(plugin_json(p, 1)); }
  printf("%s: %s\n", p->name, p->summary ? p->summary : "");
  printf("acts on %d joint%s; %d internal coordinate%s, %d first-order state%s\n\n", p->njoint,
         p->njoint > 1 ? "s" : "", p->ncoord, p->ncoord == 1 ? "" : "s", p->nstate, p->nstate == 1 ? "" : "s");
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
