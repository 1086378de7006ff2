//! Grain libraries: `count` graded grains from one seed, format `polyoracle-grains/1`
//! (golden/README.md, "Grain library").
//!
//! Grain `i` (from 0) is the grain of seed `s_i` = output `i` of SplitMix64 started at the library
//! seed ([`splitmix64_output`]) with the library's parameters, so `{"op": "grain", "seed": s_i,
//! "params": ...}` reproduces it exactly. Written as a stream (one grain per line) into a
//! temporary file beside the target, then renamed: an interrupted run leaves no partial library
//! and an existing file is replaced only by a complete one.

use super::results::{Overflow, block, grain_generator_json};
use crate::exact::Precision;
use crate::exact::num::rational_string;
use crate::exact::rng::splitmix64_output;
use crate::geometry::grain::{Grain, GrainError, GrainParams, grain};
use serde_json::{Value, json};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The format tag of a grain library.
pub const LIBRARY_FORMAT: &str = "polyoracle-grains/1";

/// What to generate.
#[derive(Clone, Debug)]
pub struct LibrarySpec {
    /// Number of grains.
    pub count: u64,
    /// The library seed.
    pub seed: u64,
    /// Parameters of every grain (lengths in metres).
    pub params: GrainParams,
}

/// Why a library was not written.
#[derive(Debug)]
pub enum LibraryError {
    /// Bad parameters (the message names the field).
    Params(GrainError),
    /// A grain's value overflows f64 (its index).
    Overflow(u64),
    /// Writing failed.
    Io(PathBuf, std::io::Error),
}

impl std::fmt::Display for LibraryError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LibraryError::Params(e) => write!(f, "{e}"),
            LibraryError::Overflow(i) => write!(f, "grain {i}: a value's f64 rounding overflows"),
            LibraryError::Io(p, e) => write!(f, "{}: {e}", p.display()),
        }
    }
}

impl std::error::Error for LibraryError {}

/// The seed of grain `i` of a library with seed `seed`.
pub fn grain_seed(seed: u64, i: u64) -> u64 {
    splitmix64_output(seed, i)
}

/// The `params` object of the library header, as the `grain` op reads it.
pub fn params_json(p: &GrainParams) -> Value {
    let mut o = json!({
        "l_min": rational_string(&p.l_min),
        "scale": p.scale.iter().map(rational_string).collect::<Vec<_>>(),
        "max_rejections": p.max_rejections,
        "max_nuclei": p.max_nuclei,
    });
    if let Some(g) = &p.grading {
        o["grading"] = json!(g.iter().map(rational_string).collect::<Vec<_>>());
    }
    o
}

/// One grain's line of the library.
pub fn grain_json(index: u64, seed: u64, g: &Grain, prec: Precision) -> Result<Value, Overflow> {
    Ok(json!({
        "index": index,
        "seed": seed.to_string(),
        "generator": grain_generator_json(g),
        "polyhedron": block(&g.polyhedron, prec)?,
    }))
}

/// Generates the library and writes it to `path` atomically. `each(i, grain)` is called after
/// grain `i` is written (progress, statistics).
pub fn write_library(
    path: &Path,
    spec: &LibrarySpec,
    prec: Precision,
    mut each: impl FnMut(u64, &Grain),
) -> Result<(), LibraryError> {
    let io = |e: std::io::Error| LibraryError::Io(path.to_path_buf(), e);
    let (tmp, file) = crate::fs::TempFile::create(path, None).map_err(io)?;
    let mut out = std::io::BufWriter::new(file);
    let header = json!({
        "seed": spec.seed.to_string(),
        "count": spec.count,
        "units": "m",
        "params": params_json(&spec.params),
    });
    write!(
        out,
        "{{\"format\": \"{LIBRARY_FORMAT}\", \"library\": {header},\n \"grains\": [\n"
    )
    .map_err(io)?;
    for i in 0..spec.count {
        let s = grain_seed(spec.seed, i);
        let g = grain(s, &spec.params).map_err(LibraryError::Params)?;
        let line = grain_json(i, s, &g, prec).map_err(|Overflow| LibraryError::Overflow(i))?;
        let sep = if i + 1 < spec.count { ",\n" } else { "\n" };
        write!(out, "{line}{sep}").map_err(io)?;
        each(i, &g);
    }
    out.write_all(b"]}\n").map_err(io)?;
    let file = out.into_inner().map_err(|e| io(e.into_error()))?;
    file.sync_all().map_err(io)?;
    drop(file);
    tmp.commit().map_err(io)
}
