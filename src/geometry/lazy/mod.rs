//! The certified lazy contact of two posed grains: the exact contact's classification and its
//! rounded outputs, obtained without forming exact world shapes.
//!
//! A grain is posed: its exact local shape moved by the exact rigid motion `x -> R(q) x + t` of an
//! f64 quaternion and translation (the motion of [`ConvexPolyhedron::rigid_image_mapped`]). The
//! exact contact ([`super::contact::contact`]) of the two exact world shapes is the reference;
//! [`lazy_contact`] returns what it would give, or [`Lazy::Undecided`], never anything else.
//!
//! **Combinatorics (f64 filter).** A ∩ B is A clipped by B's face planes. Its vertices are kept
//! implicit, by what defines them: a vertex of A, a vertex of B (three of B's planes through a
//! common corner), or the meet of three face planes (two faces along the clipped edge and the
//! cutting plane). A side test is known exactly for a vertex of B against B's plane g (on it when
//! a corner of g, else strictly inside: B is convex, its faces maximal); every other side test is
//! the sign of an outward-rounded f64 interval ([`crate::exact::f64_interval`]) of the plane's
//! value at an enclosure of the vertex (world vertices from [`WorldEnclosure`]; a meet by
//! Cramer's rule on enclosures of the three world planes), taken only when it excludes 0: a vertex
//! on or near a plane otherwise (touching grains, coplanar faces) falls back. With every sign
//! decided, the combinatorics are those of the exact intersection: empty when every vertex is
//! strictly outside one plane (touching it is left to the exact path), otherwise a solid whose
//! faces are the kept parts of A's faces and the caps of B's planes, each cap bounded by the kept
//! faces' edges on its plane (no two faces share a plane: coplanar faces would put a vertex of A
//! on a plane of B, which no interval decides).
//!
//! **Constructions (double-double balls, then MPFR intervals).** For a solid, the world planes of
//! its faces and its vertices are enclosed at a level: first in double-double balls
//! ([`crate::exact::dd`], about 106 bits, no MPFR), then in MPFR intervals at the precisions of
//! [`LEVELS`]; from them, rigorous enclosures of V_I (fan of tetrahedra from one vertex: every
//! term non-negative), k_n V_I, the centroid, and the shell curve's length-weighted covariance
//! (the same formula as the exact path). An output is the f64 every value of its enclosure
//! rounds to ([`Interval::round_f64`], [`crate::exact::dd::Dd::round_f64`]): the correctly
//! rounded value of the exact quantity, whatever the level that certified it. The normal is
//! certified as in [`super::normal`] (on the covariance's enclosure as an MPFR interval, at 128
//! bits for the first level) and oriented by the sign of `n . (c_B - c_A)` on f64 enclosures of
//! the exact world centroids. Any rounding not certified at a level is retried at the next;
//! after the last, the caller runs the exact path. A solid without faces of both grains (one grain
//! inside the other: no shell curve) is left to the exact path, whose fallback normal applies.
//!
//! The shell curve is the set of edges between a face of A and a face of B: with certified
//! combinatorics, exactly the exact path's curve.

use super::contact::Candidate;
use super::enclosure::{LocalEnclosure, WorldEnclosure, WorldPlane};
use super::normal::{
    Approximation, certify_simple, orient_rounded, rounded_eigenvector, rounded_unit,
};
use super::polyhedron::ConvexPolyhedron;
use crate::exact::Precision;
use crate::exact::dd::Dd;
use crate::exact::f64_interval::{F64Interval, cross, dot, sub};
use crate::exact::interval::Interval;
use std::cmp::Ordering;
use std::collections::HashMap as StdHashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::ops::{Add, Mul, Sub};

mod arith;
mod clip;
mod construct;
mod separation;

use clip::{Clip, clip_all};
use construct::construct;
pub use separation::lazy_separation;

/// A small multiplicative hasher for the index maps of one contact (keys are small integers; the
/// maps are only looked up, never iterated into an output, so the order cannot matter).
#[derive(Default)]
struct IndexHasher(u64);

impl Hasher for IndexHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }
    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(5) ^ x).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn write_usize(&mut self, x: usize) {
        self.write_u64(x as u64);
    }
}

type HashMap<K, V> = StdHashMap<K, V, BuildHasherDefault<IndexHasher>>;

type V = [F64Interval; 3];

/// The MPFR precisions of the constructions, tried in order after the double-double level.
pub const LEVELS: [u32; 2] = [128, 320];

/// The MPFR precision of the first level's normal certificate (its covariance enclosure, about
/// 106 bits wide, converted to an MPFR interval).
const DD_NORMAL_BITS: u32 = 128;

/// The environment variable that turns the certified path off (any value): every pair then goes
/// to the exact path, which must give the same outputs.
pub const EXACT_ONLY_VAR: &str = "POLYORACLE_EXACT_ONLY";

/// The environment variable that replaces every contact by the uncertified plain-f64 baseline
/// ([`super::plain`]): for benchmarks only (its outputs are not polyoracle's).
pub const PLAIN_BASELINE_VAR: &str = "POLYORACLE_BENCH_PLAIN_F64";

/// Whether the plain-f64 benchmark baseline is asked for ([`PLAIN_BASELINE_VAR`]).
pub fn plain_baseline() -> bool {
    std::env::var_os(PLAIN_BASELINE_VAR).is_some()
}

/// Whether the certified path runs (not turned off by [`EXACT_ONLY_VAR`]).
pub fn certified_enabled() -> bool {
    std::env::var_os(EXACT_ONLY_VAR).is_none()
}

/// A grain at a pose: its exact local shape, the enclosures of its local data and of its world
/// vertices, and the pose.
#[derive(Clone, Copy, Debug)]
pub struct Posed<'a> {
    /// Exact local shape.
    pub shape: &'a ConvexPolyhedron,
    /// Enclosures of the local shape.
    pub local: &'a LocalEnclosure,
    /// Enclosures of the world vertices at the pose.
    pub world: &'a WorldEnclosure,
    /// Orientation quaternion (its exact value).
    pub q: [f64; 4],
    /// Translation.
    pub t: [f64; 3],
}

/// The certified outputs of an overlap, each the correctly rounded f64 of the exact contact's
/// value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CertifiedOverlap {
    /// V_I.
    pub volume: f64,
    /// k_n V_I.
    pub f_n: f64,
    /// The centroid of A ∩ B.
    pub point: [f64; 3],
    /// The unit normal from A towards B (`super::normal`).
    pub normal: [f64; 3],
}

/// Where the certified path stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// A side test was uncertain (a vertex on or near a plane).
    Combinatorics,
    /// The intersection is solid but a rounding was not certified at the last level, or the
    /// overlap has no shell curve.
    Construction,
}

/// What [`lazy_contact`] proved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Lazy {
    /// A ∩ B is empty (the exact contact is `Separated`; its separating plane is the exact
    /// search's).
    Empty,
    /// A ∩ B is solid, with these outputs.
    Overlap(CertifiedOverlap),
    /// Not proved: run the exact contact.
    Undecided(Stage),
}

/// How the certified path resolved the pairs of a run: health counters of the filters.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FilterCounts {
    /// Pairs proved separated by last step's separating candidate (no contact computed).
    pub hint: u64,
    /// Pairs whose intersection was proved empty by the f64 filter.
    pub empty: u64,
    /// Of those, pairs whose separating candidate was proved (`lazy_separation`).
    pub separation: u64,
    /// Overlaps certified at each level: double-double, then each of `LEVELS`.
    pub overlap: [u64; 3],
    /// Pairs left to the exact path after an uncertain side test.
    pub exact_combinatorics: u64,
    /// Overlaps left to the exact path after the last construction level.
    pub exact_construction: u64,
    /// Pairs proved empty whose separating candidate was left to the exact search.
    pub exact_separation: u64,
}

impl FilterCounts {
    /// Counts `outcome`.
    pub fn count(&mut self, outcome: &Lazy, level: usize) {
        match outcome {
            Lazy::Empty => self.empty += 1,
            Lazy::Overlap(_) => self.overlap[level] += 1,
            Lazy::Undecided(Stage::Combinatorics) => self.exact_combinatorics += 1,
            Lazy::Undecided(Stage::Construction) => self.exact_construction += 1,
        }
    }

    /// Adds `o`.
    pub fn add(&mut self, o: &FilterCounts) {
        self.hint += o.hint;
        self.empty += o.empty;
        self.separation += o.separation;
        for k in 0..3 {
            self.overlap[k] += o.overlap[k];
        }
        self.exact_combinatorics += o.exact_combinatorics;
        self.exact_construction += o.exact_construction;
        self.exact_separation += o.exact_separation;
    }

    /// The counts added since `earlier` (counters only grow).
    pub fn since(&self, earlier: &FilterCounts) -> FilterCounts {
        FilterCounts {
            hint: self.hint - earlier.hint,
            empty: self.empty - earlier.empty,
            separation: self.separation - earlier.separation,
            overlap: std::array::from_fn(|k| self.overlap[k] - earlier.overlap[k]),
            exact_combinatorics: self.exact_combinatorics - earlier.exact_combinatorics,
            exact_construction: self.exact_construction - earlier.exact_construction,
            exact_separation: self.exact_separation - earlier.exact_separation,
        }
    }

    /// The counters from their JSON fields ([`FilterCounts::to_json`]); None if one is missing
    /// or not a count. `overlap_double_double` may be missing (files of versions without that
    /// level, which counted those overlaps among `overlap_128_bits`): 0.
    pub fn from_json(v: &serde_json::Value) -> Option<FilterCounts> {
        let n = |k: &str| v.get(k)?.as_u64();
        let dd = match v.get("overlap_double_double") {
            None => 0,
            Some(x) => x.as_u64()?,
        };
        Some(FilterCounts {
            hint: n("hint_separated")?,
            empty: n("filter_empty")?,
            separation: n("filter_separating_candidate")?,
            overlap: [dd, n("overlap_128_bits")?, n("overlap_320_bits")?],
            exact_combinatorics: n("exact_after_uncertain_sign")?,
            exact_construction: n("exact_after_uncertain_rounding")?,
            exact_separation: n("exact_separating_search")?,
        })
    }

    /// The counters as named JSON fields.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "hint_separated": self.hint,
            "filter_empty": self.empty,
            "filter_separating_candidate": self.separation,
            "overlap_double_double": self.overlap[0],
            "overlap_128_bits": self.overlap[1],
            "overlap_320_bits": self.overlap[2],
            "exact_after_uncertain_sign": self.exact_combinatorics,
            "exact_after_uncertain_rounding": self.exact_construction,
            "exact_separating_search": self.exact_separation,
        })
    }
}

/// A face plane of A or of B (local face index).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
enum PlaneId {
    A(usize),
    B(usize),
}

/// How a vertex of the clipped polyhedron is defined.
#[derive(Clone, Copy, Debug)]
enum Def {
    /// A's vertex (local index).
    A(usize),
    /// B's vertex (local index): the meet of three of B's face planes through it.
    B(usize),
    /// The meet of three planes.
    Meet([PlaneId; 3]),
}

type FPlane = WorldPlane;

/// Strict side of `y`: +1 outside, -1 inside, 0 uncertain.
fn side(pl: &FPlane, y: &V) -> i8 {
    let s = dot(&pl.n, &sub(y, &pl.c));
    if s.is_positive() {
        1
    } else if s.is_negative() {
        -1
    } else {
        0
    }
}

/// The certified contact of the posed grains `a` and `b` (module documentation), with `k_n` the
/// pair's normal stiffness (for the rounded `k_n V_I`), and the level that certified an overlap
/// (0 the double-double level, then 1 + the index in `LEVELS`; the index of
/// [`FilterCounts::overlap`]).
pub fn lazy_contact(a: &Posed, b: &Posed, k_n: f64) -> (Lazy, usize) {
    let poly = match clip_all(a, b) {
        Clip::Empty => return (Lazy::Empty, 0),
        Clip::Uncertain => return (Lazy::Undecided(Stage::Combinatorics), 0),
        Clip::Solid(p) => p,
    };
    if let Some(o) = construct::<Dd>(a, b, &poly, k_n, (), Precision(DD_NORMAL_BITS)) {
        return (Lazy::Overlap(o), 0);
    }
    for (level, &bits) in LEVELS.iter().enumerate() {
        let p = Precision(bits);
        if let Some(o) = construct::<Interval>(a, b, &poly, k_n, p, p) {
            return (Lazy::Overlap(o), level + 1);
        }
    }
    (Lazy::Undecided(Stage::Construction), LEVELS.len())
}
