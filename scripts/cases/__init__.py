"""The generator of the golden input cases, golden/cases/*.json (format polyoracle-cases/1).

    python3 scripts/gen_cases.py           # (re)write golden/cases/{hull,halfspaces,mass,clip,bench,contact,voronoi,grain,split}.json
    python3 scripts/gen_cases.py --check   # also verify every stated expectation exactly (slower)
    python3 scripts/gen_cases.py --out DIR # write somewhere else (e.g. to compare two runs)

(`python3 -m cases ...` from scripts/ is the same.) One module per case file (hull, halfspaces,
mass, clip, bench, contact, voronoi, grain, split); shared: collect (the cases being built and the
JSON text of their numbers), geometry (exact and f64 building blocks), sampling (seeded random
inputs), output (the file text and --check), and scripts/exact_hull.py (exact numbers, affine rank,
canonical hull, shared with the oracle in scripts/oracle/).

Standard library only. Every random choice comes from `random.Random(seed)` with a fixed seed per
group of cases, and all exact arithmetic uses `fractions.Fraction`, so the output is byte-for-byte
the same on every run and every platform (Python >= 3.9; `repr(float)` is the shortest round-trip
text).

Input numbers follow golden/README.md: a Python float or int is written as a JSON number (read by
the engines as the nearest f64, then used as that exact binary value); a Fraction is written as a
"p" or "p/q" string (an exact rational). The builders keep coordinates as int / float / Fraction
and only convert when the case is emitted.

Each case gets a short `note`. Where the expected status follows from an exact argument, the note
ends with "expect: ...". The argument is checked by `--check`:
  hull / mass / clip: the affine rank of the exact input points (degenerate iff < 3), and for clip
    the exact signs of the plane at the vertices (a piece is null iff no vertex is strictly on its
    side);
  halfspaces: an explicit certificate stored with the builder (not emitted): a witness point that
    satisfies every plane (strictly, for full-dimensional results), a Farkas multiplier vector for
    `empty`, an implicit-equality multiplier vector for flat results, and an exact test of whether
    the recession cone {u : a_i . u <= 0} is {0} (the nonzero normals positively span R^3);
  contact: both canonical hulls are recomputed exactly (gift wrapping on integer coordinates, the
    same block the `hull` op writes: vertices sorted, faces sorted by loop) and verified
    structurally, and the status is recomputed with a certificate checked directly:
      separated: an axis n with max over A of n.x < min over B of n.x;
      touching: a point in both closed grains and an axis with max_A n.x == min_B n.x; the
        dimension of A n B (0, 1, 2: touching kind vertex, edge, face) is checked against the note;
      overlap: a point strictly inside both (the average of all vertices of A n B).
    The search is complete: the candidate axes are the face normals of A and B and the cross
    products of an edge direction of A with one of B (they include every facet normal of the
    Minkowski difference A - B), and every vertex of A n B is a vertex of one grain inside the
    other, or a crossing of an edge of one grain with a face plane of the other (a vertex of
    A n B in the relative interiors of faces F_A, F_B has aff F_A n aff F_B = {v}, which leaves
    vertex/any, edge/face and edge/edge; an edge/edge crossing is also an edge/face crossing).
    Hints are checked to name a face in range, or an edge of each canonical hull (smaller index
    first) with non-parallel directions; k_n to be positive.
  split: the canonical hull is recomputed and verified, its exact volume and centroid, the exact
    stress of the parsed loads; the eigenvalues are bracketed exactly (a certificate of exact
    eigenvalues checked against the characteristic polynomial's coefficients, or sign changes of
    the polynomial in three disjoint intervals around float estimates), and the side of the
    threshold sigma_e > f_t is decided in Fractions with pi bounded by 20 decimals (both sides
    raised to the power 3b for alpha = a/b); the note's expectation must match.
"""
