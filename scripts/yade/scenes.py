# Run polyoracle scene files (format polyoracle-scene/1) in YADE's Polyhedra module, the engine
# our DEM is compared with.
#
#     scripts/yade/run      # the normal way: pinned, reproducible; writes golden/yade/scenes/
#     yade -n -x -j1 -f2 scripts/yade/scenes.py OUT.json SCENE.json...   # launcher: another heap layout
#     PYTHONPATH=/usr/lib/x86_64-linux-gnu/yade-double/py OMP_NUM_THREADS=1 \
#         /usr/bin/python3.11 scripts/yade/scenes.py OUT.json SCENE.json...
#
# For every scene file it builds the scene in YADE and steps it, writing next to OUT.json:
#   - NAME.csv: the bodies at step 0 and every `output.every` steps (and the last step), the
#     columns of polyoracle's bodies.csv (step,time,body,x,y,z,vx,vy,vz,wx,wy,wz,qw,qx,qy,qz,
#     fx,fy,fz; f the total contact force on the body in that step, O.forces.f: for a fixed
#     plate the reaction; 0 at step 0), bodies in the scene's order, numbers as Rust's `{:e}`
#     writes them (shortest round-trip digits, exponent form), so that the two files read alike;
#   - NAME.contacts.csv: one row per step and contact that Law2 applied a force for (a step
#     without a row had no contact force), the columns of polyoracle's contacts.csv plus `new`:
#     step,time,a,b,new,volume,px,py,pz,nx,ny,nz,f_n,fsx,fsy,fsz; a < b the bodies (scene order),
#     new 1 when the pair had no force on the previous step (YADE's first step of a contact, with
#     its interior-point defect), YADE's penetration volume, contact point and normal (turned to
#     point towards b), |F_n| and the shear force on b. A scene with more than
#     EVERY_STEP_MAX_FREE free bodies (box20: 15 contacts a step, 16 MB for 5000 steps) gets rows
#     only at its output steps and on the first step of each contact (new 1); index.json's
#     `contact_rows` says which ("every step" or "output steps and new contacts");
#   - OUT.json (format polyoracle-yade-scenes/1, golden/yade/README.md): per scene the files, what
#     YADE made of each body (volume, mass, principal inertia, initial position and orientation)
#     and of each pair of bodies that came into contact (first step, kn, ks, tan(phi)).
#
# The mapping (golden/yade/README.md, "Scenes"):
#   - a material: PolyhedraMat with young = k_n (YADE's pair kn is Y1 Y2 / (Y1 + Y2), ours the same
#     series rule on k_n), poisson = k_s / k_n (YADE's pair ks is (Y1 nu1)(Y2 nu2) / (Y1 nu1 +
#     Y2 nu2), ours the series rule on k_s), frictionAngle = friction, density = density. Both
#     k_s zero gives YADE 0/0 = NaN: harmless without friction (Law2 zeroes the shear when
#     tan(phi) = 0), an error here with friction;
#   - a body: polyhedra_utils.polyhedra(mat, v=<f64 vertices>, fixed=<motion is fixed>), the
#     vertices the correctly rounded values of the exact ones (box corners or vertices, plus the
#     exact offset); YADE puts state.pos at its centroid and state.ori at its principal frame;
#     state.vel = velocity; an angular velocity sets state.angVel and the matching world angular
#     momentum state.angMom (the state of YADE's aspherical rotation scheme);
#   - engines: ForceResetter, InsertionSortCollider([Bo1_Polyhedra_Aabb()]),
#     InteractionLoop([Ig2_Polyhedra_Polyhedra_PolyhedraGeom()],
#     [Ip2_PolyhedraMat_PolyhedraMat_PolyhedraPhys()], [Law2_PolyhedraGeom_PolyhedraPhys_Volumetric()]),
#     NewtonIntegrator(damping=damping, gravity=gravity) (exactAsphericalRot, YADE's default);
#     O.dt fixed to dt. A fixed plate is a polyhedron body like any other, not a Wall.
# Scene features polyoracle has and this script does not map (grain shapes, prescribed motion,
# blocked degrees of freedom, external forces, velocities of fixed bodies) are refused with an
# error naming the scene and the field.
#
# Each scene runs in its own forked child (isolate.py): every scene starts from the same heap
# state (YADE's results depend on heap addresses; golden/yade/README.md, "Reproducibility"), and
# a YADE crash costs only its scene, which is then recorded as such (and the exit status is 1).
#
# Input numbers follow golden/README.md: a JSON number is the nearest f64 of its text (then
# exact), a "p/q" string an exact rational (fractions.Fraction); coordinates are summed exactly and
# rounded once. Standard library only, besides YADE.

import json
import math
import os
import re
import sys
import time
from decimal import Decimal
from fractions import Fraction

# `from yade import *` rebinds __name__ (to "yade"): remember first whether this file was
# imported as a module (tests, experiments) rather than run.
_IMPORTED = __name__ == "scenes"

# The directory of this file; under the `yade` launcher __file__ is the launcher's, argv[0] ours.
sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0] if sys.argv and sys.argv[0] else __file__)))
import common  # noqa: E402  (same directory)
import isolate  # noqa: E402  (same directory)
from common import real, vec  # noqa: E402

from yade import *  # noqa: F401,F403,E402 -- O, PolyhedraMat, the engines (the launcher defines them too)

common.quiet()

FORMAT = "polyoracle-yade-scenes/1"
SCENE_FORMAT = "polyoracle-scene/1"
# polyoracle's defaults (src/dem/file.rs).
DEFAULT_DAMPING = 0.2
DEFAULT_EVERY = 100
# Law2_PolyhedraGeom_PolyhedraPhys_Volumetric applies no force unless the equivalent penetration
# depth exceeds this (hard-coded in YADE).
LAW2_DEPTH_MIN = 1e-18
# Contact rows at every step up to this many free bodies; beyond, at the output steps and on the
# first step of each contact only (the header, "contact_rows").
EVERY_STEP_MAX_FREE = 4
BODIES_HEAD = "step,time,body,x,y,z,vx,vy,vz,wx,wy,wz,qw,qx,qy,qz,fx,fy,fz\n"
CONTACTS_HEAD = "step,time,a,b,new,volume,px,py,pz,nx,ny,nz,f_n,fsx,fsy,fsz\n"
# Scene and body fields this script maps; anything else is refused.
SCENE_KEYS = {"format", "name", "dt", "steps", "gravity", "damping", "output", "materials", "bodies",
              "precision_bits"}
BODY_KEYS = {"name", "material", "shape", "motion", "velocity", "angular_velocity"}


# ---------------------------------------------------------------------------------------------
# input (runs in a child: isolate.run)


class Reader:
    """Field access for one scene file; every error names the file and the field."""

    def __init__(self, where):
        self.where = where

    def err(self, field, msg):
        return isolate.InputError("scene %s: field %s: %s" % (self.where, field, msg))

    def only(self, obj, keys, prefix="", why="not mapped to YADE"):
        """An error for the fields of `obj` other than `keys`."""
        extra = set(obj) - keys
        if extra:
            raise self.err(prefix + ", ".join(sorted(extra)), why)

    def material(self, b, prefix, materials):
        """The index in `materials` of body `b`'s material."""
        mi = next((k for k, m in enumerate(materials) if m["name"] == b.get("material")), None)
        if mi is None:
            raise self.err(prefix + "material", "no material %r" % (b.get("material"),))
        return mi

    def array(self, doc, key):
        """doc[key], a non-empty array."""
        v = doc.get(key)
        if not isinstance(v, list) or not v:
            raise self.err(key, "expected a non-empty array")
        return v

    def body(self, b, i, keys, materials, motions=("free", "fixed")):
        """What every scene's body i has: (its fields' prefix "bodies[i].", its material's index
        in `materials`, its motion, its velocity). Refuses a key not in `keys` and a motion not
        in `motions`."""
        f = "bodies[%d]." % i
        if not isinstance(b, dict):
            raise self.err("bodies[%d]" % i, "expected an object")
        self.only(b, keys, f)
        mi = self.material(b, f, materials)
        motion = b.get("motion", "free")
        if motion not in motions:
            raise self.err(f + "motion", "%r is not mapped to YADE (%s)" % (motion, " or ".join(motions)))
        return f, mi, motion, self.vec3(b.get("velocity"), f + "velocity")

    def exact(self, v, field):
        """The exact value of an input number: a JSON number is its nearest f64, "p/q" exact."""
        if isinstance(v, bool):
            raise self.err(field, "expected a number, got %r" % v)
        if isinstance(v, (int, float)):
            x = float(v)
            if not math.isfinite(x):
                raise self.err(field, "not finite")
            return Fraction(x)
        if isinstance(v, str):
            try:
                return Fraction(v)
            except (ValueError, ZeroDivisionError) as e:
                raise self.err(field, "bad rational %r (%s)" % (v, e))
        raise self.err(field, "expected a number or a \"p/q\" string, got %r" % (v,))

    def number(self, v, field, default=None):
        if v is None and default is not None:
            return default
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.err(field, "expected a number, got %r" % (v,))
        x = float(v)
        if not math.isfinite(x):
            raise self.err(field, "not finite")
        return x

    def vec3(self, v, field, exact=False):
        if v is None:
            return [Fraction(0)] * 3 if exact else [0.0] * 3
        if not isinstance(v, list) or len(v) != 3:
            raise self.err(field, "expected [x, y, z]")
        if exact:
            return [self.exact(c, "%s[%d]" % (field, k)) for k, c in enumerate(v)]
        return [self.number(c, "%s[%d]" % (field, k)) for k, c in enumerate(v)]


# The `crushing` keys of a scene, and YADE's SPLITTER_GAP on each side of a cut (polyoracle's
# default gap for yade_von_mises).
CRUSH_KEYS = {"every", "interval", "criterion", "f0", "r0", "alpha", "min_volume", "gap"}
YADE_GAP = Fraction(1, 50000000)


def check_yade_crushing(r, c):
    """The `crushing` object `c` is what YADE's PolyhedraSplitter does: criterion yade_von_mises,
    r0 = 1 mm, alpha = 1 and YADE's gap (crush.py, oedometer.py)."""
    r.only(c, CRUSH_KEYS, "crushing.", "unknown key")
    if c.get("criterion") != "yade_von_mises":
        raise r.err("crushing.criterion", "only \"yade_von_mises\" is mapped to YADE (PolyhedraSplitter)")
    if r.exact(c.get("r0", "1/1000"), "crushing.r0") != Fraction(1, 1000):
        raise r.err("crushing.r0", "YADE's strength has r0 = 1 mm")
    if r.exact(c.get("alpha", 1), "crushing.alpha") != 1:
        raise r.err("crushing.alpha", "YADE's strength has alpha = 1")
    if r.exact(c.get("gap", "1/50000000"), "crushing.gap") != YADE_GAP:
        raise r.err("crushing.gap", "YADE leaves a 2e-8 m gap at each cut")


def crushable_material(r, m, i):
    """Material i of a crushing scene: density, k_n, k_s (default 0), friction (default 0) and
    crushable (default false)."""
    f = "materials[%d]." % i
    return {"name": m.get("name"), "density": r.number(m.get("density"), f + "density"),
            "k_n": r.number(m.get("k_n"), f + "k_n"), "k_s": r.number(m.get("k_s"), f + "k_s", 0.0),
            "friction": r.number(m.get("friction"), f + "friction", 0.0),
            "crushable": bool(m.get("crushable", False))}


def shape_vertices(r, shape, field):
    """The f64 world vertices of a box or vertices shape: exact coordinates plus the exact
    offset, rounded once (float of a Fraction rounds to nearest)."""
    if not isinstance(shape, dict):
        raise r.err(field, "expected {\"box\": ...} or {\"vertices\": ...}")
    extra = set(shape) - {"box", "vertices", "offset"}
    if extra:
        raise r.err(field, "not mapped to YADE: %s (box and vertices shapes only)" % ", ".join(sorted(extra)))
    off = r.vec3(shape.get("offset"), field + ".offset", exact=True)
    if "box" in shape:
        b = shape["box"]
        if not isinstance(b, list) or len(b) != 2:
            raise r.err(field + ".box", "expected [min, max]")
        lo = r.vec3(b[0], field + ".box[0]", exact=True)
        hi = r.vec3(b[1], field + ".box[1]", exact=True)
        if any(lo[k] >= hi[k] for k in range(3)):
            raise r.err(field + ".box", "expected [min, max] with min < max on every axis")
        # The corner order of src/dem/file.rs (bit k of i picks max on axis k).
        pts = [[hi[k] if (i >> k) & 1 else lo[k] for k in range(3)] for i in range(8)]
    elif "vertices" in shape:
        vs = shape["vertices"]
        if not isinstance(vs, list) or len(vs) < 4:
            raise r.err(field + ".vertices", "expected at least 4 points")
        pts = [r.vec3(p, "%s.vertices[%d]" % (field, i), exact=True) for i, p in enumerate(vs)]
    else:
        raise r.err(field, "expected {\"box\": ...} or {\"vertices\": ...}")
    return [[float(p[k] + off[k]) for k in range(3)] for p in pts]


def open_scene(path):
    """(Reader, parsed JSON) of the scene file `path` (crush.py, oedometer.py): its format checked,
    errors named by the scene's name and path."""
    r = Reader(path)
    try:
        with open(path) as fh:
            doc = json.load(fh)
    except (OSError, ValueError) as e:
        raise isolate.InputError("scene %s: %s" % (path, e))
    if not isinstance(doc, dict) or doc.get("format") != SCENE_FORMAT:
        raise r.err("format", "expected %r" % SCENE_FORMAT)
    r.where = "%s (%s)" % (doc.get("name"), path)
    return r, doc


def read_scene(path):
    """A validated scene: plain JSON values for the child that runs it."""
    r, doc = open_scene(path)
    r.where = path
    name = doc.get("name")
    if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9_-]+", name):
        raise r.err("name", "expected a name of letters, digits, '_' and '-' (it names the output files)")
    r.where = "%s (%s)" % (name, path)
    r.only(doc, SCENE_KEYS)
    dt = r.number(doc.get("dt"), "dt")
    if not dt > 0:
        raise r.err("dt", "must be positive")
    steps = doc.get("steps")
    if isinstance(steps, bool) or not isinstance(steps, int) or steps < 0:
        raise r.err("steps", "expected a non-negative integer")
    damping = r.number(doc.get("damping"), "damping", DEFAULT_DAMPING)
    if not 0 <= damping < 1:
        raise r.err("damping", "expected a value in [0, 1)")
    out = doc.get("output") or {}
    every = out.get("every", DEFAULT_EVERY)
    if isinstance(every, bool) or not isinstance(every, int) or every <= 0:
        raise r.err("output.every", "expected a positive integer")
    materials = []
    for i, m in enumerate(r.array(doc, "materials")):
        f = "materials[%d]." % i
        if not isinstance(m, dict) or not isinstance(m.get("name"), str):
            raise r.err(f + "name", "expected a string")
        mat = {"name": m["name"], "density": r.number(m.get("density"), f + "density"),
               "k_n": r.number(m.get("k_n"), f + "k_n"), "k_s": r.number(m.get("k_s"), f + "k_s", 0.0),
               "friction": r.number(m.get("friction"), f + "friction", 0.0)}
        if not (mat["density"] > 0 and mat["k_n"] > 0 and mat["k_s"] >= 0):
            raise r.err(f + "density", "density and k_n must be positive, k_s >= 0")
        if not 0 <= mat["friction"] < math.pi / 2:
            raise r.err(f + "friction", "expected an angle in [0, pi/2) radians")
        if any(x["name"] == mat["name"] for x in materials):
            raise r.err(f + "name", "duplicate material %r" % mat["name"])
        materials.append(mat)
    bodies = []
    for i, b in enumerate(r.array(doc, "bodies")):
        f, mi, motion, vel = r.body(b, i, BODY_KEYS, materials)
        angvel = r.vec3(b.get("angular_velocity"), f + "angular_velocity")
        if motion == "fixed" and any(x != 0 for x in vel + angvel):
            # A blocked YADE body moves with its velocity; a fixed polyoracle body does not.
            raise r.err(f + "velocity", "a fixed body must have no velocity")
        bodies.append({"name": b.get("name", "body%d" % i), "material": mi, "fixed": motion == "fixed",
                       "vertices": shape_vertices(r, b.get("shape"), f + "shape"),
                       "velocity": vel, "angular_velocity": angvel})
    used = sorted({b["material"] for b in bodies})
    for x in used:
        for y in used:
            mx, my = materials[x], materials[y]
            if mx["k_s"] == 0 and my["k_s"] == 0 and min(mx["friction"], my["friction"]) > 0:
                raise r.err("materials", "k_s 0 on both %r and %r with friction: YADE's ks would be "
                            "0/0 (NaN)" % (mx["name"], my["name"]))
    return {"file": os.path.basename(path), "name": name, "dt": dt, "steps": steps,
            "gravity": r.vec3(doc.get("gravity"), "gravity"), "damping": damping, "every": every,
            "materials": materials, "bodies": bodies}


def read_scenes(paths):
    items = [read_scene(p) for p in paths]
    names = [s["name"] for s in items]
    if len(set(names)) != len(names):
        raise isolate.InputError("two scenes have the same name: %s" % ", ".join(names))
    return items, {"scenes": len(items)}


# ---------------------------------------------------------------------------------------------
# output values


def num(x):
    """An f64 as Rust's `{:e}` writes it: the shortest round-trip digits, exponent form
    (0e0, -1.5e-3, 1.0000000000000013e-3)."""
    x = float(x)
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    if x == 0:
        return "-0e0" if math.copysign(1.0, x) < 0 else "0e0"
    # Decimal(repr(x)) has no leading zero digits: '0.001' is digits (1,), exponent -3.
    sign, digits, exp = Decimal(repr(x)).as_tuple()
    d = "".join(str(k) for k in digits)
    e = len(d) + exp - 1
    rest = d[1:].rstrip("0")
    return "%s%s%se%d" % ("-" if sign else "", d[0], "." + rest if rest else "", e)


def quat(q):
    """[w, x, y, z] of a minieigen Quaternion (whose tuple() is x, y, z, w)."""
    x, y, z, w = tuple(q)
    return [real(w), real(x), real(y), real(z)]


# ---------------------------------------------------------------------------------------------
# one scene (runs in a forked child)


def body_rows(step, bodies):
    out = []
    for i, b in enumerate(bodies):
        s = b.state
        w, x, y, z = quat(s.ori)
        # The contact forces of this step (gravity is an acceleration in NewtonIntegrator, not a
        # force in the container); none before the first step.
        f = list(O.forces.f(b.id)) if step > 0 else [0.0, 0.0, 0.0]
        vals = list(s.pos) + list(s.vel) + list(s.angVel) + [w, x, y, z] + f
        out.append("%d,%s,%d,%s\n" % (step, num(O.time), i, ",".join(num(v) for v in vals)))
    return "".join(out)


def active_contacts():
    """(pair, sign, interaction) for every interaction Law2 applied a force for on this step:
    real, with geometry and physics, equivalent penetration depth above YADE's 1e-18 and a
    positive volume (the test Law2 makes). pair = (a, b), a < b; sign -1 when YADE's id1 is b
    (its normal and forces are then turned to point towards b)."""
    out = []
    for i in O.interactions:
        if not i.isReal or i.geom is None or i.phys is None:
            continue
        g = i.geom
        if g.equivalentPenetrationDepth > LAW2_DEPTH_MIN and g.penetrationVolume > 0:
            sign = 1.0 if i.id1 < i.id2 else -1.0
            out.append(((min(i.id1, i.id2), max(i.id1, i.id2)), sign, i))
    return sorted(out, key=lambda x: x[0])


def contact_row(step, pair, sign, new, i):
    g, p = i.geom, i.phys
    vals = ([g.penetrationVolume] + list(g.contactPoint) + [sign * x for x in g.normal]
            + [p.normalForce.norm()] + [sign * x for x in p.shearForce])
    return "%d,%s,%d,%d,%d,%s\n" % (step, num(O.time), pair[0], pair[1], new, ",".join(num(v) for v in vals))


def run_scene(sc, stage):
    O.reset()
    mats = common.materials(sc["materials"])
    bodies, info = [], []
    for i, bd in enumerate(sc["bodies"]):
        stage("building body %s" % bd["name"])
        b = common.scene_body(mats[bd["material"]], bd, i, sc["name"])
        V = b.shape.GetVolume()
        O.bodies.append(b)
        bodies.append(b)
        info.append({"name": bd["name"], "volume": real(V), "mass": real(b.state.mass),
                     "inertia": vec(b.state.inertia), "position": vec(b.state.pos),
                     "orientation": quat(b.state.ori), "fixed": bd["fixed"],
                     "vertices_given": len(bd["vertices"]), "vertices_yade": len(b.shape.v)})
    O.engines = common.engines(sc["damping"], tuple(sc["gravity"]))
    O.dt = sc["dt"]
    rows = [BODIES_HEAD, body_rows(0, bodies)]
    crows = [CONTACTS_HEAD]
    pairs = {}
    before = set()
    every_step = sum(1 for bd in sc["bodies"] if not bd["fixed"]) <= EVERY_STEP_MAX_FREE
    stage("stepping")
    t0 = time.perf_counter()
    for step in range(1, sc["steps"] + 1):
        O.step()
        act = active_contacts()
        output = step % sc["every"] == 0 or step == sc["steps"]
        for p, sign, i in act:
            if every_step or output or p not in before:
                crows.append(contact_row(step, p, sign, int(p not in before), i))
            if p not in pairs:
                pairs[p] = {"bodies": list(p), "first_step": step, "kn": real(i.phys.kn),
                            "ks": real(i.phys.ks), "tan_friction": real(i.phys.tangensOfFrictionAngle)}
        before = {p for p, _, _ in act}
        if output:
            rows.append(body_rows(step, bodies))
    seconds = time.perf_counter() - t0
    return {"name": sc["name"], "bodies_csv": "".join(rows), "contacts_csv": "".join(crows),
            "info": {"name": sc["name"], "scene_file": sc["file"], "steps": sc["steps"], "dt": sc["dt"],
                     "output_every": sc["every"],
                     "contact_rows": "every step" if every_step else "output steps and new contacts",
                     "bodies": info,
                     "pairs": [pairs[p] for p in sorted(pairs)],
                     "files": {"bodies": sc["name"] + ".csv", "contacts": sc["name"] + ".contacts.csv"}},
            "seconds": seconds}


# ---------------------------------------------------------------------------------------------


write_atomically = common.write_atomically


def main(argv):
    if len(argv) < 3:
        sys.stderr.write("usage: %s OUT.json SCENE.json... (YADE's python; see the header)\n" % argv[0])
        return 2
    out, srcs = argv[1], argv[2:]
    outdir = os.path.dirname(out) or "."
    _, outcomes = isolate.run_in(out + ".scenes.d", lambda: read_scenes(srcs), run_scene)
    results = isolate.results(outcomes, "scenes.py", lambda item: item["name"],
                              lambda item, why: {"info": {"name": item["name"], "scene_file": item["file"],
                                                          "yade_error": why}})
    scenes = []
    for (item, _), res in zip(outcomes, results):
        if "yade_error" in res["info"]:
            scenes.append(res["info"])
            continue
        write_atomically(os.path.join(outdir, res["info"]["files"]["bodies"]), res["bodies_csv"])
        write_atomically(os.path.join(outdir, res["info"]["files"]["contacts"]), res["contacts_csv"])
        scenes.append(res["info"])
        sys.stderr.write("scenes.py: %s: %d steps in %.2f s of YADE stepping\n"
                         % (res["name"], item["steps"], res["seconds"]))
    doc = {"format": FORMAT, **common.versions(), "scenes": scenes}
    common.write_rendered(out, doc, "scenes")
    bad = sum(1 for s in scenes if "yade_error" in s)
    sys.stderr.write("scenes.py: %d scene(s) written to %s (%d crashed)\n" % (len(scenes), outdir, bad))
    return 1 if bad else 0


if not _IMPORTED:
    common.entry(main, "scenes.py", isolate.InputError)
