//! How a command ends: the exit statuses ([`Status`], their one definition: the text after every
//! subcommand's `--help` is generated from it and the README's table is checked against it) and
//! [`Failure`], an exit status with the one line printed on standard error.

use polyoracle::dem::RunError;
use polyoracle::dem::StepError;
use polyoracle::io::LibraryError;
use polyoracle::scenario::oedometer::OedometerError;
use std::fmt::Display;
use std::process::ExitCode;

/// The exit status of `polyoracle`. Not every status arises in every command.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Status {
    /// 0: done (also `--help`, `--version`, and a closed standard output such as `| head`).
    Done = 0,
    /// 1: a failure: a file cannot be written, an audit threshold exceeded, a check failed
    /// (`golden --check`, `certify-check`).
    Failed = 1,
    /// 2: bad input or arguments: one line naming the field, nothing written (clap's status for
    /// an argument it refuses too).
    Input = 2,
    /// 3: stopped by `--stop-after` after writing a checkpoint (`run`, `oedometer`).
    Stopped = 3,
    /// 4: a step made the state non-finite: the step, the body and the quantity named, the last
    /// checkpoint kept.
    NonFinite = 4,
    /// 130: interrupted by SIGINT, SIGTERM or SIGHUP: the status the handler of
    /// `polyoracle::fs::install_interrupt_handler` exits with, after removing the temporary files.
    Interrupted = 130,
}

impl Status {
    /// Every status, in the order of the tables.
    pub const ALL: [Status; 6] = [
        Status::Done,
        Status::Failed,
        Status::Input,
        Status::Stopped,
        Status::NonFinite,
        Status::Interrupted,
    ];

    /// The number the process exits with.
    pub fn code(self) -> u8 {
        self as u8
    }

    /// What the status means, as every subcommand's `--help` says it.
    fn help(self) -> &'static str {
        match self {
            Status::Done => "done",
            Status::Failed => {
                "a failure (a file cannot be written, an audit threshold exceeded, a check failed)"
            }
            Status::Input => "bad input or arguments (one line naming the field, nothing written)",
            Status::Stopped => {
                "stopped by --stop-after (a checkpoint written; run the same command again to \
                 continue)"
            }
            Status::NonFinite => {
                "a step made the state non-finite (named; the last checkpoint kept)"
            }
            Status::Interrupted => {
                "interrupted by SIGINT, SIGTERM or SIGHUP (temporary files removed; what was kept \
                 is said)"
            }
        }
    }

    /// What the status means, as the README's table says it (markdown; a test checks the table).
    #[cfg(test)]
    fn doc(self) -> &'static str {
        match self {
            Status::Done => "done",
            Status::Failed => {
                "a failure (a file cannot be written; an audit threshold exceeded; a check failed)"
            }
            Status::Input => "bad input or arguments (nothing written)",
            Status::Stopped => "stopped by `--stop-after` after writing a checkpoint",
            Status::NonFinite => {
                "a step made the state non-finite (a time step or a force near f64::MAX): the \
                 step, the body and the quantity are named, nothing of that step is written, the \
                 last checkpoint is kept"
            }
            Status::Interrupted => {
                "interrupted (SIGINT, SIGTERM or SIGHUP): temporary files removed, and a line \
                 saying what was kept and how to continue"
            }
        }
    }
}

impl From<Status> for ExitCode {
    fn from(s: Status) -> ExitCode {
        ExitCode::from(s.code())
    }
}

/// The exit statuses as one paragraph, at the end of every subcommand's `--help`.
pub fn help_text() -> String {
    let each: Vec<String> = Status::ALL
        .iter()
        .map(|s| format!("{} {}", s.code(), s.help()))
        .collect();
    format!(
        "Exit status: {}. Not every status arises in every command.",
        each.join("; ")
    )
}

/// The exit statuses as the README's markdown table.
#[cfg(test)]
fn markdown_table() -> String {
    let mut t = String::from("| exit status | meaning |\n|---:|---|\n");
    for s in Status::ALL {
        t.push_str(&format!("| {} | {} |\n", s.code(), s.doc()));
    }
    t
}

/// Why a command stopped short: the exit status and the message (printed as one line after
/// `polyoracle: `).
#[derive(Debug)]
pub struct Failure {
    pub code: Status,
    pub message: String,
}

impl Failure {
    pub fn new(code: Status, message: impl Into<String>) -> Failure {
        Failure {
            code,
            message: message.into(),
        }
    }

    /// Bad input or arguments (exit status 2).
    pub fn input(message: impl Into<String>) -> Failure {
        Failure::new(Status::Input, message)
    }

    /// Any other failure (exit status 1).
    pub fn failed(message: impl Into<String>) -> Failure {
        Failure::new(Status::Failed, message)
    }

    /// Prints the message as one line on standard error; the exit code.
    pub fn report(&self) -> ExitCode {
        eprintln!("polyoracle: {}", one_line(&self.message));
        self.code.into()
    }
}

/// An error turned into a [`Failure`]: `.or_input()?` for bad input (2), `.or_failed()?` for
/// any other failure (1); the `_at` forms prefix the place, `PLACE: error` (a file, an option).
pub trait OrFailure<T> {
    fn or_input(self) -> Result<T, Failure>;
    fn or_input_at(self, place: impl Display) -> Result<T, Failure>;
    fn or_failed(self) -> Result<T, Failure>;
    fn or_failed_at(self, place: impl Display) -> Result<T, Failure>;
}

impl<T, E: Display> OrFailure<T> for Result<T, E> {
    fn or_input(self) -> Result<T, Failure> {
        self.map_err(|e| Failure::input(e.to_string()))
    }
    fn or_input_at(self, place: impl Display) -> Result<T, Failure> {
        self.map_err(|e| Failure::input(format!("{place}: {e}")))
    }
    fn or_failed(self) -> Result<T, Failure> {
        self.map_err(|e| Failure::failed(e.to_string()))
    }
    fn or_failed_at(self, place: impl Display) -> Result<T, Failure> {
        self.map_err(|e| Failure::failed(format!("{place}: {e}")))
    }
}

/// The status of a run's error: bad input 2, a non-finite state 4, anything else 1.
fn run_status(e: &RunError) -> Status {
    match e {
        RunError::Input(_) | RunError::Checkpoint(..) => Status::Input,
        RunError::Step(_, StepError::NonFinite(_)) => Status::NonFinite,
        RunError::Step(_, StepError::Contact { .. }) | RunError::Io(..) => Status::Failed,
    }
}

impl From<RunError> for Failure {
    fn from(e: RunError) -> Failure {
        Failure::new(run_status(&e), e.to_string())
    }
}

impl From<OedometerError> for Failure {
    fn from(e: OedometerError) -> Failure {
        let code = match &e {
            OedometerError::Input(_) => Status::Input,
            OedometerError::Stage(e) => run_status(e),
            OedometerError::Interrupted(_) => Status::Stopped,
            OedometerError::Failed(_)
            | OedometerError::Scene(_)
            | OedometerError::Checkpoint(..)
            | OedometerError::Io(..) => Status::Failed,
        };
        Failure::new(code, e.to_string())
    }
}

impl From<LibraryError> for Failure {
    fn from(e: LibraryError) -> Failure {
        let code = match e {
            LibraryError::Params(_) => Status::Input,
            LibraryError::Overflow(_) | LibraryError::Io(..) => Status::Failed,
        };
        Failure::new(code, e.to_string())
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    fn repo_file(path: &str) -> String {
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
        std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
    }

    #[test]
    fn the_readme_tabulates_these_statuses() {
        let readme = repo_file("README.md");
        let table = markdown_table();
        assert!(
            readme.contains(&table),
            "README.md has no table equal to this one (from src/cli/failure.rs):\n{table}"
        );
    }

    #[test]
    fn docs_cli_points_to_the_readme_table() {
        let cli = repo_file("docs/cli.md");
        assert!(cli.contains("(../README.md#bad-input-interruptions-and-exit-codes)"));
        assert!(repo_file("README.md").contains("\n## Bad input, interruptions and exit codes\n"));
    }

    #[test]
    fn the_codes_are_distinct_and_the_interrupt_handler_exits_with_130() {
        let codes: std::collections::BTreeSet<u8> = Status::ALL.iter().map(|s| s.code()).collect();
        assert_eq!(codes.len(), Status::ALL.len());
        let fs = repo_file("src/fs.rs");
        let exit = format!("std::process::exit({});", Status::Interrupted.code());
        assert!(fs.contains(&exit), "src/fs.rs: no `{exit}`");
    }

    #[test]
    fn the_help_paragraph_lists_every_status() {
        let h = help_text();
        for s in Status::ALL {
            assert!(h.contains(&format!("{} {}", s.code(), s.help())));
        }
        assert!(h.starts_with("Exit status: 0 done; 1 a failure"));
    }

    #[test]
    fn a_failure_is_one_line() {
        assert_eq!(one_line("a\nb\u{1b}"), "a\\nb\\u{1b}");
        let long = "x".repeat(MAX_ERROR_CHARS + 5);
        assert_eq!(
            one_line(&long),
            format!("{}... (5 more bytes)", "x".repeat(MAX_ERROR_CHARS))
        );
    }
}
