//! The scene commands: `place` (the oedometer's grains placed without overlap, written as a
//! scene), `run` (a DEM scene run, resumable) and `scene-at` (a run's state as a new scene); and
//! the reading of a scene file or checkpoint they and the other commands share.

use super::failure::{Failure, OrFailure, Status};
use super::{progress_bar, read_json};
use clap::Args;
use polyoracle::dem::{SceneFile, parse_scene, restore_checkpoint, scene_at};
use polyoracle::dem::{Start, run as run_scene};
use polyoracle::fs::parse_json;
use polyoracle::fs::write_atomically;
use polyoracle::report::read_grains;
use polyoracle::scenario::{Cylinder, MAX_STAVES, PlacementSpec, SceneParams, place, scene_text};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Sequential random placement without overlap (the paper's oedometer): grains of a
/// library placed one by one at random in a steel cylinder, written as a scene
/// (polyoracle-scene/1) ready for `polyoracle run`.
///
/// Grain i of the library (in order, the first COUNT) gets up to MAX_TRIES random offsets
/// (uniform in the disc and height that keep its own extent inside); a trial is rejected
/// when any vertex is not strictly inside the cylinder (x^2 + y^2 < (D/2)^2, FLOOR < z <
/// FLOOR + HEIGHT) or when the grain overlaps or touches a grain already placed (exact
/// tests; so the scene starts without contact); then the grain is skipped. Deterministic
/// from the seed. The cylinder is make_scene.py's: a floor and STAVES planar steel staves.
/// Scene: gravity 5 g, dt {"auto": 0.2}, materials as scripts/crushing/make_scene.py
/// (src/scenario/placement.rs). Exit status 2 on bad arguments; written atomically.
#[derive(Args)]
pub struct Place {
    /// Grain library (polyoracle-grains/1, from `polyoracle grains`).
    #[arg(long)]
    library: PathBuf,
    /// Number of grains to place (the library's first COUNT).
    #[arg(long)]
    count: usize,
    /// Seed of the random offsets, an integer in [0, 2^64).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Inner diameter of the cylinder in m (the paper's oedometer: 0.3).
    #[arg(long, default_value_t = 0.3, allow_negative_numbers = true)]
    diameter: f64,
    /// Height of the placement region in m (the paper: 1).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    height: f64,
    /// Lowest z of the placement region in m (the floor's top is z = 0); the staves reach
    /// FLOOR + HEIGHT.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    floor: f64,
    /// Number of staves of the cylinder.
    #[arg(long, default_value_t = 24)]
    staves: u32,
    /// Trials per grain before it is skipped.
    #[arg(long, default_value_t = 1000)]
    max_tries: u32,
    /// Steps of the written scene.
    #[arg(long, default_value_t = 1000)]
    steps: u64,
    /// Scene name.
    #[arg(long, default_value = "oedometer-placement")]
    name: String,
    /// Output scene file.
    #[arg(short, long)]
    output: PathBuf,
    /// No progress output (neither the bar on a terminal nor the progress lines in a log)
    #[arg(long)]
    quiet: bool,
}

impl Place {
    pub fn run(self) -> Result<Status, Failure> {
        let Place {
            library,
            count,
            seed,
            diameter,
            height,
            floor,
            staves,
            max_tries,
            steps,
            name,
            output,
            quiet,
        } = self;
        let positive = |x: f64, what: &str| {
            if x.is_finite() && x > 0.0 {
                Ok(())
            } else {
                Err(Failure::input(format!(
                    "{what}: must be a positive number, got {x}"
                )))
            }
        };
        positive(diameter, "--diameter")?;
        positive(height, "--height")?;
        if !(floor.is_finite() && floor >= 0.0) {
            return Err(Failure::input(format!(
                "--floor: must be >= 0 (the floor's top is z = 0), got {floor}"
            )));
        }
        if count == 0 {
            return Err(Failure::input("--count: must be positive"));
        }
        if !(3..=MAX_STAVES).contains(&staves) {
            return Err(Failure::input(format!(
                "--staves: must be in [3, {MAX_STAVES}], got {staves}"
            )));
        }
        if max_tries == 0 {
            return Err(Failure::input("--max-tries: must be positive"));
        }
        let grains = read_grains(&library).or_input_at("--library")?;
        if count > grains.len() {
            return Err(Failure::input(format!(
                "--count: {count} exceeds the {} grains of {}",
                grains.len(),
                library.display()
            )));
        }
        let grains = &grains[..count];
        let spec = PlacementSpec {
            seed,
            cylinder: Cylinder {
                diameter,
                staves,
                wall: 0.02,
                top: floor + height,
            },
            floor,
            height,
            max_tries,
        };
        let bar = progress_bar(
            count as u64,
            "grains",
            quiet,
            "{elapsed_precise} [{bar:40}] {pos}/{len} grains {msg}",
        )?;
        let started = Instant::now();
        let placement = place(grains, &spec, |placed, skipped| {
            bar.set_message(format!("{placed} placed, {skipped} skipped"));
            bar.inc(1);
        });
        bar.finish_and_clear();
        let params = SceneParams {
            name,
            steps,
            ..SceneParams::default()
        };
        let text = scene_text(
            grains,
            &spec,
            &placement,
            &params,
            &library.display().to_string(),
        );
        write_atomically(&output, &text).or_failed_at(output.display())?;
        say!(
            "{} grains placed, {} skipped (after {max_tries} tries each), {} tries \
             ({} outside the cylinder, {} colliding; {} exact grain tests) in {:.1} s; \
             scene written to {}",
            placement.placed.len(),
            placement.skipped.len(),
            placement.tries,
            placement.rejected_container,
            placement.rejected_collision,
            placement.exact_tests,
            started.elapsed().as_secs_f64(),
            output.display()
        );
        Ok(Status::Done)
    }
}

/// Run a DEM scene (polyoracle-scene/1, golden/README.md): writes series.csv, bodies.csv,
/// contacts.csv, VTK snapshots (legacy .vtk, and .vtu with the contact network, listed in
/// snapshots.pvd and contacts.pvd for ParaView), checkpoints, filter_counts.json and ledger.json
/// (the wall time and filter counts of every step kept, over all the processes that ran them)
/// into OUTPUT_DIR.
///
/// Contacts go through the certified path first (the exact path's bits, proved); with the
/// environment variable POLYORACLE_EXACT_ONLY set, every contact goes through the exact path
/// (the same outputs, slower). Exit status 2 on a bad scene (one line naming the scene and
/// field); 4 when a step makes the state non-finite (one line naming the step, the body and
/// the quantity; nothing of that step is written, the last checkpoint is kept); 3 after
/// --stop-after; 130 when interrupted (temporary files removed; resume with --resume); 1 on
/// any other failure.
#[derive(Args)]
pub struct Run {
    /// Scene file.
    scene: PathBuf,
    /// Output directory.
    #[arg(short, long)]
    output_dir: PathBuf,
    /// Continue from OUTPUT_DIR/checkpoint.json (of the same scene) instead of starting over;
    /// the result is bit-identical to an uninterrupted run.
    #[arg(long, conflicts_with = "overwrite")]
    resume: bool,
    /// Start over in an OUTPUT_DIR that holds a run: remove that run's outputs first (its CSV
    /// files, checkpoints, filter_counts.json, ledger.json, the .pvd collections and vtk/*.vtk,
    /// vtk/*.vtu).
    /// Without it such a directory is
    /// refused.
    #[arg(long)]
    overwrite: bool,
    /// No progress output (neither the bar on a terminal nor the progress lines in a log)
    #[arg(long)]
    quiet: bool,
    /// Stop at this step after writing a checkpoint (exit status 3; continue with --resume): for
    /// sessions or job slots of bounded length. At or after the last step the run ends as usual
    #[arg(long, value_name = "STEP")]
    stop_after: Option<u64>,
}

impl Run {
    pub fn run(self) -> Result<Status, Failure> {
        let Run {
            scene,
            output_dir,
            resume,
            overwrite,
            quiet,
            stop_after,
        } = self;
        let doc = read_json(&scene)?;
        let file = parse_scene(&doc).or_input_at(scene.display())?;
        if resume {
            let ck = output_dir.join("checkpoint.json");
            let text = std::fs::read_to_string(&ck).or_input_at(format_args!(
                "{}: no checkpoint to resume from",
                ck.display()
            ))?;
            let c = parse_json(&text)
                .or_input_at(format_args!("{}: truncated or not JSON", ck.display()))?;
            if c["scene"] != doc {
                return Err(Failure::input(format!(
                    "{}: a checkpoint of another scene than {} (field scene)",
                    ck.display(),
                    scene.display()
                )));
            }
        }
        polyoracle::fs::set_interrupt_note(format!(
            "the outputs up to the last checkpoint are kept in {}; continue with: polyoracle run {} -o {} --resume",
            output_dir.display(),
            scene.display(),
            output_dir.display()
        ));
        let steps = file.steps;
        let bar = progress_bar(
            steps,
            "step",
            quiet,
            "{elapsed_precise} [{bar:40}] step {pos}/{len} {msg}",
        )?;
        let started = Instant::now();
        let name = file.name.clone();
        let start = match (resume, overwrite) {
            (true, _) => Start::Resume,
            (false, true) => Start::Overwrite,
            (false, false) => Start::New,
        };
        bar.set_prefix(format!("run {name}"));
        let end = run_scene(file, &output_dir, start, stop_after, |step, _, t| {
            bar.set_position(step);
            bar.set_message(format!("t = {t:.6} s"));
        })?;
        bar.finish_and_clear();
        let fc = &end.filter_counts;
        let certified = fc.hint + fc.separation + fc.overlap.iter().sum::<u64>();
        let exact = fc.exact_combinatorics + fc.exact_construction + fc.exact_separation;
        say!(
            "certified path: {certified} pairs decided without exact arithmetic, {exact} by the exact path (filter_counts.json)"
        );
        say!(
            "scene {name}: {} steps, t = {:.6e} s, {} contacts at the end, {:.1} s wall; output in {}",
            end.step,
            end.time,
            end.last_contacts.len(),
            started.elapsed().as_secs_f64(),
            output_dir.display()
        );
        if end.step < steps {
            say!(
                "stopped after step {} as asked (checkpoint.json kept); continue with: polyoracle run {} -o {} --resume",
                end.step,
                scene.display(),
                output_dir.display()
            );
            return Ok(Status::Stopped);
        }
        Ok(Status::Done)
    }
}

/// Turn a checkpoint into a new scene file whose bodies are the exact world shapes at that
/// state (with their velocities; the pieces of crushed grains in place of their parents):
/// the same packing for another run or another engine.
#[derive(Args)]
pub struct SceneAt {
    /// A checkpoint (checkpoint.json or final.json of a run).
    checkpoint: PathBuf,
    /// Steps of the new scene.
    #[arg(long, default_value_t = 1000)]
    steps: u64,
    /// Output scene file (written atomically).
    #[arg(short, long)]
    output: PathBuf,
}

impl SceneAt {
    pub fn run(self) -> Result<Status, Failure> {
        let file = read_scene_file(&self.checkpoint, true)?;
        let scene = scene_at(&file, &file.scene, self.steps);
        let mut text = String::from("{");
        let obj = scene.as_object().expect("a scene is an object");
        for (i, (k, v)) in obj.iter().enumerate() {
            let sep = if i + 1 < obj.len() { "," } else { "" };
            if k == "bodies" {
                let bodies: Vec<String> = v
                    .as_array()
                    .into_iter()
                    .flatten()
                    .map(|b| b.to_string())
                    .collect();
                text.push_str(&format!(
                    "\n \"bodies\": [\n  {}\n ]{sep}",
                    bodies.join(",\n  ")
                ));
            } else {
                text.push_str(&format!(
                    "\n {}: {v}{sep}",
                    serde_json::Value::String(k.clone())
                ));
            }
        }
        text.push_str("}\n");
        write_atomically(&self.output, &text).or_failed_at(self.output.display())?;
        say!(
            "scene {} written to {}",
            scene["name"].as_str().unwrap_or(""),
            self.output.display()
        );
        Ok(Status::Done)
    }
}

/// A checkpoint (`checkpoint_only`), or a scene file or a checkpoint, read; errors exit 2 naming
/// the file.
pub(super) fn read_scene_file(path: &Path, checkpoint_only: bool) -> Result<SceneFile, Failure> {
    let doc = read_json(path)?;
    if checkpoint_only || doc["format"] == "polyoracle-checkpoint/1" {
        restore_checkpoint(&doc)
    } else {
        parse_scene(&doc)
    }
    .or_input_at(path.display())
}
