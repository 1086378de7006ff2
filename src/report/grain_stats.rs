//! Statistics of a set of grains: volume, equivalent diameter, sieve size, face and vertex
//! counts, and the aspect ratios of the equivalent inertia ellipsoid.
//!
//! Per grain (exact first, then rounded once):
//! - `volume`: the exact volume, correctly rounded;
//! - `d_eq`: the diameter of the sphere of that volume, (6 V / pi)^(1/3), in f64;
//! - `sieve`: the exact sieve size ([`crate::geometry::sieve`]), correctly rounded;
//! - `faces`, `vertices`: counts of the exact hull (maximal faces, extreme vertices);
//! - `elongation` = b / a and `flatness` = c / b, a >= b >= c the semi-axes of the ellipsoid with
//!   the grain's volume-normalised principal moments: for principal moments I1 <= I2 <= I3 (unit
//!   density, certified correctly rounded) a^2 = 5 (I2 + I3 - I1) / (2 V), b^2 = 5 (I1 + I3 - I2)
//!   / (2 V), c^2 = 5 (I1 + I2 - I3) / (2 V), in f64 (Zingg's ratios of the equivalent ellipsoid).
//!
//! Summaries: count, mean, standard deviation (n - 1), minimum, 10 %, 50 %, 90 % quantiles
//! (nearest rank: the value at index ceil(p n) - 1 of the sorted values), maximum. A grain with a
//! quantity beyond the f64 range is left out of every summary and counted (`beyond_f64`); no
//! report holds an `inf` or `NaN` (a statistic beyond f64 is written "beyond f64", or null in
//! JSON).

use crate::exact::num::{parse_json_number, parse_rational_string};
use crate::exact::{Point, rational_to_f64};
use crate::geometry::ConvexPolyhedron;
use crate::geometry::mass::eigenvalues_rounded;
use crate::geometry::sieve::sieve_size;
use rug::Rational;
use serde_json::{Value, json};
use std::path::Path;

/// The statistics of one grain (module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct GrainStat {
    /// Volume.
    pub volume: f64,
    /// Equivalent-sphere diameter.
    pub d_eq: f64,
    /// Sieve size.
    pub sieve: f64,
    /// Number of faces.
    pub faces: usize,
    /// Number of vertices.
    pub vertices: usize,
    /// b / a of the equivalent ellipsoid.
    pub elongation: f64,
    /// c / b of the equivalent ellipsoid.
    pub flatness: f64,
}

/// (b / a, c / b) of the equivalent ellipsoid of `p` with exact volume `volume`, from its
/// rounded principal moments.
fn axis_ratios(p: &ConvexPolyhedron) -> (f64, f64) {
    let m = p.mass_properties();
    let v = rational_to_f64(&m.volume);
    let [i1, i2, i3] = eigenvalues_rounded(&m.inertia);
    let axis = |x: f64| (5.0 * x.max(0.0) / (2.0 * v)).sqrt();
    let (a, b, c) = (axis(i2 + i3 - i1), axis(i1 + i3 - i2), axis(i1 + i2 - i3));
    (b / a, c / b)
}

/// Grains whose volume is outside this range (m^3) get their axis ratios from an exact copy
/// scaled by a power of two to about unit volume: the ratios do not change with scale, but the
/// f64 moments (volume^(5/3)) would underflow or overflow.
const RATIO_VOLUME_RANGE: (f64, f64) = (1e-100, 1e100);

impl GrainStat {
    /// The statistics of `p`.
    pub fn of(p: &ConvexPolyhedron) -> GrainStat {
        let volume = p.mass_properties().volume;
        let v = rational_to_f64(&volume);
        let (elongation, flatness) = if (RATIO_VOLUME_RANGE.0..=RATIO_VOLUME_RANGE.1).contains(&v) {
            axis_ratios(p)
        } else {
            // 2^k with 2^(3k) V about 1 (exact, so the hull is the same up to the scale).
            let log2 =
                volume.numer().significant_bits() as i64 - volume.denom().significant_bits() as i64;
            let k = -(log2 / 3) as i32;
            let scale = Rational::from(1) << k;
            let pts: Vec<Point> = p
                .vertices()
                .iter()
                .map(|x| Point::from_rationals(&x.coords().clone().map(|c| c * &scale)))
                .collect();
            let scaled = ConvexPolyhedron::from_points(&pts).expect("a scaled hull is a hull");
            axis_ratios(&scaled)
        };
        GrainStat {
            volume: v,
            d_eq: (6.0 * v / std::f64::consts::PI).cbrt(),
            sieve: rational_to_f64(&sieve_size(p).size),
            faces: p.faces().len(),
            vertices: p.vertices().len(),
            elongation,
            flatness,
        }
    }

    /// Whether every quantity is a finite f64 in its report unit (`QUANTITIES`); a grain
    /// beyond the f64 range (a volume above 1e302 m^3, say) is left out of the summaries and
    /// counted instead.
    pub fn in_f64_range(&self) -> bool {
        QUANTITIES.iter().all(|q| (q.get)(self).is_finite())
    }
}

/// A quantity of [`GrainStat`]: name, unit, and the value in that unit (lengths in mm, volumes
/// in cm^3, as grain libraries are in metres).
pub struct Quantity {
    /// Key in JSON and tables.
    pub name: &'static str,
    /// Axis label.
    pub label: &'static str,
    /// Whether the values are counts (integer bins in plots).
    pub integer: bool,
    /// The value.
    pub get: fn(&GrainStat) -> f64,
}

/// The quantities reported, in order.
pub const QUANTITIES: [Quantity; 7] = [
    Quantity {
        name: "volume_cm3",
        label: "volume (cm^3)",
        integer: false,
        get: |s| s.volume * 1e6,
    },
    Quantity {
        name: "d_eq_mm",
        label: "equivalent-sphere diameter (mm)",
        integer: false,
        get: |s| s.d_eq * 1e3,
    },
    Quantity {
        name: "sieve_mm",
        label: "sieve size (mm)",
        integer: false,
        get: |s| s.sieve * 1e3,
    },
    Quantity {
        name: "faces",
        label: "faces",
        integer: true,
        get: |s| s.faces as f64,
    },
    Quantity {
        name: "vertices",
        label: "vertices",
        integer: true,
        get: |s| s.vertices as f64,
    },
    Quantity {
        name: "elongation",
        label: "elongation b/a",
        integer: false,
        get: |s| s.elongation,
    },
    Quantity {
        name: "flatness",
        label: "flatness c/b",
        integer: false,
        get: |s| s.flatness,
    },
];

/// Summary of one quantity over a set.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Count.
    pub n: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (0 for one value).
    pub sd: f64,
    /// Minimum, 10 %, 50 %, 90 % quantiles, maximum.
    pub quantiles: [f64; 5],
}

/// The summary of `values` (non-empty, finite). Mean and deviation are taken on the values
/// divided by the largest magnitude and scaled back, so no sum overflows; a deviation beyond
/// the f64 range (values near +-f64::MAX of both signs) is infinite and reported as such.
pub fn summary(values: &[f64]) -> Summary {
    let n = values.len();
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let big = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let scale = if big > 1e300 { big } else { 1.0 };
    let mean_s = v.iter().map(|x| x / scale).sum::<f64>() / n as f64;
    let mean = mean_s * scale;
    let sd = if n > 1 {
        let var = v.iter().map(|x| (x / scale - mean_s).powi(2)).sum::<f64>() / (n - 1) as f64;
        var.sqrt() * scale
    } else {
        0.0
    };
    let rank = |p: f64| v[((p * n as f64).ceil() as usize).clamp(1, n) - 1];
    Summary {
        n,
        mean,
        sd,
        quantiles: [v[0], rank(0.1), rank(0.5), rank(0.9), v[n - 1]],
    }
}

/// A named set of grain statistics.
pub struct GrainSet {
    /// Label (legend, table column).
    pub label: String,
    /// Per-grain statistics.
    pub stats: Vec<GrainStat>,
}

/// Markdown table: one row per quantity, for each set mean +- sd and [min, median, max].
pub fn markdown(sets: &[GrainSet]) -> String {
    let mut s = String::from("| quantity |");
    for set in sets {
        let out = set.stats.iter().filter(|g| !g.in_f64_range()).count();
        if out == 0 {
            s.push_str(&format!(" {} (n = {}) |", set.label, set.stats.len()));
        } else {
            s.push_str(&format!(
                " {} (n = {}; {out} beyond f64, left out) |",
                set.label,
                set.stats.len()
            ));
        }
    }
    s.push_str("\n|---|");
    s.push_str(&"---|".repeat(sets.len()));
    s.push('\n');
    for q in &QUANTITIES {
        s.push_str(&format!("| {} |", q.label));
        for set in sets {
            let v = in_range(set, q);
            if v.is_empty() {
                s.push_str(" - |");
                continue;
            }
            let m = summary(&v);
            s.push_str(&format!(
                " {} +- {} [{}, {}, {}] |",
                g4(m.mean),
                g4(m.sd),
                g4(m.quantiles[0]),
                g4(m.quantiles[2]),
                g4(m.quantiles[4])
            ));
        }
        s.push('\n');
    }
    s.push_str("\nmean +- standard deviation [minimum, median, maximum]\n");
    s
}

/// The values of `q` over the grains of `set` within the f64 range.
fn in_range(set: &GrainSet, q: &Quantity) -> Vec<f64> {
    set.stats
        .iter()
        .filter(|g| g.in_f64_range())
        .map(q.get)
        .collect()
}

/// Four significant digits ("beyond f64" for an infinite statistic).
fn g4(x: f64) -> String {
    if !x.is_finite() {
        return "beyond f64".into();
    }
    if x == 0.0 {
        return format!("{x}");
    }
    let digits = 3 - x.abs().log10().floor() as i32;
    if (0..=8).contains(&digits) {
        format!("{x:.*}", digits as usize)
    } else {
        format!("{x:.3e}")
    }
}

/// The statistics as JSON: per set, per quantity, the summary.
pub fn stats_json(sets: &[GrainSet]) -> Value {
    let sets: Vec<Value> = sets
        .iter()
        .map(|set| {
            let mut q = serde_json::Map::new();
            for quantity in &QUANTITIES {
                let v = in_range(set, quantity);
                if v.is_empty() {
                    continue;
                }
                let m = summary(&v);
                q.insert(
                    quantity.name.into(),
                    json!({"mean": m.mean, "sd": m.sd, "min": m.quantiles[0],
                           "p10": m.quantiles[1], "median": m.quantiles[2],
                           "p90": m.quantiles[3], "max": m.quantiles[4]}),
                );
            }
            let out = set.stats.iter().filter(|g| !g.in_f64_range()).count();
            json!({"label": set.label, "count": set.stats.len(), "beyond_f64": out, "quantities": q})
        })
        .collect();
    json!({"format": "polyoracle-grain-stats/1", "sets": sets})
}

/// Reads the grains of a grain library (`polyoracle-grains/1`: the exact vertices) or of a vertex
/// file (`polyoracle-grain-vertices/1`: `{"grains": [{"vertices": [[x, y, z], ...]}, ...]}`, any
/// exact numbers, e.g. another generator's f64 output) and returns their exact hulls. Errors name
/// the file, the grain and the field.
pub fn read_grains(path: &Path) -> Result<Vec<ConvexPolyhedron>, String> {
    let at = |m: String| format!("{}: {m}", path.display());
    let text = std::fs::read_to_string(path).map_err(|e| at(format!("cannot read: {e}")))?;
    let doc: Value = crate::fs::parse_json(&text).map_err(|e| at(format!("not JSON: {e}")))?;
    let format = doc["format"].as_str().unwrap_or("");
    let exact = match format {
        "polyoracle-grains/1" => true,
        "polyoracle-grain-vertices/1" => false,
        _ => {
            return Err(at(format!(
                "field format: \"{format}\" is neither polyoracle-grains/1 nor \
                 polyoracle-grain-vertices/1"
            )));
        }
    };
    let grains = doc["grains"]
        .as_array()
        .ok_or_else(|| at("field grains: expected an array".into()))?;
    let mut out = Vec::with_capacity(grains.len());
    for (i, g) in grains.iter().enumerate() {
        let field = if exact {
            "polyhedron.vertices"
        } else {
            "vertices"
        };
        let vs = if exact {
            &g["polyhedron"]["vertices"]
        } else {
            &g["vertices"]
        };
        let vs = vs
            .as_array()
            .ok_or_else(|| at(format!("grain {i}: field {field}: expected an array")))?;
        let mut pts = Vec::with_capacity(vs.len());
        for (j, v) in vs.iter().enumerate() {
            let c = if exact { &v["exact"] } else { v };
            let bad = || {
                at(format!(
                    "grain {i}: field {field}[{j}]: expected three numbers"
                ))
            };
            let c = c.as_array().filter(|c| c.len() == 3).ok_or_else(bad)?;
            let mut xyz: [Rational; 3] = Default::default();
            for k in 0..3 {
                xyz[k] = match &c[k] {
                    Value::String(s) => parse_rational_string(s),
                    Value::Number(n) => parse_json_number(&n.to_string()),
                    _ => return Err(bad()),
                }
                .map_err(|e| at(format!("grain {i}: field {field}[{j}][{k}]: {e}")))?;
            }
            pts.push(Point::from_rationals(&xyz));
        }
        let p = ConvexPolyhedron::from_points(&pts).map_err(|_| {
            at(format!(
                "grain {i}: field {field}: the hull is flat (no volume)"
            ))
        })?;
        out.push(p);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_uses_nearest_rank() {
        let m = summary(&[5.0, 1.0, 3.0, 2.0, 4.0, 6.0, 7.0, 8.0, 9.0, 10.0]);
        assert_eq!(m.n, 10);
        assert_eq!(m.mean, 5.5);
        assert_eq!(m.quantiles, [1.0, 1.0, 5.0, 9.0, 10.0]);
        assert!((m.sd - (55.0f64 / 6.0).sqrt()).abs() < 1e-12);
    }

    /// A 1 x 2 x 3 box: its equivalent ellipsoid has the box's axis ratios (the moments of a
    /// box and of an ellipsoid are both proportional to the squared half-sides).
    #[test]
    fn box_statistics() {
        let mut pts = Vec::new();
        for x in [0, 1] {
            for y in [0, 2] {
                for z in [0, 3] {
                    pts.push(Point::from_rationals(&[x, y, z].map(Rational::from)));
                }
            }
        }
        let s = GrainStat::of(&ConvexPolyhedron::from_points(&pts).unwrap());
        assert_eq!((s.volume, s.sieve, s.faces, s.vertices), (6.0, 2.0, 6, 8));
        assert!((s.elongation - 2.0 / 3.0).abs() < 1e-15, "{}", s.elongation);
        assert!((s.flatness - 0.5).abs() < 1e-15, "{}", s.flatness);
    }
}
