/* sprung — cli/cmd_drop_urdf.c: `sprung drop MODEL.urdf --height H`: drop any robot and measure it
 * (spr_drop_any, include/sprung/analysis/drop_any.h). The bundled BioBiped robots stay
 * `sprung drop --variant ...` (cmd_drop.c). */
#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "commands.h"
#include "json_out.h"
#include "sprung/analysis/drop_any.h"
#include "view.h"

typedef struct {
  const char* model;
  const char* hold;
  const char* trace;
  double height, duration, dt;
  int have_height, every;
  CliFeedback fb;
  CliIntegrator ci;
  CliRunOutputs ro;
  ModelEdits edits;
} DropUrdfArgs;

#define OFF(m) offsetof(DropUrdfArgs, m)
static const CliOpt kOpts[] = {
    {.name = "--height",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(height),
     .seen = CLI_SEEN(DropUrdfArgs, have_height),
     .meta = "H",
     .unit = "m",
     .lim = CLI_GE_LO | CLI_LE_HI,
     .lo = 0,
     .hi = 100,
     .why = "must be a height above the ground between 0 and 100 m",
     .help = "the lowest contact point's height above the ground at the start, m (units allowed: 30cm); required"},
    {.name = "--duration",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(duration),
     .meta = "S",
     .unit = "s",
     .lim = CLI_GT_LO | CLI_LE_HI,
     .lo = 0,
     .hi = 3600,
     .why = "must be in (0, 3600] s",
     .help = "simulated time, s",
     .dflt = "2"},
    {.name = "--dt",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(dt),
     .meta = "S",
     .unit = "s",
     .lim = CLI_GT_LO | CLI_LE_HI,
     .lo = 0,
     .hi = 1e-2,
     .why = "must be in (0, 0.01] s",
     .help = "time step, s",
     .dflt = "the model's, else chosen from its stiffest element"},
    {.kind = CLI_OPT_GROUP, .group = cli_integrator_group, .off = OFF(ci)},
    {.name = "--hold",
     .kind = CLI_OPT_STRING,
     .off = OFF(hold),
     .meta = "KP,KD|auto",
     .help = "hold the initial pose with a joint PD: KP in N m/rad (N/m for a prismatic joint), KD in N m s/rad; "
             "auto: KP = 10 N m/rad per kg of the robot, KD = KP x 0.05 s",
     .dflt = "no hold: the joints are free"},
    {.name = "--trace",
     .kind = CLI_OPT_STRING,
     .off = OFF(trace),
     .meta = "FILE.csv",
     .help = "write the run (every --every steps): the header names every column"},
    {.name = "--every",
     .kind = CLI_OPT_INT,
     .off = OFF(every),
     .meta = "N",
     .lo = 1,
     .hi = INT_MAX,
     .help = "trace decimation",
     .dflt = "1"},
    {.kind = CLI_OPT_GROUP,
     .group = cli_run_output_group,
     .off = OFF(ro),
     .help = "(--animate without --trace: a temporary trace sampled every 1 ms)"},
    {.kind = CLI_OPT_GROUP, .group = cli_feedback_group, .off = OFF(fb)},
    {.kind = CLI_OPT_GROUP, .group = cli_model_group, .off = OFF(edits)},
    {.name = NULL}};
#undef OFF

static const CliSpec kSpec = {
    .name = "drop",
    .usage = "usage: sprung drop MODEL.urdf --height H [options]",
    .about =
        "Drop any robot: place its lowest contact point H above the ground at rest in its initial pose, run\n"
        "it, and print its bounces (as the drop analyzer measures them: restitution, hopping height,\n"
        "ground clearance, duty factor, flight, peak ground force), the mean ground force at rest\n"
        "against its weight, and the peak force on each link that touched. A floating model with no\n"
        "contact declaration touches the ground with its links' <collision> shapes (--contact).\n"
        "Exit 1 when the robot never touches anything.",
    .opts = kOpts,
    .positional = "model file",
    .pos_off = offsetof(DropUrdfArgs, model),
};

void help_drop_urdf(FILE* out) { cli_help(&kSpec, out); }

// the step hook: the trace, opened from the model the run compiled (its columns include the hold
// actuators), and the progress line
typedef struct {
  const char* path;
  int flags, every, failed, animate_tmp;
  sprTrace* trace;
  long k;
  char err[SPR_ERROR_SIZE];
  CliProgress progress;
} Hook;

static int hook(const sprModel* m, sprData* d, void* user) {
  Hook* h = user;
  if (h->path && !h->trace && !h->failed &&
      !(h->trace = spr_trace_open_opt(m, h->path, h->flags, h->err, sizeof h->err))) {
    h->failed = 1;
    return 1;
  }
  if (h->trace && h->k % h->every == 0 && spr_trace_write(h->trace, m, d) != SPR_OK) {
    snprintf(h->err, sizeof h->err, "writing %s failed", h->path);
    h->failed = 1;
    return 1;
  }
  if (h->k == 0 && h->animate_tmp) h->every = (int)fmax(1, floor(1e-3 / m->opt.timestep + 0.5)); // every 1 ms
  if (h->k == 0)
    cli_progress_start(&h->progress, "drop", m, d);
  else
    cli_progress_tick(&h->progress, d->time);
  h->k++;
  return 0;
}

// the result as one JSON object (json/json_out.h: every number the shortest text that reads back)
static int print_json(const char* model, const sprDropAny* r) {
  const sprDropResult* dr = &r->drop;
  cJSON* doc = cJSON_CreateObject();
  if (!doc) return -1;
  sj_add_str(doc, "model", model);
  sj_add_str(doc, "integrator", spr_integrator_name((sprIntegrator)r->integrator));
  sj_add_num(doc, "mass", r->mass);
  sj_add_num(doc, "weight", r->weight);
  sj_add_num(doc, "dt", r->dt);
  sj_add_int(doc, "steps", r->steps);
  sj_add_bool(doc, "settled", r->settled);
  sj_add_bool(doc, "touched", r->touched);
  sj_add_num(doc, "grf_rest", r->grf_rest);
  sj_add_num(doc, "peak_grf", r->peak_grf);
  sj_add_num(doc, "z_com0", dr->z_com0);
  sj_add_num(doc, "z_rest", dr->z_rest);
  sj_add_num(doc, "t_first_touchdown", dr->t_first_touchdown);
  sj_add_num(doc, "t_end", dr->t_end);
  sj_add_num(doc, "max_residual_rel", r->max_residual_rel);
  cJSON* bounces = sj_add_arr(doc, "bounces");
  for (int i = 0; bounces && i < dr->nbounce; i++) {
    const sprDropBounce* b = &dr->bounce[i];
    cJSON* o = sj_add_obj(bounces, NULL);
    sj_add_num(o, "t_touchdown", b->t_touchdown);
    sj_add_num(o, "t_liftoff", b->t_liftoff);
    sj_add_num(o, "energy_restitution", b->energy_restitution);
    sj_add_num(o, "hopping_height", b->hopping_height);
    sj_add_num(o, "ground_clearance", b->ground_clearance);
    sj_add_num(o, "duty_factor", b->duty_factor);
    sj_add_num(o, "flight_time", b->flight_time);
    sj_add_num(o, "peak_grf", b->peak_grf);
  }
  cJSON* feet = sj_add_obj(doc, "feet");
  for (int k = 0; feet && k < r->nfeet; k++) sj_add_num(feet, r->feet[k].name, r->feet[k].peak_fz);
  int rc = sj_write(stdout, doc, 0);
  if (rc == 0) fputc('\n', stdout);
  cJSON_Delete(doc);
  return rc;
}

static void print_text(const char* model, const sprDropAny* r) {
  const sprDropResult* dr = &r->drop;
  printf("model       %s: %.4g kg (weight %.4g N)\n", model, r->mass, r->weight);
  printf("integrator  %s, dt = %g s, %ld steps\n", spr_integrator_name((sprIntegrator)r->integrator), r->dt, r->steps);
  printf("bounce  E-restit.  hop      clearance  duty    flight   peak GRF\n");
  printf("        [%%]        [m]      [m]        [%%]     [ms]     [N]\n");
  for (int i = 0; i < dr->nbounce; i++) {
    const sprDropBounce* b = &dr->bounce[i];
    printf("%-7d %-10.2f %-8.4f %-10.4f %-7.2f %-8.1f %.1f\n", i + 1, 100 * b->energy_restitution, b->hopping_height,
           b->ground_clearance, 100 * b->duty_factor, 1e3 * b->flight_time, b->peak_grf);
  }
  if (dr->nbounce == 0) printf("(no bounce: it did not leave the ground after the first touchdown)\n");
  printf("first touchdown at %.4f s; %s at %.3f s; peak ground force %.1f N\n", dr->t_first_touchdown,
         r->settled ? "settled" : "NOT settled", dr->t_end, r->peak_grf);
  printf("at rest     ground force %.6g N over the last 0.25 s = %.5f of the weight\n", r->grf_rest,
         r->weight > 0 ? r->grf_rest / r->weight : NAN);
  printf("feet        ");
  for (int k = 0; k < r->nfeet; k++) printf("%s%s %.1f N", k ? ", " : "", r->feet[k].name, r->feet[k].peak_fz);
  printf("%s\n", r->nfeet ? "" : "(none)");
  printf("ledger      max |residual| = %.3g of the peak mechanical energy\n", r->max_residual_rel);
}

int cmd_drop_urdf(int argc, char** argv) {
  DropUrdfArgs a;
  memset(&a, 0, sizeof a);
  a.duration = 2.0;
  a.every = 1;
  a.ci = (CliIntegrator){SPR_INTEGRATOR_EULER, -1, -1, 0};
  a.edits.urdf = spr_urdf_options_default();
  a.edits.backend = -1;
  a.edits.urdf.root = SPR_URDF_ROOT_FLOAT_WELDED; // a drop of a welded robot measures nothing
  const int pr = cli_parse(&kSpec, argc, argv, &a);
  if (pr) return pr == CLI_HELP_SHOWN ? CLI_OK : pr;
  if (!a.have_height) {
    cli_error("drop %s needs --height H (see `sprung drop MODEL.urdf --help`)", a.model);
    return CLI_USAGE;
  }
  sprDropAnyOptions o = spr_drop_any_options_default();
  o.height = a.height;
  o.duration = a.duration;
  o.dt = a.dt > 0 ? a.dt : 0;
  if (a.hold) {
    o.hold = 1;
    if (strcmp(a.hold, "auto") != 0) {
      char* end = NULL;
      o.hold_kp = strtod(a.hold, &end);
      if (!end || *end != ',' || !(o.hold_kp > 0) || !isfinite(o.hold_kp) ||
          (o.hold_kd = strtod(end + 1, &end), !end || *end || !(o.hold_kd >= 0) || !isfinite(o.hold_kd))) {
        cli_error("--hold '%s': expected KP,KD (KP > 0 N m/rad, KD >= 0 N m s/rad) or auto", a.hold);
        return CLI_USAGE;
      }
    }
  }
  const char* outs[2] = {a.trace, a.ro.animate};
  if (cli_check_outputs(outs, 2, &a.model, 1)) return CLI_USAGE;
  if (a.ro.animate && cli_view_check_out(a.ro.animate)) return CLI_FAIL;
  char err[SPR_ERROR_SIZE];
  const sprUrdfOptions uo = cli_model_urdf_options(&a.edits, a.ro.strict);
  sprSpec* s = spr_urdf_load_opt(a.model, &uo, err, sizeof err);
  if (!s) {
    cli_error("%s", err);
    return CLI_FAIL;
  }
  if (a.ci.given) o.integrator = a.ci.integrator;
  if (a.ci.rtol > 0 || a.ci.atol > 0) {
    sprOptions so = spr_spec_options(s);
    if (a.ci.rtol > 0) so.rtol = a.ci.rtol;
    if (a.ci.atol > 0) so.atol = a.ci.atol;
    spr_spec_set_options(s, &so);
  }
  if (cli_apply_spec_edits(s, &a.edits) || cli_apply_state_edits(s, &a.edits)) {
    spr_spec_free(s);
    return CLI_USAGE;
  }
  if (cli_check_outputs_spec(outs, 2, s, &a.model, 1)) { // its meshes, terrain files and their CSVs
    spr_spec_free(s);
    return CLI_USAGE;
  }
  // the run's outputs: the trace (or the animation's temporary one), written from the step hook
  Hook h;
  memset(&h, 0, sizeof h);
  h.every = a.every;
  h.flags = a.ro.poses || a.ro.animate ? SPR_TRACE_POSES : 0;
  h.progress.forced = a.fb.progress;
  h.progress.quiet = a.fb.quiet || a.ro.json;
  h.progress.duration = a.duration;
  char tmp[4096];
  h.path = a.trace;
  if (a.ro.animate && !(h.path = cli_animate_trace(a.trace, tmp, sizeof tmp))) {
    spr_spec_free(s);
    return CLI_FAIL;
  }
  h.animate_tmp = a.ro.animate && !a.trace; // its sampling is set from the model's step at the first call
  o.hook = hook;
  o.user = &h;
  sprDropAny r;
  sprStatus st = spr_drop_any(s, &o, &r, err, sizeof err);
  spr_spec_free(s);
  cli_progress_end(&h.progress);
  int ok = st == SPR_OK && r.touched && isfinite(r.drop.t_first_touchdown);
  if (h.trace && (ok ? spr_trace_close(h.trace) : (spr_trace_abort(h.trace), SPR_OK)) != SPR_OK) {
    snprintf(h.err, sizeof h.err, "writing %s failed", h.path);
    h.failed = 1, ok = 0;
  }
  int view_failed = 0;
  if (a.ro.animate) {
    if (ok)
      view_failed = cli_animate_finish(h.path, a.trace, a.ro.animate, "sprung drop") != 0; // it says why
    else if (!a.trace)
      remove(h.path);
  }
  if (h.failed) {
    cli_error("%s", h.err);
    return CLI_FAIL;
  }
  if (view_failed) return CLI_FAIL;
  if (st != SPR_OK) {
    cli_error("%s: %s", a.model, err);
    return st == SPR_ERR_INVALID ? CLI_USAGE : CLI_FAIL;
  }
  // a run that measured nothing is a failure, never a row of NaN (issue 29)
  if (!r.touched && r.steps == 0) {
    cli_error(
        "%s: the robot never touched anything: it has no contact point and no contact geom (a welded model "
        "gets none by default: --root floating or --contact collision)",
        a.model);
    return CLI_FAIL;
  }
  if (!r.touched || !isfinite(r.drop.t_first_touchdown)) {
    char fall[160] = "";
    if (r.mass > 0 && r.weight > 0)
      snprintf(fall, sizeof fall, ", and a free fall from there takes %.3g s", sqrt(2 * a.height * r.mass / r.weight));
    if (!r.touched)
      cli_error(
          "%s: nothing touched the ground in %.3g s (no ground force): the lowest contact point started %.3g m "
          "above it%s; nothing to measure (a longer --duration, a lower --height; is it floating (--root "
          "floating) and does it have contact (--contact)?)",
          a.model, a.duration, a.height, fall);
    else
      cli_error(
          "%s: no touchdown in %.3g s: the ground force never exceeded 5 %% of the weight (peak %.3g N, weight "
          "%.3g N; the lowest contact point started %.3g m above the ground%s); nothing to measure (a longer "
          "--duration)",
          a.model, a.duration, r.peak_grf, r.weight, a.height, fall);
    return CLI_FAIL;
  }
  if (cli_ledger_check("the peak mechanical energy", r.max_residual_rel, 1.0, a.ro.strict)) return CLI_FAIL;
  if (a.ro.json && print_json(a.model, &r)) {
    cli_error("writing the JSON failed (out of memory or standard output closed)");
    return CLI_FAIL;
  }
  if (!a.ro.json && !a.fb.quiet) print_text(a.model, &r);
  return CLI_OK;
}
