/* sprung — robots/pendulum.c: seed 002's inverted pendulum with an impedance-controlled motor at
 * the base (sec. II), built with the public API and the "impedance" plugin.
 *
 * A fixed base, a revolute joint about +y (theta from the vertical, > 0 towards +x) and a point
 * mass at the end of a massless rod: I theta_dd = m g L sin(theta) + tau, with the motor torque
 * tau = -Kp (theta - theta_d(t)) - Kd (theta_dot - theta_d_dot(t)). Seed 002 writes eq. 1 with
 * the opposite sign convention for the torque; its quasi-stiffness is the slope of the reaction
 * torque against the angle, here -d tau / d theta (quasi.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sprung/analysis/quasi.h"
#include "sprung/sprung.h"
#include "sprung/robots/walkers.h"

sprPendulumParams spr_pendulum_default(void) {
  sprPendulumParams p;
  memset(&p, 0, sizeof p);
  p.mass = 80;
  p.length = 1;
  p.g = 9.81;
  p.kp = 10;
  p.kd = 0;
  p.theta0 = 0.09;
  p.omega0 = 0;
  p.duration = 0.5;
  p.dt = 1e-4;
  p.theta_const = 0.17;
  p.amp = 0.35;
  p.freq = 0.5;
  p.backend = SPR_BACKEND_BULLET;
  return p;
}

// The passive trajectory theta_dd = (g / L) sin(theta), integrated once with RK4 at a fine step
// and read with cubic Hermite interpolation (value and rate): its error is far below round-off
// of the simulated trajectory, so case 2's torque is the integration error of the run.
typedef struct {
  int n;
  double h, w2;
  double* th;
  double* om;
} Passive;

static void passive_rhs(double w2, double th, double om, double* dth, double* dom) {
  *dth = om;
  *dom = w2 * sin(th);
}

static int passive_build(Passive* P, const sprPendulumParams* p) {
  P->h = p->dt / 20;
  P->w2 = p->g / p->length;
  P->n = (int)ceil((p->duration + 10 * p->dt) / P->h) + 2;
  P->th = malloc((size_t)P->n * sizeof(double));
  P->om = malloc((size_t)P->n * sizeof(double));
  if (!P->th || !P->om) return -1;
  P->th[0] = p->theta0;
  P->om[0] = p->omega0;
  for (int i = 1; i < P->n; i++) {
    double t0 = P->th[i - 1], o0 = P->om[i - 1], h = P->h, k1t, k1o, k2t, k2o, k3t, k3o, k4t, k4o;
    passive_rhs(P->w2, t0, o0, &k1t, &k1o);
    passive_rhs(P->w2, t0 + 0.5 * h * k1t, o0 + 0.5 * h * k1o, &k2t, &k2o);
    passive_rhs(P->w2, t0 + 0.5 * h * k2t, o0 + 0.5 * h * k2o, &k3t, &k3o);
    passive_rhs(P->w2, t0 + h * k3t, o0 + h * k3o, &k4t, &k4o);
    P->th[i] = t0 + h * (k1t + 2 * k2t + 2 * k3t + k4t) / 6;
    P->om[i] = o0 + h * (k1o + 2 * k2o + 2 * k3o + k4o) / 6;
  }
  return 0;
}

static void passive_ref(double t, void* user, double* value, double* rate) {
  const Passive* P = user;
  double s = t / P->h;
  int i = (int)floor(s);
  if (i < 0) i = 0;
  if (i > P->n - 2) i = P->n - 2;
  double u = s - i, h = P->h;
  double y0 = P->th[i], y1 = P->th[i + 1], m0 = P->om[i] * h, m1 = P->om[i + 1] * h;
  double u2 = u * u, u3 = u2 * u;
  *value = (2 * u3 - 3 * u2 + 1) * y0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * y1 + (u3 - u2) * m1;
  *rate = ((6 * u2 - 6 * u) * y0 + (3 * u2 - 4 * u + 1) * m0 + (-6 * u2 + 6 * u) * y1 + (3 * u2 - 2 * u) * m1) / h;
}

void spr_pendulum_free(sprPendulumRun* r) {
  if (!r) return;
  free(r->t);
  free(r->theta);
  free(r->theta_d);
  free(r->tau);
  free(r->kq);
  memset(r, 0, sizeof *r);
}

sprStatus spr_pendulum_run(const sprPendulumParams* p, sprPendulumCase c, sprPendulumRun* out, char* err,
                           size_t errsz) {
  if (!p || !out) return SPR_ERR_INVALID;
  memset(out, 0, sizeof *out);
  if (!(p->mass > 0 && p->length > 0 && p->dt > 0 && p->duration > 0 && p->kp >= 0 && p->kd >= 0) ||
      (c != SPR_PENDULUM_CONSTANT && c != SPR_PENDULUM_PASSIVE && c != SPR_PENDULUM_SINE)) {
    snprintf(err, errsz, "pendulum: mass, length, dt, duration must be positive, gains >= 0, case 1-3");
    return SPR_ERR_INVALID;
  }
  Passive P;
  memset(&P, 0, sizeof P);
  if (c == SPR_PENDULUM_PASSIVE && passive_build(&P, p)) {
    free(P.th);
    free(P.om);
    snprintf(err, errsz, "out of memory");
    return SPR_ERR_NOMEM;
  }
  sprSpec* s = spr_spec_new();
  sprBodyDef base = spr_body_def_default(), bob = spr_body_def_default();
  base.name = "base";
  base.mass = 1;
  base.inertia[0] = base.inertia[1] = base.inertia[2] = 0.01;
  bob.name = "pendulum";
  bob.mass = p->mass;
  bob.com[2] = p->length;
  bob.inertia[0] = bob.inertia[1] = bob.inertia[2] = 1e-9 * p->mass * p->length * p->length; // a point mass
  int b0 = spr_spec_add_body(s, &base), b1 = spr_spec_add_body(s, &bob);
  sprJointDef j = spr_joint_def_default();
  j.name = "base_joint";
  j.parent = b0;
  j.child = b1;
  j.q0 = p->theta0;
  j.qd0 = p->omega0;
  int jj = spr_spec_add_joint(s, &j);
  sprOptions o = spr_spec_options(s);
  o.timestep = p->dt;
  o.integrator = SPR_INTEGRATOR_RK4;
  o.gravity[2] = -p->g;
  o.backend = p->backend;
  int bad = spr_spec_set_options(s, &o) != SPR_OK; // names a bad backend
  int a = bad ? -1 : spr_spec_add_actuator(s, "impedance", "motor", &jj, 1);
  bad = bad || a < 0 || spr_spec_set_actuator_param(s, a, "kp", p->kp) != SPR_OK ||
        spr_spec_set_actuator_param(s, a, "kd", p->kd) != SPR_OK ||
        spr_spec_set_actuator_param(s, a, "mass", p->mass) != SPR_OK;
  if (!bad && c == SPR_PENDULUM_CONSTANT) bad = spr_spec_set_actuator_param(s, a, "theta_d", p->theta_const) != SPR_OK;
  if (!bad && c == SPR_PENDULUM_SINE)
    bad = spr_spec_set_actuator_param(s, a, "amp", p->amp) != SPR_OK ||
          spr_spec_set_actuator_param(s, a, "freq", p->freq) != SPR_OK;
  if (!bad && c == SPR_PENDULUM_PASSIVE) bad = spr_spec_set_actuator_reference(s, a, passive_ref, &P) != SPR_OK;
  if (bad) {
    snprintf(err, errsz, "pendulum: %s", spr_spec_error(s));
    spr_spec_free(s);
    free(P.th);
    free(P.om);
    return SPR_ERR_INVALID;
  }
  sprModel* m = spr_compile(s, err, errsz);
  spr_spec_free(s);
  sprData* d = m ? spr_data_new(m, err, errsz) : NULL;
  sprStatus st = d ? SPR_OK : SPR_ERR_INVALID;
  const int nmax = (int)floor(p->duration / p->dt + 0.5) + 1;
  out->t = malloc((size_t)nmax * sizeof(double));
  out->theta = malloc((size_t)nmax * sizeof(double));
  out->theta_d = malloc((size_t)nmax * sizeof(double));
  out->tau = malloc((size_t)nmax * sizeof(double));
  out->kq = malloc((size_t)nmax * sizeof(double));
  if (st == SPR_OK && (!out->t || !out->theta || !out->theta_d || !out->tau || !out->kq)) st = SPR_ERR_NOMEM;
  if (st == SPR_OK) {
    double K;
    spr_actuator_stiffness(m, d, 0, &K);
    out->stiffness = K / p->mass;
    for (int i = 0; i < nmax; i++) {
      if (i > 0 && (st = spr_step(m, d)) != SPR_OK) {
        snprintf(err, errsz, "%s", d->error);
        break;
      }
      out->t[i] = d->time;
      out->theta[i] = d->q[0];
      out->theta_d[i] = d->act[0].extra[0];
      out->tau[i] = d->act[0].tau[0];
      out->n = i + 1;
    }
  }
  if (out->n > 0) {
    spr_quasi_stiffness(out->theta, out->tau, out->n, 1e-8, out->kq);
    sprQuasiSummary q;
    for (int i = 0; i < out->n; i++) out->kq[i] /= p->mass;
    spr_quasi_summary(out->kq, out->tau, out->n, &q);
    out->kq_min = q.min;
    out->kq_max = q.max;
    out->tau_max_abs = q.max_abs_tau;
  }
  spr_data_free(d);
  spr_model_free(m);
  free(P.th);
  free(P.om);
  if (st != SPR_OK) spr_pendulum_free(out);
  return st;
}

// ---------------------------------------------------------------- eq. 1, either reading

typedef struct {
  const sprPendulumParams* p;
  sprPendulumCase c;
  double sign; // +1 restoring (sprung's), -1 as printed
} Eq1;

// the equilibrium and its rate at t (case 2 integrates its own, state y[2..3])
static void eq1_target(const Eq1* e, double t, const double* y, double* qd, double* wd) {
  const sprPendulumParams* p = e->p;
  if (e->c == SPR_PENDULUM_CONSTANT) {
    *qd = p->theta_const;
    *wd = 0;
  } else if (e->c == SPR_PENDULUM_SINE) {
    const double w = 2 * M_PI * p->freq;
    *qd = p->amp * sin(w * t);
    *wd = p->amp * w * cos(w * t);
  } else {
    *qd = y[2];
    *wd = y[3];
  }
}

// the controller's torque on the pendulum: -sign (k_a e + k_d e_dot)
static double eq1_tau(const Eq1* e, double t, const double* y) {
  double qd, wd;
  eq1_target(e, t, y, &qd, &wd);
  return -e->sign * e->p->mass * (e->p->kp * (y[0] - qd) + e->p->kd * (y[1] - wd));
}

static void eq1_rhs(const Eq1* e, double t, const double* y, double* dy) {
  const sprPendulumParams* p = e->p;
  const double I = p->mass * p->length * p->length, WL = p->mass * p->g * p->length;
  dy[0] = y[1];
  dy[1] = (eq1_tau(e, t, y) + e->sign * WL * sin(y[0])) / I;
  dy[2] = y[3]; // case 2: the passive trajectory under the same gravity
  dy[3] = e->sign * WL * sin(y[2]) / I;
}

sprStatus spr_pendulum_eq1(const sprPendulumParams* p, sprPendulumCase c, sprEq1Reading reading, sprPendulumRun* out,
                           char* err, size_t errsz) {
  if (!p || !out) return SPR_ERR_INVALID;
  memset(out, 0, sizeof *out);
  if (!(p->mass > 0 && p->length > 0 && p->dt > 0 && p->duration > 0 && p->kp >= 0 && p->kd >= 0) ||
      (c != SPR_PENDULUM_CONSTANT && c != SPR_PENDULUM_PASSIVE && c != SPR_PENDULUM_SINE) ||
      (reading != SPR_EQ1_RESTORING && reading != SPR_EQ1_AS_PRINTED)) {
    snprintf(err, errsz,
             "pendulum eq. 1: mass, length, dt, duration must be positive, gains >= 0, case 1-3, reading 0-1");
    return SPR_ERR_INVALID;
  }
  if (!(p->duration / p->dt <= 1e8)) {
    snprintf(err, errsz, "pendulum eq. 1: duration / dt = %g samples is too many (at most 1e8)", p->duration / p->dt);
    return SPR_ERR_INVALID;
  }
  const Eq1 e = {p, c, reading == SPR_EQ1_RESTORING ? 1.0 : -1.0};
  const int n = (int)floor(p->duration / p->dt + 0.5) + 1;
  if (n < 2) {
    snprintf(err, errsz, "pendulum eq. 1: the run needs at least two samples (duration %g s, dt %g s)", p->duration,
             p->dt);
    return SPR_ERR_INVALID;
  }
  out->t = malloc((size_t)n * sizeof(double));
  out->theta = malloc((size_t)n * sizeof(double));
  out->theta_d = malloc((size_t)n * sizeof(double));
  out->tau = malloc((size_t)n * sizeof(double));
  out->kq = malloc((size_t)n * sizeof(double));
  if (!out->t || !out->theta || !out->theta_d || !out->tau || !out->kq) {
    spr_pendulum_free(out);
    snprintf(err, errsz, "out of memory");
    return SPR_ERR_NOMEM;
  }
  double y[4] = {p->theta0, p->omega0, p->theta0, p->omega0}, h = p->dt;
  for (int i = 0; i < n; i++) {
    const double t = i * h;
    double qd, wd;
    eq1_target(&e, t, y, &qd, &wd);
    out->t[i] = t;
    out->theta[i] = y[0];
    out->theta_d[i] = qd;
    out->tau[i] = eq1_tau(&e, t, y);
    double k1[4], k2[4], k3[4], k4[4], z[4];
    eq1_rhs(&e, t, y, k1);
    for (int j = 0; j < 4; j++) z[j] = y[j] + 0.5 * h * k1[j];
    eq1_rhs(&e, t + 0.5 * h, z, k2);
    for (int j = 0; j < 4; j++) z[j] = y[j] + 0.5 * h * k2[j];
    eq1_rhs(&e, t + 0.5 * h, z, k3);
    for (int j = 0; j < 4; j++) z[j] = y[j] + h * k3[j];
    eq1_rhs(&e, t + h, z, k4);
    for (int j = 0; j < 4; j++) y[j] += h * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]) / 6;
  }
  out->n = n;
  // spr_quasi_stiffness gives -d tau / d theta: the slope whose case 1 value is +k_a for the
  // restoring reading; the printed reading's torque has the other sign
  spr_quasi_stiffness(out->theta, out->tau, n, 1e-8, out->kq);
  for (int i = 0; i < n; i++) out->kq[i] *= e.sign / p->mass;
  sprQuasiSummary q;
  spr_quasi_summary(out->kq, out->tau, n, &q);
  out->kq_min = q.min;
  out->kq_max = q.max;
  out->tau_max_abs = q.max_abs_tau;
  out->stiffness = e.sign * p->kp;
  return SPR_OK;
}
