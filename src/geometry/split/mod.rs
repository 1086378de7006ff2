//! Crushing of one grain (paper section 4): the average stress of its contact forces, the
//! principal stresses, the splitting criterion (the paper's, or YADE's `PolyhedraSplitter` and
//! `SplitPolyTauMax`), the cutting planes, YADE's gap and the pieces.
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
//!   chain evaluated exactly at dyadic points (any sign; the machinery of `super::sturm`, which
//!   also rounds the principal moments of `mass.rs`), an integer eigenvalue is recognised exactly,
//!   and an irrational one is rounded by locating it between two adjacent f64s and testing it
//!   against their midpoint. No tolerance anywhere.
//! - **Directions**: for three distinct values, a rational eigenvalue's exact null vector of
//!   sigma - r Id (`null_vector`), an irrational one's eigenvector of Jacobi rotations in MPFR at
//!   the case's precision (default 256 bits) with its exactly zero components set to zero
//!   (`zero_eigenvector_components`, exact) and renormalised; rounded to f64 (Jacobi's non-zero
//!   components are not certified). For repeated values
//!   the exact rational construction of [`principal_stresses`]: the simple eigenvector u is a
//!   non-zero column of sigma - r Id (r the repeated value); the axis chosen in the repeated
//!   eigenspace u^perp is the projection of the coordinate axis x_k with the smallest |u_k|
//!   (the first such k), x_k - (u_k / |u|^2) u; the third axis is their cross product; all three
//!   equal (hydrostatic): the coordinate axes x, y, z. An exact vector is normalised in MPFR as
//!   sign(v_k) sqrt(v_k^2 / |v|^2) per component (exact zeros stay zero; equal magnitudes give
//!   equal values, so e_I +- e_III cancels exactly where exactly zero). Each direction is made to
//!   have a positive first non-zero f64 component.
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
//! - **Criterion** `tau_max` (YADE's `SplitPolyTauMax`): first, when a shear strength f_tau is
//!   given ([`Splitting::shear_strength`], YADE's `strengthTau` > 0), the shear test
//!   tau_max = (sigma_I - sigma_III) / 2 > f_tau; if it holds the grain is cut once, along the
//!   plane of normal e_I + e_III. Otherwise the normal test sigma_n = max(|sigma_I|, |sigma_III|)
//!   (the largest magnitude of the three) > f_n ([`Splitting::strength`]); if it holds the grain
//!   is cut once, along the plane normal to the principal direction of that stress: e_I when
//!   |sigma_I| > |sigma_III|, else e_III (a tie |sigma_I| = |sigma_III|, including sigma = s Id,
//!   picks e_III: YADE's ascending eigenvalues and Eigen's first maximum do the same). Both
//!   comparisons are certified like the others (tau_max is rational exactly when sigma_I and
//!   sigma_III are; the side of the tie is the sign of sigma_I + sigma_III = tr - sigma_II,
//!   exact when sigma_II is rational, else by refining sigma_II's bracket, which never contains
//!   the rational tr). A shear test that does not separate, or a normal test that does not,
//!   makes the decision `undecided`. Reported: sigma_e = tau_max and f_t = f_tau (absent without
//!   a shear strength), sigma_n and f_n, and which test split ([`Mode`]).
//! - **Planes** (paper section 4): through the centroid, both containing the sigma_II
//!   direction, at 45 degrees to sigma_I and sigma_III: normals n1 = e_I + e_III and
//!   n2 = e_I - e_III, computed in MPFR and rounded component-wise to f64 (exact dyadics); each
//!   plane is n . x - n . c~ = 0 with c~ the correctly rounded f64 of the exact centroid (half an
//!   ulp per coordinate from it), so both planes are exact dyadic planes within rounding (about
//!   1e-16 rad, 1e-16 relative offset) of the ideal ones. Why not the exact centroid: its
//!   denominators are the lcm of every vertex's, thousands of digits for a rotated grain, and
//!   every piece vertex, and every later piece of a piece, would inherit them (a grain crushed
//!   inside the engine went from 60 thousand to 280 thousand digits per shape in two
//!   generations). Written as primitive integers. `tau_max` has one plane, of normal e_I + e_III
//!   (shear), e_I or e_III (normal), the same way.
//! - **Gap** ([`Splitting::gap`], m, exact, >= 0; default 0 for `paper`, [`yade_gap`] = 2e-8 m
//!   for the YADE variants): each cut removes a slab of that width. With n the cut's normal and
//!   |n|~ the correctly rounded f64 of |n| (one MPFR square root of the exact dyadic n . n), the
//!   piece below is bounded by n . x + d + (gap/2) |n|~ <= 0 and the piece above by
//!   n . x + d - (gap/2) |n|~ >= 0 ([`Cut`]): exact rational planes parallel to the cut at
//!   gap/2 (1 + delta), |delta| <= 2^-53, along its unit normal (1e-24 m for YADE's gap).
//! - **Pieces** ([`pieces`]): the grain cut by each cut in turn, every piece so far replaced by
//!   its part below then its part above; two cuts give (below 1, below 2), (below 1, above 2),
//!   (above 1, below 2), (above 1, above 2), one cut (below, above); exact; `None` for an empty
//!   or zero-volume piece. Without a gap their volumes and first moments sum exactly to the
//!   grain's; with one, the pieces and the slabs between the bounding planes do.
//!
//! What YADE's splitters do, with references to their source: `docs/crushing/yade-splitter.md`.
//!
//! See also: `crate::geometry::mass::jacobi_mpfr`, [`ConvexPolyhedron::clip`].

mod cut;
mod decide;
mod spectrum;
mod stress;
#[cfg(test)]
mod tests;

pub use cut::{cut, pieces, quarter, splitting_planes};
pub use spectrum::principal_stresses;
pub use stress::{grain_stress, load_moment};

use super::polyhedron::ConvexPolyhedron;
use crate::exact::exact_f64;
use crate::exact::num::rational_to_f64;
use crate::exact::{Plane, Precision};
use cut::{Axis, cut_normals, normal_of};
use decide::decide;
use rug::{Float, Rational};
use spectrum::{Spectrum, principal_of};

/// The first precision (bits) of the enclosures behind the split decision and the certified
/// roundings of sigma_e and f_t; doubled until they decide.
pub const DECISION_START_BITS: u32 = 64;

/// The last precision tried (bits): beyond it the decision is reported `undecided` and the
/// roundings as not certified.
pub const DECISION_MAX_BITS: u32 = 16384;

/// The failure criterion (the case field `criterion`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Criterion {
    /// The paper's eq. (3): sigma_e = sigma_I - sigma_III / 2; two planes.
    Paper,
    /// YADE's `PolyhedraSplitter`: the von Mises stress of sigma; two planes.
    YadeVonMises,
    /// YADE's `SplitPolyTauMax`: a shear test tau_max = (sigma_I - sigma_III) / 2 > f_tau (when
    /// a shear strength is given), else a normal test max(|sigma_I|, |sigma_III|) > f_n; one
    /// plane, two pieces.
    TauMax,
}

impl Criterion {
    /// The name in the case format.
    pub fn label(self) -> &'static str {
        match self {
            Criterion::Paper => "paper",
            Criterion::YadeVonMises => "yade_von_mises",
            Criterion::TauMax => "tau_max",
        }
    }

    /// The gap of the criterion when none is given (m, exact): 0 for `paper`, [`yade_gap`] for
    /// the YADE variants.
    pub fn default_gap(self) -> Rational {
        match self {
            Criterion::Paper => Rational::new(),
            Criterion::YadeVonMises | Criterion::TauMax => yade_gap(),
        }
    }
}

/// YADE's gap between the two pieces of one cut: each piece is bounded by the cutting plane
/// moved `SPLITTER_GAP` = 1e-8 m away from it along the unit normal (`SplitPolyhedra`, YADE
/// 2023.02a `pkg/dem/Polyhedra_support.cpp`), so the slab removed is 2e-8 m wide: exactly
/// 1/50000000 m here (YADE's is the double 2 x 1e-8, within 1e-24 m of it).
pub fn yade_gap() -> Rational {
    Rational::from((1, 50_000_000))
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

/// The largest |alpha| of a [`Strength`]. With f0 and r0 in the f64 range, (r0 / r_eq)^alpha
/// then stays far inside MPFR's exponent range and its exact enclosure small (an |alpha| near
/// 1e8 costs hundreds of megabytes, and 1e300 overflows); measured size exponents are of order 1.
pub const MAX_ABS_ALPHA: u32 = 100;

impl Strength {
    /// The first of f0, r0, alpha out of range, as (key, why): f0 and r0 must be positive
    /// numbers of the f64 range, |alpha| at most [`MAX_ABS_ALPHA`].
    pub fn out_of_range(&self) -> Option<(&'static str, String)> {
        let in_f64 = |x: &Rational| {
            *x > 0 && {
                let f = rational_to_f64(x);
                f.is_finite() && f > 0.0
            }
        };
        if !in_f64(&self.f0) {
            return Some(("f0", "must be positive, within the f64 range".into()));
        }
        if !in_f64(&self.r0) {
            return Some(("r0", "must be positive, within the f64 range".into()));
        }
        if Rational::from(self.alpha.abs_ref()) > MAX_ABS_ALPHA {
            return Some(("alpha", format!("|alpha| must be at most {MAX_ABS_ALPHA}")));
        }
        None
    }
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

/// Everything that configures a crushing check besides the grain and its loads.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Splitting {
    /// The criterion.
    pub criterion: Criterion,
    /// f_t (`paper`, `yade_von_mises`); the normal strength f_n of `tau_max`.
    pub strength: Strength,
    /// The shear strength f_tau of `tau_max` (YADE's `strengthTau`); `None`: no shear test
    /// (YADE's default `strengthTau` = -1). Ignored by the other criteria.
    pub shear_strength: Option<Strength>,
    /// The width of the slab removed at each cut (m, >= 0, exact): the pieces on either side
    /// are bounded by the cutting plane moved gap/2 along its unit normal (module documentation).
    pub gap: Rational,
}

impl Splitting {
    /// `criterion` with `strength`, no shear strength and the criterion's default gap.
    pub fn new(criterion: Criterion, strength: Strength) -> Splitting {
        Splitting {
            criterion,
            strength,
            shear_strength: None,
            gap: criterion.default_gap(),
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

/// Which test of `tau_max` split the grain.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// tau_max > f_tau: the plane of normal e_I + e_III.
    Shear,
    /// max(|sigma_I|, |sigma_III|) > f_n: the plane normal to the principal direction of the
    /// larger magnitude (e_III on a tie).
    Normal,
}

impl Mode {
    /// The label written in results.
    pub fn label(self) -> &'static str {
        match self {
            Mode::Shear => "shear",
            Mode::Normal => "normal",
        }
    }
}

/// The normal test of `tau_max`: sigma_n = max(|sigma_I|, |sigma_III|) against f_n.
#[derive(Clone, Debug, PartialEq)]
pub struct NormalTest {
    /// sigma_n (Pa).
    pub sigma_n: Reported,
    /// f_n (Pa).
    pub f_n: Reported,
}

/// One cut: the cutting plane and the two planes that bound its pieces (equal to it without a
/// gap). All three are exact and parallel: with n the plane's normal and |n|~ the correctly
/// rounded f64 of |n|, `below` is plane + (gap/2) |n|~ and `above` is plane - (gap/2) |n|~.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Cut {
    /// The cutting plane n . x + d = 0.
    pub plane: Plane,
    /// The piece below the cut is `below` <= 0 (n . x + d + (gap/2) |n|~ <= 0).
    pub below: Plane,
    /// The piece above the cut is `above` >= 0 (n . x + d - (gap/2) |n|~ >= 0).
    pub above: Plane,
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
    /// The criterion's equivalent stress (Pa): sigma_e; tau_max for `tau_max`.
    pub sigma_e: Reported,
    /// The strength it is compared with (Pa): f_t; f_tau for `tau_max`, `None` without a shear
    /// strength.
    pub f_t: Option<Reported>,
    /// The normal test (`tau_max` only).
    pub normal: Option<NormalTest>,
    /// Which test split the grain (`tau_max` only, when it splits).
    pub mode: Option<Mode>,
    /// Whether the grain splits.
    pub decision: Decision,
    /// The gap (m, exact).
    pub gap: Rational,
    /// The cuts: two for `paper` and `yade_von_mises` (also when the grain does not split);
    /// for `tau_max` one when it splits, none otherwise.
    pub cuts: Vec<Cut>,
    /// The pieces ([`pieces`] of the cuts: four, or two for `tau_max`), when the decision is
    /// [`Decision::Split`].
    pub pieces: Option<Vec<Option<ConvexPolyhedron>>>,
}

/// A value beyond the f64 range (an eigenvalue of magnitude above f64::MAX).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OutOfRange;

/// The crushing check of a body inside the engine ([`check_with`]).
#[derive(Clone, Debug)]
pub struct Check {
    /// Whether the body splits.
    pub decision: Decision,
    /// The equivalent stress of the deciding test (Pa): sigma_e; for `tau_max` tau_max when the
    /// shear test splits or is undecided, else sigma_n of the normal test.
    pub sigma_e: Reported,
    /// The strength of the deciding test (Pa): f_t; f_tau or f_n for `tau_max`.
    pub f_t: Reported,
    /// Which test of `tau_max` split the body.
    pub mode: Option<Mode>,
    /// The cutting planes through the reference point, without their gap: [`Check::cuts`]'s
    /// planes for `paper` and `yade_von_mises`; for `tau_max` its one plane twice (so that
    /// [`quarter`] gives [below, None, None, above]), the plane of e_I + e_III when it does not
    /// split. Kept for [`quarter`]; [`pieces`] of [`Check::cuts`] applies the gap.
    pub planes: [Plane; 2],
    /// The cuts (module documentation): two for `paper` and `yade_von_mises`, one for `tau_max`
    /// when it splits, none otherwise.
    pub cuts: Vec<Cut>,
}

/// The engine's crushing check of a body of exact `volume` under `loads`, with the stress taken
/// about `reference` (the body's f64 position, within rounding of its exact centroid; module
/// documentation of `crate::dem::crush`): the same certified decision as [`split`], but the
/// spectrum is that of the load moment M (small numbers: f64 inputs) and every enclosure is
/// divided by the volume exactly, so the big rational volume and centroid of a rotated or cut
/// shape never enter the characteristic polynomial. The cuts pass through `reference`; the
/// pieces are [`pieces`] of the body's shape and [`Check::cuts`].
pub fn check_with(
    volume: &Rational,
    reference: &[Rational; 3],
    loads: &[ContactLoad],
    splitting: &Splitting,
    prec: Precision,
) -> Result<Check, OutOfRange> {
    let moment = load_moment(reference, loads);
    let mut spectrum = Spectrum::of(&moment)?;
    let principal = principal_of(&moment, &spectrum, prec)?;
    let scale = Rational::from(volume.recip_ref());
    let o = decide(&mut spectrum, &moment, &scale, volume, splitting);
    let normals = cut_normals(
        &principal.directions_mpfr,
        splitting.criterion,
        o.tie_side(),
    );
    let cuts: Vec<Cut> = normals
        .iter()
        .map(|n| cut(n, reference, &splitting.gap))
        .collect();
    let planes = if splitting.criterion == Criterion::TauMax {
        let n = normals
            .first()
            .cloned()
            .unwrap_or_else(|| normal_of(&principal.directions_mpfr, Axis::Sum));
        let p = cut(&n, reference, &Rational::new()).plane;
        [p.clone(), p]
    } else {
        [cuts[0].plane.clone(), cuts[1].plane.clone()]
    };
    let (sigma_e, f_t) = o.deciding();
    Ok(Check {
        decision: o.decision,
        sigma_e,
        f_t,
        mode: o.mode,
        planes,
        cuts: if o.decision == Decision::Split || splitting.criterion != Criterion::TauMax {
            cuts
        } else {
            Vec::new()
        },
    })
}

/// The crushing analysis of `grain` under `loads` (module documentation): stress, principal
/// stresses, certified decision, cuts and, if it splits, the pieces.
pub fn split(
    grain: &ConvexPolyhedron,
    loads: &[ContactLoad],
    splitting: &Splitting,
    prec: Precision,
) -> Result<SplitAnalysis, OutOfRange> {
    let (volume, centroid) = grain.volume_centroid();
    let stress = grain_stress(&volume, &centroid, loads);
    let mut spectrum = Spectrum::of(&stress)?;
    let principal = principal_of(&stress, &spectrum, prec)?;
    let through = centroid.clone().map(|x| exact_f64(rational_to_f64(&x)));
    let one = Rational::from(1);
    let o = decide(&mut spectrum, &stress, &one, &volume, splitting);
    let tau_max = splitting.criterion == Criterion::TauMax;
    let cuts: Vec<Cut> = if tau_max && o.decision != Decision::Split {
        Vec::new()
    } else {
        cut_normals(
            &principal.directions_mpfr,
            splitting.criterion,
            o.tie_side(),
        )
        .iter()
        .map(|n| cut(n, &through, &splitting.gap))
        .collect()
    };
    let pieces = (o.decision == Decision::Split).then(|| self::pieces(grain, &cuts));
    Ok(SplitAnalysis {
        volume,
        centroid,
        stress,
        principal,
        sigma_e: o.sigma_e,
        f_t: o.f_t,
        normal: o.normal,
        mode: o.mode,
        decision: o.decision,
        gap: splitting.gap.clone(),
        cuts,
        pieces,
    })
}
