/* sprung bench — bench_workprec.c: work-precision of the integrators. For each model, the error of
 * the final state against a reference (the same engine's RK4 at 1e-6 s) against the wall time of
 * the run, for sprung's Euler and RK4 at several steps, dopri5 and BDF at several tolerances, and
 * MuJoCo's Euler and RK4 at several steps on the same model exported to MJCF (bench/mjcf_export.c).
 *
 *   bsea      BioBiped b-SEA robot dropped from 15 cm (touchdown, stance, stick-slip feet)
 *   stiff     the stiff-motor BioBiped dropped from 15 cm
 *   chain16   a 16-DOF pendulum chain swinging under gravity, no contact
 *   walk      the 70 kg standard man walking (sprung only: its drives are sprung plugins)
 *
 * Error: the largest |q - q_ref| over the coordinates at the end (m or rad). Each engine is
 * measured against its own reference, so the comparison is of integrators, not of contact models
 * (MuJoCo's soft constraints are not sprung's spring-damper). Adaptive integrators run with an
 * output period of 1 ms (one spr_step per output). Prints a table; --svg FILE plots
 * log10(error) against log10(wall time) through plot.h. Timing is a benchmark, never a test.
 *
 * usage: bench_workprec [--quick] [--svg FILE] [--json] */
#include <math.h>

#include "bench_common.h"
#include "mjcf_export.h"
#include "sprung/analysis/plot.h"
#include "sprung/robots/robots.h"
#include "sprung/robots/standard_man.h"
#include "sprung/sprung.h"

static int g_quick = 0, g_json = 0;

static void die(const char* what, const char* msg) {
  fprintf(stderr, "bench_workprec: %s: %s\n", what, msg);
  exit(1);
}

typedef enum { CASE_BSEA, CASE_STIFF, CASE_CHAIN, CASE_WALK, NCASE } Case;
static const char* const kCaseName[NCASE] = {"bsea", "stiff", "chain16", "walk"};

// build a spec for a case (the walk keeps its sprStandardMan alive through *sm)
static sprSpec* case_spec(Case c, sprStandardMan** sm) {
  char err[512];
  sprSpec* s = spr_spec_new();
  if (c == CASE_BSEA || c == CASE_STIFF) {
    sprBioBipedParams p = spr_biobiped_default(c == CASE_BSEA ? SPR_BIOBIPED_BSEA : SPR_BIOBIPED_STIFF);
    p.height = 0.15;
    if (spr_biobiped_build(s, &p, NULL, err, sizeof err) != SPR_OK) die("BioBiped", err);
  } else if (c == CASE_CHAIN) {
    int parent = -1;
    for (int i = 0; i < 17; i++) {
      char name[16];
      snprintf(name, sizeof name, "link%d", i);
      sprBodyDef b = spr_body_def_default();
      b.name = name;
      b.mass = 1.0;
      b.com[2] = -0.05;
      b.inertia[0] = b.inertia[1] = b.inertia[2] = 1e-3;
      int id = spr_spec_add_body(s, &b);
      if (parent >= 0) {
        char jn[16];
        snprintf(jn, sizeof jn, "j%d", i);
        sprJointDef j = spr_joint_def_default();
        j.name = jn;
        j.parent = parent;
        j.child = id;
        j.pos[2] = parent == 0 ? 0 : -0.1;
        j.q0 = 0.3 * sin(i);
        spr_spec_add_joint(s, &j);
      }
      parent = id;
    }
  } else {
    sprStandardManParams p = spr_standard_man_default();
    *sm = spr_standard_man_build(s, &p, err, sizeof err);
    if (!*sm) die("standard man", err);
  }
  return s;
}

static double g_qref[NCASE][2][64]; // [case][engine 0 sprung, 1 MuJoCo]
static int g_nq[NCASE];

// ---------------------------------------------------------------- sprung

// run to T; wall seconds; final q into q
static double run_sprung(Case c, sprIntegrator in, double dt, double rtol, double T, double* q, long* evals) {
  sprStandardMan* sm = NULL;
  sprSpec* s = case_spec(c, &sm);
  sprOptions o = spr_spec_options(s);
  o.integrator = in;
  o.timestep = dt;
  o.rtol = rtol;
  o.atol = rtol * 1e-2;
  if (spr_spec_set_options(s, &o) != SPR_OK) die("options", spr_spec_error(s));
  char err[512];
  sprModel* m = spr_compile(s, err, sizeof err);
  spr_spec_free(s);
  if (!m) die("compile", err);
  sprData* d = spr_data_new(m, err, sizeof err);
  if (!d) die("data", err);
  const long n = (long)llround(T / dt);
  double t0 = bench_now();
  for (long k = 0; k < n; k++)
    if (spr_step(m, d) != SPR_OK) {
      fprintf(stderr, "bench_workprec: %s %s: %s\n", kCaseName[c], spr_integrator_name(in), d->error);
      t0 = NAN;
      break;
    }
  double wall = bench_now() - t0;
  memcpy(q, d->q, (size_t)m->nq * sizeof(double));
  g_nq[c] = m->nq;
  sprIntegratorStats st;
  spr_integrator_stats(d, &st);
  *evals = in == SPR_INTEGRATOR_EULER ? n : in == SPR_INTEGRATOR_RK4 ? 4 * n : st.evaluations;
  spr_data_free(d);
  spr_model_free(m);
  spr_standard_man_free(sm);
  return wall;
}

// ---------------------------------------------------------------- MuJoCo

static double run_mujoco(Case c, int rk4, double dt, double T, double* q) {
  sprStandardMan* sm = NULL;
  sprSpec* s = case_spec(c, &sm);
  char err[1024];
  sprModel* m = spr_compile(s, err, sizeof err);
  spr_spec_free(s);
  if (!m) die("compile", err);
  sprData* d = spr_data_new(m, err, sizeof err);
  sprMjcfOptions o = spr_mjcf_options_default();
  o.contact_d = 0.01;
  o.timestep = dt;
  o.integrator = rk4 ? SPR_INTEGRATOR_RK4 : SPR_INTEGRATOR_EULER;
  char* xml = spr_mjcf_export(m, d, &o, err, sizeof err);
  if (!xml) die("MJCF export", err);
  mjModel* mm = spr_mjcf_load(xml, err, sizeof err);
  free(xml);
  if (!mm) die("MJCF load", err);
  spr_mjcf_apply_options(m, &o, mm);
  mjData* md = mj_makeData(mm);
  sprMjcfMap map;
  if (spr_mjcf_map(m, mm, &map, err, sizeof err)) die("MJCF map", err);
  spr_mjcf_reset(m, d, &map, mm, md);
  const long n = (long)llround(T / dt);
  double t0 = bench_now();
  for (long k = 0; k < n; k++) mj_step(mm, md);
  double wall = bench_now() - t0;
  for (int k = 0; k < m->nq; k++) q[k] = md->qpos[map.qpos[k]];
  spr_mjcf_map_free(&map);
  mj_deleteData(md);
  mj_deleteModel(mm);
  spr_data_free(d);
  spr_model_free(m);
  spr_standard_man_free(sm);
  return wall;
}

// ---------------------------------------------------------------- table and plot

enum { MAXPT = 8, NMETH = 6 };
static const char* const kMeth[NMETH] = {"sprung euler", "sprung rk4",   "sprung dopri5",
                                         "sprung bdf",   "mujoco euler", "mujoco rk4"};
typedef struct {
  int n;
  double knob[MAXPT], wall[MAXPT], err[MAXPT], lw[MAXPT], le[MAXPT];
  long evals[MAXPT];
} Curve;
static Curve g_curve[NCASE][NMETH];

static double qerr(Case c, int engine, const double* q) {
  double e = 0;
  for (int k = 0; k < g_nq[c]; k++) e = fmax(e, fabs(q[k] - g_qref[c][engine][k]));
  return e;
}

static void add_point(Case c, int meth, double knob, double wall, double err, long evals) {
  Curve* cv = &g_curve[c][meth];
  if (cv->n == MAXPT) return;
  int i = cv->n++;
  cv->knob[i] = knob;
  cv->wall[i] = wall;
  cv->err[i] = err;
  cv->evals[i] = evals;
  cv->lw[i] = isfinite(wall) ? log10(wall) : NAN;
  cv->le[i] = err > 0 && isfinite(wall) ? log10(err) : NAN;
}

int main(int argc, char** argv) {
  const char* svg = NULL;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--quick"))
      g_quick = 1;
    else if (!strcmp(argv[i], "--json"))
      g_json = 1;
    else if (!strcmp(argv[i], "--svg") && i + 1 < argc)
      svg = argv[++i];
    else {
      fprintf(stderr, "usage: bench_workprec [--quick] [--svg FILE] [--json]\n");
      return 2;
    }
  }
  const double T = g_quick ? 0.25 : 0.5;       // s simulated: touchdown at ~0.17 s, then stance
  const double ref_dt = g_quick ? 4e-6 : 1e-6; // the references' RK4 step
  const double dts[3] = {2e-4, 1e-4, 5e-5};
  // every decade: at equal error the least time an engine needs is read off its own points
  const double rtols[7] = {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10};
  for (int c = 0; c < NCASE; c++) {
    long ev;
    double q[64];
    run_sprung((Case)c, SPR_INTEGRATOR_RK4, ref_dt, 1e-6, T, g_qref[c][0], &ev);
    const int mj = c != CASE_WALK;
    if (mj) run_mujoco((Case)c, 1, ref_dt, T, g_qref[c][1]);
    for (int i = 0; i < 3; i++) {
      double w = run_sprung((Case)c, SPR_INTEGRATOR_EULER, dts[i] / 4, 1e-6, T, q, &ev);
      add_point((Case)c, 0, dts[i] / 4, w, qerr((Case)c, 0, q), ev);
      w = run_sprung((Case)c, SPR_INTEGRATOR_RK4, dts[i], 1e-6, T, q, &ev);
      add_point((Case)c, 1, dts[i], w, qerr((Case)c, 0, q), ev);
      if (mj) {
        w = run_mujoco((Case)c, 0, dts[i] / 4, T, q);
        add_point((Case)c, 4, dts[i] / 4, w, qerr((Case)c, 1, q), (long)llround(4 * T / dts[i]));
        w = run_mujoco((Case)c, 1, dts[i], T, q);
        add_point((Case)c, 5, dts[i], w, qerr((Case)c, 1, q), (long)llround(4 * T / dts[i]));
      }
    }
    for (int i = 0; i < 7; i++)
      for (int k = 0; k < 2; k++) {
        sprIntegrator in = k ? SPR_INTEGRATOR_BDF : SPR_INTEGRATOR_DOPRI5;
        double w = run_sprung((Case)c, in, 1e-3, rtols[i], T, q, &ev);
        add_point((Case)c, 2 + k, rtols[i], w, qerr((Case)c, 0, q), ev);
      }
  }

  // the table
  char cpu[128];
  bench_cpu(cpu, sizeof cpu);
  if (!g_json) printf("work-precision, %g s simulated, references RK4 at %g s (%s)\n", T, ref_dt, cpu);
  for (int c = 0; c < NCASE; c++) {
    if (!g_json)
      printf("\n%-8s %-14s %10s %12s %12s %10s\n", kCaseName[c], "method", "dt / rtol", "wall [ms]", "max|dq|",
             "evals");
    for (int k = 0; k < NMETH; k++)
      for (int i = 0; i < g_curve[c][k].n; i++) {
        const Curve* cv = &g_curve[c][k];
        if (g_json && isfinite(cv->wall[i]))
          printf("{\"case\":\"%s\",\"method\":\"%s\",\"knob\":%g,\"wall_s\":%.6g,\"error\":%.6g,\"evaluations\":%ld}\n",
                 kCaseName[c], kMeth[k], cv->knob[i], cv->wall[i], cv->err[i], cv->evals[i]);
        else if (g_json) // a run that failed (the message went to stderr)
          printf("{\"case\":\"%s\",\"method\":\"%s\",\"knob\":%g,\"failed\":true}\n", kCaseName[c], kMeth[k],
                 cv->knob[i]);
        else
          printf("%-8s %-14s %10.3g %12.3f %12.3g %10ld\n", "", kMeth[k], cv->knob[i], 1e3 * cv->wall[i], cv->err[i],
                 cv->evals[i]);
      }
    // at equal error: for each MuJoCo point's error e, the least time each engine needs to reach
    // at most e, and their ratio. Errors below a reference's own (sprung's RK4 reference switches
    // the stick-slip modes at its step ends, an O(dt) error: ~4e-7 on the b-SEA drop) cannot be
    // reached against it, so the smallest MuJoCo errors may have no sprung counterpart.
    for (int k = 4; k < NMETH && !g_json; k++)
      for (int i = 0; i < g_curve[c][k].n; i++) {
        const double e = g_curve[c][k].err[i];
        double t_mj = INFINITY, t_spr = INFINITY;
        for (int kk = 0; kk < NMETH; kk++)
          for (int ii = 0; ii < g_curve[c][kk].n; ii++) {
            const Curve* cv = &g_curve[c][kk];
            if (!isfinite(cv->wall[ii]) || !(cv->err[ii] <= e)) continue;
            if (kk >= 4)
              t_mj = fmin(t_mj, cv->wall[ii]);
            else
              t_spr = fmin(t_spr, cv->wall[ii]);
          }
        if (isfinite(t_spr))
          printf("%-8s at error %.3g (%s %g): MuJoCo's least %.3f ms, sprung's %.3f ms (%.2fx)\n", "", e, kMeth[k],
                 g_curve[c][k].knob[i], 1e3 * t_mj, 1e3 * t_spr, t_mj / t_spr);
        else
          printf("%-8s at error %.3g (%s %g): MuJoCo's least %.3f ms, sprung does not reach it\n", "", e, kMeth[k],
                 g_curve[c][k].knob[i], 1e3 * t_mj);
      }
  }

  if (svg) {
    sprPanel panels[NCASE];
    sprSeries series[NCASE][NMETH];
    for (int c = 0; c < NCASE; c++) {
      int ns = 0;
      for (int k = 0; k < NMETH; k++)
        if (g_curve[c][k].n)
          series[c][ns++] =
              (sprSeries){kMeth[k], g_curve[c][k].lw, g_curve[c][k].le, g_curve[c][k].n, k >= 4, k % 4 + 1};
      panels[c] = (sprPanel){kCaseName[c], "log10 wall time [s]", "log10 max |q - q_ref|", series[c], ns};
    }
    if (spr_plot_svg(svg, "work-precision: final-state error against wall time", panels, NCASE) != SPR_OK)
      die("plot", svg);
  }
  return 0;
}
