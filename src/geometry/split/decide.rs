//! The certified split decision: enclosures of the criterion's stress and of the strength at
//! growing precision until they separate, and the outcome of each criterion.

use super::cut::Axis;
use super::spectrum::{Enclosure, Spectrum};
use super::{
    Criterion, DECISION_MAX_BITS, DECISION_START_BITS, Decision, Mode, NormalTest, Repeated,
    Reported, Splitting, Strength,
};
use crate::exact::Precision;
use crate::exact::interval::Interval;
use rug::float::{Constant, Round};
use rug::ops::Pow;
use rug::{Float, Rational};

/// An enclosure of f_t = f0 (r0 / r_eq)^alpha, r_eq = (3 V / (4 pi))^(1/3), at `bits`: exact when
/// alpha = 0, else MPFR with every operation rounded outward (x^a is monotone in x and in a, so
/// its extremes over a box of (x, a) are at the corners).
fn strength_enclosure(volume: &Rational, s: &Strength, bits: u32) -> Enclosure {
    if s.alpha == 0 {
        return Enclosure::point(s.f0.clone());
    }
    let prec = Precision(bits);
    let p = bits;
    let pi = Interval {
        lo: Float::with_val_round(p, Constant::Pi, Round::Down).0,
        hi: Float::with_val_round(p, Constant::Pi, Round::Up).0,
    };
    let three_v = Interval::from_rational(&Rational::from(volume * 3u32), prec);
    let four_pi = pi.mul(&Interval::from_rational(&Rational::from(4), prec));
    let x = three_v.div_positive(&four_pi).expect("pi > 0");
    let r_eq = Interval {
        lo: Float::with_val_round(p, x.lo.cbrt_ref(), Round::Down).0,
        hi: Float::with_val_round(p, x.hi.cbrt_ref(), Round::Up).0,
    };
    let q = Interval::from_rational(&s.r0, prec)
        .div_positive(&r_eq)
        .expect("the volume is positive");
    let a = Interval::from_rational(&s.alpha, prec);
    let corners = [
        (&q.lo, &a.lo),
        (&q.lo, &a.hi),
        (&q.hi, &a.lo),
        (&q.hi, &a.hi),
    ];
    let lo = corners
        .iter()
        .map(|(x, y)| Float::with_val_round(p, (*x).pow(*y), Round::Down).0)
        .reduce(|u, v| if v < u { v } else { u })
        .expect("four corners");
    let hi = corners
        .iter()
        .map(|(x, y)| Float::with_val_round(p, (*x).pow(*y), Round::Up).0)
        .reduce(|u, v| if v > u { v } else { u })
        .expect("four corners");
    let f = Interval { lo, hi }.mul(&Interval::from_rational(&s.f0, prec));
    Enclosure::of_interval(&f)
}

/// f_t of `s` for a grain of `volume`, enclosed at any precision.
fn strength_at<'a>(volume: &'a Rational, s: &'a Strength) -> impl FnMut(u32) -> Enclosure + 'a {
    move |bits| strength_enclosure(volume, s, bits)
}

/// sigma_e = sigma_I - sigma_III / 2 of the matrix `scale` m enclosed at `bits`.
fn paper_enclosure(spectrum: &mut Spectrum, scale: &Rational, bits: u32) -> Enclosure {
    let (s3, s1) = (spectrum.enclosure(0, bits), spectrum.enclosure(2, bits));
    Enclosure {
        lo: (&s1.lo - Rational::from(&s3.hi / 2u32)) * scale,
        hi: (&s1.hi - Rational::from(&s3.lo / 2u32)) * scale,
        exact: s1.exact && s3.exact,
    }
}

/// The von Mises stress sqrt(q) enclosed at `bits` (`q` its exact square): a point when q is
/// the square of a rational.
fn von_mises_enclosure(q: &Rational, bits: u32) -> Enclosure {
    if q.numer().is_perfect_square() && q.denom().is_perfect_square() {
        let n = q.numer().clone().sqrt();
        let d = q.denom().clone().sqrt();
        Enclosure::point(Rational::from((n, d)))
    } else {
        Enclosure::of_interval(&Interval::from_rational(q, Precision(bits)).sqrt())
    }
}

/// tau_max = (sigma_I - sigma_III) / 2 of the matrix `scale` m enclosed at `bits` (rational
/// exactly when both eigenvalues are: a rational difference of two roots of an irreducible
/// cubic is zero).
fn tau_enclosure(spectrum: &mut Spectrum, scale: &Rational, bits: u32) -> Enclosure {
    let (s3, s1) = (spectrum.enclosure(0, bits), spectrum.enclosure(2, bits));
    Enclosure {
        lo: Rational::from(&s1.lo - &s3.hi) / 2u32 * scale,
        hi: Rational::from(&s1.hi - &s3.lo) / 2u32 * scale,
        exact: s1.exact && s3.exact,
    }
}

/// sigma_n = max(|sigma_I|, |sigma_III|) = max(sigma_I, -sigma_III) (the largest magnitude of
/// the three) of `scale` m enclosed at `bits`; a point interval pins the value exactly.
fn normal_enclosure(spectrum: &mut Spectrum, scale: &Rational, bits: u32) -> Enclosure {
    let (s3, s1) = (spectrum.enclosure(0, bits), spectrum.enclosure(2, bits));
    let lo = Rational::from(-&s3.hi).max(s1.lo) * scale;
    let hi = Rational::from(-&s3.lo).max(s1.hi) * scale;
    Enclosure {
        exact: lo == hi,
        lo,
        hi,
    }
}

/// Certifies x > y for two values given by enclosures at any precision (`x(bits)`, `y(bits)`),
/// and their correctly rounded f64s: precisions 64, 128, ..., [`DECISION_MAX_BITS`] until the
/// decision and both roundings are certain. `None`: undecided at the cap.
fn certified_greater(
    mut x: impl FnMut(u32) -> Enclosure,
    mut y: impl FnMut(u32) -> Enclosure,
) -> (Option<bool>, Reported, Reported) {
    let mut bits = DECISION_START_BITS;
    let mut decision = None;
    loop {
        let (a, b) = (x(bits), y(bits));
        if decision.is_none() {
            decision = if a.exact && b.exact {
                Some(a.lo > b.lo)
            } else if a.lo > b.hi {
                Some(true)
            } else if a.hi < b.lo {
                Some(false)
            } else {
                None
            };
        }
        let (ar, br) = (a.rounded(), b.rounded());
        let done = decision.is_some() && ar.is_some() && br.is_some();
        if done || bits >= DECISION_MAX_BITS {
            return (decision, a.report(ar), b.report(br));
        }
        bits *= 2;
    }
}

/// Which of sigma_I and sigma_III has the larger magnitude (m's eigenvalues, `tau_max`'s
/// normal test): the sign of sigma_I + sigma_III = tr(m) - sigma_II, exact when sigma_II is
/// rational, else decided by refining sigma_II's bracket (it is irrational, tr rational: they
/// differ). `Axis::Third` on a tie |sigma_I| = |sigma_III| (sigma_I = -sigma_III, or all three
/// equal): what YADE's ascending eigenvalues and Eigen's first maximum pick. `None`: undecided
/// at [`DECISION_MAX_BITS`].
fn larger_magnitude(spectrum: &mut Spectrum, m: &[[Rational; 3]; 3]) -> Option<Axis> {
    if spectrum.repeated == Repeated::All {
        return Some(Axis::Third);
    }
    let tr = Rational::from(&m[0][0] + &m[1][1]) + &m[2][2];
    let mut bits = DECISION_START_BITS;
    loop {
        let e = spectrum.enclosure(1, bits);
        if e.exact {
            return Some(if tr > e.lo { Axis::First } else { Axis::Third });
        }
        if e.hi < tr {
            return Some(Axis::First);
        }
        if e.lo > tr {
            return Some(Axis::Third);
        }
        if bits >= DECISION_MAX_BITS {
            return None;
        }
        bits *= 2;
    }
}

/// What [`decide`] found.
pub(super) struct Outcome {
    pub(super) decision: Decision,
    pub(super) sigma_e: Reported,
    pub(super) f_t: Option<Reported>,
    pub(super) normal: Option<NormalTest>,
    pub(super) mode: Option<Mode>,
    /// The normal of a `tau_max` cut.
    axis: Option<Axis>,
    /// (equivalent stress, strength) of the test that decided ([`super::Check`]).
    deciding: (Reported, Reported),
}

impl Outcome {
    pub(super) fn tie_side(&self) -> Option<Axis> {
        self.axis
    }
    pub(super) fn deciding(&self) -> (Reported, Reported) {
        self.deciding.clone()
    }
}

fn decision_of(d: Option<bool>) -> Decision {
    match d {
        Some(true) => Decision::Split,
        Some(false) => Decision::Intact,
        None => Decision::Undecided,
    }
}

/// The certified decision of `splitting`'s criterion and the reported values, for the stress
/// sigma = `scale` m (`scale` > 0; `spectrum` is that of m).
pub(super) fn decide(
    spectrum: &mut Spectrum,
    m: &[[Rational; 3]; 3],
    scale: &Rational,
    volume: &Rational,
    splitting: &Splitting,
) -> Outcome {
    let strength = &splitting.strength;
    let f = |s| strength_at(volume, s);
    match splitting.criterion {
        Criterion::Paper | Criterion::YadeVonMises => {
            let (d, se, ft) = if splitting.criterion == Criterion::Paper {
                certified_greater(|b| paper_enclosure(spectrum, scale, b), f(strength))
            } else {
                // (3 tr(sigma^2) - tr(sigma)^2) / 2 = ((s1-s2)^2 + (s1-s3)^2 + (s2-s3)^2) / 2.
                let mut tr = Rational::new();
                let mut sq = Rational::new();
                for (i, row) in m.iter().enumerate() {
                    tr += &row[i];
                    for x in row {
                        sq += Rational::from(x * x);
                    }
                }
                let vm2 = (Rational::from(&sq * 3u32) - Rational::from(&tr * &tr)) / 2u32
                    * Rational::from(scale * scale);
                certified_greater(|b| von_mises_enclosure(&vm2, b), f(strength))
            };
            Outcome {
                decision: decision_of(d),
                deciding: (se.clone(), ft.clone()),
                sigma_e: se,
                f_t: Some(ft),
                normal: None,
                mode: None,
                axis: None,
            }
        }
        Criterion::TauMax => {
            let shear = splitting
                .shear_strength
                .as_ref()
                .map(|s| certified_greater(|b| tau_enclosure(spectrum, scale, b), f(s)));
            let tau = match &shear {
                Some((_, t, _)) => t.clone(),
                None => {
                    let zero = |_| Enclosure::point(Rational::new());
                    certified_greater(|b| tau_enclosure(spectrum, scale, b), zero).1
                }
            };
            let (dn, sn, fnn) =
                certified_greater(|b| normal_enclosure(spectrum, scale, b), f(strength));
            let normal = NormalTest {
                sigma_n: sn.clone(),
                f_n: fnn.clone(),
            };
            let (decision, mode, axis, deciding) = match &shear {
                Some((Some(true), t, ft)) => (
                    Decision::Split,
                    Some(Mode::Shear),
                    Some(Axis::Sum),
                    (t.clone(), ft.clone()),
                ),
                Some((None, t, ft)) => (Decision::Undecided, None, None, (t.clone(), ft.clone())),
                _ => match dn {
                    Some(true) => match larger_magnitude(spectrum, m) {
                        Some(a) => (Decision::Split, Some(Mode::Normal), Some(a), (sn, fnn)),
                        None => (Decision::Undecided, None, None, (sn, fnn)),
                    },
                    d => (decision_of(d), None, None, (sn, fnn)),
                },
            };
            Outcome {
                decision,
                sigma_e: tau,
                f_t: shear.map(|(_, _, ft)| ft),
                normal: Some(normal),
                mode,
                axis,
                deciding,
            }
        }
    }
}
