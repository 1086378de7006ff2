//! Scenarios built from the layers below: the oedometric test of the paper, starting
//! with the sequential random placement of its grains (`placement`).

pub(crate) mod config;
pub mod oedometer;
pub(crate) mod placement;

pub use placement::{
    ContainerBody, Cylinder, MAX_STAVES, Placed, Placement, PlacementSpec, SceneParams, place,
    scene_text,
};
