"""golden/cases/clip.json: hulls cut by a plane into the pieces below and above it."""

from fractions import Fraction as Fr
from random import Random

from exact_hull import dot

from .collect import File, clip_case
from .geometry import box_corners, plane_through
from .sampling import rand_cloud, rand_dir, rand_frac, sphere_rational_points


def gen_clip():
    f = File("clip")
    clip_case(f, "clip-tetra", [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [1, 0, 0, "-1/2"],
              "worked example: corner tetrahedron cut by x = 1/2")
    cube = box_corners([0, 0, 0], [1, 1, 1])
    # planes through vertices / edges / faces of the unit cube
    clip_case(f, "clip-cube-corner-tetra", cube, [1, 1, 1, -1],
              "x+y+z = 1 through three vertices: below is a tetrahedron of volume 1/6")
    clip_case(f, "clip-cube-hexagon", cube, [1, 1, 1, "-3/2"],
              "x+y+z = 3/2 through the centre: a hexagonal section, two congruent halves")
    clip_case(f, "clip-cube-touch-vertex", cube, [1, 1, 1, 0],
              "x+y+z = 0 touches only the vertex (0,0,0)")
    clip_case(f, "clip-cube-touch-vertex-far", cube, [-1, -1, -1, 3],
              "-(x+y+z)+3 = 0 touches only the vertex (1,1,1)")
    clip_case(f, "clip-cube-along-edge-outside", cube, [1, 1, 0, 0],
              "x+y = 0 contains the edge x=y=0 and supports the cube")
    clip_case(f, "clip-cube-along-edge-outside-2", cube, [1, 1, 0, -2],
              "x+y = 2 contains the edge x=y=1")
    clip_case(f, "clip-cube-diagonal-edges", cube, [1, -1, 0, 0],
              "x = y through two opposite edges: two triangular prisms of volume 1/2")
    clip_case(f, "clip-cube-two-vertical-edges", cube, [1, 1, 0, -1],
              "x+y = 1 through the edges (1,0,z) and (0,1,z): two prisms")
    clip_case(f, "clip-cube-x-eq-z-two-edges", cube, [1, 0, -1, 0],
              "x = z through the edges (0,y,0) and (1,y,1)")
    clip_case(f, "clip-cube-face-plane-top", cube, [0, 0, 1, -1], "z = 1, the top face plane")
    clip_case(f, "clip-cube-face-plane-bottom", cube, [0, 0, 1, 0], "z = 0, the bottom face plane")
    clip_case(f, "clip-cube-face-plane-rational", cube, [0, "-2/3", 0, 0],
              "-(2/3) y = 0, the face y = 0 with a rational normal")
    clip_case(f, "clip-cube-face-plane-scaled", cube, [1e-9, 0, 0, -1e-9],
              "1e-9 x - 1e-9 = 0: the face x = 1")
    clip_case(f, "clip-cube-miss-above", cube, [1, 0, 0, -5], "x = 5 misses the cube")
    clip_case(f, "clip-cube-miss-below", cube, [1, 2, 3, 5], "x+2y+3z = -5 misses the cube")
    clip_case(f, "clip-cube-miss-far", cube, [0.5, -0.25, 1e6, -1e12], "a plane far above")
    nrm = [Fr(1, 3), Fr(-2, 7), Fr(5, 11)]
    clip_case(f, "clip-cube-centroid-rational", cube, nrm + [-dot(nrm, [Fr(1, 2)] * 3)],
              "rational plane through the centroid (1/2,1/2,1/2)")
    clip_case(f, "clip-cube-near-corner", cube, [1, 1, 1, -(3 - 2.0 ** -40)],
              "cuts off a tetrahedron of edge 2^-40 at the corner (1,1,1)")
    clip_case(f, "clip-cube-near-face", cube, [0, 0, 1, 1e-12 - 1],
              "z = 1 - 1e-12 (f64 sum): a thin slab above")
    lat = [[Fr(i, 2), Fr(j, 2), Fr(k, 2)] for i in range(3) for j in range(3) for k in range(3)]
    clip_case(f, "clip-lattice-mid-plane", lat, [2, 0, 0, -1],
              "3x3x3 lattice cube cut by x = 1/2 through 9 input points that are not vertices")
    octa = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]]
    clip_case(f, "clip-octahedron-equator", octa, [0, 0, 1, 0],
              "octahedron cut through its 4 equatorial vertices: two square pyramids")
    clip_case(f, "clip-octahedron-through-2-vertices", octa, [1, 1, 0, 0],
              "x+y = 0 through the vertices (0,0,+-1)")
    clip_case(f, "clip-tetra-face-plane", [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
              [-1, -1, -1, 1], "on the slanted face plane x+y+z = 1 (outward normal reversed)")

    # random hulls cut by random planes
    rng = Random(4001)
    for i, (n, kind) in enumerate([(4, "cube"), (6, "ball"), (8, "rational"), (10, "sphere"),
                                   (12, "short"), (16, "cube"), (20, "ball"), (24, "rational"),
                                   (30, "sphere"), (36, "cube"), (40, "grid"), (48, "ball"),
                                   (60, "cube"), (14, "rational"), (18, "short")]):
        pts = rand_cloud(rng, n, kind)
        if kind == "rational":
            nrm = [rand_frac(rng, -5, 5, 12) for _ in range(3)]
            if not any(nrm):
                nrm[0] = Fr(1)
            plane = nrm + [rand_frac(rng, -1, 1, 12)]
        elif kind == "grid":
            plane = [rng.randint(-3, 3) for _ in range(3)] + [rng.randint(-2, 2)]
            if not any(plane[:3]):
                plane[2] = 1
        else:
            plane = rand_dir(rng) + [rng.uniform(-0.5, 0.5)]
        clip_case(f, f"clip-rand-{i:03d}-n{n}", pts, plane,
                  f"random {kind} cloud of {n} points cut by a random plane")
    # planes through input vertices of rational points on the sphere (all are hull vertices)
    rng = Random(4002)
    for i, n in enumerate([8, 16, 24, 40]):
        pts = sphere_rational_points(rng, n)
        a, b, c = rng.sample(pts, 3)
        plane = plane_through(a, b, c)
        clip_case(f, f"clip-sphere-3-vertices-{i:03d}-n{n}", pts, plane,
                  f"{n} rational points on the unit sphere (all vertices), exact plane through "
                  "three of them")
    for i, n in enumerate([10, 20]):
        pts = sphere_rational_points(rng, n)
        a, b = rng.sample(pts, 2)
        plane = plane_through(a, b, [0, 0, 0])
        clip_case(f, f"clip-sphere-2-vertices-centre-{i:03d}-n{n}", pts, plane,
                  f"{n} rational points on the unit sphere, exact plane through two of them and "
                  "the centre")
    # through the centroid of a tetrahedron (the vertex average)
    for i in range(3):
        tet = [[rand_frac(rng, -2, 2, 15) for _ in range(3)] for _ in range(4)]
        cen = [sum(p[k] for p in tet) / 4 for k in range(3)]
        nrm = [rand_frac(rng, -3, 3, 7) for _ in range(3)]
        if not any(nrm):
            nrm = [Fr(1), Fr(0), Fr(0)]
        clip_case(f, f"clip-tetra-centroid-{i:03d}", tet, nrm + [-dot(nrm, cen)],
                  "random rational tetrahedron cut through its centroid")
    # random cloud cut through its vertex average (f64 plane, exact average not representable)
    pts = rand_cloud(rng, 25, "ball")
    avg = [sum(p[k] for p in pts) / len(pts) for k in range(3)]
    nrm = rand_dir(rng)
    clip_case(f, "clip-rand-vertex-average-n25", pts, nrm + [-(nrm[0] * avg[0] + nrm[1] * avg[1]
                                                               + nrm[2] * avg[2])],
              "25 random points in the unit ball cut by a plane through (about) their vertex average")
    # magnitude extremes
    base = rand_cloud(rng, 20, "cube")
    clip_case(f, "clip-scaled-1e-9", [[c * 1e-9 for c in p] for p in base],
              [0.3, -0.4, 0.5, 1e-11], "cloud of radius 1e-9 cut near its centre")
    clip_case(f, "clip-translated-1e6", [[1e6 + c for c in p] for p in base],
              [1, 1, 1, -3e6], "cloud of radius 1 at (1e6,1e6,1e6) cut by x+y+z = 3e6")
    clip_case(f, "clip-scaled-1e6", [[c * 1e6 for c in p] for p in base],
              [1e6, -2e6, 0, 5e5], "cloud of radius 1e6, plane coefficients ~1e6")
    # degenerate inputs
    clip_case(f, "clip-degen-square", [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], [1, 0, 0, -0.5],
              "a flat square (zero volume)")
    clip_case(f, "clip-degen-empty", [], [0, 1, 0, 0], "no vertices")
    clip_case(f, "clip-degen-segment", [[0, 0, 0], [1, 1, 1]], [1, -1, 0, 0],
              "a segment lying in the plane")
    return f
