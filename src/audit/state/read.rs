//! The streaming reader of `polyoracle-state/1`: numbers, bodies and contacts checked field by
//! field, the header, and the file read once, front to back ([`super`] documentation).

use super::{
    EngineContact, EngineForce, ForcesOn, Header, KnRule, NormalFrom, STATE_FORMAT, State,
    StateBody, id_text,
};
use crate::error::{InputError, Place};
use crate::exact::num::{over_common_denominator, parse_json_number, parse_rational_string};
use crate::exact::{Point, Rotation, rational_to_f64};
use crate::fs::StrictValue;
use crate::geometry::ConvexPolyhedron;
use crate::geometry::broad_phase::Aabb;
use rug::Rational;
use serde::de::{self, DeserializeSeed, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Value};
use std::collections::HashMap;
use std::path::Path;

fn err(at: &str, field: &str, message: impl Into<String>) -> InputError {
    InputError::new(Place::At(at.to_string()), field, message)
}

// ------------------------------------------------------------------------------------------
// numbers

fn exact_number(v: &Value, at: &str, field: &str) -> Result<Rational, InputError> {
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
) -> Result<[Rational; N], InputError> {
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
fn engine_f64(v: &Value, at: &str, field: &str) -> Result<f64, InputError> {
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

fn engine_vec3(v: &Value, at: &str, field: &str) -> Result<[f64; 3], InputError> {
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

fn positive_stiffness(v: &Value, at: &str, field: &str) -> Result<Rational, InputError> {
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

fn body_id(v: &Value, position: usize) -> Result<Value, InputError> {
    let at = format!("body #{position}");
    match v.get("id") {
        None => Err(err(&at, "id", "missing")),
        Some(Value::String(s)) if !s.is_empty() => Ok(Value::String(s.clone())),
        Some(Value::Number(n)) if n.is_i64() || n.is_u64() => Ok(Value::Number(n.clone())),
        Some(_) => Err(err(&at, "id", "expected a non-empty string or an integer")),
    }
}

fn vertex_list(v: &Value, key: &str, at: &str) -> Result<Vec<Point>, InputError> {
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

fn parse_body(v: &Value, position: usize) -> Result<RawBody, InputError> {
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
) -> Result<EngineContact, InputError> {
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
    problem: Option<InputError>,
    progress: &'a mut dyn FnMut(usize),
}

impl Sink<'_> {
    fn fail<E: de::Error>(&mut self, e: InputError) -> E {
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
                    map.next_value_seed(Elements {
                        sink: &mut *sink,
                        expecting: "an array of bodies",
                        add: add_body,
                    })?;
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
                    map.next_value_seed(Elements {
                        sink: &mut *sink,
                        expecting: "an array of contacts",
                        add: add_contact,
                    })?;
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

/// A streamed array of the state (`bodies`, `contacts`): each element checked and kept by `add`
/// as soon as it is read.
struct Elements<'s, 'a> {
    sink: &'s mut Sink<'a>,
    expecting: &'static str,
    add: fn(&mut Sink<'a>, &Value) -> Result<(), InputError>,
}

impl<'de> DeserializeSeed<'de> for Elements<'_, '_> {
    type Value = ();
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de> Visitor<'de> for Elements<'_, '_> {
    type Value = ();
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(self.expecting)
    }
    fn visit_seq<S: SeqAccess<'de>>(self, mut seq: S) -> Result<(), S::Error> {
        while let Some(v) = seq.next_element_seed(StrictValue::root())? {
            if let Err(e) = (self.add)(self.sink, &v) {
                return Err(self.sink.fail(e));
            }
        }
        Ok(())
    }
}

/// The next body: parsed, its id unique.
fn add_body(sink: &mut Sink, v: &Value) -> Result<(), InputError> {
    let position = sink.bodies.as_ref().map_or(0, Vec::len);
    let body = parse_body(v, position)?;
    let key = serde_json::to_string(&body.body.id).expect("JSON");
    if let Some(&first) = sink.ids.get(&key) {
        return Err(err(
            &format!("body {}", id_text(&body.body.id)),
            "id",
            format!("duplicate id (also body #{first})"),
        ));
    }
    sink.ids.insert(key, position);
    sink.bodies.as_mut().expect("started").push(body);
    Ok(())
}

/// The next contact: parsed against the bodies; progress counted.
fn add_contact(sink: &mut Sink, v: &Value) -> Result<(), InputError> {
    let ordinal = sink.contacts.as_ref().map_or(0, Vec::len);
    let c = parse_contact(v, ordinal, &sink.ids)?;
    sink.contacts.as_mut().expect("started").push(c);
    (sink.progress)(ordinal + 1);
    Ok(())
}

fn header_of(h: &Map<String, Value>) -> Result<Header, InputError> {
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

fn materials_of(h: &Map<String, Value>) -> Result<HashMap<String, Rational>, InputError> {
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
pub fn read_state(path: &Path, progress: &mut dyn FnMut(usize)) -> Result<State, InputError> {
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
