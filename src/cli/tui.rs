//! `qmep tui`.

use clap::Args;

use super::CliError;

/// Arguments of `qmep tui`.
#[derive(Debug, Args, Default)]
pub struct TuiArgs {}

/// Runs `qmep tui`.
pub fn run(_args: TuiArgs) -> Result<(), CliError> {
    Err(CliError::run("qmep tui is not built yet"))
}
