#!/bin/sh
# `sprung sweep`: a 20-point sweep on threads and under `mpirun -n 2` gives the same database,
# row for row and metric for metric, as the 20 single commands; a sweep killed midway and run
# again completes with no duplicates; a failing point is recorded and the sweep goes on; bad
# specs are clear errors; `sim` sweeps; the studies resume from their database.   usage: cli_sweep_test.sh SPRUNG [MPI_DRIVER_BUILT:ON|OFF]
set -u
bin=$1
have_mpi=${2:-OFF}
. "$(dirname "$0")/cli_lib.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# 20 points: 5 heights x 4 stiffness multipliers, short runs (0.4 s each)
cat >"$tmp/grid.json" <<'J'
{"command": "drop", "args": ["--variant", "bsea", "--t-max", "0.4"],
 "parameters": {"height": {"linspace": [0.02, 0.1, 5]}, "stiffness-scale": [1, 2, 5, 10]},
 "metrics": ["peak_grf", "peak_gearbox.knee", "bounces.0.energy_restitution", "t_end"],
 "database": "threads.db"}
J
expect 0 "20 points, 20 run now" -- sweep "$tmp/grid.json" --jobs 2

# the rows against the single commands (the same text, so the same bits)
python3 - "$bin" "$tmp/threads.db" <<'P' && echo "ok: sweep rows equal the single runs" || { echo "FAIL: sweep rows vs single runs"; fails=$((fails+1)); }
import json, sqlite3, subprocess, sys
exe, db = sys.argv[1], sys.argv[2]
rows = sqlite3.connect(db).execute("select point, p_height, p_stiffness_scale, m_peak_grf, m_peak_gearbox_knee, json, status from runs order by point").fetchall()
assert len(rows) == 20, len(rows)
for point, h, k, grf, knee, js, status in rows:
    assert status == "ok", (point, status)
    single = subprocess.run([exe, "drop", "--variant", "bsea", "--t-max", "0.4", "--height", repr(h), "--stiffness-scale", repr(k), "--json"],
                            capture_output=True, text=True, check=True).stdout.strip()
    assert single == js.strip(), (point, single, js)
    d = json.loads(single)
    assert d["peak_grf"] == grf and d["peak_gearbox"]["knee"] == knee, point
    assert grf > 50, (point, grf)  # the robot lands within 0.4 s from at most 10 cm
P

# killed midway (after a few rows), then rerun: complete, no duplicates, same rows
sed 's/threads.db/killed.db/' "$tmp/grid.json" >"$tmp/killed.json"
"$bin" sweep "$tmp/killed.json" --jobs 1 >/dev/null 2>&1 &
pid=$!
for i in $(seq 1 200); do
  n=$(python3 -c 'import sqlite3,sys
try: print(sqlite3.connect(sys.argv[1]).execute("select count(*) from runs").fetchone()[0])
except Exception: print(0)' "$tmp/killed.db")
  [ "$n" -ge 3 ] && break
  sleep 0.05
done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
if [ "$n" -ge 3 ] && [ "$n" -lt 20 ]; then echo "ok: sweep killed after $n of 20 rows"; else
  echo "FAIL: the sweep was not killed midway ($n rows)"; fails=$((fails+1)); fi
expect 0 "already recorded" -- sweep "$tmp/killed.json" --jobs 2
python3 - "$tmp/threads.db" "$tmp/killed.db" <<'P' && echo "ok: killed sweep resumed, no duplicates" || { echo "FAIL: resumed sweep"; fails=$((fails+1)); }
import sqlite3, sys
q = "select point, key, m_peak_grf, m_peak_gearbox_knee, m_bounces_0_energy_restitution, m_t_end, json from runs order by point"
a = sqlite3.connect(sys.argv[1]).execute(q).fetchall()
b = sqlite3.connect(sys.argv[2]).execute(q).fetchall()
assert len(b) == 20 and len({r[1] for r in b}) == 20, len(b)
assert a == b
P

# under Open MPI: rank 0 hands out points and writes, rank 1 runs them too
if [ "$have_mpi" = ON ] && command -v mpirun >/dev/null 2>&1; then
  sed 's/threads.db/mpi.db/' "$tmp/grid.json" >"$tmp/mpi.json"
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 \
    mpirun -n 2 --oversubscribe "$bin" sweep "$tmp/mpi.json" >"$tmp/mpi.log" 2>&1
  rc=$?
  if [ $rc -eq 0 ] && grep -q "20 points on 2 ranks, 20 run now" "$tmp/mpi.log"; then echo "ok: mpirun -n 2"; else
    echo "FAIL: mpirun -n 2 (exit $rc)"; cat "$tmp/mpi.log"; fails=$((fails+1)); fi
  python3 - "$tmp/threads.db" "$tmp/mpi.db" <<'P' && echo "ok: MPI database equals the threads' database" || { echo "FAIL: MPI vs threads"; fails=$((fails+1)); }
import sqlite3, sys
q = "select point, key, p_height, p_stiffness_scale, m_peak_grf, m_peak_gearbox_knee, m_bounces_0_energy_restitution, m_t_end, status, json from runs order by point"
a = sqlite3.connect(sys.argv[1]).execute(q).fetchall()
b = sqlite3.connect(sys.argv[2]).execute(q).fetchall()
assert len(a) == 20 and a == b
P
else
  echo "skip: mpirun -n 2 (sprung-sweep-mpi not built: Debian libopenmpi-dev)"
fi

# a failing point is recorded with its error; the others run; exit 1
cat >"$tmp/fail.json" <<'J'
{"command": "drop", "args": ["--t-max", "0.2"], "parameters": {"height": [0.05, -1]}, "metrics": ["peak_grf"]}
J
expect 1 "1 failed in all" -- sweep "$tmp/fail.json"
python3 - "$tmp/fail.db" <<'P' && echo "ok: failed point recorded" || { echo "FAIL: failed point"; fails=$((fails+1)); }
import sqlite3, sys
rows = dict(sqlite3.connect(sys.argv[1]).execute("select p_height, status || ':' || coalesce(error,'') from runs").fetchall())
assert rows[0.05] == "ok:", rows
assert rows[-1.0].startswith("failed:exit 2") and "height" in rows[-1.0], rows
P

# Latin hypercube: reproducible by seed, one stratum per point
cat >"$tmp/lhs.json" <<'J'
{"command": "drop", "args": ["--t-max", "0.1"], "parameters": {"height": {"range": [0.01, 0.2]}},
 "design": {"latin_hypercube": {"samples": 6, "seed": 3}}, "metrics": ["t_end"]}
J
"$bin" sweep "$tmp/lhs.json" --list >"$tmp/l1" && "$bin" sweep "$tmp/lhs.json" --list >"$tmp/l2"
python3 - "$tmp/l1" "$tmp/l2" <<'P' && echo "ok: latin hypercube" || { echo "FAIL: latin hypercube"; fails=$((fails+1)); }
import sys
a, b = open(sys.argv[1]).read(), open(sys.argv[2]).read()
assert a == b
hs = sorted(float(l.split("--height ")[1].split()[0]) for l in a.splitlines())
assert len(hs) == 6
for i, h in enumerate(hs):  # stratum i of [0.01, 0.2] holds exactly one sample
    lo = 0.01 + i * 0.19 / 6
    assert lo <= h <= lo + 0.19 / 6, (i, h)
P

# `sim` on a URDF is sweepable: 2 time steps x 2 initial angles of the double pendulum
urdf=$(cd "$(dirname "$0")/../examples/urdf" && pwd)/double_pendulum.urdf
cat >"$tmp/sim.json" <<J
{"command": "sim", "args": ["$urdf", "--duration", "0.5"],
 "parameters": {"dt": [0.001, 0.0005], "set": ["shoulder.q=0.3", "shoulder.q=0.6"]},
 "metrics": ["t_end", "steps", "q.shoulder", "qd.elbow", "energy.total0", "max_residual_rel"]}
J
expect 0 "4 points, 4 run now" -- sweep "$tmp/sim.json" --jobs 2
python3 - "$bin" "$tmp/sim.db" "$urdf" <<'P' && echo "ok: sim sweep rows equal the single runs; RK4 conserves the pendulum's energy" || { echo "FAIL: sim sweep"; fails=$((fails+1)); }
import json, sqlite3, subprocess, sys
exe, db, urdf = sys.argv[1:4]
rows = sqlite3.connect(db).execute("select p_dt, p_set, m_q_shoulder, m_steps, m_max_residual_rel, json from runs order by point").fetchall()
assert len(rows) == 4, len(rows)
res = {}
for dt, st, q, steps, rel, js in rows:
    single = json.loads(subprocess.run([exe, "sim", urdf, "--duration", "0.5", "--dt", repr(dt), "--set", st, "--json"],
                                       capture_output=True, text=True, check=True).stdout)
    row = json.loads(js)
    del single["wall_s"], row["wall_s"]  # the only field that is not the simulation's
    assert single == row, (dt, st)
    assert row["q"]["shoulder"] == q and steps == round(0.5 / dt), (dt, st, steps)
    # a frictionless pendulum keeps its energy (closed form: E = E(0)); RK4's ledger error is far below 1e-8
    assert row["energy"]["work_in"] == 0 and rel < 1e-8, (dt, st, rel)
    res[(dt, st)] = row["q"]["shoulder"]
for st in ("shoulder.q=0.3", "shoulder.q=0.6"):  # halving dt: the end state converges (4th order)
    assert abs(res[(0.001, st)] - res[(0.0005, st)]) < 1e-8, st
assert abs(res[(0.001, "shoulder.q=0.3")] - res[(0.001, "shoulder.q=0.6")]) > 1e-3
P

# the studies run through the same engine: study seed003 (no critical-height searches, to keep
# it short) killed midway, then rerun, gives the tables of an uninterrupted run; a third run
# reads every run back from DIR/runs.db and simulates nothing; the tables are what it read
"$bin" study seed003 --no-critical --jobs 2 --out "$tmp/s3full" >"$tmp/s3full.log" 2>&1 || { echo "FAIL: study seed003"; fails=$((fails+1)); }
"$bin" study seed003 --no-critical --jobs 1 --out "$tmp/s3" >/dev/null 2>&1 &
pid=$!
n=0
for i in $(seq 1 400); do
  n=$(python3 -c 'import sqlite3,sys
try: print(sqlite3.connect(sys.argv[1]).execute("select count(*) from runs").fetchone()[0])
except Exception: print(0)' "$tmp/s3/runs.db")
  [ "$n" -ge 2 ] && break
  sleep 0.05
done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
if [ "$n" -ge 2 ] && [ "$n" -lt 19 ]; then echo "ok: study seed003 killed after $n of 19 runs"; else
  echo "FAIL: study seed003 was not killed midway ($n runs)"; fails=$((fails+1)); fi
expect 0 "19 runs: [0-9]* run now on 2.*, [1-9][0-9]* from the database" -- study seed003 --no-critical --jobs 2 --out "$tmp/s3"
expect 0 "19 runs: 0 run now on 2.*, 19 from the database" -- study seed003 --no-critical --jobs 2 --out "$tmp/s3"
python3 - "$tmp/s3full" "$tmp/s3" <<'P' && echo "ok: resumed study: same tables and figures, 19 rows, no duplicates" || { echo "FAIL: resumed study"; fails=$((fails+1)); }
import sqlite3, sys
a, b = sys.argv[1:3]
for f in ("seed003_tables.csv", "seed003.json", "fig5_stiff_heights.svg", "fig6_bsea_stiffness.svg",
          "fig7_biobiped1_heights.svg", "fig8_biobiped1_sets.svg"):
    assert open(f"{a}/{f}").read() == open(f"{b}/{f}").read(), f
rows = sqlite3.connect(f"{b}/runs.db").execute("select key, status from runs").fetchall()
assert len(rows) == 19 and len({k for k, _ in rows}) == 19 and all(s == "ok" for _, s in rows), rows
P
# the tables come from the database: change one recorded value, the table shows it
python3 - "$tmp/s3/runs.db" <<'P'
import json, sqlite3, sys
c = sqlite3.connect(sys.argv[1])
key, js = c.execute("select key, json from runs where point = 0").fetchone()
d = json.loads(js)
d["drop"]["bounces"][0]["energy_restitution"] = 0.4321
c.execute("update runs set json = ? where key = ?", (json.dumps(d), key))
c.commit()
P
expect 0 "0 run now" -- study seed003 --no-critical --jobs 2 --out "$tmp/s3"
grep -q "^II,stiff 0.05 m,1,energy_restitution_pct,17.15,43.21," "$tmp/s3/seed003_tables.csv" &&
  echo "ok: study tables read back from runs.db" || { echo "FAIL: study tables not from the database"; fails=$((fails+1)); }
expect 0 "19 runs: 19 run now" -- study seed003 --no-critical --jobs 2 --fresh --out "$tmp/s3"
cmp -s "$tmp/s3full/seed003_tables.csv" "$tmp/s3/seed003_tables.csv" && echo "ok: --fresh runs everything again" ||
  { echo "FAIL: --fresh"; fails=$((fails+1)); }
# records made by another build of sprung (a different signature) are not read back: run again
python3 - "$tmp/s3/runs.db" <<'P'
import sqlite3, sys
c = sqlite3.connect(sys.argv[1])
c.execute("update sweep set value = 'command=study seed003 model=0123456789abcdef' where key = 'signature'")
c.commit()
P
out=$("$bin" study seed003 --no-critical --jobs 2 --out "$tmp/s3" 2>&1)
printf '%s' "$out" | grep -q "recorded by another build" && printf '%s' "$out" | grep -q "19 runs: 19 run now" &&
  echo "ok: study seed003 notices another build's database" || { echo "FAIL: another build's database read back"; fails=$((fails+1)); }
cmp -s "$tmp/s3full/seed003_tables.csv" "$tmp/s3/seed003_tables.csv" && echo "ok: another build's records run again" ||
  { echo "FAIL: another build's records"; fails=$((fails+1)); }

# bad specs: clear errors, exit 2
printf '{"command":"drop","parameters":{"hieght":[0.1]},"metrics":["peak_grf"]}' >"$tmp/b1.json"
expect 2 "unknown parameter 'hieght'.*no option --hieght" -- sweep "$tmp/b1.json"
printf '{"command":"drop","parameters":{"height":[]},"metrics":["peak_grf"]}' >"$tmp/b2.json"
expect 2 "parameters.height: the list of values is empty" -- sweep "$tmp/b2.json"
printf '{"command":"drop","parameters":{"height":{"range":[0.2,0.1]}},"design":{"latin_hypercube":{"samples":3}},"metrics":["peak_grf"]}' >"$tmp/b3.json"
expect 2 "empty range" -- sweep "$tmp/b3.json"
printf '{"command":"drop","args":["--t-max","0.05"],"parameters":{"height":[0.1]},"metrics":["peak_grfx"]}' >"$tmp/b4.json"
expect 2 "unknown metric 'peak_grfx'" -- sweep "$tmp/b4.json"
printf '{"command":"drop","parameters":{"height":[0.1]},"metrics":["peak_grf"],"jobs":3}' >"$tmp/b5.json"
expect 2 "unknown key 'jobs'" -- sweep "$tmp/b5.json"
printf '{"command":"drop",' >"$tmp/b6.json"
expect 2 "b6.json:1: not valid JSON" -- sweep "$tmp/b6.json"
printf '{"command":"drop","parameters":{"height":[0.1,"10cm",0.1]},"metrics":["peak_grf"]}' >"$tmp/b7.json"
expect 2 "parameters.height: the value '0.1' is listed twice" -- sweep "$tmp/b7.json"
expect 2 "no SPEC" -- sweep
expect 2 "is a directory" -- sweep "$tmp"
finish sweep
