//! The audit commands: `audit` (another engine's state recomputed exactly and its errors
//! reported), `state-at` (our engine's state at a checkpoint), `contact-cases` (golden contact
//! cases from a state) and `certify-check` (the certified contact path against the exact one).

use super::failure::{Failure, OrFailure, Status};
use super::scene::read_scene_file;
use super::{progress_bar, read_text};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use polyoracle::audit::{Audited, write_report};
use polyoracle::audit::{CATEGORIES, Selection, contact_cases};
use polyoracle::audit::{
    Options as AuditOptions, Thresholds, audit, exceeded_text, parse_thresholds,
};
use polyoracle::audit::{engine_state_text, read_state};
use polyoracle::exact::Precision;
use polyoracle::fs::TempFile;
use polyoracle::fs::write_atomically;
use polyoracle::progress::Progress;
use std::path::PathBuf;
use std::time::Instant;

/// Audit another engine: recompute every pair of a state (polyoracle-state/1) exactly and
/// report the engine's errors (report.md, report.json, histograms.png, contacts.csv and the
/// worst contacts as case files in worst/).
///
/// Exit status 0: within the thresholds; 1: a threshold exceeded (the report is written and
/// the exceeded checks are printed); 2: bad input (one line naming the body or contact and
/// the field; nothing written).
#[derive(Args)]
pub struct Audit {
    /// State file (golden/README.md, "Engine states").
    state: PathBuf,
    /// Thresholds file (polyoracle-audit-thresholds/1); strict defaults without it.
    #[arg(long, value_name = "FILE")]
    thresholds: Option<PathBuf>,
    /// Report directory (created; files in it are replaced atomically).
    #[arg(short, long)]
    output_dir: PathBuf,
    /// Also break the errors down by this key of the contacts' `flags` (e.g. `first_step`).
    #[arg(long, value_name = "FLAG")]
    by: Option<String>,
    /// MPFR precision in bits of our normals and the irrational error measures.
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(64..=65536))]
    precision: u32,
    /// No progress output (neither the bar on a terminal nor the progress lines in a log)
    #[arg(long)]
    quiet: bool,
}

impl Audit {
    /// Read (exit 2 on bad input, nothing written), audit, report; exit 1 when a threshold is
    /// exceeded.
    pub fn run(self) -> Result<Status, Failure> {
        let (state_path, dir, by, precision) =
            (&self.state, &self.output_dir, self.by, self.precision);
        let t = match &self.thresholds {
            None => Thresholds::default(),
            Some(p) => parse_thresholds(&read_text(p)?, &format!("thresholds {}", p.display()))
                .or_input()?,
        };
        let reading = if self.quiet {
            ProgressBar::hidden()
        } else {
            ProgressBar::new_spinner()
        };
        reading.set_style(
            ProgressStyle::with_template("{elapsed_precise} reading: {pos} contacts ({per_sec})")
                .or_failed()?,
        );
        let started = Instant::now();
        let state = read_state(state_path, &mut |n| {
            if n % 1024 == 0 {
                reading.set_position(n as u64);
            }
        })
        .or_input_at(state_path.display())?;
        reading.finish_and_clear();
        let read_secs = started.elapsed().as_secs_f64();
        std::fs::create_dir_all(dir).or_failed_at(dir.display())?;
        let csv_path = dir.join("contacts.csv");
        let (tmp, file) = TempFile::create(&csv_path, None).or_failed_at(csv_path.display())?;
        let mut csv = std::io::BufWriter::new(file);
        let bar = pairs_bar(self.quiet)?;
        let opts = AuditOptions {
            precision: Precision(precision),
            by: by.clone(),
        };
        let audit_started = Instant::now();
        let result = audit(
            &state,
            &t,
            &opts,
            &mut csv,
            &csv_path,
            &mut pairs_done(&bar),
        );
        bar.finish_and_clear();
        let summary = result.or_failed()?;
        let f = csv
            .into_inner()
            .map_err(|e| e.into_error())
            .or_failed_at(csv_path.display())?;
        f.sync_all().or_failed_at(csv_path.display())?;
        drop(f);
        tmp.commit().or_failed_at(csv_path.display())?;
        let audit_secs = audit_started.elapsed().as_secs_f64();
        let name = state_path.display().to_string();
        let audited = Audited {
            state_file: &name,
            state: &state,
            thresholds: &t,
            summary: &summary,
            by: by.as_deref(),
            precision_bits: precision,
        };
        write_report(dir, &audited).or_failed()?;
        let c = &summary.counts;
        say!(
            "audited {}: {} bodies, {} engine contacts, {} pairs evaluated in {:.1} s ({:.0} pairs/s; reading {:.1} s)",
            name,
            c.bodies,
            c.engine_contacts,
            c.pairs_evaluated,
            audit_secs,
            c.pairs_evaluated as f64 / audit_secs.max(1e-9),
            read_secs
        );
        say!(
            "matched {}, missed {}, ghost {}, flipped normals {}; report in {}",
            c.matched,
            c.missed,
            c.ghost,
            c.flipped_normals,
            dir.display()
        );
        let exceeded = summary.exceeded(&t);
        if exceeded.is_empty() {
            say!("verdict: pass");
            return Ok(Status::Done);
        }
        say!("verdict: fail");
        for (check, limit, observed, n) in exceeded {
            eprintln!(
                "polyoracle: threshold exceeded: {}",
                exceeded_text(check, limit, observed, n).replace('`', "")
            );
        }
        Ok(Status::Failed)
    }
}

/// Write the state of our own engine at a checkpoint as polyoracle-state/1: the bodies at
/// that step and the contacts our engine computes from them (for `polyoracle audit`).
#[derive(Args)]
pub struct StateAt {
    /// A checkpoint (checkpoint.json or final.json of a run).
    checkpoint: PathBuf,
    /// Output state file (written atomically).
    #[arg(short, long)]
    output: PathBuf,
}

impl StateAt {
    pub fn run(self) -> Result<Status, Failure> {
        let file = read_scene_file(&self.checkpoint, true)?;
        let text = engine_state_text(&file.scene).or_failed_at(self.checkpoint.display())?;
        write_atomically(&self.output, &text).or_failed_at(self.output.display())?;
        say!(
            "state of {} at step {} written to {}",
            file.name,
            file.scene.step,
            self.output.display()
        );
        Ok(Status::Done)
    }
}

/// Golden contact cases from a state (polyoracle-state/1, e.g. from `state-at`): every
/// candidate pair recomputed exactly, and the overlaps with the smallest volumes, the most
/// faces, the most ill-conditioned normals and those of pieces of crushed grains written as
/// `contact` cases (polyoracle-cases/1) with their exact world shapes, for `polyoracle golden`,
/// CGAL and other engines (golden/README.md, "Golden contacts from a state").
#[derive(Args)]
pub struct ContactCases {
    /// State file (golden/README.md, "Engine states").
    state: PathBuf,
    /// Output case file (written atomically).
    #[arg(short, long)]
    output: PathBuf,
    /// Cases with the smallest exact volumes.
    #[arg(long, default_value_t = 60)]
    smallest: usize,
    /// Cases whose intersection has the most faces.
    #[arg(long, default_value_t = 50)]
    most_faces: usize,
    /// Cases with the smallest relative eigenvalue gap of the shell curve's covariance.
    #[arg(long, default_value_t = 50)]
    ill_conditioned: usize,
    /// Cases of pieces of crushed grains (bodies named PARENT.K), deepest generation first.
    #[arg(long, default_value_t = 60)]
    pieces: usize,
    /// Case ids are PREFIX-CATEGORY-NNN.
    #[arg(long, default_value = "state")]
    prefix: String,
    /// MPFR precision in bits of the exact path's normals.
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(64..=65536))]
    precision: u32,
    /// No progress output (neither the bar on a terminal nor the progress lines in a log)
    #[arg(long)]
    quiet: bool,
}

impl ContactCases {
    pub fn run(self) -> Result<Status, Failure> {
        let (state_path, output) = (&self.state, &self.output);
        let selection = Selection {
            smallest: self.smallest,
            most_faces: self.most_faces,
            ill_conditioned: self.ill_conditioned,
            pieces: self.pieces,
        };
        let state = read_state(state_path, &mut |_| {}).or_input_at(state_path.display())?;
        let bar = pairs_bar(self.quiet)?;
        let source = state_path.file_name().map_or_else(
            || state_path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        let result = contact_cases(
            &state,
            &source,
            &self.prefix,
            &selection,
            Precision(self.precision),
            &mut pairs_done(&bar),
        );
        bar.finish_and_clear();
        let (text, counts) = result.or_failed()?;
        write_atomically(output, &text).or_failed_at(output.display())?;
        let taken: Vec<String> = CATEGORIES
            .iter()
            .zip(counts.taken)
            .map(|(c, n)| format!("{n} {c}"))
            .collect();
        say!(
            "{} pairs, {} overlaps ({} of pieces): {} cases ({}) written to {}",
            counts.pairs,
            counts.overlaps,
            counts.piece_overlaps,
            counts.taken.iter().sum::<usize>(),
            taken.join(", "),
            output.display()
        );
        Ok(Status::Done)
    }
}

/// Check the certified lazy contact against the exact path on a seeded stream of pairs
/// (random, bisected to 1 ulp from a change of contact, touching and coplanar cubes, scaled
/// by 2^+-990): every classification and every f64 bit must agree. Exit status 1 on any
/// disagreement.
#[derive(Args)]
pub struct CertifyCheck {
    /// Number of pairs.
    #[arg(long, default_value_t = 100_000)]
    pairs: u64,
    /// Seed of the stream.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// No progress output (neither the bar on a terminal nor the progress lines in a log)
    #[arg(long)]
    quiet: bool,
}

impl CertifyCheck {
    pub fn run(self) -> Result<Status, Failure> {
        let (pairs, seed) = (self.pairs, self.seed);
        let bar = progress_bar(
            pairs,
            "pairs",
            self.quiet,
            "{elapsed_precise} [{bar:40}] pair {pos}/{len} {msg}",
        )?;
        let c = polyoracle::geometry::lazy_check::check_range(
            seed,
            0,
            pairs,
            Precision::default(),
            |done| bar.set_position(done),
        );
        bar.finish_and_clear();
        say!(
            "{} pairs (seed {seed}): exact outcomes {} separated, {} touching, {} overlapping; certified {} empty ({} separating candidates) and {} overlaps (every bit equal), left to the exact path {} (uncertain sign) and {} (uncertain rounding); random pairs decided {} of {}; {} overlaps below 1e-30 of the grain volume, {} pairs scaled by 2^+-990",
            c.pairs,
            c.exact[0],
            c.exact[1],
            c.exact[2],
            c.empty,
            c.separation,
            c.overlap,
            c.undecided_sign,
            c.undecided_rounding,
            c.random[1],
            c.random[0],
            c.tiny_overlaps,
            c.extreme_scale
        );
        if c.mismatches.is_empty() {
            return Ok(Status::Done);
        }
        for m in c.mismatches.iter().take(20) {
            say!("disagreement: {m}");
        }
        Err(Failure::failed(format!(
            "{} disagreements",
            c.mismatches.len()
        )))
    }
}

/// The progress of a pass over the candidate pairs (`audit`, `contact-cases`): its length is
/// known when the first pair is done.
fn pairs_bar(quiet: bool) -> Result<Progress, Failure> {
    progress_bar(
        0,
        "pairs",
        quiet,
        "{elapsed_precise} [{bar:40}] {pos}/{len} pairs {msg}",
    )
}

/// The callback of a pass over the pairs, `(done, total)`, moving `bar`.
fn pairs_done(bar: &Progress) -> impl FnMut(u64, u64) + '_ {
    move |done, total| {
        if done == 1 {
            bar.set_length(total);
        }
        bar.set_position(done);
    }
}
