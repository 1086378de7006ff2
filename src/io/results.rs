//! Evaluating cases and writing result files (`polyoracle-results/1`, see `golden/README.md`).

use super::cases::{Case, Op};
use crate::exact::num::rational_string;
use crate::exact::{Plane, Point, Precision, rational_to_f64};
use crate::geometry::{ConvexPolyhedron, HalfspaceError, HullError};
use rug::Rational;
use serde_json::{Map, Number, Value, json};
use std::io::Write;
use std::path::Path;

/// The format tag of a result file.
pub const RESULTS_FORMAT: &str = "polyoracle-results/1";

/// A value could not be written as an f64 (its rounding overflows).
#[derive(Debug)]
struct Overflow;

fn f64_value(q: &Rational) -> Result<Value, Overflow> {
    f64_json(rational_to_f64(q))
}

fn f64_json(x: f64) -> Result<Value, Overflow> {
    let x = if x == 0.0 { 0.0 } else { x };
    Number::from_f64(x).map(Value::Number).ok_or(Overflow)
}

fn exact_and_f64(q: &Rational) -> Result<Value, Overflow> {
    Ok(json!({"exact": rational_string(q), "f64": f64_value(q)?}))
}

fn triple(qs: &[Rational; 3]) -> Result<Value, Overflow> {
    let exact: Vec<Value> = qs
        .iter()
        .map(|q| Value::String(rational_string(q)))
        .collect();
    let f: Result<Vec<Value>, Overflow> = qs.iter().map(f64_value).collect();
    Ok(json!({"exact": exact, "f64": f?}))
}

fn plane_strings(p: &Plane) -> Value {
    Value::Array(
        p.coefficients()
            .iter()
            .map(|c| Value::String(c.to_string()))
            .collect(),
    )
}

fn vertex(p: &Point) -> Result<Value, Overflow> {
    triple(&p.coords())
}

/// The polyhedron block of `p`: vertices, faces, volume, centroid, inertia, principal.
fn block(p: &ConvexPolyhedron, prec: Precision) -> Result<Value, Overflow> {
    let vertices: Result<Vec<Value>, Overflow> = p.vertices().iter().map(vertex).collect();
    let faces: Vec<Value> = p
        .faces()
        .iter()
        .map(|f| json!({"plane": plane_strings(&f.plane), "loop": f.corners}))
        .collect();
    let m = p.mass_properties();
    let mut inertia_exact = Vec::new();
    let mut inertia_f64 = Vec::new();
    for row in &m.inertia {
        inertia_exact.push(Value::Array(
            row.iter()
                .map(|q| Value::String(rational_string(q)))
                .collect(),
        ));
        inertia_f64.push(Value::Array(
            row.iter().map(f64_value).collect::<Result<_, _>>()?,
        ));
    }
    let pr = m.principal(prec);
    let moments: Vec<Value> = pr
        .moments
        .iter()
        .map(|&x| f64_json(x))
        .collect::<Result<_, _>>()?;
    let axes: Vec<Value> = pr
        .axes
        .iter()
        .map(|a| {
            a.iter()
                .map(|&x| f64_json(x))
                .collect::<Result<Vec<_>, _>>()
                .map(Value::Array)
        })
        .collect::<Result<_, _>>()?;
    Ok(json!({
        "vertices": vertices?,
        "faces": faces,
        "volume": exact_and_f64(&m.volume)?,
        "centroid": triple(&m.centroid)?,
        "inertia": {"exact": inertia_exact, "f64": inertia_f64},
        "principal": {"precision_bits": prec.bits(), "moments": moments, "axes": axes},
    }))
}

fn points(qs: &[[Rational; 3]]) -> Vec<Point> {
    qs.iter().map(Point::from_rationals).collect()
}

/// The polyhedra a case produces, each under its result key (`polyhedron`, or `below` and
/// `above`; `None` for an empty piece), or the non-`ok` status.
pub fn compute(case: &Case) -> Result<Vec<(&'static str, Option<ConvexPolyhedron>)>, &'static str> {
    match &case.op {
        Op::Hull { points: pts } | Op::Mass { vertices: pts } => {
            match ConvexPolyhedron::from_points(&points(pts)) {
                Ok(p) => Ok(vec![("polyhedron", Some(p))]),
                Err(HullError::Degenerate) => Err("degenerate"),
            }
        }
        Op::Halfspaces { planes } => match ConvexPolyhedron::from_halfspaces(planes) {
            Ok(p) => Ok(vec![("polyhedron", Some(p))]),
            Err(HalfspaceError::Empty) => Err("empty"),
            Err(HalfspaceError::Unbounded) => Err("unbounded"),
            Err(HalfspaceError::Flat) => Err("degenerate"),
        },
        Op::Clip { vertices, plane } => match ConvexPolyhedron::from_points(&points(vertices)) {
            Ok(p) => {
                let plane = Plane::from_rationals(plane).expect("parser rejects a zero normal");
                let (below, above) = p.clip(&plane);
                Ok(vec![("below", below), ("above", above)])
            }
            Err(HullError::Degenerate) => Err("degenerate"),
        },
    }
}

/// The result of one case as a JSON object (keys in the documented order).
pub fn evaluate(case: &Case, prec: Precision) -> Value {
    let mut out = Map::new();
    out.insert("id".into(), Value::String(case.id.clone()));
    out.insert("op".into(), Value::String(case.op.name().into()));
    let status = |out: &mut Map<String, Value>, s: &str| {
        out.insert("status".into(), Value::String(s.into()));
    };
    let produced = compute(case);
    match produced {
        Err(s) => status(&mut out, s),
        Ok(pieces) => {
            let mut blocks = Vec::new();
            for (key, piece) in pieces {
                let b = match piece {
                    None => Ok(Value::Null),
                    Some(p) => block(&p, prec),
                };
                match b {
                    Ok(b) => blocks.push((key, b)),
                    Err(Overflow) => {
                        status(&mut out, "error");
                        out.insert(
                            "error".into(),
                            Value::String(
                                "a value's f64 rounding overflows (beyond f64::MAX)".into(),
                            ),
                        );
                        return Value::Object(out);
                    }
                }
            }
            status(&mut out, "ok");
            for (k, b) in blocks {
                out.insert(k.into(), b);
            }
        }
    }
    Value::Object(out)
}

/// The text of a result file: one result per line (diff-friendly), then a final newline.
pub fn results_text(results: &[Value]) -> String {
    let mut s = format!("{{\"format\": \"{RESULTS_FORMAT}\", \"results\": [\n");
    for (i, r) in results.iter().enumerate() {
        s.push_str(&serde_json::to_string(r).expect("JSON values serialise"));
        s.push_str(if i + 1 < results.len() { ",\n" } else { "\n" });
    }
    s.push_str("]}\n");
    s
}

/// Writes `text` to `path` atomically: a temporary file in the same directory, then a rename, so
/// a reader never sees a half-written file and an old file is replaced only by a complete one.
pub fn write_atomically(path: &Path, text: &str) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
