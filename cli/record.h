/* sprung — cli/record.h: time series of a drop run (left leg joints, torques, GRF) for plots. */
#ifndef SPRUNG_CLI_RECORD_H
#define SPRUNG_CLI_RECORD_H

#include "sprung/sprung.h"

typedef struct {
  int every;       // sample every N steps
  sprTrace* trace; // optional: also write a CSV row per sample
  long k;
  int n, cap;
  double* t;
  double* q[3];     // hip, knee, ankle (left)
  double* q_set[3]; // the desired joint angle q_d (the motorised actuator's target), NAN if none
  double* tm[3];    // gearbox torque tau_e,M of the joint's motorised actuator
  double* tj[3];    // joint torque tau_e,J (all actuators on the joint)
  double* grf;      // total vertical ground force
  double target[3]; // q_d of each joint
  int act[3], dof[3], qa[3], ready, failed;
  double e_peak, e_worst; // J: largest |E_kin| + |E_elastic| + |E_grav|, largest |ledger residual|
} DropRecord;

// a sprStepHook: pass a zeroed DropRecord with `every` set as user
int drop_record_hook(const sprModel* m, sprData* d, void* user);
void drop_record_free(DropRecord* r);

#endif
