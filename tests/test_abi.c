/* labels: unit -- sprung tests, test_abi.c: the soname policy. A program built against one set
 * of headers reads sprModel and sprData by field and passes the spec structs by value or pointer,
 * so any change of their layout must change the libraries' soname (SPRUNG_SOVERSION). This test
 * fingerprints the layouts (sizeof, alignment and the offset and size of every field) and
 * compares with the pair recorded below for the current SPRUNG_SOVERSION.
 *
 * The field lists of sprModel, sprData and sprEnergy come from sprung/xmacro.h (the lists the
 * engine allocates and copies from); the others are listed here. Every list is checked to cover
 * its struct byte for byte (each field where the previous one ends, up to alignment padding), so
 * a field added to a header without its line here, or in xmacro.h, fails too.
 *
 * Not fingerprinted: the plugin ABI's structs (plugin.h: sprActuatorPlugin, the phase structs,
 * sprParam, sprJointInfo, sprActuatorTelemetry, even though sprData.act holds the last), which
 * are versioned by SPR_PLUGIN_ABI. */
#include <stdlib.h>

#include "fixtures.h"
#include "sprung/events.h"
#include "sprung/xmacro.h"

// The recorded layout: when this test fails because the layout changed, bump SPRUNG_SOVERSION
// in CMakeLists.txt and record the new pair here (the failure message prints it).
static const struct {
  int soversion;
  uint64_t fingerprint;
} kRecorded = {3, 0x1841620cbe92f6b3ull};

typedef struct {
  const char* name;
  size_t offset, size, align;
} Field;

typedef struct {
  const char* name;
  size_t size, align;
  Field f[80];
  int n;
} Layout;

#define FIELD(T, fld) \
  {#fld, offsetof(T, fld), sizeof(((T*)0)->fld), _Alignof(__typeof__(((T*)0)->fld))}
#define LAYOUT_BEGIN(T) {#T, sizeof(T), _Alignof(T), {
#define LAYOUT_END }, 0}

#define MODEL_SCALAR(fld) FIELD(sprModel, fld),
#define MODEL_ARRAY(type, fld, rows, cols) FIELD(sprModel, fld),
#define DATA_SCALAR(fld) FIELD(sprData, fld),
#define DATA_ARRAY(type, fld, rows, cols) FIELD(sprData, fld),
#define ENERGY(fld) FIELD(sprEnergy, fld),

static Layout g_layouts[] = {
    LAYOUT_BEGIN(sprModel) SPR_MODEL_SCALARS(MODEL_SCALAR) SPR_MODEL_ARRAYS(MODEL_ARRAY) LAYOUT_END,
    LAYOUT_BEGIN(sprData) SPR_DATA_SCALARS(DATA_SCALAR) SPR_DATA_ARRAYS(DATA_ARRAY) LAYOUT_END,
    LAYOUT_BEGIN(sprEnergy) SPR_ENERGY_FIELDS(ENERGY) LAYOUT_END,
    LAYOUT_BEGIN(sprOptions) FIELD(sprOptions, timestep), FIELD(sprOptions, integrator),
    FIELD(sprOptions, gravity), FIELD(sprOptions, rtol), FIELD(sprOptions, atol) LAYOUT_END,
    LAYOUT_BEGIN(sprBodyDef) FIELD(sprBodyDef, name), FIELD(sprBodyDef, mass), FIELD(sprBodyDef, com),
    FIELD(sprBodyDef, inertia) LAYOUT_END,
    LAYOUT_BEGIN(sprJointDef) FIELD(sprJointDef, name), FIELD(sprJointDef, type), FIELD(sprJointDef, parent),
    FIELD(sprJointDef, child), FIELD(sprJointDef, pos), FIELD(sprJointDef, rpy), FIELD(sprJointDef, axis),
    FIELD(sprJointDef, q0), FIELD(sprJointDef, qd0), FIELD(sprJointDef, limited), FIELD(sprJointDef, lower),
    FIELD(sprJointDef, upper), FIELD(sprJointDef, limit_stiffness), FIELD(sprJointDef, limit_damping),
    FIELD(sprJointDef, stiffness), FIELD(sprJointDef, rest), FIELD(sprJointDef, damping),
    FIELD(sprJointDef, armature) LAYOUT_END,
    LAYOUT_BEGIN(sprRootDef) FIELD(sprRootDef, name), FIELD(sprRootDef, type), FIELD(sprRootDef, pos),
    FIELD(sprRootDef, rpy), FIELD(sprRootDef, axis), FIELD(sprRootDef, q0), FIELD(sprRootDef, qd0) LAYOUT_END,
    LAYOUT_BEGIN(sprContactParams) FIELD(sprContactParams, normal), FIELD(sprContactParams, k),
    FIELD(sprContactParams, c), FIELD(sprContactParams, n), FIELD(sprContactParams, damp_compression_only),
    FIELD(sprContactParams, friction), FIELD(sprContactParams, mu_k), FIELD(sprContactParams, mu_s),
    FIELD(sprContactParams, v_trans), FIELD(sprContactParams, k_t), FIELD(sprContactParams, d_t) LAYOUT_END,
    LAYOUT_BEGIN(sprContactDef) FIELD(sprContactDef, name), FIELD(sprContactDef, body), FIELD(sprContactDef, pos),
    FIELD(sprContactDef, radius), FIELD(sprContactDef, params) LAYOUT_END,
    LAYOUT_BEGIN(sprGroundDef) FIELD(sprGroundDef, normal), FIELD(sprGroundDef, height) LAYOUT_END,
    LAYOUT_BEGIN(sprEvent) FIELD(sprEvent, guard), FIELD(sprEvent, fired), FIELD(sprEvent, name),
    FIELD(sprEvent, time), FIELD(sprEvent, value), FIELD(sprEvent, bracket), FIELD(sprEvent, iterations) LAYOUT_END,
    LAYOUT_BEGIN(sprConstraintDef) FIELD(sprConstraintDef, name), FIELD(sprConstraintDef, type),
    FIELD(sprConstraintDef, body), FIELD(sprConstraintDef, pos), FIELD(sprConstraintDef, anchor),
    FIELD(sprConstraintDef, axes), FIELD(sprConstraintDef, radius) LAYOUT_END,
    LAYOUT_BEGIN(sprImpact) FIELD(sprImpact, kinetic_before), FIELD(sprImpact, kinetic_after),
    FIELD(sprImpact, dissipated), FIELD(sprImpact, rows), FIELD(sprImpact, rank), FIELD(sprImpact, residual) LAYOUT_END,
};
enum { NLAYOUT = sizeof g_layouts / sizeof g_layouts[0] };

static int count_fields(Layout* L) {
  int n = 0;
  while (n < (int)(sizeof L->f / sizeof L->f[0]) && L->f[n].name) n++;
  return n;
}

static int by_offset(const void* a, const void* b) {
  const Field *x = a, *y = b;
  return x->offset < y->offset ? -1 : x->offset > y->offset;
}

static size_t round_up(size_t v, size_t a) { return (v + a - 1) / a * a; }

static uint64_t fnv(uint64_t h, uint64_t v) {
  for (int i = 0; i < 8; i++) {
    h ^= (v >> (8 * i)) & 0xff;
    h *= 1099511628211ull;
  }
  return h;
}

// Each list covers its struct: sorted by offset, every field starts where the previous one ends
// (rounded up to its alignment) and the struct ends after the last (rounded up to its own).
static void test_lists_cover_the_structs(void** state) {
  (void)state;
  for (int k = 0; k < NLAYOUT; k++) {
    Layout* L = &g_layouts[k];
    L->n = count_fields(L);
    assert_true(L->n > 0 && L->n < (int)(sizeof L->f / sizeof L->f[0]));
    qsort(L->f, (size_t)L->n, sizeof L->f[0], by_offset);
    size_t end = 0;
    for (int i = 0; i < L->n; i++) {
      const Field* f = &L->f[i];
      if (f->offset != round_up(end, f->align))
        fail_msg("%s: field '%s' is at offset %zu, but the listed fields end at %zu: a field is missing from "
                 "the list (sprung/xmacro.h or tests/test_abi.c)",
                 L->name, f->name, f->offset, end);
      end = f->offset + f->size;
    }
    if (round_up(end, L->align) != L->size)
      fail_msg("%s: sizeof is %zu, but the listed fields end at %zu: a field at the end is missing from the list",
               L->name, L->size, end);
  }
}

static void test_layout_fingerprint(void** state) {
  (void)state;
  if (sizeof(void*) != 8 || sizeof(int) != 4 || _Alignof(double) != 8)
    skip(); // the recorded layout is that of LP64 targets (x86-64 and AArch64 Linux)
  uint64_t h = 1469598103934665603ull;
  for (int k = 0; k < NLAYOUT; k++) {
    Layout* L = &g_layouts[k];
    L->n = count_fields(L);
    qsort(L->f, (size_t)L->n, sizeof L->f[0], by_offset);
    h = fnv(fnv(fnv(h, (uint64_t)k), L->size), L->align);
    for (int i = 0; i < L->n; i++) h = fnv(fnv(h, L->f[i].offset), L->f[i].size);
  }
  print_message("layout fingerprint 0x%016llx, SPRUNG_SOVERSION %d\n", (unsigned long long)h, SPRUNG_SOVERSION);
  if (h != kRecorded.fingerprint && SPRUNG_SOVERSION == kRecorded.soversion)
    fail_msg("the layout of a public struct changed (fingerprint 0x%016llx, recorded 0x%016llx for soversion %d): "
             "bump SPRUNG_SOVERSION in CMakeLists.txt and record the new fingerprint {%d, 0x%016llx} in "
             "tests/test_abi.c",
             (unsigned long long)h, (unsigned long long)kRecorded.fingerprint, kRecorded.soversion,
             kRecorded.soversion + 1, (unsigned long long)h);
  if (SPRUNG_SOVERSION != kRecorded.soversion || h != kRecorded.fingerprint)
    fail_msg("SPRUNG_SOVERSION is %d but tests/test_abi.c records soversion %d: record the new fingerprint "
             "{%d, 0x%016llx} in tests/test_abi.c",
             SPRUNG_SOVERSION, kRecorded.soversion, SPRUNG_SOVERSION, (unsigned long long)h);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_lists_cover_the_structs),
      cmocka_unit_test(test_layout_fingerprint),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
