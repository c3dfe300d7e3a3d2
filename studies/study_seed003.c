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
                                           "duty_factor_pct",        "flight_ms",        "tauM_ankle_Nm",
                                           "tauM_knee_Nm",           "tauM_hip_Nm",      "tauJ_ankle_Nm",
                                           "tauJ_knee_Nm",           "tauJ_hip_Nm",      "grf_leg_N"};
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
    {"II",
     "stiff 0.05 m",
     SPR_BIOBIPED_STIFF,
     0.05,
     1,
     1,
     1,
     {{17.15, 0.036, 0.004, 52.49, 85, 13.89, 3.67, 0.95, NA, NA, NA, 188.32}}},
    {"II",
     "stiff 0.10 m",
     SPR_BIOBIPED_STIFF,
     0.10,
     1,
     1,
     1,
     {{13.12, 0.036, 0.009, 52.49, 85, 19.16, 4.9, 1.38, NA, NA, NA, 258.4}}},
    {"II",
     "stiff 0.15 m",
     SPR_BIOBIPED_STIFF,
     0.15,
     1,
     1,
     1,
     {{11.05, 0.036, 0.012, 52.49, 85, 23.54, 5.91, 1.73, NA, NA, NA, 316}}},
    {"III",
     "b-SEA 1 x 87",
     SPR_BIOBIPED_BSEA,
     0.15,
     1,
     1,
     2,
     {{26.9, 0.082, 0.035, 40.14, 169, 9.51, 2.63, 0.83, 21.03, 6.39, 1.98, 224.6},
      {31.99, 0.034, 0.006, 64.10, 69, NA, NA, NA, NA, NA, NA, 132.38}}},
    {"III",
     "b-SEA 5 x 87",
     SPR_BIOBIPED_BSEA,
     0.15,
     5,
     1,
     1,
     {{12.71, 0.048, 0.014, 47.09, 108, 9.55, 2.52, 0.42, 23.79, 7.17, 1.38, 307.78}}},
    {"III",
     "b-SEA 10 x 87",
     SPR_BIOBIPED_BSEA,
     0.15,
     10,
     1,
     1,
     {{11.33, 0.044, 0.012, 48.48, 101, 9.22, 2.4, 0.39, 23.75, 6.23, 1.31, 317.71}}},
    {"III",
     "b-SEA 20 x 87",
     SPR_BIOBIPED_BSEA,
     0.15,
     20,
     1,
     1,
     {{10.71, 0.043, 0.011, 49.48, 97, 8.97, 2.45, 0.53, 23.57, 6.23, 1.46, 321.11}}},
    {"IV",
     "BioBiped1 Set 1",
     SPR_BIOBIPED_BIOBIPED1,
     0.15,
     1,
     1,
     1,
     {{31.3, 0.11, 0.032, 51.88, 165, 4.52, 3.85, 1.95, 11.36, 7.16, 4.46, 213.11}}},
    {"IV",
     "BioBiped1 Set 2",
     SPR_BIOBIPED_BIOBIPED1,
     0.15,
     1,
     2,
     4,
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
  v[M_GRF] = b->peak_grf_leg; // Table II-IV's GRF read as one leg's peak (docs/guide/robots.md)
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
  int kind,
      index; // P_CASE: kCases[index]; P_BSEA: H[index]; P_BB1: H7[index]; P_EXTRA: kExtra[index]; P_CRITICAL: variant
  sprBioBipedVariant variant;
  double height, scale;
  int set, record;
  int losses;    // 1: spr_biobiped_losses(on)
  int bsea_set2; // 1: the b-SEA robot with Set 2's joint stiffnesses (kBseaSet2)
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
    {P_EXTRA, 3, SPR_BIOBIPED_BIOBIPED1, 1.40, 1, 1, 0, 1, 0}, // III.C's 1.4 m claim with the hardware's losses
};
enum { NEXTRA = sizeof kExtra / sizeof kExtra[0] };

typedef struct {
  sprBioBipedParams base;
  sprDropOptions integ; // integrator, dt, tolerances of every run
  Point pt[NCASE + NEXTRA + 16];
  int n;
} Plan;

enum { NCRIT = 5 }; // critical heights: stiff, b-SEA, BioBiped1, b-SEA at 0.5 x, BioBiped1 with losses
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
  const char* v[11] = {p.kind == P_CRITICAL ? "critical_height" : "drop",
                       spr_biobiped_variant_name(p.variant),
                       p.kind == P_CRITICAL ? "-" : h,
                       sc,
                       set,
                       ms,
                       cs,
                       p.record ? "yes" : "no",
                       p.losses ? "on" : "off",
                       p.bsea_set2 ? "87/56/56" : "-",
                       in};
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
    if (spr_biobiped_critical_height_opt(&q, &pl->integ, pl->base.limit, 0.01, 2.0, 0.005, &h, r->error,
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
    if (isnan(v[k]))
      printf(" %8s", "-");
    else if (k == M_HOP || k == M_CLEAR)
      printf(" %8.3f", v[k]);
    else if (k == M_FLIGHT || k == M_GRF)
      printf(" %8.1f", v[k]);
    else
      printf(" %8.2f", v[k]);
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
  sprPanel panels[3] = {
      {"ankle angle q (dashed: setpoint q_d)", "t [s]", "q [rad]", ang, 2 * n},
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

// ---------------------------------------------------------------- findings: what was fitted

// every verdict's loss setting and why (docs/guide/robots.md, "Actuation losses")
static const char* const kLossless =
    "losses off, the study's model: the paper omits the actuation's Coulomb friction (II.C)";
static const char* const kLossesOn =
    "losses on, the project's BioBiped1 hardware values (data sheets, not fitted; docs/guide/robots.md): the claim is "
    "about "
    "the real motors' safe drop height, and II.C omits Coulomb friction from the stiff robot only ('as well')";
static const char* const kFitStiff =
    "the mass scale and contact share were fitted to Table II's peak GRF and flight phase (spr_biobiped_calibrate) and "
    "the toe length set from its ankle lever (ankle tau_e,M / GRF): the stiff ankle peak agrees by construction";
static const char* const kFitPulley =
    "the knee's and ankle's joint/gearbox ratios are the tendon hole radii (fitted to III.C's 36 and 19 N m/rad) over "
    "the "
    "assumed 20 mm motor pulley: 3.33 at the knee while VAS carries the load";
static const char* const kFitHoles =
    "the tendon hole radii were fitted so that BioBiped1 Set 2's linearised knee and ankle stiffnesses are 56/56 N "
    "m/rad, "
    "the b-SEA's values here, by construction";
// the data the fits used (Tables II-IV's error distributions)
static const char* const kFit3 =
    "mass scale and contact share fitted to Table II's peak GRF and flight at 5/10/15 cm (spr_biobiped_calibrate, "
    "--calibrate; 6 numbers); toe length set from Table II's ankle lever (its 3 ankle tau_e,M); bsea_ratio 2.34 = the "
    "mean "
    "tau_e,J / tau_e,M of Table III's 1 x 87 row (its 6 torques); tendon hole radii fitted to the linearised 36/19 and "
    "56/56 N m/rad (III.C, Table IV's stiffness column, not among the metrics)";

// a Table II-IV number's basis: fitted when it (or the lever or ratio derived from it) entered a fit
static FindingBasis case_basis(const Case* k, int b, int m) {
  if (k->variant == SPR_BIOBIPED_STIFF && (m == M_GRF || m == M_FLIGHT || m == M_TMA)) return BASIS_FITTED;
  if (k->variant == SPR_BIOBIPED_BSEA && k->scale == 1 && b == 0 && m >= M_TMA && m <= M_TJH) return BASIS_FITTED;
  return BASIS_PREDICTED;
}

static const char* table_name(const char* t) {
  return !strcmp(t, "II") ? "Table II" : !strcmp(t, "III") ? "Table III" : "Table IV";
}

static const char* const kJointName[3] = {"hip", "knee", "ankle"};

static Finding* new_finding(Finding* f, int* nf, const char* section, const char* text, const char* quote) {
  Finding* x = &f[(*nf)++];
  memset(x, 0, sizeof *x);
  x->section = section;
  x->text = text;
  x->quote = quote;
  x->model = kLossless;
  return x;
}

static void fitted(Finding* x, const char* what) {
  x->basis = BASIS_FITTED;
  x->fitted = what;
}

#define DET(fx, ...) snprintf((fx)->detail, sizeof(fx)->detail, __VA_ARGS__)

// max - min over Table II's three heights of the first bounce's hop (m), duty (%) or flight (s)
static double spread3(const sprDropResult* r, int what) {
  double lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i < 3; i++) {
    const sprDropBounce* b = &r[i].bounce[0];
    double v = what == 0 ? b->hopping_height : what == 1 ? 100 * b->duty_factor : b->flight_time;
    lo = fmin(lo, v);
    hi = fmax(hi, v);
  }
  return hi - lo;
}

// the first stance's GRF: its largest peak p2 and, before it, the deepest fall from an earlier
// peak p1 to a dip; 1 if the dip is at least 1 % of p2 and p2 > p1
static int grf_double_peak(const DropRecord* r, double* p1, double* dip, double* p2) {
  *p1 = *dip = *p2 = NAN;
  int a = 0;
  while (a < r->n && !(r->grf[a] > 1e-6)) a++;
  int e = a;
  while (e < r->n && r->grf[e] > 1e-6) e++;
  if (e - a < 3) return 0;
  int j2 = a;
  for (int i = a; i < e; i++)
    if (r->grf[i] > r->grf[j2]) j2 = i;
  *p2 = r->grf[j2];
  double best = 0, run = 0;
  for (int i = a; i < j2; i++) {
    run = fmax(run, r->grf[i]);
    double lo = INFINITY;
    for (int j = i; j <= j2; j++) lo = fmin(lo, r->grf[j]);
    if (run - lo > best) best = run - lo, *p1 = run, *dip = lo;
  }
  return best >= 0.01 * *p2 && *p2 > *p1;
}

// the largest departure of each joint (hip, knee, ankle) from its initial angle, rad
static void hold_error(const DropRecord* r, double* d) {
  for (int g = 0; g < 3; g++) {
    d[g] = 0;
    for (int i = 0; i < r->n; i++) d[g] = fmax(d[g], fabs(r->q[g][i] - r->q[g][0]));
  }
}

typedef struct {
  StudyCommon c;
  sprDropOptions integ;
  CliIntegrator ci;
  int calibrate, critical, sensitivity, damping, masses;
  const char* only;
} Seed003Args;

#define OFF(m) offsetof(Seed003Args, m)
static const CliOpt kSeed003Opts[] = {
    {.kind = CLI_OPT_GROUP, .group = study_runs_group, .off = OFF(c)},
    {.name = "--calibrate",
     .kind = CLI_OPT_FLAG,
     .off = OFF(calibrate),
     .help = "refit the two calibrated unknowns (mass scale, contact share) first"},
    {.name = "--no-critical",
     .kind = CLI_OPT_UNFLAG,
     .off = OFF(critical),
     .help = "skip the critical-height searches"},
    {.name = "--sensitivity",
     .kind = CLI_OPT_FLAG,
     .off = OFF(sensitivity),
     .help = "instead of the tables: run every choice seed 003 leaves unpublished over its values and print how much "
             "each metric moves against the default model (DIR/seed003_sensitivity.csv, runs in DIR/sensitivity.db)"},
    {.name = "--damping",
     .kind = CLI_OPT_FLAG,
     .off = OFF(damping), // issue 28: fitted spring damping, held-out cases
     .help = "instead of the tables: fit one stretch-proportional spring damping per actuation (tendons on Table IV's "
             "Set 2, b-SEA on Table III's 1 x 87), test it on the held-out cases (DIR/seed003_damping.json)"},
    {.name = "--masses",
     .kind = CLI_OPT_FLAG,
     .off = OFF(masses),
     .help = "instead of the tables: fit the thigh and shank masses to Table II's knee and hip lever arms (0.05 and "
             "0.15 m rows), test them on its 0.10 m row and Table III's hip torques (DIR/seed003_masses.json)"},
    {.name = "--only",
     .kind = CLI_OPT_STRING,
     .off = OFF(only),
     .meta = "NAME",
     .help = "with --sensitivity: only that choice (posture, stiction, sole_points, segments, ...)"},
    {.name = "--dt",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(integ.dt),
     .meta = "S",
     .unit = "s",
     .lim = CLI_GT_LO | CLI_LE_HI,
     .lo = 0,
     .hi = 1e-2,
     .why = "must be in (0, 0.01] s",
     .help = "every drop's step, or output period of an adaptive integrator"},
    {.kind = CLI_OPT_GROUP, .group = cli_integrator_group, .off = OFF(ci)},
    {.name = NULL}};
#undef OFF

const CliSpec study_seed003_spec = {
    .name = "study seed003",
    .usage = "usage: sprung study seed003 [--out DIR] [options]",
    .opts = kSeed003Opts,
    .epilog =
        "\nThe runs are recorded one by one in DIR/runs.db (SQLite, table runs: one row per run with its\n"
        "JSON); a rerun reads back the runs recorded there and runs only the missing ones, and the\n"
        "tables and figures are built from the database.\n",
};

int study_seed003(int argc, char** argv) {
  Seed003Args args;
  memset(&args, 0, sizeof args);
  args.c = (StudyCommon){"study-seed003", (int)sysconf(_SC_NPROCESSORS_ONLN), 0, SPR_BACKEND_BULLET};
  args.integ = spr_drop_options_default();
  args.ci = (CliIntegrator){args.integ.integrator, args.integ.rtol, args.integ.atol, 0};
  args.critical = 1;
  const int parsed = cli_parse(&study_seed003_spec, argc, argv, &args);
  if (parsed) return parsed == CLI_HELP_SHOWN ? CLI_OK : parsed;
  const char* dir = args.c.dir;
  const int calibrate = args.calibrate, critical = args.critical, fresh = args.c.fresh, sensitivity = args.sensitivity;
  const int damping = args.damping;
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
  base.backend = (sprBackendType)args.c.backend; // every run's, the calibration's and the sub-studies'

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
  if (damping) return study_seed003_damping(&base, dir);
  if (args.masses) return study_seed003_masses(&base, dir);
  printf(
      "model: BioBiped1-class segments (%s set; docs/guide/robots.md), total mass %.2f kg (mass scale\n"
      "%.4f); posture read in %s (sole pitch %.0f deg at touchdown); %d contact point%s across each sole's\n"
      "heel and toe rows, Table I's k and lambda x %.4f per row, its stiction spring per %s; joint-space PD\n"
      "%g N m/rad, %g N m s/rad; b-SEA elastic transmission %.2f; %s backend, integrator %s, %s %g s",
      spr_biobiped_segments_name(base.segments),
      base.mass_scale * (base.m_trunk + 2 * (base.m_thigh + base.m_shank + base.m_foot)), base.mass_scale,
      base.posture == SPR_BIOBIPED_POSTURE_PITCH ? "one pitch sense" : "the flat reading (ankle reversed)",
      (base.q_hip + base.q_knee + (base.posture == SPR_BIOBIPED_POSTURE_PITCH ? 1 : -1) * base.q_ankle) * 180 / M_PI,
      base.sole_points, base.sole_points == 1 ? "" : "s", base.contact_share,
      base.stiction == SPR_BIOBIPED_STICTION_POINT ? "contact point" : "foot", base.kp_joint, base.kd_joint,
      base.bsea_ratio, spr_backend_name(base.backend), spr_integrator_name(integ.integrator),
      spr_integrator_adaptive(integ.integrator) ? "output period" : "step", integ.dt);
  if (spr_integrator_adaptive(integ.integrator)) printf(", rtol %g, atol %g", integ.rtol, integ.atol);
  printf(".\n");
  {
    sprDropCriteria dc = spr_drop_options_default().criteria;
    printf(
        "actuation lossless (the paper omits Coulomb friction; the losses are run once, for Table IV); a bounce\n"
        "needs %.0f mm ground clearance and a %.0f ms flight (docs/guide/robots.md).\n\n",
        1e3 * dc.clearance, 1e3 * dc.min_flight);
  }

  // ---- every run, as the points of a sweep recorded in DIR/runs.db
  static const char* const kParams[11] = {"run",        "variant",    "height",        "stiffness_scale",
                                          "tendon_set", "mass_scale", "contact_share", "series",
                                          "losses",     "bsea_k",     "integration"};
  char path[1024];
  snprintf(path, sizeof path, "%s/runs.db", dir);
  Sweep sw;
  Plan* plan = calloc(1, sizeof *plan);
  const char* const shared[2] = {"--backend", spr_backend_name(base.backend)}; // the cache's identity
  if (!plan || sweep_define(&sw, "study seed003", path, 11, kParams, 2, shared, err, sizeof err)) {
    cli_error("%s", plan ? err : "out of memory");
    free(plan);
    return CLI_FAIL;
  }
  plan->base = base;
  plan->integ = integ;
  for (int c = 0; c < NCASE; c++) // Tables II-IV: points 0 .. NCASE-1
    add_point(plan, &sw,
              (Point){P_CASE, c, kCases[c].variant, kCases[c].height, kCases[c].scale, kCases[c].set, 1, 0, 0});
  for (int i = 0; i < 2; i++) // the b-SEA robot at 5 and 10 cm (15 cm is Table III's 1 x 87)
    add_point(plan, &sw, (Point){P_BSEA, i, SPR_BIOBIPED_BSEA, kH[i], 1, 1, 0, 0, 0});
  for (int i = 0; i < 4; i++) // BioBiped1 from 10, 40, 100, 140 cm (Fig. 7 draws three)
    add_point(plan, &sw, (Point){P_BB1, i, SPR_BIOBIPED_BIOBIPED1, kH7[i], 1, 1, i != 2, 0, 0});
  for (int i = 0; i < NEXTRA; i++) add_point(plan, &sw, kExtra[i]);
  if (critical) {
    for (int v = 0; v < 3; v++) add_point(plan, &sw, (Point){P_CRITICAL, v, (sprBioBipedVariant)v, NAN, 1, 1, 0, 0, 0});
    // III.B "even larger for less stiffer joints": the b-SEA at half its stiffness; III.C's
    // 1.4 m with the hardware's losses
    add_point(plan, &sw, (Point){P_CRITICAL, 3, SPR_BIOBIPED_BSEA, NAN, 0.5, 1, 0, 0, 0});
    add_point(plan, &sw, (Point){P_CRITICAL, 4, SPR_BIOBIPED_BIOBIPED1, NAN, 1, 1, 0, 1, 0});
  }
  const int p_bsea = NCASE, p_bb1 = NCASE + 2, p_extra = NCASE + 6, p_crit = NCASE + 6 + NEXTRA;
  if (sw.npoint != (critical ? p_crit + NCRIT : p_crit)) {
    cli_error("out of memory");
    sweep_free(&sw);
    free(plan);
    return CLI_FAIL;
  }
  // the longest points first (the sweep starts the costliest first), so that on a few threads
  // the last to end are short: each point's time relative to a stiff drop's, measured (native,
  // --jobs 1; simulated on two threads from those times: 2.39 -> 2.31 s, a perfect split): the
  // critical-height searches 2.5-7 (the tendon robot's most, with the losses more), the b-SEA's
  // and BioBiped1's drops 2-3.5 (more bounces, to 3 s; a recorded series adds a little)
  double cost[sizeof plan->pt / sizeof plan->pt[0]];
  for (int i = 0; i < sw.npoint; i++) {
    const Point* p = &plan->pt[i];
    const int bb1 = p->variant == SPR_BIOBIPED_BIOBIPED1, bsea = p->variant == SPR_BIOBIPED_BSEA;
    if (p->kind == P_CRITICAL)
      cost[i] = bb1 ? (p->losses ? 7.2 : 5.8) : bsea ? (p->scale < 1 ? 4.2 : 3) : 2.5;
    else
      cost[i] = (bb1 ? 2.5 : bsea ? 2 : 1) * (p->record ? 1.3 : 1);
  }
  sw.cost = cost;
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
  fprintf(csv, "table,case,bounce,metric,paper,sprung,diff_pct,basis\n");
  // the document is built as the tables print, and written at the end
  cJSON* doc = cJSON_CreateObject();
  sj_add_str(doc, "study", "seed003");
  sj_add_str(doc, "backend", spr_backend_name(base.backend));
  sj_add_num_digits(doc, "mass_scale", base.mass_scale, 6);
  sj_add_num_digits(doc, "contact_share", base.contact_share, 6);
  cJSON* cases = sj_add_arr(doc, "cases");
  const char* table = "";
  int rc = CLI_OK;
  Compared cmp[160]; // Tables II-IV's 123 published numbers against sprung's
  int ncmp = 0;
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
             k->variant == SPR_BIOBIPED_STIFF  ? "stiff robot"
             : k->variant == SPR_BIOBIPED_BSEA ? "b-SEA robot, joint stiffness varied"
                                               : "BioBiped1 robot, tendon settings",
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
        const FindingBasis fb = case_basis(k, b, m);
        fprintf(csv, "%s,%s,%d,%s,%.6g,%.6g,%.4g,%s\n", k->table, k->label, b + 1, kMetName[m], pp[m], s[m], d[m],
                isnan(pp[m]) ? "" : finding_basis(fb));
        cJSON* mo = sj_add_obj(ro, kMetName[m]);
        sj_add_num(mo, "sprung", s[m]);
        sj_add_num(mo, "paper", pp[m]);
        if (!isnan(pp[m])) {
          sj_add_str(mo, "basis", finding_basis(fb));
          if (ncmp < (int)(sizeof cmp / sizeof cmp[0])) cmp[ncmp++] = (Compared){table_name(k->table), fb, pp[m], s[m]};
        }
      }
    }
    putchar('\n');
  }

  // ---- Table II's lever arms: joint torque / GRF of one leg, constant with height in the table;
  // a check of the foot geometry (the ankle's fixed the toe length; docs/guide/robots.md)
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
      printf("  %4.2f m  %8.1f %8.1f %8.1f %8.1f %8.1f %8.1f\n", kCases[i].height, l[0], lp[0], l[1], lp[1], l[2],
             lp[2]);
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
    if (i == 2)
      bsea[i] = res[3]; // Table III's 1 x 87 row is the b-SEA robot at 15 cm
    else if (read_drop(db, &sw, p_bsea + i, &bsea[i], NULL, err, sizeof err))
      rc = CLI_FAIL;
  }
  for (int i = 0; i < 4 && rc == CLI_OK; i++) {
    DropRecord* rec = i == 2 ? NULL : &fig7[i < 2 ? i : 2];
    if (read_drop(db, &sw, p_bb1 + i, &bb1[i], rec, err, sizeof err)) rc = CLI_FAIL;
  }
  sprDropResult extra[NEXTRA];
  DropRecord rec_bsea2;
  memset(&rec_bsea2, 0, sizeof rec_bsea2);
  for (int i = 0; i < NEXTRA && rc == CLI_OK; i++)
    if (read_drop(db, &sw, p_extra + i, &extra[i], kExtra[i].record ? &rec_bsea2 : NULL, err, sizeof err))
      rc = CLI_FAIL;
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
  double crit[NCRIT] = {NA, NA, NA, NA, NA};
  if (critical) {
    printf("critical height: the largest drop height with every gearbox peak at most %.0f N m (bisection, 5 mm)\n",
           base.limit);
    static const char* const kName[NCRIT] = {"stiff", "bsea", "biobiped1", "bsea 0.5x", "biobiped1 losses on"};
    static const char* const kPaper[NCRIT] = {"below 0.05 m (already exceeded at 5 cm)", "about 0.25 m",
                                              "at least 1.4 m", "larger than at 1 x (III.B)", "at least 1.4 m"};
    for (int v = 0; v < NCRIT; v++) {
      cJSON* o = study_db_point(db, &sw, p_crit + v, err, sizeof err);
      if (!o) {
        cli_error("%s", err);
        rc = CLI_FAIL;
        break;
      }
      const cJSON* ch = cJSON_GetObjectItemCaseSensitive(o, "critical_height");
      crit[v] = cJSON_IsNumber(ch) ? ch->valuedouble : NA;
      cJSON_Delete(o);
      printf("  %-20s sprung %s%.3f m   paper %s\n", kName[v], crit[v] >= 2.0 ? ">= " : "", crit[v], kPaper[v]);
    }
    putchar('\n');
  }
  cJSON* ch = sj_add_obj(doc, "critical_height");
  sj_add_num(ch, "stiff", crit[0]);
  sj_add_num(ch, "bsea", crit[1]);
  sj_add_num(ch, "biobiped1", crit[2]);
  sj_add_num(ch, "bsea_half_stiffness", crit[3]);
  sj_add_num(ch, "biobiped1_losses_on", crit[4]);

  // ---- the paper's findings, sentence by sentence (III.A-C, IV); each verdict on the study's
  // model (lossless: the paper omits the actuation's Coulomb friction, II.C) unless it says
  Finding f[56];
  int nf = 0;
  const double mtot = base.mass_scale * (base.m_trunk + 2 * (base.m_thigh + base.m_shank + base.m_foot)), g0 = 9.81;
  const sprDropResult *t3 = &res[3], *s1 = &res[7], *s2 = &res[8], *l1 = &extra[1], *l2 = &extra[2], *bs2 = &extra[0];
  const sprDropResult* l14 = &extra[3];
#define ER(r) (100 * ((r)->nbounce ? (r)->bounce[0].energy_restitution : 0))
  // --- I: the experiment the models were validated on (BioBiped1 dropped from 15 cm, knee and
  // ankle motors PD-held), against sprung's BioBiped1 with Set 1, the "typical actuation
  // configuration" (III.C)
  {
    static const char* kExp =
        "the experiment is the real robot's (ref. [8]); sprung's BioBiped1 Set 1 at 15 cm stands in "
        "for it, the paper's validated model of that robot";
    const sprDropBounce* b = s1->nbounce ? &s1->bounce[0] : NULL;
    Finding* fx =
        new_finding(f, &nf, "I", "experiment: the robot rebounds and lifts off its weight by about 5 cm",
                    "It could be observed that the robot was able to rebound and lift off its weight by about 5 cm.");
    // "lift off its weight by" read as the hop or as the clearance: the text does not say which
    fx->status = finding_status(
        b && (fabs(b->hopping_height / 0.05 - 1) <= 0.15 || fabs(b->ground_clearance / 0.05 - 1) <= 0.15));
    DET(fx,
        "Set 1, first hop %.3f m, clearance %.3f m (criterion: either within 15 %% of 5 cm); with the losses on %.3f "
        "and "
        "%.3f m; %s",
        b ? b->hopping_height : NA, b ? b->ground_clearance : NA, l1->nbounce ? l1->bounce[0].hopping_height : NA,
        l1->nbounce ? l1->bounce[0].ground_clearance : NA, kExp);
    fx = new_finding(f, &nf, "I", "experiment: at least two rebounds",
                     "It was capable of rebounding at least twice (cf. Fig. 2).");
    fx->status = finding_status(s1->nbounce >= 2);
    DET(fx, "Set 1: %d bounces (with the losses on %d); %s", s1->nbounce, l1->nbounce, kExp);
    fx = new_finding(
        f, &nf, "I", "experiment: the flight between the first and second bounce lasts about 150 ms",
        "The initiated flight phase between the first and second bounce lasted for about 150 ms (cf. Fig. 2).");
    fx->status = finding_status(b && fabs(1e3 * b->flight_time / 150 - 1) <= 0.15);
    DET(fx, "Set 1, first flight %.0f ms (criterion: within 15 %% of 150 ms); with the losses on %.0f ms; %s",
        b ? 1e3 * b->flight_time : NA, l1->nbounce ? 1e3 * l1->bounce[0].flight_time : NA, kExp);
    fx = new_finding(
        f, &nf, "I", "experiment: the peaks at the joints and motors decrease distally, smallest at the hip",
        "Further, the peaks arriving at the joints and thus motors decrease distally, being smallest at the hip "
        "level.");
    fx->status =
        finding_status(s1->peak_gearbox[0] < s1->peak_gearbox[1] && s1->peak_gearbox[0] < s1->peak_gearbox[2] &&
                       s1->peak_joint[0] < s1->peak_joint[1] && s1->peak_joint[0] < s1->peak_joint[2]);
    DET(fx,
        "Set 1, gearbox ankle/knee/hip %.2f/%.2f/%.2f N m, joint %.2f/%.2f/%.2f N m (paper's own Table IV Set 1: 4.52/"
        "3.85/1.95 and 11.36/7.16/4.46); %s",
        s1->peak_gearbox[2], s1->peak_gearbox[1], s1->peak_gearbox[0], s1->peak_joint[2], s1->peak_joint[1],
        s1->peak_joint[0], kExp);
  }
  // --- III.A, the stiff robot
  Finding* fx =
      new_finding(f, &nf, "III.A", "stiff: the ankle gearbox peak exceeds 12 N m already at 5 cm",
                  "Assuming a maximum possible peak torque of 12 Nm, a dropping height of only 5 cm seems to be "
                  "already causing some damage to the motors.");
  fitted(fx, kFitStiff);
  fx->status = finding_status(stiffres[0].max_gearbox > base.limit);
  DET(fx, "largest gearbox peak at 5 cm: %.2f N m (ankle; paper 13.89)", stiffres[0].max_gearbox);
  fx =
      new_finding(f, &nf, "III.A", "stiff: the ankle gearbox peak is significantly higher than the knee's or the hip's",
                  "The maximum torques arriving at the gearbox of the ankle motor amounts to 13.99 Nm, significantly "
                  "higher than that for the knee or hip motor.");
  fitted(fx, kFitStiff);
  {
    int ok = 1;
    for (int i = 0; i < 3; i++)
      ok &= stiffres[i].peak_gearbox[2] > 2 * fmax(stiffres[i].peak_gearbox[1], stiffres[i].peak_gearbox[0]);
    fx->status = finding_status(ok);
    DET(fx,
        "5 cm: ankle %.2f, knee %.2f, hip %.2f N m (paper 13.89, 3.67, 0.95; the text's 13.99 is the table's "
        "13.89); criterion: ankle over twice the others at every height",
        stiffres[0].peak_gearbox[2], stiffres[0].peak_gearbox[1], stiffres[0].peak_gearbox[0]);
  }
  fx =
      new_finding(f, &nf, "III.A", "stiff: the gearbox peaks fall drastically from the ankle to the knee to the hip",
                  "The peak torques on the gears caused by peak GRF at ground contact seem to decrease drastically for "
                  "the distal joints resp. motors.");
  fitted(fx, kFitStiff);
  {
    // Table II falls by 3.4-4.0 fx at each step; "drastically" read as each step at least halving
    int ok = 1;
    for (int i = 0; i < 3; i++)
      ok &= stiffres[i].peak_gearbox[2] > 2 * stiffres[i].peak_gearbox[1] &&
            stiffres[i].peak_gearbox[1] > 2 * stiffres[i].peak_gearbox[0];
    fx->status = finding_status(ok);
    DET(fx,
        "15 cm: ankle/knee %.2f x, knee/hip %.2f x (Table II %.2f x and %.2f x); criterion: each step at least halves "
        "the peak at every height (the knee/hip step is the predicted one)",
        stiffres[2].peak_gearbox[2] / stiffres[2].peak_gearbox[1],
        stiffres[2].peak_gearbox[1] / stiffres[2].peak_gearbox[0], 23.54 / 5.91, 5.91 / 1.73);
  }
  fx = new_finding(
      f, &nf, "III.A", "stiff: the same hopping height, duty factor and flight phase at every height",
      "Interestingly, at all different dropping heights the same hopping height\u00b9, duty factor and flight "
      "phase duration are achieved.");
  fitted(fx,
         "Table II's flight phase at 5/10/15 cm was a calibration target (spr_biobiped_calibrate), which could not "
         "make it constant; hopping height and duty factor were not fitted");
  {
    double sh = spread3(stiffres, 0), sd = spread3(stiffres, 1), sf = spread3(stiffres, 2);
    // the table's rounding: 1 mm, 0.01 %, 1 ms (footnote 1: equal to the fifth decimal)
    fx->status = finding_status(sh < 0.0005 && sd < 0.005 && sf < 0.0005);
    DET(fx,
        "5/10/15 cm: hop %.3f/%.3f/%.3f m, duty %.2f/%.2f/%.2f %%, flight %.0f/%.0f/%.0f ms (paper 0.036, 52.49 %%, 85 "
        "ms "
        "at all three); criterion: equal to the table's rounding",
        stiffres[0].bounce[0].hopping_height, stiffres[1].bounce[0].hopping_height,
        stiffres[2].bounce[0].hopping_height, 100 * stiffres[0].bounce[0].duty_factor,
        100 * stiffres[1].bounce[0].duty_factor, 100 * stiffres[2].bounce[0].duty_factor,
        1e3 * stiffres[0].bounce[0].flight_time, 1e3 * stiffres[1].bounce[0].flight_time,
        1e3 * stiffres[2].bounce[0].flight_time);
  }
  fx =
      new_finding(f, &nf, "III.A", "stiff: the ground clearance differs between the heights, not widely",
                  "Note, however, that the achieved hopping heights correlate with different ground clearances, albeit "
                  "not differing too widely.");
  {
    double c[3];
    for (int i = 0; i < 3; i++) c[i] = stiffres[i].bounce[0].ground_clearance;
    fx->status = finding_status(c[0] < c[1] && c[1] < c[2] && c[2] < 0.05);
    DET(fx, "5/10/15 cm: %.1f/%.1f/%.1f mm (paper 4/9/12 mm); criterion: rises with the height and stays under 5 cm",
        1e3 * c[0], 1e3 * c[1], 1e3 * c[2]);
  }
  fx = new_finding(
      f, &nf, "III.A", "stiff: contact and flight phases last the same at every height",
      "As can be seen in Fig. 5, due to the larger falling heights the first contact points after falling are "
      "shifted, but the duration of the contact and flight phases are identical.");
  fitted(fx, "the flight phase was a calibration target (spr_biobiped_calibrate); the contact duration was not");
  {
    double st[3], fl[3];
    for (int i = 0; i < 3; i++) {
      const sprDropBounce* b = &stiffres[i].bounce[0];
      fl[i] = 1e3 * b->flight_time;
      st[i] = fl[i] * b->duty_factor / (1 - b->duty_factor); // duty = stance / (stance + flight)
    }
    fx->status = finding_status(fmax(fmax(st[0], st[1]), st[2]) - fmin(fmin(st[0], st[1]), st[2]) < 1 &&
                                fmax(fmax(fl[0], fl[1]), fl[2]) - fmin(fmin(fl[0], fl[1]), fl[2]) < 1);
    DET(fx,
        "5/10/15 cm: contact %.0f/%.0f/%.0f ms, flight %.0f/%.0f/%.0f ms (paper: 94 and 85 ms at all three, from its "
        "duty factor and flight); criterion: equal to 1 ms",
        st[0], st[1], st[2], fl[0], fl[1], fl[2]);
  }
  fx =
      new_finding(f, &nf, "III.A", "stiff: the energy restitution falls as the height rises",
                  "Also, the energy restitution decreases for larger falling heights, i.e. more energy is dissipated.");
  fx->status = finding_status(ER(&stiffres[0]) > ER(&stiffres[1]) && ER(&stiffres[1]) > ER(&stiffres[2]));
  DET(fx, "5/10/15 cm: %.2f, %.2f, %.2f %% (paper 17.15, 13.12, 11.05)", ER(&stiffres[0]), ER(&stiffres[1]),
      ER(&stiffres[2]));
  fx = new_finding(
      f, &nf, "III.A", "stiff: above 5 cm the ankle motor is at risk (critical height at most 5 cm)",
      "Finally, based on the peak torques given in the table it can be concluded that dropping a such stiff "
      "robot from heights larger than 5 cm can cause critical damage to the ankle motor.");
  fitted(fx, kFitStiff);
  if (critical) {
    fx->status = finding_status(crit[0] <= 0.05);
    DET(fx, "critical height %.3f m (the ankle's limit)", crit[0]);
  } else {
    fx->status = finding_status(stiffres[0].max_gearbox > base.limit);
    DET(fx, "5 cm: %.2f N m (critical heights not run: --no-critical)", stiffres[0].max_gearbox);
  }
  fx = new_finding(
      f, &nf, "III.A", "stiff: one bounce at every height",
      "Note also that regardless of the falling height only one bounce is initiated by the first impact which "
      "explains the small energy restitution ratios.");
  fx->status = finding_status(stiffres[0].nbounce == 1 && stiffres[1].nbounce == 1 && stiffres[2].nbounce == 1);
  DET(fx,
      "bounces at 5/10/15 cm: %d, %d, %d (bounce criteria, unpublished: --sensitivity rows bounce_clearance, "
      "bounce_min_flight)",
      stiffres[0].nbounce, stiffres[1].nbounce, stiffres[2].nbounce);
  // --- III.B, the b-SEA robot
  if (critical) { // the critical heights (skipped with --no-critical, and these findings with them)
    fx = new_finding(
        f, &nf, "III.B", "b-SEA (87 N m/rad): gearbox limit reached at about 25 cm",
        "In contrast to the stiff robot, here the falling heights can be up to 25 cm before the torques acting "
        "on the motor gearboxes enter the range of critical values potentially damaging the motors.");
    // the paper's heights are multiples of 5 cm: 25 cm passes and 30 cm does not
    fx->status = finding_status(crit[1] >= 0.25 && crit[1] < 0.30);
    DET(fx,
        "critical height %.3f m; criterion: in [0.25, 0.30) m (25 cm passes, the next 5 cm step does not); "
        "bsea_ratio moves it (--sensitivity)",
        crit[1]);
    fx = new_finding(f, &nf, "III.B", "b-SEA: less stiff joints allow larger drops",
                     "The falling heights can be however also even larger for less stiffer joints.");
    fx->status = finding_status(crit[3] > crit[1]);
    DET(fx, "critical height at 0.5 x 87 N m/rad %.3f m, at 1 x %.3f m", crit[3], crit[1]);
  }
  {
    double gb[3], gs[3];
    for (int i = 0; i < 3; i++) {
      gb[i] = bsea[i].peak_grf_leg;
      gs[i] = stiffres[i].peak_grf_leg;
    }
    fx = new_finding(f, &nf, "III.B", "b-SEA: the GRF peak rises more slowly with the height than the stiff robot's",
                     "As for the GRF peaks, it can be noted that they increase less quickly than for the stiff robot.");
    fitted(fx, "the stiff robot's GRF was a calibration target (spr_biobiped_calibrate); the b-SEA's is predicted");
    fx->status = finding_status(gb[2] - gb[0] < gs[2] - gs[0]);
    DET(fx, "5 -> 15 cm, one leg: b-SEA %.0f -> %.0f N (+%.0f), stiff %.0f -> %.0f N (+%.0f)", gb[0], gb[2],
        gb[2] - gb[0], gs[0], gs[2], gs[2] - gs[0]);
    fx = new_finding(
        f, &nf, "III.B", "b-SEA: the GRF peak is already lower at 5 cm and stays lower",
        "At 5 cm they are already significantly smaller and increase slower than for the stiff robot at larger "
        "falling heights.");
    fitted(fx, "the stiff robot's GRF was a calibration target (spr_biobiped_calibrate); the b-SEA's is predicted");
    fx->status = finding_status(gb[0] < gs[0] && gb[1] < gs[1] && gb[2] < gs[2] && gb[2] - gb[0] < gs[2] - gs[0]);
    DET(fx, "one leg, 5/10/15 cm: b-SEA %.0f/%.0f/%.0f N, stiff %.0f/%.0f/%.0f N", gb[0], gb[1], gb[2], gs[0], gs[1],
        gs[2]);
  }
  for (int k = 0; k < 2; k++) {
    // Table III's joint torques against Table II's gearbox torques at 15 cm agree within 14.5 %
    // (the hip): "very well" read as every joint within 15 %
    double w = 0;
    int lo = k ? 0 : 2, hi = k ? 1 : 2, wi = lo, wg = 0;
    for (int i = lo; i <= hi; i++)
      for (int g = 0; g < 3; g++) {
        double e = rel(bsea[i].bounce[0].peak_joint[g], stiffres[i].bounce[0].peak_gearbox[g]);
        if (e > w) w = e, wi = i, wg = g;
      }
    fx = new_finding(
        f, &nf, "III.B",
        k ? "b-SEA joint torques = stiff gearbox torques at 5 and 10 cm as well"
          : "b-SEA joint torques at 15 cm agree very well with the stiff robot's gearbox torques",
        k ? "This is also true for the other falling heights the stiff robot was tested at."
          : "It can be also recognized that the torques at the joints agree very well with the torques on the "
            "motor of the stiff robot at this falling height proving the same simulation conditions and setup "
            "for each study.");
    fitted(fx, kFitStiff);
    fx->status = finding_status(w <= 0.15);
    DET(fx,
        "%s: b-SEA joint ankle/knee/hip %.2f/%.2f/%.2f vs stiff gearbox %.2f/%.2f/%.2f N m; largest difference %.1f %% "
        "(%s at %.0f cm); criterion: within 15 %% (the paper's own at 15 cm: 10.7/8.1/14.5 %%)",
        k ? "10 cm" : "15 cm", bsea[hi].bounce[0].peak_joint[2], bsea[hi].bounce[0].peak_joint[1],
        bsea[hi].bounce[0].peak_joint[0], stiffres[hi].bounce[0].peak_gearbox[2],
        stiffres[hi].bounce[0].peak_gearbox[1], stiffres[hi].bounce[0].peak_gearbox[0], 100 * w, kJointName[wg],
        100 * kH[wi]);
  }
  fx =
      new_finding(f, &nf, "III.B", "b-SEA: the restitution rises with the compliance and falls with the height",
                  "Note that the energy restitution ratio increases with joint compliance, it decreases with increased "
                  "falling height.");
  fx->status = finding_status(ER(&t3[0]) > ER(&t3[1]) && ER(&t3[1]) > ER(&t3[2]) && ER(&t3[2]) > ER(&t3[3]) &&
                              ER(&bsea[0]) > ER(&bsea[1]) && ER(&bsea[1]) > ER(&bsea[2]));
  DET(fx,
      "15 cm x1/5/10/20: %.2f, %.2f, %.2f, %.2f %% (paper 26.9, 12.71, 11.33, 10.71); 1 x at 5/10/15 cm: %.2f, %.2f, "
      "%.2f %%",
      ER(&t3[0]), ER(&t3[1]), ER(&t3[2]), ER(&t3[3]), ER(&bsea[0]), ER(&bsea[1]), ER(&bsea[2]));
  fx = new_finding(
      f, &nf, "III.B", "b-SEA x1 -> x20: the restitution falls rapidly and the bounces go from two to one",
      "It can be noticed that the energy restitution ratio diminishes rapidly with higher joint stiffness, and "
      "with it also the number of bounces from two to one.");
  fx->status = finding_status(ER(&t3[0]) > ER(&t3[1]) && ER(&t3[1]) > ER(&t3[2]) && ER(&t3[2]) > ER(&t3[3]) &&
                              t3[0].nbounce == 2 && t3[1].nbounce == 1 && t3[2].nbounce == 1 && t3[3].nbounce == 1);
  DET(fx, "x1/5/10/20: restitution %.2f, %.2f, %.2f, %.2f %%, bounces %d, %d, %d, %d (paper 2, 1, 1, 1)", ER(&t3[0]),
      ER(&t3[1]), ER(&t3[2]), ER(&t3[3]), t3[0].nbounce, t3[1].nbounce, t3[2].nbounce, t3[3].nbounce);
  fx = new_finding(
      f, &nf, "III.B", "b-SEA x20 approximately rebounds like the stiff robot",
      "Further it can be read off of the curves in Fig. 6 and of the numbers in Table III that joint "
      "stiffness values of around 20 x 87 Nnyrad approximately yield the passive rebound behavior of the stiff "
      "robot.");
  fx->status = finding_status(t3[3].nbounce == stiffres[2].nbounce &&
                              fabs(ER(&t3[3]) - ER(&stiffres[2])) < fabs(ER(&t3[2]) - ER(&stiffres[2])));
  DET(fx,
      "15 cm: %d vs %d bounces; restitution x10 %.2f, x20 %.2f, stiff %.2f %%; criterion: the same bounce count and "
      "x20 nearer the stiff robot than x10",
      t3[3].nbounce, stiffres[2].nbounce, ER(&t3[2]), ER(&t3[3]), ER(&stiffres[2]));
  {
    double s20[NMET], sst[NMET], worst = 0;
    int wm = 0;
    metrics(&t3[3].bounce[0], s20);
    metrics(&stiffres[2].bounce[0], sst);
    // the rebound metrics: the paper's own x20 gearbox torques are a third of the stiff robot's
    // (8.97 vs 23.54 N m), so "each performance criteria" cannot include the torques
    for (int m = 0; m < NMET; m++) {
      if (m >= M_TMA && m <= M_TJH) continue;
      if (rel(s20[m], sst[m]) > worst) worst = rel(s20[m], sst[m]), wm = m;
    }
    fx = new_finding(f, &nf, "III.B", "b-SEA x20: each rebound criterion very close to the stiff robot's",
                     "The values for each performance criteria are very close.");
    fitted(fx, "the stiff robot's GRF and flight phase were calibration targets (spr_biobiped_calibrate)");
    fx->status = finding_status(worst <= 0.194);
    DET(fx,
        "largest difference %.1f %% (%s: %.4g vs %.4g); criterion: within the paper's own largest x20-vs-stiff "
        "difference, "
        "19.4 %% (hopping height 0.043 vs 0.036 m)",
        100 * worst, kMetName[wm], s20[wm], sst[wm]);
  }
  // --- III.C, BioBiped1
  fx = new_finding(
      f, &nf, "III.C", "BioBiped1: drops up to at least 1.4 m stay under the 12 N m gearbox limit",
      "The falling heights can go up to at least 1.4 m without running the risk of exceeding the maximum "
      "possible motor torque values, assuming that the segments and the overall mechanics are robust enough for "
      "the impact forces occurring at these heights which amount to approximately 13 times the body weight of "
      "BioBiped1.");
  fx->model = kLossesOn;
  fx->status = finding_status(l14->max_gearbox <= base.limit && (!critical || crit[4] >= 1.4));
  DET(fx, "losses on: largest gearbox peak at 1.4 m %.2f N m, critical height %.3f m; lossless: %.2f N m, %.3f m",
      l14->max_gearbox, critical ? crit[4] : NA, bb1[3].max_gearbox, critical ? crit[2] : NA);
  fx =
      new_finding(f, &nf, "III.C", "BioBiped1 at 1.4 m: impact forces about 13 times the body weight", f[nf - 1].quote);
  fitted(fx,
         "the body weight is the total mass, whose mass scale was fitted to Table II's peak GRF and flight "
         "(spr_biobiped_calibrate)");
  {
    double bw = mtot * g0, a = bb1[3].peak_grf / bw, b = l14->peak_grf / bw;
    fx->status = finding_status(fabs(a - 13) <= 0.15 * 13);
    DET(fx,
        "peak GRF of both legs at 1.4 m %.0f N = %.1f x body weight (%.2f kg; one leg %.1f x); with the losses on %.1f "
        "x; "
        "criterion: within 15 %% of 13",
        bb1[3].peak_grf, a, mtot, bb1[3].peak_grf_leg / bw, b);
  }
  {
    double r = bb1[3].max_gearbox / bb1[0].max_gearbox;
    fx = new_finding(
        f, &nf, "III.C", "BioBiped1: the gearbox torques rise only very slowly with the height",
        "Further, increasing the falling heights leads only very slowly to increased torques at the gearboxes.");
    // a linear spring's peak force grows with the impact speed, sqrt(h): 3.74 fx from 0.1 to 1.4 m
    fx->status = finding_status(r < sqrt(1.4 / 0.1));
    DET(fx,
        "largest gearbox peak 0.1/0.4/1.0/1.4 m: %.2f/%.2f/%.2f/%.2f N m, %.2f x from 0.1 to 1.4 m; criterion: under "
        "the "
        "impact speed's %.2f x (a linear spring's growth)",
        bb1[0].max_gearbox, bb1[1].max_gearbox, bb1[2].max_gearbox, bb1[3].max_gearbox, r, sqrt(1.4 / 0.1));
  }
  fx = new_finding(f, &nf, "III.C", "BioBiped1: gearbox torques start much lower than the b-SEA robot's",
                   "The values start already at a much lower level for the BioBiped1 robot compared to the b-SEA robot "
                   "which is due to the softer knee and ankle stiffness values.");
  fx->status = finding_status(bb1[0].peak_gearbox[2] < bsea[1].peak_gearbox[2] &&
                              bb1[0].peak_gearbox[1] < bsea[1].peak_gearbox[1]);
  DET(fx, "10 cm, ankle/knee gearbox: BioBiped1 %.2f/%.2f vs b-SEA %.2f/%.2f N m (15 cm: %.2f/%.2f vs %.2f/%.2f)",
      bb1[0].peak_gearbox[2], bb1[0].peak_gearbox[1], bsea[1].peak_gearbox[2], bsea[1].peak_gearbox[1],
      s1->peak_gearbox[2], s1->peak_gearbox[1], bsea[2].peak_gearbox[2], bsea[2].peak_gearbox[1]);
  {
    int ok = 1;
    for (int i = 0; i < 4; i++)
      for (int g = 1; g < 3; g++) ok &= bb1[i].peak_joint[g] >= 2 * bb1[i].peak_gearbox[g];
    fx = new_finding(
        f, &nf, "III.C", "BioBiped1: joint torques become extremely large while the motor torques stay small",
        "It should be also noted that the torques on the joints, $\\tau_{e, \\mathrm{Hip}}$, $\\tau_{e, "
        "\\mathrm{Kne}}$, $\\tau_{e, \\mathrm{Ank}}$, become extremely large while the torques on the motors "
        "remain relatively small.");
    fitted(fx, kFitPulley);
    fx->status = finding_status(ok);
    DET(fx,
        "1.4 m: knee joint %.2f vs gearbox %.2f, ankle %.2f vs %.2f N m; criterion: knee and ankle joint torques at "
        "least "
        "twice the gearbox's at every height",
        bb1[3].peak_joint[1], bb1[3].peak_gearbox[1], bb1[3].peak_joint[2], bb1[3].peak_gearbox[2]);
  }
  {
    double gj = bb1[3].peak_joint[1] / bb1[0].peak_joint[1], gm = bb1[3].peak_gearbox[1] / bb1[0].peak_gearbox[1];
    double ga = bb1[3].peak_joint[2] / bb1[0].peak_joint[2], gma = bb1[3].peak_gearbox[2] / bb1[0].peak_gearbox[2];
    fx =
        new_finding(f, &nf, "III.C", "BioBiped1: gearbox torques do not grow by the joint torques' ratio",
                    "Especially they do not increase by the same ratio as the joint torques which is due to the highly "
                    "nonlinear actuation.");
    fx->status = finding_status(fabs(gj / gm - 1) > 0.1 || fabs(ga / gma - 1) > 0.1);
    DET(fx,
        "0.1 -> 1.4 m: knee joint x %.2f, gearbox x %.2f; ankle joint x %.2f, gearbox x %.2f; criterion: the growths "
        "differ by more than 10 %% at the knee or the ankle",
        gj, gm, ga, gma);
  }
  {
    double r = bb1[2].peak_joint[1] / bb1[2].peak_gearbox[1];
    fx = new_finding(
        f, &nf, "III.C", "BioBiped1 at 1 m: knee joint torque almost three times the motor's",
        "For instance, at the falling height of 1 m the torques on the knee joint are almost three times higher "
        "than on the coupled motor.");
    fitted(fx, kFitPulley);
    fx->status = finding_status(r >= 2.5 && r < 3.5);
    DET(fx, "1 m: knee joint %.2f vs gearbox %.2f N m, ratio %.2f; criterion: rounds to 3", bb1[2].peak_joint[1],
        bb1[2].peak_gearbox[1], r);
  }
  {
    int dec = 1, inc = 1, opp = 1;
    for (int i = 0; i + 1 < 4; i++) {
      dec &= ER(&bb1[i + 1]) < ER(&bb1[i]);
      for (int g = 0; g < 3; g++) inc &= bb1[i + 1].peak_gearbox[g] > bb1[i].peak_gearbox[g];
      opp &= (ER(&bb1[i + 1]) - ER(&bb1[i])) * (bb1[i + 1].max_gearbox - bb1[i].max_gearbox) < 0;
    }
    char hs[256];
    snprintf(hs, sizeof hs,
             "0.1/0.4/1.0/1.4 m: restitution %.1f/%.1f/%.1f/%.1f %%, bounces %d/%d/%d/%d, largest gearbox peak "
             "%.2f/%.2f/%.2f/%.2f N m",
             ER(&bb1[0]), ER(&bb1[1]), ER(&bb1[2]), ER(&bb1[3]), bb1[0].nbounce, bb1[1].nbounce, bb1[2].nbounce,
             bb1[3].nbounce, bb1[0].max_gearbox, bb1[1].max_gearbox, bb1[2].max_gearbox, bb1[3].max_gearbox);
    fx = new_finding(f, &nf, "III.C", "BioBiped1 over the heights: the restitution moves against the gearbox torques",
                     "Note also that the energy restitution change seems to run counter to the value changes of "
                     "$\\tau_{\\rm e,M\\,Ank},\\,\\tau_{\\rm e,M\\,Kne},$ and $\\tau_{\\rm e,M\\,Hip}.$");
    fx->status = finding_status(opp);
    DET(fx, "%s; criterion: opposite signs between consecutive heights", hs);
    fx = new_finding(f, &nf, "III.C",
                     "BioBiped1 over the heights: restitution falls, bounces go from one to two, gearbox "
                     "torques rise",
                     "As the energy restitution decreases, the number of bounces increases from one to two "
                     "and the torques at the gearbox continuously increase.");
    int nb_ok = bb1[0].nbounce == 1 && bb1[3].nbounce == 2;
    for (int i = 0; i + 1 < 4; i++) nb_ok &= bb1[i + 1].nbounce >= bb1[i].nbounce;
    fx->status = finding_status(dec && inc && nb_ok);
    DET(fx, "%s; criterion: restitution falls, bounces rise from 1 to 2, every gearbox peak rises", hs);
  }
  {
    // "the ratio of 28 %" read as the first bounce's restitution at which a second bounce
    // appears: between the highest restitution with one bounce and the lowest with two or more
    double hi1[2] = {-1, -1}, lo2[2] = {1e9, 1e9};
    for (int i = 0; i < 4; i++) { // b-SEA: Table III's four stiffnesses
      if (t3[i].nbounce == 1)
        hi1[0] = fmax(hi1[0], ER(&t3[i]));
      else if (t3[i].nbounce > 1)
        lo2[0] = fmin(lo2[0], ER(&t3[i]));
    }
    for (int i = 0; i < 4; i++) { // BioBiped1: Fig. 7's heights and 1 m
      if (bb1[i].nbounce == 1)
        hi1[1] = fmax(hi1[1], ER(&bb1[i]));
      else if (bb1[i].nbounce > 1)
        lo2[1] = fmin(lo2[1], ER(&bb1[i]));
    }
    int ok = 1;
    for (int k = 0; k < 2; k++) ok &= hi1[k] >= 0 && lo2[k] < 1e9 && hi1[k] - 3 <= 28 && 28 <= lo2[k] + 3;
    fx = new_finding(
        f, &nf, "III.C", "b-SEA and BioBiped1: the second bounce appears at the same restitution, about 28 %",
        "Interestingly the increase of bounces can be detected both for the b-SEA and BioBiped1 robot at almost "
        "the same ratio of 28 % despite the different joint stiffness values.");
    fx->status = finding_status(ok);
    char b[2][96];
    for (int k = 0; k < 2; k++) {
      if (hi1[k] < 0 || lo2[k] >= 1e9)
        snprintf(b[k], sizeof b[k], "no change of the bounce count (%s)",
                 hi1[k] < 0 ? "two or more in every run" : "one in every run");
      else
        snprintf(b[k], sizeof b[k], "one bounce up to %.1f %%, two or more from %.1f %%", hi1[k], lo2[k]);
    }
    DET(fx,
        "the ratio read as the first bounce's restitution at which a second bounce appears; b-SEA (Table III's four "
        "stiffnesses): %s; BioBiped1 Set 1 (0.1, 0.4, 1.0, 1.4 m): %s; criterion: 28 %% inside both brackets (3 points "
        "of slack)",
        b[0], b[1]);
  }
  // Table IV: Set 1 against Set 2 (lossless; with the losses in the details)
  fx = new_finding(f, &nf, "III.C", "BioBiped1: the restitution rises from Set 1 to the stiffer Set 2",
                   "At first sight it might be not quite understandable why the energy restitution ratio rises for "
                   "increased joint stiffness in knee and ankle joints.");
  fx->status = finding_status(ER(s2) > ER(s1));
  DET(fx, "first bounce: Set 1 %.2f %%, Set 2 %.2f %% (paper 31.3, 44.61); with the losses on %.2f, %.2f %%", ER(s1),
      ER(s2), ER(l1), ER(l2));
  fx = new_finding(f, &nf, "III.C",
                   "BioBiped1: the bounces increase up to four (Set 1 once, Set 2 four times; Table IV)",
                   "Also the number of bounces increases up to four.");
  fx->status = finding_status(s1->nbounce == 1 && s2->nbounce == 4);
  DET(fx,
      "Set 1 / Set 2: %d / %d bounces (paper 1 / 4); with the losses on (--losses on): %d / %d; no loss setting "
      "sprung has gives both (tendon_c, tendon_mu: --sensitivity)",
      s1->nbounce, s2->nbounce, l1->nbounce, l2->nbounce);
  fx = new_finding(
      f, &nf, "III.C", "BioBiped1: Set 2 hops higher with more ground clearance than Set 1",
      "In fact, the whole passive movement seem to become more dynamic, with larger hopping heights and ground "
      "clearances.");
  fx->status = finding_status(s2->bounce[0].hopping_height > s1->bounce[0].hopping_height &&
                              s2->bounce[0].ground_clearance > s1->bounce[0].ground_clearance);
  DET(fx,
      "first bounce, Set 2 vs Set 1: hop %.3f vs %.3f m, clearance %.3f vs %.3f m (paper 0.118 vs 0.11, 0.066 vs "
      "0.032); "
      "with the losses on: hop %.3f vs %.3f m",
      s2->bounce[0].hopping_height, s1->bounce[0].hopping_height, s2->bounce[0].ground_clearance,
      s1->bounce[0].ground_clearance, l2->nbounce ? l2->bounce[0].hopping_height : NA,
      l1->nbounce ? l1->bounce[0].hopping_height : NA);
  fx = new_finding(f, &nf, "III.C", "BioBiped1: the knee and ankle motor peaks rise from Set 1 to Set 2",
                   "Only the increase in peak torques on the motors indicates the increased joint stiffness.");
  fx->status = finding_status(s2->bounce[0].peak_gearbox[2] > s1->bounce[0].peak_gearbox[2] &&
                              s2->bounce[0].peak_gearbox[1] > s1->bounce[0].peak_gearbox[1]);
  DET(fx,
      "first bounce, Set 1 -> Set 2: ankle %.2f -> %.2f, knee %.2f -> %.2f N m (paper 4.52 -> 6.77, 3.85 -> 5.63; the "
      "stiffened joints)",
      s1->bounce[0].peak_gearbox[2], s2->bounce[0].peak_gearbox[2], s1->bounce[0].peak_gearbox[1],
      s2->bounce[0].peak_gearbox[1]);
  {
    double p1, dip, p2;
    int ok = grf_double_peak(&recs[7], &p1, &dip, &p2);
    fx = new_finding(
        f, &nf, "III.C", "BioBiped1 Set 1: the GRF dips slightly before a second, higher peak (Fig. 8)",
        "By analyzing the curves plotted in Fig. 8 we recognize that due to the soft ankle joint and the "
        "nonlinear actuation dynamics the GRF slightly decrease before going up to a second even higher peak.");
    fx->status = finding_status(ok);
    DET(fx,
        "first stance, both legs: first peak %.0f N, dip to %.0f N, then %.0f N; criterion: a dip of at least 1 %% of "
        "the "
        "largest peak between a first peak and a higher one",
        p1, dip, p2);
  }
  {
    double d1[3], d2[3];
    hold_error(&recs[7], d1);
    hold_error(&recs[8], d2);
    fx = new_finding(
        f, &nf, "III.C", "BioBiped1: Set 2 holds the initial joint positions much better than Set 1 (Fig. 8)",
        "As can be seen in the curves of Fig. 8 the original positions are held much better by the stiffer "
        "configured robot (Set 2).");
    fx->status = finding_status(d2[2] < d1[2] && d2[1] < d1[1]);
    DET(fx, "largest departure from the initial angle, Set 1 / Set 2: ankle %.1f / %.1f deg, knee %.1f / %.1f deg",
        d1[2] * 180 / M_PI, d2[2] * 180 / M_PI, d1[1] * 180 / M_PI, d2[1] * 180 / M_PI);
  }
  // --- IV
  {
    int ok = 1;
    for (int i = 0; i < 3; i++) ok &= ER(&bsea[i]) > ER(&stiffres[i]);
    ok &= ER(s1) > ER(&stiffres[2]) && ER(s2) > ER(&stiffres[2]);
    fx = new_finding(
        f, &nf, "IV", "compliant robots restitute more energy than the stiff one",
        "While the energy restitution ratio increases for compliant systems, compared to stiff systems, it should "
        "be noted that it also depends on the type of actuation.");
    fx->status = finding_status(ok);
    DET(fx, "5/10/15 cm: b-SEA %.1f/%.1f/%.1f vs stiff %.1f/%.1f/%.1f %%; 15 cm BioBiped1 Set 1/Set 2 %.1f/%.1f %%",
        ER(&bsea[0]), ER(&bsea[1]), ER(&bsea[2]), ER(&stiffres[0]), ER(&stiffres[1]), ER(&stiffres[2]), ER(s1), ER(s2));
  }
  {
    int lower = 1;
    for (int i = 0; i < 3; i++)
      for (int g = 0; g < 3; g++) lower &= bsea[i].peak_gearbox[g] < stiffres[i].peak_gearbox[g];
    fx = new_finding(f, &nf, "IV",
                     "stiff actuation passes the impacts to the motors: higher gearbox peaks than the b-SEA's",
                     "Due to the stiff actuation the impact forces are directly transmitted to the motors.");
    fitted(
        fx,
        "the stiff robot's ankle peak through the toe length (Table II's ankle lever), and the b-SEA gearbox torque is "
        "its joint torque over bsea_ratio 2.34, the mean tau_e,J / tau_e,M of Table III's 1 x 87 row");
    fx->status = finding_status(lower);
    DET(fx,
        "15 cm ankle/knee/hip: b-SEA %.2f/%.2f/%.2f vs stiff %.2f/%.2f/%.2f N m (every joint at 5, 10, 15 cm compared)",
        bsea[2].peak_gearbox[2], bsea[2].peak_gearbox[1], bsea[2].peak_gearbox[0], stiffres[2].peak_gearbox[2],
        stiffres[2].peak_gearbox[1], stiffres[2].peak_gearbox[0]);
  }
  {
    double vb[NMET], vt[NMET], w = 0;
    int wmet = 0, have = bs2->nbounce > 0 && s2->nbounce > 0;
    if (have) {
      metrics(&bs2->bounce[0], vb);
      metrics(&s2->bounce[0], vt);
      for (int m = 0; m < NMET; m++) {
        if (m >= M_TMA && m <= M_TJH) continue;
        if (rel(vb[m], vt[m]) > w) w = rel(vb[m], vt[m]), wmet = m;
      }
    }
    fx = new_finding(
        f, &nf, "IV",
        "b-SEA with Set 2's stiffnesses (87/56/56 N m/rad) gives almost the same results as "
        "BioBiped1 Set 2",
        "Simulating a b-SEA robot with the parameters of \"Set 2\" (87 Nm/rad, 56 Nm/rad, 56 "
        "Nm/rad for the hip, knee and ankle joint) yields almost the same results as for the BioBiped1 actuation.");
    fitted(fx, kFitHoles);
    fx->status = finding_status(have && bs2->nbounce == s2->nbounce && w <= 0.15);
    if (have)
      DET(fx,
          "15 cm: %d vs %d bounces; first-bounce rebound metrics differ by at most %.1f %% (%s: %.4g vs %.4g; 15 %% "
          "allowed); ankle gearbox %.2f vs %.2f N m, joint %.2f vs %.2f N m; with the losses on the tendons lose "
          "energy the "
          "b-SEA does not",
          bs2->nbounce, s2->nbounce, 100 * w, kMetName[wmet], vb[wmet], vt[wmet], vb[M_TMA], vt[M_TMA], vb[M_TJA],
          vt[M_TJA]);
    else
      DET(fx, "15 cm: %d vs %d bounces", bs2->nbounce, s2->nbounce);
  }
  {
    // the drop starts from rest: the fall lasts sqrt(2 h / g), whatever the robot
    double t5 = 1e3 * sqrt(2 * 0.05 / g0), t14 = 1e3 * sqrt(2 * 1.4 / g0), h227 = 0.5 * g0 * 0.227 * 0.227;
    fx =
        new_finding(f, &nf, "IV", "falling times between 102 and 227 ms",
                    "In our studies the falling times vary between 102 ms and 227 ms depending on the falling height.");
    fx->status = finding_status(t14 <= 227.5 && t5 >= 101.5);
    DET(fx, "from rest, the paper's heights 5 cm to 1.4 m fall %.0f to %.0f ms; 227 ms is a %.3f m fall, 102 ms %.3f m",
        t5, t14, h227, 0.5 * g0 * 0.102 * 0.102);
  }
  {
    double lo = INFINITY, hi = 0;
    for (int c = 0; c < NCASE; c++) {
      const Case* k = &kCases[c];
      if (k->variant == SPR_BIOBIPED_STIFF) continue;
      for (int g = 0; g < 3; g++) {
        if (k->variant == SPR_BIOBIPED_BIOBIPED1 && g != 2) continue; // only the hip is a b-SEA there
        double r = k->paper[0][M_TJA + g] / k->paper[0][M_TMA + g];
        lo = fmin(lo, r);
        hi = fmax(hi, r);
      }
    }
    fx = new_finding(
        f, &nf, "II.B", "b-SEA: joint torque = the combined transmission ratio x gearbox torque",
        "The joint torques are given with respect to the joint, i.e. including the combined transmission ratio, "
        "while the torques acting on the motors are given with respect to the gearbox output, i.e. including "
        "only the motor gear ratio.");
    fitted(fx, "bsea_ratio 2.34 is the mean tau_e,J / tau_e,M of Table III's 1 x 87 row");
    fx->status = FINDING_UNDETERMINED;
    DET(fx,
        "Tables III-IV's b-SEA joints imply tau_e,J / tau_e,M = %.2f-%.2f (Table III 1 x 87: 2.21/2.43/2.39 ankle/knee/"
        "hip); one spring gives one ratio at every instant; sprung uses %.2f (--bsea-ratio)",
        lo, hi, base.bsea_ratio);
    snprintf(fx->reason, sizeof fx->reason,
             "the b-SEA's elastic transmission ratio: the paper never gives it, and its own "
             "peaks imply %.2f-%.2f, which no one fixed ratio gives",
             lo, hi);
  }
  // Table II's lever arms (joint torque / GRF of one leg)
  {
    double lev[3][3], pl[3][3], spread[3], pspread[3];
    for (int g = 0; g < 3; g++) {
      double lo = INFINITY, hi = 0, plo = INFINITY, phi = 0;
      for (int i = 0; i < 3; i++) {
        lev[i][g] = 1e3 * stiffres[i].peak_gearbox[2 - g] / stiffres[i].peak_grf_leg; // ankle, knee, hip
        pl[i][g] = 1e3 * kCases[i].paper[0][M_TMA + g] / kCases[i].paper[0][M_GRF];
        lo = fmin(lo, lev[i][g]);
        hi = fmax(hi, lev[i][g]);
        plo = fmin(plo, pl[i][g]);
        phi = fmax(phi, pl[i][g]);
      }
      spread[g] = hi / lo - 1;
      pspread[g] = phi / plo - 1;
    }
    static const char* kT2 =
        "SIMULATION RESULTS FOR PASSIVE REBOUND WITH THE STIFF ROBOT DROPPED FROM DIFFERENT HEIGHTS.";
    fx = new_finding(f, &nf, "Table II",
                     "stiff: joint torque / GRF is the same at every height (Table II's lever arms)", kT2);
    fitted(fx, "the ankle's lever set the toe length; the knee's and hip's constancy is predicted");
    fx->status = finding_status(spread[0] <= pspread[0] && spread[1] <= pspread[1] && spread[2] <= pspread[2]);
    DET(fx,
        "spread over 5-15 cm ankle/knee/hip: %.1f/%.1f/%.1f %% (Table II %.1f/%.1f/%.1f %%); criterion: no wider than "
        "the "
        "table's",
        100 * spread[0], 100 * spread[1], 100 * spread[2], 100 * pspread[0], 100 * pspread[1], 100 * pspread[2]);
    double ek = 0, eh = 0;
    for (int i = 0; i < 3; i++) {
      ek += (lev[i][1] / pl[i][1] - 1) / 3;
      eh += (lev[i][2] / pl[i][2] - 1) / 3;
    }
    fx = new_finding(f, &nf, "Table II", "stiff: Table II's knee and hip lever arms (about 19 and 5 mm)", kT2);
    fx->status = finding_status(fabs(ek) <= 0.15 && fabs(eh) <= 0.15);
    DET(fx,
        "5/10/15 cm: knee %.1f/%.1f/%.1f mm (paper %.1f/%.1f/%.1f), hip %.1f/%.1f/%.1f mm (paper %.1f/%.1f/%.1f): mean "
        "%+.0f %% and %+.0f %%; criterion: within 15 %%; the unpublished sole contact points move the hip's by "
        "-88..+88 %% "
        "(--sensitivity sole_points)",
        lev[0][1], lev[1][1], lev[2][1], pl[0][1], pl[1][1], pl[2][1], lev[0][2], lev[1][2], lev[2][2], pl[0][2],
        pl[1][2], pl[2][2], 100 * ek, 100 * eh);
  }
#undef ER
  finding_print_all(stdout, "seed 003's findings in sprung's model", f, nf);
  putchar('\n');
  compared_print(stdout, "seed 003: |sprung - paper| / paper over Tables II-IV, fitted and predicted apart", kFit3, cmp,
                 ncmp);
  sj_add(doc, "findings", finding_tree(f, nf));
  finding_counts_add(doc, f, nf);
  compared_add(doc, kFit3, cmp, ncmp);
  {
    // every fitted parameter, the data subset it was fitted on and where its verdicts are tested
    static const char* const kFits[][3] = {
        {"mass_scale, contact_share", "Table II: peak GRF and flight phase of the 0.05, 0.10 and 0.15 m rows",
         "Tables III and IV (every number); Table II's other columns"},
        {"toe length", "Table II: ankle tau_e,M / GRF of its three rows",
         "Table II's knee and hip levers; Tables III-IV"},
        {"bsea_ratio", "Table III: tau_e,J / tau_e,M of the 1 x 87 row (6 torques)",
         "Table III's 5, 10, 20 x 87 rows; Table IV's hip"},
        {"tendon hole radii", "III.C's 36 / 19 N m/rad and Table IV's 56 / 56 N m/rad (not among the metrics)",
         "every Table IV metric"},
        {"thigh and shank masses (study seed003 --masses, not used here)",
         "Table II: knee and hip tau_e,M / GRF of the 0.05 and 0.15 m rows",
         "Table II's 0.10 m row; Table III's hip torques"},
    };
    cJSON* fits = sj_add_arr(doc, "fits");
    for (size_t i = 0; i < sizeof kFits / sizeof kFits[0]; i++) {
      cJSON* o = sj_add_obj(fits, NULL);
      sj_add_str(o, "parameter", kFits[i][0]);
      sj_add_str(o, "data", kFits[i][1]);
      sj_add_str(o, "held_out", kFits[i][2]);
    }
  }
  if (cli_close_out(csv, csv_path) | study_write_json(js, js_path, doc)) rc = CLI_FAIL;
  cJSON_Delete(doc);

  // ---- Figs. 5-8
  const char* n5[3] = {"5 cm", "10 cm", "15 cm"};
  const char* n6[4] = {"1 x 87", "5 x 87", "10 x 87", "20 x 87"};
  const char* n7[3] = {"10 cm", "40 cm", "140 cm"};
  const char* n8[4] = {"BBp Set 1", "BBp Set 2", "b-SEA 87", "b-SEA 87/56/56"};
  DropRecord r8[4] = {recs[7], recs[8], recs[3], rec_bsea2};
  if (figure(dir, "fig5_stiff_heights.svg", "Fig. 5: stiff robot dropped from different heights (ankle)", recs, n5,
             3) ||
      figure(dir, "fig6_bsea_stiffness.svg", "Fig. 6: b-SEA robot, joint stiffness varied, 15 cm (ankle)", recs + 3, n6,
             4) ||
      figure(dir, "fig7_biobiped1_heights.svg", "Fig. 7: BioBiped1 dropped from 10, 40 and 140 cm (ankle)", fig7, n7,
             3) ||
      figure(dir, "fig8_biobiped1_sets.svg", "Fig. 8: BioBiped1 Set 1 and Set 2 against the b-SEA robot, 15 cm (ankle)",
             r8, n8, 4)) {
    cli_error("cannot write the figures into '%s'", dir);
    rc = CLI_FAIL;
  }
  for (int c = 0; c < NCASE; c++) drop_record_free(&recs[c]);
  for (int i = 0; i < 3; i++) drop_record_free(&fig7[i]);
  drop_record_free(&rec_bsea2);
  printf(
      "\nwrote %s/seed003_tables.csv, %s/seed003.json and %s/fig5..fig8 (SVG) in %.2f s\n"
      "%d runs: %d run now on %d thread%s, %d from the database %s\n",
      dir, dir, dir, cli_wall_seconds() - t0, sw.npoint, x.ran, jobs, jobs == 1 ? "" : "s", x.skipped, sw.database);
  sweep_db_close(db);
  sweep_free(&sw);
  free(plan);
  return rc;
}
