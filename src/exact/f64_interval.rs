//! Closed intervals of f64 with outward rounding: cheap rigorous enclosures for filters that may
//! skip exact work only when they have *proved* its answer.
//!
//! **The argument.** Every operation computes its end points with IEEE round-to-nearest and then
//! steps one ulp outward (`next_down` for a lower end, `next_up` for an upper end). A correctly
//! rounded result is within half an ulp of the exact value (also for subnormal results, whose
//! spacing `next_down` / `next_up` step by, and for an overflow to infinity, whose outward step is
//! `f64::MAX` or infinity itself), so the stepped end is on the correct side of the exact end value.
//! Products and quotients take the extremes of the four end combinations, which bound the exact
//! range because rounding is monotone. A NaN (from `inf - inf` or `0 * inf`) makes a product the
//! whole line and propagates through sums; the decisions [`F64Interval::is_positive`] and
//! [`F64Interval::is_negative`] are false for a NaN end, so a NaN never certifies anything.
//! No fused multiply-add is used (Rust never contracts), so results are the same on every
//! IEEE-754 machine.

use super::rational_to_f64;
use rug::Rational;
use std::ops::{Add, Mul, Sub};

/// `[lo, hi]` containing an exact real value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct F64Interval {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

const ENTIRE: F64Interval = F64Interval {
    lo: f64::NEG_INFINITY,
    hi: f64::INFINITY,
};

impl F64Interval {
    /// The degenerate interval of an exact f64.
    pub fn point(x: f64) -> F64Interval {
        F64Interval { lo: x, hi: x }
    }

    /// The tightest interval containing the rational `q` (its correctly rounded f64, stepped
    /// outward on the side where it is inexact).
    pub fn from_rational(q: &Rational) -> F64Interval {
        let f = rational_to_f64(q);
        match Rational::from_f64(f) {
            None => ENTIRE, // beyond the f64 range
            Some(fr) => match fr.cmp(q) {
                std::cmp::Ordering::Less => F64Interval {
                    lo: f,
                    hi: f.next_up(),
                },
                std::cmp::Ordering::Greater => F64Interval {
                    lo: f.next_down(),
                    hi: f,
                },
                std::cmp::Ordering::Equal => F64Interval::point(f),
            },
        }
    }

    fn extremes(p: [f64; 4]) -> F64Interval {
        if p.iter().any(|x| x.is_nan()) {
            return ENTIRE;
        }
        let lo = p.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = p.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        F64Interval {
            lo: lo.next_down(),
            hi: hi.next_up(),
        }
    }

    /// Quotient by an interval that is certainly positive (`None` otherwise).
    pub fn div_positive(self, o: F64Interval) -> Option<F64Interval> {
        o.is_positive().then(|| {
            F64Interval::extremes([
                self.lo / o.lo,
                self.lo / o.hi,
                self.hi / o.lo,
                self.hi / o.hi,
            ])
        })
    }

    /// The exact value is certainly > 0.
    pub fn is_positive(self) -> bool {
        self.lo > 0.0
    }

    /// The exact value is certainly < 0.
    pub fn is_negative(self) -> bool {
        self.hi < 0.0
    }
}

/// Sum.
impl Add for F64Interval {
    type Output = F64Interval;
    fn add(self, o: F64Interval) -> F64Interval {
        F64Interval {
            lo: (self.lo + o.lo).next_down(),
            hi: (self.hi + o.hi).next_up(),
        }
    }
}

/// Difference.
impl Sub for F64Interval {
    type Output = F64Interval;
    fn sub(self, o: F64Interval) -> F64Interval {
        F64Interval {
            lo: (self.lo - o.hi).next_down(),
            hi: (self.hi - o.lo).next_up(),
        }
    }
}

/// Product (the extremes of the four end products; when the ends are finite and the signs known,
/// only the two extreme products, which are the same ends: rounding is monotone).
impl Mul for F64Interval {
    type Output = F64Interval;
    fn mul(self, o: F64Interval) -> F64Interval {
        let (a, b) = (self, o);
        if a.lo.is_finite() && a.hi.is_finite() && b.lo.is_finite() && b.hi.is_finite() {
            let ends = if a.lo >= 0.0 {
                if b.lo >= 0.0 {
                    Some((a.lo * b.lo, a.hi * b.hi))
                } else if b.hi <= 0.0 {
                    Some((a.hi * b.lo, a.lo * b.hi))
                } else {
                    Some((a.hi * b.lo, a.hi * b.hi))
                }
            } else if a.hi <= 0.0 {
                if b.lo >= 0.0 {
                    Some((a.lo * b.hi, a.hi * b.lo))
                } else if b.hi <= 0.0 {
                    Some((a.hi * b.hi, a.lo * b.lo))
                } else {
                    Some((a.lo * b.hi, a.lo * b.lo))
                }
            } else if b.lo >= 0.0 {
                Some((a.lo * b.hi, a.hi * b.hi))
            } else if b.hi <= 0.0 {
                Some((a.hi * b.lo, a.lo * b.lo))
            } else {
                None
            };
            if let Some((lo, hi)) = ends {
                return F64Interval {
                    lo: lo.next_down(),
                    hi: hi.next_up(),
                };
            }
        }
        F64Interval::extremes([
            self.lo * o.lo,
            self.lo * o.hi,
            self.hi * o.lo,
            self.hi * o.hi,
        ])
    }
}

/// Enclosure of `a . b`.
pub fn dot(a: &[F64Interval; 3], b: &[F64Interval; 3]) -> F64Interval {
    a[0].mul(b[0]).add(a[1].mul(b[1])).add(a[2].mul(b[2]))
}

/// Enclosure of `a - b`.
pub fn sub(a: &[F64Interval; 3], b: &[F64Interval; 3]) -> [F64Interval; 3] {
    std::array::from_fn(|k| a[k].sub(b[k]))
}

/// Enclosure of `a x b`.
pub fn cross(a: &[F64Interval; 3], b: &[F64Interval; 3]) -> [F64Interval; 3] {
    [
        a[1].mul(b[2]).sub(a[2].mul(b[1])),
        a[2].mul(b[0]).sub(a[0].mul(b[2])),
        a[0].mul(b[1]).sub(a[1].mul(b[0])),
    ]
}

/// Enclosure of every entry of the exact rotation `R(q) / |q|^2` of the f64 quaternion
/// `q = (w, x, y, z)` at its exact value (the matrix of [`super::Rotation::from_f64_quaternion`]),
/// `None` when q is not finite or `|q|^2` is not certainly positive.
pub fn rotation_enclosure(q: [f64; 4]) -> Option<[[F64Interval; 3]; 3]> {
    if q.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let [a, b, c, d] = q.map(F64Interval::point);
    let (aa, bb, cc, dd) = (a.mul(a), b.mul(b), c.mul(c), d.mul(d));
    let norm = aa.add(bb).add(cc).add(dd);
    let two = F64Interval::point(2.0);
    let m = [
        [
            aa.add(bb).sub(cc).sub(dd),
            two.mul(b.mul(c).sub(a.mul(d))),
            two.mul(b.mul(d).add(a.mul(c))),
        ],
        [
            two.mul(b.mul(c).add(a.mul(d))),
            aa.sub(bb).add(cc).sub(dd),
            two.mul(c.mul(d).sub(a.mul(b))),
        ],
        [
            two.mul(b.mul(d).sub(a.mul(c))),
            two.mul(c.mul(d).add(a.mul(b))),
            aa.sub(bb).sub(cc).add(dd),
        ],
    ];
    let mut out = [[F64Interval::point(0.0); 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = m[i][j].div_positive(norm)?;
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::Rotation;
    use crate::exact::rotation::TEST_QUATERNIONS;

    fn contains(iv: F64Interval, q: &Rational) -> bool {
        Rational::from_f64(iv.lo).is_none_or(|lo| lo <= *q)
            && Rational::from_f64(iv.hi).is_none_or(|hi| hi >= *q)
    }

    #[test]
    fn rational_enclosures_are_tight_and_contain() {
        for q in [
            Rational::from((1, 3)),
            Rational::from((-2, 7)),
            Rational::from(5),
            Rational::from((1, 1u64 << 60)),
        ] {
            let iv = F64Interval::from_rational(&q);
            assert!(contains(iv, &q));
            assert!(iv.hi == iv.lo || iv.hi == iv.lo.next_up());
        }
    }

    #[test]
    fn rotation_enclosure_contains_the_exact_rotation() {
        let quarter_turn_about_y = [
            std::f64::consts::FRAC_1_SQRT_2,
            0.0,
            0.7071067811865475,
            1e-17,
        ];
        for q in TEST_QUATERNIONS.into_iter().chain([quarter_turn_about_y]) {
            let exact = Rotation::from_f64_quaternion(q).unwrap().matrix();
            let enc = rotation_enclosure(q).unwrap();
            for i in 0..3 {
                for j in 0..3 {
                    assert!(contains(enc[i][j], &exact[i][j]), "{q:?} {i} {j}");
                }
            }
        }
        assert!(rotation_enclosure([0.0; 4]).is_none());
        assert!(rotation_enclosure([f64::NAN, 1.0, 0.0, 0.0]).is_none());
    }

    #[test]
    fn nan_never_certifies() {
        let inf = F64Interval::point(f64::INFINITY);
        let p = inf.sub(inf);
        assert!(!p.is_positive() && !p.is_negative());
        let z = F64Interval::point(0.0).mul(inf);
        assert!(!z.is_positive() && !z.is_negative());
    }
}
