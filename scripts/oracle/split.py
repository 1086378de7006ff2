#!/usr/bin/env python3
"""Independent oracle for op `split` (golden/README.md, section "Op `split`"; the paper's eqs. (2),
(3) and section 4).

    python3 scripts/oracle/split.py golden/cases/split.json OUT.json

Reads the case file and writes `polyoracle-oracle/1` (one result per line) computed from the
documented definitions alone: Python's `fractions` for everything exact, `mpmath` interval
arithmetic (`mpmath.iv`, directed rounding) for what is not. No polyoracle code and no
golden/exact file is read. The exact hull, volume and centroid of the grain come from
scripts/exact_hull.py (gift wrapping on integer coordinates, independent of the Rust code).

What is computed per case, and how it is certified:
- grain volume and centroid: exact, and their correctly rounded f64 (Python's float(Fraction) is
  correctly rounded);
- stress sigma = (1/V) sym(sum_c l_c F_c^T), l_c = point - centroid: exact;
- principal values: the characteristic polynomial p(x) = x^3 - t x^2 + s x - d in Fractions;
  repeated roots from its discriminant and gcd(p, p') (then every root is rational and exact);
  rational roots of a polynomial with distinct roots by the rational root theorem (c3 x is an
  integer for a root x of the primitive integer polynomial with leading coefficient c3, tested
  exactly for the integers in a verified bracket of width < 1/c3); irrational roots in exact
  rational brackets (three disjoint brackets, each with a sign change of p: one root in each),
  from mpmath guesses verified exactly. The reported bracket is canonical: the cell of the dyadic
  grid of spacing ulp/2^12 (2^24, ...) containing the root, located by exact signs of p, fine
  enough that both ends round to the same f64; that f64 is then the correctly rounded value.
- sigma_e, f_t (and tau_max's sigma_n, f_n): exact when rational (decided from which eigenvalues
  are rational; f_t is rational only for alpha = 0, as pi^(alpha/3) is transcendental otherwise);
  else enclosed (eigenvalue brackets in Fractions, f_t in mpmath.iv with iv.pi) at 64, 128, ...,
  16384 bits until both ends round to one f64 (`certified`), the von Mises root exactly from its
  rational square;
- the decision sigma_e > f_t (strict): exactly when both are rational, else from the enclosures
  once they separate (never equal: one side is transcendental or irrational); `null` if they
  never separate by 16384 bits. tau_max: the shear test first, then the normal test, the normal
  plane's axis from the exact sign of sigma_I + sigma_III = t - sigma_II;
- directions: repeated values by the documented exact construction (rational vectors, their
  normalised components sign * sqrt(rational) rounded exactly); a rational simple value by the
  exact null vector of sigma - lambda I; an irrational one by a cross product of two rows of
  sigma - lambda I as polynomials in lambda, reduced exactly modulo lambda's minimal polynomial
  (exactly zero components are known exactly), evaluated in intervals and normalised; signed so
  that the first non-zero f64 component is positive;
- planes: n = e_I +- e_III (tau_max: e_I + e_III, e_I or e_III) rounded component-wise (exactly
  for commensurable surds, else from intervals), the plane n~ . x - n~ . c~ = 0 with c~ the
  correctly rounded centroid, primitive integers; cut_planes moved by -+ (gap/2) |n|~, |n|~ the
  exactly rounded sqrt of the exact n~ . n~.
Where a value could not be certified its `certified` flag is false (none in the golden data).
"""

import json
import math
import os
import re
import struct
import sys
from fractions import Fraction as F

from mpmath import iv, libmp, mp

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
sys.dont_write_bytecode = True
import exact_hull  # noqa: E402  (exact hull, volume and centroid; no polyoracle code)
from common import char_coeffs  # noqa: E402

SCHEDULE = [64 << k for k in range(9)]  # 64 .. 16384 bits
MAX_BITS = SCHEDULE[-1]
DEFAULT_STRENGTH = {"f0": F(500000000), "r0": F(1, 1000), "alpha": F(1)}
YADE_GAP = F(1, 50000000)
RATIONAL = re.compile(r"^-?[0-9]+(/[0-9]+)?$")


# ----------------------------------------------------------------------------------------------
# numbers


def number(v, what):
    """An input number: a Fraction from the JSON parser (the f64 of the text), or a rational string."""
    if isinstance(v, F):
        return v
    if isinstance(v, str) and RATIONAL.match(v):
        q = F(v)
        return q
    raise ValueError(f"{what}: not a number: {v!r}")


def qs(x):
    """Output rational "p/q"."""
    return f"{x.numerator}/{x.denominator}"


def f64(x):
    """Correctly rounded f64 of a Fraction (never -0.0)."""
    y = float(x)
    return 0.0 if y == 0 else y


def ulp_even(x):
    return struct.unpack("<q", struct.pack("<d", x))[0] & 1 == 0


def round_by_cmp(cmp, g):
    """Correctly rounded f64 (ties to even) of a real value v known through cmp(x) = sign(v - x)
    for rational x, starting from the guess g (an f64 near v)."""
    g = float(g)
    while True:
        lo, hi = math.nextafter(g, -math.inf), math.nextafter(g, math.inf)
        mlo, mhi = (F(lo) + F(g)) / 2, (F(g) + F(hi)) / 2
        c = cmp(mlo)
        if c < 0:
            g = lo
            continue
        if c == 0:
            return g if ulp_even(g) else lo
        c = cmp(mhi)
        if c > 0:
            g = hi
            continue
        if c == 0:
            return g if ulp_even(g) else hi
        return 0.0 if g == 0 else g


def sgn(x):
    return (x > 0) - (x < 0)


def round_signed_sqrt(sign, q):
    """Correctly rounded f64 of sign * sqrt(q), q >= 0 rational (exact comparisons of squares)."""
    if q == 0 or sign == 0:
        return 0.0
    n, d = q.numerator, q.denominator
    k = max(0, 70 - (n.bit_length() - d.bit_length()) // 2)
    r = math.isqrt((n << (2 * k)) // d)
    g = float(F(r, 1 << k))

    def cmp(x):  # sign(sqrt(q) - x) for the magnitude
        if x <= 0:
            return 1
        return sgn(q - x * x)

    m = round_by_cmp(cmp, g)
    return m if sign > 0 else -m


def is_square(q):
    """sqrt(q) as a Fraction when q >= 0 is the square of a rational, else None."""
    if q < 0:
        return None
    a, b = math.isqrt(q.numerator), math.isqrt(q.denominator)
    if a * a == q.numerator and b * b == q.denominator:
        return F(a, b)
    return None


def raw_to_fr(raw):
    """The exact value of an mpmath raw mpf tuple (finite)."""
    if raw == libmp.fzero:
        return F(0)
    if raw in (libmp.finf, libmp.fninf, libmp.fnan):
        raise ArithmeticError("non-finite interval end")
    s, man, e, _ = raw
    v = F(man) * (F(2) ** e)
    return -v if s else v


def ivq(x):
    """Interval enclosing the Fraction x at the current iv precision (outward rounding)."""
    p = iv.prec + 8
    a = libmp.from_rational(x.numerator, x.denominator, p, "f")
    b = libmp.from_rational(x.numerator, x.denominator, p, "c")
    return iv.make_mpf((a, b))


def ends(y):
    a, b = y._mpi_
    return raw_to_fr(a), raw_to_fr(b)


def round_interval(lo, hi):
    """(f64, certified) of a value in [lo, hi] (Fractions): certified when both ends round to one
    f64; else the f64 nearest to the midpoint."""
    try:
        a, b = f64(lo), f64(hi)
    except OverflowError:  # an enclosure too wide to mean anything yet
        return None, False
    if a == b:
        return a, True
    return f64((lo + hi) / 2), False


def mpf_to_fr(x):
    return raw_to_fr(x._mpf_)


# ----------------------------------------------------------------------------------------------
# polynomials (lists of Fractions, lowest degree first)


def ptrim(a):
    a = list(a)
    while a and a[-1] == 0:
        a.pop()
    return a


def pmul(a, b):
    if not a or not b:
        return []
    out = [F(0)] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            out[i + j] += x * y
    return ptrim(out)


def psub(a, b):
    n = max(len(a), len(b))
    return ptrim([(a[i] if i < len(a) else 0) - (b[i] if i < len(b) else 0) for i in range(n)])


def pmod(a, m):
    a = ptrim(a)
    m = ptrim(m)
    while len(a) >= len(m):
        f = a[-1] / m[-1]
        sh = len(a) - len(m)
        a = ptrim([a[i] - (f * m[i - sh] if i >= sh else 0) for i in range(len(a))])
    return a


def pdivexact(a, m):
    """a / m for a polynomial m dividing a."""
    a = ptrim(a)
    m = ptrim(m)
    q = [F(0)] * (len(a) - len(m) + 1)
    while len(a) >= len(m) and a:
        f = a[-1] / m[-1]
        sh = len(a) - len(m)
        q[sh] = f
        a = ptrim([a[i] - (f * m[i - sh] if i >= sh else 0) for i in range(len(a))])
    assert not a
    return q


def pgcd(a, b):
    a, b = ptrim(a), ptrim(b)
    while b:
        a, b = b, pmod(a, b)
    return [c / a[-1] for c in a]


def peval(a, x):
    r = F(0)
    for c in reversed(a):
        r = r * x + c
    return r


def peval_iv(a, x):
    r = iv.mpf(0)
    for c in reversed(a):
        r = r * x + ivq(c)
    return r


# ----------------------------------------------------------------------------------------------
# eigenvalues


class Eigen:
    """The exact eigenvalues of a rational symmetric 3x3 matrix, descending."""

    def __init__(self, m):
        self.m = m
        t, s, d = char_coeffs(m)
        self.t, self.s, self.d = t, s, d
        self.p = [-d, s, -t, F(1)]  # x^3 - t x^2 + s x - d
        disc = 18 * t * s * d - 4 * t ** 3 * d + t * t * s * s - 4 * s ** 3 - 27 * d * d
        assert disc >= 0, "a real symmetric matrix has real eigenvalues"
        self.exact = [None, None, None]  # exact rational values when rational
        self.cache = {}
        if disc == 0:
            g = pgcd(self.p, [s, -2 * t, F(3)])
            if len(g) == 3:  # gcd (x - r)^2: p = (x - r)^3
                r = t / 3
                assert all(m[i][j] == (r if i == j else 0) for i in range(3) for j in range(3))
                self.exact = [r, r, r]
                self.repeated = "I=II=III"
            else:
                assert len(g) == 2, g
                r = -g[0]
                simple = t - 2 * r
                assert peval(self.p, r) == 0 and peval(self.p, simple) == 0 and simple != r
                if simple > r:
                    self.exact = [simple, r, r]
                    self.repeated = "II=III"
                else:
                    self.exact = [r, r, simple]
                    self.repeated = "I=II"
            self.double = r
            self.minpoly = [None, None, None]
            return
        self.repeated = "none"
        # the primitive integer polynomial's leading coefficient c3
        den = 1
        for c in self.p:
            den = den * c.denominator // math.gcd(den, c.denominator)
        ints = [int(c * den) for c in self.p]
        g = 0
        for c in ints:
            g = math.gcd(g, abs(c))
        c3 = ints[3] // g
        # |lambda| <= |sigma|_F < 2^scale_bits (fro2 = n / d < 2^(bits(n) - bits(d) + 1))
        fro2 = sum(m[i][j] ** 2 for i in range(3) for j in range(3))
        self.scale_bits = (fro2.numerator.bit_length() - fro2.denominator.bit_length()) // 2 + 1
        pr = c3.bit_length() + 64
        br = self.verified(pr, need_width=F(1, 2 * c3))
        for k in range(3):
            lo, hi = br[k]
            for n in range(math.ceil(lo * c3), math.floor(hi * c3) + 1):
                if peval(self.p, F(n, c3)) == 0:
                    self.exact[k] = F(n, c3)
        rats = [x for x in self.exact if x is not None]
        assert len(rats) != 2, "two rational roots make the third rational"
        self.minpoly = [None, None, None]
        for k in range(3):
            if self.exact[k] is not None:
                continue
            if len(rats) == 0:
                self.minpoly[k] = self.p
            else:
                self.minpoly[k] = pdivexact(self.p, [-rats[0], F(1)])
        # from now on the brackets of the rational roots are the points themselves
        self.base_prec = max(self.cache)
        self.cache = {self.base_prec: [(x, x) if x is not None else b
                                       for x, b in zip(self.exact, self.cache[self.base_prec])]}

    def sign_p(self, x):
        return sgn(peval(self.p, x))

    def guesses(self, prec):
        mp.prec = prec + 40
        a = mp.matrix([[mp.mpf(x.numerator) / x.denominator for x in row] for row in self.m])
        e = mp.eigsy(a, eigvals_only=True)
        return sorted((mpf_to_fr(e[i]) for i in range(3)), reverse=True)

    def verified(self, prec, need_width=None):
        """Exact isolating brackets, descending (degenerate [r, r] for the exact rational roots),
        of absolute width about 2^(scale_bits - prec)."""
        while True:
            if prec in self.cache:
                return self.cache[prec]
            br = self._try(prec)
            if br is not None and (need_width is None or
                                   all(hi - lo < need_width for lo, hi in br)):
                self.cache[prec] = br
                return br
            prec *= 2
            assert prec <= 1 << 22, "eigenvalues not isolated"

    def _try(self, prec):
        g = self.guesses(prec)
        delta = F(2) ** (self.scale_bits - prec)
        br = []
        for k in range(3):
            if self.exact[k] is not None:
                br.append((self.exact[k], self.exact[k]))
                continue
            lo, hi = g[k] - delta, g[k] + delta
            a, b = self.sign_p(lo), self.sign_p(hi)
            if a == 0 or b == 0 or a == b:
                return None
            br.append((lo, hi))
        for k in range(2):
            if not br[k + 1][1] < br[k][0]:
                return None
        return br

    def brackets(self, prec):
        if self.repeated != "none":
            return [(x, x) for x in self.exact]
        return self.verified(max(prec, self.base_prec))

    def cmp(self, k, x):
        """sign(lambda_k - x), exactly."""
        if self.exact[k] is not None:
            return sgn(self.exact[k] - x)
        lo, hi = self.brackets(0)[k]
        if x <= lo:
            return 1
        if x >= hi:
            return -1
        sx = self.sign_p(x)
        if sx == 0:
            raise AssertionError("rational point inside an irrational root's bracket is a root")
        return 1 if sx == self.sign_p(lo) else -1

    def value(self, k):
        """(exact or None, f64, [lo, hi]) for eigenvalue k: the f64 correctly rounded, the bracket
        the canonical dyadic grid cell (both ends rounding to that f64)."""
        if self.exact[k] is not None:
            x = self.exact[k]
            return x, f64(x), (x, x)
        lo, hi = self.brackets(0)[k]
        v = round_by_cmp(lambda x: self.cmp(k, x), f64((lo + hi) / 2))
        e = max(math.frexp(v)[1], -1021) if v != 0 else -1021  # ulp(v) = 2^(e - 53)
        shift = 12
        while True:
            sp = F(2) ** (e - 53 - shift)
            # the cell [j sp, (j + 1) sp] holding the root, by bisection on j (the irrational
            # root is on no grid point): j sp < lambda < jh sp
            j, jh = math.floor(lo / sp), math.ceil(hi / sp)
            if j * sp == lo:
                j -= 1
            if jh * sp == hi:
                jh += 1
            while jh - j > 1:
                mid = (j + jh) // 2
                if self.cmp(k, mid * sp) > 0:
                    j = mid
                else:
                    jh = mid
            a, b = j * sp, (j + 1) * sp
            assert self.cmp(k, a) > 0 > self.cmp(k, b)
            if f64(a) == v and f64(b) == v:
                return None, v, (a, b)
            shift += 12


# ----------------------------------------------------------------------------------------------
# strength


def strength(st, vol, prec):
    """f_t = f0 (r0 / r_eq)^alpha, r_eq = (3 V / (4 pi))^(1/3): (exact or None, [lo, hi])."""
    f0, r0, alpha = st["f0"], st["r0"], st["alpha"]
    if alpha == 0:
        return f0, (f0, f0)
    iv.prec = prec
    req3 = ivq(3 * vol) / (4 * iv.pi)  # r_eq^3
    ln = iv.log(ivq(r0)) - iv.log(req3) / 3
    y = ivq(f0) * iv.exp(ivq(alpha) * ln)
    lo, hi = ends(y)
    assert 0 < lo <= hi
    return None, (lo, hi)


# ----------------------------------------------------------------------------------------------
# certified scalar quantities


def round_on_schedule(bounds, what):
    """(f64, True) at the first precision of the schedule where the enclosure bounds(prec) = (lo,
    hi) (None: no enclosure at prec) rounds to one f64; else (the last rounding found, False)."""
    v = None
    for prec in SCHEDULE:
        b = bounds(prec)
        if b is None:
            continue
        w, ok = round_interval(*b)
        if ok:
            return w, True
        v = w if w is not None else v
    assert v is not None, f"{what} not resolved at the highest precision"
    return v, False


class Quantity:
    """A real value given by an exact rational (when rational) or by enclosures at a precision;
    rounded (certified) at the first precision of the schedule where the enclosure allows."""

    def __init__(self, exact=None, enclose=None):
        self.exact = exact
        self.enclose = enclose  # prec -> (lo, hi) Fractions

    def rounded(self):
        if self.exact is not None:
            return f64(self.exact), True
        return round_on_schedule(self.enclose, "value")

    def json(self):
        v, ok = self.rounded()
        return {"exact": None if self.exact is None else qs(self.exact), "f64": v,
                "certified": ok}


class SqrtQuantity(Quantity):
    """sqrt(q) for an exact rational q >= 0: rounded exactly."""

    def __init__(self, q):
        r = is_square(q)
        super().__init__(exact=r, enclose=None)
        self.q = q

    def rounded(self):
        return round_signed_sqrt(1, self.q), True

    def bounds(self, prec):
        """Rational bounds of sqrt(q), relative width about 2^-prec."""
        if self.exact is not None:
            return self.exact, self.exact
        n, d = self.q.numerator, self.q.denominator
        k = max(0, prec - (n.bit_length() - d.bit_length()) // 2)
        r = math.isqrt((n << (2 * k)) // d)
        return F(r, 1 << k), F(r + 1, 1 << k)


def greater(x, y):
    """Certified x > y for Quantities (strict): True, False, or None when the enclosures never
    separate up to MAX_BITS. Exact when both are rational."""
    if x.exact is not None and y.exact is not None:
        return x.exact > y.exact
    for prec in SCHEDULE:
        xl, xh = x.bounds(prec) if isinstance(x, SqrtQuantity) else (
            (x.exact, x.exact) if x.exact is not None else x.enclose(prec))
        yl, yh = (y.exact, y.exact) if y.exact is not None else y.enclose(prec)
        if xl > yh:
            return True
        if xh < yl:
            return False
    return None


# ----------------------------------------------------------------------------------------------
# directions


class Comp:
    """One component of a unit direction: exactly zero, or sign * sqrt(q) with q rational
    (`surd`), or an algebraic value known through interval enclosures (`enc`: prec -> iv)."""

    def __init__(self, zero=False, surd=None, enc=None):
        self.zero, self.surd, self.enc = zero, surd, enc

    def neg(self):
        if self.zero:
            return self
        if self.surd is not None:
            return Comp(surd=(-self.surd[0], self.surd[1]))
        enc = self.enc

        def neg(prec):
            x = enc(prec)
            return None if x is None else -x

        return Comp(enc=neg)

    def interval(self, prec):
        iv.prec = prec
        if self.zero:
            return iv.mpf(0)
        if self.surd is not None:
            s, q = self.surd
            r = iv.sqrt(ivq(q))
            return r if s > 0 else -r
        return self.enc(prec)

    def rounded(self):
        if self.zero:
            return 0.0, True
        if self.surd is not None:
            return round_signed_sqrt(*self.surd), True

        def bounds(prec):
            x = self.interval(prec)
            return None if x is None else ends(x)

        return round_on_schedule(bounds, "direction")


def comp_sum(a, b, sign):
    """a + sign * b as a Comp (exact when both are surds and commensurable)."""
    if sign < 0:
        b = b.neg()
    if a.zero:
        return b
    if b.zero:
        return a
    if a.surd is not None and b.surd is not None:
        (sa, qa), (sb, qb) = a.surd, b.surd
        rho = is_square(qb / qa)  # sqrt(qb) = rho sqrt(qa)
        if rho is not None:
            c = sa + sb * rho  # value sqrt(qa) * c
            if c == 0:
                return Comp(zero=True)
            return Comp(surd=(sgn(c), qa * c * c))

    def enc(prec):
        x, y = a.interval(prec), b.interval(prec)
        return None if x is None or y is None else x + y

    return Comp(enc=enc)


def unit_surds(v):
    """The unit vector of a non-zero rational vector as surd Comps."""
    n2 = sum(x * x for x in v)
    assert n2 > 0
    return [Comp(zero=True) if x == 0 else Comp(surd=(sgn(x), x * x / n2)) for x in v]


def cross(u, v):
    return [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]


def rational_null_vector(m, lam):
    """A non-zero rational vector spanning the null space of m - lam I (rank 2)."""
    a = [[m[i][j] - (lam if i == j else 0) for j in range(3)] for i in range(3)]
    for i, j in ((0, 1), (0, 2), (1, 2)):
        c = cross(a[i], a[j])
        if any(c):
            return c
    raise AssertionError("eigenvalue of multiplicity > 1 where a simple one was expected")


def algebraic_direction(m, eig, k):
    """The unit eigenvector of the irrational simple eigenvalue k: components as Comps."""
    mu = eig.minpoly[k]
    rows = [[ptrim([m[i][j], F(-1)] if i == j else [m[i][j]]) for j in range(3)]
            for i in range(3)]
    best = None
    for i, j in ((0, 1), (0, 2), (1, 2)):
        ri, rj = rows[i], rows[j]
        comps = []
        for c in range(3):
            a, b = (c + 1) % 3, (c + 2) % 3
            comps.append(pmod(psub(pmul(ri[a], rj[b]), pmul(ri[b], rj[a])), mu))
        if not any(comps):
            continue
        lo, hi = eig.brackets(0)[k]
        mid = (lo + hi) / 2
        norm = sum(float(peval(c, mid)) ** 2 for c in comps)
        if best is None or norm > best[0]:
            best = (norm, comps)
    assert best is not None
    comps = best[1]
    cache = {}

    def unit(prec):
        if prec not in cache:
            iv.prec = prec
            lo, hi = eig.brackets(prec)[k]
            lam = iv.make_mpf((libmp.from_rational(lo.numerator, lo.denominator, prec + 8, "f"),
                               libmp.from_rational(hi.numerator, hi.denominator, prec + 8, "c")))
            v = [peval_iv(c, lam) if c else iv.mpf(0) for c in comps]
            n2 = v[0] ** 2 + v[1] ** 2 + v[2] ** 2
            if not n2.a > 0:  # not resolved at this precision
                cache[prec] = None
            else:
                n = iv.sqrt(n2)
                cache[prec] = [x / n for x in v]
        return cache[prec]

    def enc(prec, c):
        u = unit(prec)
        return None if u is None else u[c]

    return [Comp(zero=True) if not comps[c] else Comp(enc=lambda prec, c=c: enc(prec, c))
            for c in range(3)]


def directions(m, eig):
    """Rows e_I, e_II, e_III as Comps, signed (first non-zero f64 component positive), and their
    f64 values with certification flags."""
    rep = eig.repeated
    if rep == "I=II=III":
        dirs = [unit_surds([F(1), F(0), F(0)]), unit_surds([F(0), F(1), F(0)]),
                unit_surds([F(0), F(0), F(1)])]
    elif rep in ("I=II", "II=III"):
        r = eig.double
        a = [[m[i][j] - (r if i == j else 0) for j in range(3)] for i in range(3)]
        u = next([a[i][j] for i in range(3)] for j in range(3) if any(a[i][j] for i in range(3)))
        uu = sum(x * x for x in u)
        k = min(range(3), key=lambda i: (abs(u[i]), i))
        v = [(F(1) if i == k else F(0)) - u[k] / uu * u[i] for i in range(3)]
        w = cross(u, v)
        if rep == "I=II":
            dirs = [unit_surds(v), unit_surds(w), unit_surds(u)]
        else:
            dirs = [unit_surds(u), unit_surds(w), unit_surds(v)]
    else:
        dirs = []
        for k in range(3):
            if eig.exact[k] is not None:
                dirs.append(unit_surds(rational_null_vector(m, eig.exact[k])))
            else:
                dirs.append(algebraic_direction(m, eig, k))
    out, vals, oks = [], [], []
    for d in dirs:
        r = [c.rounded() for c in d]
        first = next(i for i in range(3) if r[i][0] != 0)
        if r[first][0] < 0:
            d = [c.neg() for c in d]
            r = [(0.0 if x == 0 else -x, ok) for x, ok in r]
        out.append(d)
        vals.append([x for x, _ in r])
        oks.append(all(ok for _, ok in r))
    return out, vals, oks


# ----------------------------------------------------------------------------------------------
# planes


def primitive(v):
    """A non-zero rational vector as primitive integers (positive rescaling), as strings."""
    ints = exact_hull.primitive_int(v)
    assert ints is not None, "a zero vector"
    return [str(c) for c in ints]


def plane_of(normal_comps, cen_f64, gap):
    """(plane, [below, above], certified) for the normal n (Comps) rounded component-wise."""
    r = [c.rounded() for c in normal_comps]
    n = [F(x) for x, _ in r]
    ok = all(o for _, o in r)
    d = -sum(n[i] * F(cen_f64[i]) for i in range(3))
    nn = round_signed_sqrt(1, sum(x * x for x in n))
    h = gap / 2 * F(nn)
    return primitive(n + [d]), [primitive(n + [d + h]), primitive(n + [d - h])], ok


# ----------------------------------------------------------------------------------------------
# one case


def strength_params(raw, what, required_f0=False):
    st = dict(DEFAULT_STRENGTH)
    raw = raw or {}
    if required_f0 and "f0" not in raw:
        raise ValueError(f"{what}: f0 required")
    for key, v in raw.items():
        if key not in st:
            raise ValueError(f"{what}: unknown key {key}")
        st[key] = number(v, f"{what}.{key}")
    assert st["f0"] > 0 and st["r0"] > 0
    return st


def eval_case(case):
    cid = case["id"]
    pts = [[number(x, f"{cid}: vertices") for x in p] for p in case["vertices"]]
    contacts = [([number(x, f"{cid}: point") for x in c["point"]],
                 [number(x, f"{cid}: force") for x in c["force"]]) for c in case["contacts"]]
    criterion = case.get("criterion", "paper")
    assert criterion in ("paper", "yade_von_mises", "tau_max"), criterion
    st = strength_params(case.get("strength"), f"{cid}: strength")
    sst = None
    if "shear_strength" in case:
        assert criterion == "tau_max"
        sst = strength_params(case["shear_strength"], f"{cid}: shear_strength", True)
    gap = number(case["gap"], f"{cid}: gap") if "gap" in case else (
        F(0) if criterion == "paper" else YADE_GAP)
    assert gap >= 0
    if len(pts) < 4 or exact_hull.affine_rank(pts) < 3:
        return {"id": cid, "status": "degenerate"}
    vol, cen = exact_hull.hull_mass(pts)
    assert vol > 0
    # stress sigma = (1/V) sym(sum l F^T), l = point - centroid
    acc = [[F(0)] * 3 for _ in range(3)]
    for p, f in contacts:
        lv = [p[i] - cen[i] for i in range(3)]
        for i in range(3):
            for j in range(3):
                acc[i][j] += lv[i] * f[j]
    m = [[(acc[i][j] + acc[j][i]) / (2 * vol) for j in range(3)] for i in range(3)]
    out = {"id": cid, "status": "ok",
           "grain": {"volume": {"exact": qs(vol), "f64": f64(vol)},
                     "centroid": {"exact": [qs(x) for x in cen], "f64": [f64(x) for x in cen]}},
           "stress": {"exact": [[qs(x) for x in row] for row in m],
                      "f64": [[f64(x) for x in row] for row in m]}}
    eig = Eigen(m)
    vals = [eig.value(k) for k in range(3)]
    dirs, dvals, dok = directions(m, eig)
    out["principal"] = {
        "values": [v[1] for v in vals],
        "exact": [None if v[0] is None else qs(v[0]) for v in vals],
        "brackets": [[qs(v[2][0]), qs(v[2][1])] for v in vals],
        "repeated": eig.repeated,
        "directions": dvals,
        "directions_certified": dok,
    }
    e1, e3 = eig.exact[0], eig.exact[2]

    def br(prec):
        return eig.brackets(prec)

    ft_exact = st["f0"] if st["alpha"] == 0 else None
    f_t = Quantity(ft_exact, lambda prec: strength(st, vol, prec)[1])
    if criterion == "paper":
        se = Quantity(e1 - e3 / 2 if e1 is not None and e3 is not None else None,
                      lambda prec: (br(prec)[0][0] - br(prec)[2][1] / 2,
                                    br(prec)[0][1] - br(prec)[2][0] / 2))
    elif criterion == "yade_von_mises":
        se = SqrtQuantity(eig.t * eig.t - 3 * eig.s)
    else:
        se = Quantity((e1 - e3) / 2 if e1 is not None and e3 is not None else None,
                      lambda prec: ((br(prec)[0][0] - br(prec)[2][1]) / 2,
                                    (br(prec)[0][1] - br(prec)[2][0]) / 2))
    mode = None
    plane_normals = []
    if criterion != "tau_max":
        out["sigma_e"] = se.json()
        out["f_t"] = f_t.json()
        split = greater(se, f_t)
        n1 = [comp_sum(dirs[0][i], dirs[2][i], 1) for i in range(3)]
        n2 = [comp_sum(dirs[0][i], dirs[2][i], -1) for i in range(3)]
        plane_normals = [n1, n2]
    else:
        # sigma_n = max(|sigma_I|, |sigma_III|); |sigma_I| > |sigma_III| iff sigma_I + sigma_III > 0
        # (sigma_I > sigma_III), i.e. t > sigma_II; a tie (also sigma = s Id) takes sigma_III
        if eig.repeated == "I=II=III":
            side = -1
        elif eig.exact[1] is not None:
            side = sgn(eig.t - eig.exact[1])
        else:
            side = 0
            for prec in SCHEDULE + [MAX_BITS * 4]:
                lo2, hi2 = br(prec)[1]
                if hi2 < eig.t:
                    side = 1
                    break
                if lo2 > eig.t:
                    side = -1
                    break
            assert side != 0, "sigma_II irrational equals the rational trace"
        if eig.repeated == "I=II=III":
            sn = Quantity(abs(e1))
        elif side > 0:
            sn = Quantity(e1, lambda prec: br(prec)[0])
        else:
            sn = Quantity(-e3 if e3 is not None else None,
                          lambda prec: (-br(prec)[2][1], -br(prec)[2][0]))
        f_n = f_t
        shear = None
        if sst is not None:
            f_tau = Quantity(sst["f0"] if sst["alpha"] == 0 else None,
                             lambda prec: strength(sst, vol, prec)[1])
            shear = greater(se, f_tau)
        normal = greater(sn, f_n)
        out["sigma_e"] = se.json()
        out["f_t"] = f_tau.json() if sst is not None else None
        out["sigma_n"] = sn.json()
        out["f_n"] = f_n.json()
        if sst is not None and shear is None:
            split = None
        elif shear:
            split, mode = True, "shear"
            plane_normals = [[comp_sum(dirs[0][i], dirs[2][i], 1) for i in range(3)]]
        elif normal is None:
            split = None
        elif normal:
            split, mode = True, "normal"
            plane_normals = [dirs[0] if side > 0 else dirs[2]]
        else:
            split = False
        out["mode"] = mode
    if split is None:
        out["status"] = "undecided"
    out["split"] = split
    out["gap"] = {"exact": qs(gap), "f64": f64(gap)}
    cen64 = [f64(x) for x in cen]
    planes, cuts, pok = [], [], True
    for nrm in plane_normals:
        pl, cp, ok = plane_of(nrm, cen64, gap)
        planes.append(pl)
        cuts.append(cp)
        pok = pok and ok
    out["planes"] = planes
    out["planes_certified"] = pok
    out["cut_planes"] = cuts
    return out


def main(argv):
    if len(argv) != 2:
        raise SystemExit(__doc__)
    src, dst = argv
    with open(src, encoding="utf-8") as fh:
        data = json.load(fh, parse_float=lambda s: F(float(s)), parse_int=lambda s: F(float(s)))
    assert data.get("format") == "polyoracle-cases/1", data.get("format")
    results = []
    for case in data["cases"]:
        if case.get("op") != "split":
            continue
        results.append(eval_case(case))
    lines = [json.dumps(r, ensure_ascii=True) for r in results]
    text = ('{"format": "polyoracle-oracle/1", "op": "split", "source": "scripts/oracle/split.py",'
            ' "results": [\n' + ",\n".join(lines) + "\n]}\n")
    tmp = dst + ".tmp"
    with open(tmp, "w", encoding="ascii", newline="\n") as fh:
        fh.write(text)
    os.replace(tmp, dst)


if __name__ == "__main__":
    main(sys.argv[1:])
