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
//!   chain evaluated exactly at dyadic points (any sign; the machinery of [`super::sturm`], which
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
//! **What YADE does** (read from `pkg/dem/Polyhedra_splitter.cpp` and
//! `pkg/dem/Polyhedra_support.cpp` of the YADE trunk as stored in the GitHub mirror
//! `GuoJingjie/yade_code` (blobs of commits 61c90697 and 810f622d; line numbers are theirs), the
//! newest version found, of the 2020s high-precision era; the older
//! `bchareyre/yade-mpi` has the same `PolyhedraSplitter`; behaviour confirmed on the installed
//! 2023.02a by `scripts/yade/split.py`: threshold factors, gap, piece counts and volumes):
//! - stress (`getStressForEachBody`, l. 29-46): for every real interaction with a
//!   `PolyhedraGeom` and a `PolyhedraPhys`, f = normalForce + shearForce, S(id1) -= f (x_c -
//!   pos1)^T, S(id2) += f (x_c - pos2)^T: the sum of force-on-the-body times the lever about the
//!   body's `state.pos` (its double centroid), not divided by V; `Symmetrize` (l. 62-70) takes
//!   (S + S^T)/2; tension positive.
//! - `getStrength(V, s)` (l. 51-57) = s / (r_eq / 1000), r_eq = (3 V / (4 pi))^(1/3) in m.
//! - `PolyhedraSplitter::action` (l. 90-140): eigen-decomposition of S
//!   (`matrixEigenDecomposition`), dir1 = e_max + e_min, dir2 = e_max - e_min (unit
//!   eigenvectors of the largest and smallest eigenvalue, Eigen's signs); sigma_t = von Mises of
//!   the eigenvalues of S divided by V; splits when sigma_t > getStrength(V, strength) =
//!   1000 strength / r_eq (so f0 = 1e6 strength Pa at r0 = 1 mm, alpha = 1), with
//!   normalize(dir1), normalize(dir2); `SplitPolyhedraDouble` (l. 74-85) cuts the body by dir1
//!   through its position `pnt` (taken before any cut), then the new body by dir2 and the body
//!   by dir2, both through the same `pnt`: four pieces, the parent keeping (below 1, below 2).
//! - `SplitPolyTauMax::action` (l. 145-214): eigenvalues of S / V (`SelfAdjointEigenSolver`,
//!   ascending), S1 = max, S3 = min; T2 = |S1 - S3| / 2; if strengthTau > 0 and T2 >
//!   getStrength(V, strengthTau) x 1000 = 1e6 strengthTau / r_eq: one cut, normal
//!   normalize(e_S1 + e_S3); else if max |eigenvalue| > getStrength(V, 1000 strength) =
//!   1e6 strength / r_eq: one cut normal to that eigenvalue's eigenvector (Eigen's first
//!   maximum); the cut passes through `b->state->pos`: two pieces. `PolyhedraMat` defaults:
//!   strength 100, strengthTau -1 (no shear test).
//! - `SplitPolyhedra` (end of `Polyhedra_support.cpp`; `SPLITTER_GAP` = 1e-8, l. 30): the body
//!   keeps the part on the negative side of the plane through point - SPLITTER_GAP direction
//!   (direction a unit vector), the new body gets the part on the positive side of the plane
//!   through point + SPLITTER_GAP direction: each piece is 1e-8 m from the cutting plane, a
//!   2e-8 m slab per cut is lost (the [`yade_gap`] here). Each piece gets vel = v0 + w0 x (pos -
//!   pos0), angVel = w0 (the rigid field), the parent's material; the cut is computed in the
//!   dual space about an interior point 1e-6 m from the cut (`Polyhedron_Plane_intersection`),
//!   CGAL Epick.
//! - Differences that remain (golden/yade/REPORT.md): YADE's eigenvector signs make
//!   `SplitPolyTauMax`'s shear plane either of the two 45-degree planes (ours: e_I + e_III with
//!   our signs); inside a repeated eigenspace its directions are Eigen's, ours the documented
//!   exact choice; its stress reference is its double centroid; its piece vertices carry the
//!   errors of its dual-space clipping (about 1e-8 relative for a 2 cm grain) and depend on the
//!   CGAL version.
//!
//! See also: [`crate::geometry::mass::jacobi_mpfr`], [`ConvexPolyhedron::clip`].

use super::mass::jacobi_mpfr;
use super::polyhedron::ConvexPolyhedron;
use super::sturm::{
    Characteristic, Dyadic, Eigenvalues, Root, RootCounter, zero_eigenvector_components,
};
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
/// documentation of [`crate::dem::crush`]): the same certified decision as [`split`], but the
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
    let through = centroid
        .clone()
        .map(|x| Rational::from_f64(rational_to_f64(&x)).expect("finite"));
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

/// The four pieces of `grain` cut by `planes[0]` then `planes[1]` without a gap: (below,
/// below), (below, above), (above, below), (above, above); exact, `None` for an empty or
/// zero-volume piece. [`pieces`] of the cuts of the two planes.
pub fn quarter(grain: &ConvexPolyhedron, planes: &[Plane; 2]) -> [Option<ConvexPolyhedron>; 4] {
    let cuts = planes.clone().map(|p| Cut {
        below: p.clone(),
        above: p.clone(),
        plane: p,
    });
    let mut v = pieces(grain, &cuts).into_iter();
    std::array::from_fn(|_| v.next().expect("two cuts make four pieces"))
}

/// The pieces of `grain` cut by each of `cuts` in turn: every piece so far is replaced by its
/// part below the cut (`cut.below` <= 0), then its part above (`cut.above` >= 0); so two cuts
/// give (below, below), (below, above), (above, below), (above, above) and one cut (below,
/// above). Exact; `None` for an empty or zero-volume piece. With a gap, the pieces and the
/// slabs between `below` and `above` partition the grain.
pub fn pieces(grain: &ConvexPolyhedron, cuts: &[Cut]) -> Vec<Option<ConvexPolyhedron>> {
    let mut out = vec![Some(grain.clone())];
    for c in cuts {
        out = out
            .into_iter()
            .flat_map(|p| {
                let Some(p) = p else {
                    return [None, None];
                };
                if c.below == c.above {
                    let (b, a) = p.clip(&c.below);
                    [b, a]
                } else {
                    [p.clip(&c.below).0, p.clip(&c.above).1]
                }
            })
            .collect();
    }
    out
}

/// The principal stresses of a symmetric rational matrix (module documentation): correctly
/// rounded values, descending; directions in MPFR at `prec`.
pub fn principal_stresses(
    sigma: &[[Rational; 3]; 3],
    prec: Precision,
) -> Result<PrincipalStresses, OutOfRange> {
    principal_of(sigma, &Spectrum::of(sigma)?, prec)
}

/// The two splitting planes of `paper` and `yade_von_mises` through the point `through` (the op
/// uses the f64-rounded centroid) from the MPFR principal directions (rows e_I, e_II, e_III):
/// normals e_I + e_III and e_I - e_III rounded component-wise to f64; no gap.
pub fn splitting_planes(directions: &[[Float; 3]; 3], through: &[Rational; 3]) -> [Plane; 2] {
    let zero = Rational::new();
    [Axis::Sum, Axis::Difference].map(|a| cut(&normal_of(directions, a), through, &zero).plane)
}

/// A cut normal in terms of the principal directions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Axis {
    /// e_I + e_III.
    Sum,
    /// e_I - e_III.
    Difference,
    /// e_I.
    First,
    /// e_III.
    Third,
}

/// The normal `axis` from the MPFR principal directions, rounded component-wise to f64 (exact
/// dyadics; the sum and difference are formed in MPFR, then rounded once).
fn normal_of(directions: &[[Float; 3]; 3], axis: Axis) -> [Rational; 3] {
    std::array::from_fn(|k| {
        let (e1, e3) = (&directions[0][k], &directions[2][k]);
        let p = e1.prec().max(e3.prec());
        let x = match axis {
            Axis::Sum => Float::with_val(p, e1 + e3),
            Axis::Difference => Float::with_val(p, e1 - e3),
            Axis::First => e1.clone(),
            Axis::Third => e3.clone(),
        };
        Rational::from_f64(float_to_f64(&x)).expect("unit vectors are finite")
    })
}

/// The normals of the cuts of `criterion`: e_I +- e_III (two planes); for `tau_max`, given the
/// test that split (`side`: `None` when it did not), e_I + e_III (shear), e_I or e_III (normal).
fn cut_normals(
    directions: &[[Float; 3]; 3],
    criterion: Criterion,
    side: Option<Axis>,
) -> Vec<[Rational; 3]> {
    match criterion {
        Criterion::Paper | Criterion::YadeVonMises => vec![
            normal_of(directions, Axis::Sum),
            normal_of(directions, Axis::Difference),
        ],
        Criterion::TauMax => side.map(|a| normal_of(directions, a)).into_iter().collect(),
    }
}

/// The cut of normal `n` (non-zero) through `through` with `gap` (module documentation): exact
/// planes; the offset (gap/2) |n|~ uses the correctly rounded f64 |n|~ of |n| (MPFR square root
/// of the exact n . n), so each bounding plane is gap/2 (1 + delta), |delta| <= 2^-53, from the
/// cutting plane. Panics on a zero normal.
pub fn cut(n: &[Rational; 3], through: &[Rational; 3], gap: &Rational) -> Cut {
    let mut d = Rational::new();
    for k in 0..3 {
        d -= Rational::from(&n[k] * &through[k]);
    }
    let plane_at = |offset: Rational| {
        Plane::from_rationals(&[n[0].clone(), n[1].clone(), n[2].clone(), offset])
            .expect("a cut normal is about a unit vector, never zero")
    };
    let plane = plane_at(d.clone());
    if *gap == 0 {
        return Cut {
            below: plane.clone(),
            above: plane.clone(),
            plane,
        };
    }
    let nn: Rational = n.iter().map(|x| Rational::from(x * x)).sum();
    // nn is a dyadic rational: converted exactly, then one correctly rounded square root.
    let bits = nn
        .numer()
        .significant_bits()
        .max(nn.denom().significant_bits())
        + 2;
    let exact = Float::with_val(bits, &nn);
    let len = Float::with_val(53, exact.sqrt_ref());
    let h = Rational::from(gap / 2u32) * len.to_rational().expect("finite");
    Cut {
        below: plane_at(Rational::from(&d + &h)),
        above: plane_at(d - h),
        plane,
    }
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
    /// `i` as rationals. Its ends are finite: every enclosure here is of a finite value of
    /// inputs whose ranges the readers bound ([`Strength::out_of_range`]: f0, r0 in the f64
    /// range and |alpha| <= [`MAX_ABS_ALPHA`] keep f_t inside MPFR's exponent range).
    fn of_interval(i: &Interval) -> Enclosure {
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
            let jacobi: [[Float; 3]; 3] =
                order.map(|col| std::array::from_fn(|row| vecs[row][col].clone()));
            // Exact where exactness is available (module documentation, "Directions"): a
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

/// A non-zero exact null vector of sigma - r Id for a simple rational eigenvalue r: the first
/// non-zero cross product of two of its rows (rank 2).
fn null_vector(sigma: &[[Rational; 3]; 3], r: &Rational) -> [Rational; 3] {
    let row = |i: usize| -> [Rational; 3] {
        std::array::from_fn(|j| {
            let mut x = sigma[i][j].clone();
            if i == j {
                x -= r;
            }
            x
        })
    };
    let cross = |u: &[Rational; 3], w: &[Rational; 3]| -> [Rational; 3] {
        std::array::from_fn(|i| {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            Rational::from(&u[j] * &w[k]) - Rational::from(&u[k] * &w[j])
        })
    };
    [(0, 1), (0, 2), (1, 2)]
        .iter()
        .map(|&(i, j)| cross(&row(i), &row(j)))
        .find(|v| v.iter().any(|x| *x != 0))
        .expect("a simple eigenvalue leaves sigma - r Id of rank 2")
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
struct Outcome {
    decision: Decision,
    sigma_e: Reported,
    f_t: Option<Reported>,
    normal: Option<NormalTest>,
    mode: Option<Mode>,
    /// The normal of a `tau_max` cut.
    axis: Option<Axis>,
    /// (equivalent stress, strength) of the test that decided ([`Check`]).
    deciding: (Reported, Reported),
}

impl Outcome {
    fn tie_side(&self) -> Option<Axis> {
        self.axis
    }
    fn deciding(&self) -> (Reported, Reported) {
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
fn decide(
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

    fn planes_of(s: &SplitAnalysis) -> Vec<Plane> {
        s.cuts.iter().map(|c| c.plane.clone()).collect()
    }

    fn ints(v: [i64; 3]) -> [Rational; 3] {
        v.map(Rational::from)
    }

    /// Exact volume and first moment of the pieces equal the parent's.
    fn assert_additive(parent: &ConvexPolyhedron, pieces: &[Option<ConvexPolyhedron>]) {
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
            &Splitting::new(Criterion::Paper, strength.clone()),
            Precision::default(),
        )
        .unwrap();
        assert_eq!(s.stress[0][0], Rational::from(-250_000));
        assert_eq!(s.principal.values, [0.0, 0.0, -250_000.0]);
        assert_eq!(s.principal.repeated, Repeated::FirstSecond);
        assert_eq!(s.sigma_e.exact, Some(Rational::from(125_000)));
        assert!(s.sigma_e.correctly_rounded && s.f_t.as_ref().unwrap().correctly_rounded);
        assert_eq!(s.decision, Decision::Split);
        // e_III = x; the axis of the pair: the projection of y (smallest |u_k|, first).
        assert_eq!(
            s.principal.directions,
            [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]
        );
        let pl = |c: [i64; 4]| Plane::from_integers(c.map(Integer::from)).unwrap();
        assert_eq!(planes_of(&s), [pl([1, 1, 0, -2]), pl([-1, 1, 0, 0])]);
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
            &Splitting::new(Criterion::YadeVonMises, strength.clone()),
            Precision::default(),
        )
        .unwrap();
        assert_eq!(vm.sigma_e.exact, Some(Rational::from(250_000)));
        // At the threshold exactly (f0 = sigma_e, alpha = 0): not strictly above.
        let tie = Strength {
            f0: Rational::from(125_000),
            ..strength.clone()
        };
        let t = split(
            &cube,
            &loads,
            &Splitting::new(Criterion::Paper, tie),
            Precision::default(),
        )
        .unwrap();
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
                &Splitting::new(Criterion::Paper, Strength::default()),
                Precision::default(),
            )
            .unwrap();
            assert_eq!(s.decision, want, "factor {factor}");
            assert!(
                s.f_t.as_ref().unwrap().correctly_rounded
                    && s.f_t.as_ref().unwrap().exact.is_none()
            );
            assert!((s.f_t.as_ref().unwrap().f64 - f_t).abs() < 1e-9 * f_t);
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
            &Splitting::new(Criterion::Paper, Strength::default()),
            Precision::default(),
        )
        .unwrap();
        assert_eq!(s.principal.values, [3.0, 3.0, 3.0]);
        assert_eq!(s.principal.repeated, Repeated::All);
        let pl = |c: [i64; 4]| Plane::from_integers(c.map(Integer::from)).unwrap();
        assert_eq!(planes_of(&s), [pl([1, 0, 1, -1]), pl([1, 0, -1, 0])]);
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
        let s = split(
            &g,
            &loads,
            &Splitting::new(Criterion::Paper, weak),
            Precision::default(),
        )
        .unwrap();
        assert_eq!(s.decision, Decision::Split);
        let c = Point::from_rationals(
            &s.centroid
                .clone()
                .map(|x| Rational::from_f64(rational_to_f64(&x)).unwrap()),
        );
        let n: Vec<[f64; 3]> = s
            .cuts
            .iter()
            .map(|cut| &cut.plane)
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
            &Splitting::new(Criterion::Paper, Strength::default()),
            Precision::default(),
        )
        .unwrap();
        assert_eq!(s.decision, Decision::Undecided);
        assert!(s.pieces.is_none());
        assert!(s.sigma_e.correctly_rounded && s.f_t.as_ref().unwrap().correctly_rounded);
        assert_eq!(s.sigma_e.f64, s.f_t.as_ref().unwrap().f64);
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

    fn slab(p: &ConvexPolyhedron, c: &Cut) -> Option<ConvexPolyhedron> {
        p.clip(&c.below).1.and_then(|q| q.clip(&c.above).0)
    }

    fn volume(p: &Option<ConvexPolyhedron>) -> Rational {
        p.as_ref()
            .map_or(Rational::new(), |p| p.volume_centroid().0)
    }

    #[test]
    fn tau_max_shear_test_cuts_once_along_e_i_plus_e_iii() {
        // Cube [0,2]^3 squeezed along x: sigma_I = sigma_II = 0, sigma_III = -P/4, tau = P/8.
        let cube = boxp([0, 0, 0], [2, 2, 2]);
        let p = Rational::from(1_000_000);
        let loads = [
            load(ints([2, 1, 1]), [-p.clone(), q(0, 1), q(0, 1)]),
            load(ints([0, 1, 1]), [p.clone(), q(0, 1), q(0, 1)]),
        ];
        let exact = |f0: i64| Strength {
            f0: Rational::from(f0),
            r0: Rational::from(1),
            alpha: Rational::from(0),
        };
        let mut s = Splitting::new(Criterion::TauMax, exact(1_000_000));
        assert_eq!(s.gap, yade_gap());
        s.gap = Rational::new();
        // tau = 125000 = f_tau exactly: not strictly above; the normal test (250000 against
        // 1e6) holds too: intact, no cut.
        s.shear_strength = Some(exact(125_000));
        let a = split(&cube, &loads, &s, Precision::default()).unwrap();
        assert_eq!(a.decision, Decision::Intact);
        assert_eq!(a.sigma_e.exact, Some(Rational::from(125_000)));
        assert_eq!(
            a.normal.as_ref().unwrap().sigma_n.exact,
            Some(Rational::from(250_000))
        );
        assert!(a.cuts.is_empty() && a.pieces.is_none() && a.mode.is_none());
        // Just below tau: a shear split, one plane x + y - 2 = 0 (e_I = y, e_III = x).
        s.shear_strength = Some(exact(124_999));
        let a = split(&cube, &loads, &s, Precision::default()).unwrap();
        assert_eq!((a.decision, a.mode), (Decision::Split, Some(Mode::Shear)));
        let pl = |c: [i64; 4]| Plane::from_integers(c.map(Integer::from)).unwrap();
        assert_eq!(planes_of(&a), [pl([1, 1, 0, -2])]);
        let pieces = a.pieces.unwrap();
        assert_eq!(pieces.len(), 2);
        assert!(pieces.iter().all(|p| volume(p) == 4));
        assert_additive(&cube, &pieces);
        // With YADE's gap: the below piece is x + y <= 2 - h, h = (gap/2) |n|~, |n|~ the f64 of
        // sqrt 2: a prism of volume (2 - h)^2; the pieces and the slab partition the cube.
        s.gap = yade_gap();
        let a = split(&cube, &loads, &s, Precision::default()).unwrap();
        let h = Rational::from(&s.gap / 2u32) * Rational::from_f64(2f64.sqrt()).unwrap();
        let pieces = a.pieces.unwrap();
        let two_minus_h = Rational::from(2) - &h;
        assert_eq!(
            volume(&pieces[0]),
            Rational::from(&two_minus_h * &two_minus_h)
        );
        assert_eq!(volume(&pieces[1]), volume(&pieces[0]));
        let removed = volume(&slab(&cube, &a.cuts[0]));
        assert_eq!(volume(&pieces[0]) + volume(&pieces[1]) + removed, 8);
        assert_eq!(
            a.cuts[0].below,
            Plane::from_rationals(&[q(1, 1), q(1, 1), q(0, 1), Rational::from(&h - 2u32)]).unwrap()
        );
    }

    #[test]
    fn tau_max_normal_test_cuts_across_the_largest_magnitude() {
        let cube = boxp([0, 0, 0], [2, 2, 2]);
        let p = Rational::from(1_000_000);
        let squeeze = [
            load(ints([2, 1, 1]), [-p.clone(), q(0, 1), q(0, 1)]),
            load(ints([0, 1, 1]), [p.clone(), q(0, 1), q(0, 1)]),
        ];
        let pull = [
            load(ints([2, 1, 1]), [p.clone(), q(0, 1), q(0, 1)]),
            load(ints([0, 1, 1]), [-p.clone(), q(0, 1), q(0, 1)]),
        ];
        let weak = Strength {
            f0: Rational::from(1),
            r0: Rational::from(1),
            alpha: Rational::from(0),
        };
        let mut s = Splitting::new(Criterion::TauMax, weak);
        s.gap = Rational::new();
        let pl = |c: [i64; 4]| Plane::from_integers(c.map(Integer::from)).unwrap();
        // Compression: |sigma_III| = P/4 is the largest: the plane normal to e_III = x.
        let a = split(&cube, &squeeze, &s, Precision::default()).unwrap();
        assert_eq!((a.decision, a.mode), (Decision::Split, Some(Mode::Normal)));
        assert_eq!(planes_of(&a), [pl([1, 0, 0, -1])]);
        assert!(a.f_t.is_none());
        assert_eq!(
            a.normal.unwrap().sigma_n.exact,
            Some(Rational::from(250_000))
        );
        // Tension: sigma_I = P/4 along x is the largest; e_I = x again.
        let a = split(&cube, &pull, &s, Precision::default()).unwrap();
        assert_eq!(planes_of(&a), [pl([1, 0, 0, -1])]);
        assert_eq!(a.principal.values, [250_000.0, 0.0, 0.0]);
        // A tie |sigma_I| = |sigma_III| (pull along y, squeeze along x): e_III = x is chosen.
        let mut both = squeeze.to_vec();
        both.push(load(ints([1, 2, 1]), [q(0, 1), p.clone(), q(0, 1)]));
        both.push(load(ints([1, 0, 1]), [q(0, 1), -p.clone(), q(0, 1)]));
        let a = split(&cube, &both, &s, Precision::default()).unwrap();
        assert_eq!(a.principal.values, [250_000.0, 0.0, -250_000.0]);
        assert_eq!(planes_of(&a), [pl([1, 0, 0, -1])]);
        let pieces = a.pieces.unwrap();
        assert_additive(&cube, &pieces);
        // The engine's check: the same plane, twice in `planes` for `quarter`.
        let (v, c) = cube.volume_centroid();
        let ch = check_with(&v, &c, &both, &s, Precision::default()).unwrap();
        assert_eq!(ch.decision, Decision::Split);
        assert_eq!(ch.cuts.len(), 1);
        assert_eq!(ch.planes, [pl([1, 0, 0, -1]), pl([1, 0, 0, -1])]);
        assert_eq!(ch.sigma_e.exact, Some(Rational::from(250_000)));
        let four = quarter(&cube, &ch.planes);
        assert!(four[1].is_none() && four[2].is_none());
        assert_eq!([volume(&four[0]), volume(&four[3])], [4, 4]);
        assert_eq!(
            super::pieces(&cube, &ch.cuts),
            vec![four[0].clone(), four[3].clone()]
        );
    }

    #[test]
    fn yade_von_mises_leaves_its_gap_and_the_slabs_make_up_the_rest() {
        // The 3 x 2 x 1 box squeezed along z; von Mises with YADE's default gap.
        let b = boxp([0, 0, 0], [3, 2, 1]);
        let p = Rational::from(100_000_000);
        let loads = [
            load([q(3, 2), q(1, 1), q(1, 1)], [q(0, 1), q(0, 1), -p.clone()]),
            load([q(3, 2), q(1, 1), q(0, 1)], [q(0, 1), q(0, 1), p]),
        ];
        let s = Splitting::new(Criterion::YadeVonMises, Strength::default());
        assert_eq!(s.gap, Rational::from((1, 50_000_000)));
        let a = split(&b, &loads, &s, Precision::default()).unwrap();
        assert_eq!(a.decision, Decision::Split);
        let pieces = a.pieces.unwrap();
        assert_eq!(pieces.len(), 4);
        let (c1, c2) = (&a.cuts[0], &a.cuts[1]);
        for c in [c1, c2] {
            assert_ne!(c.below, c.above);
            // Each bounding plane is parallel to the cut and gap/2 (1 +- 2^-53) from it.
            let k = |p: &Plane| p.coefficients().clone().map(Rational::from);
            let (kp, kb, ka) = (k(&c.plane), k(&c.below), k(&c.above));
            let scale_b = Rational::from(&kb[0] / &kp[0]);
            let scale_a = Rational::from(&ka[0] / &kp[0]);
            let nn: Rational = (0..3).map(|i| Rational::from(&kp[i] * &kp[i])).sum();
            for (kx, sx, sign) in [(&kb, &scale_b, 1), (&ka, &scale_a, -1)] {
                assert!(*sx > 0);
                for i in 0..3 {
                    assert_eq!(Rational::from(&kx[i] / sx), kp[i]);
                }
                let off = (Rational::from(&kx[3] / sx) - &kp[3]) * sign;
                let dist2 = Rational::from(&off * &off) / &nn;
                let half = Rational::from(&s.gap / 2u32);
                let want = Rational::from(&half * &half);
                let tol = Rational::from((1, Integer::from(1) << 51u32));
                assert!(off > 0);
                assert!(Rational::from(&dist2 - &want).abs() <= want * tol);
            }
        }
        // Parent = pieces + slab 1 + slab 2 - their crossing (inclusion-exclusion), exactly.
        let (v, _) = b.volume_centroid();
        let s1 = slab(&b, c1);
        let s12 = s1.as_ref().and_then(|x| slab(x, c2));
        let sum: Rational = pieces.iter().map(volume).sum();
        assert_eq!(sum + volume(&s1) + volume(&slab(&b, c2)) - volume(&s12), v);
        // The same planes without the gap: the pieces add up to the parent.
        let mut no_gap = s.clone();
        no_gap.gap = Rational::new();
        let z = split(&b, &loads, &no_gap, Precision::default()).unwrap();
        assert_eq!(
            planes_of(&z),
            planes_of(&split(&b, &loads, &s, Precision::default()).unwrap())
        );
        assert_additive(&b, &z.pieces.unwrap());
    }
}
