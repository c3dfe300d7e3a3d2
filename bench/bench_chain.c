/* sprung bench — bench_chain.c: microseconds per step of the 7-DOF chain (slider root and two
 * 3-joint legs) at dt = 1e-4, without and with ground contact, for both integrators and both
 * backends; then the scaling of serial chains of 10 ... 10,000 revolute links (Euler, no
 * contact): set-up time (spr_compile + spr_data_new), time per step and the peak resident
 * memory of a process that builds the model and takes 10 steps, each size in its own forked
 * process so that every peak is its own.
 * usage: bench_chain [SOURCE_DIR] [--json] [--max-links N]. Timing is a benchmark, never a test. */
#include <math.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench_common.h"
#include "sprung/robots/register.h"
#include "sprung/sprung.h"

static double time_steps(const sprModel* m, sprData* d, long n) {
  double t0 = bench_now();
  for (long k = 0; k < n; k++)
    if (spr_step(m, d) != SPR_OK) {
      fprintf(stderr, "bench_chain: %s\n", d->error);
      exit(1);
    }
  return (bench_now() - t0) / (double)n;
}

// a serial chain of n revolute links (5 cm, 0.2 kg, axes alternating x and y) on a fixed base
static sprSpec* chain_spec(int n, sprBackendType be) {
  sprSpec* s = spr_spec_new();
  sprBodyDef b = spr_body_def_default();
  char name[32];
  b.name = "base";
  b.mass = 1;
  b.inertia[0] = b.inertia[1] = b.inertia[2] = 1e-3;
  spr_spec_add_body(s, &b);
  for (int i = 1; i <= n; i++) {
    snprintf(name, sizeof name, "l%d", i);
    b.name = name;
    b.mass = 0.2;
    b.com[2] = -0.025;
    b.inertia[0] = b.inertia[1] = 0.2 * (0.01 * 0.01 + 0.05 * 0.05) / 12;
    b.inertia[2] = 0.2 * 2 * 0.01 * 0.01 / 12;
    spr_spec_add_body(s, &b);
    sprJointDef j = spr_joint_def_default();
    snprintf(name, sizeof name, "j%d", i);
    j.name = name;
    j.parent = i - 1;
    j.child = i;
    j.pos[2] = i == 1 ? 0 : -0.05;
    j.axis[0] = i % 2;
    j.axis[1] = 1 - i % 2;
    j.axis[2] = 0;
    j.q0 = 0.01;
    spr_spec_add_joint(s, &j);
  }
  sprOptions o = spr_spec_options(s);
  o.timestep = 1e-5;
  o.integrator = SPR_INTEGRATOR_EULER;
  o.backend = be;
  spr_spec_set_options(s, &o);
  spr_spec_set_ground_plane(s, 0);
  return s;
}

// one size in a forked child: set-up s, us/step, peak RSS MB through a pipe
static int chain_row(int n, sprBackendType be, double out[3]) {
  int fd[2];
  if (pipe(fd)) return -1;
  pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    char err[512];
    double res[3] = {NAN, NAN, NAN};
    double t0 = bench_now();
    sprSpec* s = chain_spec(n, be);
    sprModel* m = spr_compile(s, err, sizeof err);
    spr_spec_free(s);
    sprData* d = m ? spr_data_new(m, err, sizeof err) : NULL;
    double t1 = bench_now();
    if (d) {
      long steps = 10;
      double t2 = bench_now();
      for (long k = 0; k < steps; k++) spr_step(m, d);
      double t3 = bench_now();
      res[0] = t1 - t0 + (t3 - t2); // set-up and the first 10 steps
      long more = (long)(2e5 / n) + 10;
      t2 = bench_now();
      for (long k = 0; k < more; k++) spr_step(m, d);
      res[1] = 1e6 * (bench_now() - t2) / (double)more;
      struct rusage ru;
      getrusage(RUSAGE_SELF, &ru);
      res[2] = ru.ru_maxrss / 1024.0;
    } else {
      fprintf(stderr, "bench_chain: %d links: %s\n", n, err);
    }
    if (write(fd[1], res, sizeof res) != (ssize_t)sizeof res) _exit(1);
    _exit(0);
  }
  close(fd[1]);
  ssize_t got = read(fd[0], out, 3 * sizeof(double));
  close(fd[0]);
  int st;
  waitpid(pid, &st, 0);
  return got == (ssize_t)(3 * sizeof(double)) ? 0 : -1;
}

static void chain_scaling(int json, int max_links) {
  static const int sizes[] = {10, 30, 100, 300, 1000, 3000, 10000};
  if (json)
    printf(",\"chain_scaling\":[");
  else
    printf(
        "\nSerial chains, fixed base, Euler, no contact: set-up (compile + data) + 10 steps, us/step, peak RSS\n"
        "  %6s  %-10s %14s %12s %12s %12s\n",
        "links", "backend", "setup+10 s", "us/step", "us/link", "peak MB");
  int first = 1;
  for (int k = 0; k < (int)(sizeof sizes / sizeof sizes[0]); k++) {
    if (sizes[k] > max_links) break;
    for (int be = 1; be >= 0; be--) {
      // Bullet's finalizeMultiDof sizes scratch with dofCount^2 doubles: 800 MB at 10,000 links
      double r[3];
      if (chain_row(sizes[k], (sprBackendType)be, r)) continue;
      if (json)
        printf(
            "%s{\"links\":%d,\"backend\":\"%s\",\"setup_plus_10_steps_s\":%.4f,\"us_per_step\":%.3f,\"peak_rss_mb\":%."
            "1f}",
            first ? "" : ",", sizes[k], spr_backend_name((sprBackendType)be), r[0], r[1], r[2]);
      else
        printf("  %6d  %-10s %14.4f %12.2f %12.4f %12.1f\n", sizes[k], spr_backend_name((sprBackendType)be), r[0], r[1],
               r[1] / sizes[k], r[2]);
      first = 0;
    }
  }
  if (json) printf("]");
}

int main(int argc, char** argv) {
  const char* src = argc > 1 && argv[1][0] != '-' ? argv[1] : ".";
  int json = 0, max_links = 10000;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--json"))
      json = 1;
    else if (!strcmp(argv[i], "--max-links") && i + 1 < argc)
      max_links = atoi(argv[++i]);
  }
  char path[1024], err[512], cpu[256];
  snprintf(path, sizeof path, "%s/examples/urdf/biped7.urdf", src);
  if (spr_models_register(err, sizeof err) != SPR_OK) {
    fprintf(stderr, "bench_chain: %s\n", err);
    return 1;
  }
  bench_cpu(cpu, sizeof cpu);
  if (json)
    printf("{\"cpu\":\"%s\",\"rows\":[", cpu);
  else
    printf("sprung %s, 7-DOF chain (slider + 2 x 3-joint legs), dt = 1e-4 s, on %s\n", SPRUNG_VERSION_STRING, cpu);
  int first = 1;
  for (int contacts = 0; contacts < 2; contacts++) {
    for (int k = 0; k < 4; k++) {
      const int in = k / 2, be = k % 2;
      sprSpec* s = spr_urdf_load(path, err, sizeof err);
      if (!s) {
        fprintf(stderr, "bench_chain: %s\n", err);
        return 1;
      }
      // without contacts: the same chain with its contact elements removed (held in the air)
      if (!contacts) {
        for (int c = 0; c < spr_spec_contact_count(s); c++) spr_spec_contact(s, c)->params.k = 1e-9;
      }
      sprOptions o = spr_spec_options(s);
      o.timestep = 1e-4;
      o.integrator = in ? SPR_INTEGRATOR_RK4 : SPR_INTEGRATOR_EULER;
      o.backend = (sprBackendType)be;
      spr_spec_set_options(s, &o);
      sprModel* m = spr_compile(s, err, sizeof err);
      spr_spec_free(s);
      if (!m) {
        fprintf(stderr, "bench_chain: %s\n", err);
        return 1;
      }
      sprData* d = spr_data_new(m, err, sizeof err);
      double us[7];
      time_steps(m, d, 20000); // warm up
      for (int r = 0; r < 7; r++) {
        spr_data_reset(m, d);
        us[r] = 1e6 * time_steps(m, d, 50000);
      }
      double med, lo, hi;
      bench_stats(us, 7, &med, &lo, &hi);
      const char* name = in ? "rk4" : "euler";
      if (json)
        printf(
            "%s{\"contacts\":%s,\"integrator\":\"%s\",\"backend\":\"%s\",\"us_per_step\":%.4f,\"min\":%.4f,\"max\":%."
            "4f,\"steps_per_s\":%.0f}",
            first ? "" : ",", contacts ? "true" : "false", name, spr_backend_name((sprBackendType)be), med, lo, hi,
            1e6 / med);
      else
        printf("  %-8s %-6s %-7s %7.3f us/step (min %.3f, max %.3f)  %9.0f steps/s  %6.1f x real time\n",
               contacts ? "contact" : "air", name, spr_backend_name((sprBackendType)be), med, lo, hi, 1e6 / med,
               1e-4 / (med * 1e-6));
      first = 0;
      spr_data_free(d);
      spr_model_free(m);
    }
  }
  if (json) printf("]");
  chain_scaling(json, max_links);
  if (json) puts("}");
  return 0;
}
