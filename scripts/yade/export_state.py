# Export a YADE simulation's bodies and contacts as polyoracle-state/1 (golden/README.md,
# "Engine states"), for `polyoracle audit STATE.json -o REPORT_DIR`.
#
# Use from a YADE script (yade -n -x -j1 -f2 script.py, or YADE imported as a module):
#
#     sys.path.insert(0, "scripts/yade"); import export_state
#     ...build O.bodies and O.engines (NewtonIntegrator last)...
#     export_state.insert_exporter("states", every=100)   # a PyRunner just before NewtonIntegrator
#     O.run(1000, True)
#     # or, at any moment from such a PyRunner: export_state.export_state("state.json")
#
# WHEN to export: YADE's step is ForceResetter, collider, InteractionLoop (contact geometry and
# forces from the positions at the start of the step), then NewtonIntegrator (moves the bodies).
# The contacts and the positions they were computed from coexist only between InteractionLoop
# and NewtonIntegrator: insert_exporter puts its PyRunner exactly there. Exporting after O.step()
# pairs the step's contacts with moved bodies, and the audit would report that as engine error.
#
# What is written (one body or contact per line):
#   - header: engine yade + version, CGAL version and real type, step = O.iter (the step being
#     computed, counted from 0), time = O.time, normal_from "a_to_b" (YADE's normal points towards
#     id2's centroid), forces_on "b" (Law2 applies normalForce + shearForce to id2 and the opposite
#     to id1);
#   - bodies: every Polyhedra body, id = YADE body id, local_vertices = shape.v (YADE stores the
#     vertices relative to the centroid in the principal frame: world = pos + ori * v; scripts/yade/audit_demo.py
#     checks it against the vertices the bodies were made from), position = state.pos, orientation = state.ori as [w, x, y, z], fixed
#     = not body.dynamic. polyoracle applies the pose exactly (R(q)/|q|^2); YADE's Ig2 transforms
#     the vertices in double, so the two world shapes differ by about an ulp (relative 1e-16):
#     negligible except for contacts thinner than that;
#   - contacts: every real interaction of two Polyhedra bodies that Law2 applies a force for
#     (equivalentPenetrationDepth > 1e-18 and penetrationVolume > 0, Law2's own test). Others are
#     not contacts: when Ig2 finds no intersection it keeps the interaction real with
#     penetrationVolume = the smaller grain's volume and depth 0, and Law2 applies nothing
#     (measured: exporting those gives "ghost" contacts of V_e / V_s = 1). Written: pair [id1, id2],
#     volume = penetrationVolume, point = contactPoint, normal, normal_force = phys.normalForce
#     (vector), shear_force = phys.shearForce, k_n = phys.kn, and flags: first_step (the
#     interaction became real on this step: i.iterMadeReal == O.iter, YADE's first computation of
#     a new contact, with its interior-point defect, golden/yade/README.md) and age (steps since
#     it became real).
#
# Files are written atomically (temporary file, then rename). Numbers are repr() of the doubles
# (shortest round-trip). Standard library only, besides YADE.

import json
import math
import os

import yade.config
from yade import *  # noqa: F401,F403 -- O, PyRunner, Polyhedra
from yade import libVersions

FORMAT = "polyoracle-state/1"
LAW2_DEPTH_MIN = 1e-18  # hard-coded in Law2_PolyhedraGeom_PolyhedraPhys_Volumetric


def _num(x):
    x = float(x)
    if not math.isfinite(x):
        raise ValueError("non-finite value %r in YADE's state" % x)
    return repr(x)


def _vec(v):
    return "[%s]" % ",".join(_num(c) for c in v)


def _quat(q):
    """[w, x, y, z] of a minieigen Quaternion (whose tuple() is x, y, z, w)."""
    x, y, z, w = tuple(q)
    return "[%s]" % ",".join(_num(c) for c in (w, x, y, z))


def _is_polyhedron(body):
    return body is not None and body.shape is not None and type(body.shape).__name__ == "Polyhedra"


def header():
    vers = libVersions.getAllVersionsCpp()
    return {"format": FORMAT,
            "engine": {"name": "yade", "version": yade.config.version,
                       "cgal": vers.get("cgal", [None, None])[1],
                       "real_type": "%s (%d bits)" % (yade.config.highPrecisionName,
                                                       yade.config.highPrecisionBits)},
            "step": int(O.iter), "time": float(O.time), "units": "SI",
            "normal_from": "a_to_b", "forces_on": "b"}


def state_text(extra_header=None):
    """The state of O.bodies and O.interactions now, as the text of a polyoracle-state/1 file."""
    head = header()
    head.update(extra_header or {})
    bodies = []
    exported = set()
    for b in O.bodies:
        if not _is_polyhedron(b):
            continue
        s = b.state
        verts = ",".join(_vec(v) for v in b.shape.v)
        bodies.append('{"id":%d,"local_vertices":[%s],"position":%s,"orientation":%s,"fixed":%s}'
                      % (b.id, verts, _vec(s.pos), _quat(s.ori), "false" if b.dynamic else "true"))
        exported.add(b.id)
    contacts = []
    for i in O.interactions:
        if not i.isReal or i.geom is None or i.phys is None:
            continue
        if i.id1 not in exported or i.id2 not in exported:
            continue
        g, p = i.geom, i.phys
        if not (g.equivalentPenetrationDepth > LAW2_DEPTH_MIN and g.penetrationVolume > 0):
            continue
        flags = {"first_step": i.iterMadeReal == O.iter, "age": int(O.iter - i.iterMadeReal)}
        contacts.append('{"pair":[%d,%d],"volume":%s,"point":%s,"normal":%s,"normal_force":%s,'
                        '"shear_force":%s,"k_n":%s,"flags":%s}'
                        % (i.id1, i.id2, _num(g.penetrationVolume), _vec(g.contactPoint),
                           _vec(g.normal), _vec(p.normalForce), _vec(p.shearForce), _num(p.kn),
                           json.dumps(flags, separators=(",", ":"))))
    h = json.dumps(head)
    return (h[:-1] + ',\n "bodies": [\n  ' + ",\n  ".join(bodies) + '\n ],\n "contacts": [\n  '
            + ",\n  ".join(contacts) + "\n ]}\n")


def export_state(path, extra_header=None):
    """Write the state now to `path` atomically; returns the number of contacts written."""
    text = state_text(extra_header)
    tmp = "%s.tmp.%d" % (path, os.getpid())
    with open(tmp, "w") as fh:
        fh.write(text)
    os.replace(tmp, path)
    return text.count('"pair":')


_EXPORTS = {}


def insert_exporter(directory, every=1, when=None, prefix="state"):
    """Insert a PyRunner just before NewtonIntegrator (see the header) that writes
    DIRECTORY/PREFIX_STEP.json every `every` steps, or on the steps where `when()` is true if
    given (e.g. lambda: any new contact). Returns the PyRunner."""
    os.makedirs(directory, exist_ok=True)
    key = "_polyoracle_export_%d" % len(_EXPORTS)

    def run():
        if when is not None and not when():
            return
        export_state(os.path.join(directory, "%s_%08d.json" % (prefix, O.iter)))

    _EXPORTS[key] = run
    import __main__
    setattr(__main__, key, run)  # PyRunner commands run in __main__'s namespace
    pr = PyRunner(command="%s()" % key, iterPeriod=1 if when is not None else every, initRun=True)
    engines = list(O.engines)
    k = next((n for n, e in enumerate(engines) if type(e).__name__ == "NewtonIntegrator"), None)
    if k is None:
        raise RuntimeError("insert_exporter: no NewtonIntegrator in O.engines")
    O.engines = engines[:k] + [pr] + engines[k:]
    return pr


def new_contacts():
    """True when some interaction became real on this step (for insert_exporter's `when`)."""
    return any(i.isReal and i.iterMadeReal == O.iter for i in O.interactions)
