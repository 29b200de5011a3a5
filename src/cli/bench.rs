//! `qmep bench`.

use clap::Args;

use super::CliError;

/// Arguments of `qmep bench`.
#[derive(Debug, Args, Default)]
pub struct BenchArgs {}

/// Runs `qmep bench`.
pub fn run(_args: BenchArgs) -> Result<(), CliError> {
    Err(CliError::run("qmep bench is not built yet"))
}
