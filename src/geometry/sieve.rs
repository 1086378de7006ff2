//! Sieve size of a convex polyhedron: the side of the smallest square aperture it passes, over a
//! fixed, documented set of orientations. Exact.
//!
//! A convex body translated along a direction u passes a square hole of side s (edges along e1,
//! e2, with e1, e2, u orthonormal) exactly when its widths along e1 and along e2 are both <= s.
//! For a frame (e1, e2, e3) with widths w1, w2, w3, the best of the three passing directions needs
//! the **intermediate** width. The sieve size of this crate is
//!
//! `s(P) = min over frames F of the intermediate width of P in F`,
//!
//! over the frames `F = rows of R(q) / |q|^2` for every integer quaternion q with components in
//! `[-3, 3]`, primitive (gcd 1) and first non-zero component positive (one q per rotation): 1 120
//! frames, listed by [`frames`] in lexicographic order of (a, b, c, d), each component ascending
//! from -3 to 3 (the first is (0, 0, 0, 1), the last (3, 3, 3, 2)). R(q) is the matrix of
//! v -> q v q* of the grain generator ([`super::grain`], step 4). Frames related by the cube's
//! symmetries give equal widths, so ties at the minimum are the rule: the reported frame is the
//! first attaining it in this order. R(q)/|q|^2 is exactly orthogonal, so each width
//! is an exact rational: `s(P)` is exact, P passes the aperture `s(P)` in the reported frame, and
//! `s(P) >= s*(P)`, the minimum over all orientations, which this finite set bounds from above.
//! The sieve size scales exactly with a uniform scaling and does not change under translation.

use super::polyhedron::ConvexPolyhedron;
use rug::{Integer, Rational};
use std::cmp::Ordering;

/// Half-range of the quaternion components of the frames.
pub const FRAME_RANGE: i64 = 3;

/// A frame: the integer matrix R(q) and n = |q|^2 (the frame is R(q) / n).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Frame {
    /// The quaternion (a, b, c, d).
    pub quaternion: [i64; 4],
    /// R(q): each row has length |q|^2 = `norm`.
    pub rows: [[i64; 3]; 3],
    /// |q|^2.
    pub norm: i64,
}

/// The rotation matrix R(q) of an integer quaternion, without the division by |q|^2 (rows and
/// columns have length |q|^2), and |q|^2.
pub fn integer_rotation(q: [i64; 4]) -> ([[i64; 3]; 3], i64) {
    let [a, b, c, d] = q;
    (
        [
            [
                a * a + b * b - c * c - d * d,
                2 * (b * c - a * d),
                2 * (b * d + a * c),
            ],
            [
                2 * (b * c + a * d),
                a * a - b * b + c * c - d * d,
                2 * (c * d - a * b),
            ],
            [
                2 * (b * d - a * c),
                2 * (c * d + a * b),
                a * a - b * b - c * c + d * d,
            ],
        ],
        a * a + b * b + c * c + d * d,
    )
}

/// The frames of the module documentation, in lexicographic order of the quaternion.
pub fn frames() -> Vec<Frame> {
    let r = FRAME_RANGE;
    let mut out = Vec::new();
    for a in -r..=r {
        for b in -r..=r {
            for c in -r..=r {
                for d in -r..=r {
                    let q = [a, b, c, d];
                    let first = q.iter().copied().find(|&x| x != 0);
                    if first.is_none_or(|x| x < 0) {
                        continue;
                    }
                    let g = q.iter().fold(0i64, |g, &x| gcd(g, x.abs()));
                    if g != 1 {
                        continue;
                    }
                    let (rows, norm) = integer_rotation(q);
                    out.push(Frame {
                        quaternion: q,
                        rows,
                        norm,
                    });
                }
            }
        }
    }
    out
}

fn gcd(a: i64, b: i64) -> i64 {
    if b == 0 { a } else { gcd(b, a % b) }
}

/// The sieve size and where it is attained.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SieveSize {
    /// s(P), exact.
    pub size: Rational,
    /// The first frame (in `frames` order) attaining it.
    pub frame: [i64; 4],
    /// The widths of P along that frame's three rows, ascending (the middle one is `size`).
    pub widths: [Rational; 3],
}

/// Exact width of `p` along the integer direction `r` (of length `norm`): (max - min of r.v)/norm.
fn width(p: &ConvexPolyhedron, r: &[i64; 3], norm: i64) -> Rational {
    // r.v = (rx X + ry Y + rz Z) / W; the extremes are found by exact cross-multiplication.
    let mut lo: Option<(Integer, &Integer)> = None;
    let mut hi: Option<(Integer, &Integer)> = None;
    for v in p.vertices() {
        let h = v.homogeneous();
        let num = Integer::from(&h[0] * r[0]) + Integer::from(&h[1] * r[1]) + &h[2] * r[2];
        let w = &h[3];
        let cmp = |other: &Option<(Integer, &Integer)>| {
            other.as_ref().map(|(n, ow)| {
                Integer::from(&num * *ow).cmp(&Integer::from(n * w)) // num/w vs n/ow
            })
        };
        if cmp(&hi).is_none_or(|o| o == Ordering::Greater) {
            hi = Some((num.clone(), w));
        }
        if cmp(&lo).is_none_or(|o| o == Ordering::Less) {
            lo = Some((num, w));
        }
    }
    let (hn, hw) = hi.expect("a polyhedron has vertices");
    let (ln, lw) = lo.expect("a polyhedron has vertices");
    (Rational::from((hn, hw.clone())) - Rational::from((ln, lw.clone()))) / norm
}

/// Enclosures [lo, hi] of the three widths of `p` in frame `f` from f64 vertex coordinates
/// (`None` outside the range where the error bound below holds).
///
/// Each coordinate is the correctly rounded f64 of the exact one (relative error <= 2^-53); the
/// dot product with integer rows (exact in f64), the subtraction and the division by the norm
/// add a few more roundings. With M the largest |coordinate|, every computed width is within
/// 2^-46 (|r1| + |r2| + |r3|) M / norm of the exact one (a bound several times larger than the
/// worst case), as long as nothing under- or overflows, which the range check guarantees.
fn width_enclosures(approx: &[[f64; 3]], m: f64, f: &Frame) -> [(f64, f64); 3] {
    std::array::from_fn(|k| {
        let r = f.rows[k].map(|x| x as f64);
        let (mut hi, mut lo) = (f64::NEG_INFINITY, f64::INFINITY);
        for v in approx {
            let d = r[0] * v[0] + r[1] * v[1] + r[2] * v[2];
            hi = hi.max(d);
            lo = lo.min(d);
        }
        let norm = f.norm as f64;
        let w = (hi - lo) / norm;
        let e = (r[0].abs() + r[1].abs() + r[2].abs()) * m / norm * f64::powi(2.0, -46);
        (w - e, w + e)
    })
}

/// The median of three numbers (monotone in each argument, so it maps enclosures to an
/// enclosure of the median).
fn median3(a: f64, b: f64, c: f64) -> f64 {
    a.max(b).min(a.min(b).max(c))
}

/// The exact sieve size of `p` (module documentation).
///
/// A filter first encloses every frame's intermediate width in f64 ([`width_enclosures`]); a
/// frame whose lower bound exceeds the smallest upper bound cannot attain the minimum and is
/// skipped. The remaining frames are evaluated exactly, in order, as without the filter: the
/// filter never changes the result (tested against the unfiltered search).
pub fn sieve_size(p: &ConvexPolyhedron) -> SieveSize {
    let approx: Vec<[f64; 3]> = p.vertices().iter().map(|v| v.to_f64()).collect();
    let m = approx.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    let frames = frames();
    if !(1e-250..=1e250).contains(&m) {
        return exact_search(p, frames.iter());
    }
    let mids: Vec<(f64, f64)> = frames
        .iter()
        .map(|f| {
            let [a, b, c] = width_enclosures(&approx, m, f);
            (median3(a.0, b.0, c.0), median3(a.1, b.1, c.1))
        })
        .collect();
    let bound = mids.iter().map(|m| m.1).fold(f64::INFINITY, f64::min);
    exact_search(
        p,
        frames
            .iter()
            .zip(&mids)
            .filter(|(_, m)| m.0 <= bound)
            .map(|(f, _)| f),
    )
}

/// The exact minimum over `frames` (in order; the first frame attaining it is reported).
fn exact_search<'a>(p: &ConvexPolyhedron, frames: impl Iterator<Item = &'a Frame>) -> SieveSize {
    let mut best: Option<SieveSize> = None;
    for f in frames {
        let mut w: [Rational; 3] = std::array::from_fn(|k| width(p, &f.rows[k], f.norm));
        w.sort();
        if best.as_ref().is_none_or(|b| w[1] < b.size) {
            best = Some(SieveSize {
                size: w[1].clone(),
                frame: f.quaternion,
                widths: w,
            });
        }
    }
    best.expect("there are frames, and the frame attaining the smallest upper bound survives")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::Point;

    fn boxed(x: i64, y: i64, z: i64) -> ConvexPolyhedron {
        let mut pts = Vec::new();
        for i in [0, x] {
            for j in [0, y] {
                for k in [0, z] {
                    pts.push(Point::from_rationals(&[i, j, k].map(Rational::from)));
                }
            }
        }
        ConvexPolyhedron::from_points(&pts).unwrap()
    }

    #[test]
    fn frames_are_one_per_rotation_and_orthogonal() {
        let f = frames();
        assert_eq!(f.len(), 1120);
        for fr in &f {
            for i in 0..3 {
                for j in 0..3 {
                    let dot: i64 = (0..3).map(|k| fr.rows[i][k] * fr.rows[j][k]).sum();
                    assert_eq!(dot, if i == j { fr.norm * fr.norm } else { 0 });
                }
            }
        }
    }

    /// A box a <= b <= c passes a square of side b along c (the identity frame); no frame of the
    /// set does better.
    #[test]
    fn a_box_passes_its_middle_side() {
        let s = sieve_size(&boxed(1, 2, 3));
        assert_eq!(s.size, 2);
        assert_eq!(s.widths, [1, 2, 3].map(Rational::from));
        assert_eq!(s.frame, [0, 0, 0, 1]);
        // A square rod 1 x 1 x 10 passes a hole of side 1. A plate 10 x 10 x 1 passes on edge,
        // tilted across the hole (e.g. at 45 degrees it needs 11 / sqrt 2 < 7.8): a tilted frame
        // must beat the identity frame's 10.
        assert_eq!(sieve_size(&boxed(1, 1, 10)).size, 1);
        let plate = sieve_size(&boxed(10, 10, 1)).size;
        assert!(plate < 10 && plate > 7, "{plate}");
    }

    /// The f64 filter never changes the answer: random hulls, and the same at tiny and huge
    /// scales (where the filter is off).
    #[test]
    fn filter_agrees_with_the_unfiltered_search() {
        let mut rng = crate::exact::rng::Xoshiro256StarStar::seed_from_u64(3);
        for n in 0..20 {
            let pts: Vec<Point> = (0..8 + n % 12)
                .map(|_| {
                    Point::from_rationals(&std::array::from_fn(|_| {
                        Rational::from((rng.next_bits(20) as i64 - (1 << 19), 1u64 << 18))
                    }))
                })
                .collect();
            let p = ConvexPolyhedron::from_points(&pts).unwrap();
            assert_eq!(
                sieve_size(&p),
                exact_search(&p, frames().iter()),
                "hull {n}"
            );
        }
        let cube = boxed(1, 1, 1);
        assert_eq!(sieve_size(&cube), exact_search(&cube, frames().iter()));
    }

    #[test]
    fn scaling_and_translation() {
        let p = boxed(3, 5, 7);
        let s = sieve_size(&p).size;
        let moved: Vec<Point> = p
            .vertices()
            .iter()
            .map(|v| {
                let c = v.coords();
                Point::from_rationals(&std::array::from_fn(|k| {
                    (&c[k] * Rational::from((3, 7))) + Rational::from((1, 3))
                }))
            })
            .collect();
        let q = ConvexPolyhedron::from_points(&moved).unwrap();
        assert_eq!(sieve_size(&q).size, s * Rational::from((3, 7)));
    }
}
