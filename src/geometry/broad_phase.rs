//! Broad phase for many grains: f64 axis-aligned bounding boxes rounded outward, then sort and
//! sweep along x. A pair of grains with any common point (overlapping or touching) is never missed:
//! each box contains its grain exactly (its f64 ends are the exact extremes rounded down / up), and
//! boxes are compared as closed intervals.

use super::polyhedron::ConvexPolyhedron;
use crate::exact::rational_to_f64;
use rug::Rational;
use std::cmp::Ordering;

/// An axis-aligned box `[min, max]` in f64 containing a grain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Lower corner (each coordinate <= the grain's exact minimum).
    pub min: [f64; 3],
    /// Upper corner (each coordinate >= the grain's exact maximum).
    pub max: [f64; 3],
}

/// The f64 nearest to `q` on the side `dir` (`Less`: <= q, `Greater`: >= q).
fn rounded_outward(q: &Rational, dir: Ordering) -> f64 {
    let f = rational_to_f64(q);
    let Some(fr) = Rational::from_f64(f) else {
        // |q| beyond f64::MAX: the nearest f64 on that side is +-f64::MAX or +-infinity.
        return match (dir, f > 0.0) {
            (Ordering::Less, true) => f64::MAX,
            (Ordering::Greater, false) => -f64::MAX,
            _ => f,
        };
    };
    match (dir, fr.cmp(q)) {
        (Ordering::Less, Ordering::Greater) => f.next_down(),
        (Ordering::Greater, Ordering::Less) => f.next_up(),
        _ => f,
    }
}

impl Aabb {
    /// The smallest f64 box containing `p` (exact extremes, rounded outward).
    pub fn of(p: &ConvexPolyhedron) -> Aabb {
        let v = p.vertices();
        let mut min = [0.0; 3];
        let mut max = [0.0; 3];
        for k in 0..3 {
            let lo = v
                .iter()
                .min_by(|a, b| a.cmp_coord(b, k))
                .expect("a polyhedron has vertices");
            let hi = v
                .iter()
                .max_by(|a, b| a.cmp_coord(b, k))
                .expect("a polyhedron has vertices");
            min[k] = rounded_outward(&lo.coord(k), Ordering::Less);
            max[k] = rounded_outward(&hi.coord(k), Ordering::Greater);
        }
        Aabb { min, max }
    }

    /// Closed boxes share a point.
    pub fn touches(&self, o: &Aabb) -> bool {
        (0..3).all(|k| self.min[k] <= o.max[k] && o.min[k] <= self.max[k])
    }
}

/// Every pair `(i, j)`, `i < j`, of boxes that share a point, sorted; by sort and sweep along x.
pub fn candidate_pairs(boxes: &[Aabb]) -> Vec<(usize, usize)> {
    let mut order: Vec<usize> = (0..boxes.len()).collect();
    order.sort_by(|&a, &b| boxes[a].min[0].total_cmp(&boxes[b].min[0]).then(a.cmp(&b)));
    let mut active: Vec<usize> = Vec::new();
    let mut pairs = Vec::new();
    for &i in &order {
        active.retain(|&j| boxes[j].max[0] >= boxes[i].min[0]);
        for &j in &active {
            if boxes[i].touches(&boxes[j]) {
                pairs.push((i.min(j), i.max(j)));
            }
        }
        active.push(i);
    }
    pairs.sort_unstable();
    pairs
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::Point;

    #[test]
    fn boxes_contain_their_grain_and_touching_pairs_are_kept() {
        let third = Rational::from((1, 3));
        let pts: Vec<Point> = (0..8)
            .map(|i| {
                let c = [0, 1, 2].map(|k| {
                    if (i >> k) & 1 == 1 {
                        third.clone()
                    } else {
                        Rational::new()
                    }
                });
                Point::from_rationals(&c)
            })
            .collect();
        let p = ConvexPolyhedron::from_points(&pts).unwrap();
        let b = Aabb::of(&p);
        assert!(Rational::from_f64(b.max[0]).unwrap() >= third);
        assert_eq!(b.min, [0.0; 3]);
        let boxes = [
            Aabb {
                min: [0.0; 3],
                max: [1.0; 3],
            },
            Aabb {
                min: [1.0, 0.0, 0.0],
                max: [2.0, 1.0, 1.0],
            }, // touches box 0 at x = 1
            Aabb {
                min: [2.5, 0.0, 0.0],
                max: [3.0, 1.0, 1.0],
            },
            Aabb {
                min: [0.5, 5.0, 0.0],
                max: [0.6, 6.0, 1.0],
            }, // overlaps 0 in x only
        ];
        assert_eq!(candidate_pairs(&boxes), vec![(0, 1)]);
    }
}
