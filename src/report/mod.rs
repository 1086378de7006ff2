//! Reports for people: statistics of grain sets and their plots. Built on [`crate::io`] and
//! [`crate::geometry`]. Nothing here feeds a golden file: the statistics are f64 computations on
//! exact (or correctly rounded) per-grain quantities, and the pictures are for looking at.

pub(crate) mod grain_stats;
pub(crate) mod plot;
pub(crate) mod render;

pub use grain_stats::{GrainSet, GrainStat, markdown, read_grains, stats_json};
pub use plot::{csv_series, grain_histograms, line_chart, png_atomically};
pub use render::{Drawn, Panel, section_png, view_png};
