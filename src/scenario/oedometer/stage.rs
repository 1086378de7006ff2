//! One stage of the pipeline in its directory: skipped when done, resumed from its checkpoint
//! when interrupted, else begun; stepped by the engine's one stage loop
//! ([`crate::dem::stage`]) with the stage's driver.

use super::drivers::StageDriver;
use super::{OedometerError, Progress, Res, io, restore, write_json};
use crate::dem::file::{SceneFile, parse_scene};
use crate::dem::scene::Scene;
use crate::dem::stage::{Driver, Ended, Stage};
use crate::dem::vtk::{Collection, write_snapshot};
use serde_json::Value;
use std::path::Path;

/// The header line (with its newline) of a stage's `series.csv`, if the file has one.
pub(super) fn series_head(dir: &Path) -> Option<String> {
    let text = std::fs::read_to_string(dir.join("series.csv")).ok()?;
    text.split_inclusive('\n').next().map(String::from)
}

/// Steps left in this process before a requested stop, and steps done.
pub(super) struct Budget(pub Option<u64>, pub u64);

/// A stage driver as the engine's loop sees it: one table, `series.csv`; done only after a
/// step.
struct Steps<'a>(&'a dyn StageDriver);

impl Driver for Steps<'_> {
    fn before(&self, scene: &mut Scene) {
        self.0.before(scene);
    }
    fn done(&self, scene: &Scene) -> bool {
        scene.step > 0 && self.0.done(scene)
    }
    fn tables(&self) -> Vec<(&'static str, &'static str)> {
        vec![("series.csv", self.0.head())]
    }
    fn rows(&self, scene: &Scene) -> Vec<String> {
        vec![self.0.row(scene)]
    }
    fn snapshot(&self, step: u64) -> Option<&'static str> {
        self.0.snapshot(step)
    }
}

/// Runs (or resumes, or skips when done) one stage in `dir`.
pub(super) fn run_stage(
    name: &str,
    dir: &Path,
    doc: &Value,
    driver: &dyn StageDriver,
    budget: &mut Budget,
    progress: &mut dyn FnMut(Progress),
) -> Res<(SceneFile, Scene)> {
    std::fs::create_dir_all(dir.join("vtk")).map_err(io(dir))?;
    let (fin, ckpt, csv) = (
        dir.join("final.json"),
        dir.join("checkpoint.json"),
        dir.join("series.csv"),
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
    let (file, resumed) = match ckpt.exists().then(|| restore(&ckpt)).transpose()? {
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
            (f, true)
        }
        Some(_) => {
            return Err(OedometerError::Input(format!(
                "{}: a checkpoint of another configuration; use a new output directory",
                ckpt.display()
            )));
        }
        None => {
            let f = parse_scene(doc).map_err(OedometerError::Scene)?;
            write_json(&dir.join("stage.json"), doc)?;
            (f, false)
        }
    };
    let steps = Steps(driver);
    let stage = Stage {
        label: format!("stage {name}"),
        title: name,
        dir,
        file: &file,
        driver: &steps,
        breakages: file.scene.crushing.is_some(),
        output_snapshots: false,
        snapshot_checkpoints: true,
        keep_checkpoint: false,
        stop_at: budget
            .0
            .map(|limit| file.scene.step + limit.saturating_sub(budget.1)),
    };
    let mut scene = file.scene.clone();
    let opened = stage.open(&scene, resumed).map_err(OedometerError::Stage)?;
    if !resumed {
        write_snapshot(dir, "start", &scene, name, &mut Collection::default())
            .map_err(|(p, e)| OedometerError::Io(p, e))?;
    }
    let ended = stage
        .run(&mut scene, &opened, &mut |s: &Scene| {
            progress(Progress {
                stage: name.into(),
                phase: driver.phase(s.step - 1),
                step: s.step,
                max_steps: driver.max_steps(),
                time: s.time,
            })
        })
        .map_err(OedometerError::Stage);
    budget.1 += scene.step - file.scene.step;
    match ended? {
        Ended::Finished => Ok((file, scene)),
        Ended::Stopped => Err(OedometerError::Interrupted(budget.1)),
    }
}
