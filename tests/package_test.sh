#!/bin/sh
# The installed package, used as a program outside the tree would use it: `cmake --install`
# into a scratch prefix, then examples/ built from a copy outside the source tree, once with
# find_package(sprung) and once with pkg-config, and run; the installed CLI run from another
# folder finds its data without the source tree.
#   usage: package_test.sh BUILD_DIR SOURCE_DIR
set -eu
build=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pfx=$tmp/prefix
fail() { echo "package_test: FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$pfx" >"$tmp/install.log" || { cat "$tmp/install.log"; fail "cmake --install"; }
for f in bin/sprung include/sprung/sprung.h include/sprung/version.h include/sprung/robots/robots.h \
         lib/cmake/sprung/sprungConfig.cmake lib/cmake/sprung/sprungConfigVersion.cmake \
         lib/pkgconfig/sprung.pc lib/pkgconfig/sprung_models.pc share/sprung/data/gait \
         lib/sprung/plugins/my_bsea.so; do
  [ -e "$pfx/$f" ] || fail "not installed: $f"
done
# each library carries its own soname number, as the installed version.h states it
for lv in libsprung:SPRUNG_SOVERSION libsprung_models:SPRUNG_MODELS_SOVERSION; do
  l=${lv%%:*} v=${lv#*:}
  sov=$(sed -n "s/^#define $v \([0-9][0-9]*\)\$/\1/p" "$pfx/include/sprung/version.h")
  [ -n "$sov" ] || fail "no $v in the installed version.h"
  [ -e "$pfx/lib/$l.so.$sov" ] || fail "$l.so.$sov ($v $sov) not installed"
done

# the examples as a project of their own, outside the source tree (no path into it)
cp -r "$src/examples" "$tmp/ex"
cmake -S "$tmp/ex" -B "$tmp/ex-build" -DCMAKE_PREFIX_PATH="$pfx" -DCMAKE_BUILD_TYPE=Release >"$tmp/cfg.log" 2>&1 \
  || { cat "$tmp/cfg.log"; fail "configuring the examples with find_package(sprung)"; }
cmake --build "$tmp/ex-build" >"$tmp/build.log" 2>&1 || { cat "$tmp/build.log"; fail "building the examples"; }
if grep -q "$src" "$tmp/ex-build/CMakeCache.txt"; then fail "the examples' build refers to the source tree"; fi
(cd "$tmp" && ctest --test-dir "$tmp/ex-build" --output-on-failure >"$tmp/ex-test.log" 2>&1) || { cat "$tmp/ex-test.log"; false; } || fail "the examples against the installed package"

# pkg-config: one engine-only program and one on the models layer
export PKG_CONFIG_PATH="$pfx/lib/pkgconfig"
[ "$(pkg-config --modversion sprung)" = "$(sed -n 's/^#define SPRUNG_VERSION_STRING "\(.*\)"/\1/p' "$pfx/include/sprung/version.h")" ] \
  || fail "sprung.pc version differs from version.h"
cc -std=c11 -Wall -Wextra -o "$tmp/hello" "$src/examples/hello_pendulum.c" $(pkg-config --cflags --libs sprung) -lm \
  -Wl,-rpath,"$pfx/lib" || fail "hello_pendulum with pkg-config sprung"
"$tmp/hello" >/dev/null || fail "hello_pendulum (pkg-config build) failed"
cc -std=c11 -Wall -Wextra -o "$tmp/sweep" "$src/examples/drop_sweep.c" $(pkg-config --cflags --libs sprung_models) \
  -Wl,-rpath,"$pfx/lib" || fail "drop_sweep with pkg-config sprung_models"
"$tmp/sweep" >/dev/null || fail "drop_sweep (pkg-config build) failed"
# no private compile definition leaks to consumers
if pkg-config --cflags sprung sprung_models | grep -q -- "-D"; then fail "pkg-config leaks a -D"; fi

# the installed CLI, from an unrelated folder, without the source tree's data
(cd "$tmp" && env -u SPRUNG_DATA_DIR "$pfx/bin/sprung" walk --duration 0.1 >"$tmp/walk.log" 2>&1) \
  || { cat "$tmp/walk.log"; fail "installed sprung walk"; }
(cd "$tmp" && "$pfx/bin/sprung" sim "$pfx/share/sprung/urdf/double_pendulum.urdf" --duration 0.1 --out "$tmp/dp.csv" >/dev/null) \
  || fail "installed sprung sim on the installed sample model"
# the Python package: as cmake --install put it, and as `pip install ./python` builds it
py=/usr/bin/python3
if [ -x "$py" ] && "$py" -c "import cffi, numpy" 2>/dev/null && [ -d "$pfx/lib/python3/dist-packages/sprung" ]; then
  (cd "$tmp" && PYTHONPATH="$pfx/lib/python3/dist-packages" "$py" -c '
import sprung
d = sprung.load_urdf(sprung.__file__.rsplit("/lib/", 1)[0] + "/share/sprung/urdf/double_pendulum.urdf").compile().data()
d.step(100)
assert d.time > 0 and sprung.biobiped.drop(height=0.05)["bounces"]' >"$tmp/py.log" 2>&1) \
    || { cat "$tmp/py.log"; fail "the installed Python package"; }
  if "$py" -m pip --version >/dev/null 2>&1; then
    cp -r "$src/python" "$tmp/pysrc"
    (cd "$tmp/pysrc" && PKG_CONFIG_PATH="$pfx/lib/pkgconfig" "$py" -m pip install --no-build-isolation --no-deps --no-index \
       --target "$tmp/pip" . >"$tmp/pip.log" 2>&1) || { cat "$tmp/pip.log"; fail "pip install ./python"; }
    (cd "$tmp" && PYTHONPATH="$tmp/pip" "$py" -c 'import sprung; assert sprung.version()' ) || fail "importing the pip-installed package"
  else
    echo "package_test: pip missing (Debian python3-pip): pip install ./python not tried"
  fi
fi
echo "package_test: installed to a scratch prefix; examples built with find_package and pkg-config; all ran"
