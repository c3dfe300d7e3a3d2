/* labels: unit -- sprung tests, test_abi.c: the soname policy. A program built against one set
 * of headers reads sprModel and sprData by field, passes the spec and option structs by value or
 * pointer, reads the engine's result structs (geom contacts, meshes, integrator stats, tendon
 * states) and the models layer's parameter, option and result structs, so any change
 * of their layout must change that library's soname (SPRUNG_SOVERSION for libsprung's
 * include/sprung/ headers, SPRUNG_MODELS_SOVERSION for libsprung_models' include/sprung/analysis/ and
 * robots/). This test fingerprints each library's layouts (sizeof, alignment and the offset and
 * size of every field) and compares with the pairs recorded below for the current numbers.
 *
 * The field lists of sprModel, sprData and sprEnergy come from sprung/xmacro.h (the lists the
 * engine allocates and copies from); the others are listed here. Every list is checked to cover
 * its struct byte for byte (each field where the previous one ends, up to alignment padding),
 * and each list written here against the field names its header declares (a field added into
 * padding moves no offset), so a field added to a header without its line here, or in
 * xmacro.h, fails too. Every struct with a body in the sprung/ and sprung/robots/ headers must
 * have a list here; opaque types (sprSpec, sprDropAnalyzer, sprGaitProfile, ...) have no body.
 *
 * Not fingerprinted: the plugin ABI's structs (plugin.h: sprActuatorPlugin, the phase structs,
 * sprParam, sprJointInfo, sprActuatorTelemetry, even though sprData.act holds the last), which
 * are versioned by SPR_PLUGIN_ABI. */
#include <dirent.h>
#include <stdlib.h>

#include "fixtures.h"
#include "sprung/events.h"
#include "sprung/geom.h"
#include "sprung/mesh.h"
#include "sprung/robots/biobiped1_tendons.h"
#include "sprung/analysis/drop.h"
#include "sprung/analysis/drop_any.h"
#include "sprung/analysis/gait.h"
#include "sprung/robots/olasat_controller.h"
#include "sprung/analysis/plot.h"
#include "sprung/analysis/quasi.h"
#include "sprung/robots/register.h"
#include "sprung/robots/report.h"
#include "sprung/robots/robots.h"
#include "sprung/robots/standard_man.h"
#include "sprung/robots/walkers.h"
#include "sprung/tendon.h"
#include "sprung/urdf.h"
#include "sprung/xmacro.h"

// The recorded layouts, one per library: when this test fails because a layout changed, bump that
// library's number in CMakeLists.txt and record the new pair here (the failure message prints it).
typedef struct {
  int soversion;
  uint64_t fingerprint;
} Recorded;
static const Recorded kEngine = {7, 0x08b44797dd34ce52ull}, kModels = {6, 0x869ba8fca9afa324ull};
// the first layout of libsprung_models' headers in g_layouts (the ones before it are libsprung's)
#define FIRST_MODELS_LAYOUT "sprJointGroup"

typedef struct {
  const char* name;
  size_t offset, size, align;
} Field;

typedef struct {
  const char* name;
  size_t size, align;
  Field f[80];
  int n;
  int xmacro; // the list comes from sprung/xmacro.h, not from this file
} Layout;

#define FIELD(T, fld) \
  { #fld, offsetof(T, fld), sizeof(((T*)0)->fld), _Alignof(__typeof__(((T*)0)->fld)) }
#define LAYOUT_BEGIN(T) \
  { \
#T, sizeof(T), _Alignof(T), {
#define LAYOUT_END \
  } \
  , 0, 0 \
  }
#define XMACRO_END \
  } \
  , 0, 1 \
  }

#define MODEL_SCALAR(fld) FIELD(sprModel, fld),
#define MODEL_ARRAY(type, fld, rows, cols) FIELD(sprModel, fld),
#define DATA_SCALAR(fld) FIELD(sprData, fld),
#define DATA_ARRAY(type, fld, rows, cols) FIELD(sprData, fld),
#define ENERGY(fld) FIELD(sprEnergy, fld),

static Layout g_layouts[] = {
    LAYOUT_BEGIN(sprModel) SPR_MODEL_SCALARS(MODEL_SCALAR) SPR_MODEL_ARRAYS(MODEL_ARRAY) XMACRO_END,
    LAYOUT_BEGIN(sprData) SPR_DATA_SCALARS(DATA_SCALAR) SPR_DATA_ARRAYS(DATA_ARRAY) XMACRO_END,
    LAYOUT_BEGIN(sprEnergy) SPR_ENERGY_FIELDS(ENERGY) XMACRO_END,
    LAYOUT_BEGIN(sprOptions) FIELD(sprOptions, timestep),
    FIELD(sprOptions, integrator),
    FIELD(sprOptions, gravity),
    FIELD(sprOptions, rtol),
    FIELD(sprOptions, atol),
    FIELD(sprOptions, backend) LAYOUT_END,
    LAYOUT_BEGIN(sprBodyDef) FIELD(sprBodyDef, name),
    FIELD(sprBodyDef, mass),
    FIELD(sprBodyDef, com),
    FIELD(sprBodyDef, inertia) LAYOUT_END,
    LAYOUT_BEGIN(sprJointDef) FIELD(sprJointDef, name),
    FIELD(sprJointDef, type),
    FIELD(sprJointDef, parent),
    FIELD(sprJointDef, child),
    FIELD(sprJointDef, pos),
    FIELD(sprJointDef, rpy),
    FIELD(sprJointDef, axis),
    FIELD(sprJointDef, q0),
    FIELD(sprJointDef, qd0),
    FIELD(sprJointDef, limited),
    FIELD(sprJointDef, lower),
    FIELD(sprJointDef, upper),
    FIELD(sprJointDef, limit_stiffness),
    FIELD(sprJointDef, limit_damping),
    FIELD(sprJointDef, stiffness),
    FIELD(sprJointDef, rest),
    FIELD(sprJointDef, damping),
    FIELD(sprJointDef, armature) LAYOUT_END,
    LAYOUT_BEGIN(sprRootDef) FIELD(sprRootDef, name),
    FIELD(sprRootDef, type),
    FIELD(sprRootDef, pos),
    FIELD(sprRootDef, rpy),
    FIELD(sprRootDef, axis),
    FIELD(sprRootDef, q0),
    FIELD(sprRootDef, qd0) LAYOUT_END,
    LAYOUT_BEGIN(sprContactParams) FIELD(sprContactParams, normal),
    FIELD(sprContactParams, k),
    FIELD(sprContactParams, c),
    FIELD(sprContactParams, n),
    FIELD(sprContactParams, damp_compression_only),
    FIELD(sprContactParams, friction),
    FIELD(sprContactParams, mu_k),
    FIELD(sprContactParams, mu_s),
    FIELD(sprContactParams, v_trans),
    FIELD(sprContactParams, k_t),
    FIELD(sprContactParams, d_t) LAYOUT_END,
    LAYOUT_BEGIN(sprContactDef) FIELD(sprContactDef, name),
    FIELD(sprContactDef, body),
    FIELD(sprContactDef, pos),
    FIELD(sprContactDef, radius),
    FIELD(sprContactDef, params) LAYOUT_END,
    LAYOUT_BEGIN(sprGroundDef) FIELD(sprGroundDef, normal),
    FIELD(sprGroundDef, height) LAYOUT_END,
    LAYOUT_BEGIN(sprEvent) FIELD(sprEvent, guard),
    FIELD(sprEvent, fired),
    FIELD(sprEvent, name),
    FIELD(sprEvent, time),
    FIELD(sprEvent, value),
    FIELD(sprEvent, bracket),
    FIELD(sprEvent, iterations) LAYOUT_END,
    LAYOUT_BEGIN(sprConstraintDef) FIELD(sprConstraintDef, name),
    FIELD(sprConstraintDef, type),
    FIELD(sprConstraintDef, body),
    FIELD(sprConstraintDef, pos),
    FIELD(sprConstraintDef, anchor),
    FIELD(sprConstraintDef, axes),
    FIELD(sprConstraintDef, radius) LAYOUT_END,
    LAYOUT_BEGIN(sprImpact) FIELD(sprImpact, kinetic_before),
    FIELD(sprImpact, kinetic_after),
    FIELD(sprImpact, dissipated),
    FIELD(sprImpact, rows),
    FIELD(sprImpact, rank),
    FIELD(sprImpact, residual) LAYOUT_END,
    // the engine's geometry, mesh, integrator, tendon and URDF-loader structs
    LAYOUT_BEGIN(sprGeomDef) FIELD(sprGeomDef, name),
    FIELD(sprGeomDef, body),
    FIELD(sprGeomDef, shape),
    FIELD(sprGeomDef, pos),
    FIELD(sprGeomDef, rpy),
    FIELD(sprGeomDef, size),
    FIELD(sprGeomDef, normal),
    FIELD(sprGeomDef, height),
    FIELD(sprGeomDef, file),
    FIELD(sprGeomDef, scale),
    FIELD(sprGeomDef, nvert),
    FIELD(sprGeomDef, ntri),
    FIELD(sprGeomDef, vert),
    FIELD(sprGeomDef, tri),
    FIELD(sprGeomDef, hf_nx),
    FIELD(sprGeomDef, hf_ny),
    FIELD(sprGeomDef, hf_height),
    FIELD(sprGeomDef, hf_dx),
    FIELD(sprGeomDef, hf_dy),
    FIELD(sprGeomDef, params) LAYOUT_END,
    LAYOUT_BEGIN(sprGeomOptions) FIELD(sprGeomOptions, capacity),
    FIELD(sprGeomOptions, match_distance),
    FIELD(sprGeomOptions, point_reach) LAYOUT_END,
    LAYOUT_BEGIN(sprGeomContact) FIELD(sprGeomContact, body),
    FIELD(sprGeomContact, body2),
    FIELD(sprGeomContact, geom),
    FIELD(sprGeomContact, other),
    FIELD(sprGeomContact, self),
    FIELD(sprGeomContact, pos),
    FIELD(sprGeomContact, normal),
    FIELD(sprGeomContact, depth),
    FIELD(sprGeomContact, fn),
    FIELD(sprGeomContact, force),
    FIELD(sprGeomContact, mode) LAYOUT_END,
    LAYOUT_BEGIN(sprMesh) FIELD(sprMesh, nvert),
    FIELD(sprMesh, ntri),
    FIELD(sprMesh, vert),
    FIELD(sprMesh, tri) LAYOUT_END,
    LAYOUT_BEGIN(sprMeshOptions) FIELD(sprMeshOptions, roots),
    FIELD(sprMeshOptions, nroots),
    FIELD(sprMeshOptions, spec) LAYOUT_END,
    LAYOUT_BEGIN(sprIntegratorStats) FIELD(sprIntegratorStats, evaluations),
    FIELD(sprIntegratorStats, events),
    FIELD(sprIntegratorStats, restarts),
    FIELD(sprIntegratorStats, last_event_time) LAYOUT_END,
    LAYOUT_BEGIN(sprTendonState) FIELD(sprTendonState, njoint),
    FIELD(sprTendonState, taut),
    FIELD(sprTendonState, length),
    FIELD(sprTendonState, stretch),
    FIELD(sprTendonState, force),
    FIELD(sprTendonState, takeup),
    FIELD(sprTendonState, tau),
    FIELD(sprTendonState, arm),
    FIELD(sprTendonState, K) LAYOUT_END,
    LAYOUT_BEGIN(sprUrdfOptions) FIELD(sprUrdfOptions, fix_inertia),
    FIELD(sprUrdfOptions, package_path),
    FIELD(sprUrdfOptions, no_meshes),
    FIELD(sprUrdfOptions, mesh_density),
    FIELD(sprUrdfOptions, allow_plugins),
    FIELD(sprUrdfOptions, strict),
    FIELD(sprUrdfOptions, root),
    FIELD(sprUrdfOptions, contact) LAYOUT_END,
    // libsprung_models (include/sprung/analysis/, include/sprung/robots/): from FIRST_MODELS_LAYOUT on
    LAYOUT_BEGIN(sprJointGroup) FIELD(sprJointGroup, name),
    FIELD(sprJointGroup, joints) LAYOUT_END,
    LAYOUT_BEGIN(sprDropBounce) FIELD(sprDropBounce, t_touchdown),
    FIELD(sprDropBounce, t_liftoff),
    FIELD(sprDropBounce, t_next),
    FIELD(sprDropBounce, energy_restitution),
    FIELD(sprDropBounce, hopping_height),
    FIELD(sprDropBounce, ground_clearance),
    FIELD(sprDropBounce, duty_factor),
    FIELD(sprDropBounce, flight_time),
    FIELD(sprDropBounce, peak_grf),
    FIELD(sprDropBounce, peak_grf_leg),
    FIELD(sprDropBounce, z_apex),
    FIELD(sprDropBounce, z_min),
    FIELD(sprDropBounce, peak_gearbox),
    FIELD(sprDropBounce, peak_joint) LAYOUT_END,
    LAYOUT_BEGIN(sprDropResult) FIELD(sprDropResult, ngroup),
    FIELD(sprDropResult, group),
    FIELD(sprDropResult, nbounce),
    FIELD(sprDropResult, bounce),
    FIELD(sprDropResult, peak_gearbox),
    FIELD(sprDropResult, peak_joint),
    FIELD(sprDropResult, peak_grf),
    FIELD(sprDropResult, peak_grf_leg),
    FIELD(sprDropResult, max_gearbox),
    FIELD(sprDropResult, z_com0),
    FIELD(sprDropResult, z_rest),
    FIELD(sprDropResult, t_first_touchdown),
    FIELD(sprDropResult, t_end),
    FIELD(sprDropResult, settled) LAYOUT_END,
    LAYOUT_BEGIN(sprDropCriteria) FIELD(sprDropCriteria, clearance),
    FIELD(sprDropCriteria, min_flight) LAYOUT_END,
    LAYOUT_BEGIN(sprBioBipedParams) FIELD(sprBioBipedParams, variant),
    FIELD(sprBioBipedParams, stiffness_scale),
    FIELD(sprBioBipedParams, tendon_set),
    FIELD(sprBioBipedParams, height),
    FIELD(sprBioBipedParams, q_hip),
    FIELD(sprBioBipedParams, q_knee),
    FIELD(sprBioBipedParams, q_ankle),
    FIELD(sprBioBipedParams, posture),
    FIELD(sprBioBipedParams, stiction),
    FIELD(sprBioBipedParams, sole_points),
    FIELD(sprBioBipedParams, segments),
    FIELD(sprBioBipedParams, mass_scale),
    FIELD(sprBioBipedParams, contact_share),
    FIELD(sprBioBipedParams, m_trunk),
    FIELD(sprBioBipedParams, m_thigh),
    FIELD(sprBioBipedParams, m_shank),
    FIELD(sprBioBipedParams, m_foot),
    FIELD(sprBioBipedParams, l_thigh),
    FIELD(sprBioBipedParams, l_shank),
    FIELD(sprBioBipedParams, c_thigh),
    FIELD(sprBioBipedParams, c_shank),
    FIELD(sprBioBipedParams, foot_heel),
    FIELD(sprBioBipedParams, foot_toe),
    FIELD(sprBioBipedParams, foot_height),
    FIELD(sprBioBipedParams, hip_width),
    FIELD(sprBioBipedParams, kp_joint),
    FIELD(sprBioBipedParams, kd_joint),
    FIELD(sprBioBipedParams, bsea_k),
    FIELD(sprBioBipedParams, bsea_ratio),
    FIELD(sprBioBipedParams, gear_ratio),
    FIELD(sprBioBipedParams, J_rotor),
    FIELD(sprBioBipedParams, J_gear),
    FIELD(sprBioBipedParams, rated),
    FIELD(sprBioBipedParams, limit),
    FIELD(sprBioBipedParams, contact),
    FIELD(sprBioBipedParams, gear_eta),
    FIELD(sprBioBipedParams, gear_eta_back),
    FIELD(sprBioBipedParams, gear_tau_c),
    FIELD(sprBioBipedParams, tendon_c),
    FIELD(sprBioBipedParams, tendon_mu),
    FIELD(sprBioBipedParams, tendon_wrap),
    FIELD(sprBioBipedParams, bsea_joint_k),
    FIELD(sprBioBipedParams, backend) LAYOUT_END,
    LAYOUT_BEGIN(sprBioBiped) FIELD(sprBioBiped, groups),
    FIELD(sprBioBiped, ngroups) LAYOUT_END,
    LAYOUT_BEGIN(sprDropOptions) FIELD(sprDropOptions, t_max),
    FIELD(sprDropOptions, stop_above),
    FIELD(sprDropOptions, stop_after_bounces),
    FIELD(sprDropOptions, hook),
    FIELD(sprDropOptions, user),
    FIELD(sprDropOptions, terrain),
    FIELD(sprDropOptions, integrator),
    FIELD(sprDropOptions, dt),
    FIELD(sprDropOptions, rtol),
    FIELD(sprDropOptions, atol),
    FIELD(sprDropOptions, criteria) LAYOUT_END,
    LAYOUT_BEGIN(sprBioBipedCalibration) FIELD(sprBioBipedCalibration, mass_scale),
    FIELD(sprBioBipedCalibration, contact_share),
    FIELD(sprBioBipedCalibration, rms),
    FIELD(sprBioBipedCalibration, grf),
    FIELD(sprBioBipedCalibration, flight),
    FIELD(sprBioBipedCalibration, grf_paper),
    FIELD(sprBioBipedCalibration, flight_paper),
    FIELD(sprBioBipedCalibration, evaluations) LAYOUT_END,
    LAYOUT_BEGIN(sprStandardManParams) FIELD(sprStandardManParams, data_dir),
    FIELD(sprStandardManParams, segments),
    FIELD(sprStandardManParams, gait),
    FIELD(sprStandardManParams, source),
    FIELD(sprStandardManParams, table),
    FIELD(sprStandardManParams, period),
    FIELD(sprStandardManParams, model),
    FIELD(sprStandardManParams, compliance),
    FIELD(sprStandardManParams, stiffness),
    FIELD(sprStandardManParams, damping),
    FIELD(sprStandardManParams, drive),
    FIELD(sprStandardManParams, housing_mass),
    FIELD(sprStandardManParams, hip_width),
    FIELD(sprStandardManParams, contact),
    FIELD(sprStandardManParams, timestep),
    FIELD(sprStandardManParams, integrator),
    FIELD(sprStandardManParams, rtol),
    FIELD(sprStandardManParams, atol),
    FIELD(sprStandardManParams, backend),
    FIELD(sprStandardManParams, torque_mode),
    FIELD(sprStandardManParams, pd_kp),
    FIELD(sprStandardManParams, pd_kd),
    FIELD(sprStandardManParams, joint_damping),
    FIELD(sprStandardManParams, joint_stops),
    FIELD(sprStandardManParams, stop_margin),
    FIELD(sprStandardManParams, stop_stiffness),
    FIELD(sprStandardManParams, stop_damping),
    FIELD(sprStandardManParams, k1_stop_force),
    FIELD(sprStandardManParams, k1_one_sided),
    FIELD(sprStandardManParams, ff_harmonics),
    FIELD(sprStandardManParams, foot),
    FIELD(sprStandardManParams, foot_radius),
    FIELD(sprStandardManParams, foot_spheres),
    FIELD(sprStandardManParams, pelvis_tilt) LAYOUT_END,
    LAYOUT_BEGIN(sprSmSegment) FIELD(sprSmSegment, mass),
    FIELD(sprSmSegment, length),
    FIELD(sprSmSegment, com_x),
    FIELD(sprSmSegment, com_z),
    FIELD(sprSmSegment, inertia) LAYOUT_END,
    LAYOUT_BEGIN(sprWalkTorques) FIELD(sprWalkTorques, dt),
    FIELD(sprWalkTorques, n),
    FIELD(sprWalkTorques, tau) LAYOUT_END,
    LAYOUT_BEGIN(sprWalkOptions) FIELD(sprWalkOptions, duration),
    FIELD(sprWalkOptions, fall_height),
    FIELD(sprWalkOptions, impact_window),
    FIELD(sprWalkOptions, skip),
    FIELD(sprWalkOptions, drift_limit),
    FIELD(sprWalkOptions, record),
    FIELD(sprWalkOptions, replay),
    FIELD(sprWalkOptions, hook),
    FIELD(sprWalkOptions, user),
    FIELD(sprWalkOptions, terrain) LAYOUT_END,
    LAYOUT_BEGIN(sprWalkResult) FIELD(sprWalkResult, fell),
    FIELD(sprWalkResult, message),
    FIELD(sprWalkResult, t_end),
    FIELD(sprWalkResult, steps),
    FIELD(sprWalkResult, dt),
    FIELD(sprWalkResult, distance),
    FIELD(sprWalkResult, mean_speed),
    FIELD(sprWalkResult, steady_speed),
    FIELD(sprWalkResult, hip_height_min),
    FIELD(sprWalkResult, hip_height_mean),
    FIELD(sprWalkResult, nimpact),
    FIELD(sprWalkResult, impact_torque),
    FIELD(sprWalkResult, impact_power),
    FIELD(sprWalkResult, impact_torque_mean),
    FIELD(sprWalkResult, impact_power_mean),
    FIELD(sprWalkResult, peak_torque),
    FIELD(sprWalkResult, peak_power),
    FIELD(sprWalkResult, work_positive),
    FIELD(sprWalkResult, defl_min),
    FIELD(sprWalkResult, defl_max),
    FIELD(sprWalkResult, defl_rms),
    FIELD(sprWalkResult, spring_force_max),
    FIELD(sprWalkResult, tracking_error),
    FIELD(sprWalkResult, tracking_angle),
    FIELD(sprWalkResult, drift_rms),
    FIELD(sprWalkResult, drift_max),
    FIELD(sprWalkResult, t_drift),
    FIELD(sprWalkResult, slip_distance),
    FIELD(sprWalkResult, energy),
    FIELD(sprWalkResult, wall_seconds),
    FIELD(sprWalkResult, us_per_step),
    FIELD(sprWalkResult, heel_peak),
    FIELD(sprWalkResult, heel_share),
    FIELD(sprWalkResult, double_support),
    FIELD(sprWalkResult, flight),
    FIELD(sprWalkResult, impact_grf),
    FIELD(sprWalkResult, vcom_min),
    FIELD(sprWalkResult, vcom_max) LAYOUT_END,
    LAYOUT_BEGIN(sprOlasatBipedParams) FIELD(sprOlasatBipedParams, m2),
    FIELD(sprOlasatBipedParams, l2),
    FIELD(sprOlasatBipedParams, g),
    FIELD(sprOlasatBipedParams, beta),
    FIELD(sprOlasatBipedParams, psi),
    FIELD(sprOlasatBipedParams, zeta),
    FIELD(sprOlasatBipedParams, varsigma),
    FIELD(sprOlasatBipedParams, eta),
    FIELD(sprOlasatBipedParams, nu),
    FIELD(sprOlasatBipedParams, R),
    FIELD(sprOlasatBipedParams, a_over_R),
    FIELD(sprOlasatBipedParams, foot_length),
    FIELD(sprOlasatBipedParams, theta1_hs),
    FIELD(sprOlasatBipedParams, theta2_hs),
    FIELD(sprOlasatBipedParams, V0),
    FIELD(sprOlasatBipedParams, phi0),
    FIELD(sprOlasatBipedParams, transition_loss),
    FIELD(sprOlasatBipedParams, point_inertia),
    FIELD(sprOlasatBipedParams, dt),
    FIELD(sprOlasatBipedParams, t_max),
    FIELD(sprOlasatBipedParams, backend) LAYOUT_END,
    LAYOUT_BEGIN(sprOlasatSample) FIELD(sprOlasatSample, t),
    FIELD(sprOlasatSample, theta1),
    FIELD(sprOlasatSample, theta2),
    FIELD(sprOlasatSample, theta1_dot),
    FIELD(sprOlasatSample, theta2_dot),
    FIELD(sprOlasatSample, xb),
    FIELD(sprOlasatSample, zb),
    FIELD(sprOlasatSample, vbx),
    FIELD(sprOlasatSample, vbz),
    FIELD(sprOlasatSample, vb),
    FIELD(sprOlasatSample, kappa),
    FIELD(sprOlasatSample, tau),
    FIELD(sprOlasatSample, deflection),
    FIELD(sprOlasatSample, engaged),
    FIELD(sprOlasatSample, phase) LAYOUT_END,
    LAYOUT_BEGIN(sprOlasatStep) FIELD(sprOlasatStep, sustained),
    FIELD(sprOlasatStep, a_over_R),
    FIELD(sprOlasatStep, v_start),
    FIELD(sprOlasatStep, ke_hs_before),
    FIELD(sprOlasatStep, ke_hs_after),
    FIELD(sprOlasatStep, ke_ftd_before),
    FIELD(sprOlasatStep, ke_ftd_after),
    FIELD(sprOlasatStep, ke_end),
    FIELD(sprOlasatStep, v_ftd_before),
    FIELD(sprOlasatStep, v_ftd_after),
    FIELD(sprOlasatStep, theta1_dot_ftd),
    FIELD(sprOlasatStep, theta2_ftd),
    FIELD(sprOlasatStep, theta2_dot_md),
    FIELD(sprOlasatStep, t_ftd),
    FIELD(sprOlasatStep, t_md),
    FIELD(sprOlasatStep, t_end),
    FIELD(sprOlasatStep, t_A),
    FIELD(sprOlasatStep, t_D),
    FIELD(sprOlasatStep, t_E),
    FIELD(sprOlasatStep, tau_peak),
    FIELD(sprOlasatStep, v_end),
    FIELD(sprOlasatStep, heel_fz_min),
    FIELD(sprOlasatStep, toe_fz_min),
    FIELD(sprOlasatStep, drift),
    FIELD(sprOlasatStep, ledger) LAYOUT_END,
    LAYOUT_BEGIN(sprOlasatWalk) FIELD(sprOlasatWalk, nsteps),
    FIELD(sprOlasatWalk, step),
    FIELD(sprOlasatWalk, ke0),
    FIELD(sprOlasatWalk, dkappa),
    FIELD(sprOlasatWalk, mean_ftd_loss),
    FIELD(sprOlasatWalk, mean_hs_loss),
    FIELD(sprOlasatWalk, mean_step_loss),
    FIELD(sprOlasatWalk, mean_speed_loss),
    FIELD(sprOlasatWalk, transition_ke),
    FIELD(sprOlasatWalk, reset_ke),
    FIELD(sprOlasatWalk, reset_pe) LAYOUT_END,
    LAYOUT_BEGIN(sprPendulumParams) FIELD(sprPendulumParams, mass),
    FIELD(sprPendulumParams, length),
    FIELD(sprPendulumParams, g),
    FIELD(sprPendulumParams, kp),
    FIELD(sprPendulumParams, kd),
    FIELD(sprPendulumParams, theta0),
    FIELD(sprPendulumParams, omega0),
    FIELD(sprPendulumParams, duration),
    FIELD(sprPendulumParams, dt),
    FIELD(sprPendulumParams, theta_const),
    FIELD(sprPendulumParams, amp),
    FIELD(sprPendulumParams, freq),
    FIELD(sprPendulumParams, backend) LAYOUT_END,
    LAYOUT_BEGIN(sprPendulumRun) FIELD(sprPendulumRun, n),
    FIELD(sprPendulumRun, t),
    FIELD(sprPendulumRun, theta),
    FIELD(sprPendulumRun, theta_d),
    FIELD(sprPendulumRun, tau),
    FIELD(sprPendulumRun, kq),
    FIELD(sprPendulumRun, stiffness),
    FIELD(sprPendulumRun, kq_min),
    FIELD(sprPendulumRun, kq_max),
    FIELD(sprPendulumRun, tau_max_abs) LAYOUT_END,
    LAYOUT_BEGIN(sprRockerParams) FIELD(sprRockerParams, m_hip),
    FIELD(sprRockerParams, m_leg),
    FIELD(sprRockerParams, l),
    FIELD(sprRockerParams, leg_com),
    FIELD(sprRockerParams, leg_inertia),
    FIELD(sprRockerParams, slope),
    FIELD(sprRockerParams, R_f),
    FIELD(sprRockerParams, R_s),
    FIELD(sprRockerParams, P_s),
    FIELD(sprRockerParams, kp),
    FIELD(sprRockerParams, kd),
    FIELD(sprRockerParams, gain_mass),
    FIELD(sprRockerParams, m_foot),
    FIELD(sprRockerParams, foot_com),
    FIELD(sprRockerParams, foot_inertia),
    FIELD(sprRockerParams, dt),
    FIELD(sprRockerParams, t_max),
    FIELD(sprRockerParams, backend) LAYOUT_END,
    LAYOUT_BEGIN(sprRockerSample) FIELD(sprRockerSample, t),
    FIELD(sprRockerSample, theta_s),
    FIELD(sprRockerSample, theta_ns),
    FIELD(sprRockerSample, theta_s_dot),
    FIELD(sprRockerSample, theta_ns_dot),
    FIELD(sprRockerSample, theta_ank),
    FIELD(sprRockerSample, cop),
    FIELD(sprRockerSample, u),
    FIELD(sprRockerSample, u_des),
    FIELD(sprRockerSample, k_mech),
    FIELD(sprRockerSample, rolling) LAYOUT_END,
    LAYOUT_BEGIN(sprRockerStep) FIELD(sprRockerStep, x_next),
    FIELD(sprRockerStep, t_step),
    FIELD(sprRockerStep, t_roll),
    FIELD(sprRockerStep, step_length),
    FIELD(sprRockerStep, speed),
    FIELD(sprRockerStep, ke_loss),
    FIELD(sprRockerStep, motor_work),
    FIELD(sprRockerStep, trail_lift),
    FIELD(sprRockerStep, foot_ke),
    FIELD(sprRockerStep, drift),
    FIELD(sprRockerStep, scuffs) LAYOUT_END,
    LAYOUT_BEGIN(sprFixedPointOptions) FIELD(sprFixedPointOptions, tol),
    FIELD(sprFixedPointOptions, max_iter),
    FIELD(sprFixedPointOptions, fd_step),
    FIELD(sprFixedPointOptions, scale),
    FIELD(sprFixedPointOptions, central) LAYOUT_END,
    LAYOUT_BEGIN(sprFixedPointResult) FIELD(sprFixedPointResult, n),
    FIELD(sprFixedPointResult, converged),
    FIELD(sprFixedPointResult, iterations),
    FIELD(sprFixedPointResult, evaluations),
    FIELD(sprFixedPointResult, x),
    FIELD(sprFixedPointResult, residual),
    FIELD(sprFixedPointResult, jacobian),
    FIELD(sprFixedPointResult, eig_re),
    FIELD(sprFixedPointResult, eig_im),
    FIELD(sprFixedPointResult, eig_abs),
    FIELD(sprFixedPointResult, spectral_radius),
    FIELD(sprFixedPointResult, stable) LAYOUT_END,
    LAYOUT_BEGIN(sprOlasatInput) FIELD(sprOlasatInput, theta2_dot_md),
    FIELD(sprOlasatInput, phi0),
    FIELD(sprOlasatInput, theta1_hs),
    FIELD(sprOlasatInput, K_t),
    FIELD(sprOlasatInput, dL_col),
    FIELD(sprOlasatInput, dL_dss),
    FIELD(sprOlasatInput, m2),
    FIELD(sprOlasatInput, l2),
    FIELD(sprOlasatInput, g),
    FIELD(sprOlasatInput, K_sp2),
    FIELD(sprOlasatInput, R),
    FIELD(sprOlasatInput, K_adjust) LAYOUT_END,
    LAYOUT_BEGIN(sprOlasatOutput) FIELD(sprOlasatOutput, a),
    FIELD(sprOlasatOutput, a_over_R),
    FIELD(sprOlasatOutput, dvartheta),
    FIELD(sprOlasatOutput, theta2_dot_en),
    FIELD(sprOlasatOutput, K_adjust),
    FIELD(sprOlasatOutput, clamped) LAYOUT_END,
    LAYOUT_BEGIN(sprSeries) FIELD(sprSeries, name),
    FIELD(sprSeries, x),
    FIELD(sprSeries, y),
    FIELD(sprSeries, n),
    FIELD(sprSeries, style),
    FIELD(sprSeries, color) LAYOUT_END,
    LAYOUT_BEGIN(sprPanel) FIELD(sprPanel, title),
    FIELD(sprPanel, xlabel),
    FIELD(sprPanel, ylabel),
    FIELD(sprPanel, series),
    FIELD(sprPanel, nseries) LAYOUT_END,
    LAYOUT_BEGIN(sprQuasiSummary) FIELD(sprQuasiSummary, defined),
    FIELD(sprQuasiSummary, min),
    FIELD(sprQuasiSummary, max),
    FIELD(sprQuasiSummary, mean),
    FIELD(sprQuasiSummary, positive),
    FIELD(sprQuasiSummary, negative),
    FIELD(sprQuasiSummary, max_abs_tau) LAYOUT_END,
    LAYOUT_BEGIN(sprDropAnyOptions) FIELD(sprDropAnyOptions, height),
    FIELD(sprDropAnyOptions, duration),
    FIELD(sprDropAnyOptions, dt),
    FIELD(sprDropAnyOptions, integrator),
    FIELD(sprDropAnyOptions, hold),
    FIELD(sprDropAnyOptions, hold_kp),
    FIELD(sprDropAnyOptions, hold_kd),
    FIELD(sprDropAnyOptions, rest_window),
    FIELD(sprDropAnyOptions, hook),
    FIELD(sprDropAnyOptions, user) LAYOUT_END,
    LAYOUT_BEGIN(sprDropFoot) FIELD(sprDropFoot, name),
    FIELD(sprDropFoot, peak_fz) LAYOUT_END,
    LAYOUT_BEGIN(sprDropAny) FIELD(sprDropAny, drop),
    FIELD(sprDropAny, mass),
    FIELD(sprDropAny, weight),
    FIELD(sprDropAny, dt),
    FIELD(sprDropAny, integrator),
    FIELD(sprDropAny, steps),
    FIELD(sprDropAny, settled),
    FIELD(sprDropAny, touched),
    FIELD(sprDropAny, grf_rest),
    FIELD(sprDropAny, peak_grf),
    FIELD(sprDropAny, nfeet),
    FIELD(sprDropAny, feet),
    FIELD(sprDropAny, max_residual_rel) LAYOUT_END,
};
enum { NLAYOUT = sizeof g_layouts / sizeof g_layouts[0] };

static int first_models_layout(void) {
  for (int k = 0; k < NLAYOUT; k++)
    if (strcmp(g_layouts[k].name, FIRST_MODELS_LAYOUT) == 0) return k;
  fail_msg("tests/test_abi.c: no layout named %s", FIRST_MODELS_LAYOUT);
  return NLAYOUT;
}

static int count_fields(Layout* L) {
  int n = 0;
  while (n < (int)(sizeof L->f / sizeof L->f[0]) && L->f[n].name) n++;
  return n;
}

static int by_offset(const void* a, const void* b) {
  const Field *x = a, *y = b;
  return x->offset < y->offset ? -1 : x->offset > y->offset;
}

static size_t round_up(size_t v, size_t a) { return (v + a - 1) / a * a; }

static uint64_t fnv(uint64_t h, uint64_t v) {
  for (int i = 0; i < 8; i++) {
    h ^= (v >> (8 * i)) & 0xff;
    h *= 1099511628211ull;
  }
  return h;
}

// Each list covers its struct: sorted by offset, every field starts where the previous one ends
// (rounded up to its alignment) and the struct ends after the last (rounded up to its own).
static void test_lists_cover_the_structs(void** state) {
  (void)state;
  for (int k = 0; k < NLAYOUT; k++) {
    Layout* L = &g_layouts[k];
    L->n = count_fields(L);
    assert_true(L->n > 0 && L->n < (int)(sizeof L->f / sizeof L->f[0]));
    qsort(L->f, (size_t)L->n, sizeof L->f[0], by_offset);
    size_t end = 0;
    for (int i = 0; i < L->n; i++) {
      const Field* f = &L->f[i];
      if (f->offset != round_up(end, f->align))
        fail_msg(
            "%s: field '%s' is at offset %zu, but the listed fields end at %zu: a field is missing from "
            "the list (sprung/xmacro.h or tests/test_abi.c)",
            L->name, f->name, f->offset, end);
      end = f->offset + f->size;
    }
    if (round_up(end, L->align) != L->size)
      fail_msg("%s: sizeof is %zu, but the listed fields end at %zu: a field at the end is missing from the list",
               L->name, L->size, end);
  }
}

// ---- the field names the headers declare

typedef struct {
  char name[64];
  char file[64]; // e.g. "analysis/drop.h"
  char* body;    // between the braces, comments blanked
  int models;    // in sprung/analysis/ or sprung/robots/ (libsprung_models)
  int plugin;    // in plugin.h: versioned by SPR_PLUGIN_ABI, not fingerprinted here
} HeaderStruct;

static HeaderStruct g_hs[256];
static int g_nhs;

// Blank comments (keeping string literals, which may hold "//") in place.
static void blank_comments(char* s) {
  for (char* p = s; *p; p++) {
    if (*p == '"') {
      for (p++; *p && *p != '"'; p++)
        if (*p == '\\' && p[1]) p++;
      if (!*p) return;
    } else if (p[0] == '/' && p[1] == '/') {
      for (; *p && *p != '\n'; p++) *p = ' ';
      if (!*p) return;
    } else if (p[0] == '/' && p[1] == '*') {
      for (; *p && !(p[0] == '*' && p[1] == '/'); p++)
        if (*p != '\n') *p = ' ';
      if (!*p) return;
      p[0] = p[1] = ' ';
      p++;
    }
  }
}

static int is_ident(char c) {
  return c == '_' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
}

// Every "struct NAME { ... }" of one header, typedef'd or not (an opaque "typedef struct NAME
// NAME;" has no body; an anonymous struct fails, as it could not be listed by name).
static void read_header(const char* dir, const char* sub, const char* fname, int models) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s%s", dir, sub, fname);
  FILE* f = fopen(path, "rb");
  if (!f) fail_msg("cannot open %s", path);
  fseek(f, 0, SEEK_END);
  long len = ftell(f);
  fseek(f, 0, SEEK_SET);
  char* text = malloc((size_t)len + 1);
  assert_non_null(text);
  assert_int_equal(fread(text, 1, (size_t)len, f), (size_t)len);
  text[len] = 0;
  fclose(f);
  blank_comments(text);
  static const char kw[] = "struct";
  for (char* p = strstr(text, kw); p; p = strstr(p, kw)) {
    int word = (p == text || !is_ident(p[-1])) && !is_ident(p[sizeof kw - 1]);
    p += sizeof kw - 1;
    if (!word) continue;
    while (*p == ' ' || *p == '\t' || *p == '\n') p++;
    char* q = p;
    while (is_ident(*q)) q++;
    char* brace = q;
    while (*brace == ' ' || *brace == '\t' || *brace == '\n') brace++;
    if (*brace != '{') continue;
    if (q == p) fail_msg("%s: an anonymous struct, which this test cannot list: give it a name", path);
    char* end = strchr(brace, '}');
    if (!end) fail_msg("%s: struct %.*s has no closing brace", path, (int)(q - p), p);
    char* nested = strchr(brace + 1, '{');
    if (nested && nested < end)
      fail_msg("%s: struct %.*s has a nested brace, which this test cannot read", path, (int)(q - p), p);
    assert_true(g_nhs < (int)(sizeof g_hs / sizeof g_hs[0]) && q - p < 64);
    HeaderStruct* h = &g_hs[g_nhs++];
    snprintf(h->name, sizeof h->name, "%.*s", (int)(q - p), p);
    snprintf(h->file, sizeof h->file, "%s%s", sub, fname);
    h->body = strndup(brace + 1, (size_t)(end - brace - 1));
    h->models = models;
    h->plugin = !models && strcmp(fname, "plugin.h") == 0;
    p = end;
  }
  free(text);
}

static void read_headers(void) {
  if (g_nhs) return;
  static const char* const subs[] = {"", "analysis/", "robots/"};
  for (int k = 0; k < 3; k++) {
    char dir[512];
    snprintf(dir, sizeof dir, "%s/include/sprung/%s", SPRUNG_SOURCE_DIR, subs[k]);
    DIR* d = opendir(dir);
    if (!d) fail_msg("cannot open %s", dir);
    for (struct dirent* e; (e = readdir(d));) {
      size_t n = strlen(e->d_name);
      if (n > 2 && strcmp(e->d_name + n - 2, ".h") == 0)
        read_header(SPRUNG_SOURCE_DIR "/include/sprung", subs[k], e->d_name, k > 0);
    }
    closedir(d);
  }
}

static int listed(const Layout* L, const char* name) {
  for (int i = 0; i < count_fields((Layout*)L); i++)
    if (strcmp(L->f[i].name, name) == 0) return 1;
  return 0;
}

// The declarators of a struct body: each declaration up to ';', split at ',', the last identifier
// of each piece after dropping array bounds ("double a, b[3];" declares a and b).
static int body_fields(const char* body, char names[][64], int max) {
  int n = 0;
  const char* p = body;
  while (*p) {
    const char* semi = strchr(p, ';');
    if (!semi) break;
    char decl[512];
    size_t k = 0;
    for (int depth = 0; p < semi && k + 1 < sizeof decl; p++) {
      if (*p == '[')
        depth++;
      else if (*p == ']')
        depth--;
      else if (!depth)
        decl[k++] = *p;
    }
    decl[k] = 0;
    p = semi + 1;
    for (char* piece = strtok(decl, ","); piece; piece = strtok(NULL, ",")) {
      const char *last = NULL, *lend = NULL;
      for (char* c = piece; *c;) {
        if (is_ident(*c)) {
          last = c;
          while (is_ident(*c)) c++;
          lend = c;
        } else {
          c++;
        }
      }
      if (last && n < max) snprintf(names[n++], 64, "%.*s", (int)(lend - last), last);
    }
  }
  return n;
}

// Each hand-written list names exactly the fields its header declares, and every struct with a
// body in sprung/, sprung/analysis/ and sprung/robots/ has a list (sprModel, sprData and sprEnergy from xmacro.h),
// except the plugin ABI's in plugin.h.
static void test_lists_name_the_header_fields(void** state) {
  (void)state;
  read_headers();
  for (int k = 0; k < NLAYOUT; k++) {
    const Layout* L = &g_layouts[k];
    if (L->xmacro) continue;
    const HeaderStruct* h = NULL;
    for (int j = 0; j < g_nhs && !h; j++)
      if (strcmp(g_hs[j].name, L->name) == 0) h = &g_hs[j];
    if (!h) fail_msg("%s: no \"typedef struct %s {\" in include/sprung/, analysis/ or robots/", L->name, L->name);
    if (h->models != (k >= first_models_layout()))
      fail_msg("%s (include/sprung/%s) is listed with the other library's layouts in tests/test_abi.c", L->name,
               h->file);
    char names[96][64];
    int n = body_fields(h->body, names, 96);
    assert_true(n < 96);
    for (int i = 0; i < n; i++)
      if (!listed(L, names[i]))
        fail_msg("%s: field '%s' (include/sprung/%s) is missing from its list in tests/test_abi.c", L->name, names[i],
                 h->file);
    if (n != count_fields((Layout*)L))
      fail_msg("%s: include/sprung/%s declares %d fields, tests/test_abi.c lists %d", L->name, h->file, n,
               count_fields((Layout*)L));
  }
  for (int j = 0; j < g_nhs; j++) {
    if (g_hs[j].plugin) continue;
    int found = 0;
    for (int k = 0; k < NLAYOUT && !found; k++) found = strcmp(g_layouts[k].name, g_hs[j].name) == 0;
    if (!found)
      fail_msg(
          "%s (include/sprung/%s) is a public struct with no layout list in tests/test_abi.c: "
          "add one (and bump SPRUNG_SOVERSION)",
          g_hs[j].name, g_hs[j].file);
  }
  for (int j = 0; j < g_nhs; j++) free(g_hs[j].body);
  g_nhs = 0;
}

// one library's fingerprint: its layouts [k0, k1) of g_layouts
static uint64_t fingerprint(int k0, int k1) {
  uint64_t h = 1469598103934665603ull;
  for (int k = k0; k < k1; k++) {
    Layout* L = &g_layouts[k];
    L->n = count_fields(L);
    qsort(L->f, (size_t)L->n, sizeof L->f[0], by_offset);
    h = fnv(fnv(fnv(h, (uint64_t)(k - k0)), L->size), L->align);
    for (int i = 0; i < L->n; i++) h = fnv(fnv(h, L->f[i].offset), L->f[i].size);
  }
  return h;
}

static void check_soversion(const char* lib, const char* var, int soversion, const Recorded* rec, uint64_t h) {
  print_message("%s: layout fingerprint 0x%016llx, %s %d\n", lib, (unsigned long long)h, var, soversion);
  if (h != rec->fingerprint && soversion == rec->soversion)
    fail_msg(
        "%s: the layout of a public struct changed (fingerprint 0x%016llx, recorded 0x%016llx for soversion "
        "%d): bump %s in CMakeLists.txt and record the new pair {%d, 0x%016llx} in tests/test_abi.c",
        lib, (unsigned long long)h, (unsigned long long)rec->fingerprint, rec->soversion, var, rec->soversion + 1,
        (unsigned long long)h);
  if (soversion != rec->soversion || h != rec->fingerprint)
    fail_msg(
        "%s: %s is %d but tests/test_abi.c records soversion %d: record the new pair {%d, 0x%016llx} in "
        "tests/test_abi.c",
        lib, var, soversion, rec->soversion, soversion, (unsigned long long)h);
}

static void test_layout_fingerprint(void** state) {
  (void)state;
  if (sizeof(void*) != 8 || sizeof(int) != 4 || _Alignof(double) != 8)
    skip(); // the recorded layout is that of LP64 targets (x86-64 and AArch64 Linux)
  const int km = first_models_layout();
  check_soversion("libsprung", "SPRUNG_SOVERSION", SPRUNG_SOVERSION, &kEngine, fingerprint(0, km));
  check_soversion("libsprung_models", "SPRUNG_MODELS_SOVERSION", SPRUNG_MODELS_SOVERSION, &kModels,
                  fingerprint(km, NLAYOUT));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_lists_cover_the_structs),
      cmocka_unit_test(test_lists_name_the_header_fields),
      cmocka_unit_test(test_layout_fingerprint),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
