#!/bin/sh
# sprung tests — hostile/cli_hostile_sweep.sh: `sprung sweep` against hostile and careless specs
# (issue 29). Each case asserts the exit code, the message and the database's rows: a point that
# runs past "timeout" is killed and recorded as "timeout" while the sweep goes on (threads, and
# mpirun when the MPI driver is built), and a sweep ended by SIGTERM ends its points; code named by the spec loads only with the sweep's own
# --allow-plugins; values differing by a quote are two points; a changed mesh or terrain CSV makes
# a resumed sweep rerun exactly the points that read it; a linspace whose values round to one
# double is refused; no output may be an input. The points are 10 ms runs of the double pendulum.
#   usage: cli_hostile_sweep.sh SPRUNG SOURCE_DIR [MPI_DRIVER_BUILT:ON|OFF]
set -u
bin=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
src=$2
have_mpi=${3:-OFF}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$src/tests/cli_lib.sh"

ok() { echo "ok: $1"; }
bad() { echo "FAIL: $1"; fails=$((fails+1)); }
sum() { md5sum "$1" | cut -d' ' -f1; }
# q DB SQL: one query's rows, '|'-separated
q() { python3 -c 'import sqlite3, sys
for r in sqlite3.connect(sys.argv[1]).execute(sys.argv[2]): print("|".join("" if v is None else str(v) for v in r))' "$1" "$2"; }
# check NAME COMMAND...: a shell condition as a named check
check() { name=$1; shift; if "$@"; then ok "$name"; else bad "$name"; fi; }

cd "$tmp" || exit 1
cp "$src/examples/urdf/double_pendulum.urdf" m.urdf
cp "$src/tests/data/meshes/box.stl" box.stl
# the pendulum with a visual mesh (read by the loader: an input of every point)
sed 's|<link name="base">|<link name="base"><visual><geometry><mesh filename="box.stl"/></geometry></visual>|' m.urdf >mesh.urdf
grep -q box.stl mesh.urdf || bad "mesh.urdf fixture"
for t in a b; do
  printf 'heightfield name=hf file=%s.csv dx=0.5 dy=0.5 xyz=0,0,-5\n' $t >$t.terrain
  printf '0,0,0\n0,0,0\n0,0,0\n' >$t.csv
done

# ---- a point past "timeout" is killed and recorded; the sweep goes on; a rerun keeps it
cat >timeout.json <<'J'
{"command": "sim", "args": ["m.urdf"], "parameters": {"duration": [0.01, 500]}, "metrics": ["steps"],
 "timeout": 2}
J
t0=$(date +%s)
expect 1 "1 of the failed points timed out (limit 2 s; --retry-timeout" -- sweep timeout.json --jobs 2
t1=$(date +%s)
check "the timed-out sweep ended within 10 s ($((t1 - t0)) s)" [ $((t1 - t0)) -le 10 ]
rows=$(q timeout.db "select point, status, exit_code, m_steps from runs order by point")
check "rows: point 0 ok (100 steps), point 1 timeout killed by SIGKILL (137): $rows" \
  [ "$rows" = "$(printf '0|ok|0|100.0\n1|timeout|137|')" ]
err=$(q timeout.db "select error from runs where point = 1")
check "the timeout's error names the limit: $err" \
  [ "$err" = 'timeout: still running after the limit of 2 s ("timeout" in the spec), killed with its process group' ]
wall=$(q timeout.db "select wall_s < 5 from runs where point = 1")
check "the point was killed at its limit (wall_s < 5 s)" [ "$wall" = 1 ]
# the child is gone (no sprung sim of 500 s left running)
sleep 0.2
check "no point's process outlives its timeout" [ -z "$(ps -eo args | grep "sim m.urdf --duration 5e+02" | grep -v grep)" ]
expect 1 "0 run now, 2 already recorded, 1 failed" -- sweep timeout.json
expect 1 "1 run now, 1 already recorded" -- sweep timeout.json --retry-timeout
check "after --retry-timeout: still 2 rows, point 1 timed out again" \
  [ "$(q timeout.db "select count(*), sum(status = 'timeout') from runs")" = "2|1" ]
cat >bad_timeout.json <<'J'
{"command": "sim", "args": ["m.urdf"], "parameters": {"duration": [0.01]}, "metrics": ["steps"], "timeout": -1}
J
expect 2 '"timeout" is a point'"'"'s wall-time limit in seconds' -- sweep bad_timeout.json
# a sweep ended by a signal ends its points (each runs in its own process group, which the
# terminal's Ctrl-C would not reach)
cat >signal.json <<'J'
{"command": "sim", "args": ["m.urdf"], "parameters": {"duration": [5001]}, "metrics": ["steps"], "timeout": 0}
J
"$bin" sweep signal.json >/dev/null 2>&1 &
spid=$!
running() { ps -eo args | grep "sim m.urdf --duration 5001 --json" | grep -v grep; }
for i in $(seq 1 100); do [ -n "$(running)" ] && break; sleep 0.05; done
check "the point of signal.json started" [ -n "$(running)" ]
kill -TERM $spid
wait $spid
rc=$?
sleep 0.2
check "SIGTERM ended the sweep (exit $rc = 128 + 15) and its running point" [ $rc = 143 -a -z "$(running)" ]
# (had it survived, it would run for minutes: end it, by its id)
for p in $(ps -eo pid,args | grep "sim m.urdf --duration 5001 --json" | grep -v grep | awk '{print $1}'); do kill -9 "$p"; done
# under the ASan build (scripts/test), Open MPI's own allocations, made in components it loads and
# unloads, are reported as leaks without a usable stack; the MPI runs alone go without the leak
# check (the thread runner's cases above keep it)
mpi_asan="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
if [ "$have_mpi" = ON ] && command -v mpirun >/dev/null 2>&1; then
  sed 's/"timeout": 2/"timeout": 2, "database": "mpi.db"/' timeout.json >mpi.json
  ASAN_OPTIONS=$mpi_asan OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 \
    mpirun -n 2 --oversubscribe "$bin" sweep mpi.json >mpi.log 2>&1
  rc=$?
  check "mpirun -n 2: exit 1 and the timeout reported (exit $rc)" grep -q "1 of the failed points timed out" mpi.log
  [ $rc = 1 ] || bad "mpirun exit code $rc"
  check "mpirun -n 2: the same rows" [ "$(q mpi.db "select point, status, exit_code from runs order by point")" = \
    "$(printf '0|ok|0\n1|timeout|137')" ]
fi

# ---- code loads only with the sweep's own --allow-plugins
cat >plugin_args.json <<'J'
{"command": "sim", "args": ["m.urdf", "--plugin", "./evil.so"], "parameters": {"duration": [0.01]}, "metrics": ["steps"]}
J
expect 2 "\"args\" item 2 ('--plugin') names code to load" -- sweep plugin_args.json
check "refused spec: no database made" [ ! -e plugin_args.db ]
cat >plugin_param.json <<'J'
{"command": "sim", "args": ["m.urdf"], "parameters": {"plugin": ["./evil.so"]}, "metrics": ["steps"]}
J
expect 2 "the parameter 'plugin' names code to load" -- sweep plugin_param.json
cat >plugin_value.json <<'J'
{"command": "sim", "args": ["m.urdf", "--quiet"], "parameters": {"set": ["--allow-plugins"]}, "metrics": ["steps"]}
J
expect 2 "parameters.set's value '--allow-plugins' names code to load" -- sweep plugin_value.json
cat >plugin_eq.json <<'J'
{"command": "sim", "args": ["m.urdf", "--allow-plugins"], "parameters": {"duration": [0.01]}, "metrics": ["steps"]}
J
expect 2 "sprung sweep plugin_eq.json --allow-plugins" -- sweep plugin_eq.json
check "refused specs: no database made" [ ! -e plugin_param.db -a ! -e plugin_value.db -a ! -e plugin_eq.db ]
if [ "$have_mpi" = ON ] && command -v mpirun >/dev/null 2>&1; then
  ASAN_OPTIONS=$mpi_asan OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 \
    mpirun -n 2 --oversubscribe "$bin" sweep plugin_args.json >mpi_plugin.log 2>&1
  rc=$?
  check "mpirun -n 2: the plugin spec refused (exit $rc)" [ $rc != 0 -a ! -e plugin_args.db ]
  check "mpirun -n 2: the refusal names the item" grep -q "\"args\" item 2 ('--plugin') names code to load" mpi_plugin.log
fi
# with consent the point runs (and fails on its own: there is no such shared object)
expect 1 "1 points, 1 run now" -- sweep plugin_args.json --allow-plugins
check "with --allow-plugins the point ran: $(q plugin_args.db "select status, error from runs")" \
  [ "$(q plugin_args.db "select count(*) from runs where status = 'failed' and error like '%cannot load plugin%evil.so%'")" = 1 ]
expect 0 "1 points, 1 run now, 0 already recorded, 0 failed" -- sweep plugin_eq.json --allow-plugins

# ---- values differing by a quote are two points, with two keys; a rerun finds both
cat >quote.json <<'J'
{"command": "sim", "args": ["m.urdf", "--duration", "0.01"], "parameters": {"out": ["q\"x.csv", "q\\\"x.csv"]},
 "metrics": ["steps"]}
J
expect 0 "2 points, 2 run now, 0 already recorded, 0 failed" -- sweep quote.json
check "two ok rows, two keys, the values exactly as given" \
  [ "$(q quote.db "select key, p_out, status from runs order by point")" = \
    "$(printf '%s\n%s' '{"out":"q\"x.csv"}|q"x.csv|ok' '{"out":"q\\\"x.csv"}|q\"x.csv|ok')" ]
check "both points wrote their own trace" [ -s 'q"x.csv' -a -s 'q\"x.csv' ]
# (the traces the points wrote are outputs, not inputs: they do not make the points stale)
expect 0 "0 run now, 2 already recorded" -- sweep quote.json

# ---- a file read indirectly (a mesh, a terrain file's CSV) changed: exactly its points rerun
cat >files.json <<'J'
{"command": "sim", "args": ["mesh.urdf", "--duration", "0.01"], "parameters": {"terrain": ["a.terrain", "b.terrain"]},
 "metrics": ["steps"]}
J
expect 0 "2 points, 2 run now" -- sweep files.json
h0=$(q files.db "select model_hash from runs order by point" | tr '\n' ' ')
expect 0 "0 run now, 2 already recorded" -- sweep files.json
printf '0,0,0\n0,0.001,0\n0,0,0\n' >b.csv # b.terrain's height field
expect 0 "2 points, 1 run now, 1 already recorded" -- sweep files.json
h1=$(q files.db "select model_hash from runs order by point" | tr '\n' ' ')
check "b.csv changed: point 0 keeps its hash, point 1 has a new one ($h0-> $h1)" \
  [ -n "${h0%% *}" -a "${h0%% *}" = "${h1%% *}" -a "$h0" != "$h1" ]
echo "solid changed" >>box.stl # the mesh every point reads
expect 0 "2 recorded points read files that changed since" -- sweep files.json --retry-failed
check "box.stl changed: both rows rewritten" [ "$(q files.db "select count(*) from runs where model_hash not in ('${h1%% *}', '$(echo "$h1" | cut -d' ' -f2)')")" = 2 ]
check "still one row per point" [ "$(q files.db "select count(*), count(distinct key) from runs")" = "2|2" ]

# ---- a linspace whose values round to one double is refused, naming it
cat >dup.json <<'J'
{"command": "sim", "args": ["m.urdf", "--duration", "0.01"],
 "parameters": {"dt": {"linspace": [1e-4, 1.0000000000000002e-4, 5]}}, "metrics": ["steps"]}
J
expect 2 "parameters.dt.linspace: values 1 and 2 of 5 are both 0.0001" -- sweep dup.json
check "no database made" [ ! -e dup.db ]
cat >duplhs.json <<'J'
{"command": "sim", "args": ["m.urdf", "--duration", "0.01"], "parameters": {"dt": [1e-4, 2e-4]},
 "design": {"latin_hypercube": {"samples": 3}}, "metrics": ["steps"]}
J
expect 2 "design.latin_hypercube: points" -- sweep duplhs.json

# ---- no output is an input: the spec, the models, their meshes, terrain files and CSVs
m0=$(sum mesh.urdf); s0=$(sum box.stl); c0=$(sum a.csv); f0=$(sum files.json); d0=$(sum files.db)
expect 2 "'mesh.urdf' is an input of this run" -- sweep files.json --db mesh.urdf
expect 2 "'box.stl' is an input of this run" -- sweep files.json --db box.stl
expect 2 "'a.csv' is an input of this run" -- sweep files.json --csv a.csv
expect 2 "'a.terrain' is an input of this run" -- sweep files.json --csv a.terrain
expect 2 "'files.json' is an input of this run" -- sweep files.json --db files.json
expect 2 "named as two outputs" -- sweep files.json --csv files.db
sed 's|"metrics"|"database": "b.csv", "metrics"|' files.json >dbcsv.json
expect 2 "'b.csv' is an input of this run" -- sweep dbcsv.json
cat >argdb.json <<'J'
{"command": "sim", "args": ["m.urdf", "--duration", "0.01", "--out", "argdb.db"], "parameters": {"dt": [1e-4]},
 "metrics": ["steps"]}
J
expect 2 "'argdb.db' is an input of this run" -- sweep argdb.json
check "inputs and the database unchanged" [ "$(sum mesh.urdf)$(sum box.stl)$(sum a.csv)$(sum files.json)$(sum files.db)" = \
  "$m0$s0$c0$f0$d0" ]

finish cli_hostile_sweep
