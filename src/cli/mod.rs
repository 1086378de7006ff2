//! The `polyoracle` command line (every command: docs/cli.md): the list of commands, the parse
//! (with the exit statuses after every subcommand's `--help`), the dispatch to the module of each
//! command group, and what the groups share: standard output, progress, reading input files, one
//! name per file.

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use polyoracle::fs::parse_json;
use polyoracle::progress::Progress;
use std::path::{Path, PathBuf};

/// `println!` through [`emit`]: returns the [`Failure`] of a write error.
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::cli::emit(&format!("{}\n", format!($($arg)*)))?
    };
}

mod audit;
mod cases;
mod failure;
mod grains;
mod oedometer;
mod plots;
mod scene;

use failure::OrFailure;
pub use failure::{Failure, Status};

/// Exact-geometry reference for polyhedral DEM (Eliáš 2014): evaluates case files exactly.
#[derive(Parser)]
#[command(name = "polyoracle", version, propagate_version = true, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The commands, in the order `polyoracle --help` lists them; each one's help and arguments
/// are in its module.
#[derive(Subcommand)]
pub enum Command {
    Eval(cases::Eval),
    Golden(cases::Golden),
    TimeContacts(cases::TimeContacts),
    Grains(grains::Grains),
    GrainStats(grains::GrainStats),
    Place(scene::Place),
    Run(scene::Run),
    SceneAt(scene::SceneAt),
    Plot(plots::Plot),
    Picture(plots::Picture),
    Oedometer(oedometer::Oedometer),
    Audit(audit::Audit),
    StateAt(audit::StateAt),
    ContactCases(audit::ContactCases),
    CertifyCheck(audit::CertifyCheck),
    Demo(cases::Demo),
}

/// The command line's definition: every subcommand takes negative numbers as values and ends its
/// `--help` with the exit statuses.
fn definition() -> clap::Command {
    let statuses = failure::help_text();
    Cli::command().mut_subcommands(|c| {
        c.allow_negative_numbers(true)
            .after_long_help(statuses.clone())
    })
}

/// The parsed command; on bad arguments, `--help` or `--version` clap prints and exits (status
/// 2 or 0).
pub fn parse() -> Command {
    let matches = definition().get_matches();
    Cli::from_arg_matches(&matches)
        .unwrap_or_else(|e| e.exit())
        .command
}

/// Runs the command.
pub fn run(command: Command) -> Result<Status, Failure> {
    match command {
        Command::Eval(c) => c.run(),
        Command::Golden(c) => c.run(),
        Command::TimeContacts(c) => c.run(),
        Command::Grains(c) => c.run(),
        Command::GrainStats(c) => c.run(),
        Command::Place(c) => c.run(),
        Command::Run(c) => c.run(),
        Command::SceneAt(c) => c.run(),
        Command::Plot(c) => c.run(),
        Command::Picture(c) => c.run(),
        Command::Oedometer(c) => c.run(),
        Command::Audit(c) => c.run(),
        Command::StateAt(c) => c.run(),
        Command::ContactCases(c) => c.run(),
        Command::CertifyCheck(c) => c.run(),
        Command::Demo(c) => c.run(),
    }
}

/// Writes to standard output; a closed pipe (`| head`) ends the program quietly instead of
/// panicking.
fn emit(text: &str) -> Result<(), Failure> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            std::process::exit(Status::Done.code().into())
        }
        Err(e) => Err(e).or_failed_at("standard output"),
    }
}

/// Progress on standard error (`polyoracle::progress`: a bar on a terminal, a plain line every
/// `POLYORACLE_PROGRESS_SECONDS` in a log; nothing with `quiet`). `{msg}` in the bar's template
/// receives the message, the recent rate of `unit` per second and the ETA.
fn progress_bar(len: u64, unit: &str, quiet: bool, template: &str) -> Result<Progress, Failure> {
    Progress::new(len, unit, quiet, template).or_failed()
}

/// One name per file: the comma-separated `given` (the value of `option`, e.g. `--labels`, one
/// `noun` a file), or `default` of each file.
fn per_file(
    files: &[PathBuf],
    given: Option<String>,
    option: &str,
    noun: &str,
    default: impl Fn(&Path) -> String,
) -> Result<Vec<String>, Failure> {
    let names: Vec<String> = match given {
        Some(l) => l.split(',').map(str::to_string).collect(),
        None => files.iter().map(|f| default(f)).collect(),
    };
    if names.len() != files.len() {
        return Err(Failure::input(format!(
            "{option}: {} {noun} for {} files",
            names.len(),
            files.len()
        )));
    }
    Ok(names)
}

/// One label per file: `--labels a,b,...` or the file names.
fn labels_for(files: &[PathBuf], labels: Option<String>) -> Result<Vec<String>, Failure> {
    per_file(files, labels, "--labels", "labels", |f| {
        f.file_name().unwrap_or_default().to_string_lossy().into()
    })
}

/// The text of an input file; exit status 2 when it cannot be read.
fn read_text(path: &Path) -> Result<String, Failure> {
    std::fs::read_to_string(path).or_input_at(format_args!("{}: cannot read", path.display()))
}

/// An input JSON file (strict: `polyoracle::fs::parse_json`); exit status 2 naming the file.
fn read_json(path: &Path) -> Result<serde_json::Value, Failure> {
    parse_json(&read_text(path)?).or_input_at(format_args!("{}: not JSON", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clap_refuses_bad_arguments_with_the_input_status() {
        let e = definition()
            .try_get_matches_from(["polyoracle", "eval"])
            .unwrap_err();
        assert_eq!(e.exit_code(), i32::from(Status::Input.code()));
        let e = definition()
            .try_get_matches_from(["polyoracle", "eval", "--help"])
            .unwrap_err();
        assert_eq!(e.exit_code(), i32::from(Status::Done.code()));
    }

    #[test]
    fn every_subcommand_ends_its_long_help_with_the_statuses() {
        let mut d = definition();
        d.build();
        let statuses = failure::help_text();
        let mut n = 0;
        for sub in d.get_subcommands_mut().filter(|s| s.get_name() != "help") {
            let help = sub.render_long_help().to_string();
            assert!(help.trim_end().ends_with(&statuses), "{}", sub.get_name());
            n += 1;
        }
        assert_eq!(n, 16);
    }

    /// A command's own help that names exit statuses ("Exit status 2 on bad input, ...") names
    /// only statuses of the one definition.
    #[test]
    fn the_statuses_a_command_names_are_defined() {
        let codes: Vec<String> = Status::ALL.iter().map(|s| s.code().to_string()).collect();
        let mut d = definition();
        d.build();
        let mut named = 0;
        for sub in d.get_subcommands() {
            let about = sub
                .get_long_about()
                .or(sub.get_about())
                .map(|s| s.to_string())
                .unwrap_or_default();
            for (i, _) in about.match_indices("Exit status") {
                for word in about[i..].split(|c: char| !c.is_ascii_alphanumeric()) {
                    if !word.is_empty() && word.bytes().all(|b| b.is_ascii_digit()) {
                        assert!(
                            codes.iter().any(|c| c == word),
                            "{}: exit status {word} is not in src/cli/failure.rs",
                            sub.get_name()
                        );
                        named += 1;
                    }
                }
            }
        }
        assert!(
            named >= 15,
            "only {named} statuses found: the parse is broken"
        );
    }
}
