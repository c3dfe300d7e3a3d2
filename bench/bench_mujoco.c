/* sprung bench — bench_mujoco.c: sprung against MuJoCo on the same models, in one process.
 *
 *   drop      the BioBiped b-SEA robot dropped from 15 cm, 1.5 s simulated (--quick: 0.3 s), semi-implicit Euler
 *             against MuJoCo's Euler at dt = 5e-5, 1e-4 (the model's default) and 2e-4 s, and
 *             RK4 against RK4 at 1e-4 s; the port validated by peak GRF, bounces and CoM path
 *   scaling   serial chains and binary trees of 7, 15, 31, 63, 127 DOF, Euler at 1e-4 s
 *   accuracy  energy drift of the double pendulum (examples/urdf/double_pendulum.urdf) over 10 s,
 *             RK4 and Euler in both engines at the same step
 *   robots    public robots without contact (every .urdf in --robots DIR, default a set from
 *             tests/data/urdf-public), fixed base as MuJoCo's URDF import, limits and damping off:
 *             sprung on Bullet, sprung native and MuJoCo side by side, RK4 and Euler at 1e-4 s;
 *             a robot with <mimic> couplings once with them and once without (MuJoCo never has them)
 * Every timing is repeated with the two engines interleaved (sprung, MuJoCo, then MuJoCo,
 * sprung, ...); medians and the min-max spread are printed, and the ratio is taken rep by rep.
 * The MuJoCo models are written from the compiled sprung models by mjcf_export.c.
 *
 * usage: bench_mujoco [all|drop|scaling|accuracy|robots]... [--json] [--reps N] [--quick]
 *                     [--mjcf-dir DIR] [--source-dir DIR] [--robots DIR]
 * Timing is a benchmark, never a test. */
#include <dirent.h>
#include <math.h>

#include "bench_common.h"
#include "mjcf_export.h"
#include "sprung/robots/robots.h"
#include "sprung/sprung.h"

#ifndef SPRUNG_SOURCE_DIR
#define SPRUNG_SOURCE_DIR "."
#endif

static int g_reps = 7;
static int g_quick = 0;
static int g_json = 0;
static const char* g_mjcf_dir = NULL;
static const char* g_src = SPRUNG_SOURCE_DIR;
static const char* g_robots = NULL;
static int g_mj_warnings = 0;
static double g_contact_d = 0.01; // MuJoCo contact impedance (solimp dmin = dmax); 0: MuJoCo's default

static void on_mj_warning(const char* msg) {
  if (g_mj_warnings++ < 3) fprintf(stderr, "MuJoCo warning: %s\n", msg);
}

static void die(const char* what, const char* msg) {
  fprintf(stderr, "bench_mujoco: %s: %s\n", what, msg);
  exit(1);
}

// ---------------------------------------------------------------- a model in both engines

typedef struct {
  sprModel* m;
  sprData* d;
  sprData* d0; // the initial state (for models exported without a keyframe)
  mjModel* mm;
  mjData* md;
  sprMjcfMap map;
} Pair;

static void pair_open(Pair* p, sprModel* m, const sprMjcfOptions* o, const char* save_as) {
  char err[1024];
  p->m = m;
  p->d = spr_data_new(m, err, sizeof err);
  if (!p->d) die("sprung data", err);
  char* xml = spr_mjcf_export(m, p->d, o, err, sizeof err);
  if (!xml) die("MJCF export", err);
  if (g_mjcf_dir && save_as) {
    char path[1024];
    snprintf(path, sizeof path, "%s/%s.%s", g_mjcf_dir, save_as, o && o->urdf ? "urdf" : "xml");
    FILE* f = fopen(path, "w");
    if (f) {
      fputs(xml, f);
      fclose(f);
    }
  }
  p->mm = spr_mjcf_load(xml, err, sizeof err);
  free(xml);
  if (!p->mm) die("MJCF load", err);
  spr_mjcf_apply_options(m, o, p->mm);
  p->md = mj_makeData(p->mm);
  p->d0 = spr_data_new(m, err, sizeof err);
  if (!p->d0) die("sprung data", err);
  if (spr_mjcf_map(m, p->mm, &p->map, err, sizeof err)) die("MJCF map", err);
  spr_mjcf_reset(m, p->d0, &p->map, p->mm, p->md);
}

static void pair_close(Pair* p) {
  spr_mjcf_map_free(&p->map);
  mj_deleteData(p->md);
  mj_deleteModel(p->mm);
  spr_data_free(p->d);
  spr_data_free(p->d0);
  spr_model_free(p->m);
  memset(p, 0, sizeof *p);
}

static void reset(Pair* p) {
  spr_data_reset(p->m, p->d);
  spr_mjcf_reset(p->m, p->d0, &p->map, p->mm, p->md);
}

// the public robots' section times CPU (the thread's), the others wall time
static int g_cpu_time = 0;
static double clock_now(void) { return g_cpu_time ? bench_cpu_now() : bench_now(); }

// seconds per step of n steps from the initial state
static double time_sprung(Pair* p, long n) {
  spr_data_reset(p->m, p->d);
  double t0 = clock_now();
  for (long k = 0; k < n; k++)
    if (spr_step(p->m, p->d) != SPR_OK) die("sprung step", p->d->error);
  return (clock_now() - t0) / (double)n;
}

static double time_mujoco(Pair* p, long n) {
  spr_mjcf_reset(p->m, p->d0, &p->map, p->mm, p->md);
  double t0 = clock_now();
  for (long k = 0; k < n; k++) mj_step(p->mm, p->md);
  return (clock_now() - t0) / (double)n;
}

typedef struct {
  double med, lo, hi;
} Stat;

typedef struct {
  Stat us_spr, us_mj, ratio; // ratio = MuJoCo's time per step / sprung's, rep by rep
} Timing;

static Stat stat_of(double* v, int n) {
  Stat s;
  bench_stats(v, n, &s.med, &s.lo, &s.hi);
  return s;
}

// interleaved repetitions after one warm-up run of each
static Timing time_pair(Pair* p, long n) {
  enum { MAXR = 64 };
  double a[MAXR], b[MAXR], r[MAXR];
  int reps = g_reps < MAXR ? g_reps : MAXR;
  time_sprung(p, n / 4 + 1);
  time_mujoco(p, n / 4 + 1);
  for (int k = 0; k < reps; k++) {
    if (k % 2 == 0) {
      a[k] = time_sprung(p, n);
      b[k] = time_mujoco(p, n);
    } else {
      b[k] = time_mujoco(p, n);
      a[k] = time_sprung(p, n);
    }
    r[k] = b[k] / a[k];
    a[k] *= 1e6;
    b[k] *= 1e6;
  }
  Timing t;
  t.us_spr = stat_of(a, reps);
  t.us_mj = stat_of(b, reps);
  t.ratio = stat_of(r, reps);
  reset(p);
  return t;
}

static void json_stat(const char* name, Stat s) {
  printf("\"%s\":{\"median\":%.6g,\"min\":%.6g,\"max\":%.6g}", name, s.med, s.lo, s.hi);
}

// ---------------------------------------------------------------- drop test

// the drop metrics of both engines from one rule (drop.h's): contact while the total vertical
// ground force exceeds 5 % of the weight; a flight shorter than 10 ms or lifting the lowest
// contact point less than 2 mm is chatter and joins the stance; a stance that never carries the
// weight is a tap and joins the flight; a bounce is a stance followed by a flight
enum { MAXC = 16 };

typedef struct {
  int n;
  double dt;
  double *t, *fz, *clear, *zcom;
  // horizontal travel of the contact points while they touch the ground (both samples below it)
  int nc;
  double px[MAXC], ph[MAXC], slip;
} Trace;

static void track_slip(Trace* tr, int c, double x, double h) {
  if (c >= MAXC) return;
  if (c >= tr->nc) tr->nc = c + 1;
  if (tr->n > 0 && h < 0 && tr->ph[c] < 0) tr->slip += fabs(x - tr->px[c]);
  tr->px[c] = x;
  tr->ph[c] = h;
}

typedef struct {
  int bounces;
  double peak_grf;    // N, all contacts
  double t_touchdown; // s, first
  double z_min;       // m, CoM minimum in the first stance
  double z_apex1;     // m, CoM apex of the first flight (NAN if none)
  double z_end;       // m, CoM at the end
  double flight1;     // s, first flight
  double slip;        // m, mean horizontal travel of a contact point while touching the ground
} DropMetrics;

static DropMetrics analyze(const Trace* tr, double weight) {
  DropMetrics r = {0, 0, NAN, INFINITY, NAN, NAN, NAN, tr->nc ? tr->slip / tr->nc : 0};
  const double f_on = 0.05 * weight, t_chat = 10e-3, h_clear = 2e-3;
  // raw phases
  int n = tr->n;
  int* c = malloc((size_t)n * sizeof(int));
  for (int i = 0; i < n; i++) {
    c[i] = tr->fz[i] > f_on;
    if (tr->fz[i] > r.peak_grf) r.peak_grf = tr->fz[i];
  }
  // merge chatter flights (between two stances) into the stance, then taps into the flight;
  // repeat until nothing changes
  for (int changed = 1; changed;) {
    changed = 0;
    for (int i = 0; i < n;) {
      int j = i;
      while (j < n && c[j] == c[i]) j++;
      double dur = tr->t[j - 1] - tr->t[i] + tr->dt;
      if (!c[i] && i > 0 && j < n) {
        double hmax = -INFINITY;
        for (int k = i; k < j; k++) hmax = fmax(hmax, tr->clear[k]);
        if (dur < t_chat || hmax < h_clear) {
          for (int k = i; k < j; k++) c[k] = 1;
          changed = 1;
        }
      } else if (c[i]) {
        double fmaxv = 0;
        for (int k = i; k < j; k++) fmaxv = fmax(fmaxv, tr->fz[k]);
        if (fmaxv < weight) {
          for (int k = i; k < j; k++) c[k] = 0;
          changed = 1;
        }
      }
      i = j;
    }
  }
  int stance = 0, first_flight = 1;
  for (int i = 0; i < n;) {
    int j = i;
    while (j < n && c[j] == c[i]) j++;
    if (c[i]) {
      if (isnan(r.t_touchdown)) {
        r.t_touchdown = tr->t[i];
        for (int k = i; k < j; k++) r.z_min = fmin(r.z_min, tr->zcom[k]);
      }
      stance = 1;
    } else if (stance) {
      double hmax = -INFINITY, dur = tr->t[j - 1] - tr->t[i] + tr->dt;
      for (int k = i; k < j; k++) hmax = fmax(hmax, tr->clear[k]);
      if (dur >= t_chat && hmax >= h_clear) {
        r.bounces++;
        if (first_flight) {
          double apex = -INFINITY;
          for (int k = i; k < j; k++) apex = fmax(apex, tr->zcom[k]);
          r.z_apex1 = apex;
          r.flight1 = j < n ? dur : NAN;
          first_flight = 0;
        }
      }
      stance = 0;
    }
    i = j;
  }
  r.z_end = tr->zcom[n - 1];
  free(c);
  return r;
}

static Trace trace_new(int n, double dt) {
  Trace t;
  memset(&t, 0, sizeof t);
  t.dt = dt;
  t.t = calloc((size_t)n, sizeof(double));
  t.fz = calloc((size_t)n, sizeof(double));
  t.clear = calloc((size_t)n, sizeof(double));
  t.zcom = calloc((size_t)n, sizeof(double));
  return t;
}

static void trace_free(Trace* t) {
  free(t->t);
  free(t->fz);
  free(t->clear);
  free(t->zcom);
}

static void sample_sprung(Pair* p, Trace* tr) {
  const sprModel* m = p->m;
  sprData* d = p->d;
  double F[3], c[3];
  spr_ground_reaction(m, d, SPR_NONE, F, NULL);
  spr_com(m, d, c, NULL);
  double h = INFINITY;
  for (int k = 0; k < m->ncontact; k++) {
    h = fmin(h, -d->con_depth[k]);
    track_slip(tr, k, d->con_point[3 * k], -d->con_depth[k]);
  }
  tr->t[tr->n] = d->time;
  tr->fz[tr->n] = F[2];
  tr->clear[tr->n] = h;
  tr->zcom[tr->n] = c[2];
  tr->n++;
}

// after mj_step1 (positions, contacts at time t) and mj_step2 (the forces at t)
static void sample_mujoco(Pair* p, Trace* tr) {
  const mjModel* mm = p->mm;
  const mjData* md = p->md;
  double fz = 0;
  for (int i = 0; i < md->ncon; i++) {
    mjtNum f[6];
    mj_contactForce(mm, md, i, f);
    const mjtNum* fr = md->contact[i].frame; // rows: normal, tangent 1, tangent 2
    fz += f[0] * fr[2] + f[1] * fr[5] + f[2] * fr[8];
  }
  double h = INFINITY;
  for (int g = 0, c = 0; g < mm->ngeom; g++)
    if (mm->geom_type[g] == mjGEOM_SPHERE) {
      double hg = md->geom_xpos[3 * g + 2] - mm->geom_size[3 * g];
      h = fmin(h, hg);
      track_slip(tr, c++, md->geom_xpos[3 * g], hg);
    }
  tr->t[tr->n] = md->time;
  tr->fz[tr->n] = fabs(fz);
  tr->clear[tr->n] = h;
  tr->zcom[tr->n] = md->subtree_com[2];
  tr->n++;
}

static void run_traces(Pair* p, double T, Trace* ts, Trace* tm) {
  int n = (int)llround(T / p->m->opt.timestep);
  *ts = trace_new(n + 1, p->m->opt.timestep);
  *tm = trace_new(n + 1, p->m->opt.timestep);
  reset(p);
  spr_forward(p->m, p->d);
  sample_sprung(p, ts);
  for (int k = 0; k < n; k++) {
    if (spr_step(p->m, p->d) != SPR_OK) die("sprung step", p->d->error);
    sample_sprung(p, ts);
  }
  int rk4 = p->mm->opt.integrator == mjINT_RK4;
  for (int k = 0; k <= n; k++) {
    if (rk4) {
      // mj_step1/2 integrate with Euler: sample before a full RK4 step instead
      mj_forward(p->mm, p->md);
      sample_mujoco(p, tm);
      if (k < n) mj_step(p->mm, p->md);
    } else {
      mj_step1(p->mm, p->md);
      mj_step2(p->mm, p->md);
      // step2 integrated; the contacts and forces sampled belong to the time before it
      sample_mujoco(p, tm);
      tm->t[tm->n - 1] = p->md->time - p->mm->opt.timestep;
    }
  }
  reset(p);
}

// the b-SEA robot as the drop study builds it (default parameters), at a step and integrator
static sprModel* bsea_robot(double height, double dt, sprIntegrator in) {
  char err[512];
  sprSpec* s = spr_spec_new();
  sprBioBipedParams bp = spr_biobiped_default(SPR_BIOBIPED_BSEA);
  bp.height = height;
  if (spr_biobiped_build(s, &bp, NULL, err, sizeof err) != SPR_OK) die("BioBiped build", err);
  sprOptions o = spr_spec_options(s);
  if (dt > 0) o.timestep = dt;
  o.integrator = in;
  spr_spec_set_options(s, &o);
  sprModel* m = spr_compile(s, err, sizeof err);
  spr_spec_free(s);
  if (!m) die("compile", err);
  return m;
}

// mean penetration of the contacts in contact while standing, over the last 0.5 s of T seconds
static double sinkage_sprung(double T) {
  char err[512];
  sprModel* m = bsea_robot(0.0, 0, SPR_INTEGRATOR_EULER);
  sprData* d = spr_data_new(m, err, sizeof err);
  double s = 0;
  long n = 0;
  while (d->time < T) {
    if (spr_step(m, d) != SPR_OK) die("sprung step", d->error);
    if (d->time > T - 0.5)
      for (int c = 0; c < m->ncontact; c++)
        if (d->con_depth[c] > 0) {
          s += d->con_depth[c];
          n++;
        }
  }
  spr_data_free(d);
  spr_model_free(m);
  return n ? s / (double)n : 0;
}

// mean penetration of the contacts in contact while standing, over the last 0.5 s of T seconds
static double sinkage_mujoco(double k, double c, double T, int* ncon) {
  sprMjcfOptions o = spr_mjcf_options_default();
  o.contact_k = k;
  o.contact_c = c;
  o.contact_d = g_contact_d;
  Pair p;
  pair_open(&p, bsea_robot(0.0, 0, SPR_INTEGRATOR_EULER), &o, NULL);
  // the mean penetration over the last 0.5 s (the contacts mj_step found at each step's start)
  double s = 0;
  long n = 0;
  *ncon = 0;
  while (p.md->time < T) {
    mj_step(p.mm, p.md);
    if (p.md->time > T - 0.5) {
      for (int i = 0; i < p.md->ncon; i++) s += -p.md->contact[i].dist;
      n += p.md->ncon;
      if (p.md->ncon > *ncon) *ncon = p.md->ncon;
    }
  }
  pair_close(&p);
  return n ? s / (double)n : 0;
}

typedef struct {
  double sink_spr, sink_mj, k, c, ratio_c, dbar;
  int ncon, iterations;
} ContactTune;

// the dissipation-weighted penetration of sprung's contacts in the 15 cm drop,
// sum(d dd^2) / sum(dd^2): a constant damper c = lambda dbar dissipates what Hunt-Crossley's
// lambda d dd does along the same path
static double dissipation_depth(double height, double T) {
  char err[512];
  sprModel* m = bsea_robot(height, 0, SPR_INTEGRATOR_EULER);
  sprData* d = spr_data_new(m, err, sizeof err);
  double num = 0, den = 0;
  while (d->time < T) {
    if (spr_step(m, d) != SPR_OK) die("sprung step", d->error);
    for (int c = 0; c < m->ncontact; c++) {
      if (!(d->con_depth[c] > 0)) continue;
      double v[3];
      spr_point_state(m, d, m->con_body[c], m->con_pos + 3 * c, NULL, v);
      double dd = -(v[0] * m->ground.normal[0] + v[1] * m->ground.normal[1] + v[2] * m->ground.normal[2]);
      num += d->con_depth[c] * dd * dd;
      den += dd * dd;
    }
  }
  spr_data_free(d);
  spr_model_free(m);
  return den > 0 ? num / den : 0;
}

// MuJoCo's contact as a spring-damper: a constant impedance d = 0.01 (solimp dmin = dmax), under
// which a soft contact obeys r'' = -k r - c r' + (1 - d) a0 per unit effective mass (k, c: the
// direct solref (-k, -c)). k is rescaled by the sinkage ratio until the standing robot sinks as
// deep as in sprung (to 0.5 %); c/k is sprung's Hunt-Crossley lambda dbar / k, dbar the
// dissipation-weighted penetration of sprung's 15 cm drop. With MuJoCo's default impedance
// (0.9-0.95) the same sinkage needs a contact about 4.5 times slower than sprung's ground, and
// the sinkage is no longer proportional to 1/k (--mj-impedance 0 shows both: the tuning does not
// converge and the peak GRF drops by a third).
static ContactTune tune_contact(double height) {
  ContactTune t;
  memset(&t, 0, sizeof t);
  const double T = 2.5;
  t.sink_spr = sinkage_sprung(T);
  t.dbar = dissipation_depth(height, 1.5);
  sprContactParams hc = spr_biobiped_contact();
  t.ratio_c = hc.c * t.dbar / hc.k;
  t.k = 1e4;
  for (t.iterations = 1; t.iterations <= 12; t.iterations++) {
    t.c = t.k * t.ratio_c;
    t.sink_mj = sinkage_mujoco(t.k, t.c, T, &t.ncon);
    if (!(t.sink_mj > 0)) die("contact tuning", "the MuJoCo robot does not touch the ground");
    double r = t.sink_mj / t.sink_spr;
    if (fabs(r - 1) < 5e-3) break;
    t.k *= r;
  }
  return t;
}

typedef struct {
  const char* integrator;
  double dt;
  long steps;
  Timing tm;
  DropMetrics ms, mm;
  sprDropResult official; // sprung's own analyzer on the same run
  double rms_dz, max_dz;  // CoM height, sprung - MuJoCo over the run
} DropRow;

static void drop_bench(void) {
  const double T = 1.5, H = 0.15;
  ContactTune ct = tune_contact(H);
  struct {
    sprIntegrator in;
    double dt;
  } cfg[] = {{SPR_INTEGRATOR_EULER, 5e-5},
             {SPR_INTEGRATOR_EULER, 1e-4},
             {SPR_INTEGRATOR_EULER, 2e-4},
             {SPR_INTEGRATOR_RK4, 1e-4}};
  enum { NCFG = sizeof cfg / sizeof cfg[0] };
  DropRow rows[NCFG];
  double default_dt = 0;
  {
    sprModel* m = bsea_robot(H, 0, SPR_INTEGRATOR_EULER);
    default_dt = m->opt.timestep;
    spr_model_free(m);
  }
  double weight = 0;
  for (int i = 0; i < NCFG; i++) {
    DropRow* r = &rows[i];
    memset(r, 0, sizeof *r);
    r->integrator = cfg[i].in == SPR_INTEGRATOR_RK4 ? "rk4" : "euler";
    r->dt = cfg[i].dt;
    sprMjcfOptions o = spr_mjcf_options_default();
    o.contact_k = ct.k;
    o.contact_c = ct.c;
    o.contact_d = g_contact_d;
    Pair p;
    char name[64];
    snprintf(name, sizeof name, "biobiped_bsea_%s_%g", r->integrator, r->dt);
    pair_open(&p, bsea_robot(H, cfg[i].dt, cfg[i].in), &o, name);
    weight = p.m->total_mass * fabs(p.m->opt.gravity[2]);
    r->steps = (long)llround(T / cfg[i].dt);
    if (g_quick) r->steps /= 5;
    // validation: both runs sampled every step, one rule for the metrics
    Trace ts, tmj;
    run_traces(&p, T, &ts, &tmj);
    r->ms = analyze(&ts, weight);
    r->mm = analyze(&tmj, weight);
    double s2 = 0, mx = 0;
    int n = ts.n < tmj.n ? ts.n : tmj.n;
    for (int k = 0; k < n; k++) {
      double dz = ts.zcom[k] - tmj.zcom[k];
      s2 += dz * dz;
      mx = fmax(mx, fabs(dz));
    }
    r->rms_dz = sqrt(s2 / n);
    r->max_dz = mx;
    if (r->dt == default_dt && cfg[i].in == SPR_INTEGRATOR_EULER) {
      // the reference trace: CoM height every 50 ms in both engines (JSON only)
      if (g_json) {
        printf("{\"section\":\"drop_trace\",\"dt\":%g,\"t\":[", r->dt);
        for (int k = 0; k < n; k += (int)llround(0.05 / r->dt)) printf("%s%.4f", k ? "," : "", ts.t[k]);
        printf("],\"zcom_sprung\":[");
        for (int k = 0; k < n; k += (int)llround(0.05 / r->dt)) printf("%s%.6f", k ? "," : "", ts.zcom[k]);
        printf("],\"zcom_mujoco\":[");
        for (int k = 0; k < n; k += (int)llround(0.05 / r->dt)) printf("%s%.6f", k ? "," : "", tmj.zcom[k]);
        printf("]}\n");
      }
    }
    trace_free(&ts);
    trace_free(&tmj);
    // sprung's own drop analyzer on the same run
    {
      sprDropAnalyzer* an = NULL;
      char err[256];
      static const sprJointGroup groups[3] = {
          {"hip", {"hip_l", "hip_r"}}, {"knee", {"knee_l", "knee_r"}}, {"ankle", {"ankle_l", "ankle_r"}}};
      an = spr_drop_analyzer_new(p.m, groups, 3, err, sizeof err);
      if (!an) die("analyzer", err);
      spr_data_reset(p.m, p.d);
      spr_drop_analyzer_step(an, p.m, p.d);
      while (p.d->time < T - 0.5 * r->dt) {
        if (spr_step(p.m, p.d) != SPR_OK) die("sprung step", p.d->error);
        spr_drop_analyzer_step(an, p.m, p.d);
      }
      spr_drop_analyzer_finish(an, p.m, p.d, &r->official);
      spr_drop_analyzer_free(an);
    }
    r->tm = time_pair(&p, r->steps);
    pair_close(&p);
  }

  if (g_json) {
    printf(
        "{\"section\":\"drop\",\"robot\":\"BioBiped b-SEA (default parameters)\",\"height_m\":%g,\"duration_s\":%g,"
        "\"default_dt\":%g,\"weight_N\":%.4f,\"contact\":{\"sinkage_sprung_m\":%.6g,\"sinkage_mujoco_m\":%.6g,"
        "\"solref\":[%.6g,%.6g],\"contacts_standing\":%d,\"iterations\":%d},\"rows\":[",
        H, T, default_dt, weight, ct.sink_spr, ct.sink_mj, -ct.k, -ct.c, ct.ncon, ct.iterations);
    for (int i = 0; i < NCFG; i++) {
      DropRow* r = &rows[i];
      printf("%s{\"integrator\":\"%s\",\"dt\":%g,\"steps\":%ld,", i ? "," : "", r->integrator, r->dt, r->steps);
      json_stat("us_per_step_sprung", r->tm.us_spr);
      putchar(',');
      json_stat("us_per_step_mujoco", r->tm.us_mj);
      putchar(',');
      json_stat("speedup_sprung_over_mujoco", r->tm.ratio);
      printf(",\"simsec_per_wallsec_sprung\":%.2f,\"simsec_per_wallsec_mujoco\":%.2f,",
             r->dt / (1e-6 * r->tm.us_spr.med), r->dt / (1e-6 * r->tm.us_mj.med));
      printf(
          "\"sprung\":{\"peak_grf_N\":%.2f,\"bounces\":%d,\"t_touchdown_s\":%.4f,\"zcom_min_m\":%.4f,"
          "\"zcom_apex1_m\":%.4f,\"zcom_end_m\":%.4f,\"flight1_s\":%.4f,\"slip_m\":%.5f,\"analyzer_bounces\":%d},",
          r->ms.peak_grf, r->ms.bounces, r->ms.t_touchdown, r->ms.z_min, r->ms.z_apex1, r->ms.z_end, r->ms.flight1,
          r->ms.slip, r->official.nbounce);
      printf(
          "\"mujoco\":{\"peak_grf_N\":%.2f,\"bounces\":%d,\"t_touchdown_s\":%.4f,\"zcom_min_m\":%.4f,"
          "\"zcom_apex1_m\":%.4f,\"zcom_end_m\":%.4f,\"flight1_s\":%.4f,\"slip_m\":%.5f},",
          r->mm.peak_grf, r->mm.bounces, r->mm.t_touchdown, r->mm.z_min, r->mm.z_apex1, r->mm.z_end, r->mm.flight1,
          r->mm.slip);
      printf("\"zcom_rms_diff_m\":%.5f,\"zcom_max_diff_m\":%.5f}", r->rms_dz, r->max_dz);
    }
    printf("]}\n");
    return;
  }
  if (g_quick)
    printf(
        "\n   --quick: the drop timings cover the first 0.3 s only (mostly the free fall, no contact):\n"
        "   not the 1.5 s drop's figures.");
  if (fabs(ct.sink_mj / ct.sink_spr - 1) >= 5e-3)
    printf("\n   note: the contact tuning did not converge in %d iterations (MuJoCo sinks %.3f mm)", ct.iterations - 1,
           1e3 * ct.sink_mj);
  printf(
      "\n1. Drop test: BioBiped b-SEA robot (default parameters), %.0f cm, %.1f s simulated; the model's\n"
      "   default step is %g s. MuJoCo contact: solref = (%.4g, %.4g) (direct form), tuned so the\n"
      "   standing robot sinks %.3f mm as in sprung (MuJoCo %.3f mm, %d contacts); %d reps interleaved.\n",
      100 * H, T, default_dt, -ct.k, -ct.c, 1e3 * ct.sink_spr, 1e3 * ct.sink_mj, ct.ncon, g_reps);
  printf("   %-6s %-8s %-24s %-24s %-10s %-22s\n", "integ.", "dt [s]", "sprung us/step", "MuJoCo us/step",
         "sim-s/wall-s", "MuJoCo/sprung time");
  printf("   %-6s %-8s %-24s %-24s %-10s %-22s\n", "", "", "median (min-max)", "median (min-max)", "spr / MJ",
         "median (min-max)");
  for (int i = 0; i < NCFG; i++) {
    DropRow* r = &rows[i];
    char a[64], b[64], c[64], e[64];
    snprintf(a, sizeof a, "%.3f (%.3f-%.3f)", r->tm.us_spr.med, r->tm.us_spr.lo, r->tm.us_spr.hi);
    snprintf(b, sizeof b, "%.3f (%.3f-%.3f)", r->tm.us_mj.med, r->tm.us_mj.lo, r->tm.us_mj.hi);
    snprintf(c, sizeof c, "%.0f / %.0f", r->dt / (1e-6 * r->tm.us_spr.med), r->dt / (1e-6 * r->tm.us_mj.med));
    snprintf(e, sizeof e, "%.2f x (%.2f-%.2f)", r->tm.ratio.med, r->tm.ratio.lo, r->tm.ratio.hi);
    printf("   %-6s %-8g %-24s %-24s %-10s %-22s\n", r->integrator, r->dt, a, b, c, e);
  }
  printf("   port check (same rule for both; sprung's own analyzer's bounce count in brackets):\n");
  printf("   %-6s %-8s %-17s %-11s %-15s %-15s %-15s %-15s %-12s %-10s\n", "integ.", "dt [s]", "peak GRF [N]",
         "bounces", "touchdown [s]", "CoM min [m]", "1st apex [m]", "CoM end [m]", "slip [mm]", "CoM RMS diff");
  for (int i = 0; i < NCFG; i++) {
    DropRow* r = &rows[i];
    char a[64], b[64], c[64], e[64], f[64], g[64], sl[64];
    snprintf(a, sizeof a, "%.1f / %.1f", r->ms.peak_grf, r->mm.peak_grf);
    snprintf(b, sizeof b, "%d [%d] / %d", r->ms.bounces, r->official.nbounce, r->mm.bounces);
    snprintf(c, sizeof c, "%.4f / %.4f", r->ms.t_touchdown, r->mm.t_touchdown);
    snprintf(e, sizeof e, "%.4f / %.4f", r->ms.z_min, r->mm.z_min);
    snprintf(f, sizeof f, "%.4f / %.4f", r->ms.z_apex1, r->mm.z_apex1);
    snprintf(g, sizeof g, "%.4f / %.4f", r->ms.z_end, r->mm.z_end);
    snprintf(sl, sizeof sl, "%.2f / %.2f", 1e3 * r->ms.slip, 1e3 * r->mm.slip);
    printf("   %-6s %-8g %-17s %-11s %-15s %-15s %-15s %-15s %-12s %.1f mm\n", r->integrator, r->dt, a, b, c, e, f, g,
           sl, 1e3 * r->rms_dz);
  }
  printf("   (each cell: sprung / MuJoCo)\n");
}

// ---------------------------------------------------------------- scaling

// a serial chain (each body on the last) or a binary tree (body i on (i-1)/2) of n revolute
// joints on a fixed base; links 5 cm, 0.2 kg, axes alternating y and x, released from 0.2 rad
static sprModel* chain_model(int n, int tree) {
  char err[512];
  sprSpec* s = spr_spec_new();
  sprBodyDef base = spr_body_def_default();
  base.name = "base";
  base.mass = 1;
  base.inertia[0] = base.inertia[1] = base.inertia[2] = 1e-3;
  spr_spec_add_body(s, &base);
  char name[32];
  for (int i = 1; i <= n; i++) {
    sprBodyDef b = spr_body_def_default();
    snprintf(name, sizeof name, "l%d", i);
    b.name = name;
    b.mass = 0.2;
    b.com[2] = -0.025;
    b.inertia[0] = b.inertia[1] = 0.2 * (0.01 * 0.01 + 0.05 * 0.05) / 12;
    b.inertia[2] = 0.2 * 2 * 0.01 * 0.01 / 12;
    int bi = spr_spec_add_body(s, &b);
    sprJointDef j = spr_joint_def_default();
    snprintf(name, sizeof name, "j%d", i);
    j.name = name;
    j.type = SPR_JOINT_REVOLUTE;
    j.parent = tree ? (i - 1) / 2 : i - 1;
    j.child = bi;
    int depth = 0;
    for (int k = i; k > 0; k = tree ? (k - 1) / 2 : k - 1) depth++;
    j.pos[1] = tree && i > 0 ? (i % 2 ? 0.02 : -0.02) : 0;
    j.pos[2] = j.parent == 0 ? 0 : -0.05;
    j.axis[0] = depth % 2 ? 0 : 1;
    j.axis[1] = depth % 2 ? 1 : 0;
    j.axis[2] = 0;
    j.q0 = i % 3 == 0 ? -0.2 : 0.2;
    spr_spec_add_joint(s, &j);
  }
  sprOptions o = spr_spec_options(s);
  o.timestep = 1e-4;
  o.integrator = SPR_INTEGRATOR_EULER;
  spr_spec_set_options(s, &o);
  sprModel* m = spr_compile(s, err, sizeof err);
  spr_spec_free(s);
  if (!m) die("chain", err);
  return m;
}

static void scaling_bench(void) {
  static const int sizes[5] = {7, 15, 31, 63, 127};
  Timing t[2][5];
  for (int tree = 0; tree < 2; tree++)
    for (int i = 0; i < 5; i++) {
      Pair p;
      char name[64];
      snprintf(name, sizeof name, "%s_%d", tree ? "tree" : "chain", sizes[i]);
      // URDF through MuJoCo's URDF import: its XML parser refuses MJCF bodies nested ~100 deep
      sprMjcfOptions o = spr_mjcf_options_default();
      o.urdf = 1;
      pair_open(&p, chain_model(sizes[i], tree), &o, name);
      long n = 300000 / sizes[i];
      if (n < 1500) n = 1500;
      if (n > 30000) n = 30000;
      if (g_quick) n /= 5;
      t[tree][i] = time_pair(&p, n);
      pair_close(&p);
    }
  if (g_json) {
    printf("{\"section\":\"scaling\",\"integrator\":\"euler\",\"dt\":1e-4,\"rows\":[");
    for (int tree = 0; tree < 2; tree++)
      for (int i = 0; i < 5; i++) {
        printf("%s{\"model\":\"%s\",\"dof\":%d,", tree || i ? "," : "", tree ? "tree" : "chain", sizes[i]);
        json_stat("us_per_step_sprung", t[tree][i].us_spr);
        putchar(',');
        json_stat("us_per_step_mujoco", t[tree][i].us_mj);
        putchar(',');
        json_stat("speedup_sprung_over_mujoco", t[tree][i].ratio);
        printf(",\"us_per_dof_sprung\":%.4f,\"us_per_dof_mujoco\":%.4f}", t[tree][i].us_spr.med / sizes[i],
               t[tree][i].us_mj.med / sizes[i]);
      }
    printf("],\"linearity\":{");
    for (int tree = 0; tree < 2; tree++)
      printf("%s\"%s\":{\"sprung\":%.3f,\"mujoco\":%.3f}", tree ? "," : "", tree ? "tree" : "chain",
             (t[tree][4].us_spr.med / 127) / (t[tree][0].us_spr.med / 7),
             (t[tree][4].us_mj.med / 127) / (t[tree][0].us_mj.med / 7));
    printf("}}\n");
    return;
  }
  printf("\n3. Scaling: fixed base, n revolute joints, no contact, semi-implicit Euler / Euler, dt = 1e-4 s\n");
  printf("   %-6s %4s %-24s %-24s %-12s %-12s %-20s\n", "model", "DOF", "sprung us/step", "MuJoCo us/step",
         "sprung us/DOF", "MuJoCo us/DOF", "MuJoCo/sprung time");
  for (int tree = 0; tree < 2; tree++)
    for (int i = 0; i < 5; i++) {
      Timing* x = &t[tree][i];
      char a[64], b[64], e[64];
      snprintf(a, sizeof a, "%.3f (%.3f-%.3f)", x->us_spr.med, x->us_spr.lo, x->us_spr.hi);
      snprintf(b, sizeof b, "%.3f (%.3f-%.3f)", x->us_mj.med, x->us_mj.lo, x->us_mj.hi);
      snprintf(e, sizeof e, "%.2f x (%.2f-%.2f)", x->ratio.med, x->ratio.lo, x->ratio.hi);
      printf("   %-6s %4d %-24s %-24s %-12.4f %-12.4f %-20s\n", tree ? "tree" : "chain", sizes[i], a, b,
             x->us_spr.med / sizes[i], x->us_mj.med / sizes[i], e);
    }
  for (int tree = 0; tree < 2; tree++)
    printf("   %s: per-DOF cost at 127 over per-DOF cost at 7 (1 = linear): sprung %.2f, MuJoCo %.2f\n",
           tree ? "tree " : "chain", (t[tree][4].us_spr.med / 127) / (t[tree][0].us_spr.med / 7),
           (t[tree][4].us_mj.med / 127) / (t[tree][0].us_mj.med / 7));
}

// ---------------------------------------------------------------- accuracy

typedef struct {
  const char* integrator;
  double dt;
  double drift_spr, end_spr, drift_mj, end_mj; // max |E - E0| and E(T) - E0, J
  Timing tm;
} AccRow;

static double mj_energy_now(Pair* p) {
  mj_forward(p->mm, p->md);
  mj_energyPos(p->mm, p->md);
  mj_energyVel(p->mm, p->md);
  return p->md->energy[0] + p->md->energy[1];
}

static void accuracy_bench(void) {
  const double T = 10.0;
  // the same step for both integrators, and semi-implicit Euler at a quarter of RK4's step (the
  // same number of evaluations, so about the same cost)
  struct {
    sprIntegrator in;
    double dt;
  } cfg[] = {{SPR_INTEGRATOR_RK4, 1e-3}, {SPR_INTEGRATOR_EULER, 1e-3}, {SPR_INTEGRATOR_EULER, 2.5e-4},
             {SPR_INTEGRATOR_RK4, 1e-4}, {SPR_INTEGRATOR_EULER, 1e-4}, {SPR_INTEGRATOR_EULER, 2.5e-5}};
  enum { NCFG = sizeof cfg / sizeof cfg[0] };
  AccRow rows[NCFG];
  char path[1024], err[512];
  snprintf(path, sizeof path, "%s/examples/urdf/double_pendulum.urdf", g_src);
  for (int i = 0; i < NCFG; i++) {
    AccRow* r = &rows[i];
    r->integrator = cfg[i].in == SPR_INTEGRATOR_RK4 ? "rk4" : "euler";
    r->dt = cfg[i].dt;
    sprSpec* s = spr_urdf_load(path, err, sizeof err);
    if (!s) die("URDF", err);
    sprOptions o = spr_spec_options(s);
    o.timestep = cfg[i].dt;
    o.integrator = cfg[i].in;
    spr_spec_set_options(s, &o);
    sprModel* m = spr_compile(s, err, sizeof err);
    spr_spec_free(s);
    if (!m) die("compile", err);
    Pair p;
    char name[64];
    snprintf(name, sizeof name, "double_pendulum_%s_%g", r->integrator, r->dt);
    pair_open(&p, m, NULL, name);
    long n = (long)llround(T / r->dt);
    p.mm->opt.enableflags |= mjENBL_ENERGY; // for the drift run only, not for the timing
    sprEnergy e;
    spr_energy(p.m, p.d, &e);
    double E0 = e.total, E0m = mj_energy_now(&p);
    r->drift_spr = r->drift_mj = 0;
    for (long k = 0; k < n; k++) {
      if (spr_step(p.m, p.d) != SPR_OK) die("sprung step", p.d->error);
      spr_energy(p.m, p.d, &e);
      r->drift_spr = fmax(r->drift_spr, fabs(e.total - E0));
      mj_step(p.mm, p.md);
      double Em = mj_energy_now(&p);
      r->drift_mj = fmax(r->drift_mj, fabs(Em - E0m));
      if (k == n - 1) {
        r->end_spr = e.total - E0;
        r->end_mj = Em - E0m;
      }
    }
    p.mm->opt.enableflags &= ~mjENBL_ENERGY;
    r->tm = time_pair(&p, (g_quick ? 2000 : 20000) * (r->dt < 1e-4 ? 4 : 1));
    pair_close(&p);
  }
  if (g_json) {
    printf("{\"section\":\"accuracy\",\"model\":\"examples/urdf/double_pendulum.urdf\",\"duration_s\":%g,\"rows\":[",
           T);
    for (int i = 0; i < NCFG; i++) {
      AccRow* r = &rows[i];
      printf(
          "%s{\"integrator\":\"%s\",\"dt\":%g,\"max_drift_sprung_J\":%.4g,\"end_drift_sprung_J\":%.4g,"
          "\"max_drift_mujoco_J\":%.4g,\"end_drift_mujoco_J\":%.4g,",
          i ? "," : "", r->integrator, r->dt, r->drift_spr, r->end_spr, r->drift_mj, r->end_mj);
      json_stat("us_per_step_sprung", r->tm.us_spr);
      putchar(',');
      json_stat("us_per_step_mujoco", r->tm.us_mj);
      printf("}");
    }
    printf("]}\n");
    return;
  }
  printf("\n4. Accuracy: double pendulum (examples/urdf/double_pendulum.urdf, released horizontal, E0 = 0 J), 10 s\n");
  printf("   %-6s %-7s %-24s %-24s %-20s %-16s\n", "integ.", "dt [s]", "sprung max|dE| (end) J",
         "MuJoCo max|dE| (end) J", "us/step spr / MJ", "us per sim-ms spr / MJ");
  for (int i = 0; i < NCFG; i++) {
    AccRow* r = &rows[i];
    char a[64], b[64], c[64];
    snprintf(a, sizeof a, "%.3g (%+.3g)", r->drift_spr, r->end_spr);
    snprintf(b, sizeof b, "%.3g (%+.3g)", r->drift_mj, r->end_mj);
    char e[64];
    snprintf(c, sizeof c, "%.3f / %.3f", r->tm.us_spr.med, r->tm.us_mj.med);
    snprintf(e, sizeof e, "%.1f / %.1f", 1e-3 / r->dt * r->tm.us_spr.med, 1e-3 / r->dt * r->tm.us_mj.med);
    printf("   %-6s %-7g %-24s %-24s %-20s %-16s\n", r->integrator, r->dt, a, b, c, e);
  }
}

// ---------------------------------------------------------------- main

// ---------------------------------------------------------------- public robots, both backends

// the URDF text without its <mimic .../> elements
static char* strip_mimic(const char* xml) {
  char* out = malloc(strlen(xml) + 1);
  const char* p = xml;
  char* o = out;
  for (const char* q; (q = strstr(p, "<mimic"));) {
    memcpy(o, p, (size_t)(q - p));
    o += q - p;
    const char* e = strstr(q, "/>");
    p = e ? e + 2 : q + 6;
  }
  strcpy(o, p);
  return out;
}

// the robot for timing: no ground, no limits, no damping or springs (MuJoCo's import keeps the
// rest); NULL if sprung refuses the file
static sprModel* robot_model(const char* xml, const char* path, sprBackendType be, sprIntegrator in) {
  char err[1024];
  sprUrdfOptions uo = spr_urdf_options_default();
  sprSpec* s = spr_urdf_parse_opt(xml, strlen(xml), path, &uo, err, sizeof err);
  if (!s) {
    uo.fix_inertia = 1;
    s = spr_urdf_parse_opt(xml, strlen(xml), path, &uo, err, sizeof err);
  }
  if (!s) return NULL;
  spr_spec_set_ground_plane(s, 0);
  for (int j = 0; j < spr_spec_joint_count(s); j++) {
    sprJointDef* jd = spr_spec_joint(s, j);
    jd->limited = 0;
    jd->damping = jd->stiffness = 0;
  }
  sprOptions o = spr_spec_options(s);
  o.timestep = 1e-4;
  o.integrator = in;
  o.backend = be;
  spr_spec_set_options(s, &o);
  sprModel* m = spr_compile(s, err, sizeof err);
  spr_spec_free(s);
  return m;
}

static double time_steps_of(const sprModel* m, sprData* d, long n) {
  spr_data_reset(m, d);
  double t0 = clock_now();
  for (long k = 0; k < n; k++)
    if (spr_step(m, d) != SPR_OK) die("sprung step", d->error);
  return (clock_now() - t0) / (double)n;
}

typedef struct {
  char name[96];
  int in, nv, nbody;
  Stat us_b, us_n, us_mj, r_b, r_n; // r = sprung time / MuJoCo time, rep by rep
} RobotRow;

static int robot_bench_one(const char* path, const char* name, const char* xml, sprIntegrator in, RobotRow* row) {
  sprModel* mb = robot_model(xml, path, SPR_BACKEND_BULLET, in);
  sprModel* mn = robot_model(xml, path, SPR_BACKEND_NATIVE, in);
  if (!mb || !mn) {
    spr_model_free(mb);
    spr_model_free(mn);
    return 0;
  }
  Pair p;
  pair_open(&p, mb, NULL, NULL);
  char err[512];
  sprData* dn = spr_data_new(mn, err, sizeof err);
  if (!dn) die("sprung data", err);
  enum { MAXR = 64 };
  double a[MAXR], b[MAXR], c[MAXR], ra[MAXR], rb[MAXR];
  const int reps = g_reps < MAXR ? g_reps : MAXR;
  long n = (long)(3e5 / (mb->nbody + 10) / (in == SPR_INTEGRATOR_RK4 ? 4 : 1));
  if (g_quick) n /= 5;
  if (n < 200) n = 200;
  time_sprung(&p, n / 4 + 1);
  time_steps_of(mn, dn, n / 4 + 1);
  time_mujoco(&p, n / 4 + 1);
  for (int k = 0; k < reps; k++) {
    switch (k % 3) { // rotate the order
      case 0:
        a[k] = time_sprung(&p, n);
        b[k] = time_steps_of(mn, dn, n);
        c[k] = time_mujoco(&p, n);
        break;
      case 1:
        b[k] = time_steps_of(mn, dn, n);
        c[k] = time_mujoco(&p, n);
        a[k] = time_sprung(&p, n);
        break;
      default:
        c[k] = time_mujoco(&p, n);
        a[k] = time_sprung(&p, n);
        b[k] = time_steps_of(mn, dn, n);
        break;
    }
    ra[k] = a[k] / c[k];
    rb[k] = b[k] / c[k];
    a[k] *= 1e6;
    b[k] *= 1e6;
    c[k] *= 1e6;
  }
  snprintf(row->name, sizeof row->name, "%s", name);
  row->in = in;
  row->nv = mb->nv;
  row->nbody = mb->nbody;
  row->us_b = stat_of(a, reps);
  row->us_n = stat_of(b, reps);
  row->us_mj = stat_of(c, reps);
  row->r_b = stat_of(ra, reps);
  row->r_n = stat_of(rb, reps);
  spr_data_free(dn);
  spr_model_free(mn);
  pair_close(&p);
  return 1;
}

static int urdf_entry(const struct dirent* e) {
  size_t n = strlen(e->d_name);
  return n > 5 && strcmp(e->d_name + n - 5, ".urdf") == 0;
}

static void quiet_log(sprLogLevel level, const char* msg, void* user) { (void)level, (void)msg, (void)user; }

static void robots_bench(void) {
  spr_set_log(quiet_log, NULL); // the corpus' missing meshes and assumptions, once per load
  // twelve robots of the repository: quadrupeds, arms, humanoids, a hand, mimic couplings
  // (panda, baxter, romeo); relative to tests/data/urdf-public
  static const char* const kDefault[] = {"anymal_b_simple__anymal.urdf",
                                         "anymal_c_simple__anymal.urdf",
                                         "solo__solo12.urdf",
                                         "hyq__hyq_no_sensors.urdf",
                                         "../robots/example-robot-data/robots/go2_description/urdf/go2.urdf",
                                         "bolt__bolt.urdf",
                                         "panda__panda.urdf",
                                         "ur__ur5_robot.urdf",
                                         "kinova__kinova.urdf",
                                         "baxter__baxter.urdf",
                                         "romeo__romeo.urdf",
                                         "allegro_hand__allegro_left_hand.urdf"};
  g_cpu_time = 1;
  char dir[1024];
  char* names[256];
  int nn = 0;
  if (g_robots) {
    snprintf(dir, sizeof dir, "%s", g_robots);
    struct dirent** list;
    int k = scandir(dir, &list, urdf_entry, alphasort);
    for (int i = 0; i < k; i++) {
      if (nn < 256) names[nn++] = strdup(list[i]->d_name);
      free(list[i]);
    }
    if (k > 0) free(list);
  } else {
    snprintf(dir, sizeof dir, "%s/tests/data/urdf-public", g_src);
    for (int i = 0; i < (int)(sizeof kDefault / sizeof kDefault[0]); i++) names[nn++] = strdup(kDefault[i]);
  }
  RobotRow* rows = calloc((size_t)nn * 4 + 1, sizeof *rows);
  int nr = 0;
  for (int i = 0; i < nn; i++) {
    char path[2048];
    snprintf(path, sizeof path, "%s/%s", dir, names[i]);
    char* xml = bench_read_file(path);
    if (!xml) continue;
    char base[64];
    const char* slash = strrchr(names[i], '/');
    const char* nm0 = slash ? slash + 1 : names[i];
    snprintf(base, sizeof base, "%.*s", (int)(strlen(nm0) - 5 < 50 ? strlen(nm0) - 5 : 50), nm0);
    const int mimic = strstr(xml, "<mimic") != NULL;
    for (int variant = 0; variant <= mimic; variant++) {
      char* text = variant ? strip_mimic(xml) : xml;
      char nm[96];
      snprintf(nm, sizeof nm, "%s%s", base, !mimic ? "" : variant ? " (no mimic)" : " (mimic)");
      for (int in = 1; in >= 0; in--) // RK4, then Euler
        if (robot_bench_one(path, nm, text, in ? SPR_INTEGRATOR_RK4 : SPR_INTEGRATOR_EULER, &rows[nr])) nr++;
      if (variant) free(text);
    }
    free(xml);
    free(names[i]);
  }
  if (g_json) {
    printf("{\"section\":\"robots\",\"dt\":1e-4,\"rows\":[");
    for (int i = 0; i < nr; i++) {
      RobotRow* r = &rows[i];
      printf("%s{\"model\":\"%s\",\"integrator\":\"%s\",\"dof\":%d,\"bodies\":%d,", i ? "," : "", r->name,
             r->in == SPR_INTEGRATOR_RK4 ? "rk4" : "euler", r->nv, r->nbody);
      json_stat("us_per_step_bullet", r->us_b);
      putchar(',');
      json_stat("us_per_step_native", r->us_n);
      putchar(',');
      json_stat("us_per_step_mujoco", r->us_mj);
      putchar(',');
      json_stat("bullet_over_mujoco_time", r->r_b);
      putchar(',');
      json_stat("native_over_mujoco_time", r->r_n);
      putchar('}');
    }
    printf("]}\n");
  } else {
    printf(
        "\n5. Public robots, no contact (fixed base, limits and damping off), dt = 1e-4 s: CPU us/step median (min),\n"
        "   and sprung's time over MuJoCo's, rep by rep (median (min)); < 1 = faster than MuJoCo\n");
    printf("   %-36s %-5s %4s %4s  %-17s %-17s %-17s %-15s %-15s\n", "robot", "integ", "DOF", "body", "sprung-bullet",
           "sprung-native", "MuJoCo", "bullet/MuJoCo", "native/MuJoCo");
    for (int i = 0; i < nr; i++) {
      RobotRow* r = &rows[i];
      char a[40], b[40], c[40], d[40], e[40];
      snprintf(a, sizeof a, "%.2f (%.2f)", r->us_b.med, r->us_b.lo);
      snprintf(b, sizeof b, "%.2f (%.2f)", r->us_n.med, r->us_n.lo);
      snprintf(c, sizeof c, "%.2f (%.2f)", r->us_mj.med, r->us_mj.lo);
      snprintf(d, sizeof d, "%.2f (%.2f)", r->r_b.med, r->r_b.lo);
      snprintf(e, sizeof e, "%.2f (%.2f)", r->r_n.med, r->r_n.lo);
      printf("   %-36s %-5s %4d %4d  %-17s %-17s %-17s %-15s %-15s\n", r->name,
             r->in == SPR_INTEGRATOR_RK4 ? "rk4" : "euler", r->nv, r->nbody, a, b, c, d, e);
    }
  }
  free(rows);
  g_cpu_time = 0;
  spr_set_log(NULL, NULL);
}

int main(int argc, char** argv) {
  int drop = 0, scaling = 0, accuracy = 0, robots = 0;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--json"))
      g_json = 1;
    else if (!strcmp(argv[i], "--quick"))
      g_quick = 1;
    else if (!strcmp(argv[i], "--reps") && i + 1 < argc)
      g_reps = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--mjcf-dir") && i + 1 < argc)
      g_mjcf_dir = argv[++i];
    else if (!strcmp(argv[i], "--source-dir") && i + 1 < argc)
      g_src = argv[++i];
    else if (!strcmp(argv[i], "--mj-impedance") && i + 1 < argc)
      g_contact_d = atof(argv[++i]);
    else if (!strcmp(argv[i], "--robots") && i + 1 < argc)
      g_robots = argv[++i];
    else if (!strcmp(argv[i], "all"))
      drop = scaling = accuracy = robots = 1;
    else if (!strcmp(argv[i], "robots"))
      robots = 1;
    else if (!strcmp(argv[i], "drop"))
      drop = 1;
    else if (!strcmp(argv[i], "scaling"))
      scaling = 1;
    else if (!strcmp(argv[i], "accuracy"))
      accuracy = 1;
    else {
      fprintf(
          stderr,
          "usage: bench_mujoco [all|drop|scaling|accuracy|robots]... [--json] [--reps N] [--quick] [--mjcf-dir DIR] "
          "[--source-dir DIR] [--robots DIR]\n");
      return 2;
    }
  }
  if (!drop && !scaling && !accuracy && !robots) drop = scaling = accuracy = robots = 1;
  if (g_reps < 1) g_reps = 1;
  mju_user_warning = on_mj_warning;
  char cpu[256];
  bench_cpu(cpu, sizeof cpu);
  if (g_json)
    printf("{\"section\":\"machine\",\"cpu\":\"%s\",\"sprung\":\"%s\",\"mujoco\":\"%s\",\"reps\":%d,\"quick\":%s}\n",
           cpu, SPRUNG_VERSION_STRING, mj_versionString(), g_reps, g_quick ? "true" : "false");
  else
    printf("sprung %s against MuJoCo %s, one process, on %s\n", SPRUNG_VERSION_STRING, mj_versionString(), cpu);
  if (drop) drop_bench();
  if (scaling) scaling_bench();
  if (accuracy) accuracy_bench();
  if (robots) robots_bench();
  if (g_mj_warnings) fprintf(stderr, "bench_mujoco: MuJoCo printed %d warnings\n", g_mj_warnings);
  return 0;
}
