//! The step loop every run shares: `polyoracle run` is a stage whose driver changes nothing
//! ([`super::run`]), the oedometer's preparation and load stages are stages whose drivers set
//! gravity, friction or the plate's load before each step (`crate::scenario::oedometer`).
//!
//! A stage lives in one directory: its CSV tables (the driver's, `breakages.csv` when the
//! stage records breakages and `crushing.csv`, a row per crushing check, when its scene
//! crushes), VTK snapshots with their `.pvd` collections, `checkpoint.json`
//! every `checkpoint_every` steps and `final.json` at the end, all written atomically or
//! appended row by row. Opened from a checkpoint, the tables are cut back to its step and the
//! breakages rewritten from it, so the stage goes on to the same bytes as an uninterrupted one.
//!
//! Beside each checkpoint and `final.json`, `ledger.json` ([`Ledger`]) says what the steps kept
//! so far cost: wall time and the certified path's counters, summed over the processes that ran
//! them. A process stopped by a signal loses only the steps after its last checkpoint, which the
//! next one runs again and counts.

use super::file::{SceneFile, checkpoint_json};
use super::run::RunError;
use super::scene::Scene;
use super::vtk::{Collection, write_snapshot};
use crate::exact::rational_to_f64;
use crate::fs::write_atomically;
use crate::geometry::lazy::FilterCounts;
use serde_json::{Value, json};
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// The file name of a stage's ledger.
pub const LEDGER: &str = "ledger.json";

/// The format tag of `ledger.json`.
pub const LEDGER_FORMAT: &str = "polyoracle-ledger/1";

/// What the steps a stage has kept cost (`ledger.json`, golden/README.md "Ledger"): the steps
/// from `from_step` to `step`, their wall time and how the certified path resolved their pairs.
/// The counts are a function of the steps (the same in any number of processes); the wall time
/// is not.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Ledger {
    /// The last step counted: the step of the checkpoint (or final state) written with it.
    pub step: u64,
    /// The step counting began at: the stage's first, or the checkpoint a stage without a
    /// ledger (begun by a version that wrote none) was resumed from.
    pub from_step: u64,
    /// Wall time of the steps counted, summed over the processes that ran them, s.
    pub wall_seconds: f64,
    /// Processes that ran some of the steps counted.
    pub processes: u64,
    /// The certified path's counters of the steps counted.
    pub counts: FilterCounts,
}

impl Ledger {
    /// The ledger as JSON.
    pub fn to_json(&self) -> Value {
        json!({
            "format": LEDGER_FORMAT,
            "step": self.step,
            "from_step": self.from_step,
            "wall_seconds": self.wall_seconds,
            "processes": self.processes,
            "counts": self.counts.to_json(),
        })
    }

    /// A ledger from its JSON; None if it is not one.
    pub fn from_json(v: &Value) -> Option<Ledger> {
        (v.get("format")?.as_str()? == LEDGER_FORMAT).then_some(())?;
        let wall_seconds = v.get("wall_seconds")?.as_f64().filter(|w| *w >= 0.0)?;
        Some(Ledger {
            step: v.get("step")?.as_u64()?,
            from_step: v.get("from_step")?.as_u64()?,
            wall_seconds,
            processes: v.get("processes")?.as_u64()?,
            counts: FilterCounts::from_json(v.get("counts")?)?,
        })
    }

    /// The ledger in `dir`, if there is a readable one.
    pub fn read(dir: &Path) -> Option<Ledger> {
        let text = std::fs::read_to_string(dir.join(LEDGER)).ok()?;
        Ledger::from_json(&crate::fs::parse_json(&text).ok()?)
    }
}

/// A stage opened by [`Stage::open`]: its ledger so far and this process's clock.
pub struct Opened {
    base: Ledger,
    started: Instant,
    counts: FilterCounts,
}

/// Columns of `breakages.csv`.
pub const BREAKAGES_HEAD: &str =
    "step,time,body,pieces,sigma_e,f_t,parent_volume,piece_volumes,removed_volume,removed_mass\n";

/// Columns of `crushing.csv` (scenes with crushing): one row per crushing check.
pub const CRUSHING_HEAD: &str = "step,time,checked,undecided,splits,body,sigma_e,f_t\n";

/// The row of `crushing.csv` for a check: step, time, bodies checked, undecided and split, and
/// the checked body closest to its strength (the largest sigma_e / f_t) with its sigma_e and
/// f_t (empty without a checked body).
pub fn crushing_row(scene: &Scene, r: &super::crush::CheckRecord) -> String {
    let closest = r
        .closest
        .map_or(",,".to_string(), |(b, se, ft)| format!("{b},{se:e},{ft:e}"));
    format!(
        "{},{:e},{},{},{},{closest}\n",
        r.step,
        r.step as f64 * scene.params.dt,
        r.checked,
        r.undecided,
        r.splits
    )
}

/// What a stage does around its steps and what it records.
pub trait Driver {
    /// Sets what changes with time before the step from `scene.step` to `scene.step + 1`.
    fn before(&self, _scene: &mut Scene) {}
    /// Is the stage over? Asked before every step and after it.
    fn done(&self, scene: &Scene) -> bool;
    /// The stage's CSV tables besides `breakages.csv`: file name and header (ending in a newline).
    fn tables(&self) -> Vec<(&'static str, &'static str)>;
    /// The rows of every table, in the order of [`Driver::tables`], for the scene's state.
    fn rows(&self, scene: &Scene) -> Vec<String>;
    /// A named snapshot after this step (the rows are written too), if any.
    fn snapshot(&self, _step: u64) -> Option<&'static str> {
        None
    }
}

/// One stage: where it runs and what it keeps.
pub struct Stage<'a> {
    /// Names the stage in error messages ("scene NAME", "stage NAME").
    pub label: String,
    /// The title of its VTK snapshots.
    pub title: &'a str,
    /// The stage's directory.
    pub dir: &'a Path,
    /// The scene file the checkpoints are written for.
    pub file: &'a SceneFile,
    /// The stage's driver.
    pub driver: &'a dyn Driver,
    /// Whether `breakages.csv` is kept.
    pub breakages: bool,
    /// Whether every output step (every `output_every` steps and the last) gets a snapshot,
    /// `NAME_STEP` (else only the driver's named ones).
    pub output_snapshots: bool,
    /// Whether each snapshot (but the last) also gets a checkpoint, `NAME.json`.
    pub snapshot_checkpoints: bool,
    /// Whether `checkpoint.json` stays at the end (it is then the same state as `final.json`).
    pub keep_checkpoint: bool,
    /// Stop before the step from this step on (after writing a checkpoint), as if interrupted.
    pub stop_at: Option<u64>,
}

/// How a stage's loop ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ended {
    /// The driver said done; `final.json` is written.
    Finished,
    /// Stopped at [`Stage::stop_at`]; `checkpoint.json` is written.
    Stopped,
}

fn io(p: &Path) -> impl Fn(std::io::Error) -> RunError + '_ {
    move |e| RunError::Io(p.to_path_buf(), e)
}

fn append(path: &Path, text: &str) -> Result<(), RunError> {
    crate::fs::append_to(path, text).map_err(io(path))
}

/// The rows of `breakages.csv` for the scene's breakages from index `from` on: step, time, the
/// parent, its pieces (space-separated), sigma_e, f_t, the parent's and the pieces' volumes
/// (correctly rounded from the exact volumes), removed volume and mass.
pub fn breakage_rows(scene: &Scene, from: usize) -> String {
    let mut s = String::new();
    for b in &scene.breakages[from..] {
        let pieces: Vec<String> = b.pieces.iter().map(|p| p.to_string()).collect();
        let volume = |i: usize| format!("{:e}", rational_to_f64(&scene.bodies[i].volume));
        let volumes: Vec<String> = b.pieces.iter().map(|&p| volume(p)).collect();
        let _ = writeln!(
            s,
            "{},{:e},{},{},{:e},{:e},{},{},{:e},{:e}",
            b.step,
            b.step as f64 * scene.params.dt,
            b.body,
            pieces.join(" "),
            b.sigma_e,
            b.f_t,
            volume(b.body),
            volumes.join(" "),
            b.removed_volume,
            b.removed_mass
        );
    }
    s
}

impl Stage<'_> {
    fn write_checkpoint(&self, scene: &Scene, path: &Path) -> Result<(), RunError> {
        let text = serde_json::to_string(&checkpoint_json(self.file, scene)).expect("JSON") + "\n";
        write_atomically(path, &text).map_err(io(path))
    }

    /// Writes `ledger.json` for `scene`'s step: the ledger the stage was opened with and what
    /// this process added since.
    fn write_ledger(&self, opened: &Opened, scene: &Scene) -> Result<(), RunError> {
        let mut counts = opened.base.counts;
        counts.add(&scene.filter_counts.since(&opened.counts));
        let ledger = Ledger {
            step: scene.step,
            from_step: opened.base.from_step,
            wall_seconds: opened.base.wall_seconds + opened.started.elapsed().as_secs_f64(),
            processes: opened.base.processes + 1,
            counts,
        };
        let path = self.dir.join(LEDGER);
        let text = serde_json::to_string_pretty(&ledger.to_json()).expect("JSON") + "\n";
        write_atomically(&path, &text).map_err(io(&path))
    }

    /// Opens the tables for `scene`: from a checkpoint (`resumed`), every table cut back to its
    /// step and `breakages.csv` rewritten from it; else fresh tables with their headers and the
    /// rows of the starting state. Returns the stage's ledger so far (resumed: the one written
    /// with the checkpoint; none or another step's, counting begins afresh at the checkpoint).
    pub fn open(&self, scene: &Scene, resumed: bool) -> Result<Opened, RunError> {
        std::fs::create_dir_all(self.dir.join("vtk")).map_err(io(self.dir))?;
        let breakages = self.dir.join("breakages.csv");
        let crushing = self.dir.join("crushing.csv");
        let crushes = self.file.scene.crushing.is_some();
        if crushes && resumed {
            // Cut back to the checkpoint (a stage begun before the file existed gets the rows
            // from the checkpoint on).
            crate::fs::truncate_rows(&crushing, CRUSHING_HEAD, scene.step)
                .map_err(io(&crushing))?;
        } else if crushes {
            write_atomically(&crushing, CRUSHING_HEAD).map_err(io(&crushing))?;
        }
        if resumed {
            for (name, head) in self.driver.tables() {
                let p = self.dir.join(name);
                crate::fs::truncate_rows(&p, head, scene.step).map_err(io(&p))?;
            }
            if self.breakages {
                // Every breakage so far, from the checkpoint (also for a stage begun before
                // the file existed).
                let rows = BREAKAGES_HEAD.to_string() + &breakage_rows(scene, 0);
                write_atomically(&breakages, &rows).map_err(io(&breakages))?;
            }
        } else {
            for ((name, head), row) in self
                .driver
                .tables()
                .into_iter()
                .zip(self.driver.rows(scene))
            {
                let p = self.dir.join(name);
                write_atomically(&p, head).map_err(io(&p))?;
                append(&p, &row)?;
            }
            if self.breakages {
                write_atomically(&breakages, BREAKAGES_HEAD).map_err(io(&breakages))?;
            }
        }
        let base = resumed
            .then(|| Ledger::read(self.dir))
            .flatten()
            .filter(|l| l.step == scene.step)
            .unwrap_or(Ledger {
                step: scene.step,
                from_step: scene.step,
                ..Ledger::default()
            });
        Ok(Opened {
            base,
            started: Instant::now(),
            counts: scene.filter_counts,
        })
    }

    /// Steps `scene` until the driver says done (or [`Stage::stop_at`]), writing rows,
    /// snapshots, checkpoints and the ledger; `progress` after every step. `opened` is what
    /// [`Stage::open`] returned.
    pub fn run(
        &self,
        scene: &mut Scene,
        opened: &Opened,
        progress: &mut dyn FnMut(&Scene),
    ) -> Result<Ended, RunError> {
        let (dir, driver) = (self.dir, self.driver);
        let tables: Vec<_> = driver
            .tables()
            .into_iter()
            .map(|(name, _)| dir.join(name))
            .collect();
        let (breakages, ckpt) = (dir.join("breakages.csv"), dir.join("checkpoint.json"));
        let crushing = self
            .file
            .scene
            .crushing
            .is_some()
            .then(|| dir.join("crushing.csv"));
        let mut snapshots = Collection::scan(&dir.join("vtk"), scene.step).map_err(io(dir))?;
        let every = self.file.output_every.max(1);
        let ck_every = self.file.checkpoint_every.max(1);
        loop {
            if driver.done(scene) {
                break;
            }
            if self.stop_at == Some(scene.step) {
                self.write_checkpoint(scene, &ckpt)?;
                self.write_ledger(opened, scene)?;
                return Ok(Ended::Stopped);
            }
            driver.before(scene);
            let broken = scene.breakages.len();
            scene
                .advance()
                .map_err(|e| RunError::Step(self.label.clone(), e))?;
            if self.breakages && scene.breakages.len() > broken {
                append(&breakages, &breakage_rows(scene, broken))?;
            }
            if let (Some(p), Some(r)) = (&crushing, &scene.last_check)
                && r.step == scene.step
            {
                append(p, &crushing_row(scene, r))?;
            }
            let done = driver.done(scene);
            let named = driver.snapshot(scene.step);
            let due = scene.step % every == 0 || done || named.is_some();
            if due {
                for (p, row) in tables.iter().zip(driver.rows(scene)) {
                    append(p, &row)?;
                }
            }
            let snap = match named {
                Some(n) => Some(n.to_string()),
                None => (self.output_snapshots && due)
                    .then(|| format!("{}_{:08}", self.file.name, scene.step)),
            };
            if let Some(snap) = snap {
                write_snapshot(dir, &snap, scene, self.title, &mut snapshots)
                    .map_err(|(p, e)| RunError::Io(p, e))?;
                if self.snapshot_checkpoints && !done {
                    // (the last snapshot's checkpoint is final.json)
                    self.write_checkpoint(scene, &dir.join(format!("{snap}.json")))?;
                }
            }
            if (scene.step % ck_every == 0 && !done) || (done && self.keep_checkpoint) {
                self.write_checkpoint(scene, &ckpt)?;
                self.write_ledger(opened, scene)?;
            }
            progress(scene);
            if done {
                break;
            }
        }
        self.write_checkpoint(scene, &dir.join("final.json"))?;
        self.write_ledger(opened, scene)?;
        if !self.keep_checkpoint {
            let _ = std::fs::remove_file(&ckpt);
        }
        Ok(Ended::Finished)
    }
}
