/* The C side of the Python package's bit-for-bit test: load a URDF, take N steps with the
 * given integrator (euler|rk4, "-" for the model's own), print time, q and qd with every bit.
 *   usage: py_ref_run MODEL.urdf N INTEGRATOR */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sprung/robots/register.h"
#include "sprung/sprung.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: py_ref_run MODEL.urdf N euler|rk4|-\n");
    return 2;
  }
  char err[SPR_ERROR_SIZE];
  if (spr_models_register(err, sizeof err) != SPR_OK) { // biped7.urdf names preset="biobiped"
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  sprSpec* s = spr_urdf_load(argv[1], err, sizeof err);
  if (!s) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  if (strcmp(argv[3], "-")) {
    sprOptions o = spr_spec_options(s);
    o.integrator = strcmp(argv[3], "rk4") ? SPR_INTEGRATOR_EULER : SPR_INTEGRATOR_RK4;
    spr_spec_set_options(s, &o);
  }
  sprModel* m = spr_compile(s, err, sizeof err);
  sprData* d = m ? spr_data_new(m, err, sizeof err) : NULL;
  if (!d) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  long n = atol(argv[2]);
  for (long k = 0; k < n; k++)
    if (spr_step(m, d) != SPR_OK) {
      fprintf(stderr, "%s\n", d->error);
      return 1;
    }
  printf("%.17g\n", d->time);
  for (int i = 0; i < m->nq; i++) printf("%.17g%c", d->q[i], i + 1 < m->nq ? ' ' : '\n');
  for (int i = 0; i < m->nv; i++) printf("%.17g%c", d->qd[i], i + 1 < m->nv ? ' ' : '\n');
  spr_data_free(d);
  spr_model_free(m);
  spr_spec_free(s);
  return 0;
}
