//! Unit tests of the crushing kernel: analytic loads, certified decisions, planes and pieces.

use super::spectrum::float_to_f64;
use super::*;
use crate::exact::Point;
use crate::geometry::mass::jacobi_mpfr;
use crate::geometry::sturm::Root;
use rug::Integer;
use rug::float::Constant;
use std::cmp::Ordering;

fn q(n: i64, d: i64) -> Rational {
    Rational::from((n, d))
}

fn boxp(a: [i64; 3], b: [i64; 3]) -> ConvexPolyhedron {
    let pts: Vec<Point> = (0..8)
        .map(|i| {
            let c: [Rational; 3] =
                std::array::from_fn(|k| Rational::from(if i >> k & 1 == 1 { b[k] } else { a[k] }));
            Point::from_rationals(&c)
        })
        .collect();
    ConvexPolyhedron::from_points(&pts).unwrap()
}

fn load(p: [Rational; 3], f: [Rational; 3]) -> ContactLoad {
    ContactLoad { point: p, force: f }
}

fn planes_of(s: &SplitAnalysis) -> Vec<Plane> {
    s.cuts.iter().map(|c| c.plane.clone()).collect()
}

fn ints(v: [i64; 3]) -> [Rational; 3] {
    v.map(Rational::from)
}

/// The plane of integer coefficients `c`.
fn pl(c: [i64; 4]) -> Plane {
    Plane::from_integers(c.map(Integer::from)).unwrap()
}

/// Forces -p x at (2, 1, 1) and p x at (0, 1, 1): the cube [0,2]^3 squeezed along x (pulled when
/// p < 0).
fn squeeze_x(p: &Rational) -> [ContactLoad; 2] {
    [
        load(ints([2, 1, 1]), [-p.clone(), q(0, 1), q(0, 1)]),
        load(ints([0, 1, 1]), [p.clone(), q(0, 1), q(0, 1)]),
    ]
}

/// The analysis of `grain` under `loads` by `criterion` with `strength` (default gap and
/// precision).
fn split_by(
    grain: &ConvexPolyhedron,
    loads: &[ContactLoad],
    criterion: Criterion,
    strength: Strength,
) -> SplitAnalysis {
    split(
        grain,
        loads,
        &Splitting::new(criterion, strength),
        Precision::default(),
    )
    .unwrap()
}

/// The size-independent strength f0 (r0 = 1, alpha = 0).
fn exact_strength(f0: i64) -> Strength {
    Strength {
        f0: Rational::from(f0),
        r0: Rational::from(1),
        alpha: Rational::from(0),
    }
}

/// Exact volume and first moment of the pieces equal the parent's.
fn assert_additive(parent: &ConvexPolyhedron, pieces: &[Option<ConvexPolyhedron>]) {
    let (v, c) = parent.volume_centroid();
    let mut vs = Rational::new();
    let mut ms: [Rational; 3] = Default::default();
    for p in pieces.iter().flatten() {
        p.validate().unwrap();
        let (pv, pc) = p.volume_centroid();
        for k in 0..3 {
            ms[k] += Rational::from(&pv * &pc[k]);
        }
        vs += pv;
    }
    assert_eq!(vs, v);
    for k in 0..3 {
        assert_eq!(ms[k], Rational::from(&v * &c[k]));
    }
}

#[test]
fn uniaxial_compression_of_a_cube() {
    // Cube [0,2]^3 (V = 8, A = 4) squeezed along x by P at the face centres:
    // sigma = diag(-P/4, 0, 0), sigma_I = sigma_II = 0, sigma_III = -P/4, sigma_e = P/8.
    let cube = boxp([0, 0, 0], [2, 2, 2]);
    let loads = squeeze_x(&Rational::from(1_000_000));
    let strength = exact_strength(100_000);
    let s = split_by(&cube, &loads, Criterion::Paper, strength.clone());
    assert_eq!(s.stress[0][0], Rational::from(-250_000));
    assert_eq!(s.principal.values, [0.0, 0.0, -250_000.0]);
    assert_eq!(s.principal.repeated, Repeated::FirstSecond);
    assert_eq!(s.sigma_e.exact, Some(Rational::from(125_000)));
    assert!(s.sigma_e.correctly_rounded && s.f_t.as_ref().unwrap().correctly_rounded);
    assert_eq!(s.decision, Decision::Split);
    // e_III = x; the axis of the pair: the projection of y (smallest |u_k|, first).
    assert_eq!(
        s.principal.directions,
        [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]
    );
    assert_eq!(planes_of(&s), [pl([1, 1, 0, -2]), pl([-1, 1, 0, 0])]);
    let pieces = s.pieces.unwrap();
    assert!(
        pieces
            .iter()
            .all(|p| p.as_ref().unwrap().volume_centroid().0 == 2)
    );
    assert_additive(&cube, &pieces);
    // von Mises of a uniaxial stress is its magnitude.
    let vm = split_by(&cube, &loads, Criterion::YadeVonMises, strength.clone());
    assert_eq!(vm.sigma_e.exact, Some(Rational::from(250_000)));
    // At the threshold exactly (f0 = sigma_e, alpha = 0): not strictly above.
    let tie = Strength {
        f0: Rational::from(125_000),
        ..strength.clone()
    };
    let t = split_by(&cube, &loads, Criterion::Paper, tie);
    assert_eq!(t.decision, Decision::Intact);
    assert!(t.pieces.is_none());
}

#[test]
fn just_below_and_above_the_size_dependent_strength() {
    // Box 3 x 2 x 1 compressed along z on its 3 x 2 faces: sigma_e = P / 12. With the default
    // strength, f_t = 5e8 * 1e-3 / (18 / (4 pi))^(1/3); P = 12 f_t (1 -+ 1e-12).
    let b = boxp([0, 0, 0], [3, 2, 1]);
    let r_eq = (18.0 / (4.0 * std::f64::consts::PI)).cbrt();
    let f_t = 5e8 * 1e-3 / r_eq;
    for (factor, want) in [
        (1.0 - 1e-12, Decision::Intact),
        (1.0 + 1e-12, Decision::Split),
    ] {
        let p = Rational::from_f64(12.0 * f_t * factor).unwrap();
        let loads = [
            load([q(3, 2), q(1, 1), q(1, 1)], [q(0, 1), q(0, 1), -p.clone()]),
            load([q(3, 2), q(1, 1), q(0, 1)], [q(0, 1), q(0, 1), p]),
        ];
        let s = split_by(&b, &loads, Criterion::Paper, Strength::default());
        assert_eq!(s.decision, want, "factor {factor}");
        assert!(
            s.f_t.as_ref().unwrap().correctly_rounded && s.f_t.as_ref().unwrap().exact.is_none()
        );
        assert!((s.f_t.as_ref().unwrap().f64 - f_t).abs() < 1e-9 * f_t);
    }
}

#[test]
fn hydrostatic_load_uses_the_coordinate_axes() {
    let cube = boxp([0, 0, 0], [1, 1, 1]);
    let h = q(1, 2);
    let mut loads = Vec::new();
    for k in 0..3 {
        for (side, sign) in [(0, 1), (1, -1)] {
            let mut pt = [h.clone(), h.clone(), h.clone()];
            pt[k] = Rational::from(side);
            let mut f = ints([0, 0, 0]);
            f[k] = Rational::from(-sign * 3); // outward: tension
            loads.push(load(pt, f));
        }
    }
    let s = split_by(&cube, &loads, Criterion::Paper, Strength::default());
    assert_eq!(s.principal.values, [3.0, 3.0, 3.0]);
    assert_eq!(s.principal.repeated, Repeated::All);
    assert_eq!(planes_of(&s), [pl([1, 0, 1, -1]), pl([1, 0, -1, 0])]);
    assert_eq!(s.decision, Decision::Intact);
}

#[test]
fn signed_irrational_eigenvalues_are_correctly_rounded() {
    let m = [
        [q(-2, 1), q(1, 1), q(0, 1)],
        [q(1, 1), q(-3, 1), q(1, 7)],
        [q(0, 1), q(1, 7), q(5, 3)],
    ];
    let p = principal_stresses(&m, Precision(256)).unwrap();
    let (vals, _) = jacobi_mpfr(&m, Precision(1024));
    let mut approx: Vec<f64> = vals.iter().map(float_to_f64).collect();
    approx.sort_by(|a, b| b.partial_cmp(a).unwrap());
    assert_eq!(p.values.to_vec(), approx);
    assert!(p.values[2] < 0.0 && p.values[0] > 0.0);
    assert_eq!(p.repeated, Repeated::None);
    // Distinct rational eigenvalues are found exactly.
    let d = [
        [q(-3, 1), q(0, 1), q(0, 1)],
        [q(0, 1), q(1, 3), q(0, 1)],
        [q(0, 1), q(0, 1), q(-7, 10)],
    ];
    let s = Spectrum::of(&d).unwrap();
    assert!(
        matches!(&s.roots[0], Root::Exact(x) if *x == -3)
            && matches!(&s.roots[1], Root::Exact(x) if *x == q(-7, 10))
            && matches!(&s.roots[2], Root::Exact(x) if *x == q(1, 3))
    );
    // Two irrational eigenvalues 1 + e -+ sqrt(2) e, e = 2^-70, in one f64 rounding interval.
    let e = Rational::from((1, Integer::from(1) << 70u32));
    let close = [
        [q(1, 1), e.clone(), q(0, 1)],
        [e.clone(), Rational::from(&e * 2u32) + 1u32, q(0, 1)],
        [q(0, 1), q(0, 1), q(-5, 1)],
    ];
    let p = principal_stresses(&close, Precision(256)).unwrap();
    assert_eq!(p.values, [1.0, 1.0, -5.0]);
    assert_eq!(p.repeated, Repeated::None);
}

#[test]
fn planes_are_perpendicular_and_contain_the_rounded_centroid() {
    // A random-looking tetrahedron-ish hull and skewed loads.
    let pts: Vec<Point> = [
        [0, 0, 0],
        [7, 1, 2],
        [1, 5, -1],
        [2, 1, 6],
        [3, 4, 4],
        [-1, 2, 3],
    ]
    .iter()
    .map(|c| Point::from_rationals(&ints(*c)))
    .collect();
    let g = ConvexPolyhedron::from_points(&pts).unwrap();
    let loads = [
        load(ints([7, 1, 2]), [q(-3, 1), q(1, 2), q(-1, 3)]),
        load(ints([1, 5, -1]), [q(1, 1), q(-4, 1), q(2, 1)]),
        load(ints([2, 1, 6]), [q(-1, 5), q(1, 1), q(-6, 1)]),
    ];
    let weak = Strength {
        f0: q(1, 1000),
        ..Strength::default()
    };
    let s = split_by(&g, &loads, Criterion::Paper, weak);
    assert_eq!(s.decision, Decision::Split);
    let c = Point::from_rationals(
        &s.centroid
            .clone()
            .map(|x| Rational::from_f64(rational_to_f64(&x)).unwrap()),
    );
    let n: Vec<[f64; 3]> = s
        .cuts
        .iter()
        .map(|cut| &cut.plane)
        .map(|p| {
            assert_eq!(
                p.side(&c),
                Ordering::Equal,
                "plane misses the rounded centroid"
            );
            let k = p.coefficients();
            [0, 1, 2].map(|i| k[i].to_f64())
        })
        .collect();
    let dot: f64 = (0..3).map(|i| n[0][i] * n[1][i]).sum();
    let len = |v: &[f64; 3]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!(dot.abs() <= 1e-14 * len(&n[0]) * len(&n[1]), "cos = {dot}");
    // Each normal is at 45 degrees to e_I and e_III and perpendicular to e_II.
    let e = s.principal.directions;
    for v in &n {
        let cos = |a: &[f64; 3]| (0..3).map(|i| a[i] * v[i]).sum::<f64>() / len(v);
        assert!((cos(&e[0]).abs() - 0.5f64.sqrt()).abs() < 1e-14);
        assert!((cos(&e[2]).abs() - 0.5f64.sqrt()).abs() < 1e-14);
        assert!(cos(&e[1]).abs() < 1e-14);
    }
    assert_additive(&g, s.pieces.as_ref().unwrap());
    assert!(s.pieces.unwrap().iter().all(Option::is_some));
}

#[test]
fn a_load_at_the_threshold_to_20000_bits_is_undecided_not_guessed() {
    // Unit cube squeezed along x: sigma_e = P / 2 exactly; P = 2 f_t rounded at 20000 bits
    // differs from 2 f_t by about 2^-20000 relative, beyond the 16384-bit enclosures.
    let cube = boxp([0, 0, 0], [1, 1, 1]);
    let bits = 20000;
    let pi = Float::with_val(bits, Constant::Pi);
    let r_eq = (Float::with_val(bits, 3u32) / (pi * 4u32)).cbrt();
    let f_t = Float::with_val(bits, 500_000u32) / r_eq;
    let p = (f_t * 2u32).to_rational().unwrap();
    let loads = [
        load(ints([1, 0, 0]), [-p.clone(), q(0, 1), q(0, 1)]),
        load(ints([0, 0, 0]), [p, q(0, 1), q(0, 1)]),
    ];
    let s = split_by(&cube, &loads, Criterion::Paper, Strength::default());
    assert_eq!(s.decision, Decision::Undecided);
    assert!(s.pieces.is_none());
    assert!(s.sigma_e.correctly_rounded && s.f_t.as_ref().unwrap().correctly_rounded);
    assert_eq!(s.sigma_e.f64, s.f_t.as_ref().unwrap().f64);
}

#[test]
fn pieces_of_a_plane_missing_the_grain_are_null() {
    let cube = boxp([0, 0, 0], [1, 1, 1]);
    let p = quarter(&cube, &[pl([1, 0, 0, -5]), pl([0, 1, 0, -1])]);
    assert_eq!(p[0].as_ref(), Some(&cube)); // below both (the second on a face plane)
    assert!(p[1].is_none() && p[2].is_none() && p[3].is_none());
    let p = quarter(&cube, &[pl([2, 0, 0, -1]), pl([0, 2, 0, -1])]);
    assert_additive(&cube, &p);
    assert!(
        p.iter()
            .all(|x| x.as_ref().unwrap().volume_centroid().0 == q(1, 4))
    );
}

#[test]
fn axisymmetric_load_off_the_axes_is_deterministic() {
    // sigma = R diag(-1, -1, -4) R^T for a rational rotation: the pair's axis is chosen.
    let r = crate::exact::Rotation::from_integer_quaternion([1, 2, 3, 4].map(Integer::from))
        .unwrap()
        .matrix();
    let d = [q(-1, 1), q(-1, 1), q(-4, 1)];
    let sigma: [[Rational; 3]; 3] = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            (0..3)
                .map(|k| Rational::from(&r[i][k] * &r[j][k]) * &d[k])
                .sum()
        })
    });
    let p = principal_stresses(&sigma, Precision(256)).unwrap();
    assert_eq!(p.values, [-1.0, -1.0, -4.0]);
    assert_eq!(p.repeated, Repeated::FirstSecond);
    // e_III is the third column of R (up to sign), exactly normalised then rounded.
    let col: [f64; 3] = [0, 1, 2].map(|i| rational_to_f64(&r[i][2]));
    let sgn = if col.iter().find(|x| **x != 0.0).unwrap() < &0.0 {
        -1.0
    } else {
        1.0
    };
    assert_eq!(p.directions[2], col.map(|x| x * sgn));
    for a in 0..3 {
        for b in 0..a {
            let dot: f64 = (0..3)
                .map(|i| p.directions[a][i] * p.directions[b][i])
                .sum();
            assert!(dot.abs() < 1e-15);
        }
    }
}

fn slab(p: &ConvexPolyhedron, c: &Cut) -> Option<ConvexPolyhedron> {
    p.clip(&c.below).1.and_then(|q| q.clip(&c.above).0)
}

fn volume(p: &Option<ConvexPolyhedron>) -> Rational {
    p.as_ref()
        .map_or(Rational::new(), |p| p.volume_centroid().0)
}

#[test]
fn tau_max_shear_test_cuts_once_along_e_i_plus_e_iii() {
    // Cube [0,2]^3 squeezed along x: sigma_I = sigma_II = 0, sigma_III = -P/4, tau = P/8.
    let cube = boxp([0, 0, 0], [2, 2, 2]);
    let loads = squeeze_x(&Rational::from(1_000_000));
    let mut s = Splitting::new(Criterion::TauMax, exact_strength(1_000_000));
    assert_eq!(s.gap, yade_gap());
    s.gap = Rational::new();
    // tau = 125000 = f_tau exactly: not strictly above; the normal test (250000 against
    // 1e6) holds too: intact, no cut.
    s.shear_strength = Some(exact_strength(125_000));
    let a = split(&cube, &loads, &s, Precision::default()).unwrap();
    assert_eq!(a.decision, Decision::Intact);
    assert_eq!(a.sigma_e.exact, Some(Rational::from(125_000)));
    assert_eq!(
        a.normal.as_ref().unwrap().sigma_n.exact,
        Some(Rational::from(250_000))
    );
    assert!(a.cuts.is_empty() && a.pieces.is_none() && a.mode.is_none());
    // Just below tau: a shear split, one plane x + y - 2 = 0 (e_I = y, e_III = x).
    s.shear_strength = Some(exact_strength(124_999));
    let a = split(&cube, &loads, &s, Precision::default()).unwrap();
    assert_eq!((a.decision, a.mode), (Decision::Split, Some(Mode::Shear)));
    assert_eq!(planes_of(&a), [pl([1, 1, 0, -2])]);
    let pieces = a.pieces.unwrap();
    assert_eq!(pieces.len(), 2);
    assert!(pieces.iter().all(|p| volume(p) == 4));
    assert_additive(&cube, &pieces);
    // With YADE's gap: the below piece is x + y <= 2 - h, h = (gap/2) |n|~, |n|~ the f64 of
    // sqrt 2: a prism of volume (2 - h)^2; the pieces and the slab partition the cube.
    s.gap = yade_gap();
    let a = split(&cube, &loads, &s, Precision::default()).unwrap();
    let h = Rational::from(&s.gap / 2u32) * Rational::from_f64(2f64.sqrt()).unwrap();
    let pieces = a.pieces.unwrap();
    let two_minus_h = Rational::from(2) - &h;
    assert_eq!(
        volume(&pieces[0]),
        Rational::from(&two_minus_h * &two_minus_h)
    );
    assert_eq!(volume(&pieces[1]), volume(&pieces[0]));
    let removed = volume(&slab(&cube, &a.cuts[0]));
    assert_eq!(volume(&pieces[0]) + volume(&pieces[1]) + removed, 8);
    assert_eq!(
        a.cuts[0].below,
        Plane::from_rationals(&[q(1, 1), q(1, 1), q(0, 1), Rational::from(&h - 2u32)]).unwrap()
    );
}

#[test]
fn tau_max_normal_test_cuts_across_the_largest_magnitude() {
    let cube = boxp([0, 0, 0], [2, 2, 2]);
    let p = Rational::from(1_000_000);
    let squeeze = squeeze_x(&p);
    let pull = squeeze_x(&-p.clone());
    let weak = exact_strength(1);
    let mut s = Splitting::new(Criterion::TauMax, weak);
    s.gap = Rational::new();
    // Compression: |sigma_III| = P/4 is the largest: the plane normal to e_III = x.
    let a = split(&cube, &squeeze, &s, Precision::default()).unwrap();
    assert_eq!((a.decision, a.mode), (Decision::Split, Some(Mode::Normal)));
    assert_eq!(planes_of(&a), [pl([1, 0, 0, -1])]);
    assert!(a.f_t.is_none());
    assert_eq!(
        a.normal.unwrap().sigma_n.exact,
        Some(Rational::from(250_000))
    );
    // Tension: sigma_I = P/4 along x is the largest; e_I = x again.
    let a = split(&cube, &pull, &s, Precision::default()).unwrap();
    assert_eq!(planes_of(&a), [pl([1, 0, 0, -1])]);
    assert_eq!(a.principal.values, [250_000.0, 0.0, 0.0]);
    // A tie |sigma_I| = |sigma_III| (pull along y, squeeze along x): e_III = x is chosen.
    let mut both = squeeze.to_vec();
    both.push(load(ints([1, 2, 1]), [q(0, 1), p.clone(), q(0, 1)]));
    both.push(load(ints([1, 0, 1]), [q(0, 1), -p.clone(), q(0, 1)]));
    let a = split(&cube, &both, &s, Precision::default()).unwrap();
    assert_eq!(a.principal.values, [250_000.0, 0.0, -250_000.0]);
    assert_eq!(planes_of(&a), [pl([1, 0, 0, -1])]);
    let pieces = a.pieces.unwrap();
    assert_additive(&cube, &pieces);
    // The engine's check: the same plane, twice in `planes` for `quarter`.
    let (v, c) = cube.volume_centroid();
    let ch = check_with(&v, &c, &both, &s, Precision::default()).unwrap();
    assert_eq!(ch.decision, Decision::Split);
    assert_eq!(ch.cuts.len(), 1);
    assert_eq!(ch.planes, [pl([1, 0, 0, -1]), pl([1, 0, 0, -1])]);
    assert_eq!(ch.sigma_e.exact, Some(Rational::from(250_000)));
    let four = quarter(&cube, &ch.planes);
    assert!(four[1].is_none() && four[2].is_none());
    assert_eq!([volume(&four[0]), volume(&four[3])], [4, 4]);
    assert_eq!(
        super::pieces(&cube, &ch.cuts),
        vec![four[0].clone(), four[3].clone()]
    );
}

#[test]
fn yade_von_mises_leaves_its_gap_and_the_slabs_make_up_the_rest() {
    // The 3 x 2 x 1 box squeezed along z; von Mises with YADE's default gap.
    let b = boxp([0, 0, 0], [3, 2, 1]);
    let p = Rational::from(100_000_000);
    let loads = [
        load([q(3, 2), q(1, 1), q(1, 1)], [q(0, 1), q(0, 1), -p.clone()]),
        load([q(3, 2), q(1, 1), q(0, 1)], [q(0, 1), q(0, 1), p]),
    ];
    let s = Splitting::new(Criterion::YadeVonMises, Strength::default());
    assert_eq!(s.gap, Rational::from((1, 50_000_000)));
    let a = split(&b, &loads, &s, Precision::default()).unwrap();
    assert_eq!(a.decision, Decision::Split);
    let pieces = a.pieces.unwrap();
    assert_eq!(pieces.len(), 4);
    let (c1, c2) = (&a.cuts[0], &a.cuts[1]);
    for c in [c1, c2] {
        assert_ne!(c.below, c.above);
        // Each bounding plane is parallel to the cut and gap/2 (1 +- 2^-53) from it.
        let k = |p: &Plane| p.coefficients().clone().map(Rational::from);
        let (kp, kb, ka) = (k(&c.plane), k(&c.below), k(&c.above));
        let scale_b = Rational::from(&kb[0] / &kp[0]);
        let scale_a = Rational::from(&ka[0] / &kp[0]);
        let nn: Rational = (0..3).map(|i| Rational::from(&kp[i] * &kp[i])).sum();
        for (kx, sx, sign) in [(&kb, &scale_b, 1), (&ka, &scale_a, -1)] {
            assert!(*sx > 0);
            for i in 0..3 {
                assert_eq!(Rational::from(&kx[i] / sx), kp[i]);
            }
            let off = (Rational::from(&kx[3] / sx) - &kp[3]) * sign;
            let dist2 = Rational::from(&off * &off) / &nn;
            let half = Rational::from(&s.gap / 2u32);
            let want = Rational::from(&half * &half);
            let tol = Rational::from((1, Integer::from(1) << 51u32));
            assert!(off > 0);
            assert!(Rational::from(&dist2 - &want).abs() <= want * tol);
        }
    }
    // Parent = pieces + slab 1 + slab 2 - their crossing (inclusion-exclusion), exactly.
    let (v, _) = b.volume_centroid();
    let s1 = slab(&b, c1);
    let s12 = s1.as_ref().and_then(|x| slab(x, c2));
    let sum: Rational = pieces.iter().map(volume).sum();
    assert_eq!(sum + volume(&s1) + volume(&slab(&b, c2)) - volume(&s12), v);
    // The same planes without the gap: the pieces add up to the parent.
    let mut no_gap = s.clone();
    no_gap.gap = Rational::new();
    let z = split(&b, &loads, &no_gap, Precision::default()).unwrap();
    assert_eq!(
        planes_of(&z),
        planes_of(&split(&b, &loads, &s, Precision::default()).unwrap())
    );
    assert_additive(&b, &z.pieces.unwrap());
}
