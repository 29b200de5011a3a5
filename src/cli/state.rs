//! `qmep state`: prints (or saves) the full state of a prepared and optionally trained sample,
//! or loads a state file back, checks it and re-exports it.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;

use super::CliError;
use super::model_args::ModelArgs;
use super::validate::{amplitude, cycles};
use crate::io::interrupt::EXIT_INTERRUPTED;
use crate::io::state::{self, StateFile, Training, Visited};
use crate::io::{Format, Interrupt, did_you_mean};
use crate::model::{Physics, prepare};
use crate::protocol::{CycleDriver, Meter, Phase, Status};

/// Arguments of `qmep state`.
#[derive(Debug, Args)]
pub struct StateArgs {
    /// Model parameters, seed and preparation.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Landscape seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Train first: strain amplitude A of the cycles 0 → A → −A → 0.
    #[arg(long, allow_hyphen_values = true)]
    pub amp: Option<f64>,
    /// Number of training cycles (needs --amp; default 1).
    #[arg(long, allow_hyphen_values = true)]
    pub cycles: Option<i64>,
    /// Output format: json or ron (default: from the --out extension, else json).
    #[arg(long)]
    pub format: Option<String>,
    /// Indent the output, one value per line (for reading and editing by hand).
    #[arg(long)]
    pub pretty: bool,
    /// Save to this file (atomically) instead of printing.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Load this state file instead of building one: it is validated, rebuilt and re-exported
    /// (the model flags are then ignored).
    #[arg(long, conflicts_with_all = ["amp", "cycles"])]
    pub load: Option<PathBuf>,
}

/// Parses `--format`.
fn parse_format(s: &str) -> Result<Format, CliError> {
    match s.to_ascii_lowercase().as_str() {
        "json" => Ok(Format::Json),
        "ron" => Ok(Format::Ron),
        _ => {
            let hint = did_you_mean(s, &["json", "ron"])
                .map(|m| format!("; did you mean `{m}`?"))
                .unwrap_or_default();
            Err(CliError::input(format!(
                "unknown --format `{s}`: expected json or ron{hint}"
            )))
        }
    }
}

/// Runs `qmep state`.
pub(super) fn run(args: StateArgs) -> Result<(), CliError> {
    let format = match (&args.format, &args.out) {
        (Some(f), _) => parse_format(f)?,
        (None, Some(out)) => match Format::from_path(out) {
            Some(Format::Toml) => {
                return Err(CliError::input(format!(
                    "--out {}: state files are JSON or RON, not TOML",
                    out.display()
                )));
            }
            Some(f) => f,
            None => Format::Json,
        },
        (None, None) => Format::Json,
    };
    let st = match &args.load {
        Some(path) => {
            state::load(path)
                .map_err(|d| CliError::input(d.to_string()))?
                .state
        }
        None => build(&args)?,
    };
    emit(&st, format, args.pretty, args.out.as_ref())
}

/// Prepares, trains and captures a sample from the flags.
fn build(args: &StateArgs) -> Result<StateFile, CliError> {
    let params = args.model.params()?;
    let prep = args.model.preparation()?;
    let training = match (args.amp, args.cycles) {
        (None, None) => Training::default(),
        (None, Some(_)) => {
            return Err(CliError::input(
                "--cycles needs --amp (the training amplitude)",
            ));
        }
        (Some(a), c) => Training {
            amplitude: amplitude("--amp", a, &params)?,
            cycles: cycles("--cycles", c.unwrap_or(1))?,
        },
    };
    let phys = Physics::new(params)?;
    let seed = args.seed;
    let (mut lat, report) = prepare(&phys, seed, prep).map_err(|e| {
        with_context(
            e,
            format!("preparing the glass (--prep {})", args.model.prep_label()),
        )
    })?;
    let mut visited = Visited::new(&lat);
    // From here on the first Ctrl-C stops the training at its next tick (a second one ends the
    // process at once); before, during preparation, Ctrl-C simply ends it.
    let interrupt = Interrupt::install()
        .map_err(|e| CliError::run(format!("cannot install the Ctrl-C handler: {e}")))?;
    let (a, cycles) = (training.amplitude, training.cycles);
    let mut driver = CycleDriver::new(&lat, lat.scale().strain_to_fixed(a), Phase::In);
    let mut meter = Meter::unlimited().with_stop(interrupt.flag());
    let status = driver
        .run_steps_until(&mut lat, &mut visited, &mut meter, |d, _, _| {
            d.cycles() >= cycles
        })
        .map_err(|e| {
            let target = match driver.quarter() {
                0 => a,
                2 => -a,
                _ => 0.0,
            };
            let k = driver.cycles() + 1;
            with_context(e, format!("training cycle {k}, driving to strain {target}"))
        })?;
    if status == Status::Paused {
        return Err(CliError {
            message: format!(
                "interrupted during training cycle {} of {cycles}; nothing was written",
                driver.cycles() + 1
            ),
            code: EXIT_INTERRUPTED,
        });
    }
    state::capture(&mut lat, seed, prep, training, report, &visited)
        .map_err(|e| with_context(e, "reading the landscape".into()))
}

/// A model error with what was being done, keeping its exit code.
fn with_context(e: crate::model::ModelError, what: String) -> CliError {
    let base = CliError::from(e);
    CliError {
        message: format!("{what}: {}", base.message),
        code: base.code,
    }
}

/// Prints or saves the state.
fn emit(
    st: &StateFile,
    format: Format,
    pretty: bool,
    out: Option<&PathBuf>,
) -> Result<(), CliError> {
    if let Some(path) = out {
        return state::save_with(path, st, format, pretty).map_err(CliError::run);
    }
    let stdout = std::io::stdout();
    let mut w = PipeAware {
        inner: std::io::BufWriter::new(stdout.lock()),
        closed: false,
    };
    let r = state::write_with(&mut w, st, format, pretty)
        .and_then(|_| w.write_all(b"\n"))
        .and_then(|_| w.flush());
    match r {
        Ok(()) => Ok(()),
        // A closed pipe (`qmep state | head`) is not an error of ours.
        Err(_) if w.closed => Ok(()),
        Err(e) => Err(CliError::run(format!("cannot write the state: {e}"))),
    }
}

/// A writer that remembers whether the reader went away (the serializers' errors do not always
/// keep the io error kind).
struct PipeAware<W> {
    inner: W,
    closed: bool,
}

impl<W: Write> PipeAware<W> {
    fn note<T>(&mut self, r: std::io::Result<T>) -> std::io::Result<T> {
        if let Err(e) = &r
            && e.kind() == std::io::ErrorKind::BrokenPipe
        {
            self.closed = true;
        }
        r
    }
}

impl<W: Write> Write for PipeAware<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let r = self.inner.write(buf);
        self.note(r)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        let r = self.inner.flush();
        self.note(r)
    }
}
