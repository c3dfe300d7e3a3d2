#!/bin/sh
# The Python package as a user installs it: `cmake --install` into a scratch prefix, a wheel
# built from a copy of python/ by `pip wheel --no-build-isolation` against that prefix (found
# with pkg-config), tagged for the interpreter that built it, installed into a fresh
# `venv --system-site-packages` (numpy and cffi from the system), imported there from another
# folder and run for 10 steps. Skipped (77) when the interpreter has no pip, venv, setuptools,
# cffi or numpy (or no wheel while its setuptools needs it).
#   usage: python_wheel_test.sh PYTHON BUILD_DIR SOURCE_DIR
set -eu
py=$1
build=$2
src=$3
fail() { echo "python_wheel_test: FAIL: $*" >&2; exit 1; }
skip() { echo "python_wheel_test: SKIP: $*"; exit 77; }

"$py" -m pip --version >/dev/null 2>&1 || skip "$py has no pip"
"$py" -c "import venv, ensurepip" >/dev/null 2>&1 || skip "$py has no venv"
for m in setuptools cffi numpy; do
  "$py" -c "import $m" >/dev/null 2>&1 || skip "$py has no $m"
done
# setuptools before 70.1 builds wheels through the wheel package
"$py" -c "import setuptools as s, sys; v = tuple(int(x) for x in s.__version__.split('.')[:2]); sys.exit(v < (70, 1))" \
  || "$py" -c "import wheel" >/dev/null 2>&1 || skip "$py has setuptools < 70.1 and no wheel"

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pfx=$tmp/prefix
cmake --install "$build" --prefix "$pfx" >"$tmp/install.log" || { cat "$tmp/install.log"; fail "cmake --install"; }
pc=$(dirname "$(find "$pfx" -name sprung_models.pc | head -n 1)")
[ -d "$pc" ] || fail "no sprung_models.pc installed"

# pip builds in the folder it is given: a copy keeps the checkout clean
cp -r "$src/python" "$tmp/src"
rm -rf "$tmp/src/build" "$tmp/src"/*.egg-info
(cd "$tmp" && env -u PYTHONPATH -u SPRUNG_PREFIX PKG_CONFIG_PATH="$pc" \
  "$py" -m pip wheel --no-build-isolation --no-deps "$tmp/src" -w "$tmp/whl" >"$tmp/wheel.log" 2>&1) \
  || { cat "$tmp/wheel.log"; fail "pip wheel"; }
tag=$("$py" -c "import sys; print('cp%d%d' % sys.version_info[:2])")
whl=$(ls "$tmp"/whl/sprung-*.whl)
case $(basename "$whl") in
  sprung-*-$tag-$tag-linux_*.whl) ;;
  *) fail "the wheel $(basename "$whl") is not tagged $tag-$tag-linux_* (the interpreter that built it)" ;;
esac

"$py" -m venv --system-site-packages "$tmp/venv" || fail "python -m venv"
vpy=$tmp/venv/bin/python
(cd "$tmp" && env -u PYTHONPATH "$vpy" -m pip install --no-index "$whl" >"$tmp/install-whl.log" 2>&1) \
  || { cat "$tmp/install-whl.log"; fail "pip install of the wheel into the venv"; }
# from another folder, without the build tree: the venv's copy and the installed libraries
cp "$src/examples/urdf/double_pendulum.urdf" "$tmp/robot.urdf"
(cd "$tmp" && env -u PYTHONPATH -u LD_LIBRARY_PATH "$vpy" - "$tmp/venv" <<'PY') || fail "importing and running sprung in the venv"
import os, sys
import numpy as np
import sprung
venv = os.path.realpath(sys.argv[1])
assert os.path.realpath(sprung.__file__).startswith(venv), sprung.__file__
d = sprung.load_urdf("robot.urdf").compile().data()
q0 = d.q.copy()
d.step(10)
assert abs(d.time - 10 * d.model.timestep) < 1e-12, d.time
assert np.all(np.isfinite(d.q)) and not np.array_equal(d.q, q0)
print("python_wheel_test: sprung %s from %s, 10 steps: t = %g s" % (sprung.version(), os.path.dirname(sprung.__file__), d.time))
PY
echo "python_wheel_test: OK ($(basename "$whl"))"
