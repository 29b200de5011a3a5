//! `qmep train`: prepare one sample, train it and print its limit cycle.

use clap::Args;

use super::CliError;
use super::model_args::ModelArgs;
use super::validate::{amplitude, cycles};
use crate::protocol::{CycleClass, train_sample};

/// Arguments of `qmep train`.
#[derive(Debug, Args, Clone)]
pub struct TrainArgs {
    /// The model.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Landscape seed of the sample.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Training amplitude ε_T.
    #[arg(long, allow_negative_numbers = true)]
    pub amp: f64,
    /// Largest number of training cycles 𝒩_T.
    #[arg(long, default_value_t = 10_000)]
    pub cycles: usize,
    /// Print the summary as JSON.
    #[arg(long)]
    pub json: bool,
}

impl Default for TrainArgs {
    fn default() -> Self {
        TrainArgs {
            model: ModelArgs::default(),
            seed: 1,
            amp: 0.05,
            cycles: 10_000,
            json: false,
        }
    }
}

/// Runs `qmep train`: the flags checked here, the work and its summary
/// ([`train_sample`], which the Python package's `qmep.train` calls too).
pub(super) fn run(args: TrainArgs) -> Result<(), CliError> {
    let params = args.model.params()?;
    let prep = args.model.preparation()?;
    amplitude("--amp", args.amp, &params)?;
    cycles("--cycles", args.cycles as i64)?;
    let s = train_sample(
        params,
        args.seed,
        prep,
        args.model.prep_label(),
        args.amp,
        args.cycles,
    )?;
    if args.json {
        let txt = serde_json::to_string_pretty(&s)
            .map_err(|e| CliError::run(format!("could not encode the summary: {e}")))?;
        outln!("{txt}");
    } else if s.class != CycleClass::None.name() {
        outln!(
            "N={} seed={} ε_T={}: {} limit cycle, transient {} cycles, period {}, {:.2} slips/cycle \
             ({} slips in training, {:.3}s)",
            s.size,
            s.seed,
            s.amp,
            s.class,
            s.transient,
            s.period,
            s.slips_per_cycle,
            s.total_slips,
            s.seconds
        );
    } else {
        outln!(
            "N={} seed={} ε_T={}: no limit cycle within {} cycles ({} slips, {:.3}s)",
            s.size,
            s.seed,
            s.amp,
            s.cycles_run,
            s.total_slips,
            s.seconds
        );
    }
    Ok(())
}
