#!/usr/bin/env python3
"""YADE's crushing (golden/yade/split.json) against polyoracle's `split` (golden/exact/split.json):
the crushing section of golden/yade/REPORT.md, and the checks of tests/yade_split.rs that need no
exact arithmetic.

    python3 scripts/yade/split_report.py [--cases PATH] [--exact PATH] [--yade PATH]  # print the
                                                            # section, then the failed checks
    python3 scripts/yade/split_report.py --verify NEW.json   # checks only (scripts/yade/run --check
                                                            # under another heap layout); exit 1 on
                                                            # a failure

Used by report.py (the section). The standard library, and polyoracle's Python package (python/,
with numpy) for the case and results files; the output depends only on the files.
Definitions (those of tests/yade_split.rs):
  - decision: YADE split iff it made new bodies; ours is `split` of golden/exact;
  - the planes are determined by the stress when the principal directions they use are simple:
    repeated "none" for the two planes of PolyhedraSplitter and the shear plane of
    SplitPolyTauMax; for its normal test, the chosen axis (e_I if |sigma_I| > |sigma_III|, else
    e_III) is simple and there is no tie |sigma_I| = |sigma_III|;
  - YADE's pieces are matched one to one with ours by nearest centroid; the relative volume
    error is abs(V_yade - V) / V, the centroid distance is in equivalent-sphere diameters d_eq of
    the grain;
  - "without the gap": our piece volume plus gap/2 times the area of its faces on the cut planes
    (the volume of the same piece without a gap, to first order in the gap: the neglected terms
    are gap^2 times edge lengths, 1e-11 of V for a ballast grain);
  - a shear-test case whose pieces do not match ours is cut along the other 45-degree plane
    (YADE's normal is normalize(e_1 + e_3) with Eigen's eigenvector signs): tests/yade_split.rs
    matches it against our exact pieces of that plane; here it is only listed.
"""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402  (same directory)
import report_common  # noqa: E402  (same directory)
import tolerances  # noqa: E402  (same directory)

YADE_FORMAT = "polyoracle-yade-split/1"
# The tolerances of tests/yade_split.rs, from golden/yade/tolerances.json ("split"), where their
# units and the measurements they rest on are.
VOLUME_TOL = tolerances.value("split", "volume_tol")
CENTROID_TOL = tolerances.value("split", "centroid_tol")
GAP_FACTOR = tolerances.value("split", "gap_factor")
NEAR = tolerances.value("split", "near")


fail, load = common.report_io("split_report.py", 2)


def dist(a, b):
    return math.sqrt(sum((a[i] - b[i]) ** 2 for i in range(3)))


def g3(x):
    return "%.3g" % x


def quantile(v, q):
    return common.quantile(sorted(v), q)


def primitive(pl):
    """A plane (4 integer strings) as a sign-free key."""
    k = [int(x) for x in pl]
    g = 0
    for x in k:
        g = math.gcd(g, x)
    k = [x // g for x in k]
    first = next(x for x in k if x != 0)
    return tuple(-x for x in k) if first < 0 else tuple(k)


def face_area(piece, face):
    pts = [piece["vertices"][i]["f64"] for i in face["loop"]]
    s = [0.0, 0.0, 0.0]
    for i in range(1, len(pts) - 1):
        a = [pts[i][k] - pts[0][k] for k in range(3)]
        b = [pts[i + 1][k] - pts[0][k] for k in range(3)]
        s = [s[0] + a[1] * b[2] - a[2] * b[1], s[1] + a[2] * b[0] - a[0] * b[2],
             s[2] + a[0] * b[1] - a[1] * b[0]]
    return 0.5 * math.sqrt(sum(x * x for x in s))


def without_gap(piece, r):
    """Our piece's volume without the gap, to first order (module documentation)."""
    bounding = set()
    for pair in r["cut_planes"]:
        bounding.update(primitive(p) for p in pair)
    gap = r["gap"]["f64"]
    area = sum(face_area(piece, f) for f in piece["faces"] if primitive(f["plane"]) in bounding)
    return piece["volume"]["f64"] + gap / 2 * area


def matched(ypieces, ours):
    """Greedy nearest-centroid matching: (largest centroid distance, [(yade, ours)])."""
    used, worst, pairs = set(), 0.0, []
    for y in ypieces:
        k = min((k for k in range(len(ours)) if k not in used),
                key=lambda k: dist(y["centroid"], ours[k]["centroid"]["f64"]))
        used.add(k)
        worst = max(worst, dist(y["centroid"], ours[k]["centroid"]["f64"]))
        pairs.append((y, ours[k]))
    return worst, pairs


def determined(r):
    rep = r["principal"]["repeated"]
    if r.get("mode") != "normal":
        return rep == "none", "repeated principal stresses (%s)" % rep
    v = r["principal"]["values"]
    if v[0] == -v[2]:
        return False, "a tie |sigma_I| = |sigma_III|"
    first = abs(v[0]) > abs(v[2])
    ok = rep == "none" or (rep == "I=II" and not first) or (rep == "II=III" and first)
    return ok, "the normal test's axis in a repeated eigenspace (%s)" % rep


def margin(r):
    def m(s, f):
        if r.get(s) is None or r.get(f) is None:
            return math.inf
        return abs(r[s]["f64"] / r[f]["f64"] - 1)
    return min(m("sigma_e", "f_t"), m("sigma_n", "f_n"))


def analyse(cases_path, exact_path, yade_path):
    _, cases = load(cases_path, "polyoracle-cases/1", "cases")
    _, results = load(exact_path, "polyoracle-results/1", "results")
    ydoc, ycases = load(yade_path, YADE_FORMAT, "cases")
    ex = {r["id"]: r for r in results}
    size = {}
    for c in cases:
        r = ex[c["id"]]
        if r["status"] == "ok":
            size[c["id"]] = (6 * r["grain"]["volume"]["f64"] / math.pi) ** (1 / 3)
    a = {"doc": ydoc, "ran": [], "crashed": [], "agree": 0, "disagree": [], "splits": 0,
         "undetermined": [], "other_plane": [], "compared": [], "bad": []}
    for y in ycases:
        cid = y["id"]
        if "yade_error" in y:
            a["crashed"].append(cid)
            a["bad"].append("%s: %s" % (cid, y["yade_error"]))
            continue
        r = ex[cid]
        a["ran"].append(y)
        if y["split"] != r["split"]:
            a["disagree"].append((cid, y["split"], r["split"], margin(r)))
            if margin(r) > NEAR:
                a["bad"].append("%s: YADE decides %s, we %s" % (cid, y["split"], r["split"]))
            continue
        a["agree"] += 1
        if not r["split"]:
            continue
        a["splits"] += 1
        if len(y["pieces"]) != len(r["pieces"]):
            a["bad"].append("%s: %d YADE pieces, %d ours" % (cid, len(y["pieces"]), len(r["pieces"])))
            continue
        ok, why = determined(r)
        if not ok:
            a["undetermined"].append((cid, why))
            continue
        worst, pairs = matched(y["pieces"], r["pieces"])
        d = size[cid]
        if worst > CENTROID_TOL * d:
            if r.get("mode") == "shear":
                a["other_plane"].append((cid, worst / d))
            else:
                a["bad"].append("%s: YADE's pieces %.3g d_eq from ours" % (cid, worst / d))
            continue
        errs = [abs(yp["volume"] - op["volume"]["f64"]) / op["volume"]["f64"] for yp, op in pairs]
        errs0 = [abs(yp["volume"] - without_gap(op, r)) / op["volume"]["f64"] for yp, op in pairs]
        for k, e in enumerate(errs):
            if e > VOLUME_TOL:
                a["bad"].append("%s: YADE piece %d volume error %.3g" % (cid, k, e))
        a["compared"].append((cid, y["engine"], worst / d, errs, errs0))
    with_gap = [e for c in a["compared"] for e in c[3]]
    no_gap = [e for c in a["compared"] for e in c[4]]
    if with_gap and not quantile(with_gap, 0.5) * GAP_FACTOR < quantile(no_gap, 0.5):
        a["bad"].append("the median volume error with the gap (%.3g) is not %g x below the one "
                        "without (%.3g)" % (quantile(with_gap, 0.5), GAP_FACTOR, quantile(no_gap, 0.5)))
    return a


def section(cases_path, exact_path, yade_path):
    """The crushing section of REPORT.md, as a list of lines."""
    a = analyse(cases_path, exact_path, yade_path)
    doc = a["doc"]
    out = []
    w = out.append
    w("# YADE Polyhedra vs polyoracle: crushing")
    w("")
    w("Generated by `scripts/yade/run` (`scripts/yade/split_report.py`) from `golden/cases/split.json`, "
      "`golden/exact/split.json` (exact) and `golden/yade/split.json` (YADE %s, CGAL %s, %s). Do not "
      "edit by hand. Method: `golden/yade/README.md`; the same checks: `tests/yade_split.rs`."
      % (doc.get("yade_version"), doc.get("cgal_version"), doc.get("real_type")))
    w("")
    engines = {}
    for y in a["ran"]:
        engines[y["engine"]] = engines.get(y["engine"], 0) + 1
    reasons = {}
    for s in doc["skipped"]:
        reasons[s["reason"]] = reasons.get(s["reason"], 0) + 1
    w("YADE ran %d split cases (%s) with the case's contact points and forces prescribed on real "
      "interactions (`contactPoint`, `normalForce`; `shearForce` 0), the engine alone for one step: "
      "`PolyhedraSplitter` on the `yade_von_mises` cases, `SplitPolyTauMax` on the `tau_max` cases. "
      "Strengths mapped to YADE's form: PolyhedraSplitter f_t = 1000 `strength` / r_eq, so "
      "`strength` = f0 r0 / 1000; SplitPolyTauMax f_n = 1e6 `strength` / r_eq and f_tau = 1e6 "
      "`strengthTau` / r_eq (its getStrength(V, strength) x 1000), so `strength` = f0 r0 / 1e6, "
      "`strengthTau` = f0_tau r0_tau / 1e6 (-1, YADE's default, switches the shear test off). "
      "Not run: %s." % (len(a["ran"]), ", ".join("%s %d" % kv for kv in sorted(engines.items())),
                        "; ".join("%d: %s" % (n, r) for r, n in sorted(reasons.items(), key=lambda x: -x[1]))))
    w("")
    w("## Decisions")
    w("")
    w("Same decision: %d of %d (%d split). YADE crashed: %s." % (
        a["agree"], len(a["ran"]) + len(a["crashed"]), a["splits"],
        ", ".join("`%s`" % c for c in a["crashed"]) or "none"))
    if a["disagree"]:
        w("")
        w("Different decisions (allowed within %g of the threshold):" % NEAR)
        for cid, ys, ours, m in a["disagree"]:
            w("- `%s`: YADE %s, we %s, |sigma / f - 1| = %s" % (cid, ys, ours, g3(m)))
    else:
        w("")
        w("No case differs. The threshold cases are 1e-9 (relative) from their strength; YADE's "
          "double eigenvalues, its double volume and r_eq^(1/3), and the f64 rounding of the "
          "mapped strength move its side of the threshold by about 1e-15, so only a case within "
          "about 1e-12 of the threshold could differ (tests/yade_split.rs allows that). Sources "
          "of difference that remain below the golden cases' margins: YADE takes the stress "
          "about `state.pos` (its double centroid, within ~1e-18 m of the exact one), so an "
          "unbalanced load changes its moment by (sum F) x (pos - c); it reads the f64 roundings "
          "of rational vertices and forces.")
    w("")
    w("## Pieces")
    w("")
    w("Of the %d splits, %d have cutting planes that the stress does not determine (not compared): "
      "%s. %d shear-test cases of SplitPolyTauMax were cut along the other 45-degree plane "
      "(YADE's normal is normalize(e_1 + e_3) with Eigen's eigenvector signs, so it is either "
      "e_I + e_III or e_I - e_III; ours is e_I + e_III with our signs): %s; tests/yade_split.rs "
      "compares them with our exact pieces of that plane. The other %d are compared here, piece "
      "by piece (matched by centroid)."
      % (a["splits"], len(a["undetermined"]),
         ", ".join("`%s` (%s)" % x for x in a["undetermined"]) or "none",
         len(a["other_plane"]), ", ".join("`%s`" % c for c, _ in a["other_plane"]) or "none",
         len(a["compared"])))
    w("")
    rows = [("relative volume error abs(V_yade - V) / V", [e for c in a["compared"] for e in c[3]],
             [(c[0], max(c[3])) for c in a["compared"]]),
            ("the same against our pieces without the gap", [e for c in a["compared"] for e in c[4]],
             [(c[0], max(c[4])) for c in a["compared"]]),
            ("centroid distance / d_eq", [c[2] for c in a["compared"]],
             [(c[0], c[2]) for c in a["compared"]])]
    w("| metric | n | median | 90% | max | worst case | allowed |")
    w("|---|---|---|---|---|---|---|")
    for name, vals, per in rows:
        if not vals:
            continue
        worst = max(per, key=lambda x: x[1])[0]
        allowed = {0: g3(VOLUME_TOL), 2: g3(CENTROID_TOL)}.get(rows.index((name, vals, per)), "")
        w("| %s | %d | %s | %s | %s | `%s` | %s |" % (name, len(vals), g3(quantile(vals, 0.5)),
                                                     g3(quantile(vals, 0.9)), g3(max(vals)), worst,
                                                     allowed))
    w("")
    w("The gap: YADE bounds each piece by the cutting plane moved SPLITTER_GAP = 1e-8 m along the "
      "unit normal (`SplitPolyhedra`), leaving a 2e-8 m slab per cut; ours are the exact planes "
      "moved (gap/2) |n|~ with gap = 1/50000000 m (the YADE variants' default). Without it our "
      "pieces would be larger by gap/2 times their cut area: the second row. With it, the axis-aligned "
      "boxes agree to rounding (1e-15) and the random grains to about 1e-8: YADE clips by a plane "
      "in the dual space about an interior point 1e-6 m from the cut, so the dual point of the "
      "cut is ~1e6 m out and the vertices on the cut carry errors of about eps (L / 1e-6 m)^2 "
      "relative (L the grain size, 4e-8 for 2 cm). Its pieces also depend on CGAL's version "
      "(YADE warns that PolyhedraSplitter's results do), and ours do not.")
    w("")
    return out


def main():
    ap = report_common.arguments(__doc__, cases="golden/cases/split.json",
                                 exact="golden/exact/split.json", yade="golden/yade/split.json")
    ap.add_argument("--verify", metavar="NEW", help="check NEW only (exit 1 on a failure)")
    args = ap.parse_args()
    if args.verify:
        a = analyse(args.cases, args.exact, args.verify)
    else:
        print("\n".join(section(args.cases, args.exact, args.yade)))
        a = analyse(args.cases, args.exact, args.yade)
    for b in a["bad"]:
        sys.stderr.write("split_report.py: FAIL %s\n" % b)
    if args.verify:
        sys.stderr.write("split_report.py: %d case(s) checked, %d failure(s)\n" % (len(a["ran"]), len(a["bad"])))
    return 1 if a["bad"] else 0


if __name__ == "__main__":
    sys.exit(main())
