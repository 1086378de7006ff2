#!/usr/bin/env python3
"""Writes a variant of a scene file: another name, number of steps, output interval, and
optionally a subset of its bodies (the rest of the file unchanged, bodies copied verbatim).

    python3 scripts/scenes/derive_scene.py SRC.json --out OUT.json --name NAME [--steps N]
        [--every K] [--bodies I,J,...]

Made with it (YADE comparison scenes, golden/yade/README.md, "Scenes"):

    python3 scripts/scenes/derive_scene.py scripts/scenes/box20.json --out scripts/scenes/box20_short.json \\
        --name box20_short --steps 2000 --every 20
    python3 scripts/scenes/derive_scene.py scripts/scenes/box20.json --out scripts/scenes/box20_grain0.json \\
        --name box20_grain0 --every 50 --bodies 0,5

(box20_short: the first 2000 of box20's 5000 steps, output every 20 steps; box20_grain0: box20's
floor and its first grain alone). Written in make_scene.py's layout (one line per body).
Standard library only.
"""
import argparse
import json

from make_scene import write_scene  # same directory


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("src")
    ap.add_argument("--out", required=True)
    ap.add_argument("--name", required=True)
    ap.add_argument("--steps", type=int)
    ap.add_argument("--every", type=int)
    ap.add_argument("--bodies", help="indices of the bodies to keep, in this order (default: all)")
    a = ap.parse_args()
    with open(a.src) as fh:
        doc = json.load(fh)
    doc["name"] = a.name
    if a.steps is not None:
        doc["steps"] = a.steps
    if a.every is not None:
        doc["output"] = dict(doc.get("output", {}), every=a.every)
    if a.bodies:
        doc["bodies"] = [doc["bodies"][int(i)] for i in a.bodies.split(",")]
    write_scene(a.out, doc)


if __name__ == "__main__":
    main()
