//! Exact half-space intersection and clipping: [`ConvexPolyhedron::from_halfspaces`] and
//! [`ConvexPolyhedron::clip`].
//!
//! Both rest on one exact operation, cutting a polyhedron by a plane: the signs of the plane at
//! the vertices decide everything (no tolerance); new vertices are the exact crossings of edges
//! with strictly opposite signs; the cut face is ordered by the exact 2D hull in its plane.

use super::polyhedron::{ConvexPolyhedron, convex_loop};
use crate::exact::{Plane, Point};
use rug::{Integer, Rational};
use std::cmp::Ordering;
use std::collections::HashMap;

/// Why a half-space intersection has no polyhedron. Precedence: `Empty`, then `Unbounded`, then
/// `Flat`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HalfspaceError {
    /// No point satisfies every inequality.
    Empty,
    /// Non-empty and unbounded (possibly also flat).
    Unbounded,
    /// Non-empty and bounded, with zero volume (a polygon, segment or point).
    Flat,
}

impl std::fmt::Display for HalfspaceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            HalfspaceError::Empty => "empty: no point satisfies every half-space",
            HalfspaceError::Unbounded => "unbounded intersection",
            HalfspaceError::Flat => "flat: the intersection has zero volume",
        })
    }
}

impl std::error::Error for HalfspaceError {}

/// A polyhedron under construction: faces index into `vertices`.
#[derive(Clone)]
struct Shape {
    vertices: Vec<Point>,
    faces: Vec<(Plane, Vec<usize>)>,
}

enum Cut {
    /// Every vertex is on the kept side (or on the plane).
    Unchanged,
    /// The plane passes through the interior.
    Through(Shape),
    /// Nothing of positive volume is kept: the vertices on the plane (possibly none).
    OnPlane(Vec<Point>),
}

impl Shape {
    fn of(p: &ConvexPolyhedron) -> Shape {
        Shape {
            vertices: p.vertices().to_vec(),
            faces: p
                .faces()
                .iter()
                .map(|f| (f.plane.clone(), f.corners.clone()))
                .collect(),
        }
    }

    /// Keeps the part with `plane <= 0`.
    fn cut(&self, plane: &Plane) -> Cut {
        let values: Vec<Integer> = self.vertices.iter().map(|v| plane.value(v)).collect();
        let sign: Vec<Ordering> = values.iter().map(|x| x.cmp0()).collect();
        if !sign.contains(&Ordering::Greater) {
            return Cut::Unchanged;
        }
        if !sign.contains(&Ordering::Less) {
            let on = (0..self.vertices.len())
                .filter(|&i| sign[i] == Ordering::Equal)
                .map(|i| self.vertices[i].clone())
                .collect();
            return Cut::OnPlane(on);
        }
        let mut vertices: Vec<Point> = Vec::new();
        let mut remap = vec![usize::MAX; self.vertices.len()];
        let mut cap: Vec<usize> = Vec::new();
        for i in 0..self.vertices.len() {
            if sign[i] != Ordering::Greater {
                remap[i] = vertices.len();
                if sign[i] == Ordering::Equal {
                    cap.push(vertices.len());
                }
                vertices.push(self.vertices[i].clone());
            }
        }
        let mut crossings: HashMap<(usize, usize), usize> = HashMap::new();
        let mut faces = Vec::with_capacity(self.faces.len() + 1);
        for (fp, corners) in &self.faces {
            let n = corners.len();
            let mut out = Vec::with_capacity(n + 1);
            for k in 0..n {
                let (a, b) = (corners[k], corners[(k + 1) % n]);
                if sign[a] != Ordering::Greater {
                    out.push(remap[a]);
                }
                if sign[a] != Ordering::Equal && sign[b] != Ordering::Equal && sign[a] != sign[b] {
                    let key = (a.min(b), a.max(b));
                    let idx = *crossings.entry(key).or_insert_with(|| {
                        let (p, q) = (key.0, key.1);
                        vertices.push(Point::crossing(
                            &self.vertices[p],
                            &values[p],
                            &self.vertices[q],
                            &values[q],
                        ));
                        cap.push(vertices.len() - 1);
                        vertices.len() - 1
                    });
                    out.push(idx);
                }
            }
            if out.len() >= 3 {
                faces.push((fp.clone(), out));
            }
        }
        let refs: Vec<&Point> = cap.iter().map(|&i| &vertices[i]).collect();
        let order = convex_loop(plane, &refs);
        let cap_loop: Vec<usize> = order.into_iter().map(|k| cap[k]).collect();
        faces.push((plane.clone(), cap_loop));
        Cut::Through(Shape { vertices, faces })
    }

    fn into_polyhedron(self) -> ConvexPolyhedron {
        ConvexPolyhedron::from_parts(self.vertices, self.faces)
    }
}

/// The convex hull of a flat (dimension <= 2) point set, reduced to its extreme points, sorted
/// lexicographically.
fn reduce_flat(mut pts: Vec<Point>) -> Vec<Point> {
    pts.sort_by(|a, b| a.cmp_lex(b));
    pts.dedup();
    if pts.len() <= 2 {
        return pts;
    }
    let plane = (2..pts.len()).find_map(|i| Plane::through(&pts[0], &pts[1], &pts[i]));
    match plane {
        // Collinear: the two lexicographic extremes are the segment's ends.
        None => vec![pts[0].clone(), pts[pts.len() - 1].clone()],
        Some(plane) => {
            let refs: Vec<&Point> = pts.iter().collect();
            let mut corners: Vec<Point> = convex_loop(&plane, &refs)
                .into_iter()
                .map(|k| pts[k].clone())
                .collect();
            corners.sort_by(|a, b| a.cmp_lex(b));
            corners
        }
    }
}

/// Keeps the part of a flat convex set (given by its points) with `plane <= 0`.
fn cut_flat(pts: &[Point], plane: &Plane) -> Vec<Point> {
    let values: Vec<Integer> = pts.iter().map(|p| plane.value(p)).collect();
    let mut out: Vec<Point> = Vec::new();
    for (i, p) in pts.iter().enumerate() {
        if values[i] <= 0 {
            out.push(p.clone());
        }
    }
    for i in 0..pts.len() {
        for j in 0..pts.len() {
            if values[i] < 0 && values[j] > 0 {
                out.push(Point::crossing(&pts[i], &values[i], &pts[j], &values[j]));
            }
        }
    }
    reduce_flat(out)
}

/// What is left after cutting by a sequence of planes.
enum Remainder {
    /// A solid.
    Solid(Shape),
    /// Nothing of positive volume: the extreme points of what is left (none: nothing is).
    Flat(Vec<Point>),
}

/// Cuts `shape` by every plane in turn (keeping `plane <= 0`), continuing in the flat (point-set)
/// representation once nothing of positive volume is left.
fn cut_all<'a>(mut shape: Shape, planes: impl IntoIterator<Item = &'a Plane>) -> Remainder {
    let mut planes = planes.into_iter();
    for p in planes.by_ref() {
        match shape.cut(p) {
            Cut::Unchanged => {}
            Cut::Through(s) => shape = s,
            Cut::OnPlane(pts) => {
                let mut pts = reduce_flat(pts);
                for p in planes.by_ref() {
                    if pts.is_empty() {
                        break;
                    }
                    pts = cut_flat(&pts, p);
                }
                return Remainder::Flat(pts);
            }
        }
    }
    Remainder::Solid(shape)
}

/// The intersection of two convex polyhedra.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Intersection {
    /// A polyhedron of positive volume.
    Solid(ConvexPolyhedron),
    /// A set of zero volume, by its extreme points (1: a point, 2: a segment, more: a polygon),
    /// sorted lexicographically.
    Flat(Vec<Point>),
    /// No common point.
    Empty,
}

/// The axis-aligned cube `[-b, b]^3`.
fn cube(b: &Integer) -> (ConvexPolyhedron, Vec<Plane>) {
    let mut vertices = Vec::new();
    for i in 0..8 {
        let s = |bit: usize| {
            if i >> bit & 1 == 1 {
                b.clone()
            } else {
                Integer::from(-b)
            }
        };
        vertices.push(Point::from_homogeneous([s(0), s(1), s(2), Integer::from(1)]).unwrap());
    }
    let mut planes = Vec::new();
    let mut faces = Vec::new();
    for axis in 0..3 {
        for sign in [-1i32, 1] {
            let mut c = [0, 0, 0].map(Integer::from);
            c[axis] = Integer::from(sign);
            let plane =
                Plane::from_integers([c[0].clone(), c[1].clone(), c[2].clone(), Integer::from(-b)])
                    .unwrap();
            let on: Vec<usize> = (0..8)
                .filter(|&v| plane.side(&vertices[v]) == Ordering::Equal)
                .collect();
            let refs: Vec<&Point> = on.iter().map(|&i| &vertices[i]).collect();
            let l = convex_loop(&plane, &refs)
                .into_iter()
                .map(|k| on[k])
                .collect();
            faces.push((plane.clone(), l));
            planes.push(plane);
        }
    }
    (ConvexPolyhedron::from_parts(vertices, faces), planes)
}

impl ConvexPolyhedron {
    /// The exact intersection of the half-spaces `a x + b y + c z + d <= 0`.
    ///
    /// A plane with `a = b = c = 0` keeps everything when `d <= 0` and nothing when `d > 0`;
    /// rational coefficients are scaled to primitive integers first (same half-space).
    ///
    /// Method: every vertex of the arrangement of integer planes with coefficients of absolute
    /// value at most M has coordinates of absolute value at most 6 M^3 (Cramer's rule, Hadamard's
    /// bound, denominator >= 1); so does a point of every minimal face. The cube
    /// `[-B, B]^3`, `B = 6 M^3 + 1`, is cut by every plane in turn. The result is empty exactly
    /// when the cut set is; unbounded exactly when a cube face survives (3D) or a point touches
    /// the cube's boundary (flat); otherwise it is the answer, flat or not. Each cut is exact.
    pub fn from_halfspaces(planes: &[[Rational; 4]]) -> Result<ConvexPolyhedron, HalfspaceError> {
        let mut kept: Vec<Plane> = Vec::new();
        for q in planes {
            let Some(p) = Plane::from_rationals(q) else {
                continue;
            };
            if p.normal_is_zero() {
                if p.coefficients()[3] > 0 {
                    return Err(HalfspaceError::Empty);
                }
                continue;
            }
            kept.push(p);
        }
        let m = kept
            .iter()
            .map(|p| p.max_abs_coefficient())
            .max()
            .unwrap_or(Integer::from(1));
        let b = Integer::from(&m * &m) * &m * 6u32 + 1u32;
        let (start, box_planes) = cube(&b);
        let touches_box = |v: &Point| box_planes.iter().any(|bp| bp.side(v) == Ordering::Equal);
        match cut_all(Shape::of(&start), &kept) {
            Remainder::Flat(pts) if pts.is_empty() => Err(HalfspaceError::Empty),
            Remainder::Flat(pts) if pts.iter().any(touches_box) => Err(HalfspaceError::Unbounded),
            Remainder::Flat(_) => Err(HalfspaceError::Flat),
            Remainder::Solid(shape)
                if shape.faces.iter().any(|(fp, _)| box_planes.contains(fp)) =>
            {
                Err(HalfspaceError::Unbounded)
            }
            Remainder::Solid(shape) => Ok(shape.into_polyhedron()),
        }
    }

    /// The exact intersection `self ∩ other`: `self` cut by every face plane of `other`.
    pub fn intersection(&self, other: &ConvexPolyhedron) -> Intersection {
        self.cut_by(other.planes())
    }

    /// What is left of `self` in every half-space `plane <= 0`, exact.
    pub fn cut_by<'a>(&self, planes: impl IntoIterator<Item = &'a Plane>) -> Intersection {
        match cut_all(Shape::of(self), planes) {
            Remainder::Solid(shape) => Intersection::Solid(shape.into_polyhedron()),
            Remainder::Flat(pts) if pts.is_empty() => Intersection::Empty,
            Remainder::Flat(pts) => Intersection::Flat(pts),
        }
    }

    /// The two pieces of the polyhedron below (`plane <= 0`) and above (`plane >= 0`) a plane,
    /// exact. A piece with no volume (the plane misses the polyhedron, or touches it in a face,
    /// an edge or a vertex) is `None`. `plane` must have a non-zero normal.
    pub fn clip(&self, plane: &Plane) -> (Option<ConvexPolyhedron>, Option<ConvexPolyhedron>) {
        let shape = Shape::of(self);
        let piece = |p: &Plane| match shape.cut(p) {
            Cut::Unchanged => Some(self.clone()),
            Cut::Through(s) => Some(s.into_polyhedron()),
            Cut::OnPlane(_) => None,
        };
        (piece(plane), piece(&plane.flipped()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(v: [i64; 4]) -> [Rational; 4] {
        v.map(Rational::from)
    }

    /// The unit tetrahedron x, y, z >= 0, x + y + z <= 1 as half-spaces.
    fn tet() -> [[Rational; 4]; 4] {
        [
            q([-1, 0, 0, 0]),
            q([0, -1, 0, 0]),
            q([0, 0, -1, 0]),
            q([1, 1, 1, -1]),
        ]
    }

    #[test]
    fn statuses() {
        let tet = tet();
        let t = ConvexPolyhedron::from_halfspaces(&tet).unwrap();
        t.validate().unwrap();
        assert_eq!(t.vertices().len(), 4);
        assert_eq!(
            ConvexPolyhedron::from_halfspaces(&tet[..3]),
            Err(HalfspaceError::Unbounded)
        );
        assert_eq!(
            ConvexPolyhedron::from_halfspaces(&[]),
            Err(HalfspaceError::Unbounded)
        );
        let mut empty = tet.to_vec();
        empty.push(q([-1, -1, -1, 2]));
        assert_eq!(
            ConvexPolyhedron::from_halfspaces(&empty),
            Err(HalfspaceError::Empty)
        );
        let mut flat = tet.to_vec();
        flat.push(q([-1, -1, -1, 1]));
        assert_eq!(
            ConvexPolyhedron::from_halfspaces(&flat),
            Err(HalfspaceError::Flat)
        );
        let mut point = tet.to_vec();
        point.push(q([1, 0, 0, 0]));
        point.push(q([0, 1, 0, 0]));
        assert_eq!(
            ConvexPolyhedron::from_halfspaces(&point),
            Err(HalfspaceError::Flat)
        );
        let slab = [q([1, 0, 0, 0]), q([-1, 0, 0, 0])];
        assert_eq!(
            ConvexPolyhedron::from_halfspaces(&slab),
            Err(HalfspaceError::Unbounded)
        );
        let mut redundant = tet.to_vec();
        redundant.push(q([2, 2, 2, -2]));
        redundant.push(q([1, 0, 0, -5]));
        redundant.push(q([0, 0, 0, -1]));
        assert_eq!(ConvexPolyhedron::from_halfspaces(&redundant).unwrap(), t);
        let mut nothing = tet.to_vec();
        nothing.push(q([0, 0, 0, 1]));
        assert_eq!(
            ConvexPolyhedron::from_halfspaces(&nothing),
            Err(HalfspaceError::Empty)
        );
    }

    #[test]
    fn clip_cases() {
        let tet = tet();
        let t = ConvexPolyhedron::from_halfspaces(&tet).unwrap();
        let p = |c: [i64; 4]| Plane::from_integers(c.map(Integer::from)).unwrap();
        // Through a vertex and the opposite edge's midpoint.
        let (lo, hi) = t.clip(&p([1, -1, 0, 0]));
        lo.unwrap().validate().unwrap();
        hi.unwrap().validate().unwrap();
        // On a face plane: one side is everything, the other nothing.
        let (lo, hi) = t.clip(&p([-1, 0, 0, 0]));
        assert_eq!(lo.unwrap(), t);
        assert!(hi.is_none());
        // Missing the polyhedron.
        let (lo, hi) = t.clip(&p([1, 0, 0, -7]));
        assert_eq!(lo.unwrap(), t);
        assert!(hi.is_none());
        // Through an edge only (touching): x + y = 0 touches the edge on the z axis.
        let (lo, hi) = t.clip(&p([1, 1, 0, 0]));
        assert!(lo.is_none());
        assert_eq!(hi.unwrap(), t);
    }
}
