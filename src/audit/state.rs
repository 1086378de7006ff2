//! Reading another engine's state, `polyoracle-state/1` (golden/README.md, "Engine states";
//! JSON Schema `golden/schema/state-1.schema.json`), and writing one from our own engine.
//!
//! The file is one JSON document, read as a stream: the header keys and the bodies are held in
//! memory (the bodies are needed for every pair), each contact is turned into a compact record
//! ([`EngineContact`], about 170 bytes plus the text of its `flags`) as soon as it is parsed, so
//! the JSON of the contacts is never held whole. `bodies` must therefore come before `contacts`.
//!
//! Exact: body geometry. World vertices are used at their exact values (a JSON number is its
//! nearest f64, a `"p/q"` string the rational); a body given by local vertices, position and
//! quaternion q is placed by the exact rigid motion x -> R(q)/|q|^2 x + position
//! ([`crate::exact::Rotation`]), exactly orthogonal for any non-zero q (a non-unit q is
//! normalised exactly, not in f64). The engine's numbers (volume, point, normal, forces) are
//! f64 measurements and are read as the f64 nearest to the text.
//!
//! Every problem is a [`StateError`] naming the body or contact and the field.

use crate::dem::body::{Body, Motion};
use crate::dem::law::pair_props;
use crate::dem::scene::{Scene, StepError};
use crate::exact::num::{over_common_denominator, parse_json_number, parse_rational_string};
use crate::exact::{Point, Rotation, rational_string, rational_to_f64};
use crate::fs::StrictValue;
use crate::geometry::ConvexPolyhedron;
use crate::geometry::broad_phase::Aabb;
use rug::Rational;
use serde::de::{self, DeserializeSeed, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Value, json};
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

/// The format tag of a state file.
pub const STATE_FORMAT: &str = "polyoracle-state/1";

/// A problem in a state file: where (`body 7`, `contact #12`, `header`), which field, what.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StateError {
    /// The body (by id), the contact (by position, 0-based, and its pair) or `header`.
    pub at: String,
    /// The field path, e.g. `vertices[3][1]`.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Display for StateError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: field {}: {}", self.at, self.field, self.message)
    }
}

impl std::error::Error for StateError {}

fn err(at: &str, field: &str, message: impl Into<String>) -> StateError {
    StateError {
        at: at.to_string(),
        field: field.to_string(),
        message: message.into(),
    }
}

/// The engine's normal convention for a contact `pair: [a, b]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormalFrom {
    /// The normal points from a towards b (YADE, polyoracle).
    AToB,
    /// The normal points from b towards a.
    BToA,
}

/// Which body a contact's force vectors act on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ForcesOn {
    /// On b (YADE's `normalForce` and `shearForce` act on `id2`; polyoracle's on B).
    B,
    /// On a.
    A,
}

/// How a pair's k_n is made from the two bodies' k_n.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KnRule {
    /// Springs in series, k_1 k_2 / (k_1 + k_2) (YADE's Ip2 and polyoracle), exact.
    Series,
    /// The smaller of the two.
    Min,
}

/// The header of a state: who wrote it and its conventions.
#[derive(Clone, Debug)]
pub struct Header {
    /// `engine` as given (e.g. `{"name": "yade", "version": "2023.02a"}`), or null.
    pub engine: Value,
    /// `step` as given, or null.
    pub step: Value,
    /// `time` as given, or null.
    pub time: Value,
    /// `units` as given, or null (not interpreted: every audited error is relative).
    pub units: Value,
    /// Normal convention.
    pub normal_from: NormalFrom,
    /// Force convention.
    pub forces_on: ForcesOn,
    /// Pair k_n for every pair (N/m^3 in SI), if given.
    pub k_n: Option<Rational>,
    /// Combination rule of body k_n.
    pub k_n_rule: KnRule,
}

/// A body: its exact world shape and what the audit needs of it.
#[derive(Clone, Debug)]
pub struct StateBody {
    /// The id as written (a string or an integer).
    pub id: Value,
    /// Its `name`, if the file gives one (polyoracle writes the body's name; a piece of a crushed
    /// grain is named after its parent: `PARENT.K`).
    pub name: Option<String>,
    /// The exact world shape.
    pub shape: ConvexPolyhedron,
    /// Its exact volume.
    pub volume: Rational,
    /// Its outward-rounded box.
    pub aabb: Aabb,
    /// Its k_n (from `k_n` or its material), exact value of the f64.
    pub k_n: Option<Rational>,
    /// `fixed`: pairs of two fixed bodies are not audited unless the engine reports them.
    pub fixed: bool,
}

/// An engine's normal force: a magnitude (positive pushes the bodies apart) or a vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EngineForce {
    /// |F_n| as the engine reports it.
    Scalar(f64),
    /// The force vector (on the body of `forces_on`).
    Vector([f64; 3]),
}

/// One contact the engine reports, compact (about 170 bytes plus its flags' text).
#[derive(Clone, Debug, PartialEq)]
pub struct EngineContact {
    /// Position in the file's `contacts` array (0-based).
    pub ordinal: usize,
    /// Body indices (file order of `bodies`) as the pair is written: `[a, b]`.
    pub a: usize,
    /// Second body.
    pub b: usize,
    /// The engine's intersection volume.
    pub volume: f64,
    /// The engine's contact point.
    pub point: [f64; 3],
    /// The engine's normal, in its own convention (as written).
    pub normal: [f64; 3],
    /// The engine's normal force, as written.
    pub normal_force: Option<EngineForce>,
    /// The engine's shear force, as written.
    pub shear_force: Option<[f64; 3]>,
    /// The pair's k_n, if the contact gives it.
    pub k_n: Option<f64>,
    /// `flags`, compact JSON text.
    pub flags: Option<Box<str>>,
}

impl EngineContact {
    /// (smaller index, larger index).
    pub fn key(&self) -> (usize, usize) {
        (self.a.min(self.b), self.a.max(self.b))
    }
}

/// A whole state: header, bodies, and the contacts sorted by [`EngineContact::key`].
#[derive(Clone, Debug)]
pub struct State {
    /// Header.
    pub header: Header,
    /// Bodies in file order.
    pub bodies: Vec<StateBody>,
    /// Contacts, sorted by body pair (no pair twice).
    pub contacts: Vec<EngineContact>,
}

/// The text of a body id for messages: strings bare, integers as digits.
pub fn id_text(id: &Value) -> String {
    match id {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

// ------------------------------------------------------------------------------------------
// numbers

fn exact_number(v: &Value, at: &str, field: &str) -> Result<Rational, StateError> {
    let r = match v {
        Value::Number(n) => parse_json_number(&n.to_string()),
        Value::String(s) => parse_rational_string(s),
        _ => Err(crate::exact::num::NumberError::WrongType),
    };
    r.map_err(|e| err(at, field, e.to_string()))
}

fn exact_tuple<const N: usize>(
    v: &Value,
    at: &str,
    field: &str,
) -> Result<[Rational; N], StateError> {
    let a = v
        .as_array()
        .ok_or_else(|| err(at, field, format!("expected an array of {N} numbers")))?;
    if a.len() != N {
        return Err(err(
            at,
            field,
            format!("expected {N} numbers, found {}", a.len()),
        ));
    }
    let mut out: [Rational; N] = std::array::from_fn(|_| Rational::new());
    for (i, x) in a.iter().enumerate() {
        out[i] = exact_number(x, at, &format!("{field}[{i}]"))?;
    }
    Ok(out)
}

/// An engine value: the f64 nearest to a JSON number's text or to a `"p/q"` string; finite.
fn engine_f64(v: &Value, at: &str, field: &str) -> Result<f64, StateError> {
    let x = match v {
        Value::Number(n) => n.to_string().parse::<f64>().ok(),
        Value::String(s) => parse_rational_string(s).ok().map(|q| rational_to_f64(&q)),
        _ => None,
    };
    match x {
        Some(x) if x.is_finite() => Ok(x),
        Some(_) => Err(err(at, field, "not a finite f64")),
        None => Err(err(at, field, "expected a number")),
    }
}

fn engine_vec3(v: &Value, at: &str, field: &str) -> Result<[f64; 3], StateError> {
    let a = v
        .as_array()
        .ok_or_else(|| err(at, field, "expected [x, y, z]"))?;
    if a.len() != 3 {
        return Err(err(
            at,
            field,
            format!("expected 3 numbers, found {}", a.len()),
        ));
    }
    let mut out = [0.0; 3];
    for (k, x) in a.iter().enumerate() {
        out[k] = engine_f64(x, at, &format!("{field}[{k}]"))?;
    }
    Ok(out)
}

fn positive_stiffness(v: &Value, at: &str, field: &str) -> Result<Rational, StateError> {
    let k = exact_number(v, at, field)?;
    if k <= 0 {
        return Err(err(at, field, "must be positive"));
    }
    Ok(k)
}

// ------------------------------------------------------------------------------------------
// bodies and contacts

/// A body before its material is resolved.
struct RawBody {
    body: StateBody,
    material: Option<String>,
}

fn body_id(v: &Value, position: usize) -> Result<Value, StateError> {
    let at = format!("body #{position}");
    match v.get("id") {
        None => Err(err(&at, "id", "missing")),
        Some(Value::String(s)) if !s.is_empty() => Ok(Value::String(s.clone())),
        Some(Value::Number(n)) if n.is_i64() || n.is_u64() => Ok(Value::Number(n.clone())),
        Some(_) => Err(err(&at, "id", "expected a non-empty string or an integer")),
    }
}

fn vertex_list(v: &Value, key: &str, at: &str) -> Result<Vec<Point>, StateError> {
    let a = v
        .get(key)
        .and_then(Value::as_array)
        .ok_or_else(|| err(at, key, "expected an array of [x, y, z]"))?;
    a.iter()
        .enumerate()
        .map(|(i, p)| {
            Ok(Point::from_rationals(&exact_tuple::<3>(
                p,
                at,
                &format!("{key}[{i}]"),
            )?))
        })
        .collect()
}

fn parse_body(v: &Value, position: usize) -> Result<RawBody, StateError> {
    if !v.is_object() {
        return Err(err(
            &format!("body #{position}"),
            "(body)",
            "expected an object",
        ));
    }
    let id = body_id(v, position)?;
    let at = format!("body {}", id_text(&id));
    let hull = |pts: &[Point], key: &str| {
        ConvexPolyhedron::from_points(pts).map_err(|_| {
            err(
                &at,
                key,
                "fewer than 4 affinely independent points: not a solid body",
            )
        })
    };
    let shape = match (v.get("vertices"), v.get("local_vertices")) {
        (Some(_), Some(_)) => {
            return Err(err(
                &at,
                "vertices",
                "give either vertices (world frame) or local_vertices with position and orientation, not both",
            ));
        }
        (None, None) => {
            return Err(err(
                &at,
                "vertices",
                "missing (or local_vertices with position and orientation)",
            ));
        }
        (Some(_), None) => hull(&vertex_list(v, "vertices", &at)?, "vertices")?,
        (None, Some(_)) => {
            let local = hull(&vertex_list(v, "local_vertices", &at)?, "local_vertices")?;
            let pos = v
                .get("position")
                .ok_or_else(|| err(&at, "position", "missing (needed with local_vertices)"))?;
            let pos = exact_tuple::<3>(pos, &at, "position")?;
            let ori = v
                .get("orientation")
                .ok_or_else(|| err(&at, "orientation", "missing (needed with local_vertices)"))?;
            let q = exact_tuple::<4>(ori, &at, "orientation")?;
            let (ints, _) = over_common_denominator(&q);
            let r = Rotation::from_integer_quaternion(ints)
                .ok_or_else(|| err(&at, "orientation", "the zero quaternion is no rotation"))?;
            local.rigid_image(&r, &pos)
        }
    };
    let k_n = match v.get("k_n") {
        None => None,
        Some(k) => Some(positive_stiffness(k, &at, "k_n")?),
    };
    let material = match v.get("material") {
        None => None,
        Some(Value::String(s)) => Some(s.clone()),
        Some(_) => return Err(err(&at, "material", "expected a material name (string)")),
    };
    if k_n.is_some() && material.is_some() {
        return Err(err(&at, "k_n", "give k_n or material, not both"));
    }
    let fixed = match v.get("fixed") {
        None => false,
        Some(Value::Bool(b)) => *b,
        Some(_) => return Err(err(&at, "fixed", "expected true or false")),
    };
    let name = match v.get("name") {
        None => None,
        Some(Value::String(s)) => Some(s.clone()),
        Some(_) => return Err(err(&at, "name", "expected a string")),
    };
    let volume = shape.volume_centroid().0;
    let aabb = Aabb::of(&shape);
    Ok(RawBody {
        body: StateBody {
            id,
            name,
            shape,
            volume,
            aabb,
            k_n,
            fixed,
        },
        material,
    })
}

fn parse_contact(
    v: &Value,
    ordinal: usize,
    ids: &HashMap<String, usize>,
) -> Result<EngineContact, StateError> {
    let mut at = format!("contact #{ordinal}");
    if !v.is_object() {
        return Err(err(&at, "(contact)", "expected an object"));
    }
    let pair = v
        .get("pair")
        .and_then(Value::as_array)
        .ok_or_else(|| err(&at, "pair", "expected [id_a, id_b]"))?;
    if pair.len() != 2 {
        return Err(err(
            &at,
            "pair",
            format!("expected 2 body ids, found {}", pair.len()),
        ));
    }
    let mut idx = [0usize; 2];
    for k in 0..2 {
        let key = serde_json::to_string(&pair[k]).expect("JSON");
        idx[k] = *ids
            .get(&key)
            .ok_or_else(|| err(&at, &format!("pair[{k}]"), format!("no body with id {key}")))?;
    }
    at = format!(
        "contact #{ordinal} (bodies {}, {})",
        id_text(&pair[0]),
        id_text(&pair[1])
    );
    if idx[0] == idx[1] {
        return Err(err(&at, "pair", "a body in contact with itself"));
    }
    let get = |key: &str| v.get(key).ok_or_else(|| err(&at, key, "missing"));
    let volume = engine_f64(get("volume")?, &at, "volume")?;
    if volume < 0.0 {
        return Err(err(&at, "volume", "must not be negative"));
    }
    let point = engine_vec3(get("point")?, &at, "point")?;
    let normal = engine_vec3(get("normal")?, &at, "normal")?;
    if normal.iter().all(|&x| x == 0.0) {
        return Err(err(&at, "normal", "the zero vector is no direction"));
    }
    let normal_force = match v.get("normal_force") {
        None | Some(Value::Null) => None,
        Some(f @ Value::Array(_)) => {
            Some(EngineForce::Vector(engine_vec3(f, &at, "normal_force")?))
        }
        Some(f) => Some(EngineForce::Scalar(engine_f64(f, &at, "normal_force")?)),
    };
    let shear_force = match v.get("shear_force") {
        None | Some(Value::Null) => None,
        Some(f) => Some(engine_vec3(f, &at, "shear_force")?),
    };
    let k_n = match v.get("k_n") {
        None | Some(Value::Null) => None,
        Some(k) => {
            let k = engine_f64(k, &at, "k_n")?;
            if k <= 0.0 {
                return Err(err(&at, "k_n", "must be positive"));
            }
            Some(k)
        }
    };
    let flags = match v.get("flags") {
        None | Some(Value::Null) => None,
        Some(f @ Value::Object(_)) => Some(serde_json::to_string(f).expect("JSON").into()),
        Some(_) => return Err(err(&at, "flags", "expected an object")),
    };
    Ok(EngineContact {
        ordinal,
        a: idx[0],
        b: idx[1],
        volume,
        point,
        normal,
        normal_force,
        shear_force,
        k_n,
        flags,
    })
}

// ------------------------------------------------------------------------------------------
// the streaming reader

/// What the stream has gathered; the first problem stops it.
struct Sink<'a> {
    header: Map<String, Value>,
    bodies: Option<Vec<RawBody>>,
    ids: HashMap<String, usize>,
    contacts: Option<Vec<EngineContact>>,
    problem: Option<StateError>,
    progress: &'a mut dyn FnMut(usize),
}

impl Sink<'_> {
    fn fail<E: de::Error>(&mut self, e: StateError) -> E {
        self.problem = Some(e);
        E::custom("stopped")
    }
}

struct Root<'s, 'a>(&'s mut Sink<'a>);

impl<'de> Visitor<'de> for Root<'_, '_> {
    type Value = ();
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a polyoracle-state/1 object")
    }
    fn visit_map<M: MapAccess<'de>>(self, mut map: M) -> Result<(), M::Error> {
        let sink = self.0;
        while let Some(key) = map.next_key::<String>()? {
            match key.as_str() {
                "bodies" => {
                    if sink.bodies.is_some() {
                        return Err(sink.fail(err("header", "bodies", "given twice")));
                    }
                    if sink.contacts.is_some() {
                        return Err(sink.fail(err(
                            "header",
                            "bodies",
                            "must come before \"contacts\" (contacts are checked against the bodies as they stream in)",
                        )));
                    }
                    sink.bodies = Some(Vec::new());
                    map.next_value_seed(Bodies(&mut *sink))?;
                }
                "contacts" => {
                    if sink.contacts.is_some() {
                        return Err(sink.fail(err("header", "contacts", "given twice")));
                    }
                    if sink.bodies.is_none() {
                        return Err(sink.fail(err(
                            "header",
                            "contacts",
                            "must come after \"bodies\" (contacts are checked against the bodies as they stream in)",
                        )));
                    }
                    sink.contacts = Some(Vec::new());
                    map.next_value_seed(Contacts(&mut *sink))?;
                }
                _ => {
                    let v: Value = map.next_value_seed(StrictValue::root())?;
                    if sink.header.insert(key.clone(), v).is_some() {
                        return Err(sink.fail(err("header", &key, "given twice")));
                    }
                }
            }
        }
        Ok(())
    }
}

struct Bodies<'s, 'a>(&'s mut Sink<'a>);

impl<'de> DeserializeSeed<'de> for Bodies<'_, '_> {
    type Value = ();
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de> Visitor<'de> for Bodies<'_, '_> {
    type Value = ();
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("an array of bodies")
    }
    fn visit_seq<S: SeqAccess<'de>>(self, mut seq: S) -> Result<(), S::Error> {
        let sink = self.0;
        while let Some(v) = seq.next_element_seed(StrictValue::root())? {
            let position = sink.bodies.as_ref().map_or(0, Vec::len);
            let body = match parse_body(&v, position) {
                Ok(b) => b,
                Err(e) => return Err(sink.fail(e)),
            };
            let key = serde_json::to_string(&body.body.id).expect("JSON");
            if let Some(&first) = sink.ids.get(&key) {
                return Err(sink.fail(err(
                    &format!("body {}", id_text(&body.body.id)),
                    "id",
                    format!("duplicate id (also body #{first})"),
                )));
            }
            sink.ids.insert(key, position);
            sink.bodies.as_mut().expect("started").push(body);
        }
        Ok(())
    }
}

struct Contacts<'s, 'a>(&'s mut Sink<'a>);

impl<'de> DeserializeSeed<'de> for Contacts<'_, '_> {
    type Value = ();
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de> Visitor<'de> for Contacts<'_, '_> {
    type Value = ();
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("an array of contacts")
    }
    fn visit_seq<S: SeqAccess<'de>>(self, mut seq: S) -> Result<(), S::Error> {
        let sink = self.0;
        while let Some(v) = seq.next_element_seed(StrictValue::root())? {
            let ordinal = sink.contacts.as_ref().map_or(0, Vec::len);
            match parse_contact(&v, ordinal, &sink.ids) {
                Ok(c) => sink.contacts.as_mut().expect("started").push(c),
                Err(e) => return Err(sink.fail(e)),
            }
            (sink.progress)(ordinal + 1);
        }
        Ok(())
    }
}

fn header_of(h: &Map<String, Value>) -> Result<Header, StateError> {
    let at = "header";
    match h.get("format") {
        Some(Value::String(s)) if s == STATE_FORMAT => {}
        Some(other) => {
            return Err(err(
                at,
                "format",
                format!("expected \"{STATE_FORMAT}\", found {other}"),
            ));
        }
        None => {
            return Err(err(
                at,
                "format",
                format!("missing; expected \"{STATE_FORMAT}\""),
            ));
        }
    }
    let normal_from = match h.get("normal_from").and_then(Value::as_str) {
        Some("a_to_b") => NormalFrom::AToB,
        Some("b_to_a") => NormalFrom::BToA,
        _ => {
            return Err(err(
                at,
                "normal_from",
                "expected \"a_to_b\" or \"b_to_a\" (the direction of a contact's normal for pair [a, b])",
            ));
        }
    };
    let forces_on = match h.get("forces_on").map(Value::as_str) {
        None | Some(Some("b")) => ForcesOn::B,
        Some(Some("a")) => ForcesOn::A,
        _ => return Err(err(at, "forces_on", "expected \"a\" or \"b\"")),
    };
    let k_n = match h.get("k_n") {
        None | Some(Value::Null) => None,
        Some(k) => Some(positive_stiffness(k, at, "k_n")?),
    };
    let k_n_rule = match h.get("k_n_rule").map(Value::as_str) {
        None | Some(Some("series")) => KnRule::Series,
        Some(Some("min")) => KnRule::Min,
        _ => return Err(err(at, "k_n_rule", "expected \"series\" or \"min\"")),
    };
    if h.get("engine")
        .is_some_and(|e| !(e.is_object() || e.is_string()))
    {
        return Err(err(
            at,
            "engine",
            "expected an object {\"name\": ..., \"version\": ...} or a string",
        ));
    }
    let get = |k: &str| h.get(k).cloned().unwrap_or(Value::Null);
    Ok(Header {
        engine: get("engine"),
        step: get("step"),
        time: get("time"),
        units: get("units"),
        normal_from,
        forces_on,
        k_n,
        k_n_rule,
    })
}

fn materials_of(h: &Map<String, Value>) -> Result<HashMap<String, Rational>, StateError> {
    let mut out = HashMap::new();
    let Some(m) = h.get("materials") else {
        return Ok(out);
    };
    let a = m
        .as_array()
        .ok_or_else(|| err("header", "materials", "expected an array"))?;
    for (i, x) in a.iter().enumerate() {
        let field = format!("materials[{i}]");
        let name = x
            .get("name")
            .and_then(Value::as_str)
            .ok_or_else(|| err("header", &format!("{field}.name"), "expected a string"))?;
        let k = x
            .get("k_n")
            .ok_or_else(|| err("header", &format!("{field}.k_n"), "missing"))?;
        let k = positive_stiffness(k, "header", &format!("{field}.k_n"))?;
        if out.insert(name.to_string(), k).is_some() {
            return Err(err(
                "header",
                &format!("{field}.name"),
                format!("duplicate material \"{name}\""),
            ));
        }
    }
    Ok(out)
}

/// Reads a state file. `progress(n)` is called as contacts stream in (n read so far). The
/// file is read once, front to back; see the module documentation for what is held in memory.
pub fn read_state(path: &Path, progress: &mut dyn FnMut(usize)) -> Result<State, StateError> {
    let file_at = path.display().to_string();
    let f = std::fs::File::open(path)
        .map_err(|e| err(&file_at, "(file)", format!("cannot read: {e}")))?;
    let mut sink = Sink {
        header: Map::new(),
        bodies: None,
        ids: HashMap::new(),
        contacts: None,
        problem: None,
        progress,
    };
    let mut de =
        serde_json::Deserializer::from_reader(std::io::BufReader::with_capacity(1 << 16, f));
    let result =
        de::Deserializer::deserialize_map(&mut de, Root(&mut sink)).and_then(|()| de.end());
    if let Some(p) = sink.problem.take() {
        return Err(p);
    }
    result.map_err(|e| err(&file_at, "(file)", format!("malformed JSON: {e}")))?;
    let header = header_of(&sink.header)?;
    let materials = materials_of(&sink.header)?;
    let raw = sink
        .bodies
        .ok_or_else(|| err("header", "bodies", "missing"))?;
    let mut bodies = Vec::with_capacity(raw.len());
    for RawBody { mut body, material } in raw {
        if let Some(m) = material {
            let k = materials.get(&m).ok_or_else(|| {
                err(
                    &format!("body {}", id_text(&body.id)),
                    "material",
                    format!("no material \"{m}\" in the header's materials"),
                )
            })?;
            body.k_n = Some(k.clone());
        }
        bodies.push(body);
    }
    let mut contacts = sink.contacts.unwrap_or_default();
    contacts.sort_by_key(|c| (c.key(), c.ordinal));
    if let Some(w) = contacts.windows(2).find(|w| w[0].key() == w[1].key()) {
        let (i, j) = w[0].key();
        return Err(err(
            &format!("contact #{}", w[1].ordinal),
            "pair",
            format!(
                "bodies {} and {} are already in contact #{}: one contact per pair",
                id_text(&bodies[i].id),
                id_text(&bodies[j].id),
                w[0].ordinal
            ),
        ));
    }
    Ok(State {
        header,
        bodies,
        contacts,
    })
}

impl State {
    /// The k_n of the pair of a contact (or of bodies i, j): the contact's own, else the
    /// header's, else the bodies' combined by the rule; exact values of the f64s given.
    pub fn pair_k_n(
        &self,
        contact: Option<&EngineContact>,
        i: usize,
        j: usize,
    ) -> Option<Rational> {
        if let Some(k) = contact.and_then(|c| c.k_n) {
            return Rational::from_f64(k);
        }
        if let Some(k) = &self.header.k_n {
            return Some(k.clone());
        }
        let (a, b) = (self.bodies[i].k_n.as_ref()?, self.bodies[j].k_n.as_ref()?);
        Some(match self.header.k_n_rule {
            KnRule::Series => Rational::from(a * b) / Rational::from(a + b),
            KnRule::Min => a.clone().min(b.clone()),
        })
    }
}

// ------------------------------------------------------------------------------------------
// writing a state from polyoracle's engine

/// An exact number as the state format accepts it: a JSON number when it is exactly an f64,
/// else `"p/q"`.
pub fn exact_json(q: &Rational) -> Value {
    let f = rational_to_f64(q);
    if f.is_finite() && Rational::from_f64(f).is_some_and(|r| &r == q) {
        json!(f)
    } else {
        Value::String(rational_string(q))
    }
}

fn f64s(x: &[f64]) -> String {
    let parts: Vec<String> = x.iter().map(|v| json!(v).to_string()).collect();
    format!("[{}]", parts.join(","))
}

/// The state of polyoracle's engine at the scene's current step, in `polyoracle-state/1`: the
/// bodies at this state (exact local shapes, f64 positions and quaternions) and the contacts our
/// engine computes from them (one step is taken on a copy; `scene` is not changed). Bodies are
/// identified by their index in the scene; the parents of crushed grains, which take no part,
/// are left out (their pieces are there); fixed and prescribed bodies are marked `fixed` (the
/// engine does not compute their pairs with each other). One body or contact per line.
pub fn engine_state_text(scene: &Scene) -> Result<String, StepError> {
    let mut next = scene.clone();
    next.advance()?;
    let mut s = String::new();
    let head = json!({"format": STATE_FORMAT,
        "engine": {"name": "polyoracle", "version": env!("CARGO_PKG_VERSION")},
        "step": scene.step, "time": scene.time, "units": "SI",
        "normal_from": "a_to_b", "forces_on": "b"});
    let head = head.to_string();
    s.push_str(&head[..head.len() - 1]);
    s.push_str(",\n \"bodies\": [\n");
    let active: Vec<(usize, &Body)> = scene
        .bodies
        .iter()
        .enumerate()
        .filter(|(_, b)| b.active)
        .collect();
    for (k, &(i, b)) in active.iter().enumerate() {
        let verts: Vec<Value> = b
            .local
            .vertices()
            .iter()
            .map(|p| Value::Array(p.coords().iter().map(exact_json).collect()))
            .collect();
        let _ = write!(
            s,
            "  {{\"id\": {i}, \"name\": {}, \"local_vertices\": {}, \"position\": {}, \"orientation\": {}, \"fixed\": {}}}",
            Value::String(b.name.clone()),
            Value::Array(verts),
            f64s(&b.state.pos),
            f64s(&b.state.ori),
            b.motion != Motion::Free
        );
        s.push_str(if k + 1 < active.len() { ",\n" } else { "\n" });
    }
    s.push_str(" ],\n \"contacts\": [\n");
    let n = next.last_contacts.len();
    for (k, c) in next.last_contacts.iter().enumerate() {
        let (i, j) = c.pair;
        let props = pair_props(
            &scene.materials[scene.bodies[i].material],
            &scene.materials[scene.bodies[j].material],
        );
        let f = &c.forces;
        let _ = write!(
            s,
            "  {{\"pair\": [{i}, {j}], \"volume\": {}, \"point\": {}, \"normal\": {}, \"normal_force\": {}, \"shear_force\": {}, \"k_n\": {}}}",
            json!(f.volume),
            f64s(&f.point),
            f64s(&f.normal),
            json!(f.f_n),
            f64s(&f.shear),
            json!(props.k_n)
        );
        s.push_str(if k + 1 < n { ",\n" } else { "\n" });
    }
    s.push_str(" ]}\n");
    Ok(s)
}

/// The exact world vertices of a body as JSON (for case files): numbers where exact f64s,
/// else `"p/q"`.
pub fn vertices_json(p: &ConvexPolyhedron) -> Value {
    Value::Array(
        p.vertices()
            .iter()
            .map(|v| Value::Array(v.coords().iter().map(exact_json).collect()))
            .collect(),
    )
}
