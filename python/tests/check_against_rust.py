"""Compares the polyoracle Python package's values with the Rust engine's outputs, bit for bit.

Usage: check_against_rust.py --repo REPO --work WORK [--plant bodies]

WORK holds what scripts/python/check makes with target/release/polyoracle:
  lib.json              polyoracle grains --count 5
  drop/                 polyoracle run scripts/scenes/drop_spin.json, stopped at step 3000
                        (--stop-after) and resumed to its end (5000)
  drop-3000.json        the checkpoint of step 3000 (copied before resuming)
  drop-3000-state.json  polyoracle state-at drop-3000.json
  drop-state.json       polyoracle state-at drop/final.json
  drop-at.json          polyoracle scene-at drop/final.json
  oed/                  polyoracle oedometer --preset smoke --config scripts/oedometer/quick.json
                        --f0 12.5 (a load stage with a breakage into 4 pieces)
  oed-state.json        polyoracle state-at oed/f0-12.5/final.json
  oed-at.json           polyoracle scene-at oed/f0-12.5/final.json
  peak-state.json       polyoracle state-at golden/oedometer/paper/peak.json

Every comparison prints how many values it compared. Then errors are planted (one ulp in a
golden f64, a case input, a bodies.csv position, a VTK point, a checkpoint position) and each must
be detected. Exit status 1 on any mismatch or undetected plant. With --plant bodies, the run's
bodies.csv is replaced by a planted copy and only the run comparison runs (it must then fail).
"""

import argparse
import math
import os
import re
import shutil
import sys
import time
import xml.etree.ElementTree as ET
from fractions import Fraction

import numpy as np

import polyoracle as po


class Check:
    """Counts compared values and mismatches of one comparison."""

    def __init__(self, name):
        self.name = name
        self.compared = 0
        self.mismatches = []

    def fail(self, what):
        self.mismatches.append(what)

    def bits(self, what, got, want):
        """Equal f64 bits, elementwise (shapes must agree)."""
        g = np.asarray(got, dtype=np.float64)
        w = np.asarray(want, dtype=np.float64)
        if g.shape != w.shape:
            self.fail("%s: shape %s, expected %s" % (what, g.shape, w.shape))
            return
        self.compared += g.size
        shape = g.shape
        g, w = g.reshape(-1), w.reshape(-1)
        for k in np.nonzero(g.view(np.uint64) != w.view(np.uint64))[0]:
            idx = [int(i) for i in np.unravel_index(k, shape)] if shape else []
            self.fail("%s%s: %r, expected %r" % (what, idx, float(g[k]), float(w[k])))

    def equal(self, what, got, want, count=1):
        self.compared += count
        if got != want:
            self.fail("%s: %s, expected %s" % (what, _short(got), _short(want)))

    def line(self):
        return "%s: %d values compared, %d mismatches" % (self.name, self.compared, len(self.mismatches))


def _short(x, n=160):
    s = repr(x)
    return s if len(s) <= n else s[: n // 2] + " ... " + s[-n // 2 :]


def f64_bits(x):
    return np.asarray(x, dtype=np.float64).view(np.uint64)


def sorted_exact(points):
    return sorted(tuple(p) for p in points)


def sorted_bits(points):
    a = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    return sorted(tuple(int(b) for b in row) for row in a.view(np.uint64))


def next_up(text):
    """The text of the next f64 above the number written as ``text``."""
    return repr(float(np.nextafter(float(text), math.inf)))


# ----------------------------------------------------------------------------------------
# golden results and grain libraries: the f64 of every exact value is its f64 field


def pairs(node, path=""):
    """Every output value (an object with exact and f64) of parsed JSON, with its path."""
    if isinstance(node, dict):
        if "exact" in node and "f64" in node:
            yield path, node
        for k, v in node.items():
            if k not in ("exact", "f64"):
                yield from pairs(v, path + "." + k if path else k)
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from pairs(v, "%s.%d" % (path, i))


def blocks(node):
    """Every polyhedron block of parsed JSON."""
    if isinstance(node, dict):
        if "vertices" in node and "faces" in node and "volume" in node:
            yield node
        for v in node.values():
            yield from blocks(v)
    elif isinstance(node, list):
        for v in node:
            yield from blocks(v)


def check_exact_f64(check, entries):
    """entries: (label, parsed JSON) pairs."""
    n_blocks = 0
    for label, raw in entries:
        for path, node in pairs(raw):
            exact = po.values(node, exact=True)
            if exact is None:  # irrational value (sigma_e, f_t): no exact field
                continue
            check.bits("%s %s" % (label, path), po.to_f64(exact), po.values(node))
        for b in blocks(raw):
            p = po.ConvexPolyhedron(b)
            n_blocks += 1
            check.bits(label + " block vertices", po.to_f64(p.vertices(exact=True)), p.vertices())
            check.bits(label + " block volume", po.to_f64(p.volume(exact=True)), p.volume())
            check.bits(label + " block centroid", po.to_f64(p.centroid(exact=True)), p.centroid())
            if "inertia" in b:
                check.bits(label + " block inertia", po.to_f64(p.inertia(exact=True)), p.inertia())
            planes = p.planes(exact=True)
            check.equal(label + " integer planes", all(x.denominator == 1 for x in planes.flat), True)
    return n_blocks


def check_golden(repo, files=None):
    check = Check("golden/exact: f64 of every exact value vs its f64 field")
    files = files or sorted(
        os.path.join(repo, "golden/exact", f)
        for f in os.listdir(os.path.join(repo, "golden/exact"))
        if f.endswith(".json")
    )
    n_results = n_blocks = 0
    for f in files:
        res = po.load(f)
        n_results += len(res)
        n_blocks += check_exact_f64(
            check, (("%s %s" % (os.path.basename(f), r.id), r.raw) for r in res)
        )
    check.name += " (%d files, %d results, %d polyhedron blocks)" % (len(files), n_results, n_blocks)
    return check


def splitmix64(seed):
    m = (1 << 64) - 1
    s = seed
    while True:
        s = (s + 0x9E3779B97F4A7C15) & m
        z = s
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & m
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & m
        yield z ^ (z >> 31)


def check_library(path):
    lib = po.load(path)
    check = Check("grain library %s: f64 of exact values, seeds (SplitMix64)" % os.path.basename(path))
    check.equal("count", len(lib), lib.count)
    seeds = splitmix64(lib.seed)
    for g in lib:
        check.equal("grain %d seed" % g.index, g.seed, next(seeds))
    n = check_exact_f64(check, (("grain %d" % g.index, g.raw) for g in lib))
    check.name += " (%d grains, %d blocks)" % (len(lib), n)
    return check


# ----------------------------------------------------------------------------------------
# case inputs: every hull/mass result vertex is one of the case's points, exactly


def check_cases(repo, cases_file=None):
    cases_file = cases_file or os.path.join(repo, "golden/cases/hull.json")
    check = Check("golden cases: result vertices among the case's input points, exactly")
    n_cases = inexact = 0
    for name in ("hull", "mass"):
        cf = cases_file if name == "hull" else os.path.join(repo, "golden/cases/mass.json")
        cases = po.load(cf)
        results = po.load(os.path.join(repo, "golden/exact/%s.json" % name))
        key = "points" if name == "hull" else "vertices"
        for case in cases:
            r = results[case.id]
            if r.status != "ok":
                continue
            n_cases += 1
            pts = set(tuple(p) for p in case.value(key, exact=True))
            raw_pts = case.get(key)
            # inputs whose decimal text is not their f64: the nearest-f64 rule decides them
            inexact += sum(
                1
                for p in raw_pts
                for x in p
                if isinstance(x, po.Num) and Fraction(str(x)) != po.to_fraction(x)
            )
            for k, v in enumerate(r.polyhedron.vertices(exact=True)):
                check.equal("%s vertex %d in the inputs" % (case.id, k), tuple(v) in pts, True)
    check.name += " (%d cases; %d input numbers whose decimal text is not an f64)" % (n_cases, inexact)
    return check


# ----------------------------------------------------------------------------------------
# runs: CSV files, checkpoints, states, scene-at, VTK


def read_vtu(path):
    """{body id: its cell's points (f64)} and the snapshot's step, from a .vtu file."""
    root = ET.parse(path).getroot()
    arrays = {}
    for da in root.iter("DataArray"):
        arrays.setdefault(da.get("Name"), da.text or "")
    pts_el = root.find(".//Points/DataArray")
    pts = np.array([float(x) for x in pts_el.text.split()], dtype=np.float64).reshape(-1, 3)
    conn = [int(x) for x in arrays["connectivity"].split()]
    offsets = [int(x) for x in arrays["offsets"].split()]
    ids = [int(x) for x in arrays["body_id"].split()]
    cells = {}
    start = 0
    for body, end in zip(ids, offsets):
        cells[body] = pts[conn[start:end]]
        start = end
    return cells, int(arrays["step"].split()[0])


def check_bodies_csv(check, bodies_csv, ck):
    """bodies.csv rows of the checkpoint's step vs its state, active bodies in order."""
    rows = bodies_csv.where(step=ck.step)
    active = np.nonzero(ck.active)[0]
    check.equal("bodies.csv bodies at step %d" % ck.step, list(rows["body"]), list(active))
    if len(rows) != len(active):
        return
    for cols, arr, what in (
        (("x", "y", "z"), ck.positions(), "position"),
        (("vx", "vy", "vz"), ck.velocities(), "velocity"),
        (("wx", "wy", "wz"), ck.angular_velocities(), "angular velocity"),
        (("qw", "qx", "qy", "qz"), ck.orientations(), "orientation"),
    ):
        got = np.stack([rows[c] for c in cols], axis=1)
        check.bits("bodies.csv %s at step %d" % (what, ck.step), got, arr[active])
    check.bits("bodies.csv time at step %d" % ck.step, rows["time"], np.full(len(rows), ck.time))


def check_series_csv(check, series, ck):
    last = series.where(step=ck.step)
    check.equal("series.csv has one row at step %d" % ck.step, len(last), 1)
    if len(last) != 1:
        return
    check.bits("series.csv time", last["time"], [ck.time])
    check.equal("series.csv bodies (active)", int(last["bodies"][0]), int(ck.active.sum()))
    check.equal("series.csv breakages", int(last["breakages"][0]), len(ck.breakages))
    check.equal("series.csv contacts", int(last["contacts"][0]), len(ck.contacts))
    check.bits("series.csv removed_mass", last["removed_mass"], [ck.value("removed_mass")])
    e = ck.energy
    for col, k in (("contact_work", "contact_work"), ("gravity_work", "gravity_work"),
                   ("external_work", "external_work"), ("damping_work", "damping_work"),
                   ("friction_work", "friction"), ("removed_kinetic", "removed_kinetic")):
        check.bits("series.csv %s" % col, last[col], [e[k]])


def check_contacts_csv(check, contacts, ck):
    rows = contacts.where(step=ck.step)
    want = [tuple(int(x) for x in c["pair"]) for c in ck.contacts]
    check.equal("contacts.csv pairs at step %d" % ck.step, list(zip(rows["a"], rows["b"])), want, len(want))
    if len(rows) != len(want) or not want:
        return
    check.bits("contacts.csv normal", np.stack([rows[c] for c in ("nx", "ny", "nz")], 1),
               np.array([po.values(c["normal"]) for c in ck.contacts]))
    check.bits("contacts.csv shear force", np.stack([rows[c] for c in ("fsx", "fsy", "fsz")], 1),
               np.array([po.values(c["shear"]) for c in ck.contacts]))


def check_breakages_csv(check, breakages, ck):
    want = ck.breakages
    check.equal("breakages.csv rows", len(breakages), len(want))
    if len(breakages) != len(want) or not want:
        return
    check.equal("breakages.csv step", list(breakages["step"]), [b["step"] for b in want], len(want))
    check.equal("breakages.csv body", list(breakages["body"]), [b["body"] for b in want], len(want))
    check.equal("breakages.csv pieces", [list(p) for p in breakages["pieces"]], [b["pieces"] for b in want], len(want))
    dt = ck.scene.dt
    check.bits("breakages.csv time (step dt)", breakages["time"], [b["step"] * dt for b in want])
    for k in ("sigma_e", "f_t", "removed_volume", "removed_mass"):
        check.bits("breakages.csv %s" % k, breakages[k], [float(b[k]) for b in want])


def check_state(check, state, ck):
    """The state's bodies: the checkpoint's active bodies, same poses."""
    active = [int(i) for i in np.nonzero(ck.active)[0]]
    check.equal("state ids (active bodies)", state.ids, active, len(active))
    pos, ori = ck.positions(), ck.orientations()
    for i in state.ids:
        check.bits("state position %d" % i, state.position(i), pos[i])
        check.bits("state orientation %d" % i, state.orientation(i), ori[i])


def check_world(check, ck, local_state, scene_at, vtu_path):
    """World vertices from the checkpoint's poses and the state's local shapes: exactly the
    scene-at shapes (scene bodies), and rounded, the VTK snapshot's points (every active body)."""
    cells, step = read_vtu(vtu_path)
    check.equal("%s step" % os.path.basename(vtu_path), step, ck.step)
    check.equal("%s cells: the active bodies" % os.path.basename(vtu_path), sorted(cells),
                [int(i) for i in np.nonzero(ck.active)[0]])
    n_exact = n_vtk = 0
    active = [int(i) for i in np.nonzero(ck.active)[0]]
    # scene-at writes the active bodies in order (a crushed parent is left out, its pieces follow).
    check.equal("scene-at bodies: the active bodies", len(scene_at.bodies), len(active))
    for k, i in enumerate(active):
        w = ck.world_vertices(i, local_state, exact=True)
        if k < len(scene_at.bodies):
            want = scene_at.shape_vertices(k, exact=True)
            check.equal("body %d world vertices (exact) vs scene-at" % i, sorted_exact(w), sorted_exact(want), w.size)
            n_exact += len(w)
        check.compared += w.size
        if sorted_bits(po.to_f64(w)) != sorted_bits(cells.get(i, np.empty((0, 3)))):
            check.fail("body %d world vertices (f64) vs %s" % (i, os.path.basename(vtu_path)))
        n_vtk += len(w)
    return n_exact, n_vtk


def check_drop(work, bodies_csv_path=None):
    d = os.path.join(work, "drop")
    check = Check("run drop_spin (resumed at step 3000)")
    final = po.load(os.path.join(d, "final.json"))
    ck3000 = po.load(os.path.join(work, "drop-3000.json"))
    bodies = po.load(bodies_csv_path or os.path.join(d, "bodies.csv"))
    check.equal("checkpoint copied at step 3000", ck3000.step, 3000)
    check.equal("final step", final.step, final.scene.steps)
    for ck in (ck3000, final):
        check_bodies_csv(check, bodies, ck)
    check_series_csv(check, po.load(os.path.join(d, "series.csv")), final)
    check_contacts_csv(check, po.load(os.path.join(d, "contacts.csv")), final)
    check_breakages_csv(check, po.load(os.path.join(d, "breakages.csv")), final)
    check_state(check, po.load(os.path.join(work, "drop-3000-state.json")), ck3000)
    check_state(check, po.load(os.path.join(work, "drop-state.json")), final)
    # local shapes from the state of step 3000, poses of step 5000
    n_exact, n_vtk = check_world(
        check, final, po.load(os.path.join(work, "drop-3000-state.json")),
        po.load(os.path.join(work, "drop-at.json")),
        os.path.join(d, "vtk", "%s_%08d.vtu" % (final.scene.name, final.step)),
    )
    check.name += ": CSV vs checkpoints, state-at, world vertices (%d exact, %d f64)" % (n_exact, n_vtk)
    return check


def check_oedometer(work):
    out = os.path.join(work, "oed")
    stage = os.path.join(out, "f0-12.5")
    check = Check("oedometer (quick configuration, f0 12.5 MPa)")
    final = po.load(os.path.join(stage, "final.json"))
    peak = po.load(os.path.join(stage, "peak.json"))
    scene = po.load(os.path.join(stage, "stage.json"))
    series = po.load(os.path.join(stage, "series.csv"))
    breakages = po.load(os.path.join(stage, "breakages.csv"))
    summary = po.load(os.path.join(out, "summary.json"))
    check.equal("checkpoint scene is stage.json", final.scene.data, scene.data)
    plate = scene.index(scene.raw["oedometer"]["plate"])
    z = series["plate_z"]
    check.bits("series displacement = plate_z(0) - plate_z", series["displacement"], z[0] - z)
    for ck in (peak, final):
        row = series.where(step=ck.step)
        check.bits("series plate_z at step %d" % ck.step, row["plate_z"], [ck.positions()[plate, 2]])
    mats = final.scene.materials
    crushable = [i for i in range(len(final)) if mats[_material(final, i)].get("crushable", False)]
    check.equal("series bodies (active crushable)", int(series["bodies"][-1]),
                sum(1 for i in crushable if final.active[i]))
    check.equal("series breakages", int(series["breakages"][-1]), len(final.breakages))
    check_breakages_csv(check, breakages, final)
    v = summary.variant(12.5e6)
    check.equal("summary steps", v["steps"], final.step)
    check.equal("summary steps = last row", v["steps"], int(series["step"][-1]))
    check.equal("summary breakages", v["breakages"], len(breakages))
    check.equal("summary undecided_checks", v["undecided_checks"], int(final.raw.get("undecided", 0)))
    check.equal("summary grains_at_start", v["grains_at_start"], int(series["bodies"][0]))
    check.equal("summary bodies_at_end", v["bodies_at_end"], int(series["bodies"][-1]))
    check.bits("summary peak_displacement", v["peak_displacement"], series["displacement"].max())
    check.bits("summary residual_displacement", v["residual_displacement"], series["displacement"][-1])
    check.bits("summary peak_plate_force", v["peak_plate_force"], series["plate_fz"].max())
    # the same stage run alone from its file (--stage): its summary holds the same record
    alone = po.load(os.path.join(work, "oed-stage", "summary.json"))
    check.equal("stage summary name", alone.name, scene.name)
    check.bits("stage summary dt", alone.dt, summary.dt)
    check.equal("stage summary variant", alone.variant, v)
    # preparation: the fall stage's series against its final checkpoint and the summary
    fall_dir = os.path.join(out, "prep", "fall")
    fall = po.load(os.path.join(fall_dir, "final.json"))
    fs = po.load(os.path.join(fall_dir, "series.csv"))
    check.equal("fall series last step", int(fs["step"][-1]), fall.step)
    check.bits("fall series time", fs["time"][-1:], [fall.time])
    free = [i for i, b in enumerate(fall.scene.bodies) if b.get("motion", "free") == "free" and fall.active[i]]
    check.bits("fall series max_z", fs["max_z"][-1:], [fall.positions()[free, 2].max()])
    check.equal("summary fall steps", summary.data["fall"]["steps"], fall.step)
    check.bits("summary fall time", summary.data["fall"]["time"], fall.time)
    check.equal("fall series phase", set(fs["phase"]), {"fall"}, len(fs))
    # the settled packing is the load stage's start
    settled = po.load(os.path.join(out, "prep", "settled.json"))
    names = scene.names
    n_same = 0
    for i, name in enumerate(settled.names):
        j = names.index(name)
        a, b = settled.shape_vertices(i, exact=True), scene.shape_vertices(j, exact=True)
        check.equal("settled %s = stage %s" % (name, name), sorted_exact(a), sorted_exact(b), a.size)
        n_same += 1
    state = po.load(os.path.join(work, "oed-state.json"))
    check_state(check, state, final)
    n_exact, n_vtk = check_world(check, final, state, po.load(os.path.join(work, "oed-at.json")),
                                 os.path.join(stage, "vtk", "end.vtu"))
    n_pieces = len(final.pieces)
    check.name += (": series, breakages, summary, --stage summary, fall stage, "
                   "settled = stage (%d bodies), "
                   "world vertices (%d exact, %d f64, %d pieces)" % (n_same, n_exact, n_vtk, n_pieces))
    return check


def _material(ck, i):
    n = len(ck.scene.bodies)
    if i < n:
        name = ck.scene.bodies[i]["material"]
        return [m["name"] for m in ck.scene.materials].index(name)
    return int(ck.pieces[i - n]["material"])


# ----------------------------------------------------------------------------------------
# the paper's peak: world vertices from peak.json's poses = the golden contact cases' shapes

NOTE = re.compile(r"bodies (\d+) \(([^)]*)\) \(a\) and (\d+) \(([^)]*)\) \(b\)")


def check_peak(repo, work, offset_ulp=None):
    check = Check("paper peak (golden/oedometer/paper/peak.json) vs golden/cases/paper_peak.json")
    peak = po.load(os.path.join(repo, "golden/oedometer/paper/peak.json"))
    state = po.load(os.path.join(work, "peak-state.json"))
    cases = po.load(os.path.join(repo, "golden/cases/paper_peak.json"))
    check_state(check, state, peak)
    world = {}
    names = peak.names
    n_pieces = 0
    for case in cases:
        m = NOTE.search(case.note or "")
        if not m:
            check.fail("%s: note names no bodies" % case.id)
            continue
        for idx, name, key in ((int(m.group(1)), m.group(2), "a"), (int(m.group(3)), m.group(4), "b")):
            check.equal("%s body %d name" % (case.id, idx), names[idx], name)
            if idx not in world:
                if offset_ulp is not None and idx == offset_ulp:
                    # planted: the position one ulp off in x
                    b = peak.raw["bodies"][idx]
                    pos = [po.Num(next_up(b["pos"][0]))] + list(b["pos"][1:])
                    world[idx] = po.rigid_motion(state.local_vertices(idx, exact=True), b["ori"], pos, exact=True)
                else:
                    world[idx] = peak.world_vertices(idx, state, exact=True)
                n_pieces += "." in name
            got = world[idx]
            want = case.value(key + ".vertices", exact=True)
            check.equal("%s %s (body %d) world vertices" % (case.id, key, idx), sorted_exact(got), sorted_exact(want), got.size)
    check.name += " (%d cases, %d bodies of which %d pieces, %d vertices)" % (
        len(cases), len(world), n_pieces, sum(len(w) for w in world.values()))
    return check


# ----------------------------------------------------------------------------------------
# planted errors


def replace_once(src, dst, pattern, change):
    """Copies src to dst with the first match of pattern (group 1 a number) changed."""
    with open(src, encoding="utf-8") as f:
        text = f.read()
    m = re.search(pattern, text)
    if m is None:
        raise RuntimeError("%s: nothing to plant (%s)" % (src, pattern))
    text = text[: m.start(1)] + change(m.group(1)) + text[m.end(1) :]
    with open(dst, "w", encoding="utf-8") as f:
        f.write(text)
    return m.group(1), change(m.group(1))


def plant_bodies(work, dst):
    """bodies.csv of the drop run with the last row's x one ulp up."""
    src = os.path.join(work, "drop", "bodies.csv")
    with open(src, encoding="utf-8") as f:
        lines = f.read().splitlines()
    head = lines[0].split(",")
    k = head.index("x")
    row = lines[-1].split(",")
    row[k] = next_up(row[k])
    lines[-1] = ",".join(row)
    with open(dst, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")


def planted(repo, work):
    """Each planted error must give at least one mismatch."""
    pdir = os.path.join(work, "planted")
    os.makedirs(pdir, exist_ok=True)
    out = []

    f = os.path.join(pdir, "mass.json")
    replace_once(os.path.join(repo, "golden/exact/mass.json"), f,
                 r'"volume":\s*\{"exact":\s*"[^"]*",\s*"f64":\s*([-0-9.eE+]+)', next_up)
    out.append(("golden volume f64 one ulp up", check_golden(repo, [f])))

    hull = os.path.join(pdir, "hull.json")
    replace_once(os.path.join(repo, "golden/cases/hull.json"), hull,
                 r'"id":\s*"hull-unit-cube".*?"points":\s*\[\[([-0-9.eE+]+)', next_up)
    out.append(("case input one ulp up", check_cases(repo, hull)))

    b = os.path.join(pdir, "bodies.csv")
    plant_bodies(work, b)
    out.append(("bodies.csv position one ulp up", check_drop(work, b)))

    # one VTK point one ulp up: compared through a copy of the run directory's snapshot
    d = os.path.join(pdir, "drop")
    if os.path.exists(d):
        shutil.rmtree(d)
    shutil.copytree(os.path.join(work, "drop"), d, ignore=shutil.ignore_patterns("*.vtk", "*_contacts.vtu"))
    final = po.load(os.path.join(d, "final.json"))
    vtu = os.path.join(d, "vtk", "%s_%08d.vtu" % (final.scene.name, final.step))
    replace_once(vtu, vtu, r'<Points>\s*<DataArray[^>]*>\S+ \S+ \S+ ([-0-9.eE+]+)', next_up)
    c = Check("world vertices vs a planted VTK point")
    check_world(c, final, po.load(os.path.join(work, "drop-3000-state.json")),
                po.load(os.path.join(work, "drop-at.json")), vtu)
    out.append(("VTK point one ulp up", c))

    # scene-at: one exact coordinate of the brick changed by one unit of its numerator
    sa = os.path.join(pdir, "drop-at.json")
    replace_once(os.path.join(work, "drop-at.json"), sa,
                 r'"name":\s*"brick".*?"vertices":\s*\[\["(-?[0-9]+)/', lambda t: str(int(t) + 1))
    c = Check("world vertices vs a planted scene-at coordinate")
    check_world(c, final, po.load(os.path.join(work, "drop-3000-state.json")), po.load(sa),
                os.path.join(work, "drop", "vtk", os.path.basename(vtu)))
    out.append(("scene-at coordinate changed", c))

    out.append(("peak position one ulp up", check_peak(repo, work, offset_ulp=155)))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repo", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--plant", choices=["bodies"], help="replace the run's bodies.csv by a planted copy")
    args = ap.parse_args()
    t0 = time.time()
    print("package: polyoracle %s from %s" % (po.__version__, os.path.dirname(po.__file__)))
    bodies_csv = None
    if args.plant == "bodies":
        bodies_csv = os.path.join(args.work, "planted-bodies.csv")
        plant_bodies(args.work, bodies_csv)
    if args.plant:
        checks = [check_drop(args.work, bodies_csv)]
    else:
        checks = [
            check_golden(args.repo),
            check_cases(args.repo),
            check_library(os.path.join(args.work, "lib.json")),
            check_drop(args.work),
            check_oedometer(args.work),
            check_peak(args.repo, args.work),
        ]
    failed = False
    total = 0
    for c in checks:
        print(c.line())
        total += c.compared
        for m in c.mismatches[:10]:
            print("  MISMATCH " + m)
        if len(c.mismatches) > 10:
            print("  ... %d more" % (len(c.mismatches) - 10))
        failed |= bool(c.mismatches) or c.compared == 0
    print("compared: %d values in %d checks, %s" % (total, len(checks), "MISMATCHES" if failed else "all equal"))
    if args.plant is None:
        for what, c in planted(args.repo, args.work):
            ok = len(c.mismatches) > 0
            print("planted %s: %s (%d mismatches)" % (what, "detected" if ok else "NOT DETECTED", len(c.mismatches)))
            failed |= not ok
    print("%.1f s" % (time.time() - t0))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
