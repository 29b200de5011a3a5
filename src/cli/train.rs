//! `qmep train`: prepare one sample, train it and print its limit cycle.

use clap::Args;
use serde::Serialize;

use super::CliError;
use crate::model::{
    AvalancheRule, Bulk, Discretization, ModelParams, NoObserver, Physics, PrepReport, Preparation,
    Strength, prepare,
};
use crate::protocol::{TrainOutcome, train};

/// The model and preparation options shared by the ensemble commands.
#[derive(Debug, Args, Clone)]
pub struct ModelArgs {
    /// Lattice side N (N×N cells).
    #[arg(long, default_value_t = 16)]
    pub size: usize,
    /// Preparation: pa (poorly aged, default), fresh, aged:SWEEPS or aged:SWEEPS:RELAX (RELAX:
    /// the fraction of aging steps that renew the weakest cell without a slip).
    #[arg(long, default_value = "pa")]
    pub prep: String,
    /// Kernel strength: physical, full-release, or a factor a on the q ≠ 0 part.
    #[arg(long)]
    pub strength: Option<String>,
    /// Avalanche rule: sequential or synchronous.
    #[arg(long)]
    pub rule: Option<String>,
    /// Kernel discretization: cont or sin.
    #[arg(long)]
    pub discretization: Option<String>,
    /// Bulk modulus K/μ (a positive number, or inf for incompressible).
    #[arg(long)]
    pub bulk: Option<String>,
    /// Interaction strength η.
    #[arg(long, allow_negative_numbers = true)]
    pub eta: Option<f64>,
}

impl Default for ModelArgs {
    fn default() -> Self {
        ModelArgs {
            size: 16,
            prep: "pa".into(),
            strength: None,
            rule: None,
            discretization: None,
            bulk: None,
            eta: None,
        }
    }
}

/// Parses a kernel strength: "physical", "full-release" or a number.
pub fn parse_strength(s: &str) -> Result<Strength, CliError> {
    match s {
        "physical" => Ok(Strength::Physical),
        "full-release" | "full" => Ok(Strength::FullRelease),
        _ => s.parse::<f64>().map(Strength::Factor).map_err(|_| {
            CliError::input(format!(
                "--strength {s}: expected physical, full-release or a number such as 1.5"
            ))
        }),
    }
}

impl ModelArgs {
    /// The model parameters, validated.
    pub fn params(&self) -> Result<ModelParams, CliError> {
        let mut p = ModelParams::with_size(self.size);
        if let Some(s) = &self.strength {
            p.kernel.strength = parse_strength(s)?;
        }
        if let Some(r) = &self.rule {
            p.rule = match r.as_str() {
                "sequential" | "seq" => AvalancheRule::Sequential,
                "synchronous" | "sync" => AvalancheRule::Synchronous,
                _ => {
                    return Err(CliError::input(format!(
                        "--rule {r}: expected sequential or synchronous"
                    )));
                }
            };
        }
        if let Some(d) = &self.discretization {
            p.kernel.discretization = match d.as_str() {
                "cont" => Discretization::Cont,
                "sin" => Discretization::Sin,
                _ => {
                    return Err(CliError::input(format!(
                        "--discretization {d}: expected cont or sin"
                    )));
                }
            };
        }
        if let Some(b) = &self.bulk {
            p.kernel.bulk = match b.as_str() {
                "inf" | "incompressible" => Bulk::Incompressible,
                _ => Bulk::Ratio(b.parse().map_err(|_| {
                    CliError::input(format!("--bulk {b}: expected a positive K/μ or inf"))
                })?),
            };
        }
        if let Some(e) = self.eta {
            p.eta = e;
        }
        p.validate()?;
        Ok(p)
    }

    /// The preparation.
    pub fn preparation(&self) -> Result<Preparation, CliError> {
        let prep = Preparation::parse(&self.prep).ok_or_else(|| {
            CliError::input(format!(
                "--prep {}: expected pa, fresh, aged:SWEEPS or aged:SWEEPS:RELAX (e.g. aged:1.5 \
                 or aged:1.5:0.5)",
                self.prep
            ))
        })?;
        prep.validate()?;
        Ok(prep)
    }
}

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
    /// Wall time of the training, seconds.
    pub seconds: f64,
}

/// Runs `qmep train`.
pub fn run(args: TrainArgs) -> Result<(), CliError> {
    let params = args.model.params()?;
    let prep = args.model.preparation()?;
    if !(args.amp.is_finite() && args.amp > 0.0) {
        return Err(CliError::input(format!(
            "--amp {}: expected a positive strain amplitude such as 0.05",
            args.amp
        )));
    }
    params.check_strain("--amp", args.amp)?;
    if args.cycles == 0 {
        return Err(CliError::input(
            "--cycles 0: expected at least 1 training cycle (default 10000)",
        ));
    }
    let phys = Physics::new(params)?;
    let (mut lat, rep) = prepare(&phys, args.seed, prep)?;
    let t0 = std::time::Instant::now();
    let o: TrainOutcome = train(&mut lat, args.amp, args.cycles, &mut NoObserver)?;
    let s = TrainSummary {
        size: params.size,
        seed: args.seed,
        prep: args.model.prep.clone(),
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
        seconds: t0.elapsed().as_secs_f64(),
    };
    if args.json {
        let txt = serde_json::to_string_pretty(&s)
            .map_err(|e| CliError::run(format!("could not encode the summary: {e}")))?;
        println!("{txt}");
    } else if o.limit.class.is_cycle() {
        println!(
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
        println!(
            "N={} seed={} ε_T={}: no limit cycle within {} cycles ({} slips, {:.3}s)",
            s.size, s.seed, s.amp, s.cycles_run, s.total_slips, s.seconds
        );
    }
    Ok(())
}
