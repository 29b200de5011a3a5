//! `qmep train`.

use clap::Args;

use super::CliError;

/// Arguments of `qmep train`.
#[derive(Debug, Args, Default)]
pub struct TrainArgs {}

/// Runs `qmep train`.
pub fn run(_args: TrainArgs) -> Result<(), CliError> {
    Err(CliError::run("qmep train is not built yet"))
}
