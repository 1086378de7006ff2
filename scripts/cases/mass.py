"""golden/cases/mass.json: volume and centroid of the hull of the given vertices."""

from fractions import Fraction as Fr
from random import Random

from .collect import File, mass_case
from .geometry import box_corners, matvec, quat_rotation
from .sampling import rand_cloud, rand_frac, sphere_rational_points


def gen_mass():
    f = File("mass")
    mass_case(f, "mass-tetra", [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, "1/3"]],
              "worked example: volume 1/18")
    mass_case(f, "mass-tetra-unit", [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
              "volume 1/6, centroid (1/4,1/4,1/4)")
    mass_case(f, "mass-tetra-regular", [[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]],
              "regular tetrahedron: volume 8/3, centroid 0, isotropic inertia (16/15)*I")
    rng = Random(3001)
    for i in range(4):
        tet = [[rand_frac(rng, -2, 2, 17) for _ in range(3)] for _ in range(4)]
        mass_case(f, f"mass-tetra-rational-{i:03d}", tet, "random rational tetrahedron")
    for i in range(3):
        mass_case(f, f"mass-tetra-f64-{i:03d}", rand_cloud(rng, 4, "cube"), "random f64 tetrahedron")

    mass_case(f, "mass-box-unit", box_corners([0, 0, 0], [1, 1, 1]),
              "unit cube: volume 1, centroid (1/2,1/2,1/2), inertia (1/6)*I")
    mass_case(f, "mass-box-2x3x5", box_corners([0, 0, 0], [2, 3, 5]),
              "box 2x3x5: volume 30, inertia diag(85, 72.5, 32.5)")
    mass_case(f, "mass-box-rational", box_corners([Fr(1, 3), Fr(-2, 7), Fr(1, 2)],
                                                  [Fr(7, 5), Fr(3, 4), Fr(9, 8)]),
              "box with rational corners: V = abc, I = V/12 diag(b^2+c^2, a^2+c^2, a^2+b^2)")
    mass_case(f, "mass-box-f64-decimals", box_corners([0.0, 0.0, 0.0], [0.1, 0.2, 0.3]),
              "box 0.1 x 0.2 x 0.3 with the f64 values of those decimals")
    mass_case(f, "mass-box-scaled-1e6", box_corners([-1e6, -2e6, -3e6], [1e6, 2e6, 3e6]),
              "centred box 2e6 x 4e6 x 6e6: volume 4.8e19")
    mass_case(f, "mass-box-scaled-1e-9", box_corners([0.0, 0.0, 0.0], [1e-9, 2e-9, 4e-9]),
              "box 1e-9 x 2e-9 x 4e-9 (f64 values)")
    mass_case(f, "mass-box-translated-1e6", box_corners([1e6, -1e6, 1e6], [1e6 + 2, -1e6 + 3, 1e6 + 5]),
              "box 2x3x5 at (1e6,-1e6,1e6): same inertia as mass-box-2x3x5")
    mass_case(f, "mass-box-translated-rational", box_corners([Fr(10 ** 9, 3), 0, 0],
                                                             [Fr(10 ** 9, 3) + 2, 3, 5]),
              "box 2x3x5 at x = 10^9/3: same inertia as mass-box-2x3x5")
    pts = [[Fr(i, 3), Fr(j, 3), Fr(k, 3)] for i in range(4) for j in range(4) for k in range(4)
           if {i, j, k} & {0, 3}]
    mass_case(f, "mass-box-face-grid", pts, "unit cube given by 4x4 grids on its faces: as mass-box-unit")
    R = quat_rotation(1, 2, 3, 4)
    mass_case(f, "mass-cube-rational-rotation",
              [matvec(R, p) for p in box_corners([0, 0, 0], [1, 1, 1])],
              "unit cube rotated by the exact rational rotation of quaternion (1,2,3,4): inertia "
              "about the centroid stays (1/6)*I")
    R = quat_rotation(2, -1, 0, 3)
    mass_case(f, "mass-box-rational-rotation",
              [matvec(R, p) for p in box_corners([0, 0, 0], [2, 3, 5])],
              "box 2x3x5 rotated by the rational rotation R of quaternion (2,-1,0,3): inertia "
              "R diag(85, 72.5, 32.5) R^T")
    mass_case(f, "mass-octahedron", [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1],
                                     [0, 0, -1]],
              "regular octahedron: volume 4/3, inertia (4/15)*I")
    prism = [[Fr(0), Fr(0)], [Fr(3, 2), Fr(1, 7)], [Fr(1, 3), Fr(5, 4)]]
    mass_case(f, "mass-prism-rational",
              [[x, y, z] for x, y in prism for z in (Fr(-2, 9), Fr(11, 5))],
              "triangular prism with rational vertices, extruded along z")
    mass_case(f, "mass-prism-oblique-rational",
              [[x, y, Fr(0)] for x, y in prism] + [[x + Fr(1, 2), y - Fr(1, 3), Fr(3)]
                                                   for x, y in prism],
              "oblique rational triangular prism (top shifted by (1/2,-1/3))")
    rng = Random(3002)
    for i, (n, kind) in enumerate([(8, "cube"), (12, "rational"), (20, "ball"), (30, "sphere"),
                                   (40, "short"), (60, "cube")]):
        mass_case(f, f"mass-rand-{i:03d}-n{n}", rand_cloud(rng, n, kind),
                  f"hull of a random {kind} cloud of {n} points")
    mass_case(f, "mass-sphere-rational-n40", sphere_rational_points(rng, 40),
              "40 rational points on the unit sphere")
    mass_case(f, "mass-sliver", [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0.3, 0.3, 1e-9]],
              "tetrahedron of height 1e-9")
    mass_case(f, "mass-degen-square", [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], "a unit square")
    mass_case(f, "mass-degen-empty", [], "no vertices")
    mass_case(f, "mass-degen-collinear", [[0, 0, 0], ["1/3", "1/3", "1/3"], [1, 1, 1]],
              "three collinear points")
    return f
