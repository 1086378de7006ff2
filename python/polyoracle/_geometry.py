"""Exact rigid motions (src/exact/rotation.rs): x -> R(q)/|q|^2 x + t.

For a quaternion q = (a, b, c, d), a the scalar part, R(q) is the integer matrix

    [a²+b²-c²-d²   2(bc-ad)      2(bd+ac)   ]
    [2(bc+ad)      a²-b²+c²-d²   2(cd-ab)   ]
    [2(bd-ac)      2(cd+ab)      a²-b²-c²+d²]

and R(q)/|q|^2 is exactly orthogonal with determinant +1 for every non-zero q. The quaternion is
taken at its exact value (an f64 at its binary value), scaled to integers (which does not change
R(q)/|q|^2); no normalisation, no rounding.
"""

import math
from fractions import Fraction

import numpy as np

from ._numbers import _array, to_fraction

__all__ = ["rotation_matrix", "rigid_motion"]


def _integer_quaternion(q):
    fr = [to_fraction(x) for x in q]
    if len(fr) != 4:
        raise ValueError("a quaternion has 4 components, got %d" % len(fr))
    den = 1
    for x in fr:
        den = den * x.denominator // math.gcd(den, x.denominator)
    ints = [x.numerator * (den // x.denominator) for x in fr]
    if not any(ints):
        raise ValueError("the zero quaternion is no rotation")
    return ints


def _integer_rotation(q):
    a, b, c, d = _integer_quaternion(q)
    aa, bb, cc, dd = a * a, b * b, c * c, d * d
    m = [
        [aa + bb - cc - dd, 2 * (b * c - a * d), 2 * (b * d + a * c)],
        [2 * (b * c + a * d), aa - bb + cc - dd, 2 * (c * d - a * b)],
        [2 * (b * d - a * c), 2 * (c * d + a * b), aa - bb - cc + dd],
    ]
    return m, aa + bb + cc + dd


def rotation_matrix(q, exact=False):
    """R(q)/|q|^2 of the quaternion ``q = (w, x, y, z)``, exact (3x3 of Fractions with
    ``exact=True``) or each entry correctly rounded to f64."""
    m, norm = _integer_rotation(q)
    r = [[Fraction(m[i][j], norm) for j in range(3)] for i in range(3)]
    return _array(r, exact)


def rigid_motion(points, q, t, exact=False):
    """The exact image ``R(q)/|q|^2 x + t`` of every point x.

    ``points`` (n x 3), ``q`` (w, x, y, z) and ``t`` (3) hold numbers in any form
    :func:`polyoracle.to_fraction` accepts (f64 values are taken at their binary value). Returns
    an (n, 3) array of Fractions (``exact=True``) or of the correctly rounded f64 of each exact
    coordinate.
    """
    m, norm = _integer_rotation(q)
    tt = [to_fraction(x) for x in t]
    if len(tt) != 3:
        raise ValueError("a translation has 3 components")
    out = []
    for p in points:
        x, y, z = (to_fraction(v) for v in p)
        # Over a common denominator: (M X) / (norm W) + t.
        w = _lcm3(x.denominator, y.denominator, z.denominator)
        hx = x.numerator * (w // x.denominator)
        hy = y.numerator * (w // y.denominator)
        hz = z.numerator * (w // z.denominator)
        den = norm * w
        out.append(
            [Fraction(m[i][0] * hx + m[i][1] * hy + m[i][2] * hz, den) + tt[i] for i in range(3)]
        )
    if not out:
        return np.empty((0, 3), dtype=object if exact else np.float64)
    return _array(out, exact)


def _lcm3(a, b, c):
    ab = a * b // math.gcd(a, b)
    return ab * c // math.gcd(ab, c)
