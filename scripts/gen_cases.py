#!/usr/bin/env python3
"""Generate the golden input cases, golden/cases/*.json (format polyoracle-cases/1).

    python3 scripts/gen_cases.py           # (re)write golden/cases/{hull,halfspaces,mass,clip,bench,contact,voronoi,grain,split}.json
    python3 scripts/gen_cases.py --check   # also verify every stated expectation exactly (slower)
    python3 scripts/gen_cases.py --out DIR # write somewhere else (e.g. to compare two runs)

Standard library only. Every random choice comes from `random.Random(seed)` with a fixed seed per
group of cases, and all exact arithmetic uses `fractions.Fraction`, so the output is byte-for-byte
the same on every run and every platform (Python >= 3.9; `repr(float)` is the shortest round-trip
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
    the recession cone {u : a_i . u <= 0} is {0} (the nonzero normals positively span R^3);
  contact: both canonical hulls are recomputed exactly (gift wrapping on integer coordinates, the
    same block the `hull` op writes: vertices sorted, faces sorted by loop) and verified
    structurally, and the status is recomputed with a certificate checked directly:
      separated: an axis n with max over A of n.x < min over B of n.x;
      touching: a point in both closed grains and an axis with max_A n.x == min_B n.x; the
        dimension of A n B (0, 1, 2: touching kind vertex, edge, face) is checked against the note;
      overlap: a point strictly inside both (the average of all vertices of A n B).
    The search is complete: the candidate axes are the face normals of A and B and the cross
    products of an edge direction of A with one of B (they include every facet normal of the
    Minkowski difference A - B), and every vertex of A n B is a vertex of one grain inside the
    other, or a crossing of an edge of one grain with a face plane of the other (a vertex of
    A n B in the relative interiors of faces F_A, F_B has aff F_A n aff F_B = {v}, which leaves
    vertex/any, edge/face and edge/edge; an edge/edge crossing is also an edge/face crossing).
    Hints are checked to name a face in range, or an edge of each canonical hull (smaller index
    first) with non-parallel directions; k_n to be positive.
  split: the canonical hull is recomputed and verified, its exact volume and centroid, the exact
    stress of the parsed loads; the eigenvalues are bracketed exactly (a certificate of exact
    eigenvalues checked against the characteristic polynomial's coefficients, or sign changes of
    the polynomial in three disjoint intervals around float estimates), and the side of the
    threshold sigma_e > f_t is decided in Fractions with pi bounded by 20 decimals (both sides
    raised to the power 3b for alpha = a/b); the note's expectation must match.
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
# contact: exact canonical hull, exact contact classification (all integer / Fraction)


def _lcm(a, b):
    return a * b // math.gcd(a, b)


def common_den(points):
    den = 1
    for p in points:
        for c in p:
            den = _lcm(den, c.denominator)
    return den


def scale_int(points, den):
    """Exact rational points times a common denominator: integer tuples (order preserved)."""
    return [tuple(c.numerator * (den // c.denominator) for c in p) for p in points]


def _prim(v):
    g = 0
    for c in v:
        g = math.gcd(g, c)
    return tuple(c // g for c in v) if g else None


def _dot(u, v):
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]


def _face_polygon(ip, on, nrm):
    """Strictly convex polygon (corner indices) of the points `on` of a face plane with outward
    normal nrm, counter-clockwise seen from outside."""
    k = max(range(3), key=lambda t: abs(nrm[t]))
    i1, i2 = (k + 1) % 3, (k + 2) % 3  # (e_i1, e_i2, e_k) is right-handed
    P = sorted(set(on), key=lambda i: (ip[i][i1], ip[i][i2]))

    def cr(o, a, b):
        return ((ip[a][i1] - ip[o][i1]) * (ip[b][i2] - ip[o][i2])
                - (ip[a][i2] - ip[o][i2]) * (ip[b][i1] - ip[o][i1]))

    def chain(seq):
        out = []
        for i in seq:
            while len(out) >= 2 and cr(out[-2], out[-1], i) <= 0:
                out.pop()
            out.append(i)
        return out

    poly = chain(P)[:-1] + chain(P[::-1])[:-1]
    if nrm[k] < 0:
        poly.reverse()
    return poly


class Hull:
    """The canonical hull block of golden/README.md: vertices (exact, sorted), faces (primitive
    integer plane, loop CCW from outside starting at its smallest index) sorted by loop, and the
    edges as sorted (i, j) pairs, i < j."""

    def __init__(self, verts, faces):
        self.verts = verts
        self.faces = faces
        es = set()
        for _, lp in faces:
            for a, b in zip(lp, lp[1:] + lp[:1]):
                es.add((min(a, b), max(a, b)))
        self.edges = sorted(es)


HULL_CACHE = {}


def canonical_hull(points):
    """Exact hull of the points by gift wrapping on integer coordinates; None if flat."""
    pts = tuple(sorted({tuple(xpt(p)) for p in points}))
    if pts in HULL_CACHE:
        return HULL_CACHE[pts]
    if len(pts) < 4 or affine_rank(list(pts)) < 3:
        HULL_CACHE[pts] = None
        return None
    den = common_den(pts)
    ip = scale_int(pts, den)
    n = len(ip)
    first = None
    for j in range(1, n):  # a facet through ip[0] (the lexicographic minimum is a vertex)
        for k in range(j + 1, n):
            h = cross(sub(ip[j], ip[0]), sub(ip[k], ip[0]))
            if not any(h):
                continue
            c = _dot(h, ip[0])
            pos = neg = False
            for x in ip:
                v = _dot(h, x) - c
                if v > 0:
                    pos = True
                elif v < 0:
                    neg = True
                if pos and neg:
                    break
            if pos and neg:
                continue
            if pos:
                h, c = [-x for x in h], -c
            first = _prim(tuple(h) + (-c,))
            break
        if first:
            break
    faces = {first: None}
    queue = [first]
    while queue:
        pl = queue.pop()
        nrm, d = pl[:3], pl[3]
        vals = [_dot(nrm, x) + d for x in ip]
        assert max(vals) == 0
        poly = _face_polygon(ip, [i for i in range(n) if vals[i] == 0], nrm)
        faces[pl] = poly
        for a, b in zip(poly, poly[1:] + poly[:1]):
            u = ip[a]
            e = sub(ip[b], u)
            r, rn = None, None
            for s in range(n):  # wrap around the edge (a, b): the facet beyond it
                w = sub(ip[s], u)
                c = cross(w, e)
                if not any(c):
                    continue
                if rn is None or _dot(rn, w) > 0:
                    r, rn = s, c
            key = _prim(tuple(rn) + (-_dot(rn, u),))
            if key not in faces:
                faces[key] = None
                queue.append(key)
    corners = sorted({i for poly in faces.values() for i in poly})
    idx = {c: k for k, c in enumerate(corners)}
    out = []
    for pl, poly in faces.items():
        lp = [idx[i] for i in poly]
        m = lp.index(min(lp))
        lp = lp[m:] + lp[:m]
        out.append((_prim((pl[0] * den, pl[1] * den, pl[2] * den, pl[3])), lp))
    out.sort(key=lambda t: t[1])
    hull = Hull([pts[i] for i in corners], out)
    HULL_CACHE[pts] = hull
    return hull


def verify_hull(h, points):
    """Independent structural check of a canonical hull (for --check): every face plane is
    primitive, supports all input points and holds its loop, every loop is strictly convex and
    counter-clockwise from outside, every directed edge appears once and its reverse once (a
    closed surface), planes are distinct, vertices are sorted distinct input points, all used."""
    inp = {tuple(xpt(p)) for p in points}
    V = h.verts
    assert all(tuple(v) in inp for v in V)
    assert all(V[i] < V[i + 1] for i in range(len(V) - 1))
    directed, planes, used = set(), set(), set()
    for pl, lp in h.faces:
        assert _prim(pl) == tuple(pl) and pl not in planes
        planes.add(pl)
        assert len(lp) >= 3 and len(set(lp)) == len(lp) and lp[0] == min(lp)
        nrm = [Fr(c) for c in pl[:3]]
        for p in inp:
            assert dot(nrm, p) + pl[3] <= 0
        for k in range(len(lp)):
            a, b, c = V[lp[k]], V[lp[(k + 1) % len(lp)]], V[lp[(k + 2) % len(lp)]]
            assert dot(nrm, a) + pl[3] == 0
            assert dot(cross(sub(b, a), sub(c, b)), nrm) > 0
            e = (lp[k], lp[(k + 1) % len(lp)])
            assert e not in directed
            directed.add(e)
            used.add(lp[k])
    assert all((b, a) in directed for a, b in directed)
    assert used == set(range(len(V)))
    assert [f[1] for f in h.faces] == sorted(f[1] for f in h.faces)
    assert len(V) - len(directed) // 2 + len(h.faces) == 2


class Pair:
    """Two canonical hulls on one common integer scaling (X = den * x)."""

    def __init__(self, ha, hb):
        self.ha, self.hb = ha, hb
        self.den = den = common_den(ha.verts + hb.verts)
        self.ia, self.ib = scale_int(ha.verts, den), scale_int(hb.verts, den)
        self.fa = [(pl[:3], pl[3] * den) for pl, _ in ha.faces]
        self.fb = [(pl[:3], pl[3] * den) for pl, _ in hb.faces]

    def face_axes(self):
        for i, (n, _) in enumerate(self.fa):
            yield n, ("face_a", i)
        for j, (n, _) in enumerate(self.fb):
            yield n, ("face_b", j)

    def edge_axes(self):
        """Cross products of an edge direction of A and one of B (non-parallel), each direction
        once (up to sign), with the first edge pair that gives it."""
        da = [(sub(self.ia[j], self.ia[i]), (i, j)) for i, j in self.ha.edges]
        db = [(sub(self.ib[j], self.ib[i]), (i, j)) for i, j in self.hb.edges]
        seen = set()
        for ua, ea in da:
            for ub, eb in db:
                c = cross(ua, ub)
                if not any(c):
                    continue
                key = _prim(c)
                if next(x for x in key if x) < 0:
                    key = tuple(-x for x in key)
                if key in seen:
                    continue
                seen.add(key)
                yield key, ("edges", ea, eb)

    def axes(self):
        yield from self.face_axes()
        yield from self.edge_axes()

    def extent(self, n):
        pa = [_dot(n, x) for x in self.ia]
        pb = [_dot(n, x) for x in self.ib]
        return min(pa), max(pa), min(pb), max(pb)

    def strict_axis(self, axes):
        """An axis n (oriented from A to B) with max_A n.x < min_B n.x, or None."""
        for n, org in axes:
            lo_a, hi_a, lo_b, hi_b = self.extent(n)
            if hi_a < lo_b:
                return tuple(n), org
            if hi_b < lo_a:
                return tuple(-x for x in n), org
        return None

    def weak_axis(self):
        for n, org in self.axes():
            lo_a, hi_a, lo_b, hi_b = self.extent(n)
            if hi_a == lo_b:
                return tuple(n), org
            if hi_b == lo_a:
                return tuple(-x for x in n), org
        return None

    def common_points(self):
        """All vertices of A n B (scaled coordinates, Fractions): vertices of one grain in the
        other, and crossings of an edge of one grain with a face plane of the other that lie in
        the other grain (complete: see the module notes on contact)."""
        pts = set()
        for mine, medges, other in ((self.ia, self.ha.edges, self.fb),
                                    (self.ib, self.hb.edges, self.fa)):
            sv = [[_dot(n, x) + d for n, d in other] for x in mine]
            for x, row in zip(mine, sv):
                if all(v <= 0 for v in row):
                    pts.add(tuple(Fr(c) for c in x))
            for i, j in medges:
                ri, rj = sv[i], sv[j]
                for f in range(len(other)):
                    si, sj = ri[f], rj[f]
                    if not ((si < 0 < sj) or (sj < 0 < si)):
                        continue
                    w = si - sj
                    ok = True
                    for g_ in range(len(other)):
                        val = si * rj[g_] - sj * ri[g_]
                        if (val > 0 and w > 0) or (val < 0 and w < 0):
                            ok = False
                            break
                    if ok:
                        t = Fr(si, w)
                        pts.add(tuple(mine[i][k] + t * (mine[j][k] - mine[i][k]) for k in range(3)))
        return sorted(pts)

    def inside(self, p, strict):
        for planes in (self.fa, self.fb):
            for n, d in planes:
                v = dot(n, p) + d
                if v > 0 or (strict and v == 0):
                    return False
        return True

    def unscale(self, p):
        return tuple(Fr(c) / self.den for c in p)

    def touch_distance(self, dvec):
        """Largest t with A n (B + t d) non-empty (B meets A at t = 0): the exit of the ray t d
        from the Minkowski difference A - B, whose facet normals are among the axes."""
        best = None
        for n, _ in self.axes():
            nd = _dot(n, dvec)
            if nd == 0:
                continue
            lo_a, hi_a, lo_b, hi_b = self.extent(n)
            h = hi_a - lo_b if nd > 0 else lo_a - hi_b  # bound on n.(t d) scaled by den
            t = Fr(h, nd * self.den)
            assert t >= 0
            if best is None or t < best:
                best = t
        return best


KINDS = {0: "vertex", 1: "edge", 2: "face"}


def contact_classify(a_points, b_points):
    """(status, certificate) for two grains, decided exactly:
    separated: an axis n with max_A n.x < min_B n.x;
    overlap: a point strictly inside both hulls (the average of all vertices of A n B);
    touching: a common point and an axis with max_A n.x == min_B n.x, plus the dimension of
    A n B (0 vertex, 1 edge, 2 face)."""
    ha, hb = canonical_hull(a_points), canonical_hull(b_points)
    if ha is None or hb is None:
        return "degenerate", {}
    pr = Pair(ha, hb)
    sep = pr.strict_axis(pr.face_axes())
    if sep:
        return "separated", {"axis": sep[0], "origin": sep[1], "pair": pr}
    pts = pr.common_points()
    if not pts:
        sep = pr.strict_axis(pr.edge_axes())
        assert sep, "disjoint grains without a separating axis"
        return "separated", {"axis": sep[0], "origin": sep[1], "pair": pr}
    avg = tuple(sum(p[k] for p in pts) / len(pts) for k in range(3))
    if pr.inside(avg, strict=True):
        return "overlap", {"witness": avg, "pair": pr}
    weak = pr.weak_axis()
    assert weak, "zero-volume contact without a weakly separating axis"
    return "touching", {"point": pts[0], "axis": weak[0], "origin": weak[1],
                        "kind": KINDS[affine_rank(pts)], "pair": pr}


def verify_contact(status, cert, a_points, b_points):
    """Re-check a certificate directly on the input points and the (verified) hull planes."""
    pr = cert.get("pair")
    if status == "degenerate":
        assert min(affine_rank(a_points), affine_rank(b_points)) < 3
        return
    A = [xpt(p) for p in a_points]
    B = [xpt(p) for p in b_points]
    if status in ("separated", "touching"):
        n = [Fr(c) for c in cert["axis"]]
        ma, mb = max(dot(n, p) for p in A), min(dot(n, p) for p in B)
        assert ma < mb if status == "separated" else ma == mb, status
    if status == "touching":
        assert pr.inside(cert["point"], strict=False)
    if status == "overlap":
        assert pr.inside(cert["witness"], strict=True)


QUATS = [(1, 2, 3, 4), (2, -1, 0, 3), (1, 1, 1, 1), (3, 1, -2, 1), (1, 0, 0, 1), (5, 1, 2, -3),
         (2, 3, -1, 1), (1, -2, 2, 4), (4, 1, 0, -2), (3, -2, 1, 2), (2, 0, 0, 1), (1, 1, 0, 0)]
K_N = [1e8, "100000000", 2.5e7, "1000000000/3", 1e10]
TOUCH_WORDS = {"vertex": "a point", "edge": "a segment", "face": "a polygon"}


def xform(points, q=None, s=1, t=(0, 0, 0)):
    """Exact s * R(q) p + t (R the rational rotation of the integer quaternion q)."""
    R = quat_rotation(*q) if q else None
    out = []
    for p in points:
        p = xpt(p)
        if R:
            p = matvec(R, p)
        out.append([exact(s) * p[k] + xpt(t)[k] for k in range(3)])
    return out


def shift(points, t):
    return xform(points, t=t)


def to_f64(points):
    return [[float(exact(c)) for c in p] for p in points]


def vertex_average(points):
    P = [xpt(p) for p in points]
    return [sum(p[k] for p in P) / len(P) for k in range(3)]


def reflect(points, plane):
    """Exact reflection across the plane n.x + d = 0."""
    n, d = [Fr(c) for c in plane[:3]], Fr(plane[3])
    nn = dot(n, n)
    out = []
    for p in points:
        p = xpt(p)
        s = 2 * (dot(n, p) + d) / nn
        out.append([p[k] - s * n[k] for k in range(3)])
    return out


def all_inside(inner, outer, strict):
    """Every point of `inner` in the hull of `outer` (strictly: in its interior)."""
    h = canonical_hull(outer)
    for p in inner:
        p = xpt(p)
        for pl, _ in h.faces:
            v = dot([Fr(c) for c in pl[:3]], p) + pl[3]
            if v > 0 or (strict and v == 0):
                return False
    return True


def valid_hint(hint, ha, hb):
    k = hint["kind"]
    if k == "face_a":
        return set(hint) == {"kind", "face"} and 0 <= hint["face"] < len(ha.faces)
    if k == "face_b":
        return set(hint) == {"kind", "face"} and 0 <= hint["face"] < len(hb.faces)
    if k == "edges" and set(hint) == {"kind", "edge_a", "edge_b"}:
        ea, eb = tuple(hint["edge_a"]), tuple(hint["edge_b"])
        if ea not in ha.edges or eb not in hb.edges:
            return False
        ua = sub(ha.verts[ea[1]], ha.verts[ea[0]])
        ub = sub(hb.verts[eb[1]], hb.verts[eb[0]])
        return any(cross(ua, ub))
    return False


def separating_hint(a, b):
    """The first face candidate (faces of A, then of B, canonical order) whose plane, in the
    orientation of golden/README.md, has B strictly on its positive side (A touches it), or A
    strictly on its negative side: a hint such as an engine passes on from the previous step."""
    ha, hb = canonical_hull(a), canonical_hull(b)
    A, B = [xpt(p) for p in a], [xpt(p) for p in b]
    for i, (pl, _) in enumerate(ha.faces):
        if all(dot(pl[:3], p) + pl[3] > 0 for p in B):
            return {"kind": "face_a", "face": i}
    for j, (pl, _) in enumerate(hb.faces):
        if all(dot(pl[:3], p) + pl[3] > 0 for p in A):
            return {"kind": "face_b", "face": j}
    return None


def contact_reason(status, cert):
    if status == "separated":
        src = {"face_a": "a face of A", "face_b": "a face of B",
               "edges": "an edge of A and an edge of B"}[cert["origin"][0]]
        return f"a plane parallel to {src} separates them strictly"
    if status == "touching":
        k = cert["kind"]
        return (f"they share {TOUCH_WORDS[k]} (touching kind {k}) and a plane separates them "
                "weakly")
    if status == "overlap":
        return "a point lies strictly inside both"
    return "a grain has fewer than 4 affinely independent vertices"


class ContactFile(File):
    def __init__(self, name):
        super().__init__(name)
        self.nk = 0

    def contact(self, cid, a, b, note, want=None, kind=None, k_n=True, hint=None):
        a, b = [list(p) for p in a], [list(p) for p in b]
        status, cert = contact_classify(a, b)
        assert want is None or status == want, (cid, status, want)
        assert kind is None or cert.get("kind") == kind, (cid, cert.get("kind"), kind)
        case = {"id": cid, "op": "contact",
                "note": f"{note}; {contact_reason(status, cert)}; expect: {status}",
                "a": {"vertices": emit_all(a)}, "b": {"vertices": emit_all(b)}}
        if k_n:
            if self.nk % 2 == 0:
                case["k_n"] = K_N[(self.nk // 2) % len(K_N)]
            self.nk += 1
        if hint is not None:
            assert valid_hint(hint, canonical_hull(a), canonical_hull(b)), (cid, hint)
            case["hint"] = hint
        self.add(case)
        return status, cert


def ellipsoid_points(rng, n, on=0.6):
    """n f64 points on or just inside a random axis-aligned ellipsoid (semi-axes 0.5..1.5)."""
    ax = [rng.uniform(0.5, 1.5) for _ in range(3)]
    out = []
    for _ in range(n):
        d = rand_dir(rng)
        r = 1.0 if rng.random() < on else rng.uniform(0.85, 1.0)
        out.append([d[k] * ax[k] * r for k in range(3)])
    return out


def make_grain(rng, n, rep, q, scale=1):
    """A random grain centred near the origin. rep: 'rat' (coordinates rounded to k/1000, then
    rotated exactly: "p/q" strings), 'f64' (rotated exactly, then rounded to f64), 'dyadic'
    (rounded to k/1024, not rotated: exact f64 numbers)."""
    base = ellipsoid_points(rng, n)
    if rep == "rat":
        return xform([[Fr(round(c * 1000), 1000) for c in p] for p in base], q, s=scale)
    if rep == "f64":
        return to_f64(xform(base, q, s=scale))
    assert rep == "dyadic"
    return to_f64(xform([[Fr(round(c * 1024), 1024) for c in p] for p in base], s=scale))


REP_TEXT = {"rat": "rational k/1000 rotated exactly by q={q}",
            "f64": "rotated exactly by q={q}, rounded to f64",
            "dyadic": "dyadic k/1024, exact f64"}
REP_WORD = {"rat": "rational", "f64": "f64", "dyadic": "dyadic f64"}


def rand_dir_int(rng):
    while True:
        d = [rng.randint(-3, 3) for _ in range(3)]
        if any(d):
            return d


def fmt(v):
    """Note text for a number or a list of numbers (Fractions as p/q)."""
    if isinstance(v, (list, tuple)):
        return "(" + ",".join(fmt(x) for x in v) + ")"
    return str(v) if isinstance(v, (Fr, int)) else repr(v)


def lam_text(lam, d):
    if lam == 0:
        return "B centred at A's vertex average"
    s = str(lam)
    e = abs(lam - 1)
    k = len(str(e.denominator)) - 1
    if e and e.numerator == 1 and k >= 4 and e.denominator == 10 ** k:
        s = f"1{'-' if lam < 1 else '+'}1e-{k}"
    return f"B moved along d={fmt(d)} by {s} times the exact touching distance"


def rand_series(f, prefix, counter, rng, nA, nB, repA, repB, lams, qa, qb, scaleB=1, offset=None,
                hint_every=0, extra=""):
    A = make_grain(rng, nA, repA, qa)
    if offset is not None:
        A = shift(A, offset)
        if repA != "rat":
            A = to_f64(A)
    Bs = make_grain(rng, nB, repB, qb, scale=scaleB)
    cA = vertex_average(A)
    B0 = shift(Bs, cA)
    d = rand_dir_int(rng)
    hrng = Random(rng.getrandbits(32))  # hints draw from their own stream: they never move grains
    ha, hb = canonical_hull(A), canonical_hull(B0)
    tstar = Pair(ha, hb).touch_distance(d)
    assert tstar > 0
    desc = (f"random grains{extra}: A {nA} points near an ellipsoid ("
            f"{REP_TEXT[repA].format(q=qa)}{', offset ' + fmt(offset) if offset else ''}), "
            f"B {nB} points ({REP_TEXT[repB].format(q=qb)}"
            f"{', scaled by ' + str(scaleB) if scaleB != 1 else ''})")
    out = []
    for lam in lams:
        lam = Fr(lam)
        B = shift(B0, [lam * tstar * c for c in d])
        rounded = repB != "rat"
        if rounded:
            B = to_f64(B)
        hint = None
        if hint_every and lam == 2 and counter[0] % (4 * hint_every) < hint_every:
            hint = separating_hint(A, B)
        elif hint_every and counter[0] % hint_every == hint_every // 2:
            hb_ = canonical_hull(B)
            kinds = ["face_a", "face_b", "edges"]
            k = kinds[(counter[0] // hint_every) % 3]
            if k == "face_a":
                hint = {"kind": k, "face": hrng.randrange(len(ha.faces))}
            elif k == "face_b":
                hint = {"kind": k, "face": hrng.randrange(len(hb_.faces))}
            else:
                while True:
                    ea, eb = hrng.choice(ha.edges), hrng.choice(hb_.edges)
                    hint = {"kind": k, "edge_a": list(ea), "edge_b": list(eb)}
                    if valid_hint(hint, ha, hb_):
                        break
        cid = f"{prefix}-{counter[0]:03d}"
        counter[0] += 1
        note = f"{desc}; {lam_text(lam, d)}"
        if rounded and lam:
            note += " (then rounded to f64: status decided on the rounded values)"
        out.append(f.contact(cid, A, B, note, hint=hint))
    return out


def roof(axis, c=(0, 0, 0), h=1):
    """Square prism of half-length h along `axis` (0 = x, 1 = y) with the diamond section
    |u| + |z| <= 1: a cube turned 45 degrees, with a top and a bottom edge along `axis`."""
    pts = []
    for s in (-h, h):
        for u, z in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            p = [0, 0, z]
            p[axis] = s
            p[1 - axis] = u
            pts.append(p)
    return shift(pts, c)


def gen_contact():
    f = ContactFile("contact")
    Q = Fr
    cube = box_corners([0, 0, 0], [1, 1, 1])
    tet = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    octa = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]]
    ring8 = [(Q(3, 5), Q(4, 5)), (Q(4, 5), Q(3, 5)), (Q(4, 5), Q(-3, 5)), (Q(3, 5), Q(-4, 5)),
             (Q(-3, 5), Q(-4, 5)), (Q(-4, 5), Q(-3, 5)), (Q(-4, 5), Q(3, 5)), (Q(-3, 5), Q(4, 5))]
    prism8 = [[x, y, z] for x, y in ring8 for z in (0, 1)]

    f.contact("contact-cube-corner", cube,
              [[0.9, 0.9, 0.9], [2, 0.9, 0.9], [0.9, 2, 0.9], [0.9, 0.9, 2]],
              "README example: unit cube and an f64 tetrahedron over its corner (1,1,1)",
              want="overlap", hint={"kind": "face_a", "face": 2})

    # ---- coplanar faces in contact (flush sides), overlapping
    flush = [
        ("slide-x", box_corners([Q(1, 2), 0, 0], [Q(3, 2), 1, 1]),
         "B = A moved by 1/2 along x: four pairs of coplanar faces (y = 0, y = 1, z = 0, z = 1)"),
        ("slide-xy", box_corners([Q(1, 2), Q(1, 2), 0], [Q(3, 2), Q(3, 2), 1]),
         "B = A moved by (1/2,1/2,0): the faces z = 0 and z = 1 are coplanar"),
        ("narrow", box_corners([Q(1, 2), Q(1, 4), 0], [Q(3, 2), Q(3, 4), 1]),
         "B = [1/2,3/2]x[1/4,3/4]x[0,1]: flush top and bottom"),
        ("corner-flush-bottom", box_corners([Q(1, 2), Q(1, 2), 0], [Q(3, 2), Q(3, 2), Q(1, 2)]),
         "B = [1/2,3/2]^2 x [0,1/2]: flush bottom only"),
        ("plate-through", box_corners([Q(-1, 2), Q(1, 4), Q(1, 4)], [Q(3, 2), Q(3, 4), 1]),
         "B = a plate [-1/2,3/2]x[1/4,3/4]x[1/4,1] sticking out on both sides, flush top"),
    ]
    for name, B, note in flush:
        f.contact(f"contact-flush-box-{name}", cube, B, f"unit cube A; {note}", want="overlap")
    for i, q in enumerate([(1, 2, 3, 4), (2, -1, 0, 3), (1, 1, 1, 1)]):
        t = [Q(1, 3), Q(-2, 7), Q(5, 4)]
        for name, B, note in flush[:2]:
            f.contact(f"contact-flush-box-{name}-rot-{i:03d}", xform(cube, q, t=t),
                      xform(B, q, t=t),
                      f"flush-box-{name} rotated exactly by q={q} and moved by {fmt(t)}",
                      want="overlap", hint={"kind": "face_b", "face": 1} if i == 0 else None)
    f.contact("contact-flush-box-f64-decimals", box_corners([0, 0, 0], [0.3, 0.7, 0.1]),
              box_corners([0.1, 0, 0], [0.4, 0.7, 0.1]),
              "f64 boxes [0,0.3]x[0,0.7]x[0,0.1] and [0.1,0.4]x[0,0.7]x[0,0.1]: the same f64 "
              "values 0.7 and 0.1 make four face pairs exactly coplanar", want="overlap")
    f.contact("contact-flush-tetra-slide", tet, shift(tet, [Q(1, 4), Q(-1, 4), 0]),
              "corner tetrahedron and its copy moved by (1/4,-1/4,0): z = 0 and x+y+z = 1 are "
              "coplanar", want="overlap")
    f.contact("contact-flush-prism8-rotated", prism8, xform(prism8, (2, 0, 0, 1)),
              "octagonal prism (rational points on the unit circle, z in [0,1]) and its copy "
              "rotated about z by the rational rotation cos = 3/5: top and bottom coplanar",
              want="overlap")
    rng = Random(6001)
    for i, rep in enumerate(["rat", "dyadic", "rat"]):
        A = make_grain(rng, [16, 20, 24][i], rep, QUATS[i])
        h = canonical_hull(A)
        j = rng.randrange(len(h.faces))
        lp = h.faces[j][1]
        v = [(h.verts[lp[1]][k] - h.verts[lp[0]][k]) / 4 for k in range(3)]
        B = shift(A, v)
        if rep == "dyadic":
            B = to_f64(B)
        f.contact(f"contact-flush-rand-{i:03d}", A, B,
                  f"random grain ({REP_TEXT[rep].format(q=QUATS[i])}) and its copy moved by a "
                  f"quarter of an edge of its face {j}: that face plane is shared, same "
                  "orientation", want="overlap")

    # ---- identical grains
    same = [("cube", cube, "unit cube"), ("tetra", tet, "corner tetrahedron"),
            ("prism8", prism8, "rational octagonal prism"),
            ("cube-rot", xform(cube, (1, 2, 3, 4), t=[Q(1, 2)] * 3),
             "unit cube rotated exactly by q=(1,2,3,4)")]
    rng = Random(6002)
    for n, rep in ((18, "rat"), (22, "f64"), (14, "dyadic"), (40, "rat")):
        same.append((f"rand-{rep}-n{n}", make_grain(rng, n, rep, QUATS[n % len(QUATS)]),
                     f"random grain, {n} points ({REP_TEXT[rep].format(q=QUATS[n % len(QUATS)])})"))
    for name, A, note in same:
        f.contact(f"contact-same-{name}", A, [list(p) for p in A], f"A = B: {note}",
                  want="overlap", hint={"kind": "face_a", "face": 0} if name == "cube" else None)
    B = [["1/1", 1.0, "2/2"], [0, 0, 1.0], [1, "0/3", 0], ["1", 1, 0], [0.0, 1, 1], [0, "-0", 0],
         [1, 0, "4/4"], [0, 1, 0]]
    f.contact("contact-same-cube-respelled", cube, B,
              "A = B = unit cube, B's corners in another order and spelled differently "
              "(\"2/2\", 1.0, \"-0\", ...)", want="overlap")
    B = cube + [[Q(1, 2)] * 3, [Q(1, 2), 0, 0], [1, Q(1, 3), 1], [Q(1, 4), Q(1, 2), 1]] + cube
    f.contact("contact-same-cube-extra-points", cube, B,
              "A = unit cube, B = its corners twice plus its centre and points on an edge and a "
              "face: the same hull", want="overlap")
    f.contact("contact-same-prism8-rot90", prism8, xform(prism8, (1, 0, 0, 1)),
              "octagonal prism and its exact 90-degree rotation about z: the same vertex set",
              want="overlap")

    # ---- one inside the other
    big = box_corners([0, 0, 0], [3, 3, 3])
    f.contact("contact-inside-cube-in-cube", big, box_corners([1, 1, 1], [2, 2, 2]),
              "B = [1,2]^3 strictly inside A = [0,3]^3", want="overlap")
    f.contact("contact-inside-cube-in-cube-reversed", box_corners([1, 1, 1], [2, 2, 2]), big,
              "A = [1,2]^3 strictly inside B = [0,3]^3", want="overlap")
    rng = Random(6003)
    for i, (n, m, rep) in enumerate([(20, 12, "rat"), (24, 16, "f64"), (16, 4, "rat"),
                                     (30, 18, "dyadic")]):
        A = make_grain(rng, n, rep, QUATS[i + 3])
        c = vertex_average(A)
        Bs = make_grain(rng, m, "rat", QUATS[i + 5], scale=Q(1, 5))
        B = shift(Bs, c)
        if rep != "rat":
            B = to_f64(B)
        assert all_inside(B, A, strict=True)
        f.contact(f"contact-inside-rand-{i:03d}", A, B,
                  f"random grain A ({n} points, {REP_WORD[rep]}) with a random grain B ({m} "
                  "points) scaled by 1/5 at A's vertex average, strictly inside A", want="overlap")
    A = make_grain(rng, 20, "dyadic", None)
    B = [[c * 0.5 for c in p] for p in A]
    assert all_inside(B, A, strict=True)
    f.contact("contact-inside-rand-half-f64", A, B,
              "dyadic random grain A and B = A * 0.5 (exact in f64) about the origin, which is "
              "inside A: B strictly inside A", want="overlap")
    # inside, touching the boundary
    f.contact("contact-inside-touch-face", cube, box_corners([Q(1, 4), Q(1, 4), Q(1, 2)],
                                                            [Q(3, 4), Q(3, 4), 1]),
              "B = [1/4,3/4]^2 x [1/2,1] inside the unit cube, its top face on A's top face",
              want="overlap")
    B = xform(octa, s=Q(1, 4), t=[Q(1, 2), Q(1, 2), Q(3, 4)])
    f.contact("contact-inside-touch-vertex", cube, B,
              "octahedron of radius 1/4 at (1/2,1/2,3/4) inside the unit cube, its top vertex on "
              "the face z = 1", want="overlap")
    f.contact("contact-inside-touch-edge", cube,
              [[0, 0, Q(1, 4)], [0, 0, Q(3, 4)], [Q(1, 2), Q(1, 4), Q(1, 2)],
               [Q(1, 4), Q(1, 2), Q(1, 2)]],
              "tetrahedron inside the unit cube with one edge on the cube's edge x = y = 0",
              want="overlap")
    f.contact("contact-inside-touch-corner", cube, xform(tet, s=Q(1, 2)),
              "corner tetrahedron of size 1/2 in the unit cube's corner: three faces flush",
              want="overlap", hint={"kind": "edges", "edge_a": [0, 1], "edge_b": [0, 2]})
    f.contact("contact-inside-touch-tetra-scaled", tet,
              xform(tet, s=Q(1, 2), t=[Q(1, 4), Q(1, 4), 0]),
              "corner tetrahedron A and B = A/2 + (1/4,1/4,0) inside it: the faces z = 0 and "
              "x+y+z = 1 are flush", want="overlap")
    for i, rep in enumerate(["rat", "rat", "dyadic"]):
        A = make_grain(rng, [18, 22, 14][i], rep, QUATS[i + 6])
        h = canonical_hull(A)
        v = h.verts[rng.randrange(len(h.verts))]
        B = [[v[k] + (xpt(p)[k] - v[k]) / 2 for k in range(3)] for p in A]
        if rep == "dyadic":
            B = to_f64(B)
        assert all_inside(B, A, strict=False)
        f.contact(f"contact-inside-touch-homothety-{i:03d}", A, B,
                  f"random grain A ({REP_WORD[rep]}) and B = A shrunk by 1/2 towards one of its "
                  "vertices: B inside A, the faces at that vertex flush", want="overlap")
    k = 0
    while k < 2:
        A = make_grain(rng, 20, "rat", QUATS[k + 1])
        h = canonical_hull(A)
        c = vertex_average(A)
        Bs = make_grain(rng, 12, "rat", QUATS[k + 2], scale=Q(1, 4))
        pl = h.faces[rng.randrange(len(h.faces))][0]
        n = [Q(x) for x in pl[:3]]
        B = shift(Bs, c)
        hb = max(dot(n, p) for p in B)
        B = shift(B, [(-pl[3] - hb) / dot(n, n) * x for x in n])
        if not all_inside(B, A, strict=False):
            continue
        f.contact(f"contact-inside-touch-point-{k:03d}", A, B,
                  "random rational grain A and a small grain B inside it, moved along a face "
                  "normal of A until its extreme vertex lies on that face", want="overlap")
        k += 1

    # ---- edge crossing edge (diamond prisms = cubes turned 45 degrees)
    A = roof(0)
    for name, dz, want, kind in [("touch", 0, "touching", "vertex"),
                                 ("overlap-1e-1", Q(-1, 10), "overlap", None),
                                 ("overlap-1e-3", Q(-1, 1000), "overlap", None),
                                 ("overlap-1e-9", Q(-1, 10 ** 9), "overlap", None),
                                 ("sep-1e-1", Q(1, 10), "separated", None),
                                 ("sep-1e-9", Q(1, 10 ** 9), "separated", None)]:
        f.contact(f"contact-edge-cross-{name}", A, roof(1, (0, 0, 2 + dz)),
                  f"two cubes turned 45 degrees (diamond prisms): A's top edge along x at z = 1, "
                  f"B's bottom edge along y at z = 1{'+' if dz >= 0 else ''}{dz}: the edges "
                  "cross", want=want, kind=kind,
                  hint={"kind": "edges", "edge_a": [2, 6], "edge_b": [2, 4]}
                  if name in ("sep-1e-1", "touch") else None)
    up, dn = math.nextafter(1.0, 2.0), math.nextafter(1.0, 0.0)
    for name, z, want in [("touch", 1.0, "touching"), ("sep-ulp", up, "separated"),
                          ("overlap-ulp", dn, "overlap"),
                          ("overlap-1e-5", 1 - 1e-5, "overlap")]:
        B = to_f64(roof(1, (0, 0, 2)))
        B = [[p[0], p[1], z if p[2] == 1.0 else p[2] - 1.0 + z] for p in B]
        f.contact(f"contact-edge-cross-f64-{name}", to_f64(A), B,
                  f"diamond prisms as f64: B's bottom edge at z = {z!r} (its other z values "
                  "shifted by the same f64 sums)", want=want)
    for i, q in enumerate([(2, 0, 0, 1), (3, 0, 0, 1), (1, 0, 0, 2)]):
        for name, dz, want in [("touch", 0, "touching"), ("overlap", Q(-1, 100), "overlap"),
                               ("sep", Q(1, 100), "separated")]:
            f.contact(f"contact-edge-cross-skew-{i:03d}-{name}", A,
                      xform(roof(1, (0, 0, 1)), q, t=(0, 0, 1 + dz)),
                      f"diamond prisms, B turned about z by the rational rotation q={q}: skew "
                      f"crossing edges, B lowered/raised by {dz}", want=want)
    # real 45-degree rotations in f64 (sqrt(1/2)), B placed at the exact touching height
    r = math.sqrt(0.5)
    half = box_corners([-0.5] * 3, [0.5] * 3)
    A45 = [[x, r * (y - z), r * (y + z)] for x, y, z in half]
    B45 = [[r * (x - z), y, r * (x + z)] for x, y, z in half]
    tz = Pair(canonical_hull(A45), canonical_hull(B45)).touch_distance([0, 0, 1])
    for name, dz, want in [("touch", 0, "touching"), ("overlap", Q(-1, 10 ** 6), "overlap"),
                           ("sep", Q(1, 10 ** 6), "separated")]:
        f.contact(f"contact-edge-cross-rot45-f64-{name}", A45,
                  shift(B45, [0, 0, tz + dz]),
                  "unit cubes rotated 45 degrees about x (A) and about y (B) with f64 sqrt(1/2): "
                  "B raised by the exact touching distance"
                  + (f" {'plus' if dz > 0 else 'minus'} {abs(dz)}" if dz else "")
                  + " (\"p/q\" strings)", want=want)
    f.contact("contact-edge-cross-rot45-f64-rounded", A45, to_f64(shift(B45, [0, 0, tz])),
              "as contact-edge-cross-rot45-f64-touch with B's coordinates rounded to f64: status "
              "decided on the rounded values")

    # ---- vertex on face
    apex = [[Q(1, 3), Q(1, 4), 0], [-1, -1, 1], [2, -1, 1], [Q(1, 3), 2, 1]]
    for name, dz, want in [("touch", 0, "touching"), ("overlap-1e-3", Q(-1, 1000), "overlap"),
                           ("sep-1e-12", Q(1, 10 ** 12), "separated")]:
        f.contact(f"contact-vertex-face-tetra-{name}", cube, shift(apex, [0, 0, 1 + dz]),
                  f"tetrahedron with its apex at (1/3,1/4,1{'+' if dz >= 0 else ''}{dz}) below the "
                  "rest, over the unit cube's top face", want=want,
                  kind="vertex" if want == "touching" else None,
                  hint={"kind": "face_a", "face": 3} if name == "touch" else None)
    for name, z, want in [("touch", 1.0, "touching"), ("overlap-ulp", dn, "overlap"),
                          ("sep-ulp", up, "separated")]:
        B = [[0.1, 0.3, z], [-1.0, -1.0, 2.0], [2.0, -1.0, 2.0], [0.1, 2.0, 2.0]]
        f.contact(f"contact-vertex-face-f64-{name}", to_f64(cube), B,
                  f"f64 tetrahedron with its apex at (0.1,0.3,{z!r}) over the unit cube's top face",
                  want=want)
    R = (1, 2, 3, 4)
    f.contact("contact-vertex-face-octa-rotated", xform(cube, R),
              xform(xform(octa, s=Q(1, 2), t=[Q(1, 2), Q(1, 3), Q(3, 2)]), R),
              "unit cube and an octahedron of radius 1/2 whose bottom vertex is at (1/2,1/3,1), "
              "both rotated exactly by q=(1,2,3,4)", want="touching", kind="vertex")
    rng = Random(6004)
    for i, (n, m, rep) in enumerate([(16, 14, "rat"), (20, 18, "rat"), (24, 12, "dyadic"),
                                     (14, 22, "rat")]):
        A = make_grain(rng, n, rep, QUATS[i])
        h = canonical_hull(A)
        while True:
            Bs = make_grain(rng, m, "rat", QUATS[i + 4])
            pl, lp = h.faces[rng.randrange(len(h.faces))]
            nv = [Q(x, max(abs(y) for y in pl[:3])) for x in pl[:3]]
            vals = [dot(nv, p) for p in Bs]
            if vals.count(min(vals)) == 1:
                break
        v = Bs[vals.index(min(vals))]
        c = [sum(h.verts[j][k] for j in lp) / len(lp) for k in range(3)]
        for name, eps, want in [("touch", 0, "touching"), ("overlap", Q(-1, 10 ** 4), "overlap"),
                                ("sep", Q(1, 10 ** 9), "separated")]:
            B = shift(Bs, [c[k] - v[k] + eps * nv[k] for k in range(3)])
            f.contact(f"contact-vertex-face-rand-{i:03d}-{name}", A, B,
                      f"random grains (A: {n} points, {REP_TEXT[rep].format(q=QUATS[i])}; B: {m} "
                      f"points, {REP_TEXT['rat'].format(q=QUATS[i + 4])}): B's unique extreme "
                      "vertex against a face normal of A placed at that face's corner average"
                      + (f", then moved by {eps} times that normal scaled to max-norm 1"
                         if eps else ""),
                      want=want, kind="vertex" if want == "touching" else None)

    # ---- touching along a face
    tf = [("stacked", cube, box_corners([0, 0, 1], [1, 1, 2]),
           "B = A moved up by 1: the full top face"),
          ("stacked-offset", cube, box_corners([Q(1, 2), Q(1, 3), 1], [Q(3, 2), Q(4, 3), 2]),
           "B = [1/2,3/2]x[1/3,4/3]x[1,2] on the unit cube"),
          ("small-on-big", cube, box_corners([Q(1, 4), Q(1, 4), 1], [Q(1, 2), Q(1, 2), Q(5, 4)]),
           "a small box standing inside the top face"),
          ("big-under-small", cube, box_corners([-2, -2, -1], [3, 3, 0]),
           "the unit cube standing on a large slab"),
          ("prism8-on-box", box_corners([-1, -1, -1], [1, 1, 0]), prism8,
           "octagonal prism standing on a box: the contact polygon is the octagon"),
          ("tetra-reflected", tet, reflect(tet, [1, 1, 1, -1]),
           "corner tetrahedron and its mirror image in the plane x+y+z = 1: the common triangle")]
    for name, A, B, note in tf:
        f.contact(f"contact-touch-face-{name}", A, B, note, want="touching", kind="face")
    for i, q in enumerate([(1, 2, 3, 4), (3, 1, -2, 1), (2, 3, -1, 1)]):
        _, A, B, note = tf[i]
        t = [Q(7, 3), Q(-1, 9), Q(2, 5)]
        f.contact(f"contact-touch-face-rot-{i:03d}", xform(A, q, t=t), xform(B, q, t=t),
                  f"touch-face-{tf[i][0]} rotated exactly by q={q} and moved by {fmt(t)}",
                  want="touching", kind="face",
                  hint={"kind": "face_a", "face": 5} if i == 0 else None)
    f.contact("contact-touch-face-stacked-f64", box_corners([0, 0, 0], [0.1, 0.1, 0.1]),
              box_corners([0, 0, 0.1], [0.1, 0.1, 0.3]),
              "f64 boxes stacked at the f64 value 0.1", want="touching", kind="face")
    f.contact("contact-touch-face-stacked-1e3",
              box_corners([1000, 1000, 1000], [1001.5, 1001, 1000.25]),
              box_corners([1000.5, 1000.5, 1000.25], [1002, 1001.5, 1001]),
              "dyadic boxes near 1e3 stacked at z = 1000.25", want="touching", kind="face")
    rng = Random(6005)
    for i, (n, rep) in enumerate([(16, "rat"), (22, "rat"), (12, "rat")]):
        A = make_grain(rng, n, rep, QUATS[i + 2])
        h = canonical_hull(A)
        pl = h.faces[rng.randrange(len(h.faces))][0]
        f.contact(f"contact-touch-face-rand-mirror-{i:03d}", A, reflect(A, pl),
                  f"random rational grain ({n} points) and its exact mirror image in one of its "
                  "face planes", want="touching", kind="face")

    # ---- touching along an edge
    te = [("boxes", cube, box_corners([1, 1, 0], [2, 2, 1]),
           "B = [1,2]x[1,2]x[0,1]: the edge x = y = 1"),
          ("boxes-partial", cube, box_corners([1, 1, Q(1, 2)], [2, 2, Q(3, 2)]),
           "B = [1,2]x[1,2]x[1/2,3/2]: half of the edge x = y = 1"),
          ("prism-on-face", cube, [[x, y, z] for x in (Q(1, 4), Q(3, 4))
                                   for y, z in ((Q(1, 2), 1), (0, 2), (1, 2))],
           "triangular prism lying on the unit cube's top face along the segment y = 1/2"),
          ("roof-on-slab", box_corners([-2, -2, -1], [2, 2, 0]), roof(0, (0, 0, 1)),
           "a diamond prism (cube turned 45 degrees) lying on a slab with its bottom edge"),
          ("collinear-edges", cube, roof(0, (0, 2, 1)),
           "a diamond prism whose edge (x in [-1,1], y = 1, z = 1) contains the cube's edge")]
    for name, A, B, note in te:
        f.contact(f"contact-touch-edge-{name}", A, B, note, want="touching", kind="edge",
                  hint={"kind": "face_b", "face": 0} if name == "boxes" else None)
    for i, q in enumerate([(1, 2, 3, 4), (5, 1, 2, -3)]):
        _, A, B, note = te[i]
        f.contact(f"contact-touch-edge-rot-{i:03d}", xform(A, q), xform(B, q),
                  f"touch-edge-{te[i][0]} rotated exactly by q={q}", want="touching", kind="edge")

    # ---- touching at a vertex
    tv = [("cubes", cube, box_corners([1, 1, 1], [2, 2, 2]), "B = [1,2]^3: the corner (1,1,1)"),
          ("tetra-cube", cube, [[0, 0, 0], [-1, 0, 0], [0, -1, 0], [0, 0, -1]],
           "the tetrahedron conv(0, -e1, -e2, -e3) at the unit cube's corner 0"),
          ("octa-tips", octa, shift(octa, [0, 0, 2]), "two octahedra tip to tip along z"),
          ("vertex-on-edge", cube, [[Q(1, 2), 1, 1], [0, 2, 2], [1, 2, 2], [Q(1, 2), Q(3, 2), 3]],
           "a tetrahedron's vertex at the midpoint of the cube's edge y = z = 1"),
          ("f64-corner", box_corners([0, 0, 0], [0.1, 0.1, 0.1]),
           box_corners([0.1, 0.1, 0.1], [0.3, 0.3, 0.3]),
           "f64 boxes meeting at the corner (0.1,0.1,0.1)")]
    for name, A, B, note in tv:
        f.contact(f"contact-touch-vertex-{name}", A, B, note, want="touching", kind="vertex")
    for i, q in enumerate([(1, 2, 3, 4), (2, -1, 0, 3)]):
        _, A, B, note = tv[i]
        f.contact(f"contact-touch-vertex-rot-{i:03d}", xform(A, q), xform(B, q),
                  f"touch-vertex-{tv[i][0]} rotated exactly by q={q}", want="touching",
                  kind="vertex")

    # ---- one ulp
    for name, lo, want in [("sep", up, "separated"), ("overlap", dn, "overlap"),
                           ("touch", 1.0, "touching")]:
        f.contact(f"contact-ulp-{name}-x", box_corners([0.0, 0.0, 0.0], [1.0, 1.0, 1.0]),
                  box_corners([lo, 0.0, 0.0], [2.0, 1.0, 1.0]),
                  f"unit cube and B with min x = {lo!r} (A's max x is 1.0)", want=want)
    for name, lo, want in [("sep", up, "separated"), ("overlap", dn, "overlap")]:
        f.contact(f"contact-ulp-{name}-corner", box_corners([0.0, 0.0, 0.0], [1.0, 1.0, 1.0]),
                  box_corners([lo, lo, lo], [2.0, 2.0, 2.0]),
                  f"unit cube and B = [{lo!r}, 2]^3 at its corner", want=want)
    for name, lo, want in [("sep", math.nextafter(1000.0, 2000.0), "separated"),
                           ("overlap", math.nextafter(1000.0, 0.0), "overlap")]:
        f.contact(f"contact-ulp-{name}-1e3", box_corners([999, 999, 999], [1000, 1000, 1000]),
                  box_corners([lo, 999.5, 999.5], [1001, 1000.5, 1000.5]),
                  f"boxes near 1e3: A's max x = 1000, B's min x = {lo!r} (one ulp of 1000 is "
                  "2^-43)",
                  want=want)
    for name, z, want in [("sep", math.nextafter(0.5, 1.0), "separated"),
                          ("overlap", math.nextafter(0.5, 0.0), "overlap")]:
        f.contact(f"contact-ulp-{name}-tetra-face", tet,
                  [[0.25, 0.25, z], [0.5, 0.5, 2.0], [2.0, 0.0, 1.0], [0.0, 2.0, 1.0]],
                  f"corner tetrahedron and a tetrahedron whose apex (0.25,0.25,{z!r}) is one ulp "
                  "off the slanted face x+y+z = 1", want=want)
    for name, z, want in [("sep", math.nextafter(1000.0, 2000.0), "separated"),
                          ("overlap", math.nextafter(1000.0, 0.0), "overlap")]:
        B = [[p[0], p[1], p[2] + 1001.0] for p in to_f64(roof(1))]
        B = [[p[0], p[1], z if p[2] == 1000.0 else p[2]] for p in B]
        f.contact(f"contact-ulp-{name}-edge-cross-1e3",
                  [[p[0], p[1], p[2] + 999.0] for p in to_f64(roof(0))], B,
                  f"diamond prisms near z = 1e3 with crossing edges, B's bottom edge at z = {z!r}",
                  want=want)

    # ---- overlaps of about 1e-15 of a grain's volume
    f.contact("contact-tiny-slab-1e-15", cube, shift(cube, [1 - Q(1, 10 ** 15), 0, 0]),
              "unit cubes overlapping in a slab of width 1e-15 (exact): V_I = 1e-15",
              want="overlap")
    f.contact("contact-tiny-corner-1e-5", cube, shift(cube, [1 - Q(1, 10 ** 5)] * 3),
              "unit cubes overlapping in a corner cube of side 1e-5: V_I = 1e-15", want="overlap")
    f.contact("contact-tiny-slab-f64", box_corners([0.0, 0.0, 0.0], [1.0, 1.0, 1.0]),
              box_corners([1 - 2.0 ** -50, 0.0, 0.0], [2.0, 1.0, 1.0]),
              "unit cube and B with min x = 1 - 2^-50 (f64): V_I = 2^-50", want="overlap")
    f.contact("contact-tiny-apex-1e-5", cube, shift(apex, [0, 0, 1 - Q(1, 10 ** 5)]),
              "tetrahedron apex 1e-5 deep in the unit cube's top face: a tiny tetrahedron",
              want="overlap")
    f.contact("contact-tiny-edge-cross-1e-5", roof(0), roof(1, (0, 0, 2 - Q(1, 10 ** 5))),
              "diamond prisms with crossing edges 1e-5 deep", want="overlap")
    f.contact("contact-tiny-slab-1e3", box_corners([1000, 0, 0], [1001, 1, 1]),
              box_corners([1001 - 1e-12, 0.25, 0.25], [1002, 0.75, 0.75]),
              "boxes at x = 1e3 overlapping by the f64 1001 - 1e-12 (about 1e-12)", want="overlap")

    # ---- far apart
    f.contact("contact-far-cubes-1e6", cube, shift(cube, [10 ** 6, 0, 0]),
              "unit cubes 1e6 apart along x", want="separated",
              hint={"kind": "face_a", "face": 5})
    f.contact("contact-far-cubes-diagonal", cube, shift(cube, [-1e6, 2e6, -3e6]),
              "unit cubes at (0,0,0) and (-1e6,2e6,-3e6)", want="separated")
    rng = Random(6006)
    A = make_grain(rng, 18, "rat", QUATS[0])
    f.contact("contact-far-rand-rational", A,
              shift(make_grain(rng, 20, "rat", QUATS[1]), [Q(10 ** 9, 7), Q(-10 ** 9, 3), 1]),
              "random rational grains about 5e8 apart", want="separated")
    f.contact("contact-far-rand-f64", make_grain(rng, 22, "f64", QUATS[2]),
              to_f64(shift(make_grain(rng, 16, "f64", QUATS[3]), [1e5, 1e5, -1e5])),
              "random f64 grains 1.7e5 apart", want="separated")
    f.contact("contact-far-tetra-tiny", tet, xform(tet, s=Q(1, 1000), t=[-1000, 0, 0]),
              "a tetrahedron of size 1e-3 at x = -1e3 from a unit one", want="separated")

    # ---- very different sizes (1e-3 against 1)
    for name, z0, want in [("touch", 1.0, "touching"), ("overlap", 0.9995, "overlap"),
                           ("sep", 1.000001, "separated"), ("inside", 0.5, "overlap")]:
        f.contact(f"contact-sizes-box-{name}", cube,
                  box_corners([0.5, 0.5, z0], [0.501, 0.501, z0 + 0.001]),
                  f"unit cube and a 1e-3 f64 box with its bottom at z = {z0!r}", want=want)
    f.contact("contact-sizes-tetra-corner", cube, xform(tet, s=Q(1, 1000), t=[1, 1, 1]),
              "a 1e-3 tetrahedron with its corner at the unit cube's corner (1,1,1)",
              want="touching", kind="vertex")
    f.contact("contact-sizes-tetra-corner-in", cube, xform(tet, s=Q(-1, 1000), t=[1, 1, 1]),
              "a 1e-3 tetrahedron in the unit cube's corner (1,1,1), three faces flush",
              want="overlap")

    # ---- large coordinates with small overlaps
    f.contact("contact-large-boxes-f64-1e-9", box_corners([1000, 1000, 1000], [1001, 1001, 1001]),
              box_corners([1001 - 1e-9, 1000.5, 1000.5], [1002, 1001.5, 1001.5]),
              "boxes at 1e3 overlapping by about 1e-9 (the f64 1001 - 1e-9)", want="overlap")
    f.contact("contact-large-boxes-rational-1e-9",
              box_corners([1000, 1000, 1000], [1001, 1001, 1001]),
              box_corners([1001 - Q(1, 10 ** 9), Q(2001, 2), Q(2001, 2)],
                          [1002, Q(2003, 2), Q(2003, 2)]),
              "boxes at 1e3 overlapping by exactly 1e-9", want="overlap")
    f.contact("contact-large-tetra-apex-1e-6", shift(cube, [1000, -1000, 1000]),
              shift(apex, [1000, -1000, 1001 - Q(1, 10 ** 6)]),
              "cube and tetrahedron at (1e3,-1e3,1e3), the apex 1e-6 deep", want="overlap")

    # ---- degenerate grains
    f.contact("contact-degen-flat-b", cube,
              [[0, 0, Q(1, 2)], [1, 0, Q(1, 2)], [0, 1, Q(1, 2)], [1, 1, Q(1, 2)]],
              "B is a flat square through the unit cube", want="degenerate", k_n=False)
    f.contact("contact-degen-segment-a", [[0, 0, 0], [1, 1, 1], [Q(1, 2), Q(1, 2), Q(1, 2)]], cube,
              "A is a segment", want="degenerate", k_n=False)
    f.contact("contact-degen-point-b", cube, [[Q(1, 2)] * 3] * 4,
              "B is one point listed 4 times", want="degenerate", k_n=False)

    # ---- random grain pairs
    rng = Random(6100)
    lams = [0, Fr(1, 4), Fr(1, 2), Fr(9, 10), Fr(99, 100), 1 - Fr(1, 10 ** 5), 1,
            1 + Fr(1, 10 ** 9), Fr(101, 100), 2]
    sizes = [(12, 12), (14, 18), (16, 20), (20, 16), (25, 25), (12, 22), (18, 14), (22, 24),
             (15, 13), (24, 19), (13, 25), (20, 20), (17, 21), (8, 12), (10, 16), (30, 26),
             (35, 30), (40, 40), (4, 4), (4, 24)]
    repc = [("rat", "rat"), ("f64", "f64"), ("rat", "f64"), ("f64", "rat"), ("dyadic", "rat"),
            ("rat", "dyadic")]
    counter = [0]
    for i, (nA, nB) in enumerate(sizes):
        ra, rb = repc[i % len(repc)]
        rand_series(f, "contact-rand", counter, rng, nA, nB, ra, rb, lams,
                    QUATS[i % len(QUATS)], QUATS[(i + 5) % len(QUATS)], hint_every=11)
    counter = [0]
    for i, (ra, rb) in enumerate([("f64", "f64"), ("rat", "rat"), ("f64", "rat")]):
        rand_series(f, "contact-large-rand", counter, rng, 16 + 2 * i, 14 + 3 * i, ra, rb,
                    [Fr(1, 2), Fr(99, 100), 1 - Fr(1, 10 ** 6), 1, 1 + Fr(1, 10 ** 6)],
                    QUATS[i], QUATS[i + 3], offset=[1000.25, -999.75, 1000.5] if ra == "f64" else
                    [Fr(10 ** 4, 3), Fr(-1000), Fr(2001, 2)], extra=" at coordinates about 1e3")
    counter = [0]
    for i, (ra, rb) in enumerate([("rat", "rat"), ("f64", "f64"), ("rat", "f64")]):
        rand_series(f, "contact-sizes-rand", counter, rng, 20, 12 + 4 * i, ra, rb,
                    [0, Fr(1, 2), 1 - Fr(1, 1000), 1, 1 + Fr(1, 1000)], QUATS[i + 1],
                    QUATS[i + 7], scaleB=Fr(1, 1000) if rb == "rat" else 1e-3,
                    extra=" of sizes 1 and 1e-3")
    counter = [0]
    rand_series(f, "contact-far-rand", counter, rng, 16, 18, "rat", "f64", [10 ** 3, 10 ** 6],
                QUATS[4], QUATS[8])
    return f


# ----------------------------------------------------------------------------------------------
# voronoi_cell: the box cut by the bisector half-spaces (exact, integer arithmetic)


def vor_planes(nuclei, index, box):
    """The cell's planes, scaled to integers: (list of (a, b, c, d) with a x + b y + c z + d <= 0 in
    coordinates multiplied by the common denominator D, and D). Box planes first, then one
    bisector per other nucleus (none for a nucleus equal to p_index)."""
    pts = [xpt(p) for p in nuclei] + [xpt(box[0]), xpt(box[1])]
    den = common_den(pts)
    ip = scale_int(pts, den)
    P, lo, hi = ip[:-2], ip[-2], ip[-1]
    pi = P[index]
    planes = []
    for k in range(3):
        e = [0, 0, 0]
        e[k] = -1
        planes.append(tuple(e) + (lo[k],))
        e = [0, 0, 0]
        e[k] = 1
        planes.append(tuple(e) + (-hi[k],))
    ni = _dot(pi, pi)
    for j, pj in enumerate(P):
        if j == index or pj == pi:
            continue
        planes.append((2 * (pj[0] - pi[0]), 2 * (pj[1] - pi[1]), 2 * (pj[2] - pi[2]),
                       -(_dot(pj, pj) - ni)))
    return planes, den


def vor_coincident(nuclei, index):
    pi = xpt(nuclei[index])
    return [j for j, p in enumerate(nuclei) if j != index and xpt(p) == pi]


def vor_vertices(planes):
    """All vertices of {x : a.x + d <= 0 for every plane} by brute force over plane triples
    (exact integers; the set is bounded since the box planes are included). Returns the sorted
    list of distinct vertices as integer-homogeneous Fraction triples (scaled coordinates)."""
    m = len(planes)
    out = set()
    for i in range(m):
        a = planes[i]
        for j in range(i + 1, m):
            b = planes[j]
            ab = cross(a[:3], b[:3])
            if not any(ab):
                continue
            for k in range(j + 1, m):
                c = planes[k]
                det = _dot(ab, c[:3])
                if det == 0:
                    continue
                # Cramer: x = -(d_a (b x c) + d_b (c x a) + d_c (a x b)) / det
                bc, ca = cross(b[:3], c[:3]), cross(c[:3], a[:3])
                N = [-(a[3] * bc[t] + b[3] * ca[t] + c[3] * ab[t]) for t in range(3)]
                if det < 0:
                    N, dd = [-x for x in N], -det
                else:
                    dd = det
                if all(_dot(p[:3], N) + p[3] * dd <= 0 for p in planes):
                    out.add((Fr(N[0], dd), Fr(N[1], dd), Fr(N[2], dd)))
    return sorted(out)


def hull_volume(h):
    """Exact volume of a canonical hull (fan triangles of each CCW face with the first vertex)."""
    r = h.verts[0]
    vol = Fr(0)
    for _, lp in h.faces:
        a = sub(h.verts[lp[0]], r)
        for s in range(1, len(lp) - 1):
            vol += dot(a, cross(sub(h.verts[lp[s]], r), sub(h.verts[lp[s + 1]], r)))
    return vol / 6


def vor_classify(nuclei, index, box):
    """Exact status of the cell by vertex enumeration: (status, volume or None, witness or None).
    ok: the average of the vertices, verified strictly inside every plane."""
    if vor_coincident(nuclei, index):
        return "error", None, None
    planes, den = vor_planes(nuclei, index, box)
    vs = vor_vertices(planes)
    if not vs:
        return "empty", None, None
    vs = [[c / den for c in v] for v in vs]
    if affine_rank(vs) < 3:
        return "degenerate", None, None
    h = canonical_hull(vs)
    assert h is not None and len(h.verts) == len(vs)
    w = [sum(v[t] for v in vs) / len(vs) for t in range(3)]
    assert vor_strict(nuclei, index, box, w)
    return "ok", hull_volume(h), w


def vor_strict(nuclei, index, box, x):
    """x strictly inside the box and strictly closer to p_index than to every other nucleus."""
    lo, hi = xpt(box[0]), xpt(box[1])
    if not all(lo[t] < x[t] < hi[t] for t in range(3)):
        return False
    pi = xpt(nuclei[index])
    di = dot(sub(x, pi), sub(x, pi))
    return all(dot(sub(x, xpt(p)), sub(x, xpt(p))) > di
               for j, p in enumerate(nuclei) if j != index)


def vor_inside_witness(nuclei, index, box):
    """For p_index in the closed box and distinct from all other nuclei the cell has positive
    volume (a ball around p_index lies in it): a witness p + t (c - p), c the box centre, t = 0 or
    2^-k, verified exactly. Returns None if p_index is outside the closed box or not distinct."""
    lo, hi = xpt(box[0]), xpt(box[1])
    p = xpt(nuclei[index])
    if vor_coincident(nuclei, index) or not all(lo[t] <= p[t] <= hi[t] for t in range(3)):
        return None
    c = [(lo[t] + hi[t]) / 2 for t in range(3)]
    t = Fr(0)
    while True:
        x = [p[k] + t * (c[k] - p[k]) for k in range(3)]
        if vor_strict(nuclei, index, box, x):
            return x
        t = Fr(1, 2) if t == 0 else t / 2
        assert t > Fr(1, 2 ** 200)


VOR_BRUTE_MAX = 64  # brute-force vertex enumeration only up to this many nuclei


def vor_expect(nuclei, index, box):
    """The status an exact engine must report, and how it is proven."""
    if vor_coincident(nuclei, index):
        return "error"
    if vor_inside_witness(nuclei, index, box) is not None:
        return "ok"
    assert len(nuclei) <= VOR_BRUTE_MAX
    return vor_classify(nuclei, index, box)[0]


class VorFile(File):
    def vor(self, cid, nuclei, index, box, note, want=None, tile=None):
        """Add one voronoi_cell case; want (optional) is the status stated by construction and
        must agree with vor_expect. tile = (set name, set size) for complete sets."""
        assert cid.startswith("voronoi-")
        lo, hi = xpt(box[0]), xpt(box[1])
        assert all(lo[t] < hi[t] for t in range(3)) and 0 <= index < len(nuclei)
        e = vor_expect(nuclei, index, box)
        if want is not None:
            assert want == e, (cid, want, e)
        if tile is not None:
            note = f"tile set {tile[0]} of {tile[1]}: {note}"
        self.add({"id": cid, "op": "voronoi_cell", "note": f"{note}; expect: {e}",
                  "nuclei": emit_all(nuclei), "index": index, "box": emit_all(box)},
                 cert={"tile": tile})


def vor_random(rng, n, lo, hi, rep, qmax=97):
    """n distinct random nuclei in the box [lo, hi] (f64 uniform, or rationals with q <= qmax)."""
    pts, seen = [], set()
    while len(pts) < n:
        if rep == "f64":
            p = [rng.uniform(float(lo[t]), float(hi[t])) for t in range(3)]
        else:
            p = [rand_frac(rng, lo[t], hi[t], qmax) for t in range(3)]
        key = tuple(xpt(p))
        if key in seen:
            continue
        seen.add(key)
        pts.append(p)
    return pts


def paper_nuclei(rng, lmin, size=5, max_reject=2000):
    """Paper section 2: the first nucleus at the centre of [0, size]^3, then random f64 nuclei
    accepted when their distance to every accepted nucleus exceeds lmin (exact test, with an f64
    prefilter far from the threshold), until max_reject consecutive rejections."""
    c = size / 2
    pts = [[c, c, c]]
    l2, l2f = lmin * lmin, float(lmin * lmin)
    cell = float(lmin)
    grid = {}

    def key(p):
        return tuple(int(p[t] // cell) for t in range(3))

    grid.setdefault(key(pts[0]), []).append(pts[0])
    rej = 0
    while rej < max_reject:
        p = [rng.uniform(0.0, float(size)) for _ in range(3)]
        k = key(p)
        ok = True
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for q in grid.get((k[0] + dx, k[1] + dy, k[2] + dz), ()):
                        d2 = (p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2 + (p[2] - q[2]) ** 2
                        if d2 < l2f - 1e-9 or (abs(d2 - l2f) <= 1e-9 and
                                               not dot(sub(xpt(p), xpt(q)),
                                                       sub(xpt(p), xpt(q))) > l2):
                            ok = False
                            break
                    if not ok:
                        break
                if not ok:
                    break
            if not ok:
                break
        if ok:
            pts.append(p)
            grid.setdefault(k, []).append(p)
            rej = 0
        else:
            rej += 1
    return pts


def gen_voronoi():
    f = VorFile("voronoi")
    Q = Fr
    unit = [[0, 0, 0], [1, 1, 1]]
    half = Q(1, 2)
    BOXA = [[0, 0, 0], [5, 5, 5]]
    BOXB = [[-1, 0, 0], [2, 1, 3]]

    # ---- single nucleus, two nuclei
    f.vor("voronoi-single-centre", [[half, half, half]], 0, unit,
          "a single nucleus: the cell is the box", want="ok")
    f.vor("voronoi-single-outside", [[3, -2, Q(7, 3)]], 0, unit,
          "a single nucleus outside the box: the cell is still the whole box", want="ok")
    f.vor("voronoi-single-f64", [[0.1, 0.7, 0.3]], 0, [[-1.5, 0.0, 0.25], [0.5, 1.0, 0.75]],
          "a single f64 nucleus in an f64 box", want="ok")
    f.vor("voronoi-two-half-0", [[Q(1, 4), half, half], [Q(3, 4), half, half]], 0, unit,
          "two nuclei: the bisector x = 1/2 halves the unit cube", want="ok")
    f.vor("voronoi-two-half-1", [[Q(1, 4), half, half], [Q(3, 4), half, half]], 1, unit,
          "two nuclei: the other half x >= 1/2", want="ok")
    f.vor("voronoi-two-diagonal", [[0, 0, 0], [1, 1, 1]], 0, unit,
          "two nuclei at opposite box corners: the bisector x + y + z = 3/2 through the centre",
          want="ok")
    f.vor("voronoi-two-oblique-f64", [[0.1, 0.2, 0.3], [0.9, 0.35, 0.6]], 1, unit,
          "two f64 nuclei, oblique bisector", want="ok")

    # ---- nuclei outside the box: empty, degenerate (face, edge, vertex), thin slabs
    c = [half, half, half]
    f.vor("voronoi-out-miss-face", [[2, half, half], c], 0, unit,
          "nucleus (2,1/2,1/2) outside [0,1]^3, the other at the centre: the bisector x = 5/4 > 1 "
          "misses the box", want="empty")
    f.vor("voronoi-out-touch-face", [[Q(3, 2), half, half], c], 0, unit,
          "nucleus (3/2,1/2,1/2): the bisector is x = 1, the cell meets the box in its face x = 1",
          want="degenerate")
    f.vor("voronoi-out-touch-face-f64", [[1.5, 0.5, 0.5], [0.5, 0.5, 0.5]], 0,
          [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]],
          "as voronoi-out-touch-face with f64 numbers (all exact in binary)", want="degenerate")
    f.vor("voronoi-out-touch-edge", [[Q(3, 2), Q(3, 2), half], c], 0, unit,
          "nucleus (3/2,3/2,1/2): the bisector x + y = 2 touches the box along the edge x = y = 1",
          want="degenerate")
    f.vor("voronoi-out-touch-vertex", [[Q(3, 2), Q(3, 2), Q(3, 2)], c], 0, unit,
          "nucleus (3/2,3/2,3/2): the bisector x + y + z = 3 touches the box at the corner (1,1,1)",
          want="degenerate")
    f.vor("voronoi-out-miss-vertex", [[Q(3, 2) + Q(1, 10 ** 6)] * 3, c], 0, unit,
          "nucleus (3/2+1e-6)(1,1,1): the bisector passes just beyond the corner (1,1,1)",
          want="empty")
    f.vor("voronoi-out-slab", [[Q(6, 5), half, half], c], 0, unit,
          "nucleus (6/5,1/2,1/2): the bisector x = 17/20 leaves the slab 17/20 <= x <= 1",
          want="ok")
    up, dn = math.nextafter(1.5, 2.0), math.nextafter(1.5, 1.0)
    f.vor("voronoi-out-ulp-miss", [[up, 0.5, 0.5], [0.5, 0.5, 0.5]], 0,
          [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]],
          f"nucleus x = {up!r} (1.5 + 1 ulp): the bisector x = 1 + 2^-53 misses the box",
          want="empty")
    f.vor("voronoi-out-ulp-slab", [[dn, 0.5, 0.5], [0.5, 0.5, 0.5]], 0,
          [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]],
          f"nucleus x = {dn!r} (1.5 - 1 ulp): a slab of width 2^-54 at x = 1", want="ok")
    f.vor("voronoi-out-touch-face-partial",
          [[3, 1, 1], [1, 1, 1], [1, Q(1, 4), 1], [Q(3, 2), Q(7, 4), Q(1, 2)]], 0,
          [[0, 0, 0], [2, 2, 2]],
          "nucleus (3,1,1) outside [0,2]^3: its cell meets the face x = 2 in part of it "
          "(the bisector with (1,1,1) is x = 2)", want="degenerate")
    f.vor("voronoi-out-shadowed",
          [[-1, half, half], [Q(1, 4), Q(1, 4), half], [Q(1, 4), Q(3, 4), half],
           [Q(1, 10), half, Q(1, 10)], [Q(1, 10), half, Q(9, 10)]], 0, unit,
          "nucleus (-1,1/2,1/2) outside, the face x = 0 covered by four nearer nuclei: the cell "
          "misses the box", want="empty")
    f.vor("voronoi-out-corner-ok",
          [[-Q(1, 4)] * 3, [half, half, half], [1, 0, 0], [0, 1, 0], [0, 0, 1]], 0, unit,
          "nucleus (-1/4,-1/4,-1/4) outside near the corner (0,0,0): a small piece at that "
          "corner", want="ok")

    # ---- coincident nuclei
    f.vor("voronoi-coincident-error", [[half, half, half], [Q(1, 4), 0, 1], [half, half, half]],
          0, unit, "nuclei 0 and 2 coincide: the cell is undefined", want="error")
    f.vor("voronoi-coincident-spelling", [[0.5, 0.25, 0.75], [Q(1, 3), 1, 0], [half, Q(1, 4),
                                                                                Q(3, 4)]],
          2, unit, "nucleus 2 given as rationals equals nucleus 0 given as f64 (0.5, 0.25, 0.75 "
          "are exact in binary)", want="error")
    f.vor("voronoi-coincident-not-0.1", [[0.1, 0.5, 0.5], [Q(1, 10), half, half]], 1, unit,
          "0.1 (the f64) and 1/10 differ: two distinct nuclei 2^-55 apart, a cell of positive "
          "volume", want="ok")
    f.vor("voronoi-coincident-others", [[Q(1, 4), half, half], [Q(3, 4), half, half],
                                        [Q(3, 4), half, half]], 0, unit,
          "two other nuclei coincide (1 and 2), not with nucleus 0: no error", want="ok")
    f.vor("voronoi-coincident-outside-error", [[2, 2, 2], [half, half, half], [2, 2, 2]], 2, unit,
          "the nucleus outside the box coincides with nucleus 0: error before anything else",
          want="error")

    # ---- nuclei on the box boundary and at corners
    rng = Random(7001)
    base = []
    while len(base) < 8:  # distinct, strictly inside [1/10, 9/10]^3
        p = [Q(rng.randint(2, 18), 20) for _ in range(3)]
        if p not in base:
            base.append(p)
    for name, p in [("face", [0, Q(1, 3), Q(2, 3)]), ("edge", [1, Q(2, 5), 0]),
                    ("corner", [0, 0, 0]), ("corner-far", [1, 1, 1])]:
        f.vor(f"voronoi-boundary-{name}", [p] + base, 0, unit,
              f"the nucleus {emit_all(p)} on the box boundary ({name}), 8 random nuclei inside",
              want="ok")
    f.vor("voronoi-boundary-all-corners", box_corners([0, 0, 0], [1, 1, 1]), 5, unit,
          "eight nuclei at the box corners: the cell is the octant cube [1/2,1] x [0,1/2] x "
          "[1/2,1]", want="ok")
    f.vor("voronoi-boundary-corners-centre", box_corners([0, 0, 0], [1, 1, 1]) + [c], 8, unit,
          "eight nuclei at the box corners and one at the centre: the centre's cell, the "
          "octahedron |x-1/2|+|y-1/2|+|z-1/2| <= 3/4 cut by the box", want="ok")
    f.vor("voronoi-boundary-f64-corner", [[-1.0, 0.0, 0.0], [0.5, 0.5, 0.5], [1.5, 0.9, 2.5]], 0,
          [[-1.0, 0.0, 0.0], [2.0, 1.0, 3.0]], "f64 nucleus at the box corner (-1,0,0)",
          want="ok")

    # ---- lattices (exact ties: 8 co-spherical nuclei around each Voronoi vertex)
    cub3 = [[i, j, k] for i in range(3) for j in range(3) for k in range(3)]
    f.vor("voronoi-lattice-cubic3-centre", cub3, 13, [[-half] * 3, [Q(5, 2)] * 3],
          "3x3x3 cubic lattice, the centre's cell: the cube [1/2,3/2]^3, every vertex "
          "equidistant from 8 nuclei", want="ok")
    f.vor("voronoi-lattice-cubic3-corner-at-box-corner", cub3, 0, [[0, 0, 0], [2, 2, 2]],
          "3x3x3 cubic lattice in the box [0,2]^3: nucleus (0,0,0) at the box corner, cell "
          "[0,1/2]^3", want="ok")
    f.vor("voronoi-lattice-cubic3-edge-on-face", cub3, 4, [[0, 0, 0], [2, 2, 2]],
          "3x3x3 cubic lattice in [0,2]^3: nucleus (0,1,1) on the face x = 0", want="ok")
    f.vor("voronoi-lattice-cubic3-centre-tight", cub3, 13, [[half] * 3, [Q(3, 2)] * 3],
          "3x3x3 cubic lattice, the box equal to the centre's cell [1/2,3/2]^3: all bisectors "
          "coincide with box faces", want="ok")
    cub4 = [[i + half, j + half, k + half] for i in range(4) for j in range(4) for k in range(4)]
    for idx in (0, 21, 42):
        f.vor(f"voronoi-lattice-cubic4-i{idx}", cub4, idx, [[0, 0, 0], [4, 4, 4]],
              "4x4x4 cubic lattice at half-integers in [0,4]^3: a unit cube cell", want="ok")
    f01 = [[0.1 * i, 0.1 * j, 0.1 * k] for i in range(5) for j in range(5) for k in range(5)]
    f.vor("voronoi-lattice-f64-0.1", f01, 62, [[0.0, 0.0, 0.0], [0.4, 0.4, 0.4]],
          "5x5x5 lattice of f64 products 0.1*i (inexact: near-ties broken by rounding), the "
          "centre (0.2,0.2,0.2)'s cell", want="ok")
    fcc = [[i, j, k] for i in range(-2, 3) for j in range(-2, 3) for k in range(-2, 3)
           if (i + j + k) % 2 == 0]
    fi = fcc.index([0, 0, 0])
    f.vor("voronoi-lattice-fcc-centre", fcc, fi, [[-2, -2, -2], [2, 2, 2]],
          "face-centred cubic lattice (integer points with even sum): the centre's cell is the "
          "rhombic dodecahedron, vertices (+-1,0,0) (6 nuclei) and (+-1/2,+-1/2,+-1/2) (4 nuclei)",
          want="ok")
    f.vor("voronoi-lattice-fcc-clipped", fcc, fi, [[-half, Q(-1, 3), -1], [Q(3, 2), Q(2, 3), 1]],
          "fcc lattice, the centre's rhombic dodecahedron clipped by a box", want="ok")
    f.vor("voronoi-lattice-fcc-box-edge", fcc, fcc.index([1, 1, 0]), [[-1, -1, -1], [1, 1, 1]],
          "fcc lattice in [-1,1]^3: nucleus (1,1,0) on a box edge", want="ok")
    bcc = [[i, j, k] for i in range(-2, 3) for j in range(-2, 3) for k in range(-2, 3)
           if i % 2 == j % 2 == k % 2]
    f.vor("voronoi-lattice-bcc-centre", bcc, bcc.index([0, 0, 0]), [[-2, -2, -2], [2, 2, 2]],
          "body-centred cubic lattice: the centre's cell is the truncated octahedron", want="ok")
    R = quat_rotation(2, 1, 1, 1)
    rot = [matvec(R, [Fr(i), Fr(j), Fr(k)]) for i in (-1, 0, 1) for j in (-1, 0, 1)
           for k in (-1, 0, 1)]
    f.vor("voronoi-lattice-rotated-cubic", rot, 13, [[-2, -2, -2], [2, 2, 2]],
          "3x3x3 cubic lattice rotated by the rational quaternion (2,1,1,1): the centre's cell is "
          "a rotated unit cube (exact ties kept)", want="ok")
    f.vor("voronoi-lattice-rotated-cubic-clipped", rot, 13, [[-half, Q(-1, 3), Q(-1, 4)],
                                                              [half, Q(1, 3), Q(1, 4)]],
          "the rotated cubic lattice, the box cutting the rotated cube", want="ok")

    # ---- nuclei exactly co-spherical around the cell's nucleus (stereographic points)
    rng = Random(7002)
    for n, r, ctr, box in [(8, Fr(1), [0, 0, 0], [[-2, -2, -2], [2, 2, 2]]),
                           (20, Fr(1), [0, 0, 0], [[-2, -2, -2], [2, 2, 2]]),
                           (40, Fr(3, 7), [Q(1, 3), Q(-2, 5), 1], [[-1, -1, 0], [2, 1, 2]]),
                           (20, Fr(1, 2), [half, half, half], unit)]:
        sph = sphere_rational_points(rng, n)
        nuc = [ctr] + [[ctr[t] + r * s[t] for t in range(3)] for s in sph]
        f.vor(f"voronoi-cosph-centre-n{n}-r{r.numerator}-{r.denominator}", nuc, 0, box,
              f"nucleus {emit_all(ctr)} and {n} others exactly on the sphere of radius {r} "
              "around it (rational stereographic points): every bisector at distance r/2",
              want="ok")
    for n, idx in [(6, 0), (12, 3), (24, 7)]:
        ctr = [Q(1, 2), Q(1, 3), Q(1, 4)]
        sph = sphere_rational_points(rng, n, qmax=5, span=2)
        nuc = [[ctr[t] + s[t] / 2 for t in range(3)] for s in sph]
        f.vor(f"voronoi-cosph-vertex-n{n}-i{idx}", nuc, idx, [[-1, -1, -1], [2, 2, 2]],
              f"{n} nuclei exactly on the sphere of radius 1/2 around (1/2,1/3,1/4): that point "
              "is equidistant from all nuclei, so it lies in every cell: a vertex shared by all "
              f"{n} cells", want="ok")

    # ---- random sets
    def rand_set(seed, n, box, rep, indices):
        nuc = vor_random(Random(seed), n, box[0], box[1], rep)
        if rep == "f64":
            box = [[float(x) for x in box[0]], [float(x) for x in box[1]]]
        for i in indices:
            f.vor(f"voronoi-rand-n{n}-s{seed}-i{i}", nuc, i, box,
                  f"{n} random {rep} nuclei in the box {emit_all(box)}", want="ok")

    for n, idx in [(5, [0, 2, 4]), (20, [0, 7, 13]), (50, [0, 31])]:
        rand_set(7100 + n, n, BOXA, "f64", idx)
        rand_set(7200 + n, n, BOXA, "rat", idx)
        rand_set(7300 + n, n, BOXB, "f64", idx)
        rand_set(7400 + n, n, BOXB, "rat", idx)
    rand_set(7150, 200, BOXA, "f64", [0, 123])
    rand_set(7450, 200, BOXB, "rat", [0, 77])
    rand_set(7190, 1000, BOXA, "f64", [0, 500])
    rand_set(7390, 1000, BOXB, "f64", [0])
    rand_set(7290, 1000, BOXA, "rat", [999])
    # some nuclei outside: statuses by exact vertex enumeration
    for seed, n, box, rep, ext in [(7501, 20, BOXA, "rat", 2), (7502, 20, BOXB, "f64", 1),
                                   (7503, 40, BOXA, "f64", 1)]:
        r2 = Random(seed)
        lo = [box[0][t] - ext for t in range(3)]
        hi = [box[1][t] + ext for t in range(3)]
        nuc = vor_random(r2, n, lo, hi, rep)
        if rep == "f64":
            box = [[float(x) for x in box[0]], [float(x) for x in box[1]]]
        bl, bh = xpt(box[0]), xpt(box[1])
        outside = [i for i, p in enumerate(nuc)
                   if not all(bl[t] <= xpt(p)[t] <= bh[t] for t in range(3))]
        for i in outside[:6]:
            f.vor(f"voronoi-rand-n{n}-s{seed}-i{i}", nuc, i, box,
                  f"{n} random {rep} nuclei drawn from the box {emit_all(box)} enlarged by {ext}; "
                  "this nucleus lies outside the box")

    # ---- complete sets: every index is a case, the volumes sum to the box volume
    def tile(name, nuc, box, what):
        n = len(nuc)
        for k in range(n):
            f.vor(f"voronoi-tile-{name}-i{k}", nuc, k, box, what, tile=(name, n))

    rng = Random(7600)
    tile("r12", vor_random(rng, 12, BOXB[0], BOXB[1], "rat"), BOXB,
         "12 random rational nuclei in [-1,2]x[0,1]x[0,3]")
    rng = Random(7601)
    tile("r30", vor_random(rng, 30, [0.0] * 3, [5.0] * 3, "f64"), [[0.0] * 3, [5.0] * 3],
         "30 random f64 nuclei in [0,5]^3")
    tile("lat223", [[i + half, j + half, k + half] for i in range(2) for j in range(2)
                    for k in range(3)], [[0, 0, 0], [2, 2, 3]],
         "2x2x3 cubic lattice at cell centres of [0,2]x[0,2]x[0,3]: unit-cube cells, 8 nuclei "
         "around the vertices (1,1,1) and (1,1,2)")
    mix = [[0, 0, 0], [1, 1, 1], [2, half, Q(3, 2)], [Q(1, 3), Q(5, 3), Q(1, 4)],
           [Q(3, 2), Q(3, 2), 2], [3, 1, 1], [-Q(3, 2), 1, 1], [Q(1, 2), 1, 1],
           [Q(3, 2), Q(1, 4), Q(1, 2)], [1, 2, Q(7, 4)]]
    tile("mix10", mix, [[0, 0, 0], [2, 2, 2]],
         "10 rational nuclei in [0,2]^3: one at the corner (0,0,0), some on faces, (3,1,1) "
         "outside touching the face x = 2, (-3/2,1,1) outside and shadowed (empty cell)")

    # ---- the paper's setting (section 2): 5x5x5 volume, central nucleus, minimal distance
    for k, lmin in enumerate([Fr(1)] * 5 + [Fr(4, 5)] * 5):
        seed = 7700 + k
        nuc = paper_nuclei(Random(seed), lmin)
        lt = "1.0" if lmin == 1 else "0.8"
        f.vor(f"voronoi-paper-l{lt}-s{seed}", nuc, 0, [[0.0] * 3, [5.0] * 3],
              f"paper section 2: [0,5]^3, the first nucleus at the centre, {len(nuc) - 1} random "
              f"f64 nuclei accepted when farther than l_min = {lmin} from all accepted ones "
              "(until 2000 consecutive rejections); the central cell", want="ok")
    return f


def check_voronoi(raw, exp, cert, tiles):
    """--check for one voronoi_cell case: recompute the status from the parsed text; for
    index-in-box cells a witness strictly inside, otherwise (and for every cell of up to
    VOR_BRUTE_MAX nuclei) exact vertex enumeration; tile volumes are collected."""
    cid = raw["id"]
    assert cid.startswith("voronoi-") and set(raw) == {"id", "op", "note", "nuclei", "index",
                                                       "box"}, cid
    num = (lambda v: Fr(v) if isinstance(v, str) else v)
    nuc = [[num(c) for c in p] for p in raw["nuclei"]]
    assert all(len(p) == 3 for p in raw["nuclei"]) and len(raw["box"]) == 2, cid
    box = [[num(c) for c in p] for p in raw["box"]]
    i = raw["index"]
    assert type(i) is Fr and i.denominator == 1 and 0 <= i < len(nuc), cid  # parse_int -> Fr
    i = int(i)
    assert all(box[0][t] < box[1][t] for t in range(3)), cid
    assert exp in ("ok", "empty", "degenerate", "error"), cid
    if len(nuc) <= VOR_BRUTE_MAX:
        st, vol, w = vor_classify(nuc, i, box)
        assert st == exp, (cid, st, exp)
    else:
        vol = None
        if exp == "error":
            assert vor_coincident(nuc, i), cid
        else:
            assert exp == "ok" and vor_inside_witness(nuc, i, box) is not None, cid
    m = re.match(r"tile set (\S+) of (\d+): ", raw["note"])
    assert (m is not None) == (cert["tile"] is not None) == ("-tile-" in cid), cid
    if m:
        assert cid == f"voronoi-tile-{m.group(1)}-i{i}" and int(m.group(2)) == len(nuc), cid
        t = tiles.setdefault(m.group(1), {"n": len(nuc), "box": box, "vol": Fr(0), "idx": set(),
                                          "nuclei": nuc})
        assert t["n"] == len(nuc) and t["box"] == box and t["nuclei"] == nuc, cid
        assert exp != "error" and i not in t["idx"], cid
        t["idx"].add(i)
        t["vol"] += vol if exp == "ok" else 0
    return 1


def check_tiles(tiles):
    for name, t in tiles.items():
        lo, hi = t["box"]
        bv = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2])
        assert t["idx"] == set(range(t["n"])), name
        assert t["vol"] == bv, (name, t["vol"], bv)
    return len(tiles)


# ----------------------------------------------------------------------------------------------
# grain: the seeded generator of src/geometry/grain.rs (the cases only choose seeds and parameters;
# tests/golden.rs checks the analytic ones: a single nucleus gives the whole 5 x 5 x 5 volume)


def gen_grain():
    f = File("grain")
    ballast_a = ["3/80", "1/20"]  # 37.5-50 mm, in metres

    def g(cid, seed, note, **params):
        case = {"id": cid, "op": "grain", "seed": seed, "note": note}
        if params:
            case["params"] = params
        f.add(case)

    for s in range(1, 13):
        g(f"grain-default-{s}", s, "default parameters (l_min 1 in the 5 x 5 x 5 volume)")
    for s in range(100, 116):
        g(f"grain-ballast-a-{s}", s, "ballast A: sieve size graded in [37.5, 50] mm (metres)",
          grading=ballast_a)
    aspects = [[1, "4/5", "3/5"], [1, 1, "1/2"], ["3/2", 1, 1], ["1/2", "1/2", 1],
               [2, 1, "1/2"], [1, "9/10", "4/5"]]
    for i, sc in enumerate(aspects):
        for s in (200 + 2 * i, 201 + 2 * i):
            g(f"grain-aspect-{i}-{s}", s, f"ballast A with per-axis scale {sc} before rotation",
              grading=ballast_a, scale=sc)
    for lm in ["4/5", "6/5", "3/2", 2, "5/2"]:
        for s in (300, 301):
            name = str(lm).replace("/", "_")
            g(f"grain-lmin-{name}-{s}", s, f"l_min {lm}: fewer, larger cells as l_min grows",
              l_min=lm, grading=ballast_a)
    for s in ["18446744073709551615", "9223372036854775808", "12345678901234567890"]:
        g(f"grain-bigseed-{s[:6]}", s, "a seed beyond 2^53, written as a string")
    for n in (2, 3, 5, 10):
        g(f"grain-few-nuclei-{n}", 42, f"max_nuclei {n}: a cell of only {n} nuclei", max_nuclei=n)
    g("grain-single-nucleus", 7, "max_nuclei 1: the whole 5 x 5 x 5 volume; expect: volume 125",
      max_nuclei=1)
    g("grain-no-rejections", 7,
      "max_rejections 0: no candidate is ever accepted, the whole volume scaled by (1, 2, 3); "
      "expect: volume 750", max_rejections=0, scale=[1, 2, 3])
    g("grain-single-graded", 9,
      "a rotated cube of side 5, graded: its sieve size is drawn in [1, 2]; expect: cube",
      max_nuclei=1, grading=[1, 2])
    return f


# ----------------------------------------------------------------------------------------------
# split: the crushing criterion of a loaded grain (src/geometry/split/, golden/README.md op
# `split`). Every case states "expect: split", "expect: intact" or "expect: degenerate", and
# --check re-derives it exactly from the emitted text: the exact hull, volume and centroid; the
# exact stress sigma = (1/V) sym(sum l F^T); its eigenvalues either from a certificate (claimed
# exact values whose elementary symmetric functions must equal the exact trace, sum of principal
# 2x2 minors and determinant of sigma) or bracketed by exact sign changes of the characteristic
# polynomial around float estimates (three disjoint brackets, three roots); and the decision
# sigma_e > f_t = f0 (r0 / r_eq)^(a/b), r_eq^3 = 3 V / (4 pi), compared after raising both sides
# to the power 3b, with pi between 3.14159265358979323846 and 3.14159265358979323847.

PI_LO = Fr(314159265358979323846, 10 ** 20)
PI_HI = Fr(314159265358979323847, 10 ** 20)
SPLIT_DEFAULTS = {"f0": Fr(500000000), "r0": Fr(1, 1000), "alpha": Fr(1)}


def hull_mass(points):
    """Exact (volume, centroid) of the hull of the points (None if flat)."""
    h = canonical_hull(points)
    if h is None:
        return None
    r = h.verts[0]
    vol, mom = Fr(0), [Fr(0)] * 3
    for _, lp in h.faces:
        a = h.verts[lp[0]]
        for s in range(1, len(lp) - 1):
            b, c = h.verts[lp[s]], h.verts[lp[s + 1]]
            v = dot(sub(a, r), cross(sub(b, r), sub(c, r)))
            vol += v
            mom = [mom[k] + v * (r[k] + a[k] + b[k] + c[k]) for k in range(3)]
    return vol / 6, [m / (4 * vol) for m in mom]


def split_stress(vol, cen, contacts):
    """Exact sigma = (1/V) sym(sum l F^T), l = point - centroid (contacts: exact (point, force))."""
    s = [[Fr(0)] * 3 for _ in range(3)]
    for p, f in contacts:
        l = sub(p, cen)
        for i in range(3):
            for j in range(3):
                s[i][j] += l[i] * f[j]
    return [[(s[i][j] + s[j][i]) / (2 * vol) for j in range(3)] for i in range(3)]


def char_coeffs(m):
    """(trace, sum of principal 2x2 minors, determinant): p(x) = x^3 - t x^2 + s x - d."""
    t = m[0][0] + m[1][1] + m[2][2]
    s = (m[0][0] * m[1][1] - m[0][1] * m[1][0] + m[0][0] * m[2][2] - m[0][2] * m[2][0]
         + m[1][1] * m[2][2] - m[1][2] * m[2][1])
    d = (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
         - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
         + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))
    return t, s, d


def float_eigs(m):
    """Float eigenvalue estimates of a symmetric 3x3 matrix (cyclic Jacobi; only a guess)."""
    a = [[float(x) for x in row] for row in m]
    for _ in range(60):
        off = a[0][1] ** 2 + a[0][2] ** 2 + a[1][2] ** 2
        if off == 0.0:
            break
        for i, j in ((0, 1), (0, 2), (1, 2)):
            if a[i][j] == 0.0:
                continue
            th = (a[j][j] - a[i][i]) / (2 * a[i][j])
            t = (1.0 if th >= 0 else -1.0) / (abs(th) + math.sqrt(th * th + 1))
            c = 1 / math.sqrt(t * t + 1)
            s = t * c
            for k in range(3):
                aki, akj = a[k][i], a[k][j]
                a[k][i], a[k][j] = c * aki - s * akj, s * aki + c * akj
            for k in range(3):
                aik, ajk = a[i][k], a[j][k]
                a[i][k], a[j][k] = c * aik - s * ajk, s * aik + c * ajk
    return sorted(a[k][k] for k in range(3))


def eig_brackets(m, claimed=None):
    """Exact brackets [(lo, hi)] of the ascending eigenvalues of m (points when exact), from a
    verified claim of exact eigenvalues or from sign changes of p around float estimates."""
    t, s, d = char_coeffs(m)
    if claimed is not None:
        e = sorted(Fr(x) for x in claimed)
        assert sum(e) == t and e[0] * e[1] + e[0] * e[2] + e[1] * e[2] == s, claimed
        assert e[0] * e[1] * e[2] == d, claimed
        return [(x, x) for x in e]

    def p(x):
        return ((x - t) * x + s) * x - d

    g = float_eigs(m)
    scale = max(abs(x) for x in g)
    assert scale > 0
    for rel in (1e-13, 1e-10, 1e-7, 1e-4):
        delta = scale * rel
        br = [(Fr(x - delta), Fr(x + delta)) for x in g]
        if all(br[k][1] < br[k + 1][0] for k in range(2)) and \
                all(p(lo) * p(hi) < 0 for lo, hi in br):
            return br
    return None


def strength_power(vol, st):
    """For alpha = a/b (b > 0): bounds [lo, hi] of f_t^(3b) = f0^(3b) r0^(3a) (4 pi / (3 V))^a,
    and 3b. alpha = 0: (f0, f0) and 1 (f_t = f0 exactly)."""
    a, b = st["alpha"].numerator, st["alpha"].denominator
    if a == 0:
        return (st["f0"], st["f0"]), 1
    base = st["f0"] ** (3 * b) * st["r0"] ** (3 * a) * (Fr(4) / (3 * vol)) ** a
    ends = sorted([base * PI_LO ** a, base * PI_HI ** a])
    return (ends[0], ends[1]), 3 * b


def split_decide(br, vol, st, criterion, m):
    """'split' / 'intact' when certain from the exact brackets, else None."""
    (flo, fhi), n = strength_power(vol, st)
    if criterion == "yade_von_mises":
        t = m[0][0] + m[1][1] + m[2][2]
        q = (3 * sum(m[i][j] ** 2 for i in range(3) for j in range(3)) - t * t) / 2
        # sigma_vm = sqrt(q) > f_t  <=>  q^n > (f_t^n)^2 (both sides non-negative)
        if q ** n > fhi ** 2:
            return "split"
        if q ** n < flo ** 2 or (n == 1 and flo == fhi and q == flo ** 2):
            return "intact"
        return None
    lo = br[2][0] - br[0][1] / 2
    hi = br[2][1] - br[0][0] / 2
    if hi <= 0 or (hi > 0 and hi ** n < flo) or (lo == hi and n == 1 and hi == flo):
        return "intact"
    if lo > 0 and lo ** n > fhi:
        return "split"
    return None


def above_strength(lo, hi, vol, st):
    """Whether x > f_t(st) for a value x >= 0 known to lie in [lo, hi]: True / False when certain
    from the exact bounds of f_t^(3b), else None."""
    (flo, fhi), n = strength_power(vol, st)
    if lo == hi and n == 1 and flo == fhi:
        return lo > flo
    if lo > 0 and lo ** n > fhi:
        return True
    if hi <= 0 or hi ** n < flo:
        return False
    return None


def split_decide_tau(br, vol, st, sst, m):
    """tau_max (YADE's SplitPolyTauMax): the shear test tau = (s1 - s3) / 2 > f_tau when a shear
    strength sst is given, else (or when it holds) the normal test max(s1, -s3) > f_n; the mode
    of a split: "shear", "normal-I" or "normal-III" (the sign of s1 + s3 = tr - s2, a tie
    choosing III, also when s1 = s3). (decision, mode), or None when not certain from the brackets."""
    if sst is not None:
        r = above_strength((br[2][0] - br[0][1]) / 2, (br[2][1] - br[0][0]) / 2, vol, sst)
        if r is None:
            return None
        if r:
            return "split", "shear"
    r = above_strength(max(br[2][0], -br[0][1]), max(br[2][1], -br[0][0]), vol, st)
    if r is None:
        return None
    if not r:
        return "intact", None
    if br[0] == br[2] and br[0][0] == br[0][1]:
        return "split", "normal-III"  # sigma = s Id: |s1| = |s3|, the tie
    t = m[0][0] + m[1][1] + m[2][2]
    lo2, hi2 = br[1]
    if lo2 == hi2:
        return "split", "normal-I" if t > lo2 else "normal-III"
    if hi2 < t:
        return "split", "normal-I"
    if lo2 > t:
        return "split", "normal-III"
    return None


def split_strength(raw):
    st = dict(SPLIT_DEFAULTS)
    for k, v in raw.get("strength", {}).items():
        st[k] = exact(v)
    return st


def split_expect(vertices, contacts, criterion="paper", strength=None, eig=None,
                 shear_strength=None):
    """The exact expectation of a split case (also used by --check on the parsed text):
    (decision, mode), mode None except for a tau_max split."""
    vm = hull_mass(vertices) if affine_rank(vertices) >= 3 else None
    if vm is None:
        return "degenerate", None
    vol, cen = vm
    m = split_stress(vol, cen, [(xpt(p), xpt(f)) for p, f in contacts])
    st = dict(SPLIT_DEFAULTS)
    st.update({k: exact(v) for k, v in (strength or {}).items()})
    br = eig_brackets(m, eig)
    assert br is not None, "eigenvalues not bracketed: give a certificate"
    if criterion == "tau_max":
        sst = None
        if shear_strength is not None:
            sst = dict(SPLIT_DEFAULTS)
            sst.update({k: exact(v) for k, v in shear_strength.items()})
        e = split_decide_tau(br, vol, st, sst, m)
        assert e is not None, "too close to the threshold for the check"
        return e
    e = split_decide(br, vol, st, criterion, m)
    assert e is not None, "too close to the threshold for the check"
    return e, None


def float_ratio(vertices, contacts, criterion="paper", strength=None):
    """Float estimate of sigma_e / f_t (to choose load scales; never an expectation)."""
    vol, cen = hull_mass(vertices)
    m = split_stress(vol, cen, [(xpt(p), xpt(f)) for p, f in contacts])
    st = dict(SPLIT_DEFAULTS)
    st.update({k: exact(v) for k, v in (strength or {}).items()})
    g = float_eigs(m)
    if criterion == "yade_von_mises":
        se = math.sqrt(max(0.0, ((g[0] - g[1]) ** 2 + (g[0] - g[2]) ** 2 + (g[1] - g[2]) ** 2) / 2))
    elif criterion == "tau_shear":
        se = (g[2] - g[0]) / 2
    elif criterion == "tau_normal":
        se = max(g[2], -g[0])
    else:
        se = g[2] - g[0] / 2
    r_eq = (3 * float(vol) / (4 * math.pi)) ** (1 / 3)
    return se / (float(st["f0"]) * (float(st["r0"]) / r_eq) ** float(st["alpha"]))


class SplitFile(File):
    def split(self, cid, vertices, contacts, note, criterion=None, strength=None, eig=None,
              want=None, shear_strength=None, gap=None, want_mode=None):
        e, mode = split_expect(vertices, contacts, criterion or "paper", strength, eig,
                               shear_strength)
        if want is not None:
            assert e == want, (cid, e, want)
        if want_mode is not None:
            assert mode == want_mode, (cid, mode, want_mode)
        check_degen_name(cid, "degenerate" if e == "degenerate" else "ok")
        tail = (f"; mode: {mode}" if mode else "") + f"; expect: {e}"
        case = {"id": cid, "op": "split", "note": f"{note}{tail}",
                "vertices": emit_all(vertices),
                "contacts": [{"point": emit_all(p), "force": emit_all(f)} for p, f in contacts]}
        if criterion is not None:
            case["criterion"] = criterion
        if strength is not None:
            case["strength"] = {k: emit(v) for k, v in strength.items()}
        if shear_strength is not None:
            case["shear_strength"] = {k: emit(v) for k, v in shear_strength.items()}
        if gap is not None:
            case["gap"] = emit(gap)
        self.add(case, cert={"eig": eig})
        return e


def box_load(lo, hi, pressures, shear=None):
    """Contacts on the six faces of the box [lo, hi]: face k pushed by the force
    -pressures[k] * A_k along its outward normal at its centre (positive = compression), as a
    float force magnitude (the exact stress follows from the emitted value). Optional shear
    (T, i, j): tangential forces T e_j on the faces normal to e_i (and -T e_j on the opposite)."""
    lo_x, hi_x = xpt(lo), xpt(hi)
    mid = [(lo_x[k] + hi_x[k]) / 2 for k in range(3)]
    out = []
    for k in range(3):
        if pressures[k] == 0:
            continue
        for side, sign in ((hi, 1), (lo, -1)):
            pt = list(mid)
            pt[k] = xpt(side)[k]
            f = [0, 0, 0]
            f[k] = -sign * pressures[k]
            out.append((pt, f))
    if shear:
        t, i, j = shear
        for side, sign in ((hi, 1), (lo, -1)):
            pt = list(mid)
            pt[i] = xpt(side)[i]
            f = [0, 0, 0]
            f[j] = sign * t
            out.append((pt, f))
    return out


def face_area(lo, hi, k):
    lo_x, hi_x = xpt(lo), xpt(hi)
    s = [hi_x[i] - lo_x[i] for i in range(3)]
    return s[(k + 1) % 3] * s[(k + 2) % 3]


def float_strength(vol, st=None):
    s = dict(SPLIT_DEFAULTS)
    s.update({k: exact(v) for k, v in (st or {}).items()})
    r_eq = (3 * float(vol) / (4 * math.pi)) ** (1 / 3)
    return float(s["f0"]) * (float(s["r0"]) / r_eq) ** float(s["alpha"])


def rotate_load(contacts, q):
    R = quat_rotation(*q)
    return [(matvec(R, xpt(p)), matvec(R, xpt(f))) for p, f in contacts]


def surface_points(rng, verts, faces, n):
    """n random points on the hull surface (float rounding of exact convex combinations of a face's
    corners) with the face's outward unit normal (float)."""
    out = []
    for _ in range(n):
        pl, lp = faces[rng.randrange(len(faces))]
        w = [rng.randint(1, 20) for _ in lp]
        tot = sum(w)
        p = [sum(Fr(wi, tot) * verts[i][k] for wi, i in zip(w, lp)) for k in range(3)]
        out.append(([float(c) for c in p], unit_f64([float(c) for c in pl[:3]])))
    return out


def inward_force(rng, nrm, mag, friction=0.5):
    """A force pressing into the grain: -mag n plus a tangential part below friction * mag."""
    t = rand_dir(rng)
    tn = sum(t[k] * nrm[k] for k in range(3))
    t = [t[k] - tn * nrm[k] for k in range(3)]
    tl = math.sqrt(sum(x * x for x in t)) or 1.0
    fr = rng.uniform(0, friction) * mag / tl
    return [-mag * nrm[k] + fr * t[k] for k in range(3)]


def gen_split():
    f = SplitFile("split")
    unit = ([0, 0, 0], [1, 1, 1])
    boxes = [
        ("unit-cube", unit),
        ("ballast-cube", ([0, 0, 0], [0.04, 0.04, 0.04])),
        ("box-50-40-30", ([0, 0, 0], [0.05, 0.04, 0.03])),
        ("box-offset", ([0.1, -0.2, 0.3], [0.13, -0.155, 0.338])),
        ("box-rational", ([Fr(-1, 50), Fr(-1, 60), Fr(-1, 70)], [Fr(1, 50), Fr(1, 60), Fr(1, 70)])),
    ]
    # uniaxial compression: sigma = diag with -P/A_k on axis k, sigma_e = P/(2 A_k); threshold
    # P* = 2 A_k f_t, loads P*(1 -+ 1e-9)
    for name, (lo, hi) in boxes:
        vol = hull_mass(box_corners(lo, hi))[0]
        ft = float_strength(vol)
        for k in range(3):
            a = face_area(lo, hi, k)
            for side, fac in (("below", 1 - 1e-9), ("above", 1 + 1e-9)):
                p = 2 * float(a) * ft * fac
                pr = [0, 0, 0]
                pr[k] = p
                eig = [Fr(0), Fr(0), -exact(p) / a]
                f.split(f"split-uniaxial-{name}-{'xyz'[k]}-{side}", box_corners(lo, hi),
                        box_load(lo, hi, pr),
                        f"{name} squeezed along {'xyz'[k]} by P = 2 A f_t (1 {'-' if fac < 1 else '+'}"
                        " 1e-9) at its face centres: sigma_e = P / (2 A), just "
                        f"{side} the strength", eig=eig,
                        want="intact" if fac < 1 else "split")
    # the same, rotated exactly (R(q) rational): the stress is R sigma R^T, same eigenvalues
    lo, hi = boxes[2][1]
    vol = hull_mass(box_corners(lo, hi))[0]
    ft = float_strength(vol)
    for q in QUATS[:4]:
        for side, fac in (("below", 1 - 1e-9), ("above", 1 + 1e-9)):
            p = 2 * float(face_area(lo, hi, 2)) * ft * fac
            eig = [Fr(0), Fr(0), -exact(p) / face_area(lo, hi, 2)]
            verts = xform(box_corners(lo, hi), q)
            qs = "".join(str(x) for x in q).replace("-", "m")
            f.split(f"split-uniaxial-rotated-q{qs}-{side}", verts,
                    rotate_load(box_load(lo, hi, [0, 0, p]), q),
                    f"box 50 x 40 x 30 mm rotated by R(q), q = {list(q)}, squeezed along its third "
                    f"axis just {side} the strength", eig=eig,
                    want="intact" if fac < 1 else "split")
    # strength parameters: f0, alpha, r0 (cube of 40 mm squeezed along z)
    lo, hi = boxes[1][1]
    vol = hull_mass(box_corners(lo, hi))[0]
    a = face_area(lo, hi, 2)
    variants = [("f0-400", {"f0": 400e6}), ("f0-600", {"f0": 600e6}), ("alpha-2", {"alpha": 2}),
                ("alpha-half", {"alpha": Fr(1, 2)}), ("alpha-minus-third", {"alpha": Fr(-1, 3)}),
                ("r0-cm", {"r0": Fr(1, 100)}), ("r0-f64", {"r0": 0.001}),
                ("all", {"f0": 4.5e8, "r0": 0.002, "alpha": Fr(3, 4)})]
    for name, st in variants:
        ft = float_strength(vol, st)
        for side, fac in (("below", 1 - 1e-9), ("above", 1 + 1e-9)):
            p = 2 * float(a) * ft * fac
            f.split(f"split-strength-{name}-{side}", box_corners(lo, hi),
                    box_load(lo, hi, [0, 0, p]),
                    f"40 mm cube squeezed along z, strength {st}: just {side} f_t",
                    strength=st, eig=[Fr(0), Fr(0), -exact(p) / a],
                    want="intact" if fac < 1 else "split")
    # exact ties (alpha = 0: f_t = f0): sigma_e = f0 exactly does not split (strictly greater)
    st0 = {"f0": Fr(125000), "alpha": 0}
    cube = box_corners(*unit)
    for name, p, want in (("tie", Fr(250000), "intact"),
                          ("tie-plus", Fr(250000) * (1 + Fr(1, 2 ** 60)), "split"),
                          ("tie-minus", Fr(250000) * (1 - Fr(1, 2 ** 60)), "intact")):
        f.split(f"split-exact-{name}", cube, box_load(*unit, [p, 0, 0]),
                f"unit cube squeezed along x by P = {p}: sigma_e = P/2 against f_t = f0 = 125000 "
                "(alpha = 0), exactly", strength=st0, eig=[Fr(0), Fr(0), -p], want=want)
    f.split("split-exact-tie-rotated", xform(cube, (1, 2, 3, 4)),
            rotate_load(box_load(*unit, [Fr(250000), 0, 0]), (1, 2, 3, 4)),
            "the exact tie in a rotated frame (R(1,2,3,4)): sigma_e = f0 exactly",
            strength=st0, eig=[Fr(0), Fr(0), Fr(-250000)], want="intact")
    # hydrostatic (all three equal): compression never splits, tension does
    lo, hi = boxes[1][1]
    a = face_area(lo, hi, 0)
    for name, p, q in (("compression", 4e7, None), ("tension", -8e7, None),
                       ("compression-rotated", 4e7, (2, -1, 0, 3)),
                       ("tension-rotated", -8e7, (3, 1, -2, 1))):
        verts, load = box_corners(lo, hi), box_load(lo, hi, [p * float(a)] * 3)
        if q:
            verts, load = xform(verts, q), rotate_load(load, q)
        s = -exact(p * float(a)) / a
        f.split(f"split-hydrostatic-{name}", verts, load,
                f"40 mm cube under equal pressure {p} Pa on all faces (negative: tension): "
                "sigma = p Id, the axes are the coordinate axes", eig=[s, s, s])
    # axisymmetric (two equal): box 50 x 40 x 30 mm, pressures p on x and y faces, q on z
    lo, hi = boxes[2][1]
    A = [face_area(lo, hi, k) for k in range(3)]
    axi = [("double-top", 1e7, 5e7), ("double-bottom", 5e7, 1e7), ("uniaxial-tension", 0.0, -4e7),
           ("lateral-tension", -2e6, 3e7)]
    for name, p, q in axi:
        lo2, hi2 = [0, 0, 0], [0.04, 0.04, 0.03]  # square section: equal forces, equal stresses
        A2 = [face_area(lo2, hi2, k) for k in range(3)]
        for rot in (None, (1, 1, 1, 1), (2, 3, -1, 1)):
            pr = [p * float(A2[0]), p * float(A2[0]), q * float(A2[2])]
            eig = sorted([-exact(pr[0]) / A2[0], -exact(pr[0]) / A2[0], -exact(pr[2]) / A2[2]])
            verts, load = box_corners(lo2, hi2), box_load(lo2, hi2, pr)
            if rot:
                verts, load = xform(verts, rot), rotate_load(load, rot)
            tag = "" if rot is None else "-rotated-" + "".join(str(x) for x in rot).replace("-", "m")
            f.split(f"split-axisymmetric-{name}{tag}", verts, load,
                    f"40 x 40 x 30 mm box, pressure {p} Pa on the x and y faces and {q} Pa on z "
                    f"({'rotated by R(' + str(list(rot)) + ')' if rot else 'axis-aligned'}): two "
                    "equal principal stresses", eig=eig)
    # triaxial: three distinct pressures
    for i, (px, py, pz) in enumerate([(1e7, 2e7, 4e7), (-1e7, 2e7, 6e7), (3e7, -5e6, 1e6),
                                      (8e6, 9e6, 1e7)]):
        for rot in (None, QUATS[4 + i]):
            pr = [px * float(A[0]), py * float(A[1]), pz * float(A[2])]
            eig = sorted(-exact(pr[k]) / A[k] for k in range(3))
            verts, load = box_corners(lo, hi), box_load(lo, hi, pr)
            if rot:
                verts, load = xform(verts, rot), rotate_load(load, rot)
            f.split(f"split-triaxial-{i}{'-rotated' if rot else ''}", verts, load,
                    f"50 x 40 x 30 mm box, pressures {px}, {py}, {pz} Pa on the x, y, z faces"
                    f"{' (rotated by R(' + str(list(rot)) + '))' if rot else ''}: three distinct "
                    "rational principal stresses", eig=eig)
    # pure shear: tangential couples, sigma_xy = tau: principal stresses tau, 0, -tau
    for i, (name, (lo2, hi2), t, ij) in enumerate([
            ("cube-xy", unit, 3e7, (0, 1)), ("ballast-yz", boxes[1][1], 5e4, (1, 2)),
            ("box-zx", boxes[2][1], 4e4, (2, 0))]):
        load = box_load(lo2, hi2, [0, 0, 0], shear=(t, ij[0], ij[1]))
        vol, cen = hull_mass(box_corners(lo2, hi2))
        tau = split_stress(vol, cen, [(xpt(p), xpt(fv)) for p, fv in load])[ij[0]][ij[1]]
        f.split(f"split-shear-{name}", box_corners(lo2, hi2), load,
                f"{name}: a tangential couple {t} N on the faces normal to e_{ij[0]}, along "
                f"e_{ij[1]}: pure shear, principal stresses tau, 0, -tau at 45 degrees",
                eig=[-tau, Fr(0), tau])
    # von Mises (YADE's PolyhedraSplitter): uniaxial sigma_vm = P / A, threshold P* = A f_t
    for name, (lo2, hi2) in boxes[1:3]:
        vol = hull_mass(box_corners(lo2, hi2))[0]
        ft = float_strength(vol)
        a2 = face_area(lo2, hi2, 0)
        for side, fac in (("below", 1 - 1e-9), ("above", 1 + 1e-9)):
            p = float(a2) * ft * fac
            f.split(f"split-vonmises-uniaxial-{name}-{side}", box_corners(lo2, hi2),
                    box_load(lo2, hi2, [p, 0, 0]),
                    f"{name} squeezed along x by P = A f_t (1 {'-' if fac < 1 else '+'} 1e-9): "
                    f"YADE's von Mises stress P / A just {side} the strength",
                    criterion="yade_von_mises", eig=[-exact(p) / a2, Fr(0), Fr(0)],
                    want="intact" if fac < 1 else "split")
    for i, (px, py, pz) in enumerate([(1e7, 2e7, 4e7), (-1e7, 2e7, 6e7)]):
        pr = [px * float(A[0]), py * float(A[1]), pz * float(A[2])]
        f.split(f"split-vonmises-triaxial-{i}", box_corners(lo, hi), box_load(lo, hi, pr),
                f"50 x 40 x 30 mm box, pressures {px}, {py}, {pz} Pa: von Mises criterion",
                criterion="yade_von_mises", eig=sorted(-exact(pr[k]) / A[k] for k in range(3)))
    f.split("split-vonmises-hydrostatic", box_corners(lo, hi),
            box_load(lo, hi, [4e7 * float(A[k]) for k in range(3)]),
            "hydrostatic compression: von Mises stress 0 (a perfect square), never splits",
            criterion="yade_von_mises",
            eig=[-exact(4e7 * float(A[k])) / A[k] for k in range(3)], want="intact")
    # random grains (hulls of random clouds at ballast size), 2-8 contacts on the surface with
    # inward forces and friction, scaled so that sigma_e / f_t is about a chosen ratio
    rng = Random(9001)
    kinds = ["ball", "cube", "sphere", "short", "rational"]
    for i in range(48):
        kind = kinds[i % len(kinds)]
        n = rng.randint(6, 30)
        size = rng.uniform(0.015, 0.03)
        cloud = rand_cloud(rng, n, kind)
        if kind == "rational":
            pts = [[c * Fr(size).limit_denominator(1000) for c in p] for p in cloud]
        else:
            pts = [[c * size for c in p] for p in cloud]
        h = canonical_hull(pts)
        if h is None:
            continue
        crit = "yade_von_mises" if i % 6 == 5 else None
        nc = rng.randint(2, 8)
        sp = surface_points(rng, h.verts, h.faces, nc)
        base = [(p, inward_force(rng, nrm, rng.uniform(0.2, 1.0))) for p, nrm in sp]
        ratio = float_ratio(pts, base, crit or "paper")
        if not ratio > 0:
            # all contacts on one side (sigma_e <= 0): a tension load instead
            base = [(p, [-x for x in fv]) for p, fv in base]
            ratio = float_ratio(pts, base, crit or "paper")
        target = rng.choice([rng.uniform(0.3, 0.9), rng.uniform(1.1, 3.0)])
        s = target / ratio
        load = [(p, [s * x for x in fv]) for p, fv in base]
        f.split(f"split-random-{i:03d}-{kind}-n{n}-c{nc}", pts, load,
                f"hull of {n} random {kind} points ({size:.4f} m), {nc} contacts on its surface "
                f"pressing inwards with friction, scaled to sigma_e / f_t about {target:.2f}"
                + (" (von Mises)" if crit else ""), criterion=crit)
    # random equilibrated loads: pairs of opposite forces at two surface points
    rng = Random(9002)
    for i in range(8):
        n = rng.randint(8, 24)
        pts = [[c * 0.02 for c in p] for p in rand_cloud(rng, n, "ball")]
        h = canonical_hull(pts)
        pairs = rng.randint(1, 3)
        sp = surface_points(rng, h.verts, h.faces, 2 * pairs)
        load = []
        for k in range(pairs):
            (p1, _), (p2, _) = sp[2 * k], sp[2 * k + 1]
            d = unit_f64([p1[j] - p2[j] for j in range(3)])
            mag = rng.uniform(0.5, 1.0)
            load.append((p1, [-mag * x for x in d]))
            load.append((p2, [mag * x for x in d]))
        ratio = float_ratio(pts, load)
        target = rng.choice([rng.uniform(0.3, 0.9), rng.uniform(1.1, 3.0)])
        s = target / ratio
        load = [(p, [s * x for x in fv]) for p, fv in load]
        f.split(f"split-equilibrated-{i:03d}-n{n}-pairs{pairs}", pts, load,
                f"hull of {n} random points, {pairs} pair(s) of opposite forces along the line "
                f"through two surface points (zero net force and torque), sigma_e / f_t about "
                f"{target:.2f}")
    # sizes: a 1 mm grain (f_t about f0) and a 1 m block; a rational tetrahedron
    mm = ([0, 0, 0], [0.001, 0.001, 0.001])
    ft = float_strength(hull_mass(box_corners(*mm))[0])
    f.split("split-size-1mm", box_corners(*mm), box_load(*mm, [3 * ft * 1e-6, 0, 0]),
            "a 1 mm cube squeezed to sigma_e = 1.5 f_t: f_t is about 1.6 f0 at this size",
            eig=[-exact(3 * ft * 1e-6) / face_area(*mm, 0), Fr(0), Fr(0)], want="split")
    m1 = ([0, 0, 0], [1, 1, 1])
    ft = float_strength(Fr(1))
    f.split("split-size-1m", box_corners(*m1), box_load(*m1, [0, 1.6 * ft, 0]),
            "a 1 m cube squeezed to sigma_e = 0.8 f_t (f_t about 0.8 MPa at this size)",
            eig=[-exact(1.6 * ft), Fr(0), Fr(0)], want="intact")
    tet = [[0, 0, 0], [Fr(1, 30), 0, 0], [0, Fr(1, 40), 0], [Fr(1, 90), Fr(1, 70), Fr(1, 50)]]
    f.split("split-rational-tetrahedron", tet,
            [([Fr(1, 90), Fr(1, 70), Fr(1, 50)], [0, 0, Fr(-3, 2) * 10 ** 5]),
             ([Fr(1, 60), Fr(1, 80), 0], [Fr(1, 3) * 10 ** 4, 0, Fr(3, 2) * 10 ** 5])],
            "exact rational tetrahedron, forces exact rationals at a vertex and on the base")
    # trivial and degenerate
    f.split("split-no-contacts", box_corners(*boxes[1][1]), [],
            "no contacts: zero stress (three equal zero principal stresses), sigma_e = 0",
            eig=[Fr(0)] * 3, want="intact")
    cen = [exact(0.04) / 2] * 3
    f.split("split-contact-at-centroid", box_corners(*boxes[1][1]), [(cen, [1e9, -2e9, 3e9])],
            "a huge force applied exactly at the centroid: l = 0, zero stress",
            eig=[Fr(0)] * 3, want="intact")
    f.split("split-degen-flat", [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]],
            [([0.5, 0.5, 0], [0, 0, -1])], "a flat square: no volume")
    f.split("split-degen-empty", [], [], "no vertices")
    f.split("split-degen-segment", [[0, 0, 0], [0.01, 0.02, 0.03]], [([0, 0, 0], [1, 1, 1])],
            "a segment")
    gen_split_yade(f, boxes)
    return f


def gen_split_yade(f, boxes):
    """The YADE variants: tau_max (SplitPolyTauMax: shear test, then normal test; one plane)
    and yade_von_mises / paper with explicit gaps. Strengths are YADE's form (alpha = 1,
    r0 = 1 mm) unless a case says otherwise, so that scripts/yade/split.py can run them."""
    TAU = "tau_max"
    # uniaxial compression of boxes: tau = P / (2 A), sigma_n = P / A
    for name, (lo, hi) in boxes[1:4]:
        vol = hull_mass(box_corners(lo, hi))[0]
        for k in range(3):
            a = face_area(lo, hi, k)
            ax = "xyz"[k]
            # shear threshold P* = 2 A f_tau (f_tau = 200 MPa at 1 mm); normal strength high
            sst = {"f0": 2e8}
            ft = float_strength(vol, sst)
            for side, fac in (("below", 1 - 1e-9), ("above", 1 + 1e-9)):
                p = 2 * float(a) * ft * fac
                pr = [0, 0, 0]
                pr[k] = p
                f.split(f"split-taumax-shear-{name}-{ax}-{side}", box_corners(lo, hi),
                        box_load(lo, hi, pr),
                        f"{name} squeezed along {ax}: tau_max = P / (2 A) just {side} f_tau "
                        "(f0 = 200 MPa); the normal test (f0 = 5 GPa) holds",
                        criterion=TAU, strength={"f0": 5e9}, shear_strength=sst,
                        eig=[-exact(p) / a, Fr(0), Fr(0)],
                        want="intact" if fac < 1 else "split",
                        want_mode=None if fac < 1 else "shear")
            # normal threshold P* = A f_n without a shear test
            ft = float_strength(vol)
            for side, fac in (("below", 1 - 1e-9), ("above", 1 + 1e-9)):
                p = float(a) * ft * fac
                pr = [0, 0, 0]
                pr[k] = p
                f.split(f"split-taumax-normal-{name}-{ax}-{side}", box_corners(lo, hi),
                        box_load(lo, hi, pr),
                        f"{name} squeezed along {ax}, no shear strength: sigma_n = |sigma_III| "
                        f"= P / A just {side} f_n", criterion=TAU,
                        eig=[-exact(p) / a, Fr(0), Fr(0)],
                        want="intact" if fac < 1 else "split",
                        want_mode=None if fac < 1 else "normal-III")
    lo, hi = boxes[2][1]
    A = [face_area(lo, hi, k) for k in range(3)]
    vol = hull_mass(box_corners(lo, hi))[0]
    ft = float_strength(vol)
    # shear test fails, the normal test splits (both strengths given)
    for i, (pr, want_mode) in enumerate([((2.0, 1.0, 0.5), "normal-III"),
                                         ((-2.5, -1.0, 0.5), "normal-I"),
                                         ((1.2, -0.6, 0.3), "normal-III")]):
        pres = [pr[k] * ft * float(A[k]) for k in range(3)]
        eig = sorted(-exact(pres[k]) / A[k] for k in range(3))
        f.split(f"split-taumax-triaxial-{i}", box_corners(lo, hi), box_load(lo, hi, pres),
                f"50 x 40 x 30 mm box, pressures {list(pr)} f_n: the shear test (f0 = 1.5 GPa) "
                "holds, the normal test splits", criterion=TAU, shear_strength={"f0": 1.5e9},
                eig=eig, want="split", want_mode=want_mode)
    # rotated: the same triaxial loads in exact rotated frames (distinct principal stresses)
    for i, (q, pr, sst, want_mode) in enumerate([
            (QUATS[0], (2.0, 1.0, 0.5), {"f0": 1.5e9}, "normal-III"),
            (QUATS[1], (-2.5, -1.0, 0.5), None, "normal-I"),
            (QUATS[2], (0.5, 1.5, -0.8), {"f0": 4e8}, "shear"),
            (QUATS[3], (3.0, 0.2, 1.0), {"f0": 4e8}, "shear")]):
        pres = [pr[k] * ft * float(A[k]) for k in range(3)]
        eig = sorted(-exact(pres[k]) / A[k] for k in range(3))
        qs = "".join(str(x) for x in q).replace("-", "m")
        kw = {} if sst is None else {"shear_strength": sst}
        f.split(f"split-taumax-rotated-q{qs}", xform(box_corners(lo, hi), q),
                rotate_load(box_load(lo, hi, pres), q),
                f"50 x 40 x 30 mm box rotated by R({list(q)}), pressures {list(pr)} f_n",
                criterion=TAU, eig=eig, want="split", want_mode=want_mode, **kw)
    # ties and repeated principal stresses
    lo2, hi2 = [0, 0, 0], [0.04, 0.04, 0.03]
    A2 = [face_area(lo2, hi2, k) for k in range(3)]
    vol2 = hull_mass(box_corners(lo2, hi2))[0]
    ft2 = float_strength(vol2)
    p = 1.5 * ft2
    pres = [p * float(A2[0]), -p * float(A2[1]), 0]
    f.split("split-taumax-tie", box_corners(lo2, hi2), box_load(lo2, hi2, pres),
            "40 x 40 x 30 mm box squeezed along x and pulled along y by the same stress "
            "1.5 f_n: |sigma_I| = |sigma_III| exactly, the tie picks e_III", criterion=TAU,
            eig=sorted([-exact(pres[0]) / A2[0], -exact(pres[1]) / A2[1], Fr(0)]),
            want="split", want_mode="normal-III")
    lo3, hi3 = boxes[1][1]
    a3 = face_area(lo3, hi3, 0)
    ft3 = float_strength(hull_mass(box_corners(lo3, hi3))[0])
    for name, pr, want_mode in (("compression", 1.2, "normal-III"),
                                ("tension", -1.2, "normal-III"),
                                ("compression-below", 0.8, None)):
        pres = [pr * ft3 * float(a3)] * 3
        f.split(f"split-taumax-hydrostatic-{name}", box_corners(lo3, hi3),
                box_load(lo3, hi3, pres),
                f"40 mm cube, equal pressures {pr} f_n on all faces: sigma = p Id (tau = 0, the "
                "shear test holds; directions: the coordinate axes; the tie picks e_III)",
                criterion=TAU, shear_strength={"f0": 1e8},
                eig=[-exact(pres[0]) / a3] * 3,
                want="intact" if want_mode is None else "split", want_mode=want_mode)
    for name, pr, sst, want_mode in (("double-top", (0.3, 0.3, 1.4), None, "normal-III"),
                                     ("double-bottom", (1.3, 1.3, 0.2), {"f0": 2e8}, "shear"),
                                     ("double-bottom-normal", (1.3, 1.3, 0.2), None,
                                      "normal-III")):
        for rot in (None, (2, 3, -1, 1)):
            pres = [pr[k] * ft2 * float(A2[k]) for k in range(3)]
            eig = sorted(-exact(pres[k]) / A2[k] for k in range(3))
            verts, load = box_corners(lo2, hi2), box_load(lo2, hi2, pres)
            if rot:
                verts, load = xform(verts, rot), rotate_load(load, rot)
            tag = "" if rot is None else "-rotated"
            kw = {} if sst is None else {"shear_strength": sst}
            f.split(f"split-taumax-axisymmetric-{name}{tag}", verts, load,
                    f"40 x 40 x 30 mm box, pressures {list(pr)} f_n: two equal principal "
                    "stresses", criterion=TAU, eig=eig, want="split", want_mode=want_mode, **kw)
    # exact ties at alpha = 0: tau = f_tau and sigma_n = f_n exactly do not split
    cube = box_corners([0, 0, 0], [1, 1, 1])
    exact0 = {"f0": Fr(125000), "alpha": 0}
    f.split("split-taumax-exact-tie-shear", cube, box_load([0, 0, 0], [1, 1, 1], [250000, 0, 0]),
            "unit cube squeezed along x by 250000 N: tau = 125000 = f_tau, sigma_n = 250000 = f_n "
            "(alpha = 0, exact): neither strictly above", criterion=TAU,
            strength={"f0": Fr(250000), "alpha": 0}, shear_strength=exact0,
            eig=[Fr(-250000), Fr(0), Fr(0)], want="intact")
    f.split("split-taumax-exact-tie-normal-plus", cube,
            box_load([0, 0, 0], [1, 1, 1], [Fr(250000) * (1 + Fr(1, 2 ** 60)), 0, 0]),
            "the same, P = 250000 (1 + 2^-60): the shear test holds (f_tau = 2^60-fold above), "
            "the normal test splits by 2^-60", criterion=TAU,
            strength={"f0": Fr(250000), "alpha": 0}, shear_strength={"f0": Fr(250000), "alpha": 0},
            eig=[-Fr(250000) * (1 + Fr(1, 2 ** 60)), Fr(0), Fr(0)], want="split",
            want_mode="normal-III")
    # random grains, random loads: tau / f_tau or sigma_n / f_n about a chosen ratio
    rng = Random(9003)
    kinds = ["ball", "cube", "sphere", "short", "rational"]
    for i in range(24):
        kind = kinds[i % len(kinds)]
        n = rng.randint(6, 24)
        size = rng.uniform(0.015, 0.03)
        cloud = rand_cloud(rng, n, kind)
        if kind == "rational":
            pts = [[c * Fr(size).limit_denominator(1000) for c in pt] for pt in cloud]
        else:
            pts = [[c * size for c in pt] for pt in cloud]
        h = canonical_hull(pts)
        nc = rng.randint(2, 8)
        sp = surface_points(rng, h.verts, h.faces, nc)
        base = [(pt, inward_force(rng, nrm, rng.uniform(0.2, 1.0))) for pt, nrm in sp]
        shear = i % 2 == 0
        pull = i % 4 == 3  # forces reversed: tension, sigma_I the largest magnitude
        if pull:
            base = [(pt, [-x for x in fv]) for pt, fv in base]
        which = "tau_shear" if shear else "tau_normal"
        ratio = float_ratio(pts, base, which)
        target = rng.choice([rng.uniform(0.3, 0.9), rng.uniform(1.1, 3.0)])
        sc = target / ratio
        load = [(pt, [sc * x for x in fv]) for pt, fv in base]
        kw = {}
        if shear:
            # the shear strength scales with f_n: f_tau = 0.4 f_n; the normal test keeps
            # f_n 1.5 times above sigma_n unless the shear test has split
            kw = {"shear_strength": {"f0": 2e8}, "strength": {"f0": 5e8 * 3 * target / 0.4}}
        f.split(f"split-taumax-random-{i:03d}-{kind}-n{n}-c{nc}", pts, load,
                f"hull of {n} random {kind} points ({size:.4f} m), {nc} contacts "
                f"{'pulling outwards' if pull else 'pressing inwards'}, scaled to {'tau / f_tau' if shear else 'sigma_n / f_n'} about "
                f"{target:.2f}", criterion=TAU, **kw)
    # the von Mises criterion with YADE's default gap is every yade_von_mises case above; these
    # give the gap explicitly: none, YADE's, a visible one (0.1 mm) and one wider than the grain
    lo, hi = boxes[1][1]
    vol = hull_mass(box_corners(lo, hi))[0]
    ft = float_strength(vol)
    pres = [3.0 * ft * float(face_area(lo, hi, 0)), 0.5 * ft * float(face_area(lo, hi, 1)), 0]
    eig = sorted([-exact(pres[0]) / face_area(lo, hi, 0),
                  -exact(pres[1]) / face_area(lo, hi, 1), Fr(0)])
    for name, crit, gap in (("vonmises-none", "yade_von_mises", 0),
                            ("vonmises-yade", "yade_von_mises", Fr(1, 50000000)),
                            ("vonmises-f64", "yade_von_mises", 2e-8),
                            ("vonmises-visible", "yade_von_mises", Fr(1, 10000)),
                            ("paper-visible", "paper", Fr(1, 10000)),
                            ("taumax-visible", "tau_max", Fr(1, 10000)),
                            ("vonmises-wide", "yade_von_mises", Fr(1, 10))):
        f.split(f"split-gap-{name}", box_corners(lo, hi), box_load(lo, hi, pres),
                f"40 mm cube, pressures 3 f_t and 0.5 f_t on x and y, {crit} with gap {gap} m"
                + (" (wider than the grain: every piece empty)" if name.endswith("wide") else ""),
                criterion=crit, gap=gap, eig=eig, want="split")
    rng = Random(9004)
    for i in range(6):
        n = rng.randint(8, 24)
        pts = [[c * 0.02 for c in pt] for pt in rand_cloud(rng, n, "ball")]
        h = canonical_hull(pts)
        nc = rng.randint(3, 7)
        sp = surface_points(rng, h.verts, h.faces, nc)
        base = [(pt, inward_force(rng, nrm, rng.uniform(0.2, 1.0))) for pt, nrm in sp]
        ratio = float_ratio(pts, base, "yade_von_mises")
        target = rng.choice([rng.uniform(0.3, 0.9), rng.uniform(1.1, 3.0)])
        load = [(pt, [target / ratio * x for x in fv]) for pt, fv in base]
        f.split(f"split-vonmises-random-{i:03d}-n{n}-c{nc}", pts, load,
                f"hull of {n} random points, {nc} contacts, von Mises stress about "
                f"{target:.2f} f_t, YADE's gap", criterion="yade_von_mises")


def check_split(raw, plain, exp, cert):
    """--check for one split case: keys and types as documented, then the expectation re-derived
    exactly from the parsed text (split_expect; the eigenvalue certificate, if any, is verified
    against the exact characteristic polynomial)."""
    cid = raw["id"]
    assert cid.startswith("split-"), cid
    assert set(raw) <= {"id", "op", "note", "vertices", "contacts", "criterion", "strength",
                        "shear_strength", "gap"}, cid
    assert all(len(p) == 3 for p in raw["vertices"]), cid
    for c in plain["contacts"]:
        assert set(c) == {"point", "force"}, cid
    contacts = [([Fr(x) if isinstance(x, str) else x for x in c["point"]],
                 [Fr(x) if isinstance(x, str) else x for x in c["force"]])
                for c in raw["contacts"]]
    assert all(len(p) == 3 and len(fv) == 3 for p, fv in contacts), cid
    crit = plain.get("criterion", "paper")
    assert crit in ("paper", "yade_von_mises", "tau_max"), cid

    def strength_of(key):
        st = plain.get(key, {})
        assert set(st) <= {"f0", "r0", "alpha"}, cid
        strength = {k: (Fr(v) if isinstance(v, str) else raw[key][k]) for k, v in st.items()}
        st_exact = dict(SPLIT_DEFAULTS)
        st_exact.update({k: exact(v) for k, v in strength.items()})
        assert st_exact["f0"] > 0 and st_exact["r0"] > 0, cid
        return strength

    strength = strength_of("strength")
    shear = None
    if "shear_strength" in plain:
        assert crit == "tau_max" and "f0" in plain["shear_strength"], cid
        shear = strength_of("shear_strength")
    if "gap" in plain:
        g = plain["gap"]
        assert isinstance(g, (str, int, float)) and not isinstance(g, bool), cid
        assert exact(Fr(g) if isinstance(g, str) else raw["gap"]) >= 0, cid
    verts = [[Fr(x) if isinstance(x, str) else x for x in p] for p in raw["vertices"]]
    HULL_CACHE.clear()
    got, mode = split_expect(verts, contacts, crit, strength, cert["eig"], shear)
    assert got == exp, (cid, got, exp)
    m = re.search(r"; mode: ([\w-]+); expect: ", raw["note"])
    assert (m.group(1) if m else None) == mode, (cid, mode)
    if got != "degenerate":
        verify_hull(canonical_hull(verts), verts)
    return 1


# ----------------------------------------------------------------------------------------------
# output and checks


def render(f):
    lines = [json.dumps(c, ensure_ascii=True, allow_nan=False) for c in f.cases]
    return ('{"format": "' + FORMAT + '",\n "cases": [\n  ' + ",\n  ".join(lines) + "\n ]}\n")


def check_file(f, text):
    """Re-read the emitted text the way an engine does and verify the stated expectations."""
    doc = json.loads(text, parse_int=lambda s: Fr(float(s)), parse_float=lambda s: Fr(float(s)))
    plain = {c["id"]: c for c in json.loads(text)["cases"]}  # JSON types as written (hints)
    assert doc["format"] == FORMAT
    assert len(doc["cases"]) == len(f.cases)
    nchecked = 0
    tiles = {}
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
        elif raw["op"] == "contact":
            nchecked += check_contact(raw, plain[cid], exp)
        elif raw["op"] == "voronoi_cell":
            assert type(plain[cid]["index"]) is int, cid
            nchecked += check_voronoi(raw, exp, cert, tiles)
        elif raw["op"] == "split":
            nchecked += check_split(raw, plain[cid], exp, cert)
        elif raw["op"] == "grain":
            seed = plain[cid]["seed"]
            assert (type(seed) is int or seed.isdigit()) and 0 <= int(seed) < 2 ** 64, cid
            known = {"l_min", "scale", "max_rejections", "max_nuclei", "grading"}
            assert set(plain[cid].get("params", {})) <= known, cid
        else:
            raise AssertionError(cid)
    if tiles:
        check_tiles(tiles)
        print(f"  tile sets {', '.join(sorted(tiles))}: every index present, exact volumes sum "
              "to the box volume")
    return nchecked


def check_contact(raw, plain, exp):
    """--check for one contact case: recompute both canonical hulls from the parsed text and
    verify their structure, recompute the status and verify its certificate directly, and check
    the note's touching kind, the hint's indices and k_n."""
    cid = raw["id"]
    assert cid.startswith("contact-") and set(raw) <= {"id", "op", "note", "a", "b", "k_n", "hint"}

    def grain(key):
        g = raw[key]
        assert set(g) == {"vertices"} and all(len(p) == 3 for p in g["vertices"]), cid
        return [[Fr(c) if isinstance(c, str) else c for c in p] for p in g["vertices"]]

    a, b = grain("a"), grain("b")
    HULL_CACHE.clear()
    ha, hb = canonical_hull(a), canonical_hull(b)
    for h, pts in ((ha, a), (hb, b)):
        if h is not None:
            verify_hull(h, pts)
    status, cert = contact_classify(a, b)
    verify_contact(status, cert, a, b)
    check_degen_name(cid, "degenerate" if status == "degenerate" else "ok")
    assert exp is not None, cid
    if exp != "unknown":
        assert exp == status, (cid, exp, status)
    m = re.search(r"touching kind (\w+)", raw["note"])
    assert (m is not None) == (status == "touching"), cid
    if m:
        assert m.group(1) == cert["kind"], (cid, cert["kind"])
    if "k_n" in raw:
        k = plain["k_n"]
        assert isinstance(k, (str, int, float)) and not isinstance(k, bool), cid
        assert Fr(raw["k_n"]) > 0, cid
    if "hint" in raw:
        h = plain["hint"]
        ints = [h[k] for k in ("face",) if k in h] + h.get("edge_a", []) + h.get("edge_b", [])
        assert all(type(i) is int for i in ints), cid
        assert ha is not None and hb is not None and valid_hint(h, ha, hb), cid
    return 1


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
    files = [gen_hull(), gen_halfspaces(), gen_mass(), gen_clip(), gen_bench(), gen_contact(),
             gen_voronoi(), gen_grain(), gen_split()]
    assert [c["id"] for c in files[4].cases] == ["bench-hull-20", "bench-hull-60",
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
        what = ("statuses, certificates, hulls and hints of {} cases verified"
                if f.name == "contact" else
                "statuses of {} cases verified (witnesses, exact vertex enumeration)"
                if f.name == "voronoi" else "seeds and parameters of the cases validated"
                if f.name == "grain" else
                "hulls, stresses, eigenvalue brackets and threshold sides of {} cases verified exactly"
                if f.name == "split" else "vertex/face counts in {} notes verified")
        print(f"{f.name}.json: {len(f.cases)} cases" +
              (f" (checked; {what.format(nc)})" if check else ""))
    print(f"total: {total} cases" + (" (expectations checked)" if check else ""))


if __name__ == "__main__":
    main(sys.argv[1:])
