#!/bin/sh
# sprung tests — hostile/cli_hostile_py.sh: issue 29's command-line cases: the integrator
# tolerances are plain numbers (a unit is refused, naming the option) and an rtol below the floor
# is raised with a warning giving the value used; a drop that measured nothing (no touchdown in
# the time given) exits non-zero with a message saying so, and writes no JSON. Each case asserts
# the exit code and a message substring.
# usage: cli_hostile_py.sh SPRUNG_BINARY SOURCE_DIR
set -u
bin=$1
src=$2
. "$src/tests/cli_lib.sh"

m="$src/examples/urdf/double_pendulum.urdf"
b="$src/examples/urdf/biped7.urdf"

# ---- --rtol and --atol: plain numbers (atol applies to every state component in its own SI unit)
expect 2 "--rtol: '1e-6deg': a plain number is expected, without a unit" -- sim "$m" --integrator dopri5 --rtol 1e-6deg
expect 2 "--atol: '1e-8m': a plain number is expected, without a unit" -- sim "$m" --integrator bdf --atol 1e-8m
expect 2 "--rtol: '1e-6N': a plain number" -- drop --height 0.1 --rtol 1e-6N
expect 2 "--atol: '1e-8rad': a plain number" -- drop "$b" --height 0.1 --integrator dopri5 --atol 1e-8rad
expect 2 "--rtol must be a positive, finite tolerance" -- sim "$m" --integrator dopri5 --rtol 0
# below the floor: raised to 100 x DBL_EPSILON, said, and the run succeeds (before: SUNDIALS'
# "too much accuracy requested" at t = 5e-16 s with atol as small)
expect 0 "warning: dopri5: rtol 1e-30 is below 2.2e-14 (100 x the double's unit roundoff, where the relative error is rounding noise): using rtol = 2.2e-14" \
  -- sim "$m" --integrator dopri5 --rtol 1e-30 --atol 1e-30 --duration 0.01
expect 0 "warning: bdf: rtol 1e-20 is below 2.2e-14" -- sim "$m" --integrator bdf --rtol 1e-20 --duration 0.01
out=$("$bin" sim "$m" --integrator dopri5 --rtol 1e-6 --duration 0.01 2>&1) && ! printf '%s' "$out" | grep -q "warning" \
  && echo "ok: rtol 1e-6: no warning" || { echo "FAIL: rtol 1e-6 warned or failed: $out"; fails=$((fails+1)); }

# ---- a drop that measured nothing is never a success
# BioBiped from 5 m for 0.3 s: a free fall of 5 m takes sqrt(2 * 5 / 9.81) = 1.01 s (closed form)
expect 1 "nothing touched the ground in --t-max 0.3 s: the lowest foot point started 5 m above it, and a free fall from there takes 1.01 s" \
  -- drop --height 5 --t-max 0.3
out=$("$bin" drop --height 5 --t-max 0.3 --json 2>/dev/null); rc=$?
[ "$rc" = 1 ] && [ -z "$out" ] && echo "ok: drop --json without touchdown: exit 1, no JSON" \
  || { echo "FAIL: drop --json without touchdown: exit $rc, stdout '$out'"; fails=$((fails+1)); }
expect 1 "biped7.urdf: nothing touched the ground in 0.3 s (no ground force): the lowest contact point started 5 m above it, and a free fall from there takes 1.01 s" \
  -- drop "$b" --height 5 --duration 0.3
# touched 2 ms before the end on a soft spring: the force stays under 5 % of the weight
expect 1 "no touchdown in 0.145 s: the ground force never exceeded 5 % of the weight (peak 1.28 N, weight 74.6 N" \
  -- drop "$b" --height 0.1 --duration 0.145 --contact-param k=100 --contact-param c=0
out=$("$bin" drop "$b" --height 0.1 --duration 0.145 --contact-param k=100 --contact-param c=0 --json 2>/dev/null); rc=$?
[ "$rc" = 1 ] && [ -z "$out" ] && echo "ok: drop MODEL --json without touchdown: exit 1, no JSON" \
  || { echo "FAIL: drop MODEL --json without touchdown: exit $rc, stdout '$out'"; fails=$((fails+1)); }
# and one that touches is still a success
expect 0 "first touchdown at 0.1428 s" -- drop "$b" --height 0.1 --duration 0.3

finish cli_hostile_py
