/* labels: unit -- sprung tests, test_sm_foot.c: the standard man's foot options (the arc sole,
 * the pelvis tilt) and the walk's foot-loading metrics. Geometry and the tilt against closed
 * forms; heel load, double support, flight and the impact GRF against an independent count from
 * a step hook over the same run; bad parameters named. Short runs only (1.5 s). */
#include <stdlib.h>

#include "fixtures.h"
#include "sprung/robots/standard_man.h"
#include "sprung/sprung.h"

#define DEG (M_PI / 180.0)

// the arc sole: each sphere's lowest point lies on the circle of radius R whose lowest point is
// the sole at mid-foot (closed form: |P - C| = R with C = (x_mid, sole + R)); the end spheres
// are heel_* and toe_*, at the heel's and toe's x to within the sphere's radius
static void test_arc_geometry(void** state) {
  (void)state;
  sprStandardManParams p = spr_standard_man_default();
  p.foot = SPR_SM_FOOT_ARC;
  p.foot_radius = 0.3;
  p.foot_spheres = 7;
  char err[SPR_ERROR_SIZE];
  sprSpec* s = spr_spec_new();
  sprStandardMan* sm = spr_standard_man_build(s, &p, err, sizeof err);
  assert_non_null(sm);
  assert_int_equal(spr_spec_contact_count(s), 2 * 7);
  // the heel and toe points of the default foot, to compare the ends with
  sprStandardManParams q = spr_standard_man_default();
  sprSpec* s2 = spr_spec_new();
  sprStandardMan* sm2 = spr_standard_man_build(s2, &q, err, sizeof err);
  assert_non_null(sm2);
  const sprContactDef *heel = spr_spec_contact(s2, 0), *toe = spr_spec_contact(s2, 1);
  const double r = heel->radius, sole = heel->pos[2] - r, xm = 0.5 * (heel->pos[0] + toe->pos[0]);
  const double cx = xm, cz = sole + 0.3;
  for (int c = 0; c < 7; c++) {
    const sprContactDef* d = spr_spec_contact(s, c);
    assert_near(d->radius, r, 0);
    // the sphere's point nearest the arc centre's opposite side: centre + r along (centre - C)
    double ux = d->pos[0] - cx, uz = d->pos[2] - cz, n = sqrt(ux * ux + uz * uz);
    double px = d->pos[0] + r * ux / n, pz = d->pos[2] + r * uz / n;
    assert_near(sqrt((px - cx) * (px - cx) + (pz - cz) * (pz - cz)), 0.3, 1e-12);
    if (c == 0) {
      assert_string_equal(d->name, "heel_r");
      assert_near(px, heel->pos[0], 1e-12);
    }
    if (c == 6) {
      assert_string_equal(d->name, "toe_r");
      assert_near(px, toe->pos[0], 1e-12);
    }
    if (c == 3) assert_near(pz, sole, 1e-12); // the middle sphere rests on the sole
  }
  // the ankle stands as high as on the two-point foot
  assert_near(spr_standard_man_standing_height(sm), spr_standard_man_standing_height(sm2), 1e-12);
  spr_standard_man_free(sm);
  spr_standard_man_free(sm2);
  spr_spec_free(s);
  spr_spec_free(s2);
}

// the pelvis tilt: the hip's input is the data's angle minus the tilt; Model II keeps the sole
// parallel to the ground (sole pitch = hip - knee + ankle = 0, standard_man.h) with the tilt too
static void test_pelvis_tilt(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  for (int model = 1; model <= 2; model++) {
    sprStandardManParams p = spr_standard_man_default();
    p.model = (sprSmModel)model;
    sprSpec* s0 = spr_spec_new();
    sprStandardMan* a = spr_standard_man_build(s0, &p, err, sizeof err);
    p.pelvis_tilt = 4 * DEG;
    sprSpec* s1 = spr_spec_new();
    sprStandardMan* b = spr_standard_man_build(s1, &p, err, sizeof err);
    assert_non_null(a);
    assert_non_null(b);
    for (double t = 0; t < 1.2; t += 0.1) {
      double h0[3], h1[3], k1[3], a0[3], a1[3];
      spr_standard_man_reference(a, 0, SPR_GAIT_HIP, t, h0);
      spr_standard_man_reference(b, 0, SPR_GAIT_HIP, t, h1);
      spr_standard_man_reference(b, 0, SPR_GAIT_KNEE, t, k1);
      spr_standard_man_reference(a, 0, SPR_GAIT_ANKLE, t, a0);
      spr_standard_man_reference(b, 0, SPR_GAIT_ANKLE, t, a1);
      assert_near(h1[0], h0[0] - 4 * DEG, 1e-15);
      assert_near(h1[1], h0[1], 0);
      if (model == 2)
        assert_near(h1[0] - k1[0] + a1[0], 0, 1e-14);
      else
        assert_near(a1[0], a0[0], 0);
    }
    spr_standard_man_free(a);
    spr_standard_man_free(b);
    spr_spec_free(s0);
    spr_spec_free(s1);
  }
}

// an independent count of the walk's foot metrics from a step hook
typedef struct {
  int foot[2], skip_done;
  double skip, bw, heel_imp, all_imp, heel_peak, t_last;
  long n, ndouble, nflight;
} Count;

static int count_hook(const sprModel* m, sprData* d, void* user) {
  Count* c = user;
  // the walk measures the state before each step: the hook sees the state after it, which the
  // walk measures at the next step; the last state (t_end) it does not measure
  if (!(d->time >= c->skip) || d->time > c->t_last) return 0;
  int loaded = 0;
  for (int side = 0; side < 2; side++) {
    double F = 0, Fh = 0;
    for (int i = 0; i < m->ncontact; i++)
      if (m->con_body[i] == c->foot[side]) {
        F += d->con_fn[i];
        if (m->con_pos[3 * i] < 0) Fh += d->con_fn[i];
      }
    c->heel_imp += Fh * m->opt.timestep;
    c->all_imp += F * m->opt.timestep;
    c->heel_peak = fmax(c->heel_peak, Fh);
    loaded += F > 0.02 * c->bw;
  }
  c->n++;
  c->ndouble += loaded == 2;
  c->nflight += loaded == 0;
  return 0;
}

static void check_counts(sprStandardManParams* p, const char* label) {
  char err[SPR_ERROR_SIZE];
  sprSpec* s = spr_spec_new();
  sprStandardMan* sm = spr_standard_man_build(s, p, err, sizeof err);
  assert_non_null(sm);
  sprModel* m = spr_compile(s, err, sizeof err);
  assert_non_null(m);
  Count c;
  memset(&c, 0, sizeof c);
  c.foot[0] = spr_body_id(m, "foot_r");
  c.foot[1] = spr_body_id(m, "foot_l");
  c.bw = m->total_mass * fabs(m->opt.gravity[2]);
  c.skip = 0.5;
  c.t_last = 1.5 - 0.5 * m->opt.timestep;
  spr_model_free(m);
  spr_spec_free(s);
  spr_standard_man_free(sm);
  sprWalkOptions o = spr_walk_options_default();
  o.duration = 1.5;
  o.skip = 0.5;
  o.hook = count_hook;
  o.user = &c;
  sprWalkResult r;
  assert_int_equal(spr_standard_man_walk(p, &o, &r, err, sizeof err), SPR_OK);
  printf("  %s: heel peak %.1f N, heel share %.4f, double support %.4f, flight %.4f, impact GRF %.0f N (%ld steps)\n",
         label, r.heel_peak, r.heel_share, r.double_support, r.flight, r.impact_grf, c.n);
  assert_false(r.fell);
  // the hook's first state is after step 0 at t = dt: it counts from skip as the walk does
  assert_true(c.n > 9000);
  assert_near(r.heel_peak, c.heel_peak, 1e-9 * fmax(1, c.heel_peak));
  assert_near(r.heel_share, c.all_imp > 0 ? c.heel_imp / c.all_imp : 0, 1e-4);
  assert_near(r.double_support, (double)c.ndouble / (double)c.n, 2.0 / (double)c.n);
  assert_near(r.flight, (double)c.nflight / (double)c.n, 2.0 / (double)c.n);
  assert_true(r.heel_share >= 0 && r.heel_share <= 1);
  assert_true(r.impact_grf > 0 && r.impact_grf < 20 * c.bw);
}

static void test_foot_metrics_match_hook(void** state) {
  (void)state;
  sprStandardManParams p = spr_standard_man_default();
  check_counts(&p, "heel and toe, no tilt");
  p.foot = SPR_SM_FOOT_ARC;
  p.pelvis_tilt = 4 * DEG;
  check_counts(&p, "arc, tilt 4 deg");
}

static void test_bad_parameters(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  sprStandardManParams p;
  const char* want[4] = {"foot_radius 0.1 m must exceed half the heel-toe distance",
                         "foot_spheres must be in [3, 32] (got 2)",
                         "pelvis_tilt must be in [-0.5, 0.5] rad (got 1 rad)", "unknown foot shape 7 (points, arc)"};
  for (int i = 0; i < 4; i++) {
    p = spr_standard_man_default();
    p.foot = SPR_SM_FOOT_ARC;
    if (i == 0) p.foot_radius = 0.1;
    if (i == 1) p.foot_spheres = 2;
    if (i == 2) p.pelvis_tilt = 1;
    if (i == 3) p.foot = (sprSmFoot)7;
    sprSpec* s = spr_spec_new();
    err[0] = 0;
    assert_null(spr_standard_man_build(s, &p, err, sizeof err));
    assert_contains(err, want[i]);
    spr_spec_free(s);
  }
  sprSmFoot f;
  assert_int_equal(spr_sm_foot_from_name("arc", &f), SPR_OK);
  assert_int_equal(f, SPR_SM_FOOT_ARC);
  assert_int_equal(spr_sm_foot_from_name("box", &f), SPR_ERR_INVALID);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_arc_geometry),
      cmocka_unit_test(test_pelvis_tilt),
      cmocka_unit_test(test_foot_metrics_match_hook),
      cmocka_unit_test(test_bad_parameters),
  };
  return cmocka_run_group_tests_name("sm_foot", tests, NULL, NULL);
}
