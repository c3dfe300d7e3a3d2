/* sprung — robots/rocker_walker.c: seed 002's planar biped with rocker feet and the ankle
 * impedance controller that tracks the effective shape (Fig. 3, Table I), and its gait search.
 * Public API only (spec, the "impedance" plugin, events.h, gait.h). Modelling choices:
 * docs/guide/robots.md ("Rocker-foot walker").
 *
 * Tree: the stance foot is the root body (planar x-z + pitch, origin at the heel = the ankle),
 * the stance leg hangs on the ankle joint and carries the hip mass at the hip, the swing leg hangs
 * on the hip joint. q = (x_heel, z_heel, phi_f, q_ank, q_hip); pitch about +y, so the stance leg
 * angle from the vertical is theta_s = phi_f + q_ank (> 0: the hip ahead of the ankle) and the
 * swing leg's theta_ns = theta_s + q_hip. The swing foot is massless and not modelled; at heel
 * strike the legs swap roles (the step map relabels the state).
 *
 * A step: heel contact (the foot rests flat on its heel: heel and a second foot point pinned;
 * the controller is off, u = 0) -> the controller's torque would roll the foot forward (a guard)
 * -> rolling without slip on the foot's circle (a ROLL constraint), controller on -> the swing
 * heel reaches the slope ahead of the stance foot (a guard) -> plastic impact onto a pin at the
 * swing heel; the old stance foot leaves the ground. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sprung/events.h"
#include "sprung/analysis/quasi.h"
#include "sprung/sprung.h"
#include "sprung/robots/walkers.h"

sprRockerParams spr_rocker_default(void) {
  sprRockerParams p;
  memset(&p, 0, sizeof p);
  p.m_hip = 31.73;
  p.m_leg = 13.5;
  p.l = 0.856;
  // de Leva 1996 (73 kg male): thigh 14.16 % of mass, 422.2 mm, COM 40.95 %, r_gyr 0.329; shank
  // 4.33 %, 434.0 mm, COM 44.59 %, r_gyr 0.249 (data/gait/segment_params_deleva1996_*.csv). The
  // straight leg (thigh + shank = 13.5 kg, 0.856 m, Table I) has its COM 0.2766 m below the hip
  // and 0.7110 kg m^2 about it (docs/guide/robots.md).
  {
    const double M = 73.0, mt = 0.1416 * M, ms = 0.0433 * M, lt = 0.4222, ls = 0.4340;
    const double ct = 0.4095 * lt, cs = lt + 0.4459 * ls;
    const double It = mt * pow(0.329 * lt, 2), Is = ms * pow(0.249 * ls, 2);
    const double c = (mt * ct + ms * cs) / (mt + ms);
    p.leg_com = c;
    p.leg_inertia = (It + mt * (ct - c) * (ct - c) + Is + ms * (cs - c) * (cs - c)) * p.m_leg / (mt + ms);
  }
  p.slope = 0.01;
  p.R_f = 0.26;
  p.P_s[0] = 0.005;
  p.P_s[1] = 0.45;
  p.R_s = hypot(p.P_s[0], p.P_s[1]); // Table I's 0.45 m, made to pass through the ankle (README)
  p.kp = 6.0;
  p.kd = 0.19;
  p.gain_mass = p.m_hip + 2 * p.m_leg;
  p.m_foot = 0.2;
  p.foot_com = 0.08;
  p.foot_inertia = 0.2 * 0.2 * 0.2 / 12; // a 0.2 kg plate 0.2 m long
  p.dt = 2e-4;
  p.t_max = 2.0;
  p.backend = SPR_BACKEND_BULLET;
  return p;
}

typedef struct {
  const sprRockerParams* p;
  sprModel* m;
  sprData* d;
  int rolling;                  // 0 heel contact (controller off), 1 rolling
  double n[3], t[3];            // slope normal and downhill tangent
  double f0;                    // theta_s_des as the COP leaves the heel
  int roll, pin_heel, pin_foot; // constraint ids
  double kp, kd;                // absolute gains
  double des, des_rate;         // the last reference
} Walker;

// ---------------------------------------------------------------- kinematics from the evaluated data

// (the reference runs inside an evaluation: it reads the body arrays directly, never the query API)
static void body_point(const sprData* d, int b, const double* local, double* P) {
  const double* R = d->body_xrot + 9 * b;
  const double* o = d->body_xpos + 3 * b;
  for (int i = 0; i < 3; i++) P[i] = o[i] + R[3 * i] * local[0] + R[3 * i + 1] * local[1] + R[3 * i + 2] * local[2];
}

static void body_point_velocity(const sprData* d, int b, const double* P, double* v) {
  const double* w = d->body_omega + 3 * b;
  const double* c = d->body_xcom + 3 * b;
  const double* vc = d->body_vcom + 3 * b;
  double r[3] = {P[0] - c[0], P[1] - c[1], P[2] - c[2]};
  v[0] = vc[0] + w[1] * r[2] - w[2] * r[1];
  v[1] = vc[1] + w[2] * r[0] - w[0] * r[2];
  v[2] = vc[2] + w[0] * r[1] - w[1] * r[0];
}

static double theta_s(const sprData* d) { return d->q[2] + d->q[3]; }
static double theta_s_dot(const sprData* d) { return d->qd[2] + d->qd[3]; }

// The effective shape: the COP, seen in the shank frame (the stance leg's body x-z axes, origin
// at the ankle), lies on the circle |COP - P_s| = R_s. Given r = COP - ankle in the world (angle
// beta in the x-z plane, length rho) the shank angle is theta = phi - beta with
// phi = alpha_s - acos(C / |P_s|), C = (rho^2 + |P_s|^2 - R_s^2) / (2 rho): the branch with the
// COP at the front of the circle, below P_s. Writes theta_s_des and its rate; 0 if the circle
// cannot be reached (rho too small).
static int effective_shape(const sprRockerParams* p, const double r[2], const double rd[2], double* th, double* thd) {
  const double rho = hypot(r[0], r[1]);
  const double ps = hypot(p->P_s[0], p->P_s[1]), as = atan2(p->P_s[1], p->P_s[0]);
  const double K = ps * ps - p->R_s * p->R_s;
  if (!(rho > 1e-12)) return 0;
  const double C = (rho * rho + K) / (2 * rho), x = C / ps;
  if (!(x <= 1 && x >= -1)) return 0;
  const double beta = atan2(r[1], r[0]);
  const double phi = as - acos(x);
  *th = phi - beta;
  const double rhod = (r[0] * rd[0] + r[1] * rd[1]) / rho;
  const double Cd = rhod * (0.5 - K / (2 * rho * rho));
  const double phid = (Cd / ps) / sqrt(fmax(1e-300, 1 - x * x));
  const double betad = (r[0] * rd[1] - r[1] * rd[0]) / (rho * rho);
  *thd = phid - betad;
  return 1;
}

// the COP (contact point of the foot's circle) and its velocity, world x and z
static void cop_state(const Walker* w, const sprData* d, double cop[2], double copd[2]) {
  const double centre[3] = {0, 0, w->p->R_f};
  double C[3], vC[3];
  body_point(d, 0, centre, C);
  body_point_velocity(d, 0, C, vC);
  cop[0] = C[0] - w->p->R_f * w->n[0];
  cop[1] = C[2] - w->p->R_f * w->n[2];
  copd[0] = vC[0]; // the contact point moves with the centre's tangential velocity
  copd[1] = vC[2];
}

// the reference of the ankle's impedance controller (a closure over the walker's data)
static void reference(double time, void* user, double* value, double* rate) {
  (void)time;
  Walker* w = user;
  const sprData* d = w->d;
  if (!d) { // compile time (the time-step estimate): no state yet
    *value = *rate = 0;
    return;
  }
  const double q = d->q[3], qd = d->qd[3];
  *value = q; // heel contact: the equilibrium is the actual angle, u = 0
  *rate = qd;
  w->des = NAN;
  if (!w->rolling) return;
  double cop[2], copd[2], th, thd;
  cop_state(w, d, cop, copd);
  const double r[2] = {cop[0] - d->q[0], cop[1] - d->q[1]}, rd[2] = {copd[0] - d->qd[0], copd[1] - d->qd[1]};
  if (!effective_shape(w->p, r, rd, &th, &thd)) { // at the heel: the limit as the COP leaves it
    th = w->f0;
    thd = 0;
  }
  w->des = th;
  w->des_rate = thd;
  *value = th - d->q[2]; // q_ank - value = theta_s - theta_s_des
  *rate = thd - d->qd[2];
}

// ---------------------------------------------------------------- guards

// the controller torque on the shank if the foot began to roll now (COP at the heel, foot at rest)
static double g_roll(const sprModel* m, sprData* d, void* user) {
  (void)m;
  const Walker* w = user;
  return -w->kp * (theta_s(d) - w->f0) - w->kd * theta_s_dot(d);
}

static void swing_heel(const Walker* w, const sprData* d, double* A) {
  const double heel[3] = {0, 0, -w->p->l};
  body_point(d, 2, heel, A);
}

static double g_heel_strike(const sprModel* m, sprData* d, void* user) {
  const Walker* w = user;
  double A[3];
  swing_heel(w, d, A);
  return A[0] * w->n[0] + A[2] * w->n[2] - m->ground.height;
}

static double g_fall(const sprModel* m, sprData* d, void* user) {
  const Walker* w = user;
  double H[3];
  const double hip[3] = {0, 0, w->p->l};
  body_point(d, 1, hip, H);
  return H[0] * w->n[0] + H[2] * w->n[2] - m->ground.height - 0.5 * w->p->l;
}

// the foot rolls back onto its heel
static double g_unroll(const sprModel* m, sprData* d, void* user) {
  (void)m;
  const Walker* w = user;
  return d->q[2] - w->p->slope;
}

// ---------------------------------------------------------------- the model

static int check(const sprRockerParams* p, char* err, size_t errsz) {
  const double pos[] = {p->m_hip, p->m_leg,     p->l,      p->leg_com,      p->leg_inertia, p->R_f,
                        p->R_s,   p->gain_mass, p->m_foot, p->foot_inertia, p->dt,          p->t_max};
  for (size_t i = 0; i < sizeof pos / sizeof pos[0]; i++)
    if (!(pos[i] > 0) || !isfinite(pos[i])) {
      snprintf(err, errsz, "rocker walker: masses, lengths, inertias, radii, dt and t_max must be positive");
      return -1;
    }
  if (!(p->kp >= 0 && p->kd >= 0) || !(fabs(p->slope) < 0.5) || !(p->leg_com < p->l)) {
    snprintf(err, errsz, "rocker walker: gains >= 0, |slope| < 0.5 rad, leg COM inside the leg");
    return -1;
  }
  return 0;
}

static int build(const sprRockerParams* p, Walker* w, char* err, size_t errsz) {
  memset(w, 0, sizeof *w);
  w->p = p;
  w->roll = w->pin_heel = w->pin_foot = SPR_NONE;
  if (check(p, err, errsz)) return -1;
  w->n[0] = sin(p->slope);
  w->n[2] = cos(p->slope);
  w->t[0] = cos(p->slope);
  w->t[2] = -sin(p->slope);
  w->kp = p->kp * p->gain_mass;
  w->kd = p->kd * p->gain_mass;
  // theta_s_des as the COP leaves the heel along the slope (rho -> 0, beta -> -slope)
  // (with R_s = |P_s| the circle passes through the ankle and acos(C / |P_s|) -> pi / 2)
  w->f0 = atan2(p->P_s[1], p->P_s[0]) - 0.5 * M_PI + p->slope;
  sprSpec* s = spr_spec_new();
  sprBodyDef foot = spr_body_def_default(), st = spr_body_def_default(), sw = spr_body_def_default();
  foot.name = "stance_foot";
  foot.mass = p->m_foot;
  foot.com[0] = p->foot_com;
  foot.inertia[0] = foot.inertia[1] = foot.inertia[2] = p->foot_inertia;
  // the stance leg carries the hip mass at the hip
  const double mst = p->m_leg + p->m_hip, cz = (p->m_leg * (p->l - p->leg_com) + p->m_hip * p->l) / mst;
  const double Ist = p->leg_inertia + p->m_leg * pow(p->l - p->leg_com - cz, 2) + p->m_hip * pow(p->l - cz, 2);
  st.name = "stance_leg";
  st.mass = mst;
  st.com[2] = cz;
  st.inertia[0] = st.inertia[1] = st.inertia[2] = Ist;
  sw.name = "swing_leg";
  sw.mass = p->m_leg;
  sw.com[2] = -p->leg_com;
  sw.inertia[0] = sw.inertia[1] = sw.inertia[2] = p->leg_inertia;
  int bf = spr_spec_add_body(s, &foot), bs = spr_spec_add_body(s, &st), bw = spr_spec_add_body(s, &sw);
  sprJointDef j = spr_joint_def_default();
  j.name = "ankle";
  j.parent = bf;
  j.child = bs;
  int ja = spr_spec_add_joint(s, &j);
  j.name = "hip";
  j.parent = bs;
  j.child = bw;
  j.pos[2] = p->l;
  spr_spec_add_joint(s, &j);
  sprRootDef r = spr_root_def_default();
  r.name = "foot";
  r.type = SPR_ROOT_PLANAR_XZ_PITCH;
  spr_spec_set_root(s, &r);
  sprGroundDef g = spr_ground_def_slope(-p->slope); // falls towards +x: the walker walks downhill
  spr_spec_set_ground(s, &g);
  sprOptions o = spr_spec_options(s);
  o.timestep = p->dt;
  o.integrator = SPR_INTEGRATOR_RK4;
  o.backend = p->backend;
  int bad = spr_spec_set_options(s, &o) != SPR_OK; // names a bad backend
  int a = bad ? -1 : spr_spec_add_actuator(s, "impedance", "ankle_impedance", &ja, 1);
  bad = bad || a < 0 || spr_spec_set_actuator_param(s, a, "kp", p->kp) != SPR_OK ||
        spr_spec_set_actuator_param(s, a, "kd", p->kd) != SPR_OK ||
        spr_spec_set_actuator_param(s, a, "mass", p->gain_mass) != SPR_OK ||
        spr_spec_set_actuator_reference(s, a, reference, w) != SPR_OK;
  if (bad) {
    snprintf(err, errsz, "rocker walker: %s", spr_spec_error(s));
    spr_spec_free(s);
    return -1;
  }
  w->m = spr_compile(s, err, errsz);
  spr_spec_free(s);
  if (!w->m) return -1;
  w->d = spr_data_new(w->m, err, errsz);
  if (!w->d) {
    spr_model_free(w->m);
    return -1;
  }
  return 0;
}

static void destroy(Walker* w) {
  spr_data_free(w->d);
  spr_model_free(w->m);
  w->d = NULL;
}

static int set_heel_contact(Walker* w, char* err, size_t errsz) {
  spr_constraint_clear(w->d);
  sprConstraintDef c = spr_constraint_def_default();
  c.name = "heel";
  c.body = 0;
  w->pin_heel = spr_constraint_add(w->m, w->d, &c);
  c.name = "foot flat";
  c.pos[0] = 0.1; // a second foot point: the foot rests on its heel without turning
  w->pin_foot = spr_constraint_add(w->m, w->d, &c);
  w->roll = SPR_NONE;
  w->rolling = 0;
  if (w->pin_heel >= 0 && w->pin_foot >= 0) return 0;
  snprintf(err, errsz, "%s", w->d->error);
  return -1;
}

static int set_rolling(Walker* w, char* err, size_t errsz) {
  spr_constraint_clear(w->d);
  sprConstraintDef c = spr_constraint_def_default();
  c.name = "rocker";
  c.type = SPR_CONSTRAINT_ROLL;
  c.body = 0;
  c.pos[2] = w->p->R_f;
  c.radius = w->p->R_f;
  w->roll = spr_constraint_add(w->m, w->d, &c);
  w->pin_heel = w->pin_foot = SPR_NONE;
  w->rolling = 1;
  if (w->roll >= 0) return 0;
  snprintf(err, errsz, "%s", w->d->error);
  return -1;
}

static void sample(Walker* w, sprRockerSample* s) {
  sprData* d = w->d;
  spr_forward(w->m, d);
  memset(s, 0, sizeof *s);
  s->t = d->time;
  s->theta_s = theta_s(d);
  s->theta_ns = s->theta_s + d->q[4];
  s->theta_s_dot = theta_s_dot(d);
  s->theta_ns_dot = s->theta_s_dot + d->qd[4];
  s->theta_ank = -d->q[3];
  double cop[2], copd[2];
  cop_state(w, d, cop, copd);
  s->cop = cop[0] * w->t[0] + cop[1] * w->t[2];
  s->u = d->act[0].tau[0];
  s->u_des = w->des;
  double K = NAN;
  spr_actuator_stiffness(w->m, d, 0, &K);
  s->k_mech = K;
  s->rolling = w->rolling;
}

// one step from the section state x
static sprStatus step(Walker* w, const double* x, sprRockerHook hook, void* user, sprRockerStep* out, char* err,
                      size_t errsz) {
  const sprRockerParams* p = w->p;
  const sprModel* m = w->m;
  sprData* d = w->d;
  memset(out, 0, sizeof *out);
  spr_data_reset(m, d);
  spr_guard_clear(d);
  // the state just after heel strike: the new stance foot flat on its heel at the origin
  d->q[0] = d->q[1] = 0;
  d->q[2] = p->slope;
  d->q[3] = x[0] - p->slope;
  d->q[4] = x[1];
  d->qd[0] = d->qd[1] = d->qd[2] = 0;
  d->qd[3] = x[2];
  d->qd[4] = x[3];
  if (set_heel_contact(w, err, errsz)) return SPR_ERR_INVALID;
  sprEnergy e0;
  spr_energy(m, d, &e0);
  const double W0 = e0.work_motor;
  int gr = spr_guard_add(d, "roll", g_roll, w, SPR_CROSS_FALLING);
  int gh = spr_guard_add(d, "heel strike", g_heel_strike, w, SPR_CROSS_FALLING);
  int gf = spr_guard_add(d, "fall", g_fall, w, SPR_CROSS_FALLING);
  int gu = spr_guard_add(d, "unroll", g_unroll, w, SPR_CROSS_FALLING);
  spr_guard_enable(d, gu, 0);
  sprRockerSample smp;
  if (hook) {
    sample(w, &smp);
    hook(&smp, user);
  }
  int struck = 0;
  while (d->time < p->t_max && !struck) {
    sprEvent ev;
    sprStatus st = spr_step_event(m, d, 0, &ev);
    if (st != SPR_OK) {
      snprintf(err, errsz, "%s", d->error);
      return st;
    }
    double dp;
    spr_constraint_drift(m, d, &dp, NULL);
    out->drift = fmax(out->drift, dp);
    if (spr_event_fired(&ev, gf)) {
      snprintf(err, errsz, "rocker walker: falls (hip below half the leg length) at t = %.4f s", d->time);
      return SPR_ERR_DIVERGED;
    }
    if (spr_event_fired(&ev, gr) && !w->rolling) {
      out->t_roll = d->time;
      if (set_rolling(w, err, errsz)) return SPR_ERR_INVALID;
      spr_guard_enable(d, gr, 0);
      spr_guard_enable(d, gu, 1);
    } else if (spr_event_fired(&ev, gu) && w->rolling) {
      if (set_heel_contact(w, err, errsz)) return SPR_ERR_INVALID;
      sprImpact im;
      spr_impact(m, d, &im); // the foot lands back on its heel: it stops turning
      out->ke_loss += im.dissipated;
      spr_guard_enable(d, gu, 0);
      spr_guard_enable(d, gr, 1);
    }
    if (spr_event_fired(&ev, gh)) {
      double A[3];
      swing_heel(w, d, A);
      double ahead = (A[0] - d->q[0]) * w->t[0] + (A[2] - d->q[1]) * w->t[2];
      if (ahead > 0.05 * p->l) {
        struck = 1;
      } else {
        out->scuffs++;
      }
    }
    if (hook) {
      sample(w, &smp);
      hook(&smp, user);
    }
  }
  if (!struck) {
    snprintf(err, errsz, "rocker walker: no heel strike within %.2f s", p->t_max);
    return SPR_ERR_DIVERGED;
  }
  out->t_step = d->time;
  sprEnergy e1;
  spr_energy(m, d, &e1);
  out->motor_work = e1.work_motor - W0;
  // heel strike: the swing heel is pinned, the stance foot leaves the ground
  double A[3];
  swing_heel(w, d, A);
  spr_constraint_clear(d);
  sprConstraintDef c = spr_constraint_def_default();
  c.name = "new heel";
  c.body = 2;
  c.pos[2] = -p->l;
  int pin = spr_constraint_add(m, d, &c);
  sprImpact im;
  if (pin < 0 || spr_impact(m, d, &im) != SPR_OK) {
    snprintf(err, errsz, "%s", d->error);
    return SPR_ERR_INVALID;
  }
  out->ke_loss += im.dissipated;
  double v0[3];
  const double o0[3] = {0, 0, 0};
  spr_point_state(m, d, 0, o0, NULL, v0);
  out->trail_lift = v0[0] * w->n[0] + v0[2] * w->n[2];
  {
    const double* vc = d->body_vcom;
    const double* om = d->body_omega;
    out->foot_ke = 0.5 * p->m_foot * (vc[0] * vc[0] + vc[1] * vc[1] + vc[2] * vc[2]) +
                   0.5 * p->foot_inertia * (om[0] * om[0] + om[1] * om[1] + om[2] * om[2]);
  }
  out->step_length = A[0] * w->t[0] + A[2] * w->t[2];
  out->speed = out->step_length / out->t_step;
  // relabel: the swing leg becomes the stance leg
  const double ts = theta_s(d), tsd = theta_s_dot(d), tns = ts + d->q[4], tnsd = tsd + d->qd[4];
  out->x_next[0] = tns;
  out->x_next[1] = ts - tns;
  out->x_next[2] = tnsd;
  out->x_next[3] = tsd - tnsd;
  return SPR_OK; // (the hook saw the last pre-impact state: the stance ends at the impact)
}

sprStatus spr_rocker_step(const sprRockerParams* p, const double* x, sprRockerHook hook, void* user, sprRockerStep* out,
                          char* err, size_t errsz) {
  if (!p || !x || !out) return SPR_ERR_INVALID;
  Walker w;
  if (build(p, &w, err, errsz)) return SPR_ERR_INVALID;
  sprStatus st = step(&w, x, hook, user, out, err, errsz);
  destroy(&w);
  return st;
}

typedef struct {
  Walker* w;
  int calls;
} MapCtx;

static sprStatus step_map(const double* x, double* px, void* user) {
  MapCtx* c = user;
  sprRockerStep s;
  char err[SPR_ERROR_SIZE];
  c->calls++;
  sprStatus st = step(c->w, x, NULL, NULL, &s, err, sizeof err);
  if (st == SPR_OK) memcpy(px, s.x_next, SPR_ROCKER_NX * sizeof(double));
  return st;
}

sprStatus spr_rocker_gait(const sprRockerParams* p, const double* x0, int warmup, double tol, sprFixedPointResult* out,
                          char* err, size_t errsz) {
  if (!p || !x0 || !out) return SPR_ERR_INVALID;
  Walker w;
  if (build(p, &w, err, errsz)) return SPR_ERR_INVALID;
  MapCtx c = {&w, 0};
  double x[SPR_ROCKER_NX], px[SPR_ROCKER_NX];
  memcpy(x, x0, sizeof x);
  sprStatus st = SPR_OK;
  for (int i = 0; i < warmup; i++) {
    if ((st = step_map(x, px, &c)) != SPR_OK) {
      snprintf(err, errsz, "rocker walker: the walk from the initial guess fails in step %d", i + 1);
      destroy(&w);
      return st;
    }
    memcpy(x, px, sizeof x);
  }
  sprFixedPointOptions o = spr_fixed_point_options_default();
  o.tol = tol;
  st = spr_fixed_point(step_map, &c, SPR_ROCKER_NX, x, &o, out, err, errsz);
  destroy(&w);
  return st;
}
