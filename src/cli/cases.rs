//! The commands on case files: `eval` (a case file's results), `golden` (every golden result
//! file regenerated or checked), `demo` (the embedded example cases) and `time-contacts` (the
//! contact computation alone, timed by its paths).

use super::failure::{Failure, OrFailure, Status};
use super::{emit, read_text};
use clap::Args;
use polyoracle::exact::{Point, Precision};
use polyoracle::fs::write_atomically;
use polyoracle::geometry::{Lazy, Posed, lazy_contact};
use polyoracle::geometry::{LocalEnclosure, WorldEnclosure};
use polyoracle::geometry::{PlainShape, plain_contact};
use polyoracle::io::{Case, Op, evaluate, evaluate_all, parse_cases, results_text};
use polyoracle::{ContactOutcome, ConvexPolyhedron, Intersection, contact};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Evaluate a case file (polyoracle-cases/1) and write its results (polyoracle-results/1).
///
/// Exit status 2 on bad input (one line naming the case and field); no output file is
/// written then. Geometrically degenerate but valid cases get their status in the results.
#[derive(Args)]
pub struct Eval {
    /// Case file (see golden/README.md).
    cases: PathBuf,
    /// Result file (written atomically); standard output when omitted.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// MPFR precision in bits for irrational outputs (principal axes, the shell curve's covariance,
    /// contact normals and normal forces).
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(53..=65536))]
    precision: u32,
    /// Instead of results, print `ID<TAB>mean seconds` per case over N evaluations.
    #[arg(long, value_name = "N")]
    time_repeats: Option<u32>,
}

impl Eval {
    pub fn run(self) -> Result<Status, Failure> {
        let cases = read_cases(&self.cases)?;
        let prec = Precision(self.precision);
        if let Some(n) = self.time_repeats {
            eval_text(&self.cases, &cases, prec)?; // input errors first, as without timing
            let n = n.max(1);
            for c in &cases {
                let seconds = mean_seconds(n, || {
                    let _ = std::hint::black_box(evaluate(c, prec));
                });
                say!("{}\t{seconds:.9}", c.id);
            }
            return Ok(Status::Done);
        }
        let text = eval_text(&self.cases, &cases, prec)?;
        match &self.output {
            Some(path) => write_atomically(path, &text).or_failed_at(path.display())?,
            None => emit(&text)?,
        }
        Ok(Status::Done)
    }
}

/// Regenerate golden/exact/*.json from golden/cases/*.json and say which files changed.
#[derive(Args)]
pub struct Golden {
    /// The golden directory (holding cases/ and exact/).
    #[arg(long, default_value = "golden")]
    dir: PathBuf,
    /// Write nothing; exit 1 if any result file would change.
    #[arg(long)]
    check: bool,
}

impl Golden {
    pub fn run(self) -> Result<Status, Failure> {
        let cases_dir = self.dir.join("cases");
        let exact_dir = self.dir.join("exact");
        let mut names: Vec<PathBuf> = std::fs::read_dir(&cases_dir)
            .or_input_at(cases_dir.display())?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "json"))
            .collect();
        names.sort();
        // Read, check and evaluate every input before writing anything.
        let mut evaluated = Vec::new();
        for p in &names {
            let cases = read_cases(p)?;
            let text = eval_text(p, &cases, Precision::default())?;
            evaluated.push((p.clone(), cases.len(), text));
        }
        if !self.check {
            std::fs::create_dir_all(&exact_dir).or_failed_at(exact_dir.display())?;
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
                if !self.check {
                    write_atomically(&out, &text).or_failed_at(out.display())?;
                }
            }
            say!("{state:>9}  {}  ({n_cases} cases)", out.display());
        }
        if self.check && changed > 0 {
            eprintln!("{changed} golden result file(s) differ from what the code produces");
            return Ok(Status::Failed);
        }
        Ok(Status::Done)
    }
}

/// Time the contact computation alone (hulls built beforehand, no I/O) for every `contact`
/// case of a file: prints `ID<TAB>status<TAB>faces of A<TAB>faces of B<TAB>seconds per exact
/// contact<TAB>seconds for the intersection with its exact volume and centroid only<TAB>seconds
/// for the engine's certified path (world enclosures, certified contact, the exact contact
/// when undecided)<TAB>seconds for the plain-f64 baseline<TAB>certified|exact` (see
/// scripts/bench_contact).
#[derive(Args)]
pub struct TimeContacts {
    /// Case file with `contact` cases (other ops are skipped).
    cases: PathBuf,
    /// Repetitions per case.
    #[arg(long, default_value_t = 10)]
    repeats: u32,
}

impl TimeContacts {
    pub fn run(self) -> Result<Status, Failure> {
        let cases = read_cases(&self.cases)?;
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
            let first = contact(&a, &b, hint.clone(), prec).or_input_at(format_args!(
                "{}: case {}",
                self.cases.display(),
                c.id
            ))?;
            let status = match first.outcome {
                ContactOutcome::Separated(_) => "separated",
                ContactOutcome::Touching { .. } => "touching",
                ContactOutcome::Overlap(_) => "overlap",
            };
            let n = self.repeats.max(1);
            let full = mean_seconds(n, || {
                let _ = std::hint::black_box(contact(&a, &b, hint.clone(), prec));
            });
            // The part CGAL's timings cover: the intersection and its exact volume and centroid.
            let part = mean_seconds(n, || {
                if let Intersection::Solid(p) = a.intersection(&b) {
                    std::hint::black_box(p.volume_centroid());
                }
            });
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
            let certified = mean_seconds(n, || {
                std::hint::black_box(certified_once());
            });
            // The uncertified plain-f64 baseline of the same contact.
            let (pa, pb) = (PlainShape::of(&a), PlainShape::of(&b));
            let plain = mean_seconds(n, || {
                std::hint::black_box(plain_contact(&pa, &pb));
            });
            let how = if decided { "certified" } else { "exact" };
            say!(
                "{}\t{status}\t{}\t{}\t{full:.9}\t{part:.9}\t{certified:.9}\t{plain:.9}\t{how}",
                c.id,
                a.faces().len(),
                b.faces().len()
            );
        }
        Ok(Status::Done)
    }
}

/// The mean wall time of `once` over `n` calls, in seconds.
fn mean_seconds(n: u32, mut once: impl FnMut()) -> f64 {
    let t = Instant::now();
    for _ in 0..n {
        once();
    }
    t.elapsed().as_secs_f64() / n as f64
}

/// Evaluate the embedded example cases and print a summary (a first look at the golden
/// data: docs/golden-data.md).
#[derive(Args)]
pub struct Demo {
    /// Also write the full results here.
    #[arg(short, long)]
    output: Option<PathBuf>,
}

impl Demo {
    pub fn run(self) -> Result<Status, Failure> {
        let cases = parse_cases(DEMO_CASES).or_failed_at("embedded demo cases")?;
        let results =
            evaluate_all(&cases, Precision::default()).or_failed_at("embedded demo cases")?;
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
        if let Some(path) = self.output {
            write_atomically(&path, &results_text(&results)).or_failed_at(path.display())?;
            say!("results written to {}", path.display());
        }
        Ok(Status::Done)
    }
}

const DEMO_CASES: &str = include_str!("../../golden/cases/demo.json");

/// A case file, read and checked; exit status 2 naming the file.
fn read_cases(path: &Path) -> Result<Vec<Case>, Failure> {
    parse_cases(&read_text(path)?).or_input_at(path.display())
}

/// The results of a case file's cases; a case that cannot be evaluated is bad input.
fn eval_text(path: &Path, cases: &[Case], prec: Precision) -> Result<String, Failure> {
    let results = evaluate_all(cases, prec).or_input_at(path.display())?;
    Ok(results_text(&results))
}
