/* sprung — robots/biobiped.c: the BioBiped1-class drop robots of seed 003 (stiff, b-SEA and
 * tendon-actuated), built with the public API only. Segment data and where each number comes
 * from: docs/guide/robots.md.
 *
 * Sign convention (seed 003 section II: every joint has "a degree of freedom along the pitch
 * axis"): one pitch sense for all three joints. With x forward and z up, hip, knee and ankle
 * rotate about -y: hip flexion positive, knee flexion negative, ankle plantarflexion negative,
 * and the sole's pitch is q_hip + q_knee + q_ankle = 10 - 25 - 14 = -29 deg: the foot lands toe
 * first. SPR_BIOBIPED_POSTURE_FLAT reverses the ankle (about +y, and the SOL/TA rest angles with
 * it): pitch q_hip + q_knee - q_ankle = -1 deg. Reasons: docs/guide/robots.md. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sprung/robots/biobiped1_tendons.h"
#include "sprung/robots/robots.h"
#include "sprung/sprung.h"
#include "sprung/tendon.h"

#define DEG (M_PI / 180.0)

// Maxon RE 30 (60 W) rotor and GP 32 C 66:1 gearbox (docs/biobiped1.md section 3)
#define RE30_J_ROTOR 3.35e-6 /* kg m^2 */
#define GP32C_J_GEAR 0.7e-7  /* kg m^2 at the motor shaft */
#define GP32C_RATIO 66.0
#define GP32C_RATED 6.0 /* N m, continuous (seed 003 section II) */
#define GP32C_PEAK 12.0 /* N m, assumed short-term limit (seed 003 section II) */
// Losses (spr_biobiped_losses; sources in docs/guide/robots.md, "Actuation losses")
#define GP32C_ETA 0.70        /* GP 32 C 3-stage maximum efficiency (data sheet) */
#define GP32C_ETA_BACK 0.57   /* derived: 2 - 1/eta, the same mesh loss per stage in both directions */
#define RE30_TAU_C 0.28       /* N m at the output: no-load current 165 mA x kt 25.9 mN m/A x 66 */
#define TENDON_C 20.0         /* N s/m, assumed: loss factor ~0.05 of a 7-16 N/mm spring at ~10 Hz */
#define CABLE_MU 0.15         /* assumed: steel or polymer cable on aluminium guides */
#define CABLE_WRAP (M_PI / 2) /* rad, assumed: one quarter-turn guide between spring and joint */

#define FOOT_WIDTH 0.06 /* m, assumed (the sole's contact rows span it) */

static const char* const kSide[2] = {"l", "r"};

sprBioBipedParams spr_biobiped_default(sprBioBipedVariant variant) {
  sprBioBipedParams p;
  memset(&p, 0, sizeof p);
  p.variant = variant;
  p.stiffness_scale = 1.0;
  p.tendon_set = 1;
  p.height = 0.15;
  p.q_hip = 10 * DEG;
  p.q_knee = -25 * DEG;
  p.q_ankle = -14 * DEG;
  p.posture = SPR_BIOBIPED_POSTURE_PITCH;
  p.stiction = SPR_BIOBIPED_STICTION_POINT;
  p.sole_points = 2; // four corners per sole (docs/guide/robots.md, "Stiction")
  p.backend = SPR_BACKEND_BULLET;
  // calibrated against Table II (stiff robot: peak GRF and flight phase at 5, 10, 15 cm) by
  // spr_biobiped_calibrate (`sprung study seed003 --calibrate`) with this default model (one
  // pitch sense, four-corner soles, foot_toe 0.115 m): RMS relative error 8.7 % (147 drops)
  p.mass_scale = 0.6541;
  p.contact_share = 1.1462;
  spr_biobiped_segments(&p, SPR_BIOBIPED_SEGMENTS_DEFAULT);
  p.l_thigh = 0.30;
  p.l_shank = 0.30;
  p.foot_heel = 0.04;
  p.foot_toe = 0.115; // derived: the stiff robot's ankle lever (torque / GRF) is Table II's 74 mm
  p.foot_height = 0.04;
  p.hip_width = 0.08;
  p.kp_joint = 3000.0;
  p.kd_joint = 15.0;
  p.bsea_k = 87.0;
  // derived: seed 003 reports b-SEA joint torques about 2.3 times the gearbox torques (Table III,
  // 1 x: 21.03/9.51, 6.39/2.63, 1.98/0.83), the "elastic transmission ratio" of section II.C
  p.bsea_ratio = 2.34;
  p.gear_ratio = GP32C_RATIO;
  p.J_rotor = RE30_J_ROTOR;
  p.J_gear = GP32C_J_GEAR;
  p.rated = GP32C_RATED;
  p.limit = GP32C_PEAK;
  p.contact = spr_biobiped_contact();
  spr_biobiped_losses(&p, 0);
  return p;
}

void spr_biobiped_losses(sprBioBipedParams* p, int on) {
  if (!p) return;
  p->gear_eta = on ? GP32C_ETA : 1;
  p->gear_eta_back = on ? GP32C_ETA_BACK : 1;
  p->gear_tau_c = on ? RE30_TAU_C : 0;
  p->tendon_c = on ? TENDON_C : 0;
  p->tendon_mu = on ? CABLE_MU : 0;
  p->tendon_wrap = on ? CABLE_WRAP : 0;
}

sprStatus spr_biobiped_segments(sprBioBipedParams* p, sprBioBipedSegments set) {
  if (!p) return SPR_ERR_INVALID;
  switch (set) {
    case SPR_BIOBIPED_SEGMENTS_DEFAULT: // BioBiped1-class (assumed; docs/guide/robots.md)
      p->m_trunk = 4.0;
      p->m_thigh = 1.5;
      p->m_shank = 0.6;
      p->m_foot = 0.3;
      p->c_thigh = 0.10;
      p->c_shank = 0.11;
      break;
    case SPR_BIOBIPED_SEGMENTS_LIGHT_LEGS:
      // alternative (assumed): the knee and ankle motor units (RE 30 + GP 32 C, about 0.45 kg each)
      // off the thigh, 0.2 kg off the shank and 0.1 kg off the foot, all onto the trunk: the legs
      // weigh half as much, the total (8.8 kg before mass_scale) is unchanged
      p->m_trunk = 6.4;
      p->m_thigh = 0.6;
      p->m_shank = 0.4;
      p->m_foot = 0.2;
      p->c_thigh = 0.15; // mid-thigh without the motors near the hip
      p->c_shank = 0.11;
      break;
    default: return SPR_ERR_INVALID;
  }
  p->segments = set;
  return SPR_OK;
}

#define NAMES(fn, parse, T, n0, n1) \
  const char* fn(T v) { return v == 0 ? n0 : v == 1 ? n1 : "?"; } \
  sprStatus parse(const char* name, T* out) { \
    if (name && !strcmp(name, n0)) \
      *out = (T)0; \
    else if (name && !strcmp(name, n1)) \
      *out = (T)1; \
    else \
      return SPR_ERR_INVALID; \
    return SPR_OK; \
  }
NAMES(spr_biobiped_posture_name, spr_biobiped_posture, sprBioBipedPosture, "pitch", "flat")
NAMES(spr_biobiped_stiction_name, spr_biobiped_stiction, sprBioBipedStiction, "point", "foot")
NAMES(spr_biobiped_segments_name, spr_biobiped_segments_from_name, sprBioBipedSegments, "default", "light-legs")
#undef NAMES

sprContactParams spr_biobiped_contact(void) {
  // seed 003 Table I: F = k d + lambda d dd (Hunt-Crossley, n = 1) and a stick-slip machine
  sprContactParams p = spr_contact_params_default();
  p.normal = SPR_NORMAL_HUNT_CROSSLEY;
  p.k = 8e3;
  p.c = 1e4;
  p.n = 1.0;
  p.friction = SPR_FRICTION_STICK_SLIP;
  p.mu_k = 0.6;
  p.v_trans = 0.001;
  p.mu_s = 0.8;
  p.k_t = 1e4;
  p.d_t = 40;
  return p;
}

sprStatus spr_biobiped_variant(const char* name, sprBioBipedVariant* out) {
  static const char* const names[3] = {"stiff", "bsea", "biobiped1"};
  for (int i = 0; name && i < 3; i++)
    if (strcmp(name, names[i]) == 0) {
      *out = (sprBioBipedVariant)i;
      return SPR_OK;
    }
  return SPR_ERR_INVALID;
}

const char* spr_biobiped_variant_name(sprBioBipedVariant v) {
  switch (v) {
    case SPR_BIOBIPED_STIFF: return "stiff";
    case SPR_BIOBIPED_BSEA: return "bsea";
    case SPR_BIOBIPED_BIOBIPED1: return "biobiped1";
  }
  return "?";
}

static int check(const sprBioBipedParams* p, char* err, size_t errsz) {
#define REQ(cond, ...) \
  do { \
    if (!(cond)) { \
      snprintf(err, errsz, __VA_ARGS__); \
      return -1; \
    } \
  } while (0)
  REQ(p->variant >= SPR_BIOBIPED_STIFF && p->variant <= SPR_BIOBIPED_BIOBIPED1,
      "unknown variant %d (stiff, bsea, biobiped1)", (int)p->variant);
  REQ(isfinite(p->height) && p->height >= 0 && p->height <= 5.0, "drop height must be between 0 and 5 m (got %g m)",
      p->height);
  REQ(isfinite(p->stiffness_scale) && p->stiffness_scale > 0, "stiffness multiplier must be positive (got %g)",
      p->stiffness_scale);
  REQ(p->tendon_set == 1 || p->tendon_set == 2, "tendon set must be 1 or 2 (got %d)", p->tendon_set);
  REQ(p->mass_scale > 0 && p->m_trunk > 0 && p->m_thigh > 0 && p->m_shank > 0 && p->m_foot > 0,
      "segment masses must be positive");
  REQ(p->l_thigh > 0 && p->l_shank > 0 && p->foot_height > 0 && p->foot_heel + p->foot_toe > 0,
      "segment lengths must be positive");
  REQ(p->contact_share > 0, "contact share must be positive (got %g)", p->contact_share);
  for (int k = 0; k < 3; k++)
    REQ(isfinite(p->bsea_joint_k[k]) && p->bsea_joint_k[k] >= 0,
        "b-SEA stiffness of joint %d (hip, knee, ankle) must be >= 0 N m/rad (0: bsea_k; got %g)", k,
        p->bsea_joint_k[k]);
  REQ(p->posture == SPR_BIOBIPED_POSTURE_PITCH || p->posture == SPR_BIOBIPED_POSTURE_FLAT,
      "unknown posture reading %d (pitch, flat)", (int)p->posture);
  REQ(p->stiction == SPR_BIOBIPED_STICTION_POINT || p->stiction == SPR_BIOBIPED_STICTION_FOOT,
      "unknown stiction reading %d (point, foot)", (int)p->stiction);
  REQ(p->sole_points >= 1 && p->sole_points <= 16, "sole points must be 1 to 16 per row (got %d)", p->sole_points);
  REQ(p->kp_joint > 0 && p->kd_joint >= 0, "PD gains must be positive");
  REQ(p->gear_eta > 0 && p->gear_eta <= 1 && p->gear_eta_back > 0 && p->gear_eta_back <= 1,
      "gearbox efficiencies must be in (0, 1] (got %g driving, %g backdriven)", p->gear_eta, p->gear_eta_back);
  REQ(p->gear_tau_c >= 0 && p->tendon_c >= 0 && p->tendon_mu >= 0 && p->tendon_wrap >= 0,
      "loss parameters must be >= 0 (tau_c %g N m, tendon c %g N s/m, mu %g, wrap %g rad)", p->gear_tau_c, p->tendon_c,
      p->tendon_mu, p->tendon_wrap);
#undef REQ
  return 0;
}

static sprBodyDef box_body(const char* name, double m, double cx, double cz, double lx, double ly, double lz) {
  sprBodyDef b = spr_body_def_default();
  b.name = name;
  b.mass = m;
  b.com[0] = cx;
  b.com[2] = cz;
  b.inertia[0] = m * (ly * ly + lz * lz) / 12.0;
  b.inertia[1] = m * (lx * lx + lz * lz) / 12.0;
  b.inertia[2] = m * (lx * lx + ly * ly) / 12.0;
  b.inertia[3] = b.inertia[4] = b.inertia[5] = 0;
  return b;
}

static int add_joint(sprSpec* s, const char* name, int parent, int child, double y, double z, double ay, double q0) {
  sprJointDef j = spr_joint_def_default();
  j.name = name;
  j.type = SPR_JOINT_REVOLUTE;
  j.parent = parent;
  j.child = child;
  j.pos[1] = y;
  j.pos[2] = z;
  j.axis[0] = 0;
  j.axis[1] = ay;
  j.axis[2] = 0;
  j.q0 = q0;
  return spr_spec_add_joint(s, &j);
}

// the motor parameters shared by every motorised plugin (actuators/motor.h conventions)
static int set_motor(sprSpec* s, int a, const sprBioBipedParams* p, double ratio, double target, double hold) {
  double z = p->gear_ratio * ratio; // the PD gains are joint-space: motor space is z^2 smaller
  struct {
    const char* k;
    double v;
  } kv[] = {
      {"N", p->gear_ratio},
      {"J_rotor", p->J_rotor},
      {"J_gear", p->J_gear},
      {"ratio", ratio},
      {"kp", p->kp_joint / (z * z)},
      {"kd", p->kd_joint / (z * z)},
      {"target", target},
      {"hold", hold},
      {"tau_limit", p->limit},
      {"eta", p->gear_eta},
      {"eta_back", p->gear_eta_back},
      {"tau_c", p->gear_tau_c},
  };
  for (size_t i = 0; i < sizeof kv / sizeof kv[0]; i++)
    if (spr_spec_set_actuator_param(s, a, kv[i].k, kv[i].v) != SPR_OK) return -1;
  return 0;
}

// BioBiped1's knee (VAS active, PL passive) or ankle (SOL active, TA passive) with seed 003's
// tendon set. The active tendon's motor holds what gravity needs beyond the passive partner's
// torque; a tendon cannot push, so if the partner alone over-holds, the motor only keeps its
// cable just taut at the target.
static int add_tendon_pair(sprSpec* s, const sprBioBipedParams* p, int side, int k, int joint, double target,
                           double need, char* err, size_t errsz) {
  const char* am = k == 1 ? "VAS" : "SOL";
  const char* pm = k == 1 ? "PL" : "TA";
  char an[32], pn[32];
  snprintf(an, sizeof an, "%s_%s", am, kSide[side]);
  snprintf(pn, sizeof pn, "%s_%s", pm, kSide[side]);
  int ap = spr_spec_add_actuator(s, "tendon", pn, &joint, 1);
  int aa = spr_spec_add_actuator(s, "tendon", an, &joint, 1);
  if (ap == SPR_NONE || aa == SPR_NONE) {
    snprintf(err, errsz, "%s", spr_spec_error(s));
    return -1;
  }
  if (spr_biobiped1_tendon_preset(s, ap, pm, p->tendon_set, err, errsz) != SPR_OK ||
      spr_biobiped1_tendon_preset(s, aa, am, p->tendon_set, err, errsz) != SPR_OK)
    return -1;
  // the presets use one pitch sense; the flat reading reverses the ankle's, so its tendons stretch
  // the other way (their rest angles keep their numbers, read in the reversed sense too)
  if (k == 2 && p->posture == SPR_BIOBIPED_POSTURE_FLAT)
    for (int i = 0; i < 2; i++) {
      int a = i ? aa : ap;
      if (spr_spec_set_actuator_param(s, a, "sign", -spr_spec_actuator_param(s, a, "sign")) != SPR_OK) {
        snprintf(err, errsz, "%s", spr_spec_error(s));
        return -1;
      }
    }
  for (int i = 0; i < 2; i++) { // the cable losses of both muscles
    int a = i ? aa : ap;
    if (spr_spec_set_actuator_param(s, a, "c", p->tendon_c) != SPR_OK ||
        spr_spec_set_actuator_param(s, a, "mu", p->tendon_mu) != SPR_OK ||
        spr_spec_set_actuator_param(s, a, "wrap", p->tendon_wrap) != SPR_OK) {
      snprintf(err, errsz, "%s", spr_spec_error(s));
      return -1;
    }
  }
  sprTendonState ps;
  if (spr_tendon_spec_eval(s, ap, &target, NULL, &ps, err, errsz) != SPR_OK) return -1;
  // joint-space gains to motor space through the cable: z = N ratio arm / r_motor
  double arm = spr_spec_actuator_param(s, aa, "r");
  double z = p->gear_ratio * arm / spr_spec_actuator_param(s, aa, "r_motor");
  double hold = need - ps.tau[0];
  struct {
    const char* k;
    double v;
  } kv[] = {
      {"N", p->gear_ratio},          {"J_rotor", p->J_rotor},        {"J_gear", p->J_gear},    {"ratio", 1.0},
      {"kp", p->kp_joint / (z * z)}, {"kd", p->kd_joint / (z * z)},  {"target", target},       {"tau_limit", p->limit},
      {"eta", p->gear_eta},          {"eta_back", p->gear_eta_back}, {"tau_c", p->gear_tau_c},
  };
  for (size_t i = 0; i < sizeof kv / sizeof kv[0]; i++)
    if (spr_spec_set_actuator_param(s, aa, kv[i].k, kv[i].v) != SPR_OK) {
      snprintf(err, errsz, "%s", spr_spec_error(s));
      return -1;
    }
  // a tendon delivers torque of one sign only (-sign: it pulls against its stretching direction)
  if (hold * spr_spec_actuator_param(s, aa, "sign") > 0) hold = 0;
  if (spr_spec_set_actuator_param(s, aa, "hold", hold) != SPR_OK) {
    snprintf(err, errsz, "%s", spr_spec_error(s));
    return -1;
  }
  return 0;
}

sprStatus spr_biobiped_build(sprSpec* s, const sprBioBipedParams* p, sprBioBiped* out, char* err, size_t errsz) {
  if (!s || !p) return SPR_ERR_INVALID;
  if (check(p, err, errsz)) return SPR_ERR_INVALID;
  const double ms = p->mass_scale;
  spr_spec_set_name(s, spr_biobiped_variant_name(p->variant));

  // bodies: trunk, then each leg's thigh, shank and foot
  sprBodyDef trunk = box_body("trunk", p->m_trunk * ms, 0, 0.05, 0.15, 2 * p->hip_width + 0.05, 0.2);
  int bt = spr_spec_add_body(s, &trunk);
  int joint_ids[2][3];
  for (int side = 0; side < 2; side++) {
    char n[3][32];
    snprintf(n[0], 32, "thigh_%s", kSide[side]);
    snprintf(n[1], 32, "shank_%s", kSide[side]);
    snprintf(n[2], 32, "foot_%s", kSide[side]);
    sprBodyDef th = box_body(n[0], p->m_thigh * ms, 0, -p->c_thigh, 0.05, 0.05, p->l_thigh);
    sprBodyDef sh = box_body(n[1], p->m_shank * ms, 0, -p->c_shank, 0.04, 0.04, p->l_shank);
    double fl = p->foot_heel + p->foot_toe;
    sprBodyDef ft = box_body(n[2], p->m_foot * ms, 0.5 * (p->foot_toe - p->foot_heel), -0.5 * p->foot_height, fl,
                             FOOT_WIDTH, p->foot_height);
    int b1 = spr_spec_add_body(s, &th), b2 = spr_spec_add_body(s, &sh), b3 = spr_spec_add_body(s, &ft);
    char jn[3][32];
    snprintf(jn[0], 32, "hip_%s", kSide[side]);
    snprintf(jn[1], 32, "knee_%s", kSide[side]);
    snprintf(jn[2], 32, "ankle_%s", kSide[side]);
    double y = side == 0 ? p->hip_width : -p->hip_width;
    joint_ids[side][0] = add_joint(s, jn[0], bt, b1, y, 0, -1, p->q_hip);
    joint_ids[side][1] = add_joint(s, jn[1], b1, b2, 0, -p->l_thigh, -1, p->q_knee);
    joint_ids[side][2] =
        add_joint(s, jn[2], b2, b3, 0, -p->l_shank, p->posture == SPR_BIOBIPED_POSTURE_FLAT ? 1 : -1, p->q_ankle);
    // a heel row and a toe row of sole_points contacts each across the sole. The normal law is
    // calibrated per row (contact_share of Table I, split among the row's points); the stiction
    // spring and damper are Table I's at every point, or the foot's total split among its points
    const int np = p->sole_points;
    for (int c = 0; c < 2 * np; c++) {
      char cn[32];
      if (np == 1)
        snprintf(cn, sizeof cn, "%s_%s", c ? "toe" : "heel", kSide[side]);
      else
        snprintf(cn, sizeof cn, "%s%d_%s", c / np ? "toe" : "heel", c % np + 1, kSide[side]);
      sprContactDef cd = spr_contact_def_default();
      cd.name = cn;
      cd.body = b3;
      cd.pos[0] = c / np ? p->foot_toe : -p->foot_heel;
      cd.pos[1] = np == 1 ? 0 : FOOT_WIDTH * ((c % np + 0.5) / np - 0.5);
      cd.pos[2] = -p->foot_height;
      cd.params = p->contact;
      cd.params.k *= p->contact_share / np;
      cd.params.c *= p->contact_share / np;
      if (p->stiction == SPR_BIOBIPED_STICTION_FOOT) {
        cd.params.k_t /= 2 * np;
        cd.params.d_t /= 2 * np;
      }
      if (spr_spec_add_contact(s, &cd) == SPR_NONE) {
        snprintf(err, errsz, "%s", spr_spec_error(s));
        return SPR_ERR_INVALID;
      }
    }
  }
  for (int side = 0; side < 2; side++)
    for (int k = 0; k < 3; k++)
      if (joint_ids[side][k] == SPR_NONE || bt == SPR_NONE) {
        snprintf(err, errsz, "%s", spr_spec_error(s));
        return SPR_ERR_INVALID;
      }
  sprRootDef root = spr_root_def_default();
  root.name = "guide";
  root.type = SPR_ROOT_SLIDER;
  spr_spec_set_root(s, &root);

  // the hanging robot: gravity torques the motors must hold, and where the feet are
  sprModel* m0 = spr_compile(s, err, errsz);
  if (!m0) return SPR_ERR_INVALID;
  sprData* d0 = spr_data_new(m0, err, errsz);
  if (!d0) {
    spr_model_free(m0);
    return SPR_ERR_INVALID;
  }
  double* bias = calloc((size_t)m0->nv, sizeof(double));
  if (!bias) {
    spr_data_free(d0);
    spr_model_free(m0);
    return SPR_ERR_NOMEM;
  }
  spr_bias_forces(m0, d0, bias);
  double lowest = INFINITY;
  for (int c = 0; c < m0->ncontact; c++) lowest = fmin(lowest, -d0->con_depth[c]);
  double hold[2][3];
  for (int side = 0; side < 2; side++)
    for (int k = 0; k < 3; k++) {
      sprJointDef* jd = spr_spec_joint(s, joint_ids[side][k]);
      hold[side][k] = bias[m0->jnt_dadr[spr_joint_id(m0, jd->name)]];
    }
  free(bias);
  spr_data_free(d0);
  spr_model_free(m0);
  spr_spec_root(s)->q0[0] = p->height - lowest;

  // actuators, each holding its joint's initial angle against gravity
  const double q0[3] = {p->q_hip, p->q_knee, p->q_ankle};
  for (int side = 0; side < 2; side++) {
    for (int k = 0; k < 3; k++) {
      int j = joint_ids[side][k];
      int a = SPR_NONE;
      if (p->variant == SPR_BIOBIPED_STIFF) {
        a = spr_spec_add_actuator(s, "stiff", NULL, &j, 1);
        if (a != SPR_NONE && set_motor(s, a, p, 1.0, q0[k], hold[side][k])) a = SPR_NONE;
      } else if (p->variant == SPR_BIOBIPED_BSEA || k == 0) {
        a = spr_spec_add_actuator(s, "bsea", NULL, &j, 1);
        const int all_bsea = p->variant == SPR_BIOBIPED_BSEA;
        const double kb = all_bsea && p->bsea_joint_k[k] > 0 ? p->bsea_joint_k[k] : p->bsea_k;
        if (a != SPR_NONE &&
            (set_motor(s, a, p, p->bsea_ratio, q0[k], hold[side][k]) ||
             spr_spec_set_actuator_param(s, a, "k", kb * (all_bsea ? p->stiffness_scale : 1.0)) != SPR_OK))
          a = SPR_NONE;
      } else if (add_tendon_pair(s, p, side, k, j, q0[k], hold[side][k], err, errsz)) {
        return SPR_ERR_PLUGIN;
      } else {
        continue;
      }
      if (a == SPR_NONE) {
        snprintf(err, errsz, "%s", spr_spec_error(s));
        return SPR_ERR_PLUGIN;
      }
    }
  }
  sprOptions o = spr_spec_options(s);
  o.timestep = 1e-4;
  o.integrator = SPR_INTEGRATOR_EULER;
  o.backend = p->backend;
  if (spr_spec_set_options(s, &o) != SPR_OK) {
    snprintf(err, errsz, "backend: %s", spr_spec_error(s));
    return SPR_ERR_INVALID;
  }

  if (out) {
    static const char* const gname[3] = {"hip", "knee", "ankle"};
    static const char* const jl[3] = {"hip_l", "knee_l", "ankle_l"};
    static const char* const jr[3] = {"hip_r", "knee_r", "ankle_r"};
    out->ngroups = 3;
    for (int k = 0; k < 3; k++) {
      out->groups[k].name = gname[k];
      out->groups[k].joints[0] = jl[k];
      out->groups[k].joints[1] = jr[k];
    }
  }
  return SPR_OK;
}

sprDropOptions spr_drop_options_default(void) {
  sprDropOptions o;
  memset(&o, 0, sizeof o);
  o.t_max = 3.0;
  o.stop_above = INFINITY;
  // dopri5 at rtol 1e-6 with a 0.25 ms output period: every seed-003 metric within 0.03 % of RK4
  // at 1e-6 s (scripts/seed003_accuracy.py, bench/README.md). Each output costs a model
  // evaluation, and the analyzer times the phases and finds the peaks between outputs
  // (analysis/drop.c), so a 0.5 ms period keeps the tabulated metrics within 0.03 % for
  // 17 % fewer evaluations; but BioBiped1's 1.4 m drop lifts off over a grazing contact whose
  // outcome then depends on the step sequence (its later bounces change; at rtol 3e-7 the 0.5 ms
  // period follows RK4 again, for as many evaluations as this default). Euler at 1e-4 s misses
  // BioBiped1's and the stiffer b-SEA robots' metrics by up to a few per cent (and a bounce).
  o.integrator = SPR_INTEGRATOR_DOPRI5;
  o.dt = 2.5e-4;
  o.rtol = 1e-6;
  o.atol = 1e-8;
  o.criteria = spr_drop_criteria_default();
  return o;
}

// a step hook asked to stop (sprStepHook): the run ends there, and not as a success
static sprStatus hook_stopped(const sprData* d, char* err, size_t errsz) {
  snprintf(err, errsz, "stopped by the step hook at t = %.6g s", d->time);
  return SPR_ERR_IO;
}

// A fall recorded at each output until the first contact (a critical-height search's highest
// trial): time, the state (q, qd, x, xd, s) and the largest contact penetration (< 0 apart)
typedef struct {
  int n, cap, width, done, failed;
  double *t, *y, *depth;
} Fall;

// copy a data's state (q, qd, x, xd, s) into y (save) or from y into the data
static void state_io(const sprModel* m, sprData* d, double* y, int save) {
  double* const part[5] = {d->q, d->qd, d->x, d->xd, d->s};
  const int len[5] = {m->nq, m->nv, m->nx, m->nx, m->ns};
  for (int k = 0; k < 5; y += len[k++])
    if (save)
      memcpy(y, part[k], (size_t)len[k] * sizeof(double));
    else
      memcpy(part[k], y, (size_t)len[k] * sizeof(double));
}

static void fall_free(Fall* f) {
  free(f->t);
  free(f->y);
  free(f->depth);
}

// a step hook (sprStepHook) that records each output of the fall into user (a Fall)
static int fall_record(const sprModel* m, sprData* d, void* user) {
  Fall* f = user;
  if (f->done || f->failed) return 0;
  f->width = m->nq + m->nv + 2 * m->nx + m->ns;
  double depth = -INFINITY;
  for (int c = 0; c < m->ncontact; c++) depth = fmax(depth, d->con_depth[c]);
  if (depth >= 0) { // the first contact: the fall ends here
    f->done = 1;
    return 0;
  }
  if (f->n == f->cap) {
    const int cap = f->cap ? 2 * f->cap : 1024;
    double* t = realloc(f->t, (size_t)cap * sizeof *t);
    if (t) f->t = t;
    double* y = realloc(f->y, (size_t)cap * f->width * sizeof *y);
    if (y) f->y = y;
    double* dp = realloc(f->depth, (size_t)cap * sizeof *dp);
    if (dp) f->depth = dp;
    if (!t || !y || !dp) {
      f->failed = 1; // no reuse: the trials run from rest
      return 0;
    }
    f->cap = cap;
  }
  state_io(m, d, f->y + (size_t)f->n * f->width, 1);
  f->t[f->n] = d->time;
  f->depth[f->n++] = depth;
  return 0;
}

// where a drop starts: from rest (NULL), or from output k of a recorded fall moved down by the
// difference of the two drops' initial root heights
typedef struct {
  const Fall* fall;
  int k;
} FallStart;

static sprStatus drop_impl(const sprBioBipedParams* p, const sprDropOptions* opt, const FallStart* from,
                           sprDropResult* out, char* err, size_t errsz);

sprStatus spr_biobiped_drop(const sprBioBipedParams* p, const sprDropOptions* opt, sprDropResult* out, char* err,
                            size_t errsz) {
  return drop_impl(p, opt, NULL, out, err, errsz);
}

static sprStatus drop_impl(const sprBioBipedParams* p, const sprDropOptions* opt, const FallStart* from,
                           sprDropResult* out, char* err, size_t errsz) {
  if (!p || !out) return SPR_ERR_INVALID;
  sprDropOptions o = opt ? *opt : spr_drop_options_default();
  if (!(o.t_max > 0) || o.t_max > 60) {
    snprintf(err, errsz, "time limit must be in (0, 60] s (got %g s)", o.t_max);
    return SPR_ERR_INVALID;
  }
  sprSpec* s = spr_spec_new();
  sprBioBiped bb;
  sprStatus st = spr_biobiped_build(s, p, &bb, err, errsz);
  if (st == SPR_OK && o.terrain && (st = spr_spec_load_terrain(s, o.terrain)) != SPR_OK)
    snprintf(err, errsz, "%s", spr_spec_error(s));
  if (st != SPR_OK) {
    spr_spec_free(s);
    return st;
  }
  sprOptions so = spr_spec_options(s);
  so.integrator = o.integrator;
  so.timestep = o.dt;
  so.rtol = o.rtol;
  so.atol = o.atol;
  if (!(o.dt > 0) || spr_spec_set_options(s, &so) != SPR_OK) {
    snprintf(err, errsz, "drop integration options: %s", o.dt > 0 ? spr_spec_error(s) : "dt must be positive");
    spr_spec_free(s);
    return SPR_ERR_INVALID;
  }
  sprModel* m = spr_compile(s, err, errsz);
  spr_spec_free(s);
  if (!m) return SPR_ERR_INVALID;
  sprData* d = spr_data_new(m, err, errsz);
  sprDropAnalyzer* an = d ? spr_drop_analyzer_new(m, bb.groups, bb.ngroups, err, errsz) : NULL;
  if (!d || !an)
    st = SPR_ERR_INVALID;
  else
    st = spr_drop_analyzer_set_criteria(an, &o.criteria, err, errsz);
  if (st == SPR_OK && from) {
    // the recorded fall's state at its output k, lowered by the difference of the initial root
    // heights (this drop's data still holds its own initial state); the analyzer starts there,
    // in the fall, which it does not measure
    const Fall* f = from->fall;
    const double shift = f->y[0] - d->q[0];
    state_io(m, d, f->y + (size_t)from->k * f->width, 0);
    d->q[0] -= shift;
    d->time = f->t[from->k];
    if ((st = spr_forward(m, d)) != SPR_OK) snprintf(err, errsz, "%s", d->error);
  }
  if (st == SPR_OK) {
    spr_drop_analyzer_step(an, m, d);
    if (o.hook && o.hook(m, d, o.user)) st = hook_stopped(d, err, errsz);
    while (st == SPR_OK && d->time < o.t_max && !spr_drop_analyzer_settled(an)) {
      st = spr_step(m, d);
      if (st != SPR_OK) {
        snprintf(err, errsz, "%s", d->error);
        break;
      }
      spr_drop_analyzer_step(an, m, d);
      if (o.hook && o.hook(m, d, o.user)) {
        st = hook_stopped(d, err, errsz);
        break;
      }
      if (spr_drop_analyzer_max_gearbox(an) > o.stop_above) break;
      if (o.stop_after_bounces > 0 && spr_drop_analyzer_bounces(an) >= o.stop_after_bounces) break;
    }
    spr_drop_analyzer_finish(an, m, d, out);
  }
  spr_drop_analyzer_free(an);
  spr_data_free(d);
  spr_model_free(m);
  return st;
}

sprStatus spr_biobiped_critical_height(const sprBioBipedParams* p, double limit, double lo, double hi, double tol,
                                       double* height, char* err, size_t errsz) {
  return spr_biobiped_critical_height_opt(p, NULL, limit, lo, hi, tol, height, err, errsz);
}

// Bisection on [lo, hi]: its trial heights are the midpoints, whatever the peaks, so the
// answer is the same as long as each trial is; the peaks are not monotone in the height near the
// limit (the gearbox torque flattens there), so a search that placed its trials by the peaks'
// values would land elsewhere within the bracket. lo itself is never tried: the answer is lo
// whether it exceeds the limit or not once no midpoint stayed below it, and a drop from lo (1 cm
// in the studies) rarely completes two bounces and runs until it settles, the dearest trial.
//
// The fall before the first contact is the same at every height: the robot hangs on its guide
// in the air, and nothing in its dynamics depends on how high it is (the ground acts only
// through the contacts). So the highest trial's fall is recorded, and each lower trial starts
// from it three outputs before its own first contact, moved down (in exact arithmetic the same
// state; the solver's steps differ, within its tolerances). The falls were 25-53 % of seed
// 003's five searches' evaluations; the analyzer measures nothing before the first contact.
sprStatus spr_biobiped_critical_height_opt(const sprBioBipedParams* p, const sprDropOptions* opt, double limit,
                                           double lo, double hi, double tol, double* height, char* err, size_t errsz) {
  if (!p || !height || !(lo >= 0) || !(hi > lo) || !(tol > 0)) return SPR_ERR_INVALID;
  sprBioBipedParams q = *p;
  sprDropOptions o = spr_drop_options_default();
  if (opt) {
    o.integrator = opt->integrator;
    o.dt = opt->dt;
    o.rtol = opt->rtol;
    o.atol = opt->atol;
  }
  o.stop_above = limit;
  o.stop_after_bounces = 2;
  sprDropResult r;
  Fall fall = {0};
  // the highest trial, its fall recorded
  q.height = hi;
  sprDropOptions orec = o;
  orec.hook = fall_record;
  orec.user = &fall;
  sprStatus st = drop_impl(&q, &orec, NULL, &r, err, errsz);
  if (st != SPR_OK) {
    fall_free(&fall);
    return st;
  }
  if (!(r.max_gearbox > limit)) {
    fall_free(&fall);
    *height = hi;
    return SPR_OK;
  }
  const int reuse = fall.done && !fall.failed;
  const double h_fall = hi;
  while (hi - lo > tol) {
    const double mid = 0.5 * (lo + hi);
    q.height = mid;
    // the first recorded output at which this trial, h_fall - mid lower, would be within 1 mm
    // of the ground; it starts three outputs before that (the analyzer's peak refinement looks
    // two samples back)
    FallStart from = {&fall, -1};
    if (reuse) {
      int j = 0;
      while (j < fall.n && fall.depth[j] + (h_fall - mid) < -1e-3) j++;
      from.k = j - 3;
    }
    st = drop_impl(&q, &o, from.k >= 1 ? &from : NULL, &r, err, errsz);
    if (st != SPR_OK) break;
    if (r.max_gearbox > limit)
      hi = mid;
    else
      lo = mid;
  }
  fall_free(&fall);
  if (st != SPR_OK) return st;
  *height = lo;
  return SPR_OK;
}

// ---------------------------------------------------------------- calibration against Table II

static const double kTableH[3] = {0.05, 0.10, 0.15};
static const double kTableGRF[3] = {188.32, 258.4, 316.0}; // N, seed 003 Table II
static const double kTableFlight = 0.085;                  // s, the same at all three heights

typedef struct {
  sprBioBipedParams p;
  sprBioBipedCalibration* c;
  char* err;
  size_t errsz;
  int failed;
} Fit;

// RMS relative error of the six targets at (log mass_scale, log contact_share). Table II's GRF
// is read as one leg's peak (see docs/guide/robots.md for why)
static double objective(Fit* f, const double* x, int record) {
  sprBioBipedParams q = f->p;
  q.variant = SPR_BIOBIPED_STIFF;
  q.mass_scale = exp(x[0]);
  q.contact_share = exp(x[1]);
  double sum = 0;
  for (int i = 0; i < 3; i++) {
    sprDropResult r;
    q.height = kTableH[i];
    if (spr_biobiped_drop(&q, NULL, &r, f->err, f->errsz) != SPR_OK) {
      f->failed = 1;
      return INFINITY;
    }
    f->c->evaluations++;
    double fl = r.nbounce > 0 ? r.bounce[0].flight_time : 0.0;
    double eg = (r.peak_grf_leg - kTableGRF[i]) / kTableGRF[i], ef = (fl - kTableFlight) / kTableFlight;
    sum += eg * eg + ef * ef;
    if (record) {
      f->c->grf[i] = r.peak_grf_leg;
      f->c->flight[i] = fl;
    }
  }
  return sqrt(sum / 6.0);
}

sprStatus spr_biobiped_calibrate(const sprBioBipedParams* p, sprBioBipedCalibration* out, char* err, size_t errsz) {
  if (!p || !out) return SPR_ERR_INVALID;
  memset(out, 0, sizeof *out);
  Fit f = {*p, out, err, errsz, 0};
  // Nelder-Mead on (log m, log c): a simplex of three points
  double x[3][2] = {{log(p->mass_scale), log(p->contact_share)}, {0, 0}, {0, 0}}, fx[3];
  x[1][0] = x[0][0] + 0.3;
  x[1][1] = x[0][1];
  x[2][0] = x[0][0];
  x[2][1] = x[0][1] + 0.3;
  for (int i = 0; i < 3; i++) fx[i] = objective(&f, x[i], 0);
  for (int it = 0; it < 60 && !f.failed; it++) {
    // order: best 0, worst 2
    for (int a = 0; a < 3; a++)
      for (int b = a + 1; b < 3; b++)
        if (fx[b] < fx[a]) {
          double t = fx[a];
          fx[a] = fx[b];
          fx[b] = t;
          for (int k = 0; k < 2; k++) {
            t = x[a][k];
            x[a][k] = x[b][k];
            x[b][k] = t;
          }
        }
    if (fabs(x[2][0] - x[0][0]) + fabs(x[2][1] - x[0][1]) + fabs(x[1][0] - x[0][0]) + fabs(x[1][1] - x[0][1]) < 2e-3)
      break;
    double c[2] = {0.5 * (x[0][0] + x[1][0]), 0.5 * (x[0][1] + x[1][1])};
    double xr[2] = {2 * c[0] - x[2][0], 2 * c[1] - x[2][1]}, fr = objective(&f, xr, 0);
    if (fr < fx[0]) {
      double xe[2] = {3 * c[0] - 2 * x[2][0], 3 * c[1] - 2 * x[2][1]}, fe = objective(&f, xe, 0);
      if (fe < fr) {
        memcpy(x[2], xe, sizeof xe);
        fx[2] = fe;
      } else {
        memcpy(x[2], xr, sizeof xr);
        fx[2] = fr;
      }
    } else if (fr < fx[1]) {
      memcpy(x[2], xr, sizeof xr);
      fx[2] = fr;
    } else {
      double xc[2] = {0.5 * (c[0] + x[2][0]), 0.5 * (c[1] + x[2][1])}, fc = objective(&f, xc, 0);
      if (fc < fx[2]) {
        memcpy(x[2], xc, sizeof xc);
        fx[2] = fc;
      } else {
        for (int i = 1; i < 3; i++) {
          for (int k = 0; k < 2; k++) x[i][k] = 0.5 * (x[i][k] + x[0][k]);
          fx[i] = objective(&f, x[i], 0);
        }
      }
    }
  }
  if (f.failed) return SPR_ERR_INVALID;
  int best = fx[0] <= fx[1] ? (fx[0] <= fx[2] ? 0 : 2) : (fx[1] <= fx[2] ? 1 : 2);
  out->rms = objective(&f, x[best], 1);
  out->mass_scale = exp(x[best][0]);
  out->contact_share = exp(x[best][1]);
  for (int i = 0; i < 3; i++) {
    out->grf_paper[i] = kTableGRF[i];
    out->flight_paper[i] = kTableFlight;
  }
  return SPR_OK;
}
