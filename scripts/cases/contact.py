"""golden/cases/contact.json: pairs of grains, each classified exactly (separated, touching,
overlap, degenerate) with a certificate that --check verifies on the emitted text."""

import math
import re
from fractions import Fraction as Fr
from random import Random

from exact_hull import (HULL_CACHE, KINDS, Pair, affine_rank, canonical_hull, cross, dot, exact,
                        sub, xpt)

from .collect import File, check_degen_name, emit_all
from .geometry import QUATS, box_corners, verify_hull, xform
from .sampling import rand_dir


def contact_classify(a_points, b_points):
    """(status, certificate) for two grains, decided exactly:
    separated: an axis n with max_A n.x < min_B n.x;
    overlap: a point strictly inside both hulls (the average of all vertices of A n B);
    touching: a common point and an axis with max_A n.x == min_B n.x, plus the dimension of
    A n B (0 vertex, 1 edge, 2 face)."""
    ha, hb = canonical_hull(a_points), canonical_hull(b_points)
    if ha is None or hb is None:
        return "degenerate", {}
    pr = Pair(ha, hb)
    sep = pr.strict_axis(pr.face_axes())
    if sep:
        return "separated", {"axis": sep[0], "origin": sep[1], "pair": pr}
    pts = pr.common_points()
    if not pts:
        sep = pr.strict_axis(pr.edge_axes())
        assert sep, "disjoint grains without a separating axis"
        return "separated", {"axis": sep[0], "origin": sep[1], "pair": pr}
    avg = tuple(sum(p[k] for p in pts) / len(pts) for k in range(3))
    if pr.inside(avg, strict=True):
        return "overlap", {"witness": avg, "pair": pr}
    weak = pr.weak_axis()
    assert weak, "zero-volume contact without a weakly separating axis"
    return "touching", {"point": pts[0], "axis": weak[0], "origin": weak[1],
                        "kind": KINDS[affine_rank(pts)], "pair": pr}


def verify_contact(status, cert, a_points, b_points):
    """Re-check a certificate directly on the input points and the (verified) hull planes."""
    pr = cert.get("pair")
    if status == "degenerate":
        assert min(affine_rank(a_points), affine_rank(b_points)) < 3
        return
    A = [xpt(p) for p in a_points]
    B = [xpt(p) for p in b_points]
    if status in ("separated", "touching"):
        n = [Fr(c) for c in cert["axis"]]
        ma, mb = max(dot(n, p) for p in A), min(dot(n, p) for p in B)
        assert ma < mb if status == "separated" else ma == mb, status
    if status == "touching":
        assert pr.inside(cert["point"], strict=False)
    if status == "overlap":
        assert pr.inside(cert["witness"], strict=True)


K_N = [1e8, "100000000", 2.5e7, "1000000000/3", 1e10]


TOUCH_WORDS = {"vertex": "a point", "edge": "a segment", "face": "a polygon"}


def shift(points, t):
    return xform(points, t=t)


def to_f64(points):
    return [[float(exact(c)) for c in p] for p in points]


def vertex_average(points):
    P = [xpt(p) for p in points]
    return [sum(p[k] for p in P) / len(P) for k in range(3)]


def reflect(points, plane):
    """Exact reflection across the plane n.x + d = 0."""
    n, d = [Fr(c) for c in plane[:3]], Fr(plane[3])
    nn = dot(n, n)
    out = []
    for p in points:
        p = xpt(p)
        s = 2 * (dot(n, p) + d) / nn
        out.append([p[k] - s * n[k] for k in range(3)])
    return out


def all_inside(inner, outer, strict):
    """Every point of `inner` in the hull of `outer` (strictly: in its interior)."""
    h = canonical_hull(outer)
    for p in inner:
        p = xpt(p)
        for pl, _ in h.faces:
            v = dot([Fr(c) for c in pl[:3]], p) + pl[3]
            if v > 0 or (strict and v == 0):
                return False
    return True


def valid_hint(hint, ha, hb):
    k = hint["kind"]
    if k == "face_a":
        return set(hint) == {"kind", "face"} and 0 <= hint["face"] < len(ha.faces)
    if k == "face_b":
        return set(hint) == {"kind", "face"} and 0 <= hint["face"] < len(hb.faces)
    if k == "edges" and set(hint) == {"kind", "edge_a", "edge_b"}:
        ea, eb = tuple(hint["edge_a"]), tuple(hint["edge_b"])
        if ea not in ha.edges or eb not in hb.edges:
            return False
        ua = sub(ha.verts[ea[1]], ha.verts[ea[0]])
        ub = sub(hb.verts[eb[1]], hb.verts[eb[0]])
        return any(cross(ua, ub))
    return False


def separating_hint(a, b):
    """The first face candidate (faces of A, then of B, canonical order) whose plane, in the
    orientation of golden/README.md, has B strictly on its positive side (A touches it), or A
    strictly on its negative side: a hint such as an engine passes on from the previous step."""
    ha, hb = canonical_hull(a), canonical_hull(b)
    A, B = [xpt(p) for p in a], [xpt(p) for p in b]
    for i, (pl, _) in enumerate(ha.faces):
        if all(dot(pl[:3], p) + pl[3] > 0 for p in B):
            return {"kind": "face_a", "face": i}
    for j, (pl, _) in enumerate(hb.faces):
        if all(dot(pl[:3], p) + pl[3] > 0 for p in A):
            return {"kind": "face_b", "face": j}
    return None


def contact_reason(status, cert):
    if status == "separated":
        src = {"face_a": "a face of A", "face_b": "a face of B",
               "edges": "an edge of A and an edge of B"}[cert["origin"][0]]
        return f"a plane parallel to {src} separates them strictly"
    if status == "touching":
        k = cert["kind"]
        return (f"they share {TOUCH_WORDS[k]} (touching kind {k}) and a plane separates them "
                "weakly")
    if status == "overlap":
        return "a point lies strictly inside both"
    return "a grain has fewer than 4 affinely independent vertices"


class ContactFile(File):
    def __init__(self, name):
        super().__init__(name)
        self.nk = 0

    def contact(self, cid, a, b, note, want=None, kind=None, k_n=True, hint=None):
        a, b = [list(p) for p in a], [list(p) for p in b]
        status, cert = contact_classify(a, b)
        assert want is None or status == want, (cid, status, want)
        assert kind is None or cert.get("kind") == kind, (cid, cert.get("kind"), kind)
        case = {"id": cid, "op": "contact",
                "note": f"{note}; {contact_reason(status, cert)}; expect: {status}",
                "a": {"vertices": emit_all(a)}, "b": {"vertices": emit_all(b)}}
        if k_n:
            if self.nk % 2 == 0:
                case["k_n"] = K_N[(self.nk // 2) % len(K_N)]
            self.nk += 1
        if hint is not None:
            assert valid_hint(hint, canonical_hull(a), canonical_hull(b)), (cid, hint)
            case["hint"] = hint
        self.add(case)
        return status, cert


def ellipsoid_points(rng, n, on=0.6):
    """n f64 points on or just inside a random axis-aligned ellipsoid (semi-axes 0.5..1.5)."""
    ax = [rng.uniform(0.5, 1.5) for _ in range(3)]
    out = []
    for _ in range(n):
        d = rand_dir(rng)
        r = 1.0 if rng.random() < on else rng.uniform(0.85, 1.0)
        out.append([d[k] * ax[k] * r for k in range(3)])
    return out


def make_grain(rng, n, rep, q, scale=1):
    """A random grain centred near the origin. rep: 'rat' (coordinates rounded to k/1000, then
    rotated exactly: "p/q" strings), 'f64' (rotated exactly, then rounded to f64), 'dyadic'
    (rounded to k/1024, not rotated: exact f64 numbers)."""
    base = ellipsoid_points(rng, n)
    if rep == "rat":
        return xform([[Fr(round(c * 1000), 1000) for c in p] for p in base], q, s=scale)
    if rep == "f64":
        return to_f64(xform(base, q, s=scale))
    assert rep == "dyadic"
    return to_f64(xform([[Fr(round(c * 1024), 1024) for c in p] for p in base], s=scale))


REP_TEXT = {"rat": "rational k/1000 rotated exactly by q={q}",
            "f64": "rotated exactly by q={q}, rounded to f64",
            "dyadic": "dyadic k/1024, exact f64"}


REP_WORD = {"rat": "rational", "f64": "f64", "dyadic": "dyadic f64"}


def rand_dir_int(rng):
    while True:
        d = [rng.randint(-3, 3) for _ in range(3)]
        if any(d):
            return d


def fmt(v):
    """Note text for a number or a list of numbers (Fractions as p/q)."""
    if isinstance(v, (list, tuple)):
        return "(" + ",".join(fmt(x) for x in v) + ")"
    return str(v) if isinstance(v, (Fr, int)) else repr(v)


def lam_text(lam, d):
    if lam == 0:
        return "B centred at A's vertex average"
    s = str(lam)
    e = abs(lam - 1)
    k = len(str(e.denominator)) - 1
    if e and e.numerator == 1 and k >= 4 and e.denominator == 10 ** k:
        s = f"1{'-' if lam < 1 else '+'}1e-{k}"
    return f"B moved along d={fmt(d)} by {s} times the exact touching distance"


def rand_series(f, prefix, counter, rng, nA, nB, repA, repB, lams, qa, qb, scaleB=1, offset=None,
                hint_every=0, extra=""):
    A = make_grain(rng, nA, repA, qa)
    if offset is not None:
        A = shift(A, offset)
        if repA != "rat":
            A = to_f64(A)
    Bs = make_grain(rng, nB, repB, qb, scale=scaleB)
    cA = vertex_average(A)
    B0 = shift(Bs, cA)
    d = rand_dir_int(rng)
    hrng = Random(rng.getrandbits(32))  # hints draw from their own stream: they never move grains
    ha, hb = canonical_hull(A), canonical_hull(B0)
    tstar = Pair(ha, hb).touch_distance(d)
    assert tstar > 0
    desc = (f"random grains{extra}: A {nA} points near an ellipsoid ("
            f"{REP_TEXT[repA].format(q=qa)}{', offset ' + fmt(offset) if offset else ''}), "
            f"B {nB} points ({REP_TEXT[repB].format(q=qb)}"
            f"{', scaled by ' + str(scaleB) if scaleB != 1 else ''})")
    out = []
    for lam in lams:
        lam = Fr(lam)
        B = shift(B0, [lam * tstar * c for c in d])
        rounded = repB != "rat"
        if rounded:
            B = to_f64(B)
        hint = None
        if hint_every and lam == 2 and counter[0] % (4 * hint_every) < hint_every:
            hint = separating_hint(A, B)
        elif hint_every and counter[0] % hint_every == hint_every // 2:
            hb_ = canonical_hull(B)
            kinds = ["face_a", "face_b", "edges"]
            k = kinds[(counter[0] // hint_every) % 3]
            if k == "face_a":
                hint = {"kind": k, "face": hrng.randrange(len(ha.faces))}
            elif k == "face_b":
                hint = {"kind": k, "face": hrng.randrange(len(hb_.faces))}
            else:
                while True:
                    ea, eb = hrng.choice(ha.edges), hrng.choice(hb_.edges)
                    hint = {"kind": k, "edge_a": list(ea), "edge_b": list(eb)}
                    if valid_hint(hint, ha, hb_):
                        break
        cid = f"{prefix}-{counter[0]:03d}"
        counter[0] += 1
        note = f"{desc}; {lam_text(lam, d)}"
        if rounded and lam:
            note += " (then rounded to f64: status decided on the rounded values)"
        out.append(f.contact(cid, A, B, note, hint=hint))
    return out


def roof(axis, c=(0, 0, 0), h=1):
    """Square prism of half-length h along `axis` (0 = x, 1 = y) with the diamond section
    |u| + |z| <= 1: a cube turned 45 degrees, with a top and a bottom edge along `axis`."""
    pts = []
    for s in (-h, h):
        for u, z in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            p = [0, 0, z]
            p[axis] = s
            p[1 - axis] = u
            pts.append(p)
    return shift(pts, c)


def gen_contact():
    f = ContactFile("contact")
    Q = Fr
    cube = box_corners([0, 0, 0], [1, 1, 1])
    tet = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    octa = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]]
    ring8 = [(Q(3, 5), Q(4, 5)), (Q(4, 5), Q(3, 5)), (Q(4, 5), Q(-3, 5)), (Q(3, 5), Q(-4, 5)),
             (Q(-3, 5), Q(-4, 5)), (Q(-4, 5), Q(-3, 5)), (Q(-4, 5), Q(3, 5)), (Q(-3, 5), Q(4, 5))]
    prism8 = [[x, y, z] for x, y in ring8 for z in (0, 1)]

    f.contact("contact-cube-corner", cube,
              [[0.9, 0.9, 0.9], [2, 0.9, 0.9], [0.9, 2, 0.9], [0.9, 0.9, 2]],
              "worked example: unit cube and an f64 tetrahedron over its corner (1,1,1)",
              want="overlap", hint={"kind": "face_a", "face": 2})

    # ---- coplanar faces in contact (flush sides), overlapping
    flush = [
        ("slide-x", box_corners([Q(1, 2), 0, 0], [Q(3, 2), 1, 1]),
         "B = A moved by 1/2 along x: four pairs of coplanar faces (y = 0, y = 1, z = 0, z = 1)"),
        ("slide-xy", box_corners([Q(1, 2), Q(1, 2), 0], [Q(3, 2), Q(3, 2), 1]),
         "B = A moved by (1/2,1/2,0): the faces z = 0 and z = 1 are coplanar"),
        ("narrow", box_corners([Q(1, 2), Q(1, 4), 0], [Q(3, 2), Q(3, 4), 1]),
         "B = [1/2,3/2]x[1/4,3/4]x[0,1]: flush top and bottom"),
        ("corner-flush-bottom", box_corners([Q(1, 2), Q(1, 2), 0], [Q(3, 2), Q(3, 2), Q(1, 2)]),
         "B = [1/2,3/2]^2 x [0,1/2]: flush bottom only"),
        ("plate-through", box_corners([Q(-1, 2), Q(1, 4), Q(1, 4)], [Q(3, 2), Q(3, 4), 1]),
         "B = a plate [-1/2,3/2]x[1/4,3/4]x[1/4,1] sticking out on both sides, flush top"),
    ]
    for name, B, note in flush:
        f.contact(f"contact-flush-box-{name}", cube, B, f"unit cube A; {note}", want="overlap")
    for i, q in enumerate([(1, 2, 3, 4), (2, -1, 0, 3), (1, 1, 1, 1)]):
        t = [Q(1, 3), Q(-2, 7), Q(5, 4)]
        for name, B, note in flush[:2]:
            f.contact(f"contact-flush-box-{name}-rot-{i:03d}", xform(cube, q, t=t),
                      xform(B, q, t=t),
                      f"flush-box-{name} rotated exactly by q={q} and moved by {fmt(t)}",
                      want="overlap", hint={"kind": "face_b", "face": 1} if i == 0 else None)
    f.contact("contact-flush-box-f64-decimals", box_corners([0, 0, 0], [0.3, 0.7, 0.1]),
              box_corners([0.1, 0, 0], [0.4, 0.7, 0.1]),
              "f64 boxes [0,0.3]x[0,0.7]x[0,0.1] and [0.1,0.4]x[0,0.7]x[0,0.1]: the same f64 "
              "values 0.7 and 0.1 make four face pairs exactly coplanar", want="overlap")
    f.contact("contact-flush-tetra-slide", tet, shift(tet, [Q(1, 4), Q(-1, 4), 0]),
              "corner tetrahedron and its copy moved by (1/4,-1/4,0): z = 0 and x+y+z = 1 are "
              "coplanar", want="overlap")
    f.contact("contact-flush-prism8-rotated", prism8, xform(prism8, (2, 0, 0, 1)),
              "octagonal prism (rational points on the unit circle, z in [0,1]) and its copy "
              "rotated about z by the rational rotation cos = 3/5: top and bottom coplanar",
              want="overlap")
    rng = Random(6001)
    for i, rep in enumerate(["rat", "dyadic", "rat"]):
        A = make_grain(rng, [16, 20, 24][i], rep, QUATS[i])
        h = canonical_hull(A)
        j = rng.randrange(len(h.faces))
        lp = h.faces[j][1]
        v = [(h.verts[lp[1]][k] - h.verts[lp[0]][k]) / 4 for k in range(3)]
        B = shift(A, v)
        if rep == "dyadic":
            B = to_f64(B)
        f.contact(f"contact-flush-rand-{i:03d}", A, B,
                  f"random grain ({REP_TEXT[rep].format(q=QUATS[i])}) and its copy moved by a "
                  f"quarter of an edge of its face {j}: that face plane is shared, same "
                  "orientation", want="overlap")

    # ---- identical grains
    same = [("cube", cube, "unit cube"), ("tetra", tet, "corner tetrahedron"),
            ("prism8", prism8, "rational octagonal prism"),
            ("cube-rot", xform(cube, (1, 2, 3, 4), t=[Q(1, 2)] * 3),
             "unit cube rotated exactly by q=(1,2,3,4)")]
    rng = Random(6002)
    for n, rep in ((18, "rat"), (22, "f64"), (14, "dyadic"), (40, "rat")):
        same.append((f"rand-{rep}-n{n}", make_grain(rng, n, rep, QUATS[n % len(QUATS)]),
                     f"random grain, {n} points ({REP_TEXT[rep].format(q=QUATS[n % len(QUATS)])})"))
    for name, A, note in same:
        f.contact(f"contact-same-{name}", A, [list(p) for p in A], f"A = B: {note}",
                  want="overlap", hint={"kind": "face_a", "face": 0} if name == "cube" else None)
    B = [["1/1", 1.0, "2/2"], [0, 0, 1.0], [1, "0/3", 0], ["1", 1, 0], [0.0, 1, 1], [0, "-0", 0],
         [1, 0, "4/4"], [0, 1, 0]]
    f.contact("contact-same-cube-respelled", cube, B,
              "A = B = unit cube, B's corners in another order and spelled differently "
              "(\"2/2\", 1.0, \"-0\", ...)", want="overlap")
    B = cube + [[Q(1, 2)] * 3, [Q(1, 2), 0, 0], [1, Q(1, 3), 1], [Q(1, 4), Q(1, 2), 1]] + cube
    f.contact("contact-same-cube-extra-points", cube, B,
              "A = unit cube, B = its corners twice plus its centre and points on an edge and a "
              "face: the same hull", want="overlap")
    f.contact("contact-same-prism8-rot90", prism8, xform(prism8, (1, 0, 0, 1)),
              "octagonal prism and its exact 90-degree rotation about z: the same vertex set",
              want="overlap")

    # ---- one inside the other
    big = box_corners([0, 0, 0], [3, 3, 3])
    f.contact("contact-inside-cube-in-cube", big, box_corners([1, 1, 1], [2, 2, 2]),
              "B = [1,2]^3 strictly inside A = [0,3]^3", want="overlap")
    f.contact("contact-inside-cube-in-cube-reversed", box_corners([1, 1, 1], [2, 2, 2]), big,
              "A = [1,2]^3 strictly inside B = [0,3]^3", want="overlap")
    rng = Random(6003)
    for i, (n, m, rep) in enumerate([(20, 12, "rat"), (24, 16, "f64"), (16, 4, "rat"),
                                     (30, 18, "dyadic")]):
        A = make_grain(rng, n, rep, QUATS[i + 3])
        c = vertex_average(A)
        Bs = make_grain(rng, m, "rat", QUATS[i + 5], scale=Q(1, 5))
        B = shift(Bs, c)
        if rep != "rat":
            B = to_f64(B)
        assert all_inside(B, A, strict=True)
        f.contact(f"contact-inside-rand-{i:03d}", A, B,
                  f"random grain A ({n} points, {REP_WORD[rep]}) with a random grain B ({m} "
                  "points) scaled by 1/5 at A's vertex average, strictly inside A", want="overlap")
    A = make_grain(rng, 20, "dyadic", None)
    B = [[c * 0.5 for c in p] for p in A]
    assert all_inside(B, A, strict=True)
    f.contact("contact-inside-rand-half-f64", A, B,
              "dyadic random grain A and B = A * 0.5 (exact in f64) about the origin, which is "
              "inside A: B strictly inside A", want="overlap")
    # inside, touching the boundary
    f.contact("contact-inside-touch-face", cube, box_corners([Q(1, 4), Q(1, 4), Q(1, 2)],
                                                            [Q(3, 4), Q(3, 4), 1]),
              "B = [1/4,3/4]^2 x [1/2,1] inside the unit cube, its top face on A's top face",
              want="overlap")
    B = xform(octa, s=Q(1, 4), t=[Q(1, 2), Q(1, 2), Q(3, 4)])
    f.contact("contact-inside-touch-vertex", cube, B,
              "octahedron of radius 1/4 at (1/2,1/2,3/4) inside the unit cube, its top vertex on "
              "the face z = 1", want="overlap")
    f.contact("contact-inside-touch-edge", cube,
              [[0, 0, Q(1, 4)], [0, 0, Q(3, 4)], [Q(1, 2), Q(1, 4), Q(1, 2)],
               [Q(1, 4), Q(1, 2), Q(1, 2)]],
              "tetrahedron inside the unit cube with one edge on the cube's edge x = y = 0",
              want="overlap")
    f.contact("contact-inside-touch-corner", cube, xform(tet, s=Q(1, 2)),
              "corner tetrahedron of size 1/2 in the unit cube's corner: three faces flush",
              want="overlap", hint={"kind": "edges", "edge_a": [0, 1], "edge_b": [0, 2]})
    f.contact("contact-inside-touch-tetra-scaled", tet,
              xform(tet, s=Q(1, 2), t=[Q(1, 4), Q(1, 4), 0]),
              "corner tetrahedron A and B = A/2 + (1/4,1/4,0) inside it: the faces z = 0 and "
              "x+y+z = 1 are flush", want="overlap")
    for i, rep in enumerate(["rat", "rat", "dyadic"]):
        A = make_grain(rng, [18, 22, 14][i], rep, QUATS[i + 6])
        h = canonical_hull(A)
        v = h.verts[rng.randrange(len(h.verts))]
        B = [[v[k] + (xpt(p)[k] - v[k]) / 2 for k in range(3)] for p in A]
        if rep == "dyadic":
            B = to_f64(B)
        assert all_inside(B, A, strict=False)
        f.contact(f"contact-inside-touch-homothety-{i:03d}", A, B,
                  f"random grain A ({REP_WORD[rep]}) and B = A shrunk by 1/2 towards one of its "
                  "vertices: B inside A, the faces at that vertex flush", want="overlap")
    k = 0
    while k < 2:
        A = make_grain(rng, 20, "rat", QUATS[k + 1])
        h = canonical_hull(A)
        c = vertex_average(A)
        Bs = make_grain(rng, 12, "rat", QUATS[k + 2], scale=Q(1, 4))
        pl = h.faces[rng.randrange(len(h.faces))][0]
        n = [Q(x) for x in pl[:3]]
        B = shift(Bs, c)
        hb = max(dot(n, p) for p in B)
        B = shift(B, [(-pl[3] - hb) / dot(n, n) * x for x in n])
        if not all_inside(B, A, strict=False):
            continue
        f.contact(f"contact-inside-touch-point-{k:03d}", A, B,
                  "random rational grain A and a small grain B inside it, moved along a face "
                  "normal of A until its extreme vertex lies on that face", want="overlap")
        k += 1

    # ---- edge crossing edge (diamond prisms = cubes turned 45 degrees)
    A = roof(0)
    for name, dz, want, kind in [("touch", 0, "touching", "vertex"),
                                 ("overlap-1e-1", Q(-1, 10), "overlap", None),
                                 ("overlap-1e-3", Q(-1, 1000), "overlap", None),
                                 ("overlap-1e-9", Q(-1, 10 ** 9), "overlap", None),
                                 ("sep-1e-1", Q(1, 10), "separated", None),
                                 ("sep-1e-9", Q(1, 10 ** 9), "separated", None)]:
        f.contact(f"contact-edge-cross-{name}", A, roof(1, (0, 0, 2 + dz)),
                  f"two cubes turned 45 degrees (diamond prisms): A's top edge along x at z = 1, "
                  f"B's bottom edge along y at z = 1{'+' if dz >= 0 else ''}{dz}: the edges "
                  "cross", want=want, kind=kind,
                  hint={"kind": "edges", "edge_a": [2, 6], "edge_b": [2, 4]}
                  if name in ("sep-1e-1", "touch") else None)
    up, dn = math.nextafter(1.0, 2.0), math.nextafter(1.0, 0.0)
    for name, z, want in [("touch", 1.0, "touching"), ("sep-ulp", up, "separated"),
                          ("overlap-ulp", dn, "overlap"),
                          ("overlap-1e-5", 1 - 1e-5, "overlap")]:
        B = to_f64(roof(1, (0, 0, 2)))
        B = [[p[0], p[1], z if p[2] == 1.0 else p[2] - 1.0 + z] for p in B]
        f.contact(f"contact-edge-cross-f64-{name}", to_f64(A), B,
                  f"diamond prisms as f64: B's bottom edge at z = {z!r} (its other z values "
                  "shifted by the same f64 sums)", want=want)
    for i, q in enumerate([(2, 0, 0, 1), (3, 0, 0, 1), (1, 0, 0, 2)]):
        for name, dz, want in [("touch", 0, "touching"), ("overlap", Q(-1, 100), "overlap"),
                               ("sep", Q(1, 100), "separated")]:
            f.contact(f"contact-edge-cross-skew-{i:03d}-{name}", A,
                      xform(roof(1, (0, 0, 1)), q, t=(0, 0, 1 + dz)),
                      f"diamond prisms, B turned about z by the rational rotation q={q}: skew "
                      f"crossing edges, B lowered/raised by {dz}", want=want)
    # real 45-degree rotations in f64 (sqrt(1/2)), B placed at the exact touching height
    r = math.sqrt(0.5)
    half = box_corners([-0.5] * 3, [0.5] * 3)
    A45 = [[x, r * (y - z), r * (y + z)] for x, y, z in half]
    B45 = [[r * (x - z), y, r * (x + z)] for x, y, z in half]
    tz = Pair(canonical_hull(A45), canonical_hull(B45)).touch_distance([0, 0, 1])
    for name, dz, want in [("touch", 0, "touching"), ("overlap", Q(-1, 10 ** 6), "overlap"),
                           ("sep", Q(1, 10 ** 6), "separated")]:
        f.contact(f"contact-edge-cross-rot45-f64-{name}", A45,
                  shift(B45, [0, 0, tz + dz]),
                  "unit cubes rotated 45 degrees about x (A) and about y (B) with f64 sqrt(1/2): "
                  "B raised by the exact touching distance"
                  + (f" {'plus' if dz > 0 else 'minus'} {abs(dz)}" if dz else "")
                  + " (\"p/q\" strings)", want=want)
    f.contact("contact-edge-cross-rot45-f64-rounded", A45, to_f64(shift(B45, [0, 0, tz])),
              "as contact-edge-cross-rot45-f64-touch with B's coordinates rounded to f64: status "
              "decided on the rounded values")

    # ---- vertex on face
    apex = [[Q(1, 3), Q(1, 4), 0], [-1, -1, 1], [2, -1, 1], [Q(1, 3), 2, 1]]
    for name, dz, want in [("touch", 0, "touching"), ("overlap-1e-3", Q(-1, 1000), "overlap"),
                           ("sep-1e-12", Q(1, 10 ** 12), "separated")]:
        f.contact(f"contact-vertex-face-tetra-{name}", cube, shift(apex, [0, 0, 1 + dz]),
                  f"tetrahedron with its apex at (1/3,1/4,1{'+' if dz >= 0 else ''}{dz}) below the "
                  "rest, over the unit cube's top face", want=want,
                  kind="vertex" if want == "touching" else None,
                  hint={"kind": "face_a", "face": 3} if name == "touch" else None)
    for name, z, want in [("touch", 1.0, "touching"), ("overlap-ulp", dn, "overlap"),
                          ("sep-ulp", up, "separated")]:
        B = [[0.1, 0.3, z], [-1.0, -1.0, 2.0], [2.0, -1.0, 2.0], [0.1, 2.0, 2.0]]
        f.contact(f"contact-vertex-face-f64-{name}", to_f64(cube), B,
                  f"f64 tetrahedron with its apex at (0.1,0.3,{z!r}) over the unit cube's top face",
                  want=want)
    R = (1, 2, 3, 4)
    f.contact("contact-vertex-face-octa-rotated", xform(cube, R),
              xform(xform(octa, s=Q(1, 2), t=[Q(1, 2), Q(1, 3), Q(3, 2)]), R),
              "unit cube and an octahedron of radius 1/2 whose bottom vertex is at (1/2,1/3,1), "
              "both rotated exactly by q=(1,2,3,4)", want="touching", kind="vertex")
    rng = Random(6004)
    for i, (n, m, rep) in enumerate([(16, 14, "rat"), (20, 18, "rat"), (24, 12, "dyadic"),
                                     (14, 22, "rat")]):
        A = make_grain(rng, n, rep, QUATS[i])
        h = canonical_hull(A)
        while True:
            Bs = make_grain(rng, m, "rat", QUATS[i + 4])
            pl, lp = h.faces[rng.randrange(len(h.faces))]
            nv = [Q(x, max(abs(y) for y in pl[:3])) for x in pl[:3]]
            vals = [dot(nv, p) for p in Bs]
            if vals.count(min(vals)) == 1:
                break
        v = Bs[vals.index(min(vals))]
        c = [sum(h.verts[j][k] for j in lp) / len(lp) for k in range(3)]
        for name, eps, want in [("touch", 0, "touching"), ("overlap", Q(-1, 10 ** 4), "overlap"),
                                ("sep", Q(1, 10 ** 9), "separated")]:
            B = shift(Bs, [c[k] - v[k] + eps * nv[k] for k in range(3)])
            f.contact(f"contact-vertex-face-rand-{i:03d}-{name}", A, B,
                      f"random grains (A: {n} points, {REP_TEXT[rep].format(q=QUATS[i])}; B: {m} "
                      f"points, {REP_TEXT['rat'].format(q=QUATS[i + 4])}): B's unique extreme "
                      "vertex against a face normal of A placed at that face's corner average"
                      + (f", then moved by {eps} times that normal scaled to max-norm 1"
                         if eps else ""),
                      want=want, kind="vertex" if want == "touching" else None)

    # ---- touching along a face
    tf = [("stacked", cube, box_corners([0, 0, 1], [1, 1, 2]),
           "B = A moved up by 1: the full top face"),
          ("stacked-offset", cube, box_corners([Q(1, 2), Q(1, 3), 1], [Q(3, 2), Q(4, 3), 2]),
           "B = [1/2,3/2]x[1/3,4/3]x[1,2] on the unit cube"),
          ("small-on-big", cube, box_corners([Q(1, 4), Q(1, 4), 1], [Q(1, 2), Q(1, 2), Q(5, 4)]),
           "a small box standing inside the top face"),
          ("big-under-small", cube, box_corners([-2, -2, -1], [3, 3, 0]),
           "the unit cube standing on a large slab"),
          ("prism8-on-box", box_corners([-1, -1, -1], [1, 1, 0]), prism8,
           "octagonal prism standing on a box: the contact polygon is the octagon"),
          ("tetra-reflected", tet, reflect(tet, [1, 1, 1, -1]),
           "corner tetrahedron and its mirror image in the plane x+y+z = 1: the common triangle")]
    for name, A, B, note in tf:
        f.contact(f"contact-touch-face-{name}", A, B, note, want="touching", kind="face")
    for i, q in enumerate([(1, 2, 3, 4), (3, 1, -2, 1), (2, 3, -1, 1)]):
        _, A, B, note = tf[i]
        t = [Q(7, 3), Q(-1, 9), Q(2, 5)]
        f.contact(f"contact-touch-face-rot-{i:03d}", xform(A, q, t=t), xform(B, q, t=t),
                  f"touch-face-{tf[i][0]} rotated exactly by q={q} and moved by {fmt(t)}",
                  want="touching", kind="face",
                  hint={"kind": "face_a", "face": 5} if i == 0 else None)
    f.contact("contact-touch-face-stacked-f64", box_corners([0, 0, 0], [0.1, 0.1, 0.1]),
              box_corners([0, 0, 0.1], [0.1, 0.1, 0.3]),
              "f64 boxes stacked at the f64 value 0.1", want="touching", kind="face")
    f.contact("contact-touch-face-stacked-1e3",
              box_corners([1000, 1000, 1000], [1001.5, 1001, 1000.25]),
              box_corners([1000.5, 1000.5, 1000.25], [1002, 1001.5, 1001]),
              "dyadic boxes near 1e3 stacked at z = 1000.25", want="touching", kind="face")
    rng = Random(6005)
    for i, (n, rep) in enumerate([(16, "rat"), (22, "rat"), (12, "rat")]):
        A = make_grain(rng, n, rep, QUATS[i + 2])
        h = canonical_hull(A)
        pl = h.faces[rng.randrange(len(h.faces))][0]
        f.contact(f"contact-touch-face-rand-mirror-{i:03d}", A, reflect(A, pl),
                  f"random rational grain ({n} points) and its exact mirror image in one of its "
                  "face planes", want="touching", kind="face")

    # ---- touching along an edge
    te = [("boxes", cube, box_corners([1, 1, 0], [2, 2, 1]),
           "B = [1,2]x[1,2]x[0,1]: the edge x = y = 1"),
          ("boxes-partial", cube, box_corners([1, 1, Q(1, 2)], [2, 2, Q(3, 2)]),
           "B = [1,2]x[1,2]x[1/2,3/2]: half of the edge x = y = 1"),
          ("prism-on-face", cube, [[x, y, z] for x in (Q(1, 4), Q(3, 4))
                                   for y, z in ((Q(1, 2), 1), (0, 2), (1, 2))],
           "triangular prism lying on the unit cube's top face along the segment y = 1/2"),
          ("roof-on-slab", box_corners([-2, -2, -1], [2, 2, 0]), roof(0, (0, 0, 1)),
           "a diamond prism (cube turned 45 degrees) lying on a slab with its bottom edge"),
          ("collinear-edges", cube, roof(0, (0, 2, 1)),
           "a diamond prism whose edge (x in [-1,1], y = 1, z = 1) contains the cube's edge")]
    for name, A, B, note in te:
        f.contact(f"contact-touch-edge-{name}", A, B, note, want="touching", kind="edge",
                  hint={"kind": "face_b", "face": 0} if name == "boxes" else None)
    for i, q in enumerate([(1, 2, 3, 4), (5, 1, 2, -3)]):
        _, A, B, note = te[i]
        f.contact(f"contact-touch-edge-rot-{i:03d}", xform(A, q), xform(B, q),
                  f"touch-edge-{te[i][0]} rotated exactly by q={q}", want="touching", kind="edge")

    # ---- touching at a vertex
    tv = [("cubes", cube, box_corners([1, 1, 1], [2, 2, 2]), "B = [1,2]^3: the corner (1,1,1)"),
          ("tetra-cube", cube, [[0, 0, 0], [-1, 0, 0], [0, -1, 0], [0, 0, -1]],
           "the tetrahedron conv(0, -e1, -e2, -e3) at the unit cube's corner 0"),
          ("octa-tips", octa, shift(octa, [0, 0, 2]), "two octahedra tip to tip along z"),
          ("vertex-on-edge", cube, [[Q(1, 2), 1, 1], [0, 2, 2], [1, 2, 2], [Q(1, 2), Q(3, 2), 3]],
           "a tetrahedron's vertex at the midpoint of the cube's edge y = z = 1"),
          ("f64-corner", box_corners([0, 0, 0], [0.1, 0.1, 0.1]),
           box_corners([0.1, 0.1, 0.1], [0.3, 0.3, 0.3]),
           "f64 boxes meeting at the corner (0.1,0.1,0.1)")]
    for name, A, B, note in tv:
        f.contact(f"contact-touch-vertex-{name}", A, B, note, want="touching", kind="vertex")
    for i, q in enumerate([(1, 2, 3, 4), (2, -1, 0, 3)]):
        _, A, B, note = tv[i]
        f.contact(f"contact-touch-vertex-rot-{i:03d}", xform(A, q), xform(B, q),
                  f"touch-vertex-{tv[i][0]} rotated exactly by q={q}", want="touching",
                  kind="vertex")

    # ---- one ulp
    for name, lo, want in [("sep", up, "separated"), ("overlap", dn, "overlap"),
                           ("touch", 1.0, "touching")]:
        f.contact(f"contact-ulp-{name}-x", box_corners([0.0, 0.0, 0.0], [1.0, 1.0, 1.0]),
                  box_corners([lo, 0.0, 0.0], [2.0, 1.0, 1.0]),
                  f"unit cube and B with min x = {lo!r} (A's max x is 1.0)", want=want)
    for name, lo, want in [("sep", up, "separated"), ("overlap", dn, "overlap")]:
        f.contact(f"contact-ulp-{name}-corner", box_corners([0.0, 0.0, 0.0], [1.0, 1.0, 1.0]),
                  box_corners([lo, lo, lo], [2.0, 2.0, 2.0]),
                  f"unit cube and B = [{lo!r}, 2]^3 at its corner", want=want)
    for name, lo, want in [("sep", math.nextafter(1000.0, 2000.0), "separated"),
                           ("overlap", math.nextafter(1000.0, 0.0), "overlap")]:
        f.contact(f"contact-ulp-{name}-1e3", box_corners([999, 999, 999], [1000, 1000, 1000]),
                  box_corners([lo, 999.5, 999.5], [1001, 1000.5, 1000.5]),
                  f"boxes near 1e3: A's max x = 1000, B's min x = {lo!r} (one ulp of 1000 is "
                  "2^-43)",
                  want=want)
    for name, z, want in [("sep", math.nextafter(0.5, 1.0), "separated"),
                          ("overlap", math.nextafter(0.5, 0.0), "overlap")]:
        f.contact(f"contact-ulp-{name}-tetra-face", tet,
                  [[0.25, 0.25, z], [0.5, 0.5, 2.0], [2.0, 0.0, 1.0], [0.0, 2.0, 1.0]],
                  f"corner tetrahedron and a tetrahedron whose apex (0.25,0.25,{z!r}) is one ulp "
                  "off the slanted face x+y+z = 1", want=want)
    for name, z, want in [("sep", math.nextafter(1000.0, 2000.0), "separated"),
                          ("overlap", math.nextafter(1000.0, 0.0), "overlap")]:
        B = [[p[0], p[1], p[2] + 1001.0] for p in to_f64(roof(1))]
        B = [[p[0], p[1], z if p[2] == 1000.0 else p[2]] for p in B]
        f.contact(f"contact-ulp-{name}-edge-cross-1e3",
                  [[p[0], p[1], p[2] + 999.0] for p in to_f64(roof(0))], B,
                  f"diamond prisms near z = 1e3 with crossing edges, B's bottom edge at z = {z!r}",
                  want=want)

    # ---- overlaps of about 1e-15 of a grain's volume
    f.contact("contact-tiny-slab-1e-15", cube, shift(cube, [1 - Q(1, 10 ** 15), 0, 0]),
              "unit cubes overlapping in a slab of width 1e-15 (exact): V_I = 1e-15",
              want="overlap")
    f.contact("contact-tiny-corner-1e-5", cube, shift(cube, [1 - Q(1, 10 ** 5)] * 3),
              "unit cubes overlapping in a corner cube of side 1e-5: V_I = 1e-15", want="overlap")
    f.contact("contact-tiny-slab-f64", box_corners([0.0, 0.0, 0.0], [1.0, 1.0, 1.0]),
              box_corners([1 - 2.0 ** -50, 0.0, 0.0], [2.0, 1.0, 1.0]),
              "unit cube and B with min x = 1 - 2^-50 (f64): V_I = 2^-50", want="overlap")
    f.contact("contact-tiny-apex-1e-5", cube, shift(apex, [0, 0, 1 - Q(1, 10 ** 5)]),
              "tetrahedron apex 1e-5 deep in the unit cube's top face: a tiny tetrahedron",
              want="overlap")
    f.contact("contact-tiny-edge-cross-1e-5", roof(0), roof(1, (0, 0, 2 - Q(1, 10 ** 5))),
              "diamond prisms with crossing edges 1e-5 deep", want="overlap")
    f.contact("contact-tiny-slab-1e3", box_corners([1000, 0, 0], [1001, 1, 1]),
              box_corners([1001 - 1e-12, 0.25, 0.25], [1002, 0.75, 0.75]),
              "boxes at x = 1e3 overlapping by the f64 1001 - 1e-12 (about 1e-12)", want="overlap")

    # ---- far apart
    f.contact("contact-far-cubes-1e6", cube, shift(cube, [10 ** 6, 0, 0]),
              "unit cubes 1e6 apart along x", want="separated",
              hint={"kind": "face_a", "face": 5})
    f.contact("contact-far-cubes-diagonal", cube, shift(cube, [-1e6, 2e6, -3e6]),
              "unit cubes at (0,0,0) and (-1e6,2e6,-3e6)", want="separated")
    rng = Random(6006)
    A = make_grain(rng, 18, "rat", QUATS[0])
    f.contact("contact-far-rand-rational", A,
              shift(make_grain(rng, 20, "rat", QUATS[1]), [Q(10 ** 9, 7), Q(-10 ** 9, 3), 1]),
              "random rational grains about 5e8 apart", want="separated")
    f.contact("contact-far-rand-f64", make_grain(rng, 22, "f64", QUATS[2]),
              to_f64(shift(make_grain(rng, 16, "f64", QUATS[3]), [1e5, 1e5, -1e5])),
              "random f64 grains 1.7e5 apart", want="separated")
    f.contact("contact-far-tetra-tiny", tet, xform(tet, s=Q(1, 1000), t=[-1000, 0, 0]),
              "a tetrahedron of size 1e-3 at x = -1e3 from a unit one", want="separated")

    # ---- very different sizes (1e-3 against 1)
    for name, z0, want in [("touch", 1.0, "touching"), ("overlap", 0.9995, "overlap"),
                           ("sep", 1.000001, "separated"), ("inside", 0.5, "overlap")]:
        f.contact(f"contact-sizes-box-{name}", cube,
                  box_corners([0.5, 0.5, z0], [0.501, 0.501, z0 + 0.001]),
                  f"unit cube and a 1e-3 f64 box with its bottom at z = {z0!r}", want=want)
    f.contact("contact-sizes-tetra-corner", cube, xform(tet, s=Q(1, 1000), t=[1, 1, 1]),
              "a 1e-3 tetrahedron with its corner at the unit cube's corner (1,1,1)",
              want="touching", kind="vertex")
    f.contact("contact-sizes-tetra-corner-in", cube, xform(tet, s=Q(-1, 1000), t=[1, 1, 1]),
              "a 1e-3 tetrahedron in the unit cube's corner (1,1,1), three faces flush",
              want="overlap")

    # ---- large coordinates with small overlaps
    f.contact("contact-large-boxes-f64-1e-9", box_corners([1000, 1000, 1000], [1001, 1001, 1001]),
              box_corners([1001 - 1e-9, 1000.5, 1000.5], [1002, 1001.5, 1001.5]),
              "boxes at 1e3 overlapping by about 1e-9 (the f64 1001 - 1e-9)", want="overlap")
    f.contact("contact-large-boxes-rational-1e-9",
              box_corners([1000, 1000, 1000], [1001, 1001, 1001]),
              box_corners([1001 - Q(1, 10 ** 9), Q(2001, 2), Q(2001, 2)],
                          [1002, Q(2003, 2), Q(2003, 2)]),
              "boxes at 1e3 overlapping by exactly 1e-9", want="overlap")
    f.contact("contact-large-tetra-apex-1e-6", shift(cube, [1000, -1000, 1000]),
              shift(apex, [1000, -1000, 1001 - Q(1, 10 ** 6)]),
              "cube and tetrahedron at (1e3,-1e3,1e3), the apex 1e-6 deep", want="overlap")

    # ---- degenerate grains
    f.contact("contact-degen-flat-b", cube,
              [[0, 0, Q(1, 2)], [1, 0, Q(1, 2)], [0, 1, Q(1, 2)], [1, 1, Q(1, 2)]],
              "B is a flat square through the unit cube", want="degenerate", k_n=False)
    f.contact("contact-degen-segment-a", [[0, 0, 0], [1, 1, 1], [Q(1, 2), Q(1, 2), Q(1, 2)]], cube,
              "A is a segment", want="degenerate", k_n=False)
    f.contact("contact-degen-point-b", cube, [[Q(1, 2)] * 3] * 4,
              "B is one point listed 4 times", want="degenerate", k_n=False)

    # ---- random grain pairs
    rng = Random(6100)
    lams = [0, Fr(1, 4), Fr(1, 2), Fr(9, 10), Fr(99, 100), 1 - Fr(1, 10 ** 5), 1,
            1 + Fr(1, 10 ** 9), Fr(101, 100), 2]
    sizes = [(12, 12), (14, 18), (16, 20), (20, 16), (25, 25), (12, 22), (18, 14), (22, 24),
             (15, 13), (24, 19), (13, 25), (20, 20), (17, 21), (8, 12), (10, 16), (30, 26),
             (35, 30), (40, 40), (4, 4), (4, 24)]
    repc = [("rat", "rat"), ("f64", "f64"), ("rat", "f64"), ("f64", "rat"), ("dyadic", "rat"),
            ("rat", "dyadic")]
    counter = [0]
    for i, (nA, nB) in enumerate(sizes):
        ra, rb = repc[i % len(repc)]
        rand_series(f, "contact-rand", counter, rng, nA, nB, ra, rb, lams,
                    QUATS[i % len(QUATS)], QUATS[(i + 5) % len(QUATS)], hint_every=11)
    counter = [0]
    for i, (ra, rb) in enumerate([("f64", "f64"), ("rat", "rat"), ("f64", "rat")]):
        rand_series(f, "contact-large-rand", counter, rng, 16 + 2 * i, 14 + 3 * i, ra, rb,
                    [Fr(1, 2), Fr(99, 100), 1 - Fr(1, 10 ** 6), 1, 1 + Fr(1, 10 ** 6)],
                    QUATS[i], QUATS[i + 3], offset=[1000.25, -999.75, 1000.5] if ra == "f64" else
                    [Fr(10 ** 4, 3), Fr(-1000), Fr(2001, 2)], extra=" at coordinates about 1e3")
    counter = [0]
    for i, (ra, rb) in enumerate([("rat", "rat"), ("f64", "f64"), ("rat", "f64")]):
        rand_series(f, "contact-sizes-rand", counter, rng, 20, 12 + 4 * i, ra, rb,
                    [0, Fr(1, 2), 1 - Fr(1, 1000), 1, 1 + Fr(1, 1000)], QUATS[i + 1],
                    QUATS[i + 7], scaleB=Fr(1, 1000) if rb == "rat" else 1e-3,
                    extra=" of sizes 1 and 1e-3")
    counter = [0]
    rand_series(f, "contact-far-rand", counter, rng, 16, 18, "rat", "f64", [10 ** 3, 10 ** 6],
                QUATS[4], QUATS[8])
    return f


def check_contact(raw, plain, exp):
    """--check for one contact case: recompute both canonical hulls from the parsed text and
    verify their structure, recompute the status and verify its certificate directly, and check
    the note's touching kind, the hint's indices and k_n."""
    cid = raw["id"]
    assert cid.startswith("contact-") and set(raw) <= {"id", "op", "note", "a", "b", "k_n", "hint"}

    def grain(key):
        g = raw[key]
        assert set(g) == {"vertices"} and all(len(p) == 3 for p in g["vertices"]), cid
        return [[Fr(c) if isinstance(c, str) else c for c in p] for p in g["vertices"]]

    a, b = grain("a"), grain("b")
    HULL_CACHE.clear()
    ha, hb = canonical_hull(a), canonical_hull(b)
    for h, pts in ((ha, a), (hb, b)):
        if h is not None:
            verify_hull(h, pts)
    status, cert = contact_classify(a, b)
    verify_contact(status, cert, a, b)
    check_degen_name(cid, "degenerate" if status == "degenerate" else "ok")
    assert exp is not None, cid
    if exp != "unknown":
        assert exp == status, (cid, exp, status)
    m = re.search(r"touching kind (\w+)", raw["note"])
    assert (m is not None) == (status == "touching"), cid
    if m:
        assert m.group(1) == cert["kind"], (cid, cert["kind"])
    if "k_n" in raw:
        k = plain["k_n"]
        assert isinstance(k, (str, int, float)) and not isinstance(k, bool), cid
        assert Fr(raw["k_n"]) > 0, cid
    if "hint" in raw:
        h = plain["hint"]
        ints = [h[k] for k in ("face",) if k in h] + h.get("edge_a", []) + h.get("edge_b", [])
        assert all(type(i) is int for i in ints), cid
        assert ha is not None and hb is not None and valid_hint(h, ha, hb), cid
    return 1
