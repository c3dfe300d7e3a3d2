/* sprung — actuators/builtin.c: the list of built-in actuator plugins. Each plugin lives in
 * its own file and uses only the public plugin API (include/sprung/plugin.h), plus the shared
 * motor model actuators/motor.h for the motorised ones. */
#include "sprung/plugin.h"

extern const sprActuatorPlugin spr_actuator_spring;
extern const sprActuatorPlugin spr_actuator_stiff;
extern const sprActuatorPlugin spr_actuator_bsea;
extern const sprActuatorPlugin spr_actuator_impedance;
extern const sprActuatorPlugin spr_actuator_tendon;
extern const sprActuatorPlugin spr_actuator_tendon2;
extern const sprActuatorPlugin spr_actuator_rasat;
extern const sprActuatorPlugin spr_actuator_lasat;
extern const sprActuatorPlugin spr_actuator_olasat;

const sprActuatorPlugin* const* spr__builtin_plugins(int* n);

const sprActuatorPlugin* const* spr__builtin_plugins(int* n) {
  static const sprActuatorPlugin* const list[] = {
      &spr_actuator_spring,  &spr_actuator_stiff, &spr_actuator_bsea,  &spr_actuator_impedance, &spr_actuator_tendon,
      &spr_actuator_tendon2, &spr_actuator_rasat, &spr_actuator_lasat, &spr_actuator_olasat,
  };
  *n = (int)(sizeof list / sizeof list[0]);
  return list;
}
