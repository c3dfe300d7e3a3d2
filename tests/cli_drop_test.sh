#!/bin/sh
# sprung tests — cli_drop_test.sh: `sprung drop` and `sprung study` exit codes, messages and files.
# usage: cli_drop_test.sh SPRUNG_BINARY
set -u
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/cli_lib.sh"
expect 0 "critical height" -- drop --help
expect 2 "needs --height" -- drop --variant stiff
expect 2 "between 0 and 5 m" -- drop --variant stiff --height -0.1
expect 2 "between 0 and 5 m" -- drop --variant stiff --height 12
expect 2 "not a number" -- drop --variant stiff --height tall
expect 2 "unknown (stiff, bsea, biobiped1)" -- drop --variant rigid --height 0.1
expect 2 "must be 1 or 2" -- drop --variant biobiped1 --tendon-set 3 --height 0.1
expect 2 "must be positive" -- drop --variant bsea --stiffness-scale 0 --height 0.1
expect 2 "--robot 'atlas' is unknown" -- drop --robot atlas --height 0.1
expect 2 "unknown option '--fast'" -- drop --height 0.1 --fast
expect 2 "--losses must be on or off" -- drop --height 0.1 --losses maybe
expect 2 "--bsea-ratio must be a positive number" -- drop --height 0.1 --bsea-ratio 0
expect 2 "must be >= 0" -- drop --height 0.1 --bounce-clearance -1mm
expect 2 "must be >= 0" -- drop --height 0.1 --bounce-min-flight -0.01
# with the actuation losses on the energy ledger still closes (--strict: residual <= 5 % of the peak)
expect 0 "E-restit" -- drop --variant biobiped1 --height 0.15 --losses on --strict
# a bounce criterion above the first flight's clearance leaves no bounce
expect 0 "no bounce" -- drop --variant bsea --height 0.15 --bounce-clearance 0.5
expect 0 "E-restit" -- drop --variant bsea --height 5cm --trace "$tmp/d.csv" --plot "$tmp/d.svg"
head -1 "$tmp/d.csv" | grep -q 'tau_gearbox:bsea:ankle_l' && echo "ok: drop trace" || { echo "FAIL: drop trace header"; fails=$((fails+1)); }
grep -q '<svg' "$tmp/d.svg" && echo "ok: drop plot" || { echo "FAIL: drop plot"; fails=$((fails+1)); }
out=$("$bin" drop --variant stiff --height 0.1 --json) && printf '%s' "$out" | python3 -c 'import json,sys; d=json.load(sys.stdin); assert d["variant"]=="stiff" and len(d["bounces"])>=1' \
  && echo "ok: drop --json" || { echo "FAIL: drop --json"; fails=$((fails+1)); }
# drop --help states the sole-points default the robot uses (issue 28: it said 1 after the default became 2)
n=$("$bin" drop --variant stiff --height 0.05 --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["sole_points"])')
"$bin" drop --help | grep -q -- "--sole-points N .*(default $n)" && echo "ok: drop --help sole-points default" \
  || { echo "FAIL: drop --help's sole-points default is not $n"; fails=$((fails+1)); }
expect 0 "seed 003's findings" -- study seed003 --no-critical --out "$tmp/s3"
for f in seed003_tables.csv seed003.json fig5_stiff_heights.svg fig6_bsea_stiffness.svg fig7_biobiped1_heights.svg fig8_biobiped1_sets.svg; do
  [ -s "$tmp/s3/$f" ] && echo "ok: study wrote $f" || { echo "FAIL: study did not write $f"; fails=$((fails+1)); }
done
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert len(d["cases"])==9 and len(d["findings"])>=10' "$tmp/s3/seed003.json" \
  && echo "ok: study json" || { echo "FAIL: study json"; fails=$((fails+1)); }
# each finding has one of three answers (holds is null exactly when the document cannot decide,
# and then why names what it lacks), its sentence and its basis; the counts add up; the error
# distributions split fitted from predicted numbers
python3 -c '
import json,sys
d=json.load(open(sys.argv[1])); F=d["findings"]
pair={"holds":True,"does_not_hold":False,"cannot_determine":None}
assert all(f["status"] in pair and f["holds"] is pair[f["status"]] for f in F)
assert all(f.get("why") for f in F if f["status"]=="cannot_determine")
assert all(f["quote"] and f["section"] and f["basis"] in ("fitted","predicted") for f in F)
assert all(f.get("fitted") for f in F if f["basis"]=="fitted")
C=d["finding_counts"]; assert C["total"]==len(F)==C["holds"]+C["does_not_hold"]+C["cannot_determine"]
T=d["errors"]["tables"]; assert {t["table"] for t in T}=={"Table II","Table III","Table IV"}
assert sum(t["n"]+t["missing"] for t in T)==123 and sum(t["n"] for t in T if t["basis"]=="fitted")==15' "$tmp/s3/seed003.json" \
  && echo "ok: study findings: three statuses" || { echo "FAIL: study findings status"; fails=$((fails+1)); }
# the unpublished choices: one choice, no critical heights (a few seconds); the posture's flat
# reading must move the stiff ankle peak (the foot lands flat instead of toe-down)
expect 0 "posture: sign of the ankle angle" -- study seed003 --sensitivity --only posture --no-critical --jobs 2 --out "$tmp/s3s"
python3 -c '
import csv,sys
R=[r for r in csv.DictReader(open(sys.argv[1])) if r["metric"]=="tauM_ankle_Nm"]
assert len(R)==6 and all(r["choice"]=="posture" and r["value"]=="flat" for r in R)
assert all(abs(float(r["change"]))>5 for r in R if r["run"].startswith("stiff"))' "$tmp/s3s/seed003_sensitivity.csv" \
  && echo "ok: study seed003 --sensitivity csv" || { echo "FAIL: study seed003 --sensitivity csv"; fails=$((fails+1)); }
# --damping: each fit row comes with its lossless baseline; sprung's own fitted values pinned
# (regression, not a finding: margins far beyond the search's 2 % bracket and round-off)
expect 0 "fitted on Set 2: lambda = " -- study seed003 --damping --out "$tmp/s3d"
python3 -c '
import json,sys
D=json.load(open(sys.argv[1]))["damping"]
fit={(r["case"],r["param"]):r["value"] for r in D if r["role"]=="fit"}
assert abs(fit[("BioBiped1 Set 2","lambda")]/7030-1)<0.1 and abs(fit[("b-SEA 1 x 87","lambda")]/11.33-1)<0.1, fit
assert abs(fit[("BioBiped1 Set 1","c")]/82.5-1)<0.1 and abs(fit[("BioBiped1 Set 2","c")]/41.8-1)<0.1, fit
assert {r["role"] for r in D}=={"lossless","fit","held out"}' "$tmp/s3d/seed003_damping.json" \
  && echo "ok: study seed003 --damping" || { echo "FAIL: study seed003 --damping"; fails=$((fails+1)); }
expect 2 "not an unpublished choice of seed 003" -- study seed003 --sensitivity --only bogus --out "$tmp/s3s"
expect 2 "needs --sensitivity" -- study seed003 --only posture --out "$tmp/s3s"
expect 2 "--posture 'sideways' is unknown" -- drop --height 0.1 --posture sideways
expect 2 "--sole-points" -- drop --height 0.1 --sole-points 0
expect 2 "unknown study 'seed999'" -- study seed999
expect 2 "unknown option '--bogus'" -- study seed003 --bogus
# a file the study cannot write is named, and the status is 1
mkdir -p "$tmp/s0/seed000.json"
expect 1 "cannot write '.*/seed000.json'" -- study seed000 --out "$tmp/s0"
finish "drop/study cli"
