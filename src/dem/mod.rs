//! The serial DEM engine of the paper (sections 3 and 5): rigid polyhedral bodies, the volumetric
//! contact law with incremental Coulomb shear, a leapfrog integrator, walls, checkpoints and energy
//! bookkeeping. Deterministic: f64 state updated in a fixed order with IEEE operations only
//! (no fused multiply-add, no transcendental function outside MPFR), exact contact geometry.

#![allow(clippy::needless_range_loop)] // index loops over 3-vectors read like the formulas

pub(crate) mod body;
pub(crate) mod crush;
pub(crate) mod file;
pub(crate) mod integrator;
pub(crate) mod law;
pub(crate) mod params;
pub(crate) mod run;
pub(crate) mod scene;
pub(crate) mod stage;
pub mod vec;
pub(crate) mod vtk;

pub use body::{Body, BodyError, Motion, State as BodyState};
pub use crush::{Breakage, CheckRecord, Crushing, PieceRecord};
pub use file::{SceneFile, checkpoint_json, parse_scene, restore_checkpoint, scene_at};
pub use integrator::Energy;
pub use law::{ContactForces, ContactRecord, ContactState, Material, tan_correctly_rounded};
pub use params::Params;
pub use run::{RunError, Start, run};
pub use scene::{Scene, StepError};
pub use stage::Ledger;
