/* sprung — studies/study_db.c: the studies' runs through the sweep engine (study_db.h). */
#include "study_db.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "json_out.h"
#include "studies.h"

// ---------------------------------------------------------------- JSON text

void study_num_text(double v, char* out, size_t n) {
  for (int p = 1; p <= 17; p++) {
    snprintf(out, n, "%.*g", p, v);
    if (strtod(out, NULL) == v) return;
  }
}

void study_result(SweepResult* r, cJSON* doc) {
  char* s = sj_print(doc, 0);
  cJSON_Delete(doc);
  if (!s) {
    r->ok = 0;
    snprintf(r->error, sizeof r->error, "out of memory writing the run's JSON");
    return;
  }
  r->json = s;
  r->ok = 1;
}

cJSON* study_walk_node(const sprStandardManParams* p, const sprWalkResult* w) {
  size_t n = spr_walk_json(p, w, NULL, 0);
  char* b = n ? malloc(n + 1) : NULL;
  if (!b) return NULL;
  spr_walk_json(p, w, b, n + 1);
  cJSON* o = cJSON_CreateRaw(b);
  free(b);
  return o;
}

cJSON* study_drop_node(const sprBioBipedParams* p, const sprDropResult* d) {
  size_t n = spr_drop_json(p, d, NAN, NULL, 0);
  char* b = n ? malloc(n + 1) : NULL;
  if (!b) return NULL;
  spr_drop_json(p, d, NAN, b, n + 1);
  cJSON* o = cJSON_CreateRaw(b);
  free(b);
  return o;
}

int study_write_json(FILE* f, const char* path, const cJSON* doc) {
  if (sj_write(f, doc, 0) || fputc('\n', f) == EOF) {
    cli_abort_out(f); // the file at path stays as it was
    cli_error("writing '%s' failed (out of memory or a write error)", path);
    return -1;
  }
  return cli_close_out(f, path);
}

// ---------------------------------------------------------------- results back from JSON

// a number of the JSON: null and absent are NAN
static double num(const cJSON* o, const char* key) {
  const cJSON* v = cJSON_GetObjectItemCaseSensitive(o, key);
  return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static const char* const kJoint[3] = {"hip", "knee", "ankle"};

static void triple(const cJSON* o, const char* key, double* v) {
  const cJSON* t = cJSON_GetObjectItemCaseSensitive(o, key);
  for (int k = 0; k < 3; k++) v[k] = num(t, kJoint[k]);
}

void walk_result_from_json(const cJSON* o, sprWalkResult* w) {
  memset(w, 0, sizeof *w);
  const cJSON* mode = cJSON_GetObjectItemCaseSensitive(o, "mode");
  int torque = cJSON_IsString(mode) && !strcmp(mode->valuestring, "torque");
  w->dt = num(o, "dt");
  w->t_end = num(o, "t_end");
  w->fell = cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(o, "fell"));
  const cJSON* msg = cJSON_GetObjectItemCaseSensitive(o, "message");
  if (cJSON_IsString(msg)) snprintf(w->message, sizeof w->message, "%s", msg->valuestring);
  w->mean_speed = num(o, "mean_speed");
  w->steady_speed = num(o, "steady_speed");
  w->distance = num(o, "distance");
  w->hip_height_mean = num(o, "hip_height_mean");
  w->hip_height_min = num(o, "hip_height_min");
  const double ni = num(o, "impacts"), ns = num(o, "steps"); // absent (a run not made): 0
  w->nimpact = isfinite(ni) ? (int)ni : 0;
  triple(o, "impact_torque", w->impact_torque);
  triple(o, "impact_power", w->impact_power);
  triple(o, "impact_torque_mean", w->impact_torque_mean);
  triple(o, "impact_power_mean", w->impact_power_mean);
  triple(o, "peak_torque", w->peak_torque);
  triple(o, "peak_power", w->peak_power);
  w->work_positive = num(o, "work_positive");
  const cJSON* d = cJSON_GetObjectItemCaseSensitive(o, "deflection");
  w->defl_min = num(d, "min");
  w->defl_max = num(d, "max");
  w->defl_rms = num(d, "rms");
  w->spring_force_max = num(o, "spring_force_max");
  w->slip_distance = num(o, "slip_distance");
  if (torque) {
    triple(o, "drift_rms", w->drift_rms);
    triple(o, "drift_max", w->drift_max);
  } else {
    w->tracking_error = num(o, "tracking_error");
    w->tracking_angle = num(o, "tracking_angle");
    for (int k = 0; k < 3; k++) w->drift_rms[k] = w->drift_max[k] = NAN;
  }
  w->t_drift = num(o, "t_drift");
  const cJSON* e = cJSON_GetObjectItemCaseSensitive(o, "energy");
  w->energy.kinetic = num(e, "kinetic");
  w->energy.gravity = num(e, "gravity");
  w->energy.elastic = num(e, "elastic");
  w->energy.work_in = num(e, "work_in");
  w->energy.dissipated = num(e, "dissipated");
  w->energy.dissipated_ground = num(e, "dissipated_ground");
  w->energy.dissipated_actuator = num(e, "dissipated_actuator");
  w->energy.residual = num(e, "residual");
  w->us_per_step = num(o, "us_per_step");
  w->heel_peak = num(o, "heel_peak");
  w->heel_share = num(o, "heel_share");
  w->double_support = num(o, "double_support");
  w->flight = num(o, "flight");
  w->impact_grf = num(o, "impact_grf");
  w->vcom_min = num(o, "vcom_min");
  w->vcom_max = num(o, "vcom_max");
  w->steps = isfinite(ns) ? (long)ns : 0;
}

// the drop's groups: hip, knee, ankle (as in spr_drop_json)
static void groups(const cJSON* o, const char* key, double* v) { triple(o, key, v); }

void drop_result_from_json(const cJSON* o, sprDropResult* r) {
  memset(r, 0, sizeof *r);
  r->ngroup = 3;
  const cJSON* bl = cJSON_GetObjectItemCaseSensitive(o, "bounces");
  const cJSON* b;
  cJSON_ArrayForEach(b, bl) {
    if (r->nbounce >= SPR_DROP_MAXBOUNCE) break;
    sprDropBounce* x = &r->bounce[r->nbounce++];
    x->energy_restitution = num(b, "energy_restitution");
    x->hopping_height = num(b, "hopping_height");
    x->ground_clearance = num(b, "ground_clearance");
    x->duty_factor = num(b, "duty_factor");
    x->flight_time = num(b, "flight_time");
    x->peak_grf = num(b, "peak_grf");
    x->peak_grf_leg = num(b, "peak_grf_leg");
    groups(b, "tau_gearbox", x->peak_gearbox);
    groups(b, "tau_joint", x->peak_joint);
  }
  groups(o, "peak_gearbox", r->peak_gearbox);
  groups(o, "peak_joint", r->peak_joint);
  r->peak_grf = num(o, "peak_grf");
  r->peak_grf_leg = num(o, "peak_grf_leg");
  r->settled = cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(o, "settled"));
  r->t_end = num(o, "t_end");
  r->z_rest = num(o, "z_rest");
  r->max_gearbox = NAN; // as the drop computes it: the largest peak, NAN-aware
  for (int g = 0; g < r->ngroup; g++)
    if (!isnan(r->peak_gearbox[g]) && !(r->max_gearbox >= r->peak_gearbox[g])) r->max_gearbox = r->peak_gearbox[g];
}

// ---------------------------------------------------------------- records

// a column packed by sj_add_f64s, or an array of numbers (the databases of sprung 0.4 and before)
static int column_from_json(const cJSON* o, const char* key, int n, double** out) {
  double* v = malloc((size_t)(n ? n : 1) * sizeof *v);
  if (!v) return -1;
  if (sj_read_f64s(cJSON_GetObjectItemCaseSensitive(o, key), n, v)) {
    free(v);
    return -1;
  }
  *out = v;
  return 0;
}

// the columns of the records, named as in the JSON
typedef struct {
  const char* name;
  double** col;
} Column;

// {"n":N,"name":"<N doubles, packed>",...}: bit for bit, and a few times cheaper to write and
// read than N shortest-text numbers (seed 003's figures hold 0.6 million samples)
static cJSON* columns_tree(int n, const Column* cols, int ncol) {
  cJSON* o = cJSON_CreateObject();
  sj_add_int(o, "n", n);
  for (int c = 0; c < ncol; c++) sj_add_f64s(o, cols[c].name, *cols[c].col, n);
  return o;
}

// allocates every column and returns the length, or -1 (the caller frees what was allocated)
static int columns_from_json(const cJSON* o, const Column* cols, int ncol) {
  double nn = num(o, "n"); // NAN when missing: check before the conversion
  if (!(nn >= 0 && nn <= INT_MAX)) return -1;
  int n = (int)nn;
  for (int c = 0; c < ncol; c++)
    if (column_from_json(o, cols[c].name, n, cols[c].col)) return -1;
  return n;
}

#define WALK_COLUMNS(r) \
  Column cols[] = {{"t", &r->t}, \
                   {"com_x", &r->com_x}, \
                   {"vcom_x", &r->vcom_x}, \
                   {"hip_z", &r->hip_z}, \
                   {"q_hip", &r->q[0]}, \
                   {"q_knee", &r->q[1]}, \
                   {"q_ankle", &r->q[2]}, \
                   {"q_ref_hip", &r->q_ref[0]}, \
                   {"q_ref_knee", &r->q_ref[1]}, \
                   {"q_ref_ankle", &r->q_ref[2]}, \
                   {"tau_hip", &r->tau[0]}, \
                   {"tau_knee", &r->tau[1]}, \
                   {"tau_ankle", &r->tau[2]}, \
                   {"grf", &r->grf}, \
                   {"defl", &r->defl}}
#define DROP_COLUMNS(r) \
  Column cols[] = {{"t", &r->t}, \
                   {"q_hip", &r->q[0]}, \
                   {"q_knee", &r->q[1]}, \
                   {"q_ankle", &r->q[2]}, \
                   {"q_set_hip", &r->q_set[0]}, \
                   {"q_set_knee", &r->q_set[1]}, \
                   {"q_set_ankle", &r->q_set[2]}, \
                   {"tm_hip", &r->tm[0]}, \
                   {"tm_knee", &r->tm[1]}, \
                   {"tm_ankle", &r->tm[2]}, \
                   {"tj_hip", &r->tj[0]}, \
                   {"tj_knee", &r->tj[1]}, \
                   {"tj_ankle", &r->tj[2]}, \
                   {"grf", &r->grf}}
#define NCOLS (int)(sizeof cols / sizeof cols[0])

cJSON* walk_record_tree(const WalkRecord* cr) {
  WalkRecord* r = (WalkRecord*)cr; // the macro takes addresses; nothing is written
  WALK_COLUMNS(r);
  return columns_tree(r->n, cols, NCOLS);
}

int walk_record_from_json(const cJSON* o, WalkRecord* r) {
  memset(r, 0, sizeof *r);
  WALK_COLUMNS(r);
  int n = columns_from_json(o, cols, NCOLS);
  if (n < 0) {
    walk_record_free(r);
    return -1;
  }
  r->n = r->cap = n;
  return 0;
}

cJSON* drop_record_tree(const DropRecord* cr) {
  DropRecord* r = (DropRecord*)cr; // the macro takes addresses; nothing is written
  DROP_COLUMNS(r);
  return columns_tree(r->n, cols, NCOLS);
}

int drop_record_from_json(const cJSON* o, DropRecord* r) {
  memset(r, 0, sizeof *r);
  DROP_COLUMNS(r);
  int n = columns_from_json(o, cols, NCOLS);
  if (n < 0) {
    drop_record_free(r);
    return -1;
  }
  r->n = r->cap = n;
  return 0;
}

// ---------------------------------------------------------------- the database

int study_db_run(Sweep* sw, int fresh, int jobs, SweepRunner fn, void* user, SweepDb** db, SweepExec* x) {
  char err[2048];
  *db = NULL;
  if (fresh) {
    static const char* const ext[3] = {"", "-wal", "-shm"};
    for (int k = 0; k < 3; k++) {
      char p[1100];
      snprintf(p, sizeof p, "%s%s", sw->database, ext[k]);
      if (unlink(p) != 0 && errno != ENOENT) {
        cli_error("--fresh: cannot delete '%s': %s", p, strerror(errno));
        return -1;
      }
    }
  }
  if (!(*db = sweep_db_open(sw, err, sizeof err))) {
    cli_error("%s (or start over with --fresh)", err);
    return -1;
  }
  sweep_db_forget_failed(*db);
  memset(x, 0, sizeof *x);
  x->jobs = jobs;
  x->runner = fn;
  x->user = user;
  if (sweep_execute(sw, *db, x, err, sizeof err)) {
    cli_error("%s", err);
    sweep_db_close(*db);
    *db = NULL;
    return -1;
  }
  return 0;
}

cJSON* study_db_point(SweepDb* db, const Sweep* sw, int i, char* err, size_t errsz) {
  char* text = NULL;
  int rc = sweep_db_fetch(db, sw, i, &text, err, errsz);
  if (rc != 1) return NULL;
  cJSON* o = cJSON_Parse(text);
  free(text);
  if (!o) snprintf(err, errsz, "%s: the JSON recorded for point %d cannot be read", sw->database, i);
  return o;
}
