/* labels: unit;validation -- sprung tests, test_actuators.c: the stiff, bsea, impedance and
 * spring (travel stops, compression only) plugins against closed forms, the energy ledger with actuators, a user plugin loaded from a
 * shared object, and the registry's answers to bad input (issue 4 acceptance). */
#include <float.h>
#include <stdlib.h>

#include "fixtures.h"

#ifndef SPRUNG_USER_PLUGIN
#error "SPRUNG_USER_PLUGIN (path of the example plugin my_bsea) must be defined by the build"
#endif

// ---------------------------------------------------------------- builders

static int act_add(sprSpec* s, const char* plugin, const char* joint) {
  int j = spr_spec_find_joint(s, joint);
  assert_int_not_equal(j, SPR_NONE);
  int a = spr_spec_add_actuator(s, plugin, NULL, &j, 1);
  if (a == SPR_NONE) fail_msg("add_actuator %s: %s", plugin, spr_spec_error(s));
  // the motorised plugins name no motor: the tests' geared motor, and an 87 N m/rad b-SEA spring
  if (!strcmp(plugin, "stiff") || !strcmp(plugin, "bsea")) fx_geared_motor(s, a, 2e-3);
  if (!strcmp(plugin, "bsea") && spr_spec_set_actuator_param(s, a, "k", 87) != SPR_OK)
    fail_msg("%s", spr_spec_error(s));
  return a;
}

static void act_set(sprSpec* s, int a, const char* name, double v) {
  if (spr_spec_set_actuator_param(s, a, name, v) != SPR_OK) fail_msg("set %s = %g: %s", name, v, spr_spec_error(s));
}

// a disc of inertia I about the vertical joint axis through its COM: gravity does no work
static sprSpec* disc_spec(double I, double q0, double qd0) {
  sprSpec* s = spr_spec_new();
  sprBodyDef base = fx_body("base", 1, 0, 0, 0, 1), disc = fx_body("disc", 2.0, 0, 0, 0, I);
  spr_spec_add_body(s, &base);
  spr_spec_add_body(s, &disc);
  int j = fx_joint(s, "j", SPR_JOINT_REVOLUTE, 0, 1, 0, 0, 0, 0, 0, 1);
  sprJointDef* jd = spr_spec_joint(s, j);
  jd->limited = 0;
  jd->q0 = q0;
  jd->qd0 = qd0;
  return s;
}

// a point mass m on a massless arm of length L about the y axis: with up = +1 it stands above
// the pivot (inverted pendulum, q from the vertical, gravity torque +m g L sin q); with up = 0
// it points along +x (gravity torque m g L cos q, pushing q positive); up = -1 hangs below
// (gravity torque -m g L sin q)
static sprSpec* arm_spec(double m, double L, int up, double q0) {
  sprSpec* s = spr_spec_new();
  sprBodyDef base = fx_body("base", 1, 0, 0, 0, 1e-3);
  sprBodyDef bob = fx_body("bob", m, up == 0 ? L : 0, 0, up == 0 ? 0 : up * L, 1e-9);
  spr_spec_add_body(s, &base);
  spr_spec_add_body(s, &bob);
  int j = fx_joint(s, "j", SPR_JOINT_REVOLUTE, 0, 1, 0, 0, 0, 0, 1, 0);
  spr_spec_joint(s, j)->limited = 0;
  spr_spec_joint(s, j)->q0 = q0;
  return s;
}

static sprModel* compile_free(sprSpec* s) {
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  return m;
}

// ---------------------------------------------------------------- reflected inertia

// Constant torque tau on a disc of inertia I driven rigidly by a geared motor with zero gains:
// qdd = tau / (I + B), B = z^2 (J_rotor + J_gear), z = N ratio. The motor generates nothing,
// so the gearbox output carries only the rotor's inertial reaction: tau_gearbox = -B qdd / ratio.
static void test_reflected_inertia_single(void** state) {
  (void)state;
  const double I = 0.05, tau = 2.0, N = 66, ratio = 1.5, Jr = 3.35e-6, Jg = 0.7e-7;
  const double z = N * ratio, B = z * z * (Jr + Jg), qdd = tau / (I + B);
  sprSpec* s = disc_spec(I, 0, 0);
  int a = act_add(s, "stiff", "j");
  act_set(s, a, "ratio", ratio);
  act_set(s, a, "kp", 0);
  act_set(s, a, "kd", 0);
  fx_set_dt(s, 1e-3, SPR_INTEGRATOR_RK4);
  sprModel* m = compile_free(s);
  assert_rel(m->dof_armature[0], B, 1e-15);
  sprData* d = fx_data(m);
  d->qfrc_applied[0] = tau;
  assert_int_equal(spr_forward(m, d), SPR_OK);
  print_message("reflected inertia: qdd %.17g, closed form %.17g (rel. error %.2e)\n", d->qdd[0], qdd,
                fabs(d->qdd[0] / qdd - 1));
  assert_rel(d->qdd[0], qdd, 1e-12);
  assert_rel(d->act[0].tau_gearbox, -B * qdd / ratio, 1e-12);
  assert_near(d->act[0].tau[0], 0, 0);
  // RK4 integrates constant acceleration exactly: qd = qdd t, q = qdd t^2 / 2
  for (int k = 0; k < 200; k++) assert_int_equal(spr_step(m, d), SPR_OK);
  assert_rel(d->qd[0], qdd * d->time, 1e-12);
  assert_rel(d->q[0], 0.5 * qdd * d->time * d->time, 1e-12);
  assert_rel(d->qdd[0], qdd, 1e-12);
  spr_data_free(d);
  spr_model_free(m);
}

// 3-link spatial chain, stiff (zero gains) on joints 1 and 3 with different motors: the mass
// matrix with minus without is diag(B1, 0, B3) (Drake's reflected-inertia test, tolerance
// 16 eps |M|_F); the backend's armature-corrected forward dynamics satisfy M qdd + b = tau with
// the armature in M; the kinetic energy is 1/2 qd^T M qd.
static sprSpec* chain_spec(void) {
  sprSpec* s = spr_spec_new();
  sprBodyDef base = fx_body("base", 1, 0, 0, 0, 1e-2);
  spr_spec_add_body(s, &base);
  const char* bn[3] = {"l1", "l2", "l3"};
  const char* jn[3] = {"j1", "j2", "j3"};
  for (int i = 0; i < 3; i++) {
    sprBodyDef b = fx_body(bn[i], 1.0 + 0.5 * i, 0.2, 0.02 * i, -0.05, 0.01 + 0.005 * i);
    b.inertia[3] = 0.001;
    b.inertia[5] = -0.0005;
    spr_spec_add_body(s, &b);
    int j = fx_joint(s, jn[i], SPR_JOINT_REVOLUTE, i, i + 1, i ? 0.4 : 0, 0, 0, i == 1 ? 1 : 0, 1, i == 2 ? 0.3 : 0);
    spr_spec_joint(s, j)->limited = 0;
  }
  return s;
}

static void test_reflected_inertia_chain(void** state) {
  (void)state;
  sprSpec* s0 = chain_spec();
  sprSpec* s1 = chain_spec();
  int a1 = act_add(s1, "stiff", "j1");
  act_set(s1, a1, "kp", 0);
  act_set(s1, a1, "kd", 0);
  int a3 = act_add(s1, "stiff", "j3");
  act_set(s1, a3, "kp", 0);
  act_set(s1, a3, "kd", 0);
  act_set(s1, a3, "N", 100);
  act_set(s1, a3, "J_rotor", 1e-5);
  act_set(s1, a3, "ratio", 2);
  const double B1 = 66.0 * 66.0 * (3.35e-6 + 0.7e-7), B3 = 200.0 * 200.0 * (1e-5 + 0.7e-7);
  sprModel* m0 = compile_free(s0);
  sprModel* m1 = compile_free(s1);
  sprData* d0 = fx_data(m0);
  sprData* d1 = fx_data(m1);
  const int nv = m1->nv;
  assert_int_equal(nv, 3);
  double M0[9], M1[9], bias[3], tau[3];
  for (int k = 0; k < nv; k++) {
    d0->q[k] = d1->q[k] = 0.5 * (k + 1); // Drake's state: 0.5 x joint index
    d0->qd[k] = d1->qd[k] = 0.5 * (k + 1);
    tau[k] = d1->qfrc_applied[k] = 1.0 - 0.7 * k;
  }
  assert_int_equal(spr_mass_matrix(m0, d0, M0), SPR_OK);
  assert_int_equal(spr_mass_matrix(m1, d1, M1), SPR_OK);
  double nrm = 0;
  for (int k = 0; k < 9; k++) nrm += M1[k] * M1[k];
  const double tol = 16 * DBL_EPSILON * sqrt(nrm);
  const double diag[3] = {B1, 0, B3};
  double dev = 0;
  for (int i = 0; i < nv; i++)
    for (int j = 0; j < nv; j++) dev = fmax(dev, fabs(M1[i * nv + j] - M0[i * nv + j] - (i == j ? diag[i] : 0.0)));
  print_message("chain: max |M_with - M_without - diag(B)| = %.2e (tolerance 16 eps |M|_F = %.2e)\n", dev, tol);
  for (int i = 0; i < nv; i++)
    for (int j = 0; j < nv; j++) assert_near(M1[i * nv + j] - M0[i * nv + j], i == j ? diag[i] : 0.0, tol);
  // forward dynamics with the exact armature correction against M1
  assert_int_equal(spr_forward(m1, d1), SPR_OK);
  assert_int_equal(spr_bias_forces(m1, d1, bias), SPR_OK);
  for (int i = 0; i < nv; i++) {
    double r = bias[i];
    for (int j = 0; j < nv; j++) r += M1[i * nv + j] * d1->qdd[j];
    assert_near(r, tau[i], 1e-10);
  }
  // kinetic energy includes the rotors exactly once
  sprEnergy e;
  spr_energy(m1, d1, &e);
  double K = 0;
  for (int i = 0; i < nv; i++)
    for (int j = 0; j < nv; j++) K += 0.5 * d1->qd[i] * M1[i * nv + j] * d1->qd[j];
  assert_near(e.kinetic, K, 16 * DBL_EPSILON * K);
  spr_data_free(d0);
  spr_data_free(d1);
  spr_model_free(m0);
  spr_model_free(m1);
}

// ---------------------------------------------------------------- b-SEA frequencies

// Time between the first and last of ncross sign changes of f(d), over (ncross - 1) half periods.
typedef double (*SignalFn)(const sprData* d);
static double deflection(const sprData* d) { return d->x[0] - d->q[0]; }

static double measure_omega(sprModel* m, SignalFn f, int ncross) {
  sprData* d = fx_data(m);
  assert_int_equal(spr_step(m, d), SPR_OK); // the motion starts from a zero of f: skip it
  double prev = f(d), tprev = d->time, first = -1, last = -1;
  int n = 0;
  while (n < ncross) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    double v = f(d);
    if ((prev < 0) != (v < 0)) {
      double t = tprev + (d->time - tprev) * prev / (prev - v);
      if (first < 0) first = t;
      last = t;
      n++;
    }
    prev = v;
    tprev = d->time;
  }
  spr_data_free(d);
  return M_PI * (ncross - 1) / (last - first);
}

// docs/validation.md §4: I_L = 0.05 kg m^2, J = 1e-5 kg m^2, N = 50 (B = 0.025 kg m^2), k = 100 N m/rad.
// The load starts at 1 rad/s with the motor at rest and the spring relaxed; the spring
// deflection then oscillates at the two-mass frequency with zero mean.
//   motor free (kp = kd = 0):  omega = sqrt(k (1/B + 1/I_L)) = 77.45967 rad/s
//   motor locked:               omega = sqrt(k / I_L)         = 44.72136 rad/s
// A stiff position loop only approximates the lock (the motor becomes a mass on a spring
// z^2 kp: a different 2-DOF system, and a stiff one to integrate). The free formula is exact for
// every B, so the lock is realised by the free motor with a huge rotor inertia: J = 1e3 kg m^2
// (B = 2.5e6 kg m^2) leaves sqrt(1 + I_L/B) - 1 = 1e-8, far below the tolerance.
static double bsea_omega(double J) {
  sprSpec* s = disc_spec(0.05, 0, 1.0);
  int a = act_add(s, "bsea", "j");
  act_set(s, a, "N", 50);
  act_set(s, a, "J_rotor", J);
  act_set(s, a, "J_gear", 0);
  act_set(s, a, "k", 100);
  act_set(s, a, "kp", 0);
  act_set(s, a, "kd", 0);
  fx_set_dt(s, 1e-4, SPR_INTEGRATOR_RK4);
  sprModel* m = compile_free(s);
  double w = measure_omega(m, deflection, 21); // 10 periods
  spr_model_free(m);
  return w;
}

static void test_bsea_frequencies(void** state) {
  (void)state;
  const double k = 100, IL = 0.05, B = 50.0 * 50.0 * 1e-5;
  double w_free = bsea_omega(1e-5), w_locked = bsea_omega(1e3);
  double w_free_exact = sqrt(k * (1 / B + 1 / IL)), w_locked_exact = sqrt(k / IL);
  assert_near(w_free_exact, 77.45967, 1e-5);
  assert_near(w_locked_exact, 44.72136, 1e-5);
  print_message("b-SEA free motor: %.9f rad/s (exact %.9f, rel. error %.2e)\n", w_free, w_free_exact,
                fabs(w_free / w_free_exact - 1));
  print_message("b-SEA locked motor: %.9f rad/s (exact %.9f, rel. error %.2e)\n", w_locked, w_locked_exact,
                fabs(w_locked / w_locked_exact - 1));
  assert_rel(w_free, w_free_exact, 1e-6);
  assert_rel(w_locked, w_locked_exact, 1e-6);
}

// ---------------------------------------------------------------- PD reflection

// The stiff actuator's joint stiffness and damping are z^2 kp and z^2 (kd + b): central
// differences of the joint torque with respect to q and qd (the law is linear, so the
// difference is exact up to round-off).
static void test_stiff_pd_reflection(void** state) {
  (void)state;
  const double N = 66, ratio = 1.5, kp = 0.8, kd = 3e-3, b = 1e-3, z = N * ratio;
  sprSpec* s = disc_spec(0.05, 0, 0);
  int a = act_add(s, "stiff", "j");
  act_set(s, a, "ratio", ratio);
  act_set(s, a, "kp", kp);
  act_set(s, a, "kd", kd);
  act_set(s, a, "b", b);
  act_set(s, a, "target", 0.3);
  sprModel* m = compile_free(s);
  sprData* d = fx_data(m);
  const double h = 1e-4;
  double tp, tm;
  d->q[0] = 0.3 + 0.01 + h;
  spr_forward(m, d);
  tp = d->act[0].tau[0];
  d->q[0] = 0.3 + 0.01 - h;
  spr_forward(m, d);
  tm = d->act[0].tau[0];
  assert_rel(-(tp - tm) / (2 * h), z * z * kp, 1e-9);
  d->q[0] = 0.3;
  d->qd[0] = h;
  spr_forward(m, d);
  tp = d->act[0].tau[0];
  d->qd[0] = -h;
  spr_forward(m, d);
  tm = d->act[0].tau[0];
  assert_rel(-(tp - tm) / (2 * h), z * z * (kd + b), 1e-9);
  // tau_motor excludes the friction: at q = target, qd = -h it is z^2 kd h / ratio
  assert_rel(d->act[0].tau_motor, z * z * kd * h / ratio, 1e-12);
  spr_data_free(d);
  spr_model_free(m);
}

// Static sag: a 1 kg point mass on a horizontal 0.3 m arm held at target = 0 by stiff; gravity
// pushes q positive with m g L cos q. At rest z^2 kp (target - q) + m g L cos q = 0, so the sag
// s = q - target solves s = a cos s, a = m g L / (z^2 kp) (to first order s = tau_g / (z^2 kp)),
// and the gearbox carries the torque that holds the arm, -m g L cos q / ratio. With
// hold = -m g L (gravity compensation) the setpoint moves and the arm rests exactly at target.
static double stiff_rest(double hold, double ratio, double* tau_gearbox) {
  sprSpec* s = arm_spec(1.0, 0.3, 0, 0);
  int a = act_add(s, "stiff", "j");
  act_set(s, a, "ratio", ratio);
  act_set(s, a, "hold", hold);
  fx_set_dt(s, 1e-4, SPR_INTEGRATOR_RK4);
  sprModel* m = compile_free(s);
  sprData* d = fx_data(m);
  for (int k = 0; k < 10000; k++) assert_int_equal(spr_step(m, d), SPR_OK);
  assert_true(fabs(d->qd[0]) < 1e-12);
  double q = d->q[0];
  *tau_gearbox = d->act[0].tau_gearbox;
  spr_data_free(d);
  spr_model_free(m);
  return q;
}

static void test_stiff_static_sag(void** state) {
  (void)state;
  const double mgL = 1.0 * 9.81 * 0.3, ratio = 1.2, z = 66 * ratio, kpj = z * z * 0.5;
  double a = mgL / kpj, sag = a;
  for (int it = 0; it < 50; it++) sag = a * cos(sag);
  double tg;
  double q = stiff_rest(0, ratio, &tg);
  print_message("stiff sag %.12e rad, closed form %.12e rad (first order tau_g/(z^2 kp) = %.12e)\n", q, sag, a);
  assert_near(q, sag, 1e-12);
  assert_rel(tg, -mgL * cos(q) / ratio, 1e-9);
  q = stiff_rest(-mgL, ratio, &tg);
  assert_near(q, 0, 1e-12);
  assert_rel(tg, -mgL / ratio, 1e-9);
}

// ---------------------------------------------------------------- b-SEA hold and telemetry

// A hanging 2 kg pendulum at 0.3 m held at 10 degrees by a b-SEA with hold = m g L sin(10 deg):
// init puts the motor at rest at psi0 = target + hold/k, so the whole system starts in static
// equilibrium and stays there. The spring carries hold, the gearbox hold / ratio.
static void test_bsea_hold(void** state) {
  (void)state;
  const double m_ = 2, L = 0.3, q0 = 10 * M_PI / 180, hold = m_ * 9.81 * L * sin(q0), k = 87, ratio = 1.3;
  sprSpec* s = arm_spec(m_, L, -1, q0);
  int a = act_add(s, "bsea", "j");
  act_set(s, a, "k", k);
  act_set(s, a, "ratio", ratio);
  act_set(s, a, "target", q0);
  act_set(s, a, "hold", hold);
  fx_set_dt(s, 1e-4, SPR_INTEGRATOR_RK4);
  sprModel* mdl = compile_free(s);
  sprData* d = fx_data(mdl);
  assert_near(d->x[0], q0 + hold / k, 1e-15);
  assert_near(d->xd[0], 0, 0);
  for (int i = 0; i < 5000; i++) assert_int_equal(spr_step(mdl, d), SPR_OK);
  const sprActuatorTelemetry* t = &d->act[0];
  assert_near(d->q[0], q0, 1e-12);
  assert_near(d->x[0], q0 + hold / k, 1e-12);
  assert_rel(t->tau[0], hold, 1e-10);
  assert_rel(t->tau_elastic, hold, 1e-10);
  assert_rel(t->tau_gearbox, hold / ratio, 1e-10);
  assert_rel(t->tau_motor, hold / ratio, 1e-9);
  assert_rel(t->E_elastic, 0.5 * hold * hold / k, 1e-9);
  assert_near(t->extra[0], d->x[0], 0); // motor_pos
  assert_near(t->extra[2], 0, 0);       // over_limit
  spr_data_free(d);
  spr_model_free(mdl);
}

// Saturation and the over-limit flag: a large error saturates the motor at tau_max at the
// gearbox output (tau_max ratio on the joint); a gearbox torque above tau_limit is flagged.
static void test_saturation_and_limit_flags(void** state) {
  (void)state;
  sprSpec* s = disc_spec(0.05, 0, 0);
  int a = act_add(s, "stiff", "j");
  act_set(s, a, "ratio", 2);
  act_set(s, a, "tau_max", 5);
  act_set(s, a, "tau_limit", 2);
  act_set(s, a, "target", 1.0);
  sprModel* m = compile_free(s);
  sprData* d = fx_data(m);
  const sprActuatorTelemetry* t = &d->act[0];
  assert_near(t->tau[0], 10, 1e-12);
  assert_near(t->tau_motor, 5, 1e-12);
  assert_near(t->extra[1], 1, 0); // saturated
  // at rest the gearbox carries the motor torque minus the rotor's reaction B qdd
  const double B = 132.0 * 132.0 * (3.35e-6 + 0.7e-7), qdd = 10 / (0.05 + B);
  assert_rel(t->tau_gearbox, (10 - B * qdd) / 2, 1e-12);
  assert_true((10 - B * qdd) / 2 > 2);
  assert_near(t->extra[0], 1, 0); // over_limit
  d->q[0] = 1.0 - 1e-6;           // small error: not saturated, far below the limit
  spr_forward(m, d);
  assert_near(t->extra[1], 0, 0);
  assert_near(t->extra[0], 0, 0);
  spr_data_free(d);
  spr_model_free(m);
}

// ---------------------------------------------------------------- impedance (seed 002)

// Seed 002's inverted pendulum: 80 kg point mass on a massless 1 m rod, controller stiffness
// 10 N m/rad/kg (Kp = 800 N m/rad), 0.5 s from 0.09 rad at rest; I qdd = m g L sin q + tau.
static sprSpec* seed002_pendulum(void) {
  sprSpec* s = arm_spec(80, 1.0, 1, 0.09);
  fx_set_dt(s, 1e-4, SPR_INTEGRATOR_RK4);
  return s;
}

enum { NSEED = 5001 };

// Case 1, equilibrium constant at 0.17 rad. The seed's pendulum has no damping term (its eq. 1),
// so with Kd = 0 the quasi-stiffness -dtau/dq (the slope of the reaction torque on the base
// against the angle) between consecutive samples equals the controller stiffness: 10 N m/rad/kg.
// With the ankle damping of the seed's Table I (Kd = 0.19 N m s/rad/kg) the raw slope is
// Kp + Kd dqd/dq, not Kp; removing the damping term, -(dtau + Kd dqd)/dq = Kp again.
static void impedance_case1(double kd, double* qs_min, double* qs_max) {
  sprSpec* s = seed002_pendulum();
  int a = act_add(s, "impedance", "j");
  act_set(s, a, "kp", 10);
  act_set(s, a, "kd", kd);
  act_set(s, a, "mass", 80);
  act_set(s, a, "theta_d", 0.17);
  sprModel* m = compile_free(s);
  sprData* d = fx_data(m);
  double q0 = d->q[0], qd0 = d->qd[0], t0 = d->act[0].tau[0], worst = 0;
  *qs_min = INFINITY;
  *qs_max = -INFINITY;
  for (int k = 1; k < NSEED; k++) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    double dq = d->q[0] - q0, dqd = d->qd[0] - qd0, dt = d->act[0].tau[0] - t0;
    double raw = -dt / dq / 80; // quasi-stiffness per kg
    double corrected = -(dt + 80 * kd * dqd) / dq / 80;
    worst = fmax(worst, fabs(corrected / 10 - 1));
    *qs_min = fmin(*qs_min, raw);
    *qs_max = fmax(*qs_max, raw);
    q0 = d->q[0];
    qd0 = d->qd[0];
    t0 = d->act[0].tau[0];
  }
  print_message(
      "impedance case 1 (kd = %g): stiffness from slopes within %.2e of 10 N m/rad/kg; raw "
      "quasi-stiffness %.6g .. %.6g N m/rad/kg; q(0.5 s) = %.6f rad\n",
      kd, worst, *qs_min, *qs_max, d->q[0]);
  assert_true(worst < 1e-6);
  assert_near(d->time, 0.5, 1e-12);
  spr_data_free(d);
  spr_model_free(m);
}

static void test_impedance_case1_constant(void** state) {
  (void)state;
  double lo, hi;
  impedance_case1(0, &lo, &hi);
  assert_true(fabs(lo / 10 - 1) < 1e-6 && fabs(hi / 10 - 1) < 1e-6);
  impedance_case1(0.19, &lo, &hi);
  assert_true(hi - lo > 1.0); // the damping term visibly bends the raw torque-angle slope
}

// Case 2, equilibrium = the passive trajectory. The passive pendulum is simulated first (same
// integrator and step) and its samples q_k, qd_k, qdd_k are fed back as the equilibrium:
//  - by a C callback with cubic Hermite interpolation (q from q, qd; qd from qd, qdd): the
//    closed loop then has the passive motion as its exact solution, so the torque is only the
//    difference of two RK4 solutions of one trajectory plus the interpolation error (h^4);
//  - by a table of (t, q) pairs: linear interpolation is exact at the samples but cuts the
//    chord between them (error h^2 qdd / 8) and its slope is the chord's, so the torque is
//    bounded by about Kp h^2 |qdd| / 8 (Kd = 0 here; a table has no better rate).
typedef struct {
  double h;
  int n;
  const double *q, *qd, *qdd;
} Passive;

static void passive_ref(double t, void* user, double* value, double* rate) {
  const Passive* p = user;
  int i = (int)floor(t / p->h);
  if (i < 0) i = 0;
  if (i > p->n - 2) i = p->n - 2;
  double u = (t - i * p->h) / p->h, h = p->h;
  double h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u;
  double h01 = -2 * u * u * u + 3 * u * u, h11 = u * u * u - u * u;
  *value = h00 * p->q[i] + h10 * h * p->qd[i] + h01 * p->q[i + 1] + h11 * h * p->qd[i + 1];
  *rate = h00 * p->qd[i] + h10 * h * p->qdd[i] + h01 * p->qd[i + 1] + h11 * h * p->qdd[i + 1];
}

static double impedance_case2(const Passive* ps, int use_table, double kd, double* peak_gravity) {
  sprSpec* s = seed002_pendulum();
  int a = act_add(s, "impedance", "j");
  act_set(s, a, "kp", 10);
  act_set(s, a, "kd", kd);
  act_set(s, a, "mass", 80);
  double* tab = NULL;
  if (use_table) {
    tab = malloc(2 * (size_t)ps->n * sizeof(double));
    for (int k = 0; k < ps->n; k++) {
      tab[2 * k] = k * ps->h;
      tab[2 * k + 1] = ps->q[k];
    }
    assert_int_equal(spr_spec_set_actuator_table(s, a, tab, 2 * ps->n), SPR_OK);
    free(tab);
  } else {
    assert_int_equal(spr_spec_set_actuator_reference(s, a, passive_ref, (void*)ps), SPR_OK);
  }
  sprModel* m = compile_free(s);
  sprData* d = fx_data(m);
  double worst = fabs(d->act[0].tau[0]);
  *peak_gravity = 0;
  for (int k = 1; k < ps->n; k++) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    worst = fmax(worst, fabs(d->act[0].tau[0]));
    *peak_gravity = fmax(*peak_gravity, 80 * 9.81 * sin(d->q[0]));
    assert_near(d->act[0].extra[0], ps->q[k], 1e-11); // the equilibrium channel reports q_d(t)
  }
  spr_data_free(d);
  spr_model_free(m);
  return worst;
}

static void test_impedance_case2_passive(void** state) {
  (void)state;
  // the passive run
  sprModel* m = compile_free(seed002_pendulum());
  sprData* d = fx_data(m);
  double* buf = malloc(3 * NSEED * sizeof(double));
  Passive ps = {m->opt.timestep, NSEED, buf, buf + NSEED, buf + 2 * NSEED};
  double* q = buf;
  double* qd = buf + NSEED;
  double* qdd = buf + 2 * NSEED;
  for (int k = 0; k < NSEED; k++) {
    if (k) assert_int_equal(spr_step(m, d), SPR_OK);
    q[k] = d->q[0];
    qd[k] = d->qd[0];
    qdd[k] = d->qdd[0];
  }
  double qdd_max = 0;
  for (int k = 0; k < NSEED; k++) qdd_max = fmax(qdd_max, fabs(qdd[k]));
  spr_data_free(d);
  spr_model_free(m);
  assert_true(q[NSEED - 1] > 0.2); // it falls: the test is not trivially at rest

  double grav;
  double cb = impedance_case2(&ps, 0, 0.19, &grav);
  double tb = impedance_case2(&ps, 1, 0, &grav);
  double bound = 800 * ps.h * ps.h * qdd_max / 8;
  print_message(
      "impedance case 2: max |tau| = %.2e N m (callback, Kd = 0.19/kg), %.2e N m (table; bound "
      "Kp h^2 |qdd|/8 = %.2e); peak gravity torque %.4g N m\n",
      cb, tb, bound, grav);
  assert_true(cb < 1e-9);
  assert_true(tb < bound);
  free(buf);
}

// The equilibrium sources: sine, table (clamped and periodic), and the callback's precedence.
static void const_ref(double t, void* user, double* value, double* rate) {
  (void)t;
  *value = *(const double*)user;
  *rate = 0;
}

static void test_impedance_sources(void** state) {
  (void)state;
  const double off = 0.1, amp = 0.35, f = 0.5, ph = 0.2;
  sprSpec* s = disc_spec(0.05, 0, 0);
  int a = act_add(s, "impedance", "j");
  act_set(s, a, "kp", 2);
  act_set(s, a, "kd", 0.5);
  act_set(s, a, "mass", 3);
  act_set(s, a, "theta_d", off);
  act_set(s, a, "amp", amp);
  act_set(s, a, "freq", f);
  act_set(s, a, "phase", ph);
  fx_set_dt(s, 1e-3, SPR_INTEGRATOR_RK4);
  sprModel* m = compile_free(s);
  sprData* d = fx_data(m);
  for (int k = 0; k < 700; k++) spr_step(m, d);
  double t = d->time, w = 2 * M_PI * f;
  double eq = off + amp * sin(w * t + ph), rate = amp * w * cos(w * t + ph);
  const sprActuatorTelemetry* tel = &d->act[0];
  assert_near(tel->extra[0], eq, 1e-14);
  assert_near(tel->extra[1], rate, 1e-14);
  assert_near(tel->tau[0], -6 * (d->q[0] - eq) - 1.5 * (d->qd[0] - rate), 1e-12);
  assert_near(tel->P_motor, tel->tau[0] * d->qd[0], 1e-14);
  assert_near(tel->tau_motor, tel->tau[0], 0);
  assert_true(isnan(tel->tau_gearbox));
  spr_data_free(d);
  spr_model_free(m);

  // table: clamped outside, linear inside; periodic wraps with period t_last - t_first
  const double tab[6] = {1.0, 0.0, 2.0, 1.0, 3.0, -1.0};
  const double probe[5][4] = {// t, clamped value, clamped rate, periodic value (period 2 s)
                              {0.5, 0.0, 0.0, 0.0},
                              {1.25, 0.25, 1.0, 0.25},
                              {2.5, 0.0, -2.0, 0.0},
                              {3.5, -1.0, 0.0, 0.5},
                              {5.25, -1.0, 0.0, 0.25}};
  for (int periodic = 0; periodic < 2; periodic++) {
    s = disc_spec(0.05, 0, 0);
    a = act_add(s, "impedance", "j");
    act_set(s, a, "kp", 1);
    act_set(s, a, "periodic", periodic);
    assert_int_equal(spr_spec_set_actuator_table(s, a, tab, 6), SPR_OK);
    m = compile_free(s);
    d = fx_data(m);
    for (int i = 0; i < 5; i++) {
      d->time = probe[i][0];
      assert_int_equal(spr_forward(m, d), SPR_OK);
      assert_near(d->act[0].extra[0], periodic ? probe[i][3] : probe[i][1], 1e-14);
      if (!periodic) assert_near(d->act[0].extra[1], probe[i][2], 1e-14);
    }
    spr_data_free(d);
    spr_model_free(m);
  }

  // a callback wins over the table
  double c = 0.42;
  s = disc_spec(0.05, 0, 0);
  a = act_add(s, "impedance", "j");
  act_set(s, a, "kp", 1);
  assert_int_equal(spr_spec_set_actuator_table(s, a, tab, 6), SPR_OK);
  assert_int_equal(spr_spec_set_actuator_reference(s, a, const_ref, &c), SPR_OK);
  m = compile_free(s);
  d = fx_data(m);
  assert_near(d->act[0].extra[0], c, 0);
  assert_near(d->act[0].tau[0], c, 1e-15);
  spr_data_free(d);
  spr_model_free(m);
}

// ---------------------------------------------------------------- energy ledger

// Run a model, return max |residual| / peak (kinetic + elastic), the peak and the work in.
static double ledger(sprModel* m, double duration, double* peak, double* work_in, double* dissipated) {
  sprData* d = fx_data(m);
  sprEnergy e;
  double worst = 0;
  *peak = 0;
  long n = (long)(duration / m->opt.timestep + 0.5);
  for (long k = 0; k < n; k++) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    spr_energy(m, d, &e);
    worst = fmax(worst, fabs(e.residual));
    *peak = fmax(*peak, e.kinetic + e.elastic);
  }
  *work_in = e.work_in;
  *dissipated = e.dissipated;
  spr_data_free(d);
  return worst / *peak;
}

// A hanging 2 kg pendulum at 0.3 m released at 30 degrees on a b-SEA (k = 87), motor at rest.
// passive: kp = kd = b = c = 0, fully conservative (energy swaps between gravity, the link,
// the spring and the rotor); driven: PD hold at 10 degrees with gravity compensation, spring
// damper c and motor friction b, so the ledger needs W_motor and both dissipations.
static sprModel* bsea_pendulum(int driven, sprIntegrator in, double dt) {
  sprSpec* s = arm_spec(2, 0.3, -1, 30 * M_PI / 180);
  int a = act_add(s, "bsea", "j");
  if (driven) {
    act_set(s, a, "target", 10 * M_PI / 180);
    act_set(s, a, "hold", 2 * 9.81 * 0.3 * sin(10 * M_PI / 180));
    act_set(s, a, "c", 0.05);
    act_set(s, a, "b", 2e-4);
  } else {
    act_set(s, a, "kp", 0);
    act_set(s, a, "kd", 0);
  }
  fx_set_dt(s, dt, in);
  return compile_free(s);
}

static void test_ledger_bsea(void** state) {
  (void)state;
  double peak, win, diss, r;
  sprModel* m = bsea_pendulum(0, SPR_INTEGRATOR_RK4, 1e-4);
  r = ledger(m, 3.0, &peak, &win, &diss);
  print_message("ledger b-SEA passive, RK4 1e-4 s: residual %.2e of peak %.4g J\n", r, peak);
  assert_true(fabs(win) < 1e-15 && diss == 0);
  assert_true(r < 1e-6);
  spr_model_free(m);

  m = bsea_pendulum(1, SPR_INTEGRATOR_RK4, 1e-4);
  r = ledger(m, 3.0, &peak, &win, &diss);
  print_message("ledger b-SEA PD-held, RK4 1e-4 s: residual %.2e of peak %.4g J (W_in %.4g J, dissipated %.4g J)\n", r,
                peak, win, diss);
  assert_true(diss > 0.1 * peak && fabs(win) > 0.01 * peak);
  assert_true(r < 1e-6);
  spr_model_free(m);

  // Semi-implicit Euler at the automatic step (about 300 steps per period of the fastest
  // vibration): the residual is the integrator's own O(omega h) energy error, not a bookkeeping
  // error: it halves with the step. The conservative (passive) run closes below 1e-3 of the peak
  // (issue 4's criterion); the PD-held run, whose motor loop is the fastest mode, below 2e-3.
  double h = 0, r_half;
  for (int driven = 0; driven < 2; driven++) {
    m = bsea_pendulum(driven, SPR_INTEGRATOR_EULER, 0);
    h = m->opt.timestep;
    assert_near(h, spr_suggest_timestep(m, NULL, 0), 0);
    r = ledger(m, 3.0, &peak, &win, &diss);
    spr_model_free(m);
    m = bsea_pendulum(driven, SPR_INTEGRATOR_EULER, h / 2);
    r_half = ledger(m, 3.0, &peak, &win, &diss);
    spr_model_free(m);
    print_message("ledger b-SEA %s, semi-implicit Euler: residual %.3e of peak at the automatic %g s, %.3e at %g s\n",
                  driven ? "PD-held" : "passive", r, h, r_half, h / 2);
    assert_true(r < (driven ? 2e-3 : 1e-3));
    assert_true(r_half < 1e-3);
    assert_true(r_half / r > 0.4 && r_half / r < 0.6); // first order in h
  }
}

// The stiff actuator's rotor energy is counted once, through the armature: a PD-held pendulum
// swinging on it closes the ledger (double counting would leave 1/2 B qd^2 in the residual).
static void test_ledger_stiff_and_impedance(void** state) {
  (void)state;
  double peak, win, diss, r;
  sprSpec* s = arm_spec(2, 0.3, -1, 30 * M_PI / 180);
  int a = act_add(s, "stiff", "j");
  act_set(s, a, "kp", 0.05);
  act_set(s, a, "kd", 1e-4);
  act_set(s, a, "b", 1e-5);
  fx_set_dt(s, 1e-4, SPR_INTEGRATOR_RK4);
  sprModel* m = compile_free(s);
  r = ledger(m, 2.0, &peak, &win, &diss);
  print_message("ledger stiff PD, RK4: residual %.2e of peak %.4g J\n", r, peak);
  assert_true(diss > 0.01 * peak);
  assert_true(r < 1e-6);
  spr_model_free(m);

  s = seed002_pendulum(); // case 3 of seed 002: a 0.35 rad, 0.5 Hz sine equilibrium
  a = act_add(s, "impedance", "j");
  act_set(s, a, "kp", 10);
  act_set(s, a, "kd", 0.19);
  act_set(s, a, "mass", 80);
  act_set(s, a, "amp", 0.35);
  act_set(s, a, "freq", 0.5);
  m = compile_free(s);
  r = ledger(m, 0.5, &peak, &win, &diss);
  print_message("ledger impedance sine, RK4: residual %.2e of peak %.4g J (W_in %.4g J)\n", r, peak, win);
  assert_true(fabs(win) > 0.1 * peak);
  assert_true(r < 1e-6);
  spr_model_free(m);
}

// ---------------------------------------------------------------- spring: travel stops, compression only

// a mass m on a vertical slider; up = 1: q along +z (gravity compresses the spring, q < rest),
// up = 0: q along -z (the mass hangs: gravity stretches it, q > rest)
static sprSpec* slider_spec(double m, int up) {
  sprSpec* s = spr_spec_new();
  sprBodyDef base = fx_body("base", 1, 0, 0, 0, 1e-3), mass = fx_body("mass", m, 0, 0, 0, 1e-3);
  spr_spec_add_body(s, &base);
  spr_spec_add_body(s, &mass);
  int j = fx_joint(s, "j", SPR_JOINT_PRISMATIC, 0, 1, 0, 0, 0, 0, 0, up ? 1 : -1);
  spr_spec_joint(s, j)->limited = 0;
  fx_set_dt(s, 1e-4, SPR_INTEGRATOR_RK4);
  return s;
}

// settle for t seconds; the final q, the largest pull (most negative force along +q) seen
static double settle(sprModel* m, double t, double* min_tau) {
  sprData* d = fx_data(m);
  *min_tau = INFINITY;
  for (long k = 0; k < (long)(t / m->opt.timestep + 0.5); k++) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    *min_tau = fmin(*min_tau, d->act[0].tau[0]);
  }
  double q = d->q[0];
  assert_true(fabs(d->qd[0]) < 1e-6);
  spr_data_free(d);
  return q;
}

// Compression only (closed forms). A 2 kg mass hung on a one-sided spring (k 1000 N/m) stretches
// it: the spring carries nothing and the mass falls freely, q = g t^2 / 2 (RK4 is exact for a
// constant acceleration); the same spring two-sided oscillates, q = (m g / k)(1 - cos w t).
// Resting on it (compression) the one-sided spring holds the mass at q = -m g / k like the
// two-sided one, and with damping it never pulls while it recovers.
static void test_spring_one_sided(void** state) {
  (void)state;
  const double m = 2, k = 1000, g = 9.81, t = 0.2, w = sqrt(k / m);
  for (int one = 0; one < 2; one++) {
    sprSpec* s = slider_spec(m, 0);
    int a = act_add(s, "spring", "j");
    act_set(s, a, "k", k);
    act_set(s, a, "one_sided", one);
    sprModel* mo = compile_free(s);
    sprData* d = fx_data(mo);
    double tau_max = 0;
    for (long n = 0; n < (long)(t / mo->opt.timestep + 0.5); n++) {
      assert_int_equal(spr_step(mo, d), SPR_OK);
      tau_max = fmax(tau_max, fabs(d->act[0].tau[0]));
    }
    const double expect = one ? 0.5 * g * t * t : m * g / k * (1 - cos(w * t));
    print_message("hanging on a %s spring: q(%.1f s) %.9f m, closed form %.9f m\n", one ? "one-sided" : "two-sided", t,
                  d->q[0], expect);
    assert_near(d->q[0], expect, one ? 1e-12 : 1e-7);
    if (one) assert_true(tau_max == 0);
    spr_data_free(d);
    spr_model_free(mo);
  }
  // resting on it, damped: q settles at -m g / k and the force never turns into a pull
  sprSpec* s = slider_spec(m, 1);
  int a = act_add(s, "spring", "j");
  act_set(s, a, "k", k);
  act_set(s, a, "c", 20);
  act_set(s, a, "one_sided", 1);
  sprJointDef* jd = spr_spec_joint(s, spr_spec_find_joint(s, "j"));
  jd->q0 = -0.1; // released from deeper in: it rebounds past the rest position and lifts off
  sprModel* mo = compile_free(s);
  sprData* d = fx_data(mo);
  double qmax = -INFINITY;
  for (int n = 0; n < 3000; n++) {
    assert_int_equal(spr_step(mo, d), SPR_OK);
    qmax = fmax(qmax, d->q[0]);
  }
  spr_data_free(d);
  assert_true(qmax > 0.01); // it did lift off (a two-sided spring-damper would pull there)
  double min_tau, q = settle(mo, 4.0, &min_tau);
  print_message("resting on a one-sided spring: q %.9f m (closed form %.9f), least force %.3g N\n", q, -m * g / k,
                min_tau);
  assert_near(q, -m * g / k, 1e-9);
  assert_true(min_tau >= 0);
  spr_model_free(mo);
}

// Travel to a hard stop (closed forms). A load below the travel's (m g < k travel) settles at
// e = -m g / k, the stop untouched; a load beyond it reaches the stop and settles where spring
// and stop together carry it: k e + stop_k (e - travel) = m g (e the compression). The default
// stop is 100 k. An element held at its free length (one-sided, extension 0) carries a hanging
// mass on its extension stop at e = m g / stop_k. The ledger closes through the stop impacts.
static void test_spring_travel_stop(void** state) {
  (void)state;
  const double k = 1000, travel = 0.01, g = 9.81;
  for (int c = 0; c < 3; c++) {
    const double m = c == 0 ? 0.5 : 5, sk = c == 2 ? 0 : 3e5; // c = 2: the default stop (100 k)
    sprSpec* s = slider_spec(m, 1);
    int a = act_add(s, "spring", "j");
    act_set(s, a, "k", k);
    act_set(s, a, "c", 20);
    act_set(s, a, "travel", travel);
    if (sk > 0) act_set(s, a, "stop_k", sk);
    // the stop's damper switches on inside a step, which RK4 does not resolve: the ledger
    // residual converges with the step (1e-5 of the peak energy at 1e-4 s, 1.4e-7 at 1e-5 s,
    // 9e-11 at 1e-6 s), so this test steps at 1e-5 s
    fx_set_dt(s, 1e-5, SPR_INTEGRATOR_RK4);
    sprModel* mo = compile_free(s);
    double peak, win, diss;
    double r = ledger(mo, 0.5, &peak, &win, &diss);
    double min_tau, q = settle(mo, 4.0, &min_tau);
    const double K = sk > 0 ? sk : 100 * k;
    const double expect = m * g < k * travel ? -m * g / k : -(m * g + K * travel) / (k + K);
    print_message(
        "%.1f kg on %g mm of travel (stop %g N/m): q %.9f m, closed form %.9f m; ledger residual %.2e of %.3g J\n", m,
        1e3 * travel, K, q, expect, r, peak);
    assert_near(q, expect, 1e-9);
    assert_true(c == 0 ? q > -travel : q < -travel);
    assert_true(r < 1e-6);
    spr_model_free(mo);
  }
  sprSpec* s = slider_spec(2, 0);
  int a = act_add(s, "spring", "j");
  act_set(s, a, "k", k);
  act_set(s, a, "c", 20);
  act_set(s, a, "one_sided", 1);
  act_set(s, a, "extension", 0);
  act_set(s, a, "stop_k", 1e5);
  sprModel* mo = compile_free(s);
  double min_tau, q = settle(mo, 4.0, &min_tau);
  print_message("hanging on the extension stop: q %.9f m, closed form %.9f m\n", q, 2 * g / 1e5);
  assert_near(q, 2 * g / 1e5, 1e-10);
  spr_model_free(mo);
  // bad values name the parameter
  s = slider_spec(1, 1);
  a = act_add(s, "spring", "j");
  act_set(s, a, "k", 0);
  act_set(s, a, "travel", 0.01);
  char err[SPR_ERROR_SIZE];
  assert_null(spr_compile(s, err, sizeof err));
  assert_contains(err, "stop_k");
  assert_int_not_equal(spr_spec_set_actuator_param(s, a, "travel", -1), SPR_OK);
  spr_spec_free(s);
}

// ---------------------------------------------------------------- a user plugin from a shared object

// examples/user_plugin/my_bsea.c re-implements the b-SEA from its equations with plugin.h only.
// It performs the same floating-point operations in the same order as bsea.c + motor.h (both
// built with -ffp-contract=off), so the trajectories are expected to be bit-identical; the
// assertion allows 1e-12 so that a harmless reordering in either file does not fail it.
static void test_user_plugin_matches_builtin(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE];
  const sprActuatorPlugin* p = NULL;
  if (spr_plugin_load(SPRUNG_USER_PLUGIN, &p, err, sizeof err) != SPR_OK) fail_msg("%s", err);
  assert_string_equal(p->name, "my_bsea");
  assert_ptr_equal(spr_plugin_find("my_bsea"), p);
  // loading it again is harmless (the same table)
  assert_int_equal(spr_plugin_load(SPRUNG_USER_PLUGIN, NULL, err, sizeof err), SPR_OK);

  const char* names[2] = {"bsea", "my_bsea"};
  enum { NS = 20000 };
  double* traj[2];
  for (int r = 0; r < 2; r++) {
    sprSpec* s = arm_spec(2, 0.3, -1, 40 * M_PI / 180);
    int a = act_add(s, names[r], "j");
    act_set(s, a, "target", 10 * M_PI / 180);
    act_set(s, a, "hold", 0.8);
    act_set(s, a, "c", 0.05);
    act_set(s, a, "b", 2e-4);
    act_set(s, a, "ratio", 1.2);
    act_set(s, a, "tau_max", 2.0); // saturates early in the swing
    act_set(s, a, "k", 60);
    fx_set_dt(s, 1e-4, SPR_INTEGRATOR_RK4);
    sprModel* m = compile_free(s);
    sprData* d = fx_data(m);
    traj[r] = malloc(5 * NS * sizeof(double));
    for (int k = 0; k < NS; k++) {
      assert_int_equal(spr_step(m, d), SPR_OK);
      double* row = traj[r] + 5 * k;
      row[0] = d->q[0];
      row[1] = d->qd[0];
      row[2] = d->x[0];
      row[3] = d->xd[0];
      row[4] = d->act[0].tau_gearbox;
    }
    spr_data_free(d);
    spr_model_free(m);
  }
  double worst = 0;
  int identical = memcmp(traj[0], traj[1], 5 * NS * sizeof(double)) == 0;
  for (int k = 0; k < 5 * NS; k++) worst = fmax(worst, fabs(traj[0][k] - traj[1][k]) / fmax(1.0, fabs(traj[0][k])));
  print_message("user plugin vs built-in bsea over %d RK4 steps: max difference %.3g (%s)\n", NS, worst,
                identical ? "bit-identical" : "not bit-identical");
  assert_true(worst <= 1e-12);
  free(traj[0]);
  free(traj[1]);
}

// ---------------------------------------------------------------- registry and bad input

static void nop_compute(const sprActuatorCompute* io) { (void)io; }

static void test_registry_errors(void** state) {
  (void)state;
  char err[SPR_ERROR_SIZE], want[64];
  // wrong ABI version: the message names it and the versions this sprung loads
  static sprActuatorPlugin future = {SPR_PLUGIN_TABLE_HEADER, .name = "from_the_future", .njoint = 1,
                                     .compute = nop_compute};
  future.abi = SPR_PLUGIN_ABI + 1;
  assert_int_equal(spr_plugin_register(&future, err, sizeof err), SPR_ERR_PLUGIN);
  snprintf(want, sizeof want, "ABI version %d", SPR_PLUGIN_ABI + 1);
  assert_contains(err, want);
  snprintf(want, sizeof want, "loads versions 1 and %d", SPR_PLUGIN_ABI);
  assert_contains(err, want);
  assert_null(spr_plugin_find("from_the_future"));
  // a different table under a taken name
  static sprActuatorPlugin impostor = {SPR_PLUGIN_TABLE_HEADER, .name = "bsea", .njoint = 1, .compute = nop_compute};
  assert_int_equal(spr_plugin_register(&impostor, err, sizeof err), SPR_ERR_PLUGIN);
  assert_contains(err, "already registered");
  // a file that is not there
  assert_int_equal(spr_plugin_load("/nonexistent/libnothing.so", NULL, err, sizeof err), SPR_ERR_PLUGIN);
  assert_contains(err, "cannot load plugin");
  // the built-ins are all there
  const char* builtin[4] = {"spring", "stiff", "bsea", "impedance"};
  for (int i = 0; i < 4; i++) assert_non_null(spr_plugin_find(builtin[i]));

  sprSpec* s = disc_spec(0.05, 0, 0);
  int a = act_add(s, "bsea", "j");
  // unknown name: named, with the plugin's list
  assert_int_equal(spr_spec_set_actuator_param(s, a, "kk", 1), SPR_ERR_INVALID);
  assert_contains(spr_spec_error(s), "'kk'");
  assert_contains(spr_spec_error(s), "bsea:j");
  assert_contains(spr_spec_error(s), "J_rotor");
  // out of range: named with its range
  assert_int_equal(spr_spec_set_actuator_param(s, a, "k", -1), SPR_ERR_INVALID);
  assert_contains(spr_spec_error(s), "'k'");
  assert_contains(spr_spec_error(s), "[0, inf]");
  assert_int_equal(spr_spec_set_actuator_param(s, a, "k", NAN), SPR_ERR_INVALID);
  // an infinity inside the declared range is a value like any other
  assert_int_equal(spr_spec_set_actuator_param(s, a, "tau_max", INFINITY), SPR_OK);
  assert_int_equal(spr_spec_set_actuator_param(s, a, "target", -INFINITY), SPR_OK);
  spr_spec_free(s);
}

// compile s and expect failure with every needle in the message
static void expect_compile_error(sprSpec* s, const char* n1, const char* n2) {
  char err[SPR_ERROR_SIZE];
  sprModel* m = spr_compile(s, err, sizeof err);
  if (m) fail_msg("compiled, expected an error with '%s'", n1);
  assert_contains(err, n1);
  if (n2) assert_contains(err, n2);
  spr_spec_free(s);
}

static void test_validation_errors(void** state) {
  (void)state;
  sprSpec* s = disc_spec(0.05, 0, 0);
  act_add(s, "impedance", "j"); // kp is required
  expect_compile_error(s, "impedance:j", "'kp'");

  struct {
    const char* plugin;
    const char* param;
    double v;
    const char* needle;
  } bad[] = {
      {"stiff", "N", 0, "N must be > 0"},
      {"bsea", "N", 0, "N must be > 0"},
      {"stiff", "ratio", 0, "ratio must be > 0"},
      {"bsea", "k", 0, "k must be > 0"},
      {"bsea", "tau_max", 0, "tau_max must be > 0"},
      {"impedance", "mass", 0, "mass must be > 0"},
      {"impedance", "periodic", 0.5, "periodic must be 0 or 1"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    s = disc_spec(0.05, 0, 0);
    int a = act_add(s, bad[i].plugin, "j");
    if (!strcmp(bad[i].plugin, "impedance")) act_set(s, a, "kp", 1);
    act_set(s, a, bad[i].param, bad[i].v);
    expect_compile_error(s, bad[i].needle, bad[i].plugin);
  }
  // the motor of a b-SEA must have inertia
  s = disc_spec(0.05, 0, 0);
  int a = act_add(s, "bsea", "j");
  act_set(s, a, "J_rotor", 0);
  act_set(s, a, "J_gear", 0);
  expect_compile_error(s, "J_rotor + J_gear must be > 0", NULL);
  // hold needs a position loop, and a motor strong enough
  s = disc_spec(0.05, 0, 0);
  a = act_add(s, "stiff", "j");
  act_set(s, a, "kp", 0);
  act_set(s, a, "hold", 1);
  expect_compile_error(s, "needs kp > 0", NULL);
  s = disc_spec(0.05, 0, 0);
  a = act_add(s, "bsea", "j");
  act_set(s, a, "tau_max", 1);
  act_set(s, a, "ratio", 2);
  act_set(s, a, "hold", 3);
  expect_compile_error(s, "above tau_max", NULL);
  // motors act on rotary joints
  s = spr_spec_new();
  sprBodyDef base = fx_body("base", 1, 0, 0, 0, 1), cart = fx_body("cart", 1, 0, 0, 0, 0.1);
  spr_spec_add_body(s, &base);
  spr_spec_add_body(s, &cart);
  fx_joint(s, "slide", SPR_JOINT_PRISMATIC, 0, 1, 0, 0, 0, 1, 0, 0);
  act_add(s, "stiff", "slide");
  expect_compile_error(s, "rotary joints only", "slide");

  // a malformed table cannot be seen by validate (it gets the parameters only): the torque is
  // NaN where the table is read, and the first step reports it, naming the joint
  s = disc_spec(0.05, 0, 0);
  a = act_add(s, "impedance", "j");
  act_set(s, a, "kp", 1);
  const double odd[3] = {0, 1, 2};
  assert_int_equal(spr_spec_set_actuator_table(s, a, odd, 3), SPR_OK);
  sprModel* m = compile_free(s);
  sprData* d = fx_data(m);
  assert_int_equal(spr_step(m, d), SPR_ERR_DIVERGED);
  assert_contains(d->error, "'j'");
  spr_data_free(d);
  spr_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_reflected_inertia_single),
      cmocka_unit_test(test_reflected_inertia_chain),
      cmocka_unit_test(test_bsea_frequencies),
      cmocka_unit_test(test_stiff_pd_reflection),
      cmocka_unit_test(test_stiff_static_sag),
      cmocka_unit_test(test_bsea_hold),
      cmocka_unit_test(test_saturation_and_limit_flags),
      cmocka_unit_test(test_impedance_case1_constant),
      cmocka_unit_test(test_impedance_case2_passive),
      cmocka_unit_test(test_impedance_sources),
      cmocka_unit_test(test_ledger_bsea),
      cmocka_unit_test(test_ledger_stiff_and_impedance),
      cmocka_unit_test(test_spring_one_sided),
      cmocka_unit_test(test_spring_travel_stop),
      cmocka_unit_test(test_user_plugin_matches_builtin),
      cmocka_unit_test(test_registry_errors),
      cmocka_unit_test(test_validation_errors),
  };
  return cmocka_run_group_tests_name("actuators", tests, NULL, NULL);
}
