/* sprung — studies/study_seed001.c: `sprung study seed001` reruns seed 001's cross analysis: the
 * compliant element K1 at the hip, knee or ankle (both legs) with stiffness Ka..Ke, walking and
 * running, Model I and II, in motion input (and the motion-input torques replayed as torque
 * input); prints the tables behind Figs. 7-10 beside the values the seed reports, checks its
 * three findings, shows the sensitivity to the (unpublished) contact stiffness, and draws the
 * figures. Each run (a motion-input run and the replay of its torques) is one point of an
 * in-process sweep recorded in DIR/runs.db (study_db.h): the points spread over --jobs threads,
 * a rerun reads back the runs recorded there, and the tables and figures are built from the
 * database. */
#include <math.h>
#include <stdlib.h>
#include <stddef.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "studies.h"
#include "record.h"
#include "sprung/analysis/plot.h"
#include "sprung/robots/standard_man.h"
#include "finding.h"
#include "json_out.h"
#include "study_db.h"
#include "walk_record.h"

// GROUP_MOUNT: K1 as seed 001's elastomer mount (a hard stop at 700 N, compression only)
enum { GROUP_CROSS = 0, GROUP_CONTACT = 1, GROUP_MOUNT = 2 };
static const double kStiff[5] = {SPR_SM_KA, SPR_SM_KB, SPR_SM_KC, SPR_SM_KD, SPR_SM_KE};
static const char* const kStiffName[5] = {"Ka", "Kb", "Kc", "Kd", "Ke"};
static const char* const kJoint[3] = {"hip", "knee", "ankle"};

typedef struct {
  int group;
  sprGait gait;
  sprSmModel model;
  sprSmJoint loc; // SPR_SM_NONE with ik = 0: rigid
  int ik;         // index in kStiff
  double contact_k;
  int record; // keep the time series
  // results
  sprStatus st;
  char err[256];
  sprWalkResult mo, tq;
  WalkRecord rec, trec;
  int sens, sval; // a sensitivity run: 1 + its row of kSens (0: not one) and the value's index
} Run;

typedef struct {
  const Run* runs;
  const char* data;
  double duration;
  const CliIntegrator* integ; // every run's integrator and tolerances (NULL: the robot's default)
} Plan;

static double g_contact_k0;      // the preset's normal stiffness
static sprBackendType g_backend; // --backend: every run's (set before the runs start)

// torque input (seed 001 4.2-4.4 "included torques input instead of kinematic ones"): feedback on
// the profile alone (SPR_SM_TORQUE_FEEDBACK), no recorded torques; the gains are stiff enough
// that the walk and the run complete 10 s in every case at every contact stiffness the study runs
static const double kFbKp[3] = {5000, 5000, 1500}, kFbKd[3] = {150, 100, 30}; // N m/rad, N m s/rad
static const char* const kTorqueInput =
    "feedback kp 5000/5000/1500 kd 150/100/30 load 12 harmonics, stance law (leg spring-damper after touchdown)";

// the drive the findings of 4.2-5 are taken on: 1 torque input (the verdicts), 0 motion input
static int g_drive = 1;
#define WR(r) (g_drive ? &(r)->tq : &(r)->mo)

// ---------------------------------------------------------------- the unpublished choices

// `study seed001 --sensitivity`: each row is one choice seed 001 does not publish, varied over its
// plausible values one at a time from the model's defaults. ONE table: a choice is a row {name,
// what it is, values (text, as the sweep records them), whether the torque-input replay is run
// too, and how a value is applied to the parameters}; new rows are appended at the end.
typedef int (*SensApply)(sprStandardManParams* p, const char* value, char* err, size_t errsz);

static int sens_number(const char* value, const char* unit, double* out, char* err, size_t errsz) {
  if (!strcmp(value, "inf")) {
    *out = INFINITY;
    return 0;
  }
  return spr_parse_quantity(value, unit, out, err, errsz) == SPR_OK ? 0 : -1;
}
static int sens_foot(sprStandardManParams* p, const char* v, char* err, size_t errsz) {
  if (spr_sm_foot_from_name(v, &p->foot) == SPR_OK) return 0;
  snprintf(err, errsz, "foot '%s' is unknown (points, arc)", v);
  return -1;
}
static int sens_foot_radius(sprStandardManParams* p, const char* v, char* err, size_t errsz) {
  p->foot = SPR_SM_FOOT_ARC;
  return sens_number(v, "m", &p->foot_radius, err, errsz);
}
static int sens_foot_spheres(sprStandardManParams* p, const char* v, char* err, size_t errsz) {
  p->foot = SPR_SM_FOOT_ARC;
  p->foot_spheres = atoi(v);
  (void)err, (void)errsz;
  return 0;
}
static int sens_tilt(sprStandardManParams* p, const char* v, char* err, size_t errsz) {
  return sens_number(v, "rad", &p->pelvis_tilt, err, errsz);
}
static int sens_tilt_arc(sprStandardManParams* p, const char* v, char* err, size_t errsz) {
  p->foot = SPR_SM_FOOT_ARC;
  return sens_tilt(p, v, err, errsz);
}

// torque input and K1's travel (docs/guide/robots.md, "Torque input", "K1's travel")
static int sens_pd_gain(sprStandardManParams* p, const char* v, char* err, size_t errsz) {
  double g;
  if (sens_number(v, "", &g, err, errsz)) return -1;
  for (int k = 0; k < 3; k++) p->pd_kp[k] *= g, p->pd_kd[k] *= sqrt(g); // the same damping ratio
  return 0;
}
static int sens_ff(sprStandardManParams* p, const char* v, char* err, size_t errsz) {
  return sens_number(v, "", &p->ff_harmonics, err, errsz);
}
static int sens_joint_damping(sprStandardManParams* p, const char* v, char* err, size_t errsz) {
  return sens_number(v, "N*m*s/rad", &p->joint_damping, err, errsz);
}
static int sens_stop_margin(sprStandardManParams* p, const char* v, char* err, size_t errsz) {
  return sens_number(v, "rad", &p->stop_margin, err, errsz);
}
static int sens_k1_stop(sprStandardManParams* p, const char* v, char* err, size_t errsz) {
  if (sens_number(v, "N", &p->k1_stop_force, err, errsz)) return -1;
  p->k1_one_sided = isfinite(p->k1_stop_force); // a stop is the mount's: compression only
  return 0;
}
static int sens_k1_sides(sprStandardManParams* p, const char* v, char* err, size_t errsz) {
  p->k1_stop_force = SPR_SM_MOUNT_FORCE;
  if (!strcmp(v, "one") || !strcmp(v, "two")) {
    p->k1_one_sided = !strcmp(v, "one");
    return 0;
  }
  snprintf(err, errsz, "K1 sides '%s' is unknown (one, two)", v);
  return -1;
}

enum { SENS_MAXV = 8 };
static const struct {
  const char* name;
  const char* what;
  const char* values[SENS_MAXV]; // NULL-terminated
  int torque;                    // 1: the torque-input replay is run and measured too
  SensApply apply;
} kSens[] = {
    {"foot",
     "the foot's contact shape: heel and toe spheres (default) or 9 spheres on a 0.3 m arc",
     {"points", "arc", NULL},
     0,
     sens_foot},
    {"foot_radius",
     "the arc sole's radius, m (inf: a flat row of 9)",
     {"0.15", "0.3", "0.5", "inf", NULL},
     0,
     sens_foot_radius},
    {"foot_spheres", "spheres on the 0.3 m arc sole", {"5", "9", "17", NULL}, 0, sens_foot_spheres},
    {"pelvis_tilt",
     "anterior pelvis tilt the hip data are read from, heel and toe foot (default 0)",
     {"0deg", "2deg", "4deg", "6deg", NULL},
     0,
     sens_tilt},
    {"pelvis_tilt_arc",
     "the same tilt with the 0.3 m arc sole",
     {"0deg", "2deg", "4deg", "6deg", NULL},
     0,
     sens_tilt_arc},
    {"pd_gain",
     "torque input's PD gains times this (kd times its root; default 1: kp 5000/5000/1500 N m/rad)",
     {"0.6", "0.8", "1", "2", NULL},
     1,
     sens_pd_gain},
    {"ff_harmonics",
     "torque input's feed-forward low-pass, stride harmonics (0: raw; default 12)",
     {"0", "8", "12", "20", NULL},
     1,
     sens_ff},
    {"joint_damping",
     "viscous damping in the revolutes, N m s/rad (default 0)",
     {"0", "2", "10", NULL},
     1,
     sens_joint_damping},
    {"stop_margin",
     "joint stops beyond the input's range (default 10 deg)",
     {"5deg", "10deg", "20deg", NULL},
     1,
     sens_stop_margin},
    {"k1_stop_force",
     "K1's hard stop, N, compression only when finite (700: the mount; default inf: linear)",
     {"inf", "350N", "700N", "1400N", NULL},
     0,
     sens_k1_stop},
    {"k1_sides",
     "K1 with the 700 N stop: compression only (the mount) or linear both ways",
     {"one", "two", NULL},
     0,
     sens_k1_sides},
};
enum { NSENS = (int)(sizeof kSens / sizeof kSens[0]) };

// the run; *pm and *pt get the parameters of its motion-input and torque-input halves
static void run_one(Run* r, const char* data, double duration, const CliIntegrator* ci, sprStandardManParams* pm,
                    sprStandardManParams* pt) {
  sprStandardManParams p = spr_standard_man_default();
  p.data_dir = data;
  p.backend = g_backend;
  if (ci) { // NULL: the robot's default integration (the sensitivity runs)
    p.integrator = ci->integrator;
    p.rtol = ci->rtol;
    p.atol = ci->atol;
  }
  p.gait = r->gait;
  p.model = r->model;
  p.torque_mode = SPR_SM_TORQUE_FEEDBACK; // the motion-input half ignores it
  for (int k = 0; k < 3; k++) p.pd_kp[k] = kFbKp[k], p.pd_kd[k] = kFbKd[k];
  p.compliance = r->loc;
  p.stiffness = kStiff[r->ik];
  p.contact.k = r->contact_k;
  if (r->group == GROUP_MOUNT) {
    p.k1_stop_force = SPR_SM_MOUNT_FORCE;
    p.k1_one_sided = 1;
  }
  if (r->sens && kSens[r->sens - 1].apply(&p, kSens[r->sens - 1].values[r->sval], r->err, sizeof r->err)) {
    r->st = SPR_ERR_INVALID;
    return;
  }
  sprWalkOptions o = spr_walk_options_default();
  o.duration = duration;
  sprSpec* s = NULL;
  sprStandardMan* sm = NULL;
  if (r->record) {
    // the robot's reference angles for the recorded input profile
    s = spr_spec_new();
    sm = spr_standard_man_build(s, &p, r->err, sizeof r->err);
    spr_spec_free(s);
    if (!sm) {
      r->st = SPR_ERR_INVALID;
      return;
    }
    r->rec.every_s = r->trec.every_s = 0.01;
    r->rec.ref = r->trec.ref = sm;
    o.hook = walk_record_hook;
    o.user = &r->rec;
  }
  *pm = *pt = p;
  r->st = spr_standard_man_walk(&p, &o, &r->mo, r->err, sizeof r->err);
  if (r->st == SPR_OK && (!r->sens || kSens[r->sens - 1].torque)) {
    p.drive = SPR_SM_TORQUE;
    *pt = p;
    o.user = &r->trec;
    r->st = spr_standard_man_walk(&p, &o, &r->tq, r->err, sizeof r->err);
  }
  // the records keep a pointer to the robot only for the hook
  r->rec.ref = r->trec.ref = NULL;
  spr_standard_man_free(sm);
}

static const char* run_label(const Run* r, char* buf, size_t n) {
  snprintf(buf, n, "%s Model %s, K1 %s %s%s", spr_gait_name(r->gait), r->model == SPR_SM_MODEL_II ? "II" : "I",
           r->loc == SPR_SM_NONE ? "none" : spr_sm_joint_name(r->loc), kStiffName[r->ik],
           r->group == GROUP_CONTACT ? ", contact k changed"
           : r->group == GROUP_MOUNT ? ", K1 as the mount"
                                     : "");
  return buf;
}

// one point: {"motion": the walk's JSON, "torque": its replay's, "series": {"motion": ..,
// "torque": ..} for the runs a figure draws}
static void run_point(const Sweep* sw, int i, void* user, SweepResult* res) {
  (void)sw;
  const Plan* pl = user;
  Run r = pl->runs[i];
  sprStandardManParams pm, pt;
  run_one(&r, pl->data, pl->duration, pl->integ, &pm, &pt);
  if (r.st == SPR_OK) {
    cJSON* o = cJSON_CreateObject();
    sj_add(o, "motion", study_walk_node(&pm, &r.mo));
    if (!r.sens || kSens[r.sens - 1].torque)
      sj_add(o, "torque", study_walk_node(&pt, &r.tq));
    else
      sj_add_null(o, "torque");
    if (r.record) {
      cJSON* se = sj_add_obj(o, "series");
      sj_add(se, "motion", walk_record_tree(&r.rec));
      sj_add(se, "torque", walk_record_tree(&r.trec));
    }
    study_result(res, o);
  } else {
    snprintf(res->error, sizeof res->error, "%s", r.err);
  }
  walk_record_free(&r.rec);
  walk_record_free(&r.trec);
}

// run r read back from point i of the database
static void read_run(SweepDb* db, const Sweep* sw, int i, Run* r) {
  cJSON* o = study_db_point(db, sw, i, r->err, sizeof r->err);
  if (!o) {
    r->st = SPR_ERR_INVALID;
    return;
  }
  walk_result_from_json(cJSON_GetObjectItemCaseSensitive(o, "motion"), &r->mo);
  // a sensitivity run without the torque replay records "torque": null; its fields read NAN
  walk_result_from_json(cJSON_GetObjectItemCaseSensitive(o, "torque"), &r->tq);
  const cJSON* se = cJSON_GetObjectItemCaseSensitive(o, "series");
  if (r->record && (walk_record_from_json(cJSON_GetObjectItemCaseSensitive(se, "motion"), &r->rec) ||
                    walk_record_from_json(cJSON_GetObjectItemCaseSensitive(se, "torque"), &r->trec))) {
    snprintf(r->err, sizeof r->err, "point %d of %.200s has no complete time series", i, sw->database);
    r->st = SPR_ERR_INVALID;
  } else {
    r->st = SPR_OK;
  }
  cJSON_Delete(o);
}

// ---------------------------------------------------------------- the run list

static int nruns = 0, cap = 0;
static Run* runs = NULL;

static int add(int group, sprGait g, sprSmModel m, sprSmJoint loc, int ik, double ck, int record) {
  if (nruns == cap) {
    cap = cap ? 2 * cap : 64;
    Run* r = realloc(runs, (size_t)cap * sizeof *r);
    if (!r) return -1;
    runs = r;
  }
  Run* r = &runs[nruns];
  memset(r, 0, sizeof *r);
  *r = (Run){.group = group, .gait = g, .model = m, .loc = loc, .ik = ik, .contact_k = ck, .record = record};
  return nruns++;
}

// The contact-stiffness sweep's cases, one row each (the printed table and the JSON list
// both walk them): rigid, K1 Kc at the hip, knee and ankle, the knee at Kd and Ke (running
// only), and Model II rigid. 0 for a row the gait does not sweep.
static int contact_case(sprGait g, int row, sprSmModel* m, sprSmJoint* loc, int* ik) {
  if (g == SPR_GAIT_WALK && (row == 4 || row == 5)) return 0;
  *m = row == 6 ? SPR_SM_MODEL_II : SPR_SM_MODEL_I;
  *loc = row == 0 || row == 6 ? SPR_SM_NONE : row <= 3 ? (sprSmJoint)(row - 1) : SPR_SM_KNEE;
  *ik = row == 0 || row == 6 ? 0 : row <= 3 ? 2 : row == 4 ? 3 : 4;
  return 1;
}

static const Run* find(int group, sprGait g, sprSmModel m, sprSmJoint loc, int ik, double ck) {
  if (ik == 0) loc = SPR_SM_NONE;
  for (int i = 0; i < nruns; i++) {
    const Run* r = &runs[i];
    if (r->group == group && r->gait == g && r->model == m && r->loc == loc && r->ik == ik && r->contact_k == ck)
      return r;
  }
  return NULL;
}

static const Run* X(sprGait g, sprSmModel m, sprSmJoint loc, int ik) {
  return find(GROUP_CROSS, g, m, loc, ik, g_contact_k0);
}

// ---------------------------------------------------------------- output helpers

static void csv_row(FILE* f, const Run* r, const sprWalkResult* w, const char* mode) {
  fprintf(f, "%s,%s,%s,%s,%s,%.6g,%s,%d,%.6g,%.6g,%.6g,%.6g",
          r->group == GROUP_CONTACT ? "contact"
          : r->group == GROUP_MOUNT ? "mount"
                                    : "cross",
          spr_gait_name(r->gait), r->model == SPR_SM_MODEL_II ? "II" : "I", spr_sm_joint_name(r->loc),
          kStiffName[r->ik], r->contact_k, mode, w->fell, w->t_end, w->mean_speed,
          isnan(w->steady_speed) ? 0 : w->steady_speed, w->distance);
  const double* a[6] = {w->impact_torque,     w->impact_power, w->impact_torque_mean,
                        w->impact_power_mean, w->peak_torque,  w->peak_power};
  for (int k = 0; k < 6; k++) fprintf(f, ",%.6g,%.6g,%.6g", a[k][0], a[k][1], a[k][2]);
  fprintf(f, ",%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g", w->nimpact, w->work_positive,
          w->defl_min, w->defl_max, w->defl_rms, w->spring_force_max, w->slip_distance, w->tracking_error,
          w->drift_max[0], w->drift_max[1], w->drift_max[2], w->t_drift, w->energy.work_in, w->energy.residual,
          w->us_per_step);
  fprintf(f, ",%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", w->heel_peak, w->heel_share, w->double_support, w->flight,
          w->impact_grf, w->vcom_min, w->vcom_max);
}

static const char* kCsvHeader =
    "group,gait,model,compliance,stiffness,contact_k,mode,fell,t_end,mean_speed,steady_speed,distance,"
    "impact_torque_hip,impact_torque_knee,impact_torque_ankle,impact_power_hip,impact_power_knee,impact_power_ankle,"
    "impact_torque_mean_hip,impact_torque_mean_knee,impact_torque_mean_ankle,impact_power_mean_hip,"
    "impact_power_mean_knee,impact_power_mean_ankle,peak_torque_hip,peak_torque_knee,peak_torque_ankle,"
    "peak_power_hip,peak_power_knee,peak_power_ankle,impacts,work_positive,defl_min,defl_max,defl_rms,"
    "spring_force_max,slip_distance,tracking_error,drift_max_hip,drift_max_knee,drift_max_ankle,t_drift,work_in,"
    "energy_residual,us_per_step,heel_peak,heel_share,double_support,flight,impact_grf,vcom_min,vcom_max\n";

static double pct(double a, double b) { return 100.0 * (a - b) / b; }

// the findings: a published magnitude ("about", "around") is met within kMagTol1
static const double kMagTol1 = 0.15;
static const char* const kQuoteTorqueInput =
    "With this novel input, we reduced the maximum peak torques in the joints and the speed of our model is from "
    "around 0.9 "
    "m/s (from the **Figure 7**) to around 0.6 m/s, which may be optimized in future works.";
static const char* const kFit1 =
    "none of the seed's results entered a fit: the contact law's stiffness (unpublished) is sprung's choice, swept as "
    "sensitivity; torque input is feedback on the published profiles (its gains chosen so that every case completes "
    "10 s, not to match a result)";

// the mean relative change (%) of the impact peaks at the two joints other than loc
static double others(const sprWalkResult* c, const sprWalkResult* rigid, sprSmJoint loc, int power) {
  double s = 0;
  for (int k = 0; k < 3; k++)
    if (k != (int)loc)
      s += power ? pct(c->impact_power[k], rigid->impact_power[k]) : pct(c->impact_torque[k], rigid->impact_torque[k]);
  return s / 2;
}

static void print_table(sprGait g, sprSmModel m) {
  printf("%s, Model %s (motion input)\n", g == SPR_GAIT_RUN ? "running" : "walking", m == SPR_SM_MODEL_II ? "II" : "I");
  printf("  %-6s %-3s %7s %7s %8s %8s %8s %9s %9s %9s %8s %8s\n", "K1 at", "K", "v m/s", "dist m", "tq hip", "tq knee",
         "tq ank", "P hip", "P knee", "P ank", "defl mm", "tq fall");
  for (int loc = -1; loc < 3; loc++)
    for (int ik = loc < 0 ? 0 : 1; ik < (loc < 0 ? 1 : 5); ik++) {
      const Run* r = X(g, m, (sprSmJoint)loc, ik);
      if (!r || r->st != SPR_OK) continue;
      const sprWalkResult* w = &r->mo;
      printf("  %-6s %-3s %7.3f %7.2f %8.1f %8.1f %8.1f %9.1f %9.1f %9.1f %8.1f %8.2f%s\n",
             loc < 0 ? "none" : kJoint[loc], kStiffName[ik], w->mean_speed, w->distance, w->impact_torque[0],
             w->impact_torque[1], w->impact_torque[2], w->impact_power[0], w->impact_power[1], w->impact_power[2],
             loc < 0 ? 0.0 : 1e3 * w->defl_min, r->tq.t_end, w->fell ? "  FELL" : "");
    }
  printf(
      "  (tq: impact peak torque [N m], P: impact peak power [W], defl: largest K1 compression, tq fall: time the\n"
      "   torque-input replay of the run fell or ended [s])\n\n");
}

// ---------------------------------------------------------------- figures

static int fig_speed(const char* dir) {
  const Run* r = X(SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_NONE, 0);
  if (!r || r->st != SPR_OK) return 0;
  const WalkRecord *a = &r->rec, *b = &r->trec;
  double* am = malloc((size_t)(a->n + 1) * sizeof(double));
  if (!am) return -1;
  walk_moving_average(a->vcom_x, a->n, 114, am); // one stride (1.14 s) at 10 ms
  sprSeries s1[3] = {{"motion input", a->t, a->vcom_x, a->n, 0, 1},
                     {"stride mean", a->t, am, a->n, 1, 1},
                     {"torque input", b->t, b->vcom_x, b->n, 0, 2}};
  sprSeries s2[2] = {{"motion input", a->t, a->com_x, a->n, 0, 1}, {"torque input", b->t, b->com_x, b->n, 0, 2}};
  sprPanel p[2] = {{"CoM forward speed (seed 001 Fig. 7: mean about 0.9 m/s; torque input about 0.6 m/s)", "t [s]",
                    "v [m/s]", s1, 3},
                   {"CoM forward position", "t [s]", "x [m]", s2, 2}};
  char path[1024];
  snprintf(path, sizeof path, "%s/fig7_com_speed.svg", dir);
  sprStatus st = cli_study_figure(path, "Fig. 7: walking, Model I, rigid joints (Ka)", p, 2);
  free(am);
  return st == SPR_OK ? 0 : -1;
}

static int fig_torque_input(const char* dir) {
  const Run* r = X(SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_NONE, 0);
  if (!r || r->st != SPR_OK) return 0;
  const WalkRecord* b = &r->trec;
  sprSeries s[6];
  for (int k = 0; k < 3; k++) {
    s[2 * k] = (sprSeries){kJoint[k], b->t, b->q[k], b->n, 0, k + 1};
    s[2 * k + 1] =
        (sprSeries){k == 0 ? "hip input" : k == 1 ? "knee input" : "ankle input", b->t, b->q_ref[k], b->n, 1, k + 1};
  }
  sprSeries tq[3] = {{"hip", b->t, b->tau[0], b->n, 0, 1},
                     {"knee", b->t, b->tau[1], b->n, 0, 2},
                     {"ankle", b->t, b->tau[2], b->n, 0, 3}};
  sprPanel p[2] = {
      {"right leg: kinematic output under torque input (solid) and the input profile (dashed)", "t [s]", "q [rad]", s,
       6},
      {"the input torques (the motion input's, low-passed, plus the PD; or replayed)", "t [s]", "torque [N m]", tq, 3}};
  char path[1024];
  snprintf(path, sizeof path, "%s/fig8_torque_input.svg", dir);
  return cli_study_figure(path, "Fig. 8: torque input against the kinematic input, walking, Model I, Ka", p, 2) ==
                 SPR_OK
             ? 0
             : -1;
}

static int fig_distance(const char* dir, const char* file, const char* title, sprGait g, const int* iks, int nk,
                        int both_models) {
  sprSeries s[16], v[16];
  double* mv[16] = {0};
  int n = 0;
  char* names[16] = {0};
  for (int mi = 0; mi < (both_models ? 2 : 1); mi++)
    for (int i = 0; i < nk; i++) {
      const Run* r = X(g, mi ? SPR_SM_MODEL_II : SPR_SM_MODEL_I, SPR_SM_KNEE, iks[i]);
      if (!r || r->st != SPR_OK) continue;
      names[n] = malloc(48);
      if (!names[n]) break;
      snprintf(names[n], 48, "Model %s, %s", mi ? "II" : "I", kStiffName[iks[i]]);
      const WalkRecord* a = &r->rec;
      mv[n] = malloc((size_t)(a->n + 1) * sizeof(double));
      if (!mv[n]) break;
      walk_moving_average(a->vcom_x, a->n, g == SPR_GAIT_RUN ? 73 : 114, mv[n]);
      s[n] = (sprSeries){names[n], a->t, a->com_x, a->n, mi, i + 1};
      v[n] = (sprSeries){names[n], a->t, mv[n], a->n, mi, i + 1};
      n++;
    }
  sprPanel p[2] = {{"CoM forward displacement (K1 in the knee; Ka: rigid)", "t [s]", "x [m]", s, n},
                   {"CoM forward speed, mean over one stride", "t [s]", "v [m/s]", v, n}};
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", dir, file);
  sprStatus st = n ? cli_study_figure(path, title, p, 2) : SPR_OK;
  for (int i = 0; i < n; i++) {
    free(names[i]);
    free(mv[i]);
  }
  return st == SPR_OK ? 0 : -1;
}

// impact peaks of each joint against log10 K1, one panel per compliance location (Model I)
static int fig_peaks(const char* dir, sprGait g, int power) {
  double x[3][4], y[3][3][4], rx[2], ry[3][2];
  sprSeries s[3][6];
  sprPanel p[3];
  static const char* const rn[3] = {"hip (rigid)", "knee (rigid)", "ankle (rigid)"};
  const Run* r0 = X(g, SPR_SM_MODEL_I, SPR_SM_NONE, 0);
  if (!r0 || r0->st != SPR_OK) return 0;
  char title[3][96];
  for (int loc = 0; loc < 3; loc++) {
    for (int i = 0; i < 4; i++) {
      const Run* r = X(g, SPR_SM_MODEL_I, (sprSmJoint)loc, i + 1);
      x[loc][i] = log10(kStiff[i + 1]);
      for (int k = 0; k < 3; k++)
        y[loc][k][i] = r && r->st == SPR_OK ? (power ? r->mo.impact_power[k] : r->mo.impact_torque[k]) : NAN;
    }
    for (int k = 0; k < 3; k++) s[loc][k] = (sprSeries){kJoint[k], x[loc], y[loc][k], 4, SPR_SERIES_MARKERS, k + 1};
    snprintf(title[loc], sizeof title[loc], "K1 in the %s: impact peak %s at each joint", kJoint[loc],
             power ? "power" : "torque");
    p[loc] = (sprPanel){title[loc], "log10 K1 [N/m]  (Ke 4.24, Kd 4.46, Kc 4.94, Kb 5.84)",
                        power ? "P [W]" : "torque [N m]", s[loc], 6};
  }
  rx[0] = log10(SPR_SM_KE);
  rx[1] = log10(SPR_SM_KB);
  for (int k = 0; k < 3; k++) {
    ry[k][0] = ry[k][1] = power ? r0->mo.impact_power[k] : r0->mo.impact_torque[k];
    for (int loc = 0; loc < 3; loc++) s[loc][3 + k] = (sprSeries){rn[k], rx, ry[k], 2, 1, k + 1};
  }
  char path[1024], t[128];
  snprintf(path, sizeof path, "%s/peaks_%s_%s.svg", dir, power ? "power" : "torque", spr_gait_name(g));
  snprintf(t, sizeof t, "%s: impact %s peaks against K1 stiffness, Model I (dashed: all joints rigid)",
           g == SPR_GAIT_RUN ? "running" : "walking", power ? "power" : "torque");
  return cli_study_figure(path, t, p, 3) == SPR_OK ? 0 : -1;
}

// ---------------------------------------------------------------- "knee best": the readings

// Seed 001 4.2 names the knee the best location of K1 without defining the score. The readings
// (lower is better; the location with the lowest score wins): `meant` marks the ones the
// sentence names ("benefits to the other joints by reducing the peaks due to the impact").
enum { BEST_OTHERS_MEAN, BEST_OTHERS_SUM, BEST_ALL_SUM, BEST_OWN, BEST_GRF, BEST_WORK, NBEST };
static const struct {
  const char* name;
  const char* what;
  int per_quantity; // scored on torque and on power separately
  int meant;
} kBest[NBEST] = {
    {"others-mean", "mean relative change of the two other joints' impact peaks", 1, 1},
    {"others-sum", "relative change of the sum of the two other joints' impact peaks", 1, 1},
    {"all-sum", "sum of all three joints' impact peaks (N m or W)", 1, 0},
    {"own", "relative change of the compliant joint's own impact peak", 1, 0},
    {"grf", "largest ground reaction force of a foot at impact", 0, 0},
    {"work", "positive work of the joint drives over the run", 0, 0},
};

static double best_score(int b, const sprWalkResult* c, const sprWalkResult* r0, int loc, int pw) {
  const double *v = pw ? c->impact_power : c->impact_torque, *v0 = pw ? r0->impact_power : r0->impact_torque;
  double s = 0, s0 = 0;
  switch (b) {
    case BEST_OTHERS_MEAN: return others(c, r0, (sprSmJoint)loc, pw);
    case BEST_OTHERS_SUM:
      for (int k = 0; k < 3; k++)
        if (k != loc) s += v[k], s0 += v0[k];
      return pct(s, s0);
    case BEST_ALL_SUM: return v[0] + v[1] + v[2];
    case BEST_OWN: return pct(v[loc], v0[loc]);
    case BEST_GRF: return c->impact_grf;
    default: return c->work_positive;
  }
}

// the location (SPR_SM_HIP, _KNEE, _ANKLE) that scores lowest under reading b
static int best_location(int b, const sprWalkResult* r0, const sprWalkResult* const rl[3], int pw) {
  int w = 0;
  double sw = best_score(b, rl[0], r0, 0, pw);
  for (int l = 1; l < 3; l++) {
    double sl = best_score(b, rl[l], r0, l, pw);
    if (sl < sw) w = l, sw = sl;
  }
  return w;
}

// ---------------------------------------------------------------- the study

// ---------------------------------------------------------------- --sensitivity

// The reduced case set each value is run on (motion input; the torque replay only for rows that
// ask for it): what the findings and the foot metrics rest on, not the whole cross analysis.
// walking Model I rigid, hip/knee/ankle Kc (4.2 walking, the foot metrics), Model II rigid (4.3);
// running Model I rigid, knee Kc, Kd, Ke (4.4)
static const struct {
  sprGait g;
  sprSmModel m;
  sprSmJoint loc;
  int ik;
} kSensCase[] = {
    {SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_NONE, 0},  {SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_HIP, 2},
    {SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_KNEE, 2},  {SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_ANKLE, 2},
    {SPR_GAIT_WALK, SPR_SM_MODEL_II, SPR_SM_NONE, 0}, {SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_NONE, 0},
    {SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, 2},   {SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, 3},
    {SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, 4},
};
enum { NSCASE = (int)(sizeof kSensCase / sizeof kSensCase[0]) };
enum { SC_W0, SC_WH, SC_WK, SC_WA, SC_W2, SC_R0, SC_RKC, SC_RKD, SC_RKE };

// the metrics printed per value: what moves (one list; NAN where the runs are missing)
typedef const Run* SensRuns[NSCASE];
static double sm_knee_best_walk(const SensRuns r) {
  const sprWalkResult* rl[3] = {&r[SC_WH]->mo, &r[SC_WK]->mo, &r[SC_WA]->mo};
  return (best_location(BEST_OTHERS_MEAN, &r[SC_W0]->mo, rl, 0) == SPR_SM_KNEE) +
         (best_location(BEST_OTHERS_MEAN, &r[SC_W0]->mo, rl, 1) == SPR_SM_KNEE);
}
static double sm_walk_speed(const SensRuns r) { return r[SC_W0]->mo.mean_speed; }
static double sm_walk_slip(const SensRuns r) { return r[SC_W0]->mo.slip_distance; }
static double sm_walk_vswing(const SensRuns r) { return r[SC_W0]->mo.vcom_max - r[SC_W0]->mo.vcom_min; }
static double sm_walk_heel(const SensRuns r) { return 100 * r[SC_W0]->mo.heel_share; }
static double sm_walk_double(const SensRuns r) { return 100 * r[SC_W0]->mo.double_support; }
static double sm_walk_flight(const SensRuns r) { return 100 * r[SC_W0]->mo.flight; }
static double sm_walk_tq(const SensRuns r) {
  const double* v = r[SC_W0]->mo.impact_torque;
  return v[0] + v[1] + v[2];
}
static double sm_m2_m1(const SensRuns r) { return r[SC_W2]->mo.distance - r[SC_W0]->mo.distance; }
static double sm_run_speed(const SensRuns r) { return r[SC_R0]->mo.mean_speed; }
static double sm_run_kc(const SensRuns r) { return r[SC_RKC]->mo.distance; }
static double sm_run_kd(const SensRuns r) { return r[SC_RKD]->mo.distance; }
static double sm_run_ke(const SensRuns r) { return r[SC_RKE]->mo.distance; }
static double sm_walk_tq_fall(const SensRuns r) { return r[SC_W0]->tq.t_end; }
static double sm_walk_tq_dist(const SensRuns r) { return r[SC_W0]->tq.t_end > 0 ? r[SC_W0]->tq.distance : NAN; }
static double sm_walk_tq_peak(const SensRuns r) {
  const sprWalkResult* w = &r[SC_W0]->tq;
  return w->t_end > 0 ? fmax(w->peak_torque[0], fmax(w->peak_torque[1], w->peak_torque[2])) : NAN;
}
static const struct {
  const char* name;
  const char* what;
  double (*f)(const SensRuns r);
} kSensMetric[] = {
    {"walk v", "walking Ka mean CoM speed, m/s (seed: about 0.9)", sm_walk_speed},
    {"v swing", "walking Ka: fastest minus slowest CoM forward speed, m/s", sm_walk_vswing},
    {"slip m", "walking Ka: the feet's slip while loaded, m", sm_walk_slip},
    {"heel %", "walking Ka: heel share of the feet's impulse, %", sm_walk_heel},
    {"dbl %", "walking Ka: double support, % of the time (human data about 25)", sm_walk_double},
    {"fly %", "walking Ka: flight, % of the time (human walking 0)", sm_walk_flight},
    {"tq sum", "walking Ka: sum of the three joints' impact torque peaks, N m", sm_walk_tq},
    {"knee4.2", "walking Kc: torque and power cases where the knee is best (others-mean), of 2", sm_knee_best_walk},
    {"II-I m", "walking Ka: Model II distance minus Model I, m (4.3: negative)", sm_m2_m1},
    {"run v", "running Ka mean CoM speed, m/s", sm_run_speed},
    {"run Kc", "running knee Kc distance in the run, m", sm_run_kc},
    {"run Kd", "running knee Kd distance, m (4.4: above Kc)", sm_run_kd},
    {"run Ke", "running knee Ke distance, m (4.4: above Kd, seed about 25 in 10 s)", sm_run_ke},
    {"tq fall", "walking Ka torque input: time it fell or ended, s (rows with the replay)", sm_walk_tq_fall},
    {"tq dist", "walking Ka torque input: distance, m (rows with torque input; motion input 9.9 in 10 s)",
     sm_walk_tq_dist},
    {"tq peak", "walking Ka torque input: largest joint torque, N m (motion input 574)", sm_walk_tq_peak},
};
enum { NSMETRIC = (int)(sizeof kSensMetric / sizeof kSensMetric[0]) };

static const char* sens_name(const void* ctx, int i) {
  (void)ctx;
  return kSens[i].name;
}

static int sensitivity(const char* dir, const char* data, double duration, int jobs, int fresh, const char* const* vary,
                       int nvary) {
  for (int v = 0; v < nvary; v++) {
    int known = 0;
    for (int c = 0; c < NSENS; c++) known |= !strcmp(vary[v], kSens[c].name);
    if (!known) {
      char list[512];
      cli_error("--vary '%s' is not an unpublished choice of seed 001 (%s; see `sprung study seed001 --help`)", vary[v],
                cli_name_list(list, sizeof list, sens_name, NULL, NSENS));
      return CLI_USAGE;
    }
  }
  nruns = 0;
  for (int c = 0; c < NSENS; c++) {
    int on = nvary == 0;
    for (int v = 0; v < nvary; v++) on |= !strcmp(vary[v], kSens[c].name);
    if (!on) continue;
    for (int v = 0; kSens[c].values[v]; v++)
      for (int k = 0; k < NSCASE; k++) {
        int i = add(GROUP_CROSS, kSensCase[k].g, kSensCase[k].m, kSensCase[k].loc, kSensCase[k].ik, g_contact_k0, 0);
        if (i < 0) {
          cli_error("out of memory");
          return CLI_FAIL;
        }
        runs[i].sens = c + 1;
        runs[i].sval = v;
      }
  }
  printf(
      "seed 001: sensitivity to the choices the document does not publish (each varied alone from the\n"
      "defaults; per value %d motion-input runs of %g s: walking Model I rigid and hip/knee/ankle Kc, Model II\n"
      "rigid; running Model I rigid and knee Kc/Kd/Ke). %d runs on %d thread%s.\n\n",
      NSCASE, duration, nruns, jobs, jobs == 1 ? "" : "s");
  fflush(stdout);
  static const char* const kP[7] = {"choice", "value", "gait", "model", "compliance", "stiffness", "duration"};
  const char* const shared[4] = {"--data", data, "--backend", spr_backend_name(g_backend)}; // the cache's identity
  char dbpath[1024], err[1024];
  snprintf(dbpath, sizeof dbpath, "%s/sensitivity.db", dir);
  Sweep sw;
  int rc = CLI_OK;
  if (sweep_define(&sw, "study seed001 --sensitivity", dbpath, 7, kP, 4, shared, err, sizeof err)) {
    cli_error("%s", err);
    return CLI_FAIL;
  }
  for (int i = 0; i < nruns; i++) {
    const Run* r = &runs[i];
    char du[32];
    study_num_text(duration, du, sizeof du);
    const char* v[7] = {kSens[r->sens - 1].name,
                        kSens[r->sens - 1].values[r->sval],
                        spr_gait_name(r->gait),
                        r->model == SPR_SM_MODEL_II ? "II" : "I",
                        spr_sm_joint_name(r->loc),
                        kStiffName[r->ik],
                        du};
    if (sweep_add_point(&sw, v) != i) {
      cli_error("out of memory");
      sweep_free(&sw);
      return CLI_FAIL;
    }
  }
  Plan plan = {runs, data, duration, NULL};
  SweepDb* db = NULL;
  SweepExec x;
  if (study_db_run(&sw, fresh, jobs, run_point, &plan, &db, &x)) {
    sweep_free(&sw);
    return CLI_FAIL;
  }
  for (int i = 0; i < nruns; i++) read_run(db, &sw, i, &runs[i]);
  sweep_db_close(db);
  for (int i = 0; i < nruns; i++)
    if (runs[i].st != SPR_OK) {
      char lab[160];
      cli_error("%s = %s, %s: %s", kSens[runs[i].sens - 1].name, kSens[runs[i].sens - 1].values[runs[i].sval],
                run_label(&runs[i], lab, sizeof lab), runs[i].err);
      rc = CLI_FAIL;
    }
  // the metric of each row and value; the range over a row is how much the choice moves it
  double range[NSENS][NSMETRIC];
  char path[1024];
  FILE* js = cli_open_out(path, sizeof path, dir, "seed001_sensitivity.json");
  if (!js) rc = CLI_FAIL;
  // the document is built as the table prints, and written at the end
  cJSON* doc = js ? cJSON_CreateObject() : NULL;
  sj_add_str(doc, "study", "seed001");
  sj_add_str(doc, "backend", spr_backend_name(g_backend));
  cJSON* sens = sj_add_arr(doc, "sensitivity");
  for (int c = 0; c < NSENS; c++) {
    int have = 0;
    for (int i = 0; i < nruns; i++) have |= runs[i].sens == c + 1;
    for (int k = 0; k < NSMETRIC; k++) range[c][k] = NAN;
    if (!have) continue;
    printf("%s: %s\n  %-8s", kSens[c].name, kSens[c].what, "value");
    for (int k = 0; k < NSMETRIC; k++) printf(" %8s", kSensMetric[k].name);
    putchar('\n');
    cJSON* row = sj_add_obj(sens, NULL);
    sj_add_str(row, "name", kSens[c].name);
    sj_add_str(row, "what", kSens[c].what);
    cJSON* values = sj_add_arr(row, "values");
    double lo[NSMETRIC], hi[NSMETRIC];
    for (int k = 0; k < NSMETRIC; k++) lo[k] = INFINITY, hi[k] = -INFINITY;
    for (int v = 0; kSens[c].values[v]; v++) {
      SensRuns rr;
      int ok = 1;
      for (int k = 0; k < NSCASE; k++) {
        rr[k] = NULL;
        for (int i = 0; i < nruns; i++)
          if (runs[i].sens == c + 1 && runs[i].sval == v && runs[i].gait == kSensCase[k].g &&
              runs[i].model == kSensCase[k].m && runs[i].loc == kSensCase[k].loc && runs[i].ik == kSensCase[k].ik)
            rr[k] = &runs[i];
        ok = ok && rr[k] && rr[k]->st == SPR_OK;
      }
      printf("  %-8s", kSens[c].values[v]);
      cJSON* val = sj_add_obj(values, NULL);
      sj_add_str(val, "value", kSens[c].values[v]);
      for (int k = 0; k < NSMETRIC; k++) {
        double m = ok ? kSensMetric[k].f(rr) : NAN;
        if (isfinite(m))
          printf(" %8.3g", m);
        else
          printf(" %8s", "-");
        sj_add_num_digits(val, kSensMetric[k].name, m, 6);
        if (isfinite(m)) lo[k] = fmin(lo[k], m), hi[k] = fmax(hi[k], m);
      }
      int fell = 0;
      for (int k = 0; k < NSCASE; k++) fell |= rr[k] && rr[k]->mo.fell;
      printf("%s\n", fell ? "  (a run fell)" : "");
      sj_add_bool(val, "fell", fell);
    }
    printf("  %-8s", "moves by");
    for (int k = 0; k < NSMETRIC; k++) {
      range[c][k] = hi[k] >= lo[k] ? hi[k] - lo[k] : NAN;
      if (isfinite(range[c][k]))
        printf(" %8.3g", range[c][k]);
      else
        printf(" %8s", "-");
    }
    printf("\n\n");
  }
  // per metric: the choice that moves it most
  printf("which choice moves each metric most (range over its values)\n");
  for (int k = 0; k < NSMETRIC; k++) {
    int w = -1;
    for (int c = 0; c < NSENS; c++)
      if (isfinite(range[c][k]) && (w < 0 || range[c][k] > range[w][k])) w = c;
    if (w >= 0)
      printf("  %-8s %-74s %-16s %.3g\n", kSensMetric[k].name, kSensMetric[k].what, kSens[w].name, range[w][k]);
  }
  if (js) {
    cJSON* metrics = sj_add_arr(doc, "metrics");
    for (int k = 0; k < NSMETRIC; k++) {
      cJSON* o = sj_add_obj(metrics, NULL);
      sj_add_str(o, "name", kSensMetric[k].name);
      sj_add_str(o, "what", kSensMetric[k].what);
    }
    if (study_write_json(js, path, doc)) rc = CLI_FAIL;
  }
  cJSON_Delete(doc);
  printf("\nwrote %s/seed001_sensitivity.json; %d run now, %d from the database %s\n", dir, x.ran, x.skipped,
         sw.database);
  sweep_free(&sw);
  return rc;
}

typedef struct {
  StudyCommon c;
  const char* data;
  double duration;
  int contact, sens, nvary;
  const char* vary[16];
  CliIntegrator ci;
} Seed001Args;

static void seed001_choices(FILE* out) {
  fputs("The unpublished choices --sensitivity varies (--vary NAME):\n", out);
  for (int c = 0; c < NSENS; c++) {
    fprintf(out, "  %-16s %s; values", kSens[c].name, kSens[c].what);
    for (int v = 0; kSens[c].values[v]; v++) fprintf(out, " %s", kSens[c].values[v]);
    fputc('\n', out);
  }
}

#define OFF(m) offsetof(Seed001Args, m)
static const CliOpt kSeed001Opts[] = {
    {.kind = CLI_OPT_GROUP, .group = study_runs_group, .off = OFF(c)},
    {.name = "--duration",
     .kind = CLI_OPT_NUMBER,
     .off = OFF(duration),
     .meta = "S",
     .unit = "s",
     .lim = CLI_GT_LO | CLI_LE_HI,
     .lo = 0,
     .hi = 600,
     .why = "must be in (0, 600] s",
     .help = "simulated time per run, s",
     .dflt = "10, as in seed 001"},
    {.name = "--no-contact",
     .kind = CLI_OPT_UNFLAG,
     .off = OFF(contact),
     .help = "skip the contact-stiffness sensitivity runs"},
    {.kind = CLI_OPT_GROUP,
     .group = cli_integrator_group,
     .off = OFF(ci),
     .help = "(default euler; the adaptive ones take the gait's step as output period)"},
    {.name = "--sensitivity",
     .kind = CLI_OPT_FLAG,
     .off = OFF(sens),
     .help = "instead of the study: vary each choice seed 001 does not publish over its plausible values (on a "
             "reduced set of runs) and print how far each metric moves; the runs are recorded in DIR/sensitivity.db, "
             "the table in DIR/seed001_sensitivity.json"},
    {.name = "--vary",
     .kind = CLI_OPT_LIST,
     .off = OFF(vary),
     .count_off = OFF(nvary),
     .max = 16,
     .meta = "NAME",
     .help = "with --sensitivity: only this choice (the choices are listed below)"},
    {.name = "--data",
     .kind = CLI_OPT_STRING,
     .off = OFF(data),
     .meta = "DIR",
     .help = "data directory holding gait/*.csv"},
    {.name = NULL}};
#undef OFF

const CliSpec study_seed001_spec = {
    .name = "study seed001",
    .usage =
        "usage: sprung study seed001 [--out DIR] [--duration S] [--jobs N] [--fresh] [--no-contact] [--data DIR]\n"
        "                             [--sensitivity [--vary NAME]...]",
    .opts = kSeed001Opts,
    .epilog =
        "\nThe runs are recorded one by one in DIR/runs.db (SQLite, table runs, one row per run with its JSON);\n"
        "a rerun runs only the ones missing there, and the tables and figures are read back from it.\n",
    .epilog_fn = seed001_choices,
};

int study_seed001(int argc, char** argv) {
  const sprStandardManParams pd = spr_standard_man_default();
  Seed001Args args;
  memset(&args, 0, sizeof args);
  args.c = (StudyCommon){"study-seed001", (int)sysconf(_SC_NPROCESSORS_ONLN), 0, SPR_BACKEND_BULLET};
  args.duration = 10.0;
  args.contact = 1;
  args.ci = (CliIntegrator){pd.integrator, pd.rtol, pd.atol, 0};
  const int parsed = cli_parse(&study_seed001_spec, argc, argv, &args);
  if (parsed) return parsed == CLI_HELP_SHOWN ? CLI_OK : parsed;
  const char *dir = args.c.dir, *data = args.data;
  const double duration = args.duration;
  int jobs = args.c.jobs;
  const int contact = args.contact, fresh = args.c.fresh, sens = args.sens, nvary = args.nvary;
  const char* const* vary = args.vary;
  const CliIntegrator ci = args.ci;
  g_backend = (sprBackendType)args.c.backend;
  if (jobs < 1) jobs = 1;
  if (mkdir(dir, 0777) != 0 && access(dir, W_OK) != 0) {
    cli_error("cannot create or write the output folder '%s'", dir);
    return CLI_FAIL;
  }
  data = cli_data_dir(data, argv[0]);
  sprStandardManParams p0 = spr_standard_man_default();
  g_contact_k0 = p0.contact.k;
  // fail early, with the loader's message, if the data cannot be read
  {
    char err[512];
    sprSpec* s = spr_spec_new();
    p0.data_dir = data;
    sprStandardMan* sm = spr_standard_man_build(s, &p0, err, sizeof err);
    spr_spec_free(s);
    if (!sm) {
      cli_error("%s", err);
      return CLI_FAIL;
    }
    spr_standard_man_free(sm);
  }
  if (nvary && !sens) {
    cli_error("--vary needs --sensitivity");
    return CLI_USAGE;
  }
  if (sens) {
    int rc = sensitivity(dir, data, duration, jobs, fresh, vary, nvary);
    free(runs);
    runs = NULL;
    nruns = cap = 0;
    return rc;
  }
  const double t0 = cli_wall_seconds();

  // the cross analysis: rigid, and K1 at hip, knee, ankle with Kb..Ke; walking and running; Model I and II
  nruns = 0;
  for (int g = 0; g < 2; g++)
    for (int m = 1; m <= 2; m++) {
      add(GROUP_CROSS, (sprGait)g, (sprSmModel)m, SPR_SM_NONE, 0, g_contact_k0, 1);
      for (int loc = 0; loc < 3; loc++)
        for (int ik = 1; ik < 5; ik++)
          add(GROUP_CROSS, (sprGait)g, (sprSmModel)m, (sprSmJoint)loc, ik, g_contact_k0, loc == SPR_SM_KNEE);
    }
  // contact stiffness: a third and three times the preset's, for the runs the findings rest on
  const double kc[2] = {g_contact_k0 / 3, 3 * g_contact_k0};
  if (contact)
    for (int c = 0; c < 2; c++)
      for (int g = 0; g < 2; g++)
        for (int row = 0; row < 7; row++) {
          sprSmModel m;
          sprSmJoint loc;
          int ik;
          if (contact_case((sprGait)g, row, &m, &loc, &ik)) add(GROUP_CONTACT, (sprGait)g, m, loc, ik, kc[c], 0);
        }
  // K1 as the mount: the runs findings 4.2 (Kc) and 4.4 (running Kc, Kd, Ke) rest on
  for (int g = 0; g < 2; g++) {
    for (int loc = 0; loc < 3; loc++) add(GROUP_MOUNT, (sprGait)g, SPR_SM_MODEL_I, (sprSmJoint)loc, 2, g_contact_k0, 0);
    if (g == SPR_GAIT_RUN)
      for (int ik = 3; ik < 5; ik++) add(GROUP_MOUNT, (sprGait)g, SPR_SM_MODEL_I, SPR_SM_KNEE, ik, g_contact_k0, 0);
  }
  if (!runs) {
    cli_error("out of memory");
    return CLI_FAIL;
  }

  printf("seed 001: the standard-man biped with a compliant hip, knee or ankle, re-run by sprung %s\n\n",
         SPRUNG_VERSION_STRING);
  printf(
      "model: 70 kg, 1.72 m (Winter Table 4.1 segments, docs/guide/robots.md), trunk on a wall (x, z only); K1 =\n"
      "spring plugin on a prismatic joint along the proximal segment, damping %.1f N s/m; heel and toe spheres\n"
      "on the standard_man ground (k %.3g N/m, c %.3g N s/m per sphere, damping while compressing, stick-slip\n"
      "continuous friction mu_k %.1f, mu_s %.1f, v %.2f m/s); profiles: 8-harmonic Fourier fits of Winter walking\n"
      "(stride 1.1396 s) and Fukuchi 2017 running (stride 0.7335 s); dt 1e-4 s walking, 5e-5 s running,\n"
      "%s%s, %s backend; %g s per run.\n"
      "%d runs on %d thread%s (each a motion-input run and the replay of its torques as torque input).\n\n",
      p0.damping, p0.contact.k, p0.contact.c, p0.contact.mu_k, p0.contact.mu_s, p0.contact.v_trans,
      ci.integrator == SPR_INTEGRATOR_EULER ? "semi-implicit Euler" : spr_integrator_name(ci.integrator),
      spr_integrator_adaptive(ci.integrator) ? " (the step is the output period)" : "", spr_backend_name(g_backend),
      duration, nruns, jobs, jobs == 1 ? "" : "s");
  // the choices seed 001 leaves open, and why (docs/guide/robots.md)
  printf(
      "K1 is seed 001's elastomer mount: %s, with a hard stop at %g N (8 mm at Kc, as the mount's 700 N, 8 mm;\n"
      "Kb %.1f, Kd %.0f, Ke %.0f mm: the series of mounts shares the load). Joint stops: each revolute is limited to "
      "its\n"
      "input's range +- %.0f deg, critically damped 50 Hz stops; joint damping %g N m s/rad.\n",
      p0.k1_one_sided ? "compression only (it pushes, and is held at its free length in extension)"
                      : "linear both ways",
      p0.k1_stop_force, 1e3 * p0.k1_stop_force / SPR_SM_KB, 1e3 * p0.k1_stop_force / SPR_SM_KD,
      1e3 * p0.k1_stop_force / SPR_SM_KE, p0.stop_margin * 180 / M_PI, p0.joint_damping);
  printf(
      "Torque input (the basis of the 4.2-5 verdicts; motion input beside them): feedback on the published\n"
      "profiles alone, no recorded torques: tau = kp (q_ref - q) + kd (qd_ref - qd) + the leg's measured load\n"
      "(the distal segments' weight less the moment of the foot's contact forces about the joint), low-passed\n"
      "at 12 stride harmonics; kp %g / %g / %g N m/rad, kd %g / %g / %g N m s/rad (hip / knee / ankle). After\n"
      "each touchdown the stance law makes the leg a spring-damper along its hip-ankle axis (quarter period\n"
      "1.5 x the profile's knee-yield time on the body's mass, twice critical damping; docs/guide/robots.md).\n\n",
      kFbKp[0], kFbKp[1], kFbKp[2], kFbKd[0], kFbKd[1], kFbKd[2]);
  fflush(stdout);

  // every run is a point of a sweep recorded in DIR/runs.db; the results are read back from it
  static const char* const kParams[10] = {"gait",     "model",  "compliance", "stiffness",   "contact_k",
                                          "duration", "series", "k1",         "integration", "torque_input"};
  const char* const shared[4] = {"--data", data, "--backend", spr_backend_name(g_backend)}; // the cache's identity
  char dbpath[1024], err[1024];
  snprintf(dbpath, sizeof dbpath, "%s/runs.db", dir);
  Sweep sw;
  if (sweep_define(&sw, "study seed001", dbpath, 10, kParams, 4, shared, err, sizeof err)) {
    cli_error("%s", err);
    free(runs);
    runs = NULL;
    nruns = cap = 0;
    return CLI_FAIL;
  }
  for (int i = 0; i < nruns; i++) {
    const Run* r = &runs[i];
    char ck[32], du[32], rt[32], at[32], in[128];
    study_num_text(r->contact_k, ck, sizeof ck);
    study_num_text(duration, du, sizeof du);
    study_num_text(ci.rtol, rt, sizeof rt);
    study_num_text(ci.atol, at, sizeof at);
    if (spr_integrator_adaptive(ci.integrator))
      snprintf(in, sizeof in, "%s rtol=%s atol=%s", spr_integrator_name(ci.integrator), rt, at);
    else
      snprintf(in, sizeof in, "%s", spr_integrator_name(ci.integrator));
    const char* v[10] = {spr_gait_name(r->gait),
                         r->model == SPR_SM_MODEL_II ? "II" : "I",
                         spr_sm_joint_name(r->loc),
                         kStiffName[r->ik],
                         ck,
                         du,
                         r->record ? "yes" : "no",
                         r->group == GROUP_MOUNT ? "mount" : "linear",
                         in,
                         kTorqueInput};
    if (sweep_add_point(&sw, v) != i) {
      cli_error("out of memory");
      sweep_free(&sw);
      free(runs);
      runs = NULL;
      nruns = cap = 0;
      return CLI_FAIL;
    }
  }
  Plan plan = {runs, data, duration, &ci};
  SweepDb* db = NULL;
  SweepExec x;
  if (study_db_run(&sw, fresh, jobs, run_point, &plan, &db, &x)) {
    sweep_free(&sw);
    free(runs);
    runs = NULL;
    nruns = cap = 0;
    return CLI_FAIL;
  }
  const double t_runs = cli_wall_seconds() - t0;
  for (int i = 0; i < nruns; i++) read_run(db, &sw, i, &runs[i]);
  sweep_db_close(db);

  int rc = CLI_OK;
  for (int i = 0; i < nruns; i++)
    if (runs[i].st != SPR_OK) {
      char lab[160];
      cli_error("%s: %s", run_label(&runs[i], lab, sizeof lab), runs[i].err);
      rc = CLI_FAIL;
    }

  // ---- 4.1 model validation (Figs. 7, 8)
  const Run* rw = X(SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_NONE, 0);
  const Run* rr = X(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_NONE, 0);
  printf("4.1 model validation: walking, Model I, rigid joints (Ka)\n");
  if (rw && rw->st == SPR_OK) {
    printf(
        "  motion input: mean CoM speed %.3f m/s (seed 001 Fig. 7: about 0.9 m/s), %.2f m in %.0f s; the\n"
        "    prescribed accelerations are met to %.2g rad/s^2 (round-off), the angles exactly\n",
        rw->mo.mean_speed, rw->mo.distance, rw->mo.t_end, rw->mo.tracking_error);
    printf(
        "  torque input (%s): %s; %.2f m at %.3f m/s%s; a joint is first 5 deg off its input\n"
        "    after %.3f s; largest drift hip %.1f, knee %.1f, ankle %.1f deg, rms %.1f, %.1f, %.1f deg; seed: it walks "
        "on\n"
        "    at about 0.6 m/s, Fig. 8 close to the input\n",
        "feedback on the profile", rw->tq.fell ? "falls" : "stays up", rw->tq.distance, rw->tq.mean_speed,
        rw->tq.fell ? " until then" : "", rw->tq.t_drift, rw->tq.drift_max[0] * 180 / M_PI,
        rw->tq.drift_max[1] * 180 / M_PI, rw->tq.drift_max[2] * 180 / M_PI, rw->tq.drift_rms[0] * 180 / M_PI,
        rw->tq.drift_rms[1] * 180 / M_PI, rw->tq.drift_rms[2] * 180 / M_PI);
    if (rw->tq.fell) printf("    (%s)\n", rw->tq.message);
  }
  if (rr && rr->st == SPR_OK)
    printf(
        "  running, Model I, Ka, motion input: %.3f m/s, %.2f m (the data's speed 3.5 m/s); torque input %s %.2f s\n",
        rr->mo.mean_speed, rr->mo.distance, rr->tq.fell ? "falls at" : "stays up for the whole run,", rr->tq.t_end);
  putchar('\n');
  // ---- the foot: where the load goes (human walking: heel strike, double support about 25 %)
  printf("foot loading (motion input, after the first cycle; heel: the spheres behind the ankle)\n");
  printf("  %-8s %-5s %-9s %8s %8s %7s %7s %7s %15s\n", "gait", "model", "K1", "heel kN", "heel %", "dbl %", "fly %",
         "slip m", "CoM v m/s");
  for (int g = 0; g < 2; g++)
    for (int row = 0; row < 3; row++) {
      const Run* r = row == 2 ? X((sprGait)g, SPR_SM_MODEL_I, SPR_SM_KNEE, 2)
                              : X((sprGait)g, row ? SPR_SM_MODEL_II : SPR_SM_MODEL_I, SPR_SM_NONE, 0);
      if (!r || r->st) continue;
      const sprWalkResult* w = &r->mo;
      printf("  %-8s %-5s %-9s %8.2f %8.1f %7.1f %7.1f %7.3f %5.2f (%.2f-%.2f)\n", g ? "running" : "walking",
             row == 1 ? "II" : "I", row == 2 ? "knee Kc" : "none", 1e-3 * w->heel_peak, 100 * w->heel_share,
             100 * w->double_support, 100 * w->flight, w->slip_distance, w->mean_speed, w->vcom_min, w->vcom_max);
    }
  printf("  (the default foot and pelvis; `sprung study seed001 --sensitivity` varies them)\n\n");

  // ---- 4.2-4.4 the cross analysis
  printf(
      "4.2 cross analysis: K1 in one joint kind (both legs), the others rigid; peaks within 50 ms of each "
      "touchdown\n\n");
  for (int g = 0; g < 2; g++)
    for (int m = 1; m <= 2; m++) print_table((sprGait)g, (sprSmModel)m);

  // ---- the findings
  Finding f[24], fm[16];
  memset(f, 0, sizeof f);
  memset(fm, 0, sizeof fm);
  int nf = 0, nfm = 0;
  // 4.2's counts per reading, per drive (0 motion, 1 torque), for the JSON
  int kb_total[2][NBEST][2], kb_knee[2][NBEST][2];
  for (int drive = 1; drive >= 0; drive--) {
    // 4.2-5 on torque input (the basis of the verdicts, as in seed 001 4.2-4.4) and, beside them,
    // on motion input
    g_drive = drive;
    Finding* const F_ = drive ? f : fm;
    int nf_ = 0;
    printf("---- 4.2-5 on %s\n\n", drive ? "TORQUE input (the verdicts)" : "motion input (beside them)");
    {
      // 1: "the best location of the compliant element is in the knee joint as it brings greater
      // benefits to the other joints by reducing the peaks due to the impact with the ground". The
      // seed's cross analysis uses Ka, Kb and Kc (section 4.2): the verdict is taken there; Kd and
      // Ke are shown as well. The seed never says how "best" is scored: every reading in kBest is
      // counted, and the verdict comes from the readings the sentence names (kBest[].meant)
      int total[NBEST][2] = {{0}}, knee[NBEST][2] = {{0}};
      char d[NBEST][400] = {""};
      size_t len[NBEST] = {0};
      printf("4.2 in detail: which K1 location reduces the other two joints' impact peaks most (mean change %%)\n");
      for (int g = 0; g < 2; g++)
        for (int ik = 1; ik < 5; ik++)
          for (int pw = 0; pw < 2; pw++) {
            const Run* r0 = X((sprGait)g, SPR_SM_MODEL_I, SPR_SM_NONE, 0);
            const Run *rh = X((sprGait)g, SPR_SM_MODEL_I, SPR_SM_HIP, ik),
                      *rk = X((sprGait)g, SPR_SM_MODEL_I, SPR_SM_KNEE, ik),
                      *ra = X((sprGait)g, SPR_SM_MODEL_I, SPR_SM_ANKLE, ik);
            if (!r0 || !rh || !rk || !ra || r0->st || rh->st || rk->st || ra->st) continue;
            const sprWalkResult* rl[3] = {WR(rh), WR(rk), WR(ra)};
            double h = others(WR(rh), WR(r0), SPR_SM_HIP, pw), k = others(WR(rk), WR(r0), SPR_SM_KNEE, pw),
                   a = others(WR(ra), WR(r0), SPR_SM_ANKLE, pw);
            printf("  %-7s %s %-6s  hip %+7.1f  knee %+7.1f  ankle %+7.1f  -> %-5s%s\n", g ? "running" : "walking",
                   kStiffName[ik], pw ? "power" : "torque", h, k, a, kJoint[best_location(0, WR(r0), rl, pw)],
                   ik <= 2 ? "" : "   (beyond the seed's 4.2)");
            for (int b = 0; b < NBEST; b++) {
              if (!kBest[b].per_quantity && pw) continue; // one case per gait and stiffness
              int w = best_location(b, WR(r0), rl, pw), in = ik <= 2;
              for (int set = 0; set < 2; set++)
                if (set || in) {
                  total[b][set]++;
                  knee[b][set] += w == SPR_SM_KNEE;
                }
              if (in && w != SPR_SM_KNEE && len[b] < sizeof d[b] - 60)
                len[b] += (size_t)snprintf(d[b] + len[b], sizeof d[b] - len[b], "%s%s %s%s%s: %s", len[b] ? "; " : "",
                                           g ? "run" : "walk", kStiffName[ik], kBest[b].per_quantity ? " " : "",
                                           kBest[b].per_quantity ? (pw ? "power" : "torque") : "", kJoint[w]);
            }
          }
      putchar('\n');
      printf("4.2 under each reading of \"best\" (knee best in n of the cases: the seed's Kb, Kc | all of Kb..Ke)\n");
      for (int b = 0; b < NBEST; b++)
        printf("  %-11s %2d of %2d | %2d of %2d  %s%s\n", kBest[b].name, knee[b][0], total[b][0], knee[b][1],
               total[b][1], kBest[b].what, kBest[b].meant ? "  [the reading the sentence names]" : "");
      printf(
          "  (the sentence credits the knee with \"greater benefits to the other joints by reducing the peaks\": the\n"
          "   other joints' impact peaks, as torque and power; it does not say how the two other joints are combined.\n"
          "   Verdict: holds if the knee is best in every one of the seed's cases under both of those readings, does\n"
          "   not hold if under neither, cannot be determined if under one only)\n\n");
      // the verdict: the readings the sentence names, on the seed's cases
      int nmeant = 0, nall = 0;
      char det[1300] = ""; // leaves room for the detail's prefix
      size_t dl = 0;
      for (int b = 0; b < NBEST; b++) {
        if (kBest[b].meant) {
          nmeant++;
          nall += total[b][0] > 0 && knee[b][0] == total[b][0];
        }
        dl += (size_t)snprintf(det + dl, sizeof det - dl, "%s%s %d/%d%s%s%s", b ? "; " : "", kBest[b].name, knee[b][0],
                               total[b][0], len[b] ? " (best instead: " : "", d[b], len[b] ? ")" : "");
        if (dl >= sizeof det) dl = sizeof det - 1;
      }
      memcpy(kb_total[drive], total, sizeof kb_total[drive]);
      memcpy(kb_knee[drive], knee, sizeof kb_knee[drive]);
      F_[nf_].text =
          "4.2: knee compliance reduces the impact peaks at the other joints more than hip or ankle compliance";
      F_[nf_].section = "4.2";
      F_[nf_].quote =
          "With our research we noted that the best location of the compliant element is in the knee joint as it "
          "brings greater benefits to the other joints by reducing the peaks due to the impact with the ground.";
      snprintf(F_[nf_].detail, sizeof F_[nf_].detail, "knee best (walk/run x Kb, Kc [x torque/power]) by reading: %s",
               det);
      if (nall == nmeant)
        F_[nf_].status = FINDING_HOLDS;
      else if (nall == 0)
        F_[nf_].status = FINDING_FAILS;
      else {
        F_[nf_].status = FINDING_UNDETERMINED;
        snprintf(F_[nf_].reason, sizeof F_[nf_].reason,
                 "how the other joints' peaks are combined into \"greater benefits\": the seed never defines it, and "
                 "the two "
                 "readings disagree here");
      }
      nf_++;
    }
    {
      // 2: Model II travels less far than Model I: the seed's Fig. 9 is walking with Ka, Kb, Kc
      // (knee); running is shown as well
      int total = 0, less = 0, rtotal = 0, rless = 0;
      char d[512] = "", e[256] = "";
      size_t len = 0, elen = 0;
      for (int g = 0; g < 2; g++)
        for (int ik = 0; ik < 5; ik++) {
          const Run *a = X((sprGait)g, SPR_SM_MODEL_I, SPR_SM_KNEE, ik),
                    *b = X((sprGait)g, SPR_SM_MODEL_II, SPR_SM_KNEE, ik);
          if (!a || !b || a->st || b->st) continue;
          int l = WR(b)->distance < WR(a)->distance;
          if (g == SPR_GAIT_WALK && ik <= 2) {
            total++;
            less += l;
            if (len < sizeof d - 60)
              len += (size_t)snprintf(d + len, sizeof d - len, "%s%s %.2f vs %.2f m", len ? ", " : "", kStiffName[ik],
                                      WR(b)->distance, WR(a)->distance);
          } else {
            rtotal++;
            rless += l;
            if (!l && elen < sizeof e - 60)
              elen += (size_t)snprintf(e + elen, sizeof e - elen, "%s%s %s %.2f vs %.2f m", elen ? ", " : "",
                                       g ? "run" : "walk", kStiffName[ik], WR(b)->distance, WR(a)->distance);
          }
        }
      F_[nf_].text = "4.3: Model II travels less far than Model I (walking, knee K1 Ka, Kb, Kc: Fig. 9)";
      F_[nf_].section = "4.3";
      F_[nf_].quote =
          "It is possible to note how the performances of the Model II are inferior respect to the ones of the Model "
          "I.";
      F_[nf_].status = finding_status(total > 0 && less == total);
      snprintf(F_[nf_].detail, sizeof F_[nf_].detail,
               "Model II shorter in %d of %d (II vs I: %s); beyond Fig. 9 (walking Kd, Ke; "
               "running): shorter in %d of %d%s%s",
               less, total, d, rless, rtotal, elen ? ", longer in " : "", e);
      nf_++;
    }
    {
      // 4.4, sentence by sentence: running, Model I, K1 in the knee at Kc, Kd, Ke
      const Run *c = X(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, 2),
                *dd = X(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, 3),
                *e = X(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, 4);
      if (c && dd && e && !c->st && !dd->st && !e->st) {
        double g1 = pct(WR(dd)->distance, WR(c)->distance), g2 = pct(WR(e)->distance, WR(dd)->distance);
        const Run *c2 = X(SPR_GAIT_RUN, SPR_SM_MODEL_II, SPR_SM_KNEE, 2),
                  *d2 = X(SPR_GAIT_RUN, SPR_SM_MODEL_II, SPR_SM_KNEE, 3),
                  *e2 = X(SPR_GAIT_RUN, SPR_SM_MODEL_II, SPR_SM_KNEE, 4);
        int have2 = c2 && d2 && e2 && !c2->st && !d2->st && !e2->st;
        char base[400];
        snprintf(base, sizeof base,
                 "Model I: Kc %.2f m, Kd %.2f m (%+.1f %%), Ke %.2f m (%+.1f %%) (Model II: Kc %.2f, Kd %.2f, "
                 "Ke %.2f m)",
                 WR(c)->distance, WR(dd)->distance, g1, WR(e)->distance, g2, have2 ? WR(c2)->distance : NAN,
                 have2 ? WR(d2)->distance : NAN, have2 ? WR(e2)->distance : NAN);
        // the same with K1 as the mount (travel 700 N / K, compression only): a sensitivity row
        const Run *cm = find(GROUP_MOUNT, SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, 2, g_contact_k0),
                  *dm = find(GROUP_MOUNT, SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, 3, g_contact_k0),
                  *em = find(GROUP_MOUNT, SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, 4, g_contact_k0);
        char mount[200] = "";
        if (cm && dm && em && !cm->st && !dm->st && !em->st)
          snprintf(mount, sizeof mount,
                   "; K1 as the mount (stop at 700 N, compression only; sensitivity): Kc %.2f, Kd %.2f, "
                   "Ke %.2f m",
                   WR(cm)->distance, WR(dm)->distance, WR(em)->distance);
        Finding* fx = &F_[nf_++];
        fx->section = "4.4";
        fx->text = "4.4: a lower knee stiffness lets the runner go further (Kc -> Kd -> Ke)";
        fx->quote = "From **Figure 10**, we can notice that a lower stiffness allows the robot to go further.";
        fx->status = finding_status(g1 > 0 && g2 > 0);
        snprintf(fx->detail, sizeof fx->detail, "%s%s", base, mount);
        fx = &F_[nf_++];
        fx->section = "4.4";
        fx->text = "4.4: with Ke (17,500 N/m) the runner travels about 25 m in 10 s";
        fx->quote =
            "In fact with a stiffness value of $17,500 \\frac{N}{m}$, it can travel a distance of about 25 m in 10 s "
            "(of "
            "simulation).";
        fx->status = finding_status(fabs(WR(e)->distance / 25 - 1) <= kMagTol1);
        snprintf(fx->detail, sizeof fx->detail, "Ke: %.2f m (criterion: within %.0f %% of 25 m)", WR(e)->distance,
                 100 * kMagTol1);
        fx = &F_[nf_++];
        fx->section = "4.4";
        fx->text = "4.4: with Kd the runner travels more than 25 m in 10 s";
        fx->quote =
            "Another indicator that shows how the optimization procedure has almost reached convergence toward an "
            "ideal "
            "value of stiffness is shown in **Figure 10**, where using k_d a travelled distance of more than 25 m in "
            "10 "
            "s "
            "of simulation may be reached.";
        fx->status = finding_status(WR(dd)->distance > 25);
        snprintf(fx->detail, sizeof fx->detail, "Kd: %.2f m", WR(dd)->distance);
        fx = &F_[nf_++];
        fx->section = "4.4";
        fx->text = "4.4: Kc -> Kd changes the distance by about 54 %";
        fx->quote =
            "On the other hand, there is a greater difference in the final CoM displacement depending on the use of a "
            "stiffness equal to K_d or one equal to K_c because we have a percentage change of about 54%.";
        fx->status = finding_status(fabs(g1 / 54 - 1) <= kMagTol1);
        snprintf(fx->detail, sizeof fx->detail, "Kc -> Kd: %+.1f %% (criterion: within %.0f %% of +54 %%); %s", g1,
                 100 * kMagTol1, base);
        fx = &F_[nf_++];
        fx->section = "4.4";
        fx->text = "4.4: below Kd the distance changes by less than 5 %";
        fx->quote =
            "It would be useless to go down to lower values because we will get percentage changes in final CoM "
            "displacement less than 5%.";
        fx->status = finding_status(fabs(g2) < 5);
        snprintf(fx->detail, sizeof fx->detail, "Kd -> Ke: %+.1f %%%s", g2, mount);
      }
      // 4.4: torque and power near an absolute minimum at Kd (walking and running, knee K1)
      {
        int ok = 1, have = 1;
        char d[600] = "";
        size_t dl = 0;
        for (int g = 0; g < 2; g++)
          for (int pw = 0; pw < 2; pw++) {
            double v[5], lo = INFINITY;
            for (int ik = 0; ik < 5; ik++) {
              const Run* r = X((sprGait)g, SPR_SM_MODEL_I, SPR_SM_KNEE, ik);
              if (!r || r->st) {
                have = 0;
                v[ik] = NAN;
                continue;
              }
              const double* q = pw ? WR(r)->impact_power : WR(r)->impact_torque;
              v[ik] = fmax(fmax(q[0], q[1]), q[2]);
              lo = fmin(lo, v[ik]);
            }
            ok &= v[3] <= 1.1 * lo;
            if (dl < sizeof d - 120)
              dl += (size_t)snprintf(d + dl, sizeof d - dl, "%s%s %s Ka..Ke %.0f/%.0f/%.0f/%.0f/%.0f", dl ? "; " : "",
                                     g ? "run" : "walk", pw ? "power W" : "torque N m", v[0], v[1], v[2], v[3], v[4]);
          }
        if (have) {
          Finding* fx = &F_[nf_++];
          fx->section = "4.4";
          fx->text =
              "4.4: the joints' impact torque and power are close to an absolute minimum at Kd (walking and running)";
          fx->quote =
              "If we observe the torque and power trends at the robot joints as a function of the compliant element "
              "stiffness value in the knee joint, we can notice that for the stiffness value corresponding to K_d with "
              "presence of damping, we are close to an absolute minimum both for walking and running gait.";
          fx->status = finding_status(ok);
          snprintf(fx->detail, sizeof fx->detail,
                   "largest impact peak over the joints, K1 in the knee: %s (criterion: Kd within "
                   "10 %% of the least in all four)",
                   d);
        }
      }
      // 4.3: the 10 s walking distances of Fig. 9 (Model I, knee)
      {
        const Run *ka = X(SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_NONE, 0),
                  *kb = X(SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_KNEE, 1),
                  *wc = X(SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_KNEE, 2);
        if (ka && kb && wc && !ka->st && !kb->st && !wc->st) {
          Finding* fx = &F_[nf_++];
          fx->section = "4.3";
          fx->text = "4.3: walking 10 s, Model I travels under 5 m with Ka or Kb and over 5 m with Kc (knee)";
          fx->quote =
              "In 10 s, if $K_1 = K_a$ (or $K_1 = K_b$) the CoM of the Model I travels a distance of minus than 5 m; "
              "on "
              "the "
              "contrary, using $K_1 = K_c$ the travelled distance is more than 5 m.";
          fx->status = finding_status(WR(ka)->distance < 5 && WR(kb)->distance < 5 && WR(wc)->distance > 5);
          snprintf(fx->detail, sizeof fx->detail, "Ka %.2f m, Kb %.2f m, Kc %.2f m", WR(ka)->distance, WR(kb)->distance,
                   WR(wc)->distance);
        }
      }
      // 4.4: "a significant reduction in energy expenditure" with the compliant knee, read as the
      // drives' positive work per metre against the rigid runner's; and 5: speed from the stiffness
      // alone, the input unchanged
      {
        const Run *r0 = X(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_NONE, 0),
                  *re = X(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, 4);
        if (r0 && re && !r0->st && !re->st) {
          double w0 = WR(r0)->work_positive / WR(r0)->distance, we = WR(re)->work_positive / WR(re)->distance;
          Finding* fx = &F_[nf_++];
          fx->section = "4.4";
          fx->text = "4.4: the compliant knee (Ke) runs with a significant reduction in energy expenditure";
          fx->quote =
              "This confirms how a compliant element in the knee joint let us to obtain better performance with a "
              "significant reduction in energy expenditure.";
          fx->status = finding_status(we < 0.9 * w0 && WR(re)->distance > WR(r0)->distance);
          snprintf(fx->detail, sizeof fx->detail,
                   "running, Model I: drives' positive work %.0f J over %.2f m (%.0f J/m) with "
                   "knee Ke, %.0f J over %.2f m (%.0f J/m) rigid (criterion: at least 10 %% less work per metre and a "
                   "longer "
                   "run; energy expenditure read as the drives' positive work)",
                   WR(re)->work_positive, WR(re)->distance, we, WR(r0)->work_positive, WR(r0)->distance, w0);
        }
        const Run* w0r = X(SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_NONE, 0);
        if (w0r && !w0r->st && r0 && !r0->st) {
          double best[2] = {0, 0};
          const char* at[2] = {"", ""};
          static const char* const kLoc[3] = {"hip", "knee", "ankle"};
          for (int g = 0; g < 2; g++)
            for (int j = 0; j < 3; j++)
              for (int ik = 1; ik < 5; ik++) {
                const Run* r = X((sprGait)g, SPR_SM_MODEL_I, (sprSmJoint)j, ik);
                if (r && !r->st && WR(r)->mean_speed > best[g]) best[g] = WR(r)->mean_speed, at[g] = kLoc[j];
              }
          Finding* fx = &F_[nf_++];
          fx->section = "5";
          fx->text = "5: the robot can walk and run faster by changing only the joints' stiffness and damping";
          fx->quote =
              "We performed also comparison of different stiffness and damping coefficients, underlining some good "
              "values and how the robot may increase its speed without modifying the input to the actuators but only "
              "modifying the stiffness and damping value of the joints.";
          fx->status = finding_status(best[0] > WR(w0r)->mean_speed && best[1] > WR(r0)->mean_speed);
          snprintf(fx->detail, sizeof fx->detail,
                   "fastest compliant K1 (Kb..Ke, any joint): walking %.3f m/s (%s) against rigid "
                   "%.3f, running %.3f m/s (%s) against rigid %.3f",
                   best[0], at[0], WR(w0r)->mean_speed, best[1], at[1], WR(r0)->mean_speed);
        }
      }
      // 5: the knee's compliance raises the performance (the distance) more than the hip's or ankle's
      {
        int ok = 1, have = 1;
        double dist[2][3];
        for (int g = 0; g < 2; g++)
          for (int j = 0; j < 3; j++) {
            const Run* r = X((sprGait)g, SPR_SM_MODEL_I, (sprSmJoint)j, 2);
            if (!r || r->st) have = 0;
            dist[g][j] = r && !r->st ? WR(r)->distance : NAN;
          }
        for (int g = 0; g < 2; g++)
          ok &= dist[g][SPR_SM_KNEE] > dist[g][SPR_SM_HIP] && dist[g][SPR_SM_KNEE] > dist[g][SPR_SM_ANKLE];
        if (have) {
          Finding* fx = &F_[nf_++];
          fx->section = "5";
          fx->text = "5: compliance in the knee raises the performance more than in the hip or the ankle";
          fx->quote =
              "In particular, the robot performances are increased more including the compliance in the knee joint "
              "respect "
              "to include the compliance in hip and ankle.";
          fx->status = finding_status(ok);
          snprintf(
              fx->detail, sizeof fx->detail,
              "distance in 10 s with K1 = Kc at the hip / knee / ankle: walking %.2f / %.2f / "
              "%.2f m, running %.2f / %.2f / %.2f m (performance read as the distance, the seed's measure in 4.3-4.4)",
              dist[0][0], dist[0][1], dist[0][2], dist[1][0], dist[1][1], dist[1][2]);
        }
      }
    }
    if (drive)
      nf = nf_;
    else
      nfm = nf_;
  }
  {
    // 4: torque input "reduced the maximum peak torques in the joints" (4.1: walking, Model I, rigid)
    // ("the maximum peak torques": read as the largest joint torque of the run, which sizes the
    // actuators; every joint's is in the detail)
    f[nf].text = "4.1: torque input (the input kinematics as output) lowers the maximum peak joint torque";
    f[nf].section = "4.1";
    f[nf].quote = kQuoteTorqueInput;
    if (rw && !rw->st) {
      const sprWalkResult *a = &rw->mo, *b = &rw->tq;
      double ma = 0, mb = 0;
      for (int k = 0; k < 3; k++) ma = fmax(ma, a->peak_torque[k]), mb = fmax(mb, b->peak_torque[k]);
      f[nf].status = finding_status(!b->fell && mb < ma);
      snprintf(f[nf].detail, sizeof f[nf].detail,
               "walking, rigid: whole-run peak torque hip %.0f vs %.0f N m (%+.1f %%), knee %.0f vs %.0f (%+.1f %%), "
               "ankle %.0f vs "
               "%.0f (%+.1f %%), torque vs motion input; impact peaks hip %.0f vs %.0f, knee %.0f vs %.0f, ankle %.0f "
               "vs %.0f N m; "
               "the torque-input walk %s (%.2f s), drift rms hip %.1f, knee %.1f, ankle %.1f deg (%s torque input)",
               b->peak_torque[0], a->peak_torque[0], pct(b->peak_torque[0], a->peak_torque[0]), b->peak_torque[1],
               a->peak_torque[1], pct(b->peak_torque[1], a->peak_torque[1]), b->peak_torque[2], a->peak_torque[2],
               pct(b->peak_torque[2], a->peak_torque[2]), b->impact_torque[0], a->impact_torque[0], b->impact_torque[1],
               a->impact_torque[1], b->impact_torque[2], a->impact_torque[2],
               b->fell ? "falls" : "stays up for the whole run", b->t_end, b->drift_rms[0] * 180 / M_PI,
               b->drift_rms[1] * 180 / M_PI, b->drift_rms[2] * 180 / M_PI, "feedback");
    } else {
      f[nf].status = finding_status(0);
      snprintf(f[nf].detail, sizeof f[nf].detail, "runs missing");
    }
    nf++;
    // 5: and walks slower, "from around 0.9 m/s to around 0.6 m/s"
    f[nf].text = "4.1: with torque input the walk slows from about 0.9 to about 0.6 m/s";
    f[nf].section = "4.1";
    f[nf].quote = kQuoteTorqueInput;
    if (rw && !rw->st) {
      f[nf].status = finding_status(!rw->tq.fell && fabs(rw->tq.mean_speed / 0.6 - 1) <= kMagTol1 &&
                                    fabs(rw->mo.mean_speed / 0.9 - 1) <= kMagTol1);
      snprintf(f[nf].detail, sizeof f[nf].detail,
               "walking, rigid: %.3f m/s in torque input against %.3f m/s in motion input "
               "(%+.1f %%; seed about -33 %%; criterion: both within 15 %% of the seed's)%s",
               rw->tq.mean_speed, rw->mo.mean_speed, pct(rw->tq.mean_speed, rw->mo.mean_speed),
               rw->tq.fell ? "; the torque-input walk falls" : "");
    } else {
      f[nf].status = finding_status(0);
      snprintf(f[nf].detail, sizeof f[nf].detail, "runs missing");
    }
    nf++;
  }
  if (rw && !rw->st) {
    Finding* fx = &f[nf++];
    fx->section = "4.1";
    fx->text = "4.1: with motion input (rigid K1) Model I walks at about 0.9 m/s";
    fx->quote =
        "It may be noted how the mean value of the CoM speed of the model I is approximately 0.9 m/s during walking "
        "gait.";
    fx->status = finding_status(fabs(rw->mo.mean_speed / 0.9 - 1) <= kMagTol1);
    snprintf(fx->detail, sizeof fx->detail, "%.3f m/s (criterion: within %.0f %%)", rw->mo.mean_speed, 100 * kMagTol1);
  }
  for (int i = 0; i < nf; i++)
    f[i].model = !strcmp(f[i].section, "4.1")
                     ? "contact 1e5 N/m per sphere (unpublished; swept as sensitivity, --sensitivity), K1 linear"
                     : "TORQUE input (seed 001 4.2-4.4): feedback on the profile, kp 5000/5000/1500 N m/rad, kd "
                       "150/100/30 N m s/rad, plus the leg's measured load low-passed at 12 stride harmonics, and the "
                       "stance law's leg spring-damper after each touchdown; contact "
                       "1e5 N/m per sphere (swept as sensitivity), K1 linear (the mount as a sensitivity row)";
  for (int i = 0; i < nfm; i++)
    fm[i].model =
        "MOTION input (beside the torque-input verdicts): the angles prescribed; contact 1e5 N/m per sphere, "
        "K1 linear";
  finding_print_all(stdout, "seed 001's findings in sprung's model (4.2-5 on torque input)", f, nf);
  putchar('\n');
  finding_print_all(stdout, "beside them: 4.2-5 on motion input", fm, nfm);
  putchar('\n');

  // ---- the seed's reported values (judged among the findings above) and their errors
  if (rw && !rw->st) {
    const Run *rkc = X(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, 2),
              *rkd = X(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, 3),
              *rke = X(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, 4);
    if (rkc && rkd && rke) {
      const Compared cmp[] = {{"4.1", BASIS_PREDICTED, 0.9, rw->mo.mean_speed},
                              {"4.1", BASIS_PREDICTED, 0.6, rw->tq.mean_speed},
                              {"4.4 torque input", BASIS_PREDICTED, 25, rke->tq.distance},
                              {"4.4 torque input", BASIS_PREDICTED, 54, pct(rkd->tq.distance, rkc->tq.distance)},
                              {"4.4 motion input", BASIS_PREDICTED, 25, rke->mo.distance},
                              {"4.4 motion input", BASIS_PREDICTED, 54, pct(rkd->mo.distance, rkc->mo.distance)}};
      compared_print(stdout,
                     "seed 001: |sprung - seed| / seed of its point values (its bounds, < 5 m and > 25 m, are "
                     "findings)",
                     kFit1, cmp, 6);
      putchar('\n');
    }
  }
  printf("values seed 001 reports, beside sprung's\n");
  const Run *wkc = X(SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_KNEE, 2),
            *wkb = X(SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_KNEE, 1),
            *rke = X(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, 4),
            *rkd = X(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, 3);
  if (rw && wkc && wkb && rke && rkd) {
    printf("  walking, Ka, motion input: mean CoM speed      seed about 0.9 m/s    sprung %.3f m/s\n",
           rw->mo.mean_speed);
    printf("  walking, Ka, torque input: mean CoM speed      seed about 0.6 m/s    sprung %.3f m/s %s %.2f s\n",
           rw->tq.mean_speed, rw->tq.fell ? "until it falls at" : "over", rw->tq.t_end);
    printf("  (distances: torque input, the verdicts' basis | motion input beside)\n");
    printf(
        "  walking, Model I, 10 s, Ka and Kb (knee)       seed under 5 m        sprung %.2f, %.2f m | %.2f, %.2f m\n",
        rw->tq.distance, wkb->tq.distance, rw->mo.distance, wkb->mo.distance);
    printf("  walking, Model I, 10 s, Kc (knee)              seed over 5 m         sprung %.2f m | %.2f m\n",
           wkc->tq.distance, wkc->mo.distance);
    printf("  running, Model I, 10 s, Ke (knee)              seed about 25 m       sprung %.2f m | %.2f m\n",
           rke->tq.distance, rke->mo.distance);
    printf("  running, Model I, 10 s, Kd (knee)              seed over 25 m        sprung %.2f m | %.2f m\n",
           rkd->tq.distance, rkd->mo.distance);
  }
  putchar('\n');

  // ---- contact stiffness sensitivity
  if (contact) {
    printf(
        "sensitivity to the contact stiffness (not given by seed 001; preset %.3g N/m per sphere, c fixed at %.3g N "
        "s/m)\n",
        g_contact_k0, p0.contact.c);
    printf("  %-8s %-5s %-6s %-3s %9s %9s %9s %9s %9s %9s %10s %7s\n", "gait", "model", "K1 at", "K", "k N/m", "dist m",
           "tq hip", "tq knee", "tq ank", "P knee", "TQ dist m", "TQ t s");
    const double ks[3] = {kc[0], g_contact_k0, kc[1]};
    for (int g = 0; g < 2; g++)
      for (int row = 0; row < 7; row++) {
        sprSmModel m;
        sprSmJoint loc;
        int ik;
        if (!contact_case((sprGait)g, row, &m, &loc, &ik)) continue;
        for (int c = 0; c < 3; c++) {
          const Run* r = find(c == 1 ? GROUP_CROSS : GROUP_CONTACT, (sprGait)g, m, loc, ik, ks[c]);
          if (!r || r->st) continue;
          printf("  %-8s %-5s %-6s %-3s %9.3g %9.2f %9.1f %9.1f %9.1f %9.1f %10.2f %7.2f\n", g ? "running" : "walking",
                 m == SPR_SM_MODEL_II ? "II" : "I", loc == SPR_SM_NONE ? "none" : kJoint[loc], kStiffName[ik], ks[c],
                 r->mo.distance, r->mo.impact_torque[0], r->mo.impact_torque[1], r->mo.impact_torque[2],
                 r->mo.impact_power[1], r->tq.distance, r->tq.t_end);
        }
      }
    printf("  (motion input; TQ: torque input's distance and how long it ran)\n");
    // do the findings hold at the other contact stiffnesses?
    printf(
        "  the findings at the other contact stiffnesses (4.2 at Kc: which K1 location reduces the other joints' peaks "
        "most)\n");
    for (int c = 0; c < 2; c++) {
      printf("    k = %.3g N/m:", kc[c]);
      for (int g = 0; g < 2; g++)
        for (int pw = 0; pw < 2; pw++) {
          const Run* r0 = find(GROUP_CONTACT, (sprGait)g, SPR_SM_MODEL_I, SPR_SM_NONE, 0, kc[c]);
          const Run* rl[3];
          int ok = r0 && !r0->st;
          for (int loc = 0; loc < 3; loc++) {
            rl[loc] = find(GROUP_CONTACT, (sprGait)g, SPR_SM_MODEL_I, (sprSmJoint)loc, 2, kc[c]);
            ok = ok && rl[loc] && !rl[loc]->st;
          }
          if (!ok) continue;
          double h = others(&rl[0]->mo, &r0->mo, SPR_SM_HIP, pw), k = others(&rl[1]->mo, &r0->mo, SPR_SM_KNEE, pw),
                 a = others(&rl[2]->mo, &r0->mo, SPR_SM_ANKLE, pw);
          printf(" %s %s: %s;", g ? "run" : "walk", pw ? "power" : "torque",
                 k < h && k < a ? "knee"
                 : h < a        ? "hip"
                                : "ankle");
        }
      putchar('\n');
      const Run *w1 = find(GROUP_CONTACT, SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_NONE, 0, kc[c]),
                *w2 = find(GROUP_CONTACT, SPR_GAIT_WALK, SPR_SM_MODEL_II, SPR_SM_NONE, 0, kc[c]),
                *r1 = find(GROUP_CONTACT, SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_NONE, 0, kc[c]),
                *r2 = find(GROUP_CONTACT, SPR_GAIT_RUN, SPR_SM_MODEL_II, SPR_SM_NONE, 0, kc[c]);
      const Run *c3 = find(GROUP_CONTACT, SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, 2, kc[c]),
                *d3 = find(GROUP_CONTACT, SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, 3, kc[c]),
                *e3 = find(GROUP_CONTACT, SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, 4, kc[c]);
      if (w1 && w2 && r1 && r2 && c3 && d3 && e3)
        printf(
            "      4.3 Model II vs I (Ka): walk %.2f vs %.2f m, run %.2f vs %.2f m; 4.4 running knee Kc / Kd / Ke:\n"
            "      %.2f / %.2f / %.2f m\n",
            w2->mo.distance, w1->mo.distance, r2->mo.distance, r1->mo.distance, c3->mo.distance, d3->mo.distance,
            e3->mo.distance);
    }
    putchar('\n');
  }

  // ---- K1 as the elastomer mount
  {
    printf(
        "K1 as seed 001's elastomer mount (a hard stop at %g N: travel 8 mm at Kc, 24 mm at Kd, 40 mm at Ke;\n"
        "compression only) against the linear, unlimited K1 of the cross analysis (Model I, motion input)\n",
        SPR_SM_MOUNT_FORCE);
    printf("  %-8s %-6s %-3s %9s %9s %9s %9s %9s %9s %9s\n", "gait", "K1 at", "K", "dist m", "linear", "tq hip",
           "tq knee", "tq ank", "defl mm", "linear");
    for (int i = 0; i < nruns; i++) {
      const Run* r = &runs[i];
      if (r->group != GROUP_MOUNT || r->st) continue;
      const Run* l = X(r->gait, r->model, r->loc, r->ik);
      printf("  %-8s %-6s %-3s %9.2f %9.2f %9.1f %9.1f %9.1f %9.1f %9.1f\n", r->gait ? "running" : "walking",
             kJoint[r->loc], kStiffName[r->ik], r->mo.distance, l && !l->st ? l->mo.distance : NAN,
             r->mo.impact_torque[0], r->mo.impact_torque[1], r->mo.impact_torque[2], 1e3 * r->mo.defl_min,
             l && !l->st ? 1e3 * l->mo.defl_min : NAN);
    }
    printf("  4.2 at Kc with the mount (which K1 location lowers the other joints' impact peaks most):");
    for (int g = 0; g < 2; g++)
      for (int pw = 0; pw < 2; pw++) {
        const Run* r0 = X((sprGait)g, SPR_SM_MODEL_I, SPR_SM_NONE, 0);
        const Run* rl[3];
        int ok = r0 && !r0->st;
        for (int loc = 0; loc < 3; loc++) {
          rl[loc] = find(GROUP_MOUNT, (sprGait)g, SPR_SM_MODEL_I, (sprSmJoint)loc, 2, g_contact_k0);
          ok = ok && rl[loc] && !rl[loc]->st;
        }
        if (!ok) continue;
        double h = others(&rl[0]->mo, &r0->mo, SPR_SM_HIP, pw), k = others(&rl[1]->mo, &r0->mo, SPR_SM_KNEE, pw),
               a = others(&rl[2]->mo, &r0->mo, SPR_SM_ANKLE, pw);
        printf("\n    %s %s: %s best (K1 at the hip %+.0f %%, knee %+.0f %%, ankle %+.0f %%)",
               g ? "running" : "walking", pw ? "power " : "torque",
               k < h && k < a ? "knee"
               : h < a        ? "hip"
                              : "ankle",
               h, k, a);
      }
    printf(
        "\n  (every mount reaches its stop: the deflection column; beyond 700 N a landing passes through the "
        "stop)\n\n");
  }

  // ---- torque input across the cross analysis
  {
    double tmin = INFINITY, tmax = 0, dmin = INFINITY, dmax = 0;
    int nfell = 0, ncross = 0;
    char fell[512] = "";
    size_t flen = 0;
    for (int i = 0; i < nruns; i++) {
      const Run* r = &runs[i];
      if (r->group != GROUP_CROSS || r->st) continue;
      ncross++;
      nfell += r->tq.fell;
      if (r->tq.fell && flen < sizeof fell - 80) {
        char lab[160];
        flen += (size_t)snprintf(fell + flen, sizeof fell - flen, "%s%s at %.2f s", flen ? "; " : ": ",
                                 run_label(r, lab, sizeof lab), r->tq.t_end);
      }
      tmin = fmin(tmin, r->tq.t_end);
      tmax = fmax(tmax, r->tq.t_end);
      if (!isnan(r->tq.t_drift)) {
        dmin = fmin(dmin, r->tq.t_drift);
        dmax = fmax(dmax, r->tq.t_drift);
      }
    }
    printf(
        "torque input (%s):\n  %d of %d runs fall%s;\n  the runs end at %.2f to %.2f s; a joint first drifts 5 deg off"
        " its input after %.3f to %.3f s (the columns 'tq fall' above)\n\n",
        "feedback on the profile: PD plus the leg's measured load, stance law", nfell, ncross, fell, tmin, tmax, dmin,
        dmax);
  }

  // ---- files
  char path[1024], csv_path[1024];
  FILE* csv = cli_open_out(csv_path, sizeof csv_path, dir, "seed001_runs.csv"); // both say why they fail
  FILE* js = csv ? cli_open_out(path, sizeof path, dir, "seed001.json") : NULL;
  if (!csv || !js) {
    cli_abort_out(csv);
    rc = CLI_FAIL;
  } else {
    fputs(kCsvHeader, csv);
    for (int i = 0; i < nruns; i++) {
      if (runs[i].st) continue;
      csv_row(csv, &runs[i], &runs[i].mo, "motion");
      csv_row(csv, &runs[i], &runs[i].tq, "torque");
    }
    cJSON* doc = cJSON_CreateObject();
    sj_add_str(doc, "study", "seed001");
    sj_add_str(doc, "backend", spr_backend_name(g_backend));
    sj_add_num_digits(doc, "duration", duration, 6);
    sj_add_num(doc, "dt_walk", 1e-4);
    sj_add_num(doc, "dt_run", 5e-5);
    sj_add_num_digits(doc, "contact_k", g_contact_k0, 6);
    sj_add_int(doc, "runs", nruns);
    sj_add_str(doc, "torque_input", kTorqueInput);
    sj_add_str(doc, "findings_drive", "4.1 as its sentences say; 4.2-5 on torque input");
    sj_add(doc, "findings", finding_tree(f, nf));
    finding_counts_add(doc, f, nf);
    sj_add(doc, "findings_motion_input", finding_tree(fm, nfm));
    if (contact) {
      // each case the contact runs repeat: distance in 10 s at k / 3, k, 3 k, torque and motion input;
      // spread = (largest - smallest) / the mean
      cJSON* ct = sj_add_arr(doc, "contact_distance");
      const double ks[3] = {kc[0], g_contact_k0, kc[1]};
      for (int g = 0; g < 2; g++)
        for (int row = 0; row < 7; row++) {
          sprSmModel m;
          sprSmJoint loc;
          int ik;
          if (!contact_case((sprGait)g, row, &m, &loc, &ik)) continue;
          const Run* rc3[3];
          int ok = 1;
          for (int c = 0; c < 3; c++) {
            rc3[c] = find(c == 1 ? GROUP_CROSS : GROUP_CONTACT, (sprGait)g, m, loc, ik, ks[c]);
            ok = ok && rc3[c] && !rc3[c]->st;
          }
          if (!ok) continue;
          cJSON* o = sj_add_obj(ct, NULL);
          sj_add_str(o, "gait", spr_gait_name((sprGait)g));
          sj_add_str(o, "model", m == SPR_SM_MODEL_II ? "II" : "I");
          sj_add_str(o, "compliance", spr_sm_joint_name(loc));
          sj_add_str(o, "stiffness", kStiffName[ik]);
          for (int dr = 1; dr >= 0; dr--) {
            cJSON* a = sj_add_arr(o, dr ? "torque" : "motion");
            double lo = INFINITY, hi = -INFINITY, sum = 0;
            for (int c = 0; c < 3; c++) {
              const sprWalkResult* w = dr ? &rc3[c]->tq : &rc3[c]->mo;
              sj_add_num_digits(a, NULL, w->distance, 6);
              lo = fmin(lo, w->distance), hi = fmax(hi, w->distance), sum += w->distance;
            }
            sj_add_num_digits(o, dr ? "torque_spread" : "motion_spread", (hi - lo) / (sum / 3), 4);
          }
          int full = 1;
          for (int c = 0; c < 3; c++) full &= !rc3[c]->tq.fell && rc3[c]->tq.t_end >= duration - 1e-6;
          sj_add_bool(o, "torque_full_run", full);
        }
    }
    // 4.2: knee best in n of the seed's Kb, Kc cases | of all Kb..Ke; torque input, and motion input beside
    for (int dr = 1; dr >= 0; dr--) {
      cJSON* kb = sj_add_obj(doc, dr ? "knee_best" : "knee_best_motion_input");
      for (int b = 0; b < NBEST; b++) {
        cJSON* o = sj_add_obj(kb, kBest[b].name);
        cJSON* sc = sj_add_arr(o, "seed_cases");
        sj_add_int(sc, NULL, kb_knee[dr][b][0]);
        sj_add_int(sc, NULL, kb_total[dr][b][0]);
        cJSON* al = sj_add_arr(o, "all");
        sj_add_int(al, NULL, kb_knee[dr][b][1]);
        sj_add_int(al, NULL, kb_total[dr][b][1]);
      }
    }
    if (rw && rke && rkd && X(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, 2)) {
      const Run* rkc = X(SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, 2);
      const Compared cmp[] = {{"4.1", BASIS_PREDICTED, 0.9, rw->mo.mean_speed},
                              {"4.1", BASIS_PREDICTED, 0.6, rw->tq.mean_speed},
                              {"4.4 torque input", BASIS_PREDICTED, 25, rke->tq.distance},
                              {"4.4 torque input", BASIS_PREDICTED, 54, pct(rkd->tq.distance, rkc->tq.distance)},
                              {"4.4 motion input", BASIS_PREDICTED, 25, rke->mo.distance},
                              {"4.4 motion input", BASIS_PREDICTED, 54, pct(rkd->mo.distance, rkc->mo.distance)}};
      compared_add(doc, kFit1, cmp, 6);
    }
    cJSON* sv = sj_add_arr(doc, "seed_values");
    if (rw && wkc && rke && rkd && wkb) {
      // what the seed says (a number, or a bound as text) and sprung's value, 6 digits
      static const struct {
        const char* what;
        double seed;
        const char* bound;
      } kSv[12] = {{"walking Ka motion mean speed", 0.9, NULL},
                   {"walking Ka torque mean speed", 0.6, NULL},
                   {"walking Model I Ka distance 10 s", 0, "< 5"},
                   {"walking Model I Kb knee distance 10 s", 0, "< 5"},
                   {"walking Model I Kc knee distance 10 s", 0, "> 5"},
                   {"running Model I Ke knee distance 10 s", 25, NULL},
                   {"running Model I Kd knee distance 10 s", 0, "> 25"},
                   {"torque input: walking Model I Ka distance 10 s", 0, "< 5"},
                   {"torque input: walking Model I Kb knee distance 10 s", 0, "< 5"},
                   {"torque input: walking Model I Kc knee distance 10 s", 0, "> 5"},
                   {"torque input: running Model I Ke knee distance 10 s", 25, NULL},
                   {"torque input: running Model I Kd knee distance 10 s", 0, "> 25"}};
      const double got[12] = {rw->mo.mean_speed, rw->tq.mean_speed, rw->mo.distance,  wkb->mo.distance,
                              wkc->mo.distance,  rke->mo.distance,  rkd->mo.distance, rw->tq.distance,
                              wkb->tq.distance,  wkc->tq.distance,  rke->tq.distance, rkd->tq.distance};
      for (int k = 0; k < 12; k++) {
        cJSON* o = sj_add_obj(sv, NULL);
        sj_add_str(o, "what", kSv[k].what);
        if (kSv[k].bound)
          sj_add_str(o, "seed", kSv[k].bound);
        else
          sj_add_num(o, "seed", kSv[k].seed);
        sj_add_num_digits(o, "sprung", got[k], 6);
        if (k == 1) sj_add_num_digits(o, "fell_at", rw->tq.t_end, 6);
      }
    }
    char wall[32]; // ms are enough
    snprintf(wall, sizeof wall, "%.3f", cli_wall_seconds() - t0);
    sj_add_num(doc, "wall_seconds", strtod(wall, NULL));
    if (cli_close_out(csv, csv_path) | study_write_json(js, path, doc)) rc = CLI_FAIL;
    cJSON_Delete(doc);
  }
  static const int ik3[3] = {0, 1, 2}, ik4[4] = {0, 2, 3, 4};
  if (fig_speed(dir) || fig_torque_input(dir) ||
      fig_distance(dir, "fig9_model_I_II.svg", "Fig. 9: walking, Model I (solid) and Model II (dashed), K1 in the knee",
                   SPR_GAIT_WALK, ik3, 3, 1) ||
      fig_distance(dir, "fig10_running_knee.svg", "Fig. 10: running, Model I, K1 in the knee", SPR_GAIT_RUN, ik4, 4,
                   0) ||
      fig_peaks(dir, SPR_GAIT_WALK, 0) || fig_peaks(dir, SPR_GAIT_WALK, 1) || fig_peaks(dir, SPR_GAIT_RUN, 0) ||
      fig_peaks(dir, SPR_GAIT_RUN, 1)) {
    cli_error("cannot write the figures into '%s'", dir);
    rc = CLI_FAIL;
  }
  double us = 0;
  long steps = 0;
  for (int i = 0; i < nruns; i++) {
    us += runs[i].mo.us_per_step * (double)runs[i].mo.steps;
    steps += runs[i].mo.steps;
    walk_record_free(&runs[i].rec);
    walk_record_free(&runs[i].trec);
  }
  printf(
      "wrote %s/seed001_runs.csv, %s/seed001.json, fig7_com_speed, fig8_torque_input, fig9_model_I_II,\n"
      "fig10_running_knee and peaks_{torque,power}_{walk,run} (SVG); %d runs in %.1f s wall time (%.1f s for the\n"
      "runs on %d threads; %.1f us per step in motion input); %d run now, %d from the database %s\n",
      dir, dir, nruns, cli_wall_seconds() - t0, t_runs, jobs, steps ? us / (double)steps : 0, x.ran, x.skipped,
      sw.database);
  sweep_free(&sw);
  free(runs);
  runs = NULL;
  nruns = cap = 0;
  return rc;
}
