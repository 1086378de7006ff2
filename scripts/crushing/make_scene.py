#!/usr/bin/env python3
"""Writes the single-grain crushing scene: one ballast-A grain between two steel
plates; the bottom plate fixed, the top plate driven down at constant speed until the grain breaks.

    python3 scripts/crushing/make_scene.py --out OUT.json [--seed S] [--criterion paper|yade_von_mises]
        [--f0 PA] [--speed M_PER_S] [--steps N] [--dt DT] [--every K] [--friction RAD] [--name NAME]

The checked-in scenes (docs/crushing/README.md):

    python3 scripts/crushing/make_scene.py --out scripts/crushing/crush_paper.json --name crush_paper \
        --criterion paper --speed 0.2 --steps 7400
    python3 scripts/crushing/make_scene.py --out scripts/crushing/crush_vm.json --name crush_vm \
        --criterion yade_von_mises --speed 0.2 --steps 6000 --friction 0
    python3 scripts/crushing/make_scene.py --out scripts/crushing/crush_vm_friction.json \
        --name crush_vm_friction --criterion yade_von_mises --speed 0.2 --steps 5800

The grain is grain 0 of `polyoracle grains --seed S` (ballast A, 37.5-50 mm), laid on its largest
face, as in a crushing test between platens: turned by the exact rational rotation H_x H_n (two
Householder reflections, each I - 2 v v^T / v.v with rational v, so the product is an exactly
orthogonal rational rotation): H_n takes the face's outward normal n to within rounding of -z
(v = n + |n|~ z, |n|~ the f64 of |n|), H_x mirrors x back (det +1). The largest face is then
level to about 1e-16 rad. Written as exact vertices (YADE is given the same vertices rounded to
f64), translated so that its lowest vertex is at z = 0, the bottom plate's top face, and centred in
x, y. The top plate's lower face starts 0.5 mm above the grain's highest vertex. No gravity (the
grain's weight, 1 N, is negligible against the load). Materials and their sources: golden/yade/
README.md, "Crushing". Needs target/release/polyoracle. Standard library only.
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "scenes"))
from make_scene import box, exact, library, write_scene  # noqa: E402
from fractions import Fraction as Fr  # noqa: E402


def parse(x):
    return Fr(x) if isinstance(x, str) else Fr(x)


def reflect(v, p):
    """p reflected by I - 2 v v^T / v.v, exactly."""
    vv = sum(a * a for a in v)
    t = 2 * sum(a * b for a, b in zip(v, p)) / vv
    return [b - t * a for a, b in zip(v, p)]


def lay_on_largest_face(grain):
    """The grain's exact vertices turned so that its largest face faces -z (module doc)."""
    pts = [[parse(c) for c in p["exact"]] for p in grain["polyhedron"]["vertices"]]
    best = None
    for f in grain["polyhedron"]["faces"]:
        loop = [[float(c) for c in pts[i]] for i in f["loop"]]
        area = [0.0, 0.0, 0.0]
        for a, b in zip(loop, loop[1:] + loop[:1]):
            area = [area[0] + a[1] * b[2] - a[2] * b[1], area[1] + a[2] * b[0] - a[0] * b[2],
                    area[2] + a[0] * b[1] - a[1] * b[0]]
        size = math.sqrt(sum(x * x for x in area))
        if best is None or size > best[0]:
            best = (size, [Fr(int(c)) for c in f["plane"][:3]])
    n = best[1]
    scale = max(abs(x) for x in n)
    n = [x / scale for x in n]
    length = Fr(math.sqrt(float(sum(x * x for x in n))))
    v = [n[0], n[1], n[2] + length]
    return [reflect([Fr(1), Fr(0), Fr(0)], reflect(v, p)) for p in pts]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--criterion", choices=["paper", "yade_von_mises"], default="paper")
    ap.add_argument("--f0", type=float, default=500e6)
    ap.add_argument("--speed", type=float, default=0.1)
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--dt", type=float, default=5e-6)
    ap.add_argument("--every", type=int, default=20)
    ap.add_argument("--name", default="crush")
    ap.add_argument("--friction", type=float, default=0.5, help="friction angle (rad) of both materials")
    args = ap.parse_args()
    grain = library(1, args.seed)[0]
    verts = lay_on_largest_face(grain)
    f = [[float(c) for c in p] for p in verts]
    lo = [min(p[k] for p in f) for k in range(3)]
    hi = [max(p[k] for p in f) for k in range(3)]
    off = [-(lo[0] + hi[0]) / 2, -(lo[1] + hi[1]) / 2, -lo[2]]
    top = hi[2] - lo[2] + 5e-4
    w = 0.06
    bodies = [
        {"name": "bottom", "material": "steel", "motion": "fixed",
         "shape": {"vertices": box([-w, -w, -0.02], [w, w, 0])}},
        {"name": "top", "material": "steel", "motion": "prescribed", "velocity": [0, 0, -args.speed],
         "shape": {"vertices": box([-w, -w, top], [w, w, top + 0.02])}},
        {"name": "grain", "material": "ballast",
         "shape": {"vertices": [[exact(c) for c in p] for p in verts], "offset": [exact(x) for x in off]}},
    ]
    scene = {"format": "polyoracle-scene/1", "name": args.name, "dt": args.dt, "steps": args.steps,
             "gravity": [0, 0, 0], "damping": 0.2,
             "output": {"every": args.every, "checkpoint_every": 2000},
             "crushing": {"interval": 1e-3 if args.dt * 200 <= 1e-3 else args.dt, "criterion": args.criterion,
                          "f0": args.f0},
             "materials": [{"name": "ballast", "density": 2600, "k_n": 1e11, "k_s": 1e7, "friction": args.friction,
                            "crushable": True},
                           {"name": "steel", "density": 7800, "k_n": 1e12, "k_s": 1e8, "friction": args.friction}],
             "bodies": bodies}
    write_scene(args.out, scene)


if __name__ == "__main__":
    main()
