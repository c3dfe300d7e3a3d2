/* sprung — robots/report.c: drop and walk metrics as JSON (include/sprung/robots/report.h). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sprung/robots/report.h"

// a writer that counts what it could not store, so the caller learns the size it needs
typedef struct {
  char* buf;
  size_t n, len;
} Out;

static void put(Out* o, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
static void put(Out* o, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  size_t room = o->len < o->n ? o->n - o->len : 0;
  int k = vsnprintf(room ? o->buf + o->len : NULL, room, fmt, ap);
  va_end(ap);
  if (k > 0) o->len += (size_t)k;
}

static void num(Out* o, double v) {
  if (!isfinite(v)) {
    put(o, "null");
    return;
  }
  char t[32];
  for (int p = 6; p <= 17; p++) {
    snprintf(t, sizeof t, "%.*g", p, v);
    if (strtod(t, NULL) == v) break;
  }
  put(o, "%s", t);
}

static void key_num(Out* o, const char* sep, const char* key, double v) {
  put(o, "%s\"%s\":", sep, key);
  num(o, v);
}

static void str(Out* o, const char* s) {
  put(o, "\"");
  for (; s && *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\') put(o, "\\%c", c);
    else if (c < 0x20) put(o, "\\u%04x", c);
    else put(o, "%c", c);
  }
  put(o, "\"");
}

static const char* const kJoints[3] = {"hip", "knee", "ankle"};

// {"ankle":..,"knee":..,"hip":..}: the drop's groups are hip, knee, ankle; printed distal first
static void groups(Out* o, const char* key, const double* v) {
  put(o, ",\"%s\":{", key);
  for (int j = 2; j >= 0; j--) key_num(o, j < 2 ? "," : "", kJoints[j], v[j]);
  put(o, "}");
}

size_t spr_drop_json(const sprBioBipedParams* p, const sprDropResult* r, double critical, char* buf, size_t n) {
  Out o = {buf, n, 0};
  if (buf && n) buf[0] = 0;
  put(&o, "{\"variant\":");
  str(&o, spr_biobiped_variant_name(p->variant));
  key_num(&o, ",", "height", p->height);
  key_num(&o, ",", "stiffness_scale", p->stiffness_scale);
  put(&o, ",\"tendon_set\":%d,\"posture\":", p->tendon_set);
  str(&o, spr_biobiped_posture_name(p->posture));
  put(&o, ",\"stiction\":");
  str(&o, spr_biobiped_stiction_name(p->stiction));
  put(&o, ",\"sole_points\":%d,\"segments\":", p->sole_points);
  str(&o, spr_biobiped_segments_name(p->segments));
  key_num(&o, ",", "bsea_ratio", p->bsea_ratio);
  // the actuation losses the run used (all 1 / 0: lossless)
  put(&o, ",\"losses\":{");
  key_num(&o, "", "eta", p->gear_eta);
  key_num(&o, ",", "eta_back", p->gear_eta_back);
  key_num(&o, ",", "tau_c", p->gear_tau_c);
  key_num(&o, ",", "tendon_c", p->tendon_c);
  key_num(&o, ",", "tendon_mu", p->tendon_mu);
  key_num(&o, ",", "tendon_wrap", p->tendon_wrap);
  put(&o, "},\"bounces\":[");
  for (int i = 0; i < r->nbounce; i++) {
    const sprDropBounce* b = &r->bounce[i];
    put(&o, "%s{", i ? "," : "");
    key_num(&o, "", "energy_restitution", b->energy_restitution);
    key_num(&o, ",", "hopping_height", b->hopping_height);
    key_num(&o, ",", "ground_clearance", b->ground_clearance);
    key_num(&o, ",", "duty_factor", b->duty_factor);
    key_num(&o, ",", "flight_time", b->flight_time);
    key_num(&o, ",", "peak_grf", b->peak_grf);
    key_num(&o, ",", "peak_grf_leg", b->peak_grf_leg);
    groups(&o, "tau_gearbox", b->peak_gearbox);
    groups(&o, "tau_joint", b->peak_joint);
    put(&o, "}");
  }
  put(&o, "]");
  groups(&o, "peak_gearbox", r->peak_gearbox);
  groups(&o, "peak_joint", r->peak_joint);
  key_num(&o, ",", "peak_grf", r->peak_grf);
  key_num(&o, ",", "peak_grf_leg", r->peak_grf_leg);
  put(&o, ",\"over_rated\":%s,\"over_limit\":%s,\"settled\":%s", r->max_gearbox > p->rated ? "true" : "false",
      r->max_gearbox > p->limit ? "true" : "false", r->settled ? "true" : "false");
  key_num(&o, ",", "t_end", r->t_end);
  key_num(&o, ",", "z_rest", r->z_rest);
  if (!isnan(critical)) key_num(&o, ",", "critical_height", critical);
  put(&o, "}");
  return o.len;
}

static void triple(Out* o, const char* key, const double* v) {
  put(o, "\"%s\":{", key);
  for (int k = 0; k < 3; k++) key_num(o, k ? "," : "", kJoints[k], v[k]);
  put(o, "},");
}

size_t spr_walk_json(const sprStandardManParams* p, const sprWalkResult* r, char* buf, size_t n) {
  Out o = {buf, n, 0};
  if (buf && n) buf[0] = 0;
  put(&o, "{\"gait\":\"%s\",\"model\":\"%s\",\"mode\":\"%s\",\"compliance\":\"%s\",", spr_gait_name(p->gait),
      p->model == SPR_SM_MODEL_II ? "II" : "I", p->drive == SPR_SM_TORQUE ? "torque" : "motion",
      spr_sm_joint_name(p->compliance));
  key_num(&o, "", "stiffness", p->stiffness);
  key_num(&o, ",", "damping", p->damping);
  // the choices seed 001 leaves open: K1's travel and sides, the joint stops and damping, and
  // torque input's mode and gains
  key_num(&o, ",", "k1_travel", spr_sm_k1_travel(p));
  put(&o, ",\"k1_one_sided\":%s", p->k1_one_sided ? "true" : "false");
  put(&o, ",\"joint_stops\":%s", p->joint_stops ? "true" : "false");
  key_num(&o, ",", "stop_margin", p->stop_margin);
  key_num(&o, ",", "joint_damping", p->joint_damping);
  if (p->drive == SPR_SM_TORQUE) {
    put(&o, ",\"torque_mode\":\"%s\",", spr_sm_torque_mode_name(p->torque_mode));
    triple(&o, "pd_kp", p->pd_kp);
    triple(&o, "pd_kd", p->pd_kd);
    key_num(&o, "", "ff_harmonics", p->ff_harmonics);
  }
  key_num(&o, ",", "dt", r->dt);
  key_num(&o, ",", "t_end", r->t_end);
  put(&o, ",\"fell\":%s,\"message\":", r->fell ? "true" : "false");
  str(&o, r->message);
  key_num(&o, ",", "mean_speed", r->mean_speed);
  key_num(&o, ",", "steady_speed", isnan(r->steady_speed) ? 0 : r->steady_speed);
  key_num(&o, ",", "distance", r->distance);
  key_num(&o, ",", "hip_height_mean", isnan(r->hip_height_mean) ? 0 : r->hip_height_mean);
  key_num(&o, ",", "hip_height_min", isnan(r->hip_height_min) ? 0 : r->hip_height_min);
  put(&o, ",\"impacts\":%d,", r->nimpact);
  triple(&o, "impact_torque", r->impact_torque);
  triple(&o, "impact_power", r->impact_power);
  triple(&o, "impact_torque_mean", r->impact_torque_mean);
  triple(&o, "impact_power_mean", r->impact_power_mean);
  triple(&o, "peak_torque", r->peak_torque);
  triple(&o, "peak_power", r->peak_power);
  key_num(&o, "", "work_positive", r->work_positive);
  put(&o, ",\"deflection\":{");
  key_num(&o, "", "min", r->defl_min);
  key_num(&o, ",", "max", r->defl_max);
  key_num(&o, ",", "rms", r->defl_rms);
  put(&o, "}");
  key_num(&o, ",", "spring_force_max", r->spring_force_max);
  key_num(&o, ",", "slip_distance", r->slip_distance);
  put(&o, ",");
  if (p->drive == SPR_SM_MOTION) {
    key_num(&o, "", "tracking_error", r->tracking_error);
    key_num(&o, ",", "tracking_angle", r->tracking_angle);
    put(&o, ",");
  } else {
    triple(&o, "drift_rms", r->drift_rms);
    triple(&o, "drift_max", r->drift_max);
    key_num(&o, "", "t_drift", r->t_drift);
    put(&o, ",");
  }
  const sprEnergy* e = &r->energy;
  put(&o, "\"energy\":{");
  key_num(&o, "", "kinetic", e->kinetic);
  key_num(&o, ",", "gravity", e->gravity);
  key_num(&o, ",", "elastic", e->elastic);
  key_num(&o, ",", "work_in", e->work_in);
  key_num(&o, ",", "dissipated", e->dissipated);
  key_num(&o, ",", "dissipated_ground", e->dissipated_ground);
  key_num(&o, ",", "dissipated_actuator", e->dissipated_actuator);
  key_num(&o, ",", "residual", e->residual);
  put(&o, "}");
  put(&o, ",\"foot\":\"%s\"", spr_sm_foot_name(p->foot));
  if (p->foot == SPR_SM_FOOT_ARC) {
    key_num(&o, ",", "foot_radius", p->foot_radius);
    put(&o, ",\"foot_spheres\":%d", p->foot_spheres);
  }
  key_num(&o, ",", "pelvis_tilt", p->pelvis_tilt);
  key_num(&o, ",", "heel_peak", r->heel_peak);
  key_num(&o, ",", "heel_share", r->heel_share);
  key_num(&o, ",", "double_support", isnan(r->double_support) ? 0 : r->double_support);
  key_num(&o, ",", "flight", isnan(r->flight) ? 0 : r->flight);
  key_num(&o, ",", "impact_grf", r->impact_grf);
  key_num(&o, ",", "vcom_min", r->vcom_min);
  key_num(&o, ",", "vcom_max", r->vcom_max);
  key_num(&o, ",", "us_per_step", r->us_per_step);
  put(&o, ",\"steps\":%ld}", r->steps);
  return o.len;
}
