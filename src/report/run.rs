//! A figure run: the ensemble of an experiment run through its journal, then its figures (CSV +
//! PNG per panel + summary.json) or one shard's results written. `qmep figure` runs it with its
//! progress bar and Ctrl-C; the Python package's `qmep.figure` with its callback and
//! KeyboardInterrupt; the work and the files are the same.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::figures;
use super::{WriteError, ensure_dir, write_json};
use crate::ensemble::experiment::{ExperimentSpec, Outcome, RunError, run_resumable};
use crate::ensemble::journal::{Journal, JournalError, is_journal_file, journal_name};
use crate::ensemble::{Progress, Shard};
use crate::io::Interrupt;
use crate::model::ModelError;
use crate::protocol::AmplitudeError;

/// What a shard file holds.
#[derive(Debug, Serialize, Deserialize)]
pub struct ShardFile {
    /// The figure (or "all").
    pub figure: String,
    /// Which shard.
    pub shard: Shard,
    /// Its results.
    pub outcome: Outcome,
}

/// One run of figures: the experiment, which shard of it, and where its files go.
#[derive(Debug, Clone)]
pub struct FigureRun {
    /// The figures to write from the outcome ([`figures::NAMES`]).
    pub names: Vec<&'static str>,
    /// What the run is called in its journal and shard file: the figure's name, or "all".
    pub label: String,
    /// The experiment.
    pub config: ExperimentSpec,
    /// The shard to run, whose results go to a shard file; None: all of it, and write the
    /// figures.
    pub shard: Option<Shard>,
    /// The output directory (created if needed): panels, summary.json, the journal.
    pub out: PathBuf,
    /// Discard the journal of an earlier, interrupted run of the same experiment first.
    pub fresh: bool,
}

/// What a figure run produced.
#[derive(Debug)]
pub enum Produced {
    /// The figures, written, each with its summary (its summary.json).
    Figures(Vec<(String, Value)>),
    /// One shard of the ensemble, written to this file (combine with `qmep merge`).
    Shard(PathBuf),
}

/// Why a figure run stopped without its files.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// The output directory cannot be created.
    #[error(transparent)]
    Directory(WriteError),
    /// An amplitude of the experiment is not a driving amplitude.
    #[error(transparent)]
    Amplitude(#[from] AmplitudeError),
    /// A realization failed.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The journal could not be opened, read or written.
    #[error(transparent)]
    Journal(#[from] JournalError),
    /// A result file could not be written.
    #[error(transparent)]
    Write(WriteError),
    /// Stopped by the stop flag; `done` of `total` realizations are in the journal `journal`,
    /// and the same run resumes from there.
    #[error("interrupted: {done} of {total} realizations are saved in {}", journal.display())]
    Interrupted {
        /// Realizations finished (in this run and earlier ones).
        done: usize,
        /// Realizations in the shard.
        total: usize,
        /// The journal that keeps them.
        journal: PathBuf,
    },
}

impl FigureRun {
    /// The shard run ([`Shard::WHOLE`] when not sharded).
    fn part(&self) -> Shard {
        self.shard.unwrap_or(Shard::WHOLE)
    }

    /// The journal of this run in its output directory.
    pub fn journal_path(&self) -> PathBuf {
        self.out
            .join(journal_name(&self.label, &self.config, self.part()))
    }

    /// Runs the ensemble, reporting to `progress`: the realizations that an earlier,
    /// interrupted run of the same experiment journaled are read back instead of recomputed,
    /// each new one is journaled as it finishes, and once `stop` is set no new one starts (the
    /// running ones finish) and the run returns [`FigureError::Interrupted`]. Notes (a resumed
    /// journal, journals of other experiments) go to `note`. Returns the outcome with its
    /// journal, to remove once the results are written: the journal stays inside the library
    /// ([`FigureRun::run`], [`super::calibration::Calibration::run`]).
    pub(crate) fn ensemble(
        &self,
        progress: &dyn Progress,
        stop: &Interrupt,
        note: &dyn Fn(&str),
    ) -> Result<(Outcome, Journal), FigureError> {
        ensure_dir(&self.out).map_err(FigureError::Directory)?;
        let path = self.journal_path();
        if self.fresh {
            match std::fs::remove_file(&path) {
                Ok(()) => note(&format!("--fresh: discarded {}", path.display())),
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(source) => {
                    return Err(FigureError::Journal(JournalError::Io {
                        path,
                        what: "discarding the journal (--fresh)",
                        source,
                    }));
                }
            }
        }
        note_other_journals(&self.out, &path, note);
        let shard = self.part();
        let (journal, done) = Journal::open(&path, &self.label, &self.config, shard)?;
        let total = shard.range(self.config.realizations).len();
        if !done.is_empty() {
            note(&format!(
                "resuming from {}: {} of {total} realizations already finished",
                path.display(),
                done.len()
            ));
        }
        match run_resumable(&self.config, shard, progress, Some((&journal, done)), stop) {
            Ok(o) => Ok((o, journal)),
            Err(RunError::Interrupted { done, total }) => Err(FigureError::Interrupted {
                done,
                total,
                journal: path,
            }),
            Err(RunError::Model(e)) => Err(e.into()),
            Err(RunError::Amplitude(e)) => Err(e.into()),
            Err(RunError::Journal(e)) => Err(e.into()),
        }
    }

    /// Runs it (`FigureRun::ensemble`), then writes the figures, or the shard file of a
    /// sharded run, and removes the journal. The files written are noted to `note`.
    pub fn run(
        &self,
        progress: &dyn Progress,
        stop: &Interrupt,
        note: &dyn Fn(&str),
    ) -> Result<Produced, FigureError> {
        let (o, journal) = self.ensemble(progress, stop, note)?;
        let produced = match self.shard {
            None => Produced::Figures(write_figures(&self.names, &o, &self.out, note)?),
            Some(shard) => {
                let file = self
                    .out
                    .join(format!("shard-{}-of-{}.json", shard.index, shard.count));
                let f = ShardFile {
                    figure: self.label.clone(),
                    shard,
                    outcome: o,
                };
                write_json(&file, &f).map_err(FigureError::Write)?;
                note(&format!("wrote {}", file.display()));
                Produced::Shard(file)
            }
        };
        journal.remove()?;
        Ok(produced)
    }
}

/// A sweep over model variants (`qmep figure calibration`, `qmep figure scorecard`): each
/// variant's ensemble runs in turn through its own journal, labelled `label`, in `out` (as
/// `FigureRun::ensemble`: resumed, journaled, stopped at `stop`), announced first to
/// `announce`; its outcome goes to `done`, which writes the sweep's files so far, and only then
/// is its journal removed. So a long sweep leaves its finished variants behind, and a rerun
/// resumes the one it stopped in.
#[allow(clippy::too_many_arguments)]
pub fn sweep(
    label: &str,
    variants: &[(String, ExperimentSpec)],
    out: &Path,
    fresh: bool,
    progress: &dyn Progress,
    stop: &Interrupt,
    note: &dyn Fn(&str),
    announce: &dyn Fn(&str, &ExperimentSpec),
    mut done: impl FnMut(&str, Outcome) -> Result<(), FigureError>,
) -> Result<(), FigureError> {
    ensure_dir(out).map_err(FigureError::Directory)?;
    for (spec, config) in variants {
        announce(spec, config);
        let run = FigureRun {
            names: Vec::new(),
            label: label.into(),
            config: config.clone(),
            shard: None,
            out: out.to_path_buf(),
            fresh,
        };
        let (o, journal) = run.ensemble(progress, stop, note)?;
        done(spec, o)?;
        journal.remove()?;
    }
    Ok(())
}

/// Writes the figures `names` from a complete outcome into `out` (a subdirectory per figure
/// when there are several); returns each figure's summary (its summary.json).
pub fn write_figures(
    names: &[&str],
    o: &Outcome,
    out: &Path,
    note: &dyn Fn(&str),
) -> Result<Vec<(String, Value)>, FigureError> {
    ensure_dir(out).map_err(FigureError::Directory)?;
    let mut summaries = Vec::with_capacity(names.len());
    for n in names {
        let dir = if names.len() > 1 {
            out.join(n)
        } else {
            out.to_path_buf()
        };
        ensure_dir(&dir).map_err(FigureError::Directory)?;
        let s = figures::write_figure(n, o, &dir).map_err(FigureError::Write)?;
        note(&format!(
            "{n}: wrote {} (eps_hys {}, eps_irr {})",
            dir.display(),
            s["eps_hys"]["value"],
            s["eps_irr"]["value"]
        ));
        summaries.push((n.to_string(), s));
    }
    Ok(summaries)
}

/// Journals of other experiments in the same directory are left alone, but said, so that a user
/// who changed a flag knows why the run did not resume.
fn note_other_journals(dir: &Path, mine: &Path, note: &dyn Fn(&str)) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for p in rd.filter_map(|e| e.ok().map(|e| e.path())) {
        if is_journal_file(&p) && p != mine {
            note(&format!(
                "note: {} is the journal of another experiment (other flags); it is left alone",
                p.display()
            ));
        }
    }
}
