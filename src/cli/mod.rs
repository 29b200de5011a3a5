//! The command line: one file per subcommand, each a thin layer over the library.

use clap::{Parser, Subcommand};

/// `eprintln!` for diagnostics (progress lines, "wrote FILE", warnings): a write to a stderr
/// whose reader has gone is dropped instead of panicking, so a long run whose log pipe closed
/// (`qmep merge … 2>&1 | head -2`) still finishes and writes its results.
macro_rules! errln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

/// `println!` for command output: a reader that goes away (`qmep replay -v FILE | head`) ends
/// the command quietly with exit code 0 instead of the panic `println!` raises on a broken pipe;
/// any other failure to write stdout is reported and exits with 1.
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        if let Err(e) = writeln!(std::io::stdout(), $($arg)*) {
            $crate::cli::stdout_failed(e);
        }
    }};
}

mod bench;
mod bench_explorer;
mod bench_figure;
pub mod figure;
mod graph;
mod merge;
pub mod model_args;
mod progress;
mod replay;
mod scorecard;
mod state;
mod train;
mod tui;
pub mod validate;

/// qmep: memory formation under cyclic shear in the quenched mesoscopic elasto-plastic model.
///
/// With no subcommand, opens the terminal explorer on the default scenario.
#[derive(Debug, Parser)]
#[command(name = "qmep", version, about, long_about = None)]
pub struct Cli {
    /// What to do (default: the explorer).
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Open the terminal explorer, optionally on a saved scenario.
    Tui(tui::TuiArgs),
    /// Print the state of a prepared (and optionally trained) sample.
    #[command(
        after_help = "The state file, field by field, and what loading checks: \
                            docs/state-format.md"
    )]
    State(state::StateArgs),
    /// Train a sample and report its limit cycle.
    Train(train::TrainArgs),
    /// Regenerate a figure of the paper (data, plots, summary).
    Figure(figure::FigureArgs),
    /// Combine ensemble shards.
    Merge(merge::MergeArgs),
    /// Re-run a scenario headless and check its checkpoint hashes.
    Replay(replay::ReplayArgs),
    /// Build and analyse the transition graph of mesostates.
    Graph(graph::GraphArgs),
    /// Measure speed (and accuracy).
    Bench(bench::BenchArgs),
}

/// A failure that ends the program with a message and a non-zero exit code.
#[derive(Debug)]
pub struct CliError {
    /// What to print.
    pub message: String,
    /// Exit code (2 for bad input, 1 for a failed run).
    pub code: i32,
}

impl CliError {
    /// Bad input from the user (exit code 2): a message or an error.
    pub fn input(msg: impl std::fmt::Display) -> Self {
        CliError {
            message: msg.to_string(),
            code: 2,
        }
    }

    /// A run that failed (exit code 1): a message or an error.
    pub fn run(msg: impl std::fmt::Display) -> Self {
        CliError {
            message: msg.to_string(),
            code: 1,
        }
    }
}

impl From<crate::model::ModelError> for CliError {
    fn from(e: crate::model::ModelError) -> Self {
        match e {
            crate::model::ModelError::InvalidParameter { .. }
            | crate::model::ModelError::StrainOutOfRange { .. } => CliError::input(e.to_string()),
            _ => CliError::run(e.to_string()),
        }
    }
}

impl From<crate::protocol::ProtocolError> for CliError {
    fn from(e: crate::protocol::ProtocolError) -> Self {
        match e {
            crate::protocol::ProtocolError::Model(m) => m.into(),
            crate::protocol::ProtocolError::Amplitude(a) => CliError::input(a.to_string()),
        }
    }
}

impl From<crate::ensemble::experiment::RunError> for CliError {
    fn from(e: crate::ensemble::experiment::RunError) -> Self {
        use crate::ensemble::experiment::RunError;
        match e {
            RunError::Model(m) => m.into(),
            RunError::Amplitude(a) => CliError::input(a.to_string()),
            other => CliError::run(other.to_string()),
        }
    }
}

/// Runs the parsed command line.
pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        None => tui::run(tui::TuiArgs::default()),
        Some(Command::Tui(a)) => tui::run(a),
        Some(Command::State(a)) => state::run(a),
        Some(Command::Train(a)) => train::run(a),
        Some(Command::Figure(a)) => figure::run(a),
        Some(Command::Merge(a)) => merge::run(a),
        Some(Command::Replay(a)) => replay::run(a),
        Some(Command::Graph(a)) => graph::run(a),
        Some(Command::Bench(a)) => bench::run(a),
    }
}

/// Ends the process after a failed write to stdout: quietly with 0 when the reader is gone (a
/// pipe into `head`), else with the error and exit code 1.
pub fn stdout_failed(e: std::io::Error) -> ! {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        std::process::exit(0);
    }
    errln!("qmep: cannot write the output: {e}");
    std::process::exit(1);
}
