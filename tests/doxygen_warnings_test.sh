#!/bin/sh
# sprung tests, doxygen_warnings_test.sh: the public headers' documentation is complete. Runs
# doxygen with docs/Doxyfile (WARN_IF_UNDOCUMENTED, EXTRACT_ALL off) over include/sprung and
# fails on any warning: an undocumented declaration, a bad command, an unquoted <tag>.
# Exits 77 (skipped) when doxygen is not installed.
# usage: doxygen_warnings_test.sh SOURCE_DIR WORK_DIR
set -u
src=$1 work=$2
command -v doxygen >/dev/null 2>&1 || { echo "SKIP: doxygen not installed (Debian package doxygen)"; exit 77; }
mkdir -p "$work" || exit 1
log="$work/warnings.txt"
rm -f "$log"
cd "$src" || exit 1
printf '@INCLUDE = %s\nINPUT = %s\nUSE_MDFILE_AS_MAINPAGE =\nFILE_PATTERNS = *.h *.h.in\nINCLUDE_PATH = %s\nSTRIP_FROM_PATH = %s\nOUTPUT_DIRECTORY = %s\nWARN_LOGFILE = %s\nGENERATE_HTML = NO\n' \
  "$src/docs/Doxyfile" "$src/include/sprung" "$src/include" "$src/include" "$work" "$log" | doxygen - >"$work/stdout.txt" 2>&1
rc=$?
if [ "$rc" -ne 0 ]; then
  echo "FAIL: doxygen exited with $rc"
  cat "$work/stdout.txt"
  exit 1
fi
n=$(grep -c . "$log" 2>/dev/null || true)
if [ "${n:-0}" -ne 0 ]; then
  echo "FAIL: $n doxygen warning line(s) on the public headers:"
  cat "$log"
  exit 1
fi
echo "OK: doxygen $(doxygen --version) documents include/sprung without a warning"
