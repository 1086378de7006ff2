"""Exact geometry on integers and Fractions, independent of polyoracle's code, shared by the case
generator (scripts/cases/) and the Python oracle (scripts/oracle/): the exact value of an input
number, vectors, the affine rank, the canonical hull of golden/README.md (gift wrapping on integer
coordinates: vertices sorted, faces sorted by loop, loops counter-clockwise from outside starting
at their smallest index, edges as sorted (i, j) pairs, i < j), two hulls on one common integer
scaling (separating axes, the complete vertex enumeration of A n B) and the exact volume and
centroid of a hull. Standard library only.
"""

import math
from fractions import Fraction as Fr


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


def primitive_ints(v):
    g = 0
    for c in v:
        g = math.gcd(g, c)
    return tuple(c // g for c in v) if g else None


def face_polygon(ip, on, nrm):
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
            c = dot(h, ip[0])
            pos = neg = False
            for x in ip:
                v = dot(h, x) - c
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
            first = primitive_ints(tuple(h) + (-c,))
            break
        if first:
            break
    faces = {first: None}
    queue = [first]
    while queue:
        pl = queue.pop()
        nrm, d = pl[:3], pl[3]
        vals = [dot(nrm, x) + d for x in ip]
        assert max(vals) == 0
        poly = face_polygon(ip, [i for i in range(n) if vals[i] == 0], nrm)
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
                if rn is None or dot(rn, w) > 0:
                    r, rn = s, c
            key = primitive_ints(tuple(rn) + (-dot(rn, u),))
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
        out.append((primitive_ints((pl[0] * den, pl[1] * den, pl[2] * den, pl[3])), lp))
    out.sort(key=lambda t: t[1])
    hull = Hull([pts[i] for i in corners], out)
    HULL_CACHE[pts] = hull
    return hull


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
                key = primitive_ints(c)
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
        pa = [dot(n, x) for x in self.ia]
        pb = [dot(n, x) for x in self.ib]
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
        the other grain (complete: see scripts/cases/__init__.py on contact)."""
        pts = set()
        for mine, medges, other in ((self.ia, self.ha.edges, self.fb),
                                    (self.ib, self.hb.edges, self.fa)):
            sv = [[dot(n, x) + d for n, d in other] for x in mine]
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
            nd = dot(n, dvec)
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
