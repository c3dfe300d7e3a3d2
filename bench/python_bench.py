#!/usr/bin/env python3
"""The Python package's cost against the C loop, in one process: data.step(1000) against
the same 1000 spr_step calls made by a C loop compiled into the module; the overhead of one
data.step() call; a NumPy PD controller computed in Python every step; reading data.q.
    PYTHONPATH=build/python python3 bench/python_bench.py MODEL.urdf [--json] [--reps N]"""
import json
import statistics
import sys
import time

import numpy as np

import sprung
from sprung._sprung import lib


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    reps = 7
    if "--reps" in sys.argv:
        reps = int(sys.argv[sys.argv.index("--reps") + 1])
        args = [a for a in args if a != str(reps)]
    path = args[0]
    m = sprung.load_urdf(path).compile()
    n = 1000
    rows = {"c_loop_us_per_step": [], "step_n_us_per_step": [], "step_1_us_per_call": [], "pd_loop_us_per_step": [],
            "read_q_ns": []}
    for _ in range(reps):
        d = m.data()
        d.step(200)  # warm
        t = lib.sprpy_time_c_loop(m._ptr(), d._ptr(), n)
        rows["c_loop_us_per_step"].append(1e6 * t / n)
        d.reset()
        d.step(200)
        t0 = time.perf_counter()
        d.step(n)
        rows["step_n_us_per_step"].append(1e6 * (time.perf_counter() - t0) / n)
        d.reset()
        d.step(200)
        t0 = time.perf_counter()
        for _ in range(n):
            d.step()
        rows["step_1_us_per_call"].append(1e6 * (time.perf_counter() - t0) / n)
        d.reset()
        j = m.joint(m.joint_names[-1])
        q, qd, tau = d.q, d.qd, d.qfrc_applied
        t0 = time.perf_counter()
        for _ in range(n):
            tau[j.dadr] = 40.0 * (-0.3 - q[j.qadr]) - 2.0 * qd[j.dadr]
            d.step()
        rows["pd_loop_us_per_step"].append(1e6 * (time.perf_counter() - t0) / n)
        t0 = time.perf_counter()
        for _ in range(100000):
            d.q
        rows["read_q_ns"].append(1e9 * (time.perf_counter() - t0) / 100000)
    med = {k: statistics.median(v) for k, v in rows.items()}
    c = med["c_loop_us_per_step"]
    out = {"model": path, "reps": reps, "steps": n, **{k: {"median": statistics.median(v), "min": min(v), "max": max(v)}
                                                         for k, v in rows.items()},
           "step_n_over_c": med["step_n_us_per_step"] / c, "overhead_per_call_us": med["step_1_us_per_call"] - c,
           "pd_overhead_per_step_us": med["pd_loop_us_per_step"] - c}
    if "--json" in sys.argv:
        print(json.dumps(out))
        return
    print("Python package on %s, %d steps, %d reps, median (min-max)" % (path, n, reps))
    for k in rows:
        v = out[k]
        print("  %-22s %.3f (%.3f-%.3f)" % (k, v["median"], v["min"], v["max"]))
    print("  data.step(1000) / C loop: %.3f; one data.step() call costs %.2f us over C; the Python PD adds %.2f us/step"
          % (out["step_n_over_c"], out["overhead_per_call_us"], out["pd_overhead_per_step_us"]))


if __name__ == "__main__":
    main()
