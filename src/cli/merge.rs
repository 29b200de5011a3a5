//! `qmep merge`.

use clap::Args;

use super::CliError;

/// Arguments of `qmep merge`.
#[derive(Debug, Args, Default)]
pub struct MergeArgs {}

/// Runs `qmep merge`.
pub fn run(_args: MergeArgs) -> Result<(), CliError> {
    Err(CliError::run("qmep merge is not built yet"))
}
