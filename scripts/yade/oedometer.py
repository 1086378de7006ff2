# The loading stage of the oedometric test in YADE 2023.02a's Polyhedra module,
# from OUR settled packing: the YADE half of the oedometer comparison.
#
#     scripts/yade/oedometer LOAD.json OUT_PREFIX      # the normal way (pinned, logged, in segments)
#     PYTHONPATH=/usr/lib/x86_64-linux-gnu/yade-double/py OMP_NUM_THREADS=1 \
#         /usr/bin/python3.11 scripts/yade/oedometer.py OUT_PREFIX LOAD.json [--segment N] [--resume DIR]
#     yade -n -x -j1 -f2 scripts/yade/oedometer.py OUT_PREFIX LOAD.json   # launcher: another heap
#
# One process runs one segment: from the stage's start, or with --resume DIR from the checkpoint
# in DIR (checkpoint.yade.gz and checkpoint.json, as a segment writes them), to the stage's end
# or, with --segment N (N > 0), to the next step that is a multiple of N. A segment that ends
# before the stage's end writes its checkpoint in the working directory (checkpoint.yade.gz:
# O.save of the scene, binary; checkpoint.json: the load stage's sha256, N, the step, the rows,
# the breakage records, the counters and the plate's initial pose) and OUT_PREFIX.partial.csv,
# and exits with status 3; the last one writes the outputs and exits 0. The wrapper chains the
# segments (its header: what a checkpoint keeps, and why a run's bytes depend on N).
#
# Input: a load stage file, polyoracle-scene/1 (golden/README.md, "Scenes"; src/dem/file.rs) with
# the fixed floor and staves, the free crushable grains, one free body (the "plate") with only z
# translation free, a `crushing` object, and a top-level
#     "oedometer": {"format": "polyoracle-oedometer-load/1", "plate": NAME, "peak_force": P (N),
#                   "load_time": Tl (s), "unload_time": Tu (s), "shape": "haversine",
#                   "output_every": K (steps)}
# The force on the plate during the step from n to n + 1 completed steps (t_n = n dt) is
# (0, 0, -F(t_n)), F(t) = P (1 - cos(pi t / Tl)) / 2 for t <= Tl, P (1 + cos(pi (t - Tl) / Tu)) / 2
# for Tl < t <= Tl + Tu, 0 afterwards; the scene's `steps` must be round((Tl + Tu) / dt).
# A top-level "placement" record (written by `polyoracle place`) is ignored; any other unknown key
# is refused. `polyoracle run` knows both records and does not read them, so it reads the same file.
#
# Output:
#   - OUT_PREFIX.csv, at step 0, every K steps and at the last step:
#     step,time,applied_force,plate_z,displacement,plate_fz,bodies,volume,breakages,removed_volume
#     time = O.time (dt summed, as polyoracle's scene time); applied_force = F(n dt) of the row's
#     step n (the force of the NEXT step; its schedule value at the row's time); plate_z = the
#     plate's state.pos z (its centroid) at t_n; displacement = plate_z(0) - plate_z;
#     plate_fz = the z contact force on the plate in the step that ended at t_n (O.forces.f minus
#     the applied force and the scene's constant `force`, i.e. what the grains and staves put on
#     it; computed from the positions at t_(n-1), as polyoracle's bodies.csv force; 0 at step 0);
#     bodies, volume = the number of crushable bodies and their total volume (GetVolume);
#     breakages = cumulative count; removed_volume = cumulative sum over breakages of the parent's
#     volume minus the kept pieces' (the pieces erased below min_volume AND the volume lost in
#     YADE's cut gaps: polyoracle's breakages.csv removed_volume, which also counts the slabs), so
#     volume + removed_volume stays the initial volume up to YADE's rounding of piece volumes.
#     Numbers as Rust's `{:e}` writes them (scenes.num).
#   - OUT_PREFIX.json (format polyoracle-yade-oedometer/1): YADE's and CGAL's versions, the scene
#     and load parameters, the mapping, checks of the plate's constraint, every breakage (step =
#     O.iter + 1 at the splitter's call, polyoracle's convention; parent id and name (a scene
#     body's, or PARENT.yK for a piece: K = 0 the piece that kept the parent's YADE id, 1..3 the
#     new ids in order; not polyoracle's piece numbering), parent volume, the sorted volumes of all four pieces, which pieces were erased and their volume,
#     the gap's loss), totals, and the wall time of the stepping (s, and per step).
#     In a run of several segments the stepping seconds are their sum, and wall_time.segments
#     lists each segment's first and last step and stepping seconds.
#   - OUT_PREFIX.partial.csv at the end of a segment that is not the last: the rows so far.
#   Progress lines go to stderr.
#
# The mapping (what scripts/yade/scenes.py and crush.py do, golden/yade/README.md):
#   - materials: PolyhedraMat(young = k_n, poisson = k_s / k_n, frictionAngle = friction,
#     density); crushable ones IsSplitable, strength = f0 / 1e6 (YADE's strength(V) =
#     1000 strength / r_eq = f0 (1 mm / r_eq): criterion "yade_von_mises", r0 = 1 mm and alpha = 1
#     only; the gap must be YADE's 2e-8 m);
#   - bodies: polyhedra_utils.polyhedra(mat, v = <f64 world vertices>, fixed = <motion fixed>);
#     velocity and angular_velocity as scenes.py (state.vel; state.angVel and state.angMom);
#     `blocked` -> state.blockedDOFs (same letters: the plate's "xyXYZ"); a constant `force` is
#     added every step with the load;
#   - engines: ForceResetter, PyRunner(iterPeriod = 1, initRun = True: the load, O.forces.addF
#     with O.iter as n), InsertionSortCollider([Bo1_Polyhedra_Aabb()]), InteractionLoop(Ig2 / Ip2
#     / Law2_PolyhedraGeom_PolyhedraPhys_Volumetric), then every `check` steps (iterPeriod =
#     check, firstIterRun = check - 1: during the steps whose count after completion is a
#     multiple of check, where polyoracle checks) a PyRunner (volumes before), PolyhedraSplitter
#     and a PyRunner that records the breakages and erases the pieces below min_volume (the
#     paper's removal of fragments below 1 cm^3, which YADE's splitter does not do; polyoracle
#     removes exactly those pieces), then NewtonIntegrator(damping, gravity); O.dt = dt (a number:
#     {"auto": s} is refused, since the file's steps already depend on the dt the pipeline chose).
#     Local damping acts on the plate too, in both engines (its acceleration, not the load).
#
# Known differences from polyoracle / the paper (golden/yade/README.md, golden/yade/REPORT.md):
#   - Law2's shear force lives in one member of the functor, not per contact: shear leaks between
#     contacts (hundreds of newtons in a 3-body test), so frictional forces are not the paper's;
#   - the first step of every new contact computes its volume through an ill-conditioned dual
#     transform (interior point 4e-10 from a vertex): off by more than 1 % in 97 of 150 random
#     pairs (up to 51 %), some overlaps missed; from the second step on it agrees to 1e-12. In a
#     loading packing contacts are made all the time (and every piece starts without contacts);
#   - the splitter is YADE's current one, not the paper's: von Mises of the unscaled stress
#     sum F (x_c - x_body)^T over V against 1000 strength / r_eq, two planes through the centroid
#     with normals normalize(e_max +- e_min), four pieces with 2e-8 m gaps (the paper: sI - sIII/2,
#     planes at 45 degrees containing sII); results depend on the CGAL version;
#   - YADE's results depend on heap addresses (CGAL's hull ordering): the driver pins what it can
#     (scripts/yade/run, "Reproducibility"); a long granular run still diverges from any other;
#   - a segment that starts from a checkpoint does not continue the previous process's state bit
#     for bit: O.load keeps each polyhedron's vertices, not its CGAL hull, and rebuilds the hull
#     (other vertex and facet order; the vertices moved by the recomputed centroid, a few ulp;
#     the volumes recomputed), the interactions without geometry (pairs of fixed bodies whose
#     boxes only touch) are not saved and come back at the end of the container, and the
#     separating-plane caches start empty. The ill-conditioned normals of the overlapping staves
#     then change by about 1e-4 and, through the shared shear force, the grains' forces by about
#     1e-5 in the first step (docs/oedometric-test.md, "YADE from our packing").
# Standard library only, besides YADE.

import hashlib
import json
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0] if sys.argv and sys.argv[0] else __file__)))
import common  # noqa: E402  (same directory)
import scenes  # noqa: E402  (same directory; imports YADE)
import yade.config  # noqa: E402
from yade import O, PeriodicEngine, PolyhedraSplitter, PyRunner, libVersions  # noqa: E402
from yade.minieigenHP import Quaternion, Vector3  # noqa: E402

FORMAT = "polyoracle-yade-oedometer/1"
LOAD_FORMAT = "polyoracle-oedometer-load/1"
HEAD = "step,time,applied_force,plate_z,displacement,plate_fz,bodies,volume,breakages,removed_volume\n"
SCENE_KEYS = {"format", "name", "dt", "steps", "gravity", "damping", "output", "materials", "bodies",
              "crushing", "precision_bits", "oedometer"}
# Records of earlier stages that this script does not need.
IGNORED_KEYS = {"placement"}
BODY_KEYS = {"name", "material", "shape", "motion", "velocity", "angular_velocity", "blocked", "force"}
OEDO_KEYS = {"format", "plate", "peak_force", "load_time", "unload_time", "shape", "output_every"}
# YADE's SPLITTER_GAP on each side of a cut: polyoracle's default gap for yade_von_mises.
# The paper's removal threshold, polyoracle's default min_volume (m^3).
DEFAULT_MIN_VOLUME = "1/1000000"
# A segment's checkpoint, in the working directory (read back from the directory --resume names).
CHECKPOINT_FORMAT = "polyoracle-yade-oedometer-checkpoint/1"
CHECKPOINT_SCENE = "checkpoint.yade.gz"
CHECKPOINT_STATE = "checkpoint.json"
# Exit status of a segment that ended before the stage's end (its checkpoint written).
SEGMENT_DONE = 3


def rust_round(x):
    """Rust's f64::round for x >= 0 (halves away from zero)."""
    return math.floor(x + 0.5)


def load_force(t, P, Tl, Tu):
    """The haversine load magnitude F(t) (N) of the oedometer object."""
    if t <= Tl:
        return P * (1.0 - math.cos(math.pi * t / Tl)) / 2.0
    if Tu > 0 and t <= Tl + Tu:
        return P * (1.0 + math.cos(math.pi * (t - Tl) / Tu)) / 2.0
    return 0.0


def rotation_angle(q):
    """The angle (rad, in [0, pi]) of the rotation of a unit quaternion."""
    a = float(q.toAngleAxis()[0]) % (2 * math.pi)
    return min(a, 2 * math.pi - a)


def read(path):
    r, doc = scenes.open_scene(path)
    r.only(doc, SCENE_KEYS | IGNORED_KEYS)
    if isinstance(doc.get("dt"), dict):
        raise r.err("dt", "expected a number (write the dt the load stage's steps were computed with)")
    dt = r.number(doc.get("dt"), "dt")
    steps = doc.get("steps")
    if not (dt > 0 and isinstance(steps, int) and not isinstance(steps, bool) and steps >= 0):
        raise r.err("dt", "expected dt > 0 and integer steps >= 0")
    damping = r.number(doc.get("damping"), "damping", scenes.DEFAULT_DAMPING)
    if not 0 <= damping < 1:
        raise r.err("damping", "expected a value in [0, 1)")

    # The load.
    od = doc.get("oedometer")
    if not isinstance(od, dict):
        raise r.err("oedometer", "expected an object (this script runs oedometer load stages)")
    r.only(od, OEDO_KEYS, "oedometer.", "unknown key")
    if od.get("format") != LOAD_FORMAT:
        raise r.err("oedometer.format", "expected %r" % LOAD_FORMAT)
    if od.get("shape") != "haversine":
        raise r.err("oedometer.shape", "only \"haversine\" is known")
    P = r.number(od.get("peak_force"), "oedometer.peak_force")
    Tl = r.number(od.get("load_time"), "oedometer.load_time")
    Tu = r.number(od.get("unload_time"), "oedometer.unload_time")
    if not (P >= 0 and Tl > 0 and Tu >= 0):
        raise r.err("oedometer.peak_force", "expected peak_force >= 0, load_time > 0, unload_time >= 0")
    every = od.get("output_every")
    if isinstance(every, bool) or not isinstance(every, int) or every <= 0:
        raise r.err("oedometer.output_every", "expected a positive integer")
    if steps != rust_round((Tl + Tu) / dt):
        raise r.err("steps", "expected round((load_time + unload_time) / dt) = %d, got %d"
                    % (rust_round((Tl + Tu) / dt), steps))

    # Crushing.
    c = doc.get("crushing")
    if not isinstance(c, dict):
        raise r.err("crushing", "expected an object")
    scenes.check_yade_crushing(r, c)
    f0 = float(r.exact(c.get("f0", 500000000), "crushing.f0"))  # exact in the scene; YADE takes a double
    if "every" in c:
        check = c["every"]
    else:
        check = max(1, rust_round(r.number(c.get("interval"), "crushing.interval", 1e-3) / dt))
    if isinstance(check, bool) or not isinstance(check, int) or check <= 0:
        raise r.err("crushing.every", "expected a positive integer")
    min_volume = r.exact(c.get("min_volume", DEFAULT_MIN_VOLUME), "crushing.min_volume")
    if min_volume < 0:
        raise r.err("crushing.min_volume", "expected >= 0")

    # Materials and bodies.
    mats = []
    for i, m in enumerate(r.array(doc, "materials")):
        f = "materials[%d]." % i
        mat = scenes.crushable_material(r, m, i)
        if not (mat["density"] > 0 and mat["k_n"] > 0 and mat["k_s"] >= 0):
            raise r.err(f + "density", "density and k_n must be positive, k_s >= 0")
        if mat["k_s"] == 0 and mat["friction"] > 0:
            raise r.err(f + "k_s", "k_s 0 with friction: YADE's pair ks would be 0/0 (NaN)")
        mats.append(mat)
    bodies = []
    for i, b in enumerate(r.array(doc, "bodies")):
        f, mi, motion, vel = r.body(b, i, BODY_KEYS, mats)
        angvel = r.vec3(b.get("angular_velocity"), f + "angular_velocity")
        force = r.vec3(b.get("force"), f + "force")
        blocked = b.get("blocked", "")
        if not isinstance(blocked, str) or any(ch not in "xyzXYZ" for ch in blocked) \
                or len(set(blocked)) != len(blocked):
            raise r.err(f + "blocked", "expected a subset of \"xyzXYZ\"")
        if motion == "fixed" and (any(x != 0 for x in vel + angvel + force) or blocked):
            # A blocked YADE body moves with its velocity; a fixed polyoracle body does not.
            raise r.err(f + "velocity", "a fixed body must have no velocity, force or blocked")
        bodies.append({"name": b.get("name", "body%d" % i), "material": mi, "fixed": motion == "fixed",
                       "vertices": scenes.shape_vertices(r, b.get("shape"), f + "shape"),
                       "velocity": vel, "angular_velocity": angvel, "force": force,
                       "blocked": "".join(ch for ch in "xyzXYZ" if ch in blocked)})
    names = [bd["name"] for bd in bodies]
    if len(set(names)) != len(names):
        raise r.err("bodies", "body names must be unique (the plate is found by name)")
    plate = next((k for k, bd in enumerate(bodies) if bd["name"] == od.get("plate")), None)
    if plate is None:
        raise r.err("oedometer.plate", "no body named %r" % (od.get("plate"),))
    pb = bodies[plate]
    if pb["fixed"] or "z" in pb["blocked"] or mats[pb["material"]]["crushable"]:
        raise r.err("oedometer.plate", "the plate must be free along z and not crushable")
    return {"file": os.path.basename(path), "name": doc.get("name"), "dt": dt, "steps": steps,
            "every": every, "gravity": r.vec3(doc.get("gravity"), "gravity"), "damping": damping,
            "f0": f0, "check": check, "min_volume": min_volume, "materials": mats, "bodies": bodies,
            "plate": plate, "load": {"peak_force": P, "load_time": Tl, "unload_time": Tu}}


def sha256_file(path):
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 16), b""):
            h.update(block)
    return h.hexdigest()


def read_checkpoint(resume, sc, digest, segment):
    """The Python state of the checkpoint in the directory `resume` (its scene is loaded later),
    checked against the load stage and the segment length."""
    path = os.path.join(resume, CHECKPOINT_STATE)
    try:
        with open(path) as fh:
            state = json.load(fh)
    except (OSError, ValueError) as e:
        raise scenes.isolate.InputError("checkpoint %s: %s" % (path, e))
    if not isinstance(state, dict) or state.get("format") != CHECKPOINT_FORMAT:
        raise scenes.isolate.InputError("checkpoint %s: not a %s file" % (path, CHECKPOINT_FORMAT))
    if state.get("load_sha256") != digest:
        raise scenes.isolate.InputError("checkpoint %s: made from another load stage (sha256 %s, this one %s)"
                                        % (path, state.get("load_sha256"), digest))
    if state.get("segment") != segment:
        raise scenes.isolate.InputError("checkpoint %s: made with segments of %r steps, not %d (a run's "
                                        "results depend on where its segments end)"
                                        % (path, state.get("segment"), segment))
    if state.get("yade_version") != yade.config.version:
        raise scenes.isolate.InputError("checkpoint %s: made by YADE %r, this is %r"
                                        % (path, state.get("yade_version"), yade.config.version))
    if not (isinstance(state.get("step"), int) and 0 < state["step"] < sc["steps"]):
        raise scenes.isolate.InputError("checkpoint %s: step %r is not inside the stage's %d steps"
                                        % (path, state.get("step"), sc["steps"]))
    return state


def run(sc, segment, resume, digest):
    """Steps the stage from its start (resume None) or from the checkpoint in the directory
    `resume`, to its end or to the next multiple of `segment` steps (0: to its end). Returns
    ("done", csv, info) or ("checkpoint", state)."""
    P, Tl, Tu = sc["load"]["peak_force"], sc["load"]["load_time"], sc["load"]["unload_time"]
    dt = sc["dt"]
    steps = sc["steps"]
    min_volume = float(sc["min_volume"])  # GetVolume is a double: compare doubles
    plate_constant_z = sc["bodies"][sc["plate"]]["force"][2]
    if resume is None:
        O.reset()
        mats = common.materials(sc["materials"], sc["f0"] / 1e6)
        ids, names = [], {}
        for i, bd in enumerate(sc["bodies"]):
            b = common.scene_body(mats[bd["material"]], bd, i, sc["name"])
            if not bd["fixed"] and bd["blocked"]:
                b.state.blockedDOFs = bd["blocked"]
            bid = O.bodies.append(b)
            ids.append(bid)
            names[bid] = bd["name"]
        st = {"load_calls": 0, "last_load_iter": -1, "breakages": [], "removed": 0.0,
              "erased": 0.0, "gap": 0.0, "erased_count": 0, "applied": {}}
        drift = {"max_xy": 0.0, "max_angvel": 0.0}
        segments = []
    else:
        state = read_checkpoint(resume, sc, digest, segment)
        O.load(os.path.join(resume, CHECKPOINT_SCENE))
        if O.iter != state["step"]:
            raise RuntimeError("checkpoint: the scene is at iteration %d, its state at step %d"
                               % (O.iter, state["step"]))
        ids = state["ids"]
        names = {int(k): v for k, v in state["names"].items()}
        st = state["st"]
        drift = state["drift"]
        segments = state["segments"]
    plate = ids[sc["plate"]]
    constant = [(ids[i], Vector3(*bd["force"])) for i, bd in enumerate(sc["bodies"])
                if not bd["fixed"] and any(bd["force"])]

    def load():
        n = O.iter
        F = load_force(n * dt, P, Tl, Tu)
        O.forces.addF(plate, Vector3(0, 0, -F))
        for bid, f in constant:
            O.forces.addF(bid, f)
        st["load_calls"] += 1
        st["last_load_iter"] = n
        st["applied"] = {"iter": n, "F": F}

    def polys():
        return {b.id: b.shape.GetVolume() for b in O.bodies
                if b is not None and b.material is not None and b.material.IsSplitable}

    def before():
        st["before"] = polys()

    def after():
        now = polys()
        was = st.pop("before")
        changed = sorted(i for i in was if i not in now or now[i] != was[i])
        new = sorted(i for i in now if i not in was)
        if not (changed or new):
            return
        # One breakage per parent whose volume changed; the new ids belong to the parents in
        # creation order (each parent makes three in SplitPolyhedraDouble; YADE keeps the
        # parent's id for one piece).
        per = 3
        if len(new) != per * len(changed):
            raise RuntimeError("step %d: %d parents changed but %d new bodies (expected %d each)"
                               % (O.iter + 1, len(changed), len(new), per))
        for k, p in enumerate(changed):
            kids = new[k * per:(k + 1) * per]
            pname = names.get(p)
            pieces = [(now[j], j) for j in [p] + kids]
            gone = [(v, j) for v, j in pieces if v < min_volume]
            for v, j in gone:
                O.bodies.erase(j)
            kept = math.fsum(v for v, j in pieces if v >= min_volume)
            erased = math.fsum(v for v, j in gone)
            gap = was[p] - math.fsum(v for v, j in pieces)
            st["removed"] += was[p] - kept
            st["erased"] += erased
            st["gap"] += gap
            st["erased_count"] += len(gone)
            for q, j in enumerate([p] + kids):
                names[j] = "%s.y%d" % (pname, q)
            st["breakages"].append({
                "step": O.iter + 1, "parent": p, "parent_name": pname, "parent_volume": was[p],
                "pieces": sorted(v for v, j in pieces), "new_ids": kids,
                "erased": sorted(v for v, j in gone), "erased_ids": sorted(j for v, j in gone),
                "removed_volume": was[p] - kept, "gap_volume": gap})

    import builtins
    builtins.oedo_load, builtins.oedo_before, builtins.oedo_after = load, before, after
    check = sc["check"]
    if resume is None:
        O.engines = common.engines(
            sc["damping"], tuple(sc["gravity"]),
            after_reset=[PyRunner(iterPeriod=1, initRun=True, command="oedo_load()")],
            before_newton=[PyRunner(iterPeriod=check, firstIterRun=check - 1, command="oedo_before()"),
                           PolyhedraSplitter(iterPeriod=check, firstIterRun=check - 1),
                           PyRunner(iterPeriod=check, firstIterRun=check - 1, command="oedo_after()")])
        O.dt = dt
    pstate = O.bodies[plate].state
    if resume is None:
        z0 = pstate.pos[2]
        x0, y0 = pstate.pos[0], pstate.pos[1]
        q0 = pstate.ori
        vol0 = polys()
        initial = {"crushable_bodies": len(vol0), "volume": math.fsum(vol0.values())}
    else:
        x0, y0, z0 = state["plate"]["initial_position"]
        q0 = Quaternion(*state["plate"]["initial_orientation_wxyz"])
        initial = state["initial"]

    def row(step):
        vol = polys()
        if step > 0:
            # The last step's applied force was F(t_(step-1)) (load() ran at O.iter = step - 1).
            if st["last_load_iter"] != step - 1:
                raise RuntimeError("step %d: the load ran last at iteration %d" % (step, st["last_load_iter"]))
            fz = O.forces.f(plate)[2] + st["applied"]["F"] - plate_constant_z
        else:
            fz = 0.0
        z = pstate.pos[2]
        vals = [load_force(step * dt, P, Tl, Tu), z, z0 - z, fz]
        return "%d,%s,%s,%d,%s,%d,%s\n" % (step, scenes.num(O.time), ",".join(scenes.num(v) for v in vals),
                                           len(vol), scenes.num(math.fsum(vol.values())),
                                           len(st["breakages"]), scenes.num(st["removed"]))

    rows = [row(0)] if resume is None else state["rows"]
    first = O.iter
    last = steps if segment == 0 else min(steps, (first // segment + 1) * segment)
    t0 = time.perf_counter()
    for step in range(first + 1, last + 1):
        O.step()
        drift["max_xy"] = max(drift["max_xy"], math.hypot(pstate.pos[0] - x0, pstate.pos[1] - y0))
        drift["max_angvel"] = max(drift["max_angvel"], pstate.angVel.norm())
        if step % sc["every"] == 0 or step == steps:
            rows.append(row(step))
            now = time.perf_counter()
            sys.stderr.write("oedometer.py: step %d/%d, %.1f s, %.3g s/step, F %.4g N, displacement %.4g m, "
                             "%d breakage(s)\n" % (step, steps, now - t0, (now - t0) / (step - first),
                                                   load_force(step * dt, P, Tl, Tu), z0 - pstate.pos[2],
                                                   len(st["breakages"])))
            sys.stderr.flush()
    seconds = time.perf_counter() - t0
    # Wall times as fixed-width text: the file a segment starts from then has the same length
    # whatever the clock said (its bytes move YADE's heap).
    segments.append([first, last, "%.6e" % seconds])
    if last < steps:
        return "checkpoint", {
            "format": CHECKPOINT_FORMAT, "load_sha256": digest, "yade_version": yade.config.version,
            "segment": segment, "step": last, "steps": steps, "ids": ids,
            "names": {str(k): v for k, v in sorted(names.items())}, "st": st, "drift": drift,
            "plate": {"initial_position": [x0, y0, z0],
                      "initial_orientation_wxyz": scenes.quat(q0)},
            "initial": initial, "rows": rows, "segments": segments}
    if st["load_calls"] != steps:
        raise RuntimeError("the load ran %d times in %d steps" % (st["load_calls"], steps))
    vol1 = polys()
    vers = libVersions.getAllVersionsCpp()
    dq = pstate.ori * q0.conjugate()
    total = math.fsum(float(s) for _, _, s in segments)
    info = {"format": FORMAT, "name": sc["name"], "scene_file": sc["file"],
            "yade_version": yade.config.version, "cgal_version": vers.get("cgal", [None, None])[1],
            "steps": steps, "dt": dt, "output_every": sc["every"], "damping": sc["damping"],
            "gravity": sc["gravity"], "load": dict(sc["load"], shape="haversine",
                                                  plate=sc["bodies"][sc["plate"]]["name"]),
            "mapping": {"strength": sc["f0"] / 1e6, "f0": sc["f0"], "iterPeriod": check,
                        "firstIterRun": check - 1, "min_volume": common.real(min_volume),
                        "min_volume_exact": str(sc["min_volume"]),
                        "plate_id": plate, "plate_blockedDOFs": sc["bodies"][sc["plate"]]["blocked"],
                        "load_runner": "PyRunner(iterPeriod=1, initRun=True) after ForceResetter: "
                                       "O.forces.addF(plate, (0, 0, -F(O.iter dt)))",
                        "removal": "PyRunner after PolyhedraSplitter: erases pieces with GetVolume() < min_volume"},
            "plate": {"initial_position": common.vec(Vector3(x0, y0, z0)),
                      "mass": common.real(pstate.mass),
                      "final_z": common.real(pstate.pos[2]),
                      "max_xy_drift": common.real(drift["max_xy"]),
                      "max_angular_velocity": common.real(drift["max_angvel"]),
                      "rotation_angle": common.real(rotation_angle(dq))},
            "initial": initial,
            "final": {"crushable_bodies": len(vol1), "volume": math.fsum(vol1.values())},
            "totals": {"breakages": len(st["breakages"]), "removed_volume": st["removed"],
                       "erased_pieces": st["erased_count"], "erased_volume": st["erased"],
                       "gap_volume": st["gap"]},
            "wall_time": {"stepping_seconds": total, "seconds_per_step": total / steps if steps else None,
                          "segments": [{"first_step": a, "last_step": b, "stepping_seconds": float(s)}
                                       for a, b, s in segments]},
            "breakages": st["breakages"]}
    return "done", HEAD + "".join(rows), info


def write_checkpoint(state):
    """The checkpoint in the working directory: YADE's scene (O.save, binary) and the Python
    state. The clocks that YADE keeps and never reads here are zeroed first (the periodic
    engines' realLast, the scene's time-stamp tags, the polyhedra's seeds), so that a
    checkpoint's bytes depend on the run alone, but for the scene's `speed` (iterations per
    second, read-only); the process ends right after, so nothing of this reaches the stepping."""
    for e in O.engines:
        if isinstance(e, PeriodicEngine):
            e.realLast = 0.0
    for k in ("isoTime", "id", "d.id", "id.d"):
        if k in O.tags.keys():
            O.tags[k] = "0"
    for b in O.bodies:
        if b is not None:
            b.shape.seed = 0  # time(NULL) at its creation; read only when YADE makes a random shape
    tmp = "checkpoint-tmp.yade.gz"
    O.save(tmp)
    os.replace(tmp, CHECKPOINT_SCENE)
    common.write_atomically(CHECKPOINT_STATE, json.dumps(state, indent=1, ensure_ascii=True,
                                                         allow_nan=False) + "\n")


def main(argv):
    usage = ("usage: %s OUT_PREFIX LOAD.json [--segment N] [--resume DIR] (YADE's python; see the header)\n"
             % argv[0])
    args, opts = [], {"--segment": "0", "--resume": None}
    k = 1
    while k < len(argv):
        if argv[k] in opts and k + 1 < len(argv):
            opts[argv[k]] = argv[k + 1]
            k += 2
        else:
            args.append(argv[k])
            k += 1
    if len(args) != 2 or not opts["--segment"].isdigit():
        sys.stderr.write(usage)
        return 2
    prefix, src = args
    segment = int(opts["--segment"])
    sc = read(src)
    digest = sha256_file(src)
    result = run(sc, segment, opts["--resume"], digest)
    if result[0] == "checkpoint":
        state = result[1]
        write_checkpoint(state)
        common.write_atomically(prefix + ".partial.csv", HEAD + "".join(state["rows"]))
        sys.stderr.write("oedometer.py: %s: checkpoint at step %d of %d (%s and %s)\n"
                         % (sc["name"], state["step"], sc["steps"], CHECKPOINT_SCENE, CHECKPOINT_STATE))
        return SEGMENT_DONE
    _, csv, info = result
    common.write_run(prefix, csv, info)
    seconds = info["wall_time"]["stepping_seconds"]
    sys.stderr.write("oedometer.py: %s: %d steps in %.1f s of YADE stepping (%.3g s/step, %d segment(s)), "
                     "%d breakage(s), %d piece(s) erased\n"
                     % (sc["name"], sc["steps"], seconds, seconds / sc["steps"] if sc["steps"] else 0.0,
                        len(info["wall_time"]["segments"]), info["totals"]["breakages"],
                        info["totals"]["erased_pieces"]))
    return 0


if __name__ == "__main__" or __name__ == "yade":
    common.entry(main, "oedometer.py", scenes.isolate.InputError)
