/* sprung — analysis/drop.c: the drop-test metrics of include/sprung/drop.h, computed online
 * from each step's data (no trace is stored). Uses only the public API. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sprung/analysis/drop.h"
#include "sprung/sprung.h"

enum { FALL, STANCE, LIFTING, FLIGHT };
enum { NSIG = 2 + 2 * SPR_DROP_MAXGROUP }; // peak signals: grf, grf_leg, joint[g], gearbox[g]

struct sprDropAnalyzer {
  int ngroup;
  char name[SPR_DROP_MAXGROUP][16];
  int ndof[SPR_DROP_MAXGROUP];
  int dof[SPR_DROP_MAXGROUP][2];
  int joint[SPR_DROP_MAXGROUP][2];
  int* gact;                           // the actuators on group g's joints: gact[gact_adr[g] ..]
  int gact_adr[SPR_DROP_MAXGROUP + 1]; // (found once: the peaks read them at every sample)
  double f_on;                         // contact threshold, N
  double t_chatter;                    // s
  double h_clear;                      // m, a flight must lift the lowest contact point this high
  double f_stance;                     // N, a stance must carry this much at some instant, else it is a tap
  sprDropBounce pending;               // the bounce a new stance ended, pushed once that stance is confirmed
  int have_pending;
  int phase;
  // the bounce being measured
  sprDropBounce cur;
  double t_lift; // tentative lift-off time
  double lift_apex, lift_clear;
  sprDropResult res;
  double t_still;        // time the CoM speed fell below the threshold, or -1
  double t_prev, f_prev; // the previous sample (t_prev < 0: none), for crossing times
  double h_prev;         // its lowest contact point's height, m
  // the peak signals of the last two samples (grf, grf_leg, then per group joint and gearbox
  // torque), for the parabolic refinement of a peak between samples; nsig_hist samples held
  double sig[2][NSIG], sig_t[2];
  int nsig_hist;
  int fed_grf, fed_tq; // whether the previous sample counted in cur's force / torque peaks
  int settled;
  int nfoot; // bodies that carry contacts
  int foot[8];
  // a model that touches through link geoms only: the vertices of its <collision> triangle sets
  // in their bodies' frames, whose lowest is the lowest contact point (NULL with contact elements)
  int nvert;
  double* vert;
  int* vbody;
};

static double grf_z(const sprModel* m, sprData* d) {
  double F[3];
  spr_ground_reaction(m, d, SPR_NONE, F, NULL);
  // along the ground normal
  return F[0] * m->ground.normal[0] + F[1] * m->ground.normal[1] + F[2] * m->ground.normal[2];
}

static double lowest_point(const sprDropAnalyzer* a, const sprModel* m, const sprData* d) {
  double h = INFINITY;
  for (int c = 0; c < m->ncontact; c++)
    if (-d->con_depth[c] < h) h = -d->con_depth[c];
  const double* n = m->ground.normal;
  for (int k = 0; k < a->nvert; k++) {
    const double *R = d->body_xrot + 9 * a->vbody[k], *x = d->body_xpos + 3 * a->vbody[k], *v = a->vert + 3 * k;
    double z = 0;
    for (int i = 0; i < 3; i++) z += n[i] * (x[i] + R[3 * i] * v[0] + R[3 * i + 1] * v[1] + R[3 * i + 2] * v[2]);
    if (z - m->ground.height < h) h = z - m->ground.height;
  }
  return h;
}

// the geoms-only case: every <collision> vertex of the bodies that carry link geoms, and those
// bodies as the feet (at most 8, by body id); 0, or -1 with a message
static int geom_points(sprDropAnalyzer* a, const sprModel* m, char* err, size_t errsz) {
  int total = 0;
  for (int i = 0; i < spr_model_collision_count(m); i++) {
    int b;
    sprMesh mesh;
    if (spr_model_collision(m, i, &b, &mesh) == SPR_OK) total += mesh.nvert;
  }
  if (total == 0 || !spr_model_has_geometry(m) || spr_model_geom_count(m) == 0) {
    if (err && errsz)
      snprintf(err, errsz, "drop analyzer: the model has no contacts (no contact elements, no link geoms)");
    return -1;
  }
  a->vert = malloc((size_t)total * 3 * sizeof(double));
  a->vbody = malloc((size_t)total * sizeof(int));
  if (!a->vert || !a->vbody) {
    if (err && errsz) snprintf(err, errsz, "drop analyzer: out of memory (%d collision vertices)", total);
    return -1;
  }
  for (int i = 0; i < spr_model_collision_count(m); i++) {
    int b;
    sprMesh mesh;
    if (spr_model_collision(m, i, &b, &mesh) != SPR_OK) continue;
    memcpy(a->vert + 3 * a->nvert, mesh.vert, (size_t)mesh.nvert * 3 * sizeof(double));
    for (int k = 0; k < mesh.nvert; k++) a->vbody[a->nvert + k] = b;
    a->nvert += mesh.nvert;
    int seen = 0;
    for (int k = 0; k < a->nfoot; k++) seen |= a->foot[k] == b;
    if (!seen && a->nfoot < 8) a->foot[a->nfoot++] = b;
  }
  return 0;
}

sprDropAnalyzer* spr_drop_analyzer_new(const sprModel* m, const sprJointGroup* groups, int ngroup, char* err,
                                       size_t errsz) {
  if (!m || ngroup < 0 || ngroup > SPR_DROP_MAXGROUP || (ngroup > 0 && !groups)) {
    if (err && errsz) snprintf(err, errsz, "drop analyzer: bad arguments (at most %d joint groups)", SPR_DROP_MAXGROUP);
    return NULL;
  }
  sprDropAnalyzer* a = calloc(1, sizeof *a);
  if (!a) return NULL;
  if (m->ncontact == 0 && geom_points(a, m, err, errsz)) {
    spr_drop_analyzer_free(a);
    return NULL;
  }
  a->ngroup = ngroup;
  for (int g = 0; g < ngroup; g++) {
    snprintf(a->name[g], sizeof a->name[g], "%s", groups[g].name ? groups[g].name : "");
    for (int k = 0; k < 2 && groups[g].joints[k]; k++) {
      int j = spr_joint_id(m, groups[g].joints[k]);
      if (j == SPR_NONE || m->jnt_nv[j] != 1) {
        if (err && errsz)
          snprintf(err, errsz, "drop analyzer: group '%s': no 1-DOF joint named '%s'", a->name[g], groups[g].joints[k]);
        spr_drop_analyzer_free(a);
        return NULL;
      }
      a->joint[g][a->ndof[g]] = j;
      a->dof[g][a->ndof[g]++] = m->jnt_dadr[j];
    }
  }
  a->gact = malloc(((size_t)ngroup * 2 * (size_t)m->nact + 1) * sizeof(int));
  if (!a->gact) {
    if (err && errsz) snprintf(err, errsz, "drop analyzer: out of memory");
    spr_drop_analyzer_free(a);
    return NULL;
  }
  for (int g = 0, n = 0; g < ngroup; g++) {
    a->gact_adr[g] = n;
    for (int k = 0; k < a->ndof[g]; k++)
      for (int i = 0; i < m->nact; i++) {
        int on = 0;
        for (int s = 0; s < m->act_njoint[i]; s++) on |= m->act_joint[SPR_ACT_MAXJOINT * i + s] == a->joint[g][k];
        if (on) a->gact[n++] = i;
      }
    a->gact_adr[g + 1] = n;
  }
  double g = sqrt(m->opt.gravity[0] * m->opt.gravity[0] + m->opt.gravity[1] * m->opt.gravity[1] +
                  m->opt.gravity[2] * m->opt.gravity[2]);
  a->f_on = fmax(0.05 * m->total_mass * g, 1e-6);
  sprDropCriteria dc = spr_drop_criteria_default();
  a->t_chatter = dc.min_flight;
  a->h_clear = dc.clearance;
  a->f_stance = 1.0 * m->total_mass * g;
  a->phase = FALL;
  a->t_still = -1;
  a->t_prev = -1;
  a->res.ngroup = ngroup;
  for (int k = 0; k < ngroup; k++) {
    memcpy(a->res.group[k], a->name[k], sizeof a->res.group[k]);
    a->res.peak_gearbox[k] = NAN;
    a->res.peak_joint[k] = 0;
  }
  a->res.z_com0 = NAN;
  a->res.t_first_touchdown = NAN;
  for (int c = 0; c < m->ncontact; c++) {
    int b = m->con_body[c], seen = 0;
    for (int k = 0; k < a->nfoot; k++) seen |= a->foot[k] == b;
    if (!seen && a->nfoot < 8) a->foot[a->nfoot++] = b;
  }
  return a;
}

void spr_drop_analyzer_free(sprDropAnalyzer* a) {
  if (!a) return;
  free(a->vert);
  free(a->vbody);
  free(a->gact);
  free(a);
}

sprDropCriteria spr_drop_criteria_default(void) {
  sprDropCriteria c = {2e-3, 10e-3};
  return c;
}

sprStatus spr_drop_analyzer_set_criteria(sprDropAnalyzer* a, const sprDropCriteria* c, char* err, size_t errsz) {
  const char* bad = !a || !c                                           ? "no analyzer or criteria"
                    : !(c->clearance >= 0 && isfinite(c->clearance))   ? "clearance must be a finite height >= 0 m"
                    : !(c->min_flight >= 0 && isfinite(c->min_flight)) ? "min_flight must be a finite time >= 0 s"
                                                                       : NULL;
  if (bad) {
    if (err && errsz)
      snprintf(err, errsz, "drop bounce criteria: %s (got clearance %g m, min_flight %g s)", bad,
               c ? c->clearance : NAN, c ? c->min_flight : NAN);
    return SPR_ERR_INVALID;
  }
  a->h_clear = c->clearance;
  a->t_chatter = c->min_flight;
  return SPR_OK;
}

int spr_drop_analyzer_settled(const sprDropAnalyzer* a) { return a ? a->settled : 0; }

int spr_drop_analyzer_bounces(const sprDropAnalyzer* a) { return a ? a->res.nbounce : 0; }

double spr_drop_analyzer_max_gearbox(const sprDropAnalyzer* a) {
  double mx = NAN;
  for (int g = 0; a && g < a->ngroup; g++)
    if (!isnan(a->res.peak_gearbox[g]) && !(mx >= a->res.peak_gearbox[g])) mx = a->res.peak_gearbox[g];
  return mx;
}

static void new_stance(sprDropAnalyzer* a, double t, double zc) {
  memset(&a->cur, 0, sizeof a->cur);
  a->cur.t_touchdown = t;
  a->cur.z_min = zc;
  for (int k = 0; k < a->ngroup; k++) {
    a->cur.peak_gearbox[k] = NAN;
    a->cur.peak_joint[k] = 0;
  }
}

static double fmax_nan(double a, double b) { return isnan(a) ? b : (isnan(b) ? a : fmax(a, b)); }

// raise bounce b's and the run's torque peaks to the group maxima sig (peak_signals' layout;
// NAN entries leave a peak as it is)
static void track_torques(sprDropAnalyzer* a, const double* sig, sprDropBounce* b) {
  for (int g = 0; g < a->ngroup; g++) {
    const double tj = sig[2 + g], tg = sig[2 + SPR_DROP_MAXGROUP + g];
    b->peak_joint[g] = fmax(b->peak_joint[g], tj);
    a->res.peak_joint[g] = fmax(a->res.peak_joint[g], tj);
    b->peak_gearbox[g] = fmax_nan(b->peak_gearbox[g], tg);
    a->res.peak_gearbox[g] = fmax_nan(a->res.peak_gearbox[g], tg);
  }
}

static void push_bounce(sprDropAnalyzer* a) {
  if (a->res.nbounce < SPR_DROP_MAXBOUNCE) a->res.bounce[a->res.nbounce++] = a->cur;
}

static void push_bounce_pending(sprDropAnalyzer* a) {
  if (a->res.nbounce < SPR_DROP_MAXBOUNCE) a->res.bounce[a->res.nbounce++] = a->pending;
  a->have_pending = 0;
}

// This instant's peak signals: total and one-leg GRF, and per group the largest joint torque and
// gearbox torque magnitudes (NAN: the group has no gearbox)
static void peak_signals(const sprDropAnalyzer* a, const sprData* d, double f, double fleg, double* sig) {
  sig[0] = f;
  sig[1] = fleg;
  for (int g = 0; g < a->ngroup; g++) {
    double tj = 0, tg = NAN;
    for (int k = 0; k < a->ndof[g]; k++) tj = fmax(tj, fabs(d->qfrc_actuator[a->dof[g][k]]));
    for (int n = a->gact_adr[g]; n < a->gact_adr[g + 1]; n++) {
      const double t = d->act[a->gact[n]].tau_gearbox;
      if (!isnan(t)) tg = fmax_nan(tg, fabs(t));
    }
    sig[2 + g] = tj;
    sig[2 + SPR_DROP_MAXGROUP + g] = tg;
  }
}

// The vertex of the parabola through three samples (t0, s0), (t1, s1), (t2, s2) whose middle one
// is the largest: a smooth peak between output times, exact to O(dt^3) where the sampled maximum
// is only O(dt^2), so the peaks do not depend on the output period. NAN if the middle sample is
// no local maximum. Equally spaced: s1 + (s0 - s2)^2 / (8 (2 s1 - s0 - s2)).
static double parabolic_peak(double t0, double s0, double t1, double s1, double t2, double s2) {
  const double h1 = t1 - t0, h2 = t2 - t1;
  if (!(s1 >= s0 && s1 > s2 && h1 > 0 && h2 > 0)) return NAN;
  const double d1 = (s1 - s0) / h1, d2 = (s2 - s1) / h2, c = (d2 - d1) / (h1 + h2), b = d1 + c * h1;
  if (!(c < 0)) return NAN;
  return s1 - b * b / (4 * c);
}

// raise the peaks the previous sample counted in to the refined values of a peak at that sample
static void refine_peaks(sprDropAnalyzer* a, double t, const double* now) {
  if (a->nsig_hist < 2) return;
  const double *s0 = a->sig[1], *s1 = a->sig[0];
  double r[NSIG];
  for (int i = 0; i < NSIG; i++)
    r[i] = isnan(s1[i]) ? NAN : parabolic_peak(a->sig_t[1], s0[i], a->sig_t[0], s1[i], t, now[i]);
  // fmax ignores a NAN argument: no refined peak leaves the value as it is
  a->res.peak_grf = fmax(a->res.peak_grf, r[0]);
  a->res.peak_grf_leg = fmax(a->res.peak_grf_leg, r[1]);
  if (a->fed_grf) {
    a->cur.peak_grf = fmax(a->cur.peak_grf, r[0]);
    a->cur.peak_grf_leg = fmax(a->cur.peak_grf_leg, r[1]);
  }
  if (a->fed_tq) track_torques(a, r, &a->cur);
}

void spr_drop_analyzer_step(sprDropAnalyzer* a, const sprModel* m, sprData* d) {
  if (!a || !m || !d) return;
  double com[3], vcom[3];
  spr_com(m, d, com, vcom);
  const double t = d->time, zc = com[2], f = grf_z(m, d);
  double fleg = 0;
  for (int k = 0; k < a->nfoot; k++) {
    double F[3];
    spr_ground_reaction(m, d, a->foot[k], F, NULL);
    fleg = fmax(fleg, F[0] * m->ground.normal[0] + F[1] * m->ground.normal[1] + F[2] * m->ground.normal[2]);
  }
  if (isnan(a->res.z_com0)) a->res.z_com0 = zc;
  a->res.peak_grf = fmax(a->res.peak_grf, f);
  a->res.peak_grf_leg = fmax(a->res.peak_grf_leg, fleg);
  a->res.t_end = t;
  const int touching = f > a->f_on;
  const double h = lowest_point(a, m, d);
  // touchdown and lift-off times: where the force crosses the threshold, interpolated linearly
  // between this sample and the previous one (an O(dt^2) time, so a coarse output period, as an
  // adaptive integrator's, times the phases as well as a fine one). The force has a kink where
  // the first contact touches or the last one releases, and the threshold (5 % of the weight)
  // lies just beside it: when one of the two samples carries no force, the kink's time is where
  // the lowest point (smooth through it) crosses the ground, and the line runs from there
  double tc = t;
  if (a->t_prev >= 0 && touching != (a->f_prev > a->f_on) && f != a->f_prev) {
    const double dt = t - a->t_prev;
    tc = a->t_prev + dt * (a->f_on - a->f_prev) / (f - a->f_prev);
    if (touching && a->f_prev == 0 && a->h_prev > 0 && h <= 0) {
      const double t_on = a->t_prev + dt * a->h_prev / (a->h_prev - h);
      tc = t_on + (t - t_on) * a->f_on / f;
    } else if (!touching && f == 0 && a->h_prev <= 0 && h > 0) {
      const double t_off = a->t_prev + dt * -a->h_prev / (h - a->h_prev);
      tc = a->t_prev + (t_off - a->t_prev) * (a->f_prev - a->f_on) / a->f_prev;
    }
  }
  a->t_prev = t;
  a->f_prev = f;
  a->h_prev = h;
  double sig[NSIG];
  peak_signals(a, d, f, fleg, sig);
  refine_peaks(a, t, sig);
  memcpy(a->sig[1], a->sig[0], sizeof sig);
  memcpy(a->sig[0], sig, sizeof sig);
  a->sig_t[1] = a->sig_t[0];
  a->sig_t[0] = t;
  if (a->nsig_hist < 2) a->nsig_hist++;

  switch (a->phase) {
    case FALL:
      if (touching) {
        a->res.t_first_touchdown = tc;
        new_stance(a, tc, zc);
        a->phase = STANCE;
      }
      break;
    case STANCE:
      if (!touching) {
        a->phase = LIFTING;
        a->t_lift = tc;
        a->lift_apex = zc;
        a->lift_clear = lowest_point(a, m, d);
      }
      break;
    case LIFTING:
      if (touching) {
        a->phase = STANCE; // chatter: the stance goes on
      } else if (t - a->t_lift >= a->t_chatter && !(a->have_pending && a->cur.peak_grf < a->f_stance)) {
        a->cur.t_liftoff = a->t_lift;
        a->cur.z_apex = a->lift_apex;
        a->cur.ground_clearance = a->lift_clear;
        a->phase = FLIGHT;
      } else {
        a->lift_apex = fmax(a->lift_apex, zc);
        a->lift_clear = fmax(a->lift_clear, lowest_point(a, m, d));
      }
      break;
    case FLIGHT:
      if (touching) {
        if (a->cur.ground_clearance < a->h_clear) {
          // the feet never cleared the ground: chatter, the stance goes on
          a->cur.z_apex = 0;
          a->phase = STANCE;
          break;
        }
        // the bounce is complete if this stance turns out to carry the robot
        a->cur.t_next = tc;
        a->pending = a->cur;
        a->have_pending = 1;
        new_stance(a, tc, zc);
        a->phase = STANCE;
      }
      break;
  }
  if (a->have_pending && a->phase == LIFTING && t - a->t_lift >= a->t_chatter && a->cur.peak_grf < a->f_stance) {
    // a tap: one foot touched during the flight; the flight goes on
    a->cur = a->pending;
    a->have_pending = 0;
    a->phase = FLIGHT;
  }
  if (a->have_pending && f >= a->f_stance) { push_bounce_pending(a); }
  a->fed_grf = a->phase == STANCE || a->phase == LIFTING;
  a->fed_tq = a->fed_grf || a->phase == FLIGHT;
  if (a->phase == STANCE || a->phase == LIFTING) {
    a->cur.peak_grf = fmax(a->cur.peak_grf, f);
    a->cur.peak_grf_leg = fmax(a->cur.peak_grf_leg, fleg);
    a->cur.z_min = fmin(a->cur.z_min, zc);
    track_torques(a, sig, &a->cur);
  } else if (a->phase == FLIGHT) {
    a->cur.z_apex = fmax(a->cur.z_apex, zc);
    a->cur.ground_clearance = fmax(a->cur.ground_clearance, lowest_point(a, m, d));
    track_torques(a, sig, &a->cur);
  }

  // settling: the CoM slower than 5 mm/s for 0.2 s after the first touchdown
  double speed = sqrt(vcom[0] * vcom[0] + vcom[1] * vcom[1] + vcom[2] * vcom[2]);
  if (a->phase == STANCE && speed < 5e-3) {
    if (a->t_still < 0) a->t_still = t;
    if (t - a->t_still >= 0.2) a->settled = 1;
  } else {
    a->t_still = -1;
  }
}

void spr_drop_analyzer_finish(sprDropAnalyzer* a, const sprModel* m, sprData* d, sprDropResult* out) {
  if (!a || !out) return;
  double com[3];
  spr_com(m, d, com, NULL);
  if (a->have_pending) push_bounce_pending(a); // the run ended in the stance after a bounce
  if (a->phase == FLIGHT && a->cur.ground_clearance >= a->h_clear) {
    a->cur.t_next = d->time;
    push_bounce(a);
  }
  sprDropResult* r = &a->res;
  r->z_rest = com[2];
  r->settled = a->settled;
  double z_prev = r->z_com0;
  for (int i = 0; i < r->nbounce; i++) {
    sprDropBounce* b = &r->bounce[i];
    double stance = b->t_liftoff - b->t_touchdown;
    b->flight_time = b->t_next - b->t_liftoff;
    b->duty_factor = stance / (stance + b->flight_time);
    b->hopping_height = b->z_apex - b->z_min;
    b->energy_restitution = (b->z_apex - r->z_rest) / (z_prev - r->z_rest);
    z_prev = b->z_apex;
  }
  r->max_gearbox = NAN;
  for (int g = 0; g < r->ngroup; g++) r->max_gearbox = fmax_nan(r->max_gearbox, r->peak_gearbox[g]);
  *out = *r;
}
