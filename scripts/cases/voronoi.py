"""golden/cases/voronoi.json: voronoi_cell, the box cut by the bisector half-spaces (exact, integer
arithmetic)."""

import math
import re
from fractions import Fraction as Fr
from random import Random

from exact_hull import affine_rank, canonical_hull, common_den, cross, dot, scale_int, sub, xpt

from .collect import File, emit_all
from .geometry import box_corners, matvec, quat_rotation
from .sampling import rand_frac, sphere_rational_points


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
    ni = dot(pi, pi)
    for j, pj in enumerate(P):
        if j == index or pj == pi:
            continue
        planes.append((2 * (pj[0] - pi[0]), 2 * (pj[1] - pi[1]), 2 * (pj[2] - pi[2]),
                       -(dot(pj, pj) - ni)))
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
                det = dot(ab, c[:3])
                if det == 0:
                    continue
                # Cramer: x = -(d_a (b x c) + d_b (c x a) + d_c (a x b)) / det
                bc, ca = cross(b[:3], c[:3]), cross(c[:3], a[:3])
                N = [-(a[3] * bc[t] + b[3] * ca[t] + c[3] * ab[t]) for t in range(3)]
                if det < 0:
                    N, dd = [-x for x in N], -det
                else:
                    dd = det
                if all(dot(p[:3], N) + p[3] * dd <= 0 for p in planes):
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
