//! Scenarios built from the layers below: the oedometric test of the paper, starting
//! with the sequential random placement of its grains ([`placement`]).

pub mod config;
pub mod oedometer;
pub mod placement;
