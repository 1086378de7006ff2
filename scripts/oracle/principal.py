#!/usr/bin/env python3
"""Independent oracle of the principal moments and axes of every polyhedron block.

usage: python3 scripts/oracle/principal.py GOLDEN_DIR OUT.json

GOLDEN_DIR is the repository's golden/ folder. Reads ONLY GOLDEN_DIR/cgal/*.json (the CGAL
oracle's results, whose exact `inertia` tests/golden.rs proves equal to golden/exact's); never
golden/exact, no polyoracle code. Python integers, fractions and mpmath only (mpmath gives
starting guesses; every answer is decided by exact integer signs).

For every result of every file (files sorted by name, results in order), every block holding an
exact `inertia` (found by walking the result: `polyhedron`, `below`, `above`, `pieces[k]`, ...,
in document order), with M the exact symmetric inertia, D the least common denominator of its
entries, A = D M (integer) and p(y) = det(y I - A) = y^3 - t y^2 + s y - d (integers); the
eigenvalues of M are those of A over D.

  repeated  exactly from the discriminant of p: zero iff an eigenvalue is repeated; a triple
            one iff A is a multiple of Id; a double root is r = (b c - 9 e) / (2 (3 c - b^2))
            (p = y^3 + b y^2 + c y + e), checked by p(r) = p'(r) = 0, the simple one t - 2 r.
            Repeated and rational eigenvalues are exact: their brackets are [x, x].
  moments   three distinct eigenvalues: guesses from mpmath's eigsy at P bits (P = 128, then
            doubled while the isolation fails); around guess k the dyadic bracket
            [g_k - h, g_k + h], h = 2^(e - P + 12), 2^e >= the largest guess. The three
            brackets are disjoint and ordered and p changes sign (exact integer evaluation)
            on each, so each holds exactly one root: bracket k holds the k-th smallest
            eigenvalue. A diagonal entry a_ii with p(a_ii) = 0 (an exact rational eigenvalue)
            replaces the bracket it falls in by [a_ii/D, a_ii/D]. Each bracket is then bisected
            (at the midpoint between the two f64 its ends round to when they are adjacent, so
            an eigenvalue exactly halfway between two f64 is found exactly) until both ends
            round to the same f64 (Python's float(Fraction): correctly rounded, ties to even):
            the correctly rounded moment f.
  brackets  written as a function of the eigenvalues alone, so that the file does not depend on
            mpmath's guesses (checked: other precision schedules give the same bytes): a
            repeated eigenvalue or an eigenvalue that is a diagonal entry, [x, x]; otherwise,
            for m = 1, 2, ... and g = ulp(f) / 2^m, [g j, g j] if the eigenvalue is g j
            exactly, else the cell [g j, g (j + 1)] holding it, the first whose two ends round
            to f and that holds no other eigenvalue (neighbouring cells may share an end, which
            is then no eigenvalue).
  axes      of a simple eigenvalue lambda (y = D lambda): adj(y Id - A) = p'(y) u u^T, u the
            unit eigenvector, so u_i^2 = Q_ii(y) / p'(y) and u_i u_j = Q_ij(y) / p'(y) with
            Q = adj(y Id - A) (entries quadratic, off-diagonal linear, in y). Over the
            eigenvalue's bracket (isolated at P = 128, 256, ..., 8192 bits) these quadratics
            are enclosed exactly (values at the ends and at the vertex), u_i^2 by interval
            division, |u_i| by integer square roots; |u_i| is certified when both ends of its
            enclosure round to the same f64, or when u_i = 0 exactly (Q_ii(y) = 0: y is a root
            of gcd(p, Q_ii), decided exactly on the isolating bracket). With i0 the first
            component whose certified f64 is non-zero (taken positive, the documented sign
            rule), the sign of every other non-zero component j is the exact sign of
            Q_i0j / p' on the bracket (certified when that linear form does not change sign
            there). An axis certified at no precision is written from mpmath's eigsy at the
            last precision, with axes_certified false. Repeated moments: axes null.

Output (polyoracle-oracle/1, one result per line):
  {"file": "hull", "id": "...", "block": "polyhedron" | "below" | "pieces[2]" | ...,
   "moments": [f64 x3] ascending, "brackets": [["p/q", "p/q"] x3] (exact bounds of each
   eigenvalue, both rounding to its moment), "repeated": "none" | "12" | "23" | "123" (which
   ascending moments are exactly equal, 1-based), "axes": [[f64 x3] | null x3] (row k the unit
   axis of moment k, first non-zero component positive, zeros +0.0), "axes_certified": [bool x3]}
"""

import glob
import json
import math
import os
import sys
from fractions import Fraction as Fr

import mpmath

sys.set_int_max_str_digits(0)

LEVELS = [128, 256, 512, 1024, 2048, 4096, 8192]  # MPFR-like precisions tried, in bits


def sgn(v):
    return (v > 0) - (v < 0)


def fr_of_mpf(x):
    """The exact dyadic value of an mpf."""
    sign, man, exp, _bc = x._mpf_
    if man == 0:
        return Fr(0)
    v = Fr(man << exp) if exp >= 0 else Fr(man, 1 << -exp)
    return -v if sign else v


def fstr(x):
    return f"{x.numerator}/{x.denominator}"


# ---------------------------------------------------------------------------------------------
# pairs (num, den), den > 0, unreduced: cheap exact rationals for comparisons


def pless(a, b):
    return a[0] * b[1] < b[0] * a[1]


def pfirst(vals, before):
    """The first of vals that no other value comes before."""
    m = vals[0]
    for v in vals[1:]:
        if before(v, m):
            m = v
    return m


def pmin(vals):
    return pfirst(vals, pless)


def pmax(vals):
    return pfirst(vals, lambda a, b: pless(b, a))


def pdiv(a, b):
    n, d = a[0] * b[1], a[1] * b[0]
    return (-n, -d) if d < 0 else (n, d)


def sqrt_bounds_f64(lo, hi, bits):
    """f64 roundings of a lower bound of sqrt(lo) and an upper bound of sqrt(hi) (pairs, hi >= 0,
    lo clamped at 0), each within 2^-bits of the square roots; equal (and exact) when lo = hi is
    the square of a dyadic of at most `bits` fractional bits."""
    s = bits
    if lo[0] <= 0:
        flo, exact_lo = 0.0, lo[0] == 0
        rl = 0
    else:
        num = lo[0] << (2 * s)
        rl_sq, rem = divmod(num, lo[1])
        rl = math.isqrt(rl_sq)
        exact_lo = rem == 0 and rl * rl == rl_sq
        flo = float(Fr(rl, 1 << s))
    num = hi[0] << (2 * s)
    rh_sq = -((-num) // hi[1])  # ceil
    rh = math.isqrt(rh_sq)
    if rh * rh != rh_sq:
        rh += 1
    fhi = float(Fr(rh, 1 << s))
    if lo == hi and exact_lo and rh == rl and rh_sq * hi[1] == num:
        return flo, flo
    return flo, fhi


# ---------------------------------------------------------------------------------------------
# one inertia tensor


class Tensor:
    def __init__(self, exact):
        m = [[Fr(x) for x in row] for row in exact]
        for i in range(3):
            for j in range(3):
                if m[i][j] != m[j][i]:
                    raise ValueError("inertia not symmetric")
        self.m = m
        den = 1
        for row in m:
            for x in row:
                den = den * x.denominator // math.gcd(den, x.denominator)
        self.D = den
        a = [[int(x * den) for x in row] for row in m]
        self.a = a
        self.t = a[0][0] + a[1][1] + a[2][2]
        self.s = (
            a[0][0] * a[1][1] - a[0][1] ** 2
            + a[0][0] * a[2][2] - a[0][2] ** 2
            + a[1][1] * a[2][2] - a[1][2] ** 2
        )
        self.d = (
            a[0][0] * (a[1][1] * a[2][2] - a[1][2] ** 2)
            - a[0][1] * (a[0][1] * a[2][2] - a[1][2] * a[0][2])
            + a[0][2] * (a[0][1] * a[1][2] - a[1][1] * a[0][2])
        )
        self.zero_cache = {}

    # p, p', Q at x = lambda (M's scale), y = D x; homogeneous integer values

    def p_sign(self, x):
        q = x.denominator
        n = self.D * x.numerator
        return sgn(((n - self.t * q) * n + self.s * q * q) * n - self.d * q * q * q)

    def p_int(self, y):
        return ((y - self.t) * y + self.s) * y - self.d

    def dp_pair(self, x):
        q = x.denominator
        n = self.D * x.numerator
        return ((3 * n - 2 * self.t * q) * n + self.s * q * q, q * q)

    def q_pair(self, i, j, x):
        """adj(y Id - A)_ij at y = D x, as a pair."""
        a = self.a
        q = x.denominator
        n = self.D * x.numerator
        if i == j:
            j1, l1 = [k for k in range(3) if k != i]
            v = (n - a[j1][j1] * q) * (n - a[l1][l1] * q) - a[j1][l1] ** 2 * q * q
        else:
            l1 = 3 - i - j
            v = a[i][j] * (n - a[l1][l1] * q) * q + a[i][l1] * a[j][l1] * q * q
        return (v, q * q)

    # ranges over a bracket [lo, hi] (Fractions, lo <= hi)

    def range_dp(self, lo, hi):
        vals = [self.dp_pair(lo), self.dp_pair(hi)]
        xv = Fr(self.t, 3 * self.D)
        if lo < xv < hi:
            vals.append((3 * self.s - self.t * self.t, 3))
        return pmin(vals), pmax(vals)

    def range_q(self, i, j, lo, hi):
        vals = [self.q_pair(i, j, lo), self.q_pair(i, j, hi)]
        if i == j:
            a = self.a
            j1, l1 = [k for k in range(3) if k != i]
            xv = Fr(a[j1][j1] + a[l1][l1], 2 * self.D)
            if lo < xv < hi:
                vals.append((-((a[j1][j1] - a[l1][l1]) ** 2 + 4 * a[j1][l1] ** 2), 4))
        return pmin(vals), pmax(vals)

    # exact zero of an eigenvector component

    def component_is_zero(self, k, i, lo, hi):
        """u_i = 0 exactly for the eigenvalue isolated by [lo, hi] (the only root of p there):
        Q_ii(y) = 0, i.e. y is a root of gcd(p, Q_ii)."""
        key = (k, i, lo, hi)
        if key in self.zero_cache:
            return self.zero_cache[key]
        a = self.a
        j1, l1 = [m for m in range(3) if m != i]
        q1 = -(a[j1][j1] + a[l1][l1])
        q0 = a[j1][j1] * a[l1][l1] - a[j1][l1] ** 2
        p2, p1, p0 = -self.t, self.s, -self.d
        c = p2 - q1
        r1 = p1 - q0 - q1 * c
        r0 = p0 - q0 * c

        def qv(y):  # Q_ii at a rational y (A's scale)
            return (y + q1) * y + q0

        def in_bracket(y):  # y in A's scale
            x = y / self.D
            return lo <= x <= hi

        if r1 == 0 and r0 == 0:
            disc = q1 * q1 - 4 * q0
            if disc == 0:
                res = in_bracket(Fr(-q1, 2))
            elif lo == hi:
                res = qv(lo * self.D) == 0
            else:
                sl, sh = sgn(qv(lo * self.D)), sgn(qv(hi * self.D))
                res = sl * sh <= 0
        elif r1 != 0:
            z = Fr(-r0, r1)
            res = qv(z) == 0 and in_bracket(z)
        else:
            res = False
        self.zero_cache[key] = res
        return res

    def certify_axis(self, k, lo, hi, bits):
        """The certified f64 unit eigenvector of the simple eigenvalue isolated by [lo, hi], or
        None when this bracket is too wide."""
        dlo, dhi = self.range_dp(lo, hi)
        if sgn(dlo[0]) != sgn(dhi[0]) or dlo[0] == 0:
            return None
        dsign = sgn(dlo[0])
        mags = []
        for i in range(3):
            qlo, qhi = self.range_q(i, i, lo, hi)
            cands = [pdiv(qv, dv) for qv in (qlo, qhi) for dv in (dlo, dhi)]
            ulo, uhi = pmin(cands), pmax(cands)
            if uhi[0] < 0:
                raise AssertionError("u_i^2 enclosure negative")
            flo, fhi = sqrt_bounds_f64(ulo, uhi, bits + 64)
            if flo == fhi:
                mags.append(flo)
            elif ulo[0] <= 0 and self.component_is_zero(k, i, lo, hi):
                mags.append(0.0)
            else:
                return None
        nz = [i for i in range(3) if mags[i] != 0.0]
        if not nz:
            raise AssertionError("zero eigenvector")
        i0 = nz[0]
        axis = [0.0, 0.0, 0.0]
        axis[i0] = mags[i0]
        for j in nz[1:]:
            qlo, qhi = self.range_q(i0, j, lo, hi)
            sl, sh = sgn(qlo[0]), sgn(qhi[0])
            if sl != sh or sl == 0:
                return None
            axis[j] = mags[j] if sl * dsign > 0 else -mags[j]
        return axis

    # eigenvalues

    def mp_matrix(self):
        return mpmath.matrix([[mpmath.mpf(x.numerator) / x.denominator for x in row] for row in self.m])

    def isolate(self, prec, exact_roots):
        """Three disjoint ordered brackets (lo, hi, sign p(lo)) each holding one eigenvalue, from
        eigsy at `prec` bits; None when the guesses do not isolate them."""
        mpmath.mp.prec = prec
        evals, evecs = mpmath.eigsy(self.mp_matrix())
        order = sorted(range(3), key=lambda c: evals[c])
        guesses = [evals[c] for c in order]
        vecs = [[evecs[r, c] for r in range(3)] for c in order]
        top = max(abs(g) for g in guesses)
        if top == 0:
            return None
        e = int(mpmath.floor(mpmath.log(top, 2))) + 1
        sh = e - prec + 12
        h = Fr(1 << sh) if sh >= 0 else Fr(1, 1 << -sh)
        out = []
        for g in guesses:
            gx = fr_of_mpf(g)
            hit = [r for r in exact_roots if abs(r - gx) <= h]
            if hit:
                out.append([hit[0], hit[0], 0])
                continue
            lo, hi = gx - h, gx + h
            slo, shi = self.p_sign(lo), self.p_sign(hi)
            if slo == 0:
                out.append([lo, lo, 0])
            elif shi == 0:
                out.append([hi, hi, 0])
            elif slo * shi < 0:
                out.append([lo, hi, slo])
            else:
                return None
        for k in range(2):
            if not out[k][1] < out[k + 1][0]:
                return None
        return out, vecs

    def refine_moment(self, br):
        lo, hi, slo = br
        while lo != hi:
            flo, fhi = float(lo), float(hi)
            if flo == fhi:
                break
            m = None
            nxt = math.nextafter(flo, math.inf)
            if fhi == nxt:
                b = (Fr(flo) + Fr(nxt)) / 2
                if lo < b < hi:
                    m = b
            if m is None:
                m = (lo + hi) / 2
            lo, hi = self.bisect(lo, hi, slo, m)
        return [lo, hi, slo if lo != hi else 0]

    def bisect(self, lo, hi, slo, m):
        """The half of the root bracket [lo, hi] (p's sign slo at lo) cut at m that holds the
        root: [m, m] when p(m) = 0."""
        sm = self.p_sign(m)
        if sm == 0:
            return m, m
        return (m, hi) if sm == slo else (lo, m)

    def holds_another(self, a, b, brs, k):
        """Whether [a, b] holds an eigenvalue other than the k-th (brs: isolating brackets of all
        three, narrowed in place as needed)."""
        if self.p_sign(a) == 0 or self.p_sign(b) == 0:
            return True  # the k-th eigenvalue is strictly inside: a or b is another one
        for j in range(3):
            if j == k:
                continue
            lo, hi, slo = brs[j]
            while not (hi < a or lo > b):
                if a < lo and hi < b:
                    return True
                lo, hi = self.bisect(lo, hi, slo, (lo + hi) / 2)
            brs[j] = [lo, hi, slo if lo != hi else 0]
        return False

    def canonical(self, lo, hi, slo, f, brs, k):
        """The bracket written for the k-th eigenvalue, isolated by [lo, hi], whose correctly
        rounded value is f; a function of the eigenvalues alone (not of the guesses): for
        m = 1, 2, ... and g = ulp(f) / 2^m, [g j, g j] if the eigenvalue is g j exactly, else
        the cell [g j, g (j + 1)] holding it, the first whose two ends round to f and that
        holds no other eigenvalue."""
        unit = Fr(math.ulp(f))
        m = 1
        while True:
            g = unit / (1 << m)
            if lo == hi:
                j = math.floor(lo / g)
                if j * g == lo:
                    return lo, lo
            else:
                while hi - lo > g:
                    mid = (lo + hi) / 2
                    sm = self.p_sign(mid)
                    if sm == 0:
                        lo = hi = mid
                        break
                    if sm == slo:
                        lo = mid
                    else:
                        hi = mid
                if lo == hi:
                    continue
                j = math.floor(lo / g)
                gp = (j + 1) * g
                if gp < hi:
                    sm = self.p_sign(gp)
                    if sm == 0:
                        lo = hi = gp
                        continue
                    if sm == slo:
                        lo, j = gp, j + 1
                    else:
                        hi = gp
            a, b = j * g, (j + 1) * g
            if float(a) == f and float(b) == f and not self.holds_another(a, b, brs, k):
                return a, b
            m += 1

    def principal(self):
        a, D = self.a, self.D
        b, c, e = -self.t, self.s, -self.d
        disc = 18 * b * c * e - 4 * b ** 3 * e + b * b * c * c - 4 * c ** 3 - 27 * e * e
        if disc < 0:
            raise AssertionError("symmetric matrix with a negative discriminant")
        if disc == 0:
            if a[0][1] == a[0][2] == a[1][2] == 0 and a[0][0] == a[1][1] == a[2][2]:
                r = Fr(a[0][0], D)
                return {"moments": [float(r)] * 3, "brackets": [[r, r]] * 3,
                        "repeated": "123", "axes": [None] * 3, "axes_certified": [False] * 3}
            r = Fr(b * c - 9 * e, 2 * (3 * c - b * b))
            if r.denominator != 1 or self.p_int(r.numerator) != 0:
                raise AssertionError("double root not found")
            rr = r.numerator
            if 3 * rr * rr - 2 * self.t * rr + self.s != 0:
                raise AssertionError("double root is not double")
            simple = self.t - 2 * rr
            if self.p_int(simple) != 0:
                raise AssertionError("simple root not found")
            xr, xs = Fr(rr, D), Fr(simple, D)
            axis = self.certify_axis(9, xs, xs, LEVELS[-1])
            if axis is None:
                raise AssertionError("exact axis of a rational simple eigenvalue uncertified")
            if xr < xs:
                return {"moments": [float(xr), float(xr), float(xs)],
                        "brackets": [[xr, xr], [xr, xr], [xs, xs]], "repeated": "12",
                        "axes": [None, None, axis], "axes_certified": [False, False, True]}
            return {"moments": [float(xs), float(xr), float(xr)],
                    "brackets": [[xs, xs], [xr, xr], [xr, xr]], "repeated": "23",
                    "axes": [axis, None, None], "axes_certified": [True, False, False]}
        # three simple eigenvalues
        exact_roots = sorted({Fr(a[i][i], D) for i in range(3) if self.p_int(a[i][i]) == 0})
        moments_br = None
        axes = [None] * 3
        last_vecs = None
        for prec in LEVELS:
            got = self.isolate(prec, exact_roots)
            if got is None:
                continue
            brs, last_vecs = got
            if moments_br is None:
                moments_br = [self.refine_moment(br) for br in brs]
            for k in range(3):
                if axes[k] is None:
                    axes[k] = self.certify_axis(k, brs[k][0], brs[k][1], prec)
            if all(ax is not None for ax in axes):
                break
        if moments_br is None:
            raise AssertionError("eigenvalues not isolated at %d bits" % LEVELS[-1])
        certified = [ax is not None for ax in axes]
        for k in range(3):
            if axes[k] is None:
                v = last_vecs[k]
                norm = mpmath.sqrt(sum(x * x for x in v))
                f = [float(x / norm) for x in v]
                first = next(x for x in f if x != 0.0)
                if first < 0:
                    f = [-x for x in f]
                axes[k] = [x if x != 0.0 else 0.0 for x in f]
        moments = [float(br[0]) for br in moments_br]
        brackets = []
        for k, (br, f) in enumerate(zip(moments_br, moments)):
            if br[0] == br[1] and br[0] in exact_roots:
                brackets.append([br[0], br[0]])
            else:
                others = [list(b) for b in moments_br]
                brackets.append(list(self.canonical(br[0], br[1], br[2], f, others, k)))
        return {"moments": moments, "brackets": brackets, "repeated": "none",
                "axes": axes, "axes_certified": certified}


# ---------------------------------------------------------------------------------------------


def blocks(value, path):
    """(path, block) for every dict holding an exact `inertia`, in document order."""
    if isinstance(value, dict):
        inertia = value.get("inertia")
        if isinstance(inertia, dict) and "exact" in inertia:
            yield path, value
            return
        for key, v in value.items():
            yield from blocks(v, key if not path else f"{path}.{key}")
    elif isinstance(value, list):
        for k, v in enumerate(value):
            yield from blocks(v, f"{path}[{k}]")


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: principal.py GOLDEN_DIR OUT.json")
    golden, out_path = sys.argv[1], sys.argv[2]
    lines = []
    for f in sorted(glob.glob(os.path.join(golden, "cgal", "*.json"))):
        name = os.path.splitext(os.path.basename(f))[0]
        with open(f) as fh:
            doc = json.load(fh)
        if doc.get("format") != "polyoracle-results/1":
            raise SystemExit(f"{f}: not polyoracle-results/1")
        for res in doc["results"]:
            for key, v in res.items():
                for path, block in blocks(v, key):
                    rec = Tensor(block["inertia"]["exact"]).principal()
                    out = {"file": name, "id": res["id"], "block": path,
                           "moments": rec["moments"],
                           "brackets": [[fstr(lo), fstr(hi)] for lo, hi in rec["brackets"]],
                           "repeated": rec["repeated"], "axes": rec["axes"],
                           "axes_certified": rec["axes_certified"]}
                    lines.append(json.dumps(out, separators=(", ", ": ")))
    text = ('{"format": "polyoracle-oracle/1", "op": "principal", '
            '"source": "scripts/oracle/principal.py", "results": [\n'
            + ",\n".join(lines) + "\n]}\n")
    with open(out_path, "w") as fh:
        fh.write(text)


if __name__ == "__main__":
    main()
