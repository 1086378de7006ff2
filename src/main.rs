//! The `polyoracle` command line: `eval`, `golden`, `grains`, `grain-stats`, `place`, `run`, `demo`,
//! timing helpers.

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use polyoracle::audit::report::write_report;
use polyoracle::audit::state::{engine_state_text, read_state};
use polyoracle::audit::{
    Options as AuditOptions, Thresholds, audit, exceeded_text, parse_thresholds,
};
use polyoracle::dem::file::{parse_scene, restore_checkpoint, scene_at};
use polyoracle::dem::run::{RunError, Start, run as run_scene};
use polyoracle::exact::num::parse_decimal_exact;
use polyoracle::exact::{Point, Precision};
use polyoracle::fs::{TempFile, parse_json};
use polyoracle::geometry::enclosure::{LocalEnclosure, WorldEnclosure};
use polyoracle::geometry::grain::{GrainParams, nuclei};
use polyoracle::geometry::lazy::{Lazy, Posed, lazy_contact};
use polyoracle::geometry::plain::{PlainShape, plain_contact};
use polyoracle::io::library::{LibraryError, LibrarySpec, grain_seed, write_library};
use polyoracle::io::{
    Case, Op, evaluate, evaluate_all, parse_cases, results_text, write_atomically,
};
use polyoracle::progress::Progress;
use polyoracle::report::grain_stats::{GrainSet, GrainStat, markdown, read_grains, stats_json};
use polyoracle::report::plot::{csv_series, grain_histograms, line_chart, png_atomically};
use polyoracle::scenario::placement::{
    Cylinder, MAX_STAVES, PlacementSpec, SceneParams, place, scene_text,
};
use polyoracle::{ContactOutcome, ConvexPolyhedron, Intersection, contact};
use rug::Rational;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Writes to standard output; a closed pipe (`| head`) ends the program quietly instead of
/// panicking.
fn emit(text: &str) -> Result<(), (u8, String)> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        Err(e) => Err((1, format!("standard output: {e}"))),
    }
}

/// `println!` through [`emit`].
macro_rules! say {
    ($($arg:tt)*) => {
        emit(&format!("{}\n", format!($($arg)*)))?
    };
}

/// The exit statuses, at the end of every subcommand's `--help` (README, "Bad input,
/// interruptions and exit codes").
const EXIT_STATUS: &str = "Exit status: 0 done; 1 a failure (a file cannot be written, an audit \
threshold exceeded, a check failed); 2 bad input or arguments (one line naming the field, nothing \
written); 3 stopped by --stop-after (a checkpoint written; run the same command again to \
continue); 4 a step made the state non-finite (named; the last checkpoint kept); 130 interrupted \
by SIGINT, SIGTERM or SIGHUP (temporary files removed; what was kept is said). Not every status \
arises in every command.";

/// Exact-geometry reference for polyhedral DEM (Eliáš 2014): evaluates case files exactly.
#[derive(Parser)]
#[command(name = "polyoracle", version, propagate_version = true, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Evaluate a case file (polyoracle-cases/1) and write its results (polyoracle-results/1).
    ///
    /// Exit status 2 on bad input (one line naming the case and field); no output file is
    /// written then. Geometrically degenerate but valid cases get their status in the results.
    #[command(allow_negative_numbers = true, after_long_help = EXIT_STATUS)]
    Eval {
        /// Case file (see golden/README.md).
        cases: PathBuf,
        /// Result file (written atomically); standard output when omitted.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// MPFR precision in bits for irrational outputs (principal axes).
        #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(53..=65536))]
        precision: u32,
        /// Instead of results, print `ID<TAB>mean seconds` per case over N evaluations.
        #[arg(long, value_name = "N")]
        time_repeats: Option<u32>,
    },
    /// Regenerate golden/exact/*.json from golden/cases/*.json and say which files changed.
    #[command(allow_negative_numbers = true, after_long_help = EXIT_STATUS)]
    Golden {
        /// The golden directory (holding cases/ and exact/).
        #[arg(long, default_value = "golden")]
        dir: PathBuf,
        /// Write nothing; exit 1 if any result file would change.
        #[arg(long)]
        check: bool,
    },
    /// Time the contact computation alone (hulls built beforehand, no I/O) for every `contact`
    /// case of a file: prints `ID<TAB>status<TAB>faces of A<TAB>faces of B<TAB>seconds per exact
    /// contact<TAB>seconds for the intersection with its exact volume and centroid only<TAB>seconds
    /// for the engine's certified path (world enclosures, certified contact, the exact contact
    /// when undecided)<TAB>seconds for the plain-f64 baseline<TAB>certified|exact` (see
    /// scripts/bench_contact).
    #[command(allow_negative_numbers = true, after_long_help = EXIT_STATUS)]
    TimeContacts {
        /// Case file with `contact` cases (other ops are skipped).
        cases: PathBuf,
        /// Repetitions per case.
        #[arg(long, default_value_t = 10)]
        repeats: u32,
    },
    /// Generate a grain library: COUNT random Voronoi grains graded by sieve size, exact and
    /// reproducible from the seed (format polyoracle-grains/1, golden/README.md; lengths in m).
    ///
    /// Grain i is the `grain` op with the seed SplitMix64(SEED) output i and the parameters in
    /// the file's header. Exit status 2 on bad arguments; the file is written atomically.
    #[command(allow_negative_numbers = true, after_long_help = EXIT_STATUS)]
    Grains {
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
    },
    /// Statistics of grain sets (libraries or vertex files), side by side: prints a table and
    /// writes stats.md, stats.json and histograms.png to the output directory.
    #[command(allow_negative_numbers = true, after_long_help = EXIT_STATUS)]
    GrainStats {
        /// Grain libraries (polyoracle-grains/1) or vertex files (polyoracle-grain-vertices/1).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Comma-separated labels, one per file (default: the file names).
        #[arg(long)]
        labels: Option<String>,
        /// Output directory.
        #[arg(short, long)]
        output_dir: PathBuf,
    },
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
    #[command(allow_negative_numbers = true, after_long_help = EXIT_STATUS)]
    Place {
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
    },
    /// Run a DEM scene (polyoracle-scene/1, golden/README.md): writes series.csv, bodies.csv,
    /// contacts.csv, VTK snapshots (legacy .vtk, and .vtu with the contact network, listed in
    /// snapshots.pvd and contacts.pvd for ParaView), checkpoints and filter_counts.json into
    /// OUTPUT_DIR.
    ///
    /// Contacts go through the certified path first (the exact path's bits, proved); with the
    /// environment variable POLYORACLE_EXACT_ONLY set, every contact goes through the exact path
    /// (the same outputs, slower). Exit status 2 on a bad scene (one line naming the scene and
    /// field); 4 when a step makes the state non-finite (one line naming the step, the body and
    /// the quantity; nothing of that step is written, the last checkpoint is kept); 3 after
    /// --stop-after; 130 when interrupted (temporary files removed; resume with --resume); 1 on
    /// any other failure.
    #[command(allow_negative_numbers = true, after_long_help = EXIT_STATUS)]
    Run {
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
        /// files, checkpoints, filter_counts.json, the .pvd collections and vtk/*.vtk, vtk/*.vtu).
        /// Without it such a directory is
        /// refused.
        #[arg(long)]
        overwrite: bool,
        /// No progress output (neither the bar on a terminal nor the progress lines in a log)
        #[arg(long)]
        quiet: bool,
        /// Stop at this step after writing a checkpoint, as if interrupted (to test --resume).
        #[arg(long, value_name = "STEP")]
        stop_after: Option<u64>,
    },
    /// Turn a checkpoint into a new scene file whose bodies are the exact world shapes at that
    /// state (with their velocities; the pieces of crushed grains in place of their parents):
    /// the same packing for another run or another engine.
    #[command(allow_negative_numbers = true, after_long_help = EXIT_STATUS)]
    SceneAt {
        /// A checkpoint (checkpoint.json or final.json of a run).
        checkpoint: PathBuf,
        /// Steps of the new scene.
        #[arg(long, default_value_t = 1000)]
        steps: u64,
        /// Output scene file (written atomically).
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Plot columns of CSV files (e.g. a run's bodies.csv beside YADE's) as lines in one PNG.
    ///
    /// Example: `polyoracle plot out/bodies.csv golden/yade/scenes/drop.csv --x time --y z
    /// --where body=1 --labels polyoracle,YADE -o drop-z.png`.
    #[command(allow_negative_numbers = true, after_long_help = EXIT_STATUS)]
    Plot {
        /// CSV files with a header row, one series each.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Column for the horizontal axis.
        #[arg(long, default_value = "time")]
        x: String,
        /// Column to plot.
        #[arg(long)]
        y: String,
        /// Keep only rows with COLUMN=VALUE (repeatable).
        #[arg(long = "where", value_name = "COLUMN=VALUE")]
        filters: Vec<String>,
        /// Comma-separated labels, one per file (default: the file names).
        #[arg(long)]
        labels: Option<String>,
        /// Chart title (default: the y column).
        #[arg(long)]
        title: Option<String>,
        /// Output PNG.
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Pictures of scene states (a scene file, or a run's checkpoint.json / final.json), one
    /// panel per file: a shaded 3D view, or with --section Y the cross-section by the plane y = Y.
    ///
    /// Free bodies are coloured by index, fixed and prescribed ones pale. Example:
    /// `polyoracle picture scene.json out/final.json --titles before,after -o crush.png`.
    #[command(allow_negative_numbers = true, after_long_help = EXIT_STATUS)]
    Picture {
        /// Scene files or checkpoints.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Comma-separated panel titles (default: the file names).
        #[arg(long)]
        titles: Option<String>,
        /// Direction towards the viewer, X,Y,Z (z is up).
        #[arg(long, default_value = "1,-1.6,0.9", value_name = "X,Y,Z")]
        eye: String,
        /// Draw the cross-section by the plane y = Y (exact decimal) instead of the 3D view.
        #[arg(long, value_name = "Y")]
        section: Option<String>,
        /// Leave out fixed and prescribed bodies (plates, walls).
        #[arg(long)]
        free_only: bool,
        /// Picture width in pixels.
        #[arg(long, default_value_t = 1600)]
        width: u32,
        /// Output PNG.
        #[arg(short, long)]
        output: PathBuf,
    },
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
    #[command(allow_negative_numbers = true, after_long_help = EXIT_STATUS)]
    Oedometer {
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
        /// Stop as if interrupted after this many steps in this process (tests resumption).
        #[arg(long, hide = true)]
        stop_after: Option<u64>,
        /// No progress output (neither the bar on a terminal nor the progress lines in a log)
        #[arg(long)]
        quiet: bool,
        /// Output directory.
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Audit another engine: recompute every pair of a state (polyoracle-state/1) exactly and
    /// report the engine's errors (report.md, report.json, histograms.png, contacts.csv and the
    /// worst contacts as case files in worst/).
    ///
    /// Exit status 0: within the thresholds; 1: a threshold exceeded (the report is written and
    /// the exceeded checks are printed); 2: bad input (one line naming the body or contact and
    /// the field; nothing written).
    #[command(allow_negative_numbers = true, after_long_help = EXIT_STATUS)]
    Audit {
        /// State file (golden/README.md, "Engine states").
        state: PathBuf,
        /// Thresholds file (polyoracle-audit-thresholds/1); strict defaults without it.
        #[arg(long, value_name = "FILE")]
        thresholds: Option<PathBuf>,
        /// Report directory (created; files in it are replaced atomically).
        #[arg(short, long)]
        output_dir: PathBuf,
        /// Also break the errors down by this key of the contacts' `flags` (e.g. `new`).
        #[arg(long, value_name = "FLAG")]
        by: Option<String>,
        /// MPFR precision in bits of our normals and the irrational error measures.
        #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(64..=65536))]
        precision: u32,
        /// No progress output (neither the bar on a terminal nor the progress lines in a log)
        #[arg(long)]
        quiet: bool,
    },
    /// Write the state of our own engine at a checkpoint as polyoracle-state/1: the bodies at
    /// that step and the contacts our engine computes from them (for `polyoracle audit`).
    #[command(allow_negative_numbers = true, after_long_help = EXIT_STATUS)]
    StateAt {
        /// A checkpoint (checkpoint.json or final.json of a run).
        checkpoint: PathBuf,
        /// Output state file (written atomically).
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Golden contact cases from a state (polyoracle-state/1, e.g. from `state-at`): every
    /// candidate pair recomputed exactly, and the overlaps with the smallest volumes, the most
    /// faces, the most ill-conditioned normals and those of pieces of crushed grains written as
    /// `contact` cases (polyoracle-cases/1) with their exact world shapes, for `polyoracle golden`,
    /// CGAL and other engines (golden/README.md, "Golden contacts from a state").
    #[command(allow_negative_numbers = true, after_long_help = EXIT_STATUS)]
    ContactCases {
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
    },
    /// Check the certified lazy contact against the exact path on a seeded stream of pairs
    /// (random, bisected to 1 ulp from a change of contact, touching and coplanar cubes, scaled
    /// by 2^+-990): every classification and every f64 bit must agree. Exit status 1 on any
    /// disagreement.
    #[command(allow_negative_numbers = true, after_long_help = EXIT_STATUS)]
    CertifyCheck {
        /// Number of pairs.
        #[arg(long, default_value_t = 100_000)]
        pairs: u64,
        /// Seed of the stream.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// No progress output (neither the bar on a terminal nor the progress lines in a log)
        #[arg(long)]
        quiet: bool,
    },
    /// Evaluate the embedded example cases and print a summary (a first look at the golden
    /// data: docs/golden-data.md).
    #[command(allow_negative_numbers = true, after_long_help = EXIT_STATUS)]
    Demo {
        /// Also write the full results here.
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
}

const DEMO_CASES: &str = include_str!("../golden/cases/demo.json");

fn read_cases(path: &Path) -> Result<Vec<Case>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    parse_cases(&text).map_err(|e| format!("{}: {e}", path.display()))
}

fn eval_text(path: &Path, cases: &[Case], prec: Precision) -> Result<String, (u8, String)> {
    let results = evaluate_all(cases, prec).map_err(|e| (2, format!("{}: {e}", path.display())))?;
    Ok(results_text(&results))
}

/// A checkpoint (`checkpoint_only`), or a scene file or a checkpoint, read; errors exit 2 naming
/// the file.
fn read_scene_file(
    path: &Path,
    checkpoint_only: bool,
) -> Result<polyoracle::dem::file::SceneFile, (u8, String)> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| (2, format!("{}: cannot read: {e}", path.display())))?;
    let doc: serde_json::Value =
        parse_json(&text).map_err(|e| (2, format!("{}: not JSON: {e}", path.display())))?;
    if checkpoint_only || doc["format"] == "polyoracle-checkpoint/1" {
        restore_checkpoint(&doc)
    } else {
        parse_scene(&doc)
    }
    .map_err(|e| (2, format!("{}: {e}", path.display())))
}

#[allow(clippy::too_many_arguments)]
fn oedometer(
    preset: &str,
    config: Option<&Path>,
    f0: Option<&str>,
    prepare_only: bool,
    jobs: Option<u32>,
    print_config: bool,
    stop_after: Option<u64>,
    quiet: bool,
    output: &Path,
) -> Result<ExitCode, (u8, String)> {
    use polyoracle::scenario::config::resolve;
    use polyoracle::scenario::oedometer::{OedometerError, Options, report, run};
    let over = match config {
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| (2, format!("{}: cannot read: {e}", p.display())))?;
            let v: serde_json::Value =
                parse_json(&text).map_err(|e| (2, format!("{}: not JSON: {e}", p.display())))?;
            Some((p.display().to_string(), v))
        }
        None => None,
    };
    let f0: Option<Vec<f64>> = f0
        .map(|s| {
            s.split(',')
                .map(|x| {
                    x.trim()
                        .parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite() && *v > 0.0)
                        .map(|v| v * 1e6)
                        .ok_or((2, format!("--f0: {x:?} is not a positive number of MPa")))
                })
                .collect::<Result<_, _>>()
        })
        .transpose()?;
    let (doc, cfg) = resolve(
        preset,
        over.as_ref().map(|(n, v)| (n.as_str(), v)),
        f0.as_deref(),
    )
    .map_err(|e| (2, e.to_string()))?;
    if print_config {
        std::fs::create_dir_all(output).map_err(|e| (1, format!("{}: {e}", output.display())))?;
        let p = output.join("config.json");
        let text = serde_json::to_string_pretty(&doc).expect("JSON") + "\n";
        write_atomically(&p, &text).map_err(|e| (1, format!("{}: {e}", p.display())))?;
        say!("configuration written to {}", p.display());
        return Ok(ExitCode::SUCCESS);
    }
    polyoracle::fs::set_interrupt_note(format!(
        "finished stages and the running stage's last checkpoint are kept in {}; run the same command again to continue",
        output.display()
    ));
    let bar = progress_bar(
        1,
        "step",
        quiet,
        "{elapsed_precise} {prefix} [{bar:30}] {pos}/{len} {msg}",
    )?;
    let mut stage = String::new();
    let started = Instant::now();
    let jobs = jobs.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |j| j as usize,
    );
    let opts = Options {
        prepare_only,
        stop_after,
        jobs,
    };
    let result = run(&doc, &cfg, output, &opts, &mut |p| {
        if p.stage != stage {
            stage = p.stage.clone();
            bar.set_prefix(format!("oedometer {}", p.stage));
        }
        bar.set_length(p.max_steps.max(1));
        bar.set_message(format!("{}, t = {:.4} s", p.phase, p.time));
        bar.set_position(p.step);
    });
    bar.finish_and_clear();
    let summary = match result {
        Ok(s) => s,
        Err(OedometerError::Interrupted(n)) => {
            say!("stopped after {n} steps as asked; run the same command again to resume");
            return Ok(ExitCode::from(3));
        }
        Err(e @ OedometerError::Input(_)) => return Err((2, e.to_string())),
        Err(e @ OedometerError::NonFinite(_)) => return Err((4, e.to_string())),
        Err(e) => return Err((1, e.to_string())),
    };
    if prepare_only {
        say!(
            "preparation done in {:.1} s: {}",
            started.elapsed().as_secs_f64(),
            output.join("prep").display()
        );
        return Ok(ExitCode::SUCCESS);
    }
    report(&cfg, output).map_err(|e| (1, e.to_string()))?;
    say!(
        "oedometer {}: {} grains, {} variant(s) in {:.1} s; report in {}",
        cfg.name,
        summary["sample"]["grains"],
        cfg.f0.len(),
        started.elapsed().as_secs_f64(),
        output.display()
    );
    Ok(ExitCode::SUCCESS)
}

fn picture(
    files: &[PathBuf],
    titles: Option<String>,
    eye: &str,
    section: Option<String>,
    free_only: bool,
    width: u32,
    output: &Path,
) -> Result<(), (u8, String)> {
    use polyoracle::dem::body::Motion;
    use polyoracle::report::render::{Drawn, Panel, section_png, view_png};
    let titles: Vec<String> = match titles {
        Some(t) => t.split(',').map(str::to_string).collect(),
        None => files.iter().map(|f| f.display().to_string()).collect(),
    };
    if titles.len() != files.len() {
        return Err((
            2,
            format!(
                "--titles: {} titles for {} files",
                titles.len(),
                files.len()
            ),
        ));
    }
    let eye: Vec<f64> = eye
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| (2, format!("--eye: {e}")))?;
    let eye: [f64; 3] = eye
        .try_into()
        .ok()
        .filter(|e: &[f64; 3]| e.iter().all(|x| x.is_finite()) && e.iter().any(|x| *x != 0.0))
        .ok_or((
            2,
            "--eye: expected three finite numbers, not all zero".to_string(),
        ))?;
    let scenes = files
        .iter()
        .map(|f| read_scene_file(f, false).map(|f| f.scene))
        .collect::<Result<Vec<_>, _>>()?;
    let shapes: Vec<Vec<_>> = scenes
        .iter()
        .map(|s| {
            s.bodies
                .iter()
                .enumerate()
                .filter(|(_, b)| b.active && !(free_only && b.motion != Motion::Free))
                .map(|(i, b)| (i, b.motion != Motion::Free, b.world_shape()))
                .collect()
        })
        .collect();
    let panels: Vec<Panel> = shapes
        .iter()
        .zip(titles)
        .map(|(s, title)| Panel {
            title,
            bodies: s
                .iter()
                .map(|(i, pale, shape)| Drawn {
                    shape,
                    colour: *i,
                    pale: *pale,
                })
                .collect(),
        })
        .collect();
    match section {
        Some(y) => {
            let y = parse_decimal_exact(&y).map_err(|e| (2, format!("--section: {e}")))?;
            png_atomically(output, |p| section_png(p, &panels, &y, width))
        }
        None => png_atomically(output, |p| view_png(p, &panels, eye, width)),
    }
    .map_err(|e| (1, e))?;
    eprintln!("picture written to {}", output.display());
    Ok(())
}

fn run(cli: Cli) -> Result<ExitCode, (u8, String)> {
    match cli.command {
        Command::Eval {
            cases: path,
            output,
            precision,
            time_repeats,
        } => {
            let cases = read_cases(&path).map_err(|e| (2, e))?;
            let prec = Precision(precision);
            if let Some(n) = time_repeats {
                eval_text(&path, &cases, prec)?; // input errors first, as without timing
                let n = n.max(1);
                for c in &cases {
                    let t = Instant::now();
                    for _ in 0..n {
                        let _ = std::hint::black_box(evaluate(c, prec));
                    }
                    say!("{}\t{:.9}", c.id, t.elapsed().as_secs_f64() / n as f64);
                }
                return Ok(ExitCode::SUCCESS);
            }
            let text = eval_text(&path, &cases, prec)?;
            match output {
                Some(path) => write_atomically(&path, &text)
                    .map_err(|e| (1, format!("{}: {e}", path.display())))?,
                None => emit(&text)?,
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Golden { dir, check } => {
            let cases_dir = dir.join("cases");
            let exact_dir = dir.join("exact");
            let mut names: Vec<PathBuf> = std::fs::read_dir(&cases_dir)
                .map_err(|e| (2, format!("{}: {e}", cases_dir.display())))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "json"))
                .collect();
            names.sort();
            // Read, check and evaluate every input before writing anything.
            let mut evaluated = Vec::new();
            for p in &names {
                let cases = read_cases(p).map_err(|e| (2, e))?;
                let text = eval_text(p, &cases, Precision::default())?;
                evaluated.push((p.clone(), cases.len(), text));
            }
            if !check {
                std::fs::create_dir_all(&exact_dir)
                    .map_err(|e| (1, format!("{}: {e}", exact_dir.display())))?;
            }
            let mut changed = 0;
            for (p, n_cases, text) in evaluated {
                let out = exact_dir.join(p.file_name().unwrap());
                let old = std::fs::read_to_string(&out).ok();
                let state = match &old {
                    None => "new",
                    Some(o) if *o == text => "unchanged",
                    Some(_) => "changed",
                };
                if state != "unchanged" {
                    changed += 1;
                    if !check {
                        write_atomically(&out, &text)
                            .map_err(|e| (1, format!("{}: {e}", out.display())))?;
                    }
                }
                say!("{state:>9}  {}  ({n_cases} cases)", out.display());
            }
            if check && changed > 0 {
                eprintln!("{changed} golden result file(s) differ from what the code produces");
                return Ok(ExitCode::from(1));
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::TimeContacts {
            cases: path,
            repeats,
        } => {
            let cases = read_cases(&path).map_err(|e| (2, e))?;
            let prec = Precision::default();
            for c in &cases {
                let Op::Contact { a, b, hint, .. } = &c.op else {
                    continue;
                };
                let hull = |v: &[[rug::Rational; 3]]| {
                    ConvexPolyhedron::from_points(
                        &v.iter().map(Point::from_rationals).collect::<Vec<_>>(),
                    )
                };
                let (Ok(a), Ok(b)) = (hull(a), hull(b)) else {
                    continue;
                };
                let first = contact(&a, &b, hint.clone(), prec)
                    .map_err(|e| (2, format!("{}: case {}: {e}", path.display(), c.id)))?;
                let status = match first.outcome {
                    ContactOutcome::Separated(_) => "separated",
                    ContactOutcome::Touching { .. } => "touching",
                    ContactOutcome::Overlap(_) => "overlap",
                };
                let n = repeats.max(1);
                let t = Instant::now();
                for _ in 0..n {
                    let _ = std::hint::black_box(contact(&a, &b, hint.clone(), prec));
                }
                let full = t.elapsed().as_secs_f64() / n as f64;
                // The part CGAL's timings cover: the intersection and its exact volume and centroid.
                let t = Instant::now();
                for _ in 0..n {
                    if let Intersection::Solid(p) = a.intersection(&b) {
                        std::hint::black_box(p.volume_centroid());
                    }
                }
                let part = t.elapsed().as_secs_f64() / n as f64;
                // The engine's path: world enclosures at the pose (here the identity), the
                // certified lazy contact, and the exact contact when it cannot decide.
                let (la, lb) = (LocalEnclosure::of(&a), LocalEnclosure::of(&b));
                let (q, t0) = ([1.0, 0.0, 0.0, 0.0], [0.0; 3]);
                let certified_once = || {
                    let (wa, wb) = (
                        WorldEnclosure::new(&la, q, t0).expect("identity pose"),
                        WorldEnclosure::new(&lb, q, t0).expect("identity pose"),
                    );
                    let pose = |shape, local, world| Posed {
                        shape,
                        local,
                        world,
                        q,
                        t: t0,
                    };
                    let (lazy, _) = lazy_contact(&pose(&a, &la, &wa), &pose(&b, &lb, &wb), 1e9);
                    if matches!(lazy, Lazy::Undecided(_)) {
                        let _ = std::hint::black_box(contact(&a, &b, hint.clone(), prec));
                    }
                    lazy
                };
                let decided = !matches!(certified_once(), Lazy::Undecided(_));
                let t = Instant::now();
                for _ in 0..n {
                    std::hint::black_box(certified_once());
                }
                let certified = t.elapsed().as_secs_f64() / n as f64;
                // The uncertified plain-f64 baseline of the same contact.
                let (pa, pb) = (PlainShape::of(&a), PlainShape::of(&b));
                let t = Instant::now();
                for _ in 0..n {
                    std::hint::black_box(plain_contact(&pa, &pb));
                }
                let plain = t.elapsed().as_secs_f64() / n as f64;
                let how = if decided { "certified" } else { "exact" };
                say!(
                    "{}\t{status}\t{}\t{}\t{full:.9}\t{part:.9}\t{certified:.9}\t{plain:.9}\t{how}",
                    c.id,
                    a.faces().len(),
                    b.faces().len()
                );
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Grains {
            count,
            seed,
            grading,
            aspect,
            l_min,
            max_rejections,
            output,
            stats,
            stats_dir,
            precision,
            quiet,
            voronoi_cases,
        } => {
            let params =
                grain_params(&grading, &aspect, &l_min, max_rejections).map_err(|e| (2, e))?;
            let spec = LibrarySpec {
                count,
                seed,
                params,
            };
            let bar = progress_bar(
                count,
                "grains",
                quiet,
                "{elapsed_precise} [{bar:40}] {pos}/{len} grains {msg}",
            )?;
            let started = Instant::now();
            let mut collected = Vec::new();
            write_library(&output, &spec, Precision(precision), |_, g| {
                if stats {
                    collected.push(GrainStat::of(&g.polyhedron));
                }
                bar.inc(1);
            })
            .map_err(|e| {
                let code = if matches!(e, LibraryError::Params(_)) {
                    2
                } else {
                    1
                };
                (code, e.to_string())
            })?;
            bar.finish_and_clear();
            let secs = started.elapsed().as_secs_f64();
            if let Some(path) = voronoi_cases {
                let text = voronoi_case_file(&spec);
                write_atomically(&path, &text)
                    .map_err(|e| (1, format!("{}: {e}", path.display())))?;
            }
            say!(
                "{count} grains written to {} in {secs:.1} s ({:.1} grains/s)",
                output.display(),
                count as f64 / secs.max(1e-9)
            );
            if stats {
                let dir = stats_dir.unwrap_or_else(|| output.with_extension("stats"));
                let set = GrainSet {
                    label: format!("polyoracle (seed {seed})"),
                    stats: collected,
                };
                write_stats(&dir, &[set])?;
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Place {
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
        } => {
            let positive = |x: f64, what: &str| {
                if x.is_finite() && x > 0.0 {
                    Ok(())
                } else {
                    Err((2, format!("{what}: must be a positive number, got {x}")))
                }
            };
            positive(diameter, "--diameter")?;
            positive(height, "--height")?;
            if !(floor.is_finite() && floor >= 0.0) {
                return Err((
                    2,
                    format!("--floor: must be >= 0 (the floor's top is z = 0), got {floor}"),
                ));
            }
            if count == 0 {
                return Err((2, "--count: must be positive".into()));
            }
            if !(3..=MAX_STAVES).contains(&staves) {
                return Err((
                    2,
                    format!("--staves: must be in [3, {MAX_STAVES}], got {staves}"),
                ));
            }
            if max_tries == 0 {
                return Err((2, "--max-tries: must be positive".into()));
            }
            let grains = read_grains(&library).map_err(|e| (2, format!("--library: {e}")))?;
            if count > grains.len() {
                return Err((
                    2,
                    format!(
                        "--count: {count} exceeds the {} grains of {}",
                        grains.len(),
                        library.display()
                    ),
                ));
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
            write_atomically(&output, &text)
                .map_err(|e| (1, format!("{}: {e}", output.display())))?;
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
            Ok(ExitCode::SUCCESS)
        }
        Command::GrainStats {
            files,
            labels,
            output_dir,
        } => {
            let labels = labels_for(&files, labels)?;
            let mut sets = Vec::new();
            for (f, label) in files.iter().zip(labels) {
                let grains = read_grains(f).map_err(|e| (2, e))?;
                let stats = grains.iter().map(GrainStat::of).collect();
                sets.push(GrainSet { label, stats });
            }
            write_stats(&output_dir, &sets)?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Run {
            scene,
            output_dir,
            resume,
            overwrite,
            quiet,
            stop_after,
        } => {
            let text = std::fs::read_to_string(&scene)
                .map_err(|e| (2, format!("{}: cannot read: {e}", scene.display())))?;
            let doc: serde_json::Value = parse_json(&text)
                .map_err(|e| (2, format!("{}: not JSON: {e}", scene.display())))?;
            let file = parse_scene(&doc).map_err(|e| (2, format!("{}: {e}", scene.display())))?;
            if resume {
                let ck = output_dir.join("checkpoint.json");
                let text = std::fs::read_to_string(&ck).map_err(|e| {
                    (
                        2,
                        format!("{}: no checkpoint to resume from: {e}", ck.display()),
                    )
                })?;
                let c = parse_json(&text)
                    .map_err(|e| (2, format!("{}: truncated or not JSON: {e}", ck.display())))?;
                if c["scene"] != doc {
                    return Err((
                        2,
                        format!(
                            "{}: a checkpoint of another scene than {} (field scene)",
                            ck.display(),
                            scene.display()
                        ),
                    ));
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
            })
            .map_err(|e| match e {
                RunError::Input(m) => (2, m),
                RunError::NonFinite(m) => (4, m),
                other => (1, other.to_string()),
            })?;
            bar.finish_and_clear();
            let fc = &end.filter_counts;
            let certified = fc.hint + fc.separation + fc.overlap[0] + fc.overlap[1];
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
                return Ok(ExitCode::from(3));
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Oedometer {
            preset,
            config,
            f0,
            prepare_only,
            jobs,
            print_config,
            stop_after,
            quiet,
            output,
        } => oedometer(
            &preset,
            config.as_deref(),
            f0.as_deref(),
            prepare_only,
            jobs,
            print_config,
            stop_after,
            quiet,
            &output,
        ),
        Command::Picture {
            files,
            titles,
            eye,
            section,
            free_only,
            width,
            output,
        } => {
            picture(&files, titles, &eye, section, free_only, width, &output)?;
            Ok(ExitCode::SUCCESS)
        }
        Command::SceneAt {
            checkpoint,
            steps,
            output,
        } => {
            let file = read_scene_file(&checkpoint, true)?;
            let scene = scene_at(&file, &file.scene, steps);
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
            write_atomically(&output, &text)
                .map_err(|e| (1, format!("{}: {e}", output.display())))?;
            say!(
                "scene {} written to {}",
                scene["name"].as_str().unwrap_or(""),
                output.display()
            );
            Ok(ExitCode::SUCCESS)
        }
        Command::Plot {
            files,
            x,
            y,
            filters,
            labels,
            title,
            output,
        } => {
            let filters: Vec<(String, String)> = filters
                .iter()
                .map(|f| {
                    f.split_once('=')
                        .map(|(a, b)| (a.to_string(), b.to_string()))
                        .ok_or_else(|| (2, format!("--where: expected COLUMN=VALUE, got {f:?}")))
                })
                .collect::<Result<_, _>>()?;
            let labels = labels_for(&files, labels)?;
            let mut series = Vec::new();
            for (f, label) in files.iter().zip(labels) {
                series.push((label, csv_series(f, &x, &y, &filters).map_err(|e| (2, e))?));
            }
            let title = title.unwrap_or_else(|| y.clone());
            png_atomically(&output, |p| line_chart(p, &title, &x, &y, &series))
                .map_err(|e| (1, e))?;
            say!("plot written to {}", output.display());
            Ok(ExitCode::SUCCESS)
        }
        Command::Audit {
            state,
            thresholds,
            output_dir,
            by,
            precision,
            quiet,
        } => audit_command(
            &state,
            thresholds.as_deref(),
            &output_dir,
            by,
            precision,
            quiet,
        ),
        Command::StateAt { checkpoint, output } => {
            let file = read_scene_file(&checkpoint, true)?;
            let text = engine_state_text(&file.scene)
                .map_err(|e| (1, format!("{}: {e}", checkpoint.display())))?;
            write_atomically(&output, &text)
                .map_err(|e| (1, format!("{}: {e}", output.display())))?;
            say!(
                "state of {} at step {} written to {}",
                file.name,
                file.scene.step,
                output.display()
            );
            Ok(ExitCode::SUCCESS)
        }
        Command::ContactCases {
            state,
            output,
            smallest,
            most_faces,
            ill_conditioned,
            pieces,
            prefix,
            precision,
            quiet,
        } => {
            let selection = polyoracle::audit::cases::Selection {
                smallest,
                most_faces,
                ill_conditioned,
                pieces,
            };
            contact_cases_command(&state, &output, &selection, &prefix, precision, quiet)
        }
        Command::CertifyCheck { pairs, seed, quiet } => {
            let bar = progress_bar(
                pairs,
                "pairs",
                quiet,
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
                Ok(ExitCode::SUCCESS)
            } else {
                for m in c.mismatches.iter().take(20) {
                    say!("disagreement: {m}");
                }
                Err((1, format!("{} disagreements", c.mismatches.len())))
            }
        }
        Command::Demo { output } => {
            let cases =
                parse_cases(DEMO_CASES).map_err(|e| (1, format!("embedded demo cases: {e}")))?;
            let prec = Precision::default();
            let results =
                evaluate_all(&cases, prec).map_err(|e| (1, format!("embedded demo cases: {e}")))?;
            say!(
                "{:<28} {:<11} {:<10} {:<10} {:>3} {:>3}  volume: exact = f64 (correctly rounded)",
                "case",
                "op",
                "status",
                "piece",
                "V",
                "F"
            );
            for r in &results {
                let head = format!(
                    "{:<28} {:<11} {:<10}",
                    r["id"].as_str().unwrap_or(""),
                    r["op"].as_str().unwrap_or(""),
                    r["status"].as_str().unwrap_or("")
                );
                let pieces: Vec<(&str, &serde_json::Value)> = ["polyhedron", "below", "above"]
                    .into_iter()
                    .filter_map(|k| r.get(k).map(|b| (k, b)))
                    .collect();
                if pieces.is_empty() {
                    say!("{head}");
                }
                for (key, b) in pieces {
                    if b.is_null() {
                        say!("{head} {key:<10} {:>3} {:>3}  (empty)", "-", "-");
                        continue;
                    }
                    say!(
                        "{head} {key:<10} {:>3} {:>3}  {} = {}",
                        b["vertices"].as_array().map_or(0, |v| v.len()),
                        b["faces"].as_array().map_or(0, |v| v.len()),
                        b["volume"]["exact"].as_str().unwrap_or(""),
                        b["volume"]["f64"]
                    );
                }
            }
            if let Some(path) = output {
                write_atomically(&path, &results_text(&results))
                    .map_err(|e| (1, format!("{}: {e}", path.display())))?;
                say!("results written to {}", path.display());
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// `polyoracle audit`: read (exit 2 on bad input, nothing written), audit, report; exit 1 when
/// a threshold is exceeded.
fn contact_cases_command(
    state_path: &Path,
    output: &Path,
    selection: &polyoracle::audit::cases::Selection,
    prefix: &str,
    precision: u32,
    quiet: bool,
) -> Result<ExitCode, (u8, String)> {
    use polyoracle::audit::cases::{CATEGORIES, contact_cases};
    let state = read_state(state_path, &mut |_| {})
        .map_err(|e| (2, format!("{}: {e}", state_path.display())))?;
    let bar = progress_bar(
        0,
        "pairs",
        quiet,
        "{elapsed_precise} [{bar:40}] {pos}/{len} pairs {msg}",
    )?;
    let source = state_path.file_name().map_or_else(
        || state_path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let result = contact_cases(
        &state,
        &source,
        prefix,
        selection,
        Precision(precision),
        &mut |done, total| {
            if done == 1 {
                bar.set_length(total);
            }
            bar.set_position(done);
        },
    );
    bar.finish_and_clear();
    let (text, counts) = result.map_err(|e| (1, e.to_string()))?;
    write_atomically(output, &text).map_err(|e| (1, format!("{}: {e}", output.display())))?;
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
    Ok(ExitCode::SUCCESS)
}

fn audit_command(
    state_path: &Path,
    thresholds: Option<&Path>,
    dir: &Path,
    by: Option<String>,
    precision: u32,
    quiet: bool,
) -> Result<ExitCode, (u8, String)> {
    let t = match thresholds {
        None => Thresholds::default(),
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| (2, format!("{}: cannot read: {e}", p.display())))?;
            parse_thresholds(&text, &format!("thresholds {}", p.display()))
                .map_err(|e| (2, e.to_string()))?
        }
    };
    let reading = if quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new_spinner()
    };
    reading.set_style(
        ProgressStyle::with_template("{elapsed_precise} reading: {pos} contacts ({per_sec})")
            .map_err(|e| (1, e.to_string()))?,
    );
    let started = Instant::now();
    let state = read_state(state_path, &mut |n| {
        if n % 1024 == 0 {
            reading.set_position(n as u64);
        }
    })
    .map_err(|e| (2, format!("{}: {e}", state_path.display())))?;
    reading.finish_and_clear();
    let read_secs = started.elapsed().as_secs_f64();
    std::fs::create_dir_all(dir).map_err(|e| (1, format!("{}: {e}", dir.display())))?;
    let csv_path = dir.join("contacts.csv");
    let (tmp, file) = TempFile::create(&csv_path, None)
        .map_err(|e| (1, format!("{}: {e}", csv_path.display())))?;
    let mut csv = std::io::BufWriter::new(file);
    let bar = progress_bar(
        0,
        "pairs",
        quiet,
        "{elapsed_precise} [{bar:40}] {pos}/{len} pairs {msg}",
    )?;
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
        &mut |done, total| {
            if done == 1 {
                bar.set_length(total);
            }
            bar.set_position(done);
        },
    );
    bar.finish_and_clear();
    let at = |e: std::io::Error| format!("{}: {e}", csv_path.display());
    let summary = result.map_err(|e| e.to_string()).and_then(|s| {
        let f = csv.into_inner().map_err(|e| at(e.into_error()))?;
        f.sync_all().map_err(at)?;
        drop(f);
        tmp.commit().map_err(at)?;
        Ok(s)
    });
    let summary = summary.map_err(|e| (1, e))?;
    let audit_secs = audit_started.elapsed().as_secs_f64();
    let name = state_path.display().to_string();
    write_report(dir, &name, &state, &t, &summary, by.as_deref(), precision).map_err(|e| (1, e))?;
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
        return Ok(ExitCode::SUCCESS);
    }
    say!("verdict: fail");
    for (check, limit, observed, n) in exceeded {
        eprintln!(
            "polyoracle: threshold exceeded: {}",
            exceeded_text(check, limit, observed, n).replace('`', "")
        );
    }
    Ok(ExitCode::from(1))
}

/// One label per file: `--labels a,b,...` or the file names.
fn labels_for(files: &[PathBuf], labels: Option<String>) -> Result<Vec<String>, (u8, String)> {
    let labels: Vec<String> = match labels {
        Some(l) => l.split(',').map(str::to_string).collect(),
        None => files
            .iter()
            .map(|f| f.file_name().unwrap_or_default().to_string_lossy().into())
            .collect(),
    };
    if labels.len() != files.len() {
        return Err((
            2,
            format!(
                "--labels: {} labels for {} files",
                labels.len(),
                files.len()
            ),
        ));
    }
    Ok(labels)
}

/// Progress on standard error (`polyoracle::progress`: a bar on a terminal, a plain line every
/// `POLYORACLE_PROGRESS_SECONDS` in a log; nothing with `quiet`). `{msg}` in the bar's template
/// receives the message, the recent rate of `unit` per second and the ETA.
fn progress_bar(
    len: u64,
    unit: &str,
    quiet: bool,
    template: &str,
) -> Result<Progress, (u8, String)> {
    Progress::new(len, unit, quiet, template).map_err(|e| (1, e))
}

/// Grain parameters from the `grains` arguments (lengths: grading in mm, written in m).
fn grain_params(
    grading: &str,
    aspect: &str,
    l_min: &str,
    max_rejections: u32,
) -> Result<GrainParams, String> {
    let num = |s: &str, what: &str| parse_decimal_exact(s).map_err(|e| format!("{what}: {e}"));
    let mut p = GrainParams {
        l_min: num(l_min, "--l-min")?,
        max_rejections,
        ..GrainParams::default()
    };
    if p.l_min <= 0 {
        return Err("--l-min: must be positive".into());
    }
    let a: Vec<&str> = aspect.split(':').collect();
    if a.len() != 3 {
        return Err(format!("--aspect: expected X:Y:Z, got {aspect:?}"));
    }
    for (scale, text) in p.scale.iter_mut().zip(&a) {
        *scale = num(text, "--aspect")?;
        if *scale <= 0 {
            return Err(format!("--aspect: factor {text} must be positive"));
        }
    }
    if grading != "none" {
        let (lo, hi) = grading
            .split_once(':')
            .ok_or_else(|| format!("--grading: expected LO:HI in mm or none, got {grading:?}"))?;
        let mm = Rational::from((1, 1000));
        let (lo, hi) = (num(lo, "--grading")? * &mm, num(hi, "--grading")? * &mm);
        if !(lo > 0 && lo <= hi) {
            return Err("--grading: must be LO:HI with 0 < LO <= HI".into());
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
        return Err(format!("{option}: {k} {why}"));
    }
    Ok(p)
}

/// The `voronoi_cell` cases of a library's grains (exact nuclei as "p/q" strings).
fn voronoi_case_file(spec: &LibrarySpec) -> String {
    use polyoracle::exact::num::rational_string;
    let mut lines = Vec::new();
    for i in 0..spec.count {
        let s = grain_seed(spec.seed, i);
        let nuclei: Vec<Vec<String>> = nuclei(s, &spec.params)
            .iter()
            .map(|c| c.iter().map(rational_string).collect())
            .collect();
        let case = serde_json::json!({"id": format!("grain-{i}-voronoi"), "op": "voronoi_cell",
            "nuclei": nuclei, "index": 0, "box": [[0, 0, 0], [5, 5, 5]]});
        lines.push(case.to_string());
    }
    format!(
        "{{\"format\": \"polyoracle-cases/1\", \"cases\": [\n{}\n]}}\n",
        lines.join(",\n")
    )
}

/// Prints the statistics table and writes stats.md, stats.json and histograms.png into `dir`.
fn write_stats(dir: &Path, sets: &[GrainSet]) -> Result<(), (u8, String)> {
    let io = |e: std::io::Error| (1, format!("{}: {e}", dir.display()));
    std::fs::create_dir_all(dir).map_err(io)?;
    let table = markdown(sets);
    say!("{table}");
    let md = format!(
        "# Grain statistics\n\nDefinitions: src/report/grain_stats.rs (lengths in mm, volumes in \
         cm^3).\n\n{table}\n![histograms](histograms.png)\n"
    );
    write_atomically(&dir.join("stats.md"), &md).map_err(io)?;
    let json = serde_json::to_string_pretty(&stats_json(sets)).map_err(|e| (1, e.to_string()))?;
    write_atomically(&dir.join("stats.json"), &(json + "\n")).map_err(io)?;
    let png = dir.join("histograms.png");
    png_atomically(&png, |p| grain_histograms(p, "Grain statistics", sets)).map_err(|e| (1, e))?;
    say!("statistics written to {}", dir.display());
    Ok(())
}

/// The longest error line printed, in characters (a message quoting hostile input is cut).
const MAX_ERROR_CHARS: usize = 2000;

/// `msg` as one printable line: control characters escaped (`\n`, `\u{1b}`), cut to
/// [`MAX_ERROR_CHARS`] with a note of how much was left out.
fn one_line(msg: &str) -> String {
    let mut out = String::new();
    for (n, (i, c)) in msg.char_indices().enumerate() {
        if n >= MAX_ERROR_CHARS {
            out.push_str(&format!("... ({} more bytes)", msg.len() - i));
            break;
        }
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Err(e) = polyoracle::fs::install_interrupt_handler() {
        eprintln!("polyoracle: {e}");
        return ExitCode::from(1);
    }
    match run(cli) {
        Ok(code) => code,
        Err((code, msg)) => {
            eprintln!("polyoracle: {}", one_line(&msg));
            ExitCode::from(code)
        }
    }
}
