/** @file
 * sprung — robots/robots.h: builders for the robots the seed documents study. A builder writes into
 * a spec with the public API and returns the names it created, so callers never guess.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_ROBOTS_H
#define SPRUNG_ROBOTS_H

#include "../contact.h"
#include "../analysis/drop.h"
#include "../spec.h"

// ---------------------------------------------------------------- BioBiped drop robots (seed 003)

/// The three drop robots of seed 003, one body with different actuation.
typedef enum sprBioBipedVariant {
  SPR_BIOBIPED_STIFF = 0,     ///< stiff geared motors (RE 30 + GP 32 C 66:1) in every joint
  SPR_BIOBIPED_BSEA = 1,      ///< b-SEA in every joint (87 N m/rad times stiffness_scale)
  SPR_BIOBIPED_BIOBIPED1 = 2, ///< b-SEA hip, VAS/PL knee, SOL/TA ankle tendons
} sprBioBipedVariant;

/// How seed 003's joint angles are read (docs/guide/robots.md, "Landing posture").
typedef enum sprBioBipedPosture {
  SPR_BIOBIPED_POSTURE_PITCH = 0, ///< one pitch sense for hip, knee and ankle: ankle -14 deg is plantarflexion, the
                                  ///< sole lands 29 deg toe-down (forefoot first; default)
  SPR_BIOBIPED_POSTURE_FLAT = 1,  ///< the ankle's sense reversed (angle and tendon rest angles): -14 deg is
                                  ///< dorsiflexion, the sole lands 1 deg toe-down, nearly flat
} sprBioBipedPosture;

/// Whether Table I's stiction spring and damper (k_t, d_t) act at every contact point or are the
/// whole foot's, shared by its points (docs/guide/robots.md, "Stiction").
typedef enum sprBioBipedStiction {
  SPR_BIOBIPED_STICTION_POINT = 0, ///< every contact point has Table I's k_t and d_t (default)
  SPR_BIOBIPED_STICTION_FOOT = 1,  ///< Table I's k_t and d_t divided equally among the foot's contact points
} sprBioBipedStiction;

/// Segment mass sets at the same total mass (spr_biobiped_segments; docs/guide/robots.md).
typedef enum sprBioBipedSegments {
  SPR_BIOBIPED_SEGMENTS_DEFAULT = 0,    ///< BioBiped1-class set: knee and ankle motors on the thigh
  SPR_BIOBIPED_SEGMENTS_LIGHT_LEGS = 1, ///< alternative: those motors on the trunk, cable-driven; lighter legs
} sprBioBipedSegments;

/// Segment data and settings. Fill with spr_biobiped_default(); every field is documented in
/// docs/guide/robots.md with its origin (assumed, derived or calibrated).
typedef struct sprBioBipedParams {
  sprBioBipedVariant variant; ///< which robot
  double stiffness_scale;     ///< b-SEA stiffness multiplier (Table III: 1, 5, 10, 20)
  int tendon_set;             ///< 1 or 2 (seed 003 section III.C)
  double height;              ///< drop height: lowest foot point above the ground at t = 0, m
  ///@{
  double q_hip, q_knee, q_ankle; ///< initial joint angles, rad (seed 003: 10, -25, -14 deg)
  ///@}
  sprBioBipedPosture posture;   ///< how the angles' signs are read (default: one pitch sense)
  sprBioBipedStiction stiction; ///< Table I's stiction per contact point (default) or per foot
  int sole_points;              ///< contact points across the sole in the heel row and in the toe row (>= 1)
  sprBioBipedSegments segments; ///< which set filled the m_ and c_ fields (set by spr_biobiped_segments)
  double mass_scale;            ///< calibrated: scales every segment mass and inertia
  double contact_share;         ///< calibrated: fraction of Table I's k and lambda given to each heel or toe row
                                ///< (each of its sole_points points carries contact_share / sole_points)
  ///@{
  double m_trunk, m_thigh, m_shank, m_foot; ///< kg (before mass_scale)
  ///@}
  ///@{
  double l_thigh, l_shank; ///< m, joint to joint
  ///@}
  ///@{
  double c_thigh, c_shank; ///< m, COM below the proximal joint
  ///@}
  ///@{
  double foot_heel, foot_toe, foot_height; ///< m: heel behind / toe ahead of the ankle, sole below it
  ///@}
  double hip_width; ///< m, half distance between the hips
  ///@{
  double kp_joint, kd_joint; ///< joint-space PD gains, N m/rad and N m s/rad (z^2 k_motor)
  ///@}
  double bsea_k;     ///< N m/rad, b-SEA stiffness before stiffness_scale
  double bsea_ratio; ///< elastic transmission between a b-SEA's gearbox and its joint
  ///@{
  double gear_ratio, J_rotor, J_gear; ///< motor and gearbox (RE 30 + GP 32 C)
  ///@}
  ///@{
  double rated, limit; ///< N m: gearbox rating (6) and short-term limit (12)
  ///@}
  sprContactParams contact; ///< Table I (k, c times contact_share; k_t, d_t per the stiction field)
  /// Actuation losses (actuators/motor.h, tendon.c; values and sources: docs/guide/robots.md).
  /// Lossless: eta = eta_back = 1 and the rest 0.
  ///@{
  double gear_eta, gear_eta_back; ///< gearbox efficiency driving / backdriven, (0, 1]
  ///@}
  double gear_tau_c; ///< N m, no-load Coulomb friction at the gearbox output
  double tendon_c;   ///< N s/m, damping of every tendon's spring
  ///@{
  double tendon_mu, tendon_wrap; ///< cable-on-guide friction coefficient, wrap angle (rad) per tendon
  ///@}
  /// b-SEA robot: per-joint stiffness hip, knee, ankle (N m/rad, before stiffness_scale); 0: bsea_k.
  /// Seed 003 section IV's b-SEA robot "with the parameters of Set 2" is {87, 56, 56}.
  double bsea_joint_k[3];
  /// The dynamics backend of every model built from these parameters (the drop, the critical-height
  /// trials, the calibration): SPR_BACKEND_BULLET (default) or SPR_BACKEND_NATIVE (sprOptions.backend).
  sprBackendType backend;
} sprBioBipedParams;

/// Names the builder used (joints: hip_l, knee_l, ankle_l, hip_r, ...; root "guide").
typedef struct sprBioBiped {
  sprJointGroup groups[3]; ///< hip, knee and ankle joint groups for the drop analyzer
  int ngroups;             ///< number of groups (3)
} sprBioBiped;

/// The default parameters of a variant (each field's value and origin: docs/guide/robots.md).
SPR_API sprBioBipedParams spr_biobiped_default(sprBioBipedVariant variant);
/// Set p's actuation losses: on = 1 gives BioBiped1's (GP 32 C efficiency 0.70 driving, 0.57
/// backdriven, 0.28 N m no-load friction; tendon damping 20 N s/m; cable friction 0.15 over a
/// quarter turn), on = 0 lossless (the default). Sources: docs/guide/robots.md.
SPR_API void spr_biobiped_losses(sprBioBipedParams* p, int on);
/// Fill p's segment masses and centres of mass with one of the sets (same total mass) and record
/// it in p->segments. SPR_ERR_INVALID for an unknown set.
SPR_API sprStatus spr_biobiped_segments(sprBioBipedParams* p, sprBioBipedSegments set);
/// Names of the options ("pitch"/"flat", "point"/"foot", "default"/"light-legs") and their parsers
/// (SPR_ERR_INVALID for anything else): the posture's name.
SPR_API const char* spr_biobiped_posture_name(sprBioBipedPosture v);
/// Parse "pitch" or "flat".
SPR_API sprStatus spr_biobiped_posture(const char* name, sprBioBipedPosture* out);
/// Name of a stiction reading: "point" or "foot".
SPR_API const char* spr_biobiped_stiction_name(sprBioBipedStiction v);
/// Parse "point" or "foot".
SPR_API sprStatus spr_biobiped_stiction(const char* name, sprBioBipedStiction* out);
/// Name of a segment set: "default" or "light-legs".
SPR_API const char* spr_biobiped_segments_name(sprBioBipedSegments v);
/// Parse "default" or "light-legs".
SPR_API sprStatus spr_biobiped_segments_from_name(const char* name, sprBioBipedSegments* out);
/// Seed 003 Table I's ground (registered as contact preset "biobiped" by spr_models_register()):
/// Hunt-Crossley n = 1, k = 8e3 N/m, c = lambda = 1e4 N s/m^2; stick-slip mu_k 0.6, mu_s 0.8,
/// v_trans 1 mm/s, k_t 1e4 N/m, d_t 40 N s/m, as printed. How the robot spreads them over its contact
/// points: sprBioBipedParams contact_share, stiction and sole_points.
SPR_API sprContactParams spr_biobiped_contact(void);
/// Parse "stiff", "bsea" or "biobiped1". SPR_ERR_INVALID for anything else.
SPR_API sprStatus spr_biobiped_variant(const char* name, sprBioBipedVariant* out);
/// Name of a variant: "stiff", "bsea" or "biobiped1".
SPR_API const char* spr_biobiped_variant_name(sprBioBipedVariant v);
/// Build the robot into an empty spec: bodies, joints, contacts, actuators with motor setpoints
/// that hold the initial configuration against gravity, and the root placed so the lowest foot
/// point is `height` above the ground. Errors (a bad height, set or multiplier) name the field.
SPR_API sprStatus spr_biobiped_build(sprSpec* s, const sprBioBipedParams* p, sprBioBiped* out, char* err, size_t errsz);

/// Called once before the first step and after every step of a run (e.g. to record a trace). A
/// nonzero return stops the run there: the run's call returns SPR_ERR_IO with "stopped by the
/// step hook at t = ... s" (a run that did not finish is never a success; Python's Ctrl-C uses it).
typedef int (*sprStepHook)(const sprModel* m, sprData* d, void* user);

/// How long a drop runs. Fill with spr_drop_options_default(): until settled or 3 s.
typedef struct sprDropOptions {
  double t_max;           ///< s, time limit (<= 60)
  double stop_above;      ///< stop as soon as a gearbox torque exceeds this, N m (INFINITY: never)
  int stop_after_bounces; ///< stop once this many bounces are complete (0: never)
  sprStepHook hook;       ///< sees every state (may be NULL)
  void* user;             ///< passed to hook
  const char* terrain;    ///< terrain file (spr_spec_load_terrain) to land on, or NULL for the flat ground
  /// Integration: integrator, step (fixed-step) or output period (adaptive; the analyzer and the
  /// hook see every output), tolerances (adaptive). Defaults: see spr_drop_options_default().
  sprIntegrator integrator;
  double dt; ///< s, > 0
  ///@{
  double rtol, atol; ///< see sprOptions
  ///@}
  sprDropCriteria criteria; ///< what counts as a bounce (spr_drop_criteria_default())
} sprDropOptions;

/// Defaults: until settled or 3 s, no stop on torque or bounces, dopri5 at rtol 1e-6, atol 1e-8
/// with a 0.25 ms output period, spr_drop_criteria_default().
SPR_API sprDropOptions spr_drop_options_default(void);
/// Drop the robot and measure it: simulate until the motion settles or an option stops it.
/// Returns SPR_ERR_DIVERGED with a message naming time and joint if the state blows up.
SPR_API sprStatus spr_biobiped_drop(const sprBioBipedParams* p, const sprDropOptions* opt, sprDropResult* out,
                                    char* err, size_t errsz);
/// Largest drop height in [lo, hi] (m) at which no gearbox peak exceeds `limit` (N m), by
/// bisection to `tol` (m). Returns hi if hi does not exceed it, and lo if no midpoint stays
/// below it (lo itself is not tried: lo exceeding the limit gives the same answer). Each trial
/// runs through its first two bounces (the peaks come from the first impacts) or until the limit
/// is exceeded.
SPR_API sprStatus spr_biobiped_critical_height(const sprBioBipedParams* p, double limit, double lo, double hi,
                                               double tol, double* height, char* err, size_t errsz);
/// The same with the trials' integration (integrator, dt, rtol, atol) taken from opt (NULL: the
/// defaults); opt's stop criteria and hook are not used.
SPR_API sprStatus spr_biobiped_critical_height_opt(const sprBioBipedParams* p, const sprDropOptions* opt, double limit,
                                                   double lo, double hi, double tol, double* height, char* err,
                                                   size_t errsz);

/// The calibration targets and outcome: the stiff robot's peak GRF and first flight phase at 5,
/// 10 and 15 cm (seed 003 Table II) against mass_scale and contact_share.
typedef struct sprBioBipedCalibration {
  ///@{
  double mass_scale, contact_share; ///< the fitted values
  ///@}
  double rms; ///< RMS relative error over the six targets
  ///@{
  double grf[3], flight[3]; ///< sprung's values at the fit, N and s
  ///@}
  ///@{
  double grf_paper[3], flight_paper[3]; ///< Table II's values, N and s
  ///@}
  int evaluations; ///< drops simulated
} sprBioBipedCalibration;

/// Fit mass_scale and contact_share (Nelder-Mead on their logarithms, starting from p's values)
/// so the stiff robot matches Table II's peak GRF and flight phase. Other fields of p are kept.
SPR_API sprStatus spr_biobiped_calibrate(const sprBioBipedParams* p, sprBioBipedCalibration* out, char* err,
                                         size_t errsz);

#endif
