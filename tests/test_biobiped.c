/* labels: validation;unit -- sprung tests, test_biobiped.c: the BioBiped drop robots against
 * seed 003's findings (section III) and Table II (validation), and the builder's initial state and
 * bad input (unit). Findings that do not hold in sprung's model are not asserted here; the study
 * prints them and models/robots/README.md says why. The calibration's own residual is pinned in
 * test_regression_drop.c. */
#include <stdlib.h>

#include "fixtures.h"
#include "sprung/models/robots.h"

static sprDropResult drop(sprBioBipedVariant v, double h, double scale, int set) {
  sprBioBipedParams p = spr_biobiped_default(v);
  p.height = h;
  p.stiffness_scale = scale;
  p.tendon_set = set;
  sprDropResult r;
  char err[512];
  if (spr_biobiped_drop(&p, NULL, &r, err, sizeof err) != SPR_OK) fail_msg("%s", err);
  return r;
}

static const double H[3] = {0.05, 0.10, 0.15};

// Finding 1 (stiff robot): energy restitution falls as the height rises; one bounce; gearbox
// peaks ankle > knee > hip (Table II)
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
    print_message("stiff robot, %.0f cm: peak GRF (one leg) %.2f N, Table II %.2f N (%+.2f %%)\n", 100 * H[i], r.peak_grf_leg,
                  grf[i], 100 * eg);
    assert_true(fabs(eg) < 0.05);
  }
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
  char err[512];
  assert_int_equal(spr_biobiped_build(s, &p, &bb, err, sizeof err), SPR_OK);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  double lowest = INFINITY;
  for (int c = 0; c < m->ncontact; c++) lowest = fmin(lowest, -d->con_depth[c]);
  assert_near(lowest, 0.2, 1e-12);
  // the sole is within 1 degree of level: q_hip + q_knee - q_ankle = -1 deg about -y, i.e. the
  // foot is rotated +1 deg about +y, toe 1 deg down
  int foot = spr_body_id(m, "foot_l");
  double R[9];
  spr_body_pose(m, d, foot, NULL, R);
  assert_near(atan2(-R[6], R[0]) * 180 / M_PI, 1.0, 1e-9);
  spr_data_free(d);
  spr_model_free(m);
}

static void expect_bad(sprBioBipedParams p, const char* needle) {
  sprSpec* s = spr_spec_new();
  char err[512] = "";
  assert_int_equal(spr_biobiped_build(s, &p, NULL, err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, needle);
  spr_spec_free(s);
}

static void test_bad_input(void** state) {
  (void)state;
  sprBioBipedParams p = spr_biobiped_default(SPR_BIOBIPED_BSEA), q;
  q = p; q.height = -0.1; expect_bad(q, "drop height");
  q = p; q.height = 50; expect_bad(q, "drop height");
  q = p; q.height = NAN; expect_bad(q, "drop height");
  q = p; q.stiffness_scale = 0; expect_bad(q, "stiffness multiplier");
  q = p; q.tendon_set = 3; expect_bad(q, "tendon set");
  q = p; q.variant = (sprBioBipedVariant)7; expect_bad(q, "unknown variant");
  sprBioBipedVariant v;
  assert_int_equal(spr_biobiped_variant("bsea", &v), SPR_OK);
  assert_int_equal(v, SPR_BIOBIPED_BSEA);
  assert_int_equal(spr_biobiped_variant("rigid", &v), SPR_ERR_INVALID);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_stiff_findings),     cmocka_unit_test(test_bsea_against_stiff),
      cmocka_unit_test(test_stiffness_multiplier), cmocka_unit_test(test_calibration_grf),
      cmocka_unit_test(test_initial_state),      cmocka_unit_test(test_bad_input),
      cmocka_unit_test(test_biobiped1_torques),
  };
  return cmocka_run_group_tests_name("biobiped", tests, NULL, NULL);
}
