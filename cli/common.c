/* sprung — cli/common.c: option helpers shared by the commands. */
#include <errno.h>
#include <stddef.h>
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
    cli_error(
        "%g s at a time step of %g s would take %.3g steps (at most %.0e): use a larger time step or a "
        "shorter duration",
        duration, h, r, CLI_MAX_STEPS);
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
    cli_error(
        "energy ledger: residual %.3g J is %.3g of %s (more than %g): the run is not accurate; reduce the "
        "time step",
        residual, rel, what, CLI_LEDGER_TOLERANCE);
    return -1;
  }
  fprintf(stderr,
          "sprung: warning: energy ledger: residual %.3g J is %.3g of %s (more than %g); reduce the time "
          "step (--strict makes this an error)\n",
          residual, rel, what, CLI_LEDGER_TOLERANCE);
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

int cli_check_outputs_spec(const char* const* outs, int nout, const sprSpec* s, const char* const* ins, int nin) {
  const int nfile = s ? spr_spec_file_count(s) : 0;
  const char** all = malloc(sizeof *all * (size_t)(nin + nfile + 1));
  if (!all) {
    cli_error("out of memory");
    return -1;
  }
  for (int i = 0; i < nin; i++) all[i] = ins[i];
  for (int i = 0; i < nfile; i++) all[nin + i] = spr_spec_file(s, i);
  const int rc = cli_check_outputs(outs, nout, all, nin + nfile);
  free(all);
  return rc;
}

int cli_check_outputs_terrain(const char* const* outs, int nout, const char* const* terrain, int nterrain,
                              const char* const* ins, int nin) {
  sprSpec* s = nterrain > 0 ? spr_spec_new() : NULL;
  if (nterrain > 0 && !s) {
    cli_error("out of memory");
    return -1;
  }
  // loaded only for the list of files; a terrain that fails to load is reported by the run
  // itself (its files up to the failure are listed, the terrain file first)
  for (int i = 0; i < nterrain; i++)
    if (terrain[i]) spr_spec_load_terrain(s, terrain[i]);
  const int rc = cli_check_outputs_spec(outs, nout, s, ins, nin);
  spr_spec_free(s);
  return rc;
}

int cli_number(const char* opt, const char* text, const char* unit, double* out) {
  char msg[256];
  if (spr_parse_quantity(text, unit, out, msg, sizeof msg) != SPR_OK) {
    cli_error("%s: %s", opt, msg);
    return -1;
  }
  return 0;
}

double cli_wall_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

// ---------------------------------------------------------------- the shared option groups

static const CliChoice kIntegrators[] = {{"euler", SPR_INTEGRATOR_EULER, 0},
                                         {"rk4", SPR_INTEGRATOR_RK4, 0},
                                         {"dopri5", SPR_INTEGRATOR_DOPRI5, 0},
                                         {"bdf", SPR_INTEGRATOR_BDF, 0},
                                         {NULL, 0, 0}};
_Static_assert(sizeof(sprIntegrator) == sizeof(int), "--integrator is stored as an int");

const CliOpt cli_integrator_group[] = {
    {.name = "--integrator",
     .kind = CLI_OPT_ENUM,
     .off = offsetof(CliIntegrator, integrator),
     .seen = CLI_SEEN(CliIntegrator, given),
     .meta = "NAME",
     .choices = kIntegrators,
     .help = "euler (semi-implicit), rk4, dopri5 (adaptive Dormand-Prince 5(4)) or bdf (adaptive, stiff); adaptive "
             "ones take --dt as the output period"},
    // both plain numbers: rtol is a ratio, and atol bounds every state component in its own SI
    // unit (rad or m, rad/s or m/s, ...), so no one unit could be converted (engine/integrate_sundials.c)
    {.name = "--rtol",
     .kind = CLI_OPT_NUMBER,
     .off = offsetof(CliIntegrator, rtol),
     .meta = "X",
     .unit = "",
     .lim = CLI_GT_LO,
     .why = "must be a positive, finite tolerance",
     .help = "adaptive integrators' relative tolerance, a plain number (> 0; below 2.2e-14, 100 x the double's "
             "roundoff, 2.2e-14 is used, with a warning)"},
    {.name = "--atol",
     .kind = CLI_OPT_NUMBER,
     .off = offsetof(CliIntegrator, atol),
     .meta = "X",
     .unit = "",
     .lim = CLI_GT_LO,
     .why = "must be a positive, finite tolerance",
     .help = "adaptive integrators' absolute tolerance, a plain number (> 0) applied to every state component "
             "in its own SI unit (rad or m, rad/s or m/s)"},
    {.name = NULL}};

const CliOpt cli_feedback_group[] = {
    {.name = "--quiet", .kind = CLI_OPT_FLAG, .off = offsetof(CliFeedback, quiet), .help = "print nothing but errors"},
    {.name = "--progress",
     .kind = CLI_OPT_FLAG,
     .off = offsetof(CliFeedback, progress),
     .help = "print progress with an estimated end time (default: on a terminal, for runs planned to take over "
             "10 s)"},
    {.name = NULL}};

const CliOpt cli_run_output_group[] = {
    {.name = "--poses",
     .kind = CLI_OPT_FLAG,
     .off = offsetof(CliRunOutputs, poses),
     .help = "the trace also holds body poses, contact points and forces, and the model's geometry in '#' lines "
             "(see `sprung view`)"},
    {.name = "--animate",
     .kind = CLI_OPT_STRING,
     .off = offsetof(CliRunOutputs, animate),
     .meta = "FILE.html",
     .help = "write an animated view of the run (from the trace, with poses, if one is written; else from a "
             "temporary one)"},
    {.name = "--json",
     .kind = CLI_OPT_FLAG,
     .off = offsetof(CliRunOutputs, json),
     .help = "print the results as one JSON object (what `sprung sweep` records)"},
    {.name = "--strict",
     .kind = CLI_OPT_FLAG,
     .off = offsetof(CliRunOutputs, strict),
     .help = "an energy-ledger residual above 5 % of the run's energy scale (the peak energy; walk: the work put "
             "in) is an error (without it, a warning)"},
    {.name = NULL}};

// loaded at once: later --actuator options may name its plugins
static int parse_plugin(const CliOpt* o, const char* v, void* base) {
  (void)base;
  char msg[512];
  const sprActuatorPlugin* p = NULL;
  if (spr_plugin_load(v, &p, msg, sizeof msg) != SPR_OK) {
    cli_error("%s: %s", o->name, msg);
    return CLI_USAGE;
  }
  return 0;
}

static const CliChoice kRoots[] = {{"file", SPR_URDF_ROOT_FILE, 0},
                                   {"auto", SPR_URDF_ROOT_FLOAT_WELDED, 0},
                                   {"fixed", SPR_ROOT_FIXED, 0},
                                   {"floating", SPR_ROOT_FLOATING, 0},
                                   {"slider", SPR_ROOT_SLIDER, 0},
                                   {"planar", SPR_ROOT_PLANAR_XZ_PITCH, 0},
                                   {"planar_xz", SPR_ROOT_PLANAR_XZ, 0},
                                   {"planar_xz_pitch", SPR_ROOT_PLANAR_XZ_PITCH, 1},
                                   {NULL, 0, 0}};
static const CliChoice kBackends[] = {
    {"bullet", SPR_BACKEND_BULLET, 0}, {"native", SPR_BACKEND_NATIVE, 0}, {NULL, 0, 0}};
static const CliChoice kContacts[] = {{"auto", SPR_URDF_CONTACT_AUTO, 0},
                                      {"collision", SPR_URDF_CONTACT_COLLISION, 0},
                                      {"points", SPR_URDF_CONTACT_POINTS, 0},
                                      {"none", SPR_URDF_CONTACT_NONE, 0},
                                      {NULL, 0, 0}};

const CliOpt cli_backend_group[] = {
    {.name = "--backend",
     .kind = CLI_OPT_ENUM,
     .choices = kBackends,
     .meta = "NAME",
     .dflt = "bullet",
     .help = "the articulated-body pass: bullet (Bullet's btMultiBody) or native (sprung's own Featherstone "
             "algorithm: the same equations, about half MuJoCo's time per step)"},
    {.name = NULL}};

#define ME(m) offsetof(ModelEdits, m)
const CliOpt cli_model_group[] = {
    {.name = "--root",
     .kind = CLI_OPT_ENUM,
     .off = ME(urdf.root),
     .choices = kRoots,
     .meta = "TYPE",
     .dflt = "file (drop: auto)",
     .help = "the root joint, replacing the file's: fixed (welded to the world, URDF's default), floating (a free "
             "6-DOF body), slider (along z), planar (x, z and pitch), planar_xz; file: as the model says; auto: "
             "as the model says, but floating where it welds the robot to the world"},
    {.kind = CLI_OPT_GROUP,
     .group = cli_backend_group,
     .off = ME(backend),
     .help = "(without --backend: the model file's backend= in <sprung:options>, else bullet)"},
    {.name = "--contact",
     .kind = CLI_OPT_ENUM,
     .off = ME(urdf.contact),
     .choices = kContacts,
     .meta = "MODE",
     .dflt = "auto",
     .help = "where contact comes from: collision (the links' <collision> shapes touch the ground and terrain), "
             "points (only <sprung:contact> declarations), none (nothing touches); auto: points, or collision for "
             "a floating model that declares no contact (with a note)"},
    {.name = "--set",
     .kind = CLI_OPT_LIST,
     .off = ME(set),
     .count_off = ME(nset),
     .max = 64,
     .meta = "COORD.q=VALUE",
     .help = "initial position of a coordinate (joint name, or root_x, root_z, ...); COORD.qd=VALUE: its initial "
             "velocity; values in SI or with a unit (e.g. -25deg, 5cm)"},
    {.name = "--actuator",
     .kind = CLI_OPT_LIST,
     .off = ME(act),
     .count_off = ME(nact),
     .max = 64,
     .meta = "SPEC",
     .help = "add or replace an actuator: JOINT:PLUGIN[:KEY=VALUE,...], e.g. knee:bsea:k=87,kp=5 (replaces the "
             "joint's existing actuators; `sprung plugins` lists the plugins)"},
    {.name = "--plugin",
     .kind = CLI_OPT_CUSTOM,
     .parse = parse_plugin,
     .meta = "PATH.so",
     .help = "load a user actuator plugin from a shared object"},
    {.name = "--allow-plugins",
     .kind = CLI_OPT_FLAG,
     .off = ME(urdf.allow_plugins),
     .help = "let the model file load plugins (<sprung:plugin path=...>): that runs the shared object's code, so "
             "only for model files you trust"},
    {.name = "--contact-param",
     .kind = CLI_OPT_LIST,
     .off = ME(cparam),
     .count_off = ME(ncparam),
     .max = 32,
     .meta = "KEY=VAL",
     .help = "set a parameter on every contact (k, c, n, mu_k, mu_s, v_trans, k_t, d_t, "
             "normal=kelvin_voigt|hunt_crossley, friction=none|stick_slip|...)"},
    {.name = "--terrain",
     .kind = CLI_OPT_LIST,
     .off = ME(terrain),
     .count_off = ME(nterrain),
     .max = 8,
     .meta = "FILE",
     .help = "add the terrain of a terrain file (steps, slopes, height fields, meshes; format in contact/README.md)"},
    {.name = "--collision-geoms",
     .kind = CLI_OPT_FLAG,
     .off = ME(collision),
     .help = "the same as --contact collision (default laws, changed with --contact-param)"},
    {.name = "--contact-capacity",
     .kind = CLI_OPT_INT,
     .off = ME(capacity),
     .meta = "N",
     .lo = 1,
     .hi = 10000000,
     .why = "needs a positive number of contacts",
     .help = "contacts the collision buffer holds",
     .dflt = "64 + 16 per geom, a mesh its vertex count"},
    {.name = "--fix-inertia",
     .kind = CLI_OPT_FLAG,
     .off = ME(urdf.fix_inertia),
     .help = "repair invalid link inertias even under --strict (they are repaired by default, each change printed; "
             "--strict refuses what a repair rule would mend)"},
    {.name = "--package-path",
     .kind = CLI_OPT_STRING,
     .off = ME(urdf.package_path),
     .meta = "DIRS",
     .help = "':'-separated folders searched first for package://NAME/ meshes (then ROS_PACKAGE_PATH, then the "
             "URDF's folder and its parents)"},
    {.name = "--no-meshes", .kind = CLI_OPT_FLAG, .off = ME(urdf.no_meshes), .help = "do not read mesh files"},
    {.name = NULL}};
#undef ME

// ---------------------------------------------------------------- names for messages

// the movable joints of a spec (what --actuator and --set name)
typedef struct {
  sprSpec* s;
  int idx[256];
  int n;
} JointNames;

static const char* joint_at(const void* ctx, int i) {
  const JointNames* j = ctx;
  return spr_spec_joint(j->s, j->idx[i])->name;
}

static const char* movable_joints(sprSpec* s, char* buf, size_t size) {
  JointNames j = {s, {0}, 0};
  for (int k = 0; k < spr_spec_joint_count(s) && j.n < 256; k++) {
    const sprJointDef* d = spr_spec_joint(s, k);
    if (d && d->type != SPR_JOINT_FIXED) j.idx[j.n++] = k;
  }
  return j.n ? cli_name_list(buf, size, joint_at, &j, j.n) : "none";
}

// the coordinates --set accepts: movable joints, then the root's (probed by name, so the list is
// what spr_spec_set_initial takes)
static const char* coordinate_names(sprSpec* s, int vel, char* buf, size_t size) {
  static const char* const qs[] = {"", "_x", "_y", "_z", "_pitch", "_qw", "_qx", "_qy", "_qz"};
  static const char* const vs[] = {"", "_x", "_z", "_pitch", "_vx", "_vy", "_vz", "_wx", "_wy", "_wz"};
  const char* const* suf = vel ? vs : qs;
  const int nsuf = vel ? (int)(sizeof vs / sizeof vs[0]) : (int)(sizeof qs / sizeof qs[0]);
  movable_joints(s, buf, size);
  if (!strcmp(buf, "none")) buf[0] = 0;
  const sprRootDef* r = spr_spec_root(s);
  for (int k = 0; r && r->name && k < nsuf; k++) {
    char name[128];
    snprintf(name, sizeof name, "%s%s", r->name, suf[k]);
    if (spr_spec_find_joint(s, name) == SPR_NONE && spr_spec_coord_is_linear(s, name, vel) >= 0) {
      size_t len = strlen(buf);
      snprintf(buf + len, size - len, "%s%s", len ? ", " : "", name);
    }
  }
  return buf[0] ? buf : "none";
}

static const char* plugin_at(const void* ctx, int i) {
  (void)ctx;
  return spr_plugin_at(i)->name;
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
  char* j2 = strchr(joint, '+'); // biarticular: knee+ankle
  if (j2) *j2++ = 0;
  const char* js[2] = {joint, j2};
  for (int k = 0; k < 2 && js[k]; k++) {
    joints[k] = spr_spec_find_joint(s, js[k]);
    if (joints[k] == SPR_NONE) {
      char list[1024];
      cli_error("--actuator '%s': joint '%s' does not exist (the joints: %s)", spec, js[k],
                movable_joints(s, list, sizeof list));
      return -1;
    }
    nj++;
  }
  const sprActuatorPlugin* p = spr_plugin_find(plugin);
  if (!p) {
    char list[1024];
    cli_error("--actuator '%s': unknown plugin '%s' (the plugins: %s; see `sprung plugins`)", spec, plugin,
              cli_name_list(list, sizeof list, plugin_at, NULL, spr_plugin_count()));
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

sprUrdfOptions cli_model_urdf_options(const ModelEdits* e, int strict) {
  sprUrdfOptions o = e->urdf;
  if (e->collision) o.contact = SPR_URDF_CONTACT_COLLISION;
  o.strict = strict; // --strict also refuses what a repair rule would mend
  return o;
}

int cli_apply_spec_edits(sprSpec* s, const ModelEdits* e) {
  if (e->backend >= 0) {
    sprOptions o = spr_spec_options(s);
    o.backend = (sprBackendType)e->backend;
    if (spr_spec_set_options(s, &o) != SPR_OK) {
      cli_error("--backend: %s", spr_spec_error(s));
      return -1;
    }
  }
  for (int i = 0; i < e->nact; i++)
    if (apply_actuator(s, e->act[i])) return -1;
  for (int i = 0; i < e->nterrain; i++)
    if (spr_spec_load_terrain(s, e->terrain[i]) != SPR_OK) {
      cli_error("--terrain: %s", spr_spec_error(s));
      return -1;
    }
  if (e->capacity > 0) {
    sprGeomOptions o = spr_spec_geom_options(s);
    o.capacity = e->capacity;
    spr_spec_set_geom_options(s, &o);
  }
  for (int i = 0; i < e->ncparam; i++) {
    if (!strchr(e->cparam[i], '=')) {
      cli_error("--contact-param '%s': expected KEY=VALUE", e->cparam[i]);
      return -1;
    }
    int n = spr_spec_contact_count(s), ng = spr_spec_geom_count(s);
    if (n == 0 && ng == 0) {
      cli_error("--contact-param '%s': the model has no contacts", e->cparam[i]);
      return -1;
    }
    // every contact element and every contact geom
    for (int c = 0; c < n + ng; c++)
      if (cli_contact_param(c < n ? &spr_spec_contact(s, c)->params : &spr_spec_geom(s, c - n)->params, e->cparam[i]))
        return -1;
  }
  return 0;
}

int cli_contact_param(sprContactParams* cp, const char* kv) {
  char buf[CLI_MAX_ARG + 1];
  snprintf(buf, sizeof buf, "%s", kv); // the parser bounds the length
  char* eq = strchr(buf, '=');
  if (!eq) {
    cli_error("--contact-param '%s': expected KEY=VALUE", kv);
    return -1;
  }
  *eq = 0;
  char msg[256];
  if (spr_contact_params_set(cp, buf, eq + 1, msg, sizeof msg) != SPR_OK ||
      spr_contact_params_check(cp, msg, sizeof msg) != SPR_OK) {
    cli_error("--contact-param '%s': %s", kv, msg);
    return -1;
  }
  return 0;
}

int cli_apply_state_edits(sprSpec* s, const ModelEdits* e) {
  for (int i = 0; i < e->nset; i++) {
    char buf[CLI_MAX_ARG + 1];
    snprintf(buf, sizeof buf, "%s", e->set[i]); // the parser bounds the length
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
      char list[1024];
      cli_error("--set '%s': the model has no %s named '%s' (the %s: %s)", e->set[i], vel ? "velocity" : "coordinate",
                buf, vel ? "velocities" : "coordinates", coordinate_names(s, vel, list, sizeof list));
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
                  double wall_s, double peak_grf) {
  sprEnergy e;
  spr_energy(m, d, &e);
  cJSON* o = cJSON_CreateObject();
  sj_add_str(o, "model", m->name);
  sj_add_str(o, "integrator", spr_integrator_name(m->opt.integrator));
  sj_add_str(o, "backend", spr_backend_name(m->opt.backend));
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
  // the ground: the largest total vertical force of the run, and what touches at the end
  sj_add_num(o, "peak_grf", peak_grf);
  int touching = 0;
  for (int c = 0; c < m->ncontact; c++) touching += d->con_depth[c] > 0;
  sj_add_int(o, "contacts_end", touching + spr_geom_contact_count(m, d));
  if (sj_write(f, o, 0) == 0)
    fputc('\n', f);
  else
    cli_error("out of memory writing the run's JSON");
  cJSON_Delete(o);
}

// ---------------------------------------------------------------- progress of long runs

void cli_progress_start(CliProgress* p, const char* what, const sprModel* m, const sprData* d) {
  p->what = what;
  p->wall0 = cli_wall_seconds();
  p->sim0 = d->time;
  p->next = p->wall0 + 0.5; // the first estimate after half a second of wall time
  if (p->quiet) return;
  const double h = m->opt.timestep, steps = h > 0 ? ceil((p->duration - d->time) / h - 1e-9) : 0;
  fprintf(stderr, "sprung: %s: %s, %s %g s, %.0f steps\n", what, spr_integrator_name(m->opt.integrator),
          spr_integrator_adaptive(m->opt.integrator) ? "output period" : "dt", h, steps);
}

void cli_progress_tick(CliProgress* p, double t) {
  if (p->quiet && !p->forced) return;
  const double now = cli_wall_seconds();
  if (now < p->next) return;
  p->next = now + 1.0;
  const double done = t - p->sim0, left_sim = p->duration - t;
  if (!(done > 0)) return;
  const double left = (now - p->wall0) * left_sim / done;
  if (!p->active) p->active = p->forced || (isatty(2) && (now - p->wall0) + left > 10.0);
  if (!p->active) return;
  fprintf(stderr, "\rsprung: %s: t = %.4g of %.4g s (%3.0f %%), about %.0f s left   ", p->what, t, p->duration,
          100.0 * t / p->duration, left);
  fflush(stderr);
  p->shown = 1;
}

void cli_progress_end(CliProgress* p) {
  if (p->shown) fputc('\n', stderr);
  p->shown = 0;
}
