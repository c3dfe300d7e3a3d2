/* sprung tests — fixtures.h: cmocka includes, double-precision assertions and small model
 * builders shared by the suites. */
#ifndef SPRUNG_TEST_FIXTURES_H
#define SPRUNG_TEST_FIXTURES_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "sprung/sprung.h"

// cmocka 1.1.5 has no double comparison (assert_float_equal casts to float)
#define assert_near(a, b, tol) \
  do { \
    double a_ = (a), b_ = (b), t_ = (tol); \
    if (!(fabs(a_ - b_) <= t_)) \
      fail_msg("%s = %.17g, %s = %.17g, |diff| = %.3g > tol %.3g", #a, a_, #b, b_, fabs(a_ - b_), t_); \
  } while (0)

#define assert_rel(a, b, rel) \
  do { \
    double a_ = (a), b_ = (b), r_ = (rel); \
    if (!(fabs(a_ - b_) <= r_ * fabs(b_))) \
      fail_msg("%s = %.17g, %s = %.17g, relative diff %.3g > %.3g", #a, a_, #b, b_, fabs(a_ - b_) / fabs(b_), r_); \
  } while (0)

#define assert_contains(haystack, needle) \
  do { \
    const char* h_ = (haystack); \
    if (!h_ || !strstr(h_, (needle))) fail_msg("'%s' does not contain '%s'", h_ ? h_ : "(null)", (needle)); \
  } while (0)

static inline sprBodyDef fx_body(const char* name, double mass, double cx, double cy, double cz, double I) {
  sprBodyDef b = spr_body_def_default();
  b.name = name;
  b.mass = mass;
  b.com[0] = cx;
  b.com[1] = cy;
  b.com[2] = cz;
  b.inertia[0] = b.inertia[1] = b.inertia[2] = I;
  b.inertia[3] = b.inertia[4] = b.inertia[5] = 0;
  return b;
}

static inline int fx_joint(sprSpec* s, const char* name, sprJointType type, int parent, int child, double px, double py,
                           double pz, double ax, double ay, double az) {
  sprJointDef j = spr_joint_def_default();
  j.name = name;
  j.type = type;
  j.parent = parent;
  j.child = child;
  j.pos[0] = px;
  j.pos[1] = py;
  j.pos[2] = pz;
  j.axis[0] = ax;
  j.axis[1] = ay;
  j.axis[2] = az;
  return spr_spec_add_joint(s, &j);
}

// The geared motor of the actuator tests (a 60 W DC motor, rotor 3.35e-6 kg m^2, behind a 66:1
// gearbox of 0.7e-7 kg m^2, flagged above 12 N m; PD kp 0.5 N m/rad, kd as given, at the motor
// shaft). The motorised plugins name no motor, so every test that uses one sets it; the tests'
// expected numbers were derived with these values. Tendons also get a 20 mm motor pulley.
static inline void fx_geared_motor(sprSpec* s, int a, double kd) {
  const sprActuatorPlugin* p = spr_spec_actuator_plugin(s, a);
  const int tendon = p && strncmp(p->name, "tendon", 6) == 0;
  const struct {
    const char* k;
    double v;
  } kv[] = {{"N", 66},  {"J_rotor", 3.35e-6}, {"J_gear", 0.7e-7}, {"kp", 0.5},
            {"kd", kd}, {"tau_limit", 12},    {"r_motor", 0.02}};
  for (int i = 0; i < (int)(sizeof kv / sizeof kv[0]) - !tendon; i++)
    if (spr_spec_set_actuator_param(s, a, kv[i].k, kv[i].v) != SPR_OK) fail_msg("%s", spr_spec_error(s));
}

// SPRUNG_TEST_BACKEND=native (tests/CMakeLists.txt's <suite>_native entries) runs a suite on the
// native backend: every model a test compiles through here takes it
static inline void fx_backend_from_env(sprSpec* s) {
  const char* b = getenv("SPRUNG_TEST_BACKEND");
  if (!b || !b[0]) return;
  sprOptions o = spr_spec_options(s);
  if (spr_backend_from_name(b, &o.backend) != SPR_OK) fail_msg("SPRUNG_TEST_BACKEND=%s: unknown backend", b);
  spr_spec_set_options(s, &o);
}

static inline sprModel* fx_compile(sprSpec* s) {
  char err[SPR_ERROR_SIZE];
  fx_backend_from_env(s);
  sprModel* m = spr_compile(s, err, sizeof err);
  if (!m) fail_msg("compile failed: %s", err);
  return m;
}

static inline sprData* fx_data(const sprModel* m) {
  char err[SPR_ERROR_SIZE];
  sprData* d = spr_data_new(m, err, sizeof err);
  if (!d) fail_msg("data failed: %s", err);
  return d;
}

static inline void fx_set_dt(sprSpec* s, double dt, sprIntegrator in) {
  sprOptions o = spr_spec_options(s);
  o.timestep = dt;
  o.integrator = in;
  spr_spec_set_options(s, &o);
}

// FNV-1a over the bits of an array of doubles
static inline uint64_t fx_hash(const double* v, int n, uint64_t h) {
  const unsigned char* p = (const unsigned char*)v;
  for (size_t i = 0; i < (size_t)n * sizeof(double); i++) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

// deterministic pseudo-random numbers in [-1, 1]
static inline double fx_rand(uint64_t* s) {
  *s = *s * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(*s >> 11) / (double)(1ull << 53) * 2.0 - 1.0;
}

// the largest |a[k]| and |a[k] - b[k]| over n entries (the agreement checks' norm)
static inline double fx_maxabs(const double* a, int n) {
  double x = 0;
  for (int k = 0; k < n; k++) x = fmax(x, fabs(a[k]));
  return x;
}

static inline double fx_maxdiff(const double* a, const double* b, int n) {
  double x = 0;
  for (int k = 0; k < n; k++) x = fmax(x, fabs(a[k] - b[k]));
  return x;
}

#endif
