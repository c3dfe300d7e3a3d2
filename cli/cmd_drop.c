/* sprung — cli/cmd_drop.c: `sprung drop` drops a BioBiped robot and prints seed 003's metrics. */
#include <limits.h>
#include <stddef.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "sprung/analysis/plot.h"
#include "record.h"
#include "sprung/robots/report.h"
#include "sprung/robots/robots.h"
#include "view.h"

typedef struct {
  sprBioBipedParams p;
  sprDropOptions dopt;
  CliIntegrator ci;
  CliRunOutputs ro;
  CliPlotOpts plot;
  int have_height, critical, every, robot, tendon_set, losses; // losses -1: the default's
  double t_max, scale;
  const char *trace, *terrain;
} DropArgs;

_Static_assert(sizeof(sprBioBipedVariant) == sizeof(int) && sizeof(sprBioBipedPosture) == sizeof(int) &&
                   sizeof(sprBioBipedStiction) == sizeof(int) && sizeof(sprBackendType) == sizeof(int),
               "the enum options are stored as ints");

static int parse_segments(const CliOpt* o, const char* v, void* base) {
  sprBioBipedSegments sg;
  if (spr_biobiped_segments_from_name(v, &sg) != SPR_OK || spr_biobiped_segments(&((DropArgs*)base)->p, sg) != SPR_OK) {
    cli_error("%s '%s' is unknown (default, light-legs)", o->name, v);
    return CLI_USAGE;
  }
  return 0;
}

static const CliChoice kRobots[] = {{"biobiped1", 0, 0}, {NULL, 0, 0}};
static const CliChoice kVariants[] = {{"stiff", SPR_BIOBIPED_STIFF, 0},
                                      {"bsea", SPR_BIOBIPED_BSEA, 0},
                                      {"biobiped1", SPR_BIOBIPED_BIOBIPED1, 0},
                                      {NULL, 0, 0}};
static const CliChoice kOnOff[] = {{"on", 1, 0}, {"off", 0, 0}, {NULL, 0, 0}};
static const CliChoice kTendonSets[] = {{"1", 1, 0}, {"2", 2, 0}, {NULL, 0, 0}};
static const CliChoice kPostures[] = {
    {"pitch", SPR_BIOBIPED_POSTURE_PITCH, 0}, {"flat", SPR_BIOBIPED_POSTURE_FLAT, 0}, {NULL, 0, 0}};
static const CliChoice kStictions[] = {
    {"point", SPR_BIOBIPED_STICTION_POINT, 0}, {"foot", SPR_BIOBIPED_STICTION_FOOT, 0}, {NULL, 0, 0}};

#define OFF(m) offsetof(DropArgs, m)
static const CliOpt kDropOpts[] = {
    {.name = "--robot",
     .kind = CLI_OPT_ENUM,
     .off = OFF(robot),
     .choices = kRobots,
     .help = "the BioBiped1-class drop robot",
     .dflt = "biobiped1"},
    {.name = "--variant",
     .kind = CLI_OPT_ENUM,
     .off = OFF(p.variant),
     .choices = kVariants,
     .meta = "V",
     .help = "stiff, bsea or biobiped1",
     .dflt = "bsea"},
    {.name = "--height",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(p.height),
     .seen = CLI_SEEN(DropArgs, have_height),
     .meta = "H",
     .unit = "m",
     .lim = CLI_GE_LO | CLI_LE_HI,
     .lo = 0,
     .hi = 5,
     .why = "must be between 0 and 5 m",
     .help = "drop height, m (units allowed: 15cm); required"},
    {.name = "--stiffness-scale",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(scale),
     .meta = "X",
     .unit = "",
     .lim = CLI_GT_LO,
     .why = "must be positive",
     .help = "b-SEA stiffness multiplier (Table III uses 1, 5, 10, 20)",
     .dflt = "1"},
    {.name = "--tendon-set",
     .kind = CLI_OPT_ENUM,
     .off = OFF(tendon_set),
     .choices = kTendonSets,
     .why = "must be 1 or 2",
     .help = "BioBiped1 tendon setting",
     .dflt = "1"},
    {.name = "--posture",
     .kind = CLI_OPT_ENUM,
     .off = OFF(p.posture),
     .choices = kPostures,
     .help = "how seed 003's angles are read: one pitch sense, foot 29 deg toe-down (pitch), or the ankle reversed, "
             "sole nearly flat",
     .dflt = "pitch"},
    {.name = "--stiction",
     .kind = CLI_OPT_ENUM,
     .off = OFF(p.stiction),
     .choices = kStictions,
     .help = "Table I's stiction spring per contact point or per foot",
     .dflt = "point"},
    {.name = "--sole-points",
     .kind = CLI_OPT_INT,
     .off = OFF(p.sole_points),
     .meta = "N",
     .lo = 1,
     .hi = 16,
     .help = "contact points across the sole in the heel and toe rows",
     .dflt = "2"},
    {.name = "--segments",
     .kind = CLI_OPT_CUSTOM,
     .parse = parse_segments,
     .meta = "default|light-legs",
     .help = "segment mass set (same total mass; docs/guide/robots.md)",
     .dflt = "default"},
    {.name = "--losses",
     .kind = CLI_OPT_ENUM,
     .off = OFF(losses),
     .choices = kOnOff,
     .why = "must be on or off",
     .help = "actuation losses (gearbox efficiency and friction, tendon damping, cable friction on guides; values: "
             "docs/guide/robots.md)",
     .dflt = "off"},
    {.name = "--bsea-ratio",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(p.bsea_ratio),
     .meta = "X",
     .unit = "",
     .lim = CLI_GT_LO,
     .why = "must be a positive number",
     .help = "b-SEA transmission between gearbox and joint",
     .dflt = "2.34"},
    {.name = "--bounce-clearance",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(dopt.criteria.clearance),
     .meta = "H",
     .unit = "m",
     .lim = CLI_GE_LO,
     .why = "must be >= 0",
     .help = "a flight must lift the feet this high to count as a bounce, m",
     .dflt = "2 mm"},
    {.name = "--bounce-min-flight",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(dopt.criteria.min_flight),
     .meta = "S",
     .unit = "s",
     .lim = CLI_GE_LO,
     .why = "must be >= 0",
     .help = "a shorter flight is contact chatter, s",
     .dflt = "10 ms"},
    {.name = "--critical",
     .kind = CLI_OPT_FLAG,
     .off = OFF(critical),
     .help = "also find the critical height (largest H with every gearbox peak at most 12 N m) by bisection "
             "between 1 cm and 2 m"},
    {.name = "--t-max",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(t_max),
     .meta = "S",
     .unit = "s",
     .lim = CLI_GT_LO | CLI_LE_HI,
     .lo = 0,
     .hi = 60,
     .why = "must be in (0, 60] s",
     .help = "time limit, s",
     .dflt = "3"},
    {.name = "--terrain",
     .kind = CLI_OPT_STRING,
     .off = OFF(terrain),
     .meta = "FILE",
     .help = "land on this terrain (a terrain file: steps, height fields, meshes; see contact/README.md); the feet "
             "stay point contacts"},
    {.name = "--dt",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(dopt.dt),
     .meta = "S",
     .unit = "s",
     .lim = CLI_GT_LO | CLI_LE_HI,
     .lo = 0,
     .hi = 1e-2,
     .why = "must be in (0, 0.01] s",
     .help = "time step, or output period of an adaptive integrator",
     .dflt = "2.5e-4 s"},
    {.kind = CLI_OPT_GROUP,
     .group = cli_integrator_group,
     .off = OFF(ci),
     .help = "(default dopri5, rtol 1e-6, atol 1e-8: every seed-003 metric within 0.03 % of RK4 at 1e-6 s; euler "
             "at --dt 1e-4 is as cheap, less accurate)"},
    {.kind = CLI_OPT_GROUP, .group = cli_backend_group, .off = OFF(p.backend)},
    {.name = "--trace",
     .kind = CLI_OPT_STRING,
     .off = OFF(trace),
     .meta = "FILE.csv",
     .help = "write the run (every --every steps)"},
    {.name = "--every",
     .kind = CLI_OPT_INT,
     .off = OFF(every),
     .meta = "N",
     .lo = 1,
     .hi = INT_MAX,
     .help = "trace and plot decimation",
     .dflt = "10: every 2.5 ms at the default --dt"},
    {.kind = CLI_OPT_GROUP, .group = cli_run_output_group, .off = OFF(ro)},
    {.kind = CLI_OPT_GROUP,
     .group = cli_plot_group,
     .off = OFF(plot),
     .help = "(the plot: joint angles with q_d dashed, torques and GRF against time)"},
    {.name = NULL}};
#undef OFF

static const CliSpec kDrop = {
    .name = "drop",
    .usage =
        "usage: sprung drop --robot biobiped1 --variant stiff|bsea|biobiped1 --height H [options]\n"
        "       sprung drop MODEL.urdf --height H [options]   (any robot: sprung drop MODEL.urdf --help)",
    .about =
        "Drop a BioBiped robot on its 1-D guide from H (lowest foot point above the ground) with\n"
        "its joints held by PD control, run until the motion settles, and print seed 003's metrics\n"
        "per bounce: energy restitution, hopping height, ground clearance, duty factor, flight\n"
        "phase, peak gearbox torque tau_e,M and joint torque tau_e,J per joint, peak GRF.",
    .opts = kDropOpts,
};

void help_drop(FILE* out) { cli_help(&kDrop, out); }

static void print_table(const sprBioBipedParams* p, const sprDropResult* r) {
  printf(
      "bounce  E-restit.  hop      clearance  duty    flight   tau_e,M ank knee hip       (tau_e,J ank knee hip)    "
      "GRF total / one leg\n");
  printf(
      "        [%%]        [m]      [m]        [%%]     [ms]     [N m]                      [N m]                     "
      "[N]\n");
  static const char* const ord[] = {"1st", "2nd", "3rd", "4th", "5th", "6th", "7th", "8th"};
  for (int i = 0; i < r->nbounce; i++) {
    const sprDropBounce* b = &r->bounce[i];
    printf("%-7s %-10.2f %-8.3f %-10.3f %-7.2f %-8.0f %6.2f %6.2f %6.2f        (%6.2f %6.2f %6.2f)   %7.1f / %.1f\n",
           i < 8 ? ord[i] : "...", 100 * b->energy_restitution, b->hopping_height, b->ground_clearance,
           100 * b->duty_factor, 1e3 * b->flight_time, b->peak_gearbox[2], b->peak_gearbox[1], b->peak_gearbox[0],
           b->peak_joint[2], b->peak_joint[1], b->peak_joint[0], b->peak_grf, b->peak_grf_leg);
  }
  if (r->nbounce == 0) printf("(no bounce: the robot did not leave the ground after the first touchdown)\n");
  printf(
      "\nwhole run: peak gearbox torque ankle %.2f, knee %.2f, hip %.2f N m; peak joint torque ankle %.2f, knee %.2f, "
      "hip %.2f N m; peak GRF %.1f N\n",
      r->peak_gearbox[2], r->peak_gearbox[1], r->peak_gearbox[0], r->peak_joint[2], r->peak_joint[1], r->peak_joint[0],
      r->peak_grf);
  printf("gearbox rating %.0f N m: %s; short-term limit %.0f N m: %s\n", p->rated,
         r->max_gearbox > p->rated ? "EXCEEDED" : "not exceeded", p->limit,
         r->max_gearbox > p->limit ? "EXCEEDED" : "not exceeded");
  printf("bounces %d; first touchdown at %.3f s; %s at %.3f s; CoM at rest %.4f m (start %.4f m)\n", r->nbounce,
         r->t_first_touchdown, r->settled ? "settled" : "time limit", r->t_end, r->z_rest, r->z_com0);
}

static void print_json(const sprBioBipedParams* p, const sprDropResult* r, double critical) {
  char buf[8192];
  size_t n = spr_drop_json(p, r, critical, buf, sizeof buf);
  char* big = n >= sizeof buf ? malloc(n + 1) : NULL;
  if (big) spr_drop_json(p, r, critical, big, n + 1);
  puts(big ? big : buf);
  free(big);
}

static int write_plot(const char* path, const char* title, DropRecord* r, double width) {
  sprSeries angle[6] = {{"ankle q", r->t, r->q[2], r->n, 0, 1}, {"ankle q_d", r->t, r->q_set[2], r->n, 1, 1},
                        {"knee q", r->t, r->q[1], r->n, 0, 2},  {"knee q_d", r->t, r->q_set[1], r->n, 1, 2},
                        {"hip q", r->t, r->q[0], r->n, 0, 3},   {"hip q_d", r->t, r->q_set[0], r->n, 1, 3}};
  sprSeries torq[6] = {{"ankle tau_e,M", r->t, r->tm[2], r->n, 0, 1}, {"ankle tau_e,J", r->t, r->tj[2], r->n, 1, 1},
                       {"knee tau_e,M", r->t, r->tm[1], r->n, 0, 2},  {"knee tau_e,J", r->t, r->tj[1], r->n, 1, 2},
                       {"hip tau_e,M", r->t, r->tm[0], r->n, 0, 3},   {"hip tau_e,J", r->t, r->tj[0], r->n, 1, 3}};
  sprSeries grf[1] = {{"GRF (both legs)", r->t, r->grf, r->n, 0, 0}};
  sprPanel panels[3] = {{"joint angles (left leg): actual q, setpoint q_d dashed", "t [s]", "q [rad]", angle, 6},
                        {"gearbox (solid) and joint (dashed) torques", "t [s]", "torque [N m]", torq, 6},
                        {"vertical ground reaction force", "t [s]", "GRF [N]", grf, 1}};
  return cli_plot(path, title, panels, 3, width);
}

int cmd_drop(int argc, char** argv) {
  // `sprung drop MODEL.urdf ...`: any robot (cmd_drop_urdf.c); options alone: the BioBiped robots
  if (argc > 1 && argv[1][0] != '-') return cmd_drop_urdf(argc, argv);
  DropArgs a;
  memset(&a, 0, sizeof a);
  a.p = spr_biobiped_default(SPR_BIOBIPED_BSEA);
  a.dopt = spr_drop_options_default();
  a.ci = (CliIntegrator){a.dopt.integrator, a.dopt.rtol, a.dopt.atol, 0};
  a.plot.width_mm = SPR_FIGURE_DOUBLE;
  a.every = 10;
  a.t_max = 3.0;
  a.scale = 1.0;
  a.tendon_set = 1;
  a.losses = -1;
  const int pr = cli_parse(&kDrop, argc, argv, &a);
  if (pr) return pr == CLI_HELP_SHOWN ? CLI_OK : pr;
  if (!a.have_height) {
    cli_error("drop needs --height H (see `sprung drop --help`)");
    return CLI_USAGE;
  }
  sprBioBipedParams p = a.p;
  p.stiffness_scale = a.scale;
  p.tendon_set = a.tendon_set;
  if (a.losses >= 0) spr_biobiped_losses(&p, a.losses);
  const sprDropOptions dopt = a.dopt;
  const CliIntegrator ci = a.ci;
  const char *trace = a.trace, *plot = a.plot.path, *terrain = a.terrain, *animate = a.ro.animate;
  const int json = a.ro.json, critical = a.critical, strict = a.ro.strict, poses = a.ro.poses;
  const int every = a.every;
  const double t_max = a.t_max, fig_width = a.plot.width_mm;
  const char* outs[3] = {trace, plot, animate};
  if (cli_check_outputs_terrain(outs, 3, &terrain, 1, NULL, 0)) return CLI_USAGE; // the terrain and its files
  if (animate && cli_view_check_out(animate)) return CLI_FAIL;
  DropRecord rec;
  memset(&rec, 0, sizeof rec);
  rec.every = every;
  char err[512];
  char tmp[4096];
  const char* tpath = trace;
  if (animate && !(tpath = cli_animate_trace(trace, tmp, sizeof tmp))) return CLI_FAIL;
  if (tpath) {
    // the trace needs the compiled model: open it lazily in a first hook call
    sprSpec* s = spr_spec_new();
    sprBioBiped bb;
    sprModel* m = NULL;
    if (spr_biobiped_build(s, &p, &bb, err, sizeof err) != SPR_OK || !(m = spr_compile(s, err, sizeof err))) {
      cli_error("%s", err);
      spr_spec_free(s);
      if (tpath != trace) remove(tpath);
      return CLI_FAIL;
    }
    spr_spec_free(s);
    rec.trace = spr_trace_open_opt(m, tpath, poses || animate ? SPR_TRACE_POSES : 0, err, sizeof err);
    spr_model_free(m);
    if (!rec.trace) {
      cli_error("%s", err);
      if (tpath != trace) remove(tpath);
      return CLI_FAIL;
    }
  }
  sprDropResult r;
  sprDropOptions o = dopt;
  o.integrator = ci.integrator;
  o.rtol = ci.rtol;
  o.atol = ci.atol;
  o.t_max = t_max;
  o.hook = drop_record_hook;
  o.user = &rec;
  o.terrain = terrain;
  sprStatus st = spr_biobiped_drop(&p, &o, &r, err, sizeof err);
  if (st == SPR_OK && !isfinite(r.t_first_touchdown)) { // measured nothing: a failure (issue 29)
    snprintf(err, sizeof err,
             "nothing touched the ground in --t-max %.3g s: the lowest foot point started %.3g m above it, and a "
             "free fall from there takes %.3g s; nothing to measure (a longer --t-max or a lower --height)",
             t_max, p.height, sqrt(2 * p.height / 9.81)); // the robot's gravity (spr_biobiped_build)
    st = SPR_ERR_INVALID;
  }
  int rc = CLI_OK;
  if (st == SPR_OK && (rec.failed || cli_ledger_check("the peak energy", rec.e_worst, rec.e_peak, strict))) {
    if (rec.failed) cli_error("recording the run failed (out of memory, or writing %s)", tpath ? tpath : "the record");
    rc = CLI_FAIL;
  }
  if (st != SPR_OK || rc != CLI_OK) {
    spr_trace_abort(rec.trace); // no partial trace; an existing file stays as it was
  } else if (spr_trace_close(rec.trace) != SPR_OK) {
    cli_error("writing %s failed", tpath);
    rc = CLI_FAIL;
  }
  if (animate) {
    if (st == SPR_OK && rc == CLI_OK) {
      if (cli_animate_finish(tpath, trace, animate, "sprung drop")) rc = CLI_FAIL;
    } else if (tpath != trace) {
      remove(tpath);
    }
  }
  if (st != SPR_OK) {
    cli_error("%s", err);
    rc = CLI_FAIL;
  } else {
    double hc = NAN;
    if (critical &&
        spr_biobiped_critical_height_opt(&p, &o, p.limit, 0.01, 2.0, 0.005, &hc, err, sizeof err) != SPR_OK) {
      cli_error("%s", err);
      rc = CLI_FAIL;
    }
    if (json) {
      print_json(&p, &r, hc);
    } else {
      printf("BioBiped drop test: %s robot", spr_biobiped_variant_name(p.variant));
      if (p.variant == SPR_BIOBIPED_BSEA) printf(" (b-SEA %g x %g N m/rad)", p.stiffness_scale, p.bsea_k);
      if (p.variant == SPR_BIOBIPED_BIOBIPED1) printf(" (tendon set %d)", p.tendon_set);
      printf(", dropped from %.3f m%s%s; %s backend\n\n", p.height, terrain ? " onto " : "", terrain ? terrain : "",
             spr_backend_name(p.backend));
      print_table(&p, &r);
      if (critical) printf("critical height (every gearbox peak <= %.0f N m): %.3f m\n", p.limit, hc);
    }
    if (plot) {
      char title[128];
      snprintf(title, sizeof title, "%s robot dropped from %.2f m", spr_biobiped_variant_name(p.variant), p.height);
      if (write_plot(plot, title, &rec, fig_width)) rc = CLI_FAIL; // cli_plot said why
    }
  }
  drop_record_free(&rec);
  return rc;
}
