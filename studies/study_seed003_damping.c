/* sprung — studies/study_seed003_damping.c: `sprung study seed003 --damping` fits the spring
 * damping seed 003 does not publish and tests it on cases the fit did not see.
 *
 * Lossless, the b-SEA x1 robot rebounds about 50 % too much and BioBiped1 Set 1 bounces 9 times
 * against Table IV's once. A constant tendon damping c fitted on each set alone comes out
 * different for the two sets (printed first), roughly in the ratio of their spring stiffnesses:
 * what a damping proportional to the stretch gives, F = k s + lambda s s_dot (the form of the
 * paper's own contact law, Table I). So one lambda is fitted on Set 2 and tested on Set 1 (held
 * out); and one
 * b-SEA deflection damping, (c + lambda |psi - q|) d/dt(psi - q), is fitted on Table III's 1 x 87
 * row and tested on 5, 10 and 20 x 87. The fit: golden-section search on log lambda minimising the
 * RMS relative error of the case's published rebound metrics (energy restitution, hop, clearance,
 * duty factor, flight, GRF of every published bounce; a bounce sprung lacks, or has beyond the
 * table's count, counts as 100 % on each). The torques are left out: they also depend on the
 * b-SEA transmission ratio, itself set from Table III's 1 x 87 row. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "studies.h"
#include "finding.h"
#include "json_out.h"
#include "sprung/robots/robots.h"
#include "study_db.h"

enum { R_ER, R_HOP, R_CLEAR, R_DUTY, R_FLIGHT, R_GRF, NR };
static const char* const kR[NR] = {"E-rest%", "hop m", "clear m", "duty%", "flight ms", "GRF N"};

typedef struct {
  const char* label;
  sprBioBipedVariant variant;
  double scale;
  int set, npaper;
  double paper[4][NR];
} DCase;

// Tables III and IV's rebound metrics (15 cm), as printed
static const DCase kD[] = {
    {"b-SEA 1 x 87",
     SPR_BIOBIPED_BSEA,
     1,
     1,
     2,
     {{26.9, 0.082, 0.035, 40.14, 169, 224.6}, {31.99, 0.034, 0.006, 64.10, 69, 132.38}}},
    {"b-SEA 5 x 87", SPR_BIOBIPED_BSEA, 5, 1, 1, {{12.71, 0.048, 0.014, 47.09, 108, 307.78}}},
    {"b-SEA 10 x 87", SPR_BIOBIPED_BSEA, 10, 1, 1, {{11.33, 0.044, 0.012, 48.48, 101, 317.71}}},
    {"b-SEA 20 x 87", SPR_BIOBIPED_BSEA, 20, 1, 1, {{10.71, 0.043, 0.011, 49.48, 97, 321.11}}},
    {"BioBiped1 Set 1", SPR_BIOBIPED_BIOBIPED1, 1, 1, 1, {{31.3, 0.11, 0.032, 51.88, 165, 213.11}}},
    {"BioBiped1 Set 2",
     SPR_BIOBIPED_BIOBIPED1,
     1,
     2,
     4,
     {{44.61, 0.118, 0.066, 35.73, 222, 205.18},
      {53.08, 0.070, 0.030, 45.52, 151, 155.16},
      {54.90, 0.043, 0.012, 57.83, 96, 122.13},
      {59.08, 0.028, 0.003, 75.25, 48, 96.70}}},
};
enum { ND = sizeof kD / sizeof kD[0] };

// spr_biobiped_drop with one damping parameter (c or lambda) of every tendon (or b-SEA) set in
// the built spec: the robot's parameters have no lambda, so the study sets the plugins' own
static sprStatus drop_damped(const sprBioBipedParams* p, const char* plugin_prefix, const char* param, double value,
                             sprDropResult* out, char* err, size_t errsz) {
  sprDropOptions o = spr_drop_options_default();
  sprSpec* s = spr_spec_new();
  sprBioBiped bb;
  sprStatus st = spr_biobiped_build(s, p, &bb, err, errsz);
  for (int a = 0; st == SPR_OK && a < spr_spec_actuator_count(s); a++) {
    const sprActuatorPlugin* pl = spr_spec_actuator_plugin(s, a);
    if (pl && !strncmp(pl->name, plugin_prefix, strlen(plugin_prefix)) &&
        spr_spec_set_actuator_param(s, a, param, value) != SPR_OK) {
      snprintf(err, errsz, "%s", spr_spec_error(s));
      st = SPR_ERR_INVALID;
    }
  }
  sprOptions so = spr_spec_options(s);
  so.integrator = o.integrator;
  so.timestep = o.dt;
  so.rtol = o.rtol;
  so.atol = o.atol;
  if (st == SPR_OK && spr_spec_set_options(s, &so) != SPR_OK) {
    snprintf(err, errsz, "%s", spr_spec_error(s));
    st = SPR_ERR_INVALID;
  }
  sprModel* m = st == SPR_OK ? spr_compile(s, err, errsz) : NULL;
  spr_spec_free(s);
  if (!m) return st == SPR_OK ? SPR_ERR_INVALID : st;
  sprData* d = spr_data_new(m, err, errsz);
  sprDropAnalyzer* an = d ? spr_drop_analyzer_new(m, bb.groups, bb.ngroups, err, errsz) : NULL;
  st = d && an ? spr_drop_analyzer_set_criteria(an, &o.criteria, err, errsz) : SPR_ERR_INVALID;
  if (st == SPR_OK) {
    spr_drop_analyzer_step(an, m, d);
    while (d->time < o.t_max && !spr_drop_analyzer_settled(an)) {
      if ((st = spr_step(m, d)) != SPR_OK) {
        snprintf(err, errsz, "%s", d->error);
        break;
      }
      spr_drop_analyzer_step(an, m, d);
    }
    spr_drop_analyzer_finish(an, m, d, out);
  }
  spr_drop_analyzer_free(an);
  spr_data_free(d);
  spr_model_free(m);
  return st;
}

static void rebound(const sprDropBounce* b, double* v) {
  v[R_ER] = 100 * b->energy_restitution;
  v[R_HOP] = b->hopping_height;
  v[R_CLEAR] = b->ground_clearance;
  v[R_DUTY] = 100 * b->duty_factor;
  v[R_FLIGHT] = 1e3 * b->flight_time;
  v[R_GRF] = b->peak_grf_leg;
}

typedef struct {
  sprDropResult r;
  double rms, median; // relative errors over the published rebound metrics
} Eval;

static int cmp_d(const void* a, const void* b) {
  double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

static int eval_case(const sprBioBipedParams* base, int c, const char* param, double lambda, Eval* e, char* err,
                     size_t errsz) {
  const DCase* k = &kD[c];
  sprBioBipedParams p = *base;
  p.variant = k->variant;
  p.height = 0.15;
  p.stiffness_scale = k->scale;
  p.tendon_set = k->set;
  if (drop_damped(&p, k->variant == SPR_BIOBIPED_BSEA ? "bsea" : "tendon", param, lambda, &e->r, err, errsz) != SPR_OK)
    return -1;
  double rel[4 * NR + 4 * NR], ss = 0;
  int n = 0;
  const int nb = e->r.nbounce > k->npaper ? (e->r.nbounce < 4 ? e->r.nbounce : 4) : k->npaper;
  for (int b = 0; b < nb; b++) {
    double v[NR];
    if (b < e->r.nbounce) rebound(&e->r.bounce[b], v);
    for (int m = 0; m < NR; m++) {
      double x = b < e->r.nbounce && b < k->npaper ? fabs(v[m] - k->paper[b][m]) / k->paper[b][m] : 1.0;
      rel[n++] = x;
      ss += x * x;
    }
  }
  e->rms = sqrt(ss / n);
  qsort(rel, (size_t)n, sizeof rel[0], cmp_d);
  e->median = n % 2 ? rel[n / 2] : 0.5 * (rel[n / 2 - 1] + rel[n / 2]);
  return 0;
}

// golden-section search of log lambda in [lo, hi] on case c's RMS error
static int fit(const sprBioBipedParams* base, int c, const char* param, double lo, double hi, double* best, Eval* e,
               int* nev, char* err, size_t errsz) {
  const double g = (sqrt(5) - 1) / 2;
  double a = log(lo), b = log(hi), x1 = b - g * (b - a), x2 = a + g * (b - a);
  Eval e1, e2;
  if (eval_case(base, c, param, exp(x1), &e1, err, errsz) || eval_case(base, c, param, exp(x2), &e2, err, errsz))
    return -1;
  *nev = 2;
  while (b - a > 0.02) { // 2 % in lambda
    if (e1.rms < e2.rms) {
      b = x2, x2 = x1, e2 = e1, x1 = b - g * (b - a);
      if (eval_case(base, c, param, exp(x1), &e1, err, errsz)) return -1;
    } else {
      a = x1, x1 = x2, e1 = e2, x2 = a + g * (b - a);
      if (eval_case(base, c, param, exp(x2), &e2, err, errsz)) return -1;
    }
    ++*nev;
  }
  *best = e1.rms < e2.rms ? exp(x1) : exp(x2);
  *e = e1.rms < e2.rms ? e1 : e2;
  return 0;
}

static void row(cJSON* js, const char* param, const char* role, int c, double value, const Eval* e) {
  const DCase* k = &kD[c];
  printf("  %-16s %-9s %3d bounces (paper %d)  rebound metrics: median error %5.1f %%, RMS %5.1f %%\n", k->label, role,
         e->r.nbounce, k->npaper, 100 * e->median, 100 * e->rms);
  for (int b = 0; b < k->npaper && b < e->r.nbounce; b++) {
    double v[NR];
    rebound(&e->r.bounce[b], v);
    printf("      #%d", b + 1);
    for (int m = 0; m < NR; m++) printf("  %s %.4g (%.4g)", kR[m], v[m], k->paper[b][m]);
    putchar('\n');
  }
  cJSON* o = sj_add_obj(js, NULL);
  sj_add_str(o, "case", k->label);
  sj_add_str(o, "role", role);
  sj_add_str(o, "param", param);
  sj_add_num_digits(o, "value", value, 6);
  sj_add_int(o, "bounces", e->r.nbounce);
  sj_add_int(o, "paper_bounces", k->npaper);
  sj_add_num_digits(o, "median_pct", 100 * e->median, 6);
  sj_add_num_digits(o, "rms_pct", 100 * e->rms, 6);
}

int study_seed003_damping(const sprBioBipedParams* base, const char* dir) {
  char err[512], path[1024];
  FILE* jf = cli_open_out(path, sizeof path, dir, "seed003_damping.json"); // says why it fails
  if (!jf) return CLI_FAIL;
  printf(
      "spring damping fitted on one case, tested on the held-out ones (15 cm; rebound metrics; lossless otherwise)\n");
  cJSON* doc = cJSON_CreateObject();
  sj_add_str(doc, "study", "seed003");
  sj_add_str(doc, "backend", spr_backend_name(base->backend));
  cJSON* js = sj_add_arr(doc, "damping");
  int rc = CLI_OK;
  // the constant damping c fitted on each set alone first: the evidence for lambda (its ratio
  // between the sets against their springs'), then lambda fitted on one case, the others held out
  static const struct {
    const char *what, *param;
    int fit, test[3], ntest;
    double lo, hi;
  } kFits[4] = {
      {"tendon spring, constant c [N s/m]; fitted on Set 1 alone", "c", 4, {0}, 0, 1, 1e3},
      {"tendon spring, constant c [N s/m]; fitted on Set 2 alone", "c", 5, {0}, 0, 1, 1e3},
      {"tendon spring, F = k s + lambda s s_dot [N s/m^2]; fitted on Set 2", "lambda", 5, {4}, 1, 100, 1e5},
      {"b-SEA spring, (c + lambda |e|) e_dot [N m s/rad^2]; fitted on 1 x 87", "lambda", 0, {1, 2, 3}, 3, 0.1, 1e3}};
  for (int f = 0; f < 4 && rc == CLI_OK; f++) {
    double lam;
    Eval e;
    int nev;
    if (fit(base, kFits[f].fit, kFits[f].param, kFits[f].lo, kFits[f].hi, &lam, &e, &nev, err, sizeof err)) {
      rc = CLI_FAIL;
      break;
    }
    Eval e0;
    if (eval_case(base, kFits[f].fit, kFits[f].param, 0, &e0, err, sizeof err)) {
      rc = CLI_FAIL;
      break;
    }
    printf("%s: %s = %.4g (%d drops)\n", kFits[f].what, kFits[f].param, lam, nev);
    row(js, kFits[f].param, "lossless", kFits[f].fit, 0, &e0);
    row(js, kFits[f].param, "fit", kFits[f].fit, lam, &e);
    for (int t = 0; t < kFits[f].ntest; t++) {
      Eval h, h0;
      if (eval_case(base, kFits[f].test[t], kFits[f].param, lam, &h, err, sizeof err) ||
          eval_case(base, kFits[f].test[t], kFits[f].param, 0, &h0, err, sizeof err)) {
        rc = CLI_FAIL;
        break;
      }
      row(js, kFits[f].param, "lossless", kFits[f].test[t], 0, &h0);
      row(js, kFits[f].param, "held out", kFits[f].test[t], lam, &h);
    }
    putchar('\n');
  }
  if (rc != CLI_OK) cli_error("%s", err);
  if (study_write_json(jf, path, doc)) rc = CLI_FAIL; // the runs done so far, as before, also after an error
  cJSON_Delete(doc);
  if (rc == CLI_OK) printf("wrote %s\n", path);
  return rc;
}
