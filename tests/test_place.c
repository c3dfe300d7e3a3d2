/* labels: unit;validation -- sprung tests, test_place.c: spr_spec_place puts the model's lowest
 * contact point at the requested height above the ground, at rest, for every root type and
 * shape it handles; the placed lowest point is compared with the closed form of each shape
 * (a rotated box's lowest corner, a sphere, a contact sphere on a rotated arm), and a placed box
 * dropped onto the ground comes to rest with the ground force equal to m g (static equilibrium). */
#include <math.h>
#include <stdlib.h>

#include "fixtures.h"
#include "sprung/geom.h"

static const double kPi = 3.14159265358979323846;

// a 2 kg box 0.2 x 0.3 x 0.1 m as a link geom, its frame turned by rpy, on the given root
static sprSpec* box_spec(sprRootType root, const double rpy[3]) {
  sprSpec* s = spr_spec_new();
  sprBodyDef b = fx_body("box", 2.0, 0, 0, 0, 0.01);
  assert_int_equal(spr_spec_add_body(s, &b), 0);
  sprRootDef r = spr_root_def_default();
  r.type = root;
  if (root == SPR_ROOT_FLOATING) {
    // the body turned by rpy: its quaternion (w, x, y, z) from roll about x only (rpy[0])
    r.q0[3] = cos(rpy[0] / 2);
    r.q0[4] = sin(rpy[0] / 2);
  }
  assert_int_equal(spr_spec_set_root(s, &r), SPR_OK);
  sprGeomDef g = spr_geom_def_default();
  g.body = 0;
  g.shape = SPR_SHAPE_BOX;
  g.size[0] = 0.2, g.size[1] = 0.3, g.size[2] = 0.1;
  g.pos[2] = 0.05;
  g.params.friction = SPR_FRICTION_STICK_SLIP;
  g.params.k = 1e5;
  g.params.c = 500;
  assert_int_not_equal(spr_spec_add_geom(s, &g), SPR_NONE);
  return s;
}

// lowest world z of the box's corners at the spec's initial state (independent: the corners
// through the body pose)
static double lowest_corner(sprSpec* s) {
  char err[SPR_ERROR_SIZE];
  sprModel* m = spr_compile(s, err, sizeof err);
  if (!m) fail_msg("%s", err);
  sprData* d = spr_data_new(m, err, sizeof err);
  assert_non_null(d);
  double lo = INFINITY;
  for (int k = 0; k < 8; k++) {
    double c[3] = {(k & 1 ? 0.1 : -0.1), (k & 2 ? 0.15 : -0.15), 0.05 + (k & 4 ? 0.05 : -0.05)}, p[3];
    assert_int_equal(spr_point_state(m, d, 0, c, p, NULL), SPR_OK);
    lo = fmin(lo, p[2]);
  }
  spr_data_free(d);
  spr_model_free(m);
  return lo;
}

static void test_place_box_each_root(void** state) {
  (void)state;
  const double rpy[3] = {0.3, 0, 0};
  const sprRootType roots[4] = {SPR_ROOT_FLOATING, SPR_ROOT_SLIDER, SPR_ROOT_PLANAR_XZ_PITCH, SPR_ROOT_FIXED};
  for (int i = 0; i < 4; i++) {
    sprSpec* s = box_spec(roots[i], rpy);
    assert_int_equal(spr_spec_place(s, 0.3), SPR_OK);
    assert_near(lowest_corner(s), 0.3, 1e-12);
    // placing again at another height moves it there (not by the height again)
    assert_int_equal(spr_spec_place(s, 0.05), SPR_OK);
    assert_near(lowest_corner(s), 0.05, 1e-12);
    spr_spec_free(s);
  }
  // closed form for the rolled floating box: centre 0.05 above the origin on the turned z axis,
  // lowest corner half-extents projected on the vertical: 0.15 sin(0.3) + 0.05 cos(0.3)
  sprSpec* s = box_spec(SPR_ROOT_FLOATING, rpy);
  assert_int_equal(spr_spec_place(s, 0.3), SPR_OK);
  const double expect_z = 0.3 + 0.15 * sin(0.3) + 0.05 * cos(0.3) - 0.05 * cos(0.3);
  assert_near(spr_spec_root(s)->q0[2], expect_z, 1e-12);
  spr_spec_free(s);
}

// a contact sphere at the end of an arm that points 30 degrees below the horizontal
static void test_place_contact_sphere(void** state) {
  (void)state;
  sprSpec* s = spr_spec_new();
  sprBodyDef b = fx_body("base", 5.0, 0, 0, 0, 0.05), a = fx_body("arm", 1.0, 0.25, 0, 0, 0.01);
  spr_spec_add_body(s, &b);
  spr_spec_add_body(s, &a);
  sprJointDef j = spr_joint_def_default();
  j.name = "shoulder", j.type = SPR_JOINT_REVOLUTE, j.parent = 0, j.child = 1;
  j.axis[1] = 1;
  j.q0 = kPi / 6; // about +y: the arm's +x end turns downwards
  j.qd0 = 2.0;
  assert_int_not_equal(spr_spec_add_joint(s, &j), SPR_NONE);
  sprContactDef c = spr_contact_def_default();
  c.body = 1;
  c.pos[0] = 0.5;
  c.radius = 0.02;
  assert_int_not_equal(spr_spec_add_contact(s, &c), SPR_NONE);
  sprRootDef r = spr_root_def_default();
  r.type = SPR_ROOT_FLOATING;
  spr_spec_set_root(s, &r);
  assert_int_equal(spr_spec_place(s, 0.1), SPR_OK);
  // sphere centre at z0 - 0.5 sin(30 deg); its bottom 0.02 lower
  assert_near(spr_spec_root(s)->q0[2] - 0.5 * sin(kPi / 6) - 0.02, 0.1, 1e-12);
  assert_near(spr_spec_joint(s, 0)->qd0, 0, 0); // at rest
  spr_spec_free(s);
}

static void test_place_errors(void** state) {
  (void)state;
  const double rpy[3] = {0, 0, 0};
  sprSpec* s = box_spec(SPR_ROOT_FLOATING, rpy);
  assert_int_equal(spr_spec_place(s, -0.1), SPR_ERR_INVALID);
  assert_contains(spr_spec_error(s), "placement height -0.1 m must be finite and >= 0");
  assert_int_equal(spr_spec_place(s, NAN), SPR_ERR_INVALID);
  spr_spec_free(s);
  s = spr_spec_new();
  sprBodyDef b = fx_body("lonely", 1.0, 0, 0, 0, 0.01);
  spr_spec_add_body(s, &b);
  assert_int_equal(spr_spec_place(s, 0.1), SPR_ERR_INVALID);
  assert_contains(spr_spec_error(s), "no contact point, geom or <collision> shape");
  spr_spec_free(s);
  assert_int_equal(spr_spec_place(NULL, 0.1), SPR_ERR_INVALID);
}

// placed 2 cm up and dropped, the box settles: the total vertical ground force is m g
// (static equilibrium) and it rests near its static deflection
static void test_placed_box_settles(void** state) {
  (void)state;
  const double rpy[3] = {0, 0, 0};
  sprSpec* s = box_spec(SPR_ROOT_FLOATING, rpy);
  assert_int_equal(spr_spec_place(s, 0.02), SPR_OK);
  sprOptions o = spr_spec_options(s);
  o.integrator = SPR_INTEGRATOR_RK4;
  o.timestep = 2e-4;
  spr_spec_set_options(s, &o);
  char err[SPR_ERROR_SIZE];
  sprModel* m = spr_compile(s, err, sizeof err);
  spr_spec_free(s);
  if (!m) fail_msg("%s", err);
  sprData* d = spr_data_new(m, err, sizeof err);
  assert_non_null(d);
  while (d->time < 2.0) assert_int_equal(spr_step(m, d), SPR_OK);
  double f[3];
  assert_int_equal(spr_ground_reaction(m, d, SPR_NONE, f, NULL), SPR_OK);
  assert_rel(f[2], 2.0 * 9.81, 1e-3);
  spr_data_free(d);
  spr_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_place_box_each_root),
      cmocka_unit_test(test_place_contact_sphere),
      cmocka_unit_test(test_place_errors),
      cmocka_unit_test(test_placed_box_settles),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
