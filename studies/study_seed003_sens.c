/* sprung — studies/study_seed003_sens.c: `sprung study seed003 --sensitivity` runs every
 * choice seed 003 leaves unpublished over its plausible range and prints how much each metric
 * moves against the default model: a reproduction that shows its own uncertainty.
 *
 * The choices are ONE table (kChoices): a name, what it is, its values (the first is sprung's
 * default) and how a value is applied to the robot's parameters and the drop options. A new
 * unpublished choice is one more row. The runs are the points of an in-process sweep recorded
 * in DIR/sensitivity.db (study_db.h): --jobs threads, a rerun reads back what is recorded. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "studies.h"
#include "sprung/robots/robots.h"
#include "json_out.h"
#include "study_db.h"

typedef struct {
  const char* name;
  const char* what;
  int nvalue;
  const char* value[8]; // value[0]: the default
  /// apply one value to the parameters / drop options: 0, or -1 (unknown value)
  int (*apply)(sprBioBipedParams* p, sprDropOptions* o, const char* value);
} Choice;

static int set_posture(sprBioBipedParams* p, sprDropOptions* o, const char* v) {
  (void)o;
  return spr_biobiped_posture(v, &p->posture) == SPR_OK ? 0 : -1;
}
static int set_stiction(sprBioBipedParams* p, sprDropOptions* o, const char* v) {
  (void)o;
  return spr_biobiped_stiction(v, &p->stiction) == SPR_OK ? 0 : -1;
}
static int set_sole_points(sprBioBipedParams* p, sprDropOptions* o, const char* v) {
  (void)o;
  char* end;
  long n = strtol(v, &end, 10);
  if (*end || n < 1 || n > 16) return -1;
  p->sole_points = (int)n;
  return 0;
}
static int set_segments(sprBioBipedParams* p, sprDropOptions* o, const char* v) {
  (void)o;
  sprBioBipedSegments s;
  return spr_biobiped_segments_from_name(v, &s) == SPR_OK && spr_biobiped_segments(p, s) == SPR_OK ? 0 : -1;
}

// a number from a row's value text; -1 when it is not one
static int num(const char* v, double* x) {
  char* end;
  *x = strtod(v, &end);
  return end != v && !*end && isfinite(*x) ? 0 : -1;
}
static int set_losses(sprBioBipedParams* p, sprDropOptions* o, const char* v) {
  (void)o;
  if (strcmp(v, "on") && strcmp(v, "off")) return -1;
  spr_biobiped_losses(p, !strcmp(v, "on"));
  return 0;
}
static int set_gear_eta(sprBioBipedParams* p, sprDropOptions* o, const char* v) { // "eta/eta_back"
  (void)o;
  char a[32], *b;
  snprintf(a, sizeof a, "%s", v);
  if (!(b = strchr(a, '/'))) return -1;
  *b++ = '\0';
  return num(a, &p->gear_eta) || num(b, &p->gear_eta_back) ? -1 : 0;
}
static int set_gear_tau_c(sprBioBipedParams* p, sprDropOptions* o, const char* v) {
  (void)o;
  return num(v, &p->gear_tau_c);
}
static int set_tendon_c(sprBioBipedParams* p, sprDropOptions* o, const char* v) {
  (void)o;
  return num(v, &p->tendon_c);
}
static int set_tendon_mu(sprBioBipedParams* p, sprDropOptions* o, const char* v) { // over a quarter turn
  (void)o;
  if (num(v, &p->tendon_mu)) return -1;
  p->tendon_wrap = p->tendon_mu > 0 ? M_PI / 2 : 0;
  return 0;
}
static int set_clearance(sprBioBipedParams* p, sprDropOptions* o, const char* v) { // mm
  (void)p;
  if (num(v, &o->criteria.clearance)) return -1;
  o->criteria.clearance *= 1e-3;
  return 0;
}
static int set_min_flight(sprBioBipedParams* p, sprDropOptions* o, const char* v) { // ms
  (void)p;
  if (num(v, &o->criteria.min_flight)) return -1;
  o->criteria.min_flight *= 1e-3;
  return 0;
}
static int set_bsea_ratio(sprBioBipedParams* p, sprDropOptions* o, const char* v) {
  (void)o;
  return num(v, &p->bsea_ratio);
}

// every choice seed 003 does not publish (docs/guide/robots.md gives each one's reasons)
static const Choice kChoices[] = {
    {"posture",
     "sign of the ankle angle: one pitch sense (toe-down 29 deg) or the ankle reversed (sole -1 deg)",
     2,
     {"pitch", "flat"},
     set_posture},
    {"stiction",
     "Table I's stiction spring k_t and damper d_t at every contact point, or the foot's total",
     2,
     {"point", "foot"},
     set_stiction},
    {"sole_points",
     "contact points across the sole in the heel and toe rows (2: a box sole's corners)",
     4,
     {"2", "1", "4", "10"},
     set_sole_points},
    {"segments",
     "segment mass set at the same total mass (light-legs: knee/ankle motors on the trunk)",
     2,
     {"default", "light-legs"},
     set_segments},
    // the actuation's losses (seed 003 omits Coulomb friction; values and sources: docs/guide/robots.md)
    {"losses",
     "every actuation loss at BioBiped1's hardware values (GP 32 C efficiency, RE 30 no-load, tendons)",
     2,
     {"off", "on"},
     set_losses},
    {"gear_eta",
     "gearbox efficiency driving / backdriven (data sheet 0.70; backdriven 2 - 1/eta; lower at part load)",
     3,
     {"1/1", "0.7/0.57", "0.6/0.33"},
     set_gear_eta},
    {"gear_tau_c",
     "gearbox no-load Coulomb friction at the output, N m (RE 30 no-load current x kt x 66 = 0.28)",
     3,
     {"0", "0.28", "0.5"},
     set_gear_tau_c},
    {"tendon_c",
     "damping of every tendon's spring, N s/m (loss factor 0 to about 0.3)",
     4,
     {"0", "20", "80", "150"},
     set_tendon_c},
    {"tendon_mu",
     "friction coefficient of each cable on its guide over a quarter turn (cable on aluminium 0.1-0.3)",
     3,
     {"0", "0.15", "0.3"},
     set_tendon_mu},
    // what the paper counts (it defines neither)
    {"bounce_clearance",
     "clearance a flight needs to count as a bounce, mm (the paper counts a 3 mm bounce)",
     3,
     {"2", "0.5", "3"},
     set_clearance},
    {"bounce_min_flight",
     "shortest flight that counts as a bounce, ms (the paper counts a 48 ms flight)",
     3,
     {"10", "5", "48"},
     set_min_flight},
    {"bsea_ratio",
     "b-SEA joint/gearbox torque ratio (Tables III-IV imply 2.21 to 3.36)",
     3,
     {"2.34", "2.21", "3.36"},
     set_bsea_ratio},
};
enum { NCHOICE = sizeof kChoices / sizeof kChoices[0] };

typedef struct {
  const char* label;
  sprBioBipedVariant variant;
  double height, scale;
  int set;
} SCase;

// the drops the metrics are read from: Table II's three heights, the b-SEA robot and both
// BioBiped1 sets at 15 cm; then the three critical heights
static const SCase kSCases[] = {
    {"stiff 0.05 m", SPR_BIOBIPED_STIFF, 0.05, 1, 1},        {"stiff 0.10 m", SPR_BIOBIPED_STIFF, 0.10, 1, 1},
    {"stiff 0.15 m", SPR_BIOBIPED_STIFF, 0.15, 1, 1},        {"b-SEA 1 x 87", SPR_BIOBIPED_BSEA, 0.15, 1, 1},
    {"BioBiped1 Set 1", SPR_BIOBIPED_BIOBIPED1, 0.15, 1, 1}, {"BioBiped1 Set 2", SPR_BIOBIPED_BIOBIPED1, 0.15, 1, 2},
};
enum { NSCASE = sizeof kSCases / sizeof kSCases[0] };

enum { S_NB, S_ER, S_HOP, S_DUTY, S_FLIGHT, S_TMA, S_TMK, S_TMH, S_GRF, S_LA, S_LK, S_LH, NSMET };
static const char* const kSMet[NSMET] = {"bounces", "E-rest%", "hop m",   "duty%",   "flight",  "tM ank",
                                         "tM kne",  "tM hip",  "GRF/leg", "lev ank", "lev kne", "lev hip"};
static const char* const kSMetKey[NSMET] = {
    "bounces",   "energy_restitution_pct", "hopping_height_m", "duty_factor_pct",
    "flight_ms", "tauM_ankle_Nm",          "tauM_knee_Nm",     "tauM_hip_Nm",
    "grf_leg_N", "lever_ankle_mm",         "lever_knee_mm",    "lever_hip_mm"};

typedef struct {
  int choice, value; // choice -1: the default model
  int scase;         // < NSCASE: a drop; NSCASE + v: the critical height of variant v
} SPoint;

typedef struct {
  sprBioBipedParams base;
  SPoint pt[512];
  int n;
} SPlan;

static int apply(const SPlan* pl, const SPoint* p, sprBioBipedParams* q, sprDropOptions* o) {
  *q = pl->base;
  *o = spr_drop_options_default();
  return p->choice < 0 ? 0 : kChoices[p->choice].apply(q, o, kChoices[p->choice].value[p->value]);
}

static void run_spoint(const Sweep* sw, int i, void* user, SweepResult* r) {
  (void)sw;
  const SPlan* pl = user;
  const SPoint* p = &pl->pt[i];
  sprBioBipedParams q;
  sprDropOptions o;
  if (apply(pl, p, &q, &o)) {
    snprintf(r->error, sizeof r->error, "%s: unknown value '%s'", kChoices[p->choice].name,
             kChoices[p->choice].value[p->value]);
    return;
  }
  if (p->scase >= NSCASE) {
    q.variant = (sprBioBipedVariant)(p->scase - NSCASE);
    double h = NAN;
    if (spr_biobiped_critical_height(&q, q.limit, 0.01, 2.0, 0.005, &h, r->error, sizeof r->error) != SPR_OK) return;
    cJSON* doc = cJSON_CreateObject();
    sj_add_num(doc, "critical_height", h);
    study_result(r, doc);
  } else {
    const SCase* c = &kSCases[p->scase];
    q.variant = c->variant;
    q.height = c->height;
    q.stiffness_scale = c->scale;
    q.tendon_set = c->set;
    sprDropResult d;
    if (spr_biobiped_drop(&q, &o, &d, r->error, sizeof r->error) != SPR_OK) return;
    cJSON* doc = cJSON_CreateObject();
    sj_add(doc, "drop", study_drop_node(&q, &d));
    study_result(r, doc);
  }
}

static void smetrics(const sprDropResult* d, double* v) {
  for (int m = 0; m < NSMET; m++) v[m] = NAN;
  v[S_NB] = d->nbounce;
  if (d->nbounce > 0) {
    const sprDropBounce* b = &d->bounce[0];
    v[S_ER] = 100 * b->energy_restitution;
    v[S_HOP] = b->hopping_height;
    v[S_DUTY] = 100 * b->duty_factor;
    v[S_FLIGHT] = 1e3 * b->flight_time;
  }
  v[S_TMA] = d->peak_gearbox[2];
  v[S_TMK] = d->peak_gearbox[1];
  v[S_TMH] = d->peak_gearbox[0];
  v[S_GRF] = d->peak_grf_leg;
  for (int g = 0; g < 3; g++) v[S_LA + g] = d->peak_grf_leg > 0 ? 1e3 * d->peak_gearbox[2 - g] / d->peak_grf_leg : NAN;
}

// the value a point recorded: the metrics of its drop, or its critical height in v[0]
static int read_spoint(SweepDb* db, const Sweep* sw, int i, int crit, double* v, char* err, size_t errsz) {
  cJSON* o = study_db_point(db, sw, i, err, errsz);
  if (!o) return -1;
  if (crit) {
    const cJSON* h = cJSON_GetObjectItemCaseSensitive(o, "critical_height");
    v[0] = cJSON_IsNumber(h) ? h->valuedouble : NAN;
  } else {
    sprDropResult d;
    drop_result_from_json(cJSON_GetObjectItemCaseSensitive(o, "drop"), &d);
    smetrics(&d, v);
  }
  cJSON_Delete(o);
  return 0;
}

// change of one metric against the default: the difference for bounce counts, else percent
static void put_change(int m, double v, double ref) {
  if (isnan(v) || isnan(ref))
    printf(" %8s", "-");
  else if (m == S_NB)
    printf(" %+8.0f", v - ref);
  else if (ref == 0)
    printf(" %8s", v == 0 ? "0" : "inf");
  else
    printf(" %+7.1f%%", 100 * (v - ref) / fabs(ref));
}

int study_seed003_sensitivity(const sprBioBipedParams* base, const char* dir, const char* only, int critical, int fresh,
                              int jobs) {
  int first = 0, last = NCHOICE - 1;
  if (only) {
    first = -1;
    for (int c = 0; c < NCHOICE; c++)
      if (!strcmp(only, kChoices[c].name)) first = last = c;
    if (first < 0) {
      char names[256] = "";
      for (int c = 0; c < NCHOICE; c++)
        snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", c ? ", " : "", kChoices[c].name);
      cli_error("--only '%s' is not an unpublished choice of seed 003 (%s)", only, names);
      return CLI_USAGE;
    }
  }
  double t0 = cli_wall_seconds();
  char err[512], path[1024];
  snprintf(path, sizeof path, "%s/sensitivity.db", dir);
  static const char* const kParams[6] = {"choice", "value", "run", "mass_scale", "contact_share", "model"};
  Sweep sw;
  SPlan* pl = calloc(1, sizeof *pl);
  const char* const shared[2] = {"--backend", spr_backend_name(base->backend)}; // the cache's identity
  if (!pl || sweep_define(&sw, "study seed003 --sensitivity", path, 6, kParams, 2, shared, err, sizeof err)) {
    cli_error("%s", pl ? err : "out of memory");
    free(pl);
    return CLI_FAIL;
  }
  pl->base = *base;
  char ms[32], cs[32], model[64];
  study_num_text(base->mass_scale, ms, sizeof ms);
  study_num_text(base->contact_share, cs, sizeof cs);
  // the default model's own choices, so a database from another default is not read back
  snprintf(model, sizeof model, "%s/%s/%d/%s", spr_biobiped_posture_name(base->posture),
           spr_biobiped_stiction_name(base->stiction), base->sole_points, spr_biobiped_segments_name(base->segments));
  const int nrun = NSCASE + (critical ? 3 : 0);
  int oom = 0;
  for (int c = -1; c <= last; c++) { // c = -1: the default model, then each choice's other values
    if (c == 0) c = first;
    for (int v = c < 0 ? 0 : 1; v < (c < 0 ? 1 : kChoices[c].nvalue); v++)
      for (int k = 0; k < nrun; k++) {
        char run[48];
        if (k < NSCASE)
          snprintf(run, sizeof run, "%s", kSCases[k].label);
        else
          snprintf(run, sizeof run, "critical %s", spr_biobiped_variant_name((sprBioBipedVariant)(k - NSCASE)));
        const char* vals[6] = {
            c < 0 ? "default" : kChoices[c].name, c < 0 ? "-" : kChoices[c].value[v], run, ms, cs, model};
        if (pl->n >= (int)(sizeof pl->pt / sizeof pl->pt[0]) || sweep_add_point(&sw, vals) < 0)
          oom = 1;
        else
          pl->pt[pl->n++] = (SPoint){c, v, k};
      }
  }
  if (oom) {
    cli_error("too many sensitivity runs (or out of memory)");
    sweep_free(&sw);
    free(pl);
    return CLI_FAIL;
  }
  SweepDb* db = NULL;
  SweepExec x;
  if (study_db_run(&sw, fresh, jobs, run_spoint, pl, &db, &x)) {
    sweep_free(&sw);
    free(pl);
    return CLI_FAIL;
  }

  char csv_path[1024];
  FILE* csv = cli_open_out(csv_path, sizeof csv_path, dir, "seed003_sensitivity.csv");
  if (!csv) {
    sweep_db_close(db);
    sweep_free(&sw);
    free(pl);
    return CLI_FAIL;
  }
  fprintf(csv, "choice,value,run,metric,default,sprung,change,change_unit\n");
  int rc = CLI_OK;
  double ref[NSCASE][NSMET], ref_crit[3] = {NAN, NAN, NAN};
  for (int k = 0; k < nrun && rc == CLI_OK; k++) {
    double v[NSMET];
    if (read_spoint(db, &sw, k, k >= NSCASE, v, err, sizeof err))
      rc = CLI_FAIL;
    else if (k < NSCASE)
      memcpy(ref[k], v, sizeof v);
    else
      ref_crit[k - NSCASE] = v[0];
  }

  printf(
      "seed 003's unpublished choices: what each moves, against sprung's default model\n"
      "(every choice at the default's calibration: mass scale %s, contact share %s; first bounce, whole-run\n"
      "gearbox peaks tM [N m], lever = tM / GRF of one leg [mm]; bounces as a difference, the rest in %%)\n\n",
      ms, cs);
  printf("  %-22s", "default model");
  for (int m = 0; m < NSMET; m++) printf(" %8s", kSMet[m]);
  putchar('\n');
  for (int k = 0; k < NSCASE && rc == CLI_OK; k++) {
    printf("  %-22s", kSCases[k].label);
    for (int m = 0; m < NSMET; m++) printf(m == S_NB ? " %8.0f" : m == S_HOP ? " %8.3f" : " %8.2f", ref[k][m]);
    putchar('\n');
  }
  if (critical && rc == CLI_OK)
    printf("  critical heights [m]    stiff %.3f, b-SEA %.3f, BioBiped1 %.3f\n", ref_crit[0], ref_crit[1], ref_crit[2]);
  putchar('\n');

  int pi = nrun;
  for (int c = first; c <= last && rc == CLI_OK; c++) {
    const Choice* ch = &kChoices[c];
    printf("%s: %s (default %s)\n", ch->name, ch->what, ch->value[0]);
    double lo[NSMET], hi[NSMET];
    for (int m = 0; m < NSMET; m++) lo[m] = INFINITY, hi[m] = -INFINITY;
    for (int v = 1; v < ch->nvalue && rc == CLI_OK; v++) {
      printf("  = %-20s", ch->value[v]);
      for (int m = 0; m < NSMET; m++) printf(" %8s", kSMet[m]);
      putchar('\n');
      for (int k = 0; k < nrun; k++, pi++) {
        double val[NSMET];
        if (read_spoint(db, &sw, pi, k >= NSCASE, val, err, sizeof err)) {
          rc = CLI_FAIL;
          break;
        }
        if (k >= NSCASE) {
          int vv = k - NSCASE;
          printf("    critical %-12s %.3f m (default %.3f m)\n", spr_biobiped_variant_name((sprBioBipedVariant)vv),
                 val[0], ref_crit[vv]);
          fprintf(csv, "%s,%s,critical %s,critical_height_m,%.6g,%.6g,%.4g,pct\n", ch->name, ch->value[v],
                  spr_biobiped_variant_name((sprBioBipedVariant)vv), ref_crit[vv], val[0],
                  100 * (val[0] - ref_crit[vv]) / ref_crit[vv]);
          continue;
        }
        printf("    %-20s", kSCases[k].label);
        for (int m = 0; m < NSMET; m++) {
          put_change(m, val[m], ref[k][m]);
          double d = m == S_NB ? val[m] - ref[k][m] : 100 * (val[m] - ref[k][m]) / fabs(ref[k][m]);
          if (isfinite(d)) {
            lo[m] = fmin(lo[m], d);
            hi[m] = fmax(hi[m], d);
          }
          fprintf(csv, "%s,%s,%s,%s,%.6g,%.6g,%.4g,%s\n", ch->name, ch->value[v], kSCases[k].label, kSMetKey[m],
                  ref[k][m], val[m], d, m == S_NB ? "count" : "pct");
        }
        putchar('\n');
      }
    }
    if (rc != CLI_OK) break;
    printf("  range over its values and the drops (min .. max change):\n  %-22s", "");
    for (int m = 0; m < NSMET; m++) printf(" %8s", kSMet[m]);
    printf("\n  %-22s", "min");
    for (int m = 0; m < NSMET; m++)
      if (isfinite(lo[m]))
        printf(m == S_NB ? " %+8.0f" : " %+7.1f%%", lo[m]);
      else
        printf(" %8s", "-");
    printf("\n  %-22s", "max");
    for (int m = 0; m < NSMET; m++)
      if (isfinite(hi[m]))
        printf(m == S_NB ? " %+8.0f" : " %+7.1f%%", hi[m]);
      else
        printf(" %8s", "-");
    printf("\n\n");
  }
  if (rc != CLI_OK) {
    cli_error("%s", err);
    cli_abort_out(csv);
  } else if (cli_close_out(csv, csv_path)) {
    rc = CLI_FAIL;
  }
  if (rc == CLI_OK)
    printf("wrote %s in %.2f s\n%d runs: %d run now on %d thread%s, %d from the database %s\n", csv_path,
           cli_wall_seconds() - t0, sw.npoint, x.ran, jobs, jobs == 1 ? "" : "s", x.skipped, sw.database);
  sweep_db_close(db);
  sweep_free(&sw);
  free(pl);
  return rc;
}
