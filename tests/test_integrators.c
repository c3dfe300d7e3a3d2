/* labels: unit;validation -- sprung tests, test_integrators.c: the adaptive integrators
 * (dopri5: ARKODE Dormand-Prince 5(4), bdf: CVODE BDF; engine/integrate_sundials.c).
 *
 * Against closed forms: the harmonic oscillator's phase and energy (errors shrink with rtol), a
 * free fall's contact onset located by the rootfinder (t = sqrt(2 h / g)), and the slip-to-stick
 * transition of a block sliding up a ramp (t = (v0 - v_trans) / (g (sin a + mu_k cos a))).
 * Against an independent computation: the BioBiped b-SEA drop's trajectory from dopri5 and from
 * sprung's RK4 at a small fixed step. Bad input: tolerances, names, a solver that must give up.
 * dopri5's vector (engine/sundials_vector.c) against SUNDIALS' NVECTOR_SERIAL, bit for bit. */
#include <nvector/nvector_serial.h>

#include "fixtures.h"
#include "sundials_vector.h"
#include "sprung/events.h"
#include "sprung/robots/robots.h"

// ---------------------------------------------------------------- harmonic oscillator

static const double kK = 100.0, kA = 0.1; // N/m, m; mass 1 kg: w = 10 rad/s

static sprModel* oscillator(sprIntegrator in, double rtol, double atol) {
  sprSpec* s = spr_spec_new();
  sprBodyDef base = fx_body("base", 1, 0, 0, 0, 0.01), mass = fx_body("mass", 1, 0, 0, 0, 0.01);
  spr_spec_add_body(s, &base);
  spr_spec_add_body(s, &mass);
  sprJointDef j = spr_joint_def_default();
  j.name = "x";
  j.type = SPR_JOINT_PRISMATIC;
  j.parent = 0;
  j.child = 1;
  j.axis[0] = 1;
  j.axis[1] = 0;
  j.stiffness = kK;
  j.q0 = kA;
  spr_spec_add_joint(s, &j);
  sprOptions o = spr_spec_options(s);
  o.timestep = 0.01; // output period
  o.integrator = in;
  o.rtol = rtol;
  o.atol = atol;
  o.gravity[2] = 0;
  assert_int_equal(spr_spec_set_options(s, &o), SPR_OK);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  return m;
}

// largest position error over ten periods against A cos(w t), and the final energy error (J)
static void oscillator_errors(sprIntegrator in, double rtol, double* pos_err, double* energy_err) {
  sprModel* m = oscillator(in, rtol, rtol * 1e-2);
  sprData* d = fx_data(m);
  const double w = sqrt(kK / 1.0), T = 10 * 2 * M_PI / w;
  double e = 0;
  while (d->time < T - 1e-9) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    e = fmax(e, fabs(d->q[0] - kA * cos(w * d->time)));
  }
  sprEnergy en;
  spr_energy(m, d, &en);
  *pos_err = e;
  *energy_err = fabs(en.total - 0.5 * kK * kA * kA);
  spr_data_free(d);
  spr_model_free(m);
}

static void test_oscillator_scaling(void** state) {
  (void)state;
  const sprIntegrator ins[2] = {SPR_INTEGRATOR_DOPRI5, SPR_INTEGRATOR_BDF};
  for (int k = 0; k < 2; k++) {
    double e4, e6, e8, E4, E6, E8;
    oscillator_errors(ins[k], 1e-4, &e4, &E4);
    oscillator_errors(ins[k], 1e-6, &e6, &E6);
    oscillator_errors(ins[k], 1e-8, &e8, &E8);
    print_message("%s: position error %.3g %.3g %.3g m, energy error %.3g %.3g %.3g J at rtol 1e-4, 1e-6, 1e-8\n",
                  spr_integrator_name(ins[k]), e4, e6, e8, E4, E6, E8);
    // the global error of ten periods stays within a multiple of rtol times the amplitude and
    // the energy (100 for the 5th-order dopri5, 2000 for BDF, whose local error control lets more
    // through per period), and tightening rtol by 100 makes both at least 10 times smaller
    const double E = 0.5 * kK * kA * kA, c = ins[k] == SPR_INTEGRATOR_BDF ? 2000 : 100;
    assert_true(e4 < c * 1e-4 * kA && e6 < c * 1e-6 * kA && e8 < c * 1e-8 * kA);
    assert_true(E4 < c * 1e-4 * E && E6 < c * 1e-6 * E && E8 < c * 1e-8 * E);
    assert_true(e6 < e4 / 10 && e8 < e6 / 10);
  }
}

// ---------------------------------------------------------------- free fall onto the ground

static void test_contact_onset_time(void** state) {
  (void)state;
  const double h0 = 0.3, g = 9.81;
  const sprIntegrator ins[2] = {SPR_INTEGRATOR_DOPRI5, SPR_INTEGRATOR_BDF};
  for (int k = 0; k < 2; k++) {
    sprSpec* s = spr_spec_new();
    sprBodyDef b = fx_body("ball", 1, 0, 0, 0, 0.01);
    spr_spec_add_body(s, &b);
    sprRootDef r = spr_root_def_default();
    r.type = SPR_ROOT_SLIDER;
    r.q0[0] = h0;
    spr_spec_set_root(s, &r);
    sprContactDef c = spr_contact_def_default();
    c.body = 0;
    c.params.k = 1e5;
    c.params.c = 200; // Kelvin-Voigt: the force jumps to c dd at the onset
    spr_spec_add_contact(s, &c);
    sprOptions o = spr_spec_options(s);
    o.timestep = 0.05; // coarse output: the onset lies inside an interval
    o.integrator = ins[k];
    o.rtol = 1e-8;
    o.atol = 1e-10;
    spr_spec_set_options(s, &o);
    sprModel* m = fx_compile(s);
    spr_spec_free(s);
    sprData* d = fx_data(m);
    const double t_on = sqrt(2 * h0 / g); // closed form: the point reaches z = 0
    while (d->time < t_on) assert_int_equal(spr_step(m, d), SPR_OK);
    sprIntegratorStats st;
    assert_int_equal(spr_integrator_stats(d, &st), SPR_OK);
    print_message("%s: onset at %.12f s (closed form %.12f s), %ld evaluations\n", spr_integrator_name(ins[k]),
                  st.last_event_time, t_on, st.evaluations);
    assert_int_equal(st.events, 1);
    // the root is located on the solver's interpolant to round-off; what is left is the flight's
    // own position error, ~rtol h0, divided by the speed at the onset (with a margin of 10)
    assert_near(st.last_event_time, t_on, 10 * o.rtol * h0 / (g * t_on));
    spr_data_free(d);
    spr_model_free(m);
  }
}

// ---------------------------------------------------------------- block sliding up a ramp

static void test_slip_to_stick_time(void** state) {
  (void)state;
  const double angle = 20 * M_PI / 180, v0 = 1.0, mass = 2.0, g = 9.81;
  sprSpec* s = spr_spec_new();
  sprBodyDef b = fx_body("block", mass, 0, 0, 0, 0.01);
  spr_spec_add_body(s, &b);
  sprContactDef c = spr_contact_def_default();
  c.body = 0;
  c.params.k = 1e5;
  c.params.c = 500;
  c.params.friction = SPR_FRICTION_STICK_SLIP;
  c.params.mu_k = 0.6;
  c.params.mu_s = 0.8; // > tan(20 deg): the block stays once it sticks
  c.params.v_trans = 0.01;
  spr_spec_add_contact(s, &c);
  sprGroundDef gr = spr_ground_def_slope(angle);
  spr_spec_set_ground(s, &gr);
  // start at the static sinkage, moving up the slope: the normal force is m g cos a throughout
  const double n[3] = {-sin(angle), 0, cos(angle)}, t[3] = {cos(angle), 0, sin(angle)};
  const double depth = mass * g * cos(angle) / c.params.k;
  sprRootDef r = spr_root_def_default();
  r.type = SPR_ROOT_PLANAR_XZ;
  r.q0[0] = -depth * n[0];
  r.q0[1] = -depth * n[2];
  r.qd0[0] = v0 * t[0];
  r.qd0[1] = v0 * t[2];
  spr_spec_set_root(s, &r);
  sprOptions o = spr_spec_options(s);
  o.timestep = 0.02;
  o.integrator = SPR_INTEGRATOR_DOPRI5;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  spr_spec_set_options(s, &o);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  assert_int_equal(d->con_mode[0], SPR_CONTACT_SLIP);
  // closed form: kinetic friction and gravity decelerate it until the slip speed reaches v_trans
  const double a = g * (sin(angle) + c.params.mu_k * cos(angle));
  const double t_stick = (v0 - c.params.v_trans) / a;
  while (d->time < t_stick + 0.6) assert_int_equal(spr_step(m, d), SPR_OK);
  sprIntegratorStats st;
  spr_integrator_stats(d, &st);
  print_message("slip-to-stick at %.12f s (closed form %.12f s), %ld events\n", st.last_event_time, t_stick, st.events);
  assert_int_equal(d->con_mode[0], SPR_CONTACT_STICK);
  assert_int_equal(st.events, 1);
  assert_near(st.last_event_time, t_stick, 1e-8);
  // where it rests: s = (v0^2 - v_trans^2) / (2 a) up the slope, less the stiction spring's
  // static stretch under the slope's pull, m g sin a / k_t; the spring's ring-down (amplitude
  // ~1 mm, decay rate d_t / 2m = 10 /s) has decayed to a few micrometres after 0.6 s
  double along = d->q[0] * t[0] + d->q[1] * t[2];
  assert_near(along, (v0 * v0 - c.params.v_trans * c.params.v_trans) / (2 * a) - mass * g * sin(angle) / c.params.k_t,
              3e-5);
  spr_data_free(d);
  spr_model_free(m);
}

// ---------------------------------------------------------------- a robot against RK4

// final state of a 0.25 s b-SEA BioBiped drop (touchdown, stance with stick-slip feet)
static void biobiped_state(sprIntegrator in, double dt, double rtol, double* q, double* qd, double* E, int* n,
                           long* evals) {
  sprSpec* s = spr_spec_new();
  sprBioBipedParams p = spr_biobiped_default(SPR_BIOBIPED_BSEA);
  p.height = 0.05;
  // the model the bounds below were measured on (flat landing, heel and toe points, its own
  // calibration): the test is of the integrators, not of the robot's default reading
  p.posture = SPR_BIOBIPED_POSTURE_FLAT;
  p.sole_points = 1;
  p.foot_toe = 0.14;
  p.mass_scale = 0.5729;
  p.contact_share = 0.6532;
  char err[SPR_ERROR_SIZE];
  assert_int_equal(spr_biobiped_build(s, &p, NULL, err, sizeof err), SPR_OK);
  sprOptions o = spr_spec_options(s);
  o.timestep = dt;
  o.integrator = in;
  o.rtol = rtol;
  o.atol = rtol * 1e-2;
  spr_spec_set_options(s, &o);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  assert_int_equal(spr_integrate_to(m, d, 0.25), SPR_OK);
  memcpy(q, d->q, (size_t)m->nq * sizeof(double));
  memcpy(qd, d->qd, (size_t)m->nv * sizeof(double));
  sprEnergy e;
  spr_energy(m, d, &e);
  E[0] = e.total;
  E[1] = e.dissipated;
  *n = m->nv;
  sprIntegratorStats st;
  spr_integrator_stats(d, &st);
  *evals = st.evaluations;
  spr_data_free(d);
  spr_model_free(m);
}

static void test_biobiped_vs_rk4(void** state) {
  (void)state;
  double q0[32], qd0[32], E0[2], q1[32], qd1[32], E1[2];
  int nv;
  long ev0, ev1;
  biobiped_state(SPR_INTEGRATOR_RK4, 1e-5, 1e-6, q0, qd0, E0, &nv, &ev0);
  biobiped_state(SPR_INTEGRATOR_DOPRI5, 1e-3, 1e-8, q1, qd1, E1, &nv, &ev1);
  double dq = 0, dqd = 0;
  for (int k = 0; k < nv; k++) {
    dq = fmax(dq, fabs(q1[k] - q0[k]));
    dqd = fmax(dqd, fabs(qd1[k] - qd0[k]));
  }
  print_message(
      "b-SEA drop at 0.25 s: max |dq| %.3g, max |dqd| %.3g, dE %.3g J, ddissipated %.3g J; dopri5 %ld evaluations\n",
      dq, dqd, fabs(E1[0] - E0[0]), fabs(E1[1] - E0[1]), ev1);
  // RK4 switches the feet's stick-slip modes at its step ends, an O(dt) error: at 1e-5 s it is
  // 5e-5 m/s in the velocities (measured: 2e-6 s halves the gap to dopri5's state, by 1/5), far
  // above dopri5's own error at rtol 1e-8; the bounds hold the fixed-step method's share
  assert_true(dq < 1e-5);
  assert_true(dqd < 2e-4);
  assert_near(E1[0], E0[0], 1e-5);
  assert_near(E1[1], E0[1], 1e-5);
}

// ---------------------------------------------------------------- contact onset on the near side

typedef struct {
  int unmoded; // outputs with a stick-slip contact in penetration but without a mode
} OnsetCheck;

static int onset_hook(const sprModel* m, sprData* d, void* user) {
  OnsetCheck* c = user;
  for (int k = 0; k < m->ncontact; k++)
    if (d->con_depth[k] > 0 && d->con_mode[k] == SPR_CONTACT_NONE) c->unmoded++;
  return 0;
}

// The rootfinder may locate a penetration's zero on the near side (depth exactly 0): the onset
// then finds the contact apart and leaves it without a mode, and with the modes frozen it slid on
// the sign law of friction, which dopri5 resolved with ~1e6 evaluations in one stance (the b-SEA
// drop at rtol 1e-5, 0.5 ms; from 1 m it gave up: too many steps). The no-mode switching
// function (contact_switch.c) stops the solver again just past the zero.
static void test_onset_on_near_side(void** state) {
  (void)state;
  sprBioBipedParams p = spr_biobiped_default(SPR_BIOBIPED_BSEA);
  p.height = 0.15;
  sprDropOptions o = spr_drop_options_default();
  o.integrator = SPR_INTEGRATOR_DOPRI5;
  o.dt = 5e-4;
  o.rtol = 1e-5;
  o.atol = 1e-9;
  o.t_max = 0.26; // through the first stance
  OnsetCheck c = {0};
  o.hook = onset_hook;
  o.user = &c;
  sprDropResult r;
  char err[SPR_ERROR_SIZE];
  assert_int_equal(spr_biobiped_drop(&p, &o, &r, err, sizeof err), SPR_OK);
  assert_int_equal(c.unmoded, 0);
  // the default integration from 1 m (dopri5 gave up there at 0.25 ms): it runs, and the first
  // touchdown follows the free fall, t = sqrt(2 h / g) (closed form; the analyzer's force
  // threshold is reached within a millisecond of the contact)
  p.height = 1.0;
  assert_int_equal(spr_biobiped_drop(&p, NULL, &r, err, sizeof err), SPR_OK);
  assert_true(r.nbounce >= 1);
  assert_near(r.t_first_touchdown, sqrt(2 * 1.0 / 9.81), 2e-3);
}

// ---------------------------------------------------------------- bad input

static void test_bad_options(void** state) {
  (void)state;
  sprSpec* s = spr_spec_new();
  sprOptions o = spr_options_default();
  const double bad[4] = {0, -1e-6, NAN, INFINITY};
  for (int i = 0; i < 4; i++) {
    sprOptions b = o;
    b.rtol = bad[i];
    assert_int_equal(spr_spec_set_options(s, &b), SPR_ERR_INVALID);
    assert_contains(spr_spec_error(s), "tolerances must be positive");
    b = o;
    b.atol = bad[i];
    assert_int_equal(spr_spec_set_options(s, &b), SPR_ERR_INVALID);
  }
  o.integrator = (sprIntegrator)7;
  assert_int_equal(spr_spec_set_options(s, &o), SPR_ERR_INVALID);
  assert_contains(spr_spec_error(s), "unknown integrator 7 (euler, rk4, dopri5, bdf)");
  spr_spec_free(s);
  sprIntegrator in;
  assert_int_equal(spr_integrator_from_name("dopri5", &in), SPR_OK);
  assert_int_equal(in, SPR_INTEGRATOR_DOPRI5);
  assert_int_equal(spr_integrator_from_name("bdf", &in), SPR_OK);
  assert_int_equal(in, SPR_INTEGRATOR_BDF);
  assert_int_equal(spr_integrator_from_name("cvode", &in), SPR_ERR_INVALID);
  assert_string_equal(spr_integrator_name(SPR_INTEGRATOR_RK4), "rk4");
  // the URDF options: the names and tolerances, and a bad tolerance named with its line
  static const char* const urdf =
      "<robot name=\"r\" xmlns:sprung=\"https://sprung.dev/urdf\"><link name=\"a\"><inertial><mass value=\"1\"/>"
      "<inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>"
      "<sprung:options integrator=\"bdf\" rtol=\"1e-5\" atol=\"%s\"/></robot>";
  char xml[1024], err[512];
  snprintf(xml, sizeof xml, urdf, "1e-7");
  sprSpec* u = spr_urdf_parse(xml, strlen(xml), "opts.urdf", err, sizeof err);
  assert_non_null(u);
  sprOptions uo = spr_spec_options(u);
  assert_int_equal(uo.integrator, SPR_INTEGRATOR_BDF);
  assert_near(uo.rtol, 1e-5, 0);
  assert_near(uo.atol, 1e-7, 0);
  spr_spec_free(u);
  snprintf(xml, sizeof xml, urdf, "-1");
  assert_null(spr_urdf_parse(xml, strlen(xml), "opts.urdf", err, sizeof err));
  assert_contains(err, "opts.urdf");
  assert_contains(err, "tolerances must be positive");
}

// a stiff spring that dopri5 must resolve with steps far below its period: too many steps
static void test_solver_gives_up(void** state) {
  (void)state;
  sprSpec* s = spr_spec_new();
  sprBodyDef base = fx_body("base", 1, 0, 0, 0, 0.01), mass = fx_body("mass", 1e-3, 0, 0, 0, 1e-6);
  spr_spec_add_body(s, &base);
  spr_spec_add_body(s, &mass);
  sprJointDef j = spr_joint_def_default();
  j.name = "stiff_slider";
  j.type = SPR_JOINT_PRISMATIC;
  j.parent = 0;
  j.child = 1;
  j.stiffness = 1e12; // w = 3e7 rad/s
  j.damping = 1e3;
  j.q0 = 1e-3;
  spr_spec_add_joint(s, &j);
  sprOptions o = spr_spec_options(s);
  o.timestep = 1.0;
  o.integrator = SPR_INTEGRATOR_DOPRI5;
  spr_spec_set_options(s, &o);
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  sprData* d = fx_data(m);
  sprStatus st = spr_step(m, d);
  print_message("%s\n", d->error);
  assert_int_equal(st, SPR_ERR_DIVERGED);
  assert_contains(d->error, "integrator dopri5 failed at t = ");
  assert_contains(d->error, "too many internal steps");
  assert_contains(d->error, "stiff_slider");
  assert_contains(d->error, "bdf");
  assert_near(d->time, 0.0, 0); // the state is left at the last good one
  spr_data_free(d);
  spr_model_free(m);
}

// ---------------------------------------------------------------- prescribed motion

typedef struct {
  double amp, w;
} Sine;

static void sine_motion(double t, void* user, double* q, double* qd, double* qdd) {
  const Sine* s = user;
  *q = s->amp * sin(s->w * t);
  *qd = s->amp * s->w * cos(s->w * t);
  *qdd = -s->amp * s->w * s->w * sin(s->w * t);
}

static sprModel* prescribed_pendulum(sprIntegrator in, double dt, Sine* sine) {
  char err[SPR_ERROR_SIZE];
  sprSpec* s = spr_urdf_load(SPRUNG_SOURCE_DIR "/examples/urdf/double_pendulum.urdf", err, sizeof err);
  assert_non_null(s);
  sprOptions o = spr_spec_options(s);
  o.timestep = dt;
  o.integrator = in;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  assert_int_equal(spr_spec_set_options(s, &o), SPR_OK);
  assert_int_equal(spr_spec_set_prescribed(s, spr_spec_find_joint(s, "shoulder"), sine_motion, sine), SPR_OK);
  // a limit the elbow never reaches: its distances are root functions, so the rootfinder
  // evaluates the model at every output (the evaluation an output may reuse)
  sprJointDef* elbow = spr_spec_joint(s, spr_spec_find_joint(s, "elbow"));
  elbow->limited = 1;
  elbow->lower = -3;
  elbow->upper = 3;
  sprModel* m = fx_compile(s);
  spr_spec_free(s);
  return m;
}

// The double pendulum's shoulder follows a sine, the elbow swings freely. dopri5 continues
// across its outputs (one start, no restart: a restart at every output would cost the error
// control its step history and an evaluation or two per output), the data shows the shoulder exactly on the sine at every output,
// and the free elbow agrees with sprung's RK4 at 1e-5 s (an independent integration; its own
// error, from RK4 at 2e-6 s, is below 1e-10 rad) to 1e-7 rad at rtol 1e-10.
static void test_prescribed_no_restart(void** state) {
  (void)state;
  Sine sine = {0.4, 5.0};
  sprModel* m = prescribed_pendulum(SPR_INTEGRATOR_DOPRI5, 1e-3, &sine);
  sprModel* r = prescribed_pendulum(SPR_INTEGRATOR_RK4, 1e-5, &sine);
  sprData* d = fx_data(m);
  sprData* e = fx_data(r);
  double worst = 0;
  for (int i = 0; i < 500; i++) {
    assert_int_equal(spr_step(m, d), SPR_OK);
    assert_int_equal(spr_integrate_to(r, e, d->time), SPR_OK);
    double q, qd, qdd;
    sine_motion(d->time, &sine, &q, &qd, &qdd);
    assert_true(d->q[0] == q && d->qd[0] == qd);
    double com[3];
    spr_com(m, d, com, NULL); // a query between outputs, as an analyzer makes: changes nothing
    worst = fmax(worst, fabs(d->q[1] - e->q[1]));
  }
  sprIntegratorStats st;
  assert_int_equal(spr_integrator_stats(d, &st), SPR_OK);
  print_message("prescribed shoulder, 0.5 s: %ld evaluations, %ld restart(s), elbow within %.3g rad of RK4\n",
                st.evaluations, st.restarts, worst);
  assert_int_equal(st.restarts, 1);
  assert_true(st.evaluations <
              3000); // 500 outputs: a restart at each would cost at least 2 evaluations more per output
  assert_true(worst < 1e-7);
  spr_data_free(d);
  spr_data_free(e);
  spr_model_free(m);
  spr_model_free(r);
}

// The b-SEA robot dropped from 15 cm with its default model, 0.5 s through touchdown and stance:
// dopri5 at rtol 1e-8 and 1e-10 (1 ms outputs) end within 1e-6 of each other, as a converging
// integration must. Before the rootfinder's boundary case took its transition
// (spr__contact_cross), the toes' breakaway at 0.2464 s was located exactly on its switching
// function's zero, the law's strict |f_t| > mu_s F_n kept them stuck and the restarted solver
// never saw the crossing: at rtol 1e-8 the feet stayed stuck for 10 ms with no normal force and
// the run ended 2e-2 away.
static void test_breakaway_on_the_zero(void** state) {
  (void)state;
  double q[2][32];
  int nq = 0;
  for (int k = 0; k < 2; k++) {
    sprSpec* s = spr_spec_new();
    sprBioBipedParams p = spr_biobiped_default(SPR_BIOBIPED_BSEA);
    p.height = 0.15;
    char err[SPR_ERROR_SIZE];
    assert_int_equal(spr_biobiped_build(s, &p, NULL, err, sizeof err), SPR_OK);
    sprOptions o = spr_spec_options(s);
    o.integrator = SPR_INTEGRATOR_DOPRI5;
    o.timestep = 1e-3;
    o.rtol = k ? 1e-10 : 1e-8;
    o.atol = o.rtol * 1e-2;
    assert_int_equal(spr_spec_set_options(s, &o), SPR_OK);
    sprModel* m = fx_compile(s);
    spr_spec_free(s);
    sprData* d = fx_data(m);
    for (int i = 0; i < 500; i++) assert_int_equal(spr_step(m, d), SPR_OK);
    nq = m->nq;
    memcpy(q[k], d->q, (size_t)nq * sizeof(double));
    spr_data_free(d);
    spr_model_free(m);
  }
  double e = 0;
  for (int i = 0; i < nq; i++) e = fmax(e, fabs(q[0][i] - q[1][i]));
  print_message("b-SEA drop, 0.5 s: rtol 1e-8 and 1e-10 end %.3g apart\n", e);
  assert_true(e < 1e-6);
}

// ---------------------------------------------------------------- the vector

static int same_bits(const double* a, const double* b, int n) { return memcmp(a, b, (size_t)n * sizeof *a) == 0; }

// every operation dopri5 can reach gives NVECTOR_SERIAL's bits: the linear sum over the
// coefficient pairs NVECTOR_SERIAL treats apart (+-1, a == b, a == -b, 0) and with z aliasing
// x or y, the linear combination against SUNDIALS' fallback (fused operations off, the default),
// the norms and reductions; a signed zero is kept (1 x - 1 y with x == y, -1 x + 1 y)
static void test_vector_matches_serial(void** state) {
  (void)state;
  SUNContext ctx;
  assert_int_equal(SUNContext_Create(NULL, &ctx), 0);
  enum { N = 37 };
  N_Vector s[4], v[4];
  for (int k = 0; k < 4; k++) {
    s[k] = N_VNew_Serial(N, ctx);
    v[k] = spr__nvector_new(N, ctx);
    assert_non_null(s[k]);
    assert_non_null(v[k]);
  }
  unsigned r = 12345;
  for (int k = 0; k < 3; k++)
    for (int i = 0; i < N; i++) {
      r = r * 1103515245u + 12345u;
      double x = ((double)(r >> 8) / 16777216.0 - 0.5) * pow(10.0, (int)(r % 7) - 3);
      if (k == 1 && i % 5 == 0) x = N_VGetArrayPointer(s[0])[i]; // x == y: signed zeros
      N_VGetArrayPointer(s[k])[i] = N_VGetArrayPointer(v[k])[i] = x;
    }
  N_VGetArrayPointer(s[2])[3] = N_VGetArrayPointer(v[2])[3] = 0.0; // a zero weight, a zero divisor
#define SAME(k) assert_true(same_bits(N_VGetArrayPointer(s[k]), N_VGetArrayPointer(v[k]), N))
#define RESET(k, from) \
  do { \
    N_VScale(1.0, s[from], s[k]); \
    N_VScale(1.0, v[from], v[k]); \
  } while (0)
  const double c[] = {1, -1, 0, -0.0, 2.5, -2.5, 0.3, 1.0 / 3};
  const int nc = (int)(sizeof c / sizeof c[0]);
  for (int i = 0; i < nc; i++)
    for (int j = 0; j < nc; j++) {
      N_VLinearSum(c[i], s[0], c[j], s[1], s[3]);
      N_VLinearSum(c[i], v[0], c[j], v[1], v[3]);
      SAME(3);
      RESET(3, 1); // z == y
      N_VLinearSum(c[i], s[0], c[j], s[3], s[3]);
      N_VLinearSum(c[i], v[0], c[j], v[3], v[3]);
      SAME(3);
      RESET(3, 0); // z == x
      N_VLinearSum(c[i], s[3], c[j], s[1], s[3]);
      N_VLinearSum(c[i], v[3], c[j], v[1], v[3]);
      SAME(3);
    }
  double cc[3] = {0.7, -1.0 / 3, 2.5};
  N_Vector sx[3] = {s[0], s[1], s[2]}, vx[3] = {v[0], v[1], v[2]};
  for (int nv = 1; nv <= 3; nv++) {
    N_VLinearCombination(nv, cc, sx, s[3]);
    N_VLinearCombination(nv, cc, vx, v[3]);
    SAME(3);
  }
  for (int i = 0; i < nc; i++) {
    N_VScale(c[i], s[0], s[3]);
    N_VScale(c[i], v[0], v[3]);
    SAME(3);
    N_VAddConst(s[0], c[i], s[3]);
    N_VAddConst(v[0], c[i], v[3]);
    SAME(3);
    N_VConst(c[i], s[3]);
    N_VConst(c[i], v[3]);
    SAME(3);
  }
  N_VProd(s[0], s[1], s[3]);
  N_VProd(v[0], v[1], v[3]);
  SAME(3);
  N_VDiv(s[0], s[2], s[3]);
  N_VDiv(v[0], v[2], v[3]);
  SAME(3);
  N_VAbs(s[0], s[3]);
  N_VAbs(v[0], v[3]);
  SAME(3);
  N_VInv(s[0], s[3]);
  N_VInv(v[0], v[3]);
  SAME(3);
  N_VCompare(0.01, s[0], s[3]);
  N_VCompare(0.01, v[0], v[3]);
  SAME(3);
  assert_int_equal(N_VInvTest(s[2], s[3]), N_VInvTest(v[2], v[3]));
  SAME(3);
  const double rs[] = {N_VWrmsNorm(s[0], s[1]), N_VWrmsNormMask(s[0], s[1], s[2]),
                       N_VMaxNorm(s[0]),        N_VMin(s[0]),
                       N_VWL2Norm(s[0], s[1]),  N_VL1Norm(s[0]),
                       N_VDotProd(s[0], s[1]),  N_VMinQuotient(s[0], s[2])};
  const double rv[] = {N_VWrmsNorm(v[0], v[1]), N_VWrmsNormMask(v[0], v[1], v[2]),
                       N_VMaxNorm(v[0]),        N_VMin(v[0]),
                       N_VWL2Norm(v[0], v[1]),  N_VL1Norm(v[0]),
                       N_VDotProd(v[0], v[1]),  N_VMinQuotient(v[0], v[2])};
  assert_true(same_bits(rs, rv, (int)(sizeof rs / sizeof rs[0])));
  N_Vector w = N_VClone(v[0]);
  assert_non_null(w);
  assert_int_equal(N_VGetLength(w), N);
  assert_int_equal(N_VGetVectorID(w), SUNDIALS_NVEC_CUSTOM);
  N_VDestroy(w);
#undef SAME
#undef RESET
  for (int k = 0; k < 4; k++) {
    N_VDestroy(s[k]);
    N_VDestroy(v[k]);
  }
  SUNContext_Free(&ctx);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_oscillator_scaling),    cmocka_unit_test(test_contact_onset_time),
      cmocka_unit_test(test_slip_to_stick_time),    cmocka_unit_test(test_biobiped_vs_rk4),
      cmocka_unit_test(test_bad_options),           cmocka_unit_test(test_solver_gives_up),
      cmocka_unit_test(test_onset_on_near_side),    cmocka_unit_test(test_prescribed_no_restart),
      cmocka_unit_test(test_breakaway_on_the_zero), cmocka_unit_test(test_vector_matches_serial),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
