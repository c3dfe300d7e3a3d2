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
 * 0.01. So each metric is compared as the
 * median over five runs with the height scaled by 1 + e, e = -2e-12, -1e-12, 0, 1e-12, 2e-12, and
 * each golden row carries its tolerance: the larger of its kind's (below) and the spread
 * (largest minus smallest) the regeneration measured over twenty such runs, e from -4.75e-12 to
 * 4.75e-12 in steps of 5e-13. A finding that round-off could flip is not pinned here: the seed's
 * findings are validation tests (test_biobiped.c); bit-identity is test_determinism.c's.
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
    {SPR_BIOBIPED_STIFF, 0.05, 1}, {SPR_BIOBIPED_STIFF, 0.10, 1}, {SPR_BIOBIPED_STIFF, 0.15, 1},
    {SPR_BIOBIPED_STIFF, 0.25, 1}, {SPR_BIOBIPED_STIFF, 0.40, 1}, {SPR_BIOBIPED_BSEA, 0.05, 1},
    {SPR_BIOBIPED_BSEA, 0.10, 1},  {SPR_BIOBIPED_BSEA, 0.15, 1},  {SPR_BIOBIPED_BSEA, 0.25, 1},
    {SPR_BIOBIPED_BSEA, 0.40, 1},  {SPR_BIOBIPED_BIOBIPED1, 0.05, 1}, {SPR_BIOBIPED_BIOBIPED1, 0.10, 1},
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
} Row;

static int add(Row* rows, int n, const char* key, double v, int kind) {
  snprintf(rows[n].key, sizeof rows[n].key, "%s", key);
  rows[n].value = v;
  rows[n].kind = kind;
  return n + 1;
}

// the metrics of every case, the drop heights scaled by 1 + eps
static int collect(Row* rows, double eps) {
  int n = 0;
  for (int c = 0; c < NCASE; c++) {
    sprBioBipedParams p = spr_biobiped_default(kCases[c].v);
    p.height = kCases[c].h * (1 + eps);
    p.tendon_set = kCases[c].set;
    sprDropResult r;
    char err[512], base[64], key[200];
    if (spr_biobiped_drop(&p, NULL, &r, err, sizeof err) != SPR_OK) fail_msg("%s", err);
    snprintf(base, sizeof base, "%s_set%d_h%.2f", spr_biobiped_variant_name(kCases[c].v), kCases[c].set, kCases[c].h);
#define ADD(name, v, kind) \
  do { \
    snprintf(key, sizeof key, "%s:%s", base, name); \
    n = add(rows, n, key, v, kind); \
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
  }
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
        snprintf(msg, msgsz, "the perturbed runs give different metrics (%s in one, %s in another): a bounce count "
                 "that round-off changes", i < n[0] ? runs[0][i].key : "none", i < n[r] ? runs[r][i].key : "none");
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

// the metrics as compared: each one's median over the NPERT perturbed runs
static int collect_median(Row* out, char* msg, size_t msgsz) {
  Row* runs[NPERT];
  int n[NPERT];
  for (int r = 0; r < NPERT; r++) {
    runs[r] = calloc(MAXROW, sizeof(Row));
    n[r] = collect(runs[r], kPerturb[r]);
  }
  int nrow = combine(runs, n, NPERT, out, NULL, msg, msgsz);
  for (int r = 0; r < NPERT; r++) free(runs[r]);
  return nrow;
}

// The stored calibration's residual against Table II's peak GRF (one leg: 188.32, 258.4,
// 316.0 N at 5, 10, 15 cm) and flight phase (0.085 s): the RMS relative error over the six
// targets is sprung's own value (robots/README.md quotes it), pinned to 0.1 percentage point.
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
    char err[512];
    if (spr_biobiped_drop(&p, NULL, &r, err, sizeof err) != SPR_OK) fail_msg("%s", err);
    double eg = (r.peak_grf_leg - grf[i]) / grf[i], ef = (r.bounce[0].flight_time - 0.085) / 0.085;
    sum += eg * eg + ef * ef;
  }
  double rms = sqrt(sum / 6);
  print_message("calibration residual: RMS %.4f %% over the six Table II targets (pinned %.4f %%)\n", 100 * rms,
                100 * PIN_CALIBRATION_RMS);
  assert_near(rms, PIN_CALIBRATION_RMS, 1e-3);
}

// --regen FILE: write the medians and tolerances to FILE instead of comparing (the regen-golden
// target)
static int regen(const char* path) {
  char msg[512];
  Row* med = calloc(MAXROW, sizeof(Row));
  Row* sp = calloc(MAXROW, sizeof(Row));
  Row* runs[NSPREAD];
  int n[NSPREAD];
  double* spread = calloc(MAXROW, sizeof(double));
  int nrow = collect_median(med, msg, sizeof msg), nsp = -1;
  if (nrow >= 0) {
    for (int r = 0; r < NSPREAD; r++) {
      runs[r] = calloc(MAXROW, sizeof(Row));
      n[r] = collect(runs[r], spread_eps(r));
    }
    nsp = combine(runs, n, NSPREAD, sp, spread, msg, sizeof msg);
    for (int r = 0; r < NSPREAD; r++) free(runs[r]);
    if (nsp >= 0 && nsp != nrow) {
      snprintf(msg, sizeof msg, "%d metrics in the test's runs, %d in the spread's", nrow, nsp);
      nsp = -1;
    }
  }
  int bad = nrow < 0 || nsp < 0;
  if (bad) fprintf(stderr, "test_regression_drop: %s\n", msg);
  FILE* f = bad ? NULL : fopen(path, "w");
  if (!bad && !f) {
    fprintf(stderr, "test_regression_drop: cannot write %s\n", path);
    bad = 1;
  }
  if (f) {
    int widened = 0;
    fprintf(f, "# sprung drop-test golden metrics (SI; percentages as %%): each the median over %d runs with the drop\n"
               "# height scaled by 1 + (-2, -1, 0, 1, 2) x 1e-12, and its tolerance: the larger of its kind's and the\n"
               "# spread over %d runs with 1 + (-4.75 .. 4.75) x 1e-12 (tests/test_regression_drop.c).\n"
               "# Regenerate: cmake --build build --target regen-golden\n",
            NPERT, NSPREAD);
    fprintf(f, "key,value,tol\n");
    for (int i = 0; i < nrow; i++) {
      if (strcmp(med[i].key, sp[i].key)) {
        fprintf(stderr, "test_regression_drop: the runs disagree on metric %d (%s, %s)\n", i, med[i].key, sp[i].key);
        bad = 1;
        break;
      }
      double t = kind_tol(med[i].value, med[i].kind);
      if (spread[i] > t) {
        t = spread[i];
        widened++;
      }
      fprintf(f, "%s,%.9g,%.6g\n", med[i].key, med[i].value, t);
    }
    bad |= fclose(f) != 0;
    if (bad) fprintf(stderr, "test_regression_drop: error writing %s\n", path);
    else printf("wrote %d golden values to %s (%d with a tolerance set by the round-off spread)\n", nrow, path, widened);
  }
  free(med);
  free(sp);
  free(spread);
  return bad;
}

static void test_drop_metrics_golden(void** state) {
  (void)state;
  Row* rows = calloc(MAXROW, sizeof(Row));
  char msg[512];
  int n = collect_median(rows, msg, sizeof msg);
  if (n < 0) fail_msg("%s", msg);
  char path[512];
  snprintf(path, sizeof path, "%s/tests/golden/drop_metrics.csv", SPRUNG_SOURCE_DIR);
  FILE* f = fopen(path, "r");
  if (!f) fail_msg("cannot read %s (the regen-golden target writes it)", path);
  char line[256];
  int matched = 0, bad = 0, spread = 0;
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '#' || !strncmp(line, "key,", 4)) continue;
    char* c2 = strrchr(line, ',');
    if (!c2) continue;
    *c2 = 0;
    char* c1 = strrchr(line, ',');
    if (!c1) fail_msg("%s: a row without a tolerance (key,value,tol): regenerate it", path);
    *c1 = 0;
    double gv = strtod(c1 + 1, NULL), tol = strtod(c2 + 1, NULL);
    int i = 0;
    for (; i < n; i++)
      if (!strcmp(rows[i].key, line)) break;
    if (i == n) {
      print_error("golden key %s is no longer produced\n", line);
      bad++;
      continue;
    }
    matched++;
    // the tolerance is never below the kind's (a hand-edited file cannot tighten it to nothing
    // nor loosen a count)
    double kt = kind_tol(gv, rows[i].kind);
    if (rows[i].kind == K_COUNT) tol = 0;
    if (tol < kt) tol = kt;
    spread += tol > kt * (1 + 1e-5); // (the file rounds to 6 digits)
    double a = rows[i].value;
    int ok = (isnan(a) || isnan(gv)) ? (isnan(a) && isnan(gv)) : fabs(a - gv) <= tol;
    if (!ok) {
      print_error("%s: now %.9g, golden %.9g +- %.3g\n", line, a, gv, tol);
      bad++;
    }
  }
  fclose(f);
  print_message("%d metrics (medians of %d perturbed runs) against the golden file, %d with a tolerance set by "
                "the round-off spread\n", matched, NPERT, spread);
  if (matched != n) print_error("%d metrics produced, %d in the golden file\n", n, matched);
  free(rows);
  if (bad || matched != n) fail_msg("%d golden metric(s) moved beyond tolerance (see above; the regen-golden target after an intended change)", bad + (matched != n));
}

int main(int argc, char** argv) {
  if (argc == 3 && !strcmp(argv[1], "--regen")) return regen(argv[2]);
  if (argc != 1) {
    fprintf(stderr, "usage: %s [--regen FILE]\n", argv[0]);
    return 2;
  }
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_drop_metrics_golden), cmocka_unit_test(test_calibration_residual)};
  return cmocka_run_group_tests_name("regression_drop", tests, NULL, NULL);
}
