# What YADE's Polyhedra makes of the golden grains: volume, centroid, principal inertia.
#
#     scripts/yade/run      # the normal way: pinned, reproducible
#     yade -n -x -j1 -f2 scripts/yade/grain.py golden/exact/grain.json OUT.json  # launcher: another heap layout
#     PYTHONPATH=/usr/lib/x86_64-linux-gnu/yade-double/py OMP_NUM_THREADS=1 \
#         /usr/bin/python3.11 scripts/yade/grain.py golden/exact/grain.json OUT.json
#
# For every result of op `grain` in the results file (format polyoracle-results/1, written by
# `polyoracle golden`) it builds one YADE body from the f64 values of the grain's vertices,
# exactly as a YADE user would:
#
#     polyhedra_utils.polyhedra(mat, v=<f64 vertices>, fixed=True, seed=1, color=GREY)
#
# with a PolyhedraMat of density 1, and records what YADE holds for it. Writes OUT.json (format
# polyoracle-yade-grain/1, golden/yade/README.md) atomically. What polyhedra() does, read from
# YADE 2023.02a (py/yade/polyhedra_utils.py, pkg/dem/Polyhedra.cpp, Polyhedra_support.cpp):
#   - Polyhedra(v=...) hulls the points (CGAL convex_hull_3, Epick: exact predicates, double
#     constructions), merges adjacent faces whose normalised plane 4-vectors differ by less than
#     1e-9 (squared norm; `Simplify`), computes volume and centroid by a fan of tetrahedra from
#     the first vertex in world coordinates, moves the vertices to the centroid, sums the
#     inertia tensor over tetrahedra (origin, face triangle), and, unless its off-diagonal
#     entries sum to less than 1e-13 in absolute value, rotates the vertices into the principal
#     frame (Eigen's SelfAdjointEigenSolver: moments ascending, eigenvectors in the columns of
#     the orientation's rotation matrix);
#   - the body gets state.mass = density * GetVolume(), state.inertia = density * GetInertia()
#     (the principal moments, in the order of the local axes), state.ori = GetOri() (local
#     principal frame -> world), state.pos = GetCentroid() (the world centroid: only random
#     shapes are re-centred at the origin).
# With density 1 the mass is the volume and the inertia the unit-density inertia, as ours.
# So `volume` below is shape.GetVolume() (state.mass is checked equal to it), `centroid` is
# state.pos, `inertia` is state.inertia in YADE's axis order and `moments` the same sorted
# ascending, `axes[k]` the world direction of the local axis of moments[k] (a column of
# state.ori's rotation matrix), `orientation` = state.ori as [w, x, y, z].
#
# Scale probe: the same grain is also built scaled by every power of two 2^-k (k >= 1) that puts
# its equivalent-sphere diameter between 5 cm and 0.5 mm. The scaling is exact in binary, so the
# exact values scale exactly; it probes YADE's absolute tolerances (`scale_probe` below).
#
# Each grain runs in its own forked child (isolate.py): a YADE crash costs only that grain, and
# every grain starts from the same heap state, so runs are reproducible (scripts/yade/run pins
# the rest). The body is not stepped: nothing here depends on an engine.
#
# Input numbers: a JSON number is the nearest f64 of its text (Python's json module rounds
# correctly); the `f64` values of the results file are exactly the correctly rounded vertices.
# Standard library only, besides YADE.

import json
import math
import os
import sys

# `from yade import *` rebinds __name__ (to "yade"): remember first whether this file was
# imported as a module (tests, experiments) rather than run.
_IMPORTED = __name__ == "grain"

# The directory of this file; under the `yade` launcher __file__ is the launcher's, argv[0] ours.
sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0] if sys.argv and sys.argv[0] else __file__)))
import common  # noqa: E402  (same directory)
import isolate  # noqa: E402  (same directory)
from common import real, vec  # noqa: E402

from yade import *  # noqa: F401,F403,E402 -- O, PolyhedraMat (the launcher defines them too)
from yade import polyhedra_utils  # noqa: E402

common.quiet()

FORMAT = "polyoracle-yade-grain/1"
RESULTS_FORMAT = "polyoracle-results/1"
# Unit density: mass = volume, inertia = the unit-density inertia of golden/exact (YADE's
# PolyhedraMat default is 1000 kg/m^3).
DENSITY = 1.0
# Range of equivalent-sphere diameters (m) of the scale probe (scale_probe below): from a ballast
# grain down to a coarse sand grain.
PROBE_DEQ_MAX = 0.05
PROBE_DEQ_MIN = 5e-4


def number(v, where):
    """f64 of a JSON number (an f64 value of a results file)."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise isolate.InputError("%s: expected a number, got %r" % (where, v))
    x = float(v)
    if not math.isfinite(x):
        raise isolate.InputError("%s: not finite" % where)
    return x


def read_grains(src):
    """The grains of a results file: [{"id", "vertices"} or {"id", "skip"}], and a summary."""
    try:
        with open(src) as fh:
            doc = json.load(fh)
    except (OSError, ValueError) as e:
        raise isolate.InputError("%s: %s" % (src, e))
    if doc.get("format") != RESULTS_FORMAT:
        raise isolate.InputError("%s: format is %r, expected %s" % (src, doc.get("format"), RESULTS_FORMAT))
    items, other = [], 0
    for r in doc["results"]:
        if r.get("op") != "grain":
            other += 1
            continue
        gid = r.get("id")
        if r.get("status") != "ok":
            items.append({"id": gid, "skip": "status %r in the results file: no polyhedron" % r.get("status")})
            continue
        try:
            raw = r["polyhedron"]["vertices"]
        except (KeyError, TypeError):
            raise isolate.InputError("result %s: field polyhedron.vertices missing" % gid)
        verts = []
        for i, v in enumerate(raw):
            p = v.get("f64") if isinstance(v, dict) else None
            if not isinstance(p, list) or len(p) != 3:
                raise isolate.InputError("result %s: field polyhedron.vertices[%d].f64: expected [x,y,z]" % (gid, i))
            verts.append([number(c, "result %s: field polyhedron.vertices[%d].f64[%d]" % (gid, i, j))
                          for j, c in enumerate(p)])
        items.append({"id": gid, "vertices": verts})
    return items, {"other_ops": other}


def run_grain(item, stage):
    """(In a forked child.) What YADE holds for one grain."""
    gid = item["id"]
    if "skip" in item:
        return {"id": gid, "yade_error": item["skip"]}
    given = item["vertices"]
    O.reset()
    mat = PolyhedraMat()
    mat.density = DENSITY
    O.materials.append(mat)
    stage("building the body")
    b = polyhedra_utils.polyhedra(mat, v=[list(p) for p in given], fixed=True, seed=1, color=common.GREY)
    O.bodies.append(b)
    stage("reading the body")
    sh, st = b.shape, b.state
    V = sh.GetVolume()
    pos, ori = st.pos, st.ori
    vals = [V, st.mass] + list(pos) + list(st.inertia) + list(tuple(ori))
    if not all(math.isfinite(float(x)) for x in vals) or not V > 0:
        return {"id": gid, "vertices_given": len(given), "vertices_yade": len(sh.v),
                "yade_error": "YADE made the grain unusable: volume %r, %d vertices, position %r"
                              % (float(V), len(sh.v), tuple(float(x) for x in pos))}
    if float(st.mass) != float(V) * DENSITY:
        raise RuntimeError("grain %s: mass %r is not density x volume %r" % (gid, float(st.mass), float(V)))
    inertia = [float(x) for x in st.inertia]
    rot = ori.toRotationMatrix()
    cols = [[float(rot[i][k]) for i in range(3)] for k in range(3)]
    order = sorted(range(3), key=lambda k: (inertia[k], k))
    q = tuple(ori)  # minieigen order: x, y, z, w
    rec = {"id": gid, "vertices_given": len(given), "vertices_yade": len(sh.v),
           "faces_yade": len(sh.GetSurfaces()),
           "volume": real(V), "mass": real(st.mass), "centroid": vec(pos),
           "inertia": [real(x) for x in inertia], "moments": [real(inertia[k]) for k in order],
           "axes": [vec(cols[k]) for k in order],
           "orientation": [real(q[3]), real(q[0]), real(q[1]), real(q[2])],
           "identity_orientation": tuple(float(x) for x in q) == (0.0, 0.0, 0.0, 1.0),
           "max_vertex_shift": real(common.max_vertex_shift(b, given))}
    rec["scale_probe"] = scale_probe(mat, given, float(V), stage)
    return rec


def scale_probe(mat, given, volume, stage):
    """The same grain scaled by 2^-k, for every k >= 1 that puts its equivalent-sphere diameter
    in [PROBE_DEQ_MIN, PROBE_DEQ_MAX] (metres). Scaling by a power of two is exact in binary, so
    the exact values scale exactly (V by 2^-3k, centroid by 2^-k, moments by 2^-5k): a probe of
    YADE's absolute tolerances (its "inertia already diagonal" test: off-diagonal entries summing
    to less than 1e-13)."""
    deq = (6 * volume / math.pi) ** (1.0 / 3.0)
    out = []
    k = 1
    while deq * 2.0 ** -k >= PROBE_DEQ_MIN:
        s = 2.0 ** -k
        if deq * s <= PROBE_DEQ_MAX:
            stage("building the grain scaled by 2^-%d" % k)
            b = polyhedra_utils.polyhedra(mat, v=[[x * s for x in p] for p in given], fixed=True, seed=1, color=common.GREY)
            inertia = sorted(float(x) for x in b.state.inertia)
            out.append({"log2_scale": -k, "volume": real(b.shape.GetVolume()), "centroid": vec(b.state.pos),
                        "moments": [real(x) for x in inertia], "vertices_yade": len(b.shape.v),
                        "faces_yade": len(b.shape.GetSurfaces()),
                        "identity_orientation": tuple(float(x) for x in b.state.ori) == (0.0, 0.0, 0.0, 1.0)})
        k += 1
    return out


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: %s RESULTS.json OUT.json (YADE's python; see the header)\n" % argv[0])
        return 2
    src, out = argv[1], argv[2]
    info, outcomes = isolate.run_in(out + ".grains.d", lambda: read_grains(src), run_grain)
    if info["other_ops"]:
        sys.stderr.write("grain.py: %d result(s) of other ops skipped\n" % info["other_ops"])
    grains = isolate.results(outcomes, "grain.py", lambda item: "grain %s" % item["id"],
                             lambda item, why: {"id": item["id"], "yade_error": why})
    doc = {"format": FORMAT, **common.versions(), "density": DENSITY, "grains": grains}
    common.write_rendered(out, doc, "grains")
    bad = sum(1 for g in grains if "yade_error" in g)
    changed = sum(1 for g in grains if "vertices_yade" in g and g["vertices_yade"] != g["vertices_given"])
    sys.stderr.write("grain.py: %d grain(s) written to %s (%d not evaluated by YADE, %d with a "
                     "different vertex count)\n" % (len(grains), out, bad, changed))
    return 0


if not _IMPORTED:
    common.entry(main, "grain.py", isolate.InputError)
