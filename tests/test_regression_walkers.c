/* labels: unit;regression -- sprung tests, test_regression_walkers.c: sprung's own measured values for
 * the walking models of seed 000 and seed 002 where they are not the seed's: the five-step
 * dkappa5 of the three OLASAT cases, and the time at which the seed 002 pendulum of case 3
 * catches up with its moving equilibrium (the seed reports negative quasi-stiffness, sprung's
 * turns positive after it). The published values are quoted beside each pin; what holds is
 * asserted in test_walkers.c. Tolerances as in test_regression_drop.c: 0.1 % (1e-6 absolute
 * floor) on dimensionless values, 0.3 ms on times. Round-off does not move these pins: scaling
 * the OLASAT biped's V0 and the pendulum's theta0 (initial conditions) by 1 + e, e = +-1e-15,
 * 1e-14, 1e-13, +-1e-12, +-3e-12, 1e-11, left dkappa5 unchanged to 9 digits and t_c on the same
 * sample (measured, Release build, x86-64). After an intended change, review the printed values
 * and update the PIN_ constants. */
#include <stdlib.h>

#include "fixtures.h"
#include "sprung/robots/walkers.h"

// sprung's values, measured (Release build, x86-64)
#define PIN_DK5_SINGLE 0.066267     // (dimensionless)
#define PIN_DK5_FIXED 0.0019175     // (dimensionless)
#define PIN_DK5_CONTROLLER 0.022228 // (dimensionless)
#define PIN_TC_CASE3 0.3334         // s

static void pin(const char* what, double now, double pinned, double tol) {
  printf("  %s: %.6g (pinned %.6g +- %.2g)\n", what, now, pinned, tol);
  assert_near(now, pinned, tol);
}

// Seed 000 section 6.2, five steps: dkappa5 = 0.0892 (single spring), 0.0527 (fixed OLASAT,
// a/R = 6 deg) and 0.052 (the offset controller of eq. 26-29). sprung's single spring loses less,
// fixed OLASAT far less, and the controller more than fixed OLASAT.
static void test_seed000_five_steps_dkappa(void** state) {
  (void)state;
  sprOlasatBipedParams p = spr_olasat_biped_default();
  static const char* const names[3] = {"single spring", "fixed OLASAT", "controller"};
  const double pinned[3] = {PIN_DK5_SINGLE, PIN_DK5_FIXED, PIN_DK5_CONTROLLER};
  char err[SPR_ERROR_SIZE], what[64];
  for (int c = 0; c < 3; c++) {
    sprOlasatWalk w;
    assert_int_equal(spr_olasat_biped_walk(&p, (sprOlasatCase)c, 5, NULL, NULL, &w, err, sizeof err), SPR_OK);
    assert_int_equal(w.nsteps, 5);
    snprintf(what, sizeof what, "%s dkappa5", names[c]);
    pin(what, w.dkappa[4], pinned[c], 1e-3 * pinned[c] + 1e-6);
  }
}

// Seed 002 section II, case 3 (a 0.35 rad, 0.5 Hz sine equilibrium): "negative quasi-stiffness
// values ranging from -8580 to -140 N m/rad/kg". sprung's pendulum catches up with the
// equilibrium at t_c; after it the quasi-stiffness is positive. Pinned: t_c, the first sample
// with non-negative quasi-stiffness.
static void test_seed002_case3_catch_up(void** state) {
  (void)state;
  sprPendulumParams p = spr_pendulum_default();
  sprPendulumRun r;
  char err[SPR_ERROR_SIZE];
  assert_int_equal(spr_pendulum_run(&p, (sprPendulumCase)3, &r, err, sizeof err), SPR_OK);
  double tc = NAN;
  for (int i = 1; i < r.n - 1 && isnan(tc); i++)
    if (!isnan(r.kq[i]) && !(r.kq[i] < 0)) tc = r.t[i];
  pin("case 3: t_c (s)", tc, PIN_TC_CASE3, 3e-4);
  spr_pendulum_free(&r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_seed000_five_steps_dkappa),
      cmocka_unit_test(test_seed002_case3_catch_up),
  };
  return cmocka_run_group_tests_name("regression_walkers", tests, NULL, NULL);
}
