#!/bin/sh
# `sprung sweep`: a 12-point sweep on threads and under `mpirun -n 2` gives the same database,
# row for row and metric for metric, as the 12 single commands; a sweep killed midway and run
# again completes with no duplicates; a failing point is recorded and the sweep goes on; bad
# specs are clear errors; `sim` sweeps; the studies resume from their database. The sweeps run
# a cheap model (the double pendulum of examples/urdf, a second of RK4) and the study a short
# one (`study seed001` with 50 ms runs), so the whole script takes seconds of CPU time.
#   usage: cli_sweep_test.sh SPRUNG [MPI_DRIVER_BUILT:ON|OFF]
set -u
bin=$1
have_mpi=${2:-OFF}
. "$(dirname "$0")/cli_lib.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
urdf=$(cd "$(dirname "$0")/../examples/urdf" && pwd)/double_pendulum.urdf

# 12 points: 4 initial angles x 3 time steps of the double pendulum, 1 s each (10,000 to 40,000
# RK4 steps: long enough for a sweep on one thread to be killed midway)
cat >"$tmp/grid.json" <<J
{"command": "sim", "args": ["$urdf", "--duration", "1"],
 "parameters": {"set": ["shoulder.q=0.1", "shoulder.q=0.2", "shoulder.q=0.3", "shoulder.q=0.4"],
                "dt": [1e-4, 5e-5, 2.5e-5]},
 "metrics": ["steps", "q.shoulder", "qd.elbow", "energy.total", "max_residual_rel"],
 "database": "threads.db"}
J
expect 0 "12 points, 12 run now" -- sweep "$tmp/grid.json" --jobs 2

# the rows against the single commands (the same text but the wall time, so the same bits)
python3 - "$bin" "$tmp/threads.db" "$urdf" <<'P' && echo "ok: sweep rows equal the single runs" || { echo "FAIL: sweep rows vs single runs"; fails=$((fails+1)); }
import json, sqlite3, subprocess, sys
exe, db, urdf = sys.argv[1:4]
rows = sqlite3.connect(db).execute("select point, p_set, p_dt, m_steps, m_q_shoulder, m_max_residual_rel, json, status from runs order by point").fetchall()
assert len(rows) == 12, len(rows)
assert len({(st, dt) for _, st, dt, *_ in rows}) == 12
for point, st, dt, steps, q, rel, js, status in rows:
    assert status == "ok", (point, status)
    single = json.loads(subprocess.run([exe, "sim", urdf, "--duration", "1", "--set", st, "--dt", repr(dt), "--json"],
                                       capture_output=True, text=True, check=True).stdout)
    row = json.loads(js)
    del single["wall_s"], row["wall_s"]  # the only field that is not the simulation's
    assert single == row, (point, single, row)
    assert row["q"]["shoulder"] == q and steps == round(1 / dt), (point, steps)
    # a frictionless pendulum keeps its energy (closed form: E = E(0)); RK4's ledger error is far below 1e-8
    assert rel < 1e-8, (point, rel)
P

# the database's rows, the wall times aside (the JSON's wall_s and the column)
cat >"$tmp/rows.py" <<'P'
import json, sqlite3
def rows(db):
    out = []
    q = "select point, key, p_set, p_dt, m_steps, m_q_shoulder, m_qd_elbow, m_energy_total, m_max_residual_rel, status, json from runs order by point"
    for r in sqlite3.connect(db).execute(q).fetchall():
        js = json.loads(r[-1])
        del js["wall_s"]
        out.append(r[:-1] + (js,))
    return out
P

# killed midway (after a few rows), then rerun: complete, no duplicates, same rows
sed 's/threads.db/killed.db/' "$tmp/grid.json" >"$tmp/killed.json"
"$bin" sweep "$tmp/killed.json" --jobs 1 >/dev/null 2>&1 &
pid=$!
for i in $(seq 1 400); do
  n=$(python3 -c 'import sqlite3,sys
try: print(sqlite3.connect(sys.argv[1]).execute("select count(*) from runs").fetchone()[0])
except Exception: print(0)' "$tmp/killed.db")
  [ "$n" -ge 3 ] && break
  sleep 0.02
done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
if [ "$n" -ge 3 ] && [ "$n" -lt 12 ]; then echo "ok: sweep killed after $n of 12 rows"; else
  echo "FAIL: the sweep was not killed midway ($n rows)"; fails=$((fails+1)); fi
expect 0 "already recorded" -- sweep "$tmp/killed.json" --jobs 2
python3 - "$tmp/threads.db" "$tmp/killed.db" "$tmp" <<'P' && echo "ok: killed sweep resumed, no duplicates" || { echo "FAIL: resumed sweep"; fails=$((fails+1)); }
import sys
sys.path.insert(0, sys.argv[3])
from rows import rows
a, b = rows(sys.argv[1]), rows(sys.argv[2])
assert len(b) == 12 and len({r[1] for r in b}) == 12, len(b)
assert a == b
P

# under Open MPI: rank 0 hands out points and writes, rank 1 runs them too
if [ "$have_mpi" = ON ] && command -v mpirun >/dev/null 2>&1; then
  sed 's/threads.db/mpi.db/' "$tmp/grid.json" >"$tmp/mpi.json"
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 \
    mpirun -n 2 --oversubscribe "$bin" sweep "$tmp/mpi.json" >"$tmp/mpi.log" 2>&1
  rc=$?
  if [ $rc -eq 0 ] && grep -q "12 points on 2 ranks, 12 run now" "$tmp/mpi.log"; then echo "ok: mpirun -n 2"; else
    echo "FAIL: mpirun -n 2 (exit $rc)"; cat "$tmp/mpi.log"; fails=$((fails+1)); fi
  python3 - "$tmp/threads.db" "$tmp/mpi.db" "$tmp" <<'P' && echo "ok: MPI database equals the threads' database" || { echo "FAIL: MPI vs threads"; fails=$((fails+1)); }
import sys
sys.path.insert(0, sys.argv[3])
from rows import rows
a, b = rows(sys.argv[1]), rows(sys.argv[2])
assert len(a) == 12 and a == b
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

# the studies run through the same engine: study seed001 (runs of 50 ms, no contact-stiffness
# runs, to keep it short) killed midway, then rerun, gives the tables of an uninterrupted run; a
# third run reads every run back from DIR/runs.db and simulates nothing; the tables are what it
# read. The runs' wall times (seed001.json's wall_seconds, the runs table's us_per_step) are the
# only values that differ between runs of the same study: they are left out of the comparisons.
s1="study seed001 --duration 0.05 --no-contact"
cat >"$tmp/same.py" <<'P'
import csv, io, json, sys
def table(d):
    rows = list(csv.reader(open(f"{d}/seed001_runs.csv")))
    i = rows[0].index("us_per_step")
    return [r[:i] + r[i + 1:] for r in rows]
def doc(d):
    js = json.load(open(f"{d}/seed001.json"))
    del js["wall_seconds"]
    return js
def same(a, b):
    assert table(a) == table(b), "seed001_runs.csv"
    assert doc(a) == doc(b), "seed001.json"
    for f in ("fig7_com_speed.svg", "fig8_torque_input.svg", "fig9_model_I_II.svg", "fig10_running_knee.svg",
              "peaks_torque_walk.svg", "peaks_power_run.svg"):
        assert open(f"{a}/{f}").read() == open(f"{b}/{f}").read(), f
if __name__ == "__main__":
    same(sys.argv[1], sys.argv[2])
P
"$bin" $s1 --jobs 2 --out "$tmp/s1full" >"$tmp/s1full.log" 2>&1 || { echo "FAIL: study seed001"; cat "$tmp/s1full.log"; fails=$((fails+1)); }
nruns=$(python3 -c 'import sqlite3,sys; print(sqlite3.connect(sys.argv[1]).execute("select count(*) from runs").fetchone()[0])' "$tmp/s1full/runs.db")
"$bin" $s1 --jobs 1 --out "$tmp/s1" >/dev/null 2>&1 &
pid=$!
n=0
for i in $(seq 1 400); do
  n=$(python3 -c 'import sqlite3,sys
try: print(sqlite3.connect(sys.argv[1]).execute("select count(*) from runs").fetchone()[0])
except Exception: print(0)' "$tmp/s1/runs.db")
  [ "$n" -ge 2 ] && break
  sleep 0.02
done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
if [ "$n" -ge 2 ] && [ "$n" -lt "$nruns" ]; then echo "ok: study seed001 killed after $n of $nruns runs"; else
  echo "FAIL: study seed001 was not killed midway ($n of $nruns runs)"; fails=$((fails+1)); fi
expect 0 "[0-9]* run now, [1-9][0-9]* from the database" -- $s1 --jobs 2 --out "$tmp/s1"
expect 0 " 0 run now, $nruns from the database" -- $s1 --jobs 2 --out "$tmp/s1"
python3 - "$tmp/s1full" "$tmp/s1" "$nruns" "$tmp" <<'P' && echo "ok: resumed study: same tables and figures, $nruns rows, no duplicates" || { echo "FAIL: resumed study"; fails=$((fails+1)); }
import sqlite3, sys
sys.path.insert(0, sys.argv[4])
from same import same
a, b, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
same(a, b)
rows = sqlite3.connect(f"{b}/runs.db").execute("select key, status from runs").fetchall()
assert len(rows) == n and len({k for k, _ in rows}) == n and all(s == "ok" for _, s in rows), rows
P
# the tables come from the database: change one recorded value, the table shows it
python3 - "$tmp/s1/runs.db" <<'P'
import json, sqlite3, sys
c = sqlite3.connect(sys.argv[1])
key, js = c.execute("select key, json from runs where point = 0").fetchone()
d = json.loads(js)
d["motion"]["distance"] = 0.4321
c.execute("update runs set json = ? where key = ?", (json.dumps(d), key))
c.commit()
P
expect 0 " 0 run now" -- $s1 --jobs 2 --out "$tmp/s1"
python3 - "$tmp/s1" <<'P' && echo "ok: study tables read back from runs.db" || { echo "FAIL: study tables not from the database"; fails=$((fails+1)); }
import csv, sys
rows = list(csv.DictReader(open(f"{sys.argv[1]}/seed001_runs.csv")))
r = rows[0]
assert (r["group"], r["gait"], r["model"], r["compliance"], r["mode"]) == ("cross", "walk", "I", "none", "motion"), r
assert r["distance"] == "0.4321", r["distance"]
assert sum(x["distance"] == "0.4321" for x in rows) == 1
P
expect 0 "$nruns run now, 0 from the database" -- $s1 --jobs 2 --fresh --out "$tmp/s1"
python3 "$tmp/same.py" "$tmp/s1full" "$tmp/s1" && echo "ok: --fresh runs everything again" ||
  { echo "FAIL: --fresh"; fails=$((fails+1)); }
# records made by another build of sprung (a different signature) are not read back: run again
python3 - "$tmp/s1/runs.db" <<'P'
import sqlite3, sys
c = sqlite3.connect(sys.argv[1])
c.execute("update sweep set value = 'command=study seed001 model=0123456789abcdef' where key = 'signature'")
c.commit()
P
out=$("$bin" $s1 --jobs 2 --out "$tmp/s1" 2>&1)
printf '%s' "$out" | grep -q "recorded by another build" && printf '%s' "$out" | grep -q "$nruns run now, 0 from the database" &&
  echo "ok: study seed001 notices another build's database" || { echo "FAIL: another build's database read back"; fails=$((fails+1)); }
python3 "$tmp/same.py" "$tmp/s1full" "$tmp/s1" && echo "ok: another build's records run again" ||
  { echo "FAIL: another build's records"; fails=$((fails+1)); }

# bad specs: clear errors, exit 2
printf '{"command":"drop","parameters":{"hieght":[0.1]},"metrics":["peak_grf"]}' >"$tmp/b1.json"
expect 2 "unknown parameter 'hieght'.*no option --hieght" -- sweep "$tmp/b1.json"
printf '{"command":"drop","parameters":{"height":[]},"metrics":["peak_grf"]}' >"$tmp/b2.json"
expect 2 "parameters.height: the list of values is empty" -- sweep "$tmp/b2.json"
printf '{"command":"drop","parameters":{"height":{"range":[0.2,0.1]}},"design":{"latin_hypercube":{"samples":3}},"metrics":["peak_grf"]}' >"$tmp/b3.json"
expect 2 "empty range" -- sweep "$tmp/b3.json"
printf '{"command":"drop","args":["--t-max","0.3"],"parameters":{"height":[0.1]},"metrics":["peak_grfx"]}' >"$tmp/b4.json"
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
