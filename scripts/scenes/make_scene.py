#!/usr/bin/env python3
"""Writes a scene of N ballast-A grains in a steel container (settling scenes, benchmarks).

    python3 scripts/scenes/make_scene.py --grains N --out OUT.json [--seed S]
        [--container box|cylinder] [--staves K] [--diameter D] [--steps N] [--dt DT]

Grains: polyoracle's (`polyoracle grains`, seed S, ballast A 37.5-50 mm), written as their exact
vertices (so the scene is self-contained and YADE can be given the same grains, rounded to f64),
placed on a square grid per layer with 5 mm clearance between their bounding boxes, the first
layer 1 mm above the floor, at rest.
Container: a fixed steel floor and either four walls (box, side = the grid's) or a cylinder of K
staves (default 24) of inner diameter D (default 0.3 m, the paper's oedometer): each stave a box
of tangential width pi D / K (plus overlap), 20 mm thick, rotated about z by the exact rational
rotation R(q)/|q|^2 of q = (cos(t/2), 0, 0, sin(t/2)) taken at the f64 values of the cosines (so
its faces stay exactly planar). Steel: k_n ten times the ballast's (the paper). Needs
target/release/polyoracle. Standard library only.
"""
import argparse
import json
import math
import os
import subprocess
import tempfile
from fractions import Fraction as Fr

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def exact(x):
    x = Fr(x)
    return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"


def library(count, seed):
    """The grains of `polyoracle grains --count COUNT --seed SEED` (target/release/polyoracle)."""
    with tempfile.TemporaryDirectory() as tmp:
        lib = os.path.join(tmp, "lib.json")
        subprocess.run([os.path.join(ROOT, "target/release/polyoracle"), "grains", "--count", str(count),
                        "--seed", str(seed), "--quiet", "-o", lib], check=True,
                       stdout=subprocess.DEVNULL)
        with open(lib) as fh:
            return json.load(fh)["grains"]


def write_scene(path, scene):
    """A scene file in the layout of the checked-in scenes: "format" first, then one line per
    top-level key in the scene's order, then one line per body."""
    with open(path, "w", encoding="ascii", newline="\n") as fh:
        fh.write('{"format": %s,\n' % json.dumps(scene["format"]))
        for key in scene:
            if key not in ("format", "bodies"):
                fh.write(f' "{key}": {json.dumps(scene[key])},\n')
        fh.write(' "bodies": [\n  ' + ",\n  ".join(json.dumps(b) for b in scene["bodies"]) + "\n ]}\n")


def box(lo, hi):
    return [[exact(hi[k] if i >> k & 1 else lo[k]) for k in range(3)] for i in range(8)]


def rotated_box(lo, hi, theta):
    """The box [lo, hi] rotated about z by the exact rotation of q = (cos t/2, 0, 0, sin t/2)."""
    a, d = Fr(math.cos(theta / 2)), Fr(math.sin(theta / 2))
    n = a * a + d * d
    c, s = (a * a - d * d) / n, 2 * a * d / n
    out = []
    for i in range(8):
        p = [Fr(hi[k]) if i >> k & 1 else Fr(lo[k]) for k in range(3)]
        out.append([exact(c * p[0] - s * p[1]), exact(s * p[0] + c * p[1]), exact(p[2])])
    return out


def cylinder(diameter, staves, top, wall=0.02):
    """The floor and the staves of the cylinder (module doc) as fixed steel bodies; `polyoracle
    place` (src/scenario/placement.rs) builds the same bodies from the same f64 values."""
    r = diameter / 2
    bodies = [{"name": "floor", "material": "steel", "motion": "fixed",
               "shape": {"vertices": box([-r - wall, -r - wall, -wall], [r + wall, r + wall, 0])}}]
    half = math.tan(math.pi / staves) * r * 1.02  # half width: closes the ring with a small overlap
    for i in range(staves):
        theta = 2 * math.pi * i / staves
        bodies.append({"name": f"stave{i}", "material": "steel", "motion": "fixed",
                       "shape": {"vertices": rotated_box([r, -half, 0], [r + wall, half, top], theta)}})
    return bodies


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--grains", type=int, required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--container", choices=["box", "cylinder"], default="box")
    ap.add_argument("--staves", type=int, default=24)
    ap.add_argument("--diameter", type=float, default=0.3)
    ap.add_argument("--steps", type=int, default=5000)
    ap.add_argument("--dt", type=float, default=2e-5)
    ap.add_argument("--name")
    args = ap.parse_args()
    n = args.grains
    grains = library(n, args.seed)
    bounds = []
    for g in grains:
        v = [p["f64"] for p in g["polyhedron"]["vertices"]]
        bounds.append([[min(p[k] for p in v) for k in range(3)], [max(p[k] for p in v) for k in range(3)]])
    side = max(max(b[1][k] - b[0][k] for k in range(2)) for b in bounds) + 0.005
    height = max(b[1][2] - b[0][2] for b in bounds) + 0.005
    if args.container == "box":
        per_row = math.ceil(math.sqrt(min(n, 25)))
        width = per_row * side
        origin = [0.0, 0.0]
    else:
        inner = args.diameter / 2
        per_row = max(1, int(2 * inner / math.sqrt(2) / side))  # grid inside the circle
        width = per_row * side
        origin = [-width / 2, -width / 2]
    per_layer = per_row * per_row
    layers = math.ceil(n / per_layer)
    top = layers * height + 0.05
    wall = 0.02
    bodies = []
    if args.container == "box":
        bodies.append({"name": "floor", "material": "steel", "motion": "fixed",
                       "shape": {"vertices": box([-wall, -wall, -wall], [width + wall, width + wall, 0])}})
        for name, lo, hi in [("wall-x0", [-wall, -wall, 0], [0, width + wall, top]),
                             ("wall-x1", [width, -wall, 0], [width + wall, width + wall, top]),
                             ("wall-y0", [0, -wall, 0], [width, 0, top]),
                             ("wall-y1", [0, width, 0], [width, width + wall, top])]:
            bodies.append({"name": name, "material": "steel", "motion": "fixed",
                           "shape": {"vertices": box(lo, hi)}})
    else:
        bodies += cylinder(args.diameter, args.staves, top, wall)
    for i, (g, b) in enumerate(zip(grains, bounds)):
        layer, j = divmod(i, per_layer)
        row, col = divmod(j, per_row)
        centre = [origin[0] + (col + 0.5) * side, origin[1] + (row + 0.5) * side]
        off = [centre[0] - (b[0][0] + b[1][0]) / 2, centre[1] - (b[0][1] + b[1][1]) / 2,
               0.001 + layer * height - b[0][2]]
        verts = [p["exact"] for p in g["polyhedron"]["vertices"]]
        bodies.append({"name": f"grain{i}", "material": "ballast",
                       "shape": {"vertices": verts, "offset": [exact(x) for x in off]}})
    name = args.name or f"{args.container}{n}"
    scene = {"format": "polyoracle-scene/1", "name": name, "dt": args.dt, "steps": args.steps,
             "gravity": [0, 0, -9.81], "damping": 0.2,
             "output": {"every": 100, "checkpoint_every": 500},
             "materials": [{"name": "ballast", "density": 2600, "k_n": 1e9, "k_s": 1e6, "friction": 0.5},
                           {"name": "steel", "density": 7800, "k_n": 1e10, "k_s": 1e7, "friction": 0.5}],
             "bodies": bodies}
    write_scene(args.out, scene)


if __name__ == "__main__":
    main()
