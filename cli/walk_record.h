/* sprung — cli/walk_record.h: time series of a standard-man run (CoM, right-leg joints, torques,
 * GRF, K1) for `sprung walk` and `sprung study seed001`, and the data directory lookup. */
#ifndef SPRUNG_CLI_WALK_RECORD_H
#define SPRUNG_CLI_WALK_RECORD_H

#include "sprung/sprung.h"
#include "sprung/robots/standard_man.h"

typedef struct {
  double every_s;            // sampling interval, s (default 0.01)
  double record_s;           // sampling interval of the recorded columns, s (0: every_s; below the
                             // time step: every step, so that a plot shows every peak)
  const char* trace_path;    // optional: also write a CSV row (spr_trace) every every_s
  int trace_flags;           // spr_trace_open_opt flags (SPR_TRACE_POSES)
  const sprStandardMan* ref; // optional: the robot whose reference angles to record (else NAN)
  sprTrace* trace;
  long k, every, every_rec;
  int n, cap, ready, failed;
  double* t;
  double* com_x;
  double* vcom_x;
  double* hip_z;
  double* q[3];     // right leg hip, knee, ankle, rad
  double* q_ref[3]; // the input profile
  double* tau[3];   // right leg joint torques (prescribed or applied), N m
  double* grf;      // total vertical ground force, N
  double* defl;     // right leg K1 deflection, m (NAN if rigid)
  int qa[3], dof[3], k1, rz;
  char err[256];
} WalkRecord;

// a sprStepHook: pass a zeroed WalkRecord (every_s, trace_path, ref set as wished) as user
int walk_record_hook(const sprModel* m, sprData* d, void* user);
void walk_record_free(WalkRecord* r);
// moving average of y over a window of w samples (centred), written to out (n)
void walk_moving_average(const double* y, int n, int w, double* out);

// The data directory: the --data option if given, else $SPRUNG_DATA_DIR, else next to the
// executable (../share/sprung/data or ../../data holding gait/), else the compiled-in default.
const char* cli_data_dir(const char* option, const char* argv0);

#endif
