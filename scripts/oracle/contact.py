#!/usr/bin/env python3
"""Independent oracle of op `contact` (golden/README.md "Op `contact`", "Result of `contact`").

usage: python3 scripts/oracle/contact.py golden/cases/contact.json OUT.json

Written from the documentation and the paper's definitions alone (Python: fractions, mpmath);
it shares no code with polyoracle and never reads golden/exact. The exact helpers of
scripts/exact_hull.py (independent Python, shared with the case generator) are reused: the
canonical hull (gift wrapping on integer coordinates: vertices sorted, maximal faces sorted by
loop, loops counter-clockwise from outside starting at their smallest index, edges as sorted
(i, j) pairs, i < j) and the complete enumeration of the vertices of A n B (vertices of one grain
in the other, crossings of an edge of one grain with a face plane of the other).

Per case:
  status       degenerate (a grain has < 4 affinely independent points); else separated when a
               candidate separates strictly; else overlap when A n B has positive volume (the hull
               of its vertex enumeration is full-dimensional); else touching.
  search       the candidates in the documented order: the hint; the faces of A (A's face
               plane; B on its >= 0 side); the faces of B (the opposite of B's face plane; A on
               its <= 0 side); every edge of A with every edge of B (parallel pairs skipped but
               counted; the plane through A's edge with normal +-(u_A x u_B), the sign that puts
               A on its <= 0 side, if either does; then B on its >= 0 side); the hint not tested
               again in its place. Exact integer signs. The first strict candidate is
               `separated`; otherwise the first weak one (hint included) is `touching`.
               `candidates_tested` counts up to the reported one (all candidates when none is
               strict). For an overlap the whole search is run too and must find no weakly
               separating candidate (checked).
  touching     A n B's corners (kind vertex / edge / face by affine rank), sorted.
  intersection P_I = hull of the vertex enumeration of A n B: exact vertices (sorted), faces
               (loop, origin A / B / AB from exact plane equality), exact volume.
  shell_curve  edges of P_I whose two faces' origins include A and B respectively; exact
               squared lengths.
  covariance   sum L [(a a^T + b b^T)/3 + (a b^T + b a^T)/6] - (sum L) c c^T, which is translation
               invariant, evaluated on the endpoints translated exactly by the first curve vertex.
               When every squared length is a rational square the matrix is rational and is
               rounded exactly. Otherwise it is enclosed with mpmath interval arithmetic (inputs
               converted with outward rounding, sqrt(L^2) enclosed) at 256, 1024, 4096, 16384
               bits until both ends of every entry round to the same f64 (a zero entry is
               certified once its enclosure is inside (-2^-1075, 2^-1075)).
  normal       degenerate_curve: empty curve, or every curve vertex on one line (exact).
               planar curve (every curve vertex on one face plane of P_I, exact): that plane's
               unit normal, correctly rounded (exact zeros). Otherwise the eigenvector of the
               smallest eigenvalue of the exact covariance, certified at 256 ... 16384 bits:
               an approximate eigenpair (mu, x) from mpmath's eigsy at the midpoints; b between
               the two smallest approximate eigenvalues with det(b I - C) > 0 and b < tr(C) / 3
               proven on the interval matrix (so lambda_1 < b < lambda_2: the smallest eigenvalue
               is simple and mu < b); the residual r = C x - mu x over the interval matrix bounds
               the angle: sin(x, v_1) <= |r| / (|x| (b - mu)), so each component of the unit
               eigenvector lies in x_i/|x| +- sqrt(2) |r| / (|x| (b - mu)); certified when both
               ends of every component round to the same f64. A rational covariance whose
               smallest eigenvalue is exactly repeated (gcd of the characteristic polynomial and
               its derivative) is repeated_eigenvalue. Orientation: negated when n . (c_B - c_A)
               < 0 exactly on the rounded components, or when that product is 0 and the first
               non-zero component is negative (IEEE negation: -0.0). Fallbacks (degenerate_curve,
               repeated_eigenvalue): the correctly rounded unit vector along c_B - c_A (exact
               volume centroids), or A's first face's outward unit normal if they coincide; not
               re-oriented.
  normal_force k_n V_I times the exact unit vector behind the reported normal (same sign),
               enclosed and correctly rounded like the normal.
A value the escalation cannot certify is never guessed: its entry gets "uncertified" with an
outward-rounded f64 enclosure.

Output (polyoracle-oracle/1, one result per line, keys in this order):
  {"id", "status",
   separated / touching: "separating_plane": {"kind", "face" | "edge_a", "edge_b", "plane":
     [4 integer strings]}, "candidates_tested", touching only: "touching": {"kind", "points":
     [["p/q" x3], ...]};
   overlap: "candidates_tested", "intersection": {"vertices": [["p/q" x3], ...], "faces":
     [{"loop", "origin"}, ...], "volume": "p/q"}, "shell_curve": {"segments", "length_squared"},
     "covariance": {"f64": 3x3, "bits": certifying precision or null ("exact" when rational)},
     "normal": {"status", "f64": [x, y, z], "bits", "repeated": "exact" when proven exactly},
     "normal_force": {"f64": [x, y, z], "bits"} when k_n is given}
"""

import json
import math
import os
import sys
from fractions import Fraction as Fr

from mpmath import iv, mp

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import exact_hull as G  # noqa: E402  (exact, no polyoracle code: canonical hull, A n B vertices)
from common import char_coeffs, convex_chain  # noqa: E402

# Exact values of pieces of crushed grains run to thousands of digits (golden/cases/paper_peak.json).
sys.set_int_max_str_digits(0)

PRECISIONS = (256, 1024, 4096, 16384)


# ----------------------------------------------------------------------------------------------
# numbers


def parse_number(v):
    if isinstance(v, Fr):
        return v
    if isinstance(v, str):
        return Fr(v)
    raise TypeError(v)


def load_cases(path):
    with open(path, encoding="utf-8") as fh:
        return json.load(fh, parse_float=lambda s: Fr(float(s)), parse_int=lambda s: Fr(float(s)))


def rat(q):
    return f"{q.numerator}/{q.denominator}"


def fl(x):
    """An f64 for JSON: positive zero for a zero produced by rounding."""
    return x + 0.0


class precision:
    """Both mpmath contexts (intervals and the approximate eigen-solver) at `bits` bits."""

    def __init__(self, bits):
        self.bits = bits

    def __enter__(self):
        self.saved = (iv.prec, mp.prec)
        iv.prec = mp.prec = self.bits

    def __exit__(self, *exc):
        iv.prec, mp.prec = self.saved
        return False


def iv_frac(q):
    """An interval enclosing the rational q at the current iv precision."""
    q = Fr(q)
    if q.denominator == 1:
        return iv.mpf(q.numerator)
    return iv.mpf(q.numerator) / iv.mpf(q.denominator)


def _mpf_tuple_frac(t):
    sign, man, exp, bc = t
    if man == 0:
        if exp == 0 and bc == 0:
            return Fr(0)
        return None  # inf / nan
    v = Fr(man) * (Fr(2) ** exp) if exp >= 0 else Fr(man, 1 << -exp)
    return -v if sign else v


def iv_ends(x):
    a, b = x._mpi_
    return _mpf_tuple_frac(a), _mpf_tuple_frac(b)


def round_iv(x):
    """The f64 both ends of x round to (nearest, ties to even; a zero as +0.0), or None."""
    lo, hi = iv_ends(x)
    if lo is None or hi is None:
        return None
    try:
        f, g = float(lo), float(hi)
    except OverflowError:
        return None
    return fl(f) if f == g else None


def outward_f64(x):
    """[floor, ceil] of the interval x in f64 (for an uncertified entry)."""
    lo, hi = iv_ends(x)
    if lo is None or hi is None:
        return [None, None]
    f, g = float(lo), float(hi)
    if Fr(f) > lo:
        f = math.nextafter(f, -math.inf)
    if Fr(g) < hi:
        g = math.nextafter(g, math.inf)
    return [f, g]


# ----------------------------------------------------------------------------------------------
# exact geometry on Fractions


def sub(p, q):
    return (p[0] - q[0], p[1] - q[1], p[2] - q[2])


def cross(u, v):
    return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])


def dot(u, v):
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]


def primitive(v):
    """Positive rescaling of a non-zero rational vector to a primitive integer tuple."""
    w = G.primitive_int(v)
    assert w is not None, "a zero vector"
    return w


def volume_centroid(verts, faces):
    """Exact volume and centroid of a closed polyhedron (loops CCW from outside)."""
    p0 = verts[0]
    vol = Fr(0)
    acc = [Fr(0)] * 3
    for _, lp in faces:
        a = verts[lp[0]]
        for k in range(1, len(lp) - 1):
            b, c = verts[lp[k]], verts[lp[k + 1]]
            d = dot(sub(a, p0), cross(sub(b, p0), sub(c, p0)))
            if d == 0:
                continue
            vol += d
            for t in range(3):
                acc[t] += d * (p0[t] + a[t] + b[t] + c[t])
    cen = tuple(acc[t] / (4 * vol) for t in range(3))
    return vol / 6, cen


def affine_rank(points):
    return G.affine_rank([list(p) for p in points])


def polygon_corners(points):
    """The strictly extreme points of a planar convex point set (affine rank 2)."""
    pts = sorted(set(points))
    o = pts[0]
    nrm = None
    for p in pts[1:]:
        for q in pts[1:]:
            c = cross(sub(p, o), sub(q, o))
            if any(c):
                nrm = c
                break
        if nrm:
            break
    return sorted(set(convex_chain(pts, nrm)[0]))


def intersection_hull(pts, ha, hb):
    """The block of P_I = A n B from the exact vertex enumeration `pts` (a full-dimensional
    set): every facet of P_I lies on a face plane of A or of B, and such a plane is a facet's
    when the points on it span a polygon. -> (vertices sorted, [(plane, loop)] sorted by loop,
    origins)."""
    planes = {}
    for pl, _ in ha.faces:
        planes.setdefault(tuple(pl), set()).add("A")
    for pl, _ in hb.faces:
        planes.setdefault(tuple(pl), set()).add("B")
    pts = sorted(set(pts))
    found = []
    for pl in sorted(planes):
        vals = [pl[0] * p[0] + pl[1] * p[1] + pl[2] * p[2] + pl[3] for p in pts]
        assert all(v <= 0 for v in vals), "a point of A n B outside a face plane"
        on = [i for i, v in enumerate(vals) if v == 0]
        if len(on) < 3:
            continue
        poly = G.face_polygon(pts, on, pl[:3])  # strictly convex, CCW seen from outside
        if len(poly) >= 3:
            org = planes[pl]
            found.append((pl, poly, "AB" if len(org) == 2 else next(iter(org))))
    corners = sorted({i for _, poly, _ in found for i in poly})
    idx = {c: k for k, c in enumerate(corners)}
    faces = []
    for pl, poly, org in found:
        lp = [idx[i] for i in poly]
        m = lp.index(min(lp))
        faces.append((pl, lp[m:] + lp[:m], org))
    faces.sort(key=lambda t: t[1])
    # a closed surface: every directed edge once, its reverse once; Euler's formula
    directed = {(lp[k], lp[(k + 1) % len(lp)]) for _, lp, _ in faces for k in range(len(lp))}
    assert len(directed) == sum(len(lp) for _, lp, _ in faces)
    assert all((b, a) in directed for a, b in directed)
    assert len(corners) - len(directed) // 2 + len(faces) == 2
    return ([pts[i] for i in corners], [(pl, lp) for pl, lp, _ in faces],
            [org for _, _, org in faces])


# ----------------------------------------------------------------------------------------------
# separating-plane search (integer coordinates X = den x common to both grains)


class Search:
    def __init__(self, ha, hb):
        self.ha, self.hb = ha, hb
        self.pr = pr = G.Pair(ha, hb)
        self.den = pr.den
        self.ia, self.ib = pr.ia, pr.ib

    def candidates(self):
        for i in range(len(self.ha.faces)):
            yield ("face_a", i)
        for j in range(len(self.hb.faces)):
            yield ("face_b", j)
        for ea in self.ha.edges:
            for eb in self.hb.edges:
                yield ("edges", ea, eb)

    def test(self, cand):
        """(None | 'weak' | 'strict', plane as a primitive integer tuple or None)."""
        ia, ib, den = self.ia, self.ib, self.den
        if cand[0] == "face_a":
            pl = self.ha.faces[cand[1]][0]
            n, d = pl[:3], pl[3] * den
            lo = min(dot(n, x) for x in ib) + d  # A is on <= 0 by construction
            if lo < 0:
                return None, None
            return ("strict" if lo > 0 else "weak"), tuple(pl)
        if cand[0] == "face_b":
            pl = self.hb.faces[cand[1]][0]
            n, d = pl[:3], pl[3] * den
            lo = min(dot(n, x) for x in ia) + d  # opposite plane: A on <= 0 iff pl >= 0 on A
            if lo < 0:
                return None, None
            return ("strict" if lo > 0 else "weak"), tuple(-c for c in pl)
        (i, i2), (j, j2) = cand[1], cand[2]
        ua, ub = sub(ia[i2], ia[i]), sub(ib[j2], ib[j])
        c = cross(ua, ub)
        if not any(c):
            return "parallel", None
        h0 = dot(c, ia[i])
        pos = neg = False
        for x in ia:
            v = dot(c, x) - h0
            if v > 0:
                pos = True
            elif v < 0:
                neg = True
            if pos and neg:
                return None, None
        if pos:  # A on the >= 0 side of c: use -c
            c, h0 = tuple(-t for t in c), -h0
        lo = None
        for x in ib:
            v = dot(c, x) - h0
            if v < 0:
                return None, None
            if lo is None or v < lo:
                lo = v
        # plane c . X - h0 = 0 in X = den x:  (c den) . x - h0 = 0
        plane = primitive([Fr(t * den) for t in c] + [Fr(-h0)])
        return ("strict" if lo > 0 else "weak"), plane

    def run(self, hint):
        """(strict, first weak, count, total), each candidate as (cand, plane)."""
        order = list(self.candidates())
        total = len(order)
        count = 0
        weak = None
        if hint is not None:
            count += 1
            r, pl = self.test(hint)
            assert r != "parallel", "a parallel hint is an input error"
            if r == "strict":
                return (hint, pl), None, count, total
            if r == "weak":
                weak = (hint, pl)
        for cand in order:
            if cand == hint:
                continue
            count += 1
            r, pl = self.test(cand)
            if r == "strict":
                return (cand, pl), weak, count, total
            if r == "weak" and weak is None:
                weak = (cand, pl)
        assert count == total
        return None, weak, count, total


def parse_hint(h):
    if h is None:
        return None
    if h["kind"] in ("face_a", "face_b"):
        return (h["kind"], int(h["face"]))
    return ("edges", tuple(int(x) for x in h["edge_a"]), tuple(int(x) for x in h["edge_b"]))


def plane_json(cand, plane):
    out = {"kind": cand[0]}
    if cand[0] == "edges":
        out["edge_a"] = list(cand[1])
        out["edge_b"] = list(cand[2])
    else:
        out["face"] = cand[1]
    out["plane"] = [str(c) for c in plane]
    return out


# ----------------------------------------------------------------------------------------------
# covariance and normal


def is_square(q):
    n, d = q.numerator, q.denominator
    if n < 0:
        return None
    rn, rd = math.isqrt(n), math.isqrt(d)
    return Fr(rn, rd) if rn * rn == n and rd * rd == d else None


class Curve:
    """The shell curve's segments (endpoints translated by t), their weights and moments."""

    def __init__(self, segs):
        t = segs[0][0]
        self.segs = [(sub(a, t), sub(b, t), sub(b, a)) for a, b in segs]
        self.q = [dot(e, e) for _, _, e in self.segs]
        self.mid = [tuple((a[k] + b[k]) / 2 for k in range(3)) for a, b, _ in self.segs]
        self.w2 = [[[(a[i] * a[j] + b[i] * b[j]) / 3 + (a[i] * b[j] + b[i] * a[j]) / 6
                     for j in range(3)] for i in range(3)] for a, b, _ in self.segs]
        self.rational = all(is_square(q) is not None for q in self.q)

    def matrix_exact(self):
        roots = [is_square(q) for q in self.q]
        s0 = sum(roots, Fr(0))
        m = [sum((r * md[k] for r, md in zip(roots, self.mid)), Fr(0)) for k in range(3)]
        return [[sum((r * w[i][j] for r, w in zip(roots, self.w2)), Fr(0)) - m[i] * m[j] / s0
                 for j in range(3)] for i in range(3)]

    def matrix_iv(self):
        L = [iv.sqrt(iv_frac(q)) for q in self.q]
        s0 = iv.mpf(0)
        for x in L:
            s0 += x
        m = []
        for k in range(3):
            acc = iv.mpf(0)
            for x, md in zip(L, self.mid):
                if md[k]:
                    acc += x * iv_frac(md[k])
            m.append(acc)
        c = [[None] * 3 for _ in range(3)]
        for i in range(3):
            for j in range(i, 3):
                acc = iv.mpf(0)
                for x, w in zip(L, self.w2):
                    if w[i][j]:
                        acc += x * iv_frac(w[i][j])
                c[i][j] = c[j][i] = acc - m[i] * m[j] / s0
        return c


def char_poly(C):
    """Coefficients (a, b, c0) of det(l I - C) = l^3 + a l^2 + b l + c0 (exact)."""
    t, minors, det = char_coeffs(C)
    return -t, minors, -det


def poly_rem(p, q):
    """Remainder of p by q (coefficient lists, highest degree first, Fractions)."""
    p = list(p)
    while len(p) >= len(q) and any(p):
        f = p[0] / q[0]
        for k in range(len(q)):
            p[k] -= f * q[k]
        p.pop(0)
    while p and p[0] == 0:
        p.pop(0)
    return p


def smallest_repeated_exact(C):
    """True iff the smallest eigenvalue of the rational symmetric C is repeated (exact)."""
    a, b, c0 = char_poly(C)
    p = [Fr(1), a, b, c0]
    dp = [Fr(3), 2 * a, b]
    x, y = p, dp
    while y:
        x, y = y, poly_rem(x, y)
    g = x  # gcd, up to a constant
    if len(g) == 1:
        return False  # three simple roots
    if len(g) == 3:
        return True  # a triple root
    r = -g[1] / g[0]  # the double root; the simple one is s = -a - 2 r
    return r < -a - 2 * r


def iv_det3(M):
    return (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1])
            - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
            + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]))


def iv_lo(x):
    return iv_ends(x)[0]


def certainly_positive(x):
    lo = iv_lo(x)
    return lo is not None and lo > 0


def iv_mid(x):
    """An mpf near the middle of x (an approximation: only a starting point)."""
    lo, hi = iv_ends(x)
    m = (lo + hi) / 2
    return mp.mpf(m.numerator) / m.denominator


def eigvec_enclosure(C):
    """Enclosures of the unit eigenvector of the smallest eigenvalue of every symmetric matrix in
    the interval matrix C (the sign nearest the approximant), or None if not certified here."""
    A = mp.matrix(3, 3)
    for i in range(3):
        for j in range(3):
            A[i, j] = iv_mid(C[i][j])
    E, Q = mp.eigsy(A)
    order = sorted(range(3), key=lambda k: E[k])
    mu, l2 = E[order[0]], E[order[1]]
    if not l2 > mu:
        return None
    b = (mu + l2) / 2
    if not (b > mu and b < l2):
        return None
    bi = iv.mpf(b)
    M = [[(bi if i == j else 0) - C[i][j] for j in range(3)] for i in range(3)]
    pb = iv_det3(M)
    tr3 = (C[0][0] + C[1][1] + C[2][2]) / 3
    if not (certainly_positive(pb) and certainly_positive(tr3 - bi)):
        return None
    x = [iv.mpf(Q[k, order[0]]) for k in range(3)]
    mui = iv.mpf(mu)
    r2 = Fr(0)  # an upper bound of |C x - mu x|^2 over the interval matrix
    for i in range(3):
        lo, hi = iv_ends(C[i][0] * x[0] + C[i][1] * x[1] + C[i][2] * x[2] - mui * x[i])
        if lo is None or hi is None:
            return None
        r2 += max(abs(lo), abs(hi)) ** 2
    nx = iv.sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2])
    gap = bi - mui
    if not certainly_positive(gap):
        return None
    s = iv.sqrt(iv_frac(r2)) / (nx * gap)
    if not certainly_positive(iv.mpf(1) / 2 - s):
        return None
    rad = iv.sqrt(2) * s * iv.mpf([-1, 1])  # [-sqrt(2) s_hi, sqrt(2) s_hi]
    return [x[k] / nx + rad for k in range(3)]


def unit_iv(v):
    """Interval enclosures of v / |v| for a rational vector v (exact zeros stay exact)."""
    w = primitive(v)
    nn = iv.sqrt(iv.mpf(sum(c * c for c in w)))
    return [iv.mpf(0) if c == 0 else iv.mpf(c) / nn for c in w]


def round_vec(enc):
    out = [round_iv(x) for x in enc]
    return None if any(o is None for o in out) else out


def orient(n, dc):
    """The documented orientation rule on the rounded components (exact product): the non-zero
    components negated when n . (c_B - c_A) < 0, or when it is 0 and the first non-zero component
    is negative; zero components stay +0.0 (the eigenvector is defined only up to its sign, and
    an IEEE negation of the zeros would make their sign depend on which of +-u was rounded)."""
    p = sum((Fr(n[k]) * dc[k] for k in range(3)), Fr(0))
    neg = p < 0 or (p == 0 and next(x for x in n if x != 0) < 0)
    return ([fl(-x) if x != 0 else 0.0 for x in n], -1) if neg else (list(n), 1)


def rounded_normal(enc, kv, dc, oriented):
    """The correctly rounded unit vector enclosed by enc (oriented or not), and k_n V_I times the
    same signed unit vector when kv is given, at the current precision.
    -> (normal, force or None), or None when either does not round."""
    n = round_vec(enc)
    if n is None:
        return None
    sgn = 1
    if oriented:
        n, sgn = orient(n, dc)
    force = None
    if kv is not None:
        k = iv_frac(kv * sgn)
        force = round_vec([k * x for x in enc])
        if force is None:
            return None
    return n, force


def certify_unit(v, kv, dc, oriented):
    """Correctly rounded v/|v| (oriented or not), and k_n V_I times the same signed unit vector.
    -> (normal, force, bits) or None."""
    for bits in PRECISIONS:
        with precision(bits):
            r = rounded_normal(unit_iv(v), kv, dc, oriented)
            if r is not None:
                return r[0], r[1], bits
    return None


def fallback(cA, cB, ha, kv):
    d = sub(cB, cA)
    if not any(d):
        d = tuple(Fr(c) for c in ha.faces[0][0][:3])
    return certify_unit(d, kv, None, False)


def covariance(curve):
    """(3x3 f64, bits | 'exact', uncertified [(i, j, [lo, hi])])."""
    if curve.rational:
        C = curve.matrix_exact()
        return [[fl(float(C[i][j])) for j in range(3)] for i in range(3)], "exact", []
    for bits in PRECISIONS:
        with precision(bits):
            C = curve.matrix_iv()
            out = [[round_iv(C[i][j]) for j in range(3)] for i in range(3)]
            if all(x is not None for row in out for x in row):
                return out, bits, []
            if bits == PRECISIONS[-1]:
                unc = [(i, j, outward_f64(C[i][j])) for i in range(3) for j in range(3)
                       if out[i][j] is None]
                return out, None, unc
    raise AssertionError


def eigen_normal(curve, dc, kv):
    """-> ('ok', normal, force, bits) | ('repeated_eigenvalue', exact flag) | ('uncertified',)."""
    if curve.rational:
        Cx = curve.matrix_exact()
        if smallest_repeated_exact(Cx):
            return ("repeated_eigenvalue", "exact")
    for bits in PRECISIONS:
        with precision(bits):
            C = ([[iv_frac(Cx[i][j]) for j in range(3)] for i in range(3)] if curve.rational
                 else curve.matrix_iv())
            enc = eigvec_enclosure(C)
            if enc is None:
                continue
            r = rounded_normal(enc, kv, dc, True)
            if r is not None:
                return ("ok", r[0], r[1], bits)
    return ("uncertified",)


# ----------------------------------------------------------------------------------------------
# one case


def contact(case):
    A = [tuple(parse_number(c) for c in p) for p in case["a"]["vertices"]]
    B = [tuple(parse_number(c) for c in p) for p in case["b"]["vertices"]]
    out = {"id": case["id"]}
    ha, hb = G.canonical_hull([list(p) for p in A]), G.canonical_hull([list(p) for p in B])
    if ha is None or hb is None:
        out["status"] = "degenerate"
        return out
    hint = parse_hint(case.get("hint"))
    if hint is not None:  # the documented validity of a hint
        if hint[0] in ("face_a", "face_b"):
            assert 0 <= hint[1] < len((ha if hint[0] == "face_a" else hb).faces), "hint range"
        else:
            assert hint[1] in ha.edges and hint[2] in hb.edges, "hint edges"
    srch = Search(ha, hb)
    strict, weak, count, total = srch.run(hint)
    if strict is not None:
        out["status"] = "separated"
        out["separating_plane"] = plane_json(*strict)
        out["candidates_tested"] = count
        return out
    pts = [srch.pr.unscale(p) for p in srch.pr.common_points()]
    assert pts, "no separating candidate but no common point"
    rank = affine_rank(pts)
    if rank < 3:
        assert weak is not None, "zero-volume contact without a weakly separating candidate"
        out["status"] = "touching"
        out["separating_plane"] = plane_json(*weak)
        out["candidates_tested"] = count
        if rank == 0:
            corners = [pts[0]]
        elif rank == 1:
            corners = [min(pts), max(pts)]
        else:
            corners = polygon_corners(pts)
        out["touching"] = {"kind": G.KINDS[rank], "points": [[rat(c) for c in p] for p in corners]}
        return out
    assert weak is None, "overlapping grains with a weakly separating candidate"
    out["status"] = "overlap"
    out["candidates_tested"] = total
    V, faces, origins = intersection_hull(pts, ha, hb)
    vol_i, _ = volume_centroid(V, faces)
    out["intersection"] = {"vertices": [[rat(c) for c in p] for p in V],
                           "faces": [{"loop": lp, "origin": o}
                                     for (_, lp), o in zip(faces, origins)],
                           "volume": rat(vol_i)}
    # the shell curve
    edge_faces = {}
    for f, (_, lp) in enumerate(faces):
        for a, b in zip(lp, lp[1:] + lp[:1]):
            edge_faces.setdefault((min(a, b), max(a, b)), []).append(f)
    segs = []
    for e in sorted(edge_faces):
        f1, f2 = edge_faces[e]
        o1, o2 = origins[f1], origins[f2]
        if ("A" in o1 and "B" in o2) or ("B" in o1 and "A" in o2):
            segs.append(e)
    out["shell_curve"] = {"segments": [list(e) for e in segs],
                          "length_squared": [rat(dot(sub(V[j], V[i]), sub(V[j], V[i])))
                                             for i, j in segs]}
    _, cA = volume_centroid([tuple(p) for p in ha.verts], ha.faces)
    _, cB = volume_centroid([tuple(p) for p in hb.verts], hb.faces)
    dc = sub(cB, cA)
    kv = parse_number(case["k_n"]) * vol_i if "k_n" in case else None
    curve_pts = sorted({V[i] for e in segs for i in e})
    if not segs:
        out["covariance"] = {"f64": [[0.0] * 3 for _ in range(3)], "bits": "exact"}
    else:
        curve = Curve([(V[i], V[j]) for i, j in segs])
        cov, cbits, unc = covariance(curve)
        out["covariance"] = {"f64": cov, "bits": cbits}
        if unc:
            out["covariance"]["uncertified"] = [[i, j, enc] for i, j, enc in unc]
    normal = {}
    if not segs or affine_rank(curve_pts) <= 1:
        normal["status"] = "degenerate_curve"
        res = fallback(cA, cB, ha, kv)
    else:
        plane = None
        for pl, _ in faces:
            if all(dot(pl[:3], p) + pl[3] == 0 for p in curve_pts):
                plane = pl
                break
        if plane is not None:
            normal["status"] = "ok"
            normal["planar"] = True
            res = certify_unit(tuple(Fr(c) for c in plane[:3]), kv, dc, True)
        else:
            ev = eigen_normal(curve, dc, kv)
            if ev[0] == "ok":
                normal["status"] = "ok"
                res = ev[1:]
            elif ev[0] == "repeated_eigenvalue":
                normal["status"] = "repeated_eigenvalue"
                normal["repeated"] = ev[1]
                res = fallback(cA, cB, ha, kv)
            else:
                normal["status"] = "uncertified"
                res = fallback(cA, cB, ha, kv)
    assert res is not None, "a unit vector's rounding could not be certified"
    n, force, bits = res
    normal["f64"] = n
    normal["bits"] = bits
    out["normal"] = normal
    if kv is not None:
        out["normal_force"] = {"f64": force, "bits": bits}
    return out


def main(argv):
    if len(argv) != 2:
        raise SystemExit(__doc__)
    cases = load_cases(argv[0])
    assert cases["format"] == "polyoracle-cases/1"
    lines = []
    for case in cases["cases"]:
        assert case["op"] == "contact"
        G.HULL_CACHE.clear()
        lines.append(json.dumps(contact(case), separators=(", ", ": ")))
    text = ('{"format": "polyoracle-oracle/1", "op": "contact", '
            '"source": "scripts/oracle/contact.py", "results": [\n'
            + ",\n".join(lines) + "\n]}\n")
    with open(argv[1], "w", encoding="ascii", newline="\n") as fh:
        fh.write(text)


if __name__ == "__main__":
    main(sys.argv[1:])
