/* sprung — engine/hybrid.h: the private state of guards and point constraints, shared by
 * engine/constraints.c and engine/events.c. One sprHybrid lives in every data (allocated by
 * spr_data_new with all its scratch, so stepping never allocates). */
#ifndef SPRUNG_HYBRID_H
#define SPRUNG_HYBRID_H

#include "internal.h"
#include "sprung/events.h"

// rows: a pin or a roll gives at most three
enum { SPR_HYB_MAXROWS = 3 * SPR_MAX_CONSTRAINTS };

typedef struct sprCon {
  int used;
  char name[32];
  sprConstraintType type;
  int body;
  double pos[3];     // body frame
  double anchor[3];  // PIN: world anchor
  int axes;          // PIN: bit mask of world axes
  double radius;     // ROLL
  double force[3];   // force on the body from the last evaluation, world
  double impulse[3]; // impulse of the last spr_impact, world
} sprCon;

typedef struct sprGuard {
  int used, enabled;
  char name[32];
  sprGuardFn fn;
  void* user;
  int dir;
} sprGuard;

struct sprHybrid {
  int nv, nq, nx, ns, nc;
  sprCon con[SPR_MAX_CONSTRAINTS];
  int ncon;         // active constraints
  double baumgarte; // rad/s
  sprGuard guard[SPR_MAX_GUARDS];
  double event_tol; // s
  int have_qfrc;    // qfrc is non-zero
  // constraint rows and solve scratch (SPR_HYB_MAXROWS rows)
  double* J;    // (rows x nv)
  double* W;    // M^-1 J^T, stored by rows (rows x nv)
  double* A;    // (rows x rows)
  double* bias; // Jdot qd (rows)
  double* perr; // position error of holonomic rows, NAN for velocity-only rows (rows)
  double* dir;  // direction of each row, world (rows x 3)
  double* rhs;  // (rows)
  double* lam;  // (rows)
  double* y;    // (rows)
  int* perm;    // (rows)
  int* rcon;    // constraint of each row (rows)
  double* Minv; // columns of M^-1 (nv x nv)
  int* need;    // DOFs touched by a row (nv)
  double* jv;   // point Jacobian, linear (3 x nv)
  double* jw;   // angular (3 x nv)
  double* qfrc; // J^T lambda of the last evaluation (nv)
  double* dq;   // (nv)
  // follower elimination (spr__couplings_reduced); NULL unless the model has a reduced map
  double* Mf;    // M + armature, lower triangle along the DOF tree (nv x nv)
  double* Mr;    // G^T M G, then its LTDL factor (nred x nred)
  double* cb;    // bias C - J^T xfrc (nv)
  double* br;    // G^T (tau - C), then qdd_r (nred)
  double* rwork; // spr__crba_bias_work_size
  int fd_stale;  // the last evaluation was reduced: the backend has not run its forward dynamics
  // event stepping: the state at the start of the step
  double time0;
  double *q0, *qd0, *x0, *xd0, *s0, *anchor0;
  int* mode0;
  double quad0[SPR_NQUAD];
  double g0[SPR_MAX_GUARDS], g1[SPR_MAX_GUARDS];
};

#endif
