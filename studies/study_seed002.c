/* sprung — studies/study_seed002.c: `sprung study seed002` reruns seed 002 (stiffness versus
 * quasi-stiffness): the impedance-controlled inverted pendulum with its three equilibrium
 * trajectories (Fig. 2) and the rocker-foot walker's periodic gait with the ankle torque-angle
 * curve (Fig. 5), the seed's values and sprung's side by side, CSV/JSON and SVG figures. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "finding.h"
#include "json_out.h"
#include "studies.h"
#include "study_db.h"
#include "record.h"
#include "sprung/analysis/plot.h"
#include "sprung/analysis/quasi.h"
#include "sprung/robots/walkers.h"

typedef struct {
  int n, cap;
  sprRockerSample* s;
} WRec;

static void wrec_hook(const sprRockerSample* s, void* user) {
  WRec* r = user;
  if (r->n == r->cap) {
    int cap = r->cap ? 2 * r->cap : 4096;
    sprRockerSample* ns = realloc(r->s, (size_t)cap * sizeof *ns);
    if (!ns) return;
    r->s = ns;
    r->cap = cap;
  }
  r->s[r->n++] = *s;
}

static const CliOpt kSeed002Opts[] = {{.kind = CLI_OPT_GROUP, .group = study_out_group}, {.name = NULL}};

const CliSpec study_seed002_spec = {
    .name = "study seed002",
    .usage = "usage: sprung study seed002 [--out DIR]",
    .opts = kSeed002Opts,
};

int study_seed002(int argc, char** argv) {
  StudyCommon args = {"study-seed002", 0, 0, SPR_BACKEND_BULLET};
  const int parsed = cli_parse(&study_seed002_spec, argc, argv, &args);
  if (parsed) return parsed == CLI_HELP_SHOWN ? CLI_OK : parsed;
  const char* dir = args.dir;
  if (mkdir(dir, 0777) != 0 && access(dir, W_OK) != 0) {
    cli_error("cannot create or write the output folder '%s'", dir);
    return CLI_FAIL;
  }
  double t0 = cli_wall_seconds();
  char err[512], path[1024];
  int rc = CLI_OK;
  const sprBackendType backend = (sprBackendType)args.backend;
  printf("seed 002: the difference between stiffness and quasi-stiffness, re-run by sprung %s (%s backend)\n\n",
         SPRUNG_VERSION_STRING, spr_backend_name(backend));

  // ---------------------------------------------------------------- pendulum (sec. II, Fig. 2)
  sprPendulumParams pp = spr_pendulum_default();
  pp.backend = backend;
  printf(
      "inverted pendulum (sec. II): %g kg point mass on %g m, impedance motor Kp = %g N m/rad/kg (Kd = %g), start %g "
      "rad\n"
      "at rest, %g s, RK4 dt %g s. Quasi-stiffness = -d tau / d theta of the motor torque tau on the pendulum\n"
      "(the slope of the reaction torque against the angle), per kg, by central differences along the run.\n",
      pp.mass, pp.length, pp.kp, pp.kd, pp.theta0, pp.duration, pp.dt);
  sprPendulumRun pr[3];
  memset(pr, 0, sizeof pr);
  for (int c = 0; c < 3; c++)
    if (spr_pendulum_run(&pp, (sprPendulumCase)(c + 1), &pr[c], err, sizeof err) != SPR_OK) {
      cli_error("pendulum case %d: %s", c + 1, err);
      for (int k = 0; k < c; k++) spr_pendulum_free(&pr[k]);
      return CLI_FAIL;
    }
  // case 3: where the sign changes
  double tc = NAN, neg_min = 0, neg_max = -INFINITY;
  for (int i = 0; i < pr[2].n; i++) {
    if (isnan(pr[2].kq[i])) continue;
    if (pr[2].kq[i] < 0) {
      neg_min = fmin(neg_min, pr[2].kq[i]);
      neg_max = fmax(neg_max, pr[2].kq[i]);
    } else if (isnan(tc)) {
      tc = pr[2].t[i];
    }
  }
  printf("  %-46s %-26s %s\n", "", "seed", "sprung");
  printf("  %-46s %-26s %.9f\n", "case 1 (theta_d = 0.17 rad): quasi-stiffness", "10 (= the stiffness)", pr[0].kq_min);
  printf("  %-46s %-26s %.9f .. %.9f\n", "", "", pr[0].kq_min, pr[0].kq_max);
  printf("  %-46s %-26s |tau| <= %.2e N m, |Kq| <= %.2e\n", "case 2 (passive trajectory): torque, Kq", "0, 0",
         pr[1].tau_max_abs, fmax(fabs(pr[1].kq_min), fabs(pr[1].kq_max)));
  printf("  %-46s %-26s %.0f .. %.2f until t = %.3f s,\n", "case 3 (0.35 rad, 0.5 Hz sine): quasi-stiffness",
         "-8580 .. -140, negative", neg_min, neg_max, tc);
  printf("  %-46s %-26s then positive up to %.3f at t = %.1f s\n", "", "", pr[2].kq_max, pp.duration);
  printf("  %-46s %-26s %.6f (all cases)\n", "mechanical stiffness the motor renders", "10", pr[0].stiffness);
  printf("  %-46s %-26s %.4f -> %.4f rad; theta_d %.4f -> %.4f rad\n", "case 3 angle over the run", "0.087 -> ~0.090",
         pr[2].theta[0], pr[2].theta[pr[2].n - 1], pr[2].theta_d[0], pr[2].theta_d[pr[2].n - 1]);
  printf(
      "  (case 3: Kq = Kp (1 - theta_d_dot / theta_dot) is negative while the equilibrium outpaces the pendulum;\n"
      "   with these parameters the pendulum catches up at t = %.3f s.)\n",
      tc);
  // ---- eq. 1: which reading, and what each gives in case 3
  // The printed eq. 1, I theta_dd = k_a (theta - theta_d) - W L sin(theta), has the controller
  // push away from theta_d and gravity restore; the text has an inverted pendulum whose
  // controller stiffness exceeds "the inherent small-angle destabilizing torque caused by
  // gravity", which only the opposite signs give. Both are integrated directly here
  sprPendulumRun er[2][3];
  memset(er, 0, sizeof er);
  for (int r = 0; r < 2; r++)
    for (int c = 0; c < 3; c++)
      if (spr_pendulum_eq1(&pp, (sprPendulumCase)(c + 1), (sprEq1Reading)r, &er[r][c], err, sizeof err) != SPR_OK) {
        cli_error("eq. 1, reading %d, case %d: %s", r, c + 1, err);
        for (int k = 0; k < 2 * 3; k++) spr_pendulum_free(&er[k / 3][k % 3]);
        for (int k = 0; k < 3; k++) spr_pendulum_free(&pr[k]);
        return CLI_FAIL;
      }
  double eq1_agree = 0; // the direct integration of the restoring reading against the engine run
  for (int c = 0; c < 3; c++)
    for (int i = 0; i < pr[c].n && i < er[0][c].n; i++)
      eq1_agree = fmax(eq1_agree, fabs(pr[c].theta[i] - er[0][c].theta[i]));
  typedef struct {
    double neg_min, neg_max, t_sign, th0, th1, thd1, kq_max;
    int neg, def;
    double w_t0, w_t1, w_th0, w_th1, w_thd1; // where the seed's range -8580 .. -140 is passed
  } Case3;
  Case3 c3[2];
  for (int r = 0; r < 2; r++) {
    const sprPendulumRun* q = &er[r][2];
    Case3* o = &c3[r];
    memset(o, 0, sizeof *o);
    o->neg_min = INFINITY;
    o->neg_max = -INFINITY;
    o->t_sign = o->w_t0 = o->w_t1 = NAN;
    o->kq_max = q->kq_max;
    for (int i = 0; i < q->n; i++) {
      if (isnan(q->kq[i])) continue;
      o->def++;
      if (q->kq[i] < 0) {
        o->neg++;
        o->neg_min = fmin(o->neg_min, q->kq[i]);
        o->neg_max = fmax(o->neg_max, q->kq[i]);
      } else if (isnan(o->t_sign) && o->neg) {
        o->t_sign = q->t[i];
      }
      if (q->kq[i] >= -8580 && q->kq[i] <= -140) {
        if (isnan(o->w_t0)) {
          o->w_t0 = q->t[i];
          o->w_th0 = q->theta[i];
        }
        o->w_t1 = q->t[i];
        o->w_th1 = q->theta[i];
        o->w_thd1 = q->theta_d[i];
      }
    }
    o->th0 = q->theta[0];
    o->th1 = q->theta[q->n - 1];
    o->thd1 = q->theta_d[q->n - 1];
  }
  static const char* const kReading[2] = {"restoring (used)", "as printed"};
  printf(
      "\n  eq. 1 as printed, I theta_dd = k_a (theta - theta_d) - W L sin(theta), makes the controller push the "
      "pendulum\n"
      "  away from theta_d and gravity pull it back. The text describes the opposite: an inverted pendulum whose "
      "controller\n"
      "  stiffness is \"greater than the inherent small-angle destabilizing torque caused by gravity\" (%g > %g N "
      "m/rad/kg).\n"
      "  The study uses that reading, I theta_dd = -k_a (theta - theta_d) + W L sin(theta) (the engine run above). "
      "Both\n"
      "  readings, eq. 1 integrated directly with the published parameters (the restoring one agrees with the engine "
      "run\n"
      "  to %.1e rad):\n",
      pp.kp, pp.g * pp.length, eq1_agree);
  printf("  %-40s %-20s %-28s %s\n", "", "seed", kReading[0], kReading[1]);
  printf("  %-40s %-20s %.6f .. %-16.6f %.6f .. %.6f\n", "case 1 quasi-stiffness", "10", er[0][0].kq_min,
         er[0][0].kq_max, er[1][0].kq_min, er[1][0].kq_max);
  printf("  %-40s %-20s %-28.1e %.1e\n", "case 2 largest |reaction torque| [N m]", "0", er[0][1].tau_max_abs,
         er[1][1].tau_max_abs);
  char cell[2][96];
  for (int r = 0; r < 2; r++) {
    if (c3[r].neg)
      snprintf(cell[r], sizeof cell[r], "%.0f .. %.2f", c3[r].neg_min, c3[r].neg_max);
    else
      snprintf(cell[r], sizeof cell[r], "none (%.2f .. %.0f)", er[r][2].kq_min, er[r][2].kq_max);
  }
  printf("  %-40s %-20s %-28s %s\n", "case 3 negative quasi-stiffness", "-8580 .. -140", cell[0], cell[1]);
  for (int r = 0; r < 2; r++) snprintf(cell[r], sizeof cell[r], "%d of %d samples", c3[r].neg, c3[r].def);
  printf("  %-40s %-20s %-28s %s\n", "  samples with negative quasi-stiffness", "all", cell[0], cell[1]);
  for (int r = 0; r < 2; r++) snprintf(cell[r], sizeof cell[r], "%.4f -> %.4f", c3[r].th0, c3[r].th1);
  printf("  %-40s %-20s %-28s %s\n", "case 3 angle, start -> end [rad]", "0.087 -> ~0.090", cell[0], cell[1]);
  printf("  %-40s %-20s %-28.4f %.4f\n", "case 3 theta_d at the end [rad]", "~0.31", c3[0].thd1, c3[1].thd1);
  if (!isnan(c3[0].w_t0))
    printf(
        "  the restoring reading passes through the seed's range -8580 .. -140 from t = %.4f to %.4f s, while the "
        "angle\n"
        "  goes %.4f -> %.4f rad and theta_d reaches %.4f rad (seed: the whole run, theta_d to about 0.31 rad).\n",
        c3[0].w_t0, c3[0].w_t1, c3[0].w_th0, c3[0].w_th1, c3[0].w_thd1);
  printf(
      "  Neither reading gives the seed's case 3 with the published parameters: the restoring one is negative only\n"
      "  until t = %.3f s and spans %.0f .. %.2f, its angle rising to %.3f rad; the printed one is never negative.\n\n",
      c3[0].t_sign, c3[0].neg_min, c3[0].neg_max, c3[0].th1);

  // ---- the findings of sec. II (the walker's follow below)
  Finding fd[10];
  memset(fd, 0, sizeof fd);
  int nf = 0;
  {
    double worst = 0;
    for (int i = 0; i < pr[0].n; i++)
      if (!isnan(pr[0].kq[i])) worst = fmax(worst, fabs(pr[0].kq[i] - pp.kp));
    fd[nf].text =
        "II case 1 (constant equilibrium): the quasi-stiffness equals the controller's stiffness, 10 N m/rad/kg";
    fd[nf].section = "II.B";
    fd[nf].quote =
        "Case 1: The system behaved passively, yielding a quasistiffness that matched the stiffness of the motor's "
        "impedance controller [10 N\u00b7m/rad/kg, Fig. 2(a)].";
    fd[nf].status = finding_status(worst < 1e-6);
    snprintf(fd[nf].detail, sizeof fd[nf].detail, "%.9f .. %.9f (largest difference %.1e); either reading of eq. 1",
             pr[0].kq_min, pr[0].kq_max, worst);
    nf++;
    fd[nf].text = "II case 2 (passive trajectory): no reaction torque, quasi-stiffness zero";
    fd[nf].section = "II.B";
    fd[nf].quote =
        "With zero reaction torque, the derivative of the torque\u2013angle function was zero [see Fig. 2(b)].";
    fd[nf].basis = BASIS_FITTED;
    fd[nf].fitted =
        "the equilibrium trajectory is the passive solution from the pendulum's own initial condition (the seed's "
        "case 2): the torque is zero by construction";
    fd[nf].status = finding_status(pr[1].tau_max_abs < 1e-6 && fmax(fabs(pr[1].kq_min), fabs(pr[1].kq_max)) < 1e-6);
    snprintf(fd[nf].detail, sizeof fd[nf].detail, "|tau| <= %.1e N m, |Kq| <= %.1e N m/rad/kg", pr[1].tau_max_abs,
             fmax(fabs(pr[1].kq_min), fabs(pr[1].kq_max)));
    nf++;
    // case 3 as the seed states it: outpaced throughout, every quasi-stiffness negative, from -8580
    // to -140 (every parameter is published: judged under both readings of eq. 1). Where the
    // equilibrium outpaces the pendulum Kq = Kp (1 - theta_d_dot / theta_dot) < 0 is an identity,
    // so the sign alone is no check.
    int outpaced = 0;
    const sprPendulumRun* q = &pr[2];
    for (int i = 1; i < q->n - 1; i++) {
      if (isnan(q->kq[i])) continue;
      double w = (q->theta[i + 1] - q->theta[i - 1]) / (q->t[i + 1] - q->t[i - 1]);
      double wd = (q->theta_d[i + 1] - q->theta_d[i - 1]) / (q->t[i + 1] - q->t[i - 1]);
      outpaced += wd > w * (1 + 1e-6);
    }
    int ok3 = 0;
    for (int r = 0; r < 2; r++)
      ok3 |= c3[r].neg == c3[r].def && c3[r].neg > 0 && fabs(c3[r].neg_min / -8580 - 1) <= 0.15 &&
             fabs(c3[r].neg_max / -140 - 1) <= 0.15;
    fd[nf].text =
        "II case 3 (0.35 rad, 0.5 Hz sine): the equilibrium outpaces the pendulum and the quasi-stiffness is negative, "
        "-8580 to -140 N m/rad/kg";
    fd[nf].section = "II.B";
    fd[nf].quote =
        "Case 3: The pendulum angle was outpaced by the equilibrium position, creating a negative relationship between "
        "the torque and the angle [see Fig. 2(c)] leading to negative quasi-stiffness values\u2014ranging from -8580 "
        "to -140 N\u00b7m/rad/kg\u2014which are not physically realizable with a spring.";
    fd[nf].status = finding_status(ok3);
    snprintf(
        fd[nf].detail, sizeof fd[nf].detail,
        "restoring reading (used): outpaced at %d samples, negative at %d of %d, %.0f .. %.2f until %.3f s, then "
        "positive up "
        "to %.2f; as printed: %d negative samples, %.2f .. %.0f; criterion: negative at every sample and both ends "
        "within "
        "15 %% of the seed's under either reading; the restoring run passes the seed's range only from %.3f to %.3f s",
        outpaced, c3[0].neg, c3[0].def, c3[0].neg_min, c3[0].neg_max, c3[0].t_sign, c3[0].kq_max, c3[1].neg,
        er[1][2].kq_min, er[1][2].kq_max, c3[0].w_t0, c3[0].w_t1);
    nf++;
    int okd = 0;
    for (int r = 0; r < 2; r++) okd |= fabs(c3[r].thd1 / 0.31 - 1) <= 0.15 && fabs(c3[r].th1 / 0.090 - 1) <= 0.15;
    fd[nf].text =
        "IV, case 3: the equilibrium rises from 0 to about 0.31 rad while the angle goes 0.087 -> about 0.090 rad";
    fd[nf].section = "IV";
    fd[nf].quote =
        "When the controller's equilibrium position trajectory was altered, we see a dramatic effect; the equilibrium "
        "position began at zero and increased to approximately 0.31 rad, while the pendulum angle began at 0.087 rad "
        "and tended to approximately 0.090 rad.";
    fd[nf].status = finding_status(okd);
    snprintf(fd[nf].detail, sizeof fd[nf].detail,
             "theta_d at 0.5 s: %.4f rad (restoring) / %.4f (as printed); angle %.4f -> %.4f rad (restoring) / %.4f -> "
             "%.4f (as "
             "printed); the seed's own initial angle is 0.09 rad (II.A); criterion: both ends within 15 %% under "
             "either reading",
             c3[0].thd1, c3[1].thd1, c3[0].th0, c3[0].th1, c3[1].th0, c3[1].th1);
    nf++;
    fd[nf].text = "II: one mechanical stiffness (10 N m/rad/kg) in every case, whatever the quasi-stiffness";
    fd[nf].section = "Fig. 2";
    fd[nf].quote = "The quasi-stiffness values are given for each case and the mechanical stiffness is 10 N-m/rad/kg.";
    fd[nf].basis = BASIS_FITTED;
    fd[nf].fitted =
        "the rendered stiffness is the controller's Kp, set to the published 10 N m/rad/kg: true by construction";
    fd[nf].status = finding_status(fabs(pr[0].stiffness - pp.kp) < 1e-9 && fabs(pr[1].stiffness - pp.kp) < 1e-9 &&
                                   fabs(pr[2].stiffness - pp.kp) < 1e-9);
    snprintf(fd[nf].detail, sizeof fd[nf].detail, "rendered %.6f / %.6f / %.6f; quasi-stiffness 10, 0, %.0f .. %.2f",
             pr[0].stiffness, pr[1].stiffness, pr[2].stiffness, pr[2].kq_min, pr[2].kq_max);
    nf++;
  }

  // the published numbers against sprung's (restoring reading; nothing was fitted to them)
  const Compared cmp[] = {
      {"II (pendulum)", BASIS_PREDICTED, 10, pr[0].kq_min},
      {"II (pendulum)", BASIS_PREDICTED, 10, pr[0].kq_max},
      {"II (pendulum)", BASIS_PREDICTED, -8580, c3[0].neg_min},
      {"II (pendulum)", BASIS_PREDICTED, -140, c3[0].neg_max},
      {"IV (pendulum case 3)", BASIS_PREDICTED, 0.31, c3[0].thd1},
      {"IV (pendulum case 3)", BASIS_PREDICTED, 0.087, c3[0].th0},
      {"IV (pendulum case 3)", BASIS_PREDICTED, 0.090, c3[0].th1},
  };
  const int ncmp = (int)(sizeof cmp / sizeof cmp[0]);
  static const char* const kFit2 =
      "none: the pendulum's and the walker's parameters are the seed's (II.A, Table I); eq. 1 "
      "in its restoring reading";
  FILE* f = cli_open_out(path, sizeof path, dir, "seed002_pendulum.csv");
  if (f) {
    fprintf(f, "case,t,theta,theta_d,tau,quasi_stiffness_per_kg\n");
    for (int c = 0; c < 3; c++)
      for (int i = 0; i < pr[c].n; i++)
        fprintf(f, "%d,%.6f,%.10f,%.10f,%.10g,%.10g\n", c + 1, pr[c].t[i], pr[c].theta[i], pr[c].theta_d[i],
                pr[c].tau[i], pr[c].kq[i]);
    if (cli_close_out(f, path)) rc = CLI_FAIL;
  } else
    rc = CLI_FAIL;
  // Fig. 2: angle and equilibrium against time, reaction torque against angle, per case
  {
    sprSeries sr[3][2], st[3];
    sprPanel pn[6];
    double* rt[3];
    static const char* const title_a[3] = {"(a) case 1, constant equilibrium 0.17 rad",
                                           "(b) case 2, passive trajectory", "(c) case 3, 0.35 rad 0.5 Hz sine"};
    static const char* const title_b[3] = {
        "case 1: reaction torque vs angle (slope 10 N m/rad/kg)", "case 2: reaction torque vs angle (zero)",
        "case 3: reaction torque vs angle (negative slope while theta_d outpaces theta)"};
    for (int c = 0; c < 3; c++) {
      rt[c] = malloc((size_t)pr[c].n * sizeof(double));
      for (int i = 0; rt[c] && i < pr[c].n; i++) rt[c][i] = -pr[c].tau[i];
      sr[c][0] = (sprSeries){"pendulum angle", pr[c].t, pr[c].theta, pr[c].n, 0, 1};
      sr[c][1] = (sprSeries){"equilibrium theta_d", pr[c].t, pr[c].theta_d, pr[c].n, 1, 8};
      st[c] = (sprSeries){"reaction torque -tau", pr[c].theta, rt[c], pr[c].n, 0, 2};
      pn[2 * c] = (sprPanel){title_a[c], "t [s]", "angle [rad]", sr[c], 2};
      pn[2 * c + 1] = (sprPanel){title_b[c], "theta [rad]", "torque [N m]", &st[c], 1};
    }
    snprintf(path, sizeof path, "%s/fig2_pendulum.svg", dir);
    if (cli_study_figure(path, "seed 002 Fig. 2: impedance-controlled inverted pendulum", pn, 6) != SPR_OK)
      rc = CLI_FAIL; // it said why
    for (int c = 0; c < 3; c++) free(rt[c]);
  }

  // ---------------------------------------------------------------- rocker-foot walker (sec. III, Fig. 5)
  sprRockerParams p = spr_rocker_default();
  p.backend = backend;
  printf(
      "rocker-foot walker (sec. III, Table I): hip %g kg, legs %g kg (COM %.4f m below the hip, %.4f kg m^2; de "
      "Leva),\n"
      "l %g m, slope %g rad, R_f %g m, effective shape R_s %.6f m about P_s (%g, %g) m, Kp %g N m/rad/kg, Kd %g\n"
      "N m s/rad/kg (x %g kg), feet %g kg (the paper's are massless), RK4 dt %g s. Heel contact (u = 0) until the\n"
      "controller would roll the foot, then rolling without slip; gait = fixed point of the heel-strike map.\n",
      p.m_hip, p.m_leg, p.leg_com, p.leg_inertia, p.l, p.slope, p.R_f, p.R_s, p.P_s[0], p.P_s[1], p.kp, p.kd,
      p.gain_mass, p.m_foot, p.dt);
  const double x0[SPR_ROCKER_NX] = {-0.2, 0.4, 1.0, -0.5};
  sprFixedPointResult g;
  sprStatus gst = spr_rocker_gait(&p, x0, 6, 1e-10, &g, err, sizeof err);
  if (gst != SPR_OK) {
    cli_error("gait search: %s", err);
    for (int c = 0; c < 3; c++) spr_pendulum_free(&pr[c]);
    for (int k = 0; k < 2 * 3; k++) spr_pendulum_free(&er[k / 3][k % 3]);
    return CLI_FAIL;
  }
  WRec wr;
  memset(&wr, 0, sizeof wr);
  sprRockerStep ws;
  if (spr_rocker_step(&p, g.x, wrec_hook, &wr, &ws, err, sizeof err) != SPR_OK) {
    cli_error("the periodic step: %s", err);
    free(wr.s);
    for (int c = 0; c < 3; c++) spr_pendulum_free(&pr[c]);
    for (int k = 0; k < 2 * 3; k++) spr_pendulum_free(&er[k / 3][k % 3]);
    return CLI_FAIL;
  }
  printf("  gait: theta_s %.6f rad, theta_hip %.6f rad, rates %.6f, %.6f rad/s just after heel strike\n", g.x[0],
         g.x[1], g.x[2], g.x[3]);
  printf(
      "  fixed-point residual %.2e after %d Newton iterations (%d steps simulated); eigenvalues of the map's "
      "Jacobian:\n",
      g.residual, g.iterations, g.evaluations);
  for (int i = 0; i < SPR_ROCKER_NX; i++)
    printf("    %+.6f %+.6fi   |.| = %.6f\n", g.eig_re[i], g.eig_im[i], g.eig_abs[i]);
  printf(
      "  %s (spectral radius %.4f); step %.3f m in %.3f s = %.3f m/s, foot rolls from %.3f s, heel-strike loss %.3f "
      "J,\n"
      "  ankle work %.3f J per step, trailing ankle leaves at %.3f m/s (its foot, %.4f J, is dropped by the "
      "relabelling)\n",
      g.stable ? "stable" : "UNSTABLE", g.spectral_radius, ws.step_length, ws.t_step, ws.speed, ws.t_roll, ws.ke_loss,
      ws.motor_work, ws.trail_lift, ws.foot_ke);
  // quasi-stiffness along the stance: K = -du/dq_ank = du/dtheta_ank, per kg
  const int n = wr.n;
  double* qa = malloc((size_t)n * sizeof(double));
  double* ta = malloc((size_t)n * sizeof(double));
  double* th = malloc((size_t)n * sizeof(double));
  double* uu = malloc((size_t)n * sizeof(double));
  double* uk = malloc((size_t)n * sizeof(double));
  double* kq = malloc((size_t)n * sizeof(double));
  double* km = malloc((size_t)n * sizeof(double));
  double* ur = malloc((size_t)n * sizeof(double));
  double* thr = malloc((size_t)n * sizeof(double));
  double* kqr = malloc((size_t)n * sizeof(double));
  double* des = malloc((size_t)n * sizeof(double));
  if (!qa || !ta || !th || !uu || !uk || !kq || !km || !ur || !thr || !kqr || !des) {
    cli_error("out of memory");
    rc = CLI_FAIL;
  } else {
    for (int i = 0; i < n; i++) {
      qa[i] = -wr.s[i].theta_ank;
      ta[i] = wr.s[i].t;
      th[i] = wr.s[i].theta_ank;
      uu[i] = wr.s[i].u;
      uk[i] = wr.s[i].u / p.gain_mass;
      km[i] = wr.s[i].k_mech / p.gain_mass;
      des[i] = wr.s[i].rolling ? wr.s[i].theta_ank + (wr.s[i].theta_s - wr.s[i].u_des) : NAN; // the target ankle angle
    }
    spr_quasi_stiffness(qa, uu, n, 1e-9, kq);
    int nr = 0, heel = 0, heel0 = 0, pos = 0, near6 = 0, neg_after = 0, seen_pos = 0;
    double kmin = INFINITY, kmax = -INFINITY, kend = NAN;
    for (int i = 0; i < n; i++) {
      kq[i] /= p.gain_mass;
      ur[i] = thr[i] = kqr[i] = NAN;
      if (!wr.s[i].rolling) km[i] = NAN;
      if (isnan(kq[i])) continue;
      if (!wr.s[i].rolling) {
        heel++;
        heel0 += fabs(kq[i]) < 1e-9;
        continue;
      }
      ur[i] = uk[i];
      thr[i] = th[i];
      kqr[i] = kq[i];
      nr++;
      pos += kq[i] > 0;
      if (kq[i] > 0)
        seen_pos = 1;
      else if (kq[i] < 0 && seen_pos)
        neg_after++;
      near6 += fabs(kq[i] - 6) < 0.6;
      kmin = fmin(kmin, kq[i]);
      kmax = fmax(kmax, kq[i]);
      kend = kq[i];
    }
    printf("\n  ankle quasi-stiffness along the stance [N m/rad/kg]       seed                          sprung\n");
    printf("  %-52s %-29s %d of %d samples are 0\n", "after heel strike (heel contact)", "about zero", heel0, heel);
    printf("  %-52s %-29s %d of %d samples > 0, %.2f .. %.2f\n", "while the foot rolls", "positive, then negative", pos,
           nr, kmin, kmax);
    printf("  %-52s %-29s %.2f (the stance ends before the ankle turns)\n", "near contralateral heel strike",
           "unbounded", kend);
    printf("  %-52s %-29s %d of %d rolling samples within 10 %%\n", "passes the mechanical stiffness 6", "only briefly",
           near6, nr);
    printf("  %-52s %-29s %.4f\n", "mechanical stiffness the controller renders", "6",
           wr.s[n - 1].k_mech / p.gain_mass);
    printf("  at points along the rolling part of the curve (fraction of it: theta_ank [rad], u [N m/kg], Kq):\n   ");
    for (int k = 1; k <= 9; k += 2) {
      int target = k * nr / 10, seen = 0;
      for (int i = 0; i < n; i++)
        if (!isnan(kqr[i]) && seen++ == target) {
          printf(" %d0%%: %.4f, %.3f, %.2f;", k, th[i], uk[i], kq[i]);
          break;
        }
    }
    printf("\n  (theta_ank = foot - shank as seed 002 defines it; u is the ankle torque on the shank.)\n\n");
    // ---- the findings of sec. III
    const double kmech = wr.s[n - 1].k_mech / p.gain_mass;
    fd[nf].text = "III: stable walking gaits on the 0.01 rad slope with the Table I parameters";
    fd[nf].section = "III";
    fd[nf].quote =
        "We simulated this biped in MATLAB (The Mathworks) and found stable walking gaits on a slope of  "
        "$\\gamma=0.01$  rad using the methods described in [24].";
    fd[nf].status = finding_status(g.stable);
    snprintf(fd[nf].detail, sizeof fd[nf].detail, "fixed point, spectral radius %.4f; %.3f m steps at %.3f m/s",
             g.spectral_radius, ws.step_length, ws.speed);
    nf++;
    fd[nf].text = "III: after heel strike the quasi-stiffness is about zero (no corrective torque)";
    fd[nf].section = "III";
    fd[nf].quote =
        "At the beginning of the stance cycle, the quasi-stiffness is approximately zero, because the actual leg angle "
        "is equal to the desired angle after heel strike and the ankle controller does not produce corrective torques.";
    fd[nf].basis = BASIS_FITTED;
    fd[nf].fitted =
        "during heel contact the equilibrium is set to the actual angle (the seed's own explanation): zero by "
        "construction";
    fd[nf].status = finding_status(heel > 0 && heel0 == heel);
    snprintf(fd[nf].detail, sizeof fd[nf].detail, "%d of %d heel-contact samples are 0", heel0, heel);
    nf++;
    fd[nf].text = "III: the quasi-stiffness passes the mechanical stiffness (6 N m/rad/kg) only briefly";
    fd[nf].section = "III";
    fd[nf].quote =
        "The quasi-stiffness (i.e., the tangential slope) in Fig. 5(b) only briefly passes through the actual "
        "stiffness "
        "of 6 N\u00b7m/rad/kg\u2014most quasi-stiffness values do not resemble the mechanical stiffness of the ankle.";
    fd[nf].status = finding_status(nr > 0 && near6 < 0.1 * nr);
    snprintf(fd[nf].detail, sizeof fd[nf].detail,
             "%d of %d rolling samples within 10 %% of 6 (criterion: under a tenth)", near6, nr);
    nf++;
    fd[nf].text =
        "III: the quasi-stiffness goes from zero to positive, to negative, then unbounded near contralateral heel "
        "strike";
    fd[nf].section = "III";
    fd[nf].quote =
        "The overall trend in quasi-stiffness values\u2014from zero after ipsilateral heel strike, to positive, to "
        "negative, and then to infinity near contralateral heel strike\u2014is consistent with human walking at normal "
        "speeds as seen in the torque\u2014angle plots of [1].";
    fd[nf].status = finding_status(nr > 0 && pos > 0 && neg_after > 0.05 * nr);
    snprintf(
        fd[nf].detail, sizeof fd[nf].detail,
        "%d of %d rolling samples > 0, %d negative after the positive stretch (criterion: over 5 %%), %.2f .. %.2f, "
        "%.2f at the end of the stance",
        pos, nr, neg_after, kmin, kmax, kend);
    nf++;
    fd[nf].text = "III: one mechanical stiffness (6 N m/rad/kg) while the quasi-stiffness varies widely";
    fd[nf].section = "Abstract";
    fd[nf].quote = "Both models have widely varying quasi-stiffness but each have a single stiffness value.";
    fd[nf].basis = BASIS_FITTED;
    fd[nf].fitted =
        "the rendered stiffness is the ankle controller's Kp, set to Table I's 6 N m/rad/kg: true by construction; "
        "the quasi-stiffness's spread is predicted";
    fd[nf].status = finding_status(fabs(kmech - p.kp) < 1e-9 && kmax - kmin > p.kp);
    snprintf(fd[nf].detail, sizeof fd[nf].detail, "rendered %.6f; quasi-stiffness %.2f .. %.2f", kmech, kmin, kmax);
    nf++;
    f = cli_open_out(path, sizeof path, dir, "seed002_walker.csv");
    if (f) {
      fprintf(f,
              "t,theta_s,theta_ns,theta_s_dot,theta_ns_dot,theta_ank,cop,u,theta_s_des,rolling,quasi_stiffness_per_kg,"
              "k_mech_per_kg\n");
      for (int i = 0; i < n; i++) {
        const sprRockerSample* q = &wr.s[i];
        fprintf(f, "%.6f,%.8f,%.8f,%.8f,%.8f,%.8f,%.8f,%.8f,%.8f,%d,%.8g,%.8g\n", q->t, q->theta_s, q->theta_ns,
                q->theta_s_dot, q->theta_ns_dot, q->theta_ank, q->cop, q->u, q->u_des, q->rolling, kq[i], km[i]);
      }
      if (cli_close_out(f, path)) rc = CLI_FAIL;
    } else
      rc = CLI_FAIL;
    f = cli_open_out(path, sizeof path, dir, "seed002.json");
    if (f) {
      cJSON* doc = cJSON_CreateObject();
      sj_add_str(doc, "study", "seed002");
      sj_add_str(doc, "backend", spr_backend_name(backend));
      cJSON* pe = sj_add_obj(doc, "pendulum");
      cJSON* k1 = sj_add_arr(pe, "case1_kq");
      sj_add_num_digits(k1, NULL, pr[0].kq_min, 10);
      sj_add_num_digits(k1, NULL, pr[0].kq_max, 10);
      sj_add_num_digits(pe, "case2_tau_max", pr[1].tau_max_abs, 6);
      cJSON* kn = sj_add_arr(pe, "case3_kq_negative");
      sj_add_num_digits(kn, NULL, neg_min, 6);
      sj_add_num_digits(kn, NULL, neg_max, 6);
      sj_add_num_digits(pe, "case3_sign_change_s", tc, 6);
      sj_add_num_digits(pe, "case3_kq_max", pr[2].kq_max, 6);
      sj_add_num_digits(pe, "stiffness", pr[0].stiffness, 10);
      cJSON* sd = sj_add_obj(pe, "seed");
      sj_add_int(sd, "case1", 10);
      sj_add_int(sd, "case2", 0);
      cJSON* s3 = sj_add_arr(sd, "case3");
      sj_add_int(s3, NULL, -8580);
      sj_add_int(s3, NULL, -140);
      cJSON* wk = sj_add_obj(doc, "walker");
      cJSON* wx = sj_add_arr(wk, "x");
      for (int i = 0; i < 4; i++) sj_add_num_digits(wx, NULL, g.x[i], 12);
      sj_add_num_digits(wk, "residual", g.residual, 6);
      sj_add_int(wk, "iterations", g.iterations);
      sj_add_bool(wk, "stable", g.stable);
      cJSON* ev = sj_add_arr(wk, "eigenvalues");
      for (int i = 0; i < SPR_ROCKER_NX; i++) {
        cJSON* e = sj_add_arr(ev, NULL);
        sj_add_num_digits(e, NULL, g.eig_re[i], 8);
        sj_add_num_digits(e, NULL, g.eig_im[i], 8);
      }
      sj_add_num_digits(wk, "step_length", ws.step_length, 6);
      sj_add_num_digits(wk, "step_time", ws.t_step, 6);
      sj_add_num_digits(wk, "speed", ws.speed, 6);
      cJSON* qr = sj_add_arr(wk, "quasi_stiffness_rolling");
      sj_add_num_digits(qr, NULL, kmin, 6);
      sj_add_num_digits(qr, NULL, kmax, 6);
      sj_add_int(wk, "near6", near6);
      sj_add_int(wk, "rolling_samples", nr);
      // eq. 1: the reading used and why, and what both readings give beside the published values
      cJSON* eq = sj_add_obj(doc, "eq1");
      sj_add_str(eq, "used", "restoring");
      sj_add_str(eq, "why",
                 "the text's inverted pendulum: the controller stiffness is greater than gravity's small-angle "
                 "destabilizing torque, so the controller must restore and gravity topple; the printed signs do "
                 "the opposite");
      sj_add_num(eq, "engine_agreement_rad", eq1_agree);
      cJSON* pu = sj_add_obj(eq, "published");
      cJSON* pk = sj_add_arr(pu, "case3_kq");
      sj_add_int(pk, NULL, -8580);
      sj_add_int(pk, NULL, -140);
      cJSON* pt = sj_add_arr(pu, "case3_theta");
      sj_add_num(pt, NULL, 0.087);
      sj_add_num(pt, NULL, 0.090);
      sj_add_num(pu, "case3_theta_d_end", 0.31);
      cJSON* rd = sj_add_obj(eq, "readings");
      for (int r = 0; r < 2; r++) {
        cJSON* o = sj_add_obj(rd, r ? "as_printed" : "restoring");
        const double c1[2] = {er[r][0].kq_min, er[r][0].kq_max};
        sj_add_nums(o, "case1_kq", c1, 2);
        sj_add_int(o, "case3_negative_samples", c3[r].neg);
        sj_add_int(o, "case3_samples", c3[r].def);
        const double kneg[2] = {c3[r].neg ? c3[r].neg_min : NAN, c3[r].neg ? c3[r].neg_max : NAN};
        sj_add_nums(o, "case3_kq_negative", kneg, 2);
        const double krange[2] = {er[r][2].kq_min, er[r][2].kq_max};
        sj_add_nums(o, "case3_kq_range", krange, 2);
        const double theta[2] = {c3[r].th0, c3[r].th1};
        sj_add_nums(o, "case3_theta", theta, 2);
        sj_add_num(o, "case3_theta_d_end", c3[r].thd1);
      }
      sj_add_bool(eq, "published_reachable", 0);
      sj_add(doc, "findings", finding_tree(fd, nf));
      finding_counts_add(doc, fd, nf);
      compared_add(doc, kFit2, cmp, ncmp);
      if (study_write_json(f, path, doc)) rc = CLI_FAIL;
      cJSON_Delete(doc);
    } else
      rc = CLI_FAIL;
    // Fig. 5
    sprSeries a[2] = {{"theta_ank", ta, th, n, 0, 1}, {"effective-shape target", ta, des, n, 1, 8}};
    sprSeries b[1] = {{"u while rolling", thr, ur, n, 0, 2}};
    sprSeries c[2] = {{"quasi-stiffness", thr, kqr, n, 0, 3}, {"mechanical (Kp)", th, km, n, 1, 8}};
    sprPanel pn[3] = {{"(a) relative ankle angle over the stance", "t [s]", "theta_ank [rad]", a, 2},
                      {"(b) ankle torque against ankle angle (the non-zero region: the foot rolls)", "theta_ank [rad]",
                       "u [N m/kg]", b, 1},
                      {"quasi-stiffness du/dtheta_ank along the curve, and the mechanical stiffness", "theta_ank [rad]",
                       "[N m/rad/kg]", c, 2}};
    snprintf(path, sizeof path, "%s/fig5_walker_ankle.svg", dir);
    if (cli_study_figure(path, "seed 002 Fig. 5: rocker-foot walker, ankle over one periodic stance", pn, 3) != SPR_OK)
      rc = CLI_FAIL; // it said why
  }
  finding_print_all(stdout, "seed 002's findings in sprung's model", fd, nf);
  putchar('\n');
  compared_print(stdout, "seed 002: |sprung - seed| / seed of its published numbers", kFit2, cmp, ncmp);
  putchar('\n');
  free(qa);
  free(ta);
  free(th);
  free(uu);
  free(uk);
  free(kq);
  free(km);
  free(ur);
  free(thr);
  free(kqr);
  free(des);
  free(wr.s);
  for (int c = 0; c < 3; c++) spr_pendulum_free(&pr[c]);
  for (int k = 0; k < 2 * 3; k++) spr_pendulum_free(&er[k / 3][k % 3]);
  if (rc == CLI_OK) // each failure has named its file
    printf(
        "wrote %s/seed002_pendulum.csv, seed002_walker.csv, seed002.json, fig2_pendulum.svg and fig5_walker_ankle.svg "
        "in %.2f s\n",
        dir, cli_wall_seconds() - t0);
  return rc;
}
