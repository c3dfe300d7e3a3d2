/* sprung — cli/cmd_walk.c: `sprung walk` runs the standard-man biped of seed 001 walking or
 * running, with a compliant hip, knee or ankle, in motion or torque input, and prints seed 001's
 * metrics. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "sprung/analysis/plot.h"
#include "sprung/robots/report.h"
#include "sprung/robots/standard_man.h"
#include "view.h"
#include "walk_record.h"
#include "record.h"

void help_walk(FILE* out) {
  fputs("usage: sprung walk [--gait walk|run] [--model I|II] [--mode motion|torque]\n"
        "                   [--compliance hip|knee|ankle|none] [--stiffness Ka|Kb|Kc|Kd|Ke|VALUE] [options]\n"
        "\n"
        "Run the 70 kg, 1.72 m standard-man biped of seed 001 (trunk on a wall: x and z only) by\n"
        "human joint-angle profiles, the left leg half a cycle behind the right, and print the mean\n"
        "CoM forward speed, the distance travelled, the joint torque and power peaks at ground impact,\n"
        "the compliant elements' deflection and the energy ledger.\n"
        "\n"
        "  --gait walk|run           Winter walking (1.325 m/s) or Fukuchi 2017 running (3.5 m/s); default walk\n"
        "  --model I|II              I: human ankle profile; II: sole parallel to the ground (ankle =\n"
        "                            knee - hip); default I\n"
        "  --mode motion|torque      motion: the joint angles are prescribed exactly and the torques\n"
        "                            computed; torque: those torques are the inputs; default motion\n"
        "  --torque-mode pd|replay   torque input: pd (default) adds a low-gain PD about the profile to\n"
        "                            the motion input's torques; replay applies them alone (open loop)\n"
        "  --pd-kp H,K,A             the PD's stiffness at hip, knee, ankle, N m/rad (default 500,500,150)\n"
        "  --pd-kd H,K,A             its damping, N m s/rad (default 50,30,6)\n"
        "  --ff-harmonics N          pd: the torques are low-passed (zero phase) at N stride harmonics\n"
        "                            (default 12: 10.5 Hz walking, 16.4 Hz running); 0: unfiltered\n"
        "  --joint-damping C         viscous damping in the six revolutes, N m s/rad (default 0)\n"
        "  --joint-stops on|off      limit each revolute to its input's range +- the margin (default on)\n"
        "  --stop-margin DEG         that margin, degrees (default 10)\n"
        "  --k1-stop-force F|inf     K1 reaches its hard stop at F, N: travel F / K1 (700: seed 001's\n"
        "                            mount, 8 mm at Kc); default inf: unlimited travel\n"
        "  --k1-sides one|two        one: K1 only pushes, held at its free length in extension;\n"
        "                            two (default): linear both ways (a travel limits both)\n",
        out);
  fputs(
        "  --compliance LOC          where K1 goes (both legs): hip, knee, ankle or none; default none\n"
        "  --stiffness K             K1: Ka (rigid), Kb 686700, Kc 87500, Kd 29166.67, Ke 17500 N/m,\n"
        "                            or a value (units allowed: 87.5N/mm); default Kc with a location\n"
        "  --damping C               K1's damping, N s/m (default 1113.7, seed 001 eq. 7)\n"
        "  --duration S              simulated time, s (default 10)\n"
        "  --segments winter|deleva  segment data (default winter: Winter Table 4.1)\n"
        "  --profile fourier|table   the 8-harmonic Fourier fits (default) or the sampled table\n"
        "  --table FILE.csv          a user profile table (pct_gc, hip, knee, ankle in degrees)\n"
        "  --period S                stride time, s (default the data set's)\n"
        "  --dt S|auto               time step, s (default 1e-4 walking, 5e-5 running; auto =\n"
        "                            the step spr_suggest_timestep gives, 2.5e-5 s); the output period of\n"
        "                            an adaptive integrator\n"
        , out);
  fputs(CLI_INTEGRATOR_HELP
        "                            (default euler)\n"
        "  --contact-param KEY=VAL   change the ground contact (k, c, mu_k, mu_s, v_trans, ...)\n"
        "  --foot points|arc         heel and toe spheres, or a row of spheres along an arc that rolls\n"
        "                            over (default points)\n"
        "  --foot-radius R           the arc's radius, m (default 0.3; inf: a flat row)\n"
        "  --foot-spheres N          spheres per foot on the arc (default 9)\n"
        "  --pelvis-tilt A           anterior pelvis tilt the hip data are measured from, rad (units\n"
        "                            allowed: 4deg); the thigh turns by hip - A (default 0)\n"
        "  --terrain FILE            walk on this terrain (a terrain file: a height-field bump, steps,\n"
        "                            meshes; see contact/README.md); the foot spheres stay spheres\n"
        "  --data DIR                data directory holding gait/*.csv (default: $SPRUNG_DATA_DIR,\n"
        "                            else next to the executable, else the source tree's data/)\n"
        "  --trace FILE.csv          write the run every --every seconds (default 0.01)\n"
        "  --every S                 sampling interval of --trace, s\n"
        "  --poses                   the trace also holds body poses and the model's geometry (see\n"
        "                            `sprung view`)\n"
        "  --animate FILE.html       write an animated view of the run (from --trace, with poses, if\n"
        "                            given; else from a temporary trace sampled every 5 ms)\n"
        "  --plot FILE.svg|FILE.pdf  CoM speed, joint angles against their input, torques, GRF (every\n"
        "                            step recorded: each pixel column shows its minimum and maximum)\n"
        "  --figure-width single|double  PDF width: one column (88 mm) or two (180 mm); default double\n"
        "  --strict                  an energy-ledger residual above 5 % of the work put in is an error\n"
        "  --json                    print the metrics as JSON\n"
        "\n"
        "A run that falls (hips below 0.6 x the standing hip height) stops there, prints what it\n"
        "measured and exits with status 1.\n",
        out);
}

static const char* kname(double k) {
  if (!isfinite(k)) return "Ka";
  if (k == SPR_SM_KB) return "Kb";
  if (k == SPR_SM_KC) return "Kc";
  if (k == SPR_SM_KD) return "Kd";
  if (k == SPR_SM_KE) return "Ke";
  return "";
}

static void print_text(const sprStandardManParams* p, const sprWalkResult* r, double mass, double standing) {
  static const char* const jn[3] = {"hip", "knee", "ankle"};
  printf("standard man (%s segments, %.2f kg), %s (%s), Model %s, %s input\n",
         p->segments == SPR_SM_DELEVA ? "de Leva" : "Winter", mass, p->gait == SPR_GAIT_RUN ? "running" : "walking",
         p->table ? p->table : p->source == SPR_GAIT_TABLE ? "table, periodic spline" : "Fourier fit",
         p->model == SPR_SM_MODEL_II ? "II" : "I", p->drive == SPR_SM_TORQUE ? "torque" : "motion");
  if (p->foot == SPR_SM_FOOT_ARC)
    printf("foot: %d spheres on an arc of radius %.3g m; pelvis tilt %.1f deg\n", p->foot_spheres, p->foot_radius,
           p->pelvis_tilt * 180 / M_PI);
  else
    printf("foot: heel and toe spheres; pelvis tilt %.1f deg\n", p->pelvis_tilt * 180 / M_PI);
  if (p->compliance == SPR_SM_NONE || !isfinite(p->stiffness))
    printf("K1: none (all joints rigid)\n");
  else {
    char tr[64] = "unlimited travel";
    if (isfinite(spr_sm_k1_travel(p)))
      snprintf(tr, sizeof tr, "travel %.3g mm to the stop (%g N)", 1e3 * spr_sm_k1_travel(p), p->k1_stop_force);
    printf("K1: %s (both legs), %.6g N/m %s, damping %.6g N s/m, %s, %s; the other joints rigid\n",
           spr_sm_joint_name(p->compliance), p->stiffness, kname(p->stiffness), p->damping,
           p->k1_one_sided ? "compression only" : "both ways", tr);
  }
  if (p->joint_stops)
    printf("joint stops at the input's range +- %.1f deg (%s); joint damping %g N m s/rad\n", p->stop_margin * 180 / M_PI,
           p->stop_stiffness > 0 ? "given stiffness" : "automatic stiffness, critically damped", p->joint_damping);
  else
    printf("no joint stops; joint damping %g N m s/rad\n", p->joint_damping);
  if (p->drive == SPR_SM_TORQUE) {
    if (p->torque_mode == SPR_SM_TORQUE_PD)
      printf("torque input: the motion input's torques (low-passed at %g stride harmonics%s) + PD about the profile,\n"
             "    kp %g / %g / %g N m/rad, kd %g / %g / %g N m s/rad (hip / knee / ankle)\n",
             p->ff_harmonics, p->ff_harmonics > 0 ? "" : ": unfiltered", p->pd_kp[0], p->pd_kp[1], p->pd_kp[2], p->pd_kd[0],
             p->pd_kd[1], p->pd_kd[2]);
    else
      printf("torque input: the motion input's torques replayed open loop\n");
  }
  if (spr_integrator_adaptive(p->integrator))
    printf("%s, rtol %g, atol %g, output period %g s; %.3f s simulated in %.2f s (%.2f us/output)\n\n",
           spr_integrator_name(p->integrator), p->rtol, p->atol, r->dt, r->t_end, r->wall_seconds, r->us_per_step);
  else
    printf("time step %g s (%s); %.3f s simulated in %.2f s (%.2f us/step)\n\n", r->dt,
           p->integrator == SPR_INTEGRATOR_RK4 ? "RK4" : "semi-implicit Euler", r->t_end, r->wall_seconds,
           r->us_per_step);
  printf("mean CoM forward speed   %.3f m/s (after the first gait cycle %.3f m/s)\n", r->mean_speed, r->steady_speed);
  printf("CoM forward speed range  %.3f to %.3f m/s (after the first gait cycle)\n", r->vcom_min, r->vcom_max);
  printf("distance travelled       %.3f m in %.3f s\n", r->distance, r->t_end);
  printf("hip height               mean %.3f m, lowest %.3f m (standing %.3f m)\n", r->hip_height_mean,
         r->hip_height_min, standing);
  printf("\nat ground impact (%d touchdowns; 50 ms after each, touching-down leg)\n", r->nimpact);
  printf("                         %10s %10s %10s\n", jn[0], jn[1], jn[2]);
  printf("  peak torque  [N m]     %10.1f %10.1f %10.1f\n", r->impact_torque[0], r->impact_torque[1], r->impact_torque[2]);
  printf("  mean of peaks [N m]    %10.1f %10.1f %10.1f\n", r->impact_torque_mean[0], r->impact_torque_mean[1],
         r->impact_torque_mean[2]);
  printf("  peak power   [W]       %10.1f %10.1f %10.1f\n", r->impact_power[0], r->impact_power[1], r->impact_power[2]);
  printf("  mean of peaks [W]      %10.1f %10.1f %10.1f\n", r->impact_power_mean[0], r->impact_power_mean[1],
         r->impact_power_mean[2]);
  printf("whole run (after the first cycle)\n");
  printf("  peak torque  [N m]     %10.1f %10.1f %10.1f\n", r->peak_torque[0], r->peak_torque[1], r->peak_torque[2]);
  printf("  peak power   [W]       %10.1f %10.1f %10.1f\n", r->peak_power[0], r->peak_power[1], r->peak_power[2]);
  printf("  positive joint work    %.1f J (cost of transport %.3f)\n", r->work_positive,
         r->distance > 0 ? r->work_positive / (mass * 9.81 * r->distance) : NAN);
  if (p->compliance != SPR_SM_NONE && isfinite(p->stiffness))
    printf("\nK1 deflection            min %.2f mm, max %.2f mm, rms %.2f mm; largest compressive force %.0f N\n",
           1e3 * r->defl_min, 1e3 * r->defl_max, 1e3 * r->defl_rms, r->spring_force_max);
  printf("feet slid                %.3f m while loaded (both feet; force-weighted per foot)\n", r->slip_distance);
  printf("foot loading             heel peak %.0f N (%.2f BW), heel share of the impulse %.1f %%; double support\n"
         "                         %.1f %% of the time, flight %.1f %%\n",
         r->heel_peak, r->heel_peak / (mass * 9.81), 100 * r->heel_share, 100 * r->double_support, 100 * r->flight);
  printf("ground reaction at impact largest %.0f N (%.2f BW), one foot, 50 ms after a touchdown\n", r->impact_grf,
         r->impact_grf / (mass * 9.81));
  if (p->drive == SPR_SM_MOTION)
    printf("\ntracking (motion input)  largest |qdd - prescribed qdd| %.3g rad/s^2, largest angle error %.3g rad\n",
           r->tracking_error, r->tracking_angle);
  else {
    printf("\ndrift (torque input)     joint angle minus input, rms / max [deg]: hip %.2f / %.2f, knee %.2f / %.2f, "
           "ankle %.2f / %.2f\n",
           r->drift_rms[0] * 180 / M_PI, r->drift_max[0] * 180 / M_PI, r->drift_rms[1] * 180 / M_PI,
           r->drift_max[1] * 180 / M_PI, r->drift_rms[2] * 180 / M_PI, r->drift_max[2] * 180 / M_PI);
    if (isnan(r->t_drift)) printf("                         no joint drifted 5 deg off its input\n");
    else printf("                         a joint first drifted 5 deg off its input at t = %.3f s\n", r->t_drift);
  }
  const sprEnergy* e = &r->energy;
  printf("\nenergy ledger [J]        kinetic %.1f, gravity %.1f, elastic %.1f (ground %.2f, K1 %.2f)\n", e->kinetic,
         e->gravity, e->elastic, e->elastic_ground, e->elastic_actuator);
  printf("                         work in %.1f (joint drives), dissipated %.1f (ground %.1f, K1 dampers %.1f)\n",
         e->work_in, e->dissipated, e->dissipated_ground, e->dissipated_actuator);
  printf("                         E - E0 - W_in + W_diss = %.3g (%.2g %% of the work in)\n", e->residual,
         100 * fabs(e->residual) / fmax(fabs(e->work_in), 1e-12));
}

static void print_json(const sprStandardManParams* p, const sprWalkResult* r) {
  char buf[8192];
  size_t n = spr_walk_json(p, r, buf, sizeof buf);
  char* big = n >= sizeof buf ? malloc(n + 1) : NULL;
  if (big) spr_walk_json(p, r, big, n + 1);
  puts(big ? big : buf);
  free(big);
}

static int write_plot(const char* path, const char* title, WalkRecord* r, double period, double width) {
  double* avg = malloc((size_t)(r->n > 0 ? r->n : 1) * sizeof(double));
  if (!avg) return -1;
  int w = r->n > 1 ? (int)floor(period / (r->t[1] - r->t[0]) + 0.5) : 1;
  walk_moving_average(r->vcom_x, r->n, w, avg);
  sprSeries sp[2] = {{"CoM vx", r->t, r->vcom_x, r->n, 0, 1}, {"mean over a stride", r->t, avg, r->n, 1, 2}};
  sprSeries ang[6] = {{"hip", r->t, r->q[0], r->n, 0, 1},   {"hip input", r->t, r->q_ref[0], r->n, 1, 1},
                      {"knee", r->t, r->q[1], r->n, 0, 2},  {"knee input", r->t, r->q_ref[1], r->n, 1, 2},
                      {"ankle", r->t, r->q[2], r->n, 0, 3}, {"ankle input", r->t, r->q_ref[2], r->n, 1, 3}};
  sprSeries tq[3] = {{"hip", r->t, r->tau[0], r->n, 0, 1}, {"knee", r->t, r->tau[1], r->n, 0, 2},
                     {"ankle", r->t, r->tau[2], r->n, 0, 3}};
  sprSeries grf[1] = {{"GRF (both feet)", r->t, r->grf, r->n, 0, 0}};
  sprPanel panels[4] = {{"CoM forward speed", "t [s]", "v [m/s]", sp, 2},
                        {"right leg joint angles (dashed: input profile)", "t [s]", "q [rad]", ang, 6},
                        {"right leg joint torques", "t [s]", "torque [N m]", tq, 3},
                        {"vertical ground reaction force", "t [s]", "GRF [N]", grf, 1}};
  int st = cli_plot(path, title, panels, 4, width);
  free(avg);
  return st == SPR_OK ? 0 : -1;
}

int cmd_walk(int argc, char** argv) {
  sprStandardManParams p = spr_standard_man_default();
  sprWalkOptions o = spr_walk_options_default();
  int json = 0, have_k = 0, strict = 0, poses = 0;
  const char* animate = NULL;
  double every = 0.01, fig_width = SPR_FIGURE_DOUBLE;
  const char *trace = NULL, *plot = NULL, *data = NULL;
  const char* cparam[32];
  int ncparam = 0;
  char msg[512];
  CliIntegrator ci = {p.integrator, p.rtol, p.atol};
  for (int i = 1; i < argc; i++) {
    const char* a = argv[i];
    const char* v = NULL;
    const int r = cli_integrator_option(argc, argv, &i, &ci);
    if (r < 0) return CLI_USAGE;
    if (r > 0) continue;
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      help_walk(stdout);
      return CLI_OK;
    } else if (!strcmp(a, "--json")) {
      json = 1;
      continue;
    } else if (!strcmp(a, "--poses")) {
      poses = 1;
      continue;
    } else if (!strcmp(a, "--strict")) {
      strict = 1;
      continue;
    }
    // every other option takes a value: name an unknown one before asking for its value
    static const char* const valued[] = {"--gait", "--model", "--mode", "--compliance", "--stiffness", "--damping",
                                         "--duration", "--segments", "--profile", "--table", "--period", "--dt",
                                         "--contact-param", "--data", "--trace", "--every", "--plot", "--terrain",
                                         "--animate", "--figure-width", "--foot", "--foot-radius", "--foot-spheres",
                                         "--pelvis-tilt", "--torque-mode", "--pd-kp", "--pd-kd", "--joint-damping",
                                         "--joint-stops", "--stop-margin", "--k1-stop-force", "--k1-sides",
                                         "--ff-harmonics", NULL};
    int known = 0;
    for (int k = 0; valued[k]; k++) known |= !strcmp(a, valued[k]);
    if (!known) {
      cli_error("unknown option '%s' (see `sprung walk --help`)", a);
      return CLI_USAGE;
    }
    if (!(v = cli_arg(argc, argv, &i))) return CLI_USAGE;
    if (!strcmp(a, "--terrain")) {
      o.terrain = v;
    } else if (!strcmp(a, "--gait")) {
      if (spr_gait_parse(v, &p.gait) != SPR_OK) {
        cli_error("--gait '%s' is unknown (walk, run)", v);
        return CLI_USAGE;
      }
    } else if (!strcmp(a, "--model")) {
      if (spr_sm_model_parse(v, &p.model) != SPR_OK) {
        cli_error("--model '%s' is unknown (I, II)", v);
        return CLI_USAGE;
      }
    } else if (!strcmp(a, "--mode")) {
      if (spr_sm_drive_parse(v, &p.drive) != SPR_OK) {
        cli_error("--mode '%s' is unknown (motion, torque)", v);
        return CLI_USAGE;
      }
    } else if (!strcmp(a, "--torque-mode")) {
      if (spr_sm_torque_mode_parse(v, &p.torque_mode) != SPR_OK) {
        cli_error("--torque-mode '%s' is unknown (pd, replay)", v);
        return CLI_USAGE;
      }
    } else if (!strcmp(a, "--pd-kp") || !strcmp(a, "--pd-kd")) {
      double g[3];
      char extra;
      if (sscanf(v, "%lf,%lf,%lf%c", &g[0], &g[1], &g[2], &extra) != 3) {
        cli_error("%s '%s': expected three numbers hip,knee,ankle (%s)", a, v, a[6] == 'p' ? "N m/rad" : "N m s/rad");
        return CLI_USAGE;
      }
      for (int k = 0; k < 3; k++) {
        if (!isfinite(g[k]) || g[k] < 0) {
          cli_error("%s '%s': gains must be finite and not negative", a, v);
          return CLI_USAGE;
        }
        (a[6] == 'p' ? p.pd_kp : p.pd_kd)[k] = g[k];
      }
    } else if (!strcmp(a, "--ff-harmonics")) {
      if (cli_number(a, v, "", &p.ff_harmonics)) return CLI_USAGE;
      if (!(p.ff_harmonics >= 0) || !isfinite(p.ff_harmonics)) {
        cli_error("--ff-harmonics must be a finite number >= 0 (got '%s')", v);
        return CLI_USAGE;
      }
    } else if (!strcmp(a, "--joint-damping")) {
      if (cli_number(a, v, "N*m*s/rad", &p.joint_damping)) return CLI_USAGE;
      if (!(p.joint_damping >= 0)) {
        cli_error("--joint-damping must not be negative (got %g N m s/rad)", p.joint_damping);
        return CLI_USAGE;
      }
    } else if (!strcmp(a, "--joint-stops")) {
      if (strcmp(v, "on") && strcmp(v, "off")) {
        cli_error("--joint-stops '%s' is unknown (on, off)", v);
        return CLI_USAGE;
      }
      p.joint_stops = !strcmp(v, "on");
    } else if (!strcmp(a, "--stop-margin")) {
      double deg;
      if (cli_number(a, v, "", &deg)) return CLI_USAGE;
      if (!(deg >= 0) || deg > 180) {
        cli_error("--stop-margin must be in [0, 180] degrees (got %g)", deg);
        return CLI_USAGE;
      }
      p.stop_margin = deg * M_PI / 180;
    } else if (!strcmp(a, "--k1-stop-force")) {
      if (!strcmp(v, "inf")) p.k1_stop_force = INFINITY;
      else if (cli_number(a, v, "N", &p.k1_stop_force)) return CLI_USAGE;
      if (!(p.k1_stop_force > 0)) {
        cli_error("--k1-stop-force must be positive or inf (got %g N)", p.k1_stop_force);
        return CLI_USAGE;
      }
    } else if (!strcmp(a, "--k1-sides")) {
      if (strcmp(v, "one") && strcmp(v, "two")) {
        cli_error("--k1-sides '%s' is unknown (one, two)", v);
        return CLI_USAGE;
      }
      p.k1_one_sided = !strcmp(v, "one");
    } else if (!strcmp(a, "--compliance")) {
      if (spr_sm_joint_parse(v, &p.compliance) != SPR_OK) {
        cli_error("--compliance '%s' is unknown (hip, knee, ankle, none)", v);
        return CLI_USAGE;
      }
    } else if (!strcmp(a, "--stiffness")) {
      if (spr_sm_stiffness_parse(v, &p.stiffness, msg, sizeof msg) != SPR_OK) {
        cli_error("--stiffness: %s", msg);
        return CLI_USAGE;
      }
      have_k = 1;
    } else if (!strcmp(a, "--damping")) {
      if (cli_number(a, v, "N*s/m", &p.damping)) return CLI_USAGE;
    } else if (!strcmp(a, "--duration")) {
      if (cli_number(a, v, "s", &o.duration)) return CLI_USAGE;
    } else if (!strcmp(a, "--segments")) {
      if (spr_sm_segments_parse(v, &p.segments) != SPR_OK) {
        cli_error("--segments '%s' is unknown (winter, deleva)", v);
        return CLI_USAGE;
      }
    } else if (!strcmp(a, "--profile")) {
      if (spr_gait_source_parse(v, &p.source) != SPR_OK) {
        cli_error("--profile '%s' is unknown (fourier, table)", v);
        return CLI_USAGE;
      }
    } else if (!strcmp(a, "--table")) {
      p.table = v;
    } else if (!strcmp(a, "--period")) {
      if (cli_number(a, v, "s", &p.period)) return CLI_USAGE;
    } else if (!strcmp(a, "--dt")) {
      if (!strcmp(v, "auto")) p.timestep = -1;
      else if (cli_number(a, v, "s", &p.timestep)) return CLI_USAGE;
      else if (!(p.timestep > 0) || p.timestep > 1e-2) {
        cli_error("--dt must be in (0, 0.01] s or auto (got %g s)", p.timestep);
        return CLI_USAGE;
      }
    } else if (!strcmp(a, "--contact-param")) {
      if (ncparam == 32) {
        cli_error("too many --contact-param options");
        return CLI_USAGE;
      }
      cparam[ncparam++] = v;
    } else if (!strcmp(a, "--data")) {
      data = v;
    } else if (!strcmp(a, "--foot")) {
      if (spr_sm_foot_parse(v, &p.foot) != SPR_OK) {
        cli_error("--foot '%s' is unknown (points, arc)", v);
        return CLI_USAGE;
      }
    } else if (!strcmp(a, "--foot-radius")) {
      if (!strcmp(v, "inf")) p.foot_radius = INFINITY;
      else if (cli_number(a, v, "m", &p.foot_radius)) return CLI_USAGE;
    } else if (!strcmp(a, "--foot-spheres")) {
      char* end;
      long nsp = strtol(v, &end, 10);
      if (*end || nsp < 3 || nsp > 32) {
        cli_error("--foot-spheres must be an integer in [3, 32] (got '%s')", v);
        return CLI_USAGE;
      }
      p.foot_spheres = (int)nsp;
    } else if (!strcmp(a, "--pelvis-tilt")) {
      if (cli_number(a, v, "rad", &p.pelvis_tilt)) return CLI_USAGE;
    } else if (!strcmp(a, "--trace")) {
      trace = v;
    } else if (!strcmp(a, "--every")) {
      if (cli_number(a, v, "s", &every)) return CLI_USAGE;
    } else if (!strcmp(a, "--plot")) {
      plot = v;
    } else if (!strcmp(a, "--animate")) {
      animate = v;
    } else if (!strcmp(a, "--figure-width")) {
      if (cli_figure_width(v, &fig_width)) return CLI_USAGE;
    } else {
      cli_error("unknown option '%s' (see `sprung walk --help`)", a);
      return CLI_USAGE;
    }
  }
  if (p.compliance != SPR_SM_NONE && !have_k) p.stiffness = SPR_SM_KC;
  if (p.compliance == SPR_SM_NONE && have_k && isfinite(p.stiffness)) {
    cli_error("--stiffness %g N/m needs --compliance hip, knee or ankle", p.stiffness);
    return CLI_USAGE;
  }
  if (!(o.duration > 0) || o.duration > 600) {
    cli_error("--duration must be in (0, 600] s (got %g s)", o.duration);
    return CLI_USAGE;
  }
  if (!(every > 0)) {
    cli_error("--every must be positive (got %g s)", every);
    return CLI_USAGE;
  }
  if (!(p.damping >= 0)) {
    cli_error("--damping must not be negative (got %g N s/m)", p.damping);
    return CLI_USAGE;
  }
  if (!(p.period >= 0)) {
    cli_error("--period must be positive (got %g s)", p.period);
    return CLI_USAGE;
  }
  for (int c = 0; c < ncparam; c++) {
    char buf[256];
    snprintf(buf, sizeof buf, "%s", cparam[c]);
    char* eq = strchr(buf, '=');
    if (!eq) {
      cli_error("--contact-param '%s': expected KEY=VALUE", cparam[c]);
      return CLI_USAGE;
    }
    *eq = 0;
    if (spr_contact_params_set(&p.contact, buf, eq + 1, msg, sizeof msg) != SPR_OK ||
        spr_contact_params_check(&p.contact, msg, sizeof msg) != SPR_OK) {
      cli_error("--contact-param '%s': %s", cparam[c], msg);
      return CLI_USAGE;
    }
  }
  p.data_dir = cli_data_dir(data, argv[0]);
  p.integrator = ci.integrator;
  p.rtol = ci.rtol;
  p.atol = ci.atol;
  if (animate && cli_view_check_out(animate)) return CLI_FAIL;
  if (plot && cli_plot_check(plot)) return CLI_USAGE;

  // the robot once more, for its reference angles and numbers (the run builds its own)
  sprSpec* s = spr_spec_new();
  sprStandardMan* sm = spr_standard_man_build(s, &p, msg, sizeof msg);
  sprModel* m = sm ? spr_compile(s, msg, sizeof msg) : NULL;
  spr_spec_free(s);
  if (!m) {
    cli_error("%s", msg);
    spr_standard_man_free(sm);
    return CLI_FAIL;
  }
  const double mass = m->total_mass, standing = spr_standard_man_standing_height(sm);
  const double period = spr_gait_profile_period(spr_standard_man_profile(sm));
  spr_model_free(m);

  const char* outs[3] = {trace, plot, animate};
  const char* ins[1] = {p.table};
  if (cli_check_outputs(outs, 3, ins, 1)) {
    spr_standard_man_free(sm);
    return CLI_USAGE;
  }
  WalkRecord rec;
  memset(&rec, 0, sizeof rec);
  rec.every_s = every;
  rec.record_s = plot ? 1e-9 : every; // a plot gets every step
  rec.trace_path = trace;
  rec.trace_flags = poses || animate ? SPR_TRACE_POSES : 0;
  rec.ref = sm;
  char tmp[4096];
  if (animate) {
    if (!(rec.trace_path = cli_animate_trace(trace, tmp, sizeof tmp))) {
      spr_standard_man_free(sm);
      return CLI_FAIL;
    }
    if (!trace) rec.every_s = 0.005;
  }
  if (rec.trace_path || plot) {
    o.hook = walk_record_hook;
    o.user = &rec;
  }
  sprWalkResult r;
  sprStatus st = spr_standard_man_walk(&p, &o, &r, msg, sizeof msg);
  int rc = CLI_OK;
  if (st != SPR_OK) {
    cli_error("%s", msg);
    rc = CLI_FAIL;
  } else {
    if (json) print_json(&p, &r);
    else print_text(&p, &r, mass, standing);
    if (r.fell) {
      cli_error("%s", r.message);
      rc = CLI_FAIL;
    } else if (r.message[0]) {
      fprintf(stderr, "sprung: %s\n", r.message);
    }
    const sprEnergy* e = &r.energy;
    if (rc == CLI_OK && cli_ledger_check("the work put in", e->residual, fmax(fabs(e->work_in), 1e-12), strict))
      rc = CLI_FAIL;
  }
  if (rec.failed) {
    cli_error("%s", rec.err);
    rc = CLI_FAIL;
  }
  if (rec.trace && rc != CLI_OK) {
    spr_trace_abort(rec.trace); // no partial trace; an existing file stays as it was
  } else if (rec.trace && spr_trace_close(rec.trace) != SPR_OK) {
    cli_error("writing %s failed", rec.trace_path);
    rc = CLI_FAIL;
  }
  rec.trace = NULL;
  if (animate) {
    if (st == SPR_OK && !rec.failed) {
      if (cli_animate_finish(rec.trace_path, trace, animate, "sprung walk")) rc = CLI_FAIL;
    } else if (!trace) {
      remove(rec.trace_path);
    }
  }
  if (st == SPR_OK && plot) {
    char title[160];
    snprintf(title, sizeof title, "standard man %s, Model %s, %s input, K1 %s %s", spr_gait_name(p.gait),
             p.model == SPR_SM_MODEL_II ? "II" : "I", p.drive == SPR_SM_TORQUE ? "torque" : "motion",
             spr_sm_joint_name(p.compliance), isfinite(p.stiffness) ? kname(p.stiffness) : "rigid");
    if (write_plot(plot, title, &rec, period, fig_width)) rc = CLI_FAIL; // cli_plot said why
  }
  walk_record_free(&rec);
  spr_standard_man_free(sm);
  return rc;
}
