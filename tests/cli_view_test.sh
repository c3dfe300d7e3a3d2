#!/bin/sh
# sprung tests — cli_view_test.sh: `sprung view`, --poses and --animate (bad input: a clear error,
# a non-zero exit and no file left), the view's size for a long run, and PDF figures.
# usage: cli_view_test.sh SPRUNG_BINARY SOURCE_DIR
set -u
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/cli_lib.sh"
pend="$src/examples/urdf/double_pendulum.urdf"
ok() { echo "ok: $1"; }
bad() { echo "FAIL: $1"; fails=$((fails+1)); }
# absent FILE WHAT: FILE (or a temporary sibling FILE.tmp*) must not exist
absent() { if ls "$1"* >/dev/null 2>&1; then bad "$2 left $(ls "$1"*)"; else ok "$2 left no file"; fi; }

expect 0 "self-contained HTML" -- view --help
expect 2 "needs a trace and --out" -- view
expect 2 "needs a trace and --out" -- view "$tmp/x.csv"
expect 2 "within 1 to 1000" -- view "$tmp/x.csv" --out "$tmp/x.html" --fps 0
expect 1 "cannot read '$tmp/none.csv'" -- view "$tmp/none.csv" --out "$tmp/none.html"
absent "$tmp/none.html" "view of a missing trace"

# a trace without poses
expect 0 "trace" -- sim "$pend" --duration 0.2 --out "$tmp/plain.csv"
expect 1 "has no body poses.*--poses" -- view "$tmp/plain.csv" --out "$tmp/plain.html"
absent "$tmp/plain.html" "view of a trace without poses"
# a foreign CSV
printf 'a,b\n1,2\n' > "$tmp/foreign.csv"
expect 1 "not a sprung trace" -- view "$tmp/foreign.csv" --out "$tmp/foreign.html"
absent "$tmp/foreign.html" "view of a foreign CSV"
printf '\0\1\2binary' > "$tmp/binary.csv"
expect 1 "binary.csv" -- view "$tmp/binary.csv" --out "$tmp/binary.html"
absent "$tmp/binary.html" "view of a binary file"
: > "$tmp/empty.csv"
expect 1 "empty" -- view "$tmp/empty.csv" --out "$tmp/empty.html"

# a pose trace, good and damaged
expect 0 "trace" -- sim "$pend" --duration 0.5 --poses --out "$tmp/p.csv"
grep -q '^# body 1 0 ' "$tmp/p.csv" && grep -q '^t,.*,px:' "$tmp/p.csv" && ok "--poses writes '# body' lines and px: columns" || bad "--poses columns"
"$bin" view "$tmp/p.csv" --out "$tmp/p.html" && ok "view of a pose trace" || bad "view of a pose trace failed"
head -c 15 "$tmp/p.html" | grep -q '<!DOCTYPE html>' && ok "view writes an HTML page" || bad "view output is not HTML"
# self-contained: no address of any resource outside the page
if grep -Eiq '(src|href)=|https?://|@import|url\(' "$tmp/p.html"; then bad "the page references an outside resource"; else ok "the page is self-contained"; fi
size=$(wc -c < "$tmp/p.csv")
head -c $((size - 40)) "$tmp/p.csv" > "$tmp/trunc.csv"
expect 1 "trunc.csv:[0-9]*: .*truncated" -- view "$tmp/trunc.csv" --out "$tmp/trunc.html"
absent "$tmp/trunc.html" "view of a truncated trace"
grep -v '^# body 0 ' "$tmp/p.csv" > "$tmp/nobody.csv"
expect 1 "'# body' line out of order" -- view "$tmp/nobody.csv" --out "$tmp/nobody.html"
sed 's/^\(t,.*\),px:\([^,]*\),/\1,pX:\2,/' "$tmp/p.csv" > "$tmp/nopx.csv"
expect 1 "has no column 'px:" -- view "$tmp/nopx.csv" --out "$tmp/nopx.html"
awk 'NR==40{$0="0.1,abc"substr($0,index($0,","))}1' "$tmp/p.csv" > "$tmp/nan.csv" 2>/dev/null
expect 1 "nan.csv:40:" -- view "$tmp/nan.csv" --out "$tmp/nan.html"
# an output that cannot be written: nothing is written, the run does not even start
expect 1 "cannot write '$tmp/no/such/dir/v.html'" -- view "$tmp/p.csv" --out "$tmp/no/such/dir/v.html"
mkdir "$tmp/t" && export TMPDIR="$tmp/t"
expect 1 "cannot write '$tmp/no/dir/a.html'" -- sim "$pend" --duration 0.1 --animate "$tmp/no/dir/a.html"
expect 1 "cannot write '$tmp/no/dir/a.html'" -- drop --height 0.1 --animate "$tmp/no/dir/a.html"
expect 1 "cannot write '$tmp/no/dir/a.html'" -- walk --duration 0.1 --animate "$tmp/no/dir/a.html"
[ -z "$(ls "$tmp/t")" ] && ok "failed --animate runs leave no temporary trace" || bad "temporary files left: $(ls "$tmp/t")"
expect 0 "view        $tmp/a.html" -- sim "$pend" --duration 0.3 --animate "$tmp/a.html"
[ -z "$(ls "$tmp/t")" ] && ok "--animate removes its temporary trace" || bad "temporary files left: $(ls "$tmp/t")"
unset TMPDIR

# 10 s of a walk: the view stays small (poses at 60 frames/s, plots in 1000 bins)
expect 0 "mean CoM forward speed" -- walk --duration 10 --animate "$tmp/walk.html"
wsize=$(wc -c < "$tmp/walk.html")
[ "$wsize" -lt 3000000 ] && ok "10 s walk view is $wsize bytes (< 3 MB)" || bad "10 s walk view is $wsize bytes"

# walk --plot shows the peaks: the hip torque curve's highest point against the largest value of
# the same run's trace written every step (qfrc: the prescribed torque under motion input)
expect 0 "mean CoM forward speed" -- walk --duration 1.5 --plot "$tmp/wp.svg" --trace "$tmp/wp.csv" --every 1e-4 --poses
if command -v python3 >/dev/null 2>&1; then
  out=$(python3 "$src/tests/plot_peak_check.py" "$tmp/wp.svg" 3 '#1f77b4' "$tmp/wp.csv" qfrc:hip_r) \
    && ok "walk --plot hip torque peak: $out" || bad "walk --plot hip torque peak: $out"
fi
rm -f "$tmp/wp.csv"

# PDF figures at one and two column widths (88 mm = 249.4 pt, 180 mm = 510.2 pt)
expect 2 "must end in .svg or .pdf" -- drop --height 0.1 --plot "$tmp/d.png"
expect 2 "single (88 mm), double" -- drop --height 0.1 --plot "$tmp/d.pdf" --figure-width wide
expect 2 "single (88 mm), double" -- drop --height 0.1 --plot "$tmp/d.pdf" --figure-width 1mm
for w in single double; do
  expect 0 "E-restit" -- drop --variant biobiped1 --height 0.15 --plot "$tmp/d_$w.pdf" --figure-width $w
  f="$tmp/d_$w.pdf"
  if [ ! -f "$f" ]; then bad "no PDF $f"; continue; fi
  head -c 5 "$f" | grep -q '%PDF-' && ok "$w: PDF header" || bad "$w: not a PDF"
  pages=$(grep -ac '/Type /Page$\|/Type /Page[^s]' "$f")
  [ "$pages" = 1 ] && ok "$w: one page" || bad "$w: $pages pages"
  box=$(grep -ao '/MediaBox \[ 0 0 [0-9.]*' "$f" | head -1 | awk '{print $5}')
  want=$([ $w = single ] && echo 249.4 || echo 510.2)
  awk -v b="$box" -v w="$want" 'BEGIN{exit !(b > w - 0.2 && b < w + 0.2)}' && ok "$w: page width $box pt" || bad "$w: page width $box pt, want $want"
  s=$(wc -c < "$f")
  [ "$s" -gt 20000 ] && ok "$w: $s bytes" || bad "$w: only $s bytes"
  if command -v pdftoppm >/dev/null 2>&1; then
    pdftoppm -r 50 -png "$f" "$tmp/pg_$w" && ok "$w: poppler renders it" || bad "$w: poppler cannot render it"
  fi
done
finish view
