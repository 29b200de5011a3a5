//! `qmep replay FILE.ron`: re-run a scenario headless and check every checkpoint hash.

use std::path::PathBuf;

use clap::Args;

use super::CliError;
use crate::scenario::{Scenario, replay};

/// Arguments of `qmep replay`.
#[derive(Debug, Args, Default)]
pub struct ReplayArgs {
    /// Scenario files (RON) to replay.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Also print the notes of every step.
    #[arg(long, short)]
    pub verbose: bool,
    /// For scenario authors: run the steps and write the resulting checkpoint hashes into the
    /// file (one after every step), replacing the old ones.
    #[arg(long)]
    pub update: bool,
}

/// Runs `qmep replay`: exit 0 only when every hash of every file matches.
pub fn run(args: ReplayArgs) -> Result<(), CliError> {
    let mut failed = Vec::new();
    for f in &args.files {
        let mut sc = Scenario::load(f).map_err(CliError::input)?;
        if args.update {
            sc.checkpoints.clear();
            let mut s = crate::scenario::Session::new(sc.setup())
                .map_err(|e| CliError::input(e.to_string()))?;
            for (i, d) in sc.actions.iter().enumerate() {
                s.apply(*d).map_err(|e| {
                    CliError::run(format!(
                        "{}: step {} ({}): {e}",
                        f.display(),
                        i + 1,
                        d.step.label()
                    ))
                })?;
                if let Some(m) = s.take_message() {
                    println!("  step {}: {m}", i + 1);
                }
            }
            let rec = Scenario::record(&s, &sc.name, &sc.description, sc.captions.clone());
            sc.checkpoints = rec.checkpoints;
            sc.save(f).map_err(|e| CliError::run(e.to_string()))?;
            println!(
                "{}: wrote {} checkpoint hashes",
                f.display(),
                sc.checkpoints.len()
            );
        }
        let rep = replay(&sc).map_err(|e| CliError::run(format!("{}: {e}", f.display())))?;
        if args.verbose {
            for n in &rep.notes {
                println!("  {n}");
            }
        }
        match &rep.divergence {
            None => println!(
                "{}: ok, {} steps, {} of {} checkpoints match; {} cycles, {}, state {}",
                f.display(),
                rep.steps,
                rep.matched,
                sc.checkpoints.len(),
                rep.cycles,
                rep.cycle_state,
                rep.final_hash
            ),
            Some((step, want, got)) => {
                println!(
                    "{}: DIVERGED at step {step} ({}): expected state {want}, got {got}",
                    f.display(),
                    sc.actions[step - 1].step.label()
                );
                failed.push(f.display().to_string());
            }
        }
    }
    if failed.is_empty() {
        Ok(())
    } else {
        Err(CliError::run(format!(
            "replay diverged for {}",
            failed.join(", ")
        )))
    }
}
