/* sprung — engine/events.c: guards and event location (include/sprung/events.h).
 *
 * A step of length h is taken from the saved start state; if a guard crossed, the crossing is
 * located on the step length tau in (0, h]: the state after a step of length tau from the start
 * is a smooth function of tau (for RK4 a polynomial in tau per coordinate), so modified regula
 * falsi (Illinois) on g(tau) converges superlinearly. Each trial restores the start state and
 * steps again; nothing is allocated (the start state lives in the data's sprHybrid). When
 * several guards cross within the step, the earliest crossing wins. */
#include <math.h>
#include <string.h>

#include "hybrid.h"

static sprHybrid* hyb(const sprData* d) { return d && d->priv ? d->priv->hyb : NULL; }

int spr_guard_add(sprData* d, const char* name, sprGuardFn fn, void* user, sprCrossing direction) {
  sprHybrid* H = hyb(d);
  if (!H || !fn || direction < -1 || direction > 1) return SPR_NONE;
  for (int i = 0; i < SPR_MAX_GUARDS; i++) {
    sprGuard* g = &H->guard[i];
    if (g->used) continue;
    memset(g, 0, sizeof *g);
    g->used = g->enabled = 1;
    snprintf(g->name, sizeof g->name, "%s", name ? name : "");
    g->fn = fn;
    g->user = user;
    g->dir = (int)direction;
    return i;
  }
  return SPR_NONE;
}

sprStatus spr_guard_enable(sprData* d, int i, int on) {
  sprHybrid* H = hyb(d);
  if (!H || i < 0 || i >= SPR_MAX_GUARDS || !H->guard[i].used)
    return SPR__FAIL(d, SPR_ERR_INVALID, "spr_guard_enable: %s", !H ? "data is NULL" : "no guard has this id");
  H->guard[i].enabled = on != 0;
  return SPR_OK;
}

void spr_guard_clear(sprData* d) {
  sprHybrid* H = hyb(d);
  if (H) memset(H->guard, 0, sizeof H->guard);
}

double spr_guard_value(const sprModel* m, sprData* d, int i) {
  sprHybrid* H = hyb(d);
  if (!m || !H || i < 0 || i >= SPR_MAX_GUARDS || !H->guard[i].used) {
    SPR__FAIL(d, SPR_ERR_INVALID, "spr_guard_value: %s", !m || !H ? "model or data is NULL" : "no guard has this id");
    return NAN;
  }
  if (spr__ensure(m, d) != SPR_OK) return NAN; // the evaluation's message is in d->error
  return H->guard[i].fn(m, d, H->guard[i].user);
}

sprStatus spr_event_set_tolerance(sprData* d, double tol) {
  sprHybrid* H = hyb(d);
  if (!H || !(tol > 0) || !isfinite(tol))
    return SPR__FAIL(d, SPR_ERR_INVALID, "spr_event_set_tolerance: %s",
                     !H ? "data is NULL" : "tol must be finite and > 0 (s)");
  H->event_tol = tol;
  return SPR_OK;
}

// ---------------------------------------------------------------- the start state

static void save(const sprModel* m, sprData* d, sprHybrid* H) {
  H->time0 = d->time;
  memcpy(H->q0, d->q, (size_t)m->nq * sizeof(double));
  memcpy(H->qd0, d->qd, (size_t)m->nv * sizeof(double));
  memcpy(H->x0, d->x, (size_t)m->nx * sizeof(double));
  memcpy(H->xd0, d->xd, (size_t)m->nx * sizeof(double));
  memcpy(H->s0, d->s, (size_t)m->ns * sizeof(double));
  // the stick-slip anchors, then the slip velocities of the last mode update
  memcpy(H->anchor0, d->priv->con_anchor, 3 * (size_t)m->ncontact * sizeof(double));
  memcpy(H->anchor0 + 3 * m->ncontact, d->priv->con_vt, 3 * (size_t)m->ncontact * sizeof(double));
  memcpy(H->mode0, d->con_mode, (size_t)m->ncontact * sizeof(int));
  memcpy(H->quad0, d->priv->quad, sizeof H->quad0);
}

// the state after a step of length tau from the saved start
static sprStatus advance(const sprModel* m, sprData* d, sprHybrid* H, double tau) {
  d->time = H->time0;
  memcpy(d->q, H->q0, (size_t)m->nq * sizeof(double));
  memcpy(d->qd, H->qd0, (size_t)m->nv * sizeof(double));
  memcpy(d->x, H->x0, (size_t)m->nx * sizeof(double));
  memcpy(d->xd, H->xd0, (size_t)m->nx * sizeof(double));
  memcpy(d->s, H->s0, (size_t)m->ns * sizeof(double));
  memcpy(d->priv->con_anchor, H->anchor0, 3 * (size_t)m->ncontact * sizeof(double));
  memcpy(d->priv->con_vt, H->anchor0 + 3 * m->ncontact, 3 * (size_t)m->ncontact * sizeof(double));
  memcpy(d->con_mode, H->mode0, (size_t)m->ncontact * sizeof(int));
  memcpy(d->priv->quad, H->quad0, sizeof H->quad0);
  // evaluate without contact transitions: they were applied when the start state was reached
  sprStatus st = spr__evaluate(m, d, 0);
  if (st != SPR_OK) return st;
  return spr__step_h(m, d, tau);
}

static int after_side(int dir, double g) {
  if (dir < 0) return g <= 0;
  if (dir > 0) return g >= 0;
  return 0; // (ANY is resolved to a direction per crossing)
}

// the direction a crossing from g0 to g1 has for a guard, 0 if it did not cross
static int crossing(int dir, double g0, double g1) {
  if (!isfinite(g0) || !isfinite(g1)) return 0;
  if (dir <= 0 && g0 > 0 && g1 <= 0) return -1;
  if (dir >= 0 && g0 < 0 && g1 >= 0) return 1;
  return 0;
}

static double guard_eval(const sprModel* m, sprData* d, const sprGuard* g) { return g->fn(m, d, g->user); }

// Locate the crossing of guard k on (0, hi], given g(0) = fa (before) and g(hi) = fb (after).
// Leaves the data at the returned tau (after side); *width = final bracket width.
static sprStatus locate(const sprModel* m, sprData* d, sprHybrid* H, int k, int dir, double hi, double fa, double fb,
                        double* tau, double* width, int* iters, double* at) {
  const sprGuard* g = &H->guard[k];
  const double tol = H->event_tol;
  double a = 0, b = hi;
  int side = 0, n = 0;
  double w3 = b - a;
  while (b - a > tol && n < 200) {
    double x;
    if (n % 3 == 2 && (b - a) > 0.5 * w3) {
      x = 0.5 * (a + b); // the bracket did not halve in three trials: bisect
    } else {
      x = (a * fb - b * fa) / (fb - fa);
      if (!(x > a && x < b)) x = 0.5 * (a + b);
    }
    if (n % 3 == 2) w3 = b - a;
    // keep trials inside, so the bracket always shrinks
    const double guard_w = 0.25 * tol;
    if (x - a < guard_w) x = a + fmin(guard_w, 0.5 * (b - a));
    if (b - x < guard_w) x = b - fmin(guard_w, 0.5 * (b - a));
    sprStatus st = advance(m, d, H, x);
    if (st != SPR_OK) return st;
    *at = x;
    n++;
    const double fx = guard_eval(m, d, g);
    if (after_side(dir, fx)) {
      b = x;
      fb = fx;
      if (side == 1) fa *= 0.5;
      side = 1;
    } else {
      a = x;
      fa = fx;
      if (side == -1) fb *= 0.5;
      side = -1;
    }
  }
  if (*at != b) {
    sprStatus st = advance(m, d, H, b);
    if (st != SPR_OK) return st;
    *at = b;
    n++;
  }
  *tau = b;
  *width = b - a;
  *iters += n;
  return SPR_OK;
}

sprStatus spr_step_event(const sprModel* m, sprData* d, double h, sprEvent* ev) {
  if (ev) {
    memset(ev, 0, sizeof *ev);
    ev->guard = SPR_NONE;
    ev->name = "";
  }
  sprHybrid* H = hyb(d);
  if (!m || !H) return SPR__FAIL(d, SPR_ERR_INVALID, "spr_step_event: model or data is NULL");
  if (!isfinite(h)) return SPR__FAIL(d, SPR_ERR_INVALID, "spr_step_event: step h = %g s is not a finite number", h);
  if (!(h > 0)) h = m->opt.timestep;
  sprStatus st = spr__ensure(m, d);
  if (st != SPR_OK) return st;
  int any = 0;
  for (int i = 0; i < SPR_MAX_GUARDS; i++) any |= H->guard[i].used && H->guard[i].enabled;
  if (!any) {
    st = spr__step_h(m, d, h);
    if (ev) ev->time = d->time;
    return st;
  }
  save(m, d, H);
  for (int i = 0; i < SPR_MAX_GUARDS; i++)
    H->g0[i] = H->guard[i].used && H->guard[i].enabled ? guard_eval(m, d, &H->guard[i]) : NAN;
  st = spr__step_h(m, d, h);
  if (st != SPR_OK) return st;
  double at = h;
  // which guards crossed within the step
  int k = SPR_NONE, kdir = 0;
  double best = INFINITY;
  for (int i = 0; i < SPR_MAX_GUARDS; i++) {
    H->g1[i] = H->guard[i].used && H->guard[i].enabled ? guard_eval(m, d, &H->guard[i]) : NAN;
    int c = crossing(H->guard[i].dir, H->g0[i], H->g1[i]);
    if (!c) continue;
    double est = h * H->g0[i] / (H->g0[i] - H->g1[i]); // linear estimate of the crossing
    if (est < best) {
      best = est;
      k = i;
      kdir = c;
    }
  }
  if (k == SPR_NONE) {
    if (ev) ev->time = d->time;
    return SPR_OK;
  }
  double hi = h, fb = H->g1[k], tau = h, width = 0;
  int iters = 0;
  unsigned fired = 0;
  for (int round = 0; round < SPR_MAX_GUARDS + 1; round++) {
    st = locate(m, d, H, k, kdir, hi, H->g0[k], fb, &tau, &width, &iters, &at);
    if (st != SPR_OK) return st;
    fired = 1u << k;
    // other guards that crossed by tau: simultaneous (within the bracket) or earlier
    unsigned others = 0;
    for (int i = 0; i < SPR_MAX_GUARDS; i++) {
      if (i == k || !H->guard[i].used || !H->guard[i].enabled) continue;
      if (crossing(H->guard[i].dir, H->g0[i], guard_eval(m, d, &H->guard[i]))) others |= 1u << i;
    }
    if (!others) break;
    const double lo = tau - width;
    int j = SPR_NONE, jdir = 0;
    double gj = 0;
    if (lo > 0) {
      if ((st = advance(m, d, H, lo)) != SPR_OK) return st;
      at = lo;
      iters++;
      best = INFINITY;
      for (int i = 0; i < SPR_MAX_GUARDS; i++) {
        if (!(others & (1u << i))) continue;
        double gi = guard_eval(m, d, &H->guard[i]);
        int c = crossing(H->guard[i].dir, H->g0[i], gi);
        if (!c) continue;
        double est = lo * H->g0[i] / (H->g0[i] - gi);
        if (est < best) {
          best = est;
          j = i;
          jdir = c;
          gj = gi;
        }
      }
    }
    if (j == SPR_NONE) { // every other crossing lies within k's final bracket: simultaneous
      fired |= others;
      if (at != tau) {
        if ((st = advance(m, d, H, tau)) != SPR_OK) return st;
        at = tau;
        iters++;
      }
      break;
    }
    k = j; // an earlier crossing: locate it below k's bracket
    kdir = jdir;
    hi = lo;
    fb = gj;
  }
  if (ev) {
    ev->guard = k;
    ev->name = H->guard[k].name;
    ev->fired = fired;
    ev->time = d->time;
    ev->value = guard_eval(m, d, &H->guard[k]);
    ev->bracket = width;
    ev->iterations = iters;
  }
  return SPR_OK;
}

int spr_event_fired(const sprEvent* ev, int guard) {
  return ev && guard >= 0 && guard < SPR_MAX_GUARDS && ev->guard != SPR_NONE && (ev->fired & (1u << guard)) != 0;
}

sprStatus spr_run_until(const sprModel* m, sprData* d, double t_end, sprEvent* ev) {
  if (ev) {
    memset(ev, 0, sizeof *ev);
    ev->guard = SPR_NONE;
    ev->name = "";
  }
  if (!m || !d) return SPR__FAIL(d, SPR_ERR_INVALID, "spr_run_until: model or data is NULL");
  if (!isfinite(t_end))
    return SPR__FAIL(d, SPR_ERR_INVALID, "spr_run_until: end time %g s is not a finite number", t_end);
  const double h = m->opt.timestep;
  while (d->time < t_end) {
    double left = t_end - d->time;
    if (left <= 1e-12 * fmax(1.0, fabs(t_end))) break;
    // land exactly on t_end; avoid a sliver of a last step
    double step = left < 1.5 * h ? (left <= h ? left : 0.5 * left) : h;
    sprEvent e;
    sprStatus st = spr_step_event(m, d, step, &e);
    if (ev) *ev = e;
    if (st != SPR_OK) return st;
    if (e.guard != SPR_NONE) return SPR_OK;
  }
  return SPR_OK;
}
