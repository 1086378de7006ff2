//! The audit of another engine: read its state (`state`), recompute every pair whose boxes
//! touch exactly, and measure the engine's errors against the exact contact.
//!
//! **Pairs.** The pairs audited are the union of the broad-phase candidates (outward-rounded
//! boxes that touch: no pair with a common point is left out,
//! `crate::geometry::broad_phase`) and the pairs the engine reports. Candidate pairs of two
//! bodies marked `fixed` that the engine does not report are skipped (engines do not compute
//! them). Each pair gets the exact [`contact`] (no hint): `overlap` (positive volume),
//! `touching` (zero volume) or `separated`, decided exactly.
//!
//! **Kinds.** *matched*: exact overlap, reported; *missed*: exact overlap, not reported;
//! *ghost*: reported, but exactly separated or only touching. For a reported contact A and B
//! are the pair as the engine writes it (`[a, b]`), for a missed one the body order of the file.
//!
//! **Errors of a matched contact** (the engine's f64 values taken at their exact values; ours
//! exact or MPFR at the precision given):
//! - `volume_rel` = |V_e - V| / V: exact, correctly rounded;
//! - `point_rel` = |p_e - p| / d with d = (6 V_s / pi)^(1/3) the equivalent-sphere diameter of
//!   the smaller grain (volume V_s): the squared distance exact, the root, d and the quotient in
//!   MPFR, rounded to f64;
//! - `normal_angle_deg`: the angle between the engine's normal (turned to point from A to B by the
//!   header's `normal_from`) and the exact shell-curve normal, atan2(|n_e x n|, n_e . n) in
//!   degrees, MPFR. Above 90 degrees the normal is **flipped**. When our normal is a documented
//!   fallback (status `degenerate_curve` or `repeated_eigenvalue`: the paper's normal is not
//!   determined) the angle is not checked and only a flip is counted;
//! - `normal_force_rel` = |F_e - k_n V| / (k_n V), when the engine gives a normal force and the
//!   pair's k_n is known (the contact's `k_n`, else the header's, else the bodies' combined by
//!   `k_n_rule`); F_e is a given magnitude, or the component of a given force vector (on B)
//!   along the engine's own normal (a force pulling the grains together is negative). Exact for a
//!   magnitude, MPFR for a vector.
//!
//! **Memory.** The bodies (exact shapes) and one compact record per reported contact are held,
//! and the pairs to evaluate (32 bytes each; the broad phase's 16-byte candidate list is freed
//! once they are merged with the reported pairs). Everything else is bounded: per quantity a
//! fixed log-scale histogram, the worst 20 contacts, up to 100 examples of each finding; the
//! per-contact rows stream to `contacts.csv`.

pub(crate) mod cases;
mod measure;
pub(crate) mod report;
pub(crate) mod state;
mod stats;
mod thresholds;

pub use cases::{CATEGORIES, Selection, SelectionCounts, contact_cases};
pub use report::{Audited, write_report};
pub use state::{
    EngineContact, EngineForce, ForcesOn, Header, KnRule, NormalFrom, State, StateBody,
    engine_state_text, read_state, vertices_json,
};

pub use measure::{CSV_HEAD, Kind, Measured, QUANTITIES, value_text};
pub use stats::{
    BINS_PER_DECADE, Counts, Distribution, Group, HIGHEST_EXPONENT, LISTED, LOWEST_EXPONENT,
    MAX_GROUPS, RankKey, Summary, Top, WORST, exceeded_text,
};
pub use thresholds::{THRESHOLDS_FORMAT, Thresholds, parse_thresholds};

use crate::exact::{Precision, rational_to_f64};
use crate::geometry::broad_phase::{Aabb, candidate_pairs};
use crate::geometry::{Contact, ContactOutcome, contact};
use measure::{csv_row, measure, rounded};
use rug::Rational;
use state::id_text;
use std::io::Write;
use thresholds::severity_of;

/// What went wrong in an audit (not the engine's errors: ours).
#[derive(Debug)]
pub enum AuditError {
    /// An exact contact failed (a bug, reported).
    Internal(String),
    /// Writing failed.
    Io(std::path::PathBuf, std::io::Error),
}

impl std::fmt::Display for AuditError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            AuditError::Internal(m) => f.write_str(m),
            AuditError::Io(p, e) => write!(f, "{}: {e}", p.display()),
        }
    }
}

impl std::error::Error for AuditError {}

/// Options of an audit.
#[derive(Clone, Debug)]
pub struct Options {
    /// MPFR precision of our normals and of the irrational error measures.
    pub precision: Precision,
    /// Break the distributions down by this key of the contacts' `flags`.
    pub by: Option<String>,
}

/// The exact contact of two bodies of a state (no hint); a failure is ours, named by the bodies.
fn exact_contact(a: &StateBody, b: &StateBody, prec: Precision) -> Result<Contact, AuditError> {
    contact(&a.shape, &b.shape, None, prec).map_err(|e| {
        AuditError::Internal(format!(
            "contact of bodies {} and {}: {e}",
            id_text(&a.id),
            id_text(&b.id)
        ))
    })
}

/// Audits `state`: every pair (module documentation), one row per matched, missed and ghost
/// contact to `csv` (after [`CSV_HEAD`]), `progress(done, total)` after each pair.
pub fn audit(
    state: &State,
    t: &Thresholds,
    opts: &Options,
    csv: &mut dyn Write,
    csv_path: &std::path::Path,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<Summary, AuditError> {
    let io = |e| AuditError::Io(csv_path.to_path_buf(), e);
    csv.write_all(CSV_HEAD.as_bytes()).map_err(io)?;
    let boxes: Vec<Aabb> = state.bodies.iter().map(|b| b.aabb).collect();
    let candidates = candidate_pairs(&boxes);
    let reported = &state.contacts;
    // The union of candidate and reported pairs, in order.
    let mut work: Vec<(usize, usize, Option<usize>)> = Vec::with_capacity(candidates.len());
    let (mut i, mut j) = (0, 0);
    let mut s = Summary::new();
    s.counts.bodies = state.bodies.len() as u64;
    s.counts.engine_contacts = reported.len() as u64;
    s.counts.candidate_pairs = candidates.len() as u64;
    while i < candidates.len() || j < reported.len() {
        let ck = candidates.get(i).copied();
        let rk = reported.get(j).map(EngineContact::key);
        // Take the candidate when it comes first (or alone), the report when it comes first
        // (or alone), both when they name the same pair.
        let take_candidate = match (ck, rk) {
            (Some(c), Some(r)) => c <= r,
            (Some(_), None) => true,
            _ => false,
        };
        let take_report = match (ck, rk) {
            (Some(c), Some(r)) => r <= c,
            (None, Some(_)) => true,
            _ => false,
        };
        if take_report {
            let r = rk.expect("a report");
            work.push((r.0, r.1, Some(j)));
            j += 1;
            if take_candidate {
                i += 1;
            }
        } else if let Some(c) = ck {
            if state.bodies[c.0].fixed && state.bodies[c.1].fixed {
                s.counts.skipped_fixed_pairs += 1;
            } else {
                work.push((c.0, c.1, None));
            }
            i += 1;
        }
    }
    drop(candidates);
    let total = work.len() as u64;
    let prec = opts.precision;
    for (done, (x, y, rep)) in work.into_iter().enumerate() {
        let engine = rep.map(|k| &reported[k]);
        let (a, b) = match engine {
            Some(c) => (c.a, c.b),
            None => (x, y),
        };
        let (ba, bb) = (&state.bodies[a], &state.bodies[b]);
        let exact = exact_contact(ba, bb, prec)?;
        let vs = ba.volume.clone().min(bb.volume.clone());
        let k_n = state.pair_k_n(engine, a, b);
        let mut m = Measured {
            kind: Kind::Matched,
            pair: (a, b),
            engine: engine.cloned(),
            outcome: "separated",
            volume: None,
            point: None,
            normal: None,
            normal_status: None,
            relative_volume: 0.0,
            errors: [None; 4],
            beyond_f64: Vec::new(),
            flipped: false,
            checked: true,
            k_n: k_n.clone(),
            severity: 0.0,
            worst_quantity: "",
        };
        let floor = t.check_above_relative_volume;
        match &exact.outcome {
            ContactOutcome::Overlap(o) => {
                s.counts.exact_overlaps += 1;
                m.outcome = "overlap";
                m.volume = Some(rational_to_f64(&o.volume));
                m.point = Some(o.contact_point.clone().map(|q| rational_to_f64(&q)));
                m.normal = Some(o.normal_f64);
                m.normal_status = Some(o.normal_status.label());
                m.relative_volume = rounded(&Rational::from(&o.volume / &vs), 4, &mut m.beyond_f64);
                m.checked = m.relative_volume > floor;
                match engine {
                    Some(c) => {
                        let (errors, beyond, flipped) =
                            measure(state, c, o, &vs, k_n.as_ref(), prec);
                        m.errors = errors;
                        m.beyond_f64.extend(beyond);
                        m.flipped = flipped;
                    }
                    None => m.kind = Kind::Missed,
                }
            }
            other => {
                if matches!(other, ContactOutcome::Touching { .. }) {
                    s.counts.exact_touching += 1;
                    m.outcome = "touching";
                }
                match engine {
                    Some(c) => {
                        m.kind = Kind::Ghost;
                        let ve = Rational::from_f64(c.volume).expect("finite engine value");
                        m.relative_volume = rounded(&(ve / &vs), 4, &mut m.beyond_f64);
                    }
                    None => {
                        s.counts.pairs_evaluated += 1;
                        progress(done as u64 + 1, total);
                        continue;
                    }
                }
            }
        }
        s.counts.pairs_evaluated += 1;
        severity_of(&mut m, t);
        csv.write_all(csv_row(state, &m).as_bytes()).map_err(io)?;
        s.record(&m, t, opts.by.as_deref());
        progress(done as u64 + 1, total);
    }
    Ok(s)
}
