//! `qmep bench figure`: time to figure, a fixed fraction of fig2 at the paper's settings, this
//! binary alone or side by side with another (see [`crate::benchmark::figure`]).

use clap::Args;

use super::CliError;
use crate::benchmark::engine::cpu_model;
use crate::benchmark::figure::{CYCLES, FULL, Fraction, Report, measure};

/// Arguments of `qmep bench figure`.
#[derive(Debug, Args)]
pub struct FigureBenchArgs {
    /// Glasses of the fraction: the first R of fig2's 1000 (each is trained at fig2's 25
    /// amplitudes for up to 10⁴ cycles, about 10 CPU s per glass on a 2020s core).
    #[arg(long, default_value_t = 8)]
    pub realizations: usize,
    /// Another qmep binary to run the same fraction side by side (any version with `figure
    /// fig2`): runs alternate, the order flipping every round; the files whose figure data
    /// differ between the two binaries are listed, and two runs of one binary that differ are
    /// an error.
    #[arg(long, value_name = "OTHER_BINARY")]
    pub compare: Option<std::path::PathBuf>,
    /// Rounds (runs of each binary).
    #[arg(long, default_value_t = 1)]
    pub rounds: usize,
    /// Worker threads of every run (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// The training budget of every run: the paper's 10⁴ for the time to figure; fewer only to
    /// test the benchmark itself.
    #[arg(long, default_value_t = CYCLES, hide = true)]
    pub cycles: usize,
}

/// Runs `qmep bench figure`.
pub(super) fn run(a: FigureBenchArgs) -> Result<(), CliError> {
    if !(1..=FULL).contains(&a.realizations) {
        return Err(CliError::input(format!(
            "--realizations {}: expected 1 to {FULL}",
            a.realizations
        )));
    }
    if !(1..=100).contains(&a.rounds) {
        return Err(CliError::input("--rounds must be from 1 to 100"));
    }
    if a.threads == Some(0) {
        return Err(CliError::input("--threads must be at least 1"));
    }
    if a.cycles == 0 {
        return Err(CliError::input("--cycles must be at least 1"));
    }
    let this = std::env::current_exe().map_err(|e| CliError::run(e.to_string()))?;
    let mut binaries = vec![this];
    if let Some(other) = &a.compare {
        if !other.is_file() {
            return Err(CliError::input(format!(
                "--compare {}: no such file; give the path of another qmep binary",
                other.display()
            )));
        }
        binaries.push(other.clone());
    }
    let work = scratch_dir()?;
    let fraction = Fraction {
        realizations: a.realizations,
        cycles: a.cycles,
        threads: a.threads,
    };
    let rep = measure(&binaries, fraction, a.rounds, work.path(), |line| {
        errln!("{line}")
    })
    .map_err(|e| CliError::run(e.0))?;
    if a.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&rep).map_err(|e| CliError::run(e.to_string()))?
        );
    } else {
        print_table(&rep);
    }
    if !rep.repeatable {
        return Err(CliError::run(format!(
            "two runs of one binary wrote different figure data: {}",
            rep.difference.as_deref().unwrap_or("?")
        )));
    }
    Ok(())
}

/// A scratch directory beside the system's temporary files, removed on return.
fn scratch_dir() -> Result<ScratchDir, CliError> {
    let base = std::env::temp_dir().join(format!("qmep-bench-figure-{}", std::process::id()));
    std::fs::create_dir_all(&base).map_err(|e| {
        CliError::run(format!(
            "cannot create the scratch directory {}: {e}",
            base.display()
        ))
    })?;
    Ok(ScratchDir(base))
}

/// A directory deleted when dropped.
struct ScratchDir(std::path::PathBuf);

impl ScratchDir {
    fn path(&self) -> &std::path::Path {
        &self.0
    }
}

impl Drop for ScratchDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn print_table(rep: &Report) {
    let f = rep.fraction;
    let threads = f.threads.map(|t| t.to_string()).unwrap_or_else(|| {
        let n = std::thread::available_parallelism().map_or(1, |n| n.get());
        format!("all {n}")
    });
    outln!(
        "# {}, {threads} threads; fig2 fraction: {} of its {FULL} glasses",
        cpu_model(),
        f.realizations
    );
    if f.cycles != CYCLES {
        outln!(
            "# NOT the time to figure: {} cycles instead of the paper's {CYCLES}",
            f.cycles
        );
    }
    outln!("# each run: {}", rep.command);
    for (k, b) in rep.binaries.iter().enumerate() {
        outln!("# {}: {}", ["this", "other"][k], b.display());
    }
    outln!("| round | binary | wall s | CPU s |");
    outln!("|---|---|---|---|");
    for r in &rep.runs {
        outln!(
            "| {} | {} | {:.1} | {:.1} |",
            r.round + 1,
            ["this", "other"][r.binary],
            r.wall,
            r.cpu
        );
    }
    let scale = FULL as f64 / f.realizations as f64;
    for (k, (w, c)) in rep.medians.iter().enumerate() {
        let whole = if f.cycles == CYCLES {
            format!(
                "; fig2 at {FULL} glasses ≈ {:.0} min wall, {:.2} CPU h",
                w * scale / 60.0,
                c * scale / 3600.0
            )
        } else {
            String::new()
        };
        outln!(
            "median {}: wall {w:.1} s, CPU {c:.1} s{whole}",
            ["this", "other"][k]
        );
    }
    if let (Some((w, c)), Some(((wl, wh), (cl, ch)))) = (rep.ratios(), rep.round_ratios()) {
        outln!(
            "other / this: wall {w:.2}× (one round's {wl:.2}–{wh:.2}), CPU {c:.2}× (one \
             round's {cl:.2}–{ch:.2})"
        );
    }
    if !rep.repeatable {
        outln!("figure data: DIFFER between runs of one binary (not repeatable)");
    } else if rep.binaries.len() < 2 {
        outln!("figure data: the same in every run");
    } else if rep.differ_between.is_empty() {
        outln!("figure data: identical in every run of both binaries");
    } else {
        outln!(
            "figure data: each binary repeats itself; the two differ in {} (a change of the \
             figure's analysis between the versions?)",
            rep.differ_between.join(", ")
        );
    }
}
