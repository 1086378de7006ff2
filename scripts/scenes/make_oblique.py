#!/usr/bin/env python3
"""Writes an oblique collision of two ballast-A grains with friction (a YADE comparison scene).

    python3 scripts/scenes/make_oblique.py --out OUT.json [--seed S] [--impact B] [--gap=G]
        [--speed V] [--steps N] [--dt DT] [--every K] [--name NAME]

The defaults make scripts/scenes/oblique.json (a YADE comparison scene, golden/yade/README.md,
"Scenes"): grains of seed 1, b 10 mm, gap -11.3 mm (the bounding boxes overlap; the first contact
is at step 114), 2000 steps of 1e-5 s: two contact intervals (the spinning grains touch again),
sliding at the Coulomb cap and sticking in both, separated at the end.

Grains: polyoracle's (`polyoracle grains --count 2 --seed S`, ballast A 37.5-50 mm), written as
their exact vertices (so the scene is self-contained and YADE can be given the same grains,
rounded to f64), as make_scene.py does. Grain a keeps the library's placement (centroid at the
origin) and moves along +x at V m/s; grain b is at rest, shifted exactly along x so that the
bounding boxes are G apart (G < 0: they overlap), and along y by the impact parameter B (its centroid at y = B), so that
the contact is oblique. No gravity, no damping; the ballast material of make_scene.py (k_n 1e9
N/m^3, k_s 1e6 N/m, friction 0.5 rad). Needs target/release/polyoracle. Standard library only.
"""
import argparse
from fractions import Fraction as Fr

from make_scene import exact, library, write_scene  # same directory


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--impact", default="1/100", help="y of b's centroid, m (exact decimal or p/q)")
    ap.add_argument("--gap", default="-113/10000", help="x gap of the bounding boxes, m (exact; --gap=-1/100)")
    ap.add_argument("--speed", type=float, default=0.5)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--dt", type=float, default=1e-5)
    ap.add_argument("--every", type=int, default=20)
    ap.add_argument("--name", default="oblique")
    args = ap.parse_args()
    grains = library(2, args.seed)
    verts = [[[Fr(c) for c in p["exact"]] for p in g["polyhedron"]["vertices"]] for g in grains]
    a_max = max(p[0] for p in verts[0])
    b_min = min(p[0] for p in verts[1])
    off_b = [a_max - b_min + Fr(args.gap), Fr(args.impact), Fr(0)]
    bodies = []
    for i, (name, off, vel) in enumerate([("a", None, [args.speed, 0, 0]), ("b", off_b, [0, 0, 0])]):
        shape = {"vertices": [[exact(c) for c in p] for p in verts[i]]}
        if off is not None:
            shape["offset"] = [exact(c) for c in off]
        bodies.append({"name": name, "material": "ballast", "shape": shape, "velocity": vel})
    scene = {"format": "polyoracle-scene/1", "name": args.name, "dt": args.dt, "steps": args.steps,
             "gravity": [0, 0, 0], "damping": 0,
             "output": {"every": args.every, "checkpoint_every": args.steps},
             "materials": [{"name": "ballast", "density": 2600, "k_n": 1e9, "k_s": 1e6, "friction": 0.5}],
             "bodies": bodies}
    write_scene(args.out, scene)


if __name__ == "__main__":
    main()
