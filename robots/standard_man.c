/* sprung — robots/standard_man.c: the 70 kg, 1.72 m standard-man biped of seed 001, built with
 * the public API only from the CSV files of data/gait/ (read at run time). Segment data, the
 * compliant element's placement, the contact choice and the sign conventions: docs/guide/robots.md.
 *
 * Frames (gait2d's, with its y as sprung's z): each segment's frame sits at its proximal joint,
 * z up along the segment when standing, x forward; the trunk's frame is at the hips' midpoint.
 * The variable-stiffness joint of seed 001 Fig. 2A is link 1 - K1 - joint housing - revolute -
 * (K2 rigid) - link 2: K1 is a prismatic joint along the proximal segment at its distal end,
 * carrying a small housing body on which the revolute joint turns. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sprung/actuator.h"
#include "sprung/sprung.h"
#include "sprung/csv.h"
#include "sprung/robots/standard_man.h"
#include "sprung/units.h"

enum { SEG_TRUNK, SEG_THIGH, SEG_SHANK, SEG_FOOT, NSEG };

typedef struct {
  const sprStandardMan* sm;
  int side, joint;
} Motion;

struct sprStandardMan {
  sprGaitProfile* profile;
  sprSmModel model;
  sprSmSegment seg[NSEG];
  double heel[2], toe[2], radius; // contact sphere centres (x, z) in the foot frame, m
  Motion motion[2][3];
  double standing;
  double stops[3][2]; // revolute stops (rad), lower and upper; NAN without joint stops
  double tilt;        // pelvis tilt, rad (subtracted from the hip's data angle)
};

static const char* const kSideSuffix[2] = {"r", "l"};
static const char* const kJointBase[3] = {"hip", "knee", "ankle"};
static const char* const kJointNames[2][3] = {{"hip_r", "knee_r", "ankle_r"}, {"hip_l", "knee_l", "ankle_l"}};

const char* spr_standard_man_joint(int side, int joint) {
  return side >= 0 && side < 2 && joint >= 0 && joint < 3 ? kJointNames[side][joint] : NULL;
}

sprStandardManParams spr_standard_man_default(void) {
  sprStandardManParams p;
  memset(&p, 0, sizeof p);
  p.data_dir = NULL;
  p.segments = SPR_SM_WINTER;
  p.gait = SPR_GAIT_WALK;
  p.source = SPR_GAIT_FOURIER;
  p.table = NULL;
  p.period = 0;
  p.model = SPR_SM_MODEL_I;
  p.compliance = SPR_SM_NONE;
  p.stiffness = SPR_SM_KA;
  p.damping = SPR_SM_DAMPING;
  p.drive = SPR_SM_MOTION;
  p.housing_mass = 0.1;
  p.hip_width = 0.085;
  p.contact = spr_standard_man_contact();
  p.timestep = 0; // 1e-4 s walking, 5e-5 s running (docs/guide/robots.md, "Time step")
  p.integrator = SPR_INTEGRATOR_EULER;
  p.rtol = 1e-6;
  p.atol = 1e-8;
  p.backend = SPR_BACKEND_BULLET;
  // torque input and the compliant element's travel (docs/guide/robots.md, "Torque input",
  // "The compliant element")
  p.torque_mode = SPR_SM_TORQUE_PD;
  static const double kp[3] = {500, 500, 150}, kd[3] = {50, 30, 6}; // N m/rad, N m s/rad
  for (int k = 0; k < 3; k++) p.pd_kp[k] = kp[k], p.pd_kd[k] = kd[k];
  p.joint_damping = 0;
  p.joint_stops = 1;
  p.stop_margin = 10 * M_PI / 180;
  p.stop_stiffness = 0;
  p.stop_damping = 0;
  p.k1_stop_force = INFINITY; // a Simscape prismatic spring: linear, unlimited; the mount: 700 N, one-sided
  p.k1_one_sided = 0;
  p.ff_harmonics = 12;
  // the foot and the pelvis: docs/guide/robots.md, "The foot"
  p.foot = SPR_SM_FOOT_POINTS;
  p.foot_radius = 0.3;
  p.foot_spheres = 9;
  p.pelvis_tilt = 0;
  return p;
}

sprContactParams spr_standard_man_contact(void) {
  // seed 001: Simscape CFL linear sphere-plane law (damping only while penetrating deeper)
  // with Stick-Slip Continuous friction. The seed gives no stiffness or damping: sprung's
  // choice (1e5 N/m, 1e3 N s/m per sphere) gives ~2 mm static sinkage for 70 kg on 4 spheres.
  sprContactParams p = spr_contact_params_default();
  p.normal = SPR_NORMAL_KELVIN_VOIGT;
  p.k = 1e5;
  p.c = 1e3;
  p.damp_compression_only = 1;
  p.friction = SPR_FRICTION_CONTINUOUS;
  p.mu_k = 0.6;
  p.mu_s = 0.8;
  p.v_trans = 0.01;
  return p;
}

sprStatus spr_sm_stiffness_parse(const char* text, double* out, char* err, size_t errsz) {
  if (!text || !out) return SPR_ERR_INVALID;
  static const struct {
    const char* name;
    double k;
  } named[] = {
      {"Ka", SPR_SM_KA}, {"Kb", SPR_SM_KB}, {"Kc", SPR_SM_KC}, {"Kd", SPR_SM_KD},
      {"Ke", SPR_SM_KE}, {"ka", SPR_SM_KA}, {"kb", SPR_SM_KB}, {"kc", SPR_SM_KC},
      {"kd", SPR_SM_KD}, {"ke", SPR_SM_KE}, {"inf", INFINITY}, {"rigid", INFINITY},
  };
  for (size_t i = 0; i < sizeof named / sizeof named[0]; i++)
    if (!strcmp(text, named[i].name)) {
      *out = named[i].k;
      return SPR_OK;
    }
  double k;
  char msg[256];
  if (spr_parse_quantity(text, "N/m", &k, msg, sizeof msg) != SPR_OK) {
    snprintf(err, errsz, "stiffness '%s': %s (Ka, Kb, Kc, Kd, Ke or a value in N/m)", text, msg);
    return SPR_ERR_INVALID;
  }
  if (!(k > 0)) {
    snprintf(err, errsz, "stiffness must be positive (got %g N/m; Ka means rigid)", k);
    return SPR_ERR_INVALID;
  }
  *out = k;
  return SPR_OK;
}

sprStatus spr_sm_joint_from_name(const char* text, sprSmJoint* out) {
  if (!text || !out) return SPR_ERR_INVALID;
  if (!strcmp(text, "hip"))
    *out = SPR_SM_HIP;
  else if (!strcmp(text, "knee"))
    *out = SPR_SM_KNEE;
  else if (!strcmp(text, "ankle"))
    *out = SPR_SM_ANKLE;
  else if (!strcmp(text, "none"))
    *out = SPR_SM_NONE;
  else
    return SPR_ERR_INVALID;
  return SPR_OK;
}

sprStatus spr_sm_model_from_name(const char* text, sprSmModel* out) {
  if (!text || !out) return SPR_ERR_INVALID;
  if (!strcmp(text, "I") || !strcmp(text, "1"))
    *out = SPR_SM_MODEL_I;
  else if (!strcmp(text, "II") || !strcmp(text, "2"))
    *out = SPR_SM_MODEL_II;
  else
    return SPR_ERR_INVALID;
  return SPR_OK;
}

sprStatus spr_sm_segments_from_name(const char* text, sprSmSegments* out) {
  if (!text || !out) return SPR_ERR_INVALID;
  if (!strcmp(text, "winter"))
    *out = SPR_SM_WINTER;
  else if (!strcmp(text, "deleva"))
    *out = SPR_SM_DELEVA;
  else
    return SPR_ERR_INVALID;
  return SPR_OK;
}

sprStatus spr_sm_drive_from_name(const char* text, sprSmDrive* out) {
  if (!text || !out) return SPR_ERR_INVALID;
  if (!strcmp(text, "motion"))
    *out = SPR_SM_MOTION;
  else if (!strcmp(text, "torque"))
    *out = SPR_SM_TORQUE;
  else
    return SPR_ERR_INVALID;
  return SPR_OK;
}

sprStatus spr_sm_torque_mode_from_name(const char* text, sprSmTorqueMode* out) {
  if (!text || !out) return SPR_ERR_INVALID;
  if (!strcmp(text, "pd"))
    *out = SPR_SM_TORQUE_PD;
  else if (!strcmp(text, "replay"))
    *out = SPR_SM_TORQUE_REPLAY;
  else if (!strcmp(text, "feedback"))
    *out = SPR_SM_TORQUE_FEEDBACK;
  else
    return SPR_ERR_INVALID;
  return SPR_OK;
}

sprStatus spr_sm_foot_from_name(const char* text, sprSmFoot* out) {
  if (!text || !out) return SPR_ERR_INVALID;
  if (!strcmp(text, "points"))
    *out = SPR_SM_FOOT_POINTS;
  else if (!strcmp(text, "arc"))
    *out = SPR_SM_FOOT_ARC;
  else
    return SPR_ERR_INVALID;
  return SPR_OK;
}

const char* spr_sm_torque_mode_name(sprSmTorqueMode m) {
  return m == SPR_SM_TORQUE_PD         ? "pd"
         : m == SPR_SM_TORQUE_REPLAY   ? "replay"
         : m == SPR_SM_TORQUE_FEEDBACK ? "feedback"
                                       : "?";
}

double spr_sm_k1_travel(const sprStandardManParams* p) {
  if (!p || p->compliance == SPR_SM_NONE || !isfinite(p->stiffness) || !isfinite(p->k1_stop_force)) return INFINITY;
  return p->k1_stop_force / p->stiffness;
}

void spr_standard_man_stops(const sprStandardMan* sm, int joint, double* lower, double* upper) {
  const int ok = sm && joint >= 0 && joint < 3;
  if (lower) *lower = ok ? sm->stops[joint][0] : NAN;
  if (upper) *upper = ok ? sm->stops[joint][1] : NAN;
}

const char* spr_sm_foot_name(sprSmFoot f) {
  return f == SPR_SM_FOOT_ARC ? "arc" : f == SPR_SM_FOOT_POINTS ? "points" : "?";
}

const char* spr_sm_joint_name(sprSmJoint j) {
  switch (j) {
    case SPR_SM_HIP: return "hip";
    case SPR_SM_KNEE: return "knee";
    case SPR_SM_ANKLE: return "ankle";
    case SPR_SM_NONE: return "none";
  }
  return "?";
}

// ---------------------------------------------------------------- data

static void data_path(char* out, size_t n, const sprStandardManParams* p, const char* file) {
  snprintf(out, n, "%s/gait/%s", p->data_dir && *p->data_dir ? p->data_dir : spr_data_dir(), file);
}

static int load_segments(const sprStandardManParams* p, sprStandardMan* sm, char* err, size_t errsz) {
  char path[1024];
  data_path(path, sizeof path, p, "standard_man_70kg_1720mm_planar_model_params.csv");
  sprCsv* c = spr_csv_read(path, 0, err, errsz);
  if (!c) return -1;
  int rc = -1;
  const char* set = p->segments == SPR_SM_DELEVA ? "B_deLeva" : "A_Winter";
  static const char* const seg[NSEG] = {"HAT(trunk)", "thigh", "shank", "foot"};
  static const char* const colname[5] = {"mass_kg", "length_m", "com_x_m", "com_y_m", "Icm_kgm2"};
  int cs = spr_csv_find(c, "set"), cg = spr_csv_find(c, "segment"), cv[5];
  for (int k = 0; k < 5; k++)
    if ((cv[k] = spr_csv_find(c, colname[k])) < 0) cs = -1;
  if (cs < 0 || cg < 0) {
    snprintf(err, errsz, "%s:%d: the header lacks set, segment, mass_kg, length_m, com_x_m, com_y_m or Icm_kgm2", path,
             (int)spr_csv_header_line(c));
    goto done;
  }
  for (int s = 0; s < NSEG; s++) {
    int row = -1;
    for (int r = 0; r < (int)spr_csv_nrows(c) && row < 0; r++)
      if (!strcmp(spr_csv_text(c, r, cs), set) && !strcmp(spr_csv_text(c, r, cg), seg[s])) row = r;
    if (row < 0) {
      snprintf(err, errsz, "%s: no row for set '%s', segment '%s'", path, set, seg[s]);
      goto done;
    }
    double v[5];
    for (int k = 0; k < 5; k++)
      if (spr_csv_number(c, row, cv[k], &v[k], err, errsz)) goto done;
    if (!(v[0] > 0) || !(v[1] > 0) || !(v[4] > 0)) {
      snprintf(err, errsz, "%s:%d: segment '%s' needs a positive mass, length and inertia", path,
               (int)spr_csv_line(c, row), seg[s]);
      goto done;
    }
    sm->seg[s] = (sprSmSegment){v[0], v[1], v[2], v[3], v[4]};
  }
  rc = 0;
done:
  spr_csv_free(c);
  return rc;
}

// heel and toe from the gait2dc recipe scaled to 1.72 m; the sphere radius of gait2d.osim
static int load_contacts(const sprStandardManParams* p, sprStandardMan* sm, char* err, size_t errsz) {
  char path[1024];
  data_path(path, sizeof path, p, "foot_contact_points_gait2d.csv");
  sprCsv* c = spr_csv_read(path, 0, err, errsz);
  if (!c) return -1;
  int rc = -1;
  int cm = spr_csv_find(c, "model"), cp = spr_csv_find(c, "point"), cx = spr_csv_find(c, "x_m"),
      cy = spr_csv_find(c, "y_m"), cr = spr_csv_find(c, "radius_m");
  if (cm < 0 || cp < 0 || cx < 0 || cy < 0 || cr < 0) {
    snprintf(err, errsz, "%s:%d: the header lacks model, point, x_m, y_m or radius_m", path,
             (int)spr_csv_header_line(c));
    goto done;
  }
  static const char* const kModel = "scaled_1.72m (gait2dc recipe)";
  int found = 0;
  for (int r = 0; r < (int)spr_csv_nrows(c); r++) {
    const char* model = spr_csv_text(c, r, cm);
    const char* point = spr_csv_text(c, r, cp);
    double* dst = NULL;
    if (!strcmp(model, kModel) && !strcmp(point, "heel")) dst = sm->heel;
    if (!strcmp(model, kModel) && !strcmp(point, "toe")) dst = sm->toe;
    if (dst) {
      if (spr_csv_number(c, r, cx, &dst[0], err, errsz) || spr_csv_number(c, r, cy, &dst[1], err, errsz)) goto done;
      found |= dst == sm->heel ? 1 : 2;
    }
    if (!strcmp(model, "gait2d.osim") && !strcmp(point, "heel_r")) {
      if (spr_csv_number(c, r, cr, &sm->radius, err, errsz)) goto done;
      found |= 4;
    }
  }
  if (found != 7) {
    snprintf(err, errsz, "%s: missing the %s row", path,
             !(found & 1)   ? "'scaled_1.72m (gait2dc recipe)' heel"
             : !(found & 2) ? "'scaled_1.72m (gait2dc recipe)' toe"
                            : "'gait2d.osim' heel_r (sphere radius)");
    goto done;
  }
  if (!(sm->radius > 0) || sm->toe[0] <= sm->heel[0]) {
    snprintf(err, errsz, "%s: the contact sphere radius must be positive and the toe ahead of the heel", path);
    goto done;
  }
  rc = 0;
done:
  spr_csv_free(c);
  return rc;
}

// ---------------------------------------------------------------- reference motion

void spr_standard_man_reference(const sprStandardMan* sm, int side, int joint, double t, double out[3]) {
  const double T = spr_gait_profile_period(sm->profile);
  const double phi = t / T - 0.5 * side; // the left leg half a cycle behind the right
  double a[3][3];
  int need[3] = {joint == 0, joint == 1, joint == 2};
  if (joint == SPR_GAIT_ANKLE && sm->model == SPR_SM_MODEL_II) need[0] = need[1] = 1, need[2] = 0;
  for (int j = 0; j < 3; j++)
    if (need[j]) spr_gait_profile_eval(sm->profile, j, phi, &a[j][0], &a[j][1], &a[j][2]);
  for (int k = 0; k < 3; k++) {
    double v = joint == SPR_GAIT_ANKLE && sm->model == SPR_SM_MODEL_II ? a[1][k] - a[0][k] : a[joint][k];
    out[k] = v / (k == 0 ? 1.0 : k == 1 ? T : T * T);
  }
  // the data's hip angle is measured from the tilted pelvis; the thigh's from the upright trunk
  // is that minus the tilt (Model II's sole stays parallel to the ground with the thigh's angle)
  if (joint == SPR_GAIT_HIP) out[0] -= sm->tilt;
  if (joint == SPR_GAIT_ANKLE && sm->model == SPR_SM_MODEL_II) out[0] += sm->tilt;
}

static void motion_fn(double t, void* user, double* q, double* qd, double* qdd) {
  const Motion* mo = user;
  double r[3];
  spr_standard_man_reference(mo->sm, mo->side, mo->joint, t, r);
  *q = r[0];
  *qd = r[1];
  *qdd = r[2];
}

const sprGaitProfile* spr_standard_man_profile(const sprStandardMan* sm) { return sm ? sm->profile : NULL; }

sprSmSegment spr_standard_man_segment(const sprStandardMan* sm, int segment) {
  sprSmSegment z = {NAN, NAN, NAN, NAN, NAN};
  return sm && segment >= 0 && segment < NSEG ? sm->seg[segment] : z;
}

double spr_standard_man_standing_height(const sprStandardMan* sm) { return sm ? sm->standing : NAN; }

void spr_standard_man_free(sprStandardMan* sm) {
  if (!sm) return;
  spr_gait_profile_free(sm->profile);
  free(sm);
}

// ---------------------------------------------------------------- building

// centre (x, z in the foot frame, m) of sphere c of nc. Points: the heel and toe spheres resting
// on the sole. Arc: the spheres' lowest points lie on a circle of radius R from the heel's x to
// the toe's, lowest at mid-foot on the sole (so the ankle stands as high as on the flat sole and
// the ends rise by the sagitta); each centre sits on the concentric circle of radius R - r, so
// the spheres' envelope is that arc. R = INFINITY: the row lies flat on the sole.
static void foot_sphere(const sprStandardMan* sm, const sprStandardManParams* p, int c, int nc, double* x, double* z) {
  const double r = sm->radius, sole = sm->heel[1];
  if (p->foot != SPR_SM_FOOT_ARC) {
    *x = c ? sm->toe[0] : sm->heel[0];
    *z = (c ? sm->toe[1] : sm->heel[1]) + r;
    return;
  }
  const double xm = 0.5 * (sm->heel[0] + sm->toe[0]), c2 = 0.5 * (sm->toe[0] - sm->heel[0]);
  const double u = -1.0 + 2.0 * c / (nc - 1); // -1 heel .. +1 toe
  if (!isfinite(p->foot_radius)) {
    *x = xm + u * c2;
    *z = sole + r;
    return;
  }
  const double R = p->foot_radius, th = u * asin(c2 / R);
  *x = xm + (R - r) * sin(th);
  *z = sole + R - (R - r) * cos(th);
}

// a segment body with the housings of its distal joints taken out, so that body and housings
// together have the segment's mass, COM and (medio-lateral) inertia
static int add_segment(sprSpec* s, const char* name, const sprSmSegment* g, double cx, double cz, int nh,
                       const double (*hp)[2], double mh, double Ih, char* err, size_t errsz) {
  double mb = g->mass - nh * mh;
  if (!(mb > 0)) {
    snprintf(err, errsz, "housing mass %g kg leaves segment '%s' (%g kg) no mass", mh, name, g->mass);
    return SPR_NONE;
  }
  double bx = g->mass * cx, bz = g->mass * cz;
  for (int i = 0; i < nh; i++) {
    bx -= mh * hp[i][0];
    bz -= mh * hp[i][1];
  }
  bx /= mb;
  bz /= mb;
  double I = g->inertia - mb * ((bx - cx) * (bx - cx) + (bz - cz) * (bz - cz));
  for (int i = 0; i < nh; i++) I -= Ih + mh * ((hp[i][0] - cx) * (hp[i][0] - cx) + (hp[i][1] - cz) * (hp[i][1] - cz));
  if (!(I > 0)) {
    snprintf(err, errsz, "housing mass %g kg is too large for segment '%s' (its inertia would be %g kg m^2)", mh, name,
             I);
    return SPR_NONE;
  }
  sprBodyDef b = spr_body_def_default();
  b.name = name;
  b.mass = mb;
  b.com[0] = bx;
  b.com[2] = bz;
  // only the medio-lateral axis (y) matters in the plane; the others are set plausibly
  int foot = !strncmp(name, "foot", 4);
  b.inertia[0] = foot ? 0.25 * I : I;
  b.inertia[1] = I;
  b.inertia[2] = foot ? I : 0.25 * I;
  b.inertia[3] = b.inertia[4] = b.inertia[5] = 0;
  int id = spr_spec_add_body(s, &b);
  if (id == SPR_NONE) snprintf(err, errsz, "%s", spr_spec_error(s));
  return id;
}

static int add_joint(sprSpec* s, const char* name, sprJointType type, int parent, int child, double x, double y,
                     double z, double ay, char* err, size_t errsz) {
  sprJointDef j = spr_joint_def_default();
  j.name = name;
  j.type = type;
  j.parent = parent;
  j.child = child;
  j.pos[0] = x;
  j.pos[1] = y;
  j.pos[2] = z;
  if (type == SPR_JOINT_PRISMATIC) {
    // along the proximal segment, pointing away from its proximal end: q > 0 lengthens
    j.axis[0] = 0;
    j.axis[1] = 0;
    j.axis[2] = -1;
  } else {
    j.axis[0] = 0;
    j.axis[1] = ay;
    j.axis[2] = 0;
  }
  int id = spr_spec_add_joint(s, &j);
  if (id == SPR_NONE) snprintf(err, errsz, "%s", spr_spec_error(s));
  return id;
}

static int check(const sprStandardManParams* p, char* err, size_t errsz) {
#define REQ(cond, ...) \
  do { \
    if (!(cond)) { \
      snprintf(err, errsz, __VA_ARGS__); \
      return -1; \
    } \
  } while (0)
  REQ(p->gait == SPR_GAIT_WALK || p->gait == SPR_GAIT_RUN, "unknown gait %d (walk, run)", (int)p->gait);
  REQ(p->source == SPR_GAIT_FOURIER || p->source == SPR_GAIT_TABLE, "unknown profile source %d (fourier, table)",
      (int)p->source);
  REQ(p->model == SPR_SM_MODEL_I || p->model == SPR_SM_MODEL_II, "unknown model %d (I, II)", (int)p->model);
  REQ(p->compliance >= SPR_SM_NONE && p->compliance <= SPR_SM_ANKLE,
      "unknown compliance location %d (hip, knee, ankle, none)", (int)p->compliance);
  REQ(p->segments == SPR_SM_WINTER || p->segments == SPR_SM_DELEVA, "unknown segment data %d (winter, deleva)",
      (int)p->segments);
  REQ(p->drive == SPR_SM_MOTION || p->drive == SPR_SM_TORQUE, "unknown drive %d (motion, torque)", (int)p->drive);
  REQ(p->stiffness > 0, "stiffness must be positive (got %g N/m; Ka = INFINITY means rigid)", p->stiffness);
  REQ(isfinite(p->damping) && p->damping >= 0, "damping must not be negative (got %g N s/m)", p->damping);
  REQ(isfinite(p->period) && p->period >= 0, "stride time must be positive, or 0 for the data's (got %g s)", p->period);
  REQ(isfinite(p->housing_mass) && p->housing_mass > 0 && p->housing_mass < 1,
      "housing mass must be in (0, 1) kg (got %g kg)", p->housing_mass);
  REQ(isfinite(p->hip_width) && p->hip_width >= 0 && p->hip_width < 0.5,
      "hip half-width must be in [0, 0.5) m (got %g m)", p->hip_width);
  REQ(p->torque_mode == SPR_SM_TORQUE_PD || p->torque_mode == SPR_SM_TORQUE_REPLAY ||
          p->torque_mode == SPR_SM_TORQUE_FEEDBACK,
      "unknown torque mode %d (pd, replay, feedback)", (int)p->torque_mode);
  for (int k = 0; k < 3; k++)
    REQ(isfinite(p->pd_kp[k]) && p->pd_kp[k] >= 0 && isfinite(p->pd_kd[k]) && p->pd_kd[k] >= 0,
        "%s PD gains must be finite and not negative (got kp %g N m/rad, kd %g N m s/rad)", kJointBase[k], p->pd_kp[k],
        p->pd_kd[k]);
  REQ(isfinite(p->joint_damping) && p->joint_damping >= 0, "joint damping must not be negative (got %g N m s/rad)",
      p->joint_damping);
  REQ(isfinite(p->stop_margin) && p->stop_margin >= 0 && p->stop_margin <= M_PI,
      "stop margin must be in [0, pi] rad (got %g rad)", p->stop_margin);
  REQ(isfinite(p->stop_stiffness) && p->stop_stiffness >= 0 && isfinite(p->stop_damping) && p->stop_damping >= 0,
      "joint stop stiffness and damping must not be negative (got %g N m/rad, %g N m s/rad)", p->stop_stiffness,
      p->stop_damping);
  REQ(isfinite(p->ff_harmonics) && p->ff_harmonics >= 0, "feed-forward harmonics must not be negative (got %g)",
      p->ff_harmonics);
  REQ(p->k1_stop_force > 0, "K1 stop force must be positive, INFINITY for unlimited travel (got %g N)",
      p->k1_stop_force);
  REQ(p->foot == SPR_SM_FOOT_POINTS || p->foot == SPR_SM_FOOT_ARC, "unknown foot shape %d (points, arc)", (int)p->foot);
  REQ(p->foot != SPR_SM_FOOT_ARC || (p->foot_spheres >= 3 && p->foot_spheres <= 32),
      "foot_spheres must be in [3, 32] (got %d)", p->foot_spheres);
  REQ(!isnan(p->foot_radius) && p->foot_radius > 0, "foot_radius must be positive, INFINITY for a flat sole (got %g m)",
      p->foot_radius);
  REQ(isfinite(p->pelvis_tilt) && fabs(p->pelvis_tilt) <= 0.5, "pelvis_tilt must be in [-0.5, 0.5] rad (got %g rad)",
      p->pelvis_tilt);
  REQ(isfinite(p->timestep) && p->timestep <= 1e-2,
      "time step must be in (0, 0.01] s, 0 for the gait's default or negative for spr_suggest_timestep (got %g s)",
      p->timestep);
#undef REQ
  char msg[256];
  if (spr_contact_params_check(&p->contact, msg, sizeof msg) != SPR_OK) {
    snprintf(err, errsz, "contact: %s", msg);
    return -1;
  }
  return 0;
}

sprStandardMan* spr_standard_man_build(sprSpec* s, const sprStandardManParams* p, char* err, size_t errsz) {
  if (!s || !p) {
    snprintf(err, errsz, "spr_standard_man_build: NULL spec or parameters");
    return NULL;
  }
  if (check(p, err, errsz)) return NULL;
  if (spr_spec_body_count(s) != 0) {
    snprintf(err, errsz, "spr_standard_man_build needs an empty spec");
    return NULL;
  }
  sprStandardMan* sm = calloc(1, sizeof *sm);
  if (!sm) {
    snprintf(err, errsz, "out of memory");
    return NULL;
  }
  sm->model = p->model;
  sm->tilt = p->pelvis_tilt;
  if (load_segments(p, sm, err, errsz) || load_contacts(p, sm, err, errsz)) goto fail;
  if (p->table) {
    // a user table: the stride time and speed of the built-in data set unless given
    sprGaitProfile* ref = spr_gait_profile_load(p->data_dir, p->gait, SPR_GAIT_FOURIER, err, errsz);
    if (!ref) goto fail;
    double T = p->period > 0 ? p->period : spr_gait_profile_period(ref), v = spr_gait_profile_speed(ref);
    spr_gait_profile_free(ref);
    sm->profile = spr_gait_profile_load_table(p->table, p->gait, T, v, err, errsz);
  } else {
    sm->profile = spr_gait_profile_load(p->data_dir, p->gait, p->source, err, errsz);
  }
  if (!sm->profile) goto fail;
  if (p->period > 0) spr_gait_profile_set_period(sm->profile, p->period);
  // joint stops: the input's range over one cycle (400 samples: a Fourier fit's 8th harmonic
  // gets 50 per period) widened by the margin, so that the profile never reaches them
  for (int k = 0; k < 3; k++) {
    double lo = INFINITY, hi = -INFINITY;
    const double T = spr_gait_profile_period(sm->profile);
    for (int i = 0; i < 400; i++) {
      double r[3];
      spr_standard_man_reference(sm, 0, k, T * i / 400.0, r);
      lo = fmin(lo, r[0]);
      hi = fmax(hi, r[0]);
    }
    sm->stops[k][0] = p->joint_stops ? lo - p->stop_margin : NAN;
    sm->stops[k][1] = p->joint_stops ? hi + p->stop_margin : NAN;
  }

  const sprSmSegment* g = sm->seg;
  const double mh = p->housing_mass, rh = 0.03, Ih = 0.4 * mh * rh * rh; // a small sphere
  const double sole = sm->heel[1];
  sm->standing = g[SEG_THIGH].length + g[SEG_SHANK].length - sole;
  spr_spec_set_name(s, "standard_man");

  // ---- bodies: trunk first (the root), then per leg hip housing, thigh, knee housing, shank,
  // ankle housing, foot
  const double w = p->hip_width;
  const double hips[2][2] = {{0, 0}, {0, 0}}; // hip housings in the trunk's x-z plane (at y = -w, +w)
  int trunk =
      add_segment(s, "trunk", &g[SEG_TRUNK], g[SEG_TRUNK].com_x, g[SEG_TRUNK].com_z, 2, hips, mh, Ih, err, errsz);
  if (trunk == SPR_NONE) goto fail;
  const int compliant = p->compliance != SPR_SM_NONE && isfinite(p->stiffness);
  const double travel = spr_sm_k1_travel(p);
  for (int side = 0; side < 2; side++) {
    char n[6][32];
    const char* sx = kSideSuffix[side];
    snprintf(n[0], 32, "hip_housing_%s", sx);
    snprintf(n[1], 32, "thigh_%s", sx);
    snprintf(n[2], 32, "knee_housing_%s", sx);
    snprintf(n[3], 32, "shank_%s", sx);
    snprintf(n[4], 32, "ankle_housing_%s", sx);
    snprintf(n[5], 32, "foot_%s", sx);
    sprBodyDef h = spr_body_def_default();
    h.mass = mh;
    h.inertia[0] = h.inertia[1] = h.inertia[2] = Ih;
    int id[6];
    const double knee[1][2] = {{0, -g[SEG_THIGH].length}}, ankle[1][2] = {{0, -g[SEG_SHANK].length}};
    for (int k = 0; k < 6; k++) {
      if (k == 1)
        id[k] =
            add_segment(s, n[k], &g[SEG_THIGH], g[SEG_THIGH].com_x, g[SEG_THIGH].com_z, 1, knee, mh, Ih, err, errsz);
      else if (k == 3)
        id[k] =
            add_segment(s, n[k], &g[SEG_SHANK], g[SEG_SHANK].com_x, g[SEG_SHANK].com_z, 1, ankle, mh, Ih, err, errsz);
      else if (k == 5)
        id[k] = add_segment(s, n[k], &g[SEG_FOOT], g[SEG_FOOT].com_x, g[SEG_FOOT].com_z, 0, NULL, mh, Ih, err, errsz);
      else {
        h.name = n[k];
        id[k] = spr_spec_add_body(s, &h);
        if (id[k] == SPR_NONE) snprintf(err, errsz, "%s", spr_spec_error(s));
      }
      if (id[k] == SPR_NONE) goto fail;
    }
    // ---- joints: K1 (prismatic or fixed) then the revolute, for hip, knee and ankle
    const double y = side == 0 ? -w : w; // right leg at -y (y points left)
    const int parent[3] = {trunk, id[1], id[3]};
    const double z1[3] = {0, -g[SEG_THIGH].length, -g[SEG_SHANK].length};
    // hip and ankle rotate about -y, the knee about +y: q = flexion, flexion, dorsiflexion
    const double ay[3] = {-1, 1, -1};
    for (int k = 0; k < 3; k++) {
      char kn[32];
      snprintf(kn, sizeof kn, "K1_%s_%s", kJointBase[k], sx);
      const int here = compliant && (int)p->compliance == k;
      int pj = add_joint(s, kn, here ? SPR_JOINT_PRISMATIC : SPR_JOINT_FIXED, parent[k], id[2 * k], 0, k == 0 ? y : 0,
                         z1[k], 0, err, errsz);
      if (pj == SPR_NONE) goto fail;
      int rj =
          add_joint(s, kJointNames[side][k], SPR_JOINT_REVOLUTE, id[2 * k], id[2 * k + 1], 0, 0, 0, ay[k], err, errsz);
      if (rj == SPR_NONE) goto fail;
      double r0[3];
      spr_standard_man_reference(sm, side, k, 0.0, r0);
      sprJointDef* jd = spr_spec_joint(s, rj);
      jd->q0 = r0[0];
      jd->qd0 = r0[1];
      jd->damping = p->joint_damping;
      if (p->joint_stops) {
        jd->limited = 1;
        jd->lower = sm->stops[k][0];
        jd->upper = sm->stops[k][1];
        jd->limit_stiffness = p->stop_stiffness;
        jd->limit_damping = p->stop_damping;
      }
      sm->motion[side][k] = (Motion){sm, side, k};
      if (p->drive == SPR_SM_MOTION && spr_spec_set_prescribed(s, rj, motion_fn, &sm->motion[side][k]) != SPR_OK) {
        snprintf(err, errsz, "%s", spr_spec_error(s));
        goto fail;
      }
      if (here) {
        int a = spr_spec_add_actuator(s, "spring", kn, &pj, 1);
        if (a == SPR_NONE || spr_spec_set_actuator_param(s, a, "k", p->stiffness) != SPR_OK ||
            spr_spec_set_actuator_param(s, a, "c", p->damping) != SPR_OK ||
            spr_spec_set_actuator_param(s, a, "rest", 0.0) != SPR_OK ||
            spr_spec_set_actuator_param(s, a, "travel", travel) != SPR_OK ||
            spr_spec_set_actuator_param(s, a, "extension", p->k1_one_sided ? 0.0 : travel) != SPR_OK ||
            spr_spec_set_actuator_param(s, a, "one_sided", p->k1_one_sided ? 1.0 : 0.0) != SPR_OK) {
          snprintf(err, errsz, "%s", spr_spec_error(s));
          goto fail;
        }
      }
    }
    // ---- the sole: heel and toe spheres resting on it, or a row of spheres along an arc
    if (p->foot == SPR_SM_FOOT_ARC) {
      const double c2 = 0.5 * (sm->toe[0] - sm->heel[0]);
      if (!(p->foot_radius > c2 + sm->radius)) {
        snprintf(err, errsz, "foot_radius %g m must exceed half the heel-toe distance plus the sphere radius (%g m)",
                 p->foot_radius, c2 + sm->radius);
        goto fail;
      }
    }
    const int nc = p->foot == SPR_SM_FOOT_ARC ? p->foot_spheres : 2;
    for (int c = 0; c < nc; c++) {
      char cn[32];
      if (c == 0 || c == nc - 1)
        snprintf(cn, sizeof cn, "%s_%s", c ? "toe" : "heel", sx);
      else
        snprintf(cn, sizeof cn, "sole%d_%s", c, sx);
      sprContactDef cd = spr_contact_def_default();
      cd.name = cn;
      cd.body = id[5];
      double cx, cz;
      foot_sphere(sm, p, c, nc, &cx, &cz);
      cd.pos[0] = cx;
      cd.pos[2] = cz;
      cd.radius = sm->radius;
      cd.params = p->contact;
      if (spr_spec_add_contact(s, &cd) == SPR_NONE) {
        snprintf(err, errsz, "%s", spr_spec_error(s));
        goto fail;
      }
    }
  }
  sprRootDef root = spr_root_def_default();
  root.name = "wall";
  root.type = SPR_ROOT_PLANAR_XZ;
  if (spr_spec_set_root(s, &root) != SPR_OK) {
    snprintf(err, errsz, "%s", spr_spec_error(s));
    goto fail;
  }
  sprOptions o = spr_spec_options(s);
  // running's landings are five to ten times harder than walking's: half the step
  o.timestep = p->timestep > 0 ? p->timestep : p->timestep < 0 ? 0 : p->gait == SPR_GAIT_RUN ? 5e-5 : 1e-4;
  o.integrator = p->integrator;
  o.rtol = p->rtol;
  o.atol = p->atol;
  o.backend = p->backend;
  if (spr_spec_set_options(s, &o) != SPR_OK) { // names the bad integrator, tolerance or backend
    snprintf(err, errsz, "standard man: %s", spr_spec_error(s));
    goto fail;
  }

  // ---- the start: the lowest sphere just touches the ground and does not slip
  {
    sprModel* m0 = spr_compile(s, err, errsz);
    sprData* d0 = m0 ? spr_data_new(m0, err, errsz) : NULL;
    if (!d0 || spr_forward(m0, d0) != SPR_OK) {
      spr_data_free(d0);
      spr_model_free(m0);
      goto fail;
    }
    int low = 0;
    for (int c = 1; c < m0->ncontact; c++)
      if (d0->con_depth[c] > d0->con_depth[low]) low = c;
    // velocity of the sphere's lowest material point with the trunk at rest
    int b = m0->con_body[low];
    double v[3], arm[3] = {0, 0, -m0->con_radius[low]}, wr[3];
    spr_point_state(m0, d0, b, m0->con_pos + 3 * low, NULL, v);
    const double* om = d0->body_omega + 3 * b;
    wr[0] = om[1] * arm[2] - om[2] * arm[1];
    wr[1] = om[2] * arm[0] - om[0] * arm[2];
    wr[2] = om[0] * arm[1] - om[1] * arm[0];
    sprRootDef* r = spr_spec_root(s);
    r->q0[0] = 0;
    r->q0[1] = d0->con_depth[low];
    r->qd0[0] = -(v[0] + wr[0]);
    r->qd0[1] = 0;
    // torque drive: semi-implicit Euler's velocity lags by half a step (v_n ~ qd(t_n - h/2)), so
    // starting the free revolutes at qd(0) - h/2 qdd(0) follows the profile to second order
    if (p->drive == SPR_SM_TORQUE && !spr_integrator_adaptive(p->integrator))
      for (int side = 0; side < 2; side++)
        for (int k = 0; k < 3; k++) {
          double r0[3];
          spr_standard_man_reference(sm, side, k, 0.0, r0);
          sprJointDef* jd = spr_spec_joint(s, spr_spec_find_joint(s, kJointNames[side][k]));
          jd->qd0 = r0[1] - 0.5 * m0->opt.timestep * r0[2];
        }
    spr_data_free(d0);
    spr_model_free(m0);
  }
  return sm;
fail:
  spr_standard_man_free(sm);
  return NULL;
}
