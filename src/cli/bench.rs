//! `qmep bench`: release-mode measurements of speed (and, later, accuracy).

use std::time::Duration;

use clap::{Args, Subcommand};

use super::CliError;
use crate::benchmark::engine::{EngineRow, Protocol, cpu_model, measure, pass_ns};
use crate::model::pass::Isa;

/// Arguments of `qmep bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// What to measure.
    #[command(subcommand)]
    pub what: BenchWhat,
}

/// The benchmarks.
#[derive(Debug, Subcommand)]
pub enum BenchWhat {
    /// Slips per second of the bare engine (one thread).
    Engine(EngineArgs),
    /// Nanoseconds of the bare slip pass (update + minima), every compiled variant.
    Pass(PassArgs),
}

/// Arguments of `qmep bench pass`.
#[derive(Debug, Args)]
pub struct PassArgs {
    /// Lattice sizes, comma separated.
    #[arg(long, value_delimiter = ',', default_values_t = [16usize, 32, 64, 128, 256])]
    pub sizes: Vec<usize>,
}

/// Arguments of `qmep bench engine`.
#[derive(Debug, Args)]
pub struct EngineArgs {
    /// Lattice sizes, comma separated.
    #[arg(long, value_delimiter = ',', default_values_t = [16usize, 64, 256])]
    pub sizes: Vec<usize>,
    /// Wall-time budget per measurement, seconds.
    #[arg(long, default_value_t = 1.0)]
    pub seconds: f64,
    /// Force a compiled variant of the slip pass: portable, avx2, avx512 (default: best).
    #[arg(long)]
    pub isa: Option<String>,
    /// Print a JSON array instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs `qmep bench`.
pub fn run(args: BenchArgs) -> Result<(), CliError> {
    match args.what {
        BenchWhat::Engine(a) => engine(a),
        BenchWhat::Pass(a) => pass(a),
    }
}

fn engine(a: EngineArgs) -> Result<(), CliError> {
    if !(a.seconds.is_finite() && a.seconds > 0.0 && a.seconds <= 600.0) {
        return Err(CliError::input("--seconds must be in (0, 600]"));
    }
    let isa = match a.isa.as_deref() {
        None => Isa::detect(),
        Some("portable") => Isa::Portable,
        Some("avx2") => Isa::Avx2,
        Some("avx512") => Isa::Avx512,
        Some(o) => {
            return Err(CliError::input(format!(
                "unknown --isa {o}: expected portable, avx2 or avx512"
            )));
        }
    };
    if !isa.supported() {
        return Err(CliError::input(format!(
            "this processor cannot run the {} variant",
            isa.name()
        )));
    }
    let budget = Duration::from_secs_f64(a.seconds);
    let mut rows: Vec<EngineRow> = Vec::new();
    for &n in &a.sizes {
        for p in [Protocol::Monotonic, Protocol::Cycling] {
            rows.push(measure(n, p, budget, isa)?);
        }
    }
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&rows).map_err(|e| CliError::run(e.to_string()))?
        );
    } else {
        println!(
            "# {} ({} threads available), one thread",
            cpu_model(),
            rayon::current_num_threads()
        );
        println!("| N | protocol | slips/s | ns/slip | pass |");
        println!("|---|---|---|---|---|");
        for r in &rows {
            println!(
                "| {} | {} | {:.3} M | {:.1} | {} |",
                r.size,
                r.protocol.name(),
                r.slips_per_sec / 1e6,
                r.ns_per_slip,
                r.isa
            );
        }
    }
    Ok(())
}

fn pass(a: PassArgs) -> Result<(), CliError> {
    println!("# {}: ns per bare pass (best of 7 repeats)", cpu_model());
    println!("| N | portable | avx2 | avx512 |");
    println!("|---|---|---|---|");
    for &n in &a.sizes {
        if !(4..=1024).contains(&n) {
            return Err(CliError::input(format!("size {n} is outside 4..=1024")));
        }
        let reps = (4_000_000 / (n * n)).max(20);
        let cell = |isa: Isa| {
            if isa.supported() {
                format!("{:.1}", pass_ns(n, isa, reps))
            } else {
                "n/a".into()
            }
        };
        println!(
            "| {n} | {} | {} | {} |",
            cell(Isa::Portable),
            cell(Isa::Avx2),
            cell(Isa::Avx512)
        );
    }
    Ok(())
}
