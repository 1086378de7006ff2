//! The serial DEM engine of the paper (sections 3 and 5): rigid polyhedral bodies, the volumetric
//! contact law with incremental Coulomb shear, a leapfrog integrator, walls, checkpoints and energy
//! bookkeeping. Deterministic: f64 state updated in a fixed order with IEEE operations only
//! (no fused multiply-add, no transcendental function outside MPFR), exact contact geometry.

pub mod body;
