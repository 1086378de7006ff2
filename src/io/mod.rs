//! Files: reading case files, evaluating cases, writing result files atomically.

pub(crate) mod cases;
pub(crate) mod library;
pub(crate) mod results;

pub use cases::{CASES_FORMAT, Case, Op, case_file_text, parse_cases};
pub use library::{LibraryError, LibrarySpec, grain_seed, write_library};
pub use results::{NotOk, RESULTS_FORMAT, compute, evaluate, evaluate_all, results_text};
