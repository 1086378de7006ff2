//! Property tests of the exact kernel's algebraic invariants (proptest). Every output is also
//! checked with `validate()`. Failures found are frozen as named tests at the end.

#![allow(clippy::needless_range_loop)] // parallel x, y, z arrays read better indexed

use polyoracle::ConvexPolyhedron;
use polyoracle::exact::{Plane, Point};
use proptest::prelude::*;
use rug::{Integer, Rational};

fn point(c: &[i64; 3], den: i64) -> Point {
    Point::from_rationals(&c.map(|x| Rational::from((x, den))))
}

/// Points on a small integer grid (so coplanar and collinear subsets are frequent) over a
/// denominator, sometimes with large offsets.
fn cloud() -> impl Strategy<Value = Vec<Point>> {
    (
        prop::collection::vec(prop::array::uniform3(-6i64..=6), 4..40),
        1i64..=7,
    )
        .prop_map(|(v, den)| v.iter().map(|c| point(c, den)).collect())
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
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn clip_pieces_sum_to_the_whole(pts in cloud(), plane in plane_strategy()) {
        let Ok(hull) = ConvexPolyhedron::from_points(&pts) else { return Ok(()) };
        hull.validate().unwrap();
        check_clip(&hull, &plane);
    }

    #[test]
    fn hull_is_invariant_under_permutation_and_translation(
        pts in cloud(),
        seed in any::<u64>(),
        t in prop::array::uniform3((-1000i64..1000, 1i64..50)),
    ) {
        let Ok(hull) = ConvexPolyhedron::from_points(&pts) else { return Ok(()) };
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
        let Ok(hull) = ConvexPolyhedron::from_points(&pts) else { return Ok(()) };
        let Some(r) = polyoracle::exact::Rotation::from_f64_quaternion(q) else { return Ok(()) };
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
        let Ok(hull) = ConvexPolyhedron::from_points(&pts) else { return Ok(()) };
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
    use polyoracle::geometry::contact::{ContactOutcome, contact, find_separating_plane};

    fn grain_pair() -> impl Strategy<Value = (Vec<Point>, Vec<Point>)> {
        (
            prop::collection::vec(prop::array::uniform3(0i64..=4), 4..14),
            prop::collection::vec(prop::array::uniform3(0i64..=4), 4..14),
            prop::array::uniform3(-4i64..=4),
        )
            .prop_map(|(a, b, off)| {
                let a = a.iter().map(|c| point(c, 1)).collect();
                let b = b
                    .iter()
                    .map(|c| point(&[c[0] + off[0], c[1] + off[1], c[2] + off[2]], 1))
                    .collect();
                (a, b)
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 160, ..ProptestConfig::default() })]

        /// The paper's search finds a (weakly) separating plane exactly when the exact
        /// intersection has no volume; a strict one exactly when it is empty.
        #[test]
        fn a_plane_is_found_exactly_when_not_overlapping((pa, pb) in grain_pair()) {
            let (Ok(a), Ok(b)) = (ConvexPolyhedron::from_points(&pa), ConvexPolyhedron::from_points(&pb)) else {
                return Ok(());
            };
            let (found, _) = find_separating_plane(&a, &b, None);
            match a.intersection(&b) {
                Intersection::Solid(p) => { p.validate().unwrap(); prop_assert!(found.is_none()); }
                Intersection::Flat(_) => prop_assert!(matches!(found, Some((_, false)))),
                Intersection::Empty => prop_assert!(matches!(found, Some((_, true)))),
            }
            prop_assert_eq!(a.intersection(&b), b.intersection(&a));
        }

        /// Swapping A and B keeps the classification, the intersection and the contact point, and
        /// flips the normal.
        #[test]
        fn contact_is_symmetric((pa, pb) in grain_pair()) {
            let (Ok(a), Ok(b)) = (ConvexPolyhedron::from_points(&pa), ConvexPolyhedron::from_points(&pb)) else {
                return Ok(());
            };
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
                        if x.normal_status == polyoracle::geometry::contact::NormalStatus::Ok {
                            prop_assert_eq!(x.normal[k].clone(), -y.normal[k].clone());
                        }
                    }
                    let n2: f64 = x.normal.iter().map(|c| c.to_f64() * c.to_f64()).sum();
                    prop_assert!((n2 - 1.0).abs() < 1e-12, "normal not unit: {}", n2);
                }
                (ContactOutcome::Touching { points: x, kind: k1, .. }, ContactOutcome::Touching { points: y, kind: k2, .. }) => {
                    prop_assert_eq!(x, y);
                    prop_assert_eq!(k1, k2);
                }
                (ContactOutcome::Separated(_), ContactOutcome::Separated(_)) => {}
                (x, y) => prop_assert!(false, "asymmetric: {:?} vs {:?}", x, y),
            }
        }
    }
}

mod broad_phase_properties {
    use super::*;
    use polyoracle::Intersection;
    use polyoracle::geometry::broad_phase::{Aabb, candidate_pairs};

    proptest! {
        #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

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
