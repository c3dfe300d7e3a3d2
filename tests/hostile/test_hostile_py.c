/* labels: unit;hostile */
/* sprung tests — hostile/test_hostile_py.c: issue 29's integrator tolerances on the library side.
 * An rtol below the floor (100 x DBL_EPSILON, MATLAB odeset's RelTol floor) is raised to it with a
 * warning through the log that gives the value used; the run then is the run at the floor, bit for
 * bit, where before it stopped at once with SUNDIALS' "too much accuracy requested". Public API
 * only. cli_hostile_py.sh covers the command line. */
#include <float.h>
#include <string.h>

#include "fixtures.h"
#include "sprung/urdf.h"

static char g_log[2048];
static int g_nwarn;

static void capture(sprLogLevel level, const char* message, void* user) {
  (void)user;
  if (level != SPR_LOG_WARNING) return;
  g_nwarn++;
  snprintf(g_log, sizeof g_log, "%s", message);
}

// the double pendulum, adaptive integrator `in` at rtol, atol; 200 outputs of 0.1 ms
static sprStatus run(sprIntegrator in, double rtol, double atol, double* q, double* qd) {
  char err[SPR_ERROR_SIZE];
  sprSpec* s = spr_urdf_load(SPRUNG_SOURCE_DIR "/examples/urdf/double_pendulum.urdf", err, sizeof err);
  assert_non_null(s);
  sprOptions o = spr_spec_options(s);
  o.integrator = in;
  o.timestep = 1e-4;
  o.rtol = rtol;
  o.atol = atol;
  assert_int_equal(spr_spec_set_options(s, &o), SPR_OK);
  sprModel* m = spr_compile(s, err, sizeof err);
  spr_spec_free(s);
  assert_non_null(m);
  sprData* d = spr_data_new(m, err, sizeof err);
  assert_non_null(d);
  d->q[0] = 0.5; // a swing, not the rest pose
  sprStatus st = SPR_OK;
  for (int k = 0; k < 200 && st == SPR_OK; k++) st = spr_step(m, d);
  memcpy(q, d->q, 2 * sizeof(double));
  memcpy(qd, d->qd, 2 * sizeof(double));
  spr_data_free(d);
  spr_model_free(m);
  return st;
}

static void tiny_rtol_is_raised_with_a_warning(void** state) {
  (void)state;
  spr_set_log(capture, NULL);
  const sprIntegrator ins[2] = {SPR_INTEGRATOR_DOPRI5, SPR_INTEGRATOR_BDF};
  for (int i = 0; i < 2; i++) {
    double q[2], qd[2], q_floor[2], qd_floor[2];
    g_nwarn = 0;
    g_log[0] = 0;
    // rtol 1e-30 with atol 1e-30: unattainable; raised to the floor, it runs
    assert_int_equal(run(ins[i], 1e-30, 1e-30, q, qd), SPR_OK);
    assert_int_equal(g_nwarn, 1);
    assert_non_null(strstr(g_log, "rtol 1e-30 is below 2.2e-14"));
    assert_non_null(strstr(g_log, "using rtol = 2.2e-14"));
    assert_non_null(strstr(g_log, spr_integrator_name(ins[i])));
    // the same bits as a run given the floor itself, which warns nothing
    g_nwarn = 0;
    assert_int_equal(run(ins[i], 100 * DBL_EPSILON, 1e-30, q_floor, qd_floor), SPR_OK);
    assert_int_equal(g_nwarn, 0);
    assert_memory_equal(q, q_floor, sizeof q);
    assert_memory_equal(qd, qd_floor, sizeof qd);
    assert_true(q[0] != 0.5); // it moved
    // an ordinary tolerance: no warning
    assert_int_equal(run(ins[i], 1e-6, 1e-8, q, qd), SPR_OK);
    assert_int_equal(g_nwarn, 0);
  }
  spr_set_log(NULL, NULL);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(tiny_rtol_is_raised_with_a_warning)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
