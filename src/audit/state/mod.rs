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
//! Every problem is an [`InputError`](crate::error::InputError) naming the body or contact (its
//! place, [`Place::At`](crate::error::Place::At): `body 7`, `contact #12 ...`, `header`) and the
//! field.

mod read;
mod write;

pub use read::read_state;
pub use write::{engine_state_text, exact_json, vertices_json};

use crate::geometry::ConvexPolyhedron;
use crate::geometry::broad_phase::Aabb;
use rug::Rational;
use serde_json::Value;

/// The format tag of a state file.
pub const STATE_FORMAT: &str = "polyoracle-state/1";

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
