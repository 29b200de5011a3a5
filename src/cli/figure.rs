//! `qmep figure`.

use clap::Args;

use super::CliError;

/// Arguments of `qmep figure`.
#[derive(Debug, Args, Default)]
pub struct FigureArgs {}

/// Runs `qmep figure`.
pub fn run(_args: FigureArgs) -> Result<(), CliError> {
    Err(CliError::run("qmep figure is not built yet"))
}
