//! Certified eigenvalues of a symmetric rational 3x3 matrix, of any sign (exact machinery in
//! `sturm.rs`, shared with `mass.rs`): the spectrum with its exact or bracketed roots, enclosures
//! of the roots at any precision, and the principal stresses and directions.

use super::{OutOfRange, PrincipalStresses, Repeated, Reported};
use crate::exact::Precision;
use crate::exact::interval::Interval;
use crate::exact::num::rational_to_f64;
use crate::geometry::mass::{columns_by_value, jacobi_mpfr};
use crate::geometry::sturm::{
    Characteristic, Dyadic, Eigenvalues, Root, RootCounter, zero_eigenvector_components,
};
use rug::{Float, Integer, Rational};

/// The principal stresses of a symmetric rational matrix ([`crate::geometry::split`]): correctly
/// rounded values, descending; directions in MPFR at `prec`.
pub fn principal_stresses(
    sigma: &[[Rational; 3]; 3],
    prec: Precision,
) -> Result<PrincipalStresses, OutOfRange> {
    principal_of(sigma, &Spectrum::of(sigma)?, prec)
}

/// The correctly rounded f64 of an MPFR value (via its exact rational, so subnormals round once).
pub(super) fn float_to_f64(x: &Float) -> f64 {
    if x.is_infinite() {
        return if x.is_sign_negative() {
            f64::NEG_INFINITY
        } else {
            f64::INFINITY
        };
    }
    rational_to_f64(
        &x.to_rational()
            .expect("no NaN arises from finite rational input"),
    )
}

/// The certified spectrum of a symmetric rational matrix, ascending.
#[derive(Clone, Debug)]
pub(super) struct Spectrum {
    l: Integer,
    counter: Option<RootCounter>,
    pub(super) roots: [Root; 3],
    pub(super) repeated: Repeated,
    /// Bit length of the Gershgorin bound of A: every eigenvalue of A is below 2^scale_bits.
    scale_bits: u32,
}

impl Spectrum {
    pub(super) fn of(m: &[[Rational; 3]; 3]) -> Result<Spectrum, OutOfRange> {
        let Characteristic { l, a, eigenvalues } = Characteristic::of(m);
        let mut bound = Integer::new();
        for row in &a {
            let s: Integer = row.iter().map(|x| Integer::from(x.abs_ref())).sum();
            bound = bound.max(s);
        }
        let scale_bits = bound.significant_bits();
        let (counter, roots, repeated) = match eigenvalues {
            Eigenvalues::Distinct(counter) => {
                let root = |k: usize| counter.isolate(k).ok_or(OutOfRange);
                let roots = [root(0)?, root(1)?, root(2)?];
                (Some(counter), roots, Repeated::None)
            }
            Eigenvalues::Double {
                double: r,
                simple: s,
            } => {
                let (roots, repeated) = if r < s {
                    ([r.clone(), r, s], Repeated::SecondThird)
                } else {
                    ([s, r.clone(), r], Repeated::FirstSecond)
                };
                (None, roots.map(Root::Exact), repeated)
            }
            Eigenvalues::Triple(r) => (
                None,
                [r.clone(), r.clone(), r].map(Root::Exact),
                Repeated::All,
            ),
        };
        Ok(Spectrum {
            l,
            counter,
            roots,
            repeated,
            scale_bits,
        })
    }

    /// The correctly rounded eigenvalues of sigma, descending.
    fn rounded_descending(&self) -> Result<[f64; 3], OutOfRange> {
        let v = [2, 1, 0].map(|k| self.roots[k].rounded());
        if v.iter().all(|x| x.is_finite()) {
            Ok(v)
        } else {
            Err(OutOfRange)
        }
    }

    /// An enclosure `[lo, hi]` of eigenvalue `k` (ascending) of sigma, exact rationals, of width
    /// at most 2^(scale_bits - bits) / L; `exact` when it is a point.
    pub(super) fn enclosure(&mut self, k: usize, bits: u32) -> Enclosure {
        let l = self.l.clone();
        let width = {
            let e = self.scale_bits as i64 - bits as i64;
            let one = Rational::from(1);
            if e >= 0 {
                one << e as u32
            } else {
                one >> (-e) as u32
            }
        };
        let counter = self.counter.as_ref();
        match &mut self.roots[k] {
            Root::Exact(q) => Enclosure::point(q.clone()),
            Root::Bracket { lo, hi, .. } => {
                let counter = counter.expect("brackets come from the counter");
                while hi.to_rational() - lo.to_rational() > width {
                    let mid = Dyadic::midpoint(lo, hi);
                    // The root is irrational: never at `mid`.
                    if counter.at_most(&mid).0 > k {
                        *hi = mid;
                    } else {
                        *lo = mid;
                    }
                }
                Enclosure {
                    lo: lo.to_rational() / &l,
                    hi: hi.to_rational() / &l,
                    exact: false,
                }
            }
        }
    }
}

/// A closed interval of exact rationals; `exact` when it is known to be a point.
#[derive(Clone, Debug)]
pub(super) struct Enclosure {
    pub(super) lo: Rational,
    pub(super) hi: Rational,
    pub(super) exact: bool,
}

impl Enclosure {
    pub(super) fn point(q: Rational) -> Enclosure {
        Enclosure {
            lo: q.clone(),
            hi: q,
            exact: true,
        }
    }
    /// `i` as rationals. Its ends are finite: every enclosure here is of a finite value of
    /// inputs whose ranges the readers bound ([`super::Strength::out_of_range`]: f0, r0 in the f64
    /// range and |alpha| <= [`super::MAX_ABS_ALPHA`] keep f_t inside MPFR's exponent range).
    pub(super) fn of_interval(i: &Interval) -> Enclosure {
        Enclosure {
            lo: i
                .lo
                .to_rational()
                .expect("finite enclosure (bounded inputs)"),
            hi: i
                .hi
                .to_rational()
                .expect("finite enclosure (bounded inputs)"),
            exact: false,
        }
    }
    /// The rounding of the enclosed value, when both ends round alike (rounding is monotone).
    pub(super) fn rounded(&self) -> Option<f64> {
        let (a, b) = (rational_to_f64(&self.lo), rational_to_f64(&self.hi));
        (a == b).then_some(a)
    }
    pub(super) fn report(&self, certified: Option<f64>) -> Reported {
        let mid = Rational::from(&self.lo + &self.hi) / 2u32;
        Reported {
            exact: self.exact.then(|| self.lo.clone()),
            f64: certified.unwrap_or_else(|| rational_to_f64(&mid)),
            correctly_rounded: certified.is_some(),
        }
    }
}

pub(super) fn principal_of(
    sigma: &[[Rational; 3]; 3],
    spectrum: &Spectrum,
    prec: Precision,
) -> Result<PrincipalStresses, OutOfRange> {
    let values = spectrum.rounded_descending()?;
    let p = prec.bits();
    // The unit vector along an exact rational v, each component sign(v_k) sqrt(v_k^2 / |v|^2)
    // from the exact ratio: an exact zero stays zero, and components of equal exact magnitude (in
    // this or another such vector) get identical MPFR values, so that e_I +- e_III cancels
    // exactly where it is exactly zero.
    let mpfr_unit = |v: &[Rational; 3]| -> [Float; 3] {
        let n2: Rational = v.iter().map(|x| Rational::from(x * x)).sum();
        std::array::from_fn(|k| {
            let m = Float::with_val(p, Rational::from(&v[k] * &v[k]) / &n2).sqrt();
            if v[k] < 0 { -m } else { m }
        })
    };
    let axis =
        |k: usize| -> [Rational; 3] { std::array::from_fn(|i| Rational::from(u32::from(i == k))) };
    let mut dirs: [[Float; 3]; 3] = match spectrum.repeated {
        Repeated::None => {
            let (vals, vecs) = jacobi_mpfr(sigma, prec);
            let order = columns_by_value(&vals, true);
            let jacobi: [[Float; 3]; 3] =
                order.map(|col| std::array::from_fn(|row| vecs[row][col].clone()));
            // Exact where exactness is available (the kernel's documentation, "Directions"): a
            // rational eigenvalue has an exact null vector of sigma - lambda Id; an irrational
            // one keeps Jacobi's vector with its exactly zero components (decided exactly) set
            // to zero and the rest renormalised.
            let mut dirs = jacobi;
            let irrational = spectrum
                .roots
                .iter()
                .any(|r| matches!(r, Root::Bracket { .. }));
            let zeros = irrational.then(|| zero_eigenvector_components(sigma));
            for (k, d) in dirs.iter_mut().enumerate() {
                match (&spectrum.roots[2 - k], &zeros) {
                    (Root::Exact(r), _) => *d = mpfr_unit(&null_vector(sigma, r)),
                    (Root::Bracket { .. }, Some(zeros)) => {
                        let zero = zeros[2 - k];
                        if zero.iter().any(|&z| z) {
                            for (x, &z) in d.iter_mut().zip(&zero) {
                                if z {
                                    *x = Float::with_val(p, 0);
                                }
                            }
                            let n2 = d.iter().fold(Float::with_val(p, 0), |acc, x| {
                                acc + Float::with_val(p, x * x)
                            });
                            let norm = n2.sqrt();
                            for x in d.iter_mut() {
                                *x = Float::with_val(p, &*x / &norm);
                            }
                        }
                    }
                    // (`zeros` is computed whenever a root is irrational.)
                    (Root::Bracket { .. }, None) => {}
                }
            }
            dirs
        }
        Repeated::All => [0, 1, 2].map(|k| mpfr_unit(&axis(k))),
        repeated => {
            let Root::Exact(r) = &spectrum.roots[1] else {
                unreachable!("repeated eigenvalues are exact")
            };
            // sigma - r Id has rank one: its non-zero columns are multiples of the simple axis u.
            let shifted = shifted(sigma, r);
            let u: [Rational; 3] = (0..3)
                .map(|j| -> [Rational; 3] { std::array::from_fn(|i| shifted[i][j].clone()) })
                .find(|c| c.iter().any(|x| *x != 0))
                .expect("a repeated pair leaves a simple eigenvalue");
            let k = (0..3)
                .min_by(|&a, &b| u[a].clone().abs().cmp(&u[b].clone().abs()).then(a.cmp(&b)))
                .expect("three components");
            let uu: Rational = u.iter().map(|x| Rational::from(x * x)).sum();
            let t = Rational::from(&u[k] / &uu);
            let w: [Rational; 3] = std::array::from_fn(|i| {
                Rational::from(u32::from(i == k)) - Rational::from(&t * &u[i])
            });
            let v = cross(&u, &w);
            match repeated {
                Repeated::FirstSecond => [mpfr_unit(&w), mpfr_unit(&v), mpfr_unit(&u)],
                _ => [mpfr_unit(&u), mpfr_unit(&v), mpfr_unit(&w)],
            }
        }
    };
    let mut directions = [[0.0f64; 3]; 3];
    for (d, out) in dirs.iter_mut().zip(directions.iter_mut()) {
        let mut f = d.clone().map(|x| float_to_f64(&x));
        if f.iter().find(|x| **x != 0.0).is_some_and(|x| *x < 0.0) {
            for x in d.iter_mut() {
                *x = -x.clone();
            }
            f = f.map(|x| -x);
        }
        *out = f.map(|x| if x == 0.0 { 0.0 } else { x });
    }
    Ok(PrincipalStresses {
        values,
        directions,
        directions_mpfr: dirs,
        repeated: spectrum.repeated,
        precision: prec,
    })
}

/// A non-zero exact null vector of sigma - r Id for a simple rational eigenvalue r: the first
/// non-zero cross product of two of its rows (rank 2).
fn null_vector(sigma: &[[Rational; 3]; 3], r: &Rational) -> [Rational; 3] {
    let rows = shifted(sigma, r);
    [(0, 1), (0, 2), (1, 2)]
        .iter()
        .map(|&(i, j)| cross(&rows[i], &rows[j]))
        .find(|v| v.iter().any(|x| *x != 0))
        .expect("a simple eigenvalue leaves sigma - r Id of rank 2")
}

/// sigma - r Id, exact.
fn shifted(sigma: &[[Rational; 3]; 3], r: &Rational) -> [[Rational; 3]; 3] {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let mut x = sigma[i][j].clone();
            if i == j {
                x -= r;
            }
            x
        })
    })
}

/// The exact cross product u x w.
fn cross(u: &[Rational; 3], w: &[Rational; 3]) -> [Rational; 3] {
    std::array::from_fn(|i| {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        Rational::from(&u[j] * &w[k]) - Rational::from(&u[k] * &w[j])
    })
}
