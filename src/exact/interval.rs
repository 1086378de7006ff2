//! Closed intervals of MPFR numbers with outward (directed) rounding: rigorous enclosures of
//! irrational quantities (square roots and what is built from them).
//!
//! Every operation rounds its lower end down and its upper end up, so the true value of any
//! expression evaluated with these operations lies in the resulting interval. Used to *certify*
//! decisions about irrational values (e.g. that an eigenvalue is simple); where an interval is too
//! wide to decide, callers report that, never guess.

use super::mpfr::Precision;
use rug::float::Round;
use rug::ops::AssignRound;
use rug::{Float, Integer, Rational};
use std::cmp::Ordering;

/// `[lo, hi]`, `lo <= hi`, both at the same precision.
#[derive(Clone, Debug)]
pub struct Interval {
    /// Lower end.
    pub lo: Float,
    /// Upper end.
    pub hi: Float,
}

impl Interval {
    /// The tightest interval at precision `p` containing the rational `q`.
    pub fn from_rational(q: &Rational, p: Precision) -> Interval {
        let (lo, _) = Float::with_val_round(p.bits(), q, Round::Down);
        let (hi, _) = Float::with_val_round(p.bits(), q, Round::Up);
        Interval { lo, hi }
    }

    /// The tightest interval at precision `p` containing `num / den` (`den > 0`), without forming
    /// the rational: the numerator is converted exactly, then one directed division each way.
    pub fn from_ratio(num: &Integer, den: &Integer, p: Precision) -> Interval {
        let exact = Float::with_val(num.significant_bits().max(1), num);
        let (lo, _) = Float::with_val_round(p.bits(), &exact / den, Round::Down);
        let (hi, _) = Float::with_val_round(p.bits(), &exact / den, Round::Up);
        Interval { lo, hi }
    }

    /// `[-inf, +inf]`: knows nothing.
    pub fn everything(p: Precision) -> Interval {
        Interval {
            lo: Float::with_val(p.bits(), rug::float::Special::NegInfinity),
            hi: Float::with_val(p.bits(), rug::float::Special::Infinity),
        }
    }

    /// The degenerate interval of an exact float.
    pub fn point(x: &Float) -> Interval {
        Interval {
            lo: x.clone(),
            hi: x.clone(),
        }
    }

    fn prec(&self) -> u32 {
        self.lo.prec()
    }

    /// Enclosure of the square root (the interval must be non-negative; a negative lower end, which
    /// cannot come from an exact non-negative value, is clamped to 0).
    pub fn sqrt(&self) -> Interval {
        let p = self.prec();
        let lo = if self.lo.is_sign_negative() {
            Float::with_val(p, 0)
        } else {
            self.lo.clone()
        };
        let (lo, _) = Float::with_val_round(p, lo.sqrt_ref(), Round::Down);
        let (hi, _) = Float::with_val_round(p, self.hi.sqrt_ref(), Round::Up);
        Interval { lo, hi }
    }

    /// Sum.
    pub fn add(&self, o: &Interval) -> Interval {
        let p = self.prec();
        let (lo, _) = Float::with_val_round(p, &self.lo + &o.lo, Round::Down);
        let (hi, _) = Float::with_val_round(p, &self.hi + &o.hi, Round::Up);
        Interval { lo, hi }
    }

    /// Difference.
    pub fn sub(&self, o: &Interval) -> Interval {
        let p = self.prec();
        let (lo, _) = Float::with_val_round(p, &self.lo - &o.hi, Round::Down);
        let (hi, _) = Float::with_val_round(p, &self.hi - &o.lo, Round::Up);
        Interval { lo, hi }
    }

    /// The interval spanned by `op` on the four pairs of ends, each rounded outward.
    fn extremes(&self, o: &Interval, op: impl Fn(&Float, &Float, Round) -> Float) -> Interval {
        let ends = [
            (&self.lo, &o.lo),
            (&self.lo, &o.hi),
            (&self.hi, &o.lo),
            (&self.hi, &o.hi),
        ];
        let pick = |round: Round, better: Ordering| {
            ends.iter()
                .map(|(a, b)| op(a, b, round))
                .reduce(|x, y| {
                    if y.partial_cmp(&x) == Some(better) {
                        y
                    } else {
                        x
                    }
                })
                .expect("four ends")
        };
        Interval {
            lo: pick(Round::Down, Ordering::Less),
            hi: pick(Round::Up, Ordering::Greater),
        }
    }

    /// 1 when every value is non-negative, -1 when every value is non-positive, 0 when the
    /// interval has values of both signs (the sign cases of [`Interval::mul`] and
    /// [`Interval::dot`]).
    fn sign_class(&self) -> i8 {
        if self.lo.cmp0() != Some(Ordering::Less) {
            1
        } else if self.hi.cmp0() != Some(Ordering::Greater) {
            -1
        } else {
            0
        }
    }

    /// Product (the extremes of the four end products). When the signs of the ends are known,
    /// only the two extreme products are formed (the same ends: rounding is monotone).
    pub fn mul(&self, o: &Interval) -> Interval {
        let p = self.prec();
        let finite = |x: &Interval| x.lo.is_finite() && x.hi.is_finite();
        if !(finite(self) && finite(o)) {
            return self.extremes(o, |a, b, r| Float::with_val_round(p, a * b, r).0);
        }
        // Sign class: 1 non-negative, -1 non-positive, 0 both signs.
        let class = Interval::sign_class;
        let (a, b) = (self, o);
        let (lo, hi) = match (class(a), class(b)) {
            (1, 1) => ((&a.lo, &b.lo), (&a.hi, &b.hi)),
            (1, -1) => ((&a.hi, &b.lo), (&a.lo, &b.hi)),
            (1, _) => ((&a.hi, &b.lo), (&a.hi, &b.hi)),
            (-1, 1) => ((&a.lo, &b.hi), (&a.hi, &b.lo)),
            (-1, -1) => ((&a.hi, &b.hi), (&a.lo, &b.lo)),
            (-1, _) => ((&a.lo, &b.hi), (&a.lo, &b.lo)),
            (_, 1) => ((&a.lo, &b.hi), (&a.hi, &b.hi)),
            (_, -1) => ((&a.hi, &b.lo), (&a.lo, &b.lo)),
            _ => return self.extremes(o, |a, b, r| Float::with_val_round(p, a * b, r).0),
        };
        Interval {
            lo: Float::with_val_round(p, lo.0 * lo.1, Round::Down).0,
            hi: Float::with_val_round(p, hi.0 * hi.1, Round::Up).0,
        }
    }

    /// Quotient by an interval that is strictly positive (`None` otherwise).
    pub fn div_positive(&self, o: &Interval) -> Option<Interval> {
        if o.lo.cmp0() != Some(Ordering::Greater) {
            return None;
        }
        let p = self.prec();
        if !(self.lo.is_finite() && self.hi.is_finite() && o.hi.is_finite()) {
            return Some(self.extremes(o, |a, b, r| Float::with_val_round(p, a / b, r).0));
        }
        // The two extreme quotients by sign case (the same ends as all four: monotone rounding).
        let (lo, hi) = if self.lo.cmp0() != Some(Ordering::Less) {
            ((&self.lo, &o.hi), (&self.hi, &o.lo))
        } else if self.hi.cmp0() != Some(Ordering::Greater) {
            ((&self.lo, &o.lo), (&self.hi, &o.hi))
        } else {
            ((&self.lo, &o.lo), (&self.hi, &o.lo))
        };
        Some(Interval {
            lo: Float::with_val_round(p, lo.0 / lo.1, Round::Down).0,
            hi: Float::with_val_round(p, hi.0 / hi.1, Round::Up).0,
        })
    }

    /// The exact f64 `x` at precision `p` (`p >= 53`: exact).
    pub fn from_f64(x: f64, p: Precision) -> Interval {
        let (lo, _) = Float::with_val_round(p.bits(), x, Round::Down);
        let (hi, _) = Float::with_val_round(p.bits(), x, Round::Up);
        Interval { lo, hi }
    }

    /// The tightest interval at precision `p` containing the integer `x`.
    pub fn from_integer(x: &Integer, p: Precision) -> Interval {
        let (lo, _) = Float::with_val_round(p.bits(), x, Round::Down);
        let (hi, _) = Float::with_val_round(p.bits(), x, Round::Up);
        Interval { lo, hi }
    }

    /// Negation (exact).
    pub fn neg(&self) -> Interval {
        Interval {
            lo: Float::with_val(self.prec(), -&self.hi),
            hi: Float::with_val(self.prec(), -&self.lo),
        }
    }

    /// Enclosure of the square (non-negative, also when the interval contains 0).
    pub fn square(&self) -> Interval {
        let p = self.prec();
        let (a, b) = (self.lo.clone().abs(), self.hi.clone().abs());
        let (small, large) = if a <= b { (a, b) } else { (b, a) };
        let lo = if self.lo.is_sign_negative() && self.hi.is_sign_positive() {
            Float::with_val(p, 0)
        } else {
            Float::with_val_round(p, small.square_ref(), Round::Down).0
        };
        let (hi, _) = Float::with_val_round(p, large.square_ref(), Round::Up);
        Interval { lo, hi }
    }

    /// Quotient by an interval that certainly excludes 0 (`None` otherwise).
    pub fn div_nonzero(&self, o: &Interval) -> Option<Interval> {
        if o.is_negative() {
            self.neg().div_positive(&o.neg())
        } else {
            self.div_positive(o)
        }
    }

    /// Certainly negative.
    pub fn is_negative(&self) -> bool {
        self.hi.cmp0() == Some(Ordering::Less)
    }

    /// The f64 that every value of the interval rounds to (to nearest, ties to even, the sign of a
    /// zero included), if there is one: then it is the correctly rounded f64 of the enclosed exact
    /// value. An interval around 0 (whose values round to -0.0 and +0.0) gives `None`.
    pub fn round_f64(&self) -> Option<f64> {
        let (lo, hi) = (self.lo.to_f64(), self.hi.to_f64());
        (lo.is_finite() && hi.is_finite() && lo.to_bits() == hi.to_bits()).then_some(lo)
    }

    /// [`Interval::round_f64`], except that an interval whose values all round to zero gives
    /// `+0.0` (the contact normal's rule for a zero component: an enclosure of a tiny value of
    /// either sign proves only that it rounds to zero).
    pub fn round_f64_zero_positive(&self) -> Option<f64> {
        let (lo, hi) = (self.lo.to_f64(), self.hi.to_f64());
        if lo == 0.0 && hi == 0.0 {
            return Some(0.0);
        }
        self.round_f64()
    }

    /// Enclosure of `sum_k s_k x_k y_k` (s_k = -1 where `negate` is set, else +1) with one
    /// rounding per term and end: each end accumulates with a fused multiply-add rounded outward,
    /// on the product of the ends that bound the term (sign cases as in [`Interval::mul`]); a term
    /// whose factors both straddle 0, or any infinite end, is formed by [`Interval::mul`] and
    /// added. Rigorous for the same reason as the separate operations: every rounding is outward.
    pub fn dot(terms: &[(&Interval, &Interval, bool)], p: Precision) -> Interval {
        let p = p.bits();
        let mut lo = Float::with_val(p, 0);
        let mut hi = Float::with_val(p, 0);
        let mut tmp = Float::new(p);
        let class = Interval::sign_class;
        for &(x, y, negate) in terms {
            let finite =
                x.lo.is_finite() && x.hi.is_finite() && y.lo.is_finite() && y.hi.is_finite();
            // (ends of the minimum product), (ends of the maximum product) of x y.
            let ends = match (class(x), class(y)) {
                _ if !finite => None,
                (1, 1) => Some(((&x.lo, &y.lo), (&x.hi, &y.hi))),
                (1, -1) => Some(((&x.hi, &y.lo), (&x.lo, &y.hi))),
                (1, _) => Some(((&x.hi, &y.lo), (&x.hi, &y.hi))),
                (-1, 1) => Some(((&x.lo, &y.hi), (&x.hi, &y.lo))),
                (-1, -1) => Some(((&x.hi, &y.hi), (&x.lo, &y.lo))),
                (-1, _) => Some(((&x.lo, &y.hi), (&x.lo, &y.lo))),
                (_, 1) => Some(((&x.lo, &y.hi), (&x.hi, &y.hi))),
                (_, -1) => Some(((&x.hi, &y.lo), (&x.lo, &y.lo))),
                _ => None,
            };
            match ends {
                Some((min, max)) => {
                    // The term's lower end: min(x y), or -max(x y) when negated.
                    let (l, u) = if negate { (max, min) } else { (min, max) };
                    if negate {
                        tmp.assign_round(l.0.as_neg().mul_add_ref(l.1, &lo), Round::Down);
                        std::mem::swap(&mut lo, &mut tmp);
                        tmp.assign_round(u.0.as_neg().mul_add_ref(u.1, &hi), Round::Up);
                        std::mem::swap(&mut hi, &mut tmp);
                    } else {
                        tmp.assign_round(l.0.mul_add_ref(l.1, &lo), Round::Down);
                        std::mem::swap(&mut lo, &mut tmp);
                        tmp.assign_round(u.0.mul_add_ref(u.1, &hi), Round::Up);
                        std::mem::swap(&mut hi, &mut tmp);
                    }
                }
                None => {
                    let m = x.mul(y);
                    let m = if negate { m.neg() } else { m };
                    tmp.assign_round(&lo + &m.lo, Round::Down);
                    std::mem::swap(&mut lo, &mut tmp);
                    tmp.assign_round(&hi + &m.hi, Round::Up);
                    std::mem::swap(&mut hi, &mut tmp);
                }
            }
        }
        Interval { lo, hi }
    }

    /// The midpoint (rounded to nearest).
    pub fn mid(&self) -> Float {
        Float::with_val(self.prec(), &self.lo + &self.hi) / 2u32
    }

    /// Certainly positive.
    pub fn is_positive(&self) -> bool {
        self.lo.cmp0() == Some(Ordering::Greater)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fused_dot_encloses_the_separate_operations() {
        let p = Precision(64);
        let q = |a: i64, b: i64| Interval::from_rational(&Rational::from((a, b)), p);
        let vals = [
            q(1, 3),
            q(-2, 7),
            Interval {
                lo: q(-1, 5).lo,
                hi: q(3, 11).hi,
            },
            q(5, 1),
            Interval {
                lo: q(-4, 9).lo,
                hi: q(1, 13).hi,
            },
            q(-7, 3),
        ];
        for i in 0..vals.len() {
            for j in 0..vals.len() {
                for k in 0..vals.len() {
                    let (x, y, z) = (&vals[i], &vals[j], &vals[k]);
                    let fused = Interval::dot(&[(x, y, false), (y, z, true), (z, x, false)], p);
                    let separate = x.mul(y).sub(&y.mul(z)).add(&z.mul(x));
                    // Both enclose the exact range; the fused one is never wider at the ends'
                    // exact products, and both contain the midpoints' exact value.
                    let mid = |v: &Interval| {
                        (v.lo.to_rational().unwrap() + v.hi.to_rational().unwrap()) / 2u32
                    };
                    let exact = mid(x) * mid(y) - mid(y) * mid(z) + mid(z) * mid(x);
                    for iv in [&fused, &separate] {
                        assert!(iv.lo <= exact && iv.hi >= exact, "{i} {j} {k}");
                    }
                    assert!(
                        fused.lo >= separate.lo.clone() - 1e-12
                            && fused.hi <= separate.hi.clone() + 1e-12
                    );
                }
            }
        }
    }

    #[test]
    fn rounding_of_enclosures_keeps_the_sign_of_zero() {
        let p = Precision(64);
        let tiny = |a: i64| Interval::from_rational(&(Rational::from(a) >> 1400u32), p);
        let around = Interval {
            lo: tiny(-1).lo,
            hi: tiny(1).hi,
        };
        assert_eq!(around.round_f64(), None);
        assert_eq!(around.round_f64_zero_positive().map(f64::to_bits), Some(0));
        let negative = Interval {
            lo: tiny(-3).lo,
            hi: tiny(-1).hi,
        };
        assert_eq!(
            negative.round_f64().map(f64::to_bits),
            Some((-0.0f64).to_bits())
        );
        let third = Interval::from_rational(&Rational::from((1, 3)), Precision(128));
        assert_eq!(third.round_f64(), Some(1.0 / 3.0));
    }

    #[test]
    fn sqrt2_enclosure() {
        let two = Interval::from_rational(&Rational::from(2), Precision(64));
        let r = two.sqrt();
        let sq = r.mul(&r);
        assert!(sq.lo <= 2 && sq.hi >= 2);
        assert!(r.lo < r.hi);
        let third = Interval::from_rational(&Rational::from((1, 3)), Precision(64));
        assert!(third.lo < third.hi);
        let back = third.mul(&Interval::from_rational(&Rational::from(3), Precision(64)));
        assert!(back.lo <= 1 && back.hi >= 1);
        assert!(third.div_positive(&third.sub(&third)).is_none());
        let r = Interval::from_ratio(&Integer::from(-1), &Integer::from(3), Precision(64));
        assert!(r.lo < r.hi && r.hi < 0);
        assert!(r.lo <= Rational::from((-1, 3)) && r.hi >= Rational::from((-1, 3)));
    }
}
