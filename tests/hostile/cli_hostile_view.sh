#!/bin/sh
# sprung tests — hostile/cli_hostile_view.sh: the view and the outputs against hostile input
# (issue 29): a trace spanning 10^6 s in two rows gives a bounded page and a note; times that
# are not finite or go backwards and values that are NaN or infinite are errors naming the file,
# line and column, with a non-zero exit and no page; an output is never the view's trace nor any
# file the model reads (a mesh, a terrain file, its height-field CSV), every input byte-for-byte
# unchanged; SIGINT, SIGTERM and SIGHUP during a long run leave no temporary file and the old
# output as it was.
# usage: cli_hostile_view.sh SPRUNG_BINARY SOURCE_DIR
set -u
bin=$(cd "$(dirname "$1")" && pwd)/$(basename "$1") # absolute: the script changes folder
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$src/tests/cli_lib.sh"

ok() { echo "ok: $1"; }
bad() { echo "FAIL: $1"; fails=$((fails+1)); }
sum() { md5sum "$1" | cut -d' ' -f1; }
# absent FILE WHAT: neither FILE nor a temporary beside it (FILE.tmp-*) exists
absent() { if ls "$1"* >/dev/null 2>&1; then bad "$2 left $(ls "$1"*)"; else ok "$2 left no file"; fi; }

cp "$src/examples/urdf/double_pendulum.urdf" "$tmp/m.urdf"
cp "$src/examples/terrain/bump.terrain" "$src/examples/terrain/bump.csv" "$src/examples/terrain/ridge.terrain" \
  "$src/examples/terrain/ridge.obj" "$src/tests/data/meshes/icosphere.obj" "$tmp/"
m="$tmp/m.urdf"

# ---- the view of a hand-edited trace
expect 0 "trace" -- sim "$m" --duration 0.01 --poses --out "$tmp/p.csv"
# data row LINE of p.csv (1-based among the data rows) -> its line number in the file
header=$(grep -n '^t,' "$tmp/p.csv" | cut -d: -f1)
# two rows, the second at t = 10^6 s: 6e7 frames at 60 frames/s would be gigabytes (771 MB and
# counting before this limit); 100 frames per row give 200
awk -v h="$header" 'NR <= h + 1 { print; next } NR == h + 2 { sub(/^[^,]*/, "1e6"); print }' "$tmp/p.csv" > "$tmp/span.csv"
expect 0 "note: .*span.csv spans 1e+06 s in 2 rows.*writing 200 frames at 0.000199 frames/s" -- view "$tmp/span.csv" --out "$tmp/span.html"
size=$(wc -c < "$tmp/span.html")
[ "$size" -lt 200000 ] && ok "the view of a 10^6 s two-row trace is $size bytes (< 200 kB)" || bad "span view is $size bytes"
grep -q '"nframe":200,' "$tmp/span.html" && ok "the page holds 200 frames" || bad "span page's frame count"
grep -q '"fps":0.000199,' "$tmp/span.html" && ok "the page's rate is the lowered one" || bad "span page's rate"
# the same with 10^300 s, and a span that overflows
awk -v h="$header" 'NR <= h + 1 { print; next } NR == h + 2 { sub(/^[^,]*/, "1e300"); print }' "$tmp/p.csv" > "$tmp/span300.csv"
expect 0 "writing 200 frames" -- view "$tmp/span300.csv" --out "$tmp/span300.html"
size=$(wc -c < "$tmp/span300.html")
[ "$size" -lt 200000 ] && ok "the view of a 10^300 s trace is $size bytes" || bad "span300 view is $size bytes"
# from -8e307 s to 8e307 s: the span is finite, span x rate is not (the plot's times must not overflow)
awk -v h="$header" 'NR <= h { print; next } NR == h + 1 { sub(/^[^,]*/, "-8e307"); print }
                    NR == h + 2 { sub(/^[^,]*/, "8e307"); print }' "$tmp/p.csv" > "$tmp/max_span.csv"
expect 0 "writing 199 frames at 1.24e-306 frames/s" -- view "$tmp/max_span.csv" --out "$tmp/max_span.html"
grep -q '"fps":1.24e-306,' "$tmp/max_span.html" && ok "a rate below 1e-300 frames/s is written as it is" || bad "max_span page's rate"
awk -v h="$header" 'NR <= h { print; next } NR == h + 1 { sub(/^[^,]*/, "-1e308"); print }
                    NR == h + 2 { sub(/^[^,]*/, "1e308"); print }' "$tmp/p.csv" > "$tmp/inf_span.csv"
expect 1 "inf_span.csv: its time runs from -1e+308 s to 1e+308 s: the span is not finite" -- view "$tmp/inf_span.csv" --out "$tmp/inf_span.html"
absent "$tmp/inf_span.html" "a view of an infinite span"
# times that go backwards or are not numbers: file:line
awk -v h="$header" 'NR == h + 5 { sub(/^[^,]*/, "0.00005") } 1' "$tmp/p.csv" > "$tmp/back.csv"
expect 1 "back.csv:$((header + 5)): time goes backwards" -- view "$tmp/back.csv" --out "$tmp/back.html"
awk -v h="$header" 'NR == h + 3 { sub(/^[^,]*/, "nan") } 1' "$tmp/p.csv" > "$tmp/tnan.csv"
expect 1 "tnan.csv:$((header + 3)): time is not finite" -- view "$tmp/tnan.csv" --out "$tmp/tnan.html"
absent "$tmp/tnan.html" "a view of a NaN time"

# ---- NaN and infinity never go into the page: an error naming line and column, no page
col=$(head -n "$header" "$tmp/p.csv" | tail -n 1 | tr ',' '\n' | grep -n '^px:arm1$' | cut -d: -f1)
awk -F, -v OFS=, -v h="$header" -v c="$col" 'NR == h + 4 { $c = "nan" } 1' "$tmp/p.csv" > "$tmp/nan.csv"
echo "an old page" > "$tmp/nan.html"
expect 1 "nan.csv:$((header + 4)): column 'px:arm1' is nan: a view needs finite values" -- view "$tmp/nan.csv" --out "$tmp/nan.html"
[ "$(cat "$tmp/nan.html")" = "an old page" ] && ok "a refused view leaves the old page" || bad "nan view replaced the old page"
ls "$tmp"/nan.html.tmp-* >/dev/null 2>&1 && bad "nan view left a temporary" || ok "nan view left no temporary"
col=$(head -n "$header" "$tmp/p.csv" | tail -n 1 | tr ',' '\n' | grep -n '^q:elbow$' | cut -d: -f1)
awk -F, -v OFS=, -v h="$header" -v c="$col" 'NR == h + 2 { $c = "-inf" } 1' "$tmp/p.csv" > "$tmp/inf.csv"
expect 1 "inf.csv:$((header + 2)): column 'q:elbow' is -inf" -- view "$tmp/inf.csv" --out "$tmp/inf.html"
absent "$tmp/inf.html" "a view of an infinite joint angle"
sed 's/^\(# body 1 0\) 1 /\1 nan /' "$tmp/p.csv" > "$tmp/nanbody.csv"
line=$(grep -n '^# body 1 0 nan' "$tmp/nanbody.csv" | cut -d: -f1)
expect 1 "nanbody.csv:$line: '# body' line has a value that is not finite" -- view "$tmp/nanbody.csv" --out "$tmp/nanbody.html"
sed 's/^# ground 0 0 1 0$/# ground 0 0 inf 0/' "$tmp/p.csv" > "$tmp/infground.csv"
expect 1 "infground.csv:3: '# ground' line has a value that is not finite" -- view "$tmp/infground.csv" --out "$tmp/infground.html"
absent "$tmp/infground.html" "a view with an infinite ground"

# ---- the view's output is never its input
p0=$(sum "$tmp/p.csv")
expect 2 "'$tmp/p.csv' is an input of this run" -- view "$tmp/p.csv" --out "$tmp/p.csv"
ln -s "$tmp/p.csv" "$tmp/alias.csv"
expect 2 "is an input of this run" -- view "$tmp/p.csv" --out "$tmp/alias.csv"
expect 2 "is an input of this run" -- view "$tmp/alias.csv" --out "$tmp/p.csv"
[ "$(sum "$tmp/p.csv")" = "$p0" ] && ok "the trace is byte-for-byte unchanged" || bad "view --out onto its trace changed it"

# ---- outputs of sim, drop and walk against every file the model reads
sed 's|</robot>|<link name="ball"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial><visual><geometry><mesh filename="icosphere.obj"/></geometry></visual></link><joint name="fix" type="fixed"><parent link="arm2"/><child link="ball"/></joint></robot>|' \
  "$m" > "$tmp/meshbot.urdf"
grep -q icosphere "$tmp/meshbot.urdf" || bad "meshbot.urdf fixture"
cd "$tmp" || exit 1
sums() { for f in m.urdf meshbot.urdf icosphere.obj bump.terrain bump.csv ridge.terrain ridge.obj; do printf '%s %s\n' "$f" "$(sum "$f")"; done; }
before=$(sums)
expect 0 "simulated" -- sim meshbot.urdf --duration 0.001
expect 2 "'icosphere.obj' is an input of this run" -- sim meshbot.urdf --duration 0.01 --out icosphere.obj
expect 2 "'./icosphere.obj' is an input of this run" -- sim meshbot.urdf --duration 0.01 --animate ./icosphere.obj
expect 2 "'bump.csv' is an input of this run" -- sim m.urdf --duration 0.01 --terrain bump.terrain --out bump.csv
expect 2 "'bump.terrain' is an input of this run" -- sim m.urdf --duration 0.01 --terrain bump.terrain --animate bump.terrain
expect 2 "'ridge.obj' is an input of this run" -- sim m.urdf --duration 0.01 --terrain ridge.terrain --out ridge.obj
expect 2 "'icosphere.obj' is an input of this run" -- drop meshbot.urdf --height 0.1 --trace icosphere.obj
expect 2 "'ridge.obj' is an input of this run" -- drop m.urdf --height 0.1 --terrain ridge.terrain --trace ridge.obj
expect 2 "'bump.csv' is an input of this run" -- drop --height 0.1 --terrain bump.terrain --trace bump.csv
expect 2 "'bump.terrain' is an input of this run" -- drop --height 0.1 --terrain bump.terrain --animate bump.terrain
expect 2 "'$tmp/bump.csv' is an input of this run" -- walk --duration 0.1 --terrain bump.terrain --trace "$tmp/bump.csv"
expect 2 "'ridge.obj' is an input of this run" -- walk --duration 0.1 --terrain ridge.terrain --animate ridge.obj
[ "$(sums)" = "$before" ] && ok "the model, its mesh, the terrain files and their CSV and mesh are unchanged" \
  || bad "an input changed: $(sums)"
ls ./*.tmp-* >/dev/null 2>&1 && bad "refused runs left temporaries: $(ls ./*.tmp-*)" || ok "refused runs left no temporary"
cd - >/dev/null || exit 1

# ---- signals during a long run: no temporary left, the old output as it was
# A background job of a non-interactive shell ignores SIGINT, and an ignored signal stays
# ignored (nohup's contract): start it with the default action.
if env --default-signal=INT true 2>/dev/null; then dflt="env --default-signal=INT,TERM,HUP"; else dflt=""; set -m; fi
# wait_tmp PATTERN: until a file matching it holds 100 kB (at most 10 s)
wait_tmp() {
  i=0
  while [ $i -lt 100 ]; do
    for f in $1; do [ -f "$f" ] && [ "$(wc -c < "$f")" -gt 100000 ] && return 0; done
    sleep 0.1; i=$((i + 1))
  done
  return 1
}
for sig in INT TERM HUP; do
  printf 'the old trace\n' > "$tmp/big.csv"
  $dflt "$bin" sim "$m" --duration 1000 --out "$tmp/big.csv" --quiet &
  pid=$!
  wait_tmp "$tmp/big.csv.tmp-*" || bad "SIG$sig: the run never wrote its temporary"
  kill -s "$sig" "$pid"
  wait "$pid"; rc=$?
  case $sig in INT) want=130 ;; TERM) want=143 ;; HUP) want=129 ;; esac
  [ "$rc" = "$want" ] && ok "SIG$sig: the run died of the signal (status $rc)" || bad "SIG$sig: status $rc, expected $want"
  ls "$tmp"/big.csv.tmp-* >/dev/null 2>&1 && bad "SIG$sig left $(ls "$tmp"/big.csv.tmp-*)" || ok "SIG$sig left no temporary"
  [ "$(cat "$tmp/big.csv")" = "the old trace" ] && ok "SIG$sig: the old output is intact" || bad "SIG$sig changed the old output"
done
# --animate's scratch trace (in TMPDIR) and its temporary go too; the page is never written
mkdir "$tmp/t"
TMPDIR="$tmp/t" $dflt "$bin" sim "$m" --duration 1000 --animate "$tmp/anim.html" --quiet &
pid=$!
wait_tmp "$tmp/t/sprung-animate-*.tmp-*" || bad "--animate: the run never wrote its scratch trace"
kill -s TERM "$pid"
wait "$pid"; rc=$?
[ "$rc" = 143 ] && ok "--animate: SIGTERM ends the run (status $rc)" || bad "--animate: status $rc after SIGTERM"
[ -z "$(ls "$tmp/t")" ] && ok "--animate: SIGTERM left no scratch file" || bad "--animate: SIGTERM left $(ls "$tmp/t")"
absent "$tmp/anim.html" "--animate under SIGTERM"
# a signal the caller ignores stays ignored (nohup): the run goes on to its end
env --ignore-signal=HUP true 2>/dev/null && {
  env --ignore-signal=HUP "$bin" sim "$m" --duration 0.5 --out "$tmp/nohup.csv" --quiet &
  pid=$!
  sleep 0.2; kill -s HUP "$pid" 2>/dev/null
  wait "$pid"; rc=$?
  [ "$rc" = 0 ] && [ -s "$tmp/nohup.csv" ] && ok "an ignored SIGHUP stays ignored (status 0, trace written)" \
    || bad "an ignored SIGHUP: status $rc"
}

finish cli_hostile_view
