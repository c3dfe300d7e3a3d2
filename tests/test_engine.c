/* labels: unit;validation -- sprung tests, test_engine.c: the engine core against closed forms and independent
 * computations (issue 2 acceptance). */
#include <stdlib.h>

#include "fixtures.h"
#include "internal.h"

// ---------------------------------------------------------------- free fall

// A floating body thrown up and spinning about a principal axis. Closed forms:
// z(t) = z0 + v0 t - g t^2 / 2, the horizontal velocity and the spin stay constant.
// RK4 integrates a quadratic exactly; semi-implicit Euler follows its own exact discrete
// solution z_n = z0 + v0 t_n - g t_n (t_n + h) / 2.
static sprModel* free_body(sprRootType root, sprIntegrator in, double dt) {
  sprSpec* s = spr_spec_new();
  sprBodyDef b = fx_body("ball", 2.0, 0.1, 0, 0.05, 0.02);
  b.inertia[2] = 0.03;
  spr_spec_add_body(s, &b);
  sprRootDef r = spr_root_def_default();
  r.type = root;
  r.pos[2] = 1.0;
  if (root == SPR_ROOT_FLOATING) {
    r.qd0[0] = 0.5;
    r.qd0[2] = 3.0;
    r.qd0[5] = 2.0; // spin about world z: a principal axis of the body
  } else {
    r.qd0[0] = 3.0;
  }
  spr_spec_set_root(s, &r);
  fx_set_dt(s, dt, in);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  return m;
}

static void test_free_fall_rk4(void** state) {
  (void)state;
  sprModel* m = free_body(SPR_ROOT_FLOATING, SPR_INTEGRATOR_RK4, 1e-3);
  sprData* d = fx_data(m);
  double c0[3], v0[3];
  spr_com(m, d, c0, v0);
  // the COM starts with v_origin + omega x (R com): here omega = 2 z and R = I
  assert_near(v0[0], 0.5, 1e-12);
  assert_near(v0[1], 2.0 * 0.1, 1e-12);
  assert_near(v0[2], 3.0, 1e-12);
  for (int i = 0; i < 500; i++) assert_int_equal(spr_step(m, d), SPR_OK);
  double t = d->time, c[3], v[3];
  spr_com(m, d, c, v);
  assert_near(t, 0.5, 1e-12);
  assert_near(c[0], c0[0] + v0[0] * t, 1e-10);
  assert_near(c[1], c0[1] + v0[1] * t, 1e-10);
  assert_near(c[2], c0[2] + v0[2] * t - 0.5 * 9.81 * t * t, 1e-10);
  assert_near(v[2], v0[2] - 9.81 * t, 1e-10);
  assert_near(d->qd[5], 2.0, 1e-10);
  // orientation: rotation by 2 t about z, quaternion (cos t, 0, 0, sin t)
  assert_near(d->q[3], cos(t), 1e-9);
  assert_near(d->q[6], sin(t), 1e-9);
  spr_data_free(d);
  spr_model_free(m);
}

static void test_free_fall_euler_discrete(void** state) {
  (void)state;
  const double h = 1e-3;
  sprModel* m = free_body(SPR_ROOT_SLIDER, SPR_INTEGRATOR_EULER, h);
  sprData* d = fx_data(m);
  for (int i = 0; i < 300; i++) assert_int_equal(spr_step(m, d), SPR_OK);
  double t = d->time;
  assert_near(d->q[0], 3.0 * t - 0.5 * 9.81 * t * (t + h), 1e-10);
  assert_near(d->qd[0], 3.0 - 9.81 * t, 1e-10);
  spr_data_free(d);
  spr_model_free(m);
}

// Bullet's defaults would clamp every coordinate velocity to +-100 and apply 0.04 quadratic
// damping; sprung turns both off. A torque-free symmetric top spinning at 400 rad/s about a
// principal axis and flying at 250 m/s, without gravity, keeps both exactly (closed form: constant).
static void test_no_engine_defaults(void** state) {
  (void)state;
  sprSpec* s = spr_spec_new();
  sprBodyDef b = fx_body("top", 1.5, 0, 0, 0, 0.01);
  spr_spec_add_body(s, &b);
  sprRootDef r = spr_root_def_default();
  r.type = SPR_ROOT_FLOATING;
  r.qd0[0] = 250.0;
  r.qd0[5] = 400.0;
  spr_spec_set_root(s, &r);
  sprOptions o = spr_spec_options(s);
  o.gravity[2] = 0;
  o.timestep = 1e-4;
  o.integrator = SPR_INTEGRATOR_RK4;
  spr_spec_set_options(s, &o);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  for (int i = 0; i < 2000; i++) assert_int_equal(spr_step(m, d), SPR_OK);
  assert_near(d->qd[0], 250.0, 1e-9);
  assert_near(d->qd[5], 400.0, 1e-9);
  assert_near(d->q[0], 250.0 * d->time, 1e-9);
  // a slider far beyond 100 m/s, and a hinge beyond 100 rad/s, driven by constant forces
  s = spr_spec_new();
  sprBodyDef base = fx_body("base", 1, 0, 0, 0, 1), wheel = fx_body("wheel", 2.0, 0, 0, 0, 0.05);
  spr_spec_add_body(s, &base);
  spr_spec_add_body(s, &wheel);
  fx_joint(s, "axle", SPR_JOINT_REVOLUTE, 0, 1, 0, 0, 0, 0, 0, 1);
  spr_spec_joint(s, 0)->limited = 0;
  sprRootDef rs = spr_root_def_default();
  rs.type = SPR_ROOT_SLIDER;
  rs.axis[0] = 1;
  rs.axis[2] = 0;
  spr_spec_set_root(s, &rs);
  o.integrator = SPR_INTEGRATOR_EULER;
  spr_spec_set_options(s, &o);
  sprModel* m2 = fx_compile(s);
  spr_spec_free(s);
  sprData* d2 = fx_data(m2);
  d2->qfrc_applied[0] = 3000.0; // N on 3 kg: 1000 m/s^2
  d2->qfrc_applied[1] = 20.0;   // N m on 0.05 kg m^2: 400 rad/s^2
  for (int i = 0; i < 10000; i++) assert_int_equal(spr_step(m2, d2), SPR_OK);
  assert_near(d2->qd[0], 1000.0 * d2->time, 1e-6); // 1000 m/s after 1 s
  assert_near(d2->qd[1], 400.0 * d2->time, 1e-6);  // 400 rad/s
  spr_data_free(d2);
  spr_model_free(m2);
  spr_data_free(d);
  spr_model_free(m);
}

// ---------------------------------------------------------------- pendulum period

// Simple pendulum released horizontal: T = 4 sqrt(L/g) K(1/sqrt 2), K(1/sqrt 2) = 1.854074677301372
// (docs/validation.md §1). Point mass 1 kg at L = 1 m; its inertia 1e-12 kg m^2 changes T by 5e-13.
static void test_pendulum_period(void** state) {
  (void)state;
  sprSpec* s = spr_spec_new();
  sprBodyDef base = fx_body("base", 1, 0, 0, 0, 1e-3), bob = fx_body("bob", 1.0, 1.0, 0, 0, 1e-12);
  spr_spec_add_body(s, &base);
  spr_spec_add_body(s, &bob);
  fx_joint(s, "pivot", SPR_JOINT_REVOLUTE, 0, 1, 0, 0, 0, 0, 1, 0);
  spr_spec_joint(s, 0)->limited = 0;
  fx_set_dt(s, 1e-4, SPR_INTEGRATOR_RK4);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  const double T = 4.0 * sqrt(1.0 / 9.81) * 1.854074677301372;
  // turning points: qd changes sign; locate with a cubic Hermite fit of qd (using qdd)
  double crossings[8];
  int nc = 0;
  double qd_prev = d->qd[0], qdd_prev = d->qdd[0], t_prev = 0;
  while (d->time < 3.2 * T && nc < 8) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    double qd = d->qd[0], qdd = d->qdd[0], h = d->time - t_prev;
    if (t_prev > 0 && (qd_prev < 0) != (qd < 0)) {
      // Newton on the Hermite interpolant of qd over the step
      double u = qd_prev / (qd_prev - qd);
      for (int it = 0; it < 20; it++) {
        double h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u;
        double h01 = -2 * u * u * u + 3 * u * u, h11 = u * u * u - u * u;
        double f = h00 * qd_prev + h10 * h * qdd_prev + h01 * qd + h11 * h * qdd;
        double df = (6 * u * u - 6 * u) * qd_prev + (3 * u * u - 4 * u + 1) * h * qdd_prev + (-6 * u * u + 6 * u) * qd +
                    (3 * u * u - 2 * u) * h * qdd;
        u -= f / df;
      }
      crossings[nc++] = t_prev + u * h;
    }
    qd_prev = qd;
    qdd_prev = qdd;
    t_prev = d->time;
  }
  assert_true(nc >= 6);
  // turning points alternate between the two horizontals: they are T/2 apart
  double Tm = (crossings[5] - crossings[1]) / 2.0;
  assert_rel(Tm, T, 1e-6);
  assert_rel(crossings[1], T, 1e-6);
  spr_data_free(d);
  spr_model_free(m);
}

// ---------------------------------------------------------------- double pendulum energy

static sprModel* double_pendulum(sprIntegrator in, double dt) {
  char err[SPR_ERROR_SIZE];
  sprSpec* s = spr_urdf_load(SPRUNG_SOURCE_DIR "/examples/urdf/double_pendulum.urdf", err, sizeof err);
  if (!s) fail_msg("%s", err);
  fx_set_dt(s, dt, in);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  return m;
}

// Newman's exercise 8.15 (docs/validation.md §3.3): E = 0 at release; the scale for "relative" is the
// peak kinetic energy of the run.
static void run_energy(sprModel* m, double duration, double* max_dE, double* peak_K, double* max_dE_late) {
  sprData* d = fx_data(m);
  sprEnergy e;
  spr_energy(m, d, &e);
  double E0 = e.total;
  *max_dE = *peak_K = 0;
  if (max_dE_late) *max_dE_late = 0;
  long n = (long)(duration / m->opt.timestep + 0.5);
  for (long k = 0; k < n; k++) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    spr_energy(m, d, &e);
    double dE = fabs(e.total - E0);
    if (dE > *max_dE) *max_dE = dE;
    if (e.kinetic > *peak_K) *peak_K = e.kinetic;
    if (max_dE_late && k > n / 2 && dE > *max_dE_late) *max_dE_late = dE;
  }
  spr_data_free(d);
}

static void test_double_pendulum_rk4_drift(void** state) {
  (void)state;
  sprModel* m = double_pendulum(SPR_INTEGRATOR_RK4, 1e-4);
  double dE, K;
  run_energy(m, 10.0, &dE, &K, NULL);
  assert_true(K > 10.0); // the bobs fall 0.4 and 0.8 m: peak kinetic energy well above 10 J
  if (!(dE < 1e-6 * K)) fail_msg("RK4 energy drift %.3g J over 10 s, peak energy %.3g J", dE, K);
  spr_model_free(m);
}

// Semi-implicit Euler on the simple pendulum released horizontal (docs/validation.md §3.4, computed
// independently): at h = 1e-3 the energy error oscillates with max |dE| = 1.35e-2 J over
// 0-10 s and the same 1.35e-2 J over 0-200 s (bounded, no secular growth); P1(10 s) =
// (0.272999, -0.962014). RK4 at h = 1e-2 gives P1(10 s) = (0.275088, -0.961419).
static sprModel* simple_pendulum(sprIntegrator in, double dt) {
  sprSpec* s = spr_spec_new();
  sprBodyDef base = fx_body("base", 1, 0, 0, 0, 1e-3), bob = fx_body("bob", 1.0, 1.0, 0, 0, 1e-12);
  spr_spec_add_body(s, &base);
  spr_spec_add_body(s, &bob);
  fx_joint(s, "pivot", SPR_JOINT_REVOLUTE, 0, 1, 0, 0, 0, 0, 1, 0);
  spr_spec_joint(s, 0)->limited = 0;
  fx_set_dt(s, dt, in);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  return m;
}

static void test_pendulum_euler_bounded(void** state) {
  (void)state;
  sprModel* m = simple_pendulum(SPR_INTEGRATOR_EULER, 1e-3);
  sprData* d = fx_data(m);
  double max10 = 0, max200 = 0, x10 = 0, z10 = 0;
  sprEnergy e;
  for (int k = 1; k <= 200000; k++) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    spr_energy(m, d, &e);
    double dE = fabs(e.total - e.total0);
    if (k <= 10000) max10 = fmax(max10, dE);
    max200 = fmax(max200, dE);
    if (k == 10000) {
      x10 = cos(d->q[0]);
      z10 = -sin(d->q[0]);
    }
  }
  assert_near(max10, 1.35e-2, 0.005e-2);
  assert_near(max200, 1.35e-2, 0.005e-2);
  assert_near(x10, 0.272999, 2e-6);
  assert_near(z10, -0.962014, 2e-6);
  spr_data_free(d);
  spr_model_free(m);
  m = simple_pendulum(SPR_INTEGRATOR_RK4, 1e-2);
  d = fx_data(m);
  for (int k = 0; k < 1000; k++) assert_int_equal(spr_step(m, d), SPR_OK);
  assert_near(cos(d->q[0]), 0.275088, 2e-6);
  assert_near(-sin(d->q[0]), -0.961419, 2e-6);
  spr_data_free(d);
  spr_model_free(m);
}

// The double pendulum's mass matrix depends on q, so its Hamiltonian is not separable and the
// velocity-form semi-implicit Euler is not symplectic on it: its energy error is first order in
// h (it halves with the step) but not bounded in time (docs/validation.md §3.4). Checked: the
// error ratio between h = 2e-4 and 1e-4 is about 2, and the error stays small.
static void test_double_pendulum_euler_first_order(void** state) {
  (void)state;
  double dE[2], K;
  for (int i = 0; i < 2; i++) {
    sprModel* m = double_pendulum(SPR_INTEGRATOR_EULER, i ? 1e-4 : 2e-4);
    run_energy(m, 10.0, &dE[i], &K, NULL);
    spr_model_free(m);
  }
  double ratio = dE[0] / dE[1];
  if (!(ratio > 1.7 && ratio < 2.3 && dE[1] < 5e-3 * K))
    fail_msg("Euler energy error %.3g J at h = 2e-4, %.3g J at 1e-4 (ratio %.3g), peak %.3g J", dE[0], dE[1], ratio, K);
}

// Newman's setup against the reference angles of docs/validation.md §3.3 (RK4 converged to 9 digits
// for t <= 5 s). Newman's angles are from the downward vertical: theta1 = pi/2 - q1,
// theta2 = pi/2 - (q1 + q2).
static void test_double_pendulum_reference(void** state) {
  (void)state;
  sprModel* m = double_pendulum(SPR_INTEGRATOR_RK4, 1e-4);
  sprData* d = fx_data(m);
  const double ref[3][3] = {
      {1, -1.6111074947, -1.4062329789}, {2, 1.7194611152, 1.0148566460}, {5, -1.2183250790, -0.5201327386}};
  for (int r = 0; r < 3; r++) {
    while (d->time < ref[r][0] - 1e-9) assert_int_equal(spr_step(m, d), SPR_OK);
    assert_near(M_PI / 2 - d->q[0], ref[r][1], 1e-7);
    assert_near(M_PI / 2 - d->q[0] - d->q[1], ref[r][2], 1e-7);
  }
  spr_data_free(d);
  spr_model_free(m);
}

// ---------------------------------------------------------------- M qdd + b = tau

// A 7-link branched tree on a floating base: a pelvis and two 3-link legs, with offset COMs,
// full (non-diagonal) inertias, rotated joint frames and a prismatic joint among the revolutes.
static sprSpec* branched_spec(sprRootType root) {
  sprSpec* s = spr_spec_new();
  const char* names[7] = {"pelvis", "thigh_l", "shank_l", "foot_l", "thigh_r", "shank_r", "foot_r"};
  uint64_t seed = 12345;
  for (int i = 0; i < 7; i++) {
    sprBodyDef b = fx_body(names[i], 1.0 + 2.0 * fabs(fx_rand(&seed)), 0.05 * fx_rand(&seed), 0.03 * fx_rand(&seed),
                           -0.15 + 0.05 * fx_rand(&seed), 0);
    double a = 0.02 + 0.01 * fabs(fx_rand(&seed)), bb = 0.03 + 0.01 * fabs(fx_rand(&seed)), c = 0.04;
    b.inertia[0] = a;
    b.inertia[1] = bb;
    b.inertia[2] = c;
    b.inertia[3] = 0.004 * fx_rand(&seed);
    b.inertia[4] = 0.003 * fx_rand(&seed);
    b.inertia[5] = 0.002 * fx_rand(&seed);
    assert_int_not_equal(spr_spec_add_body(s, &b), SPR_NONE);
  }
  const int parent[7] = {-1, 0, 1, 2, 0, 4, 5};
  for (int i = 1; i < 7; i++) {
    sprJointDef j = spr_joint_def_default();
    char nm[32];
    snprintf(nm, sizeof nm, "j_%s", names[i]);
    j.name = nm;
    j.type = i == 5 ? SPR_JOINT_PRISMATIC : SPR_JOINT_REVOLUTE;
    j.parent = parent[i];
    j.child = i;
    j.pos[0] = 0.02 * fx_rand(&seed);
    j.pos[1] = parent[i] == 0 ? (i < 4 ? 0.1 : -0.1) : 0.01 * fx_rand(&seed);
    j.pos[2] = -0.3;
    j.rpy[0] = 0.3 * fx_rand(&seed);
    j.rpy[1] = 0.3 * fx_rand(&seed);
    j.rpy[2] = 0.3 * fx_rand(&seed);
    j.axis[0] = fx_rand(&seed);
    j.axis[1] = 1.0;
    j.axis[2] = 0.5 * fx_rand(&seed);
    assert_int_not_equal(spr_spec_add_joint(s, &j), SPR_NONE);
  }
  sprRootDef r = spr_root_def_default();
  r.type = root;
  r.pos[2] = 1.0;
  r.rpy[0] = 0.1;
  r.axis[0] = 0.2;
  spr_spec_set_root(s, &r);
  return s;
}

static sprModel* branched_tree(sprRootType root) {
  sprSpec* s = branched_spec(root);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  return m;
}

// the largest |M_ij - M_ji| relative to the largest |M_ii|
static double asymmetry(const double* M, int nv) {
  double dmax = 0, asym = 0;
  for (int i = 0; i < nv; i++) dmax = fmax(dmax, fabs(M[i * nv + i]));
  for (int i = 0; i < nv; i++)
    for (int j = 0; j < i; j++) asym = fmax(asym, fabs(M[i * nv + j] - M[j * nv + i]));
  return asym / dmax;
}

// M is positive definite: an in-place Cholesky factorisation M = L L^T (lower triangle of a
// copy) succeeds with every pivot positive. Returns the smallest pivot relative to the largest
// diagonal entry (how far from singular M is).
static double cholesky_min_pivot(const double* M, int nv) {
  double dmax = 0;
  for (int i = 0; i < nv; i++) dmax = fmax(dmax, fabs(M[i * nv + i]));
  double* L = malloc((size_t)nv * nv * sizeof(double));
  memcpy(L, M, (size_t)nv * nv * sizeof(double));
  double pmin = INFINITY;
  for (int j = 0; j < nv; j++) {
    double p = L[j * nv + j];
    for (int k = 0; k < j; k++) p -= L[j * nv + k] * L[j * nv + k];
    if (!(p > 0)) {
      free(L);
      fail_msg("mass matrix not positive definite: Cholesky pivot %d is %.3g", j, p);
    }
    pmin = fmin(pmin, p);
    L[j * nv + j] = sqrt(p);
    for (int i = j + 1; i < nv; i++) {
      double v = L[i * nv + j];
      for (int k = 0; k < j; k++) v -= L[i * nv + k] * L[j * nv + k];
      L[i * nv + j] = v / L[j * nv + j];
    }
  }
  free(L);
  return pmin / dmax;
}

static void check_mass_matrix_consistency(sprRootType root) {
  sprModel* m = branched_tree(root);
  sprData* d = fx_data(m);
  const int nv = m->nv;
  double* M = calloc((size_t)nv * nv, sizeof(double));
  double* b = calloc((size_t)nv, sizeof(double));
  double* tau = calloc((size_t)nv, sizeof(double));
  double* Mc = calloc((size_t)nv * nv, sizeof(double));
  double* e = calloc((size_t)nv, sizeof(double));
  double* col = calloc((size_t)nv, sizeof(double));
  uint64_t seed = 99;
  double pmin = INFINITY, amax = 0;
  for (int trial = 0; trial < 20; trial++) {
    for (int k = 0; k < m->nq; k++) d->q[k] = m->q0[k] + 0.8 * fx_rand(&seed);
    if (root == SPR_ROOT_FLOATING) {
      double* qq = d->q + 3;
      for (int k = 0; k < 4; k++) qq[k] = fx_rand(&seed);
      double n = sqrt(qq[0] * qq[0] + qq[1] * qq[1] + qq[2] * qq[2] + qq[3] * qq[3]);
      for (int k = 0; k < 4; k++) qq[k] /= n;
    }
    for (int k = 0; k < nv; k++) {
      d->qd[k] = 2.0 * fx_rand(&seed);
      tau[k] = d->qfrc_applied[k] = 5.0 * fx_rand(&seed);
    }
    assert_int_equal(spr_forward(m, d), SPR_OK);
    assert_int_equal(spr_mass_matrix(m, d, M), SPR_OK);
    assert_int_equal(spr_bias_forces(m, d, b), SPR_OK);
    // backend forward dynamics against sprung's own Newton-Euler mass matrix and bias
    for (int i = 0; i < nv; i++) {
      double r = b[i];
      for (int j = 0; j < nv; j++) r += M[i * nv + j] * d->qdd[j];
      assert_near(r, tau[i], 1e-9);
    }
    // M is symmetric: spr_mass_matrix symmetrises its Newton-Euler columns, so the columns are
    // taken here from inverse dynamics, M e_j = ID(e_j) - ID(0), where round-off is all that may
    // break the symmetry; and spr_mass_matrix is their symmetric part
    for (int j = 0; j < nv; j++) {
      e[j] = 1;
      assert_int_equal(spr_inverse_dynamics(m, d, e, col), SPR_OK);
      e[j] = 0;
      for (int i = 0; i < nv; i++) Mc[i * nv + j] = col[i];
    }
    assert_int_equal(spr_inverse_dynamics(m, d, e, col), SPR_OK);
    double dmax = 0;
    for (int i = 0; i < nv; i++) dmax = fmax(dmax, fabs(M[i * nv + i]));
    for (int j = 0; j < nv; j++)
      for (int i = 0; i < nv; i++) Mc[i * nv + j] -= col[i];
    double asym = asymmetry(Mc, nv);
    if (!(asym <= 1e-12))
      fail_msg("inverse-dynamics columns of M not symmetric: max |M_ij - M_ji| / max M_ii = %.3g", asym);
    for (int i = 0; i < nv; i++)
      for (int j = 0; j < nv; j++) assert_near(M[i * nv + j], 0.5 * (Mc[i * nv + j] + Mc[j * nv + i]), 1e-12 * dmax);
    amax = fmax(amax, asym);
    // and positive definite: the Cholesky factorisation exists
    pmin = fmin(pmin, cholesky_min_pivot(M, nv));
  }
  print_message(
      "root type %d, 20 states: M asymmetric by <= %.2g, smallest Cholesky pivot %.3g (both relative to max M_ii)\n",
      (int)root, amax, pmin);
  free(Mc);
  free(e);
  free(col);
  free(M);
  free(b);
  free(tau);
  spr_data_free(d);
  spr_model_free(m);
}

static void test_mass_matrix_floating(void** state) {
  (void)state;
  check_mass_matrix_consistency(SPR_ROOT_FLOATING);
}
static void test_mass_matrix_fixed(void** state) {
  (void)state;
  check_mass_matrix_consistency(SPR_ROOT_FIXED);
}
static void test_mass_matrix_slider(void** state) {
  (void)state;
  check_mass_matrix_consistency(SPR_ROOT_SLIDER);
}
static void test_mass_matrix_planar(void** state) {
  (void)state;
  check_mass_matrix_consistency(SPR_ROOT_PLANAR_XZ);
}
static void test_mass_matrix_planar_pitch(void** state) {
  (void)state;
  check_mass_matrix_consistency(SPR_ROOT_PLANAR_XZ_PITCH);
}

// the backend's kinematics against sprung's own recursion
static void test_kinematics_agree(void** state) {
  (void)state;
  const sprRootType roots[] = {SPR_ROOT_FIXED, SPR_ROOT_SLIDER, SPR_ROOT_PLANAR_XZ, SPR_ROOT_PLANAR_XZ_PITCH,
                               SPR_ROOT_FLOATING};
  for (int ri = 0; ri < 5; ri++) {
    sprModel* m = branched_tree(roots[ri]);
    sprData* d = fx_data(m);
    uint64_t seed = 7;
    for (int k = 0; k < m->nq; k++) d->q[k] = m->q0[k] + 0.5 * fx_rand(&seed);
    if (roots[ri] == SPR_ROOT_FLOATING) {
      double n = sqrt(d->q[3] * d->q[3] + d->q[4] * d->q[4] + d->q[5] * d->q[5] + d->q[6] * d->q[6]);
      for (int k = 3; k < 7; k++) d->q[k] /= n;
    }
    for (int k = 0; k < m->nv; k++) d->qd[k] = fx_rand(&seed);
    assert_int_equal(spr_forward(m, d), SPR_OK);
    double xpos[21], xrot[63], w[21], v[21];
    spr__kinematics_rbd(m, d->q, d->qd, xpos, xrot, w, v);
    for (int b = 0; b < m->nbody; b++) {
      double p[3], R[9], om[3], vo[3];
      spr_body_pose(m, d, b, p, R);
      spr_body_velocity(m, d, b, om, vo);
      for (int k = 0; k < 3; k++) {
        assert_near(p[k], xpos[3 * b + k], 1e-12);
        assert_near(om[k], w[3 * b + k], 1e-12);
        assert_near(vo[k], v[3 * b + k], 1e-12);
      }
      for (int k = 0; k < 9; k++) assert_near(R[k], xrot[9 * b + k], 1e-12);
    }
    spr_data_free(d);
    spr_model_free(m);
  }
}

// RBDL's DynamicsTests.cc planar triple chain (docs/validation.md §3.1): q = qd = tau = 0, g along -y.
static void test_rbdl_triple_chain(void** state) {
  (void)state;
  sprSpec* s = spr_spec_new();
  sprBodyDef base = fx_body("base", 1, 0, 0, 0, 1);
  spr_spec_add_body(s, &base);
  const char* nm[3] = {"b1", "b2", "b3"};
  const char* jn[3] = {"j1", "j2", "j3"};
  for (int i = 0; i < 3; i++) {
    // RBDL Body(1, (1,0,0), (1,1,1)): m = 1, COM at x = 1, inertia diag(1,1,1)
    sprBodyDef b = fx_body(nm[i], 1.0, 1.0, 0, 0, 1.0);
    spr_spec_add_body(s, &b);
    fx_joint(s, jn[i], SPR_JOINT_REVOLUTE, i, i + 1, i == 0 ? 0.0 : 1.0, 0, 0, 0, 0, 1);
    spr_spec_joint(s, i)->limited = 0;
  }
  sprOptions o = spr_spec_options(s);
  o.gravity[1] = -9.81;
  o.gravity[2] = 0;
  o.timestep = 1e-3;
  spr_spec_set_options(s, &o);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  assert_near(d->qdd[0], -6.03692307692308, 1e-12);
  assert_near(d->qdd[1], 3.77307692307692, 1e-12);
  assert_near(d->qdd[2], 1.50923076923077, 1e-12);
  spr_data_free(d);
  spr_model_free(m);
}

// ---------------------------------------------------------------- springs

// A mass on a prismatic spring and a disc on a torsion spring, no gravity along the motion:
// omega = sqrt(k/m) and sqrt(k/I). Measured from zero crossings over several periods.
static double measure_period(sprModel* m, int dof, int ncross) {
  sprData* d = fx_data(m);
  double prev = d->q[dof], tprev = 0, first = -1, last = -1;
  int n = 0;
  while (n < ncross) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    double q = d->q[dof];
    if ((prev < 0) != (q < 0)) {
      double t = tprev + (d->time - tprev) * prev / (prev - q);
      if (first < 0) first = t;
      last = t;
      n++;
    }
    prev = q;
    tprev = d->time;
  }
  spr_data_free(d);
  return 2.0 * (last - first) / (ncross - 1);
}

static void test_spring_frequencies(void** state) {
  (void)state;
  for (int rot = 0; rot < 2; rot++) {
    sprSpec* s = spr_spec_new();
    sprBodyDef base = fx_body("base", 1, 0, 0, 0, 1), body = fx_body("mass", 2.5, 0, 0, 0, 0.04);
    spr_spec_add_body(s, &base);
    spr_spec_add_body(s, &body);
    // axes chosen so gravity (-z) does no work: slide along x, spin about z through the COM
    int j = fx_joint(s, "spring", rot ? SPR_JOINT_REVOLUTE : SPR_JOINT_PRISMATIC, 0, 1, 0, 0, 0, rot ? 0 : 1, 0, rot);
    sprJointDef* jd = spr_spec_joint(s, j);
    jd->limited = 0;
    jd->stiffness = rot ? 30.0 : 400.0;
    jd->rest = 0.0;
    jd->q0 = rot ? 0.2 : 0.05;
    fx_set_dt(s, 1e-4, SPR_INTEGRATOR_RK4);
    sprModel* m = fx_compile(s);
    spr_spec_free(s);
    double T = measure_period(m, 0, 9);
    double w_exact = rot ? sqrt(30.0 / 0.04) : sqrt(400.0 / 2.5);
    assert_rel(2 * M_PI / T, w_exact, 1e-6);
    spr_model_free(m);
  }
}

// ---------------------------------------------------------------- determinism

// the state after nsteps of the branched tree with the given integrator, hashed bit by bit
static uint64_t run_hash(int nsteps, sprIntegrator in) {
  sprSpec* s = branched_spec(SPR_ROOT_FLOATING);
  fx_set_dt(s, 1e-3, in);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  assert_int_equal(m->opt.integrator, in);
  sprData* d = fx_data(m);
  for (int k = 0; k < m->nv; k++) d->qd[k] = 0.3 * (k % 3) - 0.2;
  for (int i = 0; i < nsteps; i++) assert_int_equal(spr_step(m, d), SPR_OK);
  uint64_t h = fx_hash(d->q, m->nq, 1469598103934665603ull);
  h = fx_hash(d->qd, m->nv, h);
  spr_data_free(d);
  spr_model_free(m);
  return h;
}

// two runs from the same model give bit-identical states, for each integrator; and the
// integrators differ from each other (the runs really use the integrator asked for)
static void test_determinism(void** state) {
  (void)state;
  const sprIntegrator ins[2] = {SPR_INTEGRATOR_EULER, SPR_INTEGRATOR_RK4};
  uint64_t h[2];
  for (int i = 0; i < 2; i++) {
    h[i] = run_hash(2000, ins[i]);
    assert_true(run_hash(2000, ins[i]) == h[i]);
  }
  assert_true(h[0] != h[1]);
}

// a copy continues bit-identically, and a reset returns to the initial state
static void test_copy_and_reset(void** state) {
  (void)state;
  sprModel* m = double_pendulum(SPR_INTEGRATOR_RK4, 1e-3);
  sprData* a = fx_data(m);
  sprData* b = fx_data(m);
  for (int i = 0; i < 300; i++) spr_step(m, a);
  assert_int_equal(spr_data_copy(m, b, a), SPR_OK);
  for (int i = 0; i < 300; i++) {
    spr_step(m, a);
    spr_step(m, b);
  }
  assert_memory_equal(a->q, b->q, sizeof(double) * (size_t)m->nq);
  assert_memory_equal(a->qd, b->qd, sizeof(double) * (size_t)m->nv);
  spr_data_reset(m, a);
  assert_near(a->time, 0, 0);
  assert_memory_equal(a->q, m->q0, sizeof(double) * (size_t)m->nq);
  spr_data_free(a);
  spr_data_free(b);
  spr_model_free(m);
}

// ---------------------------------------------------------------- divergence

// An absurd step on a stiff spring makes the state explode: the step fails, names the joint
// and the time, and leaves the last good state.
static void test_divergence_reported(void** state) {
  (void)state;
  sprSpec* s = spr_spec_new();
  sprBodyDef base = fx_body("base", 1, 0, 0, 0, 1), body = fx_body("link", 0.01, 0, 0, 0, 1e-6);
  spr_spec_add_body(s, &base);
  spr_spec_add_body(s, &body);
  int j = fx_joint(s, "wrist", SPR_JOINT_REVOLUTE, 0, 1, 0, 0, 0, 0, 0, 1);
  spr_spec_joint(s, j)->limited = 0;
  spr_spec_joint(s, j)->stiffness = 1e6;
  spr_spec_joint(s, j)->q0 = 0.1;
  fx_set_dt(s, 1e-2, SPR_INTEGRATOR_EULER);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  sprStatus st = SPR_OK;
  int i = 0;
  for (; i < 1000 && st == SPR_OK; i++) st = spr_step(m, d);
  assert_int_equal(st, SPR_ERR_DIVERGED);
  assert_contains(d->error, "wrist");
  assert_contains(d->error, "t = ");
  assert_true(isfinite(d->q[0]));
  spr_data_free(d);
  spr_model_free(m);
}

// ---------------------------------------------------------------- ledger without actuators

// Joint spring, damper and limit: the ledger E(t) - E(0) - W_in + W_diss closes. With smooth
// forces RK4 closes it to round-off; the one-sided limit has a kink where RK4 drops to low
// order, so with the limit engaged the residual is limited by the kink crossings.
static double ledger_run(int limited, double* dissipated) {
  sprSpec* s = spr_spec_new();
  sprBodyDef base = fx_body("base", 1, 0, 0, 0, 1), arm = fx_body("arm", 1.0, 0.5, 0, 0, 0.02);
  spr_spec_add_body(s, &base);
  spr_spec_add_body(s, &arm);
  int j = fx_joint(s, "hinge", SPR_JOINT_REVOLUTE, 0, 1, 0, 0, 0, 0, 1, 0);
  sprJointDef* jd = spr_spec_joint(s, j);
  jd->limited = limited;
  jd->lower = -0.5;
  jd->upper = 1.2;
  jd->damping = 0.05;
  jd->stiffness = 2.0;
  fx_set_dt(s, 1e-4, SPR_INTEGRATOR_RK4);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  sprEnergy e;
  double worst = 0, peak = 0;
  for (int i = 0; i < 30000; i++) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    spr_energy(m, d, &e);
    worst = fmax(worst, fabs(e.residual));
    peak = fmax(peak, e.kinetic + e.elastic);
  }
  *dissipated = e.dissipated_joint;
  spr_data_free(d);
  spr_model_free(m);
  return worst / peak;
}

static void test_ledger_passive(void** state) {
  (void)state;
  double diss;
  double smooth = ledger_run(0, &diss);
  assert_true(diss > 0.1);
  if (!(smooth < 1e-9)) fail_msg("smooth case: ledger residual %.3g of peak energy", smooth);
  double kinked = ledger_run(1, &diss);
  assert_true(diss > 0.1);
  if (!(kinked < 1e-4)) fail_msg("with limit: ledger residual %.3g of peak energy", kinked);
}

// ---------------------------------------------------------------- prescribed motion

typedef struct {
  double amp, w;
} Sine;

static void sine_motion(double t, void* user, double* q, double* qd, double* qdd) {
  const Sine* s = user;
  *q = s->amp * sin(s->w * t);
  *qd = s->amp * s->w * cos(s->w * t);
  *qdd = -s->amp * s->w * s->w * sin(s->w * t);
}

// The shoulder of the double pendulum follows a sine exactly; the elbow swings freely. The force
// that realises it must equal inverse dynamics (sprung's own RNEA) at the simulated accelerations.
// Replaying that force as a torque input (held over each step) gives the motion back with an
// error that is first order in the step: it halves when the step halves.
static double prescribed_run(double h, int check) {
  Sine sine = {0.4, 5.0};
  char err[SPR_ERROR_SIZE];
  sprSpec* s = spr_urdf_load(SPRUNG_SOURCE_DIR "/examples/urdf/double_pendulum.urdf", err, sizeof err);
  fx_set_dt(s, h, SPR_INTEGRATOR_RK4);
  assert_int_equal(spr_spec_set_prescribed(s, spr_spec_find_joint(s, "shoulder"), sine_motion, &sine), SPR_OK);
  sprModel* m = fx_compile(s);
  sprSpec* s2 = spr_urdf_load(SPRUNG_SOURCE_DIR "/examples/urdf/double_pendulum.urdf", err, sizeof err);
  fx_set_dt(s2, h, SPR_INTEGRATOR_RK4);
  sprModel* m2 = fx_compile(s2);
  spr_spec_free(s);
  spr_spec_free(s2);
  sprData* d = fx_data(m);
  sprData* d2 = fx_data(m2);
  d2->qd[0] = d->qd[0]; // the prescription starts the shoulder at the sine's initial speed
  double tau[2], worst_id = 0, worst_q = 0, max_tau = 0;
  long n = (long)(0.1 / h + 0.5);
  for (long i = 0; i < n; i++) {
    d2->qfrc_applied[0] = d->qfrc_prescribed[0];
    assert_int_equal(spr_step(m, d), SPR_OK);
    assert_int_equal(spr_step(m2, d2), SPR_OK);
    double q, qd, qdd;
    sine_motion(d->time, &sine, &q, &qd, &qdd);
    if (check) {
      assert_true(d->q[0] == q && d->qd[0] == qd); // follows exactly
      assert_true(d->prescribed_residual < 1e-10);
      assert_int_equal(spr_inverse_dynamics(m, d, d->qdd, tau), SPR_OK);
      worst_id = fmax(worst_id, fabs(tau[0] - d->qfrc_prescribed[0]));
      assert_near(tau[1], 0, 1e-9); // nothing drives the free elbow
      max_tau = fmax(max_tau, fabs(d->qfrc_prescribed[0]));
    }
    worst_q = fmax(worst_q, fabs(d2->q[1] - d->q[1]));
  }
  if (check) {
    assert_true(max_tau > 1.0);
    if (!(worst_id < 1e-9 * max_tau)) fail_msg("prescribed force vs inverse dynamics: %.3g N m", worst_id);
  }
  spr_data_free(d);
  spr_data_free(d2);
  spr_model_free(m);
  spr_model_free(m2);
  return worst_q;
}

static void test_prescribed_motion(void** state) {
  (void)state;
  double e1 = prescribed_run(2e-4, 1), e2 = prescribed_run(1e-4, 1);
  print_message("torque replay of the prescribed force, 0.1 s: elbow off by %.3g rad (h = 2e-4), %.3g (1e-4)\n", e1,
                e2);
  assert_true(e1 / e2 > 1.6 && e1 / e2 < 2.5);
}

// a floating-root tree with three prescribed joints: the dynamics of all DOFs still satisfy
// M qdd + b = tau_applied + tau_prescribed
static void test_prescribed_tree(void** state) {
  (void)state;
  static Sine sines[3] = {{0.3, 4}, {0.5, 6}, {0.2, 9}};
  sprSpec* s = spr_spec_new();
  const char* names[3] = {"root_body", "a", "b"};
  for (int i = 0; i < 3; i++) {
    sprBodyDef b = fx_body(names[i], 1.0 + i, 0.02 * i, 0.01, -0.1, 0.02 + 0.01 * i);
    spr_spec_add_body(s, &b);
  }
  sprBodyDef c = fx_body("c", 0.7, 0.01, 0, -0.05, 0.01);
  spr_spec_add_body(s, &c);
  int j1 = fx_joint(s, "j1", SPR_JOINT_REVOLUTE, 0, 1, 0, 0.1, -0.2, 0, 1, 0);
  int j2 = fx_joint(s, "j2", SPR_JOINT_PRISMATIC, 1, 2, 0, 0, -0.3, 0, 0, 1);
  int j3 = fx_joint(s, "j3", SPR_JOINT_REVOLUTE, 0, 3, 0, -0.1, -0.2, 1, 0, 0);
  spr_spec_set_prescribed(s, j1, sine_motion, &sines[0]);
  spr_spec_set_prescribed(s, j2, sine_motion, &sines[1]);
  spr_spec_set_prescribed(s, j3, sine_motion, &sines[2]);
  sprRootDef r = spr_root_def_default();
  r.type = SPR_ROOT_FLOATING;
  r.qd0[3] = 0.5;
  spr_spec_set_root(s, &r);
  fx_set_dt(s, 1e-4, SPR_INTEGRATOR_RK4);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  double M[81], bias[9];
  for (int i = 0; i < 300; i++) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    spr_mass_matrix(m, d, M);
    spr_bias_forces(m, d, bias);
    for (int k = 0; k < m->nv; k++) {
      double lhs = bias[k];
      for (int j = 0; j < m->nv; j++) lhs += M[k * m->nv + j] * d->qdd[j];
      assert_near(lhs, d->qfrc_prescribed[k], 1e-9);
    }
  }
  spr_data_free(d);
  spr_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_free_fall_rk4),
      cmocka_unit_test(test_free_fall_euler_discrete),
      cmocka_unit_test(test_no_engine_defaults),
      cmocka_unit_test(test_pendulum_period),
      cmocka_unit_test(test_double_pendulum_rk4_drift),
      cmocka_unit_test(test_pendulum_euler_bounded),
      cmocka_unit_test(test_double_pendulum_euler_first_order),
      cmocka_unit_test(test_double_pendulum_reference),
      cmocka_unit_test(test_mass_matrix_floating),
      cmocka_unit_test(test_mass_matrix_fixed),
      cmocka_unit_test(test_mass_matrix_slider),
      cmocka_unit_test(test_mass_matrix_planar),
      cmocka_unit_test(test_mass_matrix_planar_pitch),
      cmocka_unit_test(test_kinematics_agree),
      cmocka_unit_test(test_rbdl_triple_chain),
      cmocka_unit_test(test_spring_frequencies),
      cmocka_unit_test(test_determinism),
      cmocka_unit_test(test_copy_and_reset),
      cmocka_unit_test(test_divergence_reported),
      cmocka_unit_test(test_ledger_passive),
      cmocka_unit_test(test_prescribed_motion),
      cmocka_unit_test(test_prescribed_tree),
  };
  return cmocka_run_group_tests_name("engine", tests, NULL, NULL);
}
