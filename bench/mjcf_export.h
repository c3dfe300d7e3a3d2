/* sprung bench — mjcf_export.h: write a compiled sprung model as an MJCF model for MuJoCo, and
 * move states between the two. Benchmark and test code only: never part of the library.
 *
 * The mapping (bench/README.md has the table and what differs):
 *   bodies      one MJCF body per sprung body, nested as the tree, at its joint frame (pos, quat);
 *               <inertial> with the mass, the COM offset and the full inertia tensor
 *   joints      revolute -> hinge, prismatic -> slide, fixed -> no joint; stiffness/springref,
 *               damping, armature (sprung's dof_armature: joint armature + the stiff plugin's
 *               reflected inertia); limits -> range with solreflimit in direct form (approximate)
 *   root        fixed -> no joint; slider -> slide along the world axis; planar x-z (+ pitch) ->
 *               slides along world x and z (+ hinge about world y); floating -> free joint
 *   bsea        the motor psi as a hinge DOF of its own (a massless body on the world) with
 *               armature B = z^2 (J_rotor + J_gear) and damping z^2 b; the series spring k and
 *               damper c as a fixed tendon psi - q (springlength 0); the PD as a general
 *               actuator on the motor, force = kpj (ctrl - psi) - kdj psidot, ctrl = psi_set
 *   stiff       the PD as a general actuator on the joint, ctrl = q_set; z^2 b as joint damping
 *   spring      joint stiffness (at its rest) and damping
 *   contacts    spheres (points: a sphere of point_radius whose lowest point is the contact
 *               point at the initial state) against a plane; soft contact solref in direct form
 *               (-contact_k, -contact_c), sliding friction mu_s (or the given value)
 *   options     timestep, gravity, integrator (Euler or RK4); a keyframe "initial" holds the
 *               sprung data's state and the setpoints */
#ifndef SPRUNG_BENCH_MJCF_EXPORT_H
#define SPRUNG_BENCH_MJCF_EXPORT_H

#include <mujoco/mujoco.h>

#include "sprung/sprung.h"

typedef struct sprMjcfOptions {
  double point_radius; ///< m, sphere radius standing in for a point contact (default 2 mm)
  double contact_k;    ///< solref direct stiffness (default 0: MuJoCo's default solref)
  double contact_c;    ///< solref direct damping
  double contact_d;    ///< constant impedance: solimp (d, d, ...); 0 (default): MuJoCo's default solimp
  double friction;     ///< sliding friction; < 0 (default): each contact's mu_s
  double timestep;     ///< s; 0 (default): the model's
  int integrator;      ///< -1 (default): the model's; else SPR_INTEGRATOR_EULER or _RK4
  int urdf;            ///< write URDF for MuJoCo's URDF import instead (flat, for trees nested deeper
                       ///< than MuJoCo's XML parser allows, ~100 bodies); fixed root, bodies and
                       ///< joints only; the options then come from spr_mjcf_apply_options
} sprMjcfOptions;

sprMjcfOptions spr_mjcf_options_default(void);

/// MJCF text (malloc'd, free() it) for model m with the initial state of d (d may be NULL:
/// the model's initial state without actuator internal state). NULL with a message on failure.
char* spr_mjcf_export(const sprModel* m, const sprData* d, const sprMjcfOptions* o, char* err, size_t errsz);

/// Compile MJCF (or URDF) text with MuJoCo (through a virtual file, nothing is written).
mjModel* spr_mjcf_load(const char* xml, char* err, size_t errsz);
/// Set timestep, gravity and integrator on a loaded model (what URDF cannot say).
void spr_mjcf_apply_options(const sprModel* m, const sprMjcfOptions* o, mjModel* mm);

/// Where each sprung coordinate lives in the MuJoCo model (found by name).
typedef struct sprMjcfMap {
  int nq, nv, nx;
  int* qpos;    ///< (nq) qpos index of sprung q[k]
  int* qvel;    ///< (nv) qvel index of sprung qd[k]
  int* xpos;    ///< (nx) qpos index of actuator internal coordinate x[k]
  int* xvel;    ///< (nx) qvel index of xd[k]
  int floating; ///< free root: angular velocities are world (sprung) vs local (MuJoCo)
} sprMjcfMap;

int spr_mjcf_map(const sprModel* m, const mjModel* mm, sprMjcfMap* map, char* err, size_t errsz);
void spr_mjcf_map_free(sprMjcfMap* map);
/// Copy sprung's state (q, qd, x, xd, time) into MuJoCo's qpos, qvel, time.
void spr_mjcf_put_state(const sprModel* m, const sprData* d, const sprMjcfMap* map, const mjModel* mm, mjData* md);
/// Reset MuJoCo's data to the exported initial state: the keyframe if there is one, else the
/// state of d (a sprung data in its initial state) copied over.
void spr_mjcf_reset(const sprModel* m, const sprData* d, const sprMjcfMap* map, const mjModel* mm, mjData* md);
/// MuJoCo's qacc as sprung's (qdd, xdd): nv + nx values written to out.
void spr_mjcf_get_accel(const sprModel* m, const sprMjcfMap* map, const mjModel* mm, const mjData* md, double* out);

#endif
