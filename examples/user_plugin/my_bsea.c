/* sprung example — user_plugin/my_bsea.c: a user's own actuator plugin, built as a shared
 * object and loaded at run time (spr_plugin_load, `--plugin`, or <sprung:plugin path=.../>).
 *
 * It re-implements the built-in b-SEA from its equations, using nothing but the public plugin
 * header, so the two can be swapped and compared (examples/swap_actuator.c). Motor position psi
 * in joint units (psi = theta / z, z = N ratio), spring k and damper c on the joint side:
 *   tau_s   = k (psi - q) + c (psid - qd)                           torque on the joint
 *   tau_m   = clamp(z^2 kp (psi_set - psi) - z^2 kd psid, +-tau_max ratio)
 *   B psidd = tau_m - tau_s - z^2 b psid,        B = z^2 (J_rotor + J_gear)
 *   psi_set = target + hold/k + hold/(z^2 kp)
 * Build: cc -shared -fPIC -fvisibility=hidden -I<sprung>/include my_bsea.c -o my_bsea.so
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>

#include "sprung/plugin.h"

// parameter order is private to this file; users set parameters by name
enum { N_, JR, JG, RATIO, KP, KD, BF, TARGET, HOLD, TMAX, TLIM, K, C, NPARAM };

static const sprParam params[NPARAM] = {
    {"N", "", 66, 0, INFINITY, "gearbox ratio, > 0"},
    {"J_rotor", "kg*m^2", 3.35e-6, 0, INFINITY, "rotor inertia"},
    {"J_gear", "kg*m^2", 0.7e-7, 0, INFINITY, "gearbox inertia at the motor shaft"},
    {"ratio", "", 1, 0, INFINITY, "transmission between gearbox output and joint, > 0"},
    {"kp", "N*m/rad", 0.5, 0, INFINITY, "PD stiffness at the motor shaft"},
    {"kd", "N*m*s/rad", 2e-3, 0, INFINITY, "PD damping at the motor shaft"},
    {"b", "N*m*s/rad", 0, 0, INFINITY, "viscous motor friction at the motor shaft"},
    {"target", "rad", 0, -INFINITY, INFINITY, "joint angle at which hold is delivered at rest"},
    {"hold", "N*m", 0, -INFINITY, INFINITY, "joint torque at rest at q = target"},
    {"tau_max", "N*m", INFINITY, 0, INFINITY, "motor torque saturation at the gearbox output"},
    {"tau_limit", "N*m", 12, 0, INFINITY, "gearbox torque above which over_limit is set"},
    {"k", "N*m/rad", 87, 0, INFINITY, "series spring stiffness, joint side, > 0"},
    {"c", "N*m*s/rad", 0, 0, INFINITY, "parallel damper, joint side"},
};

static const char* const extra_names[] = {"motor_pos", "motor_vel", "over_limit"};

typedef struct {
  double z, B, Kp, Kd, Bf, lim, set;
} Derived;

// everything the equations need, from the parameters
static Derived derive(const double* p) {
  Derived d;
  d.z = p[N_] * p[RATIO];
  d.B = d.z * d.z * (p[JR] + p[JG]);
  d.Kp = d.z * d.z * p[KP];
  d.Kd = d.z * d.z * p[KD];
  d.Bf = d.z * d.z * p[BF];
  d.lim = p[TMAX] * p[RATIO];
  d.set = p[HOLD] == 0 ? p[TARGET] : p[TARGET] + p[HOLD] / p[K] + p[HOLD] / d.Kp;
  return d;
}

static int validate(const double* p, int njoint, const sprJointInfo* joints, char* err, size_t errsz) {
  const char* why = NULL;
  if (joints[0].prismatic)
    why = "acts on rotary joints only";
  else if (!(p[N_] > 0) || !(p[RATIO] > 0))
    why = "N and ratio must be > 0";
  else if (!(p[JR] + p[JG] > 0))
    why = "J_rotor + J_gear must be > 0";
  else if (!(p[K] > 0))
    why = "k must be > 0";
  else if (!(p[TMAX] > 0))
    why = "tau_max must be > 0";
  else if (p[HOLD] != 0 && !(p[KP] > 0))
    why = "hold needs kp > 0";
  else if (fabs(p[HOLD]) > p[TMAX] * p[RATIO])
    why = "hold exceeds tau_max";
  if (why) snprintf(err, errsz, "%s", why);
  return why != NULL;
}

// The per-instance scratch block (instance_size bytes, zeroed at reset): the derived constants,
// computed on the first call. A model's parameters never change, so the cache stays valid.
typedef struct {
  int ready;
  Derived d;
} Cache;

static Derived derived(const sprActuatorContext* c) {
  Cache* cache = c->user;
  if (!cache->ready) {
    cache->d = derive(c->p);
    cache->ready = 1;
  }
  return cache->d;
}

static void init(const sprActuatorInit* io) {
  Derived d = derived(&io->ctx);
  const double k = io->ctx.p[K];
  // at rest where the motor's forces balance: Kp (set - psi) = k (psi - q0)
  io->x[0] = (d.Kp * d.set + k * io->ctx.joint[0].q0) / (d.Kp + k);
  io->xd[0] = 0;
}

static void compute(const sprActuatorCompute* io) {
  const double* p = io->ctx.p;
  Derived d = derived(&io->ctx);
  const double psi = io->x[0], psid = io->xd[0];
  const double defl = psi - io->ctx.q[0], rate = psid - io->ctx.qd[0];
  const double spring = p[K] * defl + p[C] * rate;
  double motor = d.Kp * (d.set - psi) - d.Kd * psid;
  if (motor > d.lim) motor = d.lim;
  if (motor < -d.lim) motor = -d.lim;
  const double friction = -d.Bf * psid;
  io->xdd[0] = (motor - spring + friction) / d.B;

  sprActuatorTelemetry* o = io->out;
  o->tau[0] = spring;
  o->tau_elastic = spring;
  o->tau_gearbox = spring / p[RATIO];
  o->tau_motor = motor / p[RATIO];
  o->E_elastic = 0.5 * p[K] * defl * defl;
  o->E_kinetic = 0.5 * d.B * psid * psid;
  o->P_motor = motor * psid;
  o->P_dissipated = p[C] * rate * rate - friction * psid;
  o->extra[0] = psi;
  o->extra[1] = psid;
  o->extra[2] = fabs(o->tau_gearbox) > p[TLIM];
}

// the one symbol a plugin shared object must export; the registry copies the table, so it may
// be built at run time (fields this header does not know stay zero: spr_plugin_default)
SPR_PLUGIN_EXPORT const sprActuatorPlugin* spr_plugin_entry(void);
SPR_PLUGIN_EXPORT const sprActuatorPlugin* spr_plugin_entry(void) {
  static sprActuatorPlugin p;
  p = spr_plugin_default();
  p.name = "my_bsea";
  p.summary = "user plugin: series elastic actuator (an independent copy of the built-in bsea)";
  p.njoint = 1;
  p.ncoord = 1;
  p.nparam = NPARAM;
  p.params = params;
  p.nextra = 3;
  p.extra_names = extra_names;
  p.instance_size = sizeof(Cache);
  p.validate = validate;
  p.init = init;
  p.compute = compute;
  return &p;
}
