"""Numbers as golden/README.md ("Numbers") defines them.

- A JSON number stands for the f64 nearest to its decimal text (round to nearest, ties to even;
  integers beyond 2^53 rounded the same way). Its exact value is that f64's binary value:
  ``0.1`` is 3602879701896397/36028797018963968, not 1/10.
- A string ``"p"`` or ``"p/q"`` (optional leading ``-``, decimal digits, ``q > 0``) is an exact
  rational; its f64 is the correctly rounded one.

JSON is parsed with every number kept as its text (:class:`Num`), so that both readings are
available: ``float(text)`` is correctly rounded in Python, and a :class:`fractions.Fraction` of
an f64 is its exact value; a Fraction converts to the correctly rounded f64 (CPython's integer
true division rounds correctly, subnormals included).
"""

import json
import math
import re
from fractions import Fraction

import numpy as np

__all__ = ["Num", "parse_json", "to_fraction", "to_f64", "values"]

_RATIONAL = re.compile(r"(-?)([0-9]+)(?:/([0-9]+))?\Z")

# Digit strings up to this length are converted by int() directly; longer ones are split, so
# that CPython's limit on integer string conversion (4300 digits by default, at least 640 when
# lowered) never applies.
_DIRECT_DIGITS = 600


class Num(str):
    """The text of a JSON number, exactly as written in the file."""

    __slots__ = ()

    def __repr__(self):
        return "Num(%s)" % str.__repr__(self)


def _reject_constant(name):
    raise ValueError("%s is not a JSON number" % name)


def parse_json(text):
    """Parses JSON text, keeping every number as its text (a :class:`Num`)."""
    return json.loads(text, parse_float=Num, parse_int=Num, parse_constant=_reject_constant)


def _digits_to_int(d):
    if len(d) <= _DIRECT_DIGITS:
        return int(d)
    k = len(d) // 2
    return _digits_to_int(d[:-k]) * 10 ** k + _digits_to_int(d[-k:])


def _rational(text):
    m = _RATIONAL.match(text)
    if m is None:
        raise ValueError("%r is not a rational \"p\" or \"p/q\"" % _short(text))
    sign, p, q = m.groups()
    num = _digits_to_int(p)
    den = 1 if q is None else _digits_to_int(q)
    if den == 0:
        raise ValueError("%r has a zero denominator" % _short(text))
    return Fraction(-num if sign else num, den)


def _short(text, n=60):
    return text if len(text) <= n else text[: n // 2] + "..." + text[-n // 2 :]


def _float_of_number(text):
    x = float(text)
    if not math.isfinite(x):
        raise ValueError("the JSON number %s is not a finite f64" % _short(text))
    return x


def to_fraction(v):
    """The exact value of one number.

    ``v`` is a :class:`Num` (the exact binary value of its nearest f64), a ``"p"``/``"p/q"``
    string (that rational), a float (its exact binary value), an int or a Fraction (as is).
    """
    if isinstance(v, Num):
        return Fraction(_float_of_number(v))
    if isinstance(v, str):
        return _rational(v)
    if isinstance(v, Fraction):
        return v
    if isinstance(v, (bool, np.bool_)):
        raise TypeError("a boolean is not a number")
    if isinstance(v, (int, np.integer)):
        return Fraction(int(v))
    if isinstance(v, (float, np.floating)):
        if not math.isfinite(v):
            raise ValueError("%r is not finite" % v)
        return Fraction(float(v))
    raise TypeError("not a number: %r" % (v,))


def to_f64(v):
    """The f64 of a number, or an f64 array of a nested list or array of numbers.

    A :class:`Num` gives its nearest f64, a ``"p/q"`` string or a Fraction the correctly rounded
    f64 of the rational (OverflowError beyond the f64 range); None gives NaN.
    """
    if isinstance(v, (list, tuple, np.ndarray)):
        return _array(v, False)
    return _scalar_f64(v)


def _scalar_f64(v):
    if v is None:
        return math.nan
    if isinstance(v, Num):
        return _float_of_number(v)
    if isinstance(v, str):
        return float(_rational(v))
    if isinstance(v, (bool, np.bool_)):
        raise TypeError("a boolean is not a number")
    if isinstance(v, (Fraction, int, np.integer)):
        return float(v)
    if isinstance(v, (float, np.floating)):
        return float(v)
    raise TypeError("not a number: %r" % (v,))


def _scalar_exact(v):
    return None if v is None else to_fraction(v)


def _shape(v):
    """The shape of a regular nested list, or None when it is ragged."""
    if not isinstance(v, (list, tuple, np.ndarray)):
        return ()
    if len(v) == 0:
        return (0,)
    inner = [_shape(x) for x in v]
    if any(s is None or s != inner[0] for s in inner):
        return None
    return (len(v),) + inner[0]


def _flat(v, out):
    if isinstance(v, (list, tuple, np.ndarray)):
        for x in v:
            _flat(x, out)
    else:
        out.append(v)
    return out


def _array(v, exact):
    conv = _scalar_exact if exact else _scalar_f64
    if isinstance(v, np.ndarray) and v.dtype != object:
        v = v.tolist()
    shape = _shape(v)
    if shape is None:
        return [_array(x, exact) if isinstance(x, (list, tuple, np.ndarray)) else conv(x) for x in v]
    flat = [conv(x) for x in _flat(v, [])]
    if exact:
        a = np.empty(len(flat), dtype=object)
        a[:] = flat
        return a.reshape(shape)
    return np.array(flat, dtype=np.float64).reshape(shape)


def _select(node, exact):
    if isinstance(node, dict):
        if "exact" in node and "f64" in node:
            return node["exact"] if exact else node["f64"]
        raise TypeError("an object without exact and f64 keys is not a number: %s" % _short(repr(node)))
    if isinstance(node, (list, tuple)):
        return [_select(x, exact) for x in node]
    return node


def values(node, exact=False):
    """The numbers of one parsed JSON value under the rules of golden/README.md.

    An object with ``exact`` and ``f64`` keys (an output value) stands for its ``f64`` field,
    or with ``exact=True`` for its ``exact`` field, also inside lists (a list of vertices). A
    number or a string gives a float (``exact=True``: a Fraction), a nested list an array
    (float64, or of dtype object holding Fractions; a ragged list gives a list). Null gives
    None (a scalar) or NaN in a float array (None in an exact one).
    """
    node = _select(node, exact)
    if node is None:
        return None
    if isinstance(node, (list, tuple)):
        return _array(node, exact)
    return _scalar_exact(node) if exact else _scalar_f64(node)


def plain(node):
    """The parsed JSON with numbers as Python numbers: int for integer text, else float."""
    if isinstance(node, Num):
        if re.fullmatch(r"-?[0-9]+", node):
            return _digits_to_int(node.lstrip("-")) * (-1 if node.startswith("-") else 1)
        return float(node)
    if isinstance(node, dict):
        return {k: plain(v) for k, v in node.items()}
    if isinstance(node, list):
        return [plain(v) for v in node]
    return node
