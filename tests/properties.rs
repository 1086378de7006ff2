//! Property tests of the exact kernel's algebraic invariants (proptest). Every output is also
//! checked with `validate()`. Failures found are frozen as named tests at the end, and proptest
//! keeps the seeds of failing inputs in `tests/properties.proptest-regressions` (committed; every
//! run tries them first).
//!
//! Inputs come from four families: small integer grids (coplanar and collinear subsets are
//! frequent), the same grids turned by an exact rational rotation (the same degeneracies in
//! general position, with long denominators), grid points moved by f64 noise of 1e-9 to 1e-15
//! of their size (nearly coplanar faces, nearly parallel edges: the inputs where an epsilon
//! would decide wrongly), and slivers (points of a plane, some lifted off it by a tiny amount).
//! A draw that is degenerate for the property (a flat hull) is rejected with `prop_assume!`,
//! never counted as a pass.
//!
//! Cases per property: the numbers below, or `POLYORACLE_PROPTEST_CASES` (`scripts/stress`
//! runs 1,000 or more).

#![allow(clippy::needless_range_loop)] // parallel x, y, z arrays read better indexed

use polyoracle::ConvexPolyhedron;
use polyoracle::exact::{Plane, Point};
use proptest::prelude::*;
use rug::{Integer, Rational};

fn point(c: &[i64; 3], den: i64) -> Point {
    Point::from_rationals(&c.map(|x| Rational::from((x, den))))
}

/// The configuration of every property: `default` cases, or `POLYORACLE_PROPTEST_CASES` when
/// set; failing seeds kept in `tests/properties.proptest-regressions`.
fn config(default: u32) -> ProptestConfig {
    let cases = std::env::var("POLYORACLE_PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default);
    ProptestConfig {
        cases,
        failure_persistence: Some(Box::new(
            proptest::test_runner::FileFailurePersistence::WithSource("proptest-regressions"),
        )),
        ..ProptestConfig::default()
    }
}

/// Points on a small integer grid (so coplanar and collinear subsets are frequent) over a
/// denominator.
fn grid_cloud() -> impl Strategy<Value = Vec<Point>> {
    (
        prop::collection::vec(prop::array::uniform3(-6i64..=6), 4..40),
        1i64..=7,
    )
        .prop_map(|(v, den)| v.iter().map(|c| point(c, den)).collect())
}

/// The exact image of a point under an exact rational rotation.
fn rotate(r: &polyoracle::exact::Rotation, p: &Point) -> Point {
    let zero = [Rational::new(), Rational::new(), Rational::new()];
    r.apply(p, &zero)
}

/// Grid clouds turned by the exact rotation R(q)/|q|^2 of an f64 quaternion: the grid's
/// coplanarities survive exactly, in general position and with long denominators.
fn rotated_cloud() -> impl Strategy<Value = Vec<Point>> {
    (grid_cloud(), prop::array::uniform4(-1.0f64..1.0)).prop_filter_map(
        "a non-zero quaternion",
        |(pts, q)| {
            let r = polyoracle::exact::Rotation::from_f64_quaternion(q)?;
            Some(pts.iter().map(|p| rotate(&r, p)).collect())
        },
    )
}

/// Grid points (in f64) moved by f64 noise of relative size 10^-k, k in 9..=15, in some
/// coordinates: nearly coplanar faces and nearly parallel edges, then taken exactly.
fn noisy_cloud() -> impl Strategy<Value = Vec<Point>> {
    (
        prop::collection::vec(
            (
                prop::array::uniform3(-6i64..=6),
                prop::array::uniform3(-1.0f64..1.0),
                any::<bool>(),
            ),
            4..30,
        ),
        9i32..=15,
    )
        .prop_map(|(v, k)| {
            let scale = 10f64.powi(-k);
            v.iter()
                .map(|(c, noise, noisy)| {
                    let x: [f64; 3] = std::array::from_fn(|i| {
                        let base = c[i] as f64;
                        if *noisy {
                            base + noise[i] * scale * base.abs().max(1.0)
                        } else {
                            base
                        }
                    });
                    Point::from_f64(x).expect("finite")
                })
                .collect()
        })
}

/// Slivers: points of the plane z = 0 on a grid, a few lifted by 2^-e (e in 20..=60) or by an
/// f64 rounding of a tenth of that: tetrahedra and wedges of tiny height, nearly flat faces.
fn sliver_cloud() -> impl Strategy<Value = Vec<Point>> {
    (
        prop::collection::vec(prop::array::uniform2(-6i64..=6), 3..20),
        prop::collection::vec((prop::array::uniform2(-6i64..=6), any::<bool>()), 1..4),
        20i32..=60,
    )
        .prop_map(|(flat, lifted, e)| {
            let h = 2f64.powi(-e);
            let mut pts: Vec<Point> = flat.iter().map(|c| point(&[c[0], c[1], 0], 1)).collect();
            for (c, tenth) in lifted {
                let z = if tenth { h * 0.1 } else { h };
                pts.push(Point::from_f64([c[0] as f64, c[1] as f64, z]).expect("finite"));
            }
            pts
        })
}

/// All four families.
fn cloud() -> impl Strategy<Value = Vec<Point>> {
    prop_oneof![grid_cloud(), rotated_cloud(), noisy_cloud(), sliver_cloud()]
}

fn plane_strategy() -> impl Strategy<Value = Plane> {
    (prop::array::uniform3(-5i64..=5), -30i64..=30)
        .prop_filter("non-zero normal", |(n, _)| n.iter().any(|x| *x != 0))
        .prop_map(|(n, d)| {
            Plane::from_integers([
                Integer::from(n[0]),
                Integer::from(n[1]),
                Integer::from(n[2]),
                Integer::from(d),
            ])
            .unwrap()
        })
}

fn translate(p: &Point, t: &[Rational; 3]) -> Point {
    let c = p.coords();
    Point::from_rationals(&[0, 1, 2].map(|i| Rational::from(&c[i] + &t[i])))
}

fn planes_of(p: &ConvexPolyhedron) -> Vec<[Rational; 4]> {
    p.planes()
        .map(|pl| pl.coefficients().clone().map(Rational::from))
        .collect()
}

fn check_clip(hull: &ConvexPolyhedron, plane: &Plane) {
    let whole = hull.mass_properties();
    assert_eq!(
        hull.volume_centroid(),
        (whole.volume.clone(), whole.centroid.clone())
    );
    let (below, above) = hull.clip(plane);
    let mut volume = Rational::new();
    let mut moment = [Rational::new(), Rational::new(), Rational::new()];
    for piece in [below, above].into_iter().flatten() {
        piece.validate().unwrap();
        let m = piece.mass_properties();
        for i in 0..3 {
            moment[i] += Rational::from(&m.centroid[i] * &m.volume);
        }
        volume += m.volume;
    }
    assert_eq!(volume, whole.volume);
    for i in 0..3 {
        assert_eq!(
            moment[i],
            Rational::from(&whole.centroid[i] * &whole.volume)
        );
    }
}

proptest! {
    #![proptest_config(config(96))]

    #[test]
    fn clip_pieces_sum_to_the_whole(pts in cloud(), plane in plane_strategy()) {
        let hull = ConvexPolyhedron::from_points(&pts);
        prop_assume!(hull.is_ok(), "a flat cloud");
        let hull = hull.unwrap();
        hull.validate().unwrap();
        check_clip(&hull, &plane);
    }

    #[test]
    fn hull_is_invariant_under_permutation_and_translation(
        pts in cloud(),
        seed in any::<u64>(),
        t in prop::array::uniform3((-1000i64..1000, 1i64..50)),
    ) {
        let hull = ConvexPolyhedron::from_points(&pts);
        prop_assume!(hull.is_ok(), "a flat cloud");
        let hull = hull.unwrap();
        hull.validate().unwrap();
        // Fisher-Yates with a fixed LCG from the seed.
        let mut perm = pts.clone();
        let mut s = seed;
        for i in (1..perm.len()).rev() {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            perm.swap(i, (s >> 33) as usize % (i + 1));
        }
        prop_assert_eq!(&ConvexPolyhedron::from_points(&perm).unwrap(), &hull);
        let t = t.map(|(n, d)| Rational::from((n, d)));
        let moved: Vec<Point> = perm.iter().map(|p| translate(p, &t)).collect();
        let moved_hull = ConvexPolyhedron::from_points(&moved).unwrap();
        moved_hull.validate().unwrap();
        let expect: Vec<Point> = hull.vertices().iter().map(|p| translate(p, &t)).collect();
        prop_assert_eq!(moved_hull.vertices(), &expect[..]);
        prop_assert_eq!(moved_hull.faces().len(), hull.faces().len());
        for (a, b) in moved_hull.faces().iter().zip(hull.faces()) {
            prop_assert_eq!(&a.corners, &b.corners);
        }
    }

    /// An exact rigid motion of a hull (vertices and planes mapped, faces kept) is the hull of the
    /// moved points, valid, and the inverse motion gives the hull back.
    #[test]
    fn rigid_image_is_the_hull_of_the_moved_points(
        pts in cloud(),
        q in prop::array::uniform4(-1.0f64..1.0),
        t in prop::array::uniform3(-10.0f64..10.0),
    ) {
        let hull = ConvexPolyhedron::from_points(&pts);
        prop_assume!(hull.is_ok(), "a flat cloud");
        let hull = hull.unwrap();
        let r = polyoracle::exact::Rotation::from_f64_quaternion(q);
        prop_assume!(r.is_some(), "a zero quaternion");
        let r = r.unwrap();
        let t = t.map(|x| Rational::from_f64(x).unwrap());
        let moved = hull.rigid_image(&r, &t);
        moved.validate().unwrap();
        let pts_moved: Vec<Point> = pts.iter().map(|p| r.apply(p, &t)).collect();
        prop_assert_eq!(&ConvexPolyhedron::from_points(&pts_moved).unwrap(), &moved);
        let back_t: [Rational; 3] = {
            let m = r.transpose().matrix();
            std::array::from_fn(|i| -(0..3).fold(Rational::new(), |s, k| s + Rational::from(&m[i][k] * &t[k])))
        };
        prop_assert_eq!(&moved.rigid_image(&r.transpose(), &back_t), &hull);
    }

    #[test]
    fn halfspaces_of_own_planes_give_it_back(pts in cloud(), extra in prop::collection::vec(plane_strategy(), 0..4)) {
        let hull = ConvexPolyhedron::from_points(&pts);
        prop_assume!(hull.is_ok(), "a flat cloud");
        let hull = hull.unwrap();
        let mut planes = planes_of(&hull);
        planes.reverse();
        prop_assert_eq!(&ConvexPolyhedron::from_halfspaces(&planes).unwrap(), &hull);
        // Extra planes: the result is the hull clipped by them, equal either way round.
        let mut all = planes.clone();
        all.extend(extra.iter().map(|p| p.coefficients().clone().map(Rational::from)));
        let mut clipped = Some(hull.clone());
        for p in &extra {
            clipped = clipped.and_then(|c| c.clip(p).0);
        }
        match (ConvexPolyhedron::from_halfspaces(&all), clipped) {
            (Ok(a), Some(b)) => { a.validate().unwrap(); prop_assert_eq!(a, b); }
            (Err(_), None) => {}
            (a, b) => prop_assert!(false, "halfspaces {:?} vs clipping {:?}", a.is_ok(), b.is_some()),
        }
    }
}

// Frozen regression cases (named after what they exercise).

#[test]
fn frozen_clip_through_a_vertex_and_along_an_edge() {
    let cube: Vec<Point> = (0..8)
        .map(|i| point(&[i & 1, i >> 1 & 1, i >> 2 & 1], 1))
        .collect();
    let hull = ConvexPolyhedron::from_points(&cube).unwrap();
    for c in [
        [1, 1, 0, -1],
        [1, -1, 0, 0],
        [1, 1, 1, -1],
        [0, 0, 1, -1],
        [1, 0, 0, 5],
    ] {
        let plane = Plane::from_integers(c.map(Integer::from)).unwrap();
        check_clip(&hull, &plane);
    }
}

mod contact_properties {
    use super::*;
    use polyoracle::Intersection;
    use polyoracle::exact::Precision;
    use polyoracle::geometry::{ContactOutcome, contact, find_separating_plane};

    /// Two grid grains, B offset on the grid (shared planes, touching faces and edges are
    /// frequent); then either as they are, both turned by one exact rotation (the same
    /// degeneracies in general position), or B moved by an f64 offset of 1e-9 to 1e-15 (nearly
    /// touching, nearly coplanar faces).
    fn grain_pair() -> impl Strategy<Value = (Vec<Point>, Vec<Point>)> {
        (
            prop::collection::vec(prop::array::uniform3(0i64..=4), 4..14),
            prop::collection::vec(prop::array::uniform3(0i64..=4), 4..14),
            prop::array::uniform3(-4i64..=4),
            0u8..3,
            prop::array::uniform4(-1.0f64..1.0),
            (prop::array::uniform3(-1.0f64..1.0), 9i32..=15),
        )
            .prop_map(|(a, b, off, mode, q, (noise, k))| {
                let a: Vec<Point> = a.iter().map(|c| point(c, 1)).collect();
                let b: Vec<Point> = b
                    .iter()
                    .map(|c| point(&[c[0] + off[0], c[1] + off[1], c[2] + off[2]], 1))
                    .collect();
                match (mode, polyoracle::exact::Rotation::from_f64_quaternion(q)) {
                    (1, Some(r)) => (
                        a.iter().map(|p| rotate(&r, p)).collect(),
                        b.iter().map(|p| rotate(&r, p)).collect(),
                    ),
                    (2, _) => {
                        let t = noise.map(|x| Rational::from_f64(x * 10f64.powi(-k)).unwrap());
                        let b = b.iter().map(|p| translate(p, &t)).collect();
                        (a, b)
                    }
                    _ => (a, b),
                }
            })
    }

    /// A on the plane's <= 0 side, B on its >= 0 side; strictly apart when `strict` (some grain
    /// strictly off the plane: for disjoint grains at least one vertex of each side is not on
    /// it, and the separating candidate is strict), and both touching it otherwise.
    fn separates(plane: &Plane, a: &ConvexPolyhedron, b: &ConvexPolyhedron, strict: bool) -> bool {
        use std::cmp::Ordering::*;
        let sa: Vec<_> = a.vertices().iter().map(|p| plane.side(p)).collect();
        let sb: Vec<_> = b.vertices().iter().map(|p| plane.side(p)).collect();
        let weak = sa.iter().all(|&x| x != Greater) && sb.iter().all(|&x| x != Less);
        let touch_a = sa.contains(&Equal);
        let touch_b = sb.contains(&Equal);
        weak && if strict {
            !(touch_a && touch_b)
        } else {
            touch_a && touch_b
        }
    }

    proptest! {
        #![proptest_config(config(160))]

        /// The paper's search finds a (weakly) separating plane exactly when the exact
        /// intersection has no volume; a strict one exactly when it is empty.
        #[test]
        fn a_plane_is_found_exactly_when_not_overlapping((pa, pb) in grain_pair()) {
            let (a, b) = (ConvexPolyhedron::from_points(&pa), ConvexPolyhedron::from_points(&pb));
            prop_assume!(a.is_ok() && b.is_ok(), "a flat grain");
            let (a, b) = (a.unwrap(), b.unwrap());
            let (found, _) = find_separating_plane(&a, &b, None);
            match a.intersection(&b) {
                Intersection::Solid(p) => { p.validate().unwrap(); prop_assert!(found.is_none()); }
                Intersection::Flat(_) => {
                    prop_assert!(matches!(found, Some((_, false))));
                    let (sp, _) = found.unwrap();
                    prop_assert!(separates(&sp.plane, &a, &b, false), "{:?} does not touch both", sp);
                }
                Intersection::Empty => {
                    prop_assert!(matches!(found, Some((_, true))));
                    let (sp, _) = found.unwrap();
                    prop_assert!(separates(&sp.plane, &a, &b, true), "{:?} does not separate", sp);
                }
            }
            prop_assert_eq!(a.intersection(&b), b.intersection(&a));
        }

        /// Swapping A and B keeps the classification, the intersection and the contact point, and
        /// flips the normal.
        #[test]
        fn contact_is_symmetric((pa, pb) in grain_pair()) {
            let (a, b) = (ConvexPolyhedron::from_points(&pa), ConvexPolyhedron::from_points(&pb));
            prop_assume!(a.is_ok() && b.is_ok(), "a flat grain");
            let (a, b) = (a.unwrap(), b.unwrap());
            let p = Precision(128);
            let ab = contact(&a, &b, None, p).unwrap();
            let ba = contact(&b, &a, None, p).unwrap();
            match (&ab.outcome, &ba.outcome) {
                (ContactOutcome::Overlap(x), ContactOutcome::Overlap(y)) => {
                    prop_assert_eq!(&x.volume, &y.volume);
                    prop_assert_eq!(&x.contact_point, &y.contact_point);
                    prop_assert_eq!(&x.shell_curve, &y.shell_curve);
                    prop_assert_eq!(x.normal_status, y.normal_status);
                    for k in 0..3 {
                        prop_assert!(x.normal[k].is_finite());
                        if x.normal_status == polyoracle::geometry::NormalStatus::Ok {
                            prop_assert_eq!(x.normal[k].clone(), -y.normal[k].clone());
                        }
                    }
                    let n2: f64 = x.normal.iter().map(|c| c.to_f64() * c.to_f64()).sum();
                    prop_assert!((n2 - 1.0).abs() < 1e-12, "normal not unit: {}", n2);
                }
                (ContactOutcome::Touching { points: x, kind: k1, plane: p1 }, ContactOutcome::Touching { points: y, kind: k2, plane: p2 }) => {
                    prop_assert_eq!(x, y);
                    prop_assert_eq!(k1, k2);
                    prop_assert!(separates(&p1.plane, &a, &b, false), "A-B plane {:?}", p1);
                    prop_assert!(separates(&p2.plane, &b, &a, false), "B-A plane {:?}", p2);
                }
                (ContactOutcome::Separated(p1), ContactOutcome::Separated(p2)) => {
                    // Each order's plane separates in its own orientation (A below, B above).
                    prop_assert!(separates(&p1.plane, &a, &b, true), "A-B plane {:?}", p1);
                    prop_assert!(separates(&p2.plane, &b, &a, true), "B-A plane {:?}", p2);
                }
                (x, y) => prop_assert!(false, "asymmetric: {:?} vs {:?}", x, y),
            }
        }
    }
}

mod broad_phase_properties {
    use super::*;
    use polyoracle::Intersection;
    use polyoracle::geometry::{Aabb, candidate_pairs};

    proptest! {
        #![proptest_config(config(48))]

        /// Sort and sweep never misses a pair of grains with a common point (checked against the
        /// exact intersection of every pair).
        #[test]
        fn no_touching_or_overlapping_pair_is_missed(
            clouds in prop::collection::vec(
                (prop::collection::vec(prop::array::uniform3(0i64..=3), 4..8), prop::array::uniform3(0i64..=9), 1i64..=3),
                2..9,
            )
        ) {
            let grains: Vec<ConvexPolyhedron> = clouds
                .iter()
                .filter_map(|(pts, off, den)| {
                    let pts: Vec<Point> = pts.iter().map(|c| point(&[c[0] + off[0], c[1] + off[1], c[2] + off[2]], *den)).collect();
                    ConvexPolyhedron::from_points(&pts).ok()
                })
                .collect();
            let boxes: Vec<Aabb> = grains.iter().map(Aabb::of).collect();
            let pairs = candidate_pairs(&boxes);
            for i in 0..grains.len() {
                for j in i + 1..grains.len() {
                    if grains[i].intersection(&grains[j]) != Intersection::Empty {
                        prop_assert!(pairs.binary_search(&(i, j)).is_ok(), "missed pair ({}, {})", i, j);
                    }
                }
            }
        }
    }
}
