/* sprung — studies/study_seed003.c: `sprung study seed003` reruns seed 003's Tables II-IV with the
 * paper's value, sprung's value and the difference side by side, checks the paper's four
 * findings, finds the critical heights, and draws Figs. 5-8. Its runs (the drops and the
 * critical-height searches) are the points of an in-process sweep recorded in DIR/runs.db
 * (study_db.h): they spread over --jobs threads, a rerun reads back what is recorded, and the
 * tables and figures are built from the database. */
#include <math.h>
#include <stdlib.h>
#include <stddef.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "studies.h"
#include "record.h"
#include "sprung/analysis/plot.h"
#include "sprung/robots/robots.h"
#include "finding.h"
#include "json_out.h"
#include "study_db.h"

enum { M_ER, M_HOP, M_CLEAR, M_DUTY, M_FLIGHT, M_TMA, M_TMK, M_TMH, M_TJA, M_TJK, M_TJH, M_GRF, NMET };
static const char* const kMetName[NMET] = {"energy_restitution_pct", "hopping_height_m", "ground_clearance_m",
                                           "duty_factor_pct", "flight_ms", "tauM_ankle_Nm", "tauM_knee_Nm",
                                           "tauM_hip_Nm", "tauJ_ankle_Nm", "tauJ_knee_Nm", "tauJ_hip_Nm", "grf_leg_N"};
#define NA NAN

typedef struct {
  const char* table;
  const char* label;
  sprBioBipedVariant variant;
  double height, scale;
  int set;
  int npaper;
  double paper[4][NMET]; // per bounce
} Case;

// seed 003 Tables II, III and IV as printed (NA: not given)
static const Case kCases[] = {
    {"II", "stiff 0.05 m", SPR_BIOBIPED_STIFF, 0.05, 1, 1, 1,
     {{17.15, 0.036, 0.004, 52.49, 85, 13.89, 3.67, 0.95, NA, NA, NA, 188.32}}},
    {"II", "stiff 0.10 m", SPR_BIOBIPED_STIFF, 0.10, 1, 1, 1,
     {{13.12, 0.036, 0.009, 52.49, 85, 19.16, 4.9, 1.38, NA, NA, NA, 258.4}}},
    {"II", "stiff 0.15 m", SPR_BIOBIPED_STIFF, 0.15, 1, 1, 1,
     {{11.05, 0.036, 0.012, 52.49, 85, 23.54, 5.91, 1.73, NA, NA, NA, 316}}},
    {"III", "b-SEA 1 x 87", SPR_BIOBIPED_BSEA, 0.15, 1, 1, 2,
     {{26.9, 0.082, 0.035, 40.14, 169, 9.51, 2.63, 0.83, 21.03, 6.39, 1.98, 224.6},
      {31.99, 0.034, 0.006, 64.10, 69, NA, NA, NA, NA, NA, NA, 132.38}}},
    {"III", "b-SEA 5 x 87", SPR_BIOBIPED_BSEA, 0.15, 5, 1, 1,
     {{12.71, 0.048, 0.014, 47.09, 108, 9.55, 2.52, 0.42, 23.79, 7.17, 1.38, 307.78}}},
    {"III", "b-SEA 10 x 87", SPR_BIOBIPED_BSEA, 0.15, 10, 1, 1,
     {{11.33, 0.044, 0.012, 48.48, 101, 9.22, 2.4, 0.39, 23.75, 6.23, 1.31, 317.71}}},
    {"III", "b-SEA 20 x 87", SPR_BIOBIPED_BSEA, 0.15, 20, 1, 1,
     {{10.71, 0.043, 0.011, 49.48, 97, 8.97, 2.45, 0.53, 23.57, 6.23, 1.46, 321.11}}},
    {"IV", "BioBiped1 Set 1", SPR_BIOBIPED_BIOBIPED1, 0.15, 1, 1, 1,
     {{31.3, 0.11, 0.032, 51.88, 165, 4.52, 3.85, 1.95, 11.36, 7.16, 4.46, 213.11}}},
    {"IV", "BioBiped1 Set 2", SPR_BIOBIPED_BIOBIPED1, 0.15, 1, 2, 4,
     {{44.61, 0.118, 0.066, 35.73, 222, 6.77, 5.63, 1.57, 21.09, 6.11, 3.62, 205.18},
      {53.08, 0.070, 0.030, 45.52, 151, NA, NA, NA, NA, NA, NA, 155.16},
      {54.90, 0.043, 0.012, 57.83, 96, NA, NA, NA, NA, NA, NA, 122.13},
      {59.08, 0.028, 0.003, 75.25, 48, NA, NA, NA, NA, NA, NA, 96.70}}},
};
enum { NCASE = sizeof kCases / sizeof kCases[0] };

static void metrics(const sprDropBounce* b, double* v) {
  v[M_ER] = 100 * b->energy_restitution;
  v[M_HOP] = b->hopping_height;
  v[M_CLEAR] = b->ground_clearance;
  v[M_DUTY] = 100 * b->duty_factor;
  v[M_FLIGHT] = 1e3 * b->flight_time;
  for (int g = 0; g < 3; g++) {
    v[M_TMA + g] = b->peak_gearbox[2 - g];
    v[M_TJA + g] = b->peak_joint[2 - g];
  }
  v[M_GRF] = b->peak_grf_leg; // Table II-IV's GRF read as one leg's peak (robots/README.md)
}

static int g_progress = 0;

static void progress(const char* what) {
  if (g_progress) fprintf(stderr, "\r\033[K  %s", what);
}

static sprStatus run(const sprBioBipedParams* p, const sprDropOptions* integ, DropRecord* rec, sprDropResult* r,
                     char* err, size_t errsz) {
  sprDropOptions o = *integ;
  if (rec) {
    memset(rec, 0, sizeof *rec);
    rec->every = o.dt < 1e-3 ? (int)lround(1e-3 / o.dt) : 1; // the figures' series: every 1 ms
    o.hook = drop_record_hook;
    o.user = rec;
  }
  return spr_biobiped_drop(p, &o, r, err, errsz);
}

// ---------------------------------------------------------------- the runs as sweep points

enum { P_CASE, P_BSEA, P_BB1, P_EXTRA, P_CRITICAL };
typedef struct {
  int kind, index; // P_CASE: kCases[index]; P_BSEA: H[index]; P_BB1: H7[index]; P_EXTRA: kExtra[index]; P_CRITICAL: variant
  sprBioBipedVariant variant;
  double height, scale;
  int set, record;
  int losses;      // 1: spr_biobiped_losses(on)
  int bsea_set2;   // 1: the b-SEA robot with Set 2's joint stiffnesses (kBseaSet2)
} Point;

// seed 003 section IV: "a b-SEA robot with the parameters of Set 2 (87, 56, 56 N m/rad for the
// hip, knee and ankle joint)"
static const double kBseaSet2[3] = {87, 56, 56};

// runs beyond Tables II-IV, at 15 cm: the b-SEA robot with Set 2's stiffnesses (section IV's
// finding), and BioBiped1 Set 1 and Set 2 with the actuation losses on
static const Point kExtra[] = {
    {P_EXTRA, 0, SPR_BIOBIPED_BSEA, 0.15, 1, 1, 1, 0, 1},
    {P_EXTRA, 1, SPR_BIOBIPED_BIOBIPED1, 0.15, 1, 1, 0, 1, 0},
    {P_EXTRA, 2, SPR_BIOBIPED_BIOBIPED1, 0.15, 1, 2, 0, 1, 0},
};
enum { NEXTRA = sizeof kExtra / sizeof kExtra[0] };

typedef struct {
  sprBioBipedParams base;
  sprDropOptions integ; // integrator, dt, tolerances of every run
  Point pt[NCASE + NEXTRA + 12];
  int n;
} Plan;

static const double kH[3] = {0.05, 0.10, 0.15}, kH7[4] = {0.10, 0.40, 1.00, 1.40};

// the robot a point runs
static sprBioBipedParams point_params(const Plan* pl, const Point* p) {
  sprBioBipedParams q = pl->base;
  q.variant = p->variant;
  q.height = p->height;
  q.stiffness_scale = p->scale;
  q.tendon_set = p->set;
  if (p->losses) spr_biobiped_losses(&q, 1);
  if (p->bsea_set2) memcpy(q.bsea_joint_k, kBseaSet2, sizeof kBseaSet2);
  return q;
}

static void add_point(Plan* pl, Sweep* sw, Point p) {
  char h[32], sc[32], set[16], ms[32], cs[32], in[160], a[32], b[32], c[32];
  study_num_text(p.height, h, sizeof h);
  study_num_text(p.scale, sc, sizeof sc);
  snprintf(set, sizeof set, "%d", p.set);
  study_num_text(pl->base.mass_scale, ms, sizeof ms);
  study_num_text(pl->base.contact_share, cs, sizeof cs);
  study_num_text(pl->integ.dt, a, sizeof a);
  study_num_text(pl->integ.rtol, b, sizeof b);
  study_num_text(pl->integ.atol, c, sizeof c);
  if (spr_integrator_adaptive(pl->integ.integrator))
    snprintf(in, sizeof in, "%s dt=%s rtol=%s atol=%s", spr_integrator_name(pl->integ.integrator), a, b, c);
  else
    snprintf(in, sizeof in, "%s dt=%s", spr_integrator_name(pl->integ.integrator), a);
  const char* v[11] = {p.kind == P_CRITICAL ? "critical_height" : "drop", spr_biobiped_variant_name(p.variant),
                       p.kind == P_CRITICAL ? "-" : h, sc, set, ms, cs, p.record ? "yes" : "no", p.losses ? "on" : "off",
                       p.bsea_set2 ? "87/56/56" : "-", in};
  if (sweep_add_point(sw, v) >= 0) pl->pt[pl->n++] = p;
}

// one point: a drop ({"drop": the drop's JSON, "series": its record}) or a critical-height
// search ({"critical_height": m})
static void run_point(const Sweep* sw, int i, void* user, SweepResult* r) {
  (void)sw;
  const Plan* pl = user;
  const Point* p = &pl->pt[i];
  cJSON* o = cJSON_CreateObject();
  if (p->kind == P_CRITICAL) {
    sprBioBipedParams q = point_params(pl, p);
    double h = NAN;
    if (spr_biobiped_critical_height_with(&q, &pl->integ, pl->base.limit, 0.01, 2.0, 0.005, &h, r->error,
                                          sizeof r->error) != SPR_OK) {
      cJSON_Delete(o);
      return;
    }
    sj_add_num(o, "critical_height", h);
  } else {
    DropRecord rec;
    sprDropResult d;
    char err[512];
    sprBioBipedParams q = point_params(pl, p);
    if (run(&q, &pl->integ, p->record ? &rec : NULL, &d, err, sizeof err) != SPR_OK) {
      snprintf(r->error, sizeof r->error, "%s", err);
      if (p->record) drop_record_free(&rec);
      cJSON_Delete(o);
      return;
    }
    sj_add(o, "drop", study_drop_node(&q, &d));
    if (p->record) {
      sj_add(o, "series", drop_record_tree(&rec));
      drop_record_free(&rec);
    }
  }
  study_result(r, o);
}

// point i read back: its drop (and record, if rec) or its critical height
static int read_drop(SweepDb* db, const Sweep* sw, int i, sprDropResult* d, DropRecord* rec, char* err, size_t errsz) {
  cJSON* o = study_db_point(db, sw, i, err, errsz);
  if (!o) return -1;
  drop_result_from_json(cJSON_GetObjectItemCaseSensitive(o, "drop"), d);
  int rc = 0;
  if (rec && drop_record_from_json(cJSON_GetObjectItemCaseSensitive(o, "series"), rec)) {
    snprintf(err, errsz, "point %d of %.400s has no complete time series", i, sw->database);
    rc = -1;
  }
  cJSON_Delete(o);
  return rc;
}

static void print_row(const char* what, const double* v) {
  printf("  %-7s", what);
  for (int k = 0; k < NMET; k++) {
    if (isnan(v[k])) printf(" %8s", "-");
    else if (k == M_HOP || k == M_CLEAR) printf(" %8.3f", v[k]);
    else if (k == M_FLIGHT || k == M_GRF) printf(" %8.1f", v[k]);
    else printf(" %8.2f", v[k]);
  }
  putchar('\n');
}

// a figure: the ankle of several runs (angle, gearbox and joint torque) and the GRF
static int figure(const char* dir, const char* file, const char* title, DropRecord* recs, const char* const* names,
                  int n) {
  sprSeries ang[8], tq[8], grf[4];
  for (int i = 0; i < n; i++) {
    ang[2 * i] = (sprSeries){names[i], recs[i].t, recs[i].q[2], recs[i].n, 0, i + 1};
    char* lab = malloc(64);
    snprintf(lab, 64, "%s q_d", names[i]);
    ang[2 * i + 1] = (sprSeries){lab, recs[i].t, recs[i].q_set[2], recs[i].n, 1, i + 1};
    tq[2 * i] = (sprSeries){names[i], recs[i].t, recs[i].tm[2], recs[i].n, 0, i + 1};
    lab = malloc(64);
    snprintf(lab, 64, "%s joint", names[i]);
    tq[2 * i + 1] = (sprSeries){lab, recs[i].t, recs[i].tj[2], recs[i].n, 1, i + 1};
    grf[i] = (sprSeries){names[i], recs[i].t, recs[i].grf, recs[i].n, 0, i + 1};
  }
  sprPanel panels[3] = {{"ankle angle q (dashed: setpoint q_d)", "t [s]", "q [rad]", ang, 2 * n},
                        {"ankle torque: gearbox tau_e,M (solid), joint tau_e,J (dashed)", "t [s]", "torque [N m]", tq, 2 * n},
                        {"vertical ground reaction force (both legs)", "t [s]", "GRF [N]", grf, n}};
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", dir, file);
  sprStatus st = cli_study_figure(path, title, panels, 3);
  for (int i = 0; i < n; i++) {
    free((char*)ang[2 * i + 1].name);
    free((char*)tq[2 * i + 1].name);
  }
  return st == SPR_OK ? 0 : -1;
}


static double rel(double a, double b) { return fabs(a - b) / fabs(b); }



typedef struct {
  StudyCommon c;
  sprDropOptions integ;
  CliIntegrator ci;
  int calibrate, critical, sensitivity;
  const char* only;
} Seed003Args;

#define OFF(m) offsetof(Seed003Args, m)
static const CliOpt kSeed003Opts[] = {
    {.kind = CLI_OPT_GROUP, .group = study_runs_group, .off = OFF(c)},
    {.name = "--calibrate", .kind = CLI_OPT_FLAG, .off = OFF(calibrate),
     .help = "refit the two calibrated unknowns (mass scale, contact share) first"},
    {.name = "--no-critical", .kind = CLI_OPT_UNFLAG, .off = OFF(critical), .help = "skip the critical-height searches"},
    {.name = "--sensitivity", .kind = CLI_OPT_FLAG, .off = OFF(sensitivity),
     .help = "instead of the tables: run every choice seed 003 leaves unpublished over its values and print how much "
             "each metric moves against the default model (DIR/seed003_sensitivity.csv, runs in DIR/sensitivity.db)"},
    {.name = "--only", .kind = CLI_OPT_STRING, .off = OFF(only), .meta = "NAME",
     .help = "with --sensitivity: only that choice (posture, stiction, sole_points, segments, ...)"},
    {.name = "--dt", .kind = CLI_OPT_NUMBER, .off = OFF(integ.dt), .meta = "S", .unit = "s",
     .lim = CLI_GT_LO | CLI_LE_HI, .lo = 0, .hi = 1e-2, .why = "must be in (0, 0.01] s",
     .help = "every drop's step, or output period of an adaptive integrator"},
    {.kind = CLI_OPT_GROUP, .group = cli_integrator_group, .off = OFF(ci)},
    {.name = NULL}};
#undef OFF

const CliSpec study_seed003_spec = {
    .name = "study seed003",
    .usage = "usage: sprung study seed003 [--out DIR] [options]",
    .opts = kSeed003Opts,
    .epilog = "\nThe runs are recorded one by one in DIR/runs.db (SQLite, table runs: one row per run with its\n"
              "JSON); a rerun reads back the runs recorded there and runs only the missing ones, and the\n"
              "tables and figures are built from the database.\n",
};

int study_seed003(int argc, char** argv) {
  Seed003Args args;
  memset(&args, 0, sizeof args);
  args.c = (StudyCommon){"study-seed003", (int)sysconf(_SC_NPROCESSORS_ONLN), 0};
  args.integ = spr_drop_options_default();
  args.ci = (CliIntegrator){args.integ.integrator, args.integ.rtol, args.integ.atol, 0};
  args.critical = 1;
  const int parsed = cli_parse(&study_seed003_spec, argc, argv, &args);
  if (parsed) return parsed == CLI_HELP_SHOWN ? CLI_OK : parsed;
  const char* dir = args.c.dir;
  const int calibrate = args.calibrate, critical = args.critical, fresh = args.c.fresh, sensitivity = args.sensitivity;
  const int jobs = args.c.jobs;
  const char* only = args.only;
  sprDropOptions integ = args.integ;
  const CliIntegrator ci = args.ci;
  if (mkdir(dir, 0777) != 0 && access(dir, W_OK) != 0) {
    cli_error("cannot create or write the output folder '%s'", dir);
    return CLI_FAIL;
  }
  integ.integrator = ci.integrator;
  integ.rtol = ci.rtol;
  integ.atol = ci.atol;
  g_progress = isatty(2);
  double t0 = cli_wall_seconds();
  char err[512];
  sprBioBipedParams base = spr_biobiped_default(SPR_BIOBIPED_STIFF);

  printf("seed 003: passive rebound of BioBiped robots (stiff, b-SEA, tendon), re-run by sprung %s\n\n",
         SPRUNG_VERSION_STRING);
  if (calibrate) {
    progress("calibrating mass scale and contact share against Table II");
    sprBioBipedCalibration c;
    if (spr_biobiped_calibrate(&base, &c, err, sizeof err) != SPR_OK) {
      cli_error("%s", err);
      return CLI_FAIL;
    }
    progress("");
    printf("calibration (%d drops): mass scale %.4f, contact share %.4f, RMS relative error %.1f %%\n", c.evaluations,
           c.mass_scale, c.contact_share, 100 * c.rms);
    for (int i = 0; i < 3; i++)
      printf("  %.2f m: peak GRF %.1f N (paper %.1f), flight %.0f ms (paper %.0f)\n", 0.05 * (i + 1), c.grf[i],
             c.grf_paper[i], 1e3 * c.flight[i], 1e3 * c.flight_paper[i]);
    base.mass_scale = c.mass_scale;
    base.contact_share = c.contact_share;
    putchar('\n');
  }
  if (only && !sensitivity) {
    cli_error("--only NAME needs --sensitivity");
    return CLI_USAGE;
  }
  if (sensitivity) return study_seed003_sensitivity(&base, dir, only, critical, fresh, jobs);
  printf("model: BioBiped1-class segments (%s set; robots/README.md), total mass %.2f kg (mass scale\n"
         "%.4f); posture read in %s (sole pitch %.0f deg at touchdown); %d contact point%s across each sole's\n"
         "heel and toe rows, Table I's k and lambda x %.4f per row, its stiction spring per %s; joint-space PD\n"
         "%g N m/rad, %g N m s/rad; b-SEA elastic transmission %.2f; integrator %s, %s %g s",
         spr_biobiped_segments_name(base.segments),
         base.mass_scale * (base.m_trunk + 2 * (base.m_thigh + base.m_shank + base.m_foot)), base.mass_scale,
         base.posture == SPR_BIOBIPED_POSTURE_PITCH ? "one pitch sense" : "the flat reading (ankle reversed)",
         (base.q_hip + base.q_knee + (base.posture == SPR_BIOBIPED_POSTURE_PITCH ? 1 : -1) * base.q_ankle) * 180 / M_PI,
         base.sole_points, base.sole_points == 1 ? "" : "s", base.contact_share,
         base.stiction == SPR_BIOBIPED_STICTION_POINT ? "contact point" : "foot", base.kp_joint, base.kd_joint,
         base.bsea_ratio, spr_integrator_name(integ.integrator),
         spr_integrator_adaptive(integ.integrator) ? "output period" : "step", integ.dt);
  if (spr_integrator_adaptive(integ.integrator)) printf(", rtol %g, atol %g", integ.rtol, integ.atol);
  printf(".\n");
  {
    sprDropCriteria dc = spr_drop_options_default().criteria;
    printf("actuation lossless (the paper omits Coulomb friction; the losses are run once, for Table IV); a bounce\n"
           "needs %.0f mm ground clearance and a %.0f ms flight (robots/README.md).\n\n",
           1e3 * dc.clearance, 1e3 * dc.min_flight);
  }

  // ---- every run, as the points of a sweep recorded in DIR/runs.db
  static const char* const kParams[11] = {"run", "variant", "height", "stiffness_scale", "tendon_set", "mass_scale",
                                          "contact_share", "series", "losses", "bsea_k", "integration"};
  char path[1024];
  snprintf(path, sizeof path, "%s/runs.db", dir);
  Sweep sw;
  Plan* plan = calloc(1, sizeof *plan);
  if (!plan || sweep_define(&sw, "study seed003", path, 11, kParams, 0, NULL, err, sizeof err)) {
    cli_error("%s", plan ? err : "out of memory");
    free(plan);
    return CLI_FAIL;
  }
  plan->base = base;
  plan->integ = integ;
  for (int c = 0; c < NCASE; c++) // Tables II-IV: points 0 .. NCASE-1
    add_point(plan, &sw, (Point){P_CASE, c, kCases[c].variant, kCases[c].height, kCases[c].scale, kCases[c].set, 1, 0, 0});
  for (int i = 0; i < 2; i++) // the b-SEA robot at 5 and 10 cm (15 cm is Table III's 1 x 87)
    add_point(plan, &sw, (Point){P_BSEA, i, SPR_BIOBIPED_BSEA, kH[i], 1, 1, 0, 0, 0});
  for (int i = 0; i < 4; i++) // BioBiped1 from 10, 40, 100, 140 cm (Fig. 7 draws three)
    add_point(plan, &sw, (Point){P_BB1, i, SPR_BIOBIPED_BIOBIPED1, kH7[i], 1, 1, i != 2, 0, 0});
  for (int i = 0; i < NEXTRA; i++) add_point(plan, &sw, kExtra[i]);
  if (critical)
    for (int v = 0; v < 3; v++) add_point(plan, &sw, (Point){P_CRITICAL, v, (sprBioBipedVariant)v, NAN, 1, 1, 0, 0, 0});
  const int p_bsea = NCASE, p_bb1 = NCASE + 2, p_extra = NCASE + 6, p_crit = NCASE + 6 + NEXTRA;
  if (sw.npoint != (critical ? p_crit + 3 : p_crit)) {
    cli_error("out of memory");
    sweep_free(&sw);
    free(plan);
    return CLI_FAIL;
  }
  SweepDb* db = NULL;
  SweepExec x;
  if (study_db_run(&sw, fresh, jobs, run_point, plan, &db, &x)) {
    sweep_free(&sw);
    free(plan);
    return CLI_FAIL;
  }

  // ---- Tables II-IV
  sprDropResult res[NCASE];
  DropRecord recs[NCASE];
  memset(recs, 0, sizeof recs);
  char csv_path[1024], js_path[1024];
  FILE* csv = cli_open_out(csv_path, sizeof csv_path, dir, "seed003_tables.csv"); // both say why they fail
  FILE* js = csv ? cli_open_out(js_path, sizeof js_path, dir, "seed003.json") : NULL;
  if (!csv || !js) {
    cli_abort_out(csv);
    sweep_db_close(db);
    sweep_free(&sw);
    free(plan);
    return CLI_FAIL;
  }
  fprintf(csv, "table,case,bounce,metric,paper,sprung,diff_pct\n");
  // the document is built as the tables print, and written at the end
  cJSON* doc = cJSON_CreateObject();
  sj_add_str(doc, "study", "seed003");
  sj_add_num_digits(doc, "mass_scale", base.mass_scale, 6);
  sj_add_num_digits(doc, "contact_share", base.contact_share, 6);
  cJSON* cases = sj_add_arr(doc, "cases");
  const char* table = "";
  int rc = CLI_OK;
  for (int c = 0; c < NCASE; c++) {
    const Case* k = &kCases[c];
    if (read_drop(db, &sw, c, &res[c], &recs[c], err, sizeof err)) {
      cli_error("%s: %s", k->label, err);
      rc = CLI_FAIL;
      res[c].nbounce = -1;
      continue;
    }
    if (strcmp(table, k->table)) {
      table = k->table;
      printf("Table %s — %s, dropped from %.2f m\n", table,
             k->variant == SPR_BIOBIPED_STIFF ? "stiff robot" : k->variant == SPR_BIOBIPED_BSEA ? "b-SEA robot, joint stiffness varied" : "BioBiped1 robot, tendon settings",
             k->height);
      printf("  %-7s %8s %8s %8s %8s %8s %8s %8s %8s %8s %8s %8s %8s\n", "", "E-rest%", "hop m", "clear m", "duty%",
             "flight", "tM ank", "tM kne", "tM hip", "tJ ank", "tJ kne", "tJ hip", "GRF/leg");
    }
    int nb = res[c].nbounce > k->npaper ? res[c].nbounce : k->npaper;
    if (nb > 4) nb = 4;
    cJSON* co = sj_add_obj(cases, NULL);
    sj_add_str(co, "table", k->table);
    sj_add_str(co, "case", k->label);
    sj_add_int(co, "bounces", res[c].nbounce);
    sj_add_int(co, "paper_bounces", k->npaper);
    cJSON* dr = sj_add_obj(co, "drop");
    sj_add_str(dr, "variant", spr_biobiped_variant_name(k->variant));
    sj_add_num(dr, "height", k->height);
    sj_add_num(dr, "stiffness_scale", k->scale);
    sj_add_int(dr, "tendon_set", k->set);
    cJSON* rows = sj_add_arr(co, "rows");
    printf("  %s: %d bounce%s (paper %d)\n", k->label, res[c].nbounce, res[c].nbounce == 1 ? "" : "s", k->npaper);
    for (int b = 0; b < nb; b++) {
      double s[NMET], pp[NMET], d[NMET];
      for (int m = 0; m < NMET; m++) s[m] = pp[m] = d[m] = NA;
      if (b < res[c].nbounce) metrics(&res[c].bounce[b], s);
      if (b < k->npaper) memcpy(pp, k->paper[b], sizeof pp);
      if (k->variant == SPR_BIOBIPED_STIFF)
        for (int m = M_TJA; m <= M_TJH; m++) s[m] = NA; // the paper gives no joint torques for the stiff robot
      for (int m = 0; m < NMET; m++) d[m] = 100 * (s[m] - pp[m]) / pp[m];
      char lab[16];
      snprintf(lab, sizeof lab, "#%d", b + 1);
      printf("  %s\n", lab);
      print_row("paper", pp);
      print_row("sprung", s);
      print_row("diff %", d);
      cJSON* ro = sj_add_obj(rows, NULL);
      sj_add_int(ro, "bounce", b + 1);
      for (int m = 0; m < NMET; m++) {
        fprintf(csv, "%s,%s,%d,%s,%.6g,%.6g,%.4g\n", k->table, k->label, b + 1, kMetName[m], pp[m], s[m], d[m]);
        cJSON* mo = sj_add_obj(ro, kMetName[m]);
        sj_add_num(mo, "sprung", s[m]);
        sj_add_num(mo, "paper", pp[m]);
      }
    }
    putchar('\n');
  }

  // ---- Table II's lever arms: joint torque / GRF of one leg, constant with height in the table;
  // a check of the foot geometry (the ankle's fixed the toe length; robots/README.md)
  if (rc == CLI_OK) {
    printf("lever arms of the stiff robot, gearbox peak / GRF peak of one leg [mm] (Table II's arithmetic)\n");
    printf("  %-7s %8s %8s %8s %8s %8s %8s\n", "height", "ankle", "paper", "knee", "paper", "hip", "paper");
    cJSON* levers = sj_add_arr(doc, "lever_arms_mm");
    for (int i = 0; i < 3; i++) {
      const double* pp = kCases[i].paper[0];
      double l[3], lp[3];
      for (int g = 0; g < 3; g++) {
        l[g] = 1e3 * res[i].peak_gearbox[2 - g] / res[i].peak_grf_leg;
        lp[g] = 1e3 * pp[M_TMA + g] / pp[M_GRF];
      }
      printf("  %4.2f m  %8.1f %8.1f %8.1f %8.1f %8.1f %8.1f\n", kCases[i].height, l[0], lp[0], l[1], lp[1], l[2], lp[2]);
      cJSON* lo = sj_add_obj(levers, NULL);
      char h[32]; // the heights in cm
      snprintf(h, sizeof h, "%.2f", kCases[i].height);
      sj_add_num(lo, "height", strtod(h, NULL));
      static const char* const kJ[3] = {"ankle", "knee", "hip"};
      for (int g = 0; g < 3; g++) sj_add_num_digits(lo, kJ[g], l[g], 4);
      cJSON* lpo = sj_add_obj(lo, "paper");
      for (int g = 0; g < 3; g++) sj_add_num_digits(lpo, kJ[g], lp[g], 4);
    }
    putchar('\n');
  }

  // ---- runs for the findings and Fig. 7
  sprDropResult bsea[3], stiffres[3], bb1[4];
  DropRecord fig7[3];
  memset(fig7, 0, sizeof fig7);
  for (int i = 0; i < 3 && rc == CLI_OK; i++) {
    stiffres[i] = res[i];
    if (i == 2) bsea[i] = res[3]; // Table III's 1 x 87 row is the b-SEA robot at 15 cm
    else if (read_drop(db, &sw, p_bsea + i, &bsea[i], NULL, err, sizeof err)) rc = CLI_FAIL;
  }
  for (int i = 0; i < 4 && rc == CLI_OK; i++) {
    DropRecord* rec = i == 2 ? NULL : &fig7[i < 2 ? i : 2];
    if (read_drop(db, &sw, p_bb1 + i, &bb1[i], rec, err, sizeof err)) rc = CLI_FAIL;
  }
  sprDropResult extra[NEXTRA];
  DropRecord rec_bsea2;
  memset(&rec_bsea2, 0, sizeof rec_bsea2);
  for (int i = 0; i < NEXTRA && rc == CLI_OK; i++)
    if (read_drop(db, &sw, p_extra + i, &extra[i], kExtra[i].record ? &rec_bsea2 : NULL, err, sizeof err)) rc = CLI_FAIL;
  if (rc != CLI_OK) {
    cli_error("%s", err);
    cli_abort_out(csv);
    cli_abort_out(js);
    cJSON_Delete(doc);
    for (int c = 0; c < NCASE; c++) drop_record_free(&recs[c]);
    for (int i = 0; i < 3; i++) drop_record_free(&fig7[i]);
    drop_record_free(&rec_bsea2);
    sweep_db_close(db);
    sweep_free(&sw);
    free(plan);
    return rc;
  }

  // ---- critical heights
  double crit[3] = {NA, NA, NA};
  static const double crit_paper[3][2] = {{0.0, 0.05}, {0.25, 0.25}, {1.4, INFINITY}};
  if (critical) {
    printf("critical height: the largest drop height with every gearbox peak at most %.0f N m (bisection, 5 mm)\n", base.limit);
    for (int v = 0; v < 3; v++) {
      sprBioBipedParams p = base;
      p.variant = (sprBioBipedVariant)v;
      cJSON* o = study_db_point(db, &sw, p_crit + v, err, sizeof err);
      if (!o) {
        cli_error("%s", err);
        rc = CLI_FAIL;
        break;
      }
      const cJSON* ch = cJSON_GetObjectItemCaseSensitive(o, "critical_height");
      crit[v] = cJSON_IsNumber(ch) ? ch->valuedouble : NA;
      cJSON_Delete(o);
      const char* paper = v == 0 ? "below 0.05 m (already exceeded at 5 cm)" : v == 1 ? "about 0.25 m" : "at least 1.4 m";
      printf("  %-10s sprung %s%.3f m   paper %s\n", spr_biobiped_variant_name(p.variant), crit[v] >= 2.0 ? ">= " : "",
             crit[v], paper);
    }
    (void)crit_paper;
    putchar('\n');
  }
  cJSON* ch = sj_add_obj(doc, "critical_height");
  sj_add_num(ch, "stiff", crit[0]);
  sj_add_num(ch, "bsea", crit[1]);
  sj_add_num(ch, "biobiped1", crit[2]);

  // ---- the paper's findings
  printf("seed 003's findings in sprung's model\n");
  Finding f[22]; // 18 with the critical heights
  int nf = 0;
  // 1. stiff
  f[nf] = (Finding){.text = "stiff: ankle gearbox peak above 12 N m already at 5 cm", .status = finding_status(stiffres[0].peak_gearbox[2] > base.limit)};
  snprintf(f[nf].detail, sizeof f[nf].detail, "ankle gearbox peak at 5 cm: %.2f N m (paper 13.89)", stiffres[0].peak_gearbox[2]);
  nf++;
  f[nf] = (Finding){.text = "stiff: energy restitution falls as the height rises",
                    .status = finding_status(stiffres[0].bounce[0].energy_restitution > stiffres[1].bounce[0].energy_restitution &&
                        stiffres[1].bounce[0].energy_restitution > stiffres[2].bounce[0].energy_restitution)};
  snprintf(f[nf].detail, sizeof f[nf].detail, "5/10/15 cm: %.1f, %.1f, %.1f %% (paper 17.15, 13.12, 11.05)", 100 * stiffres[0].bounce[0].energy_restitution,
           100 * stiffres[1].bounce[0].energy_restitution, 100 * stiffres[2].bounce[0].energy_restitution);
  nf++;
  f[nf] = (Finding){.text = "stiff: one bounce", .status = finding_status(stiffres[0].nbounce == 1 && stiffres[1].nbounce == 1 && stiffres[2].nbounce == 1)};
  snprintf(f[nf].detail, sizeof f[nf].detail, "bounces at 5/10/15 cm: %d, %d, %d (second flights %.0f, %.0f, %.0f ms)", stiffres[0].nbounce,
           stiffres[1].nbounce, stiffres[2].nbounce, stiffres[0].nbounce > 1 ? 1e3 * stiffres[0].bounce[1].flight_time : 0,
           stiffres[1].nbounce > 1 ? 1e3 * stiffres[1].bounce[1].flight_time : 0,
           stiffres[2].nbounce > 1 ? 1e3 * stiffres[2].bounce[1].flight_time : 0);
  nf++;
  int order = 1;
  for (int i = 0; i < 3; i++)
    order &= stiffres[i].peak_gearbox[2] > stiffres[i].peak_gearbox[1] && stiffres[i].peak_gearbox[1] > stiffres[i].peak_gearbox[0];
  f[nf] = (Finding){.text = "stiff: gearbox peaks ankle > knee > hip", .status = finding_status(order)};
  snprintf(f[nf].detail, sizeof f[nf].detail, "15 cm: %.2f > %.2f > %.2f N m", stiffres[2].peak_gearbox[2], stiffres[2].peak_gearbox[1],
           stiffres[2].peak_gearbox[0]);
  nf++;
  // 2. b-SEA against stiff at the same heights
  int lower = 1, lgrf = 1, her = 1;
  for (int i = 0; i < 3; i++) {
    for (int g = 0; g < 3; g++) lower &= bsea[i].peak_gearbox[g] < stiffres[i].peak_gearbox[g];
    lgrf &= bsea[i].peak_grf < stiffres[i].peak_grf;
    her &= bsea[i].bounce[0].energy_restitution > stiffres[i].bounce[0].energy_restitution;
  }
  f[nf] = (Finding){.text = "b-SEA (87 N m/rad): lower gearbox peaks than the stiff robot at the same height", .status = finding_status(lower)};
  snprintf(f[nf].detail, sizeof f[nf].detail, "15 cm ankle/knee/hip: %.2f/%.2f/%.2f vs stiff %.2f/%.2f/%.2f N m", bsea[2].peak_gearbox[2],
           bsea[2].peak_gearbox[1], bsea[2].peak_gearbox[0], stiffres[2].peak_gearbox[2], stiffres[2].peak_gearbox[1],
           stiffres[2].peak_gearbox[0]);
  nf++;
  f[nf] = (Finding){.text = "b-SEA: lower peak GRF than the stiff robot", .status = finding_status(lgrf)};
  snprintf(f[nf].detail, sizeof f[nf].detail, "5/10/15 cm: %.0f/%.0f/%.0f vs stiff %.0f/%.0f/%.0f N", bsea[0].peak_grf, bsea[1].peak_grf,
           bsea[2].peak_grf, stiffres[0].peak_grf, stiffres[1].peak_grf, stiffres[2].peak_grf);
  nf++;
  f[nf] = (Finding){.text = "b-SEA: higher energy restitution than the stiff robot", .status = finding_status(her)};
  snprintf(f[nf].detail, sizeof f[nf].detail, "5/10/15 cm: %.1f/%.1f/%.1f vs stiff %.1f/%.1f/%.1f %%", 100 * bsea[0].bounce[0].energy_restitution,
           100 * bsea[1].bounce[0].energy_restitution, 100 * bsea[2].bounce[0].energy_restitution,
           100 * stiffres[0].bounce[0].energy_restitution, 100 * stiffres[1].bounce[0].energy_restitution,
           100 * stiffres[2].bounce[0].energy_restitution);
  nf++;
  if (critical) {
    f[nf] = (Finding){.text = "b-SEA: critical height between 15 and 35 cm", .status = finding_status(crit[1] >= 0.15 && crit[1] <= 0.35)};
    snprintf(f[nf].detail, sizeof f[nf].detail, "sprung: %.3f m", crit[1]);
    nf++;
  }
  // 3. stiffness multiplier
  const sprDropResult* t3 = &res[3];
  int mono = t3[0].bounce[0].energy_restitution > t3[1].bounce[0].energy_restitution &&
             t3[1].bounce[0].energy_restitution > t3[2].bounce[0].energy_restitution &&
             t3[2].bounce[0].energy_restitution > t3[3].bounce[0].energy_restitution;
  f[nf] = (Finding){.text = "b-SEA x1 -> x20: energy restitution falls monotonically", .status = finding_status(mono)};
  snprintf(f[nf].detail, sizeof f[nf].detail, "x1/5/10/20: %.2f, %.2f, %.2f, %.2f %%", 100 * t3[0].bounce[0].energy_restitution,
           100 * t3[1].bounce[0].energy_restitution, 100 * t3[2].bounce[0].energy_restitution,
           100 * t3[3].bounce[0].energy_restitution);
  nf++;
  double s20[NMET], sst[NMET], worst = 0;
  int wm = 0;
  metrics(&t3[3].bounce[0], s20);
  metrics(&stiffres[2].bounce[0], sst);
  // the rebound metrics (the paper's "performance criteria"); its own x20 gearbox torques are a
  // third of the stiff robot's (8.97 vs 23.54 N m), so the torques are not among them
  for (int m = 0; m < NMET; m++) {
    if (m >= M_TMA && m <= M_TJH) continue;
    if (rel(s20[m], sst[m]) > worst) {
      worst = rel(s20[m], sst[m]);
      wm = m;
    }
  }
  f[nf] = (Finding){.text = "b-SEA x20: the rebound metrics come within 15 % of the stiff robot's", .status = finding_status(worst <= 0.15)};
  snprintf(f[nf].detail, sizeof f[nf].detail, "largest difference %.1f %% (%s: %.4g vs %.4g)", 100 * worst, kMetName[wm], s20[wm], sst[wm]);
  nf++;
  // 4. BioBiped1
  f[nf] = (Finding){.text = "BioBiped1: joint torques well above gearbox torques (knee about 3 x at 1 m)",
                    .status = finding_status(bb1[2].peak_joint[1] > 2.0 * bb1[2].peak_gearbox[1])};
  snprintf(f[nf].detail, sizeof f[nf].detail, "1 m: knee joint %.2f vs gearbox %.2f N m (ratio %.2f; paper about 3)", bb1[2].peak_joint[1],
           bb1[2].peak_gearbox[1], bb1[2].peak_joint[1] / bb1[2].peak_gearbox[1]);
  nf++;
  f[nf] = (Finding){.text = "BioBiped1: a 1.4 m drop stays under 12 N m at every gearbox", .status = finding_status(bb1[3].max_gearbox <= base.limit)};
  snprintf(f[nf].detail, sizeof f[nf].detail, "1.4 m: largest gearbox peak %.2f N m", bb1[3].max_gearbox);
  nf++;
  const sprDropResult *s1 = &res[7], *s2 = &res[8];
  f[nf] = (Finding){.text = "BioBiped1: Set 2 rebounds higher and more often than Set 1",
                    .status = finding_status(s2->nbounce > s1->nbounce && s2->bounce[0].hopping_height > s1->bounce[0].hopping_height)};
  snprintf(f[nf].detail, sizeof f[nf].detail, "Set 2 vs Set 1: %d vs %d bounces; first hop %.3f vs %.3f m", s2->nbounce, s1->nbounce,
           s2->nbounce ? s2->bounce[0].hopping_height : 0, s1->nbounce ? s1->bounce[0].hopping_height : 0);
  nf++;
  // 5. Table II's lever arms (joint torque / GRF of one leg): the same at every height
  double lev[3][3], spread[3], pspread[3];
  for (int g = 0; g < 3; g++) {
    double lo = INFINITY, hi = 0, plo = INFINITY, phi = 0;
    for (int i = 0; i < 3; i++) {
      lev[i][g] = 1e3 * stiffres[i].peak_gearbox[2 - g] / stiffres[i].peak_grf_leg; // ankle, knee, hip
      double pl = 1e3 * kCases[i].paper[0][M_TMA + g] / kCases[i].paper[0][M_GRF];
      lo = fmin(lo, lev[i][g]);
      hi = fmax(hi, lev[i][g]);
      plo = fmin(plo, pl);
      phi = fmax(phi, pl);
    }
    spread[g] = hi / lo - 1;
    pspread[g] = phi / plo - 1;
  }
  f[nf] = (Finding){.text = "stiff: joint torque / GRF is the same at every height (Table II's lever arms)",
                    .status = finding_status(spread[0] <= pspread[0] && spread[1] <= pspread[1] && spread[2] <= pspread[2])};
  snprintf(f[nf].detail, sizeof f[nf].detail, "spread over 5-15 cm ankle/knee/hip: %.1f/%.1f/%.1f %% (Table II %.1f/%.1f/%.1f %%)",
           100 * spread[0], 100 * spread[1], 100 * spread[2], 100 * pspread[0], 100 * pspread[1], 100 * pspread[2]);
  nf++;
  f[nf] = (Finding){.text = "stiff: knee and hip lever arms of Table II (about 19 and 5 mm)", .status = FINDING_UNDETERMINED};
  snprintf(f[nf].detail, sizeof f[nf].detail, "15 cm: knee %.1f mm, hip %.1f mm (ankle %.1f mm, 74.5 in Table II, fixes the toe length)",
           lev[2][1], lev[2][2], lev[2][0]);
  snprintf(f[nf].reason, sizeof f[nf].reason, "seed 003 gives no segment lengths or sole contact points; these levers move "
           "with them (the hip's by -88..+88 %% over sole_points: --sensitivity)");
  nf++;
  // Table IV's bounce counts, and what the actuation losses (spr_biobiped_losses) do to them
  const sprDropResult *l1 = &extra[1], *l2 = &extra[2];
  f[nf] = (Finding){.text = "BioBiped1 at 15 cm: Set 1 bounces once, Set 2 four times (Table IV)",
                    .status = finding_status(s1->nbounce == 1 && s2->nbounce == 4)};
  snprintf(f[nf].detail, sizeof f[nf].detail,
           "Set 1 / Set 2: %d / %d bounces lossless (the study's model); with the actuation losses on (--losses on): %d / %d, "
           "first energy restitution %.1f / %.1f %% (paper 31.3 / 44.61), hop %.3f / %.3f m (paper 0.11 / 0.118)",
           s1->nbounce, s2->nbounce, l1->nbounce, l2->nbounce, l1->nbounce ? 100 * l1->bounce[0].energy_restitution : NA,
           l2->nbounce ? 100 * l2->bounce[0].energy_restitution : NA, l1->nbounce ? l1->bounce[0].hopping_height : NA,
           l2->nbounce ? l2->bounce[0].hopping_height : NA);
  nf++;
  // section IV: the b-SEA robot with Set 2's stiffnesses against BioBiped1 Set 2, on the rebound
  // metrics of the first bounce (the criteria the x20 finding uses) and the bounce count
  {
    const sprDropResult* bs = &extra[0];
    double vb[NMET], vt[NMET], w = 0;
    int wmet = 0;
    int have = bs->nbounce > 0 && s2->nbounce > 0;
    if (have) {
      metrics(&bs->bounce[0], vb);
      metrics(&s2->bounce[0], vt);
      for (int m = 0; m < NMET; m++) {
        if (m >= M_TMA && m <= M_TJH) continue;
        if (rel(vb[m], vt[m]) > w) {
          w = rel(vb[m], vt[m]);
          wmet = m;
        }
      }
    }
    f[nf] = (Finding){.text = "b-SEA with Set 2's stiffnesses (87/56/56 N m/rad) gives almost the same results as BioBiped1 Set 2",
                      .status = finding_status(have && bs->nbounce == s2->nbounce && w <= 0.15)};
    if (have)
      snprintf(f[nf].detail, sizeof f[nf].detail,
               "15 cm: %d vs %d bounces; first-bounce rebound metrics differ by at most %.1f %% (%s: %.4g vs %.4g; "
               "15 %% allowed); ankle gearbox %.2f vs %.2f N m, joint %.2f vs %.2f N m",
               bs->nbounce, s2->nbounce, 100 * w, kMetName[wmet], vb[wmet], vt[wmet], vb[M_TMA], vt[M_TMA], vb[M_TJA], vt[M_TJA]);
    else
      snprintf(f[nf].detail, sizeof f[nf].detail, "15 cm: %d vs %d bounces", bs->nbounce, s2->nbounce);
    nf++;
  }
  // section II.C: joint torques include the elastic transmission ratio, gearbox torques do not;
  // one b-SEA spring then gives joint = ratio x gearbox at every instant, but Table III's peaks
  // imply different ratios per joint and stiffness
  {
    double lo = INFINITY, hi = 0;
    int len = snprintf(f[nf].detail, sizeof f[nf].detail, "paper's tau_e,J / tau_e,M (ankle knee hip):");
    for (int c = 0; c < NCASE; c++) {
      const Case* k = &kCases[c];
      if (k->variant == SPR_BIOBIPED_STIFF) continue;
      len += snprintf(f[nf].detail + len, sizeof f[nf].detail - (size_t)len, " %s", k->label);
      for (int g = 0; g < 3; g++) {
        if (k->variant == SPR_BIOBIPED_BIOBIPED1 && g != 2) continue; // only the hip is a b-SEA there
        double r = k->paper[0][M_TJA + g] / k->paper[0][M_TMA + g];
        lo = fmin(lo, r);
        hi = fmax(hi, r);
        len += snprintf(f[nf].detail + len, sizeof f[nf].detail - (size_t)len, " %.2f", r);
        if (len >= (int)sizeof f[nf].detail) len = (int)sizeof f[nf].detail - 1;
      }
      len += snprintf(f[nf].detail + len, sizeof f[nf].detail - (size_t)len, ";");
      if (len >= (int)sizeof f[nf].detail) len = (int)sizeof f[nf].detail - 1;
    }
    snprintf(f[nf].detail + len, sizeof f[nf].detail - (size_t)len, " range %.2f-%.2f; sprung uses %.2f (--bsea-ratio)", lo, hi,
             base.bsea_ratio);
    f[nf].text = "b-SEA: joint torque = elastic transmission ratio x gearbox torque (section II.C)";
    f[nf].status = FINDING_UNDETERMINED;
    snprintf(f[nf].reason, sizeof f[nf].reason,
             "the paper gives no b-SEA transmission ratio, and its own peaks imply %.2f-%.2f, which no one fixed ratio gives", lo, hi);
    nf++;
  }
  for (int i = 0; i < nf; i++) finding_print(stdout, &f[i]);
  sj_add(doc, "findings", finding_tree(f, nf));
  if (cli_close_out(csv, csv_path) | study_write_json(js, js_path, doc)) rc = CLI_FAIL;
  cJSON_Delete(doc);

  // ---- Figs. 5-8
  const char* n5[3] = {"5 cm", "10 cm", "15 cm"};
  const char* n6[4] = {"1 x 87", "5 x 87", "10 x 87", "20 x 87"};
  const char* n7[3] = {"10 cm", "40 cm", "140 cm"};
  const char* n8[4] = {"BBp Set 1", "BBp Set 2", "b-SEA 87", "b-SEA 87/56/56"};
  DropRecord r8[4] = {recs[7], recs[8], recs[3], rec_bsea2};
  if (figure(dir, "fig5_stiff_heights.svg", "Fig. 5: stiff robot dropped from different heights (ankle)", recs, n5, 3) ||
      figure(dir, "fig6_bsea_stiffness.svg", "Fig. 6: b-SEA robot, joint stiffness varied, 15 cm (ankle)", recs + 3, n6, 4) ||
      figure(dir, "fig7_biobiped1_heights.svg", "Fig. 7: BioBiped1 dropped from 10, 40 and 140 cm (ankle)", fig7, n7, 3) ||
      figure(dir, "fig8_biobiped1_sets.svg", "Fig. 8: BioBiped1 Set 1 and Set 2 against the b-SEA robot, 15 cm (ankle)", r8, n8, 4)) {
    cli_error("cannot write the figures into '%s'", dir);
    rc = CLI_FAIL;
  }
  for (int c = 0; c < NCASE; c++) drop_record_free(&recs[c]);
  for (int i = 0; i < 3; i++) drop_record_free(&fig7[i]);
  drop_record_free(&rec_bsea2);
  printf("\nwrote %s/seed003_tables.csv, %s/seed003.json and %s/fig5..fig8 (SVG) in %.2f s\n"
         "%d runs: %d run now on %d thread%s, %d from the database %s\n",
         dir, dir, dir, cli_wall_seconds() - t0, sw.npoint, x.ran, jobs, jobs == 1 ? "" : "s", x.skipped, sw.database);
  sweep_db_close(db);
  sweep_free(&sw);
  free(plan);
  return rc;
}
