/* labels: unit;validation */
/* Meshes through assimp and their exact mass properties, against closed forms: a box
 * (m = rho a b c, I = m/12 (b^2 + c^2), ...) and a regular icosahedron (V = 5/12 (3 + sqrt 5) s^3,
 * I = m s^2 (3 + sqrt 5)/20 about every axis); an icosphere lies between its inscribed and
 * circumscribed spheres and, by symmetry, has an isotropic inertia. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "sprung/mesh.h"

#define MESH(f) SPRUNG_SOURCE_DIR "/tests/data/meshes/" f

static void load(const char* path, const double* scale, sprMesh* m) {
  char err[SPR_ERROR_SIZE];
  sprStatus st = spr_mesh_load(path, scale, m, err, sizeof err);
  if (st != SPR_OK) fail_msg("%s", err);
}

static void check_box(const sprMesh* m, double a, double b, double c, const double ctr[3]) {
  const double rho = 1000;
  double mass, com[3], I[9];
  char err[SPR_ERROR_SIZE];
  assert_int_equal(spr_mesh_mass_properties(m, rho, &mass, com, I, err, sizeof err), SPR_OK);
  double M = rho * a * b * c;
  // Debian's assimp stores vertices in single precision: relative 6e-8 per coordinate
  assert_true(fabs(mass - M) < 1e-6 * M);
  for (int k = 0; k < 3; k++) assert_true(fabs(com[k] - ctr[k]) < 1e-7);
  double ex[3] = {M / 12 * (b * b + c * c), M / 12 * (a * a + c * c), M / 12 * (a * a + b * b)};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) assert_true(fabs(I[3 * i + j] - (i == j ? ex[i] : 0)) < 1e-6 * ex[0]);
}

static void test_box_stl(void** st) {
  sprMesh m;
  load(MESH("box.stl"), NULL, &m);
  assert_int_equal(m.nvert, 8); // STL corners welded
  assert_int_equal(m.ntri, 12);
  const double ctr[3] = {0.05, -0.02, 0.1};
  check_box(&m, 0.2, 0.1, 0.4, ctr);
  spr_mesh_free(&m);
  assert_null(m.vert);
}

static void test_box_obj_scaled(void** st) {
  sprMesh m;
  const double scale[3] = {2, 0.5, 3};
  load(MESH("box.obj"), scale, &m);
  assert_int_equal(m.ntri, 12); // quads triangulated
  const double ctr[3] = {0.1, -0.01, 0.3};
  check_box(&m, 0.4, 0.05, 1.2, ctr);
  spr_mesh_free(&m);
  // a mirroring scale keeps the triangles facing outwards
  const double mirror[3] = {-1, 1, 1};
  load(MESH("box.obj"), mirror, &m);
  const double ctr2[3] = {-0.05, -0.02, 0.1};
  check_box(&m, 0.2, 0.1, 0.4, ctr2);
  spr_mesh_free(&m);
}

static void check_icosahedron(const sprMesh* m, double tol) {
  double mass, com[3], I[9];
  char err[SPR_ERROR_SIZE];
  assert_int_equal(spr_mesh_mass_properties(m, 2700, &mass, com, I, err, sizeof err), SPR_OK);
  const double s = 0.1, V = 5.0 / 12 * (3 + sqrt(5)) * s * s * s, M = 2700 * V;
  const double Ie = M * s * s * (3 + sqrt(5)) / 20;
  assert_true(fabs(mass - M) < tol * M);
  for (int k = 0; k < 3; k++) assert_true(fabs(com[k]) < tol * s);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) assert_true(fabs(I[3 * i + j] - (i == j ? Ie : 0)) < tol * Ie);
}

// COLLADA and glTF through the same path: a COLLADA file's <unit> scales it to metres but its
// <up_axis>Z_UP does not rotate it (URDF meshes are in the link frame); glTF node transforms apply
static void test_box_dae_gltf(void** st) {
  sprMesh m;
  load(MESH("box_cm_zup.dae"), NULL, &m);
  assert_int_equal(m.ntri, 12);
  const double ctr[3] = {0.05, -0.02, 0.1};
  check_box(&m, 0.2, 0.1, 0.4, ctr);
  spr_mesh_free(&m);
  load(MESH("box.gltf"), NULL, &m);
  const double ctr2[3] = {1.05, -0.02, 0.1};
  check_box(&m, 0.2, 0.1, 0.4, ctr2);
  spr_mesh_free(&m);
}

static void test_icosahedron(void** st) {
  // in double precision (built here): the formula is exact up to rounding
  static const int F[60] = {0, 11, 5,  0, 5,  1, 0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
                            4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3,  9,  4, 3,  4,  2, 3, 2, 6, 3,
                            6, 8,  3,  8, 9,  4, 9, 5, 2, 4, 11, 6,  2, 10, 8,  6, 7, 9, 8, 1};
  const double p = (1 + sqrt(5)) / 2, h = 0.05; // edge 2 h
  double v[36] = {-1, p,  0,  1, p, 0,  -1, -p, 0,  1, -p, 0, 0,  -1, p,  0,  1, p,
                  0,  -1, -p, 0, 1, -p, p,  0,  -1, p, 0,  1, -p, 0,  -1, -p, 0, 1};
  for (int k = 0; k < 36; k++) v[k] *= h;
  int f[60];
  memcpy(f, F, sizeof f);
  sprMesh built = {12, 20, v, f};
  check_icosahedron(&built, 1e-13);
  // the same solid read from a file by assimp (single-precision vertices)
  sprMesh m;
  load(MESH("icosahedron.obj"), NULL, &m);
  assert_int_equal(m.nvert, 12);
  assert_int_equal(m.ntri, 20);
  check_icosahedron(&m, 1e-6);
  spr_mesh_free(&m);
}

static void test_icosphere(void** st) {
  sprMesh m;
  load(MESH("icosphere.obj"), NULL, &m);
  assert_int_equal(m.ntri, 1280);
  double mass, com[3], I[9];
  char err[SPR_ERROR_SIZE];
  assert_int_equal(spr_mesh_mass_properties(&m, 1000, &mass, com, I, err, sizeof err), SPR_OK);
  // inscribed sphere: the smallest face-plane distance; circumscribed: R
  const double R = 0.05;
  double rin = R;
  for (int t = 0; t < m.ntri; t++) {
    const double* a = m.vert + 3 * m.tri[3 * t];
    const double* b = m.vert + 3 * m.tri[3 * t + 1];
    const double* c = m.vert + 3 * m.tri[3 * t + 2];
    double u[3], v[3], n[3];
    for (int k = 0; k < 3; k++) u[k] = b[k] - a[k], v[k] = c[k] - a[k];
    n[0] = u[1] * v[2] - u[2] * v[1], n[1] = u[2] * v[0] - u[0] * v[2], n[2] = u[0] * v[1] - u[1] * v[0];
    double d = (n[0] * a[0] + n[1] * a[1] + n[2] * a[2]) / sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    assert_true(d > 0); // outward
    if (d < rin) rin = d;
  }
  const double rho = 1000, Vin = 4.0 / 3 * M_PI * rin * rin * rin, Vout = 4.0 / 3 * M_PI * R * R * R;
  assert_true(mass > rho * Vin && mass < rho * Vout);
  // solid sphere: I = 2/5 m r^2, bounded by the two spheres' values at this mass
  assert_true(I[0] > 0.4 * mass * rin * rin && I[0] < 0.4 * mass * R * R);
  for (int k = 0; k < 3; k++) assert_true(fabs(com[k]) < 1e-8);
  // cubic symmetry of the icosahedral mesh: isotropic
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) assert_true(fabs(I[3 * i + j] - (i == j ? I[0] : 0)) < 1e-6 * I[0]);
  spr_mesh_free(&m);
}

static void test_open_and_inverted(void** st) {
  sprMesh m;
  char err[SPR_ERROR_SIZE];
  double mass, com[3], I[9];
  load(MESH("box_open.obj"), NULL, &m);
  assert_int_equal(spr_mesh_mass_properties(&m, 1000, &mass, com, I, err, sizeof err), SPR_ERR_INVALID);
  assert_non_null(strstr(err, "not closed"));
  spr_mesh_free(&m);
  load(MESH("box.obj"), NULL, &m);
  for (int t = 0; t < m.ntri; t++) { // turn every triangle inwards
    int x = m.tri[3 * t + 1];
    m.tri[3 * t + 1] = m.tri[3 * t + 2];
    m.tri[3 * t + 2] = x;
  }
  assert_int_equal(spr_mesh_mass_properties(&m, 1000, &mass, com, I, err, sizeof err), SPR_ERR_INVALID);
  assert_non_null(strstr(err, "inwards"));
  m.tri[0] = m.tri[1]; // one triangle reversed relative to its neighbours is caught as well
  spr_mesh_free(&m);
  load(MESH("box.obj"), NULL, &m);
  int x = m.tri[1];
  m.tri[1] = m.tri[2];
  m.tri[2] = x;
  assert_int_equal(spr_mesh_mass_properties(&m, 1000, &mass, com, I, err, sizeof err), SPR_ERR_INVALID);
  assert_non_null(strstr(err, "oriented"));
  assert_int_equal(spr_mesh_mass_properties(&m, -1, &mass, com, I, err, sizeof err), SPR_ERR_INVALID);
  spr_mesh_free(&m);
}

static void test_missing_and_bad(void** st) {
  sprMesh m;
  char err[SPR_ERROR_SIZE];
  assert_int_equal(spr_mesh_load(MESH("nope.stl"), NULL, &m, err, sizeof err), SPR_ERR_IO);
  assert_non_null(strstr(err, "nope.stl"));
  assert_null(m.vert);
  assert_int_equal(spr_mesh_load(SPRUNG_SOURCE_DIR "/tests/test_mesh.c", NULL, &m, err, sizeof err), SPR_ERR_INVALID);
  const double zero[3] = {1, 0, 1};
  assert_int_equal(spr_mesh_load(MESH("box.stl"), zero, &m, err, sizeof err), SPR_ERR_INVALID);
  spr_mesh_free(NULL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_box_stl),         cmocka_unit_test(test_box_obj_scaled),
      cmocka_unit_test(test_icosahedron),     cmocka_unit_test(test_box_dae_gltf),
      cmocka_unit_test(test_icosphere),       cmocka_unit_test(test_open_and_inverted),
      cmocka_unit_test(test_missing_and_bad),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
