#!/usr/bin/env python3
"""Generate the golden input cases, golden/cases/*.json (format polyoracle-cases/1).

    python3 scripts/gen_cases.py           # (re)write golden/cases/{hull,halfspaces,mass,clip,bench}.json
    python3 scripts/gen_cases.py --check   # also verify every stated expectation exactly (slower)
    python3 scripts/gen_cases.py --out DIR # write somewhere else (e.g. to compare two runs)

Standard library only. Every random choice comes from `random.Random(seed)` with a fixed seed per
group of cases, and all exact arithmetic uses `fractions.Fraction`, so the output is byte-for-byte
the same on every run and every platform (Python >= 3.8; `repr(float)` is the shortest round-trip
text).

Input numbers follow golden/README.md: a Python float or int is written as a JSON number (read by
the engines as the nearest f64, then used as that exact binary value); a Fraction is written as a
"p" or "p/q" string (an exact rational). Builders below keep coordinates as int / float / Fraction
and only convert when the case is emitted.

Each case gets a short `note`. Where the expected status follows from an exact argument, the note
ends with "expect: ...". The argument is checked by `--check`:
  hull / mass / clip: the affine rank of the exact input points (degenerate iff < 3), and for clip
    the exact signs of the plane at the vertices (a piece is null iff no vertex is strictly on its
    side);
  halfspaces: an explicit certificate stored with the builder (not emitted): a witness point that
    satisfies every plane (strictly, for full-dimensional results), a Farkas multiplier vector for
    `empty`, an implicit-equality multiplier vector for flat results, and an exact test of whether
    the recession cone {u : a_i . u <= 0} is {0} (the nonzero normals positively span R^3).
"""

import json
import math
import re
import os
import sys
from fractions import Fraction as Fr
from random import Random

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FORMAT = "polyoracle-cases/1"

# ----------------------------------------------------------------------------------------------
# numbers


def exact(v):
    """The exact rational value an engine reads for an input number (Python side)."""
    if isinstance(v, Fr):
        return v
    if isinstance(v, str):
        return Fr(v)
    if isinstance(v, bool):
        raise TypeError(v)
    if isinstance(v, int):
        return Fr(float(v))  # JSON integer text -> nearest f64 (ties to even)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(v)
        return Fr(v)
    raise TypeError(type(v))


def emit(v):
    """Python value -> JSON-able input number."""
    if isinstance(v, Fr):
        return str(v)  # "p" or "p/q", lowest terms, sign on p
    if isinstance(v, str):
        return v  # verbatim rational text (used for deliberately unreduced forms)
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return v
    raise TypeError(type(v))


def emit_all(x):
    if isinstance(x, (list, tuple)):
        return [emit_all(y) for y in x]
    return emit(x)


def rand_frac(rng, lo, hi, qmax):
    """Random rational in [lo, hi] with denominator <= qmax."""
    q = rng.randint(1, qmax)
    return Fr(rng.randint(math.ceil(lo * q), math.floor(hi * q)), q)


def unit_f64(v):
    n = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    return [v[0] / n, v[1] / n, v[2] / n]


def ball_point(rng):
    """Uniform in the unit ball (rejection sampling; only +, *, comparisons: platform-exact)."""
    while True:
        v = [rng.uniform(-1.0, 1.0) for _ in range(3)]
        if 1e-4 < v[0] * v[0] + v[1] * v[1] + v[2] * v[2] <= 1.0:
            return v


def rand_dir(rng):
    return unit_f64(ball_point(rng))


def _circle16():
    """f64 (cos, sin) of k*pi/8 from square roots only (correctly rounded, so platform-exact;
    math.cos / math.sin are not guaranteed to be)."""
    r2 = math.sqrt(2.0) / 2
    c1, s1 = math.sqrt(2.0 + math.sqrt(2.0)) / 2, math.sqrt(2.0 - math.sqrt(2.0)) / 2
    q = [(1.0, 0.0), (c1, s1), (r2, r2), (s1, c1)]  # first quadrant, k = 0..3
    out = []
    for c, s in q:
        out.append((c, s))
    for c, s in q:
        out.append((-s, c))
    for c, s in q:
        out.append((-c, -s))
    for c, s in q:
        out.append((s, -c))
    return out


CIRCLE16 = _circle16()

OCTANTS = [(sx, sy, sz) for sx in (1, -1) for sy in (1, -1) for sz in (1, -1)]


def octant_dirs(rng, lo=0.3):
    """Eight f64 unit vectors, one strictly inside each open octant. Any 8 such vectors positively
    span R^3: for u != 0 the vector whose signs match u's has a.u = sum |a_i||u_i| > 0."""
    return [unit_f64([s[k] * rng.uniform(lo, 1.0) for k in range(3)]) for s in OCTANTS]


def sphere_rational(s, t):
    """Inverse stereographic projection: a rational point exactly on the unit sphere."""
    den = s * s + t * t + 1
    return (2 * s / den, 2 * t / den, (s * s + t * t - 1) / den)


def sphere_rational_points(rng, n, qmax=9, span=3):
    seen, pts = set(), []
    while len(pts) < n:
        s, t = rand_frac(rng, -span, span, qmax), rand_frac(rng, -span, span, qmax)
        if (s, t) in seen:
            continue
        seen.add((s, t))
        pts.append(sphere_rational(s, t))
    return pts


def quat_rotation(a, b, c, d):
    """Exact rational rotation matrix from an integer quaternion."""
    n = Fr(a * a + b * b + c * c + d * d)
    return [
        [(a * a + b * b - c * c - d * d) / n, 2 * (b * c - a * d) / n, 2 * (b * d + a * c) / n],
        [2 * (b * c + a * d) / n, (a * a - b * b + c * c - d * d) / n, 2 * (c * d - a * b) / n],
        [2 * (b * d - a * c) / n, 2 * (c * d + a * b) / n, (a * a - b * b - c * c + d * d) / n],
    ]


def matvec(m, v):
    return [sum(m[i][k] * v[k] for k in range(3)) for i in range(3)]


def box_corners(lo, hi):
    return [[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]


def box_planes(lo, hi):
    """x >= lo and x <= hi per axis, as a x + b y + c z + d <= 0."""
    out = []
    for k in range(3):
        e = [0, 0, 0]
        e[k] = -1
        out.append(e + [lo[k]])
        e = [0, 0, 0]
        e[k] = 1
        out.append(e + [-hi[k]])
    return out


# ----------------------------------------------------------------------------------------------
# exact helpers (all on Fractions)


def sub(p, q):
    return [p[0] - q[0], p[1] - q[1], p[2] - q[2]]


def cross(u, v):
    return [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]


def dot(u, v):
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]


def xpt(p):
    return [exact(c) for c in p]


def affine_rank(points):
    pts = [xpt(p) for p in points]
    if not pts:
        return -1
    rows = [sub(p, pts[0]) for p in pts[1:]]
    rank, col = 0, 0
    rows = [r for r in rows if any(r)]
    for col in range(3):
        piv = next((i for i in range(rank, len(rows)) if rows[i][col] != 0), None)
        if piv is None:
            continue
        rows[rank], rows[piv] = rows[piv], rows[rank]
        for i in range(len(rows)):
            if i != rank and rows[i][col] != 0:
                f = rows[i][col] / rows[rank][col]
                rows[i] = [rows[i][k] - f * rows[rank][k] for k in range(3)]
        rank += 1
    return rank


def plane_through(p, q, r, inside=None):
    """Exact plane [a,b,c,d] through three points; oriented so `inside` is on the <= 0 side."""
    p, q, r = xpt(p), xpt(q), xpt(r)
    n = cross(sub(q, p), sub(r, p))
    d = -dot(n, p)
    if inside is not None and dot(n, xpt(inside)) + d > 0:
        n, d = [-c for c in n], -d
    return n + [d]


def primitive_int(v):
    """Positive rescaling of a rational vector to a primitive integer vector (None if zero)."""
    den = 1
    for c in v:
        den = den * c.denominator // math.gcd(den, c.denominator)
    iv = [int(c * den) for c in v]
    g = 0
    for c in iv:
        g = math.gcd(g, abs(c))
    return None if g == 0 else tuple(c // g for c in iv)


def positively_spanning(normals):
    """True iff the cone generated by the (nonzero) normals is all of R^3, i.e. the origin is an
    interior point of their convex hull (exact, brute force over triples; normals are first
    rescaled to primitive integer vectors, which does not change the cone)."""
    ns = sorted({primitive_int(n) for n in normals if any(n)} - {None})
    m = len(ns)
    if m < 4 or affine_rank([list(map(Fr, n)) for n in ns]) < 3:
        return False
    for i in range(m):
        for j in range(i + 1, m):
            u = [ns[j][k] - ns[i][k] for k in range(3)]
            for k in range(j + 1, m):
                w = [ns[k][t] - ns[i][t] for t in range(3)]
                h = cross(u, w)
                if not any(h):
                    continue
                c = dot(h, ns[i])
                vals = [dot(h, x) for x in ns]
                if all(v <= c for v in vals):
                    if not c > 0:
                        return False
                elif all(v >= c for v in vals):
                    if not c < 0:
                        return False
    return True


def brute_hull(points):
    """Exact hull by brute force (for --check only): (number of vertices, number of faces).
    Points are rescaled by one common positive factor to integers. A face is a supporting plane
    through three affinely independent input points; a point is a vertex iff the normals of the
    faces through it have rank 3."""
    pts = sorted({tuple(xpt(p)) for p in points})
    den = 1
    for p in pts:
        for c in p:
            den = den * c.denominator // math.gcd(den, c.denominator)
    ip = [tuple(int(c * den) for c in p) for p in pts]
    n = len(ip)
    faces = set()
    for i in range(n):
        for j in range(i + 1, n):
            u = [ip[j][k] - ip[i][k] for k in range(3)]
            for k in range(j + 1, n):
                h = cross(u, [ip[k][t] - ip[i][t] for t in range(3)])
                if not any(h):
                    continue
                c = dot(h, ip[i])
                vals = [dot(h, x) for x in ip]
                if max(vals) <= c:
                    pl = primitive_int([Fr(x) for x in h + [-c]])
                elif min(vals) >= c:
                    pl = primitive_int([Fr(-x) for x in h + [-c]])
                else:
                    continue
                faces.add(pl)
    nverts = 0
    for x in ip:
        on = [list(map(Fr, f[:3])) for f in faces if dot(f[:3], x) + f[3] == 0]
        if on and affine_rank([[Fr(0)] * 3] + on) == 3:
            nverts += 1
    return nverts, len(faces)


# ----------------------------------------------------------------------------------------------
# case collection

ALL_IDS = set()


class File:
    def __init__(self, name):
        self.name = name
        self.cases = []
        self.checks = []  # (case, certificate) pairs for --check

    def add(self, case, cert=None):
        cid = case["id"]
        if cid in ALL_IDS:
            raise SystemExit(f"duplicate id {cid}")
        ALL_IDS.add(cid)
        self.cases.append(case)
        self.checks.append((case, cert))
        return case


def expect_points(points):
    return "degenerate" if affine_rank(points) < 3 else "ok"


def check_degen_name(cid, e):
    assert (e == "degenerate") == ("-degen-" in cid), (cid, e)


def hull_case(f, cid, points, note, expect=True):
    check_degen_name(cid, expect_points(points))
    if expect:
        note = f"{note}; expect: {expect_points(points)}"
    f.add({"id": cid, "op": "hull", "note": note, "points": emit_all(points)})


def mass_case(f, cid, vertices, note, expect=True):
    check_degen_name(cid, expect_points(vertices))
    if expect:
        note = f"{note}; expect: {expect_points(vertices)}"
    f.add({"id": cid, "op": "mass", "note": note, "vertices": emit_all(vertices)})


def clip_expect(vertices, plane):
    if affine_rank(vertices) < 3:
        return "degenerate"
    pl = xpt(plane)
    assert any(pl[:3]), "clip plane with a = b = c = 0 is an error"
    s = [dot(pl[:3], xpt(v)) + pl[3] for v in vertices]
    below = "below" if any(x < 0 for x in s) else "below null"
    above = "above" if any(x > 0 for x in s) else "above null"
    return f"ok, {below}, {above}"


def clip_case(f, cid, vertices, plane, note, expect=True):
    if expect:
        note = f"{note}; expect: {clip_expect(vertices, plane)}"
    f.add({"id": cid, "op": "clip", "note": note, "vertices": emit_all(vertices),
           "plane": emit_all(plane)})


def hs_case(f, cid, planes, note, expect, witness=None, lam=None):
    """expect in ok / unbounded / empty / degenerate, with its certificate (see module doc)."""
    f.add({"id": cid, "op": "halfspaces", "note": f"{note}; expect: {expect}",
           "planes": emit_all(planes)},
          cert={"expect": expect, "witness": witness, "lam": lam})


# ----------------------------------------------------------------------------------------------
# hull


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


def gen_hull():
    f = File("hull")
    hull_case(f, "hull-unit-cube", box_corners([0, 0, 0], [1, 1, 1]),
              "unit cube corners (README example); 8 vertices, 6 faces (squares)")
    hull_case(f, "hull-tetra-basic", [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
              "corner tetrahedron; 4 vertices, 4 faces")

    # random clouds, 4..60 points
    rng = Random(1001)
    kinds = ["cube", "ball", "sphere", "short", "rational", "grid"]
    sizes = [4, 5, 6, 7, 8, 10, 12, 14, 16, 20, 24, 28, 32, 36, 40, 44, 48, 52, 56, 60,
             4, 6, 9, 13, 18, 25, 33, 41, 50, 60]
    for i, n in enumerate(sizes):
        kind = kinds[i % len(kinds)]
        pts = rand_cloud(rng, n, kind)
        if kind == "grid" and affine_rank(pts) < 3:
            pts.append([4, 4, 4])
            pts = pts[1:]
        hull_case(f, f"hull-rand-{i:03d}-n{n}", pts, f"random {kind} cloud, {n} points")

    # extreme points plus many interior points
    rng = Random(1002)
    for i, (n_out, n_in) in enumerate([(4, 10), (6, 20), (8, 30), (12, 40), (20, 40), (8, 52)]):
        outer = [rand_dir(rng) for _ in range(n_out)] if i % 2 else \
            [[rand_frac(rng, -1, 1, 50) for _ in range(3)] for _ in range(n_out)]
        if i == 5:
            outer = box_corners([-1, -1, -1], [1, 1, 1])
        inner = []
        fo = [[float(exact(c)) for c in p] for p in outer]
        cen = [sum(p[k] for p in fo) / len(fo) for k in range(3)]
        for _ in range(n_in):  # random convex combination, shrunk towards the outer average
            w = [rng.random() for _ in fo]
            lam = rng.uniform(0.2, 0.9)
            q = [sum(w[j] * fo[j][k] for j in range(len(fo))) / sum(w) for k in range(3)]
            inner.append([cen[k] + lam * (q[k] - cen[k]) for k in range(3)])
        pts = outer + inner
        rng.shuffle(pts)
        hull_case(f, f"hull-interior-{i:03d}-n{len(pts)}", pts,
                  f"{n_out} outer points plus {n_in} f64 points well inside (convex combinations "
                  "shrunk towards the centre), shuffled")

    # duplicates, including the same value spelled differently
    rng = Random(1003)
    for i, n in enumerate([4, 6, 10, 15, 20]):
        base = rand_cloud(rng, n, "cube" if i % 2 == 0 else "rational")
        pts = []
        for p in base:
            pts.extend([p] * rng.randint(1, 3))
        rng.shuffle(pts)
        hull_case(f, f"hull-dup-{i:03d}-n{len(pts)}", pts,
                  f"{n} distinct points, each repeated 1-3 times")
    pts = [[0.5, 0, 0], ["1/2", "0", "0/7"], ["2/4", 0.0, 0], [0, 0.25, 0], ["1/4", "1/8", 0],
           [0, "0/1", "3/4"], [0, 0, 0.75], ["-0", 0, 0], [-0.0, 0.0, 0.0], [0, "00", "-0/5"]]
    hull_case(f, "hull-dup-spellings", pts,
              "duplicates spelled differently (0.5, \"1/2\", \"2/4\"; 0, -0.0, \"-0\", \"-0/5\", "
              "\"00\"); unreduced rational strings; 4 vertices (origin, x=1/2, y=1/4, z=3/4) and "
              "the point (1/4,1/8,0) on an edge")
    hull_case(f, "hull-dup-cube-x5", box_corners([0, 0, 0], [1, 1, 1]) * 5,
              "unit cube corners, each listed 5 times; 8 vertices")

    # exactly coplanar subsets on a face plane (rational convex combinations)
    rng = Random(1004)
    for i in range(6):
        tet = [[rand_frac(rng, -2, 2, 13) for _ in range(3)] for _ in range(4)]
        while affine_rank(tet) < 3:
            tet[3] = [rand_frac(rng, -2, 2, 13) for _ in range(3)]
        a, b, c = tet[0], tet[1], tet[2]
        extra = []
        for _ in range(6 + 3 * i):
            w = [Fr(rng.randint(1, 20)) for _ in range(3)]
            if rng.random() < 0.3:
                w[rng.randrange(3)] = Fr(0)  # on an edge of that face
            s = sum(w)
            extra.append([(w[0] * a[k] + w[1] * b[k] + w[2] * c[k]) / s for k in range(3)])
        pts = tet + extra
        rng.shuffle(pts)
        hull_case(f, f"hull-coplanar-face-{i:03d}-n{len(pts)}", pts,
                  f"rational tetrahedron plus {len(extra)} points exactly on one face plane "
                  "(some on its edges); 4 vertices, 4 faces")
    # a prism whose rectangular faces carry coplanar points, f64 but exact (dyadic)
    pts = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [0, 1, 1]]
    pts += [[0.25 * k, 0.0, 0.125 * j] for k in range(1, 4) for j in range(1, 8, 3)]
    pts += [[0.0, 0.25 * k, 0.5] for k in range(1, 4)]
    hull_case(f, "hull-coplanar-prism-dyadic", pts,
              "triangular prism plus dyadic f64 points inside two rectangular faces; 6 vertices, "
              "5 faces")
    # many points on the tilted plane x + y + z = 1 (barycentric grid) plus the origin
    m = 6
    pts = [[Fr(i, m), Fr(j, m), Fr(m - i - j, m)] for i in range(m + 1) for j in range(m + 1 - i)]
    hull_case(f, "hull-coplanar-tilted-grid", pts + [[0, 0, 0]],
              "28-point triangular grid on x+y+z=1 plus the origin; 4 vertices, 4 faces")

    # exactly collinear subsets (points on edges)
    rng = Random(1005)
    cube = box_corners([0, 0, 0], [1, 1, 1])
    edge_pts = []
    for p in cube:
        for q in cube:
            if p < q and sum(p[k] != q[k] for k in range(3)) == 1:
                for k in (1, 3, 5):
                    t = Fr(k, 7)
                    edge_pts.append([p[j] + t * (q[j] - p[j]) for j in range(3)])
    hull_case(f, "hull-collinear-cube-edges", cube + edge_pts,
              "unit cube corners plus 3 rational points (t = 1/7, 3/7, 5/7) on each of its 12 "
              "edges; 8 vertices, 6 faces")
    for i in range(4):
        base = [[rand_frac(rng, -3, 3, 11) for _ in range(3)] for _ in range(5 + i)]
        while affine_rank(base) < 3:
            base.append([rand_frac(rng, -3, 3, 11) for _ in range(3)])
        extra = []
        for _ in range(8 + 4 * i):
            p, q = rng.sample(base, 2)
            t = Fr(rng.randint(1, 30), 31)
            extra.append([p[j] + t * (q[j] - p[j]) for j in range(3)])
        pts = base + extra
        rng.shuffle(pts)
        hull_case(f, f"hull-collinear-segments-{i:03d}-n{len(pts)}", pts,
                  f"{len(base)} rational points plus {len(extra)} rational points on segments "
                  "between them")
    # collinear on a hull edge in f64: points (t, 0, 0) on the x-axis edge of a tetrahedron
    pts = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]] + [[k / 16, 0.0, 0.0] for k in range(1, 16)]
    hull_case(f, "hull-collinear-axis-edge-f64", pts,
              "corner tetrahedron plus 15 dyadic points on its x-axis edge; 4 vertices")

    # magnitudes 1e-9 .. 1e6: scaled sets and sets far from the origin
    rng = Random(1006)
    base = rand_cloud(rng, 24, "cube")
    for s in [1e-9, 1e-6, 1e-3, 1e3, 1e6]:
        hull_case(f, f"hull-scale-{s:.0e}-n24".replace("+", ""),
                  [[c * s for c in p] for p in base], f"a 24-point random cube cloud scaled by {s!r}")
    for i, off in enumerate([[1e6, -1e6, 1e6], [1e5, 2e5, -3e5], [-1e6, 0.0, 0.0]]):
        pts = [[off[k] + c for k, c in enumerate(p)] for p in rand_cloud(rng, 20, "cube")]
        hull_case(f, f"hull-translated-{i:03d}-n20", pts,
                  f"a 20-point cloud of radius 1 translated to {off!r} (f64 sums)")
    hull_case(f, "hull-translated-tiny-cloud", [[1e6 + c * 1e-6 for c in p] for p in base],
              "a 24-point cloud of radius 1e-6 at (1e6,1e6,1e6): about 13 bits of f64 resolution across it")
    hull_case(f, "hull-translated-cube-1e6",
              box_corners([1e6, 1e6, 1e6], [1e6 + 0.1, 1e6 + 0.1, 1e6 + 0.1]),
              "box between 1e6 and 1e6+0.1 (f64 sums) per axis; 8 vertices")
    hull_case(f, "hull-mixed-magnitudes", [[0, 0, 0], [1e6, 0, 0], [0, 1e-9, 0], [0, 0, 1],
                                           [1e-9, 1e-9, 1e-9], [5e5, 5e-10, 0.5]],
              "coordinates from 1e-9 to 1e6 in one set")
    hull_case(f, "hull-sliver-1e-9", [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0.5, 0.5, 1e-9],
                                      [0.25, 0.25, 5e-10]],
              "very flat tetrahedron of height 1e-9 plus a point near its middle")
    flat = rand_cloud(rng, 30, "cube")
    hull_case(f, "hull-nearly-coplanar-1e-12", [[p[0], p[1], p[2] * 1e-12] for p in flat],
              "30 points with |z| < 1e-12: nearly but not exactly coplanar")
    hull_case(f, "hull-big-integers", [[9007199254740993, 0, 0], [0, 9007199254740993, 0],
                                       [0, 0, 1], [0, 0, 0], [9007199254740992, 1, 1]],
              "integer text 2^53+1 reads as the f64 2^53 (ties to even); the last point then has "
              "x = 2^53 too")

    # cubes given by many coplanar points
    g = 3
    pts = [[Fr(i, g), Fr(j, g), Fr(k, g)] for i in range(g + 1) for j in range(g + 1)
           for k in range(g + 1) if {i, j, k} & {0, g}]
    hull_case(f, "hull-cube-face-grid-4x4", pts,
              "unit cube as a 4x4 rational grid (k/3) on each face, corners included (56 points); "
              "8 vertices, 6 faces")
    pts = [[Fr(i, 4), Fr(j, 4), z] for z in (0, 1) for i in range(5) for j in range(5)]
    hull_case(f, "hull-cube-face-grid-5x5-two-faces", pts,
              "unit cube as 5x5 grids (k/4) on its two z faces only (50 points); 8 vertices, "
              "6 faces")
    pts = [[0.25 * i, 0.25 * j, 1.0] for i in range(5) for j in range(5)] + \
        box_corners([0, 0, 0], [1, 1, 1])
    hull_case(f, "hull-cube-face-grid-5x5-top-f64", pts,
              "unit cube corners plus a dyadic f64 5x5 grid on its top face; 8 vertices")
    hull_case(f, "hull-cube-lattice-3x3x3",
              [[Fr(i, 2), Fr(j, 2), Fr(k, 2)] for i in range(3) for j in range(3) for k in range(3)],
              "lattice {0,1/2,1}^3: corners, edge midpoints, face centres, centre; 8 vertices")
    hull_case(f, "hull-cube-lattice-3x3x3-f64",
              [[0.1 * i, 0.1 * j, 0.1 * k] for i in range(3) for j in range(3) for k in range(3)],
              "lattice {0, 0.1, 0.2}^3 by f64 products: 0.1*2 == 0.2 exactly, so the hull is a "
              "box with 8 vertices")
    lat = [[i, j, k] for i in range(-2, 3) for j in range(-2, 3) for k in range(-2, 3)
           if abs(i) + abs(j) + abs(k) <= 2]
    hull_case(f, "hull-octahedron-lattice", lat,
              "all 25 integer points with |x|+|y|+|z| <= 2; 6 vertices, 8 faces")

    # degenerate inputs
    hull_case(f, "hull-degen-empty", [], "no points")
    hull_case(f, "hull-degen-one", [[0.3, -0.7, 1e6]], "a single point")
    hull_case(f, "hull-degen-two", [[0, 0, 0], ["1/3", "2/3", "-1/7"]], "two points")
    hull_case(f, "hull-degen-three", [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "a triangle")
    hull_case(f, "hull-degen-identical", [[0.1, 0.2, 0.3]] * 10, "the same point 10 times")
    hull_case(f, "hull-degen-identical-spellings",
              [["1/2", "1/3", "1/5"], ["2/4", "2/6", "2/10"]] * 3,
              "one rational point spelled two ways, 6 times")
    rng = Random(1007)
    d = [Fr(1, 3), Fr(-2, 5), Fr(7, 11)]
    o = [Fr(1), Fr(2), Fr(-3)]
    pts = [[o[k] + t * d[k] for k in range(3)] for t in
           (rand_frac(rng, -5, 5, 20) for _ in range(20))]
    hull_case(f, "hull-degen-collinear-rational", pts, "20 rational points on one line")
    pts = [[t, 2 * t, -4 * t] for t in rand_cloud(rng, 1, "cube")[0] + [0.0, 1.0, -0.5]]
    hull_case(f, "hull-degen-collinear-f64", pts,
              "f64 points t*(1,2,-4): multiplying by powers of two is exact, so exactly collinear")
    pts = [[p[0], p[1], 0.3] for p in rand_cloud(rng, 25, "cube")]
    hull_case(f, "hull-degen-coplanar-z", pts, "25 f64 points with z = 0.3")
    # points on the plane x + 2y - 3z = 1, rationally parametrised
    pts = []
    for _ in range(40):
        u, v = rand_frac(rng, -4, 4, 15), rand_frac(rng, -4, 4, 15)
        pts.append([1 + 3 * v - 2 * u, u, v])  # x = 1 - 2u + 3v
    hull_case(f, "hull-degen-coplanar-tilted-rational", pts, "40 rational points on x+2y-3z=1")
    hull_case(f, "hull-degen-coplanar-square-grid",
              [[Fr(i, 4), Fr(j, 4), Fr(1, 2)] for i in range(5) for j in range(5)] * 2,
              "a 5x5 grid on z=1/2, listed twice")
    hull_case(f, "hull-degen-four-coplanar", [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]],
              "a unit square")
    hull_case(f, "hull-degen-coplanar-60",
              [[x, y, 0.5 * x - 0.25 * y] for x, y in
               ((rng.randint(-1024, 1024) / 1024, rng.randint(-1024, 1024) / 1024)
                for _ in range(60))],
              "60 points on z = x/2 - y/4 with x, y multiples of 2^-10 (exact in f64)")
    hull_case(f, "hull-degen-segment-dups", [[0, 0, 0], [1, 1, 1]] * 4 + [["1/2", "1/2", "1/2"]],
              "a segment with repeated ends and its midpoint")

    # regular and semi-regular polytopes
    hull_case(f, "hull-octahedron", [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1],
                                     [0, 0, -1]], "regular octahedron; 6 vertices, 8 faces")
    phi = (1 + math.sqrt(5)) / 2
    ico = []
    for a in (1.0, -1.0):
        for b in (phi, -phi):
            ico += [[0.0, a, b], [a, b, 0.0], [b, 0.0, a]]
    hull_case(f, "hull-icosahedron-f64", ico,
              "icosahedron with f64 golden ratio; simplicial, so stable: 12 vertices, 20 faces")
    dod = [[x, y, z] for x in (1.0, -1.0) for y in (1.0, -1.0) for z in (1.0, -1.0)]
    ip = 1 / phi
    for a in (ip, -ip):
        for b in (phi, -phi):
            dod += [[0.0, a, b], [a, b, 0.0], [b, 0.0, a]]
    hull_case(f, "hull-dodecahedron-f64", dod,
              "dodecahedron with f64 phi and 1/phi: the pentagons are only nearly coplanar, the "
              "exact hull decides how they split; 20 vertices")
    cubo = []
    for i in range(3):
        for a in (1, -1):
            for b in (1, -1):
                v = [0, 0, 0]
                v[(i + 1) % 3], v[(i + 2) % 3] = a, b
                cubo.append(v)
    hull_case(f, "hull-cuboctahedron", cubo,
              "cuboctahedron: 12 vertices, 14 faces (8 triangles, 6 squares)")
    trunc = set()
    for perm in [(0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0)]:
        for s1 in (1, -1):
            for s2 in (1, -1):
                base = [0, s1 * 1, s2 * 2]
                trunc.add(tuple(base[perm[k]] for k in range(3)))
    hull_case(f, "hull-truncated-octahedron", [list(p) for p in sorted(trunc)],
              "truncated octahedron (permutations of (0,+-1,+-2)): 24 vertices, 14 faces "
              "(8 hexagons, 6 squares)")
    rhomb = box_corners([-1, -1, -1], [1, 1, 1]) + [[2, 0, 0], [-2, 0, 0], [0, 2, 0], [0, -2, 0],
                                                    [0, 0, 2], [0, 0, -2]]
    hull_case(f, "hull-rhombic-dodecahedron", rhomb,
              "rhombic dodecahedron: 14 vertices, 12 faces (rhombi, 4 coplanar corners each)")
    R = quat_rotation(1, 2, 3, 4)
    hull_case(f, "hull-cube-rational-rotation",
              [[Fr(1, 2) + c for c in matvec(R, [x - Fr(1, 2) for x in p])]
               for p in box_corners([0, 0, 0], [1, 1, 1])],
              "unit cube rotated about its centre by the exact rational rotation of quaternion "
              "(1,2,3,4); 8 vertices, 6 faces")

    # rational points exactly on the unit sphere: all extreme
    rng = Random(1008)
    for n in (8, 12, 30, 45, 60):
        pts = sphere_rational_points(rng, n)
        hull_case(f, f"hull-sphere-rational-n{n}", pts,
                  f"{n} distinct rational points exactly on the unit sphere (inverse stereographic "
                  f"projection); all {n} are vertices")
    pts = sphere_rational_points(rng, 30) + [[0, 0, 0], ["1/2", "-1/3", "1/4"]]
    hull_case(f, "hull-sphere-rational-n30-interior", pts,
              "30 rational points on the unit sphere plus two interior points; 30 vertices")
    # points on a sphere built from f64 normalisation: near, not on, the sphere
    hull_case(f, "hull-sphere-f64-n60", rand_cloud(rng, 60, "sphere"),
              "60 f64-normalised random directions (near the unit sphere)")
    return f


# ----------------------------------------------------------------------------------------------
# halfspaces


def tangent_planes(dirs):
    return [[a[0], a[1], a[2], -1] for a in dirs]


def gen_halfspaces():
    f = File("halfspaces")
    O = [Fr(0)] * 3

    hs_case(f, "hs-tetra", [[-1, 0, 0, 0], [0, -1, 0, 0], [0, 0, -1, 0], [1, 1, 1, -1]],
            "corner tetrahedron (README example)", "ok", witness=[Fr(1, 8)] * 3)
    hs_case(f, "hs-box-unit", box_planes([0, 0, 0], [1, 1, 1]), "unit box", "ok",
            witness=[Fr(1, 2)] * 3)
    hs_case(f, "hs-box-rational", box_planes([Fr(-1, 3), Fr(2, 7), Fr(-5, 2)],
                                             [Fr(4, 9), Fr(3, 4), Fr(-1, 11)]),
            "box with rational bounds", "ok", witness=[Fr(0), Fr(1, 2), Fr(-1)])
    hs_case(f, "hs-box-scaled-1e6", box_planes([-1e6, -2e6, 0.0], [1e6, 3e6, 1.5e6]),
            "box of size ~1e6", "ok", witness=[Fr(0), Fr(0), Fr(1)])
    hs_case(f, "hs-box-tiny-1e-9", box_planes([0.0, 0.0, 0.0], [1e-9, 2e-9, 3e-9]),
            "box of size ~1e-9", "ok", witness=[exact(1e-9) / 2, exact(1e-9) / 2, exact(1e-9) / 2])
    hs_case(f, "hs-box-translated-1e6",
            box_planes([1e6, 1e6, -1e6], [1e6 + 0.5, 1e6 + 0.25, -1e6 + 0.125]),
            "small box far from the origin", "ok",
            witness=[Fr(10 ** 6) + Fr(1, 16), Fr(10 ** 6) + Fr(1, 16), Fr(-10 ** 6) + Fr(1, 16)])
    hs_case(f, "hs-box-coeff-scaled",
            [[-1e-9, 0, 0, 0], [1e-9, 0, 0, -1e-9], [0, -1e6, 0, 0], [0, 1e6, 0, -1e6],
             [0, 0, "-3/7", 0], [0, 0, 3.5, -3.5]],
            "unit box with planes scaled by 1e-9, 1e6, 3/7, 3.5", "ok", witness=[Fr(1, 2)] * 3)

    # random tangent planes a.x <= 1 (f64 unit-ish a); 8 octant directions guarantee boundedness
    rng = Random(2001)
    for i, m in enumerate([8, 10, 12, 14, 16, 20, 24, 28, 32, 36, 40]):
        dirs = octant_dirs(rng) + [rand_dir(rng) for _ in range(m - 8)]
        rng.shuffle(dirs)
        hs_case(f, f"hs-tangent-{i:03d}-m{m}", tangent_planes(dirs),
                f"{m} f64 planes tangent to the unit sphere, a.x <= 1, one normal per octant plus "
                "random ones", "ok", witness=O)
    # purely random directions: status decided by the exact positive-spanning test
    for i, m in enumerate([6, 8, 10, 14, 20, 30]):
        dirs = [rand_dir(rng) for _ in range(m)]
        st = "ok" if positively_spanning([xpt(d) for d in dirs]) else "unbounded"
        hs_case(f, f"hs-tangent-random-{i:03d}-m{m}", tangent_planes(dirs),
                f"{m} f64 planes tangent to the unit sphere at uniformly random directions", st,
                witness=O)
    # rational tangent planes: normals exactly on the unit sphere
    rng = Random(2002)
    oct122 = [[Fr(s[0], 3), Fr(2 * s[1], 3), Fr(2 * s[2], 3)] for s in OCTANTS]
    for i, extra in enumerate([0, 6, 16, 30]):
        dirs = oct122 + [list(p) for p in sphere_rational_points(rng, extra)]
        rng.shuffle(dirs)
        hs_case(f, f"hs-tangent-rational-{i:03d}-m{len(dirs)}", tangent_planes(dirs),
                f"{len(dirs)} rational planes exactly tangent to the unit sphere (normals "
                "(+-1,+-2,+-2)/3 and inverse-stereographic points)", "ok", witness=O)
    # tangent planes to a sphere of radius 1e-6 centred at 1e6: a.(x - c) <= r
    rng = Random(2003)
    dirs = octant_dirs(rng) + [rand_dir(rng) for _ in range(12)]
    c, r = [1e6, -1e6, 1e6], 1e-6
    planes = [[a[0], a[1], a[2], -(a[0] * c[0] + a[1] * c[1] + a[2] * c[2]) - r] for a in dirs]
    hs_case(f, "hs-tangent-far-small", planes,
            "20 planes tangent-ish to a sphere of radius 1e-6 centred at (1e6,-1e6,1e6), "
            "d computed in f64", "ok", witness=[exact(v) for v in c])

    # random tetrahedra from exact rational face planes
    rng = Random(2004)
    for i in range(5):
        tet = [[rand_frac(rng, -3, 3, 9) for _ in range(3)] for _ in range(4)]
        while affine_rank(tet) < 3:
            tet[3] = [rand_frac(rng, -3, 3, 9) for _ in range(3)]
        cen = [sum(p[k] for p in tet) / 4 for k in range(3)]
        planes = [plane_through(*[tet[j] for j in range(4) if j != skip], inside=cen)
                  for skip in range(4)]
        if i % 2:  # primitive integer coefficients as JSON numbers when small enough
            planes = [[int(v) if abs(v) < 2 ** 53 else Fr(v) for v in primitive_int(p)]
                      for p in planes]
        hs_case(f, f"hs-tetra-rational-{i:03d}", planes,
                "face planes of a random rational tetrahedron" +
                (" (primitive integer coefficients)" if i % 2 else " (rational strings)"),
                "ok", witness=cen)

    # unbounded
    hs_case(f, "hs-unbounded-none", [], "no planes: all of R^3", "unbounded", witness=O)
    hs_case(f, "hs-unbounded-halfspace", [[1, 2, 3, -4]], "a single half-space", "unbounded",
            witness=O)
    hs_case(f, "hs-unbounded-wedge", [[1, 0, 0, 0], [0, 1, 0, 0]], "x <= 0, y <= 0: a wedge",
            "unbounded", witness=[Fr(-1), Fr(-1), Fr(0)])
    hs_case(f, "hs-unbounded-octant", [[-1, 0, 0, 0], [0, -1, 0, 0], [0, 0, -1, 0]],
            "the positive octant", "unbounded", witness=[Fr(1)] * 3)
    cone = [[Fr(p), Fr(q), Fr(-1), Fr(0)] for p, q in [(1, 0), (0, 1), (-1, 0), (0, -1)]]
    hs_case(f, "hs-unbounded-cone", cone, "square cone |x|,|y| <= z with apex at the origin",
            "unbounded", witness=[Fr(0), Fr(0), Fr(1)])
    cone8 = [[Fr(u), Fr(v), Fr(-5), Fr(5)] for u, v in
             [(3, 4), (4, 3), (-3, 4), (-4, 3), (3, -4), (4, -3), (-3, -4), (-4, -3)]]
    hs_case(f, "hs-unbounded-cone-8", cone8,
            "8-sided cone with apex (0,0,1) opening upwards (8 planes through the apex)",
            "unbounded", witness=[Fr(0), Fr(0), Fr(2)])
    hs_case(f, "hs-unbounded-slab", [[1, 0, 0, -1], [-1, 0, 0, -1]], "slab -1 <= x <= 1",
            "unbounded", witness=O)
    hs_case(f, "hs-unbounded-prism-open",
            [[-1, 0, 0, 0], [0, -1, 0, 0], [1, 1, 0, -1], [0, 0, 1, -1]],
            "triangular prism along z capped by z <= 1 only", "unbounded",
            witness=[Fr(1, 4), Fr(1, 4), Fr(0)])
    hs_case(f, "hs-unbounded-prism-infinite",
            [[-1, 0, 0, 0], [0, -1, 0, 0], ["1/2", "1/2", 0, "-1/2"]],
            "triangular prism along z, both ends open", "unbounded",
            witness=[Fr(1, 4), Fr(1, 4), Fr(7)])
    rng = Random(2005)
    dirs = [[c, s, 0.0] for c, s in CIRCLE16]
    hs_case(f, "hs-unbounded-cylinder-16", tangent_planes(dirs),
            "16 planes parallel to the z axis, tangent to the unit cylinder", "unbounded",
            witness=O)
    dirs = [d for d in (rand_dir(rng) for _ in range(200)) if d[2] > 0.2][:20]
    hs_case(f, "hs-unbounded-tangent-cap", tangent_planes(dirs),
            "20 tangent planes whose normals all have z > 0.2 (open towards -z)", "unbounded",
            witness=O)
    hs_case(f, "hs-unbounded-flat-plane", [[1, 0, 0, 0], [-1, 0, 0, 0]],
            "x <= 0 and -x <= 0: the plane x = 0 (unbounded takes precedence over flat)",
            "unbounded", witness=O)
    hs_case(f, "hs-unbounded-line", [[1, 0, 0, 0], [-1, 0, 0, 0], [0, 1, 0, 0], [0, -1, 0, 0]],
            "x = 0 and y = 0: the z axis", "unbounded", witness=O)
    hs_case(f, "hs-unbounded-flat-strip",
            [[1, 1, 0, -1], [-1, -1, 0, 1], [0, 0, 1, -1], [0, 0, -1, 0]],
            "x + y = 1 and 0 <= z <= 1: an infinite flat strip", "unbounded",
            witness=[Fr(1), Fr(0), Fr(1, 2)])
    hs_case(f, "hs-unbounded-zero-normal-only", [[0, 0, 0, -1], [0, 0, 0, 0]],
            "only a = b = c = 0 planes with d <= 0: all of R^3", "unbounded", witness=O)

    # empty
    hs_case(f, "hs-empty-contradict-x", [[1, 0, 0, 1], [-1, 0, 0, 1]],
            "x <= -1 and x >= 1 (empty takes precedence over unbounded)", "empty", lam=[1, 1])
    hs_case(f, "hs-empty-box-far-plane", box_planes([0, 0, 0], [1, 1, 1]) + [[-1, 0, 0, 2]],
            "unit box and x >= 2", "empty", lam=[0, 1, 0, 0, 0, 0, 1])
    eps = 2.0 ** -40
    hs_case(f, "hs-empty-near-miss", box_planes([0, 0, 0], [1, 1, 1]) + [[-1, -1, -1, 3 + eps]],
            "unit box and x + y + z >= 3 + 2^-40 (misses the corner (1,1,1) by 2^-40)", "empty",
            lam=[0, 1, 0, 1, 0, 1, 1])
    hs_case(f, "hs-empty-zero-normal-positive", box_planes([0, 0, 0], [1, 1, 1]) + [[0, 0, 0, 1]],
            "unit box and the plane 0x+0y+0z+1 <= 0", "empty", lam=[0] * 6 + [1])
    hs_case(f, "hs-empty-zero-normal-only", [[0, 0, 0, "1/1000"]],
            "the single plane 0x+0y+0z+1/1000 <= 0", "empty", lam=[1])
    hs_case(f, "hs-empty-zero-normal-tiny", [[0.0, -0.0, 0, 5e-324]] + box_planes([0] * 3, [1] * 3),
            "0x+0y+0z+5e-324 <= 0 (smallest subnormal, -0.0 coefficient) and a box", "empty",
            lam=[1] + [0] * 6)
    tet = [[-1, 0, 0, 0], [0, -1, 0, 0], [0, 0, -1, 0], [1, 1, 1, -1]]
    hs_case(f, "hs-empty-tetra-cut", tet + [[-1, -1, -1, "3/2"]],
            "corner tetrahedron and x + y + z >= 3/2", "empty", lam=[0, 0, 0, 1, 1])
    rng = Random(2006)
    dirs = octant_dirs(rng) + [rand_dir(rng) for _ in range(8)]
    a = dirs[0]
    hs_case(f, "hs-empty-tangent-opposed", tangent_planes(dirs) + [[-a[0], -a[1], -a[2], 1.5]],
            "16 tangent planes (bounded, contain the unit ball) and -a0.x <= -1.5 with a0 the "
            "first normal", "empty", lam=[1] + [0] * 15 + [1])

    # flat (bounded, non-empty, zero volume)
    box = box_planes([-1, -1, -1], [1, 1, 1])
    hs_case(f, "hs-flat-square", box + [[1, 0, 0, 0], [-1, 0, 0, 0]],
            "box [-1,1]^3 with x <= 0 and -x <= 0: a square", "degenerate", witness=O,
            lam=[0] * 6 + [1, 1])
    hs_case(f, "hs-flat-segment", box + [[1, 0, 0, 0], [-1, 0, 0, 0], [0, 1, 0, 0],
                                         [0, -1, 0, 0]],
            "box with x = 0 and y = 0: a segment", "degenerate", witness=O,
            lam=[0] * 6 + [1, 1, 0, 0])
    hs_case(f, "hs-flat-point-axes", [[1, 0, 0, 0], [-1, 0, 0, 0], [0, 1, 0, 0], [0, -1, 0, 0],
                                      [0, 0, 1, 0], [0, 0, -1, 0]],
            "x = y = z = 0 by six planes: a single point", "degenerate", witness=O,
            lam=[1, 1, 0, 0, 0, 0])
    hs_case(f, "hs-flat-point-corner", box_planes([0, 0, 0], [1, 1, 1]) + [[1, 1, 1, 0]],
            "unit box and x + y + z <= 0: only the origin", "degenerate", witness=O,
            lam=[1, 0, 1, 0, 1, 0, 1])
    hs_case(f, "hs-flat-point-4-planes", [[-1, 0, 0, 0], [0, -1, 0, 0], [0, 0, -1, 0],
                                          [1, 1, 1, 0]],
            "octant and x + y + z <= 0: a point from 4 planes", "degenerate", witness=O,
            lam=[1, 1, 1, 1])
    hs_case(f, "hs-flat-touching-face", box_planes([0, 0, 0], [1, 1, 1]) + [[-1, 0, 0, 1]],
            "unit box and x >= 1: the face x = 1", "degenerate", witness=[Fr(1)] * 3,
            lam=[0, 1, 0, 0, 0, 0, 1])
    hs_case(f, "hs-flat-hexagon", box_planes([0, 0, 0], [1, 1, 1]) +
            [[1, 1, 1, "-3/2"], ["-2/3", "-2/3", "-2/3", 1]],
            "unit box and x + y + z = 3/2 (as <= and a scaled >=): a regular hexagon",
            "degenerate", witness=[Fr(1, 2)] * 3, lam=[0] * 6 + [2, 3])
    hs_case(f, "hs-flat-tetra-edge", tet + [[1, -1, 0, 0], [-1, 1, 0, 0], [1, 1, 0, 0]],
            "corner tetrahedron with x = y and x + y <= 0: the segment on the z axis",
            "degenerate", witness=[Fr(0), Fr(0), Fr(1, 2)], lam=[1, 1, 0, 0, 0, 0, 1])

    # redundant planes
    ub = box_planes([0, 0, 0], [1, 1, 1])
    hs_case(f, "hs-redundant-duplicates", ub + ub + ub[::-1], "unit box, every plane 3 times",
            "ok", witness=[Fr(1, 2)] * 3)
    hs_case(f, "hs-redundant-scaled", ub + [[2, 0, 0, -2], [1, 0, 0, -1], ["1/2", 0, 0, "-1/2"],
                                            [0, 0, -1e-9, 0], [0, 1e6, 0, -1e6],
                                            ["-3/1", 0, 0, "0/5"]],
            "unit box plus positively scaled copies of its planes ([2,0,0,-2], [1,0,0,-1], ...)",
            "ok", witness=[Fr(1, 2)] * 3)
    hs_case(f, "hs-redundant-far", ub + [[1, 0, 0, -1e6], [0, -1, 0, -1e6], [1, 1, 1, -1e3],
                                         [-1, 2, -3, -1e9]],
            "unit box plus planes far outside", "ok", witness=[Fr(1, 2)] * 3)
    hs_case(f, "hs-redundant-supporting", ub + [[1, 1, 1, -3], [1, 1, 0, -2], [-1, -1, 0, 0],
                                                [1, 0, -1, -1], [1, 1, -1, -2]],
            "unit box plus planes touching it only at a vertex or along an edge", "ok",
            witness=[Fr(1, 2)] * 3)
    rng = Random(2007)
    dirs = octant_dirs(rng) + [rand_dir(rng) for _ in range(4)]
    planes = tangent_planes(dirs)
    planes += [[a * 2.0 ** k for a in p] for p, k in zip(planes, [3, -5, 10, -20, 1, 7] * 2)]
    planes += [[a[0], a[1], a[2], -1.5] for a in dirs[:6]]
    hs_case(f, "hs-redundant-tangent-mixed", planes,
            "12 tangent planes, their exact power-of-two multiples, and 6 looser parallel copies",
            "ok", witness=O)

    # many planes through one vertex
    circle8 = [(3, 4), (4, 3), (-3, 4), (-4, 3), (3, -4), (4, -3), (-3, -4), (-4, -3)]
    circle = [(Fr(u, 5), Fr(v, 5)) for u, v in circle8]
    pyr = [[u, v, Fr(1), Fr(-1)] for u, v in circle] + [[0, 0, -1, 0]]
    hs_case(f, "hs-apex-8", pyr, "octagonal pyramid: 8 planes through the apex (0,0,1), base z >= 0",
            "ok", witness=[Fr(0), Fr(0), Fr(1, 2)])
    circle += [(Fr(1), Fr(0)), (Fr(-1), Fr(0)), (Fr(0), Fr(1)), (Fr(0), Fr(-1))]
    circle += [(Fr(s * u, 13), Fr(t * v, 13)) for u, v in [(5, 12), (12, 5)] for s in (1, -1)
               for t in (1, -1)]
    pyr = [[u, v, Fr(1), Fr(-1)] for u, v in circle] + [[0, 0, -1, 0]]
    hs_case(f, "hs-apex-20", pyr,
            "20-gon pyramid: 20 rational planes through the apex (0,0,1), base z >= 0", "ok",
            witness=[Fr(0), Fr(0), Fr(1, 2)])
    pyr = [[c, s, 1.0, -1.0] for c, s in CIRCLE16] + [[0, 0, -1, -1]]
    hs_case(f, "hs-apex-16-f64", pyr,
            "16 f64 planes [cos t, sin t, 1, -1], all exactly through the apex (0,0,1), "
            "base z >= -1", "ok", witness=O)
    dbl = [[u, v, Fr(1), Fr(-1)] for u, v in circle[:8]] + \
        [[u, v, Fr(-1), Fr(-1)] for u, v in circle[:8]]
    hs_case(f, "hs-bipyramid-8", dbl,
            "octagonal bipyramid: 8 planes through (0,0,1) and 8 through (0,0,-1)", "ok",
            witness=O)
    hs_case(f, "hs-cube-corner-crowded",
            ub + [[1, 1, 1, -3], [2, 1, 1, -4], [1, 2, 1, -4], [1, 1, 2, -4], [3, 1, 2, -6],
                  [1, 0, 1, -2], [0, 1, 1, -2], [5, 7, 11, -23]],
            "unit box plus 8 more planes through its corner (1,1,1), all supporting", "ok",
            witness=[Fr(1, 2)] * 3)
    hs_case(f, "hs-cube-corner-cut", ub + [[1, 1, 1, "-5/2"], [2, 1, 1, "-10/3"],
                                           [1, 2, 1, "-10/3"], [1, 1, 2, "-10/3"]],
            "unit box with its corner (1,1,1) cut off by 4 planes through (5/6,5/6,5/6); "
            "x+y+z <= 5/2 is implied by the other three and touches only that vertex", "ok",
            witness=[Fr(1, 2)] * 3)

    # a = b = c = 0
    hs_case(f, "hs-zero-normal-ignored", ub + [[0, 0, 0, -1], [0, 0, 0, 0], [0.0, -0.0, 0, -1e-300]],
            "unit box plus a = b = c = 0 planes with d <= 0 (ignored)", "ok",
            witness=[Fr(1, 2)] * 3)
    hs_case(f, "hs-zero-normal-strings", [["0", "0/3", "-0", "-7/2"]] + tet,
            "corner tetrahedron plus [\"0\",\"0/3\",\"-0\",\"-7/2\"] (ignored)", "ok",
            witness=[Fr(1, 8)] * 3)
    hs_case(f, "hs-zero-normal-empty-rational", tet + [["0", "0", "0", "1/3"]],
            "corner tetrahedron plus 0x+0y+0z+1/3 <= 0", "empty", lam=[0, 0, 0, 0, 1])

    # rational coefficient strings, unreduced forms
    hs_case(f, "hs-rational-unreduced",
            [["-2/2", "0", "0", "0/9"], ["0", "-3/3", "0", "0"], ["0", "0", "-4/4", "0"],
             ["6/3", "6/3", "6/3", "-4/2"]],
            "corner tetrahedron with unreduced rational strings", "ok", witness=[Fr(1, 8)] * 3)
    rng = Random(2008)
    planes = []
    for s in OCTANTS:
        n = [s[k] * rand_frac(rng, Fr(1, 10), 3, 50) for k in range(3)]
        planes.append(n + [-rand_frac(rng, Fr(1, 2), 4, 30)])
    hs_case(f, "hs-rational-octants", planes,
            "8 planes with random rational coefficients, one normal per octant, d < 0", "ok",
            witness=O)
    return f


# ----------------------------------------------------------------------------------------------
# mass


def gen_mass():
    f = File("mass")
    mass_case(f, "mass-tetra", [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, "1/3"]],
              "README example: volume 1/18")
    mass_case(f, "mass-tetra-unit", [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
              "volume 1/6, centroid (1/4,1/4,1/4)")
    mass_case(f, "mass-tetra-regular", [[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]],
              "regular tetrahedron: volume 8/3, centroid 0, isotropic inertia (16/15)*I")
    rng = Random(3001)
    for i in range(4):
        tet = [[rand_frac(rng, -2, 2, 17) for _ in range(3)] for _ in range(4)]
        mass_case(f, f"mass-tetra-rational-{i:03d}", tet, "random rational tetrahedron")
    for i in range(3):
        mass_case(f, f"mass-tetra-f64-{i:03d}", rand_cloud(rng, 4, "cube"), "random f64 tetrahedron")

    mass_case(f, "mass-box-unit", box_corners([0, 0, 0], [1, 1, 1]),
              "unit cube: volume 1, centroid (1/2,1/2,1/2), inertia (1/6)*I")
    mass_case(f, "mass-box-2x3x5", box_corners([0, 0, 0], [2, 3, 5]),
              "box 2x3x5: volume 30, inertia diag(85, 72.5, 32.5)")
    mass_case(f, "mass-box-rational", box_corners([Fr(1, 3), Fr(-2, 7), Fr(1, 2)],
                                                  [Fr(7, 5), Fr(3, 4), Fr(9, 8)]),
              "box with rational corners: V = abc, I = V/12 diag(b^2+c^2, a^2+c^2, a^2+b^2)")
    mass_case(f, "mass-box-f64-decimals", box_corners([0.0, 0.0, 0.0], [0.1, 0.2, 0.3]),
              "box 0.1 x 0.2 x 0.3 with the f64 values of those decimals")
    mass_case(f, "mass-box-scaled-1e6", box_corners([-1e6, -2e6, -3e6], [1e6, 2e6, 3e6]),
              "centred box 2e6 x 4e6 x 6e6: volume 4.8e19")
    mass_case(f, "mass-box-scaled-1e-9", box_corners([0.0, 0.0, 0.0], [1e-9, 2e-9, 4e-9]),
              "box 1e-9 x 2e-9 x 4e-9 (f64 values)")
    mass_case(f, "mass-box-translated-1e6", box_corners([1e6, -1e6, 1e6], [1e6 + 2, -1e6 + 3, 1e6 + 5]),
              "box 2x3x5 at (1e6,-1e6,1e6): same inertia as mass-box-2x3x5")
    mass_case(f, "mass-box-translated-rational", box_corners([Fr(10 ** 9, 3), 0, 0],
                                                             [Fr(10 ** 9, 3) + 2, 3, 5]),
              "box 2x3x5 at x = 10^9/3: same inertia as mass-box-2x3x5")
    pts = [[Fr(i, 3), Fr(j, 3), Fr(k, 3)] for i in range(4) for j in range(4) for k in range(4)
           if {i, j, k} & {0, 3}]
    mass_case(f, "mass-box-face-grid", pts, "unit cube given by 4x4 grids on its faces: as mass-box-unit")
    R = quat_rotation(1, 2, 3, 4)
    mass_case(f, "mass-cube-rational-rotation",
              [matvec(R, p) for p in box_corners([0, 0, 0], [1, 1, 1])],
              "unit cube rotated by the exact rational rotation of quaternion (1,2,3,4): inertia "
              "about the centroid stays (1/6)*I")
    R = quat_rotation(2, -1, 0, 3)
    mass_case(f, "mass-box-rational-rotation",
              [matvec(R, p) for p in box_corners([0, 0, 0], [2, 3, 5])],
              "box 2x3x5 rotated by the rational rotation R of quaternion (2,-1,0,3): inertia "
              "R diag(85, 72.5, 32.5) R^T")
    mass_case(f, "mass-octahedron", [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1],
                                     [0, 0, -1]],
              "regular octahedron: volume 4/3, inertia (4/15)*I")
    prism = [[Fr(0), Fr(0)], [Fr(3, 2), Fr(1, 7)], [Fr(1, 3), Fr(5, 4)]]
    mass_case(f, "mass-prism-rational",
              [[x, y, z] for x, y in prism for z in (Fr(-2, 9), Fr(11, 5))],
              "triangular prism with rational vertices, extruded along z")
    mass_case(f, "mass-prism-oblique-rational",
              [[x, y, Fr(0)] for x, y in prism] + [[x + Fr(1, 2), y - Fr(1, 3), Fr(3)]
                                                   for x, y in prism],
              "oblique rational triangular prism (top shifted by (1/2,-1/3))")
    rng = Random(3002)
    for i, (n, kind) in enumerate([(8, "cube"), (12, "rational"), (20, "ball"), (30, "sphere"),
                                   (40, "short"), (60, "cube")]):
        mass_case(f, f"mass-rand-{i:03d}-n{n}", rand_cloud(rng, n, kind),
                  f"hull of a random {kind} cloud of {n} points")
    mass_case(f, "mass-sphere-rational-n40", sphere_rational_points(rng, 40),
              "40 rational points on the unit sphere")
    mass_case(f, "mass-sliver", [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0.3, 0.3, 1e-9]],
              "tetrahedron of height 1e-9")
    mass_case(f, "mass-degen-square", [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], "a unit square")
    mass_case(f, "mass-degen-empty", [], "no vertices")
    mass_case(f, "mass-degen-collinear", [[0, 0, 0], ["1/3", "1/3", "1/3"], [1, 1, 1]],
              "three collinear points")
    return f


# ----------------------------------------------------------------------------------------------
# clip


def gen_clip():
    f = File("clip")
    clip_case(f, "clip-tetra", [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [1, 0, 0, "-1/2"],
              "README example: corner tetrahedron cut by x = 1/2")
    cube = box_corners([0, 0, 0], [1, 1, 1])
    # planes through vertices / edges / faces of the unit cube
    clip_case(f, "clip-cube-corner-tetra", cube, [1, 1, 1, -1],
              "x+y+z = 1 through three vertices: below is a tetrahedron of volume 1/6")
    clip_case(f, "clip-cube-hexagon", cube, [1, 1, 1, "-3/2"],
              "x+y+z = 3/2 through the centre: a hexagonal section, two congruent halves")
    clip_case(f, "clip-cube-touch-vertex", cube, [1, 1, 1, 0],
              "x+y+z = 0 touches only the vertex (0,0,0)")
    clip_case(f, "clip-cube-touch-vertex-far", cube, [-1, -1, -1, 3],
              "-(x+y+z)+3 = 0 touches only the vertex (1,1,1)")
    clip_case(f, "clip-cube-along-edge-outside", cube, [1, 1, 0, 0],
              "x+y = 0 contains the edge x=y=0 and supports the cube")
    clip_case(f, "clip-cube-along-edge-outside-2", cube, [1, 1, 0, -2],
              "x+y = 2 contains the edge x=y=1")
    clip_case(f, "clip-cube-diagonal-edges", cube, [1, -1, 0, 0],
              "x = y through two opposite edges: two triangular prisms of volume 1/2")
    clip_case(f, "clip-cube-two-vertical-edges", cube, [1, 1, 0, -1],
              "x+y = 1 through the edges (1,0,z) and (0,1,z): two prisms")
    clip_case(f, "clip-cube-x-eq-z-two-edges", cube, [1, 0, -1, 0],
              "x = z through the edges (0,y,0) and (1,y,1)")
    clip_case(f, "clip-cube-face-plane-top", cube, [0, 0, 1, -1], "z = 1, the top face plane")
    clip_case(f, "clip-cube-face-plane-bottom", cube, [0, 0, 1, 0], "z = 0, the bottom face plane")
    clip_case(f, "clip-cube-face-plane-rational", cube, [0, "-2/3", 0, 0],
              "-(2/3) y = 0, the face y = 0 with a rational normal")
    clip_case(f, "clip-cube-face-plane-scaled", cube, [1e-9, 0, 0, -1e-9],
              "1e-9 x - 1e-9 = 0: the face x = 1")
    clip_case(f, "clip-cube-miss-above", cube, [1, 0, 0, -5], "x = 5 misses the cube")
    clip_case(f, "clip-cube-miss-below", cube, [1, 2, 3, 5], "x+2y+3z = -5 misses the cube")
    clip_case(f, "clip-cube-miss-far", cube, [0.5, -0.25, 1e6, -1e12], "a plane far above")
    nrm = [Fr(1, 3), Fr(-2, 7), Fr(5, 11)]
    clip_case(f, "clip-cube-centroid-rational", cube, nrm + [-dot(nrm, [Fr(1, 2)] * 3)],
              "rational plane through the centroid (1/2,1/2,1/2)")
    clip_case(f, "clip-cube-near-corner", cube, [1, 1, 1, -(3 - 2.0 ** -40)],
              "cuts off a tetrahedron of edge 2^-40 at the corner (1,1,1)")
    clip_case(f, "clip-cube-near-face", cube, [0, 0, 1, 1e-12 - 1],
              "z = 1 - 1e-12 (f64 sum): a thin slab above")
    lat = [[Fr(i, 2), Fr(j, 2), Fr(k, 2)] for i in range(3) for j in range(3) for k in range(3)]
    clip_case(f, "clip-lattice-mid-plane", lat, [2, 0, 0, -1],
              "3x3x3 lattice cube cut by x = 1/2 through 9 input points that are not vertices")
    octa = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]]
    clip_case(f, "clip-octahedron-equator", octa, [0, 0, 1, 0],
              "octahedron cut through its 4 equatorial vertices: two square pyramids")
    clip_case(f, "clip-octahedron-through-2-vertices", octa, [1, 1, 0, 0],
              "x+y = 0 through the vertices (0,0,+-1)")
    clip_case(f, "clip-tetra-face-plane", [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
              [-1, -1, -1, 1], "on the slanted face plane x+y+z = 1 (outward normal reversed)")

    # random hulls cut by random planes
    rng = Random(4001)
    for i, (n, kind) in enumerate([(4, "cube"), (6, "ball"), (8, "rational"), (10, "sphere"),
                                   (12, "short"), (16, "cube"), (20, "ball"), (24, "rational"),
                                   (30, "sphere"), (36, "cube"), (40, "grid"), (48, "ball"),
                                   (60, "cube"), (14, "rational"), (18, "short")]):
        pts = rand_cloud(rng, n, kind)
        if kind == "rational":
            nrm = [rand_frac(rng, -5, 5, 12) for _ in range(3)]
            if not any(nrm):
                nrm[0] = Fr(1)
            plane = nrm + [rand_frac(rng, -1, 1, 12)]
        elif kind == "grid":
            plane = [rng.randint(-3, 3) for _ in range(3)] + [rng.randint(-2, 2)]
            if not any(plane[:3]):
                plane[2] = 1
        else:
            plane = rand_dir(rng) + [rng.uniform(-0.5, 0.5)]
        clip_case(f, f"clip-rand-{i:03d}-n{n}", pts, plane,
                  f"random {kind} cloud of {n} points cut by a random plane")
    # planes through input vertices of rational points on the sphere (all are hull vertices)
    rng = Random(4002)
    for i, n in enumerate([8, 16, 24, 40]):
        pts = sphere_rational_points(rng, n)
        a, b, c = rng.sample(pts, 3)
        plane = plane_through(a, b, c)
        clip_case(f, f"clip-sphere-3-vertices-{i:03d}-n{n}", pts, plane,
                  f"{n} rational points on the unit sphere (all vertices), exact plane through "
                  "three of them")
    for i, n in enumerate([10, 20]):
        pts = sphere_rational_points(rng, n)
        a, b = rng.sample(pts, 2)
        plane = plane_through(a, b, [0, 0, 0])
        clip_case(f, f"clip-sphere-2-vertices-centre-{i:03d}-n{n}", pts, plane,
                  f"{n} rational points on the unit sphere, exact plane through two of them and "
                  "the centre")
    # through the centroid of a tetrahedron (the vertex average)
    for i in range(3):
        tet = [[rand_frac(rng, -2, 2, 15) for _ in range(3)] for _ in range(4)]
        cen = [sum(p[k] for p in tet) / 4 for k in range(3)]
        nrm = [rand_frac(rng, -3, 3, 7) for _ in range(3)]
        if not any(nrm):
            nrm = [Fr(1), Fr(0), Fr(0)]
        clip_case(f, f"clip-tetra-centroid-{i:03d}", tet, nrm + [-dot(nrm, cen)],
                  "random rational tetrahedron cut through its centroid")
    # random cloud cut through its vertex average (f64 plane, exact average not representable)
    pts = rand_cloud(rng, 25, "ball")
    avg = [sum(p[k] for p in pts) / len(pts) for k in range(3)]
    nrm = rand_dir(rng)
    clip_case(f, "clip-rand-vertex-average-n25", pts, nrm + [-(nrm[0] * avg[0] + nrm[1] * avg[1]
                                                               + nrm[2] * avg[2])],
              "25 random points in the unit ball cut by a plane through (about) their vertex average")
    # magnitude extremes
    base = rand_cloud(rng, 20, "cube")
    clip_case(f, "clip-scaled-1e-9", [[c * 1e-9 for c in p] for p in base],
              [0.3, -0.4, 0.5, 1e-11], "cloud of radius 1e-9 cut near its centre")
    clip_case(f, "clip-translated-1e6", [[1e6 + c for c in p] for p in base],
              [1, 1, 1, -3e6], "cloud of radius 1 at (1e6,1e6,1e6) cut by x+y+z = 3e6")
    clip_case(f, "clip-scaled-1e6", [[c * 1e6 for c in p] for p in base],
              [1e6, -2e6, 0, 5e5], "cloud of radius 1e6, plane coefficients ~1e6")
    # degenerate inputs
    clip_case(f, "clip-degen-square", [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], [1, 0, 0, -0.5],
              "a flat square (zero volume)")
    clip_case(f, "clip-degen-empty", [], [0, 1, 0, 0], "no vertices")
    clip_case(f, "clip-degen-segment", [[0, 0, 0], [1, 1, 1]], [1, -1, 0, 0],
              "a segment lying in the plane")
    return f


# ----------------------------------------------------------------------------------------------
# bench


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


# ----------------------------------------------------------------------------------------------
# output and checks


def render(f):
    lines = [json.dumps(c, ensure_ascii=True, allow_nan=False) for c in f.cases]
    return ('{"format": "' + FORMAT + '",\n "cases": [\n  ' + ",\n  ".join(lines) + "\n ]}\n")


def check_file(f, text):
    """Re-read the emitted text the way an engine does and verify the stated expectations."""
    doc = json.loads(text, parse_int=lambda s: Fr(float(s)), parse_float=lambda s: Fr(float(s)))
    assert doc["format"] == FORMAT
    assert len(doc["cases"]) == len(f.cases)
    nchecked = 0
    for raw, (case, cert) in zip(doc["cases"], f.checks):
        cid = raw["id"]
        assert cid == case["id"] and cid
        note = raw["note"]
        exp = note.rsplit("expect: ", 1)[1] if "expect: " in note else None

        def num(v):
            return Fr(v) if isinstance(v, str) else v

        def pts(key):
            arr = raw[key]
            assert all(len(p) == 3 for p in arr), cid
            return [[num(c) for c in p] for p in arr]

        if raw["op"] in ("hull", "mass"):
            key = "points" if raw["op"] == "hull" else "vertices"
            assert exp == expect_points(pts(key)), cid
            claims = {}
            for m in re.finditer(r"(?:all )?(\d+) (?:are )?(vertices|faces)", note):
                claims[m.group(2)] = int(m.group(1))
            if claims:
                nv, nf = brute_hull(pts(key))
                assert claims.get("vertices", nv) == nv, (cid, "vertices", nv)
                assert claims.get("faces", nf) == nf, (cid, "faces", nf)
                nchecked += 1
        elif raw["op"] == "clip":
            pl = [num(c) for c in raw["plane"]]
            assert len(pl) == 4 and any(pl[:3]), cid
            assert exp == clip_expect(pts("vertices"), pl), cid
        elif raw["op"] == "halfspaces":
            planes = [[num(c) for c in p] for p in raw["planes"]]
            assert all(len(p) == 4 for p in planes), cid
            e = cert["expect"]
            w, lam = cert["witness"], cert["lam"]

            def vals(x):
                return [dot(p[:3], x) + p[3] for p in planes]

            bounded = positively_spanning([p[:3] for p in planes])
            assert e == exp, cid
            if e in ("ok", "unbounded", "degenerate"):
                v = vals(w)
                if e == "ok":  # strictly inside every plane with a nonzero normal
                    assert all(x < 0 or (x <= 0 and not any(p[:3]))
                               for x, p in zip(v, planes)), (cid, "witness not strictly inside")
                else:
                    assert all(x <= 0 for x in v), (cid, "witness outside")
                assert bounded == (e != "unbounded"), (cid, "boundedness", bounded)
            if e in ("empty", "degenerate"):
                assert len(lam) == len(planes) and all(x >= 0 for x in lam), cid
                comb = [sum(Fr(l) * p[k] for l, p in zip(lam, planes)) for k in range(4)]
                assert comb[:3] == [0, 0, 0], (cid, comb)
                if e == "empty":
                    assert comb[3] > 0, (cid, "Farkas")
                else:
                    assert comb[3] == 0, (cid, "flatness")
                    assert any(l > 0 and any(p[:3]) for l, p in zip(lam, planes)), cid
        else:
            raise AssertionError(cid)
    return nchecked


def main(argv):
    out = os.path.join(ROOT, "golden", "cases")
    check = False
    i = 0
    while i < len(argv):
        if argv[i] == "--check":
            check = True
        elif argv[i] == "--out":
            i += 1
            out = argv[i]
        else:
            raise SystemExit(__doc__)
        i += 1
    files = [gen_hull(), gen_halfspaces(), gen_mass(), gen_clip(), gen_bench()]
    assert [c["id"] for c in files[-1].cases] == ["bench-hull-20", "bench-hull-60",
                                                  "bench-clip-20", "bench-halfspaces-2x20"]
    os.makedirs(out, exist_ok=True)
    total = 0
    for f in files:
        text = render(f)
        with open(os.path.join(out, f.name + ".json"), "w", encoding="ascii", newline="\n") as fh:
            fh.write(text)
        if check:
            nc = check_file(f, text)
        total += len(f.cases)
        print(f"{f.name}.json: {len(f.cases)} cases" +
              (f" (checked; vertex/face counts in {nc} notes verified)" if check else ""))
    print(f"total: {total} cases" + (" (expectations checked)" if check else ""))


if __name__ == "__main__":
    main(sys.argv[1:])
