/* sprung — engine/integrate_sundials.c: error-controlled, variable-step integration with SUNDIALS
 * (SPR_INTEGRATOR_DOPRI5: ARKODE ERKStep, Dormand-Prince 5(4); SPR_INTEGRATOR_BDF: CVODE BDF with
 * a dense Newton solver and a difference-quotient Jacobian).
 *
 * The ODE state is y = (q, qd, x, xd, s, ledger), the ledger being the five integrated power
 * terms (motor and applied work, joint, actuator and ground dissipation), so the energy ledger is
 * integrated to the same tolerance as the motion. The right-hand side is one evaluation of the
 * model with the contacts' stick-slip modes frozen (spr__evaluate(.., 0)); it is a pure function
 * of (t, y), as the solvers require, and what plugins see is what the fixed-step integrators give
 * them: compute() at trial states.
 *
 * Discontinuities are events on SUNDIALS' rootfinder: per contact its penetration (onset and
 * release), per stick-slip contact its switching function (contact/contact_switch.c), per limited
 * joint the distance to each limit. At a root the solver stops, the contact transitions are
 * applied (repeatedly, until the modes settle: a breakaway may re-stick at once, see
 * contact_switch.c) and the solver restarts from the new state (ReInit). Tendon slack is a kink
 * inside the tendon plugin's force law, which the error control resolves; plugins expose no
 * switching functions.
 *
 * Hybrid guards (engine/events.c) stay where they are: they locate a crossing on the length of
 * one spr__step_h call, which here is an error-controlled integration, so the same code serves
 * all four integrators and a guard's handler (adding a constraint, an impact) runs between calls,
 * where it must; the solver notices the changed state and restarts.
 *
 * spr__step_h(h) integrates to t + h (h = opt.timestep, the output period) taking as many internal
 * steps as the tolerances need and returns the dense-output state at t + h. The solver continues
 * across calls unless the state, the inputs, the contact modes or the constraints were changed
 * between them (then it restarts from the data). Everything is allocated in spr__sundials_new;
 * stepping allocates nothing. SUNDIALS' messages go to the data's error text, never to stderr. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "internal.h"
#include "contact_priv.h"
#include "sundials_vector.h"
#include "sprung/events.h"

// internal steps allowed per output interval before the solver gives up
#define MAX_STEPS 200000L
// The smallest relative tolerance used: 100 x the double's unit roundoff (2.2e-14), MATLAB's floor
// for RelTol in its ODE suite (odeset, raised with a warning there too). A relative error below it
// is rounding noise the error estimate cannot see, and ARKODE and CVODE give up on it ("too much
// accuracy requested") once atol is as small; rtol and atol are plain numbers (atol is applied to
// every state component in its own SI unit: rad or m, rad/s or m/s, ...).
#define RTOL_FLOOR (100 * DBL_EPSILON)

enum { ROOT_DEPTH, ROOT_SWITCH, ROOT_LOWER, ROOT_UPPER };

struct sprSundials {
  SUNContext ctx;
  void* mem;
  sprIntegrator kind;
  int n, nroot;
  N_Vector y, atol, ele, ewt;
  SUNMatrix A;
  SUNLinearSolver LS;
  int* root_kind;  // (nroot)
  int* root_index; // contact or joint (nroot)
  int* rootsfound; // (nroot)
  int* mode;       // contact modes scratch (ncontact)
  // the state the solver stands at, to notice changes between calls
  double* rec;
  int nrec, started, need_init;
  // cache: the (t, y) the data was last evaluated at by a callback
  double* cy;
  double ct;
  int cache_ok;
  // the root functions' values at the last right-hand side's (gt, gy). The rootfinder checks
  // each internal step's end, where dopri5's last stage was evaluated at the same state bit for
  // bit, but the outputs in between have moved the data elsewhere: without these that check
  // costs a whole evaluation, about one in nine of a drop's
  double *gy, *gval;
  double gt;
  int g_ok;
  // callback context
  const sprModel* m;
  sprData* d;
  sprStatus rhs_status;
  char rhs_msg[SPR_ERROR_SIZE];
  char msg[256]; // SUNDIALS' last message
  // statistics over the data's life (see spr_integrator_stats)
  long nrhs, nevents, ninit;
  double t_event;
};

// ---------------------------------------------------------------- names

static const char* const kNames[] = {"euler", "rk4", "dopri5", "bdf"};

sprStatus spr_integrator_from_name(const char* name, sprIntegrator* out) {
  if (!name || !out) return SPR_ERR_INVALID;
  for (int i = 0; i < (int)(sizeof kNames / sizeof kNames[0]); i++)
    if (strcmp(name, kNames[i]) == 0) {
      *out = (sprIntegrator)i;
      return SPR_OK;
    }
  return SPR_ERR_INVALID;
}

const char* spr_integrator_name(sprIntegrator in) {
  return (int)in >= 0 && (int)in < (int)(sizeof kNames / sizeof kNames[0]) ? kNames[in] : "?";
}

int spr_integrator_adaptive(sprIntegrator in) { return in == SPR_INTEGRATOR_DOPRI5 || in == SPR_INTEGRATOR_BDF; }

// ---------------------------------------------------------------- state vector

static int state_size(const sprModel* m) { return m->nq + m->nv + 2 * m->nx + m->ns + SPR_NQUAD; }

static void pack(const sprModel* m, const sprData* d, double* y) {
  memcpy(y, d->q, (size_t)m->nq * sizeof(double));
  y += m->nq;
  memcpy(y, d->qd, (size_t)m->nv * sizeof(double));
  y += m->nv;
  memcpy(y, d->x, (size_t)m->nx * sizeof(double));
  y += m->nx;
  memcpy(y, d->xd, (size_t)m->nx * sizeof(double));
  y += m->nx;
  memcpy(y, d->s, (size_t)m->ns * sizeof(double));
  y += m->ns;
  memcpy(y, d->priv->quad, SPR_NQUAD * sizeof(double));
}

static void unpack(const sprModel* m, sprData* d, double t, const double* y) {
  d->time = t;
  memcpy(d->q, y, (size_t)m->nq * sizeof(double));
  if (m->root_type == SPR_ROOT_FLOATING) {
    // the solver integrates the quaternion's four components; the model sees it normalised
    double* qq = d->q + 3;
    double nrm = sqrt(qq[0] * qq[0] + qq[1] * qq[1] + qq[2] * qq[2] + qq[3] * qq[3]);
    if (nrm > 0)
      for (int k = 0; k < 4; k++) qq[k] /= nrm;
  }
  y += m->nq;
  memcpy(d->qd, y, (size_t)m->nv * sizeof(double));
  y += m->nv;
  memcpy(d->x, y, (size_t)m->nx * sizeof(double));
  y += m->nx;
  memcpy(d->xd, y, (size_t)m->nx * sizeof(double));
  y += m->nx;
  memcpy(d->s, y, (size_t)m->ns * sizeof(double));
  y += m->ns;
  memcpy(d->priv->quad, y, SPR_NQUAD * sizeof(double));
}

// what a component of y is, for messages
static void component_name(const sprModel* m, int i, char* out, size_t n) {
  if (i < m->nq) {
    snprintf(out, n, "coordinate '%s' (joint '%s')", m->q_name[i], m->jnt_name[m->q_joint[i]]);
    return;
  }
  i -= m->nq;
  if (i < m->nv) {
    snprintf(out, n, "velocity '%s' (joint '%s')", m->dof_name[i], m->jnt_name[m->dof_joint[i]]);
    return;
  }
  i -= m->nv;
  for (int pass = 0; pass < 2; pass++, i -= m->nx)
    if (i < m->nx) {
      for (int a = 0; a < m->nact; a++)
        if (i >= m->act_xadr[a] && i < m->act_xadr[a] + m->act_plugin[a]->ncoord) {
          snprintf(out, n, "internal %s %d of actuator '%s'", pass ? "velocity" : "coordinate", i - m->act_xadr[a],
                   m->act_name[a]);
          return;
        }
    }
  if (i < m->ns) {
    for (int a = 0; a < m->nact; a++)
      if (i >= m->act_sadr[a] && i < m->act_sadr[a] + m->act_plugin[a]->nstate) {
        snprintf(out, n, "first-order state %d of actuator '%s'", i - m->act_sadr[a], m->act_name[a]);
        return;
      }
  }
  snprintf(out, n, "energy-ledger entry %d", i - m->ns);
}

// ---------------------------------------------------------------- callbacks

static void root_values(const sprSundials* S, double* g);

// make the data's evaluation belong to (t, y), without contact transitions
static int eval_at(sprSundials* S, double t, const double* y) {
  if (S->cache_ok && t == S->ct && memcmp(y, S->cy, (size_t)S->n * sizeof(double)) == 0) return 0;
  unpack(S->m, S->d, t, y);
  sprStatus st = spr__evaluate(S->m, S->d, 0);
  S->nrhs++;
  if (st != SPR_OK) {
    S->cache_ok = 0;
    S->rhs_status = st;
    snprintf(S->rhs_msg, sizeof S->rhs_msg, "%s", S->d->error);
    return -1;
  }
  memcpy(S->cy, y, (size_t)S->n * sizeof(double));
  S->ct = t;
  S->cache_ok = 1;
  return 0;
}

static int rhs(sunrealtype t, N_Vector yv, N_Vector ydv, void* user) {
  sprSundials* S = user;
  const sprModel* m = S->m;
  sprData* d = S->d;
  const double* y = N_VGetArrayPointer(yv);
  double* yd = N_VGetArrayPointer(ydv);
  if (eval_at(S, t, y)) return -1;
  if (S->nroot) {
    root_values(S, S->gval);
    memcpy(S->gy, y, (size_t)S->n * sizeof(double));
    S->gt = t;
    S->g_ok = 1;
  }
  // coordinate rates: qd (as evaluated: prescribed joints follow their trajectory), and for a
  // floating root the origin velocity and dq/dt = 1/2 (0, w) * q with w in the world frame
  int k0 = 0, j0 = 0;
  if (m->root_type == SPR_ROOT_FLOATING) {
    const double* w = d->qd + 3;
    const double* qq = y + 3;
    for (int k = 0; k < 3; k++) yd[k] = d->qd[k];
    yd[3] = -0.5 * (w[0] * qq[1] + w[1] * qq[2] + w[2] * qq[3]);
    yd[4] = 0.5 * (qq[0] * w[0] + w[1] * qq[3] - w[2] * qq[2]);
    yd[5] = 0.5 * (qq[0] * w[1] + w[2] * qq[1] - w[0] * qq[3]);
    yd[6] = 0.5 * (qq[0] * w[2] + w[0] * qq[2] - w[1] * qq[1]);
    k0 = 7;
    j0 = 6;
  }
  for (int k = k0, j = j0; k < m->nq; k++, j++) yd[k] = d->qd[j];
  double* p = yd + m->nq;
  memcpy(p, d->qdd, (size_t)m->nv * sizeof(double));
  p += m->nv;
  memcpy(p, d->xd, (size_t)m->nx * sizeof(double));
  p += m->nx;
  memcpy(p, d->xdd, (size_t)m->nx * sizeof(double));
  p += m->nx;
  memcpy(p, d->sd, (size_t)m->ns * sizeof(double));
  p += m->ns;
  const sprRates* r = &d->priv->rates;
  p[0] = r->P_motor;
  p[1] = r->P_applied;
  p[2] = r->D_joint;
  p[3] = r->D_actuator;
  p[4] = r->D_ground;
  for (int i = 0; i < S->n; i++)
    if (!isfinite(yd[i])) return 1; // recoverable: the solver retries with a smaller step
  return 0;
}

// Difference-quotient Jacobian for CVODE's Newton iteration, column by column with CVODE's own
// increments (sqrt(unit round-off) relative, bounded below through the error weights). Written
// here because CVODE's built-in one clones a vector per call, and stepping must not allocate.
static int jacobian(sunrealtype t, N_Vector yv, N_Vector fy, SUNMatrix J, void* user, N_Vector tmp1, N_Vector tmp2,
                    N_Vector tmp3) {
  (void)tmp2;
  (void)tmp3;
  sprSundials* S = user;
  double* y = N_VGetArrayPointer(yv);
  const double* f0 = N_VGetArrayPointer(fy);
  const double* f1 = N_VGetArrayPointer(tmp1);
  double h = 0;
  CVodeGetCurrentStep(S->mem, &h);
  CVodeGetErrWeights(S->mem, S->ewt);
  const double* w = N_VGetArrayPointer(S->ewt);
  const double uround = 2.220446049250313e-16, srur = sqrt(uround);
  const double fnorm = N_VWrmsNorm(fy, S->ewt);
  const double min_inc = fnorm != 0 ? 1000 * fabs(h) * uround * S->n * fnorm : 1.0;
  for (int j = 0; j < S->n; j++) {
    const double yj = y[j], inc = fmax(srur * fabs(yj), min_inc / w[j]);
    y[j] = yj + inc;
    int rc = rhs(t, yv, tmp1, user);
    y[j] = yj;
    if (rc) return rc;
    double* col = SUNDenseMatrix_Column(J, j);
    for (int i = 0; i < S->n; i++) col[i] = (f1[i] - f0[i]) / inc;
  }
  S->cache_ok = 0;
  return 0;
}

// the root functions of the data's evaluation
static void root_values(const sprSundials* S, double* g) {
  const sprModel* m = S->m;
  const sprData* d = S->d;
  for (int i = 0; i < S->nroot; i++) {
    const int k = S->root_index[i];
    switch (S->root_kind[i]) {
      case ROOT_DEPTH: g[i] = d->con_depth[k]; break;
      case ROOT_SWITCH: g[i] = spr__contact_switch(m, d, k); break;
      case ROOT_LOWER: g[i] = d->q[m->jnt_qadr[k]] - m->jnt_range[2 * k]; break;
      default: g[i] = m->jnt_range[2 * k + 1] - d->q[m->jnt_qadr[k]]; break;
    }
  }
}

static int roots(sunrealtype t, N_Vector yv, sunrealtype* g, void* user) {
  sprSundials* S = user;
  const double* y = N_VGetArrayPointer(yv);
  if (S->g_ok && t == S->gt && memcmp(y, S->gy, (size_t)S->n * sizeof(double)) == 0) {
    memcpy(g, S->gval, (size_t)S->nroot * sizeof(double));
    return 0;
  }
  if (eval_at(S, t, y)) return -1;
  root_values(S, g);
  return 0;
}

static void on_error(int code, const char* module, const char* function, char* msg, void* user) {
  sprSundials* S = user;
  snprintf(S->msg, sizeof S->msg, "%s (%s in %s, code %d)", msg, function, module, code);
}

// ---------------------------------------------------------------- set-up

void spr__sundials_free(sprSundials* S) {
  if (!S) return;
  if (S->mem) {
    if (S->kind == SPR_INTEGRATOR_BDF)
      CVodeFree(&S->mem);
    else
      ERKStepFree(&S->mem);
  }
  if (S->LS) SUNLinSolFree(S->LS);
  if (S->A) SUNMatDestroy(S->A);
  N_Vector v[] = {S->y, S->atol, S->ele, S->ewt};
  for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
    if (v[i]) N_VDestroy(v[i]);
  if (S->ctx) SUNContext_Free(&S->ctx);
  free(S->root_kind);
  free(S->root_index);
  free(S->rootsfound);
  free(S->mode);
  free(S->rec);
  free(S->cy);
  free(S->gy);
  free(S->gval);
  free(S);
}

sprSundials* spr__sundials_new(const sprModel* m, char* err, size_t errsz) {
  sprSundials* S = calloc(1, sizeof *S);
  if (!S) {
    spr__err(err, errsz, "out of memory");
    return NULL;
  }
  S->kind = m->opt.integrator;
  S->n = state_size(m);
  for (int c = 0; c < m->ncontact; c++) S->nroot += 1 + (m->con_params[c].friction == SPR_FRICTION_STICK_SLIP);
  for (int j = 1; j < m->njoint; j++) S->nroot += 2 * (m->jnt_limited[j] && m->jnt_nv[j] > 0);
  S->nrec = 1 + S->n + m->nv + 6 * m->nbody + 4 * m->ncontact;
  const size_t nr = (size_t)S->nroot + 1, nc = (size_t)m->ncontact + 1;
  S->root_kind = calloc(nr, sizeof(int));
  S->root_index = calloc(nr, sizeof(int));
  S->rootsfound = calloc(nr, sizeof(int));
  S->mode = calloc(nc, sizeof(int));
  S->rec = calloc((size_t)S->nrec, sizeof(double));
  S->cy = calloc((size_t)S->n, sizeof(double));
  S->gy = calloc((size_t)S->n, sizeof(double));
  S->gval = calloc(nr, sizeof(double));
  if (!S->root_kind || !S->root_index || !S->rootsfound || !S->mode || !S->rec || !S->cy || !S->gy || !S->gval)
    goto nomem;
  int r = 0;
  for (int c = 0; c < m->ncontact; c++) {
    S->root_kind[r] = ROOT_DEPTH;
    S->root_index[r++] = c;
    if (m->con_params[c].friction == SPR_FRICTION_STICK_SLIP) {
      S->root_kind[r] = ROOT_SWITCH;
      S->root_index[r++] = c;
    }
  }
  for (int j = 1; j < m->njoint; j++)
    if (m->jnt_limited[j] && m->jnt_nv[j] > 0) {
      S->root_kind[r] = ROOT_LOWER;
      S->root_index[r++] = j;
      S->root_kind[r] = ROOT_UPPER;
      S->root_index[r++] = j;
    }

  if (SUNContext_Create(NULL, &S->ctx)) goto nomem;
  // dopri5 on the library's own vector (engine/sundials_vector.c: Debian's NVECTOR_SERIAL is
  // built unoptimised); CVODE's dense linear solver takes only NVECTOR_SERIAL's
  N_Vector (*vec)(sunindextype, SUNContext) = S->kind == SPR_INTEGRATOR_BDF ? N_VNew_Serial : spr__nvector_new;
  S->y = vec(S->n, S->ctx);
  S->atol = vec(S->n, S->ctx);
  S->ele = vec(S->n, S->ctx);
  S->ewt = vec(S->n, S->ctx);
  if (!S->y || !S->atol || !S->ele || !S->ewt) goto nomem;
  // absolute tolerances: atol in the state's own units; the ledger's joules scaled by m g (1 m)
  double* at = N_VGetArrayPointer(S->atol);
  for (int i = 0; i < S->n; i++) at[i] = m->opt.atol;
  for (int i = S->n - SPR_NQUAD; i < S->n; i++) at[i] = m->opt.atol * fmax(m->total_mass, 1e-3) * 9.81;
  N_VConst(0.0, S->y);

  double rtol = m->opt.rtol;
  if (rtol < RTOL_FLOOR) {
    spr__log(SPR_LOG_WARNING,
             "%s: rtol %g is below %.2g (100 x the double's unit roundoff, where the relative error is rounding "
             "noise): using rtol = %.2g",
             spr_integrator_name(S->kind), rtol, RTOL_FLOOR, RTOL_FLOOR);
    rtol = RTOL_FLOOR;
  }
  int fail = 0;
  if (S->kind == SPR_INTEGRATOR_BDF) {
    S->mem = CVodeCreate(CV_BDF, S->ctx);
    if (!S->mem) goto nomem;
    fail |= CVodeSetErrHandlerFn(S->mem, on_error, S);
    fail |= CVodeInit(S->mem, rhs, 0.0, S->y);
    fail |= CVodeSVtolerances(S->mem, rtol, S->atol);
    fail |= CVodeSetUserData(S->mem, S);
    fail |= CVodeSetMaxNumSteps(S->mem, MAX_STEPS);
    S->A = SUNDenseMatrix(S->n, S->n, S->ctx);
    S->LS = S->A ? SUNLinSol_Dense(S->y, S->A, S->ctx) : NULL;
    if (!S->A || !S->LS) goto nomem;
    fail |= CVodeSetLinearSolver(S->mem, S->LS, S->A);
    fail |= CVodeSetJacFn(S->mem, jacobian);
    if (S->nroot) fail |= CVodeRootInit(S->mem, S->nroot, roots);
    // a root at the initial point of a restart is the event just handled, not a new one
    if (S->nroot) fail |= CVodeSetNoInactiveRootWarn(S->mem);
  } else {
    S->mem = ERKStepCreate(rhs, 0.0, S->y, S->ctx);
    if (!S->mem) goto nomem;
    fail |= ERKStepSetErrHandlerFn(S->mem, on_error, S);
    fail |= ERKStepSetTableNum(S->mem, ARKODE_DORMAND_PRINCE_7_4_5);
    fail |= ERKStepSVtolerances(S->mem, rtol, S->atol);
    fail |= ERKStepSetUserData(S->mem, S);
    fail |= ERKStepSetMaxNumSteps(S->mem, MAX_STEPS);
    // cubic Hermite dense output: built from the step ends and their derivatives (the FSAL
    // stage), so an output costs no extra evaluation; higher degrees evaluate the model again
    fail |= ERKStepSetInterpolantDegree(S->mem, 3);
    if (S->nroot) fail |= ERKStepRootInit(S->mem, S->nroot, roots);
    if (S->nroot) fail |= ERKStepSetNoInactiveRootWarn(S->mem);
  }
  if (fail) {
    spr__err(err, errsz, "setting up the %s integrator failed: %s", spr_integrator_name(S->kind),
             S->msg[0] ? S->msg : "SUNDIALS refused an option");
    spr__sundials_free(S);
    return NULL;
  }
  return S;

nomem:
  spr__err(err, errsz, "out of memory (setting up the %s integrator)", spr_integrator_name(S->kind));
  spr__sundials_free(S);
  return NULL;
}

void spr__sundials_invalidate(sprSundials* S) {
  if (S) S->need_init = 1;
}

// the record of a state: time, y, inputs, contact modes and anchors
static void make_record(const sprModel* m, const sprData* d, double* rec) {
  rec[0] = d->time;
  pack(m, d, rec + 1);
  double* p = rec + 1 + state_size(m);
  memcpy(p, d->qfrc_applied, (size_t)m->nv * sizeof(double));
  p += m->nv;
  memcpy(p, d->xfrc_applied, (size_t)6 * m->nbody * sizeof(double));
  p += 6 * m->nbody;
  for (int c = 0; c < m->ncontact; c++) *p++ = d->con_mode[c];
  memcpy(p, d->priv->con_anchor, (size_t)3 * m->ncontact * sizeof(double));
}

sprStatus spr__sundials_finish(const sprModel* m, sprData* d) {
  sprSundials* S = d->priv->sun;
  // the rootfinder evaluated the data at this very output state with no transition due (every
  // switching function kept its sign): that evaluation is the final one
  if (S && S->cache_ok && S->ct == d->time && S->nroot > 0 &&
      memcmp(S->cy, N_VGetArrayPointer(S->y), (size_t)S->n * sizeof(double)) == 0)
    return SPR_OK;
  return spr__evaluate(m, d, 1);
}

void spr__sundials_record(const sprModel* m, sprData* d) {
  sprSundials* S = d->priv->sun;
  if (!S) return;
  // the final evaluation applied a transition the rootfinder did not see (two sign changes
  // within one internal step): the solver must restart from it
  if (memcmp(S->mode, d->con_mode, (size_t)m->ncontact * sizeof(int)) != 0) S->need_init = 1;
  make_record(m, d, S->rec);
}

// (re)start the solver at the data's state
static int restart(sprSundials* S, const sprModel* m, sprData* d, double h0) {
  pack(m, d, N_VGetArrayPointer(S->y));
  S->ninit++;
  S->cache_ok = S->g_ok = 0;
  int fail;
  if (S->kind == SPR_INTEGRATOR_BDF) {
    fail = CVodeReInit(S->mem, d->time, S->y);
  } else {
    fail = ERKStepReInit(S->mem, rhs, d->time, S->y);
    // after an event the last step size is a good first guess (saves the estimate's evaluations)
    if (!fail) fail = ERKStepSetInitStep(S->mem, h0);
  }
  S->started = 1;
  S->need_init = 0;
  return fail;
}

// apply the contact transitions at an event until the modes settle (a breakaway can re-stick).
// A stick-slip element whose switching function the rootfinder found falling to zero takes its
// transition even where the law's strict condition does not yet hold (spr__contact_cross; plane
// contacts: the geometry module's contacts, found anew by ODE at each evaluation, keep the law's
// conditions and with them this boundary case)
static sprStatus transitions(sprSundials* S, const sprModel* m, sprData* d) {
  const int bdf = S->kind == SPR_INTEGRATOR_BDF;
  if ((bdf ? CVodeGetRootInfo(S->mem, S->rootsfound) : ERKStepGetRootInfo(S->mem, S->rootsfound)) != 0)
    memset(S->rootsfound, 0, (size_t)S->nroot * sizeof(int));
  for (int it = 0; it < 4; it++) {
    memcpy(S->mode, d->con_mode, (size_t)m->ncontact * sizeof(int));
    sprStatus st = spr__evaluate(m, d, 1);
    if (st != SPR_OK) return st;
    if (it == 0) {
      int crossed = 0;
      for (int i = 0; i < S->nroot; i++)
        if (S->rootsfound[i] < 0 && S->root_kind[i] == ROOT_SWITCH) {
          const int c = S->root_index[i];
          if (d->con_mode[c] == S->mode[c]) crossed |= spr__contact_cross(m, d, c);
        }
      if (crossed && (st = spr__evaluate(m, d, 0)) != SPR_OK) return st;
    }
    if (memcmp(S->mode, d->con_mode, (size_t)m->ncontact * sizeof(int)) == 0) break;
  }
  return SPR_OK;
}

static sprStatus fail_message(sprSundials* S, const sprModel* m, sprData* d, int flag, double tout) {
  if (S->rhs_status != SPR_OK) {
    sprStatus st = S->rhs_status;
    S->rhs_status = SPR_OK;
    snprintf(d->error, sizeof d->error, "%s", S->rhs_msg);
    return st;
  }
  const int bdf = S->kind == SPR_INTEGRATOR_BDF;
  double t = 0;
  if (bdf)
    CVodeGetCurrentTime(S->mem, &t);
  else
    ERKStepGetCurrentTime(S->mem, &t);
  // the component with the largest weighted error estimate is the one that limited the step
  int worst = 0;
  if ((bdf ? CVodeGetEstLocalErrors(S->mem, S->ele) : ERKStepGetEstLocalErrors(S->mem, S->ele)) == 0 &&
      (bdf ? CVodeGetErrWeights(S->mem, S->ewt) : ERKStepGetErrWeights(S->mem, S->ewt)) == 0) {
    const double *e = N_VGetArrayPointer(S->ele), *w = N_VGetArrayPointer(S->ewt);
    double best = -1;
    for (int i = 0; i < S->n; i++)
      if (fabs(e[i] * w[i]) > best) {
        best = fabs(e[i] * w[i]);
        worst = i;
      }
  }
  char comp[160];
  component_name(m, worst, comp, sizeof comp);
  const char* what;
  const char* fix;
  if (flag == (bdf ? CV_TOO_MUCH_WORK : ARK_TOO_MUCH_WORK)) {
    what = "too many internal steps in one output interval";
    fix = bdf ? "loosen rtol/atol or shorten the output period (dt)"
              : "the model is stiff for dopri5: use --integrator bdf, loosen rtol/atol, or shorten the output period "
                "(dt)";
  } else if (flag == (bdf ? CV_ERR_FAILURE : ARK_ERR_FAILURE) || flag == (bdf ? CV_CONV_FAILURE : ARK_CONV_FAILURE) ||
             flag == (bdf ? CV_TOO_CLOSE : ARK_TOO_CLOSE)) {
    what = "the step size fell to its lower limit (step size underflow)";
    fix = bdf ? "the model is too stiff or discontinuous there: check that component's stiffness, loosen rtol/atol"
              : "use --integrator bdf for stiff models, loosen rtol/atol, or check that component's stiffness";
  } else {
    what = "the solver failed";
    fix = "check the model";
  }
  char buf[768];
  int len = snprintf(buf, sizeof buf, "integrator %s failed at t = %.9g s: %s, limited by %s; %s [SUNDIALS: %s]",
                     spr_integrator_name(S->kind), t, what, comp, fix, S->msg[0] ? S->msg : "no message");
  (void)tout;
  size_t k = len < 0 ? 0 : (size_t)len < sizeof d->error ? (size_t)len : sizeof d->error - 1;
  memcpy(d->error, buf, k);
  d->error[k] = 0;
  S->need_init = 1;
  return SPR_ERR_DIVERGED;
}

sprStatus spr__sundials_step(const sprModel* m, sprData* d, double h) {
  struct sprDataPriv* p = d->priv;
  if (!p->sun) {
    char msg[256];
    p->sun = spr__sundials_new(m, msg, sizeof msg);
    if (!p->sun) {
      snprintf(d->error, sizeof d->error, "%s", msg);
      return SPR_ERR_NOMEM;
    }
  }
  sprSundials* S = p->sun;
  S->m = m;
  S->d = d;
  S->cache_ok = 0; // the root values stay: a changed input or state restarts the solver, which drops them
  S->rhs_status = SPR_OK;
  S->msg[0] = 0;
  const double tout = d->time + h;
  const int bdf = S->kind == SPR_INTEGRATOR_BDF;
  // continue only from the very state the last call left (same inputs, modes, no constraints)
  double hlast = 0;
  if (S->started) {
    if (bdf)
      CVodeGetLastStep(S->mem, &hlast);
    else
      ERKStepGetLastStep(S->mem, &hlast);
  }
  int fresh = !S->started || S->need_init || spr_constraint_count(d) > 0;
  if (!fresh) {
    // compare with the record field by field (cy is free scratch until the first callback)
    const double* r = S->rec;
    const int n = state_size(m);
    fresh = r[0] != d->time;
    r += 1;
    pack(m, d, S->cy);
    if (!fresh) fresh = memcmp(r, S->cy, (size_t)n * sizeof(double)) != 0;
    r += n;
    if (!fresh) fresh = memcmp(r, d->qfrc_applied, (size_t)m->nv * sizeof(double)) != 0;
    r += m->nv;
    if (!fresh) fresh = memcmp(r, d->xfrc_applied, (size_t)6 * m->nbody * sizeof(double)) != 0;
    r += 6 * m->nbody;
    for (int c = 0; c < m->ncontact && !fresh; c++) fresh = r[c] != d->con_mode[c];
    r += m->ncontact;
    if (!fresh) fresh = memcmp(r, p->con_anchor, (size_t)3 * m->ncontact * sizeof(double)) != 0;
  }
  if (fresh && restart(S, m, d, hlast > 0 ? fmin(hlast, h) : 0.0)) return fail_message(S, m, d, -99, tout);

  double t = d->time;
  for (;;) {
    int flag = bdf ? CVode(S->mem, tout, S->y, &t, CV_NORMAL) : ERKStepEvolve(S->mem, tout, S->y, &t, ARK_NORMAL);
    if (flag < 0) return fail_message(S, m, d, flag, tout);
    if (flag != (bdf ? CV_ROOT_RETURN : ARK_ROOT_RETURN)) break;
    // an event: apply the transitions at the located state and restart from it
    S->nevents++;
    S->t_event = t;
    unpack(m, d, t, N_VGetArrayPointer(S->y));
    sprStatus st = transitions(S, m, d);
    if (st != SPR_OK) return st;
    if (bdf)
      CVodeGetLastStep(S->mem, &hlast);
    else
      ERKStepGetLastStep(S->mem, &hlast);
    if (tout - t <= 1e-14 * fmax(1.0, fabs(tout))) { // the event is the output point
      S->need_init = 1;
      break;
    }
    if (restart(S, m, d, fmin(hlast, tout - t))) return fail_message(S, m, d, -99, tout);
  }
  unpack(m, d, tout, N_VGetArrayPointer(S->y));
  d->time = tout;
  // the solver's copies of the prescribed coordinates only follow their trajectories to the
  // tolerance; the data holds the trajectories' values, as every evaluation does. Without this
  // the output state differs from the one last evaluated, the next call sees a changed state
  // and restarts the solver: at every output, for a motion-input walk
  if (m->priv->npresc) spr__prescribed_state(m, d);
  memcpy(S->mode, d->con_mode, (size_t)m->ncontact * sizeof(int));
  return SPR_OK;
}

// ---------------------------------------------------------------- statistics

sprStatus spr_integrator_stats(const sprData* d, sprIntegratorStats* out) {
  if (!d || !out) return SPR_ERR_INVALID;
  memset(out, 0, sizeof *out);
  const sprSundials* S = d->priv ? d->priv->sun : NULL;
  if (!S) return SPR_OK;
  out->evaluations = S->nrhs;
  out->events = S->nevents;
  out->restarts = S->ninit;
  out->last_event_time = S->nevents ? S->t_event : NAN;
  return SPR_OK;
}

// ---------------------------------------------------------------- integrate to a time

sprStatus spr_integrate_to(const sprModel* m, sprData* d, double t_end) {
  if (!m || !d) return SPR_ERR_INVALID;
  if (!isfinite(t_end) || t_end < d->time) {
    snprintf(d->error, sizeof d->error, "spr_integrate_to: end time %g s is before the current time %g s", t_end,
             d->time);
    return SPR_ERR_INVALID;
  }
  if (spr_integrator_adaptive(m->opt.integrator)) return t_end > d->time ? spr__step_h(m, d, t_end - d->time) : SPR_OK;
  const double dt = m->opt.timestep;
  while (t_end - d->time > 1e-9 * dt) {
    // the last step is shortened to land on t_end
    double h = t_end - d->time < 1.000001 * dt ? t_end - d->time : dt;
    sprStatus st = spr__step_h(m, d, h);
    if (st != SPR_OK) return st;
  }
  return SPR_OK;
}
