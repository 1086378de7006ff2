//! Exact 3D convex hull: [`ConvexPolyhedron::from_points`].

use super::polyhedron::{ConvexPolyhedron, convex_loop};
use crate::exact::{Plane, Point, orient3d};
use std::cmp::Ordering;
use std::collections::{HashMap, HashSet};

/// Why a hull could not be built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HullError {
    /// Fewer than four affinely independent points: the hull has no interior.
    Degenerate,
}

impl std::fmt::Display for HullError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            HullError::Degenerate => {
                write!(f, "degenerate: fewer than 4 affinely independent points")
            }
        }
    }
}

impl std::error::Error for HullError {}

struct Triangle {
    v: [usize; 3],
    plane: Plane,
}

impl ConvexPolyhedron {
    /// The exact convex hull of `points`.
    ///
    /// Duplicates are merged, and points in the middle of edges or inside faces (collinear and
    /// coplanar subsets) are not vertices; faces are maximal. Incremental construction over
    /// triangles with exact visibility tests ([`orient3d`], with its f64 filter for input points),
    /// then one face per distinct supporting plane, whose loop is the strict 2D hull of the input
    /// points on that plane. O(n * F) predicates.
    ///
    /// ```
    /// use polyoracle::{ConvexPolyhedron, exact::Point};
    /// let corners: Vec<Point> = (0..27)
    ///     .map(|i| Point::from_f64([(i % 3) as f64, (i / 3 % 3) as f64, (i / 9) as f64]).unwrap())
    ///     .collect();
    /// let cube = ConvexPolyhedron::from_points(&corners).unwrap();
    /// assert_eq!((cube.vertices().len(), cube.faces().len()), (8, 6));
    /// ```
    pub fn from_points(points: &[Point]) -> Result<ConvexPolyhedron, HullError> {
        let mut pts: Vec<Point> = points.to_vec();
        pts.sort_by(|a, b| a.cmp_lex(b));
        pts.dedup();
        let seed = initial_simplex(&pts).ok_or(HullError::Degenerate)?;
        let mut tris: Vec<Option<Triangle>> = Vec::new();
        let [a, b, c, d] = seed;
        // Orient so that d is inside (below) the face (a, b, c).
        let (a, b) = if orient3d(&pts[a], &pts[b], &pts[c], &pts[d]) == Ordering::Greater {
            (a, b)
        } else {
            (b, a)
        };
        for v in [[a, b, c], [a, d, b], [b, d, c], [c, d, a]] {
            tris.push(Some(triangle(&pts, v)));
        }
        let in_seed: HashSet<usize> = seed.into_iter().collect();
        for p in 0..pts.len() {
            if in_seed.contains(&p) {
                continue;
            }
            let visible: Vec<usize> = (0..tris.len())
                .filter(|&t| tris[t].as_ref().is_some_and(|tri| sees(&pts, tri, p)))
                .collect();
            if visible.is_empty() {
                continue;
            }
            let mut edges: HashSet<(usize, usize)> = HashSet::new();
            for &t in &visible {
                let v = tris[t].as_ref().unwrap().v;
                for k in 0..3 {
                    edges.insert((v[k], v[(k + 1) % 3]));
                }
            }
            let horizon: Vec<(usize, usize)> = edges
                .iter()
                .copied()
                .filter(|&(x, y)| !edges.contains(&(y, x)))
                .collect();
            for &t in &visible {
                tris[t] = None;
            }
            for (x, y) in horizon {
                tris.push(Some(triangle(&pts, [x, y, p])));
            }
        }
        // One face per distinct plane: the strict 2D hull of every input point on it.
        let mut planes: Vec<Plane> = Vec::new();
        let mut seen: HashMap<Plane, ()> = HashMap::new();
        for t in tris.iter().flatten() {
            if seen.insert(t.plane.clone(), ()).is_none() {
                planes.push(t.plane.clone());
            }
        }
        let faces = planes
            .into_iter()
            .map(|plane| {
                let on: Vec<usize> = (0..pts.len())
                    .filter(|&i| plane.side(&pts[i]) == Ordering::Equal)
                    .collect();
                let refs: Vec<&Point> = on.iter().map(|&i| &pts[i]).collect();
                let l = convex_loop(&plane, &refs);
                (plane, l.into_iter().map(|k| on[k]).collect())
            })
            .collect();
        Ok(ConvexPolyhedron::from_parts(pts, faces))
    }
}

fn triangle(pts: &[Point], v: [usize; 3]) -> Triangle {
    let plane = Plane::through(&pts[v[0]], &pts[v[1]], &pts[v[2]])
        .expect("hull triangles are never degenerate");
    Triangle { v, plane }
}

/// Strictly visible: `p` is strictly above the triangle's outward plane.
fn sees(pts: &[Point], t: &Triangle, p: usize) -> bool {
    let [a, b, c] = t.v;
    if [a, b, c, p].iter().all(|&i| pts[i].filter_f64().is_some()) {
        // Exact f64 filter; orient3d < 0 means above (the counter-clockwise side).
        return orient3d(&pts[a], &pts[b], &pts[c], &pts[p]) == Ordering::Less;
    }
    t.plane.side(&pts[p]) == Ordering::Greater
}

/// Four affinely independent points, the first ones found in order; `None` if there are none.
fn initial_simplex(pts: &[Point]) -> Option<[usize; 4]> {
    let a = 0;
    let b = (1..pts.len()).find(|&i| pts[i] != pts[a])?;
    let (c, plane) =
        (b + 1..pts.len()).find_map(|i| Some((i, Plane::through(&pts[a], &pts[b], &pts[i])?)))?;
    let d = (c + 1..pts.len()).find(|&i| plane.side(&pts[i]) != Ordering::Equal)?;
    Some([a, b, c, d])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::point::pt;
    use rug::Rational;

    #[test]
    fn lattice_cube_and_degenerate_inputs() {
        let mut pts = Vec::new();
        for i in 0..5 {
            for j in 0..5 {
                for k in 0..5 {
                    pts.push(pt(i, j, k));
                }
            }
        }
        let cube = ConvexPolyhedron::from_points(&pts).unwrap();
        cube.validate().unwrap();
        assert_eq!((cube.vertices().len(), cube.faces().len()), (8, 6));
        assert!(cube.faces().iter().all(|f| f.corners.len() == 4));
        let flat: Vec<Point> = (0..10).map(|i| pt(i, i * i, 0)).collect();
        assert_eq!(
            ConvexPolyhedron::from_points(&flat),
            Err(HullError::Degenerate)
        );
        assert_eq!(
            ConvexPolyhedron::from_points(&[]),
            Err(HullError::Degenerate)
        );
        let line: Vec<Point> = (0..10).map(|i| pt(i, 2 * i, 3 * i)).collect();
        assert_eq!(
            ConvexPolyhedron::from_points(&line),
            Err(HullError::Degenerate)
        );
        assert_eq!(
            ConvexPolyhedron::from_points(&vec![pt(1, 1, 1); 9]),
            Err(HullError::Degenerate)
        );
    }

    #[test]
    fn octahedron_with_rational_points() {
        let h = |x: i64, y: i64, z: i64| {
            Point::from_rationals(&[
                Rational::from((x, 3)),
                Rational::from((y, 3)),
                Rational::from((z, 3)),
            ])
        };
        let pts = vec![
            h(1, 0, 0),
            h(-1, 0, 0),
            h(0, 1, 0),
            h(0, -1, 0),
            h(0, 0, 1),
            h(0, 0, -1),
            h(0, 0, 0),
        ];
        let o = ConvexPolyhedron::from_points(&pts).unwrap();
        o.validate().unwrap();
        assert_eq!((o.vertices().len(), o.faces().len()), (6, 8));
    }
}
