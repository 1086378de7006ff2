"""The tolerances of the comparison with YADE, golden/yade/tolerances.json: the one place for every
bound that both the checks of these scripts and the Rust tests (tests/yade_*.rs, through
tests/common/tolerances.rs) use. An entry is an object with a "value", a "unit" and a "why"; the
other objects group entries. The standard library only; the file is read once and checked for
that shape.

    import tolerances
    tolerances.value("contact", "volume_k")            # 100.0
    tolerances.members("scenes", "scenes")             # [(name, group), ...] in the file's order
"""

import json
import os

PATH = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                    "golden", "yade", "tolerances.json")
FORMAT = "polyoracle-yade-tolerances/1"
_doc = None


class Error(Exception):
    pass


def _check_documented(v, at):
    if not isinstance(v, dict):
        raise Error("%s: %s: expected an object" % (PATH, at))
    if "value" in v:
        for k in ("unit", "why"):
            if not isinstance(v.get(k), str) or not v[k]:
                raise Error("%s: %s: an entry without a %s" % (PATH, at, k))
        return
    for k, x in v.items():
        if k not in ("why", "about", "format"):
            _check_documented(x, "%s.%s" % (at, k))


def doc():
    """The whole file (read and checked on the first call)."""
    global _doc
    if _doc is None:
        with open(PATH) as fh:
            d = json.load(fh)
        if d.get("format") != FORMAT:
            raise Error("%s: format is %r, expected %s" % (PATH, d.get("format"), FORMAT))
        _check_documented(d, "")
        _doc = d
    return _doc


def at(*path):
    """The member at `path` (keys from the top)."""
    v = doc()
    for i, k in enumerate(path):
        if not isinstance(v, dict) or k not in v:
            raise Error("%s has no %s" % (PATH, ".".join(path[:i + 1])))
        v = v[k]
    return v


def value(*path):
    """The value of the entry at `path`."""
    e = at(*path)
    if not isinstance(e, dict) or "value" not in e:
        raise Error("%s: %s is not an entry" % (PATH, ".".join(path)))
    return e["value"]


def members(*path):
    """The members of the group at `path` other than its "why", as (key, member), in order."""
    return [(k, v) for k, v in at(*path).items() if k != "why"]
