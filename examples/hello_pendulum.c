/* sprung example — hello_pendulum.c: build a model in C, step it, read the energy ledger.
 *
 * A 1 kg bob on a 1 m arm, released horizontal. Its period is 4 sqrt(L/g) K(1/sqrt 2) =
 * 2.36784 s; RK4 keeps the energy to round-off. Run: hello_pendulum */
#include <math.h>
#include <stdio.h>

#include <sprung/sprung.h>

int main(void) {
  char err[512];
  sprSpec* s = spr_spec_new();

  // a base welded to the world (the default root) and a bob on a revolute joint about +y
  sprBodyDef base = spr_body_def_default();
  base.name = "base";
  sprBodyDef bob = spr_body_def_default();
  bob.name = "bob";
  bob.mass = 1.0;
  bob.com[0] = 1.0;                                        // 1 m along the arm
  bob.inertia[0] = bob.inertia[1] = bob.inertia[2] = 1e-9; // a point mass needs a tiny inertia
  int b0 = spr_spec_add_body(s, &base), b1 = spr_spec_add_body(s, &bob);

  sprJointDef pivot = spr_joint_def_default();
  pivot.name = "pivot";
  pivot.parent = b0;
  pivot.child = b1;
  if (spr_spec_add_joint(s, &pivot) < 0) {
    fprintf(stderr, "%s\n", spr_spec_error(s));
    return 1;
  }
  sprOptions opt = spr_options_default();
  opt.timestep = 1e-3;
  opt.integrator = SPR_INTEGRATOR_RK4;
  spr_spec_set_options(s, &opt);

  sprModel* m = spr_compile(s, err, sizeof err);
  spr_spec_free(s);
  if (!m) {
    fprintf(stderr, "compile: %s\n", err);
    return 1;
  }
  sprData* d = spr_data_new(m, err, sizeof err);
  if (!d) {
    fprintf(stderr, "%s\n", err);
    spr_model_free(m);
    return 1;
  }

  // swing for one period: the velocity changes sign at each turning point
  double prev = 0, t_turn[2] = {0, 0};
  int turns = 0;
  while (turns < 2 && d->time < 10) {
    if (spr_step(m, d) != SPR_OK) {
      fprintf(stderr, "%s\n", d->error);
      break;
    }
    if (d->time > 0.1 && (prev < 0) != (d->qd[0] < 0)) t_turn[turns++] = d->time;
    prev = d->qd[0];
  }
  sprEnergy e;
  spr_energy(m, d, &e);
  double T = 2 * (t_turn[1] - t_turn[0]), exact = 4 * sqrt(1 / 9.81) * 1.854074677301372;
  printf("period %.5f s (exact %.5f s), energy residual %.2e J\n", T, exact, e.residual);
  int ok = fabs(T - exact) < 2e-3 && fabs(e.residual) < 1e-8;
  spr_data_free(d);
  spr_model_free(m);
  return ok ? 0 : 1;
}
