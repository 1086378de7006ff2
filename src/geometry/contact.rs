//! Exact contact geometry of two convex grains (paper section 3): separating-plane search,
//! intersection polyhedron, contact point, shell intersection curve and its least-squares normal.
//!
//! Exact: the classification (separated / touching / overlap), the separating plane, the
//! intersection polyhedron, its volume and centroid, the shell curve and the squared lengths of its
//! segments. Irrational, in MPFR at a [`Precision`]: the length-weighted covariance of the shell
//! curve (its weights are square roots), its eigenvector (the normal) and the normal force. The one
//! decision about an irrational value, "is the smallest eigenvalue simple?", is certified with
//! interval arithmetic ([`crate::exact::interval`]) or reported as not certified.

use super::halfspace::Intersection;
use super::normal::{
    Approximation, certify_simple, orient_rounded, rounded_eigenvector, rounded_unit,
};
use super::polyhedron::ConvexPolyhedron;
use crate::exact::interval::Interval;
use crate::exact::{Plane, Point, Precision};
use rug::{Float, Integer, Rational};
use std::cmp::Ordering;
use std::collections::{BTreeMap, HashSet};

/// A separating-plane candidate (indices into the canonical hulls of A and B).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Candidate {
    /// A face plane of A.
    FaceA(usize),
    /// A face plane of B (reversed, so that B is on its positive side).
    FaceB(usize),
    /// The plane through an edge of A parallel to an edge of B (edges as sorted vertex pairs).
    Edges {
        /// Edge of A.
        a: (usize, usize),
        /// Edge of B.
        b: (usize, usize),
    },
}

/// An approved candidate: A lies in `plane <= 0`, B in `plane >= 0`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SeparatingPlane {
    /// Which candidate.
    pub candidate: Candidate,
    /// The plane, primitive integers.
    pub plane: Plane,
}

/// The dimension of a zero-volume contact.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TouchKind {
    /// The grains share one point.
    Vertex,
    /// The grains share a segment.
    Edge,
    /// The grains share a polygon.
    Face,
}

/// Origin of a face of the intersection polyhedron.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaceOrigin {
    /// A face plane of A.
    A,
    /// A face plane of B.
    B,
    /// A face plane of both (coplanar faces with the same outward side).
    AB,
}

impl FaceOrigin {
    fn has_a(self) -> bool {
        matches!(self, FaceOrigin::A | FaceOrigin::AB)
    }
    fn has_b(self) -> bool {
        matches!(self, FaceOrigin::B | FaceOrigin::AB)
    }
    /// The label used in result files.
    pub fn label(self) -> &'static str {
        match self {
            FaceOrigin::A => "A",
            FaceOrigin::B => "B",
            FaceOrigin::AB => "AB",
        }
    }
}

/// How the normal was obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormalStatus {
    /// Least-squares plane of the shell curve: smallest eigenvalue certified simple and its unit
    /// eigenvector certified to round to `normal_f64`.
    Ok,
    /// The shell curve is empty or collinear (exact test): fallback normal.
    DegenerateCurve,
    /// The smallest eigenvalue is not certified simple, or its eigenvector's rounding not
    /// certified, at every level of [`NORMAL_LADDER`]: fallback normal.
    RepeatedEigenvalue,
}

impl NormalStatus {
    /// The label used in result files.
    pub fn label(self) -> &'static str {
        match self {
            NormalStatus::Ok => "ok",
            NormalStatus::DegenerateCurve => "degenerate_curve",
            NormalStatus::RepeatedEigenvalue => "repeated_eigenvalue",
        }
    }
}

/// The quantities of an overlap.
#[derive(Clone, Debug)]
pub struct Overlap {
    /// P_I = A ∩ B.
    pub intersection: ConvexPolyhedron,
    /// Origin of each face of P_I (same order as its faces).
    pub origins: Vec<FaceOrigin>,
    /// V_I, exact.
    pub volume: Rational,
    /// Centroid of P_I: the contact point, exact.
    pub contact_point: [Rational; 3],
    /// Shell-curve segments as sorted vertex index pairs of P_I, sorted.
    pub shell_curve: Vec<(usize, usize)>,
    /// Exact squared length of each segment.
    pub length_squared: Vec<Rational>,
    /// Length-weighted covariance of the shell curve (MPFR midpoint of a rigorous enclosure).
    pub covariance: [[Float; 3]; 3],
    /// Unit normal, oriented from A towards B (MPFR: the Jacobi eigenvector the rounding was
    /// certified from, or the fallback normal).
    pub normal: [Float; 3],
    /// The normal in f64: the certified correctly rounded unit eigenvector
    /// ([`super::normal`]), or the fallback normal rounded.
    pub normal_f64: [f64; 3],
    /// How the normal was obtained.
    pub normal_status: NormalStatus,
}

/// The precisions of the normal's certification, as multiples of the working precision: the
/// enclosure of the covariance is recomputed at each until the rounding is certified (an exactly
/// zero component needs an enclosure narrower than the smallest subnormal, about 1100 bits).
pub const NORMAL_LADDER: [u32; 3] = [1, 4, 16];

/// The precisions of the covariance's output rounding ([`covariance_rounded`]), as multiples of
/// the working precision: an entry that is exactly zero while its terms are irrational needs an
/// enclosure inside +-2^-1075, about 1100 bits plus the entries' magnitude.
pub const COVARIANCE_LADDER: [u32; 4] = [1, 4, 16, 64];

/// The correctly rounded f64 of every entry of the overlap's covariance (a zero as `+0.0`),
/// certified from its rigorous enclosure recomputed at each level of [`COVARIANCE_LADDER`] until
/// both ends of every entry round to the same f64; `None` when some entry is not certified at the
/// last level. An empty shell curve has the zero matrix. (The engine never needs this: it is the
/// golden output of the `contact` op; [`Overlap::covariance`] stays the working-precision
/// midpoint.)
pub fn covariance_rounded(o: &Overlap, prec: Precision) -> Option<[[f64; 3]; 3]> {
    let v = o.intersection.vertices();
    let segments: Vec<Segment> = o
        .shell_curve
        .iter()
        .map(|&(i, j)| Segment::new(&v[0], &v[i], &v[j]))
        .collect();
    if segments.is_empty() {
        return Some([[0.0; 3]; 3]);
    }
    COVARIANCE_LADDER.iter().find_map(|&m| {
        let cov = covariance_enclosure(&segments, &o.length_squared, Precision(prec.bits() * m));
        let mut out = [[0.0; 3]; 3];
        for (row, enclosure) in out.iter_mut().zip(&cov) {
            for (x, e) in row.iter_mut().zip(enclosure) {
                *x = e.round_f64_zero_positive()?;
            }
        }
        Some(out)
    })
}

/// The contact of two grains.
#[derive(Clone, Debug)]
pub enum ContactOutcome {
    /// Disjoint, with a plane that separates them.
    Separated(SeparatingPlane),
    /// Zero-volume contact: a weakly separating plane and the common set by its corners.
    Touching {
        /// A plane both grains touch, A on its negative side.
        plane: SeparatingPlane,
        /// Point, segment or polygon.
        kind: TouchKind,
        /// Corners of A ∩ B, sorted lexicographically.
        points: Vec<Point>,
    },
    /// Positive-volume intersection.
    Overlap(Box<Overlap>),
}

/// Result of [`contact`]: the outcome and how many separating-plane candidates were evaluated.
#[derive(Clone, Debug)]
pub struct Contact {
    /// What the grains do.
    pub outcome: ContactOutcome,
    /// Candidates evaluated (for an overlap, all of them: none can separate).
    pub candidates_tested: usize,
}

/// Why a contact could not be computed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ContactError {
    /// The hint names no candidate of these grains (index out of range, not an edge, parallel).
    InvalidHint(String),
    /// A theorem the computation relies on failed: a bug, reported instead of a panic.
    Internal(String),
}

impl std::fmt::Display for ContactError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ContactError::InvalidHint(m) => write!(f, "invalid hint: {m}"),
            ContactError::Internal(m) => write!(f, "internal error (please report): {m}"),
        }
    }
}

impl std::error::Error for ContactError {}

/// The sorted edges of a polyhedron as vertex index pairs `(i, j)`, `i < j`.
pub fn edges(p: &ConvexPolyhedron) -> Vec<(usize, usize)> {
    let mut e: Vec<(usize, usize)> = p
        .faces()
        .iter()
        .flat_map(|f| {
            let c = &f.corners;
            (0..c.len()).map(move |k| {
                let (x, y) = (c[k], c[(k + 1) % c.len()]);
                (x.min(y), x.max(y))
            })
        })
        .collect();
    e.sort_unstable();
    e.dedup();
    e
}

/// Integer direction of the segment `p -> q` (a positive multiple of q - p).
fn direction(p: &Point, q: &Point) -> [Integer; 3] {
    let (hp, hq) = (p.homogeneous(), q.homogeneous());
    [0, 1, 2].map(|i| Integer::from(&hq[i] * &hp[3]) - Integer::from(&hp[i] * &hq[3]))
}

fn cross(a: &[Integer; 3], b: &[Integer; 3]) -> [Integer; 3] {
    let m = |x: &Integer, y: &Integer| Integer::from(x * y);
    [
        m(&a[1], &b[2]) - m(&a[2], &b[1]),
        m(&a[2], &b[0]) - m(&a[0], &b[2]),
        m(&a[0], &b[1]) - m(&a[1], &b[0]),
    ]
}

/// Sides of all points of `pts` against `plane`: (any below, any on, any above).
fn sides(plane: &Plane, pts: &[Point]) -> (bool, bool, bool) {
    let (mut lo, mut on, mut hi) = (false, false, false);
    for p in pts {
        match plane.side(p) {
            Ordering::Less => lo = true,
            Ordering::Equal => on = true,
            Ordering::Greater => hi = true,
        }
    }
    (lo, on, hi)
}

/// A candidate's plane oriented with A below, or `None` (parallel edges, or A on both sides).
fn candidate_plane(a: &ConvexPolyhedron, b: &ConvexPolyhedron, c: &Candidate) -> Option<Plane> {
    match c {
        Candidate::FaceA(i) => Some(a.faces()[*i].plane.clone()),
        Candidate::FaceB(j) => Some(b.faces()[*j].plane.flipped()),
        Candidate::Edges {
            a: (i, i2),
            b: (j, j2),
        } => {
            let (va, vb) = (a.vertices(), b.vertices());
            let n = cross(&direction(&va[*i], &va[*i2]), &direction(&vb[*j], &vb[*j2]));
            if n.iter().all(|x| *x == 0) {
                return None;
            }
            // Plane through A's vertex i with normal n: n . X - (n . X_i / W_i) W = 0, scaled by W_i.
            let h = va[*i].homogeneous();
            let d = -(Integer::from(&n[0] * &h[0])
                + Integer::from(&n[1] * &h[1])
                + Integer::from(&n[2] * &h[2]));
            let [n0, n1, n2] = n;
            let plane = Plane::from_integers([n0 * &h[3], n1 * &h[3], n2 * &h[3], d])?;
            let (below, _, above) = sides(&plane, va);
            match (below, above) {
                (true, true) => None,
                (_, true) => Some(plane.flipped()),
                _ => Some(plane),
            }
        }
    }
}

/// How a candidate plane relates the grains.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Verdict {
    Fails,
    /// A <= 0 <= B, both touching the plane.
    Weak,
    /// A <= 0 <= B and one of them strictly off the plane.
    Strict,
}

fn verdict(plane: &Plane, a: &ConvexPolyhedron, b: &ConvexPolyhedron) -> Verdict {
    let (_, a_on, a_above) = sides(plane, a.vertices());
    if a_above {
        return Verdict::Fails;
    }
    let (b_below, b_on, _) = sides(plane, b.vertices());
    if b_below {
        return Verdict::Fails;
    }
    if a_on && b_on {
        Verdict::Weak
    } else {
        Verdict::Strict
    }
}

/// Every candidate in the documented order (hint excluded).
fn candidates(a: &ConvexPolyhedron, b: &ConvexPolyhedron) -> impl Iterator<Item = Candidate> {
    let fa = (0..a.faces().len()).map(Candidate::FaceA);
    let fb = (0..b.faces().len()).map(Candidate::FaceB);
    let eb = edges(b);
    let ee = edges(a).into_iter().flat_map(move |ea| {
        eb.clone()
            .into_iter()
            .map(move |e| Candidate::Edges { a: ea, b: e })
    });
    fa.chain(fb).chain(ee)
}

fn check_hint(
    a: &ConvexPolyhedron,
    b: &ConvexPolyhedron,
    c: &Candidate,
) -> Result<(), ContactError> {
    let bad = |m: String| Err(ContactError::InvalidHint(m));
    match c {
        Candidate::FaceA(i) if *i >= a.faces().len() => {
            bad(format!("A has {} faces, face {i} named", a.faces().len()))
        }
        Candidate::FaceB(j) if *j >= b.faces().len() => {
            bad(format!("B has {} faces, face {j} named", b.faces().len()))
        }
        Candidate::Edges { a: ea, b: eb } => {
            if ea.0 >= ea.1 || eb.0 >= eb.1 {
                return bad("edges are written with the smaller vertex index first".into());
            }
            if edges(a).binary_search(ea).is_err() {
                return bad(format!("[{}, {}] is not an edge of A", ea.0, ea.1));
            }
            if edges(b).binary_search(eb).is_err() {
                return bad(format!("[{}, {}] is not an edge of B", eb.0, eb.1));
            }
            let (va, vb) = (a.vertices(), b.vertices());
            if cross(
                &direction(&va[ea.0], &va[ea.1]),
                &direction(&vb[eb.0], &vb[eb.1]),
            )
            .iter()
            .all(|x| *x == 0)
            {
                return bad("the two edges are parallel".into());
            }
            Ok(())
        }
        _ => Ok(()),
    }
}

/// The paper's separating-plane search, exact: the hint first, then every candidate in order.
/// Returns the first strictly separating candidate, else the first weakly separating one, and the
/// number of candidates evaluated. `None` in the first slot when no candidate separates even weakly
/// (exactly when the grains overlap).
pub fn find_separating_plane(
    a: &ConvexPolyhedron,
    b: &ConvexPolyhedron,
    hint: Option<&Candidate>,
) -> (Option<(SeparatingPlane, bool)>, usize) {
    let mut weak: Option<SeparatingPlane> = None;
    let mut tested = 0;
    let hint = hint.cloned();
    for c in hint
        .clone()
        .into_iter()
        .chain(candidates(a, b).filter(|c| Some(c) != hint.as_ref()))
    {
        tested += 1;
        let Some(plane) = candidate_plane(a, b, &c) else {
            continue;
        };
        match verdict(&plane, a, b) {
            Verdict::Fails => {}
            Verdict::Strict => {
                return (
                    Some((
                        SeparatingPlane {
                            candidate: c,
                            plane,
                        },
                        true,
                    )),
                    tested,
                );
            }
            Verdict::Weak => {
                if weak.is_none() {
                    weak = Some(SeparatingPlane {
                        candidate: c,
                        plane,
                    });
                }
            }
        }
    }
    (weak.map(|w| (w, false)), tested)
}

/// Number of candidates of a pair (faces of A, faces of B, edge pairs).
pub fn candidate_count(a: &ConvexPolyhedron, b: &ConvexPolyhedron) -> usize {
    a.faces().len() + b.faces().len() + edges(a).len() * edges(b).len()
}

/// The exact contact of grains `a` and `b`.
///
/// Order of work: the exact intersection first (A cut by B's face planes). A solid intersection is
/// an overlap, and no candidate can separate overlapping grains (the search would test them all:
/// `candidates_tested` is that count). Otherwise the separating-plane search runs; it always finds a
/// plane for disjoint or touching convex grains (separating-axis theorem), which the property tests
/// check.
pub fn contact(
    a: &ConvexPolyhedron,
    b: &ConvexPolyhedron,
    hint: Option<Candidate>,
    prec: Precision,
) -> Result<Contact, ContactError> {
    if let Some(h) = &hint {
        check_hint(a, b, h)?;
    }
    match a.intersection(b) {
        Intersection::Solid(p) => {
            let count = candidate_count(a, b);
            let overlap = overlap_quantities(a, b, p, prec)?;
            Ok(Contact {
                outcome: ContactOutcome::Overlap(Box::new(overlap)),
                candidates_tested: count,
            })
        }
        other => {
            let (found, tested) = find_separating_plane(a, b, hint.as_ref());
            let outcome = match (found, other) {
                (Some((plane, true)), _) | (Some((plane, false)), Intersection::Empty) => {
                    ContactOutcome::Separated(plane)
                }
                (Some((plane, false)), Intersection::Flat(points)) => {
                    let kind = match points.len() {
                        1 => TouchKind::Vertex,
                        2 => TouchKind::Edge,
                        _ => TouchKind::Face,
                    };
                    ContactOutcome::Touching {
                        plane,
                        kind,
                        points,
                    }
                }
                (None, _) | (_, Intersection::Solid(_)) => {
                    return Err(ContactError::Internal(
                        "no separating candidate for non-overlapping grains (separating-axis theorem)".into(),
                    ));
                }
            };
            Ok(Contact {
                outcome,
                candidates_tested: tested,
            })
        }
    }
}

fn overlap_quantities(
    a: &ConvexPolyhedron,
    b: &ConvexPolyhedron,
    p: ConvexPolyhedron,
    prec: Precision,
) -> Result<Overlap, ContactError> {
    let pa: HashSet<&Plane> = a.planes().collect();
    let pb: HashSet<&Plane> = b.planes().collect();
    let origins: Vec<FaceOrigin> = p
        .faces()
        .iter()
        .map(|f| match (pa.contains(&f.plane), pb.contains(&f.plane)) {
            (true, true) => Ok(FaceOrigin::AB),
            (true, false) => Ok(FaceOrigin::A),
            (false, true) => Ok(FaceOrigin::B),
            (false, false) => Err(ContactError::Internal(
                "a face of A ∩ B on no face plane of A or B".into(),
            )),
        })
        .collect::<Result<_, _>>()?;
    // Edge -> its two faces.
    let mut edge_faces: BTreeMap<(usize, usize), Vec<usize>> = BTreeMap::new();
    for (fi, f) in p.faces().iter().enumerate() {
        let c = &f.corners;
        for k in 0..c.len() {
            let (x, y) = (c[k], c[(k + 1) % c.len()]);
            edge_faces.entry((x.min(y), x.max(y))).or_default().push(fi);
        }
    }
    let shell_curve: Vec<(usize, usize)> = edge_faces
        .iter()
        .filter(|(_, fs)| {
            let (f, g) = (origins[fs[0]], origins[fs[1]]);
            (f.has_a() && g.has_b()) || (f.has_b() && g.has_a())
        })
        .map(|(e, _)| *e)
        .collect();
    let (volume, contact_point) = p.volume_centroid();
    let v = p.vertices();
    // Segment endpoints relative to the first vertex of P_I (the covariance is translation
    // invariant; a vertex has a small denominator, unlike the contact point), as integer vectors
    // over integer denominators.
    let segments: Vec<Segment> = shell_curve
        .iter()
        .map(|&(i, j)| Segment::new(&v[0], &v[i], &v[j]))
        .collect();
    let length_squared: Vec<Rational> = segments.iter().map(Segment::length_squared).collect();
    let (ca, cb) = (a.volume_centroid().1, b.volume_centroid().1);
    let towards_b: [Rational; 3] = [0, 1, 2].map(|k| Rational::from(&cb[k] - &ca[k]));
    let zero = || Float::with_val(prec.bits(), 0);
    let dot_towards_b = |n: &[f64; 3]| -> Option<Ordering> {
        let d = (0..3).fold(Rational::new(), |acc, k| {
            acc + Rational::from_f64(n[k]).unwrap_or_default() * &towards_b[k]
        });
        Some(d.cmp0())
    };
    let fallback = |covariance, status| {
        let normal = fallback_normal(&towards_b, a, prec);
        let normal_f64 = normal.clone().map(|x| x.to_f64());
        (covariance, normal, normal_f64, status)
    };
    let (covariance, normal, normal_f64, normal_status) = if segments.is_empty() {
        // No curve, no covariance: zeros, and the fallback normal.
        let z: [[Float; 3]; 3] = std::array::from_fn(|_| std::array::from_fn(|_| zero()));
        fallback(z, NormalStatus::DegenerateCurve)
    } else {
        let cov = covariance_enclosure(&segments, &length_squared, prec);
        let mid: [[Float; 3]; 3] =
            std::array::from_fn(|i| std::array::from_fn(|j| cov[i][j].mid()));
        if curve_is_collinear(&shell_curve, v) {
            fallback(mid, NormalStatus::DegenerateCurve)
        } else {
            // The certified correctly rounded normal (src/geometry/normal.rs), escalating the
            // precision of the enclosure up to NORMAL_LADDER levels.
            // A planar curve (every curve vertex on one face plane of P_I, exact test): the
            // eigenvalue 0's eigenvector is the plane's normal (src/geometry/normal.rs).
            let plane = p.faces().iter().map(|f| &f.plane).find(|pl| {
                shell_curve
                    .iter()
                    .all(|&(i, j)| pl.side(&v[i]).is_eq() && pl.side(&v[j]).is_eq())
            });
            let certified = match plane {
                Some(pl) => certify_simple(&cov, prec, Approximation::Jacobi).and_then(|_| {
                    let c = pl.coefficients();
                    let n: [Interval; 3] =
                        std::array::from_fn(|k| Interval::from_integer(&c[k], prec));
                    let rounded = rounded_unit(&n)?;
                    let norm = n[0].square().add(&n[1].square()).add(&n[2].square()).sqrt();
                    let unit = n.map(|x| Float::with_val(prec.bits(), &x.mid() / &norm.mid()));
                    Some((rounded, unit))
                }),
                None => NORMAL_LADDER.iter().find_map(|&m| {
                    let level = Precision(prec.bits() * m);
                    let enclosure = if m == 1 {
                        cov.clone()
                    } else {
                        covariance_enclosure(&segments, &length_squared, level)
                    };
                    rounded_eigenvector(&enclosure, level, Approximation::Jacobi)
                }),
            };
            match certified {
                Some((n, jacobi)) => {
                    let n = orient_rounded(n, dot_towards_b).expect("an exact sign");
                    // The MPFR vector on the rounded vector's side.
                    let side = (0..3).fold(Float::with_val(prec.bits(), 0), |acc, k| {
                        acc + Float::with_val(prec.bits(), &jacobi[k] * n[k])
                    });
                    let jacobi = if side.is_sign_negative() {
                        jacobi.map(|x| -x)
                    } else {
                        jacobi
                    };
                    (mid, jacobi, n, NormalStatus::Ok)
                }
                None => fallback(mid, NormalStatus::RepeatedEigenvalue),
            }
        }
    };
    Ok(Overlap {
        intersection: p,
        origins,
        volume,
        contact_point,
        shell_curve,
        length_squared,
        covariance,
        normal,
        normal_f64,
        normal_status,
    })
}

/// True when the curve is empty or all its segment endpoints lie on one line (exact).
fn curve_is_collinear(curve: &[(usize, usize)], v: &[Point]) -> bool {
    let mut ends: Vec<usize> = curve.iter().flat_map(|&(i, j)| [i, j]).collect();
    ends.sort_unstable();
    ends.dedup();
    if ends.len() < 3 {
        return true;
    }
    let (p, q) = (&v[ends[0]], &v[ends[1]]);
    ends[2..]
        .iter()
        .all(|&r| Plane::through(p, q, &v[r]).is_none())
}

/// A shell-curve segment `a -> b` relative to an origin o, in integers: a = ea / wa, b = eb / wb.
struct Segment {
    ea: [Integer; 3],
    wa: Integer,
    eb: [Integer; 3],
    wb: Integer,
}

impl Segment {
    fn new(o: &Point, p: &Point, q: &Point) -> Segment {
        let rel = |x: &Point| -> ([Integer; 3], Integer) {
            let (hx, ho) = (x.homogeneous(), o.homogeneous());
            let e =
                [0, 1, 2].map(|k| Integer::from(&hx[k] * &ho[3]) - Integer::from(&ho[k] * &hx[3]));
            (e, Integer::from(&hx[3] * &ho[3]))
        };
        let ((ea, wa), (eb, wb)) = (rel(p), rel(q));
        Segment { ea, wa, eb, wb }
    }

    /// |b - a|^2, exact.
    fn length_squared(&self) -> Rational {
        let mut n = Integer::new();
        for k in 0..3 {
            let d = Integer::from(&self.eb[k] * &self.wa) - Integer::from(&self.ea[k] * &self.wb);
            n += Integer::from(&d * &d);
        }
        let w = Integer::from(&self.wa * &self.wb);
        Rational::from((n, w.square()))
    }
}

/// Rigorous enclosure of YADE's length-weighted segment covariance:
/// sum L [(a a^T + b b^T)/3 + (a b^T + b a^T)/6] - (sum L) c c^T, c = sum L (a + b)/2 / sum L.
/// The rational parts are exact integers over integer denominators; each becomes an interval by
/// one directed division; the square roots are directed too.
fn covariance_enclosure(
    segments: &[Segment],
    length_squared: &[Rational],
    prec: Precision,
) -> [[Interval; 3]; 3] {
    let zero = || Interval::from_rational(&Rational::new(), prec);
    let mut sum_l = zero();
    let mut sum_lm: [Interval; 3] = std::array::from_fn(|_| zero());
    let mut sum_lq: [[Interval; 3]; 3] = std::array::from_fn(|_| std::array::from_fn(|_| zero()));
    for (s, l2) in segments.iter().zip(length_squared) {
        let l = Interval::from_rational(l2, prec).sqrt();
        sum_l = sum_l.add(&l);
        let (ea, wa, eb, wb) = (&s.ea, &s.wa, &s.eb, &s.wb);
        let wab = Integer::from(wa * wb);
        let (wa2, wb2) = (Integer::from(wa * wa), Integer::from(wb * wb));
        let m_den = Integer::from(&wab * 2u32);
        let q_den = Integer::from(&wa2 * &wb2) * 6u32;
        for i in 0..3 {
            // m_i = (ea_i wb + eb_i wa) / (2 wa wb)
            let m_num = Integer::from(&ea[i] * wb) + Integer::from(&eb[i] * wa);
            sum_lm[i] = sum_lm[i].add(&l.mul(&Interval::from_ratio(&m_num, &m_den, prec)));
            for j in i..3 {
                // q_ij = [2 (ea_i ea_j wb^2 + eb_i eb_j wa^2) + (ea_i eb_j + eb_i ea_j) wa wb] / (6 wa^2 wb^2)
                let sq =
                    Integer::from(&ea[i] * &ea[j]) * &wb2 + Integer::from(&eb[i] * &eb[j]) * &wa2;
                let mixed =
                    (Integer::from(&ea[i] * &eb[j]) + Integer::from(&eb[i] * &ea[j])) * &wab;
                let q_num = sq * 2u32 + mixed;
                sum_lq[i][j] =
                    sum_lq[i][j].add(&l.mul(&Interval::from_ratio(&q_num, &q_den, prec)));
            }
        }
    }
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let (r, c) = (i.min(j), i.max(j));
            // A non-empty curve has positive length, so the division is defined; an enclosure
            // that cannot exclude 0 (impossible for exact positive lengths) widens to everything.
            match sum_lm[i].mul(&sum_lm[j]).div_positive(&sum_l) {
                Some(cc) => sum_lq[r][c].sub(&cc),
                None => Interval::everything(prec),
            }
        })
    })
}

/// The unit vector along c_B - c_A, or along A's first face normal when the centroids coincide.
fn fallback_normal(towards_b: &[Rational; 3], a: &ConvexPolyhedron, prec: Precision) -> [Float; 3] {
    let dir: [Rational; 3] = if towards_b.iter().any(|x| *x != 0) {
        towards_b.clone()
    } else {
        let c = a.faces()[0].plane.coefficients();
        [0, 1, 2].map(|k| Rational::from(&c[k]))
    };
    let p = prec.bits();
    let norm2 = dir
        .iter()
        .fold(Rational::new(), |acc, x| acc + Rational::from(x * x));
    let norm = Float::with_val(p, &norm2).sqrt();
    dir.map(|x| Float::with_val(p, &x) / &norm)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube(o: [i64; 3], s: i64) -> ConvexPolyhedron {
        let pts: Vec<Point> = (0..8)
            .map(|i| {
                let c = [0, 1, 2].map(|k| Rational::from(o[k] + s * ((i >> k) & 1) as i64));
                Point::from_rationals(&c)
            })
            .collect();
        ConvexPolyhedron::from_points(&pts).unwrap()
    }

    #[test]
    fn classification_of_cube_pairs() {
        let p = Precision(256);
        let a = cube([0, 0, 0], 2);
        // Corner overlap: a unit cube.
        let c = contact(&a, &cube([1, 1, 1], 2), None, p).unwrap();
        let ContactOutcome::Overlap(o) = c.outcome else {
            panic!("expected overlap")
        };
        assert_eq!(o.volume, 1);
        assert_eq!(o.contact_point, [0, 1, 2].map(|_| Rational::from((3, 2))));
        o.intersection.validate().unwrap();
        // Touching along a face, an edge, at a vertex; separated.
        for (off, kind) in [
            ([2, 0, 0], TouchKind::Face),
            ([2, 2, 0], TouchKind::Edge),
            ([2, 2, 2], TouchKind::Vertex),
        ] {
            let c = contact(&a, &cube(off, 2), None, p).unwrap();
            match c.outcome {
                ContactOutcome::Touching { kind: k, .. } => assert_eq!(k, kind),
                other => panic!("{off:?}: {other:?}"),
            }
        }
        let c = contact(&a, &cube([3, 0, 0], 2), None, p).unwrap();
        let ContactOutcome::Separated(sp) = c.outcome else {
            panic!()
        };
        let x2 = Plane::from_integers([1, 0, 0, -2].map(Integer::from)).unwrap();
        let k = a.faces().iter().position(|f| f.plane == x2).unwrap();
        assert_eq!(sp.candidate, Candidate::FaceA(k));
        assert_eq!(c.candidates_tested, k + 1);
        // Invalid hints are input errors.
        let far = cube([3, 0, 0], 2);
        for bad in [
            Candidate::FaceA(99),
            Candidate::Edges {
                a: (1, 0),
                b: (0, 1),
            },
            Candidate::Edges {
                a: (0, 7),
                b: (0, 1),
            },
        ] {
            assert!(matches!(
                contact(&a, &far, Some(bad), p),
                Err(ContactError::InvalidHint(_))
            ));
        }
        // With the hint, it is found first.
        let c = contact(&a, &cube([3, 0, 0], 2), Some(Candidate::FaceA(k)), p).unwrap();
        assert_eq!(c.candidates_tested, 1);
    }

    #[test]
    fn identical_grains_give_a_symmetric_curve() {
        let a = cube([0, 0, 0], 2);
        let c = contact(&a, &a, None, Precision(256)).unwrap();
        let ContactOutcome::Overlap(o) = c.outcome else {
            panic!()
        };
        assert!(o.origins.iter().all(|x| *x == FaceOrigin::AB));
        assert_eq!(o.shell_curve.len(), 12);
        // The cube's edge set is isotropic: no simple smallest eigenvalue, fallback normal.
        assert_eq!(o.normal_status, NormalStatus::RepeatedEigenvalue);
        assert!(o.normal.iter().all(|x| x.is_finite()));
    }
}
