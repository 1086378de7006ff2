//! Reports for people: statistics of grain sets and their plots. Built on [`crate::io`] and
//! [`crate::geometry`]. Nothing here feeds a golden file: the statistics are f64 computations on
//! exact (or correctly rounded) per-grain quantities, and the pictures are for looking at.

pub mod grain_stats;
pub mod plot;
pub mod render;
