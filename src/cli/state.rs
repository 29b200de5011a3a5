//! `qmep state`.

use clap::Args;

use super::CliError;

/// Arguments of `qmep state`.
#[derive(Debug, Args, Default)]
pub struct StateArgs {}

/// Runs `qmep state`.
pub fn run(_args: StateArgs) -> Result<(), CliError> {
    Err(CliError::run("qmep state is not built yet"))
}
