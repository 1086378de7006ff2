//! Unit tests of the exact contact: classification of cube pairs, a symmetric shell curve.

use super::*;
use rug::Integer;

fn cube(o: [i64; 3], s: i64) -> ConvexPolyhedron {
    let pts: Vec<Point> = (0..8)
        .map(|i| {
            let c = [0, 1, 2].map(|k| Rational::from(o[k] + s * ((i >> k) & 1) as i64));
            Point::from_rationals(&c)
        })
        .collect();
    ConvexPolyhedron::from_points(&pts).unwrap()
}

#[test]
fn classification_of_cube_pairs() {
    let p = Precision(256);
    let a = cube([0, 0, 0], 2);
    // Corner overlap: a unit cube.
    let c = contact(&a, &cube([1, 1, 1], 2), None, p).unwrap();
    let ContactOutcome::Overlap(o) = c.outcome else {
        panic!("expected overlap")
    };
    assert_eq!(o.volume, 1);
    assert_eq!(o.contact_point, [0, 1, 2].map(|_| Rational::from((3, 2))));
    o.intersection.validate().unwrap();
    // Touching along a face, an edge, at a vertex; separated.
    for (off, kind) in [
        ([2, 0, 0], TouchKind::Face),
        ([2, 2, 0], TouchKind::Edge),
        ([2, 2, 2], TouchKind::Vertex),
    ] {
        let c = contact(&a, &cube(off, 2), None, p).unwrap();
        match c.outcome {
            ContactOutcome::Touching { kind: k, .. } => assert_eq!(k, kind),
            other => panic!("{off:?}: {other:?}"),
        }
    }
    let c = contact(&a, &cube([3, 0, 0], 2), None, p).unwrap();
    let ContactOutcome::Separated(sp) = c.outcome else {
        panic!()
    };
    let x2 = Plane::from_integers([1, 0, 0, -2].map(Integer::from)).unwrap();
    let k = a.faces().iter().position(|f| f.plane == x2).unwrap();
    assert_eq!(sp.candidate, Candidate::FaceA(k));
    assert_eq!(c.candidates_tested, k + 1);
    // Invalid hints are input errors.
    let far = cube([3, 0, 0], 2);
    for bad in [
        Candidate::FaceA(99),
        Candidate::Edges {
            a: (1, 0),
            b: (0, 1),
        },
        Candidate::Edges {
            a: (0, 7),
            b: (0, 1),
        },
    ] {
        assert!(matches!(
            contact(&a, &far, Some(bad), p),
            Err(ContactError::InvalidHint(_))
        ));
    }
    // With the hint, it is found first.
    let c = contact(&a, &cube([3, 0, 0], 2), Some(Candidate::FaceA(k)), p).unwrap();
    assert_eq!(c.candidates_tested, 1);
}

#[test]
fn identical_grains_give_a_symmetric_curve() {
    let a = cube([0, 0, 0], 2);
    let c = contact(&a, &a, None, Precision(256)).unwrap();
    let ContactOutcome::Overlap(o) = c.outcome else {
        panic!()
    };
    assert!(o.origins.iter().all(|x| *x == FaceOrigin::AB));
    assert_eq!(o.shell_curve.len(), 12);
    // The cube's edge set is isotropic: no simple smallest eigenvalue, fallback normal.
    assert_eq!(o.normal_status, NormalStatus::RepeatedEigenvalue);
    assert!(o.normal.iter().all(|x| x.is_finite()));
}
