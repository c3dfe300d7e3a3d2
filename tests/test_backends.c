/* labels: unit;validation */
/* sprung tests, test_backends.c: the native articulated-body backend (engine/backend_native.c)
 * against Bullet's btMultiBody on every URDF of the public corpus and the examples (the same
 * accelerations, inverse-mass columns and kinematics at random states, the same trajectory after
 * 0.5 s of RK4), on a tree with every root type, and alone against closed forms (a pendulum's
 * period and energy, a free body's torque-free precession). */
#include <dirent.h>
#include <stdlib.h>

#include "fixtures.h"
#include "internal.h"
#include "mathx.h"

static void quiet(sprLogLevel level, const char* msg, void* user) { (void)level, (void)msg, (void)user; }

static uint64_t g_seed = 12345;
static double urand(void) { return fx_rand(&g_seed); }
static double u01(uint64_t* s) { return 0.5 * (fx_rand(s) + 1.0); }

static sprModel* compile_as(sprSpec* s, sprBackendType b, sprIntegrator in, double dt) {
  sprOptions o = spr_spec_options(s);
  o.backend = b;
  o.integrator = in;
  o.timestep = dt;
  assert_int_equal(spr_spec_set_options(s, &o), SPR_OK);
  char err[SPR_ERROR_SIZE];
  sprModel* m = spr_compile(s, err, sizeof err);
  if (!m) fail_msg("compile: %s", err);
  assert_string_equal(m->priv->backend->name, spr_backend_name(b));
  return m;
}

// a random state about q0 (the same in both datas)
static void random_state(const sprModel* m, sprData* a, sprData* b) {
  for (int k = 0; k < m->nq; k++) a->q[k] = m->q0[k] + 0.5 * urand();
  if (m->root_type == SPR_ROOT_FLOATING) {
    double* qr = a->q + 3;
    for (int k = 0; k < 4; k++) qr[k] = urand();
    quat_normalize(qr);
  }
  for (int k = 0; k < m->nv; k++) a->qd[k] = urand();
  memcpy(b->q, a->q, (size_t)m->nq * sizeof(double));
  memcpy(b->qd, a->qd, (size_t)m->nv * sizeof(double));
}

typedef struct {
  double qdd, minv, kin, q, qd; // the largest differences seen
} Agreement;

// the two backends on one spec: accelerations (relative to their scale), M^-1 columns and
// kinematics at random states; then 0.5 s of RK4 at 1e-4 s from q0 perturbed
static Agreement compare_backends(sprSpec* sb, sprSpec* sn, double t_end) {
  Agreement g = {0, 0, 0, 0, 0};
  sprModel* mb = compile_as(sb, SPR_BACKEND_BULLET, SPR_INTEGRATOR_RK4, 1e-4);
  sprModel* mn = compile_as(sn, SPR_BACKEND_NATIVE, SPR_INTEGRATOR_RK4, 1e-4);
  assert_int_equal(mb->nv, mn->nv);
  sprData* db = fx_data(mb);
  sprData* dn = fx_data(mn);
  const int nv = mb->nv, nb = mb->nbody;
  double* cb = malloc((size_t)nv * sizeof(double));
  double* cn = malloc((size_t)nv * sizeof(double));
  for (int trial = 0; trial < 3; trial++) {
    random_state(mb, db, dn);
    assert_int_equal(spr_forward(mb, db), SPR_OK);
    assert_int_equal(spr_forward(mn, dn), SPR_OK);
    // the raw backend columns below need the backend's own pass, which a coupled model's
    // reduced evaluation (follower elimination) skips
    assert_int_equal(spr__backend_refresh(mb, db, cb), 0);
    assert_int_equal(spr__backend_refresh(mn, dn, cn), 0);
    const double scale = fmax(1.0, fx_maxabs(db->qdd, nv));
    g.qdd = fmax(g.qdd, fx_maxdiff(db->qdd, dn->qdd, nv) / scale);
    g.kin = fmax(g.kin, fx_maxdiff(db->body_xpos, dn->body_xpos, 3 * nb));
    g.kin = fmax(g.kin, fx_maxdiff(db->body_xrot, dn->body_xrot, 9 * nb));
    g.kin = fmax(g.kin, fx_maxdiff(db->body_xcom, dn->body_xcom, 3 * nb));
    g.kin = fmax(g.kin, fx_maxdiff(db->body_omega, dn->body_omega, 3 * nb));
    g.kin = fmax(g.kin, fx_maxdiff(db->body_vcom, dn->body_vcom, 3 * nb));
    for (int k = 0; k < nv; k++) {
      assert_int_equal(mb->priv->backend->minv_column(db->priv->be, mb, k, cb), 0);
      assert_int_equal(mn->priv->backend->minv_column(dn->priv->be, mn, k, cn), 0);
      g.minv = fmax(g.minv, fx_maxdiff(cb, cn, nv) / fmax(1e-300, fx_maxabs(cb, nv)));
    }
  }
  // the trajectory: from q0 with a small perturbation, at rest
  assert_int_equal(spr_data_reset(mb, db), SPR_OK);
  assert_int_equal(spr_data_reset(mn, dn), SPR_OK);
  for (int k = mb->jnt_nv[0]; k < nv; k++) {
    int q = mb->jnt_qadr[mb->dof_joint[k]];
    db->q[q] = dn->q[q] = mb->q0[q] + 0.3 * sin(k + 1.0);
  }
  if (mb->root_type == SPR_ROOT_FLOATING) db->q[2] = dn->q[2] = mb->q0[2] + 100.0; // above any terrain
  if (spr_integrate_to(mb, db, t_end) != SPR_OK) fail_msg("bullet: %s", db->error);
  if (spr_integrate_to(mn, dn, t_end) != SPR_OK) fail_msg("native: %s", dn->error);
  g.q = fx_maxdiff(db->q, dn->q, mb->nq);
  g.qd = fx_maxdiff(db->qd, dn->qd, nv);
  free(cb);
  free(cn);
  spr_data_free(db);
  spr_data_free(dn);
  spr_model_free(mb);
  spr_model_free(mn);
  return g;
}

static sprSpec* load(const char* path) {
  char err[SPR_ERROR_SIZE];
  sprUrdfOptions o = spr_urdf_options_default();
  sprSpec* s = spr_urdf_load_opt(path, &o, err, sizeof err);
  if (!s) {
    o.fix_inertia = 1; // the corpus' copies with invalid inertias (test_urdf_public.c)
    s = spr_urdf_load_opt(path, &o, err, sizeof err);
  }
  if (!s) return NULL;
  spr_spec_set_ground_plane(s, 0); // no contact; no limits, damping or springs: only the rigid bodies
  for (int j = 0; j < spr_spec_joint_count(s); j++) {
    sprJointDef* jd = spr_spec_joint(s, j);
    jd->limited = 0;
    jd->damping = jd->stiffness = 0;
  }
  return s;
}

static int urdf_name(const struct dirent* e) {
  size_t n = strlen(e->d_name);
  return n > 5 && strcmp(e->d_name + n - 5, ".urdf") == 0;
}

static void check_folder(const char* dir, int* count) {
  struct dirent** list;
  int n = scandir(dir, &list, urdf_name, alphasort);
  assert_true(n > 0);
  for (int i = 0; i < n; i++) {
    char path[2048];
    snprintf(path, sizeof path, "%s/%s", dir, list[i]->d_name);
    sprSpec* sb = load(path);
    sprSpec* sn = load(path);
    if (sb && sn) {
      char err[SPR_ERROR_SIZE];
      sprModel* probe = spr_compile(sb, err, sizeof err);
      if (probe) {
        spr_model_free(probe);
        Agreement g = compare_backends(sb, sn, 0.5);
        printf("  %-50s |dqdd|/scale %.2e  |dMinv| %.2e  kin %.2e  0.5 s: |dq| %.2e |dqd| %.2e\n", list[i]->d_name,
               g.qdd, g.minv, g.kin, g.q, g.qd);
        if (!(g.qdd <= 1e-10 && g.minv <= 1e-10 && g.kin <= 1e-12 && g.q <= 1e-9))
          fail_msg("%s: native and Bullet disagree", list[i]->d_name);
        (*count)++;
      }
    }
    spr_spec_free(sb);
    spr_spec_free(sn);
    free(list[i]);
  }
  free(list);
}

static void test_urdf_corpus(void** state) {
  (void)state;
  spr_set_log(quiet, NULL);
  int n = 0;
  check_folder(SPRUNG_SOURCE_DIR "/tests/data/urdf-public", &n);
  check_folder(SPRUNG_SOURCE_DIR "/examples/urdf", &n);
  assert_true(n >= 30);
  // robots not checked in (licences, size): SPRUNG_BACKENDS_URDF_DIR=folder checks its URDFs too
  const char* extra = getenv("SPRUNG_BACKENDS_URDF_DIR");
  if (extra && extra[0]) check_folder(extra, &n);
  spr_set_log(NULL, NULL);
}

// a branched tree with revolute, prismatic and fixed joints (a mass on the fixed one), tilted
// axes, off-axis COMs and full inertias, on each root type. planar: the same tree in the xz
// plane (spr__model_planar), every frame turned about y alone, revolute axes +-y, prismatic
// axes and the slider's in the plane; the offsets, COMs and inertia products keep their y parts
static sprSpec* tree_of(sprRootType root, int planar) {
  sprSpec* s = spr_spec_new();
  const int parent[8] = {-1, 0, 1, 2, 0, 4, 0, 5};
  const sprJointType type[8] = {0,
                                SPR_JOINT_REVOLUTE,
                                SPR_JOINT_PRISMATIC,
                                SPR_JOINT_REVOLUTE,
                                SPR_JOINT_REVOLUTE,
                                SPR_JOINT_FIXED,
                                SPR_JOINT_FIXED,
                                SPR_JOINT_REVOLUTE};
  uint64_t seed = 7;
  for (int i = 0; i < 8; i++) {
    sprBodyDef b = spr_body_def_default();
    char nm[16];
    snprintf(nm, sizeof nm, "b%d", i);
    b.name = nm;
    b.mass = 0.5 + u01(&seed);
    for (int k = 0; k < 3; k++) b.com[k] = 0.1 * (u01(&seed) - 0.5);
    double d0 = 0.01 + 0.01 * u01(&seed), d1 = 0.01 + 0.01 * u01(&seed);
    double d2 = 0.01 + 0.01 * u01(&seed);
    b.inertia[0] = d0 + d1;
    b.inertia[1] = d1 + d2;
    b.inertia[2] = d0 + d2;
    b.inertia[3] = 0.002;
    b.inertia[4] = -0.001;
    b.inertia[5] = 0.0015;
    assert_int_equal(spr_spec_add_body(s, &b), i);
    if (i == 0) continue;
    sprJointDef j = spr_joint_def_default();
    snprintf(nm, sizeof nm, "j%d", i);
    j.name = nm;
    j.type = type[i];
    j.parent = parent[i];
    j.child = i;
    for (int k = 0; k < 3; k++) {
      j.pos[k] = 0.2 * (u01(&seed) - 0.5);
      j.rpy[k] = u01(&seed) - 0.5;
      j.axis[k] = u01(&seed) - 0.5;
    }
    if (planar) {
      j.rpy[0] = j.rpy[2] = 0;
      if (j.type == SPR_JOINT_REVOLUTE)
        v3_set(j.axis, 0, i % 2 ? 1 : -1, 0);
      else
        j.axis[1] = 0;
    }
    j.q0 = 0.3;
    assert_int_not_equal(spr_spec_add_joint(s, &j), SPR_NONE);
  }
  sprRootDef r = spr_root_def_default();
  r.type = root;
  v3_set(r.pos, 0.1, -0.2, 0.3);
  v3_set(r.rpy, 0.2, -0.1, 0.3);
  v3_set(r.axis, 0.3, 0.4, 1.0);
  if (planar) {
    r.rpy[0] = r.rpy[2] = 0;
    r.axis[1] = 0;
  }
  assert_int_equal(spr_spec_set_root(s, &r), SPR_OK);
  spr_spec_set_ground_plane(s, 0);
  return s;
}

static sprSpec* tree(sprRootType root) { return tree_of(root, 0); }

static void test_root_types(void** state) {
  (void)state;
  for (int rt = 0; rt < SPR__NROOT; rt++) {
    sprSpec* sb = tree((sprRootType)rt);
    sprSpec* sn = tree((sprRootType)rt);
    Agreement g = compare_backends(sb, sn, 0.5);
    printf("  root %-16s |dqdd|/scale %.2e  |dMinv| %.2e  kin %.2e  0.5 s: |dq| %.2e\n", spr__root_info[rt].name, g.qdd,
           g.minv, g.kin, g.q);
    assert_true(g.qdd <= 1e-10 && g.minv <= 1e-10 && g.kin <= 1e-12 && g.q <= 1e-9);
    spr_spec_free(sb);
    spr_spec_free(sn);
  }
}

// The native backend's planar pass (3-component spatial vectors) against its general one and
// against Bullet, on the planar tree under each root that moves in the plane: accelerations,
// inverse-mass columns, M^-1 tau and kinematics at random states, and 0.5 s of RK4. The general
// pass is forced by clearing the model's planar flag before the data is made. The general tree
// and a planar tree with one axis tilted out of the plane by 1e-9 rad are not planar.
static void test_planar(void** state) {
  (void)state;
  for (int rt = 0; rt < SPR__NROOT; rt++) {
    sprSpec* sg = tree((sprRootType)rt);
    sprModel* mg = compile_as(sg, SPR_BACKEND_NATIVE, SPR_INTEGRATOR_RK4, 1e-4);
    assert_int_equal(mg->priv->planar, 0);
    spr_model_free(mg);
    spr_spec_free(sg);
  }
  {
    sprSpec* st = tree_of(SPR_ROOT_FIXED, 1);
    v3_set(spr_spec_joint(st, spr_spec_find_joint(st, "j4"))->axis, 0, 1, 1e-9);
    sprModel* mt = compile_as(st, SPR_BACKEND_NATIVE, SPR_INTEGRATOR_RK4, 1e-4);
    assert_int_equal(mt->priv->planar, 0);
    spr_model_free(mt);
    spr_spec_free(st);
  }
  const sprRootType roots[4] = {SPR_ROOT_FIXED, SPR_ROOT_SLIDER, SPR_ROOT_PLANAR_XZ, SPR_ROOT_PLANAR_XZ_PITCH};
  for (int r = 0; r < 4; r++) {
    sprSpec* sb = tree_of(roots[r], 1);
    sprSpec* sn = tree_of(roots[r], 1);
    Agreement g = compare_backends(sb, sn, 0.5); // native takes the planar pass here
    sprModel* mp = compile_as(sn, SPR_BACKEND_NATIVE, SPR_INTEGRATOR_RK4, 1e-4);
    sprModel* m3 = compile_as(sn, SPR_BACKEND_NATIVE, SPR_INTEGRATOR_RK4, 1e-4);
    assert_int_equal(mp->priv->planar, 1);
    m3->priv->planar = 0;
    sprData* dp = fx_data(mp);
    sprData* d3 = fx_data(m3);
    const int nv = mp->nv, nb = mp->nbody;
    double *cp = malloc((size_t)nv * sizeof(double)), *c3 = malloc((size_t)nv * sizeof(double));
    double* tau = malloc((size_t)nv * sizeof(double));
    double qdd = 0, minv = 0, kin = 0, traj = 0;
    for (int trial = 0; trial < 3; trial++) {
      random_state(mp, dp, d3);
      assert_int_equal(spr_forward(mp, dp), SPR_OK);
      assert_int_equal(spr_forward(m3, d3), SPR_OK);
      qdd = fmax(qdd, fx_maxdiff(dp->qdd, d3->qdd, nv) / fmax(1.0, fx_maxabs(d3->qdd, nv)));
      kin = fmax(kin, fx_maxdiff(dp->body_xpos, d3->body_xpos, 3 * nb));
      kin = fmax(kin, fx_maxdiff(dp->body_xrot, d3->body_xrot, 9 * nb));
      kin = fmax(kin, fx_maxdiff(dp->body_xcom, d3->body_xcom, 3 * nb));
      kin = fmax(kin, fx_maxdiff(dp->body_omega, d3->body_omega, 3 * nb));
      kin = fmax(kin, fx_maxdiff(dp->body_vcom, d3->body_vcom, 3 * nb));
      assert_int_equal(spr__backend_refresh(mp, dp, cp), 0);
      assert_int_equal(spr__backend_refresh(m3, d3, c3), 0);
      for (int k = 0; k < nv; k++) {
        assert_int_equal(mp->priv->backend->minv_column(dp->priv->be, mp, k, cp), 0);
        assert_int_equal(m3->priv->backend->minv_column(d3->priv->be, m3, k, c3), 0);
        minv = fmax(minv, fx_maxdiff(cp, c3, nv) / fx_maxabs(c3, nv));
      }
      for (int k = 0; k < nv; k++) tau[k] = k == nv - 1 || k == mp->jnt_nv[0] ? urand() : 0.0; // two paths
      assert_int_equal(mp->priv->backend->minv_apply(dp->priv->be, mp, tau, 0, cp), 0);
      assert_int_equal(m3->priv->backend->minv_apply(d3->priv->be, m3, tau, 0, c3), 0);
      minv = fmax(minv, fx_maxdiff(cp, c3, nv) / fx_maxabs(c3, nv));
    }
    assert_int_equal(spr_data_reset(mp, dp), SPR_OK);
    assert_int_equal(spr_data_reset(m3, d3), SPR_OK);
    assert_int_equal(spr_integrate_to(mp, dp, 0.5), SPR_OK);
    assert_int_equal(spr_integrate_to(m3, d3, 0.5), SPR_OK);
    traj = fx_maxdiff(dp->q, d3->q, mp->nq);
    printf(
        "  planar, root %-16s vs general: |dqdd|/scale %.2e |dMinv| %.2e kin %.2e 0.5 s |dq| %.2e; vs Bullet: "
        "|dqdd| %.2e |dMinv| %.2e kin %.2e |dq| %.2e\n",
        spr__root_info[roots[r]].name, qdd, minv, kin, traj, g.qdd, g.minv, g.kin, g.q);
    assert_true(qdd <= 1e-12 && minv <= 1e-12 && kin <= 1e-14 && traj <= 1e-11);
    assert_true(g.qdd <= 1e-10 && g.minv <= 1e-10 && g.kin <= 1e-12 && g.q <= 1e-9);
    free(cp);
    free(c3);
    free(tau);
    spr_data_free(dp);
    spr_data_free(d3);
    spr_model_free(mp);
    spr_model_free(m3);
    spr_spec_free(sb);
    spr_spec_free(sn);
  }
}

// Joint couplings five ways: Bullet on the factored mass matrix, Bullet with inverse-mass
// columns (the path forced), native with one M^-1 pass per row, native factored, and follower
// elimination (the reduced system G^T M G, the path rule's choice) on both backends. The tree of
// test_root_types with j3 following j1 and j7 following j4 (multipliers, offsets), with and
// without armature on a coupled DOF; the same accelerations and coupling forces at random
// states (not consistent with the couplings: both solves hold J qdd = 0 all the same).
static void test_couplings_paths(void** state) {
  (void)state;
  enum { NV = 6 };
  for (int arm = 0; arm < 2; arm++)
    for (int rt = 0; rt < SPR__NROOT; rt += SPR_ROOT_FLOATING) {
      sprModel* ms[NV];
      sprData* ds[NV];
      for (int v = 0; v < NV; v++) {
        sprSpec* s = tree((sprRootType)rt);
        assert_int_equal(
            spr_spec_add_coupling(s, spr_spec_find_joint(s, "j3"), spr_spec_find_joint(s, "j1"), 0.7, 0.05), SPR_OK);
        assert_int_equal(spr_spec_add_coupling(s, spr_spec_find_joint(s, "j7"), spr_spec_find_joint(s, "j4"), -1.2, 0),
                         SPR_OK);
        if (arm) spr_spec_joint(s, spr_spec_find_joint(s, "j4"))->armature = 0.05;
        ms[v] = compile_as(s, v == 2 || v == 3 || v == 5 ? SPR_BACKEND_NATIVE : SPR_BACKEND_BULLET, SPR_INTEGRATOR_RK4,
                           1e-4);
        // before the data: v 0 Bullet factored, v 1 no factor, columns from Bullet; v 2 the
        // native rows (one minv_apply pass per row); v 3 the native factored path; v 4, 5
        // Bullet and native reduced (follower elimination)
        assert_true(ms[v]->priv->nred > 0);
        ms[v]->priv->reduced = v >= 4;
        if (v == 0 || v == 3) ms[v]->priv->dense_minv = 1;
        if (v == 1 || v == 2) ms[v]->priv->dense_minv = 0;
        ds[v] = fx_data(ms[v]);
        spr_spec_free(s);
      }
      const int nv = ms[0]->nv;
      double worst[5] = {0, 0, 0, 0, 0};
      for (int trial = 0; trial < 4; trial++) {
        random_state(ms[0], ds[0], ds[1]);
        for (int v = 2; v < NV; v++) {
          memcpy(ds[v]->q, ds[0]->q, (size_t)ms[0]->nq * sizeof(double));
          memcpy(ds[v]->qd, ds[0]->qd, (size_t)nv * sizeof(double));
        }
        for (int v = 0; v < NV; v++) assert_int_equal(spr_forward(ms[v], ds[v]), SPR_OK);
        const double scale = fmax(1.0, fx_maxabs(ds[1]->qdd, nv));
        worst[0] = fmax(worst[0], fx_maxdiff(ds[0]->qdd, ds[1]->qdd, nv) / scale);
        worst[1] = fmax(worst[1], fx_maxdiff(ds[2]->qdd, ds[1]->qdd, nv) / scale);
        worst[2] = fmax(worst[2], fx_maxdiff(ds[3]->qdd, ds[2]->qdd, nv) / scale); // one backend, two solves
        worst[3] = fmax(worst[3], fx_maxdiff(ds[4]->qdd, ds[1]->qdd, nv) / scale);
        worst[4] = fmax(worst[4], fx_maxdiff(ds[5]->qdd, ds[2]->qdd, nv) / scale);
        // the coupling forces J^T lambda against the reduced path's M qdd + C - tau
        double f1[64], f4[64], f5[64];
        assert_true(nv <= 64);
        assert_int_equal(spr_constraint_qfrc(ms[1], ds[1], f1), SPR_OK);
        assert_int_equal(spr_constraint_qfrc(ms[4], ds[4], f4), SPR_OK);
        assert_int_equal(spr_constraint_qfrc(ms[5], ds[5], f5), SPR_OK);
        const double fs = fmax(1.0, fx_maxabs(f1, nv));
        assert_true(fx_maxabs(f1, nv) > 1e-6); // the couplings do act
        assert_true(fx_maxdiff(f4, f1, nv) / fs < 1e-10 && fx_maxdiff(f5, f1, nv) / fs < 1e-10);
      }
      printf(
          "  couplings (%s root%s): factored vs columns %.2e, native rows vs columns %.2e, native factored vs "
          "native rows %.2e, reduced vs columns (Bullet) %.2e, reduced vs rows (native) %.2e\n",
          spr__root_info[rt].name, arm ? ", armature" : "", worst[0], worst[1], worst[2], worst[3], worst[4]);
      for (int w = 0; w < 5; w++) assert_true(worst[w] < 1e-10);
      for (int v = 0; v < NV; v++) {
        spr_data_free(ds[v]);
        spr_model_free(ms[v]);
      }
    }
}

// complete elliptic integral of the first kind by the arithmetic-geometric mean
static double ellip_k(double k) {
  double a = 1, b = sqrt(1 - k * k);
  for (int i = 0; i < 40; i++) {
    double an = 0.5 * (a + b);
    b = sqrt(a * b);
    a = an;
  }
  return M_PI / (2 * a);
}

// a compound pendulum released at 1 rad: its period is 4 K(sin 0.5) / omega0 with
// omega0^2 = m g l / I_pivot, and its energy is conserved
static void test_pendulum(void** state) {
  (void)state;
  sprSpec* s = spr_spec_new();
  sprBodyDef base = spr_body_def_default();
  base.name = "base";
  spr_spec_add_body(s, &base);
  sprBodyDef b = spr_body_def_default();
  b.name = "bob";
  b.mass = 2.0;
  v3_set(b.com, 0, 0, -0.6);
  b.inertia[0] = 0.03;
  b.inertia[1] = 0.02;
  b.inertia[2] = 0.01;
  spr_spec_add_body(s, &b);
  sprJointDef j = spr_joint_def_default();
  j.name = "hinge";
  j.parent = 0;
  j.child = 1;
  v3_set(j.axis, 0, 1, 0);
  j.q0 = 1.0;
  assert_int_not_equal(spr_spec_add_joint(s, &j), SPR_NONE);
  spr_spec_set_ground_plane(s, 0);
  const double dt = 1e-4;
  sprModel* m = compile_as(s, SPR_BACKEND_NATIVE, SPR_INTEGRATOR_RK4, dt);
  sprData* d = fx_data(m);
  const double Ip = 0.02 + 2.0 * 0.36, w0 = sqrt(2.0 * 9.81 * 0.6 / Ip);
  const double T = 4 * ellip_k(sin(0.5)) / w0;
  sprEnergy e0;
  assert_int_equal(spr_energy(m, d, &e0), SPR_OK);
  // the period from the velocity's downward zero crossings (at the turning points q = 1)
  double prev = d->qd[0], tcross[4];
  int nc = 0;
  while (d->time < 3.2 * T && nc < 4) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    if (prev > 0 && d->qd[0] <= 0) tcross[nc++] = d->time - dt * d->qd[0] / (d->qd[0] - prev);
    prev = d->qd[0];
  }
  assert_true(nc >= 3);
  const double Tm = (tcross[nc - 1] - tcross[0]) / (nc - 1);
  sprEnergy e1;
  assert_int_equal(spr_energy(m, d, &e1), SPR_OK);
  printf("  pendulum: period %.9f s (exact %.9f), energy drift %.2e J\n", Tm, T, e1.total - e0.total);
  assert_true(fabs(Tm - T) < 1e-7 * T);
  assert_true(fabs(e1.total - e0.total) < 1e-9 * fabs(e0.gravity - e1.gravity + 1.0));
  spr_data_free(d);
  spr_model_free(m);
  spr_spec_free(s);
}

// a free asymmetric body without gravity: angular momentum about the COM (world) and the
// kinetic energy are conserved, the COM moves uniformly, while omega precesses
static void test_free_precession(void** state) {
  (void)state;
  sprSpec* s = spr_spec_new();
  sprBodyDef b = spr_body_def_default();
  b.name = "brick";
  b.mass = 3.0;
  v3_set(b.com, 0.05, -0.02, 0.1); // the origin off the COM exercises the root's conversions
  b.inertia[0] = 0.05;
  b.inertia[1] = 0.03;
  b.inertia[2] = 0.07;
  b.inertia[3] = 0.004;
  b.inertia[4] = -0.002;
  b.inertia[5] = 0.001;
  spr_spec_add_body(s, &b);
  sprRootDef r = spr_root_def_default();
  r.type = SPR_ROOT_FLOATING;
  v3_set(r.qd0, 0.3, -0.1, 0.2);
  v3_set(r.qd0 + 3, 1.0, 4.0, 0.5); // near the intermediate axis: a strong precession
  assert_int_equal(spr_spec_set_root(s, &r), SPR_OK);
  sprOptions o = spr_spec_options(s);
  v3_set(o.gravity, 0, 0, 0);
  spr_spec_set_options(s, &o);
  spr_spec_set_ground_plane(s, 0);
  sprModel* m = compile_as(s, SPR_BACKEND_NATIVE, SPR_INTEGRATOR_RK4, 1e-4);
  sprData* d = fx_data(m);
  double L0[3] = {0, 0, 0}, p0[3], c0[3], v0[3], w_start[3];
  const double* I = m->body_inertia;
  assert_int_equal(spr_forward(m, d), SPR_OK);
  double K0 = 0;
  v3_copy(w_start, d->body_omega);
  for (int pass = 0; pass < 2; pass++) {
    double RI[9], Iw[9], L[3];
    m3_mul(RI, d->body_xrot, I);
    m3_mult(Iw, RI, d->body_xrot);
    m3_mulv(L, Iw, d->body_omega);
    const double K = 0.5 * v3_dot(d->body_omega, L) + 0.5 * m->body_mass[0] * v3_dot(d->body_vcom, d->body_vcom);
    if (pass == 0) {
      v3_copy(L0, L);
      v3_copy(c0, d->body_xcom);
      v3_copy(v0, d->body_vcom);
      v3_scale(p0, v0, m->body_mass[0]);
      K0 = K;
      assert_int_equal(spr_integrate_to(m, d, 2.0), SPR_OK);
      assert_int_equal(spr_forward(m, d), SPR_OK);
    } else {
      double dL[3], c[3];
      v3_sub(dL, L, L0);
      v3_copy(c, c0);
      v3_addscl(c, v0, d->time);
      double dw[3];
      v3_sub(dw, d->body_omega, w_start);
      printf("  free body: |L| %.3f |dL| %.2e, K %.3f dK %.2e, COM off the line %.2e, omega moved by %.2f rad/s\n",
             v3_norm(L0), v3_norm(dL), K0, K - K0, fx_maxdiff(c, d->body_xcom, 3), v3_norm(dw));
      // RK4's truncation error at 1e-4 s over 2 s (the step's local error, not the backend's)
      assert_true(v3_norm(dL) < 1e-8 * v3_norm(L0));
      assert_true(fabs(K - K0) < 1e-8 * K0);
      assert_true(fx_maxdiff(c, d->body_xcom, 3) < 1e-8);
      assert_true(v3_norm(dw) > 0.5); // it did precess
    }
  }
  spr_data_free(d);
  spr_model_free(m);
  spr_spec_free(s);
}

// The Bullet backend recomputes a link's joint caches only when its coordinate's bits change
// (engine/backend_bullet.cpp): an evaluation after others must give the bits of a fresh
// backend's first evaluation at the same state. State A, then B (half the joints moved; one
// coordinate +0 in A and -0 in B, which the bits tell apart), then A again, on the tree of
// test_root_types under every root type; each compared by memcmp with a fresh data's (an
// independent backend instance). A cache that went stale fails here.
typedef struct {
  double* v;
  size_t n;
} Snap;

static Snap snap(const sprModel* m, const sprData* d) {
  const size_t nb = (size_t)m->nbody, nv = (size_t)m->nv;
  Snap s = {malloc((nv + 21 * nb) * sizeof(double)), nv + 21 * nb};
  double* o = s.v;
  memcpy(o, d->qdd, nv * sizeof(double)), o += nv;
  memcpy(o, d->body_xpos, 3 * nb * sizeof(double)), o += 3 * nb;
  memcpy(o, d->body_xrot, 9 * nb * sizeof(double)), o += 9 * nb;
  memcpy(o, d->body_xcom, 3 * nb * sizeof(double)), o += 3 * nb;
  memcpy(o, d->body_omega, 3 * nb * sizeof(double)), o += 3 * nb;
  memcpy(o, d->body_vcom, 3 * nb * sizeof(double));
  return s;
}

static Snap fresh_snap(const sprModel* m, const double* q, const double* qd) {
  sprData* d = fx_data(m);
  memcpy(d->q, q, (size_t)m->nq * sizeof(double));
  memcpy(d->qd, qd, (size_t)m->nv * sizeof(double));
  assert_int_equal(spr_forward(m, d), SPR_OK);
  Snap s = snap(m, d);
  spr_data_free(d);
  return s;
}

static void test_bullet_state_cache(void** state) {
  (void)state;
  for (int rt = 0; rt < SPR__NROOT; rt++) {
    sprSpec* s = tree((sprRootType)rt);
    sprModel* m = compile_as(s, SPR_BACKEND_BULLET, SPR_INTEGRATOR_RK4, 1e-4);
    sprData* d = fx_data(m);
    sprData* scratch = fx_data(m);
    const int nq = m->nq, nv = m->nv;
    double* qa = malloc((size_t)nq * sizeof(double));
    double* qda = malloc((size_t)nv * sizeof(double));
    double* qb = malloc((size_t)nq * sizeof(double));
    random_state(m, d, scratch);
    const int z = m->jnt_qadr[3]; // j3, revolute
    d->q[z] = 0.0;
    memcpy(qa, d->q, (size_t)nq * sizeof(double));
    memcpy(qda, d->qd, (size_t)nv * sizeof(double));
    memcpy(qb, qa, (size_t)nq * sizeof(double));
    for (int j = 1; j < m->njoint; j += 2)
      if (m->jnt_nq[j]) qb[m->jnt_qadr[j]] += 0.25;
    qb[z] = -0.0;
    Snap fa = fresh_snap(m, qa, qda), fb = fresh_snap(m, qb, qda);
    assert_int_equal(spr_forward(m, d), SPR_OK);
    Snap a1 = snap(m, d);
    memcpy(d->q, qb, (size_t)nq * sizeof(double));
    assert_int_equal(spr_forward(m, d), SPR_OK);
    Snap b1 = snap(m, d);
    memcpy(d->q, qa, (size_t)nq * sizeof(double));
    assert_int_equal(spr_forward(m, d), SPR_OK);
    Snap a2 = snap(m, d);
    printf("  root %-16s A, B, A again: %s\n", spr__root_info[rt].name,
           memcmp(a1.v, fa.v, fa.n * sizeof(double)) || memcmp(b1.v, fb.v, fb.n * sizeof(double)) ||
                   memcmp(a2.v, fa.v, fa.n * sizeof(double))
               ? "DIFFER"
               : "bit for bit a fresh backend's");
    assert_true(fx_maxdiff(fa.v, fb.v, (int)fa.n) > 1e-3); // B is another state
    assert_memory_equal(a1.v, fa.v, fa.n * sizeof(double));
    assert_memory_equal(b1.v, fb.v, fb.n * sizeof(double));
    assert_memory_equal(a2.v, fa.v, fa.n * sizeof(double));
    free(fa.v), free(fb.v), free(a1.v), free(b1.v), free(a2.v);
    free(qa), free(qda), free(qb);
    spr_data_free(d);
    spr_data_free(scratch);
    spr_model_free(m);
    spr_spec_free(s);
  }
}

// The Bullet backend writes Bullet's joint caches and computes the link frames and velocities
// itself (pairs and fours of lanes, an AVX2 clone): they must be the bits Bullet's own code gives
// (updateCacheMultiDof, the articulated-body pass' rot_from_world, compTreeLinkVelocities) on
// the tree of test_root_types under every root type, at random states and along 50 Euler steps;
// a joint position moved behind the caches' back must be caught.
static void test_bullet_own_bits(void** state) {
  (void)state;
  char msg[256];
  for (int rt = 0; rt < SPR__NROOT; rt++) {
    sprSpec* s = tree((sprRootType)rt);
    sprModel* m = compile_as(s, SPR_BACKEND_BULLET, SPR_INTEGRATOR_EULER, 1e-3);
    sprData* d = fx_data(m);
    sprData* scratch = fx_data(m);
    int checked = 0;
    for (int trial = 0; trial < 3; trial++) {
      random_state(m, d, scratch);
      assert_int_equal(spr_forward(m, d), SPR_OK);
      for (int k = 0; k <= 50; k++, checked++) {
        if (k) assert_int_equal(spr_step(m, d), SPR_OK); // its closing evaluation is at the new state
        const int bad = spr__bullet_check(m, d, 0, msg, sizeof msg);
        if (bad)
          fail_msg("root %s, trial %d, step %d: %d values differ: %s", spr__root_info[rt].name, trial, k, bad, msg);
      }
    }
    const int poked = spr__bullet_check(m, d, 1, msg, sizeof msg);
    printf("  root %-16s %d states: bit for bit Bullet's; a joint moved behind the caches: %d values, %s\n",
           spr__root_info[rt].name, checked, poked, msg);
    assert_true(poked > 0);
    assert_non_null(strstr(msg, "m_cachedRotParentToThis of link 0") ? msg : strstr(msg, "m_cachedRVector of link 0"));
    assert_int_equal(spr__bullet_check(m, d, 0, msg, sizeof msg), 0); // the poke is undone
    spr_data_free(d);
    spr_data_free(scratch);
    spr_model_free(m);
    spr_spec_free(s);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_root_types),         cmocka_unit_test(test_planar),
      cmocka_unit_test(test_couplings_paths),    cmocka_unit_test(test_pendulum),
      cmocka_unit_test(test_free_precession),    cmocka_unit_test(test_urdf_corpus),
      cmocka_unit_test(test_bullet_state_cache), cmocka_unit_test(test_bullet_own_bits),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
