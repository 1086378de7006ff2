"""Seeded random inputs: every function draws from the `random.Random` it is given, in a fixed
order, so a seed fixes its output on every platform."""

import math
from fractions import Fraction as Fr

from .geometry import sphere_rational, unit_f64


def rand_frac(rng, lo, hi, qmax):
    """Random rational in [lo, hi] with denominator <= qmax."""
    q = rng.randint(1, qmax)
    return Fr(rng.randint(math.ceil(lo * q), math.floor(hi * q)), q)


def ball_point(rng):
    """Uniform in the unit ball (rejection sampling; only +, *, comparisons: platform-exact)."""
    while True:
        v = [rng.uniform(-1.0, 1.0) for _ in range(3)]
        if 1e-4 < v[0] * v[0] + v[1] * v[1] + v[2] * v[2] <= 1.0:
            return v


def rand_dir(rng):
    return unit_f64(ball_point(rng))


OCTANTS = [(sx, sy, sz) for sx in (1, -1) for sy in (1, -1) for sz in (1, -1)]


def octant_dirs(rng, lo=0.3):
    """Eight f64 unit vectors, one strictly inside each open octant. Any 8 such vectors positively
    span R^3: for u != 0 the vector whose signs match u's has a.u = sum |a_i||u_i| > 0."""
    return [unit_f64([s[k] * rng.uniform(lo, 1.0) for k in range(3)]) for s in OCTANTS]


def sphere_rational_points(rng, n, qmax=9, span=3):
    seen, pts = set(), []
    while len(pts) < n:
        s, t = rand_frac(rng, -span, span, qmax), rand_frac(rng, -span, span, qmax)
        if (s, t) in seen:
            continue
        seen.add((s, t))
        pts.append(sphere_rational(s, t))
    return pts


def rand_cloud(rng, n, kind):
    if kind == "cube":
        return [[rng.uniform(-1.0, 1.0) for _ in range(3)] for _ in range(n)]
    if kind == "ball":
        return [ball_point(rng) for _ in range(n)]
    if kind == "sphere":
        return [rand_dir(rng) for _ in range(n)]
    if kind == "short":  # short decimals: their f64 values are not the decimal fractions
        return [[round(rng.uniform(-1.0, 1.0), 3) for _ in range(3)] for _ in range(n)]
    if kind == "rational":
        return [[rand_frac(rng, -1, 1, 97) for _ in range(3)] for _ in range(n)]
    if kind == "grid":  # small integer grid: many exact coplanarities and collinearities
        return [[rng.randint(-3, 3) for _ in range(3)] for _ in range(n)]
    raise ValueError(kind)
