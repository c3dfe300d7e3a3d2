#!/bin/sh
# sprung tests — cli_own_robot_test.sh: a researcher's own robot, end to end, from the files as
# published (tests/data/robots/example-robot-data: the Go2 quadruped with DAE and STL meshes, the
# Bolt biped with STL meshes; no edit). Each is dropped from 0.3 m with its pose held: exit 0, it
# settles, and at rest the ground carries its weight (static equilibrium: grf_rest = m g within
# 1 %), with an automatic step of at least 1e-5 s. Also: a welded arm stays welded unless --root
# floating, a robot that never touches anything is an error, a tiny sensor link does not set the
# step, and bad --root/--contact/--height/--hold values are errors naming the option.
# usage: cli_own_robot_test.sh SPRUNG_BINARY SOURCE_DIR PYTHON
set -u
bin=$1
src=$2
py=${3:-python3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/cli_lib.sh"
robots=$src/tests/data/robots/example-robot-data/robots

# the JSON's checks: settled, grf_rest / (m g) within 1 %, dt >= 1e-5 s
check_drop() {
  name=$1
  shift
  if ! "$bin" drop "$@" --json >"$tmp/$name.json" 2>"$tmp/$name.err"; then
    echo "FAIL: sprung drop $* exited non-zero"; tail -3 "$tmp/$name.err"; fails=$((fails+1)); return
  fi
  if "$py" - "$tmp/$name.json" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))
ok = r["settled"] and abs(r["grf_rest"] / r["weight"] - 1) < 0.01 and r["dt"] >= 1e-5 and r["touched"]
print("  %s: %.3f kg, dt %g s, settled %s, grf_rest/mg %.5f, %d bounces, feet %s" % (
    r["model"].rsplit("/", 1)[-1], r["mass"], r["dt"], r["settled"], r["grf_rest"] / r["weight"],
    len(r["bounces"]), ", ".join(sorted(r["feet"]))))
sys.exit(0 if ok else 1)
EOF
  then echo "ok: sprung drop $*"; else echo "FAIL: sprung drop $*: not settled, or grf_rest not m g, or dt < 1e-5"; fails=$((fails+1)); fi
}

check_drop go2 "$robots/go2_description/urdf/go2.urdf" --height 0.3 --hold auto --duration 3 --backend native
check_drop bolt "$robots/bolt_description/robots/bolt.urdf" --height 0.3 --hold auto --duration 3 --backend native

# a welded arm: sim keeps it welded (6 coordinates), --root floating frees it (13), and dropping it
# welded never touches the ground: an error, not NaN metrics with exit 0
arm=$src/tests/data/urdf-public/ur__ur5_robot.urdf
expect 0 "6 coordinates" -- sim "$arm" --duration 0.001
expect 0 "13 coordinates" -- sim "$arm" --duration 0.001 --root floating
printf '%s\n' '<robot name="arm"><link name="base"><inertial><mass value="2"/><inertia ixx="0.01" iyy="0.01" izz="0.01"/>' \
  '</inertial><collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>' \
  '<link name="a"><inertial><origin xyz="0.2 0 0"/><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01"/></inertial>' \
  '<collision><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.05 0.05"/></geometry></collision></link>' \
  '<joint name="shoulder" type="revolute"><parent link="base"/><child link="a"/><origin xyz="0 0 0.1"/>' \
  '<axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>' >"$tmp/arm.urdf"
expect 1 "never touched anything" -- drop "$tmp/arm.urdf" --height 0.3 --root fixed --duration 0.3 --hold 100,1
expect 0 "settled" -- drop "$tmp/arm.urdf" --height 0.05 --duration 1.5 --hold auto

# a tiny sensor: a 1 g, 1 mm collision box on a moving joint of a 4 kg body on four feet; the
# automatic step follows the feet, not the sensor, and the energy ledger stays under its warning
cat >"$tmp/sensor.urdf" <<'EOF'
<robot name="sensorbot">
  <link name="base"><inertial><mass value="4"/><inertia ixx="0.02" iyy="0.02" izz="0.03"/></inertial>
    <collision><geometry><box size="0.3 0.2 0.05"/></geometry></collision></link>
  <link name="imu"><inertial><mass value="0.001"/><inertia ixx="1e-9" iyy="1e-9" izz="1e-9"/></inertial>
    <collision><geometry><box size="0.001 0.001 0.001"/></geometry></collision></link>
  <joint name="imu_mount" type="revolute"><parent link="base"/><child link="imu"/><origin xyz="0 0 0.04"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
EOF
# (without the rule the sensor's contact, 6300 rad/s on 1 g, would set 3e-6 s)
expect 0 "dt = 5e-05 s (automatic" -- sim "$tmp/sensor.urdf" --root floating --height 0.02 --duration 0.5
out=$("$bin" sim "$tmp/sensor.urdf" --root floating --height 0.02 --duration 0.5 2>&1)
if printf '%s' "$out" | grep -q "imu:collision"; then
  echo "FAIL: the sensor's contact set the step"; fails=$((fails+1))
fi
if printf '%s' "$out" | grep -q "energy ledger: residual"; then
  echo "FAIL: the sensor robot's ledger warning"; printf '%s\n' "$out" | tail -3; fails=$((fails+1))
else
  echo "ok: the sensor robot's ledger stays under its warning threshold"
fi

# the sweep's recorded rows as CSV and as a plot, one line per value of --by
(cd "$src" && "$bin" sweep examples/sweep/drop_heights.json --db "$tmp/sw.db" --jobs 2 --csv "$tmp/sw.csv" \
  --plot "$tmp/sw.svg" --x height --y peak_grf --by dt >"$tmp/sweep.out" 2>&1)
if [ "$(head -1 "$tmp/sw.csv")" = "p_height,p_dt,m_peak_grf,m_grf_rest,m_weight,m_bounces_0_energy_restitution,m_settled" ] &&
   [ "$(wc -l <"$tmp/sw.csv")" -eq 9 ] && grep -q "dt = 0.0001" "$tmp/sw.svg" && grep -q "dt = 0.0002" "$tmp/sw.svg"; then
  echo "ok: sweep --csv and --plot --by from the recorded rows"
else
  echo "FAIL: sweep --csv/--plot"; cat "$tmp/sweep.out"; fails=$((fails+1))
fi
expect 2 "sweep --plot needs --x NAME and --y NAME" -- sweep "$src/examples/sweep/drop_heights.json" --plot "$tmp/p.svg"
cd "$src" # the spec's model path is relative to the folder the sweep runs in
expect 1 "no parameter or metric named 'mass' in the sweep (known: height dt peak_grf" -- sweep \
  examples/sweep/drop_heights.json --db "$tmp/sw.db" --plot "$tmp/p.svg" --x mass --y peak_grf
cd - >/dev/null

# bad input names the option
expect 2 "--root 'flying' is unknown" -- drop "$tmp/sensor.urdf" --height 0.1 --root flying
expect 2 "--contact 'mesh' is unknown" -- drop "$tmp/sensor.urdf" --height 0.1 --contact mesh
expect 2 "--height.*must be a height above the ground" -- drop "$tmp/sensor.urdf" --height -0.1
expect 2 "drop .* needs --height H" -- drop "$tmp/sensor.urdf"
printf '%s\n' '<robot name="brick"><link name="b"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01"/>' \
  '</inertial><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link></robot>' >"$tmp/brick.urdf"
expect 2 "hold: the model has no moving joint to hold" -- drop "$tmp/brick.urdf" --height 0.1 --hold auto
expect 2 "--hold 'stiff': expected KP,KD" -- drop "$tmp/brick.urdf" --height 0.1 --hold stiff
finish own_robot
