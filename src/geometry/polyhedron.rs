//! [`ConvexPolyhedron`]: exact vertices, maximal planar faces with primitive integer outward planes,
//! a canonical form, and the exact invariant checker [`ConvexPolyhedron::validate`].

use crate::exact::{Plane, Point, Rotation};
use rug::Integer;
use rug::Rational;
use std::cmp::Ordering;
use std::collections::HashMap;

/// One maximal planar face.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Face {
    /// Outward plane, primitive integers; the polyhedron lies in `plane <= 0`.
    pub plane: Plane,
    /// Indices of the corners, counter-clockwise seen from outside, starting at the smallest.
    pub corners: Vec<usize>,
}

/// A bounded convex polyhedron with non-empty interior, in canonical form: vertices sorted
/// lexicographically by exact value, loops starting at their smallest index, faces sorted by loop.
///
/// Exact: everything. Two polyhedra are equal as sets exactly when they are equal as values.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ConvexPolyhedron {
    vertices: Vec<Point>,
    faces: Vec<Face>,
}

impl ConvexPolyhedron {
    /// The vertices, sorted lexicographically.
    pub fn vertices(&self) -> &[Point] {
        &self.vertices
    }

    /// The faces, sorted by loop.
    pub fn faces(&self) -> &[Face] {
        &self.faces
    }

    /// The distinct face planes.
    pub fn planes(&self) -> impl Iterator<Item = &Plane> {
        self.faces.iter().map(|f| &f.plane)
    }

    /// The image under the exact rigid motion `x -> R x + t`: the same faces, with vertices and
    /// planes mapped exactly (no hull is recomputed), in canonical form.
    pub fn rigid_image(&self, r: &Rotation, t: &[Rational; 3]) -> ConvexPolyhedron {
        self.rigid_image_mapped(r, t).0
    }

    /// [`Self::rigid_image`] with the index maps: `vertex_map[i]` is the index in the image of
    /// this polyhedron's vertex i, `face_map[f]` that of face f (canonical ordering changes with
    /// the motion; the combinatorics do not).
    pub fn rigid_image_mapped(
        &self,
        r: &Rotation,
        t: &[Rational; 3],
    ) -> (ConvexPolyhedron, Vec<usize>, Vec<usize>) {
        let vertices = self.vertices.iter().map(|v| r.apply(v, t)).collect();
        let faces = self
            .faces
            .iter()
            .map(|f| (r.apply_plane(&f.plane, t), f.corners.clone()))
            .collect();
        ConvexPolyhedron::from_parts_mapped(vertices, faces)
    }

    /// Builds the canonical form from any vertex list and faces indexing into it. Vertices no face
    /// uses are dropped. The caller guarantees the geometry (tests call [`Self::validate`]).
    pub(crate) fn from_parts(vertices: Vec<Point>, faces: Vec<(Plane, Vec<usize>)>) -> Self {
        Self::from_parts_mapped(vertices, faces).0
    }

    /// [`Self::from_parts`] with the maps from input vertex and face indices to canonical ones
    /// (`usize::MAX` for a dropped vertex).
    pub(crate) fn from_parts_mapped(
        vertices: Vec<Point>,
        faces: Vec<(Plane, Vec<usize>)>,
    ) -> (Self, Vec<usize>, Vec<usize>) {
        let mut used: Vec<usize> = faces.iter().flat_map(|f| f.1.iter().copied()).collect();
        used.sort_unstable();
        used.dedup();
        used.sort_by(|&a, &b| vertices[a].cmp_lex(&vertices[b]));
        let mut remap = vec![usize::MAX; vertices.len()];
        for (new, &old) in used.iter().enumerate() {
            remap[old] = new;
        }
        let mut vertices = vertices;
        let sorted: Vec<Point> = used
            .iter()
            .map(|&i| std::mem::replace(&mut vertices[i], dummy()))
            .collect();
        let mut faces: Vec<(usize, Face)> = faces
            .into_iter()
            .enumerate()
            .map(|(f, (plane, corners))| {
                let mut c: Vec<usize> = corners.iter().map(|&i| remap[i]).collect();
                let k = (0..c.len()).min_by_key(|&i| c[i]).unwrap_or(0);
                c.rotate_left(k);
                (f, Face { plane, corners: c })
            })
            .collect();
        faces.sort_by(|a, b| a.1.corners.cmp(&b.1.corners));
        let mut face_map = vec![usize::MAX; faces.len()];
        for (new, (old, _)) in faces.iter().enumerate() {
            face_map[*old] = new;
        }
        (
            ConvexPolyhedron {
                vertices: sorted,
                faces: faces.into_iter().map(|(_, f)| f).collect(),
            },
            remap,
            face_map,
        )
    }

    /// Checks every invariant exactly; `Err` names the first violation.
    ///
    /// Euler characteristic V - E + F = 2 with every edge shared by exactly two faces in opposite
    /// directions; every face has >= 3 corners, lies on its plane, is strictly convex and
    /// counter-clockwise seen from outside; every other vertex lies strictly inside every face
    /// plane (outward orientation and strict convexity); no two faces share a plane; every vertex
    /// is on >= 3 faces; the canonical ordering holds.
    pub fn validate(&self) -> Result<(), String> {
        let nv = self.vertices.len();
        if nv < 4 || self.faces.len() < 4 {
            return Err(format!(
                "too few vertices ({nv}) or faces ({})",
                self.faces.len()
            ));
        }
        for w in self.vertices.windows(2) {
            if w[0].cmp_lex(&w[1]) != Ordering::Less {
                return Err("vertices not strictly sorted".into());
            }
        }
        let mut directed: HashMap<(usize, usize), usize> = HashMap::new();
        let mut degree = vec![0usize; nv];
        let mut planes = std::collections::HashSet::new();
        for (fi, f) in self.faces.iter().enumerate() {
            let c = &f.corners;
            if c.len() < 3 {
                return Err(format!("face {fi} has {} corners", c.len()));
            }
            if c.iter().any(|&i| i >= nv) {
                return Err(format!("face {fi} has an out-of-range corner"));
            }
            if c.iter().enumerate().any(|(k, &i)| k > 0 && i <= c[0]) {
                return Err(format!(
                    "face {fi} loop does not start at its smallest index"
                ));
            }
            if fi > 0 && self.faces[fi - 1].corners >= f.corners {
                return Err(format!("faces {} and {fi} not sorted by loop", fi - 1));
            }
            if !planes.insert(f.plane.clone()) {
                return Err(format!("face {fi} repeats a plane"));
            }
            if f.plane.normal_is_zero() {
                return Err(format!("face {fi} has a zero normal"));
            }
            let on: Vec<usize> = (0..nv)
                .filter(|&v| f.plane.side(&self.vertices[v]) != Ordering::Less)
                .collect();
            if let Some(&v) = on
                .iter()
                .find(|&&v| f.plane.side(&self.vertices[v]) == Ordering::Greater)
            {
                return Err(format!("vertex {v} lies outside face {fi}'s plane"));
            }
            let mut sorted_corners = c.clone();
            sorted_corners.sort_unstable();
            sorted_corners.dedup();
            if sorted_corners.len() != c.len() {
                return Err(format!("face {fi} repeats a corner"));
            }
            if sorted_corners != on {
                return Err(format!(
                    "face {fi}: vertices on its plane {on:?} differ from its corners {c:?}"
                ));
            }
            let n = c.len();
            for k in 0..n {
                let (a, b, d) = (c[k], c[(k + 1) % n], c[(k + 2) % n]);
                if face_turn(
                    &f.plane,
                    &self.vertices[a],
                    &self.vertices[b],
                    &self.vertices[d],
                ) != Ordering::Greater
                {
                    return Err(format!(
                        "face {fi} is not strictly convex counter-clockwise at corner {b}"
                    ));
                }
                if directed.insert((a, b), fi).is_some() {
                    return Err(format!("directed edge {a}->{b} appears twice"));
                }
                degree[a] += 1;
            }
        }
        for (&(a, b), &fi) in &directed {
            if !directed.contains_key(&(b, a)) {
                return Err(format!("edge {a}->{b} of face {fi} has no opposite"));
            }
        }
        if let Some(v) = (0..nv).find(|&v| degree[v] < 3) {
            return Err(format!("vertex {v} lies on fewer than 3 faces"));
        }
        let e = directed.len() / 2;
        let chi = nv as i64 - e as i64 + self.faces.len() as i64;
        if chi != 2 {
            return Err(format!(
                "Euler characteristic {chi} (V={nv}, E={e}, F={})",
                self.faces.len()
            ));
        }
        Ok(())
    }
}

fn dummy() -> Point {
    Point::from_homogeneous([0, 0, 0, 1].map(Integer::from)).unwrap()
}

/// The axis of largest absolute normal component, and whether that component is positive.
fn projection_axis(plane: &Plane) -> (usize, bool) {
    let c = plane.coefficients();
    let k = (0..3)
        .max_by(|&i, &j| c[i].cmp_abs(&c[j]).then(j.cmp(&i)))
        .unwrap();
    (k, c[k] > 0)
}

/// 2D orientation of three points in the projection dropping axis `k`, coordinates in cyclic
/// order `(k+1, k+2)`: `Greater` = counter-clockwise seen from the `+k` direction.
fn orient2d_projected(k: usize, p: &Point, q: &Point, r: &Point) -> Ordering {
    let (u, v) = ((k + 1) % 3, (k + 2) % 3);
    let (p, q, r) = (p.homogeneous(), q.homogeneous(), r.homogeneous());
    // det [[pu, pv, pw], [qu, qv, qw], [ru, rv, rw]], all w > 0.
    let t1 = Integer::from(&q[v] * &r[3]) - Integer::from(&q[3] * &r[v]);
    let t2 = Integer::from(&q[u] * &r[3]) - Integer::from(&q[3] * &r[u]);
    let t3 = Integer::from(&q[u] * &r[v]) - Integer::from(&q[v] * &r[u]);
    let det = Integer::from(&p[u] * &t1) - Integer::from(&p[v] * &t2) + Integer::from(&p[3] * &t3);
    det.cmp0()
}

/// Turn of `p -> q -> r` within a face with outward `plane`: `Greater` = counter-clockwise seen
/// from outside (a left turn), `Equal` = collinear. Exact.
pub(crate) fn face_turn(plane: &Plane, p: &Point, q: &Point, r: &Point) -> Ordering {
    let (k, positive) = projection_axis(plane);
    let o = orient2d_projected(k, p, q, r);
    if positive { o } else { o.reverse() }
}

/// Orders coplanar points into the strictly convex loop of their convex hull, counter-clockwise
/// seen from the positive side of `plane` (the outside). Points inside the hull or in the middle
/// of its edges are dropped; duplicates must not be present. Returns indices into `pts`.
pub(crate) fn convex_loop(plane: &Plane, pts: &[&Point]) -> Vec<usize> {
    let (k, positive) = projection_axis(plane);
    let (u, v) = ((k + 1) % 3, (k + 2) % 3);
    let mut idx: Vec<usize> = (0..pts.len()).collect();
    idx.sort_by(|&a, &b| {
        pts[a]
            .cmp_coord(pts[b], u)
            .then_with(|| pts[a].cmp_coord(pts[b], v))
    });
    if idx.len() < 3 {
        return idx;
    }
    // Andrew's monotone chain, counter-clockwise in (u, v), collinear points popped.
    let mut hull: Vec<usize> = Vec::with_capacity(idx.len() + 1);
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &usize>> = if pass == 0 {
            Box::new(idx.iter())
        } else {
            Box::new(idx.iter().rev())
        };
        for &i in iter {
            while hull.len() >= start + 2
                && orient2d_projected(
                    k,
                    pts[hull[hull.len() - 2]],
                    pts[hull[hull.len() - 1]],
                    pts[i],
                ) != Ordering::Greater
            {
                hull.pop();
            }
            hull.push(i);
        }
        hull.pop();
    }
    if !positive {
        hull.reverse();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::point::pt;

    #[test]
    fn convex_loop_drops_inner_and_collinear_points() {
        let plane = Plane::from_integers([0, 0, -1, 0].map(Integer::from)).unwrap();
        let pts = [
            pt(0, 0, 0),
            pt(2, 0, 0),
            pt(1, 0, 0),
            pt(2, 2, 0),
            pt(0, 2, 0),
            pt(1, 1, 0),
        ];
        let refs: Vec<&Point> = pts.iter().collect();
        let l = convex_loop(&plane, &refs);
        // Seen from -z (outside), counter-clockwise is clockwise in (x, y).
        assert_eq!(l.len(), 4);
        for k in 0..4 {
            assert_eq!(
                face_turn(
                    &plane,
                    refs[l[k]],
                    refs[l[(k + 1) % 4]],
                    refs[l[(k + 2) % 4]]
                ),
                Ordering::Greater
            );
        }
        assert!(!l.contains(&2) && !l.contains(&5));
    }
}
