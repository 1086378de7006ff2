//! A certified f64 filter for the separating-plane search of moving grains: outward-rounded
//! enclosures of the exact world vertices of a rigid image, their boxes, and a test that proves a
//! hint candidate strictly separates two grains without forming their exact world shapes.
//!
//! **What is proved.** For grains A and B given as local shapes and rigid motions
//! `x -> R(q) x + t` (f64 quaternion q at its exact value, f64 translation t, the motion of
//! [`ConvexPolyhedron::rigid_image_mapped`]), [`hint_separates`] returns true only when the exact
//! [`super::contact::contact`] of the exact world shapes, given this hint (mapped to world
//! indices), returns `Separated` with this very candidate. It does so by proving, with
//! [`F64Interval`] arithmetic (rigorous, see [`crate::exact::f64_interval`]), the exact predicate
//! values the exact search evaluates for the hint, which it tries first
//! ([`super::contact::find_separating_plane`]):
//! - `FaceA(f)`: the plane is A's face f (A on it, below); every vertex of B strictly above.
//! - `FaceB(g)`: B's face g flipped (B on it, above); every vertex of A strictly below.
//! - `Edges`: the plane through A's vertex i with normal a positive multiple of
//!   `(A_i2 - A_i) x (B_j2 - B_j)`; every other vertex of A strictly on one side (which fixes the
//!   exact orientation), every vertex of B strictly on the other.
//!
//! Each is the exact verdict `Strict` ([`super::contact`]: A <= 0 <= B, B or A off the plane), so
//! the exact search returns the hint, and a strict separation excludes a solid intersection, so
//! `contact` does not report an overlap. The hint must also be valid (indices in range, edges
//! written sorted and edges of the shapes), which is checked on the local shape: a rigid image
//! has the same combinatorics. Anything not proved returns false: the caller runs the exact code.
//! No tolerance is involved: a pair at any distance, also touching or 1e-15 apart, is either
//! proved or left to the exact code.

use super::broad_phase::Aabb;
use super::contact::{Candidate, edges};
use super::polyhedron::ConvexPolyhedron;
use crate::exact::Precision;
use crate::exact::dd::Dd;
use crate::exact::f64_interval::{F64Interval, cross, dot, rotation_enclosure, sub};
use crate::exact::interval::Interval;
use rug::Rational;
use std::ops::Add;

type V = [F64Interval; 3];

/// Enclosures of the exact data of a local shape (computed once per shape).
#[derive(Clone, Debug)]
pub struct LocalEnclosure {
    vertices: Vec<V>,
    /// Per face: an enclosure of a positive multiple of its outward normal, and one corner.
    pub(crate) faces: Vec<(V, usize)>,
    pub(crate) edges: Vec<(usize, usize)>,
    /// The exact centroid.
    pub(crate) centroid: V,
    /// MPFR enclosures at [`super::lazy::LEVELS`]`[0]` bits of the exact vertices and of the face
    /// planes' integer coefficients (the certified contact's first MPFR level; once per shape).
    pub(crate) mpfr_vertices: Vec<[Interval; 3]>,
    pub(crate) mpfr_planes: Vec<[Interval; 4]>,
    /// Double-double balls of the same, the planes scaled by
    /// 2^-[`crate::exact::Plane::normal_bits`] (the certified contact's first level); `None`
    /// when a value is beyond the f64 range.
    pub(crate) dd_vertices: Option<Vec<[Dd; 3]>>,
    pub(crate) dd_planes: Option<Vec<[Dd; 4]>>,
}

/// A face plane's coefficients scaled by 2^-[`crate::exact::Plane::normal_bits`] (positive: the
/// same plane and direction; every use is homogeneous in them), so that huge integers stay in the
/// f64 range.
fn scaled_coefficients(plane: &crate::exact::Plane) -> [Rational; 4] {
    let (c, bits) = (plane.coefficients(), plane.normal_bits());
    std::array::from_fn(|k| Rational::from(&c[k]) >> bits)
}

impl LocalEnclosure {
    /// The enclosures of `p`'s vertices and face normals, and its sorted edges.
    pub fn of(p: &ConvexPolyhedron) -> LocalEnclosure {
        let vertices = p
            .vertices()
            .iter()
            .map(|v| v.coords().map(|x| F64Interval::from_rational(&x)))
            .collect();
        let faces = p
            .faces()
            .iter()
            .map(|f| {
                let c = scaled_coefficients(&f.plane);
                let n = std::array::from_fn(|k| F64Interval::from_rational(&c[k]));
                (n, f.corners[0])
            })
            .collect();
        let centroid = p
            .volume_centroid()
            .1
            .map(|x| F64Interval::from_rational(&x));
        let bits = Precision(super::lazy::LEVELS[0]);
        let mpfr_vertices = p
            .vertices()
            .iter()
            .map(|v| {
                let h = v.homogeneous();
                std::array::from_fn(|k| Interval::from_ratio(&h[k], &h[3], bits))
            })
            .collect();
        let mpfr_planes = p
            .faces()
            .iter()
            .map(|f| {
                let c = f.plane.coefficients();
                std::array::from_fn(|k| Interval::from_integer(&c[k], bits))
            })
            .collect();
        let dd_vertices = p
            .vertices()
            .iter()
            .map(|v| {
                let h = v.homogeneous();
                let c = [0, 1, 2].map(|k| Dd::from_ratio(&h[k], &h[3]));
                Some([c[0]?, c[1]?, c[2]?])
            })
            .collect();
        let dd_planes = p
            .faces()
            .iter()
            .map(|f| {
                let c = scaled_coefficients(&f.plane);
                let d = [0, 1, 2, 3].map(|k| Dd::from_rational(&c[k]));
                Some([d[0]?, d[1]?, d[2]?, d[3]?])
            })
            .collect();
        LocalEnclosure {
            vertices,
            faces,
            edges: edges(p),
            centroid,
            mpfr_vertices,
            mpfr_planes,
            dd_vertices,
            dd_planes,
        }
    }
}

/// Enclosures of the exact world vertices of a local shape under a rigid motion.
#[derive(Clone, Debug)]
pub struct WorldEnclosure {
    pub(crate) rotation: [[F64Interval; 3]; 3],
    pub(crate) vertices: Vec<V>,
    /// A box containing the exact world shape (possibly larger than the exact [`Aabb::of`] by
    /// the enclosure widths: a superset of its candidate pairs).
    pub aabb: Aabb,
    /// The world face planes, formed on first use ([`WorldEnclosure::planes`]).
    planes: std::cell::OnceCell<Vec<WorldPlane>>,
}

/// Enclosure of a world face plane: `n . (y - c) = 0` with n a positive multiple of the outward
/// normal, c a corner, and `h = n . c`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct WorldPlane {
    pub(crate) n: V,
    pub(crate) c: V,
    pub(crate) h: F64Interval,
}

fn apply(r: &[[F64Interval; 3]; 3], x: &V) -> V {
    std::array::from_fn(|i| dot(&r[i], x))
}

impl WorldEnclosure {
    /// The enclosure of the image `R(q) x + t` of `local` (`None` for a non-finite or zero q, or a
    /// non-finite t).
    pub fn new(local: &LocalEnclosure, q: [f64; 4], t: [f64; 3]) -> Option<WorldEnclosure> {
        let rotation = rotation_enclosure(q)?;
        if t.iter().any(|x| !x.is_finite()) {
            return None;
        }
        let t = t.map(F64Interval::point);
        let vertices: Vec<V> = local
            .vertices
            .iter()
            .map(|x| {
                let y = apply(&rotation, x);
                std::array::from_fn(|k| y[k].add(t[k]))
            })
            .collect();
        let mut min = [f64::INFINITY; 3];
        let mut max = [f64::NEG_INFINITY; 3];
        for v in &vertices {
            for k in 0..3 {
                // f64::min/max ignore a NaN end; keep it visible instead (the box then touches
                // everything, which is safe).
                min[k] = if v[k].lo.is_nan() {
                    f64::NEG_INFINITY
                } else {
                    min[k].min(v[k].lo)
                };
                max[k] = if v[k].hi.is_nan() {
                    f64::INFINITY
                } else {
                    max[k].max(v[k].hi)
                };
            }
        }
        Some(WorldEnclosure {
            rotation,
            vertices,
            aabb: Aabb { min, max },
            planes: std::cell::OnceCell::new(),
        })
    }

    /// The world face planes of the shape whose local enclosure is `local` (formed once).
    pub(crate) fn planes(&self, local: &LocalEnclosure) -> &[WorldPlane] {
        self.planes.get_or_init(|| {
            local
                .faces
                .iter()
                .map(|(n_local, corner)| {
                    let n = apply(&self.rotation, n_local);
                    let c = self.vertices[*corner];
                    WorldPlane {
                        n,
                        c,
                        h: dot(&n, &c),
                    }
                })
                .collect()
        })
    }
}

/// Every point of `pts` certainly strictly above the plane through `p` with normal `n`.
fn all_above(n: &V, p: &V, pts: &[V]) -> bool {
    pts.iter().all(|y| dot(n, &sub(y, p)).is_positive())
}

/// Proves that the hint candidate (local indices of A and B) strictly separates the exact world
/// shapes, so that the exact contact returns `Separated` with it (module documentation); false
/// when not proved.
pub fn hint_separates(
    la: &LocalEnclosure,
    wa: &WorldEnclosure,
    lb: &LocalEnclosure,
    wb: &WorldEnclosure,
    hint: &Candidate,
) -> bool {
    match hint {
        Candidate::FaceA(f) => {
            let Some((n, corner)) = la.faces.get(*f) else {
                return false;
            };
            let n = apply(&wa.rotation, n);
            all_above(&n, &wa.vertices[*corner], &wb.vertices)
        }
        Candidate::FaceB(g) => {
            let Some((n, corner)) = lb.faces.get(*g) else {
                return false;
            };
            let n = apply(&wb.rotation, n);
            all_above(&n, &wb.vertices[*corner], &wa.vertices)
        }
        Candidate::Edges { a: ea, b: eb } => {
            if ea.0 >= ea.1
                || eb.0 >= eb.1
                || la.edges.binary_search(ea).is_err()
                || lb.edges.binary_search(eb).is_err()
            {
                return false;
            }
            let (va, vb) = (&wa.vertices, &wb.vertices);
            let n = cross(&sub(&va[ea.1], &va[ea.0]), &sub(&vb[eb.1], &vb[eb.0]));
            let p = &va[ea.0];
            let mut side = 0i8;
            for (k, x) in va.iter().enumerate() {
                if k == ea.0 || k == ea.1 {
                    continue; // exactly on the plane
                }
                let s = dot(&n, &sub(x, p));
                let sk = if s.is_positive() {
                    1
                } else if s.is_negative() {
                    -1
                } else {
                    return false;
                };
                if side == 0 {
                    side = sk;
                } else if side != sk {
                    return false;
                }
            }
            if side == 0 {
                return false;
            }
            vb.iter().all(|y| {
                let s = dot(&n, &sub(y, p));
                if side < 0 {
                    s.is_positive()
                } else {
                    s.is_negative()
                }
            })
        }
    }
}
