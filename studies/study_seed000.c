/* sprung — studies/study_seed000.c: `sprung study seed000` reruns seed 000 sec. 6 (the OLASAT
 * stance-phase biped): the single step of Fig. 15-16 (spring 1 alone against OLASAT with a/R =
 * 6 deg) and the five steps of Fig. 17 (single spring, fixed OLASAT, stiffness-adjustment
 * controller), with the seed's values and sprung's side by side, CSV/JSON and SVG figures. */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "finding.h"
#include "json_out.h"
#include "study_db.h"
#include "studies.h"
#include "record.h"
#include "sprung/analysis/plot.h"
#include "sprung/robots/walkers.h"

#define DEG (M_PI / 180.0)

// samples of a run, grown as needed
typedef struct {
  int n, cap;
  sprOlasatSample* s;
  double t_offset; // added to the stance time (consecutive steps)
  double last;     // the previous sample's stance time
  int step;        // current step, from 1 (a stance time that falls back starts the next)
  int* step_of;
} Rec;

static void rec_hook(const sprOlasatSample* s, void* user) {
  Rec* r = user;
  if (r->step == 0) r->step = 1;
  if (r->n && s->t + 1e-12 < r->last) {
    r->t_offset += r->last;
    r->step++;
  }
  r->last = s->t;
  if (r->n == r->cap) {
    int cap = r->cap ? 2 * r->cap : 4096;
    sprOlasatSample* ns = realloc(r->s, (size_t)cap * sizeof *ns);
    int* st = realloc(r->step_of, (size_t)cap * sizeof *st);
    if (!ns || !st) {
      free(ns ? ns : r->s);
      free(st ? st : r->step_of);
      r->s = NULL;
      r->step_of = NULL;
      r->n = r->cap = 0;
      return;
    }
    r->s = ns;
    r->step_of = st;
    r->cap = cap;
  }
  r->s[r->n] = *s;
  r->s[r->n].t += r->t_offset;
  r->step_of[r->n] = r->step;
  r->n++;
}

static void rec_free(Rec* r) {
  free(r->s);
  free(r->step_of);
  memset(r, 0, sizeof *r);
}

// one column of a record as a fresh array (NAN where keep says no)
static double* column(const Rec* r, size_t offset, double scale) {
  double* v = malloc((size_t)(r->n ? r->n : 1) * sizeof(double));
  for (int i = 0; v && i < r->n; i++) v[i] = scale * *(const double*)((const char*)&r->s[i] + offset);
  return v;
}

#define COL(rec, field, scale) column(rec, offsetof(sprOlasatSample, field), scale)

static void row(const char* what, const char* seed, double v, const char* unit) {
  printf("  %-52s %10s %10.4g  %s\n", what, seed, v, unit);
}

// tick marks at the engagement points: a vertical segment per time at the torque there
static int ticks(const Rec* r, const double* times, int nt, double* x, double* y) {
  int k = 0;
  for (int i = 0; i < nt; i++) {
    if (isnan(times[i])) continue;
    double tau = 0;
    for (int j = 0; j < r->n; j++)
      if (r->s[j].t >= times[i]) {
        tau = r->s[j].tau;
        break;
      }
    x[k] = times[i];
    y[k++] = tau - 0.02;
    x[k] = times[i];
    y[k++] = tau + 0.02;
    x[k] = NAN;
    y[k++] = NAN;
  }
  return k;
}

// The published per-step losses and dkappa5 (sec. 6.2): single spring, fixed OLASAT, controller
static const double kSeedDk[3] = {0.0892, 0.0527, 0.052};
static const double kSeedStepLoss[2] = {0.08, 0.005};
static const double kSeedKe0 = 1.125; // J before the first heel strike (sec. 6.1)
// the plausible range of the unpublished transition loss (0.107: what the seed's own numbers imply)
static const double kLossGrid[] = {0, 0.05, 0.107, 0.15, 0.20};
#define NGRID ((int)(sizeof kLossGrid / sizeof kLossGrid[0]))

// what the findings compare, from one setting of the model
typedef struct {
  double f;           // transition_loss
  sprOlasatStep s[2]; // single step, case 1 and 2
  sprOlasatWalk w[3]; // five steps
  double ftd_loss[2], jump[2], v_final[2];
  int fell[3]; // 0, or the step (1-5) in which the biped fell back
} Set;

static void set_fill(Set* g) {
  for (int c = 0; c < 2; c++) {
    g->ftd_loss[c] = 1 - g->s[c].ke_ftd_after / g->s[c].ke_ftd_before;
    g->jump[c] = g->s[c].v_ftd_before - g->s[c].v_ftd_after;
    g->v_final[c] = hypot(g->s[c].v_end[0], g->s[c].v_end[1]);
  }
  for (int c = 0; c < 3; c++) {
    const sprOlasatWalk* w = &g->w[c];
    g->fell[c] = w->nsteps == 5 && w->step[4].sustained ? 0 : w->nsteps;
  }
}

// the five steps at transition loss f; the single step (sec. 6.1) has no transition: it is copied
static int run_set(sprOlasatBipedParams p, double f, const sprOlasatStep single[2], Set* out, char* err, size_t errsz) {
  memset(out, 0, sizeof *out);
  p.transition_loss = out->f = f;
  memcpy(out->s, single, sizeof out->s);
  for (int c = 0; c < 3; c++)
    if (spr_olasat_biped_walk(&p, (sprOlasatCase)c, 5, NULL, NULL, &out->w[c], err, errsz) != SPR_OK) return -1;
  set_fill(out);
  return 0;
}

// dkappa after the fifth step, or after the step in which the biped fell back
static double dk5(const Set* g, int c) { return g->w[c].nsteps ? g->w[c].dkappa[g->w[c].nsteps - 1] : NAN; }
static double dk5_of(sprOlasatBipedParams p, int c, double f, char* err, size_t errsz) {
  p.transition_loss = f;
  sprOlasatWalk w;
  if (spr_olasat_biped_walk(&p, (sprOlasatCase)c, 5, NULL, NULL, &w, err, errsz) != SPR_OK || !w.nsteps) return NAN;
  return w.dkappa[w.nsteps - 1];
}

// the published findings of sec. 6-7, evaluated on one setting (1 holds, 0 does not); a published
// magnitude is met within kMagTol (the comparisons are judged on the comparison)
static const double kMagTol = 0.15;
static int near(double x, double seed) { return fabs(x / seed - 1) <= kMagTol; }
enum {
  F_FTD,
  F_JUMP,
  F_VFINAL,
  F_TORQUE,
  F_SUST1,
  F_KE0,
  F_VZ, // sec. 6.1, one stance
  F_SUSTAINED,
  F_PERIOD,
  F_STEP1,
  F_FLAT,
  F_STEP2,
  F_DKORDER,
  F_CTRLJUMP,
  F_CONTROLLER, // sec. 6.2
  F_STEPRATIO,
  F_CTRLOK, // sec. 7
  NF
};
static int predicate(const Set* g, int k) {
  const sprOlasatWalk* w = g->w;
  switch (k) {
    case F_FTD: return g->ftd_loss[1] < 0.1 * g->ftd_loss[0]; // seed: 1 % of 20 %, a twentieth
    case F_JUMP: return g->jump[1] < g->jump[0] / 5;          // seed: 0.01 against 0.15 m/s
    case F_VFINAL: return g->v_final[1] > g->v_final[0];
    case F_TORQUE: return g->s[0].tau_peak < 0.5 * g->s[1].tau_peak; // "much lower": under half
    case F_SUST1: return g->s[0].sustained && g->s[1].sustained;
    case F_KE0: return near(w[0].ke0, kSeedKe0);
    case F_SUSTAINED: return !g->fell[0] && !g->fell[1] && !g->fell[2];
    case F_PERIOD: {
      int up = !g->fell[0];
      for (int n = 1; n < 5; n++) up &= w[0].step[n].t_end > w[0].step[n - 1].t_end;
      return up;
    }
    case F_STEP1: return near(w[0].mean_step_loss, kSeedStepLoss[0]) && near(dk5(g, 0), kSeedDk[0]);
    case F_FLAT: { // OLASAT's step period and COM speed change by a small fraction of the single spring's
      double r0 = w[0].step[4].t_end - w[0].step[0].t_end, r1 = 0;
      for (int n = 1; n < 5; n++) r1 = fmax(r1, fabs(w[1].step[n].t_end - w[1].step[0].t_end));
      return !g->fell[0] && !g->fell[1] && r1 < 0.1 * fabs(r0) &&
             fabs(w[1].mean_speed_loss) < 0.1 * fabs(w[0].mean_speed_loss);
    }
    case F_STEP2: return near(w[1].mean_step_loss, kSeedStepLoss[1]) && near(dk5(g, 1), kSeedDk[1]);
    case F_DKORDER: return dk5(g, 0) > dk5(g, 1);
    case F_CTRLJUMP: return w[2].mean_ftd_loss < w[0].mean_ftd_loss && w[2].mean_ftd_loss < w[1].mean_ftd_loss;
    case F_CONTROLLER: return dk5(g, 2) < dk5(g, 1) && dk5(g, 2) < dk5(g, 0) && near(dk5(g, 2), kSeedDk[2]);
    case F_STEPRATIO: return w[1].mean_step_loss < 0.2 * w[0].mean_step_loss; // kinetic energy, as the sentence says
    case F_CTRLOK: return dk5(g, 2) < dk5(g, 0);
    default: return 0;
  }
}

// the verdict is on the literal model (grid[0]: f = 0, the seed publishes no step-transition loss);
// the sweep over f is a sensitivity note in the detail, never a reason for CANNOT DETERMINE
static void literal_status(Finding* f, const Set* grid, int k) {
  int yes = 0;
  // five values of at most 4 characters each (28 with the commas): sized so that the reason
  // below provably fits (-Wformat-truncation)
  char on[64] = "", off[64] = "";
  for (int i = 0; i < NGRID; i++) {
    int h = predicate(&grid[i], k);
    yes += h;
    char* b = h ? on : off;
    size_t len = strlen(b);
    snprintf(b + len, sizeof on - len, "%s%.3g", len ? ", " : "", 100 * kLossGrid[i]);
  }
  f->status = finding_status(predicate(&grid[0], k));
  size_t len = strlen(f->detail);
  if (yes == NGRID || yes == 0)
    snprintf(f->detail + len, sizeof f->detail - len, "; the same over the transition loss f = 0-%.0f %% (sensitivity)",
             100 * kLossGrid[NGRID - 1]);
  else
    snprintf(f->detail + len, sizeof f->detail - len,
             "; sensitivity to the unpublished transition loss f: holds at f = %s %%, "
             "not at %s %%",
             on, off);
}

// f at which the model's dkappa5 of case c equals the seed's: the grid brackets it, bisection
// (5 halvings) narrows it; NAN when the grid does not bracket it
static double matching_loss(const sprOlasatBipedParams* p, const Set* grid, int c, char* err, size_t errsz) {
  for (int i = 0; i + 1 < NGRID; i++) {
    double lo = kLossGrid[i], hi = kLossGrid[i + 1], a = dk5(&grid[i], c) - kSeedDk[c],
           b = dk5(&grid[i + 1], c) - kSeedDk[c];
    if (a == 0) return lo;
    if ((a < 0) == (b < 0)) continue;
    for (int k = 0; k < 5; k++) {
      double mid = 0.5 * (lo + hi), m = dk5_of(*p, c, mid, err, errsz) - kSeedDk[c];
      if (isnan(m)) return NAN;
      if ((m < 0) == (a < 0))
        lo = mid, a = m;
      else
        hi = mid;
    }
    return 0.5 * (lo + hi);
  }
  return NAN;
}

typedef struct {
  StudyCommon c;
  double loss;
} Seed000Args;

// a fraction, or a percentage with '%'
static int parse_loss(const CliOpt* o, const char* v, void* base) {
  char num[64];
  size_t len = strlen(v);
  int pct = len > 0 && len < sizeof num && v[len - 1] == '%';
  snprintf(num, sizeof num, "%.*s", pct ? (int)len - 1 : (int)len, v);
  double x;
  if (cli_number(o->name, num, "", &x)) return CLI_USAGE;
  if (pct) x /= 100;
  if (!(x >= 0 && x < 1)) {
    cli_error("%s must be a fraction in [0, 1) or a percentage below 100%% (got '%s')", o->name, v);
    return CLI_USAGE;
  }
  ((Seed000Args*)base)->loss = x;
  return 0;
}

static const CliOpt kSeed000Opts[] = {
    {.kind = CLI_OPT_GROUP, .group = study_out_group, .off = offsetof(Seed000Args, c)},
    {.name = "--transition-loss",
     .kind = CLI_OPT_CUSTOM,
     .parse = parse_loss,
     .meta = "F",
     .help = "the fraction (or F%) of the kinetic energy lost between two stances, which seed 000 does not publish; "
             "the study also sweeps it over 0-20 %",
     .dflt = "0"},
    {.name = NULL}};

const CliSpec study_seed000_spec = {
    .name = "study seed000",
    .usage = "usage: sprung study seed000 [--out DIR] [--transition-loss F]",
    .opts = kSeed000Opts,
};

int study_seed000(int argc, char** argv) {
  sprOlasatBipedParams p = spr_olasat_biped_default();
  Seed000Args args = {{"study-seed000", 0, 0, SPR_BACKEND_BULLET}, p.transition_loss};
  const int parsed = cli_parse(&study_seed000_spec, argc, argv, &args);
  if (parsed) return parsed == CLI_HELP_SHOWN ? CLI_OK : parsed;
  const char* dir = args.c.dir;
  p.transition_loss = args.loss;
  p.backend = (sprBackendType)args.c.backend;
  if (mkdir(dir, 0777) != 0 && access(dir, W_OK) != 0) {
    cli_error("cannot create or write the output folder '%s'", dir);
    return CLI_FAIL;
  }
  double t0 = cli_wall_seconds();
  char err[512];
  const double W = p.m2 * p.g * p.l2;
  printf("seed 000: OLASAT in the stance phase of bipedal walking (sec. 3-6), re-run by sprung %s\n\n",
         SPRUNG_VERSION_STRING);
  printf(
      "model (Fig. 13, Table 2): m2 = %g kg, l2 = %g m, beta %g, psi %g, zeta %g, varsigma %g, eta %g, nu %g;\n"
      "pulley R = %g m (only K1 R^2 = %.4g N m/rad enters), foot %g m heel to toe; heel strike at theta1 = %g deg,\n"
      "theta2 = %g deg, V0 = %g m/s along -%g deg; RK4, dt %g s, %s backend; impacts and phase changes at located\n"
      "events; step-transition loss %g %% of the kinetic energy between two stances (unpublished; "
      "--transition-loss).\n\n",
      p.m2, p.l2, p.beta, p.psi, p.zeta, p.varsigma, p.eta, p.nu, p.R, p.varsigma * W, p.foot_length, p.theta1_hs / DEG,
      p.theta2_hs / DEG, p.V0, p.phi0 / DEG, p.dt, spr_backend_name(p.backend), 100 * p.transition_loss);

  // ---- single step, Fig. 15-16
  const double v0[2] = {p.V0 * cos(p.phi0), -p.V0 * sin(p.phi0)};
  sprOlasatStep s[2];
  Rec r1[2];
  memset(r1, 0, sizeof r1);
  for (int c = 0; c < 2; c++)
    if (spr_olasat_biped_step(&p, v0, c ? p.a_over_R : INFINITY, rec_hook, &r1[c], &s[c], err, sizeof err) != SPR_OK) {
      cli_error("single step, case %d: %s", c + 1, err);
      rec_free(&r1[0]);
      rec_free(&r1[1]);
      return CLI_FAIL;
    }
  double loss[2], jump[2];
  for (int c = 0; c < 2; c++) {
    loss[c] = 100 * (1 - s[c].ke_ftd_after / s[c].ke_ftd_before);
    jump[c] = s[c].v_ftd_before - s[c].v_ftd_after;
  }
  printf("single step (sec. 6.1): case 1 = spring 1 alone, case 2 = OLASAT with a/R = %.1f deg\n", p.a_over_R / DEG);
  printf("  %-52s %10s %10s\n", "", "seed", "sprung");
  row("kinetic energy before heel strike [J]", "1.125", s[0].ke_hs_before, "(foot + body; body alone 1.125)");
  row("kinetic energy lost at heel strike [%]", "-", 100 * (1 - s[0].ke_hs_after / s[0].ke_hs_before), "(both cases)");
  row("COM velocity jump at foot-touch-down, case 1 [m/s]", "0.15", jump[0], "");
  row("COM velocity jump at foot-touch-down, case 2 [m/s]", "0.01", jump[1], "");
  row("kinetic energy lost at foot-touch-down, case 1 [%]", "20", loss[0], "");
  row("kinetic energy lost at foot-touch-down, case 2 [%]", "1", loss[1], "");
  row("foot angular velocity before FTD, case 1 [rad/s]", "-", s[0].theta1_dot_ftd, "");
  row("foot angular velocity before FTD, case 2 [rad/s]", "-", s[1].theta1_dot_ftd, "");
  row("final COM speed, case 1 [m/s]", "lower", hypot(s[0].v_end[0], s[0].v_end[1]), "");
  row("final COM speed, case 2 [m/s]", "higher", hypot(s[1].v_end[0], s[1].v_end[1]), "");
  row("peak ankle torque / (m2 g l2), case 1", "-", s[0].tau_peak, "");
  row("peak ankle torque / (m2 g l2), case 2", "-", s[1].tau_peak, "");
  printf(
      "  Fig. 16 points [s]: case 1 B (foot-touch-down) %.4f, F (end of rebound, tendon unloads) %.4f;\n"
      "                     case 2 A (spring 2 engages) %.4f, C (foot-touch-down) %.4f, D (spring 2 lets go) %.4f,\n"
      "                     E (end of rebound) %.4f; midstance %.4f / %.4f, step ends %.4f / %.4f\n",
      s[0].t_ftd, s[0].t_E, s[1].t_A, s[1].t_ftd, s[1].t_D, s[1].t_E, s[0].t_md, s[1].t_md, s[0].t_end, s[1].t_end);
  printf(
      "  bilateral pins (the seed keeps the foot on the ground): least normal force heel %.3f / %.3f N, toe %.3f / "
      "%.3f N\n"
      "  (a negative toe force means the ground holds the toe down during the rebound); drift %.1e m, ledger %.1e "
      "J\n\n",
      s[0].heel_fz_min, s[1].heel_fz_min, s[0].toe_fz_min, s[1].toe_fz_min, fmax(s[0].drift, s[1].drift),
      fmax(fabs(s[0].ledger), fabs(s[1].ledger)));

  // ---- five steps, Fig. 17
  sprOlasatWalk w[3];
  Rec r5[3];
  memset(r5, 0, sizeof r5);
  static const char* const cname[3] = {"single spring", "fixed OLASAT", "controller"};
  static const char* const seed_loss[3] = {"8", "0.5", "-"};
  int rc = CLI_OK;
  for (int c = 0; c < 3 && rc == CLI_OK; c++)
    if (spr_olasat_biped_walk(&p, (sprOlasatCase)c, 5, rec_hook, &r5[c], &w[c], err, sizeof err) != SPR_OK ||
        w[c].nsteps != 5) {
      cli_error("five steps, %s: %s", cname[c], w[c].nsteps != 5 ? "the biped did not complete five steps" : err);
      rc = CLI_FAIL;
    }
  if (rc != CLI_OK) {
    for (int c = 0; c < 3; c++) rec_free(&r5[c]);
    for (int c = 0; c < 2; c++) rec_free(&r1[c]);
    return rc;
  }
  printf(
      "five steps (sec. 6.2); reset between steps: the heel-strike configuration, the whole biped moving at the\n"
      "body's final velocity (the new foot is given it: +%.4f J per step; the configuration change: %+.5f J)\n",
      w[0].reset_ke, w[0].reset_pe);
  printf("  %-16s %9s %9s   %-50s %s\n", "", "seed", "sprung", "mean loss per step, % (seed)", "a/R per step, deg");
  for (int c = 0; c < 3; c++) {
    printf("  %-16s %9.4f %9.4f   FTD %5.2f; whole step: energy %5.2f, speed %5.2f (%s)  ", cname[c], kSeedDk[c],
           w[c].dkappa[4], 100 * w[c].mean_ftd_loss, 100 * w[c].mean_step_loss, 100 * w[c].mean_speed_loss,
           seed_loss[c]);
    for (int n = 0; n < w[c].nsteps; n++)
      printf(isinf(w[c].step[n].a_over_R) ? " -" : " %.2f", w[c].step[n].a_over_R / DEG);
    putchar('\n');
  }
  printf("  (dkappa5 = (kinetic energy before the first heel strike - at the end of step 5) / (m2 g l2))\n");
  printf("  step periods [s]:");
  for (int c = 0; c < 3; c++) {
    printf("  %s", cname[c]);
    for (int n = 0; n < w[c].nsteps; n++) printf(" %.3f", w[c].step[n].t_end);
  }
  printf("\n\n");

  // ---- the seed's 8 % / 0.5 % per step: kinetic energy or COM speed?
  // "8 % of the kinetic energy ... is dissipated in each step": sprung measures both the kinetic
  // energy the biped keeps over a stance (KE_end / KE before heel strike) and the body COM speed
  // it keeps (|v_end| / |v_start|); the reading whose sprung value lies nearer the seed's is named
  double e_of_speed[2];
  for (int c = 0; c < 2; c++) e_of_speed[c] = 1 - (1 - kSeedStepLoss[c]) * (1 - kSeedStepLoss[c]);
  const double d_speed = fabs(w[0].mean_speed_loss - kSeedStepLoss[0]),
               d_energy = fabs(w[0].mean_step_loss - kSeedStepLoss[0]);
  const char* reading = d_speed < d_energy ? "speed" : "energy";
  printf("per-step loss: seed 000 says 8 %% (single spring) and 0.5 %% (OLASAT) \"of the kinetic energy\" per step\n");
  printf("  %-16s %8s   %-28s %-28s\n", "", "seed", "sprung: kinetic energy lost", "sprung: body COM speed lost");
  for (int c = 0; c < 3; c++)
    printf("  %-16s %7s%%   %6.2f %% (= %5.2f %% of speed)  %6.2f %% (= %5.2f %% of energy)\n", cname[c], seed_loss[c],
           100 * w[c].mean_step_loss, 100 * (1 - sqrt(1 - w[c].mean_step_loss)), 100 * w[c].mean_speed_loss,
           100 * (1 - (1 - w[c].mean_speed_loss) * (1 - w[c].mean_speed_loss)));
  printf(
      "  read as COM speed, the seed's 8 %% / 0.5 %% are %.2f %% / %.2f %% of the energy. The seed's numbers match\n"
      "  sprung's %s loss (single spring %.2f %% against 8 %%), so they are read as %s.\n\n",
      100 * e_of_speed[0], 100 * e_of_speed[1], !strcmp(reading, "speed") ? "COM speed" : "kinetic energy",
      100 * (!strcmp(reading, "speed") ? w[0].mean_speed_loss : w[0].mean_step_loss),
      !strcmp(reading, "speed") ? "losses of COM speed, not of kinetic energy" : "losses of kinetic energy");

  // ---- what the seed's dkappa5 values imply: its own arithmetic
  // kappa5 = kappa0 k^5 with k the fraction kept per step; if the stance loses the published l
  // per step, the rest, 1 - x = k / (1 - l) (energy reading) or k / (1 - l)^2 (speed reading),
  // is lost outside the stance: the step transition, which the seed does not publish
  const double kappa0 = kSeedKe0 / W;
  double kept[3], x_energy[2], x_speed[2], x_speed4[2];
  for (int c = 0; c < 3; c++) kept[c] = pow(1 - kSeedDk[c] / kappa0, 0.2);
  for (int c = 0; c < 2; c++) {
    const double ls = (1 - kSeedStepLoss[c]) * (1 - kSeedStepLoss[c]);
    x_energy[c] = 1 - kept[c] / (1 - kSeedStepLoss[c]);
    x_speed[c] = 1 - kept[c] / ls;
    // the same loss only in the 4 transitions between the 5 stances: k^5 = l_s^5 (1 - x)^4
    x_speed4[c] = 1 - pow(pow(kept[c] / ls, 5), 0.25);
  }
  printf(
      "what seed 000's dkappa5 values imply (kappa0 = %.3f J / (m2 g l2) = %.5f; kept per step k = (1 - "
      "dkappa5/kappa0)^(1/5);\n"
      "the loss outside the stance x: 1 - x = k / (1 - l) reading l as energy, k / (1 - l)^2 reading it as speed)\n",
      kSeedKe0, kappa0);
  printf("  %-16s %8s %11s %12s %20s %19s %s\n", "", "dkappa5", "kept/step", "published l", "x, l as energy",
         "x, l as speed", "(x if only in the 4 transitions)");
  for (int c = 0; c < 3; c++) {
    printf("  %-16s %8.4f %9.2f %% %10s %%", cname[c], kSeedDk[c], 100 * kept[c], seed_loss[c]);
    if (c < 2)
      printf(" %18.2f %% %17.2f %%   (%.2f %%)\n", 100 * x_energy[c], 100 * x_speed[c], 100 * x_speed4[c]);
    else
      printf("   (%.2f %% lost per step in all)\n", 100 * (1 - kept[c]));
  }
  printf(
      "  Read as speed, the seed's numbers imply %.1f %% (OLASAT) and %.1f %% (single spring) of the kinetic energy "
      "lost\n"
      "  per step outside the stance, close to one loss common to both cases; read as energy, %.1f %% and %.1f %%.\n"
      "  sprung's default reset between stances loses nothing; the transition is unpublished, so its loss is an "
      "option\n"
      "  (transition_loss, --transition-loss), applied in the 4 transitions between the 5 stances:\n\n",
      100 * x_speed[1], 100 * x_speed[0], 100 * x_energy[1], 100 * x_energy[0]);

  // ---- sensitivity to the transition loss (the main run stands for its own value of f)
  Set grid[NGRID];
  for (int i = 0; i < NGRID; i++) {
    if (kLossGrid[i] == p.transition_loss) {
      memset(&grid[i], 0, sizeof grid[i]);
      grid[i].f = kLossGrid[i];
      memcpy(grid[i].s, s, sizeof grid[i].s);
      memcpy(grid[i].w, w, sizeof grid[i].w);
      set_fill(&grid[i]);
    } else if (run_set(p, kLossGrid[i], s, &grid[i], err, sizeof err)) {
      cli_error("transition loss %g: %s", kLossGrid[i], err);
      for (int c = 0; c < 3; c++) rec_free(&r5[c]);
      for (int c = 0; c < 2; c++) rec_free(&r1[c]);
      return CLI_FAIL;
    }
  }
  printf("sensitivity to the step-transition loss f (the fraction of the kinetic energy lost between two stances)\n");
  printf("  %7s  %-19s %-27s %-22s %-22s %s\n", "f", "FTD loss s/f [%]", "dkappa5 single/fixed/ctrl",
         "step energy s/f/c [%]", "step speed s/f/c [%]", "single: 1st/5th period [s]");
  for (int i = 0; i < NGRID; i++) {
    const Set* g = &grid[i];
    printf("  %5.1f %%  %5.2f / %-11.2f %.4f / %.4f / %-9.4f %5.2f/%5.2f/%-9.2f %5.2f/%5.2f/%-9.2f %.3f / %.3f",
           100 * g->f, 100 * g->w[0].mean_ftd_loss, 100 * g->w[1].mean_ftd_loss, dk5(g, 0), dk5(g, 1), dk5(g, 2),
           100 * g->w[0].mean_step_loss, 100 * g->w[1].mean_step_loss, 100 * g->w[2].mean_step_loss,
           100 * g->w[0].mean_speed_loss, 100 * g->w[1].mean_speed_loss, 100 * g->w[2].mean_speed_loss,
           g->w[0].step[0].t_end, g->w[0].step[g->w[0].nsteps - 1].t_end);
    for (int c = 0; c < 3; c++)
      if (g->fell[c]) printf("  (%s falls back in step %d)", cname[c], g->fell[c]);
    putchar('\n');
  }
  printf("  %7s  %5s / %-11s %.4f / %.4f / %-9.4f %5s/%5s/%-9s %5s/%5s/%-9s\n", "seed", "20", "1", kSeedDk[0],
         kSeedDk[1], kSeedDk[2], "8", "0.5", "-", "8", "0.5", "-");
  // the fixed offset is tuned to one speed: slower, the foot stops short of the ground and falls later
  printf(
      "  fixed OLASAT, step 2 at f = %.0f %%: starts at %.4f m/s (step 1: %.4f), foot-touch-down at %.3f s (step 1: "
      "%.3f s),\n"
      "  foot at %.2f rad/s (step 1: %.2f), FTD loss %.2f %% (step 1: %.2f %%): a/R = 6 deg suits V0 = 1.5 m/s only\n",
      100 * grid[1].f, hypot(grid[1].w[1].step[1].v_start[0], grid[1].w[1].step[1].v_start[1]), p.V0,
      grid[1].w[1].step[1].t_ftd, grid[1].w[1].step[0].t_ftd, grid[1].w[1].step[1].theta1_dot_ftd,
      grid[1].w[1].step[0].theta1_dot_ftd,
      100 * (1 - grid[1].w[1].step[1].ke_ftd_after / grid[1].w[1].step[1].ke_ftd_before),
      100 * (1 - grid[1].w[1].step[0].ke_ftd_after / grid[1].w[1].step[0].ke_ftd_before));
  double f_match[3];
  for (int c = 0; c < 3; c++) {
    err[0] = '\0';
    f_match[c] = matching_loss(&p, grid, c, err, sizeof err);
    if (err[0]) { // a walk of the bisection failed: the study did not run as a whole
      cli_error("study seed000: the walk matching the seed's dkappa5 (case %d) failed: %s", c + 1, err);
      for (int k = 0; k < 3; k++) rec_free(&r5[k]);
      for (int k = 0; k < 2; k++) rec_free(&r1[k]);
      return CLI_FAIL;
    }
  }
  printf(
      "  sprung's dkappa5 equals the seed's at f = %.1f %% (single spring), %.1f %% (fixed OLASAT), %.1f %% "
      "(controller)\n"
      "  (bisection between the rows; nan: not within %.0f .. %.1f %%)\n\n",
      100 * f_match[0], 100 * f_match[1], 100 * f_match[2], 100 * kLossGrid[0], 100 * kLossGrid[NGRID - 1]);

  // ---- the findings: sec. 6 and 7 sentence by sentence, each verdict on the literal model (f = 0)
  Finding fd[NF];
  memset(fd, 0, sizeof fd);
  const Set* g0 = &grid[0];
  static const struct {
    const char *section, *text, *quote;
  } kF[NF] = {
      [F_FTD] =
          {"6.1",
           "OLASAT (a/R = 6 deg) cuts the kinetic energy lost at foot-touch-down from 20 % (single spring) to 1 %",
           "Fig. 15c depicts the  $\\kappa$  versus time, and the comparison of the results indicates that the kinetic "
           "energy loss at the FTD is significantly reduced in case 2, that is by 1%, resulting from the proper "
           "adjustment of the OLASAT, compared to the  $\\kappa$  in case 1 which is as high as 20%."},
      [F_JUMP] =
          {"6.1", "the COM velocity jump at foot-touch-down falls from 0.15 m/s (single spring) to 0.01 m/s (OLASAT)",
           "As shown in Fig. 15b, the velocity jump of the COM of the body during the FTD in case 2, which equals "
           "0.01  $\\frac{m}{sec}$ , is significantly lower than case 1, which equals 0.15  $\\frac{m}{sec}$ ."},
      [F_VFINAL] = {"6.1", "the final COM speed is higher with OLASAT than with the single spring",
                    "Consequently, the final velocity of the COM of the body is higher in case 2 compared to case 1."},
      [F_TORQUE] = {"6.1", "Fig. 16: the single spring's ankle torque is much lower than OLASAT's",
                    "The exerted torque by OLASAT in case 1 is much lower than case 2."},
      [F_SUST1] =
          {"6.1", "the motion is sustained through the stance in both cases",
           "These results indicate that the biped can sustain the motion during the stance phase in both cases."},
      [F_KE0] =
          {"6.1", "the kinetic energy before heel strike is 1.125 J",
           "Using those initial conditions, the total kinetic energy of the biped before the heel-strike is equal to "
           "1.125 [J]."},
      [F_VZ] =
          {"6.1", "Fig. 15d: the body COM's vertical velocity falls gradually during the collision phase",
           "Fig. 15d shows that the vertical component of the velocity of the body's COM is gradually decreased during "
           "the collision phase which can reduce the energy loss at the FTD as discussed in Section 4."},
      [F_SUSTAINED] = {"6.2", "Fig. 17: the motion is sustained in all five steps in every case",
                       "It also demonstrates that the motion of the biped is sustained in all steps for all cases."},
      [F_PERIOD] =
          {"6.2", "Fig. 17: the single spring's step period grows step by step",
           "For the case of a single spring, it shows how stepping forward increases the period of each walking "
           "step."},
      [F_STEP1] =
          {"6.2", "single spring: 8 % of the kinetic energy lost per step, dkappa5 = 0.0892",
           "On average, for the single spring with the bests stiffness, 8% of the kinetic energy of the biped is "
           "dissipated in each step and  $\\Delta \\kappa_5 = 0.0892$ ."},
      [F_FLAT] = {"6.2", "fixed OLASAT: step period and COM speed change insignificantly against the single spring's",
                  "For the case of OLASAT the changes in the step period and velocity of the COM of the body are "
                  "insignificant as compared with those for the case of the single spring."},
      [F_STEP2] =
          {"6.2", "fixed OLASAT: 0.5 % of the kinetic energy lost per step, dkappa5 = 0.0527",
           "On average in this case, 0.5% of the kinetic energy of the biped is dissipated in each walking step when  "
           "$\\Delta \\kappa_5 = 0.0527$ ."},
      [F_DKORDER] =
          {"6.2", "OLASAT improves the energetics: dkappa5 below the single spring's",
           "These results show how the OLASAT, with ability of proper adjustment of the stiffness, significantly "
           "improves the energetics of the biped and makes it more efficient."},
      [F_CTRLJUMP] = {"6.2", "the controller's velocity change at foot-touch-down is below both others'",
                      "As shown in Fig. 17, the sudden change in the velocity of the COM of the body is significantly "
                      "reduced with compare to both the single spring and fixed stiffness."},
      [F_CONTROLLER] =
          {"6.2", "the offset controller (eq. 26-29) loses the least: dkappa = 0.052 against cases 1 and 2",
           "The energy loss is also significantly reduced,  $\\Delta \\kappa = 0.052$ , compared to case 1 and "
           "2."},
      [F_STEPRATIO] =
          {"7", "over five steps the loss per step falls from 8 % (single spring) to 0.5 % (OLASAT)",
           "On average, the kinetic energy loss during multiple walking steps is reduced from 8% to 0.5% in each "
           "walking step."},
      [F_CTRLOK] =
          {"7", "the automated stiffness adjustment reduces the energy loss",
           "Simulation results illustrated that the automated stiffness adjustment controller can successfully "
           "reduce the energy loss during the stance phase."},
  };
  for (int k = 0; k < NF; k++) {
    fd[k].section = kF[k].section;
    fd[k].text = kF[k].text;
    fd[k].quote = kF[k].quote;
    fd[k].model =
        "step-transition loss f = 0: the seed publishes none (its model has no swing leg); f swept as sensitivity";
  }
#define D(k, ...) snprintf(fd[k].detail, sizeof fd[k].detail, __VA_ARGS__)
  D(F_FTD,
    "case 1 %.2f %%, case 2 %.2f %% (ratio %.3f; seed 0.05; criterion: under a tenth); one stance, no transition",
    100 * g0->ftd_loss[0], 100 * g0->ftd_loss[1], g0->ftd_loss[1] / g0->ftd_loss[0]);
  D(F_JUMP, "%.4f vs %.4f m/s (criterion: under a fifth)", g0->jump[0], g0->jump[1]);
  D(F_VFINAL, "%.4f vs %.4f m/s", g0->v_final[1], g0->v_final[0]);
  D(F_TORQUE, "peak tau/(m2 g l2): single spring %.4f, OLASAT %.4f (criterion: under half)", g0->s[0].tau_peak,
    g0->s[1].tau_peak);
  D(F_SUST1, "single step: single spring %s, OLASAT %s", g0->s[0].sustained ? "sustained" : "falls back",
    g0->s[1].sustained ? "sustained" : "falls back");
  D(F_KE0,
    "sprung %.4f J: the whole biped, foot (beta m2) included, at V0; the body alone, m2 V0^2 / 2, is 1.125 J "
    "(criterion: within %.0f %%)",
    g0->w[0].ke0, 100 * kMagTol);
  D(F_SUSTAINED, "f = 0: single spring %s, fixed OLASAT %s, controller %s", g0->fell[0] ? "falls back" : "sustained",
    g0->fell[1] ? "falls back" : "sustained", g0->fell[2] ? "falls back" : "sustained");
  D(F_PERIOD, "%.3f, %.3f, %.3f, %.3f, %.3f s", g0->w[0].step[0].t_end, g0->w[0].step[1].t_end, g0->w[0].step[2].t_end,
    g0->w[0].step[3].t_end, g0->w[0].step[4].t_end);
  D(F_STEP1,
    "energy lost per step %.2f %% (COM speed %.2f %%), dkappa5 %.4f (criterion: both within %.0f %% of 8 %% and "
    "0.0892; read as COM speed the 8 %% is met)",
    100 * g0->w[0].mean_step_loss, 100 * g0->w[0].mean_speed_loss, dk5(g0, 0), 100 * kMagTol);
  D(F_FLAT,
    "step 1 -> 5: OLASAT %.4f -> %.4f s, single spring %.3f -> %.3f s; COM speed lost per step %.2f vs %.2f %% "
    "(criterion: under a tenth of the single spring's change in both)",
    g0->w[1].step[0].t_end, g0->w[1].step[4].t_end, g0->w[0].step[0].t_end, g0->w[0].step[4].t_end,
    100 * g0->w[1].mean_speed_loss, 100 * g0->w[0].mean_speed_loss);
  D(F_STEP2,
    "energy lost per step %.2f %% (COM speed %.2f %%), dkappa5 %.4f (criterion: both within %.0f %% of 0.5 %% and "
    "0.0527); the seed's values are met at f = %.1f %% (dkappa5)",
    100 * g0->w[1].mean_step_loss, 100 * g0->w[1].mean_speed_loss, dk5(g0, 1), 100 * kMagTol, 100 * f_match[1]);
  D(F_DKORDER, "dkappa5 single spring %.4f, fixed OLASAT %.4f", dk5(g0, 0), dk5(g0, 1));
  D(F_CTRLJUMP,
    "kinetic energy lost at foot-touch-down, mean over the steps: controller %.2f %%, fixed OLASAT %.2f %%, "
    "single spring %.2f %%",
    100 * g0->w[2].mean_ftd_loss, 100 * g0->w[1].mean_ftd_loss, 100 * g0->w[0].mean_ftd_loss);
  D(F_CONTROLLER,
    "controller %.4f, fixed OLASAT %.4f, single spring %.4f (a/R of steps 2-5: %.2f .. %.2f deg; criterion: "
    "the least and within %.0f %% of 0.052); the seed's value is met at f = %.1f %%",
    dk5(g0, 2), dk5(g0, 1), dk5(g0, 0), g0->w[2].step[1].a_over_R / DEG, g0->w[2].step[4].a_over_R / DEG, 100 * kMagTol,
    100 * f_match[2]);
  D(F_STEPRATIO,
    "energy lost per step: OLASAT %.2f %%, single spring %.2f %% (criterion: under a fifth; COM speed %.2f vs "
    "%.2f %%)",
    100 * g0->w[1].mean_step_loss, 100 * g0->w[0].mean_step_loss, 100 * g0->w[1].mean_speed_loss,
    100 * g0->w[0].mean_speed_loss);
  D(F_CTRLOK, "dkappa5 controller %.4f, single spring %.4f", dk5(g0, 2), dk5(g0, 0));
  {
    // Fig. 15d: the body COM's downward speed over the collision phase (heel strike to foot-touch-
    // down) in case 2, whose lower FTD loss the sentence explains; case 1 is reported
    double vz0[2], vz1[2], lo[2];
    for (int c = 0; c < 2; c++) {
      vz0[c] = vz1[c] = lo[c] = NAN;
      for (int i = 0; i < r1[c].n; i++) {
        if (r1[c].s[i].phase != SPR_OLASAT_COLLISION) continue;
        if (isnan(vz0[c])) vz0[c] = r1[c].s[i].vbz;
        vz1[c] = r1[c].s[i].vbz;
        lo[c] = isnan(lo[c]) ? vz1[c] : fmin(lo[c], vz1[c]);
      }
    }
    fd[F_VZ].status = finding_status(fmax(-vz1[1], 0) < fmax(-vz0[1], 0));
    D(F_VZ,
      "vertical velocity of the body COM, heel strike -> fastest down -> foot-touch-down: OLASAT %.3f -> %.3f -> %.3f "
      "m/s, "
      "single spring %.3f -> %.3f -> %.3f m/s (criterion: OLASAT's downward speed at FTD below its heel-strike value); "
      "one stance, no transition",
      vz0[1], lo[1], vz1[1], vz0[0], lo[0], vz1[0]);
  }
#undef D
  for (int k = 0; k < NF; k++)
    if (k != F_VZ) literal_status(&fd[k], grid, k);
  finding_print_all(stdout, "seed 000's findings in sprung's model (the literal model: no step-transition loss)", fd,
                    NF);
  putchar('\n');
  // the published numbers against sprung's (nothing was fitted to them)
  const Compared cmp[] = {
      {"6.1", BASIS_PREDICTED, 20, 100 * g0->ftd_loss[0]},
      {"6.1", BASIS_PREDICTED, 1, 100 * g0->ftd_loss[1]},
      {"6.1", BASIS_PREDICTED, 0.15, g0->jump[0]},
      {"6.1", BASIS_PREDICTED, 0.01, g0->jump[1]},
      {"6.1", BASIS_PREDICTED, kSeedKe0, g0->w[0].ke0},
      {"6.2", BASIS_PREDICTED, 8, 100 * g0->w[0].mean_step_loss},
      {"6.2", BASIS_PREDICTED, 0.5, 100 * g0->w[1].mean_step_loss},
      {"6.2", BASIS_PREDICTED, kSeedDk[0], dk5(g0, 0)},
      {"6.2", BASIS_PREDICTED, kSeedDk[1], dk5(g0, 1)},
      {"6.2", BASIS_PREDICTED, kSeedDk[2], dk5(g0, 2)},
  };
  const int ncmp = (int)(sizeof cmp / sizeof cmp[0]);
  static const char* const kFit0 =
      "none: no parameter was fitted to the seed's results (Table 2's parameters, a/R = 6 deg "
      "and the initial conditions are the seed's; losses per step in the kinetic-energy reading)";
  compared_print(stdout, "seed 000: |sprung - seed| / seed of its published numbers (literal model, f = 0)", kFit0, cmp,
                 ncmp);
  putchar('\n');

  // ---- files
  char path[1024];
  FILE* f = cli_open_out(path, sizeof path, dir, "seed000_single_step.csv");
  if (f) {
    fprintf(f, "case,t,theta1,theta2,theta1_dot,theta2_dot,xb,zb,vbx,vbz,vb,kappa,tau,deflection,engaged,phase\n");
    for (int c = 0; c < 2; c++)
      for (int i = 0; i < r1[c].n; i++) {
        const sprOlasatSample* q = &r1[c].s[i];
        fprintf(f, "%d,%.6f,%.8f,%.8f,%.8f,%.8f,%.8f,%.8f,%.8f,%.8f,%.8f,%.8f,%.8f,%.8f,%d,%d\n", c + 1, q->t,
                q->theta1, q->theta2, q->theta1_dot, q->theta2_dot, q->xb, q->zb, q->vbx, q->vbz, q->vb, q->kappa,
                q->tau, q->deflection, q->engaged, q->phase);
      }
    if (cli_close_out(f, path)) rc = CLI_FAIL;
  } else
    rc = CLI_FAIL;
  f = cli_open_out(path, sizeof path, dir, "seed000_five_steps.csv");
  if (f) {
    fprintf(f, "case,step,t,vb,kappa,tau\n");
    for (int c = 0; c < 3; c++)
      for (int i = 0; i < r5[c].n; i++)
        fprintf(f, "%s,%d,%.6f,%.8f,%.8f,%.8f\n", cname[c], r5[c].step_of[i], r5[c].s[i].t, r5[c].s[i].vb,
                r5[c].s[i].kappa, r5[c].s[i].tau);
    if (cli_close_out(f, path)) rc = CLI_FAIL;
  } else
    rc = CLI_FAIL;
  f = cli_open_out(path, sizeof path, dir, "seed000.json");
  if (f) {
    // numbers at the tables' precision (6 significant digits), f_match in full
    cJSON* js = cJSON_CreateObject();
    sj_add_str(js, "study", "seed000");
    sj_add_str(js, "backend", spr_backend_name(p.backend));
    cJSON* single = sj_add_obj(js, "single_step");
    for (int c = 0; c < 2; c++) {
      char key[16];
      snprintf(key, sizeof key, "case%d", c + 1);
      cJSON* o = sj_add_obj(single, key);
      sj_add_num_digits(o, "ke_hs_before", s[c].ke_hs_before, 6);
      sj_add_num_digits(o, "ke_hs_after", s[c].ke_hs_after, 6);
      sj_add_num_digits(o, "ke_ftd_before", s[c].ke_ftd_before, 6);
      sj_add_num_digits(o, "ke_ftd_after", s[c].ke_ftd_after, 6);
      cJSON* l = sj_add_obj(o, "ftd_loss_pct");
      sj_add_num_digits(l, "sprung", loss[c], 6);
      sj_add_num_digits(l, "seed", c ? 1.0 : 20.0, 6);
      cJSON* jv = sj_add_obj(o, "ftd_velocity_jump");
      sj_add_num_digits(jv, "sprung", jump[c], 6);
      sj_add_num_digits(jv, "seed", c ? 0.01 : 0.15, 6);
      sj_add_num_digits(o, "t_ftd", s[c].t_ftd, 6);
      sj_add_num_digits(o, "t_md", s[c].t_md, 6);
      sj_add_num_digits(o, "t_end", s[c].t_end, 6);
      sj_add_num_digits(o, "t_A", isnan(s[c].t_A) ? -1 : s[c].t_A, 6);
      sj_add_num_digits(o, "t_D", isnan(s[c].t_D) ? -1 : s[c].t_D, 6);
      sj_add_num_digits(o, "t_E", isnan(s[c].t_E) ? -1 : s[c].t_E, 6);
      sj_add_num_digits(o, "tau_peak", s[c].tau_peak, 6);
      sj_add_num_digits(o, "toe_fz_min", s[c].toe_fz_min, 6);
    }
    cJSON* five = sj_add_obj(js, "five_steps");
    for (int c = 0; c < 3; c++) {
      cJSON* o = sj_add_obj(five, cname[c]);
      cJSON* dk = sj_add_obj(o, "dkappa5");
      sj_add_num_digits(dk, "sprung", w[c].dkappa[4], 6);
      sj_add_num_digits(dk, "seed", kSeedDk[c], 6);
      sj_add_num_digits(o, "mean_ftd_loss_pct", 100 * w[c].mean_ftd_loss, 6);
      sj_add_num_digits(o, "mean_step_loss_pct", 100 * w[c].mean_step_loss, 6);
      sj_add_num_digits(o, "mean_speed_loss_pct", 100 * w[c].mean_speed_loss, 6);
      cJSON* ar = sj_add_arr(o, "a_over_R_deg");
      for (int n = 0; n < w[c].nsteps; n++)
        sj_add_num_digits(ar, NULL, isinf(w[c].step[n].a_over_R) ? -1 : w[c].step[n].a_over_R / DEG, 6);
    }
    sj_add_num_digits(js, "transition_loss", p.transition_loss, 6);
    // the seed's 8 % / 0.5 % per step: both readings, and which one the seed's numbers match
    cJSON* ps = sj_add_obj(js, "per_step_loss");
    cJSON* sp = sj_add_obj(ps, "seed_pct");
    sj_add_int(sp, "single spring", 8);
    sj_add_num_digits(sp, "fixed OLASAT", 0.5, 6);
    cJSON* se = sj_add_obj(ps, "seed_as_speed_is_energy_pct");
    sj_add_num_digits(se, "single spring", 100 * e_of_speed[0], 6);
    sj_add_num_digits(se, "fixed OLASAT", 100 * e_of_speed[1], 6);
    cJSON* ep = sj_add_obj(ps, "energy_pct");
    for (int c = 0; c < 3; c++) sj_add_num_digits(ep, cname[c], 100 * w[c].mean_step_loss, 6);
    cJSON* vp = sj_add_obj(ps, "speed_pct");
    for (int c = 0; c < 3; c++) sj_add_num_digits(vp, cname[c], 100 * w[c].mean_speed_loss, 6);
    sj_add_str(ps, "seed_matches", reading);
    // the seed's own arithmetic: the loss outside the stance its dkappa5 values imply
    cJSON* im = sj_add_obj(js, "dkappa5_implied");
    sj_add_num_digits(im, "kappa0", kappa0, 6);
    cJSON* kp = sj_add_arr(im, "kept_per_step_pct");
    for (int c = 0; c < 3; c++) sj_add_num_digits(kp, NULL, 100 * kept[c], 6);
    const double* const reads[3] = {x_energy, x_speed, x_speed4};
    static const char* const read_key[3] = {"transition_loss_pct_energy_reading", "transition_loss_pct_speed_reading",
                                            "transition_loss_pct_speed_reading_4_transitions"};
    for (int r = 0; r < 3; r++) {
      cJSON* ra = sj_add_arr(im, read_key[r]);
      for (int c = 0; c < 2; c++) sj_add_num_digits(ra, NULL, 100 * reads[r][c], 6);
    }
    cJSON* sens = sj_add_arr(js, "transition_loss_sensitivity");
    for (int i = 0; i < NGRID; i++) {
      const Set* g = &grid[i];
      cJSON* o = sj_add_obj(sens, NULL);
      sj_add_num_digits(o, "f", g->f, 6);
      cJSON* a1 = sj_add_arr(o, "mean_ftd_loss_pct");
      cJSON* a2 = sj_add_arr(o, "dkappa5");
      cJSON* a3 = sj_add_arr(o, "step_energy_loss_pct");
      cJSON* a4 = sj_add_arr(o, "step_speed_loss_pct");
      for (int c = 0; c < 3; c++) {
        sj_add_num_digits(a1, NULL, 100 * g->w[c].mean_ftd_loss, 6);
        sj_add_num_digits(a2, NULL, dk5(g, c), 6);
        sj_add_num_digits(a3, NULL, 100 * g->w[c].mean_step_loss, 6);
        sj_add_num_digits(a4, NULL, 100 * g->w[c].mean_speed_loss, 6);
      }
    }
    sj_add_nums(js, "transition_loss_matching_dkappa5", f_match, 3);
    sj_add(js, "findings", finding_tree(fd, NF));
    finding_counts_add(js, fd, NF);
    compared_add(js, kFit0, cmp, ncmp);
    if (study_write_json(f, path, js)) rc = CLI_FAIL;
    cJSON_Delete(js);
  } else
    rc = CLI_FAIL;

  // ---- Fig. 15: angles, COM speed, kappa, COM path with velocity vectors in the collision phase
  double *t[2], *th1[2], *th2[2], *vb[2], *ka[2], *tau[2], *xb[2], *zb[2];
  for (int c = 0; c < 2; c++) {
    t[c] = COL(&r1[c], t, 1);
    th1[c] = COL(&r1[c], theta1, 1 / DEG);
    th2[c] = COL(&r1[c], theta2, 1 / DEG);
    vb[c] = COL(&r1[c], vb, 1);
    ka[c] = COL(&r1[c], kappa, 1);
    tau[c] = COL(&r1[c], tau, 1);
    xb[c] = COL(&r1[c], xb, 1);
    zb[c] = COL(&r1[c], zb, 1);
    // the path up to foot-touch-down only
    for (int i = 0; i < r1[c].n; i++)
      if (r1[c].s[i].phase != SPR_OLASAT_COLLISION || r1[c].s[i].t > s[c].t_ftd + 1e-12) xb[c][i] = zb[c][i] = NAN;
  }
  // velocity vectors (0.02 s of travel) at eight instants of case 2's collision phase
  double ax[32], az[32];
  int na = 0, ncol = 0;
  for (int i = 0; i < r1[1].n; i++) ncol += r1[1].s[i].phase == SPR_OLASAT_COLLISION && r1[1].s[i].t <= s[1].t_ftd;
  for (int i = 0, k = 0; i < r1[1].n && na < 30; i++) {
    const sprOlasatSample* q = &r1[1].s[i];
    if (q->phase != SPR_OLASAT_COLLISION || q->t > s[1].t_ftd || k++ % (ncol / 8 + 1)) continue;
    ax[na] = q->xb;
    az[na++] = q->zb;
    ax[na] = q->xb + 0.02 * q->vbx;
    az[na++] = q->zb + 0.02 * q->vbz;
    ax[na] = az[na] = NAN;
    na++;
  }
  sprSeries a15[4] = {{"case 1 theta1", t[0], th1[0], r1[0].n, 0, 1},
                      {"case 1 theta2 - 90", t[0], th2[0], r1[0].n, 1, 1},
                      {"case 2 theta1", t[1], th1[1], r1[1].n, 0, 2},
                      {"case 2 theta2 - 90", t[1], th2[1], r1[1].n, 1, 2}};
  for (int c = 0; c < 2; c++)
    for (int i = 0; i < r1[c].n; i++) th2[c][i] -= 90;
  sprSeries b15[2] = {{"case 1: spring 1", t[0], vb[0], r1[0].n, 0, 1}, {"case 2: OLASAT", t[1], vb[1], r1[1].n, 0, 2}};
  sprSeries c15[2] = {{"case 1", t[0], ka[0], r1[0].n, 0, 1}, {"case 2", t[1], ka[1], r1[1].n, 0, 2}};
  sprSeries d15[3] = {{"case 1 body COM", xb[0], zb[0], r1[0].n, 0, 1},
                      {"case 2 body COM", xb[1], zb[1], r1[1].n, 0, 2},
                      {"case 2 v x 0.02 s", ax, az, na, 1, 3}};
  sprPanel f15[4] = {{"(a) joint angles (theta2 shown as theta2 - 90 deg)", "t [s]", "angle [deg]", a15, 4},
                     {"(b) speed of the body COM", "t [s]", "|v| [m/s]", b15, 2},
                     {"(c) dimensionless kinetic energy kappa = KE / (m2 g l2)", "t [s]", "kappa", c15, 2},
                     {"(d) body COM relative to the heel in the collision phase", "x [m]", "z [m]", d15, 3}};
  snprintf(path, sizeof path, "%s/fig15_single_step.svg", dir);
  if (cli_study_figure(path, "seed 000 Fig. 15: one stance, single spring vs OLASAT", f15, 4) != SPR_OK)
    rc = CLI_FAIL; // it said why
  // ---- Fig. 16: ankle torque with the engagement points
  double tx[2][32], ty[2][32];
  const double pts1[2] = {s[0].t_ftd, s[0].t_E}, pts2[4] = {s[1].t_A, s[1].t_ftd, s[1].t_D, s[1].t_E};
  int nt1 = ticks(&r1[0], pts1, 2, tx[0], ty[0]), nt2 = ticks(&r1[1], pts2, 4, tx[1], ty[1]);
  sprSeries s16[4] = {{"case 1: spring 1", t[0], tau[0], r1[0].n, 0, 1},
                      {"case 2: OLASAT", t[1], tau[1], r1[1].n, 0, 2},
                      {"case 1: B, F", tx[0], ty[0], nt1, 1, 1},
                      {"case 2: A, C, D, E", tx[1], ty[1], nt2, 1, 2}};
  sprPanel f16 = {"OLASAT ankle torque / (m2 g l2); ticks: B, C foot-touch-down, A/D spring 2 on/off, E, F unloaded",
                  "t [s]", "tau_ankle", s16, 4};
  snprintf(path, sizeof path, "%s/fig16_ankle_torque.svg", dir);
  if (cli_study_figure(path, "seed 000 Fig. 16: dimensionless OLASAT torque", &f16, 1) != SPR_OK)
    rc = CLI_FAIL; // it said why
  // ---- Fig. 17: COM speed over five steps
  double *t5[3], *v5[3];
  for (int c = 0; c < 3; c++) {
    t5[c] = COL(&r5[c], t, 1);
    v5[c] = COL(&r5[c], vb, 1);
    for (int i = 1; i < r5[c].n; i++) // break the line at each reset
      if (r5[c].step_of[i] != r5[c].step_of[i - 1]) v5[c][i - 1] = NAN;
  }
  sprSeries s17[3] = {{"single spring", t5[0], v5[0], r5[0].n, 0, 1},
                      {"OLASAT 6 deg", t5[1], v5[1], r5[1].n, 0, 2},
                      {"controller", t5[2], v5[2], r5[2].n, 1, 3}};
  sprPanel f17 = {"speed of the body COM over five stances", "t [s]", "|v| [m/s]", s17, 3};
  snprintf(path, sizeof path, "%s/fig17_five_steps.svg", dir);
  if (cli_study_figure(path, "seed 000 Fig. 17: five consecutive steps", &f17, 1) != SPR_OK)
    rc = CLI_FAIL; // it said why
  for (int c = 0; c < 2; c++) {
    free(t[c]);
    free(th1[c]);
    free(th2[c]);
    free(vb[c]);
    free(ka[c]);
    free(tau[c]);
    free(xb[c]);
    free(zb[c]);
    rec_free(&r1[c]);
  }
  for (int c = 0; c < 3; c++) {
    free(t5[c]);
    free(v5[c]);
    rec_free(&r5[c]);
  }
  if (rc == CLI_OK) // each failure has named its file
    printf("wrote %s/seed000_single_step.csv, seed000_five_steps.csv, seed000.json and fig15..fig17 (SVG) in %.2f s\n",
           dir, cli_wall_seconds() - t0);
  return rc;
}
