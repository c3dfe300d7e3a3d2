/* sprung — actuators/tendon.c: muscle-tendon units (as in BioBiped-class robots). A cable in
 * series with a linear extension spring spans one joint ("tendon") or two ("tendon2",
 * biarticular); its far end is fixed (passive) or wound by a geared motor through a pulley
 * (active). Model and parameters: docs/guide/actuators.md; the BioBiped1 design it follows:
 * docs/biobiped1.md section 2.
 *
 *   path length change   dl(q) = sum_j dl_j(q_j)           (per joint: pulley or lever)
 *   spring elongation    s = dl(q) + pretension/k + u        (u: cable wound in by the motor, m)
 *   cable tension        F = max(0, k s + (c + lambda s) s_dot) if s > 0, else 0   (pulls only, no damping while
 *                        slack; lambda: damping proportional to the stretch, the form of seed 003's contact law)
 *   at the joint         F_j = F exp(mu wrap sat(v / v_s)),  v = dl_dot   (capstan friction on guides)
 *   joint torque         tau_j = -F_j dl_j/dq_j              (virtual work)
 *   pulley: dl_j = sign r (q - q0)
 *   lever:  phi = phi0 + sign (q - q0), l(phi) = sqrt(r^2 + L^2 - 2 r L cos phi), dl_j = l(phi) - l(phi0)
 *
 * The motor is actuators/motor.h in cable units: u = r_motor theta / (N ratio), i.e. motor.h's
 * z_e = ratio / r_motor, so z = N ratio / r_motor (1/m), reflected mass B = z^2 (J_rotor + J_gear):
 *   B u_dd = z^2 kp (u_d - u) - z^2 kd u_dot - z^2 b u_dot - F + F_g
 * F_g: gearbox friction on the cable load (output side, motor.h), opposing u_dot.
 * Capstan (Euler-Eytelwein): the cable slides over fixed guides (total wrap angle `wrap`, friction
 * coefficient `mu`) between the spring and the joint at the speed v = dl_dot; the joint side
 * carries the higher tension when the joint pulls the cable out (v > 0), the lower one when the
 * spring pulls it back. sat = clamp to [-1, 1] regularises the direction below v_s. The guides
 * dissipate (F_j - F) v >= 0.
 * The setpoint u_d is this plugin's own static solution of "deliver `hold` at q = target".
 *
 * Both plugin tables live here because they share every line of physics; tendon2's parameter
 * list is tendon's followed by the second joint's geometry, so one code path serves both. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "motor.h"
#include "plugin_util.h"
#include "sprung/plugin.h"
#include "sprung/tendon.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

enum {
  P_K,
  P_C,
  P_PRE,
  P_ACTIVE,
  P_SIGN,
  P_Q0,
  P_GEOM,
  P_R,
  P_L,
  P_PHI0,
  P_TARGET,
  P_HOLD,
  P_RM,
  P_NG,
  P_JR,
  P_JG,
  P_RATIO,
  P_KP,
  P_KD,
  P_B,
  P_TMAX,
  P_TLIM,
  P_ETA,
  P_ETAB,
  P_TC,
  P_WS,
  P_MU,
  P_WRAP,
  P_VS,
  P_LAMBDA,
  P_N1,
  // tendon2 only: the second joint
  P2_SIGN = P_N1,
  P2_Q0,
  P2_GEOM,
  P2_R,
  P2_L,
  P2_PHI0,
  P2_TARGET,
  P_N2
};

// per-joint parameter indices: sign, q0, geom, r, L, phi0, target
enum { G_SIGN, G_Q0, G_GEOM, G_R, G_L, G_PHI0, G_TARGET, G_N };
static const int kGeo[2][G_N] = {{P_SIGN, P_Q0, P_GEOM, P_R, P_L, P_PHI0, P_TARGET},
                                 {P2_SIGN, P2_Q0, P2_GEOM, P2_R, P2_L, P2_PHI0, P2_TARGET}};

#define JOINT_PARAMS(S, J) \
  {"sign" S, "", NAN, -1, 1, "+1: increasing " J " angle stretches the tendon; -1: decreasing stretches it"}, \
      {"q0" S,    "rad",    NAN, \
       -INFINITY, INFINITY, J " angle at which the tendon is just taut (no pretension, no take-up)"}, \
      {"geom" S, "", 0, 0, 1, "0: constant moment arm r (pulley); 1: lever, hole at r, cable anchor at L"}, \
      {"r" S, "m", NAN, 0, INFINITY, "moment arm / pulley radius / hole distance from the axis, > 0"}, \
      {"L" S, "m", 0, 0, INFINITY, "lever: distance from the axis of the cable's other end (anchor or routing pulley)"}, \
      {"phi0" S, "rad", M_PI / 2, 0, M_PI, "lever: angle between axis->hole and axis->anchor at q = q0, in (0, pi)"}, \
  { \
    "target" S, "rad", 0, -INFINITY, INFINITY, "active: " J " angle the motor holds" \
  }

#define COMMON_PARAMS \
  {"k", "N/m", NAN, 0, INFINITY, "spring stiffness (URDF/CLI also take N/mm)"}, \
      {"c", "N*s/m", 0, 0, INFINITY, "spring damping; acts only while taut and never pushes"}, \
      {"pretension", "N", 0, 0, INFINITY, "spring force at q = q0 without motor take-up"}, \
      {"active", "", 0, 0, 1, "1: a geared motor winds the cable (PD in motor space); 0: cable end fixed"}, \
      JOINT_PARAMS("", "joint"), \
      {"hold",    "N*m",    0, \
       -INFINITY, INFINITY, "active: torque the tendon delivers at rest at q = target (tendon2: first joint)"}, \
      {"r_motor", "m", 0, 0, INFINITY, "active: radius of the motor pulley winding the cable, > 0"}, \
      {"N", "", 0, 0, INFINITY, "active: gear ratio, > 0"}, \
      {"J_rotor", "kg*m^2", 0, 0, INFINITY, "active: rotor inertia (J_rotor + J_gear > 0)"}, \
      {"J_gear", "kg*m^2", 0, 0, INFINITY, "active: gearbox inertia at the motor shaft"}, \
      {"ratio", "", 1, 0, INFINITY, "active: reduction between gearbox output and motor pulley"}, \
      {"kp", "N*m/rad", 0, 0, INFINITY, "active: PD stiffness at the motor shaft, > 0"}, \
      {"kd", "N*m*s/rad", 0, 0, INFINITY, "active: PD damping at the motor shaft"}, \
      {"b", "N*m*s/rad", 0, 0, INFINITY, "active: viscous friction at the motor shaft"}, \
      {"tau_max", "N*m", INFINITY, 0, INFINITY, "active: saturation of the motor torque at the gearbox output"}, \
      {"tau_limit", "N*m",    INFINITY, \
       0,           INFINITY, "active: gearbox torque limit for the 'load' channel (default: none)"}, \
      SPR_GEAR_LOSS_ROWS("active: "), \
      {"mu", "", 0, 0, INFINITY, "friction coefficient of the cable on its fixed guides (capstan); 0: none"}, \
      {"wrap", "rad", 0, 0, INFINITY, "total wrap angle of the cable over fixed guides between spring and joint"}, \
      {"v_s", "m/s", 5e-3, 0, INFINITY, "cable speed below which the capstan friction is regularised linearly, > 0"}, \
  { \
    "lambda", "N*s/m^2", 0, 0, INFINITY, "spring damping proportional to the stretch: (c + lambda s) s_dot; 0: none" \
  }

static const sprParam params1[P_N1] = {COMMON_PARAMS};
static const sprParam params2[P_N2] = {COMMON_PARAMS, JOINT_PARAMS("_2", "second joint")};

static const char* const extra1[] = {"force", "stretch", "arm", "stiffness", "takeup", "load"};
static const char* const extra2[] = {"force", "stretch", "arm", "arm_2", "stiffness", "stiffness_2"};

// ---------------------------------------------------------------- the model

typedef struct {
  int lever;
  double sign, q0, r, L, phi0, l0;
} Geo;

typedef struct {
  int nj, active;
  Geo geo[2];
  double k, c, lambda, pre_s, hold, target[2];
  double mu_wrap, v_s; // capstan: mu x wrap, regularisation speed (m/s)
  sprMotor mot;
  double z_e; // ratio / r_motor, 1/m
} Tendon;

static double lever_len(double r, double L, double phi) { return sqrt(r * r + L * L - 2 * r * L * cos(phi)); }

static void load(const double* p, int nj, Tendon* t) {
  memset(t, 0, sizeof *t);
  t->nj = nj;
  t->active = p[P_ACTIVE] > 0.5;
  t->k = p[P_K];
  t->c = p[P_C];
  t->lambda = p[P_LAMBDA];
  t->pre_s = t->k > 0 ? p[P_PRE] / t->k : 0;
  t->hold = p[P_HOLD];
  for (int j = 0; j < nj; j++) {
    const int* gi = kGeo[j];
    Geo* g = &t->geo[j];
    g->lever = p[gi[G_GEOM]] > 0.5;
    g->sign = p[gi[G_SIGN]];
    g->q0 = p[gi[G_Q0]];
    g->r = p[gi[G_R]];
    g->L = p[gi[G_L]];
    g->phi0 = p[gi[G_PHI0]];
    g->l0 = g->lever ? lever_len(g->r, g->L, g->phi0) : 0;
    t->target[j] = p[gi[G_TARGET]];
  }
  t->mot.N = p[P_NG];
  t->z_e = p[P_RM] > 0 ? p[P_RATIO] / p[P_RM] : 0; // used only when active (validate: r_motor > 0)
  t->mot.z_e = t->z_e;
  t->mot.J_rotor = p[P_JR];
  t->mot.J_gear = p[P_JG];
  t->mot.kp = p[P_KP];
  t->mot.kd = p[P_KD];
  t->mot.b = p[P_B];
  t->mot.tau_max = p[P_TMAX];
  t->mot.eta = p[P_ETA];
  t->mot.eta_back = p[P_ETAB];
  t->mot.tau_c = p[P_TC];
  t->mot.w_s = p[P_WS];
  t->mu_wrap = p[P_MU] * p[P_WRAP];
  t->v_s = p[P_VS];
}

// path length change dl, dl/dq and d2l/dq2 of one joint's span
static void geo_eval(const Geo* g, double q, double* dl, double* g1, double* g2) {
  if (!g->lever) {
    *dl = g->sign * g->r * (q - g->q0);
    *g1 = g->sign * g->r;
    *g2 = 0;
    return;
  }
  double phi = g->phi0 + g->sign * (q - g->q0), rl = g->r * g->L;
  double l = lever_len(g->r, g->L, phi);
  // l - l0 = 2 r L (cos phi0 - cos phi) / (l + l0), written without cancellation near q0
  *dl = 4 * rl * sin(0.5 * (phi + g->phi0)) * sin(0.5 * (phi - g->phi0)) / (l + g->l0);
  double dphi = rl * sin(phi) / l; // dl/dphi; dphi/dq = sign
  *g1 = g->sign * dphi;
  *g2 = rl * cos(phi) / l - dphi * dphi / l;
}

// the cable force the motor can deliver at most (saturation), N
static double force_limit(const Tendon* t) { return t->mot.tau_max * t->z_e; }

// static solution at q = target: required force, take-up at which the tendon carries it, and
// the PD setpoint that balances it (B u_dd = 0 with u_dot = 0). Returns 0, or an error code
// (1: hold has the wrong direction or the arm is zero, 2: beyond the motor's limit, 3: kp = 0).
static int setpoint(const Tendon* t, double* F_req, double* u_eq, double* u_d) {
  double g1 = 0, g2, sum = 0;
  for (int j = 0; j < t->nj; j++) {
    double dlj, gj;
    geo_eval(&t->geo[j], t->target[j], &dlj, &gj, &g2);
    sum += dlj;
    if (j == 0) g1 = gj;
  }
  double F = 0;
  if (t->hold != 0) {
    if (g1 == 0) return 1;
    F = -t->hold / g1; // tau_1 = -F dl/dq_1
    if (!(F > 0)) return 1;
  }
  *F_req = F;
  *u_eq = F / t->k - sum - t->pre_s;
  double kpz = spr_motor_kp_joint(&t->mot);
  if (F > 0 && !(kpz > 0)) return 3;
  if (F > force_limit(t)) return 2;
  *u_d = *u_eq + (F > 0 ? F / kpz : 0);
  return 0;
}

typedef struct {
  double dl, g[2], h[2], s, sd, Fs, F;
  double v;    // dl_dot: the cable's speed over the guides, m/s
  double fac;  // capstan factor exp(mu wrap sat(v / v_s)); F fac is the tension at the joint
  double dfac; // d fac / d v (0 outside the regularisation band)
} Eval;

// tendon state at (q, qd) with take-up (u, ud)
static void tendon_eval(const Tendon* t, const double* q, const double* qd, double u, double ud, Eval* e) {
  memset(e, 0, sizeof *e);
  for (int j = 0; j < t->nj; j++) {
    double dlj;
    geo_eval(&t->geo[j], q[j], &dlj, &e->g[j], &e->h[j]);
    e->dl += dlj;
    e->sd += e->g[j] * qd[j];
  }
  e->v = e->sd;
  e->fac = 1;
  if (t->mu_wrap > 0) {
    double x = e->v / t->v_s;
    int band = fabs(x) < 1;
    if (!band) x = x > 0 ? 1 : -1;
    e->fac = exp(t->mu_wrap * x);
    e->dfac = band ? e->fac * t->mu_wrap / t->v_s : 0;
  }
  e->s = e->dl + t->pre_s + u;
  e->sd += ud;
  if (e->s > 0) {
    e->Fs = t->k * e->s;
    e->F = fmax(0.0, e->Fs + (t->c + t->lambda * e->s) * e->sd); // lambda = 0: c exactly
  }
}

// ---------------------------------------------------------------- validation

static int validate(const double* p, int nj, const sprJointInfo* joints, char* err, size_t n) {
  const sprParam* tab = nj == 2 ? params2 : params1;
  int np = nj == 2 ? P_N2 : P_N1;
  // every value finite (the torque limits may be infinite) and inside its declared range
  for (int k = 0; k < np; k++)
    if (isnan(p[k]) || (isinf(p[k]) && k != P_TMAX && k != P_TLIM) || p[k] < tab[k].min || p[k] > tab[k].max)
      return act_fail(err, n, "parameter '%s' = %g is not a finite number in [%g, %g]", tab[k].name, p[k], tab[k].min,
                      tab[k].max);
  if (!(p[P_K] > 0)) return act_fail(err, n, "parameter 'k' must be > 0 (got %g N/m)", p[P_K]);
  if (!(p[P_VS] > 0)) return act_fail(err, n, "parameter 'v_s' must be > 0 m/s (got %g)", p[P_VS]);
  if (p[P_MU] * p[P_WRAP] > 20)
    return act_fail(err, n, "parameters 'mu' x 'wrap' = %g: a capstan ratio exp(%g) is not a cable on guides",
                    p[P_MU] * p[P_WRAP], p[P_MU] * p[P_WRAP]);
  if (p[P_ACTIVE] != 0 && p[P_ACTIVE] != 1) return act_fail(err, n, "parameter 'active' must be 0 or 1");
  for (int j = 0; j < nj; j++) {
    const int* gi = kGeo[j];
    if (joints && joints[j].prismatic)
      return act_fail(err, n, "joint '%s' is prismatic; a tendon spans rotary joints",
                      joints[j].name ? joints[j].name : "?");
    if (p[gi[G_SIGN]] != 1 && p[gi[G_SIGN]] != -1)
      return act_fail(err, n, "parameter '%s' must be +1 or -1 (got %g)", tab[gi[G_SIGN]].name, p[gi[G_SIGN]]);
    if (p[gi[G_GEOM]] != 0 && p[gi[G_GEOM]] != 1)
      return act_fail(err, n, "parameter '%s' must be 0 (pulley) or 1 (lever)", tab[gi[G_GEOM]].name);
    double r = p[gi[G_R]];
    if (!(r > 0)) return act_fail(err, n, "parameter '%s' must be > 0 (got %g m)", tab[gi[G_R]].name, r);
    if (p[gi[G_GEOM]] == 1) {
      double L = p[gi[G_L]], phi0 = p[gi[G_PHI0]];
      if (!(L > 0) || !(fabs(L - r) > 1e-6 * (L + r)))
        return act_fail(err, n, "parameter '%s' = %g m must be > 0 and differ from the hole distance %g m (lever)",
                        tab[gi[G_L]].name, L, r);
      if (!(phi0 > 0 && phi0 < M_PI))
        return act_fail(err, n, "parameter '%s' must be in (0, pi) (lever)", tab[gi[G_PHI0]].name);
    }
  }
  if (p[P_ACTIVE] == 0) {
    if (p[P_HOLD] != 0) return act_fail(err, n, "parameter 'hold' needs a motor (active = 1)");
    return 0;
  }
  if (!(p[P_RM] > 0)) return act_fail(err, n, "parameter 'r_motor' must be > 0");
  if (!(p[P_NG] > 0)) return act_fail(err, n, "parameter 'N' must be > 0");
  if (!(p[P_RATIO] > 0)) return act_fail(err, n, "parameter 'ratio' must be > 0");
  if (!(p[P_KP] > 0)) return act_fail(err, n, "parameter 'kp' must be > 0 (the motor's position loop holds the cable)");
  if (!(p[P_JR] + p[P_JG] > 0))
    return act_fail(err, n, "parameters 'J_rotor' + 'J_gear' must be > 0 (the motor's inertia)");
  if (!(p[P_TMAX] > 0)) return act_fail(err, n, "parameter 'tau_max' must be > 0");
  if (!(p[P_TLIM] > 0)) return act_fail(err, n, "parameter 'tau_limit' must be > 0");
  if (spr_motor_check_losses(p[P_ETA], p[P_ETAB], p[P_WS], err, n)) return 1;
  Tendon t;
  load(p, nj, &t);
  double F, ueq, ud;
  switch (setpoint(&t, &F, &ueq, &ud)) {
    case 1:
      return act_fail(err, n,
                      "parameter 'hold' = %g N m: the tendon can only pull; at target it gives torques of the "
                      "opposite sign (or has no moment arm)",
                      p[P_HOLD]);
    case 2:
      return act_fail(err, n,
                      "parameter 'hold' = %g N m needs a cable force of %g N, above the motor's limit 'tau_max' "
                      "(%g N)",
                      p[P_HOLD], F, force_limit(&t));
    case 3: return act_fail(err, n, "parameter 'hold' != 0 needs 'kp' > 0");
    default: break;
  }
  return 0;
}

// ---------------------------------------------------------------- callbacks

// static equilibrium take-up at joint angles q: the PD (saturated) balances the cable force
static double rest_takeup(const Tendon* t, const double* q) {
  double u_d, F, ueq;
  if (setpoint(t, &F, &ueq, &u_d)) u_d = 0; // validated before use; keep init total
  double A = t->pre_s, g1, g2;
  for (int j = 0; j < t->nj; j++) {
    double dlj;
    geo_eval(&t->geo[j], q[j], &dlj, &g1, &g2);
    A += dlj;
  }
  if (A + u_d <= 0) return u_d; // slack at the setpoint: the PD rests there
  double kpz = spr_motor_kp_joint(&t->mot);
  double u = (kpz * u_d - t->k * A) / (kpz + t->k);
  if (kpz * (u_d - u) > force_limit(t)) u = force_limit(t) / t->k - A; // saturated: F = limit
  return u;
}

static void init(const sprActuatorInit* io) {
  Tendon t;
  load(io->ctx.p, io->ctx.njoint, &t);
  io->x[0] = t.active ? rest_takeup(&t, io->ctx.q) : 0;
  io->xd[0] = 0;
}

// The instance block (zeroed by spr_data_reset): the parameters as loaded and the static
// setpoint, both functions of the parameters alone, which a compiled model never changes;
// compute() makes them on its first call instead of at each evaluation (a quarter of its cost)
typedef struct {
  int ready, sp_fail;
  Tendon t;
  double F_req, u_eq, u_d;
} Cache;

static const Cache* cache_of(const sprActuatorContext* ctx) {
  Cache* c = ctx->user;
  if (!c->ready) {
    load(ctx->p, ctx->njoint, &c->t);
    c->sp_fail = c->t.active ? setpoint(&c->t, &c->F_req, &c->u_eq, &c->u_d) : 0;
    c->ready = 1;
  }
  return c;
}

static void compute(const sprActuatorCompute* io) {
  const Cache* cache = cache_of(&io->ctx);
  const Tendon* t = &cache->t;
  sprActuatorTelemetry* out = io->out;
  double u = t->active ? io->x[0] : 0, ud = t->active ? io->xd[0] : 0;
  Eval e;
  tendon_eval(t, io->ctx.q, io->ctx.qd, u, ud, &e);
  const double Fj = e.F * e.fac; // tension at the joint
  for (int j = 0; j < t->nj; j++) out->tau[j] = -Fj * e.g[j];
  out->tau_elastic = e.Fs;
  out->E_elastic = e.s > 0 ? 0.5 * t->k * e.s * e.s : 0;
  // (c + lambda s) s_dot^2, or -Fs s_dot >= 0 where the clamp acts; the guides (Fj - F) v >= 0
  out->P_dissipated = (e.F - e.Fs) * e.sd + (Fj - e.F) * e.v;
  // exact -d tau/dq at this state (qd, u, u_dot held): F = k s + (c + lambda s) s_dot depends on q
  // through s (slope dl/dq) and s_dot (slope d2l/dq2 qd), the capstan factor through v (same slope)
  double K[2] = {0, 0};
  if (e.F > 0)
    for (int j = 0; j < t->nj; j++) {
      double dv = e.h[j] * io->ctx.qd[j];
      K[j] =
          (((t->k + t->lambda * e.sd) * e.g[j] + (t->c + t->lambda * e.s) * dv) * e.fac + e.F * e.dfac * dv) * e.g[j] +
          Fj * e.h[j];
    }
  double* x = out->extra;
  x[0] = Fj;
  x[1] = e.s;
  if (t->nj == 2) {
    x[2] = -e.g[0];
    x[3] = -e.g[1];
    x[4] = K[0];
    x[5] = K[1];
  } else {
    x[2] = -e.g[0];
    x[3] = K[0];
    x[4] = u;
  }
  if (!t->active) {
    io->xdd[0] = 0;
    return; // tau_gearbox and tau_motor stay NAN: no motor
  }
  const double u_d = cache->sp_fail ? 0 : cache->u_d; // a failure cannot happen after validate
  double Fm = spr_motor_torque(&t->mot, u_d, u, ud);
  double Ff = spr_motor_friction(&t->mot, ud) + spr_motor_gear_friction(&t->mot, e.F, 0, ud);
  double B = spr_motor_inertia(&t->mot);
  io->xdd[0] = (Fm + Ff - e.F) / B;
  out->E_kinetic = 0.5 * B * ud * ud;
  out->P_motor = Fm * ud;
  out->P_dissipated += -Ff * ud;
  out->tau_motor = Fm / t->z_e;    // motor torque at the gearbox output
  out->tau_gearbox = e.F / t->z_e; // cable load on the gearbox output: F r_motor / ratio
  if (t->nj == 1) x[5] = fabs(out->tau_gearbox) / io->ctx.p[P_TLIM];
}

const sprActuatorPlugin spr_actuator_tendon = {
    SPR_PLUGIN_TABLE_HEADER,
    .name = "tendon",
    .summary = "muscle-tendon unit on one joint: cable + spring, pulley or lever, passive or motor-wound",
    .njoint = 1,
    .ncoord = 1,
    .nparam = P_N1,
    .params = params1,
    .nextra = 6,
    .extra_names = extra1,
    .instance_size = sizeof(Cache),
    .validate = validate,
    .init = init,
    .compute = compute,
};

const sprActuatorPlugin spr_actuator_tendon2 = {
    SPR_PLUGIN_TABLE_HEADER,
    .name = "tendon2",
    .summary = "biarticular muscle-tendon unit on two joints: cable + spring, passive or motor-wound",
    .njoint = 2,
    .ncoord = 1,
    .nparam = P_N2,
    .params = params2,
    .nextra = 6,
    .extra_names = extra2,
    .instance_size = sizeof(Cache),
    .validate = validate,
    .init = init,
    .compute = compute,
};

// ---------------------------------------------------------------- public static API

// the registry holds copies of the tables, so a tendon is recognised by its callback
static int njoint_of(const sprActuatorPlugin* plugin) {
  return plugin && plugin->compute == compute && (plugin->njoint == 1 || plugin->njoint == 2) ? plugin->njoint : 0;
}

sprStatus spr_tendon_setpoint(const sprActuatorPlugin* plugin, const double* params, double* takeup_eq,
                              double* takeup_set, char* err, size_t errsz) {
  int nj = njoint_of(plugin);
  if (!nj || !params) {
    act_fail(err, errsz, "not a tendon or tendon2 plugin");
    return SPR_ERR_INVALID;
  }
  if (validate(params, nj, NULL, err, errsz)) return SPR_ERR_INVALID;
  Tendon t;
  load(params, nj, &t);
  double F = 0, ueq = 0, ud = 0;
  if (t.active) setpoint(&t, &F, &ueq, &ud);
  if (takeup_eq) *takeup_eq = ueq;
  if (takeup_set) *takeup_set = ud;
  return SPR_OK;
}

sprStatus spr_tendon_eval(const sprActuatorPlugin* plugin, const double* params, const double* q, const double* takeup,
                          sprTendonState* out, char* err, size_t errsz) {
  if (!out || !q) {
    act_fail(err, errsz, "q and out must not be NULL");
    return SPR_ERR_INVALID;
  }
  double ueq;
  sprStatus st = spr_tendon_setpoint(plugin, params, &ueq, NULL, err, errsz);
  if (st != SPR_OK) return st;
  Tendon t;
  load(params, njoint_of(plugin), &t);
  double u = !t.active ? 0 : takeup ? *takeup : ueq;
  double qd[2] = {0, 0};
  Eval e;
  tendon_eval(&t, q, qd, u, 0, &e);
  memset(out, 0, sizeof *out);
  out->njoint = t.nj;
  out->taut = e.s > 0;
  out->length = e.dl;
  out->stretch = e.s;
  out->force = e.F;
  out->takeup = u;
  for (int i = 0; i < t.nj; i++) {
    out->tau[i] = -e.F * e.g[i];
    out->arm[i] = -e.g[i];
    if (!out->taut) continue;
    for (int j = 0; j < t.nj; j++) out->K[i * t.nj + j] = t.k * e.g[i] * e.g[j] + (i == j ? e.F * e.h[i] : 0);
  }
  return SPR_OK;
}
