//! Exact geometry on convex polyhedra: the hull, half-space intersection, clipping, mass
//! properties. Built only on [`crate::exact`].

pub(crate) mod broad_phase;
pub(crate) mod contact;
pub(crate) mod enclosure;
pub(crate) mod grain;
pub(crate) mod halfspace;
pub(crate) mod hull;
pub(crate) mod lazy;
pub mod lazy_check;
pub(crate) mod mass;
pub(crate) mod normal;
pub(crate) mod plain;
pub(crate) mod polyhedron;
pub(crate) mod sieve;
pub mod split;
mod sturm;
pub(crate) mod voronoi;

pub use broad_phase::{Aabb, candidate_pairs};
pub use contact::{
    Candidate, FaceOrigin, IndexMaps, NormalStatus, Overlap, SeparatingPlane, TouchKind, Towards,
    edges, find_separating_plane,
};
pub use enclosure::{LocalEnclosure, WorldEnclosure, hint_separates};
pub use grain::{Grain, GrainError, GrainParams, nuclei};
pub use lazy::{CertifiedOverlap, EXACT_ONLY_VAR, FilterCounts, Lazy, Posed, Stage, lazy_contact};
pub use plain::{PlainShape, plain_contact};
pub use sieve::SieveSize;

pub use contact::{Contact, ContactError, ContactOutcome, contact};
pub use halfspace::{HalfspaceError, Intersection};
pub use hull::HullError;
pub use mass::{MassProperties, Principal};
pub use polyhedron::{ConvexPolyhedron, Face};
