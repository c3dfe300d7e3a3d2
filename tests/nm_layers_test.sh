#!/bin/sh
# sprung tests, nm_layers_test.sh: the two layers as the dynamic linker sees them. libsprung (the
# engine) must export no robot, paper or study symbol; libsprung_models must export every
# function its headers declare SPR_API.
# usage: nm_layers_test.sh LIBSPRUNG LIBSPRUNG_MODELS INCLUDE_DIR_OF_MODELS_HEADERS
set -u
export LC_ALL=C
engine=$1 models=$2 incdir=$3
fail=0
for f in "$engine" "$models"; do
  [ -r "$f" ] || { echo "FAIL: cannot read $f"; exit 1; }
done
command -v nm >/dev/null 2>&1 || { echo "FAIL: nm not found (binutils)"; exit 1; }

tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
# defined, exported symbol names ("address type name"); and libsprung's demangled, so that a
# C++ robot class would show by name to the pattern check
nm -D --defined-only "$engine" | awk '{print $3}' | sort -u >"$tmp/engine"
nm -D --defined-only "$models" | awk '{print $3}' | sort -u >"$tmp/models"
nm -D --defined-only -C "$engine" | cut -d' ' -f3- | sort -u >"$tmp/engine_demangled"
[ -s "$tmp/engine" ] || { echo "FAIL: no exported symbols in $engine"; exit 1; }

# every function the models layer's headers declare SPR_API (one declaration starts per line)
cat "$incdir"/*.h | grep -o 'SPR_API[^(]*(' |
  sed 's/[[:space:]]*($//; s/.*[^A-Za-z0-9_]//' | sort -u >"$tmp/api"
napi=$(wc -l <"$tmp/api")
[ "$napi" -gt 0 ] || { echo "FAIL: no SPR_API function found in $incdir/*.h"; exit 1; }
echo "$napi SPR_API functions in $incdir/*.h; $(wc -l <"$tmp/engine") symbols exported by $(basename "$engine")"

# 1. none of them in libsprung
comm -12 "$tmp/api" "$tmp/engine" >"$tmp/leak"
if [ -s "$tmp/leak" ]; then
  echo "FAIL: libsprung exports models-layer API (include/sprung/robots/*.h):"
  sed 's/^/  /' "$tmp/leak"
  fail=1
fi
# 2. all of them in libsprung_models
comm -23 "$tmp/api" "$tmp/models" >"$tmp/missing"
if [ -s "$tmp/missing" ]; then
  echo "FAIL: declared SPR_API in include/sprung/robots/*.h but not exported by libsprung_models:"
  sed 's/^/  /' "$tmp/missing"
  fail=1
fi
# 3. no robot, paper or study name among libsprung's symbols, whatever header declares it
grep -i -E 'biobiped|standard_man|walker|olasat_offset|tendon_preset|seed' "$tmp/engine_demangled" >"$tmp/named"
if [ -s "$tmp/named" ]; then
  echo "FAIL: libsprung exports symbols named after a robot, paper or study:"
  sed 's/^/  /' "$tmp/named"
  fail=1
fi

if [ $fail -eq 0 ]; then
  echo "ok: all in libsprung_models, none in libsprung, no libsprung symbol named after a robot or study"
fi
exit $fail
