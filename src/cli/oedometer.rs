//! The `oedometer` command: the paper's oedometric test end to end (configuration, staged
//! pipeline with resume, report).

use super::failure::{Failure, OrFailure, Status};
use super::{progress_bar, read_json};
use clap::Args;
use polyoracle::fs::write_atomically;
use polyoracle::scenario::oedometer::resolve;
use polyoracle::scenario::oedometer::{
    OedometerError, Options, Progress as StageProgress, report, run, run_load_stage, stage_report,
};
use serde_json::Value;
use std::path::PathBuf;
use std::time::Instant;

/// The oedometric test of the paper's section 5, end to end: placement, free fall, removal
/// above the height limit, vibration, settling, and the sinusoidal loading with crushing for
/// every f0 variant; then the report (load-displacement CSV, PNG and SVG with all variants and
/// YADE's runs found in OUTDIR/yade/, breakages and removed mass against the load, VTK
/// snapshots and cross-section pictures at the start of loading, at the peak and after
/// unloading, summary.json). Every parameter: --preset, then --config, then --f0
/// (golden/README.md, "Oedometer").
///
/// Restart the same command to resume after an interruption: finished stages are kept,
/// the interrupted one continues from its checkpoint, the result is the same. The variants
/// are independent: one process runs them `--jobs` at a time; or, after `--prepare-only`,
/// run one process per `--f0 X` into the same OUTDIR side by side (or as cluster jobs), then
/// once more without --f0 overrides for the combined report. Exit status 2 on bad input
/// (naming the field; checked before anything is written), 1 on a failure, 3 when stopped by
/// --stop-after, 4 when a step makes the state non-finite (the stage's last checkpoint is
/// kept), 130 when interrupted (temporary files removed; run the same command again to
/// resume).
///
/// With --stage FILE it runs one load stage from its scene file instead (see --stage).
#[derive(Args)]
pub struct Oedometer {
    /// The preset the configuration starts from: smoke (minutes) or paper (the full test).
    #[arg(long, default_value = "smoke")]
    preset: String,
    /// A JSON file of configuration keys to change (polyoracle-oedometer/1; only the keys
    /// that change).
    #[arg(long)]
    config: Option<PathBuf>,
    /// Comma-separated strengths f0 in MPa (overrides crushing.f0), e.g. 400,500,600.
    #[arg(long, value_name = "MPA,...")]
    f0: Option<String>,
    /// Stop after the shared preparation (to run the variants side by side afterwards).
    #[arg(long)]
    prepare_only: bool,
    /// Variants run side by side in this process (threads; default: the number of cores).
    /// The results are the same bytes for any number.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=1024))]
    jobs: Option<u32>,
    /// Write the effective configuration (preset + file) to OUTDIR/config.json and stop.
    #[arg(long)]
    print_config: bool,
    /// Stop after this many steps of this process, at a checkpoint written for it (exit
    /// status 3; run the same command again to continue): for sessions or job slots of bounded
    /// length.
    #[arg(long, value_name = "STEPS")]
    stop_after: Option<u64>,
    /// Run one load stage from its scene file instead of the pipeline: a variant's
    /// OUTDIR/f0-<MPa>/stage.json (the settled packing, the plate, crushing and the load record)
    /// as it is, or edited (other materials, load or strength on the same packing). Its files
    /// go into OUTDIR itself, as a variant's into its directory, with summary.json
    /// (polyoracle-oedometer-stage/1), load_displacement.png, section.png and view.png; the
    /// pipeline's own file gives the pipeline's bytes. Goes with --stop-after and --quiet only;
    /// run the same command again to continue.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["preset", "config", "f0", "prepare_only", "jobs", "print_config"])]
    stage: Option<PathBuf>,
    /// No progress output (neither the bar on a terminal nor the progress lines in a log)
    #[arg(long)]
    quiet: bool,
    /// Output directory.
    #[arg(short, long)]
    output: PathBuf,
}

impl Oedometer {
    pub fn run(self) -> Result<Status, Failure> {
        if let Some(file) = &self.stage {
            return self.run_stage(file);
        }
        let output = &self.output;
        let over = match &self.config {
            Some(p) => Some((p.display().to_string(), read_json(p)?)),
            None => None,
        };
        let f0: Option<Vec<f64>> = self
            .f0
            .as_deref()
            .map(|s| {
                s.split(',')
                    .map(|x| {
                        x.trim()
                            .parse::<f64>()
                            .ok()
                            .filter(|v| v.is_finite() && *v > 0.0)
                            .map(|v| v * 1e6)
                            .ok_or_else(|| {
                                Failure::input(format!(
                                    "--f0: {x:?} is not a positive number of MPa"
                                ))
                            })
                    })
                    .collect::<Result<_, _>>()
            })
            .transpose()?;
        let (doc, cfg) = resolve(
            &self.preset,
            over.as_ref().map(|(n, v)| (n.as_str(), v)),
            f0.as_deref(),
        )
        .or_input()?;
        if self.print_config {
            std::fs::create_dir_all(output).or_failed_at(output.display())?;
            let p = output.join("config.json");
            let text = serde_json::to_string_pretty(&doc).expect("JSON") + "\n";
            write_atomically(&p, &text).or_failed_at(p.display())?;
            say!("configuration written to {}", p.display());
            return Ok(Status::Done);
        }
        let started = Instant::now();
        let jobs = self.jobs.map_or_else(
            || std::thread::available_parallelism().map_or(1, |n| n.get()),
            |j| j as usize,
        );
        let opts = Options {
            prepare_only: self.prepare_only,
            stop_after: self.stop_after,
            jobs,
        };
        let note = format!(
            "finished stages and the running stage's last checkpoint are kept in {}; run the same command again to continue",
            output.display()
        );
        let Some(summary) = with_progress(self.quiet, note, |progress| {
            run(&doc, &cfg, output, &opts, progress)
        })?
        else {
            return Ok(Status::Stopped);
        };
        if self.prepare_only {
            say!(
                "preparation done in {:.1} s: {}",
                started.elapsed().as_secs_f64(),
                output.join("prep").display()
            );
            return Ok(Status::Done);
        }
        // Any error of the report is exit status 1, whatever its kind.
        report(&cfg, output).or_failed()?;
        say!(
            "oedometer {}: {} grains, {} variant(s) in {:.1} s; report in {}",
            cfg.name,
            summary["sample"]["grains"],
            cfg.f0.len(),
            started.elapsed().as_secs_f64(),
            output.display()
        );
        Ok(Status::Done)
    }

    /// `--stage FILE`: one load stage from its file into OUTDIR, then its chart and pictures.
    fn run_stage(&self, file: &std::path::Path) -> Result<Status, Failure> {
        let output = &self.output;
        let doc = read_json(file)?;
        let started = Instant::now();
        let opts = Options {
            prepare_only: false,
            stop_after: self.stop_after,
            jobs: 1,
        };
        let name = file.display().to_string();
        let note = format!(
            "the stage's last checkpoint is kept in {}; run the same command again to continue",
            output.display()
        );
        let Some(summary) = with_progress(self.quiet, note, |progress| {
            run_load_stage(&doc, &name, output, &opts, progress)
        })?
        else {
            return Ok(Status::Stopped);
        };
        let stage = summary["name"].as_str().unwrap_or("stage").to_string();
        // Any error of the report is exit status 1, whatever its kind.
        stage_report(output, &stage).or_failed()?;
        let v = &summary["variant"];
        say!(
            "oedometer stage {stage}: {} steps, {} breakage(s), peak displacement {:.2} mm, in {:.1} s; results in {}",
            v["steps"],
            v["breakages"],
            v["peak_displacement"].as_f64().unwrap_or(f64::NAN) * 1e3,
            started.elapsed().as_secs_f64(),
            output.display()
        );
        Ok(Status::Done)
    }
}

/// Runs `job` with a progress bar (the stage, its phase, simulated time and ETA) and `note` for
/// an interruption; `None` when it stopped as asked (--stop-after), after saying so.
fn with_progress(
    quiet: bool,
    note: String,
    job: impl FnOnce(&mut dyn FnMut(StageProgress)) -> Result<Value, OedometerError>,
) -> Result<Option<Value>, Failure> {
    polyoracle::fs::set_interrupt_note(note);
    let bar = progress_bar(
        1,
        "step",
        quiet,
        "{elapsed_precise} {prefix} [{bar:30}] {pos}/{len} {msg}",
    )?;
    let mut stage = String::new();
    let result = job(&mut |p| {
        if p.stage != stage {
            stage = p.stage.clone();
            bar.set_prefix(format!("oedometer {}", p.stage));
        }
        bar.set_length(p.max_steps.max(1));
        bar.set_message(format!("{}, t = {:.4} s", p.phase, p.time));
        bar.set_position(p.step);
    });
    bar.finish_and_clear();
    match result {
        Ok(s) => Ok(Some(s)),
        Err(OedometerError::Interrupted(n)) => {
            say!("stopped after {n} steps as asked; run the same command again to resume");
            Ok(None)
        }
        Err(e) => Err(e.into()),
    }
}
