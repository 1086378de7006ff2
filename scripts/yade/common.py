# What the scripts of scripts/yade/ share: the entry point of a script run on YADE's interpreter,
# the output writers, the YADE header, the materials, bodies and engines of a scene, and for the
# report scripts (run on any Python 3) the input loader, fail and quantile.
#
# Importing this module imports nothing from YADE and nothing outside the standard library: the
# YADE pieces import YADE when they are called, and `load` imports polyoracle's Python package
# (python/, which needs numpy) only for the formats that package reads. A script run on YADE's
# interpreter imports it before YADE, as it imports isolate.py (scripts/yade/run copies both next
# to it).

import json
import math
import os
import sys
import traceback

# polyhedra_utils.polyhedra seeds Python's random module (for a random colour) from os.urandom
# unless given a seed and a colour: give both, so that no entropy enters the process.
GREY = [0.5, 0.5, 0.5]

# The repository's python/ directory (polyoracle's Python package), for `load`.
PACKAGE = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                       "python")
# The formats `load` reads with polyoracle's package (the others are YADE outputs: plain JSON).
PACKAGE_FORMATS = ("polyoracle-results/1", "polyoracle-cases/1")


# ---------------------------------------------------------------------------------------------
# scripts run on YADE's interpreter


def entry(main, name, input_error):
    """Runs main(sys.argv) and ends the process with its status: 2 after `input_error` (reported
    in one line), 1 after any other exception (with its traceback). os._exit: the yade launcher
    would otherwise carry on (or exit 0) after an error."""
    try:
        rc = main(sys.argv)
    except input_error as e:
        sys.stderr.write("%s: %s\n" % (name, e))
        rc = 2
    except BaseException:  # noqa: B902 -- report anything else and fail
        traceback.print_exc()
        rc = 1
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(rc)


def quiet():
    """What the launcher's -f2 does: log errors only. Otherwise every new contact logs "Unhandled
    switch case:0" (do_intersect has no previous separating plane yet) and the collider warns
    that verletDist is 0 without spheres."""
    import yade.log
    yade.log.setLevel("Default", 2)


def real(x):
    """A YADE Real as a JSON-safe float (None for NaN/inf: JSON has no such numbers)."""
    x = float(x)
    return x if math.isfinite(x) else None


def vec(v):
    """A YADE Vector3 as three JSON-safe floats."""
    return [real(v[0]), real(v[1]), real(v[2])]


def max_vertex_shift(body, given):
    """The largest distance of a YADE world-frame vertex of `body` (position + orientation x
    local vertex) from the nearest of the `given` vertices: the rounding of moving the centroid
    to the body position and rotating to principal axes, or a vertex YADE moved (face merge)."""
    pos, ori = body.state.pos, body.state.ori
    shift = 0.0
    for vl in body.shape.v:
        w = pos + ori * vl
        shift = max(shift, min(math.sqrt((w[0] - g[0]) ** 2 + (w[1] - g[1]) ** 2 + (w[2] - g[2]) ** 2)
                               for g in given))
    return shift


def render(doc, key):
    """The JSON of `doc` with one item of doc[key] per line, so that diffs show which changed."""
    lines = [json.dumps(c, ensure_ascii=True, allow_nan=False, separators=(",", ":")) for c in doc[key]]
    head = json.dumps({k: v for k, v in doc.items() if k != key}, ensure_ascii=True, allow_nan=False)
    return head[:-1] + ',\n "%s": [\n  ' % key + ",\n  ".join(lines) + "\n ]}\n"


def write_atomically(path, text):
    tmp = "%s.tmp.%d" % (path, os.getpid())
    with open(tmp, "w") as fh:
        fh.write(text)
    os.replace(tmp, path)


def write_rendered(path, doc, key):
    """render(doc, key), checked to be valid JSON, written atomically to `path`."""
    text = render(doc, key)
    json.loads(text)  # self-check: valid JSON
    write_atomically(path, text)


def write_run(prefix, csv, info):
    """PREFIX.csv and PREFIX.json (`info`, indented) of a stepped run, each written atomically."""
    write_atomically(prefix + ".csv", csv)
    write_atomically(prefix + ".json", json.dumps(info, indent=1, ensure_ascii=True, allow_nan=False) + "\n")


def versions():
    """The header fields naming YADE, its CGAL and its real type."""
    import yade.config
    from yade import libVersions
    vers = libVersions.getAllVersionsCpp()
    return {"yade_version": yade.config.version,
            "cgal_version": vers.get("cgal", [None, None])[1],
            "real_type": "%s (%d bits)" % (yade.config.highPrecisionName, yade.config.highPrecisionBits)}


def materials(specs, strength=None):
    """One PolyhedraMat per material of a read scene, appended to O.materials: young = k_n,
    poisson = k_s / k_n, frictionAngle = friction, density; with `strength` (MPa) also
    IsSplitable = crushable and that strength. The attributes are set one by one (m.dict()
    would show stale values)."""
    from yade import O, PolyhedraMat
    mats = []
    for m in specs:
        pm = PolyhedraMat()
        pm.young = m["k_n"]
        pm.poisson = m["k_s"] / m["k_n"]
        pm.frictionAngle = m["friction"]
        pm.density = m["density"]
        if strength is not None:
            pm.IsSplitable = m["crushable"]
            pm.strength = strength
        O.materials.append(pm)
        mats.append(pm)
    return mats


def polyhedron(mat, vertices, fixed, seed):
    """polyhedra_utils.polyhedra of the given f64 vertices, seeded and grey."""
    from yade import polyhedra_utils
    return polyhedra_utils.polyhedra(mat, v=[list(p) for p in vertices], fixed=fixed, seed=seed, color=GREY)


def scene_body(mat, bd, i, scene):
    """Body i of a read scene: its polyhedron (an error if YADE made it unusable), its velocity and
    angular velocity (with the matching world angular momentum ori * (I (ori^-1 w)): the state of
    YADE's aspherical rotation scheme). Not yet appended to O.bodies."""
    from yade.minieigenHP import Vector3
    b = polyhedron(mat, bd["vertices"], bd["fixed"], 1 + i)
    V = b.shape.GetVolume()
    if not (math.isfinite(V) and V > 0 and all(math.isfinite(x) for x in b.state.pos)):
        raise RuntimeError("scene %s: YADE made body %s unusable (volume %r)" % (scene, bd["name"], V))
    b.state.vel = Vector3(*bd["velocity"])
    w = Vector3(*bd["angular_velocity"])
    if w != Vector3(0, 0, 0):
        wb = b.state.ori.conjugate() * w
        lb = Vector3(b.state.inertia[0] * wb[0], b.state.inertia[1] * wb[1], b.state.inertia[2] * wb[2])
        b.state.angVel = w
        b.state.angMom = b.state.ori * lb
    return b


def engines(damping, gravity, after_reset=(), before_newton=()):
    """The engines of every script here: ForceResetter, [after_reset], InsertionSortCollider with
    Bo1_Polyhedra_Aabb, the InteractionLoop of Ig2_Polyhedra_Polyhedra_PolyhedraGeom,
    Ip2_PolyhedraMat_PolyhedraMat_PolyhedraPhys and Law2_PolyhedraGeom_PolyhedraPhys_Volumetric,
    [before_newton], NewtonIntegrator(damping, gravity)."""
    from yade import (Bo1_Polyhedra_Aabb, ForceResetter, Ig2_Polyhedra_Polyhedra_PolyhedraGeom,
                      InsertionSortCollider, InteractionLoop, Ip2_PolyhedraMat_PolyhedraMat_PolyhedraPhys,
                      Law2_PolyhedraGeom_PolyhedraPhys_Volumetric, NewtonIntegrator)
    return ([ForceResetter()] + list(after_reset)
            + [InsertionSortCollider([Bo1_Polyhedra_Aabb()]),
               InteractionLoop([Ig2_Polyhedra_Polyhedra_PolyhedraGeom()],
                               [Ip2_PolyhedraMat_PolyhedraMat_PolyhedraPhys()],
                               [Law2_PolyhedraGeom_PolyhedraPhys_Volumetric()])]
            + list(before_newton) + [NewtonIntegrator(damping=damping, gravity=gravity)])


# ---------------------------------------------------------------------------------------------
# report scripts


def failer(name, status=1):
    """fail(msg): writes "NAME: msg" to stderr and exits with `status`."""
    def fail(msg):
        sys.stderr.write("%s: %s\n" % (name, msg))
        sys.exit(status)
    return fail


def report_io(name, status=1):
    """fail(msg) and load(path, fmt, key) for the report script `name`."""
    fail = failer(name, status)
    return fail, lambda path, fmt, key: load(path, fmt, key, fail)


def header_differences(old, new, keys, fmt):
    """What differs between the headers of two YADE outputs (the `keys`), and a wrong format."""
    bad = ["header %s: %r vs %r" % (k, old.get(k), new.get(k)) for k in keys if old.get(k) != new.get(k)]
    if new.get("format") != fmt:
        bad.append("format is %r" % new.get("format"))
    return bad


def load(path, fmt, key, fail):
    """(doc, doc[key]) of the JSON file `path` of format `fmt`, as plain Python (numbers as int
    for integer text, else float); `fail` on a missing or unreadable file or another format.
    polyoracle's results and cases are read with its package (python/), the rest with json."""
    try:
        if fmt in PACKAGE_FORMATS:
            if PACKAGE not in sys.path:
                sys.path.insert(0, PACKAGE)
            import polyoracle
            doc = polyoracle.read_json(path)
            if isinstance(doc, dict) and doc.get("format") == fmt:
                doc = polyoracle.from_json(doc, path).data
        else:
            with open(path) as fh:
                doc = json.load(fh)
    except (OSError, ValueError) as e:
        fail("%s: %s" % (path, e))
    if not isinstance(doc, dict) or doc.get("format") != fmt:
        fail("%s: format is %r, expected %r" % (path, doc.get("format") if isinstance(doc, dict) else None, fmt))
    return doc, doc[key]


def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def norm(a):
    return math.sqrt(dot(a, a))


def quantile(sorted_vals, q):
    """Nearest-rank quantile of a sorted list (deterministic, no interpolation)."""
    k = max(1, math.ceil(q * len(sorted_vals)))
    return sorted_vals[k - 1]
