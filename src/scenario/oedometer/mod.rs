//! The oedometric test of the paper's section 5, end to end (`polyoracle oedometer`).
//!
//! Stages, each a scene file (`polyoracle-scene/1`) run by the engine with a driver that sets what
//! changes with time before every step (gravity, the ballast's friction, the plate's load). Each
//! stage lives in its own directory with its scene (`stage.json`), CSV rows, `checkpoint.json` and,
//! once done, `final.json`; a stage that is done is never run again, one that was interrupted
//! resumes from its checkpoint (the CSV rows after it are dropped), so an interrupted run,
//! restarted, gives the same bytes (tested).
//!
//! 1. `prep/placement`: a grain library generated in-process (the `grains` op, ballast A grading)
//!    and the sequential random placement (`super::placement`) in the cylinder of height
//!    `placement.height`; dt from the critical-step estimate of the placed grains (then fixed).
//! 2. `prep/fall`: gravity `fall.gravity_factor` g, the ballast's friction replaced by
//!    `fall.friction`, until the unbalanced-force ratio ([`unbalanced`]) is below
//!    `fall.unbalanced` after at least `fall.min_time`, at the latest at `fall.max_time`.
//! 3. Grains with a vertex above `removal.height` are removed (exact test); the others become
//!    the next stage's bodies (exact world vertices, velocities kept).
//! 4. `prep/vibrate`: `vibration.cycles` cycles of four intervals of `vibration.interval` with a
//!    horizontal acceleration of `acceleration_factor` g along +x, -x, +y, -y (as gravity: the
//!    container frame; vertical gravity `vibration.gravity_factor` g), full friction; then settling
//!    at `settle.gravity_factor` g until the unbalanced force is low again (as in the fall).
//! 5. `f0-<MPa>/` for every f0: a steel plate (a prism over the staves' polygon, radius 0.98 of the
//!    inner radius, `loading.plate_thickness` thick, its lower face at the highest grain vertex
//!    rounded up to f64), free along z only (blocked xyXYZ), loaded by
//!    F(t) = P (1 - cos(pi t / T_l)) / 2 up to the peak P at T_l, then P (1 + cos(pi (t - T_l) /
//!    T_u)) / 2 down to zero at T_l + T_u (t = n dt at the start of step n; cos correctly
//!    rounded), with crushing on. Snapshots (VTK, checkpoint) at the start, at the peak and after
//!    unloading.
//!
//! One load stage can also run from its scene file alone ([`run_load_stage`], `polyoracle
//! oedometer --stage`): a variant's `stage.json`, as it is or edited (other materials, load or
//! strength on the same packing), with the same driver, so the pipeline's own file gives the
//! pipeline's bytes (tested); [`stage_report`] draws its chart and pictures.
//!
//! The report ([`report`]) gathers the variants (and YADE's runs of the same load stages, if
//! present in `OUTDIR/yade/`) into one load-displacement chart, breakage and removed-mass charts,
//! cross-section pictures and `summary.json`. Formats: golden/README.md, "Oedometer".

mod drivers;
mod load;
mod prepare;
mod report;
mod stage;

pub use crate::scenario::config::{
    CONFIG_FORMAT, Config, MaterialConfig, PRESETS, SettleConfig, preset, resolve,
};
pub use drivers::{LOAD_HEAD, load_at, unbalanced};
pub use load::{AFTER_BREAKAGE, STAGE_SUMMARY_FORMAT, run_load_stage};
pub use report::{report, stage_report};

use crate::dem::body::Motion;
use crate::dem::file::{SceneFile, parse_scene, restore_checkpoint};
use crate::dem::run::RunError;
use crate::dem::scene::Scene;
use crate::dem::stage::Ledger;
use crate::error::InputError;
use crate::exact::exact_f64;
use crate::exact::rational_to_f64;
use crate::fs::write_atomically;
use crate::geometry::lazy::FilterCounts;
use load::load_variants;
use prepare::{prepare, top_of};
use rug::Rational;
use serde_json::{Value, json};
use stage::Budget;
use std::path::{Path, PathBuf};

/// Why the pipeline stopped.
#[derive(Debug)]
pub enum OedometerError {
    /// Bad input (configuration, or an output directory holding another run).
    Input(String),
    /// A computation failed (a grain, a picture).
    Failed(String),
    /// A scene the pipeline made (or left in its directory) is refused by the scene reader
    /// (the [`source`](std::error::Error::source)): a failure, not the user's input.
    Scene(InputError),
    /// A stage's checkpoint or final state is refused: the file and why (the source).
    Checkpoint(PathBuf, InputError),
    /// A stage stopped: a failed step, a non-finite state (the stage's last checkpoint is its
    /// last good state) or a write (the source).
    Stage(RunError),
    /// Reading or writing a file failed.
    Io(PathBuf, std::io::Error),
    /// Stopped on request (`--stop-after`) after writing a checkpoint.
    Interrupted(u64),
}

impl std::fmt::Display for OedometerError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OedometerError::Input(m) | OedometerError::Failed(m) => f.write_str(m),
            OedometerError::Scene(e) => write!(f, "{e}"),
            OedometerError::Checkpoint(p, e) => write!(f, "{}: {e}", p.display()),
            OedometerError::Stage(e) => write!(f, "{e}"),
            OedometerError::Io(p, e) => write!(f, "{}: {e}", p.display()),
            OedometerError::Interrupted(n) => {
                write!(f, "stopped as asked after {n} steps (checkpoint written)")
            }
        }
    }
}

impl std::error::Error for OedometerError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            OedometerError::Input(_) | OedometerError::Failed(_) => None,
            OedometerError::Interrupted(_) => None,
            OedometerError::Scene(e) | OedometerError::Checkpoint(_, e) => Some(e),
            OedometerError::Stage(e) => Some(e),
            OedometerError::Io(_, e) => Some(e),
        }
    }
}

type Res<T> = Result<T, OedometerError>;

fn io(p: &Path) -> impl Fn(std::io::Error) -> OedometerError + '_ {
    move |e| OedometerError::Io(p.to_path_buf(), e)
}

/// Where the pipeline is, for a progress display.
#[derive(Clone, Debug)]
pub struct Progress {
    /// Stage ("placement", "fall", "vibrate", "f0-500").
    pub stage: String,
    /// Phase within the stage ("vibration 3/12", "settling", "loading", ...).
    pub phase: String,
    /// Steps done in the stage.
    pub step: u64,
    /// Steps at most.
    pub max_steps: u64,
    /// Simulated time of the stage, s.
    pub time: f64,
}

/// Options of a run.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// Stop after the shared preparation (placement, fall, vibration, settling).
    pub prepare_only: bool,
    /// Stop (as if killed, after a checkpoint) after this many steps in this process.
    pub stop_after: Option<u64>,
    /// Variants run side by side (threads; at least 1). The results do not depend on it.
    pub jobs: usize,
}

/// The index of the ballast in every stage's materials ([`materials_json`]).
pub(super) const BALLAST: usize = 0;

/// A grain: an active free body with no blocked degree of freedom (not a wall, not the plate).
fn is_grain(b: &crate::dem::body::Body) -> bool {
    b.active && b.motion == Motion::Free && !b.blocked.iter().any(|x| *x)
}

fn read_json(path: &Path) -> Res<Value> {
    let text = std::fs::read_to_string(path).map_err(io(path))?;
    crate::fs::parse_json(&text)
        .map_err(|e| OedometerError::Failed(format!("{}: not JSON: {e}", path.display())))
}

/// Writes `timing.json`: `timing`'s wall times, with every stage's ledger under `stages` (the
/// directories of OUTDIR and of OUTDIR/prep that have one) and the sum of their counters as
/// `filter_counts`.
fn write_timing(out: &Path, timing: &mut Value) -> Res<()> {
    let mut stages = serde_json::Map::new();
    let mut counts = FilterCounts::default();
    for parent in [out.to_path_buf(), out.join("prep")] {
        let Ok(entries) = std::fs::read_dir(&parent) else {
            continue;
        };
        let mut dirs: Vec<_> = entries.flatten().map(|e| e.path()).collect();
        dirs.sort();
        for dir in dirs {
            if let Some(l) = Ledger::read(&dir) {
                counts.add(&l.counts);
                let rel = dir.strip_prefix(out).unwrap_or(&dir);
                stages.insert(rel.to_string_lossy().into_owned(), l.to_json());
            }
        }
    }
    timing["filter_counts"] = counts.to_json();
    timing["stages"] = Value::Object(stages);
    write_json(&out.join("timing.json"), timing)
}

fn write_json(path: &Path, v: &Value) -> Res<()> {
    let text = serde_json::to_string(v).expect("JSON") + "\n";
    write_atomically(path, &text).map_err(io(path))
}

fn restore(path: &Path) -> Res<SceneFile> {
    restore_checkpoint(&read_json(path)?)
        .map_err(|e| OedometerError::Checkpoint(path.to_path_buf(), e))
}

/// Steps for a duration (at least 1 when positive).
fn steps_for(t: f64, dt: f64) -> u64 {
    ((t / dt).round() as u64).max(u64::from(t > 0.0))
}

/// Megapascal label of an f0 (Pa): "f0-500", or "f0-4.5" for fractions.
pub fn variant_name(f0: f64) -> String {
    format!("f0-{}", f0 / 1e6)
}

/// The library grain a body comes from (a piece's root parent).
fn root_of(scene: &Scene, body: usize) -> usize {
    let mut b = body;
    'up: loop {
        for br in &scene.breakages {
            if br.pieces.contains(&b) {
                b = br.body;
                continue 'up;
            }
        }
        return b;
    }
}

/// Total mass of the grains, kg: the exact sum of density times exact volume, rounded once.
fn mass_of(scene: &Scene) -> f64 {
    let mut m = Rational::new();
    for b in scene.bodies.iter().filter(|b| is_grain(b)) {
        let rho = exact_f64(scene.materials[b.material].density);
        m += rho * &b.volume;
    }
    rational_to_f64(&m)
}

/// The rows of a CSV file as column -> number maps (non-numbers left out).
pub fn read_rows(path: &Path) -> Res<Vec<std::collections::BTreeMap<String, f64>>> {
    let text = std::fs::read_to_string(path).map_err(io(path))?;
    let mut lines = text.lines();
    let head: Vec<String> = lines
        .next()
        .unwrap_or("")
        .split(',')
        .map(str::to_string)
        .collect();
    Ok(lines
        .map(|l| {
            head.iter()
                .zip(l.split(','))
                .filter_map(|(h, c)| c.parse::<f64>().ok().map(|x| (h.clone(), x)))
                .collect()
        })
        .collect())
}

/// Runs the pipeline into `out` (module documentation): the preparation, then every f0 variant
/// of `cfg`, then the report; resumes whatever an earlier run left. `doc` is the full
/// configuration (written to `out/config.json`; a directory holding another configuration is
/// refused).
pub fn run(
    doc: &Value,
    cfg: &Config,
    out: &Path,
    opts: &Options,
    progress: &mut dyn FnMut(Progress),
) -> Res<Value> {
    std::fs::create_dir_all(out).map_err(io(out))?;
    let cfg_path = out.join("config.json");
    let mut base = doc.clone();
    base["crushing"]["f0"] = json!(null);
    if cfg_path.exists() {
        let mut old = read_json(&cfg_path)?;
        old["crushing"]["f0"] = json!(null);
        if old != base {
            return Err(OedometerError::Input(format!(
                "{}: this directory holds a run of another configuration (only crushing.f0 may \
                 differ); use a new output directory",
                cfg_path.display()
            )));
        }
    }
    write_json(&cfg_path, doc)?;
    let started = std::time::Instant::now();
    let mut timing = read_json(&out.join("timing.json")).unwrap_or_else(|_| json!({}));
    let mut budget = Budget(opts.stop_after, 0);
    let prep = prepare(cfg, out, &mut budget, progress)?;
    timing["prep"] =
        json!(timing["prep"].as_f64().unwrap_or(0.0) + started.elapsed().as_secs_f64());
    write_timing(out, &mut timing)?;
    let mut record = json!({
        "format": "polyoracle-oedometer-summary/1",
        "name": cfg.name,
        "dt": prep.dt,
        "placement": prep.placement,
        "fall": prep.fall,
        "removal": prep.removal,
        "vibrate": prep.vibrate,
    });
    if opts.prepare_only {
        return Ok(record);
    }
    let settled_scene = parse_scene(&prep.settled).map_err(OedometerError::Scene)?;
    let top = top_of(&settled_scene.scene)
        .ok_or_else(|| OedometerError::Failed("no grain in the settled packing".into()))?;
    let variants = load_variants(
        cfg,
        out,
        opts,
        &prep,
        &top,
        &mut budget,
        &mut timing,
        progress,
    )?;
    record["sample"] = json!({
        "grains": settled_scene.scene.bodies.iter().filter(|b| is_grain(b)).count(),
        "mass": mass_of(&settled_scene.scene),
        "height": rational_to_f64(&top),
    });
    record["variants"] = json!(variants);
    write_json(&out.join("summary.json"), &record)?;
    Ok(record)
}
