/* labels: unit;validation -- sprung tests, test_events.c: guards located by root finding, point
 * constraints, the plastic impact map, the eigenvalue routine and the fixed-point search
 * (issue 9 engine capabilities), against closed forms and hand derivations. */
#include <stdlib.h>

#include "fixtures.h"
#include "sprung/events.h"
#include "sprung/analysis/gait.h"
#include "sprung/analysis/quasi.h"
#include "internal.h"

static const double G = 9.81;

// ---------------------------------------------------------------- event location

// A point mass on a vertical slider thrown up at v0 from z0. Its height z(t) = z0 + v0 t - g t^2/2
// reaches the ground at t* = (v0 + sqrt(v0^2 + 2 g z0)) / g; its velocity vanishes at the apex
// t_a = v0 / g. RK4 integrates the quadratic exactly, so the located times must match the closed
// forms to the event tolerance (1e-12 s); the acceptance bound is 1e-9 s. The step (7 ms) puts
// neither event on a step boundary.
static sprModel* slider_mass(double z0, double v0, double dt) {
  sprSpec* s = spr_spec_new();
  sprBodyDef b = fx_body("mass", 1.0, 0, 0, 0, 1e-3);
  spr_spec_add_body(s, &b);
  sprRootDef r = spr_root_def_default();
  r.type = SPR_ROOT_SLIDER;
  r.q0[0] = z0;
  r.qd0[0] = v0;
  spr_spec_set_root(s, &r);
  fx_set_dt(s, dt, SPR_INTEGRATOR_RK4);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  return m;
}

static double height(const sprModel* m, sprData* d, void* user) {
  (void)user;
  double p[3];
  static const double o[3] = {0, 0, 0};
  spr_point_state(m, d, 0, o, p, NULL);
  return p[2];
}

static double vertical_velocity(const sprModel* m, sprData* d, void* user) {
  (void)m;
  (void)user;
  return d->qd[0];
}

static void test_event_falling_mass(void** state) {
  (void)state;
  const double z0 = 1.0, v0 = 0.7;
  sprModel* m = slider_mass(z0, v0, 7e-3);
  sprData* d = fx_data(m);
  int g_ground = spr_guard_add(d, "ground", height, NULL, SPR_CROSS_FALLING);
  int g_apex = spr_guard_add(d, "apex", vertical_velocity, NULL, SPR_CROSS_FALLING);
  assert_true(g_ground >= 0 && g_apex >= 0);
  const double t_apex = v0 / G, t_ground = (v0 + sqrt(v0 * v0 + 2 * G * z0)) / G;
  sprEvent ev;
  int seen = 0;
  while (d->time < 2.0 && seen < 2) {
    assert_int_equal(spr_step_event(m, d, 0, &ev), SPR_OK);
    if (ev.guard == SPR_NONE) continue;
    if (seen == 0) {
      assert_int_equal(ev.guard, g_apex);
      assert_string_equal(ev.name, "apex");
      print_message("apex: located %.15f s, closed form %.15f s, |diff| %.2e s, %d trials\n", ev.time, t_apex,
                    fabs(ev.time - t_apex), ev.iterations);
      assert_near(ev.time, t_apex, 1e-9);
      assert_true(ev.bracket <= 1e-12);
      assert_true(d->qd[0] <= 0 && d->qd[0] > -1e-9); // just past the crossing
    } else {
      assert_int_equal(ev.guard, g_ground);
      print_message("ground: located %.15f s, closed form %.15f s, |diff| %.2e s, %d trials\n", ev.time, t_ground,
                    fabs(ev.time - t_ground), ev.iterations);
      assert_near(ev.time, t_ground, 1e-9);
      assert_true(d->q[0] <= 0 && d->q[0] > -1e-9);
      // the state at the event is the closed form's
      assert_near(d->qd[0], v0 - G * t_ground, 1e-9);
    }
    seen++;
  }
  assert_int_equal(seen, 2);
  // a falling guard already past its crossing does not fire again
  assert_int_equal(spr_step_event(m, d, 0, &ev), SPR_OK);
  assert_int_equal(ev.guard, SPR_NONE);
  spr_data_free(d);
  spr_model_free(m);
}

// two guards crossing within the same step: the earlier one fires first, then the later one
static double above_half(const sprModel* m, sprData* d, void* user) { return height(m, d, user) - 0.5; }
static double above_level(const sprModel* m, sprData* d, void* user) { return height(m, d, user) - *(double*)user; }

static void test_event_earliest_of_two(void** state) {
  (void)state;
  sprModel* m = slider_mass(1.0, 0.0, 0.05); // a long step: both crossings inside one step
  sprData* d = fx_data(m);
  double level = 0.49;
  spr_guard_add(d, "lower", above_level, &level, SPR_CROSS_ANY); // crosses later
  spr_guard_add(d, "upper", above_half, NULL, SPR_CROSS_FALLING);
  sprEvent ev;
  double t1 = NAN, t2 = NAN;
  while (d->time < 1.0 && isnan(t2)) {
    assert_int_equal(spr_step_event(m, d, 0, &ev), SPR_OK);
    if (ev.guard == SPR_NONE) continue;
    if (isnan(t1)) {
      assert_string_equal(ev.name, "upper");
      t1 = ev.time;
    } else {
      assert_string_equal(ev.name, "lower");
      t2 = ev.time;
    }
  }
  assert_near(t1, sqrt(2 * 0.5 / G), 1e-9);
  assert_near(t2, sqrt(2 * 0.51 / G), 1e-9);
  // disabled guards do not fire; spr_run_until lands on its end time
  spr_guard_clear(d);
  assert_int_equal(spr_run_until(m, d, 0.5, &ev), SPR_OK);
  assert_int_equal(ev.guard, SPR_NONE);
  assert_near(d->time, 0.5, 1e-12);
  spr_data_free(d);
  spr_model_free(m);
}

// two guards with the same root fire together (sprEvent.fired), and neither is lost
static double above_half_again(const sprModel* m, sprData* d, void* user) { return 2.0 * (height(m, d, user) - 0.5); }

static void test_event_simultaneous(void** state) {
  (void)state;
  sprModel* m = slider_mass(1.0, 0.0, 0.01);
  sprData* d = fx_data(m);
  int a = spr_guard_add(d, "a", above_half, NULL, SPR_CROSS_FALLING);
  int b = spr_guard_add(d, "b", above_half_again, NULL, SPR_CROSS_FALLING);
  sprEvent ev;
  int events = 0;
  while (d->time < 0.6) {
    assert_int_equal(spr_step_event(m, d, 0, &ev), SPR_OK);
    if (ev.guard == SPR_NONE) continue;
    events++;
    assert_true(spr_event_fired(&ev, a) && spr_event_fired(&ev, b));
    assert_near(ev.time, sqrt(2 * 0.5 / G), 1e-9);
  }
  assert_int_equal(events, 1);
  spr_data_free(d);
  spr_model_free(m);
}

// ---------------------------------------------------------------- impact map (hand derivation)

// Two links in the x-z plane: link 1 (root, planar x-z + pitch) from the impact point P (its
// origin) along its x axis, COM d1, joint at l1; link 2 from the joint along its x axis, COM l2.
// Before the impact the system moves with a general velocity; the impact pins P. With
// (a x b)_y = a_z b_x - a_x b_z, u1, u2 the link directions, J = l1 u1, s = l2 u2, the impulse
// acts at P only, so two angular momenta are conserved:
//   H_P  = sum_i m_i (c_i x v_i)_y + I_i W_i           (whole system about P)
//   H_J2 = m2 (s x v_c2)_y + I2 W2                    (link 2 about the joint)
// and after the impact (v_P = 0, link angular velocities W1, W2):
//   H_P  = [m1 d1^2 + I1 + m2 (l1^2 + J.s)] W1 + [m2 (J.s + l2^2) + I2] W2
//   H_J2 = m2 (J.s) W1 + (m2 l2^2 + I2) W2
// Solving these two equations gives W1, W2, hence the kinetic energy lost.
static double cross_y(const double* a, const double* b) { return a[2] * b[0] - a[0] * b[2]; }
static double v3_dot_test(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static void w_cross(double w, const double* r, double* out) {
  out[0] = w * r[2];
  out[1] = 0;
  out[2] = -w * r[0];
}

static void test_impact_two_link(void** state) {
  (void)state;
  const double m1 = 0.7, m2 = 1.3, d1 = 0.12, l1 = 0.3, l2 = 0.45, I1 = 0.004, I2 = 0.02;
  const double p0 = -0.4, q0 = 1.9, vx = 1.1, vz = -0.6, w1 = 0.8, w2 = -1.7;
  sprSpec* s = spr_spec_new();
  sprBodyDef b1 = fx_body("link1", m1, d1, 0, 0, I1);
  sprBodyDef b2 = fx_body("link2", m2, l2, 0, 0, I2);
  int i1 = spr_spec_add_body(s, &b1), i2 = spr_spec_add_body(s, &b2);
  int j = fx_joint(s, "joint", SPR_JOINT_REVOLUTE, i1, i2, l1, 0, 0, 0, 1, 0);
  spr_spec_joint(s, j)->q0 = q0;
  spr_spec_joint(s, j)->qd0 = w2;
  sprRootDef r = spr_root_def_default();
  r.type = SPR_ROOT_PLANAR_XZ_PITCH;
  r.q0[0] = 0.2;
  r.q0[1] = 0.3;
  r.q0[2] = p0;
  r.qd0[0] = vx;
  r.qd0[1] = vz;
  r.qd0[2] = w1;
  spr_spec_set_root(s, &r);
  sprOptions o = spr_spec_options(s);
  o.gravity[2] = -G;
  spr_spec_set_options(s, &o);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);

  // the hand computation, from the initial state
  const double u1[3] = {cos(p0), 0, -sin(p0)}, u2[3] = {cos(p0 + q0), 0, -sin(p0 + q0)};
  double J[3], sv[3], c1[3], c2[3], t[3], vc1[3], vJ[3], vc2[3];
  for (int k = 0; k < 3; k++) {
    J[k] = l1 * u1[k];
    sv[k] = l2 * u2[k];
    c1[k] = d1 * u1[k];
    c2[k] = J[k] + sv[k];
  }
  const double W1 = w1, W2 = w1 + w2, vP[3] = {vx, 0, vz};
  w_cross(W1, c1, t);
  for (int k = 0; k < 3; k++) vc1[k] = vP[k] + t[k];
  w_cross(W1, J, t);
  for (int k = 0; k < 3; k++) vJ[k] = vP[k] + t[k];
  w_cross(W2, sv, t);
  for (int k = 0; k < 3; k++) vc2[k] = vJ[k] + t[k];
  const double HP = m1 * cross_y(c1, vc1) + I1 * W1 + m2 * cross_y(c2, vc2) + I2 * W2;
  const double HJ = m2 * cross_y(sv, vc2) + I2 * W2;
  const double Js = v3_dot_test(J, sv);
  double A[4] = {m1 * d1 * d1 + I1 + m2 * (l1 * l1 + Js), m2 * (Js + l2 * l2) + I2, m2 * Js, m2 * l2 * l2 + I2};
  double det = A[0] * A[3] - A[1] * A[2];
  const double W1p = (HP * A[3] - A[1] * HJ) / det, W2p = (A[0] * HJ - A[2] * HP) / det;
  const double K0 = 0.5 * m1 * (vc1[0] * vc1[0] + vc1[2] * vc1[2]) + 0.5 * I1 * W1 * W1 +
                    0.5 * m2 * (vc2[0] * vc2[0] + vc2[2] * vc2[2]) + 0.5 * I2 * W2 * W2;
  double a1[3], a2[3], aJ[3];
  w_cross(W1p, c1, a1);
  w_cross(W1p, J, aJ);
  w_cross(W2p, sv, t);
  for (int k = 0; k < 3; k++) a2[k] = aJ[k] + t[k];
  const double K1 =
      0.5 * m1 * v3_dot_test(a1, a1) + 0.5 * I1 * W1p * W1p + 0.5 * m2 * v3_dot_test(a2, a2) + 0.5 * I2 * W2p * W2p;

  // sprung: pin the impact point, apply the plastic impact
  sprConstraintDef c = spr_constraint_def_default();
  c.name = "P";
  c.body = 0;
  int id = spr_constraint_add(m, d, &c);
  assert_true(id >= 0);
  sprImpact im;
  sprEnergy e0, e1;
  spr_energy(m, d, &e0);
  assert_int_equal(spr_impact(m, d, &im), SPR_OK);
  spr_energy(m, d, &e1);
  print_message(
      "two-link impact: KE %.12f -> %.12f J (hand %.12f -> %.12f), lost %.12f J (hand %.12f), rank %d of %d rows\n",
      im.kinetic_before, im.kinetic_after, K0, K1, im.dissipated, K0 - K1, im.rank, im.rows);
  assert_int_equal(im.rows, 3);
  assert_int_equal(im.rank, 2); // x and z; the planar model cannot move along y: that row is dropped
  assert_near(im.kinetic_before, K0, 1e-12);
  assert_near(im.dissipated, K0 - K1, 1e-10);
  assert_true(im.residual < 1e-12);
  assert_near(d->qd[0], 0, 1e-12);
  assert_near(d->qd[1], 0, 1e-12);
  assert_near(d->qd[2], W1p, 1e-10);
  assert_near(d->qd[3], W2p - W1p, 1e-10);
  // momentum about the impact point and of link 2 about the joint, from sprung's own body states
  double P[3], Jw[3], H1 = 0, H2 = 0;
  static const double o3[3] = {0, 0, 0}, jl[3] = {0.3, 0, 0};
  spr_point_state(m, d, 0, o3, P, NULL);
  spr_point_state(m, d, 0, jl, Jw, NULL);
  for (int b = 0; b < 2; b++) {
    double rc[3];
    for (int k = 0; k < 3; k++) rc[k] = d->body_xcom[3 * b + k] - P[k];
    H1 += m->body_mass[b] * cross_y(rc, d->body_vcom + 3 * b) + (b ? I2 : I1) * d->body_omega[3 * b + 1];
  }
  double r2[3];
  for (int k = 0; k < 3; k++) r2[k] = d->body_xcom[3 + k] - Jw[k];
  H2 = m2 * cross_y(r2, d->body_vcom + 3) + I2 * d->body_omega[4];
  print_message("H_P %.15f -> %.15f, H_J2 %.15f -> %.15f\n", HP, H1, HJ, H2);
  assert_near(H1, HP, 1e-12);
  assert_near(H2, HJ, 1e-12);
  // the ledger books the loss as ground dissipation: the residual does not move
  assert_near(e1.dissipated_ground - e0.dissipated_ground, im.dissipated, 1e-14);
  assert_near(e1.residual, e0.residual, 1e-12);
  // the impulse at P equals the change of linear momentum
  double imp[3];
  spr_constraint_impulse(d, id, imp);
  const double px0 = m1 * vc1[0] + m2 * vc2[0], px1 = m1 * a1[0] + m2 * a2[0];
  assert_near(imp[0], px1 - px0, 1e-10);
  spr_data_free(d);
  spr_model_free(m);
}

// ---------------------------------------------------------------- constraints

// A free rod (planar x-z + pitch root) pinned at its top point is a physical pendulum. It must
// follow the same rod hinged by a revolute joint (the closed form's model) to integration
// accuracy, keep the pinned point in place, and conserve energy.
static sprModel* rod(int hinged, double theta0) {
  sprSpec* s = spr_spec_new();
  sprBodyDef b = fx_body("rod", 2.0, 0, 0, -0.5, 0.04);
  if (hinged) {
    sprBodyDef base = fx_body("base", 1.0, 0, 0, 0, 0.01);
    int ib = spr_spec_add_body(s, &base), ir = spr_spec_add_body(s, &b);
    int j = fx_joint(s, "hinge", SPR_JOINT_REVOLUTE, ib, ir, 0, 0, 0, 0, 1, 0);
    spr_spec_joint(s, j)->q0 = theta0;
  } else {
    spr_spec_add_body(s, &b);
    sprRootDef r = spr_root_def_default();
    r.type = SPR_ROOT_PLANAR_XZ_PITCH;
    r.q0[2] = theta0;
    spr_spec_set_root(s, &r);
  }
  fx_set_dt(s, 1e-3, SPR_INTEGRATOR_RK4);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  return m;
}

static void test_constraint_pinned_pendulum(void** state) {
  (void)state;
  sprModel* mf = rod(0, 1.0);
  sprModel* mh = rod(1, 1.0);
  sprData* df = fx_data(mf);
  sprData* dh = fx_data(mh);
  sprConstraintDef c = spr_constraint_def_default();
  c.body = 0;
  c.axes = 1 | 4; // x and z: the planar model cannot move along y
  int id = spr_constraint_add(mf, df, &c);
  assert_true(id >= 0);
  assert_int_equal(spr_constraint_count(df), 1);
  double worst = 0, drift = 0, vdrift = 0;
  for (int i = 0; i < 3000; i++) {
    assert_int_equal(spr_step(mf, df), SPR_OK);
    assert_int_equal(spr_step(mh, dh), SPR_OK);
    worst = fmax(worst, fabs(df->q[2] - dh->q[0]));
    double ep, ev;
    spr_constraint_drift(mf, df, &ep, &ev);
    drift = fmax(drift, ep);
    vdrift = fmax(vdrift, ev);
  }
  sprEnergy e;
  spr_energy(mf, df, &e);
  double f[3];
  spr_constraint_force(mf, df, id, f);
  print_message(
      "pinned rod vs hinged rod over 3 s: |d theta| <= %.2e rad, drift %.2e m, %.2e m/s, ledger %.2e J, pin force "
      "(%.3f, %.3f) N\n",
      worst, drift, vdrift, e.residual, f[0], f[2]);
  assert_true(worst < 1e-9);
  assert_true(drift < 1e-9);
  assert_true(vdrift < 1e-9);
  assert_true(fabs(e.residual) < 1e-8);
  // with Baumgarte the drift is bounded tighter still; projection puts it back to round-off
  spr_constraint_set_baumgarte(df, 20.0);
  for (int i = 0; i < 1000; i++) assert_int_equal(spr_step(mf, df), SPR_OK);
  double ep, ev;
  spr_constraint_drift(mf, df, &ep, &ev);
  assert_true(ep < 1e-9 && ev < 1e-9);
  df->q[0] += 1e-4; // push it off
  df->qd[1] += 1e-3;
  assert_int_equal(spr_constraint_project(mf, df, 1e-13, 10), SPR_OK);
  spr_constraint_drift(mf, df, &ep, &ev);
  assert_true(ep < 1e-12 && ev < 1e-12);
  // removing it frees the body: its centre of mass falls freely (RK4 is exact for the parabola)
  assert_int_equal(spr_constraint_remove(df, id), SPR_OK);
  assert_int_equal(spr_constraint_count(df), 0);
  double v0[3], v1[3], qf[3];
  spr_com(mf, df, NULL, v0);
  for (int i = 0; i < 100; i++) assert_int_equal(spr_step(mf, df), SPR_OK);
  spr_com(mf, df, NULL, v1);
  assert_near(v1[2] - v0[2], -G * 0.1, 1e-9);
  assert_near(v1[0], v0[0], 1e-9);
  assert_int_equal(spr_constraint_qfrc(mf, df, qf), SPR_OK);
  assert_near(qf[0], 0, 0);
  spr_data_free(df);
  spr_data_free(dh);
  spr_model_free(mf);
  spr_model_free(mh);
}

// A pin on a middle link of a floating chain with revolute and prismatic joints, armature and a
// spring. (1) The pinned point's true acceleration, by central differences of its velocity along
// the state's own motion (q(t +- e) = q (+) (+-e qd + e^2/2 qdd), qd +- e qdd), must vanish: this
// checks the point Jacobian and its bias terms for every joint kind and the floating root
// independently of the integrator. (2) Over a run the drift stays bounded and the ledger closes.
// Note: RK4 integrates the floating root's orientation only to second order (the stage angular
// velocities are combined before the exponential), so without Baumgarte the drift of a spinning
// floating chain shrinks 4x per halved step, not 16x.
static void point_velocity_at(const sprModel* m, sprData* d, const double* q, const double* qd, int body,
                              const double* local, double* v) {
  memcpy(d->q, q, (size_t)m->nq * sizeof(double));
  memcpy(d->qd, qd, (size_t)m->nv * sizeof(double));
  spr_forward(m, d);
  spr_point_state(m, d, body, local, NULL, v);
}

static void test_constraint_floating_chain(void** state) {
  (void)state;
  sprSpec* s = spr_spec_new();
  sprBodyDef b0 = fx_body("torso", 3.0, 0.02, 0.01, 0.05, 0.05);
  b0.inertia[1] = 0.07;
  sprBodyDef b1 = fx_body("arm", 1.0, 0.1, 0, 0, 0.01);
  sprBodyDef b2 = fx_body("slide", 0.5, 0, 0, -0.05, 0.004);
  sprBodyDef b3 = fx_body("hand", 0.3, 0.05, 0, 0, 0.002);
  int i0 = spr_spec_add_body(s, &b0), i1 = spr_spec_add_body(s, &b1), i2 = spr_spec_add_body(s, &b2),
      i3 = spr_spec_add_body(s, &b3);
  int j1 = fx_joint(s, "shoulder", SPR_JOINT_REVOLUTE, i0, i1, 0.1, 0.05, 0, 0.3, 1, 0.2);
  int j2 = fx_joint(s, "slider", SPR_JOINT_PRISMATIC, i1, i2, 0.2, 0, 0, 1, 0, 0.3);
  int j3 = fx_joint(s, "wrist", SPR_JOINT_REVOLUTE, i2, i3, 0, 0, -0.1, 1, 0, 0);
  spr_spec_joint(s, j1)->qd0 = 1.5;
  spr_spec_joint(s, j2)->qd0 = -0.3;
  spr_spec_joint(s, j2)->stiffness = 40;
  spr_spec_joint(s, j3)->qd0 = 2.0;
  spr_spec_joint(s, j3)->armature = 0.01;
  sprRootDef r = spr_root_def_default();
  r.type = SPR_ROOT_FLOATING;
  r.pos[2] = 1.0;
  r.qd0[0] = 0.4;
  r.qd0[3] = 0.7;
  r.qd0[4] = -0.5;
  r.qd0[5] = 1.1;
  spr_spec_set_root(s, &r);
  fx_set_dt(s, 2.5e-4, SPR_INTEGRATOR_RK4);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  sprConstraintDef c = spr_constraint_def_default();
  c.body = i3; // on the last link: every joint kind is between it and the root
  c.pos[0] = 0.08;
  int id = spr_constraint_add(m, d, &c);
  assert_true(id >= 0);
  sprImpact im;
  assert_int_equal(spr_impact(m, d, &im), SPR_OK); // make the velocities consistent first
  assert_int_equal(im.rank, 3);
  for (int i = 0; i < 37; i++) assert_int_equal(spr_step(m, d), SPR_OK); // a generic state

  // (1) the pinned point does not accelerate
  double q[16], qd[16], qdd[16], qa[16], qda[16], v[16], vp[3], vm[3];
  assert_int_equal(spr_forward(m, d), SPR_OK);
  memcpy(q, d->q, (size_t)m->nq * sizeof(double));
  memcpy(qd, d->qd, (size_t)m->nv * sizeof(double));
  memcpy(qdd, d->qdd, (size_t)m->nv * sizeof(double));
  sprData* probe = fx_data(m); // no constraint: a pure kinematics probe
  const double e = 3e-6;
  for (int sgn = -1; sgn <= 1; sgn += 2) {
    for (int k = 0; k < m->nv; k++) {
      v[k] = sgn * e * qd[k] + 0.5 * e * e * qdd[k];
      qda[k] = qd[k] + sgn * e * qdd[k];
    }
    spr__integrate_q(m, q, v, 1.0, qa);
    point_velocity_at(m, probe, qa, qda, i3, c.pos, sgn > 0 ? vp : vm);
  }
  double acc = 0, vel[3];
  for (int k = 0; k < 3; k++) acc = fmax(acc, fabs(vp[k] - vm[k]) / (2 * e));
  point_velocity_at(m, probe, q, qd, i3, c.pos, vel);
  double f[3];
  spr_constraint_force(m, d, id, f);
  print_message("pinned point: |a| = %.2e m/s^2 by central differences, |v| = %.2e m/s, pin force |F| = %.3f N\n", acc,
                fmax(fabs(vel[0]), fmax(fabs(vel[1]), fabs(vel[2]))), sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]));
  assert_true(acc < 1e-7); // the difference quotient's own error is 1.5e-9 at this step (it falls as e^2)
  spr_data_free(probe);

  // (2) a run, without and with Baumgarte stabilisation
  sprEnergy e0, e1;
  spr_energy(m, d, &e0);
  sprData* db = fx_data(m);
  spr_data_copy(m, db, d);
  assert_int_equal(spr_constraint_count(db), 1); // copies carry the constraint
  spr_constraint_set_baumgarte(db, 100.0);
  double drift = 0, drift_b = 0;
  for (int i = 0; i < 4000; i++) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    assert_int_equal(spr_step(m, db), SPR_OK);
    double ep;
    spr_constraint_drift(m, d, &ep, NULL);
    drift = fmax(drift, ep);
    spr_constraint_drift(m, db, &ep, NULL);
    drift_b = fmax(drift_b, ep);
  }
  spr_energy(m, d, &e1);
  print_message(
      "pinned floating chain, 1 s at 0.25 ms: drift %.2e m (Baumgarte 100 rad/s: %.2e m), ledger %.2e J of %.3f J\n",
      drift, drift_b, e1.residual - e0.residual, e1.total);
  assert_true(drift < 1e-5); // second-order orientation integration (see above)
  assert_true(drift_b < 0.1 * drift && drift_b < 1e-7);
  assert_true(fabs(e1.residual - e0.residual) < 1e-6);
  spr_data_reset(m, db);
  assert_int_equal(spr_constraint_count(db), 0);
  spr_data_free(db);
  spr_data_free(d);
  spr_model_free(m);
}

// A disc rolling without slip down a slope of angle a: its centre accelerates at
// g sin a / (1 + I / (m r^2)) along the slope (a constant, so RK4 is exact up to round-off).
static void test_constraint_rolling_disc(void** state) {
  (void)state;
  const double a = 0.2, rr = 0.3, mass = 2.0, I = 0.5 * mass * rr * rr;
  sprSpec* s = spr_spec_new();
  sprBodyDef b = fx_body("disc", mass, 0, 0, 0, I);
  spr_spec_add_body(s, &b);
  sprRootDef r = spr_root_def_default();
  r.type = SPR_ROOT_PLANAR_XZ_PITCH;
  // the slope falls towards +x; put the centre rr above it at x = 0
  r.q0[1] = rr / cos(a);
  spr_spec_set_root(s, &r);
  sprGroundDef g = spr_ground_def_slope(-a);
  spr_spec_set_ground(s, &g);
  fx_set_dt(s, 1e-3, SPR_INTEGRATOR_RK4);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  sprConstraintDef c = spr_constraint_def_default();
  c.type = SPR_CONSTRAINT_ROLL;
  c.body = 0;
  c.radius = rr;
  assert_true(spr_constraint_add(m, d, &c) >= 0);
  for (int i = 0; i < 1000; i++) assert_int_equal(spr_step(m, d), SPR_OK);
  const double acc = G * sin(a) / (1 + I / (mass * rr * rr)), t = d->time;
  const double sl = 0.5 * acc * t * t;
  double ep, ev;
  spr_constraint_drift(m, d, &ep, &ev);
  print_message(
      "rolling disc: %.12f m along the slope after %.3f s (closed form %.12f), drift %.2e m, slip %.2e m/s, spin %.9f "
      "rad (s / r %.9f)\n",
      d->q[0] / cos(a), t, sl, ep, ev, d->q[2], sl / rr);
  assert_near(d->q[0], sl * cos(a), 1e-10);
  assert_near(d->q[1], rr / cos(a) - sl * sin(a), 1e-10);
  assert_near(d->q[2], sl / rr, 1e-9); // rolls, does not slide
  assert_true(ep < 1e-10 && ev < 1e-10);
  spr_data_free(d);
  spr_model_free(m);
}

static void test_constraint_bad_input(void** state) {
  (void)state;
  sprModel* m = rod(0, 0.0);
  sprData* d = fx_data(m);
  sprConstraintDef c = spr_constraint_def_default();
  c.body = 5;
  assert_int_equal(spr_constraint_add(m, d, &c), SPR_NONE);
  assert_contains(d->error, "does not exist");
  c.body = 0;
  c.type = SPR_CONSTRAINT_ROLL;
  c.radius = -1;
  assert_int_equal(spr_constraint_add(m, d, &c), SPR_NONE);
  assert_contains(d->error, "radius");
  assert_int_equal(spr_impact(m, d, NULL), SPR_ERR_INVALID);
  assert_int_equal(spr_constraint_remove(d, 3), SPR_ERR_INVALID);
  c = spr_constraint_def_default();
  c.body = 0;
  for (int i = 0; i < SPR_MAX_CONSTRAINTS; i++) assert_true(spr_constraint_add(m, d, &c) >= 0);
  assert_int_equal(spr_constraint_add(m, d, &c), SPR_NONE);
  assert_contains(d->error, "already holds");
  spr_data_free(d);
  spr_model_free(m);
}

// ---------------------------------------------------------------- eigenvalues and fixed points

static int has_eig(const double* re, const double* im, int n, double r, double i, double tol) {
  for (int k = 0; k < n; k++)
    if (fabs(re[k] - r) < tol && fabs(im[k] - i) < tol) return 1;
  return 0;
}

// det(A - z I) for complex z, by complex Gaussian elimination
static double char_residual(const double* A, int n, double zr, double zi) {
  double Ar[64], Ai[64];
  for (int i = 0; i < n * n; i++) {
    Ar[i] = A[i];
    Ai[i] = 0;
  }
  for (int i = 0; i < n; i++) {
    Ar[i * n + i] -= zr;
    Ai[i * n + i] -= zi;
  }
  double dr = 1, di = 0;
  for (int c = 0; c < n; c++) {
    int p = c;
    for (int r = c + 1; r < n; r++)
      if (hypot(Ar[r * n + c], Ai[r * n + c]) > hypot(Ar[p * n + c], Ai[p * n + c])) p = r;
    if (p != c)
      for (int k = 0; k < n; k++) {
        double t = Ar[c * n + k];
        Ar[c * n + k] = Ar[p * n + k];
        Ar[p * n + k] = t;
        t = Ai[c * n + k];
        Ai[c * n + k] = Ai[p * n + k];
        Ai[p * n + k] = t;
      }
    double pr = Ar[c * n + c], pi = Ai[c * n + c];
    double nr = dr * pr - di * pi, ni = dr * pi + di * pr;
    dr = nr;
    di = ni;
    double den = pr * pr + pi * pi;
    if (den == 0) return 0;
    for (int r = c + 1; r < n; r++) {
      double fr = (Ar[r * n + c] * pr + Ai[r * n + c] * pi) / den, fi = (Ai[r * n + c] * pr - Ar[r * n + c] * pi) / den;
      for (int k = c; k < n; k++) {
        Ar[r * n + k] -= fr * Ar[c * n + k] - fi * Ai[c * n + k];
        Ai[r * n + k] -= fr * Ai[c * n + k] + fi * Ar[c * n + k];
      }
    }
  }
  return hypot(dr, di);
}

static void test_eigenvalues(void** state) {
  (void)state;
  double re[16], im[16];
  // companion matrix of (x - 1)(x - 2)(x - 3)(x + 0.5) = x^4 - 5.5 x^3 + 8 x^2 - 0.5 x - 3
  const double C[16] = {5.5, -8, 0.5, 3, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  assert_int_equal(spr_eigenvalues(4, C, re, im), SPR_OK);
  assert_true(has_eig(re, im, 4, 1, 0, 1e-12) && has_eig(re, im, 4, 2, 0, 1e-12) && has_eig(re, im, 4, 3, 0, 1e-12) &&
              has_eig(re, im, 4, -0.5, 0, 1e-12));
  // a scaled rotation and a real eigenvalue, mixed by a similarity transform
  const double B[9] = {0.6, -0.7, 0, 0.7, 0.6, 0, 0, 0, -0.2};
  const double S[9] = {1, 2, 0.5, 0, 1, -1, 0.3, 0, 1};
  double Si[9], T[9], Mx[9];
  // inverse of S by cofactors
  double det =
      S[0] * (S[4] * S[8] - S[5] * S[7]) - S[1] * (S[3] * S[8] - S[5] * S[6]) + S[2] * (S[3] * S[7] - S[4] * S[6]);
  Si[0] = (S[4] * S[8] - S[5] * S[7]) / det;
  Si[1] = (S[2] * S[7] - S[1] * S[8]) / det;
  Si[2] = (S[1] * S[5] - S[2] * S[4]) / det;
  Si[3] = (S[5] * S[6] - S[3] * S[8]) / det;
  Si[4] = (S[0] * S[8] - S[2] * S[6]) / det;
  Si[5] = (S[2] * S[3] - S[0] * S[5]) / det;
  Si[6] = (S[3] * S[7] - S[4] * S[6]) / det;
  Si[7] = (S[1] * S[6] - S[0] * S[7]) / det;
  Si[8] = (S[0] * S[4] - S[1] * S[3]) / det;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      T[3 * i + j] = 0;
      for (int k = 0; k < 3; k++) T[3 * i + j] += S[3 * i + k] * B[3 * k + j];
    }
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      Mx[3 * i + j] = 0;
      for (int k = 0; k < 3; k++) Mx[3 * i + j] += T[3 * i + k] * Si[3 * k + j];
    }
  assert_int_equal(spr_eigenvalues(3, Mx, re, im), SPR_OK);
  assert_true(has_eig(re, im, 3, 0.6, 0.7, 1e-12) && has_eig(re, im, 3, 0.6, -0.7, 1e-12) &&
              has_eig(re, im, 3, -0.2, 0, 1e-12));
  // pseudo-random 8 x 8: every eigenvalue is a root of det(A - z I); the sum is the trace
  uint64_t seed = 12345;
  double R[64], tr = 0;
  for (int i = 0; i < 64; i++) R[i] = fx_rand(&seed);
  for (int i = 0; i < 8; i++) tr += R[i * 8 + i];
  assert_int_equal(spr_eigenvalues(8, R, re, im), SPR_OK);
  double sr = 0, si = 0, worst = 0;
  for (int k = 0; k < 8; k++) {
    sr += re[k];
    si += im[k];
    worst = fmax(worst, char_residual(R, 8, re[k], im[k]));
  }
  print_message("random 8x8: trace %.15f vs eigenvalue sum %.15f%+.1ei, largest |det(A - z I)| %.2e\n", tr, sr, si,
                worst);
  assert_near(sr, tr, 1e-12);
  assert_near(si, 0, 1e-12);
  assert_true(worst < 1e-10);
  // 1 x 1 and a defective 2 x 2 (Jordan block)
  const double one = 0.42, jordan[4] = {0.5, 1, 0, 0.5};
  assert_int_equal(spr_eigenvalues(1, &one, re, im), SPR_OK);
  assert_near(re[0], 0.42, 0);
  assert_int_equal(spr_eigenvalues(2, jordan, re, im), SPR_OK);
  assert_near(re[0], 0.5, 1e-12);
  assert_near(re[1], 0.5, 1e-12);
  assert_int_equal(spr_eigenvalues(0, jordan, re, im), SPR_ERR_INVALID);
}

// P(x) = x* + A (x - x*) + 0.3 (x - x*)_0^2 (1, 1, 1): fixed point x*, Jacobian A there
typedef struct {
  double xs[3];
  double A[9];
  int calls;
} Quad;

static sprStatus quad_map(const double* x, double* px, void* user) {
  Quad* q = user;
  q->calls++;
  double e[3] = {x[0] - q->xs[0], x[1] - q->xs[1], x[2] - q->xs[2]};
  for (int i = 0; i < 3; i++)
    px[i] = q->xs[i] + q->A[3 * i] * e[0] + q->A[3 * i + 1] * e[1] + q->A[3 * i + 2] * e[2] + 0.3 * e[0] * e[0];
  return SPR_OK;
}

static void test_fixed_point(void** state) {
  (void)state;
  Quad q = {{0.3, -1.2, 2.0}, {0.5, 0.2, 0, -0.3, 0.4, 0.1, 0, 0.05, -0.6}, 0};
  const double x0[3] = {0.5, -1.0, 1.7};
  sprFixedPointResult r;
  char err[SPR_ERROR_SIZE] = "";
  assert_int_equal(spr_fixed_point(quad_map, &q, 3, x0, NULL, &r, err, sizeof err), SPR_OK);
  print_message("fixed point in %d iterations, %d map calls, residual %.2e, |eig| %.6f %.6f %.6f\n", r.iterations,
                r.evaluations, r.residual, r.eig_abs[0], r.eig_abs[1], r.eig_abs[2]);
  assert_true(r.converged && r.residual <= 1e-10);
  for (int i = 0; i < 3; i++) assert_near(r.x[i], q.xs[i], 1e-9);
  for (int i = 0; i < 9; i++) assert_near(r.jacobian[i], q.A[i], 1e-7);
  double re[3], im[3];
  spr_eigenvalues(3, q.A, re, im);
  double rho = 0;
  for (int i = 0; i < 3; i++) rho = fmax(rho, hypot(re[i], im[i]));
  assert_near(r.spectral_radius, rho, 1e-7);
  assert_true(r.stable);
  assert_true(r.eig_abs[0] >= r.eig_abs[1] && r.eig_abs[1] >= r.eig_abs[2]);
}

// ---------------------------------------------------------------- quasi-stiffness

static void test_quasi_stiffness(void** state) {
  (void)state;
  // a linear spring tau = -k (q - q0) has quasi-stiffness k wherever q moves; nowhere else
  double q[6] = {0.1, 0.1, 0.2, 0.35, 0.3, 0.3}, tau[6], kq[6];
  for (int i = 0; i < 6; i++) tau[i] = -7.0 * (q[i] - 0.05);
  int n = spr_quasi_stiffness(q, tau, 6, 1e-9, kq);
  assert_int_equal(n, 4);
  assert_true(isnan(kq[0]) && isnan(kq[5])); // one-sided at the ends, where q does not move
  for (int i = 1; i < 5; i++) assert_near(kq[i], 7.0, 1e-12);
  sprQuasiSummary s;
  spr_quasi_summary(kq, tau, 6, &s);
  assert_int_equal(s.defined, 4);
  assert_int_equal(s.positive, 4);
  assert_near(s.min, 7.0, 1e-12);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_event_falling_mass),
      cmocka_unit_test(test_event_earliest_of_two),
      cmocka_unit_test(test_event_simultaneous),
      cmocka_unit_test(test_impact_two_link),
      cmocka_unit_test(test_constraint_pinned_pendulum),
      cmocka_unit_test(test_constraint_floating_chain),
      cmocka_unit_test(test_constraint_rolling_disc),
      cmocka_unit_test(test_constraint_bad_input),
      cmocka_unit_test(test_eigenvalues),
      cmocka_unit_test(test_fixed_point),
      cmocka_unit_test(test_quasi_stiffness),
  };
  return cmocka_run_group_tests_name("events", tests, NULL, NULL);
}
