/* sprung example — swap_actuator.c: run a model with the built-in "bsea" actuator, then with a
 * user plugin loaded from a shared object, and compare the two trajectories.
 *
 *   usage: swap_actuator PLUGIN.so [MODEL.urdf]
 *
 * The model (default examples/urdf/bsea_pendulum.urdf) must have a "bsea" actuator; it is replaced by
 * the plugin's actuator with the same joint and the same parameter values (by name; a parameter
 * the plugin does not declare must be at the built-in's default). Exit code
 * 0 when the two runs agree to 1e-9 rad. */
#define _DEFAULT_SOURCE 1 /* M_PI from math.h under -std=c11 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sprung/sprung.h"

#ifndef SPRUNG_MODELS_DIR
#define SPRUNG_MODELS_DIR "examples/urdf"
#endif

enum { NSTEP_MAX = 400000 };

// simulate 2 s from 30 degrees, storing the joint angle after every step
static int run(const sprSpec* s, double* q, long* n, double* final) {
  char err[512];
  sprModel* m = spr_compile(s, err, sizeof err);
  if (!m) {
    fprintf(stderr, "compile: %s\n", err);
    return 1;
  }
  sprData* d = spr_data_new(m, err, sizeof err);
  if (!d) {
    fprintf(stderr, "data: %s\n", err);
    spr_model_free(m);
    return 1;
  }
  *n = (long)(2.0 / m->opt.timestep + 0.5);
  if (*n > NSTEP_MAX) *n = NSTEP_MAX;
  int rc = 0;
  for (long k = 0; k < *n && !rc; k++) {
    if (spr_step(m, d) != SPR_OK) {
      fprintf(stderr, "step: %s\n", d->error);
      rc = 1;
    }
    q[k] = d->q[0];
  }
  final[0] = d->time;
  final[1] = d->q[0];
  final[2] = d->qd[0];
  final[3] = d->x[0]; // the motor position, the actuator's internal coordinate
  final[4] = d->act[0].tau_gearbox;
  spr_data_free(d);
  spr_model_free(m);
  return rc;
}

int main(int argc, char** argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: swap_actuator PLUGIN.so [MODEL.urdf]\n");
    return 2;
  }
  const char* model = argc > 2 ? argv[2] : SPRUNG_MODELS_DIR "/bsea_pendulum.urdf";
  char err[512];
  sprSpec* s = spr_urdf_load(model, err, sizeof err);
  if (!s) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  // find the model's b-SEA: the one actuator with both a spring k and a rotor inertia J_rotor
  // (spr_spec_actuator_param gives NAN for a parameter the instance's plugin does not have)
  int act = SPR_NONE;
  for (int a = 0; a < spr_spec_actuator_count(s) && act == SPR_NONE; a++) {
    int j[2];
    if (spr_spec_actuator_joints(s, a, j) == 1 && !isnan(spr_spec_actuator_param(s, a, "k")) &&
        !isnan(spr_spec_actuator_param(s, a, "J_rotor")))
      act = a;
  }
  if (act == SPR_NONE) {
    fprintf(stderr, "%s has no bsea actuator\n", model);
    spr_spec_free(s);
    return 1;
  }
  int joint;
  spr_spec_actuator_joints(s, act, &joint);
  spr_spec_set_initial(s, spr_spec_joint(s, joint)->name, 0, 30.0 * M_PI / 180.0);

  double* qa = malloc(NSTEP_MAX * sizeof(double));
  double* qb = malloc(NSTEP_MAX * sizeof(double));
  double fa[5], fb[5];
  long na = 0, nb = 0;
  int rc = !qa || !qb || run(s, qa, &na, fa);

  // load the user plugin and put it where the built-in was, with the same parameters
  const sprActuatorPlugin* user = NULL;
  const sprActuatorPlugin* builtin = spr_plugin_find("bsea");
  if (!rc && spr_plugin_load(argv[1], &user, err, sizeof err) != SPR_OK) {
    fprintf(stderr, "%s\n", err);
    rc = 1;
  }
  if (!rc) {
    double values[32];
    for (int k = 0; k < builtin->nparam && k < 32; k++)
      values[k] = spr_spec_actuator_param(s, act, builtin->params[k].name);
    spr_spec_remove_actuator(s, act);
    int a = spr_spec_add_actuator(s, user->name, NULL, &joint, 1);
    // a parameter the user plugin does not declare (e.g. the gearbox losses) must be at the
    // built-in's default, so both run the same physics
    for (int k = 0; k < builtin->nparam && k < 32 && a != SPR_NONE; k++) {
      const sprParam* bp = &builtin->params[k];
      if (spr_plugin_param_index(user, bp->name) == SPR_NONE) {
        if (values[k] != bp->dflt) {
          fprintf(stderr, "plugin '%s' has no parameter '%s' (set to %g here; the built-in's default is %g)\n",
                  user->name, bp->name, values[k], bp->dflt);
          rc = 1;
          break;
        }
        continue;
      }
      if (spr_spec_set_actuator_param(s, a, bp->name, values[k]) != SPR_OK) a = SPR_NONE;
    }
    if (a == SPR_NONE && !rc) {
      fprintf(stderr, "%s\n", spr_spec_error(s));
      rc = 1;
    }
  }
  if (!rc) rc = run(s, qb, &nb, fb);
  if (!rc) {
    double maxdiff = 0;
    for (long k = 0; k < na && k < nb; k++) maxdiff = fmax(maxdiff, fabs(qa[k] - qb[k]));
    printf("%-10s t = %.4f s  q = %+.12f rad  qd = %+.12f rad/s  motor = %+.12f rad  tau_gearbox = %+.9f N m\n",
           builtin->name, fa[0], fa[1], fa[2], fa[3], fa[4]);
    printf("%-10s t = %.4f s  q = %+.12f rad  qd = %+.12f rad/s  motor = %+.12f rad  tau_gearbox = %+.9f N m\n",
           user->name, fb[0], fb[1], fb[2], fb[3], fb[4]);
    printf("max |q_%s - q_%s| over %ld steps: %.3g rad\n", builtin->name, user->name, na, maxdiff);
    rc = na == nb && maxdiff <= 1e-9 ? 0 : 1;
  }
  free(qa);
  free(qb);
  spr_spec_free(s);
  return rc;
}
