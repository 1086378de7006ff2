"""The case files being built: the JSON text of input numbers, the ids (unique over all files),
and the cases of the simple ops (hull, mass, clip, halfspaces) with their stated expectations."""

from fractions import Fraction as Fr

from exact_hull import affine_rank, dot, xpt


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
    """expect in ok / unbounded / empty / degenerate, with its certificate (the package's doc,
    scripts/cases/__init__.py)."""
    f.add({"id": cid, "op": "halfspaces", "note": f"{note}; expect: {expect}",
           "planes": emit_all(planes)},
          cert={"expect": expect, "witness": witness, "lam": lam})
