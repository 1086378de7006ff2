"""golden/cases/hull.json: convex hulls of random, duplicated, coplanar, collinear, extreme and
degenerate point sets."""

import math
from fractions import Fraction as Fr
from random import Random

from exact_hull import affine_rank, exact

from .collect import File, hull_case
from .geometry import box_corners, matvec, quat_rotation
from .sampling import rand_cloud, rand_dir, rand_frac, sphere_rational_points


def shuffled_case(f, rng, name, pts, note):
    """The hull case of the points in a random order, its id the name and the number of points."""
    rng.shuffle(pts)
    hull_case(f, f"{name}-n{len(pts)}", pts, note)


def gen_hull():
    f = File("hull")
    hull_case(f, "hull-unit-cube", box_corners([0, 0, 0], [1, 1, 1]),
              "unit cube corners (worked example); 8 vertices, 6 faces (squares)")
    hull_case(f, "hull-tetra-basic", [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
              "corner tetrahedron; 4 vertices, 4 faces")

    # random clouds, 4..60 points
    rng = Random(1001)
    kinds = ["cube", "ball", "sphere", "short", "rational", "grid"]
    sizes = [4, 5, 6, 7, 8, 10, 12, 14, 16, 20, 24, 28, 32, 36, 40, 44, 48, 52, 56, 60,
             4, 6, 9, 13, 18, 25, 33, 41, 50, 60]
    for i, n in enumerate(sizes):
        kind = kinds[i % len(kinds)]
        pts = rand_cloud(rng, n, kind)
        if kind == "grid" and affine_rank(pts) < 3:
            pts.append([4, 4, 4])
            pts = pts[1:]
        hull_case(f, f"hull-rand-{i:03d}-n{n}", pts, f"random {kind} cloud, {n} points")

    # extreme points plus many interior points
    rng = Random(1002)
    for i, (n_out, n_in) in enumerate([(4, 10), (6, 20), (8, 30), (12, 40), (20, 40), (8, 52)]):
        outer = [rand_dir(rng) for _ in range(n_out)] if i % 2 else \
            [[rand_frac(rng, -1, 1, 50) for _ in range(3)] for _ in range(n_out)]
        if i == 5:
            outer = box_corners([-1, -1, -1], [1, 1, 1])
        inner = []
        fo = [[float(exact(c)) for c in p] for p in outer]
        cen = [sum(p[k] for p in fo) / len(fo) for k in range(3)]
        for _ in range(n_in):  # random convex combination, shrunk towards the outer average
            w = [rng.random() for _ in fo]
            lam = rng.uniform(0.2, 0.9)
            q = [sum(w[j] * fo[j][k] for j in range(len(fo))) / sum(w) for k in range(3)]
            inner.append([cen[k] + lam * (q[k] - cen[k]) for k in range(3)])
        shuffled_case(f, rng, f"hull-interior-{i:03d}", outer + inner,
                      f"{n_out} outer points plus {n_in} f64 points well inside (convex "
                      "combinations shrunk towards the centre), shuffled")

    # duplicates, including the same value spelled differently
    rng = Random(1003)
    for i, n in enumerate([4, 6, 10, 15, 20]):
        base = rand_cloud(rng, n, "cube" if i % 2 == 0 else "rational")
        pts = []
        for p in base:
            pts.extend([p] * rng.randint(1, 3))
        shuffled_case(f, rng, f"hull-dup-{i:03d}", pts,
                      f"{n} distinct points, each repeated 1-3 times")
    pts = [[0.5, 0, 0], ["1/2", "0", "0/7"], ["2/4", 0.0, 0], [0, 0.25, 0], ["1/4", "1/8", 0],
           [0, "0/1", "3/4"], [0, 0, 0.75], ["-0", 0, 0], [-0.0, 0.0, 0.0], [0, "00", "-0/5"]]
    hull_case(f, "hull-dup-spellings", pts,
              "duplicates spelled differently (0.5, \"1/2\", \"2/4\"; 0, -0.0, \"-0\", \"-0/5\", "
              "\"00\"); unreduced rational strings; 4 vertices (origin, x=1/2, y=1/4, z=3/4) and "
              "the point (1/4,1/8,0) on an edge")
    hull_case(f, "hull-dup-cube-x5", box_corners([0, 0, 0], [1, 1, 1]) * 5,
              "unit cube corners, each listed 5 times; 8 vertices")

    # exactly coplanar subsets on a face plane (rational convex combinations)
    rng = Random(1004)
    for i in range(6):
        tet = [[rand_frac(rng, -2, 2, 13) for _ in range(3)] for _ in range(4)]
        while affine_rank(tet) < 3:
            tet[3] = [rand_frac(rng, -2, 2, 13) for _ in range(3)]
        a, b, c = tet[0], tet[1], tet[2]
        extra = []
        for _ in range(6 + 3 * i):
            w = [Fr(rng.randint(1, 20)) for _ in range(3)]
            if rng.random() < 0.3:
                w[rng.randrange(3)] = Fr(0)  # on an edge of that face
            s = sum(w)
            extra.append([(w[0] * a[k] + w[1] * b[k] + w[2] * c[k]) / s for k in range(3)])
        shuffled_case(f, rng, f"hull-coplanar-face-{i:03d}", tet + extra,
                      f"rational tetrahedron plus {len(extra)} points exactly on one face plane "
                      "(some on its edges); 4 vertices, 4 faces")
    # a prism whose rectangular faces carry coplanar points, f64 but exact (dyadic)
    pts = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [0, 1, 1]]
    pts += [[0.25 * k, 0.0, 0.125 * j] for k in range(1, 4) for j in range(1, 8, 3)]
    pts += [[0.0, 0.25 * k, 0.5] for k in range(1, 4)]
    hull_case(f, "hull-coplanar-prism-dyadic", pts,
              "triangular prism plus dyadic f64 points inside two rectangular faces; 6 vertices, "
              "5 faces")
    # many points on the tilted plane x + y + z = 1 (barycentric grid) plus the origin
    m = 6
    pts = [[Fr(i, m), Fr(j, m), Fr(m - i - j, m)] for i in range(m + 1) for j in range(m + 1 - i)]
    hull_case(f, "hull-coplanar-tilted-grid", pts + [[0, 0, 0]],
              "28-point triangular grid on x+y+z=1 plus the origin; 4 vertices, 4 faces")

    # exactly collinear subsets (points on edges)
    rng = Random(1005)
    cube = box_corners([0, 0, 0], [1, 1, 1])
    edge_pts = []
    for p in cube:
        for q in cube:
            if p < q and sum(p[k] != q[k] for k in range(3)) == 1:
                for k in (1, 3, 5):
                    t = Fr(k, 7)
                    edge_pts.append([p[j] + t * (q[j] - p[j]) for j in range(3)])
    hull_case(f, "hull-collinear-cube-edges", cube + edge_pts,
              "unit cube corners plus 3 rational points (t = 1/7, 3/7, 5/7) on each of its 12 "
              "edges; 8 vertices, 6 faces")
    for i in range(4):
        base = [[rand_frac(rng, -3, 3, 11) for _ in range(3)] for _ in range(5 + i)]
        while affine_rank(base) < 3:
            base.append([rand_frac(rng, -3, 3, 11) for _ in range(3)])
        extra = []
        for _ in range(8 + 4 * i):
            p, q = rng.sample(base, 2)
            t = Fr(rng.randint(1, 30), 31)
            extra.append([p[j] + t * (q[j] - p[j]) for j in range(3)])
        shuffled_case(f, rng, f"hull-collinear-segments-{i:03d}", base + extra,
                      f"{len(base)} rational points plus {len(extra)} rational points on "
                      "segments between them")
    # collinear on a hull edge in f64: points (t, 0, 0) on the x-axis edge of a tetrahedron
    pts = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]] + [[k / 16, 0.0, 0.0] for k in range(1, 16)]
    hull_case(f, "hull-collinear-axis-edge-f64", pts,
              "corner tetrahedron plus 15 dyadic points on its x-axis edge; 4 vertices")

    # magnitudes 1e-9 .. 1e6: scaled sets and sets far from the origin
    rng = Random(1006)
    base = rand_cloud(rng, 24, "cube")
    for s in [1e-9, 1e-6, 1e-3, 1e3, 1e6]:
        hull_case(f, f"hull-scale-{s:.0e}-n24".replace("+", ""),
                  [[c * s for c in p] for p in base], f"a 24-point random cube cloud scaled by {s!r}")
    for i, off in enumerate([[1e6, -1e6, 1e6], [1e5, 2e5, -3e5], [-1e6, 0.0, 0.0]]):
        pts = [[off[k] + c for k, c in enumerate(p)] for p in rand_cloud(rng, 20, "cube")]
        hull_case(f, f"hull-translated-{i:03d}-n20", pts,
                  f"a 20-point cloud of radius 1 translated to {off!r} (f64 sums)")
    hull_case(f, "hull-translated-tiny-cloud", [[1e6 + c * 1e-6 for c in p] for p in base],
              "a 24-point cloud of radius 1e-6 at (1e6,1e6,1e6): about 13 bits of f64 resolution across it")
    hull_case(f, "hull-translated-cube-1e6",
              box_corners([1e6, 1e6, 1e6], [1e6 + 0.1, 1e6 + 0.1, 1e6 + 0.1]),
              "box between 1e6 and 1e6+0.1 (f64 sums) per axis; 8 vertices")
    hull_case(f, "hull-mixed-magnitudes", [[0, 0, 0], [1e6, 0, 0], [0, 1e-9, 0], [0, 0, 1],
                                           [1e-9, 1e-9, 1e-9], [5e5, 5e-10, 0.5]],
              "coordinates from 1e-9 to 1e6 in one set")
    hull_case(f, "hull-sliver-1e-9", [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0.5, 0.5, 1e-9],
                                      [0.25, 0.25, 5e-10]],
              "very flat tetrahedron of height 1e-9 plus a point near its middle")
    flat = rand_cloud(rng, 30, "cube")
    hull_case(f, "hull-nearly-coplanar-1e-12", [[p[0], p[1], p[2] * 1e-12] for p in flat],
              "30 points with |z| < 1e-12: nearly but not exactly coplanar")
    hull_case(f, "hull-big-integers", [[9007199254740993, 0, 0], [0, 9007199254740993, 0],
                                       [0, 0, 1], [0, 0, 0], [9007199254740992, 1, 1]],
              "integer text 2^53+1 reads as the f64 2^53 (ties to even); the last point then has "
              "x = 2^53 too")

    # cubes given by many coplanar points
    g = 3
    pts = [[Fr(i, g), Fr(j, g), Fr(k, g)] for i in range(g + 1) for j in range(g + 1)
           for k in range(g + 1) if {i, j, k} & {0, g}]
    hull_case(f, "hull-cube-face-grid-4x4", pts,
              "unit cube as a 4x4 rational grid (k/3) on each face, corners included (56 points); "
              "8 vertices, 6 faces")
    pts = [[Fr(i, 4), Fr(j, 4), z] for z in (0, 1) for i in range(5) for j in range(5)]
    hull_case(f, "hull-cube-face-grid-5x5-two-faces", pts,
              "unit cube as 5x5 grids (k/4) on its two z faces only (50 points); 8 vertices, "
              "6 faces")
    pts = [[0.25 * i, 0.25 * j, 1.0] for i in range(5) for j in range(5)] + \
        box_corners([0, 0, 0], [1, 1, 1])
    hull_case(f, "hull-cube-face-grid-5x5-top-f64", pts,
              "unit cube corners plus a dyadic f64 5x5 grid on its top face; 8 vertices")
    hull_case(f, "hull-cube-lattice-3x3x3",
              [[Fr(i, 2), Fr(j, 2), Fr(k, 2)] for i in range(3) for j in range(3) for k in range(3)],
              "lattice {0,1/2,1}^3: corners, edge midpoints, face centres, centre; 8 vertices")
    hull_case(f, "hull-cube-lattice-3x3x3-f64",
              [[0.1 * i, 0.1 * j, 0.1 * k] for i in range(3) for j in range(3) for k in range(3)],
              "lattice {0, 0.1, 0.2}^3 by f64 products: 0.1*2 == 0.2 exactly, so the hull is a "
              "box with 8 vertices")
    lat = [[i, j, k] for i in range(-2, 3) for j in range(-2, 3) for k in range(-2, 3)
           if abs(i) + abs(j) + abs(k) <= 2]
    hull_case(f, "hull-octahedron-lattice", lat,
              "all 25 integer points with |x|+|y|+|z| <= 2; 6 vertices, 8 faces")

    # degenerate inputs
    hull_case(f, "hull-degen-empty", [], "no points")
    hull_case(f, "hull-degen-one", [[0.3, -0.7, 1e6]], "a single point")
    hull_case(f, "hull-degen-two", [[0, 0, 0], ["1/3", "2/3", "-1/7"]], "two points")
    hull_case(f, "hull-degen-three", [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "a triangle")
    hull_case(f, "hull-degen-identical", [[0.1, 0.2, 0.3]] * 10, "the same point 10 times")
    hull_case(f, "hull-degen-identical-spellings",
              [["1/2", "1/3", "1/5"], ["2/4", "2/6", "2/10"]] * 3,
              "one rational point spelled two ways, 6 times")
    rng = Random(1007)
    d = [Fr(1, 3), Fr(-2, 5), Fr(7, 11)]
    o = [Fr(1), Fr(2), Fr(-3)]
    pts = [[o[k] + t * d[k] for k in range(3)] for t in
           (rand_frac(rng, -5, 5, 20) for _ in range(20))]
    hull_case(f, "hull-degen-collinear-rational", pts, "20 rational points on one line")
    pts = [[t, 2 * t, -4 * t] for t in rand_cloud(rng, 1, "cube")[0] + [0.0, 1.0, -0.5]]
    hull_case(f, "hull-degen-collinear-f64", pts,
              "f64 points t*(1,2,-4): multiplying by powers of two is exact, so exactly collinear")
    pts = [[p[0], p[1], 0.3] for p in rand_cloud(rng, 25, "cube")]
    hull_case(f, "hull-degen-coplanar-z", pts, "25 f64 points with z = 0.3")
    # points on the plane x + 2y - 3z = 1, rationally parametrised
    pts = []
    for _ in range(40):
        u, v = rand_frac(rng, -4, 4, 15), rand_frac(rng, -4, 4, 15)
        pts.append([1 + 3 * v - 2 * u, u, v])  # x = 1 - 2u + 3v
    hull_case(f, "hull-degen-coplanar-tilted-rational", pts, "40 rational points on x+2y-3z=1")
    hull_case(f, "hull-degen-coplanar-square-grid",
              [[Fr(i, 4), Fr(j, 4), Fr(1, 2)] for i in range(5) for j in range(5)] * 2,
              "a 5x5 grid on z=1/2, listed twice")
    hull_case(f, "hull-degen-four-coplanar", [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]],
              "a unit square")
    hull_case(f, "hull-degen-coplanar-60",
              [[x, y, 0.5 * x - 0.25 * y] for x, y in
               ((rng.randint(-1024, 1024) / 1024, rng.randint(-1024, 1024) / 1024)
                for _ in range(60))],
              "60 points on z = x/2 - y/4 with x, y multiples of 2^-10 (exact in f64)")
    hull_case(f, "hull-degen-segment-dups", [[0, 0, 0], [1, 1, 1]] * 4 + [["1/2", "1/2", "1/2"]],
              "a segment with repeated ends and its midpoint")

    # regular and semi-regular polytopes
    hull_case(f, "hull-octahedron", [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1],
                                     [0, 0, -1]], "regular octahedron; 6 vertices, 8 faces")
    phi = (1 + math.sqrt(5)) / 2
    ico = []
    for a in (1.0, -1.0):
        for b in (phi, -phi):
            ico += [[0.0, a, b], [a, b, 0.0], [b, 0.0, a]]
    hull_case(f, "hull-icosahedron-f64", ico,
              "icosahedron with f64 golden ratio; simplicial, so stable: 12 vertices, 20 faces")
    dod = [[x, y, z] for x in (1.0, -1.0) for y in (1.0, -1.0) for z in (1.0, -1.0)]
    ip = 1 / phi
    for a in (ip, -ip):
        for b in (phi, -phi):
            dod += [[0.0, a, b], [a, b, 0.0], [b, 0.0, a]]
    hull_case(f, "hull-dodecahedron-f64", dod,
              "dodecahedron with f64 phi and 1/phi: the pentagons are only nearly coplanar, the "
              "exact hull decides how they split; 20 vertices")
    cubo = []
    for i in range(3):
        for a in (1, -1):
            for b in (1, -1):
                v = [0, 0, 0]
                v[(i + 1) % 3], v[(i + 2) % 3] = a, b
                cubo.append(v)
    hull_case(f, "hull-cuboctahedron", cubo,
              "cuboctahedron: 12 vertices, 14 faces (8 triangles, 6 squares)")
    trunc = set()
    for perm in [(0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0)]:
        for s1 in (1, -1):
            for s2 in (1, -1):
                base = [0, s1 * 1, s2 * 2]
                trunc.add(tuple(base[perm[k]] for k in range(3)))
    hull_case(f, "hull-truncated-octahedron", [list(p) for p in sorted(trunc)],
              "truncated octahedron (permutations of (0,+-1,+-2)): 24 vertices, 14 faces "
              "(8 hexagons, 6 squares)")
    rhomb = box_corners([-1, -1, -1], [1, 1, 1]) + [[2, 0, 0], [-2, 0, 0], [0, 2, 0], [0, -2, 0],
                                                    [0, 0, 2], [0, 0, -2]]
    hull_case(f, "hull-rhombic-dodecahedron", rhomb,
              "rhombic dodecahedron: 14 vertices, 12 faces (rhombi, 4 coplanar corners each)")
    R = quat_rotation(1, 2, 3, 4)
    hull_case(f, "hull-cube-rational-rotation",
              [[Fr(1, 2) + c for c in matvec(R, [x - Fr(1, 2) for x in p])]
               for p in box_corners([0, 0, 0], [1, 1, 1])],
              "unit cube rotated about its centre by the exact rational rotation of quaternion "
              "(1,2,3,4); 8 vertices, 6 faces")

    # rational points exactly on the unit sphere: all extreme
    rng = Random(1008)
    for n in (8, 12, 30, 45, 60):
        pts = sphere_rational_points(rng, n)
        hull_case(f, f"hull-sphere-rational-n{n}", pts,
                  f"{n} distinct rational points exactly on the unit sphere (inverse stereographic "
                  f"projection); all {n} are vertices")
    pts = sphere_rational_points(rng, 30) + [[0, 0, 0], ["1/2", "-1/3", "1/4"]]
    hull_case(f, "hull-sphere-rational-n30-interior", pts,
              "30 rational points on the unit sphere plus two interior points; 30 vertices")
    # points on a sphere built from f64 normalisation: near, not on, the sphere
    hull_case(f, "hull-sphere-f64-n60", rand_cloud(rng, 60, "sphere"),
              "60 f64-normalised random directions (near the unit sphere)")
    return f
