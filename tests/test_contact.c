/* labels: unit;validation -- sprung tests, test_contact.c: ground contact laws against closed
 * forms (docs/validation.md §2), friction against Coulomb's law, and the energy audit. */
#include <stdlib.h>

#include "fixtures.h"
#include "sprung/robots/register.h"
#include "sprung/robots/robots.h"
#include "sprung/robots/standard_man.h"

// a box of mass m on n contact points at its bottom face, on a given root
static sprModel* block(double mass, int npoints, const sprContactParams* p, sprRootType root, double z0, double vz0,
                       double vx0, double gz, double dt, sprIntegrator in, const sprGroundDef* ground, double pitch) {
  sprSpec* s = spr_spec_new();
  sprBodyDef b = fx_body("block", mass, 0, 0, 0, 0.01);
  spr_spec_add_body(s, &b);
  static const double corners[4][2] = {{-0.1, -0.05}, {0.1, -0.05}, {0.1, 0.05}, {-0.1, 0.05}};
  for (int i = 0; i < npoints; i++) {
    sprContactDef c = spr_contact_def_default();
    c.body = 0;
    c.params = *p;
    if (npoints > 1) {
      c.pos[0] = corners[i][0];
      c.pos[1] = corners[i][1];
    }
    assert_int_not_equal(spr_spec_add_contact(s, &c), SPR_NONE);
  }
  sprRootDef r = spr_root_def_default();
  r.type = root;
  r.pos[2] = z0;
  r.rpy[1] = pitch;
  if (root == SPR_ROOT_SLIDER) {
    r.qd0[0] = vz0;
  } else {
    r.qd0[0] = vx0;
    r.qd0[1] = vz0;
  }
  assert_int_equal(spr_spec_set_root(s, &r), SPR_OK);
  if (ground) assert_int_equal(spr_spec_set_ground(s, ground), SPR_OK);
  sprOptions o = spr_spec_options(s);
  o.gravity[2] = gz;
  o.timestep = dt;
  o.integrator = in;
  spr_spec_set_options(s, &o);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  return m;
}

// ---------------------------------------------------------------- static rest

// n identical Kelvin-Voigt contacts carry the weight: d = m g / (n k)
static void test_static_rest(void** state) {
  (void)state;
  sprContactParams p = spr_contact_params_default();
  p.k = 2e4;
  p.c = 400;
  const double mass = 3.0, g = 9.81;
  sprModel* m = block(mass, 4, &p, SPR_ROOT_SLIDER, 0.0, 0, 0, -g, 1e-4, SPR_INTEGRATOR_EULER, NULL, 0);
  sprData* d = fx_data(m);
  for (int i = 0; i < 40000; i++) assert_int_equal(spr_step(m, d), SPR_OK);
  for (int c = 0; c < 4; c++) assert_near(d->con_depth[c], mass * g / (4 * p.k), 1e-12);
  double F[3], cop[3];
  spr_ground_reaction(m, d, SPR_NONE, F, cop);
  assert_near(F[2], mass * g, 1e-8);
  assert_near(cop[0], 0, 1e-12); // symmetric corners: the centre of pressure is under the COM
  assert_near(cop[2], 0, 1e-12);
  spr_data_free(d);
  spr_model_free(m);
}

// ---------------------------------------------------------------- bounces

typedef struct {
  double t_in, t_out, v_in, v_out, x_max, work_ground;
} Bounce;

// drop a unit point mass at g = 0 onto the ground at v_in; locate the touchdown (depth = 0) and
// the release (the unclamped force crosses zero, or depth = 0 again) by interpolation
static Bounce bounce(const sprContactParams* p, double mass, double v_in, double dt) {
  sprModel* m = block(mass, 1, p, SPR_ROOT_SLIDER, 1e-4, -v_in, 0, 0.0, dt, SPR_INTEGRATOR_RK4, NULL, 0);
  sprData* d = fx_data(m);
  Bounce b;
  memset(&b, 0, sizeof b);
  b.t_in = b.t_out = -1;
  double prev_depth = d->con_depth[0], prev_f = -1, t_prev = 0;
  sprEnergy e0;
  spr_energy(m, d, &e0);
  b.v_in = v_in;
  for (int i = 0; i < 10000000 && b.t_out < 0; i++) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    double depth = d->con_depth[0];
    double dd = -d->qd[0];
    double dn = p->normal == SPR_NORMAL_HUNT_CROSSLEY ? pow(fmax(depth, 0), p->n) : depth;
    double f = p->normal == SPR_NORMAL_HUNT_CROSSLEY ? dn * (p->k + p->c * dd) : p->k * depth + p->c * dd;
    if (b.t_in < 0 && prev_depth <= 0 && depth > 0)
      b.t_in = t_prev + (d->time - t_prev) * (-prev_depth) / (depth - prev_depth);
    if (b.t_in >= 0) {
      if (depth > b.x_max) b.x_max = depth;
      if (prev_f > 0 && f <= 0)
        b.t_out = t_prev + (d->time - t_prev) * prev_f / (prev_f - f);
      else if (prev_depth > 0 && depth <= 0)
        b.t_out = t_prev + (d->time - t_prev) * prev_depth / (prev_depth - depth);
    }
    prev_depth = depth;
    prev_f = depth > 0 ? f : -1;
    t_prev = d->time;
  }
  // after release the body flies freely (g = 0): its speed is the exit velocity
  for (int i = 0; i < 100; i++) spr_step(m, d);
  b.v_out = d->qd[0];
  sprEnergy e1;
  spr_energy(m, d, &e1);
  b.work_ground = e1.kinetic - e0.kinetic;
  spr_data_free(d);
  spr_model_free(m);
  return b;
}

// Kelvin-Voigt with the force clamped at zero: Schwager & Poeschel 2007 (docs/validation.md §2.1(b)),
// m = 1, k = 1e4, v_in = 1: e and the contact time t_c for several damping ratios
static void test_kelvin_voigt_restitution(void** state) {
  (void)state;
  const double rows[4][3] = {{0.05, 0.858758, 3.045360e-2},
                             {0.30, 0.450975, 2.654475e-2},
                             {0.70, 0.210285, 2.227562e-2},
                             {0.95, 0.144813, 2.034015e-2}};
  for (int r = 0; r < 4; r++) {
    sprContactParams p = spr_contact_params_default();
    p.k = 1e4;
    p.c = 2 * rows[r][0] * sqrt(p.k * 1.0);
    Bounce b = bounce(&p, 1.0, 1.0, 1e-6);
    assert_rel(b.v_out / b.v_in, rows[r][1], 1e-3);
    assert_rel(b.t_out - b.t_in, rows[r][2], 1e-3);
    assert_true(b.work_ground < 0); // the ground never gives energy back beyond what it took
  }
}

// the closed form itself, evaluated here independently of the table
static void test_kelvin_voigt_closed_form(void** state) {
  (void)state;
  const double k = 2.5e4, mass = 0.7, zeta = 0.4;
  const double w0 = sqrt(k / mass), beta = zeta * w0, w = w0 * sqrt(1 - zeta * zeta);
  const double tc = (M_PI - atan(2 * beta * w / (w * w - beta * beta))) / w; // zeta < 1/sqrt(2)
  const double e = exp(-beta * tc);
  sprContactParams p = spr_contact_params_default();
  p.k = k;
  p.c = 2 * zeta * sqrt(k * mass);
  Bounce b = bounce(&p, mass, 0.6, 1e-6);
  assert_rel(b.v_out / b.v_in, e, 1e-3);
  assert_rel(b.t_out - b.t_in, tc, 1e-3);
}

// Hunt-Crossley F = k x^n + lambda x^n xd (Marhefka & Orin 1999; docs/validation.md §2.2):
// x_max = {(n+1) (m/lambda^2) [lambda v - k ln(1 + lambda v / k)]}^(1/(n+1)), and e solves
// (1 + a) = (1 - a e) exp(a (1 + e)) with a = lambda v / k.
static double hc_e(double a) {
  double e = 1 - 2 * a / 3;
  for (int i = 0; i < 100; i++) {
    double f = a * (1 + e) - log((1 + a) / (1 - a * e));
    double df = a - a / (1 - a * e);
    e -= f / df;
  }
  return e;
}

static void test_hunt_crossley_bounce(void** state) {
  (void)state;
  // rows of docs/validation.md §2.2: k, lambda, n, v_in, x_max, e
  const double rows[3][6] = {{1e5, 1e4, 1.5, 1.0, 1.06570862e-2, 0.9374756},
                             {1e5, 5e4, 1.5, 1.0, 9.77770326e-3, 0.7484349},
                             {1e5, 2e4, 1.0, 0.5, 1.53130993e-3, 0.9374756}};
  for (int r = 0; r < 3; r++) {
    sprContactParams p = spr_contact_params_default();
    p.normal = SPR_NORMAL_HUNT_CROSSLEY;
    p.k = rows[r][0];
    p.c = rows[r][1];
    p.n = rows[r][2];
    double v = rows[r][3];
    double a = p.c * v / p.k;
    double xmax = pow((p.n + 1) / (p.c * p.c) * (p.c * v - p.k * log(1 + a)), 1 / (p.n + 1));
    assert_rel(xmax, rows[r][4], 1e-7); // the closed form reproduces the table
    assert_rel(hc_e(a), rows[r][5], 1e-6);
    Bounce b = bounce(&p, 1.0, v, 1e-6);
    assert_rel(b.x_max, xmax, 1e-3);
    assert_rel(b.v_out / b.v_in, hc_e(a), 1e-3);
    assert_true(b.work_ground < 0);
  }
}

// seed 003's law (n = 1, k = 8e3 N/m, lambda = 1e4 N s/m^2) is heavily damped: lambda/k = 1.25 s/m
static void test_biobiped_normal_law(void** state) {
  (void)state;
  sprContactParams p;
  p = spr_biobiped_contact();
  p.friction = SPR_FRICTION_NONE;
  Bounce b = bounce(&p, 1.0, 0.5, 1e-6);
  assert_rel(b.v_out / b.v_in, hc_e(p.c * 0.5 / p.k), 1e-3);
}

// ---------------------------------------------------------------- friction

// a block pushed along flat ground slides with deceleration mu_k g, then sticks
static void test_block_slides_then_sticks(void** state) {
  (void)state;
  sprContactParams p;
  p = spr_biobiped_contact(); // stick-slip: mu_k 0.6, mu_s 0.8, v 1 mm/s, k_t 1e4, d_t 40
  p.normal = SPR_NORMAL_KELVIN_VOIGT;
  p.k = 1e5;
  p.c = 1e3;
  const double mass = 2.0, g = 9.81;
  const double z0 = -mass * g / (4 * p.k); // start at the static sinkage
  sprModel* m = block(mass, 4, &p, SPR_ROOT_PLANAR_XZ, z0, 0, 1.0, -g, 1e-5, SPR_INTEGRATOR_EULER, NULL, 0);
  sprData* d = fx_data(m);
  double t1 = -1, t2 = -1, v_prev = d->qd[0], tp = 0;
  for (int i = 0; i < 50000; i++) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    double v = d->qd[0];
    if (t1 < 0 && v_prev > 0.8 && v <= 0.8) t1 = tp + (d->time - tp) * (v_prev - 0.8) / (v_prev - v);
    if (t2 < 0 && v_prev > 0.2 && v <= 0.2) t2 = tp + (d->time - tp) * (v_prev - 0.2) / (v_prev - v);
    v_prev = v;
    tp = d->time;
  }
  assert_true(t1 > 0 && t2 > t1);
  assert_rel(0.6 / (t2 - t1), p.mu_k * g, 1e-3);
  // at rest and stuck
  assert_true(fabs(d->qd[0]) < p.v_trans);
  for (int c = 0; c < 4; c++) assert_int_equal(d->con_mode[c], SPR_CONTACT_STICK);
  double x_stop = d->q[0];
  for (int i = 0; i < 20000; i++) spr_step(m, d);
  assert_near(d->q[0], x_stop, 1e-5);
  // the audit: the sliding kinetic energy went into the ground
  sprEnergy e;
  spr_energy(m, d, &e);
  assert_rel(e.dissipated_ground, 0.5 * mass * 1.0, 2e-3);
  spr_data_free(d);
  spr_model_free(m);
}

// on an incline below atan(mu_s) the block holds, its drift bounded by the stiction spring;
// above it slides with a = g (sin a - mu_k cos a). The block is set down at rest, so the
// stiction springs take the load suddenly: with seed 003's d_t = 40 N s/m (damping ratio 0.4 on
// this 1 kg block) the overshoot alone would exceed mu_s F_n between atan(mu_k) and atan(mu_s),
// so the holding case uses a critically damped stiction spring (d_t = 100 N s/m per point).
static void incline(double angle, double* accel, double* drift, int* stuck) {
  sprContactParams p;
  p = spr_biobiped_contact();
  p.d_t = 100;
  p.normal = SPR_NORMAL_KELVIN_VOIGT;
  p.k = 1e5;
  p.c = 1e3;
  const double mass = 1.0, g = 9.81;
  sprGroundDef gr = spr_ground_def_slope(angle);
  // start resting on the plane at the static normal sinkage
  double dn = mass * g * cos(angle) / (4 * p.k);
  sprModel* m = block(mass, 4, &p, SPR_ROOT_PLANAR_XZ, 0, 0, 0, -g, 1e-5, SPR_INTEGRATOR_EULER, &gr, -angle);
  sprData* d = fx_data(m);
  d->q[0] = -dn * gr.normal[0];
  d->q[1] = -dn * gr.normal[2];
  spr_forward(m, d);
  const double ux = cos(angle), uz = sin(angle); // up-slope direction
  double s0 = d->q[0] * ux + d->q[1] * uz;
  double v1 = 0, t1 = 0;
  for (int i = 0; i < 100000; i++) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    if (i == 49999) {
      v1 = d->qd[0] * ux + d->qd[1] * uz;
      t1 = d->time;
    }
  }
  double v2 = d->qd[0] * ux + d->qd[1] * uz;
  *accel = -(v2 - v1) / (d->time - t1); // down-slope acceleration over the second half
  *drift = s0 - (d->q[0] * ux + d->q[1] * uz);
  *stuck = 1;
  for (int c = 0; c < 4; c++) *stuck &= d->con_mode[c] == SPR_CONTACT_STICK;
  spr_data_free(d);
  spr_model_free(m);
}

static void test_incline(void** state) {
  (void)state;
  double a, drift;
  int stuck;
  const double g = 9.81;
  // mu_k = 0.6 < tan 35 deg = 0.70 < mu_s = 0.8: holds by stiction alone; the springs take m g sin a
  double lo = 35 * M_PI / 180;
  incline(lo, &a, &drift, &stuck);
  assert_true(stuck);
  assert_near(a, 0, 1e-6);
  assert_rel(drift, 1.0 * g * sin(lo) / (4 * 1e4), 2e-2);
  // tan 45 deg = 1 > 0.8: slides at g (sin a - mu_k cos a)
  double hi = 45 * M_PI / 180;
  incline(hi, &a, &drift, &stuck);
  assert_false(stuck);
  assert_rel(a, g * (sin(hi) - 0.6 * cos(hi)), 2e-3);
}

// the continuous stick-slip law and regularised Coulomb at set slip speeds
static void test_continuous_friction_law(void** state) {
  (void)state;
  for (int law = 0; law < 2; law++) {
    sprContactParams p;
    p = spr_standard_man_contact();
    if (law) p.friction = SPR_FRICTION_COULOMB;
    const double mass = 1.0;
    sprModel* m = block(mass, 1, &p, SPR_ROOT_PLANAR_XZ, -1e-3, 0, 0, -9.81, 1e-4, SPR_INTEGRATOR_EULER, NULL, 0);
    sprData* d = fx_data(m);
    const double vs[5] = {0.5, 1.0, 1.25, 1.5, 3.0};
    for (int i = 0; i < 5; i++) {
      double v = vs[i] * p.v_trans;
      d->qd[0] = v;
      d->qd[1] = 0;
      assert_int_equal(spr_forward(m, d), SPR_OK);
      double mu;
      if (law)
        mu = p.mu_k * tanh(v / p.v_trans);
      else if (v < p.v_trans)
        mu = p.mu_s * v / p.v_trans;
      else if (v < 1.5 * p.v_trans)
        mu = p.mu_s - (v - p.v_trans) * (p.mu_s - p.mu_k) / (0.5 * p.v_trans);
      else
        mu = p.mu_k;
      assert_near(d->con_force[0], -mu * d->con_fn[0], 1e-12);
    }
    spr_data_free(d);
    spr_model_free(m);
  }
}

// a sphere rolling without slipping has zero slip velocity: no friction. Its normal force acts
// at the lowest point and the penetration is r - (height of the centre)
static void test_sphere_rolls(void** state) {
  (void)state;
  sprSpec* s = spr_spec_new();
  sprBodyDef b = fx_body("ball", 1.0, 0, 0, 0, 0.004);
  spr_spec_add_body(s, &b);
  sprContactDef c = spr_contact_def_default();
  c.body = 0;
  c.radius = 0.1;
  c.params = spr_standard_man_contact();
  spr_spec_add_contact(s, &c);
  sprRootDef r = spr_root_def_default();
  r.type = SPR_ROOT_FLOATING;
  r.pos[2] = 0.099;
  r.qd0[0] = 1.0;
  r.qd0[4] = 1.0 / 0.1; // omega_y = v / r rolls forward
  spr_spec_set_root(s, &r);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  assert_near(d->con_depth[0], 0.001, 1e-15);
  assert_near(d->con_force[0], 0, 1e-12);
  assert_true(d->con_fn[0] > 0);
  assert_near(d->con_point[0], 0, 1e-15);
  assert_near(d->con_point[2], 0, 1e-15);
  spr_data_free(d);
  spr_model_free(m);
}

// ---------------------------------------------------------------- energy audit

// bouncing under gravity on the seed-003 ground: the ground only ever takes energy (its dissipation
// is never negative and only grows), and the ledger closes
static void test_energy_audit(void** state) {
  (void)state;
  sprContactParams p;
  p = spr_biobiped_contact();
  sprModel* m = block(2.0, 4, &p, SPR_ROOT_PLANAR_XZ, 0.05, 0, 0.3, -9.81, 1e-5, SPR_INTEGRATOR_RK4, NULL, 0);
  sprData* d = fx_data(m);
  sprEnergy e;
  double prev = 0, worst = 0;
  for (int i = 0; i < 100000; i++) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    spr_energy(m, d, &e);
    assert_true(e.dissipated_ground >= prev - 1e-12);
    prev = e.dissipated_ground;
    worst = fmax(worst, fabs(e.residual));
  }
  assert_true(e.dissipated_ground > 0.5);
  if (!(worst < 1e-4 * fabs(e.total0))) fail_msg("ledger residual %.3g J of %.3g J", worst, e.total0);
  spr_data_free(d);
  spr_model_free(m);
}

// ---------------------------------------------------------------- presets and bad input

static void test_presets(void** state) {
  (void)state;
  sprContactParams p = spr_biobiped_contact();
  // seed 003 Table I
  assert_int_equal(p.normal, SPR_NORMAL_HUNT_CROSSLEY);
  assert_near(p.k, 8e3, 0);
  assert_near(p.c, 1e4, 0);
  assert_near(p.n, 1, 0);
  assert_int_equal(p.friction, SPR_FRICTION_STICK_SLIP);
  assert_near(p.mu_k, 0.6, 0);
  assert_near(p.v_trans, 0.001, 0);
  assert_near(p.mu_s, 0.8, 0);
  assert_near(p.k_t, 1e4, 0);
  assert_near(p.d_t, 40, 0);
  // seed 001: stick-slip continuous, mu_k 0.6, mu_s 0.8, v 0.01 m/s
  p = spr_standard_man_contact();
  assert_int_equal(p.friction, SPR_FRICTION_CONTINUOUS);
  assert_near(p.mu_k, 0.6, 0);
  assert_near(p.mu_s, 0.8, 0);
  assert_near(p.v_trans, 0.01, 0);
  assert_true(p.damp_compression_only);
}

// the engine's preset registry: empty until the models register theirs; copies; refuses a
// different set under a taken name
static void test_preset_registry(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE] = "";
  sprContactParams p, q = spr_contact_params_default();
  assert_int_equal(spr_contact_preset("biobiped", &p), SPR_ERR_INVALID); // the engine ships none
  assert_int_equal(spr_models_register(err, sizeof err), SPR_OK);
  assert_int_equal(spr_models_register(err, sizeof err), SPR_OK); // idempotent
  assert_int_equal(spr_contact_preset("biobiped", &p), SPR_OK);
  sprContactParams b = spr_biobiped_contact();
  assert_true(p.normal == b.normal && p.k == b.k && p.c == b.c && p.friction == b.friction && p.v_trans == b.v_trans);
  assert_int_equal(spr_contact_preset("standard_man", &p), SPR_OK);
  assert_int_equal(spr_contact_preset("moon", &p), SPR_ERR_INVALID);
  q.k = 123;
  assert_int_equal(spr_contact_preset_register("moon", &q, err, sizeof err), SPR_OK);
  q.k = 456; // the registry kept its own copy
  assert_int_equal(spr_contact_preset("moon", &p), SPR_OK);
  assert_near(p.k, 123, 0);
  assert_int_equal(spr_contact_preset_register("moon", &q, err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, "different contact preset named 'moon'");
  q.k = -1;
  assert_int_equal(spr_contact_preset_register("mars", &q, err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, "contact preset 'mars': stiffness k");
  assert_int_equal(spr_contact_preset_register("a b", &q, err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, "name 'a b'");
  int n = spr_contact_preset_count(), found = 0;
  for (int i = 0; i < n; i++) found += strcmp(spr_contact_preset_name(i), "moon") == 0;
  assert_int_equal(found, 1);
  assert_null(spr_contact_preset_name(n));
}

static void expect_bad(sprContactParams p, const char* needle) {
  sprSpec* s = spr_spec_new();
  sprBodyDef b = fx_body("foot", 1, 0, 0, 0, 0.01);
  spr_spec_add_body(s, &b);
  sprContactDef c = spr_contact_def_default();
  c.body = 0;
  c.name = "heel";
  c.params = p;
  assert_int_equal(spr_spec_add_contact(s, &c), SPR_NONE);
  assert_contains(spr_spec_error(s), "contact 'heel'");
  assert_contains(spr_spec_error(s), needle);
  spr_spec_free(s);
}

static void test_bad_input(void** state) {
  (void)state;
  sprContactParams p = spr_contact_params_default(), q;
  q = p;
  q.k = -1;
  expect_bad(q, "stiffness k");
  q = p;
  q.c = -1;
  expect_bad(q, "damping c");
  q = p;
  q.friction = SPR_FRICTION_STICK_SLIP;
  q.mu_s = 0.5;
  q.mu_k = 0.6;
  expect_bad(q, "mu_s");
  q = p;
  q.friction = SPR_FRICTION_CONTINUOUS;
  q.v_trans = 0;
  expect_bad(q, "v_trans");
  q = p;
  q.friction = SPR_FRICTION_STICK_SLIP;
  q.k_t = -3;
  expect_bad(q, "k_t");
  q = p;
  q.friction = SPR_FRICTION_STICK_SLIP;
  q.d_t = -3;
  expect_bad(q, "d_t");
  // a contact on a body that does not exist
  sprSpec* s = spr_spec_new();
  sprContactDef c = spr_contact_def_default();
  c.body = 3;
  assert_int_equal(spr_spec_add_contact(s, &c), SPR_NONE);
  assert_contains(spr_spec_error(s), "body 3 does not exist");
  spr_spec_free(s);
  // parameters by name, as the URDF loader and the CLI set them
  char err[SPR_ERROR_SIZE];
  q = p;
  assert_int_equal(spr_contact_params_set(&q, "friction", "stick_slip", err, sizeof err), SPR_OK);
  assert_int_equal(q.friction, SPR_FRICTION_STICK_SLIP);
  assert_int_equal(spr_contact_params_set(&q, "mu_k", "0.3", err, sizeof err), SPR_OK);
  assert_near(q.mu_k, 0.3, 0);
  assert_int_equal(spr_contact_params_set(&q, "mu", "0.3", err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, "unknown contact parameter 'mu'");
  assert_int_equal(spr_contact_params_set(&q, "friction", "sticky", err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, "sticky");
}

// URDF: a contact element with a preset and overrides, in N/mm
static void test_urdf_contact(void** state) {
  (void)state;
  const char* xml =
      "<robot name=\"r\" xmlns:sprung=\"https://sprung.dev/urdf\"><link name=\"foot\"><inertial>"
      "<mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\"/></inertial></link>"
      "<sprung:contact name=\"toe\" link=\"foot\" xyz=\"0.1 0 -0.05\" preset=\"biobiped\" k=\"9N/mm\" mu_k=\"0.5\"/>"
      "<sprung:ground normal=\"0 0 1\" height=\"0.01\"/></robot>";
  char err[SPR_ERROR_SIZE];
  sprSpec* s = spr_urdf_parse(xml, strlen(xml), "c.urdf", err, sizeof err);
  if (!s) fail_msg("%s", err);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  assert_int_equal(m->ncontact, 1);
  assert_int_equal(spr_contact_id(m, "toe"), 0);
  assert_near(m->con_params[0].k, 9000, 1e-9);
  assert_near(m->con_params[0].mu_k, 0.5, 0);
  assert_near(m->con_params[0].c, 1e4, 0);
  assert_near(m->con_pos[0], 0.1, 0);
  assert_near(m->ground.height, 0.01, 0);
  spr_model_free(m);
}

// A block sliding in -x at 1 m/s, pushed in +x by a constant 6.5 N between mu_k m g and
// mu_s m g: friction and the push stop it at t* = v0 / a, a = (F + mu_k m g) / m, and the
// stick-slip law holds it there (its stiction spring critically damped, so loading it does not
// overshoot mu_s F_n), stretched by F / k_t (closed form: it rests at -v0^2 / (2 a) + F / k_t).
// The slip speed passes the 1 mm/s window in 161 us; a fixed step of 1 ms lands on either side
// of it (-9.1 mm/s, then +3.3 mm/s), so the law's reversal test, not a step end inside the
// window, must make it stick (without it the block slides off in +x at (F - mu_k m g) / m).
// dopri5 locates the window as an event.
static void test_reversal_sticks(void** state) {
  (void)state;
  sprContactParams p = spr_contact_params_default();
  p.k = 1e5;
  p.c = 2 * sqrt(1e5 * 1.0); // critically damped normal
  p.friction = SPR_FRICTION_STICK_SLIP;
  p.mu_k = 0.6;
  p.mu_s = 0.8;
  p.v_trans = 1e-3;
  p.k_t = 1e4;
  p.d_t = 2 * sqrt(1e4 * 1.0);
  const double mass = 1.0, g = 9.81, F = 6.5, v0 = 1.0, a = (F + p.mu_k * mass * g) / mass;
  const double x_rest = -v0 * v0 / (2 * a) + F / p.k_t;
  const sprIntegrator ins[3] = {SPR_INTEGRATOR_EULER, SPR_INTEGRATOR_RK4, SPR_INTEGRATOR_DOPRI5};
  for (int k = 0; k < 3; k++) {
    sprModel* m = block(mass, 1, &p, SPR_ROOT_PLANAR_XZ, -mass * g / p.k, 0, -v0, -g, 1e-3, ins[k], NULL, 0);
    sprData* d = fx_data(m);
    d->xfrc_applied[0] = F;
    while (d->time < 0.6 - 1e-9) assert_int_equal(spr_step(m, d), SPR_OK);
    print_message("%s: rests at x = %.6f m (closed form %.6f m), vx %.2e m/s, mode %d\n", spr_integrator_name(ins[k]),
                  d->q[0], x_rest, d->qd[0], d->con_mode[0]);
    assert_int_equal(d->con_mode[0], SPR_CONTACT_STICK);
    // semi-implicit Euler's own position error over the slide is v0 dt / 2 = 5e-4 m; RK4 sticks up
    // to one step late, O(a dt^2) = 1.2e-5 m
    assert_near(d->q[0], x_rest, ins[k] == SPR_INTEGRATOR_EULER ? 1e-3 : 1e-4);
    assert_near(d->qd[0], 0, 1e-5);
    spr_data_free(d);
    spr_model_free(m);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_static_rest),
      cmocka_unit_test(test_kelvin_voigt_restitution),
      cmocka_unit_test(test_kelvin_voigt_closed_form),
      cmocka_unit_test(test_hunt_crossley_bounce),
      cmocka_unit_test(test_biobiped_normal_law),
      cmocka_unit_test(test_block_slides_then_sticks),
      cmocka_unit_test(test_incline),
      cmocka_unit_test(test_continuous_friction_law),
      cmocka_unit_test(test_sphere_rolls),
      cmocka_unit_test(test_energy_audit),
      cmocka_unit_test(test_presets),
      cmocka_unit_test(test_preset_registry),
      cmocka_unit_test(test_bad_input),
      cmocka_unit_test(test_urdf_contact),
      cmocka_unit_test(test_reversal_sticks),
  };
  return cmocka_run_group_tests_name("contact", tests, NULL, NULL);
}
