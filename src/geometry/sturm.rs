//! Certified eigenvalues of a symmetric rational 3x3 matrix, of any sign, shared by the
//! principal moments ([`super::mass::eigenvalues_rounded`]) and the principal stresses
//! ([`super::split`]).
//!
//! The matrix m is scaled to the integer matrix A = L m (L the lcm of the denominators); the
//! characteristic polynomial p(x) = det(x Id - A) is monic with integer coefficients, so a
//! rational eigenvalue of A is an integer. Repeated eigenvalues are found exactly from
//! gcd(p, p') (they are rational); three simple ones are counted with a Sturm chain of p,
//! evaluated exactly at dyadic points `m 2^e` (every f64, and every midpoint of two f64s, is one)
//! in integers only. No tolerance anywhere: every rounding is certified by exact sign
//! evaluations.

use crate::exact::exact_f64;
use crate::exact::num::{over_common_denominator, rational_to_f64};
use rug::{Integer, Rational};
use std::cmp::Ordering;

/// A dyadic rational `m 2^e`.
#[derive(Clone, Debug)]
pub(crate) struct Dyadic {
    m: Integer,
    e: i32,
}

impl Dyadic {
    /// The exact value of a finite f64.
    fn of_f64(x: f64) -> Dyadic {
        let q = exact_f64(x);
        let k = q.denom().significant_bits() as i32 - 1; // the denominator is 2^k
        Dyadic {
            m: q.numer().clone(),
            e: -k,
        }
    }
    /// The integer `n`.
    fn int(n: Integer) -> Dyadic {
        Dyadic { m: n, e: 0 }
    }
    /// `l` times `self`.
    fn scaled(&self, l: &Integer) -> Dyadic {
        Dyadic {
            m: Integer::from(&self.m * l),
            e: self.e,
        }
    }
    /// The midpoint of two dyadics.
    pub(crate) fn midpoint(a: &Dyadic, b: &Dyadic) -> Dyadic {
        let e = a.e.min(b.e);
        let m = Integer::from(&a.m << (a.e - e) as u32) + Integer::from(&b.m << (b.e - e) as u32);
        Dyadic { m, e: e - 1 }
    }
    /// The exact value.
    pub(crate) fn to_rational(&self) -> Rational {
        if self.e >= 0 {
            Rational::from(Integer::from(&self.m << self.e as u32))
        } else {
            Rational::from((self.m.clone(), Integer::from(1) << (-self.e) as u32))
        }
    }
}

/// A polynomial with integer coefficients, lowest degree first (no trailing zeros except for the
/// zero polynomial `[0]`), evaluated exactly at [`Dyadic`]s.
#[derive(Clone, Debug)]
struct IntPoly(Vec<Integer>);

impl IntPoly {
    fn trim(mut self) -> IntPoly {
        while self.0.len() > 1 && self.0.last().is_some_and(|c| *c == 0) {
            self.0.pop();
        }
        self
    }
    fn is_zero(&self) -> bool {
        self.0.len() == 1 && self.0[0] == 0
    }
    fn degree(&self) -> usize {
        self.0.len() - 1
    }
    fn derivative(&self) -> IntPoly {
        let d: Vec<Integer> = (1..self.0.len())
            .map(|i| Integer::from(&self.0[i] * i as u32))
            .collect();
        if d.is_empty() {
            IntPoly(vec![Integer::new()])
        } else {
            IntPoly(d).trim()
        }
    }
    /// A positive multiple of the remainder of `self` divided by `b` (pseudo-division with the
    /// multiplier |lc(b)| at each step, so signs are kept), divided by its content.
    fn positive_rem(&self, b: &IntPoly) -> IntPoly {
        let db = b.degree();
        let lb = &b.0[db];
        let abs_lb = Integer::from(lb.abs_ref());
        let neg = *lb < 0;
        let mut r = self.0.clone();
        while r.len() > db && !(r.len() == 1 && r[0] == 0) {
            let k = r.len() - 1 - db;
            let lr = r[r.len() - 1].clone();
            for c in r.iter_mut() {
                *c *= &abs_lb;
            }
            for i in 0..=db {
                let t = Integer::from(&lr * &b.0[i]);
                if neg { r[k + i] += t } else { r[k + i] -= t }
            }
            r.pop();
            if r.is_empty() {
                r.push(Integer::new());
            }
            while r.len() > 1 && r.last().is_some_and(|c| *c == 0) {
                r.pop();
            }
        }
        let mut g = Integer::new();
        for c in &r {
            g.gcd_mut(c);
        }
        if g > 1 {
            for c in r.iter_mut() {
                c.div_exact_mut(&g);
            }
        }
        IntPoly(r)
    }
    /// The sign of the polynomial at `x`, in integers only: for `x = m / 2^k` it is the sign of
    /// `sum c_i m^i 2^(k (deg - i))`, by homogeneous Horner.
    fn sign_at(&self, x: &Dyadic) -> Ordering {
        let n = self.degree();
        let mut acc = self.0[n].clone();
        if x.e >= 0 {
            let xv = Integer::from(&x.m << x.e as u32);
            for i in (0..n).rev() {
                acc *= &xv;
                acc += &self.0[i];
            }
        } else {
            let k = (-x.e) as u32;
            for i in (0..n).rev() {
                acc *= &x.m;
                acc += Integer::from(&self.0[i] << (k * (n - i) as u32));
            }
        }
        acc.cmp0()
    }
}

/// The Sturm chain of `p` (p, p', then negated remainders, each scaled by a positive constant),
/// ending at the last non-zero member, which is gcd(p, p') up to a constant.
fn sturm_chain(p: &IntPoly) -> Vec<IntPoly> {
    let mut chain = vec![p.clone(), p.derivative()];
    loop {
        let n = chain.len();
        if chain[n - 1].is_zero() {
            chain.pop();
            break;
        }
        if chain[n - 1].degree() == 0 {
            break;
        }
        let r = chain[n - 2].positive_rem(&chain[n - 1]);
        if r.is_zero() {
            break;
        }
        chain.push(IntPoly(r.0.into_iter().map(|c| -c).collect()));
    }
    chain
}

/// The number of sign changes in a sequence of signs, zeros skipped.
fn sign_changes(values: impl Iterator<Item = Ordering>) -> usize {
    let mut last = Ordering::Equal;
    let mut n = 0;
    for s in values.filter(|s| *s != Ordering::Equal) {
        if last != Ordering::Equal && s != last {
            n += 1;
        }
        last = s;
    }
    n
}

/// A symmetric rational 3x3 matrix m as the integer matrix A = L m, with the multiplicities of its
/// eigenvalues.
#[derive(Clone, Debug)]
pub(crate) struct Characteristic {
    /// L > 0, the lcm of the denominators of m.
    pub(crate) l: Integer,
    /// A = L m.
    pub(crate) a: [[Integer; 3]; 3],
    /// The eigenvalues of m.
    pub(crate) eigenvalues: Eigenvalues,
}

/// The eigenvalues of a symmetric rational 3x3 matrix m, by multiplicity.
#[derive(Clone, Debug)]
pub(crate) enum Eigenvalues {
    /// Three simple eigenvalues, counted by the Sturm chain of p(x) = det(x Id - A), whose roots
    /// are L times the eigenvalues of m.
    Distinct(RootCounter),
    /// A double eigenvalue and a simple one, exact (the eigenvalues of m).
    Double { double: Rational, simple: Rational },
    /// One triple eigenvalue, exact: m is a multiple of the identity.
    Triple(Rational),
}

impl Characteristic {
    /// The integer form of `m` (symmetric) and its eigenvalues: exact when repeated (from
    /// gcd(p, p') = g1 x + g0: p = (x - r)^2 (x - s), r = -g0/g1, s = tr A - 2 r; or a constant
    /// multiple of p'' when all three coincide, r = tr A / 3), else a [`RootCounter`]. Exact.
    pub(crate) fn of(m: &[[Rational; 3]; 3]) -> Characteristic {
        let flat: [Rational; 9] = std::array::from_fn(|k| m[k / 3][k % 3].clone());
        let (n, l) = over_common_denominator(&flat);
        let a: [[Integer; 3]; 3] =
            std::array::from_fn(|i| std::array::from_fn(|j| n[3 * i + j].clone()));
        let mul = |x: &Integer, y: &Integer| Integer::from(x * y);
        let tr = Integer::from(&a[0][0] + &a[1][1]) + &a[2][2];
        let minors = mul(&a[0][0], &a[1][1]) - mul(&a[0][1], &a[1][0]) + mul(&a[0][0], &a[2][2])
            - mul(&a[0][2], &a[2][0])
            + mul(&a[1][1], &a[2][2])
            - mul(&a[1][2], &a[2][1]);
        let det = (&a[0][0] * (mul(&a[1][1], &a[2][2]) - mul(&a[1][2], &a[2][1])))
            - (&a[0][1] * (mul(&a[1][0], &a[2][2]) - mul(&a[1][2], &a[2][0])))
            + (&a[0][2] * (mul(&a[1][0], &a[2][1]) - mul(&a[1][1], &a[2][0])));
        // p(x) = det(x Id - A) = x^3 - tr x^2 + minors x - det
        let p = IntPoly(vec![-det, minors, -tr.clone(), Integer::from(1)]);
        let chain = sturm_chain(&p);
        let g = chain.last().expect("chain holds p");
        let of_m = |q: Rational| q / &l;
        let eigenvalues = match g.degree() {
            0 => Eigenvalues::Distinct(RootCounter::new(chain, l.clone())),
            1 => {
                let r = Rational::from((-g.0[0].clone(), g.0[1].clone()));
                let s = Rational::from(tr) - Rational::from(&r * 2u32);
                Eigenvalues::Double {
                    double: of_m(r),
                    simple: of_m(s),
                }
            }
            _ => Eigenvalues::Triple(of_m(Rational::from((tr, Integer::from(3))))),
        };
        Characteristic { l, a, eigenvalues }
    }
}

/// Exact counting of the distinct real roots of a polynomial (Sturm's theorem), of any sign, and
/// the correctly rounded f64 of the roots divided by `scale`.
#[derive(Clone, Debug)]
pub(crate) struct RootCounter {
    chain: Vec<IntPoly>,
    at_minus_inf: usize,
    /// The polynomial's roots are `scale` (positive) times the values being rounded.
    scale: Integer,
}

/// One root: exact, or an irrational one in an exact bracket. See [`RootCounter::isolate`].
#[derive(Clone, Debug)]
pub(crate) enum Root {
    /// The exact value (root / scale).
    Exact(Rational),
    /// The root of the polynomial (not divided by the scale) lies strictly inside (lo, hi); it
    /// is irrational; `rounded` is the correctly rounded f64 of root / scale.
    Bracket {
        lo: Dyadic,
        hi: Dyadic,
        rounded: f64,
    },
}

impl Root {
    /// The correctly rounded f64 of the value.
    pub(crate) fn rounded(&self) -> f64 {
        match self {
            Root::Exact(q) => rational_to_f64(q),
            Root::Bracket { rounded, .. } => *rounded,
        }
    }
}

/// f64 in increasing order as integers (−0.0 and +0.0 share 0).
fn key(x: f64) -> i128 {
    let b = x.to_bits();
    if b >> 63 == 0 {
        b as i128
    } else {
        -((b & !(1u64 << 63)) as i128)
    }
}

/// The f64 of a [`key`] (+0.0 for 0).
fn unkey(k: i128) -> f64 {
    if k >= 0 {
        f64::from_bits(k as u64)
    } else {
        -f64::from_bits((-k) as u64)
    }
}

impl RootCounter {
    /// The counter of the square-free part of `chain[0]` from its Sturm chain.
    fn new(chain: Vec<IntPoly>, scale: Integer) -> RootCounter {
        let at_minus_inf = sign_changes(chain.iter().map(|p| {
            let lead = p.0[p.degree()].cmp0();
            if p.degree() % 2 == 1 {
                lead.reverse()
            } else {
                lead
            }
        }));
        RootCounter {
            chain,
            at_minus_inf,
            scale,
        }
    }

    /// (number of distinct roots <= x, whether x is a root), for `x` in the polynomial's own
    /// variable (not divided by the scale).
    pub(crate) fn at_most(&self, x: &Dyadic) -> (usize, bool) {
        let signs: Vec<Ordering> = self.chain.iter().map(|p| p.sign_at(x)).collect();
        (
            self.at_minus_inf - sign_changes(signs.iter().copied()),
            signs[0] == Ordering::Equal,
        )
    }

    /// Number of distinct roots < x (polynomial's variable).
    fn below(&self, x: &Dyadic) -> usize {
        let (n, root) = self.at_most(x);
        n - usize::from(root)
    }

    /// Whether the `k`-th smallest root (0-based) divided by the scale rounds to the f64 `f`
    /// under round to nearest, ties to even: it lies in f's rounding interval, whose ends
    /// (midpoints to the neighbours) belong to it when f's significand is even. False for `f`
    /// non-finite or next to an infinity (±f64::MAX).
    fn rounds_to(&self, k: usize, f: f64) -> bool {
        if !(f.next_down().is_finite() && f.next_up().is_finite()) {
            return false;
        }
        let d = Dyadic::of_f64(f);
        let lo = Dyadic::midpoint(&Dyadic::of_f64(f.next_down()), &d).scaled(&self.scale);
        let hi = Dyadic::midpoint(&d, &Dyadic::of_f64(f.next_up())).scaled(&self.scale);
        let even = f.to_bits() & 1 == 0;
        let above_lo = if even {
            self.below(&lo) <= k
        } else {
            self.at_most(&lo).0 <= k
        };
        let below_hi = if even {
            self.at_most(&hi).0 > k
        } else {
            self.below(&hi) > k
        };
        above_lo && below_hi
    }

    /// The correctly rounded f64 of the `k`-th smallest (0-based) root divided by the scale: the
    /// candidate `guess` when [`Self::rounds_to`] certifies it, else [`Self::isolate`]'s. `None`
    /// when the value is beyond ±f64::MAX.
    pub(crate) fn rounded_root(&self, k: usize, guess: f64) -> Option<f64> {
        if self.rounds_to(k, guess) {
            return Some(if guess == 0.0 { 0.0 } else { guess });
        }
        self.isolate(k).map(|r| r.rounded())
    }

    /// Root `k` (0-based, ascending) of the square-free polynomial: exact if it is an integer,
    /// else an exact bracket and the correctly rounded f64 of root / scale. `None` when
    /// root / scale is beyond ±f64::MAX. The polynomial must be monic (as a characteristic
    /// polynomial is), so that a rational root is an integer.
    ///
    /// 1. Bisection over the f64s (as ordered integers): adjacent a < b with root in
    ///    (scale a, scale b].
    /// 2. Bisection over the integers of [floor(scale a), ceil(scale b)]: root in (n - 1, n];
    ///    exact iff p(n) = 0 and n is the (k+1)-th root (otherwise the root is irrational).
    /// 3. An irrational root is not the midpoint of a and b: the count at the midpoint says which
    ///    of a and b is nearest.
    pub(crate) fn isolate(&self, k: usize) -> Option<Root> {
        let l = &self.scale;
        let at_f64 = |x: f64| self.at_most(&Dyadic::of_f64(x).scaled(l)).0;
        let (mut lo, mut hi) = (key(-f64::MAX), key(f64::MAX));
        if at_f64(-f64::MAX) > k || at_f64(f64::MAX) <= k {
            return None;
        }
        while hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            if at_f64(unkey(mid)) > k {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let (a, b) = (unkey(lo), unkey(hi));
        let (la, lb) = (Dyadic::of_f64(a).scaled(l), Dyadic::of_f64(b).scaled(l));
        let (la_q, lb_q) = (la.to_rational(), lb.to_rational());
        let mut ilo = la_q.clone().floor().numer().clone();
        let mut ihi = lb_q.clone().ceil().numer().clone();
        while Integer::from(&ihi - &ilo) > 1 {
            let mid: Integer = Integer::from(&ilo + &ihi) >> 1u32;
            if self.at_most(&Dyadic::int(mid.clone())).0 > k {
                ihi = mid;
            } else {
                ilo = mid;
            }
        }
        let (count, is_root) = self.at_most(&Dyadic::int(ihi.clone()));
        if is_root && count == k + 1 {
            return Some(Root::Exact(Rational::from((ihi, l.clone()))));
        }
        let lo_d = if la_q >= ilo { la } else { Dyadic::int(ilo) };
        let hi_d = if lb_q <= ihi { lb } else { Dyadic::int(ihi) };
        let mid = Dyadic::midpoint(&Dyadic::of_f64(a), &Dyadic::of_f64(b)).scaled(l);
        let rounded = if self.at_most(&mid).0 > k { a } else { b };
        Some(Root::Bracket {
            lo: lo_d,
            hi: hi_d,
            rounded: if rounded == 0.0 { 0.0 } else { rounded },
        })
    }
}

/// Which components of the unit eigenvectors of a symmetric rational 3x3 matrix m with three
/// distinct eigenvalues are exactly zero: `zero[r][k]` for the eigenvalue of ascending rank r and
/// component k. Exact, no eigenvalue needed.
///
/// For a simple eigenvalue lambda, adj(m - lambda Id) is a non-zero multiple of u u^T (u its unit
/// eigenvector), so u_k = 0 exactly when the principal 2x2 minor q_k(lambda) = det(m_(-k) -
/// lambda Id), a monic quadratic, vanishes: lambda is a common root of q_k and the
/// characteristic polynomial p = x^3 - t x^2 + c x - d. Dividing, p = q_k (x - w) + R with R
/// linear. R = 0: q_k divides p, the two eigenvalues other than w are q_k's roots. Otherwise the
/// only possible common root is R's root s, when q_k(s) = 0. The rank of the rational eigenvalue
/// w or s among the three follows exactly from the quadratic p / (x - w): below both of its
/// roots, between them, or above.
pub(crate) fn zero_eigenvector_components(m: &[[Rational; 3]; 3]) -> [[bool; 3]; 3] {
    let t: Rational = (0..3).map(|i| m[i][i].clone()).sum();
    let minor = |i: usize, j: usize| -> Rational {
        Rational::from(&m[i][i] * &m[j][j]) - Rational::from(&m[i][j] * &m[j][i])
    };
    let c = minor(0, 1) + minor(0, 2) + minor(1, 2);
    let d = {
        let cof = |a: usize, b: usize, x: usize, y: usize| {
            Rational::from(&m[a][x] * &m[b][y]) - Rational::from(&m[a][y] * &m[b][x])
        };
        Rational::from(&m[0][0] * &cof(1, 2, 1, 2)) - Rational::from(&m[0][1] * &cof(1, 2, 0, 2))
            + Rational::from(&m[0][2] * &cof(1, 2, 0, 1))
    };
    // The rank (0, 1, 2 ascending) of a rational eigenvalue w: p = (x - w)(x^2 + b x + e).
    let rank_of = |w: &Rational| -> usize {
        let b = Rational::from(w - &t);
        let e = Rational::from(&b * w) + &c;
        let quad = Rational::from(w * w) + Rational::from(&b * w) + &e;
        if quad < 0 {
            1
        } else if Rational::from(w * 2u32) < Rational::from(-&b) {
            0
        } else {
            2
        }
    };
    let mut zero = [[false; 3]; 3];
    for k in 0..3 {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        // q_k = x^2 - s1 x + s0.
        let s1 = Rational::from(&m[i][i] + &m[j][j]);
        let s0 = minor(i, j);
        let w = Rational::from(&t - &s1);
        // R = p - q_k (x - w) = (c - s0 - s1 w) x + (s0 w - d).
        let alpha = Rational::from(&c - &s0) - Rational::from(&s1 * &w);
        let beta = Rational::from(&s0 * &w) - &d;
        if alpha == 0 && beta == 0 {
            let r = rank_of(&w);
            for (rank, z) in zero.iter_mut().enumerate() {
                z[k] = rank != r;
            }
        } else if alpha != 0 {
            let s = -Rational::from(&beta / &alpha);
            let q = Rational::from(&s * &s) - Rational::from(&s1 * &s) + &s0;
            if q == 0 {
                zero[rank_of(&s)][k] = true;
            }
        }
    }
    zero
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::Precision;
    use crate::geometry::mass::jacobi_mpfr;

    fn q(n: i64, d: i64) -> Rational {
        Rational::from((n, d))
    }

    /// The symmetric matrix with upper triangle (m00, m01, m02, m11, m12, m22), as rationals.
    fn sym(upper: [&str; 6]) -> [[Rational; 3]; 3] {
        let u = upper.map(|x| x.parse::<Rational>().expect("a rational"));
        let at = |i: usize, j: usize| {
            let (i, j) = (i.min(j), i.max(j));
            u[i * 3 - i * (i + 1) / 2 + j].clone()
        };
        std::array::from_fn(|i| std::array::from_fn(|j| at(i, j)))
    }

    /// The certified guesses (Jacobi at 512 bits), the bisection path and `isolate` agree, for
    /// positive and for signed simple eigenvalues.
    #[test]
    fn guess_and_bisection_round_alike_for_any_sign() {
        // Positive definite (diagonally dominant), L = 6; then eigenvalues of both signs.
        let positive = sym(["4", "1", "1/2", "2", "0", "7/3"]);
        let signed = sym(["-2", "1", "0", "-3", "1/7", "5/3"]);
        for m in [&positive, &signed] {
            let Eigenvalues::Distinct(counter) = Characteristic::of(m).eigenvalues else {
                panic!("three simple eigenvalues");
            };
            let mut guess: Vec<f64> = jacobi_mpfr(m, Precision(512))
                .0
                .iter()
                .map(|v| v.to_f64())
                .collect();
            guess.sort_by(f64::total_cmp);
            for (k, &g) in guess.iter().enumerate() {
                assert!(counter.rounds_to(k, g));
                assert!(!counter.rounds_to(k, g.next_up()) && !counter.rounds_to(k, g.next_down()));
                assert!(!counter.rounds_to(k, 1.0));
                assert_eq!(counter.rounded_root(k, 1.0), Some(g));
                assert_eq!(counter.isolate(k).map(|r| r.rounded()), Some(g));
            }
        }
    }

    #[test]
    fn repeated_and_integer_eigenvalues_are_exact() {
        // diag(1/2, 1/2, -3): double 1/2, simple -3.
        let d = sym(["1/2", "0", "0", "1/2", "0", "-3"]);
        let c = Characteristic::of(&d);
        assert_eq!(c.l, 2);
        assert!(matches!(
            c.eigenvalues,
            Eigenvalues::Double { ref double, ref simple } if *double == q(1, 2) && *simple == -3
        ));
        let t = sym(["-1/3", "0", "0", "-1/3", "0", "-1/3"]);
        assert!(
            matches!(Characteristic::of(&t).eigenvalues, Eigenvalues::Triple(ref r) if *r == q(-1, 3))
        );
        // Distinct rational eigenvalues -3, -7/10, 1/3: exact roots of A = 30 m.
        let e = sym(["-3", "0", "0", "1/3", "0", "-7/10"]);
        let Eigenvalues::Distinct(counter) = Characteristic::of(&e).eigenvalues else {
            panic!("three simple eigenvalues");
        };
        let roots: Vec<Rational> = (0..3)
            .map(|k| match counter.isolate(k) {
                Some(Root::Exact(x)) => x,
                r => panic!("not exact: {r:?}"),
            })
            .collect();
        assert_eq!(roots, [q(-3, 1), q(-7, 10), q(1, 3)]);
        assert_eq!(counter.rounded_root(1, 0.0), Some(-0.7));
    }

    #[test]
    fn exactly_zero_eigenvector_components_are_found() {
        let q = |n: i64, d: i64| Rational::from((n, d));
        let int = |m: [[i64; 3]; 3]| m.map(|row| row.map(|x| q(x, 1)));
        let (t, f) = (true, false);
        let cases = [
            // diag(1, 2, 3): every axis is a coordinate axis; ascending ranks 0, 1, 2.
            (
                int([[1, 0, 0], [0, 2, 0], [0, 0, 3]]),
                [[f, t, t], [t, f, t], [t, t, f]],
            ),
            // Eigenvalues 1, 3 (axes (1, -1, 0), (1, 1, 0)/sqrt 2) and 5 (z), all rational.
            (
                int([[2, 1, 0], [1, 2, 0], [0, 0, 5]]),
                [[f, f, t], [f, f, t], [t, t, f]],
            ),
            // Irrational eigenvalues 2 -+ sqrt 2 in the xy block (z components exactly zero), 7
            // along z.
            (
                int([[1, 1, 0], [1, 3, 0], [0, 0, 7]]),
                [[f, f, t], [f, f, t], [t, t, f]],
            ),
            // The same with 7 replaced by 2: the rational eigenvalue is in the middle.
            (
                int([[1, 1, 0], [1, 3, 0], [0, 0, 2]]),
                [[f, f, t], [t, t, f], [f, f, t]],
            ),
            // A generic matrix: no zero component.
            (
                [
                    [q(4, 1), q(1, 1), q(2, 1)],
                    [q(1, 1), q(3, 1), q(1, 3)],
                    [q(2, 1), q(1, 3), q(1, 1)],
                ],
                [[f; 3]; 3],
            ),
        ];
        for (m, zero) in cases {
            assert_eq!(super::zero_eigenvector_components(&m), zero, "{m:?}");
        }
    }
}
