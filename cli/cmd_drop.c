/* sprung — cli/cmd_drop.c: `sprung drop` drops a BioBiped robot and prints seed 003's metrics. */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "sprung/analysis/plot.h"
#include "record.h"
#include "sprung/robots/report.h"
#include "sprung/robots/robots.h"
#include "view.h"

void help_drop(FILE* out) {
  fputs("usage: sprung drop --robot biobiped1 --variant stiff|bsea|biobiped1 --height H [options]\n"
        "\n"
        "Drop a BioBiped robot on its 1-D guide from H (lowest foot point above the ground) with\n"
        "its joints held by PD control, run until the motion settles, and print seed 003's metrics\n"
        "per bounce: energy restitution, hopping height, ground clearance, duty factor, flight\n"
        "phase, peak gearbox torque tau_e,M and joint torque tau_e,J per joint, peak GRF.\n"
        "\n"
        "  --robot NAME              biobiped1 (the BioBiped1-class drop robot; default)\n"
        "  --variant V               stiff, bsea or biobiped1 (default bsea)\n"
        "  --height H                drop height, m (units allowed: 15cm)\n"
        "  --stiffness-scale X       b-SEA stiffness multiplier (default 1; Table III uses 1, 5, 10, 20)\n"
        "  --tendon-set 1|2          BioBiped1 tendon setting (default 1)\n"
        "  --posture pitch|flat      how seed 003's angles are read: one pitch sense, foot 29 deg toe-down\n"
        "                            (default), or the ankle reversed, sole nearly flat\n"
        "  --stiction point|foot     Table I's stiction spring per contact point (default) or per foot\n"
        "  --sole-points N           contact points across the sole in the heel and toe rows (default 2)\n"
        "  --segments default|light-legs  segment mass set (same total mass; robots/README.md)\n"
        "  --losses on|off           actuation losses (gearbox efficiency and friction, tendon damping,\n"
        "                            cable friction on guides; values: robots/README.md); default off\n"
        "  --bsea-ratio X            b-SEA transmission between gearbox and joint (default 2.34)\n"
        "  --bounce-clearance H      a flight must lift the feet this high to count as a bounce, m\n"
        "                            (default 2 mm)\n"
        "  --bounce-min-flight S     a shorter flight is contact chatter, s (default 10 ms)\n"
        "  --critical                also find the critical height (largest H with every gearbox\n"
        "                            peak at most 12 N m) by bisection between 1 cm and 2 m\n"
        "  --t-max S                 time limit, s (default 3)\n"
        "  --terrain FILE            land on this terrain (a terrain file: steps, height fields, meshes;\n"
        "                            see contact/README.md); the feet stay point contacts\n"
        "  --dt S                    time step, or output period of an adaptive integrator (default 2.5e-4 s)\n"
        CLI_INTEGRATOR_HELP
        "                            (default dopri5, rtol 1e-6, atol 1e-8: every seed-003 metric within\n"
        "                            0.03 % of RK4 at 1e-6 s; euler at --dt 1e-4 is as cheap, less accurate)\n"
        "  --trace FILE.csv          write the run (every --every steps)\n"
        "  --every N                 trace and plot decimation (default 10: every 2.5 ms at the default --dt)\n"
        "  --poses                   the trace also holds body poses and the model's geometry (see\n"
        "                            `sprung view`)\n"
        "  --animate FILE.html       write an animated view of the drop (from --trace, with poses, if\n"
        "                            given; else from a temporary trace)\n"
        "  --plot FILE.svg|FILE.pdf  joint angles (q_d dashed), torques and GRF against time\n"
        "  --figure-width single|double  PDF width: one column (88 mm) or two (180 mm); default double\n"
        "  --json                    print the metrics as JSON\n"
        "  --strict                  an energy-ledger residual above 5 % of the peak energy is an error\n",
        out);
}

static void print_table(const sprBioBipedParams* p, const sprDropResult* r) {
  printf("bounce  E-restit.  hop      clearance  duty    flight   tau_e,M ank knee hip       (tau_e,J ank knee hip)    GRF total / one leg\n");
  printf("        [%%]        [m]      [m]        [%%]     [ms]     [N m]                      [N m]                     [N]\n");
  static const char* const ord[] = {"1st", "2nd", "3rd", "4th", "5th", "6th", "7th", "8th"};
  for (int i = 0; i < r->nbounce; i++) {
    const sprDropBounce* b = &r->bounce[i];
    printf("%-7s %-10.2f %-8.3f %-10.3f %-7.2f %-8.0f %6.2f %6.2f %6.2f        (%6.2f %6.2f %6.2f)   %7.1f / %.1f\n",
           i < 8 ? ord[i] : "...", 100 * b->energy_restitution, b->hopping_height, b->ground_clearance,
           100 * b->duty_factor, 1e3 * b->flight_time, b->peak_gearbox[2], b->peak_gearbox[1], b->peak_gearbox[0],
           b->peak_joint[2], b->peak_joint[1], b->peak_joint[0], b->peak_grf, b->peak_grf_leg);
  }
  if (r->nbounce == 0) printf("(no bounce: the robot did not leave the ground after the first touchdown)\n");
  printf("\nwhole run: peak gearbox torque ankle %.2f, knee %.2f, hip %.2f N m; peak joint torque ankle %.2f, knee %.2f, hip %.2f N m; peak GRF %.1f N\n",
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
  sprBioBipedParams p = spr_biobiped_default(SPR_BIOBIPED_BSEA);
  int have_height = 0, json = 0, critical = 0, strict = 0, poses = 0;
  long every = 10;
  double t_max = 3.0, scale = 1.0, fig_width = SPR_FIGURE_DOUBLE;
  int set = 1;
  const char *trace = NULL, *plot = NULL, *terrain = NULL, *animate = NULL;
  sprDropOptions dopt = spr_drop_options_default();
  CliIntegrator ci = {dopt.integrator, dopt.rtol, dopt.atol};
  for (int i = 1; i < argc; i++) {
    const char* o = argv[i];
    const char* v = NULL;
    int r = cli_integrator_option(argc, argv, &i, &ci);
    if (r < 0) return CLI_USAGE;
    if (r > 0) continue;
    if (!strcmp(o, "--dt")) {
      if (!(v = cli_arg(argc, argv, &i)) || cli_number(o, v, "s", &dopt.dt)) return CLI_USAGE;
      if (!(dopt.dt > 0) || dopt.dt > 1e-2) {
        cli_error("--dt must be in (0, 0.01] s (got %g s)", dopt.dt);
        return CLI_USAGE;
      }
      continue;
    }
    if (!strcmp(o, "--help") || !strcmp(o, "-h")) {
      help_drop(stdout);
      return CLI_OK;
    } else if (!strcmp(o, "--robot")) {
      if (!(v = cli_arg(argc, argv, &i))) return CLI_USAGE;
      if (strcmp(v, "biobiped1") != 0) {
        cli_error("--robot '%s' is unknown (the drop robots are the BioBiped1-class ones: biobiped1)", v);
        return CLI_USAGE;
      }
    } else if (!strcmp(o, "--variant")) {
      if (!(v = cli_arg(argc, argv, &i))) return CLI_USAGE;
      sprBioBipedVariant var;
      if (spr_biobiped_variant(v, &var) != SPR_OK) {
        cli_error("--variant '%s' is unknown (stiff, bsea, biobiped1)", v);
        return CLI_USAGE;
      }
      p.variant = var;
    } else if (!strcmp(o, "--height")) {
      if (!(v = cli_arg(argc, argv, &i)) || cli_number(o, v, "m", &p.height)) return CLI_USAGE;
      have_height = 1;
    } else if (!strcmp(o, "--stiffness-scale")) {
      if (!(v = cli_arg(argc, argv, &i)) || cli_number(o, v, "", &scale)) return CLI_USAGE;
    } else if (!strcmp(o, "--tendon-set")) {
      if (!(v = cli_arg(argc, argv, &i))) return CLI_USAGE;
      if (strcmp(v, "1") && strcmp(v, "2")) {
        cli_error("--tendon-set must be 1 or 2 (got '%s')", v);
        return CLI_USAGE;
      }
      set = atoi(v);
    } else if (!strcmp(o, "--posture")) {
      if (!(v = cli_arg(argc, argv, &i))) return CLI_USAGE;
      if (spr_biobiped_posture(v, &p.posture) != SPR_OK) {
        cli_error("--posture '%s' is unknown (pitch, flat)", v);
        return CLI_USAGE;
      }
    } else if (!strcmp(o, "--stiction")) {
      if (!(v = cli_arg(argc, argv, &i))) return CLI_USAGE;
      if (spr_biobiped_stiction(v, &p.stiction) != SPR_OK) {
        cli_error("--stiction '%s' is unknown (point, foot)", v);
        return CLI_USAGE;
      }
    } else if (!strcmp(o, "--sole-points")) {
      long n;
      if (!(v = cli_arg(argc, argv, &i)) || cli_count(o, v, 1, 16, &n)) return CLI_USAGE;
      p.sole_points = (int)n;
    } else if (!strcmp(o, "--segments")) {
      if (!(v = cli_arg(argc, argv, &i))) return CLI_USAGE;
      sprBioBipedSegments sg;
      if (spr_biobiped_segments_parse(v, &sg) != SPR_OK || spr_biobiped_segments(&p, sg) != SPR_OK) {
        cli_error("--segments '%s' is unknown (default, light-legs)", v);
        return CLI_USAGE;
      }
    } else if (!strcmp(o, "--losses")) {
      if (!(v = cli_arg(argc, argv, &i))) return CLI_USAGE;
      if (strcmp(v, "on") && strcmp(v, "off")) {
        cli_error("--losses must be on or off (got '%s')", v);
        return CLI_USAGE;
      }
      spr_biobiped_losses(&p, !strcmp(v, "on"));
    } else if (!strcmp(o, "--bsea-ratio")) {
      if (!(v = cli_arg(argc, argv, &i)) || cli_number(o, v, "", &p.bsea_ratio)) return CLI_USAGE;
      if (!(p.bsea_ratio > 0) || !isfinite(p.bsea_ratio)) {
        cli_error("--bsea-ratio must be a positive number (got %g)", p.bsea_ratio);
        return CLI_USAGE;
      }
    } else if (!strcmp(o, "--bounce-clearance")) {
      if (!(v = cli_arg(argc, argv, &i)) || cli_number(o, v, "m", &dopt.criteria.clearance)) return CLI_USAGE;
    } else if (!strcmp(o, "--bounce-min-flight")) {
      if (!(v = cli_arg(argc, argv, &i)) || cli_number(o, v, "s", &dopt.criteria.min_flight)) return CLI_USAGE;
    } else if (!strcmp(o, "--t-max")) {
      if (!(v = cli_arg(argc, argv, &i)) || cli_number(o, v, "s", &t_max)) return CLI_USAGE;
    } else if (!strcmp(o, "--terrain")) {
      if (!(terrain = cli_arg(argc, argv, &i))) return CLI_USAGE;
    } else if (!strcmp(o, "--trace")) {
      if (!(trace = cli_arg(argc, argv, &i))) return CLI_USAGE;
    } else if (!strcmp(o, "--every")) {
      if (!(v = cli_arg(argc, argv, &i)) || cli_count(o, v, 1, INT_MAX, &every)) return CLI_USAGE;
    } else if (!strcmp(o, "--plot")) {
      if (!(plot = cli_arg(argc, argv, &i)) || cli_plot_check(plot)) return CLI_USAGE;
    } else if (!strcmp(o, "--figure-width")) {
      if (!(v = cli_arg(argc, argv, &i)) || cli_figure_width(v, &fig_width)) return CLI_USAGE;
    } else if (!strcmp(o, "--poses")) {
      poses = 1;
    } else if (!strcmp(o, "--animate")) {
      if (!(animate = cli_arg(argc, argv, &i))) return CLI_USAGE;
    } else if (!strcmp(o, "--json")) {
      json = 1;
    } else if (!strcmp(o, "--critical")) {
      critical = 1;
    } else if (!strcmp(o, "--strict")) {
      strict = 1;
    } else {
      cli_error("unknown option '%s' (see `sprung drop --help`)", o);
      return CLI_USAGE;
    }
  }
  if (!have_height) {
    cli_error("drop needs --height H (see `sprung drop --help`)");
    return CLI_USAGE;
  }
  p.stiffness_scale = scale;
  p.tendon_set = set;
  if (!(scale > 0)) {
    cli_error("--stiffness-scale must be positive (got %g)", scale);
    return CLI_USAGE;
  }
  if (!(p.height >= 0) || p.height > 5) {
    cli_error("--height must be between 0 and 5 m (got %g m)", p.height);
    return CLI_USAGE;
  }
  if (!(dopt.criteria.clearance >= 0) || !(dopt.criteria.min_flight >= 0)) {
    cli_error("--bounce-clearance and --bounce-min-flight must be >= 0 (got %g m, %g s)", dopt.criteria.clearance,
              dopt.criteria.min_flight);
    return CLI_USAGE;
  }
  if (!(t_max > 0) || t_max > 60) {
    cli_error("--t-max must be in (0, 60] s (got %g s)", t_max);
    return CLI_USAGE;
  }
  const char* outs[3] = {trace, plot, animate};
  if (cli_check_outputs(outs, 3, NULL, 0)) return CLI_USAGE;
  if (animate && cli_view_check_out(animate)) return CLI_FAIL;
  DropRecord rec;
  memset(&rec, 0, sizeof rec);
  rec.every = (int)every;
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
    rec.trace = spr_trace_open_with(m, tpath, poses || animate ? SPR_TRACE_POSES : 0, err, sizeof err);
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
    if (critical && spr_biobiped_critical_height_with(&p, &o, p.limit, 0.01, 2.0, 0.005, &hc, err, sizeof err) != SPR_OK) {
      cli_error("%s", err);
      rc = CLI_FAIL;
    }
    if (json) {
      print_json(&p, &r, hc);
    } else {
      printf("BioBiped drop test: %s robot", spr_biobiped_variant_name(p.variant));
      if (p.variant == SPR_BIOBIPED_BSEA) printf(" (b-SEA %g x %g N m/rad)", p.stiffness_scale, p.bsea_k);
      if (p.variant == SPR_BIOBIPED_BIOBIPED1) printf(" (tendon set %d)", p.tendon_set);
      printf(", dropped from %.3f m%s%s\n\n", p.height, terrain ? " onto " : "", terrain ? terrain : "");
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
