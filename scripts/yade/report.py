#!/usr/bin/env python3
"""Compare YADE's contacts (golden/yade/contact.json) with polyoracle's exact ones
(golden/exact/contact.json) and write golden/yade/REPORT.md, with the grain section of
grain_report.py (golden/yade/grain.json against golden/exact/grain.json), the crushing section
of split_report.py (golden/yade/split.json against golden/exact/split.json) and the section of
peak_report.py on the contacts of the paper's oedometric test at peak load
(golden/yade/paper_peak.json against golden/exact/paper_peak.json) at its end.

    python3 scripts/yade/report.py [--exact PATH] [--yade PATH] [--grain-exact PATH]
                                   [--grain-yade PATH] [--split-cases PATH] [--split-exact PATH]
                                   [--split-yade PATH] [--peak-exact PATH] [--peak-yade PATH]
                                   [--out PATH]

The standard library, and polyoracle's Python package (python/, with numpy) for the results and
case files. The output depends only on the two input files (no timestamps, no
machine names). The definitions, error models and reasons are those of tests/yade_contact.rs,
which checks step 2; golden/yade/README.md explains them.
"""

import math
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402  (same directory)
from common import cross, dot, norm, quantile, sub  # noqa: E402
import report_common  # noqa: E402  (same directory)
from report_common import g3  # noqa: E402
import grain_report  # noqa: E402  (same directory)
import split_report  # noqa: E402  (same directory)
import tolerances  # noqa: E402  (same directory)

EXACT_FORMAT = "polyoracle-results/1"
YADE_FORMAT = "polyoracle-yade-contact/1"

EPS = 2.0 ** -52
# Thresholds for the "count above" columns (the same for every metric; angles in degrees).
THRESHOLDS = (1e-12, 1e-6, 1e-2)
# YADE 2023.02a constants (pkg/dem/Polyhedra_support.cpp, Polyhedra_Ig2.cpp).
YADE_DISTANCE_LIMIT = 2e-11  # an interior point must be this far inside both grains
# YADE's cutoffs and the error models of its double-precision constructions, with the factors
# allowed: those of tests/yade_contact.rs, from golden/yade/tolerances.json ("yade", "contact"),
# where their units and the measurements they rest on are.
YADE_V_MIN = tolerances.value("yade", "v_min")  # m^3: intersections with V <= this get no geometry
CONTAINMENT_REL = tolerances.value("yade", "containment_rel")  # V this close to min(V_A, V_B)
VOLUME_K = tolerances.value("contact", "volume_k")  # x the model eps L A / V
ANGLE_K = tolerances.value("contact", "angle_k")  # x the normal model
ANGLE_FLOOR = tolerances.value("contact", "angle_floor")  # rad
# A normal whose allowed angle (ANGLE_K x model) exceeds this (rad) is not determined by YADE's
# double precision: it is not compared (tests/yade_contact.rs names the three such cases).
MAX_ANGLE_TOL = tolerances.value("contact", "max_angle_tol")
POINT_TOL = tolerances.value("contact", "point_tol")  # contact point distance / grain size
# Beyond this ratio of coordinate magnitude to grain size a pair is "far from the origin".
FAR = tolerances.value("contact", "far")
# Bounds on the step-2 classes of exact overlaps in a run under another heap layout (compare.py;
# tests/yade_contact.rs names the sets of the checked-in run instead: 15 never established, the
# same 2 far from the origin; golden/yade/README.md, "Reproducibility", has the other runs).
MAX_DISAGREEMENTS = 0
MAX_FAR_DISAGREEMENTS = 2
MAX_NEVER_ESTABLISHED = 20
MAX_NOT_EVALUATED = 0
WORST = 10


fail, load = common.report_io("report.py")


# ---------------------------------------------------------------------------------------------
# vector helpers


def angle(a, b):
    """Angle between two vectors in radians, accurate also for tiny angles (atan2 form)."""
    return math.atan2(norm(cross(a, b)), dot(a, b))


def sym_eigenvalues(m):
    """Eigenvalues of a symmetric 3x3 matrix, ascending (trigonometric method; f64)."""
    p1 = m[0][1] ** 2 + m[0][2] ** 2 + m[1][2] ** 2
    q = (m[0][0] + m[1][1] + m[2][2]) / 3
    if p1 == 0:
        return sorted([m[0][0], m[1][1], m[2][2]])
    p2 = sum((m[i][i] - q) ** 2 for i in range(3)) + 2 * p1
    p = math.sqrt(p2 / 6)
    b = [[(m[i][j] - (q if i == j else 0)) / p for j in range(3)] for i in range(3)]
    det = (b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1])
           - b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0])
           + b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]))
    r = max(-1.0, min(1.0, det / 2))
    phi = math.acos(r) / 3
    e1 = q + 2 * p * math.cos(phi)
    e3 = q + 2 * p * math.cos(phi + 2 * math.pi / 3)
    return sorted([e3, 3 * q - e1 - e3, e1])


# ---------------------------------------------------------------------------------------------
# per-case quantities


def grain_scale(ycase):
    """min(V_A, V_B)^(1/3) from YADE's grain volumes (good to ~1e-15 relative)."""
    g = ycase["grains"]
    return min(g["a"]["volume"], g["b"]["volume"]) ** (1.0 / 3.0)


def coord_scale(ex):
    """L: the largest coordinate magnitude of P_I's vertices (YADE computes in world
    coordinates, so its absolute rounding errors scale with L)."""
    return max(abs(x) for v in ex["intersection"]["vertices"] for x in v["f64"])


def surface_area(ex):
    P = [v["f64"] for v in ex["intersection"]["vertices"]]
    A = 0.0
    for face in ex["intersection"]["faces"]:
        lp = face["loop"]
        for i in range(1, len(lp) - 1):
            A += norm(cross(sub(P[lp[i]], P[lp[0]]), sub(P[lp[i + 1]], P[lp[0]]))) / 2
    return A


def volume_model(ex):
    """Expected relative volume error of double constructions: eps L A / V (A: area of P_I)."""
    return EPS * coord_scale(ex) * surface_area(ex) / ex["intersection"]["volume"]["f64"]


def angle_model(ex):
    """Expected normal error (rad) of YADE's segment covariance, accumulated in world
    coordinates: eps (sum of segment lengths) L^2 / (lambda_2 - lambda_1), the lambdas the two
    smallest eigenvalues of our covariance. The cancellation of |x|^2 terms against the curve's
    spread is what it measures."""
    lam = sym_eigenvalues(ex["covariance"]["f64"])
    gap = max(lam[1] - lam[0], 8 * EPS * abs(lam[2]))
    P = [v["f64"] for v in ex["intersection"]["vertices"]]
    total = sum(norm(sub(P[i], P[j])) for i, j in ex["shell_curve"]["segments"])
    return EPS * total * coord_scale(ex) ** 2 / gap if gap > 0 else math.inf


def has_coplanar_faces(ex):
    return any(face["origin"] == "AB" for face in ex["intersection"]["faces"])


def origin_depth(ex):
    """Distance of the origin inside the exact intersection P_I (negative: outside).

    On a new contact YADE first tries (0,0,0) as the interior point of both grains; it is used
    when it lies at least DISTANCE_LIMIT inside both, which holds when it does so for P_I."""
    depth = math.inf
    for face in ex["intersection"]["faces"]:
        a, b, c, d = (int(x) for x in face["plane"])
        n = math.sqrt(float(a * a + b * b + c * c))
        depth = min(depth, -float(d) / n if n else -math.inf)
    return depth


def missing_reason(ex, ycase, step):
    """The named reason YADE has no contact for an exact overlap on `step` (0-based), or None."""
    if "yade_error" in ycase:
        return "not evaluated by YADE: " + ycase["yade_error"]
    V = ex["intersection"]["volume"]["f64"]
    g = ycase["grains"]
    if V <= YADE_V_MIN:
        return "V <= 1e-25 (YADE's cutoff)"
    if V >= (1 - CONTAINMENT_REL) * min(g["a"]["volume"], g["b"]["volume"]):
        return "V = min(V_A, V_B): containment, YADE drops V > min(V_A, V_B) after rounding"
    if step == 0:
        return "first evaluation failed (the new-contact path, see \"Why step 1 is off\")"
    if not ycase["steps"][0]["active"]:
        return "never established: no contact on step 1, so step 2 was again a first evaluation"
    return None


def metrics(ex, ycase, step):
    """Errors of YADE's step against the exact contact (both report a contact)."""
    s = ycase["steps"][step]
    V = ex["intersection"]["volume"]["f64"]
    n = ex["normal"]["f64"]
    m = {"vol": abs(s["penetration_volume"] - V) / V,
         "point": norm(sub(s["contact_point"], ex["contact_point"]["f64"])) / grain_scale(ycase),
         "vol_ratio": (abs(s["penetration_volume"] - V) / V) / volume_model(ex),
         "far": coord_scale(ex) > FAR * grain_scale(ycase),
         "normal_ok": ex["normal"]["status"] == "ok",
         "coplanar": has_coplanar_faces(ex),
         "angle": math.degrees(angle(s["normal"], n)),
         "flipped": dot(s["normal"], n) < 0}
    # YADE orients its normal towards B's centroid from the contact point; we orient it from
    # A's centroid to B's. A flip is explained when YADE's rule, applied to our normal, flips it.
    m["flip_explained"] = m["flipped"] and dot(n, sub(ycase["grains"]["b"]["centroid"], s["contact_point"])) < 0
    line = angle(s["normal"], [-x for x in n]) if m["flip_explained"] else angle(s["normal"], n)
    m["line_angle"] = math.degrees(line)
    m["undetermined"] = ANGLE_K * max(angle_model(ex), ANGLE_FLOOR) > MAX_ANGLE_TOL
    if m["normal_ok"] and not m["coplanar"] and not m["undetermined"]:
        m["angle_ratio"] = line / max(angle_model(ex), ANGLE_FLOOR)
    if "normal_force" in ex:
        F = ex["normal_force"]["f64"]
        Fc = [-x for x in F] if m["flip_explained"] else F
        m["force"] = norm(sub(s["normal_force"], F)) / norm(F)
        m["force_line"] = norm(sub(s["normal_force"], Fc)) / norm(F)
    return m


def step2_verdict(ex, y):
    """How tests/yade_contact.rs classifies an exact overlap on step 2: (class, detail)."""
    s = y["steps"][1]
    if not s["active"]:
        r = missing_reason(ex, y, 1)
        if r is None:
            return "disagreement", "YADE had a contact on step 1 and none on step 2"
        if r.startswith("never established"):
            return "never established", r
        if r.startswith("not evaluated"):
            return "not evaluated", r
        return "cutoff", r
    m = metrics(ex, y, 1)
    bad = []
    if m["vol_ratio"] > VOLUME_K:
        bad.append("volume error %.3g (%.3g x model)" % (m["vol"], m["vol_ratio"]))
    if m["point"] > POINT_TOL:
        bad.append("contact point error %.3g" % m["point"])
    if "angle_ratio" in m:
        if m["flipped"] and not m["flip_explained"]:
            bad.append("normal orientation differs, not by YADE's convention")
        elif m["angle_ratio"] > ANGLE_K:
            bad.append("normal angle %.3g deg (%.3g x model)" % (m["line_angle"], m["angle_ratio"]))
    if bad and m["far"]:
        return "far from the origin", "; ".join(bad)
    if bad:
        return "disagreement", "; ".join(bad)
    return "agrees", ""


# ---------------------------------------------------------------------------------------------
# statistics and formatting


def dist_row(name, vals, thresholds=True):
    v = sorted(vals)
    if not v:
        return "| %s | 0 | - | - | - | - | - | - |" % name
    counts = [str(sum(1 for x in v if x > t)) for t in THRESHOLDS] if thresholds else ["", "", ""]
    return "| %s | %d | %s | %s | %s | %s |" % (
        name, len(v), g3(quantile(v, 0.5)), g3(quantile(v, 0.9)), g3(v[-1]), " | ".join(counts))


TABLE_HEAD = ["| quantity | n | median | 90 % | max | > 1e-12 | > 1e-6 | > 1e-2 |",
              "|---|---|---|---|---|---|---|---|"]


def step_section(k, pairs, out):
    """Markdown for step k (0-based); returns the (exact, yade, metrics) of compared cases."""
    w = out.append
    w("## Step %d%s" % (k + 1, " (new contact)" if k == 0 else " (existing contact)"))
    w("")
    statuses = ["overlap", "touching", "separated", "degenerate"]
    table = {st: [0, 0, 0] for st in statuses}
    missed, ghosts = [], []
    for ex, y in pairs:
        s = y["steps"][k]
        col = 0 if s["active"] else (1 if s["real"] else 2)
        table.setdefault(ex["status"], [0, 0, 0])[col] += 1
        if ex["status"] == "overlap" and not s["active"]:
            missed.append((ex, y))
        if ex["status"] != "overlap" and s["active"]:
            ghosts.append((ex, y))
    w("Cases by our status and what YADE holds for the pair after the step:")
    w("")
    w("| our status | YADE: contact (force applied) | YADE: real interaction, no force | YADE: none |")
    w("|---|---|---|---|")
    for st in statuses + sorted(set(table) - set(statuses)):
        row = table[st]
        w("| %s | %d | %d | %d |" % (st, row[0], row[1], row[2]))
    w("")
    reasons = {}
    for ex, y in missed:
        r = missing_reason(ex, y, k) or "**no known reason**"
        reasons.setdefault(r.split(":")[0], []).append(ex)
    w("- missed contacts (we: overlap, YADE: no force): **%d**" % len(missed))
    for r in sorted(reasons):
        items = reasons[r]
        w("  - %s: %d (%s)" % (r, len(items), ", ".join(
            "`%s` V=%s" % (e["id"], g3(e["intersection"]["volume"]["f64"])) for e in items)))
    w("- ghost contacts (YADE applies a force, we: separated, touching or degenerate): **%d**%s" % (
        len(ghosts), "".join(" `%s`" % e["id"] for e, _ in ghosts)))
    w("")
    both = [(ex, y, metrics(ex, y, k)) for ex, y in pairs
            if ex["status"] == "overlap" and y["steps"][k]["active"]]
    ok = [m for _, _, m in both if m["normal_ok"]]
    nstat = {}
    for ex, _, _ in both:
        nstat[ex["normal"]["status"]] = nstat.get(ex["normal"]["status"], 0) + 1
    w("Overlap cases where YADE also has a contact: %d. Raw errors (nearest-rank quantiles):" % len(both))
    w("")
    out.extend(TABLE_HEAD)
    w(dist_row("relative volume error abs(V_yade - V) / V", [m["vol"] for _, _, m in both]))
    w(dist_row("contact point distance / min(V_A, V_B)^(1/3)", [m["point"] for _, _, m in both]))
    w(dist_row("normal angle, degrees (our normal `ok`)", [m["angle"] for m in ok]))
    w(dist_row("relative normal force error abs(F_yade - F) / abs(F)",
               [m["force"] for _, _, m in both if "force" in m]))
    w("")
    w("Our normal status there: %s (the others are fallbacks along c_B - c_A, not a fitted "
      "plane). Opposite orientation (n_yade . n < 0) among `ok` normals: %d, of which %d are "
      "explained by YADE's convention (golden/yade/README.md). The force row covers the cases that give "
      "`k_n` (%d)." % (", ".join("`%s` %d" % kv for kv in sorted(nstat.items())) or "none",
                       sum(1 for m in ok if m["flipped"]), sum(1 for m in ok if m["flip_explained"]),
                       sum(1 for _, _, m in both if "force" in m)))
    w("")
    return both


def main():
    ap = report_common.arguments(
        __doc__, exact="golden/exact/contact.json", yade="golden/yade/contact.json",
        grain_exact="golden/exact/grain.json", grain_yade="golden/yade/grain.json",
        split_cases="golden/cases/split.json", split_exact="golden/exact/split.json",
        split_yade="golden/yade/split.json", peak_exact="golden/exact/paper_peak.json",
        peak_yade="golden/yade/paper_peak.json", out="golden/yade/REPORT.md")
    args = ap.parse_args()
    import peak_report  # here, not above: it imports this module for its metrics
    _, results = load(args.exact, EXACT_FORMAT, "results")
    ydoc, ycases = load(args.yade, YADE_FORMAT, "cases")
    exact = {r["id"]: r for r in results if r.get("op") == "contact"}
    ymap = {c["id"]: c for c in ycases}
    if set(exact) != set(ymap):
        fail("the two files hold different cases: only in exact: %s; only in yade: %s"
             % (sorted(set(exact) - set(ymap))[:5], sorted(set(ymap) - set(exact))[:5]))
    pairs = [(exact[c["id"]], c) for c in ycases]  # YADE file order = case file order

    out = []
    w = out.append
    w("# YADE Polyhedra vs polyoracle: contacts")
    w("")
    w("Generated by `scripts/yade/run` (`scripts/yade/report.py`) from `golden/exact/contact.json` "
      "(exact) and `golden/yade/contact.json` (YADE %s, CGAL %s, %s). Do not edit by hand. "
      "Definitions, error models and reasons: `golden/yade/README.md`."
      % (ydoc.get("yade_version"), ydoc.get("cgal_version"), ydoc.get("real_type")))
    w("")
    w("%d cases of op `contact`. Each pair is put into YADE once (two fixed bodies) and stepped "
      "twice without moving: step 1 is YADE's first evaluation of a new contact, step 2 "
      "re-evaluates the same configuration as an existing contact. \"YADE: contact\" means a real "
      "interaction that passes Law2's test (equivalent penetration depth > 1e-18), i.e. YADE "
      "applies a force; V, contact point, normal and force are compared only then. Grain size is "
      "min(V_A, V_B)^(1/3) from YADE's grain volumes; angles are atan2(abs(a x b), a . b)."
      % len(pairs))
    w("")
    both1 = step_section(0, pairs, out)
    both2 = step_section(1, pairs, out)

    w("## Step 2 against the error models (what tests/yade_contact.rs checks)")
    w("")
    w("YADE computes in double precision in world coordinates, so its errors grow with the "
      "coordinate magnitude L (the largest coordinate of P_I). Models: relative volume error "
      "~ eps L A / V (A: surface area of P_I); normal angle ~ eps (sum of shell-curve segment "
      "lengths) L^2 / (lambda_2 - lambda_1) from our covariance (its cancellation of |x|^2 terms). "
      "The normal is compared only where our normal is `ok` and P_I has no face of origin `AB` "
      "(YADE labels a face lying in planes of both grains as one grain's only, so its shell curve "
      "differs from ours by definition); as a line where the orientation differs by YADE's "
      "convention.")
    w("")
    out.extend(TABLE_HEAD)
    near = [m for _, _, m in both2 if not m["far"]]
    w(dist_row("volume error / model (L <= %g x size)" % FAR, [m["vol_ratio"] for m in near], False))
    w(dist_row("volume error / model (all)", [m["vol_ratio"] for _, _, m in both2], False))
    w(dist_row("normal angle / model (L <= %g x size)" % FAR,
               [m["angle_ratio"] for m in near if "angle_ratio" in m], False))
    w(dist_row("normal angle / model (all)", [m["angle_ratio"] for _, _, m in both2 if "angle_ratio" in m], False))
    w(dist_row("normal angle as a line, degrees (compared normals)",
               [m["line_angle"] for _, _, m in both2 if "angle_ratio" in m]))
    w(dist_row("contact point distance / size (L <= %g x size)" % FAR, [m["point"] for m in near]))
    w("")
    w("Allowed by the test: volume <= %g x model, normal <= %g x model (at least %g rad; a normal "
      "whose allowance would exceed %g rad is not determined by YADE's double precision and is not "
      "compared), contact point <= %g x size."
      % (VOLUME_K, ANGLE_K, ANGLE_FLOOR, MAX_ANGLE_TOL, POINT_TOL))
    w("")
    verdicts = {}
    for ex, y in pairs:
        if ex["status"] == "overlap":
            c, d = step2_verdict(ex, y)
            verdicts.setdefault(c, []).append((ex["id"], d))
    w("| step-2 class of the %d exact overlaps | count |" % sum(len(v) for v in verdicts.values()))
    w("|---|---|")
    for c in ["agrees", "cutoff", "never established", "not evaluated", "far from the origin", "disagreement"]:
        w("| %s | %d |" % (c, len(verdicts.get(c, []))))
    w("")
    for c in ["far from the origin", "disagreement"]:
        for cid, d in verdicts.get(c, []):
            w("- %s: `%s`: %s" % (c, cid, d))
    w("")
    def why(ex, m):
        if m["coplanar"]:
            return "coplanar faces"
        if ex["normal"]["status"] != "ok":
            return "normal " + ex["normal"]["status"]
        return "undetermined: model %s rad, seen %s deg" % (g3(angle_model(ex)), g3(m["line_angle"]))
    excluded = [(ex["id"], why(ex, m)) for ex, _, m in both2 if "angle_ratio" not in m]
    w("Normals not compared on step 2 (%d): %s." % (len(excluded), ", ".join(
        "`%s` (%s)" % e for e in excluded) or "none"))
    w("")

    w("## Pairs YADE could not evaluate")
    w("")
    errs = [(ex, y) for ex, y in pairs if "yade_error" in y]
    if not errs:
        w("None.")
    for ex, y in errs:
        w("- `%s` (we: %s): %s" % (ex["id"], ex["status"], y["yade_error"]))
    w("")
    w("## Grains as YADE holds them")
    w("")
    built = [y for _, y in pairs if y.get("grains")]
    fewer = sum(1 for y in built for g in "ab" if y["grains"][g]["vertices_yade"] < y["grains"][g]["vertices_given"])
    shifts = [y["grains"][g]["max_vertex_shift"] for y in built for g in "ab"
              if y["grains"][g]["max_vertex_shift"] is not None and y["grains"][g]["vertices_yade"]]
    moved = ["`%s` %s (V %s, centred %s)" % (y["id"], g, g3(y["grains"][g]["volume"]), g3(y["grains"][g]["volume_centred"]))
             for y in built for g in "ab"
             if y["grains"][g]["volume_centred"] and y["grains"][g]["volume"] is not None
             and abs(y["grains"][g]["volume"] - y["grains"][g]["volume_centred"]) > 1e-12 * y["grains"][g]["volume_centred"]]
    w("YADE re-hulls each grain, centres it on its centroid and rotates it to principal axes; its "
      "world-frame vertices then differ from the given ones by rounding: at most %s here. %d of "
      "%d grains have fewer vertices in YADE than given (points that are not vertices of the hull, "
      "or vertices removed by YADE's merge of nearly coplanar faces). Grains whose YADE volume "
      "changes when the same vertices are moved to the origin (the face merge depends on the "
      "distance from the origin): %s." % (g3(max(shifts) if shifts else None), fewer, 2 * len(built),
                                          ", ".join(moved) or "none"))
    w("")

    w("## Worst %d cases of step 1 by volume error" % WORST)
    w("")
    w("| case | exact V | YADE V step 1 | rel. error step 1 | rel. error step 2 | angle step 1 (deg) "
      "| point dist. step 1 | origin inside P_I |")
    w("|---|---|---|---|---|---|---|---|")
    worst = sorted(both1, key=lambda t: (-t[2]["vol"], t[0]["id"]))[:WORST]
    for ex, y, m in worst:
        s2 = y["steps"][1]
        e2 = metrics(ex, y, 1)["vol"] if s2["active"] else None
        w("| `%s` | %s | %s | %s | %s | %s | %s | %s |" % (
            ex["id"], g3(ex["intersection"]["volume"]["f64"]), g3(y["steps"][0]["penetration_volume"]),
            g3(m["vol"]), g3(e2) if e2 is not None else "no contact", g3(m["angle"]), g3(m["point"]),
            "yes" if origin_depth(ex) > YADE_DISTANCE_LIMIT else "no"))
    w("")
    hint = [m["vol"] for ex, _, m in both1 if origin_depth(ex) > YADE_DISTANCE_LIMIT]
    nohint = [m["vol"] for ex, _, m in both1 if not origin_depth(ex) > YADE_DISTANCE_LIMIT]
    w("Step 1 relative volume error split by whether the origin lies more than 2e-11 inside P_I "
      "(then YADE uses it as the interior point, see below):")
    w("")
    out.extend(TABLE_HEAD)
    w(dist_row("origin inside P_I", hint))
    w(dist_row("origin not inside P_I", nohint))
    w("")
    w("## Why step 1 is off")
    w("")
    w("YADE's `Ig2_Polyhedra_Polyhedra_PolyhedraGeom` computes A ∩ B by duality: it needs a point "
      "inside both grains, translates it to the origin, maps every face plane a.x + d <= 0 to the "
      "dual point -a/d, takes the convex hull, dualises back and hulls again (CGAL Epick: exact "
      "predicates, double constructions). For an existing contact the interior point is the "
      "contact point of the previous step, the centroid of the last intersection, deep inside "
      "it: the dual points are well scaled and the result agrees with the exact one to the "
      "rounding models above (step 2). A new contact has no previous point: YADE tries (0,0,0) "
      "and, when that is not inside both grains, searches the vertices of A, then of B, for a "
      "point 20 x DISTANCE_LIMIT = 4e-10 from a vertex towards the grain's centroid, then points "
      "near edge/face crossings. A point 4e-10 from a vertex is 4e-10 from the planes through "
      "that vertex, so their dual points are ~1e10 times farther out than the others: the dual "
      "hull is ill-conditioned, nearly coplanar dual points are mis-hulled, and faces of P_I are "
      "lost or wrong; when no interior point is found the contact is missed altogether. The "
      "table above shows it: where the origin is inside P_I, step 1 is as good as step 2. In a "
      "simulation this is one step of a contact's life, but it is the step that decides whether "
      "a contact starts. Which vertex is used depends on the vertex order of CGAL's hull, which "
      "depends on heap addresses (golden/yade/README.md, \"Reproducibility\").")
    w("")
    out.extend(grain_report.section(args.grain_exact, args.grain_yade))
    out.extend(split_report.section(args.split_cases, args.split_exact, args.split_yade))
    out.extend(peak_report.section(args.peak_exact, args.peak_yade))
    text = "\n".join(out) + "\n"
    tmp = "%s.tmp.%d" % (args.out, os.getpid())
    with open(tmp, "w") as fh:
        fh.write(text)
    os.replace(tmp, args.out)
    sys.stderr.write("report.py: wrote %s\n" % args.out)


if __name__ == "__main__":
    main()
