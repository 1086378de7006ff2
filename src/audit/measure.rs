//! The errors of one audited contact: its kind (matched, missed, ghost), the error measures
//! against the exact contact (module documentation of [`crate::audit`]), and its row of
//! `contacts.csv`.

use super::state::{EngineContact, EngineForce, ForcesOn, NormalFrom, State, id_text};
use crate::exact::{Precision, rational_to_f64};
use crate::geometry::contact::{NormalStatus, Overlap};
use rug::float::Constant;
use rug::{Float, Rational};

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
    /// Largest error / limit (see [`super::Summary::worst`]); 0 when nothing is exceeded or
    /// checked.
    pub severity: f64,
    /// The quantity giving the severity (`missed`, `ghost` for those kinds).
    pub worst_quantity: &'static str,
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

pub(super) fn csv_row(state: &State, m: &Measured) -> String {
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

/// The errors of a matched contact ([`crate::audit`]) and whether its normal is flipped.
pub(super) fn measure(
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
pub(super) fn rounded(q: &Rational, k: usize, beyond: &mut Vec<(usize, String)>) -> f64 {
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
