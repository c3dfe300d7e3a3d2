/* labels: unit -- sprung tests, test_gait_profile.c: the standard man's joint-angle profiles
 * (Fourier fits against the tables they were fitted to, periodicity, derivatives, bad tables)
 * and its builder (mass and segment data against the CSV, structure, sign conventions, start
 * state, bad input). The walking and running findings are in test_standard_man.c. */
#include <stdlib.h>
#include <unistd.h>

#include "fixtures.h"
#include "sprung/robots/standard_man.h"

#define DEG (M_PI / 180.0)

static char g_tmp[256];

static int setup(void** state) {
  (void)state;
  snprintf(g_tmp, sizeof g_tmp, "/tmp/sprung_gait_XXXXXX");
  if (!mkdtemp(g_tmp)) return -1;
  return 0;
}

static sprStandardMan* g_keep[64];
static int g_nkeep;

static int teardown(void** state) {
  (void)state;
  for (int i = 0; i < g_nkeep; i++) spr_standard_man_free(g_keep[i]);
  g_nkeep = 0;
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_tmp);
  return system(cmd) == 0 ? 0 : -1;
}

static sprGaitProfile* load(sprGait g, sprGaitSource s) {
  char err[SPR_ERROR_SIZE];
  sprGaitProfile* p = spr_gait_profile_load(NULL, g, s, err, sizeof err);
  if (!p) fail_msg("%s", err);
  return p;
}

// The Fourier fits reproduce the tables they were computed from to the CSV's stated max_err_deg
// (walking knee 0.645 deg, the largest: "max error <= 0.65 deg", docs/standard_man.md)
static void test_fourier_matches_table(void** state) {
  (void)state;
  for (int g = 0; g < 2; g++) {
    sprGaitProfile *f = load((sprGait)g, SPR_GAIT_FOURIER), *t = load((sprGait)g, SPR_GAIT_TABLE);
    int n = spr_gait_profile_nsamples(t);
    assert_int_equal(n, g == SPR_GAIT_WALK ? 50 : 100);
    assert_int_equal(spr_gait_profile_nsamples(f), 0);
    for (int j = 0; j < 3; j++) {
      double worst = 0;
      for (int i = 0; i < n; i++) {
        double qf, qt;
        spr_gait_profile_eval(f, j, (double)i / n, &qf, NULL, NULL);
        spr_gait_profile_eval(t, j, (double)i / n, &qt, NULL, NULL);
        worst = fmax(worst, fabs(qf - qt) / DEG);
      }
      double stated = spr_gait_profile_fit_error(f, j);
      printf("  %s joint %d: largest |Fourier - table| %.4f deg (stated %.3f)\n", spr_gait_name((sprGait)g), j, worst,
             stated);
      // the coefficients are printed to 4 decimals: allow 5e-4 deg for their rounding
      assert_true(worst <= stated + 5e-4);
      assert_true(worst <= 0.65);
      assert_true(isnan(spr_gait_profile_fit_error(t, j)));
    }
    spr_gait_profile_free(f);
    spr_gait_profile_free(t);
  }
}

// periodic with period 1 in phi; the derivatives are the analytic ones (central differences);
// the spline is C2 across its nodes and across the wrap
static void test_periodic_and_smooth(void** state) {
  (void)state;
  for (int g = 0; g < 2; g++)
    for (int s = 0; s < 2; s++) {
      sprGaitProfile* p = load((sprGait)g, (sprGaitSource)s);
      for (int j = 0; j < 3; j++) {
        for (double phi = -0.95; phi < 1.0; phi += 0.0737) {
          double a[3], b[3], c[3];
          spr_gait_profile_eval(p, j, phi, &a[0], &a[1], &a[2]);
          spr_gait_profile_eval(p, j, phi + 1.0, &b[0], &b[1], &b[2]);
          spr_gait_profile_eval(p, j, phi - 3.0, &c[0], &c[1], &c[2]);
          for (int k = 0; k < 3; k++) {
            assert_near(a[k], b[k], 1e-9 * (1 + fabs(a[k])));
            assert_near(a[k], c[k], 1e-9 * (1 + fabs(a[k])));
          }
          const double h = 1e-5;
          double qp, qm, dp, dm;
          spr_gait_profile_eval(p, j, phi + h, &qp, &dp, NULL);
          spr_gait_profile_eval(p, j, phi - h, &qm, &dm, NULL);
          assert_near((qp - qm) / (2 * h), a[1], 1e-5 * (1 + fabs(a[1])));
          assert_near((dp - dm) / (2 * h), a[2], 1e-3 * (1 + fabs(a[2])));
        }
        // across the wrap (and, for tables, a node): value, slope and curvature continuous
        double l[3], r[3];
        spr_gait_profile_eval(p, j, -1e-12, &l[0], &l[1], &l[2]);
        spr_gait_profile_eval(p, j, 1e-12, &r[0], &r[1], &r[2]);
        assert_near(l[0], r[0], 1e-9);
        assert_near(l[1], r[1], 1e-7);
        assert_near(l[2], r[2], 1e-4 * (1 + fabs(r[2])));
      }
      spr_gait_profile_free(p);
    }
}

static void test_period_and_speed(void** state) {
  (void)state;
  sprGaitProfile *w = load(SPR_GAIT_WALK, SPR_GAIT_FOURIER), *r = load(SPR_GAIT_RUN, SPR_GAIT_TABLE);
  assert_near(spr_gait_profile_period(w), 1.1396, 1e-12); // Winter: dur
  assert_near(spr_gait_profile_speed(w), 1.325, 1e-12);
  assert_near(spr_gait_profile_period(r), 0.7335, 1e-12); // subject P01 (Fukuchi gives no stride time)
  assert_near(spr_gait_profile_speed(r), 3.5, 1e-12);
  assert_contains(spr_gait_profile_source(w), "fourier_coefficients_joint_angles.csv");
  assert_contains(spr_gait_profile_source(r), "fukuchi2017_running_3p5ms_joint_angles.csv");
  assert_int_equal(spr_gait_profile_set_period(w, 1.2), SPR_OK);
  assert_near(spr_gait_profile_period(w), 1.2, 0);
  assert_int_equal(spr_gait_profile_set_period(w, 0), SPR_ERR_INVALID);
  spr_gait_profile_free(w);
  spr_gait_profile_free(r);
}

// a table of one cycle from the Winter walking data, written with the generic column names
static void write_table(const char* path, int n, int step, double shift_end, int with_100, double end_value) {
  sprGaitProfile* t = load(SPR_GAIT_WALK, SPR_GAIT_TABLE);
  FILE* f = fopen(path, "w");
  assert_non_null(f);
  fprintf(f, "# a test table\npct_gc,hip_deg,knee_deg,ankle_deg\n");
  for (int i = 0; i < n; i++) {
    double q[3];
    for (int j = 0; j < 3; j++) spr_gait_profile_eval(t, j, (double)i * step / 100.0, &q[j], NULL, NULL);
    q[1] += shift_end * DEG * i / (n - 1); // a recording that does not close: a drift
    fprintf(f, "%d,%.6f,%.6f,%.6f\n", i * step, q[0] / DEG, q[1] / DEG, q[2] / DEG);
  }
  if (with_100) {
    double q[3];
    for (int j = 0; j < 3; j++) spr_gait_profile_eval(t, j, 0.0, &q[j], NULL, NULL);
    fprintf(f, "100,%.6f,%.6f,%.6f\n", q[0] / DEG, end_value, q[2] / DEG);
  }
  fclose(f);
  spr_gait_profile_free(t);
}

static void expect_table_error(const char* path, const char* needle) {
  char err[SPR_ERROR_SIZE] = "";
  sprGaitProfile* p = spr_gait_profile_load_table(path, SPR_GAIT_WALK, 1.1396, 1.325, err, sizeof err);
  if (p) fail_msg("%s loaded, expected an error containing '%s'", path, needle);
  printf("  %s\n", err);
  assert_contains(err, needle);
  assert_contains(err, path);
}

static void test_bad_tables(void** state) {
  (void)state;
  char path[512], err[1024];
  // a good one: 50 rows every 2 % equals the built-in table
  snprintf(path, sizeof path, "%s/good.csv", g_tmp);
  write_table(path, 50, 2, 0, 0, 0);
  sprGaitProfile* p = spr_gait_profile_load_table(path, SPR_GAIT_WALK, 1.1396, 1.325, err, sizeof err);
  if (!p) fail_msg("%s", err);
  sprGaitProfile* t = load(SPR_GAIT_WALK, SPR_GAIT_TABLE);
  for (double phi = 0; phi < 1; phi += 0.013) {
    double a, b;
    spr_gait_profile_eval(p, 1, phi, &a, NULL, NULL);
    spr_gait_profile_eval(t, 1, phi, &b, NULL, NULL);
    assert_near(a, b, 1e-7);
  }
  spr_gait_profile_free(p);
  spr_gait_profile_free(t);
  // ... and with a closing 100 % row that repeats the 0 % row
  snprintf(path, sizeof path, "%s/closed.csv", g_tmp);
  {
    sprGaitProfile* w = load(SPR_GAIT_WALK, SPR_GAIT_TABLE);
    double k0;
    spr_gait_profile_eval(w, 1, 0.0, &k0, NULL, NULL);
    spr_gait_profile_free(w);
    write_table(path, 50, 2, 0, 1, k0 / DEG);
    p = spr_gait_profile_load_table(path, SPR_GAIT_WALK, 1.1396, 1.325, err, sizeof err);
    if (!p) fail_msg("%s", err);
    assert_int_equal(spr_gait_profile_nsamples(p), 50);
    spr_gait_profile_free(p);
    // the 100 % row differs from the 0 % row
    snprintf(path, sizeof path, "%s/open100.csv", g_tmp);
    write_table(path, 50, 2, 0, 1, k0 / DEG + 6.0);
    expect_table_error(path, "non-periodic end");
  }
  // the end does not return to the start: the knee drifts by 20 deg over the table
  snprintf(path, sizeof path, "%s/drift.csv", g_tmp);
  write_table(path, 50, 2, 20.0, 0, 0);
  expect_table_error(path, "non-periodic end");
  // a gap: every 2 % but one row missing (written as 0..46 then 50..98 via a 4 % step table)
  snprintf(path, sizeof path, "%s/gap.csv", g_tmp);
  {
    write_table(path, 50, 2, 0, 0, 0);
    // drop the row of 24 %
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "sed -i '/^24,/d' '%s'", path);
    assert_int_equal(system(cmd), 0);
    expect_table_error(path, "gap in the table: pct_gc goes from 22 to 26");
    expect_table_error(path, "gap.csv:15:"); // the row after the gap (26 %) is line 15 of the file
  }
  // ends early: half a cycle
  snprintf(path, sizeof path, "%s/half.csv", g_tmp);
  write_table(path, 25, 2, 0, 0, 0);
  expect_table_error(path, "the table ends at 48 %");
  // does not start at 0
  snprintf(path, sizeof path, "%s/late.csv", g_tmp);
  {
    FILE* f = fopen(path, "w");
    fprintf(f, "pct_gc,hip_deg,knee_deg,ankle_deg\n");
    for (int i = 1; i <= 50; i++) fprintf(f, "%d,1,2,3\n", 2 * i);
    fclose(f);
    expect_table_error(path, "must start at pct_gc = 0");
  }
  // a bad number, with file and line
  snprintf(path, sizeof path, "%s/nan.csv", g_tmp);
  {
    FILE* f = fopen(path, "w");
    fprintf(f, "pct_gc,hip_deg,knee_deg,ankle_deg\n");
    for (int i = 0; i < 50; i++) fprintf(f, "%d,1,%s,3\n", 2 * i, i == 7 ? "x7" : "2");
    fclose(f);
    expect_table_error(path, "nan.csv:9: column 'knee_deg': 'x7' is not a number");
  }
  // a missing column, a short table, a wrong field count, a missing file
  snprintf(path, sizeof path, "%s/cols.csv", g_tmp);
  {
    FILE* f = fopen(path, "w");
    fprintf(f, "pct_gc,hip_deg,ankle_deg\n0,1,2\n");
    fclose(f);
    expect_table_error(path, "the header needs pct_gc and the hip, knee and ankle columns");
  }
  snprintf(path, sizeof path, "%s/fields.csv", g_tmp);
  {
    FILE* f = fopen(path, "w");
    fprintf(f, "pct_gc,hip_deg,knee_deg,ankle_deg\n0,1,2,3\n2,1,2\n");
    fclose(f);
    expect_table_error(path, "fields.csv:3: 3 fields, but the header (line 1) names 4 columns");
  }
  snprintf(path, sizeof path, "%s/none.csv", g_tmp);
  expect_table_error(path, "cannot open");
  // a stride time that is not positive
  assert_null(spr_gait_profile_load_table(path, SPR_GAIT_WALK, 0, 1, err, sizeof err));
  assert_contains(err, "stride time must be positive");
}

// the built-in files: a missing directory, a missing row, a bad number name the file (and line)
static void test_bad_data_dir(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE], dir[300], path[1400];
  assert_null(spr_gait_profile_load("/nonexistent/sprung", SPR_GAIT_WALK, SPR_GAIT_FOURIER, err, sizeof err));
  assert_contains(err, "/nonexistent/sprung/gait/fourier_coefficients_joint_angles.csv: cannot open");
  snprintf(dir, sizeof dir, "%s/data", g_tmp);
  snprintf(path, sizeof path, "mkdir -p '%s/gait' && cp '%s'/gait/*.csv '%s/gait/'", dir, spr_data_dir(), dir);
  assert_int_equal(system(path), 0);
  // the running rows removed from the Fourier file
  snprintf(path, sizeof path, "sed -i '/^run_fukuchi/d' '%s/gait/fourier_coefficients_joint_angles.csv'", dir);
  assert_int_equal(system(path), 0);
  assert_null(spr_gait_profile_load(dir, SPR_GAIT_RUN, SPR_GAIT_FOURIER, err, sizeof err));
  printf("  %s\n", err);
  assert_contains(err, "fourier_coefficients_joint_angles.csv: no row for gait 'run_fukuchi3p5', joint 'hip_flex_deg'");
  // a bad mass in the segment file
  snprintf(path, sizeof path,
           "sed -i 's/^A_Winter,thigh,7.0000,/A_Winter,thigh,seven,/' "
           "'%s/gait/standard_man_70kg_1720mm_planar_model_params.csv'",
           dir);
  assert_int_equal(system(path), 0);
  sprStandardManParams p = spr_standard_man_default();
  p.data_dir = dir;
  sprSpec* s = spr_spec_new();
  assert_null(spr_standard_man_build(s, &p, err, sizeof err));
  printf("  %s\n", err);
  assert_contains(err, "standard_man_70kg_1720mm_planar_model_params.csv:4: column 'mass_kg': 'seven' is not a number");
  spr_spec_free(s);
  // the walking data still load from there (nothing else was touched)
  sprGaitProfile* w = spr_gait_profile_load(dir, SPR_GAIT_WALK, SPR_GAIT_TABLE, err, sizeof err);
  if (!w) fail_msg("%s", err);
  spr_gait_profile_free(w);
}

// ---------------------------------------------------------------- the builder

typedef struct {
  double m, L, cx, cz, I;
} Seg;

// the planar parameter CSV, read here independently of the library's reader
static void read_segments(const char* set, Seg out[4]) {
  char path[600], line[1024];
  snprintf(path, sizeof path, "%s/gait/standard_man_70kg_1720mm_planar_model_params.csv", spr_data_dir());
  FILE* f = fopen(path, "r");
  assert_non_null(f);
  static const char* const seg[4] = {"HAT(trunk)", "thigh", "shank", "foot"};
  int found = 0;
  while (fgets(line, sizeof line, f)) {
    char s[32], g[32];
    Seg v;
    if (sscanf(line, "%31[^,],%31[^,],%lf,%lf,%lf,%lf,%lf", s, g, &v.m, &v.L, &v.cx, &v.cz, &v.I) != 7) continue;
    if (strcmp(s, set)) continue;
    for (int k = 0; k < 4; k++)
      if (!strcmp(g, seg[k])) {
        out[k] = v;
        found |= 1 << k;
      }
  }
  fclose(f);
  assert_int_equal(found, 15);
}

// the robot object holds the profile the prescribed joints follow: it must outlive the model,
// so the ones not asked for are kept until the suite ends (g_keep)

static sprModel* build(sprStandardManParams p, sprStandardMan** sm_out) {
  char err[SPR_ERROR_SIZE];
  sprSpec* s = spr_spec_new();
  sprStandardMan* sm = spr_standard_man_build(s, &p, err, sizeof err);
  if (!sm) fail_msg("%s", err);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  if (sm_out)
    *sm_out = sm;
  else if (g_nkeep < 64)
    g_keep[g_nkeep++] = sm;
  else
    fail_msg("too many robots kept");
  return m;
}

// mass of a body and its housing child together, their COM (x, z) in the body frame and their
// inertia about the medio-lateral axis through that COM
static void composite(const sprModel* m, int b, int h, double* mass, double* cx, double* cz, double* I) {
  double mb = m->body_mass[b], mh = h >= 0 ? m->body_mass[h] : 0;
  double hx = h >= 0 ? m->jnt_pos[3 * h] : 0, hz = h >= 0 ? m->jnt_pos[3 * h + 2] : 0;
  const double* cb = m->body_com + 3 * b;
  *mass = mb + mh;
  *cx = (mb * cb[0] + mh * hx) / *mass;
  *cz = (mb * cb[2] + mh * hz) / *mass;
  *I = m->body_inertia[9 * b + 4] + mb * ((cb[0] - *cx) * (cb[0] - *cx) + (cb[2] - *cz) * (cb[2] - *cz));
  if (h >= 0) *I += m->body_inertia[9 * h + 4] + mh * ((hx - *cx) * (hx - *cx) + (hz - *cz) * (hz - *cz));
}

// 70 kg in all; each segment with the housing it carries has the CSV's mass, COM and inertia
static void test_builder_segments(void** state) {
  (void)state;
  for (int set = 0; set < 2; set++) {
    Seg csv[4];
    read_segments(set ? "B_deLeva" : "A_Winter", csv);
    sprStandardManParams p = spr_standard_man_default();
    p.segments = set ? SPR_SM_DELEVA : SPR_SM_WINTER;
    sprStandardMan* sm;
    sprModel* m = build(p, &sm);
    assert_int_equal(m->nbody, 13); // + the ground = seed 001's 14 bodies
    assert_near(m->total_mass, 70.0, 1e-9);
    double sum = 0;
    for (int b = 0; b < m->nbody; b++) sum += m->body_mass[b];
    assert_near(sum, 70.0, 1e-9);
    for (int side = 0; side < 2; side++) {
      const char* sx = side ? "l" : "r";
      char n[4][32], h[3][32];
      snprintf(n[1], 32, "thigh_%s", sx);
      snprintf(n[2], 32, "shank_%s", sx);
      snprintf(n[3], 32, "foot_%s", sx);
      snprintf(h[1], 32, "knee_housing_%s", sx);
      snprintf(h[2], 32, "ankle_housing_%s", sx);
      for (int k = 1; k < 4; k++) {
        double mass, cx, cz, I;
        composite(m, spr_body_id(m, n[k]), k < 3 ? spr_body_id(m, h[k]) : -1, &mass, &cx, &cz, &I);
        assert_near(mass, csv[k].m, 1e-12);
        assert_near(cx, csv[k].cx, 1e-12);
        assert_near(cz, csv[k].cz, 1e-12);
        assert_near(I, csv[k].I, 1e-12);
        sprSmSegment g = spr_standard_man_segment(sm, k);
        assert_near(g.length, csv[k].L, 0);
      }
    }
    // the trunk carries both hip housings at its origin
    int t = spr_body_id(m, "trunk"), hr = spr_body_id(m, "hip_housing_r"), hl = spr_body_id(m, "hip_housing_l");
    double mt = m->body_mass[t] + m->body_mass[hr] + m->body_mass[hl];
    double cz = m->body_mass[t] * m->body_com[3 * t + 2] / mt;
    assert_near(mt, csv[0].m, 1e-12);
    assert_near(cz, csv[0].cz, 1e-12);
    double I = m->body_inertia[9 * t + 4] + m->body_mass[t] * pow(m->body_com[3 * t + 2] - cz, 2) +
               m->body_inertia[9 * hr + 4] + m->body_inertia[9 * hl + 4] +
               (m->body_mass[hr] + m->body_mass[hl]) * cz * cz;
    assert_near(I, csv[0].I, 1e-12);
    // standing hip height: thigh + shank + the sole 0.0702 m below the ankle
    assert_near(spr_standard_man_standing_height(sm), csv[1].L + csv[2].L + 0.0702, 1e-12);
    spr_standard_man_free(sm);
    spr_model_free(m);
  }
}

// rigid: 2 root + 6 revolute DOFs, K1 welded; compliant: a prismatic K1 with the spring plugin
// (k, seed 001's damping) in both legs at the chosen joint only
static void test_builder_structure(void** state) {
  (void)state;
  sprStandardManParams p = spr_standard_man_default();
  sprModel* m = build(p, NULL);
  assert_int_equal(m->nv, 8);
  assert_int_equal(m->nact, 0);
  assert_int_equal(m->ncontact, 4);
  assert_int_equal(m->root_type, SPR_ROOT_PLANAR_XZ);
  assert_int_equal(m->jnt_type[spr_joint_id(m, "K1_knee_r")], SPR_JOINT_FIXED);
  // heel and toe spheres of r = 1 cm resting on the sole (gait2dc recipe scaled to 1.72 m)
  int heel = spr_contact_id(m, "heel_r"), toe = spr_contact_id(m, "toe_l");
  assert_near(m->con_pos[3 * heel], -0.0573, 1e-12);
  assert_near(m->con_pos[3 * toe], 0.1541, 1e-12);
  assert_near(m->con_pos[3 * heel + 2] - m->con_radius[heel], -0.0702, 1e-12);
  assert_near(m->con_radius[toe], 0.01, 0);
  spr_model_free(m);
  for (int loc = 0; loc < 3; loc++) {
    p.compliance = (sprSmJoint)loc;
    p.stiffness = SPR_SM_KD;
    m = build(p, NULL);
    assert_int_equal(m->nv, 10);
    assert_int_equal(m->nact, 2);
    for (int side = 0; side < 2; side++)
      for (int k = 0; k < 3; k++) {
        char n[32];
        snprintf(n, sizeof n, "K1_%s_%s", k == 0 ? "hip" : k == 1 ? "knee" : "ankle", side ? "l" : "r");
        int j = spr_joint_id(m, n);
        assert_true(j > 0);
        assert_int_equal(m->jnt_type[j], k == loc ? SPR_JOINT_PRISMATIC : SPR_JOINT_FIXED);
        if (k != loc) continue;
        int a = spr_actuator_id(m, n);
        assert_true(a >= 0);
        assert_string_equal(m->act_plugin[a]->name, "spring");
        assert_near(m->act_param[m->act_paramadr[a]], SPR_SM_KD, 0);
        assert_near(m->act_param[m->act_paramadr[a] + 1], 1113.7, 0);
        // along the proximal segment, away from its proximal end
        assert_near(m->jnt_axis[3 * j + 2], -1, 0);
      }
    spr_model_free(m);
  }
  // Ka at a location is rigid
  p.compliance = SPR_SM_KNEE;
  p.stiffness = SPR_SM_KA;
  m = build(p, NULL);
  assert_int_equal(m->nv, 8);
  spr_model_free(m);
}

static double pitch_toe_up(const sprModel* m, sprData* d, const char* body) {
  double R[9];
  spr_body_pose(m, d, spr_body_id(m, body), NULL, R);
  return atan2(R[6], R[0]);
}

// joint coordinates are the data's angles: hip flexion swings the knee forward, knee flexion the
// ankle back, dorsiflexion lifts the toes; the sole's pitch is hip - knee + ankle
static void test_sign_conventions(void** state) {
  (void)state;
  sprStandardManParams p = spr_standard_man_default();
  p.drive = SPR_SM_TORQUE;
  sprModel* m = build(p, NULL);
  sprData* d = fx_data(m);
  const double hip = 0.3, knee = 0.7, ankle = 0.15;
  d->q[m->jnt_qadr[spr_joint_id(m, "hip_l")]] = hip;
  d->q[m->jnt_qadr[spr_joint_id(m, "knee_l")]] = knee;
  d->q[m->jnt_qadr[spr_joint_id(m, "ankle_l")]] = ankle;
  assert_int_equal(spr_forward(m, d), SPR_OK);
  double ph[3], pk[3], pa[3];
  spr_body_pose(m, d, spr_body_id(m, "thigh_l"), ph, NULL);
  spr_body_pose(m, d, spr_body_id(m, "shank_l"), pk, NULL);
  spr_body_pose(m, d, spr_body_id(m, "foot_l"), pa, NULL);
  assert_true(pk[0] > ph[0]); // hip flexion: the knee ahead of the hip
  assert_true(pa[0] < pk[0]); // shank pitched back (hip - knee < 0): the ankle behind the knee
  assert_near(pk[0] - ph[0], 0.4214 * sin(hip), 1e-12);
  assert_near(pa[0] - pk[0], 0.4231 * sin(hip - knee), 1e-12);
  assert_near(pitch_toe_up(m, d, "foot_l"), hip - knee + ankle, 1e-12);
  spr_data_free(d);
  spr_model_free(m);
}

// Model II keeps the sole parallel to the ground through the cycle (ankle = knee - hip), in
// motion input; Model I's sole follows hip - knee + ankle of the human data
static void test_model_ii_sole_level(void** state) {
  (void)state;
  for (int model = 1; model <= 2; model++) {
    sprStandardManParams p = spr_standard_man_default();
    p.model = (sprSmModel)model;
    p.gait = SPR_GAIT_RUN;
    sprStandardMan* sm;
    sprModel* m = build(p, &sm);
    sprData* d = fx_data(m);
    double worst = 0, span = 0;
    for (int n = 0; n < 4000; n++) {
      assert_int_equal(spr_step(m, d), SPR_OK);
      for (int side = 0; side < 2; side++) {
        double a = pitch_toe_up(m, d, side ? "foot_l" : "foot_r"), r[3][3];
        for (int k = 0; k < 3; k++) spr_standard_man_reference(sm, side, k, d->time, r[k]);
        worst = fmax(worst, fabs(a - (r[0][0] - r[1][0] + r[2][0])));
        span = fmax(span, fabs(a));
        if (model == 2) assert_near(r[2][0], r[1][0] - r[0][0], 1e-15);
      }
    }
    printf("  Model %s: sole pitch = hip - knee + ankle to %.2g rad; largest |pitch| %.3g rad\n",
           model == 2 ? "II" : "I", worst, span);
    assert_true(worst < 1e-9);
    if (model == 2)
      assert_true(span < 1e-9);
    else
      assert_true(span > 0.3);
    spr_data_free(d);
    spr_model_free(m);
    spr_standard_man_free(sm);
  }
}

// the start: the lowest contact sphere just touches the ground and its lowest point does not slip
static void test_start_state(void** state) {
  (void)state;
  for (int g = 0; g < 2; g++) {
    sprStandardManParams p = spr_standard_man_default();
    p.gait = (sprGait)g;
    sprModel* m = build(p, NULL);
    sprData* d = fx_data(m);
    assert_int_equal(spr_forward(m, d), SPR_OK);
    int low = 0;
    for (int c = 1; c < m->ncontact; c++)
      if (d->con_depth[c] > d->con_depth[low]) low = c;
    assert_near(d->con_depth[low], 0, 1e-12);
    double v[3];
    spr_point_state(m, d, m->con_body[low], m->con_pos + 3 * low, NULL, v);
    const double* w = d->body_omega + 3 * m->con_body[low];
    assert_near(v[0] + w[1] * -m->con_radius[low], 0, 1e-12);
    // the right leg at foot strike, the left half a cycle behind
    double rr[3], rl[3];
    sprStandardMan* sm;
    spr_data_free(d);
    spr_model_free(m);
    m = build(p, &sm);
    spr_standard_man_reference(sm, 0, SPR_GAIT_KNEE, 0.0, rr);
    spr_standard_man_reference(sm, 1, SPR_GAIT_KNEE, 0.5 * spr_gait_profile_period(spr_standard_man_profile(sm)), rl);
    assert_near(rr[0], rl[0], 1e-12);
    assert_near(rr[1], rl[1], 1e-9);
    spr_standard_man_free(sm);
    spr_model_free(m);
  }
}

static void expect_build_error(sprStandardManParams p, const char* needle) {
  char err[SPR_ERROR_SIZE] = "";
  sprSpec* s = spr_spec_new();
  assert_null(spr_standard_man_build(s, &p, err, sizeof err));
  assert_contains(err, needle);
  spr_spec_free(s);
}

static void test_bad_input(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  double k;
  // stiffness: names, values with units, and the errors
  assert_int_equal(spr_sm_stiffness_parse("Kc", &k, err, sizeof err), SPR_OK);
  assert_near(k, 87500, 0);
  assert_int_equal(spr_sm_stiffness_parse("Ka", &k, err, sizeof err), SPR_OK);
  assert_true(isinf(k));
  assert_int_equal(spr_sm_stiffness_parse("87.5N/mm", &k, err, sizeof err), SPR_OK);
  assert_near(k, 87500, 1e-9);
  assert_int_equal(spr_sm_stiffness_parse("0", &k, err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, "stiffness must be positive");
  assert_int_equal(spr_sm_stiffness_parse("-17500", &k, err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, "stiffness must be positive");
  assert_int_equal(spr_sm_stiffness_parse("Kf", &k, err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, "Ka, Kb, Kc, Kd, Ke or a value in N/m");
  // names
  sprGait g;
  sprSmModel mo;
  sprSmJoint j;
  sprSmDrive dr;
  assert_int_equal(spr_gait_from_name("jog", &g), SPR_ERR_INVALID);
  assert_int_equal(spr_sm_model_from_name("III", &mo), SPR_ERR_INVALID);
  assert_int_equal(spr_sm_joint_from_name("elbow", &j), SPR_ERR_INVALID);
  assert_int_equal(spr_sm_drive_from_name("velocity", &dr), SPR_ERR_INVALID);
  assert_int_equal(spr_sm_model_from_name("II", &mo), SPR_OK);
  assert_int_equal(mo, SPR_SM_MODEL_II);
  // the builder names the field
  sprStandardManParams p = spr_standard_man_default(), q;
  q = p;
  q.compliance = SPR_SM_KNEE;
  q.stiffness = 0;
  expect_build_error(q, "stiffness must be positive");
  q = p;
  q.compliance = SPR_SM_HIP;
  q.stiffness = -1;
  expect_build_error(q, "stiffness must be positive");
  q = p;
  q.stiffness = NAN;
  expect_build_error(q, "stiffness must be positive");
  q = p;
  q.gait = (sprGait)5;
  expect_build_error(q, "unknown gait");
  q = p;
  q.model = (sprSmModel)3;
  expect_build_error(q, "unknown model");
  q = p;
  q.compliance = (sprSmJoint)4;
  expect_build_error(q, "unknown compliance location");
  q = p;
  q.damping = -1;
  expect_build_error(q, "damping must not be negative");
  q = p;
  q.housing_mass = 0;
  expect_build_error(q, "housing mass");
  q = p;
  q.contact.k = 0;
  expect_build_error(q, "contact: stiffness k must be positive");
  q = p;
  q.data_dir = "/nonexistent";
  expect_build_error(q, "/nonexistent/gait/standard_man_70kg_1720mm_planar_model_params.csv: cannot open");
  // a walk with a bad duration
  sprWalkOptions o = spr_walk_options_default();
  o.duration = 0;
  sprWalkResult r;
  assert_int_equal(spr_standard_man_walk(&p, &o, &r, err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, "duration must be in (0, 600] s");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_fourier_matches_table),
      cmocka_unit_test(test_periodic_and_smooth),
      cmocka_unit_test(test_period_and_speed),
      cmocka_unit_test(test_bad_tables),
      cmocka_unit_test(test_bad_data_dir),
      cmocka_unit_test(test_builder_segments),
      cmocka_unit_test(test_builder_structure),
      cmocka_unit_test(test_sign_conventions),
      cmocka_unit_test(test_model_ii_sole_level),
      cmocka_unit_test(test_start_state),
      cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests_name("gait_profile", tests, setup, teardown);
}
