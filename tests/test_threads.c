/* labels: unit;threads */
/* sprung tests — test_threads.c: sprung in several threads at once. Two threads each load a
 * URDF (their first parse: libxml2's global set-up, xmlInitParser, must not race) and step
 * their own model; two threads step one shared model, each with its own data. Every thread's
 * trajectory must equal, bit for bit, the same run done alone first (a model is immutable and
 * nothing is shared behind the API). scripts/test runs this suite under ThreadSanitizer too
 * (SPRUNG_TSAN, build-tsan/). */
#include <pthread.h>
#include <stdlib.h>

#include "fixtures.h"
#include "sprung/robots/register.h"

enum { NSTEP = 2000 };

typedef struct {
  const char* path;  // load this model (own-model threads) ...
  const sprModel* m; // ... or step this shared one
  uint64_t hash;     // of q and qd after every step
  sprStatus st;
  char err[SPR_ERROR_SIZE];
} Job;

static uint64_t run(const sprModel* m, sprStatus* st, char* err, size_t errsz) {
  sprData* d = spr_data_new(m, err, errsz);
  uint64_t h = 1469598103934665603ull;
  *st = d ? SPR_OK : SPR_ERR_NOMEM;
  for (int k = 0; d && k < NSTEP && *st == SPR_OK; k++) {
    *st = spr_step(m, d);
    h = fx_hash(d->q, m->nq, h);
    h = fx_hash(d->qd, m->nv, h);
  }
  if (d && *st != SPR_OK) snprintf(err, errsz, "%s", d->error);
  spr_data_free(d);
  return h;
}

static void* worker(void* arg) {
  Job* j = arg;
  if (j->m) {
    j->hash = run(j->m, &j->st, j->err, sizeof j->err);
    return NULL;
  }
  sprSpec* s = spr_urdf_load(j->path, j->err, sizeof j->err);
  sprModel* m = s ? spr_compile(s, j->err, sizeof j->err) : NULL;
  spr_spec_free(s);
  j->st = m ? SPR_OK : SPR_ERR_INVALID;
  if (m) j->hash = run(m, &j->st, j->err, sizeof j->err);
  spr_model_free(m);
  return NULL;
}

static void run_threads(Job* jobs, int n) {
  pthread_t t[4];
  for (int i = 0; i < n; i++) assert_int_equal(pthread_create(&t[i], NULL, worker, &jobs[i]), 0);
  for (int i = 0; i < n; i++) pthread_join(t[i], NULL);
  for (int i = 0; i < n; i++)
    if (jobs[i].st != SPR_OK) fail_msg("thread %d: %s", i, jobs[i].err);
}

// two threads, each loading and stepping its own model: the URDF loads are the process's first
static void test_own_models(void** state) {
  (void)state;
  Job j[2] = {{.path = SPRUNG_SOURCE_DIR "/examples/urdf/biped7.urdf"},
              {.path = SPRUNG_SOURCE_DIR "/examples/urdf/bsea_pendulum.urdf"}};
  run_threads(j, 2);
  // the same runs alone give the same trajectories
  Job a[2] = {j[0], j[1]};
  for (int i = 0; i < 2; i++) {
    a[i].hash = 0;
    worker(&a[i]);
    assert_int_equal(a[i].st, SPR_OK);
    assert_true(a[i].hash == j[i].hash);
  }
}

// two threads stepping one model, each with its own data
static void test_shared_model(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  sprSpec* s = spr_urdf_load(SPRUNG_SOURCE_DIR "/examples/urdf/biped7.urdf", err, sizeof err);
  assert_non_null(s);
  sprModel* m = spr_compile(s, err, sizeof err);
  spr_spec_free(s);
  assert_non_null(m);
  sprStatus st;
  uint64_t alone = run(m, &st, err, sizeof err);
  assert_int_equal(st, SPR_OK);
  Job j[2] = {{.m = m}, {.m = m}};
  run_threads(j, 2);
  assert_true(j[0].hash == alone);
  assert_true(j[1].hash == alone);
  spr_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_own_models), cmocka_unit_test(test_shared_model)};
  // biped7.urdf names preset="biobiped", which the models layer registers
  char err[SPR_ERROR_SIZE];
  if (spr_models_register(err, sizeof err) != SPR_OK) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  return cmocka_run_group_tests(tests, NULL, NULL);
}
