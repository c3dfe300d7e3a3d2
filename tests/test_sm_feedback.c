/* labels: slow;validation */
/* sprung — tests/test_sm_feedback.c: the standard man's torque input by feedback alone
 * (SPR_SM_TORQUE_FEEDBACK, the basis of study seed001's 4.2-4.4 verdicts). The mechanism, not a
 * published number: with the study's gains the walk and the run complete the full 10 s at every
 * stiffness case of the cross analysis (K1 = Kb..Ke at the hip, knee and ankle, and rigid), and
 * the distance stays within a stated band across the study's contact stiffnesses (k / 3, k, 3 k)
 * in every case the study sweeps, Model II included. The band is the independent check: without
 * the stance law (the joint PD and load term alone) the running Model II rigid case went 32.7 /
 * 24.2 / 21.0 m (45 %) and the walking one 9.63 / 9.34 / 7.54 m (24 %), so a band of 20 % of the
 * mean fails it; motion input, whose angles are prescribed, moves by up to 20 % there
 * (docs/guide/robots.md). The stance law's mechanism is asserted too: the running Model II
 * landing at 3 k peaks at 19.9 kN on the rigid leg, under 15 kN with the leg's own spring-damper. */
#include <math.h>
#include <stdio.h>

#include "fixtures.h"
#include "sprung/robots/standard_man.h"

static const double kKp[3] = {5000, 5000, 1500}, kKd[3] = {150, 100, 30}; // study seed001's gains

static sprWalkResult walk(sprGait g, sprSmModel model, sprSmJoint loc, double k1, double contact_k) {
  sprStandardManParams p = spr_standard_man_default();
  p.gait = g;
  p.model = model;
  p.compliance = loc;
  p.stiffness = k1;
  p.drive = SPR_SM_TORQUE;
  p.torque_mode = SPR_SM_TORQUE_FEEDBACK;
  for (int k = 0; k < 3; k++) p.pd_kp[k] = kKp[k], p.pd_kd[k] = kKd[k];
  if (contact_k > 0) p.contact.k = contact_k;
  sprWalkOptions o = spr_walk_options_default();
  sprWalkResult r;
  char err[SPR_ERROR_SIZE];
  assert_int_equal(spr_standard_man_walk(&p, &o, &r, err, sizeof err), SPR_OK);
  return r;
}

// every case of the cross analysis completes 10 s, tracking the profile within 15 deg rms: the stance
// law lets the knee yield from its profile by design (up to 12 deg rms measured, walking; 0.3-0.6 deg
// without it), so the bound says the gait stays the profile's, not how stiff the tracking is
static void test_every_case_completes(void** state) {
  (void)state;
  static const double kK[4] = {SPR_SM_KB, SPR_SM_KC, SPR_SM_KD, SPR_SM_KE};
  for (int g = 0; g < 2; g++)
    for (int loc = -1; loc < 3; loc++)
      for (int ik = 0; ik < (loc < 0 ? 1 : 4); ik++) {
        sprWalkResult r = walk((sprGait)g, SPR_SM_MODEL_I, (sprSmJoint)loc, loc < 0 ? SPR_SM_KA : kK[ik], 0);
        printf("  %s K1 %s %s: %s %.2f s, %.2f m, drift rms %.1f/%.1f/%.1f deg\n", spr_gait_name((sprGait)g),
               spr_sm_joint_name((sprSmJoint)loc), loc < 0 ? "Ka" : (const char*[]){"Kb", "Kc", "Kd", "Ke"}[ik],
               r.fell ? "FELL" : "up", r.t_end, r.distance, r.drift_rms[0] * 180 / M_PI, r.drift_rms[1] * 180 / M_PI,
               r.drift_rms[2] * 180 / M_PI);
        assert_false(r.fell);
        assert_near(r.t_end, 10.0, 1e-6);
        assert_true(r.distance > 5); // it walks (runs) forward, not in place
        for (int k = 0; k < 3; k++) assert_true(r.drift_rms[k] < 15 * M_PI / 180);
      }
}

// the distance across the contact stiffness, in the study's 12 swept cases: (largest - smallest)
// / mean within 20 % (measured worst 18.6 %, walking Model II rigid)
static void test_distance_band_across_contact(void** state) {
  (void)state;
  const double k0 = spr_standard_man_contact().k, ks[3] = {k0 / 3, k0, 3 * k0};
  static const struct {
    sprGait g;
    sprSmModel m;
    sprSmJoint loc;
    double k1;
  } kCase[] = {{SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_NONE, SPR_SM_KA},
               {SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_HIP, SPR_SM_KC},
               {SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_KNEE, SPR_SM_KC},
               {SPR_GAIT_WALK, SPR_SM_MODEL_I, SPR_SM_ANKLE, SPR_SM_KC},
               {SPR_GAIT_WALK, SPR_SM_MODEL_II, SPR_SM_NONE, SPR_SM_KA},
               {SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_NONE, SPR_SM_KA},
               {SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_HIP, SPR_SM_KC},
               {SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, SPR_SM_KC},
               {SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_ANKLE, SPR_SM_KC},
               {SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, SPR_SM_KD},
               {SPR_GAIT_RUN, SPR_SM_MODEL_I, SPR_SM_KNEE, SPR_SM_KE},
               {SPR_GAIT_RUN, SPR_SM_MODEL_II, SPR_SM_NONE, SPR_SM_KA}};
  for (size_t c = 0; c < sizeof kCase / sizeof kCase[0]; c++) {
    double d[3], lo = INFINITY, hi = -INFINITY, sum = 0, grf3k = 0;
    for (int i = 0; i < 3; i++) {
      sprWalkResult r = walk(kCase[c].g, kCase[c].m, kCase[c].loc, kCase[c].k1, ks[i]);
      assert_false(r.fell);
      assert_near(r.t_end, 10.0, 1e-6);
      d[i] = r.distance;
      lo = fmin(lo, d[i]), hi = fmax(hi, d[i]), sum += d[i];
      grf3k = r.impact_grf;
    }
    printf("  %s Model %s K1 %s: %.2f / %.2f / %.2f m at k/3, k, 3k (spread %.1f %%), impact GRF at 3k %.1f kN\n",
           spr_gait_name(kCase[c].g), kCase[c].m == SPR_SM_MODEL_I ? "I" : "II", spr_sm_joint_name(kCase[c].loc), d[0],
           d[1], d[2], 100 * (hi - lo) / (sum / 3), grf3k / 1e3);
    assert_true((hi - lo) / (sum / 3) < 0.20);
    if (kCase[c].g == SPR_GAIT_RUN && kCase[c].m == SPR_SM_MODEL_II) assert_true(grf3k < 15e3);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_every_case_completes),
      cmocka_unit_test(test_distance_band_across_contact),
  };
  return cmocka_run_group_tests_name("sm_feedback", tests, NULL, NULL);
}
