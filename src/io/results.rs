//! Evaluating cases and writing result files (`polyoracle-results/1`, see `golden/README.md`).

use super::cases::{Case, Op};
use crate::error::{InputError, Place};
use crate::exact::num::{rational_json, rational_string};
use crate::exact::{Plane, Point, Precision, rational_to_f64};
use crate::geometry::contact::{
    Contact, ContactOutcome, FaceOrigin, SeparatingPlane, TouchKind, covariance_rounded,
};
use crate::geometry::grain::{Grain, grain};
use crate::geometry::split::{Criterion, Decision, Reported, SplitAnalysis, split};
use crate::geometry::voronoi::{VoronoiError, voronoi_cell};
use crate::geometry::{ContactError, Intersection, contact};
use crate::geometry::{ConvexPolyhedron, HalfspaceError, HullError};
use rug::Float;
use rug::Rational;
use serde_json::{Map, Number, Value, json};

/// The format tag of a result file.
pub const RESULTS_FORMAT: &str = "polyoracle-results/1";

/// A value could not be written as an f64 (its rounding overflows).
#[derive(Debug)]
pub struct Overflow;

fn f64_value(q: &Rational) -> Result<Value, Overflow> {
    f64_json(rational_to_f64(q))
}

fn f64_json(x: f64) -> Result<Value, Overflow> {
    let x = if x == 0.0 { 0.0 } else { x };
    Number::from_f64(x).map(Value::Number).ok_or(Overflow)
}

/// f64 values as a JSON array.
fn f64s(xs: &[f64]) -> Result<Value, Overflow> {
    Ok(Value::Array(
        xs.iter().map(|&x| f64_json(x)).collect::<Result<_, _>>()?,
    ))
}

/// Rows of three f64 values (a matrix, axes) as a JSON array of arrays.
fn f64_rows(rows: &[[f64; 3]]) -> Result<Value, Overflow> {
    Ok(Value::Array(
        rows.iter().map(|r| f64s(r)).collect::<Result<_, _>>()?,
    ))
}

fn exact_and_f64(q: &Rational) -> Result<Value, Overflow> {
    Ok(json!({"exact": rational_string(q), "f64": f64_value(q)?}))
}

fn triple(qs: &[Rational; 3]) -> Result<Value, Overflow> {
    let exact: Vec<Value> = qs.iter().map(rational_json).collect();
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

/// The faces of `p` as JSON, with their origin labels when given.
fn faces_json(p: &ConvexPolyhedron, origins: Option<&[FaceOrigin]>) -> Vec<Value> {
    p.faces()
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let mut o = json!({"plane": plane_strings(&f.plane), "loop": f.corners});
            if let Some(origins) = origins {
                o["origin"] = Value::String(origins[i].label().into());
            }
            o
        })
        .collect()
}

/// The polyhedron block of `p`: vertices, faces, volume, centroid, inertia, principal.
pub fn block(p: &ConvexPolyhedron, prec: Precision) -> Result<Value, Overflow> {
    let vertices: Result<Vec<Value>, Overflow> = p.vertices().iter().map(vertex).collect();
    let faces = faces_json(p, None);
    let m = p.mass_properties();
    let mut inertia_exact = Vec::new();
    let mut inertia_f64 = Vec::new();
    for row in &m.inertia {
        inertia_exact.push(Value::Array(row.iter().map(rational_json).collect()));
        inertia_f64.push(Value::Array(
            row.iter().map(f64_value).collect::<Result<_, _>>()?,
        ));
    }
    let pr = m.principal(prec);
    let moments = f64s(&pr.moments)?;
    let axes = f64_rows(&pr.axes)?;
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

/// A case without polyhedra: its status, and for `error` the message.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NotOk {
    /// `degenerate`, `empty`, `unbounded` or `error`.
    pub status: &'static str,
    /// The `error` message.
    pub message: Option<String>,
}

impl From<&'static str> for NotOk {
    fn from(status: &'static str) -> Self {
        NotOk {
            status,
            message: None,
        }
    }
}

/// The result keys of the pieces of a `split` (their order in `pieces`; `tau_max` has the
/// first two).
pub const SPLIT_PIECE_KEYS: [&str; 4] = ["pieces[0]", "pieces[1]", "pieces[2]", "pieces[3]"];

/// The polyhedra a case produces, each under its result key (`polyhedron`; `below` and `above`;
/// `intersection` for a contact; `SPLIT_PIECE_KEYS` for a split that splits, at the default
/// precision), `None` for an empty piece, or why there are none.
pub fn compute(case: &Case) -> Result<Vec<(&'static str, Option<ConvexPolyhedron>)>, NotOk> {
    match &case.op {
        Op::Hull { points: pts } | Op::Mass { vertices: pts } => {
            Ok(vec![("polyhedron", Some(hull(pts)?))])
        }
        Op::Halfspaces { planes } => match ConvexPolyhedron::from_halfspaces(planes) {
            Ok(p) => Ok(vec![("polyhedron", Some(p))]),
            Err(HalfspaceError::Empty) => Err("empty".into()),
            Err(HalfspaceError::Unbounded) => Err("unbounded".into()),
            Err(HalfspaceError::Flat) => Err("degenerate".into()),
        },
        Op::Clip { vertices, plane } => {
            let p = hull(vertices)?;
            let plane = Plane::from_rationals(plane).expect("parser rejects a zero normal");
            let (below, above) = p.clip(&plane);
            Ok(vec![("below", below), ("above", above)])
        }
        Op::VoronoiCell {
            nuclei,
            index,
            lo,
            hi,
        } => match voronoi_cell(&points(nuclei), *index, lo, hi) {
            Ok(p) => Ok(vec![("polyhedron", Some(p))]),
            Err(VoronoiError::Empty) => Err("empty".into()),
            Err(VoronoiError::Flat) => Err("degenerate".into()),
            Err(e @ VoronoiError::Coincident { .. }) => Err(NotOk {
                status: "error",
                message: Some(e.to_string()),
            }),
        },
        Op::Grain { seed, params } => match grain(*seed, params) {
            Ok(g) => Ok(vec![("polyhedron", Some(g.polyhedron))]),
            Err(e) => Err(NotOk {
                status: "error",
                message: Some(e.to_string()),
            }),
        },
        Op::Split {
            vertices,
            contacts,
            splitting,
        } => {
            let g = hull(vertices)?;
            match split(&g, contacts, splitting, Precision::default()) {
                Ok(a) => Ok(a
                    .pieces
                    .map(|p| SPLIT_PIECE_KEYS.into_iter().zip(p).collect())
                    .unwrap_or_default()),
                Err(_) => Err(NotOk {
                    status: "error",
                    message: Some(OUT_OF_RANGE.into()),
                }),
            }
        }
        Op::Contact { a, b, .. } => match hull(a)?.intersection(&hull(b)?) {
            Intersection::Solid(p) => Ok(vec![("intersection", Some(p))]),
            _ => Ok(vec![("intersection", None)]),
        },
    }
}

/// The `generator` object of a grain result: how the grain was made (golden/README.md).
pub fn grain_generator_json(g: &Grain) -> Value {
    let exact = |q: &Rational| json!({"exact": rational_string(q), "f64": rational_to_f64(q)});
    json!({
        "nuclei": g.nuclei,
        "quaternion": g.quaternion,
        "target_sieve_size": g.target.as_ref().map(exact),
        "size_factor": exact(&g.size_factor),
        "offset": g.offset,
        "sieve": {
            "size": exact(&g.sieve.size),
            "frame": g.sieve.frame,
            "widths": g.sieve.widths.iter().map(exact).collect::<Vec<_>>(),
        },
    })
}

fn hull(pts: &[[Rational; 3]]) -> Result<ConvexPolyhedron, NotOk> {
    ConvexPolyhedron::from_points(&points(pts)).map_err(|HullError::Degenerate| "degenerate".into())
}

fn status_only(case: &Case, status: &str) -> Map<String, Value> {
    let mut out = Map::new();
    out.insert("id".into(), Value::String(case.id.clone()));
    out.insert("op".into(), Value::String(case.op.name().into()));
    out.insert("status".into(), Value::String(status.into()));
    out
}

const OUT_OF_RANGE: &str = "a value's f64 rounding overflows (beyond f64::MAX)";

fn overflow_result(case: &Case) -> Value {
    let mut out = status_only(case, "error");
    out.insert("error".into(), Value::String(OUT_OF_RANGE.into()));
    Value::Object(out)
}

/// The result of one case as a JSON object (keys in the documented order). `Err` for an input
/// that is only found invalid once evaluated (a contact hint naming no candidate).
pub fn evaluate(case: &Case, prec: Precision) -> Result<Value, InputError> {
    if let Op::Contact { a, b, k_n, hint } = &case.op {
        let (a, b) = match (hull(a), hull(b)) {
            (Ok(a), Ok(b)) => (a, b),
            _ => return Ok(Value::Object(status_only(case, "degenerate"))),
        };
        let c = contact(&a, &b, hint.clone(), prec).map_err(|e| {
            let field = match e {
                ContactError::InvalidHint(_) => "hint",
                ContactError::Internal(_) => "(computation)",
            };
            InputError::new(Place::Case(case.id.clone()), field, e.to_string())
        })?;
        return Ok(contact_json(case, &c, k_n.as_ref(), prec)
            .unwrap_or_else(|Overflow| overflow_result(case)));
    }
    if let Op::Split {
        vertices,
        contacts,
        splitting,
    } = &case.op
    {
        let g = match hull(vertices) {
            Ok(g) => g,
            Err(_) => return Ok(Value::Object(status_only(case, "degenerate"))),
        };
        return Ok(match split(&g, contacts, splitting, prec) {
            Ok(a) => split_json(case, &a, splitting.criterion, prec)
                .unwrap_or_else(|Overflow| overflow_result(case)),
            Err(_) => overflow_result(case),
        });
    }
    if let Op::Grain { seed, params } = &case.op {
        // The grain, and how it was made.
        return Ok(match grain(*seed, params) {
            Ok(g) => {
                let mut out = status_only(case, "ok");
                match block(&g.polyhedron, prec) {
                    Ok(b) => out.insert("polyhedron".into(), b),
                    Err(Overflow) => return Ok(overflow_result(case)),
                };
                let generator = grain_generator_json(&g);
                out.insert("generator".into(), generator);
                Value::Object(out)
            }
            Err(e) => {
                let mut out = status_only(case, "error");
                out.insert("error".into(), Value::String(e.to_string()));
                Value::Object(out)
            }
        });
    }
    let pieces = match compute(case) {
        Ok(pieces) => pieces,
        Err(NotOk { status, message }) => {
            let mut out = status_only(case, status);
            if let Some(m) = message {
                out.insert("error".into(), Value::String(m));
            }
            return Ok(Value::Object(out));
        }
    };
    let mut out = status_only(case, "ok");
    for (key, piece) in pieces {
        let b = match piece {
            None => Value::Null,
            Some(p) => match block(&p, prec) {
                Ok(b) => b,
                Err(Overflow) => return Ok(overflow_result(case)),
            },
        };
        out.insert(key.into(), b);
    }
    Ok(Value::Object(out))
}

fn candidate_json(sp: &SeparatingPlane) -> Value {
    let mut o = sp.candidate.to_json();
    o["plane"] = plane_strings(&sp.plane);
    o
}

fn float_f64s(xs: &[Float]) -> Result<Value, Overflow> {
    Ok(Value::Array(
        xs.iter()
            .map(|x| f64_json(x.to_f64()))
            .collect::<Result<_, _>>()?,
    ))
}

fn contact_json(
    case: &Case,
    c: &Contact,
    k_n: Option<&Rational>,
    prec: Precision,
) -> Result<Value, Overflow> {
    let tested = json!(c.candidates_tested);
    let out = match &c.outcome {
        ContactOutcome::Separated(sp) => {
            let mut out = status_only(case, "separated");
            out.insert("separating_plane".into(), candidate_json(sp));
            out.insert("candidates_tested".into(), tested);
            out
        }
        ContactOutcome::Touching {
            plane,
            kind,
            points,
        } => {
            let mut out = status_only(case, "touching");
            out.insert("separating_plane".into(), candidate_json(plane));
            let kind = match kind {
                TouchKind::Vertex => "vertex",
                TouchKind::Edge => "edge",
                TouchKind::Face => "face",
            };
            let pts: Vec<Value> = points.iter().map(vertex).collect::<Result<_, _>>()?;
            out.insert("touching".into(), json!({"kind": kind, "points": pts}));
            out.insert("candidates_tested".into(), tested);
            out
        }
        ContactOutcome::Overlap(o) => {
            let mut out = status_only(case, "overlap");
            out.insert("candidates_tested".into(), tested);
            let p = &o.intersection;
            let vertices: Vec<Value> = p.vertices().iter().map(vertex).collect::<Result<_, _>>()?;
            out.insert(
                "intersection".into(),
                json!({
                    "vertices": vertices,
                    "faces": faces_json(p, Some(&o.origins)),
                    "volume": exact_and_f64(&o.volume)?,
                    "centroid": triple(&o.contact_point)?,
                }),
            );
            out.insert("contact_point".into(), triple(&o.contact_point)?);
            let segments: Vec<Value> = o.shell_curve.iter().map(|&(i, j)| json!([i, j])).collect();
            let l2: Vec<Value> = o.length_squared.iter().map(rational_json).collect();
            out.insert(
                "shell_curve".into(),
                json!({"segments": segments, "length_squared": l2}),
            );
            // Correctly rounded where certified (always, in the golden data), else the rounded
            // midpoint of the working-precision enclosure.
            let (cov, correctly_rounded) = match covariance_rounded(o, prec) {
                Some(m) => (f64_rows(&m)?, true),
                None => (
                    Value::Array(
                        o.covariance
                            .iter()
                            .map(|row| float_f64s(row))
                            .collect::<Result<_, _>>()?,
                    ),
                    false,
                ),
            };
            out.insert(
                "covariance".into(),
                json!({"precision_bits": prec.bits(), "f64": cov,
                       "correctly_rounded": correctly_rounded}),
            );
            out.insert(
                "normal".into(),
                json!({"status": o.normal_status.label(), "precision_bits": prec.bits(),
                       "f64": f64s(&o.normal_f64)?}),
            );
            if let Some(k) = k_n {
                let kv = Rational::from(k * &o.volume);
                let f: Vec<Float> = o
                    .normal
                    .iter()
                    .map(|n| Float::with_val(prec.bits(), n * &kv))
                    .collect();
                out.insert(
                    "normal_force".into(),
                    json!({"precision_bits": prec.bits(), "f64": float_f64s(&f)?}),
                );
            }
            out
        }
    };
    Ok(Value::Object(out))
}

fn reported_json(r: &Reported) -> Result<Value, Overflow> {
    Ok(json!({
        "exact": r.exact.as_ref().map(rational_string),
        "f64": f64_json(r.f64)?,
        "correctly_rounded": r.correctly_rounded,
    }))
}

fn matrix_json(m: &[[Rational; 3]; 3]) -> Result<Value, Overflow> {
    let exact: Vec<Value> = m
        .iter()
        .map(|row| row.iter().map(rational_json).collect())
        .collect();
    let f: Vec<Value> = m
        .iter()
        .map(|row| row.iter().map(f64_value).collect::<Result<_, _>>())
        .collect::<Result<_, _>>()?;
    Ok(json!({"exact": exact, "f64": f}))
}

fn split_json(
    case: &Case,
    a: &SplitAnalysis,
    criterion: Criterion,
    prec: Precision,
) -> Result<Value, Overflow> {
    let status = if a.decision == Decision::Undecided {
        "undecided"
    } else {
        "ok"
    };
    let mut out = status_only(case, status);
    out.insert(
        "grain".into(),
        json!({"volume": exact_and_f64(&a.volume)?, "centroid": triple(&a.centroid)?}),
    );
    out.insert("stress".into(), matrix_json(&a.stress)?);
    let values = f64s(&a.principal.values)?;
    let directions = f64_rows(&a.principal.directions)?;
    out.insert(
        "principal".into(),
        json!({"values": values, "directions": directions,
               "repeated": a.principal.repeated.label(), "precision_bits": prec.bits()}),
    );
    out.insert("sigma_e".into(), reported_json(&a.sigma_e)?);
    out.insert(
        "f_t".into(),
        match &a.f_t {
            Some(f) => reported_json(f)?,
            None => Value::Null,
        },
    );
    if criterion == Criterion::TauMax {
        if let Some(n) = &a.normal {
            out.insert("sigma_n".into(), reported_json(&n.sigma_n)?);
            out.insert("f_n".into(), reported_json(&n.f_n)?);
        }
        out.insert(
            "mode".into(),
            a.mode
                .map_or(Value::Null, |m| Value::String(m.label().into())),
        );
    }
    out.insert(
        "split".into(),
        match a.decision {
            Decision::Split => Value::Bool(true),
            Decision::Intact => Value::Bool(false),
            Decision::Undecided => Value::Null,
        },
    );
    out.insert("gap".into(), exact_and_f64(&a.gap)?);
    out.insert(
        "planes".into(),
        Value::Array(a.cuts.iter().map(|c| plane_strings(&c.plane)).collect()),
    );
    out.insert(
        "cut_planes".into(),
        Value::Array(
            a.cuts
                .iter()
                .map(|c| Value::Array(vec![plane_strings(&c.below), plane_strings(&c.above)]))
                .collect(),
        ),
    );
    if let Some(pieces) = &a.pieces {
        let blocks: Vec<Value> = pieces
            .iter()
            .map(|p| match p {
                None => Ok(Value::Null),
                Some(p) => block(p, prec),
            })
            .collect::<Result<_, _>>()?;
        out.insert("pieces".into(), Value::Array(blocks));
    }
    Ok(Value::Object(out))
}

/// Evaluates every case in order; the first input error found stops it.
pub fn evaluate_all(cases: &[Case], prec: Precision) -> Result<Vec<Value>, InputError> {
    cases.iter().map(|c| evaluate(c, prec)).collect()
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
