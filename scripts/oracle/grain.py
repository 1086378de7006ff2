#!/usr/bin/env python3
"""Independent oracle of the grain generator (op `grain`, golden/README.md).

usage: python3 scripts/oracle/grain.py golden/cases/grain.json OUT.json

A second implementation of the documented algorithm (src/geometry/grain.rs steps 1-6,
src/geometry/sieve.rs, src/exact/rng.rs, golden/README.md "Numbers", "Op `grain`"), written in
Python with exact Fractions and integers only; it shares no code with polyoracle and never reads
golden/exact. Every grain is rebuilt from its seed:

  stream   xoshiro256** (Blackman and Vigna 2018) whose four state words are the first four
           outputs of SplitMix64 started at the seed, as published; checked at start-up against
           the published reference vectors of both generators.
  nuclei   (5/2, 5/2, 5/2) first; then candidates (5 kx, 5 ky, 5 kz) / 2^24, kx, ky, kz the top
           24 bits (x >> 40) of three consecutive outputs of the first stream, accepted when the
           exact squared distance to every accepted nucleus is > l_min^2; stop after
           max_rejections consecutive rejections or at max_nuclei nuclei.
  cell     the box [0, 5]^3 clipped, one exact half-space at a time, by the bisectors of the
           other nuclei in order of distance to the centre (vertices carry the set of planes
           through them; two vertices are joined by an edge iff they share two planes), stopping
           once a nucleus is 2 R or farther from the centre, R the largest centre-to-vertex
           distance (such a nucleus cannot cut the cell).
  scale    x -> diag(scale) x, about the origin of the volume's coordinates.
  rotate   the second stream seeded with seed XOR 0x5EED0F0A7A7105: q = four outputs, each
           (x >> 47) - 2^16, redrawn (all four) until 2^28 <= |q|^2 <= 2^32; x -> R(q) x / |q|^2
           with R(q) the matrix of v -> q v q* (scalar part first), about the origin.
  grade    d = lo + (hi - lo) (2 k + 1) / 2^21, k = the next output of the second stream >> 44;
           t = d / s0 rounded to 32 significant bits (nearest, ties up), s0 the sieve size of the
           rotated grain; t = d / s0 exactly if s0 t fell outside [lo, hi]. No grading: t = 1.
  offset   the correctly rounded f64 (Python's float(Fraction)) of the exact centroid of the
           scaled, rotated, graded grain; subtracted from every vertex.
  sieve    of the final grain, over the 1120 frames R(q)/|q|^2, q in [-3, 3]^4 primitive with
           first non-zero component positive, in lexicographic order of (a, b, c, d) (the order
           of src/geometry/sieve.rs's `frames`); the first frame attaining the minimum of the
           middle width; the widths ascending.

Not stated by the module documentation; taken here as the natural reading, then checked against
polyoracle's code and confirmed by the agreement on all 60 golden grains (every one of which has
several frames tied at the minimum and 53 of which redraw the quaternion): the lexicographic
frame order (the `///` of src/geometry/sieve.rs `frames`); the explicit R(q) (scalar part first,
v -> q v q*); that the quaternion is redrawn as a whole (four fresh outputs); that the scale, the
rotation and the uniform factor t act about the origin of the volume's coordinates; that the
three coordinates of a candidate are three consecutive outputs in the order x, y, z; that the
state words s[0..3] of xoshiro256** are SplitMix64's outputs 0..3 in that order.

Volume and centroid are those of the cell in the volume's coordinates, carried through the
affine maps exactly (the volume times scale_x scale_y scale_z t^3; the centroid mapped like a
point), not recomputed from the final vertices.

Output (polyoracle-oracle/1, one result per line):
  {"id", "status": "ok", "vertices": [["p/q" x3] sorted by exact value], "volume": "p/q",
   "centroid": ["p/q" x3], "generator": {"nuclei", "quaternion", "target_sieve_size": "p/q" or
   null, "size_factor", "offset": [f64 x3], "sieve": {"size", "frame", "widths"}}}
"""

import json
import math
import sys
from fractions import Fraction as Fr

from common import convex_chain

MASK = (1 << 64) - 1
ROTATION_SEED_XOR = 0x5EED0F0A7A7105
GRID = 1 << 24  # nuclei coordinates are 5 k / GRID


# ----------------------------------------------------------------------------------------------
# the generators, from their published definitions


class SplitMix64:
    """Steele, Lea and Flood (2014); Vigna's splitmix64.c."""

    def __init__(self, seed):
        self.x = seed & MASK

    def next(self):
        self.x = (self.x + 0x9E3779B97F4A7C15) & MASK
        z = self.x
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
        return z ^ (z >> 31)


def _rotl(x, k):
    return ((x << k) | (x >> (64 - k))) & MASK


class Xoshiro256StarStar:
    """Blackman and Vigna (2018), xoshiro256starstar.c; seeded by four SplitMix64 outputs."""

    def __init__(self, seed=None, state=None):
        if state is None:
            sm = SplitMix64(seed)
            state = [sm.next() for _ in range(4)]
        self.s = list(state)

    def next(self):
        s = self.s
        result = (_rotl((s[1] * 5) & MASK, 7) * 9) & MASK
        t = (s[1] << 17) & MASK
        s[2] ^= s[0]
        s[3] ^= s[1]
        s[1] ^= s[2]
        s[0] ^= s[3]
        s[2] ^= t
        s[3] = _rotl(s[3], 45)
        return result

    def top(self, bits):
        return self.next() >> (64 - bits)


def check_reference_vectors():
    # SplitMix64, seed 1234567 (the vector published with splitmix64.c / used by its ports).
    assert SplitMix64(0).next() == 0xE220A8397B1DCDAF
    sm = SplitMix64(1234567)
    assert [sm.next() for _ in range(5)] == [
        6457827717110365317, 3203168211198807973, 9817491932198370423, 4593380528125082431,
        16408922859458223821]
    # xoshiro256** from the state (1, 2, 3, 4) (reference output of xoshiro256starstar.c).
    g = Xoshiro256StarStar(state=[1, 2, 3, 4])
    assert [g.next() for _ in range(6)] == [
        11520, 0, 1509978240, 1215971899390074240, 1216172134540287360, 607988272756665600]


# ----------------------------------------------------------------------------------------------
# numbers


def number(v, what):
    """golden/README.md "Numbers": a JSON number is its nearest f64, a string "p/q" exact."""
    if isinstance(v, bool):
        raise ValueError(f"{what}: not a number")
    if isinstance(v, int):
        return Fr(float(v))
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(f"{what}: not finite")
        return Fr(v)
    if isinstance(v, str):
        return Fr(v)
    raise ValueError(f"{what}: not a number")


def rat(x):
    x = Fr(x)
    return f"{x.numerator}/{x.denominator}"


def f64(x):
    f = float(Fr(x))  # correctly rounded, ties to even
    if f == 0:
        f = 0.0
    return repr(f)


# ----------------------------------------------------------------------------------------------
# step 1: nuclei (integer grid coordinates k, the point being 5 k / 2^24)


def nuclei(seed, l_min, max_rejections, max_nuclei):
    g = Xoshiro256StarStar(seed)
    # |5 (k - k')/2^24|^2 > l_min^2  <=>  |k - k'|^2 > l_min^2 2^48 / 25
    lim = l_min * l_min * GRID * GRID / 25
    c = GRID // 2
    pts = [(c, c, c)]
    rej = 0
    while len(pts) < max_nuclei and rej < max_rejections:
        p = (g.top(24), g.top(24), g.top(24))
        if all((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2 + (p[2] - q[2]) ** 2 > lim for q in pts):
            pts.append(p)
            rej = 0
        else:
            rej += 1
    return pts


# ----------------------------------------------------------------------------------------------
# step 2: the Voronoi cell of pts[0] in the box [0, 2^24]^3 (grid coordinates)


def _val(pl, v):
    return pl[0] * v[0] + pl[1] * v[1] + pl[2] * v[2] + pl[3]


def voronoi_cell(pts):
    """Vertices (Fraction triples, grid coordinates) and facets (plane, vertex list) of the cell.
    A plane (a, b, c, d) means a x + b y + c z + d <= 0."""
    planes = [(-1, 0, 0, 0), (1, 0, 0, -GRID), (0, -1, 0, 0), (0, 1, 0, -GRID),
              (0, 0, -1, 0), (0, 0, 1, -GRID)]
    verts = {}
    for x in (0, GRID):
        for y in (0, GRID):
            for z in (0, GRID):
                verts[(Fr(x), Fr(y), Fr(z))] = frozenset(
                    [0 if x == 0 else 1, 2 if y == 0 else 3, 4 if z == 0 else 5])
    c = pts[0]
    others = sorted(pts[1:], key=lambda p: sum((p[t] - c[t]) ** 2 for t in range(3)))
    nc = sum(x * x for x in c)

    def reach2():
        return max(sum((v[t] - c[t]) ** 2 for t in range(3)) for v in verts)

    r2 = reach2()
    for p in others:
        if sum((p[t] - c[t]) ** 2 for t in range(3)) >= 4 * r2:
            break  # this nucleus and all farther ones cannot cut the cell
        pl = (2 * (p[0] - c[0]), 2 * (p[1] - c[1]), 2 * (p[2] - c[2]),
              -(sum(x * x for x in p) - nc))
        vals = {v: _val(pl, v) for v in verts}
        if all(s <= 0 for s in vals.values()):
            continue
        k = len(planes)
        planes.append(pl)
        out = [v for v in verts if vals[v] > 0]
        new = {}
        for v in verts:
            s = vals[v]
            if s > 0:
                continue  # cut off
            new[v] = verts[v] | {k} if s == 0 else verts[v]
            if s < 0:
                for w in out:
                    common = verts[v] & verts[w]
                    if len(common) >= 2:  # v w is an edge crossing the plane
                        lam = s / (s - vals[w])
                        x = tuple(v[t] + (w[t] - v[t]) * lam for t in range(3))
                        new[x] = common | {k}
        verts = new
        r2 = reach2()
    facets = []
    for k, pl in enumerate(planes):
        on = [v for v, ps in verts.items() if k in ps]
        if len(on) >= 3:
            facets.append((pl, on))
    edges = sum(len(on) for _, on in facets)
    assert edges % 2 == 0 and len(verts) - edges // 2 + len(facets) == 2, "not a closed cell"
    return verts, facets


def polygon_order(points, nrm):
    """Corners of a strictly convex planar polygon counter-clockwise seen from outside (nrm the
    outward normal)."""
    poly, k = convex_chain(points, nrm)
    assert len(poly) == len(points), "facet corners not strictly convex"
    if nrm[k] < 0:
        poly.reverse()
    return poly


def mass(facets):
    """Exact volume and centroid of a closed convex polyhedron given by its facets."""
    r = facets[0][1][0]
    vol, mom = Fr(0), [Fr(0)] * 3
    for pl, on in facets:
        lp = polygon_order(on, pl[:3])
        a = lp[0]
        for s in range(1, len(lp) - 1):
            b, cc = lp[s], lp[s + 1]
            u = [a[t] - r[t] for t in range(3)]
            v = [b[t] - r[t] for t in range(3)]
            w = [cc[t] - r[t] for t in range(3)]
            det = (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0])
                   + u[2] * (v[0] * w[1] - v[1] * w[0]))
            vol += det
            for t in range(3):
                mom[t] += det * (r[t] + a[t] + b[t] + cc[t])
    return vol / 6, [m / (4 * vol) for m in mom]


# ----------------------------------------------------------------------------------------------
# rotations and the sieve size


def rot_int(a, b, c, d):
    """R(q) with integer entries, R(q) / |q|^2 the rotation v -> q v q* of q / |q|."""
    return (
        (a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)),
        (2 * (b * c + a * d), a * a - b * b + c * c - d * d, 2 * (c * d - a * b)),
        (2 * (b * d - a * c), 2 * (c * d + a * b), a * a - b * b - c * c + d * d),
    )


def sieve_frames():
    out = []
    for a in range(-3, 4):
        for b in range(-3, 4):
            for c in range(-3, 4):
                for d in range(-3, 4):
                    q = (a, b, c, d)
                    if not any(q) or math.gcd(math.gcd(a, b), math.gcd(c, d)) != 1:
                        continue
                    if next(x for x in q if x != 0) < 0:
                        continue
                    out.append(q)
    assert len(out) == 1120
    return out


FRAMES = sieve_frames()


def common_int(points):
    den = 1
    for p in points:
        for x in p:
            den = den * x.denominator // math.gcd(den, x.denominator)
    return [tuple(x.numerator * (den // x.denominator) for x in p) for p in points], den


def sieve(points):
    """(size, frame, widths ascending) over the 1120 frames; the first frame attaining the min."""
    ip, den = common_int(points)
    best = None  # (middle width numerator W, norm n): the width is W / (n den)
    for q in FRAMES:
        R = rot_int(*q)
        n = sum(x * x for x in q)
        ws = []
        for row in R:
            vals = [row[0] * p[0] + row[1] * p[1] + row[2] * p[2] for p in ip]
            ws.append(max(vals) - min(vals))
        ws.sort()
        if best is None or ws[1] * best[1] < best[0] * n:
            best = (ws[1], n, q, ws)
    _, n, q, ws = best
    return Fr(ws[1], n * den), q, [Fr(w, n * den) for w in ws]


def round32_up(x):
    """x > 0 rounded to a dyadic rational with 32 significant bits, nearest, ties up."""
    e = x.numerator.bit_length() - x.denominator.bit_length() - 32
    while True:  # find e with 2^31 <= x / 2^e < 2^32
        y = x / Fr(2) ** e
        if y < 2 ** 31:
            e -= 1
        elif y >= 2 ** 32:
            e += 1
        else:
            break
    m = math.floor(y + Fr(1, 2))
    return m * Fr(2) ** e


# ----------------------------------------------------------------------------------------------
# one grain


PARAMS = {"l_min", "scale", "max_rejections", "max_nuclei", "grading"}


def grain(case):
    seed = case["seed"]
    seed = int(seed) if isinstance(seed, str) else seed
    assert isinstance(seed, int) and 0 <= seed < 1 << 64
    prm = case.get("params", {})
    assert set(prm) <= PARAMS, prm
    l_min = number(prm.get("l_min", 1), "l_min")
    scale = [number(x, "scale") for x in prm.get("scale", [1, 1, 1])]
    max_rej = prm.get("max_rejections", 1000)
    max_nuc = prm.get("max_nuclei", 10000)
    grading = prm.get("grading")
    if grading is not None:
        lo, hi = (number(x, "grading") for x in grading)

    # 1-2: nuclei and the cell (grid coordinates; the point is 5 k / 2^24)
    pts = nuclei(seed, l_min, max_rej, max_nuc)
    verts, facets = voronoi_cell(pts)
    vol_g, cen_g = mass(facets)
    unit = Fr(5, GRID)

    # 4: the quaternion, from the second stream
    g2 = Xoshiro256StarStar(seed ^ ROTATION_SEED_XOR)
    while True:
        q = [g2.top(17) - (1 << 16) for _ in range(4)]
        n2 = sum(x * x for x in q)
        if 1 << 28 <= n2 <= 1 << 32:
            break
    R = rot_int(*q)

    def linear(v):  # steps 3-4: scale, then rotate (about the origin)
        s = [unit * v[t] * scale[t] for t in range(3)]
        return tuple(Fr(R[i][0] * s[0] + R[i][1] * s[1] + R[i][2] * s[2], 1) / n2
                     for i in range(3))

    rotated = [linear(v) for v in verts]

    # 5: grading
    if grading is None:
        target, t = None, Fr(1)
    else:
        k = g2.top(20)
        target = lo + (hi - lo) * (2 * k + 1) / Fr(2) ** 21
        s0 = sieve(rotated)[0]
        t = round32_up(target / s0)
        if not lo <= s0 * t <= hi:
            t = target / s0

    # 6: offset, the correctly rounded f64 of the exact centroid
    cen_rot = [x * t for x in linear(cen_g)]
    offset = [float(x) for x in cen_rot]
    off = [Fr(x) for x in offset]
    final = sorted(tuple(v[i] * t - off[i] for i in range(3)) for v in rotated)
    volume = vol_g * unit ** 3 * scale[0] * scale[1] * scale[2] * t ** 3
    centroid = [cen_rot[i] - off[i] for i in range(3)]
    size, frame, widths = sieve(final)

    gen = ('{"nuclei": %d, "quaternion": [%s], "target_sieve_size": %s, "size_factor": "%s", '
           '"offset": [%s], "sieve": {"size": "%s", "frame": [%s], "widths": [%s]}}' % (
               len(pts), ", ".join(str(x) for x in q),
               "null" if target is None else '"%s"' % rat(target), rat(t),
               ", ".join(f64(x) for x in offset), rat(size), ", ".join(str(x) for x in frame),
               ", ".join('"%s"' % rat(w) for w in widths)))
    vtext = ", ".join("[%s]" % ", ".join('"%s"' % rat(x) for x in v) for v in final)
    return ('{"id": %s, "status": "ok", "vertices": [%s], "volume": "%s", "centroid": [%s], '
            '"generator": %s}' % (json.dumps(case["id"]), vtext, rat(volume),
                                  ", ".join('"%s"' % rat(x) for x in centroid), gen))


def main(argv):
    if len(argv) != 2:
        raise SystemExit(__doc__)
    check_reference_vectors()
    with open(argv[0], encoding="utf-8") as fh:
        cases = json.load(fh)
    assert cases["format"] == "polyoracle-cases/1"
    lines = [grain(c) for c in cases["cases"] if c["op"] == "grain"]
    text = ('{"format": "polyoracle-oracle/1", "op": "grain", "source": "scripts/oracle/grain.py", '
            '"results": [\n' + ",\n".join(lines) + "\n]}\n")
    json.loads(text)  # well-formed
    with open(argv[1], "w", encoding="ascii", newline="\n") as fh:
        fh.write(text)


if __name__ == "__main__":
    main(sys.argv[1:])
