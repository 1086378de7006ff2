//! Exact points in homogeneous integer coordinates, and oriented planes with integer coefficients.
//!
//! A [`Point`] is `(X, Y, Z, W)` with `W > 0` and `gcd(X, Y, Z, W) = 1`, the point `(X/W, Y/W, Z/W)`.
//! The form is canonical, so two points are equal exactly when their coordinates are equal. A
//! [`Plane`] is the primitive integer vector `(a, b, c, d)` of `a x + b y + c z + d`; its value at a
//! point is `a X + b Y + c Z + d W`, whose sign (W > 0) is the side. Every construction here is
//! exact integer arithmetic: no division other than by a gcd, no rounding.

use super::num::{f64_to_rational, over_common_denominator, rational_to_f64};
use rug::{Integer, Rational};
use std::cmp::Ordering;

/// Exponent range within which `robust::orient3d` is exact for every finite input; outside it
/// the filter is not used (the exact path decides).
const FILTER_MIN_ABS: f64 = 1.0 / (1u128 << 100) as f64 / (1u128 << 40) as f64; // 2^-140
const FILTER_MAX_ABS: f64 = (1u128 << 100) as f64 * (1u128 << 100) as f64; // 2^200

/// An exact point of R^3 in canonical homogeneous integer coordinates.
#[derive(Clone, Debug)]
pub struct Point {
    h: [Integer; 4],
    /// The same point as f64 coordinates when these are exact and inside the range where
    /// `robust`'s predicates are exact: the fast path of [`crate::exact::orient3d`].
    exact_f64: Option<[f64; 3]>,
}

impl PartialEq for Point {
    fn eq(&self, other: &Self) -> bool {
        self.h == other.h
    }
}
impl Eq for Point {}

impl std::hash::Hash for Point {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.h.hash(state)
    }
}

impl Point {
    /// Canonicalises homogeneous coordinates (divides by the gcd, makes `W` positive).
    /// Returns `None` when `W = 0` (a point at infinity).
    pub fn from_homogeneous(mut h: [Integer; 4]) -> Option<Point> {
        if h[3] == 0 {
            return None;
        }
        let mut g = Integer::from(h[3].abs_ref());
        for c in &h[..3] {
            g.gcd_mut(c);
        }
        let neg = h[3] < 0;
        for c in &mut h {
            if g != 1 {
                c.div_exact_mut(&g);
            }
            if neg {
                *c = -std::mem::take(c);
            }
        }
        let mut p = Point { h, exact_f64: None };
        p.exact_f64 = p.filter_coordinates();
        Some(p)
    }

    /// The exact point with the given rational coordinates.
    pub fn from_rationals(c: &[Rational; 3]) -> Point {
        let ([x, y, z], w) = over_common_denominator(c);
        Point::from_homogeneous([x, y, z, w]).expect("denominators are positive")
    }

    /// The exact point with the given finite f64 coordinates.
    pub fn from_f64(c: [f64; 3]) -> Option<Point> {
        let q = [
            f64_to_rational(c[0])?,
            f64_to_rational(c[1])?,
            f64_to_rational(c[2])?,
        ];
        Some(Point::from_rationals(&q))
    }

    /// Homogeneous coordinates `(X, Y, Z, W)`, `W > 0`, primitive.
    pub fn homogeneous(&self) -> &[Integer; 4] {
        &self.h
    }

    /// Coordinate `i` (0, 1, 2) as an exact rational in lowest terms.
    pub fn coord(&self, i: usize) -> Rational {
        Rational::from((self.h[i].clone(), self.h[3].clone()))
    }

    /// The three coordinates as exact rationals.
    pub fn coords(&self) -> [Rational; 3] {
        [self.coord(0), self.coord(1), self.coord(2)]
    }

    /// The correctly rounded f64 coordinates (see [`rational_to_f64`]).
    pub fn to_f64(&self) -> [f64; 3] {
        if let Some(c) = self.exact_f64 {
            return c;
        }
        [0, 1, 2].map(|i| rational_to_f64(&self.coord(i)))
    }

    /// The f64 coordinates if they are exact and safe for the `robust` filter.
    pub fn filter_f64(&self) -> Option<[f64; 3]> {
        self.exact_f64
    }

    fn filter_coordinates(&self) -> Option<[f64; 3]> {
        // Cheap rejection: only points whose W is a power of two can be exact f64 triples.
        if !self.h[3].is_power_of_two() || self.h[3].significant_bits() > 1100 {
            return None;
        }
        let mut out = [0.0; 3];
        for (i, slot) in out.iter_mut().enumerate() {
            let q = self.coord(i);
            let f = rational_to_f64(&q);
            let a = f.abs();
            if f != 0.0 && !(FILTER_MIN_ABS..=FILTER_MAX_ABS).contains(&a) {
                return None;
            }
            if f64_to_rational(f)? != q {
                return None;
            }
            *slot = f;
        }
        Some(out)
    }

    /// Lexicographic comparison of the exact coordinates (x, then y, then z).
    pub fn cmp_lex(&self, other: &Point) -> Ordering {
        for i in 0..3 {
            let o = self.cmp_coord(other, i);
            if o != Ordering::Equal {
                return o;
            }
        }
        Ordering::Equal
    }

    /// Compares coordinate `i` of two points exactly.
    pub fn cmp_coord(&self, other: &Point, i: usize) -> Ordering {
        if self.h[3] == other.h[3] {
            return self.h[i].cmp(&other.h[i]);
        }
        let l = Integer::from(&self.h[i] * &other.h[3]);
        let r = Integer::from(&other.h[i] * &self.h[3]);
        l.cmp(&r)
    }

    /// The point where segment `p q` crosses `plane`, given the plane's values `sp = plane(p)` and
    /// `sq = plane(q)` of opposite strict signs.
    pub fn crossing(p: &Point, sp: &Integer, q: &Point, sq: &Integer) -> Point {
        // x = sq p - sp q lies on the plane; its W = sq Wp - sp Wq has the sign of sq.
        let h = [0, 1, 2, 3].map(|i| Integer::from(sq * &p.h[i]) - Integer::from(sp * &q.h[i]));
        Point::from_homogeneous(h).expect("opposite strict signs give a finite crossing")
    }

    /// The unique common point of three planes, or `None` if their normals are linearly dependent.
    pub fn meet(p1: &Plane, p2: &Plane, p3: &Plane) -> Option<Point> {
        let m = minors(&p1.c, &p2.c, &p3.c);
        // x_j = (-1)^(j+1) M_j (1-indexed j): the generalised cross product.
        let h = [m[0].clone(), -m[1].clone(), m[2].clone(), -m[3].clone()];
        Point::from_homogeneous(h)
    }
}

/// The four 3x3 minors of the 3x4 matrix with rows `r0, r1, r2`, column `j` deleted for `M_j`.
fn minors(r0: &[Integer; 4], r1: &[Integer; 4], r2: &[Integer; 4]) -> [Integer; 4] {
    let det3 = |a: usize, b: usize, c: usize| -> Integer {
        let t1 = Integer::from(&r1[b] * &r2[c]) - Integer::from(&r1[c] * &r2[b]);
        let t2 = Integer::from(&r1[a] * &r2[c]) - Integer::from(&r1[c] * &r2[a]);
        let t3 = Integer::from(&r1[a] * &r2[b]) - Integer::from(&r1[b] * &r2[a]);
        Integer::from(&r0[a] * &t1) - Integer::from(&r0[b] * &t2) + Integer::from(&r0[c] * &t3)
    };
    [det3(1, 2, 3), det3(0, 2, 3), det3(0, 1, 3), det3(0, 1, 2)]
}

/// An oriented plane `a x + b y + c z + d = 0` with primitive integer coefficients (gcd 1).
/// Its *negative* side `a x + b y + c z + d < 0` is "below"/"inside" throughout polyoracle.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Plane {
    c: [Integer; 4],
}

impl Plane {
    /// The primitive form of `(a, b, c, d)`; `None` when all four are zero.
    pub fn from_integers(mut c: [Integer; 4]) -> Option<Plane> {
        let mut g = Integer::new();
        for x in &c {
            g.gcd_mut(x);
        }
        if g == 0 {
            return None;
        }
        if g != 1 {
            for x in &mut c {
                x.div_exact_mut(&g);
            }
        }
        Some(Plane { c })
    }

    /// The primitive integer plane with the same positive side as the rational `(a, b, c, d)`.
    pub fn from_rationals(q: &[Rational; 4]) -> Option<Plane> {
        Plane::from_integers(over_common_denominator(q).0)
    }

    /// The plane through three points, oriented so that `p, q, r` appear counter-clockwise seen
    /// from its positive side. `None` when the points are collinear (or coincide).
    pub fn through(p: &Point, q: &Point, r: &Point) -> Option<Plane> {
        let m = minors(&p.h, &q.h, &r.h);
        let [m0, m1, m2, m3] = m;
        // value(x) = -det4(p, q, r, x) = M0 X - M1 Y + M2 Z - M3 W.
        if m0 == 0 && m1 == 0 && m2 == 0 {
            return None;
        }
        Plane::from_integers([m0, -m1, m2, -m3])
    }

    /// The coefficients `(a, b, c, d)`.
    pub fn coefficients(&self) -> &[Integer; 4] {
        &self.c
    }

    /// `a X + b Y + c Z + d W` for the point's homogeneous coordinates: positive W times the value
    /// of the plane's polynomial at the point, so its sign is the side.
    pub fn value(&self, p: &Point) -> Integer {
        let mut s = Integer::from(&self.c[0] * &p.h[0]);
        s += &self.c[1] * &p.h[1];
        s += &self.c[2] * &p.h[2];
        s += &self.c[3] * &p.h[3];
        s
    }

    /// The exact side of `p`: `Greater` above (outside), `Equal` on, `Less` below (inside).
    pub fn side(&self, p: &Point) -> Ordering {
        self.value(p).cmp0()
    }

    /// The same plane with the opposite orientation.
    pub fn flipped(&self) -> Plane {
        Plane {
            c: self.c.clone().map(|x| -x),
        }
    }

    /// True when the normal `(a, b, c)` is zero (only possible for the constant planes 0 <= -d).
    pub fn normal_is_zero(&self) -> bool {
        self.c[..3].iter().all(|x| *x == 0)
    }

    /// The bit length of the normal's largest coefficient (0 for a zero normal): the shift that
    /// brings the normal into (-1, 1) without changing its direction.
    pub fn normal_bits(&self) -> u32 {
        self.c[..3]
            .iter()
            .map(|x| x.significant_bits())
            .max()
            .unwrap_or(0)
    }

    /// Largest absolute coefficient.
    pub fn max_abs_coefficient(&self) -> Integer {
        self.c
            .iter()
            .map(|x| Integer::from(x.abs_ref()))
            .max()
            .unwrap()
    }
}

/// The point with integer coordinates `(x, y, z)` (the tests' shorthand).
#[cfg(test)]
pub(crate) fn pt(x: i64, y: i64, z: i64) -> Point {
    Point::from_rationals(&[Rational::from(x), Rational::from(y), Rational::from(z)])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn canonical_homogeneous() {
        let p = Point::from_rationals(&[
            Rational::from((1, 2)),
            Rational::from((-1, 3)),
            Rational::from(0),
        ]);
        assert_eq!(
            p.homogeneous().clone().map(|x| x.to_i64().unwrap()),
            [3, -2, 0, 6]
        );
        let q = Point::from_homogeneous([6, -4, 0, 12].map(Integer::from)).unwrap();
        assert_eq!(p, q);
        let r = Point::from_homogeneous([-6, 4, 0, -12].map(Integer::from)).unwrap();
        assert_eq!(p, r);
    }

    #[test]
    fn plane_through_orientation_and_meet() {
        let pl = Plane::through(&pt(0, 0, 0), &pt(1, 0, 0), &pt(0, 1, 0)).unwrap();
        assert_eq!(
            pl.coefficients().clone().map(|x| x.to_i64().unwrap()),
            [0, 0, 1, 0]
        );
        assert_eq!(pl.side(&pt(0, 0, 5)), Ordering::Greater);
        assert!(Plane::through(&pt(0, 0, 0), &pt(1, 1, 1), &pt(2, 2, 2)).is_none());
        let x = Plane::from_integers([1, 0, 0, -2].map(Integer::from)).unwrap();
        let y = Plane::from_integers([0, 2, 0, -1].map(Integer::from)).unwrap();
        let z = Plane::from_integers([0, 0, -3, 1].map(Integer::from)).unwrap();
        let m = Point::meet(&x, &y, &z).unwrap();
        assert_eq!(
            m.coords(),
            [
                Rational::from(2),
                Rational::from((1, 2)),
                Rational::from((1, 3))
            ]
        );
        assert!(Point::meet(&x, &x, &y).is_none());
    }

    #[test]
    fn crossing_is_on_plane() {
        let pl = Plane::from_integers([1, 1, 1, -1].map(Integer::from)).unwrap();
        let (p, q) = (pt(0, 0, 0), pt(3, 1, 0));
        let (sp, sq) = (pl.value(&p), pl.value(&q));
        let x = Point::crossing(&p, &sp, &q, &sq);
        assert_eq!(pl.side(&x), Ordering::Equal);
        assert_eq!(
            x.coords(),
            [
                Rational::from((3, 4)),
                Rational::from((1, 4)),
                Rational::from(0)
            ]
        );
    }
}
