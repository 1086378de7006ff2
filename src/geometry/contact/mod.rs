//! Exact contact geometry of two convex grains (paper section 3): separating-plane search,
//! intersection polyhedron, contact point, shell intersection curve and its least-squares normal.
//!
//! Exact: the classification (separated / touching / overlap), the separating plane, the
//! intersection polyhedron, its volume and centroid, the shell curve and the squared lengths of its
//! segments. Irrational, in MPFR at a [`Precision`]: the length-weighted covariance of the shell
//! curve (its weights are square roots), its eigenvector (the normal) and the normal force. The one
//! decision about an irrational value, "is the smallest eigenvalue simple?", is certified with
//! interval arithmetic ([`crate::exact::interval`]) or reported as not certified.

mod curve;
mod hints;
mod overlap;
mod separation;
#[cfg(test)]
mod tests;

pub use curve::covariance_rounded;
pub use hints::{IndexMaps, Towards};
pub use separation::{candidate_count, edges, find_separating_plane};

use super::halfspace::Intersection;
use super::polyhedron::ConvexPolyhedron;
use crate::exact::{Plane, Point, Precision};
use overlap::overlap_quantities;
use rug::{Float, Rational};
use separation::check_hint;
use serde_json::{Value, json};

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

impl Candidate {
    /// The candidate as case files, results and checkpoints write it:
    /// `{"kind": "face_a", "face": i}`, `{"kind": "face_b", "face": j}` or
    /// `{"kind": "edges", "edge_a": [i, j], "edge_b": [k, l]}`.
    pub fn to_json(&self) -> Value {
        match self {
            Candidate::FaceA(i) => json!({"kind": "face_a", "face": i}),
            Candidate::FaceB(j) => json!({"kind": "face_b", "face": j}),
            Candidate::Edges { a, b } => {
                json!({"kind": "edges", "edge_a": [a.0, a.1], "edge_b": [b.0, b.1]})
            }
        }
    }

    /// The candidate read from the form [`Candidate::to_json`] writes (other keys ignored). A
    /// problem is reported by `err(field, message)`, the field below the candidate (`kind`,
    /// `face`, `edge_a[1]`); whether the indices fit the grains is the caller's to check.
    pub fn from_json<E>(v: &Value, err: impl Fn(&str, String) -> E) -> Result<Candidate, E> {
        let index = |x: Option<&Value>, field: &str| -> Result<usize, E> {
            let x = x.ok_or_else(|| err(field, "missing".into()))?;
            x.as_u64()
                .and_then(|x| usize::try_from(x).ok())
                .ok_or_else(|| err(field, "expected a non-negative integer".into()))
        };
        let pair = |field: &str| -> Result<(usize, usize), E> {
            let a = v
                .get(field)
                .and_then(Value::as_array)
                .ok_or_else(|| err(field, "expected [i, j]".into()))?;
            if a.len() != 2 {
                return Err(err(field, format!("expected 2 indices, found {}", a.len())));
            }
            Ok((
                index(a.first(), &format!("{field}[0]"))?,
                index(a.get(1), &format!("{field}[1]"))?,
            ))
        };
        let kind = v.get("kind").and_then(Value::as_str).ok_or_else(|| {
            err(
                "kind",
                "expected \"face_a\", \"face_b\" or \"edges\"".into(),
            )
        })?;
        Ok(match kind {
            "face_a" => Candidate::FaceA(index(v.get("face"), "face")?),
            "face_b" => Candidate::FaceB(index(v.get("face"), "face")?),
            "edges" => Candidate::Edges {
                a: pair("edge_a")?,
                b: pair("edge_b")?,
            },
            other => return Err(err("kind", format!("unknown kind \"{other}\""))),
        })
    }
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
    /// certified, at every level of `NORMAL_LADDER`: fallback normal.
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
    /// (`super::normal`), or the fallback normal rounded.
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
