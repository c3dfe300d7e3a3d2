/* labels: unit;validation -- sprung tests, test_standard_man.c: the standard man of seed 001 walking
 * and running for 10 s. Motion input tracks the profile to round-off with a closed energy ledger,
 * and the parts of seed 001's findings that hold in sprung's model are asserted against the
 * paper's claims. Where a finding does not hold, sprung's measured value is pinned in
 * test_regression_standard_man.c instead (a regression test: it says what sprung does, not what
 * the paper says); `sprung study seed001` prints the full cross analysis and
 * docs/guide/robots.md explains. Runs shared by several tests are simulated once. The study's
 * 4.2-4.4 verdicts rest on torque input (feedback on the profile): the test_torque_input_*
 * tests run that input briefly and assert the mechanism (the run completes, moves forward and
 * follows its input; each finding's quantity is measured and finite), never a verdict. */
#include <stdlib.h>

#include "sprung/robots/report.h"
#include "sprung/robots/standard_man.h"
#include "standard_man_runs.h"

// motion input: the six revolutes follow the profile exactly (the angles are set from it, the
// accelerations met to round-off by the hybrid-dynamics solve), and the ledger closes
static void test_motion_tracks_to_roundoff(void** state) {
  (void)state;
  const sprWalkResult* w = run(SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_KNEE, SPR_SM_KC);
  const sprWalkResult* r = run(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, SPR_SM_KE);
  const sprWalkResult* a[2] = {w, r};
  for (int i = 0; i < 2; i++) {
    printf("  %s: |qdd - prescribed| <= %.3g rad/s^2, |q - profile| <= %.3g rad; ledger residual %.3g J of %.4g J in\n",
           i ? "running, knee Ke" : "walking, knee Kc", a[i]->tracking_error, a[i]->tracking_angle,
           a[i]->energy.residual, a[i]->energy.work_in);
    assert_true(a[i]->tracking_error < 1e-8);
    assert_true(a[i]->tracking_angle == 0);
    assert_true(fabs(a[i]->energy.residual) < 0.01 * a[i]->energy.work_in);
    assert_int_equal(a[i]->steps, i ? 200000 : 100000); // dt 1e-4 s walking, 5e-5 s running
    assert_near(a[i]->t_end, 10.0, 1e-9);
  }
}

// Finding 4.2: "the best location of the compliant element is in the knee joint as it brings
// greater benefits to the other joints by reducing the peaks due to the impact with the ground".
// Holds in sprung's model in walking at Kc: knee compliance lowers the hip and ankle impact peaks
// by about a third, in torque and in power; hip or ankle compliance lowers the other joints' torque
// peaks less and raises their power peaks. (Running: test_regression_standard_man.c.)
static void test_finding_knee_location_walking(void** state) {
  (void)state;
  const sprWalkResult* r0 = run(SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_NONE, SPR_SM_KA);
  double c[2][3];
  for (int pw = 0; pw < 2; pw++)
    for (int loc = 0; loc < 3; loc++)
      c[pw][loc] = others(run(SPR_GAIT_WALK, SPR_SM_MODEL_I, (sprSmJoint)loc, SPR_SM_KC), r0, (sprSmJoint)loc, pw);
  printf(
      "  walking, Kc: the other joints' impact peaks change, torque hip %+.1f knee %+.1f ankle %+.1f %%, power hip "
      "%+.1f "
      "knee %+.1f ankle %+.1f %%\n",
      c[0][0], c[0][1], c[0][2], c[1][0], c[1][1], c[1][2]);
  for (int pw = 0; pw < 2; pw++) {
    assert_true(c[pw][SPR_SM_KNEE] < 0);
    assert_true(c[pw][SPR_SM_KNEE] < c[pw][SPR_SM_HIP]);
    assert_true(c[pw][SPR_SM_KNEE] < c[pw][SPR_SM_ANKLE]);
  }
}

// Finding 4.3: "the performances of the Model II are inferior respect to the ones of the Model I"
// (walking, Fig. 9: Ka, Kb, Kc). Holds: Model II walks less far in 10 s at each stiffness.
static void test_finding_model_ii_walking(void** state) {
  (void)state;
  const double k[3] = {SPR_SM_KA, SPR_SM_KB, SPR_SM_KC};
  for (int i = 0; i < 3; i++) {
    const sprWalkResult *a = run(SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_KNEE, k[i]),
                        *b = run(SPR_GAIT_WALK, SPR_SM_MODEL_II, SPR_SM_KNEE, k[i]);
    printf("  walking, knee K%c: Model I %.2f m, Model II %.2f m in 10 s\n", 'a' + i, a->distance, b->distance);
    assert_true(b->distance < a->distance);
  }
}

// Finding 4.4's distance: "with a stiffness value of 17,500 N/m [Ke], it can travel a distance of
// about 25 m in 10 s". sprung's runner at Ke covers 25.1 m: within 1 m of the paper's figure.
// (The trend the finding claims, farther as the knee softens, does not hold:
// test_regression_standard_man.c.)
static void test_finding_running_distance_ke(void** state) {
  (void)state;
  const sprWalkResult* e = run(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, SPR_SM_KE);
  printf("  running, Model I, knee Ke: %.2f m in 10 s (seed 001: about 25 m)\n", e->distance);
  assert_true(fabs(e->distance - 25.0) < 1.0);
}

// Torque input, section 4.1: "we included torques input instead of kinematic ones, which generate
// the same kinematic of Figures 3-6 but as output ... we reduced the maximum peak torques in the
// joints". sprung's torque input (the default SPR_SM_TORQUE_PD: the motion input's torques
// low-passed at 12 stride harmonics plus a PD about the profile) walks the whole 10 s, follows
// the input within a few degrees rms (Fig. 8), and its largest joint torque is below motion
// input's. The gains are reported back in the walk's JSON.
static void test_torque_input_pd_walks(void** state) {
  (void)state;
  sprStandardManParams p = spr_standard_man_default();
  sprWalkTorques rec = {0, 0, NULL};
  sprWalkOptions o = spr_walk_options_default();
  o.record = &rec;
  sprWalkResult mo, tq;
  char err[SPR_ERROR_SIZE];
  assert_int_equal(spr_standard_man_walk(&p, &o, &mo, err, sizeof err), SPR_OK);
  p.drive = SPR_SM_TORQUE;
  assert_int_equal(p.torque_mode, SPR_SM_TORQUE_PD);
  o.record = NULL;
  o.replay = &rec;
  assert_int_equal(spr_standard_man_walk(&p, &o, &tq, err, sizeof err), SPR_OK);
  double ma = 0, mb = 0;
  for (int k = 0; k < 3; k++) ma = fmax(ma, mo.peak_torque[k]), mb = fmax(mb, tq.peak_torque[k]);
  printf(
      "  torque input (PD): %s, %.2f s, %.2f m; drift rms hip %.2f knee %.2f ankle %.2f deg; largest joint torque %.0f "
      "N m "
      "(motion input %.0f N m)\n",
      tq.fell ? tq.message : "up", tq.t_end, tq.distance, tq.drift_rms[0] * 180 / M_PI, tq.drift_rms[1] * 180 / M_PI,
      tq.drift_rms[2] * 180 / M_PI, mb, ma);
  assert_false(tq.fell);
  assert_near(tq.t_end, 10.0, 1e-9);
  for (int k = 0; k < 3; k++) assert_true(tq.drift_rms[k] < 5 * M_PI / 180);
  assert_true(mb < ma);
  char js[8192];
  assert_true(spr_walk_json(&p, &tq, js, sizeof js) < sizeof js);
  assert_contains(js, "\"torque_mode\":\"pd\"");
  assert_contains(js, "\"pd_kp\":{\"hip\":500");
  spr_walk_torques_free(&rec);
}

// ---- torque input (study seed001's basis of the 4.2-4.4 verdicts): feedback on the profile
// (SPR_SM_TORQUE_FEEDBACK) with the study's gains, short runs: the mechanism each finding rests
// on works and yields finite numbers. The 10 s runs, every case completing and the distance band
// across the contact stiffness, are in test_sm_feedback.c (slow); the verdicts themselves are the
// study's (`sprung study seed001`), not asserted here.
static const double kFbKp[3] = {5000, 5000, 1500}, kFbKd[3] = {150, 100, 30}; // study seed001's gains
static const double kFbDuration = 2.0;                                        // s: two cycles or more

static sprWalkResult feedback(sprGait g, sprSmModel m, sprSmJoint loc, double k1) {
  sprStandardManParams p = spr_standard_man_default();
  p.gait = g;
  p.model = m;
  p.compliance = isfinite(k1) ? loc : SPR_SM_NONE;
  p.stiffness = k1;
  p.drive = SPR_SM_TORQUE;
  p.torque_mode = SPR_SM_TORQUE_FEEDBACK;
  for (int k = 0; k < 3; k++) p.pd_kp[k] = kFbKp[k], p.pd_kd[k] = kFbKd[k];
  sprWalkOptions o = spr_walk_options_default();
  o.duration = kFbDuration;
  sprWalkResult r;
  char err[SPR_ERROR_SIZE];
  if (spr_standard_man_walk(&p, &o, &r, err, sizeof err) != SPR_OK) fail_msg("%s", err);
  // it completes the run without falling, forward, and follows the profile within 15 deg rms
  if (r.fell) fail_msg("%s", r.message);
  assert_near(r.t_end, kFbDuration, 1e-6);
  assert_true(r.distance > 0.3 * kFbDuration); // forward, not in place (walking ~0.9 m/s, running ~3 m/s)
  // the stance law lets the knee yield from its profile by design (test_sm_feedback.c): 15 deg rms
  for (int k = 0; k < 3; k++) assert_true(r.drift_rms[k] < 15 * M_PI / 180);
  return r;
}

// 4.2 on torque input: the impact peaks each location is compared by (torque and power at the
// other joints, against the rigid run) are measured at counted touchdowns and finite
static void test_torque_input_knee_location_quantities(void** state) {
  (void)state;
  sprWalkResult r0 = feedback(SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_NONE, SPR_SM_KA);
  assert_true(r0.nimpact >= 2);
  for (int loc = 0; loc < 3; loc++) {
    sprWalkResult c = feedback(SPR_GAIT_WALK, SPR_SM_MODEL_I, (sprSmJoint)loc, SPR_SM_KC);
    assert_true(c.nimpact >= 2);
    const double t = others(&c, &r0, (sprSmJoint)loc, 0), pw = others(&c, &r0, (sprSmJoint)loc, 1);
    printf(
        "  torque input, walking, K1 %s Kc: %d touchdowns; other joints' impact peaks %+.1f %% torque, %+.1f %% "
        "power\n",
        spr_sm_joint_name((sprSmJoint)loc), c.nimpact, t, pw);
    assert_true(isfinite(t) && isfinite(pw));
    for (int k = 0; k < 3; k++) assert_true(c.impact_torque[k] > 0 && isfinite(c.impact_power[k]));
    assert_true(c.defl_max - c.defl_min > 0); // K1 works: it deflects
  }
}

// 4.3 on torque input: the distances of Model I and II walking with knee Ka, Kb, Kc are computed
static void test_torque_input_model_ii_quantities(void** state) {
  (void)state;
  const double k[3] = {SPR_SM_KA, SPR_SM_KB, SPR_SM_KC};
  for (int i = 0; i < 3; i++) {
    sprWalkResult a = feedback(SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_KNEE, k[i]),
                  b = feedback(SPR_GAIT_WALK, SPR_SM_MODEL_II, SPR_SM_KNEE, k[i]);
    printf("  torque input, walking %g s, knee K%c: Model I %.2f m, Model II %.2f m\n", kFbDuration, 'a' + i,
           a.distance, b.distance);
    assert_true(isfinite(a.distance) && isfinite(b.distance));
  }
}

// 4.4 on torque input: the runner with knee Kc, Kd, Ke: its distance, the joints' impact torque
// and power and the positive work are computed and finite
static void test_torque_input_running_quantities(void** state) {
  (void)state;
  const double k[3] = {SPR_SM_KC, SPR_SM_KD, SPR_SM_KE};
  for (int i = 0; i < 3; i++) {
    sprWalkResult r = feedback(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, k[i]);
    printf("  torque input, running %g s, knee K%c: %.2f m, impact torque knee %.0f N m, positive work %.0f J\n",
           kFbDuration, 'c' + i, r.distance, r.impact_torque[1], r.work_positive);
    assert_true(r.nimpact >= 1); // the runner's flights are long: a touchdown or two after the first cycle
    for (int j = 0; j < 3; j++) assert_true(r.impact_torque[j] > 0 && isfinite(r.impact_power[j]));
    assert_true(r.work_positive > 0 && isfinite(r.work_positive));
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_motion_tracks_to_roundoff),
      cmocka_unit_test(test_finding_knee_location_walking),
      cmocka_unit_test(test_finding_model_ii_walking),
      cmocka_unit_test(test_finding_running_distance_ke),
      cmocka_unit_test(test_torque_input_pd_walks),
      cmocka_unit_test(test_torque_input_knee_location_quantities),
      cmocka_unit_test(test_torque_input_model_ii_quantities),
      cmocka_unit_test(test_torque_input_running_quantities),
  };
  return cmocka_run_group_tests_name("standard_man", tests, NULL, NULL);
}
