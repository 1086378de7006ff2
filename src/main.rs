//! The `polyoracle` command: every command, its options and its exit statuses in docs/cli.md
//! (and `polyoracle --help`); the code in src/cli/.

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    let command = cli::parse();
    if let Err(e) = polyoracle::fs::install_interrupt_handler() {
        return cli::Failure::failed(e).report();
    }
    match cli::run(command) {
        Ok(status) => status.into(),
        Err(failure) => failure.report(),
    }
}
