#!/usr/bin/env python3
"""YADE on the contacts of the paper's oedometric test at peak load (golden/yade/paper_peak.json)
against polyoracle's exact ones (golden/exact/paper_peak.json): the last section of
golden/yade/REPORT.md, and the checks of tests/yade_paper_peak.rs for a run under another heap
layout.

    python3 scripts/yade/peak_report.py [--exact PATH] [--yade PATH]   # print the section, then
                                                                      # the failed checks
    python3 scripts/yade/peak_report.py --verify NEW.json [--checked-in OLD.json]
                                        # checks only (scripts/yade/run --check, when NEW's bytes
                                        # differ from the checked-in file); exit 1 on a failure

Used by report.py (the section). The standard library, and polyoracle's Python package (python/,
with numpy) for the results file; the output depends only on the files.

The cases are those of golden/cases/paper_peak.json (ids `paper-peak-CATEGORY-NNN`), run by
scripts/yade/contact.py exactly as the contact golden cases: two fixed bodies, two steps, step 1
YADE's first evaluation of a new contact, step 2 the same configuration as an existing contact.
The quantities are report.py's (`metrics`): relative volume error abs(V_yade - V) / V, contact
point distance / min(V_A, V_B)^(1/3) (YADE's grain volumes), the angle between the normals as
lines where the orientations differ by YADE's convention (radians here), the relative normal
force error with the same orientation. Checked, with the bounds of tests/yade_paper_peak.rs
(golden/yade/tolerances.json, "paper_peak", with the measurements they rest on):
  - every case is an exact overlap of a known category, and YADE evaluated it (no crash);
  - step 2, per category: each of the four errors at most the category's bound, and no normal
    oriented against ours other than by YADE's convention;
  - step 1, per category: the median of each of the volume, point and angle errors at most the
    category's bound (the first evaluation is ill-conditioned: its worst cases are reported, not
    bounded);
  - no contact lost on step 2 (YADE had one on step 1), no ghost contact;
  - at most MAX_MISSED overlaps without a contact on step 1, and as many never established (no
    contact on either step); the test names the checked-in ones instead.
"""

import math
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402  (same directory)
import report  # noqa: E402  (same directory: the per-case metrics and the missing reasons)
import report_common  # noqa: E402  (same directory)
import tolerances  # noqa: E402  (same directory)

EXACT_FORMAT = "polyoracle-results/1"
YADE_FORMAT = "polyoracle-yade-contact/1"
PREFIX = "paper-peak-"
# The categories and bounds of tests/yade_paper_peak.rs, from golden/yade/tolerances.json
# ("paper_peak"; each about ten times the largest value over ten runs: the checked-in one and nine
# under other heap layouts; the file says what each rests on), keyed as METRICS below.
_BOUNDS = tolerances.members("paper_peak", "categories")
CATEGORIES = tuple(c for c, _ in _BOUNDS)
# Step 2, largest error allowed: relative volume, contact point / size, angle (rad), force.
STEP2_MAX = {c: {"vol": b["step2"]["volume"]["value"], "point": b["step2"]["point"]["value"],
                 "angle": b["step2"]["angle"]["value"], "force": b["step2"]["force"]["value"]}
             for c, b in _BOUNDS}
# Step 1, median error allowed: relative volume, contact point / size, angle (rad).
STEP1_MEDIAN = {c: {"vol": b["step1_median"]["volume"]["value"], "point": b["step1_median"]["point"]["value"],
                    "angle": b["step1_median"]["angle"]["value"]}
                for c, b in _BOUNDS}
# Overlaps without a YADE contact on step 1 (and never established), at most; measured 1 to 3
# over ten runs (tests/yade_paper_peak.rs).
MAX_MISSED = 8
METRICS = (("vol", "relative volume error"), ("point", "contact point / size"),
           ("angle", "normal angle (rad)"), ("force", "relative normal force error"))


_, load = common.report_io("peak_report.py", 2)


def category(cid):
    """CATEGORY of `paper-peak-CATEGORY-NNN`, or None."""
    if not cid.startswith(PREFIX):
        return None
    cat, _, num = cid[len(PREFIX):].rpartition("-")
    return cat if cat in CATEGORIES and num.isdigit() else None


def errors(ex, y, k):
    """The errors of YADE's step k (0-based) where it has a contact, and whether its normal is
    oriented against ours other than by its convention."""
    m = report.metrics(ex, y, k)
    # the normal (and with it the force) only where ours is a fitted plane and P_I has no face
    # in planes of both grains (report.py, tests/yade_contact.rs)
    compared = m["normal_ok"] and not m["coplanar"]
    e = {"vol": m["vol"], "point": m["point"],
         "angle": math.radians(m["line_angle"]) if compared else None,
         "force": m.get("force_line") if compared else None}
    return e, compared and m["flipped"] and not m["flip_explained"]


def median(vals):
    return common.quantile(sorted(vals), 0.5) if vals else None


def analyse(exact_path, yade_path):
    _, results = load(exact_path, EXACT_FORMAT, "results")
    ydoc, ycases = load(yade_path, YADE_FORMAT, "cases")
    exact = {r["id"]: r for r in results if r.get("op") == "contact"}
    bad = []
    ids = [c["id"] for c in ycases]
    if sorted(ids) != sorted(exact):
        bad.append("the YADE file and the exact file hold different cases (only in exact: %s; only in "
                   "YADE: %s)" % (sorted(set(exact) - set(ids))[:5], sorted(set(ids) - set(exact))[:5]))
    cats = {c: {"cases": [], "errors": [], "steps": [{"got": [], "missed": []} for _ in range(2)]}
            for c in CATEGORIES}
    missed1, never = [], []
    for y in ycases:
        cid = y["id"]
        ex = exact.get(cid)
        cat = category(cid)
        if ex is None:
            continue
        if cat is None:
            bad.append("%s: not a paper-peak-CATEGORY-NNN id of a known category" % cid)
            continue
        d = cats[cat]
        d["cases"].append(cid)
        if ex["status"] != "overlap":
            bad.append("%s: we find %s, not an overlap (YADE: contact on step 2 %s)"
                       % (cid, ex["status"], y["steps"][1]["active"]))
            continue
        if "yade_error" in y:
            d["errors"].append((cid, y["yade_error"]))
            bad.append("%s: YADE could not evaluate it: %s" % (cid, y["yade_error"]))
            continue
        for k in range(2):
            if y["steps"][k]["active"]:
                e, flip = errors(ex, y, k)
                d["steps"][k]["got"].append((cid, e))
                if k == 1 and flip:
                    bad.append("%s: step 2: normal oriented against ours, not by YADE's convention" % cid)
                continue
            reason = report.missing_reason(ex, y, k)
            d["steps"][k]["missed"].append((cid, reason))
            if k == 0:
                missed1.append(cid)
            elif reason is None:
                bad.append("%s: YADE had a contact on step 1 and none on step 2" % cid)
            elif reason.startswith("never established"):
                never.append(cid)
    for cat in CATEGORIES:
        got2 = cats[cat]["steps"][1]["got"]
        for key, name in METRICS:
            for cid, e in got2:
                if e[key] is not None and e[key] > STEP2_MAX[cat][key]:
                    bad.append("%s: step 2: %s %.3g (allowed %g for %s)" % (cid, name, e[key], STEP2_MAX[cat][key], cat))
        got1 = cats[cat]["steps"][0]["got"]
        for key, name in METRICS[:3]:
            med = median([e[key] for _, e in got1 if e[key] is not None])
            if med is not None and med > STEP1_MEDIAN[cat][key]:
                bad.append("%s: step 1: median %s %.3g (allowed %g)" % (cat, name, med, STEP1_MEDIAN[cat][key]))
    if len(missed1) > MAX_MISSED:
        bad.append("%d overlaps without a contact on step 1 (at most %d): %s" % (len(missed1), MAX_MISSED, ", ".join(missed1)))
    if len(never) > MAX_MISSED:
        bad.append("%d overlaps never established (at most %d): %s" % (len(never), MAX_MISSED, ", ".join(never)))
    return {"doc": ydoc, "exact": exact, "cats": cats, "missed1": missed1, "never": never, "bad": bad}


def g2(x):
    return report.g3(x) if x is not None else "-"


def section(exact_path, yade_path):
    a = analyse(exact_path, yade_path)
    cats, exact, ydoc = a["cats"], a["exact"], a["doc"]
    out = []
    w = out.append
    w("# YADE Polyhedra vs polyoracle: contacts of the paper's oedometric test at peak load")
    w("")
    w("Generated by `scripts/yade/run` (`scripts/yade/peak_report.py`) from "
      "`golden/exact/paper_peak.json` (exact) and `golden/yade/paper_peak.json` (YADE %s, CGAL %s, "
      "%s; `scripts/yade/contact.py` on `golden/cases/paper_peak.json`, as for the contacts above). "
      "Do not edit by hand. Method: `golden/yade/README.md`; the same checks: "
      "`tests/yade_paper_peak.rs`." % (ydoc.get("yade_version"), ydoc.get("cgal_version"), ydoc.get("real_type")))
    w("")
    w("%d contacts of the paper preset's oedometric test at its peak load (each case's note names "
      "the state, the step and the bodies), chosen by `polyoracle contact-cases` in four "
      "categories: `smallest` (the smallest V_I), `most_faces` (P_I with the most faces), "
      "`ill_conditioned` (the smallest eigenvalue gap of the shell-curve covariance) and `pieces` "
      "(contacts of crushed grains' pieces). Every grain vertex is an exact rational (up to about "
      "300 digits); YADE gets its correctly rounded f64. Grain size is min(V_A, V_B)^(1/3) from "
      "YADE's grain volumes; angles are between the normals as lines (YADE's orientation "
      "convention), in radians." % sum(len(cats[c]["cases"]) for c in CATEGORIES))
    w("")
    w("| category | cases | exact V_I: min | median | max | YADE could not evaluate | step 1: contact | "
      "step 1: none | step 2: contact | step 2: none |")
    w("|---|---|---|---|---|---|---|---|---|---|")
    for c in CATEGORIES:
        d = cats[c]
        vs = sorted(exact[i]["intersection"]["volume"]["f64"] for i in d["cases"]
                    if exact[i]["status"] == "overlap")
        w("| %s | %d | %s | %s | %s | %d | %d | %d | %d | %d |" % (
            c, len(d["cases"]), g2(vs[0] if vs else None), g2(median(vs)), g2(vs[-1] if vs else None),
            len(d["errors"]), len(d["steps"][0]["got"]), len(d["steps"][0]["missed"]),
            len(d["steps"][1]["got"]), len(d["steps"][1]["missed"])))
    w("")
    crashes = [(i, e) for c in CATEGORIES for i, e in cats[c]["errors"]]
    w("YADE crashed or could not evaluate: %s." % ("; ".join("`%s`: %s" % x for x in crashes) or "none"))
    missed = [(i, r) for c in CATEGORIES for i, r in cats[c]["steps"][1]["missed"]]
    lost1 = [i for c in CATEGORIES for i, _ in cats[c]["steps"][0]["missed"]
             if i not in set(j for j, _ in missed)]
    ymap = {y["id"]: y for y in ydoc["cases"]}
    w("Overlaps without a YADE contact on step 2: %s. Without one on step 1 only: %s." % (
        "; ".join("`%s` (V = %s, grains %s and %s): %s" % (
            i, g2(exact[i]["intersection"]["volume"]["f64"]), g2(ymap[i]["grains"]["a"]["volume"]),
            g2(ymap[i]["grains"]["b"]["volume"]), r or "no known reason") for i, r in missed) or "none",
        ", ".join("`%s`" % i for i in lost1) or "none"))
    w("")
    w("Errors where both have a contact (median / max):")
    w("")
    w("| category | step | n | %s | volume error / model eps L A / V |" % " | ".join(n for _, n in METRICS))
    w("|---|---|---|---|---|---|---|---|")
    for c in CATEGORIES:
        for k in range(2):
            got = cats[c]["steps"][k]["got"]
            cells = []
            for key, _ in METRICS:
                v = sorted(e[key] for _, e in got if e[key] is not None)
                cells.append("%s / %s" % (g2(median(v)), g2(v[-1] if v else None)))
            ratios = sorted(e["vol"] / report.volume_model(exact[i]) for i, e in got)
            w("| %s | %d (%s) | %d | %s | %s / %s |" % (
                c, k + 1, "new" if k == 0 else "existing", len(got), " | ".join(cells),
                g2(median(ratios)), g2(ratios[-1] if ratios else None)))
    w("")
    w("Worst step-1 case of each category by volume error (step 2 of the same pair next to it):")
    w("")
    w("| category | case | exact V | rel. volume error step 1 | step 2 | point / size step 1 | angle step 1 (rad) |")
    w("|---|---|---|---|---|---|---|")
    for c in CATEGORIES:
        got = cats[c]["steps"][0]["got"]
        if not got:
            continue
        cid, e = max(got, key=lambda t: (t[1]["vol"], t[0]))
        e2 = dict(cats[c]["steps"][1]["got"]).get(cid)
        w("| %s | `%s` | %s | %s | %s | %s | %s |" % (
            c, cid, g2(exact[cid]["intersection"]["volume"]["f64"]), g2(e["vol"]),
            g2(e2["vol"]) if e2 else "no contact", g2(e["point"]), g2(e["angle"])))
    w("")
    w("Bounds of tests/yade_paper_peak.rs (about ten times the largest value over ten runs under "
      "different heap layouts): on step 2 every error at most")
    w("")
    w("| category | %s |" % " | ".join(n for _, n in METRICS))
    w("|---|---|---|---|---|")
    for c in CATEGORIES:
        w("| %s | %s |" % (c, " | ".join(g2(STEP2_MAX[c][k]) for k, _ in METRICS)))
    w("")
    w("and on step 1 the median of each error at most")
    w("")
    w("| category | %s |" % " | ".join(n for _, n in METRICS[:3]))
    w("|---|---|---|---|")
    for c in CATEGORIES:
        w("| %s | %s |" % (c, " | ".join(g2(STEP1_MEDIAN[c][k]) for k, _ in METRICS[:3])))
    w("")
    w("Checks of tests/yade_paper_peak.rs: %s." % ("all pass" if not a["bad"] else "%d FAIL: %s" % (
        len(a["bad"]), "; ".join(a["bad"]))))
    w("")
    return out


def main():
    ap = report_common.arguments(__doc__, exact="golden/exact/paper_peak.json",
                                 yade="golden/yade/paper_peak.json")
    ap.add_argument("--verify", metavar="NEW", help="check NEW only (exit 1 on a failure)")
    ap.add_argument("--checked-in", metavar="OLD",
                    help="with --verify: NEW must have OLD's header and case ids, in order")
    args = ap.parse_args()
    if not args.verify:
        print("\n".join(section(args.exact, args.yade)))
    a = analyse(args.exact, args.verify or args.yade)
    bad = list(a["bad"])
    if args.verify and args.checked_in:
        old, _ = load(args.checked_in, YADE_FORMAT, "cases")
        new = a["doc"]
        for k in ("format", "yade_version", "cgal_version", "real_type", "steps"):
            if old.get(k) != new.get(k):
                bad.append("header %s: %r vs %r" % (k, old.get(k), new.get(k)))
        if [c["id"] for c in old["cases"]] != [c["id"] for c in new["cases"]]:
            bad.append("case ids differ from the checked-in file (or their order)")
        else:
            differ = [sum(1 for o, n in zip(old["cases"], new["cases"]) if o["steps"][k] != n["steps"][k])
                      for k in range(2)]
            sys.stderr.write("peak_report.py: records differing from the checked-in file: step 1 %d, "
                             "step 2 %d\n" % tuple(differ))
    for b in bad:
        sys.stderr.write("peak_report.py: FAIL %s\n" % b)
    if args.verify:
        n = sum(len(a["cats"][c]["cases"]) for c in CATEGORIES)
        sys.stderr.write("peak_report.py: %d case(s) checked; no contact on step 1: %d, never established: "
                         "%d; %d failure(s)\n" % (n, len(a["missed1"]), len(a["never"]), len(bad)))
        if not bad:
            sys.stderr.write("peak_report.py: the new run passes the checks of tests/yade_paper_peak.rs\n")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
