#!/usr/bin/env python3
"""Writes a case file of overlapping grain pairs for the contact benchmark (scripts/bench_contact).

Grains are hulls of 10-14 random points near an ellipsoid of semi-axes about 1 (f64 coordinates,
seeded), which gives 15-25 faces; B is A's twin shape drawn anew, shifted by a random vector of
length 0.8-1.2 so the pair overlaps by a few percent to a third of a grain. The benchmark keeps
the pairs whose grains really have 15-25 faces and really overlap (polyoracle reports both).
Standard library only; byte-reproducible.

usage: contact_pairs.py OUT.json [COUNT]
"""
import json
import math
import random
import sys


def grain(rng, n):
    axes = [rng.uniform(0.8, 1.2) for _ in range(3)]
    pts = []
    for _ in range(n):
        # Uniform direction by rejection (no transcendental functions of the RNG stream).
        while True:
            v = [rng.uniform(-1, 1) for _ in range(3)]
            r2 = sum(x * x for x in v)
            if 0.01 < r2 <= 1:
                break
        r = math.sqrt(r2) / rng.uniform(0.95, 1.0)
        pts.append([axes[k] * v[k] / r for k in range(3)])
    return pts


def main():
    out = sys.argv[1]
    count = int(sys.argv[2]) if len(sys.argv) > 2 else 80
    rng = random.Random(20261214)
    cases = []
    for i in range(count):
        n = rng.randint(10, 14)
        a = grain(rng, n)
        b = grain(rng, n)
        while True:
            d = [rng.uniform(-1, 1) for _ in range(3)]
            r = math.sqrt(sum(x * x for x in d))
            if 0.1 < r <= 1:
                break
        s = rng.uniform(0.8, 1.2) / r
        b = [[p[k] + s * d[k] for k in range(3)] for p in b]
        cases.append({"id": f"bench-contact-{i:03d}", "op": "contact",
                      "note": f"benchmark pair, {n} points per grain",
                      "a": {"vertices": a}, "b": {"vertices": b}, "k_n": 1e8})
    with open(out, "w") as f:
        f.write('{"format": "polyoracle-cases/1", "cases": [\n')
        f.write(",\n".join(json.dumps(c) for c in cases))
        f.write("\n]}\n")


if __name__ == "__main__":
    main()
