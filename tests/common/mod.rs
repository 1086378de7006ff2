//! Helpers shared by the tests: reading the golden JSON files and their numbers, failing with a
//! message that names the file or field; every file under a directory, as bytes; the binary and
//! a scratch directory; the tolerances of the comparison with YADE ([`tolerances`]).

#![allow(dead_code)] // each test file uses a subset

use serde_json::Value;
use std::path::{Path, PathBuf};

pub mod tolerances;

/// The engine's f64 3-vectors (the same IEEE operations in a fixed order), for the tests' own
/// arithmetic.
#[allow(unused_imports)] // each test file uses a subset
pub use polyoracle::dem::vec::{V3, cross, dot, norm, sub};

/// `golden/REL` of this crate.
pub fn golden(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("golden")
        .join(rel)
}

/// The JSON of `p`; a missing file fails, naming what writes it.
pub fn read_json(p: &Path, how_to_make: &str) -> Value {
    let text = std::fs::read_to_string(p).unwrap_or_else(|e| {
        panic!(
            "{} cannot be read ({e}); it is written by {how_to_make}",
            p.display()
        )
    });
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// A number, or a failure naming `what`.
pub fn num(v: &Value, what: &str) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("{what}: expected a number, got {v}"))
}

/// Three numbers.
pub fn vec3(v: &Value, what: &str) -> V3 {
    let a = v
        .as_array()
        .unwrap_or_else(|| panic!("{what}: expected [x,y,z], got {v}"));
    assert_eq!(a.len(), 3, "{what}: expected 3 components");
    [num(&a[0], what), num(&a[1], what), num(&a[2], what)]
}

/// An array.
pub fn arr<'a>(v: &'a Value, what: &str) -> &'a Vec<Value> {
    v.as_array()
        .unwrap_or_else(|| panic!("{what}: expected an array"))
}

/// Every file under `dir` except those named in `skip`, as (relative path, bytes), sorted.
pub fn files_under(dir: &Path, skip: &[&str]) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if !skip.iter().any(|s| p.file_name().unwrap() == *s) {
                out.push((
                    p.strip_prefix(dir).unwrap().to_path_buf(),
                    std::fs::read(&p).unwrap(),
                ));
            }
        }
    }
    out.sort();
    out
}

/// The polyoracle binary of this build.
pub fn bin() -> std::process::Command {
    std::process::Command::new(env!("CARGO_BIN_EXE_polyoracle"))
}

/// A fresh scratch directory for test `name` of this process (emptied if it exists).
pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("polyoracle-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Every file under `dir`, recursively, holds no non-finite number: no word "inf", "-inf", "NaN"
/// or "nan" between the separators of CSV, VTK, JSON and Markdown tables (none of these formats
/// has words of its own that are those).
pub fn assert_no_non_finite(dir: &Path) {
    for (rel, bytes) in files_under(dir, &[]) {
        let text = String::from_utf8_lossy(&bytes);
        for (i, line) in text.lines().enumerate() {
            let bad = line
                .split([',', ' ', '[', ']', ':', '|'])
                .any(|w| matches!(w.trim_matches('"'), "inf" | "-inf" | "NaN" | "nan"));
            assert!(!bad, "{}:{}: {line}", rel.display(), i + 1);
        }
    }
}

/// A canonical output rational "p/q" (lowest terms, q > 0, denominator written), or why not.
pub fn canonical_rational(v: &Value) -> Result<rug::Rational, String> {
    let s = v.as_str().ok_or_else(|| format!("not a string: {v}"))?;
    let (p, q) = s
        .split_once('/')
        .ok_or_else(|| format!("{s:?} has no denominator"))?;
    let (p, q) = (
        p.parse::<rug::Integer>()
            .map_err(|e| format!("{s:?}: {e}"))?,
        q.parse::<rug::Integer>()
            .map_err(|e| format!("{s:?}: {e}"))?,
    );
    if q <= 0 {
        return Err(format!("{s:?}: denominator not positive"));
    }
    let r = rug::Rational::from((p, q));
    if format!("{}/{}", r.numer(), r.denom()) != s {
        return Err(format!("{s:?} is not in lowest terms"));
    }
    Ok(r)
}

/// Asserts a command's exit status, showing its standard error when it differs.
pub fn assert_exit(o: &std::process::Output, code: i32) {
    assert_eq!(
        o.status.code(),
        Some(code),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// The exit status `polyoracle run` gives with these extra arguments: 3 when `--stop-after`
/// stops it (its checkpoint kept; the tests stop before the last step), else 0.
pub fn run_exit_status(extra: &[&str]) -> i32 {
    if extra.contains(&"--stop-after") {
        3
    } else {
        0
    }
}
