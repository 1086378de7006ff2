#!/usr/bin/env python3
"""YADE's grains (golden/yade/grain.json) against polyoracle's (golden/exact/grain.json): the
grain section of golden/yade/REPORT.md, and the checks of tests/yade_grain.rs.

    python3 scripts/yade/grain_report.py [--exact PATH] [--yade PATH]   # print the section and
                                                                        # the failed checks
Used by report.py (the section), compare_grain.py (the checks, for `scripts/yade/run --check`
under another heap layout). The standard library, and polyoracle's Python package (python/, with
numpy) for the results file; the output depends only on the two files.

Metrics, per grain (ours: the exact values rounded to f64; d_eq = (6 V / pi)^(1/3) from our V;
I_3 our largest principal moment):
  - volume: abs(V_yade - V) / V;
  - centroid: abs(c_yade - c) / d_eq;
  - moment k (ascending): abs(I_k,yade - I_k) / I_3;
  - principal axis k, where our moment k is distinct from the other two: the angle between
    YADE's axis and ours as lines, in units of the model eps I_3 / gap_k (gap_k: distance of
    I_k to the nearest other moment; the sensitivity of an eigenvector to a perturbation of
    relative size eps of the tensor).
"""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402  (same directory)
from common import cross, dot, norm, quantile, sub  # noqa: E402
import report_common  # noqa: E402  (same directory)
from report_common import g3  # noqa: E402
import tolerances  # noqa: E402  (same directory)

EXACT_FORMAT = "polyoracle-results/1"
YADE_FORMAT = "polyoracle-yade-grain/1"
EPS = 2.0 ** -52

# The tolerances of tests/yade_grain.rs, from golden/yade/tolerances.json ("grain"), where their
# units and the measurements they rest on are.
VOLUME_TOL = tolerances.value("grain", "volume_tol")  # |V_yade - V| / V
CENTROID_TOL = tolerances.value("grain", "centroid_tol")  # d_eq
MOMENT_TOL = tolerances.value("grain", "moment_tol")  # I_3
AXIS_K = tolerances.value("grain", "axis_k")  # x the model eps I_3 / gap_k
# Scale probe (grain.py): wrong moments from YADE's "inertia already diagonal" shortcut are
# allowed only below this d_eq (m).
SHORTCUT_DEQ_MAX = tolerances.value("grain", "shortcut_deq_max")
# Counts allowed.
MAX_YADE_ERRORS = tolerances.value("grain", "max_not_evaluated")
MAX_VERTEX_COUNT_CHANGES = tolerances.value("grain", "max_vertex_count_changes")
MAX_FACE_COUNT_CHANGES = tolerances.value("grain", "max_face_count_changes")
WORST = 5


fail, load = common.report_io("grain_report.py")


def line_angle(a, b):
    """Angle between two lines (rad), accurate also for tiny angles."""
    return math.atan2(norm(cross(a, b)), abs(dot(a, b)))


def pairs_of(exact_results, ygrains):
    """[(exact result, yade grain)] in the order of the exact file; fails on a missing grain."""
    ex = [r for r in exact_results if r.get("op") == "grain"]
    ymap = {g["id"]: g for g in ygrains}
    ids = [r["id"] for r in ex]
    if set(ids) != set(ymap) or len(ids) != len(ygrains):
        fail("the two files hold different grains: only in exact: %s; only in yade: %s"
             % (sorted(set(ids) - set(ymap))[:5], sorted(set(ymap) - set(ids))[:5]))
    return [(r, ymap[r["id"]]) for r in ex]


def metrics(ex, y):
    """The metrics of the module documentation, or None when YADE has no values."""
    if "yade_error" in y or ex.get("status") != "ok":
        return None
    p = ex["polyhedron"]
    V = p["volume"]["f64"]
    c = p["centroid"]["f64"]
    m = p["principal"]["moments"]
    axes = p["principal"]["axes"]
    deq = (6 * V / math.pi) ** (1.0 / 3.0)
    out = {"volume": abs(y["volume"] - V) / V,
           "centroid": norm(sub(y["centroid"], c)) / deq,
           "moments": [abs(a - b) / m[2] for a, b in zip(y["moments"], m)],
           "axes": [], "axis_ratios": [],
           "shift": y["max_vertex_shift"] / deq,
           "vertices_changed": y["vertices_yade"] != y["vertices_given"],
           "faces": (y["faces_yade"], len(p["faces"]))}
    out["probe"] = []
    for pr in y.get("scale_probe", []):
        sc = 2.0 ** pr["log2_scale"]  # exact: V, c and the moments scale exactly
        pm = [abs(a - b * sc ** 5) / (m[2] * sc ** 5) for a, b in zip(pr["moments"], m)]
        out["probe"].append({"log2_scale": pr["log2_scale"], "deq": deq * sc,
                             "volume": abs(pr["volume"] - V * sc ** 3) / (V * sc ** 3),
                             "centroid": norm(sub(pr["centroid"], [x * sc for x in c])) / (deq * sc),
                             "moments": max(pm), "shortcut": pr["identity_orientation"],
                             "counts_changed": (pr["vertices_yade"], pr["faces_yade"])
                             != (y["vertices_yade"], y["faces_yade"])})
    for k in range(3):
        gap = min(abs(m[k] - m[j]) for j in range(3) if j != k)
        if gap > 0:
            ang = line_angle(y["axes"][k], axes[k])
            out["axes"].append(ang)
            out["axis_ratios"].append((k, ang / (EPS * m[2] / gap)))
    return out


def verdict(ex, y):
    """What tests/yade_grain.rs finds wrong with one grain (a list of strings)."""
    gid = ex["id"]
    if "yade_error" in y:
        return ["%s: not evaluated by YADE: %s" % (gid, y["yade_error"])]
    m = metrics(ex, y)
    bad = []
    if m["volume"] > VOLUME_TOL:
        bad.append("%s: volume error %.3e > %g" % (gid, m["volume"], VOLUME_TOL))
    if m["centroid"] > CENTROID_TOL:
        bad.append("%s: centroid error %.3e d_eq > %g" % (gid, m["centroid"], CENTROID_TOL))
    for k, e in enumerate(m["moments"]):
        if e > MOMENT_TOL:
            bad.append("%s: moment %d error %.3e I_3 > %g" % (gid, k + 1, e, MOMENT_TOL))
    for k, r in m["axis_ratios"]:
        if r > AXIS_K:
            bad.append("%s: axis %d off by %.3g x model > %g" % (gid, k + 1, r, AXIS_K))
    for p in m["probe"]:
        at = "%s scaled by 2^%d (d_eq %.3g m)" % (gid, p["log2_scale"], p["deq"])
        if p["volume"] > VOLUME_TOL:
            bad.append("%s: volume error %.3e > %g" % (at, p["volume"], VOLUME_TOL))
        if p["centroid"] > CENTROID_TOL:
            bad.append("%s: centroid error %.3e d_eq > %g" % (at, p["centroid"], CENTROID_TOL))
        if p["counts_changed"]:
            bad.append("%s: YADE's vertex or face count differs from the unscaled grain's" % at)
        if p["moments"] > MOMENT_TOL and not (p["shortcut"] and p["deq"] < SHORTCUT_DEQ_MAX):
            bad.append("%s: moment error %.3e I_3 > %g%s" % (at, p["moments"], MOMENT_TOL,
                       " (YADE's 'already diagonal' shortcut above d_eq %g m)" % SHORTCUT_DEQ_MAX
                       if p["shortcut"] else ""))
    return bad


def count_failures(pairs):
    """The checks of tests/yade_grain.rs over all grains: a list of failure messages."""
    bad = []
    errors = [ex["id"] for ex, y in pairs if "yade_error" in y]
    if len(errors) > MAX_YADE_ERRORS:
        bad.append("%d grain(s) not evaluated by YADE (at most %d): %s" % (len(errors), MAX_YADE_ERRORS, errors))
    ms = [(ex, metrics(ex, y)) for ex, y in pairs]
    vchg = [ex["id"] for ex, m in ms if m and m["vertices_changed"]]
    if len(vchg) > MAX_VERTEX_COUNT_CHANGES:
        bad.append("%d grain(s) with another vertex count in YADE (at most %d): %s"
                   % (len(vchg), MAX_VERTEX_COUNT_CHANGES, vchg))
    fchg = [ex["id"] for ex, m in ms if m and m["faces"][0] != m["faces"][1]]
    if len(fchg) > MAX_FACE_COUNT_CHANGES:
        bad.append("%d grain(s) with another face count in YADE (at most %d): %s"
                   % (len(fchg), MAX_FACE_COUNT_CHANGES, fchg))
    for ex, y in pairs:
        if "yade_error" not in y:
            bad.extend(verdict(ex, y))
    return bad


def row(name, vals, allowed):
    """vals: [(value, grain id)]."""
    v = sorted(vals, key=lambda t: (t[0], t[1]))
    if not v:
        return "| %s | 0 | - | - | - | - | %s |" % (name, allowed)
    xs = [x for x, _ in v]
    return "| %s | %d | %s | %s | %s | `%s` | %s |" % (
        name, len(v), g3(quantile(xs, 0.5)), g3(quantile(xs, 0.9)), g3(xs[-1]), v[-1][1], allowed)


def section(exact_path, yade_path):
    """The grain section of REPORT.md, as a list of lines."""
    _, results = load(exact_path, EXACT_FORMAT, "results")
    ydoc, ygrains = load(yade_path, YADE_FORMAT, "grains")
    pairs = pairs_of(results, ygrains)
    ms = [(ex["id"], ex, y, metrics(ex, y)) for ex, y in pairs]
    ok = [(gid, ex, y, m) for gid, ex, y, m in ms if m]
    out = []
    w = out.append
    w("# YADE Polyhedra vs polyoracle: grains")
    w("")
    w("Generated by `scripts/yade/run` (`scripts/yade/grain_report.py`) from `golden/exact/grain.json` "
      "(exact) and `golden/yade/grain.json` (YADE %s, CGAL %s, %s). Do not edit by hand. Method and "
      "definitions: `golden/yade/README.md`." % (ydoc.get("yade_version"), ydoc.get("cgal_version"),
                                                  ydoc.get("real_type")))
    w("")
    vols = [ex["polyhedron"]["volume"]["f64"] for _, ex, _, _ in ms if ex["status"] == "ok"]
    small = [v for v in vols if v < 1e-3]
    big = [v for v in vols if v >= 1e-3]
    w("%d grains of op `grain` (%d at the ballast scale, volume %s to %s m^3; %d in the generator's "
      "units, volume %s to %s). Each is built once in YADE with "
      "`polyhedra_utils.polyhedra(mat, v=<our f64 vertices>, fixed=True)`, density %g, and YADE's "
      "volume (`shape.GetVolume()` = `state.mass`), centroid (`state.pos`), principal moments "
      "(`state.inertia`, sorted) and principal axes (columns of `state.ori`) are compared with our "
      "exact values rounded to f64. Relative to: our V; d_eq = (6 V / pi)^(1/3); our largest "
      "moment I_3. Quantiles are nearest-rank; \"worst\" is the grain of the maximum."
      % (len(ms), len(small), g3(min(small, default=None)), g3(max(small, default=None)), len(big),
         g3(min(big, default=None)), g3(max(big, default=None)), ydoc.get("density")))
    w("")
    w("## Unscaled grains")
    w("")
    w("| quantity | n | median | 90 % | max | worst | allowed by tests/yade_grain.rs |")
    w("|---|---|---|---|---|---|---|")
    w(row("volume: abs(V_yade - V) / V", [(m["volume"], gid) for gid, _, _, m in ok], "%g" % VOLUME_TOL))
    w(row("centroid: abs(c_yade - c) / d_eq", [(m["centroid"], gid) for gid, _, _, m in ok], "%g" % CENTROID_TOL))
    for k in range(3):
        w(row("moment I_%d: abs(I_yade - I) / I_3" % (k + 1), [(m["moments"][k], gid) for gid, _, _, m in ok],
              "%g" % MOMENT_TOL))
    w(row("principal axis angle (rad), distinct moments", [(a, gid) for gid, _, _, m in ok for a in m["axes"]], "-"))
    w(row("principal axis angle / (eps I_3 / gap)", [(r, gid) for gid, _, _, m in ok for _, r in m["axis_ratios"]],
          "%g" % AXIS_K))
    w(row("YADE world vertex vs given: largest distance / d_eq", [(m["shift"], gid) for gid, _, _, m in ok], "-"))
    w("")
    worst = sorted(ok, key=lambda t: (-max([t[3]["volume"]] + t[3]["moments"]), t[0]))[:WORST]
    w("Worst %d grains by the larger of the volume and moment errors: %s." % (
        len(worst), ", ".join("`%s` (V %s, moments %s)" % (gid, g3(m["volume"]), "/".join(g3(x) for x in m["moments"]))
                              for gid, _, _, m in worst)))
    w("")
    errors = [(gid, y["yade_error"]) for gid, _, y, m in ms if not m]
    vchg = ["`%s` (%d of %d)" % (gid, y["vertices_yade"], y["vertices_given"])
            for gid, _, y, m in ok if m["vertices_changed"]]
    fchg = ["`%s` (%d, ours %d)" % (gid, m["faces"][0], m["faces"][1])
            for gid, _, _, m in ok if m["faces"][0] != m["faces"][1]]
    ident = ["`%s`" % gid for gid, _, y, _ in ok if y["identity_orientation"]]
    rep = ["`%s`" % gid for gid, ex, _, m in ok if len(m["axis_ratios"]) < 3]
    w("Grains YADE could not evaluate: %s. Grains whose vertex count YADE changed (a given point "
      "that is not a vertex of YADE's hull; `Polyhedra::Initialize` then writes past the end of "
      "its vertex vector, within the capacity it kept): %s. Grains whose face count differs from ours (YADE merges "
      "adjacent faces whose normalised plane 4-vectors differ by less than 1e-9): %s."
      % ("none" if not errors else "; ".join("`%s`: %s" % e for e in errors),
         ", ".join(vchg) or "none", ", ".join(fchg) or "none"))
    w("")
    w("Grains with a repeated moment (axes of a repeated moment are not compared): %s. Grains YADE "
      "left unrotated (identity orientation: the off-diagonal inertia entries summed to less than "
      "YADE's absolute 1e-13, its \"already diagonal\" shortcut): %s." % (", ".join(rep) or "none",
                                                                          ", ".join(ident) or "none"))
    w("")
    probes = [(gid, p) for gid, _, _, m in ok for p in m["probe"]]
    wrong = [(gid, p) for gid, p in probes if p["shortcut"] and p["moments"] > MOMENT_TOL]
    rotated = [(gid, p) for gid, p in probes if not p["shortcut"]]
    w("## Scale probe")
    w("")
    w("Each grain is also built scaled by 2^-k, for every k >= 1 that puts d_eq between 5 cm and "
      "0.5 mm (%d builds; the scaling is exact in binary, so our values scale exactly: V by "
      "2^-3k, c by 2^-k, moments by 2^-5k). YADE's `Polyhedra::Initialize` skips the rotation "
      "into the principal frame when the off-diagonal entries of the unit-density inertia tensor "
      "sum to less than 1e-13 in absolute value (m^5, whatever the density): for a small grain "
      "it then stores the diagonal of the tensor in world axes as its principal moments."
      % len(probes))
    w("")
    w("| quantity | n | median | 90 % | max | worst | allowed by tests/yade_grain.rs |")
    w("|---|---|---|---|---|---|---|")
    w(row("volume: abs(V_yade - V) / V, all scales", [(p["volume"], gid) for gid, p in probes], "%g" % VOLUME_TOL))
    w(row("centroid / d_eq, all scales", [(p["centroid"], gid) for gid, p in probes], "%g" % CENTROID_TOL))
    w(row("largest moment error / I_3, YADE rotated", [(p["moments"], gid) for gid, p in rotated], "%g" % MOMENT_TOL))
    w(row("largest moment error / I_3, YADE took the shortcut", [(p["moments"], gid) for gid, p in wrong],
          "only below d_eq %g m" % SHORTCUT_DEQ_MAX))
    w(row("d_eq (m) where the shortcut gave wrong moments", [(p["deq"], gid) for gid, p in wrong],
          "< %g" % SHORTCUT_DEQ_MAX))
    w("")
    top = max((p["deq"] for _, p in wrong), default=None)
    fragment = (6e-6 / math.pi) ** (1.0 / 3.0)  # d_eq of 1 cm^3
    w("Smallest d_eq at which YADE still rotated into the principal frame: %s m; largest at which "
      "the shortcut gave wrong moments: %s m (median error there %s of I_3). Vertex and face "
      "counts at every scale equal to the unscaled grain's: %s. Volume and centroid do not depend "
      "on the scale. The paper removes fragments below 1 cm^3 (d_eq %s m): %s."
      % (g3(min((p["deq"] for _, p in rotated), default=None)), g3(top),
         g3(quantile(sorted(p["moments"] for _, p in wrong), 0.5)) if wrong else "-",
         "yes" if not any(p["counts_changed"] for _, p in probes) else "no", g3(fragment),
         "all grains it keeps are above the sizes where the shortcut was seen" if top is None or top < fragment
         else "the shortcut was seen at sizes it keeps"))
    w("")
    bad = count_failures(pairs)
    w("## Checks")
    w("")
    w("Checks of tests/yade_grain.rs: %s." % ("all pass" if not bad else "%d FAIL: %s" % (len(bad), "; ".join(bad))))
    w("")
    return out


def main():
    ap = report_common.arguments(__doc__, exact="golden/exact/grain.json",
                                 yade="golden/yade/grain.json")
    args = ap.parse_args()
    sys.stdout.write("\n".join(section(args.exact, args.yade)) + "\n")
    _, results = load(args.exact, EXACT_FORMAT, "results")
    _, ygrains = load(args.yade, YADE_FORMAT, "grains")
    bad = count_failures(pairs_of(results, ygrains))
    for b in bad:
        sys.stderr.write("grain_report.py: %s\n" % b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
