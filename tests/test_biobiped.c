/* labels: validation;unit -- sprung tests, test_biobiped.c: the BioBiped drop robots against
 * seed 003's findings (section III) and Table II (validation), and the builder's initial state and
 * bad input (unit). Findings that do not hold in sprung's model are not asserted here; the study
 * prints them and docs/guide/robots.md says why. The calibration's own residual is pinned in
 * test_regression_drop.c. */
#include <stdlib.h>

#include "fixtures.h"
#include "sprung/robots/robots.h"
#include "sprung/robots/standard_man.h"

static sprDropResult drop(sprBioBipedVariant v, double h, double scale, int set) {
  sprBioBipedParams p = spr_biobiped_default(v);
  p.height = h;
  p.stiffness_scale = scale;
  p.tendon_set = set;
  sprDropResult r;
  char err[SPR_ERROR_SIZE];
  if (spr_biobiped_drop(&p, NULL, &r, err, sizeof err) != SPR_OK) fail_msg("%s", err);
  return r;
}

static const double H[3] = {0.05, 0.10, 0.15};

// Finding 1 (stiff robot): energy restitution falls as the height rises; one bounce; gearbox
// peaks ankle > knee > hip (Table II)
// a step hook's nonzero return stops the run there (sprStepHook): the drop and the walk end
// with SPR_ERR_IO and the time, not as a success, after exactly the steps the hook allowed
static int stop_after(const sprModel* m, sprData* d, void* user) {
  (void)m;
  (void)d;
  return --*(int*)user <= 0;
}

static void test_hook_stops_the_run(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  sprDropResult r;
  sprBioBipedParams p = spr_biobiped_default(SPR_BIOBIPED_STIFF);
  sprDropOptions o = spr_drop_options_default();
  int left = 11; // the first call (before any step) and 10 steps
  o.hook = stop_after;
  o.user = &left;
  assert_int_equal(spr_biobiped_drop(&p, &o, &r, err, sizeof err), SPR_ERR_IO);
  assert_contains(err, "stopped by the step hook at t = ");
  assert_int_equal(left, 0);
  sprStandardManParams sm = spr_standard_man_default();
  sprWalkOptions wo = spr_walk_options_default();
  sprWalkResult w;
  left = 1; // stops before the first step
  wo.hook = stop_after;
  wo.user = &left;
  assert_int_equal(spr_standard_man_walk(&sm, &wo, &w, err, sizeof err), SPR_ERR_IO);
  assert_contains(err, "stopped by the step hook at t = 0 s");
}

static void test_stiff_findings(void** state) {
  (void)state;
  sprDropResult r[3];
  for (int i = 0; i < 3; i++) r[i] = drop(SPR_BIOBIPED_STIFF, H[i], 1, 1);
  for (int i = 0; i < 3; i++) {
    assert_int_equal(r[i].nbounce, 1);
    assert_true(r[i].peak_gearbox[2] > r[i].peak_gearbox[1]);
    assert_true(r[i].peak_gearbox[1] > r[i].peak_gearbox[0]);
    if (i > 0) assert_true(r[i].bounce[0].energy_restitution < r[i - 1].bounce[0].energy_restitution);
  }
  // the stiff robot's gearbox carries the joint torque minus the rotor's inertial reaction
  assert_true(r[2].peak_gearbox[2] < r[2].peak_joint[2]);
}

// Finding 2 (b-SEA, 87 N m/rad): at the same height lower gearbox peaks, lower peak GRF and
// higher energy restitution than the stiff robot
static void test_bsea_against_stiff(void** state) {
  (void)state;
  for (int i = 0; i < 3; i++) {
    sprDropResult s = drop(SPR_BIOBIPED_STIFF, H[i], 1, 1), b = drop(SPR_BIOBIPED_BSEA, H[i], 1, 1);
    for (int g = 0; g < 3; g++) assert_true(b.peak_gearbox[g] < s.peak_gearbox[g]);
    assert_true(b.peak_grf < s.peak_grf);
    assert_true(b.bounce[0].energy_restitution > s.bounce[0].energy_restitution);
  }
}

// Finding 3: b-SEA stiffness x1 -> x20 lowers the energy restitution monotonically, and at x20
// the rebound metrics come within 15 % of the stiff robot's (the paper's own x20 gearbox torques
// are a third of the stiff robot's, so torques are not among the compared metrics)
static void test_stiffness_multiplier(void** state) {
  (void)state;
  const double scale[4] = {1, 5, 10, 20};
  sprDropResult r[4];
  for (int i = 0; i < 4; i++) r[i] = drop(SPR_BIOBIPED_BSEA, 0.15, scale[i], 1);
  for (int i = 1; i < 4; i++) assert_true(r[i].bounce[0].energy_restitution < r[i - 1].bounce[0].energy_restitution);
  sprDropResult s = drop(SPR_BIOBIPED_STIFF, 0.15, 1, 1);
  const sprDropBounce *a = &r[3].bounce[0], *b = &s.bounce[0];
  assert_rel(a->energy_restitution, b->energy_restitution, 0.15);
  assert_rel(a->hopping_height, b->hopping_height, 0.15);
  assert_rel(a->ground_clearance, b->ground_clearance, 0.15);
  assert_rel(a->duty_factor, b->duty_factor, 0.15);
  assert_rel(a->flight_time, b->flight_time, 0.15);
  assert_rel(a->peak_grf, b->peak_grf, 0.15);
}

// the stored calibration reproduces Table II's peak GRF (one leg: 188.32, 258.4, 316.0 N at 5,
// 10, 15 cm) within 5 % at every height
static void test_calibration_grf(void** state) {
  (void)state;
  const double grf[3] = {188.32, 258.4, 316.0};
  for (int i = 0; i < 3; i++) {
    sprDropResult r = drop(SPR_BIOBIPED_STIFF, H[i], 1, 1);
    double eg = (r.peak_grf_leg - grf[i]) / grf[i];
    print_message("stiff robot, %.0f cm: peak GRF (one leg) %.2f N, Table II %.2f N (%+.2f %%)\n", 100 * H[i],
                  r.peak_grf_leg, grf[i], 100 * eg);
    assert_true(fabs(eg) < 0.05);
  }
}

// Table II fixes the lever arms itself: joint torque / GRF of one leg is constant with height,
// ankle 73.8-74.5 mm, knee 18.7-19.5 mm, hip 5.0-5.5 mm (arithmetic on the table's columns).
// sprung's stiff robot must be as constant (a spread no larger than the table's own) and its
// ankle lever within 2 % of 74 mm: the foot's toe length was derived from that lever (README),
// so this checks the derivation still holds. The knee and hip levers (10 and 10 mm) do not match
// the table; the study prints them.
static void test_lever_arms(void** state) {
  (void)state;
  const double tau[3][3] = {{0.95, 3.67, 13.89}, {1.38, 4.9, 19.16}, {1.73, 5.91, 23.54}}; // hip, knee, ankle
  const double grf[3] = {188.32, 258.4, 316.0};
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {0, 0, 0}, plo[3] = {INFINITY, INFINITY, INFINITY},
         phi[3] = {0, 0, 0}, ankle = 0;
  for (int i = 0; i < 3; i++) {
    sprDropResult r = drop(SPR_BIOBIPED_STIFF, H[i], 1, 1);
    for (int g = 0; g < 3; g++) {
      double l = r.peak_gearbox[g] / r.peak_grf_leg, pl = tau[i][g] / grf[i];
      lo[g] = fmin(lo[g], l);
      hi[g] = fmax(hi[g], l);
      plo[g] = fmin(plo[g], pl);
      phi[g] = fmax(phi[g], pl);
    }
    print_message("%.0f cm: lever ankle %.1f, knee %.1f, hip %.1f mm (Table II %.1f, %.1f, %.1f)\n", 100 * H[i],
                  1e3 * r.peak_gearbox[2] / r.peak_grf_leg, 1e3 * r.peak_gearbox[1] / r.peak_grf_leg,
                  1e3 * r.peak_gearbox[0] / r.peak_grf_leg, 1e3 * tau[i][2] / grf[i], 1e3 * tau[i][1] / grf[i],
                  1e3 * tau[i][0] / grf[i]);
    ankle += r.peak_gearbox[2] / r.peak_grf_leg / 3;
  }
  for (int g = 0; g < 3; g++) assert_true(hi[g] / lo[g] <= phi[g] / plo[g]);
  assert_rel(ankle, 0.074, 0.02);
}

// Finding 4 (BioBiped1): joint torques well above the gearbox torques, the knee's about three
// times its motor's at 1 m
static void test_biobiped1_torques(void** state) {
  (void)state;
  sprDropResult r = drop(SPR_BIOBIPED_BIOBIPED1, 1.0, 1, 1);
  assert_true(r.peak_joint[1] > 2.5 * r.peak_gearbox[1]);
  assert_true(r.peak_joint[2] > 2.5 * r.peak_gearbox[2]);
}

// the drop starts with the feet at the requested height and the motors holding the posture
static void test_initial_state(void** state) {
  (void)state;
  sprBioBipedParams p = spr_biobiped_default(SPR_BIOBIPED_BSEA);
  p.height = 0.2;
  sprSpec* s = spr_spec_new();
  sprBioBiped bb;
  char err[SPR_ERROR_SIZE];
  assert_int_equal(spr_biobiped_build(s, &p, &bb, err, sizeof err), SPR_OK);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  double lowest = INFINITY;
  for (int c = 0; c < m->ncontact; c++) lowest = fmin(lowest, -d->con_depth[c]);
  assert_near(lowest, 0.2, 1e-12);
  // one pitch sense: the sole's pitch is q_hip + q_knee + q_ankle = -29 deg about -y, i.e. the
  // foot is rotated +29 deg about +y, toe down (closed form from seed 003's three angles)
  int foot = spr_body_id(m, "foot_l");
  double R[9];
  spr_body_pose(m, d, foot, NULL, R);
  assert_near(atan2(-R[6], R[0]) * 180 / M_PI, 29.0, 1e-9);
  spr_data_free(d);
  spr_model_free(m);
  // the flat reading reverses the ankle: q_hip + q_knee - q_ankle = -1 deg, toe 1 deg down
  p.posture = SPR_BIOBIPED_POSTURE_FLAT;
  s = spr_spec_new();
  assert_int_equal(spr_biobiped_build(s, &p, &bb, err, sizeof err), SPR_OK);
  m = fx_compile(s);
  spr_spec_free(s);
  d = fx_data(m);
  spr_body_pose(m, d, spr_body_id(m, "foot_l"), NULL, R);
  assert_near(atan2(-R[6], R[0]) * 180 / M_PI, 1.0, 1e-9);
  // four contacts per foot (two per row), the lowest at the drop height in both readings
  assert_int_equal(m->ncontact, 8);
  lowest = INFINITY;
  for (int c = 0; c < m->ncontact; c++) lowest = fmin(lowest, -d->con_depth[c]);
  assert_near(lowest, 0.2, 1e-12);
  spr_data_free(d);
  spr_model_free(m);
}

static void expect_bad(sprBioBipedParams p, const char* needle) {
  sprSpec* s = spr_spec_new();
  char err[SPR_ERROR_SIZE] = "";
  assert_int_equal(spr_biobiped_build(s, &p, NULL, err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, needle);
  spr_spec_free(s);
}

// the contact options as built: the normal law's row total is the calibrated share whatever the
// point count; the stiction spring is Table I's at every point, or the foot's total split among
// its points. The light-legs set keeps the total mass (arithmetic on the two sets).
static void test_contact_options(void** state) {
  (void)state;
  const int np[2] = {1, 4};
  for (int per = 0; per < 2; per++)
    for (int i = 0; i < 2; i++) {
      sprBioBipedParams p = spr_biobiped_default(SPR_BIOBIPED_STIFF);
      p.sole_points = np[i];
      p.stiction = per ? SPR_BIOBIPED_STICTION_FOOT : SPR_BIOBIPED_STICTION_POINT;
      sprSpec* s = spr_spec_new();
      char err[SPR_ERROR_SIZE];
      assert_int_equal(spr_biobiped_build(s, &p, NULL, err, sizeof err), SPR_OK);
      sprModel* m = fx_compile(s);
      spr_spec_free(s);
      assert_int_equal(m->ncontact, 4 * np[i]); // two feet, two rows
      double k = 0, kt = 0;
      for (int c = 0; c < m->ncontact; c++)
        if (m->con_body[c] == m->con_body[0]) {
          k += m->con_params[c].k;
          kt += m->con_params[c].k_t;
        }
      assert_near(k, 2 * 8e3 * p.contact_share, 1e-9);
      assert_near(kt, per ? 1e4 : 2 * np[i] * 1e4, 1e-9);
      spr_model_free(m);
    }
  sprBioBipedParams a = spr_biobiped_default(SPR_BIOBIPED_STIFF), b = a;
  assert_int_equal(spr_biobiped_segments(&b, SPR_BIOBIPED_SEGMENTS_LIGHT_LEGS), SPR_OK);
  assert_int_equal(b.segments, SPR_BIOBIPED_SEGMENTS_LIGHT_LEGS);
  assert_near(a.m_trunk + 2 * (a.m_thigh + a.m_shank + a.m_foot), b.m_trunk + 2 * (b.m_thigh + b.m_shank + b.m_foot),
              1e-12);
  assert_true(b.m_thigh + b.m_shank + b.m_foot < 0.6 * (a.m_thigh + a.m_shank + a.m_foot));
}

static void test_bad_input(void** state) {
  (void)state;
  sprBioBipedParams p = spr_biobiped_default(SPR_BIOBIPED_BSEA), q;
  q = p;
  q.height = -0.1;
  expect_bad(q, "drop height");
  q = p;
  q.height = 50;
  expect_bad(q, "drop height");
  q = p;
  q.height = NAN;
  expect_bad(q, "drop height");
  q = p;
  q.stiffness_scale = 0;
  expect_bad(q, "stiffness multiplier");
  q = p;
  q.tendon_set = 3;
  expect_bad(q, "tendon set");
  q = p;
  q.variant = (sprBioBipedVariant)7;
  expect_bad(q, "unknown variant");
  q = p;
  q.posture = (sprBioBipedPosture)5;
  expect_bad(q, "posture");
  q = p;
  q.stiction = (sprBioBipedStiction)5;
  expect_bad(q, "stiction");
  q = p;
  q.sole_points = 0;
  expect_bad(q, "sole points");
  assert_int_equal(spr_biobiped_segments(&q, (sprBioBipedSegments)9), SPR_ERR_INVALID);
  sprBioBipedVariant v;
  assert_int_equal(spr_biobiped_variant("bsea", &v), SPR_OK);
  assert_int_equal(v, SPR_BIOBIPED_BSEA);
  assert_int_equal(spr_biobiped_variant("rigid", &v), SPR_ERR_INVALID);
}

// The critical-height search starts each lower trial from the highest trial's fall, recorded
// and moved down (robots/biobiped.c). Against an independent computation: the same bisection
// with every trial dropped from rest by spr_biobiped_drop. The heights must be the same grid
// point (the trials' peaks differ only within the solver's tolerances), for the stiff robot
// (3.7 cm: mostly trials over the limit) and the b-SEA robot (26.7 cm: both kinds)
static void test_critical_height_from_rest(void** state) {
  (void)state;
  const char* be = getenv("SPRUNG_TEST_BACKEND");
  const sprBioBipedVariant vs[2] = {SPR_BIOBIPED_STIFF, SPR_BIOBIPED_BSEA};
  const double limit = 12.0, tol = 0.005;
  for (int k = 0; k < 2; k++) {
    sprBioBipedParams p = spr_biobiped_default(vs[k]);
    if (be && spr_backend_from_name(be, &p.backend) != SPR_OK) fail_msg("SPRUNG_TEST_BACKEND=%s", be);
    char err[SPR_ERROR_SIZE];
    double h = NAN;
    assert_int_equal(spr_biobiped_critical_height(&p, limit, 0.01, 2.0, tol, &h, err, sizeof err), SPR_OK);
    sprDropOptions o = spr_drop_options_default();
    o.stop_above = limit;
    o.stop_after_bounces = 2;
    double lo = 0.01, hi = 2.0;
    sprDropResult r;
    p.height = hi;
    if (spr_biobiped_drop(&p, &o, &r, err, sizeof err) != SPR_OK) fail_msg("%s", err);
    assert_true(r.max_gearbox > limit); // 2 m breaks every robot's gearbox
    int over_seen = 0, under_seen = 0;
    while (hi - lo > tol) {
      p.height = 0.5 * (lo + hi);
      if (spr_biobiped_drop(&p, &o, &r, err, sizeof err) != SPR_OK) fail_msg("%s", err);
      if (r.max_gearbox > limit) {
        hi = p.height;
        over_seen = 1;
      } else {
        lo = p.height;
        under_seen = 1;
      }
    }
    assert_true(over_seen && under_seen);
    assert_true(h == lo);
    assert_in_range(h * 1000, k ? 250 : 30, k ? 290 : 45); // mm: seed 003's robots (regression)
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_hook_stops_the_run),
      cmocka_unit_test(test_stiff_findings),
      cmocka_unit_test(test_bsea_against_stiff),
      cmocka_unit_test(test_stiffness_multiplier),
      cmocka_unit_test(test_calibration_grf),
      cmocka_unit_test(test_initial_state),
      cmocka_unit_test(test_bad_input),
      cmocka_unit_test(test_biobiped1_torques),
      cmocka_unit_test(test_lever_arms),
      cmocka_unit_test(test_contact_options),
      cmocka_unit_test(test_critical_height_from_rest),
  };
  return cmocka_run_group_tests_name("biobiped", tests, NULL, NULL);
}
