//! The global parameters of a scene: the time step, gravity, damping and the MPFR precision. Its
//! own module, below the scene and the integrator, so that both read it and neither imports the
//! other for it.

use super::vec::V3;
use crate::exact::Precision;

/// Global parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Time step, s.
    pub dt: f64,
    /// Gravity, m/s^2.
    pub gravity: V3,
    /// Local non-viscous damping coefficient (YADE's form), 0 <= d < 1.
    pub damping: f64,
    /// MPFR precision of the contact normals and body frames.
    pub precision: Precision,
}
