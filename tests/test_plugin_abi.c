/* labels: unit -- sprung tests, test_plugin_abi.c: the plugin ABI can grow without breaking a
 * compiled plugin. A plugin built against the frozen ABI 1 header (tests/abi_v1/) loads and runs
 * through today's loader with the torques of the built-in spring (bit for bit); an ABI 2 table
 * is copied (struct_size bytes, no more: the buffers below are exactly that large, so the
 * sanitizer build catches an over-read), tables of another version or size are refused with a
 * message; per-instance scratch is allocated per data, zeroed at reset and copied. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "fixtures.h"

#ifndef SPRUNG_V1_PLUGIN
#error "SPRUNG_V1_PLUGIN (path of tests/abi_v1/v1_spring.c built as a module) must be defined by the build"
#endif

// a pendulum (point mass 2 kg, 0.3 m below a hinge about y) released at 40 deg, with one
// actuator of the given plugin: k = 20 N m/rad, c = 0.3 N m s/rad, rest 5 deg
static sprModel* pendulum(const char* plugin) {
  sprSpec* s = spr_spec_new();
  sprBodyDef base = fx_body("base", 1, 0, 0, 0, 1e-3), bob = fx_body("bob", 2.0, 0, 0, -0.3, 1e-9);
  spr_spec_add_body(s, &base);
  spr_spec_add_body(s, &bob);
  int j = fx_joint(s, "j", SPR_JOINT_REVOLUTE, 0, 1, 0, 0, 0, 0, 1, 0);
  spr_spec_joint(s, j)->limited = 0;
  spr_spec_joint(s, j)->q0 = 40 * M_PI / 180;
  int a = spr_spec_add_actuator(s, plugin, NULL, &j, 1);
  if (a == SPR_NONE) fail_msg("%s", spr_spec_error(s));
  const struct {
    const char* k;
    double v;
  } kv[] = {{"k", 20}, {"c", 0.3}, {"rest", 5 * M_PI / 180}};
  for (int i = 0; i < 3; i++)
    if (spr_spec_set_actuator_param(s, a, kv[i].k, kv[i].v) != SPR_OK) fail_msg("%s", spr_spec_error(s));
  fx_set_dt(s, 1e-3, SPR_INTEGRATOR_RK4);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  return m;
}

// ---------------------------------------------------------------- a plugin built against ABI 1

static void test_v1_plugin_runs(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  const sprActuatorPlugin* p = NULL;
  if (spr_plugin_load(SPRUNG_V1_PLUGIN, &p, err, sizeof err) != SPR_OK) fail_msg("%s", err);
  assert_string_equal(p->name, "v1_spring");
  assert_ptr_equal(spr_plugin_find("v1_spring"), p);
  // the registry's copy is a current table: the ABI 1 callbacks sit behind adapters
  assert_int_equal(p->abi, SPR_PLUGIN_ABI);
  assert_int_equal(p->struct_size, sizeof(sprActuatorPlugin));
  assert_int_equal(p->instance_size, 0);
  assert_non_null(p->init);
  assert_non_null(p->compute);
  assert_non_null(p->post);
  assert_int_equal(spr_plugin_load(SPRUNG_V1_PLUGIN, NULL, err, sizeof err), SPR_OK); // again: harmless

  sprModel* m1 = pendulum("v1_spring");
  sprModel* m0 = pendulum("spring");
  sprData* d1 = fx_data(m1);
  sprData* d0 = fx_data(m0);
  // init ran through the adapter: s = q0
  assert_near(d1->s[0], 40 * M_PI / 180, 0);
  enum { NS = 3000 };
  int identical = 1;
  for (int k = 0; k < NS; k++) {
    assert_int_equal(spr_step(m1, d1), SPR_OK);
    assert_int_equal(spr_step(m0, d0), SPR_OK);
    identical &= d1->q[0] == d0->q[0] && d1->qd[0] == d0->qd[0] && d1->act[0].tau[0] == d0->act[0].tau[0];
  }
  // the same operations as the built-in spring, so the same trajectory bit for bit
  assert_true(identical);
  // and the torque is the closed form at the final state (compute ran through the adapter)
  const double q = d1->q[0], qd = d1->qd[0], rest = 5 * M_PI / 180;
  assert_near(d1->act[0].tau[0], -20 * (q - rest) - 0.3 * qd, 1e-12);
  assert_true(fabs(q - 40 * M_PI / 180) > 0.1); // it moved
  // post got the joint acceleration; the state integrated ds/dt = (q - s)/T and left q0
  assert_near(d1->act[0].extra[0], d1->qdd[0], 0);
  assert_near(d1->act[0].extra[1], d1->s[0], 0);
  assert_true(fabs(d1->s[0] - 40 * M_PI / 180) > 1e-3);
  spr_data_free(d0);
  spr_data_free(d1);
  spr_model_free(m0);
  spr_model_free(m1);
}

// ---------------------------------------------------------------- sizes, versions, copies

static void spring_compute(const sprActuatorCompute* io) { io->out->tau[0] = -io->ctx.q[0]; }

// register a table that lives on this function's stack: the registry must copy it
static void register_from_stack(const char* name) {
  sprActuatorPlugin t = spr_plugin_default();
  t.name = name;
  t.summary = "test: registered from a stack table";
  t.compute = spring_compute;
  char err[SPR_ERROR_SIZE];
  if (spr_plugin_register(&t, err, sizeof err) != SPR_OK) fail_msg("%s", err);
  memset(&t, 0xA5, sizeof t); // what the caller does with its table afterwards is its business
}

// a heap table of exactly `size` bytes whose first part is t, with struct_size = size
static sprActuatorPlugin* sized_table(const sprActuatorPlugin* t, size_t size) {
  sprActuatorPlugin c = *t;
  c.struct_size = (unsigned)size;
  unsigned char* b = calloc(1, size);
  assert_non_null(b);
  memcpy(b, &c, size < sizeof c ? size : sizeof c);
  return (sprActuatorPlugin*)(void*)b;
}

static void test_tables_copied_and_sized(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  register_from_stack("from_stack");
  const sprActuatorPlugin* p = spr_plugin_find("from_stack");
  assert_non_null(p);
  assert_string_equal(p->summary, "test: registered from a stack table");
  assert_ptr_equal(p->compute, spring_compute);
  assert_null(p->post);
  assert_int_equal(p->struct_size, sizeof(sprActuatorPlugin));

  sprActuatorPlugin t = spr_plugin_default();
  t.compute = spring_compute;
  // the smallest ABI 2 table (the one that ended with post): read to its end and no further
  const size_t min = offsetof(sprActuatorPlugin, post) + sizeof t.post;
  t.name = "smallest";
  sprActuatorPlugin* b = sized_table(&t, min);
  assert_int_equal(spr_plugin_register(b, err, sizeof err), SPR_OK);
  assert_true(spr_plugin_find("smallest") != b); // the registry's own copy
  free(b);
  assert_ptr_equal(spr_plugin_find("smallest")->compute, spring_compute);
  // shorter than any ABI 2 table: refused, naming the sizes
  t.name = "too_small";
  b = sized_table(&t, offsetof(sprActuatorPlugin, post));
  assert_int_equal(spr_plugin_register(b, err, sizeof err), SPR_ERR_PLUGIN);
  assert_contains(err, "smaller than any ABI");
  free(b);
  // longer than this sprung's table (built against a newer header): refused
  t.name = "too_new";
  b = sized_table(&t, sizeof t + 16);
  assert_int_equal(spr_plugin_register(b, err, sizeof err), SPR_ERR_PLUGIN);
  assert_contains(err, "newer plugin.h");
  assert_contains(err, "'too_new'");
  free(b);
  // another ABI version
  t.name = "abi_zero";
  t.abi = 0;
  assert_int_equal(spr_plugin_register(&t, err, sizeof err), SPR_ERR_PLUGIN);
  assert_contains(err, "ABI version 0");
  assert_null(spr_plugin_find("too_small"));
  assert_null(spr_plugin_find("too_new"));
  assert_null(spr_plugin_find("abi_zero"));
  assert_int_equal(spr_plugin_register(NULL, err, sizeof err), SPR_ERR_PLUGIN);
  assert_contains(err, "NULL");
}

// ---------------------------------------------------------------- per-instance scratch

// counts its compute() calls in its scratch block and reports the count in extra[0]
typedef struct {
  long calls;
  double pad[3];
} Counter;

static void counter_compute(const sprActuatorCompute* io) {
  Counter* c = io->ctx.user;
  assert_non_null(c);
  assert_int_equal((uintptr_t)c % _Alignof(max_align_t), 0);
  c->calls++;
  io->out->extra[0] = (double)c->calls;
}

static const char* const kCounterExtra[1] = {"calls"};

static void test_instance_scratch(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  sprActuatorPlugin t = spr_plugin_default();
  t.name = "counter";
  t.summary = "test: counts compute() calls in its scratch";
  t.instance_size = sizeof(Counter);
  t.nextra = 1;
  t.extra_names = kCounterExtra;
  t.compute = counter_compute;
  if (spr_plugin_register(&t, err, sizeof err) != SPR_OK) fail_msg("%s", err);

  sprSpec* s = spr_spec_new();
  sprBodyDef base = fx_body("base", 1, 0, 0, 0, 1e-3), bob = fx_body("bob", 1.0, 0, 0, -0.3, 1e-3);
  spr_spec_add_body(s, &base);
  spr_spec_add_body(s, &bob);
  int j = fx_joint(s, "j", SPR_JOINT_REVOLUTE, 0, 1, 0, 0, 0, 0, 1, 0);
  // two instances: two blocks
  assert_int_not_equal(spr_spec_add_actuator(s, "counter", "c1", &j, 1), SPR_NONE);
  assert_int_not_equal(spr_spec_add_actuator(s, "counter", "c2", &j, 1), SPR_NONE);
  fx_set_dt(s, 1e-3, SPR_INTEGRATOR_EULER);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  sprData* e = fx_data(m);
  // each data has its own blocks: stepping d does not count in e
  double e0 = e->act[0].extra[0];
  for (int k = 0; k < 10; k++) assert_int_equal(spr_step(m, d), SPR_OK);
  double n = d->act[0].extra[0];
  assert_true(n >= e0 + 10);
  assert_near(d->act[1].extra[0], n, 0); // the instances count alike, each in its own block
  assert_int_equal(spr_forward(m, e), SPR_OK);
  assert_true(e->act[0].extra[0] < n);
  // copied with the data
  assert_int_equal(spr_data_copy(m, e, d), SPR_OK);
  assert_int_equal(spr_step(m, e), SPR_OK);
  assert_int_equal(spr_step(m, d), SPR_OK);
  assert_near(e->act[0].extra[0], d->act[0].extra[0], 0);
  // zeroed at reset: the count starts again
  assert_int_equal(spr_data_reset(m, d), SPR_OK);
  assert_near(d->act[0].extra[0], e0, 0);
  spr_data_free(d);
  spr_data_free(e);
  spr_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_v1_plugin_runs),
      cmocka_unit_test(test_tables_copied_and_sized),
      cmocka_unit_test(test_instance_scratch),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
