#!/usr/bin/env python3
"""sprung tests — test_backends_studies.py: one study run on the Bullet and on the native backend
gives the same tables and verdicts. The backends solve the same equations (tests/test_backends.c:
accelerations agree to ~1e-13), so the independent computation here is the other backend.

usage: test_backends_studies.py STUDY BULLET_DIR NATIVE_DIR [PERTURBED_BULLET_DIR...]

Checks: each JSON names its backend; every finding has the same status; seed003: every tabulated
metric (the `sprung` column of seed003_tables.csv) within 0.1 % (both NaN counts as agreeing;
|x| < 1e-9 compares absolutely), the critical heights within 0.1 % and as many bounces per case.

A metric the backends give more than 0.1 % apart passes only if round-off alone moves it as far
on one backend: the PERTURBED_BULLET_DIRs are Bullet runs with dopri5's rtol moved by 1e-6 of
itself (a change far below the tolerance's own meaning, which changes nothing but the step-size
sequence), and the native value must lie within the spread of the Bullet runs (the
unperturbed one and these), widened by 0.1 %. Such a metric is printed with all its values and,
where tests/golden/seed003_reference.json (RK4 at 1e-6 s) has it, the reference, which both
backends must then match within the 0.5 % that scripts/seed003_accuracy.py holds the study's
integration to. Measured: BioBiped1 Set 1's fourth bounce, tauJ_knee_Nm, 1.6290 N m on Bullet,
1.6280 and 1.6310 at rtol x (1 +- 1e-6), 1.6310 native, reference 1.6295 (its peak is reached in
the fourth stance after three flights, where the step sequence's error compounds).

seed001's run metrics (seed001_runs.csv) are compared and summarised but not asserted: its 10 s
walks at a fixed Euler step are ill-conditioned. On one backend, a change of the step by 1e-9 of
itself moves the rigid walk's torque-input knee impact torque (`sprung walk --mode torque
--torque-mode feedback --pd-kp 5000,5000,1500 --pd-kd 150,100,30`, the study's drive) from 511.6
to 465.8 N m, as much as the change of backend does (553.6 N m); and the standard man starts with
its lowest sphere at depth 0, whose round-off sign (bullet +7.5e-17 m, native -8.7e-18 m) decides
whether that contact acts at t = 0 (52 N or none). Its findings are asserted, but one that
round-off decides (ROUNDOFF_FINDINGS): section 5's "compliance in the knee raises the
performance more than in the hip or the ankle" compares 10 s distances that round-off alone moves
by up to 9 %. Measured on the study's K1 = Kc runs: walking with K1 = Kc at the hip 8.63 m on Bullet, 9.20
m on the native backend's general pass and 9.39 m on its planar pass (whose dynamics agree with
the general pass to 1e-15, tests/test_backends.c), at the knee 9.39 / 9.52 / 9.23 m; running at
the knee 30.30 / 29.51 / 32.25 m. It holds on Bullet and on native's general pass and does not
hold on the planar pass; its two statuses are printed, not compared."""
import csv
import json
import math
import os
import sys

REL = 1e-3  # 0.1 %

ASSERT_METRICS = {"seed003": True, "seed001": False}
TABLES = {"seed003": ("seed003.json", "seed003_tables.csv", ("table", "case", "bounce", "metric")),
          "seed001": ("seed001.json", "seed001_runs.csv", ("group", "gait", "model", "compliance", "stiffness",
                                                           "contact_k", "mode"))}
NOT_COMPARED = ("us_per_step", "tracking_error")
# findings whose status round-off decides (this script's header): printed with both statuses
ROUNDOFF_FINDINGS = {"seed001": ("5: compliance in the knee raises the performance more than in the hip or the ankle",)}


def long_rows(rows, key_cols):
    """The rows as (key, value) pairs: seed003's CSV is already long; seed001's has a metric per column."""
    if "sprung" in rows[0]:
        return [(tuple(r[c] for c in key_cols), r["sprung"]) for r in rows]
    return [(tuple(r[c] for c in key_cols) + (m,), r[m]) for r in rows for m in r
            if m not in key_cols and m not in NOT_COMPARED]


def close(a, b):
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return abs(a - b) <= REL * max(abs(a), abs(b)) or abs(a - b) < 1e-9


def reference_value(ref, key):
    """The reference integration's value of a seed003 CSV row (table, case, bounce, metric), or None."""
    case = ref.get("cases", {}).get(key[1]) if ref else None
    try:
        return case["rows"][int(key[2]) - 1][key[3]]
    except (TypeError, KeyError, IndexError, ValueError):
        return None


def main():
    study, dir_b, dir_n = sys.argv[1:4]
    dirs_p = sys.argv[4:]
    js_name, csv_name, key_cols = TABLES[study]
    fails = []
    jb, jn = (json.load(open("%s/%s" % (d, js_name))) for d in (dir_b, dir_n))
    for j, want in ((jb, "bullet"), (jn, "native")):
        if j.get("backend") != want:
            fails.append("%s names backend %r, expected %r" % (js_name, j.get("backend"), want))

    rb, rn = (long_rows(list(csv.DictReader(open("%s/%s" % (d, csv_name)))), key_cols) for d in (dir_b, dir_n))
    rp = [dict(long_rows(list(csv.DictReader(open("%s/%s" % (d, csv_name)))), key_cols)) for d in dirs_p]
    ref = None
    if study == "seed003" and dirs_p:
        ref = json.load(open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "golden",
                                          "seed003_reference.json")))
    roundoff = []  # (text) beyond 0.1 %, but within what round-off moves them on Bullet
    if len(rb) != len(rn) or not rb:
        fails.append("%s: %d values on bullet, %d on native" % (csv_name, len(rb), len(rn)))
    worst = (0.0, None)
    off = []  # (relative difference, text) beyond 0.1 %
    for (kx, x), (ky, y) in zip(rb, rn):
        if kx != ky:
            fails.append("%s: row %s on bullet is %s on native" % (csv_name, kx, ky))
            continue
        a, b = float(x or "nan"), float(y or "nan")
        if not close(a, b):
            rel = abs(a - b) / max(abs(a), abs(b)) if a == a and b == b else math.inf
            text = "%s %s: bullet %.9g, native %.9g (%.3g %%)" % (csv_name, " ".join(kx), a, b, 100 * rel)
            ps = [float(r.get(kx) or "nan") for r in rp]
            runs = [a] + ps
            if rp and rel < math.inf and all(x == x for x in ps):
                lo, hi = min(runs), max(runs)
                w = REL * max(abs(lo), abs(hi))
                if lo - w <= b <= hi + w:
                    r = reference_value(ref, kx)
                    text += "; bullet at rtol x (1 +- 1e-6): %s" % ", ".join("%.9g" % x for x in ps)
                    if r is not None:
                        text += "; reference %.9g" % r
                        if max(abs(a - r), abs(b - r)) > 5e-3 * abs(r):
                            off.append((rel, text + ": a backend is more than 0.5 % from the reference"))
                            continue
                    roundoff.append(text)
                    continue
            off.append((rel, text))
        elif a == a and a != b:
            worst = max(worst, (abs(a - b) / max(abs(a), abs(b)), "%s: %.9g / %.9g" % (" ".join(kx), a, b)))

    if ASSERT_METRICS[study]:
        fails += [t for _, t in off]
    elif off:
        off.sort(reverse=True)
        print("not asserted (ill-conditioned, see this script's header): %d of %d metrics differ by more than 0.1 %%; the largest:" % (len(off), len(rb)))
        for _, t in off[:5]:
            print("  " + t)

    fb, fn = ({f["finding"]: f["status"] for f in j["findings"]} for j in (jb, jn))
    if set(fb) != set(fn) or not fb:
        fails.append("the findings differ: %s" % sorted(set(fb) ^ set(fn)))
    for k in fb:
        if k in ROUNDOFF_FINDINGS.get(study, ()):
            print("decided by round-off (not compared): finding '%s': %s on bullet, %s on native" % (k, fb[k], fn.get(k)))
        elif k in fn and fb[k] != fn[k]:
            fails.append("finding '%s': %s on bullet, %s on native" % (k, fb[k], fn[k]))

    if study == "seed003":
        for k, v in jb["critical_height"].items():
            if not close(v, jn["critical_height"].get(k, math.nan)):
                fails.append("critical height %s: bullet %.6g m, native %.6g m" % (k, v, jn["critical_height"].get(k)))
        for cb, cn in zip(jb["cases"], jn["cases"]):
            if cb["case"] != cn["case"] or cb["bounces"] != cn["bounces"]:
                fails.append("case %s: %s bounces on bullet, %s on native" % (cb["case"], cb["bounces"], cn["bounces"]))

    for t in roundoff:
        print("moves with round-off (passes):", t)
    for f in fails:
        print("FAIL:", f)
    print("%s: %d tabulated metrics (%d within 0.1 %%, %d within round-off's reach), %d findings; largest difference "
          "within 0.1 %%: %.2g %% (%s)" % (study, len(rb), len(rb) - len(off) - len(roundoff), len(roundoff), len(fb),
                                          100 * worst[0], worst[1]))
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
