/* labels: bench -- sprung tests, mjcf_export_test.c: the MJCF port the benchmarks use
 * (bench/mjcf_export.c) is the same mechanism as the sprung model. MuJoCo's own algorithms
 * (CRB mass matrix, RNE bias, its tendons and actuators) are compared with sprung's: the mass
 * matrix and the accelerations at random states, for every root type, full inertia tensors,
 * COM offsets, rotated joint frames, prismatic and fixed joints, springs, dampers, armature,
 * the stiff and b-SEA plugins and the BioBiped drop robots; and the free motion of the double
 * pendulum integrated by both with RK4. Built only when MuJoCo is found; never part of the
 * library. */
#include <stdlib.h>

#include "fixtures.h"
#include "mjcf_export.h"
#include "sprung/robots/robots.h"

#ifndef SPRUNG_SOURCE_DIR
#define SPRUNG_SOURCE_DIR "."
#endif

typedef struct {
  sprModel* m;
  sprData* d;
  mjModel* mm;
  mjData* md;
  sprMjcfMap map;
} Pair;

static void pair_open_opt(Pair* p, sprModel* m, const sprMjcfOptions* o) {
  char err[SPR_ERROR_SIZE];
  p->m = m;
  p->d = fx_data(m);
  char* xml = spr_mjcf_export(m, p->d, o, err, sizeof err);
  if (!xml) fail_msg("export: %s", err);
  p->mm = spr_mjcf_load(xml, err, sizeof err);
  if (!p->mm) fail_msg("%s\n%s", err, xml);
  free(xml);
  spr_mjcf_apply_options(m, o, p->mm);
  p->md = mj_makeData(p->mm);
  if (spr_mjcf_map(m, p->mm, &p->map, err, sizeof err)) fail_msg("%s", err);
  spr_mjcf_reset(m, p->d, &p->map, p->mm, p->md);
}

static void pair_open(Pair* p, sprModel* m) { pair_open_opt(p, m, NULL); }

static void pair_close(Pair* p) {
  spr_mjcf_map_free(&p->map);
  mj_deleteData(p->md);
  mj_deleteModel(p->mm);
  spr_data_free(p->d);
  spr_model_free(p->m);
}

// random state about the initial one (quaternion kept unit)
static void randomize(Pair* p, uint64_t* seed, double dq, double dv) {
  const sprModel* m = p->m;
  sprData* d = p->d;
  int k0 = 0;
  if (m->root_type == SPR_ROOT_FLOATING) {
    for (int k = 0; k < 3; k++) d->q[k] += dq * fx_rand(seed);
    double n = 0;
    for (int k = 3; k < 7; k++) {
      d->q[k] += 0.5 * fx_rand(seed);
      n += d->q[k] * d->q[k];
    }
    for (int k = 3; k < 7; k++) d->q[k] /= sqrt(n);
    k0 = 7;
  }
  for (int k = k0; k < m->nq; k++) d->q[k] += dq * fx_rand(seed);
  for (int k = 0; k < m->nv; k++) d->qd[k] = dv * fx_rand(seed);
  for (int k = 0; k < m->nx; k++) {
    d->x[k] += dq * fx_rand(seed);
    d->xd[k] = dv * fx_rand(seed);
  }
}

// accelerations (relative to the largest) and mass matrix (relative to its largest entry) of
// both at the current sprung state
static void compare(Pair* p, double tol, double tol_M) {
  const sprModel* m = p->m;
  const int nv = m->nv, n = nv + m->nx;
  assert_int_equal(spr_forward(m, p->d), SPR_OK);
  spr_mjcf_put_state(m, p->d, &p->map, p->mm, p->md);
  mj_forward(p->mm, p->md);
  double* a = calloc((size_t)n, sizeof(double));
  spr_mjcf_get_accel(m, &p->map, p->mm, p->md, a);
  double scale = 1;
  for (int k = 0; k < nv; k++) scale = fmax(scale, fabs(p->d->qdd[k]));
  for (int k = 0; k < m->nx; k++) scale = fmax(scale, fabs(p->d->xdd[k]));
  for (int k = 0; k < nv; k++) assert_near(a[k], p->d->qdd[k], tol * scale);
  for (int k = 0; k < m->nx; k++) assert_near(a[nv + k], p->d->xdd[k], tol * scale);
  // the mass matrix of the mechanism (without the motors), in sprung's velocity coordinates;
  // the free root's angular velocity is world (sprung) or local (MuJoCo): compare kinetic energy
  double* M = calloc((size_t)nv * nv, sizeof(double));
  double* Mm = calloc((size_t)p->mm->nv * p->mm->nv, sizeof(double));
  assert_int_equal(spr_mass_matrix(m, p->d, M), SPR_OK);
  mj_fullM(p->mm, Mm, p->md->qM);
  if (!p->map.floating) {
    double mmax = 0;
    for (int i = 0; i < nv * nv; i++) mmax = fmax(mmax, fabs(M[i]));
    for (int i = 0; i < nv; i++)
      for (int j = 0; j < nv; j++)
        assert_near(Mm[p->map.qvel[i] * p->mm->nv + p->map.qvel[j]], M[i * nv + j], tol_M * mmax);
  }
  double T = 0, Tm = 0;
  for (int i = 0; i < nv; i++)
    for (int j = 0; j < nv; j++) T += 0.5 * p->d->qd[i] * M[i * nv + j] * p->d->qd[j];
  for (int i = 0; i < p->mm->nv; i++)
    for (int j = 0; j < p->mm->nv; j++) {
      int motor = 0;
      for (int k = 0; k < m->nx; k++) motor |= p->map.xvel[k] == i || p->map.xvel[k] == j;
      if (!motor) Tm += 0.5 * p->md->qvel[i] * Mm[i * p->mm->nv + j] * p->md->qvel[j];
    }
  assert_near(Tm, T, tol_M * fmax(1, T));
  free(M);
  free(Mm);
  free(a);
}

// a 5-body tree with everything the exporter maps: full inertia tensors with products, COM
// offsets, rotated joint frames, tilted and non-unit axes, a prismatic and a fixed joint,
// springs, dampers and armature
static sprModel* tree(sprRootType root) {
  sprSpec* s = spr_spec_new();
  const double I[5][6] = {{0.03, 0.025, 0.02, 0.002, -0.001, 0.0015},
                          {0.004, 0.0045, 0.001, 0.0003, 0.0002, -0.0001},
                          {0.002, 0.0025, 0.0008, -0.0002, 0.0001, 0.00015},
                          {0.0006, 0.0007, 0.0004, 0.00005, -0.00003, 0.00002},
                          {0.0003, 0.0002, 0.00035, 0.00001, 0.00002, -0.00001}};
  const char* names[5] = {"base", "a", "b", "c", "e"};
  for (int i = 0; i < 5; i++) {
    sprBodyDef b = fx_body(names[i], 1.0 + 0.3 * i, 0.01 * i, -0.02 + 0.005 * i, -0.05 - 0.01 * i, 0);
    memcpy(b.inertia, I[i], sizeof b.inertia);
    spr_spec_add_body(s, &b);
  }
  int j1 = fx_joint(s, "j1", SPR_JOINT_REVOLUTE, 0, 1, 0.05, 0.1, -0.1, 0.2, 1, 0.1);
  int j2 = fx_joint(s, "j2", SPR_JOINT_PRISMATIC, 1, 2, 0.0, 0.02, -0.3, 0.1, 0.3, 1);
  int j3 = fx_joint(s, "j3", SPR_JOINT_REVOLUTE, 2, 3, 0.01, 0, -0.25, 1, 0, 0);
  int j4 = fx_joint(s, "j4", SPR_JOINT_FIXED, 1, 4, -0.03, -0.1, -0.05, 0, 1, 0);
  const double rpy[4][3] = {{0.1, -0.2, 0.3}, {-0.3, 0.1, 0.05}, {0.2, 0.25, -0.4}, {0.5, 0.1, 0.2}};
  int js[4] = {j1, j2, j3, j4};
  for (int k = 0; k < 4; k++) memcpy(spr_spec_joint(s, js[k])->rpy, rpy[k], sizeof rpy[k]);
  sprJointDef* jd = spr_spec_joint(s, j1);
  jd->stiffness = 20;
  jd->rest = 0.2;
  jd->damping = 0.4;
  jd->armature = 0.01;
  jd->q0 = 0.3;
  jd = spr_spec_joint(s, j2);
  jd->stiffness = 300;
  jd->rest = -0.01;
  jd->damping = 2;
  jd->armature = 0.2;
  jd = spr_spec_joint(s, j3);
  jd->q0 = -0.4;
  jd->armature = 0.003;
  sprRootDef r = spr_root_def_default();
  r.type = root;
  r.pos[0] = 0.1;
  r.pos[1] = -0.2;
  r.pos[2] = 0.8;
  r.rpy[0] = 0.05;
  r.rpy[1] = -0.1;
  r.rpy[2] = 0.2;
  r.axis[0] = 0.1;
  r.axis[1] = 0.2;
  r.axis[2] = 1.0;
  spr_spec_set_root(s, &r);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  return m;
}

// MuJoCo keeps each body's inertia in its principal frame, found by an iterative eigen solver
// (mju_eig3); with products of inertia its mass matrix then agrees with sprung's to about 4e-11
// of its largest entry, and the accelerations of this lightly damped tree to a few 1e-9
// (diagonal tensors agree to 1e-12); the free root's kinetic energy to a few 1e-10. Hence the
// wider tolerances here.
#define TOL_FULL_A 2e-8
#define TOL_FULL_M 2e-9

static void test_tree_every_root(void** state) {
  (void)state;
  const sprRootType roots[5] = {SPR_ROOT_FIXED, SPR_ROOT_SLIDER, SPR_ROOT_PLANAR_XZ, SPR_ROOT_PLANAR_XZ_PITCH,
                                SPR_ROOT_FLOATING};
  uint64_t seed = 11;
  for (int r = 0; r < 5; r++) {
    Pair p;
    pair_open(&p, tree(roots[r]));
    compare(&p, TOL_FULL_A, TOL_FULL_M); // the initial state as exported (keyframe)
    for (int k = 0; k < 5; k++) {
      randomize(&p, &seed, 0.3, 2.0);
      compare(&p, TOL_FULL_A, TOL_FULL_M);
    }
    pair_close(&p);
  }
}

// the b-SEA pendulum: the motor as a DOF of its own, the series spring as a tendon, the PD as
// an affine actuator with the gravity-compensating setpoint: at rest in both, and equal
// accelerations away from rest
static void test_bsea_pendulum(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  sprSpec* s = spr_urdf_load(SPRUNG_SOURCE_DIR "/examples/urdf/bsea_pendulum.urdf", err, sizeof err);
  if (!s) fail_msg("%s", err);
  Pair p;
  pair_open(&p, fx_compile(s));
  spr_spec_free(s);
  mj_forward(p.mm, p.md);
  for (int k = 0; k < p.mm->nv; k++) assert_near(p.md->qacc[k], 0, 1e-3);
  compare(&p, 1e-10, 1e-12);
  uint64_t seed = 5;
  for (int k = 0; k < 5; k++) {
    randomize(&p, &seed, 0.1, 1.0);
    compare(&p, 1e-10, 1e-12);
  }
  pair_close(&p);
}

// the drop robots (feet above the ground: no contact), stiff (armature, PD on the joint) and
// b-SEA (motor DOFs): the robots the drop benchmark compares
static void test_biobiped_in_air(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  for (int v = 0; v < 2; v++) {
    sprSpec* s = spr_spec_new();
    sprBioBipedParams bp = spr_biobiped_default(v ? SPR_BIOBIPED_BSEA : SPR_BIOBIPED_STIFF);
    bp.height = 0.3;
    if (spr_biobiped_build(s, &bp, NULL, err, sizeof err) != SPR_OK) fail_msg("%s", err);
    Pair p;
    pair_open(&p, fx_compile(s));
    spr_spec_free(s);
    assert_int_equal(p.mm->nv, p.m->nv + p.m->nx);
    compare(&p, 1e-10, 1e-12);
    uint64_t seed = 3;
    for (int k = 0; k < 5; k++) {
      randomize(&p, &seed, 0.05, 0.5);
      compare(&p, 1e-10, 1e-12);
    }
    pair_close(&p);
  }
}

// free dynamics: the double pendulum released from horizontal, RK4 at the same step in both,
// 1 s; and the total energy agrees along the way
static void test_double_pendulum_motion(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  sprSpec* s = spr_urdf_load(SPRUNG_SOURCE_DIR "/examples/urdf/double_pendulum.urdf", err, sizeof err);
  if (!s) fail_msg("%s", err);
  fx_set_dt(s, 1e-3, SPR_INTEGRATOR_RK4);
  Pair p;
  pair_open(&p, fx_compile(s));
  spr_spec_free(s);
  assert_int_equal(p.mm->opt.integrator, mjINT_RK4);
  assert_near(p.mm->opt.timestep, 1e-3, 0);
  for (int n = 0; n < 1000; n++) {
    assert_int_equal(spr_step(p.m, p.d), SPR_OK);
    mj_step(p.mm, p.md);
  }
  for (int k = 0; k < p.m->nq; k++) assert_near(p.md->qpos[p.map.qpos[k]], p.d->q[k], 1e-8);
  for (int k = 0; k < p.m->nv; k++) assert_near(p.md->qvel[p.map.qvel[k]], p.d->qd[k], 1e-7);
  mj_forward(p.mm, p.md);
  mj_energyPos(p.mm, p.md);
  mj_energyVel(p.mm, p.md);
  sprEnergy e;
  spr_energy(p.m, p.d, &e);
  assert_near(p.md->energy[0] + p.md->energy[1], e.total, 1e-8);
  pair_close(&p);
}

// the URDF path of the scaling benchmark: a 127-link serial chain (too deep for MJCF in MuJoCo's
// XML parser) and a 63-link binary tree, links with products of inertia and tilted frames
static void test_urdf_deep_chain(void** state) {
  (void)state;
  uint64_t seed = 17;
  for (int tree = 0; tree < 2; tree++) {
    int n = tree ? 63 : 127;
    sprSpec* s = spr_spec_new();
    sprBodyDef base = fx_body("base", 1, 0, 0, 0, 1e-3);
    spr_spec_add_body(s, &base);
    for (int i = 1; i <= n; i++) {
      char name[32];
      snprintf(name, sizeof name, "l%d", i);
      sprBodyDef b = fx_body(name, 0.2, 0.002, 0.001, -0.025, 0);
      const double I[6] = {4.3e-5, 4.1e-5, 4e-6, 1e-6, -2e-6, 5e-7};
      memcpy(b.inertia, I, sizeof I);
      int bi = spr_spec_add_body(s, &b);
      snprintf(name, sizeof name, "j%d", i);
      int parent = tree ? (i - 1) / 2 : i - 1;
      int j = fx_joint(s, name, SPR_JOINT_REVOLUTE, parent, bi, 0, tree ? (i % 2 ? 0.02 : -0.02) : 0, -0.05, i % 2,
                       (i + 1) % 2, 0.1);
      spr_spec_joint(s, j)->rpy[0] = 0.05 * (i % 5);
      spr_spec_joint(s, j)->rpy[2] = -0.03 * (i % 7);
      spr_spec_joint(s, j)->q0 = 0.2 * fx_rand(&seed);
    }
    sprMjcfOptions o = spr_mjcf_options_default();
    o.urdf = 1;
    Pair p;
    pair_open_opt(&p, fx_compile(s), &o);
    spr_spec_free(s);
    assert_int_equal(p.mm->nv, n);
    compare(&p, TOL_FULL_A, TOL_FULL_M);
    randomize(&p, &seed, 0.2, 1.0);
    compare(&p, TOL_FULL_A, TOL_FULL_M);
    pair_close(&p);
  }
}

int main(void) {
  mju_user_warning = NULL;
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_tree_every_root), cmocka_unit_test(test_bsea_pendulum),
      cmocka_unit_test(test_biobiped_in_air), cmocka_unit_test(test_double_pendulum_motion),
      cmocka_unit_test(test_urdf_deep_chain),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
