#!/usr/bin/env python3
"""Writes a scene of N ballast-A grains in a box (the engine's settling scene and benchmark).

    python3 scripts/scenes/make_box.py N OUT.json [SEED]

The grains are polyoracle's (`polyoracle grains`, seed SEED, ballast A 37.5-50 mm), placed on a
square grid per layer with 5 mm clearance between their bounding boxes and 1 mm above the floor
(layers stacked the same way), at rest; the box is a fixed floor and four fixed walls of steel
(k_n ten times the ballast's, as in the paper). Needs target/release/polyoracle.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def main(argv):
    if len(argv) not in (2, 3):
        raise SystemExit(__doc__)
    n, out = int(argv[0]), argv[1]
    seed = int(argv[2]) if len(argv) == 3 else 7
    with tempfile.TemporaryDirectory() as tmp:
        lib = os.path.join(tmp, "lib.json")
        subprocess.run([os.path.join(ROOT, "target/release/polyoracle"), "grains", "--count", str(n),
                        "--seed", str(seed), "--quiet", "-o", lib], check=True, stdout=subprocess.DEVNULL)
        grains = json.load(open(lib))["grains"]
    boxes = []
    for g in grains:
        v = [p["f64"] for p in g["polyhedron"]["vertices"]]
        boxes.append([[min(p[k] for p in v) for k in range(3)], [max(p[k] for p in v) for k in range(3)]])
    side = max(max(b[1][k] - b[0][k] for k in range(2)) for b in boxes) + 0.005
    per_row = math.ceil(math.sqrt(min(n, 25)))
    per_layer = per_row * per_row
    height = max(b[1][2] - b[0][2] for b in boxes) + 0.005
    width = per_row * side
    bodies = []
    wall = 0.02
    steel = "steel"
    bodies.append({"name": "floor", "material": steel, "motion": "fixed",
                   "shape": {"box": [[-wall, -wall, -wall], [width + wall, width + wall, 0]]}})
    top = (math.ceil(n / per_layer)) * height + 0.05
    for name, lo, hi in [("wall-x0", [-wall, -wall, 0], [0, width + wall, top]),
                         ("wall-x1", [width, -wall, 0], [width + wall, width + wall, top]),
                         ("wall-y0", [0, -wall, 0], [width, 0, top]),
                         ("wall-y1", [0, width, 0], [width, width + wall, top])]:
        bodies.append({"name": name, "material": steel, "motion": "fixed", "shape": {"box": [lo, hi]}})
    for i, (g, b) in enumerate(zip(grains, boxes)):
        layer, k = divmod(i, per_layer)
        row, col = divmod(k, per_row)
        centre = [(col + 0.5) * side, (row + 0.5) * side]
        off = [centre[0] - (b[0][0] + b[1][0]) / 2, centre[1] - (b[0][1] + b[1][1]) / 2,
               0.001 + layer * height - b[0][2]]
        bodies.append({"name": f"grain{i}", "material": "ballast",
                       "shape": {"grain": {"seed": g["seed"], "params": {"grading": ["3/80", "1/20"]}},
                                 "offset": off}})
    scene = {"format": "polyoracle-scene/1", "name": f"box{n}", "dt": 2e-5, "steps": 5000,
             "gravity": [0, 0, -9.81], "damping": 0.2, "output": {"every": 100, "checkpoint_every": 500},
             "materials": [{"name": "ballast", "density": 2600, "k_n": 1e9, "k_s": 1e6, "friction": 0.5},
                           {"name": steel, "density": 7800, "k_n": 1e10, "k_s": 1e7, "friction": 0.5}],
             "bodies": bodies}
    with open(out, "w") as fh:
        json.dump(scene, fh, indent=1)
        fh.write("\n")


if __name__ == "__main__":
    main(sys.argv[1:])
