/* labels: unit -- sprung tests, test_api.c: the API contracts of sprung.h and spec.h. A query on
 * a bad id or a NULL argument returns an error, sets every requested output to NaN and says why
 * (in d->error, or in the log when there is no data); spr_ground_reaction re-evaluates a state
 * written by hand, as the other queries do; the root joint's coordinates carry the names spec.h
 * documents; a failed spec call leaves a message in spr_spec_error(); the umbrella header sprung.h
 * includes every engine header. */
#include <dirent.h>
#include <stdlib.h>

#include "fixtures.h"
#include "sprung/events.h"

static char g_log[512];
static int g_nlog;

static void capture(sprLogLevel level, const char* message, void* user) {
  (void)user;
  if (level == SPR_LOG_ERROR) {
    snprintf(g_log, sizeof g_log, "%s", message);
    g_nlog++;
  }
}

// one 2 kg block on a vertical slider, a point contact at its origin, the origin at z = z0
static sprModel* block(double z0, double k) {
  sprSpec* s = spr_spec_new();
  sprBodyDef b = fx_body("block", 2.0, 0, 0, 0, 0.01);
  spr_spec_add_body(s, &b);
  sprContactDef c = spr_contact_def_default();
  c.body = 0;
  c.params.k = k;
  c.params.c = 50;
  assert_int_not_equal(spr_spec_add_contact(s, &c), SPR_NONE);
  sprRootDef r = spr_root_def_default();
  r.type = SPR_ROOT_SLIDER;
  r.q0[0] = z0;
  assert_int_equal(spr_spec_set_root(s, &r), SPR_OK);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  return m;
}

static void assert_all_nan(const double* v, int n) {
  for (int i = 0; i < n; i++)
    if (!isnan(v[i])) fail_msg("output %d is %.17g, not NaN", i, v[i]);
}

static void test_bad_body_id(void** state) {
  (void)state;
  sprModel* m = block(0.1, 1e4);
  sprData* d = fx_data(m);
  const double local[3] = {0, 0, 0};
  const int bad[] = {-1, m->nbody, 1000};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    double a[3], b[3], r[9];
    d->error[0] = 0;
    assert_int_equal(spr_body_pose(m, d, bad[i], a, r), SPR_ERR_INVALID);
    assert_all_nan(a, 3);
    assert_all_nan(r, 9);
    assert_contains(d->error, "spr_body_pose: body id");
    assert_contains(d->error, "out of range");
    d->error[0] = 0;
    assert_int_equal(spr_body_velocity(m, d, bad[i], a, b), SPR_ERR_INVALID);
    assert_all_nan(a, 3);
    assert_all_nan(b, 3);
    assert_contains(d->error, "spr_body_velocity: body id");
    d->error[0] = 0;
    assert_int_equal(spr_point_state(m, d, bad[i], local, a, b), SPR_ERR_INVALID);
    assert_all_nan(a, 3);
    assert_all_nan(b, 3);
    assert_contains(d->error, "spr_point_state: body id");
  }
  // SPR_NONE means every body for the ground reaction; anything else outside 0..nbody-1 is an error
  double F[3], cop[3];
  assert_int_equal(spr_ground_reaction(m, d, SPR_NONE, F, cop), SPR_OK);
  d->error[0] = 0;
  assert_int_equal(spr_ground_reaction(m, d, m->nbody, F, cop), SPR_ERR_INVALID);
  assert_all_nan(F, 3);
  assert_all_nan(cop, 3);
  assert_contains(d->error, "spr_ground_reaction: body id 1 is out of range");
  double K[4];
  d->error[0] = 0;
  assert_int_equal(spr_actuator_stiffness(m, d, 0, K), SPR_ERR_INVALID); // the block has no actuator
  assert_contains(d->error, "actuator id 0 is out of range");
  d->error[0] = 0;
  assert_true(isnan(spr_guard_value(m, d, 3))); // no guard was added
  assert_contains(d->error, "spr_guard_value: no guard has this id");
  // a valid id still works after the errors
  double pos[3];
  assert_int_equal(spr_body_pose(m, d, 0, pos, NULL), SPR_OK);
  assert_near(pos[2], 0.1, 0.0);
  spr_data_free(d);
  spr_model_free(m);
}

static void test_null_arguments(void** state) {
  (void)state;
  sprModel* m = block(0.1, 1e4);
  sprData* d = fx_data(m);
  spr_set_log(capture, NULL);
  double c[3], v[3], M[1], F[3];
  g_nlog = 0;
  assert_int_equal(spr_com(m, NULL, c, v), SPR_ERR_INVALID);
  assert_all_nan(c, 3);
  assert_all_nan(v, 3);
  assert_int_equal(g_nlog, 1); // no data to hold the message: the log has it
  assert_contains(g_log, "spr_com: data is NULL");
  sprEnergy e;
  assert_int_equal(spr_energy(NULL, d, &e), SPR_ERR_INVALID);
  assert_true(isnan(e.total) && isnan(e.residual) && isnan(e.work_motor) && isnan(e.dissipated_ground));
  assert_contains(d->error, "spr_energy: model is NULL");
  assert_int_equal(spr_mass_matrix(m, d, NULL), SPR_ERR_INVALID);
  assert_contains(d->error, "spr_mass_matrix");
  assert_int_equal(spr_inverse_dynamics(m, d, NULL, M), SPR_ERR_INVALID);
  assert_all_nan(M, 1);
  assert_int_equal(spr_ground_reaction(NULL, d, SPR_NONE, F, NULL), SPR_ERR_INVALID);
  assert_all_nan(F, 3);
  g_nlog = 0;
  assert_int_equal(spr_step(m, NULL), SPR_ERR_INVALID);
  assert_int_equal(spr_data_reset(NULL, NULL), SPR_ERR_INVALID);
  assert_int_equal(g_nlog, 2);
  assert_contains(g_log, "spr_data_reset");
  spr_set_log(NULL, NULL);
  spr_data_free(d);
  spr_model_free(m);
}

// Kelvin-Voigt at rest: F = k * depth (the damper sees zero velocity), closed form
static void test_ground_reaction_reevaluates(void** state) {
  (void)state;
  const double k = 1e4, depth = 0.01;
  sprModel* m = block(0.1, k);
  sprData* d = fx_data(m);
  double F[3], cop[3];
  assert_int_equal(spr_ground_reaction(m, d, SPR_NONE, F, cop), SPR_OK);
  assert_near(F[2], 0.0, 0.0); // in the air
  assert_true(isnan(cop[0]));  // no contact force, no centre of pressure
  d->q[0] = -depth;            // written by hand: the next query must see it
  assert_int_equal(spr_ground_reaction(m, d, 0, F, cop), SPR_OK);
  assert_near(F[2], k * depth, 1e-9);
  assert_near(cop[0], 0.0, 1e-15);
  assert_near(cop[2], 0.0, 1e-15);
  // and the other queries agree with it without another spr_forward
  assert_near(d->con_fn[0], k * depth, 1e-9);
  double pos[3];
  assert_int_equal(spr_body_pose(m, d, 0, pos, NULL), SPR_OK);
  assert_near(pos[2], -depth, 0.0);
  spr_data_free(d);
  spr_model_free(m);
}

// the names and units spec.h documents for each root type
static void test_root_coordinates(void** state) {
  (void)state;
  static const struct {
    sprRootType type;
    int nq, nv;
    const char* q[7];
    const char* v[6];
  } cases[] = {
      {SPR_ROOT_FIXED, 0, 0, {0}, {0}},
      {SPR_ROOT_SLIDER, 1, 1, {"base"}, {"base"}},
      {SPR_ROOT_PLANAR_XZ, 2, 2, {"base_x", "base_z"}, {"base_x", "base_z"}},
      {SPR_ROOT_PLANAR_XZ_PITCH, 3, 3, {"base_x", "base_z", "base_pitch"}, {"base_x", "base_z", "base_pitch"}},
      {SPR_ROOT_FLOATING,
       7,
       6,
       {"base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz"},
       {"base_vx", "base_vy", "base_vz", "base_wx", "base_wy", "base_wz"}},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    sprSpec* s = spr_spec_new();
    sprBodyDef b = fx_body("trunk", 1.0, 0, 0, 0, 0.01);
    spr_spec_add_body(s, &b);
    sprRootDef r = spr_root_def_default();
    r.name = "base";
    r.type = cases[i].type;
    r.q0[3] = 1; // a unit quaternion for the floating root
    assert_int_equal(spr_spec_set_root(s, &r), SPR_OK);
    for (int k = 0; k < cases[i].nq; k++) {
      // linear: positions in m; the pitch and the quaternion are not
      int linear = strstr(cases[i].q[k], "pitch") == NULL && strstr(cases[i].q[k], "_q") == NULL;
      assert_int_equal(spr_spec_coord_is_linear(s, cases[i].q[k], 0), linear);
    }
    for (int k = 0; k < cases[i].nv; k++) {
      int linear = strstr(cases[i].v[k], "pitch") == NULL && strstr(cases[i].v[k], "_w") == NULL;
      assert_int_equal(spr_spec_coord_is_linear(s, cases[i].v[k], 1), linear);
    }
    assert_int_equal(spr_spec_coord_is_linear(s, "base_nope", 0), -1);
    sprModel* m = fx_compile(s);
    assert_int_equal(m->nq, cases[i].nq);
    assert_int_equal(m->nv, cases[i].nv);
    assert_int_equal(m->jnt_nq[0], cases[i].nq);
    for (int k = 0; k < cases[i].nq; k++) {
      assert_string_equal(m->q_name[k], cases[i].q[k]);
      assert_int_equal(spr_coord_id(m, cases[i].q[k]), k);
    }
    for (int k = 0; k < cases[i].nv; k++) {
      assert_string_equal(m->dof_name[k], cases[i].v[k]);
      assert_int_equal(spr_dof_id(m, cases[i].v[k]), k);
    }
    spr_model_free(m);
    spr_spec_free(s);
  }
}

static void test_spec_errors_have_messages(void** state) {
  (void)state;
  sprSpec* s = spr_spec_new();
  const double t[2] = {1, 2};
  assert_int_equal(spr_spec_set_actuator_table(s, 3, t, 2), SPR_ERR_INVALID);
  assert_contains(spr_spec_error(s), "spr_spec_set_actuator_table: actuator id out of range");
  assert_int_equal(spr_spec_remove_actuator(s, 0), SPR_ERR_INVALID);
  assert_contains(spr_spec_error(s), "spr_spec_remove_actuator");
  assert_int_equal(spr_spec_set_actuator_reference(s, -1, NULL, NULL), SPR_ERR_INVALID);
  assert_contains(spr_spec_error(s), "spr_spec_set_actuator_reference");
  assert_int_equal(spr_spec_set_name(s, NULL), SPR_ERR_INVALID);
  assert_contains(spr_spec_error(s), "spr_spec_set_name: name is NULL");
  assert_int_equal(spr_spec_set_root(s, NULL), SPR_ERR_INVALID);
  assert_contains(spr_spec_error(s), "spr_spec_set_root: definition is NULL");
  spr_spec_free(s);
}

// sprung.h includes every header of include/sprung/ (the engine's), so one include gives the
// whole engine API; version.h is generated from version.h.in
static void test_umbrella_includes_every_header(void** state) {
  (void)state;
  const char* dir = SPRUNG_SOURCE_DIR "/include/sprung";
  FILE* f = fopen(SPRUNG_SOURCE_DIR "/include/sprung/sprung.h", "rb");
  assert_non_null(f);
  static char text[1 << 16];
  size_t n = fread(text, 1, sizeof text - 1, f);
  fclose(f);
  text[n] = 0;
  DIR* d = opendir(dir);
  assert_non_null(d);
  int nheader = 0;
  for (struct dirent* e; (e = readdir(d));) {
    char name[256];
    size_t len = strlen(e->d_name);
    if (len > 5 && strcmp(e->d_name + len - 5, ".h.in") == 0)
      snprintf(name, sizeof name, "%.*s", (int)(len - 3), e->d_name);
    else if (len > 2 && strcmp(e->d_name + len - 2, ".h") == 0)
      snprintf(name, sizeof name, "%s", e->d_name);
    else
      continue;
    if (strcmp(name, "sprung.h") == 0) continue;
    char line[300], line2[310];
    snprintf(line, sizeof line, "#include \"%s\"", name);
    snprintf(line2, sizeof line2, "#include \"sprung/%s\"", name);
    if (!strstr(text, line) && !strstr(text, line2)) fail_msg("include/sprung/sprung.h does not include %s", name);
    nheader++;
  }
  closedir(d);
  assert_true(nheader >= 16);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_bad_body_id),
      cmocka_unit_test(test_null_arguments),
      cmocka_unit_test(test_ground_reaction_reevaluates),
      cmocka_unit_test(test_root_coordinates),
      cmocka_unit_test(test_spec_errors_have_messages),
      cmocka_unit_test(test_umbrella_includes_every_header),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
