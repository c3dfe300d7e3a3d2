#!/usr/bin/python3
"""docs_numbers.py: the study numbers quoted in docs/guide/studies.md, docs/guide/robots.md (and any
other page under docs/ or README.md that marks one), generated from the studies' JSON.

  docs_numbers.py update ROOT FILE...   rewrite every marked number from ROOT/seedNNN/seedNNN.json
  docs_numbers.py check ROOT FILE...    exit 1 if a marked number differs from a fresh run's
  docs_numbers.py list                  the keys and what each one is

ROOT holds one folder per study, as `sprung study seedNNN --out ROOT/seedNNN` writes them; a
study whose folder is missing is skipped (and said so), so the quick studies (000, 002, 003) can
be checked on every build and seed 001 (minutes) when its output is there.

A marked number is `<!--n KEY-->VALUE<!--/n-->`: invisible in rendered Markdown and small, so a
sentence around it can be edited (and merged) freely. KEYS below say where each value comes
from; a new number in the docs is one more key.
"""
import csv
import json
import os
import re
import statistics
import sys

MARK = re.compile(r"<!--n ([A-Za-z0-9_.:+-]+)-->(.*?)<!--/n-->", re.S)


def case(d, label):
    return next(c for c in d["cases"] if c["case"] == label)


def metric(d, label, name, bounce=1):
    return case(d, label)["rows"][bounce - 1][name]["sprung"]


def finding(d, prefix):
    return next(f for f in d["findings"] if f["finding"].startswith(prefix))


def errors(d, table=None, basis=None):
    """median and worst |sprung - paper| / paper (%) of the published numbers, from the cases"""
    e = []
    for c in d["cases"]:
        if table and c["table"] != table:
            continue
        for r in c["rows"]:
            for k, v in r.items():
                if not isinstance(v, dict) or v.get("paper") is None or v.get("sprung") is None:
                    continue
                if basis and v["basis"] != basis:
                    continue
                e.append(100 * abs(v["sprung"] - v["paper"]) / abs(v["paper"]))
    return e


def counted(d, basis=None):
    """numbers with a published value (those sprung lacks included)"""
    return sum(1 for c in d["cases"] for r in c["rows"] for v in r.values()
               if isinstance(v, dict) and v.get("paper") is not None and (basis is None or v["basis"] == basis))


def runs_csv(root, **sel):
    with open(os.path.join(root, "seed001", "seed001_runs.csv")) as f:
        for r in csv.DictReader(f):
            if all(r[k] == v for k, v in sel.items()):
                return r
    raise KeyError(sel)


def pct(a, b):
    return 100 * (a - b) / b


def of(pair):
    return "%d of %d" % tuple(pair)


# key: (study, value from (the study's JSON, ROOT), format, what it is)
KEYS = {
    # seed 003
    "s3.findings": ("seed003", lambda d, r: d["finding_counts"]["total"], "d", "number of findings"),
    "s3.holds": ("seed003", lambda d, r: d["finding_counts"]["holds"], "d", "findings that hold"),
    "s3.fails": ("seed003", lambda d, r: d["finding_counts"]["does_not_hold"], "d", "findings that do not hold"),
    "s3.undet": ("seed003", lambda d, r: d["finding_counts"]["cannot_determine"], "d", "findings undetermined"),
    "s3.fitted_findings": ("seed003", lambda d, r: sum(d["finding_counts"]["fitted"].values()), "d", "fitted findings"),
    "s3.numbers": ("seed003", lambda d, r: counted(d), "d", "published numbers in Tables II-IV"),
    "s3.n_fitted": ("seed003", lambda d, r: counted(d, "fitted"), "d", "of them entered a fit"),
    "s3.n_predicted": ("seed003", lambda d, r: counted(d, "predicted"), "d", "of them predicted"),
    "s3.err_fitted": ("seed003", lambda d, r: statistics.median(errors(d, basis="fitted")), ".1f",
                      "median error of the fitted numbers, %"),
    "s3.err_fitted_II": ("seed003", lambda d, r: statistics.median(errors(d, "II", "fitted")), ".1f",
                         "median error of Table II's fitted numbers, %"),
    "s3.err_predicted": ("seed003", lambda d, r: statistics.median(errors(d, basis="predicted")), ".0f",
                         "median error of the predicted numbers, %"),
    "s3.err_predicted_II": ("seed003", lambda d, r: statistics.median(errors(d, "II", "predicted")), ".0f", "Table II"),
    "s3.err_predicted_III": ("seed003", lambda d, r: statistics.median(errors(d, "III", "predicted")), ".0f", "Table III"),
    "s3.err_predicted_IV": ("seed003", lambda d, r: statistics.median(errors(d, "IV", "predicted")), ".0f", "Table IV"),
    "s3.stiff_ankle_5": ("seed003", lambda d, r: metric(d, "stiff 0.05 m", "tauM_ankle_Nm"), ".1f",
                         "stiff ankle gearbox peak at 5 cm, N m"),
    "s3.crit_stiff": ("seed003", lambda d, r: d["critical_height"]["stiff"], ".3f", "critical height, stiff, m"),
    "s3.crit_bsea": ("seed003", lambda d, r: d["critical_height"]["bsea"], ".3f", "critical height, b-SEA, m"),
    "s3.crit_bb1": ("seed003", lambda d, r: d["critical_height"]["biobiped1"], ".3f", "critical height, BioBiped1, m"),
    "s3.crit_bb1_losses": ("seed003", lambda d, r: d["critical_height"]["biobiped1_losses_on"], ".3f",
                           "critical height, BioBiped1 with the losses on, m"),
    "s3.lever_knee": ("seed003", lambda d, r: d["lever_arms_mm"][2]["knee"], ".1f", "knee lever at 15 cm, mm"),
    "s3.lever_hip": ("seed003", lambda d, r: d["lever_arms_mm"][2]["hip"], ".1f", "hip lever at 15 cm, mm"),
    "s3.bounces_bsea1": ("seed003", lambda d, r: case(d, "b-SEA 1 x 87")["bounces"], "d", "b-SEA 1 x 87 bounces"),
    "s3.bounces_set1": ("seed003", lambda d, r: case(d, "BioBiped1 Set 1")["bounces"], "d", "Set 1 bounces, lossless"),
    "s3.bounces_set2": ("seed003", lambda d, r: case(d, "BioBiped1 Set 2")["bounces"], "d", "Set 2 bounces, lossless"),
    # seed 000
    "s0.findings": ("seed000", lambda d, r: d["finding_counts"]["total"], "d", "number of findings"),
    "s0.holds": ("seed000", lambda d, r: d["finding_counts"]["holds"], "d", "findings that hold"),
    "s0.fails": ("seed000", lambda d, r: d["finding_counts"]["does_not_hold"], "d", "findings that do not hold"),
    "s0.undet": ("seed000", lambda d, r: d["finding_counts"]["cannot_determine"], "d", "findings undetermined"),
    # seed 002
    "s2.findings": ("seed002", lambda d, r: d["finding_counts"]["total"], "d", "number of findings"),
    "s2.holds": ("seed002", lambda d, r: d["finding_counts"]["holds"], "d", "findings that hold"),
    "s2.fails": ("seed002", lambda d, r: d["finding_counts"]["does_not_hold"], "d", "findings that do not hold"),
    "s2.undet": ("seed002", lambda d, r: d["finding_counts"]["cannot_determine"], "d", "findings undetermined"),
    # seed 001
    "s1.findings": ("seed001", lambda d, r: d["finding_counts"]["total"], "d", "number of findings"),
    "s1.holds": ("seed001", lambda d, r: d["finding_counts"]["holds"], "d", "findings that hold"),
    "s1.fails": ("seed001", lambda d, r: d["finding_counts"]["does_not_hold"], "d", "findings that do not hold"),
    "s1.undet": ("seed001", lambda d, r: d["finding_counts"]["cannot_determine"], "d", "findings undetermined"),
    "s1.walk_speed": ("seed001", lambda d, r: d["seed_values"][0]["sprung"], ".3f", "walking Ka motion input, m/s"),
    "s1.torque_speed": ("seed001", lambda d, r: d["seed_values"][1]["sprung"], ".3f", "walking Ka torque input, m/s"),
}
for name in ("others-mean", "others-sum", "all-sum", "own", "grf", "work"):
    for part in ("seed_cases", "all"):
        KEYS["s1.knee_best.%s.%s" % (name, part)] = (
            "seed001", lambda d, r, n=name, p=part: of(d["knee_best"][n][p]), "s",
            "4.2: knee best in n of the cases, reading %s (%s)" % (name, part))
for k in ("Kc", "Kd", "Ke"):
    for group in ("cross", "mount"):
        KEYS["s1.run_%s.%s" % (group, k)] = (
            "seed001", lambda d, r, g=group, s=k: float(runs_csv(r, group=g, gait="run", model="I", compliance="knee",
                                                                 stiffness=s, mode="motion", contact_k="100000")["distance"]),
            ".2f", "running, Model I, knee %s (%s), distance in 10 s, m" % (k, group))
for a, b in (("Kc", "Kd"), ("Kd", "Ke")):
    KEYS["s1.run_mount_change.%s_%s" % (a, b)] = (
        "seed001", lambda d, r, a=a, b=b: pct(KEYS["s1.run_mount.%s" % b][1](d, r), KEYS["s1.run_mount.%s" % a][1](d, r)),
        "+.1f", "running mount distance change %s -> %s, %%" % (a, b))


def value(key, root, cache):
    study, get, fmt, _ = KEYS[key]
    if study not in cache:
        path = os.path.join(root, study, study + ".json")
        cache[study] = json.load(open(path)) if os.path.exists(path) else None
    if cache[study] is None:
        return None
    v = get(cache[study], root)
    return format(v, fmt).replace("-", "\u2212") if fmt[-1] in "df" and isinstance(v, (int, float)) and v < 0 \
        else format(v, fmt)


def main(argv):
    if len(argv) >= 2 and argv[1] == "list":
        for k, (s, _, f, what) in KEYS.items():
            print("%-34s %-8s %s" % (k, s, what))
        return 0
    if len(argv) < 4 or argv[1] not in ("update", "check"):
        print(__doc__, file=sys.stderr)
        return 2
    mode, root, files = argv[1], argv[2], argv[3:]
    cache, bad, skipped, seen = {}, 0, set(), 0
    for path in files:
        text = open(path).read()

        def repl(m):
            nonlocal bad, seen
            key, old = m.group(1), m.group(2)
            if key not in KEYS:
                print("%s: unknown key %s" % (path, key))
                bad += 1
                return m.group(0)
            new = value(key, root, cache)
            if new is None:
                skipped.add(KEYS[key][0])
                return m.group(0)
            seen += 1
            if new != old:
                if mode == "check":
                    print("%s: %s is %s in the text, %s in a fresh run" % (path, key, old, new))
                    bad += 1
                return "<!--n %s-->%s<!--/n-->" % (key, new)
            return m.group(0)

        out = MARK.sub(repl, text)
        if mode == "update" and out != text:
            open(path, "w").write(out)
    for s in sorted(skipped):
        print("skipped (no %s/%s/%s.json): its numbers were not checked" % (root, s, s))
    print("%d marked numbers %s, %d differ" % (seen, "checked" if mode == "check" else "updated", bad))
    return 1 if mode == "check" and bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
