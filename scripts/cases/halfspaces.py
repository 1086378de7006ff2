"""golden/cases/halfspaces.json: intersections of half-spaces (ok, unbounded, empty, flat), each
with its certificate for --check."""

from fractions import Fraction as Fr
from random import Random

from exact_hull import affine_rank, exact, primitive_int, xpt

from .collect import File, hs_case
from .geometry import CIRCLE16, box_planes, plane_through, positively_spanning
from .sampling import OCTANTS, octant_dirs, rand_dir, rand_frac, sphere_rational_points


def tangent_planes(dirs):
    return [[a[0], a[1], a[2], -1] for a in dirs]


def gen_halfspaces():
    f = File("halfspaces")
    O = [Fr(0)] * 3

    hs_case(f, "hs-tetra", [[-1, 0, 0, 0], [0, -1, 0, 0], [0, 0, -1, 0], [1, 1, 1, -1]],
            "corner tetrahedron (worked example)", "ok", witness=[Fr(1, 8)] * 3)
    hs_case(f, "hs-box-unit", box_planes([0, 0, 0], [1, 1, 1]), "unit box", "ok",
            witness=[Fr(1, 2)] * 3)
    hs_case(f, "hs-box-rational", box_planes([Fr(-1, 3), Fr(2, 7), Fr(-5, 2)],
                                             [Fr(4, 9), Fr(3, 4), Fr(-1, 11)]),
            "box with rational bounds", "ok", witness=[Fr(0), Fr(1, 2), Fr(-1)])
    hs_case(f, "hs-box-scaled-1e6", box_planes([-1e6, -2e6, 0.0], [1e6, 3e6, 1.5e6]),
            "box of size ~1e6", "ok", witness=[Fr(0), Fr(0), Fr(1)])
    hs_case(f, "hs-box-tiny-1e-9", box_planes([0.0, 0.0, 0.0], [1e-9, 2e-9, 3e-9]),
            "box of size ~1e-9", "ok", witness=[exact(1e-9) / 2, exact(1e-9) / 2, exact(1e-9) / 2])
    hs_case(f, "hs-box-translated-1e6",
            box_planes([1e6, 1e6, -1e6], [1e6 + 0.5, 1e6 + 0.25, -1e6 + 0.125]),
            "small box far from the origin", "ok",
            witness=[Fr(10 ** 6) + Fr(1, 16), Fr(10 ** 6) + Fr(1, 16), Fr(-10 ** 6) + Fr(1, 16)])
    hs_case(f, "hs-box-coeff-scaled",
            [[-1e-9, 0, 0, 0], [1e-9, 0, 0, -1e-9], [0, -1e6, 0, 0], [0, 1e6, 0, -1e6],
             [0, 0, "-3/7", 0], [0, 0, 3.5, -3.5]],
            "unit box with planes scaled by 1e-9, 1e6, 3/7, 3.5", "ok", witness=[Fr(1, 2)] * 3)

    # random tangent planes a.x <= 1 (f64 unit-ish a); 8 octant directions guarantee boundedness
    rng = Random(2001)
    for i, m in enumerate([8, 10, 12, 14, 16, 20, 24, 28, 32, 36, 40]):
        dirs = octant_dirs(rng) + [rand_dir(rng) for _ in range(m - 8)]
        rng.shuffle(dirs)
        hs_case(f, f"hs-tangent-{i:03d}-m{m}", tangent_planes(dirs),
                f"{m} f64 planes tangent to the unit sphere, a.x <= 1, one normal per octant plus "
                "random ones", "ok", witness=O)
    # purely random directions: status decided by the exact positive-spanning test
    for i, m in enumerate([6, 8, 10, 14, 20, 30]):
        dirs = [rand_dir(rng) for _ in range(m)]
        st = "ok" if positively_spanning([xpt(d) for d in dirs]) else "unbounded"
        hs_case(f, f"hs-tangent-random-{i:03d}-m{m}", tangent_planes(dirs),
                f"{m} f64 planes tangent to the unit sphere at uniformly random directions", st,
                witness=O)
    # rational tangent planes: normals exactly on the unit sphere
    rng = Random(2002)
    oct122 = [[Fr(s[0], 3), Fr(2 * s[1], 3), Fr(2 * s[2], 3)] for s in OCTANTS]
    for i, extra in enumerate([0, 6, 16, 30]):
        dirs = oct122 + [list(p) for p in sphere_rational_points(rng, extra)]
        rng.shuffle(dirs)
        hs_case(f, f"hs-tangent-rational-{i:03d}-m{len(dirs)}", tangent_planes(dirs),
                f"{len(dirs)} rational planes exactly tangent to the unit sphere (normals "
                "(+-1,+-2,+-2)/3 and inverse-stereographic points)", "ok", witness=O)
    # tangent planes to a sphere of radius 1e-6 centred at 1e6: a.(x - c) <= r
    rng = Random(2003)
    dirs = octant_dirs(rng) + [rand_dir(rng) for _ in range(12)]
    c, r = [1e6, -1e6, 1e6], 1e-6
    planes = [[a[0], a[1], a[2], -(a[0] * c[0] + a[1] * c[1] + a[2] * c[2]) - r] for a in dirs]
    hs_case(f, "hs-tangent-far-small", planes,
            "20 planes tangent-ish to a sphere of radius 1e-6 centred at (1e6,-1e6,1e6), "
            "d computed in f64", "ok", witness=[exact(v) for v in c])

    # random tetrahedra from exact rational face planes
    rng = Random(2004)
    for i in range(5):
        tet = [[rand_frac(rng, -3, 3, 9) for _ in range(3)] for _ in range(4)]
        while affine_rank(tet) < 3:
            tet[3] = [rand_frac(rng, -3, 3, 9) for _ in range(3)]
        cen = [sum(p[k] for p in tet) / 4 for k in range(3)]
        planes = [plane_through(*[tet[j] for j in range(4) if j != skip], inside=cen)
                  for skip in range(4)]
        if i % 2:  # primitive integer coefficients as JSON numbers when small enough
            planes = [[int(v) if abs(v) < 2 ** 53 else Fr(v) for v in primitive_int(p)]
                      for p in planes]
        hs_case(f, f"hs-tetra-rational-{i:03d}", planes,
                "face planes of a random rational tetrahedron" +
                (" (primitive integer coefficients)" if i % 2 else " (rational strings)"),
                "ok", witness=cen)

    # unbounded
    hs_case(f, "hs-unbounded-none", [], "no planes: all of R^3", "unbounded", witness=O)
    hs_case(f, "hs-unbounded-halfspace", [[1, 2, 3, -4]], "a single half-space", "unbounded",
            witness=O)
    hs_case(f, "hs-unbounded-wedge", [[1, 0, 0, 0], [0, 1, 0, 0]], "x <= 0, y <= 0: a wedge",
            "unbounded", witness=[Fr(-1), Fr(-1), Fr(0)])
    hs_case(f, "hs-unbounded-octant", [[-1, 0, 0, 0], [0, -1, 0, 0], [0, 0, -1, 0]],
            "the positive octant", "unbounded", witness=[Fr(1)] * 3)
    cone = [[Fr(p), Fr(q), Fr(-1), Fr(0)] for p, q in [(1, 0), (0, 1), (-1, 0), (0, -1)]]
    hs_case(f, "hs-unbounded-cone", cone, "square cone |x|,|y| <= z with apex at the origin",
            "unbounded", witness=[Fr(0), Fr(0), Fr(1)])
    cone8 = [[Fr(u), Fr(v), Fr(-5), Fr(5)] for u, v in
             [(3, 4), (4, 3), (-3, 4), (-4, 3), (3, -4), (4, -3), (-3, -4), (-4, -3)]]
    hs_case(f, "hs-unbounded-cone-8", cone8,
            "8-sided cone with apex (0,0,1) opening upwards (8 planes through the apex)",
            "unbounded", witness=[Fr(0), Fr(0), Fr(2)])
    hs_case(f, "hs-unbounded-slab", [[1, 0, 0, -1], [-1, 0, 0, -1]], "slab -1 <= x <= 1",
            "unbounded", witness=O)
    hs_case(f, "hs-unbounded-prism-open",
            [[-1, 0, 0, 0], [0, -1, 0, 0], [1, 1, 0, -1], [0, 0, 1, -1]],
            "triangular prism along z capped by z <= 1 only", "unbounded",
            witness=[Fr(1, 4), Fr(1, 4), Fr(0)])
    hs_case(f, "hs-unbounded-prism-infinite",
            [[-1, 0, 0, 0], [0, -1, 0, 0], ["1/2", "1/2", 0, "-1/2"]],
            "triangular prism along z, both ends open", "unbounded",
            witness=[Fr(1, 4), Fr(1, 4), Fr(7)])
    rng = Random(2005)
    dirs = [[c, s, 0.0] for c, s in CIRCLE16]
    hs_case(f, "hs-unbounded-cylinder-16", tangent_planes(dirs),
            "16 planes parallel to the z axis, tangent to the unit cylinder", "unbounded",
            witness=O)
    dirs = [d for d in (rand_dir(rng) for _ in range(200)) if d[2] > 0.2][:20]
    hs_case(f, "hs-unbounded-tangent-cap", tangent_planes(dirs),
            "20 tangent planes whose normals all have z > 0.2 (open towards -z)", "unbounded",
            witness=O)
    hs_case(f, "hs-unbounded-flat-plane", [[1, 0, 0, 0], [-1, 0, 0, 0]],
            "x <= 0 and -x <= 0: the plane x = 0 (unbounded takes precedence over flat)",
            "unbounded", witness=O)
    hs_case(f, "hs-unbounded-line", [[1, 0, 0, 0], [-1, 0, 0, 0], [0, 1, 0, 0], [0, -1, 0, 0]],
            "x = 0 and y = 0: the z axis", "unbounded", witness=O)
    hs_case(f, "hs-unbounded-flat-strip",
            [[1, 1, 0, -1], [-1, -1, 0, 1], [0, 0, 1, -1], [0, 0, -1, 0]],
            "x + y = 1 and 0 <= z <= 1: an infinite flat strip", "unbounded",
            witness=[Fr(1), Fr(0), Fr(1, 2)])
    hs_case(f, "hs-unbounded-zero-normal-only", [[0, 0, 0, -1], [0, 0, 0, 0]],
            "only a = b = c = 0 planes with d <= 0: all of R^3", "unbounded", witness=O)

    # empty
    hs_case(f, "hs-empty-contradict-x", [[1, 0, 0, 1], [-1, 0, 0, 1]],
            "x <= -1 and x >= 1 (empty takes precedence over unbounded)", "empty", lam=[1, 1])
    hs_case(f, "hs-empty-box-far-plane", box_planes([0, 0, 0], [1, 1, 1]) + [[-1, 0, 0, 2]],
            "unit box and x >= 2", "empty", lam=[0, 1, 0, 0, 0, 0, 1])
    eps = 2.0 ** -40
    hs_case(f, "hs-empty-near-miss", box_planes([0, 0, 0], [1, 1, 1]) + [[-1, -1, -1, 3 + eps]],
            "unit box and x + y + z >= 3 + 2^-40 (misses the corner (1,1,1) by 2^-40)", "empty",
            lam=[0, 1, 0, 1, 0, 1, 1])
    hs_case(f, "hs-empty-zero-normal-positive", box_planes([0, 0, 0], [1, 1, 1]) + [[0, 0, 0, 1]],
            "unit box and the plane 0x+0y+0z+1 <= 0", "empty", lam=[0] * 6 + [1])
    hs_case(f, "hs-empty-zero-normal-only", [[0, 0, 0, "1/1000"]],
            "the single plane 0x+0y+0z+1/1000 <= 0", "empty", lam=[1])
    hs_case(f, "hs-empty-zero-normal-tiny", [[0.0, -0.0, 0, 5e-324]] + box_planes([0] * 3, [1] * 3),
            "0x+0y+0z+5e-324 <= 0 (smallest subnormal, -0.0 coefficient) and a box", "empty",
            lam=[1] + [0] * 6)
    tet = [[-1, 0, 0, 0], [0, -1, 0, 0], [0, 0, -1, 0], [1, 1, 1, -1]]
    hs_case(f, "hs-empty-tetra-cut", tet + [[-1, -1, -1, "3/2"]],
            "corner tetrahedron and x + y + z >= 3/2", "empty", lam=[0, 0, 0, 1, 1])
    rng = Random(2006)
    dirs = octant_dirs(rng) + [rand_dir(rng) for _ in range(8)]
    a = dirs[0]
    hs_case(f, "hs-empty-tangent-opposed", tangent_planes(dirs) + [[-a[0], -a[1], -a[2], 1.5]],
            "16 tangent planes (bounded, contain the unit ball) and -a0.x <= -1.5 with a0 the "
            "first normal", "empty", lam=[1] + [0] * 15 + [1])

    # flat (bounded, non-empty, zero volume)
    box = box_planes([-1, -1, -1], [1, 1, 1])
    hs_case(f, "hs-flat-square", box + [[1, 0, 0, 0], [-1, 0, 0, 0]],
            "box [-1,1]^3 with x <= 0 and -x <= 0: a square", "degenerate", witness=O,
            lam=[0] * 6 + [1, 1])
    hs_case(f, "hs-flat-segment", box + [[1, 0, 0, 0], [-1, 0, 0, 0], [0, 1, 0, 0],
                                         [0, -1, 0, 0]],
            "box with x = 0 and y = 0: a segment", "degenerate", witness=O,
            lam=[0] * 6 + [1, 1, 0, 0])
    hs_case(f, "hs-flat-point-axes", [[1, 0, 0, 0], [-1, 0, 0, 0], [0, 1, 0, 0], [0, -1, 0, 0],
                                      [0, 0, 1, 0], [0, 0, -1, 0]],
            "x = y = z = 0 by six planes: a single point", "degenerate", witness=O,
            lam=[1, 1, 0, 0, 0, 0])
    hs_case(f, "hs-flat-point-corner", box_planes([0, 0, 0], [1, 1, 1]) + [[1, 1, 1, 0]],
            "unit box and x + y + z <= 0: only the origin", "degenerate", witness=O,
            lam=[1, 0, 1, 0, 1, 0, 1])
    hs_case(f, "hs-flat-point-4-planes", [[-1, 0, 0, 0], [0, -1, 0, 0], [0, 0, -1, 0],
                                          [1, 1, 1, 0]],
            "octant and x + y + z <= 0: a point from 4 planes", "degenerate", witness=O,
            lam=[1, 1, 1, 1])
    hs_case(f, "hs-flat-touching-face", box_planes([0, 0, 0], [1, 1, 1]) + [[-1, 0, 0, 1]],
            "unit box and x >= 1: the face x = 1", "degenerate", witness=[Fr(1)] * 3,
            lam=[0, 1, 0, 0, 0, 0, 1])
    hs_case(f, "hs-flat-hexagon", box_planes([0, 0, 0], [1, 1, 1]) +
            [[1, 1, 1, "-3/2"], ["-2/3", "-2/3", "-2/3", 1]],
            "unit box and x + y + z = 3/2 (as <= and a scaled >=): a regular hexagon",
            "degenerate", witness=[Fr(1, 2)] * 3, lam=[0] * 6 + [2, 3])
    hs_case(f, "hs-flat-tetra-edge", tet + [[1, -1, 0, 0], [-1, 1, 0, 0], [1, 1, 0, 0]],
            "corner tetrahedron with x = y and x + y <= 0: the segment on the z axis",
            "degenerate", witness=[Fr(0), Fr(0), Fr(1, 2)], lam=[1, 1, 0, 0, 0, 0, 1])

    # redundant planes
    ub = box_planes([0, 0, 0], [1, 1, 1])
    hs_case(f, "hs-redundant-duplicates", ub + ub + ub[::-1], "unit box, every plane 3 times",
            "ok", witness=[Fr(1, 2)] * 3)
    hs_case(f, "hs-redundant-scaled", ub + [[2, 0, 0, -2], [1, 0, 0, -1], ["1/2", 0, 0, "-1/2"],
                                            [0, 0, -1e-9, 0], [0, 1e6, 0, -1e6],
                                            ["-3/1", 0, 0, "0/5"]],
            "unit box plus positively scaled copies of its planes ([2,0,0,-2], [1,0,0,-1], ...)",
            "ok", witness=[Fr(1, 2)] * 3)
    hs_case(f, "hs-redundant-far", ub + [[1, 0, 0, -1e6], [0, -1, 0, -1e6], [1, 1, 1, -1e3],
                                         [-1, 2, -3, -1e9]],
            "unit box plus planes far outside", "ok", witness=[Fr(1, 2)] * 3)
    hs_case(f, "hs-redundant-supporting", ub + [[1, 1, 1, -3], [1, 1, 0, -2], [-1, -1, 0, 0],
                                                [1, 0, -1, -1], [1, 1, -1, -2]],
            "unit box plus planes touching it only at a vertex or along an edge", "ok",
            witness=[Fr(1, 2)] * 3)
    rng = Random(2007)
    dirs = octant_dirs(rng) + [rand_dir(rng) for _ in range(4)]
    planes = tangent_planes(dirs)
    planes += [[a * 2.0 ** k for a in p] for p, k in zip(planes, [3, -5, 10, -20, 1, 7] * 2)]
    planes += [[a[0], a[1], a[2], -1.5] for a in dirs[:6]]
    hs_case(f, "hs-redundant-tangent-mixed", planes,
            "12 tangent planes, their exact power-of-two multiples, and 6 looser parallel copies",
            "ok", witness=O)

    # many planes through one vertex
    circle8 = [(3, 4), (4, 3), (-3, 4), (-4, 3), (3, -4), (4, -3), (-3, -4), (-4, -3)]
    circle = [(Fr(u, 5), Fr(v, 5)) for u, v in circle8]
    pyr = [[u, v, Fr(1), Fr(-1)] for u, v in circle] + [[0, 0, -1, 0]]
    hs_case(f, "hs-apex-8", pyr, "octagonal pyramid: 8 planes through the apex (0,0,1), base z >= 0",
            "ok", witness=[Fr(0), Fr(0), Fr(1, 2)])
    circle += [(Fr(1), Fr(0)), (Fr(-1), Fr(0)), (Fr(0), Fr(1)), (Fr(0), Fr(-1))]
    circle += [(Fr(s * u, 13), Fr(t * v, 13)) for u, v in [(5, 12), (12, 5)] for s in (1, -1)
               for t in (1, -1)]
    pyr = [[u, v, Fr(1), Fr(-1)] for u, v in circle] + [[0, 0, -1, 0]]
    hs_case(f, "hs-apex-20", pyr,
            "20-gon pyramid: 20 rational planes through the apex (0,0,1), base z >= 0", "ok",
            witness=[Fr(0), Fr(0), Fr(1, 2)])
    pyr = [[c, s, 1.0, -1.0] for c, s in CIRCLE16] + [[0, 0, -1, -1]]
    hs_case(f, "hs-apex-16-f64", pyr,
            "16 f64 planes [cos t, sin t, 1, -1], all exactly through the apex (0,0,1), "
            "base z >= -1", "ok", witness=O)
    dbl = [[u, v, Fr(1), Fr(-1)] for u, v in circle[:8]] + \
        [[u, v, Fr(-1), Fr(-1)] for u, v in circle[:8]]
    hs_case(f, "hs-bipyramid-8", dbl,
            "octagonal bipyramid: 8 planes through (0,0,1) and 8 through (0,0,-1)", "ok",
            witness=O)
    hs_case(f, "hs-cube-corner-crowded",
            ub + [[1, 1, 1, -3], [2, 1, 1, -4], [1, 2, 1, -4], [1, 1, 2, -4], [3, 1, 2, -6],
                  [1, 0, 1, -2], [0, 1, 1, -2], [5, 7, 11, -23]],
            "unit box plus 8 more planes through its corner (1,1,1), all supporting", "ok",
            witness=[Fr(1, 2)] * 3)
    hs_case(f, "hs-cube-corner-cut", ub + [[1, 1, 1, "-5/2"], [2, 1, 1, "-10/3"],
                                           [1, 2, 1, "-10/3"], [1, 1, 2, "-10/3"]],
            "unit box with its corner (1,1,1) cut off by 4 planes through (5/6,5/6,5/6); "
            "x+y+z <= 5/2 is implied by the other three and touches only that vertex", "ok",
            witness=[Fr(1, 2)] * 3)

    # a = b = c = 0
    hs_case(f, "hs-zero-normal-ignored", ub + [[0, 0, 0, -1], [0, 0, 0, 0], [0.0, -0.0, 0, -1e-300]],
            "unit box plus a = b = c = 0 planes with d <= 0 (ignored)", "ok",
            witness=[Fr(1, 2)] * 3)
    hs_case(f, "hs-zero-normal-strings", [["0", "0/3", "-0", "-7/2"]] + tet,
            "corner tetrahedron plus [\"0\",\"0/3\",\"-0\",\"-7/2\"] (ignored)", "ok",
            witness=[Fr(1, 8)] * 3)
    hs_case(f, "hs-zero-normal-empty-rational", tet + [["0", "0", "0", "1/3"]],
            "corner tetrahedron plus 0x+0y+0z+1/3 <= 0", "empty", lam=[0, 0, 0, 0, 1])

    # rational coefficient strings, unreduced forms
    hs_case(f, "hs-rational-unreduced",
            [["-2/2", "0", "0", "0/9"], ["0", "-3/3", "0", "0"], ["0", "0", "-4/4", "0"],
             ["6/3", "6/3", "6/3", "-4/2"]],
            "corner tetrahedron with unreduced rational strings", "ok", witness=[Fr(1, 8)] * 3)
    rng = Random(2008)
    planes = []
    for s in OCTANTS:
        n = [s[k] * rand_frac(rng, Fr(1, 10), 3, 50) for k in range(3)]
        planes.append(n + [-rand_frac(rng, Fr(1, 2), 4, 30)])
    hs_case(f, "hs-rational-octants", planes,
            "8 planes with random rational coefficients, one normal per octant, d < 0", "ok",
            witness=O)
    return f
