/* sprung — robots/olasat_biped.c: the OLASAT stance-phase biped of seed 000 (Fig. 13, sec.
 * 3-6), built and run with the public API: the foot is the root body (planar x-z + pitch, origin
 * at the heel), the leg hangs on the ankle joint, the "olasat" plugin acts across the ankle.
 * Heel strike and foot-touch-down are plastic impacts onto pins (events.h); the heel is pinned
 * through the collision phase, the toe from foot-touch-down on. Modelling choices:
 * docs/guide/robots.md.
 *
 * sprung's coordinates: q = (x_heel, z_heel, pitch_foot, q_ankle). Pitch is about +y, so the
 * seed's angles from the horizontal are theta1 = -pitch_foot and theta2 = -(pitch_foot +
 * q_ankle); the foot is perpendicular to the leg at q_ankle = -90 deg (the OLASAT neutral). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sprung/asat.h"
#include "sprung/events.h"
#include "sprung/sprung.h"
#include "sprung/robots/olasat_controller.h"
#include "sprung/robots/walkers.h"

#define DEG (M_PI / 180.0)

sprOlasatBipedParams spr_olasat_biped_default(void) {
  sprOlasatBipedParams p;
  memset(&p, 0, sizeof p);
  p.m2 = 1.0;
  p.l2 = 1.0;
  p.g = 9.81;
  p.beta = 0.02;
  p.psi = 0.05;
  p.zeta = 0.07;
  p.varsigma = 0.5;
  p.eta = 4.0;
  p.nu = 0.0;
  p.R = 0.02;
  p.a_over_R = 6.0 * DEG;
  p.foot_length = 0.15;
  p.theta1_hs = 15.0 * DEG;
  p.theta2_hs = 105.0 * DEG;
  p.V0 = 1.5;
  p.phi0 = 11.7 * DEG;
  p.transition_loss = 0.0;
  p.point_inertia = 1e-9;
  p.dt = 1e-4;
  p.t_max = 3.0;
  p.backend = SPR_BACKEND_BULLET;
  return p;
}

typedef struct {
  const sprOlasatBipedParams* p;
  sprModel* m;
  sprData* d;
  int act;
  double a_over_R; // current offset (INFINITY for spring 1 alone)
} Biped;

static int check(const sprOlasatBipedParams* p, char* err, size_t errsz) {
  const double pos[] = {p->m2,       p->l2, p->g,           p->beta, p->psi,  p->zeta,
                        p->varsigma, p->R,  p->foot_length, p->dt,   p->t_max};
  for (size_t i = 0; i < sizeof pos / sizeof pos[0]; i++)
    if (!(pos[i] > 0) || !isfinite(pos[i])) {
      snprintf(err, errsz, "OLASAT biped: masses, lengths, varsigma, R, dt and t_max must be positive and finite");
      return -1;
    }
  if (!(p->eta >= 0)) {
    snprintf(err, errsz, "OLASAT biped: eta must be >= 0");
    return -1;
  }
  if (!(p->transition_loss >= 0 && p->transition_loss < 1)) {
    snprintf(err, errsz, "OLASAT biped: transition_loss must be in [0, 1) (a fraction of the kinetic energy; got %g)",
             p->transition_loss);
    return -1;
  }
  if (p->nu != 0) {
    snprintf(err, errsz,
             "OLASAT biped: the trailing-leg spring (nu = %g) is not modelled; seed 000 uses nu = 0 in every run",
             p->nu);
    return -1;
  }
  if (p->foot_length <= p->psi * p->l2) {
    snprintf(err, errsz, "OLASAT biped: the foot (%g m) must reach beyond the ankle (%g m from the heel)",
             p->foot_length, p->psi * p->l2);
    return -1;
  }
  return 0;
}

static int build(const sprOlasatBipedParams* p, Biped* b, char* err, size_t errsz) {
  memset(b, 0, sizeof *b);
  b->p = p;
  if (check(p, err, errsz)) return -1;
  sprSpec* s = spr_spec_new();
  if (!s) {
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  const double m1 = p->beta * p->m2, l1 = p->psi * p->l2, d1 = p->zeta * p->l2, I = p->point_inertia;
  sprBodyDef foot = spr_body_def_default(), leg = spr_body_def_default();
  foot.name = "foot";
  foot.mass = m1;
  foot.com[0] = d1;
  foot.inertia[0] = foot.inertia[1] = foot.inertia[2] = I;
  leg.name = "leg";
  leg.mass = p->m2;
  leg.com[0] = p->l2;
  leg.inertia[0] = leg.inertia[1] = leg.inertia[2] = I;
  int bf = spr_spec_add_body(s, &foot), bl = spr_spec_add_body(s, &leg);
  sprJointDef j = spr_joint_def_default();
  j.name = "ankle";
  j.parent = bf;
  j.child = bl;
  j.pos[0] = l1;
  j.q0 = p->theta1_hs - p->theta2_hs;
  int ja = spr_spec_add_joint(s, &j);
  sprRootDef r = spr_root_def_default();
  r.name = "heel";
  r.type = SPR_ROOT_PLANAR_XZ_PITCH;
  r.q0[2] = -p->theta1_hs;
  spr_spec_set_root(s, &r);
  sprOptions o = spr_spec_options(s);
  o.timestep = p->dt;
  o.integrator = SPR_INTEGRATOR_RK4;
  o.gravity[0] = o.gravity[1] = 0;
  o.gravity[2] = -p->g;
  o.backend = p->backend;
  if (spr_spec_set_options(s, &o) != SPR_OK) { // names a bad backend
    snprintf(err, errsz, "OLASAT biped: %s", spr_spec_error(s));
    spr_spec_free(s);
    return -1;
  }
  // OLASAT: K1 R^2 = varsigma m2 l2 g; deflection d = R (theta2 - theta1 - 90 deg) = -R (q_ankle + 90 deg)
  const double K1 = p->varsigma * p->m2 * p->l2 * p->g / (p->R * p->R);
  int a = spr_spec_add_actuator(s, "olasat", "olasat", &ja, 1);
  int bad = a < 0;
  bad |= spr_spec_set_actuator_param(s, a, "k", K1) != SPR_OK;
  bad |= spr_spec_set_actuator_param(s, a, "eta", p->eta) != SPR_OK;
  bad |= spr_spec_set_actuator_param(s, a, "a", 1e3 * p->R) != SPR_OK;     // set per stance
  bad |= spr_spec_set_actuator_param(s, a, "a_max", 1e3 * p->R) != SPR_OK; // "infinite": spring 1 alone
  bad |= spr_spec_set_actuator_param(s, a, "R", p->R) != SPR_OK;
  bad |= spr_spec_set_actuator_param(s, a, "neutral", -M_PI / 2) != SPR_OK;
  bad |= spr_spec_set_actuator_param(s, a, "sign", -1) != SPR_OK;
  // the heel-strike configuration is neutral up to round-off of 15 deg - 105 deg against -90 deg
  bad |= spr_spec_set_actuator_param(s, a, "adjust_tol", 1e-6) != SPR_OK;
  if (bad) {
    snprintf(err, errsz, "OLASAT biped: %s", spr_spec_error(s));
    spr_spec_free(s);
    return -1;
  }
  b->m = spr_compile(s, err, errsz);
  spr_spec_free(s);
  if (!b->m) return -1;
  b->d = spr_data_new(b->m, err, errsz);
  if (!b->d) {
    spr_model_free(b->m);
    return -1;
  }
  b->act = 0;
  return 0;
}

static void destroy(Biped* b) {
  spr_data_free(b->d);
  spr_model_free(b->m);
}

// ---------------------------------------------------------------- guards

static double theta1_of(const sprData* d) { return -d->q[2]; }
static double theta2_of(const sprData* d) { return -(d->q[2] + d->q[3]); }
static double deflection_of(const sprData* d) { return -d->q[3] - M_PI / 2; }

static double toe_height(const sprModel* m, sprData* d, void* user) {
  const Biped* b = user;
  double toe[3] = {b->p->foot_length, 0, 0}, P[3];
  spr_point_state(m, d, 0, toe, P, NULL);
  return P[2];
}

// the leg's lean past vertical, as the horizontal body offset from the ankle
static double lean(const sprModel* m, sprData* d, const Biped* b) {
  double ankle[3] = {b->p->psi * b->p->l2, 0, 0}, A[3];
  spr_point_state(m, d, 0, ankle, A, NULL);
  return d->body_xcom[3] - A[0];
}

static double g_midstance(const sprModel* m, sprData* d, void* user) { return lean(m, d, user); }

static double g_end(const sprModel* m, sprData* d, void* user) {
  const Biped* b = user;
  return lean(m, d, b) - b->p->l2 * sin(b->p->phi0);
}

// the leg's forward rotation rate (-theta2_dot): falls through zero if the biped falls back
static double g_fallback(const sprModel* m, sprData* d, void* user) {
  (void)m;
  (void)user;
  return d->qd[2] + d->qd[3];
}

static double g_spring2(const sprModel* m, sprData* d, void* user) {
  (void)m;
  const Biped* b = user;
  return deflection_of(d) - b->a_over_R;
}

static double g_slack(const sprModel* m, sprData* d, void* user) {
  (void)m;
  (void)user;
  return deflection_of(d);
}

static void sample(const Biped* b, int phase, sprOlasatSample* s) {
  const sprOlasatBipedParams* p = b->p;
  sprData* d = b->d;
  sprEnergy e;
  spr_energy(b->m, d, &e);
  memset(s, 0, sizeof *s);
  s->t = d->time;
  s->theta1 = theta1_of(d);
  s->theta2 = theta2_of(d);
  s->theta1_dot = -d->qd[2];
  s->theta2_dot = -(d->qd[2] + d->qd[3]);
  s->xb = d->body_xcom[3] - d->q[0];
  s->zb = d->body_xcom[5] - d->q[1];
  s->vbx = d->body_vcom[3];
  s->vbz = d->body_vcom[5];
  s->vb = hypot(s->vbx, s->vbz);
  s->kappa = e.kinetic / (p->m2 * p->g * p->l2);
  s->tau = d->act[b->act].tau[0] / (p->m2 * p->g * p->l2);
  s->deflection = deflection_of(d);
  s->engaged = d->act[b->act].extra[3] != 0;
  s->phase = phase;
}

static double kinetic(const Biped* b) {
  sprEnergy e;
  spr_energy(b->m, b->d, &e);
  return e.kinetic;
}

static double body_speed(const Biped* b) { return hypot(b->d->body_vcom[3], b->d->body_vcom[5]); }

// one stance on an already built biped
static sprStatus stance(Biped* b, const double v_start[2], double a_over_R, sprOlasatHook hook, void* user,
                        sprOlasatStep* out, char* err, size_t errsz) {
  const sprOlasatBipedParams* p = b->p;
  const sprModel* m = b->m;
  sprData* d = b->d;
  memset(out, 0, sizeof *out);
  out->a_over_R = a_over_R;
  out->v_start[0] = v_start[0];
  out->v_start[1] = v_start[1];
  out->t_A = out->t_D = out->t_E = NAN;
  out->heel_fz_min = out->toe_fz_min = INFINITY;
  // the heel-strike state: the whole biped translating at v_start
  spr_data_reset(m, d);
  spr_guard_clear(d);
  d->q[0] = d->q[1] = 0;
  d->q[2] = -p->theta1_hs;
  d->q[3] = p->theta1_hs - p->theta2_hs;
  d->qd[0] = v_start[0];
  d->qd[1] = v_start[1];
  d->qd[2] = d->qd[3] = 0;
  b->a_over_R = a_over_R;
  double a = isinf(a_over_R) ? 1e3 * p->R : a_over_R * p->R;
  if (spr_asat_adjust(m, d, b->act, a, NULL) != SPR_OK) {
    snprintf(err, errsz, "%s", d->error);
    return SPR_ERR_INVALID;
  }
  sprEnergy e0;
  spr_energy(m, d, &e0);
  sprOlasatSample smp;
  if (hook) {
    sample(b, SPR_OLASAT_COLLISION, &smp);
    hook(&smp, user);
  }
  // heel strike: pin the heel, plastic impact
  sprConstraintDef c = spr_constraint_def_default();
  c.name = "heel";
  c.body = 0;
  c.axes = 1 | 4;
  int heel = spr_constraint_add(m, d, &c);
  sprImpact im;
  if (heel < 0 || spr_impact(m, d, &im) != SPR_OK) {
    snprintf(err, errsz, "%s", d->error);
    return SPR_ERR_INVALID;
  }
  out->ke_hs_before = im.kinetic_before;
  out->ke_hs_after = im.kinetic_after;
  if (hook) {
    sample(b, SPR_OLASAT_COLLISION, &smp);
    hook(&smp, user);
  }
  int g_ftd = spr_guard_add(d, "foot-touch-down", toe_height, b, SPR_CROSS_FALLING);
  int g_md = spr_guard_add(d, "midstance", g_midstance, b, SPR_CROSS_RISING);
  int g_en = spr_guard_add(d, "end", g_end, b, SPR_CROSS_RISING);
  int g_fb = spr_guard_add(d, "falls back", g_fallback, b, SPR_CROSS_FALLING);
  int g_s2 = isinf(a_over_R) ? SPR_NONE : spr_guard_add(d, "spring 2", g_spring2, b, SPR_CROSS_ANY);
  int g_sl = spr_guard_add(d, "unloaded", g_slack, b, SPR_CROSS_FALLING);
  int phase = SPR_OLASAT_COLLISION, toe = SPR_NONE;
  double tau_peak = 0;
  while (d->time < p->t_max) {
    sprEvent ev;
    sprStatus st = spr_step_event(m, d, 0, &ev);
    if (st != SPR_OK) {
      snprintf(err, errsz, "%s", d->error);
      return st;
    }
    double f[3];
    if (spr_constraint_force(m, d, heel, f) == SPR_OK) out->heel_fz_min = fmin(out->heel_fz_min, f[2]);
    if (toe >= 0 && spr_constraint_force(m, d, toe, f) == SPR_OK) out->toe_fz_min = fmin(out->toe_fz_min, f[2]);
    double dp;
    spr_constraint_drift(m, d, &dp, NULL);
    out->drift = fmax(out->drift, dp);
    tau_peak = fmax(tau_peak, fabs(d->act[b->act].tau[0]));
    if (spr_event_fired(&ev, g_ftd) && toe == SPR_NONE) {
      out->t_ftd = d->time;
      out->ke_ftd_before = kinetic(b);
      out->v_ftd_before = body_speed(b);
      out->theta1_dot_ftd = -d->qd[2];
      out->theta2_ftd = theta2_of(d);
      c = spr_constraint_def_default();
      c.name = "toe";
      c.body = 0;
      c.pos[0] = p->foot_length;
      c.axes = 4;
      toe = spr_constraint_add(m, d, &c);
      if (toe < 0 || spr_impact(m, d, &im) != SPR_OK) {
        snprintf(err, errsz, "%s", d->error);
        return SPR_ERR_INVALID;
      }
      out->ke_ftd_after = im.kinetic_after;
      out->v_ftd_after = body_speed(b);
      spr_guard_enable(d, g_ftd, 0);
      phase = SPR_OLASAT_REBOUND;
    }
    if (spr_event_fired(&ev, g_md)) {
      out->t_md = d->time;
      out->theta2_dot_md = -(d->qd[2] + d->qd[3]);
      phase = SPR_OLASAT_PRELOAD;
    }
    if (spr_event_fired(&ev, g_s2)) {
      if (isnan(out->t_A))
        out->t_A = d->time;
      else if (isnan(out->t_D))
        out->t_D = d->time;
    }
    if (spr_event_fired(&ev, g_sl) && isnan(out->t_E)) out->t_E = d->time;
    if (hook) {
      sample(b, phase, &smp);
      hook(&smp, user);
    }
    if (spr_event_fired(&ev, g_fb)) break;
    if (spr_event_fired(&ev, g_en)) {
      out->sustained = out->t_md > 0 && toe >= 0;
      break;
    }
  }
  out->t_end = d->time;
  out->ke_end = kinetic(b);
  out->v_end[0] = d->body_vcom[3];
  out->v_end[1] = d->body_vcom[5];
  out->tau_peak = tau_peak / (p->m2 * p->g * p->l2);
  sprEnergy e1;
  spr_energy(m, d, &e1);
  out->ledger = e1.residual - e0.residual;
  (void)g_md;
  return SPR_OK;
}

sprStatus spr_olasat_biped_step(const sprOlasatBipedParams* p, const double v_start[2], double a_over_R,
                                sprOlasatHook hook, void* user, sprOlasatStep* out, char* err, size_t errsz) {
  if (!p || !v_start || !out) return SPR_ERR_INVALID;
  Biped b;
  if (build(p, &b, err, errsz)) return SPR_ERR_INVALID;
  sprStatus st = stance(&b, v_start, a_over_R, hook, user, out, err, errsz);
  destroy(&b);
  return st;
}

sprStatus spr_olasat_biped_walk(const sprOlasatBipedParams* p, sprOlasatCase c, int nsteps, sprOlasatHook hook,
                                void* user, sprOlasatWalk* out, char* err, size_t errsz) {
  if (!p || !out || nsteps < 1 || nsteps > SPR_OLASAT_MAXSTEPS) {
    snprintf(err, errsz, "OLASAT walk: 1 to %d steps", SPR_OLASAT_MAXSTEPS);
    return SPR_ERR_INVALID;
  }
  memset(out, 0, sizeof *out);
  Biped b;
  if (build(p, &b, err, errsz)) return SPR_ERR_INVALID;
  const double m1 = p->beta * p->m2, W = p->m2 * p->g * p->l2;
  double v[2] = {p->V0 * cos(p->phi0), -p->V0 * sin(p->phi0)};
  out->ke0 = 0.5 * (m1 + p->m2) * (v[0] * v[0] + v[1] * v[1]);
  double aR = c == SPR_OLASAT_SINGLE_SPRING ? INFINITY : p->a_over_R;
  // gravitational energy the reset adds: the configuration at the end of a stance (foot flat,
  // leg at 90 deg - phi0) is replaced by the heel-strike configuration
  const double l1 = p->psi * p->l2, d1 = p->zeta * p->l2;
  const double pe_end = p->m2 * p->g * p->l2 * cos(p->phi0);
  const double pe_hs =
      p->m2 * p->g * (l1 * sin(p->theta1_hs) + p->l2 * sin(p->theta2_hs)) + m1 * p->g * d1 * sin(p->theta1_hs);
  sprStatus st = SPR_OK;
  double sum_ftd = 0, sum_hs = 0, sum_step = 0, sum_reset = 0, sum_speed = 0;
  const double keep = sqrt(1 - p->transition_loss); // of the speed, in each step-to-step transition
  for (int n = 0; n < nsteps; n++) {
    sprOlasatStep* s = &out->step[n];
    st = stance(&b, v, aR, hook, user, s, err, errsz);
    if (st != SPR_OK) break;
    out->nsteps = n + 1;
    out->dkappa[n] = (out->ke0 - s->ke_end) / W;
    sum_ftd += s->ke_ftd_before > 0 ? (s->ke_ftd_before - s->ke_ftd_after) / s->ke_ftd_before : 0;
    sum_hs += (s->ke_hs_before - s->ke_hs_after) / s->ke_hs_before;
    sum_step += 1.0 - s->ke_end / s->ke_hs_before;
    sum_speed += 1.0 - hypot(s->v_end[0], s->v_end[1]) / hypot(v[0], v[1]);
    if (!s->sustained) break;
    // the next stance: the biped moves on with the body's velocity, the foot carried along, less
    // the transition loss: scaling the velocity by sqrt(1 - f) removes exactly f of the energy
    v[0] = keep * s->v_end[0];
    v[1] = keep * s->v_end[1];
    if (n < nsteps - 1)
      out->transition_ke +=
          p->transition_loss * 0.5 * (m1 + p->m2) * (s->v_end[0] * s->v_end[0] + s->v_end[1] * s->v_end[1]);
    if (n < nsteps - 1) sum_reset += 0.5 * m1 * (v[0] * v[0] + v[1] * v[1]);
    if (c == SPR_OLASAT_CONTROLLED) {
      sprOlasatInput in;
      memset(&in, 0, sizeof in);
      in.theta2_dot_md = s->theta2_dot_md;
      in.phi0 = p->phi0;
      in.theta1_hs = p->theta1_hs;
      in.K_t = 0;
      in.m2 = p->m2;
      in.l2 = p->l2;
      in.g = p->g;
      in.K_sp2 = p->eta * p->varsigma * p->m2 * p->l2 * p->g / (p->R * p->R);
      in.R = p->R;
      in.K_adjust = NAN; // the seed's adaptive 3 l2 |MD theta2_dot|
      sprOlasatOutput o;
      if ((st = spr_olasat_offset(&in, &o, err, errsz)) != SPR_OK) break;
      aR = o.a / p->R;
    }
  }
  if (out->nsteps > 0) {
    out->mean_ftd_loss = sum_ftd / out->nsteps;
    out->mean_hs_loss = sum_hs / out->nsteps;
    out->mean_step_loss = sum_step / out->nsteps;
    out->mean_speed_loss = sum_speed / out->nsteps;
    out->reset_ke = out->nsteps > 1 ? sum_reset / (out->nsteps - 1) : 0;
    out->reset_pe = pe_hs - pe_end;
  }
  destroy(&b);
  return st;
}
