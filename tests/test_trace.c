/* labels: unit */
/* sprung tests — test_trace.c: the pose trace (SPR_TRACE_POSES): the drawing shapes derived from
 * the inertia against the closed form of a uniform box, the pose columns against the data they
 * were written from, and the contact forces against the total ground reaction; the ground force
 * per link with collision geoms. */
#include "fixtures.h"
#include "sprung/robots/register.h"

#include <stdlib.h>

#define TRACE_PATH SPRUNG_BINARY_DIR "/test_trace.csv"

// read the whole file
static char* slurp(const char* path) {
  FILE* f = fopen(path, "r");
  assert_non_null(f);
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char* s = malloc((size_t)n + 1);
  assert_non_null(s);
  assert_int_equal(fread(s, 1, (size_t)n, f), (size_t)n);
  s[n] = 0;
  fclose(f);
  return s;
}

// the uniform box a x b x c of mass m: I = m/12 (b^2 + c^2, a^2 + c^2, a^2 + b^2)
static sprBodyDef box_body(const char* name, double m, double a, double b, double c) {
  sprBodyDef d = fx_body(name, m, 0.01, 0.02, -0.03, 0);
  d.inertia[0] = m / 12 * (b * b + c * c);
  d.inertia[1] = m / 12 * (a * a + c * c);
  d.inertia[2] = m / 12 * (a * a + b * b);
  return d;
}

static int cmp(const void* a, const void* b) {
  double x = *(const double*)a, y = *(const double*)b;
  return x < y ? -1 : x > y;
}

// the `# body` line of body `name`: shape, dims, com, quat
static void body_line(const char* text, const char* name, char* shape, double* dim, double* com, double* q) {
  char key[64];
  snprintf(key, sizeof key, " %s\n", name);
  for (const char* l = text; (l = strstr(l, "# body ")); l++) {
    const char* e = strchr(l, '\n');
    if (!e || e - l < (long)strlen(key) || strncmp(e - strlen(key) + 1, key, strlen(key))) continue;
    int idx, par;
    double mass;
    int n = sscanf(l + 7, "%d %d %lf %15s %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf", &idx, &par, &mass, shape, &dim[0],
                   &dim[1], &dim[2], &com[0], &com[1], &com[2], &q[0], &q[1], &q[2], &q[3]);
    assert_int_equal(n, 14);
    return;
  }
  fail_msg("no '# body' line for %s", name);
}

static void test_shapes_from_inertia(void** state) {
  (void)state;
  sprSpec* s = spr_spec_new();
  sprBodyDef base = fx_body("base", 1, 0, 0, 0, 0.01);
  int b0 = spr_spec_add_body(s, &base);
  sprBodyDef bx = box_body("brick", 3, 0.1, 0.2, 0.35);
  sprBodyDef rod = box_body("rod", 2, 0.05, 0.05, 0.5);
  int b1 = spr_spec_add_body(s, &bx), b2 = spr_spec_add_body(s, &rod);
  assert_true(fx_joint(s, "j1", SPR_JOINT_REVOLUTE, b0, b1, 0, 0, 0, 0, 1, 0) >= 0);
  assert_true(fx_joint(s, "j2", SPR_JOINT_REVOLUTE, b0, b2, 0.3, 0, 0, 0, 1, 0) >= 0);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  char err[SPR_ERROR_SIZE];
  sprTrace* t = spr_trace_open_opt(m, TRACE_PATH, SPR_TRACE_POSES, err, sizeof err);
  assert_non_null(t);
  assert_int_equal(spr_trace_write(t, m, d), SPR_OK);
  assert_int_equal(spr_trace_close(t), SPR_OK);
  char* text = slurp(TRACE_PATH);
  assert_contains(text, "# planar 1\n"); // fixed base, every joint about y
  char shape[16];
  double dim[3], com[3], q[4];
  // the brick: the box of its principal moments is the box itself (edges in some axis order)
  body_line(text, "brick", shape, dim, com, q);
  assert_string_equal(shape, "box");
  qsort(dim, 3, sizeof dim[0], cmp);
  assert_near(dim[0], 0.1, 1e-5);
  assert_near(dim[1], 0.2, 1e-5);
  assert_near(dim[2], 0.35, 1e-5);
  assert_near(com[0], 0.01, 1e-9);
  assert_near(com[2], -0.03, 1e-9);
  // the rod (0.05 x 0.05 x 0.5): a capsule 0.5 long, radius 0.025, its axis along body z
  body_line(text, "rod", shape, dim, com, q);
  assert_string_equal(shape, "capsule");
  assert_near(dim[0], 0.5, 1e-5);
  assert_near(dim[1], 0.025, 1e-5);
  double R[9];
  // the shape's x axis in body axes: first column of R(q)
  R[0] = 1 - 2 * (q[2] * q[2] + q[3] * q[3]);
  R[3] = 2 * (q[1] * q[2] + q[0] * q[3]);
  R[6] = 2 * (q[1] * q[3] - q[0] * q[2]);
  assert_near(fabs(R[6]), 1, 1e-5);
  assert_near(R[0], 0, 1e-5);
  assert_near(R[3], 0, 1e-5);
  free(text);
  remove(TRACE_PATH);
  spr_data_free(d);
  spr_model_free(m);
}

static double field(const char* header, const char* row, const char* name) {
  // column index of name in the header, then that field of row
  int idx = 0;
  const char* p = header;
  size_t n = strlen(name);
  for (;;) {
    if (!strncmp(p, name, n) && (p[n] == ',' || p[n] == '\n')) break;
    p = strchr(p, ',');
    if (!p || p > strchr(header, '\n')) fail_msg("no column %s", name);
    p++;
    idx++;
  }
  const char* r = row;
  for (int i = 0; i < idx; i++) r = strchr(r, ',') + 1;
  return strtod(r, NULL);
}

static void test_pose_columns(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  sprSpec* s = spr_urdf_load(SPRUNG_SOURCE_DIR "/examples/urdf/biped7.urdf", err, sizeof err);
  if (!s) fail_msg("%s", err);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  sprTrace* t = spr_trace_open_opt(m, TRACE_PATH, SPR_TRACE_POSES, err, sizeof err);
  assert_non_null(t);
  assert_int_equal(spr_trace_write(t, m, d), SPR_OK);
  for (int k = 0; k < 2500; k++) assert_int_equal(spr_step(m, d), SPR_OK); // 0.25 s: standing on the ground
  assert_int_equal(spr_trace_write(t, m, d), SPR_OK);
  assert_int_equal(spr_trace_close(t), SPR_OK);
  char* text = slurp(TRACE_PATH);
  const char* header = strstr(text, "\nt,") + 1;
  const char* row = strchr(header, '\n') + 1;
  row = strchr(row, '\n') + 1; // the second row: after the steps
  int ncomma = 0;
  for (const char* p = header; *p != '\n'; p++) ncomma += *p == ',';
  // the header names every column, geometry lines count for nothing
  {
    sprTrace* t2 = spr_trace_open_opt(m, TRACE_PATH ".2", SPR_TRACE_POSES, err, sizeof err);
    assert_int_equal(spr_trace_ncolumns(t2), ncomma + 1);
    spr_trace_close(t2);
    remove(TRACE_PATH ".2");
  }
  for (int b = 0; b < m->nbody; b++) {
    char c[96];
    static const char* const pn[3] = {"px", "py", "pz"};
    for (int k = 0; k < 3; k++) {
      snprintf(c, sizeof c, "%s:%s", pn[k], m->body_name[b]);
      assert_near(field(header, row, c), d->body_xpos[3 * b + k], 1e-8);
    }
    double q[4];
    static const char* const qn[4] = {"qw", "qx", "qy", "qz"};
    for (int k = 0; k < 4; k++) {
      snprintf(c, sizeof c, "%s:%s", qn[k], m->body_name[b]);
      q[k] = field(header, row, c);
    }
    // the quaternion gives back the rotation matrix the data holds
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    const double R[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
                         2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                         2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
    for (int k = 0; k < 9; k++) assert_near(R[k], d->body_xrot[9 * b + k], 1e-8);
  }
  // the contact forces add up to the total ground reaction, which carries the weight at rest
  double F[3] = {0, 0, 0};
  for (int c = 0; c < m->ncontact; c++) {
    static const char* const fn[3] = {"cf_x", "cf_y", "cf_z"};
    char name[96];
    for (int k = 0; k < 3; k++) {
      snprintf(name, sizeof name, "%s:%s", fn[k], m->con_name[c]);
      F[k] += field(header, row, name);
    }
  }
  assert_near(F[0], field(header, row, "grf_x"), 1e-6);
  assert_near(F[2], field(header, row, "grf_z"), 1e-6);
  assert_true(F[2] > 0);
  free(text);
  // without the flag: no '#' lines, the header is the first line
  t = spr_trace_open(m, TRACE_PATH, err, sizeof err);
  assert_int_equal(spr_trace_write(t, m, d), SPR_OK);
  assert_int_equal(spr_trace_close(t), SPR_OK);
  text = slurp(TRACE_PATH);
  assert_true(text[0] == 't' && text[1] == ',');
  assert_null(strstr(text, "px:"));
  free(text);
  // unknown flags are refused with a message
  err[0] = 0;
  assert_null(spr_trace_open_opt(m, TRACE_PATH, 0x10, err, sizeof err));
  assert_contains(err, "flags");
  remove(TRACE_PATH);
  spr_data_free(d);
  spr_model_free(m);
}

// per-link ground force of links with collision geoms: a box (the URDF way: a <collision> shape
// turned into a link geom) resting on the ground carries m g on its own column, and a body
// standing on two feet (each a link with a box geom, fixed to it symmetrically) puts M g / 2 on
// each foot's; the per-link columns add up to grf_z, and the pose trace carries each link's
// centre of pressure (under the foot's centre at rest)
static void test_link_ground_force(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  for (int feet = 0; feet < 2; feet++) {
    sprSpec* s = spr_spec_new();
    sprBodyDef base = box_body(feet ? "trunk" : "box", 2.0, 0.3, 0.2, 0.1);
    base.com[0] = base.com[1] = base.com[2] = 0;
    spr_spec_add_body(s, &base);
    sprRootDef r = spr_root_def_default();
    r.type = SPR_ROOT_FLOATING;
    r.pos[2] = feet ? 0.07 : 0.05;
    assert_int_equal(spr_spec_set_root(s, &r), SPR_OK);
    sprContactParams p = spr_contact_params_default();
    p.k = 1e5;
    p.c = 400;
    sprGeomDef g = spr_geom_def_default();
    g.shape = SPR_SHAPE_BOX;
    if (!feet) {
      g.body = 0;
      g.size[0] = 0.3;
      g.size[1] = 0.2;
      g.size[2] = 0.1;
      assert_int_equal(spr_spec_add_collision_shape(s, &g), SPR_OK);
      assert_int_equal(spr_spec_use_collision(s, 0, &p), 1);
    } else {
      const char* name[2] = {"left", "right"};
      for (int k = 0; k < 2; k++) {
        sprBodyDef f = box_body(name[k], 0.5, 0.06, 0.06, 0.02);
        f.com[0] = f.com[1] = f.com[2] = 0;
        int b = spr_spec_add_body(s, &f);
        assert_true(fx_joint(s, name[k], SPR_JOINT_FIXED, 0, b, k ? 0.1 : -0.1, 0, -0.06, 0, 0, 1) >= 0);
        g.body = b;
        g.size[0] = g.size[1] = 0.06;
        g.size[2] = 0.02;
        g.params = p;
        assert_int_not_equal(spr_spec_add_geom(s, &g), SPR_NONE);
      }
    }
    sprOptions o = spr_spec_options(s);
    o.timestep = 1e-4;
    assert_int_equal(spr_spec_set_options(s, &o), SPR_OK);
    sprModel* m = fx_compile(s);
    spr_spec_free(s);
    sprData* d = fx_data(m);
    for (int k = 0; k < 20000; k++) assert_int_equal(spr_step(m, d), SPR_OK); // 2 s: at rest
    sprTrace* t = spr_trace_open_opt(m, TRACE_PATH, SPR_TRACE_POSES, err, sizeof err);
    assert_non_null(t);
    assert_int_equal(spr_trace_write(t, m, d), SPR_OK);
    assert_int_equal(spr_trace_close(t), SPR_OK);
    char* text = slurp(TRACE_PATH);
    const char* header = strstr(text, "\nt,") + 1;
    const char* row = strchr(header, '\n') + 1;
    const double mg = (feet ? 3.0 : 2.0) * 9.81, z = field(header, row, "grf_z");
    assert_rel(z, mg, 1e-6);
    assert_near(field(header, row, "grf_x"), 0, 1e-9);
    double sum = 0;
    for (int b = feet ? 1 : 0; b < m->nbody; b++) {
      char c[96];
      snprintf(c, sizeof c, "grf_z:%s", m->body_name[b]);
      const double fz = field(header, row, c);
      assert_rel(fz, feet ? mg / 2 : mg, 1e-6);
      sum += fz;
      snprintf(c, sizeof c, "cop_x:%s", m->body_name[b]);
      assert_near(field(header, row, c), d->body_xpos[3 * b], 1e-6);
      snprintf(c, sizeof c, "cop_z:%s", m->body_name[b]);
      assert_near(field(header, row, c), 0, 1e-3); // on the ground
    }
    assert_near(sum, z, 1e-9 * mg);
    if (feet) assert_null(strstr(header, "grf_z:trunk")); // no geoms: no columns
    free(text);
    remove(TRACE_PATH);
    spr_data_free(d);
    spr_model_free(m);
  }
}

// a visual mesh of 20 000 triangles (a 100 x 100 grid folded into a tube) goes into the trace
// thinned to at most 4000, inside the original's bounding box, every index a vertex
static void test_mesh_thinning(void** state) {
  (void)state;
  enum { G = 101 };
  sprMesh me = {G * G, 2 * (G - 1) * (G - 1), malloc(sizeof(double) * 3 * G * G),
                malloc(sizeof(int) * 6 * (G - 1) * (G - 1))};
  assert_non_null(me.vert);
  assert_non_null(me.tri);
  for (int i = 0; i < G; i++)
    for (int j = 0; j < G; j++) {
      double a = 2 * M_PI * i / (G - 1);
      double* v = me.vert + 3 * (i * G + j);
      v[0] = 0.05 * cos(a);
      v[1] = 0.05 * sin(a);
      v[2] = -0.4 * j / (G - 1);
    }
  int nt = 0;
  for (int i = 0; i + 1 < G; i++)
    for (int j = 0; j + 1 < G; j++) {
      int a = i * G + j, b = a + G, c = a + 1, d = b + 1;
      int* t = me.tri + 3 * nt;
      t[0] = a;
      t[1] = b;
      t[2] = c;
      t[3] = c;
      t[4] = b;
      t[5] = d;
      nt += 2;
    }
  sprSpec* s = spr_spec_new();
  sprBodyDef base = fx_body("base", 1, 0, 0, 0, 0.01), arm = fx_body("arm", 1, 0, 0, -0.2, 0.01);
  int b0 = spr_spec_add_body(s, &base), b1 = spr_spec_add_body(s, &arm);
  assert_true(fx_joint(s, "j", SPR_JOINT_REVOLUTE, b0, b1, 0, 0, 1, 0, 1, 0) >= 0);
  assert_true(spr_spec_add_mesh(s, b1, SPR_MESH_VISUAL, &me, NULL, NULL, NULL) >= 0);
  free(me.vert);
  free(me.tri);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  char err[SPR_ERROR_SIZE];
  sprTrace* t = spr_trace_open_opt(m, TRACE_PATH, SPR_TRACE_POSES, err, sizeof err);
  assert_non_null(t);
  assert_int_equal(spr_trace_close(t), SPR_OK);
  char* text = slurp(TRACE_PATH);
  const char* l = strstr(text, "# mesh ");
  assert_non_null(l);
  int body, nv, ntri;
  assert_int_equal(sscanf(l, "# mesh %d %d %d", &body, &nv, &ntri), 3);
  assert_int_equal(body, 1);
  print_message("a 20000-triangle mesh thinned to %d triangles, %d vertices\n", ntri, nv);
  assert_true(ntri <= 4000 && ntri >= 500);
  int gotv = 0, gott = 0;
  for (const char* p = text; (p = strstr(p, "\n# m")); p++) {
    const int tri = p[4] == 't';
    if (p[4] != 'v' && p[4] != 't') continue;
    if (p[5] != ' ') continue;
    for (const char* q = p + 6; *q && *q != '\n';) {
      char* e;
      double x = strtod(q, &e);
      if (e == q) break;
      if (tri) {
        assert_true(x >= 0 && x < nv);
        gott++;
      } else {
        const int k = gotv % 3;
        assert_true(k == 2 ? (x >= -0.4 - 1e-9 && x <= 1e-9) : fabs(x) <= 0.05 + 1e-9);
        gotv++;
      }
      q = e;
    }
  }
  assert_int_equal(gotv, 3 * nv);
  assert_int_equal(gott, 3 * ntri);
  free(text);
  remove(TRACE_PATH);
  spr_data_free(d);
  spr_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_shapes_from_inertia),
      cmocka_unit_test(test_pose_columns),
      cmocka_unit_test(test_link_ground_force),
      cmocka_unit_test(test_mesh_thinning),
  };
  // biped7.urdf names preset="biobiped", which the models layer registers
  char err[SPR_ERROR_SIZE];
  if (spr_models_register(err, sizeof err) != SPR_OK) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  return cmocka_run_group_tests(tests, NULL, NULL);
}
