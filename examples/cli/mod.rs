//! The command-line shape the calibration examples share.

use std::process::ExitCode;

/// Parses the arguments (`Ok(None)` for `--help`, which prints `help`) and
/// runs. Exit codes: 0 done, 1 the run failed, 2 bad arguments; errors go
/// to standard error.
pub fn run_cli<A>(
    help: &str,
    parse: impl FnOnce() -> Result<Option<A>, String>,
    run: impl FnOnce(&A) -> Result<(), String>,
) -> ExitCode {
    match parse() {
        Ok(None) => {
            println!("{help}");
            ExitCode::SUCCESS
        }
        Ok(Some(args)) => match run(&args) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        },
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
