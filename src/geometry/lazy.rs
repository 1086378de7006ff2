//! The certified lazy contact of two posed grains: the exact contact's classification and its
//! rounded outputs, obtained without forming exact world shapes.
//!
//! A grain is posed: its exact local shape moved by the exact rigid motion `x -> R(q) x + t` of an
//! f64 quaternion and translation (the motion of [`ConvexPolyhedron::rigid_image_mapped`]). The
//! exact contact ([`super::contact::contact`]) of the two exact world shapes is the reference;
//! [`lazy_contact`] returns what it would give, or [`Lazy::Undecided`], never anything else.
//!
//! **Combinatorics (f64 filter).** A ∩ B is A clipped by B's face planes. Its vertices are kept
//! implicit, by what defines them: a vertex of A, or the meet of three face planes (two faces
//! along the clipped edge and the cutting plane). Every side test is the sign of an outward-rounded
//! f64 interval ([`crate::exact::f64_interval`]) of the plane's value at an enclosure of the
//! vertex (A's world vertices from [`WorldEnclosure`]; a meet by Cramer's rule on enclosures of the
//! three world planes). When every sign is certain (no vertex on a plane: a degenerate contact
//! always falls back), the combinatorics are those of the exact intersection: empty when every
//! vertex is strictly outside one plane, otherwise a solid whose faces are exactly the cut faces of
//! A and the caps of B's planes (a strict cut of a solid is solid; no two faces share a plane, as
//! coplanar faces would put vertices exactly on a plane).
//!
//! **Constructions (MPFR intervals).** For a solid, the world planes of its faces and its vertices
//! are enclosed in MPFR intervals at a precision level ([`LEVELS`]); from them, rigorous
//! enclosures of V_I (fan of tetrahedra from one vertex: every term non-negative), k_n V_I, the
//! centroid, and the shell curve's length-weighted covariance (the same formula as the exact
//! path). An output is the f64 both ends of its enclosure round to ([`Interval::round_f64`]): the
//! correctly rounded value of the exact quantity. The normal is certified as in
//! [`super::normal`] and oriented by the sign of `n . (c_B - c_A)` on f64 enclosures of the
//! exact world centroids. Any rounding not certified at a level is retried at the next; after
//! the last, the caller runs the exact path. A solid without faces of both grains (one grain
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
use crate::exact::f64_interval::{F64Interval, cross, dot, sub};
use crate::exact::interval::Interval;
use rug::Float;
use std::cmp::Ordering;
use std::collections::HashMap as StdHashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::ops::{Add, Mul, Sub};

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
type M3 = [Interval; 3];

/// The MPFR precisions of the constructions, tried in order.
pub const LEVELS: [u32; 2] = [128, 320];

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
    /// The unit normal from A towards B ([`super::normal`]).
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
    /// Of those, pairs whose separating candidate was proved ([`lazy_separation`]).
    pub separation: u64,
    /// Overlaps certified at each level of [`LEVELS`].
    pub overlap: [u64; 2],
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
        self.overlap[0] += o.overlap[0];
        self.overlap[1] += o.overlap[1];
        self.exact_combinatorics += o.exact_combinatorics;
        self.exact_construction += o.exact_construction;
        self.exact_separation += o.exact_separation;
    }

    /// The counters as named JSON fields.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "hint_separated": self.hint,
            "filter_empty": self.empty,
            "filter_separating_candidate": self.separation,
            "overlap_128_bits": self.overlap[0],
            "overlap_320_bits": self.overlap[1],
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

/// Cramer's rule on three plane enclosures; `None` when the determinant's sign is uncertain.
fn f_meet(p: [&FPlane; 3]) -> Option<V> {
    let (n1, n2, n3) = (&p[0].n, &p[1].n, &p[2].n);
    let (c23, c31, c12) = (cross(n2, n3), cross(n3, n1), cross(n1, n2));
    let det = dot(n1, &c23);
    let neg = |x: F64Interval| F64Interval {
        lo: -x.hi,
        hi: -x.lo,
    };
    let (sign, det) = if det.is_positive() {
        (false, det)
    } else if det.is_negative() {
        (true, neg(det))
    } else {
        return None;
    };
    let mut out = [F64Interval::point(0.0); 3];
    for k in 0..3 {
        let num = p[0]
            .h
            .mul(c23[k])
            .add(p[1].h.mul(c31[k]))
            .add(p[2].h.mul(c12[k]));
        let num = if sign { neg(num) } else { num };
        out[k] = num.div_positive(det)?;
    }
    Some(out)
}

/// The clipped polyhedron: vertices by definition with f64 enclosures, faces as (plane, loop).
struct Clipped {
    verts: Vec<(Def, V)>,
    faces: Vec<(PlaneId, Vec<usize>)>,
}

enum Clip {
    Empty,
    Solid(Clipped),
    Uncertain,
}

/// The world planes of A and B, by id.
struct Planes<'a> {
    a: &'a [FPlane],
    b: &'a [FPlane],
    /// B's face corners (local vertex indices) and world vertex enclosures.
    b_corners: Vec<&'a [usize]>,
    b_vertices: &'a [V],
}

impl Planes<'_> {
    fn get(&self, id: PlaneId) -> &FPlane {
        match id {
            PlaneId::A(f) => &self.a[f],
            PlaneId::B(g) => &self.b[g],
        }
    }

    /// The vertex of B that three distinct face planes of B share, if they are B's and do
    /// (then it is their meet, exactly).
    fn common_b_vertex(&self, ids: [PlaneId; 3]) -> Option<usize> {
        let [PlaneId::B(f), PlaneId::B(g), PlaneId::B(h)] = ids else {
            return None;
        };
        if f == g || g == h || f == h {
            return None;
        }
        self.b_corners[f]
            .iter()
            .copied()
            .find(|v| self.b_corners[g].contains(v) && self.b_corners[h].contains(v))
    }
}

fn clip_all(a: &Posed, b: &Posed) -> Clip {
    let planes = Planes {
        a: a.world.planes(a.local),
        b: b.world.planes(b.local),
        b_corners: b
            .shape
            .faces()
            .iter()
            .map(|f| f.corners.as_slice())
            .collect(),
        b_vertices: &b.world.vertices,
    };
    let mut poly = Clipped {
        verts: (0..a.world.vertices.len())
            .map(|i| (Def::A(i), a.world.vertices[i]))
            .collect(),
        faces: a
            .shape
            .faces()
            .iter()
            .enumerate()
            .map(|(f, face)| (PlaneId::A(f), face.corners.clone()))
            .collect(),
    };
    // A's box (it contains A, so every clipped polyhedron): a plane whose value is certainly
    // negative over the whole box keeps everything (no vertex test needed).
    let bx = &a.world.aabb;
    let half = F64Interval::point(0.5);
    let centre: V = std::array::from_fn(|k| {
        F64Interval::point(bx.min[k])
            .add(F64Interval::point(bx.max[k]))
            .mul(half)
    });
    let extent: V = std::array::from_fn(|k| {
        F64Interval::point(bx.max[k])
            .sub(F64Interval::point(bx.min[k]))
            .mul(half)
    });
    let finite_box = bx.min.iter().chain(&bx.max).all(|x| x.is_finite());
    for g in 0..planes.b.len() {
        let id = PlaneId::B(g);
        if finite_box {
            let pl = planes.get(id);
            // max over the box of n . (y - c) <= n . (centre - c) + sum |n_k| extent_k.
            let mut support = dot(&pl.n, &sub(&centre, &pl.c));
            for (n, e) in pl.n.iter().zip(&extent) {
                let abs = n.lo.abs().max(n.hi.abs());
                support = support.add(F64Interval::point(abs).mul(*e));
            }
            if support.is_negative() {
                continue;
            }
        }
        match clip_one(&poly, id, &planes) {
            Step::Inside => {}
            Step::Cut(p) => poly = p,
            Step::Outside => return Clip::Empty,
            Step::Uncertain => return Clip::Uncertain,
        }
    }
    Clip::Solid(poly)
}

enum Step {
    Inside,
    Outside,
    Cut(Clipped),
    Uncertain,
}

fn clip_one(poly: &Clipped, id: PlaneId, planes: &Planes) -> Step {
    let pl = planes.get(id);
    let mut sides = vec![0i8; poly.verts.len()];
    let mut used = vec![false; poly.verts.len()];
    for (_, l) in &poly.faces {
        for &v in l {
            used[v] = true;
        }
    }
    let (mut any_in, mut any_out, mut any_on) = (false, false, false);
    for (v, s) in sides.iter_mut().enumerate() {
        if !used[v] {
            continue;
        }
        *s = match (poly.verts[v].0, id) {
            // A vertex of B against a face plane of B: exactly on it when a corner of the face,
            // else strictly inside (B is convex and its faces maximal).
            (Def::B(bv), PlaneId::B(g)) => {
                if planes.b_corners[g].contains(&bv) {
                    0
                } else {
                    -1
                }
            }
            _ => match side(pl, &poly.verts[v].1) {
                0 => return Step::Uncertain,
                x => x,
            },
        };
        match *s {
            1 => any_out = true,
            -1 => any_in = true,
            _ => any_on = true,
        }
    }
    if !any_out {
        return Step::Inside;
    }
    if !any_in {
        // Strictly outside: empty; touching the plane: the exact path tells flat from empty.
        return if any_on {
            Step::Uncertain
        } else {
            Step::Outside
        };
    }
    // Directed edge -> the face that has it.
    let mut owner: HashMap<(usize, usize), usize> = HashMap::default();
    for (fi, (_, l)) in poly.faces.iter().enumerate() {
        for k in 0..l.len() {
            owner.insert((l[k], l[(k + 1) % l.len()]), fi);
        }
    }
    let mut verts: Vec<(Def, V)> = Vec::new();
    let mut on_plane: Vec<bool> = Vec::new();
    let mut renum: HashMap<usize, usize> = HashMap::default();
    let mut crossing: HashMap<(usize, usize), usize> = HashMap::default();
    let mut faces = Vec::new();
    for (fid, l) in &poly.faces {
        // A face without a vertex strictly inside keeps at most an edge on the plane: dropped.
        if !l.iter().any(|&v| sides[v] < 0) {
            continue;
        }
        let mut nl = Vec::new();
        for k in 0..l.len() {
            let (u, w) = (l[k], l[(k + 1) % l.len()]);
            if sides[u] <= 0 {
                let nu = *renum.entry(u).or_insert_with(|| {
                    verts.push(poly.verts[u]);
                    on_plane.push(sides[u] == 0);
                    verts.len() - 1
                });
                nl.push(nu);
            }
            if sides[u] * sides[w] < 0 {
                let key = (u.min(w), u.max(w));
                let x = match crossing.get(&key) {
                    Some(&x) => x,
                    None => {
                        let Some(&other) = owner.get(&(w, u)) else {
                            return Step::Uncertain;
                        };
                        let ids = [*fid, poly.faces[other].0, id];
                        let def = match planes.common_b_vertex(ids) {
                            Some(bv) => Def::B(bv),
                            None => Def::Meet(ids),
                        };
                        let y = match def {
                            Def::B(bv) => planes.b_vertices[bv],
                            _ => match f_meet(ids.map(|i| planes.get(i))) {
                                Some(y) => y,
                                None => return Step::Uncertain,
                            },
                        };
                        verts.push((def, y));
                        on_plane.push(true);
                        crossing.insert(key, verts.len() - 1);
                        verts.len() - 1
                    }
                };
                nl.push(x);
            }
        }
        faces.push((*fid, nl));
    }
    // The cap: every edge of a kept face with both ends on the plane bounds the cap, which runs
    // it the other way (a chord of a cut face, or an edge whose other face was dropped).
    let mut next: HashMap<usize, usize> = HashMap::default();
    for (_, nl) in &faces {
        for k in 0..nl.len() {
            let (x, y) = (nl[k], nl[(k + 1) % nl.len()]);
            if on_plane[x] && on_plane[y] && next.insert(y, x).is_some() {
                return Step::Uncertain;
            }
        }
    }
    let Some((&start, _)) = next.iter().min_by_key(|(k, _)| **k) else {
        return Step::Uncertain;
    };
    let mut cap = vec![start];
    let mut at = start;
    loop {
        let Some(&n) = next.get(&at) else {
            return Step::Uncertain;
        };
        if n == start {
            break;
        }
        if cap.len() > next.len() {
            return Step::Uncertain;
        }
        cap.push(n);
        at = n;
    }
    if cap.len() != next.len() || cap.len() < 3 {
        return Step::Uncertain;
    }
    faces.push((id, cap));
    Step::Cut(Clipped { verts, faces })
}

/// MPFR enclosures of the exact rotation `R(q) / |q|^2` at precision `p`.
fn rotation_mpfr(q: [f64; 4], p: Precision) -> Option<[[Interval; 3]; 3]> {
    let [a, b, c, d] = q.map(|x| Interval::from_f64(x, p));
    let (aa, bb, cc, dd) = (a.square(), b.square(), c.square(), d.square());
    let norm = aa.add(&bb).add(&cc).add(&dd);
    let two = Interval::from_f64(2.0, p);
    let m = [
        [
            aa.add(&bb).sub(&cc).sub(&dd),
            two.mul(&b.mul(&c).sub(&a.mul(&d))),
            two.mul(&b.mul(&d).add(&a.mul(&c))),
        ],
        [
            two.mul(&b.mul(&c).add(&a.mul(&d))),
            aa.sub(&bb).add(&cc).sub(&dd),
            two.mul(&c.mul(&d).sub(&a.mul(&b))),
        ],
        [
            two.mul(&b.mul(&d).sub(&a.mul(&c))),
            two.mul(&c.mul(&d).add(&a.mul(&b))),
            aa.sub(&bb).sub(&cc).add(&dd),
        ],
    ];
    let mut out: Vec<Interval> = Vec::with_capacity(9);
    for row in &m {
        for x in row {
            out.push(x.div_positive(&norm)?);
        }
    }
    let mut it = out.into_iter();
    Some(std::array::from_fn(|_| {
        std::array::from_fn(|_| it.next().expect("nine entries"))
    }))
}

fn prec_of(x: &Interval) -> Precision {
    Precision(x.lo.prec())
}

fn m_dot(a: &M3, b: &M3) -> Interval {
    Interval::dot(
        &[
            (&a[0], &b[0], false),
            (&a[1], &b[1], false),
            (&a[2], &b[2], false),
        ],
        prec_of(&a[0]),
    )
}

fn m_sub(a: &M3, b: &M3) -> M3 {
    std::array::from_fn(|k| a[k].sub(&b[k]))
}

fn m_cross(a: &M3, b: &M3) -> M3 {
    let p = prec_of(&a[0]);
    let two = |i: usize, j: usize| Interval::dot(&[(&a[i], &b[j], false), (&a[j], &b[i], true)], p);
    [two(1, 2), two(2, 0), two(0, 1)]
}

/// One grain's exact data in MPFR at one precision.
struct Mpfr<'a> {
    posed: &'a Posed<'a>,
    p: Precision,
    r: [[Interval; 3]; 3],
    t: M3,
}

impl<'a> Mpfr<'a> {
    fn new(posed: &'a Posed<'a>, p: Precision) -> Option<Mpfr<'a>> {
        Some(Mpfr {
            posed,
            p,
            r: rotation_mpfr(posed.q, p)?,
            t: posed.t.map(|x| Interval::from_f64(x, p)),
        })
    }

    /// Whether the shape's cached first-level enclosures serve this precision.
    fn cached(&self) -> bool {
        self.p.bits() == LEVELS[0]
    }

    /// World vertex `i`: R x + t.
    fn vertex(&self, i: usize) -> M3 {
        let x: M3 = if self.cached() {
            self.posed.local.mpfr_vertices[i].clone()
        } else {
            let h = self.posed.shape.vertices()[i].homogeneous();
            std::array::from_fn(|k| Interval::from_ratio(&h[k], &h[3], self.p))
        };
        std::array::from_fn(|k| m_dot(&self.r[k], &x).add(&self.t[k]))
    }

    /// World plane of face `f` as (n, h) with n . y = h: n = R n_local, h = n . t - d_local.
    fn plane(&self, f: usize) -> (M3, Interval) {
        let c: [Interval; 4] = if self.cached() {
            self.posed.local.mpfr_planes[f].clone()
        } else {
            let c = self.posed.shape.faces()[f].plane.coefficients();
            std::array::from_fn(|k| Interval::from_integer(&c[k], self.p))
        };
        let nl: M3 = [c[0].clone(), c[1].clone(), c[2].clone()];
        let n: M3 = std::array::from_fn(|k| m_dot(&self.r[k], &nl));
        let h = m_dot(&n, &self.t).sub(&c[3]);
        (n, h)
    }
}

fn m_meet(pl: [&(M3, Interval); 3]) -> Option<M3> {
    let (n1, n2, n3) = (&pl[0].0, &pl[1].0, &pl[2].0);
    let (c23, c31, c12) = (m_cross(n2, n3), m_cross(n3, n1), m_cross(n1, n2));
    let det = m_dot(n1, &c23);
    let mut out: Vec<Interval> = Vec::with_capacity(3);
    for k in 0..3 {
        let num = Interval::dot(
            &[
                (&pl[0].1, &c23[k], false),
                (&pl[1].1, &c31[k], false),
                (&pl[2].1, &c12[k], false),
            ],
            prec_of(&det),
        );
        out.push(num.div_nonzero(&det)?);
    }
    let mut it = out.into_iter();
    Some(std::array::from_fn(|_| it.next().expect("three")))
}

fn zero(p: Precision) -> Interval {
    Interval::point(&Float::with_val(p.bits(), 0))
}

/// The outputs at one precision, or `None` when a rounding is not certified.
fn construct(
    a: &Posed,
    b: &Posed,
    poly: &Clipped,
    k_n: f64,
    p: Precision,
) -> Option<CertifiedOverlap> {
    let (ma, mb) = (Mpfr::new(a, p)?, Mpfr::new(b, p)?);
    let mut planes: HashMap<PlaneId, (M3, Interval)> = HashMap::default();
    for (id, _) in &poly.faces {
        let pl = match *id {
            PlaneId::A(f) => ma.plane(f),
            PlaneId::B(g) => mb.plane(g),
        };
        planes.insert(*id, pl);
    }
    // Vertices, relative to the first one (translation invariance of the covariance; small
    // differences for the volume).
    let mut verts: Vec<M3> = Vec::with_capacity(poly.verts.len());
    for (def, _) in &poly.verts {
        verts.push(match def {
            Def::A(i) => ma.vertex(*i),
            Def::B(i) => mb.vertex(*i),
            Def::Meet(ids) => m_meet(ids.map(|i| &planes[&i]))?,
        });
    }
    let o = verts[poly.faces[0].1[0]].clone();
    let rel: Vec<M3> = verts.iter().map(|v| m_sub(v, &o)).collect();
    let origin = poly.faces[0].1[0];
    // Volume and first moment: fans of tetrahedra from the origin vertex.
    let mut six_v = zero(p);
    let mut tets: Vec<(Interval, M3)> = Vec::new();
    for (_, l) in &poly.faces {
        if l.contains(&origin) {
            continue;
        }
        for k in 1..l.len() - 1 {
            let (x, y, z) = (&rel[l[0]], &rel[l[k]], &rel[l[k + 1]]);
            let d = m_dot(x, &m_cross(y, z));
            six_v = six_v.add(&d);
            let sum: M3 = std::array::from_fn(|c| x[c].add(&y[c]).add(&z[c]));
            tets.push((d, sum));
        }
    }
    let moment: M3 = std::array::from_fn(|c| {
        let terms: Vec<(&Interval, &Interval, bool)> =
            tets.iter().map(|(d, sum)| (d, &sum[c], false)).collect();
        Interval::dot(&terms, p)
    });
    let six = Interval::from_f64(6.0, p);
    let volume = six_v.div_positive(&six)?;
    let volume_f64 = volume.round_f64()?;
    let f_n = volume.mul(&Interval::from_f64(k_n, p)).round_f64()?;
    let four = Interval::from_f64(4.0, p);
    let mut point = [0.0; 3];
    for c in 0..3 {
        let offset = moment[c].div_positive(&six_v.mul(&four))?;
        point[c] = offset.add(&o[c]).round_f64()?;
    }
    // Shell curve: edges between a face of A and a face of B.
    let mut owner: HashMap<(usize, usize), PlaneId> = HashMap::default();
    for (id, l) in &poly.faces {
        for k in 0..l.len() {
            owner.insert((l[k], l[(k + 1) % l.len()]), *id);
        }
    }
    let mut segments: Vec<(usize, usize)> = Vec::new();
    for ((u, w), id) in &owner {
        if u < w {
            let other = owner.get(&(*w, *u))?;
            if matches!(
                (id, other),
                (PlaneId::A(_), PlaneId::B(_)) | (PlaneId::B(_), PlaneId::A(_))
            ) {
                segments.push((*u, *w));
            }
        }
    }
    if segments.is_empty() {
        return None;
    }
    segments.sort_unstable();
    let cov = covariance(&rel, &segments, p)?;
    let n = match curve_plane(a, b, poly, &segments) {
        // A planar curve: the plane's normal is the eigenvector of the eigenvalue 0.
        Some(id) => {
            certify_simple(&cov, p, Approximation::Refined)?;
            let (n, _) = match id {
                PlaneId::A(f) => ma.plane(f),
                PlaneId::B(g) => mb.plane(g),
            };
            rounded_unit(&n)?
        }
        None => rounded_eigenvector(&cov, p, Approximation::Refined)?.0,
    };
    let ca = world_centroid(a);
    let cb = world_centroid(b);
    let towards_b = sub(&cb, &ca);
    let normal = orient_rounded(n, |n| {
        let s = dot(&n.map(F64Interval::point), &towards_b);
        if s.is_positive() {
            Some(Ordering::Greater)
        } else if s.is_negative() {
            Some(Ordering::Less)
        } else {
            None
        }
    })?;
    Some(CertifiedOverlap {
        volume: volume_f64,
        f_n,
        point,
        normal,
    })
}

/// A face plane containing every vertex of the curve (from the vertices' definitions), if any.
fn curve_plane(
    a: &Posed,
    b: &Posed,
    poly: &Clipped,
    segments: &[(usize, usize)],
) -> Option<PlaneId> {
    let planes_of = |v: usize| -> Vec<PlaneId> {
        match poly.verts[v].0 {
            Def::Meet(ids) => ids.to_vec(),
            Def::A(i) => a
                .shape
                .faces()
                .iter()
                .enumerate()
                .filter(|(_, f)| f.corners.contains(&i))
                .map(|(f, _)| PlaneId::A(f))
                .collect(),
            Def::B(i) => b
                .shape
                .faces()
                .iter()
                .enumerate()
                .filter(|(_, f)| f.corners.contains(&i))
                .map(|(f, _)| PlaneId::B(f))
                .collect(),
        }
    };
    let mut common = planes_of(segments[0].0);
    for &(u, w) in segments {
        for v in [u, w] {
            let p = planes_of(v);
            common.retain(|x| p.contains(x));
        }
        if common.is_empty() {
            return None;
        }
    }
    common.first().copied()
}

fn world_centroid(p: &Posed) -> V {
    let r = &p.world.rotation;
    let c = &p.local.centroid;
    std::array::from_fn(|i| dot(&r[i], c).add(F64Interval::point(p.t[i])))
}

/// The enclosure of the length-weighted covariance of the segments (the exact path's formula,
/// [`super::contact`]): sum L [(a a^T + b b^T)/3 + (a b^T + b a^T)/6] - (sum L) m m^T.
fn covariance(v: &[M3], segments: &[(usize, usize)], p: Precision) -> Option<[[Interval; 3]; 3]> {
    // With s = a + b: (a a^T + b b^T)/3 + (a b^T + b a^T)/6 = (s s^T + a a^T + b b^T)/6, and
    // m = s/2.
    let mut sum_l = zero(p);
    let mut per: Vec<(Interval, M3, [[Interval; 3]; 3])> = Vec::with_capacity(segments.len());
    for &(i, j) in segments {
        let (a, b) = (&v[i], &v[j]);
        let d = m_sub(b, a);
        let l = m_dot(&d, &d).sqrt();
        sum_l = sum_l.add(&l);
        let s: M3 = std::array::from_fn(|k| a[k].add(&b[k]));
        let q: [[Interval; 3]; 3] = std::array::from_fn(|r| {
            std::array::from_fn(|c| {
                if c < r {
                    zero(p)
                } else {
                    Interval::dot(
                        &[
                            (&s[r], &s[c], false),
                            (&a[r], &a[c], false),
                            (&b[r], &b[c], false),
                        ],
                        p,
                    )
                }
            })
        });
        per.push((l, s, q));
    }
    let sum_ls: M3 = std::array::from_fn(|r| {
        let terms: Vec<(&Interval, &Interval, bool)> =
            per.iter().map(|(l, s, _)| (l, &s[r], false)).collect();
        Interval::dot(&terms, p)
    });
    let (four, six) = (Interval::from_f64(4.0, p), Interval::from_f64(6.0, p));
    let four_l = sum_l.mul(&four);
    let mut out: [[Interval; 3]; 3] = std::array::from_fn(|_| std::array::from_fn(|_| zero(p)));
    for r in 0..3 {
        for c in r..3 {
            let terms: Vec<(&Interval, &Interval, bool)> =
                per.iter().map(|(l, _, q)| (l, &q[r][c], false)).collect();
            let lq = Interval::dot(&terms, p).div_positive(&six)?;
            let cc = sum_ls[r].mul(&sum_ls[c]).div_positive(&four_l)?;
            out[r][c] = lq.sub(&cc);
            out[c][r] = out[r][c].clone();
        }
    }
    Some(out)
}

/// The certified contact of the posed grains `a` and `b` (module documentation), with `k_n` the
/// pair's normal stiffness (for the rounded `k_n V_I`), and the level that certified an overlap.
pub fn lazy_contact(a: &Posed, b: &Posed, k_n: f64) -> (Lazy, usize) {
    let poly = match clip_all(a, b) {
        Clip::Empty => return (Lazy::Empty, 0),
        Clip::Uncertain => return (Lazy::Undecided(Stage::Combinatorics), 0),
        Clip::Solid(p) => p,
    };
    for (level, &bits) in LEVELS.iter().enumerate() {
        if let Some(o) = construct(a, b, &poly, k_n, Precision(bits)) {
            return (Lazy::Overlap(o), level);
        }
    }
    (Lazy::Undecided(Stage::Construction), LEVELS.len() - 1)
}

/// The certified separating-plane search: for grains whose intersection [`lazy_contact`] proved
/// empty, the candidate the exact search ([`super::contact::find_separating_plane`] on the exact
/// world shapes, `hint` first) returns, in the grains' local indices; `None` when not proved.
///
/// The exact search walks the candidates in the world shapes' canonical order (vertices sorted
/// lexicographically, faces by their loops) and returns the first that separates strictly. The
/// world order is proved from the vertex enclosures (every comparison decided); each candidate's
/// verdict is proved from the enclosures as in [`super::enclosure::hint_separates`]: certainly
/// failing candidates are passed, the first certainly strict one is the answer, and any candidate
/// whose verdict is uncertain (it might be weak or strict) stops the proof.
pub fn lazy_separation(a: &Posed, b: &Posed, hint: Option<&Candidate>) -> Option<Candidate> {
    let (oa, ob) = (WorldOrder::of(a)?, WorldOrder::of(b)?);
    let (pa, pb) = (a.world.planes(a.local), b.world.planes(b.local));
    let (va, vb) = (&a.world.vertices, &b.world.vertices);
    // Verdict of a candidate in local indices: Some(true) strict, Some(false) fails.
    let verdict = |c: &Candidate| -> Option<bool> {
        match c {
            Candidate::FaceA(f) => all_outside(pa.get(*f)?, vb),
            Candidate::FaceB(g) => all_outside(pb.get(*g)?, va),
            Candidate::Edges { a: ea, b: eb } => edge_verdict(va, vb, *ea, *eb),
        }
    };
    // A hint that names no candidate is the exact path's to report.
    let valid = |c: &Candidate| match c {
        Candidate::FaceA(f) => *f < pa.len(),
        Candidate::FaceB(g) => *g < pb.len(),
        Candidate::Edges { a: ea, b: eb } => {
            ea.0 < ea.1
                && eb.0 < eb.1
                && a.local.edges.binary_search(ea).is_ok()
                && b.local.edges.binary_search(eb).is_ok()
        }
    };
    let mut tried_hint = None;
    if let Some(h) = hint {
        if !valid(h) {
            return None;
        }
        match verdict(h)? {
            true => return Some(h.clone()),
            false => tried_hint = Some(h.clone()),
        }
    }
    let faces_a = oa.faces.iter().map(|&f| Candidate::FaceA(f));
    let faces_b = ob.faces.iter().map(|&g| Candidate::FaceB(g));
    for c in faces_a.chain(faces_b) {
        if Some(&c) == tried_hint.as_ref() {
            continue;
        }
        if verdict(&c)? {
            return Some(c);
        }
    }
    for ea in &oa.edges {
        for eb in &ob.edges {
            let c = Candidate::Edges { a: *ea, b: *eb };
            if Some(&c) == tried_hint.as_ref() {
                continue;
            }
            if verdict(&c)? {
                return Some(c);
            }
        }
    }
    None
}

/// A shape's world canonical order, proved from its vertex enclosures: faces (local indices) in
/// world face order, and edges in world edge order written as local pairs (smaller local index
/// first, as local candidates are).
struct WorldOrder {
    faces: Vec<usize>,
    edges: Vec<(usize, usize)>,
}

impl WorldOrder {
    fn of(p: &Posed) -> Option<WorldOrder> {
        let v = &p.world.vertices;
        let n = v.len();
        // Lexicographic comparison of enclosures: decided only when some coordinate separates
        // before any uncertain one.
        let cmp = |i: usize, j: usize| -> Option<Ordering> {
            for (x, y) in v[i].iter().zip(&v[j]) {
                if x.hi < y.lo {
                    return Some(Ordering::Less);
                }
                if x.lo > y.hi {
                    return Some(Ordering::Greater);
                }
                // Equal only when both are the same exact point.
                if !(x.lo == x.hi && y.lo == y.hi && x.lo == y.lo) {
                    return None;
                }
            }
            None
        };
        let mut order: Vec<usize> = (0..n).collect();
        let mut ok = true;
        order.sort_by(|&i, &j| {
            if i == j {
                return Ordering::Equal;
            }
            cmp(i, j).unwrap_or_else(|| {
                ok = false;
                Ordering::Equal
            })
        });
        // Every adjacent pair decided proves the whole order (a total order on distinct values).
        if !ok
            || order
                .windows(2)
                .any(|w| cmp(w[0], w[1]) != Some(Ordering::Less))
        {
            return None;
        }
        let mut rank = vec![0usize; n];
        for (r, &i) in order.iter().enumerate() {
            rank[i] = r;
        }
        let mut faces: Vec<(Vec<usize>, usize)> = p
            .shape
            .faces()
            .iter()
            .enumerate()
            .map(|(f, face)| {
                let mut c: Vec<usize> = face.corners.iter().map(|&i| rank[i]).collect();
                let k = (0..c.len()).min_by_key(|&i| c[i]).unwrap_or(0);
                c.rotate_left(k);
                (c, f)
            })
            .collect();
        faces.sort();
        let mut edges: Vec<((usize, usize), (usize, usize))> = super::contact::edges(p.shape)
            .into_iter()
            .map(|(i, j)| {
                let (x, y) = (rank[i], rank[j]);
                ((x.min(y), x.max(y)), (i, j))
            })
            .collect();
        edges.sort();
        Some(WorldOrder {
            faces: faces.into_iter().map(|(_, f)| f).collect(),
            edges: edges.into_iter().map(|(_, e)| e).collect(),
        })
    }
}

/// The verdict of a face plane of one grain against the other grain's vertices: strict when
/// every vertex is certainly outside, fails when one is certainly inside, `None` otherwise (the
/// plane's own grain is on it and inside, exactly).
fn all_outside(pl: &FPlane, others: &[V]) -> Option<bool> {
    let mut uncertain = false;
    for y in others {
        match side(pl, y) {
            -1 => return Some(false),
            0 => uncertain = true,
            _ => {}
        }
    }
    (!uncertain).then_some(true)
}

/// The verdict of the edge-edge candidate (local edges, each written smaller index first: the
/// direction of a world edge runs from its smaller world index, but a positive or negative
/// multiple of the normal gives the same plane, oriented afterwards).
fn edge_verdict(va: &[V], vb: &[V], ea: (usize, usize), eb: (usize, usize)) -> Option<bool> {
    let n = cross(&sub(&va[ea.1], &va[ea.0]), &sub(&vb[eb.1], &vb[eb.0]));
    let p = &va[ea.0];
    let sign = |y: &V| -> i8 {
        let s = dot(&n, &sub(y, p));
        if s.is_positive() {
            1
        } else if s.is_negative() {
            -1
        } else {
            0
        }
    };
    // A's side: both signs certain -> no candidate plane (fails); one sign -> orientation.
    let (mut below, mut above, mut uncertain) = (false, false, false);
    for (k, y) in va.iter().enumerate() {
        if k == ea.0 || k == ea.1 {
            continue;
        }
        match sign(y) {
            1 => above = true,
            -1 => below = true,
            _ => uncertain = true,
        }
        if below && above {
            return Some(false);
        }
    }
    if uncertain || !(below || above) {
        return None;
    }
    let a_side = if below { -1 } else { 1 };
    let mut unsure = false;
    for y in vb {
        let s = sign(y);
        if s == a_side {
            return Some(false);
        }
        if s == 0 {
            unsure = true;
        }
    }
    (!unsure).then_some(true)
}
