/* sprung — cli/cmd_walk.c: `sprung walk` runs the standard-man biped of seed 001 walking or
 * running, with a compliant hip, knee or ankle, in motion or torque input, and prints seed 001's
 * metrics. */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "sprung/analysis/plot.h"
#include "sprung/robots/report.h"
#include "sprung/robots/standard_man.h"
#include "view.h"
#include "walk_record.h"
#include "record.h"

typedef struct {
  sprStandardManParams p;
  sprWalkOptions o;
  CliIntegrator ci;
  CliRunOutputs ro;
  CliPlotOpts plot;
  int have_k, have_margin, ncparam;
  const char* cparam[32];
  double every, stop_margin_deg;
  const char *trace, *data;
} WalkArgs;

_Static_assert(sizeof(sprGait) == sizeof(int) && sizeof(sprSmModel) == sizeof(int) &&
                   sizeof(sprSmDrive) == sizeof(int) && sizeof(sprSmTorqueMode) == sizeof(int) &&
                   sizeof(sprSmJoint) == sizeof(int) && sizeof(sprSmSegments) == sizeof(int) &&
                   sizeof(sprGaitSource) == sizeof(int) && sizeof(sprSmFoot) == sizeof(int) &&
                   sizeof(sprBackendType) == sizeof(int),
               "the enum options are stored as ints");

// --pd-kp / --pd-kd H,K,A
static int parse_gains(const CliOpt* o, const char* v, void* base) {
  sprStandardManParams* p = &((WalkArgs*)base)->p;
  const int kp = o->name[6] == 'p';
  double g[3];
  char extra;
  if (sscanf(v, "%lf,%lf,%lf%c", &g[0], &g[1], &g[2], &extra) != 3) {
    cli_error("%s '%s': expected three numbers hip,knee,ankle (%s)", o->name, v, kp ? "N m/rad" : "N m s/rad");
    return CLI_USAGE;
  }
  for (int k = 0; k < 3; k++) {
    if (!isfinite(g[k]) || g[k] < 0) {
      cli_error("%s '%s': gains must be finite and not negative", o->name, v);
      return CLI_USAGE;
    }
    (kp ? p->pd_kp : p->pd_kd)[k] = g[k];
  }
  return 0;
}

static int parse_stiffness(const CliOpt* o, const char* v, void* base) {
  char msg[512];
  if (spr_sm_stiffness_parse(v, &((WalkArgs*)base)->p.stiffness, msg, sizeof msg) != SPR_OK) {
    cli_error("%s: %s", o->name, msg);
    return CLI_USAGE;
  }
  return 0;
}

static const CliChoice kGaits[] = {{"walk", SPR_GAIT_WALK, 0}, {"run", SPR_GAIT_RUN, 0}, {NULL, 0, 0}};
static const CliChoice kModels[] = {{"I", SPR_SM_MODEL_I, 0},
                                    {"II", SPR_SM_MODEL_II, 0},
                                    {"1", SPR_SM_MODEL_I, 1},
                                    {"2", SPR_SM_MODEL_II, 1},
                                    {NULL, 0, 0}};
static const CliChoice kDrives[] = {{"motion", SPR_SM_MOTION, 0}, {"torque", SPR_SM_TORQUE, 0}, {NULL, 0, 0}};
static const CliChoice kTorqueModes[] = {{"pd", SPR_SM_TORQUE_PD, 0},
                                         {"replay", SPR_SM_TORQUE_REPLAY, 0},
                                         {"feedback", SPR_SM_TORQUE_FEEDBACK, 0},
                                         {NULL, 0, 0}};
static const CliChoice kOnOff[] = {{"on", 1, 0}, {"off", 0, 0}, {NULL, 0, 0}};
static const CliChoice kSides[] = {{"one", 1, 0}, {"two", 0, 0}, {NULL, 0, 0}};
static const CliChoice kJoints[] = {{"hip", SPR_SM_HIP, 0},
                                    {"knee", SPR_SM_KNEE, 0},
                                    {"ankle", SPR_SM_ANKLE, 0},
                                    {"none", SPR_SM_NONE, 0},
                                    {NULL, 0, 0}};
static const CliChoice kSegments[] = {{"winter", SPR_SM_WINTER, 0}, {"deleva", SPR_SM_DELEVA, 0}, {NULL, 0, 0}};
static const CliChoice kProfiles[] = {{"fourier", SPR_GAIT_FOURIER, 0}, {"table", SPR_GAIT_TABLE, 0}, {NULL, 0, 0}};
static const CliChoice kFeet[] = {{"points", SPR_SM_FOOT_POINTS, 0}, {"arc", SPR_SM_FOOT_ARC, 0}, {NULL, 0, 0}};

#define OFF(m) offsetof(WalkArgs, m)
static const CliOpt kWalkOpts[] = {
    {.name = "--gait",
     .kind = CLI_OPT_ENUM,
     .off = OFF(p.gait),
     .choices = kGaits,
     .help = "Winter walking (1.325 m/s) or Fukuchi 2017 running (3.5 m/s)",
     .dflt = "walk"},
    {.name = "--model",
     .kind = CLI_OPT_ENUM,
     .off = OFF(p.model),
     .choices = kModels,
     .help = "I: human ankle profile; II: sole parallel to the ground (ankle = knee - hip)",
     .dflt = "I"},
    {.name = "--mode",
     .kind = CLI_OPT_ENUM,
     .off = OFF(p.drive),
     .choices = kDrives,
     .help = "motion: the joint angles are prescribed exactly and the torques computed; torque: those torques are "
             "the inputs",
     .dflt = "motion"},
    {.name = "--torque-mode",
     .kind = CLI_OPT_ENUM,
     .off = OFF(p.torque_mode),
     .choices = kTorqueModes,
     .help = "torque input: pd adds a low-gain PD about the profile to the motion input's torques; replay applies "
             "them alone (open loop); feedback: PD on the profile plus the leg's measured load, no recorded torques",
     .dflt = "pd"},
    {.name = "--pd-kp",
     .kind = CLI_OPT_CUSTOM,
     .parse = parse_gains,
     .meta = "H,K,A",
     .help = "the PD's stiffness at hip, knee, ankle, N m/rad",
     .dflt = "500,500,150"},
    {.name = "--pd-kd",
     .kind = CLI_OPT_CUSTOM,
     .parse = parse_gains,
     .meta = "H,K,A",
     .help = "its damping, N m s/rad",
     .dflt = "50,30,6"},
    {.name = "--ff-harmonics",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(p.ff_harmonics),
     .meta = "N",
     .unit = "",
     .lim = CLI_GE_LO,
     .why = "must be a finite number >= 0",
     .help = "pd: the torques are low-passed (zero phase) at N stride harmonics; 0: unfiltered",
     .dflt = "12: 10.5 Hz walking, 16.4 Hz running"},
    {.name = "--joint-damping",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(p.joint_damping),
     .meta = "C",
     .unit = "N*m*s/rad",
     .lim = CLI_GE_LO,
     .why = "must not be negative",
     .help = "viscous damping in the six revolutes, N m s/rad",
     .dflt = "0"},
    {.name = "--joint-stops",
     .kind = CLI_OPT_ENUM,
     .off = OFF(p.joint_stops),
     .choices = kOnOff,
     .help = "limit each revolute to its input's range +- the margin",
     .dflt = "on"},
    {.name = "--stop-margin",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(stop_margin_deg),
     .seen = CLI_SEEN(WalkArgs, have_margin),
     .meta = "DEG",
     .unit = "",
     .lim = CLI_GE_LO | CLI_LE_HI,
     .lo = 0,
     .hi = 180,
     .why = "must be in [0, 180] degrees",
     .help = "that margin, degrees",
     .dflt = "10"},
    {.name = "--k1-stop-force",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(p.k1_stop_force),
     .meta = "F|inf",
     .unit = "N",
     .lim = CLI_GT_LO,
     .why = "must be positive or inf",
     .word = "inf",
     .word_value = INFINITY,
     .help = "K1 reaches its hard stop at F, N: travel F / K1 (700: seed 001's mount, 8 mm at Kc); inf: unlimited "
             "travel",
     .dflt = "inf"},
    {.name = "--k1-sides",
     .kind = CLI_OPT_ENUM,
     .off = OFF(p.k1_one_sided),
     .choices = kSides,
     .help = "one: K1 only pushes, held at its free length in extension; two: linear both ways (a travel limits "
             "both)",
     .dflt = "two"},
    {.name = "--compliance",
     .kind = CLI_OPT_ENUM,
     .off = OFF(p.compliance),
     .choices = kJoints,
     .meta = "LOC",
     .help = "where K1 goes (both legs): hip, knee, ankle or none",
     .dflt = "none"},
    {.name = "--stiffness",
     .kind = CLI_OPT_CUSTOM,
     .parse = parse_stiffness,
     .seen = CLI_SEEN(WalkArgs, have_k),
     .meta = "K",
     .help = "K1: Ka (rigid), Kb 686700, Kc 87500, Kd 29166.67, Ke 17500 N/m, or a value (units allowed: "
             "87.5N/mm)",
     .dflt = "Kc with a location"},
    {.name = "--damping",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(p.damping),
     .meta = "C",
     .unit = "N*s/m",
     .lim = CLI_GE_LO,
     .why = "must not be negative",
     .help = "K1's damping, N s/m",
     .dflt = "1113.7, seed 001 eq. 7"},
    {.name = "--duration",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(o.duration),
     .meta = "S",
     .unit = "s",
     .lim = CLI_GT_LO | CLI_LE_HI,
     .lo = 0,
     .hi = 600,
     .why = "must be in (0, 600] s",
     .help = "simulated time, s",
     .dflt = "10"},
    {.name = "--segments",
     .kind = CLI_OPT_ENUM,
     .off = OFF(p.segments),
     .choices = kSegments,
     .help = "segment data (winter: Winter Table 4.1)",
     .dflt = "winter"},
    {.name = "--profile",
     .kind = CLI_OPT_ENUM,
     .off = OFF(p.source),
     .choices = kProfiles,
     .help = "the 8-harmonic Fourier fits or the sampled table",
     .dflt = "fourier"},
    {.name = "--table",
     .kind = CLI_OPT_STRING,
     .off = OFF(p.table),
     .meta = "FILE.csv",
     .help = "a user profile table (pct_gc, hip, knee, ankle in degrees)"},
    {.name = "--period",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(p.period),
     .meta = "S",
     .unit = "s",
     .lim = CLI_GE_LO,
     .why = "must be positive",
     .help = "stride time, s",
     .dflt = "the data set's"},
    {.name = "--dt",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(p.timestep),
     .meta = "S|auto",
     .unit = "s",
     .lim = CLI_GT_LO | CLI_LE_HI,
     .lo = 0,
     .hi = 1e-2,
     .why = "must be in (0, 0.01] s or auto",
     .word = "auto",
     .word_value = -1,
     .help = "time step, s (auto = the step spr_suggest_timestep gives, 2.5e-5 s); the output period of an "
             "adaptive integrator",
     .dflt = "1e-4 walking, 5e-5 running"},
    {.kind = CLI_OPT_GROUP, .group = cli_integrator_group, .off = OFF(ci), .help = "(default euler)"},
    {.kind = CLI_OPT_GROUP, .group = cli_backend_group, .off = OFF(p.backend)},
    {.name = "--contact-param",
     .kind = CLI_OPT_LIST,
     .off = OFF(cparam),
     .count_off = OFF(ncparam),
     .max = 32,
     .meta = "KEY=VAL",
     .help = "change the ground contact (k, c, mu_k, mu_s, v_trans, ...)"},
    {.name = "--foot",
     .kind = CLI_OPT_ENUM,
     .off = OFF(p.foot),
     .choices = kFeet,
     .help = "heel and toe spheres, or a row of spheres along an arc that rolls over",
     .dflt = "points"},
    {.name = "--foot-radius",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(p.foot_radius),
     .meta = "R",
     .unit = "m",
     .word = "inf",
     .word_value = INFINITY,
     .help = "the arc's radius, m (inf: a flat row)",
     .dflt = "0.3"},
    {.name = "--foot-spheres",
     .kind = CLI_OPT_INT,
     .off = OFF(p.foot_spheres),
     .meta = "N",
     .lo = 3,
     .hi = 32,
     .why = "must be an integer in [3, 32]",
     .help = "spheres per foot on the arc",
     .dflt = "9"},
    {.name = "--pelvis-tilt",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(p.pelvis_tilt),
     .meta = "A",
     .unit = "rad",
     .help = "anterior pelvis tilt the hip data are measured from, rad (units allowed: 4deg); the thigh turns by "
             "hip - A",
     .dflt = "0"},
    {.name = "--terrain",
     .kind = CLI_OPT_STRING,
     .off = OFF(o.terrain),
     .meta = "FILE",
     .help = "walk on this terrain (a terrain file: a height-field bump, steps, meshes; see contact/README.md); the "
             "foot spheres stay spheres"},
    {.name = "--data",
     .kind = CLI_OPT_STRING,
     .off = OFF(data),
     .meta = "DIR",
     .help = "data directory holding gait/*.csv",
     .dflt = "$SPRUNG_DATA_DIR, else next to the executable, else the "
             "source tree's data/"},
    {.name = "--trace",
     .kind = CLI_OPT_STRING,
     .off = OFF(trace),
     .meta = "FILE.csv",
     .help = "write the run every --every seconds"},
    {.name = "--every",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(every),
     .meta = "S",
     .unit = "s",
     .lim = CLI_GT_LO,
     .why = "must be positive",
     .help = "sampling interval of --trace, s",
     .dflt = "0.01"},
    {.kind = CLI_OPT_GROUP,
     .group = cli_run_output_group,
     .off = OFF(ro),
     .help = "(--animate without --trace: a temporary trace sampled every 5 ms)"},
    {.kind = CLI_OPT_GROUP,
     .group = cli_plot_group,
     .off = OFF(plot),
     .help = "(the plot: CoM speed, joint angles against their input, torques, GRF; every step recorded, each "
             "pixel column shows its minimum and maximum)"},
    {.name = NULL}};
#undef OFF

static const CliSpec kWalk = {
    .name = "walk",
    .usage =
        "usage: sprung walk [--gait walk|run] [--model I|II] [--mode motion|torque]\n"
        "                   [--compliance hip|knee|ankle|none] [--stiffness Ka|Kb|Kc|Kd|Ke|VALUE] [options]",
    .about =
        "Run the 70 kg, 1.72 m standard-man biped of seed 001 (trunk on a wall: x and z only) by\n"
        "human joint-angle profiles, the left leg half a cycle behind the right, and print the mean\n"
        "CoM forward speed, the distance travelled, the joint torque and power peaks at ground impact,\n"
        "the compliant elements' deflection and the energy ledger.",
    .opts = kWalkOpts,
    .epilog =
        "\nA run that falls (hips below 0.6 x the standing hip height) stops there, prints what it\n"
        "measured and exits with status 1.\n",
};

void help_walk(FILE* out) { cli_help(&kWalk, out); }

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
         p->table                      ? p->table
         : p->source == SPR_GAIT_TABLE ? "table, periodic spline"
                                       : "Fourier fit",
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
    printf("joint stops at the input's range +- %.1f deg (%s); joint damping %g N m s/rad\n",
           p->stop_margin * 180 / M_PI,
           p->stop_stiffness > 0 ? "given stiffness" : "automatic stiffness, critically damped", p->joint_damping);
  else
    printf("no joint stops; joint damping %g N m s/rad\n", p->joint_damping);
  if (p->drive == SPR_SM_TORQUE) {
    if (p->torque_mode == SPR_SM_TORQUE_PD)
      printf(
          "torque input: the motion input's torques (low-passed at %g stride harmonics%s) + PD about the profile,\n"
          "    kp %g / %g / %g N m/rad, kd %g / %g / %g N m s/rad (hip / knee / ankle)\n",
          p->ff_harmonics, p->ff_harmonics > 0 ? "" : ": unfiltered", p->pd_kp[0], p->pd_kp[1], p->pd_kp[2],
          p->pd_kd[0], p->pd_kd[1], p->pd_kd[2]);
    else
      printf("torque input: the motion input's torques replayed open loop\n");
  }
  if (spr_integrator_adaptive(p->integrator))
    printf("%s, rtol %g, atol %g, output period %g s, %s backend; %.3f s simulated in %.2f s (%.2f us/output)\n\n",
           spr_integrator_name(p->integrator), p->rtol, p->atol, r->dt, spr_backend_name(p->backend), r->t_end,
           r->wall_seconds, r->us_per_step);
  else
    printf("time step %g s (%s), %s backend; %.3f s simulated in %.2f s (%.2f us/step)\n\n", r->dt,
           p->integrator == SPR_INTEGRATOR_RK4 ? "RK4" : "semi-implicit Euler", spr_backend_name(p->backend), r->t_end,
           r->wall_seconds, r->us_per_step);
  printf("mean CoM forward speed   %.3f m/s (after the first gait cycle %.3f m/s)\n", r->mean_speed, r->steady_speed);
  printf("CoM forward speed range  %.3f to %.3f m/s (after the first gait cycle)\n", r->vcom_min, r->vcom_max);
  printf("distance travelled       %.3f m in %.3f s\n", r->distance, r->t_end);
  printf("hip height               mean %.3f m, lowest %.3f m (standing %.3f m)\n", r->hip_height_mean,
         r->hip_height_min, standing);
  printf("\nat ground impact (%d touchdowns; 50 ms after each, touching-down leg)\n", r->nimpact);
  printf("                         %10s %10s %10s\n", jn[0], jn[1], jn[2]);
  printf("  peak torque  [N m]     %10.1f %10.1f %10.1f\n", r->impact_torque[0], r->impact_torque[1],
         r->impact_torque[2]);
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
  printf(
      "foot loading             heel peak %.0f N (%.2f BW), heel share of the impulse %.1f %%; double support\n"
      "                         %.1f %% of the time, flight %.1f %%\n",
      r->heel_peak, r->heel_peak / (mass * 9.81), 100 * r->heel_share, 100 * r->double_support, 100 * r->flight);
  printf("ground reaction at impact largest %.0f N (%.2f BW), one foot, 50 ms after a touchdown\n", r->impact_grf,
         r->impact_grf / (mass * 9.81));
  if (p->drive == SPR_SM_MOTION)
    printf("\ntracking (motion input)  largest |qdd - prescribed qdd| %.3g rad/s^2, largest angle error %.3g rad\n",
           r->tracking_error, r->tracking_angle);
  else {
    printf(
        "\ndrift (torque input)     joint angle minus input, rms / max [deg]: hip %.2f / %.2f, knee %.2f / %.2f, "
        "ankle %.2f / %.2f\n",
        r->drift_rms[0] * 180 / M_PI, r->drift_max[0] * 180 / M_PI, r->drift_rms[1] * 180 / M_PI,
        r->drift_max[1] * 180 / M_PI, r->drift_rms[2] * 180 / M_PI, r->drift_max[2] * 180 / M_PI);
    if (isnan(r->t_drift))
      printf("                         no joint drifted 5 deg off its input\n");
    else
      printf("                         a joint first drifted 5 deg off its input at t = %.3f s\n", r->t_drift);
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
  sprSeries tq[3] = {{"hip", r->t, r->tau[0], r->n, 0, 1},
                     {"knee", r->t, r->tau[1], r->n, 0, 2},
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
  WalkArgs a;
  memset(&a, 0, sizeof a);
  a.p = spr_standard_man_default();
  a.o = spr_walk_options_default();
  a.ci = (CliIntegrator){a.p.integrator, a.p.rtol, a.p.atol, 0};
  a.plot.width_mm = SPR_FIGURE_DOUBLE;
  a.every = 0.01;
  const int pr = cli_parse(&kWalk, argc, argv, &a);
  if (pr) return pr == CLI_HELP_SHOWN ? CLI_OK : pr;
  sprStandardManParams p = a.p;
  sprWalkOptions o = a.o;
  const CliIntegrator ci = a.ci;
  const int json = a.ro.json, strict = a.ro.strict, poses = a.ro.poses;
  const char *animate = a.ro.animate, *trace = a.trace, *plot = a.plot.path, *data = a.data;
  const double every = a.every, fig_width = a.plot.width_mm;
  char msg[512];
  if (a.have_margin) p.stop_margin = a.stop_margin_deg * M_PI / 180;
  if (p.compliance != SPR_SM_NONE && !a.have_k) p.stiffness = SPR_SM_KC;
  if (p.compliance == SPR_SM_NONE && a.have_k && isfinite(p.stiffness)) {
    cli_error("--stiffness %g N/m needs --compliance hip, knee or ankle", p.stiffness);
    return CLI_USAGE;
  }
  for (int c = 0; c < a.ncparam; c++)
    if (cli_contact_param(&p.contact, a.cparam[c])) return CLI_USAGE;
  p.data_dir = cli_data_dir(data, argv[0]);
  p.integrator = ci.integrator;
  p.rtol = ci.rtol;
  p.atol = ci.atol;
  if (animate && cli_view_check_out(animate)) return CLI_FAIL;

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
  if (cli_check_outputs_terrain(outs, 3, &o.terrain, 1, ins, 1)) { // the terrain and its files too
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
    if (json)
      print_json(&p, &r);
    else
      print_text(&p, &r, mass, standing);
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
