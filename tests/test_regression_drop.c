/* labels: regression -- sprung tests, test_regression_drop.c: every drop-test metric for each
 * BioBiped variant at 5, 10, 15, 25 and 40 cm (and 1.0 and 1.4 m for BioBiped1) against the golden
 * file tests/golden/drop_metrics.csv, and the stored calibration's residual against seed 003's
 * Table II. A change that moves a metric beyond its tolerance fails.
 *
 * Tolerances (the runs are deterministic; these absorb compiler and CPU differences and detection
 * events that move by one time step): bounce counts exactly; times 0.3 ms; heights 20 um;
 * energy restitution and duty factor 0.1 percentage points; torques and forces 0.1 % + 1e-6.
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

static int collect(Row* rows) {
  int n = 0;
  for (int c = 0; c < NCASE; c++) {
    sprBioBipedParams p = spr_biobiped_default(kCases[c].v);
    p.height = kCases[c].h;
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

static int within(double a, double b, int kind) {
  if (isnan(a) || isnan(b)) return isnan(a) && isnan(b);
  switch (kind) {
    case K_COUNT: return a == b;
    case K_TIME: return fabs(a - b) <= 3e-4;
    case K_HEIGHT: return fabs(a - b) <= 2e-5;
    case K_PCT: return fabs(a - b) <= 0.1;
    default: return fabs(a - b) <= 1e-3 * fabs(b) + 1e-6;
  }
}

// The stored calibration's residual against Table II's peak GRF (one leg: 188.32, 258.4,
// 316.0 N at 5, 10, 15 cm) and flight phase (0.085 s): the RMS relative error over the six
// targets is sprung's own value (robots/README.md quotes it), pinned to 0.1 percentage point.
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

// --regen FILE: write the metrics to FILE instead of comparing (the regen-golden target)
static int regen(const char* path) {
  FILE* f = fopen(path, "w");
  if (!f) {
    fprintf(stderr, "test_regression_drop: cannot write %s\n", path);
    return 1;
  }
  Row* rows = calloc(4096, sizeof(Row));
  int n = collect(rows);
  fprintf(f, "# sprung drop-test golden metrics (SI; percentages as %%). Regenerate: cmake --build build --target regen-golden\n");
  fprintf(f, "key,value\n");
  for (int i = 0; i < n; i++) fprintf(f, "%s,%.9g\n", rows[i].key, rows[i].value);
  int bad = fclose(f) != 0;
  free(rows);
  if (bad) {
    fprintf(stderr, "test_regression_drop: error writing %s\n", path);
    return 1;
  }
  printf("wrote %d golden values to %s\n", n, path);
  return 0;
}

static void test_drop_metrics_golden(void** state) {
  (void)state;
  Row* rows = calloc(4096, sizeof(Row));
  int n = collect(rows);
  char path[512];
  snprintf(path, sizeof path, "%s/tests/golden/drop_metrics.csv", SPRUNG_SOURCE_DIR);
  FILE* f = fopen(path, "r");
  if (!f) fail_msg("cannot read %s (the regen-golden target writes it)", path);
  char line[256];
  int matched = 0, bad = 0;
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '#' || !strncmp(line, "key,", 4)) continue;
    char* comma = strrchr(line, ',');
    if (!comma) continue;
    *comma = 0;
    double gv = strtod(comma + 1, NULL);
    int i = 0;
    for (; i < n; i++)
      if (!strcmp(rows[i].key, line)) break;
    if (i == n) {
      print_error("golden key %s is no longer produced\n", line);
      bad++;
      continue;
    }
    matched++;
    if (!within(rows[i].value, gv, rows[i].kind)) {
      print_error("%s: now %.9g, golden %.9g\n", line, rows[i].value, gv);
      bad++;
    }
  }
  fclose(f);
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
