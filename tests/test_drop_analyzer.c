/* labels: unit;validation -- sprung tests, test_drop_analyzer.c: the drop analyzer
 * (analysis/drop.c) against the closed form of a mass bouncing on a linear spring.
 *
 * A 1 kg mass on a vertical guide falls from h onto a point contact with a linear, undamped
 * spring k (Kelvin-Voigt, c = 0, no friction). Each landing is half a period of the shifted
 * oscillator x(t) = x_s + A sin(w t - phi) (x the penetration, x_s = m g / k, w = sqrt(k / m),
 * A = sqrt(x_s^2 + (v0 / w)^2), v0 = sqrt(2 g h)), and every bounce is the same:
 *   peak force            k (x_s + A)
 *   stance (force > f_on)  (pi + 2 asin((x_s - x_on) / A)) / w,   x_on = f_on / k
 *   flight                 2 v0 / g + 2 (asin(x_s / A) - asin((x_s - x_on) / A)) / w
 * with the analyzer's threshold f_on = 5 % of the weight. The integration (dopri5 at rtol 1e-10)
 * is exact to far below these tolerances; what is tested is the analyzer's timing and peaks
 * between output times at a coarse 1 ms output period (a stance is 33 ms): the sampled maximum
 * alone would be up to 0.1 % low and a linear crossing from the last sample before the touch up
 * to 1 ms early. The analyzer's own error budget: the touch and release times come from the
 * lowest point's height interpolated linearly between outputs, off by at most g dt^2 / (8 v0) =
 * 1.2 us each at dt = 1 ms, so a stance or flight (two crossings) within 5 us; the peak from a
 * parabola through three outputs, within 1e-5 of the closed form; the same at uneven intervals. */
#include "fixtures.h"
#include "sprung/analysis/drop.h"

static const double kM = 1.0, kKs = 1e4, kH = 0.05, kG = 9.81;

static sprModel* bouncer(double dt) {
  sprSpec* s = spr_spec_new();
  sprBodyDef b = fx_body("mass", kM, 0, 0, 0, 1e-3);
  spr_spec_add_body(s, &b);
  sprRootDef r = spr_root_def_default();
  r.type = SPR_ROOT_SLIDER;
  r.pos[2] = kH;
  assert_int_equal(spr_spec_set_root(s, &r), SPR_OK);
  sprContactDef c = spr_contact_def_default();
  c.body = 0;
  c.params.normal = SPR_NORMAL_KELVIN_VOIGT;
  c.params.k = kKs;
  c.params.c = 0;
  c.params.friction = SPR_FRICTION_NONE;
  assert_true(spr_spec_add_contact(s, &c) >= 0);
  sprOptions o = spr_spec_options(s);
  o.gravity[2] = -kG;
  o.timestep = dt;
  o.integrator = SPR_INTEGRATOR_DOPRI5;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  assert_int_equal(spr_spec_set_options(s, &o), SPR_OK);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  return m;
}

// uneven: the analyzer is fed at alternating 0.6 ms and 1.4 ms intervals (spr_integrate_to), as
// a run with event-shortened steps would feed it
static void bounce_closed_form(int uneven) {
  const double w = sqrt(kKs / kM), xs = kM * kG / kKs, v0 = sqrt(2 * kG * kH), A = sqrt(xs * xs + v0 * v0 / (w * w));
  const double xon = 0.05 * kM * kG / kKs;
  const double peak = kKs * (xs + A), stance = (M_PI + 2 * asin((xs - xon) / A)) / w;
  const double flight = 2 * v0 / kG + 2 * (asin(xs / A) - asin((xs - xon) / A)) / w;
  const double t_first = sqrt(2 * kH / kG) + (asin(xs / A) - asin((xs - xon) / A)) / w;
  char err[SPR_ERROR_SIZE];
  sprModel* m = bouncer(1e-3);
  sprData* d = fx_data(m);
  sprDropAnalyzer* a = spr_drop_analyzer_new(m, NULL, 0, err, sizeof err);
  assert_non_null(a);
  spr_drop_analyzer_step(a, m, d);
  for (int i = 0; d->time < 1.0; i++) {
    if (uneven)
      assert_int_equal(spr_integrate_to(m, d, d->time + (i % 2 ? 1.4e-3 : 0.6e-3)), SPR_OK);
    else
      assert_int_equal(spr_step(m, d), SPR_OK);
    spr_drop_analyzer_step(a, m, d);
  }
  sprDropResult r;
  spr_drop_analyzer_finish(a, m, d, &r);
  print_message("closed form: peak %.6f N, stance %.7f s, flight %.7f s; first touchdown %.7f s\n", peak, stance,
                flight, t_first);
  assert_true(r.nbounce >= 3);
  assert_near(r.t_first_touchdown, t_first, 2.5e-6);
  for (int i = 0; i < r.nbounce - 1; i++) {
    const sprDropBounce* b = &r.bounce[i];
    print_message("bounce %d: peak %.6f N, stance %.7f s, flight %.7f s\n", i + 1, b->peak_grf,
                  b->t_liftoff - b->t_touchdown, b->flight_time);
    assert_near(b->peak_grf, peak, 1e-5 * peak);
    assert_near(b->t_liftoff - b->t_touchdown, stance, 5e-6);
    assert_near(b->flight_time, flight, 5e-6);
  }
  assert_near(r.peak_grf, peak, 1e-5 * peak);
  spr_drop_analyzer_free(a);
  spr_data_free(d);
  spr_model_free(m);
}

static void test_bounce_closed_form(void** state) {
  (void)state;
  bounce_closed_form(0);
}

static void test_bounce_uneven_outputs(void** state) {
  (void)state;
  bounce_closed_form(1);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_bounce_closed_form),
                                     cmocka_unit_test(test_bounce_uneven_outputs)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
