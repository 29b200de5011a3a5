//! `qmep replay FILE.ron`: re-run a scenario headless and check every checkpoint, from the
//! prepared glass (checkpoint 0) on.

use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use super::CliError;
use crate::scenario::replay::{ReplayReport, Verdict, record_all};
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
    /// For scenario authors: run the steps and write the resulting checkpoints into the file
    /// (the prepared glass and one after every step, each with its hash, strain, slips, cycles,
    /// training state and cell digest), replacing the old ones.
    #[arg(long)]
    pub update: bool,
    /// Print the reports as JSON (one object per file) instead of text.
    #[arg(long)]
    pub json: bool,
    /// Exit 0 for a file without checkpoints (its replay proves nothing; by default that is a
    /// failure).
    #[arg(long)]
    pub allow_unverified: bool,
}

/// One file's report, as `--json` prints it.
#[derive(Serialize)]
struct FileReport<'a> {
    file: String,
    verdict: Verdict,
    summary: String,
    #[serde(flatten)]
    report: &'a ReplayReport,
}

/// Runs `qmep replay`: exit 0 only when every checkpoint of every file matches (and every file
/// has checkpoints, unless `--allow-unverified`).
pub(super) fn run(args: ReplayArgs) -> Result<(), CliError> {
    let mut diverged = Vec::new();
    let mut unverified = Vec::new();
    let mut reports = Vec::new();
    for f in &args.files {
        let name = f.display().to_string();
        let mut sc = Scenario::load(f).map_err(CliError::input)?;
        if args.update {
            let notes = record_all(&mut sc).map_err(|e| CliError::run(format!("{name}: {e}")))?;
            if !args.json {
                for n in &notes {
                    outln!("  {n}");
                }
            }
            sc.save(f).map_err(CliError::run)?;
            if !args.json {
                let b = sc.compare.as_ref().map_or(0, |b| b.checkpoints.len());
                outln!("{name}: wrote {} checkpoints", sc.checkpoints.len() + b);
            }
        }
        let rep = replay(&sc).map_err(|e| CliError::run(format!("{name}: {e}")))?;
        match rep.verdict() {
            Verdict::Diverged => diverged.push(name.clone()),
            Verdict::Unverified if !args.allow_unverified => unverified.push(name.clone()),
            _ => {}
        }
        if args.json {
            reports.push((name, rep));
        } else {
            if args.verbose {
                for n in &rep.notes {
                    outln!("  {n}");
                }
                for n in rep.compare.iter().flat_map(|b| &b.notes) {
                    outln!("  glass B {n}");
                }
            }
            outln!("{name}: {}", rep.summary());
        }
    }
    if args.json {
        let out: Vec<FileReport> = reports
            .iter()
            .map(|(file, r)| FileReport {
                file: file.clone(),
                verdict: r.verdict(),
                summary: r.summary(),
                report: r,
            })
            .collect();
        outln!(
            "{}",
            serde_json::to_string_pretty(&out).map_err(CliError::run)?
        );
    }
    let mut why = Vec::new();
    if !diverged.is_empty() {
        why.push(format!("replay diverged for {}", diverged.join(", ")));
    }
    if !unverified.is_empty() {
        why.push(format!(
            "no checkpoints, nothing verified, in {} (write them with qmep replay --update, or pass --allow-unverified)",
            unverified.join(", ")
        ));
    }
    if why.is_empty() {
        Ok(())
    } else {
        Err(CliError::run(why.join("; ")))
    }
}
