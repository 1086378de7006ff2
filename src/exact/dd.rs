//! Double-double balls: rigorous enclosures at about 106 bits without MPFR, for the first level
//! of the certified contact's constructions ([`crate::geometry::lazy`]).
//!
//! **The value.** A [`Dd`] `{hi, lo, rad}` of three finite f64 stands for the closed interval
//! `[hi + lo - rad, hi + lo + rad]` of reals (exact real arithmetic on the three numbers). The
//! midpoint `hi + lo` is a double-double (about 106 bits), the radius is an f64 upper bound of
//! every error so far. An operation returns a ball containing every result of the operation on
//! points of its operands' balls.
//!
//! **The argument.** The midpoints are formed with the error-free transformations `two_sum`
//! (Knuth: `s + e = a + b` exactly) and `two_prod` (`p + e = a b` exactly, with the error term
//! by a fused multiply-add, which IEEE 754 rounds once on every machine); every other IEEE
//! operation on them is rounded to nearest, with error at most `u |result| + eta` (u = 2^-53,
//! eta = 2^-1074 for an underflow), and that bound is added to the radius; a sum's rounding
//! errors are themselves computed exactly by `two_sum`. The radius carries the operands' radii by
//! the usual bounds (`|x y - mx my| <= |mx| ry + |my| rx + rx ry`). The radius expressions are
//! sums and products of non-negative f64 of depth at most 15, evaluated to nearest, then widened
//! by [`up`]: times `1 + 2^-48` (more than the at most 15 factors `1 + u`), plus 2^-1060 (more
//! than the 15 possible underflow errors of 2^-1075), and one step up; a sum of non-negative
//! terms only (no underflow) by [`up_sum`], which keeps 0. Exact results stay exact (radius 0):
//! operations with the exact zero, the product of two f64 (`two_prod` is exact above 2^-969),
//! and sums whose rounding errors are zero; so a quantity the MPFR levels find exactly zero
//! (a zero component of a wall's normal) is exactly zero here too. An overflow gives an infinite
//! or NaN end, and every decision below is false for those, so it certifies nothing.
//!
//! **Decisions.** [`Dd::lower`] and [`Dd::upper`] are f64 bounds (rounded outward);
//! [`Dd::round_f64`] returns the f64 every value of the ball rounds to (to nearest, ties to
//! even), when the ball lies strictly inside that f64's rounding interval, and `None` otherwise,
//! also for a ball at 0 (whose sign of zero the caller's next level decides).

use super::interval::Interval;
use super::mpfr::Precision;
use super::num::rational_to_f64;
use rug::float::Round;
use rug::{Float, Integer, Rational};

/// u = 2^-53, the unit roundoff of round-to-nearest.
const U: f64 = f64::EPSILON / 2.0;
/// 2^-1074, the smallest subnormal: the bound of an underflow's error (twice the true bound).
const ETA: f64 = f64::from_bits(1);
/// 2^-1060: covers the underflow errors of one radius expression.
const TINY: f64 = f64::from_bits(1 << 14);

/// An upper bound of the exact value of a radius expression evaluated to nearest (module
/// documentation, "The argument").
fn up(x: f64) -> f64 {
    (x * (1.0 + 32.0 * U) + TINY).next_up()
}

/// An upper bound of a sum of at most four non-negative f64 evaluated to nearest (sums do not
/// underflow inexactly; 0 only when every term is 0).
fn up_sum(x: f64) -> f64 {
    if x == 0.0 {
        0.0
    } else {
        (x * (1.0 + 8.0 * U)).next_up()
    }
}

/// The smallest product magnitude whose `two_prod` error term is exact: 2^-969.
const EXACT_PRODUCT: f64 = f64::MIN_POSITIVE * (1u64 << 53) as f64;

/// `x > 0` (false for NaN).
fn positive(x: f64) -> bool {
    x.partial_cmp(&0.0) == Some(std::cmp::Ordering::Greater)
}

/// `s + e = a + b` exactly (no overflow; an overflow makes `s` infinite).
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `p + e = a b` up to an underflow error of at most eta.
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// `[hi + lo - rad, hi + lo + rad]` (module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dd {
    /// The midpoint's leading part.
    pub hi: f64,
    /// The midpoint's trailing part.
    pub lo: f64,
    /// The radius (non-negative).
    pub rad: f64,
}

impl Dd {
    /// The exact f64 `x`.
    pub fn from_f64(x: f64) -> Dd {
        Dd {
            hi: x,
            lo: 0.0,
            rad: 0.0,
        }
    }

    /// A ball containing the rational `q`: its correctly rounded f64, the rounded remainder, and
    /// the remainder's rounding error rounded up; `None` beyond the f64 range.
    pub fn from_rational(q: &Rational) -> Option<Dd> {
        let hi = rational_to_f64(q);
        let rest = q - Rational::from_f64(hi)?;
        let lo = rational_to_f64(&rest);
        let err = (&rest - Rational::from_f64(lo)?).abs();
        let rad = if err == 0 {
            0.0
        } else {
            rational_to_f64(&err).next_up()
        };
        rad.is_finite().then_some(Dd { hi, lo, rad })
    }

    /// A ball containing `num / den` (`den != 0`).
    pub fn from_ratio(num: &Integer, den: &Integer) -> Option<Dd> {
        Dd::from_rational(&Rational::from((num, den)))
    }

    /// The exact zero (a ball of radius 0 at 0: exact zeros stay exact, so that a zero
    /// component of a normal is certified as at the MPFR levels).
    fn is_zero(&self) -> bool {
        self.hi == 0.0 && self.lo == 0.0 && self.rad == 0.0
    }

    /// The midpoint alone (radius 0).
    fn mid(&self) -> Dd {
        Dd { rad: 0.0, ..*self }
    }

    /// An upper bound of the midpoint's magnitude.
    fn mag_mid(&self) -> f64 {
        (self.hi.abs() + self.lo.abs()).next_up()
    }

    /// All three parts finite (after an overflow they are not, and nothing is decided).
    fn finite(&self) -> bool {
        self.hi.is_finite() && self.lo.is_finite() && self.rad.is_finite()
    }

    /// A lower bound (f64) of the ball; NaN when a part is not finite.
    pub fn lower(&self) -> f64 {
        if !self.finite() {
            return f64::NAN;
        }
        (self.hi + (self.lo - self.rad).next_down()).next_down()
    }

    /// An upper bound (f64) of the ball; NaN when a part is not finite.
    pub fn upper(&self) -> f64 {
        if !self.finite() {
            return f64::NAN;
        }
        (self.hi + (self.lo + self.rad).next_up()).next_up()
    }

    /// Every value negative.
    pub fn is_negative(&self) -> bool {
        self.upper() < 0.0
    }

    /// Negation (exact).
    pub fn neg(&self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
            rad: self.rad,
        }
    }

    /// Sum (exact when an operand is the exact zero).
    pub fn add(&self, o: &Dd) -> Dd {
        if o.is_zero() {
            return *self;
        }
        if self.is_zero() {
            return *o;
        }
        let (s, e) = two_sum(self.hi, o.hi);
        let (t1, f1) = two_sum(e, self.lo);
        let (t, f2) = two_sum(t1, o.lo);
        let (hi, lo) = two_sum(s, t);
        // hi + lo = the exact sum of the midpoints - f1 - f2.
        let rad = up_sum(self.rad + o.rad + f1.abs() + f2.abs());
        Dd { hi, lo, rad }
    }

    /// Difference.
    pub fn sub(&self, o: &Dd) -> Dd {
        self.add(&o.neg())
    }

    /// Product (the exact zero when an operand is).
    pub fn mul(&self, o: &Dd) -> Dd {
        if self.is_zero() || o.is_zero() {
            return Dd::from_f64(0.0);
        }
        let (p, e) = two_prod(self.hi, o.hi);
        let points = self.lo == 0.0 && o.lo == 0.0 && self.rad == 0.0 && o.rad == 0.0;
        if points && p.abs() >= EXACT_PRODUCT && p.is_finite() {
            // Two f64: p + e is their exact product.
            return Dd {
                hi: p,
                lo: e,
                rad: 0.0,
            };
        }
        let c1 = self.hi * o.lo;
        let c2 = self.lo * o.hi;
        let t1 = c1 + c2;
        let t = e + t1;
        let (hi, lo) = two_sum(p, t);
        // The dropped self.lo * o.lo, the roundings of c1, c2, t1, t, the underflow of e, c1,
        // c2; then the operands' radii.
        let rounding =
            U * (c1.abs() + c2.abs() + t1.abs() + t.abs()) + self.lo.abs() * o.lo.abs() + 4.0 * ETA;
        let carried = self.mag_mid() * o.rad + o.mag_mid() * self.rad + self.rad * o.rad;
        Dd {
            hi,
            lo,
            rad: up(rounding + carried),
        }
    }

    /// Square.
    pub fn square(&self) -> Dd {
        self.mul(self)
    }

    /// `sum_k s_k x_k y_k` (s_k = -1 where `negate` is set, else +1).
    pub fn dot(terms: &[(&Dd, &Dd, bool)]) -> Dd {
        terms
            .iter()
            .fold(Dd::from_f64(0.0), |acc, &(x, y, negate)| {
                let m = x.mul(y);
                if negate { acc.sub(&m) } else { acc.add(&m) }
            })
    }

    /// Quotient by a ball of positive values (`None` otherwise). The midpoint is a
    /// double-double quotient; the radius bounds `|x' / y' - q| = |x' - q y'| / y'` over the
    /// balls, with the residual `x - q y` of the midpoints enclosed by the operations above.
    pub fn div_positive(&self, o: &Dd) -> Option<Dd> {
        let below = o.lower();
        if !positive(below) {
            return None;
        }
        if self.is_zero() {
            return Some(Dd::from_f64(0.0));
        }
        let qh = self.hi / o.hi;
        let (p, e) = two_prod(qh, o.hi);
        let rem = (((self.hi - p) - e) + self.lo) - qh * o.lo;
        let (hi, lo) = two_sum(qh, rem / o.hi);
        let q = Dd { hi, lo, rad: 0.0 };
        let res = self.mid().sub(&q.mul(&o.mid()));
        let num = up(res.hi.abs() + res.lo.abs() + res.rad + self.rad + q.mag_mid() * o.rad);
        let rad = up(num / below);
        (hi.is_finite() && lo.is_finite()).then_some(Dd { hi, lo, rad })
    }

    /// Quotient by a ball that excludes 0 (`None` otherwise).
    pub fn div_nonzero(&self, o: &Dd) -> Option<Dd> {
        if o.is_negative() {
            self.neg().div_positive(&o.neg())
        } else {
            self.div_positive(o)
        }
    }

    /// Square root of a ball of positive values (`None` otherwise). The radius bounds
    /// `|sqrt(x') - s| = |x' - s^2| / (sqrt(x') + s)` over the ball.
    pub fn sqrt(&self) -> Option<Dd> {
        let below = self.lower();
        if !positive(below) {
            return None;
        }
        let sh = self.hi.sqrt();
        let (p, e) = two_prod(sh, sh);
        let rem = ((self.hi - p) - e) + self.lo;
        let (hi, lo) = two_sum(sh, rem / (2.0 * sh));
        let s = Dd { hi, lo, rad: 0.0 };
        let res = self.mid().sub(&s.square());
        let den = (below.sqrt().next_down() + (hi - lo.abs()).next_down()).next_down();
        if !positive(den) {
            return None;
        }
        let num = up(res.hi.abs() + res.lo.abs() + res.rad + self.rad);
        let rad = up(num / den);
        (hi.is_finite() && lo.is_finite()).then_some(Dd { hi, lo, rad })
    }

    /// The f64 every value of the ball rounds to (module documentation, "Decisions"); `None`
    /// when the ball reaches a rounding boundary, is at 0 or beyond the normal range.
    pub fn round_f64(&self) -> Option<f64> {
        let x = self.hi;
        let (above, below) = (x.next_up(), x.next_down());
        if !(self.finite()
            && x.abs() >= f64::MIN_POSITIVE
            && above.is_finite()
            && below.is_finite())
        {
            return None;
        }
        // Half the gaps to the neighbours: exact (a difference of neighbours is one ulp).
        let (gap_up, gap_down) = ((above - x) * 0.5, (x - below) * 0.5);
        let reach_up = (self.lo + self.rad).next_up();
        let reach_down = (self.lo - self.rad).next_down();
        (reach_up < gap_up && reach_down > -gap_down).then_some(x)
    }

    /// The enclosing MPFR interval at precision `p` (at least 53 bits).
    pub fn interval(&self, p: Precision) -> Interval {
        let f = |x: f64| Float::with_val(53, x);
        let (hi, lo, rad) = (f(self.hi), f(self.lo), f(self.rad));
        let end = |sign: i8, round: Round| {
            let m = Float::with_val_round(p.bits(), &hi + &lo, round).0;
            if sign < 0 {
                Float::with_val_round(p.bits(), &m - &rad, round).0
            } else {
                Float::with_val_round(p.bits(), &m + &rad, round).0
            }
        };
        Interval {
            lo: end(-1, Round::Down),
            hi: end(1, Round::Up),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::rng::Xoshiro256StarStar;

    /// Does the ball contain the rational?
    fn contains(b: &Dd, q: &Rational) -> bool {
        let r = |x: f64| Rational::from_f64(x).unwrap();
        let m = r(b.hi) + r(b.lo);
        let d = Rational::from(q - &m).abs();
        d <= r(b.rad)
    }

    fn exact(b: &Dd) -> Rational {
        Rational::from_f64(b.hi).unwrap() + Rational::from_f64(b.lo).unwrap()
    }

    /// Random rationals across scales and signs, with their balls.
    fn samples(rng: &mut Xoshiro256StarStar, n: usize) -> Vec<(Rational, Dd)> {
        (0..n)
            .map(|_| {
                let num = rng.next_u64() as i64 >> (rng.next_u64() % 40);
                let den = (rng.next_u64() >> (rng.next_u64() % 60 + 4)) | 1;
                let shift = (rng.next_u64() % 40) as i32 - 20;
                let q = Rational::from((num, den));
                let q = if shift >= 0 {
                    q << shift as u32
                } else {
                    q >> (-shift) as u32
                };
                let b = Dd::from_rational(&q).unwrap();
                (q, b)
            })
            .collect()
    }

    #[test]
    fn operations_enclose_the_exact_results() {
        let mut rng = Xoshiro256StarStar::seed_from_u64(7);
        let xs = samples(&mut rng, 60);
        for (qx, x) in &xs {
            assert!(contains(x, qx));
            for (qy, y) in xs.iter().step_by(7) {
                assert!(contains(&x.add(y), &Rational::from(qx + qy)));
                assert!(contains(&x.sub(y), &Rational::from(qx - qy)));
                let p = x.mul(y);
                assert!(contains(&p, &Rational::from(qx * qy)));
                if *qy != 0 {
                    let q = Rational::from(qx / qy);
                    let d = if qy.is_positive() {
                        x.div_positive(y)
                    } else {
                        x.div_nonzero(y)
                    };
                    assert!(contains(&d.expect("a divisor away from 0"), &q));
                }
            }
            if qx.is_positive() {
                let s = x.sqrt().expect("positive");
                // s^2 encloses x: the ball of the square contains the exact x.
                let lo = Rational::from_f64(s.lower()).unwrap();
                let hi = Rational::from_f64(s.upper()).unwrap();
                assert!(Rational::from(&lo * &lo) <= *qx && Rational::from(&hi * &hi) >= *qx);
            }
        }
    }

    #[test]
    fn balls_with_radii_enclose_every_point() {
        // Balls with real radii: the results at their end points are inside the results' balls.
        let mut rng = Xoshiro256StarStar::seed_from_u64(11);
        let xs = samples(&mut rng, 30);
        let widen = |b: &Dd| Dd {
            rad: (b.hi.abs() * 1e-20).next_up(),
            ..*b
        };
        let ends = |b: &Dd| {
            let (m, r) = (exact(b), Rational::from_f64(b.rad).unwrap());
            [Rational::from(&m - &r), Rational::from(&m + &r)]
        };
        for (_, x) in &xs {
            let x = widen(x);
            for (_, y) in &xs {
                let y = widen(y);
                for ex in ends(&x) {
                    for ey in ends(&y) {
                        assert!(contains(&x.add(&y), &Rational::from(&ex + &ey)));
                        assert!(contains(&x.mul(&y), &Rational::from(&ex * &ey)));
                        if y.lower() > 0.0 {
                            let d = x.div_positive(&y).unwrap();
                            assert!(contains(&d, &Rational::from(&ex / &ey)));
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn rounding_is_certified_only_inside_a_rounding_interval() {
        let third = Dd::from_rational(&Rational::from((1, 3))).unwrap();
        assert_eq!(third.round_f64(), Some(1.0 / 3.0));
        // The tie between 1 and its successor: never certified, however narrow the ball.
        let tie = Rational::from(1) + (Rational::from(1) >> 53u32);
        let b = Dd::from_rational(&tie).unwrap();
        assert_eq!(b.round_f64(), None);
        // Just above the tie: rounds up, certified.
        let above = &tie + (Rational::from(1) >> 90u32);
        let b = Dd::from_rational(&above).unwrap();
        assert_eq!(b.round_f64(), Some(1.0f64.next_up()));
        // A ball at zero is left to the next level.
        assert_eq!(Dd::from_f64(0.0).round_f64(), None);
        // The enclosing MPFR interval contains the ball's ends.
        let i = third.interval(Precision(128));
        assert!(i.lo <= Rational::from((1, 3)) && i.hi >= Rational::from((1, 3)));
    }

    #[test]
    fn exact_zeros_stay_exact() {
        let zero = Dd::from_f64(0.0);
        let third = Dd::from_rational(&Rational::from((1, 3))).unwrap();
        assert_eq!(zero.mul(&third), zero);
        assert_eq!(third.mul(&zero).add(&zero), zero);
        assert_eq!(zero.add(&third), third);
        assert_eq!(zero.div_positive(&third), Some(zero));
        let i = zero.interval(Precision(128));
        assert_eq!(i.round_f64_zero_positive().map(f64::to_bits), Some(0));
    }

    #[test]
    fn nothing_is_certified_after_an_overflow() {
        let big = Dd::from_f64(f64::MAX);
        let p = big.mul(&big);
        assert!(!positive(p.lower()));
        assert_eq!(p.round_f64(), None);
        assert!(big.add(&big).round_f64().is_none());
    }
}
