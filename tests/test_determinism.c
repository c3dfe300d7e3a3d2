/* labels: unit;regression -- sprung tests, test_determinism.c: the same run twice gives the same
 * bits. A BioBiped1 drop from 25 cm and a running standard man with a compliant ankle (both
 * chosen because round-off grows in them: a 1e-15 relative change of the drop height moves the
 * drop's third bounce, a 1e-12 change of the runner's initial velocity its impact peaks by
 * points; see test_regression_drop.c and test_regression_standard_man.c) are run twice in one
 * process through the models layer, and their final states and every metric must be identical
 * (memcmp). The same model is then stepped in two data objects, interleaved step by step, and the
 * two states (coordinates, velocities, accelerations, actuator states, contact forces, the energy
 * ledger) must be identical after every step. The regression tests compare with margins that
 * round-off cannot cross; this suite is where bit-identity itself is required (nothing is cached
 * between runs, nothing is shared between data objects, no uninitialised value is read). */
#include <stdlib.h>

#include "fixtures.h"
#include "sprung/robots/robots.h"
#include "sprung/robots/standard_man.h"

// the state the step hook saw last (the final state of a run)
typedef struct {
  int nq, nv, nx, ns;
  double* buf; // q, qd, qdd, x, xd, s
  double time;
  long calls;
} Final;

static int final_hook(const sprModel* m, sprData* d, void* user) {
  Final* f = user;
  if (!f->buf) {
    f->nq = m->nq, f->nv = m->nv, f->nx = m->nx, f->ns = m->ns;
    f->buf = calloc((size_t)(f->nq + 2 * f->nv + 2 * f->nx + f->ns), sizeof(double));
  }
  double* p = f->buf;
  memcpy(p, d->q, (size_t)m->nq * sizeof *p), p += m->nq;
  memcpy(p, d->qd, (size_t)m->nv * sizeof *p), p += m->nv;
  memcpy(p, d->qdd, (size_t)m->nv * sizeof *p), p += m->nv;
  memcpy(p, d->x, (size_t)m->nx * sizeof *p), p += m->nx;
  memcpy(p, d->xd, (size_t)m->nx * sizeof *p), p += m->nx;
  memcpy(p, d->s, (size_t)m->ns * sizeof *p);
  f->time = d->time;
  f->calls++;
  return 0;
}

static size_t final_size(const Final* f) { return (size_t)(f->nq + 2 * f->nv + 2 * f->nx + f->ns) * sizeof(double); }

static void assert_same_final(const Final* a, const Final* b) {
  assert_non_null(a->buf);
  assert_non_null(b->buf);
  assert_int_equal(a->calls, b->calls);
  assert_true(a->nq == b->nq && a->nv == b->nv && a->nx == b->nx && a->ns == b->ns);
  assert_true(memcmp(&a->time, &b->time, sizeof a->time) == 0);
  assert_true(memcmp(a->buf, b->buf, final_size(a)) == 0);
}

// A BioBiped1 drop from 25 cm, twice: the same final state and the same result, bit for bit.
static void test_drop_twice(void** state) {
  (void)state;
  Final f[2] = {{0}, {0}};
  sprDropResult r[2];
  for (int k = 0; k < 2; k++) {
    sprBioBipedParams p = spr_biobiped_default(SPR_BIOBIPED_BIOBIPED1);
    p.height = 0.25;
    sprDropOptions o = spr_drop_options_default();
    o.hook = final_hook;
    o.user = &f[k];
    memset(&r[k], 0, sizeof r[k]);
    char err[SPR_ERROR_SIZE];
    if (spr_biobiped_drop(&p, &o, &r[k], err, sizeof err) != SPR_OK) fail_msg("%s", err);
  }
  printf("  BioBiped1 from 25 cm: %d bounces, %ld states, t_end %.4f s, z_rest %.9g m (twice)\n", r[0].nbounce,
         f[0].calls, r[0].t_end, r[0].z_rest);
  assert_true(r[0].nbounce >= 3); // the chaotic bounces are there to be compared
  assert_same_final(&f[0], &f[1]);
  assert_true(memcmp(&r[0], &r[1], sizeof r[0]) == 0);
  free(f[0].buf);
  free(f[1].buf);
}

// The standard man running for 2 s with a compliant ankle (Kc), twice: the same final state and
// the same metrics, bit for bit (the wall-clock fields aside).
static void test_walk_twice(void** state) {
  (void)state;
  Final f[2] = {{0}, {0}};
  sprWalkResult r[2];
  for (int k = 0; k < 2; k++) {
    sprStandardManParams p = spr_standard_man_default();
    p.gait = SPR_GAIT_RUN;
    p.compliance = SPR_SM_ANKLE;
    p.stiffness = SPR_SM_KC;
    sprWalkOptions o = spr_walk_options_default();
    o.duration = 2.0;
    o.hook = final_hook;
    o.user = &f[k];
    char err[SPR_ERROR_SIZE];
    if (spr_standard_man_walk(&p, &o, &r[k], err, sizeof err) != SPR_OK) fail_msg("%s", err);
    r[k].wall_seconds = r[k].us_per_step = 0; // the only fields that are not the simulation's
  }
  printf(
      "  running, ankle Kc, 2 s: %ld steps, distance %.9g m, %d touchdowns, impact torques %.6g %.6g %.6g N m "
      "(twice)\n",
      r[0].steps, r[0].distance, r[0].nimpact, r[0].impact_torque[0], r[0].impact_torque[1], r[0].impact_torque[2]);
  assert_false(r[0].fell);
  assert_true(r[0].nimpact > 0);
  assert_same_final(&f[0], &f[1]);
  assert_true(memcmp(&r[0], &r[1], sizeof r[0]) == 0);
  free(f[0].buf);
  free(f[1].buf);
}

// two data objects of one model, stepped alternately: identical after every step
static void same_data(const sprModel* m, sprData* a, sprData* b, long step) {
  int same =
      a->time == b->time && !memcmp(a->q, b->q, (size_t)m->nq * sizeof(double)) &&
      !memcmp(a->qd, b->qd, (size_t)m->nv * sizeof(double)) &&
      !memcmp(a->qdd, b->qdd, (size_t)m->nv * sizeof(double)) && !memcmp(a->x, b->x, (size_t)m->nx * sizeof(double)) &&
      !memcmp(a->xd, b->xd, (size_t)m->nx * sizeof(double)) && !memcmp(a->s, b->s, (size_t)m->ns * sizeof(double)) &&
      !memcmp(a->con_force, b->con_force, (size_t)m->ncontact * 3 * sizeof(double)) &&
      !memcmp(a->con_mode, b->con_mode, (size_t)m->ncontact * sizeof(int));
  if (!same) fail_msg("the two data objects differ after step %ld (t = %.6f s)", step, a->time);
  sprEnergy ea, eb;
  memset(&ea, 0, sizeof ea);
  memset(&eb, 0, sizeof eb);
  assert_int_equal(spr_energy(m, a, &ea), SPR_OK);
  assert_int_equal(spr_energy(m, b, &eb), SPR_OK);
  if (memcmp(&ea, &eb, sizeof ea)) fail_msg("the two data objects' energy ledgers differ after step %ld", step);
}

static void step_two(const sprModel* m, long nstep) {
  char err[SPR_ERROR_SIZE];
  sprData* a = spr_data_new(m, err, sizeof err);
  if (!a) fail_msg("%s", err);
  sprData* b = spr_data_new(m, err, sizeof err);
  if (!b) fail_msg("%s", err);
  same_data(m, a, b, 0);
  for (long n = 1; n <= nstep; n++) {
    if (spr_step(m, a) != SPR_OK) fail_msg("%s", a->error);
    if (spr_step(m, b) != SPR_OK) fail_msg("%s", b->error);
    same_data(m, a, b, n);
  }
  spr_data_free(a);
  spr_data_free(b);
}

// BioBiped1 dropped from 25 cm (0.5 s: the first landing and lift-off), in two data objects
static void test_drop_two_data(void** state) {
  (void)state;
  sprSpec* s = spr_spec_new();
  sprBioBipedParams p = spr_biobiped_default(SPR_BIOBIPED_BIOBIPED1);
  p.height = 0.25;
  sprBioBiped bb;
  char err[SPR_ERROR_SIZE];
  if (spr_biobiped_build(s, &p, &bb, err, sizeof err) != SPR_OK) fail_msg("%s", err);
  sprModel* m = spr_compile(s, err, sizeof err);
  if (!m) fail_msg("%s", err);
  step_two(m, (long)ceil(0.5 / m->opt.timestep));
  spr_model_free(m);
  spr_spec_free(s);
}

// the running standard man with a compliant ankle (0.5 s: two touchdowns), in two data objects
static void test_walk_two_data(void** state) {
  (void)state;
  sprSpec* s = spr_spec_new();
  sprStandardManParams p = spr_standard_man_default();
  p.gait = SPR_GAIT_RUN;
  p.compliance = SPR_SM_ANKLE;
  p.stiffness = SPR_SM_KC;
  char err[SPR_ERROR_SIZE];
  sprStandardMan* sm = spr_standard_man_build(s, &p, err, sizeof err);
  if (!sm) fail_msg("%s", err);
  sprModel* m = spr_compile(s, err, sizeof err);
  if (!m) fail_msg("%s", err);
  step_two(m, (long)ceil(0.5 / m->opt.timestep));
  spr_model_free(m);
  spr_standard_man_free(sm);
  spr_spec_free(s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_drop_twice),
      cmocka_unit_test(test_walk_twice),
      cmocka_unit_test(test_drop_two_data),
      cmocka_unit_test(test_walk_two_data),
  };
  return cmocka_run_group_tests_name("determinism", tests, NULL, NULL);
}
