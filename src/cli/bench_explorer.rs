//! `qmep bench explorer`: resident memory and frame time of the explorer after long runs, and its
//! simulation rate against the headless replay (see [`crate::tui::bench`]).

use clap::Args;

use super::CliError;
use crate::benchmark::engine::cpu_model;
use crate::tui::bench::{Options, Report, memory, rate};

/// Arguments of `qmep bench explorer`.
#[derive(Debug, Args)]
pub struct ExplorerArgs {
    /// Lattice side.
    #[arg(long, default_value_t = 32)]
    pub size: usize,
    /// Cycle counts at which memory and frame time are read, comma separated, increasing.
    #[arg(long, value_delimiter = ',', default_values_t = [1_000u64, 10_000, 100_000])]
    pub cycles: Vec<u64>,
    /// Training amplitude ε_T.
    #[arg(long, default_value_t = 0.04)]
    pub amplitude: f64,
    /// Landscape seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Frames rendered (120×40) at each count.
    #[arg(long, default_value_t = 15)]
    pub frames: usize,
    /// Cycles of the long step whose rate is compared with the replay's.
    #[arg(long, default_value_t = 5_000)]
    pub rate_cycles: u32,
    /// Rounds of the rate comparison (alternating which runs first).
    #[arg(long, default_value_t = 3)]
    pub rounds: usize,
    /// The explorer's frame rate.
    #[arg(long, default_value_t = 30)]
    pub fps: u32,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs `qmep bench explorer`.
pub(super) fn run(a: ExplorerArgs) -> Result<(), CliError> {
    if !(4..=256).contains(&a.size) {
        return Err(CliError::input("--size must be from 4 to 256"));
    }
    if a.cycles.is_empty() || a.cycles.windows(2).any(|w| w[0] >= w[1]) {
        return Err(CliError::input(
            "--cycles must be increasing counts, e.g. 1000,10000,100000",
        ));
    }
    if !(1..=60).contains(&a.fps) {
        return Err(CliError::input(format!(
            "--fps {}: expected 1 to 60",
            a.fps
        )));
    }
    if a.rate_cycles == 0 || a.frames == 0 || a.rounds == 0 {
        return Err(CliError::input(
            "--rate-cycles, --frames and --rounds must be at least 1",
        ));
    }
    crate::protocol::check_amplitude(
        "--amplitude",
        a.amplitude,
        crate::model::ModelParams::with_size(a.size).scale(),
    )
    .map_err(CliError::input)?;
    let o = Options {
        size: a.size,
        seed: a.seed,
        amplitude: a.amplitude,
        counts: a.cycles,
        frames: a.frames,
        rate_cycles: a.rate_cycles,
        rounds: a.rounds,
        fps: a.fps,
    };
    let json = a.json;
    let mem = memory(&o, |c| {
        if !json {
            errln!("  … {c} cycles");
        }
    })
    .map_err(CliError::run)?;
    let r = rate(&o).map_err(CliError::run)?;
    let report = Report {
        size: o.size,
        amplitude: o.amplitude,
        cpu: cpu_model(),
        memory: mem,
        rate: r,
    };
    if json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&report).map_err(CliError::run)?
        );
        return Ok(());
    }
    outln!(
        "# {}: explorer at {n}×{n}, ε_T = {}, frames 120×40",
        report.cpu,
        report.amplitude,
        n = report.size
    );
    outln!(
        "| cycles | resident MB | frame ms (median) | frame ms (worst) | loop points | avalanches kept / all |"
    );
    outln!("|---|---|---|---|---|---|");
    for m in &report.memory {
        outln!(
            "| {} | {:.1} | {:.2} | {:.2} | {} | {} / {} |",
            m.cycles,
            m.resident_mb,
            m.frame_ms,
            m.frame_max_ms,
            m.curve_points,
            m.avalanches_kept,
            m.avalanches
        );
    }
    let r = &report.rate;
    outln!(
        "rate: {} cycles in {:.3} s through the explorer ({} frames) vs {:.3} s replayed headless: {:.1} % of the replay's rate (medians of {} rounds)",
        r.cycles,
        r.explorer_s,
        r.frames,
        r.replay_s,
        100.0 * r.ratio,
        o.rounds
    );
    Ok(())
}
