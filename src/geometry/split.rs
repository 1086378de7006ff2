//! Crushing of one grain (paper section 4): the average stress of its contact forces, the
//! principal stresses, the splitting criterion, the two cutting planes and the four pieces.
//!
//! Definitions (also in `golden/README.md`, op `split`):
//! - **Stress** (paper eq. (2), divided by the grain volume as an average Cauchy stress is):
//!   sigma = (1/V) sym(sum_c l_c F_c^T), l_c = x_c - c (the contact point relative to the grain's
//!   exact centroid), F_c the force acting **on** the grain at x_c, sym(M) = (M + M^T)/2. Tension
//!   is positive: YADE's `PolyhedraSplitter` accumulates the same S = sum F (x_c - x)^T (its
//!   transpose, the same once symmetrised) and divides by V only in the criterion. Exact
//!   rational.
//! - **Principal stresses** sigma_I >= sigma_II >= sigma_III: the eigenvalues of sigma, each the
//!   **correctly rounded** f64 of the exact value. sigma is scaled to an integer matrix
//!   A = L sigma (L the lcm of the denominators); the characteristic polynomial of A is monic with
//!   integer coefficients, so a rational eigenvalue of A is an integer. Repeated eigenvalues are
//!   found exactly from gcd(p, p') (they are rational); three simple ones are isolated with a Sturm
//!   chain evaluated exactly at dyadic points (any sign; the machinery of [`super::sturm`], which
//!   also rounds the principal moments of `mass.rs`), an integer eigenvalue is recognised exactly,
//!   and an irrational one is rounded by locating it between two adjacent f64s and testing it
//!   against their midpoint. No tolerance anywhere.
//! - **Directions**: for three distinct values, the eigenvectors of Jacobi rotations in MPFR at
//!   the case's precision (default 256 bits), rounded to f64 (not certified). For repeated values
//!   the exact rational construction of [`principal_stresses`]: the simple eigenvector u is a
//!   non-zero column of sigma - r Id (r the repeated value); the axis chosen in the repeated
//!   eigenspace u^perp is the projection of the coordinate axis x_k with the smallest |u_k|
//!   (the first such k), x_k - (u_k / |u|^2) u; the third axis is their cross product; all three
//!   equal (hydrostatic): the coordinate axes x, y, z. Each direction is normalised in MPFR and
//!   made to have a positive first non-zero f64 component.
//! - **Criterion** `paper` (eq. (3)): sigma_e = sigma_I - sigma_III / 2; `yade_von_mises`
//!   (YADE's `PolyhedraSplitter`): sigma_e = sqrt(((s1-s2)^2 + (s1-s3)^2 + (s2-s3)^2)/2), whose
//!   square (3 tr(sigma^2) - tr(sigma)^2)/2 is exact. Strength f_t = f0 (r0 / r_eq)^alpha,
//!   r_eq = (3 V / (4 pi))^(1/3) (Lobo-Guerrero and Vallejo's size effect as the paper cites it;
//!   YADE's `getStrength` is alpha = 1, r0 = 1 mm). The grain splits when sigma_e > f_t
//!   (strictly), **decided with certainty**: exact when both sides are rational (alpha = 0 and an
//!   exact sigma_e), otherwise by rigorous enclosures (exact dyadic eigenvalue brackets from the
//!   Sturm chain; f_t by MPFR intervals with directed rounding, pi included) at 64, 128, ...,
//!   [`DECISION_MAX_BITS`] bits until they separate. If they never do, the decision is
//!   [`Decision::Undecided`], never a guess. (sigma_e is algebraic and f_t transcendental when
//!   alpha != 0, so they differ and the refinement terminates in exact arithmetic; the cap only
//!   bounds the work.)
//! - **Planes** (paper section 4): through the centroid, both containing the sigma_II
//!   direction, at 45 degrees to sigma_I and sigma_III: normals n1 = e_I + e_III and
//!   n2 = e_I - e_III, computed in MPFR and rounded component-wise to f64 (exact dyadics); each
//!   plane is n . x - n . c~ = 0 with c~ the correctly rounded f64 of the exact centroid (half an
//!   ulp per coordinate from it), so both planes are exact dyadic planes within rounding (about
//!   1e-16 rad, 1e-16 relative offset) of the ideal ones. Why not the exact centroid: its
//!   denominators are the lcm of every vertex's, thousands of digits for a rotated grain, and
//!   every piece vertex, and every later piece of a piece, would inherit them (a grain crushed
//!   inside the engine went from 60 thousand to 280 thousand digits per shape in two
//!   generations). Written as primitive integers.
//! - **Pieces**: the grain clipped by plane 1 (below: n1 . x + d1 <= 0, above: >= 0), then each
//!   part by plane 2, in the order (below 1, below 2), (below 1, above 2), (above 1, below 2),
//!   (above 1, above 2); exact; `None` for an empty or zero-volume piece.
//!   The planes and pieces are the same for both criteria (YADE cuts along normalize(e_max +-
//!   e_min) too); YADE's 2e-8 m gap between the pieces is not reproduced.
//!
//! See also: [`crate::geometry::mass::jacobi_mpfr`], [`ConvexPolyhedron::clip`].

use super::mass::jacobi_mpfr;
use super::polyhedron::ConvexPolyhedron;
use super::sturm::{Characteristic, Dyadic, Eigenvalues, Root, RootCounter};
use crate::exact::interval::Interval;
use crate::exact::num::rational_to_f64;
use crate::exact::{Plane, Precision};
use rug::float::{Constant, Round};
use rug::ops::Pow;
use rug::{Float, Integer, Rational};
use std::cmp::Ordering;

/// The first precision (bits) of the enclosures behind the split decision and the certified
/// roundings of sigma_e and f_t; doubled until they decide.
pub const DECISION_START_BITS: u32 = 64;

/// The last precision tried (bits): beyond it the decision is reported `undecided` and the
/// roundings as not certified.
pub const DECISION_MAX_BITS: u32 = 16384;

/// The failure criterion (the case field `criterion`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Criterion {
    /// The paper's eq. (3): sigma_e = sigma_I - sigma_III / 2.
    Paper,
    /// YADE's `PolyhedraSplitter`: the von Mises stress of sigma.
    YadeVonMises,
}

impl Criterion {
    /// The name in the case format.
    pub fn label(self) -> &'static str {
        match self {
            Criterion::Paper => "paper",
            Criterion::YadeVonMises => "yade_von_mises",
        }
    }
}

/// The size-dependent strength f_t = f0 (r0 / r_eq)^alpha.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Strength {
    /// f0, Pa (positive). Default 500 MPa, the paper's best fit.
    pub f0: Rational,
    /// r0, m (positive). Default exactly 1/1000 (1 mm, YADE's reference radius).
    pub r0: Rational,
    /// The size exponent alpha (any rational). Default 1.
    pub alpha: Rational,
}

impl Default for Strength {
    fn default() -> Self {
        Strength {
            f0: Rational::from(500_000_000),
            r0: Rational::from((1, 1000)),
            alpha: Rational::from(1),
        }
    }
}

/// One contact force on the grain.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ContactLoad {
    /// The point of application (m).
    pub point: [Rational; 3],
    /// The force acting on the grain there (N).
    pub force: [Rational; 3],
}

/// Which principal stresses coincide (exactly).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Repeated {
    /// Three distinct values.
    None,
    /// sigma_I = sigma_II > sigma_III.
    FirstSecond,
    /// sigma_I > sigma_II = sigma_III.
    SecondThird,
    /// All three equal (hydrostatic).
    All,
}

impl Repeated {
    /// The label written in results.
    pub fn label(self) -> &'static str {
        match self {
            Repeated::None => "none",
            Repeated::FirstSecond => "I=II",
            Repeated::SecondThird => "II=III",
            Repeated::All => "I=II=III",
        }
    }
}

/// The principal stresses and directions.
#[derive(Clone, Debug)]
pub struct PrincipalStresses {
    /// sigma_I >= sigma_II >= sigma_III, each correctly rounded.
    pub values: [f64; 3],
    /// Unit directions (row k belongs to value k), MPFR rounded to f64.
    pub directions: [[f64; 3]; 3],
    /// The MPFR directions before rounding (same signs as `directions`).
    pub directions_mpfr: [[Float; 3]; 3],
    /// Which values coincide.
    pub repeated: Repeated,
    /// The MPFR precision of the directions.
    pub precision: Precision,
}

/// A scalar reported as an f64, with how it relates to the exact value.
#[derive(Clone, Debug, PartialEq)]
pub struct Reported {
    /// The exact value when it is rational.
    pub exact: Option<Rational>,
    /// The f64: the correctly rounded exact value when `correctly_rounded`, else the nearest f64
    /// to the midpoint of its enclosure at [`DECISION_MAX_BITS`] bits.
    pub f64: f64,
    /// Whether `f64` is certified to be the correctly rounded exact value.
    pub correctly_rounded: bool,
}

/// The outcome of the criterion.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Decision {
    /// sigma_e > f_t, certified.
    Split,
    /// sigma_e <= f_t, certified.
    Intact,
    /// The enclosures did not separate at [`DECISION_MAX_BITS`] bits.
    Undecided,
}

/// Everything the `split` op reports about a loaded grain.
#[derive(Clone, Debug)]
pub struct SplitAnalysis {
    /// Exact volume of the grain.
    pub volume: Rational,
    /// Exact centroid of the grain.
    pub centroid: [Rational; 3],
    /// The exact symmetric stress tensor (Pa).
    pub stress: [[Rational; 3]; 3],
    /// Principal stresses and directions.
    pub principal: PrincipalStresses,
    /// The criterion's equivalent stress sigma_e (Pa).
    pub sigma_e: Reported,
    /// The strength f_t (Pa).
    pub f_t: Reported,
    /// Whether the grain splits.
    pub decision: Decision,
    /// The two cutting planes (also when the grain does not split).
    pub planes: [Plane; 2],
    /// The four pieces, in the documented order, when the decision is [`Decision::Split`].
    pub pieces: Option<[Option<ConvexPolyhedron>; 4]>,
}

/// A value beyond the f64 range (an eigenvalue of magnitude above f64::MAX).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OutOfRange;

/// The load moment M = sym(sum_c l_c F_c^T), l_c = point - reference: YADE's `PolyhedraSplitter`
/// S (symmetrised), the stress times the volume when `reference` is the centroid. Exact.
pub fn load_moment(reference: &[Rational; 3], loads: &[ContactLoad]) -> [[Rational; 3]; 3] {
    let mut s: [[Rational; 3]; 3] = Default::default();
    for c in loads {
        let l: [Rational; 3] = std::array::from_fn(|i| Rational::from(&c.point[i] - &reference[i]));
        for (row, li) in s.iter_mut().zip(&l) {
            for (x, fj) in row.iter_mut().zip(&c.force) {
                *x += Rational::from(li * fj);
            }
        }
    }
    std::array::from_fn(|i| std::array::from_fn(|j| Rational::from(&s[i][j] + &s[j][i]) / 2u32))
}

/// The average stress sigma = (1/V) sym(sum_c l_c F_c^T), l_c = point - centroid: exact.
/// `volume` must be positive.
pub fn grain_stress(
    volume: &Rational,
    centroid: &[Rational; 3],
    loads: &[ContactLoad],
) -> [[Rational; 3]; 3] {
    load_moment(centroid, loads).map(|row| row.map(|x| x / volume))
}

/// The crushing check of a body inside the engine ([`check`]).
#[derive(Clone, Debug)]
pub struct Check {
    /// Whether the body splits.
    pub decision: Decision,
    /// sigma_e (Pa).
    pub sigma_e: Reported,
    /// f_t (Pa).
    pub f_t: Reported,
    /// The two cutting planes through the reference point.
    pub planes: [Plane; 2],
}

/// The engine's crushing check of a body of exact `volume` under `loads`, with the stress taken
/// about `reference` (the body's f64 position, within rounding of its exact centroid; module
/// documentation of [`crate::dem::crush`]): the same certified decision as [`split`], but the
/// spectrum is that of the load moment M (small numbers: f64 inputs) and every enclosure is
/// divided by the volume exactly, so the big rational volume and centroid of a rotated or cut
/// shape never enter the characteristic polynomial. The planes pass through `reference`.
pub fn check(
    volume: &Rational,
    reference: &[Rational; 3],
    loads: &[ContactLoad],
    criterion: Criterion,
    strength: &Strength,
    prec: Precision,
) -> Result<Check, OutOfRange> {
    let moment = load_moment(reference, loads);
    let mut spectrum = Spectrum::of(&moment)?;
    let principal = principal_of(&moment, &spectrum, prec)?;
    let planes = splitting_planes(&principal.directions_mpfr, reference);
    let scale = Rational::from(volume.recip_ref());
    let (decision, sigma_e, f_t) =
        decide(&mut spectrum, &moment, &scale, volume, criterion, strength);
    Ok(Check {
        decision,
        sigma_e,
        f_t,
        planes,
    })
}

/// The paper's crushing analysis of `grain` under `loads` (module documentation): stress,
/// principal stresses, certified decision, planes and, if it splits, the four pieces.
pub fn split(
    grain: &ConvexPolyhedron,
    loads: &[ContactLoad],
    criterion: Criterion,
    strength: &Strength,
    prec: Precision,
) -> Result<SplitAnalysis, OutOfRange> {
    let (volume, centroid) = grain.volume_centroid();
    let stress = grain_stress(&volume, &centroid, loads);
    let mut spectrum = Spectrum::of(&stress)?;
    let principal = principal_of(&stress, &spectrum, prec)?;
    let through = centroid
        .clone()
        .map(|x| Rational::from_f64(rational_to_f64(&x)).expect("finite"));
    let planes = splitting_planes(&principal.directions_mpfr, &through);
    let one = Rational::from(1);
    let (decision, sigma_e, f_t) =
        decide(&mut spectrum, &stress, &one, &volume, criterion, strength);
    let pieces = (decision == Decision::Split).then(|| quarter(grain, &planes));
    Ok(SplitAnalysis {
        volume,
        centroid,
        stress,
        principal,
        sigma_e,
        f_t,
        decision,
        planes,
        pieces,
    })
}

/// The four pieces of `grain` cut by `planes[0]` then `planes[1]`: (below, below), (below,
/// above), (above, below), (above, above); exact, `None` for an empty or zero-volume piece.
pub fn quarter(grain: &ConvexPolyhedron, planes: &[Plane; 2]) -> [Option<ConvexPolyhedron>; 4] {
    let (below, above) = grain.clip(&planes[0]);
    let second = |p: Option<ConvexPolyhedron>| match p {
        Some(p) => p.clip(&planes[1]),
        None => (None, None),
    };
    let (bb, ba) = second(below);
    let (ab, aa) = second(above);
    [bb, ba, ab, aa]
}

/// The principal stresses of a symmetric rational matrix (module documentation): correctly
/// rounded values, descending; directions in MPFR at `prec`.
pub fn principal_stresses(
    sigma: &[[Rational; 3]; 3],
    prec: Precision,
) -> Result<PrincipalStresses, OutOfRange> {
    principal_of(sigma, &Spectrum::of(sigma)?, prec)
}

/// The two splitting planes through the point `through` (the op uses the f64-rounded centroid)
/// from the MPFR principal directions (rows e_I, e_II, e_III): normals e_I + e_III and
/// e_I - e_III rounded component-wise to f64.
pub fn splitting_planes(directions: &[[Float; 3]; 3], through: &[Rational; 3]) -> [Plane; 2] {
    let plane = |sign: bool| {
        let n: [Rational; 3] = std::array::from_fn(|k| {
            let p = directions[0][k].prec().max(directions[2][k].prec());
            let x = if sign {
                Float::with_val(p, &directions[0][k] + &directions[2][k])
            } else {
                Float::with_val(p, &directions[0][k] - &directions[2][k])
            };
            Rational::from_f64(float_to_f64(&x)).expect("unit vectors are finite")
        });
        let mut d = Rational::new();
        for k in 0..3 {
            d -= Rational::from(&n[k] * &through[k]);
        }
        Plane::from_rationals(&[n[0].clone(), n[1].clone(), n[2].clone(), d])
            .expect("|e_I +- e_III| is about sqrt 2")
    };
    [plane(true), plane(false)]
}

/// The correctly rounded f64 of an MPFR value (via its exact rational, so subnormals round once).
fn float_to_f64(x: &Float) -> f64 {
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

// ------------------------------------------------------------------------------------------
// Certified eigenvalues of a symmetric rational 3x3 matrix, of any sign (exact machinery in
// `sturm.rs`, shared with `mass.rs`).

/// The certified spectrum of a symmetric rational matrix, ascending.
#[derive(Clone, Debug)]
struct Spectrum {
    l: Integer,
    counter: Option<RootCounter>,
    roots: [Root; 3],
    repeated: Repeated,
    /// Bit length of the Gershgorin bound of A: every eigenvalue of A is below 2^scale_bits.
    scale_bits: u32,
}

impl Spectrum {
    fn of(m: &[[Rational; 3]; 3]) -> Result<Spectrum, OutOfRange> {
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
    fn enclosure(&mut self, k: usize, bits: u32) -> Enclosure {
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
struct Enclosure {
    lo: Rational,
    hi: Rational,
    exact: bool,
}

impl Enclosure {
    fn point(q: Rational) -> Enclosure {
        Enclosure {
            lo: q.clone(),
            hi: q,
            exact: true,
        }
    }
    fn of_interval(i: &Interval) -> Enclosure {
        Enclosure {
            lo: i.lo.to_rational().expect("finite enclosure"),
            hi: i.hi.to_rational().expect("finite enclosure"),
            exact: false,
        }
    }
    /// The rounding of the enclosed value, when both ends round alike (rounding is monotone).
    fn rounded(&self) -> Option<f64> {
        let (a, b) = (rational_to_f64(&self.lo), rational_to_f64(&self.hi));
        (a == b).then_some(a)
    }
    fn report(&self, certified: Option<f64>) -> Reported {
        let mid = Rational::from(&self.lo + &self.hi) / 2u32;
        Reported {
            exact: self.exact.then(|| self.lo.clone()),
            f64: certified.unwrap_or_else(|| rational_to_f64(&mid)),
            correctly_rounded: certified.is_some(),
        }
    }
}

fn principal_of(
    sigma: &[[Rational; 3]; 3],
    spectrum: &Spectrum,
    prec: Precision,
) -> Result<PrincipalStresses, OutOfRange> {
    let values = spectrum.rounded_descending()?;
    let p = prec.bits();
    let mpfr_unit = |v: &[Rational; 3]| -> [Float; 3] {
        let n2: Rational = v.iter().map(|x| Rational::from(x * x)).sum();
        let norm = Float::with_val(p, &n2).sqrt();
        std::array::from_fn(|k| Float::with_val(p, &v[k]) / &norm)
    };
    let axis =
        |k: usize| -> [Rational; 3] { std::array::from_fn(|i| Rational::from(u32::from(i == k))) };
    let cross = |u: &[Rational; 3], w: &[Rational; 3]| -> [Rational; 3] {
        std::array::from_fn(|i| {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            Rational::from(&u[j] * &w[k]) - Rational::from(&u[k] * &w[j])
        })
    };
    let mut dirs: [[Float; 3]; 3] = match spectrum.repeated {
        Repeated::None => {
            let (vals, vecs) = jacobi_mpfr(sigma, prec);
            let mut order = [0usize, 1, 2];
            order.sort_by(|&x, &y| {
                vals[y]
                    .partial_cmp(&vals[x])
                    .unwrap_or(Ordering::Equal)
                    .then(x.cmp(&y))
            });
            order.map(|col| std::array::from_fn(|row| vecs[row][col].clone()))
        }
        Repeated::All => [0, 1, 2].map(|k| mpfr_unit(&axis(k))),
        repeated => {
            let Root::Exact(r) = &spectrum.roots[1] else {
                unreachable!("repeated eigenvalues are exact")
            };
            // sigma - r Id has rank one: its non-zero columns are multiples of the simple axis u.
            let u: [Rational; 3] = (0..3)
                .map(|j| -> [Rational; 3] {
                    std::array::from_fn(|i| {
                        let mut x = sigma[i][j].clone();
                        if i == j {
                            x -= r;
                        }
                        x
                    })
                })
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

/// The equivalent stress of `criterion` enclosed at `bits`, for the matrix `scale` m (`scale` >
/// 0, `spectrum` that of m, `von_mises_squared` that of `scale` m).
fn equivalent_enclosure(
    spectrum: &mut Spectrum,
    scale: &Rational,
    criterion: Criterion,
    von_mises_squared: &Rational,
    bits: u32,
) -> Enclosure {
    match criterion {
        Criterion::Paper => {
            let (s3, s1) = (spectrum.enclosure(0, bits), spectrum.enclosure(2, bits));
            Enclosure {
                lo: (&s1.lo - Rational::from(&s3.hi / 2u32)) * scale,
                hi: (&s1.hi - Rational::from(&s3.lo / 2u32)) * scale,
                exact: s1.exact && s3.exact,
            }
        }
        Criterion::YadeVonMises => {
            let q = von_mises_squared;
            if q.numer().is_perfect_square() && q.denom().is_perfect_square() {
                let n = q.numer().clone().sqrt();
                let d = q.denom().clone().sqrt();
                Enclosure::point(Rational::from((n, d)))
            } else {
                Enclosure::of_interval(&Interval::from_rational(q, Precision(bits)).sqrt())
            }
        }
    }
}

/// The certified decision sigma_e > f_t and the reported sigma_e and f_t, for the stress
/// sigma = `scale` m (`scale` > 0; `spectrum` is that of m).
fn decide(
    spectrum: &mut Spectrum,
    m: &[[Rational; 3]; 3],
    scale: &Rational,
    volume: &Rational,
    criterion: Criterion,
    strength: &Strength,
) -> (Decision, Reported, Reported) {
    // (3 tr(sigma^2) - tr(sigma)^2) / 2 = ((s1-s2)^2 + (s1-s3)^2 + (s2-s3)^2) / 2, exact.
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
    let mut bits = DECISION_START_BITS;
    let mut decision = None;
    loop {
        let se = equivalent_enclosure(spectrum, scale, criterion, &vm2, bits);
        let ft = strength_enclosure(volume, strength, bits);
        if decision.is_none() {
            decision = if se.exact && ft.exact {
                Some(se.lo > ft.lo)
            } else if se.lo > ft.hi {
                Some(true)
            } else if se.hi < ft.lo {
                Some(false)
            } else {
                None
            };
        }
        let (se_r, ft_r) = (se.rounded(), ft.rounded());
        let done = decision.is_some() && se_r.is_some() && ft_r.is_some();
        if done || bits >= DECISION_MAX_BITS {
            let d = match decision {
                Some(true) => Decision::Split,
                Some(false) => Decision::Intact,
                None => Decision::Undecided,
            };
            return (d, se.report(se_r), ft.report(ft_r));
        }
        bits *= 2;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::Point;

    fn q(n: i64, d: i64) -> Rational {
        Rational::from((n, d))
    }

    fn boxp(a: [i64; 3], b: [i64; 3]) -> ConvexPolyhedron {
        let pts: Vec<Point> = (0..8)
            .map(|i| {
                let c: [Rational; 3] = std::array::from_fn(|k| {
                    Rational::from(if i >> k & 1 == 1 { b[k] } else { a[k] })
                });
                Point::from_rationals(&c)
            })
            .collect();
        ConvexPolyhedron::from_points(&pts).unwrap()
    }

    fn load(p: [Rational; 3], f: [Rational; 3]) -> ContactLoad {
        ContactLoad { point: p, force: f }
    }

    fn ints(v: [i64; 3]) -> [Rational; 3] {
        v.map(Rational::from)
    }

    /// Exact volume and first moment of the pieces equal the parent's.
    fn assert_additive(parent: &ConvexPolyhedron, pieces: &[Option<ConvexPolyhedron>; 4]) {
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
        let p = Rational::from(1_000_000);
        let loads = [
            load(ints([2, 1, 1]), [-p.clone(), q(0, 1), q(0, 1)]),
            load(ints([0, 1, 1]), [p.clone(), q(0, 1), q(0, 1)]),
        ];
        let strength = Strength {
            f0: Rational::from(100_000),
            r0: Rational::from(1),
            alpha: Rational::from(0),
        };
        let s = split(
            &cube,
            &loads,
            Criterion::Paper,
            &strength,
            Precision::default(),
        )
        .unwrap();
        assert_eq!(s.stress[0][0], Rational::from(-250_000));
        assert_eq!(s.principal.values, [0.0, 0.0, -250_000.0]);
        assert_eq!(s.principal.repeated, Repeated::FirstSecond);
        assert_eq!(s.sigma_e.exact, Some(Rational::from(125_000)));
        assert!(s.sigma_e.correctly_rounded && s.f_t.correctly_rounded);
        assert_eq!(s.decision, Decision::Split);
        // e_III = x; the axis of the pair: the projection of y (smallest |u_k|, first).
        assert_eq!(
            s.principal.directions,
            [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]
        );
        let pl = |c: [i64; 4]| Plane::from_integers(c.map(Integer::from)).unwrap();
        assert_eq!(s.planes, [pl([1, 1, 0, -2]), pl([-1, 1, 0, 0])]);
        let pieces = s.pieces.unwrap();
        assert!(
            pieces
                .iter()
                .all(|p| p.as_ref().unwrap().volume_centroid().0 == 2)
        );
        assert_additive(&cube, &pieces);
        // von Mises of a uniaxial stress is its magnitude.
        let vm = split(
            &cube,
            &loads,
            Criterion::YadeVonMises,
            &strength,
            Precision::default(),
        )
        .unwrap();
        assert_eq!(vm.sigma_e.exact, Some(Rational::from(250_000)));
        // At the threshold exactly (f0 = sigma_e, alpha = 0): not strictly above.
        let tie = Strength {
            f0: Rational::from(125_000),
            ..strength.clone()
        };
        let t = split(&cube, &loads, Criterion::Paper, &tie, Precision::default()).unwrap();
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
            let s = split(
                &b,
                &loads,
                Criterion::Paper,
                &Strength::default(),
                Precision::default(),
            )
            .unwrap();
            assert_eq!(s.decision, want, "factor {factor}");
            assert!(s.f_t.correctly_rounded && s.f_t.exact.is_none());
            assert!((s.f_t.f64 - f_t).abs() < 1e-9 * f_t);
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
        let s = split(
            &cube,
            &loads,
            Criterion::Paper,
            &Strength::default(),
            Precision::default(),
        )
        .unwrap();
        assert_eq!(s.principal.values, [3.0, 3.0, 3.0]);
        assert_eq!(s.principal.repeated, Repeated::All);
        let pl = |c: [i64; 4]| Plane::from_integers(c.map(Integer::from)).unwrap();
        assert_eq!(s.planes, [pl([1, 0, 1, -1]), pl([1, 0, -1, 0])]);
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
        let s = split(&g, &loads, Criterion::Paper, &weak, Precision::default()).unwrap();
        assert_eq!(s.decision, Decision::Split);
        let c = Point::from_rationals(
            &s.centroid
                .clone()
                .map(|x| Rational::from_f64(rational_to_f64(&x)).unwrap()),
        );
        let n: Vec<[f64; 3]> = s
            .planes
            .iter()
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
        let s = split(
            &cube,
            &loads,
            Criterion::Paper,
            &Strength::default(),
            Precision::default(),
        )
        .unwrap();
        assert_eq!(s.decision, Decision::Undecided);
        assert!(s.pieces.is_none());
        assert!(s.sigma_e.correctly_rounded && s.f_t.correctly_rounded);
        assert_eq!(s.sigma_e.f64, s.f_t.f64);
    }

    #[test]
    fn pieces_of_a_plane_missing_the_grain_are_null() {
        let cube = boxp([0, 0, 0], [1, 1, 1]);
        let pl = |c: [i64; 4]| Plane::from_integers(c.map(Integer::from)).unwrap();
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
}
