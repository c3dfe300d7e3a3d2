#!/bin/sh
# sprung tests — cli_study_walkers_test.sh: `sprung study seed000` and `seed002`: the readings and
# the three-status findings in their output and JSON, and --transition-loss's bad input. The
# arithmetic on seed 000's own numbers is recomputed here from the document's values (1.125 J,
# m2 g l2 = 9.81 J, dkappa5 0.0892 / 0.0527, 8 % / 0.5 % per step): an independent check.
# usage: cli_study_walkers_test.sh SPRUNG_BINARY
set -u
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/cli_lib.sh"

expect 2 "--transition-loss must be a fraction in \[0, 1)" -- study seed000 --transition-loss 1.5
expect 2 "--transition-loss must be a fraction in \[0, 1)" -- study seed000 --transition-loss 100%
expect 2 "--transition-loss: " -- study seed000 --transition-loss much

check() { # check NAME PATTERN FILE
  grep -q -- "$2" "$3" && echo "ok: $1" || { echo "FAIL: $1: '$2' missing"; fails=$((fails+1)); }
}
"$bin" study seed000 --out "$tmp/s0" >"$tmp/s0.log" 2>&1 || { echo "FAIL: study seed000"; fails=$((fails+1)); }
check "seed000 per-step loss both ways" "sprung: kinetic energy lost.*sprung: body COM speed lost" "$tmp/s0.log"
check "seed000 names the matching reading" "so they are read as losses of" "$tmp/s0.log"
check "seed000 dkappa5 arithmetic" "what seed 000's dkappa5 values imply" "$tmp/s0.log"
check "seed000 sensitivity table" "sensitivity to the step-transition loss f" "$tmp/s0.log"
check "seed000 findings" "seed 000's findings in sprung's model" "$tmp/s0.log"
check "seed000 status with basis" "  \[[A-Za-z ]* | predicted\] " "$tmp/s0.log"
check "seed000 verdict counts" "findings: [0-9]* hold, [0-9]* DO NOT HOLD, [0-9]* CANNOT DETERMINE" "$tmp/s0.log"
check "seed000 transition loss as sensitivity" "sensitivity to the unpublished transition loss f" "$tmp/s0.log"
check "seed000 error distribution" "seed 000: |sprung - seed| / seed" "$tmp/s0.log"
"$bin" study seed002 --out "$tmp/s2" >"$tmp/s2.log" 2>&1 || { echo "FAIL: study seed002"; fails=$((fails+1)); }
check "seed002 says which eq. 1 reading" "The study uses that reading" "$tmp/s2.log"
check "seed002 both readings beside the seed" "restoring (used).*as printed" "$tmp/s2.log"
check "seed002 findings" "seed 002's findings in sprung's model" "$tmp/s2.log"
check "seed002 case 3 judged on the seed's numbers" "\] II case 3 (0.35 rad, 0.5 Hz sine): .* -8580 to -140" "$tmp/s2.log"
check "seed002 basis beside the status" "  \[[A-Za-z ]* | fitted\] II: one mechanical stiffness" "$tmp/s2.log"

python3 - "$tmp/s0/seed000.json" "$tmp/s2/seed002.json" <<'P' && echo "ok: study JSON: readings, sensitivity, three statuses" || { echo "FAIL: study JSON"; fails=$((fails+1)); }
import json, sys
s0, s2 = (json.load(open(p)) for p in sys.argv[1:3])
pair = {"holds": True, "does_not_hold": False, "cannot_determine": None}
for d in (s0, s2):
    F = d["findings"]
    assert F and all(f["status"] in pair and f["holds"] is pair[f["status"]] for f in F)
    assert all(f.get("why") for f in F if f["status"] == "cannot_determine")
    assert all(f["quote"] and f["basis"] in ("fitted", "predicted") for f in F)
# seed 000: both readings of the per-step loss, and the one the seed's numbers match
L = s0["per_step_loss"]
assert L["seed_matches"] in ("speed", "energy")
for k in ("energy_pct", "speed_pct"):
    assert set(L[k]) == {"single spring", "fixed OLASAT", "controller"}
assert abs(L["seed_as_speed_is_energy_pct"]["single spring"] - 15.36) < 1e-9  # 1 - 0.92^2
# the document's own arithmetic (kappa0 = 1.125 / 9.81; k = (1 - dk5/kappa0)^(1/5))
I = s0["dkappa5_implied"]
kappa0 = 1.125 / 9.81
k = [(1 - dk / kappa0) ** 0.2 for dk in (0.0892, 0.0527)]
x_speed = [100 * (1 - k[0] / 0.92 ** 2), 100 * (1 - k[1] / 0.995 ** 2)]
x_energy = [100 * (1 - k[0] / 0.92), 100 * (1 - k[1] / 0.995)]
assert all(abs(a - b) < 1e-4 for a, b in zip(I["transition_loss_pct_speed_reading"], x_speed)), I
assert all(abs(a - b) < 1e-4 for a, b in zip(I["transition_loss_pct_energy_reading"], x_energy)), I
assert abs(x_speed[1] - 10.69) < 0.01  # the "about 10.7 %" of the OLASAT case
# the sensitivity over the transition loss, starting from today's lossless model
S = s0["transition_loss_sensitivity"]
assert [r["f"] for r in S][0] == 0 and len(S) >= 4 and all(len(r["dkappa5"]) == 3 for r in S)
assert s0["transition_loss"] == 0
assert abs(S[0]["dkappa5"][0] - s0["five_steps"]["single spring"]["dkappa5"]["sprung"]) < 1e-6
# seed 002: the reading used, and both readings' case 3 beside the published values
E = s2["eq1"]
assert E["used"] == "restoring" and E["why"]
assert set(E["readings"]) == {"restoring", "as_printed"}
assert E["published"]["case3_kq"] == [-8580, -140]
for r in E["readings"].values():
    assert len(r["case3_theta"]) == 2 and abs(r["case1_kq"][0] - 10) < 1e-6
P
finish "study walkers cli"
