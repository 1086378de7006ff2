//! polyoracle: an exact-geometry reference implementation of the polyhedral DEM of J. Eliáš,
//! "DEM simulation of ballast oedometric test" (2014).
//!
//! The public API is the crate root (the types of the exact contact, the kernel's numbers, the
//! located input error) and one namespace per layer. The modules that hold the code are private:
//! each namespace re-exports what a user needs, so no path is deeper than
//! `polyoracle::layer::Item`, except for three modules whose names their items need
//! ([`geometry::split`], [`geometry::lazy_check`], [`dem::vec`]) and the oedometric test
//! ([`scenario::oedometer`]).
//!
//! Layers, imports flowing downward only (see `ARCHITECTURE.md`):
//! - [`error`]: the located error of every input file (where, which field, what);
//! - [`fs`]: files written atomically, never over a non-regular file, no temporary file left;
//! - [`progress`]: progress on standard error (a bar on a terminal, plain lines in a log);
//! - [`exact`]: rationals, exact points and planes, sign predicates, rounding to f64, MPFR precision;
//! - [`geometry`]: convex polyhedra: hull, half-space intersection, clipping, mass properties, the
//!   exact contact and its certified fast path, splitting, the grain generator;
//! - [`io`]: case and result files (`golden/README.md`), evaluation of cases, grain libraries;
//! - [`dem`]: the serial DEM engine (bodies, contact law, integrator, scenes, runs);
//! - [`report`]: statistics and plots for people (nothing golden);
//! - [`audit`]: another engine's state recomputed exactly, its errors reported;
//! - [`scenario`]: placement of grains in a container and the oedometric test.
//!
//! Exact: every geometric decision and every constructed point, plane, volume, centroid and inertia.
//! Rounded: f64 outputs (to nearest, ties to even, from the exact value) and MPFR quantities at a
//! documented [`Precision`].
//!
//! ```
//! use polyoracle::{ConvexPolyhedron, Point};
//! use rug::Rational;
//!
//! // The tetrahedron of the unit axes: volume 1/6, exactly.
//! let corners = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
//! let points: Vec<Point> = corners.iter().filter_map(|&c| Point::from_f64(c)).collect();
//! let tetrahedron = ConvexPolyhedron::from_points(&points).unwrap();
//! assert_eq!(tetrahedron.volume_centroid().0, Rational::from((1, 6)));
//! ```

#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![warn(unnameable_types)]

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

pub use error::{InputError, Place};
pub use exact::{DEFAULT_PRECISION, Plane, Point, Precision, Rotation, rational_to_f64};
pub use geometry::{
    Contact, ContactOutcome, ConvexPolyhedron, Face, HalfspaceError, HullError, Intersection,
    MassProperties, Principal, contact,
};

/// The README's library example, compiled and run as a doc test.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeExample;
