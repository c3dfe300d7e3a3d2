/* labels: unit;regression -- sprung tests, test_regression_standard_man.c: sprung's own measured
 * values for the standard man of seed 001 where they are not what the paper reports: the
 * open-loop torque replay that drifts and falls, and the parts of findings 4.2, 4.3 and 4.4 that
 * do not hold in sprung's model. Each test pins what sprung computes today, with the paper's
 * claim quoted beside it, so a change to the model or the integrator that moves these numbers is
 * seen; it does not claim the paper is wrong (docs/guide/robots.md discusses the differences).
 * The parts that hold are validation tests in test_standard_man.c.
 *
 * Tolerances (the runs are deterministic; these absorb compiler and CPU differences, as in
 * test_regression_drop.c): distances 0.1 %; event times 1 ms (10 steps); deflections 20 um.
 * Each pin was checked against round-off: scaling the root's initial velocities (an initial
 * condition, from the step hook's first call) by 1 + e, e = +-1e-15, 1e-14, 1e-13, +-1e-12,
 * +-3e-12, 1e-11 (measured, Release build, x86-64), moved the distances by at most 5.5e-4 m
 * (0.002 %), the fall and drift times by 0.1 ms (one step) and the deflection by less than 1e-6 m. The
 * running impact peaks are not pinned: they move by points (see the finding below), so what is
 * asserted is the finding, with a margin round-off does not cross. After an intended change,
 * review the printed values and update the PIN_ constants below (they are not golden-file
 * values). */
#include <stdlib.h>

#include "sprung/robots/standard_man.h"
#include "standard_man_runs.h"

// sprung's values, measured (Release build, x86-64); the seed's claims are in the tests' comments
#define PIN_T_FALL 0.6562     // s
#define PIN_T_DRIFT 0.3243    // s
#define PIN_KC 27.7313        // m
#define PIN_KD_I 26.4358      // m
#define PIN_KD_II 31.9170     // m
#define PIN_KE 25.0936        // m
#define PIN_DEFL_KE -0.098638 // m

#define DEG (M_PI / 180.0)

// a pinned value: |now - pinned| <= tol, printed either way
static void pin(const char* what, double now, double pinned, double tol) {
  printf("  %s: %.6g (pinned %.6g +- %.2g)\n", what, now, pinned, tol);
  assert_near(now, pinned, tol);
}

// Torque input replayed: the motion input's torques applied open loop (SPR_SM_TORQUE_REPLAY,
// no joint stops; the default PD mode is a validation test in test_standard_man.c). Seed 001 section 4 reports torque
// input that "generate[s] the same kinematic of Figures 3-6 but as output" (Fig. 8), walking at
// about 0.6 m/s. sprung's replay starts on the profile (the half-step velocity start keeps the
// first 50 ms within 1e-3 rad), then drifts away and falls, with a message, when the hips drop.
// Pinned: the fall time and the time the drift passes 5 deg. The replay of an explicit recording
// is the same run to the bit.
static void test_torque_input_drift(void** state) {
  (void)state;
  sprStandardManParams p = spr_standard_man_default();
  p.drive = SPR_SM_TORQUE;
  p.torque_mode = SPR_SM_TORQUE_REPLAY; // open loop, and free joints: no stops
  p.joint_stops = 0;
  sprWalkOptions o = spr_walk_options_default();
  o.duration = 0.05;
  sprWalkResult r;
  char err[SPR_ERROR_SIZE];
  assert_int_equal(spr_standard_man_walk(&p, &o, &r, err, sizeof err), SPR_OK);
  printf("  first 50 ms: drift hip %.2g, knee %.2g, ankle %.2g rad\n", r.drift_max[0], r.drift_max[1], r.drift_max[2]);
  for (int k = 0; k < 3; k++) assert_true(r.drift_max[k] < 1e-3);
  o.duration = 10;
  assert_int_equal(spr_standard_man_walk(&p, &o, &r, err, sizeof err), SPR_OK);
  printf("  10 s asked: %s; 5 deg off after %.3f s; drift rms hip %.1f, knee %.1f, ankle %.1f deg\n", r.message,
         r.t_drift, r.drift_rms[0] / DEG, r.drift_rms[1] / DEG, r.drift_rms[2] / DEG);
  assert_true(r.fell);
  assert_contains(r.message, "the robot fell at t = ");
  pin("fall time (s)", r.t_end, PIN_T_FALL, 1e-3);
  pin("5 deg drift time (s)", r.t_drift, PIN_T_DRIFT, 1e-3);
  assert_true(r.drift_max[1] > 5 * DEG);
  // the torques replayed are the motion input's: a recording given explicitly gives the same run
  sprStandardManParams pm = spr_standard_man_default();
  sprWalkTorques rec = {0, 0, NULL};
  sprWalkOptions om = spr_walk_options_default();
  om.duration = 1.0;
  om.record = &rec;
  sprWalkResult rm, r2;
  assert_int_equal(spr_standard_man_walk(&pm, &om, &rm, err, sizeof err), SPR_OK);
  assert_int_equal(rec.n, 10000);
  o.replay = &rec;
  assert_int_equal(spr_standard_man_walk(&p, &o, &r2, err, sizeof err), SPR_OK);
  assert_near(r2.t_end, r.t_end, 0);
  assert_near(r2.distance, r.distance, 0);
  spr_walk_torques_free(&rec);
}

// Finding 4.2 in running. Seed 001: "the best location of the compliant element is in the knee
// joint as it brings greater benefits to the other joints by reducing the peaks due to the impact
// with the ground". In sprung's running at Kc, ankle compliance lowers the hip and knee torque
// peaks more than knee compliance lowers the hip and ankle ones (the same at dt 5e-5 and
// 2.5e-5 s and at a third and three times the contact stiffness; at dt 1e-4 s the bouncing
// runner's peaks are not converged). Asserted: that finding, as the mean change of the other two
// joints' peaks against the rigid runner, with margins round-off does not cross.
// These peaks (the largest values in 50 ms windows after touchdowns) are sensitive to round-off:
// scaling every evaluation's accelerations by 1 + 2e-16, 4e-16 or 1e-15 moved the knee-compliant
// power peaks by 0.004, 0.06 and 8.5 points (measured). Fusing the fixed links into their parents
// (a change of the dynamics' round-off only: accelerations agree to 5e-15) moved them as far: the
// rigid runner's ankle peak by 10 %, the ankle-compliant torques from -58.8 to -48.9 %. Measured
// (Release, x86-64), knee-compliant / ankle-compliant torques, %: before fusion -32.8 / -58.8 at dt
// 5e-5 s and -39.6 / -55.5 at 2.5e-5 s; after fusion -34.5 / -48.9 and -46.2 / -56.4 (the ankle's
// lead over the knee 10.2 .. 26.0 points); powers after fusion -37.7 / -41.6. The thresholds sit
// outside every one of those values by at least 5 points: what round-off does not cross is the
// finding's sign and rough size, not its digits (a per-touchdown median would be steadier than
// the maximum; the analysis reports the maximum).
static void test_finding_knee_location_running(void** state) {
  (void)state;
  const sprWalkResult* r0 = run(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_NONE, SPR_SM_KA);
  const sprWalkResult* knee = run(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, SPR_SM_KC);
  const sprWalkResult* ankle = run(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_ANKLE, SPR_SM_KC);
  double ktq = others(knee, r0, SPR_SM_KNEE, 0), atq = others(ankle, r0, SPR_SM_ANKLE, 0);
  double kpw = others(knee, r0, SPR_SM_KNEE, 1), apw = others(ankle, r0, SPR_SM_ANKLE, 1);
  printf(
      "  running Kc, the other joints' impact peaks against the rigid runner: knee compliant torque %.3f %%, power "
      "%.3f %%; ankle compliant torque %.3f %%, power %.3f %%\n",
      ktq, kpw, atq, apw);
  // knee compliance lowers the hip and ankle torque peaks by more than 25 % (observed 32.8 .. 46.2 %)
  assert_true(ktq < -25);
  // ankle compliance lowers the hip and knee torque peaks by more than 40 % (observed 48.9 .. 58.8 %)
  assert_true(atq < -40);
  // ... which is more than knee compliance does, by over 5 points (observed 10.2 .. 26.0)
  assert_true(atq < ktq - 5);
  // both lower the other joints' power peaks by more than 20 % (observed 33.9 .. 37.7 % and 41.6 .. 47.4 %)
  assert_true(kpw < -20);
  assert_true(apw < -20);
}

// Finding 4.3 beyond Fig. 9. Seed 001: "the performances of the Model II are inferior respect to
// the ones of the Model I" (shown for walking). sprung's runner with a soft knee (Kd) goes further
// as Model II (the same at dt 2.5e-5 s). Pinned: both distances in 10 s.
static void test_finding_model_ii_running(void** state) {
  (void)state;
  pin("running, knee Kd, Model I: distance in 10 s (m)",
      run(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, SPR_SM_KD)->distance, PIN_KD_I, 1e-3 * PIN_KD_I);
  pin("running, knee Kd, Model II: distance in 10 s (m)",
      run(SPR_GAIT_RUN, SPR_SM_MODEL_II, SPR_SM_KNEE, SPR_SM_KD)->distance, PIN_KD_II, 1e-3 * PIN_KD_II);
}

// Finding 4.4. Seed 001: "a lower stiffness allows the robot to go further": the running distance
// in 10 s rises from Kc to Kd by "about 54 %" and by less than 5 % more to Ke. In sprung's model
// the distance falls as the knee softens (the same at dt 2.5e-5 s and at a third and three times
// the contact stiffness); at Ke the spring K1 compresses by up to 10 cm and the hips run lower.
// Pinned: the three distances and K1's largest compression at Ke.
static void test_finding_running_knee_stiffness(void** state) {
  (void)state;
  const sprWalkResult *c = run(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, SPR_SM_KC),
                      *d = run(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, SPR_SM_KD),
                      *e = run(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, SPR_SM_KE);
  pin("running, knee Kc: distance (m)", c->distance, PIN_KC, 1e-3 * PIN_KC);
  pin("running, knee Kd: distance (m)", d->distance, PIN_KD_I, 1e-3 * PIN_KD_I);
  pin("running, knee Ke: distance (m)", e->distance, PIN_KE, 1e-3 * PIN_KE);
  pin("running, knee Ke: K1 deflection minimum (m)", e->defl_min, PIN_DEFL_KE, 2e-5);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_torque_input_drift),
      cmocka_unit_test(test_finding_knee_location_running),
      cmocka_unit_test(test_finding_model_ii_running),
      cmocka_unit_test(test_finding_running_knee_stiffness),
  };
  return cmocka_run_group_tests_name("regression_standard_man", tests, NULL, NULL);
}
