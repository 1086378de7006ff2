#!/usr/bin/env python3
"""Compare polyoracle's DEM engine with YADE on the same scenes and write golden/yade/SCENES.md.

    python3 scripts/yade/scenes_report.py [--polyoracle BIN] [--scene-dir DIR] [--yade DIR]
                                          [--out PATH] [--verify DIR]

For every scene of DIR/index.json (the YADE runs of scripts/yade/scenes.py, checked in under
golden/yade/scenes/) it runs our engine on the same scene file (`polyoracle run`, with output at
every step, into a scratch directory), compares the two (contact times, trajectories, contact
forces, energies) and writes the report: the checks tests/yade_scenes.rs asserts, with the same
tolerances and reasons, and the largest differences observed. The report depends only on the
scene files, the YADE files and our engine's output (no timestamps, no machine names).

--verify DIR: also evaluate the checks on the YADE output in DIR (a fresh run whose bytes differ
from the checked-in one: another heap layout) and exit 1 if any fails (scripts/yade/run --check).
The report itself is always made from --yade.

Standard library only. Our engine is `target/release/polyoracle` (build it first:
`cargo build --release`); golden/yade/README.md ("Scenes") explains what is compared.
"""

import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FORMAT = "polyoracle-yade-scenes/1"

# Tolerances, per scene and check (the same constants, with the measurements and reasons, are in
# tests/yade_scenes.rs; golden/yade/README.md, "Scenes", explains them). Units: steps for contact
# times, m, m/s, rad/s, rad; "_rel" relative to our value (to our peak for force series).
# A check absent from a scene's table is not made for it.
TOL = {
    # Two equal 40 mm cubes head-on. Their side faces are coplanar, so the paper's shell-curve
    # normal is degenerate: once rounding tilts a cube (our MPFR normal's 1e-80 residue, YADE's
    # double rounding), the side faces of P_I come from either cube and the least-squares normal
    # tilts by up to overlap / side (2.7e-3 rad), differently in the two engines. Sideways motion
    # and spin are not compared, only bounded; the motion along the axis is compared.
    "head_on": {
        "first_contact": 1, "intervals": 1,  # steps; measured 0, 0
        "final_vx": 5e-5,           # m/s, x velocity of each cube at the end; measured 5.1e-6
        "peak_force_rel": 1e-4,     # peak sum of |F_n|; measured 6.9e-6
        "kinetic_end_rel": 1e-4,    # kinetic energy at the end; measured 1.4e-5
        "energy_change": 1e-3,      # |KE_end / KE_0 - 1|, each engine; measured 2.5e-4, 2.4e-4
        "sideways_speed": 5e-3,     # m/s, |(v_y, v_z)| at the end, each engine; 2.1e-3, 9.8e-4
        "spin": 0.5,                # rad/s, |w| at the end, each engine; measured 0.16, 0.074
    },
    # A 40 mm and a 30 mm cube head-on: the small one's face lies inside the large one's, the
    # normal is exact, nothing breaks the symmetry: the two engines agree to rounding.
    "head_on_unequal": {
        "first_contact": 1, "intervals": 1,  # measured 0, 0
        "position": 1e-12,          # m; measured 7.2e-17
        "velocity": 1e-10,          # m/s; measured 4.0e-14
        "angular_velocity": 1e-10,  # rad/s; measured 9.0e-16
        "final_vx": 1e-10,          # m/s; measured 4.0e-14
        "peak_force_rel": 1e-10,    # measured 3.5e-15
        "kinetic_end_rel": 1e-10,   # measured 9.5e-14
        "energy_change": 2e-3,      # each engine: the leapfrog's error at omega dt = 0.095; 7.2e-4
        "sideways_speed": 1e-12,    # m/s, each engine; measured 1e-17
        "spin": 1e-12,              # rad/s, each engine; measured 9e-16
    },
    # A brick dropped flat on a fixed plate (1 mm fall, 11 impacts, at rest at the end).
    "drop": {
        "first_contact": 1, "intervals": 1,  # measured 0, 0
        "position": 1e-7,           # m, at the output steps; measured 2.2e-9
        "velocity": 1e-4,           # m/s; measured 6.7e-6
        "force_series_rel": 1e-3,   # sum of |F_n| at every step / our peak; measured 9.1e-5
        "peak_force_rel": 1e-10,    # at the first impact, where all agrees; measured 3.0e-14
        "final_height": 1e-8,       # m; measured 1.0e-10
        "support_rel": 0.02,        # |sum F_n - m g| / m g at the end, each engine; 6.2e-3, 6.1e-3
        "drift": 1e-12,             # m, largest |x|, |y| of the brick, each engine; 2.0e-15
        "drift_spin": 1e-9,         # rad/s, largest |w| of the brick, each engine; 5.6e-11
    },
    # The same brick spinning at 3 rad/s about y: it lands on an edge and rocks, with friction.
    "drop_spin": {
        "first_contact": 1, "intervals": 1,  # measured 0, 0
        "position": 1e-8,           # m; measured 2.9e-11
        "velocity": 1e-5,           # m/s; measured 1.8e-7
        "angular_velocity": 1e-3,   # rad/s; measured 1.3e-5
        "rotation": 1e-6,           # rad, angle between the rotations since step 0; measured 1.8e-9
        "force_series_rel": 1e-5,   # measured 2.1e-7
        "shear_rel": 1e-4,          # |F_s difference| / our peak sum of |F_n|; measured 7.0e-6
        "peak_force_rel": 1e-10,    # measured 5.4e-14
        "final_height": 1e-8,       # m; measured 5.3e-14
        "support_rel": 0.02,        # each engine; measured 7.5e-7, 8.4e-7
    },
}


def fail(msg):
    sys.stderr.write("scenes_report.py: %s\n" % msg)
    sys.exit(1)


INT_COLUMNS = {"step", "body", "a", "b", "new", "contacts"}


def read_csv(path):
    try:
        with open(path, newline="") as fh:
            return [{k: (int(v) if k in INT_COLUMNS else float(v)) for k, v in row.items()}
                    for row in csv.DictReader(fh)]
    except OSError as e:
        fail("%s cannot be read (%s); scripts/yade/run writes the YADE files" % (path, e))


# ---------------------------------------------------------------------------------------------
# vectors and quaternions ([w, x, y, z])


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def norm(a):
    return math.sqrt(sum(x * x for x in a))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def angle(a, b):
    """Angle between two vectors (rad), accurate also for tiny angles."""
    return math.atan2(norm(cross(a, b)), sum(x * y for x, y in zip(a, b)))


def qmul(a, b):
    return [a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
            a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
            a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
            a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]]


def qconj(q):
    return [q[0], -q[1], -q[2], -q[3]]


def qangle(q):
    """Rotation angle of a unit quaternion, in [0, pi]."""
    return 2.0 * math.atan2(norm(q[1:]), abs(q[0]))


def to_body(q, v):
    """Components in the body frame of q of the world vector v: conj(q) (0, v) q."""
    return qmul(qmul(qconj(q), [0.0] + list(v)), q)[1:]


# ---------------------------------------------------------------------------------------------
# one engine's run of a scene


class Run:
    """bodies[step][i]: (pos, vel, angvel, ori); contacts[step]: list of contact rows;
    kinetic[step] (where known)."""

    def __init__(self, body_rows, contact_rows):
        self.bodies = {}
        for r in body_rows:
            self.bodies.setdefault(r["step"], {})[r["body"]] = (
                [r["x"], r["y"], r["z"]], [r["vx"], r["vy"], r["vz"]], [r["wx"], r["wy"], r["wz"]],
                [r["qw"], r["qx"], r["qy"], r["qz"]])
        self.contacts = {}
        for r in contact_rows:
            self.contacts.setdefault(r["step"], []).append(r)
        self.kinetic = {}

    def force_sum(self, step):
        return sum(r["f_n"] for r in self.contacts.get(step, []))

    def volume_sum(self, step):
        return sum(r["volume"] for r in self.contacts.get(step, []))


def intervals(steps):
    out = []
    for s in sorted(steps):
        if out and s == out[-1][1] + 1:
            out[-1][1] = s
        else:
            out.append([s, s])
    return out


def scene_info(path):
    with open(path) as fh:
        doc = json.load(fh)
    free = [i for i, b in enumerate(doc["bodies"]) if b.get("motion", "free") == "free"]
    return doc, free


# What each scene's picture shows: (column of bodies.csv, body index, axis label).
PLOTS = {
    "head_on": ("vx", 1, "velocity x of b (m/s)"),
    "head_on_unequal": ("vx", 1, "velocity x of b (m/s)"),
    "drop": ("z", 1, "height of the brick's centre (m)"),
    "drop_spin": ("z", 1, "height of the brick's centre (m)"),
}


def plot(binary, name, ours_csv, yade_csv, out_dir):
    """Our and YADE's trajectories of PLOTS[name] in one PNG (polyoracle plot)."""
    col, body, label = PLOTS[name]
    png = os.path.join(out_dir, "%s-%s.png" % (name, col))
    p = subprocess.run([binary, "plot", ours_csv, yade_csv, "--y", col, "--where", "body=%d" % body,
                        "--labels", "polyoracle,YADE", "--title", "%s: %s" % (name, label), "-o", png],
                       capture_output=True, text=True)
    if p.returncode != 0:
        fail("%s plot failed: %s" % (binary, p.stderr.strip()))


def plot_link(name):
    col = PLOTS[name][0]
    return "![%s: %s, polyoracle and YADE](scenes/plots/%s-%s.png)" % (name, PLOTS[name][2], name, col)


def run_ours(binary, scene_path, work, plots=None, yade_dir=None):
    """Our engine on the scene with output at every step; (Run with kinetic energies, seconds).
    With `plots` (a directory), also draws our and YADE's trajectories there."""
    with open(scene_path) as fh:
        doc = json.load(fh)
    doc["output"] = {"every": 1, "checkpoint_every": doc["steps"] + 1}
    name = doc["name"]
    src = os.path.join(work, name + ".json")
    with open(src, "w") as fh:
        json.dump(doc, fh)
    out = os.path.join(work, name)
    p = subprocess.run([binary, "run", src, "-o", out, "--quiet"], capture_output=True, text=True)
    if p.returncode != 0:
        fail("%s run %s failed: %s" % (binary, scene_path, p.stderr.strip()))
    run = Run(read_csv(os.path.join(out, "bodies.csv")), read_csv(os.path.join(out, "contacts.csv")))
    if plots:
        os.makedirs(plots, exist_ok=True)
        plot(binary, name, os.path.join(out, "bodies.csv"), os.path.join(yade_dir, name + ".csv"), plots)
    for r in read_csv(os.path.join(out, "series.csv")):
        run.kinetic[r["step"]] = r["kinetic"]
    shutil.rmtree(out, ignore_errors=True)  # 1 VTK file per step
    return run


def read_yade(ydir, entry, free):
    run = Run(read_csv(os.path.join(ydir, entry["files"]["bodies"])),
              read_csv(os.path.join(ydir, entry["files"]["contacts"])))
    for step, bodies in run.bodies.items():
        ke = 0.0
        for i in free:
            pos, vel, w, q = bodies[i]
            b = entry["bodies"][i]
            wb = to_body(q, w)
            ke += 0.5 * b["mass"] * sum(x * x for x in vel)
            ke += 0.5 * sum(b["inertia"][k] * wb[k] ** 2 for k in range(3))
        run.kinetic[step] = ke
    return run


# ---------------------------------------------------------------------------------------------
# the comparison


def compare(doc, free, entry, ours, yade):
    """Every measured difference of the two runs (dict); fails on a structural mismatch."""
    name = doc["name"]
    steps = sorted(yade.bodies)
    last = doc["steps"]
    every = doc.get("output", {}).get("every", 100)
    want = sorted(set(range(0, last + 1, every)) | {last})
    if steps != want:
        fail("%s: YADE's output steps are not those of the scene (0, %d, ..., %d)" % (name, every, last))
    n = len(doc["bodies"])
    for s in steps:
        if sorted(yade.bodies[s]) != list(range(n)) or sorted(ours.bodies.get(s, {})) != list(range(n)):
            fail("%s: step %d: not one row per body in both runs" % (name, s))
    m = {"steps": steps, "last": last}
    m["intervals_ours"] = intervals(ours.contacts)
    m["intervals_yade"] = intervals(yade.contacts)
    # Trajectories at the output steps, free bodies.
    d = {"position": (0.0, 0, 0), "velocity": (0.0, 0, 0), "angular_velocity": (0.0, 0, 0),
         "rotation": (0.0, 0, 0)}
    for s in steps:
        for i in free:
            po, vo, wo, qo = ours.bodies[s][i]
            py, vy, wy, qy = yade.bodies[s][i]
            ro = qmul(qo, qconj(ours.bodies[0][i][3]))
            ry = qmul(qy, qconj(yade.bodies[0][i][3]))
            for k, v in (("position", norm(sub(po, py))), ("velocity", norm(sub(vo, vy))),
                         ("angular_velocity", norm(sub(wo, wy))), ("rotation", qangle(qmul(ro, qconj(ry))))):
                if v > d[k][0]:
                    d[k] = (v, s, i)
    m["max"] = d
    # Contact forces at every step.
    allsteps = set(ours.contacts) | set(yade.contacts)
    peak_f = max((ours.force_sum(s) for s in ours.contacts), default=0.0)
    peak_v = max((ours.volume_sum(s) for s in ours.contacts), default=0.0)
    m["peak_force"] = (peak_f, max((yade.force_sum(s) for s in yade.contacts), default=0.0))
    m["peak_volume"] = (peak_v, max((yade.volume_sum(s) for s in yade.contacts), default=0.0))
    fdiff = max(((abs(ours.force_sum(s) - yade.force_sum(s)), s) for s in allsteps), default=(0.0, 0))
    m["force_series"] = (fdiff[0] / peak_f if peak_f else 0.0, fdiff[1])
    # Contacts present in both at the same step (by pair): YADE's first step of a contact (new)
    # and the others. Volumes: relative to ours at YADE's first steps (its defect), relative to
    # our peak elsewhere (a relative error of a vanishing volume at a contact's end says nothing).
    firsts = []
    vol = {"new": (0.0, 0), "old": (0.0, 0)}
    angles = {"new": (0.0, 0), "old": (0.0, 0)}
    shear = (0.0, 0)
    for s in sorted(yade.contacts):
        mine = {(r["a"], r["b"]): r for r in ours.contacts.get(s, [])}
        for y in yade.contacts[s]:
            o = mine.get((y["a"], y["b"]))
            if o is None:
                continue
            key = "new" if y["new"] else "old"
            dv = abs(y["volume"] - o["volume"])
            rel = dv / o["volume"] if y["new"] else (dv / peak_v if peak_v else 0.0)
            ang = angle([y["nx"], y["ny"], y["nz"]], [o["nx"], o["ny"], o["nz"]])
            ds = norm([y[k] - o[k] for k in ("fsx", "fsy", "fsz")]) / peak_f if peak_f else 0.0
            if y["new"]:
                firsts.append((s, rel))
            if rel > vol[key][0]:
                vol[key] = (rel, s)
            if ang > angles[key][0]:
                angles[key] = (ang, s)
            if ds > shear[0]:
                shear = (ds, s)
    m["first_steps"] = firsts
    m["volume_rel"] = vol
    m["normal_angle"] = angles
    m["shear"] = shear
    m["kinetic"] = ((ours.kinetic[0], ours.kinetic[last]), (yade.kinetic[0], yade.kinetic[last]))
    m["final"] = {i: (ours.bodies[last][i], yade.bodies[last][i]) for i in free}
    m["drift"] = {}
    for i in free:
        # Largest |x|, |y| and |w| over the output steps, each engine (a vertical drop stays put).
        m["drift"][i] = tuple(
            (max(max(abs(run.bodies[s][i][0][0]), abs(run.bodies[s][i][0][1])) for s in steps),
             max(norm(run.bodies[s][i][2]) for s in steps)) for run in (ours, yade))
    m["support"] = {}
    g = norm(doc.get("gravity", [0, 0, 0]))
    for i in free:
        w = entry["bodies"][i]["mass"] * g
        m["support"][i] = (w, ours.force_sum(last), yade.force_sum(last))
    return m


def interval_shift(a, b):
    """Largest shift of an interval end between two lists of contact intervals (None when their
    numbers differ)."""
    if len(a) != len(b):
        return None
    return max((max(abs(x[0] - y[0]), abs(x[1] - y[1])) for x, y in zip(a, b)), default=0)


def checks(name, m):
    """The checks tests/yade_scenes.rs asserts, in its order: (what, ours, yade, difference,
    allowed, ok); a bound on each engine has the other's column empty."""
    t = TOL[name]
    io, iy = m["intervals_ours"], m["intervals_yade"]
    out = []

    def add(what, o, y, diff, tol):
        out.append((what, o, y, diff, tol, diff is not None and diff <= tol))

    if "first_contact" in t:
        add("first step with a contact force", io[0][0] if io else None, iy[0][0] if iy else None,
            abs(io[0][0] - iy[0][0]) if io and iy else None, t["first_contact"])
    if "intervals" in t:
        add("contact intervals: how many; largest shift of an end (steps)", len(io), len(iy),
            interval_shift(io, iy), t["intervals"])
    for k, unit in (("position", "m"), ("velocity", "m/s"), ("angular_velocity", "rad/s"), ("rotation", "rad")):
        if k in t:
            add("largest %s difference (%s)" % (k.replace("_", " "), unit), None, None, m["max"][k][0], t[k])
    if "force_series_rel" in t:
        add("largest difference of sum of \\|F_n\\| at a step / our peak", None, None, m["force_series"][0],
            t["force_series_rel"])
    if "shear_rel" in t:
        add("largest shear force difference / our peak sum of \\|F_n\\|", None, None, m["shear"][0], t["shear_rel"])
    if "peak_force_rel" in t:
        po, py = m["peak_force"]
        add("peak sum of \\|F_n\\| (N), relative difference", po, py, abs(po - py) / po, t["peak_force_rel"])
    for i, (o, y) in sorted(m["final"].items()):
        if "final_vx" in t:
            add("x velocity of body %d at the end (m/s)" % i, o[1][0], y[1][0], abs(o[1][0] - y[1][0]), t["final_vx"])
        if "final_height" in t:
            add("height of body %d at the end (m)" % i, o[0][2], y[0][2], abs(o[0][2] - y[0][2]), t["final_height"])
    (ko0, ko1), (ky0, ky1) = m["kinetic"]
    if "kinetic_end_rel" in t:
        add("kinetic energy at the end (J), relative difference", ko1, ky1, abs(ko1 - ky1) / ko1, t["kinetic_end_rel"])
    if "energy_change" in t:
        add("kinetic energy end / start - 1, polyoracle", ko1 / ko0 - 1, None, abs(ko1 / ko0 - 1), t["energy_change"])
        add("kinetic energy end / start - 1, YADE", None, ky1 / ky0 - 1, abs(ky1 / ky0 - 1), t["energy_change"])
    if "sideways_speed" in t:
        so = max(norm(o[1][1:]) for o, _ in m["final"].values())
        sy = max(norm(y[1][1:]) for _, y in m["final"].values())
        add("largest sideways speed at the end (m/s), polyoracle", so, None, so, t["sideways_speed"])
        add("largest sideways speed at the end (m/s), YADE", None, sy, sy, t["sideways_speed"])
    if "spin" in t:
        wo = max(norm(o[2]) for o, _ in m["final"].values())
        wy = max(norm(y[2]) for _, y in m["final"].values())
        add("largest spin at the end (rad/s), polyoracle", wo, None, wo, t["spin"])
        add("largest spin at the end (rad/s), YADE", None, wy, wy, t["spin"])
    for i in sorted(m["final"]):
        if "support_rel" in t:
            w, so, sy = m["support"][i]
            add("sum of \\|F_n\\| at the end / weight of body %d - 1, polyoracle" % i, so / w - 1, None,
                abs(so / w - 1), t["support_rel"])
            add("sum of \\|F_n\\| at the end / weight of body %d - 1, YADE" % i, None, sy / w - 1,
                abs(sy / w - 1), t["support_rel"])
        if "drift" in t:
            (xo, wo), (xy, wy) = m["drift"][i]
            add("largest \\|x\\|, \\|y\\| of body %d (m), polyoracle" % i, xo, None, xo, t["drift"])
            add("largest \\|x\\|, \\|y\\| of body %d (m), YADE" % i, None, xy, xy, t["drift"])
            add("largest \\|w\\| of body %d (rad/s), polyoracle" % i, wo, None, wo, t["drift_spin"])
            add("largest \\|w\\| of body %d (rad/s), YADE" % i, None, wy, wy, t["drift_spin"])
    return out


# ---------------------------------------------------------------------------------------------
# the report


def g(x):
    if x is None:
        return ""
    if isinstance(x, int):
        return str(x)
    if x == 0:
        return "0"
    return "%.3g" % x if abs(x) < 1e-3 or abs(x) >= 1e4 else "%.6g" % x


def gi(iv):
    return ", ".join("%d-%d" % (a, b) for a, b in iv) or "none"


def section(doc, entry, m, rows):
    name = doc["name"]
    bodies = doc["bodies"]
    lines = ["## %s" % name, ""]
    lines.append("`scripts/scenes/%s`: %d bodies (%s), dt %s s, %d steps, damping %s, gravity %s; "
                 "YADE's output every %d steps." % (
                     entry["scene_file"], len(bodies),
                     ", ".join("%s %s" % (b.get("name", "body%d" % i), b.get("motion", "free"))
                               for i, b in enumerate(bodies)),
                     g(doc["dt"]), doc["steps"], g(doc.get("damping", 0.2)), doc.get("gravity", [0, 0, 0]),
                     entry["output_every"]))
    lines += ["", "| check (tests/yade_scenes.rs) | polyoracle | YADE | difference | allowed | |",
              "|---|---|---|---|---|---|"]
    for what, o, y, diff, tol, ok in rows:
        lines.append("| %s | %s | %s | %s | %s | %s |" % (what, g(o), g(y), "numbers differ" if diff is None else g(diff),
                                                        g(tol), "ok" if ok else "**FAILS**"))
    d = m["max"]
    lines += ["", "Largest differences over the run (output steps, free bodies; at step):", "",
              "| quantity | largest difference | at step |", "|---|---|---|"]
    for k, unit in (("position", "m"), ("velocity", "m/s"), ("angular_velocity", "rad/s"),
                    ("rotation", "rad, angle between the rotations since step 0")):
        lines.append("| %s (%s) | %s | %d |" % (k.replace("_", " "), unit, g(d[k][0]), d[k][1]))
    fr, fs = m["force_series"]
    lines.append("| sum of \\|F_n\\| at a step, / our peak %s N (every step) | %s | %d |" % (g(m["peak_force"][0]), g(fr), fs))
    sh, shs = m["shear"]
    lines.append("| shear force on b, / our peak sum of \\|F_n\\| | %s | %s |" % (g(sh), shs or ""))
    v, vs = m["volume_rel"]["new"]
    lines.append("| V_I at YADE's first step of a contact, relative | %s | %s |" % (g(v), vs or ""))
    v, vs = m["volume_rel"]["old"]
    lines.append("| V_I at the other steps, / our peak V_I | %s | %s |" % (g(v), vs or ""))
    for key, what in (("new", "YADE's first step of a contact"), ("old", "the other steps")):
        a, as_ = m["normal_angle"][key]
        lines.append("| normal (rad), %s | %s | %s |" % (what, g(a), as_ or ""))
    (ko0, ko1), (ky0, ky1) = m["kinetic"]
    lines += ["", "Contact intervals (steps with a contact force): polyoracle %s; YADE %s." % (
        gi(m["intervals_ours"]), gi(m["intervals_yade"]))]
    lines.append("Kinetic energy (J), start and end: polyoracle %s, %s; YADE %s, %s." % (g(ko0), g(ko1), g(ky0), g(ky1)))
    lines.append("Peak intersection volume (m^3): polyoracle %s, YADE %s." % (g(m["peak_volume"][0]), g(m["peak_volume"][1])))
    lines.append("V_I at YADE's first step of each contact, relative difference (step: difference): %s." % (
        ", ".join("%d: %s" % (s, g(r)) for s, r in m["first_steps"]) or "none"))
    lines += ["", plot_link(name), ""]
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--polyoracle", default=os.path.join(ROOT, "target", "release", "polyoracle"))
    ap.add_argument("--scene-dir", default=os.path.join(ROOT, "scripts", "scenes"))
    ap.add_argument("--yade", default=os.path.join(ROOT, "golden", "yade", "scenes"))
    ap.add_argument("--out", default=os.path.join(ROOT, "golden", "yade", "SCENES.md"))
    ap.add_argument("--verify", help="also check the YADE output in this directory; exit 1 on a failure")
    ap.add_argument("--plots", help="also draw our and YADE's trajectories (PNG) into this directory")
    a = ap.parse_args()
    if not os.access(a.polyoracle, os.X_OK):
        fail("%s is missing: cargo build --release" % a.polyoracle)
    index_path = os.path.join(a.yade, "index.json")
    try:
        with open(index_path) as fh:
            index = json.load(fh)
    except (OSError, ValueError) as e:
        fail("%s cannot be read (%s); scripts/yade/run writes it" % (index_path, e))
    if index.get("format") != FORMAT:
        fail("%s: format is %r, expected %s" % (index_path, index.get("format"), FORMAT))
    fresh = None
    if a.verify:
        with open(os.path.join(a.verify, "index.json")) as fh:
            fresh = json.load(fh)
        if [s["name"] for s in fresh["scenes"]] != [s["name"] for s in index["scenes"]]:
            fail("%s: not the scenes of %s" % (a.verify, index_path))
    # Scratch space for our runs (a VTK file per step): memory if there is some.
    base = "/dev/shm" if os.access("/dev/shm", os.W_OK) else None
    work = tempfile.mkdtemp(prefix="polyoracle-scenes-", dir=base)
    lines = ["# YADE and polyoracle on the same scenes", "",
             "Made by `scripts/yade/scenes_report.py` (do not edit; `scripts/yade/run` regenerates it, "
             "`--check` requires it to be what the script makes): our DEM engine (`polyoracle run`) and YADE %s "
             "(%s, `scripts/yade/scenes.py`, files in `golden/yade/scenes/`) on the scene files of "
             "`scripts/scenes/`. `tests/yade_scenes.rs` asserts the checks below, with the same tolerances; "
             "`golden/yade/README.md` (\"Scenes\") gives the parameter mapping and the reasons." % (
                 index["yade_version"], index["real_type"]), ""]
    failures = []
    try:
        for entry in index["scenes"]:
            if "yade_error" in entry:
                fail("scene %s: %s" % (entry["name"], entry["yade_error"]))
            if entry["name"] not in TOL:
                fail("scene %s has no tolerances in scenes_report.py (and tests/yade_scenes.rs)" % entry["name"])
            path = os.path.join(a.scene_dir, entry["scene_file"])
            doc, free = scene_info(path)
            ours = run_ours(a.polyoracle, path, work, a.plots, a.yade)
            m = compare(doc, free, entry, ours, read_yade(a.yade, entry, free))
            rows = checks(entry["name"], m)
            failures += ["%s: %s" % (entry["name"], r[0]) for r in rows if not r[5]]
            lines += section(doc, entry, m, rows)
            if fresh is not None:
                fe = next(s for s in fresh["scenes"] if s["name"] == entry["name"])
                if "yade_error" in fe:
                    failures.append("%s (fresh run): %s" % (entry["name"], fe["yade_error"]))
                    continue
                mf = compare(doc, free, fe, ours, read_yade(a.verify, fe, free))
                failures += ["%s (fresh run): %s" % (entry["name"], r[0]) for r in checks(entry["name"], mf) if not r[5]]
    finally:
        shutil.rmtree(work, ignore_errors=True)
    text = "\n".join(lines).rstrip("\n") + "\n"
    tmp = "%s.tmp.%d" % (a.out, os.getpid())
    with open(tmp, "w") as fh:
        fh.write(text)
    os.replace(tmp, a.out)
    for f in failures:
        sys.stderr.write("scenes_report.py: check fails: %s\n" % f)
    if a.verify and failures:
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
