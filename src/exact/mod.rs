//! The exact layer: rationals, exact points and planes, sign predicates, rounding to f64 and the
//! MPFR precision parameter. Nothing in this layer rounds except [`num::rational_to_f64`] (to
//! nearest, ties to even) and MPFR computations at an explicit [`mpfr::Precision`].

pub mod f64_interval;
pub mod interval;
pub mod mpfr;
pub mod num;
pub mod point;
pub mod predicates;
pub mod rng;
pub mod rotation;

pub use mpfr::{DEFAULT_PRECISION, Precision};
pub use num::{
    exact_f64, parse_json_number, parse_rational_string, rational_string, rational_to_f64,
};
pub use point::{Plane, Point};
pub use predicates::{orient3d, orient3d_exact};
pub use rotation::Rotation;
