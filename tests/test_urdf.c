/* labels: unit -- sprung tests, test_urdf.c: the URDF loader and its error messages. */
#include <stdlib.h>

#include "fixtures.h"
#include "sprung/robots/register.h"

static char g_warnings[4096];

static int count_lines(const char* text, const char* needle) {
  int n = 0;
  for (const char* p = text; (p = strstr(p, needle)); p++) n++;
  return n;
}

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
  char err[SPR_ERROR_SIZE];
  return spr_models_register(err, sizeof err) == SPR_OK ? 0 : -1;
}

static int teardown(void** state) {
  (void)state;
  spr_set_log(NULL, NULL);
  return 0;
}

#define HDR "<?xml version=\"1.0\"?>\n<robot name=\"r\" xmlns:sprung=\"https://sprung.dev/urdf\">\n"
#define LINK(n, m) \
  "<link name=\"" n "\"><inertial><mass value=\"" m \
  "\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\"/></inertial></link>\n"

// parse text; expect failure and an error containing each needle
static void expect_error(const char* xml, const char* n1, const char* n2) {
  char err[SPR_ERROR_SIZE] = "";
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

// the same under strict: what a repair rule would mend is refused
static void expect_error_strict(const char* xml, const char* n1, const char* n2) {
  char err[SPR_ERROR_SIZE] = "";
  sprUrdfOptions o = spr_urdf_options_default();
  o.strict = 1;
  sprSpec* s = spr_urdf_parse_opt(xml, strlen(xml), "t.urdf", &o, err, sizeof err);
  sprModel* m = NULL;
  if (s) {
    m = spr_compile(s, err, sizeof err);
    spr_spec_free(s);
  }
  if (m) {
    spr_model_free(m);
    fail_msg("expected an error containing '%s' under strict", n1);
  }
  assert_contains(err, n1);
  if (n2) assert_contains(err, n2);
}

static sprModel* load_ok(const char* xml) {
  char err[SPR_ERROR_SIZE] = "";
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
  sprModel* m = load_ok(HDR LINK("trunk", "10") LINK(
      "leg", "2") "<joint name=\"hip\" type=\"revolute\"><parent link=\"trunk\"/><child link=\"leg\"/>"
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
  sprModel* m = load_ok(HDR LINK("a", "1") LINK(
      "b", "1") "<joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>");
  assert_int_equal(m->jnt_limited[1], 0);
  assert_near(m->jnt_axis[3], 1.0, 0); // URDF default axis x
  spr_model_free(m);
  // URDF requires <limit> on a revolute joint; without one it is read as unlimited, said once
  m = load_ok(HDR LINK("a", "1") LINK(
      "b", "1") "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>");
  assert_int_equal(m->jnt_limited[1], 0);
  assert_contains(g_warnings, "without <limit> are unlimited: 'j'");
  spr_model_free(m);
}

// a massless "world" root welded to the real root: the root stays fixed there; a massless
// leaf frame on a fixed joint is dropped with a warning
static void test_world_link_and_frames(void** state) {
  (void)state;
  sprModel* m = load_ok(HDR "<link name=\"world\"/>" LINK("base", "3") LINK(
      "arm",
      "1") "<link name=\"tip_frame\"/>"
           "<joint name=\"weld\" type=\"fixed\"><parent link=\"world\"/><child link=\"base\"/><origin xyz=\"0 0 "
           "2\"/></joint>"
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
  sprModel* m = load_ok(HDR
                        "<link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\"/>"
                        "</inertial><visual/><wibble/></link><material name=\"red\"/><frobnicate/>"
                        "<sprung:teleport/></robot>");
  assert_contains(g_warnings, "t.urdf:3: link 'a': unknown element <wibble> ignored");
  assert_contains(g_warnings, "unknown element <frobnicate> ignored");
  assert_contains(g_warnings, "unknown extension element <sprung:teleport>");
  // known elements without dynamics are counted in one line, never one warning each
  assert_contains(g_warnings, "t.urdf: ignored (no effect on the dynamics): 1 <visual>, 1 <material>\n");
  assert_int_equal(count_lines(g_warnings, "<visual>"), 1);
  spr_model_free(m);
}

static void test_missing_file(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  assert_null(spr_urdf_load("/nonexistent/robot.urdf", err, sizeof err));
  assert_contains(err, "cannot open '/nonexistent/robot.urdf'");
}

static void test_malformed_xml_line(void** state) {
  (void)state;
  expect_error(HDR LINK("a", "1") "<link name=\"b\">\n<inertial>\n</link></robot>", "t.urdf:6: malformed XML",
               "mismatch");
  expect_error("<notrobot/>", "must be <robot>", NULL);
}

static void test_joint_errors(void** state) {
  (void)state;
  // a parent that does not exist: file, line, element and names
  expect_error(
      HDR LINK("a", "1") LINK(
          "b",
          "1") "<joint name=\"knee\" type=\"continuous\"><parent link=\"thighh\"/><child link=\"b\"/></joint></robot>",
      "t.urdf:5: <joint name=\"knee\">", "parent link 'thighh' does not exist");
  expect_error(HDR LINK("a", "1") LINK(
                   "b", "1") "<joint name=\"j\" type=\"ball\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>",
               "joint 'j' is ball", "three revolute joints");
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
               "form a cycle", NULL);
  // two roots
  expect_error(HDR LINK("a", "1") LINK("b", "1") "</robot>", "both have no parent joint", NULL);
}

// a link "a" with the given inertial, on a moving joint below a root "base"
#define MOVING(inertial) \
  HDR LINK("base", "1") "<link name=\"a\"><inertial>" inertial \
                        "</inertial></link>" \
                        "<joint name=\"j\" type=\"continuous\"><parent link=\"base\"/><child link=\"a\"/></joint>"

static void test_mass_and_inertia_errors(void** state) {
  (void)state;
  expect_error(HDR
               "<link name=\"a\"><inertial><mass value=\"-2\"/><inertia ixx=\"1\" iyy=\"1\" "
               "izz=\"1\"/></inertial></link></robot>",
               "t.urdf:3: <mass>: link 'a'", "mass must be positive");
  // inertias a repair rule mends load by default (test_fix_inertia) and are refused under strict
  expect_error_strict(MOVING("<mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"-1\"/>") "</robot>",
                      "not positive definite", "fix_inertia=\"true\"");
  // off-diagonal terms too large: not positive definite
  expect_error_strict(MOVING("<mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"2\"/>") "</robot>",
                      "not positive definite", "refused under strict");
  // principal moments 1, 1, 5: 1 + 1 < 5
  expect_error_strict(MOVING("<mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"5\"/>") "</robot>",
                      "triangle inequality", "<sprung:options fix_inertia");
  expect_error(HDR "<link name=\"a\"><inertial><mass value=\"1\"/></inertial></link></robot>", "has no <inertia>",
               NULL);
  expect_error(HDR
               "<link name=\"a\"><inertial><mass value=\"abc\"/><inertia ixx=\"1\" iyy=\"1\" "
               "izz=\"1\"/></inertial></link></robot>",
               "attribute value", "not a number");
}

static void test_extension_errors(void** state) {
  (void)state;
  expect_error(HDR LINK("a", "1") "<sprung:options dt=\"-1\"/></robot>", "time step must be positive", NULL);
  expect_error(HDR LINK("a", "1") "<sprung:options integrator=\"verlet\"/></robot>", "integrator 'verlet' is unknown",
               NULL);
  expect_error(HDR LINK("a", "1") "<sprung:root type=\"hovering\"/></robot>", "root type 'hovering' is unknown", NULL);
  expect_error(HDR LINK("a", "1") "<sprung:joint name=\"nope\" stiffness=\"1\"/></robot>",
               "joint 'nope' does not exist", NULL);
  expect_error(HDR LINK("a", "1") LINK("b", "1")
               "<joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/>"
               "<sprung:joint stifness=\"3\"/></joint></robot>",
               "unknown attribute 'stifness'", NULL);
  expect_error(HDR LINK("a", "1") LINK("b", "1")
               "<joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/>"
               "<sprung:joint stiffness=\"3deg\"/></joint></robot>",
               "unit 'deg' does not fit", NULL);
  expect_error(HDR LINK("a", "1") "<sprung:contact link=\"b\"/></robot>", "link 'b' does not exist", NULL);
  expect_error(HDR LINK("a", "1") "<sprung:contact link=\"a\" k=\"-5\"/></robot>", "stiffness k must be positive",
               NULL);
  // presets come from a registry (the models register theirs in setup); a bad name lists them
  expect_error(HDR LINK("a", "1") "<sprung:contact link=\"a\" preset=\"moon\"/></robot>",
               "contact preset 'moon' is unknown (registered: ", "biobiped, standard_man");
  expect_error(HDR LINK("a", "1") "<sprung:actuator plugin=\"warpdrive\" joint=\"j\"/></robot>",
               "plugin 'warpdrive' is unknown", NULL);
}

// floating root: the origin composes with q0 into the absolute initial pose
static void test_floating_root(void** state) {
  (void)state;
  sprModel* m = load_ok(
      HDR LINK("a", "1") "<sprung:root type=\"floating\" xyz=\"1 2 3\" rpy=\"0 0 1.5707963267948966\"/></robot>");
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

// ---------------------------------------------------------------- what published URDF files do

#define INERTIAL(m, i) \
  "<inertial><mass value=\"" m "\"/><inertia ixx=\"" i "\" iyy=\"" i "\" izz=\"" i "\"/></inertial>"

static sprModel* load_opt(const char* xml, const sprUrdfOptions* o) {
  char err[SPR_ERROR_SIZE] = "";
  sprSpec* s = spr_urdf_parse_opt(xml, strlen(xml), "t.urdf", o, err, sizeof err);
  if (!s) fail_msg("parse failed: %s", err);
  sprModel* m = spr_compile(s, err, sizeof err);
  spr_spec_free(s);
  if (!m) fail_msg("compile failed: %s", err);
  return m;
}

static void run(const sprModel* m, sprData* d, int steps) {
  for (int k = 0; k < steps; k++) assert_int_equal(spr_step(m, d), SPR_OK);
}

// Massless frames on fixed joints (a chain: flange -> tool0, a zero <mass> and no <inertial>)
// are fused into the arm; a joint below them hangs from the arm at the composed origin. The
// same robot written without the frames (origin composed by hand) must move identically.
static void test_massless_frames_fused(void** state) {
  (void)state;
  const char* with_frames =
      HDR "<link name=\"world\"/><link name=\"base\">" INERTIAL("2", "0.02") "</link>"
      "<link name=\"arm\"><inertial><origin xyz=\"0.25 0 0\"/><mass value=\"1\"/><inertia ixx=\"0.001\" iyy=\"0.02\" izz=\"0.02\"/></inertial></link>"
      "<link name=\"flange\"/><link name=\"tool0\"><inertial><mass value=\"0\"/><inertia ixx=\"0\" iyy=\"0\" izz=\"0\"/></inertial></link>"
      "<link name=\"finger\"><inertial><origin xyz=\"0 0 0.05\"/><mass value=\"0.2\"/><inertia ixx=\"1e-4\" iyy=\"1e-4\" izz=\"1e-4\"/></inertial></link>"
      "<joint name=\"mount\" type=\"fixed\"><parent link=\"world\"/><child link=\"base\"/><origin xyz=\"0 0 1\"/><axis xyz=\"0 0 0\"/></joint>"
      "<joint name=\"j1\" type=\"continuous\"><parent link=\"base\"/><child link=\"arm\"/><axis xyz=\"0 1 0\"/></joint>"
      "<joint name=\"f1\" type=\"fixed\"><parent link=\"arm\"/><child link=\"flange\"/><origin xyz=\"0.5 0 0\" rpy=\"0 0 1.5707963267948966\"/></joint>"
      "<joint name=\"f2\" type=\"fixed\"><parent link=\"flange\"/><child link=\"tool0\"/><origin xyz=\"0.1 0 0\" rpy=\"0.3 0 0\"/></joint>"
      "<joint name=\"j2\" type=\"continuous\"><parent link=\"tool0\"/><child link=\"finger\"/><origin xyz=\"0 0.02 0\"/><axis xyz=\"1 0 0\"/></joint>"
      "<sprung:contact link=\"tool0\" xyz=\"0 0 0\"/>"
      "<sprung:options integrator=\"rk4\" dt=\"1e-4\"/></robot>";
  sprModel* a = load_ok(with_frames);
  assert_int_equal(a->nbody, 3); // base, arm, finger
  assert_int_equal(a->nv, 2);
  assert_contains(g_warnings, "fused into their parents: 'flange', 'tool0'");
  assert_int_equal(count_lines(g_warnings, "fused"), 1);
  // the contact on tool0 sits on the arm at flange * tool0: (0.5, 0.1, 0)
  assert_int_equal(a->con_body[0], spr_body_id(a, "arm"));
  assert_near(a->con_pos[0], 0.5, 1e-15);
  assert_near(a->con_pos[1], 0.1, 1e-15);
  // j2's frame in the arm: Rz(pi/2) Rx(0.3) composed, origin (0.5, 0.1, 0) + Rz(pi/2) Rx(0.3) (0, 0.02, 0)
  char xml2[4096];
  const double c3 = cos(0.3), s3 = sin(0.3);
  snprintf(xml2, sizeof xml2,
           HDR "<link name=\"base\">" INERTIAL("2", "0.02") "</link>"
           "<link name=\"arm\"><inertial><origin xyz=\"0.25 0 0\"/><mass value=\"1\"/><inertia ixx=\"0.001\" iyy=\"0.02\" izz=\"0.02\"/></inertial></link>"
           "<link name=\"finger\"><inertial><origin xyz=\"0 0 0.05\"/><mass value=\"0.2\"/><inertia ixx=\"1e-4\" iyy=\"1e-4\" izz=\"1e-4\"/></inertial></link>"
           "<joint name=\"j1\" type=\"continuous\"><parent link=\"base\"/><child link=\"arm\"/><axis xyz=\"0 1 0\"/></joint>"
           "<joint name=\"j2\" type=\"continuous\"><parent link=\"arm\"/><child link=\"finger\"/>"
           "<origin xyz=\"%.17g %.17g %.17g\" rpy=\"0.3 0 1.5707963267948966\"/><axis xyz=\"1 0 0\"/></joint>"
           "<sprung:root xyz=\"0 0 1\"/><sprung:options integrator=\"rk4\" dt=\"1e-4\"/></robot>",
           0.5 - 0.02 * c3, 0.1, 0.02 * s3);
  sprModel* b = load_ok(xml2);
  sprData *da = fx_data(a), *db = fx_data(b);
  da->q[0] = db->q[0] = 0.4;
  da->q[1] = db->q[1] = -0.7;
  run(a, da, 2000);
  run(b, db, 2000);
  assert_true(fabs(da->q[0] - 0.4) > 1e-2); // it moved
  assert_near(da->q[0], db->q[0], 1e-12);
  assert_near(da->q[1], db->q[1], 1e-12);
  spr_data_free(da);
  spr_data_free(db);
  spr_model_free(a);
  spr_model_free(b);
}

// A massless link on a moving joint with mass below it stays a massless body (the energy of the
// conservative system is kept by RK4); a joint that moves only massless links is frozen.
static void test_massless_moving_links(void** state) {
  (void)state;
  sprModel* m = load_ok(HDR "<link name=\"base\">" INERTIAL(
      "1", "0.01") "</link><link name=\"yaw\"/>"
                   "<link name=\"pitch\"><inertial><origin xyz=\"0 0 -0.3\"/><mass value=\"1.5\"/><inertia "
                   "ixx=\"0.01\" iyy=\"0.02\" izz=\"0.03\"/></inertial></link>"
                   "<link name=\"cam_pan\"/><link name=\"cam\"/>"
                   "<joint name=\"jy\" type=\"continuous\"><parent link=\"base\"/><child link=\"yaw\"/><axis xyz=\"0 0 "
                   "1\"/></joint>"
                   "<joint name=\"jp\" type=\"continuous\"><parent link=\"yaw\"/><child link=\"pitch\"/><origin "
                   "xyz=\"0.1 0 0\"/><axis xyz=\"0 1 0\"/></joint>"
                   "<joint name=\"pan\" type=\"continuous\"><parent link=\"base\"/><child link=\"cam_pan\"/><axis "
                   "xyz=\"0 0 1\"/></joint>"
                   "<joint name=\"tilt\" type=\"continuous\"><parent link=\"cam_pan\"/><child link=\"cam\"/><axis "
                   "xyz=\"0 1 0\"/></joint>"
                   "<sprung:options integrator=\"rk4\" dt=\"1e-4\"/></robot>");
  assert_int_equal(m->nv, 2);
  assert_near(m->body_mass[spr_body_id(m, "yaw")], 0, 0);
  assert_contains(g_warnings, "massless bodies (the links below them carry the inertia): 'yaw'");
  assert_contains(g_warnings, "frozen at 0 (made fixed): 'pan', 'tilt'");
  sprData* d = fx_data(m);
  d->q[1] = 1.0;
  d->qd[0] = 2.0;
  sprEnergy e0, e1;
  spr_forward(m, d);
  spr_energy(m, d, &e0);
  run(m, d, 3000);
  spr_energy(m, d, &e1);
  assert_true(fabs(e1.total - e0.total) < 1e-9 * fabs(e0.kinetic));
  spr_data_free(d);
  spr_model_free(m);
}

// A root welded to the world needs no valid inertia; a "world" link mounts a robot with a
// moving joint: a pendulum whose first acceleration is the closed form -m g l / (I + m l^2).
static void test_fixed_root_and_world_mount(void** state) {
  (void)state;
  sprModel* m = load_ok(
      HDR
      "<link name=\"base\"><inertial><mass value=\"0\"/><inertia ixx=\"0.1\" iyy=\"0\" "
      "izz=\"0\"/></inertial></link>" LINK(
          "a", "1") "<joint name=\"j\" type=\"continuous\"><parent link=\"base\"/><child link=\"a\"/></joint></robot>");
  spr_model_free(m);
  m = load_ok(
      HDR
      "<link name=\"base\"><inertial><mass value=\"3\"/><inertia ixx=\"0\" iyy=\"0\" "
      "izz=\"0\"/></inertial></link>" LINK(
          "a", "1") "<joint name=\"j\" type=\"continuous\"><parent link=\"base\"/><child link=\"a\"/></joint></robot>");
  assert_contains(g_warnings, "its inertial has no effect and is not checked: 'base'");
  spr_model_free(m);
  // the same root allowed to move must have a valid inertia
  expect_error_strict(
      HDR
      "<link name=\"base\"><inertial><mass value=\"3\"/><inertia ixx=\"0\" iyy=\"0\" izz=\"0\"/></inertial></link>"
      "<sprung:root type=\"floating\"/></robot>",
      "not positive definite", "fix_inertia");
  g_warnings[0] = 0;
  m = load_ok(
      HDR
      "<link name=\"world\"/><link name=\"arm\"><inertial><origin xyz=\"0.4 0 0\"/><mass value=\"2\"/>"
      "<inertia ixx=\"0.01\" iyy=\"0.05\" izz=\"0.05\"/></inertial></link>"
      "<joint name=\"shoulder\" type=\"revolute\"><parent link=\"world\"/><child link=\"arm\"/><origin xyz=\"0 0 1\"/>"
      "<axis xyz=\"0 1 0\"/><limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/></joint></robot>");
  assert_int_equal(m->nv, 1);
  assert_int_equal(m->root_type, SPR_ROOT_FIXED);
  sprData* d = fx_data(m);
  assert_int_equal(spr_forward(m, d), SPR_OK);
  // arm horizontal along +x, gravity -z, axis +y: the torque m g l about +y is positive
  assert_near(d->qdd[0], 2 * 9.81 * 0.4 / (0.05 + 2 * 0.4 * 0.4), 1e-12);
  spr_data_free(d);
  spr_model_free(m);
  // a floating joint from the world makes the root floating
  m = load_ok(HDR "<link name=\"world\"/>" LINK(
      "trunk",
      "5") "<joint name=\"free\" type=\"floating\"><parent link=\"world\"/><child link=\"trunk\"/><origin xyz=\"0 0 "
           "0.5\"/></joint></robot>");
  assert_int_equal(m->root_type, SPR_ROOT_FLOATING);
  assert_near(m->q0[2], 0.5, 0);
  spr_model_free(m);
}

// <?xml version="0.0"?> (pybullet) is read as XML 1.0, said once
static void test_xml_version(void** state) {
  (void)state;
  const char* xml = "<?xml version=\"0.0\" ?>\n<robot name=\"r\">" LINK("a", "1") "</robot>";
  sprModel* m = load_ok(xml);
  assert_contains(g_warnings, "is skipped: the file is read as XML 1.0, UTF-8");
  spr_model_free(m);
  // generated files: white space before the declaration (which XML forbids), with or without a good version
  m = load_ok("\n    <?xml version=\"0.0\" ?>\n<robot name=\"r\">" LINK("a", "1") "</robot>");
  spr_model_free(m);
  // line numbers are kept: the error is on line 3
  expect_error("\n<?xml version=\"0.0\"?>\n<robot name=\"r\"><link/></robot>", "t.urdf:3: <link>", "link has no name");
  m = load_ok("  \n<?xml version='1.0'?><robot name=\"r\">" LINK("a", "1") "</robot>");
  spr_model_free(m);
}

// <mimic>: a parallel gripper's fingers keep q2 = q1 (to 1e-9 over 0.5 s), and a coupling with
// multiplier 0.5 falls with the closed-form acceleration -(1 + 0.5) g / (1 + 0.25)
static void test_mimic_gripper(void** state) {
  (void)state;
  const char* xml =
      HDR "<link name=\"palm\">" INERTIAL("1", "0.01") "</link>"
      "<link name=\"left\">" INERTIAL("0.1", "1e-4") "</link><link name=\"right\">" INERTIAL("0.1", "1e-4") "</link>"
      "<joint name=\"q1\" type=\"prismatic\"><parent link=\"palm\"/><child link=\"left\"/><axis xyz=\"0 1 0\"/>"
      "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>"
      "<joint name=\"q2\" type=\"prismatic\"><parent link=\"palm\"/><child link=\"right\"/><axis xyz=\"0 -1 0\"/>"
      "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/><mimic joint=\"q1\"/></joint>"
      "<sprung:joint name=\"q1\" stiffness=\"40\" qd0=\"0.3\"/><sprung:joint name=\"q2\" damping=\"0.5\"/>"
      "<sprung:options integrator=\"rk4\" dt=\"1e-4\" gravity=\"0 -9.81 0\"/></robot>";
  sprModel* m = load_ok(xml);
  assert_contains(g_warnings, "follow their leader exactly");
  sprData* d = fx_data(m);
  assert_near(d->qd[1], 0.3, 0); // the follower starts on the constraint
  double worst = 0;
  for (int k = 0; k < 5000; k++) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    worst = fmax(worst, fabs(d->q[1] - d->q[0]));
  }
  assert_true(fabs(d->q[0]) > 1e-3);
  assert_true(worst < 1e-9);
  spr_data_free(d);
  spr_model_free(m);
  // two equal fingers along z, the follower at half the leader's travel plus 1 cm
  m = load_ok(HDR "<link name=\"palm\">" INERTIAL("1", "0.01") "</link>"
              "<link name=\"a\">" INERTIAL("0.1", "1e-4") "</link><link name=\"b\">" INERTIAL("0.1", "1e-4") "</link>"
              "<joint name=\"q1\" type=\"prismatic\"><parent link=\"palm\"/><child link=\"a\"/><axis xyz=\"0 0 1\"/>"
              "<limit lower=\"-10\" upper=\"10\" effort=\"1\" velocity=\"1\"/></joint>"
              "<joint name=\"q2\" type=\"prismatic\"><parent link=\"palm\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/>"
              "<limit lower=\"-10\" upper=\"10\" effort=\"1\" velocity=\"1\"/><mimic joint=\"q1\" multiplier=\"0.5\" offset=\"0.01\"/></joint>"
              "<sprung:options integrator=\"rk4\" dt=\"1e-4\"/></robot>");
  d = fx_data(m);
  assert_near(d->q[1], 0.01, 0);
  run(m, d, 5000);
  const double t = 0.5, a = -1.5 * 9.81 / 1.25;
  assert_near(d->q[0], 0.5 * a * t * t, 1e-9);
  assert_near(d->q[1], 0.5 * d->q[0] + 0.01, 1e-9);
  spr_data_free(d);
  spr_model_free(m);
  m = load_ok(HDR LINK("a", "1") LINK(
      "b", "1") "<joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/>"
                "<mimic joint=\"nope\"/></joint></robot>");
  assert_contains(g_warnings, "mimics joint 'nope', which does not exist: it moves on its own");
  spr_model_free(m);
}

// Repairs by default, link by link, each naming the rule and the change (MuJoCo's balanceinertia:
// the principal moments become their mean); under strict only an explicit fix_inertia repairs.
static void test_fix_inertia(void** state) {
  (void)state;
  const char* bad = MOVING("<mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"5\"/>") "</robot>";
  sprModel* m = load_ok(bad);
  assert_contains(g_warnings,
                  "link 'a': inertia repaired (rule: balance the principal moments to their mean): 1, 1, 5 "
                  "-> 2.33333, 2.33333, 2.33333 kg m^2");
  const double* I = m->body_inertia + 9 * spr_body_id(m, "a");
  for (int k = 0; k < 9; k++) assert_near(I[k], k % 4 == 0 ? 7.0 / 3 : 0, 1e-12); // (1 + 1 + 5) / 3, isotropic
  spr_model_free(m);
  g_warnings[0] = 0;
  sprUrdfOptions o = spr_urdf_options_default();
  o.strict = 1;
  o.fix_inertia = 1;
  // a zero inertia with mass 2: the mean is 0, so a 1 mm sphere's 0.4 m r^2
  m = load_opt(MOVING("<mass value=\"2\"/><inertia ixx=\"0\" iyy=\"0\" izz=\"0\"/>") "</robot>", &o);
  assert_contains(g_warnings, "link 'a': inertia repaired");
  assert_near(m->body_inertia[9 * spr_body_id(m, "a")], 0.4 * 2 * 1e-6, 1e-18);
  spr_model_free(m);
  // the file's fix_inertia="true" consents under strict too
  g_warnings[0] = 0;
  m = load_opt(MOVING("<mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"5\"/>")
               "<sprung:options fix_inertia=\"true\"/></robot>", &o);
  assert_contains(g_warnings, "inertia repaired");
  spr_model_free(m);
}

// a lower limit above the upper is swapped with a warning, refused under strict
static void test_swapped_limits(void** state) {
  (void)state;
  const char* xml = HDR LINK("base", "1") LINK("a", "1")
      "<joint name=\"knee\" type=\"revolute\"><parent link=\"base\"/><child link=\"a\"/><axis xyz=\"0 1 0\"/>"
      "<limit lower=\"0.5\" upper=\"-1\" effort=\"1\" velocity=\"1\"/></joint></robot>";
  sprModel* m = load_ok(xml);
  assert_contains(g_warnings,
                  "joint 'knee': lower limit 0.5 is above upper limit -1: repaired (rule: swap the limits) "
                  "to [-1, 0.5]");
  int j = spr_joint_id(m, "knee");
  assert_near(m->jnt_range[2 * j], -1, 0);
  assert_near(m->jnt_range[2 * j + 1], 0.5, 0);
  spr_model_free(m);
  expect_error_strict(xml, "joint 'knee': lower limit 0.5 is above upper limit -1", "refused under strict");
}

// root= replaces the file's root; contact= chooses where contact comes from; a floating model
// without any contact declaration gets its <collision> shapes, with a note
static void test_root_and_contact_options(void** state) {
  (void)state;
  const char* arm = HDR
      "<link name=\"base\"><inertial><mass value=\"2\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\"/>"
      "</inertial><collision><geometry><box size=\"0.2 0.2 0.1\"/></geometry></collision></link>" LINK(
          "a", "1") "<joint name=\"j\" type=\"continuous\"><parent link=\"base\"/><child link=\"a\"/></joint></robot>";
  // as the file says: welded to the world, points only (none declared), no geoms
  sprModel* m = load_ok(arm);
  assert_int_equal(m->root_type, SPR_ROOT_FIXED);
  assert_int_equal(spr_model_geom_count(m), 0);
  spr_model_free(m);
  g_warnings[0] = 0;
  sprUrdfOptions o = spr_urdf_options_default();
  o.root = SPR_ROOT_FLOATING;
  m = load_opt(arm, &o);
  assert_int_equal(m->root_type, SPR_ROOT_FLOATING);
  assert_int_equal(m->nq, 7 + 1);
  assert_near(m->q0[3], 1, 0); // identity quaternion
  assert_int_equal(spr_model_geom_count(m), 1);
  assert_contains(g_warnings,
                  "the model floats and declares no contact: its links' 1 <collision> shapes touch the ground");
  spr_model_free(m);
  g_warnings[0] = 0;
  o.contact = SPR_URDF_CONTACT_NONE;
  m = load_opt(arm, &o);
  assert_int_equal(spr_model_geom_count(m), 0);
  assert_contains(g_warnings, "contact=none: the model touches nothing");
  spr_model_free(m);
  g_warnings[0] = 0;
  o.contact = SPR_URDF_CONTACT_POINTS;
  m = load_opt(arm, &o);
  assert_int_equal(spr_model_geom_count(m), 0);
  assert_contains(g_warnings, "the model floats but declares no contact (contact=points)");
  spr_model_free(m);
  o.root = 17;
  char err[SPR_ERROR_SIZE] = "";
  assert_null(spr_urdf_parse_opt(arm, strlen(arm), "t.urdf", &o, err, sizeof err));
  assert_contains(err, "root type 17 is unknown");
  int c = -1;
  assert_int_equal(spr_urdf_contact_from_name("collision", &c), SPR_OK);
  assert_int_equal(c, SPR_URDF_CONTACT_COLLISION);
  assert_string_equal(spr_urdf_contact_name(SPR_URDF_CONTACT_NONE), "none");
  assert_int_equal(spr_urdf_contact_from_name("mesh", &c), SPR_ERR_INVALID);
}

// initial values outside the limits, and beyond 2 pi with limits, are warned about once
static void test_initial_value_warnings(void** state) {
  (void)state;
  sprModel* m = load_ok(HDR LINK("base", "1") LINK("a", "1") LINK(
      "b", "1") "<joint name=\"calf\" type=\"revolute\"><parent link=\"base\"/><child link=\"a\"/><axis xyz=\"0 1 0\"/>"
                "<limit lower=\"-2.7\" upper=\"-0.9\" effort=\"1\" velocity=\"1\"/></joint>"
                "<joint name=\"wrist\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 1 0\"/>"
                "<limit lower=\"-10\" upper=\"10\" effort=\"1\" velocity=\"1\"/></joint>"
                "<sprung:joint name=\"wrist\" q0=\"7\"/></robot>");
  assert_contains(g_warnings,
                  "1 joint(s) start outside their limits, where the limit spring throws them: 'calf' 0 "
                  "outside [-2.7, -0.9]");
  assert_contains(g_warnings, "1 revolute joint(s) with limits start beyond 2 pi: 'wrist' 7 rad");
  assert_int_equal(count_lines(g_warnings, "start outside their limits"), 1);
  spr_model_free(m);
}

// transmissions, gazebo and bullet's <contact>: one summary line
static void test_ignored_summary(void** state) {
  (void)state;
  sprModel* m = load_ok(HDR "<link name=\"a\">" INERTIAL(
      "1", "1") "<contact><lateral_friction value=\"1\"/></contact>"
                "<visual/><visual/></link><transmission name=\"t1\"/><transmission name=\"t2\"/>"
                "<gazebo reference=\"a\"/><gazebo/><gazebo/></robot>");
  assert_contains(g_warnings,
                  "ignored (no effect on the dynamics): 2 <visual>, 2 <transmission>, 3 <gazebo>, 1 <contact>");
  assert_int_equal(count_lines(g_warnings, "\n"), 1);
  spr_model_free(m);
}

#define DATA SPRUNG_SOURCE_DIR "/tests/data"

// meshes: package:// through the search path option, kept in the link frame; a missing file is
// a warning naming the paths searched; primitives become triangle sets
static void test_meshes(void** state) {
  (void)state;
  const char* xml = HDR "<link name=\"a\">" INERTIAL("1", "1")
      "<visual><origin xyz=\"1 0 0\" rpy=\"0 0 1.5707963267948966\"/><geometry><mesh filename=\"package://data/meshes/box.stl\" scale=\"2 2 2\"/></geometry>"
      "<material name=\"red\"><color rgba=\"1 0 0 1\"/></material></visual>"
      "<visual><geometry><mesh filename=\"package://nopkg/meshes/gone.dae\"/></geometry></visual>"
      "<collision><geometry><box size=\"0.1 0.2 0.3\"/></geometry></collision>"
      "<collision><geometry><cylinder radius=\"0.1\" length=\"0.2\"/></geometry></collision></link></robot>";
  sprUrdfOptions o = spr_urdf_options_default();
  o.package_path = "/nonexistent:" SPRUNG_SOURCE_DIR "/tests";
  sprModel* m = load_opt(xml, &o);
  assert_contains(g_warnings,
                  "mesh 'package://nopkg/meshes/gone.dae' not found (searched /nonexistent/nopkg/meshes/gone.dae");
  assert_int_equal(spr_model_visual_count(m), 1);
  assert_int_equal(spr_model_collision_count(m), 2);
  int body = -1;
  sprMesh mesh;
  double rgba[4];
  assert_int_equal(spr_model_visual(m, 0, &body, &mesh, rgba), SPR_OK);
  assert_int_equal(body, 0);
  assert_int_equal(mesh.nvert, 8);
  assert_near(rgba[0], 1, 0);
  assert_near(rgba[1], 0, 0);
  // box.stl spans x in [-0.05, 0.15]; scaled by 2 and turned by 90 deg about z, then shifted by 1 m in x:
  // y in [-0.1, 0.3], x in 1 + [-0.1, 0.1] (its y span [-0.07, 0.03] times 2, negated)
  double lo[3] = {1e9, 1e9, 1e9}, hi[3] = {-1e9, -1e9, -1e9};
  for (int i = 0; i < mesh.nvert; i++)
    for (int k = 0; k < 3; k++) lo[k] = fmin(lo[k], mesh.vert[3 * i + k]), hi[k] = fmax(hi[k], mesh.vert[3 * i + k]);
  assert_near(lo[1], -0.1, 1e-6);
  assert_near(hi[1], 0.3, 1e-6);
  assert_near(lo[0], 1 - 0.06, 1e-6);
  assert_near(hi[0], 1 + 0.14, 1e-6);
  assert_int_equal(spr_model_visual(m, 1, NULL, NULL, NULL), SPR_ERR_INVALID);
  // the primitives are closed: their mass properties are the solids' (box exactly; the
  // 24-sided cylinder's volume is (24/2pi) sin(2pi/24) of the round one's)
  double mass, com[3], I[9];
  char err[SPR_ERROR_SIZE];
  assert_int_equal(spr_model_collision(m, 0, NULL, &mesh), SPR_OK);
  assert_int_equal(spr_mesh_mass_properties(&mesh, 1000, &mass, com, I, err, sizeof err), SPR_OK);
  assert_near(mass, 1000 * 0.1 * 0.2 * 0.3, 1e-12);
  assert_near(I[0], mass / 12 * (0.04 + 0.09), 1e-14);
  assert_int_equal(spr_model_collision(m, 1, NULL, &mesh), SPR_OK);
  assert_int_equal(spr_mesh_mass_properties(&mesh, 1000, &mass, com, I, err, sizeof err), SPR_OK);
  assert_near(mass, 1000 * 0.5 * 24 * sin(2 * M_PI / 24) * 0.01 * 0.2, 1e-12);
  spr_model_free(m);
}

// spr_spec_file: a URDF read from disk lists itself first, then each mesh it names, each once
// (the same mesh on a visual and a collision element is one file)
static void test_files_read(void** state) {
  (void)state;
  const char* xml =
      HDR "<link name=\"base\">" INERTIAL("1", "1") "<visual><geometry><mesh filename=\"" DATA
                                                    "/meshes/box.stl\"/></geometry></visual>"
                                                    "<collision><geometry><mesh filename=\"" DATA
                                                    "/meshes/box.stl\"/></geometry></collision>"
                                                    "<collision><geometry><mesh filename=\"" DATA
                                                    "/meshes/icosahedron.obj\"/></geometry></collision></link></robot>";
  char path[512], err[SPR_ERROR_SIZE];
  snprintf(path, sizeof path, "%s/urdf_test_files.urdf", SPRUNG_BINARY_DIR);
  FILE* f = fopen(path, "w");
  assert_non_null(f);
  fputs(xml, f);
  fclose(f);
  sprSpec* s = spr_urdf_load(path, err, sizeof err);
  if (!s) fail_msg("%s", err);
  assert_int_equal(spr_spec_file_count(s), 3);
  assert_string_equal(spr_spec_file(s, 0), path);
  assert_contains(spr_spec_file(s, 1), "meshes/box.stl");
  assert_contains(spr_spec_file(s, 2), "meshes/icosahedron.obj");
  spr_spec_free(s);
  // a string has no file
  s = spr_urdf_parse(xml, strlen(xml), "text", err, sizeof err);
  assert_non_null(s);
  assert_int_equal(spr_spec_file_count(s), 2);
  spr_spec_free(s);
}

// mesh_density: a link without <inertial> takes its closed collision mesh's exact mass
// properties (box: m = rho a b c, I = m (b^2 + c^2) / 12; icosahedron: I = m s^2 (3 + sqrt 5) / 20)
static void test_mesh_density_inertia(void** state) {
  (void)state;
  const char* xml = HDR "<link name=\"base\">" INERTIAL("1", "1") "</link><link name=\"boxlink\">"
      "<collision><geometry><mesh filename=\"" DATA "/meshes/box.stl\"/></geometry></collision></link>"
      "<link name=\"ico\"><collision><origin xyz=\"0 0 -1\"/><geometry><mesh filename=\"" DATA "/meshes/icosahedron.obj\"/></geometry></collision></link>"
      "<joint name=\"j\" type=\"continuous\"><parent link=\"base\"/><child link=\"boxlink\"/></joint>"
      "<joint name=\"k\" type=\"continuous\"><parent link=\"boxlink\"/><child link=\"ico\"/></joint>"
      "<sprung:options mesh_density=\"1000\"/></robot>";
  sprModel* m = load_ok(xml);
  int b = spr_body_id(m, "boxlink"), c = spr_body_id(m, "ico");
  const double M = 1000 * 0.2 * 0.1 * 0.4;
  assert_near(m->body_mass[b], M, 1e-6 * M);
  assert_near(m->body_com[3 * b], 0.05, 1e-7);
  assert_near(m->body_com[3 * b + 1], -0.02, 1e-7);
  assert_near(m->body_inertia[9 * b], M / 12 * (0.01 + 0.16), 1e-6 * M / 12 * 0.17);
  assert_near(m->body_inertia[9 * b + 8], M / 12 * (0.04 + 0.01), 1e-6 * M / 12 * 0.05);
  const double s = 0.1, Mi = 1000 * 5.0 / 12 * (3 + sqrt(5)) * s * s * s, Ii = Mi * s * s * (3 + sqrt(5)) / 20;
  assert_near(m->body_mass[c], Mi, 1e-6 * Mi);
  assert_near(m->body_com[3 * c + 2], -1, 1e-7);
  assert_near(m->body_inertia[9 * c + 4], Ii, 1e-6 * Ii);
  assert_contains(g_warnings, "collision meshes' mass properties: 'boxlink (8 kg)'");
  spr_model_free(m);
}

// Fetch-free reproductions of the failure modes of corpus files that are not checked in
// (tests/data/urdf-public/MANIFEST.tsv, checked_in = no):
//  icub (CC-BY-SA): a moving link with mass and a zero inertia (r_hip_1) is refused, naming the
//    repair; repaired it loads. tiago (CC-BY-NC-ND): the triangle inequality, as
//    test_mass_and_inertia_errors. alex_psyonic_hands (CC-BY-NC-ND): <mimic> naming no joint, as
//    test_mimic_gripper. talos (LGPL): links with mass but singular inertia on fixed joints are fused.
static void test_public_failure_modes(void** state) {
  (void)state;
  const char* icub = MOVING("<mass value=\"0.7\"/><inertia ixx=\"0\" iyy=\"0\" izz=\"0\"/>") "</robot>";
  expect_error_strict(icub, "<link name=\"a\">: inertia is not positive definite", "fix_inertia=\"true\"");
  sprUrdfOptions o = spr_urdf_options_default();
  sprModel* m = load_opt(icub, &o);
  assert_near(m->body_mass[spr_body_id(m, "a")], 0.7, 0);
  spr_model_free(m);
  m = load_ok(HDR LINK(
      "base",
      "2") "<link name=\"ft\"><inertial><mass value=\"0.1\"/><inertia ixx=\"0\" iyy=\"0\" izz=\"0\"/></inertial></link>"
           "<joint name=\"w\" type=\"fixed\"><parent link=\"base\"/><child link=\"ft\"/><origin xyz=\"0 0 "
           "0.1\"/></joint>"
           "<sprung:root type=\"floating\"/></robot>");
  assert_int_equal(m->nbody, 1);
  assert_near(m->body_mass[0], 2.1, 1e-15);
  assert_near(m->body_com[2], 0.1 * 0.1 / 2.1, 1e-15);
  assert_contains(g_warnings, "whose own inertia is singular are fused into their parents (the sum is checked): 'ft'");
  spr_model_free(m);
}

// the coupling API refuses what it cannot solve, naming the joints
static void test_coupling_api(void** state) {
  (void)state;
  sprSpec* s = spr_spec_new();
  sprBodyDef b = spr_body_def_default();
  b.name = "base";
  spr_spec_add_body(s, &b);
  const char* names[3] = {"a", "b", "c"};
  for (int i = 0; i < 3; i++) {
    b.name = names[i];
    int id = spr_spec_add_body(s, &b);
    sprJointDef j = spr_joint_def_default();
    j.name = names[i];
    j.parent = 0;
    j.child = id;
    if (i == 2) j.type = SPR_JOINT_FIXED;
    assert_int_not_equal(spr_spec_add_joint(s, &j), SPR_NONE);
  }
  assert_int_equal(spr_spec_add_coupling(s, 1, 0, 2, 0), SPR_OK);
  assert_int_equal(spr_spec_add_coupling(s, 0, 1, 1, 0), SPR_ERR_INVALID);
  assert_contains(spr_spec_error(s), "cycle");
  assert_int_equal(spr_spec_add_coupling(s, 1, 0, 1, 0), SPR_ERR_INVALID);
  assert_contains(spr_spec_error(s), "already follows");
  assert_int_equal(spr_spec_add_coupling(s, 2, 0, 1, 0), SPR_ERR_INVALID);
  assert_contains(spr_spec_error(s), "distinct moving joints");
  assert_int_equal(spr_spec_add_coupling(s, 0, 0, 1, 0), SPR_ERR_INVALID);
  assert_int_equal(spr_spec_add_coupling(s, 0, 1, NAN, 0), SPR_ERR_INVALID);
  assert_int_equal(spr_spec_coupling_count(s), 1);
  char err[SPR_ERROR_SIZE];
  sprModel* m = spr_compile(s, err, sizeof err);
  assert_non_null(m);
  assert_int_equal(spr_model_coupling_count(m), 1);
  spr_model_free(m);
  spr_spec_free(s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup_teardown(test_files_read, setup, teardown),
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
      cmocka_unit_test_setup_teardown(test_massless_frames_fused, setup, teardown),
      cmocka_unit_test_setup_teardown(test_massless_moving_links, setup, teardown),
      cmocka_unit_test_setup_teardown(test_fixed_root_and_world_mount, setup, teardown),
      cmocka_unit_test_setup_teardown(test_xml_version, setup, teardown),
      cmocka_unit_test_setup_teardown(test_mimic_gripper, setup, teardown),
      cmocka_unit_test_setup_teardown(test_fix_inertia, setup, teardown),
      cmocka_unit_test_setup_teardown(test_swapped_limits, setup, teardown),
      cmocka_unit_test_setup_teardown(test_root_and_contact_options, setup, teardown),
      cmocka_unit_test_setup_teardown(test_initial_value_warnings, setup, teardown),
      cmocka_unit_test_setup_teardown(test_ignored_summary, setup, teardown),
      cmocka_unit_test_setup_teardown(test_meshes, setup, teardown),
      cmocka_unit_test_setup_teardown(test_mesh_density_inertia, setup, teardown),
      cmocka_unit_test_setup_teardown(test_public_failure_modes, setup, teardown),
      cmocka_unit_test_setup_teardown(test_coupling_api, setup, teardown),
  };
  return cmocka_run_group_tests_name("urdf", tests, NULL, NULL);
}
