# What YADE's crushing engines make of the golden split cases: PolyhedraSplitter (the von Mises
# criterion, two planes) on the `yade_von_mises` cases and SplitPolyTauMax (shear test, then normal
# test, one plane) on the `tau_max` cases, with the case's contact points and forces prescribed.
#
#     scripts/yade/run      # the normal way: pinned, reproducible
#     yade -n -x -j1 -f2 scripts/yade/split.py golden/cases/split.json golden/exact/split.json OUT.json
#
# Which cases (the rest is listed under `skipped` with the reason): criterion yade_von_mises or
# tau_max; YADE's strength form, i.e. alpha = 1 (YADE has no size exponent: its f_t is
# 1000 strength / r_eq for PolyhedraSplitter, 1e6 strength / r_eq for both tests of
# SplitPolyTauMax, r_eq in m), so f0 r0 maps to YADE's `strength` (and `strengthTau`); YADE's gap
# (the case's gap is the default 1/50000000 m, YADE's 2 SPLITTER_GAP, or the f64 2e-8); status ok in
# golden/exact/split.json (not degenerate, not undecided).
#
# How the loads are prescribed (YADE's splitters read only the real interactions of the scene:
# S = sum over interactions of -+ (normalForce + shearForce) (contactPoint - pos)^T, the force
# counted + on id2 and - on id1, Polyhedra_splitter.cpp getStressForEachBody):
#   - the grain is polyhedra_utils.polyhedra(mat, v=<f64 vertices>, fixed=True, seed=1, color),
#     mat a PolyhedraMat with IsSplitable=True, density 1 and the mapped strengths;
#   - per contact one auxiliary body, a copy of the grain shifted by a quarter of its size (so
#     that it overlaps: Ig2_Polyhedra_Polyhedra_PolyhedraGeom refuses to create the geometry of
#     disjoint bodies, even when forced), of a non-splittable material; utils.createInteraction
#     with the InteractionLoop functors makes the interaction real;
#   - then geom.contactPoint := the case's point, phys.normalForce := the case's force with the
#     sign that makes it act on the grain (- if the grain is id1), phys.shearForce := 0 (all three
#     are writable from Python);
#   - O.engines = [the splitter(iterPeriod=1, initRun=True)] alone, one O.step(): no collider,
#     no law, no integrator: nothing else touches the interactions or the bodies.
# Recorded: YADE's grain volume and position (the stress is taken about this position, not the
# exact centroid), the criterion values recomputed in Python from the same S and volume
# (numpy.linalg.eigvalsh, so within rounding of what Eigen gave YADE: for the report's near-
# threshold analysis only), whether new bodies appeared, and every piece's volume
# (shape.GetVolume()), centroid (state.pos) and vertex count, in YADE's order: PolyhedraSplitter
# [the parent (below 1, below 2), the 3rd new body (below 1, above 2), the 1st (above 1, below 2),
# the 2nd (above 1, above 2)] (SplitPolyhedraDouble), SplitPolyTauMax [the parent (below), the new
# body (above)]; "below" is relative to YADE's own normal, whose sign is Eigen's, so the pieces
# are matched with ours by their centroids (tests/yade_split.rs).
#
# Each case runs in its own forked child (isolate.py, as grain.py): a crash costs one case and
# every case starts from the same heap. Writes OUT.json (format polyoracle-yade-split/1,
# golden/yade/README.md) atomically. Standard library (and YADE's numpy) only.

import json
import math
import os
import sys
from fractions import Fraction

_IMPORTED = __name__ == "split"

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0] if sys.argv and sys.argv[0] else __file__)))
import common  # noqa: E402  (same directory)
import isolate  # noqa: E402  (same directory)

import numpy  # noqa: E402
from yade import *  # noqa: F401,F403,E402 -- O, PolyhedraMat, engines, Vector3
from yade import polyhedra_utils, utils  # noqa: E402
from yade.minieigenHP import Vector3  # noqa: E402

common.quiet()

FORMAT = "polyoracle-yade-split/1"
CASES_FORMAT = "polyoracle-cases/1"
RESULTS_FORMAT = "polyoracle-results/1"
YADE_GAP = Fraction(1, 50000000)  # 2 x SPLITTER_GAP (Polyhedra_support.cpp), our default
DEFAULTS = {"f0": Fraction(500000000), "r0": Fraction(1, 1000), "alpha": Fraction(1)}


def exact(v, where):
    """The exact rational of an input number (as the case reader takes it)."""
    if isinstance(v, bool) or not isinstance(v, (int, float, str)):
        raise isolate.InputError("%s: expected a number, got %r" % (where, v))
    if isinstance(v, str):
        try:
            return Fraction(v)
        except ValueError:
            raise isolate.InputError("%s: not a rational %r" % (where, v))
    if isinstance(v, float) and not math.isfinite(v):
        raise isolate.InputError("%s: not finite" % where)
    return Fraction(v)


def f64s(p, where):
    if not isinstance(p, list) or len(p) != 3:
        raise isolate.InputError("%s: expected [x, y, z]" % where)
    return [float(exact(x, "%s[%d]" % (where, i))) for i, x in enumerate(p)]


def strength(case, key):
    s = dict(DEFAULTS)
    for k, v in case.get(key, {}).items():
        s[k] = exact(v, "case %s: field %s.%s" % (case["id"], key, k))
    return s


def read_cases(cases_path, exact_path):
    try:
        with open(cases_path) as fh:
            cases = json.load(fh)
        with open(exact_path) as fh:
            results = json.load(fh)
    except (OSError, ValueError) as e:
        raise isolate.InputError(str(e))
    if cases.get("format") != CASES_FORMAT or results.get("format") != RESULTS_FORMAT:
        raise isolate.InputError("%s, %s: expected %s and %s" % (cases_path, exact_path, CASES_FORMAT,
                                                                  RESULTS_FORMAT))
    by_id = {r["id"]: r for r in results["results"]}
    items, skipped = [], []
    for c in cases["cases"]:
        cid = c["id"]
        if c.get("op") != "split":
            raise isolate.InputError("case %s: op is not split" % cid)
        crit = c.get("criterion", "paper")
        r = by_id.get(cid)
        if r is None:
            raise isolate.InputError("case %s: no result in %s" % (cid, exact_path))
        st, sst = strength(c, "strength"), (strength(c, "shear_strength") if "shear_strength" in c else None)
        gap = exact(c["gap"], "case %s: field gap" % cid) if "gap" in c else None
        reason = None
        if crit not in ("yade_von_mises", "tau_max"):
            reason = "criterion %s (YADE has no such splitter)" % crit
        elif r["status"] != "ok":
            reason = "status %s" % r["status"]
        elif st["alpha"] != 1 or (sst is not None and sst["alpha"] != 1):
            reason = "alpha != 1 (YADE's strength is 1 / r_eq)"
        elif gap is not None and gap != YADE_GAP and float(gap) != 2e-8:
            reason = "gap %s m (YADE's is 2e-8 m)" % gap
        if reason:
            skipped.append({"id": cid, "reason": reason})
            continue
        if crit == "yade_von_mises":
            engine, s, stau = "PolyhedraSplitter", float(st["f0"] * st["r0"] / 1000), -1.0
        else:
            engine, s = "SplitPolyTauMax", float(st["f0"] * st["r0"] / 1000000)
            stau = -1.0 if sst is None else float(sst["f0"] * sst["r0"] / 1000000)
        items.append({
            "id": cid, "criterion": crit, "engine": engine, "strength": s, "strengthTau": stau,
            "vertices": [f64s(v, "case %s: field vertices[%d]" % (cid, i)) for i, v in enumerate(c["vertices"])],
            "contacts": [[f64s(x["point"], "case %s: field contacts[%d].point" % (cid, i)),
                          f64s(x["force"], "case %s: field contacts[%d].force" % (cid, i))]
                         for i, x in enumerate(c["contacts"])]})
    return items, {"skipped": skipped}


def vec(v):
    return [float(x) for x in v]


def run_case(item, stage):
    stage("building the grain")
    mat = PolyhedraMat(IsSplitable=True, strength=item["strength"], strengthTau=item["strengthTau"], density=1.0)
    aux = PolyhedraMat(IsSplitable=False, density=1.0)
    O.materials.append(mat)
    O.materials.append(aux)
    verts = item["vertices"]
    g = polyhedra_utils.polyhedra(mat, v=verts, fixed=True, seed=1, color=common.GREY)
    gid = O.bodies.append(g)
    volume, pos = g.shape.GetVolume(), g.state.pos
    lo = [min(v[k] for v in verts) for k in range(3)]
    hi = [max(v[k] for v in verts) for k in range(3)]
    size = max(hi[k] - lo[k] for k in range(3))
    O.engines = [InteractionLoop([Ig2_Polyhedra_Polyhedra_PolyhedraGeom()],
                                 [Ip2_PolyhedraMat_PolyhedraMat_PolyhedraPhys()],
                                 [Law2_PolyhedraGeom_PolyhedraPhys_Volumetric()])]
    S = numpy.zeros((3, 3))
    for k, (pt, force) in enumerate(item["contacts"]):
        stage("making interaction %d" % k)
        made = None
        for shift in ((0.25, 0.15, 0.1), (-0.2, 0.25, -0.15), (0.1, -0.2, 0.25), (0.05, 0.05, 0.05)):
            t = polyhedra_utils.polyhedra(aux, v=[[v[i] + shift[i] * size for i in range(3)] for v in verts],
                                          fixed=True, seed=1, color=common.GREY)
            tid = O.bodies.append(t)
            try:
                made = utils.createInteraction(gid, tid)
                break
            except RuntimeError:
                O.bodies.erase(tid)
        if made is None:
            raise RuntimeError("case %s: no interaction for contact %d" % (item["id"], k))
        sign = -1.0 if made.id1 == gid else 1.0
        made.geom.contactPoint = Vector3(*pt)
        made.phys.normalForce = Vector3(*[sign * x for x in force])
        made.phys.shearForce = Vector3(0, 0, 0)
        # The same sum as getStressForEachBody, for the record.
        f = numpy.array(force)
        S += numpy.outer(f, numpy.array(pt) - numpy.array(pos))
    S = (S + S.T) / 2
    ev = sorted(numpy.linalg.eigvalsh(S) / volume)
    r_eq = (volume * 3.0 / 4.0 / math.pi) ** (1.0 / 3.0)
    if item["engine"] == "PolyhedraSplitter":
        view = {"sigma_vm": math.sqrt(((ev[0] - ev[1]) ** 2 + (ev[0] - ev[2]) ** 2 + (ev[1] - ev[2]) ** 2) / 2),
                "f_t": item["strength"] / (r_eq / 1000.0)}
        engine = PolyhedraSplitter(iterPeriod=1, initRun=True)
    else:
        view = {"tau": 0.5 * abs(ev[2] - ev[0]), "f_tau": item["strengthTau"] / (r_eq / 1000.0) * 1000
                if item["strengthTau"] > 0 else None,
                "sigma_n": max(abs(x) for x in ev), "f_n": item["strength"] * 1000 / (r_eq / 1000.0)}
        engine = SplitPolyTauMax(iterPeriod=1, initRun=True)
    view["eigenvalues"] = [float(x) for x in ev]
    last = len(O.bodies) - 1
    O.engines = [engine]
    stage("splitting")
    O.step()
    new = [b.id for b in O.bodies if b is not None and b.id > last]
    if item["engine"] == "PolyhedraSplitter":
        order = [gid] + ([new[2], new[0], new[1]] if len(new) == 3 else new)
    else:
        order = [gid] + new
    stage("reading the pieces")
    pieces = []
    if new:
        for i in order:
            b = O.bodies[i]
            pieces.append({"volume": float(b.shape.GetVolume()), "centroid": vec(b.state.pos),
                           "vertices": len(b.shape.v)})
    return {"id": item["id"], "criterion": item["criterion"], "engine": item["engine"],
            "strength": item["strength"], "strengthTau": item["strengthTau"],
            "volume": float(volume), "pos": vec(pos), "yade": view, "split": bool(new),
            "new_bodies": len(new), "pieces": pieces}


def main(argv):
    if len(argv) != 4:
        sys.stderr.write("usage: %s CASES.json EXACT.json OUT.json (YADE's python; see the header)\n" % argv[0])
        return 2
    cases_path, exact_path, out = argv[1], argv[2], argv[3]
    info, outcomes = isolate.run_in(out + ".split.d", lambda: read_cases(cases_path, exact_path), run_case)
    done = isolate.results(outcomes, "split.py", lambda item: "case %s" % item["id"],
                           lambda item, why: {"id": item["id"], "criterion": item["criterion"],
                                              "engine": item["engine"], "yade_error": why})
    doc = {"format": FORMAT, **common.versions(), "splitter_gap": 1e-8, "skipped": info["skipped"],
           "cases": done}
    common.write_rendered(out, doc, "cases")
    nsplit = sum(1 for c in done if c.get("split"))
    sys.stderr.write("split.py: %d case(s) written to %s (%d split, %d skipped, %d not evaluated)\n"
                     % (len(done), out, nsplit, len(info["skipped"]), sum(1 for c in done if "yade_error" in c)))
    return 0


if not _IMPORTED:
    common.entry(main, "split.py", isolate.InputError)
