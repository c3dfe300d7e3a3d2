/* labels: unit -- sprung tests, test_crba.c: the composite rigid-body mass matrix (engine/rbd.c)
 * against an independent computation: spr_mass_matrix (nv Newton-Euler passes). */
#include <stdlib.h>

#include "fixtures.h"
#include "internal.h"

// A branched tree: two legs off a pelvis, revolute joints on tilted axes, two prismatic joints
// (one mid-leg, one at a leaf), a fixed joint carrying a mass and armature on four DOFs.
static sprSpec* tree_spec(sprRootType root) {
  sprSpec* s = spr_spec_new();
  const char* names[9] = {"pelvis", "thigh_l", "shank_l", "foot_l", "thigh_r", "shank_r", "foot_r", "pack", "toe_r"};
  const int parent[9] = {-1, 0, 1, 2, 0, 4, 5, 0, 6};
  const sprJointType type[9] = {0, SPR_JOINT_REVOLUTE, SPR_JOINT_PRISMATIC, SPR_JOINT_REVOLUTE, SPR_JOINT_REVOLUTE,
                                SPR_JOINT_REVOLUTE, SPR_JOINT_REVOLUTE, SPR_JOINT_FIXED, SPR_JOINT_PRISMATIC};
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
// adds): every entry to 1e-12 of the largest diagonal entry, and CRBA exactly symmetric.
static void test_crba_matches_rnea(void** state) {
  (void)state;
  for (int ri = 0; ri < 5; ri++) {
    sprModel* m = tree(kRoots[ri]);
    sprData* d = fx_data(m);
    const int nv = m->nv;
    assert_int_equal(m->priv->narm, 4);
    double* M = calloc((size_t)nv * nv, sizeof(double));
    double* Mc = calloc((size_t)nv * nv, sizeof(double));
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

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_crba_matches_rnea),
      cmocka_unit_test(test_mass_diag_is_crba_diagonal),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
