//! The certified separating-candidate search (module documentation of [`super`]).

use super::*;

/// The certified separating-plane search: for grains whose intersection [`lazy_contact`] proved
/// empty, the candidate the exact search ([`crate::geometry::contact::find_separating_plane`] on the exact
/// world shapes, `hint` first) returns, in the grains' local indices; `None` when not proved.
///
/// The exact search walks the candidates in the world shapes' canonical order (vertices sorted
/// lexicographically, faces by their loops) and returns the first that separates strictly. The
/// world order is proved from the vertex enclosures (every comparison decided); each candidate's
/// verdict is proved from the enclosures as in [`crate::geometry::enclosure::hint_separates`]: certainly
/// failing candidates are passed, the first certainly strict one is the answer, and any candidate
/// whose verdict is uncertain (it might be weak or strict) stops the proof.
pub fn lazy_separation(a: &Posed, b: &Posed, hint: Option<&Candidate>) -> Option<Candidate> {
    let (oa, ob) = (WorldOrder::of(a)?, WorldOrder::of(b)?);
    let (pa, pb) = (a.world.planes(a.local), b.world.planes(b.local));
    let (va, vb) = (&a.world.vertices, &b.world.vertices);
    // Verdict of a candidate in local indices: Some(true) strict, Some(false) fails.
    let verdict = |c: &Candidate| -> Option<bool> {
        match c {
            Candidate::FaceA(f) => all_outside(pa.get(*f)?, vb),
            Candidate::FaceB(g) => all_outside(pb.get(*g)?, va),
            Candidate::Edges { a: ea, b: eb } => edge_verdict(va, vb, *ea, *eb),
        }
    };
    // A hint that names no candidate is the exact path's to report.
    let valid = |c: &Candidate| match c {
        Candidate::FaceA(f) => *f < pa.len(),
        Candidate::FaceB(g) => *g < pb.len(),
        Candidate::Edges { a: ea, b: eb } => {
            ea.0 < ea.1
                && eb.0 < eb.1
                && a.local.edges.binary_search(ea).is_ok()
                && b.local.edges.binary_search(eb).is_ok()
        }
    };
    let mut tried_hint = None;
    if let Some(h) = hint {
        if !valid(h) {
            return None;
        }
        match verdict(h)? {
            true => return Some(h.clone()),
            false => tried_hint = Some(h.clone()),
        }
    }
    let faces_a = oa.faces.iter().map(|&f| Candidate::FaceA(f));
    let faces_b = ob.faces.iter().map(|&g| Candidate::FaceB(g));
    for c in faces_a.chain(faces_b) {
        if Some(&c) == tried_hint.as_ref() {
            continue;
        }
        if verdict(&c)? {
            return Some(c);
        }
    }
    for ea in &oa.edges {
        for eb in &ob.edges {
            let c = Candidate::Edges { a: *ea, b: *eb };
            if Some(&c) == tried_hint.as_ref() {
                continue;
            }
            if verdict(&c)? {
                return Some(c);
            }
        }
    }
    None
}

/// A shape's world canonical order, proved from its vertex enclosures: faces (local indices) in
/// world face order, and edges in world edge order written as local pairs (smaller local index
/// first, as local candidates are).
struct WorldOrder {
    faces: Vec<usize>,
    edges: Vec<(usize, usize)>,
}

impl WorldOrder {
    fn of(p: &Posed) -> Option<WorldOrder> {
        let v = &p.world.vertices;
        let n = v.len();
        // Lexicographic comparison of enclosures: decided only when some coordinate separates
        // before any uncertain one.
        let cmp = |i: usize, j: usize| -> Option<Ordering> {
            for (x, y) in v[i].iter().zip(&v[j]) {
                if x.hi < y.lo {
                    return Some(Ordering::Less);
                }
                if x.lo > y.hi {
                    return Some(Ordering::Greater);
                }
                // Equal only when both are the same exact point.
                if !(x.lo == x.hi && y.lo == y.hi && x.lo == y.lo) {
                    return None;
                }
            }
            None
        };
        let mut order: Vec<usize> = (0..n).collect();
        let mut ok = true;
        order.sort_by(|&i, &j| {
            if i == j {
                return Ordering::Equal;
            }
            cmp(i, j).unwrap_or_else(|| {
                ok = false;
                Ordering::Equal
            })
        });
        // Every adjacent pair decided proves the whole order (a total order on distinct values).
        if !ok
            || order
                .windows(2)
                .any(|w| cmp(w[0], w[1]) != Some(Ordering::Less))
        {
            return None;
        }
        let mut rank = vec![0usize; n];
        for (r, &i) in order.iter().enumerate() {
            rank[i] = r;
        }
        let mut faces: Vec<(Vec<usize>, usize)> = p
            .shape
            .faces()
            .iter()
            .enumerate()
            .map(|(f, face)| {
                let mut c: Vec<usize> = face.corners.iter().map(|&i| rank[i]).collect();
                let k = (0..c.len()).min_by_key(|&i| c[i]).unwrap_or(0);
                c.rotate_left(k);
                (c, f)
            })
            .collect();
        faces.sort();
        let mut edges: Vec<((usize, usize), (usize, usize))> =
            crate::geometry::contact::edges(p.shape)
                .into_iter()
                .map(|(i, j)| {
                    let (x, y) = (rank[i], rank[j]);
                    ((x.min(y), x.max(y)), (i, j))
                })
                .collect();
        edges.sort();
        Some(WorldOrder {
            faces: faces.into_iter().map(|(_, f)| f).collect(),
            edges: edges.into_iter().map(|(_, e)| e).collect(),
        })
    }
}

/// The verdict of a face plane of one grain against the other grain's vertices: strict when
/// every vertex is certainly outside, fails when one is certainly inside, `None` otherwise (the
/// plane's own grain is on it and inside, exactly).
fn all_outside(pl: &FPlane, others: &[V]) -> Option<bool> {
    let mut uncertain = false;
    for y in others {
        match side(pl, y) {
            -1 => return Some(false),
            0 => uncertain = true,
            _ => {}
        }
    }
    (!uncertain).then_some(true)
}

/// The verdict of the edge-edge candidate (local edges, each written smaller index first: the
/// direction of a world edge runs from its smaller world index, but a positive or negative
/// multiple of the normal gives the same plane, oriented afterwards).
fn edge_verdict(va: &[V], vb: &[V], ea: (usize, usize), eb: (usize, usize)) -> Option<bool> {
    let n = cross(&sub(&va[ea.1], &va[ea.0]), &sub(&vb[eb.1], &vb[eb.0]));
    let p = &va[ea.0];
    let sign = |y: &V| -> i8 {
        let s = dot(&n, &sub(y, p));
        if s.is_positive() {
            1
        } else if s.is_negative() {
            -1
        } else {
            0
        }
    };
    // A's side: both signs certain -> no candidate plane (fails); one sign -> orientation.
    let (mut below, mut above, mut uncertain) = (false, false, false);
    for (k, y) in va.iter().enumerate() {
        if k == ea.0 || k == ea.1 {
            continue;
        }
        match sign(y) {
            1 => above = true,
            -1 => below = true,
            _ => uncertain = true,
        }
        if below && above {
            return Some(false);
        }
    }
    if uncertain || !(below || above) {
        return None;
    }
    let a_side = if below { -1 } else { 1 };
    let mut unsure = false;
    for y in vb {
        let s = sign(y);
        if s == a_side {
            return Some(false);
        }
        if s == 0 {
            unsure = true;
        }
    }
    (!unsure).then_some(true)
}
