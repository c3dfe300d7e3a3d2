/* sprung — cli/common.c: option helpers shared by the commands. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"

void cli_error(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fputs("sprung: error: ", stderr);
  vfprintf(stderr, fmt, ap);
  fputc('\n', stderr);
  va_end(ap);
}

const char* cli_arg(int argc, char** argv, int* i) {
  if (*i + 1 >= argc) {
    cli_error("option %s needs a value", argv[*i]);
    return NULL;
  }
  return argv[++*i];
}

int cli_number(const char* opt, const char* text, const char* unit, double* out) {
  char msg[256];
  if (spr_parse_quantity(text, unit, out, msg, sizeof msg) != SPR_OK) {
    cli_error("%s: %s", opt, msg);
    return -1;
  }
  return 0;
}

int cli_integrator_option(int argc, char** argv, int* i, CliIntegrator* ci) {
  const char* o = argv[*i];
  if (strcmp(o, "--integrator") && strcmp(o, "--rtol") && strcmp(o, "--atol")) return 0;
  const char* v = cli_arg(argc, argv, i);
  if (!v) return -1;
  if (!strcmp(o, "--integrator")) {
    if (spr_integrator_from_name(v, &ci->integrator) != SPR_OK) {
      cli_error("--integrator '%s' is unknown (" SPR_INTEGRATORS_LIST ")", v);
      return -1;
    }
    return 1;
  }
  double x;
  if (cli_number(o, v, NULL, &x)) return -1;
  if (!(x > 0) || !isfinite(x)) {
    cli_error("%s must be a positive, finite tolerance (got '%s')", o, v);
    return -1;
  }
  if (!strcmp(o, "--rtol")) ci->rtol = x;
  else ci->atol = x;
  return 1;
}

void cli_json_num(FILE* f, double v) {
  if (!isfinite(v)) {
    fputs("null", f);
    return;
  }
  // the shortest text that reads back as the same double, so JSON (and a sweep's database)
  // keeps every bit
  char buf[32];
  for (int p = 6; p <= 17; p++) {
    snprintf(buf, sizeof buf, "%.*g", p, v);
    if (strtod(buf, NULL) == v) break;
  }
  fputs(buf, f);
}

double cli_wall_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int cli_model_option(int argc, char** argv, int* i, ModelEdits* e) {
  const char* o = argv[*i];
  if (strcmp(o, "--plugin") == 0) {
    const char* path = cli_arg(argc, argv, i);
    if (!path) return -1;
    char msg[512];
    const sprActuatorPlugin* p = NULL;
    if (spr_plugin_load(path, &p, msg, sizeof msg) != SPR_OK) {
      cli_error("--plugin: %s", msg);
      return -1;
    }
    return 1;
  }
  if (strcmp(o, "--terrain") == 0) {
    const char* v = cli_arg(argc, argv, i);
    if (!v) return -1;
    if (e->nterrain == 8) { cli_error("too many --terrain options"); return -1; }
    e->terrain[e->nterrain++] = v;
    return 1;
  }
  if (strcmp(o, "--collision-geoms") == 0) {
    e->collision = 1;
    return 1;
  }
  if (strcmp(o, "--contact-capacity") == 0) {
    const char* v = cli_arg(argc, argv, i);
    if (!v) return -1;
    char* end;
    long n = strtol(v, &end, 10);
    if (*end || n < 1 || n > 10000000) {
      cli_error("--contact-capacity needs a positive number of contacts (got '%s')", v);
      return -1;
    }
    e->capacity = (int)n;
    return 1;
  }
  if (strcmp(o, "--set") == 0 || strcmp(o, "--actuator") == 0 || strcmp(o, "--contact-param") == 0) {
    const char* v = cli_arg(argc, argv, i);
    if (!v) return -1;
    if (o[2] == 's') {
      if (e->nset == 64) { cli_error("too many --set options"); return -1; }
      e->set[e->nset++] = v;
    } else if (o[2] == 'a') {
      if (e->nact == 64) { cli_error("too many --actuator options"); return -1; }
      e->act[e->nact++] = v;
    } else {
      if (e->ncparam == 32) { cli_error("too many --contact-param options"); return -1; }
      e->cparam[e->ncparam++] = v;
    }
    return 1;
  }
  return 0;
}

void cli_model_options_help(FILE* out) {
  fputs("  --set COORD.q=VALUE      initial position of a coordinate (joint name, or root_x, root_z, ...);\n"
        "  --set COORD.qd=VALUE     initial velocity; values in SI or with a unit (e.g. -25deg, 5cm)\n"
        "  --actuator SPEC          add or replace an actuator: JOINT:PLUGIN[:KEY=VALUE,...]\n"
        "                           e.g. knee:bsea:k=87,kp=5 (replaces the joint's existing actuators)\n"
        "  --plugin PATH.so         load a user actuator plugin from a shared object\n"
        "  --contact-param KEY=VAL  set a parameter on every contact (k, c, n, mu_k, mu_s, v_trans, k_t,\n"
        "                           d_t, normal=kelvin_voigt|hunt_crossley, friction=none|stick_slip|...)\n"
        "  --terrain FILE           add the terrain of a terrain file (steps, slopes, height fields,\n"
        "                           meshes; format in contact/README.md)\n"
        "  --collision-geoms        the URDF's <collision> shapes become contact geoms (default laws,\n"
        "                           changed with --contact-param)\n"
        "  --contact-capacity N     contacts the collision buffer holds (default 64 + 16 per geom)\n",
        out);
}

// rebuild the spec's actuator list, replacing those on joints named by --actuator
static int apply_actuator(sprSpec* s, const char* spec) {
  char buf[512];
  snprintf(buf, sizeof buf, "%s", spec);
  char* joint = buf;
  char* plugin = strchr(buf, ':');
  if (!plugin) {
    cli_error("--actuator '%s': expected JOINT:PLUGIN[:KEY=VALUE,...]", spec);
    return -1;
  }
  *plugin++ = 0;
  char* params = strchr(plugin, ':');
  if (params) *params++ = 0;
  int joints[2] = {SPR_NONE, SPR_NONE}, nj = 0;
  char* j2 = strchr(joint, '+');  // biarticular: knee+ankle
  if (j2) *j2++ = 0;
  const char* js[2] = {joint, j2};
  for (int k = 0; k < 2 && js[k]; k++) {
    joints[k] = spr_spec_find_joint(s, js[k]);
    if (joints[k] == SPR_NONE) {
      cli_error("--actuator '%s': joint '%s' does not exist", spec, js[k]);
      return -1;
    }
    nj++;
  }
  const sprActuatorPlugin* p = spr_plugin_find(plugin);
  if (!p) {
    cli_error("--actuator '%s': unknown plugin '%s' (see `sprung plugins`)", spec, plugin);
    return -1;
  }
  // the new actuator replaces any acting on the same joint(s)
  for (int a = spr_spec_actuator_count(s) - 1; a >= 0; a--) {
    int aj[SPR_ACT_MAXJOINT], n = spr_spec_actuator_joints(s, a, aj);
    for (int k = 0; k < n; k++)
      if (aj[k] == joints[0] || (nj > 1 && aj[k] == joints[1])) {
        spr_spec_remove_actuator(s, a);
        break;
      }
  }
  int a = spr_spec_add_actuator(s, plugin, NULL, joints, nj);
  if (a == SPR_NONE) {
    cli_error("--actuator '%s': %s", spec, spr_spec_error(s));
    return -1;
  }
  for (char* kv = params ? strtok(params, ",") : NULL; kv; kv = strtok(NULL, ",")) {
    char* eq = strchr(kv, '=');
    if (!eq) {
      cli_error("--actuator '%s': parameter '%s' needs KEY=VALUE", spec, kv);
      return -1;
    }
    *eq = 0;
    int pi = spr_plugin_param_index(p, kv);
    double v = 0;
    if (pi >= 0 && cli_number("--actuator", eq + 1, p->params[pi].unit, &v)) return -1;
    if (spr_spec_set_actuator_param(s, a, kv, v) != SPR_OK) {
      cli_error("--actuator: %s", spr_spec_error(s));
      return -1;
    }
  }
  return 0;
}

int cli_apply_spec_edits(sprSpec* s, const ModelEdits* e) {
  for (int i = 0; i < e->nact; i++)
    if (apply_actuator(s, e->act[i])) return -1;
  char err[1024];
  for (int i = 0; i < e->nterrain; i++)
    if (spr_spec_load_terrain(s, e->terrain[i], err, sizeof err) != SPR_OK) {
      cli_error("--terrain: %s", err);
      return -1;
    }
  if (e->collision) {
    sprContactParams p = spr_contact_params_default();
    if (spr_spec_use_collision(s, SPR_NONE, &p) < 0) {
      cli_error("--collision-geoms: %s", spr_spec_error(s));
      return -1;
    }
  }
  if (e->capacity > 0) {
    sprGeomOptions o = spr_spec_geom_options(s);
    o.capacity = e->capacity;
    spr_spec_set_geom_options(s, &o);
  }
  for (int i = 0; i < e->ncparam; i++) {
    char buf[256];
    snprintf(buf, sizeof buf, "%s", e->cparam[i]);
    char* eq = strchr(buf, '=');
    if (!eq) {
      cli_error("--contact-param '%s': expected KEY=VALUE", e->cparam[i]);
      return -1;
    }
    *eq = 0;
    int n = spr_spec_contact_count(s), ng = spr_spec_geom_count(s);
    if (n == 0 && ng == 0) {
      cli_error("--contact-param '%s': the model has no contacts", e->cparam[i]);
      return -1;
    }
    // every contact element and every contact geom
    for (int c = 0; c < n + ng; c++) {
      sprContactParams* cp = c < n ? &spr_spec_contact(s, c)->params : &spr_spec_geom(s, c - n)->params;
      char msg[256];
      if (spr_contact_params_set(cp, buf, eq + 1, msg, sizeof msg) != SPR_OK ||
          spr_contact_params_check(cp, msg, sizeof msg) != SPR_OK) {
        cli_error("--contact-param '%s': %s", e->cparam[i], msg);
        return -1;
      }
    }
  }
  return 0;
}

int cli_apply_state_edits(sprSpec* s, const ModelEdits* e) {
  for (int i = 0; i < e->nset; i++) {
    char buf[256];
    snprintf(buf, sizeof buf, "%s", e->set[i]);
    char* eq = strchr(buf, '=');
    char* dot = eq;
    while (dot && dot > buf && *dot != '.') dot--;
    if (!eq || !dot || *dot != '.') {
      cli_error("--set '%s': expected COORD.q=VALUE or COORD.qd=VALUE", e->set[i]);
      return -1;
    }
    *eq = 0;
    *dot = 0;
    const char* what = dot + 1;
    int vel = strcmp(what, "qd") == 0;
    if (!vel && strcmp(what, "q") != 0) {
      cli_error("--set '%s': '.%s' must be .q or .qd", e->set[i], what);
      return -1;
    }
    int lin = spr_spec_coord_is_linear(s, buf, vel);
    if (lin < 0) {
      cli_error("--set '%s': the model has no %s named '%s'", e->set[i], vel ? "velocity" : "coordinate", buf);
      return -1;
    }
    double v;
    if (cli_number("--set", eq + 1, vel ? (lin ? "m/s" : "rad/s") : (lin ? "m" : "rad"), &v)) return -1;
    if (spr_spec_set_initial(s, buf, vel, v) != SPR_OK) {
      cli_error("--set '%s': %s", e->set[i], spr_spec_error(s));
      return -1;
    }
  }
  return 0;
}

int cli_columns_grow(double** const* cols, int ncol, int n, int* cap) {
  if (n < *cap) return 0;
  int c = *cap ? 2 * *cap : 2048;
  for (int i = 0; i < ncol; i++) {
    double* p = realloc(*cols[i], (size_t)c * sizeof(double));
    if (!p) return -1;
    *cols[i] = p;
  }
  *cap = c;
  return 0;
}

void cli_columns_free(double** const* cols, int ncol) {
  for (int i = 0; i < ncol; i++) {
    free(*cols[i]);
    *cols[i] = NULL;
  }
}

FILE* cli_open_out(char* path, size_t n, const char* dir, const char* name) {
  snprintf(path, n, "%s/%s", dir, name);
  FILE* f = fopen(path, "w");
  if (!f) cli_error("cannot write '%s': %s", path, strerror(errno));
  return f;
}

int cli_close_out(FILE* f, const char* path) {
  int bad = ferror(f);
  if (fclose(f) || bad) {
    cli_error("writing '%s' failed", path);
    return -1;
  }
  return 0;
}

int cli_write_failed(const char* path) {
  cli_error("cannot write '%s'", path);
  return CLI_FAIL;
}
