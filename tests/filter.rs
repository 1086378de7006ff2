//! The certified f64 hint filter (src/geometry/enclosure.rs) against the exact contact: whenever
//! the filter proves a hint separates, the exact contact with that hint returns `Separated` with
//! it; for touching and overlapping pairs it never proves anything (it must fall back); for
//! pairs 1e-15 apart or one ulp apart it either proves what the exact code says or falls back;
//! the boxes contain the exact shapes.

use polyoracle::exact::{Point, Precision, Rotation};
use polyoracle::geometry::Aabb;
use polyoracle::geometry::ConvexPolyhedron;
use polyoracle::geometry::{Candidate, ContactOutcome, contact, edges};
use polyoracle::geometry::{LocalEnclosure, WorldEnclosure, hint_separates};
use rug::Rational;

/// A box of half-sides `h` centred at the origin, or a tetrahedron-ish irregular grain.
fn local_box(h: [f64; 3]) -> ConvexPolyhedron {
    let mut pts = Vec::new();
    for sx in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            for sz in [-1.0, 1.0] {
                pts.push(Point::from_f64([sx * h[0], sy * h[1], sz * h[2]]).unwrap());
            }
        }
    }
    ConvexPolyhedron::from_points(&pts).unwrap()
}

fn local_grain() -> ConvexPolyhedron {
    let pts: Vec<Point> = [
        [0.031, -0.012, 0.007],
        [-0.027, 0.019, -0.011],
        [0.004, 0.033, 0.021],
        [-0.009, -0.028, 0.025],
        [0.013, 0.002, -0.034],
        [-0.021, -0.006, 0.017],
        [0.024, 0.022, -0.009],
    ]
    .iter()
    .map(|p| Point::from_f64(*p).unwrap())
    .collect();
    ConvexPolyhedron::from_points(&pts).unwrap()
}

struct Placed {
    world: ConvexPolyhedron,
    vmap: Vec<usize>,
    fmap: Vec<usize>,
    local: LocalEnclosure,
    enc: WorldEnclosure,
}

fn place(local: &ConvexPolyhedron, q: [f64; 4], t: [f64; 3]) -> Placed {
    let r = Rotation::from_f64_quaternion(q).unwrap();
    let tr = t.map(|x| Rational::from_f64(x).unwrap());
    let (world, vmap, fmap) = local.rigid_image_mapped(&r, &tr);
    let le = LocalEnclosure::of(local);
    let enc = WorldEnclosure::new(&le, q, t).unwrap();
    Placed {
        world,
        vmap,
        fmap,
        local: le,
        enc,
    }
}

/// Every candidate of the local shapes, edges sorted.
fn local_candidates(a: &ConvexPolyhedron, b: &ConvexPolyhedron) -> Vec<Candidate> {
    let mut c: Vec<Candidate> = (0..a.faces().len()).map(Candidate::FaceA).collect();
    c.extend((0..b.faces().len()).map(Candidate::FaceB));
    for ea in edges(a) {
        for eb in edges(b) {
            c.push(Candidate::Edges { a: ea, b: eb });
        }
    }
    c
}

fn to_world(c: &Candidate, a: &Placed, b: &Placed) -> Candidate {
    let e = |m: &[usize], (x, y): (usize, usize)| (m[x].min(m[y]), m[x].max(m[y]));
    match c {
        Candidate::FaceA(f) => Candidate::FaceA(a.fmap[*f]),
        Candidate::FaceB(g) => Candidate::FaceB(b.fmap[*g]),
        Candidate::Edges { a: ea, b: eb } => Candidate::Edges {
            a: e(&a.vmap, *ea),
            b: e(&b.vmap, *eb),
        },
    }
}

fn box_contains(bx: &Aabb, p: &ConvexPolyhedron) -> bool {
    p.vertices().iter().all(|v| {
        (0..3).all(|k| {
            let c = v.coord(k);
            Rational::from_f64(bx.min[k]).unwrap() <= c
                && c <= Rational::from_f64(bx.max[k]).unwrap()
        })
    })
}

/// Checks the filter against the exact contact on every candidate of the pair; returns how many
/// candidates the filter proved.
fn check_pair(
    la: &ConvexPolyhedron,
    qa: [f64; 4],
    ta: [f64; 3],
    lb: &ConvexPolyhedron,
    qb: [f64; 4],
    tb: [f64; 3],
) -> (usize, ContactOutcome) {
    let a = place(la, qa, ta);
    let b = place(lb, qb, tb);
    assert!(box_contains(&a.enc.aabb, &a.world));
    assert!(box_contains(&b.enc.aabb, &b.world));
    let exact = contact(&a.world, &b.world, None, Precision::default())
        .unwrap()
        .outcome;
    let mut proved = 0;
    for c in local_candidates(la, lb) {
        if hint_separates(&a.local, &a.enc, &b.local, &b.enc, &c) {
            proved += 1;
            let w = to_world(&c, &a, &b);
            let got = contact(&a.world, &b.world, Some(w.clone()), Precision::default())
                .unwrap()
                .outcome;
            match got {
                ContactOutcome::Separated(p) => assert_eq!(p.candidate, w, "{c:?}"),
                other => panic!("filter proved {c:?}, exact says {other:?}"),
            }
        }
    }
    (proved, exact)
}

const IDENTITY: [f64; 4] = [1.0, 0.0, 0.0, 0.0];

#[test]
fn touching_and_overlapping_pairs_always_fall_back() {
    let cube = local_box([0.05, 0.05, 0.05]);
    // About the x axis: x rows of the rotation are exactly (1, 0, 0), so B's -x face stays at
    // x = t - 0.05 exactly and 0.1 = 2 * 0.05 exactly makes the faces touch.
    let about_x = [0.9, 0.3, 0.0, 0.0];
    for qb in [IDENTITY, about_x] {
        for tb in [0.1, 0.1f64.next_down(), 0.099] {
            for y in [0.0, 0.03, 0.0999] {
                let (proved, exact) =
                    check_pair(&cube, IDENTITY, [0.0; 3], &cube, qb, [tb, y, 0.0]);
                assert!(
                    !matches!(exact, ContactOutcome::Separated(_)),
                    "{tb} {y}: {exact:?}"
                );
                assert_eq!(proved, 0, "{tb} {y}");
            }
        }
    }
}

#[test]
fn nearly_touching_pairs_agree_with_the_exact_code() {
    let cube = local_box([0.05, 0.04, 0.03]);
    let about_x = [0.9, 0.3, 0.0, 0.0];
    for qb in [IDENTITY, about_x] {
        for tb in [0.1f64.next_up(), 0.1 + 1e-15, 0.1 + 1e-16, 0.1 + 1e-12] {
            let (_, exact) = check_pair(&cube, IDENTITY, [0.0; 3], &cube, qb, [tb, 0.01, 0.0]);
            assert!(matches!(exact, ContactOutcome::Separated(_)), "{tb}");
        }
    }
    // A gap of 1e-12: certified (the filter is not vacuous).
    let (proved, _) = check_pair(
        &cube,
        IDENTITY,
        [0.0; 3],
        &cube,
        about_x,
        [0.1 + 1e-12, 0.0, 0.0],
    );
    assert!(proved > 0);
}

#[test]
fn rotated_grains_at_small_gaps_agree_with_the_exact_code() {
    let g = local_grain();
    let cube = local_box([0.02, 0.03, 0.025]);
    let qs = [
        [0.9, 0.1, -0.3, 0.2],
        [0.3, -0.7, 0.5, 0.4],
        [0.5, 0.5, 0.5, 0.5],
        [
            std::f64::consts::FRAC_1_SQRT_2,
            0.0,
            0.7071067811865475,
            0.0,
        ],
    ];
    let mut proved_any = 0;
    for (k, qa) in qs.iter().enumerate() {
        for qb in &qs[k..] {
            // Find the touching distance along x by bisection on the exact contact, then probe
            // around it at gaps down to the 1e-15 level.
            let sep = |x: f64| {
                let a = place(&g, *qa, [0.0; 3]);
                let b = place(&cube, *qb, [x, 0.003, -0.002]);
                matches!(
                    contact(&a.world, &b.world, None, Precision::default())
                        .unwrap()
                        .outcome,
                    ContactOutcome::Separated(_)
                )
            };
            let (mut lo, mut hi) = (0.0, 0.2);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if sep(mid) { hi = mid } else { lo = mid }
            }
            for x in [hi, hi + 1e-15, hi + 1e-13, hi + 1e-6, lo, hi + 0.01] {
                let (p, _) = check_pair(&g, *qa, [0.0; 3], &cube, *qb, [x, 0.003, -0.002]);
                proved_any += p;
            }
        }
    }
    assert!(proved_any > 0);
}
