/* sprung — engine/plugin_v1.h: the layout of plugin ABI 1 (the first), which the loader still
 * accepts and adapts (engine/actuators.c). Private: a copy of the old public structs under other
 * names. sprParam, sprJointInfo and sprActuatorTelemetry are unchanged since ABI 1. */
#ifndef SPRUNG_ENGINE_PLUGIN_V1_H
#define SPRUNG_ENGINE_PLUGIN_V1_H

#include "sprung/plugin.h"

typedef struct sprActuatorIOv1 {
  double t;
  int njoint;
  const sprJointInfo* joint;
  const double *q, *qd, *qdd; // qdd only in post()
  const double* p;
  const double* table;
  int ntable;
  sprReferenceFn ref;
  void* ref_user;
  const double *x, *xd, *s;
  double *x_init, *xd_init, *s_init; // init() only
  double *xdd, *sd;                  // compute() only
  sprActuatorTelemetry* out;
} sprActuatorIOv1;

typedef struct sprActuatorPluginV1 {
  int abi; // 1
  const char* name;
  const char* summary;
  int njoint, ncoord, nstate, nparam;
  const sprParam* params;
  int nextra;
  const char* const* extra_names;
  int (*validate)(const double* p, int njoint, const sprJointInfo* joints, char* err, size_t errsz);
  void (*armature)(const double* p, int njoint, const sprJointInfo* joints, double* out);
  void (*init)(const sprActuatorIOv1* io);
  void (*compute)(const sprActuatorIOv1* io);
  void (*post)(const sprActuatorIOv1* io);
} sprActuatorPluginV1;

#endif
