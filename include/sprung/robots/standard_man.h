/** @file
 * sprung — robots/standard_man.h: the 70 kg, 1.72 m "standard man" biped of seed 001 walking and
 * running by human joint-angle profiles, with a compliant element in series with the hip, knee
 * or ankle (robots/standard_man.c; the model, its data and its sign conventions are documented
 * in docs/guide/robots.md).
 *
 * Three parts:
 *   gait profiles   hip flexion, knee flexion and ankle dorsiflexion over one gait cycle, from
 *                   the 8-harmonic Fourier fits or the sampled tables of data/gait/ (read at run
 *                   time), smooth and periodic, with analytic first and second derivatives
 *   the builder     trunk on a wall (x and z only), two legs of thigh, shank and foot, a
 *                   compliant element K1 (the `spring` plugin on a prismatic joint) in series
 *                   with one joint kind, heel and toe contact spheres on the `standard_man` ground
 *   the walk run    motion input (joint angles prescribed exactly, hybrid dynamics) or torque
 *                   input (the torques recorded in motion input, low-passed, plus a low-gain PD
 *                   about the profile; or replayed open loop), and the metrics of
 *                   seed 001: CoM speed, distance, joint torque and power peaks at impact, the
 *                   compliant elements' deflection, the energy ledger
 *
 * Sign conventions (the data's, kept by the model's joint axes): hip flexion, knee flexion and
 * ankle dorsiflexion are positive. With x forward and z up the hip and the ankle rotate about
 * -y and the knee about +y, so the joint coordinate equals the data angle, and the sole's
 * pitch (toe up positive) is hip - knee + ankle. Model II's "sole parallel to the ground"
 * (seed 001 eq. 8, written there with one common rotation sense for all joints) is therefore
 * ankle = knee - hip in the data's convention.
 * SPDX-License-Identifier: MIT */
#ifndef SPRUNG_STANDARD_MAN_H
#define SPRUNG_STANDARD_MAN_H

#ifndef SPR_DECLARATIONS_ONLY // binding generators read the declarations without the C library's headers
#include <math.h>             // SPR_SM_KA is INFINITY
#endif
#include "../model.h"
#include "robots.h"
#include "../spec.h"

// ---------------------------------------------------------------- data directory

/// The data directory (holding gait/*.csv): $SPRUNG_DATA_DIR if set; else, for an installed
/// libsprung_models, \<prefix>/share/sprung/data found beside the library itself; else the one
/// compiled in (the source tree's data/). The string is static.
SPR_API const char* spr_data_dir(void);

// ---------------------------------------------------------------- gait profiles

/// The gait a profile describes.
typedef enum sprGait {
  SPR_GAIT_WALK = 0, ///< Winter normal-cadence walking, 1.325 m/s, stride 1.1396 s
  SPR_GAIT_RUN = 1,  ///< Fukuchi 2017 mean of 3 subjects, 3.5 m/s (stride time of subject P01, 0.7335 s)
} sprGait;

/// How a profile is read from the data.
typedef enum sprGaitSource {
  SPR_GAIT_FOURIER = 0, ///< the 8-harmonic Fourier fits (fourier_coefficients_joint_angles.csv)
  SPR_GAIT_TABLE = 1,   ///< the sampled table, through a periodic cubic spline
} sprGaitSource;

/// Joint of a profile.
enum { SPR_GAIT_HIP = 0, SPR_GAIT_KNEE = 1, SPR_GAIT_ANKLE = 2 };

/// Joint-angle profiles of one gait (spr_gait_profile_load and friends).
typedef struct sprGaitProfile sprGaitProfile;

/// Parse "walk"/"run" and "fourier"/"table"; SPR_ERR_INVALID for anything else.
SPR_API sprStatus spr_gait_from_name(const char* name, sprGait* out);
/// Parse "fourier" or "table".
SPR_API sprStatus spr_gait_source_from_name(const char* name, sprGaitSource* out);
/// Name of a gait: "walk" or "run".
SPR_API const char* spr_gait_name(sprGait g);

/// Load a built-in profile from data_dir (NULL: spr_data_dir()). NULL on failure with a message
/// naming the file and line (missing file, missing column or row, a bad number, a gap in a
/// table, a non-periodic end).
SPR_API sprGaitProfile* spr_gait_profile_load(const char* data_dir, sprGait gait, sprGaitSource source, char* err,
                                              size_t errsz);
/// Load a user table: a CSV with a column pct_gc (percent of the gait cycle, 0 = foot strike,
/// uniformly spaced from 0) and hip, knee and ankle columns in degrees, named as in the built-in
/// table of `gait` or simply hip_deg, knee_deg, ankle_deg. The table covers one cycle: it ends
/// one step before 100 % (the cycle wraps) or at 100 % with the 0 % values repeated (within
/// 0.05 deg). A gap (a step different from the first) is an error, and so is a non-periodic end:
/// a second difference across the wrap more than three times (+ 0.5 deg) the largest one inside
/// the table away from its first and last samples.
/// period is the stride time, s (> 0); speed the data's speed, m/s (only reported).
SPR_API sprGaitProfile* spr_gait_profile_load_table(const char* path, sprGait gait, double period, double speed,
                                                    char* err, size_t errsz);
/// Free a profile. NULL is allowed.
SPR_API void spr_gait_profile_free(sprGaitProfile* g);
/// Stride time, s.
SPR_API double spr_gait_profile_period(const sprGaitProfile* g);
/// The data's walking or running speed, m/s.
SPR_API double spr_gait_profile_speed(const sprGaitProfile* g);
/// Set the stride time (s, > 0).
SPR_API sprStatus spr_gait_profile_set_period(sprGaitProfile* g, double period);
/// Angle (rad) and its first and second derivatives with respect to the phase phi (cycles;
/// 0 = foot strike, periodic with period 1) of joint SPR_GAIT_HIP, _KNEE or _ANKLE.
SPR_API void spr_gait_profile_eval(const sprGaitProfile* g, int joint, double phi, double* q, double* dq, double* ddq);
/// Samples of a table profile (0 for a Fourier profile); sample i is at phi = i / n.
SPR_API int spr_gait_profile_nsamples(const sprGaitProfile* g);
/// The fit's stated largest reconstruction error on the samples, degrees (the CSV's
/// max_err_deg); NAN for a table profile.
SPR_API double spr_gait_profile_fit_error(const sprGaitProfile* g, int joint);
/// Where the profile came from, e.g. "fourier_coefficients_joint_angles.csv (walk_winter)".
SPR_API const char* spr_gait_profile_source(const sprGaitProfile* g);

// ---------------------------------------------------------------- the robot

/// The stiffness values of seed 001 (N/m): Ka rigid, Kb = 686,700 (1 mm under the 70 kg
/// weight), Kc = 87,500 (8 mm), Kd = Kc / 3, Ke = Kc / 5; and the damping of eq. 7 (N s/m).
#define SPR_SM_KA INFINITY
/// Kb, N/m: 1 mm under the 70 kg weight.
#define SPR_SM_KB 686700.0
/// Kc, N/m: 8 mm under the weight (700 N / 8 mm).
#define SPR_SM_KC 87500.0
/// Kd = Kc / 3, N/m.
#define SPR_SM_KD 29166.67
/// Ke = Kc / 5, N/m.
#define SPR_SM_KE 17500.0
/// K1's damping of seed 001 eq. 7, N s/m.
#define SPR_SM_DAMPING 1113.7
/// The elastomer mount's rated load (N): 700 N compresses it by 8 mm (seed 001 eqs. 1-2), Kc = 700 N / 8 mm.
#define SPR_SM_MOUNT_FORCE 700.0

/// How the ankle moves (seed 001's Models I and II).
typedef enum sprSmModel {
  SPR_SM_MODEL_I = 1,  ///< the human ankle profile
  SPR_SM_MODEL_II = 2, ///< the sole kept parallel to the ground: ankle = knee - hip
} sprSmModel;

/// Where the compliant element goes (both legs); the other joints are rigid.
typedef enum sprSmJoint { SPR_SM_NONE = -1, SPR_SM_HIP = 0, SPR_SM_KNEE = 1, SPR_SM_ANKLE = 2 } sprSmJoint;

/// Which segment data set the body uses.
typedef enum sprSmSegments {
  SPR_SM_WINTER = 0, ///< Winter Table 4.1 (set A_Winter of the planar model parameters)
  SPR_SM_DELEVA = 1, ///< de Leva 1996 male (set B_deLeva)
} sprSmSegments;

/// The foot's contact shape (docs/guide/robots.md, "The foot").
typedef enum sprSmFoot {
  SPR_SM_FOOT_POINTS = 0, ///< one sphere at the heel and one at the toe (gait2dc's points): a flat two-point sole
  SPR_SM_FOOT_ARC = 1,    ///< foot_spheres spheres whose lowest points lie on a circular arc of radius
                          ///< foot_radius from heel to toe, lowest at mid-foot on the sole: a rocker that rolls over
} sprSmFoot;

/// How the revolute joints are driven.
typedef enum sprSmDrive {
  SPR_SM_MOTION = 0, ///< the six revolute joints follow the profile exactly (spr_spec_set_prescribed)
  SPR_SM_TORQUE = 1, ///< the revolute joints are free; the caller applies torques (qfrc_applied)
} sprSmDrive;

/// How torque drive makes its torques. Both start from the torques of a motion-input run
/// (the feed-forward, tau_ff).
typedef enum sprSmTorqueMode {
  SPR_SM_TORQUE_PD = 0,     ///< tau = tau_ff + kp (q_ref - q) + kd (qd_ref - qd): a low-gain PD about the profile
  SPR_SM_TORQUE_REPLAY = 1, ///< tau = tau_ff, open loop (falls within 2 s)
  /// tau = kp (q_ref - q) + kd (qd_ref - qd) + LP(tau_load): feedback on the profile alone, no
  /// recorded torques. tau_load holds the leg against its measured load: the joint rows of the
  /// bias forces (the distal segments' weight) minus the moment of the foot's contact forces
  /// about the joint (the stance leg carrying the body), low-passed causally at ff_harmonics
  /// stride harmonics (a force sensor's filter: the PD alone meets the impact).
  SPR_SM_TORQUE_FEEDBACK = 2,
} sprSmTorqueMode;

/// Fill with spr_standard_man_default(); every field and its origin: docs/guide/robots.md.
typedef struct sprStandardManParams {
  const char* data_dir;     ///< NULL: spr_data_dir()
  sprSmSegments segments;   ///< segment data set (SPR_SM_WINTER)
  sprGait gait;             ///< walking or running profile
  sprGaitSource source;     ///< Fourier fit or sampled table
  const char* table;        ///< a user profile table (see spr_gait_profile_load_table), else NULL
  double period;            ///< stride time, s; 0: the data set's
  sprSmModel model;         ///< Model I or II
  sprSmJoint compliance;    ///< SPR_SM_NONE: all joints rigid
  double stiffness;         ///< K1, N/m, > 0; INFINITY (SPR_SM_KA) = rigid: no prismatic joint
  double damping;           ///< K1's damping, N s/m (SPR_SM_DAMPING)
  sprSmDrive drive;         ///< motion input (prescribed angles) or torque input
  double housing_mass;      ///< kg: the joint housing between K1 and the revolute, taken out of the proximal segment
  double hip_width;         ///< m: half the distance between the hip joints (no effect in the plane)
  sprContactParams contact; ///< per contact sphere (`standard_man` preset)
  double timestep;          ///< s; 0 (default): 1e-4 walking, 5e-5 running; < 0: spr_suggest_timestep
                            ///< (the output period for an adaptive integrator)
  sprIntegrator integrator; ///< SPR_INTEGRATOR_EULER (default), RK4, DOPRI5 or BDF
  ///@{
  double rtol, atol; ///< adaptive integrators' tolerances (1e-6, 1e-8; see sprOptions)
  ///@}
  sprBackendType backend; ///< dynamics backend: SPR_BACKEND_BULLET (default) or SPR_BACKEND_NATIVE (sprOptions)
  // ---- torque input, joint stops and damping, K1's travel (seed 001 leaves them open; the
  // defaults and why: docs/guide/robots.md, "Torque input" and "The compliant element")
  sprSmTorqueMode torque_mode; ///< torque drive: SPR_SM_TORQUE_PD (default) or SPR_SM_TORQUE_REPLAY
  double pd_kp[3];             ///< N m/rad, hip, knee, ankle: SPR_SM_TORQUE_PD's stiffness about the profile
  double pd_kd[3];             ///< N m s/rad, hip, knee, ankle: its damping about the profile's rate
  double joint_damping;        ///< N m s/rad: viscous damping in the six revolutes, both drives (default 0)
  int joint_stops;             ///< nonzero (default): each revolute is limited to its input's range +- stop_margin
  double stop_margin;          ///< rad (default 10 deg)
  double stop_stiffness;       ///< N m/rad; 0 (default): the engine's automatic limit stiffness (50 Hz, critical)
  double stop_damping;         ///< N m s/rad; 0 with automatic stiffness: critical
  double k1_stop_force;        ///< N: K1 reaches its hard stop at this force, travel = k1_stop_force / stiffness;
                               ///< INFINITY (default): unlimited; SPR_SM_MOUNT_FORCE: seed 001's mount, 8 mm at Kc
  int k1_one_sided;            ///< nonzero: K1 only pushes (compression) and is held at its free length in
                               ///< extension; 0 (default): linear both ways, the travel limited both ways
  double ff_harmonics;         ///< SPR_SM_TORQUE_PD's feed-forward is low-passed (zero phase) at this many
                               ///< stride harmonics, Hz x stride time (default 12; the profiles have 8); 0: raw
  sprSmFoot foot;              ///< the foot's contact shape
  double foot_radius; ///< m: the arc's radius (SPR_SM_FOOT_ARC), > half the heel-toe distance; INFINITY: flat row
  int foot_spheres;   ///< spheres per foot along the arc (SPR_SM_FOOT_ARC), 3..32; the first is heel_*, the last toe_*
  double pelvis_tilt; ///< rad, anterior positive: the data's hip flexion is measured from a pelvis tilted
                      ///< this far forward, so the thigh's angle from the upright trunk is hip - pelvis_tilt
} sprStandardManParams;

/// A built standard man: the profile its prescribed joints follow and its segment data.
typedef struct sprStandardMan sprStandardMan;

/// The default parameters (each field's comment gives its default; origins: docs/guide/robots.md).
SPR_API sprStandardManParams spr_standard_man_default(void);
/// The ground of seed 001 (registered as contact preset "standard_man" by spr_models_register()):
/// Kelvin-Voigt k = 1e5 N/m, c = 1e3 N s/m damping only while penetrating, continuous stick-slip
/// mu_k 0.6, mu_s 0.8, v_trans 0.01 m/s (docs/guide/robots.md).
SPR_API sprContactParams spr_standard_man_contact(void);
/// Parse a stiffness: Ka, Kb, Kc, Kd, Ke or a number in N/m (units allowed: 87.5N/mm). Ka and
/// "inf" give INFINITY; zero, negative and non-numbers are SPR_ERR_INVALID with a message.
SPR_API sprStatus spr_sm_stiffness_parse(const char* text, double* out, char* err, size_t errsz);
/// Parse "hip", "knee", "ankle", "none"; "I"/"1", "II"/"2"; "winter", "deleva"; "motion", "torque".
SPR_API sprStatus spr_sm_joint_from_name(const char* text, sprSmJoint* out);
/// Parse "I"/"1" or "II"/"2".
SPR_API sprStatus spr_sm_model_from_name(const char* text, sprSmModel* out);
/// Parse "winter" or "deleva".
SPR_API sprStatus spr_sm_segments_from_name(const char* text, sprSmSegments* out);
/// Parse "motion" or "torque".
SPR_API sprStatus spr_sm_drive_from_name(const char* text, sprSmDrive* out);
/// Parse "pd", "replay" or "feedback".
SPR_API sprStatus spr_sm_torque_mode_from_name(const char* text, sprSmTorqueMode* out);
/// Name of a torque mode: "pd", "replay" or "feedback" ("?" otherwise).
SPR_API const char* spr_sm_torque_mode_name(sprSmTorqueMode m);
/// K1's travel to its hard stop (m) for the parameters: k1_stop_force / stiffness; INFINITY if unlimited or rigid.
SPR_API double spr_sm_k1_travel(const sprStandardManParams* p);
/// The stops of revolute joint SPR_GAIT_HIP/KNEE/ANKLE (rad): its input's range over a cycle
/// (Model II's ankle included) widened by p->stop_margin. Both NAN without joint stops.
SPR_API void spr_standard_man_stops(const sprStandardMan* sm, int joint, double* lower, double* upper);
/// Parse "points" or "arc".
SPR_API sprStatus spr_sm_foot_from_name(const char* text, sprSmFoot* out);
/// Name of a foot shape: "points" or "arc" ("?" otherwise).
SPR_API const char* spr_sm_foot_name(sprSmFoot f);
/// Name of a compliance location: "hip", "knee", "ankle" or "none" ("?" otherwise).
SPR_API const char* spr_sm_joint_name(sprSmJoint j);

/// Build the robot into an empty spec. Bodies (13): trunk, and per leg (suffix _r, _l) a hip,
/// knee and ankle housing, thigh, shank and foot; with the ground they are seed 001's 14.
/// Joints: root "wall" (planar x-z), per leg K1_hip, K1_knee, K1_ankle (prismatic where
/// compliant, else fixed) and the revolutes hip, knee, ankle. Contacts per foot: heel_r, toe_r
/// (points) or heel_r, sole1_r .. sole<n-2>_r, toe_r (arc), the same with _l. The root is placed so the lowest contact sphere just touches the ground at t = 0,
/// moving forward so that contact point does not slip. The returned object holds the profile
/// the prescribed joints follow: it must outlive every model compiled from the spec.
/// NULL on failure with a message (a bad parameter names the field, bad data the file and line).
SPR_API sprStandardMan* spr_standard_man_build(sprSpec* s, const sprStandardManParams* p, char* err, size_t errsz);
/// Free a built standard man (after the models compiled from its spec). NULL is allowed.
SPR_API void spr_standard_man_free(sprStandardMan* sm);
/// The gait profile the robot follows (owned by sm).
SPR_API const sprGaitProfile* spr_standard_man_profile(const sprStandardMan* sm);
/// The input angle of a revolute joint (side 0 right, 1 left, half a cycle behind; joint
/// SPR_GAIT_HIP/KNEE/ANKLE) at time t: out = (rad, rad/s, rad/s^2), Model II's ankle and the
/// pelvis tilt (subtracted from the hip) included.
SPR_API void spr_standard_man_reference(const sprStandardMan* sm, int side, int joint, double t, double out[3]);
/// Names: "hip_r", "knee_l", ...; the prismatic joint "K1_knee_r"; its spring actuator the same.
SPR_API const char* spr_standard_man_joint(int side, int joint);
/// Segment data as read (kg, m, m, kg m^2): index 0 trunk, 1 thigh, 2 shank, 3 foot.
typedef struct sprSmSegment {
  ///@{
  double mass, length, com_x, com_z, inertia; ///< kg, m, m, m, kg m^2 (COM in the segment frame)
  ///@}
} sprSmSegment;
/// Segment data of segment 0..3 (see sprSmSegment).
SPR_API sprSmSegment spr_standard_man_segment(const sprStandardMan* sm, int segment);
/// Hip height standing upright (m): sole to hip joint.
SPR_API double spr_standard_man_standing_height(const sprStandardMan* sm);

// ---------------------------------------------------------------- the walk run

/// The joint torques of a motion-input run, one row per step: hip_r, knee_r, ankle_r, hip_l,
/// knee_l, ankle_l (N m), the force each step was taken with.
typedef struct sprWalkTorques {
  double dt;   ///< s, the step between rows
  long n;      ///< rows
  double* tau; ///< (n x 6)
} sprWalkTorques;
/// Free the rows of a torque record and zero it. NULL is allowed.
SPR_API void spr_walk_torques_free(sprWalkTorques* t);

/// Fill with spr_walk_options_default().
typedef struct sprWalkOptions {
  double duration;              ///< s (default 10)
  double fall_height;           ///< m: the run falls when the hip joints drop below this (default 0.6 x standing)
  double impact_window;         ///< s after each touchdown in which the impact peaks are taken (default 0.05)
  double skip;                  ///< s: touchdowns before this time are not counted; < 0 (default) = one gait cycle
  double drift_limit;           ///< rad: torque input's "drifted" threshold (default 5 deg)
  sprWalkTorques* record;       ///< motion: if not NULL, receives the torques (free with spr_walk_torques_free)
  const sprWalkTorques* replay; ///< torque: the torques to replay (NULL: a motion run first records them)
  sprStepHook hook;             ///< sees the initial state and every step (may be NULL)
  void* user;                   ///< passed to hook
  const char* terrain;          ///< terrain file (spr_spec_load_terrain) to walk on, or NULL for the flat ground
} sprWalkOptions;

/// The metrics of a walk or run (spr_standard_man_walk).
typedef struct sprWalkResult {
  int fell;            ///< 1 if the run fell (message says when and how low)
  char message[200];   ///< how the run ended, when it fell
  double t_end;        ///< s
  long steps;          ///< integration steps taken
  double dt;           ///< s
  double distance;     ///< m: CoM x at t_end minus at t = 0
  double mean_speed;   ///< m/s: distance / t_end
  double steady_speed; ///< m/s: CoM x travelled after the first gait cycle / the time since
  ///@{
  double hip_height_min, hip_height_mean; ///< m
  ///@}
  int nimpact;             ///< touchdowns counted (after skip)
  double impact_torque[3]; ///< N m: per joint (hip, knee, ankle), the largest |torque| of the
                           ///< touching-down leg within impact_window of any counted touchdown
  double impact_power[3];  ///< W: the same for |torque x joint angular velocity|
  ///@{
  double impact_torque_mean[3], impact_power_mean[3]; ///< the mean over touchdowns of each one's peak
  ///@}
  ///@{
  double peak_torque[3], peak_power[3]; ///< the largest over the whole run after skip, both legs
  ///@}
  double work_positive; ///< J: the joint actuators' positive work, both legs, after skip
  ///@{
  double defl_min, defl_max, defl_rms; ///< m: the compliant elements (extension +, compression -); 0 if rigid
  ///@}
  double spring_force_max; ///< N: the largest compressive K1 force (elastic + damping)
  double tracking_error;   ///< motion: largest |qdd - prescribed qdd| (rad/s^2), i.e. round-off
  double tracking_angle;   ///< motion: largest |q - profile q| of the revolute joints (rad)
  ///@{
  double drift_rms[3], drift_max[3]; ///< torque: joint angle minus the input profile, rad, both legs
  ///@}
  double t_drift;       ///< torque: first time a joint is drift_limit off its input (NAN if never)
  double slip_distance; ///< m: how far the feet slid while carrying load (both feet; per foot the
                        ///< normal-force-weighted mean of its points' sliding speeds, integrated)
  sprEnergy energy;     ///< the ledger at t_end
  ///@{
  double wall_seconds, us_per_step; ///< the run's wall time, s, and per step, us
  ///@}
  // foot loading, after skip, both feet (heel: the contact spheres behind the ankle joint)
  double heel_peak;      ///< N: the largest normal force carried by one foot's heel spheres
  double heel_share;     ///< the heel spheres' share of the feet's normal-force impulse (0..1)
  double double_support; ///< fraction of the time both feet carry more than 2 % of the body weight
  double flight;         ///< fraction of the time neither foot carries more than 2 % of the body weight
  double impact_grf; ///< N: the touching-down foot's largest normal force within impact_window of a counted touchdown
  ///@{
  double vcom_min, vcom_max; ///< m/s: the CoM's slowest and fastest forward speed after skip
  ///@}
} sprWalkResult;

/// Defaults: 10 s, falls below 0.6 x the standing hip height, 0.05 s impact window, one gait
/// cycle skipped, 5 deg drift limit, no record, replay, hook or terrain.
SPR_API sprWalkOptions spr_walk_options_default(void);
/// Build the robot from p, run it for opt->duration (or until it falls) and measure it. In
/// torque drive the torques come from opt->replay or, if NULL, from a motion-input run of the
/// same robot done first. Returns SPR_OK also when the robot falls (out->fell, out->message);
/// errors (bad parameters, data, divergence) with a message.
SPR_API sprStatus spr_standard_man_walk(const sprStandardManParams* p, const sprWalkOptions* opt, sprWalkResult* out,
                                        char* err, size_t errsz);

#endif
