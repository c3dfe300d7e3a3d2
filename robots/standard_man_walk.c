/* sprung — robots/standard_man_walk.c: a walking or running run of the standard man (standard_man.h) and
 * seed 001's metrics, computed online from each step's data. Uses only the public API.
 *
 * Definitions (docs/guide/robots.md, "Metrics"):
 *   touchdown   a foot's normal force (heel + toe) rises above 2 % of the body weight after the
 *               foot has carried less than 1 N for at least 30 ms (shorter lifts are chatter)
 *   at impact   within impact_window (50 ms) after a touchdown, on the touching-down leg's
 *               joints; touchdowns before `skip` (one gait cycle: the start) are not counted
 *   torque      the force the joint's drive applies: qfrc_prescribed in motion input,
 *               qfrc_applied in torque input; power = torque x joint angular velocity
 *   heel        the foot's contact spheres behind the ankle joint (foot-frame x < 0); heel_peak
 *               the largest force they carry, heel_share their part of both feet's impulse
 *   support     double support: both feet carry more than 2 % of the body weight; flight: neither
 *   the state of step n is measured with the torque that drives step n. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sprung/sprung.h"
#include "sprung/robots/standard_man.h"

#define DEG (M_PI / 180.0)

sprWalkOptions spr_walk_options_default(void) {
  sprWalkOptions o;
  memset(&o, 0, sizeof o);
  o.duration = 10.0;
  o.fall_height = NAN;
  o.impact_window = 0.05;
  o.skip = -1;
  o.drift_limit = 5 * DEG;
  return o;
}

void spr_walk_torques_free(sprWalkTorques* t) {
  if (!t) return;
  free(t->tau);
  t->tau = NULL;
  t->n = 0;
}

static double wall_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct {
  int on;       // in contact
  double t_off; // when the force last fell below 1 N
  double t_td;  // touchdown being measured, or -1
  double pk_tau[3], pk_pow[3];
  double pk_grf; // the foot's largest normal force in the window, N
} Foot;

// zero-phase low-pass of one column of an (n x stride) table: a 2nd-order Butterworth run
// forward then backward (no lag, |H| = 1 / (1 + (f/fc)^4)), each pass started at rest on its
// first sample
static void lowpass(double* x, long n, int stride, double fc, double dt) {
  const double K = tan(M_PI * fc * dt), q = sqrt(2.0), nrm = 1 / (1 + q * K + K * K);
  const double b0 = K * K * nrm, b1 = 2 * b0, b2 = b0, a1 = 2 * (K * K - 1) * nrm, a2 = (1 - q * K + K * K) * nrm;
  for (int pass = 0; pass < 2; pass++) {
    double x1 = x[pass ? (n - 1) * stride : 0], x2 = x1, y1 = x1, y2 = x1;
    for (long i = 0; i < n; i++) {
      const long ii = pass ? n - 1 - i : i;
      const double xi = x[ii * stride], y = b0 * xi + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
      x2 = x1;
      x1 = xi;
      y2 = y1;
      y1 = y;
      x[ii * stride] = y;
    }
  }
}

static void finish_impact(Foot* f, double skip, sprWalkResult* r) {
  if (f->t_td >= skip) {
    for (int k = 0; k < 3; k++) {
      r->impact_torque[k] = fmax(r->impact_torque[k], f->pk_tau[k]);
      r->impact_power[k] = fmax(r->impact_power[k], f->pk_pow[k]);
      r->impact_torque_mean[k] += f->pk_tau[k];
      r->impact_power_mean[k] += f->pk_pow[k];
    }
    r->impact_grf = fmax(r->impact_grf, f->pk_grf);
    r->nimpact++;
  }
  f->t_td = -1;
}

// a step hook asked to stop (sprStepHook): the run ends there, and not as a success
static sprStatus hook_stopped(const sprData* d, char* err, size_t errsz) {
  snprintf(err, errsz, "stopped by the step hook at t = %.6g s", d->time);
  return SPR_ERR_IO;
}

sprStatus spr_standard_man_walk(const sprStandardManParams* p, const sprWalkOptions* opt, sprWalkResult* out, char* err,
                                size_t errsz) {
  if (!p || !out) {
    snprintf(err, errsz, "spr_standard_man_walk: NULL parameters or result");
    return SPR_ERR_INVALID;
  }
  sprWalkOptions o = opt ? *opt : spr_walk_options_default();
  memset(out, 0, sizeof *out);
  if (!(o.duration > 0) || o.duration > 600) {
    snprintf(err, errsz, "duration must be in (0, 600] s (got %g s)", o.duration);
    return SPR_ERR_INVALID;
  }
  if (!(o.impact_window > 0) || !(o.drift_limit > 0)) {
    snprintf(err, errsz, "impact window and drift limit must be positive");
    return SPR_ERR_INVALID;
  }
  // torque input without a recording: record one in motion input first
  sprWalkTorques own = {0, 0, NULL};
  if (p->drive == SPR_SM_TORQUE && p->torque_mode != SPR_SM_TORQUE_FEEDBACK && !o.replay) {
    sprStandardManParams pm = *p;
    pm.drive = SPR_SM_MOTION;
    sprWalkOptions om = o;
    om.record = &own;
    om.replay = NULL;
    om.hook = NULL;
    sprWalkResult rm;
    sprStatus st = spr_standard_man_walk(&pm, &om, &rm, err, errsz);
    if (st != SPR_OK) {
      spr_walk_torques_free(&own);
      return st;
    }
    o.replay = &own;
  }

  sprStatus st = SPR_OK;
  double* ff = NULL;   // torque input's filtered feed-forward
  double* bias = NULL; // feedback: the bias forces (nv)
  sprSpec* s = spr_spec_new();
  sprStandardMan* sm = s ? spr_standard_man_build(s, p, err, errsz) : NULL;
  if (sm && o.terrain && spr_spec_load_terrain(s, o.terrain) != SPR_OK) {
    snprintf(err, errsz, "%s", spr_spec_error(s));
    spr_standard_man_free(sm);
    sm = NULL;
  }
  sprModel* m = sm ? spr_compile(s, err, errsz) : NULL;
  spr_spec_free(s);
  sprData* d = m ? spr_data_new(m, err, errsz) : NULL;
  if (!d) {
    st = SPR_ERR_INVALID;
    goto done;
  }
  const double dt = m->opt.timestep, T = spr_gait_profile_period(spr_standard_man_profile(sm));
  const double BW = m->total_mass * fabs(m->opt.gravity[2]);
  const double skip = o.skip < 0 ? T : o.skip;
  const double fall = isnan(o.fall_height) ? 0.6 * spr_standard_man_standing_height(sm) : o.fall_height;
  const int torque = p->drive == SPR_SM_TORQUE;
  const int pd = torque && p->torque_mode == SPR_SM_TORQUE_PD;
  const int fbk = torque && p->torque_mode == SPR_SM_TORQUE_FEEDBACK;
  if (torque && !fbk && !o.replay) {
    snprintf(err, errsz, "torque input (%s) needs the torques to replay", spr_sm_torque_mode_name(p->torque_mode));
    st = SPR_ERR_INVALID;
    goto done;
  }
  if (fbk && !(bias = malloc((size_t)m->nv * sizeof(double)))) {
    snprintf(err, errsz, "out of memory");
    st = SPR_ERR_NOMEM;
    goto done;
  }
  // feedback: the load term's causal first-order low-pass, y += a (x - y)
  const double fb_a = fbk && p->ff_harmonics > 0 ? dt / (T / (2 * M_PI * p->ff_harmonics) + dt) : 1;
  double load[2][3] = {{0}};
  // feedback's stance law (SPR_SM_TORQUE_FEEDBACK; docs/guide/robots.md, "The stance law"): for
  // an absorption time t_a after each touchdown the leg is a spring-damper along its hip-ankle
  // axis, with the quarter period t_a on the body's mass and twice-critical damping. t_a is 1.5 x
  // the profile's foot strike to the knee's first flexion peak (the human leg's own yield).
  double ctl_td[2] = {-1, -1}, ctl_off[2] = {-1, -1};
  int ctl_on[2] = {0, 0};
  double ta = 0, kv = 0, cv = 0, l1 = 0, l2 = 0;
  if (fbk) {
    double qk, dk, ddk, prev = -INFINITY;
    ta = 0.15 * T; // no flexion peak in the first half cycle (a user table): 15 % of the stride
    for (int i = 0; i <= 500; i++) {
      spr_gait_profile_eval(spr_standard_man_profile(sm), SPR_GAIT_KNEE, 0.5 * i / 500, &qk, &dk, &ddk);
      if (i > 0 && qk < prev) {
        ta = 0.5 * (i - 1) / 500 * T;
        break;
      }
      prev = qk;
    }
    ta *= 1.5;
    const double w0 = M_PI / (2 * ta);
    kv = m->total_mass * w0 * w0;
    cv = 2 * 2.0 * sqrt(kv * m->total_mass);
    l1 = spr_standard_man_segment(sm, 1).length;
    l2 = spr_standard_man_segment(sm, 2).length;
  }
  // PD mode's feed-forward: the recording low-passed at ff_harmonics stride harmonics
  if (pd && p->ff_harmonics > 0 && o.replay->n > 0) {
    if (!(ff = malloc((size_t)o.replay->n * 6 * sizeof(double)))) {
      snprintf(err, errsz, "out of memory");
      st = SPR_ERR_NOMEM;
      goto done;
    }
    memcpy(ff, o.replay->tau, (size_t)o.replay->n * 6 * sizeof(double));
    const double fc = p->ff_harmonics / T;
    if (!(fc * dt < 0.25)) {
      snprintf(err, errsz,
               "the feed-forward cutoff %g Hz (%g harmonics of the %g s stride) is not below a quarter of the "
               "step rate %g Hz",
               fc, p->ff_harmonics, T, 1 / dt);
      st = SPR_ERR_INVALID;
      goto done;
    }
    for (int c = 0; c < 6; c++) lowpass(ff + c, o.replay->n, 6, fc, dt);
  }
  const double* tau_ff = ff ? ff : o.replay ? o.replay->tau : NULL;
  if (torque && !fbk && fabs(o.replay->dt - dt) > 1e-12 * dt) {
    snprintf(err, errsz, "the torques to replay were recorded with dt = %g s, the model steps with %g s", o.replay->dt,
             dt);
    st = SPR_ERR_INVALID;
    goto done;
  }
  // indices
  // each foot's contact spheres (all on its body) and which of them are behind the ankle (heel)
  enum { MAXC = 32 };
  int dof[2][3], qa[2][3], jid[2][3], kq[2] = {-1, -1}, ka[2] = {-1, -1}, con[2][MAXC], ncon[2] = {0, 0}, heel[2][MAXC];
  for (int side = 0; side < 2; side++) {
    for (int k = 0; k < 3; k++) {
      int j = spr_joint_id(m, spr_standard_man_joint(side, k));
      jid[side][k] = j;
      dof[side][k] = m->jnt_dadr[j];
      qa[side][k] = m->jnt_qadr[j];
    }
    if (p->compliance != SPR_SM_NONE && isfinite(p->stiffness)) {
      char kn[32];
      snprintf(kn, sizeof kn, "K1_%s_%s", spr_sm_joint_name(p->compliance), side ? "l" : "r");
      int j = spr_joint_id(m, kn);
      kq[side] = m->jnt_qadr[j];
      ka[side] = spr_actuator_id(m, kn);
    }
    int fb = spr_body_id(m, side ? "foot_l" : "foot_r");
    for (int c = 0; c < m->ncontact; c++)
      if (m->con_body[c] == fb && ncon[side] < MAXC) {
        heel[side][ncon[side]] = m->con_pos[3 * c] < 0;
        con[side][ncon[side]++] = c;
      }
    if (ncon[side] < 2) {
      snprintf(err, errsz, "the %s foot has %d contact spheres (at least 2 expected)", side ? "left" : "right",
               ncon[side]);
      st = SPR_ERR_INVALID;
      goto done;
    }
  }
  const int rz = spr_coord_id(m, "wall_z");
  // compared as a double first: a tiny automatic step must not overflow the count
  if (!(o.duration > 0) || !(o.duration / dt <= 1e9)) {
    snprintf(err, errsz, "%g s at a time step of %g s would take %.3g steps (at most 1e9): use a larger time step",
             o.duration, dt, o.duration / dt);
    st = SPR_ERR_INVALID;
    goto done;
  }
  const long nsteps = (long)ceil(o.duration / dt - 1e-9);
  if (o.record) {
    o.record->dt = dt;
    o.record->n = 0;
    o.record->tau = malloc((size_t)nsteps * 6 * sizeof(double));
    if (!o.record->tau) {
      snprintf(err, errsz, "out of memory");
      st = SPR_ERR_NOMEM;
      goto done;
    }
  }
  out->dt = dt;
  for (int k = 0; k < 3; k++) out->drift_rms[k] = out->drift_max[k] = torque ? 0 : NAN;
  out->t_drift = NAN;
  out->defl_min = INFINITY;
  out->defl_max = -INFINITY;
  out->hip_height_min = INFINITY;
  out->vcom_min = INFINITY;
  out->vcom_max = -INFINITY;
  Foot foot[2];
  memset(foot, 0, sizeof foot);
  for (int side = 0; side < 2; side++) {
    foot[side].t_td = -1;
    foot[side].t_off = -1;
  }
  double com[3], x0, x_skip = NAN, t_skip = NAN, defl_ss = 0, hip_sum = 0, imp_heel = 0, imp_all = 0;
  long nmeas = 0, ndrift = 0, ndouble = 0, nflight = 0;
  if ((st = spr_forward(m, d)) != SPR_OK) {
    snprintf(err, errsz, "%s", d->error);
    goto done;
  }
  // the first evaluation already set the initial contact state
  for (int side = 0; side < 2; side++) {
    double F = 0;
    for (int c = 0; c < ncon[side]; c++) F += d->con_fn[con[side][c]];
    foot[side].on = F > 1.0;
  }
  spr_com(m, d, com, NULL);
  x0 = com[0];
  if (o.hook && o.hook(m, d, o.user)) {
    st = hook_stopped(d, err, errsz);
    goto done;
  }
  const double t0w = wall_now();
  long n = 0;
  for (; n < nsteps; n++) {
    if (fbk) {
      // the leg's measured load: the distal weight (bias rows) less the moment of the foot's
      // contact forces of the last evaluation about each joint (a one-step-old sensor reading)
      if ((st = spr_bias_forces(m, d, bias)) != SPR_OK) {
        snprintf(err, errsz, "%s", d->error);
        goto done;
      }
      const double t = d->time;
      // touchdowns, from each foot's contact force of the last evaluation
      for (int side = 0; side < 2; side++) {
        double F = 0;
        for (int c = 0; c < ncon[side]; c++) F += d->con_fn[con[side][c]];
        if (ctl_on[side] && F < 1.0) {
          ctl_on[side] = 0;
          ctl_off[side] = t;
        } else if (!ctl_on[side] && F > 0.02 * BW) {
          ctl_on[side] = 1;
          if (t - ctl_off[side] >= 0.03) ctl_td[side] = t; // the metrics' touchdown rule
        }
      }
      for (int side = 0; side < 2; side++) {
        double ref[3][3], tl[3];
        for (int k = 0; k < 3; k++) {
          const int j = jid[side][k], pb = m->body_parent[j];
          const double *R = d->body_xrot + 9 * pb, *jp = m->jnt_pos + 3 * j, *jr = m->jnt_rot + 9 * j,
                       *ax = m->jnt_axis + 3 * j;
          double anc[3], aj[3], a[3];
          for (int r = 0; r < 3; r++) {
            anc[r] = d->body_xpos[3 * pb + r] + R[3 * r] * jp[0] + R[3 * r + 1] * jp[1] + R[3 * r + 2] * jp[2];
            aj[r] = jr[3 * r] * ax[0] + jr[3 * r + 1] * ax[1] + jr[3 * r + 2] * ax[2];
          }
          for (int r = 0; r < 3; r++) a[r] = R[3 * r] * aj[0] + R[3 * r + 1] * aj[1] + R[3 * r + 2] * aj[2];
          double x = bias[dof[side][k]];
          for (int c = 0; c < ncon[side]; c++) {
            const double *cp = d->con_point + 3 * con[side][c], *F = d->con_force + 3 * con[side][c];
            const double r0 = cp[0] - anc[0], r1 = cp[1] - anc[1], r2 = cp[2] - anc[2];
            x -= a[0] * (r1 * F[2] - r2 * F[1]) + a[1] * (r2 * F[0] - r0 * F[2]) + a[2] * (r0 * F[1] - r1 * F[0]);
          }
          load[side][k] = n == 0 ? x : load[side][k] + fb_a * (x - load[side][k]);
          spr_standard_man_reference(sm, side, k, t, ref[k]);
          tl[k] = load[side][k] + p->pd_kp[k] * (ref[k][0] - d->q[qa[side][k]]) +
                  p->pd_kd[k] * (ref[k][1] - d->qd[dof[side][k]]);
        }
        // the stance law, weight w: 1 for t_a after the touchdown, then a half-cosine back to
        // the joint PD over another t_a
        const double u = ctl_td[side] >= 0 ? (t - ctl_td[side]) / ta : INFINITY;
        const double w = u < 1 ? 1 : u < 2 ? 0.5 * (1 + cos(M_PI * (u - 1))) : 0;
        if (w > 0) {
          // the leg in polar coordinates (the trunk cannot pitch): length L(knee) hip to ankle and
          // angle alpha = hip - psi(knee) of the hip-ankle line. The hip's PD holds alpha, so
          // tau_h is the moment about the hip; the knee adds the axial force, the spring-damper
          // about the profile's length plus the load term's axial part (tau_k = c tau_h + J F);
          // the ankle holds the sole's pitch (hip - knee + ankle), not its joint angle, so it
          // does not stiffen the leg's length through a flat foot
          const double qh = d->q[qa[side][0]], qhd = d->qd[dof[side][0]];
          const double th = d->q[qa[side][1]], thd = d->qd[dof[side][1]], thr = ref[1][0], thrd = ref[1][1];
          const double L = sqrt(l1 * l1 + l2 * l2 + 2 * l1 * l2 * cos(th)), J = -l1 * l2 * sin(th) / L;
          const double Lr = sqrt(l1 * l1 + l2 * l2 + 2 * l1 * l2 * cos(thr)), Jr = -l1 * l2 * sin(thr) / Lr;
          const double psi = atan2(l2 * sin(th), l1 + l2 * cos(th)), dpsi = l2 * (l2 + l1 * cos(th)) / (L * L);
          const double psir = atan2(l2 * sin(thr), l1 + l2 * cos(thr)), dpsir = l2 * (l2 + l1 * cos(thr)) / (Lr * Lr);
          const double ea = (ref[0][0] - psir) - (qh - psi), ead = (ref[0][1] - dpsir * thrd) - (qhd - dpsi * thd);
          const double tau_h = load[side][0] + p->pd_kp[0] * ea + p->pd_kd[0] * ead;
          const double Fv = kv * (Lr - L) + cv * (Jr * thrd - J * thd);
          const double c = -dpsi;
          const double tk = c * tau_h + J * Fv + (load[side][1] - c * load[side][0]);
          double ep = (ref[0][0] - ref[1][0] + ref[2][0]) - (qh - th + d->q[qa[side][2]]);
          double epd = (ref[0][1] - ref[1][1] + ref[2][1]) - (qhd - thd + d->qd[dof[side][2]]);
          const double tau_a = load[side][2] + p->pd_kp[2] * ep + p->pd_kd[2] * epd;
          tl[0] = (1 - w) * tl[0] + w * tau_h;
          tl[1] = (1 - w) * tl[1] + w * tk;
          tl[2] = (1 - w) * tl[2] + w * tau_a;
        }
        for (int k = 0; k < 3; k++) d->qfrc_applied[dof[side][k]] = tl[k];
      }
      if ((st = spr_forward(m, d)) != SPR_OK) {
        snprintf(err, errsz, "%s", d->error);
        goto done;
      }
    } else if (torque) {
      if (n >= o.replay->n) {
        snprintf(out->message, sizeof out->message, "the recorded torques end at t = %.4g s", d->time);
        break;
      }
      // the feed-forward torques, and in PD mode a low-gain PD about the profile
      for (int side = 0; side < 2; side++)
        for (int k = 0; k < 3; k++) {
          double tau = tau_ff[6 * n + 3 * side + k];
          if (pd) {
            double ref[3];
            spr_standard_man_reference(sm, side, k, d->time, ref);
            tau += p->pd_kp[k] * (ref[0] - d->q[qa[side][k]]) + p->pd_kd[k] * (ref[1] - d->qd[dof[side][k]]);
          }
          d->qfrc_applied[dof[side][k]] = tau;
        }
      if ((st = spr_forward(m, d)) != SPR_OK) {
        snprintf(err, errsz, "%s", d->error);
        goto done;
      }
    }
    // ---- measure the state of step n with the torque that drives it
    const double t = d->time;
    const int counted = t >= skip;
    if (counted && isnan(t_skip)) {
      spr_com(m, d, com, NULL);
      x_skip = com[0];
      t_skip = t;
    }
    double tau[2][3];
    for (int side = 0; side < 2; side++)
      for (int k = 0; k < 3; k++) {
        int v = dof[side][k];
        tau[side][k] = torque ? d->qfrc_applied[v] : d->qfrc_prescribed[v];
        if (o.record) o.record->tau[6 * n + 3 * side + k] = tau[side][k];
        double pw = fabs(tau[side][k] * d->qd[v]);
        if (counted) {
          out->peak_torque[k] = fmax(out->peak_torque[k], fabs(tau[side][k]));
          out->peak_power[k] = fmax(out->peak_power[k], pw);
          if (tau[side][k] * d->qd[v] > 0) out->work_positive += tau[side][k] * d->qd[v] * dt;
        }
        double ref[3];
        spr_standard_man_reference(sm, side, k, t, ref);
        double e = fabs(d->q[qa[side][k]] - ref[0]);
        if (torque) {
          out->drift_max[k] = fmax(out->drift_max[k], e);
          out->drift_rms[k] += e * e;
          if (e > o.drift_limit && isnan(out->t_drift)) out->t_drift = t;
        } else {
          out->tracking_angle = fmax(out->tracking_angle, e);
        }
      }
    if (torque) ndrift++;
    if (!torque) out->tracking_error = fmax(out->tracking_error, d->prescribed_residual);
    if (o.record) o.record->n = n + 1;
    // feet: touchdowns and impact windows; slip of loaded contact points; heel load; support
    int loaded = 0;
    for (int side = 0; side < 2; side++) {
      Foot* f = &foot[side];
      double F = 0, Fh = 0;
      for (int c = 0; c < ncon[side]; c++) {
        F += d->con_fn[con[side][c]];
        if (heel[side][c]) Fh += d->con_fn[con[side][c]];
      }
      if (counted) {
        out->heel_peak = fmax(out->heel_peak, Fh);
        imp_heel += Fh * dt;
        imp_all += F * dt;
        loaded += F > 0.02 * BW;
      }
      if (f->on && F < 1.0) {
        f->on = 0;
        f->t_off = t;
      } else if (!f->on && F > 0.02 * BW) {
        f->on = 1;
        if (f->t_off >= 0 && t - f->t_off >= 0.03) {
          if (f->t_td >= 0) finish_impact(f, skip, out);
          f->t_td = t;
          for (int k = 0; k < 3; k++) f->pk_tau[k] = f->pk_pow[k] = 0;
          f->pk_grf = 0;
        }
      }
      if (f->t_td >= 0) {
        if (t - f->t_td <= o.impact_window) {
          f->pk_grf = fmax(f->pk_grf, F);
          for (int k = 0; k < 3; k++) {
            f->pk_tau[k] = fmax(f->pk_tau[k], fabs(tau[side][k]));
            f->pk_pow[k] = fmax(f->pk_pow[k], fabs(tau[side][k] * d->qd[dof[side][k]]));
          }
        } else {
          finish_impact(f, skip, out);
        }
      }
      // a foot's slip speed: its loaded points' sliding speeds weighted by their normal forces (a
      // flat foot sliding as a whole slides once, whatever the number of points)
      if (counted && F >= 10.0) {
        double sv = 0;
        for (int c = 0; c < ncon[side]; c++) {
          int ci = con[side][c];
          double v[3], arm[3] = {0, 0, -m->con_radius[ci]};
          int b = m->con_body[ci];
          spr_point_state(m, d, b, m->con_pos + 3 * ci, NULL, v);
          const double* om = d->body_omega + 3 * b;
          sv += d->con_fn[ci] * fabs(v[0] + om[1] * arm[2] - om[2] * arm[1]);
        }
        out->slip_distance += sv / F * dt;
      }
      if (counted && kq[side] >= 0) {
        double e = d->q[kq[side]];
        out->defl_min = fmin(out->defl_min, e);
        out->defl_max = fmax(out->defl_max, e);
        defl_ss += e * e;
        if (ka[side] >= 0) out->spring_force_max = fmax(out->spring_force_max, d->act[ka[side]].tau[0]);
      }
    }
    if (counted) {
      ndouble += loaded == 2;
      nflight += loaded == 0;
      double vc[3];
      spr_com(m, d, com, vc);
      out->vcom_min = fmin(out->vcom_min, vc[0]);
      out->vcom_max = fmax(out->vcom_max, vc[0]);
    }
    double hz = d->q[rz];
    if (counted) {
      out->hip_height_min = fmin(out->hip_height_min, hz);
      hip_sum += hz;
      nmeas++;
    }
    if (hz < fall) {
      out->fell = 1;
      snprintf(out->message, sizeof out->message,
               "the robot fell at t = %.3f s: its hips dropped below %.3f m above the ground%s", t, fall,
               isnan(o.fall_height) ? " (0.6 x the standing hip height)" : "");
      break;
    }
    // ---- step
    if ((st = spr_step(m, d)) != SPR_OK) {
      snprintf(err, errsz, "%s", d->error);
      goto done;
    }
    if (o.hook && o.hook(m, d, o.user)) {
      st = hook_stopped(d, err, errsz);
      goto done;
    }
  }
  out->wall_seconds = wall_now() - t0w;
  out->steps = n;
  out->us_per_step = n > 0 ? 1e6 * out->wall_seconds / (double)n : 0;
  for (int side = 0; side < 2; side++)
    if (foot[side].t_td >= 0 && d->time - foot[side].t_td >= o.impact_window) finish_impact(&foot[side], skip, out);
  out->t_end = d->time;
  spr_com(m, d, com, NULL);
  out->distance = com[0] - x0;
  out->mean_speed = out->t_end > 0 ? out->distance / out->t_end : 0;
  out->steady_speed = !isnan(t_skip) && out->t_end > t_skip ? (com[0] - x_skip) / (out->t_end - t_skip) : NAN;
  out->hip_height_mean = nmeas ? hip_sum / (double)nmeas : NAN;
  out->heel_share = imp_all > 0 ? imp_heel / imp_all : 0;
  out->double_support = nmeas ? (double)ndouble / (double)nmeas : NAN;
  out->flight = nmeas ? (double)nflight / (double)nmeas : NAN;
  if (nmeas == 0) out->hip_height_min = out->vcom_min = out->vcom_max = NAN;
  for (int k = 0; k < 3; k++) {
    if (out->nimpact) {
      out->impact_torque_mean[k] /= out->nimpact;
      out->impact_power_mean[k] /= out->nimpact;
    }
    if (torque) out->drift_rms[k] = ndrift ? sqrt(out->drift_rms[k] / (2.0 * (double)ndrift)) : 0;
  }
  if (kq[0] >= 0 && nmeas) {
    out->defl_rms = sqrt(defl_ss / (2.0 * (double)nmeas));
  } else {
    out->defl_min = out->defl_max = out->defl_rms = 0;
  }
  spr_energy(m, d, &out->energy);
done:
  free(ff);
  free(bias);
  spr_data_free(d);
  spr_model_free(m);
  spr_standard_man_free(sm);
  spr_walk_torques_free(&own);
  if (st != SPR_OK && o.record) spr_walk_torques_free(o.record);
  return st;
}
