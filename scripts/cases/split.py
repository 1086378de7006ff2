"""golden/cases/split.json: the crushing criterion of a loaded grain (src/geometry/split/,
golden/README.md op `split`). Every case states "expect: split", "expect: intact" or "expect:
degenerate", and --check re-derives it exactly from the emitted text: the exact hull, volume and
centroid; the exact stress sigma = (1/V) sym(sum l F^T); its eigenvalues either from a certificate
(claimed exact values whose elementary symmetric functions must equal the exact trace, sum of
principal 2x2 minors and determinant of sigma) or bracketed by exact sign changes of the
characteristic polynomial around float estimates (three disjoint brackets, three roots); and the
decision sigma_e > f_t = f0 (r0 / r_eq)^(a/b), r_eq^3 = 3 V / (4 pi), compared after raising both
sides to the power 3b, with pi between 3.14159265358979323846 and 3.14159265358979323847."""

import math
import re
from fractions import Fraction as Fr
from random import Random

from exact_hull import HULL_CACHE, affine_rank, canonical_hull, exact, hull_mass, sub, xpt

from .collect import File, check_degen_name, emit, emit_all
from .geometry import QUATS, box_corners, matvec, quat_rotation, unit_f64, verify_hull, xform
from .sampling import rand_cloud, rand_dir


PI_LO = Fr(314159265358979323846, 10 ** 20)


PI_HI = Fr(314159265358979323847, 10 ** 20)


SPLIT_DEFAULTS = {"f0": Fr(500000000), "r0": Fr(1, 1000), "alpha": Fr(1)}


def split_stress(vol, cen, contacts):
    """Exact sigma = (1/V) sym(sum l F^T), l = point - centroid (contacts: exact (point, force))."""
    s = [[Fr(0)] * 3 for _ in range(3)]
    for p, f in contacts:
        l = sub(p, cen)
        for i in range(3):
            for j in range(3):
                s[i][j] += l[i] * f[j]
    return [[(s[i][j] + s[j][i]) / (2 * vol) for j in range(3)] for i in range(3)]


def char_coeffs(m):
    """(trace, sum of principal 2x2 minors, determinant): p(x) = x^3 - t x^2 + s x - d."""
    t = m[0][0] + m[1][1] + m[2][2]
    s = (m[0][0] * m[1][1] - m[0][1] * m[1][0] + m[0][0] * m[2][2] - m[0][2] * m[2][0]
         + m[1][1] * m[2][2] - m[1][2] * m[2][1])
    d = (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
         - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
         + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))
    return t, s, d


def float_eigs(m):
    """Float eigenvalue estimates of a symmetric 3x3 matrix (cyclic Jacobi; only a guess)."""
    a = [[float(x) for x in row] for row in m]
    for _ in range(60):
        off = a[0][1] ** 2 + a[0][2] ** 2 + a[1][2] ** 2
        if off == 0.0:
            break
        for i, j in ((0, 1), (0, 2), (1, 2)):
            if a[i][j] == 0.0:
                continue
            th = (a[j][j] - a[i][i]) / (2 * a[i][j])
            t = (1.0 if th >= 0 else -1.0) / (abs(th) + math.sqrt(th * th + 1))
            c = 1 / math.sqrt(t * t + 1)
            s = t * c
            for k in range(3):
                aki, akj = a[k][i], a[k][j]
                a[k][i], a[k][j] = c * aki - s * akj, s * aki + c * akj
            for k in range(3):
                aik, ajk = a[i][k], a[j][k]
                a[i][k], a[j][k] = c * aik - s * ajk, s * aik + c * ajk
    return sorted(a[k][k] for k in range(3))


def eig_brackets(m, claimed=None):
    """Exact brackets [(lo, hi)] of the ascending eigenvalues of m (points when exact), from a
    verified claim of exact eigenvalues or from sign changes of p around float estimates."""
    t, s, d = char_coeffs(m)
    if claimed is not None:
        e = sorted(Fr(x) for x in claimed)
        assert sum(e) == t and e[0] * e[1] + e[0] * e[2] + e[1] * e[2] == s, claimed
        assert e[0] * e[1] * e[2] == d, claimed
        return [(x, x) for x in e]

    def p(x):
        return ((x - t) * x + s) * x - d

    g = float_eigs(m)
    scale = max(abs(x) for x in g)
    assert scale > 0
    for rel in (1e-13, 1e-10, 1e-7, 1e-4):
        delta = scale * rel
        br = [(Fr(x - delta), Fr(x + delta)) for x in g]
        if all(br[k][1] < br[k + 1][0] for k in range(2)) and \
                all(p(lo) * p(hi) < 0 for lo, hi in br):
            return br
    return None


def strength_power(vol, st):
    """For alpha = a/b (b > 0): bounds [lo, hi] of f_t^(3b) = f0^(3b) r0^(3a) (4 pi / (3 V))^a,
    and 3b. alpha = 0: (f0, f0) and 1 (f_t = f0 exactly)."""
    a, b = st["alpha"].numerator, st["alpha"].denominator
    if a == 0:
        return (st["f0"], st["f0"]), 1
    base = st["f0"] ** (3 * b) * st["r0"] ** (3 * a) * (Fr(4) / (3 * vol)) ** a
    ends = sorted([base * PI_LO ** a, base * PI_HI ** a])
    return (ends[0], ends[1]), 3 * b


def split_decide(br, vol, st, criterion, m):
    """'split' / 'intact' when certain from the exact brackets, else None."""
    (flo, fhi), n = strength_power(vol, st)
    if criterion == "yade_von_mises":
        t = m[0][0] + m[1][1] + m[2][2]
        q = (3 * sum(m[i][j] ** 2 for i in range(3) for j in range(3)) - t * t) / 2
        # sigma_vm = sqrt(q) > f_t  <=>  q^n > (f_t^n)^2 (both sides non-negative)
        if q ** n > fhi ** 2:
            return "split"
        if q ** n < flo ** 2 or (n == 1 and flo == fhi and q == flo ** 2):
            return "intact"
        return None
    lo = br[2][0] - br[0][1] / 2
    hi = br[2][1] - br[0][0] / 2
    if hi <= 0 or (hi > 0 and hi ** n < flo) or (lo == hi and n == 1 and hi == flo):
        return "intact"
    if lo > 0 and lo ** n > fhi:
        return "split"
    return None


def above_strength(lo, hi, vol, st):
    """Whether x > f_t(st) for a value x >= 0 known to lie in [lo, hi]: True / False when certain
    from the exact bounds of f_t^(3b), else None."""
    (flo, fhi), n = strength_power(vol, st)
    if lo == hi and n == 1 and flo == fhi:
        return lo > flo
    if lo > 0 and lo ** n > fhi:
        return True
    if hi <= 0 or hi ** n < flo:
        return False
    return None


def split_decide_tau(br, vol, st, sst, m):
    """tau_max (YADE's SplitPolyTauMax): the shear test tau = (s1 - s3) / 2 > f_tau when a shear
    strength sst is given, else (or when it holds) the normal test max(s1, -s3) > f_n; the mode
    of a split: "shear", "normal-I" or "normal-III" (the sign of s1 + s3 = tr - s2, a tie
    choosing III, also when s1 = s3). (decision, mode), or None when not certain from the brackets."""
    if sst is not None:
        r = above_strength((br[2][0] - br[0][1]) / 2, (br[2][1] - br[0][0]) / 2, vol, sst)
        if r is None:
            return None
        if r:
            return "split", "shear"
    r = above_strength(max(br[2][0], -br[0][1]), max(br[2][1], -br[0][0]), vol, st)
    if r is None:
        return None
    if not r:
        return "intact", None
    if br[0] == br[2] and br[0][0] == br[0][1]:
        return "split", "normal-III"  # sigma = s Id: |s1| = |s3|, the tie
    t = m[0][0] + m[1][1] + m[2][2]
    lo2, hi2 = br[1]
    if lo2 == hi2:
        return "split", "normal-I" if t > lo2 else "normal-III"
    if hi2 < t:
        return "split", "normal-I"
    if lo2 > t:
        return "split", "normal-III"
    return None


def split_expect(vertices, contacts, criterion="paper", strength=None, eig=None,
                 shear_strength=None):
    """The exact expectation of a split case (also used by --check on the parsed text):
    (decision, mode), mode None except for a tau_max split."""
    vm = hull_mass(vertices) if affine_rank(vertices) >= 3 else None
    if vm is None:
        return "degenerate", None
    vol, cen = vm
    m = split_stress(vol, cen, [(xpt(p), xpt(f)) for p, f in contacts])
    st = dict(SPLIT_DEFAULTS)
    st.update({k: exact(v) for k, v in (strength or {}).items()})
    br = eig_brackets(m, eig)
    assert br is not None, "eigenvalues not bracketed: give a certificate"
    if criterion == "tau_max":
        sst = None
        if shear_strength is not None:
            sst = dict(SPLIT_DEFAULTS)
            sst.update({k: exact(v) for k, v in shear_strength.items()})
        e = split_decide_tau(br, vol, st, sst, m)
        assert e is not None, "too close to the threshold for the check"
        return e
    e = split_decide(br, vol, st, criterion, m)
    assert e is not None, "too close to the threshold for the check"
    return e, None


def float_ratio(vertices, contacts, criterion="paper", strength=None):
    """Float estimate of sigma_e / f_t (to choose load scales; never an expectation)."""
    vol, cen = hull_mass(vertices)
    m = split_stress(vol, cen, [(xpt(p), xpt(f)) for p, f in contacts])
    st = dict(SPLIT_DEFAULTS)
    st.update({k: exact(v) for k, v in (strength or {}).items()})
    g = float_eigs(m)
    if criterion == "yade_von_mises":
        se = math.sqrt(max(0.0, ((g[0] - g[1]) ** 2 + (g[0] - g[2]) ** 2 + (g[1] - g[2]) ** 2) / 2))
    elif criterion == "tau_shear":
        se = (g[2] - g[0]) / 2
    elif criterion == "tau_normal":
        se = max(g[2], -g[0])
    else:
        se = g[2] - g[0] / 2
    r_eq = (3 * float(vol) / (4 * math.pi)) ** (1 / 3)
    return se / (float(st["f0"]) * (float(st["r0"]) / r_eq) ** float(st["alpha"]))


class SplitFile(File):
    def split(self, cid, vertices, contacts, note, criterion=None, strength=None, eig=None,
              want=None, shear_strength=None, gap=None, want_mode=None):
        e, mode = split_expect(vertices, contacts, criterion or "paper", strength, eig,
                               shear_strength)
        if want is not None:
            assert e == want, (cid, e, want)
        if want_mode is not None:
            assert mode == want_mode, (cid, mode, want_mode)
        check_degen_name(cid, "degenerate" if e == "degenerate" else "ok")
        tail = (f"; mode: {mode}" if mode else "") + f"; expect: {e}"
        case = {"id": cid, "op": "split", "note": f"{note}{tail}",
                "vertices": emit_all(vertices),
                "contacts": [{"point": emit_all(p), "force": emit_all(f)} for p, f in contacts]}
        if criterion is not None:
            case["criterion"] = criterion
        if strength is not None:
            case["strength"] = {k: emit(v) for k, v in strength.items()}
        if shear_strength is not None:
            case["shear_strength"] = {k: emit(v) for k, v in shear_strength.items()}
        if gap is not None:
            case["gap"] = emit(gap)
        self.add(case, cert={"eig": eig})
        return e


def box_load(lo, hi, pressures, shear=None):
    """Contacts on the six faces of the box [lo, hi]: face k pushed by the force
    -pressures[k] * A_k along its outward normal at its centre (positive = compression), as a
    float force magnitude (the exact stress follows from the emitted value). Optional shear
    (T, i, j): tangential forces T e_j on the faces normal to e_i (and -T e_j on the opposite)."""
    lo_x, hi_x = xpt(lo), xpt(hi)
    mid = [(lo_x[k] + hi_x[k]) / 2 for k in range(3)]
    out = []
    for k in range(3):
        if pressures[k] == 0:
            continue
        for side, sign in ((hi, 1), (lo, -1)):
            pt = list(mid)
            pt[k] = xpt(side)[k]
            f = [0, 0, 0]
            f[k] = -sign * pressures[k]
            out.append((pt, f))
    if shear:
        t, i, j = shear
        for side, sign in ((hi, 1), (lo, -1)):
            pt = list(mid)
            pt[i] = xpt(side)[i]
            f = [0, 0, 0]
            f[j] = sign * t
            out.append((pt, f))
    return out


def face_area(lo, hi, k):
    lo_x, hi_x = xpt(lo), xpt(hi)
    s = [hi_x[i] - lo_x[i] for i in range(3)]
    return s[(k + 1) % 3] * s[(k + 2) % 3]


def float_strength(vol, st=None):
    s = dict(SPLIT_DEFAULTS)
    s.update({k: exact(v) for k, v in (st or {}).items()})
    r_eq = (3 * float(vol) / (4 * math.pi)) ** (1 / 3)
    return float(s["f0"]) * (float(s["r0"]) / r_eq) ** float(s["alpha"])


def rotate_load(contacts, q):
    R = quat_rotation(*q)
    return [(matvec(R, xpt(p)), matvec(R, xpt(f))) for p, f in contacts]


def surface_points(rng, verts, faces, n):
    """n random points on the hull surface (float rounding of exact convex combinations of a face's
    corners) with the face's outward unit normal (float)."""
    out = []
    for _ in range(n):
        pl, lp = faces[rng.randrange(len(faces))]
        w = [rng.randint(1, 20) for _ in lp]
        tot = sum(w)
        p = [sum(Fr(wi, tot) * verts[i][k] for wi, i in zip(w, lp)) for k in range(3)]
        out.append(([float(c) for c in p], unit_f64([float(c) for c in pl[:3]])))
    return out


def inward_force(rng, nrm, mag, friction=0.5):
    """A force pressing into the grain: -mag n plus a tangential part below friction * mag."""
    t = rand_dir(rng)
    tn = sum(t[k] * nrm[k] for k in range(3))
    t = [t[k] - tn * nrm[k] for k in range(3)]
    tl = math.sqrt(sum(x * x for x in t)) or 1.0
    fr = rng.uniform(0, friction) * mag / tl
    return [-mag * nrm[k] + fr * t[k] for k in range(3)]


def random_grain(rng, kind, nmax):
    """The hull of 6 to nmax random `kind` points at ballast size (15 to 30 mm; a rational cloud
    scaled by a rational near the size): (n, size, points, hull or None)."""
    n = rng.randint(6, nmax)
    size = rng.uniform(0.015, 0.03)
    cloud = rand_cloud(rng, n, kind)
    if kind == "rational":
        pts = [[c * Fr(size).limit_denominator(1000) for c in p] for p in cloud]
    else:
        pts = [[c * size for c in p] for p in cloud]
    return n, size, pts, canonical_hull(pts)


def ball_grain(rng):
    """The hull of 8 to 24 random points in the ball of radius 20 mm: (n, points, hull)."""
    n = rng.randint(8, 24)
    pts = [[c * 0.02 for c in p] for p in rand_cloud(rng, n, "ball")]
    return n, pts, canonical_hull(pts)


def pressing_load(rng, h, nc):
    """nc random points on the surface of the hull h, each pressed inwards by a force of magnitude
    0.2 to 1 with friction."""
    sp = surface_points(rng, h.verts, h.faces, nc)
    return [(p, inward_force(rng, nrm, rng.uniform(0.2, 1.0))) for p, nrm in sp]


def scaled_load(rng, load, ratio):
    """The load scaled so that a stress ratio, `ratio` for the load as given, becomes a random
    target in [0.3, 0.9] or [1.1, 3.0]: (target, the scaled load)."""
    target = rng.choice([rng.uniform(0.3, 0.9), rng.uniform(1.1, 3.0)])
    s = target / ratio
    return target, [(p, [s * x for x in fv]) for p, fv in load]


def gen_split():
    f = SplitFile("split")
    unit = ([0, 0, 0], [1, 1, 1])
    boxes = [
        ("unit-cube", unit),
        ("ballast-cube", ([0, 0, 0], [0.04, 0.04, 0.04])),
        ("box-50-40-30", ([0, 0, 0], [0.05, 0.04, 0.03])),
        ("box-offset", ([0.1, -0.2, 0.3], [0.13, -0.155, 0.338])),
        ("box-rational", ([Fr(-1, 50), Fr(-1, 60), Fr(-1, 70)], [Fr(1, 50), Fr(1, 60), Fr(1, 70)])),
    ]
    # uniaxial compression: sigma = diag with -P/A_k on axis k, sigma_e = P/(2 A_k); threshold
    # P* = 2 A_k f_t, loads P*(1 -+ 1e-9)
    for name, (lo, hi) in boxes:
        vol = hull_mass(box_corners(lo, hi))[0]
        ft = float_strength(vol)
        for k in range(3):
            a = face_area(lo, hi, k)
            for side, fac in (("below", 1 - 1e-9), ("above", 1 + 1e-9)):
                p = 2 * float(a) * ft * fac
                pr = [0, 0, 0]
                pr[k] = p
                eig = [Fr(0), Fr(0), -exact(p) / a]
                f.split(f"split-uniaxial-{name}-{'xyz'[k]}-{side}", box_corners(lo, hi),
                        box_load(lo, hi, pr),
                        f"{name} squeezed along {'xyz'[k]} by P = 2 A f_t (1 {'-' if fac < 1 else '+'}"
                        " 1e-9) at its face centres: sigma_e = P / (2 A), just "
                        f"{side} the strength", eig=eig,
                        want="intact" if fac < 1 else "split")
    # the same, rotated exactly (R(q) rational): the stress is R sigma R^T, same eigenvalues
    lo, hi = boxes[2][1]
    vol = hull_mass(box_corners(lo, hi))[0]
    ft = float_strength(vol)
    for q in QUATS[:4]:
        for side, fac in (("below", 1 - 1e-9), ("above", 1 + 1e-9)):
            p = 2 * float(face_area(lo, hi, 2)) * ft * fac
            eig = [Fr(0), Fr(0), -exact(p) / face_area(lo, hi, 2)]
            verts = xform(box_corners(lo, hi), q)
            qs = "".join(str(x) for x in q).replace("-", "m")
            f.split(f"split-uniaxial-rotated-q{qs}-{side}", verts,
                    rotate_load(box_load(lo, hi, [0, 0, p]), q),
                    f"box 50 x 40 x 30 mm rotated by R(q), q = {list(q)}, squeezed along its third "
                    f"axis just {side} the strength", eig=eig,
                    want="intact" if fac < 1 else "split")
    # strength parameters: f0, alpha, r0 (cube of 40 mm squeezed along z)
    lo, hi = boxes[1][1]
    vol = hull_mass(box_corners(lo, hi))[0]
    a = face_area(lo, hi, 2)
    variants = [("f0-400", {"f0": 400e6}), ("f0-600", {"f0": 600e6}), ("alpha-2", {"alpha": 2}),
                ("alpha-half", {"alpha": Fr(1, 2)}), ("alpha-minus-third", {"alpha": Fr(-1, 3)}),
                ("r0-cm", {"r0": Fr(1, 100)}), ("r0-f64", {"r0": 0.001}),
                ("all", {"f0": 4.5e8, "r0": 0.002, "alpha": Fr(3, 4)})]
    for name, st in variants:
        ft = float_strength(vol, st)
        for side, fac in (("below", 1 - 1e-9), ("above", 1 + 1e-9)):
            p = 2 * float(a) * ft * fac
            f.split(f"split-strength-{name}-{side}", box_corners(lo, hi),
                    box_load(lo, hi, [0, 0, p]),
                    f"40 mm cube squeezed along z, strength {st}: just {side} f_t",
                    strength=st, eig=[Fr(0), Fr(0), -exact(p) / a],
                    want="intact" if fac < 1 else "split")
    # exact ties (alpha = 0: f_t = f0): sigma_e = f0 exactly does not split (strictly greater)
    st0 = {"f0": Fr(125000), "alpha": 0}
    cube = box_corners(*unit)
    for name, p, want in (("tie", Fr(250000), "intact"),
                          ("tie-plus", Fr(250000) * (1 + Fr(1, 2 ** 60)), "split"),
                          ("tie-minus", Fr(250000) * (1 - Fr(1, 2 ** 60)), "intact")):
        f.split(f"split-exact-{name}", cube, box_load(*unit, [p, 0, 0]),
                f"unit cube squeezed along x by P = {p}: sigma_e = P/2 against f_t = f0 = 125000 "
                "(alpha = 0), exactly", strength=st0, eig=[Fr(0), Fr(0), -p], want=want)
    f.split("split-exact-tie-rotated", xform(cube, (1, 2, 3, 4)),
            rotate_load(box_load(*unit, [Fr(250000), 0, 0]), (1, 2, 3, 4)),
            "the exact tie in a rotated frame (R(1,2,3,4)): sigma_e = f0 exactly",
            strength=st0, eig=[Fr(0), Fr(0), Fr(-250000)], want="intact")
    # hydrostatic (all three equal): compression never splits, tension does
    lo, hi = boxes[1][1]
    a = face_area(lo, hi, 0)
    for name, p, q in (("compression", 4e7, None), ("tension", -8e7, None),
                       ("compression-rotated", 4e7, (2, -1, 0, 3)),
                       ("tension-rotated", -8e7, (3, 1, -2, 1))):
        verts, load = box_corners(lo, hi), box_load(lo, hi, [p * float(a)] * 3)
        if q:
            verts, load = xform(verts, q), rotate_load(load, q)
        s = -exact(p * float(a)) / a
        f.split(f"split-hydrostatic-{name}", verts, load,
                f"40 mm cube under equal pressure {p} Pa on all faces (negative: tension): "
                "sigma = p Id, the axes are the coordinate axes", eig=[s, s, s])
    # axisymmetric (two equal): box 50 x 40 x 30 mm, pressures p on x and y faces, q on z
    lo, hi = boxes[2][1]
    A = [face_area(lo, hi, k) for k in range(3)]
    axi = [("double-top", 1e7, 5e7), ("double-bottom", 5e7, 1e7), ("uniaxial-tension", 0.0, -4e7),
           ("lateral-tension", -2e6, 3e7)]
    for name, p, q in axi:
        lo2, hi2 = [0, 0, 0], [0.04, 0.04, 0.03]  # square section: equal forces, equal stresses
        A2 = [face_area(lo2, hi2, k) for k in range(3)]
        for rot in (None, (1, 1, 1, 1), (2, 3, -1, 1)):
            pr = [p * float(A2[0]), p * float(A2[0]), q * float(A2[2])]
            eig = sorted([-exact(pr[0]) / A2[0], -exact(pr[0]) / A2[0], -exact(pr[2]) / A2[2]])
            verts, load = box_corners(lo2, hi2), box_load(lo2, hi2, pr)
            if rot:
                verts, load = xform(verts, rot), rotate_load(load, rot)
            tag = "" if rot is None else "-rotated-" + "".join(str(x) for x in rot).replace("-", "m")
            f.split(f"split-axisymmetric-{name}{tag}", verts, load,
                    f"40 x 40 x 30 mm box, pressure {p} Pa on the x and y faces and {q} Pa on z "
                    f"({'rotated by R(' + str(list(rot)) + ')' if rot else 'axis-aligned'}): two "
                    "equal principal stresses", eig=eig)
    # triaxial: three distinct pressures
    for i, (px, py, pz) in enumerate([(1e7, 2e7, 4e7), (-1e7, 2e7, 6e7), (3e7, -5e6, 1e6),
                                      (8e6, 9e6, 1e7)]):
        for rot in (None, QUATS[4 + i]):
            pr = [px * float(A[0]), py * float(A[1]), pz * float(A[2])]
            eig = sorted(-exact(pr[k]) / A[k] for k in range(3))
            verts, load = box_corners(lo, hi), box_load(lo, hi, pr)
            if rot:
                verts, load = xform(verts, rot), rotate_load(load, rot)
            f.split(f"split-triaxial-{i}{'-rotated' if rot else ''}", verts, load,
                    f"50 x 40 x 30 mm box, pressures {px}, {py}, {pz} Pa on the x, y, z faces"
                    f"{' (rotated by R(' + str(list(rot)) + '))' if rot else ''}: three distinct "
                    "rational principal stresses", eig=eig)
    # pure shear: tangential couples, sigma_xy = tau: principal stresses tau, 0, -tau
    for i, (name, (lo2, hi2), t, ij) in enumerate([
            ("cube-xy", unit, 3e7, (0, 1)), ("ballast-yz", boxes[1][1], 5e4, (1, 2)),
            ("box-zx", boxes[2][1], 4e4, (2, 0))]):
        load = box_load(lo2, hi2, [0, 0, 0], shear=(t, ij[0], ij[1]))
        vol, cen = hull_mass(box_corners(lo2, hi2))
        tau = split_stress(vol, cen, [(xpt(p), xpt(fv)) for p, fv in load])[ij[0]][ij[1]]
        f.split(f"split-shear-{name}", box_corners(lo2, hi2), load,
                f"{name}: a tangential couple {t} N on the faces normal to e_{ij[0]}, along "
                f"e_{ij[1]}: pure shear, principal stresses tau, 0, -tau at 45 degrees",
                eig=[-tau, Fr(0), tau])
    # von Mises (YADE's PolyhedraSplitter): uniaxial sigma_vm = P / A, threshold P* = A f_t
    for name, (lo2, hi2) in boxes[1:3]:
        vol = hull_mass(box_corners(lo2, hi2))[0]
        ft = float_strength(vol)
        a2 = face_area(lo2, hi2, 0)
        for side, fac in (("below", 1 - 1e-9), ("above", 1 + 1e-9)):
            p = float(a2) * ft * fac
            f.split(f"split-vonmises-uniaxial-{name}-{side}", box_corners(lo2, hi2),
                    box_load(lo2, hi2, [p, 0, 0]),
                    f"{name} squeezed along x by P = A f_t (1 {'-' if fac < 1 else '+'} 1e-9): "
                    f"YADE's von Mises stress P / A just {side} the strength",
                    criterion="yade_von_mises", eig=[-exact(p) / a2, Fr(0), Fr(0)],
                    want="intact" if fac < 1 else "split")
    for i, (px, py, pz) in enumerate([(1e7, 2e7, 4e7), (-1e7, 2e7, 6e7)]):
        pr = [px * float(A[0]), py * float(A[1]), pz * float(A[2])]
        f.split(f"split-vonmises-triaxial-{i}", box_corners(lo, hi), box_load(lo, hi, pr),
                f"50 x 40 x 30 mm box, pressures {px}, {py}, {pz} Pa: von Mises criterion",
                criterion="yade_von_mises", eig=sorted(-exact(pr[k]) / A[k] for k in range(3)))
    f.split("split-vonmises-hydrostatic", box_corners(lo, hi),
            box_load(lo, hi, [4e7 * float(A[k]) for k in range(3)]),
            "hydrostatic compression: von Mises stress 0 (a perfect square), never splits",
            criterion="yade_von_mises",
            eig=[-exact(4e7 * float(A[k])) / A[k] for k in range(3)], want="intact")
    # random grains (hulls of random clouds at ballast size), 2-8 contacts on the surface with
    # inward forces and friction, scaled so that sigma_e / f_t is about a chosen ratio
    rng = Random(9001)
    kinds = ["ball", "cube", "sphere", "short", "rational"]
    for i in range(48):
        kind = kinds[i % len(kinds)]
        n, size, pts, h = random_grain(rng, kind, 30)
        if h is None:
            continue
        crit = "yade_von_mises" if i % 6 == 5 else None
        nc = rng.randint(2, 8)
        base = pressing_load(rng, h, nc)
        ratio = float_ratio(pts, base, crit or "paper")
        if not ratio > 0:
            # all contacts on one side (sigma_e <= 0): a tension load instead
            base = [(p, [-x for x in fv]) for p, fv in base]
            ratio = float_ratio(pts, base, crit or "paper")
        target, load = scaled_load(rng, base, ratio)
        f.split(f"split-random-{i:03d}-{kind}-n{n}-c{nc}", pts, load,
                f"hull of {n} random {kind} points ({size:.4f} m), {nc} contacts on its surface "
                f"pressing inwards with friction, scaled to sigma_e / f_t about {target:.2f}"
                + (" (von Mises)" if crit else ""), criterion=crit)
    # random equilibrated loads: pairs of opposite forces at two surface points
    rng = Random(9002)
    for i in range(8):
        n, pts, h = ball_grain(rng)
        pairs = rng.randint(1, 3)
        sp = surface_points(rng, h.verts, h.faces, 2 * pairs)
        load = []
        for k in range(pairs):
            (p1, _), (p2, _) = sp[2 * k], sp[2 * k + 1]
            d = unit_f64([p1[j] - p2[j] for j in range(3)])
            mag = rng.uniform(0.5, 1.0)
            load.append((p1, [-mag * x for x in d]))
            load.append((p2, [mag * x for x in d]))
        target, load = scaled_load(rng, load, float_ratio(pts, load))
        f.split(f"split-equilibrated-{i:03d}-n{n}-pairs{pairs}", pts, load,
                f"hull of {n} random points, {pairs} pair(s) of opposite forces along the line "
                f"through two surface points (zero net force and torque), sigma_e / f_t about "
                f"{target:.2f}")
    # sizes: a 1 mm grain (f_t about f0) and a 1 m block; a rational tetrahedron
    mm = ([0, 0, 0], [0.001, 0.001, 0.001])
    ft = float_strength(hull_mass(box_corners(*mm))[0])
    f.split("split-size-1mm", box_corners(*mm), box_load(*mm, [3 * ft * 1e-6, 0, 0]),
            "a 1 mm cube squeezed to sigma_e = 1.5 f_t: f_t is about 1.6 f0 at this size",
            eig=[-exact(3 * ft * 1e-6) / face_area(*mm, 0), Fr(0), Fr(0)], want="split")
    m1 = ([0, 0, 0], [1, 1, 1])
    ft = float_strength(Fr(1))
    f.split("split-size-1m", box_corners(*m1), box_load(*m1, [0, 1.6 * ft, 0]),
            "a 1 m cube squeezed to sigma_e = 0.8 f_t (f_t about 0.8 MPa at this size)",
            eig=[-exact(1.6 * ft), Fr(0), Fr(0)], want="intact")
    tet = [[0, 0, 0], [Fr(1, 30), 0, 0], [0, Fr(1, 40), 0], [Fr(1, 90), Fr(1, 70), Fr(1, 50)]]
    f.split("split-rational-tetrahedron", tet,
            [([Fr(1, 90), Fr(1, 70), Fr(1, 50)], [0, 0, Fr(-3, 2) * 10 ** 5]),
             ([Fr(1, 60), Fr(1, 80), 0], [Fr(1, 3) * 10 ** 4, 0, Fr(3, 2) * 10 ** 5])],
            "exact rational tetrahedron, forces exact rationals at a vertex and on the base")
    # trivial and degenerate
    f.split("split-no-contacts", box_corners(*boxes[1][1]), [],
            "no contacts: zero stress (three equal zero principal stresses), sigma_e = 0",
            eig=[Fr(0)] * 3, want="intact")
    cen = [exact(0.04) / 2] * 3
    f.split("split-contact-at-centroid", box_corners(*boxes[1][1]), [(cen, [1e9, -2e9, 3e9])],
            "a huge force applied exactly at the centroid: l = 0, zero stress",
            eig=[Fr(0)] * 3, want="intact")
    f.split("split-degen-flat", [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]],
            [([0.5, 0.5, 0], [0, 0, -1])], "a flat square: no volume")
    f.split("split-degen-empty", [], [], "no vertices")
    f.split("split-degen-segment", [[0, 0, 0], [0.01, 0.02, 0.03]], [([0, 0, 0], [1, 1, 1])],
            "a segment")
    gen_split_yade(f, boxes)
    return f


def gen_split_yade(f, boxes):
    """The YADE variants: tau_max (SplitPolyTauMax: shear test, then normal test; one plane)
    and yade_von_mises / paper with explicit gaps. Strengths are YADE's form (alpha = 1,
    r0 = 1 mm) unless a case says otherwise, so that scripts/yade/split.py can run them."""
    TAU = "tau_max"
    # uniaxial compression of boxes: tau = P / (2 A), sigma_n = P / A
    for name, (lo, hi) in boxes[1:4]:
        vol = hull_mass(box_corners(lo, hi))[0]
        for k in range(3):
            a = face_area(lo, hi, k)
            ax = "xyz"[k]
            # shear threshold P* = 2 A f_tau (f_tau = 200 MPa at 1 mm); normal strength high
            sst = {"f0": 2e8}
            ft = float_strength(vol, sst)
            for side, fac in (("below", 1 - 1e-9), ("above", 1 + 1e-9)):
                p = 2 * float(a) * ft * fac
                pr = [0, 0, 0]
                pr[k] = p
                f.split(f"split-taumax-shear-{name}-{ax}-{side}", box_corners(lo, hi),
                        box_load(lo, hi, pr),
                        f"{name} squeezed along {ax}: tau_max = P / (2 A) just {side} f_tau "
                        "(f0 = 200 MPa); the normal test (f0 = 5 GPa) holds",
                        criterion=TAU, strength={"f0": 5e9}, shear_strength=sst,
                        eig=[-exact(p) / a, Fr(0), Fr(0)],
                        want="intact" if fac < 1 else "split",
                        want_mode=None if fac < 1 else "shear")
            # normal threshold P* = A f_n without a shear test
            ft = float_strength(vol)
            for side, fac in (("below", 1 - 1e-9), ("above", 1 + 1e-9)):
                p = float(a) * ft * fac
                pr = [0, 0, 0]
                pr[k] = p
                f.split(f"split-taumax-normal-{name}-{ax}-{side}", box_corners(lo, hi),
                        box_load(lo, hi, pr),
                        f"{name} squeezed along {ax}, no shear strength: sigma_n = |sigma_III| "
                        f"= P / A just {side} f_n", criterion=TAU,
                        eig=[-exact(p) / a, Fr(0), Fr(0)],
                        want="intact" if fac < 1 else "split",
                        want_mode=None if fac < 1 else "normal-III")
    lo, hi = boxes[2][1]
    A = [face_area(lo, hi, k) for k in range(3)]
    vol = hull_mass(box_corners(lo, hi))[0]
    ft = float_strength(vol)
    # shear test fails, the normal test splits (both strengths given)
    for i, (pr, want_mode) in enumerate([((2.0, 1.0, 0.5), "normal-III"),
                                         ((-2.5, -1.0, 0.5), "normal-I"),
                                         ((1.2, -0.6, 0.3), "normal-III")]):
        pres = [pr[k] * ft * float(A[k]) for k in range(3)]
        eig = sorted(-exact(pres[k]) / A[k] for k in range(3))
        f.split(f"split-taumax-triaxial-{i}", box_corners(lo, hi), box_load(lo, hi, pres),
                f"50 x 40 x 30 mm box, pressures {list(pr)} f_n: the shear test (f0 = 1.5 GPa) "
                "holds, the normal test splits", criterion=TAU, shear_strength={"f0": 1.5e9},
                eig=eig, want="split", want_mode=want_mode)
    # rotated: the same triaxial loads in exact rotated frames (distinct principal stresses)
    for i, (q, pr, sst, want_mode) in enumerate([
            (QUATS[0], (2.0, 1.0, 0.5), {"f0": 1.5e9}, "normal-III"),
            (QUATS[1], (-2.5, -1.0, 0.5), None, "normal-I"),
            (QUATS[2], (0.5, 1.5, -0.8), {"f0": 4e8}, "shear"),
            (QUATS[3], (3.0, 0.2, 1.0), {"f0": 4e8}, "shear")]):
        pres = [pr[k] * ft * float(A[k]) for k in range(3)]
        eig = sorted(-exact(pres[k]) / A[k] for k in range(3))
        qs = "".join(str(x) for x in q).replace("-", "m")
        kw = {} if sst is None else {"shear_strength": sst}
        f.split(f"split-taumax-rotated-q{qs}", xform(box_corners(lo, hi), q),
                rotate_load(box_load(lo, hi, pres), q),
                f"50 x 40 x 30 mm box rotated by R({list(q)}), pressures {list(pr)} f_n",
                criterion=TAU, eig=eig, want="split", want_mode=want_mode, **kw)
    # ties and repeated principal stresses
    lo2, hi2 = [0, 0, 0], [0.04, 0.04, 0.03]
    A2 = [face_area(lo2, hi2, k) for k in range(3)]
    vol2 = hull_mass(box_corners(lo2, hi2))[0]
    ft2 = float_strength(vol2)
    p = 1.5 * ft2
    pres = [p * float(A2[0]), -p * float(A2[1]), 0]
    f.split("split-taumax-tie", box_corners(lo2, hi2), box_load(lo2, hi2, pres),
            "40 x 40 x 30 mm box squeezed along x and pulled along y by the same stress "
            "1.5 f_n: |sigma_I| = |sigma_III| exactly, the tie picks e_III", criterion=TAU,
            eig=sorted([-exact(pres[0]) / A2[0], -exact(pres[1]) / A2[1], Fr(0)]),
            want="split", want_mode="normal-III")
    lo3, hi3 = boxes[1][1]
    a3 = face_area(lo3, hi3, 0)
    ft3 = float_strength(hull_mass(box_corners(lo3, hi3))[0])
    for name, pr, want_mode in (("compression", 1.2, "normal-III"),
                                ("tension", -1.2, "normal-III"),
                                ("compression-below", 0.8, None)):
        pres = [pr * ft3 * float(a3)] * 3
        f.split(f"split-taumax-hydrostatic-{name}", box_corners(lo3, hi3),
                box_load(lo3, hi3, pres),
                f"40 mm cube, equal pressures {pr} f_n on all faces: sigma = p Id (tau = 0, the "
                "shear test holds; directions: the coordinate axes; the tie picks e_III)",
                criterion=TAU, shear_strength={"f0": 1e8},
                eig=[-exact(pres[0]) / a3] * 3,
                want="intact" if want_mode is None else "split", want_mode=want_mode)
    for name, pr, sst, want_mode in (("double-top", (0.3, 0.3, 1.4), None, "normal-III"),
                                     ("double-bottom", (1.3, 1.3, 0.2), {"f0": 2e8}, "shear"),
                                     ("double-bottom-normal", (1.3, 1.3, 0.2), None,
                                      "normal-III")):
        for rot in (None, (2, 3, -1, 1)):
            pres = [pr[k] * ft2 * float(A2[k]) for k in range(3)]
            eig = sorted(-exact(pres[k]) / A2[k] for k in range(3))
            verts, load = box_corners(lo2, hi2), box_load(lo2, hi2, pres)
            if rot:
                verts, load = xform(verts, rot), rotate_load(load, rot)
            tag = "" if rot is None else "-rotated"
            kw = {} if sst is None else {"shear_strength": sst}
            f.split(f"split-taumax-axisymmetric-{name}{tag}", verts, load,
                    f"40 x 40 x 30 mm box, pressures {list(pr)} f_n: two equal principal "
                    "stresses", criterion=TAU, eig=eig, want="split", want_mode=want_mode, **kw)
    # exact ties at alpha = 0: tau = f_tau and sigma_n = f_n exactly do not split
    cube = box_corners([0, 0, 0], [1, 1, 1])
    exact0 = {"f0": Fr(125000), "alpha": 0}
    f.split("split-taumax-exact-tie-shear", cube, box_load([0, 0, 0], [1, 1, 1], [250000, 0, 0]),
            "unit cube squeezed along x by 250000 N: tau = 125000 = f_tau, sigma_n = 250000 = f_n "
            "(alpha = 0, exact): neither strictly above", criterion=TAU,
            strength={"f0": Fr(250000), "alpha": 0}, shear_strength=exact0,
            eig=[Fr(-250000), Fr(0), Fr(0)], want="intact")
    f.split("split-taumax-exact-tie-normal-plus", cube,
            box_load([0, 0, 0], [1, 1, 1], [Fr(250000) * (1 + Fr(1, 2 ** 60)), 0, 0]),
            "the same, P = 250000 (1 + 2^-60): the shear test holds (f_tau = 2^60-fold above), "
            "the normal test splits by 2^-60", criterion=TAU,
            strength={"f0": Fr(250000), "alpha": 0}, shear_strength={"f0": Fr(250000), "alpha": 0},
            eig=[-Fr(250000) * (1 + Fr(1, 2 ** 60)), Fr(0), Fr(0)], want="split",
            want_mode="normal-III")
    # random grains, random loads: tau / f_tau or sigma_n / f_n about a chosen ratio
    rng = Random(9003)
    kinds = ["ball", "cube", "sphere", "short", "rational"]
    for i in range(24):
        kind = kinds[i % len(kinds)]
        n, size, pts, h = random_grain(rng, kind, 24)
        nc = rng.randint(2, 8)
        base = pressing_load(rng, h, nc)
        shear = i % 2 == 0
        pull = i % 4 == 3  # forces reversed: tension, sigma_I the largest magnitude
        if pull:
            base = [(pt, [-x for x in fv]) for pt, fv in base]
        which = "tau_shear" if shear else "tau_normal"
        target, load = scaled_load(rng, base, float_ratio(pts, base, which))
        kw = {}
        if shear:
            # the shear strength scales with f_n: f_tau = 0.4 f_n; the normal test keeps
            # f_n 1.5 times above sigma_n unless the shear test has split
            kw = {"shear_strength": {"f0": 2e8}, "strength": {"f0": 5e8 * 3 * target / 0.4}}
        f.split(f"split-taumax-random-{i:03d}-{kind}-n{n}-c{nc}", pts, load,
                f"hull of {n} random {kind} points ({size:.4f} m), {nc} contacts "
                f"{'pulling outwards' if pull else 'pressing inwards'}, scaled to {'tau / f_tau' if shear else 'sigma_n / f_n'} about "
                f"{target:.2f}", criterion=TAU, **kw)
    # the von Mises criterion with YADE's default gap is every yade_von_mises case above; these
    # give the gap explicitly: none, YADE's, a visible one (0.1 mm) and one wider than the grain
    lo, hi = boxes[1][1]
    vol = hull_mass(box_corners(lo, hi))[0]
    ft = float_strength(vol)
    pres = [3.0 * ft * float(face_area(lo, hi, 0)), 0.5 * ft * float(face_area(lo, hi, 1)), 0]
    eig = sorted([-exact(pres[0]) / face_area(lo, hi, 0),
                  -exact(pres[1]) / face_area(lo, hi, 1), Fr(0)])
    for name, crit, gap in (("vonmises-none", "yade_von_mises", 0),
                            ("vonmises-yade", "yade_von_mises", Fr(1, 50000000)),
                            ("vonmises-f64", "yade_von_mises", 2e-8),
                            ("vonmises-visible", "yade_von_mises", Fr(1, 10000)),
                            ("paper-visible", "paper", Fr(1, 10000)),
                            ("taumax-visible", "tau_max", Fr(1, 10000)),
                            ("vonmises-wide", "yade_von_mises", Fr(1, 10))):
        f.split(f"split-gap-{name}", box_corners(lo, hi), box_load(lo, hi, pres),
                f"40 mm cube, pressures 3 f_t and 0.5 f_t on x and y, {crit} with gap {gap} m"
                + (" (wider than the grain: every piece empty)" if name.endswith("wide") else ""),
                criterion=crit, gap=gap, eig=eig, want="split")
    rng = Random(9004)
    for i in range(6):
        n, pts, h = ball_grain(rng)
        nc = rng.randint(3, 7)
        base = pressing_load(rng, h, nc)
        target, load = scaled_load(rng, base, float_ratio(pts, base, "yade_von_mises"))
        f.split(f"split-vonmises-random-{i:03d}-n{n}-c{nc}", pts, load,
                f"hull of {n} random points, {nc} contacts, von Mises stress about "
                f"{target:.2f} f_t, YADE's gap", criterion="yade_von_mises")


def check_split(raw, plain, exp, cert):
    """--check for one split case: keys and types as documented, then the expectation re-derived
    exactly from the parsed text (split_expect; the eigenvalue certificate, if any, is verified
    against the exact characteristic polynomial)."""
    cid = raw["id"]
    assert cid.startswith("split-"), cid
    assert set(raw) <= {"id", "op", "note", "vertices", "contacts", "criterion", "strength",
                        "shear_strength", "gap"}, cid
    assert all(len(p) == 3 for p in raw["vertices"]), cid
    for c in plain["contacts"]:
        assert set(c) == {"point", "force"}, cid
    contacts = [([Fr(x) if isinstance(x, str) else x for x in c["point"]],
                 [Fr(x) if isinstance(x, str) else x for x in c["force"]])
                for c in raw["contacts"]]
    assert all(len(p) == 3 and len(fv) == 3 for p, fv in contacts), cid
    crit = plain.get("criterion", "paper")
    assert crit in ("paper", "yade_von_mises", "tau_max"), cid

    def strength_of(key):
        st = plain.get(key, {})
        assert set(st) <= {"f0", "r0", "alpha"}, cid
        strength = {k: (Fr(v) if isinstance(v, str) else raw[key][k]) for k, v in st.items()}
        st_exact = dict(SPLIT_DEFAULTS)
        st_exact.update({k: exact(v) for k, v in strength.items()})
        assert st_exact["f0"] > 0 and st_exact["r0"] > 0, cid
        return strength

    strength = strength_of("strength")
    shear = None
    if "shear_strength" in plain:
        assert crit == "tau_max" and "f0" in plain["shear_strength"], cid
        shear = strength_of("shear_strength")
    if "gap" in plain:
        g = plain["gap"]
        assert isinstance(g, (str, int, float)) and not isinstance(g, bool), cid
        assert exact(Fr(g) if isinstance(g, str) else raw["gap"]) >= 0, cid
    verts = [[Fr(x) if isinstance(x, str) else x for x in p] for p in raw["vertices"]]
    HULL_CACHE.clear()
    got, mode = split_expect(verts, contacts, crit, strength, cert["eig"], shear)
    assert got == exp, (cid, got, exp)
    m = re.search(r"; mode: ([\w-]+); expect: ", raw["note"])
    assert (m.group(1) if m else None) == mode, (cid, mode)
    if got != "degenerate":
        verify_hull(canonical_hull(verts), verts)
    return 1
