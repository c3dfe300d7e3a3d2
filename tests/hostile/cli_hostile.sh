#!/bin/sh
# sprung tests — hostile/cli_hostile.sh: the command line against careless and hostile input
# (issue 14). Each case asserts the exit code and a message substring; every input file is
# checksummed before and after and must be byte-for-byte unchanged, and an existing output file
# must survive a failed run untouched, with no partial or temporary file left.
# usage: cli_hostile.sh SPRUNG_BINARY SOURCE_DIR
set -u
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$src/tests/cli_lib.sh"

ok() { echo "ok: $1"; }
bad() { echo "FAIL: $1"; fails=$((fails+1)); }
sum() { md5sum "$1" | cut -d' ' -f1; }

cp "$src/examples/urdf/double_pendulum.urdf" "$tmp/model.urdf"
cp "$src/examples/urdf/biped7.urdf" "$tmp/biped7.urdf"
m="$tmp/model.urdf"
b="$tmp/biped7.urdf"
m0=$(sum "$m")
b0=$(sum "$b")

# ---- an output never overwrites an input
expect 2 "is an input of this run" -- sim "$m" --out "$m"
ln -s "$m" "$tmp/alias.urdf"
expect 2 "is an input of this run" -- sim "$m" --out "$tmp/alias.urdf"
expect 2 "is a directory" -- sim "$m" --out "$tmp"
expect 2 "named as two outputs" -- drop --height 0.1 --trace "$tmp/x.svg" --plot "$tmp/x.svg"

# ---- a run that simulates nothing is never a success
expect 2 "nothing would be simulated" -- sim "$m" --dt 1e9
expect 2 "would take 1e+304 steps" -- sim "$m" --duration 1e300
expect 2 "must be positive" -- sim "$m" --duration 0
sed -e 's|</robot>|<sprung:joint name="elbow" stiffness="1e300"/></robot>|' -e 's|<sprung:options dt="1e-4" integrator="rk4"/>||' "$m" > "$tmp/stiff.urdf"
grep -q 1e300 "$tmp/stiff.urdf" || bad "stiff.urdf fixture"
expect 2 "steps (at most" -- sim "$tmp/stiff.urdf"
expect 1 "would take 4e+151 steps" -- walk --compliance knee --stiffness 1e300 --dt auto --duration 1
expect 1 "diverged at t = " -- walk --compliance knee --stiffness 1e300 --duration 1

# ---- counts are bounded whole numbers; numbers are strict with units
expect 2 "whole number from 1 to 2147483647 (got '4294967296')" -- sim "$m" --every 4294967296
expect 2 "(got '4294967297')" -- sim "$m" --every 4294967297
expect 2 "(got '10abc')" -- drop --height 0.1 --every 10abc
expect 2 "(got '-1')" -- sim "$m" --every -1
expect 2 "plain number" -- drop --height 0.1 --stiffness-scale 5deg
expect 2 "unknown unit 'abc'" -- sim "$m" --dt 1e-3abc
expect 0 "4 contacts" -- sim "$b" --duration 0.05 --contact-param k=7.9N/mm
expect 2 "does not fit a quantity in N/m" -- sim "$b" --contact-param k=7.9deg
long=$(printf '1%.0s' $(seq 1 512))
expect 2 "characters long" -- sim "$m" --dt "$long"
expect 2 "characters long" -- sim "$m" --set "shoulder.q=$long"
expect 2 "characters long" -- sim "$b" --contact-param "k=$long"

# ---- messages name the problem
expect 1 "is a directory" -- sim "$tmp"
expect 2 "unknown option '--bogus'" -- walk --bogus
expect 2 "unknown option '--bogus'" -- walk --bogus 1
expect 1 "cannot write '$tmp/no/such/dir/p.svg': No such file or directory" -- drop --height 0.05 --t-max 0.3 --plot "$tmp/no/such/dir/p.svg"

truncate -s 2200M "$tmp/huge.urdf" 2>/dev/null && {
  expect 1 "more than a URDF may hold" -- sim "$tmp/huge.urdf"
  rm -f "$tmp/huge.urdf"
}

# ---- the energy ledger: a warning, an error with --strict
expect 0 "warning: energy ledger" -- sim "$b" --dt 1.5e-3 --duration 1 --quiet
expect 1 "energy ledger: residual" -- sim "$b" --dt 1.5e-3 --duration 1 --quiet --strict
expect 1 "energy ledger: residual" -- walk --duration 1 --dt 1e-2 --strict
expect 0 "bounces" -- drop --height 0.1 --strict
out=$("$bin" sim "$m" --duration 0.2 --strict 2>&1) && ! printf '%s' "$out" | grep -q warning && ok "accurate run: no ledger warning" || bad "accurate run warned: $out"

# ---- model files: typos, units and plugins
head='<robot name="r" xmlns:sprung="https://sprung.dev/urdf"><link name="a"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01"/></inertial></link><link name="b"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01"/></inertial></link><joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 1 0"/></joint>'
urdf() { printf '%s\n%s\n</robot>\n' "$head" "$2" > "$tmp/$1.urdf"; }
urdf root_typo '<sprung:root type_="slider"/>'
expect 1 "root_typo.urdf:2: <sprung:root>: unknown attribute 'type_'" -- sim "$tmp/root_typo.urdf"
urdf opt_typo '<sprung:options dtt="1e-3"/>'
expect 1 "unknown attribute 'dtt'" -- sim "$tmp/opt_typo.urdf"
urdf ground_typo '<sprung:ground heigth="0"/>'
expect 1 "unknown attribute 'heigth'" -- sim "$tmp/ground_typo.urdf"
urdf neg_damping '<sprung:joint name="j" damping="-2"/>'
expect 1 "neg_damping.urdf:2: <sprung:joint name=\"j\">: joint 'j': damping must be >= 0" -- sim "$tmp/neg_damping.urdf"
urdf cm_damping '<sprung:joint name="j" damping="5cm"/>'
expect 1 "attribute damping: '5cm': a plain number" -- sim "$tmp/cm_damping.urdf"
urdf deg_armature '<sprung:joint name="j" armature="90deg"/>'
expect 1 "attribute armature: '90deg': unit 'deg' does not fit" -- sim "$tmp/deg_armature.urdf"
urdf table '<sprung:actuator plugin="impedance" joint="j" kp="1" table="1 2 x 3"/>'
expect 1 "entry 3 'x 3' is not a finite number" -- sim "$tmp/table.urdf"
cp "$src/tests/hostile/corpus/entity_bomb.urdf" "$tmp/bomb.urdf"
expect 1 "entity declarations are not supported" -- sim "$tmp/bomb.urdf"
urdf plugin '<sprung:plugin path="evil.so"/>'
expect 1 "--allow-plugins" -- sim "$tmp/plugin.urdf"
expect 1 "$tmp/evil.so" -- sim "$tmp/plugin.urdf" --allow-plugins
for f in root_typo opt_typo neg_damping cm_damping table plugin bomb; do s0=$(sum "$tmp/$f.urdf"); "$bin" sim "$tmp/$f.urdf" >/dev/null 2>&1; [ "$(sum "$tmp/$f.urdf")" = "$s0" ] || bad "$f.urdf changed"; done

# ---- joint names that would break a CSV header are quoted
sed 's/name="elbow"/name="el,b\&quot;ow"/' "$m" > "$tmp/comma.urdf"
expect 0 "residual" -- sim "$tmp/comma.urdf" --duration 0.01 --out "$tmp/comma.csv"
head -1 "$tmp/comma.csv" | grep -q '^t,q:shoulder,"q:el,b""ow",qd:shoulder,"qd:el,b""ow",com_x' && ok "CSV header quoted" || bad "CSV header: $(head -1 "$tmp/comma.csv" | cut -c1-80)"

# ---- a failed run leaves an existing file untouched and no partial or temporary file
printf 'precious\n' > "$tmp/keep.csv"
k0=$(sum "$tmp/keep.csv")
expect 1 "energy ledger" -- sim "$b" --dt 1.5e-3 --duration 1 --strict --out "$tmp/keep.csv"
[ "$(sum "$tmp/keep.csv")" = "$k0" ] && ok "existing trace untouched by a failed run" || bad "existing trace changed"
sed 's|</robot>|<sprung:joint name="elbow" stiffness="1e6"/></robot>|' "$m" > "$tmp/blow.urdf"
expect 1 "diverged" -- sim "$tmp/blow.urdf" --dt 1e-2 --integrator euler --out "$tmp/keep.csv"
[ "$(sum "$tmp/keep.csv")" = "$k0" ] && ok "existing trace untouched by a diverged run" || bad "existing trace changed"
expect 1 "diverged" -- sim "$tmp/blow.urdf" --dt 1e-2 --integrator euler --out "$tmp/new.csv"
[ ! -e "$tmp/new.csv" ] && ok "no partial trace" || bad "partial trace left"
ls "$tmp" | grep -q 'tmp-' && bad "temporary file left: $(ls "$tmp" | grep tmp-)" || ok "no temporary file left"
# a successful run replaces it, with the usual permissions
expect 0 "trace" -- sim "$m" --duration 0.01 --out "$tmp/keep.csv"
head -1 "$tmp/keep.csv" | grep -q '^t,' && ok "trace replaced on success" || bad "trace not replaced"
[ "$(stat -c %a "$tmp/keep.csv")" != 600 ] && ok "trace permissions" || bad "trace is 0600"

# ---- a PLY face whose index is out of range: a warning naming the mesh and the index, no crash
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 99999\n' >"$tmp/bad.ply"
printf '%s\n' '<robot name="p"><link name="a"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/></inertial>' \
  '<collision><geometry><mesh filename="bad.ply"/></geometry></collision></link></robot>' >"$tmp/ply.urdf"
out=$("$bin" sim "$tmp/ply.urdf" --duration 0.001 2>&1); rc=$?
if [ "$rc" = 0 ] && printf '%s' "$out" | grep -q "bad.ply' cannot be read: Validation failed: .*mIndices.* is out of range"; then
  ok "PLY face index out of range"; else bad "PLY face index out of range (rc $rc): $out"; fi

# ---- the inputs are byte-for-byte unchanged
[ "$(sum "$m")" = "$m0" ] && ok "model.urdf unchanged" || bad "model.urdf changed"
[ "$(sum "$b")" = "$b0" ] && ok "biped7.urdf unchanged" || bad "biped7.urdf changed"

finish "hostile cli"
