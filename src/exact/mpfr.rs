//! MPFR working precision: the one documented parameter of every irrational quantity.
//!
//! Irrational values (principal axes of inertia, the shell curve's covariance, contact normals
//! and normal forces, square roots) are computed with `rug::Float` at a [`Precision`]. Every function that takes a
//! precision says what is exact, what is rounded, and how the f64 it outputs relates to the exact
//! value.

/// MPFR precision in bits of significand.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Precision(pub u32);

/// Default MPFR precision: 256 bits (about 77 decimal digits), far beyond the 53 bits of an f64
/// output, so that the last rounding to f64 is the only visible one except in near-tie cases.
pub const DEFAULT_PRECISION: Precision = Precision(256);

impl Default for Precision {
    fn default() -> Self {
        DEFAULT_PRECISION
    }
}

impl Precision {
    /// The number of bits.
    pub fn bits(self) -> u32 {
        self.0
    }
}
