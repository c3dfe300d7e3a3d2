#!/bin/sh
# sprung tests — test_backends_studies.sh: --backend on the robot commands and the studies.
# usage: test_backends_studies.sh SPRUNG_BINARY SOURCE_DIR quick|STUDY...
#   quick   the option on drop --variant, walk and every study: parsed, refused when unknown,
#           named in the output and the JSON (seconds)
#   STUDY   (seed003, seed001) the whole study on both backends: every finding's status the
#           same; seed003's tabulated metrics within 0.1 %, or within what round-off alone moves
#           them (seed001's are ill-conditioned and only summarised: tests/test_backends_studies.py
#           says why)
set -u
bin=$1
src=$2
shift 2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/cli_lib.sh"

# json_is FILE KEY VALUE: the JSON object in FILE has KEY = VALUE (a string)
json_is() {
  if python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); sys.exit(d.get(sys.argv[2]) != sys.argv[3])' "$1" "$2" "$3"; then
    echo "ok: $1 has $2 = $3"
  else
    echo "FAIL: $1 lacks $2 = $3"; fails=$((fails+1))
  fi
}

for what in "$@"; do
  case $what in
  quick)
    expect 2 "--backend 'ode' is unknown (bullet, native)" -- drop --variant stiff --height 0.1 --backend ode
    expect 2 "--backend 'ode' is unknown (bullet, native)" -- walk --backend ode
    for s in seed000 seed001 seed002 seed003; do
      expect 2 "--backend 'ode' is unknown (bullet, native)" -- study $s --backend ode --out "$tmp/x"
      expect 0 "--backend NAME" -- study $s --help
    done
    expect 0 "stiff robot, dropped from 0.100 m; native backend" -- drop --variant stiff --height 0.1 --t-max 0.5 --backend native
    expect 0 "semi-implicit Euler), native backend" -- walk --duration 0.2 --backend native
    expect 0 "semi-implicit Euler), bullet backend" -- walk --duration 0.2
    "$bin" drop --variant biobiped1 --height 0.1 --t-max 0.5 --backend native --json > "$tmp/d.json" && json_is "$tmp/d.json" backend native
    "$bin" drop --variant biobiped1 --height 0.1 --t-max 0.5 --json > "$tmp/b.json" && json_is "$tmp/b.json" backend bullet
    "$bin" walk --duration 0.2 --backend native --json > "$tmp/w.json" && json_is "$tmp/w.json" backend native
    # the same drop on both backends: the peak GRF within 1e-4. The accelerations agree to
    # round-off, but dopri5's step-size control turns round-off into another step sequence, so
    # the runs differ by integration error at rtol 1e-6 (1.7e-5 here; the stiff robot 1e-8)
    if python3 -c 'import json,sys; a,b=(json.load(open(f))["peak_grf"] for f in sys.argv[1:]); sys.exit(not abs(a-b) <= 1e-4*a)' "$tmp/b.json" "$tmp/d.json"; then
      echo "ok: biobiped1 peak GRF the same on both backends"
    else
      echo "FAIL: biobiped1 peak GRF differs between the backends"; fails=$((fails+1))
    fi
    ;;
  seed001 | seed003)
    extra=""
    [ "$what" = seed001 ] && extra="--no-contact"
    for b in bullet native; do
      if "$bin" study "$what" --backend $b --out "$tmp/$what-$b" $extra > "$tmp/$what-$b.txt" 2>&1; then
        echo "ok: study $what --backend $b"
      else
        echo "FAIL: study $what --backend $b"; tail -5 "$tmp/$what-$b.txt"; fails=$((fails+1))
      fi
      grep -q "$b backend" "$tmp/$what-$b.txt" && echo "ok: the report names the $b backend" \
        || { echo "FAIL: study $what's report does not name the $b backend"; fails=$((fails+1)); }
    done
    perturbed=""
    if [ "$what" = seed003 ]; then
      # Bullet twice more with dopri5's rtol moved by 1e-6 of itself either way: how far
      # round-off alone moves each metric (test_backends_studies.py's header says why)
      rtol=$(sed -n 's/.*, rtol \([0-9.e+-]*\),.*/\1/p' "$tmp/$what-bullet.txt" | head -1)
      for f in 1.000001 0.999999; do
        r=$(python3 -c "import sys; print(repr(float(sys.argv[1]) * float(sys.argv[2])))" "$rtol" $f)
        if "$bin" study seed003 --backend bullet --rtol "$r" --out "$tmp/$what-bullet-$f" > /dev/null 2>&1; then
          echo "ok: study seed003 --backend bullet --rtol $r"
          perturbed="$perturbed $tmp/$what-bullet-$f"
        else
          echo "FAIL: study seed003 --backend bullet --rtol $r"; fails=$((fails+1))
        fi
      done
    fi
    if python3 "$src/tests/test_backends_studies.py" "$what" "$tmp/$what-bullet" "$tmp/$what-native" $perturbed; then
      echo "ok: study $what agrees on both backends"
    else
      fails=$((fails+1))
    fi
    ;;
  *) echo "unknown part '$what'"; exit 2 ;;
  esac
done
finish "backends-studies"
