//! Exact geometry on convex polyhedra: the hull, half-space intersection, clipping, mass
//! properties. Built only on [`crate::exact`].

pub mod broad_phase;
pub mod contact;
pub mod enclosure;
pub mod grain;
pub mod halfspace;
pub mod hull;
pub mod lazy;
pub mod lazy_check;
pub mod mass;
pub mod normal;
pub mod plain;
pub mod polyhedron;
pub mod sieve;
pub mod split;
mod sturm;
pub mod voronoi;

pub use contact::{Contact, ContactError, ContactOutcome, contact};
pub use halfspace::{HalfspaceError, Intersection};
pub use hull::HullError;
pub use mass::{MassProperties, Principal};
pub use polyhedron::{ConvexPolyhedron, Face};
