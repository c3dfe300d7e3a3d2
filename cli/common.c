/* sprung — cli/common.c: option helpers shared by the commands. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "sprung/file.h"
#include "json_out.h"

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
  const char* v = argv[++*i];
  if (strlen(v) > CLI_MAX_ARG) {
    cli_error("option %s: the value is %zu characters long (at most %d)", argv[*i - 1], strlen(v), CLI_MAX_ARG);
    return NULL;
  }
  return v;
}

int cli_count(const char* opt, const char* text, long lo, long hi, long* out) {
  const char* p = text;
  if (*p == '+') p++;
  int digits = *p != 0;
  for (const char* q = p; *q; q++) digits &= *q >= '0' && *q <= '9';
  errno = 0;
  char* end = NULL;
  long n = digits ? strtol(p, &end, 10) : 0;
  if (!digits || errno == ERANGE || n < lo || n > hi) {
    cli_error("%s needs a whole number from %ld to %ld (got '%.64s')", opt, lo, hi, text);
    return -1;
  }
  *out = n;
  return 0;
}

int cli_steps(double duration, double h, long* n) {
  if (!(h > 0) || !isfinite(h) || !(duration > 0) || !isfinite(duration)) {
    cli_error("the duration (%g s) and the time step (%g s) must be positive and finite", duration, h);
    return -1;
  }
  const double r = duration / h; // compared as a double: no float-to-integer overflow
  if (!(r <= CLI_MAX_STEPS)) {
    cli_error("%g s at a time step of %g s would take %.3g steps (at most %.0e): use a larger time step or a "
              "shorter duration", duration, h, r, CLI_MAX_STEPS);
    return -1;
  }
  long k = (long)floor(r + 0.5);
  if (k < 1) {
    cli_error("the time step %g s is longer than twice the duration %g s: nothing would be simulated", h, duration);
    return -1;
  }
  *n = k;
  return 0;
}

int cli_ledger_check(const char* what, double residual, double scale, int strict) {
  const double rel = scale > 0 ? fabs(residual) / scale : 0;
  if (!(rel > CLI_LEDGER_TOLERANCE) && isfinite(residual)) return 0;
  if (strict) {
    cli_error("energy ledger: residual %.3g J is %.3g of %s (more than %g): the run is not accurate; reduce the "
              "time step", residual, rel, what, CLI_LEDGER_TOLERANCE);
    return -1;
  }
  fprintf(stderr, "sprung: warning: energy ledger: residual %.3g J is %.3g of %s (more than %g); reduce the time "
                  "step (--strict makes this an error)\n", residual, rel, what, CLI_LEDGER_TOLERANCE);
  return 0;
}

int cli_same_file(const char* a, const char* b) {
  struct stat sa, sb;
  if (!a || !b || stat(a, &sa) != 0 || stat(b, &sb) != 0) return 0;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

int cli_check_outputs(const char* const* outs, int nout, const char* const* ins, int nin) {
  for (int o = 0; o < nout; o++) {
    if (!outs[o]) continue;
    if (strlen(outs[o]) > CLI_MAX_ARG) {
      cli_error("output path is too long");
      return -1;
    }
    struct stat st;
    if (stat(outs[o], &st) == 0 && S_ISDIR(st.st_mode)) {
      cli_error("cannot write '%s': it is a directory", outs[o]);
      return -1;
    }
    for (int i = 0; i < nin; i++)
      if (ins[i] && (cli_same_file(outs[o], ins[i]) || strcmp(outs[o], ins[i]) == 0)) {
        cli_error("'%s' is an input of this run: it would be overwritten; choose another output file", outs[o]);
        return -1;
      }
    for (int k = 0; k < o; k++)
      if (outs[k] && (strcmp(outs[k], outs[o]) == 0 || cli_same_file(outs[k], outs[o]))) {
        cli_error("'%s' is named as two outputs", outs[o]);
        return -1;
      }
  }
  return 0;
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

double cli_wall_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int cli_model_option(int argc, char** argv, int* i, ModelEdits* e) {
  const char* o = argv[*i];
  if (strcmp(o, "--allow-plugins") == 0) {
    e->allow_plugins = 1;
    return 1;
  }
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
        "  --allow-plugins          let the model file load plugins (<sprung:plugin path=...>): that runs\n"
        "                           the shared object's code, so only for model files you trust\n"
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
  char buf[CLI_MAX_ARG + 1];
  if (strlen(spec) > CLI_MAX_ARG) {
    cli_error("--actuator: the value is too long");
    return -1;
  }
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
    char buf[CLI_MAX_ARG + 1];
    snprintf(buf, sizeof buf, "%s", e->cparam[i]); // cli_arg bounds the length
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
    char buf[CLI_MAX_ARG + 1];
    snprintf(buf, sizeof buf, "%s", e->set[i]); // cli_arg bounds the length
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

// the open outputs, each written under a temporary name beside its file (include/sprung/file.h)
// and renamed over it only when complete, so a failed run leaves an existing file as it was and
// no partial one (the CLI is single-threaded)
static sprAtomicFile* g_out[16];

FILE* cli_open_out(char* path, size_t n, const char* dir, const char* name) {
  if (snprintf(path, n, "%s/%s", dir, name) >= (int)n) {
    cli_error("cannot write '%s/%s': the path is too long", dir, name);
    return NULL;
  }
  int slot = 0;
  while (slot < 16 && g_out[slot]) slot++;
  if (slot == 16) {
    cli_error("cannot write '%s': too many open outputs", path);
    return NULL;
  }
  char err[4400];
  if (!(g_out[slot] = spr_atomic_open(path, err, sizeof err))) {
    cli_error("%s", err);
    return NULL;
  }
  return spr_atomic_stream(g_out[slot]);
}

static int out_slot(FILE* f) {
  int slot = 0;
  while (slot < 16 && (!g_out[slot] || spr_atomic_stream(g_out[slot]) != f)) slot++;
  return slot;
}

int cli_close_out(FILE* f, const char* path) {
  int slot = out_slot(f);
  if (slot == 16) return fclose(f) ? -1 : 0;
  char err[4400];
  sprStatus st = spr_atomic_commit(g_out[slot], err, sizeof err);
  g_out[slot] = NULL;
  if (st != SPR_OK) {
    cli_error("%s", err);
    return -1;
  }
  return 0;
}

void cli_abort_out(FILE* f) {
  if (!f) return;
  int slot = out_slot(f);
  if (slot == 16) {
    fclose(f);
    return;
  }
  spr_atomic_abort(g_out[slot]); // the existing file stays as it was
  g_out[slot] = NULL;
}

int cli_write_failed(const char* path) {
  cli_error("cannot write '%s'", path);
  return CLI_FAIL;
}

void cli_sim_json(FILE* f, const sprModel* m, sprData* d, long steps, double max_residual, double peak_energy,
                  double wall_s) {
  sprEnergy e;
  spr_energy(m, d, &e);
  cJSON* o = cJSON_CreateObject();
  sj_add_str(o, "model", m->name);
  sj_add_str(o, "integrator", spr_integrator_name(m->opt.integrator));
  sj_add_num(o, "dt", m->opt.timestep);
  sj_add_num(o, "t_end", d->time);
  sj_add_int(o, "steps", steps);
  cJSON* q = sj_add_obj(o, "q");
  for (int i = 0; i < m->nq; i++) sj_add_num(q, m->q_name[i], d->q[i]);
  cJSON* qd = sj_add_obj(o, "qd");
  for (int i = 0; i < m->nv; i++) sj_add_num(qd, m->dof_name[i], d->qd[i]);
  cJSON* en = sj_add_obj(o, "energy");
  sj_add_num(en, "total0", e.total0);
  sj_add_num(en, "total", e.total);
  sj_add_num(en, "kinetic", e.kinetic);
  sj_add_num(en, "gravity", e.gravity);
  sj_add_num(en, "elastic", e.elastic);
  sj_add_num(en, "work_in", e.work_in);
  sj_add_num(en, "dissipated", e.dissipated);
  sj_add_num(en, "residual", e.residual);
  sj_add_num(o, "max_residual", max_residual);
  sj_add_num(o, "peak_energy", peak_energy);
  sj_add_num(o, "max_residual_rel", peak_energy > 0 ? max_residual / peak_energy : 0.0);
  sj_add_num(o, "wall_s", wall_s);
  if (sj_write(f, o, 0) == 0) fputc('\n', f);
  else cli_error("out of memory writing the run's JSON");
  cJSON_Delete(o);
}
