//! `qmep figure NAME --out DIR`: regenerate a figure of the paper (CSV + PNG per panel +
//! summary.json), optionally as one shard of the ensemble; `qmep figure calibration` sweeps
//! model variants and tabulates ε_hys, ε_irr and σ_ini.

use std::path::PathBuf;

use clap::Args;

use super::CliError;
use super::model_args::ModelArgs;
use super::validate::amplitude;
use crate::ensemble::experiment::{ExperimentSpec, Needs};
use crate::ensemble::{Progress, Shard};
use crate::io::Interrupt;
use crate::io::interrupt::EXIT_INTERRUPTED;
use crate::model::ModelParams;
use crate::protocol::TState;
use crate::report::calibration::{Calibration, DEFAULT_AMPS, DEFAULT_VARIANTS};
use crate::report::figures::{self, BEYOND_NAMES, NAMES};
use crate::report::run::{FigureError, FigureRun};

/// Arguments of `qmep figure`.
#[derive(Debug, Args, Clone)]
pub struct FigureArgs {
    /// fig2, fig3, fig4, fig5, fig6, s1, s2, s3, s4, all (the paper's), memories (multiple
    /// memories, beyond the paper), calibration or scorecard (docs/scorecard.md).
    pub name: String,
    /// Output directory (created if needed).
    #[arg(long)]
    pub out: PathBuf,
    /// A preset that runs in a few minutes on 2 cores (fewer realizations, cycles and amplitudes).
    #[arg(long)]
    pub quick: bool,
    /// The model.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Realizations (default 1000, quick 40; scorecard 200, quick 64).
    #[arg(long)]
    pub realizations: Option<usize>,
    /// Training budget 𝒩_T (default 10000, quick 2000).
    #[arg(long)]
    pub cycles: Option<usize>,
    /// Training amplitudes, comma separated (default: the figure's).
    #[arg(long, value_delimiter = ',')]
    pub amps: Option<Vec<f64>>,
    /// Read-out amplitudes, comma separated.
    #[arg(long, value_delimiter = ',')]
    pub readout_amps: Option<Vec<f64>>,
    /// Master seed of the ensemble.
    #[arg(long, default_value_t = 2024)]
    pub seed: u64,
    /// Which state of a limit cycle is the trained state T: `budget`, the state after the full
    /// 𝒩_T cycles (the paper's protocol), or `entry`, the state at which the cycle first closes
    /// (where training stops; the only choice before this option). They differ on multiperiodic
    /// cycles only (docs/model.md §7.2).
    #[arg(long, default_value = "budget", value_parser = parse_t_state)]
    pub t_state: TState,
    /// `memories` only: the second training amplitude ε₂; each training round is one cycle at
    /// ε_T (ε₁) and one at ε₂ (default 0.025; docs/model.md §9.3).
    #[arg(long, value_name = "EPS2")]
    pub alternate: Option<f64>,
    /// Run only shard K of N and write DIR/shard-K-of-N.json (combine with `qmep merge`).
    #[arg(long)]
    pub shard: Option<String>,
    /// Calibration variants, ';'-separated, each a ','-separated list of key=value with keys
    /// preset, strength, rule, prep, discretization, bulk, eta (e.g. "strength=1.3;strength=1.5,prep=aged:1.5").
    #[arg(long)]
    pub variants: Option<String>,
    /// Hide the progress bar.
    #[arg(long)]
    pub no_progress: bool,
    /// Discard the journal of an earlier, interrupted run of the same experiment and start over
    /// (by default the run resumes from it).
    #[arg(long)]
    pub fresh: bool,
}

fn parse_t_state(s: &str) -> Result<TState, String> {
    TState::parse(s).ok_or_else(|| format!("{s:?}: expected entry or budget"))
}

fn check_amps(what: &str, v: &[f64], params: &ModelParams) -> Result<(), CliError> {
    if v.is_empty() {
        return Err(CliError::input(format!(
            "--{what}: give at least one amplitude"
        )));
    }
    for &a in v {
        amplitude(&format!("--{what}"), a, params)?;
    }
    for w in v.windows(2) {
        if w[1] <= w[0] {
            return Err(CliError::input(format!(
                "--{what}: amplitudes must be increasing ({} then {})",
                w[0], w[1]
            )));
        }
    }
    Ok(())
}

/// The figures `name` stands for: one of [`NAMES`], or all of them for "all".
pub fn figure_list(name: &str) -> Result<Vec<&'static str>, CliError> {
    if name == "all" {
        return Ok(NAMES.to_vec());
    }
    NAMES
        .iter()
        .chain(&BEYOND_NAMES)
        .find(|n| **n == name)
        .map(|n| vec![*n])
        .ok_or_else(|| {
            CliError::input(format!(
                "unknown figure {name:?}: expected one of {}, all, {}, calibration or scorecard",
                NAMES.join(", "),
                BEYOND_NAMES.join(", ")
            ))
        })
}

/// Builds the experiment for the figures in `names`.
pub fn config_for(args: &FigureArgs, names: &[&str]) -> Result<ExperimentSpec, CliError> {
    let params = args.model.params()?;
    let prep = args.model.preparation()?;
    let mut needs = Needs::default();
    let mut amps: Vec<f64> = Vec::new();
    for n in names {
        needs = needs.union(&figures::needs(n).expect("known figure"));
        amps.extend(figures::default_amps(n, args.quick));
    }
    amps.sort_by(f64::total_cmp);
    amps.dedup();
    let amps = args.amps.clone().unwrap_or(amps);
    let readout_amps = args
        .readout_amps
        .clone()
        .unwrap_or_else(|| figures::default_readout_amps(args.quick));
    check_amps("amps", &amps, &params)?;
    check_amps("readout-amps", &readout_amps, &params)?;
    let realizations = args
        .realizations
        .unwrap_or(if args.quick { 40 } else { 1000 });
    let cycles = args
        .cycles
        .unwrap_or(if args.quick { 2000 } else { 10_000 });
    if realizations == 0 {
        return Err(CliError::input("--realizations must be at least 1"));
    }
    if cycles == 0 {
        return Err(CliError::input("--cycles must be at least 1"));
    }
    let memories = names.contains(&"memories");
    let alternate = match (memories, args.alternate) {
        (true, a) => {
            let a = a.unwrap_or(figures::MEMORIES_SECOND);
            check_amps("alternate", &[a], &params)?;
            Some(a)
        }
        (false, None) => None,
        (false, Some(_)) => {
            return Err(CliError::input(
                "--alternate applies to `qmep figure memories` only: the paper's figures train \
                 at one amplitude",
            ));
        }
    };
    Ok(ExperimentSpec {
        params,
        prep,
        seed: args.seed,
        realizations,
        cycles,
        t_state: args.t_state,
        amps,
        readout_amps,
        readout_at_eps_t: true,
        alternate,
        needs,
    })
}

/// The figure run `args` asks for, its flags checked: what `qmep figure` runs (and the Python
/// package's `qmep.figure`, from its keywords).
pub fn figure_run(args: &FigureArgs) -> Result<FigureRun, CliError> {
    let names = figure_list(&args.name)?;
    let config = config_for(args, &names)?;
    let shard = match &args.shard {
        Some(s) => Some(Shard::parse(s).map_err(CliError::input)?),
        None => None,
    };
    Ok(FigureRun {
        names,
        label: args.name.clone(),
        config,
        shard,
        out: args.out.clone(),
        fresh: args.fresh,
    })
}

/// A figure run's failure as the command line reports it: bad input exits with 2, Ctrl-C with
/// 130 (and says how to resume), any other failure with 1.
pub fn figure_error(e: FigureError) -> CliError {
    match e {
        FigureError::Directory(_) | FigureError::Amplitude(_) => CliError::input(e),
        FigureError::Model(m) => m.into(),
        FigureError::Interrupted { .. } => CliError {
            message: format!("{e}; run the same command again to resume (--fresh starts over)"),
            code: EXIT_INTERRUPTED,
        },
        FigureError::Journal(_) | FigureError::Write(_) => CliError::run(e),
    }
}

/// Runs `qmep figure`.
pub fn run(args: FigureArgs) -> Result<(), CliError> {
    let stop = Interrupt::install()
        .map_err(|e| CliError::run(format!("cannot install the Ctrl-C handler: {e}")))?;
    let bar = super::progress::Bar::new("realizations", !args.no_progress);
    if args.name == "calibration" {
        return calibration(&args, &bar, &stop);
    }
    if args.name == "scorecard" {
        return super::scorecard::run(&args, &bar, &stop);
    }
    figure_run(&args)?
        .run(&bar, &stop, &|m| errln!("{m}"))
        .map_err(figure_error)?;
    Ok(())
}

/// One calibration variant: a label and the flags it overrides.
pub(super) fn parse_variant(base: &ModelArgs, spec: &str) -> Result<ModelArgs, CliError> {
    let mut m = base.clone();
    for kv in spec.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let (k, v) = kv
            .split_once('=')
            .ok_or_else(|| CliError::input(format!("--variants: {kv:?} is not key=value")))?;
        let v = v.to_string();
        match k {
            "strength" => m.strength = Some(v),
            "rule" => m.rule = Some(v),
            "prep" => m.prep = Some(v),
            "preset" => m.preset = Some(v),
            "discretization" => m.discretization = Some(v),
            "bulk" => m.bulk = Some(v),
            "eta" => {
                m.eta = v
                    .parse()
                    .map_err(|_| CliError::input(format!("--variants: eta={v} is not a number")))?
            }
            _ => {
                return Err(CliError::input(format!(
                    "--variants: unknown key {k:?} (preset, strength, rule, prep, discretization, bulk, eta)"
                )));
            }
        }
    }
    m.params()?;
    m.preparation()?;
    Ok(m)
}

fn calibration(
    args: &FigureArgs,
    progress: &dyn Progress,
    stop: &Interrupt,
) -> Result<(), CliError> {
    let specs = args.variants.as_deref().unwrap_or(DEFAULT_VARIANTS);
    // Every variant is resolved before the first one runs, so a mistake in the last one costs
    // nothing.
    let mut variants = Vec::new();
    for spec in specs.split(';').map(str::trim).filter(|s| !s.is_empty()) {
        let mut a = args.clone();
        a.model = parse_variant(&args.model, spec)?;
        a.amps = Some(args.amps.clone().unwrap_or_else(|| DEFAULT_AMPS.to_vec()));
        a.readout_amps = Some(vec![0.01]);
        let mut cfg = config_for(&a, &[])?;
        cfg.needs = Needs::default();
        cfg.readout_amps = Vec::new();
        // No read-outs, and the class of a glass does not depend on which state of its cycle is
        // T: the calibration experiment stays what it was (and its journals keep their names).
        cfg.readout_at_eps_t = false;
        cfg.t_state = TState::Entry;
        variants.push((spec.to_string(), cfg));
    }
    let md = Calibration {
        variants,
        out: args.out.clone(),
        fresh: args.fresh,
    }
    .run(progress, stop, &|m| errln!("{m}"))
    .map_err(figure_error)?;
    outln!("{}", md.trim_end_matches('\n'));
    Ok(())
}
