/* sprung bench — bench_dense.c: microseconds per semi-implicit Euler step (one evaluation) of
 * the two ways to the armature correction (engine/step.c): sprung's factored mass matrix (CRBA +
 * Cholesky) against one backend pass per armature column (Woodbury), on revolute chains (the
 * CRBA's worst case: depth = nv) and four-limb floating trees, nv and the armature count k
 * varied; "rule" is the path engine/compile.c's cost model picks, whose constants were fitted
 * to this table. The path is forced through the model's private flag, so this links the static
 * library.
 * usage: bench_dense. Timing is a benchmark, never a test. */
#include <math.h>

#include "bench_common.h"
#include "internal.h"
#include "sprung/sprung.h"

// nlimb limbs of len revolute links each off a root body (floating if nlimb > 1, else fixed),
// armature on the first k joints
static sprModel* limbs_ex(int nlimb, int len, int k, int ncoup, sprBackendType be) {
  sprSpec* s = spr_spec_new();
  sprBodyDef b = spr_body_def_default();
  b.name = "root";
  b.mass = 5.0;
  b.inertia[0] = b.inertia[1] = b.inertia[2] = 0.1;
  spr_spec_add_body(s, &b);
  int nj = 0;
  for (int l = 0; l < nlimb; l++)
    for (int i = 0; i < len; i++) {
      char bn[32], jn[32];
      snprintf(bn, sizeof bn, "b%d_%d", l, i);
      snprintf(jn, sizeof jn, "j%d_%d", l, i);
      b.name = bn;
      b.mass = 1.0;
      b.com[2] = -0.1;
      b.inertia[0] = b.inertia[1] = b.inertia[2] = 0.01;
      int id = spr_spec_add_body(s, &b);
      sprJointDef j = spr_joint_def_default();
      j.name = jn;
      j.type = SPR_JOINT_REVOLUTE;
      j.parent = i == 0 ? 0 : id - 1;
      j.child = id;
      j.pos[0] = i == 0 ? 0.1 * cos(2 * M_PI * l / nlimb) : 0.0;
      j.pos[1] = i == 0 ? 0.1 * sin(2 * M_PI * l / nlimb) : 0.0;
      j.pos[2] = i == 0 ? 0.0 : -0.2;
      j.axis[0] = (i % 3) == 0;
      j.axis[1] = (i % 3) == 1;
      j.axis[2] = (i % 3) == 2;
      j.q0 = 0.3;
      j.damping = 0.1;
      j.limited = 0;
      j.armature = nj++ < k ? 0.01 : 0.0;
      spr_spec_add_joint(s, &j);
    }
  sprRootDef r = spr_root_def_default();
  r.type = nlimb > 1 ? SPR_ROOT_FLOATING : SPR_ROOT_FIXED;
  spr_spec_set_root(s, &r);
  sprOptions o = spr_spec_options(s);
  o.timestep = 1e-4;
  o.integrator = SPR_INTEGRATOR_EULER;
  o.gravity[2] = 0; // a floating tree in zero gravity keeps a bounded state for any run length
  o.backend = be;
  spr_spec_set_options(s, &o);
  // couplings: limb l's last joint follows the one before it (a gripper's finger), one limb
  // after another; a chain takes its last ncoup joints, each following its predecessor
  for (int c = 0; c < ncoup; c++) {
    const int l = nlimb > 1 ? c % nlimb : 0, i = nlimb > 1 ? len - 1 - c / nlimb : len - 1 - c;
    if (i < 1) break;
    spr_spec_add_coupling(s, l * len + i, l * len + i - 1, 0.8, 0.0);
  }
  char err[512];
  sprModel* m = spr_compile(s, err, sizeof err);
  spr_spec_free(s);
  if (!m) {
    fprintf(stderr, "bench_dense: %s\n", err);
    exit(1);
  }
  return m;
}

static sprModel* limbs(int nlimb, int len, int k) { return limbs_ex(nlimb, len, k, 0, SPR_BACKEND_BULLET); }

// us per step, the smallest of 5 repeats, with the correction forced to one path
static double us_per_step(sprModel* m, int dense) {
  if (dense >= 0) m->priv->dense_minv = dense; // before spr_data_new: it sizes the dense path's buffers
  char err[512];
  sprData* d = spr_data_new(m, err, sizeof err);
  if (!d) {
    fprintf(stderr, "bench_dense: %s\n", err);
    exit(1);
  }
  const long n = 200000 / m->nv + 200;
  double best = INFINITY;
  for (int r = 0; r < 5; r++) {
    spr_data_reset(m, d);
    double t0 = bench_now();
    for (long i = 0; i < n; i++)
      if (spr_step(m, d) != SPR_OK) {
        fprintf(stderr, "bench_dense: %s\n", d->error);
        exit(1);
      }
    best = fmin(best, 1e6 * (bench_now() - t0) / (double)n);
  }
  spr_data_free(d);
  return best;
}

int main(void) {
  char cpu[256];
  bench_cpu(cpu, sizeof cpu);
  printf("sprung %s, armature correction: factored M (dense) against backend columns, us/step, on %s\n",
         SPRUNG_VERSION_STRING, cpu);
  printf("%-22s %5s %5s %10s %10s %8s %8s\n", "model", "nv", "k", "dense", "columns", "ratio", "rule");
  const int lens[] = {6, 12, 24, 48, 96};
  for (int shape = 0; shape < 2; shape++)
    for (size_t li = 0; li < sizeof lens / sizeof lens[0]; li++) {
      const int nlimb = shape ? 4 : 1, len = shape ? lens[li] / 4 + (lens[li] < 8) : lens[li];
      const int njoint = nlimb * len;
      const int ks[3] = {1, njoint < 6 ? njoint : 6, njoint};
      for (int ki = 0; ki < 3; ki++) {
        if (ki > 0 && ks[ki] == ks[ki - 1]) continue;
        sprModel* m = limbs(nlimb, len, ks[ki]);
        const int rule = m->priv->dense_minv;
        double td = us_per_step(m, 1), tc = us_per_step(m, 0);
        char name[64];
        snprintf(name, sizeof name, shape ? "floating, 4 x %d links" : "chain, %d links", len);
        printf("%-22s %5d %5d %10.2f %10.2f %8.2f %8s\n", name, m->nv, ks[ki], td, tc, td / tc,
               rule ? "dense" : "columns");
        fflush(stdout);
        spr_model_free(m);
      }
    }
  // the joint couplings: follower elimination (the reduced system) against the rows on the
  // path the armature rule picks (factored M, or the backend's columns / native M^-1 passes)
  printf("\njoint couplings: reduced system against the constraint rows, us/step\n");
  printf("%-22s %-7s %5s %5s %9s %10s %10s %8s %8s\n", "model", "backend", "nv", "ncoup", "rows via", "reduced", "rows",
         "ratio", "rule");
  for (int be = 0; be < 2; be++)
    for (int shape = 0; shape < 2; shape++)
      for (size_t li = 0; li < sizeof lens / sizeof lens[0]; li++) {
        const int nlimb = shape ? 4 : 1, len = shape ? lens[li] / 4 + (lens[li] < 8) : lens[li];
        const int ncs[3] = {1, 4, nlimb * len / 3};
        for (int ci = 0; ci < 3; ci++) {
          if (ci > 0 && ncs[ci] <= ncs[ci - 1]) continue;
          sprModel* m = limbs_ex(nlimb, len, 0, ncs[ci], be ? SPR_BACKEND_NATIVE : SPR_BACKEND_BULLET);
          const int rule = m->priv->reduced, dense = m->priv->dense_minv;
          m->priv->reduced = 1;
          const double tr = us_per_step(m, -1);
          m->priv->reduced = 0;
          const double tc = us_per_step(m, -1);
          char name[64];
          snprintf(name, sizeof name, shape ? "floating, 4 x %d links" : "chain, %d links", len);
          printf("%-22s %-7s %5d %5d %9s %10.2f %10.2f %8.2f %8s\n", name, be ? "native" : "bullet", m->nv,
                 m->priv->ncouple,
                 dense ? "factored"
                 : be  ? "passes"
                       : "columns",
                 tr, tc, tr / tc, rule ? "reduced" : "rows");
          fflush(stdout);
          spr_model_free(m);
        }
      }
  return 0;
}
