/* labels: unit -- sprung tests, test_alloc.c: the step loop never allocates. This executable
 * replaces malloc, calloc, realloc, free and the aligned allocators (glibc allows a program to
 * do so; they forward to glibc's own __libc_* functions), so every allocation in the process is
 * seen: sprung's, Bullet's (shared libraries, operator new) and the C library's. After the first
 * step, thousands of spr_step calls through a drop (flight, touchdown, stick-slip transitions,
 * rebound) must allocate nothing: the b-SEA robot with contacts, the stiff robot whose armature
 * takes the backend's inverse-mass columns, BioBiped1's tendons, and a box with point contacts
 * on ODE mesh and height-field terrain, with the fixed-step integrators, and the b-SEA robot with
 * the adaptive ones (dopri5, bdf: events and restarts); and so must a controller calling the
 * mass matrix, bias forces and inverse dynamics every step, and the standard man in motion input
 * (prescribed joints through sprung's factored mass matrix), fixed-step and dopri5.
 * ctest test_alloc_native runs it all on the native backend (SPRUNG_TEST_BACKEND=native).
 * Under the sanitizers (which own malloc themselves) the test is skipped. */
#include <stdlib.h>

#include "fixtures.h"
#include "internal.h"
#include "sprung/robots/robots.h"
#include "sprung/robots/standard_man.h"

#ifndef SPRUNG_ALLOC_SKIP
extern void* __libc_malloc(size_t n);
extern void* __libc_calloc(size_t n, size_t m);
extern void* __libc_realloc(void* p, size_t n);
extern void __libc_free(void* p);
extern void* __libc_memalign(size_t a, size_t n);

static volatile int g_counting = 0;
static volatile long g_allocs = 0, g_frees = 0;

void* malloc(size_t n) {
  if (g_counting) g_allocs++;
  return __libc_malloc(n);
}
void* calloc(size_t n, size_t m) {
  if (g_counting) g_allocs++;
  return __libc_calloc(n, m);
}
void* realloc(void* p, size_t n) {
  if (g_counting) g_allocs++;
  return __libc_realloc(p, n);
}
void free(void* p) {
  if (g_counting && p) g_frees++;
  __libc_free(p);
}
void* memalign(size_t a, size_t n) {
  if (g_counting) g_allocs++;
  return __libc_memalign(a, n);
}
void* aligned_alloc(size_t a, size_t n) {
  if (g_counting) g_allocs++;
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, size_t a, size_t n) {
  if (g_counting) g_allocs++;
  void* p = __libc_memalign(a, n);
  if (!p) return 12; // ENOMEM
  *out = p;
  return 0;
}

static void count_start(void) {
  g_allocs = g_frees = 0;
  g_counting = 1;
}
static void count_stop(void) { g_counting = 0; }

// the interposer sees allocations from the program and from shared libraries (libc's strdup,
// libxml2)
static void* volatile g_sink[2];

static void test_interposer_counts(void** state) {
  (void)state;
  count_start();
  g_sink[0] = malloc(24);
  g_sink[1] = strdup("sprung");
  free(g_sink[0]);
  free(g_sink[1]);
  count_stop();
  assert_int_equal(g_allocs, 2);
  assert_int_equal(g_frees, 2);
  // and inside shared libraries: libxml2 parsing a URDF allocates through our malloc
  char err[SPR_ERROR_SIZE];
  count_start();
  sprSpec* s = spr_urdf_load(SPRUNG_SOURCE_DIR "/examples/urdf/double_pendulum.urdf", err, sizeof err);
  count_stop();
  assert_non_null(s);
  assert_true(g_allocs > 20);
  spr_spec_free(s);
}

static void run_drop(sprBioBipedVariant v, sprIntegrator in, int nsteps) {
  char err[SPR_ERROR_SIZE];
  sprSpec* s = spr_spec_new();
  sprBioBipedParams p = spr_biobiped_default(v);
  p.height = 0.05; // touchdown after about 0.1 s
  if (spr_biobiped_build(s, &p, NULL, err, sizeof err) != SPR_OK) fail_msg("%s", err);
  fx_set_dt(s, 1e-4, in);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  assert_int_equal(spr_step(m, d), SPR_OK); // the first step may set up caches
  int touched = 0, stuck = 0;
  count_start();
  for (int k = 0; k < nsteps; k++) {
    if (spr_step(m, d) != SPR_OK) break;
    for (int c = 0; c < m->ncontact; c++) {
      touched |= d->con_depth[c] > 0;
      stuck |= d->con_mode[c] == SPR_CONTACT_STICK;
    }
  }
  count_stop();
  long allocs = g_allocs, frees = g_frees;
  assert_true(d->time > 0.99 * (nsteps + 1) * 1e-4); // every step ran
  assert_true(touched && stuck);                     // through contact and stiction
  if (allocs || frees)
    fail_msg("%s robot (%s): %ld allocations and %ld frees in %d steps", spr_biobiped_variant_name(v),
             spr_integrator_name(in), allocs, frees, nsteps);
  print_message("%s robot (%s): 0 allocations in %d steps (%d DOF, %d internal coordinates, %d contacts)\n",
                spr_biobiped_variant_name(v), spr_integrator_name(in), nsteps, m->nv, m->nx, m->ncontact);
  spr_data_free(d);
  spr_model_free(m);
}

// A box geom and four point elements on ODE terrain (a wavy triangle mesh and a height field):
// the collision pass (ODE's simple space, trimesh and height-field colliders) and the contact
// matching use only the buffers allocated with the data.
static void run_terrain(int mesh, sprIntegrator in, int nsteps) {
  char err[SPR_ERROR_SIZE];
  sprSpec* s = spr_spec_new();
  sprBodyDef b = spr_body_def_default();
  b.name = "block";
  b.mass = 1;
  b.inertia[0] = b.inertia[1] = b.inertia[2] = 0.003;
  spr_spec_add_body(s, &b);
  sprRootDef r = spr_root_def_default();
  r.type = SPR_ROOT_FLOATING;
  r.pos[2] = 0.06;
  r.rpy[0] = 0.2;
  r.qd0[0] = 0.3;
  spr_spec_set_root(s, &r);
  fx_set_dt(s, 1e-4, in);
  sprContactParams p;
  p = spr_biobiped_contact();
  sprGeomDef g = spr_geom_def_default();
  g.body = 0;
  g.shape = SPR_SHAPE_BOX;
  g.size[0] = 0.1;
  g.size[1] = 0.08;
  g.size[2] = 0.04;
  g.params = p;
  assert_int_not_equal(spr_spec_add_geom(s, &g), SPR_NONE);
  for (int i = 0; i < 4; i++) {
    sprContactDef c = spr_contact_def_default();
    c.body = 0;
    c.pos[0] = i & 1 ? 0.05 : -0.05;
    c.pos[1] = i & 2 ? 0.04 : -0.04;
    c.pos[2] = -0.02;
    c.params = p;
    assert_int_not_equal(spr_spec_add_contact(s, &c), SPR_NONE);
  }
  enum { N = 21 };
  static double v[N * N * 3], h[N * N];
  static int tri[(N - 1) * (N - 1) * 6];
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) {
      double x = -0.5 + 0.05 * j, y = -0.5 + 0.05 * i;
      h[i * N + j] = 0.005 * sin(7 * x) * cos(5 * y);
      v[3 * (i * N + j)] = x;
      v[3 * (i * N + j) + 1] = y;
      v[3 * (i * N + j) + 2] = h[i * N + j];
    }
  int k = 0;
  for (int i = 0; i < N - 1; i++)
    for (int j = 0; j < N - 1; j++) {
      int a = i * N + j, t6[6] = {a, a + 1, a + N + 1, a, a + N + 1, a + N};
      for (int u = 0; u < 6; u++) tri[k++] = t6[u];
    }
  sprGeomDef t = spr_geom_def_default();
  if (mesh) {
    t.shape = SPR_SHAPE_MESH;
    t.nvert = N * N;
    t.ntri = (N - 1) * (N - 1) * 2;
    t.vert = v;
    t.tri = tri;
  } else {
    t.shape = SPR_SHAPE_HEIGHTFIELD;
    t.hf_nx = t.hf_ny = N;
    t.hf_dx = t.hf_dy = 0.05;
    t.hf_height = h;
  }
  assert_int_not_equal(spr_spec_add_terrain(s, &t), SPR_NONE);
  spr_spec_set_ground_plane(s, 0);
  fx_backend_from_env(s);
  sprModel* m = spr_compile(s, err, sizeof err);
  if (!m) fail_msg("%s", err);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  assert_int_equal(spr_step(m, d), SPR_OK);
  int most = 0;
  count_start();
  for (int i = 0; i < nsteps; i++) {
    if (spr_step(m, d) != SPR_OK) break;
    int n = spr_geom_contact_count(m, d);
    if (n > most) most = n;
  }
  count_stop();
  long allocs = g_allocs, frees = g_frees;
  assert_true(d->time > 0.99 * (nsteps + 1) * 1e-4);
  assert_true(most >= 4); // landed
  if (allocs || frees)
    fail_msg("box on %s terrain (%s): %ld allocations and %ld frees in %d steps", mesh ? "mesh" : "height-field",
             in == SPR_INTEGRATOR_RK4 ? "rk4" : "euler", allocs, frees, nsteps);
  print_message("box on %s terrain (%s): 0 allocations in %d steps (up to %d contacts)\n",
                mesh ? "mesh" : "height-field", in == SPR_INTEGRATOR_RK4 ? "rk4" : "euler", nsteps, most);
  spr_data_free(d);
  spr_model_free(m);
}

// A controller that calls the rigid-body dynamics queries every step (mass matrix, bias forces,
// inverse dynamics at the accelerations of the last evaluation) allocates nothing either. Their
// buffers are the controller's, allocated before the loop. Each step also checks the identity
// tau = M qdd + b that ties the three together.
static void run_dynamics_queries(sprBioBipedVariant v, int nsteps) {
  char err[SPR_ERROR_SIZE];
  sprSpec* s = spr_spec_new();
  sprBioBipedParams p = spr_biobiped_default(v);
  p.height = 0.05;
  if (spr_biobiped_build(s, &p, NULL, err, sizeof err) != SPR_OK) fail_msg("%s", err);
  fx_set_dt(s, 1e-4, SPR_INTEGRATOR_EULER);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  const int nv = m->nv;
  double* M = malloc((size_t)nv * nv * sizeof(double));
  double* b = malloc((size_t)nv * sizeof(double));
  double* tau = malloc((size_t)nv * sizeof(double));
  assert_true(M && b && tau);
  assert_int_equal(spr_step(m, d), SPR_OK);
  double worst = 0;
  int ok = 1;
  count_start();
  for (int k = 0; k < nsteps && ok; k++) {
    ok = spr_step(m, d) == SPR_OK && spr_mass_matrix(m, d, M) == SPR_OK && spr_bias_forces(m, d, b) == SPR_OK &&
         spr_inverse_dynamics(m, d, d->qdd, tau) == SPR_OK;
    for (int i = 0; i < nv && ok; i++) {
      double r = b[i];
      for (int j = 0; j < nv; j++) r += M[i * nv + j] * d->qdd[j];
      worst = fmax(worst, fabs(r - tau[i]) / (1.0 + fabs(tau[i])));
    }
  }
  count_stop();
  long allocs = g_allocs, frees = g_frees;
  assert_true(ok);
  assert_true(worst < 1e-9); // the same recursion three ways: round-off only
  if (allocs || frees)
    fail_msg("%s robot: %ld allocations and %ld frees in %d steps with the dynamics queries",
             spr_biobiped_variant_name(v), allocs, frees, nsteps);
  print_message(
      "%s robot: 0 allocations in %d steps, each with spr_mass_matrix, spr_bias_forces and "
      "spr_inverse_dynamics (%d DOF; |M qdd + b - tau| / (1 + |tau|) <= %.2g)\n",
      spr_biobiped_variant_name(v), nsteps, nv, worst);
  free(M);
  free(b);
  free(tau);
  spr_data_free(d);
  spr_model_free(m);
}

// The standard man in motion input: six prescribed joints, whose corrections come from sprung's
// factored mass matrix (engine/step.c), with the fixed step and with dopri5
static void run_motion_input(sprIntegrator in, int nsteps) {
  char err[SPR_ERROR_SIZE];
  sprSpec* s = spr_spec_new();
  sprStandardManParams p = spr_standard_man_default();
  p.compliance = SPR_SM_KNEE;
  sprStandardMan* sm = spr_standard_man_build(s, &p, err, sizeof err);
  if (!sm) fail_msg("%s", err);
  fx_set_dt(s, 1e-4, in);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  assert_int_equal(spr_step(m, d), SPR_OK);
  count_start();
  int ok = 1;
  for (int i = 0; i < nsteps && ok; i++) ok = spr_step(m, d) == SPR_OK;
  count_stop();
  long allocs = g_allocs, frees = g_frees;
  assert_true(ok);
  if (allocs || frees)
    fail_msg("standard man, motion input (%s): %ld allocations and %ld frees in %d steps", spr_integrator_name(in),
             allocs, frees, nsteps);
  print_message("standard man, motion input (%s): 0 allocations in %d steps\n", spr_integrator_name(in), nsteps);
  spr_data_free(d);
  spr_model_free(m);
  spr_standard_man_free(sm);
}

static void test_step_loop_motion_input(void** state) {
  (void)state;
  run_motion_input(SPR_INTEGRATOR_EULER, 5000);
  run_motion_input(SPR_INTEGRATOR_DOPRI5, 3000);
}

static void test_step_loop_terrain(void** state) {
  (void)state;
  run_terrain(1, SPR_INTEGRATOR_EULER, 3000);
  run_terrain(0, SPR_INTEGRATOR_EULER, 3000);
  run_terrain(1, SPR_INTEGRATOR_RK4, 1500);
}

static void test_dynamics_queries_each_step(void** state) {
  (void)state;
  run_dynamics_queries(SPR_BIOBIPED_STIFF, 2000);
}

static void test_step_loop_bsea(void** state) {
  (void)state;
  run_drop(SPR_BIOBIPED_BSEA, SPR_INTEGRATOR_EULER, 5000);
  run_drop(SPR_BIOBIPED_BSEA, SPR_INTEGRATOR_RK4, 2000);
  // adaptive: each step is one 0.1 ms output interval; touchdown and stick-slip events make the
  // rootfinder stop and the solver restart (ReInit), all without allocating
  run_drop(SPR_BIOBIPED_BSEA, SPR_INTEGRATOR_DOPRI5, 3000);
  run_drop(SPR_BIOBIPED_BSEA, SPR_INTEGRATOR_BDF, 3000);
}

static void test_step_loop_stiff_armature(void** state) {
  (void)state;
  run_drop(SPR_BIOBIPED_STIFF, SPR_INTEGRATOR_EULER, 5000);
  run_drop(SPR_BIOBIPED_STIFF, SPR_INTEGRATOR_RK4, 2000);
}

// A gripper on a two-link arm whose fingers follow one another (a coupling, as URDF <mimic>):
// the couplings' reduced system (follower elimination, engine/constraints.c), both integrators
static void test_step_loop_couplings(void** state) {
  (void)state;
  for (int in = 0; in < 2; in++) {
    sprSpec* s = spr_spec_new();
    sprBodyDef b = fx_body("base", 2.0, 0, 0, 0, 0.01);
    spr_spec_add_body(s, &b);
    const char* names[4] = {"upper", "lower", "finger_l", "finger_r"};
    for (int i = 0; i < 4; i++) {
      b = fx_body(names[i], 0.5, 0.05, 0, -0.1, 0.002);
      spr_spec_add_body(s, &b);
      fx_joint(s, names[i], i < 2 ? SPR_JOINT_REVOLUTE : SPR_JOINT_PRISMATIC, i < 2 ? i : 2, i + 1, 0, 0, -0.2, i % 2,
               (i + 1) % 2, 0);
    }
    assert_int_equal(spr_spec_add_coupling(s, 3, 2, -1.0, 0.0), SPR_OK);
    spr_spec_set_ground_plane(s, 0);
    fx_set_dt(s, 1e-4, in ? SPR_INTEGRATOR_RK4 : SPR_INTEGRATOR_EULER);
    sprModel* m = fx_compile(s);
    spr_spec_free(s);
    assert_true(m->priv->reduced);
    sprData* d = fx_data(m);
    assert_int_equal(spr_step(m, d), SPR_OK);
    count_start();
    int ok = 1;
    for (int k = 0; k < 3000 && ok; k++) ok = spr_step(m, d) == SPR_OK;
    count_stop();
    long allocs = g_allocs, frees = g_frees;
    assert_true(ok);
    if (allocs || frees) fail_msg("coupled gripper: %ld allocations and %ld frees in 3000 steps", allocs, frees);
    print_message("coupled gripper (%s): 0 allocations in 3000 steps\n", in ? "rk4" : "euler");
    spr_data_free(d);
    spr_model_free(m);
  }
}

static void test_step_loop_tendons(void** state) {
  (void)state;
  run_drop(SPR_BIOBIPED_BIOBIPED1, SPR_INTEGRATOR_EULER, 5000);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_interposer_counts),        cmocka_unit_test(test_step_loop_bsea),
      cmocka_unit_test(test_step_loop_stiff_armature), cmocka_unit_test(test_step_loop_tendons),
      cmocka_unit_test(test_step_loop_terrain),        cmocka_unit_test(test_dynamics_queries_each_step),
      cmocka_unit_test(test_step_loop_motion_input),   cmocka_unit_test(test_step_loop_couplings),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
#else
static void test_skipped_under_sanitizers(void** state) {
  (void)state;
  skip();
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_skipped_under_sanitizers)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
#endif
