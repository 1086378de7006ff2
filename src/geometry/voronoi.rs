//! Exact Voronoi cells clipped to a box (paper section 2: grains are Voronoi cells).

use super::halfspace::Intersection;
use super::polyhedron::ConvexPolyhedron;
use crate::exact::{Plane, Point};
use rug::{Integer, Rational};

/// Why a Voronoi cell has no polyhedron.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum VoronoiError {
    /// The cell does not meet the box.
    Empty,
    /// The cell meets the box in a set of zero volume.
    Flat,
    /// Another nucleus coincides with the cell's nucleus: the cell is undefined.
    Coincident {
        /// The cell's nucleus.
        index: usize,
        /// The smallest other index with the same position.
        other: usize,
    },
}

impl std::fmt::Display for VoronoiError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            VoronoiError::Empty => write!(f, "the cell does not meet the box"),
            VoronoiError::Flat => write!(f, "the cell meets the box in zero volume"),
            VoronoiError::Coincident { index, other } => {
                write!(
                    f,
                    "nuclei {index} and {other} coincide: the cell is undefined"
                )
            }
        }
    }
}

impl std::error::Error for VoronoiError {}

/// The box `[lo, hi]` as a polyhedron (`lo < hi` on every axis).
pub fn box_polyhedron(lo: &[Rational; 3], hi: &[Rational; 3]) -> ConvexPolyhedron {
    let corners: Vec<Point> = (0..8)
        .map(|i| {
            let c: [Rational; 3] = std::array::from_fn(|k| {
                if (i >> k) & 1 == 1 {
                    hi[k].clone()
                } else {
                    lo[k].clone()
                }
            });
            Point::from_rationals(&c)
        })
        .collect();
    ConvexPolyhedron::from_points(&corners).expect("a box with lo < hi has volume")
}

/// The bisector half-space of nuclei `p` (kept side) and `q`:
/// 2 (q - p) . x - (|q|^2 - |p|^2) <= 0, as a primitive integer plane.
pub fn bisector(p: &Point, q: &Point) -> Plane {
    let (hp, hq) = (p.homogeneous(), q.homogeneous());
    // With p = P / wp and q = Q / wq: multiply by wp^2 wq^2 (positive):
    // 2 (Q wp - P wq) wp wq . x - (|Q|^2 wp^2 - |P|^2 wq^2) <= 0.
    let (wp, wq) = (&hp[3], &hq[3]);
    let wpq = Integer::from(wp * wq);
    let n: [Integer; 3] = std::array::from_fn(|k| {
        (Integer::from(&hq[k] * wp) - Integer::from(&hp[k] * wq)) * &wpq * 2u32
    });
    let sq =
        |h: &[Integer; 4]| (0..3).fold(Integer::new(), |acc, k| acc + Integer::from(&h[k] * &h[k]));
    let d = -(sq(hq) * Integer::from(wp * wp) - sq(hp) * Integer::from(wq * wq));
    let [a, b, c] = n;
    Plane::from_integers([a, b, c, d]).expect("distinct nuclei give a non-zero normal")
}

/// The smallest index other than `index` whose nucleus coincides with `nuclei[index]`.
pub fn coincident(nuclei: &[Point], index: usize) -> Option<usize> {
    (0..nuclei.len()).find(|&j| j != index && nuclei[j] == nuclei[index])
}

/// The exact Voronoi cell of `nuclei[index]` within the box `[lo, hi]`.
///
/// The box is cut by every bisector half-space, nearest nuclei first (the order changes nothing
/// but the work: near bisectors shrink the cell fast, far ones are then decided by a sign check
/// of each vertex). Co-spherical nuclei and lattices need no special case.
pub fn voronoi_cell(
    nuclei: &[Point],
    index: usize,
    lo: &[Rational; 3],
    hi: &[Rational; 3],
) -> Result<ConvexPolyhedron, VoronoiError> {
    let p = &nuclei[index];
    if let Some(other) = coincident(nuclei, index) {
        return Err(VoronoiError::Coincident { index, other });
    }
    let pc = p.coords();
    let dist2 = |q: &Point| {
        let c = q.coords();
        (0..3).fold(Rational::new(), |acc, k| {
            let d = Rational::from(&c[k] - &pc[k]);
            acc + Rational::from(&d * &d)
        })
    };
    let mut order: Vec<(Rational, usize)> = (0..nuclei.len())
        .filter(|&j| j != index)
        .map(|j| (dist2(&nuclei[j]), j))
        .collect();
    order.sort();
    let planes: Vec<Plane> = order
        .iter()
        .map(|&(_, j)| bisector(p, &nuclei[j]))
        .collect();
    match box_polyhedron(lo, hi).cut_by(&planes) {
        Intersection::Solid(cell) => Ok(cell),
        Intersection::Flat(_) => Err(VoronoiError::Flat),
        Intersection::Empty => Err(VoronoiError::Empty),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pt(c: [i64; 3], den: i64) -> Point {
        Point::from_rationals(&c.map(|x| Rational::from((x, den))))
    }

    #[test]
    fn lattice_cells_are_cubes_and_tile_the_box() {
        let nuclei: Vec<Point> = (0..8)
            .map(|i| {
                pt(
                    [
                        1 + 2 * (i & 1),
                        1 + 2 * ((i >> 1) & 1),
                        1 + 2 * ((i >> 2) & 1),
                    ],
                    2,
                )
            })
            .collect();
        let (lo, hi) = ([0, 0, 0].map(Rational::from), [2, 2, 2].map(Rational::from));
        let mut total = Rational::new();
        for i in 0..8 {
            let c = voronoi_cell(&nuclei, i, &lo, &hi).unwrap();
            c.validate().unwrap();
            assert_eq!((c.vertices().len(), c.faces().len()), (8, 6));
            total += c.volume_centroid().0;
        }
        assert_eq!(total, 8);
    }

    #[test]
    fn statuses() {
        let (lo, hi) = ([0, 0, 0].map(Rational::from), [1, 1, 1].map(Rational::from));
        let far = [pt([4, 1, 1], 2), pt([1, 1, 1], 2)];
        assert_eq!(voronoi_cell(&far, 0, &lo, &hi), Err(VoronoiError::Empty));
        let touching = [pt([3, 1, 1], 2), pt([1, 1, 1], 2)];
        assert_eq!(
            voronoi_cell(&touching, 0, &lo, &hi),
            Err(VoronoiError::Flat)
        );
        let same = [pt([1, 1, 1], 2), pt([1, 1, 1], 3), pt([1, 1, 1], 2)];
        assert_eq!(
            voronoi_cell(&same, 0, &lo, &hi),
            Err(VoronoiError::Coincident { index: 0, other: 2 })
        );
        let alone = [pt([5, 5, 5], 1)];
        assert_eq!(
            voronoi_cell(&alone, 0, &lo, &hi).unwrap(),
            box_polyhedron(&lo, &hi)
        );
    }
}
