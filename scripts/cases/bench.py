"""golden/cases/bench.json: the fixed inputs of the benchmarks (hull, clip, halfspaces)."""

from fractions import Fraction as Fr
from random import Random

from .collect import File, clip_case, hs_case, hull_case
from .sampling import octant_dirs, rand_dir


def gen_bench():
    f = File("bench")
    rng = Random(5001)

    def near_sphere(n):
        pts = []
        for _ in range(n):
            d = rand_dir(rng)
            r = 1.0 if rng.random() < 0.5 else rng.uniform(0.97, 1.0)
            pts.append([c * r for c in d])
        return pts

    p20 = near_sphere(20)
    p60 = near_sphere(60)
    hull_case(f, "bench-hull-20", p20, "20 random f64 points on or near the unit sphere")
    hull_case(f, "bench-hull-60", p60, "60 random f64 points on or near the unit sphere")
    nrm = rand_dir(rng)
    clip_case(f, "bench-clip-20", p20, nrm + [rng.uniform(-0.05, 0.05)],
              "the points of bench-hull-20 cut by a random plane near the centre")
    g1 = octant_dirs(rng) + [rand_dir(rng) for _ in range(4)]
    g2 = octant_dirs(rng) + [rand_dir(rng) for _ in range(4)]
    rng.shuffle(g1)
    rng.shuffle(g2)
    s = (0.6, 0.1, 0.0)
    planes = [[a[0], a[1], a[2], -1.0] for a in g1]
    planes += [[a[0], a[1], a[2], -(1.0 + (a[0] * s[0] + a[1] * s[1] + a[2] * s[2]))] for a in g2]
    hs_case(f, "bench-halfspaces-2x20", planes,
            "contact of two grains: 12 f64 planes tangent to the unit sphere (a.x <= 1) and 12 "
            "others tangent to the unit sphere centred at (0.6,0.1,0); one normal per octant in "
            "each grain", "ok", witness=[Fr(3, 10), Fr(1, 20), Fr(0)])
    return f
