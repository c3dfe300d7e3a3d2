/* sprung bench — bench_chain.c: microseconds per step of the 7-DOF chain (slider root and two
 * 3-joint legs) at dt = 1e-4, without and with ground contact, for both integrators.
 * usage: bench_chain [SOURCE_DIR] [--json]. Timing is a benchmark, never a test. */
#include <math.h>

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

int main(int argc, char** argv) {
  const char* src = argc > 1 && argv[1][0] != '-' ? argv[1] : ".";
  int json = argc > 1 && strcmp(argv[argc - 1], "--json") == 0;
  char path[1024], err[512], cpu[256];
  snprintf(path, sizeof path, "%s/examples/urdf/biped7.urdf", src);
  if (spr_models_register(err, sizeof err) != SPR_OK) {
    fprintf(stderr, "bench_chain: %s\n", err);
    return 1;
  }
  bench_cpu(cpu, sizeof cpu);
  if (json) printf("{\"cpu\":\"%s\",\"rows\":[", cpu);
  else printf("sprung %s, 7-DOF chain (slider + 2 x 3-joint legs), dt = 1e-4 s, on %s\n", SPRUNG_VERSION_STRING, cpu);
  int first = 1;
  for (int contacts = 0; contacts < 2; contacts++) {
    for (int in = 0; in < 2; in++) {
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
        printf("%s{\"contacts\":%s,\"integrator\":\"%s\",\"us_per_step\":%.4f,\"min\":%.4f,\"max\":%.4f,\"steps_per_s\":%.0f}",
               first ? "" : ",", contacts ? "true" : "false", name, med, lo, hi, 1e6 / med);
      else
        printf("  %-8s %-6s %7.3f us/step (min %.3f, max %.3f)  %9.0f steps/s  %6.1f x real time\n",
               contacts ? "contact" : "air", name, med, lo, hi, 1e6 / med, 1e-4 / (med * 1e-6));
      first = 0;
      spr_data_free(d);
      spr_model_free(m);
    }
  }
  if (json) puts("]}");
  return 0;
}
