/* sprung — studies/study_seed003_masses.c: `sprung study seed003 --masses` identifies BioBiped1's
 * thigh and shank masses, which seed 003 does not publish, from Table II's knee and hip lever arms
 * and tests them on numbers the fit did not see.
 *
 * The stiff robot's knee and hip gearbox peaks over its peak GRF (the lever arms) are set less by
 * the foot geometry than by the inertia of the segments below each joint: at the GRF peak the
 * shank and foot decelerate with the body, and their inertial force acts on the knee and hip. So
 * the two masses are fitted (Nelder-Mead on their logarithms) to the knee and hip levers of
 * Table II's 0.05 and 0.15 m rows (4 numbers); the trunk takes up the difference so the total
 * mass, calibrated to the same table's GRF, does not move. Held out: Table II's 0.10 m row (its
 * knee and hip levers) and Table III's hip torques (gearbox and joint, 1, 5, 10 and 20 x 87 N
 * m/rad). Table III's 1 x 87 hip torques also set the b-SEA transmission ratio (bsea_ratio), so
 * they count as fitted; its 5, 10 and 20 x 87 rows are predicted. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "studies.h"
#include "finding.h"
#include "json_out.h"
#include "study_db.h"
#include "sprung/robots/robots.h"

// Table II (stiff): height, knee and hip tau_e,M (N m), GRF (N); Table III (b-SEA, 15 cm):
// stiffness scale, hip tau_e,M and tau_e,J (N m)
static const double kT2[3][4] = {{0.05, 3.67, 0.95, 188.32}, {0.10, 4.9, 1.38, 258.4}, {0.15, 5.91, 1.73, 316}};
static const int kFitRow[3] = {1, 0, 1}; // Table II rows in the fit: 0.05 and 0.15 m
static const double kT3[4][3] = {{1, 0.83, 1.98}, {5, 0.42, 1.38}, {10, 0.39, 1.31}, {20, 0.53, 1.46}};

typedef struct {
  sprBioBipedParams base;
  double total; // kg before mass_scale, held
  int evaluations;
  char err[512];
  int failed;
} Fit;

// the robot with thigh and shank masses (kg, before mass_scale); the trunk takes the difference
static int with_masses(const Fit* f, double thigh, double shank, sprBioBipedParams* p) {
  *p = f->base;
  p->m_thigh = thigh;
  p->m_shank = shank;
  p->m_trunk = f->total - 2 * (thigh + shank + p->m_foot);
  return p->m_trunk > 0.1 * f->total && thigh > 0 && shank > 0;
}

// Table II row i's knee and hip levers (mm) with p
static int levers(const sprBioBipedParams* p0, int i, double lev[2], char* err, size_t errsz) {
  sprBioBipedParams p = *p0;
  p.variant = SPR_BIOBIPED_STIFF;
  p.height = kT2[i][0];
  sprDropOptions o = spr_drop_options_default();
  sprDropResult r;
  if (spr_biobiped_drop(&p, &o, &r, err, errsz) != SPR_OK) return -1;
  lev[0] = 1e3 * r.peak_gearbox[1] / r.peak_grf_leg;
  lev[1] = 1e3 * r.peak_gearbox[0] / r.peak_grf_leg;
  return 0;
}

// the fit's cost: RMS relative error of the fitted rows' knee and hip levers
static double cost(Fit* f, const double x[2]) {
  sprBioBipedParams p;
  if (!with_masses(f, exp(x[0]), exp(x[1]), &p)) return 1e9;
  double s = 0;
  int n = 0;
  for (int i = 0; i < 3; i++) {
    if (!kFitRow[i]) continue;
    double lev[2];
    f->evaluations++;
    if (levers(&p, i, lev, f->err, sizeof f->err)) {
      f->failed = 1;
      return 1e9;
    }
    for (int g = 0; g < 2; g++) {
      double e = lev[g] / (1e3 * kT2[i][1 + g] / kT2[i][3]) - 1;
      s += e * e;
      n++;
    }
  }
  return sqrt(s / n);
}

// Nelder-Mead in 2-D (reflection, expansion, contraction, shrink), from x with steps dx
static void nelder_mead(Fit* f, double x[2], const double dx[2], int iters) {
  double v[3][2] = {{x[0], x[1]}, {x[0] + dx[0], x[1]}, {x[0], x[1] + dx[1]}}, c[3];
  for (int i = 0; i < 3; i++) c[i] = cost(f, v[i]);
  for (int it = 0; it < iters && !f->failed; it++) {
    int hi = 0, lo = 0;
    for (int i = 1; i < 3; i++) {
      if (c[i] > c[hi]) hi = i;
      if (c[i] < c[lo]) lo = i;
    }
    int mid = 3 - hi - lo;
    double m[2], r[2], e[2], k[2];
    for (int d = 0; d < 2; d++) m[d] = 0.5 * (v[lo][d] + v[mid][d]);
    for (int d = 0; d < 2; d++) r[d] = 2 * m[d] - v[hi][d];
    double cr = cost(f, r);
    if (cr < c[lo]) {
      for (int d = 0; d < 2; d++) e[d] = 3 * m[d] - 2 * v[hi][d];
      double ce = cost(f, e);
      memcpy(v[hi], ce < cr ? e : r, sizeof v[hi]);
      c[hi] = fmin(ce, cr);
    } else if (cr < c[mid]) {
      memcpy(v[hi], r, sizeof v[hi]);
      c[hi] = cr;
    } else {
      for (int d = 0; d < 2; d++) k[d] = 0.5 * (m[d] + v[hi][d]);
      double ck = cost(f, k);
      if (ck < c[hi]) {
        memcpy(v[hi], k, sizeof v[hi]);
        c[hi] = ck;
      } else {
        for (int i = 0; i < 3; i++)
          if (i != lo) {
            for (int d = 0; d < 2; d++) v[i][d] = 0.5 * (v[i][d] + v[lo][d]);
            c[i] = cost(f, v[i]);
          }
      }
    }
    if (fabs(c[hi] - c[lo]) < 1e-4 && fabs(v[hi][0] - v[lo][0]) < 1e-3 && fabs(v[hi][1] - v[lo][1]) < 1e-3) break;
  }
  int lo = 0;
  for (int i = 1; i < 3; i++)
    if (c[i] < c[lo]) lo = i;
  x[0] = v[lo][0];
  x[1] = v[lo][1];
}

// every checked number with the robot p: Table II's knee and hip levers of the three rows
// (mm), then Table III's hip tau_e,M and tau_e,J of its four rows (first bounce, N m)
static int evaluate(const sprBioBipedParams* p, Compared* c, int* nc, double* tab2, double* tab3, char* err,
                    size_t errsz) {
  *nc = 0;
  for (int i = 0; i < 3; i++) {
    double lev[2];
    if (levers(p, i, lev, err, errsz)) return -1;
    for (int g = 0; g < 2; g++) {
      tab2[2 * i + g] = lev[g];
      c[(*nc)++] = (Compared){"Table II levers", kFitRow[i] ? BASIS_FITTED : BASIS_PREDICTED,
                              1e3 * kT2[i][1 + g] / kT2[i][3], lev[g]};
    }
  }
  for (int i = 0; i < 4; i++) {
    sprBioBipedParams q = *p;
    q.variant = SPR_BIOBIPED_BSEA;
    q.height = 0.15;
    q.stiffness_scale = kT3[i][0];
    sprDropOptions o = spr_drop_options_default();
    sprDropResult r;
    if (spr_biobiped_drop(&q, &o, &r, err, errsz) != SPR_OK) return -1;
    double m = r.nbounce ? r.bounce[0].peak_gearbox[0] : NAN, j = r.nbounce ? r.bounce[0].peak_joint[0] : NAN;
    tab3[2 * i] = m;
    tab3[2 * i + 1] = j;
    // the 1 x 87 row set bsea_ratio: fitted
    FindingBasis b = kT3[i][0] == 1 ? BASIS_FITTED : BASIS_PREDICTED;
    c[(*nc)++] = (Compared){"Table III hip torques", b, kT3[i][1], m};
    c[(*nc)++] = (Compared){"Table III hip torques", b, kT3[i][2], j};
  }
  return 0;
}

static const char* const kFitData =
    "m_thigh and m_shank (the trunk takes the difference; the total mass fixed) fitted to Table II's knee and hip "
    "lever arms (tau_e,M / GRF) of the 0.05 and 0.15 m rows (4 numbers); held out: Table II's 0.10 m row (2 levers) "
    "and Table III's hip tau_e,M and tau_e,J (8 numbers; the 1 x 87 row's also set bsea_ratio, so counted as fitted)";

int study_seed003_masses(const sprBioBipedParams* base, const char* dir) {
  Fit f;
  memset(&f, 0, sizeof f);
  f.base = *base;
  f.total = base->m_trunk + 2 * (base->m_thigh + base->m_shank + base->m_foot);
  Compared c0[14], c1[14];
  double t2a[6], t3a[8], t2b[6], t3b[8];
  int n0 = 0, n1 = 0;
  printf("seed 003 --masses: BioBiped1's thigh and shank masses from Table II's knee and hip lever arms\n\n");
  printf("fit: %s\n\n", kFitData);
  fflush(stdout);
  if (evaluate(base, c0, &n0, t2a, t3a, f.err, sizeof f.err)) {
    cli_error("%s", f.err);
    return CLI_FAIL;
  }
  double x[2] = {log(base->m_thigh), log(base->m_shank)}, dx[2] = {0.5, 0.5};
  nelder_mead(&f, x, dx, 40);
  sprBioBipedParams p;
  if (f.failed || !with_masses(&f, exp(x[0]), exp(x[1]), &p) || evaluate(&p, c1, &n1, t2b, t3b, f.err, sizeof f.err)) {
    cli_error("%s", f.failed || !f.err[0] ? (f.err[0] ? f.err : "the fit left the admissible masses") : f.err);
    return CLI_FAIL;
  }
  const double ms = base->mass_scale;
  printf(
      "masses, kg (x mass scale %.4f): thigh %.3f -> %.3f, shank %.3f -> %.3f, trunk %.3f -> %.3f, foot %.3f "
      "(held)%s; %d drops in the fit\n\n",
      ms, ms * base->m_thigh, ms * p.m_thigh, ms * base->m_shank, ms * p.m_shank, ms * base->m_trunk, ms * p.m_trunk,
      ms * p.m_foot,
      p.m_trunk <= 0.1001 * f.total ? " (the trunk at its bound, 10 % of the total: the levers ask for more)" : "",
      f.evaluations);
  printf("  %-26s %8s %9s %9s %7s\n", "number", "paper", "before", "fitted", "basis");
  static const char* const kJ[2] = {"knee", "hip"};
  for (int i = 0; i < 3; i++)
    for (int g = 0; g < 2; g++) {
      char lab[64];
      snprintf(lab, sizeof lab, "II %.2f m %s lever mm", kT2[i][0], kJ[g]);
      printf("  %-26s %8.2f %9.2f %9.2f %7s\n", lab, c1[2 * i + g].paper, t2a[2 * i + g], t2b[2 * i + g],
             finding_basis(c1[2 * i + g].basis));
    }
  for (int i = 0; i < 4; i++)
    for (int k = 0; k < 2; k++) {
      char lab[64];
      snprintf(lab, sizeof lab, "III %g x 87 hip %s N m", kT3[i][0], k ? "tau_e,J" : "tau_e,M");
      printf("  %-26s %8.2f %9.2f %9.2f %7s\n", lab, kT3[i][1 + k], t3a[2 * i + k], t3b[2 * i + k],
             finding_basis(c1[6 + 2 * i + k].basis));
    }
  putchar('\n');
  compared_print(stdout, "before the fit (the default masses)", "none: the project's default segment masses", c0, n0);
  compared_print(stdout, "after the fit: fitted and held-out (predicted) numbers apart", kFitData, c1, n1);

  // findings: the fitted rows' levers agree by construction; the held-out ones are the test
  Finding fx[2];
  memset(fx, 0, sizeof fx);
  static const char* kQ2 =
      "SIMULATION RESULTS FOR PASSIVE REBOUND WITH THE STIFF ROBOT DROPPED FROM DIFFERENT HEIGHTS.";
  static const char* kQ3 =
      "Simulation results for passive rebound with the B-SEA robot with varied joint stiffnesses dropped from "
      "$15\\,\\mathrm{cm}$.";
  double e2 = 0, e3 = 0;
  for (int g = 0; g < 2; g++) e2 = fmax(e2, fabs(t2b[2 + g] / c1[2 + g].paper - 1));
  for (int k = 2; k < 8; k++) e3 = fmax(e3, fabs(t3b[k] / c1[6 + k].paper - 1));
  double ef = 0;
  for (int i = 0; i < n1; i++)
    if (c1[i].basis == BASIS_FITTED && !strcmp(c1[i].table, "Table II levers"))
      ef = fmax(ef, fabs(c1[i].sprung / c1[i].paper - 1));
  fx[0] = (Finding){.text = "stiff: Table II's knee and hip lever arms (the 0.10 m row, held out of the mass fit)",
                    .quote = kQ2,
                    .section = "Table II",
                    .basis = BASIS_PREDICTED,
                    .status = finding_status(e2 <= 0.15)};
  snprintf(fx[0].detail, sizeof fx[0].detail,
           "0.10 m: knee %.1f mm (paper %.1f), hip %.1f mm (paper %.1f), worst %.0f %%; the fitted rows (0.05, 0.15 "
           "m) within %.0f %% (by construction); criterion: within 15 %%",
           t2b[2], c1[2].paper, t2b[3], c1[3].paper, 100 * e2, 100 * ef);
  fx[1] = (Finding){.text = "b-SEA: Table III's hip gearbox and joint torques at 5, 10, 20 x 87 (held out)",
                    .quote = kQ3,
                    .section = "Table III",
                    .basis = BASIS_PREDICTED,
                    .status = finding_status(e3 <= 0.15)};
  snprintf(fx[1].detail, sizeof fx[1].detail,
           "hip tau_e,M / tau_e,J: 5 x %.2f / %.2f (paper 0.42 / 1.38), 10 x %.2f / %.2f (0.39 / 1.31), 20 x %.2f / "
           "%.2f (0.53 / 1.46) N m; worst %.0f %%; criterion: within 15 %%",
           t3b[2], t3b[3], t3b[4], t3b[5], t3b[6], t3b[7], 100 * e3);
  finding_print_all(stdout, "seed 003's findings on the fitted masses", fx, 2);

  char path[1024];
  FILE* jf = cli_open_out(path, sizeof path, dir, "seed003_masses.json");
  if (!jf) return CLI_FAIL;
  cJSON* doc = cJSON_CreateObject();
  sj_add_str(doc, "study", "seed003 --masses");
  cJSON* fit = sj_add_obj(doc, "fit");
  sj_add_str(fit, "parameters", "m_thigh, m_shank (kg before mass_scale; m_trunk takes the difference)");
  sj_add_str(fit, "data", "Table II rows 0.05 m and 0.15 m: knee and hip tau_e,M / GRF");
  sj_add_str(fit, "held_out", "Table II row 0.10 m (knee and hip levers); Table III hip tau_e,M and tau_e,J");
  sj_add_int(fit, "drops", f.evaluations);
  sj_add_bool(fit, "at_bound", p.m_trunk <= 0.1001 * f.total);
  cJSON* mo = sj_add_obj(doc, "masses_kg");
  sj_add_num_digits(mo, "thigh", ms * p.m_thigh, 5);
  sj_add_num_digits(mo, "shank", ms * p.m_shank, 5);
  sj_add_num_digits(mo, "trunk", ms * p.m_trunk, 5);
  sj_add_num_digits(mo, "foot", ms * p.m_foot, 5);
  cJSON* m0 = sj_add_obj(doc, "masses_default_kg");
  sj_add_num_digits(m0, "thigh", ms * base->m_thigh, 5);
  sj_add_num_digits(m0, "shank", ms * base->m_shank, 5);
  sj_add_num_digits(m0, "trunk", ms * base->m_trunk, 5);
  cJSON* nums = sj_add_arr(doc, "numbers");
  for (int i = 0; i < n1; i++) {
    cJSON* o = sj_add_obj(nums, NULL);
    sj_add_str(o, "table", c1[i].table);
    sj_add_str(o, "basis", finding_basis(c1[i].basis));
    sj_add_num_digits(o, "paper", c1[i].paper, 6);
    sj_add_num_digits(o, "default", c0[i].sprung, 6);
    sj_add_num_digits(o, "fitted", c1[i].sprung, 6);
  }
  sj_add(doc, "findings", finding_tree(fx, 2));
  finding_counts_add(doc, fx, 2);
  compared_add(doc, kFitData, c1, n1);
  int rc = study_write_json(jf, path, doc) ? CLI_FAIL : CLI_OK;
  cJSON_Delete(doc);
  printf("\nwrote %s\n", path);
  return rc;
}
