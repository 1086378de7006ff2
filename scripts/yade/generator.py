# 200 grains from YADE's own random polyhedron generator, graded like polyoracle's ballast A.
#
#     scripts/yade/run      # the normal way: pinned, reproducible
#     yade -n -x -j1 -f2 scripts/yade/generator.py OUT.json  # launcher: another heap layout
#     PYTHONPATH=/usr/lib/x86_64-linux-gnu/yade-double/py OMP_NUM_THREADS=1 \
#         /usr/bin/python3.11 scripts/yade/generator.py OUT.json
#
# Writes OUT.json (format polyoracle-grain-vertices/1, golden/yade/README.md): the world-frame
# vertices (f64, metres) of each grain, for the comparison of our grains' statistics with
# YADE's on an equal number of grains (scripts/grain_statistics).
#
# YADE's generator (2023.02a, pkg/dem/Polyhedra.cpp, Polyhedra::GenerateRandomGeometry, called
# by `polyhedra_utils.polyhedra(material, size=..., seed=...)` when no vertices are given):
#   srand(seed); nuclei: the first at (5, 5, 5), then candidates uniform in [2.5, 7.5]^3 (C
#   rand() / RAND_MAX) accepted when farther than 0.75 from every accepted one, until 500
#   consecutive rejections ("gives approximate mean mutual distance 1"); the grain is the
#   Voronoi cell of (5, 5, 5) (the duals of its incident Delaunay cells, CGAL); its vertices are
#   multiplied per axis by `size` ("Size of the grain in meters - x,y,z - before random
#   rotation"), then rotated by a random unit quaternion (4 components rand()/RAND_MAX,
#   normalised); a cell with fewer than 8 vertices is redrawn with seed = rand(). Initialize then
#   hulls it, merges nearly coplanar faces, and redraws it (seed = rand()) when its volume is
#   below 1/1.75 of the ellipsoid with diameters `size`; the shape is centred (body position 0)
#   and rotated into its principal frame (body orientation = principal frame -> world).
#   polyhedra() seeds Python's `random` with `seed` and passes random.randint(0, 1e6) as the C
#   seed. So `size` is a scale of a cell whose extent is about 1.2-1.7 (sieve size 0.99-1.30,
#   measured below) at size 1: a grain of `size` s is not a grain of sieve size s.
#
# What this script calls, per grain i = 0..199 (all in a forked child per grain, isolate.py):
#   1. b = polyhedra_utils.polyhedra(mat, size=Vector3(1, 1, 1), seed=SEED_BASE + i, color=GREY)
#      and s0 = the sieve size of its world-frame vertices (src/geometry/sieve.rs: min over the
#      1120 frames of the intermediate width; evaluated here in f64);
#   2. d = the target sieve size, uniform in [37.5, 50] mm (Python's random.Random(GRADING_SEED),
#      one draw per grain, in order), as polyoracle grades its ballast A grains (grading
#      [3/80, 1/20] m: sieve sizes uniform in the interval);
#   3. b = polyhedra_utils.polyhedra(mat, size=Vector3(t, t, t), seed=SEED_BASE + i, color=GREY)
#      with t = d / s0: the same nuclei and rotation (they do not depend on `size`), the cell
#      scaled uniformly by t, so its sieve size is d up to rounding (checked: within 1e-9).
# The vertices written are position + orientation x local vertex of the body of step 3.
# fillBox is not used: it draws the three components of `size` independently (random aspect
# ratios unless `ratio` is given), keeps only the grains that fit without overlap at a random
# place in a box (which favours small grains), and needs the box filled to get 200 grains.
# Standard library only, besides YADE.

import math
import os
import random
import sys

_IMPORTED = __name__ == "generator"

# The directory of this file; under the `yade` launcher __file__ is the launcher's, argv[0] ours.
sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0] if sys.argv and sys.argv[0] else __file__)))
import common  # noqa: E402  (same directory)
import isolate  # noqa: E402  (same directory)

import yade.config  # noqa: E402
from yade import *  # noqa: F401,F403,E402 -- O, PolyhedraMat
from yade import libVersions, polyhedra_utils  # noqa: E402
from yade.minieigenHP import Vector3  # noqa: E402

common.quiet()

FORMAT = "polyoracle-grain-vertices/1"
GRAINS = 200
# Ballast A (Lim & McDowell 2005, the paper's oedometer test): sieve sizes 37.5-50 mm; polyoracle's
# golden ballast grains use the grading [3/80, 1/20] m.
GRADING = (0.0375, 0.05)  # m
GRADING_SEED = 2014
SEED_BASE = 1
# The sieve size of step 3 must be the target within this (relative): the scaled cell is the
# same cell, so only rounding separates them.
SIEVE_REL_TOL = 1e-9
FRAME_RANGE = 3


def frames():
    """The 1120 frames of src/geometry/sieve.rs, in its order: rows of R(q)/|q|^2 for every
    integer quaternion q in [-3, 3]^4, primitive, first non-zero component positive."""
    out = []
    r = range(-FRAME_RANGE, FRAME_RANGE + 1)
    for a in r:
        for b in r:
            for c in r:
                for d in r:
                    q = (a, b, c, d)
                    first = next((x for x in q if x != 0), None)
                    if first is None or first < 0 or math.gcd(math.gcd(a, b), math.gcd(c, d)) != 1:
                        continue
                    n = a * a + b * b + c * c + d * d
                    rows = [(a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)),
                            (2 * (b * c + a * d), a * a - b * b + c * c - d * d, 2 * (c * d - a * b)),
                            (2 * (b * d - a * c), 2 * (c * d + a * b), a * a - b * b - c * c + d * d)]
                    out.append([(x / n, y / n, z / n) for x, y, z in rows])
    assert len(out) == 1120, len(out)
    return out


FRAMES = frames()


def sieve_size(verts):
    """min over FRAMES of the intermediate width of the points (f64)."""
    best = math.inf
    for fr in FRAMES:
        w = []
        for rx, ry, rz in fr:
            p = [rx * x + ry * y + rz * z for x, y, z in verts]
            w.append(max(p) - min(p))
        w.sort()
        best = min(best, w[1])
    return best


def targets():
    """Target sieve sizes, uniform in GRADING, one per grain (metres)."""
    rng = random.Random(GRADING_SEED)
    lo, hi = GRADING
    return [lo + (hi - lo) * rng.random() for _ in range(GRAINS)]


def c_seed(seed):
    """The seed polyhedra_utils.polyhedra passes to the C generator for a Python seed."""
    rng = random.Random(seed)
    return rng.randint(0, 1000000)


def world_vertices(b):
    pos, ori = b.state.pos, b.state.ori
    return [[float(x) for x in pos + ori * vl] for vl in b.shape.v]


def make(item, stage):
    """(In a forked child.) Steps 1-3 of the header for one grain."""
    O.reset()
    mat = PolyhedraMat()
    O.materials.append(mat)
    seed = item["seed"]
    stage("generating the unit grain")
    unit = polyhedra_utils.polyhedra(mat, size=Vector3(1, 1, 1), seed=seed, color=common.GREY)
    v1 = world_vertices(unit)
    s0 = sieve_size(v1)
    t = item["target"] / s0
    stage("generating the graded grain")
    b = polyhedra_utils.polyhedra(mat, size=Vector3(t, t, t), seed=seed, color=common.GREY)
    sh = b.shape
    v = world_vertices(b)
    s = sieve_size(v)
    V = float(sh.GetVolume())
    if not (V > 0 and all(math.isfinite(x) for p in v for x in p)):
        raise RuntimeError("grain %d: YADE made an unusable grain (volume %r)" % (item["index"], V))
    return {"index": item["index"], "seed": seed, "c_seed": c_seed(seed), "c_seed_used": int(sh.seed),
            "size": t, "target_sieve_size": item["target"], "sieve_size": s,
            "unit_sieve_size": s0, "unit_extent": [float(x) for x in polyhedra_utils.SizeOfPolyhedra(unit.shape)],
            "yade_sieve_size": float(polyhedra_utils.SieveSize(sh)), "volume": V,
            "unit_volume": float(unit.shape.GetVolume()), "vertices_unit": len(v1),
            "faces": len(sh.GetSurfaces()), "vertices": v}


def median(xs):
    xs = sorted(xs)
    n = len(xs)
    return (xs[(n - 1) // 2] + xs[n // 2]) / 2


def main(argv):
    if len(argv) != 2:
        sys.stderr.write("usage: %s OUT.json (YADE's python; see the header)\n" % argv[0])
        return 2
    out = argv[1]
    items = [{"index": i, "seed": SEED_BASE + i, "target": d} for i, d in enumerate(targets())]
    _, outcomes = isolate.run_in(out + ".grains.d", lambda: (items, None), make)
    grains, bad = [], []
    for item, o in outcomes:
        if "crash" in o:
            bad.append("grain %d (seed %d): YADE crashed (%s)" % (item["index"], item["seed"], o["crash"]))
            continue
        g = o["result"]
        if abs(g["sieve_size"] / g["target_sieve_size"] - 1) > SIEVE_REL_TOL:
            bad.append("grain %d: sieve size %r, target %r" % (g["index"], g["sieve_size"], g["target_sieve_size"]))
        grains.append(g)
    for b in bad:
        sys.stderr.write("generator.py: %s\n" % b)
    if bad:
        return 1
    vers = libVersions.getAllVersionsCpp()
    source = ("YADE %s (%s, CGAL %s) random polyhedra: polyhedra_utils.polyhedra(PolyhedraMat(), "
              "size=Vector3(t, t, t), seed=%d + index, color=[0.5, 0.5, 0.5]), t chosen per grain so "
              "that the sieve size (src/geometry/sieve.rs, in f64) is target_sieve_size, drawn "
              "uniformly in [0.0375, 0.05] m by Python's random.Random(%d); world-frame vertices "
              "(metres); scripts/yade/generator.py, golden/yade/README.md"
              % (yade.config.version, yade.config.highPrecisionName, vers.get("cgal", [None, None])[1],
                 SEED_BASE, GRADING_SEED))
    doc = {"format": FORMAT, "source": source, "grains": []}
    # Each grain: index and vertices (the format), then what was called and measured.
    for g in grains:
        doc["grains"].append({"index": g["index"], "vertices": g["vertices"], "seed": g["seed"],
                              "size": g["size"], "target_sieve_size": g["target_sieve_size"],
                              "sieve_size": g["sieve_size"], "volume": g["volume"], "faces": g["faces"]})
    common.write_rendered(out, doc, "grains")
    # Sanity print: what YADE's `size` means, and the grains.
    ratio = [g["unit_sieve_size"] for g in grains]
    ext = [max(g["unit_extent"]) for g in grains]
    ysv = [g["yade_sieve_size"] / g["sieve_size"] for g in grains]
    redrawn = sum(1 for g in grains if g["c_seed_used"] != g["c_seed"])
    deq = [(6 * g["volume"] / math.pi) ** (1 / 3) for g in grains]
    nv = [len(g["vertices"]) for g in grains]
    nf = [g["faces"] for g in grains]
    sys.stderr.write(
        "generator.py: %d grains written to %s. At size 1: sieve size %.3f..%.3f (median %.3f), "
        "largest principal-frame extent %.3f..%.3f (median %.3f), volume median %.3f; redrawn by YADE "
        "(seed changed): %d. Graded: sieve size %.2f..%.2f mm, equivalent-sphere diameter %.1f..%.1f "
        "mm (median %.1f), vertices %d..%d (median %g), faces %d..%d (median %g); YADE's own SieveSize "
        "/ ours %.3f..%.3f (median %.3f)\n"
        % (len(grains), out, min(ratio), max(ratio), median(ratio), min(ext), max(ext), median(ext),
           median([g["unit_volume"] for g in grains]), redrawn,
           1e3 * min(g["sieve_size"] for g in grains), 1e3 * max(g["sieve_size"] for g in grains),
           1e3 * min(deq), 1e3 * max(deq), 1e3 * median(deq), min(nv), max(nv), median(nv),
           min(nf), max(nf), median(nf), min(ysv), max(ysv), median(ysv)))
    return 0


if not _IMPORTED:
    common.entry(main, "generator.py", isolate.InputError)
