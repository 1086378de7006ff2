//! polyoracle: an exact-geometry reference implementation of the polyhedral DEM of J. Eliáš,
//! "DEM simulation of ballast oedometric test" (2014).
//!
//! Layers, imports flowing downward only (see `ARCHITECTURE.md`):
//! - [`error`]: the located error of every input file (where, which field, what);
//! - [`fs`]: files written atomically, never over a non-regular file, no temporary file left;
//! - [`progress`]: progress on standard error (a bar on a terminal, plain lines in a log);
//! - [`exact`]: rationals, exact points and planes, sign predicates, rounding to f64, MPFR precision;
//! - [`geometry`]: convex polyhedra: hull, half-space intersection, clipping, mass properties;
//! - [`io`]: case and result files (`golden/README.md`), evaluation of cases, grain libraries;
//! - [`dem`]: the serial DEM engine (bodies, contact law, integrator, scenes);
//! - [`report`]: statistics and plots for people (nothing golden);
//! - [`audit`]: another engine's state recomputed exactly, its errors reported.
//!
//! Exact: every geometric decision and every constructed point, plane, volume, centroid and inertia.
//! Rounded: f64 outputs (to nearest, ties to even, from the exact value) and MPFR quantities at a
//! documented [`exact::Precision`].

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod audit;
pub mod dem;
pub mod error;
pub mod exact;
pub mod fs;
pub mod geometry;
pub mod io;
pub mod progress;
pub mod report;
pub mod scenario;

pub use geometry::{
    Contact, ContactOutcome, ConvexPolyhedron, Face, HalfspaceError, HullError, Intersection,
    MassProperties, Principal, contact,
};
