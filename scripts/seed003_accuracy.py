#!/usr/bin/python3
"""seed003_accuracy.py: seed 003's metrics from one integration against a reference.

  seed003_accuracy.py reference STUDY_DIR OUT.json --made-by TEXT
      store the metrics of `sprung study seed003` (its STUDY_DIR/seed003.json) as a reference
  seed003_accuracy.py reference-drops STUDY_DIR OUT.json SPRUNG CASE... --made-by TEXT
      a reference of the named cases only (their parameters from STUDY_DIR/seed003.json), each by
      `SPRUNG drop --integrator rk4 --dt 1e-6 --json`: minutes instead of the whole study's hour
  seed003_accuracy.py compare REF.json STUDY_DIR [--tol 0.005] [--label NAME]
      print every metric of STUDY_DIR against REF.json with the relative difference; exit 1 if
      one differs by more than tol or a bounce count differs
  seed003_accuracy.py drops REF.json SPRUNG CASE... [--tol 0.005] [-- DROP_OPTIONS]
      run `SPRUNG drop --json` for the named cases (labels of Tables II-IV, e.g. "stiff 0.15 m")
      with sprung drop's defaults (or the options after --) and compare them with REF.json

The reference, tests/golden/seed003_reference.json, is made by `cmake --build build --target
regen-golden` with the other golden files (RK4 at 1e-6 s; see bench/README.md). Relative differences are |value - ref| / |ref|.
"""
import json
import math
import os
import subprocess
import sys

METRICS = ["energy_restitution_pct", "hopping_height_m", "ground_clearance_m", "duty_factor_pct", "flight_ms",
           "tauM_ankle_Nm", "tauM_knee_Nm", "tauM_hip_Nm", "tauJ_ankle_Nm", "tauJ_knee_Nm", "tauJ_hip_Nm",
           "grf_leg_N"]
SHORT = ["E-rest", "hop", "clear", "duty", "flight", "tMank", "tMkne", "tMhip", "tJank", "tJkne", "tJhip", "GRFleg"]


def study_metrics(study):
    """{case label: {"bounces": n, "rows": [{metric: value}], "drop": {...}}} and critical heights"""
    cases = {}
    for c in study["cases"]:
        rows = []
        for r in c["rows"]:
            if r["bounce"] > c["bounces"]:
                break
            rows.append({m: r[m]["sprung"] for m in METRICS if r[m]["sprung"] is not None})
        cases[c["case"]] = {"bounces": c["bounces"], "rows": rows, "drop": c.get("drop", {})}
    return cases, study.get("critical_height", {})


def drop_metrics(js, variant):
    rows = []
    for b in js["bounces"]:
        r = {"energy_restitution_pct": 100 * b["energy_restitution"], "hopping_height_m": b["hopping_height"],
             "ground_clearance_m": b["ground_clearance"], "duty_factor_pct": 100 * b["duty_factor"],
             "flight_ms": 1e3 * b["flight_time"], "grf_leg_N": b["peak_grf_leg"]}
        for g in ("ankle", "knee", "hip"):
            r["tauM_%s_Nm" % g] = b["tau_gearbox"][g]
            if variant != "stiff":  # the study gives no joint torques for the stiff robot
                r["tauJ_%s_Nm" % g] = b["tau_joint"][g]
        rows.append(r)
    return rows


def rel(v, ref):
    if v is None or ref is None:
        return math.nan
    return abs(v - ref) / abs(ref) if ref != 0 else (0.0 if v == 0 else math.inf)


def compare_case(label, ref, rows, nb, tol, out):
    """prints one case; returns the number of failures"""
    bad = 0
    if nb != ref["bounces"]:
        out.append("  %-16s bounces %d, reference %d: DIFFERENT" % (label, nb, ref["bounces"]))
        bad += 1
    for b in range(min(nb, ref["bounces"], len(rows), len(ref["rows"]))):  # the study lists at most 4
        cells = []
        for m, s in zip(METRICS, SHORT):
            if m not in ref["rows"][b]:
                continue
            d = rel(rows[b].get(m), ref["rows"][b][m])
            flag = "*" if not d <= tol else " "
            bad += flag == "*"
            cells.append("%s %7.3f%%%s" % (s, 100 * d, flag))
        out.append("  %-16s #%d %s" % (label, b + 1, " ".join(cells)))
    return bad


def cmd_reference(argv):
    study_dir, out_path = argv[0], argv[1]
    made_by = argv[argv.index("--made-by") + 1] if "--made-by" in argv else "unknown"
    with open(os.path.join(study_dir, "seed003.json")) as f:
        study = json.load(f)
    cases, crit = study_metrics(study)
    doc = {"what": "seed 003 metrics (Tables II-IV cases, critical heights) of a reference integration",
           "made_by": made_by, "cases": cases, "critical_height": crit}
    with open(out_path + ".tmp", "w") as f:
        json.dump(doc, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(out_path + ".tmp", out_path)
    print("wrote %s (%d cases)" % (out_path, len(cases)))
    return 0


def cmd_reference_drops(argv):
    made_by = opt(argv, "--made-by", "unknown")
    study_dir, out_path, sprung, labels = argv[0], argv[1], argv[2], argv[3:]
    with open(os.path.join(study_dir, "seed003.json")) as f:
        cases, _ = study_metrics(json.load(f))
    ref = {}
    for label in labels:
        d = cases[label]["drop"]
        cmd = [sprung, "drop", "--variant", d["variant"], "--height", repr(d["height"]), "--stiffness-scale",
               repr(d["stiffness_scale"]), "--tendon-set", str(d["tendon_set"]), "--json", "--integrator", "rk4",
               "--dt", "1e-6"]
        res = subprocess.run(cmd, capture_output=True, text=True)
        if res.returncode != 0:
            print("seed003_accuracy: %s failed: %s" % (" ".join(cmd), res.stderr), file=sys.stderr)
            return 2
        rows = drop_metrics(json.loads(res.stdout), d["variant"])
        ref[label] = {"bounces": len(rows), "rows": rows, "drop": d}
    doc = {"what": "seed 003 metrics of the named cases by RK4 at 1e-6 s (sprung drop)", "made_by": made_by,
           "cases": ref, "critical_height": {}}
    with open(out_path + ".tmp", "w") as f:
        json.dump(doc, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(out_path + ".tmp", out_path)
    print("wrote %s (%d cases)" % (out_path, len(ref)))
    return 0


def opt(argv, name, default):
    if name in argv:
        i = argv.index(name)
        v = argv[i + 1]
        del argv[i:i + 2]
        return v
    return default


def cmd_compare(argv):
    tol = float(opt(argv, "--tol", "0.005"))
    label = opt(argv, "--label", argv[1])
    with open(argv[0]) as f:
        ref = json.load(f)
    with open(os.path.join(argv[1], "seed003.json")) as f:
        cases, crit = study_metrics(json.load(f))
    out, bad = ["%s against the reference (%s); * : more than %.2g %%" % (label, ref["made_by"], 100 * tol)], 0
    for name, r in ref["cases"].items():
        c = cases.get(name)
        if c is None:
            out.append("  %-16s missing" % name)
            bad += 1
            continue
        bad += compare_case(name, r, c["rows"], c["bounces"], tol, out)
    for v, h in ref["critical_height"].items():
        d = rel(crit.get(v), h)
        bad += not d <= tol
        out.append("  critical height %-9s %.4f m, reference %.4f m: %.3f %%%s" %
                   (v, crit.get(v) or math.nan, h, 100 * d, "" if d <= tol else " *"))
    out.append("%d metric%s off by more than %.2g %%" % (bad, "" if bad == 1 else "s", 100 * tol))
    print("\n".join(out))
    return 1 if bad else 0


def cmd_drops(argv):
    tol = float(opt(argv, "--tol", "0.005"))
    extra = []
    if "--" in argv:
        i = argv.index("--")
        extra = argv[i + 1:]
        argv = argv[:i]
    with open(argv[0]) as f:
        ref = json.load(f)
    sprung, labels = argv[1], argv[2:]
    out, bad = [], 0
    for label in labels:
        r = ref["cases"].get(label)
        if r is None or not r.get("drop"):
            print("seed003_accuracy: no case '%s' with drop parameters in %s" % (label, argv[0]), file=sys.stderr)
            return 2
        d = r["drop"]
        cmd = [sprung, "drop", "--variant", d["variant"], "--height", repr(d["height"]), "--stiffness-scale",
               repr(d["stiffness_scale"]), "--tendon-set", str(d["tendon_set"]), "--json"] + extra
        res = subprocess.run(cmd, capture_output=True, text=True)
        if res.returncode != 0:
            print("seed003_accuracy: %s failed: %s" % (" ".join(cmd), res.stderr), file=sys.stderr)
            return 2
        js = json.loads(res.stdout)
        rows = drop_metrics(js, d["variant"])
        bad += compare_case(label, r, rows, len(rows), tol, out)
    print("\n".join(out))
    print("%d metric%s off by more than %.2g %%" % (bad, "" if bad == 1 else "s", 100 * tol))
    return 1 if bad else 0


def main():
    cmds = {"reference": cmd_reference, "reference-drops": cmd_reference_drops, "compare": cmd_compare,
            "drops": cmd_drops}
    if len(sys.argv) < 2 or sys.argv[1] not in cmds:
        print(__doc__, file=sys.stderr)
        return 2
    return cmds[sys.argv[1]](sys.argv[2:])


if __name__ == "__main__":
    sys.exit(main())
