/* sprung — engine/backend.h: the table a dynamics backend fills (Bullet's btMultiBody in
 * engine/backend_bullet.cpp, sprung's own articulated-body algorithm in engine/backend_native.c). The engine calls a backend only through this table: creation,
 * state, kinematics, forward dynamics, inverse-mass columns and destruction.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_BACKEND_H
#define SPRUNG_BACKEND_H

#include <stddef.h>

#include "sprung/model.h"

typedef struct sprBackend sprBackend;

// What a dynamics backend supplies. It speaks sprung's generalized coordinates; forces and
// integration are sprung's: Bullet's btMultiBody (backend_bullet.cpp) or sprung's own
// articulated-body algorithm (backend_native.c), chosen by sprOptions.backend.
typedef struct sprBackendClass {
  const char* name;
  sprBackend* (*create)(const sprModel* m, char* err, size_t errsz);
  void (*destroy)(sprBackend* b);
  // push the state; kinematics() and forward_dynamics() then refer to it
  void (*set_state)(sprBackend* b, const sprModel* m, const double* q, const double* qd);
  // body frames, COMs and velocities in the world frame (see sprData's body_* arrays)
  void (*kinematics)(sprBackend* b, const sprModel* m, double* xpos, double* xrot, double* xcom, double* omega,
                     double* vcom);
  // accelerations from generalized forces tau (nv) and body wrenches (nbody x 6: force at the
  // COM and torque about the COM, world frame); gravity is in the wrenches. 0 on success.
  int (*forward_dynamics)(sprBackend* b, const sprModel* m, const double* tau, const double* xfrc, double* qdd);
  // column dof of the inverse mass matrix (nv), valid after forward_dynamics at the same state
  int (*minv_column)(sprBackend* b, const sprModel* m, int dof, double* out);
  // M^-1 tau (nv) for any tau, under the same terms as minv_column; NULL = not supplied (the
  // engine then forms columns). The joint couplings' rows take one each (engine/constraints.c).
  // coupled != 0: out need only be right at the DOFs the model's couplings name.
  int (*minv_apply)(sprBackend* b, const sprModel* m, const double* tau, int coupled, double* out);
} sprBackendClass;

extern const sprBackendClass spr__bullet_backend;
extern const sprBackendClass spr__native_backend; // engine/backend_native.c

// For tests/test_backends.c (engine/backend_bullet.cpp): the Bullet backend's copies of Bullet's
// arithmetic (joint caches, link rotations and velocities) against Bullet's own, bit for bit, at
// the state of the last evaluation; poke moves a joint behind the caches' back, which must be
// caught. The number of mismatching values (the first named in msg); -1 for another backend.
int spr__bullet_check(const sprModel* m, sprData* d, int poke, char* msg, size_t msgsz);

#endif
