//! The equality check of the certified lazy contact against the exact path: seeded pairs of posed
//! grains, each computed both ways, every classification and every f64 bit compared.
//!
//! The pairs ([`pair`], a portable seeded stream) mix what the engine meets and what breaks
//! filters:
//! - random hulls of 8-30 points and clipped pieces of them (as crushing makes), at random
//!   rotations, from well apart to deeply overlapping;
//! - the same, moved by bisection on the distance to the last f64 step before the exact contact
//!   changes: poses 1 ulp apart, intersection volumes down to the cube of an ulp (1e-30 of the
//!   grain volume and below);
//! - cubes at exact quarter-turn rotations touching at a vertex, along an edge or over a face,
//!   with coplanar faces, or overlapping by one ulp;
//! - any of these scaled by 2^±990 (coordinates near 1e±298).
//!
//! A claim of the certified path is checked against [`contact`] on the exact world shapes:
//! `Empty` must be `Separated`, and a certified separating candidate (`lazy_separation`,
//! without a hint and with two) the exact search's; `Overlap` must be an overlap whose correctly rounded V_I,
//! k_n V_I, centroid and normal have the same bits. `Undecided` claims nothing and is counted.

use super::contact::{Candidate, ContactOutcome, contact};
use super::enclosure::{LocalEnclosure, WorldEnclosure};
use super::lazy::{Lazy, Posed, Stage, lazy_contact, lazy_separation};
use super::polyhedron::ConvexPolyhedron;
use crate::exact::exact_f64;
use crate::exact::rng::Xoshiro256StarStar;
use crate::exact::{Plane, Point, Precision, Rotation, rational_to_f64};
use rug::ops::Pow;
use rug::{Integer, Rational};

/// The kinds of pair in the stream.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Random pose and distance.
    Random,
    /// Bisected to the last f64 step before the contact changes.
    Boundary,
    /// Cubes touching, coplanar, or one ulp into each other.
    Cubes,
    /// Given by the caller (e.g. a golden case at the identity pose).
    Given,
}

/// Counts of a check.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct CheckCounts {
    /// Pairs checked.
    pub pairs: u64,
    /// Certified `Empty`, confirmed.
    pub empty: u64,
    /// Certified separating candidates (without a hint and with two hints), confirmed.
    pub separation: u64,
    /// Certified overlaps, every bit confirmed.
    pub overlap: u64,
    /// Left to the exact path after an uncertain sign.
    pub undecided_sign: u64,
    /// Left to the exact path after an uncertain rounding.
    pub undecided_rounding: u64,
    /// Exact outcomes: separated, touching, overlapping.
    pub exact: [u64; 3],
    /// Overlaps with V_I below 1e-30 of the smaller grain's volume (exact).
    pub tiny_overlaps: u64,
    /// Pairs scaled by 2^±990.
    pub extreme_scale: u64,
    /// Pairs of kind [`Kind::Random`], and how many of them the certified path decided.
    pub random: [u64; 2],
    /// Disagreements, described (empty when the certified path is right).
    pub mismatches: Vec<String>,
}

impl CheckCounts {
    /// Adds `o`.
    pub fn add(&mut self, o: CheckCounts) {
        self.pairs += o.pairs;
        self.empty += o.empty;
        self.separation += o.separation;
        self.overlap += o.overlap;
        self.undecided_sign += o.undecided_sign;
        self.undecided_rounding += o.undecided_rounding;
        for k in 0..3 {
            self.exact[k] += o.exact[k];
        }
        self.tiny_overlaps += o.tiny_overlaps;
        self.extreme_scale += o.extreme_scale;
        self.random[0] += o.random[0];
        self.random[1] += o.random[1];
        self.mismatches.extend(o.mismatches);
    }
}

struct Rng(Xoshiro256StarStar);

impl Rng {
    /// Uniform in [0, 1), 53 bits.
    fn unit(&mut self) -> f64 {
        self.0.next_bits(53) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn below(&mut self, n: u64) -> u64 {
        self.0.next_u64() % n
    }
    fn quaternion(&mut self) -> [f64; 4] {
        let q: [f64; 4] = std::array::from_fn(|_| self.range(-1.0, 1.0));
        let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
        if n < 1e-3 {
            [1.0, 0.0, 0.0, 0.0]
        } else {
            q.map(|x| x / n)
        }
    }
    fn direction(&mut self) -> [f64; 3] {
        loop {
            let d: [f64; 3] = std::array::from_fn(|_| self.range(-1.0, 1.0));
            let n = d.iter().map(|x| x * x).sum::<f64>().sqrt();
            if n > 0.1 && n <= 1.0 {
                return d.map(|x| x / n);
            }
        }
    }
}

/// A random grain of radius about 0.05: mostly the intersection of 10-24 random tangent
/// half-spaces of an ellipsoid (simple vertices, like Voronoi cells), sometimes the hull of 8-30
/// points on it (vertices of degree 4-8: the certified path leaves planes through a vertex to
/// the exact path), and sometimes a piece of either cut by a random plane through its interior.
fn shape(rng: &mut Rng) -> ConvexPolyhedron {
    loop {
        let aspect = [
            rng.range(0.6, 1.4),
            rng.range(0.6, 1.4),
            rng.range(0.6, 1.4),
        ];
        let made = if rng.below(5) == 0 {
            let n = 8 + rng.below(23) as usize;
            let pts: Vec<Point> = (0..n)
                .map(|_| {
                    let d = rng.direction();
                    let r = 0.05 * rng.range(0.7, 1.0);
                    let c: [Rational; 3] = std::array::from_fn(|k| exact_f64(d[k] * r * aspect[k]));
                    Point::from_rationals(&c)
                })
                .collect();
            ConvexPolyhedron::from_points(&pts).ok()
        } else {
            let n = 10 + rng.below(15) as usize;
            let planes: Vec<[Rational; 4]> = (0..n)
                .map(|_| {
                    let d = rng.direction();
                    let r = 0.05 * rng.range(0.7, 1.0);
                    // Coefficients on a 2^-12 grid: small exact rationals, fast exact checks.
                    let grid = |x: f64| (x * 4096.0).round() / 4096.0;
                    let u: [f64; 3] = std::array::from_fn(|k| grid(d[k] / aspect[k]));
                    [
                        exact_f64(u[0]),
                        exact_f64(u[1]),
                        exact_f64(u[2]),
                        exact_f64(-grid(r)),
                    ]
                })
                .collect();
            ConvexPolyhedron::from_halfspaces(&planes).ok()
        };
        let Some(p) = made else {
            continue;
        };
        if p.faces().len() < 4 {
            continue;
        }
        if rng.below(4) == 0 {
            let d = rng.direction();
            let off = rng.range(-0.02, 0.02);
            let c = [
                exact_f64(d[0]),
                exact_f64(d[1]),
                exact_f64(d[2]),
                exact_f64(off),
            ];
            if let Some(plane) = Plane::from_rationals(&c) {
                if let (Some(piece), _) = p.clip(&plane) {
                    return piece;
                }
            }
        }
        return p;
    }
}

/// A cube of side 2^-4 centred at the origin.
fn cube() -> ConvexPolyhedron {
    let h = Rational::from((1, 32));
    let pts: Vec<Point> = (0..8)
        .map(|i| {
            let c: [Rational; 3] = std::array::from_fn(|k| {
                if (i >> k) & 1 == 1 {
                    h.clone()
                } else {
                    Rational::from(-&h)
                }
            });
            Point::from_rationals(&c)
        })
        .collect();
    ConvexPolyhedron::from_points(&pts).expect("a cube")
}

/// `p` scaled by 2^e (exact).
fn scaled(p: &ConvexPolyhedron, e: i32) -> ConvexPolyhedron {
    let s = if e >= 0 {
        Rational::from(Integer::from(1) << e as u32)
    } else {
        Rational::from((Integer::from(1), Integer::from(1) << (-e) as u32))
    };
    let pts: Vec<Point> = p
        .vertices()
        .iter()
        .map(|v| Point::from_rationals(&v.coords().map(|x| x * &s)))
        .collect();
    ConvexPolyhedron::from_points(&pts).expect("a scaled hull")
}

/// One posed pair: shapes, quaternions, translations.
pub struct Pair {
    /// Local shapes.
    pub shapes: [ConvexPolyhedron; 2],
    /// Quaternions.
    pub q: [[f64; 4]; 2],
    /// Translations.
    pub t: [[f64; 3]; 2],
    /// What kind of pair.
    pub kind: Kind,
    /// Scaled by 2^±990.
    pub extreme: bool,
}

/// Classifies with the certified path only: Some(true) overlap, Some(false) empty.
fn quick(
    shapes: &[ConvexPolyhedron; 2],
    l: &[LocalEnclosure; 2],
    q: [[f64; 4]; 2],
    t: [[f64; 3]; 2],
) -> Option<bool> {
    let w0 = WorldEnclosure::new(&l[0], q[0], t[0])?;
    let w1 = WorldEnclosure::new(&l[1], q[1], t[1])?;
    let a = posed(&shapes[0], &l[0], &w0, q[0], t[0]);
    let b = posed(&shapes[1], &l[1], &w1, q[1], t[1]);
    match lazy_contact(&a, &b, 1.0).0 {
        Lazy::Empty => Some(false),
        Lazy::Overlap(_) | Lazy::Undecided(Stage::Construction) => Some(true),
        Lazy::Undecided(Stage::Combinatorics) => None,
    }
}

fn posed<'a>(
    shape: &'a ConvexPolyhedron,
    local: &'a LocalEnclosure,
    world: &'a WorldEnclosure,
    q: [f64; 4],
    t: [f64; 3],
) -> Posed<'a> {
    Posed {
        shape,
        local,
        world,
        q,
        t,
    }
}

/// Pair number `i` of the stream of `seed`.
pub fn pair(seed: u64, i: u64) -> Pair {
    let mut rng = Rng(Xoshiro256StarStar::seed_from_u64(
        crate::exact::rng::splitmix64_output(seed, i),
    ));
    let kind = match rng.below(10) {
        0..=5 => Kind::Random,
        6..=8 => Kind::Boundary,
        _ => Kind::Cubes,
    };
    let mut p = match kind {
        Kind::Cubes => cubes(&mut rng),
        _ => {
            let shapes = [shape(&mut rng), shape(&mut rng)];
            let q = [rng.quaternion(), rng.quaternion()];
            let ta: [f64; 3] = std::array::from_fn(|_| rng.range(-0.1, 0.1));
            let dir = rng.direction();
            let at =
                |d: f64| -> [[f64; 3]; 2] { [ta, std::array::from_fn(|k| ta[k] + d * dir[k])] };
            let t = if kind == Kind::Random {
                at(rng.range(0.0, 0.1))
            } else {
                // Bisection between an overlapping and a disjoint distance.
                let l = [
                    LocalEnclosure::of(&shapes[0]),
                    LocalEnclosure::of(&shapes[1]),
                ];
                let (mut lo, mut hi) = (0.0f64, 0.2f64);
                let mut last = at(hi);
                for _ in 0..80 {
                    let mid = lo + (hi - lo) / 2.0;
                    if mid <= lo || mid >= hi {
                        break;
                    }
                    match quick(&shapes, &l, q, at(mid)) {
                        Some(true) => lo = mid,
                        Some(false) => hi = mid,
                        None => {
                            last = at(mid);
                            break;
                        }
                    }
                    last = if rng.below(2) == 0 { at(lo) } else { at(hi) };
                }
                last
            };
            Pair {
                shapes,
                q,
                t,
                kind,
                extreme: false,
            }
        }
    };
    if rng.below(20) == 0 {
        let e = if rng.below(2) == 0 { 990 } else { -990 };
        let f = 2f64.powi(e);
        p.shapes = [scaled(&p.shapes[0], e), scaled(&p.shapes[1], e)];
        p.t = p.t.map(|t| t.map(|x| x * f));
        p.extreme = true;
    }
    p
}

fn cubes(rng: &mut Rng) -> Pair {
    let s = 1.0 / 16.0;
    // Exact quarter turns about x, y or z (unnormalised: exact rotations all the same).
    let turns = [
        [1.0, 0.0, 0.0, 0.0],
        [1.0, 1.0, 0.0, 0.0],
        [1.0, 0.0, 1.0, 0.0],
        [1.0, 0.0, 0.0, 1.0],
    ];
    let q = [turns[rng.below(4) as usize], turns[rng.below(4) as usize]];
    let offsets: [[f64; 3]; 6] = [
        [s, 0.0, 0.0],
        [s, s, 0.0],
        [s, s, s],
        [s / 2.0, 0.0, 0.0],
        [s, s / 3.0, s / 5.0],
        [s - s * f64::EPSILON / 2.0, s / 7.0, 0.0],
    ];
    let off = offsets[rng.below(6) as usize];
    let ta: [f64; 3] = std::array::from_fn(|_| (rng.below(64) as f64 - 32.0) / 64.0);
    Pair {
        shapes: [cube(), cube()],
        q,
        t: [ta, std::array::from_fn(|k| ta[k] + off[k])],
        kind: Kind::Cubes,
        extreme: false,
    }
}

/// Checks one pair (module documentation), `k_n` the stiffness for k_n V_I.
pub fn check_pair(p: &Pair, k_n: f64, prec: Precision, name: &str) -> CheckCounts {
    let mut c = CheckCounts {
        pairs: 1,
        extreme_scale: u64::from(p.extreme),
        ..CheckCounts::default()
    };
    let l = [
        LocalEnclosure::of(&p.shapes[0]),
        LocalEnclosure::of(&p.shapes[1]),
    ];
    let (Some(w0), Some(w1)) = (
        WorldEnclosure::new(&l[0], p.q[0], p.t[0]),
        WorldEnclosure::new(&l[1], p.q[1], p.t[1]),
    ) else {
        c.mismatches
            .push(format!("{name}: no enclosure of a finite pose"));
        return c;
    };
    let a = posed(&p.shapes[0], &l[0], &w0, p.q[0], p.t[0]);
    let b = posed(&p.shapes[1], &l[1], &w1, p.q[1], p.t[1]);
    let (lazy, _) = lazy_contact(&a, &b, k_n);
    if p.kind == Kind::Random {
        c.random[0] += 1;
        c.random[1] += u64::from(matches!(lazy, Lazy::Empty | Lazy::Overlap(_)));
    }
    let world = |k: usize| {
        let r = Rotation::from_f64_quaternion(p.q[k]).expect("finite");
        p.shapes[k].rigid_image_mapped(&r, &p.t[k].map(exact_f64))
    };
    let ((wa, va, fa), (wb, vb, fb)) = (world(0), world(1));
    let to_world = |c: &Candidate| match c {
        Candidate::FaceA(f) => Candidate::FaceA(fa[*f]),
        Candidate::FaceB(g) => Candidate::FaceB(fb[*g]),
        Candidate::Edges { a: ea, b: eb } => {
            let (x, y) = (va[ea.0], va[ea.1]);
            let (u, w) = (vb[eb.0], vb[eb.1]);
            Candidate::Edges {
                a: (x.min(y), x.max(y)),
                b: (u.min(w), u.max(w)),
            }
        }
    };
    let exact_contact = match contact(&wa, &wb, None, prec) {
        Ok(x) => x,
        Err(e) => {
            c.mismatches
                .push(format!("{name}: exact contact failed: {e}"));
            return c;
        }
    };
    let mut bad = |m: String| c.mismatches.push(format!("{name}: {m}"));
    match &exact_contact.outcome {
        ContactOutcome::Separated(_) => c.exact[0] += 1,
        ContactOutcome::Touching { .. } => c.exact[1] += 1,
        ContactOutcome::Overlap(_) => c.exact[2] += 1,
    }
    match (lazy, &exact_contact.outcome) {
        (Lazy::Empty, ContactOutcome::Separated(sp)) => {
            c.empty += 1;
            // The certified separating candidate, without a hint and with one.
            let hints = [
                None,
                Some(Candidate::FaceB(p.shapes[1].faces().len() - 1)),
                Some(Candidate::Edges {
                    a: super::contact::edges(&p.shapes[0])[0],
                    b: super::contact::edges(&p.shapes[1])[1],
                }),
            ];
            for h in &hints {
                let Some(found) = lazy_separation(&a, &b, h.as_ref()) else {
                    continue;
                };
                let want = if h.is_none() {
                    sp.candidate.clone()
                } else {
                    match contact(&wa, &wb, h.as_ref().map(to_world), prec).map(|x| x.outcome) {
                        Ok(ContactOutcome::Separated(q)) => q.candidate,
                        other => {
                            bad(format!("exact contact with hint {h:?}: {other:?}"));
                            continue;
                        }
                    }
                };
                if to_world(&found) == want {
                    c.separation += 1;
                } else {
                    bad(format!(
                        "hint {h:?}: certified candidate {found:?} (world {:?}) != exact {want:?}",
                        to_world(&found)
                    ));
                }
            }
        }
        (Lazy::Empty, other) => bad(format!("certified empty, exact {other:?}")),
        (Lazy::Overlap(o), ContactOutcome::Overlap(e)) => {
            let kn = exact_f64(k_n);
            let want = (
                rational_to_f64(&e.volume),
                rational_to_f64(&Rational::from(&kn * &e.volume)),
                e.contact_point.clone().map(|x| rational_to_f64(&x)),
                e.normal_f64,
            );
            let bits = |x: f64| x.to_bits();
            if bits(o.volume) != bits(want.0)
                || bits(o.f_n) != bits(want.1)
                || o.point.map(bits) != want.2.map(bits)
                || o.normal.map(bits) != want.3.map(bits)
            {
                bad(format!(
                    "certified (V {:e}, F {:e}, point {:?}, normal {:?}) != exact (V {:e}, F {:e}, point {:?}, normal {:?})",
                    o.volume, o.f_n, o.point, o.normal, want.0, want.1, want.2, want.3
                ));
            } else {
                c.overlap += 1;
            }
        }
        (Lazy::Overlap(_), _) => bad("certified overlap, exact not an overlap".into()),
        (Lazy::Undecided(Stage::Combinatorics), _) => c.undecided_sign += 1,
        (Lazy::Undecided(Stage::Construction), _) => c.undecided_rounding += 1,
    }
    if let ContactOutcome::Overlap(e) = &exact_contact.outcome {
        let smaller = p.shapes[0]
            .volume_centroid()
            .0
            .min(p.shapes[1].volume_centroid().0);
        if Rational::from(&e.volume * Integer::from(10).pow(30)) < smaller {
            c.tiny_overlaps += 1;
        }
    }
    c
}

/// Checks pairs `from..to` of the stream of `seed`, calling `progress(done)` now and then.
pub fn check_range(
    seed: u64,
    from: u64,
    to: u64,
    prec: Precision,
    mut progress: impl FnMut(u64),
) -> CheckCounts {
    let mut total = CheckCounts::default();
    for i in from..to {
        let p = pair(seed, i);
        let k_n = 1e9 * (1.0 + (i % 7) as f64 / 3.0);
        total.add(check_pair(
            &p,
            k_n,
            prec,
            &format!("pair {i} of seed {seed}"),
        ));
        if (i - from + 1) % 100 == 0 {
            progress(i - from + 1);
        }
    }
    total
}
