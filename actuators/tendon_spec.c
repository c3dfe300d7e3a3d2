/* sprung — actuators/tendon_spec.c: the spec-level tendon API (include/sprung/tendon.h):
 * evaluation and stiffness of a spec's tendon actuator. Uses only public headers. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sprung/actuator.h"
#include "sprung/tendon.h"

// the actuator's current parameter values, in declaration order
static sprStatus spec_params(const sprSpec* s, int a, const sprActuatorPlugin** pl, double* p, int cap, char* err,
                             size_t errsz) {
  const sprActuatorPlugin* plugin = spr_spec_actuator_plugin(s, a);
  if (!plugin || (strcmp(plugin->name, "tendon") != 0 && strcmp(plugin->name, "tendon2") != 0)) {
    if (err && errsz) snprintf(err, errsz, "actuator %d is not a tendon or tendon2 actuator", a);
    return SPR_ERR_INVALID;
  }
  if (plugin->nparam > cap) return SPR_ERR_INVALID;
  for (int k = 0; k < plugin->nparam; k++) {
    p[k] = spr_spec_actuator_param(s, a, plugin->params[k].name);
    if (isnan(p[k])) {
      if (err && errsz) snprintf(err, errsz, "required parameter '%s' is not set", plugin->params[k].name);
      return SPR_ERR_INVALID;
    }
  }
  *pl = plugin;
  return SPR_OK;
}

sprStatus spr_tendon_spec_eval(const sprSpec* s, int actuator, const double* q, const double* takeup,
                               sprTendonState* out, char* err, size_t errsz) {
  double p[64];
  const sprActuatorPlugin* pl;
  sprStatus st = spec_params(s, actuator, &pl, p, 64, err, errsz);
  if (st != SPR_OK) return st;
  return spr_tendon_eval(pl, p, q, takeup, out, err, errsz);
}

sprStatus spr_tendon_stiffness(const sprSpec* s, int actuator, const double* q, const double* takeup, double* K,
                               char* err, size_t errsz) {
  sprTendonState t;
  sprStatus st = spr_tendon_spec_eval(s, actuator, q, takeup, &t, err, errsz);
  if (st != SPR_OK || !K) return st == SPR_OK ? SPR_ERR_INVALID : st;
  memcpy(K, t.K, (size_t)(t.njoint * t.njoint) * sizeof(double));
  return SPR_OK;
}
