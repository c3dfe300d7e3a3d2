/* sprung — cli/study_seed002.c: `sprung study seed002` reruns seed 002 (stiffness versus
 * quasi-stiffness): the impedance-controlled inverted pendulum with its three equilibrium
 * trajectories (Fig. 2) and the rocker-foot walker's periodic gait with the ankle torque-angle
 * curve (Fig. 5), the seed's values and sprung's side by side, CSV/JSON and SVG figures. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "models_cli.h"
#include "record.h"
#include "sprung/models/plot.h"
#include "sprung/models/quasi.h"
#include "sprung/models/walkers.h"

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

int study_seed002(int argc, char** argv) {
  const char* dir = "study-seed002";
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--out")) {
      if (!(dir = cli_arg(argc, argv, &i))) return CLI_USAGE;
    } else {
      cli_error("unknown option '%s' for study seed002 (see `sprung study --help`)", argv[i]);
      return CLI_USAGE;
    }
  }
  if (mkdir(dir, 0777) != 0 && access(dir, W_OK) != 0) {
    cli_error("cannot create or write the output folder '%s'", dir);
    return CLI_FAIL;
  }
  double t0 = cli_wall_seconds();
  char err[512], path[1024];
  int rc = CLI_OK;
  printf("seed 002: the difference between stiffness and quasi-stiffness, re-run by sprung %s\n\n", SPRUNG_VERSION_STRING);

  // ---------------------------------------------------------------- pendulum (sec. II, Fig. 2)
  const sprPendulumParams pp = spr_pendulum_default();
  printf("inverted pendulum (sec. II): %g kg point mass on %g m, impedance motor Kp = %g N m/rad/kg (Kd = %g), start %g rad\n"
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
  printf("  %-46s %-26s |tau| <= %.2e N m, |Kq| <= %.2e\n", "case 2 (passive trajectory): torque, Kq", "0, 0", pr[1].tau_max_abs,
         fmax(fabs(pr[1].kq_min), fabs(pr[1].kq_max)));
  printf("  %-46s %-26s %.0f .. %.2f until t = %.3f s,\n", "case 3 (0.35 rad, 0.5 Hz sine): quasi-stiffness", "-8580 .. -140, negative",
         neg_min, neg_max, tc);
  printf("  %-46s %-26s then positive up to %.3f at t = %.1f s\n", "", "", pr[2].kq_max, pp.duration);
  printf("  %-46s %-26s %.6f (all cases)\n", "mechanical stiffness the motor renders", "10", pr[0].stiffness);
  printf("  %-46s %-26s %.4f -> %.4f rad; theta_d %.4f -> %.4f rad\n", "case 3 angle over the run", "0.087 -> ~0.090",
         pr[2].theta[0], pr[2].theta[pr[2].n - 1], pr[2].theta_d[0], pr[2].theta_d[pr[2].n - 1]);
  printf("  (case 3: Kq = Kp (1 - theta_d_dot / theta_dot) is negative while the equilibrium outpaces the pendulum;\n"
         "   with these parameters the pendulum catches up at t = %.3f s. The seed's pendulum hardly moves (0.087 ->\n"
         "   0.090 rad), which this model does not reproduce; the seed's range lies in sprung's negative branch.)\n\n",
         tc);
  FILE* f = cli_open_out(path, sizeof path, dir, "seed002_pendulum.csv");
  if (f) {
    fprintf(f, "case,t,theta,theta_d,tau,quasi_stiffness_per_kg\n");
    for (int c = 0; c < 3; c++)
      for (int i = 0; i < pr[c].n; i++)
        fprintf(f, "%d,%.6f,%.10f,%.10f,%.10g,%.10g\n", c + 1, pr[c].t[i], pr[c].theta[i], pr[c].theta_d[i], pr[c].tau[i],
                pr[c].kq[i]);
    if (cli_close_out(f, path)) rc = CLI_FAIL;
  } else rc = CLI_FAIL;
  // Fig. 2: angle and equilibrium against time, reaction torque against angle, per case
  {
    sprSeries sr[3][2], st[3];
    sprPanel pn[6];
    double* rt[3];
    static const char* const title_a[3] = {"(a) case 1, constant equilibrium 0.17 rad", "(b) case 2, passive trajectory",
                                           "(c) case 3, 0.35 rad 0.5 Hz sine"};
    static const char* const title_b[3] = {"case 1: reaction torque vs angle (slope 10 N m/rad/kg)",
                                           "case 2: reaction torque vs angle (zero)",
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
    if (cli_study_figure(path, "seed 002 Fig. 2: impedance-controlled inverted pendulum", pn, 6) != SPR_OK) rc = CLI_FAIL; // it said why
    for (int c = 0; c < 3; c++) free(rt[c]);
  }

  // ---------------------------------------------------------------- rocker-foot walker (sec. III, Fig. 5)
  const sprRockerParams p = spr_rocker_default();
  printf("rocker-foot walker (sec. III, Table I): hip %g kg, legs %g kg (COM %.4f m below the hip, %.4f kg m^2; de Leva),\n"
         "l %g m, slope %g rad, R_f %g m, effective shape R_s %.6f m about P_s (%g, %g) m, Kp %g N m/rad/kg, Kd %g\n"
         "N m s/rad/kg (x %g kg), feet %g kg (the paper's are massless), RK4 dt %g s. Heel contact (u = 0) until the\n"
         "controller would roll the foot, then rolling without slip; gait = fixed point of the heel-strike map.\n",
         p.m_hip, p.m_leg, p.leg_com, p.leg_inertia, p.l, p.slope, p.R_f, p.R_s, p.P_s[0], p.P_s[1], p.kp, p.kd, p.gain_mass,
         p.m_foot, p.dt);
  const double x0[SPR_ROCKER_NX] = {-0.2, 0.4, 1.0, -0.5};
  sprFixedPointResult g;
  sprStatus gst = spr_rocker_gait(&p, x0, 6, 1e-10, &g, err, sizeof err);
  if (gst != SPR_OK) {
    cli_error("gait search: %s", err);
    for (int c = 0; c < 3; c++) spr_pendulum_free(&pr[c]);
    return CLI_FAIL;
  }
  WRec wr;
  memset(&wr, 0, sizeof wr);
  sprRockerStep ws;
  if (spr_rocker_step(&p, g.x, wrec_hook, &wr, &ws, err, sizeof err) != SPR_OK) {
    cli_error("the periodic step: %s", err);
    free(wr.s);
    for (int c = 0; c < 3; c++) spr_pendulum_free(&pr[c]);
    return CLI_FAIL;
  }
  printf("  gait: theta_s %.6f rad, theta_hip %.6f rad, rates %.6f, %.6f rad/s just after heel strike\n", g.x[0], g.x[1],
         g.x[2], g.x[3]);
  printf("  fixed-point residual %.2e after %d Newton iterations (%d steps simulated); eigenvalues of the map's Jacobian:\n",
         g.residual, g.iterations, g.evaluations);
  for (int i = 0; i < SPR_ROCKER_NX; i++) printf("    %+.6f %+.6fi   |.| = %.6f\n", g.eig_re[i], g.eig_im[i], g.eig_abs[i]);
  printf("  %s (spectral radius %.4f); step %.3f m in %.3f s = %.3f m/s, foot rolls from %.3f s, heel-strike loss %.3f J,\n"
         "  ankle work %.3f J per step, trailing ankle leaves at %.3f m/s (its foot, %.4f J, is dropped by the relabelling)\n",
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
    int nr = 0, heel = 0, heel0 = 0, pos = 0, neg = 0, near6 = 0;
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
      neg += kq[i] < 0;
      near6 += fabs(kq[i] - 6) < 0.6;
      kmin = fmin(kmin, kq[i]);
      kmax = fmax(kmax, kq[i]);
      kend = kq[i];
    }
    printf("\n  ankle quasi-stiffness along the stance [N m/rad/kg]       seed                          sprung\n");
    printf("  %-52s %-29s %d of %d samples are 0\n", "after heel strike (heel contact)", "about zero", heel0, heel);
    printf("  %-52s %-29s %d of %d samples > 0, %.2f .. %.2f\n", "while the foot rolls", "positive, then negative", pos, nr,
           kmin, kmax);
    printf("  %-52s %-29s %.2f (the stance ends before the ankle turns)\n", "near contralateral heel strike", "unbounded", kend);
    printf("  %-52s %-29s %d of %d rolling samples within 10 %%\n", "passes the mechanical stiffness 6", "only briefly", near6, nr);
    printf("  %-52s %-29s %.4f\n", "mechanical stiffness the controller renders", "6", wr.s[n - 1].k_mech / p.gain_mass);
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
    f = cli_open_out(path, sizeof path, dir, "seed002_walker.csv");
    if (f) {
      fprintf(f, "t,theta_s,theta_ns,theta_s_dot,theta_ns_dot,theta_ank,cop,u,theta_s_des,rolling,quasi_stiffness_per_kg,k_mech_per_kg\n");
      for (int i = 0; i < n; i++) {
        const sprRockerSample* q = &wr.s[i];
        fprintf(f, "%.6f,%.8f,%.8f,%.8f,%.8f,%.8f,%.8f,%.8f,%.8f,%d,%.8g,%.8g\n", q->t, q->theta_s, q->theta_ns, q->theta_s_dot,
                q->theta_ns_dot, q->theta_ank, q->cop, q->u, q->u_des, q->rolling, kq[i], km[i]);
      }
      if (cli_close_out(f, path)) rc = CLI_FAIL;
    } else rc = CLI_FAIL;
    f = cli_open_out(path, sizeof path, dir, "seed002.json");
    if (f) {
      fprintf(f, "{\"study\":\"seed002\",\"pendulum\":{\"case1_kq\":[%.10g,%.10g],\"case2_tau_max\":%.6g,\"case3_kq_negative\":[%.6g,%.6g],"
                 "\"case3_sign_change_s\":%.6g,\"case3_kq_max\":%.6g,\"stiffness\":%.10g,\"seed\":{\"case1\":10,\"case2\":0,\"case3\":[-8580,-140]}},",
              pr[0].kq_min, pr[0].kq_max, pr[1].tau_max_abs, neg_min, neg_max, tc, pr[2].kq_max, pr[0].stiffness);
      fprintf(f, "\"walker\":{\"x\":[%.12g,%.12g,%.12g,%.12g],\"residual\":%.6g,\"iterations\":%d,\"stable\":%s,\"eigenvalues\":[",
              g.x[0], g.x[1], g.x[2], g.x[3], g.residual, g.iterations, g.stable ? "true" : "false");
      for (int i = 0; i < SPR_ROCKER_NX; i++) fprintf(f, "%s[%.8g,%.8g]", i ? "," : "", g.eig_re[i], g.eig_im[i]);
      fprintf(f, "],\"step_length\":%.6g,\"step_time\":%.6g,\"speed\":%.6g,\"quasi_stiffness_rolling\":[%.6g,%.6g],\"near6\":%d,\"rolling_samples\":%d}}\n",
              ws.step_length, ws.t_step, ws.speed, kmin, kmax, near6, nr);
      if (cli_close_out(f, path)) rc = CLI_FAIL;
    } else rc = CLI_FAIL;
    // Fig. 5
    sprSeries a[2] = {{"theta_ank", ta, th, n, 0, 1}, {"effective-shape target", ta, des, n, 1, 8}};
    sprSeries b[1] = {{"u while rolling", thr, ur, n, 0, 2}};
    sprSeries c[2] = {{"quasi-stiffness", thr, kqr, n, 0, 3}, {"mechanical (Kp)", th, km, n, 1, 8}};
    sprPanel pn[3] = {{"(a) relative ankle angle over the stance", "t [s]", "theta_ank [rad]", a, 2},
                      {"(b) ankle torque against ankle angle (the non-zero region: the foot rolls)", "theta_ank [rad]", "u [N m/kg]", b, 1},
                      {"quasi-stiffness du/dtheta_ank along the curve, and the mechanical stiffness", "theta_ank [rad]", "[N m/rad/kg]", c, 2}};
    snprintf(path, sizeof path, "%s/fig5_walker_ankle.svg", dir);
    if (cli_study_figure(path, "seed 002 Fig. 5: rocker-foot walker, ankle over one periodic stance", pn, 3) != SPR_OK) rc = CLI_FAIL; // it said why
  }
  free(qa); free(ta); free(th); free(uu); free(uk); free(kq); free(km); free(ur); free(thr); free(kqr); free(des);
  free(wr.s);
  for (int c = 0; c < 3; c++) spr_pendulum_free(&pr[c]);
  if (rc == CLI_OK) // each failure has named its file
    printf("wrote %s/seed002_pendulum.csv, seed002_walker.csv, seed002.json, fig2_pendulum.svg and fig5_walker_ankle.svg in %.2f s\n",
         dir, cli_wall_seconds() - t0);
  return rc;
}
