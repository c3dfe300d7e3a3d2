/* sprung — bench/urdf_public.c: the public URDF corpus (tests/data/urdf-public, or the folder
 * given) loaded by sprung and by MuJoCo (mj_loadXML reads URDF; the copies have no geometry),
 * and, where both load the same moving joints, the dynamics compared: fixed base, gravity only,
 * RK4, dt 1e-4 s, 0.5 s from rest at q_j = 0.3 sin(j + 1) (joint limits, damping, armature, friction loss and contacts
 * off in both). MuJoCo is the independent computation.
 *   urdf_public [--check] [DIR]
 * --check: exit 1 unless sprung loads at least as many files as MuJoCo and at least 10 files
 * agree to 1e-6 rad (the ctest `urdf_public_mujoco`, label bench). */
#include <dirent.h>
#include <math.h>
#include <mujoco/mujoco.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sprung/sprung.h"

static int g_mjwarn;
static void mj_warn(const char* msg) {
  (void)msg;
  g_mjwarn++;
}
static void quiet(sprLogLevel level, const char* msg, void* user) { (void)level, (void)msg, (void)user; }

static int cmp(const void* a, const void* b) { return strcmp(*(char* const*)a, *(char* const*)b); }

// largest |q_sprung - q_mujoco| over the run for the joints both have; -1 if not comparable
static double compare(const char* path, sprModel* sm, mjModel* mm, int* ndof, double* moved) {
  *ndof = 0;
  *moved = 0;
  mm->opt.integrator = mjINT_RK4;
  mm->opt.timestep = 1e-4;
  mm->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_LIMIT | mjDSBL_EQUALITY | mjDSBL_FRICTIONLOSS;
  for (int i = 0; i < mm->nv; i++) mm->dof_damping[i] = mm->dof_armature[i] = mm->dof_frictionloss[i] = 0;
  for (int j = 0; j < mm->njnt; j++) mm->jnt_stiffness[j] = 0;
  // the same moving joints, by name, all hinge or slide, fixed base
  if (mm->nq != mm->nv || sm->nv != mm->nv || sm->root_type != SPR_ROOT_FIXED) return -1;
  int* map = malloc((size_t)mm->njnt * sizeof(int));
  for (int j = 0; j < mm->njnt; j++) {
    const char* nm = mj_id2name(mm, mjOBJ_JOINT, j);
    int sj = nm ? spr_joint_id(sm, nm) : -1;
    if (sj < 0 || mm->jnt_type[j] == mjJNT_FREE || mm->jnt_type[j] == mjJNT_BALL || sm->jnt_nv[sj] != 1) {
      free(map);
      return -1;
    }
    map[j] = sj;
  }
  char err[512];
  sprData* d = spr_data_new(sm, err, sizeof err);
  mjData* md = mj_makeData(mm);
  if (!d || !md) {
    fprintf(stderr, "%s: %s\n", path, d ? "mj_makeData failed" : err);
    spr_data_free(d);
    if (md) mj_deleteData(md);
    free(map);
    return -1;
  }
  // the same posture away from any equilibrium: q_j = 0.3 sin(j + 1) (rad or m), at rest
  for (int j = 0; j < mm->njnt; j++) {
    double q = 0.3 * sin(j + 1.0);
    d->q[sm->jnt_qadr[map[j]]] = q;
    md->qpos[mm->jnt_qposadr[j]] = q;
  }
  double worst = 0;
  for (int k = 0; k < 5000; k++) {
    if (spr_step(sm, d) != SPR_OK) {
      worst = INFINITY;
      break;
    }
    mj_step(mm, md);
    for (int j = 0; j < mm->njnt; j++) {
      double e = fabs(d->q[sm->jnt_qadr[map[j]]] - md->qpos[mm->jnt_qposadr[j]]);
      if (!(e <= worst)) worst = e;
      double mv = fabs(md->qpos[mm->jnt_qposadr[j]] - 0.3 * sin(j + 1.0));
      if (mv > *moved) *moved = mv;
    }
  }
  *ndof = mm->nv;
  spr_data_free(d);
  mj_deleteData(md);
  free(map);
  return worst;
}

int main(int argc, char** argv) {
  int check = 0;
  const char* dir = SPRUNG_SOURCE_DIR "/tests/data/urdf-public";
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--check") == 0)
      check = 1;
    else
      dir = argv[i];
  }
  mju_user_warning = mj_warn;
  spr_set_log(quiet, NULL);
  DIR* dp = opendir(dir);
  if (!dp) {
    fprintf(stderr, "urdf_public: cannot open %s\n", dir);
    return 2;
  }
  char* names[512];
  int n = 0;
  struct dirent* de;
  while ((de = readdir(dp)) && n < 512) {
    size_t l = strlen(de->d_name);
    if (l > 5 && strcmp(de->d_name + l - 5, ".urdf") == 0) names[n++] = strdup(de->d_name);
  }
  closedir(dp);
  qsort(names, (size_t)n, sizeof names[0], cmp);
  int n_spr = 0, n_default = 0, n_mj = 0, n_both = 0, n_cmp = 0, n_agree = 0;
  double worst_all = 0;
  printf("%-48s %-7s %-7s %5s %12s %10s\n", "file", "sprung", "mujoco", "dofs", "max |dq|", "moved");
  for (int i = 0; i < n; i++) {
    char path[2048], err[1024] = "", mjerr[1000] = "";
    snprintf(path, sizeof path, "%s/%s", dir, names[i]);
    sprUrdfOptions o = spr_urdf_options_default();
    o.no_meshes = 1;
    // as published and repaired by default (counted), but compared under strict: a repaired
    // inertia is not the one MuJoCo integrates, and contact stays as the file declares it
    sprSpec* s = spr_urdf_load_opt(path, &o, err, sizeof err);
    n_default += s != NULL;
    spr_spec_free(s);
    o.strict = 1;
    o.contact = SPR_URDF_CONTACT_POINTS;
    s = spr_urdf_load_opt(path, &o, err, sizeof err);
    sprModel* sm = NULL;
    if (s) {
      sprOptions opt = spr_spec_options(s);
      opt.integrator = SPR_INTEGRATOR_RK4;
      opt.timestep = 1e-4;
      spr_spec_set_options(s, &opt);
      for (int j = 0; j < spr_spec_joint_count(s); j++) {
        sprJointDef* jd = spr_spec_joint(s, j);
        jd->limited = 0;
        jd->damping = jd->stiffness = jd->armature = 0;
      }
      sm = spr_compile(s, err, sizeof err);
      spr_spec_free(s);
    }
    mjModel* mm = mj_loadXML(path, NULL, mjerr, sizeof mjerr);
    n_spr += sm != NULL;
    n_mj += mm != NULL;
    double e = -1, moved = 0;
    int ndof = 0;
    if (sm && mm) {
      n_both++;
      e = spr_model_coupling_count(sm) == 0 ? compare(path, sm, mm, &ndof, &moved) : -1; // MuJoCo's equalities are off
    }
    char res[32] = "-";
    if (e >= 0 && moved < 1e-3) e = -1; // nothing moved: no comparison
    if (e >= 0) {
      n_cmp++;
      n_agree += e <= 1e-6;
      if (e > worst_all) worst_all = e;
      snprintf(res, sizeof res, "%.3g", e);
    }
    printf("%-48s %-7s %-7s %5d %12s %10.3g\n", names[i], sm ? "ok" : "FAIL", mm ? "ok" : "FAIL", ndof, res, moved);
    if (!sm) printf("    sprung: %.200s\n", err);
    if (!mm) {
      for (char* c = mjerr; *c; c++)
        if (*c == '\n') *c = ' ';
      printf("    mujoco: %.200s\n", mjerr);
    }
    if (sm) spr_model_free(sm);
    if (mm) mj_deleteModel(mm);
    free(names[i]);
  }
  printf(
      "\n%d files: sprung loads %d as published (%d under --strict), MuJoCo %s loads %d, both %d; dynamics "
      "compared on %d, %d agree to 1e-6 rad (worst %.3g rad)\n",
      n, n_default, n_spr, mj_versionString(), n_mj, n_both, n_cmp, n_agree, worst_all);
  if (check && (n_spr < n_mj || n_agree < 10 || n_agree < n_cmp)) {
    fprintf(stderr,
            "urdf_public: FAILED (need sprung >= MuJoCo loads and >= 10 agreeing files, all compared agreeing)\n");
    return 1;
  }
  return 0;
}
