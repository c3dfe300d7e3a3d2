#!/bin/sh
# sprung tests — cli_plugins_test.sh: `sprung plugins` and actuators given on the command line.
# usage: cli_plugins_test.sh SPRUNG_BINARY SOURCE_DIR
set -u
bin=$1
src=$2
model="$src/examples/urdf/bsea_pendulum.urdf"

. "$(dirname "$0")/cli_lib.sh"

# json ARGS...: stdout of sprung ARGS must be valid JSON; prints it for further checks
json_ok() {
  if "$bin" "$@" | python3 -c 'import json,sys; json.load(sys.stdin)'; then
    echo "ok: sprung $* is valid JSON"
  else
    echo "FAIL: sprung $* is not valid JSON"; fails=$((fails+1))
  fi
}

for p in spring stiff bsea impedance; do
  expect 0 "^$p " -- plugins
done
expect 0 "k  *N\*m/rad  *(required)" -- plugins bsea
expect 0 "J_rotor" -- plugins bsea
expect 0 "(required)" -- plugins impedance
expect 1 "no plugin named 'nosuch'" -- plugins nosuch
json_ok plugins --json
json_ok plugins bsea --json
# the JSON carries the parameter table: names, defaults, units
"$bin" plugins bsea --json | python3 -c '
import json, sys
p = json.load(sys.stdin)
names = [q["name"] for q in p["parameters"]]
assert p["name"] == "bsea" and p["internal_coordinates"] == 1, p
for n in ("N", "J_rotor", "J_gear", "ratio", "kp", "kd", "b", "target", "hold", "tau_max", "tau_limit", "k", "c"):
    assert n in names, n
k = p["parameters"][names.index("k")]
assert k["required"] and k["unit"] == "N*m/rad", k
' && echo "ok: bsea JSON parameter table" || { echo "FAIL: bsea JSON parameter table"; fails=$((fails+1)); }
"$bin" plugins --json | python3 -c '
import json, sys
names = [p["name"] for p in json.load(sys.stdin)]
assert {"spring", "stiff", "bsea", "impedance"} <= set(names), names
' && echo "ok: plugin list JSON" || { echo "FAIL: plugin list JSON"; fails=$((fails+1)); }

# actuators on the command line
expect 0 "1 actuators" -- sim "$model" --duration 0.05
# the motorised plugins name no motor: gearbox, rotor and gains are required
motor="N=66,J_rotor=3.35e-6,kd=2e-3"
expect 0 "residual" -- sim "$model" --duration 0.05 --actuator hip:bsea:k=87,kp=0.5,$motor
expect 0 "residual" -- sim "$model" --duration 0.05 --actuator hip:stiff:kp=0.3,target=10deg,$motor
# every missing required parameter in one message
expect 1 "required parameters are not set: 'N' .*'J_rotor' .*'kp' .*'kd' " -- sim "$model" --actuator hip:bsea:k=87
expect 0 "residual" -- sim "$model" --duration 0.05 --actuator hip:impedance:kp=20,theta_d=5deg
expect 2 "'kk'" -- sim "$model" --actuator hip:bsea:kk=1
expect 2 "outside" -- sim "$model" --actuator hip:bsea:k=-5
expect 2 "unknown plugin 'nosuch'" -- sim "$model" --actuator hip:nosuch
expect 1 "N must be > 0" -- sim "$model" --actuator hip:stiff:kp=0.3,$motor,N=0
expect 1 "required parameter 'kp'" -- sim "$model" --actuator hip:impedance

finish "plugin cli"
