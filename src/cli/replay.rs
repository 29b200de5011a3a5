//! `qmep replay`.

use clap::Args;

use super::CliError;

/// Arguments of `qmep replay`.
#[derive(Debug, Args, Default)]
pub struct ReplayArgs {}

/// Runs `qmep replay`.
pub fn run(_args: ReplayArgs) -> Result<(), CliError> {
    Err(CliError::run("qmep replay is not built yet"))
}
