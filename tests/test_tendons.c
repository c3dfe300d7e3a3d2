/* labels: unit;validation -- sprung tests, test_tendons.c: the tendon, tendon2, rasat, lasat and
 * olasat plugins against their seed equations (seed 000 eq. 1-12, 26-29; seed 003), finite
 * differences of their own energy and torque, BioBiped1's published joint stiffnesses, input
 * validation and the energy ledger (issue 5 acceptance). */
#include <stdlib.h>

#include "fixtures.h"
#include "sprung/robots/biobiped1_tendons.h"
#include "sprung/robots/olasat_controller.h"
#include "sprung/asat.h"
#include "sprung/tendon.h"
#include "sprung/units.h"

#define DEG (M_PI / 180.0)

typedef struct {
  const char* k;
  double v;
} KV;

static void set_params(sprSpec* s, int a, const KV* kv, int n) {
  for (int i = 0; i < n; i++)
    if (spr_spec_set_actuator_param(s, a, kv[i].k, kv[i].v) != SPR_OK) fail_msg("%s", spr_spec_error(s));
}
#define NKV(a) ((int)(sizeof(a) / sizeof((a)[0])))

// base welded to the world and one link on a hinge about y (or a slider along x); COM L below
static sprSpec* spec1(int prismatic, double mass, double L) {
  sprSpec* s = spr_spec_new();
  sprBodyDef base = fx_body("base", 1, 0, 0, 0, 1e-2), link = fx_body("link", mass, 0, 0, -L, 1e-3);
  spr_spec_add_body(s, &base);
  spr_spec_add_body(s, &link);
  int j =
      fx_joint(s, "j", prismatic ? SPR_JOINT_PRISMATIC : SPR_JOINT_REVOLUTE, 0, 1, 0, 0, 0, prismatic, !prismatic, 0);
  spr_spec_joint(s, j)->limited = 0;
  return s;
}

// base, link1 on hinge j1, link2 on hinge j2 (both about y)
static sprSpec* spec2(void) {
  sprSpec* s = spr_spec_new();
  sprBodyDef base = fx_body("base", 1, 0, 0, 0, 1e-2), l1 = fx_body("link1", 1.0, 0, 0, -0.2, 1e-3),
             l2 = fx_body("link2", 0.5, 0, 0, -0.15, 1e-3);
  spr_spec_add_body(s, &base);
  spr_spec_add_body(s, &l1);
  spr_spec_add_body(s, &l2);
  int a = fx_joint(s, "j1", SPR_JOINT_REVOLUTE, 0, 1, 0, 0, 0, 0, 1, 0);
  int b = fx_joint(s, "j2", SPR_JOINT_REVOLUTE, 1, 2, 0, 0, -0.4, 0, 1, 0);
  spr_spec_joint(s, a)->limited = 0;
  spr_spec_joint(s, b)->limited = 0;
  return s;
}

// a tendon or tendon2 with the tests' geared motor (fixtures.h; kd 2.5e-3 N m s/rad)
static int add_tendon(sprSpec* s, const char* plugin, const char* name, const int* joints, int nj) {
  int a = spr_spec_add_actuator(s, plugin, name, joints, nj);
  if (a != SPR_NONE) fx_geared_motor(s, a, 0.0025);
  return a;
}

static int add1(sprSpec* s, const char* plugin, const KV* kv, int n) {
  int j = 0;
  int a = strncmp(plugin, "tendon", 6) == 0 ? add_tendon(s, plugin, "act", &j, 1)
                                            : spr_spec_add_actuator(s, plugin, "act", &j, 1);
  if (a == SPR_NONE) fail_msg("%s", spr_spec_error(s));
  set_params(s, a, kv, n);
  return a;
}

static sprModel* build1(const char* plugin, int prismatic, const KV* kv, int n) {
  sprSpec* s = spec1(prismatic, 1.0, 0.3);
  add1(s, plugin, kv, n);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  return m;
}

// evaluate the model at joint position q (velocity qd) and return the actuator's telemetry
static const sprActuatorTelemetry* at(const sprModel* m, sprData* d, double q, double qd) {
  d->q[0] = q;
  d->qd[0] = qd;
  assert_int_equal(spr_forward(m, d), SPR_OK);
  return &d->act[0];
}

static void adjust_ok(const sprModel* m, sprData* d, double value) {
  double w = NAN;
  if (spr_asat_adjust(m, d, 0, value, &w) != SPR_OK) fail_msg("%s", d->error);
  assert_near(spr_asat_setting(m, d, 0), value, 0);
  assert_near(w, 0, 0); // adjusted unloaded: no work
}

// ================================================================= RASAT, seed 000 eq. 1-3

// eq. 3, written independently: T / (K1 d_max^2) as a function of theta, d/d_max, mu, l/d_max
static double rasat_eq3(double th, double dr, double mu, double lr) {
  double t = tan(th);
  if (dr == 0 || lr / dr > t) return t * dr * dr;
  return (mu + 1) * t * dr * dr - mu * lr * dr;
}

static const double R_K1 = 2000.0, R_DMAX = 0.05;

static sprModel* rasat_model(double mu) {
  const KV kv[] = {{"k1", R_K1}, {"mu", mu}, {"l", 0.1 * R_DMAX}, {"d", R_DMAX}, {"d_max", R_DMAX}, {"rest", 0.0}};
  return build1("rasat", 0, kv, NKV(kv));
}

// Figs. 2 and 3 (mu = 5, l/d_max = 0.1): theta = 5..15 deg in 1 deg steps, d/d_max = 0.1..1 in
// 0.1 steps. The plugin's torque index -tau/(K1 d_max^2), read through the library, equals eq. 3.
static void test_rasat_figs_2_3(void** state) {
  (void)state;
  sprModel* m = rasat_model(5);
  sprData* d = fx_data(m);
  int both = 0, one = 0;
  for (int i = 1; i <= 10; i++) {
    double dr = 0.1 * i;
    at(m, d, 0, 0); // links aligned: unloaded, so the distance may change
    adjust_ok(m, d, dr * R_DMAX);
    for (int deg = 5; deg <= 15; deg++) {
      double th = deg * DEG;
      double idx = -at(m, d, th, 0)->tau[0] / (R_K1 * R_DMAX * R_DMAX);
      double ref = rasat_eq3(th, dr, 5, 0.1);
      assert_near(idx, ref, 1e-12 * fabs(ref) + 1e-15);
      // bidirectional: the mirror deflection gives the mirror torque
      assert_near(-at(m, d, -th, 0)->tau[0] / (R_K1 * R_DMAX * R_DMAX), -ref, 1e-12 * fabs(ref) + 1e-15);
      if (d->act[0].extra[3] > 0)
        both++;
      else
        one++;
    }
  }
  assert_true(both > 20 && one > 20); // the grid covers both branches of eq. 1
  spr_data_free(d);
  spr_model_free(m);
}

// Fig. 4: d/d_max = 0.8, l/d_max = 0.1, mu = 0..5, theta 0..15 deg.
static void test_rasat_fig_4(void** state) {
  (void)state;
  for (int mu = 0; mu <= 5; mu++) {
    sprModel* m = rasat_model(mu);
    sprData* d = fx_data(m);
    adjust_ok(m, d, 0.8 * R_DMAX);
    for (int h = 0; h <= 30; h++) {
      double th = 0.5 * h * DEG;
      double idx = -at(m, d, th, 0)->tau[0] / (R_K1 * R_DMAX * R_DMAX);
      double ref = rasat_eq3(th, 0.8, mu, 0.1);
      assert_near(idx, ref, 1e-12 * fabs(ref) + 1e-15);
    }
    spr_data_free(d);
    spr_model_free(m);
  }
}

// The slope change of Fig. 3 where spring 2 engages, tan theta* = l/d: the torque is
// continuous, the slope jumps from K1 d^2 sec^2 to (1 + mu) K1 d^2 sec^2 (from eq. 1), and
// theta* comes sooner for larger d (Fig. 3). Slopes by one-sided differences of the library's
// torque, and the plugin's "stiffness" channel.
static void test_rasat_engagement(void** state) {
  (void)state;
  const double mu = 5, l = 0.1 * R_DMAX;
  sprModel* m = rasat_model(mu);
  sprData* d = fx_data(m);
  double prev = INFINITY;
  for (int i = 2; i <= 10; i += 2) {
    double dd = 0.1 * i * R_DMAX, ts = atan(l / dd);
    assert_true(ts < prev);
    prev = ts;
    at(m, d, 0, 0);
    adjust_ok(m, d, dd);
    const double e = 1e-7, h = 1e-6;
    double Tm = -at(m, d, ts - e, 0)->tau[0];
    assert_near(d->act[0].extra[3], 0, 0);
    double km = d->act[0].extra[1];
    double Tp = -at(m, d, ts + e, 0)->tau[0];
    assert_near(d->act[0].extra[3], 1, 0);
    double kp = d->act[0].extra[1];
    assert_near(Tp, Tm, 1e-5 * fabs(Tm)); // continuous: only the O(e) change
    double sec2 = 1 + (l / dd) * (l / dd);
    assert_rel(km, R_K1 * dd * dd * sec2, 1e-6);
    assert_rel(kp, (1 + mu) * R_K1 * dd * dd * sec2, 1e-6);
    double sm = (-at(m, d, ts - e, 0)->tau[0] + at(m, d, ts - e - h, 0)->tau[0]) / h;
    double sp = (-at(m, d, ts + e + h, 0)->tau[0] + at(m, d, ts + e, 0)->tau[0]) / h;
    assert_rel(sm, R_K1 * dd * dd * sec2, 1e-4);
    assert_rel(sp, (1 + mu) * R_K1 * dd * dd * sec2, 1e-4);
  }
  spr_data_free(d);
  spr_model_free(m);
}

// E_elastic is the potential of eq. 1 at fixed d: tau = -dE/dtheta in both branches.
static void test_rasat_energy(void** state) {
  (void)state;
  sprModel* m = rasat_model(5);
  sprData* d = fx_data(m);
  adjust_ok(m, d, 0.7 * R_DMAX);
  const double h = 1e-6;
  for (int deg = -30; deg <= 30; deg += 3) {
    double th = deg * DEG + 0.01;
    double tau = at(m, d, th, 0)->tau[0];
    double dE = (at(m, d, th + h, 0)->E_elastic - at(m, d, th - h, 0)->E_elastic) / (2 * h);
    assert_near(tau, -dE, 1e-6 * fabs(tau) + 1e-9);
  }
  spr_data_free(d);
  spr_model_free(m);
}

// ================================================================= LASAT, seed 000 eq. 4-10

static const double L_KS2 = 5000.0, L_LS = 0.01, L_R = 0.03, L_REST = 0.2;

// eq. 10, written independently: F / (K_s2 Ls) as a function of d/Ls, rho, lambda
static double lasat_eq10(double x, double rho, double lam) {
  double xs = (1 + (rho - 1) * lam) / rho;
  if (x <= 0) return 0; // unidirectional compression tendon
  if (x <= xs) return x * rho / (1 + (rho - 1) * lam);
  return 1 + rho / (1 - lam) * (x - xs);
}

static sprModel* lasat_model(double rho) {
  // sign -1 on a rotary joint: d = -R (q - rest), so the mapping is exercised with a sign flip
  const KV kv[] = {{"k_s2", L_KS2}, {"rho", rho},     {"lambda", 0.5}, {"Ls", L_LS},
                   {"R", L_R},      {"rest", L_REST}, {"sign", -1}};
  return build1("lasat", 0, kv, NKV(kv));
}

static double lasat_force(const sprModel* m, sprData* d, double defl) {
  const double arm = -L_R;
  return -at(m, d, L_REST + defl / arm, 0)->tau[0] / arm;
}

// Fig. 7: K_eq / K_s2 = rho / (1 + (rho - 1) lambda) (eq. 8), rho = 1..5, lambda = 0.1..0.9,
// measured below the shut length as F/d and as the plugin's stiffness channel.
static void test_lasat_fig_7(void** state) {
  (void)state;
  for (int rho = 1; rho <= 5; rho++) {
    sprModel* m = lasat_model(rho);
    sprData* d = fx_data(m);
    double last = INFINITY;
    for (int i = 1; i <= 9; i++) {
      double lam = 0.1 * i;
      at(m, d, L_REST, 0);
      adjust_ok(m, d, lam);
      double ref = rho / (1 + (rho - 1) * lam);
      double defl = 0.3 * L_LS * (1 + (rho - 1) * lam) / rho; // 30 % of the way to the shut length
      double F = lasat_force(m, d, defl);
      assert_near(F / defl / L_KS2, ref, 1e-12 * ref);
      assert_near(d->act[0].extra[1] / L_KS2, ref, 1e-12 * ref);
      assert_near(d->act[0].extra[3], 0, 0);
      if (rho > 1) assert_true(ref < last); // stiffness falls with lambda (Fig. 7)
      last = ref;
    }
    spr_data_free(d);
    spr_model_free(m);
  }
}

// Fig. 8: rho = 5, lambda = 0.1..0.9, F/(K_s2 Ls) over d/Ls = -0.2..2 against eq. 10, and the
// shut-length transition at d/Ls = (1 + (rho - 1) lambda)/rho: force index 1 there, slope
// rho/(1 + (rho - 1) lambda) before, rho/(1 - lambda) after.
static void test_lasat_fig_8(void** state) {
  (void)state;
  const double rho = 5;
  sprModel* m = lasat_model(rho);
  sprData* d = fx_data(m);
  int shut = 0;
  for (int i = 1; i <= 9; i++) {
    double lam = 0.1 * i;
    at(m, d, L_REST, 0);
    adjust_ok(m, d, lam);
    for (int k = -10; k <= 100; k++) {
      double x = 0.02 * k;
      double idx = lasat_force(m, d, x * L_LS) / (L_KS2 * L_LS);
      double ref = lasat_eq10(x, rho, lam);
      assert_near(idx, ref, 1e-12 * fabs(ref) + 1e-14);
      shut += d->act[0].extra[3] > 0;
    }
    double xs = (1 + (rho - 1) * lam) / rho, e = 1e-7, h = 1e-6;
    assert_near(lasat_force(m, d, xs * L_LS) / (L_KS2 * L_LS), 1.0, 1e-12);
    double Fm = lasat_force(m, d, (xs - e) * L_LS), Fmm = lasat_force(m, d, (xs - e - h) * L_LS);
    double Fp = lasat_force(m, d, (xs + e) * L_LS), Fpp = lasat_force(m, d, (xs + e + h) * L_LS);
    assert_rel((Fm - Fmm) / (h * L_LS) / L_KS2, rho / (1 + (rho - 1) * lam), 1e-6);
    assert_rel((Fpp - Fp) / (h * L_LS) / L_KS2, rho / (1 - lam), 1e-6);
  }
  assert_true(shut > 100);
  spr_data_free(d);
  spr_model_free(m);
}

static void test_lasat_energy(void** state) {
  (void)state;
  sprModel* m = lasat_model(3);
  sprData* d = fx_data(m);
  at(m, d, L_REST, 0);
  adjust_ok(m, d, 0.35);
  const double h = 1e-7;
  for (int k = 1; k < 40; k++) {
    double q = L_REST - 0.02 * k; // d = -R (q - rest) > 0: through the shut length
    double tau = at(m, d, q, 0)->tau[0];
    double dE = (at(m, d, q + h, 0)->E_elastic - at(m, d, q - h, 0)->E_elastic) / (2 * h);
    assert_near(tau, -dE, 1e-6 * fabs(tau) + 1e-9);
  }
  spr_data_free(d);
  spr_model_free(m);
}

// ================================================================= OLASAT, seed 000 eq. 11-12

static const double O_K = 3000.0, O_A = 0.01, O_R = 0.04, O_NEUTRAL = 0.3;

// eq. 12, written independently: F / (K_sp1 a) as a function of d/a
static double olasat_eq12(double x, double eta) {
  if (x <= 0) return 0; // unidirectional
  return x < 1 ? x : 1 + (1 + eta) * (x - 1);
}

static sprModel* olasat_model(double tol, double a_max) {
  // a_max = 0 leaves the default (unlimited travel)
  const KV kv[] = {{"k", O_K},          {"eta", 5}, {"R", O_R},      {"neutral", O_NEUTRAL},
                   {"adjust_tol", tol}, {"a", O_A}, {"a_max", a_max}};
  return build1("olasat", 0, kv, NKV(kv) - (a_max > 0 ? 0 : 1));
}

static double olasat_force(const sprModel* m, sprData* d, double defl) {
  return -at(m, d, O_NEUTRAL + defl / O_R, 0)->tau[0] / O_R;
}

// Fig. 11 (eta = 5): F/(K_sp1 a) over d/a = -0.5..2.5 equals eq. 12; the slope switches from 1
// to 1 + eta = 6 at d = a.
static void test_olasat_fig_11(void** state) {
  (void)state;
  sprModel* m = olasat_model(0, 0);
  sprData* d = fx_data(m);
  for (int k = -10; k <= 50; k++) {
    double x = 0.05 * k;
    double idx = olasat_force(m, d, x * O_A) / (O_K * O_A);
    assert_near(idx, olasat_eq12(x, 5), 1e-12 * fabs(idx) + 1e-14);
    assert_near(d->act[0].extra[3], x >= 1, 0);
  }
  const double e = 1e-7, h = 1e-6;
  double sm = (olasat_force(m, d, (1 - e) * O_A) - olasat_force(m, d, (1 - e - h) * O_A)) / (h * O_A);
  double sp = (olasat_force(m, d, (1 + e + h) * O_A) - olasat_force(m, d, (1 + e) * O_A)) / (h * O_A);
  assert_rel(sm / O_K, 1.0, 1e-6);
  assert_rel(sp / O_K, 6.0, 1e-6);
  // energy: tau = -dE/dq on both sides of the engagement
  for (int k = 1; k < 30; k++) {
    double q = O_NEUTRAL + 0.1 * k * O_A / O_R + 1e-4;
    double tau = at(m, d, q, 0)->tau[0];
    double dE = (at(m, d, q + 1e-7, 0)->E_elastic - at(m, d, q - 1e-7, 0)->E_elastic) / 2e-7;
    assert_near(tau, -dE, 1e-6 * fabs(tau) + 1e-9);
  }
  spr_data_free(d);
  spr_model_free(m);
}

// The offset is a state a controller changes between steps: refused while loaded (seed 000:
// adjusted during swing only), accepted unloaded, outside the travel refused; with a load
// tolerance the elastic-energy change is reported; RK4 keeps the setting constant.
static void test_olasat_adjust(void** state) {
  (void)state;
  double w;
  sprModel* m = olasat_model(0, 0.02);
  sprData* d = fx_data(m);
  at(m, d, O_NEUTRAL + 0.5 * O_A / O_R, 0); // loaded
  assert_int_equal(spr_asat_adjust(m, d, 0, 0.005, &w), SPR_ERR_INVALID);
  assert_contains(d->error, "loaded");
  assert_near(spr_asat_setting(m, d, 0), O_A, 0);
  at(m, d, O_NEUTRAL - 0.1, 0); // unloaded side of the neutral position
  adjust_ok(m, d, 0.005);
  assert_near(olasat_force(m, d, 0.0075), O_K * 0.005 + 6 * O_K * 0.0025, 1e-9); // engages at the new a
  assert_int_equal(spr_asat_adjust(m, d, 0, 0.03, NULL), SPR_ERR_INVALID);
  assert_contains(d->error, "travel");
  // the setting survives integration
  for (int i = 0; i < 50; i++) assert_int_equal(spr_step(m, d), SPR_OK);
  assert_near(spr_asat_setting(m, d, 0), 0.005, 0);
  spr_data_free(d);
  spr_model_free(m);
  // with adjust_tol = 1000 N a loaded change is accepted; its work is the jump of E_elastic,
  // K_sp2 ((d - a1)^2 - (d - a0)^2) / 2 at d = 0.015
  m = olasat_model(1000, 0);
  d = fx_data(m);
  at(m, d, O_NEUTRAL + 0.015 / O_R, 0);
  if (spr_asat_adjust(m, d, 0, 0.012, &w) != SPR_OK) fail_msg("%s", d->error);
  assert_near(w, 0.5 * 5 * O_K * (0.003 * 0.003 - 0.005 * 0.005), 1e-12);
  spr_data_free(d);
  spr_model_free(m);
}

// ================================================================= OLASAT controller, eq. 26-29

// Hand computation (seed 000 section 6 values: m2 = 1 kg, l2 = 1 m, g = 9.81 m/s^2,
// phi0 = 11.7 deg, HS theta1 = 15 deg; zeta = K1 R^2/(m2 l2 g) = 0.5 and eta = 4 give
// K_sp2 R^2 = 4 * 0.5 * 9.81 = 19.62 N m, i.e. R = 0.05 m, K_sp2 = 7848 N/m).
//  Case 1, MD theta2_dot = -1.2 rad/s, K_t = 0, adaptive gain K_adjust = 3 * 1 * 1.2 = 3.6:
//   cos 11.7 deg = 0.9792228106, sin = 0.2027872954, 1 - cos = 0.02077718938
//   eq. 27: EN theta2_dot^2 = 1.44 + 2 * 9.81 * 0.02077718938 = 1.847648456 -> 1.359282331 rad/s
//   vertical speed l2 * 1.359282331 * 0.2027872954 = 0.2756451875 m/s, m2 v^2 = 0.07598026942 J
//   eq. 28: sqrt(3.6 / (0.0025 * 7848)) = sqrt(0.1834862385) = 0.4283529369,
//           dvartheta = 0.4283529369 * sqrt(0.07598026942) = 0.4283529369 * 0.2756451875 = 0.1180734256 rad
//   eq. 29: a/R = 0.2617993878 - 0.1180734256 = 0.1437259622 rad (8.2349 deg), a = 7.186298109 mm
//  Case 2, MD theta2_dot = +0.8 rad/s, K_t = 50 N/m, dL_col = 0.02 m, dL_dss = 0.01 m, K_adjust = 2:
//   EN theta2_dot^2 = 0.64 + 0.4076484556 = 1.047648456 -> 1.023546997; v = 0.2075623272,
//   m2 v^2 = 0.04308211969; K_t (dL_col^2 - dL_dss^2) = 50 * 3e-4 = 0.015 J; radicand 0.02808211969
//   sqrt(2 / 19.62) = 0.3192754284; dvartheta = 0.3192754284 * 0.1675772177 = 0.05350328397 rad
//   a/R = 0.2617993878 - 0.05350328397 = 0.2082961038 rad, a = 10.41480519 mm
//  Case 3, MD theta2_dot = -2.5, phi0 = 20 deg, HS theta1 = 5 deg, K_t = 0: K_adjust = 7.5,
//   EN theta2_dot^2 = 6.25 + 19.62 * 0.06030737921 = 7.433230780, v = 2.726395199 * 0.3420201433
//   = 0.9324820767, dvartheta = sqrt(7.5/19.62) * 0.9324820767 = 0.6182742085 * 0.9324820767
//   = 0.5765296179 rad > 5 deg = 0.08726646260 rad: a/R = -0.4892631553 < 0, a clamped to 0.
//  Case 4: K_t = 200 N/m in case 2's geometry stores 0.06 J > 0.0431 J: negative radicand, refused.
static void test_olasat_controller(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  sprOlasatInput in = {.theta2_dot_md = -1.2,
                       .phi0 = 11.7 * DEG,
                       .theta1_hs = 15 * DEG,
                       .K_t = 0,
                       .dL_col = 0,
                       .dL_dss = 0,
                       .m2 = 1,
                       .l2 = 1,
                       .g = 9.81,
                       .K_sp2 = 7848,
                       .R = 0.05,
                       .K_adjust = NAN};
  sprOlasatOutput out;
  assert_int_equal(spr_olasat_offset(&in, &out, err, sizeof err), SPR_OK);
  assert_rel(out.K_adjust, 3.6, 1e-12);
  assert_rel(out.theta2_dot_en, 1.359282331, 1e-9);
  assert_rel(out.dvartheta, 0.1180734256, 1e-9);
  assert_rel(out.a_over_R, 0.1437259622, 1e-9);
  assert_rel(out.a, 7.186298109e-3, 1e-9);
  assert_int_equal(out.clamped, 0);

  in.theta2_dot_md = 0.8;
  in.K_t = 50;
  in.dL_col = 0.02;
  in.dL_dss = 0.01;
  in.K_adjust = 2;
  assert_int_equal(spr_olasat_offset(&in, &out, err, sizeof err), SPR_OK);
  assert_rel(out.theta2_dot_en, 1.023546997, 1e-9);
  assert_rel(out.dvartheta, 0.05350328397, 1e-9);
  assert_rel(out.a, 10.41480519e-3, 1e-9);

  sprOlasatInput c3 = {.theta2_dot_md = -2.5,
                       .phi0 = 20 * DEG,
                       .theta1_hs = 5 * DEG,
                       .m2 = 1,
                       .l2 = 1,
                       .g = 9.81,
                       .K_sp2 = 7848,
                       .R = 0.05,
                       .K_adjust = NAN};
  assert_int_equal(spr_olasat_offset(&c3, &out, err, sizeof err), SPR_OK);
  assert_rel(out.K_adjust, 7.5, 1e-12);
  assert_rel(out.dvartheta, 0.5765296179, 1e-9);
  assert_rel(out.a_over_R, -0.4892631553, 1e-9);
  assert_int_equal(out.clamped, 1);
  assert_near(out.a, 0, 0);

  in.K_t = 200;
  assert_int_equal(spr_olasat_offset(&in, &out, err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, "K_t");
  in.K_t = 0;
  in.R = 0;
  assert_int_equal(spr_olasat_offset(&in, &out, err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, "R");
}

// ================================================================= tendon: slack, energy, stiffness

// A slack tendon gives no force and no torque, and its damper does nothing while slack; taut
// and shortening fast, the damper may cancel the spring but never pushes.
static void test_tendon_slack(void** state) {
  (void)state;
  const KV kv[] = {{"k", 5000}, {"c", 50}, {"sign", 1}, {"q0", 0.2}, {"r", 0.04}};
  sprModel* m = build1("tendon", 0, kv, NKV(kv));
  sprData* d = fx_data(m);
  const sprActuatorTelemetry* t = at(m, d, 0.1, 3.0); // slack, lengthening
  assert_near(t->tau[0], 0, 0);
  assert_near(t->extra[0], 0, 0);
  assert_near(t->E_elastic, 0, 0);
  assert_near(t->P_dissipated, 0, 0);
  assert_true(isnan(t->tau_gearbox)); // passive: no motor
  t = at(m, d, 0.3, -100);            // taut (s = 4 mm, 20 N) but shortening at 4 m/s: c s_dot = -200 N
  assert_near(t->tau[0], 0, 0);
  assert_true(t->P_dissipated >= 0);
  t = at(m, d, 0.3, 1.0); // taut, lengthening: F = 20 N + 50 * 0.04 N
  assert_near(t->extra[0], 22.0, 1e-12);
  assert_near(t->tau[0], -22.0 * 0.04, 1e-12);
  spr_data_free(d);
  spr_model_free(m);

  // an active tendon slackened by its motor (take-up -10 mm)
  const KV ka[] = {{"k", 5000}, {"sign", -1}, {"q0", 0.0}, {"r", 0.04}, {"active", 1}};
  m = build1("tendon", 0, ka, NKV(ka));
  d = fx_data(m);
  d->x[0] = -0.01;
  t = at(m, d, -0.1, 0); // stretch 4 mm - 10 mm < 0
  assert_near(t->tau[0], 0, 0);
  assert_near(t->tau_gearbox, 0, 0);
  spr_data_free(d);
  spr_model_free(m);

  // biarticular: slack at one joint's angle even though the other joint stretches it a little
  sprSpec* s = spec2();
  int js[2] = {0, 1};
  int a = add_tendon(s, "tendon2", "gas", js, 2);
  const KV k2[] = {{"k", 4000}, {"sign", 1}, {"q0", 0}, {"r", 0.03}, {"sign_2", -1}, {"q0_2", 0}, {"r_2", 0.05}};
  set_params(s, a, k2, NKV(k2));
  m = fx_compile(s);
  spr_spec_free(s);
  d = fx_data(m);
  d->q[0] = 0.1; // +3 mm
  d->q[1] = 0.1; // -5 mm
  d->qd[0] = 2.0;
  assert_int_equal(spr_forward(m, d), SPR_OK);
  assert_near(d->act[0].tau[0], 0, 0);
  assert_near(d->act[0].tau[1], 0, 0);
  assert_true(d->act[0].extra[1] < 0);
  spr_data_free(d);
  spr_model_free(m);
}

// tau_j = -dE/dq_j and the stiffness channels = -dtau_j/dq_j by central differences of what the
// library reports, at states with the motor take-up x held fixed.
static void check_fd(const sprModel* m, sprData* d, const double* q, const double* qd, double u) {
  const int nj = m->act_njoint[0];
  const double h = 1e-6;
  for (int j = 0; j < nj; j++) {
    for (int k = 0; k < nj; k++) {
      d->q[k] = q[k];
      d->qd[k] = qd[k];
    }
    if (m->nx) d->x[0] = u;
    assert_int_equal(spr_forward(m, d), SPR_OK);
    sprActuatorTelemetry t0 = d->act[0];
    assert_true(t0.extra[0] > 1.0); // taut
    d->q[j] = q[j] + h;
    assert_int_equal(spr_forward(m, d), SPR_OK);
    sprActuatorTelemetry tp = d->act[0];
    d->q[j] = q[j] - h;
    assert_int_equal(spr_forward(m, d), SPR_OK);
    sprActuatorTelemetry tm = d->act[0];
    d->q[j] = q[j];
    double dE = (tp.E_elastic - tm.E_elastic) / (2 * h);
    double dtau = (tp.tau[j] - tm.tau[j]) / (2 * h);
    double K = nj == 2 ? t0.extra[4 + j] : t0.extra[3];
    int damped = qd[j] != 0;
    if (!damped) assert_rel(t0.tau[j], -dE, 1e-6);
    assert_rel(K, -dtau, 1e-6);
  }
}

static void test_tendon_energy_and_stiffness(void** state) {
  (void)state;
  // pulley, with pretension
  const KV kp[] = {{"k", 7900}, {"sign", -1}, {"q0", -0.5}, {"r", 0.0666}, {"pretension", 15}};
  sprModel* m = build1("tendon", 0, kp, NKV(kp));
  sprData* d = fx_data(m);
  double q = -0.9, z = 0;
  check_fd(m, d, &q, &z, 0);
  spr_data_free(d);
  spr_model_free(m);
  // lever: hole at 30 mm, anchor 250 mm away, 1.2 rad between them at q0
  const KV kl[] = {{"k", 6000}, {"sign", -1}, {"q0", 0.1}, {"geom", 1}, {"r", 0.03}, {"L", 0.25}, {"phi0", 1.2}};
  m = build1("tendon", 0, kl, NKV(kl));
  d = fx_data(m);
  for (double qq = -1.2; qq < 0.0; qq += 0.3) check_fd(m, d, &qq, &z, 0);
  spr_data_free(d);
  spr_model_free(m);
  // lever, active with a fixed take-up, damped and moving (the channel includes the c d2l/dq2 qd term)
  const KV ka[] = {{"k", 6000},   {"c", 40},  {"sign", 1},   {"q0", 0.1},  {"geom", 1},
                   {"r", 0.0466}, {"L", 0.2}, {"phi0", 2.0}, {"active", 1}};
  m = build1("tendon", 0, ka, NKV(ka));
  d = fx_data(m);
  q = 0.4;
  check_fd(m, d, &q, &z, 0.004);
  double qd = 0.7;
  check_fd(m, d, &q, &qd, 0.004);
  spr_data_free(d);
  spr_model_free(m);
  // biarticular: lever at the first joint, pulley at the second
  sprSpec* s = spec2();
  int js[2] = {0, 1};
  int a = add_tendon(s, "tendon2", "gas", js, 2);
  const KV k2[] = {{"k", 4000},   {"sign", 1},    {"q0", 0},     {"geom", 1},     {"r", 0.03},  {"L", 0.3},
                   {"phi0", 1.4}, {"sign_2", -1}, {"q0_2", 0.2}, {"r_2", 0.0596}, {"active", 1}};
  set_params(s, a, k2, NKV(k2));
  m = fx_compile(s);
  spr_spec_free(s);
  d = fx_data(m);
  double q2[2] = {0.3, -0.2}, z2[2] = {0, 0};
  check_fd(m, d, q2, z2, 0.002);
  spr_data_free(d);
  spr_model_free(m);
}

// The public static stiffness (motor fixed) equals the finite-difference Jacobian of the torques
// the library computes, including the off-diagonal coupling of a biarticular tendon.
static void test_tendon_stiffness_api(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  sprSpec* s = spec2();
  int js[2] = {0, 1};
  int a = add_tendon(s, "tendon2", "gas", js, 2);
  const KV k2[] = {{"k", 4000},   {"sign", 1},    {"q0", 0},     {"geom", 1},     {"r", 0.03},  {"L", 0.3},
                   {"phi0", 1.4}, {"sign_2", -1}, {"q0_2", 0.2}, {"r_2", 0.0596}, {"active", 1}};
  set_params(s, a, k2, NKV(k2));
  sprModel* m = fx_compile(s);
  sprData* d = fx_data(m);
  const double q[2] = {0.3, -0.2}, u = 0.002, h = 1e-6;
  double K[4];
  if (spr_tendon_stiffness(s, a, q, &u, K, err, sizeof err) != SPR_OK) fail_msg("%s", err);
  assert_true(fabs(K[1]) > 1.0);  // coupled
  assert_near(K[1], K[2], 1e-12); // symmetric
  for (int j = 0; j < 2; j++) {
    double tp[2], tm[2];
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      d->q[0] = q[0];
      d->q[1] = q[1];
      d->q[j] += sgn * h;
      d->qd[0] = d->qd[1] = 0;
      d->x[0] = u;
      d->xd[0] = 0;
      assert_int_equal(spr_forward(m, d), SPR_OK);
      double* t = sgn > 0 ? tp : tm;
      t[0] = d->act[0].tau[0];
      t[1] = d->act[0].tau[1];
    }
    for (int i = 0; i < 2; i++) assert_rel(K[i * 2 + j], -(tp[i] - tm[i]) / (2 * h), 1e-6);
  }
  spr_data_free(d);
  spr_model_free(m);
  spr_spec_free(s);
}

// ================================================================= tendon: motor statics

// An active tendon initialised at q = target delivers exactly `hold` and its motor is at rest
// (B u_dd = 0); the gearbox carries the cable force times r_motor / ratio.
static void test_tendon_hold(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  sprSpec* s = spec1(0, 1.0, 0.3);
  spr_spec_joint(s, 0)->q0 = -0.4;
  const KV kv[] = {{"k", 7900},      {"sign", -1},  {"q0", -1.4},       {"r", 0.0666},  {"active", 1},
                   {"target", -0.4}, {"hold", 2.5}, {"r_motor", 0.015}, {"ratio", 1.5}, {"pretension", 5}};
  int a = add1(s, "tendon", kv, NKV(kv));
  sprModel* m = fx_compile(s);
  sprData* d = fx_data(m);
  assert_int_equal(spr_forward(m, d), SPR_OK);
  const sprActuatorTelemetry* t = &d->act[0];
  assert_near(t->tau[0], 2.5, 1e-9);
  assert_near(d->xdd[0], 0, 1e-6);
  double F = 2.5 / spr_biobiped1_attach_radius(5);
  assert_near(t->extra[0], F, 1e-9);
  assert_near(t->tau_gearbox, F * 0.015 / 1.5, 1e-9);
  assert_near(t->tau_motor, t->tau_gearbox, 1e-9);
  double ueq, uset;
  assert_int_equal(spr_tendon_setpoint(m->act_plugin[0], m->act_param, &ueq, &uset, err, sizeof err), SPR_OK);
  assert_near(d->x[0], ueq, 1e-12);
  assert_true(uset > ueq); // the PD setpoint leads the position by F / (z^2 kp)
  sprTendonState st;
  double qq = -0.4;
  assert_int_equal(spr_tendon_spec_eval(s, a, &qq, NULL, &st, err, sizeof err), SPR_OK);
  assert_near(st.tau[0], 2.5, 1e-9);
  spr_data_free(d);
  spr_model_free(m);
  spr_spec_free(s);
}

// ================================================================= BioBiped1, seed 003

// Seed 003 section III.C: Set 1 gives 36 N m/rad at the knee (VAS + PL) and 19 N m/rad at the
// ankle (SOL + TA); Set 2 gives 56 and 56. Drop configuration: hip 10 deg, knee -25 deg, ankle
// -14 deg (the hip does not enter these monoarticular pairs); motors fixed at the setpoints that
// hold the configuration. The loads the motors hold are the robot's (gravity compensation); two
// different assumed standing loads are used, and the stiffness must come out the same for both.
static void test_biobiped_stiffness(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  const double knee = -25 * DEG, ankle = -14 * DEG;
  const double published[2][2] = {{36, 19}, {56, 56}};
  // N m: knee extension (positive) and ankle plantarflexion (negative: one pitch sense)
  const double loads[2][2] = {{3.0, -2.0}, {0.5, -8.0}};
  for (int set = 1; set <= 2; set++) {
    for (int L = 0; L < 2; L++) {
      sprSpec* s = spr_spec_new();
      sprBodyDef b0 = fx_body("thigh", 1, 0, 0, 0, 1e-2), b1 = fx_body("shank", 1, 0, 0, -0.2, 1e-2),
                 b2 = fx_body("foot", 0.3, 0.05, 0, 0, 1e-3);
      spr_spec_add_body(s, &b0);
      spr_spec_add_body(s, &b1);
      spr_spec_add_body(s, &b2);
      int jk = fx_joint(s, "knee", SPR_JOINT_REVOLUTE, 0, 1, 0, 0, -0.3, 0, 1, 0);
      int ja = fx_joint(s, "ankle", SPR_JOINT_REVOLUTE, 1, 2, 0, 0, -0.3, 0, 1, 0);
      spr_spec_joint(s, jk)->q0 = knee;
      spr_spec_joint(s, ja)->q0 = ankle;
      const char* names[4] = {"VAS", "PL", "SOL", "TA"};
      int act[4];
      for (int i = 0; i < 4; i++) {
        int j = i < 2 ? jk : ja;
        act[i] = add_tendon(s, "tendon", names[i], &j, 1);
        if (spr_biobiped1_tendon_preset(s, act[i], names[i], set, err, sizeof err) != SPR_OK) fail_msg("%s", err);
      }
      // the passive partners at the drop configuration are both stretched: PL by 60 deg (Set 2: 50)
      // of knee extension beyond q0, TA by 24 deg (34) of plantarflexion beyond q0
      sprTendonState pl, ta, vas, sol;
      assert_int_equal(spr_tendon_spec_eval(s, act[1], &knee, NULL, &pl, err, sizeof err), SPR_OK);
      assert_int_equal(spr_tendon_spec_eval(s, act[3], &ankle, NULL, &ta, err, sizeof err), SPR_OK);
      assert_true(pl.taut);
      assert_true(ta.taut);
      assert_true(pl.tau[0] < 0 && ta.tau[0] > 0); // PL flexes the knee, TA dorsiflexes the ankle
      // the motors hold the configuration: VAS balances PL plus the load, SOL TA plus the load
      set_params(s, act[0], (KV[]){{"target", knee}, {"hold", loads[L][0] - pl.tau[0]}}, 2);
      set_params(s, act[2], (KV[]){{"target", ankle}, {"hold", loads[L][1] - ta.tau[0]}}, 2);
      assert_int_equal(spr_tendon_spec_eval(s, act[0], &knee, NULL, &vas, err, sizeof err), SPR_OK);
      assert_int_equal(spr_tendon_spec_eval(s, act[2], &ankle, NULL, &sol, err, sizeof err), SPR_OK);
      assert_true(vas.taut && sol.taut);
      assert_near(vas.tau[0] + pl.tau[0], loads[L][0], 1e-9);
      assert_near(sol.tau[0] + ta.tau[0], loads[L][1], 1e-9);
      double k[4];
      for (int i = 0; i < 4; i++) {
        const double* q = i < 2 ? &knee : &ankle;
        if (spr_tendon_stiffness(s, act[i], q, NULL, &k[i], err, sizeof err) != SPR_OK) fail_msg("%s", err);
      }
      double kk = k[0] + k[1], ka = k[2] + k[3];
      print_message(
          "BioBiped1 set %d (loads %.1f, %.1f N m): knee %.3f N m/rad (published %.0f, %+.2f %%), ankle "
          "%.3f N m/rad (published %.0f, %+.2f %%)\n",
          set, loads[L][0], loads[L][1], kk, published[set - 1][0], 100 * (kk / published[set - 1][0] - 1), ka,
          published[set - 1][1], 100 * (ka / published[set - 1][1] - 1));
      assert_rel(kk, published[set - 1][0], 0.05);
      assert_rel(ka, published[set - 1][1], 0.05);
      // the same numbers from a running model initialised in the configuration (stiffness channel)
      sprModel* m = fx_compile(s);
      sprData* d = fx_data(m);
      assert_int_equal(spr_forward(m, d), SPR_OK);
      assert_rel(d->act[0].extra[3] + d->act[1].extra[3], kk, 1e-9);
      assert_rel(d->act[2].extra[3] + d->act[3].extra[3], ka, 1e-9);
      spr_data_free(d);
      spr_model_free(m);
      spr_spec_free(s);
    }
  }
}

// The motors' holds set to the gravity torques of the configuration (spr_bias_forces at rest)
// give an exact static equilibrium through the whole dynamics, motor coordinates included: the
// leg stays put. Gravity points up here, so that the extensors VAS and SOL carry the load as
// they do when the robot stands; hanging (gravity down), the knee needs more flexing torque
// than PL gives and the ankle a dorsiflexing one from the slack TA, which an extensor cannot
// supply: validate refuses that hold.
static sprSpec* leg_spec(double gz) {
  sprSpec* s = spr_spec_new();
  sprOptions o = spr_spec_options(s);
  o.gravity[2] = gz;
  o.timestep = 5e-5;
  spr_spec_set_options(s, &o);
  sprBodyDef b0 = fx_body("thigh", 2, 0, 0, 0, 1e-2), b1 = fx_body("shank", 1, 0, 0, -0.15, 5e-3),
             b2 = fx_body("foot", 0.3, 0.04, 0, 0, 5e-4);
  spr_spec_add_body(s, &b0);
  spr_spec_add_body(s, &b1);
  spr_spec_add_body(s, &b2);
  int jk = fx_joint(s, "knee", SPR_JOINT_REVOLUTE, 0, 1, 0, 0, -0.3, 0, 1, 0);
  int ja = fx_joint(s, "ankle", SPR_JOINT_REVOLUTE, 1, 2, 0, 0, -0.3, 0, 1, 0);
  spr_spec_joint(s, jk)->q0 = -25 * DEG;
  spr_spec_joint(s, ja)->q0 = -14 * DEG;
  const char* names[4] = {"VAS", "PL", "SOL", "TA"};
  char err[SPR_ERROR_SIZE];
  for (int i = 0; i < 4; i++) {
    int j = i < 2 ? jk : ja;
    int a = add_tendon(s, "tendon", names[i], &j, 1);
    if (spr_biobiped1_tendon_preset(s, a, names[i], 1, err, sizeof err) != SPR_OK) fail_msg("%s", err);
  }
  return s;
}

// set the active tendons' target/hold from the gravity torques; returns the status of the compile
static sprModel* leg_hold(sprSpec* s, char* err, size_t n) {
  const double knee = -25 * DEG, ankle = -14 * DEG;
  sprModel* m0 = fx_compile(s); // holds still 0: valid, only for the bias forces
  sprData* d0 = fx_data(m0);
  double b[2];
  assert_int_equal(spr_bias_forces(m0, d0, b), SPR_OK); // at rest: the torques that hold the pose
  spr_data_free(d0);
  spr_model_free(m0);
  sprTendonState pl, ta;
  assert_int_equal(spr_tendon_spec_eval(s, 1, &knee, NULL, &pl, err, n), SPR_OK);
  assert_int_equal(spr_tendon_spec_eval(s, 3, &ankle, NULL, &ta, err, n), SPR_OK);
  set_params(s, 0, (KV[]){{"target", knee}, {"hold", b[0] - pl.tau[0]}}, 2);
  set_params(s, 2, (KV[]){{"target", ankle}, {"hold", b[1] - ta.tau[0]}}, 2);
  return spr_compile(s, err, n);
}

static void test_biobiped_holds_pose(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  sprSpec* s = leg_spec(+9.81);
  sprModel* m = leg_hold(s, err, sizeof err);
  if (!m) fail_msg("%s", err);
  sprData* d = fx_data(m);
  const double q0[2] = {d->q[0], d->q[1]};
  double dev = 0;
  for (int i = 0; i < 20000; i++) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    dev = fmax(dev, fmax(fabs(d->q[0] - q0[0]), fabs(d->q[1] - q0[1])));
  }
  assert_true(d->act[0].extra[0] > 1 && d->act[2].extra[0] > 0.1); // VAS and SOL carry load
  if (!(dev < 1e-12)) fail_msg("the pose drifted by %.3g rad in 1 s", dev);
  spr_data_free(d);
  spr_model_free(m);
  spr_spec_free(s);
  s = leg_spec(-9.81);
  m = leg_hold(s, err, sizeof err);
  if (m) {
    spr_model_free(m);
    fail_msg("hanging: expected the VAS hold to be refused");
  }
  assert_contains(err, "'hold'");
  spr_spec_free(s);
}

// ================================================================= bad input

static void expect_compile_error(sprSpec* s, const char* needle) {
  char err[SPR_ERROR_SIZE];
  sprModel* m = spr_compile(s, err, sizeof err);
  if (m) {
    spr_model_free(m);
    fail_msg("compiled, expected an error containing '%s'", needle);
  }
  assert_contains(err, needle);
}

static void test_bad_input(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  // range and finiteness at set time, naming the parameter
  sprSpec* s = spec1(0, 1, 0.3);
  int j = 0, a = add_tendon(s, "tendon", "t", &j, 1);
  assert_int_equal(spr_spec_set_actuator_param(s, a, "k", -7900), SPR_ERR_INVALID);
  assert_contains(spr_spec_error(s), "'k'");
  assert_int_equal(spr_spec_set_actuator_param(s, a, "q0", NAN), SPR_ERR_INVALID);
  assert_contains(spr_spec_error(s), "'q0'");
  assert_int_equal(spr_spec_set_actuator_param(s, a, "r", -0.01), SPR_ERR_INVALID);
  assert_contains(spr_spec_error(s), "'r'");
  assert_int_equal(spr_spec_set_actuator_param(s, a, "c", -1), SPR_ERR_INVALID);
  assert_contains(spr_spec_error(s), "'c'");
  expect_compile_error(s, "'k'"); // still required
  // cross-parameter checks by validate, at compile
  set_params(s, a, (KV[]){{"k", 7900}, {"q0", 0}, {"sign", 1}, {"r", 0.05}}, 4);
  sprModel* m = spr_compile(s, err, sizeof err);
  if (!m) fail_msg("%s", err);
  spr_model_free(m);
  const struct {
    KV kv;
    const char* needle;
  } bad[] = {
      {{"geom", 0.5}, "'geom'"},     {{"sign", 0}, "'sign'"},   {{"k", 0}, "'k'"},
      {{"active", 0.5}, "'active'"}, {{"hold", 1.0}, "'hold'"}, // passive tendon with a hold torque
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    double keep = spr_spec_actuator_param(s, a, bad[i].kv.k);
    set_params(s, a, &bad[i].kv, 1);
    expect_compile_error(s, bad[i].needle);
    set_params(s, a, (KV[]){{bad[i].kv.k, keep}}, 1);
  }
  set_params(s, a, (KV[]){{"r", 0}}, 1);
  expect_compile_error(s, "'r'");
  set_params(s, a, (KV[]){{"r", 0.05}, {"geom", 1}, {"L", 0.05}}, 3); // anchor on the hole circle
  expect_compile_error(s, "'L'");
  set_params(s, a, (KV[]){{"L", 0.3}, {"phi0", 0}}, 2);
  expect_compile_error(s, "'phi0'");
  set_params(s, a, (KV[]){{"phi0", 1.5}, {"active", 1}, {"hold", 3.0}}, 3); // sign +1 pulls toward -q
  expect_compile_error(s, "'hold'");
  set_params(s, a, (KV[]){{"hold", -3.0}, {"tau_max", 0.01}}, 2); // 60 N needs 1.2 N m at the gearbox
  expect_compile_error(s, "tau_max");
  set_params(s, a, (KV[]){{"tau_max", 1e9}, {"r_motor", 0}}, 2);
  expect_compile_error(s, "'r_motor'");
  set_params(s, a, (KV[]){{"r_motor", 0.02}, {"kp", 0}}, 2); // an active tendon needs its position loop
  expect_compile_error(s, "'kp'");
  spr_spec_free(s);
  // a tendon on a slider
  s = spec1(1, 1, 0.3);
  a = add_tendon(s, "tendon", "t", &j, 1);
  set_params(s, a, (KV[]){{"k", 7900}, {"q0", 0}, {"sign", 1}, {"r", 0.05}}, 4);
  expect_compile_error(s, "prismatic");
  spr_spec_free(s);
  // validate itself, called as a shared-object caller would: non-finite and negative values
  const sprActuatorPlugin* p = spr_plugin_find("tendon");
  double v[64];
  for (int k = 0; k < p->nparam; k++) v[k] = isnan(p->params[k].dflt) ? 1 : p->params[k].dflt;
  v[spr_plugin_param_index(p, "r")] = 0.05;
  assert_int_equal(p->validate(v, 1, NULL, err, sizeof err), 0);
  v[spr_plugin_param_index(p, "q0")] = INFINITY;
  assert_int_equal(p->validate(v, 1, NULL, err, sizeof err), 1);
  assert_contains(err, "'q0'");
  v[spr_plugin_param_index(p, "q0")] = 0;
  v[spr_plugin_param_index(p, "k")] = -1;
  assert_int_equal(p->validate(v, 1, NULL, err, sizeof err), 1);
  assert_contains(err, "'k'");
  v[spr_plugin_param_index(p, "k")] = 7900;
  v[spr_plugin_param_index(p, "r")] = 0;
  assert_int_equal(p->validate(v, 1, NULL, err, sizeof err), 1);
  assert_contains(err, "'r'");
  // the ASATs
  s = spec1(0, 1, 0.3);
  a = spr_spec_add_actuator(s, "rasat", "r", &j, 1);
  set_params(s, a, (KV[]){{"k1", 1000}, {"mu", 5}, {"l", 0.005}, {"d", 0.06}, {"d_max", 0.05}}, 5);
  expect_compile_error(s, "'d'");
  spr_spec_remove_actuator(s, a);
  a = spr_spec_add_actuator(s, "lasat", "l", &j, 1);
  set_params(s, a, (KV[]){{"k_s2", 1000}, {"rho", 3}, {"lambda", 1}, {"Ls", 0.01}, {"R", 0.03}}, 5);
  expect_compile_error(s, "'lambda'");
  spr_spec_remove_actuator(s, a);
  a = spr_spec_add_actuator(s, "olasat", "o", &j, 1);
  assert_int_equal(spr_spec_set_actuator_param(s, a, "eta", -5), SPR_ERR_INVALID);
  assert_contains(spr_spec_error(s), "'eta'");
  set_params(s, a, (KV[]){{"k", 1000}, {"eta", 5}, {"a", 0.01}}, 3);
  expect_compile_error(s, "'R'"); // no pulley on a rotary joint
  spr_spec_free(s);
  // presets
  s = spec1(0, 1, 0.3);
  a = add_tendon(s, "tendon", "t", &j, 1);
  assert_int_equal(spr_biobiped1_tendon_preset(s, a, "GAS", 1, err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, "GAS");
  assert_int_equal(spr_biobiped1_tendon_preset(s, a, "VAS", 3, err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, "set 3");
  assert_true(isnan(spr_biobiped1_attach_radius(0)) && isnan(spr_biobiped1_attach_radius(SPR_BIOBIPED1_NATTACH + 1)));
  spr_spec_free(s);
}

// Users enter stiffness in N/mm and angles in degrees: the unit parser converts N/mm for a
// parameter whose unit is N/m, in the URDF as on the command line.
static void test_units(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  double v;
  assert_int_equal(spr_parse_quantity("7.9N/mm", "N/m", &v, err, sizeof err), SPR_OK);
  assert_near(v, 7900, 1e-9);
  assert_int_equal(spr_parse_quantity("7.9N/mm", "rad", &v, err, sizeof err), SPR_ERR_INVALID);
  // forces and torques: 700N and 1.4kN for a force, N*m for a torque; N is not N/m
  assert_int_equal(spr_parse_quantity("700N", "N", &v, err, sizeof err), SPR_OK);
  assert_near(v, 700, 1e-12);
  assert_int_equal(spr_parse_quantity("1.4kN", "N", &v, err, sizeof err), SPR_OK);
  assert_near(v, 1400, 1e-9);
  assert_int_equal(spr_parse_quantity("12Nm", "N*m", &v, err, sizeof err), SPR_OK);
  assert_near(v, 12, 1e-12);
  assert_int_equal(spr_parse_quantity("700N", "N/m", &v, err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, "does not fit");
  const char* xml =
      "<robot name='leg' xmlns:sprung='https://sprung.dev/urdf'>"
      "<link name='thigh'><inertial><mass value='1'/><inertia ixx='1e-2' iyy='1e-2' izz='1e-2'/></inertial></link>"
      "<link name='shank'><inertial><mass value='1'/><inertia ixx='1e-2' iyy='1e-2' izz='1e-2'/></inertial></link>"
      "<joint name='knee' type='continuous'><parent link='thigh'/><child link='shank'/><axis xyz='0 1 0'/></joint>"
      "<sprung:actuator plugin='tendon' name='vas' joint='knee' k='7.9N/mm' q0='-85deg' sign='-1' r='55mm'/>"
      "</robot>";
  sprSpec* s = spr_urdf_parse(xml, strlen(xml), "leg.urdf", err, sizeof err);
  if (!s) fail_msg("%s", err);
  int a = spr_spec_find_actuator(s, "vas");
  assert_near(spr_spec_actuator_param(s, a, "k"), 7900, 1e-9);
  assert_near(spr_spec_actuator_param(s, a, "q0"), -85 * DEG, 1e-15);
  assert_near(spr_spec_actuator_param(s, a, "r"), 0.055, 1e-15);
  spr_spec_free(s);
}

// ================================================================= energy ledger

// A pendulum (1 kg at 0.3 m, gravity) held by a passive tendon that is taut only on one side of
// its swing: released from 0.6 rad on the slack side, it swings into the tendon and back.
// The tendon force k max(0, s) is continuous but its slope jumps at s = 0, so at each crossing
// the solution (q, qd) is only C^1 (the third derivative of q jumps): an RK4 step straddling the
// kink integrates a kinked integrand and commits an O(h^2) local energy error instead of O(h^5).
// The residual is then set by the few crossings, not by the run length, and converges at about
// second order: 8x smaller h gives ~100x less (measured 119x pulley, 108x lever), not the ~3e4x
// RK4 shows on the same pendulum when the tendon never goes slack. At h = 5e-5 s it is ~2e-8 of
// the peak energy; 1e-4 s gives ~1e-7, 2.5e-4 s already ~1.5e-6.
// mode 0: pulley, 1: lever, 2: pulley that stays taut (small swing about its equilibrium)
static double tendon_ledger(double h, int mode, double T, int* crossings, double* peak_out) {
  sprSpec* s = spec1(0, 1.0, 0.3);
  spr_spec_joint(s, 0)->q0 = mode == 2 ? 0.93 : 0.6; // mode 2: equilibrium 0.83 rad, tendon taut below 1 rad
  fx_set_dt(s, h, SPR_INTEGRATOR_RK4);
  if (mode == 1)
    add1(s, "tendon",
         (KV[]){{"k", 5000}, {"sign", -1}, {"q0", 0.0}, {"geom", 1}, {"r", 0.04}, {"L", 0.2}, {"phi0", 1.3}}, 7);
  else
    add1(s, "tendon", (KV[]){{"k", 5000}, {"sign", -1}, {"q0", mode == 2 ? 1.0 : 0.0}, {"r", 0.05}}, 4);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  sprEnergy e;
  double worst = 0, peak = 0;
  int n = 0, taut = mode == 2;
  long steps = (long)(T / h + 0.5);
  for (long i = 0; i < steps; i++) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    spr_energy(m, d, &e);
    worst = fmax(worst, fabs(e.residual));
    peak = fmax(peak, fmax(e.kinetic, e.elastic_actuator));
    int now = d->act[0].extra[0] > 0;
    n += now != taut;
    taut = now;
  }
  *crossings = n;
  *peak_out = peak;
  spr_data_free(d);
  spr_model_free(m);
  return worst / peak;
}

static void test_tendon_ledger(void** state) {
  (void)state;
  int n;
  double peak;
  for (int mode = 0; mode < 2; mode++) {
    double coarse = tendon_ledger(4e-4, mode, 3.0, &n, &peak);
    double fine = tendon_ledger(5e-5, mode, 3.0, &n, &peak);
    print_message(
        "%s tendon pendulum, RK4, 3 s, %d slack/taut crossings, peak energy %.3f J: ledger residual "
        "%.3g (h = 4e-4 s), %.3g (h = 5e-5 s) of peak; ratio %.0f for 8x smaller h\n",
        mode ? "lever" : "pulley", n, peak, coarse, fine, coarse / fine);
    assert_true(n >= 6);
    if (!(fine < 1e-6)) fail_msg("ledger residual %.3g of peak energy at h = 5e-5 s", fine);
    // about second order (64x), far from RK4's smooth-case order
    assert_true(coarse / fine > 20 && coarse / fine < 2000);
  }
  // the same pendulum with the tendon always taut: RK4's own order (energy error ~h^5, 32x per halving)
  double c = tendon_ledger(8e-3, 2, 3.0, &n, &peak), f = tendon_ledger(4e-3, 2, 3.0, &n, &peak);
  print_message("always-taut tendon pendulum: residual %.3g (h = 8e-3 s), %.3g (h = 4e-3 s); ratio %.1f\n", c, f,
                c / f);
  assert_int_equal(n, 0);
  assert_true(c / f > 20);
}

// An active tendon: the motor's PD does work (P_motor) and its friction and the spring damper
// dissipate; the ledger E - E0 - W_motor + W_diss closes as well.
static void test_tendon_ledger_active(void** state) {
  (void)state;
  sprSpec* s = spec1(0, 1.0, 0.3);
  spr_spec_joint(s, 0)->q0 = 0.3;
  fx_set_dt(s, 1e-5, SPR_INTEGRATOR_RK4);
  add1(s, "tendon",
       (KV[]){{"k", 5000},
              {"c", 5},
              {"sign", -1},
              {"q0", 0.0},
              {"r", 0.05},
              {"active", 1},
              {"target", 0.0},
              {"hold", 0.3},
              {"b", 1e-5},
              {"kp", 0.01},
              {"kd", 2e-4}},
       11);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  sprEnergy e;
  double worst = 0, peak = 0;
  for (int i = 0; i < 100000; i++) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    spr_energy(m, d, &e);
    worst = fmax(worst, fabs(e.residual));
    peak = fmax(peak, fmax(e.kinetic, e.elastic_actuator));
  }
  assert_true(e.dissipated_actuator > 1e-3);
  assert_true(fabs(e.work_motor) > 1e-3);
  print_message(
      "active tendon pendulum, RK4 h = 1e-5 s, 1 s: ledger residual %.3g of peak energy %.3f J (motor work "
      "%.4f J, dissipated %.4f J)\n",
      worst / peak, peak, e.work_motor, e.dissipated_actuator);
  if (!(worst < 1e-6 * peak)) fail_msg("ledger residual %.3g of peak energy", worst / peak);
  spr_data_free(d);
  spr_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rasat_figs_2_3),
      cmocka_unit_test(test_rasat_fig_4),
      cmocka_unit_test(test_rasat_engagement),
      cmocka_unit_test(test_rasat_energy),
      cmocka_unit_test(test_lasat_fig_7),
      cmocka_unit_test(test_lasat_fig_8),
      cmocka_unit_test(test_lasat_energy),
      cmocka_unit_test(test_olasat_fig_11),
      cmocka_unit_test(test_olasat_adjust),
      cmocka_unit_test(test_olasat_controller),
      cmocka_unit_test(test_tendon_slack),
      cmocka_unit_test(test_tendon_energy_and_stiffness),
      cmocka_unit_test(test_tendon_stiffness_api),
      cmocka_unit_test(test_tendon_hold),
      cmocka_unit_test(test_biobiped_stiffness),
      cmocka_unit_test(test_biobiped_holds_pose),
      cmocka_unit_test(test_bad_input),
      cmocka_unit_test(test_units),
      cmocka_unit_test(test_tendon_ledger),
      cmocka_unit_test(test_tendon_ledger_active),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
