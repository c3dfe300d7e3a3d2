/* labels: unit;regression -- sprung tests, test_regression_drop.c: every drop-test metric for
 * each BioBiped variant at 5, 10, 15, 25 and 40 cm (and 1.0 and 1.4 m for BioBiped1) against the
 * golden file tests/golden/drop_metrics.csv, and the stored calibration's residual against seed
 * 003's Table II. A change that moves a metric beyond its tolerance fails.
 *
 * Round-off: the later bounces of BioBiped1 are chaotic. Scaling the drop height (an initial
 * condition) by 1 + 1e-15 .. 1e-12 moved 44 of the 810 metrics beyond the tolerances below, all of
 * BioBiped1 set 1 from 15 cm up (measured: bounce 3's energy restitution at 25 cm by 115 points,
 * the resting height at 1.4 m by 1.4 mm, bounce 3's peak GRF at 1.4 m by 0.8 %); the other cases
 * moved by at most 0.23 of a tolerance (BioBiped1 set 2), the stiff and b-SEA robots' by at most
 * 0.01. So each golden row carries its tolerance: the larger of its kind's (below) and the spread
 * (largest minus smallest) the regeneration measures over twenty runs with the height scaled by
 * 1 + e, e from -4.75e-12 to 4.75e-12 in steps of 5e-13. A case with a metric whose spread exceeds
 * its kind's tolerance is round-off-sensitive (five cases, 60 rows, in the file as regenerated):
 * its metrics are compared as the median over five runs, e = -2e-12, -1e-12, 0, 1e-12, 2e-12; the
 * other cases' as the unperturbed run's. Checked: shifting every run's e by 3.3e-13, -7.7e-13 or
 * 1e-15 (a stand-in for a change of round-off) passes; the former single-run pins failed at 1e-15.
 * The seed's findings are validation tests (test_biobiped.c); bit-identity is test_determinism.c's.
 *
 * Kind tolerances (they absorb compiler and CPU differences and detection events that move by one
 * time step): bounce counts exactly; times 0.3 ms; heights 20 um; energy restitution and duty
 * factor 0.1 percentage points; torques and forces 0.1 % + 1e-6.
 *
 * Regenerate after an intended change with `cmake --build build --target regen-golden` (it runs
 * this executable with --regen FILE) or scripts/regen-golden (which also shows the diff). */
#include <stdlib.h>

#include "fixtures.h"
#include "sprung/robots/robots.h"

typedef struct {
  sprBioBipedVariant v;
  double h;
  int set;
} Case;

static const Case kCases[] = {
    {SPR_BIOBIPED_STIFF, 0.05, 1},     {SPR_BIOBIPED_STIFF, 0.10, 1},     {SPR_BIOBIPED_STIFF, 0.15, 1},
    {SPR_BIOBIPED_STIFF, 0.25, 1},     {SPR_BIOBIPED_STIFF, 0.40, 1},     {SPR_BIOBIPED_BSEA, 0.05, 1},
    {SPR_BIOBIPED_BSEA, 0.10, 1},      {SPR_BIOBIPED_BSEA, 0.15, 1},      {SPR_BIOBIPED_BSEA, 0.25, 1},
    {SPR_BIOBIPED_BSEA, 0.40, 1},      {SPR_BIOBIPED_BIOBIPED1, 0.05, 1}, {SPR_BIOBIPED_BIOBIPED1, 0.10, 1},
    {SPR_BIOBIPED_BIOBIPED1, 0.15, 1}, {SPR_BIOBIPED_BIOBIPED1, 0.25, 1}, {SPR_BIOBIPED_BIOBIPED1, 0.40, 1},
    {SPR_BIOBIPED_BIOBIPED1, 1.00, 1}, {SPR_BIOBIPED_BIOBIPED1, 1.40, 1}, {SPR_BIOBIPED_BIOBIPED1, 0.15, 2},
};
enum { NCASE = sizeof kCases / sizeof kCases[0] };

// metric kinds decide the tolerance
enum { K_COUNT, K_TIME, K_HEIGHT, K_PCT, K_FORCE };

typedef struct {
  char key[200];
  double value;
  int kind;
  int c; // the case
} Row;

static int add(Row* rows, int n, int c, const char* key, double v, int kind) {
  snprintf(rows[n].key, sizeof rows[n].key, "%s", key);
  rows[n].value = v;
  rows[n].kind = kind;
  rows[n].c = c;
  return n + 1;
}

// the metrics of case c, its drop height scaled by 1 + eps, appended to rows[n..]: the new count
static int collect_case(int c, double eps, Row* rows, int n) {
  sprBioBipedParams p = spr_biobiped_default(kCases[c].v);
  p.height = kCases[c].h * (1 + eps);
  p.tendon_set = kCases[c].set;
  sprDropResult r;
  char err[SPR_ERROR_SIZE], base[64], key[200];
  if (spr_biobiped_drop(&p, NULL, &r, err, sizeof err) != SPR_OK) fail_msg("%s", err);
  snprintf(base, sizeof base, "%s_set%d_h%.2f", spr_biobiped_variant_name(kCases[c].v), kCases[c].set, kCases[c].h);
#define ADD(name, v, kind) \
  do { \
    snprintf(key, sizeof key, "%s:%s", base, name); \
    n = add(rows, n, c, key, v, kind); \
  } while (0)
  static const char* const g[3] = {"hip", "knee", "ankle"};
  ADD("bounces", r.nbounce, K_COUNT);
  ADD("peak_grf", r.peak_grf, K_FORCE);
  for (int k = 0; k < 3; k++) {
    char nm[96];
    snprintf(nm, sizeof nm, "peak_gearbox_%s", g[k]);
    ADD(nm, r.peak_gearbox[k], K_FORCE);
    snprintf(nm, sizeof nm, "peak_joint_%s", g[k]);
    ADD(nm, r.peak_joint[k], K_FORCE);
  }
  ADD("z_rest", r.z_rest, K_HEIGHT);
  for (int b = 0; b < r.nbounce && b < 4; b++) {
    const sprDropBounce* x = &r.bounce[b];
    char nm[96];
#define ADDB(name, v, kind) \
  do { \
    snprintf(nm, sizeof nm, "b%d_%s", b + 1, name); \
    ADD(nm, v, kind); \
  } while (0)
    ADDB("energy_restitution_pct", 100 * x->energy_restitution, K_PCT);
    ADDB("hopping_height", x->hopping_height, K_HEIGHT);
    ADDB("ground_clearance", x->ground_clearance, K_HEIGHT);
    ADDB("duty_factor_pct", 100 * x->duty_factor, K_PCT);
    ADDB("flight_time", x->flight_time, K_TIME);
    ADDB("peak_grf", x->peak_grf, K_FORCE);
    for (int k = 0; k < 3; k++) {
      char tq[32];
      snprintf(tq, sizeof tq, "tauM_%s", g[k]);
      ADDB(tq, x->peak_gearbox[k], K_FORCE);
      snprintf(tq, sizeof tq, "tauJ_%s", g[k]);
      ADDB(tq, x->peak_joint[k], K_FORCE);
    }
#undef ADDB
  }
#undef ADD
  return n;
}

// the metrics of every case, the drop heights scaled by 1 + eps
static int collect(Row* rows, double eps) {
  int n = 0;
  for (int c = 0; c < NCASE; c++) n = collect_case(c, eps, rows, n);
  return n;
}

// the kind's tolerance for a golden value b
static double kind_tol(double b, int kind) {
  switch (kind) {
    case K_COUNT: return 0;
    case K_TIME: return 3e-4;
    case K_HEIGHT: return 2e-5;
    case K_PCT: return 0.1;
    default: return 1e-3 * fabs(b) + 1e-6;
  }
}

// the drop height's relative perturbations: the test's five (their median is compared) and the
// regeneration's twenty (their spread sets the tolerances)
static const double kPerturb[] = {-2e-12, -1e-12, 0, 1e-12, 2e-12};
enum { NPERT = sizeof kPerturb / sizeof kPerturb[0], NSPREAD = 20, MAXROW = 4096 };
static double spread_eps(int i) { return (i - 0.5 * (NSPREAD - 1)) * 5e-13; }

static int cmp_double(const void* a, const void* b) {
  double x = *(const double*)a, y = *(const double*)b;
  return x < y ? -1 : x > y;
}

// runs[r] are nrun collections (the same keys in the same order, checked): out gets each metric's
// median and its spread (largest minus smallest). Returns the row count, -1 (with a message) if
// the runs do not agree on the metrics or a metric is NaN in some runs only.
static int combine(Row* const* runs, const int* n, int nrun, Row* out, double* spread, char* msg, size_t msgsz) {
  double v[NSPREAD > NPERT ? NSPREAD : NPERT];
  for (int r = 1; r < nrun; r++)
    for (int i = 0; i < n[0] || i < n[r]; i++)
      if (i >= n[0] || i >= n[r] || strcmp(runs[r][i].key, runs[0][i].key)) {
        snprintf(msg, msgsz,
                 "the perturbed runs give different metrics (%s in one, %s in another): a bounce count "
                 "that round-off changes",
                 i < n[0] ? runs[0][i].key : "none", i < n[r] ? runs[r][i].key : "none");
        return -1;
      }
  for (int i = 0; i < n[0]; i++) {
    int nan = 0;
    for (int r = 0; r < nrun; r++) nan += isnan(v[r] = runs[r][i].value);
    if (nan && nan != nrun) {
      snprintf(msg, msgsz, "%s is NaN in %d of %d perturbed runs", runs[0][i].key, nan, nrun);
      return -1;
    }
    qsort(v, (size_t)nrun, sizeof v[0], cmp_double);
    out[i] = runs[0][i];
    out[i].value = nan ? NAN : (nrun % 2 ? v[nrun / 2] : 0.5 * (v[nrun / 2 - 1] + v[nrun / 2]));
    if (spread) spread[i] = nan ? 0 : v[nrun - 1] - v[0];
  }
  return n[0];
}

// the rows of case c in all[0..n), copied to out: their count
static int case_rows(const Row* all, int n, int c, Row* out) {
  int k = 0;
  for (int i = 0; i < n; i++)
    if (all[i].c == c) out[k++] = all[i];
  return k;
}

enum { MAXCASEROW = 256 };

// The metrics as compared, from base (the unperturbed run's nbase rows): a round-off-sensitive
// case's (sensitive[c]) each the median over the NPERT perturbed runs, the others' the
// unperturbed run's. Returns the row count, -1 with a message (see combine).
static int collect_compared(const Row* base, int nbase, const int* sensitive, Row* out, char* msg, size_t msgsz) {
  Row* runs[NPERT];
  int nr[NPERT], n = 0;
  for (int r = 0; r < NPERT; r++) runs[r] = calloc(MAXCASEROW, sizeof(Row));
  for (int c = 0; c < NCASE && n >= 0; c++) {
    if (!sensitive[c]) {
      n += case_rows(base, nbase, c, out + n);
      continue;
    }
    for (int r = 0; r < NPERT; r++)
      nr[r] = kPerturb[r] == 0 ? case_rows(base, nbase, c, runs[r]) : collect_case(c, kPerturb[r], runs[r], 0);
    int k = combine(runs, nr, NPERT, out + n, NULL, msg, msgsz);
    n = k < 0 ? -1 : n + k;
  }
  for (int r = 0; r < NPERT; r++) free(runs[r]);
  return n;
}

// The stored calibration's residual against Table II's peak GRF (one leg: 188.32, 258.4,
// 316.0 N at 5, 10, 15 cm) and flight phase (0.085 s): the RMS relative error over the six
// targets is sprung's own value (docs/guide/robots.md quotes it), pinned to 0.1 percentage point.
// The stiff robot's drops are not sensitive to round-off (a 1e-12 relative change of the height
// moves this by less than 1e-9).
#define PIN_CALIBRATION_RMS 0.086617 // measured (Release build, x86-64), one pitch sense, four-corner soles
static void test_calibration_residual(void** state) {
  (void)state;
  const double H[3] = {0.05, 0.10, 0.15}, grf[3] = {188.32, 258.4, 316.0};
  double sum = 0;
  for (int i = 0; i < 3; i++) {
    sprBioBipedParams p = spr_biobiped_default(SPR_BIOBIPED_STIFF);
    p.height = H[i];
    sprDropResult r;
    char err[SPR_ERROR_SIZE];
    if (spr_biobiped_drop(&p, NULL, &r, err, sizeof err) != SPR_OK) fail_msg("%s", err);
    double eg = (r.peak_grf_leg - grf[i]) / grf[i], ef = (r.bounce[0].flight_time - 0.085) / 0.085;
    sum += eg * eg + ef * ef;
  }
  double rms = sqrt(sum / 6);
  print_message("calibration residual: RMS %.4f %% over the six Table II targets (pinned %.4f %%)\n", 100 * rms,
                100 * PIN_CALIBRATION_RMS);
  assert_near(rms, PIN_CALIBRATION_RMS, 1e-3);
}

// --regen FILE: write the compared values and their tolerances to FILE instead of comparing (the
// regen-golden target). The spread of every metric over NSPREAD perturbed runs sets its
// tolerance and marks its case round-off-sensitive where it exceeds the kind's tolerance.
static int regen(const char* path) {
  char msg[512] = "";
  Row* base = calloc(MAXROW, sizeof(Row));
  Row* sp = calloc(MAXROW, sizeof(Row));
  Row* out = calloc(MAXROW, sizeof(Row));
  double* spread = calloc(MAXROW, sizeof(double));
  Row* runs[NSPREAD];
  int n[NSPREAD], sensitive[NCASE] = {0};
  int nbase = collect(base, 0);
  for (int r = 0; r < NSPREAD; r++) {
    runs[r] = calloc(MAXROW, sizeof(Row));
    n[r] = collect(runs[r], spread_eps(r));
  }
  int nsp = combine(runs, n, NSPREAD, sp, spread, msg, sizeof msg), nout = -1;
  for (int r = 0; r < NSPREAD; r++) free(runs[r]);
  if (nsp >= 0) {
    for (int i = 0; i < nsp; i++)
      if (spread[i] > kind_tol(sp[i].value, sp[i].kind)) sensitive[sp[i].c] = 1;
    nout = collect_compared(base, nbase, sensitive, out, msg, sizeof msg);
    if (nout >= 0 && (nout != nsp || nout != nbase)) {
      snprintf(msg, sizeof msg, "%d metrics unperturbed, %d compared, %d in the spread's runs", nbase, nout, nsp);
      nout = -1;
    }
    for (int i = 0; i < nout; i++)
      if (strcmp(out[i].key, sp[i].key)) {
        snprintf(msg, sizeof msg, "the runs disagree on metric %d (%s, %s)", i, out[i].key, sp[i].key);
        nout = -1;
      }
  }
  int bad = nout < 0;
  if (bad) fprintf(stderr, "test_regression_drop: %s\n", msg);
  FILE* f = bad ? NULL : fopen(path, "w");
  if (!bad && !f) {
    fprintf(stderr, "test_regression_drop: cannot write %s\n", path);
    bad = 1;
  }
  if (f) {
    int widened = 0, nsens = 0;
    for (int c = 0; c < NCASE; c++) nsens += sensitive[c];
    fprintf(
        f,
        "# sprung drop-test golden metrics (SI; percentages as %%) and their tolerances: the larger of the kind's\n"
        "# and the spread over %d runs with the drop height scaled by 1 + (-4.75 .. 4.75) x 1e-12. A case with a\n"
        "# wider tolerance is round-off-sensitive: its values are medians over %d runs with 1 + (-2, -1, 0, 1, 2) x\n"
        "# 1e-12; the others' are the unperturbed run's (tests/test_regression_drop.c).\n"
        "# Regenerate: cmake --build build --target regen-golden\n",
        NSPREAD, NPERT);
    fprintf(f, "key,value,tol\n");
    for (int i = 0; i < nout; i++) {
      double t = kind_tol(out[i].value, out[i].kind);
      if (spread[i] > t) {
        t = spread[i];
        widened++;
      }
      fprintf(f, "%s,%.9g,%.6g\n", out[i].key, out[i].value, t);
    }
    bad |= fclose(f) != 0;
    if (bad)
      fprintf(stderr, "test_regression_drop: error writing %s\n", path);
    else
      printf(
          "wrote %d golden values to %s: %d with a tolerance set by the round-off spread, in %d round-off-sensitive "
          "cases\n",
          nout, path, widened, nsens);
  }
  free(base);
  free(sp);
  free(out);
  free(spread);
  return bad;
}

typedef struct {
  char key[256]; // a line's length
  double value, tol;
} Golden;

static void test_drop_metrics_golden(void** state) {
  (void)state;
  char path[512], line[256], msg[512] = "";
  snprintf(path, sizeof path, "%s/tests/golden/drop_metrics.csv", SPRUNG_SOURCE_DIR);
  FILE* f = fopen(path, "r");
  if (!f) fail_msg("cannot read %s (the regen-golden target writes it)", path);
  Golden* g = calloc(MAXROW, sizeof(Golden));
  int ng = 0;
  while (fgets(line, sizeof line, f) && ng < MAXROW) {
    if (line[0] == '#' || !strncmp(line, "key,", 4)) continue;
    char* c2 = strrchr(line, ',');
    if (!c2) continue;
    *c2 = 0;
    char* c1 = strrchr(line, ',');
    if (!c1) fail_msg("%s: a row without a tolerance (key,value,tol): regenerate it", path);
    *c1 = 0;
    snprintf(g[ng].key, sizeof g[ng].key, "%s", line);
    g[ng].value = strtod(c1 + 1, NULL);
    g[ng].tol = strtod(c2 + 1, NULL);
    ng++;
  }
  fclose(f);
  // the unperturbed run; a case is compared as medians where the golden file widened a tolerance
  Row* base = calloc(MAXROW, sizeof(Row));
  Row* rows = calloc(MAXROW, sizeof(Row));
  int nbase = collect(base, 0), sensitive[NCASE] = {0}, nsens = 0;
  int* gi = calloc(MAXROW, sizeof(int)); // base row -> golden row, -1 if none
  for (int i = 0; i < nbase; i++) {
    gi[i] = -1;
    for (int k = 0; k < ng && gi[i] < 0; k++)
      if (!strcmp(g[k].key, base[i].key)) gi[i] = k;
    if (gi[i] >= 0 && g[gi[i]].tol > kind_tol(g[gi[i]].value, base[i].kind) * (1 + 1e-5)) sensitive[base[i].c] = 1;
  }
  for (int c = 0; c < NCASE; c++) nsens += sensitive[c];
  int n = collect_compared(base, nbase, sensitive, rows, msg, sizeof msg);
  if (n < 0) fail_msg("%s", msg);
  int matched = 0, bad = 0, spread = 0;
  for (int i = 0; i < n; i++) {
    if (gi[i] < 0 || strcmp(g[gi[i]].key, rows[i].key)) {
      print_error("%s is not in the golden file\n", rows[i].key);
      bad++;
      continue;
    }
    matched++;
    const Golden* x = &g[gi[i]];
    // the tolerance is never below the kind's (a hand-edited file cannot tighten it to nothing
    // nor loosen a count)
    double kt = kind_tol(x->value, rows[i].kind), tol = rows[i].kind == K_COUNT ? 0 : fmax(x->tol, kt);
    spread += tol > kt * (1 + 1e-5); // (the file rounds to 6 digits)
    double a = rows[i].value;
    int ok = (isnan(a) || isnan(x->value)) ? (isnan(a) && isnan(x->value)) : fabs(a - x->value) <= tol;
    if (!ok) {
      print_error("%s: now %.9g, golden %.9g +- %.3g\n", x->key, a, x->value, tol);
      bad++;
    }
  }
  print_message(
      "%d metrics against the golden file; %d round-off-sensitive cases compared as medians of %d perturbed "
      "runs, %d metrics with a tolerance set by the round-off spread\n",
      matched, nsens, NPERT, spread);
  if (matched != ng) print_error("%d metrics in the golden file, %d produced and matched\n", ng, matched);
  free(g);
  free(base);
  free(rows);
  free(gi);
  if (bad || matched != ng)
    fail_msg(
        "%d golden metric(s) moved beyond tolerance or missing (see above; the regen-golden target after an intended "
        "change)",
        bad + (matched != ng));
}

int main(int argc, char** argv) {
  if (argc == 3 && !strcmp(argv[1], "--regen")) return regen(argv[2]);
  if (argc != 1) {
    fprintf(stderr, "usage: %s [--regen FILE]\n", argv[0]);
    return 2;
  }
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_drop_metrics_golden),
                                     cmocka_unit_test(test_calibration_residual)};
  return cmocka_run_group_tests_name("regression_drop", tests, NULL, NULL);
}
