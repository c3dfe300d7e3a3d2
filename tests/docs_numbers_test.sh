#!/bin/sh
# sprung tests — docs_numbers_test.sh: the study numbers docs/guide/studies.md, docs/guide/robots.md
# (and README.md, docs/) quote (marked <!--n KEY-->...<!--/n-->, scripts/docs_numbers.py) equal a fresh run's. The quick
# studies (000, 002, 003) run here; seed 001's numbers are checked when SPRUNG_SEED001_OUT names a
# folder holding a `sprung study seed001` output (minutes of CPU), else they are skipped.
# usage: docs_numbers_test.sh SPRUNG_BINARY SOURCE_DIR
set -u
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for s in seed000 seed002 seed003; do
  j=""
  [ $s = seed003 ] && j="--jobs 2"
  "$bin" study $s $j --out "$tmp/$s" >"$tmp/$s.log" 2>&1 || { echo "FAIL: study $s"; cat "$tmp/$s.log"; exit 1; }
done
if [ -n "${SPRUNG_SEED001_OUT:-}" ] && [ -f "$SPRUNG_SEED001_OUT/seed001.json" ]; then ln -s "$SPRUNG_SEED001_OUT" "$tmp/seed001"; fi
python3 "$src/scripts/docs_numbers.py" check "$tmp" "$src/README.md" "$src"/docs/*.md "$src"/docs/guide/*.md
