/* labels: unit;hostile */
/* sprung tests — hostile/test_hostile.c: the library's side of issue 14 (no crash, no silent
 * success, no lost file). Edits through spec pointers re-checked by spr_compile, URDF typos and
 * unit mismatches, entity declarations, plugins from model files, divergence judged by the
 * model's own scales, NaN step sizes, traces written under a temporary name, O(n) set-up.
 * cli_hostile.sh covers the command line. */
#include <fcntl.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "fixtures.h"
#include "sprung/robots/robots.h"
#include "internal.h"
#include "sprung/events.h"
#include "sprung/units.h"

// this process's CPU time: the set-up's cost, not the machine's load (other tests run beside it)
static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

// a base and one link on a revolute joint
static sprSpec* two_bodies(void) {
  sprSpec* s = spr_spec_new();
  sprBodyDef a = fx_body("base", 1, 0, 0, 0, 1e-2), b = fx_body("link", 1, 0, 0, -0.1, 1e-2);
  spr_spec_add_body(s, &a);
  spr_spec_add_body(s, &b);
  assert_int_equal(fx_joint(s, "hinge", SPR_JOINT_REVOLUTE, 0, 1, 0, 0, 0, 0, 1, 0), 0);
  return s;
}

static void expect_compile_fails(sprSpec* s, const char* a, const char* b) {
  char err[SPR_ERROR_SIZE] = "";
  sprModel* m = spr_compile(s, err, sizeof err);
  if (m) fail_msg("compile succeeded; expected an error with '%s'", a);
  assert_contains(err, a);
  if (b) assert_contains(err, b);
}

// ---------------------------------------------------------------- spr_compile re-validates

static void test_compile_rechecks_pointer_edits(void** state) {
  (void)state;
  struct {
    const char* a;
    const char* b;
  } want[] = {{"child body 1000", "hinge"},
              {"parent body -7", "hinge"},
              {"unknown type 9", "hinge"},
              {"damping must be >= 0", "hinge"},
              {"stiffness must be >= 0", "hinge"},
              {"armature must be >= 0", "hinge"},
              {"limit_stiffness must be >= 0", "hinge"},
              {"lower limit 1 is above upper limit -1", "hinge"},
              {"root joint 'root': unknown type 9", NULL},
              {"contact 'foot': body 99 does not exist", NULL},
              {"q0 is not finite", "hinge"}};
  for (int k = 0; k < (int)(sizeof want / sizeof want[0]); k++) {
    sprSpec* s = two_bodies();
    sprJointDef* j = spr_spec_joint(s, 0);
    switch (k) {
      case 0: j->child = 1000; break;
      case 1: j->parent = -7; break;
      case 2: j->type = (sprJointType)9; break;
      case 3: j->damping = -2; break;
      case 4: j->stiffness = -1; break;
      case 5: j->armature = -1e-3; break;
      case 6: j->limit_stiffness = -5; break;
      case 7:
        j->limited = 1;
        j->lower = 1;
        j->upper = -1;
        break;
      case 8: spr_spec_root(s)->type = (sprRootType)9; break;
      case 9: {
        sprContactDef c = spr_contact_def_default();
        c.body = 1;
        c.name = "foot";
        assert_true(spr_spec_add_contact(s, &c) >= 0);
        spr_spec_contact(s, 0)->body = 99;
        break;
      }
      case 10: j->q0 = NAN; break;
    }
    expect_compile_fails(s, want[k].a, want[k].b);
    spr_spec_free(s);
  }
}

// ---------------------------------------------------------------- URDF

static const char* kHead =
    "<robot name=\"r\" xmlns:sprung=\"https://sprung.dev/urdf\">"
    "<link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\"/></inertial></link>"
    "<link name=\"b\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\"/></inertial></link>"
    "<joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 1 0\"/>";

static sprSpec* urdf(const char* joint_body, const char* robot_body, char* err, size_t errsz) {
  char xml[8192];
  snprintf(xml, sizeof xml, "%s%s</joint>\n%s</robot>", kHead, joint_body, robot_body);
  return spr_urdf_parse(xml, strlen(xml), "t.urdf", err, errsz);
}

static void expect_urdf_fails(const char* jb, const char* rb, const char* a, const char* b) {
  char err[SPR_ERROR_SIZE] = "";
  sprSpec* s = urdf(jb, rb, err, sizeof err);
  if (s) {
    spr_spec_free(s);
    fail_msg("URDF accepted; expected an error with '%s'", a);
  }
  assert_contains(err, "t.urdf:");
  assert_contains(err, a);
  if (b) assert_contains(err, b);
}

static void test_urdf_typos_and_units(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  sprSpec* ok = urdf("", "<sprung:joint name=\"j\" damping=\"0.5\" armature=\"2 g*cm^2\"/>", err, sizeof err);
  if (!ok) fail_msg("valid URDF refused: %s", err);
  assert_near(spr_spec_joint(ok, 0)->armature, 2e-7, 1e-20);
  spr_spec_free(ok);
  // robot-level <sprung:joint> values are checked like those inside <joint>
  expect_urdf_fails("", "<sprung:joint name=\"j\" damping=\"-2\"/>", "damping must be >= 0", "t.urdf:2:");
  expect_urdf_fails("", "<sprung:joint name=\"j\" stiffness=\"-1\"/>", "stiffness must be >= 0", NULL);
  expect_urdf_fails("", "<sprung:joint name=\"j\" armature=\"-1\"/>", "armature must be >= 0", NULL);
  expect_urdf_fails("", "<sprung:joint name=\"j\" limit_stiffness=\"-1\"/>", "limit_stiffness must be >= 0", NULL);
  expect_urdf_fails("<sprung:joint stiffness=\"-1\"/>", "", "stiffness must be >= 0", NULL);
  // unit mismatches
  expect_urdf_fails("", "<sprung:joint name=\"j\" damping=\"5cm\"/>", "damping", "plain number");
  expect_urdf_fails("", "<sprung:joint name=\"j\" armature=\"90deg\"/>", "armature", "does not fit");
  expect_urdf_fails("<dynamics damping=\"1mm\"/>", "", "damping", "plain number");
  // unknown attributes: named, with the file and line
  expect_urdf_fails("", "<sprung:root type_=\"slider\"/>", "unknown attribute 'type_'", "<sprung:root>");
  expect_urdf_fails("", "<sprung:options dtt=\"1e-3\"/>", "unknown attribute 'dtt'", NULL);
  expect_urdf_fails("", "<sprung:ground heigth=\"1\"/>", "unknown attribute 'heigth'", NULL);
  expect_urdf_fails("", "<sprung:joint name=\"j\" stifness=\"1\"/>", "unknown attribute 'stifness'", NULL);
  expect_urdf_fails("", "<sprung:contact link=\"b\" kk=\"1\"/>", "unknown contact parameter 'kk'", NULL);
  expect_urdf_fails("", "<sprung:actuator plugin=\"spring\" joint=\"j\" kk=\"1\"/>", "kk", NULL);
  // a table entry that is not a number is an error, not the end of the table
  expect_urdf_fails("", "<sprung:actuator plugin=\"impedance\" joint=\"j\" kp=\"1\" table=\"1 2 x 3\"/>",
                    "entry 3 'x 3' is not a finite number", NULL);
  // contact stiffness in N/mm is converted
  sprSpec* c = urdf("", "<sprung:contact link=\"b\" k=\"7.9N/mm\"/>", err, sizeof err);
  if (!c) fail_msg("contact with k in N/mm refused: %s", err);
  assert_near(spr_spec_contact(c, 0)->params.k, 7900.0, 1e-9);
  spr_spec_free(c);
}

// one 100 KB entity used 2,000 times: refused at its declaration, at once and without memory
static void test_urdf_entity_bomb(void** state) {
  (void)state;
  const size_t big = 100 * 1024;
  size_t cap = big + 2000 * 8 + 4096;
  char* xml = malloc(cap);
  assert_non_null(xml);
  size_t n = (size_t)snprintf(xml, cap, "<?xml version=\"1.0\"?>\n<!DOCTYPE robot [\n<!ENTITY e \"");
  memset(xml + n, 'x', big);
  n += big;
  n += (size_t)snprintf(xml + n, cap - n, "\">\n]>\n<robot name=\"");
  for (int i = 0; i < 2000; i++) n += (size_t)snprintf(xml + n, cap - n, "&e;");
  n += (size_t)snprintf(xml + n, cap - n, "\"><link name=\"a\"/></robot>");
  char err[SPR_ERROR_SIZE] = "";
  double t0 = now();
  sprSpec* s = spr_urdf_parse(xml, n, "bomb.urdf", err, sizeof err);
  double dt = now() - t0;
  assert_null(s);
  assert_contains(err, "bomb.urdf:3:");
  assert_contains(err, "entity declarations are not supported");
  assert_true(dt < 0.5); // was 20 s and 400 MB
  free(xml);
}

static void test_urdf_plugin_needs_permission(void** state) {
  (void)state;
  const char* xml =
      "<robot name=\"r\" xmlns:sprung=\"https://sprung.dev/urdf\"><link name=\"a\"><inertial><mass value=\"1\"/>"
      "<inertia ixx=\"1\" iyy=\"1\" izz=\"1\"/></inertial></link>\n<sprung:plugin "
      "path=\"/nonexistent/evil.so\"/></robot>";
  char err[SPR_ERROR_SIZE] = "";
  assert_null(spr_urdf_parse(xml, strlen(xml), "p.urdf", err, sizeof err));
  assert_contains(err, "p.urdf:2:");
  assert_contains(err, "--allow-plugins");
  // allowed: it tries to load the file (which does not exist)
  sprUrdfOptions allow = spr_urdf_options_default();
  allow.allow_plugins = 1;
  assert_null(spr_urdf_parse_opt(xml, strlen(xml), "p.urdf", &allow, err, sizeof err));
  assert_contains(err, "/nonexistent/evil.so");
  assert_null(strstr(err, "--allow-plugins"));
}

static void test_urdf_sizes_and_directories(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE] = "";
  // the length is refused before a byte is read (no 2 GiB buffer needed)
  const char small[] = "<robot/>";
  assert_null(spr_urdf_parse(small, (size_t)0x80000000u, "huge.urdf", err, sizeof err));
  assert_contains(err, "more than a URDF may hold");
  assert_null(spr_urdf_load(SPRUNG_SOURCE_DIR "/examples", err, sizeof err));
  assert_contains(err, "is a directory");
  // a path longer than the loader's folder buffer is refused, not cut (a cut path could name
  // another file, and the meshes beside it would be searched in the wrong folder)
  char longpath[5001];
  memset(longpath, 'a', sizeof longpath - 1);
  longpath[sizeof longpath - 1] = 0;
  assert_null(spr_urdf_load(longpath, err, sizeof err));
  assert_contains(err, "the path is longer than 4095 bytes");
}

// ---------------------------------------------------------------- divergence

// 1 g on a 100 N m/rad spring (radius of gyration 1 mm: omega = sqrt(k / I) = 1e5 rad/s): a
// stable oscillator at its automatic step. The period and amplitude after 1000 steps match
// the closed form q(t) = q0 cos(omega t) to the semi-implicit Euler's phase error.
static void test_light_stiff_model_runs(void** state) {
  (void)state;
  sprSpec* s = spr_spec_new();
  sprBodyDef base = fx_body("base", 1, 0, 0, 0, 1), bob = fx_body("bob", 1e-3, 0, 0, 0, 1e-9);
  spr_spec_add_body(s, &base);
  spr_spec_add_body(s, &bob);
  int j = fx_joint(s, "spring", SPR_JOINT_REVOLUTE, 0, 1, 0, 0, 0, 0, 1, 0);
  spr_spec_joint(s, j)->stiffness = 100;
  spr_spec_joint(s, j)->q0 = 0.5;
  sprOptions o = spr_spec_options(s);
  o.gravity[2] = 0;
  spr_spec_set_options(s, &o);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  const double w = sqrt(100 / 1e-9), h = m->opt.timestep;
  assert_true(h <= 0.02 / w * 1.0000001);
  for (int k = 0; k < 1000; k++) {
    sprStatus st = spr_step(m, d);
    if (st != SPR_OK) fail_msg("step %d: %s", k, d->error);
  }
  // symplectic Euler: |q| stays within the amplitude (energy error O(omega h) = 2 %)
  assert_near(d->q[0], 0.5 * cos(w * d->time), 0.5 * 0.05);
  spr_data_free(d);
  spr_model_free(m);
}

// the same oscillator at ten times its stability limit h = 2 / omega: caught at once, with the
// time, the joint and the advice to reduce the step
static void test_blowup_caught_with_advice(void** state) {
  (void)state;
  sprSpec* s = spr_spec_new();
  sprBodyDef base = fx_body("base", 1, 0, 0, 0, 1), bob = fx_body("bob", 1e-3, 0, 0, 0, 1e-9);
  spr_spec_add_body(s, &base);
  spr_spec_add_body(s, &bob);
  int j = fx_joint(s, "spring", SPR_JOINT_REVOLUTE, 0, 1, 0, 0, 0, 0, 1, 0);
  spr_spec_joint(s, j)->stiffness = 100;
  spr_spec_joint(s, j)->q0 = 0.5;
  fx_set_dt(s, 20.0 / sqrt(100 / 1e-9), SPR_INTEGRATOR_EULER);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  sprStatus st = SPR_OK;
  int k = 0;
  for (; k < 50 && st == SPR_OK; k++) st = spr_step(m, d);
  assert_int_equal(st, SPR_ERR_DIVERGED);
  assert_true(k <= 5);
  assert_contains(d->error, "'spring'");
  assert_contains(d->error, "t = ");
  assert_contains(d->error, "reduce the time step");
  assert_true(isfinite(d->q[0]));
  spr_data_free(d);
  spr_model_free(m);
}

// a plugin that returns 1e300 N m: a small step cannot help, and the message does not say it can
static void huge_compute(const sprActuatorCompute* io) { io->out->tau[0] = 1e300; }
static const sprActuatorPlugin kHuge = {SPR_PLUGIN_TABLE_HEADER, .name = "hostile_huge", .summary = "returns 1e300 N m",
                                        .njoint = 1, .compute = huge_compute};

static void test_huge_force_caught(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  assert_int_equal(spr_plugin_register(&kHuge, err, sizeof err), SPR_OK);
  sprSpec* s = two_bodies();
  int jt[1] = {0};
  assert_true(spr_spec_add_actuator(s, "hostile_huge", "boom", jt, 1) >= 0);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  assert_int_equal(spr_step(m, d), SPR_ERR_DIVERGED);
  assert_contains(d->error, "'hinge'");
  assert_contains(d->error, "check the forces");
  spr_data_free(d);
  spr_model_free(m);
}

static void test_nan_step_is_an_error(void** state) {
  (void)state;
  sprSpec* s = two_bodies();
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  assert_int_equal(spr_step_event(m, d, NAN, NULL), SPR_ERR_INVALID);
  assert_contains(d->error, "not a finite number");
  assert_int_equal(spr_step_event(m, d, INFINITY, NULL), SPR_ERR_INVALID);
  assert_int_equal(spr_run_until(m, d, NAN, NULL), SPR_ERR_INVALID);
  assert_int_equal(spr_run_until(m, d, INFINITY, NULL), SPR_ERR_INVALID);
  assert_near(d->time, 0.0, 0.0);
  spr_data_free(d);
  spr_model_free(m);
}

// ---------------------------------------------------------------- set-up is O(n)

static long rss_kb(void) {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss;
}

static sprSpec* chain(int n) {
  sprSpec* s = spr_spec_new();
  char nm[32];
  for (int i = 0; i < n; i++) {
    snprintf(nm, sizeof nm, "b%d", i);
    sprBodyDef b = fx_body(nm, 0.1, 0.02, 0, -0.05, 1e-3);
    assert_true(spr_spec_add_body(s, &b) == i);
  }
  for (int i = 1; i < n; i++) {
    snprintf(nm, sizeof nm, "j%d", i);
    assert_true(fx_joint(s, nm, i % 3 ? SPR_JOINT_REVOLUTE : SPR_JOINT_PRISMATIC, i - 1, i, 0, 0, -0.1, 0, 1, 0) >= 0);
    spr_spec_joint(s, i - 1)->stiffness = 1;
    spr_spec_joint(s, i - 1)->q0 = 0.01 * (i % 7);
  }
  return s;
}

// The O(n) mass-matrix diagonal equals the diagonal of spr_mass_matrix (n RNEA passes, an
// independent computation) on a branched, offset, floating model.
static void test_mass_diag_matches_rnea(void** state) {
  (void)state;
  sprSpec* s = chain(9);
  sprJointDef br = spr_joint_def_default();
  sprBodyDef b = fx_body("branch", 0.3, 0.1, 0.05, 0, 2e-3);
  b.inertia[3] = 1e-4;
  int id = spr_spec_add_body(s, &b);
  br.name = "to_branch";
  br.parent = 2;
  br.child = id;
  br.pos[0] = 0.2;
  br.rpy[0] = 0.3;
  br.axis[0] = 1;
  br.axis[2] = 1;
  assert_true(spr_spec_add_joint(s, &br) >= 0);
  sprRootDef r = spr_root_def_default();
  r.type = SPR_ROOT_FLOATING;
  r.pos[2] = 1;
  r.rpy[1] = 0.2;
  assert_int_equal(spr_spec_set_root(s, &r), SPR_OK);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  double* M = malloc((size_t)m->nv * m->nv * sizeof(double));
  double* Md = malloc((size_t)m->nv * sizeof(double));
  assert_int_equal(spr_mass_matrix(m, d, M), SPR_OK);
  assert_int_equal(spr__mass_diag(m, d->q, Md), 0);
  for (int k = 0; k < m->nv; k++) assert_rel(Md[k], M[k * m->nv + k], 1e-12);
  free(M);
  free(Md);
  spr_data_free(d);
  spr_model_free(m);
}

static double setup_seconds(int n, long* grew_kb) {
  long rss0 = rss_kb();
  double t0 = now();
  sprSpec* s = chain(n);
  char err[SPR_ERROR_SIZE];
  sprModel* m = spr_compile(s, err, sizeof err);
  double dt = now() - t0;
  spr_spec_free(s);
  if (!m) fail_msg("%s", err);
  *grew_kb = rss_kb() - rss0;
  assert_true(m->timestep_suggested > 0);
  spr_model_free(m);
  return dt;
}

// A 10,000-link chain: spec and compile in under a second and 100 MB (they were 56 s and 834 MB
// with per-DOF RNEA passes and an n x n matrix in the time-step chooser), and four times the
// links cost at most about four times the time (a quadratic set-up would cost 16 times). The
// absolute bounds hold for the optimised build (NDEBUG); the sanitizer builds check the ratio.
// The Bullet backend's data (spr_data_new) is not counted: btMultiBody allocates n^2 doubles.
static void test_chain_setup_is_linear(void** state) {
  (void)state;
  long g1, g4;
  double t1 = setup_seconds(2500, &g1);
  double t4 = setup_seconds(10000, &g4);
  print_message("chain set-up: 2,500 links %.3f s, 10,000 links %.3f s (peak RSS grew %ld KB)\n", t1, t4, g1 + g4);
  assert_true(t4 < 8.0 * t1 + 0.05);
#ifdef NDEBUG
  assert_true(t4 < 1.0);
  assert_true(g1 + g4 < 100 * 1024);
#endif
}

// ---------------------------------------------------------------- traces

static void file_text(const char* path, char* buf, size_t n) {
  FILE* f = fopen(path, "rb");
  size_t k = f ? fread(buf, 1, n - 1, f) : 0;
  buf[k] = 0;
  if (f) fclose(f);
}

static void test_trace_temporary_and_abort(void** state) {
  (void)state;
  char dir[] = "/tmp/sprung_hostile_XXXXXX";
  assert_non_null(mkdtemp(dir));
  char path[256];
  snprintf(path, sizeof path, "%s/run.csv", dir);
  FILE* f = fopen(path, "w");
  fputs("precious\n", f);
  fclose(f);
  sprSpec* s = two_bodies();
  // joint names with a comma and a quote are quoted in the header (RFC 4180)
  sprBodyDef c = fx_body("c", 1, 0, 0, 0, 1e-2);
  spr_spec_add_body(s, &c);
  assert_true(fx_joint(s, "a,b\"c", SPR_JOINT_REVOLUTE, 1, 2, 0, 0, 0, 0, 1, 0) >= 0);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  char err[SPR_ERROR_SIZE], buf[4096];
  sprTrace* t = spr_trace_open(m, path, err, sizeof err);
  assert_non_null(t);
  assert_int_equal(spr_trace_write(t, m, d), SPR_OK);
  file_text(path, buf, sizeof buf);
  assert_string_equal(buf, "precious\n"); // not touched while the trace is open
  spr_trace_abort(t);
  file_text(path, buf, sizeof buf);
  assert_string_equal(buf, "precious\n"); // nor after an aborted run
  t = spr_trace_open(m, path, err, sizeof err);
  assert_int_equal(spr_trace_write(t, m, d), SPR_OK);
  assert_int_equal(spr_trace_close(t), SPR_OK);
  file_text(path, buf, sizeof buf);
  assert_contains(buf, "t,q:hinge,\"q:a,b\"\"c\",qd:hinge");
  // no temporary file is left behind
  char cmd[512];
  snprintf(cmd, sizeof cmd, "ls %s | grep -c tmp- >/dev/null", dir);
  assert_int_not_equal(system(cmd), 0);
  // a name with a newline is refused
  remove(path);
  rmdir(dir);
  spr_data_free(d);
  spr_model_free(m);
  s = two_bodies();
  spr_spec_add_body(s, &c);
  assert_true(fx_joint(s, "new\nline", SPR_JOINT_REVOLUTE, 1, 2, 0, 0, 0, 0, 1, 0) >= 0);
  m = fx_compile(s);
  spr_spec_free(s);
  char never[64]; // this process's own name: other test runs on the machine cannot interfere
  snprintf(never, sizeof never, "/tmp/sprung_never_%ld.csv", (long)getpid());
  assert_null(spr_trace_open(m, never, err, sizeof err));
  assert_contains(err, "control character");
  assert_int_equal(access(never, F_OK), -1);
  spr_model_free(m);
}

// ---------------------------------------------------------------- numbers

static void test_quantities_strict(void** state) {
  (void)state;
  double v = 0;
  char err[SPR_ERROR_SIZE];
  assert_int_equal(spr_parse_quantity("5deg", "", &v, err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, "plain number");
  assert_int_equal(spr_parse_quantity("1e400", "m", &v, err, sizeof err), SPR_ERR_INVALID);
  assert_int_equal(spr_parse_quantity("1e308 N/mm", "N/m", &v, err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, "finite");
  assert_int_equal(spr_parse_quantity("10abc", "s", &v, err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, "unknown unit 'abc'");
  assert_int_equal(spr_parse_quantity("7.9N/mm", "N/m", &v, err, sizeof err), SPR_OK);
  assert_near(v, 7900, 1e-9);
  sprContactParams p = spr_biobiped_contact();
  assert_int_equal(spr_contact_params_set(&p, "k", "7.9N/mm", err, sizeof err), SPR_OK);
  assert_near(p.k, 7900, 1e-9);
  assert_int_equal(spr_contact_params_set(&p, "mu_k", "0.5deg", err, sizeof err), SPR_ERR_INVALID);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_compile_rechecks_pointer_edits),
      cmocka_unit_test(test_urdf_typos_and_units),
      cmocka_unit_test(test_urdf_entity_bomb),
      cmocka_unit_test(test_urdf_plugin_needs_permission),
      cmocka_unit_test(test_urdf_sizes_and_directories),
      cmocka_unit_test(test_light_stiff_model_runs),
      cmocka_unit_test(test_blowup_caught_with_advice),
      cmocka_unit_test(test_huge_force_caught),
      cmocka_unit_test(test_nan_step_is_an_error),
      cmocka_unit_test(test_mass_diag_matches_rnea),
      cmocka_unit_test(test_chain_setup_is_linear),
      cmocka_unit_test(test_trace_temporary_and_abort),
      cmocka_unit_test(test_quantities_strict),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
