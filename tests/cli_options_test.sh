#!/bin/sh
# sprung tests — cli_options_test.sh: the option tables behind every command (cli/options.c):
# --name=value and --name value alike, "did you mean" for a misspelt option, unknown names answered
# with the known ones, all of a plugin's missing parameters at once, and help = parser.
# usage: cli_options_test.sh SPRUNG_BINARY SOURCE_DIR
set -u
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/cli_lib.sh"
pend=$src/examples/urdf/double_pendulum.urdf

# same_output NAME ARGS_A -- ARGS_B: both runs exit 0 and print the same bytes (but the wall time)
same_output() {
  name=$1; shift
  a=""; while [ "$1" != "--" ]; do a="$a $1"; shift; done; shift
  # shellcheck disable=SC2086
  "$bin" $a > "$tmp/a.raw" 2>&1; ra=$?
  "$bin" "$@" > "$tmp/b.raw" 2>&1; rb=$?
  sed 's/"wall_s":[^,}]*//' "$tmp/a.raw" > "$tmp/a.out"
  sed 's/"wall_s":[^,}]*//' "$tmp/b.raw" > "$tmp/b.out"
  if [ "$ra" = 0 ] && [ "$rb" = 0 ] && cmp -s "$tmp/a.out" "$tmp/b.out"; then echo "ok: $name"
  else echo "FAIL: $name (exit $ra / $rb)"; diff "$tmp/a.out" "$tmp/b.out" | head -5; fails=$((fails+1)); fi
}

# --name=value is --name value
same_output "drop --height=0.1 is --height 0.1" drop --height=0.1 --t-max=0.3 --variant=stiff --json -- \
  drop --height 0.1 --t-max 0.3 --variant stiff --json
same_output "sim --dt=1e-3 is --dt 1e-3" sim "$pend" --duration=0.05 --dt=1e-3 --integrator=rk4 --set=shoulder.q=10deg --json -- \
  sim "$pend" --duration 0.05 --dt 1e-3 --integrator rk4 --set shoulder.q=10deg --json
expect 2 "option --json takes no value" -- drop --height 0.1 --json=yes
expect 2 "between 0 and 5 m" -- drop --height=9

# a misspelt option: the nearest known one, usage error
expect 2 "did you mean --height?" -- drop --heigth 0.1
expect 2 "did you mean --height?" -- drop --heigth=0.1
expect 2 "did you mean --stiffness-scale?" -- drop --height 0.1 --stifness-scale 2
expect 2 "did you mean --integrator?" -- sim "$pend" --integrater rk4
expect 2 "did you mean --duration?" -- walk --duraton 1
expect 2 "did you mean --sensitivity?" -- study seed003 --sensitivty
expect 2 "unknown option '--bogus' for drop (see" -- drop --bogus

# unknown names are answered with the known ones
expect 2 "no coordinate named 'nosuch' (the coordinates: shoulder, elbow)" -- sim "$pend" --set nosuch.q=1
expect 2 "no velocity named 'nosuch' (the velocities: .*root" -- sim "$src/examples/urdf/biped7.urdf" --set nosuch.qd=1
expect 2 "--variant 'rigid' is unknown (stiff, bsea, biobiped1)" -- drop --height 0.1 --variant rigid
expect 2 "--posture 'sideways' is unknown (pitch, flat)" -- drop --height 0.1 --posture sideways
expect 2 "unknown plugin 'nosuch' (the plugins: spring, stiff, bsea, impedance" -- sim "$pend" --actuator shoulder:nosuch
expect 2 "joint 'knee' does not exist (the joints: shoulder, elbow)" -- sim "$pend" --actuator knee:bsea
expect 1 "no plugin named 'nosuch' (the plugins: spring" -- plugins nosuch
expect 2 "unknown study 'seed9' (the studies: seed000" -- study seed9
expect 2 "not an unpublished choice of seed 001 (foot, " -- study seed001 --sensitivity --vary shoe --out "$tmp/s1"

# every missing required parameter of a plugin in one message
motor_less=$("$bin" sim "$pend" --actuator shoulder:stiff 2>&1); rc=$?
n=$(printf '%s\n' "$motor_less" | grep -c "error")
if [ "$rc" = 1 ] && [ "$n" = 1 ] && printf '%s' "$motor_less" | grep -q "required parameters are not set: .*'N' .*'J_rotor'"; then
  echo "ok: stiff's missing parameters in one message"
else echo "FAIL: stiff's missing parameters: $motor_less"; fails=$((fails+1)); fi

# help = parser: every option the help lists is one the parser knows, for every command. Each is
# asked one by one, followed by an unknown option given twice (a valued option takes the first as
# its value, the second stops the parser): nothing runs, and the error is never about the option.
for cmd in sim drop walk view sweep plugins "study seed000" "study seed001" "study seed002" "study seed003"; do
  # shellcheck disable=SC2086
  opts=$("$bin" $cmd --help | sed -n 's/^  \(--[a-z0-9-]*\).*/\1/p' | sort -u)
  if [ -z "$opts" ]; then echo "FAIL: $cmd --help lists no options"; fails=$((fails+1)); continue; fi
  bad=""
  for o in $opts; do
    # shellcheck disable=SC2086
    (cd "$tmp" && "$bin" $cmd "$o" --zz-stop --zz-stop > /dev/null 2> "$tmp/err")
    if grep -q "unknown option '$o'" "$tmp/err"; then bad="$bad $o"; fi
  done
  if [ -z "$bad" ]; then echo "ok: $cmd --help: $(printf "%s\n" "$opts" | wc -l) options, each known to the parser"
  else echo "FAIL: $cmd --help lists options the parser refuses:$bad"; fails=$((fails+1)); fi
done
# and the other way: drop's parser knows exactly the options its help lists (a name it refuses is
# never in the help; a name in the help is accepted, as above)
drop_help=$("$bin" drop --help | sed -n 's/^  \(--[a-z0-9-]*\).*/\1/p' | sort -u | tr '\n' ' ')
for o in --height --variant --robot --stiffness-scale --tendon-set --posture --stiction --sole-points --segments \
         --losses --bsea-ratio --bounce-clearance --bounce-min-flight --critical --t-max --terrain --dt \
         --integrator --rtol --atol --trace --every --poses --animate --plot --figure-width --json --strict; do
  case " $drop_help " in *" $o "*) ;; *) echo "FAIL: drop --help lacks $o"; fails=$((fails+1));; esac
done
echo "ok: drop --help lists every option drop had"

finish "option table"
