/* sprung — analysis/drop_any.c: drop any model and measure it (include/sprung/analysis/drop_any.h).
 * Uses only the public API. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sprung/analysis/drop_any.h"
#include "sprung/sprung.h"

sprDropAnyOptions spr_drop_any_options_default(void) {
  sprDropAnyOptions o;
  memset(&o, 0, sizeof o);
  o.duration = 2.0;
  o.integrator = -1;
  o.rest_window = 0.25;
  return o;
}

static sprStatus fail(char* err, size_t errsz, sprStatus st, const char* what) {
  if (err && errsz) snprintf(err, errsz, "%s", what);
  return st;
}

// one "impedance" actuator per moving joint, holding its initial value
static sprStatus add_hold(sprSpec* s, double kp, double kd, char* err, size_t errsz) {
  int n = 0;
  for (int j = 0; j < spr_spec_joint_count(s); j++) {
    const sprJointDef* J = spr_spec_joint(s, j);
    if (J->type == SPR_JOINT_FIXED) continue;
    char name[96];
    snprintf(name, sizeof name, "hold:%s", J->name);
    int a = spr_spec_add_actuator(s, "impedance", name, &j, 1);
    if (a == SPR_NONE || spr_spec_set_actuator_param(s, a, "kp", kp) != SPR_OK ||
        spr_spec_set_actuator_param(s, a, "kd", kd) != SPR_OK ||
        spr_spec_set_actuator_param(s, a, "theta_d", J->q0) != SPR_OK)
      return fail(err, errsz, SPR_ERR_INVALID, spr_spec_error(s));
    n++;
  }
  if (n == 0) return fail(err, errsz, SPR_ERR_INVALID, "hold: the model has no moving joint to hold");
  return SPR_OK;
}

sprStatus spr_drop_any(sprSpec* s, const sprDropAnyOptions* opt, sprDropAny* out, char* err, size_t errsz) {
  if (!s || !opt || !out) return fail(err, errsz, SPR_ERR_INVALID, "spr_drop_any: spec, options and result are needed");
  memset(out, 0, sizeof *out);
  char msg[SPR_ERROR_SIZE];
  if (!(opt->height >= 0) || !isfinite(opt->height)) {
    snprintf(msg, sizeof msg, "height %g m must be finite and >= 0 (above the ground)", opt->height);
    return fail(err, errsz, SPR_ERR_INVALID, msg);
  }
  if (!(opt->duration > 0) || !isfinite(opt->duration))
    return fail(err, errsz, SPR_ERR_INVALID, "duration must be a positive, finite time (s)");
  if (!(opt->dt >= 0) || !isfinite(opt->dt))
    return fail(err, errsz, SPR_ERR_INVALID, "dt must be >= 0 s (0: automatic)");
  if (!(opt->rest_window > 0)) return fail(err, errsz, SPR_ERR_INVALID, "rest_window must be > 0 s");
  if (opt->hold && (!(opt->hold_kp >= 0) || !isfinite(opt->hold_kp) || !(opt->hold_kd >= 0) || !isfinite(opt->hold_kd)))
    return fail(err, errsz, SPR_ERR_INVALID, "hold: kp must be > 0 (0: auto) and kd >= 0 (finite)");
  sprOptions so = spr_spec_options(s);
  if (opt->dt > 0) so.timestep = opt->dt;
  if (opt->integrator >= 0) so.integrator = (sprIntegrator)opt->integrator;
  if (spr_spec_set_options(s, &so) != SPR_OK) return fail(err, errsz, SPR_ERR_INVALID, spr_spec_error(s));
  double kp = opt->hold_kp, kd = opt->hold_kd;
  if (opt->hold && kp == 0) { // auto: from the model's mass
    sprModel* m0 = spr_compile(s, msg, sizeof msg);
    if (!m0) return fail(err, errsz, SPR_ERR_INVALID, msg);
    double mass = 0;
    for (int b = 0; b < m0->nbody; b++) mass += m0->body_mass[b];
    spr_model_free(m0);
    kp = 10 * mass;
    kd = 0.05 * kp;
  }
  sprStatus st = opt->hold ? add_hold(s, kp, kd, err, errsz) : SPR_OK;
  if (st != SPR_OK) return st;
  if (spr_spec_place(s, opt->height) != SPR_OK) return fail(err, errsz, SPR_ERR_INVALID, spr_spec_error(s));
  sprModel* m = spr_compile(s, msg, sizeof msg);
  if (!m) return fail(err, errsz, SPR_ERR_INVALID, msg);
  sprData* d = spr_data_new(m, msg, sizeof msg);
  if (d && m->ncontact == 0 && spr_model_geom_count(m) == 0) {
    // nothing can touch the ground: not a failure of the call, a robot that touches nothing
    for (int b = 0; b < m->nbody; b++) out->mass += m->body_mass[b];
    out->dt = m->opt.timestep;
    out->integrator = (int)m->opt.integrator;
    out->grf_rest = NAN;
    spr_data_free(d);
    spr_model_free(m);
    return SPR_OK;
  }
  sprDropAnalyzer* an = d ? spr_drop_analyzer_new(m, NULL, 0, msg, sizeof msg) : NULL;
  if (!an) {
    spr_data_free(d);
    spr_model_free(m);
    return fail(err, errsz, SPR_ERR_INVALID, msg);
  }
  for (int b = 0; b < m->nbody; b++) out->mass += m->body_mass[b];
  out->weight = out->mass * sqrt(m->opt.gravity[0] * m->opt.gravity[0] + m->opt.gravity[1] * m->opt.gravity[1] +
                                 m->opt.gravity[2] * m->opt.gravity[2]);
  out->dt = m->opt.timestep;
  out->integrator = (int)m->opt.integrator;
  double peak_body[SPR_DROP_ANY_MAXFEET];
  double* fzb = calloc((size_t)m->nbody + 1, sizeof(double)); // per body, reused every step
  if (!fzb) {
    spr_drop_analyzer_free(an);
    spr_data_free(d);
    spr_model_free(m);
    return fail(err, errsz, SPR_ERR_NOMEM, "out of memory");
  }
  int body_of[SPR_DROP_ANY_MAXFEET];
  const double t_end = opt->duration, t_rest = opt->duration - opt->rest_window;
  double rest_sum = 0, rest_time = 0, peak_energy = 0, worst = 0;
  sprEnergy e;
  spr_energy(m, d, &e);
  peak_energy = fabs(e.kinetic) + fabs(e.elastic) + fabs(e.gravity);
  spr_drop_analyzer_step(an, m, d);
  if (opt->hook && opt->hook(m, d, opt->user)) st = SPR_ERR_IO;
  while (st == SPR_OK && d->time < t_end - 0.5 * out->dt) {
    const double t0 = d->time;
    if ((st = spr_step(m, d)) != SPR_OK) {
      snprintf(msg, sizeof msg, "%s", d->error);
      break;
    }
    out->steps++;
    spr_drop_analyzer_step(an, m, d);
    double f[3];
    spr_ground_reaction(m, d, SPR_NONE, f, NULL);
    if (f[2] > 0) out->touched = 1;
    out->peak_grf = fmax(out->peak_grf, f[2]);
    if (d->time > t_rest) {
      const double w = d->time - fmax(t0, t_rest); // the step's share of the window
      rest_sum += w * f[2];
      rest_time += w;
    }
    if (out->touched) {
      // each body's vertical ground force in one pass over the contacts, summed in the order
      // spr_ground_reaction(m, d, body) sums them (the elements', then the link geoms' terrain
      // contacts), so each value is that call's to the bit
      memset(fzb, 0, (size_t)m->nbody * sizeof(double));
      for (int c = 0; c < m->ncontact; c++) fzb[m->con_body[c]] += d->con_force[3 * c + 2];
      for (int i = 0, n = spr_geom_contact_count(m, d); i < n; i++) {
        sprGeomContact gc;
        spr_geom_contact(m, d, i, &gc);
        if (gc.geom >= 0 && !gc.self) fzb[gc.body] += gc.force[2];
      }
    }
    for (int b = 0; out->touched && b < m->nbody; b++) {
      if (!(fzb[b] > 0)) continue;
      int k = 0;
      while (k < out->nfeet && body_of[k] != b) k++;
      if (k == out->nfeet) {
        if (k == SPR_DROP_ANY_MAXFEET) continue;
        body_of[k] = b;
        peak_body[k] = 0;
        out->nfeet++;
      }
      peak_body[k] = fmax(peak_body[k], fzb[b]);
    }
    spr_energy(m, d, &e);
    peak_energy = fmax(peak_energy, fabs(e.kinetic) + fabs(e.elastic) + fabs(e.gravity));
    worst = fmax(worst, fabs(e.residual));
    if (opt->hook && opt->hook(m, d, opt->user)) {
      st = SPR_ERR_IO;
      snprintf(msg, sizeof msg, "the step hook stopped the run at t = %.6g s", d->time);
    }
  }
  spr_drop_analyzer_finish(an, m, d, &out->drop);
  out->settled = out->drop.settled;
  out->grf_rest = rest_time > 0 ? rest_sum / rest_time : NAN;
  out->max_residual_rel = peak_energy > 0 ? worst / peak_energy : 0;
  // the feet by body id, so the order does not depend on which touched first
  for (int i = 1; i < out->nfeet; i++)
    for (int k = i; k > 0 && body_of[k - 1] > body_of[k]; k--) {
      int tb = body_of[k];
      body_of[k] = body_of[k - 1], body_of[k - 1] = tb;
      double tp = peak_body[k];
      peak_body[k] = peak_body[k - 1], peak_body[k - 1] = tp;
    }
  for (int k = 0; k < out->nfeet; k++) {
    snprintf(out->feet[k].name, sizeof out->feet[k].name, "%s", m->body_name[body_of[k]]);
    out->feet[k].peak_fz = peak_body[k];
  }
  free(fzb);
  spr_drop_analyzer_free(an);
  spr_data_free(d);
  spr_model_free(m);
  if (st != SPR_OK) return fail(err, errsz, st, msg);
  return SPR_OK;
}
