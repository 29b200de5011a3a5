//! `qmep bench`: release-mode measurements of speed (and, later, accuracy).

use std::time::Duration;

use clap::{Args, Subcommand};

use super::CliError;
use crate::benchmark::engine::{EngineRow, Protocol, cpu_model, measure, pass_ns};
use crate::model::{Isa, IsaKind};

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
    /// Time and error of every approximation against the exact method on the same work.
    Accuracy(AccuracyArgs),
    /// Resident memory and frame time of the explorer after long runs, and its simulation rate
    /// against the headless replay.
    Explorer(super::bench_explorer::ExplorerArgs),
    /// Time to figure: a fixed fraction of fig2 at the paper's settings on all cores, wall and
    /// CPU time, optionally side by side with another qmep binary.
    Figure(super::bench_figure::FigureBenchArgs),
}

/// Arguments of `qmep bench accuracy`.
#[derive(Debug, Args)]
pub struct AccuracyArgs {
    /// Lattice side.
    #[arg(long, default_value_t = 16)]
    pub size: usize,
    /// Realizations of the reference ensemble.
    #[arg(long, default_value_t = 64)]
    pub realizations: usize,
    /// Cycle cap 𝒩_T of the reference.
    #[arg(long, default_value_t = 1000)]
    pub cycles: usize,
    /// Master seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Cutoff radii to try, comma separated.
    #[arg(long, value_delimiter = ',', default_values_t = [2.0f64, 4.0, 6.0])]
    pub cutoffs: Vec<f64>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Where to write the error-against-time plot (PNG).
    #[arg(long, default_value = "accuracy.png")]
    pub plot: std::path::PathBuf,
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
    #[arg(long, value_delimiter = ',', default_values_t = [16usize, 32, 64, 128, 256])]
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
    /// Keep the trailing minimum exactly after every slip instead of lazily (same results; to
    /// measure what the lazy bookkeeping saves).
    #[arg(long)]
    pub exact_trail: bool,
    /// Another qmep binary to measure side by side: both run this benchmark alternately
    /// (`--rounds` times each, the order flipping every round) and the medians and their
    /// ratios (this / other) are printed. The other binary gets the same --sizes, --seconds
    /// and --isa.
    #[arg(long, value_name = "OTHER_BINARY")]
    pub compare: Option<std::path::PathBuf>,
    /// Rounds of the side-by-side comparison.
    #[arg(long, default_value_t = 5)]
    pub rounds: usize,
}

/// Runs `qmep bench`.
pub(super) fn run(args: BenchArgs) -> Result<(), CliError> {
    match args.what {
        BenchWhat::Engine(a) => engine(a),
        BenchWhat::Pass(a) => pass(a),
        BenchWhat::Accuracy(a) => accuracy(a),
        BenchWhat::Explorer(a) => super::bench_explorer::run(a),
        BenchWhat::Figure(a) => super::bench_figure::run(a),
    }
}

fn engine(a: EngineArgs) -> Result<(), CliError> {
    if !(a.seconds.is_finite() && a.seconds > 0.0 && a.seconds <= 600.0) {
        return Err(CliError::input("--seconds must be in (0, 600]"));
    }
    let isa = match a.isa.as_deref() {
        None => Isa::detect(),
        Some(name) => {
            let kind = IsaKind::from_name(name).ok_or_else(|| {
                CliError::input(format!(
                    "unknown --isa {name}: expected portable, avx2 or avx512"
                ))
            })?;
            Isa::get(kind).ok_or_else(|| {
                CliError::input(format!(
                    "this processor cannot run the {} variant",
                    kind.name()
                ))
            })?
        }
    };
    if let Some(other) = &a.compare {
        return compare(&a, other);
    }
    let budget = Duration::from_secs_f64(a.seconds);
    let mut rows: Vec<EngineRow> = Vec::new();
    for &n in &a.sizes {
        for p in [Protocol::Monotonic, Protocol::Cycling] {
            rows.push(measure(n, p, budget, isa, !a.exact_trail)?);
        }
    }
    if a.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&rows).map_err(|e| CliError::run(e.to_string()))?
        );
    } else {
        outln!(
            "# {} ({} threads available), one thread",
            cpu_model(),
            rayon::current_num_threads()
        );
        outln!("| N | protocol | slips/s | ns/slip | pass |");
        outln!("|---|---|---|---|---|");
        for r in &rows {
            outln!(
                "| {} | {} | {:.3} M | {:.1} | {}{} |",
                r.size,
                r.protocol.name(),
                r.slips_per_sec / 1e6,
                r.ns_per_slip,
                r.isa,
                if r.lazy_trail { "" } else { ", exact trail" }
            );
        }
    }
    Ok(())
}

/// `bench engine --compare OTHER`: alternate runs of both binaries as subprocesses.
fn compare(a: &EngineArgs, other: &std::path::Path) -> Result<(), CliError> {
    if !(1..=100).contains(&a.rounds) {
        return Err(CliError::input("--rounds must be from 1 to 100"));
    }
    if a.exact_trail {
        return Err(CliError::input(
            "--exact-trail cannot be combined with --compare (older binaries may lack it)",
        ));
    }
    if !other.is_file() {
        return Err(CliError::input(format!(
            "--compare {}: no such file; give the path of another qmep binary",
            other.display()
        )));
    }
    let this = std::env::current_exe().map_err(|e| CliError::run(e.to_string()))?;
    let sizes: Vec<String> = a.sizes.iter().map(|n| n.to_string()).collect();
    let mut args = vec![
        "--sizes".to_string(),
        sizes.join(","),
        "--seconds".to_string(),
        a.seconds.to_string(),
    ];
    if let Some(isa) = &a.isa {
        args.extend(["--isa".to_string(), isa.clone()]);
    }
    let rows = crate::benchmark::compare::compare(&this, other, &args, a.rounds, |r, exe| {
        errln!("round {}/{}: {}", r + 1, a.rounds, exe.display())
    })
    .map_err(|e| CliError::run(e.0))?;
    if a.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&rows).map_err(|e| CliError::run(e.to_string()))?
        );
        return Ok(());
    }
    outln!(
        "# {} ({} threads available), one thread; medians of {} alternating rounds of \
         best-trial slips/s",
        cpu_model(),
        rayon::current_num_threads(),
        a.rounds
    );
    outln!("# this: {}", this.display());
    outln!("# other: {}", other.display());
    outln!("| N | protocol | other | this | this / other | one round's |");
    outln!("|---|---|---|---|---|---|");
    for r in &rows {
        outln!(
            "| {} | {} | {:.3} M | {:.3} M | {:.2} | {:.2}–{:.2} |",
            r.size,
            r.protocol,
            r.other / 1e6,
            r.this / 1e6,
            r.ratio,
            r.round_ratios.0,
            r.round_ratios.1
        );
    }
    Ok(())
}

fn pass(a: PassArgs) -> Result<(), CliError> {
    outln!(
        "# {}: ns per bare pass (best of 7 repeats), each from the cell the last one located",
        cpu_model()
    );
    outln!("| N | portable | avx2 | avx512 |");
    outln!("|---|---|---|---|");
    for &n in &a.sizes {
        if !(4..=1024).contains(&n) {
            return Err(CliError::input(format!("size {n} is outside 4..=1024")));
        }
        let reps = (4_000_000 / (n * n)).max(20);
        let cell = |kind: IsaKind| match Isa::get(kind) {
            Some(isa) => format!("{:.1}", pass_ns(n, isa, reps)),
            None => "n/a".into(),
        };
        outln!(
            "| {n} | {} | {} | {} |",
            cell(IsaKind::Portable),
            cell(IsaKind::Avx2),
            cell(IsaKind::Avx512)
        );
    }
    Ok(())
}

fn accuracy(a: AccuracyArgs) -> Result<(), CliError> {
    use crate::benchmark::accuracy::{AccuracySpec, Variant, run};
    use crate::report::plot::{Panel, Series, draw_png};
    if !(4..=256).contains(&a.size) {
        return Err(CliError::input("--size must be from 4 to 256"));
    }
    if a.realizations < 8 {
        return Err(CliError::input(
            "--realizations must be at least 8 (4 variants use a quarter of them)",
        ));
    }
    if a.cycles < 4 {
        return Err(CliError::input("--cycles must be at least 4"));
    }
    for &rc in &a.cutoffs {
        if !(rc.is_finite() && rc >= 1.0) {
            return Err(CliError::input(format!(
                "cutoff {rc}: expected a radius ≥ 1"
            )));
        }
    }
    let amps: Vec<f64> = (0..12).map(|k| 0.015 + 0.0075 * k as f64).collect();
    let readout_amps: Vec<f64> = (1..=12).map(|k| 0.01 * k as f64).collect();
    let spec = AccuracySpec {
        size: a.size,
        realizations: a.realizations,
        cycles: a.cycles,
        amps,
        readout_amps,
        seed: a.seed,
    };
    let mut variants = vec![Variant::Exact];
    variants.extend(a.cutoffs.iter().map(|&r| Variant::Cutoff(r)));
    variants.push(Variant::Realizations(a.realizations / 4));
    variants.push(Variant::Cycles(a.cycles / 10));
    variants.push(Variant::Preisach);
    let show = !a.json && std::io::IsTerminal::is_terminal(&std::io::stderr());
    let rep = run(
        &spec,
        &variants,
        &super::progress::Bar::new("realizations", show),
    )?;
    let series: Vec<Series> = rep
        .rows
        .iter()
        .filter(|r| r.error.is_none())
        .enumerate()
        .map(|(k, r)| {
            Series::line(r.label.clone(), vec![r.seconds], vec![r.dst_max_abs])
                .points()
                .colour(k)
        })
        .collect();
    let panel = Panel {
        name: "accuracy".into(),
        title: format!(
            "speed against error, {}x{} PA, {} realizations",
            a.size, a.size, a.realizations
        ),
        xlabel: "wall time (s)".into(),
        ylabel: "max |Δ mean d_st|".into(),
        series,
        log_y: false,
        ..Default::default()
    };
    draw_png(&a.plot, &panel).map_err(|e| CliError::run(e.to_string()))?;
    if a.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&rep).map_err(|e| CliError::run(e.to_string()))?
        );
        return Ok(());
    }
    let c = |x: Option<f64>| x.map(|v| format!("{v:.4}")).unwrap_or_else(|| "—".into());
    let inside = |x: Option<bool>| match x {
        Some(true) => "in CI",
        Some(false) => "outside",
        None => "—",
    };
    outln!(
        "# {}x{} PA, {} realizations, N_T = {}, seed {}; reference ε_hys = {} [{}, {}], ε_irr = {} [{}, {}]; mean sem of d_st = {:.4}",
        a.size,
        a.size,
        a.realizations,
        a.cycles,
        a.seed,
        c(rep.reference_hys.value),
        c(rep.reference_hys.lo),
        c(rep.reference_hys.hi),
        c(rep.reference_irr.value),
        c(rep.reference_irr.lo),
        c(rep.reference_irr.hi),
        rep.reference_sem
    );
    outln!(
        "| approximation | time (s) | speed-up | max abs Δd_st | mean abs Δd_st | max Δ / sem | ε_hys (Δ) | ε_irr (Δ) |"
    );
    outln!("|---|---|---|---|---|---|---|---|");
    for r in &rep.rows {
        if let Some(e) = &r.error {
            outln!(
                "| {} | {:.2} | {:.2} | failed: {} | | | | |",
                r.label,
                r.seconds,
                r.speedup,
                e
            );
            continue;
        }
        outln!(
            "| {} | {:.2} | {:.2}× | {:.4} | {:.4} | {:.1} | {} ({}, {}) | {} ({}, {}) |",
            r.label,
            r.seconds,
            r.speedup,
            r.dst_max_abs,
            r.dst_mean_abs,
            r.dst_max_in_sem,
            c(r.eps_hys.value),
            c(r.eps_hys.diff),
            inside(r.eps_hys.inside_ci),
            c(r.eps_irr.value),
            c(r.eps_irr.diff),
            inside(r.eps_irr.inside_ci),
        );
    }
    outln!("plot: {}", a.plot.display());
    Ok(())
}
