/* sprung — robots/biobiped1_tendons.c: BioBiped1's muscle-tendon units of seed 003 for the
 * generic "tendon" plugin (include/sprung/robots/biobiped1_tendons.h). Public API only. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "sprung/actuator.h"
#include "sprung/robots/biobiped1_tendons.h"

#define DEG (M_PI / 180.0)

// Calibrated attachment-point table (hole -> distance from the joint axis). Not published:
// fitted to seed 003's linearised stiffnesses 36/19 and 56/56 N m/rad (docs/guide/robots.md).
static const double kAttach[SPR_BIOBIPED1_NATTACH] = {0.0373, 0.0446, 0.0519, 0.0592, 0.0666};

double spr_biobiped1_attach_radius(int hole) {
  return hole >= 1 && hole <= SPR_BIOBIPED1_NATTACH ? kAttach[hole - 1] : NAN;
}

// Seed 003, section III.C. Set 1: VAS 7.9 N/mm at point 5, PL 4.1 N/mm, q0 = -85 deg (knee);
// SOL 6.7 N/mm at point 3, TA 4.1 N/mm, q0 = 10 deg (ankle). Set 2: VAS 15.5 N/mm at point 4,
// PL 8 N/mm, q0 = -75 deg; SOL 15.5 N/mm at point 4, TA 6.7 N/mm, q0 = 20 deg.
// Sign: one pitch sense (knee flexion and ankle plantarflexion negative). VAS, a knee extensor,
// and TA, an ankle dorsiflexor, are stretched by decreasing angles (sign -1); PL, a knee flexor,
// and SOL, an ankle plantarflexor, by increasing angles (sign +1). In the drop posture (knee
// -25, ankle -14 deg) both passive partners are taut and both active muscles are wound in by
// their motors: PL stretched by 60 deg (Set 2: 50), TA by 24 deg (34).
// The passive partners' lever arms are not published: both run over a 15 mm pulley (decision
// and reasons in docs/guide/robots.md); the active muscles' motor pulley is assumed 20 mm.
#define PASSIVE_ARM 0.015
#define MOTOR_PULLEY 0.02

typedef struct {
  const char* name;
  int active;
  double sign;
  double k[2];      // N/m, set 1 and 2
  double attach[2]; // hole number, 0: PASSIVE_ARM
  double q0[2];     // rad
} Muscle;

static const Muscle kMuscles[] = {
    {"VAS", 1, -1, {7.9e3, 15.5e3}, {5, 4}, {-85 * DEG, -75 * DEG}},
    {"PL", 0, +1, {4.1e3, 8.0e3}, {0, 0}, {-85 * DEG, -75 * DEG}},
    {"SOL", 1, +1, {6.7e3, 15.5e3}, {3, 4}, {10 * DEG, 20 * DEG}},
    {"TA", 0, -1, {4.1e3, 6.7e3}, {0, 0}, {10 * DEG, 20 * DEG}},
};

sprStatus spr_biobiped1_tendon_preset(sprSpec* s, int actuator, const char* muscle, int set, char* err, size_t errsz) {
  const sprActuatorPlugin* pl = spr_spec_actuator_plugin(s, actuator);
  if (!pl || strcmp(pl->name, "tendon") != 0) {
    if (err && errsz) snprintf(err, errsz, "actuator %d is not a 'tendon' actuator", actuator);
    return SPR_ERR_INVALID;
  }
  if (set != 1 && set != 2) {
    if (err && errsz) snprintf(err, errsz, "BioBiped1 tendon set %d does not exist (1 or 2)", set);
    return SPR_ERR_INVALID;
  }
  const Muscle* mu = NULL;
  for (size_t i = 0; i < sizeof kMuscles / sizeof kMuscles[0] && muscle; i++)
    if (strcasecmp(kMuscles[i].name, muscle) == 0) mu = &kMuscles[i];
  if (!mu) {
    if (err && errsz)
      snprintf(err, errsz, "unknown BioBiped1 muscle '%s' (VAS, PL, SOL, TA)", muscle ? muscle : "(null)");
    return SPR_ERR_INVALID;
  }
  int i = set - 1;
  struct {
    const char* name;
    double v;
  } kv[] = {
      {"k", mu->k[i]},    {"active", mu->active},
      {"sign", mu->sign}, {"q0", mu->q0[i]},
      {"geom", 0},        {"r", mu->attach[i] > 0 ? spr_biobiped1_attach_radius((int)mu->attach[i]) : PASSIVE_ARM},
      {"pretension", 0},  {"r_motor", MOTOR_PULLEY}};
  for (size_t k = 0; k < sizeof kv / sizeof kv[0]; k++)
    if (spr_spec_set_actuator_param(s, actuator, kv[k].name, kv[k].v) != SPR_OK) {
      if (err && errsz) snprintf(err, errsz, "%s", spr_spec_error(s));
      return SPR_ERR_INVALID;
    }
  if (!mu->active && spr_spec_set_actuator_param(s, actuator, "hold", 0) != SPR_OK) {
    if (err && errsz) snprintf(err, errsz, "%s", spr_spec_error(s));
    return SPR_ERR_INVALID;
  }
  return SPR_OK;
}
