/* labels: unit;validation -- sprung tests, test_losses.c: actuation losses (gearbox efficiency and friction, tendon damping, capstan friction)
 * against closed forms: gearbox efficiency driving and backdriven (stiff, bsea, active tendon),
 * no-load Coulomb friction, capstan friction of a cable on guides (Euler-Eytelwein e^{mu theta}),
 * tendon damping as a damped oscillator, and the energy ledger with every loss on; and the drop
 * analyzer's bounce criteria (item 5) against the default run's own bounces. */
#include <stdlib.h>

#include "fixtures.h"
#include "sprung/robots/robots.h"

typedef struct {
  const char* k;
  double v;
} KV;

static void set_kv(sprSpec* s, int a, const KV* kv, int n) {
  for (int i = 0; i < n; i++)
    if (spr_spec_set_actuator_param(s, a, kv[i].k, kv[i].v) != SPR_OK)
      fail_msg("%s = %g: %s", kv[i].k, kv[i].v, spr_spec_error(s));
}
#define SET(s, a, ...) set_kv(s, a, (KV[]){__VA_ARGS__}, (int)(sizeof((KV[]){__VA_ARGS__}) / sizeof(KV)))

// a disc of inertia I about a vertical axis (gravity does no work), joint "j" free
static sprSpec* disc(double I) {
  sprSpec* s = spr_spec_new();
  sprBodyDef base = fx_body("base", 1, 0, 0, 0, 1), d = fx_body("disc", 2.0, 0, 0, 0, I);
  spr_spec_add_body(s, &base);
  spr_spec_add_body(s, &d);
  int j = fx_joint(s, "j", SPR_JOINT_REVOLUTE, 0, 1, 0, 0, 0, 0, 0, 1);
  spr_spec_joint(s, j)->limited = 0;
  return s;
}

static int add(sprSpec* s, const char* plugin) {
  int j = 0;
  int a = spr_spec_add_actuator(s, plugin, "act", &j, 1);
  if (a == SPR_NONE) fail_msg("%s", spr_spec_error(s));
  fx_geared_motor(s, a, 0);
  return a;
}

static sprModel* compile_free(sprSpec* s) {
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  return m;
}

// ---------------------------------------------------------------- gearbox efficiency

// stiff: the PD torque tau_m = z^2 kp (target - q) enters the meshes (kd = b = 0, so it does not
// depend on qd). Driving (tau_m qd > 0) the joint receives eta tau_m; backdriven (tau_m qd < 0)
// the joint must push tau_m / eta_back through the meshes to turn the motor. Beyond the
// regularisation band these are exact; the dissipation is |tau_joint - tau_m| |qd|.
static void test_gear_efficiency_stiff(void** state) {
  (void)state;
  const double eta = 0.7, eta_b = 0.57, ratio = 1.3, z = 66 * ratio, kp = 0.5;
  sprSpec* s = disc(0.05);
  int a = add(s, "stiff");
  SET(s, a, {"ratio", ratio}, {"eta", eta}, {"eta_back", eta_b}, {"w_s", 0.05}, {"target", 0.2});
  sprModel* m = compile_free(s);
  sprData* d = fx_data(m);
  const double q = 0.19, tm = z * z * kp * (0.2 - q); // > 0
  d->q[0] = q;
  d->qd[0] = 0.5; // driving: output speed 0.5 rad/s, 10 x w_s / ratio
  assert_int_equal(spr_forward(m, d), SPR_OK);
  print_message("stiff, tau_m %.4f N m: driving %.6f (eta tau_m %.6f), ", tm, d->act[0].tau[0], eta * tm);
  assert_rel(d->act[0].tau[0], eta * tm, 1e-12);
  assert_rel(d->act[0].P_dissipated, (1 - eta) * tm * 0.5, 1e-12);
  assert_rel(d->act[0].tau_motor, tm / ratio, 1e-12); // the motor's own torque is unchanged
  d->qd[0] = -0.5;                                    // backdriven
  assert_int_equal(spr_forward(m, d), SPR_OK);
  print_message("backdriven %.6f (tau_m / eta_back %.6f)\n", d->act[0].tau[0], tm / eta_b);
  assert_rel(d->act[0].tau[0], tm / eta_b, 1e-12);
  assert_rel(d->act[0].P_dissipated, (1 / eta_b - 1) * tm * 0.5, 1e-12);
  // at rest the loss vanishes (no stiction): a held load keeps exactly the lossless torque
  d->qd[0] = 0;
  assert_int_equal(spr_forward(m, d), SPR_OK);
  assert_rel(d->act[0].tau[0], tm, 1e-15);
  // inside the band the loss grows linearly with the output speed
  d->qd[0] = 0.25 * 0.05 / ratio;
  assert_int_equal(spr_forward(m, d), SPR_OK);
  assert_rel(d->act[0].tau[0], tm - 0.25 * (1 - eta) * tm, 1e-12);
  spr_data_free(d);
  spr_model_free(m);
}

// bsea: the spring load tau_s = k (psi - q) is the output-side mesh torque. With the motor
// unpowered (kp = kd = b = c = 0) the rotor's acceleration shows the loss: driving the spring
// (tau_s psid > 0) the motor side must supply tau_s / eta, so B psidd = -tau_s / eta;
// backdriven by the spring the motor side receives eta_back tau_s, B psidd = -eta_back tau_s.
static void test_gear_efficiency_bsea(void** state) {
  (void)state;
  const double eta = 0.7, eta_b = 0.57, k = 87, ratio = 2.34, z = 66 * ratio;
  const double B = z * z * (3.35e-6 + 0.7e-7);
  sprSpec* s = disc(0.05);
  int a = add(s, "bsea");
  SET(s, a, {"k", k}, {"kp", 0}, {"ratio", ratio}, {"eta", eta}, {"eta_back", eta_b});
  sprModel* m = compile_free(s);
  sprData* d = fx_data(m);
  const double ts = k * 0.05;
  d->q[0] = 0;
  d->x[0] = 0.05;
  for (int dir = 1; dir >= -1; dir -= 2) {
    d->xd[0] = dir * 1.0; // 1 rad/s at the joint side: 2.34 rad/s at the gearbox output, >> w_s
    assert_int_equal(spr_forward(m, d), SPR_OK);
    double want = dir > 0 ? -ts / eta : -eta_b * ts;
    print_message("bsea tau_s %.3f N m, %s: B psidd %.6f N m (closed form %.6f)\n", ts,
                  dir > 0 ? "driving" : "backdriven", B * d->xdd[0], want);
    assert_rel(B * d->xdd[0], want, 1e-12);
    assert_rel(d->act[0].tau[0], ts, 1e-15); // the joint sees the spring, whatever the gearbox loses
    assert_rel(d->act[0].P_dissipated, fabs(want + ts) * 1.0, 1e-12);
  }
  spr_data_free(d);
  spr_model_free(m);
}

// No-load Coulomb friction tau_c (given at the gearbox output) on a stiff joint at its target
// (no PD torque): the joint sees -tau_c ratio sign(qd) beyond the band, proportionally inside it.
static void test_gear_coulomb(void** state) {
  (void)state;
  const double tc = 0.28, ratio = 2.0, ws = 0.1;
  sprSpec* s = disc(0.05);
  int a = add(s, "stiff");
  SET(s, a, {"ratio", ratio}, {"tau_c", tc}, {"w_s", ws});
  sprModel* m = compile_free(s);
  sprData* d = fx_data(m);
  const double v[3] = {1.0, -1.0, 0.3 * ws / ratio}, want[3] = {-tc * ratio, tc * ratio, -0.3 * tc * ratio};
  for (int i = 0; i < 3; i++) {
    d->q[0] = 0;
    d->qd[0] = v[i];
    assert_int_equal(spr_forward(m, d), SPR_OK);
    assert_rel(d->act[0].tau[0], want[i], 1e-12); // kd = b = 0: the friction is all there is
  }
  spr_data_free(d);
  spr_model_free(m);
}

// An active tendon's motor with its take-up at the setpoint (hold = 0, kd = b = 0: the PD adds
// nothing) and the cable's force F = k s from a stretched joint: winding in against the cable
// (F u_dot > 0, driving) costs F / eta at the motor side, friction -(1/eta - 1) F; paying out
// (backdriven) the motor receives eta_back F, friction +(1 - eta_back) F. The friction is read
// off the rotor's balance: B (u_dd - u_dd at u_dot = 0).
static void test_gear_efficiency_tendon(void** state) {
  (void)state;
  const double eta = 0.75, eta_b = 0.6;
  sprSpec* s = disc(0.02);
  int a = add(s, "tendon");
  SET(s, a, {"k", 1e4}, {"sign", 1}, {"q0", 0}, {"r", 0.03}, {"active", 1}, {"target", 0}, {"eta", eta},
      {"eta_back", eta_b}, {"w_s", 0.05});
  sprModel* m = compile_free(s);
  sprData* d = fx_data(m);
  d->q[0] = 0.1; // s = 3 mm + take-up
  d->qd[0] = 0;
  d->xd[0] = 0;
  assert_int_equal(spr_forward(m, d), SPR_OK);
  const double rest = d->xdd[0], F = d->act[0].extra[0]; // lossless at u_dot = 0
  assert_true(F > 20);
  const double z = 66 / 0.02, B = z * z * (3.35e-6 + 0.7e-7);
  for (int dir = 1; dir >= -1; dir -= 2) {
    d->xd[0] = dir * 0.01; // 10 mm/s: 0.5 rad/s at the output pulley, 10 x w_s
    assert_int_equal(spr_forward(m, d), SPR_OK);
    double extra = B * (d->xdd[0] - rest); // what the gearbox adds to the rotor's balance
    double want = dir > 0 ? -(1 / eta - 1) * F : (1 - eta_b) * F;
    print_message("tendon F %.3f N, %s: gearbox friction %.6f N (closed form %.6f)\n", F,
                  dir > 0 ? "winding in" : "paying out", extra, want);
    assert_rel(extra, want, 1e-9);
  }
  spr_data_free(d);
  spr_model_free(m);
}

// ---------------------------------------------------------------- capstan

// A passive tendon (pulley r, stretched s = r q) over guides of wrap theta with friction mu:
// the joint pulls the cable out (qd > 0) against e^{mu theta} F and is pulled back (qd < 0)
// with e^{-mu theta} F, F = k s the spring's tension (Euler-Eytelwein); the ratio of the two
// torques is e^{2 mu theta}. The guides dissipate (e^{mu theta} - 1) F v.
static void test_capstan_ratio(void** state) {
  (void)state;
  const double k = 1e4, r = 0.03, mu = 0.2, wrap = M_PI, q = 0.1, F = k * r * q;
  sprSpec* s = disc(0.02);
  int j = 0;
  int a = spr_spec_add_actuator(s, "tendon", "cable", &j, 1);
  SET(s, a, {"k", k}, {"sign", 1}, {"q0", 0}, {"r", r}, {"mu", mu}, {"wrap", wrap}, {"v_s", 1e-3});
  sprModel* m = compile_free(s);
  sprData* d = fx_data(m);
  double tau[3];
  const double qd[3] = {1, -1, 0}; // cable speed r qd = 30 mm/s, 30 x v_s
  for (int i = 0; i < 3; i++) {
    d->q[0] = q;
    d->qd[0] = qd[i];
    assert_int_equal(spr_forward(m, d), SPR_OK);
    tau[i] = d->act[0].tau[0];
  }
  print_message(
      "capstan mu theta = %.4f: pulled out %.6f, released %.6f, at rest %.6f N m; ratio %.6f (e^{2 mu theta} = %.6f)\n",
      mu * wrap, tau[0], tau[1], tau[2], tau[0] / tau[1], exp(2 * mu * wrap));
  assert_rel(tau[2], -F * r, 1e-12);
  assert_rel(tau[0], -F * r * exp(mu * wrap), 1e-12);
  assert_rel(tau[1], -F * r * exp(-mu * wrap), 1e-12);
  d->qd[0] = 1;
  assert_int_equal(spr_forward(m, d), SPR_OK);
  assert_rel(d->act[0].P_dissipated, (exp(mu * wrap) - 1) * F * r * 1.0, 1e-12);
  d->qd[0] = -1;
  assert_int_equal(spr_forward(m, d), SPR_OK);
  assert_rel(d->act[0].P_dissipated, (1 - exp(-mu * wrap)) * F * r * 1.0, 1e-12);
  spr_data_free(d);
  spr_model_free(m);
}

// The tendon's `stiffness` channel stays the exact -d tau/dq with the capstan on: on a lever
// (moment arm varying with q, so the cable speed v = dl/dq qd depends on q) inside the
// regularisation band, against central differences of the torque at fixed qd.
static void test_capstan_stiffness(void** state) {
  (void)state;
  sprSpec* s = disc(0.02);
  int j = 0;
  int a = spr_spec_add_actuator(s, "tendon", "lever", &j, 1);
  SET(s, a, {"k", 1e4}, {"c", 3}, {"sign", 1}, {"q0", 0}, {"geom", 1}, {"r", 0.04}, {"L", 0.2}, {"phi0", 1.3},
      {"mu", 0.2}, {"wrap", M_PI}, {"v_s", 0.05});
  sprModel* m = compile_free(s);
  sprData* d = fx_data(m);
  const double q = 0.2, qd = 0.4, h = 1e-6;
  double t[2];
  for (int i = 0; i < 2; i++) {
    d->q[0] = q + (i ? -h : h);
    d->qd[0] = qd;
    assert_int_equal(spr_forward(m, d), SPR_OK);
    t[i] = d->act[0].tau[0];
  }
  d->q[0] = q;
  assert_int_equal(spr_forward(m, d), SPR_OK);
  const double K = d->act[0].extra[3], fd = -(t[0] - t[1]) / (2 * h), v = -d->act[0].extra[2] * qd;
  print_message(
      "lever with capstan, cable speed %.4f m/s (band %.2f): stiffness %.6f N m/rad, central difference %.6f\n", v,
      0.05, K, fd);
  assert_true(fabs(v) < 0.05); // inside the band: the direction blend's slope counts
  assert_rel(K, fd, 1e-6);
  spr_data_free(d);
  spr_model_free(m);
}

// ---------------------------------------------------------------- tendon damping

// A disc (inertia I) between two antagonistic pretensioned tendons (pulley r, stiffness k,
// damping c each) that stay taut: I qdd = -2 k r^2 q - 2 c r^2 qd, a damped oscillator with
// w0 = r sqrt(2 k / I), zeta = c r^2 / (I w0). Released from rest at x0:
// x(t) = x0 e^{-zeta w0 t} (cos wd t + zeta w0 / wd sin wd t). The energy the tendons dissipate
// must be the integral of c s_dot^2 over both, 2 c r^2 qd^2 (trapezoid over the test's own
// samples of qd), and the energy the oscillator lost, k r^2 x0^2 - E(t).
static void test_tendon_damping(void** state) {
  (void)state;
  const double I = 0.02, k = 1e4, r = 0.03, c = 8, P = 200, x0 = 0.1, T = 0.5, h = 1e-4;
  const double w0 = r * sqrt(2 * k / I), zeta = c * r * r / (I * w0), wd = w0 * sqrt(1 - zeta * zeta);
  sprSpec* s = disc(I);
  spr_spec_joint(s, 0)->q0 = x0;
  fx_set_dt(s, h, SPR_INTEGRATOR_RK4);
  int j = 0;
  for (int side = 0; side < 2; side++) {
    int a = spr_spec_add_actuator(s, "tendon", side ? "flexor" : "extensor", &j, 1);
    SET(s, a, {"k", k}, {"c", c}, {"pretension", P}, {"sign", side ? -1 : 1}, {"q0", 0}, {"r", r});
  }
  sprModel* m = compile_free(s);
  sprData* d = fx_data(m);
  double diss = 0, prev = 0, worst = 0;
  long n = (long)(T / h + 0.5);
  for (long i = 0; i < n; i++) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    double p = 2 * c * r * r * d->qd[0] * d->qd[0];
    diss += 0.5 * h * (prev + p);
    prev = p;
    double t = d->time, x = x0 * exp(-zeta * w0 * t) * (cos(wd * t) + zeta * w0 / wd * sin(wd * t));
    worst = fmax(worst, fabs(d->q[0] - x));
    assert_true(d->act[0].extra[0] > 0 && d->act[1].extra[0] > 0); // both taut throughout
  }
  sprEnergy e;
  spr_energy(m, d, &e);
  double x = d->q[0], lost = k * r * r * x0 * x0 - (0.5 * I * d->qd[0] * d->qd[0] + k * r * r * x * x);
  print_message(
      "damped tendons zeta %.4f, w0 %.2f rad/s, %.2f s: |q - closed form| <= %.2e rad; dissipated %.8f J "
      "(ledger), %.8f J (integral c v^2), %.8f J (energy lost)\n",
      zeta, w0, T, worst, e.dissipated_actuator, diss, lost);
  assert_true(worst < 1e-8);
  assert_rel(e.dissipated_actuator, diss, 1e-5); // the trapezoid's O(h^2) on a 30 rad/s signal
  assert_rel(e.dissipated_actuator, lost, 1e-8);
  spr_data_free(d);
  spr_model_free(m);
}

// Stretch-proportional damping F = k s + lambda s s_dot (the form of seed 003's contact law), two
// antagonist tendons pretensioned to s0 = P / k: for a small swing (r x0 << s0) each acts as a
// linear damper c = lambda s0, so one damped period Td loses E0 (1 - exp(-2 zeta w0 Td)), zeta =
// lambda s0 r^2 / (I w0); the ledger books exactly the energy the motion loses. lambda = 0 is
// the undamped law (bit-identical to before the parameter existed).
static void test_tendon_stretch_damping(void** state) {
  (void)state;
  const double I = 0.02, k = 1e4, r = 0.03, P = 200, s0 = P / k, lambda = 667, x0 = 0.02, h = 1e-5;
  const double w0 = r * sqrt(2 * k / I), zeta = lambda * s0 * r * r / (I * w0), wd = w0 * sqrt(1 - zeta * zeta);
  const double Td = 2 * M_PI / wd, E0 = k * r * r * x0 * x0;
  sprSpec* s = disc(I);
  spr_spec_joint(s, 0)->q0 = x0;
  fx_set_dt(s, h, SPR_INTEGRATOR_RK4);
  int j = 0;
  for (int side = 0; side < 2; side++) {
    int a = spr_spec_add_actuator(s, "tendon", side ? "flexor" : "extensor", &j, 1);
    SET(s, a, {"k", k}, {"lambda", lambda}, {"pretension", P}, {"sign", side ? -1 : 1}, {"q0", 0}, {"r", r});
  }
  sprModel* m = compile_free(s);
  sprData* d = fx_data(m);
  long n = (long)(Td / h + 0.5);
  for (long i = 0; i < n; i++) assert_int_equal(spr_step(m, d), SPR_OK);
  sprEnergy e;
  spr_energy(m, d, &e);
  double x = d->q[0], lost = E0 - (0.5 * I * d->qd[0] * d->qd[0] + k * r * r * x * x);
  double closed = E0 * (1 - exp(-2 * zeta * w0 * Td));
  print_message(
      "stretch-proportional tendon damping lambda %.0f N s/m^2 (c = lambda s0 = %.2f N s/m, zeta %.4f): one period "
      "loses %.6e J (ledger), %.6e J (motion), closed form %.6e J (%.2f %%)\n",
      lambda, lambda * s0, zeta, e.dissipated_actuator, lost, closed, 100 * (lost / closed - 1));
  assert_rel(e.dissipated_actuator, lost, 1e-6);
  assert_rel(lost, closed, 0.02); // r x0 / s0 = 3 %: the stretch's swing modulates c by that much
  spr_data_free(d);
  spr_model_free(m);
}

// ---------------------------------------------------------------- ledger with every loss

// A gravity pendulum on an active tendon with every loss on (gearbox efficiency both ways,
// no-load friction, tendon damping, capstan) next to a stiff and a b-SEA joint with losses: the
// ledger E - E0 - W_motor + W_dissipated closes to RK4's accuracy.
static void test_ledger_with_losses(void** state) {
  (void)state;
  for (int which = 0; which < 3; which++) {
    sprSpec* s = spr_spec_new();
    sprBodyDef base = fx_body("base", 1, 0, 0, 0, 1e-2), link = fx_body("link", 1.0, 0, 0, -0.3, 1e-3);
    spr_spec_add_body(s, &base);
    spr_spec_add_body(s, &link);
    int j = fx_joint(s, "j", SPR_JOINT_REVOLUTE, 0, 1, 0, 0, 0, 0, 1, 0);
    spr_spec_joint(s, j)->limited = 0;
    spr_spec_joint(s, j)->q0 = 0.3;
    fx_set_dt(s, 1e-5, SPR_INTEGRATOR_RK4);
    const char* pl = which == 0 ? "tendon" : which == 1 ? "stiff" : "bsea";
    int a = add(s, pl);
    SET(s, a, {"eta", 0.7}, {"eta_back", 0.57}, {"tau_c", 0.05}, {"w_s", 0.2});
    if (which == 0)
      SET(s, a, {"k", 5000}, {"c", 5}, {"sign", -1}, {"q0", 0.0}, {"r", 0.05}, {"active", 1}, {"hold", 0.3},
          {"kp", 0.01}, {"kd", 2e-4}, {"mu", 0.15}, {"wrap", M_PI / 2}, {"v_s", 5e-3});
    else if (which == 1)
      SET(s, a, {"kp", 1e-3}, {"kd", 2e-4}, {"target", 0.0});
    else
      SET(s, a, {"k", 20}, {"c", 0.05}, {"kp", 1e-2}, {"kd", 1e-4}, {"target", 0.0});
    sprModel* m = compile_free(s);
    sprData* d = fx_data(m);
    sprEnergy e;
    double worst = 0, peak = 0;
    for (int i = 0; i < 50000; i++) {
      assert_int_equal(spr_step(m, d), SPR_OK);
      spr_energy(m, d, &e);
      worst = fmax(worst, fabs(e.residual));
      peak = fmax(peak, e.kinetic + e.elastic);
    }
    print_message(
        "%s with losses, RK4 1e-5 s, 0.5 s: ledger residual %.3g of peak %.4f J (dissipated %.4f J, motor work %.4f "
        "J)\n",
        pl, worst / peak, peak, e.dissipated_actuator, e.work_motor);
    assert_true(e.dissipated_actuator > 1e-3);
    if (!(worst < 1e-6 * peak)) fail_msg("%s: ledger residual %.3g of peak", pl, worst / peak);
    spr_data_free(d);
    spr_model_free(m);
  }
}

// ---------------------------------------------------------------- bad input

static void test_loss_bad_input(void** state) {
  (void)state;
  static const struct {
    const char* plugin;
    const char* name;
    double v;
    const char* msg;
  } bad[] = {
      {"stiff", "eta", 0, "eta must be in (0, 1]"}, {"bsea", "eta_back", 0, "eta_back must be in (0, 1]"},
      {"stiff", "w_s", 0, "w_s must be"},           {"tendon", "v_s", 0, "'v_s' must be > 0"},
      {"tendon", "wrap", 200, "capstan ratio"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    sprSpec* s = disc(0.02);
    int a = add(s, bad[i].plugin);
    if (!strcmp(bad[i].plugin, "bsea")) SET(s, a, {"k", 87});
    if (!strcmp(bad[i].plugin, "tendon")) SET(s, a, {"k", 1e4}, {"sign", 1}, {"q0", 0}, {"r", 0.03}, {"mu", 0.2});
    SET(s, a, {bad[i].name, bad[i].v});
    char err[SPR_ERROR_SIZE] = "";
    sprModel* m = spr_compile(s, err, sizeof err);
    assert_null(m);
    assert_contains(err, bad[i].msg);
    spr_spec_free(s);
  }
  // out of the declared range: refused when set, naming the parameter
  sprSpec* s = disc(0.02);
  int a = add(s, "stiff");
  assert_int_not_equal(spr_spec_set_actuator_param(s, a, "eta", 1.5), SPR_OK);
  assert_contains(spr_spec_error(s), "eta");
  spr_spec_free(s);
}

// ---------------------------------------------------------------- bounce criteria

// The b-SEA robot at 15 cm bounces three times with flights that shrink; a stricter criterion
// must keep exactly the leading bounces whose flight (clearance) reaches it, the rest joining the
// final stance. Checked against the default run's own per-bounce numbers.
static void test_bounce_criteria(void** state) {
  (void)state;
  sprBioBipedParams p = spr_biobiped_default(SPR_BIOBIPED_BSEA);
  p.height = 0.15;
  sprDropOptions o = spr_drop_options_default();
  sprDropResult base, r;
  char err[SPR_ERROR_SIZE];
  if (spr_biobiped_drop(&p, &o, &base, err, sizeof err) != SPR_OK) fail_msg("%s", err);
  assert_true(base.nbounce >= 2);
  for (int b = 1; b < base.nbounce; b++) assert_true(base.bounce[b].flight_time < base.bounce[b - 1].flight_time);
  // min_flight between the last two flights
  const int nb = base.nbounce;
  o.criteria.min_flight = 0.5 * (base.bounce[nb - 1].flight_time + base.bounce[nb - 2].flight_time);
  if (spr_biobiped_drop(&p, &o, &r, err, sizeof err) != SPR_OK) fail_msg("%s", err);
  print_message("b-SEA 15 cm: %d bounces (flights %.1f .. %.1f ms); min_flight %.1f ms: %d bounces\n", nb,
                1e3 * base.bounce[0].flight_time, 1e3 * base.bounce[nb - 1].flight_time, 1e3 * o.criteria.min_flight,
                r.nbounce);
  assert_int_equal(r.nbounce, nb - 1);
  for (int b = 0; b < nb - 1; b++) assert_near(r.bounce[b].flight_time, base.bounce[b].flight_time, 1e-12);
  // clearance above the first flight's: no bounce at all
  o = spr_drop_options_default();
  o.criteria.clearance = base.bounce[0].ground_clearance * 1.01;
  if (spr_biobiped_drop(&p, &o, &r, err, sizeof err) != SPR_OK) fail_msg("%s", err);
  assert_int_equal(r.nbounce, 0);
  // bad criteria name the field
  o = spr_drop_options_default();
  o.criteria.clearance = -1;
  assert_int_equal(spr_biobiped_drop(&p, &o, &r, err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, "clearance");
  o = spr_drop_options_default();
  o.criteria.min_flight = NAN;
  assert_int_equal(spr_biobiped_drop(&p, &o, &r, err, sizeof err), SPR_ERR_INVALID);
  assert_contains(err, "min_flight");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_gear_efficiency_stiff), cmocka_unit_test(test_gear_efficiency_bsea),
      cmocka_unit_test(test_gear_coulomb),          cmocka_unit_test(test_gear_efficiency_tendon),
      cmocka_unit_test(test_capstan_ratio),         cmocka_unit_test(test_capstan_stiffness),
      cmocka_unit_test(test_tendon_damping),        cmocka_unit_test(test_tendon_stretch_damping),
      cmocka_unit_test(test_ledger_with_losses),    cmocka_unit_test(test_loss_bad_input),
      cmocka_unit_test(test_bounce_criteria),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
