/* labels: unit;validation -- sprung tests, test_geom.c: shaped geoms and terrain (ODE finds the
 * contacts, sprung's laws push) against closed forms: static sinkage, rolling and sliding on a
 * slope, stick vs slip at the friction-cone boundary, a box landing edge first, a sphere leaving a
 * step's edge; the fast plane path and the geometry path agree exactly; terrain of every kind;
 * self-collision; bad input; two threads. */
#include <pthread.h>
#include <stdlib.h>
#include <unistd.h>

#include "fixtures.h"
#include "sprung/robots/robots.h"

static const double G = 9.81;

// one free body with an optional link geom; root given; gravity -z
static sprSpec* body_spec(double mass, double I, sprRootType root, const double* pos, double pitch) {
  sprSpec* s = spr_spec_new();
  sprBodyDef b = fx_body("body", mass, 0, 0, 0, I);
  spr_spec_add_body(s, &b);
  sprRootDef r = spr_root_def_default();
  r.type = root;
  if (pos) memcpy(r.pos, pos, sizeof r.pos);
  r.rpy[1] = pitch;
  assert_int_equal(spr_spec_set_root(s, &r), SPR_OK);
  return s;
}

static void set_dt(sprSpec* s, double dt) {
  sprOptions o = spr_spec_options(s);
  o.timestep = dt;
  o.gravity[0] = o.gravity[1] = 0;
  o.gravity[2] = -G;
  assert_int_equal(spr_spec_set_options(s, &o), SPR_OK);
}

static int add_geom(sprSpec* s, sprShape shape, double a, double b, double c, const sprContactParams* p) {
  sprGeomDef g = spr_geom_def_default();
  g.body = 0;
  g.shape = shape;
  g.size[0] = a;
  g.size[1] = b;
  g.size[2] = c;
  g.params = *p;
  int id = spr_spec_add_geom(s, &g);
  if (id == SPR_NONE) fail_msg("%s", spr_spec_error(s));
  return id;
}

static sprContactParams kv(double k, double c) {
  sprContactParams p = spr_contact_params_default();
  p.k = k;
  p.c = c;
  return p;
}

static sprContactParams stick_slip(double mu_k, double mu_s) {
  sprContactParams p;
  p = spr_biobiped_contact();
  p.normal = SPR_NORMAL_KELVIN_VOIGT;
  p.k = 1e5;
  p.c = 1e3;
  p.mu_k = mu_k;
  p.mu_s = mu_s;
  p.d_t = 100;
  return p;
}

static void run(const sprModel* m, sprData* d, int n) {
  for (int i = 0; i < n; i++)
    if (spr_step(m, d) != SPR_OK) fail_msg("step %d: %s", i, d->error);
}

// ---------------------------------------------------------------- the two paths agree

// A sphere on a plane through the fast path (a sphere contact element, no geometry) and through
// ODE (the same element with the plane as a terrain element; and a sphere link geom): the contact
// ODE returns for a sphere on a plane (depth r - distance, point centre - r n, the plane's normal)
// is the fast path's, and both call the same force laws, so the trajectories are bit-identical.
static sprModel* sphere_model(int path, const sprContactParams* p, double z0, double vx0, double wy0) {
  const double pos[3] = {0, 0, z0};
  sprSpec* s = body_spec(1.5, 0.006, SPR_ROOT_PLANAR_XZ_PITCH, pos, 0);
  sprRootDef* r = spr_spec_root(s);
  r->qd0[0] = vx0;
  r->qd0[2] = wy0;
  set_dt(s, 2e-4);
  if (path < 2) {
    sprContactDef c = spr_contact_def_default();
    c.body = 0;
    c.radius = 0.1;
    c.params = *p;
    assert_int_not_equal(spr_spec_add_contact(s, &c), SPR_NONE);
  }
  if (path == 1) {
    sprGeomDef t = spr_geom_def_default();
    t.shape = SPR_SHAPE_PLANE; // the same plane as the ground, as a terrain element
    assert_int_not_equal(spr_spec_add_terrain(s, &t), SPR_NONE);
    spr_spec_set_ground_plane(s, 0);
  }
  if (path == 2) add_geom(s, SPR_SHAPE_SPHERE, 0.1, 0, 0, p);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  assert_int_equal(spr_model_has_geometry(m), path > 0);
  return m;
}

static void identical_paths(const sprContactParams* p, double z0, double vx0, double wy0, int nsteps) {
  sprModel* m[3];
  sprData* d[3];
  for (int k = 0; k < 3; k++) {
    m[k] = sphere_model(k, p, z0, vx0, wy0);
    d[k] = fx_data(m[k]);
  }
  int touched = 0;
  for (int i = 0; i < nsteps; i++) {
    for (int k = 0; k < 3; k++) run(m[k], d[k], 1);
    touched |= spr_geom_contact_count(m[2], d[2]) > 0;
    for (int k = 1; k < 3; k++)
      for (int j = 0; j < 3; j++)
        if (d[k]->q[j] != d[0]->q[j] || d[k]->qd[j] != d[0]->qd[j])
          fail_msg("path %d differs from the fast path at step %d: q[%d] %.17g vs %.17g, qd %.17g vs %.17g", k, i, j,
                   d[k]->q[j], d[0]->q[j], d[k]->qd[j], d[0]->qd[j]);
  }
  assert_true(touched);
  sprEnergy e0, e;
  spr_energy(m[0], d[0], &e0);
  assert_true(e0.dissipated_ground > 0);
  for (int k = 1; k < 3; k++) {
    spr_energy(m[k], d[k], &e);
    assert_true(e.dissipated_ground == e0.dissipated_ground);
    assert_true(e.elastic_ground == e0.elastic_ground);
  }
  for (int k = 0; k < 3; k++) {
    spr_data_free(d[k]);
    spr_model_free(m[k]);
  }
}

static void test_fast_path_identical(void** state) {
  (void)state;
  // dropped from 5 cm with spin and forward speed: impact, bounces, continuous stick-slip
  sprContactParams p = kv(2e4, 50);
  p.friction = SPR_FRICTION_CONTINUOUS;
  identical_paths(&p, 0.15, 0.4, 3.0, 4000);
  // Hunt-Crossley with the stick-slip machine (anchors persisting across steps), in contact throughout
  p = spr_biobiped_contact();
  identical_paths(&p, 0.1 - 1.5 * G / p.k, 0.05, 0.0, 4000);
}

// ---------------------------------------------------------------- resting, rolling, sliding

// Kelvin-Voigt at rest carries the weight: k d = m g (sphere, one contact) and 4 k d = m g (box
// on its four corners); on a slope the normal load is m g cos(a)
static void test_rest_on_plane(void** state) {
  (void)state;
  const double mass = 2.0;
  sprContactParams p = kv(1e4, 300);
  for (int shape = 0; shape < 2; shape++) {
    const double pos[3] = {0, 0, shape ? 0.025 : 0.1};
    sprSpec* s = body_spec(mass, 0.01, SPR_ROOT_FLOATING, pos, 0);
    set_dt(s, 2e-4);
    if (shape)
      add_geom(s, SPR_SHAPE_BOX, 0.2, 0.1, 0.05, &p);
    else
      add_geom(s, SPR_SHAPE_SPHERE, 0.1, 0, 0, &p);
    sprModel* m = fx_compile(s);
    spr_spec_free(s);
    sprData* d = fx_data(m);
    run(m, d, 10000); // 2 s: the 50 ms settling time many times over
    int n = spr_geom_contact_count(m, d);
    assert_int_equal(n, shape ? 4 : 1);
    double fz = 0;
    for (int i = 0; i < n; i++) {
      sprGeomContact c;
      assert_int_equal(spr_geom_contact(m, d, i, &c), SPR_OK);
      assert_near(c.depth, mass * G / (n * p.k), 1e-9);
      assert_near(c.normal[2], 1.0, 1e-15);
      fz += c.force[2];
    }
    assert_near(fz, mass * G, 1e-6);
    double F[3], cop[3];
    spr_ground_reaction(m, d, SPR_NONE, F, cop);
    assert_near(F[2], mass * G, 1e-6);
    spr_data_free(d);
    spr_model_free(m);
  }
}

// a solid sphere (I = 2/5 m r^2) rolls down a 20 deg slope without slipping (mu_s = 0.8 above
// the 2/7 tan a = 0.10 rolling needs) at a = 5/7 g sin a, sunk by m g cos a / k. The continuous
// law: its friction rises with the slip speed, so rolling settles at a slip speed of
// (2/7) tan a v_trans / mu_s = 1.3 mm/s. (The stick-slip law anchors its spring at the geometric
// contact point, which travels with a rolling body, so it brakes rolling: see contact/README.md.)
static void test_sphere_rolls_down_slope(void** state) {
  (void)state;
  const double a = 20 * M_PI / 180, mass = 1.0, r = 0.1, I = 0.4 * mass * r * r;
  sprContactParams p = stick_slip(0.6, 0.8);
  p.friction = SPR_FRICTION_CONTINUOUS;
  const double dn = mass * G * cos(a) / p.k;
  const double pos[3] = {-sin(a) * (r - dn), 0, cos(a) * (r - dn)};
  sprSpec* s = body_spec(mass, I, SPR_ROOT_PLANAR_XZ_PITCH, pos, 0);
  set_dt(s, 1e-4);
  add_geom(s, SPR_SHAPE_SPHERE, r, 0, 0, &p);
  sprGroundDef gr = spr_ground_def_slope(a);
  spr_spec_set_ground(s, &gr);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  const double ux = cos(a), uz = sin(a); // up-slope
  run(m, d, 2000);
  double v1 = d->qd[0] * ux + d->qd[1] * uz, t1 = d->time;
  run(m, d, 3000);
  double v2 = d->qd[0] * ux + d->qd[1] * uz;
  assert_rel(-(v2 - v1) / (d->time - t1), 5.0 / 7.0 * G * sin(a), 2e-3);
  // rolling: the contact point's slip speed |v - w r| stays below v_trans
  assert_near(d->qd[0] * ux + d->qd[1] * uz, d->qd[2] * r, p.v_trans);
  assert_int_equal(spr_geom_contact_count(m, d), 1);
  sprGeomContact c;
  spr_geom_contact(m, d, 0, &c);
  assert_rel(c.depth, dn, 2e-3);
  assert_int_equal(c.mode, SPR_CONTACT_STICK); // slip speed below v_trans
  spr_data_free(d);
  spr_model_free(m);
}

// a box on a 20 deg slope: with mu_s = 0.8 > tan 20 = 0.364 it holds by stiction (drift bounded by
// the springs: m g sin a / (4 k_t)); with mu_s = 0.3, mu_k = 0.2 it slides at g (sin a - mu_k cos a).
// Each corner carries m g cos a / 4: sinkage m g cos a / (4 k).
static void box_on_slope(double mu_k, double mu_s, double* accel, double* drift, int* stuck, double* depth) {
  const double a = 20 * M_PI / 180, mass = 1.0, hz = 0.025;
  sprContactParams p = stick_slip(mu_k, mu_s);
  const double dn = mass * G * cos(a) / (4 * p.k);
  const double pos[3] = {-sin(a) * (hz - dn), 0, cos(a) * (hz - dn)};
  sprSpec* s = body_spec(mass, 0.01, SPR_ROOT_PLANAR_XZ, pos, -a);
  set_dt(s, 1e-5);
  add_geom(s, SPR_SHAPE_BOX, 0.2, 0.1, 2 * hz, &p);
  sprGroundDef gr = spr_ground_def_slope(a);
  spr_spec_set_ground(s, &gr);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  const double ux = cos(a), uz = sin(a);
  double s0 = d->q[0] * ux + d->q[1] * uz;
  run(m, d, 30000);
  double v1 = d->qd[0] * ux + d->qd[1] * uz, t1 = d->time;
  run(m, d, 30000);
  double v2 = d->qd[0] * ux + d->qd[1] * uz;
  *accel = -(v2 - v1) / (d->time - t1);
  *drift = s0 - (d->q[0] * ux + d->q[1] * uz);
  int n = spr_geom_contact_count(m, d);
  assert_int_equal(n, 4);
  *stuck = 1;
  *depth = 0;
  for (int i = 0; i < n; i++) {
    sprGeomContact c;
    spr_geom_contact(m, d, i, &c);
    *stuck &= c.mode == SPR_CONTACT_STICK;
    *depth += c.depth / n;
  }
  sprEnergy e;
  spr_energy(m, d, &e);
  assert_true(fabs(e.residual) < 1e-3 * (fabs(e.gravity) + e.dissipated + 1e-3));
  spr_data_free(d);
  spr_model_free(m);
}

static void test_box_on_slope_stick_vs_slip(void** state) {
  (void)state;
  const double a = 20 * M_PI / 180;
  double acc, drift, depth;
  int stuck;
  box_on_slope(0.6, 0.8, &acc, &drift, &stuck, &depth);
  assert_true(stuck);
  assert_near(acc, 0, 1e-6);
  assert_rel(drift, 1.0 * G * sin(a) / (4 * 1e4), 3e-2);
  assert_rel(depth, 1.0 * G * cos(a) / (4 * 1e5), 1e-3);
  box_on_slope(0.2, 0.3, &acc, &drift, &stuck, &depth);
  assert_false(stuck);
  assert_rel(acc, G * (sin(a) - 0.2 * cos(a)), 2e-3);
  assert_rel(depth, 1.0 * G * cos(a) / (4 * 1e5), 1e-3);
}

// ---------------------------------------------------------------- meshes as the analytic shape

// A triangle mesh that is a plane, made of coplanar triangles, must push like the plane itself:
// each triangle reports its part of the touch (a box face clipped to the triangle: its corners
// inside the triangle plus the points where the triangle's edges cross the face), so without
// merging, points along shared edges and vertices inside the face carry force the analytic plane
// does not have. (A symmetric box sliding down a 30 deg two-triangle ramp yawed 0.8 deg and
// drifted 1 mm sideways in 1 s.)
//
// ramp: {s u + w e_y}, u = (cos a, 0, sin a) up the slope, s in [-6, 6], w in [-0.5, 0.5]; the
// two triangles share the diagonal w = s / 12, which runs under the box all the way down.
static void ramp_terrain(sprSpec* s, int mesh, double a) {
  if (mesh) {
    const double u[3] = {cos(a), 0, sin(a)};
    double v[12];
    const double sw[4][2] = {{-6, -0.5}, {6, -0.5}, {6, 0.5}, {-6, 0.5}};
    for (int i = 0; i < 4; i++) {
      v[3 * i] = sw[i][0] * u[0];
      v[3 * i + 1] = sw[i][1];
      v[3 * i + 2] = sw[i][0] * u[2];
    }
    const int tri[] = {0, 1, 2, 0, 2, 3};
    sprGeomDef t = spr_geom_def_default();
    t.shape = SPR_SHAPE_MESH;
    t.nvert = 4;
    t.ntri = 2;
    t.vert = v;
    t.tri = tri;
    assert_int_not_equal(spr_spec_add_terrain(s, &t), SPR_NONE);
    spr_spec_set_ground_plane(s, 0);
  } else {
    sprGroundDef gr = spr_ground_def_slope(a);
    spr_spec_set_ground(s, &gr); // the box geom makes it a geometry model: ODE's plane
  }
}

static void ramp_box(int mesh, double* yaw, double* drift, double* accel, int* ncontact) {
  const double a = 30 * M_PI / 180, mass = 1.0, hz = 0.05;
  sprContactParams p = stick_slip(0.3, 0.3);
  p.friction = SPR_FRICTION_COULOMB;
  const double dn = mass * G * cos(a) / (4 * p.k);
  const double pos[3] = {-sin(a) * (hz - dn), 0, cos(a) * (hz - dn)};
  // the box: 0.2 x 0.2 x 0.1, uniform, inertia of the box about its axes
  sprSpec* s = spr_spec_new();
  sprBodyDef b = fx_body("box", mass, 0, 0, 0, 0);
  b.inertia[0] = mass * (0.04 + 0.01) / 12; // ixx = m (ly^2 + lz^2) / 12
  b.inertia[1] = mass * (0.04 + 0.01) / 12;
  b.inertia[2] = mass * (0.04 + 0.04) / 12;
  spr_spec_add_body(s, &b);
  sprRootDef r = spr_root_def_default();
  r.type = SPR_ROOT_FLOATING;
  memcpy(r.pos, pos, sizeof r.pos);
  r.rpy[1] = -a;
  assert_int_equal(spr_spec_set_root(s, &r), SPR_OK);
  set_dt(s, 1e-4);
  sprOptions o = spr_spec_options(s);
  o.integrator = SPR_INTEGRATOR_RK4;
  assert_int_equal(spr_spec_set_options(s, &o), SPR_OK);
  add_geom(s, SPR_SHAPE_BOX, 0.2, 0.2, 2 * hz, &p);
  const double u[3] = {cos(a), 0, sin(a)};
  ramp_terrain(s, mesh, a);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  run(m, d, 5000);
  double v1 = d->qd[0] * u[0] + d->qd[2] * u[2], t1 = d->time;
  run(m, d, 5000);
  double v2 = d->qd[0] * u[0] + d->qd[2] * u[2];
  *accel = -(v2 - v1) / (d->time - t1);
  *drift = d->body_xpos[1];
  // yaw: the box's x axis (its first column) against the slope's down direction, in the slope
  const double* R = d->body_xrot;
  *yaw = atan2(R[3], R[0] * u[0] + R[6] * u[2]);
  *ncontact = spr_geom_contact_count(m, d);
  spr_data_free(d);
  spr_model_free(m);
}

static void test_mesh_ramp_as_slope(void** state) {
  (void)state;
  const double a = 30 * M_PI / 180, want = G * (sin(a) - 0.3 * cos(a));
  double yaw[2], drift[2], acc[2];
  int n[2];
  for (int mesh = 0; mesh < 2; mesh++) {
    ramp_box(mesh, &yaw[mesh], &drift[mesh], &acc[mesh], &n[mesh]);
    print_message(
        "%s: yaw %.3g rad, lateral drift %.3g m, acceleration %.12g (g (sin - mu cos) %.12g, error %.3g), %d "
        "contacts\n",
        mesh ? "two-triangle ramp" : "analytic slope", yaw[mesh], drift[mesh], acc[mesh], want, acc[mesh] - want,
        n[mesh]);
  }
  for (int mesh = 0; mesh < 2; mesh++) {
    assert_true(fabs(yaw[mesh]) < 1e-6);
    assert_true(fabs(drift[mesh]) < 1e-6);
    assert_rel(acc[mesh], want, 1e-6);
    assert_int_equal(n[mesh], 4);
  }
}

// stick-slip anchors on the merged contacts: the box on a 20 deg two-triangle ramp, held by
// stiction (mu_s 0.8 > tan 20), straddling the shared diagonal, keeps its four anchors from step
// to step (matched by match_distance) and creeps as on the analytic slope: m g sin a / (4 k_t)
static void test_mesh_ramp_stiction(void** state) {
  (void)state;
  const double a = 20 * M_PI / 180, hz = 0.025;
  double x[2], z[2];
  for (int mesh = 0; mesh < 2; mesh++) {
    sprContactParams p = stick_slip(0.6, 0.8);
    const double dn = G * cos(a) / (4 * p.k);
    const double pos[3] = {-sin(a) * (hz - dn), 0, cos(a) * (hz - dn)};
    sprSpec* s = body_spec(1.0, 0.01, SPR_ROOT_PLANAR_XZ, pos, -a);
    set_dt(s, 1e-5);
    add_geom(s, SPR_SHAPE_BOX, 0.2, 0.1, 2 * hz, &p);
    ramp_terrain(s, mesh, a);
    sprModel* m = fx_compile(s);
    spr_spec_free(s);
    sprData* d = fx_data(m);
    run(m, d, 30000);
    assert_int_equal(spr_geom_contact_count(m, d), 4);
    for (int i = 0; i < 4; i++) {
      sprGeomContact c;
      spr_geom_contact(m, d, i, &c);
      assert_int_equal(c.mode, SPR_CONTACT_STICK);
    }
    x[mesh] = d->q[0];
    z[mesh] = d->q[1];
    spr_data_free(d);
    spr_model_free(m);
  }
  const double creep = -(x[0] * cos(a) + z[0] * sin(a)); // down the slope from s = 0
  assert_rel(creep, G * sin(a) / (4 * 1e4), 3e-2);
  assert_near(x[1], x[0], 1e-9);
  assert_near(z[1], z[0], 1e-9);
}

// a box (0.2 x 0.2 x 0.05, turned 0.3 rad about z and off the grid's lines) and a sphere (on a
// vertex six triangles share) resting on a plane made of 800 triangles (a 1 m square in 20 x 20
// cells, diagonals alternating) push as on the analytic plane: the same contacts, the same normal
// force (to 1e-9) and the same rest height
static void rest_on_grid(int mesh, int shape, double* fz, double* z, int* n) {
  const double mass = 1.5;
  sprContactParams p = kv(1e5, 400);
  p.friction = SPR_FRICTION_COULOMB;
  const double pos[3] = {shape ? 0.1 : 0.013, shape ? 0.05 : 0.007, shape ? 0.05 : 0.025};
  sprSpec* s = body_spec(mass, 0.01, SPR_ROOT_FLOATING, pos, 0);
  spr_spec_root(s)->rpy[2] = shape ? 0 : 0.3;
  set_dt(s, 1e-4);
  if (shape)
    add_geom(s, SPR_SHAPE_SPHERE, 0.05, 0, 0, &p);
  else
    add_geom(s, SPR_SHAPE_BOX, 0.2, 0.2, 0.05, &p);
  enum { N = 21 };
  double v[3 * N * N];
  int tri[6 * (N - 1) * (N - 1)], k = 0;
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) {
      v[3 * (i * N + j)] = -0.5 + 0.05 * j;
      v[3 * (i * N + j) + 1] = -0.5 + 0.05 * i;
      v[3 * (i * N + j) + 2] = 0;
    }
  for (int i = 0; i < N - 1; i++)
    for (int j = 0; j < N - 1; j++) {
      const int a = i * N + j, b = a + 1, c = a + N, e = c + 1;
      const int t6[2][6] = {{a, b, e, a, e, c}, {a, b, c, b, e, c}};
      for (int u = 0; u < 6; u++) tri[k++] = t6[(i + j) % 2][u];
    }
  if (mesh) {
    sprGeomDef t = spr_geom_def_default();
    t.shape = SPR_SHAPE_MESH;
    t.nvert = N * N;
    t.ntri = 2 * (N - 1) * (N - 1);
    t.vert = v;
    t.tri = tri;
    assert_int_not_equal(spr_spec_add_terrain(s, &t), SPR_NONE);
    spr_spec_set_ground_plane(s, 0);
  }
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  run(m, d, 10000);
  *n = spr_geom_contact_count(m, d);
  *fz = 0;
  for (int i = 0; i < *n; i++) {
    sprGeomContact c;
    spr_geom_contact(m, d, i, &c);
    *fz += c.fn;
  }
  *z = d->body_xpos[2];
  spr_data_free(d);
  spr_model_free(m);
}

static void test_mesh_plane_as_plane(void** state) {
  (void)state;
  for (int shape = 0; shape < 2; shape++) {
    double fz[2], z[2];
    int n[2];
    for (int mesh = 0; mesh < 2; mesh++) rest_on_grid(mesh, shape, &fz[mesh], &z[mesh], &n[mesh]);
    print_message(
        "%s: plane %d contacts, F_n %.12g N, z %.12g m; 800-triangle mesh %d contacts, F_n %.12g N, "
        "z %.12g m\n",
        shape ? "sphere" : "box", n[0], fz[0], z[0], n[1], fz[1], z[1]);
    assert_int_equal(n[1], n[0]);
    assert_int_equal(n[0], shape ? 1 : 4);
    assert_rel(fz[1], fz[0], 1e-9);
    assert_rel(fz[0], 1.5 * G, 1e-6);
    assert_near(z[1], z[0], 1e-12);
  }
}

// ---------------------------------------------------------------- impacts and edges

// a box pitched 25 deg about y falls from rest: its lowest edge (two corners, y = +-0.05) is
// h = 0.05 above the plane, so it touches at t = sqrt(2 h / g) on exactly two points; it then
// tips onto its face and rests on four, each at m g / (4 k)
static void test_box_edge_first(void** state) {
  (void)state;
  const double pitch = 25 * M_PI / 180, lx = 0.2, lz = 0.05, h = 0.05, mass = 1.0;
  sprContactParams p = kv(1e5, 200);
  p.friction = SPR_FRICTION_COULOMB;
  p.mu_k = 0.8;
  // the corners' height below the centre: (lx/2) sin + (lz/2) cos
  const double below = 0.5 * lx * sin(pitch) + 0.5 * lz * cos(pitch);
  const double pos[3] = {0, 0, h + below};
  sprSpec* s = body_spec(mass, 0.004, SPR_ROOT_PLANAR_XZ_PITCH, pos, 0);
  spr_spec_root(s)->q0[2] = pitch;
  set_dt(s, 1e-5);
  sprOptions o = spr_spec_options(s);
  o.integrator = SPR_INTEGRATOR_RK4; // the ledger check below needs an accurate integrator
  spr_spec_set_options(s, &o);
  add_geom(s, SPR_SHAPE_BOX, lx, 0.1, lz, &p);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  double t_touch = -1;
  int first_n = 0, max_n = 0;
  while (d->time < 1.0) {
    run(m, d, 1);
    int n = spr_geom_contact_count(m, d);
    if (n && t_touch < 0) {
      t_touch = d->time;
      first_n = n;
      for (int i = 0; i < n; i++) {
        sprGeomContact c;
        spr_geom_contact(m, d, i, &c);
        assert_near(fabs(c.pos[1]), 0.05, 1e-9); // the two ends of the lowest edge
        assert_near(c.pos[0], 0.5 * lx * cos(pitch) - 0.5 * lz * sin(pitch), 1e-3);
      }
    }
    if (n > max_n) max_n = n;
  }
  assert_near(t_touch, sqrt(2 * h / G), 2e-5);
  assert_int_equal(first_n, 2);
  assert_int_equal(max_n, 4);
  assert_int_equal(spr_geom_contact_count(m, d), 4);
  assert_near(d->q[2], 0, 1e-6);
  for (int i = 0; i < 4; i++) {
    sprGeomContact c;
    spr_geom_contact(m, d, i, &c);
    assert_near(c.depth, mass * G / (4 * p.k), 1e-8);
  }
  // the ledger: everything that was lost went into the ground
  sprEnergy e;
  spr_energy(m, d, &e);
  assert_true(e.dissipated_ground > 0.9 * mass * G * h);
  if (!(fabs(e.residual) < 2e-3 * mass * G * (h + below)))
    fail_msg("residual %g J, dissipated %g J", e.residual, e.dissipated_ground);
  spr_data_free(d);
  spr_model_free(m);
}

// A frictionless sphere (radius R) crossing a step's edge at v0 pivots about the edge like a
// bead on a circle of radius R and leaves it when g cos(th) = v^2 / R with
// v^2 = v0^2 + 2 g R (1 - cos th): cos th = 2/3 + v0^2 / (3 g R). From then on its horizontal
// speed is v cos th = sqrt(g R c) c until it lands on the floor. (With friction the sphere would
// roll, but rolling needs a friction force that the vanishing normal force cannot supply before
// departure: the frictionless case is the one with a closed form.)
static void test_sphere_leaves_step(void** state) {
  (void)state;
  const double R = 0.05, v0 = 0.3, top = 0.1, mass = 1.0;
  sprContactParams p = kv(1e6, 100);
  const double pos[3] = {-0.15, 0, top + R - mass * G / p.k};
  sprSpec* s = body_spec(mass, 0.001, SPR_ROOT_PLANAR_XZ, pos, 0);
  spr_spec_root(s)->qd0[0] = v0;
  set_dt(s, 1e-5);
  add_geom(s, SPR_SHAPE_SPHERE, R, 0, 0, &p);
  sprGeomDef step = spr_geom_def_default();
  step.shape = SPR_SHAPE_BOX;
  step.size[0] = 0.4;
  step.size[1] = 0.4;
  step.size[2] = top;
  step.pos[0] = -0.2; // the edge at x = 0
  step.pos[2] = 0.5 * top;
  assert_int_not_equal(spr_spec_add_terrain(s, &step), SPR_NONE);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  const double c = 2.0 / 3.0 + v0 * v0 / (3 * G * R);
  const double vx_after = sqrt(G * R * c) * c;
  double vx_flight = -1, x_leave = 0;
  int landed = 0;
  while (d->time < 1.0 && !landed) {
    run(m, d, 1);
    int n = spr_geom_contact_count(m, d);
    if (getenv("GEOM_DEBUG") && (int)(d->time * 1e5) % 500 == 0) {
      sprGeomContact gc;
      if (n) spr_geom_contact(m, d, 0, &gc);
      printf("t %.4f x %.4f z %.4f vx %.4f n %d other %d depth %g\n", d->time, d->body_xpos[0], d->body_xpos[2],
             d->qd[0], n, n ? gc.other : -9, n ? gc.depth : 0);
    }
    if (n == 0 && d->body_xpos[0] > 0 && vx_flight < 0) {
      vx_flight = d->qd[0];
      x_leave = d->body_xpos[0];
    }
    if (n && vx_flight > 0) {
      sprGeomContact gc;
      spr_geom_contact(m, d, 0, &gc);
      landed = gc.other == 0; // the floor plane
    }
  }
  assert_true(landed);
  assert_rel(vx_flight, vx_after, 5e-3);
  assert_rel(x_leave, R * sqrt(1 - c * c), 2e-2); // the centre is R sin th past the edge
  spr_data_free(d);
  spr_model_free(m);
}

// ---------------------------------------------------------------- terrain kinds

// a box resting on a flat height field 4 cm up, on a flat triangle mesh 6 cm up, and point
// contact elements on a 3 cm box step: each carries m g at sinkage m g / (n k)
static void test_terrain_kinds(void** state) {
  (void)state;
  const double mass = 1.0;
  sprContactParams p = kv(1e5, 300);
  for (int kind = 0; kind < 3; kind++) {
    double top = kind == 0 ? 0.04 : kind == 1 ? 0.06 : 0.03;
    const double pos[3] = {0, 0, top + 0.025};
    sprSpec* s = body_spec(mass, 0.01, SPR_ROOT_FLOATING, pos, 0);
    set_dt(s, 1e-4);
    sprGeomDef t = spr_geom_def_default();
    double hf[5 * 4];
    const double v[] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
    const int tri[] = {0, 1, 2, 0, 2, 3};
    if (kind == 0) {
      for (int i = 0; i < 20; i++) hf[i] = top;
      t.shape = SPR_SHAPE_HEIGHTFIELD;
      t.hf_nx = 5;
      t.hf_ny = 4;
      t.hf_dx = 0.25;
      t.hf_dy = 0.25;
      t.hf_height = hf;
      add_geom(s, SPR_SHAPE_BOX, 0.2, 0.1, 0.05, &p);
    } else if (kind == 1) {
      t.shape = SPR_SHAPE_MESH;
      t.nvert = 4;
      t.ntri = 2;
      t.vert = v;
      t.tri = tri;
      t.pos[2] = top;
      add_geom(s, SPR_SHAPE_BOX, 0.2, 0.1, 0.05, &p);
    } else {
      t.shape = SPR_SHAPE_BOX;
      t.size[0] = t.size[1] = 1.0;
      t.size[2] = top;
      t.pos[2] = 0.5 * top;
      static const double corner[4][2] = {{-0.1, -0.05}, {0.1, -0.05}, {0.1, 0.05}, {-0.1, 0.05}};
      for (int i = 0; i < 4; i++) {
        sprContactDef c = spr_contact_def_default();
        c.body = 0;
        c.pos[0] = corner[i][0];
        c.pos[1] = corner[i][1];
        c.pos[2] = -0.025;
        c.params = p;
        assert_int_not_equal(spr_spec_add_contact(s, &c), SPR_NONE);
      }
    }
    assert_int_not_equal(spr_spec_add_terrain(s, &t), SPR_NONE);
    sprModel* m = fx_compile(s);
    spr_spec_free(s);
    sprData* d = fx_data(m);
    run(m, d, 10000);
    // a box face rests on its four corners on a height field, on a box and on a flat mesh (ODE
    // also returns the points where a triangle's edge crosses the face, which merging the
    // coplanar triangles' contacts removes: contact/collision.c)
    int n = spr_geom_contact_count(m, d);
    assert_int_equal(n, 4);
    double fz = 0;
    for (int i = 0; i < n; i++) {
      sprGeomContact c;
      spr_geom_contact(m, d, i, &c);
      assert_int_equal(c.other, 1); // the terrain element, not the floor
      assert_rel(c.depth, mass * G / (n * p.k), 1e-6);
      fz += c.force[2];
    }
    assert_rel(fz, mass * G, 1e-6);
    assert_near(d->body_xpos[2], top + 0.025 - mass * G / (n * p.k), 1e-8);
    if (kind == 1) {
      // a sphere resting on the mesh's corner vertex (1, 1) shared by both triangles, and on
      // a point of their shared diagonal: each triangle reports the touch, it is one contact
      for (int where = 0; where < 2; where++) {
        spr_data_free(d);
        spr_model_free(m);
        const double sp[3] = {where ? 0.3 : 1.0, where ? 0.3 : 1.0, top + 0.05};
        s = body_spec(mass, 0.001, SPR_ROOT_PLANAR_XZ, sp, 0);
        set_dt(s, 1e-4);
        add_geom(s, SPR_SHAPE_SPHERE, 0.05, 0, 0, &p);
        assert_int_not_equal(spr_spec_add_terrain(s, &t), SPR_NONE);
        m = fx_compile(s);
        spr_spec_free(s);
        d = fx_data(m);
        run(m, d, 5000);
        assert_int_equal(spr_geom_contact_count(m, d), 1);
        assert_near(d->body_xpos[2], top + 0.05 - mass * G / p.k, 1e-8);
      }
    }
    if (kind == 2)
      for (int e = 0; e < 4; e++) assert_rel(d->con_fn[e], mass * G / 4, 1e-6);
    spr_data_free(d);
    spr_model_free(m);
  }
}

// a sphere on a height-field ramp z = x tan(a) (a = 20 deg) sinks by m g cos a / k along the
// ramp's normal, and rolls down it at 5/7 g sin a like on the plane slope
static void test_heightfield_ramp(void** state) {
  (void)state;
  const double a = 20 * M_PI / 180, r = 0.1, mass = 1.0;
  sprContactParams p = stick_slip(0.6, 0.8);
  p.friction = SPR_FRICTION_CONTINUOUS;
  enum { NX = 41, NY = 5 };
  double h[NX * NY];
  const double dx = 0.05;
  for (int i = 0; i < NY; i++)
    for (int j = 0; j < NX; j++) h[i * NX + j] = (j - (NX - 1) / 2) * dx * tan(a);
  const double dn = mass * G * cos(a) / p.k;
  const double pos[3] = {-sin(a) * (r - dn) + 0.3, 0, cos(a) * (r - dn) + 0.3 * tan(a)};
  sprSpec* s = body_spec(mass, 0.4 * mass * r * r, SPR_ROOT_PLANAR_XZ_PITCH, pos, 0);
  set_dt(s, 1e-4);
  add_geom(s, SPR_SHAPE_SPHERE, r, 0, 0, &p);
  sprGeomDef t = spr_geom_def_default();
  t.shape = SPR_SHAPE_HEIGHTFIELD;
  t.hf_nx = NX;
  t.hf_ny = NY;
  t.hf_dx = dx;
  t.hf_dy = 0.1;
  t.hf_height = h;
  assert_int_not_equal(spr_spec_add_terrain(s, &t), SPR_NONE);
  spr_spec_set_ground_plane(s, 0);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  const double ux = cos(a), uz = sin(a);
  run(m, d, 1000);
  double v1 = d->qd[0] * ux + d->qd[1] * uz, t1 = d->time;
  run(m, d, 2000);
  double v2 = d->qd[0] * ux + d->qd[1] * uz;
  assert_rel(-(v2 - v1) / (d->time - t1), 5.0 / 7.0 * G * sin(a), 3e-3);
  assert_true(spr_geom_contact_count(m, d) >= 1);
  sprGeomContact c;
  spr_geom_contact(m, d, 0, &c);
  assert_near(c.normal[0], -sin(a), 1e-9);
  assert_near(c.normal[2], cos(a), 1e-9);
  assert_rel(c.depth, dn, 3e-3);
  spr_data_free(d);
  spr_model_free(m);
}

// ---------------------------------------------------------------- self-collision

// a sphere on a vertical slider above a box fixed on the base link: off by default it falls
// through the box to the floor; with the pair enabled it rests on the box at m g / k
static void test_self_collision(void** state) {
  (void)state;
  sprContactParams p = kv(1e4, 100);
  for (int on = 0; on < 2; on++) {
    sprSpec* s = spr_spec_new();
    sprBodyDef b0 = fx_body("base", 10, 0, 0, 0, 0.1), b1 = fx_body("ball", 0.5, 0, 0, 0, 1e-3);
    spr_spec_add_body(s, &b0);
    spr_spec_add_body(s, &b1);
    sprRootDef r = spr_root_def_default();
    r.type = SPR_ROOT_FIXED;
    r.pos[2] = 0.5;
    spr_spec_set_root(s, &r);
    fx_joint(s, "slide", SPR_JOINT_PRISMATIC, 0, 1, 0, 0, 0.2, 0, 0, 1);
    spr_spec_joint(s, 0)->limited = 0;
    set_dt(s, 1e-4);
    sprGeomDef g = spr_geom_def_default();
    g.body = 0;
    g.shape = SPR_SHAPE_BOX;
    g.size[0] = g.size[1] = g.size[2] = 0.1; // top at z = 0.55
    g.params = p;
    assert_int_not_equal(spr_spec_add_geom(s, &g), SPR_NONE);
    g.body = 1;
    g.shape = SPR_SHAPE_SPHERE;
    g.size[0] = 0.05;
    assert_int_not_equal(spr_spec_add_geom(s, &g), SPR_NONE);
    if (on) assert_int_equal(spr_spec_self_collision(s, 0, 1), SPR_OK);
    sprModel* m = fx_compile(s);
    spr_spec_free(s);
    sprData* d = fx_data(m);
    run(m, d, 20000);
    double z = 0.7 + d->q[0]; // ball centre
    if (on) {
      assert_near(z, 0.55 + 0.05 - 0.5 * G / p.k, 1e-7);
      assert_int_equal(spr_geom_contact_count(m, d), 1);
      sprGeomContact c;
      spr_geom_contact(m, d, 0, &c);
      assert_true(c.self);
      assert_true((c.body == 0 && c.body2 == 1) || (c.body == 1 && c.body2 == 0));
    } else {
      assert_near(z, 0.05 - 0.5 * G / p.k, 1e-7); // on the floor
    }
    spr_data_free(d);
    spr_model_free(m);
  }
}

// ---------------------------------------------------------------- files and bad input

static const char* tmpfile_with(const char* name, const char* text) {
  static char path[4][256];
  static int k = 0;
  char* p = path[k++ % 4];
  snprintf(p, 256, "%s/%s", SPRUNG_BINARY_DIR, name);
  FILE* f = fopen(p, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
  return p;
}

static void test_terrain_file_and_bad_input(void** state) {
  (void)state;
  sprSpec* s = body_spec(1, 0.01, SPR_ROOT_FLOATING, NULL, 0);
  tmpfile_with("geom_test_bump.csv", "# heights\n0,0,0\n0,0.02,0\n0,0,0\n");
  const char* tf =
      tmpfile_with("geom_test.terrain",
                   "# a step and a bump\nbox size=0.4,0.4,3cm xyz=0.3,0,0.015\n"
                   "heightfield file=geom_test_bump.csv dx=0.1 dy=0.1 xyz=1,0,0\nslope slope=5deg height=-1\n");
  if (spr_spec_load_terrain(s, tf) != SPR_OK) fail_msg("%s", spr_spec_error(s));
  assert_int_equal(spr_spec_terrain_count(s), 3);
  // the files read: the terrain file, then the height field's CSV it names; each once, even when
  // a second element names the same CSV
  sprGeomDef again = spr_geom_def_default();
  again.shape = SPR_SHAPE_HEIGHTFIELD;
  again.file = spr_spec_file(s, 1);
  again.hf_dx = again.hf_dy = 0.1;
  assert_int_equal(spr_spec_file_count(s), 2);
  assert_string_equal(spr_spec_file(s, 0), tf);
  assert_contains(spr_spec_file(s, 1), "geom_test_bump.csv");
  assert_int_not_equal(spr_spec_add_terrain(s, &again), SPR_NONE);
  assert_int_equal(spr_spec_file_count(s), 2);
  assert_null(spr_spec_file(s, 2));
  assert_null(spr_spec_file(s, -1));
  assert_int_equal(spr_spec_add_file(s, ""), SPR_ERR_INVALID);
  // a height field with a NaN, an empty cell, a ragged row
  const char* bad[3] = {"0,0\n0,nan\n", "0,0\n0,\n", "0,0,0\n0,0\n"};
  const char* why[3] = {"column 2: height is nan", "column 2: empty cell", "row has 2 cells"};
  for (int i = 0; i < 3; i++) {
    const char* csv = tmpfile_with("geom_test_bad.csv", bad[i]);
    sprGeomDef t = spr_geom_def_default();
    t.shape = SPR_SHAPE_HEIGHTFIELD;
    t.file = csv;
    t.hf_dx = t.hf_dy = 0.1;
    assert_int_equal(spr_spec_add_terrain(s, &t), SPR_NONE);
    assert_contains(spr_spec_error(s), "geom_test_bad.csv:2");
    assert_contains(spr_spec_error(s), why[i]);
  }
  // a non-positive size names the geom
  sprGeomDef g = spr_geom_def_default();
  g.body = 0;
  g.shape = SPR_SHAPE_BOX;
  g.size[0] = 0.1;
  g.size[1] = 0;
  g.size[2] = 0.1;
  g.name = "foot_box";
  assert_int_equal(spr_spec_add_geom(s, &g), SPR_NONE);
  assert_contains(spr_spec_error(s), "geom 'foot_box': box sizes must be positive");
  g.shape = SPR_SHAPE_SPHERE;
  g.size[0] = -1;
  assert_int_equal(spr_spec_add_geom(s, &g), SPR_NONE);
  assert_contains(spr_spec_error(s), "sphere radius must be positive");
  // a non-manifold mesh: three triangles on one edge; and one wound against its neighbour
  const double v[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1};
  const int fan[] = {0, 1, 2, 1, 0, 3, 0, 1, 4};
  const int flip[] = {0, 1, 2, 0, 1, 3};
  sprGeomDef t = spr_geom_def_default();
  t.shape = SPR_SHAPE_MESH;
  t.name = "rubble";
  t.nvert = 5;
  t.vert = v;
  t.ntri = 3;
  t.tri = fan;
  assert_int_equal(spr_spec_add_terrain(s, &t), SPR_NONE);
  assert_contains(spr_spec_error(s), "terrain 'rubble' is not manifold: edge 0-1 is shared by 3 triangles");
  t.ntri = 2;
  t.tri = flip;
  assert_int_equal(spr_spec_add_terrain(s, &t), SPR_NONE);
  assert_contains(spr_spec_error(s), "run the same way along edge 0-1");
  // terrain file errors name the file and line
  const char* tb = tmpfile_with("geom_test_bad.terrain", "box size=1,1,1\nbox colour=red\n");
  assert_int_not_equal(spr_spec_load_terrain(s, tb), SPR_OK);
  assert_contains(spr_spec_error(s), "geom_test_bad.terrain:2: unknown terrain key 'colour'");
  assert_int_not_equal(spr_spec_load_terrain(s, "/nonexistent/x.terrain"), SPR_OK);
  assert_contains(spr_spec_error(s), "cannot open terrain file '/nonexistent/x.terrain'");
  spr_spec_free(s);
}

// a link mesh with more vertices than the buffer is refused at compile time; a run that finds
// more contacts than the buffer holds stops and says by how much
static void test_contact_buffer(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  sprContactParams p = kv(1e4, 100);
  // an octahedron foot: 6 vertices, buffer of 4
  const double v[] = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1};
  const int tri[] = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
  sprSpec* s = body_spec(1, 0.01, SPR_ROOT_FLOATING, NULL, 0);
  sprGeomDef g = spr_geom_def_default();
  g.body = 0;
  g.shape = SPR_SHAPE_MESH;
  g.nvert = 6;
  g.ntri = 8;
  g.vert = v;
  g.tri = tri;
  g.scale[0] = g.scale[1] = g.scale[2] = 0.05;
  g.params = p;
  g.name = "foot_mesh";
  assert_int_not_equal(spr_spec_add_geom(s, &g), SPR_NONE);
  sprGeomOptions o = spr_spec_geom_options(s);
  o.capacity = 4;
  assert_int_equal(spr_spec_set_geom_options(s, &o), SPR_OK);
  assert_null(spr_compile(s, err, sizeof err));
  assert_contains(err, "geom 'foot_mesh': its collision mesh has 6 vertices");
  assert_contains(err, "capacity 4, short by 2");
  spr_spec_free(s);
  // a box on a plane makes four contacts; a buffer of two overflows by two
  const double pos[3] = {0, 0, 0.02};
  s = body_spec(1, 0.01, SPR_ROOT_FLOATING, pos, 0);
  set_dt(s, 1e-4);
  add_geom(s, SPR_SHAPE_BOX, 0.2, 0.1, 0.05, &p);
  o.capacity = 2;
  spr_spec_set_geom_options(s, &o);
  sprModel* m = spr_compile(s, err, sizeof err);
  spr_spec_free(s);
  assert_non_null(m);
  assert_null(spr_data_new(m, err, sizeof err)); // the initial evaluation already overflows
  assert_contains(err, "contact buffer overflow");
  assert_contains(err, "2 contacts found, at least 2 more did not fit (capacity 2)");
  spr_model_free(m);
}

// URDF: a link's <collision> box becomes a geom on request, a step from <sprung:ground type=box>;
// the box rests on the step at m g / (4 k) per corner; a bad <collision> size names the link
static void test_urdf_geometry(void** state) {
  (void)state;
  const char* urdf =
      "<robot name='b' xmlns:sprung='https://sprung.dev/urdf'>\n"
      " <link name='block'><inertial><mass value='2'/><inertia ixx='0.01' iyy='0.01' izz='0.01'/></inertial>\n"
      "  <collision><origin xyz='0 0 -0.01'/><geometry><box size='0.2 0.1 0.05'/></geometry></collision></link>\n"
      " <sprung:root type='floating' xyz='0.5 0 0.075'/>\n"
      " <sprung:options dt='1e-4'/>\n"
      " <sprung:contact link='block' geometry='collision' k='1e5' c='300'/>\n"
      " <sprung:ground type='box' name='step' size='1 1 3cm' xyz='0.5 0 0.015'/>\n"
      " <sprung:collision capacity='32'/>\n"
      "</robot>\n";
  char err[SPR_ERROR_SIZE];
  sprSpec* s = spr_urdf_parse(urdf, strlen(urdf), "block.urdf", err, sizeof err);
  if (!s) fail_msg("%s", err);
  assert_int_equal(spr_spec_geom_count(s), 1);
  assert_int_equal(spr_spec_terrain_count(s), 1);
  assert_int_equal(spr_spec_geom_options(s).capacity, 32);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  run(m, d, 10000);
  assert_int_equal(spr_geom_contact_count(m, d), 4);
  // the box bottom (origin -0.01 - 0.025 below the link) on the step top at 0.03
  assert_near(d->body_xpos[2], 0.03 + 0.035 - 2 * G / (4 * 1e5), 1e-8);
  spr_data_free(d);
  spr_model_free(m);
  const char* bad =
      "<robot name='b' xmlns:sprung='https://sprung.dev/urdf'>\n"
      " <link name='foot'><inertial><mass value='1'/><inertia ixx='0.01' iyy='0.01' izz='0.01'/></inertial>\n"
      "  <collision><geometry><cylinder radius='0.05' length='-1'/></geometry></collision></link>\n"
      " <sprung:contact link='foot' geometry='collision'/>\n"
      "</robot>\n";
  assert_null(spr_urdf_parse(bad, strlen(bad), "foot.urdf", err, sizeof err));
  assert_contains(err, "foot.urdf:4");
  assert_contains(err, "geom 'foot:collision0': cylinder radius and length must be positive");
}

// meshes from files through the mesh loader: a link mesh (a box read from OBJ) resting on the
// plane on its four bottom vertices at m g / (4 k) each; a terrain sheet (examples/terrain/ridge.obj)
// carrying a box; an unreadable and a non-manifold mesh file named in the error
static void test_mesh_files(void** state) {
  (void)state;
  const double mass = 2.0;
  sprContactParams p = kv(1e5, 500);
  const double pos[3] = {0, 0, 0.1};
  sprSpec* s = body_spec(mass, 0.02, SPR_ROOT_FLOATING, pos, 0);
  set_dt(s, 1e-4);
  sprGeomDef g = spr_geom_def_default();
  g.body = 0;
  g.shape = SPR_SHAPE_MESH;
  g.file = SPRUNG_SOURCE_DIR "/tests/data/meshes/box.obj"; // 0.2 x 0.1 x 0.4 m, bottom at z = -0.1
  g.pos[0] = -0.05; // its centre under the body's COM: the four corners share the load equally
  g.pos[1] = 0.02;
  g.params = p;
  assert_int_not_equal(spr_spec_add_geom(s, &g), SPR_NONE);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  run(m, d, 10000);
  assert_int_equal(spr_geom_contact_count(m, d), 4);
  for (int i = 0; i < 4; i++) {
    sprGeomContact c;
    spr_geom_contact(m, d, i, &c);
    assert_rel(c.depth, mass * G / (4 * p.k), 1e-6);
  }
  spr_data_free(d);
  spr_model_free(m);
  // the ridge sheet, 1 cm above the floor: a box on its flat part at x = 0, clear of the ridge
  const double pb[3] = {0, 0, 0.01 + 0.025};
  s = body_spec(1.0, 0.01, SPR_ROOT_FLOATING, pb, 0);
  set_dt(s, 1e-4);
  add_geom(s, SPR_SHAPE_BOX, 0.2, 0.1, 0.05, &p);
  if (spr_spec_load_terrain(s, SPRUNG_SOURCE_DIR "/examples/terrain/ridge.terrain") != SPR_OK)
    fail_msg("%s", spr_spec_error(s));
  m = fx_compile(s);
  spr_spec_free(s);
  d = fx_data(m);
  run(m, d, 10000);
  int n = spr_geom_contact_count(m, d);
  assert_true(n >= 4);
  double fz = 0;
  for (int i = 0; i < n; i++) {
    sprGeomContact c;
    spr_geom_contact(m, d, i, &c);
    assert_int_equal(c.other, 1); // the sheet, not the floor
    assert_rel(c.depth, 1.0 * G / (n * p.k), 1e-6);
    fz += c.force[2];
  }
  assert_rel(fz, 1.0 * G, 1e-6);
  spr_data_free(d);
  spr_model_free(m);
  // bad files
  s = body_spec(1.0, 0.01, SPR_ROOT_FLOATING, NULL, 0);
  sprGeomDef t = spr_geom_def_default();
  t.shape = SPR_SHAPE_MESH;
  t.file = "/nonexistent/ground.stl";
  assert_int_equal(spr_spec_add_terrain(s, &t), SPR_NONE);
  assert_contains(spr_spec_error(s), "/nonexistent/ground.stl");
  const char* obj =
      tmpfile_with("geom_test_fan.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
  t.file = obj;
  assert_int_equal(spr_spec_add_terrain(s, &t), SPR_NONE);
  assert_contains(spr_spec_error(s), "geom_test_fan.obj') is not manifold: edge ");
  assert_contains(spr_spec_error(s), "is shared by 3 triangles");
  spr_spec_free(s);
}

// ---------------------------------------------------------------- threads

// ODE's global state is set up once; separate models in two threads on mesh terrain give the
// same trajectories as one after the other (ODE's trimesh colliders share one cache in Debian's
// build: sprung serialises them)
typedef struct {
  double z[4];
} ThreadOut;

static void* drop_on_mesh(void* arg) {
  ThreadOut* out = arg;
  const double pos[3] = {0.01, 0.02, 0.1};
  sprSpec* s = body_spec(1.0, 0.002, SPR_ROOT_FLOATING, pos, 0.3);
  set_dt(s, 1e-4);
  sprContactParams p = kv(1e4, 100);
  p.friction = SPR_FRICTION_COULOMB;
  sprGeomDef g = spr_geom_def_default();
  g.body = 0;
  g.shape = SPR_SHAPE_BOX;
  g.size[0] = 0.1;
  g.size[1] = 0.08;
  g.size[2] = 0.06;
  g.params = p;
  spr_spec_add_geom(s, &g);
  // a 10 x 10 grid of 0.1 m squares, slightly wavy
  enum { N = 11 };
  static double v[N * N * 3];
  static int tri[(N - 1) * (N - 1) * 6];
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) {
      double* q = v + 3 * (i * N + j);
      q[0] = -0.5 + 0.1 * j;
      q[1] = -0.5 + 0.1 * i;
      q[2] = 0.01 * sin(3 * q[0]) * cos(2 * q[1]);
    }
  int k = 0;
  for (int i = 0; i < N - 1; i++)
    for (int j = 0; j < N - 1; j++) {
      int a = i * N + j, b = a + 1, c = a + N, dd = c + 1;
      int t6[6] = {a, b, dd, a, dd, c};
      for (int u = 0; u < 6; u++) tri[k++] = t6[u];
    }
  sprGeomDef t = spr_geom_def_default();
  t.shape = SPR_SHAPE_MESH;
  t.nvert = N * N;
  t.ntri = (N - 1) * (N - 1) * 2;
  t.vert = v;
  t.tri = tri;
  if (spr_spec_add_terrain(s, &t) == SPR_NONE) return NULL;
  spr_spec_set_ground_plane(s, 0);
  char err[SPR_ERROR_SIZE];
  sprModel* m = spr_compile(s, err, sizeof err);
  spr_spec_free(s);
  sprData* d = m ? spr_data_new(m, err, sizeof err) : NULL;
  for (int q = 0; d && q < 4; q++) {
    for (int i = 0; i < 1000; i++)
      if (spr_step(m, d) != SPR_OK) break;
    out->z[q] = d->q[2];
  }
  spr_data_free(d);
  spr_model_free(m);
  return out;
}

static void test_two_threads(void** state) {
  (void)state;
  ThreadOut ref, a, b;
  memset(&ref, 0, sizeof ref);
  drop_on_mesh(&ref);
  assert_true(ref.z[3] < 0.05 && ref.z[3] > 0); // landed on the mesh
  pthread_t ta, tb;
  assert_int_equal(pthread_create(&ta, NULL, drop_on_mesh, &a), 0);
  assert_int_equal(pthread_create(&tb, NULL, drop_on_mesh, &b), 0);
  pthread_join(ta, NULL);
  pthread_join(tb, NULL);
  for (int q = 0; q < 4; q++) {
    assert_true(a.z[q] == ref.z[q]);
    assert_true(b.z[q] == ref.z[q]);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_fast_path_identical),
      cmocka_unit_test(test_rest_on_plane),
      cmocka_unit_test(test_sphere_rolls_down_slope),
      cmocka_unit_test(test_box_on_slope_stick_vs_slip),
      cmocka_unit_test(test_mesh_ramp_as_slope),
      cmocka_unit_test(test_mesh_plane_as_plane),
      cmocka_unit_test(test_mesh_ramp_stiction),
      cmocka_unit_test(test_box_edge_first),
      cmocka_unit_test(test_sphere_leaves_step),
      cmocka_unit_test(test_terrain_kinds),
      cmocka_unit_test(test_heightfield_ramp),
      cmocka_unit_test(test_self_collision),
      cmocka_unit_test(test_terrain_file_and_bad_input),
      cmocka_unit_test(test_contact_buffer),
      cmocka_unit_test(test_urdf_geometry),
      cmocka_unit_test(test_mesh_files),
      cmocka_unit_test(test_two_threads),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
