//! Exact sign predicates.
//!
//! **Sign convention** (Shewchuk's): `orient3d(a, b, c, d)` is **positive when `d` lies below the
//! plane through `a, b, c`**, "below" meaning the side from which `a, b, c` appear clockwise; it is
//! the sign of `det[a - d; b - d; c - d]`. Zero means coplanar.
//!
//! When all four points carry exact f64 coordinates in the safe exponent range
//! ([`Point::filter_f64`]), the sign comes from `robust::orient3d` (Shewchuk's adaptive exact
//! arithmetic, about 30 ns); otherwise from integer determinants (microseconds). Both paths are
//! exact, so the filter never changes an answer; a test checks that they agree.

use super::point::{Plane, Point};
use std::cmp::Ordering;

/// Exact orientation of four points (see the module's sign convention).
pub fn orient3d(a: &Point, b: &Point, c: &Point, d: &Point) -> Ordering {
    if let (Some(fa), Some(fb), Some(fc), Some(fd)) = (
        a.filter_f64(),
        b.filter_f64(),
        c.filter_f64(),
        d.filter_f64(),
    ) {
        let r = robust::orient3d(coord(fa), coord(fb), coord(fc), coord(fd));
        return r.partial_cmp(&0.0).expect("robust returns a finite value");
    }
    orient3d_exact(a, b, c, d)
}

/// [`orient3d`] without the floating-point filter: integer arithmetic only.
pub fn orient3d_exact(a: &Point, b: &Point, c: &Point, d: &Point) -> Ordering {
    match Plane::through(a, b, c) {
        // plane(d) > 0 means d is on the counter-clockwise ("above") side: orient3d < 0.
        Some(p) => p.side(d).reverse(),
        None => Ordering::Equal,
    }
}

fn coord(c: [f64; 3]) -> robust::Coord3D<f64> {
    robust::Coord3D {
        x: c[0],
        y: c[1],
        z: c[2],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filter_agrees_with_exact_path() {
        // Near-degenerate f64 configurations: points on a plane perturbed by one ulp.
        let mut s: u64 = 12345;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut checked = 0;
        for i in 0..3000 {
            let base = [next(), next(), next()];
            let u = [next(), next(), next()];
            let v = [next(), next(), next()];
            let t = (next(), next());
            let mut d = [0.0; 3];
            for k in 0..3 {
                d[k] = base[k] + t.0 * u[k] + t.1 * v[k];
            }
            if i % 3 == 1 {
                d[0] = d[0].next_up();
            }
            let add = |x: [f64; 3], y: [f64; 3]| [x[0] + y[0], x[1] + y[1], x[2] + y[2]];
            let pts = [base, add(base, u), add(base, v), d].map(|c| Point::from_f64(c).unwrap());
            assert!(pts.iter().all(|p| p.filter_f64().is_some()));
            assert_eq!(
                orient3d(&pts[0], &pts[1], &pts[2], &pts[3]),
                orient3d_exact(&pts[0], &pts[1], &pts[2], &pts[3])
            );
            checked += 1;
        }
        assert_eq!(checked, 3000);
    }

    #[test]
    fn convention_matches_shewchuk() {
        let p = |x: f64, y: f64, z: f64| Point::from_f64([x, y, z]).unwrap();
        let (a, b, c) = (p(0.0, 0.0, 0.0), p(1.0, 0.0, 0.0), p(0.0, 1.0, 0.0));
        assert_eq!(orient3d(&a, &b, &c, &p(0.0, 0.0, -1.0)), Ordering::Greater);
        assert_eq!(
            orient3d_exact(&a, &b, &c, &p(0.0, 0.0, -1.0)),
            Ordering::Greater
        );
        assert_eq!(
            orient3d_exact(&a, &b, &c, &p(3.0, 7.0, 0.0)),
            Ordering::Equal
        );
    }
}
