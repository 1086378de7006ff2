#!/usr/bin/env python3
"""Compare polyoracle's DEM engine with YADE on the same scenes and write golden/yade/SCENES.md.

    python3 scripts/yade/scenes_report.py [--polyoracle BIN] [--scene-dir DIR] [--yade DIR]
                                          [--out PATH] [--verify DIR]

For every scene of DIR/index.json (the YADE runs of scripts/yade/scenes.py, checked in under
golden/yade/scenes/) it runs our engine on the same scene file (`polyoracle run`, with output at
every step, into a scratch directory), compares the two (contact times, trajectories, contact
forces, energies) and writes the report: the checks tests/yade_scenes.rs asserts, with the same
tolerances (golden/yade/tolerances.json, with their reasons), and the largest differences
observed. The report depends only on the
scene files, the YADE files and our engine's output (no timestamps, no machine names).

--verify DIR: also evaluate the checks on the YADE output in DIR (a fresh run whose bytes differ
from the checked-in one: another heap layout) and exit 1 if any fails (scripts/yade/run --check).
The report itself is always made from --yade.

The standard library, and polyoracle's Python package (python/, with numpy) for the CSV files.
Our engine is `target/release/polyoracle` (build it first: `cargo build --release`);
golden/yade/README.md ("Scenes") explains what is compared.
"""

import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "python"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import polyoracle  # noqa: E402
import tolerances  # noqa: E402  (same directory)

FORMAT = "polyoracle-yade-scenes/1"


def fail(msg):
    sys.stderr.write("scenes_report.py: %s\n" % msg)
    sys.exit(1)


# The checks, by their names in golden/yade/tolerances.json ("scenes"; tests/yade_scenes.rs
# documents each). Units: steps for contact times, m, m/s, rad/s, rad; "_rel" relative to our
# value (to our peak for force series).
CHECKS = ("first_contact", "intervals", "position", "velocity", "angular_velocity", "rotation",
          "force_series_rel", "shear_rel", "peak_force_rel", "final_vx", "final_height", "kinetic_end_rel",
          "energy_change", "sideways_speed", "spin", "support_rel", "drift", "drift_spin", "cap_steps",
          "pair_firsts", "early_position", "early_angular_velocity", "mean_height", "kinetic_envelope_rel",
          "contact_count", "load_rel", "energy_lost_rel", "rest_drift", "rest_drift_yade_at_least",
          "rest_shear", "rest_shear_yade_at_least")


def scene_tolerances():
    """Per scene, its checks and their tolerances, those of tests/yade_scenes.rs: golden/yade/
    tolerances.json ("scenes"), where the measurements and reasons are. A check absent from a
    scene's table is not made for it; an early-window check's tolerance is (until_step, value)."""
    out = {}
    for name, _ in tolerances.members("scenes", "scenes"):
        t = {}
        for k, e in tolerances.members("scenes", "scenes", name, "checks"):
            if k not in CHECKS:
                fail("golden/yade/tolerances.json: scene %s: no check is named %s" % (name, k))
            t[k] = (e["until_step"], e["value"]) if "until_step" in e else e["value"]
        out[name] = t
    return out


TOL = scene_tolerances()
# A contact is at the Coulomb cap when |F_s| >= (1 - CAP_SLACK) tan(phi) |F_n| (the engines' tan
# may differ by an ulp; a capped force is within rounding of the cap).
CAP_SLACK = tolerances.value("scenes", "cap_slack")

INT_COLUMNS = {"step", "body", "a", "b", "new", "contacts"}


def read_csv(path):
    """The rows of a CSV file (ours or YADE's, read with polyoracle's package) as dicts: int for
    INT_COLUMNS, else float."""
    try:
        table = polyoracle.load(path)
    except OSError as e:
        fail("%s cannot be read (%s); scripts/yade/run writes the YADE files" % (path, e))
    cols = [[int(v) for v in table.text(k)] if k in INT_COLUMNS else table[k].tolist() for k in table.columns]
    return [dict(zip(table.columns, row)) for row in zip(*cols)]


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
    """bodies[step][i]: (pos, vel, angvel, ori); forces[step][i]: the total contact force on body
    i in that step; contacts[step]: list of contact rows; kinetic[step], potential[step] (gravity)
    where known."""

    def __init__(self, body_rows, contact_rows):
        self.bodies = {}
        self.forces = {}
        for r in body_rows:
            self.bodies.setdefault(r["step"], {})[r["body"]] = (
                [r["x"], r["y"], r["z"]], [r["vx"], r["vy"], r["vz"]], [r["wx"], r["wy"], r["wz"]],
                [r["qw"], r["qx"], r["qy"], r["qz"]])
            self.forces.setdefault(r["step"], {})[r["body"]] = [r["fx"], r["fy"], r["fz"]]
        self.contacts = {}
        for r in contact_rows:
            self.contacts.setdefault(r["step"], []).append(r)
        self.kinetic = {}
        self.potential = {}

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
    "oblique": ("vy", 1, "velocity y of b, the grain that was at rest (m/s)"),
    "slide": ("x", 1, "x of the sliding brick (m)"),
    "slide_two": ("x", 2, "x of the brick at rest (m)"),
    "box20_grain0": ("z", 1, "height of the grain's centroid (m)"),
    "box20_short": ("wy", 5, "angular velocity y of the first grain (rad/s)"),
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
        run.potential[r["step"]] = r["gravity_potential"]
    shutil.rmtree(out, ignore_errors=True)  # 1 VTK file per step
    return run


def read_yade(ydir, entry, free, gravity):
    run = Run(read_csv(os.path.join(ydir, entry["files"]["bodies"])),
              read_csv(os.path.join(ydir, entry["files"]["contacts"])))
    for step, bodies in run.bodies.items():
        ke = pe = 0.0
        for i in free:
            pos, vel, w, q = bodies[i]
            b = entry["bodies"][i]
            wb = to_body(q, w)
            ke += 0.5 * b["mass"] * sum(x * x for x in vel)
            ke += 0.5 * sum(b["inertia"][k] * wb[k] ** 2 for k in range(3))
            pe -= b["mass"] * sum(gk * xk for gk, xk in zip(gravity, pos))
        run.kinetic[step] = ke
        run.potential[step] = pe
    return run


# ---------------------------------------------------------------------------------------------
# the comparison


def pair_mu(doc):
    """tan(min(phi_a, phi_b)) for a pair of bodies (i, j) of the scene, as a function."""
    mats = {m["name"]: m.get("friction", 0.0) for m in doc["materials"]}
    phi = [mats[b["material"]] for b in doc["bodies"]]
    return lambda i, j: math.tan(min(phi[i], phi[j]))


def at_cap(r, mu):
    return norm([r["fsx"], r["fsy"], r["fsz"]]) >= (1 - CAP_SLACK) * mu * r["f_n"]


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
    # YADE's contact rows: at every step, or (many bodies) at the output steps and on the first
    # step of each contact (scenes.py). Per-step comparisons use the steps where YADE's rows are
    # complete; the first steps of the contacts are complete either way.
    full = entry.get("contact_rows", "every step") == "every step"
    m["full_rows"] = full
    outs = set(steps)
    ycomplete = {s: r for s, r in yade.contacts.items() if full or s in outs}
    m["intervals_ours"] = intervals(ours.contacts)
    m["intervals_yade"] = intervals(yade.contacts) if full else None
    # Trajectories at the output steps, free bodies; the largest differences and, per output
    # step, the largest over the bodies (for the early-window checks).
    d = {"position": (0.0, 0, 0), "velocity": (0.0, 0, 0), "angular_velocity": (0.0, 0, 0),
         "rotation": (0.0, 0, 0)}
    per_step = {}
    for s in steps:
        ps = [0.0] * 4
        for i in free:
            po, vo, wo, qo = ours.bodies[s][i]
            py, vy, wy, qy = yade.bodies[s][i]
            ro = qmul(qo, qconj(ours.bodies[0][i][3]))
            ry = qmul(qy, qconj(yade.bodies[0][i][3]))
            for j, (k, v) in enumerate((("position", norm(sub(po, py))), ("velocity", norm(sub(vo, vy))),
                                        ("angular_velocity", norm(sub(wo, wy))),
                                        ("rotation", qangle(qmul(ro, qconj(ry)))))):
                ps[j] = max(ps[j], v)
                if v > d[k][0]:
                    d[k] = (v, s, i)
        per_step[s] = ps
    m["max"] = d
    m["per_step"] = per_step
    # Contact forces at every step (where YADE's rows are complete).
    allsteps = set(s for s in ours.contacts if full or s in outs) | set(ycomplete)
    peak_f = max((ours.force_sum(s) for s in ours.contacts), default=0.0)
    peak_v = max((ours.volume_sum(s) for s in ours.contacts), default=0.0)
    m["peak_force"] = (peak_f, max((yade.force_sum(s) for s in ycomplete), default=0.0))
    m["peak_volume"] = (peak_v, max((yade.volume_sum(s) for s in ycomplete), default=0.0))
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
    # The first step of every pair's contact, each engine (the pairs that touched).
    pf = []
    for run in (ours, yade):
        f = {}
        for st in sorted(run.contacts):
            for r in run.contacts[st]:
                f.setdefault((r["a"], r["b"]), st)
        pf.append(f)
    m["pair_firsts"] = tuple(pf)
    # Contact steps at the Coulomb cap, each engine (complete rows only).
    mu = pair_mu(doc)
    m["cap_steps"] = tuple(sum(1 for st, rows in run.items() for r in rows if at_cap(r, mu(r["a"], r["b"])))
                           for run in (ours.contacts, ycomplete))
    m["contact_steps"] = tuple(sum(len(rows) for rows in run.values()) for run in (ours.contacts, ycomplete))
    # Bodies at rest at the start (free, no velocity): the largest displacement from the start
    # across gravity (they settle along it by the rounding of their initial overlap) over the
    # output steps, and the largest |F_s| / (tan(phi) |F_n|) on their contacts, each engine.
    grav = doc.get("gravity", [0, 0, 0])
    gn = norm(grav)
    resting = [i for i in free if not any(doc["bodies"][i].get("velocity", [0, 0, 0]))
               and not any(doc["bodies"][i].get("angular_velocity", [0, 0, 0]))]
    m["resting"] = resting

    def across(d):
        if gn == 0:
            return norm(d)
        along = sum(a * b for a, b in zip(d, grav)) / gn
        return norm([x - along * gk / gn for x, gk in zip(d, grav)])
    m["rest_drift"] = tuple(max((across(sub(run.bodies[st][i][0], run.bodies[0][i][0])) for st in steps for i in resting),
                                default=0.0) for run in (ours, yade))
    m["rest_shear"] = tuple(
        max((norm([r["fsx"], r["fsy"], r["fsz"]]) / (mu(r["a"], r["b"]) * r["f_n"])
             for rows in run.values() for r in rows
             if (r["a"] in resting or r["b"] in resting) and mu(r["a"], r["b"]) > 0), default=0.0)
        for run in (ours.contacts, ycomplete))
    # Statistics at the output steps (free bodies): mean height, kinetic energy, number of
    # contacts, the load on the fixed bodies (their total contact force along gravity) / the
    # weight of the free ones (YADE's masses).
    fixed = [i for i, b in enumerate(doc["bodies"]) if b.get("motion", "free") == "fixed"]
    weight = gn * sum(entry["bodies"][i]["mass"] for i in free)
    stats = {}
    for st in steps:
        stats[st] = tuple((sum(run.bodies[st][i][0][2] for i in free) / len(free), run.kinetic[st],
                           len(run.contacts.get(st, [])),
                           sum(sum(f * gk for f, gk in zip(run.forces[st][i], grav)) for i in fixed) / (gn * weight)
                           if weight else 0.0)
                          for run in (ours, yade))
    m["stats"] = stats
    m["weight"] = weight
    m["mean_height"] = max(((abs(o[0] - y[0]), st) for st, (o, y) in stats.items()), default=(0.0, 0))
    ke_peak = max(ours.kinetic[st] for st in steps)
    m["kinetic_peak"] = ke_peak
    m["kinetic_envelope"] = max(((abs(o[1] - y[1]) / ke_peak if ke_peak else 0.0, st) for st, (o, y) in stats.items()),
                                default=(0.0, 0))
    m["contact_count"] = max(((abs(o[2] - y[2]), st) for st, (o, y) in stats.items()), default=(0, 0))
    m["reaction"] = max(((abs(o[3] - y[3]), st) for st, (o, y) in stats.items()), default=(0.0, 0))
    # Mechanical energy (kinetic + gravity potential) lost from step 0 to the end, each engine.
    m["energy_lost"] = tuple(run.kinetic[0] + run.potential[0] - run.kinetic[last] - run.potential[last]
                             for run in (ours, yade))
    m["kinetic"] = ((ours.kinetic[0], ours.kinetic[last]), (yade.kinetic[0], yade.kinetic[last]))
    m["final"] = {i: (ours.bodies[last][i], yade.bodies[last][i]) for i in free}
    m["drift"] = {}
    for i in free:
        # Largest |x|, |y| and |w| over the output steps, each engine (a vertical drop stays put).
        m["drift"][i] = tuple(
            (max(max(abs(run.bodies[s][i][0][0]), abs(run.bodies[s][i][0][1])) for s in steps),
             max(norm(run.bodies[s][i][2]) for s in steps)) for run in (ours, yade))
    m["support"] = {}
    for i in free:
        w = entry["bodies"][i]["mass"] * gn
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

    def add(what, o, y, diff, tol, at_least=False):
        # at_least: a defect of YADE the checked-in run must show (diff >= tol).
        ok = diff is not None and (diff >= tol if at_least else diff <= tol)
        out.append((what, o, y, diff, tol, ok, at_least))

    if "first_contact" in t:
        add("first step with a contact force", io[0][0] if io else None, iy[0][0] if iy else None,
            abs(io[0][0] - iy[0][0]) if io and iy else None, t["first_contact"])
    if "intervals" in t:
        add("contact intervals: how many; largest shift of an end (steps)", len(io), len(iy) if iy is not None else None,
            interval_shift(io, iy) if iy is not None else None, t["intervals"])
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
    if "cap_steps" in t:
        (co, cy), (no, ny) = m["cap_steps"], m["contact_steps"]
        add("contact steps at the Coulomb cap (of %d, %d)" % (no, ny), co, cy, abs(co - cy), t["cap_steps"])
    if "pair_firsts" in t:
        fo, fy = m["pair_firsts"]
        shift = max((abs(fo[p] - fy[p]) for p in fo), default=0) if set(fo) == set(fy) else None
        add("pairs that touched; largest shift of a pair's first contact step", len(fo), len(fy), shift,
            t["pair_firsts"])
    for k, j, unit in (("early_position", 0, "m"), ("early_angular_velocity", 2, "rad/s")):
        if k in t:
            until, tol = t[k]
            v = max(ps[j] for st, ps in m["per_step"].items() if st <= until)
            add("largest %s difference up to step %d (%s)" % (k[6:].replace("_", " "), until, unit), None, None, v, tol)
    # the largest difference of a column of the step statistics, with the two values at its step
    for key, col, j, label in (
            ("mean_height", "mean_height", 0,
             lambda st: "largest difference of the mean height of the free bodies (m; at step %d)" % st),
            ("kinetic_envelope_rel", "kinetic_envelope", 1,
             lambda st: "largest kinetic energy difference / our peak %s J (at step %d)" % (g(m["kinetic_peak"]), st)),
            ("contact_count", "contact_count", 2,
             lambda st: "largest difference of the number of contacts (at step %d)" % st),
            ("load_rel", "reaction", 3,
             lambda st: "largest difference of the load on the fixed bodies / weight (at step %d)" % st)):
        if key in t:
            v, st = m[col]
            o, y = m["stats"][st]
            add(label(st), o[j], y[j], v, t[key])
    if "energy_lost_rel" in t:
        lo, ly = m["energy_lost"]
        add("kinetic + gravity potential energy lost by the end (J), relative difference", lo, ly,
            abs(lo - ly) / lo, t["energy_lost_rel"])
    if "rest_drift" in t:
        do, dy = m["rest_drift"]
        add("largest displacement across gravity of a body at rest at the start (m), polyoracle", do, None, do,
            t["rest_drift"])
    if "rest_drift_yade_at_least" in t:
        do, dy = m["rest_drift"]
        add("the same, YADE (its shared shear force; at least)", None, dy, dy, t["rest_drift_yade_at_least"], True)
    if "rest_shear" in t:
        so, sy = m["rest_shear"]
        add("largest \\|F_s\\| / (tan(phi) \\|F_n\\|) on its contacts, polyoracle", so, None, so, t["rest_shear"])
    if "rest_shear_yade_at_least" in t:
        so, sy = m["rest_shear"]
        add("the same, YADE (at least)", None, sy, sy, t["rest_shear_yade_at_least"], True)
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
    for what, o, y, diff, tol, ok, at_least in rows:
        lines.append("| %s | %s | %s | %s | %s | %s |" % (what, g(o), g(y), "numbers differ" if diff is None else g(diff),
                                                        (">= " if at_least else "") + g(tol),
                                                        "ok" if ok else "**FAILS**"))
    d = m["max"]
    lines += ["", "Largest differences over the run (output steps, free bodies; at step):", "",
              "| quantity | largest difference | at step |", "|---|---|---|"]
    for k, unit in (("position", "m"), ("velocity", "m/s"), ("angular_velocity", "rad/s"),
                    ("rotation", "rad, angle between the rotations since step 0")):
        lines.append("| %s (%s) | %s | %d |" % (k.replace("_", " "), unit, g(d[k][0]), d[k][1]))
    fr, fs = m["force_series"]
    lines.append("| sum of \\|F_n\\| at a step, / our peak %s N (%s) | %s | %d |" % (
        g(m["peak_force"][0]), "every step" if m["full_rows"] else "YADE's output steps", g(fr), fs))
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
    if m["intervals_yade"] is not None:
        lines += ["", "Contact intervals (steps with a contact force): polyoracle %s; YADE %s." % (
            gi(m["intervals_ours"]), gi(m["intervals_yade"]))]
    else:
        lines += ["", "Contact intervals (steps with a contact force): polyoracle %s; YADE's contact rows are at "
                  "its output steps and the first step of each contact only (%d free bodies)." % (
                      gi(m["intervals_ours"]), len(m["final"]))]
    fo, fy = m["pair_firsts"]
    if len(fo) > 2 or len(fy) > 2:
        def by_step(f):
            c = {}
            for st in f.values():
                c[st] = c.get(st, 0) + 1
            return ", ".join("%d (%d)" % (st, k) for st, k in sorted(c.items())) or "none"
        lines.append("Pairs that touched, by first contact step (step (pairs)): polyoracle %s; YADE %s." % (
            by_step(fo), by_step(fy)))
    lines.append("Kinetic energy (J), start and end: polyoracle %s, %s; YADE %s, %s." % (g(ko0), g(ko1), g(ky0), g(ky1)))
    lines.append("Peak intersection volume (m^3): polyoracle %s, YADE %s." % (g(m["peak_volume"][0]), g(m["peak_volume"][1])))
    lines.append("V_I at YADE's first step of each contact, relative difference (step: difference): %s." % (
        ", ".join("%d: %s" % (s, g(r)) for s, r in m["first_steps"]) or "none"))
    if "mean_height" in TOL[name]:
        every = max(1, m["last"] // 20)
        lines += ["", "Statistics of the free bodies (polyoracle / YADE; largest differences over the bodies):", "",
                  "| step | mean height (m) | kinetic energy (J) | contacts | load on the fixed bodies / weight | position difference (m) "
                  "| angular velocity difference (rad/s) |", "|---|---|---|---|---|---|---|"]
        for st in m["steps"]:
            if st % every and st != m["last"]:
                continue
            o, y = m["stats"][st]
            ps = m["per_step"][st]
            lines.append("| %d | %s / %s | %s / %s | %d / %d | %s / %s | %s | %s |" % (
                st, g(o[0]), g(y[0]), g(o[1]), g(y[1]), o[2], y[2], g(o[3]), g(y[3]), g(ps[0]), g(ps[2])))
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
                fail("scene %s has no tolerances in golden/yade/tolerances.json" % entry["name"])
            path = os.path.join(a.scene_dir, entry["scene_file"])
            doc, free = scene_info(path)
            ours = run_ours(a.polyoracle, path, work, a.plots, a.yade)
            grav = doc.get("gravity", [0, 0, 0])
            m = compare(doc, free, entry, ours, read_yade(a.yade, entry, free, grav))
            rows = checks(entry["name"], m)
            failures += ["%s: %s" % (entry["name"], r[0]) for r in rows if not r[5]]
            lines += section(doc, entry, m, rows)
            if fresh is not None:
                fe = next(s for s in fresh["scenes"] if s["name"] == entry["name"])
                if "yade_error" in fe:
                    failures.append("%s (fresh run): %s" % (entry["name"], fe["yade_error"]))
                    continue
                mf = compare(doc, free, fe, ours, read_yade(a.verify, fe, free, grav))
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
