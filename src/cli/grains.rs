//! The grain commands: `grains` (a reproducible exact grain library, optionally with its
//! statistics and its Voronoi step as cases) and `grain-stats` (statistics of grain sets side by
//! side).

use super::failure::{Failure, OrFailure, Status};
use super::{labels_for, progress_bar};
use clap::Args;
use polyoracle::exact::Precision;
use polyoracle::exact::parse_decimal_exact;
use polyoracle::fs::write_atomically;
use polyoracle::geometry::{GrainParams, nuclei};
use polyoracle::io::{LibrarySpec, grain_seed, write_library};
use polyoracle::report::{GrainSet, GrainStat, markdown, read_grains, stats_json};
use polyoracle::report::{grain_histograms, png_atomically};
use rug::Rational;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Generate a grain library: COUNT random Voronoi grains graded by sieve size, exact and
/// reproducible from the seed (format polyoracle-grains/1, golden/README.md; lengths in m).
///
/// Grain i is the `grain` op with the seed SplitMix64(SEED) output i and the parameters in
/// the file's header. Exit status 2 on bad arguments; the file is written atomically.
#[derive(Args)]
pub struct Grains {
    /// Number of grains.
    #[arg(long)]
    count: u64,
    /// Library seed, an integer in [0, 2^64).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Sieve-size interval in mm, LO:HI (default: ballast A of the paper), or `none` to keep
    /// the cells' own size (the 5 x 5 x 5 volume in m).
    #[arg(long, default_value = "37.5:50", value_name = "LO:HI")]
    grading: String,
    /// Per-axis scale X:Y:Z of the cell before its random rotation (shape; exact decimals).
    #[arg(long, default_value = "1:1:1", value_name = "X:Y:Z")]
    aspect: String,
    /// Minimal distance between Voronoi nuclei in the 5 x 5 x 5 volume (exact decimal).
    #[arg(long, default_value = "1")]
    l_min: String,
    /// Stop drawing nuclei after this many consecutive rejections.
    #[arg(long, default_value_t = 1000)]
    max_rejections: u32,
    /// Output file.
    #[arg(short, long)]
    output: PathBuf,
    /// Also print statistics and write them with histograms (PNG) to the stats directory.
    #[arg(long)]
    stats: bool,
    /// Directory for --stats (default: the output path with `.stats` for `.json`).
    #[arg(long, value_name = "DIR")]
    stats_dir: Option<PathBuf>,
    /// MPFR precision in bits for the principal axes.
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(53..=65536))]
    precision: u32,
    /// No progress output (neither the bar on a terminal nor the progress lines in a log)
    #[arg(long)]
    quiet: bool,
    /// Also write the Voronoi step alone as a case file: one `voronoi_cell` case per grain
    /// (its nuclei, index 0, the 5 x 5 x 5 box), for timing against the CGAL oracle
    /// (scripts/bench_grains).
    #[arg(long, value_name = "FILE")]
    voronoi_cases: Option<PathBuf>,
}

impl Grains {
    pub fn run(self) -> Result<Status, Failure> {
        let params = grain_params(
            &self.grading,
            &self.aspect,
            &self.l_min,
            self.max_rejections,
        )?;
        let (count, seed) = (self.count, self.seed);
        let spec = LibrarySpec {
            count,
            seed,
            params,
        };
        let bar = progress_bar(
            count,
            "grains",
            self.quiet,
            "{elapsed_precise} [{bar:40}] {pos}/{len} grains {msg}",
        )?;
        let started = Instant::now();
        let mut collected = Vec::new();
        write_library(&self.output, &spec, Precision(self.precision), |_, g| {
            if self.stats {
                collected.push(GrainStat::of(&g.polyhedron));
            }
            bar.inc(1);
        })?;
        bar.finish_and_clear();
        let secs = started.elapsed().as_secs_f64();
        if let Some(path) = &self.voronoi_cases {
            let text = voronoi_case_file(&spec);
            write_atomically(path, &text).or_failed_at(path.display())?;
        }
        say!(
            "{count} grains written to {} in {secs:.1} s ({:.1} grains/s)",
            self.output.display(),
            count as f64 / secs.max(1e-9)
        );
        if self.stats {
            let dir = self
                .stats_dir
                .unwrap_or_else(|| self.output.with_extension("stats"));
            let set = GrainSet {
                label: format!("polyoracle (seed {seed})"),
                stats: collected,
            };
            write_stats(&dir, &[set])?;
        }
        Ok(Status::Done)
    }
}

/// Statistics of grain sets (libraries or vertex files), side by side: prints a table and
/// writes stats.md, stats.json and histograms.png to the output directory.
#[derive(Args)]
pub struct GrainStats {
    /// Grain libraries (polyoracle-grains/1) or vertex files (polyoracle-grain-vertices/1).
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Comma-separated labels, one per file (default: the file names).
    #[arg(long)]
    labels: Option<String>,
    /// Output directory.
    #[arg(short, long)]
    output_dir: PathBuf,
}

impl GrainStats {
    pub fn run(self) -> Result<Status, Failure> {
        let labels = labels_for(&self.files, self.labels)?;
        let mut sets = Vec::new();
        for (f, label) in self.files.iter().zip(labels) {
            let grains = read_grains(f).or_input()?;
            let stats = grains.iter().map(GrainStat::of).collect();
            sets.push(GrainSet { label, stats });
        }
        write_stats(&self.output_dir, &sets)?;
        Ok(Status::Done)
    }
}

/// Grain parameters from the `grains` arguments (lengths: grading in mm, written in m); exit
/// status 2 naming the option.
fn grain_params(
    grading: &str,
    aspect: &str,
    l_min: &str,
    max_rejections: u32,
) -> Result<GrainParams, Failure> {
    let num = |s: &str, what: &str| parse_decimal_exact(s).or_input_at(what);
    let mut p = GrainParams {
        l_min: num(l_min, "--l-min")?,
        max_rejections,
        ..GrainParams::default()
    };
    if p.l_min <= 0 {
        return Err(Failure::input("--l-min: must be positive"));
    }
    let a: Vec<&str> = aspect.split(':').collect();
    if a.len() != 3 {
        return Err(Failure::input(format!(
            "--aspect: expected X:Y:Z, got {aspect:?}"
        )));
    }
    for (scale, text) in p.scale.iter_mut().zip(&a) {
        *scale = num(text, "--aspect")?;
        if *scale <= 0 {
            return Err(Failure::input(format!(
                "--aspect: factor {text} must be positive"
            )));
        }
    }
    if grading != "none" {
        let (lo, hi) = grading.split_once(':').ok_or_else(|| {
            Failure::input(format!(
                "--grading: expected LO:HI in mm or none, got {grading:?}"
            ))
        })?;
        let mm = Rational::from((1, 1000));
        let (lo, hi) = (num(lo, "--grading")? * &mm, num(hi, "--grading")? * &mm);
        if !(lo > 0 && lo <= hi) {
            return Err(Failure::input("--grading: must be LO:HI with 0 < LO <= HI"));
        }
        p.grading = Some([lo, hi]);
    }
    if let Some((k, why)) = p.out_of_range() {
        let option = [
            ("l_min", "--l-min"),
            ("scale", "--aspect"),
            ("grading", "--grading"),
            ("max_rejections", "--max-rejections"),
        ]
        .iter()
        .find(|(key, _)| k.starts_with(key))
        .map_or("(parameters)", |(_, o)| *o);
        return Err(Failure::input(format!("{option}: {k} {why}")));
    }
    Ok(p)
}

/// The `voronoi_cell` cases of a library's grains (exact nuclei as "p/q" strings).
fn voronoi_case_file(spec: &LibrarySpec) -> String {
    use polyoracle::exact::{points_json, rational_json};
    let cases: Vec<String> = (0..spec.count)
        .map(|i| {
            let nuclei = points_json(
                nuclei(grain_seed(spec.seed, i), &spec.params),
                rational_json,
            );
            serde_json::json!({"id": format!("grain-{i}-voronoi"), "op": "voronoi_cell",
                "nuclei": nuclei, "index": 0, "box": [[0, 0, 0], [5, 5, 5]]})
            .to_string()
        })
        .collect();
    polyoracle::io::case_file_text(&cases)
}

/// Prints the statistics table and writes stats.md, stats.json and histograms.png into `dir`.
fn write_stats(dir: &Path, sets: &[GrainSet]) -> Result<(), Failure> {
    std::fs::create_dir_all(dir).or_failed_at(dir.display())?;
    let table = markdown(sets);
    say!("{table}");
    let md = format!(
        "# Grain statistics\n\nDefinitions: src/report/grain_stats.rs (lengths in mm, volumes in \
         cm^3).\n\n{table}\n![histograms](histograms.png)\n"
    );
    write_atomically(&dir.join("stats.md"), &md).or_failed_at(dir.display())?;
    let json = serde_json::to_string_pretty(&stats_json(sets)).or_failed()?;
    write_atomically(&dir.join("stats.json"), &(json + "\n")).or_failed_at(dir.display())?;
    let png = dir.join("histograms.png");
    png_atomically(&png, |p| grain_histograms(p, "Grain statistics", sets)).or_failed()?;
    say!("statistics written to {}", dir.display());
    Ok(())
}
