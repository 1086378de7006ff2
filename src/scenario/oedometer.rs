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
//!    and the sequential random placement ([`super::placement`]) in the cylinder of height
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
//! The report ([`report`]) gathers the variants (and YADE's runs of the same load stages, if
//! present in `OUTDIR/yade/`) into one load-displacement chart, breakage and removed-mass charts,
//! cross-section pictures and `summary.json`. Formats: golden/README.md, "Oedometer".

use super::config::Config;
use super::placement::{Cylinder, Placement, PlacementSpec, SceneParams, place, scene_text};
use crate::dem::body::Motion;
use crate::dem::file::{SceneFile, checkpoint_json, parse_scene, restore_checkpoint, scene_at};
use crate::dem::run::{BREAKAGES_HEAD, breakage_rows};
use crate::dem::scene::{Scene, StepError};
use crate::dem::vec::{add, norm, scale};
use crate::dem::vtk::{Collection, write_snapshot};
use crate::exact::{rational_string, rational_to_f64};
use crate::fs::write_atomically;
use crate::geometry::ConvexPolyhedron;
use crate::geometry::grain::grain;
use crate::geometry::lazy::FilterCounts;
use crate::io::library::grain_seed;
use rug::{Float, Rational};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

/// Why the pipeline stopped.
#[derive(Debug)]
pub enum OedometerError {
    /// Bad input (configuration, or an output directory holding another run).
    Input(String),
    /// A computation failed (a step, a grain, a picture).
    Failed(String),
    /// Reading or writing a file failed.
    Io(PathBuf, std::io::Error),
    /// Stopped on request (`--stop-after`) after writing a checkpoint.
    Interrupted(u64),
    /// A step made the state non-finite; the stage's last checkpoint is its last good state.
    NonFinite(String),
}

impl std::fmt::Display for OedometerError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OedometerError::Input(m) | OedometerError::Failed(m) | OedometerError::NonFinite(m) => {
                f.write_str(m)
            }
            OedometerError::Io(p, e) => write!(f, "{}: {e}", p.display()),
            OedometerError::Interrupted(n) => {
                write!(f, "stopped as asked after {n} steps (checkpoint written)")
            }
        }
    }
}

impl std::error::Error for OedometerError {}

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

/// cos, correctly rounded (MPFR at 53 bits).
fn cos_cr(x: f64) -> f64 {
    Float::with_val(53, x).cos().to_f64()
}

/// sin, correctly rounded (MPFR at 53 bits).
fn sin_cr(x: f64) -> f64 {
    Float::with_val(53, x).sin().to_f64()
}

/// The plate's load at time t (module documentation), N, positive downwards.
pub fn load_at(t: f64, peak: f64, load_time: f64, unload_time: f64) -> f64 {
    use std::f64::consts::PI;
    if t <= load_time {
        peak * (1.0 - cos_cr(PI * t / load_time)) / 2.0
    } else if t <= load_time + unload_time {
        peak * (1.0 + cos_cr(PI * (t - load_time) / unload_time)) / 2.0
    } else {
        0.0
    }
}

/// A grain: an active free body with no blocked degree of freedom (not a wall, not the plate).
fn is_grain(b: &crate::dem::body::Body) -> bool {
    b.active && b.motion == Motion::Free && !b.blocked.iter().any(|x| *x)
}

/// The unbalanced-force ratio of the last step (YADE's `unbalancedForce`): the mean over free
/// bodies without blocked degrees of freedom of |contact force + external force + m g|, divided
/// by the mean over contacts of |contact force|; `None` without contacts.
pub fn unbalanced(scene: &Scene) -> Option<f64> {
    if scene.last_contacts.is_empty() {
        return None;
    }
    let g = scene.params.gravity;
    let (mut sum, mut n) = (0.0, 0u64);
    for (i, b) in scene.bodies.iter().enumerate() {
        if !is_grain(b) {
            continue;
        }
        let f = add(
            add(scene.last_forces[i], b.external_force),
            scale(b.mass, g),
        );
        sum += norm(f);
        n += 1;
    }
    let contact: f64 = scene
        .last_contacts
        .iter()
        .map(|c| norm(c.forces.force))
        .fold(0.0, |a, b| a + b);
    let mean_c = contact / scene.last_contacts.len() as f64;
    (n > 0 && mean_c > 0.0).then(|| (sum / n as f64) / mean_c)
}

/// What a stage driver does around each step.
trait Driver {
    /// The phase at `step` (steps done), for progress and CSV rows.
    fn phase(&self, step: u64) -> String;
    /// Sets what changes with time before the step from `scene.step` to `scene.step + 1`.
    fn before(&self, scene: &mut Scene);
    /// After a step: is the stage over?
    fn done(&self, scene: &Scene) -> bool;
    /// At most this many steps.
    fn max_steps(&self) -> u64;
    /// A snapshot name at this step (after it), if any.
    fn snapshot(&self, _step: u64) -> Option<&'static str> {
        None
    }
    /// The CSV header (ends in a newline).
    fn head(&self) -> &'static str;
    /// The CSV row of the scene's state (ends in a newline).
    fn row(&self, scene: &Scene) -> String;
}

const PREP_HEAD: &str =
    "step,time,phase,kinetic,unbalanced,contacts,max_z,gravity_x,gravity_y,gravity_z\n";

fn prep_row(scene: &Scene, phase: &str) -> String {
    let max_z = scene
        .bodies
        .iter()
        .filter(|b| b.active && b.motion == Motion::Free)
        .map(|b| b.state.pos[2])
        .fold(f64::NEG_INFINITY, f64::max);
    let g = scene.params.gravity;
    format!(
        "{},{:e},{phase},{:e},{},{},{:e},{:e},{:e},{:e}\n",
        scene.step,
        scene.time,
        scene.kinetic_energy(),
        unbalanced(scene).map_or("".into(), |u| format!("{u:e}")),
        scene.last_contacts.len(),
        max_z,
        g[0],
        g[1],
        g[2]
    )
}

/// Ends on a low unbalanced force after a minimum number of steps.
fn settled(scene: &Scene, from: u64, min: u64, max: u64, threshold: f64) -> bool {
    let s = scene.step;
    s >= from + max || (s >= from + min && unbalanced(scene).is_some_and(|u| u < threshold))
}

struct Fall {
    gravity: f64,
    friction: f64,
    min: u64,
    max: u64,
    threshold: f64,
}

impl Driver for Fall {
    fn phase(&self, _: u64) -> String {
        "fall".into()
    }
    fn before(&self, scene: &mut Scene) {
        scene.params.gravity = [0.0, 0.0, -self.gravity];
        scene.materials[BALLAST].friction = self.friction;
    }
    fn done(&self, scene: &Scene) -> bool {
        settled(scene, 0, self.min, self.max, self.threshold)
    }
    fn max_steps(&self) -> u64 {
        self.max
    }
    fn head(&self) -> &'static str {
        PREP_HEAD
    }
    fn row(&self, scene: &Scene) -> String {
        prep_row(scene, "fall")
    }
}

struct Vibrate {
    interval: u64,
    intervals: u64,
    acceleration: f64,
    vertical: f64,
    settle_gravity: f64,
    min: u64,
    max: u64,
    threshold: f64,
}

impl Driver for Vibrate {
    fn phase(&self, step: u64) -> String {
        let k = step / self.interval;
        if k < self.intervals {
            format!("vibration {}/{}", k + 1, self.intervals)
        } else {
            "settling".into()
        }
    }
    fn before(&self, scene: &mut Scene) {
        let k = scene.step / self.interval;
        scene.params.gravity = if k < self.intervals {
            let (x, y) = [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)][(k % 4) as usize];
            [x * self.acceleration, y * self.acceleration, -self.vertical]
        } else {
            [0.0, 0.0, -self.settle_gravity]
        };
    }
    fn done(&self, scene: &Scene) -> bool {
        settled(
            scene,
            self.interval * self.intervals,
            self.min,
            self.max,
            self.threshold,
        )
    }
    fn max_steps(&self) -> u64 {
        self.interval * self.intervals + self.max
    }
    fn head(&self) -> &'static str {
        PREP_HEAD
    }
    fn row(&self, scene: &Scene) -> String {
        let phase = self.phase(scene.step.saturating_sub(1));
        prep_row(scene, &phase)
    }
}

/// Columns of a load stage's `series.csv` (YADE's runs of the same stage write the same ones,
/// without `floor_fz` and `staves_fz`).
pub const LOAD_HEAD: &str = "step,time,applied_force,plate_z,displacement,plate_fz,floor_fz,bodies,volume,breakages,removed_volume,staves_fz\n";

/// The columns of a load stage begun by a version before `staves_fz`: such a stage continues in
/// its own columns, so that a long run resumes across versions.
const LOAD_HEAD_WITHOUT_STAVES: &str = "step,time,applied_force,plate_z,displacement,plate_fz,floor_fz,bodies,volume,breakages,removed_volume\n";

struct Load {
    plate: usize,
    floor: usize,
    /// The staves, whose total contact force is a column, unless the stage's series was begun
    /// without it (`None`).
    staves: Option<Vec<usize>>,
    plate_z0: f64,
    volume0: Rational,
    peak: f64,
    load_time: f64,
    unload_time: f64,
    steps: u64,
    peak_step: u64,
    dt: f64,
}

impl Load {
    fn force(&self, step: u64) -> f64 {
        load_at(
            step as f64 * self.dt,
            self.peak,
            self.load_time,
            self.unload_time,
        )
    }
}

/// The exact total volume of the active crushable bodies.
fn crushable_volume(scene: &Scene) -> Rational {
    let mut v = Rational::new();
    for b in scene
        .bodies
        .iter()
        .filter(|b| b.active && scene.materials[b.material].crushable)
    {
        v += &b.volume;
    }
    v
}

impl Driver for Load {
    fn phase(&self, step: u64) -> String {
        if step < self.peak_step {
            "loading".into()
        } else {
            "unloading".into()
        }
    }
    fn before(&self, scene: &mut Scene) {
        let f = self.force(scene.step);
        scene.bodies[self.plate].external_force = [0.0, 0.0, -f];
    }
    fn done(&self, scene: &Scene) -> bool {
        scene.step >= self.steps
    }
    fn max_steps(&self) -> u64 {
        self.steps
    }
    fn snapshot(&self, step: u64) -> Option<&'static str> {
        if step == self.peak_step {
            Some("peak")
        } else if step == self.steps {
            Some("end")
        } else {
            None
        }
    }
    fn head(&self) -> &'static str {
        if self.staves.is_some() {
            LOAD_HEAD
        } else {
            LOAD_HEAD_WITHOUT_STAVES
        }
    }
    fn row(&self, scene: &Scene) -> String {
        let z = scene.bodies[self.plate].state.pos[2];
        let v = crushable_volume(scene);
        let removed = Rational::from(&self.volume0 - &v);
        let bodies = scene
            .bodies
            .iter()
            .filter(|b| b.active && scene.materials[b.material].crushable)
            .count();
        let staves = self.staves.as_ref().map_or(String::new(), |s| {
            let f: f64 = s.iter().map(|&i| scene.last_forces[i][2]).sum();
            format!(",{f:e}")
        });
        format!(
            "{},{:e},{:e},{:e},{:e},{:e},{:e},{},{:e},{},{:e}{}\n",
            scene.step,
            scene.time,
            self.force(scene.step),
            z,
            self.plate_z0 - z,
            scene.last_forces[self.plate][2],
            scene.last_forces[self.floor][2],
            bodies,
            rational_to_f64(&v),
            scene.breakages.len(),
            rational_to_f64(&removed),
            staves
        )
    }
}

/// The header line (with its newline) of a stage's `series.csv`, if the file has one.
fn series_head(dir: &Path) -> Option<String> {
    let text = std::fs::read_to_string(dir.join("series.csv")).ok()?;
    text.split_inclusive('\n').next().map(String::from)
}

fn append(path: &Path, text: &str) -> Res<()> {
    crate::fs::append_to(path, text).map_err(io(path))
}

fn truncate_csv(path: &Path, head: &str, step: u64) -> Res<()> {
    crate::fs::truncate_rows(path, head, step).map_err(io(path))
}

fn read_json(path: &Path) -> Res<Value> {
    let text = std::fs::read_to_string(path).map_err(io(path))?;
    crate::fs::parse_json(&text)
        .map_err(|e| OedometerError::Failed(format!("{}: not JSON: {e}", path.display())))
}

fn write_json(path: &Path, v: &Value) -> Res<()> {
    let text = serde_json::to_string(v).expect("JSON") + "\n";
    write_atomically(path, &text).map_err(io(path))
}

fn restore(path: &Path) -> Res<SceneFile> {
    restore_checkpoint(&read_json(path)?)
        .map_err(|e| OedometerError::Failed(format!("{}: {e}", path.display())))
}

/// Steps left in this process before a requested stop, steps done, and the certified path's
/// filter counts of the stages this process ran (written to timing.json).
struct Budget(Option<u64>, u64, FilterCounts);

/// Runs (or resumes, or skips when done) one stage in `dir`.
fn run_stage(
    name: &str,
    dir: &Path,
    doc: &Value,
    driver: &dyn Driver,
    budget: &mut Budget,
    progress: &mut dyn FnMut(Progress),
) -> Res<(SceneFile, Scene)> {
    std::fs::create_dir_all(dir.join("vtk")).map_err(io(dir))?;
    let (fin, ckpt, csv, breakages) = (
        dir.join("final.json"),
        dir.join("checkpoint.json"),
        dir.join("series.csv"),
        dir.join("breakages.csv"),
    );
    if fin.exists() {
        let f = restore(&fin)?;
        if f.source != *doc {
            return Err(OedometerError::Input(format!(
                "{}: a finished stage of another configuration; use a new output directory",
                fin.display()
            )));
        }
        let scene = f.scene.clone();
        return Ok((f, scene));
    }
    let file = match ckpt.exists().then(|| restore(&ckpt)).transpose()? {
        Some(f) if f.source == *doc => {
            if let Some(head) = series_head(dir).filter(|h| h != driver.head()) {
                return Err(OedometerError::Input(format!(
                    "{}: its columns are {:?}, this version writes {:?}: the checkpoint was \
                     written by another version of polyoracle; continue with that version, or \
                     remove {} to run the stage again",
                    csv.display(),
                    head.trim_end(),
                    driver.head().trim_end(),
                    dir.display()
                )));
            }
            truncate_csv(&csv, driver.head(), f.scene.step)?;
            if f.scene.crushing.is_some() {
                // Every breakage so far, from the checkpoint (also for a stage begun before
                // this file existed).
                let rows = BREAKAGES_HEAD.to_string() + &breakage_rows(&f.scene, 0);
                write_atomically(&breakages, &rows).map_err(io(&breakages))?;
            }
            f
        }
        Some(_) => {
            return Err(OedometerError::Input(format!(
                "{}: a checkpoint of another configuration; use a new output directory",
                ckpt.display()
            )));
        }
        None => {
            let f = parse_scene(doc).map_err(|e| OedometerError::Failed(e.to_string()))?;
            write_json(&dir.join("stage.json"), doc)?;
            write_atomically(&csv, driver.head()).map_err(io(&csv))?;
            append(&csv, &driver.row(&f.scene))?;
            if f.scene.crushing.is_some() {
                write_atomically(&breakages, BREAKAGES_HEAD).map_err(io(&breakages))?;
            }
            write_snapshot(dir, "start", &f.scene, name, &mut Collection::default())
                .map_err(|(p, e)| OedometerError::Io(p, e))?;
            f
        }
    };
    let mut scene = file.scene.clone();
    let mut snapshots = Collection::scan(&dir.join("vtk"), scene.step)
        .map_err(|e| OedometerError::Io(dir.join("vtk"), e))?;
    let every = file.output_every.max(1);
    let ck_every = file.checkpoint_every.max(1);
    let write_ck = |scene: &Scene, path: &Path| write_json(path, &checkpoint_json(&file, scene));
    loop {
        if driver.done(&scene) && scene.step > 0 {
            break;
        }
        if budget.0 == Some(budget.1) {
            budget.2.add(&scene.filter_counts);
            write_ck(&scene, &ckpt)?;
            return Err(OedometerError::Interrupted(budget.1));
        }
        driver.before(&mut scene);
        let broken = scene.breakages.len();
        scene.advance().map_err(|e| match e {
            StepError::NonFinite(_) => OedometerError::NonFinite(format!("stage {name}: {e}")),
            StepError::Contact(_) => OedometerError::Failed(format!("stage {name}: {e}")),
        })?;
        budget.1 += 1;
        if scene.breakages.len() > broken {
            append(&breakages, &breakage_rows(&scene, broken))?;
        }
        let done = driver.done(&scene);
        if scene.step % every == 0 || done || driver.snapshot(scene.step).is_some() {
            append(&csv, &driver.row(&scene))?;
        }
        if let Some(snap) = driver.snapshot(scene.step) {
            write_snapshot(dir, snap, &scene, name, &mut snapshots)
                .map_err(|(p, e)| OedometerError::Io(p, e))?;
            if !done {
                // (the last snapshot's checkpoint is final.json)
                write_ck(&scene, &dir.join(format!("{snap}.json")))?;
            }
        }
        if scene.step % ck_every == 0 && !done {
            write_ck(&scene, &ckpt)?;
        }
        progress(Progress {
            stage: name.into(),
            phase: driver.phase(scene.step - 1),
            step: scene.step,
            max_steps: driver.max_steps(),
            time: scene.time,
        });
        if done {
            break;
        }
    }
    budget.2.add(&scene.filter_counts);
    write_ck(&scene, &fin)?;
    let _ = std::fs::remove_file(&ckpt);
    Ok((file, scene))
}

/// The grains of the library, generated in-process (the `grains` op with the library seed).
fn library(cfg: &Config) -> Res<Vec<ConvexPolyhedron>> {
    let params = cfg.grain_params();
    (0..cfg.grains)
        .map(|i| {
            grain(grain_seed(cfg.grain_seed, i), &params)
                .map(|g| g.polyhedron)
                .map_err(|e| OedometerError::Input(format!("grains: grain {i}: {e}")))
        })
        .collect()
}

/// The index of the ballast in every stage's materials ([`materials_json`]).
const BALLAST: usize = 0;

/// The stages' materials: the ballast (index [`BALLAST`]; crushable in the load stages) and steel.
fn materials_json(cfg: &Config, crushable: bool) -> Value {
    let b = &cfg.ballast;
    let s = &cfg.steel;
    json!([
        {"name": "ballast", "density": b.density, "k_n": b.k_n, "k_s": b.k_s,
         "friction": b.friction, "crushable": crushable},
        {"name": "steel", "density": s.density, "k_n": s.k_n, "k_s": s.k_s, "friction": s.friction}
    ])
}

/// What the placement stage records.
fn placement_json(p: &Placement, asked: u64) -> Value {
    json!({"asked": asked, "placed": p.placed.len(), "skipped": p.skipped.len(),
           "tries": p.tries, "rejected_container": p.rejected_container,
           "rejected_collision": p.rejected_collision})
}

/// Steps for a duration (at least 1 when positive).
fn steps_for(t: f64, dt: f64) -> u64 {
    ((t / dt).round() as u64).max(u64::from(t > 0.0))
}

/// The exact largest z of the active free bodies' world vertices.
fn top_of(scene: &Scene) -> Option<Rational> {
    scene
        .bodies
        .iter()
        .filter(|b| b.active && b.motion == Motion::Free)
        .flat_map(|b| {
            b.world_shape()
                .vertices()
                .iter()
                .map(|v| v.coords()[2].clone())
                .collect::<Vec<_>>()
        })
        .max()
}

/// The smallest f64 >= q.
fn f64_up(q: &Rational) -> f64 {
    let x = rational_to_f64(q);
    if Rational::from_f64(x).expect("finite") >= *q {
        x
    } else {
        x.next_up()
    }
}

/// The plate: a prism over a regular polygon of `cfg.staves` corners at 0.98 of the inner radius,
/// from z0 to z0 + thickness (f64 values, taken exactly).
fn plate_json(cfg: &Config, z0: f64) -> Value {
    let rho = 0.98 * cfg.diameter / 2.0;
    let z1 = z0 + cfg.plate_thickness;
    let mut v = Vec::new();
    for z in [z0, z1] {
        for i in 0..cfg.staves {
            let t = 2.0 * std::f64::consts::PI * f64::from(i) / f64::from(cfg.staves);
            let c = [rho * cos_cr(t), rho * sin_cr(t), z];
            v.push(
                c.iter()
                    .map(|x| rational_string(&Rational::from_f64(*x).expect("finite")))
                    .collect::<Vec<_>>(),
            );
        }
    }
    json!({"name": "plate", "material": "steel", "motion": "free", "blocked": "xyXYZ",
           "shape": {"vertices": v}})
}

/// Megapascal label of an f0 (Pa): "f0-500", or "f0-4.5" for fractions.
pub fn variant_name(f0: f64) -> String {
    format!("f0-{}", f0 / 1e6)
}

/// The outcome of the preparation, for the summary.
struct Prep {
    settled: Value,
    dt: f64,
    placement: Value,
    fall: Value,
    removal: Value,
    vibrate: Value,
}

/// A settling stage's record: where it ended, the unbalanced-force ratio of its last step (from
/// its last CSV row: a restored checkpoint holds no contact forces) and whether it ended on the
/// threshold (else on its time limit).
fn stage_record(dir: &Path, scene: &Scene, min: u64, threshold: f64) -> Res<Value> {
    let rows = read_rows(&dir.join("series.csv"))?;
    let u = rows.last().and_then(|r| r.get("unbalanced").copied());
    Ok(
        json!({"steps": scene.step, "time": scene.time, "unbalanced": u,
              "reached_threshold": scene.step >= min && u.is_some_and(|u| u < threshold),
              "kinetic": scene.kinetic_energy()}),
    )
}

fn prepare(
    cfg: &Config,
    out: &Path,
    budget: &mut Budget,
    progress: &mut dyn FnMut(Progress),
) -> Res<Prep> {
    let prep = out.join("prep");
    std::fs::create_dir_all(&prep).map_err(io(&prep))?;
    // 1. Placement (deterministic; redone on every start, it takes seconds).
    let placed_path = prep.join("placed.json");
    let placement_rec_path = prep.join("placement.json");
    let (placed, placement_rec) = if placed_path.exists() && placement_rec_path.exists() {
        (read_json(&placed_path)?, read_json(&placement_rec_path)?)
    } else {
        progress(Progress {
            stage: "placement".into(),
            phase: format!("{} grains", cfg.grains),
            step: 0,
            max_steps: cfg.grains,
            time: 0.0,
        });
        let grains = library(cfg)?;
        let spec = PlacementSpec {
            seed: cfg.placement_seed,
            cylinder: Cylinder {
                diameter: cfg.diameter,
                staves: cfg.staves,
                wall: cfg.wall,
                top: cfg.height,
            },
            floor: 0.0,
            height: cfg.height,
            max_tries: cfg.max_tries,
        };
        let p = place(&grains, &spec, |placed, skipped| {
            progress(Progress {
                stage: "placement".into(),
                phase: format!("{placed} placed, {skipped} skipped"),
                step: (placed + skipped) as u64,
                max_steps: cfg.grains,
                time: 0.0,
            })
        });
        if p.placed.is_empty() {
            return Err(OedometerError::Input(format!(
                "placement: no grain fits the cylinder (diameter {} m, height {} m)",
                cfg.diameter, cfg.height
            )));
        }
        let params = SceneParams {
            name: format!("{}-fall", cfg.name),
            steps: 0,
            dt_safety: cfg.dt_safety,
        };
        let text = scene_text(&grains, &spec, &p, &params, "(generated in-process)");
        let mut doc: Value = serde_json::from_str(&text).expect("scene_text writes JSON");
        doc["materials"] = materials_json(cfg, false);
        doc["damping"] = json!(cfg.damping);
        doc["gravity"] = json!([0.0, 0.0, -cfg.fall.gravity_factor * cfg.g]);
        let rec = placement_json(&p, cfg.grains);
        write_json(&placed_path, &doc)?;
        write_json(&placement_rec_path, &rec)?;
        (doc, rec)
    };
    // dt: the estimate on the placed grains, fixed from here on.
    let dt = parse_scene(&placed)
        .map_err(|e| OedometerError::Failed(e.to_string()))?
        .scene
        .params
        .dt;
    // 2. Fall.
    let (min, max) = (
        steps_for(cfg.fall.min_time, dt),
        steps_for(cfg.fall.max_time, dt),
    );
    let mut fall_doc = placed.clone();
    fall_doc["dt"] = json!(dt);
    fall_doc["steps"] = json!(max);
    fall_doc["output"] =
        json!({"every": cfg.output_every, "checkpoint_every": cfg.checkpoint_every});
    let fall = Fall {
        gravity: cfg.fall.gravity_factor * cfg.g,
        friction: cfg.fall_friction,
        min,
        max,
        threshold: cfg.fall.unbalanced,
    };
    let (ffile, fscene) = run_stage(
        "fall",
        &prep.join("fall"),
        &fall_doc,
        &fall,
        budget,
        progress,
    )?;
    let fall_rec = stage_record(&prep.join("fall"), &fscene, min, cfg.fall.unbalanced)?;
    // 3. Removal above the height limit (exact).
    let limit = Rational::from_f64(cfg.removal_height).expect("finite");
    let mut trimmed = scene_at(&ffile, &fscene, 0);
    let (mut kept, mut removed, mut removed_mass) = (0u64, 0u64, 0.0);
    if let Some(bodies) = trimmed.get_mut("bodies").and_then(Value::as_array_mut) {
        let mut keep = Vec::new();
        for (b, body) in bodies.iter().zip(&fscene.bodies) {
            let free = body.motion == Motion::Free;
            let above = free
                && body
                    .world_shape()
                    .vertices()
                    .iter()
                    .any(|v| v.coords()[2] > limit);
            if above {
                removed += 1;
                removed_mass += body.mass;
            } else {
                kept += u64::from(free);
                keep.push(b.clone());
            }
        }
        *bodies = keep;
    }
    if kept == 0 {
        return Err(OedometerError::Input(format!(
            "removal.height: no grain is below {} m after the fall",
            cfg.removal_height
        )));
    }
    let removal_rec = json!({"height": cfg.removal_height, "removed": removed, "kept": kept,
                             "removed_mass": removed_mass});
    // 4. Vibration and settling, full friction.
    let interval = steps_for(cfg.interval, dt);
    let intervals = 4 * u64::from(cfg.cycles);
    let (smin, smax) = (
        steps_for(cfg.settle.min_time, dt),
        steps_for(cfg.settle.max_time, dt),
    );
    let vib = Vibrate {
        interval,
        intervals,
        acceleration: cfg.acceleration_factor * cfg.g,
        vertical: cfg.vibration_gravity_factor * cfg.g,
        settle_gravity: cfg.settle.gravity_factor * cfg.g,
        min: smin,
        max: smax,
        threshold: cfg.settle.unbalanced,
    };
    trimmed["name"] = json!(format!("{}-vibrate", cfg.name));
    trimmed["materials"] = materials_json(cfg, false);
    trimmed["steps"] = json!(vib.max_steps());
    trimmed["gravity"] = json!([0.0, 0.0, -cfg.settle.gravity_factor * cfg.g]);
    let (vfile, vscene) = run_stage(
        "vibrate",
        &prep.join("vibrate"),
        &trimmed,
        &vib,
        budget,
        progress,
    )?;
    let mut vib_rec = stage_record(
        &prep.join("vibrate"),
        &vscene,
        interval * intervals + smin,
        cfg.settle.unbalanced,
    )?;
    vib_rec["vibration_steps"] = json!(interval * intervals);
    // 5. The settled packing: the load stages' common start.
    let mut settled = scene_at(&vfile, &vscene, 0);
    settled["name"] = json!(format!("{}-settled", cfg.name));
    settled["gravity"] = json!([0.0, 0.0, -cfg.settle.gravity_factor * cfg.g]);
    write_json(&prep.join("settled.json"), &settled)?;
    Ok(Prep {
        settled,
        dt,
        placement: placement_rec,
        fall: fall_rec,
        removal: removal_rec,
        vibrate: vib_rec,
    })
}

/// The decimal a configuration number stands for, exactly: the shortest decimal that reads back
/// as the f64 (0.001 -> "1/1000", not the binary value nearest to it), as an exact rational
/// string for the scene file (which reads JSON numbers as their nearest f64).
fn decimal(x: f64) -> String {
    let q = crate::exact::num::parse_decimal_exact(&format!("{x}"))
        .expect("Rust's shortest round-trip decimal of a finite f64");
    rational_string(&q)
}

/// The load stage scene of one variant: the settled packing, the plate, crushing with `f0`, and
/// the `oedometer` record (read by scripts/yade/oedometer.py).
fn load_doc(cfg: &Config, settled: &Value, top: &Rational, dt: f64, f0: f64) -> Value {
    let mut doc = settled.clone();
    let steps = steps_for(cfg.load_time + cfg.unload_time, dt);
    doc["name"] = json!(format!("{}-{}", cfg.name, variant_name(f0)));
    doc["steps"] = json!(steps);
    doc["materials"] = materials_json(cfg, true);
    doc["crushing"] = json!({"interval": cfg.crush_interval, "criterion": cfg.criterion,
        "f0": decimal(f0), "r0": decimal(cfg.r0), "alpha": decimal(cfg.alpha),
        "min_volume": decimal(cfg.min_volume)});
    doc["oedometer"] = json!({"format": "polyoracle-oedometer-load/1", "plate": "plate",
        "peak_force": cfg.peak_force, "load_time": cfg.load_time,
        "unload_time": cfg.unload_time, "shape": "haversine", "output_every": cfg.output_every});
    if let Some(b) = doc.get_mut("bodies").and_then(Value::as_array_mut) {
        b.push(plate_json(cfg, f64_up(top)));
    }
    doc
}

fn body_index(scene: &Scene, name: &str) -> Res<usize> {
    scene
        .bodies
        .iter()
        .position(|b| b.name == name)
        .ok_or_else(|| OedometerError::Failed(format!("no body \"{name}\" in the load stage")))
}

/// One variant's load stage; its summary record.
fn load_variant(
    cfg: &Config,
    out: &Path,
    prep: &Prep,
    top: &Rational,
    f0: f64,
    budget: &mut Budget,
    progress: &mut dyn FnMut(Progress),
) -> Res<Value> {
    let name = variant_name(f0);
    let dir = out.join(&name);
    let doc = load_doc(cfg, &prep.settled, top, prep.dt, f0);
    let start = parse_scene(&doc).map_err(|e| OedometerError::Failed(e.to_string()))?;
    let plate = body_index(&start.scene, "plate")?;
    let floor = body_index(&start.scene, "floor")?;
    let begun_without_staves = dir.join("checkpoint.json").exists()
        && series_head(&dir).as_deref() == Some(LOAD_HEAD_WITHOUT_STAVES);
    let staves = (!begun_without_staves).then(|| {
        (0..start.scene.bodies.len())
            .filter(|&i| start.scene.bodies[i].name.starts_with("stave"))
            .collect()
    });
    let driver = Load {
        plate,
        floor,
        staves,
        plate_z0: start.scene.bodies[plate].state.pos[2],
        volume0: crushable_volume(&start.scene),
        peak: cfg.peak_force,
        load_time: cfg.load_time,
        unload_time: cfg.unload_time,
        steps: start.steps,
        peak_step: steps_for(cfg.load_time, prep.dt),
        dt: prep.dt,
    };
    let (_, end) = run_stage(&name, &dir, &doc, &driver, budget, progress)?;
    // The record: from the CSV rows (every output step) and the final state.
    let rows = read_rows(&dir.join("series.csv"))?;
    let col = |k: &str| -> Vec<f64> {
        rows.iter()
            .map(|r| r.get(k).copied().unwrap_or(f64::NAN))
            .collect()
    };
    let disp = col("displacement");
    let peak_disp = disp.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let broken: std::collections::BTreeSet<usize> = end
        .breakages
        .iter()
        .map(|b| root_of(&end, b.body))
        .collect();
    let quasi_static = quasi_static(cfg, &driver, &rows, &start.scene);
    let m0 = mass_of(&start.scene);
    let m1 = mass_of(&end);
    let removed_volume = Rational::from(&driver.volume0 - &crushable_volume(&end));
    let density = cfg.ballast.density;
    let removed_mass =
        Rational::from(&removed_volume * &Rational::from_f64(density).expect("finite"));
    Ok(json!({
        "f0": f0,
        "steps": end.step,
        "grains_at_start": start.scene.bodies.iter().filter(|b| is_grain(b)).count(),
        "bodies_at_end": end.bodies.iter().filter(|b| b.active && end.materials[b.material].crushable).count(),
        "breakages": end.breakages.len(),
        "broken_grains": broken.len(),
        "undecided_checks": end.undecided,
        "peak_displacement": peak_disp,
        "displacement_at_peak_load": disp.get(rows.iter().position(|r| r.get("step").copied() == Some(driver.peak_step as f64)).unwrap_or(0)).copied(),
        "residual_displacement": disp.last().copied(),
        "peak_plate_force": col("plate_fz").iter().copied().fold(f64::NEG_INFINITY, f64::max),
        "quasi_static": quasi_static,
        "mass": {"start": m0, "end": m1,
                 "removed": rational_to_f64(&removed_mass),
                 "removed_volume": rational_to_f64(&removed_volume),
                 "removed_by_breakages": end.breakages.iter().map(|b| b.removed_volume).fold(0.0, |a, b| a + b)},
    }))
}

/// After a breakage, the time its transient is left out of the quasi-static measure "between
/// breakages" (s): a crushed grain's pieces spring apart within a few steps and the load-driven
/// plate loses part of its support, a dynamic event that no loading rate removes.
pub const AFTER_BREAKAGE: f64 = 0.005;

/// How far a load stage is from quasi-static, from its rows (every output step): the plate's
/// out-of-balance force, the total force on it during the step that ended at the row (its contact
/// force `plate_fz`, the applied load of that step, F((n - 1) dt) downwards, and its weight),
/// which is its mass times its acceleration before damping; and at the peak row the grains' out
/// of balance force, the sum of the forces on all grains: their weight (density times the row's
/// exact volume, rounded) minus the contact forces they exert on the plate, the floor and the
/// staves (by action and reaction), with the staves' share of the plate's load (wall friction).
/// Ratios to the peak applied load (the grains' to the plate's contact force at the peak). The
/// plate's measure is given over every row and over the rows outside [`AFTER_BREAKAGE`] after a
/// breakage (rows whose breakage count changed).
fn quasi_static(
    cfg: &Config,
    load: &Load,
    rows: &[std::collections::BTreeMap<String, f64>],
    start: &Scene,
) -> Value {
    let g = start.params.gravity[2];
    let plate_weight = start.bodies[load.plate].mass * g;
    let get = |r: &std::collections::BTreeMap<String, f64>, k: &str| {
        r.get(k).copied().unwrap_or(f64::NAN)
    };
    let after = steps_for(AFTER_BREAKAGE, load.dt);
    let (mut worst, mut between) = ((0.0_f64, 0u64), (0.0_f64, 0u64));
    let (mut breakages, mut last_breakage) = (0.0, None);
    for r in rows {
        let n = get(r, "step") as u64;
        if get(r, "breakages") != breakages {
            breakages = get(r, "breakages");
            last_breakage = Some(n);
        }
        if n == 0 {
            continue;
        }
        let net = get(r, "plate_fz") - load.force(n - 1) + plate_weight;
        let ratio = net.abs() / cfg.peak_force;
        if ratio > worst.0 {
            worst = (ratio, n);
        }
        if last_breakage.is_none_or(|b| n >= b + after) && ratio > between.0 {
            between = (ratio, n);
        }
    }
    let peak = rows
        .iter()
        .find(|r| get(r, "step") as u64 == load.peak_step && r.contains_key("staves_fz"))
        .map(|r| {
            let (p, fl, st) = (get(r, "plate_fz"), get(r, "floor_fz"), get(r, "staves_fz"));
            let weight = cfg.ballast.density * get(r, "volume") * g;
            json!({"grains_imbalance": (weight - (p + fl + st)).abs() / p,
                   "wall_share": -st / p})
        });
    json!({"max_plate_imbalance": worst.0, "at_step": worst.1,
           "between_breakages": {"max_plate_imbalance": between.0, "at_step": between.1},
           "at_peak": peak})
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
        let rho = Rational::from_f64(scene.materials[b.material].density).expect("finite");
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
    let mut budget = Budget(opts.stop_after, 0, FilterCounts::default());
    let prep = prepare(cfg, out, &mut budget, progress)?;
    timing["prep"] =
        json!(timing["prep"].as_f64().unwrap_or(0.0) + started.elapsed().as_secs_f64());
    timing["filter_counts"] = budget.2.to_json();
    write_json(&out.join("timing.json"), &timing)?;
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
    let settled_scene =
        parse_scene(&prep.settled).map_err(|e| OedometerError::Failed(e.to_string()))?;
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

/// The load stages of every variant, `opts.jobs` at a time (one at a time with a step budget,
/// so that where it stops does not depend on the threads' timing); their summary records in the
/// order of `cfg.f0`. Each variant's wall time is added to `timing` as it ends. With several
/// jobs the progress reports them together: the stages' names and phases joined, their steps
/// summed.
#[allow(clippy::too_many_arguments)]
fn load_variants(
    cfg: &Config,
    out: &Path,
    opts: &Options,
    prep: &Prep,
    top: &Rational,
    budget: &mut Budget,
    timing: &mut Value,
    progress: &mut dyn FnMut(Progress),
) -> Res<Vec<Value>> {
    let jobs = if budget.0.is_some() {
        1
    } else {
        opts.jobs.clamp(1, cfg.f0.len().max(1))
    };
    let record_time =
        |timing: &mut Value, f0: f64, t: std::time::Instant, counts: &FilterCounts| {
            let key = variant_name(f0);
            timing[&key] = json!(timing[&key].as_f64().unwrap_or(0.0) + t.elapsed().as_secs_f64());
            timing["filter_counts"] = counts.to_json();
            write_json(&out.join("timing.json"), timing)
        };
    if jobs == 1 {
        let mut variants = Vec::new();
        for &f0 in &cfg.f0 {
            let t = std::time::Instant::now();
            let v = load_variant(cfg, out, prep, top, f0, budget, progress)?;
            record_time(timing, f0, t, &budget.2)?;
            variants.push(v);
        }
        return Ok(variants);
    }
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let next = AtomicUsize::new(0);
    let shared = Mutex::new((std::mem::take(timing), std::mem::take(&mut budget.2)));
    let results: Vec<Mutex<Option<Res<Value>>>> = cfg.f0.iter().map(|_| Mutex::new(None)).collect();
    let record_time = &record_time;
    std::thread::scope(|sc| {
        // The jobs send their progress (per job slot; None when the slot ends) to this thread.
        let (tx, rx) = std::sync::mpsc::channel::<(usize, Option<Progress>)>();
        for slot in 0..jobs {
            let (next, shared, results, tx) = (&next, &shared, &results, tx.clone());
            sc.spawn(move || {
                loop {
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    let Some(&f0) = cfg.f0.get(i) else { break };
                    let t = std::time::Instant::now();
                    let mut own = Budget(None, 0, FilterCounts::default());
                    let mut report = |p: Progress| {
                        let _ = tx.send((slot, Some(p)));
                    };
                    let r = load_variant(cfg, out, prep, top, f0, &mut own, &mut report);
                    let _ = tx.send((slot, None));
                    let mut g = shared.lock().unwrap_or_else(|e| e.into_inner());
                    let (tm, counts) = &mut *g;
                    counts.add(&own.2);
                    let r = r.and_then(|v| record_time(tm, f0, t, counts).map(|()| v));
                    let failed = r.is_err();
                    *results[i].lock().unwrap_or_else(|e| e.into_inner()) = Some(r);
                    if failed {
                        // No new variant starts after a failure.
                        next.store(cfg.f0.len(), Ordering::SeqCst);
                        break;
                    }
                }
            });
        }
        drop(tx);
        let mut shown: Vec<Option<Progress>> = (0..jobs).map(|_| None).collect();
        for (slot, p) in rx {
            shown[slot] = p;
            let running: Vec<&Progress> = shown.iter().flatten().collect();
            if running.is_empty() {
                continue;
            }
            let joined = |f: fn(&Progress) -> &str| {
                running.iter().map(|p| f(p)).collect::<Vec<_>>().join(" + ")
            };
            progress(Progress {
                stage: joined(|p| &p.stage),
                phase: joined(|p| &p.phase),
                step: running.iter().map(|p| p.step).sum(),
                max_steps: running.iter().map(|p| p.max_steps).sum(),
                time: running.iter().map(|p| p.time).fold(f64::INFINITY, f64::min),
            });
        }
    });
    let (tm, counts) = shared.into_inner().unwrap_or_else(|e| e.into_inner());
    *timing = tm;
    budget.2 = counts;
    // The first failure in the order of cfg.f0 (variants not started after it have no result).
    let mut variants = Vec::new();
    for r in results {
        match r.into_inner().unwrap_or_else(|e| e.into_inner()) {
            Some(r) => variants.push(r?),
            None => {
                return Err(OedometerError::Failed(
                    "a variant was not run after another failed".into(),
                ));
            }
        }
    }
    Ok(variants)
}

/// One variant's finished load stage in `out`, by f0.
fn finished_variants(cfg: &Config, out: &Path) -> Vec<(f64, String, PathBuf)> {
    cfg.f0
        .iter()
        .map(|&f0| (f0, variant_name(f0), out.join(variant_name(f0))))
        .filter(|(_, _, d)| d.join("final.json").exists())
        .collect()
}

/// The scenes of a variant's three snapshots: start of loading, peak, after unloading.
fn snapshots(dir: &Path) -> Res<Vec<(String, Scene)>> {
    let start = parse_scene(&read_json(&dir.join("stage.json"))?)
        .map_err(|e| OedometerError::Failed(e.to_string()))?;
    Ok(vec![
        ("start of loading".to_string(), start.scene),
        (
            "peak load".to_string(),
            restore(&dir.join("peak.json"))?.scene,
        ),
        (
            "after unloading".to_string(),
            restore(&dir.join("final.json"))?.scene,
        ),
    ])
}

fn pictures(dir: &Path, label: &str) -> Res<()> {
    use crate::report::plot::png_atomically;
    use crate::report::render::{Drawn, Panel, section_png, view_png};
    let snaps = snapshots(dir)?;
    let shapes: Vec<Vec<(usize, bool, bool, ConvexPolyhedron)>> = snaps
        .iter()
        .map(|(_, s)| {
            s.bodies
                .iter()
                .enumerate()
                .filter(|(_, b)| b.active)
                .map(|(i, b)| {
                    let grain = is_grain(b);
                    (root_of(s, i), !grain, grain, b.world_shape())
                })
                .collect()
        })
        .collect();
    let panels = |grains_only: bool| -> Vec<Panel> {
        snaps
            .iter()
            .zip(&shapes)
            .map(|((title, _), sh)| Panel {
                title: format!("{label}: {title}"),
                bodies: sh
                    .iter()
                    .filter(|(_, _, grain, _)| *grain || !grains_only)
                    .map(|(c, pale, _, shape)| Drawn {
                        shape,
                        colour: *c,
                        pale: *pale,
                    })
                    .collect(),
            })
            .collect()
    };
    let fail = OedometerError::Failed;
    let p = dir.join("section.png");
    png_atomically(&p, |q| {
        section_png(q, &panels(false), &Rational::new(), 1800)
    })
    .map_err(fail)?;
    let p = dir.join("view.png");
    png_atomically(&p, |q| view_png(q, &panels(true), [1.0, -1.6, 0.9], 1800)).map_err(fail)?;
    Ok(())
}

/// The report over the finished variants in `out` (and YADE's runs in `out/yade/<variant>.csv`):
/// `load_displacement.csv` (all rows, with variant and engine columns), `load_displacement.png`
/// and `.svg` (applied load against plate displacement), `breakages.png` and `removed_mass.png`
/// (against the applied load), and per variant `section.png` (vertical cross-section y = 0,
/// exact sections rounded) and `view.png` (the grains in 3D) at the three snapshots.
pub fn report(cfg: &Config, out: &Path) -> Res<()> {
    use crate::report::plot::{line_chart, png_atomically};
    let variants = finished_variants(cfg, out);
    if variants.is_empty() {
        return Err(OedometerError::Failed(format!(
            "{}: no finished load stage to report",
            out.display()
        )));
    }
    let mut csv = format!("variant,engine,{LOAD_HEAD}");
    let (mut ld, mut br, mut rm) = (Vec::new(), Vec::new(), Vec::new());
    let density = cfg.ballast.density;
    for (f0, name, dir) in &variants {
        let mpa = f0 / 1e6;
        for (engine, path) in [
            ("polyoracle", dir.join("series.csv")),
            ("yade", out.join("yade").join(format!("{name}.csv"))),
        ] {
            if !path.exists() {
                continue;
            }
            let text = std::fs::read_to_string(&path).map_err(io(&path))?;
            for line in text.lines().skip(1) {
                csv.push_str(&format!("{name},{engine},{line}\n"));
            }
            let rows = read_rows(&path)?;
            let pts = |x: &str, xs: f64, y: &str, ys: f64| -> Vec<(f64, f64)> {
                rows.iter()
                    .filter_map(|r| Some((r.get(x)? * xs, r.get(y)? * ys)))
                    .collect()
            };
            let label = format!("{engine}, f0 = {mpa} MPa");
            ld.push((
                label.clone(),
                pts("displacement", 1e3, "applied_force", 1e-3),
            ));
            br.push((label.clone(), pts("applied_force", 1e-3, "breakages", 1.0)));
            rm.push((
                label,
                pts("applied_force", 1e-3, "removed_volume", density * 1e3),
            ));
        }
        pictures(dir, &format!("{} {name}", cfg.name))?;
    }
    let p = out.join("load_displacement.csv");
    write_atomically(&p, &csv).map_err(io(&p))?;
    let charts = [
        (
            "load_displacement.png",
            "load against displacement",
            "plate displacement (mm)",
            "applied load (kN)",
            &ld,
        ),
        (
            "load_displacement.svg",
            "load against displacement",
            "plate displacement (mm)",
            "applied load (kN)",
            &ld,
        ),
        (
            "breakages.png",
            "breakages against load",
            "applied load (kN)",
            "breakages (cumulative)",
            &br,
        ),
        (
            "removed_mass.png",
            "mass removed (fragments below min_volume) against load",
            "applied load (kN)",
            "removed mass (g)",
            &rm,
        ),
    ];
    for (file, what, x, y, series) in charts {
        let title = format!("oedometer {}: {what}", cfg.name);
        png_atomically(&out.join(file), |q| line_chart(q, &title, x, y, series))
            .map_err(OedometerError::Failed)?;
    }
    Ok(())
}
