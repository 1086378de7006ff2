//! Files: reading case files, evaluating cases, writing result files atomically.

pub mod cases;
pub mod library;
pub mod results;

pub use crate::fs::{append_to, truncate_rows, write_atomically};
pub use cases::{CASES_FORMAT, Case, Op, parse_cases};
pub use results::{RESULTS_FORMAT, compute, evaluate, evaluate_all, results_text};
