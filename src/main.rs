//! The `polyoracle` command line: `eval`, `golden`, `demo`.

use clap::{Parser, Subcommand};
use polyoracle::exact::{Point, Precision};
use polyoracle::io::{
    Case, Op, evaluate, evaluate_all, parse_cases, results_text, write_atomically,
};
use polyoracle::{ContactOutcome, ConvexPolyhedron, Intersection, contact};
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

/// Exact-geometry reference for polyhedral DEM (Eliáš 2014): evaluates case files exactly.
#[derive(Parser)]
#[command(name = "polyoracle", version, about, long_about = None)]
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
    Golden {
        /// The golden directory (holding cases/ and exact/).
        #[arg(long, default_value = "golden")]
        dir: PathBuf,
        /// Write nothing; exit 1 if any result file would change.
        #[arg(long)]
        check: bool,
    },
    /// Time the contact computation alone (hulls built beforehand, no I/O) for every `contact`
    /// case of a file: prints `ID<TAB>status<TAB>faces of A<TAB>faces of B<TAB>seconds per contact<TAB>seconds for
    /// the intersection with its exact volume and centroid only` (see scripts/bench_contact).
    TimeContacts {
        /// Case file with `contact` cases (other ops are skipped).
        cases: PathBuf,
        /// Repetitions per case.
        #[arg(long, default_value_t = 10)]
        repeats: u32,
    },
    /// Evaluate the embedded example cases and print a summary (the README's first command).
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
                say!(
                    "{}\t{status}\t{}\t{}\t{full:.9}\t{part:.9}",
                    c.id,
                    a.faces().len(),
                    b.faces().len()
                );
            }
            Ok(ExitCode::SUCCESS)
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

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => code,
        Err((code, msg)) => {
            eprintln!("polyoracle: {msg}");
            ExitCode::from(code)
        }
    }
}
