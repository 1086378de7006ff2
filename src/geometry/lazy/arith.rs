//! The arithmetic of a construction level ([`super::construct`]): rigorous enclosures, either
//! double-double balls ([`Dd`], the first level) or MPFR intervals at a precision ([`Interval`],
//! the others). Every operation encloses the exact result; every decision is proved or refused.

use crate::exact::Precision;
use crate::exact::dd::Dd;
use crate::exact::interval::Interval;
use crate::geometry::enclosure::LocalEnclosure;
use crate::geometry::polyhedron::ConvexPolyhedron;

/// A rigorous enclosure type of one level. `Level` is what fixes its precision.
pub(super) trait Encl: Clone + Sized {
    /// The level's parameter (the MPFR precision, or nothing).
    type Level: Copy;
    /// The exact f64 `x`.
    fn f64(x: f64, level: Self::Level) -> Self;
    fn add(&self, o: &Self) -> Self;
    fn sub(&self, o: &Self) -> Self;
    fn mul(&self, o: &Self) -> Self;
    /// Square (non-negative).
    fn square(&self) -> Self;
    /// `sum_k s_k x_k y_k` (s_k = -1 where the flag is set).
    fn dot(terms: &[(&Self, &Self, bool)], level: Self::Level) -> Self;
    /// Quotient by an enclosure of positive values (`None` otherwise).
    fn div_positive(&self, o: &Self) -> Option<Self>;
    /// Quotient by an enclosure that excludes 0 (`None` otherwise).
    fn div_nonzero(&self, o: &Self) -> Option<Self>;
    /// Square root of an enclosure of non-negative values (`None` when not enclosed).
    fn sqrt(&self) -> Option<Self>;
    /// The f64 every enclosed value rounds to, if there is one.
    fn round_f64(&self) -> Option<f64>;
    /// The MPFR interval at `p` bits enclosing it (for the normal's certificate).
    fn interval(&self, p: Precision) -> Interval;
    /// The local vertex `i` of `shape`, enclosed (`None` when it cannot be at this level).
    fn vertex(
        local: &LocalEnclosure,
        shape: &ConvexPolyhedron,
        i: usize,
        level: Self::Level,
    ) -> Option<[Self; 3]>;
    /// The integer coefficients of face `f`'s plane, enclosed.
    fn plane(
        local: &LocalEnclosure,
        shape: &ConvexPolyhedron,
        f: usize,
        level: Self::Level,
    ) -> Option<[Self; 4]>;
}

impl Encl for Dd {
    type Level = ();
    fn f64(x: f64, _: ()) -> Dd {
        Dd::from_f64(x)
    }
    fn add(&self, o: &Dd) -> Dd {
        Dd::add(self, o)
    }
    fn sub(&self, o: &Dd) -> Dd {
        Dd::sub(self, o)
    }
    fn mul(&self, o: &Dd) -> Dd {
        Dd::mul(self, o)
    }
    fn square(&self) -> Dd {
        Dd::square(self)
    }
    fn dot(terms: &[(&Dd, &Dd, bool)], _: ()) -> Dd {
        Dd::dot(terms)
    }
    fn div_positive(&self, o: &Dd) -> Option<Dd> {
        Dd::div_positive(self, o)
    }
    fn div_nonzero(&self, o: &Dd) -> Option<Dd> {
        Dd::div_nonzero(self, o)
    }
    fn sqrt(&self) -> Option<Dd> {
        Dd::sqrt(self)
    }
    fn round_f64(&self) -> Option<f64> {
        Dd::round_f64(self)
    }
    fn interval(&self, p: Precision) -> Interval {
        Dd::interval(self, p)
    }
    fn vertex(local: &LocalEnclosure, _: &ConvexPolyhedron, i: usize, _: ()) -> Option<[Dd; 3]> {
        local.dd_vertices.as_ref().map(|v| v[i])
    }
    fn plane(local: &LocalEnclosure, _: &ConvexPolyhedron, f: usize, _: ()) -> Option<[Dd; 4]> {
        local.dd_planes.as_ref().map(|p| p[f])
    }
}

impl Encl for Interval {
    type Level = Precision;
    fn f64(x: f64, p: Precision) -> Interval {
        Interval::from_f64(x, p)
    }
    fn add(&self, o: &Interval) -> Interval {
        Interval::add(self, o)
    }
    fn sub(&self, o: &Interval) -> Interval {
        Interval::sub(self, o)
    }
    fn mul(&self, o: &Interval) -> Interval {
        Interval::mul(self, o)
    }
    fn square(&self) -> Interval {
        Interval::square(self)
    }
    fn dot(terms: &[(&Interval, &Interval, bool)], p: Precision) -> Interval {
        Interval::dot(terms, p)
    }
    fn div_positive(&self, o: &Interval) -> Option<Interval> {
        Interval::div_positive(self, o)
    }
    fn div_nonzero(&self, o: &Interval) -> Option<Interval> {
        Interval::div_nonzero(self, o)
    }
    fn sqrt(&self) -> Option<Interval> {
        Some(Interval::sqrt(self))
    }
    fn round_f64(&self) -> Option<f64> {
        Interval::round_f64(self)
    }
    fn interval(&self, _: Precision) -> Interval {
        self.clone()
    }
    /// From the shape's cache at the first MPFR level, else from the exact vertex.
    fn vertex(
        local: &LocalEnclosure,
        shape: &ConvexPolyhedron,
        i: usize,
        p: Precision,
    ) -> Option<[Interval; 3]> {
        if p.bits() == super::LEVELS[0] {
            return Some(local.mpfr_vertices[i].clone());
        }
        let h = shape.vertices()[i].homogeneous();
        Some(std::array::from_fn(|k| {
            Interval::from_ratio(&h[k], &h[3], p)
        }))
    }
    fn plane(
        local: &LocalEnclosure,
        shape: &ConvexPolyhedron,
        f: usize,
        p: Precision,
    ) -> Option<[Interval; 4]> {
        if p.bits() == super::LEVELS[0] {
            return Some(local.mpfr_planes[f].clone());
        }
        let c = shape.faces()[f].plane.coefficients();
        Some(std::array::from_fn(|k| Interval::from_integer(&c[k], p)))
    }
}
