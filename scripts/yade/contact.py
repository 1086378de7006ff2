# Evaluate the `contact` golden cases with YADE's Polyhedra module (the paper author's own code).
#
#     scripts/yade/run                                  # the normal way: pinned, reproducible
#     yade -n -x -j1 -f2 scripts/yade/contact.py CASES.json OUT.json
#     PYTHONPATH=/usr/lib/x86_64-linux-gnu/yade-double/py OMP_NUM_THREADS=1 \
#         /usr/bin/python3.11 scripts/yade/contact.py CASES.json OUT.json
#
# scripts/yade/run uses the last form: YADE imported as a Python module, without the launcher's
# TCP and XML-RPC server threads, whose allocations at random moments change the heap layout and
# with it CGAL's output order (golden/yade/README.md, "Reproducibility").
#
# For every case of op `contact` in CASES.json (format polyoracle-cases/1) it builds the two
# grains as YADE polyhedra from the f64 values of the vertices, runs two time steps and records
# what YADE holds for the pair after each step. Writes OUT.json (format polyoracle-yade-contact/1,
# golden/yade/README.md) atomically (temporary file, then rename).
#
# The run is a measurement of YADE, not a simulation:
#   - both bodies are fixed (blockedDOFs 'xyzXYZ'), velocities are zero and gravity is off, and
#     their poses are restored after each step (NewtonIntegrator re-normalises quaternions), so
#     step 2 sees bit-for-bit the configuration of step 1. The collider and the interaction loop
#     still process a pair of fixed bodies (checked: the interaction becomes real on step 1). The
#     only difference between the steps is YADE's own state: on step 1 the interaction is new and
#     the interior point for the dual transform is searched from scratch; on step 2 it starts
#     from the contact point of step 1 (golden/yade/README.md);
#   - one material per case with `young` = 2 k_n, so that the pair stiffness
#     k_n = Y1 Y2 / (Y1 + Y2) equals the case's k_n (1e8 N/m^3 when the case has none);
#   - each case runs in a forked child of one YADE process, on a fresh scene (O.reset()). YADE
#     crashes on some inputs (segmentation faults, heap corruption): a crash then costs only that
#     case, which is recorded as such. Every case also starts from the same heap state, so its
#     result does not depend on the cases before it;
#   - grains with fewer than 4 affinely independent vertices are not given to YADE (its hull of
#     such points crashes); that is decided exactly (Fractions), like polyoracle's `degenerate`.
#
# Input numbers follow golden/README.md: a JSON number is the nearest f64 of its text (Python's
# json module rounds correctly; an integer goes through float(int), also round to nearest), a
# "p/q" string goes through fractions.Fraction, then float() (correctly rounded).
# Standard library only, besides YADE.

import json
import math
import os
import sys
from fractions import Fraction

# `from yade import *` rebinds __name__ (to "yade"): remember first whether this file was
# imported as a module (tests, experiments) rather than run.
_IMPORTED = __name__ == "contact"

# The directory of this file; under the `yade` launcher __file__ is the launcher's, argv[0] ours.
sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0] if sys.argv and sys.argv[0] else __file__)))
import common  # noqa: E402  (same directory)
import isolate  # noqa: E402  (same directory)
from common import real, vec  # noqa: E402

from yade import *  # noqa: F401,F403 -- O, PolyhedraMat, the engines (the launcher defines them too)
from yade.minieigenHP import Quaternion, Vector3  # noqa: E402

common.quiet()

FORMAT = "polyoracle-yade-contact/1"
DEFAULT_KN = 1e8  # N/m^3; golden/README.md: k_n is optional
# Law2_PolyhedraGeom_PolyhedraPhys_Volumetric applies no force unless the equivalent penetration
# depth exceeds this (hard-coded in YADE).
LAW2_DEPTH_MIN = 1e-18
STEPS = 2
NO_INTERACTION = {"interaction": False, "real": False, "active": False}
# A blocked body whose quaternion moves by more than this is an error, not re-normalisation.
MAX_ORIENTATION_DRIFT = 1e-12


# An invalid case file (reported with the case and the field, exit status 2).
CaseError = isolate.InputError


# ---------------------------------------------------------------------------------------------
# input


def number(v, where):
    """f64 of an input number (golden/README.md, "Input number")."""
    if isinstance(v, bool):
        raise CaseError("%s: expected a number, got %r" % (where, v))
    if isinstance(v, int):
        x = float(v)
    elif isinstance(v, float):
        x = v
    elif isinstance(v, str):
        try:
            x = float(Fraction(v))
        except (ValueError, ZeroDivisionError) as e:
            raise CaseError("%s: bad rational %r (%s)" % (where, v, e))
    else:
        raise CaseError("%s: expected a number, got %r" % (where, v))
    if not math.isfinite(x):
        raise CaseError("%s: not finite" % where)
    return x


def vertices(case, key):
    try:
        raw = case[key]["vertices"]
    except (KeyError, TypeError):
        raise CaseError("case %s: field %s.vertices missing" % (case.get("id"), key))
    out = []
    for i, p in enumerate(raw):
        if not isinstance(p, list) or len(p) != 3:
            raise CaseError("case %s: field %s.vertices[%d]: expected [x,y,z]" % (case["id"], key, i))
        out.append(tuple(number(c, "case %s: field %s.vertices[%d][%d]" % (case["id"], key, i, j))
                         for j, c in enumerate(p)))
    return out


def affine_rank(points):
    """Exact affine rank of f64 points (a Fraction holds an f64's binary value exactly)."""
    if not points:
        return -1
    p0 = [Fraction(c) for c in points[0]]
    rows = [[Fraction(c) - o for c, o in zip(p, p0)] for p in points[1:]]
    rank = 0
    for col in range(3):
        i = next((i for i in range(rank, len(rows)) if rows[i][col] != 0), None)
        if i is None:
            continue
        rows[rank], rows[i] = rows[i], rows[rank]
        piv = rows[rank]
        for r in rows[rank + 1:]:
            if r[col] != 0:
                k = r[col] / piv[col]
                for j in range(3):
                    r[j] -= k * piv[j]
        rank += 1
    return rank


# ---------------------------------------------------------------------------------------------
# output values


def grain_info(body, given):
    """What YADE made of a grain: its volume, its vertex count after its hull and face merge,
    and its largest vertex shift (common.max_vertex_shift)."""
    sh = body.shape
    # The same grain moved so that the mean of its vertices is at the origin (a probe, not part
    # of the scene): its volume differs from `volume` when YADE's face merge, which depends on
    # the distance from the origin (see broken_grain), changed the grain.
    m = [sum(p[i] for p in given) / len(given) for i in range(3)]
    probe = Polyhedra(v=[[p[0] - m[0], p[1] - m[1], p[2] - m[2]] for p in given])
    return {"volume": real(sh.GetVolume()), "volume_centred": real(probe.GetVolume()),
            "centroid": vec(body.state.pos), "vertices_given": len(given), "vertices_yade": len(sh.v),
            "vertices_centred": len(probe.v), "max_vertex_shift": real(common.max_vertex_shift(body, given))}


def broken_grain(body, name):
    """Why YADE's body for a grain is unusable, or None.

    Polyhedra::Initialize empties the shape when its hull has fewer than 4 faces after merging
    adjacent faces whose normalised plane 4-vectors (a, b, c, d)/|(a, b, c, d)| differ by less
    than 1e-9 (squared norm). The merge runs before the vertices are centred, so d is the plane's
    offset in world coordinates: far from the origin all planes of a grain look alike and are
    merged. An empty shape has volume 0 and centroid NaN."""
    V = body.shape.GetVolume()
    vals = [V] + list(body.state.pos) + list(tuple(body.state.ori))
    if not all(math.isfinite(x) for x in vals) or not V > 0:
        return "grain %s unusable in YADE: volume %r, %d vertices, position %r" % (
            name, float(V), len(body.shape.v), tuple(float(x) for x in body.state.pos))
    return None


def record(ia, ib):
    """The pair's interaction as YADE holds it after a step."""
    if not O.interactions.has(ia, ib):
        return dict(NO_INTERACTION)
    inter = O.interactions[ia, ib]
    r = {"interaction": True, "real": bool(inter.isReal), "swapped": inter.id1 != ia}
    g, p = inter.geom, inter.phys
    if g is not None:
        r["penetration_volume"] = real(g.penetrationVolume)
        r["equivalent_penetration_depth"] = real(g.equivalentPenetrationDepth)
        r["contact_point"] = vec(g.contactPoint)
        r["normal"] = vec(g.normal)
    if p is not None:
        r["normal_force"] = vec(p.normalForce)
        r["kn"] = real(p.kn)
    # the test Law2_PolyhedraGeom_PolyhedraPhys_Volumetric makes before it applies a force
    r["active"] = bool(r["real"] and g is not None and p is not None
                       and g.equivalentPenetrationDepth > LAW2_DEPTH_MIN and g.penetrationVolume > 0)
    return r


def not_evaluated(cid, kn, reason, grains=None):
    return {"id": cid, "k_n": kn, "grains": grains, "yade_error": reason,
            "steps": [dict(NO_INTERACTION) for _ in range(STEPS)]}


# ---------------------------------------------------------------------------------------------
# one case (runs in a forked child)


def run_case(cid, va, vb, kn, stage):
    """YADE's view of one pair after each of STEPS steps. `stage(name)` reports progress."""
    O.reset()
    mat = PolyhedraMat()
    mat.young = 2.0 * kn  # set the attribute: m.dict()['young'] would show a stale value
    O.materials.append(mat)
    stage("building grain a")
    a = common.polyhedron(mat, va, True, 1)
    stage("building grain b")
    b = common.polyhedron(mat, vb, True, 2)
    ia, ib = O.bodies.append(a), O.bodies.append(b)
    grains = {"a": grain_info(a, va), "b": grain_info(b, vb)}
    broken = [m for m in (broken_grain(a, "a"), broken_grain(b, "b")) if m]
    if broken:  # stepping would feed NaN bounds to the collider
        return not_evaluated(cid, kn, "; ".join(broken), grains)
    O.engines = common.engines(0, (0, 0, 0))
    O.dt = 1e-6  # irrelevant: nothing moves
    bodies = (a, b)
    pose = [(Vector3(x.state.pos), Quaternion(x.state.ori)) for x in bodies]
    steps = []
    drift = 0.0
    for k in range(STEPS):
        stage("step %d" % (k + 1))
        O.step()
        steps.append(record(ia, ib))
        # NewtonIntegrator re-normalises the quaternion of an aspherical body even when its
        # rotations are blocked, moving it by an ulp or so. Put both poses back so that every
        # step sees the configuration of step 1 bit for bit; the change is recorded.
        for x, (p0, q0) in zip(bodies, pose):
            if tuple(x.state.pos) != tuple(p0):
                raise RuntimeError("case %s: a fixed body moved" % cid)
            drift = max(drift, max(abs(u - v) for u, v in zip(tuple(x.state.ori), tuple(q0))))
            x.state.ori = Quaternion(q0)
    if drift > MAX_ORIENTATION_DRIFT:
        raise RuntimeError("case %s: a fixed body rotated (%g)" % (cid, drift))
    return {"id": cid, "k_n": kn, "young": real(mat.young), "grains": grains,
            "orientation_drift": drift, "steps": steps}


def prepare(case):
    """Validated inputs of a case: [id, vertices of A, of B, k_n, reason not to run it or None]."""
    cid = case["id"]
    va, vb = vertices(case, "a"), vertices(case, "b")
    kn = number(case["k_n"], "case %s: field k_n" % cid) if "k_n" in case else DEFAULT_KN
    flat = ["grain %s has fewer than 4 affinely independent vertices (not given to YADE: its hull "
            "of such points crashes)" % name for name, v in (("a", va), ("b", vb)) if affine_rank(v) < 3]
    return [cid, va, vb, kn, "; ".join(flat) or None]


def read_cases(src):
    """(In isolate.py's child.) The validated inputs of the cases of op `contact` in `src`
    (prepare) and the number of cases of other ops."""
    with open(src) as fh:
        doc = json.load(fh)
    if doc.get("format") != "polyoracle-cases/1":
        raise CaseError("%s: format is %r, expected polyoracle-cases/1" % (src, doc.get("format")))
    cases = [c for c in doc["cases"] if c.get("op") == "contact"]
    return [prepare(c) for c in cases], {"other_ops": len(doc["cases"]) - len(cases)}


# A case's child is stopped by SIGALRM after this long: YADE answers a case in milliseconds, but
# on some heap layouts it loops for ever on a grain far from the origin (where the checked-in run
# aborts), which would hang the whole run.
CASE_SECONDS = 60


def run_item(item, stage):
    """(In isolate.py's child for one case.) The case's record."""
    cid, va, vb, kn, flat = item
    if flat:
        return not_evaluated(cid, kn, flat)
    return run_case(cid, [tuple(p) for p in va], [tuple(p) for p in vb], kn, stage)


# ---------------------------------------------------------------------------------------------


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: yade -n -x -j1 -f2 %s CASES.json OUT.json\n" % argv[0])
        return 2
    src, out = argv[1], argv[2]
    # Every case runs in its own forked child (isolate.py): a crash of YADE (it has some, see
    # golden/yade/README.md) costs only its case, and every case starts from the same heap, so
    # its result does not depend on the other cases in the file or its position there.
    info, outcomes = isolate.run_in(out + ".cases.d", lambda: read_cases(src), run_item, CASE_SECONDS)
    if info["other_ops"]:
        sys.stderr.write("contact.py: %d case(s) of other ops skipped\n" % info["other_ops"])
    results = isolate.results(outcomes, "contact.py", lambda item: "case %s" % item[0],
                              lambda item, why: not_evaluated(item[0], item[3], why))
    common.write_rendered(out, {"format": FORMAT, **common.versions(), "steps": STEPS, "cases": results}, "cases")
    bad = sum(1 for c in results if "yade_error" in c)
    sys.stderr.write("contact.py: %d case(s) written to %s (%d not evaluated by YADE)\n" % (len(results), out, bad))
    return 0


if not _IMPORTED:
    common.entry(main, "contact.py", CaseError)
