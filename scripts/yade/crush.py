# Run a polyoracle crushing scene (format polyoracle-scene/1 with a `crushing` object, e.g.
# scripts/crushing/make_scene.py's single grain between plates) in YADE, with its
# PolyhedraSplitter: the YADE half of the simulated crushing test.
#
#     scripts/crushing/run        # the normal way (both engines, plots, pictures)
#     PYTHONPATH=/usr/lib/x86_64-linux-gnu/yade-double/py OMP_NUM_THREADS=1 \
#         /usr/bin/python3.11 scripts/yade/crush.py OUT_PREFIX SCENE.json
#
# Writes OUT_PREFIX.csv and OUT_PREFIX.json:
#   - OUT_PREFIX.csv, every `output.every` steps (and the last): step,time,plate_z,fx,fy,fz,
#     bodies,volume: the driven plate's position and the total contact force on it (O.forces.f:
#     the load the grain puts on it), the number of crushable bodies and their total volume
#     (YADE's GetVolume), numbers as Rust's `{:e}` writes them (scenes.num);
#   - OUT_PREFIX.json (format polyoracle-yade-crush/1): YADE's version, the mapping used, and
#     every breakage: the step (O.iter + 1 at the splitter's call: the number of completed steps
#     after that step, polyoracle's convention), the parent's volume, and the sorted volumes of
#     the bodies that replaced it (YADE keeps the parent's id for one of its pieces).
#
# The mapping (golden/yade/README.md, "Crushing"): what scripts/yade/scenes.py does for materials,
# box and vertex shapes, free and fixed bodies, plus
#   - motion "prescribed" (constant velocity): a fixed YADE body (blockedDOFs all) with that
#     state.vel: NewtonIntegrator moves blocked bodies with their velocity;
#   - crushing: criterion "yade_von_mises" only (YADE has no other in PolyhedraSplitter), r0 = 1
#     mm and alpha = 1 only (YADE's getStrength is strength / (r_eq / 1000)), f0 in Pa ->
#     PolyhedraMat.strength = f0 / 1e6 (so that strength / (r_eq / 1000) = f0 (1 mm / r_eq)),
#     IsSplitable on the crushable materials; PolyhedraSplitter(iterPeriod = every,
#     firstIterRun = every - 1) placed after the InteractionLoop and before NewtonIntegrator,
#     which is where and when polyoracle checks (during the steps whose count after completion
#     is a multiple of `every`); the scene's gap must be YADE's 2e-8 m (polyoracle's default for
#     yade_von_mises); YADE removes no small pieces: the scene's min_volume must be 0
#     or the comparison must end before pieces get that small (the report says which).
# Standard library only, besides YADE.

import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0] if sys.argv and sys.argv[0] else __file__)))
import common  # noqa: E402  (same directory)
import scenes  # noqa: E402  (same directory; imports YADE)
import yade.config  # noqa: E402
from yade import O, PolyhedraSplitter, PyRunner, libVersions  # noqa: E402
from yade.minieigenHP import Vector3  # noqa: E402

FORMAT = "polyoracle-yade-crush/1"
HEAD = "step,time,plate_z,fx,fy,fz,bodies,volume\n"
SCENE_KEYS = {"format", "name", "dt", "steps", "gravity", "damping", "output", "materials", "bodies",
              "crushing", "precision_bits"}
BODY_KEYS = {"name", "material", "shape", "motion", "velocity"}


def read(path):
    r, doc = scenes.open_scene(path)
    r.only(doc, SCENE_KEYS)
    dt = r.number(doc.get("dt"), "dt")
    steps = doc.get("steps")
    if not (dt > 0 and isinstance(steps, int) and steps >= 0):
        raise r.err("dt", "expected dt > 0 and integer steps >= 0")
    every = (doc.get("output") or {}).get("every", scenes.DEFAULT_EVERY)
    c = doc.get("crushing")
    if not isinstance(c, dict):
        raise r.err("crushing", "expected an object (this script runs crushing scenes)")
    scenes.check_yade_crushing(r, c)
    f0 = r.number(c.get("f0"), "crushing.f0", 500e6)
    if "every" in c:
        check = c["every"]
    else:
        check = max(1, math.floor(r.number(c.get("interval"), "crushing.interval", 1e-3) / dt + 0.5))  # Rust round()
    if not isinstance(check, int) or check <= 0:
        raise r.err("crushing.every", "expected a positive integer")
    mats = [scenes.crushable_material(r, m, i) for i, m in enumerate(r.array(doc, "materials"))]
    bodies = []
    for i, b in enumerate(r.array(doc, "bodies")):
        f, mi, motion, vel = r.body(b, i, BODY_KEYS, mats, ("free", "fixed", "prescribed"))
        if motion == "fixed" and any(vel):
            raise r.err(f + "velocity", "a fixed body must have no velocity")
        bodies.append({"name": b.get("name", "body%d" % i), "material": mi, "motion": motion,
                       "vertices": scenes.shape_vertices(r, b.get("shape"), f + "shape"), "velocity": vel})
    driven = [i for i, b in enumerate(bodies) if b["motion"] == "prescribed"]
    if len(driven) != 1:
        raise r.err("bodies", "expected exactly one prescribed (driven) plate")
    return {"file": os.path.basename(path), "name": doc.get("name"), "dt": dt, "steps": steps, "every": every,
            "gravity": r.vec3(doc.get("gravity"), "gravity"),
            "damping": r.number(doc.get("damping"), "damping", scenes.DEFAULT_DAMPING),
            "f0": f0, "check": check, "min_volume": c.get("min_volume"), "materials": mats,
            "bodies": bodies, "driven": driven[0]}


def run(sc):
    O.reset()
    mats = common.materials(sc["materials"], sc["f0"] / 1e6)
    ids = []
    for i, bd in enumerate(sc["bodies"]):
        b = common.polyhedron(mats[bd["material"]], bd["vertices"], bd["motion"] != "free", 1 + i)
        b.state.vel = Vector3(*bd["velocity"])
        ids.append(O.bodies.append(b))
    plate = ids[sc["driven"]]
    breakages = []

    def polys():
        return {b.id: b.shape.GetVolume() for b in O.bodies
                if b is not None and b.material is not None and b.material.IsSplitable}

    state = {"before": None}

    def before():
        state["before"] = polys()

    def after():
        now = polys()
        was = state["before"]
        changed = sorted(i for i in was if i not in now or now[i] != was[i])
        new = sorted(i for i in now if i not in was)
        if changed or new:
            # One breakage per parent whose volume changed; the new ids belong to parents in
            # creation order (each parent makes three in SplitPolyhedraDouble).
            per = 3
            for k, p in enumerate(changed):
                kids = new[k * per:(k + 1) * per]
                breakages.append({"step": O.iter + 1, "parent": p, "parent_volume": was[p],
                                  "pieces": sorted([now[p]] + [now[j] for j in kids]),
                                  "new_ids": kids})

    O.engines = common.engines(sc["damping"], tuple(sc["gravity"]), before_newton=[
        PyRunner(iterPeriod=sc["check"], firstIterRun=sc["check"] - 1, command="crush_before()"),
        PolyhedraSplitter(iterPeriod=sc["check"], firstIterRun=sc["check"] - 1),
        PyRunner(iterPeriod=sc["check"], firstIterRun=sc["check"] - 1, command="crush_after()")])
    import builtins
    builtins.crush_before, builtins.crush_after = before, after
    O.dt = sc["dt"]

    def row(step):
        f = list(O.forces.f(plate)) if step > 0 else [0.0, 0.0, 0.0]
        vol = polys()
        vals = [O.bodies[plate].state.pos[2]] + f
        return "%d,%s,%s,%d,%s\n" % (step, scenes.num(O.time), ",".join(scenes.num(v) for v in vals),
                                     len(vol), scenes.num(math.fsum(vol.values())))

    rows = [HEAD, row(0)]
    t0 = time.perf_counter()
    for step in range(1, sc["steps"] + 1):
        O.step()
        if step % sc["every"] == 0 or step == sc["steps"]:
            rows.append(row(step))
    seconds = time.perf_counter() - t0
    vers = libVersions.getAllVersionsCpp()
    info = {"format": FORMAT, "name": sc["name"], "scene_file": sc["file"],
            "yade_version": yade.config.version, "cgal_version": vers.get("cgal", [None, None])[1],
            "steps": sc["steps"], "dt": sc["dt"], "output_every": sc["every"],
            "mapping": {"strength": sc["f0"] / 1e6, "iterPeriod": sc["check"], "firstIterRun": sc["check"] - 1,
                        "min_volume_in_scene": sc["min_volume"]},
            "breakages": breakages}
    return "".join(rows), info, seconds


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: %s OUT_PREFIX SCENE.json (YADE's python; see the header)\n" % argv[0])
        return 2
    prefix, src = argv[1], argv[2]
    sc = read(src)
    csv, info, seconds = run(sc)
    common.write_run(prefix, csv, info)
    sys.stderr.write("crush.py: %s: %d steps in %.1f s of YADE stepping, %d breakage(s)\n"
                     % (sc["name"], sc["steps"], seconds, len(info["breakages"])))
    return 0


if __name__ == "__main__" or __name__ == "yade":
    common.entry(main, "crush.py", scenes.isolate.InputError)
