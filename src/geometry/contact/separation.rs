//! The paper's separating-plane search, exact: the candidates (faces of A, faces of B, pairs of
//! edges) in the documented order, the hint first, each plane oriented and classified.

use super::{Candidate, ContactError, SeparatingPlane};
use crate::exact::{Plane, Point};
use crate::geometry::polyhedron::ConvexPolyhedron;
use rug::Integer;
use std::cmp::Ordering;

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

pub(super) fn check_hint(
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
