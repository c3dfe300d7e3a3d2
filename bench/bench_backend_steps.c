/* sprung bench — bench_backend_steps.c: CPU time per spr_step of URDF robots, for comparing two
 * builds of the library (e.g. issue 27's "today", 1a51e94^, against main) on the same files.
 *
 * The model is bench_mujoco.c's robot_model(): the file's root (fixed, as MuJoCo's URDF import),
 * no ground, limits, damping and springs off, dt = 1e-4 s. Only API present since a4489b3 is
 * used (the parser by either name, BENCH_URDF_PARSE); a tree without sprOptions.backend (no
 * SPR_BACKENDS_LIST) has Bullet only, so the backend is set only where the field exists.
 * Steps per rep as bench_mujoco (3e5 / (nbody + 10), a quarter for RK4, times --scale) after a
 * quarter-rep warm-up; time is the thread's CPU time (CLOCK_THREAD_CPUTIME_ID). One line per
 * robot and integrator: median, min and max over the reps, and |q| after the last rep (equal in
 * two builds that step the same model the same way).
 *
 * build by hand against a tree T (built with cmake into T/build):
 *   gcc -O2 -std=c11 -D_GNU_SOURCE -I T/include -I T/build/include -I bench bench/bench_backend_steps.c \
 *       -L T/build/lib -Wl,-rpath,T/build/lib -lsprung -lm -o /tmp/bq/X
 *   (a tree before e2522d9, such as 1a51e94^, also needs -DBENCH_URDF_PARSE=spr_urdf_parse_ex)
 * usage: bench_backend_steps [--reps N] [--integrator euler|rk4|both] [--backend bullet|native]
 *                            [--scale F] FILE.urdf...
 * Timing is a benchmark, never a test. */
#include <math.h>

#include "bench_common.h"
#include "sprung/sprung.h"

// the URDF parser with options: spr_urdf_parse_opt since e2522d9, spr_urdf_parse_ex before (same arguments)
#ifndef BENCH_URDF_PARSE
#define BENCH_URDF_PARSE spr_urdf_parse_opt
#endif

static void quiet_log(sprLogLevel level, const char* msg, void* user) { (void)level, (void)msg, (void)user; }

static sprModel* robot_model(const char* xml, const char* path, int native, sprIntegrator in, char* err, size_t errsz) {
  sprUrdfOptions uo = spr_urdf_options_default();
  sprSpec* s = BENCH_URDF_PARSE(xml, strlen(xml), path, &uo, err, errsz);
  if (!s) {
    uo.fix_inertia = 1;
    s = BENCH_URDF_PARSE(xml, strlen(xml), path, &uo, err, errsz);
  }
  if (!s) return NULL;
  spr_spec_set_ground_plane(s, 0);
  for (int j = 0; j < spr_spec_joint_count(s); j++) {
    sprJointDef* jd = spr_spec_joint(s, j);
    jd->limited = 0;
    jd->damping = jd->stiffness = 0;
  }
  sprOptions o = spr_spec_options(s);
  o.timestep = 1e-4;
  o.integrator = in;
#ifdef SPR_BACKENDS_LIST
  o.backend = native ? SPR_BACKEND_NATIVE : SPR_BACKEND_BULLET;
#else
  if (native) {
    snprintf(err, errsz, "this library has no native backend");
    spr_spec_free(s);
    return NULL;
  }
#endif
  spr_spec_set_options(s, &o);
  sprModel* m = spr_compile(s, err, errsz);
  spr_spec_free(s);
  return m;
}

// CPU seconds per step of n steps from the reset state; -1 on a step error
static double time_steps(const sprModel* m, sprData* d, long n) {
  spr_data_reset(m, d);
  double t0 = bench_cpu_now();
  for (long k = 0; k < n; k++)
    if (spr_step(m, d) != SPR_OK) return -1;
  return (bench_cpu_now() - t0) / (double)n;
}

int main(int argc, char** argv) {
  int reps = 5, native = 0, ins[2] = {SPR_INTEGRATOR_EULER, SPR_INTEGRATOR_RK4}, nin = 2;
  double scale = 1;
  int first = 1;
  for (; first < argc && strncmp(argv[first], "--", 2) == 0; first++) {
    const char* a = argv[first];
    const char* v = first + 1 < argc ? argv[first + 1] : "";
    if (strcmp(a, "--reps") == 0)
      reps = atoi(v);
    else if (strcmp(a, "--scale") == 0)
      scale = atof(v);
    else if (strcmp(a, "--backend") == 0)
      native = strcmp(v, "native") == 0;
    else if (strcmp(a, "--integrator") == 0) {
      nin = strcmp(v, "both") == 0 ? 2 : 1;
      if (strcmp(v, "rk4") == 0) ins[0] = SPR_INTEGRATOR_RK4;
    } else {
      fprintf(stderr, "bench_backend_steps: unknown option %s\n", a);
      return 2;
    }
    first++;
  }
  if (reps < 1 || reps > 64 || scale <= 0 || first >= argc) {
    fprintf(stderr,
            "usage: bench_backend_steps [--reps N<=64] [--integrator euler|rk4|both] [--backend bullet|native] "
            "[--scale F] FILE.urdf...\n");
    return 2;
  }
  spr_set_log(quiet_log, NULL); // missing meshes and the loader's assumptions, once per load
  printf("# sprung %s, backend %s\n", spr_version_string(), native ? "native" : "bullet");
  printf("# %-24s %-6s %4s %5s %7s %10s %10s %10s %14s\n", "robot", "integ", "nv", "nbody", "steps", "med_us", "min_us",
         "max_us", "|q|_end");
  int rc = 0;
  for (int i = first; i < argc; i++) {
    char* xml = bench_read_file(argv[i]);
    if (!xml) {
      fprintf(stderr, "bench_backend_steps: %s: cannot read\n", argv[i]);
      rc = 1;
      continue;
    }
    const char* base = strrchr(argv[i], '/');
    base = base ? base + 1 : argv[i];
    const size_t bl = strlen(base);
    const int nl = (int)(bl > 5 && strcmp(base + bl - 5, ".urdf") == 0 ? bl - 5 : bl);
    for (int k = 0; k < nin; k++) {
      const sprIntegrator in = (sprIntegrator)ins[k];
      char err[1024];
      sprModel* m = robot_model(xml, argv[i], native, in, err, sizeof err);
      sprData* d = m ? spr_data_new(m, err, sizeof err) : NULL;
      if (!d) {
        fprintf(stderr, "bench_backend_steps: %s: %s\n", argv[i], err);
        spr_model_free(m);
        rc = 1;
        continue;
      }
      long n = (long)(scale * 3e5 / (m->nbody + 10) / (in == SPR_INTEGRATOR_RK4 ? 4 : 1));
      if (n < 200) n = 200;
      double t[64];
      int ok = time_steps(m, d, n / 4 + 1) >= 0; // warm-up
      for (int r = 0; ok && r < reps; r++) ok = (t[r] = 1e6 * time_steps(m, d, n)) >= 0;
      if (!ok) {
        fprintf(stderr, "bench_backend_steps: %s: step: %s\n", argv[i], d->error);
        rc = 1;
      } else {
        double qn = 0, med, lo, hi;
        for (int j = 0; j < m->nq; j++) qn += d->q[j] * d->q[j];
        bench_stats(t, reps, &med, &lo, &hi);
        printf("  %-24.*s %-6s %4d %5d %7ld %10.3f %10.3f %10.3f %14.9f\n", nl, base,
               in == SPR_INTEGRATOR_RK4 ? "rk4" : "euler", m->nv, m->nbody, n, med, lo, hi, sqrt(qn));
      }
      fflush(stdout);
      spr_data_free(d);
      spr_model_free(m);
    }
    free(xml);
  }
  return rc;
}
