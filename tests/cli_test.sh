#!/bin/sh
# sprung tests — cli_test.sh: the command-line tool's exit codes and messages.
# usage: cli_test.sh SPRUNG_BINARY SOURCE_DIR
set -u
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

. "$(dirname "$0")/cli_lib.sh"

expect 0 "usage: sprung COMMAND" -- --help
expect 0 "--duration" -- sim --help
expect 2 "unknown command 'fly'" -- fly
expect 2 "unknown option '--bogus'" -- sim "$src/examples/urdf/double_pendulum.urdf" --bogus
expect 2 "needs a model file" -- sim
expect 2 "positive, finite time step" -- sim "$src/examples/urdf/double_pendulum.urdf" --dt 0
expect 2 "positive, finite time step" -- sim "$src/examples/urdf/double_pendulum.urdf" --dt -1e-3
expect 2 "not a number" -- sim "$src/examples/urdf/double_pendulum.urdf" --dt abc
expect 2 "unknown (euler, rk4, dopri5, bdf)" -- sim "$src/examples/urdf/double_pendulum.urdf" --integrator leapfrog
expect 1 "cannot open" -- sim "$tmp/none.urdf"
# sim --json names every integrator by the engine's name table (dopri5 and bdf were "other")
for integ in euler rk4 dopri5 bdf; do
  expect 0 "\"integrator\":\"$integ\"" -- sim "$src/examples/urdf/double_pendulum.urdf" --duration 0.05 --json --integrator $integ
done
expect 2 "no coordinate named 'knee'" -- sim "$src/examples/urdf/double_pendulum.urdf" --set knee.q=1
expect 0 "residual" -- sim "$src/examples/urdf/double_pendulum.urdf" --duration 0.1 --set shoulder.q=-10deg --out "$tmp/t.csv"
head -1 "$tmp/t.csv" | grep -q '^t,q:shoulder,q:elbow,qd:shoulder,qd:elbow,com_x' && echo "ok: trace header" || { echo "FAIL: trace header"; fails=$((fails+1)); }
# --set took effect: the first row starts at -10 degrees
awk -F, 'NR==2 { if ($2 > -0.17454 && $2 < -0.17452) exit 0; else exit 1 }' "$tmp/t.csv" && echo "ok: --set" || { echo "FAIL: --set"; fails=$((fails+1)); }
expect 0 "4 contacts" -- sim "$src/examples/urdf/biped7.urdf" --duration 0.05 --contact-param mu_k=0.5 --contact-param friction=coulomb
expect 2 "unknown contact parameter 'muk'" -- sim "$src/examples/urdf/biped7.urdf" --contact-param muk=0.5
expect 2 "mu_s (0.8) must be >= mu_k (0.9)" -- sim "$src/examples/urdf/biped7.urdf" --contact-param mu_k=0.9
expect 2 "the model has no contacts" -- sim "$src/examples/urdf/double_pendulum.urdf" --contact-param k=1e4
printf '<robot name="x"><link name="a">' > "$tmp/bad.urdf"
expect 1 "bad.urdf:1: malformed XML" -- sim "$tmp/bad.urdf"
# published files: an invalid inertia is repaired by default with a warning naming the link, the
# rule and the change, refused under --strict (naming the repair), repaired there on request;
# a missing mesh is a warning naming the paths searched
pub="$src/tests/data/urdf-public/romeo__romeo_small.urdf"
expect 0 "link 'RShoulderYawLink': inertia repaired (rule: balance the principal moments to their mean)" -- sim "$pub" --duration 0.001
expect 1 "RShoulderYawLink.*triangle inequality.*refused under strict.*--fix-inertia" -- sim "$pub" --duration 0.001 --strict
expect 0 "link 'RShoulderYawLink': inertia repaired" -- sim "$pub" --duration 0.001 --strict --fix-inertia
# --root and --contact: a welded arm floats on request and then touches the ground with its
# <collision> shapes (a note says so); bad values name the option and the choices
printf '%s\n' '<robot name="arm"><link name="base"><inertial><mass value="2"/><inertia ixx="0.01" iyy="0.01" izz="0.01"/>' \
  '</inertial><collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>' \
  '<link name="a"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01"/></inertial></link>' \
  '<joint name="j" type="continuous"><parent link="base"/><child link="a"/></joint></robot>' > "$tmp/arm.urdf"
expect 0 "arm: 2 bodies, 1 coordinates" -- sim "$tmp/arm.urdf" --duration 0.001
expect 0 "declares no contact: its links' 1 <collision> shapes touch the ground" -- sim "$tmp/arm.urdf" --duration 0.001 --root floating
expect 0 "arm: 2 bodies, 8 coordinates" -- sim "$tmp/arm.urdf" --duration 0.001 --root floating
expect 0 "contact=none: the model touches nothing" -- sim "$tmp/arm.urdf" --duration 0.001 --root floating --contact none
expect 0 "falls through the ground" -- sim "$src/tests/data/urdf-public/ur__ur5_robot.urdf" --duration 0.001 --root floating
expect 2 "--root 'flying' is unknown (file, auto, fixed, floating" -- sim "$tmp/arm.urdf" --root flying
expect 2 "--contact 'mesh' is unknown (auto, collision, points, none)" -- sim "$tmp/arm.urdf" --contact=mesh
expect 1 "contact=collision: the model has no <collision> shapes" -- sim "$src/examples/urdf/double_pendulum.urdf" --contact collision
printf '%s\n' '<robot name="m"><link name="a"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/></inertial>' \
  '<visual><geometry><mesh filename="package://nopkg/m.stl"/></geometry></visual></link></robot>' > "$tmp/mesh.urdf"
expect 0 "mesh 'package://nopkg/m.stl' not found (searched $tmp/nopkg/m.stl" -- sim "$tmp/mesh.urdf" --duration 0.001 --package-path "$tmp"

finish "cli"
