/** @file
 * sprung — analysis/drop.h: drop-test metrics (seed 003 section II.B), computed while a run steps.
 *
 * Feed the analyzer after every step; it detects touchdowns and lift-offs from the total
 * normal ground force and reports per bounce:
 *   energy restitution  (z_apex,i - z_rest) / (z_apex,i-1 - z_rest), CoM heights, z_apex,0 the
 *                       drop's initial CoM height and z_rest the CoM height at rest at the end
 *                       (E_pot = m g z_CoM, seed 003 eq. 1)
 *   hopping height      CoM apex of flight i minus the CoM minimum of stance i
 *   ground clearance    the largest height of the lowest contact point during flight i
 *   duty factor         stance time / (stance time + flight time) of bounce i
 *   flight phase        time from lift-off after stance i to the next touchdown
 *   peak torques        per joint group (e.g. both ankles): gearbox output torque tau_e,M (the
 *                       actuators' tau_gearbox) and joint torque tau_e,J (the sum of actuator
 *                       torques on the joint), largest magnitude over stance i
 *   peak GRF            largest total vertical ground force during stance i, and the largest
 *                       vertical force on one contact body (one foot, i.e. one leg)
 * Detection rule: contact when the total normal force exceeds 5 % of the body weight; a flight
 * shorter than min_flight (10 ms), or one in which the lowest contact point never rises
 * `clearance` (2 mm) above the ground, is contact chatter (a leg oscillating on a light touch) and joins the stance around
 * it; a stance whose total force never reaches the body weight is a tap (one foot touching) during a flight
 * and joins the flight; a bounce is a stance followed by a flight. The run has settled when the CoM speed stays below 5 mm/s for 0.2 s.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_DROP_H
#define SPRUNG_DROP_H

#include "../model.h"

/// Bounces a sprDropResult holds.
#define SPR_DROP_MAXBOUNCE 16
/// Joint groups an analyzer reports.
#define SPR_DROP_MAXGROUP 4

/// A named group of joints whose torques are reported together (largest magnitude).
typedef struct sprJointGroup {
  const char* name;      ///< e.g. "ankle"
  const char* joints[2]; ///< joint names (second may be NULL)
} sprJointGroup;

/// The metrics of one bounce: a stance and the flight after it (seed 003 section II.B).
typedef struct sprDropBounce {
  ///@{
  double t_touchdown, t_liftoff, t_next; ///< s; t_next = next touchdown (or end of run)
  ///@}
  double energy_restitution; ///< fraction (not %)
  double hopping_height;     ///< m
  double ground_clearance;   ///< m
  double duty_factor;        ///< fraction
  double flight_time;        ///< s
  double peak_grf;           ///< N, all contacts together
  double peak_grf_leg;       ///< N, the largest over contact bodies (one foot = one leg)
  ///@{
  double z_apex, z_min; ///< m, CoM
  ///@}
  double peak_gearbox[SPR_DROP_MAXGROUP]; ///< N m, NAN if no motor in the group
  double peak_joint[SPR_DROP_MAXGROUP];   ///< N m
} sprDropBounce;

/// The metrics of a whole drop, per bounce and over the run.
typedef struct sprDropResult {
  int ngroup;                               ///< joint groups reported
  char group[SPR_DROP_MAXGROUP][16];        ///< their names, in the order of the peak_* arrays
  int nbounce;                              ///< stances followed by a flight
  sprDropBounce bounce[SPR_DROP_MAXBOUNCE]; ///< (nbounce) the bounces, first first
  double peak_gearbox[SPR_DROP_MAXGROUP];   ///< over the whole run, N m
  double peak_joint[SPR_DROP_MAXGROUP];     ///< over the whole run, N m
  double peak_grf;                          ///< over the whole run, N
  double peak_grf_leg;                      ///< over the whole run, one contact body, N
  double max_gearbox;                       ///< largest gearbox torque of any group, N m
  double z_com0;                            ///< initial CoM height, m
  double z_rest;                            ///< CoM height at rest (end of run), m
  double t_first_touchdown;                 ///< s
  double t_end;                             ///< s
  int settled;                              ///< 1 if the motion settled before the time limit
} sprDropResult;

/// Measures a drop while it steps (spr_drop_analyzer_new).
typedef struct sprDropAnalyzer sprDropAnalyzer;

/// What counts as a bounce (the paper defines none; its smallest counted flight, Table IV Set 2's
/// fourth, lasts 48 ms and clears 3 mm, so any thresholds up to those agree with it).
typedef struct sprDropCriteria {
  double clearance;  ///< m, >= 0: a flight must lift the lowest contact point this high (default 2e-3)
  double min_flight; ///< s, >= 0: a shorter flight is contact chatter and joins the stance (default 10e-3)
} sprDropCriteria;

/// The defaults above (2 mm, 10 ms).
SPR_API sprDropCriteria spr_drop_criteria_default(void);
/// Use these criteria from now on (call before the first step). SPR_ERR_INVALID with a message
/// naming the field for a negative or non-finite value.
SPR_API sprStatus spr_drop_analyzer_set_criteria(sprDropAnalyzer* a, const sprDropCriteria* c, char* err, size_t errsz);

/// Create an analyzer for model m with up to SPR_DROP_MAXGROUP joint groups. NULL with a message
/// if a joint name is unknown.
SPR_API sprDropAnalyzer* spr_drop_analyzer_new(const sprModel* m, const sprJointGroup* groups, int ngroup, char* err,
                                               size_t errsz);
/// Free an analyzer. NULL is allowed.
SPR_API void spr_drop_analyzer_free(sprDropAnalyzer* a);
/// Feed the current state (call once before the first step and after every step).
SPR_API void spr_drop_analyzer_step(sprDropAnalyzer* a, const sprModel* m, sprData* d);
/// 1 once the motion has settled.
SPR_API int spr_drop_analyzer_settled(const sprDropAnalyzer* a);
/// Bounces completed so far.
SPR_API int spr_drop_analyzer_bounces(const sprDropAnalyzer* a);
/// The largest gearbox torque seen so far, N m (NAN if none).
SPR_API double spr_drop_analyzer_max_gearbox(const sprDropAnalyzer* a);
/// Close the run and compute the metrics that need the rest height.
SPR_API void spr_drop_analyzer_finish(sprDropAnalyzer* a, const sprModel* m, sprData* d, sprDropResult* out);

#endif
