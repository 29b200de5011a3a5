//! `qmep graph`.

use clap::Args;

use super::CliError;

/// Arguments of `qmep graph`.
#[derive(Debug, Args, Default)]
pub struct GraphArgs {}

/// Runs `qmep graph`.
pub fn run(_args: GraphArgs) -> Result<(), CliError> {
    Err(CliError::run("qmep graph is not built yet"))
}
