/* labels: unit;validation -- sprung tests, test_walkers.c: the walking models of seed 000 (OLASAT
 * stance-phase biped) and seed 002 (impedance pendulum, rocker-foot walker) against the
 * published values and closed forms. Where sprung's value differs from the seed's, this file
 * asserts only what holds and prints both; sprung's own value is pinned in
 * test_regression_walkers.c, and docs/guide/robots.md explains the differences. */
#include <stdlib.h>

#include "fixtures.h"
#include "sprung/analysis/quasi.h"
#include "sprung/robots/walkers.h"

#define DEG (M_PI / 180.0)

// ---------------------------------------------------------------- seed 000, one step (sec. 6.1)

// Case 1 (spring 1 alone) and case 2 (OLASAT, a/R = 6 deg) from the same heel-strike state.
// Seed: the COM velocity jumps by 0.15 vs 0.01 m/s at foot-touch-down, which costs 20 % vs 1 % of
// the kinetic energy. Acceptance: case 2 loses a small fraction of what case 1 loses.
static void test_seed000_single_step(void** state) {
  (void)state;
  sprOlasatBipedParams p = spr_olasat_biped_default();
  const double v[2] = {p.V0 * cos(p.phi0), -p.V0 * sin(p.phi0)};
  sprOlasatStep s1, s2;
  char err[SPR_ERROR_SIZE];
  assert_int_equal(spr_olasat_biped_step(&p, v, INFINITY, NULL, NULL, &s1, err, sizeof err), SPR_OK);
  assert_int_equal(spr_olasat_biped_step(&p, v, p.a_over_R, NULL, NULL, &s2, err, sizeof err), SPR_OK);
  const double l1 = 1 - s1.ke_ftd_after / s1.ke_ftd_before, l2 = 1 - s2.ke_ftd_after / s2.ke_ftd_before;
  const double j1 = s1.v_ftd_before - s1.v_ftd_after, j2 = s2.v_ftd_before - s2.v_ftd_after;
  print_message("seed 000 single step, kinetic energy before heel strike %.4f J (seed 1.125 J: the body alone)\n",
                s1.ke_hs_before);
  print_message("  FTD velocity jump: case 1 %.4f m/s (seed 0.15), case 2 %.4f m/s (seed 0.01)\n", j1, j2);
  print_message("  FTD kinetic energy loss: case 1 %.2f %% (seed 20 %%), case 2 %.2f %% (seed 1 %%); ratio %.3f\n",
                100 * l1, 100 * l2, l2 / l1);
  print_message("  foot angular velocity before FTD: %.3f vs %.3f rad/s; stance %.3f vs %.3f s\n", s1.theta1_dot_ftd,
                s2.theta1_dot_ftd, s1.t_end, s2.t_end);
  assert_true(s1.sustained && s2.sustained);
  assert_true(l2 < 0.1 * l1);          // the acceptance: a small fraction of case 1's loss
  assert_true(l1 > 0.10 && l1 < 0.30); // seed 20 %
  assert_true(l2 < 0.02);              // seed 1 %
  assert_true(j1 > 5 * j2);
  // eq. 24: the FTD loss is 0.5 (m1 d1^2 + m2 l1^2 sin^2 theta2) theta1_dot^2 (point masses)
  const double m1 = p.beta * p.m2, d1 = p.zeta * p.l2, L1 = p.psi * p.l2;
  for (int k = 0; k < 2; k++) {
    const sprOlasatStep* s = k ? &s2 : &s1;
    double eq24 = 0.5 * (m1 * d1 * d1 + p.m2 * L1 * L1 * pow(sin(s->theta2_ftd), 2)) * pow(s->theta1_dot_ftd, 2);
    print_message("  case %d: FTD loss %.6f J, eq. 24 %.6f J\n", k + 1, s->ke_ftd_before - s->ke_ftd_after, eq24);
    assert_rel(s->ke_ftd_before - s->ke_ftd_after, eq24, 1e-4); // the tiny point inertias differ
    assert_true(s->drift < 1e-10);
    assert_true(fabs(s->ledger) < 1e-9);
  }
  // Fig. 16's engagement points in case 2: spring 2 engages (A) before foot-touch-down, lets go (D)
  // before the tendon unloads at midstance (E)
  assert_true(s2.t_A > 0 && s2.t_A < s2.t_ftd && s2.t_D > s2.t_ftd && s2.t_D < s2.t_E);
  assert_near(s2.t_E, s2.t_md, 1e-9);
  assert_true(s2.tau_peak > s1.tau_peak);
}

// ---------------------------------------------------------------- seed 000, five steps (sec. 6.2)

static void test_seed000_five_steps(void** state) {
  (void)state;
  sprOlasatBipedParams p = spr_olasat_biped_default();
  sprOlasatWalk w[3];
  char err[SPR_ERROR_SIZE];
  static const char* const names[3] = {"single spring", "fixed OLASAT", "controller"};
  static const double seed_dk[3] = {0.0892, 0.0527, 0.052};
  for (int c = 0; c < 3; c++) {
    assert_int_equal(spr_olasat_biped_walk(&p, (sprOlasatCase)c, 5, NULL, NULL, &w[c], err, sizeof err), SPR_OK);
    assert_int_equal(w[c].nsteps, 5);
    for (int n = 0; n < 5; n++) assert_true(w[c].step[n].sustained);
    print_message(
        "%-13s dkappa5 %.4f (seed %.4f), mean FTD loss %.2f %%, mean step loss %.2f %% (seed: 8 %% / 0.5 %%), a/R of "
        "step 5 %.2f deg\n",
        names[c], w[c].dkappa[4], seed_dk[c], 100 * w[c].mean_ftd_loss, 100 * w[c].mean_step_loss,
        w[c].step[4].a_over_R / DEG);
  }
  // what holds: the single spring's dkappa5 exceeds OLASAT's (seed 0.0892 vs 0.0527), it loses
  // far more at foot-touch-down (seed 20 % vs 1 %), and its steps get slower (Fig. 17). The sizes
  // of the dkappa5 values differ from the seed's: pinned in test_regression_walkers.c
  assert_true(w[0].dkappa[4] > w[1].dkappa[4]);
  assert_true(w[0].mean_ftd_loss > 10 * w[1].mean_ftd_loss);
  for (int n = 1; n < 5; n++) assert_true(w[0].step[n].t_end > w[0].step[n - 1].t_end);
  // the controller's offsets follow eq. 26-29 and stay between the fixed offset and theta1_hs
  for (int n = 1; n < 5; n++) assert_true(w[2].step[n].a_over_R > 6 * DEG && w[2].step[n].a_over_R < 15 * DEG);
  assert_true(w[2].dkappa[4] < w[0].dkappa[4]);
}

// ---------------------------------------------------------------- seed 000, lossy step transition

// The transition loss f (unpublished in seed 000) acts only between stances: step 1 is the same
// at any f, and the next stance starts with exactly (1 - f) of the kinetic energy (sqrt(1 - f)
// of the speed) it has with the lossless transition. Closed form: scaling every velocity by
// sqrt(1 - f) scales the kinetic energy, a quadratic form in the velocities, by 1 - f.
static void test_seed000_transition_loss(void** state) {
  (void)state;
  const double f = 0.107;
  sprOlasatBipedParams p0 = spr_olasat_biped_default(), pf = p0;
  assert_true(p0.transition_loss == 0); // the default: today's lossless reset
  pf.transition_loss = f;
  char err[SPR_ERROR_SIZE];
  for (int c = 0; c < 3; c++) {
    sprOlasatWalk w0, wf;
    assert_int_equal(spr_olasat_biped_walk(&p0, (sprOlasatCase)c, 2, NULL, NULL, &w0, err, sizeof err), SPR_OK);
    assert_int_equal(spr_olasat_biped_walk(&pf, (sprOlasatCase)c, 2, NULL, NULL, &wf, err, sizeof err), SPR_OK);
    assert_int_equal(w0.nsteps, 2);
    assert_int_equal(wf.nsteps, 2);
    // step 1: no transition yet
    assert_true(wf.step[0].ke_end == w0.step[0].ke_end && wf.step[0].t_end == w0.step[0].t_end);
    // step 2 starts with (1 - f) of the lossless energy, sqrt(1 - f) of its speed, in the same direction
    const sprOlasatStep *a = &w0.step[1], *b = &wf.step[1];
    print_message("case %d: step 2 starts with %.9f J (lossless %.9f J, ratio %.12f; 1 - f = %.12f)\n", c,
                  b->ke_hs_before, a->ke_hs_before, b->ke_hs_before / a->ke_hs_before, 1 - f);
    assert_rel(b->ke_hs_before, (1 - f) * a->ke_hs_before, 1e-12);
    assert_rel(hypot(b->v_start[0], b->v_start[1]), sqrt(1 - f) * hypot(a->v_start[0], a->v_start[1]), 1e-12);
    assert_near(atan2(b->v_start[1], b->v_start[0]), atan2(a->v_start[1], a->v_start[0]), 1e-12);
    // what the transition removed: f of the lossless start energy; nothing without it
    assert_rel(wf.transition_ke, f * a->ke_hs_before, 1e-12);
    assert_true(w0.transition_ke == 0);
    // the body COM speed lost in step 1 is 1 - |v_end| / |v_start|, the same with or without f
    assert_rel(w0.mean_speed_loss * 2 - (1 - hypot(a->v_end[0], a->v_end[1]) / hypot(a->v_start[0], a->v_start[1])),
               1 - hypot(w0.step[0].v_end[0], w0.step[0].v_end[1]) / p0.V0, 1e-9);
  }
  // out of range: an error naming the parameter
  sprOlasatWalk w;
  const double bad[] = {1.0, -0.01, NAN};
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    pf.transition_loss = bad[k];
    err[0] = 0;
    assert_int_equal(spr_olasat_biped_walk(&pf, SPR_OLASAT_FIXED, 2, NULL, NULL, &w, err, sizeof err), SPR_ERR_INVALID);
    assert_contains(err, "transition_loss");
  }
}

// ---------------------------------------------------------------- seed 002, pendulum (sec. II)

static void test_seed002_pendulum(void** state) {
  (void)state;
  sprPendulumParams p = spr_pendulum_default();
  sprPendulumRun r[3];
  char err[SPR_ERROR_SIZE];
  for (int c = 0; c < 3; c++)
    assert_int_equal(spr_pendulum_run(&p, (sprPendulumCase)(c + 1), &r[c], err, sizeof err), SPR_OK);
  // case 1: constant equilibrium: the quasi-stiffness is the controller's 10 N m/rad/kg
  int defined = 0;
  double worst = 0;
  for (int i = 0; i < r[0].n; i++)
    if (!isnan(r[0].kq[i])) {
      defined++;
      worst = fmax(worst, fabs(r[0].kq[i] - 10.0));
    }
  print_message("case 1: quasi-stiffness 10 +- %.2e N m/rad/kg over %d of %d samples; rendered stiffness %.9f\n", worst,
                defined, r[0].n, r[0].stiffness);
  assert_true(defined > r[0].n - 10);
  assert_true(worst < 1e-6);
  assert_near(r[0].stiffness, 10.0, 1e-6);
  // case 2: the passive trajectory as equilibrium: no torque, zero quasi-stiffness
  double kmax = 0;
  for (int i = 0; i < r[1].n; i++)
    if (!isnan(r[1].kq[i])) kmax = fmax(kmax, fabs(r[1].kq[i]));
  print_message("case 2: |tau| <= %.2e N m, |quasi-stiffness| <= %.2e N m/rad/kg, rendered stiffness %.3f\n",
                r[1].tau_max_abs, kmax, r[1].stiffness);
  assert_true(r[1].tau_max_abs < 1e-6);
  assert_true(kmax < 1e-6);
  assert_near(r[1].stiffness, 10.0, 1e-6);
  // case 3: the sine outpaces the pendulum: quasi-stiffness -d tau/d theta = Kp (1 - theta_d_dot /
  // theta_dot) is negative while the equilibrium moves faster than the angle, positive when it
  // moves slower (the closed form's sign, checked at every sample). Seed: negative, -8580 to
  // -140 N m/rad/kg; the seed's range lies inside sprung's negative branch. (sprung's pendulum
  // catches up before 0.5 s and the slope turns positive: pinned in test_regression_walkers.c.)
  const double* t = r[2].t;
  double tc = NAN, neg_min = 0, neg_max = -INFINITY;
  int consistent = 1;
  for (int i = 1; i < r[2].n - 1; i++) {
    if (isnan(r[2].kq[i])) continue;
    double thd = (r[2].theta[i + 1] - r[2].theta[i - 1]) / (t[i + 1] - t[i - 1]);
    double thdd = (r[2].theta_d[i + 1] - r[2].theta_d[i - 1]) / (t[i + 1] - t[i - 1]);
    if (thdd > thd * (1 + 1e-6) && !(r[2].kq[i] < 0)) consistent = 0;
    if (thdd < thd * (1 - 1e-6) && !(r[2].kq[i] > 0)) consistent = 0;
    if (r[2].kq[i] < 0) {
      neg_min = fmin(neg_min, r[2].kq[i]);
      neg_max = fmax(neg_max, r[2].kq[i]);
    } else if (isnan(tc)) {
      tc = t[i];
    }
  }
  print_message(
      "case 3: negative from %.0f to %.2f N m/rad/kg until t = %.3f s, then positive up to %.3f (seed: -8580 to -140 "
      "throughout)\n",
      neg_min, neg_max, tc, r[2].kq_max);
  assert_true(consistent);
  assert_true(neg_min < -8580 && neg_max > -140); // the seed's range lies inside the negative branch
  for (int c = 0; c < 3; c++) spr_pendulum_free(&r[c]);
}

// ---------------------------------------------------------------- seed 002, eq. 1 under both readings

// spr_pendulum_eq1 integrates eq. 1 directly. The restoring reading is the engine's model, so the
// two are independent computations of one trajectory (agreement: RK4 at the same step, the
// engine's 1e-9 point inertia). Under both readings case 1's quasi-stiffness is the controller's
// 10 N m/rad/kg and case 2's torque is zero (seed 002's cases 1 and 2), and along case 3 the
// quasi-stiffness is the closed form Kp (1 - d theta_d / d theta) over each central difference.
static void test_seed002_eq1_readings(void** state) {
  (void)state;
  sprPendulumParams p = spr_pendulum_default();
  char err[SPR_ERROR_SIZE];
  for (int c = 1; c <= 3; c++) {
    sprPendulumRun eng, ode[2];
    assert_int_equal(spr_pendulum_run(&p, (sprPendulumCase)c, &eng, err, sizeof err), SPR_OK);
    for (int r = 0; r < 2; r++)
      assert_int_equal(spr_pendulum_eq1(&p, (sprPendulumCase)c, (sprEq1Reading)r, &ode[r], err, sizeof err), SPR_OK);
    assert_int_equal(ode[0].n, eng.n);
    double dth = 0;
    for (int i = 0; i < eng.n; i++) dth = fmax(dth, fabs(eng.theta[i] - ode[0].theta[i]));
    print_message(
        "case %d: restoring eq. 1 vs the engine: |theta| differs by <= %.2e rad; printed signs end at %.4f rad\n", c,
        dth, ode[1].theta[ode[1].n - 1]);
    assert_true(dth < 1e-8);
    for (int r = 0; r < 2; r++) {
      const sprPendulumRun* q = &ode[r];
      assert_near(q->stiffness, r ? -p.kp : p.kp, 1e-12);
      if (c == 1) assert_true(fabs(q->kq_min - p.kp) < 1e-6 && fabs(q->kq_max - p.kp) < 1e-6);
      if (c == 2) assert_true(q->tau_max_abs < 1e-9);
      if (c == 3)
        for (int i = 1; i < q->n - 1; i++) {
          if (isnan(q->kq[i])) continue;
          double closed = p.kp * (1 - (q->theta_d[i + 1] - q->theta_d[i - 1]) / (q->theta[i + 1] - q->theta[i - 1]));
          assert_true(fabs(q->kq[i] - closed) <= 1e-6 * fmax(1, fabs(closed)));
        }
    }
    spr_pendulum_free(&eng);
    spr_pendulum_free(&ode[0]);
    spr_pendulum_free(&ode[1]);
  }
  sprPendulumRun bad;
  assert_int_equal(spr_pendulum_eq1(&p, SPR_PENDULUM_SINE, (sprEq1Reading)7, &bad, err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, "reading");
}

// ---------------------------------------------------------------- seed 002, rocker-foot walker (sec. III)

typedef struct {
  int n;
  double q[8192], u[8192];
  int rolling[8192];
} Trace;

static void trace_hook(const sprRockerSample* s, void* user) {
  Trace* tr = user;
  if (tr->n >= 8192) return;
  tr->q[tr->n] = -s->theta_ank; // the ankle joint coordinate (shank - foot)
  tr->u[tr->n] = s->u;
  tr->rolling[tr->n] = s->rolling;
  tr->n++;
}

// Acceptance: the gait the search finds is a fixed point of the step map (residual < 1e-8) and
// stable (every eigenvalue of the map's Jacobian inside the unit circle). Then the ankle's
// quasi-stiffness along that stance against seed 002's description.
static void test_seed002_rocker_gait(void** state) {
  (void)state;
  sprRockerParams p = spr_rocker_default();
  const double x0[SPR_ROCKER_NX] = {-0.2, 0.4, 1.0, -0.5};
  sprFixedPointResult r;
  char err[SPR_ERROR_SIZE] = "";
  sprStatus st = spr_rocker_gait(&p, x0, 6, 1e-10, &r, err, sizeof err);
  if (st != SPR_OK) fail_msg("gait search: %s", err);
  print_message(
      "rocker gait: x* = (%.8f, %.8f, %.8f, %.8f), residual %.2e after %d Newton iterations (%d steps simulated)\n",
      r.x[0], r.x[1], r.x[2], r.x[3], r.residual, r.iterations, r.evaluations);
  for (int i = 0; i < SPR_ROCKER_NX; i++)
    print_message("  eigenvalue %d: %+.6f %+.6fi, |.| = %.6f\n", i + 1, r.eig_re[i], r.eig_im[i], r.eig_abs[i]);
  assert_true(r.converged);
  assert_true(r.residual < 1e-8);
  assert_true(r.stable);
  assert_true(r.spectral_radius < 1.0);
  // the gait itself
  Trace* tr = calloc(1, sizeof *tr);
  sprRockerStep s;
  assert_int_equal(spr_rocker_step(&p, r.x, trace_hook, tr, &s, err, sizeof err), SPR_OK);
  double res = 0;
  for (int i = 0; i < SPR_ROCKER_NX; i++) res = fmax(res, fabs(s.x_next[i] - r.x[i]));
  print_message(
      "  step %.3f m in %.3f s (%.3f m/s), foot rolls from %.3f s, heel-strike loss %.3f J, ankle work %.3f J, "
      "trailing ankle lifts at %.3f m/s\n",
      s.step_length, s.t_step, s.speed, s.t_roll, s.ke_loss, s.motor_work, s.trail_lift);
  assert_true(res < 1e-8);
  assert_true(s.trail_lift > 0);
  // quasi-stiffness along stance, per kg (K = -du/dq_ank = du/dtheta_ank)
  double* kq = malloc((size_t)tr->n * sizeof(double));
  spr_quasi_stiffness(tr->q, tr->u, tr->n, 1e-9, kq);
  int heel = 0, heel_zero = 0, roll = 0, roll_pos = 0, near6 = 0;
  double kmax = 0;
  for (int i = 0; i < tr->n; i++) {
    if (isnan(kq[i])) continue;
    double k = kq[i] / p.gain_mass;
    if (!tr->rolling[i]) {
      heel++;
      heel_zero += fabs(k) < 1e-9;
    } else {
      roll++;
      roll_pos += k > 0;
      near6 += fabs(k - 6) < 0.6;
      kmax = fmax(kmax, k);
    }
  }
  print_message(
      "  quasi-stiffness: 0 in %d of %d heel-contact samples; positive in %d of %d rolling samples, up to %.2f N "
      "m/rad/kg; within 10 %% of 6 in %d\n",
      heel_zero, heel, roll_pos, roll, kmax, near6);
  assert_int_equal(heel_zero, heel);   // "about zero after heel strike"
  assert_true(roll_pos > 0.95 * roll); // "then positive" (sprung's stance ends before it turns negative)
  assert_true(near6 < 0.2 * roll);     // "passing 6 N m/rad/kg only briefly"
  free(kq);
  free(tr);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_seed000_single_step),     cmocka_unit_test(test_seed000_five_steps),
      cmocka_unit_test(test_seed000_transition_loss), cmocka_unit_test(test_seed002_pendulum),
      cmocka_unit_test(test_seed002_eq1_readings),    cmocka_unit_test(test_seed002_rocker_gait),
  };
  return cmocka_run_group_tests_name("walkers", tests, NULL, NULL);
}
