//! The audit of another engine: read its state ([`state`]), recompute every pair whose boxes
//! touch exactly, and measure the engine's errors against the exact contact.
//!
//! **Pairs.** The pairs audited are the union of the broad-phase candidates (outward-rounded
//! boxes that touch: no pair with a common point is left out,
//! [`crate::geometry::broad_phase`]) and the pairs the engine reports. Candidate pairs of two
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

pub mod cases;
pub mod report;
pub mod state;

use crate::exact::{Precision, rational_to_f64};
use crate::geometry::broad_phase::{Aabb, candidate_pairs};
use crate::geometry::contact::{NormalStatus, Overlap};
use crate::geometry::{ContactOutcome, contact};
use rug::float::Constant;
use rug::{Float, Rational};
use serde_json::Value;
use state::{EngineContact, EngineForce, ForcesOn, NormalFrom, State, StateError, id_text};
use std::collections::BTreeMap;
use std::io::Write;

/// The format tag of a thresholds file.
pub const THRESHOLDS_FORMAT: &str = "polyoracle-audit-thresholds/1";

/// The four measured quantities, in report order: (key, what it is).
pub const QUANTITIES: [(&str, &str); 4] = [
    ("volume_rel", "relative volume error |V_e - V| / V"),
    (
        "point_rel",
        "contact-point distance / equivalent diameter of the smaller grain",
    ),
    ("normal_angle_deg", "normal angle (degrees)"),
    (
        "normal_force_rel",
        "relative normal-force error |F_e - k_n V| / (k_n V)",
    ),
];

/// Limits of the verdict; `None` is not checked.
#[derive(Clone, Debug, PartialEq)]
pub struct Thresholds {
    /// Largest allowed value of each quantity of [`QUANTITIES`], in that order.
    pub max: [Option<f64>; 4],
    /// Largest allowed number of missed contacts.
    pub missed: Option<u64>,
    /// Largest allowed number of ghost contacts.
    pub ghost: Option<u64>,
    /// Largest allowed number of flipped normals.
    pub flipped_normals: Option<u64>,
    /// Contacts whose exact V / V_s is at or below this are measured but not checked (and missed
    /// ones not counted against `missed`): for engines that ignore tiny contacts on purpose.
    pub check_above_relative_volume: f64,
}

impl Default for Thresholds {
    /// Strict defaults: about what a correct double-precision engine achieves on
    /// well-conditioned contacts (each error changes the contact force by about 1e-6).
    fn default() -> Self {
        Thresholds {
            max: [Some(1e-6), Some(1e-6), Some(1e-4), Some(1e-6)],
            missed: Some(0),
            ghost: Some(0),
            flipped_normals: Some(0),
            check_above_relative_volume: 0.0,
        }
    }
}

/// Reads a thresholds file (`polyoracle-audit-thresholds/1`): every key optional (default as in
/// [`Thresholds::default`]), `null` disables a check, unknown keys are an error.
pub fn parse_thresholds(text: &str, at: &str) -> Result<Thresholds, StateError> {
    let e = |field: &str, m: &str| StateError {
        at: at.to_string(),
        field: field.to_string(),
        message: m.to_string(),
    };
    let v: Value =
        crate::fs::parse_json(text).map_err(|x| e("(file)", &format!("malformed JSON: {x}")))?;
    let o = v
        .as_object()
        .ok_or_else(|| e("(file)", "expected an object"))?;
    if o.get("format").and_then(Value::as_str) != Some(THRESHOLDS_FORMAT) {
        return Err(e("format", &format!("expected \"{THRESHOLDS_FORMAT}\"")));
    }
    let mut t = Thresholds::default();
    let limit = |k: &str, x: &Value| -> Result<Option<f64>, StateError> {
        match x {
            Value::Null => Ok(None),
            Value::Number(n) => match n.to_string().parse::<f64>() {
                Ok(f) if f.is_finite() && f >= 0.0 => Ok(Some(f)),
                _ => Err(e(k, "expected a finite number >= 0 or null")),
            },
            _ => Err(e(k, "expected a finite number >= 0 or null")),
        }
    };
    let count = |k: &str, x: &Value| -> Result<Option<u64>, StateError> {
        match x {
            Value::Null => Ok(None),
            Value::Number(n) if n.is_u64() => Ok(n.as_u64()),
            _ => Err(e(k, "expected a non-negative integer or null")),
        }
    };
    for (k, x) in o {
        match k.as_str() {
            "format" => {}
            "missed" => t.missed = count(k, x)?,
            "ghost" => t.ghost = count(k, x)?,
            "flipped_normals" => t.flipped_normals = count(k, x)?,
            "check_above_relative_volume" => {
                t.check_above_relative_volume =
                    limit(k, x)?.ok_or_else(|| e(k, "expected a finite number >= 0"))?;
            }
            _ => match QUANTITIES.iter().position(|q| q.0 == k) {
                Some(i) => t.max[i] = limit(k, x)?,
                None => {
                    return Err(e(
                        k,
                        "unknown key (known: volume_rel, point_rel, normal_angle_deg, normal_force_rel, missed, ghost, flipped_normals, check_above_relative_volume)",
                    ));
                }
            },
        }
    }
    Ok(t)
}

/// What kind of finding a pair is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Kind {
    /// Exact overlap, reported.
    Matched,
    /// Exact overlap, not reported.
    Missed,
    /// Reported, exactly separated or touching.
    Ghost,
}

impl Kind {
    /// Label in reports.
    pub fn label(self) -> &'static str {
        match self {
            Kind::Matched => "matched",
            Kind::Missed => "missed",
            Kind::Ghost => "ghost",
        }
    }
}

/// One audited pair (matched, missed or ghost).
#[derive(Clone, Debug)]
pub struct Measured {
    /// Matched, missed or ghost.
    pub kind: Kind,
    /// (A, B): body indices as used for the exact contact.
    pub pair: (usize, usize),
    /// The engine's contact, if reported.
    pub engine: Option<EngineContact>,
    /// The exact outcome: `overlap`, `touching` or `separated`.
    pub outcome: &'static str,
    /// Exact V, correctly rounded (overlaps).
    pub volume: Option<f64>,
    /// Exact contact point, correctly rounded (overlaps).
    pub point: Option<[f64; 3]>,
    /// Our normal from A to B (overlaps), MPFR rounded.
    pub normal: Option<[f64; 3]>,
    /// Our normal's status label (overlaps).
    pub normal_status: Option<&'static str>,
    /// V / V_s: the exact V for overlaps, the engine's V for ghosts; correctly rounded.
    pub relative_volume: f64,
    /// The errors of [`QUANTITIES`] (matched contacts; `None` where not measurable); an error
    /// beyond the f64 range is infinite here and written from [`Measured::beyond_f64`].
    pub errors: [Option<f64>; 4],
    /// The values beyond the f64 range, as decimals with their true exponent (53-bit MPFR,
    /// rounded to nearest): (k, text), k indexing [`Measured::errors`], 4 for
    /// [`Measured::relative_volume`].
    pub beyond_f64: Vec<(usize, String)>,
    /// The engine's normal points from B to A (angle above 90 degrees).
    pub flipped: bool,
    /// Checked against the limits (its V / V_s above the threshold's floor).
    pub checked: bool,
    /// The pair's k_n if known (exact).
    pub k_n: Option<Rational>,
    /// Largest error / limit (see [`Summary::worst`]); 0 when nothing is exceeded or checked.
    pub severity: f64,
    /// The quantity giving the severity (`missed`, `ghost` for those kinds).
    pub worst_quantity: &'static str,
}

/// Log-scale histogram bins: [`BINS_PER_DECADE`] per decade from 10^[`LOWEST_EXPONENT`] to
/// 10^[`HIGHEST_EXPONENT`]; values below (0 included) and above are counted apart.
pub const BINS_PER_DECADE: i32 = 10;
/// Lower end of the histograms.
pub const LOWEST_EXPONENT: i32 = -18;
/// Upper end of the histograms.
pub const HIGHEST_EXPONENT: i32 = 3;
const NBINS: usize = ((HIGHEST_EXPONENT - LOWEST_EXPONENT) * BINS_PER_DECADE) as usize;

/// The distribution of one quantity in fixed memory.
#[derive(Clone, Debug, PartialEq)]
pub struct Distribution {
    /// Values seen.
    pub count: u64,
    /// Values exactly 0.
    pub zeros: u64,
    /// Smallest and largest value (when count > 0).
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// Sum (for the mean).
    pub sum: f64,
    /// Values in (0, 10^LOWEST).
    pub below: u64,
    /// Values >= 10^HIGHEST.
    pub above: u64,
    /// Values beyond the f64 range (among `above`; not in `min`, `max`, `sum`).
    pub beyond_f64: u64,
    /// Log bins.
    pub bins: Vec<u64>,
}

impl Default for Distribution {
    fn default() -> Self {
        Distribution {
            count: 0,
            zeros: 0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            sum: 0.0,
            below: 0,
            above: 0,
            beyond_f64: 0,
            bins: vec![0; NBINS],
        }
    }
}

impl Distribution {
    /// The lower edge of bin k.
    pub fn edge(k: usize) -> f64 {
        10f64.powf(f64::from(LOWEST_EXPONENT) + k as f64 / f64::from(BINS_PER_DECADE))
    }

    /// Adds a value (>= 0).
    pub fn add(&mut self, x: f64) {
        if x.is_infinite() {
            // Beyond the f64 range (the text is in the contact's row): counted, and above the
            // histogram, but kept out of the minimum, maximum and mean.
            self.count += 1;
            self.beyond_f64 += 1;
            self.above += 1;
            return;
        }
        self.count += 1;
        self.min = self.min.min(x);
        self.max = self.max.max(x);
        self.sum += x;
        if x == 0.0 {
            self.zeros += 1;
        } else if x < Self::edge(0) {
            self.below += 1;
        } else if x >= Self::edge(NBINS) {
            self.above += 1;
        } else {
            let k = ((x.log10() - f64::from(LOWEST_EXPONENT)) * f64::from(BINS_PER_DECADE)).floor();
            let mut k = (k.max(0.0) as usize).min(NBINS - 1);
            // The f64 log may land one bin off at an edge: settle by comparing with the edges.
            while k > 0 && x < Self::edge(k) {
                k -= 1;
            }
            while k + 1 < NBINS && x >= Self::edge(k + 1) {
                k += 1;
            }
            self.bins[k] += 1;
        }
    }

    /// An upper bound of the q-quantile (0 < q <= 1): the upper edge of the bin that holds it
    /// (0 when it falls on an exact zero, 10^LOWEST below the bins, the maximum above them).
    pub fn quantile_bound(&self, q: f64) -> Option<f64> {
        if self.count == 0 {
            return None;
        }
        let rank = ((q * self.count as f64).ceil() as u64).clamp(1, self.count);
        let mut seen = self.zeros;
        if seen >= rank {
            return Some(0.0);
        }
        seen += self.below;
        if seen >= rank {
            return Some(Self::edge(0).min(self.max));
        }
        for (k, n) in self.bins.iter().enumerate() {
            seen += n;
            if seen >= rank {
                return Some(Self::edge(k + 1).min(self.max));
            }
        }
        Some(self.max)
    }
}

/// Counts of an audit.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Bodies.
    pub bodies: u64,
    /// Contacts the engine reports.
    pub engine_contacts: u64,
    /// Broad-phase candidate pairs (boxes touch).
    pub candidate_pairs: u64,
    /// Candidate pairs of two fixed bodies not reported (not audited).
    pub skipped_fixed_pairs: u64,
    /// Pairs evaluated exactly.
    pub pairs_evaluated: u64,
    /// Exact overlaps.
    pub exact_overlaps: u64,
    /// Exactly touching pairs (zero volume).
    pub exact_touching: u64,
    /// Matched contacts.
    pub matched: u64,
    /// Missed contacts.
    pub missed: u64,
    /// Missed contacts above the floor (counted against the limit).
    pub missed_checked: u64,
    /// Ghost contacts.
    pub ghost: u64,
    /// Flipped normals (matched contacts).
    pub flipped_normals: u64,
    /// Matched contacts whose exact normal is a fallback (angle not checked).
    pub normal_undetermined: u64,
    /// Matched contacts at or below the floor (measured, not checked).
    pub below_floor: u64,
    /// Matched contacts whose force could not be checked (no force or no k_n).
    pub force_unchecked: u64,
}

/// The statistics of a group of reported contacts (all of them, or one value of a flag).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Group {
    /// Matched contacts.
    pub matched: u64,
    /// Ghost contacts.
    pub ghost: u64,
    /// Flipped normals.
    pub flipped_normals: u64,
    /// The distributions of [`QUANTITIES`] over its matched contacts.
    pub dists: [Distribution; 4],
    /// Per quantity, checked contacts above the limit.
    pub exceeding: [u64; 4],
}

/// The ranking key of [`Top`]: (primary, secondary, pair), larger first, then the smaller pair.
pub type RankKey = (f64, f64, (usize, usize));

/// The largest items by a key, at most `cap` of them, deterministic on ties.
#[derive(Clone, Debug)]
pub struct Top {
    cap: usize,
    /// (primary, secondary, pair) and the item, best first.
    pub items: Vec<(RankKey, Measured)>,
}

impl Top {
    fn new(cap: usize) -> Top {
        Top {
            cap,
            items: Vec::new(),
        }
    }

    fn better(
        a: &(f64, f64, (usize, usize)),
        b: &(f64, f64, (usize, usize)),
    ) -> std::cmp::Ordering {
        b.0.total_cmp(&a.0)
            .then(b.1.total_cmp(&a.1))
            .then(a.2.cmp(&b.2))
    }

    fn offer(&mut self, key: RankKey, m: &Measured) {
        if self.items.len() == self.cap
            && Self::better(&key, &self.items[self.cap - 1].0) != std::cmp::Ordering::Less
        {
            return;
        }
        let at = self
            .items
            .partition_point(|(k, _)| Self::better(k, &key) == std::cmp::Ordering::Less);
        self.items.insert(at, (key, m.clone()));
        self.items.truncate(self.cap);
    }
}

/// Up to this many contacts are listed per finding (missed, ghost, flipped) in the report.
pub const LISTED: usize = 100;
/// Contacts in the worst list (each written as a case file).
pub const WORST: usize = 20;
/// Groups of a `--by` flag; further values are pooled as `(other)`.
pub const MAX_GROUPS: usize = 16;

/// Everything the report needs, in bounded memory.
#[derive(Clone, Debug)]
pub struct Summary {
    /// Counts.
    pub counts: Counts,
    /// All reported contacts.
    pub all: Group,
    /// By the value of the `--by` flag.
    pub groups: BTreeMap<String, Group>,
    /// V / V_s of the missed contacts.
    pub missed_volume: Distribution,
    /// The worst contacts: by severity (largest error / limit; a missed or ghost contact counts
    /// as a relative volume error of 1), then V / V_s, then the pair.
    pub worst: Top,
    /// Missed contacts, largest V / V_s first.
    pub missed: Top,
    /// Ghost contacts, largest reported V / V_s first.
    pub ghost: Top,
    /// Flipped normals, largest angle first.
    pub flipped: Top,
}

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

/// The header row of `contacts.csv`.
pub const CSV_HEAD: &str = "kind,a,b,outcome,exact_volume,engine_volume,relative_volume,volume_rel,point_rel,normal_angle_deg,normal_force_rel,normal_status,checked,flags\n";

fn csv_cell(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn opt(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| format!("{v:e}"))
}

fn csv_row(state: &State, m: &Measured) -> String {
    let id = |i: usize| csv_cell(&id_text(&state.bodies[i].id));
    format!(
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
        m.kind.label(),
        id(m.pair.0),
        id(m.pair.1),
        m.outcome,
        opt(m.volume),
        opt(m.engine.as_ref().map(|c| c.volume)),
        value_text(m, 4, Some(m.relative_volume)),
        value_text(m, 0, m.errors[0]),
        value_text(m, 1, m.errors[1]),
        value_text(m, 2, m.errors[2]),
        value_text(m, 3, m.errors[3]),
        m.normal_status.unwrap_or(""),
        m.checked,
        csv_cell(
            m.engine
                .as_ref()
                .and_then(|c| c.flags.as_deref())
                .unwrap_or("")
        )
    )
}

fn fl(x: f64, p: u32) -> Float {
    Float::with_val(p, x)
}

fn rat(q: &Rational, p: u32) -> Float {
    Float::with_val(p, q)
}

/// The engine's normal from A to B and its normal force on B, as f64 (exact sign changes).
fn oriented(state: &State, c: &EngineContact) -> ([f64; 3], Option<EngineForce>) {
    let n = match state.header.normal_from {
        NormalFrom::AToB => c.normal,
        NormalFrom::BToA => c.normal.map(|x| -x),
    };
    let f = c.normal_force.map(|f| match (f, state.header.forces_on) {
        (EngineForce::Vector(v), ForcesOn::A) => EngineForce::Vector(v.map(|x| -x)),
        (other, _) => other,
    });
    (n, f)
}

/// The errors of a matched contact (module documentation) and whether its normal is flipped.
fn measure(
    state: &State,
    c: &EngineContact,
    o: &Overlap,
    vs: &Rational,
    k_n: Option<&Rational>,
    prec: Precision,
) -> ([Option<f64>; 4], Vec<(usize, String)>, bool) {
    let p = prec.bits().max(64);
    let mut beyond = Vec::new();
    let exact = |x: f64| Rational::from_f64(x).expect("finite engine value");
    // Volume.
    let ve = exact(c.volume);
    let volume_rel = rounded(
        &(Rational::from(&ve - &o.volume).abs() / &o.volume),
        0,
        &mut beyond,
    );
    // Point.
    let mut d2 = Rational::new();
    for k in 0..3 {
        let d = exact(c.point[k]) - &o.contact_point[k];
        d2 += Rational::from(&d * &d);
    }
    let pi = Float::with_val(p, Constant::Pi);
    let diameter = (rat(vs, p) * 6u32 / &pi).cbrt();
    let point_rel = rounded_float(&(rat(&d2, p).sqrt() / &diameter), 1, &mut beyond);
    // Normal.
    let (ne, force) = oriented(state, c);
    let ne: [Float; 3] = ne.map(|x| fl(x, p));
    let n = &o.normal;
    let cr = [
        Float::with_val(p, &ne[1] * &n[2]) - Float::with_val(p, &ne[2] * &n[1]),
        Float::with_val(p, &ne[2] * &n[0]) - Float::with_val(p, &ne[0] * &n[2]),
        Float::with_val(p, &ne[0] * &n[1]) - Float::with_val(p, &ne[1] * &n[0]),
    ];
    let cross = cr
        .iter()
        .fold(Float::with_val(p, 0), |s, x| s + Float::with_val(p, x * x))
        .sqrt();
    let dot = (0..3).fold(Float::with_val(p, 0), |s, k| {
        s + Float::with_val(p, &ne[k] * &n[k])
    });
    let flipped = dot.is_sign_negative() && !dot.is_zero();
    let angle = (cross.atan2(&dot) * 180u32 / &pi).to_f64();
    let angle = if o.normal_status == NormalStatus::Ok {
        Some(angle)
    } else {
        None
    };
    // Normal force.
    let force_rel = match (force, k_n) {
        (Some(f), Some(k)) => {
            let reference = Rational::from(k * &o.volume);
            Some(match f {
                EngineForce::Scalar(x) => rounded(
                    &(Rational::from(&exact(x) - &reference).abs() / &reference),
                    3,
                    &mut beyond,
                ),
                EngineForce::Vector(v) => {
                    let norm_e = ne
                        .iter()
                        .fold(Float::with_val(p, 0), |s, x| s + Float::with_val(p, x * x))
                        .sqrt();
                    let along = (0..3).fold(Float::with_val(p, 0), |s, k| {
                        s + Float::with_val(p, &ne[k] * v[k])
                    }) / norm_e;
                    let r = rat(&reference, p);
                    rounded_float(&((along - &r).abs() / r), 3, &mut beyond)
                }
            })
        }
        _ => None,
    };
    (
        [Some(volume_rel), Some(point_rel), angle, force_rel],
        beyond,
        flipped,
    )
}

/// `q` correctly rounded to f64; when that overflows, infinity, and the value's decimal with its
/// true exponent recorded as `beyond[k]`.
fn rounded(q: &Rational, k: usize, beyond: &mut Vec<(usize, String)>) -> f64 {
    let x = rational_to_f64(q);
    if x.is_infinite() {
        beyond.push((k, format!("{:.16e}", Float::with_val(53, q))));
    }
    x
}

/// As [`rounded`], for an MPFR value.
fn rounded_float(f: &Float, k: usize, beyond: &mut Vec<(usize, String)>) -> f64 {
    let x = f.to_f64();
    if x.is_infinite() {
        beyond.push((k, format!("{:.16e}", Float::with_val(53, f))));
    }
    x
}

/// Row text of value `k` of `m` ([`Measured::beyond_f64`]): its f64, or its decimal beyond
/// the f64 range.
pub fn value_text(m: &Measured, k: usize, x: Option<f64>) -> String {
    match m.beyond_f64.iter().find(|(i, _)| *i == k) {
        Some((_, t)) => t.clone(),
        None => opt(x),
    }
}

fn exceeds(x: f64, limit: Option<f64>) -> bool {
    limit.is_some_and(|l| x > l)
}

/// Error / limit (infinite for an error above a zero limit).
fn ratio(x: f64, limit: f64) -> f64 {
    if limit > 0.0 {
        x / limit
    } else if x > 0.0 {
        f64::INFINITY
    } else {
        0.0
    }
}

fn severity_of(m: &mut Measured, t: &Thresholds) {
    let as_volume_error = t.max[0].map_or(1.0, |l| ratio(1.0, l));
    match m.kind {
        Kind::Missed => {
            m.severity = if m.checked { as_volume_error } else { 0.0 };
            m.worst_quantity = "missed";
        }
        Kind::Ghost => {
            m.severity = as_volume_error;
            m.worst_quantity = "ghost";
        }
        Kind::Matched => {
            m.severity = 0.0;
            m.worst_quantity = "";
            if !m.checked {
                return;
            }
            for (k, q) in QUANTITIES.iter().enumerate() {
                if let (Some(x), Some(l)) = (m.errors[k], t.max[k]) {
                    let r = ratio(x, l);
                    if r > m.severity {
                        m.severity = r;
                        m.worst_quantity = q.0;
                    }
                }
            }
            if m.flipped && m.errors[2].is_none() {
                // A flip on a contact whose exact normal is a fallback: 180 degrees' worth.
                let r = t.max[2].map_or(1.0, |l| ratio(180.0, l));
                if r > m.severity {
                    m.severity = r;
                    m.worst_quantity = "normal_angle_deg";
                }
            }
        }
    }
}

fn group_key(flags: Option<&str>, key: &str) -> String {
    let v: Option<Value> = flags.and_then(|f| serde_json::from_str(f).ok());
    match v.as_ref().and_then(|v| v.get(key)) {
        None => "(absent)".into(),
        Some(Value::String(s)) => s.clone(),
        Some(other) => other.to_string(),
    }
}

impl Summary {
    fn new() -> Summary {
        Summary {
            counts: Counts::default(),
            all: Group::default(),
            groups: BTreeMap::new(),
            missed_volume: Distribution::default(),
            worst: Top::new(WORST),
            missed: Top::new(LISTED),
            ghost: Top::new(LISTED),
            flipped: Top::new(LISTED),
        }
    }

    fn record(&mut self, m: &Measured, t: &Thresholds, by: Option<&str>) {
        let c = &mut self.counts;
        match m.kind {
            Kind::Missed => {
                c.missed += 1;
                if m.checked {
                    c.missed_checked += 1;
                }
                self.missed_volume.add(m.relative_volume);
                self.missed.offer((m.relative_volume, 0.0, m.pair), m);
            }
            Kind::Ghost => {
                c.ghost += 1;
                self.ghost.offer((m.relative_volume, 0.0, m.pair), m);
            }
            Kind::Matched => {
                c.matched += 1;
                if m.flipped {
                    c.flipped_normals += 1;
                    self.flipped
                        .offer((m.errors[2].unwrap_or(180.0), m.relative_volume, m.pair), m);
                }
                if m.errors[2].is_none() {
                    c.normal_undetermined += 1;
                }
                if !m.checked {
                    c.below_floor += 1;
                }
                if m.errors[3].is_none() {
                    c.force_unchecked += 1;
                }
            }
        }
        if m.kind != Kind::Missed {
            let key = by.map(|k| {
                let g = group_key(m.engine.as_ref().and_then(|c| c.flags.as_deref()), k);
                if self.groups.contains_key(&g) || self.groups.len() < MAX_GROUPS {
                    g
                } else {
                    "(other)".into()
                }
            });
            let mut targets: Vec<&mut Group> = vec![&mut self.all];
            if let Some(k) = key {
                targets.push(self.groups.entry(k).or_default());
            }
            for g in targets {
                match m.kind {
                    Kind::Ghost => g.ghost += 1,
                    _ => {
                        g.matched += 1;
                        if m.flipped {
                            g.flipped_normals += 1;
                        }
                        for (k, x) in m.errors.iter().enumerate() {
                            if let Some(x) = x {
                                g.dists[k].add(*x);
                                if m.checked && exceeds(*x, t.max[k]) {
                                    g.exceeding[k] += 1;
                                }
                            }
                        }
                    }
                }
            }
        }
        if m.severity > 0.0 {
            self.worst.offer((m.severity, m.relative_volume, m.pair), m);
        }
    }

    /// The checks that fail: (check, limit, observed, contacts above the limit).
    pub fn exceeded(&self, t: &Thresholds) -> Vec<(&'static str, f64, f64, u64)> {
        let mut out = Vec::new();
        for (k, q) in QUANTITIES.iter().enumerate() {
            if let (Some(l), true) = (t.max[k], self.all.exceeding[k] > 0) {
                out.push((q.0, l, self.all.dists[k].max, self.all.exceeding[k]));
            }
        }
        let c = &self.counts;
        for (name, limit, n) in [
            ("missed", t.missed, c.missed_checked),
            ("ghost", t.ghost, c.ghost),
            ("flipped_normals", t.flipped_normals, c.flipped_normals),
        ] {
            if limit.is_some_and(|l| n > l) {
                out.push((name, limit.unwrap_or(0) as f64, n as f64, n));
            }
        }
        out
    }
}

/// One line for an exceeded check of [`Summary::exceeded`].
pub fn exceeded_text(check: &str, limit: f64, observed: f64, n: u64) -> String {
    if QUANTITIES.iter().any(|q| q.0 == check) {
        format!("`{check}`: {n} contacts above the limit {limit:e} (largest {observed:e})")
    } else {
        format!("`{check}`: {n} (at most {limit} allowed)")
    }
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
        let exact = contact(&ba.shape, &bb.shape, None, prec).map_err(|e| {
            AuditError::Internal(format!(
                "contact of bodies {} and {}: {e}",
                id_text(&ba.id),
                id_text(&bb.id)
            ))
        })?;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn histogram_bins_hold_their_values_and_quantiles_are_upper_bounds() {
        let mut d = Distribution::default();
        let xs = [0.0, 1e-20, 1e-6, 2.5e-6, 0.01, 0.5, 180.0, 1e4];
        for &x in &xs {
            d.add(x);
        }
        assert_eq!((d.count, d.zeros, d.below, d.above), (8, 1, 1, 1));
        assert_eq!((d.min, d.max), (0.0, 1e4));
        for &x in &xs[2..7] {
            let k = (0..d.bins.len())
                .find(|&k| Distribution::edge(k) <= x && x < Distribution::edge(k + 1))
                .unwrap();
            assert!(d.bins[k] >= 1, "{x} not in bin {k}");
        }
        let mut sorted = xs.to_vec();
        sorted.sort_by(f64::total_cmp);
        for q in [0.1, 0.5, 0.9, 1.0] {
            let exact = sorted[(q * 8.0_f64).ceil() as usize - 1];
            let bound = d.quantile_bound(q).unwrap();
            assert!(bound >= exact, "q {q}: {bound} < {exact}");
        }
        assert_eq!(Distribution::default().quantile_bound(0.5), None);
    }

    #[test]
    fn thresholds_files_are_checked() {
        let t = parse_thresholds(
            r#"{"format": "polyoracle-audit-thresholds/1", "volume_rel": 0.01, "ghost": null, "missed": 3}"#,
            "t",
        )
        .unwrap();
        assert_eq!(t.max[0], Some(0.01));
        assert_eq!(t.ghost, None);
        assert_eq!(t.missed, Some(3));
        assert_eq!(t.max[1], Thresholds::default().max[1]);
        for (bad, field) in [
            (r#"{"format": "x"}"#, "format"),
            (
                r#"{"format": "polyoracle-audit-thresholds/1", "volume_rel": -1}"#,
                "volume_rel",
            ),
            (
                r#"{"format": "polyoracle-audit-thresholds/1", "missed": 1.5}"#,
                "missed",
            ),
            (
                r#"{"format": "polyoracle-audit-thresholds/1", "angle": 1}"#,
                "angle",
            ),
        ] {
            assert_eq!(
                parse_thresholds(bad, "t").unwrap_err().field,
                field,
                "{bad}"
            );
        }
    }
}
