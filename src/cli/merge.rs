//! `qmep merge SHARD... --out DIR`: combine the shard files of one `qmep figure --shard` run and
//! write the figure(s), bit-identical to an unsharded run. With `--partial`, the shards finished so
//! far of a long run: when they hold its first R realizations, the figure is the one
//! `qmep figure --realizations R` writes (each realization's glass depends only on the master
//! seed and its index, and the pooled read-out sums are exact), so a run can be looked at, and
//! cited at R, long before it ends. With `--figure NAME`, the shards of another run that
//! contains NAME's experiment (`figure all`, say) count toward NAME's run: `qmep merge --figure
//! fig2 all-shards… fig2-shards… --out DIR`.

use std::path::PathBuf;

use clap::Args;

use super::CliError;
use super::figure::figure_error;
use crate::report::shards::{ShardsError, merge_into};

/// Arguments of `qmep merge`.
#[derive(Debug, Args, Clone)]
pub struct MergeArgs {
    /// The shard files (shard-K-of-N.json).
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
    /// Output directory for the figure(s).
    #[arg(long)]
    pub out: PathBuf,
    /// Accept a run that is not finished: the shards given must hold its first R realizations
    /// (0..R-1, no gap), and the figure is that of `qmep figure --realizations R`.
    #[arg(long)]
    pub partial: bool,
    /// Draw this figure from its shards, with the shards of other runs that contain its
    /// experiment (the same model, seed and budget, its amplitudes, read-outs and measurements:
    /// `figure all` contains every figure's) counting toward it: for example the 15 shards of
    /// `figure all --realizations 300` give realizations 0-299 of a fig2 run at 1000.
    #[arg(long, value_name = "NAME")]
    pub figure: Option<String>,
}

/// Runs `qmep merge`.
pub(super) fn run(args: MergeArgs) -> Result<(), CliError> {
    match merge_into(
        &args.shards,
        args.partial,
        args.figure.as_deref(),
        &args.out,
        &|m| errln!("{m}"),
    ) {
        Ok(_) => Ok(()),
        Err(ShardsError::Figure(e)) => Err(figure_error(e)),
        Err(e) => Err(CliError::input(e)),
    }
}
