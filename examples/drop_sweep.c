/* sprung example — drop_sweep.c: sweep drop heights for the stiff and b-SEA BioBiped robots
 * and find from which height their gearboxes pass the 12 N m limit (seed 003's question).
 * Run: drop_sweep */
#include <stdio.h>

#include <sprung/robots/robots.h>

int main(void) {
  const double heights[] = {0.05, 0.10, 0.20, 0.40};
  char err[512];
  for (int v = SPR_BIOBIPED_STIFF; v <= SPR_BIOBIPED_BSEA; v++) {
    sprBioBipedParams p = spr_biobiped_default((sprBioBipedVariant)v);
    printf("%s robot\n  height  bounces  E-restitution  peak gearbox torque ankle/knee/hip\n",
           spr_biobiped_variant_name(p.variant));
    for (int i = 0; i < 4; i++) {
      p.height = heights[i];
      sprDropResult r;
      if (spr_biobiped_drop(&p, NULL, &r, err, sizeof err) != SPR_OK) {
        fprintf(stderr, "%s\n", err);
        return 1;
      }
      printf("  %.2f m  %d        %5.1f %%        %.2f / %.2f / %.2f N m%s\n", p.height, r.nbounce,
             r.nbounce ? 100 * r.bounce[0].energy_restitution : 0.0, r.peak_gearbox[2], r.peak_gearbox[1],
             r.peak_gearbox[0], r.max_gearbox > p.limit ? "  (over 12 N m)" : "");
    }
    double hc;
    if (spr_biobiped_critical_height(&p, p.limit, 0.01, 2.0, 0.005, &hc, err, sizeof err) != SPR_OK) {
      fprintf(stderr, "%s\n", err);
      return 1;
    }
    printf("  critical height %.3f m\n\n", hc);
  }
  return 0;
}
