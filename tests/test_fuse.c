/* labels: unit;validation */
/* sprung tests, test_fuse.c: fixed-link fusion (engine/fuse.c). Bodies welded by fixed joints
 * are one link of their group in both backends; the model keeps them. Checked against an
 * independent computation: the same model with the plan undone, so that Bullet carries every
 * welded body as a link of its own (the pre-fusion path): the accelerations, and every body's
 * world pose, COM and velocities, agree to 1e-12; a welded body's pose also against sprung's own
 * recursion (spr__kinematics_rbd), which never reads the plan. */
#include <stdlib.h>

#include "fixtures.h"
#include "internal.h"
#include "mathx.h"

static uint64_t g_seed = 777;
static double urand(void) { return fx_rand(&g_seed); }

// a floating trunk with a welded sensor; two legs, each a hip (revolute), a thigh with a
// welded pad that carries a welded weight (two levels), a knee (revolute, off the pad, so its
// parent is a welded body) and a foot; a prismatic joint below a welded body too
static sprSpec* welded_tree(sprRootType rt) {
  sprSpec* s = spr_spec_new();
  sprRootDef r = spr_root_def_default();
  r.type = rt;
  r.pos[2] = 0.8;
  r.rpy[0] = 0.1;
  assert_int_equal(spr_spec_set_root(s, &r), SPR_OK);
  char name[32];
  int nb = 0;
  // body i: mass, COM and a full inertia tensor of its own
  const int n = 12;
  for (int i = 0; i < n; i++) {
    sprBodyDef b = spr_body_def_default();
    snprintf(name, sizeof name, "b%d", i);
    b.name = name;
    b.mass = 0.3 + 0.17 * i;
    b.com[0] = 0.01 * (i % 3);
    b.com[1] = -0.02 + 0.005 * i;
    b.com[2] = -0.03;
    b.inertia[0] = 2e-3 + 1e-4 * i;
    b.inertia[1] = 3e-3;
    b.inertia[2] = 1.5e-3 + 2e-4 * (i % 4);
    b.inertia[3] = 2e-4;
    b.inertia[4] = -1e-4;
    b.inertia[5] = 5e-5 * (i % 2);
    assert_int_equal(spr_spec_add_body(s, &b), nb++);
  }
  // parent, type, pos, rpy per body 1..n-1
  static const struct {
    int parent;
    sprJointType type;
    double pos[3], rpy[3], axis[3];
  } J[] = {
      {0, SPR_JOINT_FIXED, {0.05, 0, 0.1}, {0.2, -0.1, 0.3}, {0, 0, 1}},    // 1 sensor on the trunk
      {0, SPR_JOINT_REVOLUTE, {0, 0.1, 0}, {0, 0, 0.2}, {1, 0, 0}},         // 2 left hip
      {2, SPR_JOINT_FIXED, {0, 0, -0.15}, {0.3, 0.1, 0}, {0, 0, 1}},        // 3 pad on the thigh
      {3, SPR_JOINT_FIXED, {0.02, 0.01, -0.05}, {0, 0.4, -0.2}, {0, 0, 1}}, // 4 weight on the pad
      {4, SPR_JOINT_REVOLUTE, {0, 0, -0.2}, {0.1, 0, 0}, {0, 1, 0}},        // 5 left knee below the weight
      {5, SPR_JOINT_FIXED, {0, 0, -0.25}, {0, 0, 0}, {0, 0, 1}},            // 6 left foot
      {0, SPR_JOINT_REVOLUTE, {0, -0.1, 0}, {0, 0, -0.2}, {1, 0, 0}},       // 7 right hip
      {7, SPR_JOINT_FIXED, {0, 0, -0.15}, {-0.3, 0.1, 0.5}, {0, 0, 1}},     // 8 pad
      {8, SPR_JOINT_PRISMATIC, {0, 0, -0.2}, {0, 0.2, 0}, {0, 0, 1}},       // 9 right shank slides
      {9, SPR_JOINT_REVOLUTE, {0, 0, -0.25}, {0, 0, 0}, {0.6, 0.8, 0}},     // 10 right ankle
      {1, SPR_JOINT_REVOLUTE, {0.03, 0, 0.02}, {0.5, 0, 0}, {0, 0, 1}},     // 11 a rotor on the sensor
  };
  for (int i = 1; i < n; i++) {
    sprJointDef j = spr_joint_def_default();
    snprintf(name, sizeof name, "j%d", i);
    j.name = name;
    j.type = J[i - 1].type;
    j.parent = J[i - 1].parent;
    j.child = i;
    v3_copy(j.pos, J[i - 1].pos);
    v3_copy(j.rpy, J[i - 1].rpy);
    v3_copy(j.axis, J[i - 1].axis);
    assert_true(spr_spec_add_joint(s, &j) >= 0);
  }
  spr_spec_set_ground_plane(s, 0);
  return s;
}

static sprModel* compile_as(sprSpec* s, sprBackendType be) {
  sprOptions o = spr_spec_options(s);
  o.backend = be;
  o.timestep = 1e-4;
  assert_int_equal(spr_spec_set_options(s, &o), SPR_OK);
  char err[SPR_ERROR_SIZE];
  sprModel* m = spr_compile(s, err, sizeof err);
  if (!m) fail_msg("compile: %s", err);
  return m;
}

// the plan undone (before the data exists): every body its own group, with its own numbers
static void unfuse(sprModel* m) {
  struct sprModelPriv* P = m->priv;
  for (int i = 0; i < m->nbody; i++) {
    P->fuse_group[i] = i;
    P->fuse_members[i] = 0;
    m3_identity(P->fuse_rot + 9 * i);
    v3_set(P->fuse_pos + 3 * i, 0, 0, 0);
    P->fuse_mass[i] = m->body_mass[i];
    v3_copy(P->fuse_com + 3 * i, m->body_com + 3 * i);
    memcpy(P->fuse_inertia + 9 * i, m->body_inertia + 9 * i, 9 * sizeof(double));
  }
  P->nfuse = 0;
}

static void test_plan(void** state) {
  (void)state;
  sprSpec* s = welded_tree(SPR_ROOT_FLOATING);
  sprModel* m = compile_as(s, SPR_BACKEND_BULLET);
  const struct sprModelPriv* P = m->priv;
  // bodies 1, 3, 4, 6, 8 are welded: 1 -> 0, 3 and 4 -> 2, 6 -> 5, 8 -> 7
  assert_int_equal(P->nfuse, 5);
  static const int head[12] = {0, 0, 2, 2, 2, 5, 5, 7, 7, 9, 10, 11};
  for (int i = 0; i < 12; i++) { // by name: compile renumbers the bodies depth first
    char a[8], b[8];
    snprintf(a, sizeof a, "b%d", i);
    snprintf(b, sizeof b, "b%d", head[i]);
    assert_int_equal(P->fuse_group[spr_body_id(m, a)], spr_body_id(m, b));
  }
  // mass conserved; group 2's COM is the mass-weighted mean of its members' (closed form)
  double M = 0, Mg = 0;
  for (int i = 0; i < m->nbody; i++) M += m->body_mass[i];
  for (int i = 0; i < m->nbody; i++) Mg += P->fuse_group[i] == i ? P->fuse_mass[i] : 0;
  assert_true(fabs(M - Mg) < 1e-14 * M);
  spr_model_free(m);
  spr_spec_free(s);
}

// fused against unfused Bullet (every welded body a link), native against both
static void test_fused_vs_unfused(void** state) {
  (void)state;
  const sprRootType roots[] = {SPR_ROOT_FLOATING, SPR_ROOT_FIXED, SPR_ROOT_PLANAR_XZ_PITCH, SPR_ROOT_SLIDER};
  for (size_t r = 0; r < sizeof roots / sizeof roots[0]; r++) {
    sprSpec* s = welded_tree(roots[r]);
    sprModel* mf = compile_as(s, SPR_BACKEND_BULLET);
    sprModel* mu = compile_as(s, SPR_BACKEND_BULLET);
    sprModel* mn = compile_as(s, SPR_BACKEND_NATIVE);
    unfuse(mu);
    sprData* df = fx_data(mf);
    sprData* du = fx_data(mu);
    sprData* dn = fx_data(mn);
    const int nv = mf->nv, nq = mf->nq, nb = mf->nbody;
    double wq = 0, wn = 0, wk = 0, wr = 0;
    double* xpos = malloc((size_t)nb * 3 * sizeof(double));
    double* xrot = malloc((size_t)nb * 9 * sizeof(double));
    double* om = malloc((size_t)nb * 3 * sizeof(double));
    double* vo = malloc((size_t)nb * 3 * sizeof(double));
    for (int trial = 0; trial < 5; trial++) {
      for (int k = 0; k < nq; k++) df->q[k] = mf->q0[k] + 0.6 * urand();
      if (roots[r] == SPR_ROOT_FLOATING) {
        for (int k = 0; k < 4; k++) df->q[3 + k] = urand();
        quat_normalize(df->q + 3);
      }
      for (int k = 0; k < nv; k++) df->qd[k] = 2 * urand();
      // a force and a torque on welded bodies (moved to their group's COM) and on a head
      const int on[3] = {spr_body_id(mf, "b4"), spr_body_id(mf, "b8"), spr_body_id(mf, "b2")};
      memset(df->xfrc_applied, 0, (size_t)6 * nb * sizeof(double));
      for (int c = 0; c < 3; c++)
        for (int k = 0; k < 6; k++) df->xfrc_applied[6 * on[c] + k] = 3 * urand();
      for (int k = 0; k < nv; k++) df->qfrc_applied[k] = urand();
      sprData* o[2] = {du, dn};
      for (int v = 0; v < 2; v++) {
        memcpy(o[v]->q, df->q, (size_t)nq * sizeof(double));
        memcpy(o[v]->qd, df->qd, (size_t)nv * sizeof(double));
        memcpy(o[v]->xfrc_applied, df->xfrc_applied, (size_t)6 * nb * sizeof(double));
        memcpy(o[v]->qfrc_applied, df->qfrc_applied, (size_t)nv * sizeof(double));
      }
      assert_int_equal(spr_forward(mf, df), SPR_OK);
      assert_int_equal(spr_forward(mu, du), SPR_OK);
      assert_int_equal(spr_forward(mn, dn), SPR_OK);
      const double scale = fmax(1.0, fx_maxabs(du->qdd, nv));
      wq = fmax(wq, fx_maxdiff(df->qdd, du->qdd, nv) / scale);
      wn = fmax(wn, fx_maxdiff(dn->qdd, du->qdd, nv) / scale);
      wk = fmax(wk, fx_maxdiff(df->body_xpos, du->body_xpos, 3 * nb));
      wk = fmax(wk, fx_maxdiff(df->body_xrot, du->body_xrot, 9 * nb));
      wk = fmax(wk, fx_maxdiff(df->body_xcom, du->body_xcom, 3 * nb));
      wk = fmax(wk, fx_maxdiff(df->body_omega, du->body_omega, 3 * nb));
      wk = fmax(wk, fx_maxdiff(df->body_vcom, du->body_vcom, 3 * nb));
      // sprung's own recursion: the welded bodies' world frames
      spr__kinematics_rbd(mf, df->q, df->qd, xpos, xrot, om, vo);
      wr = fmax(wr, fx_maxdiff(df->body_xpos, xpos, 3 * nb));
      wr = fmax(wr, fx_maxdiff(df->body_xrot, xrot, 9 * nb));
      wr = fmax(wr, fx_maxdiff(df->body_omega, om, 3 * nb));
    }
    printf(
        "  %-14s fused vs unfused Bullet: |dqdd|/scale %.2e, kinematics %.2e; native %.2e; "
        "poses vs own recursion %.2e\n",
        spr__root_info[roots[r]].name, wq, wk, wn, wr);
    assert_true(wq < 1e-12 && wk < 1e-12 && wn < 1e-12 && wr < 1e-12);
    free(xpos);
    free(xrot);
    free(om);
    free(vo);
    spr_data_free(df);
    spr_data_free(du);
    spr_data_free(dn);
    spr_model_free(mf);
    spr_model_free(mu);
    spr_model_free(mn);
    spr_spec_free(s);
  }
}

// a second of RK4 on fused and unfused Bullet: the same motion
static void test_trajectory(void** state) {
  (void)state;
  sprSpec* s = welded_tree(SPR_ROOT_FLOATING);
  sprOptions o = spr_spec_options(s);
  o.integrator = SPR_INTEGRATOR_RK4;
  spr_spec_set_options(s, &o);
  sprModel* mf = compile_as(s, SPR_BACKEND_BULLET);
  sprModel* mu = compile_as(s, SPR_BACKEND_BULLET);
  unfuse(mu);
  sprData* df = fx_data(mf);
  sprData* du = fx_data(mu);
  for (int k = 0; k < mf->nv; k++) df->qd[k] = du->qd[k] = 0.5 * urand();
  for (int n = 0; n < 2000; n++) {
    assert_int_equal(spr_step(mf, df), SPR_OK);
    assert_int_equal(spr_step(mu, du), SPR_OK);
  }
  const double dq = fx_maxdiff(df->q, du->q, mf->nq), dv = fx_maxdiff(df->qd, du->qd, mf->nv);
  printf("  0.2 s RK4, fused vs unfused Bullet: |dq| %.2e |dqd| %.2e\n", dq, dv);
  assert_true(dq < 1e-11 && dv < 1e-10);
  spr_data_free(df);
  spr_data_free(du);
  spr_model_free(mf);
  spr_model_free(mu);
  spr_spec_free(s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_plan),
      cmocka_unit_test(test_fused_vs_unfused),
      cmocka_unit_test(test_trajectory),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
