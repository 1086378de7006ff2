//! The exact layer: rationals, exact points and planes, sign predicates, rounding to f64 and the
//! MPFR precision parameter. Nothing in this layer rounds except [`num::rational_to_f64`] (to
//! nearest, ties to even), MPFR computations at an explicit [`mpfr::Precision`], and the
//! rigorous enclosures (outward-rounded f64 intervals, double-double balls, MPFR intervals),
//! whose rounding is accounted for in their bounds.

pub(crate) mod dd;
pub(crate) mod f64_interval;
pub(crate) mod interval;
pub(crate) mod mpfr;
pub(crate) mod num;
pub(crate) mod point;
pub(crate) mod predicates;
pub(crate) mod rng;
pub(crate) mod rotation;

pub use mpfr::{DEFAULT_PRECISION, Precision};
pub use num::NumberError;
pub use num::{
    exact_f64, parse_decimal_exact, parse_json_number, parse_rational_string, points_json,
    rational_json, rational_string, rational_to_f64,
};
pub use point::{Plane, Point};
pub use predicates::{orient3d, orient3d_exact};
pub use rng::Xoshiro256StarStar;
pub use rotation::Rotation;
