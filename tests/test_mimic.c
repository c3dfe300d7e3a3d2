/* labels: unit;validation */
/* sprung tests, test_mimic.c: joint couplings (URDF <mimic>) by follower elimination, the reduced
 * system G^T M G qdd_r = G^T (tau - C) (engine/constraints.c, spr__couplings_reduced), against an
 * independent computation: the constraint-row path (a Lagrange multiplier per coupling on the
 * backend's own forward dynamics and inverse-mass columns, J qdd = 0). Every mimic robot of the
 * corpus (panda, baxter; romeo's are dropped at load) on both backends: the same accelerations and coupling forces at
 * random states, the same trajectory, the couplings held to round-off by the integrators alone;
 * a chain of couplings with gains multiplying, armature on a follower and a floating root; and
 * the projection (which needs the backend's columns after a reduced evaluation). */
#include "fixtures.h"
#include "internal.h"
#include "mathx.h"

#define CORPUS SPRUNG_SOURCE_DIR "/tests/data/urdf-public/"

static void quiet(sprLogLevel level, const char* msg, void* user) { (void)level, (void)msg, (void)user; }

static sprSpec* load_urdf(const char* name) {
  char err[SPR_ERROR_SIZE];
  sprUrdfOptions uo = spr_urdf_options_default();
  sprSpec* s = spr_urdf_load_opt(name, &uo, err, sizeof err);
  if (!s) {
    uo.fix_inertia = 1;
    s = spr_urdf_load_opt(name, &uo, err, sizeof err);
  }
  if (!s) fail_msg("%s: %s", name, err);
  spr_spec_set_ground_plane(s, 0);
  return s;
}

static sprModel* compile_as(sprSpec* s, sprBackendType b, sprIntegrator in, int reduced) {
  sprOptions o = spr_spec_options(s);
  o.backend = b;
  o.integrator = in;
  o.timestep = 1e-4;
  assert_int_equal(spr_spec_set_options(s, &o), SPR_OK);
  char err[SPR_ERROR_SIZE];
  sprModel* m = spr_compile(s, err, sizeof err);
  if (!m) fail_msg("compile: %s", err);
  if (!reduced) { // the constraint rows on the backend's columns (native: its M^-1 passes)
    m->priv->reduced = 0;
    m->priv->dense_minv = 0;
  } else {
    m->priv->reduced = 1;
  }
  return m;
}

// a random state about q0 (followers random too: both solves hold J qdd = 0 regardless)
static void random_state(const sprModel* m, sprData* d, uint64_t* seed, int consistent) {
  for (int k = 0; k < m->nq; k++) d->q[k] = m->q0[k] + 0.5 * fx_rand(seed);
  for (int k = 0; k < m->nv; k++) d->qd[k] = fx_rand(seed);
  if (m->root_type == SPR_ROOT_FLOATING) {
    double* qr = d->q + 3;
    for (int k = 0; k < 4; k++) qr[k] = fx_rand(seed);
    quat_normalize(qr);
  }
  if (!consistent) return;
  const struct sprModelPriv* P = m->priv;
  for (int pass = 0; pass <= P->ncouple; pass++) // leaders first along chains of couplings
    for (int c = 0; c < P->ncouple; c++) {
      const int f = P->couple_dof[2 * c], l = P->couple_dof[2 * c + 1];
      const double a = P->couple_coef[2 * c], b = P->couple_coef[2 * c + 1];
      d->q[m->jnt_qadr[m->dof_joint[f]]] = a * d->q[m->jnt_qadr[m->dof_joint[l]]] + b;
      d->qd[f] = a * d->qd[l];
    }
}

// romeo's <mimic> joints all follow 'LHand', a fixed joint: sprung drops them (a warning), so
// romeo is checked to have none and skipped
static const char* const kRobots[] = {"panda__panda.urdf", "baxter__baxter.urdf", "romeo__romeo.urdf"};
static const int kCouplings[] = {1, 2, 0};

// robot r compiled twice on backend b (reduced into *mr, constraint rows into *mc; smooth: no
// joint limits), with the coupling count checked; 0 (nothing kept) for a robot without couplings
static int robot_pair(size_t r, sprBackendType b, sprIntegrator in, int smooth, sprModel** mr, sprModel** mc) {
  char path[512];
  snprintf(path, sizeof path, CORPUS "%s", kRobots[r]);
  sprSpec* s = load_urdf(path);
  if (smooth)
    for (int j = 0; j < spr_spec_joint_count(s); j++) spr_spec_joint(s, j)->limited = 0;
  *mr = compile_as(s, b, in, 1);
  *mc = compile_as(s, b, in, 0);
  spr_spec_free(s);
  assert_int_equal((*mr)->priv->ncouple, kCouplings[r]);
  assert_true(((*mr)->priv->nred > 0) == (kCouplings[r] > 0));
  if ((*mr)->priv->ncouple > 0) return 1;
  spr_model_free(*mr);
  spr_model_free(*mc);
  return 0;
}

// the accelerations and coupling forces of the two solves at 6 random states, per robot and
// backend, relative to their scale
static void test_robots_qdd(void** state) {
  (void)state;
  spr_set_log(quiet, NULL);
  for (size_t r = 0; r < sizeof kRobots / sizeof kRobots[0]; r++)
    for (int be = 0; be < 2; be++) {
      const sprBackendType b = be ? SPR_BACKEND_NATIVE : SPR_BACKEND_BULLET;
      sprModel *mr, *mc;
      if (!robot_pair(r, b, SPR_INTEGRATOR_RK4, 0, &mr, &mc)) continue;
      sprData* dr = fx_data(mr);
      sprData* dc = fx_data(mc);
      const int nv = mr->nv;
      double* fr = calloc((size_t)nv, sizeof(double));
      double* fc = calloc((size_t)nv, sizeof(double));
      uint64_t seed = 12345 + r;
      double wq = 0, wf = 0;
      for (int trial = 0; trial < 6; trial++) {
        random_state(mr, dr, &seed, trial % 2);
        memcpy(dc->q, dr->q, (size_t)mr->nq * sizeof(double));
        memcpy(dc->qd, dr->qd, (size_t)nv * sizeof(double));
        assert_int_equal(spr_forward(mr, dr), SPR_OK);
        assert_int_equal(spr_forward(mc, dc), SPR_OK);
        wq = fmax(wq, fx_maxdiff(dr->qdd, dc->qdd, nv) / fmax(1.0, fx_maxabs(dc->qdd, nv)));
        assert_int_equal(spr_constraint_qfrc(mr, dr, fr), SPR_OK);
        assert_int_equal(spr_constraint_qfrc(mc, dc, fc), SPR_OK);
        assert_true(fx_maxabs(fc, nv) > 1e-9); // the couplings carry force
        wf = fmax(wf, fx_maxdiff(fr, fc, nv) / fmax(1.0, fx_maxabs(fc, nv)));
      }
      print_message("%-22s %-6s %2d DOF, %2d couplings, %2d reduced: |dqdd|/scale %.2e, |dqfrc|/scale %.2e\n",
                    kRobots[r], spr_backend_name(b), nv, mr->priv->ncouple, mr->priv->nred, wq, wf);
      assert_true(wq < 1e-10);
      assert_true(wf < 1e-10);
      free(fr);
      free(fc);
      spr_data_free(dr);
      spr_data_free(dc);
      spr_model_free(mr);
      spr_model_free(mc);
    }
  spr_set_log(NULL, NULL);
}

// 0.05 s of RK4 and of semi-implicit Euler from a consistent random state: the reduced run stays
// on the couplings to round-off with no projection (the integrators are linear in qdd), and
// follows the rows' run
static void test_robots_trajectory(void** state) {
  (void)state;
  spr_set_log(quiet, NULL);
  for (size_t r = 0; r < sizeof kRobots / sizeof kRobots[0]; r++)
    for (int in = 0; in < 2; in++) {
      const sprIntegrator integ = in ? SPR_INTEGRATOR_EULER : SPR_INTEGRATOR_RK4;
      const sprBackendType b = r % 2 ? SPR_BACKEND_BULLET : SPR_BACKEND_NATIVE;
      sprModel *mr, *mc;
      if (!robot_pair(r, b, integ, 1, &mr, &mc)) continue;
      sprData* dr = fx_data(mr);
      sprData* dc = fx_data(mc);
      uint64_t seed = 777 + r;
      random_state(mr, dr, &seed, 1);
      memcpy(dc->q, dr->q, (size_t)mr->nq * sizeof(double));
      memcpy(dc->qd, dr->qd, (size_t)mr->nv * sizeof(double));
      double pos0, vel0, pos = 0, vel = 0;
      spr_constraint_drift(mr, dr, &pos0, &vel0);
      for (int k = 0; k < 500; k++) {
        assert_int_equal(spr_step(mr, dr), SPR_OK);
        assert_int_equal(spr_step(mc, dc), SPR_OK);
        double p, v;
        spr_constraint_drift(mr, dr, &p, &v);
        pos = fmax(pos, p);
        vel = fmax(vel, v);
      }
      const double dq = fx_maxdiff(dr->q, dc->q, mr->nq);
      print_message("%-22s %-6s %-5s 0.05 s: coupling drift %.1e rad, %.1e rad/s (start %.1e, %.1e); |dq| %.1e\n",
                    kRobots[r], spr_backend_name(b), spr_integrator_name(integ), pos, vel, pos0, vel0, dq);
      assert_true(pos < 1e-12 && vel < 1e-10);
      assert_true(dq < 1e-10);
      spr_data_free(dr);
      spr_data_free(dc);
      spr_model_free(mr);
      spr_model_free(mc);
    }
  spr_set_log(NULL, NULL);
}

// a floating chain of five revolute and prismatic links: j2 follows j1 (x 0.5), j3 follows j2
// (x -2, offset 0.1: gain -1 on j1), j5 follows j1 (x 1.5) across the tree, armature on j3
static sprSpec* chain(void) {
  sprSpec* s = spr_spec_new();
  sprBodyDef b = fx_body("base", 3.0, 0.01, 0.02, -0.03, 0.05);
  spr_spec_add_body(s, &b);
  for (int i = 1; i <= 5; i++) {
    char bn[16], jn[16];
    snprintf(bn, sizeof bn, "b%d", i);
    snprintf(jn, sizeof jn, "j%d", i);
    sprBodyDef bi = fx_body(bn, 0.5 + 0.1 * i, 0.05, -0.02, 0.1 * i, 0.004 + 0.001 * i);
    bi.inertia[3] = 0.0004;
    spr_spec_add_body(s, &bi);
    sprJointDef j = spr_joint_def_default();
    j.name = jn;
    j.type = i == 4 ? SPR_JOINT_PRISMATIC : SPR_JOINT_REVOLUTE;
    j.parent = i == 5 ? 0 : i - 1;
    j.child = i;
    j.pos[0] = 0.1;
    j.pos[2] = 0.2 - 0.05 * i;
    j.rpy[0] = 0.3 * i;
    j.axis[i % 3] = 1;
    j.axis[(i + 1) % 3] = 0.3;
    j.armature = i == 3 ? 0.02 : 0.0;
    spr_spec_add_joint(s, &j);
  }
  sprRootDef r = spr_root_def_default();
  r.type = SPR_ROOT_FLOATING;
  spr_spec_set_root(s, &r);
  spr_spec_set_ground_plane(s, 0);
  assert_int_equal(spr_spec_add_coupling(s, spr_spec_find_joint(s, "j2"), spr_spec_find_joint(s, "j1"), 0.5, 0),
                   SPR_OK);
  assert_int_equal(spr_spec_add_coupling(s, spr_spec_find_joint(s, "j3"), spr_spec_find_joint(s, "j2"), -2, 0.1),
                   SPR_OK);
  assert_int_equal(spr_spec_add_coupling(s, spr_spec_find_joint(s, "j5"), spr_spec_find_joint(s, "j1"), 1.5, 0),
                   SPR_OK);
  return s;
}

static void test_chain_of_couplings(void** state) {
  (void)state;
  for (int be = 0; be < 2; be++) {
    sprSpec* s = chain();
    const sprBackendType b = be ? SPR_BACKEND_NATIVE : SPR_BACKEND_BULLET;
    sprModel* mr = compile_as(s, b, SPR_INTEGRATOR_RK4, 1);
    sprModel* mc = compile_as(s, b, SPR_INTEGRATOR_RK4, 0);
    spr_spec_free(s);
    // 11 DOFs (6 root + 5), three followers: 8 reduced coordinates; j3's gain is 0.5 x -2
    assert_int_equal(mr->nv, 11);
    assert_int_equal(mr->priv->nred, 8);
    const int j1 = mr->jnt_dadr[spr_joint_id(mr, "j1")], j3 = mr->jnt_dadr[spr_joint_id(mr, "j3")];
    assert_int_equal(mr->priv->red_of[j3], mr->priv->red_of[j1]);
    assert_true(mr->priv->red_gain[j3] == -1.0);
    sprData* dr = fx_data(mr);
    sprData* dc = fx_data(mc);
    uint64_t seed = 99;
    double w = 0;
    for (int trial = 0; trial < 6; trial++) {
      random_state(mr, dr, &seed, trial % 2);
      memcpy(dc->q, dr->q, (size_t)mr->nq * sizeof(double));
      memcpy(dc->qd, dr->qd, (size_t)mr->nv * sizeof(double));
      assert_int_equal(spr_forward(mr, dr), SPR_OK);
      assert_int_equal(spr_forward(mc, dc), SPR_OK);
      w = fmax(w, fx_maxdiff(dr->qdd, dc->qdd, mr->nv) / fmax(1.0, fx_maxabs(dc->qdd, mr->nv)));
      // the followers' accelerations are the gain times their leader's
      assert_true(fabs(dr->qdd[j3] + dr->qdd[j1]) < 1e-12 * fmax(1.0, fabs(dr->qdd[j1])));
    }
    // 0.05 s of RK4 from a consistent state: the gains 0.5, -2 and 1.5 hold to round-off
    random_state(mr, dr, &seed, 1);
    double pos = 0, vel = 0;
    for (int k = 0; k < 500; k++) {
      assert_int_equal(spr_step(mr, dr), SPR_OK);
      double p, v;
      spr_constraint_drift(mr, dr, &p, &v);
      pos = fmax(pos, p);
      vel = fmax(vel, v);
    }
    print_message("chain of couplings (%s): |dqdd|/scale %.2e; 0.05 s RK4 coupling drift %.1e rad, %.1e rad/s\n",
                  spr_backend_name(b), w, pos, vel);
    assert_true(w < 1e-10);
    assert_true(pos < 1e-13 && vel < 1e-12);
    spr_data_free(dr);
    spr_data_free(dc);
    spr_model_free(mr);
    spr_model_free(mc);
  }
}

// spr_constraint_project after a reduced evaluation: the backend's columns are made current
// first (its forward dynamics had not run), and the projected state is the rows path's
static void test_project_after_reduced(void** state) {
  (void)state;
  for (int be = 0; be < 2; be++) {
    const sprBackendType b = be ? SPR_BACKEND_NATIVE : SPR_BACKEND_BULLET;
    sprSpec* s = chain();
    sprModel* mr = compile_as(s, b, SPR_INTEGRATOR_RK4, 1);
    sprModel* mc = compile_as(s, b, SPR_INTEGRATOR_RK4, 0);
    spr_spec_free(s);
    sprData* dr = fx_data(mr);
    sprData* dc = fx_data(mc);
    uint64_t seed = 5;
    random_state(mr, dr, &seed, 0); // off the couplings
    memcpy(dc->q, dr->q, (size_t)mr->nq * sizeof(double));
    memcpy(dc->qd, dr->qd, (size_t)mr->nv * sizeof(double));
    assert_int_equal(spr_forward(mr, dr), SPR_OK);
    double p0, v0, p1, v1;
    spr_constraint_drift(mr, dr, &p0, &v0);
    assert_true(p0 > 1e-3 && v0 > 1e-3);
    assert_int_equal(spr_constraint_project(mr, dr, 1e-12, 20), SPR_OK);
    assert_int_equal(spr_constraint_project(mc, dc, 1e-12, 20), SPR_OK);
    spr_constraint_drift(mr, dr, &p1, &v1);
    assert_true(p1 < 1e-12 && v1 < 1e-12);
    assert_true(fx_maxdiff(dr->q, dc->q, mr->nq) < 1e-12);
    assert_true(fx_maxdiff(dr->qd, dc->qd, mr->nv) < 1e-12);
    spr_data_free(dr);
    spr_data_free(dc);
    spr_model_free(mr);
    spr_model_free(mc);
  }
}

static void hold_still(double t, void* user, double* q, double* qd, double* qdd) {
  (void)t, (void)user;
  *q = *qd = *qdd = 0;
}

// a coupling and a prescribed joint in one model are refused at compile, naming the coupled
// joints (the reduced system has no rows for a prescribed trajectory), not stepped wrongly
static void test_coupling_with_prescribed_refused(void** state) {
  (void)state;
  sprSpec* s = chain();
  assert_int_equal(spr_spec_set_prescribed(s, spr_spec_find_joint(s, "j4"), hold_still, NULL), SPR_OK);
  char err[SPR_ERROR_SIZE] = "";
  sprModel* m = spr_compile(s, err, sizeof err);
  assert_null(m);
  assert_non_null(strstr(err, "joint 'j2' follows joint 'j1'"));
  assert_non_null(strstr(err, "prescribed"));
  // without the trajectory it compiles
  assert_int_equal(spr_spec_set_prescribed(s, spr_spec_find_joint(s, "j4"), NULL, NULL), SPR_OK);
  m = spr_compile(s, err, sizeof err);
  assert_non_null(m);
  spr_model_free(m);
  spr_spec_free(s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_robots_qdd),
      cmocka_unit_test(test_robots_trajectory),
      cmocka_unit_test(test_chain_of_couplings),
      cmocka_unit_test(test_project_after_reduced),
      cmocka_unit_test(test_coupling_with_prescribed_refused),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
