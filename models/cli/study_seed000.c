/* sprung — cli/study_seed000.c: `sprung study seed000` reruns seed 000 sec. 6 (the OLASAT
 * stance-phase biped): the single step of Fig. 15-16 (spring 1 alone against OLASAT with a/R =
 * 6 deg) and the five steps of Fig. 17 (single spring, fixed OLASAT, stiffness-adjustment
 * controller), with the seed's values and sprung's side by side, CSV/JSON and SVG figures. */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "models_cli.h"
#include "record.h"
#include "sprung/models/plot.h"
#include "sprung/models/walkers.h"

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

int study_seed000(int argc, char** argv) {
  const char* dir = "study-seed000";
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--out")) {
      if (!(dir = cli_arg(argc, argv, &i))) return CLI_USAGE;
    } else {
      cli_error("unknown option '%s' for study seed000 (see `sprung study --help`)", argv[i]);
      return CLI_USAGE;
    }
  }
  if (mkdir(dir, 0777) != 0 && access(dir, W_OK) != 0) {
    cli_error("cannot create or write the output folder '%s'", dir);
    return CLI_FAIL;
  }
  double t0 = cli_wall_seconds();
  char err[512];
  const sprOlasatBipedParams p = spr_olasat_biped_default();
  const double W = p.m2 * p.g * p.l2;
  printf("seed 000: OLASAT in the stance phase of bipedal walking (sec. 3-6), re-run by sprung %s\n\n", SPRUNG_VERSION_STRING);
  printf("model (Fig. 13, Table 2): m2 = %g kg, l2 = %g m, beta %g, psi %g, zeta %g, varsigma %g, eta %g, nu %g;\n"
         "pulley R = %g m (only K1 R^2 = %.4g N m/rad enters), foot %g m heel to toe; heel strike at theta1 = %g deg,\n"
         "theta2 = %g deg, V0 = %g m/s along -%g deg; RK4, dt %g s; impacts and phase changes at located events.\n\n",
         p.m2, p.l2, p.beta, p.psi, p.zeta, p.varsigma, p.eta, p.nu, p.R, p.varsigma * W, p.foot_length, p.theta1_hs / DEG,
         p.theta2_hs / DEG, p.V0, p.phi0 / DEG, p.dt);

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
  printf("  Fig. 16 points [s]: case 1 B (foot-touch-down) %.4f, F (end of rebound, tendon unloads) %.4f;\n"
         "                     case 2 A (spring 2 engages) %.4f, C (foot-touch-down) %.4f, D (spring 2 lets go) %.4f,\n"
         "                     E (end of rebound) %.4f; midstance %.4f / %.4f, step ends %.4f / %.4f\n",
         s[0].t_ftd, s[0].t_E, s[1].t_A, s[1].t_ftd, s[1].t_D, s[1].t_E, s[0].t_md, s[1].t_md, s[0].t_end, s[1].t_end);
  printf("  bilateral pins (the seed keeps the foot on the ground): least normal force heel %.3f / %.3f N, toe %.3f / %.3f N\n"
         "  (a negative toe force means the ground holds the toe down during the rebound); drift %.1e m, ledger %.1e J\n\n",
         s[0].heel_fz_min, s[1].heel_fz_min, s[0].toe_fz_min, s[1].toe_fz_min, fmax(s[0].drift, s[1].drift),
         fmax(fabs(s[0].ledger), fabs(s[1].ledger)));

  // ---- five steps, Fig. 17
  sprOlasatWalk w[3];
  Rec r5[3];
  memset(r5, 0, sizeof r5);
  static const char* const cname[3] = {"single spring", "fixed OLASAT", "controller"};
  static const double seed_dk[3] = {0.0892, 0.0527, 0.052};
  static const char* const seed_loss[3] = {"8", "0.5", "-"};
  int rc = CLI_OK;
  for (int c = 0; c < 3; c++)
    if (spr_olasat_biped_walk(&p, (sprOlasatCase)c, 5, rec_hook, &r5[c], &w[c], err, sizeof err) != SPR_OK) {
      cli_error("five steps, %s: %s", cname[c], err);
      rc = CLI_FAIL;
    }
  printf("five steps (sec. 6.2); reset between steps: the heel-strike configuration, the whole biped moving at the\n"
         "body's final velocity (the new foot is given it: +%.4f J per step; the configuration change: %+.5f J)\n",
         w[0].reset_ke, w[0].reset_pe);
  printf("  %-16s %9s %9s   %-34s %s\n", "", "seed", "sprung", "mean loss per step, % (seed)", "a/R per step, deg");
  for (int c = 0; c < 3; c++) {
    printf("  %-16s %9.4f %9.4f   FTD %5.2f, whole step %5.2f (%s)     ", cname[c], seed_dk[c], w[c].dkappa[w[c].nsteps - 1],
           100 * w[c].mean_ftd_loss, 100 * w[c].mean_step_loss, seed_loss[c]);
    for (int n = 0; n < w[c].nsteps; n++) printf(isinf(w[c].step[n].a_over_R) ? " -" : " %.2f", w[c].step[n].a_over_R / DEG);
    putchar('\n');
  }
  printf("  (dkappa5 = (kinetic energy before the first heel strike - at the end of step 5) / (m2 g l2))\n");
  printf("  step periods [s]:");
  for (int c = 0; c < 3; c++) {
    printf("  %s", cname[c]);
    for (int n = 0; n < w[c].nsteps; n++) printf(" %.3f", w[c].step[n].t_end);
  }
  printf("\n\n");

  // ---- files
  char path[1024];
  FILE* f = cli_open_out(path, sizeof path, dir, "seed000_single_step.csv");
  if (f) {
    fprintf(f, "case,t,theta1,theta2,theta1_dot,theta2_dot,xb,zb,vbx,vbz,vb,kappa,tau,deflection,engaged,phase\n");
    for (int c = 0; c < 2; c++)
      for (int i = 0; i < r1[c].n; i++) {
        const sprOlasatSample* q = &r1[c].s[i];
        fprintf(f, "%d,%.6f,%.8f,%.8f,%.8f,%.8f,%.8f,%.8f,%.8f,%.8f,%.8f,%.8f,%.8f,%.8f,%d,%d\n", c + 1, q->t, q->theta1,
                q->theta2, q->theta1_dot, q->theta2_dot, q->xb, q->zb, q->vbx, q->vbz, q->vb, q->kappa, q->tau,
                q->deflection, q->engaged, q->phase);
      }
    if (cli_close_out(f, path)) rc = CLI_FAIL;
  } else rc = CLI_FAIL;
  f = cli_open_out(path, sizeof path, dir, "seed000_five_steps.csv");
  if (f) {
    fprintf(f, "case,step,t,vb,kappa,tau\n");
    for (int c = 0; c < 3; c++)
      for (int i = 0; i < r5[c].n; i++)
        fprintf(f, "%s,%d,%.6f,%.8f,%.8f,%.8f\n", cname[c], r5[c].step_of[i], r5[c].s[i].t, r5[c].s[i].vb, r5[c].s[i].kappa,
                r5[c].s[i].tau);
    if (cli_close_out(f, path)) rc = CLI_FAIL;
  } else rc = CLI_FAIL;
  f = cli_open_out(path, sizeof path, dir, "seed000.json");
  if (f) {
    fprintf(f, "{\"study\":\"seed000\",\"single_step\":{");
    for (int c = 0; c < 2; c++)
      fprintf(f, "%s\"case%d\":{\"ke_hs_before\":%.6g,\"ke_hs_after\":%.6g,\"ke_ftd_before\":%.6g,\"ke_ftd_after\":%.6g,"
                 "\"ftd_loss_pct\":{\"sprung\":%.6g,\"seed\":%g},\"ftd_velocity_jump\":{\"sprung\":%.6g,\"seed\":%g},"
                 "\"t_ftd\":%.6g,\"t_md\":%.6g,\"t_end\":%.6g,\"t_A\":%.6g,\"t_D\":%.6g,\"t_E\":%.6g,\"tau_peak\":%.6g,"
                 "\"toe_fz_min\":%.6g}",
              c ? "," : "", c + 1, s[c].ke_hs_before, s[c].ke_hs_after, s[c].ke_ftd_before, s[c].ke_ftd_after, loss[c],
              c ? 1.0 : 20.0, jump[c], c ? 0.01 : 0.15, s[c].t_ftd, s[c].t_md, s[c].t_end, isnan(s[c].t_A) ? -1 : s[c].t_A,
              isnan(s[c].t_D) ? -1 : s[c].t_D, isnan(s[c].t_E) ? -1 : s[c].t_E, s[c].tau_peak, s[c].toe_fz_min);
    fprintf(f, "},\"five_steps\":{");
    for (int c = 0; c < 3; c++) {
      fprintf(f, "%s\"%s\":{\"dkappa5\":{\"sprung\":%.6g,\"seed\":%g},\"mean_ftd_loss_pct\":%.6g,\"mean_step_loss_pct\":%.6g,"
                 "\"a_over_R_deg\":[",
              c ? "," : "", cname[c], w[c].dkappa[w[c].nsteps - 1], seed_dk[c], 100 * w[c].mean_ftd_loss,
              100 * w[c].mean_step_loss);
      for (int n = 0; n < w[c].nsteps; n++) fprintf(f, "%s%.6g", n ? "," : "", isinf(w[c].step[n].a_over_R) ? -1 : w[c].step[n].a_over_R / DEG);
      fprintf(f, "]}");
    }
    fprintf(f, "}}\n");
    if (cli_close_out(f, path)) rc = CLI_FAIL;
  } else rc = CLI_FAIL;

  // ---- Fig. 15: angles, COM speed, kappa, COM path with velocity vectors in the collision phase
  double* t[2], *th1[2], *th2[2], *vb[2], *ka[2], *tau[2], *xb[2], *zb[2];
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
  sprSeries a15[4] = {{"case 1 theta1", t[0], th1[0], r1[0].n, 0, 1}, {"case 1 theta2 - 90", t[0], th2[0], r1[0].n, 1, 1},
                      {"case 2 theta1", t[1], th1[1], r1[1].n, 0, 2}, {"case 2 theta2 - 90", t[1], th2[1], r1[1].n, 1, 2}};
  for (int c = 0; c < 2; c++)
    for (int i = 0; i < r1[c].n; i++) th2[c][i] -= 90;
  sprSeries b15[2] = {{"case 1: spring 1", t[0], vb[0], r1[0].n, 0, 1}, {"case 2: OLASAT", t[1], vb[1], r1[1].n, 0, 2}};
  sprSeries c15[2] = {{"case 1", t[0], ka[0], r1[0].n, 0, 1}, {"case 2", t[1], ka[1], r1[1].n, 0, 2}};
  sprSeries d15[3] = {{"case 1 body COM", xb[0], zb[0], r1[0].n, 0, 1}, {"case 2 body COM", xb[1], zb[1], r1[1].n, 0, 2},
                      {"case 2 v x 0.02 s", ax, az, na, 1, 3}};
  sprPanel f15[4] = {{"(a) joint angles (theta2 shown as theta2 - 90 deg)", "t [s]", "angle [deg]", a15, 4},
                     {"(b) speed of the body COM", "t [s]", "|v| [m/s]", b15, 2},
                     {"(c) dimensionless kinetic energy kappa = KE / (m2 g l2)", "t [s]", "kappa", c15, 2},
                     {"(d) body COM relative to the heel in the collision phase", "x [m]", "z [m]", d15, 3}};
  snprintf(path, sizeof path, "%s/fig15_single_step.svg", dir);
  if (cli_study_figure(path, "seed 000 Fig. 15: one stance, single spring vs OLASAT", f15, 4) != SPR_OK) rc = CLI_FAIL; // it said why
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
  if (cli_study_figure(path, "seed 000 Fig. 16: dimensionless OLASAT torque", &f16, 1) != SPR_OK) rc = CLI_FAIL; // it said why
  // ---- Fig. 17: COM speed over five steps
  double* t5[3], *v5[3];
  for (int c = 0; c < 3; c++) {
    t5[c] = COL(&r5[c], t, 1);
    v5[c] = COL(&r5[c], vb, 1);
    for (int i = 1; i < r5[c].n; i++) // break the line at each reset
      if (r5[c].step_of[i] != r5[c].step_of[i - 1]) v5[c][i - 1] = NAN;
  }
  sprSeries s17[3] = {{"single spring", t5[0], v5[0], r5[0].n, 0, 1}, {"OLASAT 6 deg", t5[1], v5[1], r5[1].n, 0, 2},
                      {"controller", t5[2], v5[2], r5[2].n, 1, 3}};
  sprPanel f17 = {"speed of the body COM over five stances", "t [s]", "|v| [m/s]", s17, 3};
  snprintf(path, sizeof path, "%s/fig17_five_steps.svg", dir);
  if (cli_study_figure(path, "seed 000 Fig. 17: five consecutive steps", &f17, 1) != SPR_OK) rc = CLI_FAIL; // it said why
  for (int c = 0; c < 2; c++) {
    free(t[c]); free(th1[c]); free(th2[c]); free(vb[c]); free(ka[c]); free(tau[c]); free(xb[c]); free(zb[c]);
    rec_free(&r1[c]);
  }
  for (int c = 0; c < 3; c++) {
    free(t5[c]);
    free(v5[c]);
    rec_free(&r5[c]);
  }
  if (rc == CLI_OK) // each failure has named its file
    printf("wrote %s/seed000_single_step.csv, seed000_five_steps.csv, seed000.json and fig15..fig17 (SVG) in %.2f s\n", dir,
         cli_wall_seconds() - t0);
  return rc;
}
