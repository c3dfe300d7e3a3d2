#!/bin/sh
# sprung tests — hostile/cli_hostile_terrain.sh: terrain files against the command line (issue 29):
# sizes beyond the limits, oversized lines and values, \r line ends, NUL bytes, and `none` alone
# (no ground at all, for sim and both drops). Each case asserts the exit code and the message's
# file, line and parameter; every input is checksummed before and after and must be unchanged.
# usage: cli_hostile_terrain.sh SPRUNG_BINARY SOURCE_DIR
set -u
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$src/tests/cli_lib.sh"

bad() { echo "FAIL: $1"; fails=$((fails+1)); }
sums() { md5sum "$tmp"/*.terrain "$tmp"/*.csv "$tmp"/*.urdf "$tmp"/urdf/* "$tmp"/terrain/* | sort; }

mkdir "$tmp/urdf" "$tmp/terrain"
cp "$src/examples/urdf/box_feet.urdf" "$tmp/urdf/" # its ramp: ../terrain/ramp5deg.csv
cp "$src/examples/terrain/ramp5deg.csv" "$tmp/terrain/"
cp "$src/examples/urdf/biped7.urdf" "$tmp/"
bf="$tmp/urdf/box_feet.urdf"
b7="$tmp/biped7.urdf"
t() { printf "$2" > "$tmp/$1"; }  # t NAME TEXT: a terrain or CSV file (printf escapes)

t grid.csv '0,0,0\n0,0.01,0\n0,0,0\n'
t high.csv '0,0,0\n0,1e300,0\n0,0,0\n'
t size.terrain '# a box far too big\nbox size=1e300,1,1\n'
t tiny.terrain 'box size=1e-300,1,1\n'
t dx.terrain 'heightfield file=grid.csv dx=1e-300 dy=0.1\n'
t high.terrain '\n\nheightfield file=high.csv dx=0.1 dy=0.1\n'
t xyz.terrain 'sphere radius=0.1 xyz=1e300,0,0\n'
t none.terrain '# nothing under the robot\nnone\n'
t cr.terrain 'none\rbox size=0.2,0.2,0.01 xyz=1,0,0\rsphere radius=0.05 xyz=2,0,0\r\n'
t nul.terrain 'none\nbox\000 size=1,1,1\n'
t nonekey.terrain 'none height=0\n'
# a comment longer than the old 4095-byte line buffer: its tail is no element
printf '# %05000d box size=0.1,0.1,0.1\nsphere radius=0.05 xyz=2,0,0\n' 0 > "$tmp/longcomment.terrain"
# a value of 4096 bytes
printf 'box size=%04096d\n' 1 > "$tmp/longvalue.terrain"
before=$(sums)

# ---- sizes beyond the limits: refused with the terrain file's line and the parameter
expect 2 "size.terrain:2: terrain 2 (box): parameter size: 1e+300 m is beyond the limit of 10000 m" -- sim "$bf" --terrain "$tmp/size.terrain" --duration 0.01
expect 2 "tiny.terrain:1: terrain 2 (box): parameter size: 1e-300 m is below the limit" -- sim "$bf" --terrain "$tmp/tiny.terrain" --duration 0.01
expect 2 "dx.terrain:1: terrain 2 (heightfield '$tmp/grid.csv'): parameter dx: 1e-300 m is below the limit of 0.0001 m" -- sim "$bf" --terrain "$tmp/dx.terrain" --duration 0.01
expect 2 "high.terrain:3: $tmp/high.csv:2: column 2: height 1e+300 m is beyond the limit" -- sim "$bf" --terrain "$tmp/high.terrain" --duration 0.01
expect 2 "xyz.terrain:1: terrain 2 (sphere): parameter xyz: 1e+300 m" -- sim "$bf" --terrain "$tmp/xyz.terrain" --duration 0.01
expect 1 "size.terrain:2: terrain 0 (box): parameter size" -- drop --terrain "$tmp/size.terrain" --height 5cm --t-max 0.1
expect 2 "size.terrain:2: terrain 0 (box): parameter size" -- drop "$b7" --terrain "$tmp/size.terrain" --height 5cm

# ---- lines: read whole, any line end; NUL bytes, long values and keys on `none` refused
expect 0 "0 contact geoms, 2 terrain elements" -- sim "$b7" --terrain "$tmp/longcomment.terrain" --duration 0.01 # the sphere, the floor
expect 0 "0 contact geoms, 2 terrain elements" -- sim "$b7" --terrain "$tmp/cr.terrain" --duration 0.01 # no floor
expect 2 "longvalue.terrain:1: parameter 'size': value of 4096 bytes, longer than the 4095 allowed" -- sim "$b7" --terrain "$tmp/longvalue.terrain" --duration 0.01
expect 2 "nul.terrain:2: contains a NUL byte" -- sim "$b7" --terrain "$tmp/nul.terrain" --duration 0.01
expect 2 "nonekey.terrain:1: 'none' (no ground plane) takes no keys" -- sim "$b7" --terrain "$tmp/nonekey.terrain" --duration 0.01

# ---- `none` alone: no ground at all. biped7 hangs on a vertical slider from root = 0.05 m: in
# 0.1 s it falls g t^2 / 2 = 0.04905 m to 0.00095 m (Euler at its 1e-4 s step: 0.00090095 m)
# touching nothing, where the floor would have stopped it
expect 0 "geometry    0 contact geoms, 0 terrain elements (ODE collision); 0 contacts at the end" -- sim "$b7" --terrain "$tmp/none.terrain" --duration 0.1
expect 0 "final       root=0.00090095 " -- sim "$b7" --terrain "$tmp/none.terrain" --duration 0.1
# both drops: nothing touched the ground (a run that measured nothing is an error)
expect 1 "nothing touched the ground in 2 s (no ground force)" -- drop "$b7" --terrain "$tmp/none.terrain" --height 5cm
expect 1 "nothing touched the ground in --t-max 0.3 s" -- drop --terrain "$tmp/none.terrain" --height 5cm --t-max 0.3

# ---- no input changed
[ "$(sums)" = "$before" ] && echo "ok: inputs unchanged" || bad "an input file changed"
finish cli_hostile_terrain
