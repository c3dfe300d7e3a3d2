/* labels: unit -- sprung tests, test_crba.c: the composite rigid-body mass matrix (engine/rbd.c)
 * and the factored-mass-matrix path of the armature and prescribed corrections (engine/step.c),
 * each against an independent computation: spr_mass_matrix (nv Newton-Euler passes) and the
 * backend's articulated-body columns of M^-1. */
#include <stdlib.h>

#include "fixtures.h"
#include "internal.h"

// A branched tree: two legs off a pelvis, revolute joints on tilted axes, two prismatic joints
// (one mid-leg, one at a leaf), a fixed joint carrying a mass and armature on four DOFs.
static sprSpec* tree_spec(sprRootType root) {
  sprSpec* s = spr_spec_new();
  const char* names[9] = {"pelvis", "thigh_l", "shank_l", "foot_l", "thigh_r", "shank_r", "foot_r", "pack", "toe_r"};
  const int parent[9] = {-1, 0, 1, 2, 0, 4, 5, 0, 6};
  const sprJointType type[9] = {0,
                                SPR_JOINT_REVOLUTE,
                                SPR_JOINT_PRISMATIC,
                                SPR_JOINT_REVOLUTE,
                                SPR_JOINT_REVOLUTE,
                                SPR_JOINT_REVOLUTE,
                                SPR_JOINT_REVOLUTE,
                                SPR_JOINT_FIXED,
                                SPR_JOINT_PRISMATIC};
  const double armature[9] = {0, 0.05, 0, 0.02, 0, 0.3, 0, 0, 0.7};
  uint64_t seed = 2024;
  for (int i = 0; i < 9; i++) {
    sprBodyDef b = fx_body(names[i], 1.0 + 2.0 * fabs(fx_rand(&seed)), 0.05 * fx_rand(&seed), 0.03 * fx_rand(&seed),
                           -0.15 + 0.05 * fx_rand(&seed), 0);
    b.inertia[0] = 0.02 + 0.01 * fabs(fx_rand(&seed));
    b.inertia[1] = 0.03 + 0.01 * fabs(fx_rand(&seed));
    b.inertia[2] = 0.04;
    b.inertia[3] = 0.004 * fx_rand(&seed);
    b.inertia[4] = 0.003 * fx_rand(&seed);
    b.inertia[5] = 0.002 * fx_rand(&seed);
    assert_int_not_equal(spr_spec_add_body(s, &b), SPR_NONE);
  }
  for (int i = 1; i < 9; i++) {
    sprJointDef j = spr_joint_def_default();
    char nm[32];
    snprintf(nm, sizeof nm, "j_%s", names[i]);
    j.name = nm;
    j.type = type[i];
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
    j.armature = armature[i];
    j.limited = 0;
    assert_int_not_equal(spr_spec_add_joint(s, &j), SPR_NONE);
  }
  sprRootDef r = spr_root_def_default();
  r.type = root;
  r.pos[0] = 3.0; // away from the world origin: the recursion's moments are about body origins
  r.pos[2] = 1.0;
  r.rpy[0] = 0.1;
  r.axis[0] = 0.2;
  spr_spec_set_root(s, &r);
  return s;
}

static sprModel* tree(sprRootType root) {
  sprSpec* s = tree_spec(root);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  return m;
}

static const sprRootType kRoots[5] = {SPR_ROOT_FIXED, SPR_ROOT_SLIDER, SPR_ROOT_PLANAR_XZ, SPR_ROOT_PLANAR_XZ_PITCH,
                                      SPR_ROOT_FLOATING};

static void random_state(const sprModel* m, sprData* d, uint64_t* seed) {
  for (int k = 0; k < m->nq; k++) d->q[k] = m->q0[k] + 0.8 * fx_rand(seed);
  if (m->root_type == SPR_ROOT_FLOATING) {
    double* qq = d->q + 3;
    for (int k = 0; k < 4; k++) qq[k] = fx_rand(seed);
    double n = sqrt(qq[0] * qq[0] + qq[1] * qq[1] + qq[2] * qq[2] + qq[3] * qq[3]);
    for (int k = 0; k < 4; k++) qq[k] /= n;
  }
  for (int k = 0; k < m->nv; k++) {
    d->qd[k] = 2.0 * fx_rand(seed);
    d->qfrc_applied[k] = 5.0 * fx_rand(seed);
  }
}

static double max_diag(const double* M, int nv) {
  double dmax = 0;
  for (int i = 0; i < nv; i++) dmax = fmax(dmax, fabs(M[i * nv + i]));
  return dmax;
}

// CRBA against spr_mass_matrix (nv RNEA passes with unit accelerations, minus the armature it
// adds): every entry to 1e-12 of the largest diagonal entry, and CRBA exactly symmetric; from q
// and from the backend's body poses alike.
static void test_crba_matches_rnea(void** state) {
  (void)state;
  for (int ri = 0; ri < 5; ri++) {
    sprModel* m = tree(kRoots[ri]);
    sprData* d = fx_data(m);
    const int nv = m->nv;
    assert_true(m->priv->narm == 4 && m->priv->dense_minv);
    double* M = calloc((size_t)nv * nv, sizeof(double));
    double* Mc = calloc((size_t)nv * nv, sizeof(double));
    double* Mp = calloc((size_t)nv * nv, sizeof(double));
    double* work = calloc(spr__rnea_work_size(m), sizeof(double));
    uint64_t seed = 5 + (uint64_t)ri;
    double worst = 0;
    for (int trial = 0; trial < 20; trial++) {
      random_state(m, d, &seed);
      assert_int_equal(spr_forward(m, d), SPR_OK);
      assert_int_equal(spr_mass_matrix(m, d, M), SPR_OK);
      for (int k = 0; k < nv; k++) M[k * nv + k] -= m->dof_armature[k];
      spr__crba(m, d->q, Mc, work);
      const double dmax = max_diag(M, nv);
      // from the backend's evaluated poses (what the step uses): the same matrix
      spr__crba_poses(m, d->body_xpos, d->body_xrot, Mp, work);
      for (int i = 0; i < nv * nv; i++)
        if (!(fabs(Mp[i] - Mc[i]) <= 1e-12 * dmax))
          fail_msg("root type %d: CRBA from poses [%d] = %.17g, from q %.17g", (int)kRoots[ri], i, Mp[i], Mc[i]);
      for (int i = 0; i < nv; i++)
        for (int j = 0; j < nv; j++) {
          assert_true(Mc[i * nv + j] == Mc[j * nv + i]);
          const double e = fabs(Mc[i * nv + j] - M[i * nv + j]) / dmax;
          if (!(e <= 1e-12))
            fail_msg("root type %d: CRBA M[%d][%d] = %.17g, RNEA %.17g (relative %.3g)", (int)kRoots[ri], i, j,
                     Mc[i * nv + j], M[i * nv + j], e);
          worst = fmax(worst, e);
        }
    }
    print_message("root type %d (nv %d): CRBA - RNEA mass matrix <= %.2g of max M_ii over 20 states\n", (int)kRoots[ri],
                  nv, worst);
    free(work);
    free(M);
    free(Mc);
    free(Mp);
    spr_data_free(d);
    spr_model_free(m);
  }
}

// spr__mass_diag (the same recursion, diagonal only, armature included) is the CRBA's diagonal
static void test_mass_diag_is_crba_diagonal(void** state) {
  (void)state;
  for (int ri = 0; ri < 5; ri++) {
    sprModel* m = tree(kRoots[ri]);
    const int nv = m->nv;
    double* M = calloc((size_t)nv * nv, sizeof(double));
    double* Md = calloc((size_t)nv, sizeof(double));
    double* work = calloc(spr__rnea_work_size(m), sizeof(double));
    spr__crba(m, m->q0, M, work);
    assert_int_equal(spr__mass_diag(m, m->q0, Md), 0);
    for (int k = 0; k < nv; k++) assert_near(Md[k], M[k * nv + k] + m->dof_armature[k], 1e-14 * fabs(Md[k]));
    free(work);
    free(M);
    free(Md);
    spr_model_free(m);
  }
}

// The evaluation's accelerations with armature solve (M0 + A) qdd = tau - bias (spr_mass_matrix
// includes A, spr_bias_forces is Newton-Euler); the factored path's columns of (M0 + A)^-1 equal
// the backend's articulated-body columns corrected by Woodbury (the fallback path, forced by
// marking the factor stale).
static void test_dense_armature_and_columns(void** state) {
  (void)state;
  for (int ri = 0; ri < 5; ri++) {
    sprModel* m = tree(kRoots[ri]);
    sprData* d = fx_data(m);
    const int nv = m->nv;
    double* M = calloc((size_t)nv * nv, sizeof(double));
    double* b = calloc((size_t)nv, sizeof(double));
    double* c1 = calloc((size_t)nv, sizeof(double));
    double* c2 = calloc((size_t)nv, sizeof(double));
    uint64_t seed = 77 + (uint64_t)ri;
    double worst_res = 0, worst_col = 0;
    for (int trial = 0; trial < 10; trial++) {
      random_state(m, d, &seed);
      assert_int_equal(spr_forward(m, d), SPR_OK);
      assert_true(d->priv->mfac_valid);
      assert_int_equal(spr_mass_matrix(m, d, M), SPR_OK);
      assert_int_equal(spr_bias_forces(m, d, b), SPR_OK);
      double scale = 0;
      for (int i = 0; i < nv; i++) scale = fmax(scale, fabs(d->qfrc_applied[i] - b[i]));
      for (int i = 0; i < nv; i++) {
        double r = b[i] - d->qfrc_applied[i];
        for (int j = 0; j < nv; j++) r += M[i * nv + j] * d->qdd[j];
        worst_res = fmax(worst_res, fabs(r) / scale);
        if (!(fabs(r) <= 1e-11 * scale))
          fail_msg("root type %d: (M + A) qdd - (tau - bias) [%d] = %.3g", (int)kRoots[ri], i, r);
      }
      for (int k = 0; k < nv; k++) {
        d->priv->mfac_valid = 1;
        assert_int_equal(spr__minv_column(m, d, k, c1), 0);
        d->priv->mfac_valid = 0;
        assert_int_equal(spr__minv_column(m, d, k, c2), 0);
        double cmax = 0;
        for (int i = 0; i < nv; i++) cmax = fmax(cmax, fabs(c2[i]));
        for (int i = 0; i < nv; i++) {
          const double e = fabs(c1[i] - c2[i]) / cmax;
          worst_col = fmax(worst_col, e);
          if (!(e <= 1e-11))
            fail_msg("root type %d: column %d of (M0 + A)^-1 [%d]: factored %.17g, backend %.17g", (int)kRoots[ri], k,
                     i, c1[i], c2[i]);
        }
      }
      d->priv->mfac_valid = 1;
    }
    print_message(
        "root type %d: |(M + A) qdd - (tau - bias)| <= %.2g, factored vs backend (M0 + A)^-1 columns <= %.2g "
        "(relative)\n",
        (int)kRoots[ri], worst_res, worst_col);
    free(M);
    free(b);
    free(c1);
    free(c2);
    spr_data_free(d);
    spr_model_free(m);
  }
}

// prescribed motion on the dense path: a sinusoid on two joints (one revolute, one prismatic)
static void presc_sine(double t, void* user, double* q, double* qd, double* qdd) {
  const double w = *(const double*)user;
  *q = 0.2 * sin(w * t);
  *qd = 0.2 * w * cos(w * t);
  *qdd = -0.2 * w * w * sin(w * t);
}

// With prescribed joints the accelerations solve (M + A) qdd = tau - bias + qfrc_prescribed,
// qfrc_prescribed is zero off the prescribed DOFs and their accelerations are the prescribed ones.
static void test_dense_prescribed(void** state) {
  (void)state;
  static double w1 = 3.0, w2 = 5.0;
  for (int ri = 0; ri < 5; ri++) {
    sprSpec* s = tree_spec(kRoots[ri]);
    assert_int_equal(spr_spec_set_prescribed(s, spr_spec_find_joint(s, "j_shank_r"), presc_sine, &w1), SPR_OK);
    assert_int_equal(spr_spec_set_prescribed(s, spr_spec_find_joint(s, "j_shank_l"), presc_sine, &w2), SPR_OK);
    sprModel* m = fx_compile(s);
    spr_spec_free(s);
    assert_true(m->priv->npresc == 2 && m->priv->dense_minv);
    sprData* d = fx_data(m);
    const int nv = m->nv;
    double* M = calloc((size_t)nv * nv, sizeof(double));
    double* b = calloc((size_t)nv, sizeof(double));
    uint64_t seed = 31 + (uint64_t)ri;
    for (int trial = 0; trial < 10; trial++) {
      random_state(m, d, &seed);
      d->time = 0.1 * trial;
      assert_int_equal(spr_forward(m, d), SPR_OK);
      assert_int_equal(spr_mass_matrix(m, d, M), SPR_OK);
      assert_int_equal(spr_bias_forces(m, d, b), SPR_OK);
      double scale = 0;
      for (int i = 0; i < nv; i++) scale = fmax(scale, fabs(d->qfrc_applied[i] + d->qfrc_prescribed[i] - b[i]));
      for (int i = 0; i < nv; i++) {
        double r = b[i] - d->qfrc_applied[i] - d->qfrc_prescribed[i];
        for (int j = 0; j < nv; j++) r += M[i * nv + j] * d->qdd[j];
        if (!(fabs(r) <= 1e-11 * scale)) fail_msg("root type %d: residual [%d] = %.3g", (int)kRoots[ri], i, r);
      }
      for (int k = 0; k < m->priv->npresc; k++) {
        const int dof = m->priv->presc_dof[k];
        const double wk = strcmp(m->jnt_name[m->dof_joint[dof]], "j_shank_r") == 0 ? w1 : w2;
        assert_near(d->qdd[dof], -0.2 * wk * wk * sin(wk * d->time), 1e-10);
      }
      int nonzero = 0;
      for (int i = 0; i < nv; i++) nonzero += d->qfrc_prescribed[i] != 0;
      assert_true(nonzero <= 2);
    }
    free(M);
    free(b);
    spr_data_free(d);
    spr_model_free(m);
  }
}

// the path choice (engine/compile.c): neither armature nor prescribed DOFs, or a single one
// (its backend column is cheaper than a CRBA), keep the backend path; the factor is never made
static void test_path_choice(void** state) {
  (void)state;
  for (int narm = 0; narm < 2; narm++) {
    sprSpec* s = tree_spec(SPR_ROOT_FLOATING);
    for (int j = 0; j < spr_spec_joint_count(s); j++) spr_spec_joint(s, j)->armature = 0;
    if (narm) spr_spec_joint(s, 2)->armature = 0.1;
    sprModel* m = fx_compile(s);
    spr_spec_free(s);
    assert_int_equal(m->priv->narm, narm);
    assert_false(m->priv->dense_minv);
    sprData* d = fx_data(m);
    assert_int_equal(spr_step(m, d), SPR_OK);
    assert_false(d->priv->mfac_valid);
    spr_data_free(d);
    spr_model_free(m);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_crba_matches_rnea),
      cmocka_unit_test(test_mass_diag_is_crba_diagonal),
      cmocka_unit_test(test_dense_armature_and_columns),
      cmocka_unit_test(test_dense_prescribed),
      cmocka_unit_test(test_path_choice),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
