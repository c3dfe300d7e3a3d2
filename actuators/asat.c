/* sprung — actuators/asat.c: run-time adjustment of the rasat/lasat/olasat settings
 * (include/sprung/asat.h). Uses only public headers. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sprung/asat.h"
#include "sprung/sprung.h"

// a data call's message goes into d->error (base.h's rule)
static void msg(sprData* d, const char* text) {
  if (d) snprintf(d->error, sizeof d->error, "%s", text);
}

// which ASAT, and the names of its setting and travel limit
static int asat_kind(const sprActuatorPlugin* p, const char** set, const char** lim) {
  static const char* const names[3] = {"rasat", "lasat", "olasat"};
  static const char* const sets[3] = {"d", "lambda", "a"};
  static const char* const lims[3] = {"d_max", NULL, "a_max"};
  for (int i = 0; p && i < 3; i++)
    if (strcmp(p->name, names[i]) == 0) {
      if (set) *set = sets[i];
      if (lim) *lim = lims[i];
      return i + 1;
    }
  return 0;
}

static double param(const sprModel* m, int a, const char* name) {
  int k = spr_plugin_param_index(m->act_plugin[a], name);
  return k < 0 ? NAN : m->act_param[m->act_paramadr[a] + k];
}

double spr_asat_setting(const sprModel* m, const sprData* d, int a) {
  if (!m || !d || a < 0 || a >= m->nact || !asat_kind(m->act_plugin[a], NULL, NULL)) return NAN;
  return d->s[m->act_sadr[a]];
}

sprStatus spr_asat_adjust(const sprModel* m, sprData* d, int a, double value, double* work) {
  char buf[SPR_ERROR_SIZE];
  const char *set = NULL, *lim = NULL;
  if (!m || !d || a < 0 || a >= m->nact) {
    msg(d, "actuator does not exist");
    return SPR_ERR_INVALID;
  }
  int kind = asat_kind(m->act_plugin[a], &set, &lim);
  if (!kind) {
    snprintf(buf, sizeof buf, "actuator '%s' (%s) is not an adjustable-stiffness tendon (rasat, lasat, olasat)",
             m->act_name[a], m->act_plugin[a]->name);
    msg(d, buf);
    return SPR_ERR_INVALID;
  }
  double hi = lim ? param(m, a, lim) : 1.0;
  int ok = kind == 2 ? (value > 0 && value < 1) : (value >= 0 && value <= hi);
  if (!isfinite(value) || !ok) {
    snprintf(buf, sizeof buf, "actuator '%s': %s = %g is outside its travel %s0, %g%s", m->act_name[a], set, value,
             kind == 2 ? "(" : "[", hi, kind == 2 ? ")" : "]");
    msg(d, buf);
    return SPR_ERR_INVALID;
  }
  sprStatus st = spr_forward(m, d);
  if (st != SPR_OK) return st;
  double load = fabs(d->act[a].tau_elastic), tol = param(m, a, "adjust_tol");
  if (load > tol) {
    snprintf(buf, sizeof buf,
             "actuator '%s' is loaded (|%s| = %g %s > adjust_tol = %g): its %s changes only while unloaded; try "
             "again after a later step",
             m->act_name[a], kind == 1 ? "T" : "F", load, kind == 1 ? "N m" : "N", tol, set);
    msg(d, buf);
    return SPR_ERR_INVALID;
  }
  double E0 = d->act[a].E_elastic;
  d->s[m->act_sadr[a]] = value;
  st = spr_forward(m, d);
  if (work) *work = d->act[a].E_elastic - E0;
  return st;
}
