//! Exact rigid motions: rotations R(q) / |q|^2 of integer (or f64) quaternions, which are exactly
//! orthogonal with determinant +1 for every non-zero q, applied to points and planes with integer
//! arithmetic only.
//!
//! For q = (a, b, c, d) (a the scalar part) R(q) is the integer matrix
//! ```text
//! [a²+b²-c²-d²   2(bc-ad)      2(bd+ac)   ]
//! [2(bc+ad)      a²-b²+c²-d²   2(cd-ab)   ]
//! [2(bd-ac)      2(cd+ab)      a²-b²-c²+d²]
//! ```
//! and R(q) R(q)^T = |q|^4 I, det R(q) = |q|^6. An f64 quaternion is taken at its exact binary
//! value and scaled by a power of two to integers (R(q)/|q|^2 does not change under scaling), so
//! the rotation of any finite non-zero f64 quaternion is exact, whether or not it is normalised.

use super::exact_f64;
use super::num::over_common_denominator;
use super::point::{Plane, Point};
use rug::{Integer, Rational};

/// The rotation `m / norm`, exactly orthogonal, determinant +1.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rotation {
    m: [[Integer; 3]; 3],
    norm: Integer,
}

impl Rotation {
    /// The identity.
    pub fn identity() -> Rotation {
        Rotation::from_integer_quaternion([1, 0, 0, 0].map(Integer::from)).expect("non-zero")
    }

    /// R(q) / |q|^2; `None` for q = 0.
    pub fn from_integer_quaternion(q: [Integer; 4]) -> Option<Rotation> {
        let [a, b, c, d] = q;
        let sq = |x: &Integer| Integer::from(x * x);
        let p = |x: &Integer, y: &Integer| Integer::from(x * y);
        let (aa, bb, cc, dd) = (sq(&a), sq(&b), sq(&c), sq(&d));
        let norm = Integer::from(&aa + &bb) + &cc + &dd;
        if norm == 0 {
            return None;
        }
        let two = |x: Integer| x * 2u32;
        let m = [
            [
                Integer::from(&aa + &bb) - &cc - &dd,
                two(p(&b, &c) - p(&a, &d)),
                two(p(&b, &d) + p(&a, &c)),
            ],
            [
                two(p(&b, &c) + p(&a, &d)),
                Integer::from(&aa - &bb) + &cc - &dd,
                two(p(&c, &d) - p(&a, &b)),
            ],
            [
                two(p(&b, &d) - p(&a, &c)),
                two(p(&c, &d) + p(&a, &b)),
                Integer::from(&aa - &bb) - &cc + &dd,
            ],
        ];
        Some(Rotation { m, norm })
    }

    /// The rotation of an f64 quaternion (w, x, y, z) at its exact value; `None` when a
    /// component is not finite or all are zero.
    pub fn from_f64_quaternion(q: [f64; 4]) -> Option<Rotation> {
        if q.iter().any(|x| !x.is_finite()) {
            return None;
        }
        let r = q.map(exact_f64);
        let (ints, _) = over_common_denominator(&r);
        Rotation::from_integer_quaternion(ints)
    }

    /// The inverse (transpose).
    pub fn transpose(&self) -> Rotation {
        Rotation {
            m: std::array::from_fn(|i| std::array::from_fn(|j| self.m[j][i].clone())),
            norm: self.norm.clone(),
        }
    }

    /// The matrix as rationals.
    pub fn matrix(&self) -> [[Rational; 3]; 3] {
        std::array::from_fn(|i| {
            std::array::from_fn(|j| Rational::from((self.m[i][j].clone(), self.norm.clone())))
        })
    }

    /// The matrix rounded to f64 (each entry correctly rounded).
    pub fn matrix_f64(&self) -> [[f64; 3]; 3] {
        self.matrix()
            .map(|row| row.map(|x| super::rational_to_f64(&x)))
    }

    /// `R p + t`, exact.
    pub fn apply(&self, p: &Point, t: &[Rational; 3]) -> Point {
        let h = p.homogeneous();
        let (tn, tau) = over_common_denominator(t);
        // (tau M X + norm W T, W norm tau)
        let w = Integer::from(&h[3] * &self.norm);
        let mut out: [Integer; 4] = std::array::from_fn(|i| {
            if i == 3 {
                return Integer::from(&w * &tau);
            }
            let mut s = Integer::from(&self.m[i][0] * &h[0]);
            s += &self.m[i][1] * &h[1];
            s += &self.m[i][2] * &h[2];
            s * &tau
        });
        for i in 0..3 {
            out[i] += Integer::from(&w * &tn[i]);
        }
        Point::from_homogeneous(out).expect("W > 0")
    }

    /// The image of the half-space `plane <= 0` under `x -> R x + t`, exact.
    pub fn apply_plane(&self, plane: &Plane, t: &[Rational; 3]) -> Plane {
        let c = plane.coefficients();
        let (tn, tau) = over_common_denominator(t);
        // Rn = M n / norm; plane' = (tau M n, norm tau d - (M n) . T).
        let mn: [Integer; 3] = std::array::from_fn(|i| {
            let mut s = Integer::from(&self.m[i][0] * &c[0]);
            s += &self.m[i][1] * &c[1];
            s += &self.m[i][2] * &c[2];
            s
        });
        let mut d = Integer::from(&self.norm * &tau) * &c[3];
        for i in 0..3 {
            d -= Integer::from(&mn[i] * &tn[i]);
        }
        let [x, y, z] = mn.map(|v| v * &tau);
        Plane::from_integers([x, y, z, d]).expect("a rotation keeps the normal non-zero")
    }
}

/// Quaternions the tests rotate by: the identity, a generic one, one of wildly unequal
/// components, and the 120-degree turn about (1, 1, 1).
#[cfg(test)]
pub(crate) const TEST_QUATERNIONS: [[f64; 4]; 4] = [
    [1.0, 0.0, 0.0, 0.0],
    [0.9, 0.1, -0.3, 0.2],
    [1e-300, 3.0, 1e10, -7.5],
    [0.5, 0.5, 0.5, 0.5],
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn f64_quaternions_give_exactly_orthogonal_rotations() {
        for q in TEST_QUATERNIONS {
            let r = Rotation::from_f64_quaternion(q).unwrap().matrix();
            for i in 0..3 {
                for j in 0..3 {
                    let dot = (0..3).fold(Rational::new(), |s, k| {
                        s + Rational::from(&r[i][k] * &r[j][k])
                    });
                    assert_eq!(dot, Rational::from(u8::from(i == j)), "{q:?}");
                }
            }
        }
        assert!(Rotation::from_f64_quaternion([0.0; 4]).is_none());
        assert!(Rotation::from_f64_quaternion([f64::NAN, 1.0, 0.0, 0.0]).is_none());
    }

    #[test]
    fn points_and_planes_move_together() {
        let r = Rotation::from_f64_quaternion([0.9, 0.1, -0.3, 0.2]).unwrap();
        let t = [
            Rational::from((1, 3)),
            Rational::from(-2),
            Rational::from_f64(0.1).unwrap(),
        ];
        let pts: Vec<Point> = [[1, 2, 3], [0, 0, 0], [-5, 1, 2]]
            .iter()
            .map(|p| Point::from_rationals(&p.map(Rational::from)))
            .collect();
        let plane = Plane::through(&pts[0], &pts[1], &pts[2]).unwrap();
        let probe = Point::from_rationals(&[7, -1, 4].map(Rational::from));
        let moved = r.apply_plane(&plane, &t);
        for p in &pts {
            assert_eq!(moved.side(&r.apply(p, &t)), std::cmp::Ordering::Equal);
        }
        assert_eq!(moved.side(&r.apply(&probe, &t)), plane.side(&probe));
        // The transpose undoes the rotation.
        let back = r.transpose().apply(
            &r.apply(&probe, &[Rational::new(), Rational::new(), Rational::new()]),
            &[Rational::new(), Rational::new(), Rational::new()],
        );
        assert_eq!(back, probe);
    }
}
