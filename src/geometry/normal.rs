//! The contact normal as a certified, correctly rounded f64 unit vector.
//!
//! **The defined quantity.** The contact normal is the unit eigenvector u of the smallest
//! eigenvalue of the shell curve's exact length-weighted covariance C (its entries involve the
//! square roots of the segments' exact squared lengths, so C is irrational), rounded component by
//! component to the nearest f64 (ties to even; a component that rounds to zero is written `+0.0`),
//! then oriented from A towards B: the non-zero components of the rounded vector n are negated
//! when `n . (c_B - c_A) < 0` exactly (c the exact centroids of the grains), and when that
//! product is exactly zero, when its first non-zero component is negative; zero components stay
//! `+0.0`. Rounding commutes with negation and zeros keep their sign, so this is well defined
//! although u is only defined up to its sign (an IEEE negation of the zeros would make their sign
//! depend on which of +-u was rounded).
//!
//! **How it is certified** ([`rounded_eigenvector`]). From a rigorous interval enclosure of C at a
//! precision p (every matrix in it is a candidate for the exact C):
//! 1. Jacobi (MPFR at p) on the midpoint gives approximate eigenvalues and an eigenvector v;
//! 2. with t between the two smallest approximate eigenvalues, `det(t I - C) > 0` and
//!    `trace(C) > 3 t` over the whole enclosure prove lambda_1 < t < lambda_2 <= lambda_3 for the
//!    exact C (exactly one eigenvalue below t, so the smallest is simple);
//! 3. for the residual r = C v - mu v (mu the approximate smallest eigenvalue, bounded over the
//!    enclosure), writing v = alpha u + w with w orthogonal to u, `|r| >= |w| (t - mu)`, so the
//!    angle theta between v and the line of u has `sin theta <= |r| / ((t - mu) |v|)`, and the unit
//!    eigenvector on v's side is within `2 sin(theta / 2) <= sqrt(2) sin theta` of v / |v|;
//! 4. each component's enclosure is widened by that bound; when both ends of every component round
//!    to the same f64, that f64 is the correctly rounded component of u (rounding is monotone).
//!
//! A planar shell curve (every curve vertex on one face plane, known from the combinatorics) has
//! the smallest eigenvalue exactly 0 with the plane's normal as eigenvector: once step 2 proves
//! it simple, the normal is the plane's unit normal, rounded ([`rounded_unit`]; its zero
//! components are exact, which no enclosure of an eigenvector could prove at a bounded precision).
//!
//! Anything not proved returns `None`; callers escalate the precision and, at their last level,
//! report the normal as not certified (the documented fallback normal). No tolerance is involved.

use super::mass::{columns_by_value, jacobi_mpfr_floats};
use crate::exact::Precision;
use crate::exact::interval::Interval;
use rug::Float;
use rug::float::Round;
use std::cmp::Ordering;

/// Steps 1 and 2 of the module documentation: Jacobi on the midpoint of the symmetric
/// enclosure `cov`, and the proof that the smallest eigenvalue of every matrix in it is simple
/// (below t, the others above). Returns (l1, t, v): the approximate smallest eigenvalue, the
/// separating value and the Jacobi eigenvector; `None` when not proved at this precision.
pub fn certify_simple(
    cov: &[[Interval; 3]; 3],
    prec: Precision,
    approx: Approximation,
) -> Option<(Float, Float, [Float; 3])> {
    let p = prec.bits();
    let mid: [[Float; 3]; 3] = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let (r, c) = (i.min(j), i.max(j));
            cov[r][c].mid()
        })
    });
    let (l1, l2, v) = match approx {
        Approximation::Jacobi => jacobi_smallest(mid, prec)?,
        Approximation::Refined => {
            refined_smallest(&mid, prec).or_else(|| jacobi_smallest(mid, prec))?
        }
    };
    let (l1, l2) = (&l1, &l2);
    let t = Float::with_val(p, l1 + l2) / 2u32;
    let sym = |i: usize, j: usize| &cov[i.min(j)][i.max(j)];
    let ti = Interval::point(&t);
    let m: [[Interval; 3]; 3] = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            if i == j {
                ti.sub(sym(i, j))
            } else {
                sym(i, j).neg()
            }
        })
    });
    let det = m[0][0]
        .mul(&m[1][1].mul(&m[2][2]).sub(&m[1][2].mul(&m[2][1])))
        .sub(&m[0][1].mul(&m[1][0].mul(&m[2][2]).sub(&m[1][2].mul(&m[2][0]))))
        .add(&m[0][2].mul(&m[1][0].mul(&m[2][1]).sub(&m[1][1].mul(&m[2][0]))));
    let trace = sym(0, 0).add(sym(1, 1)).add(sym(2, 2));
    let three_t = Interval::point(&Float::with_val(p, &t * 3u32));
    if !det.is_positive() || !trace.sub(&three_t).is_positive() {
        return None;
    }
    Some((l1.clone(), t, v))
}

/// How step 1 approximates the smallest eigenpair (the certificate does not depend on it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Approximation {
    /// MPFR Jacobi on the midpoint (the exact path: its eigenvector is the MPFR normal written
    /// to result files).
    Jacobi,
    /// An f64 eigen-decomposition of the scaled midpoint refined by two Rayleigh-quotient steps
    /// in MPFR (each: the Rayleigh quotient mu, then the largest cross product of two rows of
    /// M - mu I); Jacobi where the f64 step fails.
    Refined,
}

/// (l1, l2, v) from Jacobi: the two smallest approximate eigenvalues and l1's eigenvector.
fn jacobi_smallest(mid: [[Float; 3]; 3], prec: Precision) -> Option<(Float, Float, [Float; 3])> {
    let (vals, vecs) = jacobi_mpfr_floats(mid, prec);
    let order = columns_by_value(&vals, false);
    let (l1, l2) = (&vals[order[0]], &vals[order[1]]);
    if l1 >= l2 {
        return None;
    }
    let k = order[0];
    Some((
        l1.clone(),
        l2.clone(),
        [0, 1, 2].map(|r| vecs[r][k].clone()),
    ))
}

/// [`Approximation::Refined`].
fn refined_smallest(mid: &[[Float; 3]; 3], prec: Precision) -> Option<(Float, Float, [Float; 3])> {
    let p = prec.bits();
    // Scale by a power of two (exact) so that the f64 copy neither overflows nor underflows.
    let e = mid.iter().flatten().filter_map(|x| x.get_exp()).max()?;
    let scaled: [[Float; 3]; 3] =
        std::array::from_fn(|i| std::array::from_fn(|j| Float::with_val(p, &mid[i][j] >> e)));
    let m = nalgebra::Matrix3::from_fn(|i, j| scaled[i][j].to_f64());
    let eig = nalgebra::SymmetricEigen::new(m);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&x, &y| {
        eig.eigenvalues[x]
            .partial_cmp(&eig.eigenvalues[y])
            .unwrap_or(Ordering::Equal)
    });
    let l2 = eig.eigenvalues[order[1]];
    if eig.eigenvalues[order[0]].partial_cmp(&l2) != Some(Ordering::Less) {
        return None;
    }
    let col = eig.eigenvectors.column(order[0]);
    let mut v: [Float; 3] = [0, 1, 2].map(|k| Float::with_val(p, col[k]));
    let dot = |a: &[Float; 3], b: &[Float; 3]| {
        (0..3).fold(Float::with_val(p, 0), |acc, k| {
            acc + Float::with_val(p, &a[k] * &b[k])
        })
    };
    let apply =
        |v: &[Float; 3]| -> [Float; 3] { std::array::from_fn(|i| dot(&scaled[i].clone(), v)) };
    for _ in 0..2 {
        let mu = dot(&v, &apply(&v)) / dot(&v, &v);
        let rows: [[Float; 3]; 3] = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                if i == j {
                    Float::with_val(p, &scaled[i][j] - &mu)
                } else {
                    scaled[i][j].clone()
                }
            })
        });
        let cross = |a: &[Float; 3], b: &[Float; 3]| -> [Float; 3] {
            [
                Float::with_val(p, &a[1] * &b[2]) - Float::with_val(p, &a[2] * &b[1]),
                Float::with_val(p, &a[2] * &b[0]) - Float::with_val(p, &a[0] * &b[2]),
                Float::with_val(p, &a[0] * &b[1]) - Float::with_val(p, &a[1] * &b[0]),
            ]
        };
        let best = [(0, 1), (0, 2), (1, 2)]
            .iter()
            .map(|&(i, j)| cross(&rows[i], &rows[j]))
            .max_by(|x, y| dot(x, x).partial_cmp(&dot(y, y)).unwrap_or(Ordering::Equal))?;
        let n = dot(&best, &best).sqrt();
        if !n.is_normal() {
            return None;
        }
        v = best.map(|x| x / &n);
    }
    let mu = dot(&v, &apply(&v)) / dot(&v, &v);
    Some((mu << e, Float::with_val(p, l2) << e, v))
}

/// The certified correctly rounded unit eigenvector of the smallest eigenvalue of every matrix
/// in the symmetric enclosure `cov` (precision `prec`), up to its sign, with the MPFR Jacobi
/// eigenvector it was certified from (unit to working precision, on the same side); `None` when
/// not proved at this precision (module documentation).
pub fn rounded_eigenvector(
    cov: &[[Interval; 3]; 3],
    prec: Precision,
    approx: Approximation,
) -> Option<([f64; 3], [Float; 3])> {
    let p = prec.bits();
    let (l1, t, v) = certify_simple(cov, prec, approx)?;
    let l1 = &l1;
    let sym = |i: usize, j: usize| &cov[i.min(j)][i.max(j)];
    // Step 3: the residual of v against mu = l1 over the enclosure.
    let vi = v.clone().map(|x| Interval::point(&x));
    let mu = Interval::point(l1);
    let mut r2 = Interval::point(&Float::with_val(p, 0));
    for i in 0..3 {
        let mut ri = mu.neg().mul(&vi[i]);
        for (j, vj) in vi.iter().enumerate() {
            ri = ri.add(&sym(i, j).mul(vj));
        }
        r2 = r2.add(&ri.square());
    }
    let r_norm = r2.sqrt().hi;
    let gap = Float::with_val_round(p, &t - l1, Round::Down).0;
    let v2 = vi
        .iter()
        .fold(Interval::point(&Float::with_val(p, 0)), |acc, x| {
            acc.add(&x.square())
        });
    let v_norm = v2.sqrt();
    if gap.cmp0() != Some(Ordering::Greater) || v_norm.lo.cmp0() != Some(Ordering::Greater) {
        return None;
    }
    let denominator = Float::with_val_round(p, &gap * &v_norm.lo, Round::Down).0;
    let sin = Float::with_val_round(p, &r_norm / &denominator, Round::Up).0;
    // sqrt(2) < 3/2.
    let delta = Float::with_val_round(p, &sin * 1.5f64, Round::Up).0;
    // Step 4: round each component of the widened enclosure of v / |v|.
    let mut out = [0.0; 3];
    for i in 0..3 {
        let unit = vi[i].div_positive(&v_norm)?;
        let widened = Interval {
            lo: Float::with_val_round(p, &unit.lo - &delta, Round::Down).0,
            hi: Float::with_val_round(p, &unit.hi + &delta, Round::Up).0,
        };
        out[i] = widened.round_f64_zero_positive()?;
    }
    Some((out, v))
}

/// The correctly rounded unit vector along the enclosure `n` of a non-zero vector (for a planar
/// shell curve, whose smallest covariance eigenvalue is exactly 0 with the plane's normal as its
/// eigenvector); `None` when a component's rounding is not certified.
pub fn rounded_unit(n: &[Interval; 3]) -> Option<[f64; 3]> {
    let norm = n[0].square().add(&n[1].square()).add(&n[2].square()).sqrt();
    let mut out = [0.0; 3];
    for k in 0..3 {
        out[k] = n[k].div_positive(&norm)?.round_f64_zero_positive()?;
    }
    Some(out)
}

/// Orients a rounded normal by the sign of `n . (c_B - c_A)` as given by `dot` (module
/// documentation): its non-zero components negated when negative, and when zero, when its first
/// non-zero component is negative; zero components stay `+0.0`. `None` when `dot` cannot decide
/// the sign.
pub fn orient_rounded(
    n: [f64; 3],
    dot: impl FnOnce(&[f64; 3]) -> Option<Ordering>,
) -> Option<[f64; 3]> {
    let flip = match dot(&n)? {
        Ordering::Less => true,
        Ordering::Greater => false,
        Ordering::Equal => n
            .iter()
            .find(|x| **x != 0.0)
            .is_some_and(|x| x.is_sign_negative()),
    };
    Some(if flip {
        n.map(|x| if x == 0.0 { 0.0 } else { -x })
    } else {
        n
    })
}
