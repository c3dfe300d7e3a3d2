/* labels: unit -- sprung tests, test_urdf.c: the URDF loader and its error messages. */
#include <stdlib.h>

#include "fixtures.h"
#include "sprung/models/register.h"

static char g_warnings[4096];

static void capture_log(sprLogLevel level, const char* msg, void* user) {
  (void)user;
  if (level >= SPR_LOG_WARNING) {
    strncat(g_warnings, msg, sizeof g_warnings - strlen(g_warnings) - 2);
    strncat(g_warnings, "\n", sizeof g_warnings - strlen(g_warnings) - 1);
  }
}

static int setup(void** state) {
  (void)state;
  g_warnings[0] = 0;
  spr_set_log(capture_log, NULL);
  // examples/urdf/biped7.urdf names preset="biobiped", which libsprung_models provides
  char err[256];
  return spr_models_register(err, sizeof err) == SPR_OK ? 0 : -1;
}

static int teardown(void** state) {
  (void)state;
  spr_set_log(NULL, NULL);
  return 0;
}

#define HDR "<?xml version=\"1.0\"?>\n<robot name=\"r\" xmlns:sprung=\"https://sprung.dev/urdf\">\n"
#define LINK(n, m) "<link name=\"" n "\"><inertial><mass value=\"" m "\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\"/></inertial></link>\n"

// parse text; expect failure and an error containing each needle
static void expect_error(const char* xml, const char* n1, const char* n2) {
  char err[1024] = "";
  sprSpec* s = spr_urdf_parse(xml, strlen(xml), "t.urdf", err, sizeof err);
  sprModel* m = NULL;
  if (s) {
    // structural errors surface at compile
    m = spr_compile(s, err, sizeof err);
    spr_spec_free(s);
  }
  if (m) {
    spr_model_free(m);
    fail_msg("expected an error containing '%s'", n1);
  }
  assert_contains(err, n1);
  if (n2) assert_contains(err, n2);
}

static sprModel* load_ok(const char* xml) {
  char err[1024] = "";
  sprSpec* s = spr_urdf_parse(xml, strlen(xml), "t.urdf", err, sizeof err);
  if (!s) fail_msg("parse failed: %s", err);
  sprModel* m = spr_compile(s, err, sizeof err);
  spr_spec_free(s);
  if (!m) fail_msg("compile failed: %s", err);
  return m;
}

static void test_sample_models_load(void** state) {
  (void)state;
  const char* files[] = {"double_pendulum.urdf", "biped7.urdf"};
  for (int i = 0; i < 2; i++) {
    char path[512], err[1024];
    snprintf(path, sizeof path, "%s/examples/urdf/%s", SPRUNG_SOURCE_DIR, files[i]);
    sprSpec* s = spr_urdf_load(path, err, sizeof err);
    if (!s) fail_msg("%s", err);
    sprModel* m = spr_compile(s, err, sizeof err);
    if (!m) fail_msg("%s", err);
    sprData* d = fx_data(m);
    for (int k = 0; k < 100; k++) assert_int_equal(spr_step(m, d), SPR_OK);
    spr_data_free(d);
    spr_model_free(m);
    spr_spec_free(s);
  }
  assert_int_equal(g_warnings[0], 0);
}

static void test_structure_and_values(void** state) {
  (void)state;
  sprModel* m = load_ok(HDR LINK("trunk", "10") LINK("leg", "2")
                        "<joint name=\"hip\" type=\"revolute\"><parent link=\"trunk\"/><child link=\"leg\"/>"
                        "<origin xyz=\"0 0.1 -0.2\" rpy=\"0 0.5 0\"/><axis xyz=\"0 1 0\"/>"
                        "<limit lower=\"-1\" upper=\"1.5\" effort=\"10\" velocity=\"5\"/><dynamics damping=\"0.3\"/>"
                        "<sprung:joint stiffness=\"20\" rest=\"10deg\" q0=\"-25deg\"/></joint>"
                        "<sprung:root type=\"slider\" axis=\"0 0 1\" xyz=\"0 0 1\" q0=\"0.05\"/>"
                        "<sprung:options dt=\"0.5ms\" integrator=\"rk4\"/></robot>");
  assert_int_equal(m->nbody, 2);
  assert_int_equal(m->nq, 2);
  assert_int_equal(m->root_type, SPR_ROOT_SLIDER);
  assert_near(m->opt.timestep, 5e-4, 1e-15);
  assert_int_equal(m->opt.integrator, SPR_INTEGRATOR_RK4);
  int hip = spr_joint_id(m, "hip");
  assert_int_equal(hip, 1);
  assert_near(m->jnt_range[2], -1, 0);
  assert_near(m->jnt_range[3], 1.5, 0);
  assert_near(m->jnt_damping[1], 0.3, 0);
  assert_near(m->jnt_stiffness[1], 20, 0);
  assert_near(m->jnt_rest[1], 10 * M_PI / 180, 1e-15);
  assert_near(m->q0[1], -25 * M_PI / 180, 1e-15);
  assert_near(m->q0[0], 0.05, 0);
  assert_near(m->jnt_pos[5], -0.2, 0);
  spr_model_free(m);
}

// a continuous joint has no limits; a revolute joint needs <limit>
static void test_continuous_and_limits(void** state) {
  (void)state;
  sprModel* m = load_ok(HDR LINK("a", "1") LINK("b", "1")
                        "<joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>");
  assert_int_equal(m->jnt_limited[1], 0);
  assert_near(m->jnt_axis[3], 1.0, 0); // URDF default axis x
  spr_model_free(m);
  expect_error(HDR LINK("a", "1") LINK("b", "1")
               "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>",
               "t.urdf:", "needs a <limit>");
}

// a massless "world" root welded to the real root: the root stays fixed there; a massless
// leaf frame on a fixed joint is dropped with a warning
static void test_world_link_and_frames(void** state) {
  (void)state;
  sprModel* m = load_ok(HDR "<link name=\"world\"/>" LINK("base", "3") LINK("arm", "1") "<link name=\"tip_frame\"/>"
                        "<joint name=\"weld\" type=\"fixed\"><parent link=\"world\"/><child link=\"base\"/><origin xyz=\"0 0 2\"/></joint>"
                        "<joint name=\"j\" type=\"continuous\"><parent link=\"base\"/><child link=\"arm\"/></joint>"
                        "<joint name=\"tipj\" type=\"fixed\"><parent link=\"arm\"/><child link=\"tip_frame\"/></joint></robot>");
  assert_int_equal(m->nbody, 2);
  assert_int_equal(m->root_type, SPR_ROOT_FIXED);
  assert_near(m->jnt_pos[2], 2.0, 0);
  assert_contains(g_warnings, "tip_frame");
  spr_model_free(m);
}

static void test_unknown_elements_warn(void** state) {
  (void)state;
  sprModel* m = load_ok(HDR "<link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\"/>"
                        "</inertial><visual/><wibble/></link><material name=\"red\"/><frobnicate/>"
                        "<sprung:teleport/></robot>");
  assert_contains(g_warnings, "t.urdf:3: link 'a': unknown element <wibble> ignored");
  assert_contains(g_warnings, "unknown element <frobnicate> ignored");
  assert_contains(g_warnings, "unknown extension element <sprung:teleport>");
  assert_true(strstr(g_warnings, "visual") == NULL);
  assert_true(strstr(g_warnings, "material") == NULL);
  spr_model_free(m);
}

static void test_missing_file(void** state) {
  (void)state;
  char err[512];
  assert_null(spr_urdf_load("/nonexistent/robot.urdf", err, sizeof err));
  assert_contains(err, "cannot open '/nonexistent/robot.urdf'");
}

static void test_malformed_xml_line(void** state) {
  (void)state;
  expect_error(HDR LINK("a", "1") "<link name=\"b\">\n<inertial>\n</link></robot>", "t.urdf:6: malformed XML", "mismatch");
  expect_error("<notrobot/>", "must be <robot>", NULL);
}

static void test_joint_errors(void** state) {
  (void)state;
  // a parent that does not exist: file, line, element and names
  expect_error(HDR LINK("a", "1") LINK("b", "1")
               "<joint name=\"knee\" type=\"continuous\"><parent link=\"thighh\"/><child link=\"b\"/></joint></robot>",
               "t.urdf:5: <joint name=\"knee\">", "parent link 'thighh' does not exist");
  expect_error(HDR LINK("a", "1") LINK("b", "1")
               "<joint name=\"j\" type=\"ball\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>",
               "joint type 'ball' is not supported", NULL);
  expect_error(HDR LINK("a", "1") LINK("b", "1") "<joint name=\"j\" type=\"fixed\"><child link=\"b\"/></joint></robot>",
               "has no <parent link=...>", NULL);
  expect_error(HDR LINK("a", "1") LINK("b", "1")
               "<joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0\"/></joint></robot>",
               "axis", "must be 3 numbers");
}

static void test_cycle(void** state) {
  (void)state;
  expect_error(HDR LINK("a", "1") LINK("b", "1") LINK("c", "1")
               "<joint name=\"ab\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>"
               "<joint name=\"bc\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/></joint>"
               "<joint name=\"cb\" type=\"fixed\"><parent link=\"c\"/><child link=\"b\"/></joint></robot>",
               "already has parent joint", NULL);
  // every link has a parent: a loop through all of them
  expect_error(HDR LINK("a", "1") LINK("b", "1")
               "<joint name=\"ab\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>"
               "<joint name=\"ba\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint></robot>",
               "is on a cycle", NULL);
  // two roots
  expect_error(HDR LINK("a", "1") LINK("b", "1") "</robot>", "both have no parent joint", NULL);
}

static void test_mass_and_inertia_errors(void** state) {
  (void)state;
  expect_error(HDR "<link name=\"a\"><inertial><mass value=\"-2\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\"/></inertial></link></robot>",
               "t.urdf:3: <link name=\"a\">", "mass must be positive");
  expect_error(HDR "<link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"-1\"/></inertial></link></robot>",
               "not positive definite", NULL);
  // off-diagonal terms too large: not positive definite
  expect_error(HDR "<link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"2\"/></inertial></link></robot>",
               "not positive definite", NULL);
  // principal moments 1, 1, 5: 1 + 1 < 5
  expect_error(HDR "<link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"5\"/></inertial></link></robot>",
               "triangle inequality", NULL);
  expect_error(HDR "<link name=\"a\"><inertial><mass value=\"1\"/></inertial></link></robot>", "has no <inertia>", NULL);
  expect_error(HDR "<link name=\"a\"><inertial><mass value=\"abc\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\"/></inertial></link></robot>",
               "attribute value", "not a number");
}

static void test_extension_errors(void** state) {
  (void)state;
  expect_error(HDR LINK("a", "1") "<sprung:options dt=\"-1\"/></robot>", "time step must be positive", NULL);
  expect_error(HDR LINK("a", "1") "<sprung:options integrator=\"verlet\"/></robot>", "integrator 'verlet' is unknown", NULL);
  expect_error(HDR LINK("a", "1") "<sprung:root type=\"hovering\"/></robot>", "root type 'hovering' is unknown", NULL);
  expect_error(HDR LINK("a", "1") "<sprung:joint name=\"nope\" stiffness=\"1\"/></robot>", "joint 'nope' does not exist", NULL);
  expect_error(HDR LINK("a", "1") LINK("b", "1")
               "<joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/>"
               "<sprung:joint stifness=\"3\"/></joint></robot>",
               "unknown attribute 'stifness'", NULL);
  expect_error(HDR LINK("a", "1") LINK("b", "1")
               "<joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/>"
               "<sprung:joint stiffness=\"3deg\"/></joint></robot>",
               "unit 'deg' does not fit", NULL);
  expect_error(HDR LINK("a", "1") "<sprung:contact link=\"b\"/></robot>", "link 'b' does not exist", NULL);
  expect_error(HDR LINK("a", "1") "<sprung:contact link=\"a\" k=\"-5\"/></robot>", "stiffness k must be positive", NULL);
  // presets come from a registry (the models register theirs in setup); a bad name lists them
  expect_error(HDR LINK("a", "1") "<sprung:contact link=\"a\" preset=\"moon\"/></robot>",
               "contact preset 'moon' is unknown (registered: ", "biobiped, standard_man");
  expect_error(HDR LINK("a", "1") "<sprung:actuator plugin=\"warpdrive\" joint=\"j\"/></robot>", "plugin 'warpdrive' is unknown", NULL);
}

// floating root: the origin composes with q0 into the absolute initial pose
static void test_floating_root(void** state) {
  (void)state;
  sprModel* m = load_ok(HDR LINK("a", "1") "<sprung:root type=\"floating\" xyz=\"1 2 3\" rpy=\"0 0 1.5707963267948966\"/></robot>");
  assert_int_equal(m->nq, 7);
  assert_int_equal(m->nv, 6);
  assert_near(m->q0[0], 1, 1e-15);
  assert_near(m->q0[2], 3, 1e-15);
  assert_near(m->q0[3], sqrt(0.5), 1e-12);
  assert_near(m->q0[6], sqrt(0.5), 1e-12);
  assert_int_equal(spr_coord_id(m, "root_qz"), 6);
  assert_int_equal(spr_dof_id(m, "root_wz"), 5);
  spr_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup_teardown(test_sample_models_load, setup, teardown),
      cmocka_unit_test_setup_teardown(test_structure_and_values, setup, teardown),
      cmocka_unit_test_setup_teardown(test_continuous_and_limits, setup, teardown),
      cmocka_unit_test_setup_teardown(test_world_link_and_frames, setup, teardown),
      cmocka_unit_test_setup_teardown(test_unknown_elements_warn, setup, teardown),
      cmocka_unit_test_setup_teardown(test_missing_file, setup, teardown),
      cmocka_unit_test_setup_teardown(test_malformed_xml_line, setup, teardown),
      cmocka_unit_test_setup_teardown(test_joint_errors, setup, teardown),
      cmocka_unit_test_setup_teardown(test_cycle, setup, teardown),
      cmocka_unit_test_setup_teardown(test_mass_and_inertia_errors, setup, teardown),
      cmocka_unit_test_setup_teardown(test_extension_errors, setup, teardown),
      cmocka_unit_test_setup_teardown(test_floating_root, setup, teardown),
  };
  return cmocka_run_group_tests_name("urdf", tests, NULL, NULL);
}
