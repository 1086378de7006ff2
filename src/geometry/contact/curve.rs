//! The shell curve's least-squares normal: exact segment lengths, the rigorous enclosure of the
//! length-weighted covariance, the certified correctly rounded eigenvector (or the documented
//! fallback), and the covariance's certified rounding.

use super::{COVARIANCE_LADDER, NORMAL_LADDER, NormalStatus, Overlap};
use crate::exact::interval::Interval;
use crate::exact::{Plane, Point, Precision};
use crate::geometry::normal::{
    Approximation, certify_simple, orient_rounded, rounded_eigenvector, rounded_unit,
};
use crate::geometry::polyhedron::ConvexPolyhedron;
use rug::{Float, Integer, Rational};
use std::cmp::Ordering;

/// The correctly rounded f64 of every entry of the overlap's covariance (a zero as `+0.0`),
/// certified from its rigorous enclosure recomputed at each level of [`COVARIANCE_LADDER`] until
/// both ends of every entry round to the same f64; `None` when some entry is not certified at the
/// last level. An empty shell curve has the zero matrix. (The engine never needs this: it is the
/// golden output of the `contact` op; [`Overlap::covariance`] stays the working-precision
/// midpoint.)
pub fn covariance_rounded(o: &Overlap, prec: Precision) -> Option<[[f64; 3]; 3]> {
    let segments = segments(o.intersection.vertices(), &o.shell_curve);
    if segments.is_empty() {
        return Some([[0.0; 3]; 3]);
    }
    COVARIANCE_LADDER.iter().find_map(|&m| {
        let cov = covariance_enclosure(&segments, &o.length_squared, Precision(prec.bits() * m));
        let mut out = [[0.0; 3]; 3];
        for (row, enclosure) in out.iter_mut().zip(&cov) {
            for (x, e) in row.iter_mut().zip(enclosure) {
                *x = e.round_f64_zero_positive()?;
            }
        }
        Some(out)
    })
}

/// The shell curve's lengths, covariance and normal ([`super::Overlap`] has their definitions).
pub(super) struct ShellNormal {
    /// Exact squared length of each segment.
    pub(super) length_squared: Vec<Rational>,
    /// The covariance (MPFR midpoint of its rigorous enclosure).
    pub(super) covariance: [[Float; 3]; 3],
    /// The unit normal from A towards B, MPFR.
    pub(super) normal: [Float; 3],
    /// The normal in f64.
    pub(super) normal_f64: [f64; 3],
    /// How the normal was obtained.
    pub(super) status: NormalStatus,
}

/// The squared lengths, covariance and least-squares normal of the shell curve `shell_curve`
/// (vertex index pairs of `p` = A ∩ B): the certified correctly rounded eigenvector, oriented from
/// A towards B, or the documented fallback.
pub(super) fn shell_normal(
    a: &ConvexPolyhedron,
    b: &ConvexPolyhedron,
    p: &ConvexPolyhedron,
    shell_curve: &[(usize, usize)],
    prec: Precision,
) -> ShellNormal {
    let v = p.vertices();
    let segments = segments(v, shell_curve);
    let length_squared: Vec<Rational> = segments.iter().map(Segment::length_squared).collect();
    let (ca, cb) = (a.volume_centroid().1, b.volume_centroid().1);
    let towards_b: [Rational; 3] = [0, 1, 2].map(|k| Rational::from(&cb[k] - &ca[k]));
    let zero = || Float::with_val(prec.bits(), 0);
    let dot_towards_b = |n: &[f64; 3]| -> Option<Ordering> {
        let d = (0..3).fold(Rational::new(), |acc, k| {
            acc + Rational::from_f64(n[k]).unwrap_or_default() * &towards_b[k]
        });
        Some(d.cmp0())
    };
    let fallback = |covariance, status| {
        let normal = fallback_normal(&towards_b, a, prec);
        let normal_f64 = normal.clone().map(|x| x.to_f64());
        (covariance, normal, normal_f64, status)
    };
    let (covariance, normal, normal_f64, status) = if segments.is_empty() {
        // No curve, no covariance: zeros, and the fallback normal.
        let z: [[Float; 3]; 3] = std::array::from_fn(|_| std::array::from_fn(|_| zero()));
        fallback(z, NormalStatus::DegenerateCurve)
    } else {
        let cov = covariance_enclosure(&segments, &length_squared, prec);
        let mid: [[Float; 3]; 3] =
            std::array::from_fn(|i| std::array::from_fn(|j| cov[i][j].mid()));
        if curve_is_collinear(shell_curve, v) {
            fallback(mid, NormalStatus::DegenerateCurve)
        } else {
            // The certified correctly rounded normal (src/geometry/normal.rs), escalating the
            // precision of the enclosure up to NORMAL_LADDER levels.
            // A planar curve (every curve vertex on one face plane of P_I, exact test): the
            // eigenvalue 0's eigenvector is the plane's normal (src/geometry/normal.rs).
            let plane = p.faces().iter().map(|f| &f.plane).find(|pl| {
                shell_curve
                    .iter()
                    .all(|&(i, j)| pl.side(&v[i]).is_eq() && pl.side(&v[j]).is_eq())
            });
            let certified = match plane {
                Some(pl) => certify_simple(&cov, prec, Approximation::Jacobi).and_then(|_| {
                    let c = pl.coefficients();
                    let n: [Interval; 3] =
                        std::array::from_fn(|k| Interval::from_integer(&c[k], prec));
                    let rounded = rounded_unit(&n)?;
                    let norm = n[0].square().add(&n[1].square()).add(&n[2].square()).sqrt();
                    let unit = n.map(|x| Float::with_val(prec.bits(), &x.mid() / &norm.mid()));
                    Some((rounded, unit))
                }),
                None => NORMAL_LADDER.iter().find_map(|&m| {
                    let level = Precision(prec.bits() * m);
                    let enclosure = if m == 1 {
                        cov.clone()
                    } else {
                        covariance_enclosure(&segments, &length_squared, level)
                    };
                    rounded_eigenvector(&enclosure, level, Approximation::Jacobi)
                }),
            };
            match certified {
                Some((n, jacobi)) => {
                    let n = orient_rounded(n, dot_towards_b).expect("an exact sign");
                    // The MPFR vector on the rounded vector's side.
                    let side = (0..3).fold(Float::with_val(prec.bits(), 0), |acc, k| {
                        acc + Float::with_val(prec.bits(), &jacobi[k] * n[k])
                    });
                    let jacobi = if side.is_sign_negative() {
                        jacobi.map(|x| -x)
                    } else {
                        jacobi
                    };
                    (mid, jacobi, n, NormalStatus::Ok)
                }
                None => fallback(mid, NormalStatus::RepeatedEigenvalue),
            }
        }
    };
    ShellNormal {
        length_squared,
        covariance,
        normal,
        normal_f64,
        status,
    }
}

/// The segments of `curve` (vertex index pairs of `v`, the vertices of P_I) relative to its first
/// vertex (the covariance is translation invariant; a vertex has a small denominator, unlike the
/// contact point), as integer vectors over integer denominators.
fn segments(v: &[Point], curve: &[(usize, usize)]) -> Vec<Segment> {
    curve
        .iter()
        .map(|&(i, j)| Segment::new(&v[0], &v[i], &v[j]))
        .collect()
}

/// True when the curve is empty or all its segment endpoints lie on one line (exact).
fn curve_is_collinear(curve: &[(usize, usize)], v: &[Point]) -> bool {
    let mut ends: Vec<usize> = curve.iter().flat_map(|&(i, j)| [i, j]).collect();
    ends.sort_unstable();
    ends.dedup();
    if ends.len() < 3 {
        return true;
    }
    let (p, q) = (&v[ends[0]], &v[ends[1]]);
    ends[2..]
        .iter()
        .all(|&r| Plane::through(p, q, &v[r]).is_none())
}

/// A shell-curve segment `a -> b` relative to an origin o, in integers: a = ea / wa, b = eb / wb.
struct Segment {
    ea: [Integer; 3],
    wa: Integer,
    eb: [Integer; 3],
    wb: Integer,
}

impl Segment {
    fn new(o: &Point, p: &Point, q: &Point) -> Segment {
        let rel = |x: &Point| -> ([Integer; 3], Integer) {
            let (hx, ho) = (x.homogeneous(), o.homogeneous());
            let e =
                [0, 1, 2].map(|k| Integer::from(&hx[k] * &ho[3]) - Integer::from(&ho[k] * &hx[3]));
            (e, Integer::from(&hx[3] * &ho[3]))
        };
        let ((ea, wa), (eb, wb)) = (rel(p), rel(q));
        Segment { ea, wa, eb, wb }
    }

    /// |b - a|^2, exact.
    fn length_squared(&self) -> Rational {
        let mut n = Integer::new();
        for k in 0..3 {
            let d = Integer::from(&self.eb[k] * &self.wa) - Integer::from(&self.ea[k] * &self.wb);
            n += Integer::from(&d * &d);
        }
        let w = Integer::from(&self.wa * &self.wb);
        Rational::from((n, w.square()))
    }
}

/// Rigorous enclosure of YADE's length-weighted segment covariance:
/// sum L [(a a^T + b b^T)/3 + (a b^T + b a^T)/6] - (sum L) c c^T, c = sum L (a + b)/2 / sum L.
/// The rational parts are exact integers over integer denominators; each becomes an interval by
/// one directed division; the square roots are directed too.
fn covariance_enclosure(
    segments: &[Segment],
    length_squared: &[Rational],
    prec: Precision,
) -> [[Interval; 3]; 3] {
    let zero = || Interval::from_rational(&Rational::new(), prec);
    let mut sum_l = zero();
    let mut sum_lm: [Interval; 3] = std::array::from_fn(|_| zero());
    let mut sum_lq: [[Interval; 3]; 3] = std::array::from_fn(|_| std::array::from_fn(|_| zero()));
    for (s, l2) in segments.iter().zip(length_squared) {
        let l = Interval::from_rational(l2, prec).sqrt();
        sum_l = sum_l.add(&l);
        let (ea, wa, eb, wb) = (&s.ea, &s.wa, &s.eb, &s.wb);
        let wab = Integer::from(wa * wb);
        let (wa2, wb2) = (Integer::from(wa * wa), Integer::from(wb * wb));
        let m_den = Integer::from(&wab * 2u32);
        let q_den = Integer::from(&wa2 * &wb2) * 6u32;
        for i in 0..3 {
            // m_i = (ea_i wb + eb_i wa) / (2 wa wb)
            let m_num = Integer::from(&ea[i] * wb) + Integer::from(&eb[i] * wa);
            sum_lm[i] = sum_lm[i].add(&l.mul(&Interval::from_ratio(&m_num, &m_den, prec)));
            for j in i..3 {
                // q_ij = [2 (ea_i ea_j wb^2 + eb_i eb_j wa^2) + (ea_i eb_j + eb_i ea_j) wa wb] / (6 wa^2 wb^2)
                let sq =
                    Integer::from(&ea[i] * &ea[j]) * &wb2 + Integer::from(&eb[i] * &eb[j]) * &wa2;
                let mixed =
                    (Integer::from(&ea[i] * &eb[j]) + Integer::from(&eb[i] * &ea[j])) * &wab;
                let q_num = sq * 2u32 + mixed;
                sum_lq[i][j] =
                    sum_lq[i][j].add(&l.mul(&Interval::from_ratio(&q_num, &q_den, prec)));
            }
        }
    }
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let (r, c) = (i.min(j), i.max(j));
            // A non-empty curve has positive length, so the division is defined; an enclosure
            // that cannot exclude 0 (impossible for exact positive lengths) widens to everything.
            match sum_lm[i].mul(&sum_lm[j]).div_positive(&sum_l) {
                Some(cc) => sum_lq[r][c].sub(&cc),
                None => Interval::everything(prec),
            }
        })
    })
}

/// The unit vector along c_B - c_A, or along A's first face normal when the centroids coincide.
fn fallback_normal(towards_b: &[Rational; 3], a: &ConvexPolyhedron, prec: Precision) -> [Float; 3] {
    let dir: [Rational; 3] = if towards_b.iter().any(|x| *x != 0) {
        towards_b.clone()
    } else {
        let c = a.faces()[0].plane.coefficients();
        [0, 1, 2].map(|k| Rational::from(&c[k]))
    };
    let p = prec.bits();
    let norm2 = dir
        .iter()
        .fold(Rational::new(), |acc, x| acc + Rational::from(x * x));
    let norm = Float::with_val(p, &norm2).sqrt();
    dir.map(|x| Float::with_val(p, &x) / &norm)
}
