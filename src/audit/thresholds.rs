//! The verdict's limits: the thresholds file (`polyoracle-audit-thresholds/1`) and the severity
//! of a measured contact against them.

use super::measure::{Kind, Measured, QUANTITIES};
use crate::error::{InputError, Place};
use serde_json::Value;

/// The format tag of a thresholds file.
pub const THRESHOLDS_FORMAT: &str = "polyoracle-audit-thresholds/1";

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
pub fn parse_thresholds(text: &str, at: &str) -> Result<Thresholds, InputError> {
    let e = |field: &str, m: &str| InputError::new(Place::At(at.to_string()), field, m);
    let v: Value =
        crate::fs::parse_json(text).map_err(|x| e("(file)", &format!("malformed JSON: {x}")))?;
    let o = v
        .as_object()
        .ok_or_else(|| e("(file)", "expected an object"))?;
    if o.get("format").and_then(Value::as_str) != Some(THRESHOLDS_FORMAT) {
        return Err(e("format", &format!("expected \"{THRESHOLDS_FORMAT}\"")));
    }
    let mut t = Thresholds::default();
    let limit = |k: &str, x: &Value| -> Result<Option<f64>, InputError> {
        match x {
            Value::Null => Ok(None),
            Value::Number(n) => match n.to_string().parse::<f64>() {
                Ok(f) if f.is_finite() && f >= 0.0 => Ok(Some(f)),
                _ => Err(e(k, "expected a finite number >= 0 or null")),
            },
            _ => Err(e(k, "expected a finite number >= 0 or null")),
        }
    };
    let count = |k: &str, x: &Value| -> Result<Option<u64>, InputError> {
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

pub(super) fn exceeds(x: f64, limit: Option<f64>) -> bool {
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

pub(super) fn severity_of(m: &mut Measured, t: &Thresholds) {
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

#[cfg(test)]
mod tests {
    use super::*;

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
