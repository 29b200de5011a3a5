//! `qmep train`: prepare one sample, train it and print its limit cycle.

use clap::Args;
use serde::Serialize;

use super::CliError;
use super::model_args::ModelArgs;
use super::validate::{amplitude, cycles};
use crate::model::{NoObserver, Physics, PrepReport, prepare};
use crate::protocol::{TrainOutcome, train};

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

/// What `qmep train --json` prints.
#[derive(Debug, Serialize)]
pub struct TrainSummary {
    /// Lattice side.
    pub size: usize,
    /// Seed.
    pub seed: u64,
    /// Preparation as given.
    pub prep: String,
    /// What preparation produced.
    pub preparation: PrepReport,
    /// Training amplitude.
    pub amp: f64,
    /// Cycle budget.
    pub max_cycles: usize,
    /// Cycles run.
    pub cycles_run: usize,
    /// Class name: elastic, plastic1, multi, none.
    pub class: &'static str,
    /// Transient (cycles before the limit cycle).
    pub transient: usize,
    /// Period (0 when none).
    pub period: usize,
    /// Slips per cycle on the limit cycle.
    pub slips_per_cycle: f64,
    /// Slips over one period.
    pub slips_per_period: u64,
    /// Slips during training.
    pub total_slips: u64,
    /// Σ at the final T-state.
    pub stress_t: f64,
    /// Configuration hash of the final T-state, 16 hex digits (the explorer shows the same
    /// state after `t` on the same sample).
    pub hash: String,
    /// Wall time of the training, seconds.
    pub seconds: f64,
}

/// Runs `qmep train`.
pub fn run(args: TrainArgs) -> Result<(), CliError> {
    let params = args.model.params()?;
    let prep = args.model.preparation()?;
    amplitude("--amp", args.amp, &params)?;
    cycles("--cycles", args.cycles as i64)?;
    let phys = Physics::new(params)?;
    let (mut lat, rep) = prepare(&phys, args.seed, prep)?;
    let t0 = std::time::Instant::now();
    let o: TrainOutcome = train(&mut lat, args.amp, args.cycles, &mut NoObserver)?;
    let s = TrainSummary {
        size: params.size,
        seed: args.seed,
        prep: args.model.prep_label(),
        preparation: rep,
        amp: args.amp,
        max_cycles: args.cycles,
        cycles_run: o.cycles_run,
        class: o.limit.class.name(),
        transient: o.limit.transient,
        period: o.limit.period,
        slips_per_cycle: o.limit.slips_per_cycle,
        slips_per_period: o.limit.slips_per_period,
        total_slips: o.total_slips,
        stress_t: o.stress_t,
        hash: format!("{:016x}", lat.hash()),
        seconds: t0.elapsed().as_secs_f64(),
    };
    if args.json {
        let txt = serde_json::to_string_pretty(&s)
            .map_err(|e| CliError::run(format!("could not encode the summary: {e}")))?;
        outln!("{txt}");
    } else if o.limit.class.is_cycle() {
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
