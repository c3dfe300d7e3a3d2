/** @file
 * sprung — analysis/drop_any.h: drop any model and measure it (`sprung drop MODEL.urdf`, Python's
 * sprung.drop). The spec is placed with its lowest contact point at the height above the ground
 * (spr_spec_place), optionally held in its initial pose by a joint PD (one "impedance" actuator per
 * moving joint), run for a duration, and measured by the drop analyzer (drop.h) plus what any
 * robot's user asks first: its mass, the time step, whether it settled, the mean ground force at
 * rest and the peak force on each link that touched.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_DROP_ANY_H
#define SPRUNG_DROP_ANY_H

#include <stddef.h>

#include "../model.h"
#include "drop.h"

/// Links whose peak ground force a result lists (the ones that touched, first by body id).
#define SPR_DROP_ANY_MAXFEET 32

/// A step hook of spr_drop_any, e.g. to write a trace: a nonzero return stops the run (SPR_ERR_IO).
typedef int (*sprDropAnyHook)(const sprModel* m, sprData* d, void* user);

/// Options of spr_drop_any. Fill with spr_drop_any_options_default().
typedef struct sprDropAnyOptions {
  double height;       ///< m, >= 0: the lowest contact point's height above the ground at the start
  double duration;     ///< s, > 0: simulated time (default 2)
  double dt;           ///< s: time step (output period for dopri5/bdf); 0 = the model's, else the suggestion
  int integrator;      ///< an sprIntegrator, or -1 = the model's
  int hold;            ///< nonzero: hold the initial pose with a joint PD of hold_kp, hold_kd
  double hold_kp;      ///< N m/rad (N/m on a prismatic joint), > 0; 0 = auto: 10 N m/rad per kg of the model
  double hold_kd;      ///< N m s/rad (N s/m), >= 0; with hold_kp auto: 0.05 s times the automatic kp
  double rest_window;  ///< s, > 0: grf_rest is the mean over this last part of the run (default 0.25)
  sprDropAnyHook hook; ///< called after every step (and once before the first); NULL = none
  void* user;          ///< passed to hook
} sprDropAnyOptions;

/// The peak vertical ground force on one link.
typedef struct sprDropFoot {
  char name[64];  ///< the link (body) name
  double peak_fz; ///< N
} sprDropFoot;

/// What spr_drop_any measured.
typedef struct sprDropAny {
  sprDropResult drop;                     ///< per-bounce metrics (drop.h), no joint groups
  double mass;                            ///< kg, the model's total
  double weight;                          ///< N, mass times |gravity|
  double dt;                              ///< s, the step used
  int integrator;                         ///< the sprIntegrator used
  long steps;                             ///< steps taken
  int settled;                            ///< 1 if the analyzer found the motion settled before the end
  int touched;                            ///< 1 if any ground force acted during the run
  double grf_rest;                        ///< N, mean total vertical ground force over the last rest_window s
  double peak_grf;                        ///< N, the largest total vertical ground force
  int nfeet;                              ///< links that touched (at most SPR_DROP_ANY_MAXFEET)
  sprDropFoot feet[SPR_DROP_ANY_MAXFEET]; ///< their peak forces
  double max_residual_rel;                ///< largest |energy ledger residual| over the run's peak mechanical energy
} sprDropAny;

/// Defaults: height 0 (set it), 2 s, the model's step and integrator, no hold (kp 0, kd 0),
/// rest_window 0.25 s, no hook.
SPR_API sprDropAnyOptions spr_drop_any_options_default(void);
/// Place s (which it changes: the root's initial position, the hold actuators), compile, run and
/// measure. SPR_OK also for a robot that never touched anything, or has nothing that could touch
/// (out->touched = 0, steps 0 when nothing could: the caller decides what that means); SPR_ERR_INVALID for a bad option (the message names it) or a model
/// with nothing to hold or place; SPR_ERR_DIVERGED when the run diverged (the message gives time
/// and joint). The message goes into err.
SPR_API sprStatus spr_drop_any(sprSpec* s, const sprDropAnyOptions* opt, sprDropAny* out, char* err, size_t errsz);
#endif
