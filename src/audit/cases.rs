//! Golden contact cases taken from a state (`polyoracle contact-cases`): every candidate pair of
//! the state's exact world shapes is recomputed with the exact contact, and the overlaps that
//! test an engine hardest are written as `contact` cases (`polyoracle-cases/1`), each with the
//! two exact world shapes and the pair's k_n:
//!
//! - **smallest**: the smallest exact volumes V_I;
//! - **most_faces**: the intersections with the most faces;
//! - **ill_conditioned**: the smallest relative eigenvalue gap of the shell curve's covariance,
//!   (l2 - l1) / l3 for its eigenvalues l1 <= l2 <= l3: the least-squares normal is the
//!   eigenvector of l1, and a small gap makes it sensitive to every error in the curve. A normal
//!   left to the fallback (degenerate curve, eigenvalue not certified simple) counts as gap 0;
//! - **pieces**: contacts of a piece of a crushed grain (a body named `PARENT.K`), the deepest
//!   generations first.
//!
//! The categories are filled in that order, each with pairs no earlier category took. Within a
//! category the order is by its measure, then by the pair, so the file depends on the state and
//! the options alone. The measures only choose the cases: the volume and the face count are
//! exact; the gap is computed in f64 from the covariance's correctly rounded midpoint (nalgebra's
//! symmetric eigen-solver), a deterministic value that decides nothing of the golden outputs.

use super::state::{EngineContact, State, exact_json, id_text, vertices_json};
use super::{AuditError, exact_contact};
use crate::exact::{Precision, rational_to_f64};
use crate::geometry::ContactOutcome;
use crate::geometry::broad_phase::{Aabb, candidate_pairs};
use crate::geometry::contact::{NormalStatus, Overlap};
use crate::io::cases::case_file_text;
use rug::Rational;
use serde_json::{Map, Value, json};
use std::cmp::Ordering;

/// How many cases of each category to take.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Selection {
    /// The smallest volumes.
    pub smallest: usize,
    /// The most faces.
    pub most_faces: usize,
    /// The most ill-conditioned normals.
    pub ill_conditioned: usize,
    /// Contacts of pieces of crushed grains.
    pub pieces: usize,
}

/// The category names, in the order they are filled.
pub const CATEGORIES: [&str; 4] = ["smallest", "most_faces", "ill_conditioned", "pieces"];

/// What the selection saw and took.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SelectionCounts {
    /// Candidate pairs evaluated (pairs of two fixed bodies are skipped).
    pub pairs: u64,
    /// Exact overlaps among them.
    pub overlaps: u64,
    /// Overlaps involving a piece.
    pub piece_overlaps: u64,
    /// Cases taken per category, in [`CATEGORIES`] order.
    pub taken: [usize; 4],
}

/// One exact overlap and its measures.
struct Entry {
    pair: (usize, usize),
    volume: Rational,
    faces: usize,
    gap: f64,
    status: NormalStatus,
    /// The deepest piece generation of the two bodies (0: neither is a piece).
    generation: usize,
}

/// The generation of a body from its name: the number of `.K` suffixes (0 for a grain or wall).
fn generation(name: Option<&str>) -> usize {
    name.map_or(0, |n| n.matches('.').count())
}

/// (l2 - l1) / l3 of the covariance's eigenvalues (0 for a fallback normal or a zero matrix).
fn eigen_gap(o: &Overlap) -> f64 {
    if o.normal_status != NormalStatus::Ok {
        return 0.0;
    }
    let m = nalgebra::Matrix3::from_fn(|i, j| o.covariance[i][j].to_f64());
    let mut l: Vec<f64> = nalgebra::SymmetricEigen::new(m)
        .eigenvalues
        .iter()
        .copied()
        .collect();
    l.sort_by(f64::total_cmp);
    let gap = (l[1] - l[0]) / l[2];
    if gap.is_finite() && gap >= 0.0 {
        gap
    } else {
        0.0
    }
}

/// The reported contact of pair (i, j), if the state has one.
fn reported(state: &State, pair: (usize, usize)) -> Option<&EngineContact> {
    state
        .contacts
        .binary_search_by(|c| c.key().cmp(&pair))
        .ok()
        .map(|k| &state.contacts[k])
}

/// The body's name for a note: its id, and its name when it has one.
fn body_text(state: &State, i: usize) -> String {
    let b = &state.bodies[i];
    match &b.name {
        Some(n) => format!("{} ({n})", id_text(&b.id)),
        None => id_text(&b.id),
    }
}

/// The case file of the selected overlaps of `state` (see the module documentation), and what
/// was seen and taken. `source` names the state in the notes (give a file name, not a path, for
/// a file that does not depend on where the state lies); case ids are `PREFIX-CATEGORY-NNN`.
/// `progress(done, total)` follows the pairs.
pub fn contact_cases(
    state: &State,
    source: &str,
    prefix: &str,
    sel: &Selection,
    precision: Precision,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<(String, SelectionCounts), AuditError> {
    let boxes: Vec<Aabb> = state.bodies.iter().map(|b| b.aabb).collect();
    let pairs: Vec<(usize, usize)> = candidate_pairs(&boxes)
        .into_iter()
        .filter(|&(i, j)| !(state.bodies[i].fixed && state.bodies[j].fixed))
        .collect();
    let mut counts = SelectionCounts::default();
    let mut entries = Vec::new();
    let total = pairs.len() as u64;
    for (done, &(i, j)) in pairs.iter().enumerate() {
        let (a, b) = (&state.bodies[i], &state.bodies[j]);
        let c = exact_contact(a, b, precision)?;
        counts.pairs += 1;
        if let ContactOutcome::Overlap(o) = &c.outcome {
            counts.overlaps += 1;
            let g = generation(a.name.as_deref()).max(generation(b.name.as_deref()));
            if g > 0 {
                counts.piece_overlaps += 1;
            }
            entries.push(Entry {
                pair: (i, j),
                volume: o.volume.clone(),
                faces: o.intersection.faces().len(),
                gap: eigen_gap(o),
                status: o.normal_status,
                generation: g,
            });
        }
        progress(done as u64 + 1, total);
    }
    type Order = fn(&Entry, &Entry) -> Ordering;
    type Eligible = fn(&Entry) -> bool;
    let orders: [(usize, Order, Eligible); 4] = [
        (
            sel.smallest,
            |x, y| x.volume.cmp(&y.volume).then(x.pair.cmp(&y.pair)),
            |_| true,
        ),
        (
            sel.most_faces,
            |x, y| y.faces.cmp(&x.faces).then(x.pair.cmp(&y.pair)),
            |_| true,
        ),
        (
            sel.ill_conditioned,
            |x, y| x.gap.total_cmp(&y.gap).then(x.pair.cmp(&y.pair)),
            |_| true,
        ),
        (
            sel.pieces,
            |x, y| y.generation.cmp(&x.generation).then(x.pair.cmp(&y.pair)),
            |e| e.generation > 0,
        ),
    ];
    let mut taken = vec![false; entries.len()];
    let mut lines = Vec::new();
    let mut index: Vec<usize> = (0..entries.len()).collect();
    for (k, (count, order, eligible)) in orders.iter().enumerate() {
        index.sort_by(|&x, &y| order(&entries[x], &entries[y]));
        let picked: Vec<usize> = index
            .iter()
            .copied()
            .filter(|&e| !taken[e] && eligible(&entries[e]))
            .take(*count)
            .collect();
        for (rank, &e) in picked.iter().enumerate() {
            taken[e] = true;
            lines.push(
                case_json(state, source, prefix, CATEGORIES[k], rank + 1, &entries[e]).to_string(),
            );
        }
        counts.taken[k] = picked.len();
    }
    Ok((case_file_text(&lines), counts))
}

fn case_json(
    state: &State,
    source: &str,
    prefix: &str,
    category: &str,
    rank: usize,
    e: &Entry,
) -> Value {
    let (i, j) = e.pair;
    let note = format!(
        "{source}, step {}: bodies {} (a) and {} (b); {category} #{rank}: V_I = {:e} (exact overlap), {} faces, eigenvalue gap {:e}, normal {}{}",
        state.header.step,
        body_text(state, i),
        body_text(state, j),
        rational_to_f64(&e.volume),
        e.faces,
        e.gap,
        e.status.label(),
        if e.generation > 0 {
            format!(", piece generation {}", e.generation)
        } else {
            String::new()
        }
    );
    let k_n = state.pair_k_n(reported(state, e.pair), i, j);
    Value::Object(contact_case(
        format!("{prefix}-{category}-{rank:03}"),
        note,
        k_n.as_ref(),
        state,
        e.pair,
    ))
}

/// The `contact` case of bodies `a` and `b` of `state` (their exact world vertices) with `k_n`
/// when known; its keys in the order the case files show them.
pub(super) fn contact_case(
    id: String,
    note: String,
    k_n: Option<&Rational>,
    state: &State,
    (a, b): (usize, usize),
) -> Map<String, Value> {
    let mut case = Map::new();
    case.insert("id".into(), json!(id));
    case.insert("op".into(), json!("contact"));
    case.insert("note".into(), json!(note));
    if let Some(k) = k_n {
        case.insert("k_n".into(), exact_json(k));
    }
    for (key, body) in [("a", a), ("b", b)] {
        let vertices = vertices_json(&state.bodies[body].shape);
        case.insert(key.into(), json!({ "vertices": vertices }));
    }
    case
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generations_count_the_piece_suffixes() {
        assert_eq!(generation(None), 0);
        assert_eq!(generation(Some("g12")), 0);
        assert_eq!(generation(Some("g12.3")), 1);
        assert_eq!(generation(Some("g12.3.0")), 2);
    }
}
