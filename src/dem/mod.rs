//! The serial DEM engine of the paper (sections 3 and 5): rigid polyhedral bodies, the volumetric
//! contact law with incremental Coulomb shear, a leapfrog integrator, walls, checkpoints and energy
//! bookkeeping. Deterministic: f64 state updated in a fixed order with IEEE operations only
//! (no fused multiply-add, no transcendental function outside MPFR), exact contact geometry.

#![allow(clippy::needless_range_loop)] // index loops over 3-vectors read like the formulas

pub mod body;
pub mod crush;
pub mod file;
pub mod integrator;
pub mod law;
pub mod params;
pub mod run;
pub mod scene;
pub mod stage;
pub mod vec;
pub mod vtk;
