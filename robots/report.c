/* sprung — robots/report.c: drop and walk metrics as JSON (include/sprung/robots/report.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sprung/robots/report.h"

#include "json_out.h"

static const char* const kJoints[3] = {"hip", "knee", "ankle"};

// {"ankle":..,"knee":..,"hip":..}: the drop's groups are hip, knee, ankle; printed distal first
static void groups(cJSON* o, const char* key, const double* v) {
  cJSON* g = sj_add_obj(o, key);
  for (int j = 2; j >= 0; j--) sj_add_num(g, kJoints[j], v[j]);
}

// the document printed into buf (snprintf's contract) and freed
static size_t finish(cJSON* o, char* buf, size_t n) {
  size_t len = sj_snprint(o, 0, buf, n);
  cJSON_Delete(o);
  return len;
}

size_t spr_drop_json(const sprBioBipedParams* p, const sprDropResult* r, double critical, char* buf, size_t n) {
  cJSON* o = cJSON_CreateObject();
  sj_add_str(o, "variant", spr_biobiped_variant_name(p->variant));
  sj_add_num(o, "height", p->height);
  sj_add_num(o, "stiffness_scale", p->stiffness_scale);
  sj_add_int(o, "tendon_set", p->tendon_set);
  sj_add_str(o, "posture", spr_biobiped_posture_name(p->posture));
  sj_add_str(o, "stiction", spr_biobiped_stiction_name(p->stiction));
  sj_add_int(o, "sole_points", p->sole_points);
  sj_add_str(o, "segments", spr_biobiped_segments_name(p->segments));
  sj_add_num(o, "bsea_ratio", p->bsea_ratio);
  sj_add_str(o, "backend", spr_backend_name(p->backend));
  // the actuation losses the run used (all 1 / 0: lossless)
  cJSON* l = sj_add_obj(o, "losses");
  sj_add_num(l, "eta", p->gear_eta);
  sj_add_num(l, "eta_back", p->gear_eta_back);
  sj_add_num(l, "tau_c", p->gear_tau_c);
  sj_add_num(l, "tendon_c", p->tendon_c);
  sj_add_num(l, "tendon_mu", p->tendon_mu);
  sj_add_num(l, "tendon_wrap", p->tendon_wrap);
  cJSON* bs = sj_add_arr(o, "bounces");
  for (int i = 0; i < r->nbounce; i++) {
    const sprDropBounce* b = &r->bounce[i];
    cJSON* e = sj_add_obj(bs, NULL);
    sj_add_num(e, "energy_restitution", b->energy_restitution);
    sj_add_num(e, "hopping_height", b->hopping_height);
    sj_add_num(e, "ground_clearance", b->ground_clearance);
    sj_add_num(e, "duty_factor", b->duty_factor);
    sj_add_num(e, "flight_time", b->flight_time);
    sj_add_num(e, "peak_grf", b->peak_grf);
    sj_add_num(e, "peak_grf_leg", b->peak_grf_leg);
    groups(e, "tau_gearbox", b->peak_gearbox);
    groups(e, "tau_joint", b->peak_joint);
  }
  groups(o, "peak_gearbox", r->peak_gearbox);
  groups(o, "peak_joint", r->peak_joint);
  sj_add_num(o, "peak_grf", r->peak_grf);
  sj_add_num(o, "peak_grf_leg", r->peak_grf_leg);
  sj_add_bool(o, "over_rated", r->max_gearbox > p->rated);
  sj_add_bool(o, "over_limit", r->max_gearbox > p->limit);
  sj_add_bool(o, "settled", r->settled);
  sj_add_num(o, "t_end", r->t_end);
  sj_add_num(o, "z_rest", r->z_rest);
  if (!isnan(critical)) sj_add_num(o, "critical_height", critical);
  return finish(o, buf, n);
}

static void triple(cJSON* o, const char* key, const double* v) {
  cJSON* t = sj_add_obj(o, key);
  for (int k = 0; k < 3; k++) sj_add_num(t, kJoints[k], v[k]);
}

// NAN (not measured: no steady phase, no stance, ...) reads 0 in the walk's JSON
static double or0(double v) { return isnan(v) ? 0 : v; }

size_t spr_walk_json(const sprStandardManParams* p, const sprWalkResult* r, char* buf, size_t n) {
  cJSON* o = cJSON_CreateObject();
  sj_add_str(o, "gait", spr_gait_name(p->gait));
  sj_add_str(o, "model", p->model == SPR_SM_MODEL_II ? "II" : "I");
  sj_add_str(o, "mode", p->drive == SPR_SM_TORQUE ? "torque" : "motion");
  sj_add_str(o, "compliance", spr_sm_joint_name(p->compliance));
  sj_add_num(o, "stiffness", p->stiffness);
  sj_add_num(o, "damping", p->damping);
  // the choices seed 001 leaves open: K1's travel and sides, the joint stops and damping, and
  // torque input's mode and gains
  sj_add_num(o, "k1_travel", spr_sm_k1_travel(p));
  sj_add_bool(o, "k1_one_sided", p->k1_one_sided);
  sj_add_bool(o, "joint_stops", p->joint_stops);
  sj_add_num(o, "stop_margin", p->stop_margin);
  sj_add_num(o, "joint_damping", p->joint_damping);
  if (p->drive == SPR_SM_TORQUE) {
    sj_add_str(o, "torque_mode", spr_sm_torque_mode_name(p->torque_mode));
    triple(o, "pd_kp", p->pd_kp);
    triple(o, "pd_kd", p->pd_kd);
    sj_add_num(o, "ff_harmonics", p->ff_harmonics);
  }
  sj_add_str(o, "backend", spr_backend_name(p->backend));
  sj_add_num(o, "dt", r->dt);
  sj_add_num(o, "t_end", r->t_end);
  sj_add_bool(o, "fell", r->fell);
  sj_add_str(o, "message", r->message);
  sj_add_num(o, "mean_speed", r->mean_speed);
  sj_add_num(o, "steady_speed", or0(r->steady_speed));
  sj_add_num(o, "distance", r->distance);
  sj_add_num(o, "hip_height_mean", or0(r->hip_height_mean));
  sj_add_num(o, "hip_height_min", or0(r->hip_height_min));
  sj_add_int(o, "impacts", r->nimpact);
  triple(o, "impact_torque", r->impact_torque);
  triple(o, "impact_power", r->impact_power);
  triple(o, "impact_torque_mean", r->impact_torque_mean);
  triple(o, "impact_power_mean", r->impact_power_mean);
  triple(o, "peak_torque", r->peak_torque);
  triple(o, "peak_power", r->peak_power);
  sj_add_num(o, "work_positive", r->work_positive);
  cJSON* d = sj_add_obj(o, "deflection");
  sj_add_num(d, "min", r->defl_min);
  sj_add_num(d, "max", r->defl_max);
  sj_add_num(d, "rms", r->defl_rms);
  sj_add_num(o, "spring_force_max", r->spring_force_max);
  sj_add_num(o, "slip_distance", r->slip_distance);
  if (p->drive == SPR_SM_MOTION) {
    sj_add_num(o, "tracking_error", r->tracking_error);
    sj_add_num(o, "tracking_angle", r->tracking_angle);
  } else {
    triple(o, "drift_rms", r->drift_rms);
    triple(o, "drift_max", r->drift_max);
    sj_add_num(o, "t_drift", r->t_drift);
  }
  const sprEnergy* e = &r->energy;
  cJSON* en = sj_add_obj(o, "energy");
  sj_add_num(en, "kinetic", e->kinetic);
  sj_add_num(en, "gravity", e->gravity);
  sj_add_num(en, "elastic", e->elastic);
  sj_add_num(en, "work_in", e->work_in);
  sj_add_num(en, "dissipated", e->dissipated);
  sj_add_num(en, "dissipated_ground", e->dissipated_ground);
  sj_add_num(en, "dissipated_actuator", e->dissipated_actuator);
  sj_add_num(en, "residual", e->residual);
  sj_add_str(o, "foot", spr_sm_foot_name(p->foot));
  if (p->foot == SPR_SM_FOOT_ARC) {
    sj_add_num(o, "foot_radius", p->foot_radius);
    sj_add_int(o, "foot_spheres", p->foot_spheres);
  }
  sj_add_num(o, "pelvis_tilt", p->pelvis_tilt);
  sj_add_num(o, "heel_peak", r->heel_peak);
  sj_add_num(o, "heel_share", r->heel_share);
  sj_add_num(o, "double_support", or0(r->double_support));
  sj_add_num(o, "flight", or0(r->flight));
  sj_add_num(o, "impact_grf", r->impact_grf);
  sj_add_num(o, "vcom_min", r->vcom_min);
  sj_add_num(o, "vcom_max", r->vcom_max);
  sj_add_num(o, "us_per_step", r->us_per_step);
  sj_add_int(o, "steps", r->steps);
  return finish(o, buf, n);
}
