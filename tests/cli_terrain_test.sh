#!/bin/sh
# sprung tests — cli_terrain_test.sh: --terrain for `sprung sim`, `drop` and `walk`, the
# <collision>-shape switch, and bad terrain input (exit codes and messages naming the file/line).
# usage: cli_terrain_test.sh SPRUNG_BINARY SOURCE_DIR
set -u
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/cli_lib.sh"
ex=$src/examples
expect 0 "geometry    0 contact geoms, 2 terrain elements" -- sim "$ex/urdf/biped7.urdf" --duration 0.2 --terrain "$ex/terrain/step3cm.terrain"
expect 0 "3 contact geoms, 3 terrain elements" -- sim "$ex/urdf/box_feet.urdf" --duration 0.3 --out "$tmp/box.csv"
expect 0 "onto .*step3cm.terrain" -- drop --height 5cm --t-max 0.5 --terrain "$ex/terrain/step3cm.terrain" --plot "$tmp/drop_step.svg"
grep -q '<svg' "$tmp/drop_step.svg" && echo "ok: drop on the step plot" || { echo "FAIL: drop on the step plot"; fails=$((fails+1)); }
expect 0 "distance travelled" -- walk --duration 2.5 --terrain "$ex/terrain/bump.terrain" --plot "$tmp/walk_bump.svg"
grep -q '<svg' "$tmp/walk_bump.svg" && echo "ok: walk over the bump plot" || { echo "FAIL: walk over the bump plot"; fails=$((fails+1)); }
# bad input: the file and line, a non-zero exit
printf 'box size=1,1,0.1\nbox size=0.1,0.1,-1\n' > "$tmp/bad.terrain"
expect 2 "bad.terrain:2: terrain 1 (box): box sizes must be positive" -- sim "$ex/urdf/biped7.urdf" --terrain "$tmp/bad.terrain"
printf '0,0\n0,nan\n' > "$tmp/hole.csv"
printf 'heightfield file=hole.csv dx=0.1 dy=0.1\n' > "$tmp/hole.terrain"
expect 1 "hole.csv:2: column 2: height is nan" -- drop --height 5cm --terrain "$tmp/hole.terrain"
expect 1 "cannot open terrain file" -- walk --duration 1 --terrain "$tmp/none.terrain"
expect 1 "has no <collision> shapes" -- sim "$ex/urdf/double_pendulum.urdf" --collision-geoms
expect 2 "contact-capacity needs a positive" -- sim "$ex/urdf/box_feet.urdf" --contact-capacity 0
expect 1 "contact buffer overflow" -- sim "$ex/urdf/box_feet.urdf" --contact-capacity 3 --duration 0.3
finish terrain
