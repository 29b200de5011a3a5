//! Merging the shard files of one sharded figure run (`qmep merge`) into exactly the figure of
//! the unsharded run. With `partial`, the shards finished so far of a long run: when they hold
//! its first R realizations, the figure is the one `--realizations R` writes (each realization's
//! glass depends only on the master seed and its index, and the pooled read-out sums are exact),
//! so a run can be looked at, and cited at R, long before it ends.

use std::path::{Path, PathBuf};

use super::figures::{BEYOND_NAMES, NAMES};
use super::run::{FigureError, Produced, ShardFile, write_figures};
use crate::ensemble::experiment::{MergeError, Outcome, merge};
use crate::ensemble::project::{ProjectError, project};

/// Why shard files cannot be merged.
#[derive(Debug, thiserror::Error)]
pub enum ShardsError {
    /// A file could not be read.
    #[error("cannot read shard {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A file is not a shard file.
    #[error("{} is not a qmep shard file: {source}", path.display())]
    NotAShard {
        /// The file.
        path: PathBuf,
        /// What the JSON reader said.
        source: serde_json::Error,
    },
    /// The shards are of a figure this binary does not draw.
    #[error(
        "the shards are of figure {figure:?}, which this qmep does not know; merge them with \
         the qmep that wrote them"
    )]
    UnknownFigure {
        /// The shards' figure.
        figure: String,
    },
    /// Shards of different figures.
    #[error("{} is a shard of figure {figure}, the others of {others}", path.display())]
    OtherFigure {
        /// The file.
        path: PathBuf,
        /// Its figure.
        figure: String,
        /// The figure of the files before it.
        others: String,
    },
    /// Shards of different splits.
    #[error("{} belongs to a split into {count} shards, the others to {others}", path.display())]
    OtherSplit {
        /// The file.
        path: PathBuf,
        /// Its number of shards.
        count: usize,
        /// That of the files before it.
        others: usize,
    },
    /// `--figure NAME`, but no file is a shard of that figure.
    #[error(
        "--figure {figure}: none of the files is a shard of {figure}; give at least one (the \
         other shards are seen as shards of its experiment), or leave out --figure"
    )]
    NoShardOf {
        /// The figure asked for.
        figure: String,
    },
    /// `--figure NAME`, and a shard of another run does not contain that figure's experiment.
    #[error(
        "{} (a shard of {figure}) cannot count toward the run of {target}: {source}",
        path.display()
    )]
    Project {
        /// The file.
        path: PathBuf,
        /// Its figure.
        figure: String,
        /// The figure asked for.
        target: String,
        /// What differs.
        source: ProjectError,
    },
    /// The outcomes cannot be combined (another experiment, a realization twice, none).
    #[error(transparent)]
    Merge(#[from] MergeError),
    /// `partial`, but a realization before the last one given is missing.
    #[error(
        "--partial needs the first realizations of the run without a gap, but realization {0} \
         is missing: give the shards K = 1, 2, ... in a row"
    )]
    Gap(usize),
    /// Not every realization of the run is there.
    #[error(
        "{missing} of {total} realizations are missing: give every shard (K = 1..{count}), or \
         --partial for the first shards of a run that is not finished"
    )]
    Missing {
        /// Realizations missing.
        missing: usize,
        /// Realizations of the run.
        total: usize,
        /// Shards of the split.
        count: usize,
    },
    /// The figures could not be written.
    #[error(transparent)]
    Figure(#[from] FigureError),
}

/// The shard files `files` combined: the figure they are shards of ("all" for every figure)
/// and the outcome of the whole run, or with `partial` of its first realizations (the first
/// shards of a run that is not finished; a note says how many).
///
/// With `only = Some(name)`, the files of other runs count toward the run of figure `name`:
/// each is [`project`]ed onto the experiment of the `name` shards among the files (at least one),
/// which it must contain (the same glasses trained the same way; see
/// [`crate::ensemble::project`]). So the shards of a `figure all` run at 300 glasses give the
/// first 300 realizations of a fig2 run at 1000.
pub fn combine(
    files: &[PathBuf],
    partial: bool,
    only: Option<&str>,
    note: &dyn Fn(&str),
) -> Result<(String, Outcome), ShardsError> {
    let mut direct = Vec::new();
    let mut others = Vec::new();
    let mut figure: Option<String> = None;
    let mut count = None;
    for p in files {
        let txt = std::fs::read_to_string(p).map_err(|source| ShardsError::Read {
            path: p.clone(),
            source,
        })?;
        let f: ShardFile = serde_json::from_str(&txt).map_err(|source| ShardsError::NotAShard {
            path: p.clone(),
            source,
        })?;
        if only.is_some_and(|n| n != f.figure) {
            others.push((p.clone(), f));
            continue;
        }
        if let Some(others) = figure.as_ref().filter(|g| **g != f.figure) {
            return Err(ShardsError::OtherFigure {
                path: p.clone(),
                figure: f.figure,
                others: others.clone(),
            });
        }
        if let Some(others) = count.filter(|c| *c != f.shard.count) {
            return Err(ShardsError::OtherSplit {
                path: p.clone(),
                count: f.shard.count,
                others,
            });
        }
        figure = Some(f.figure);
        count = Some(f.shard.count);
        direct.push(f.outcome);
    }
    if let Some(name) = only {
        let Some(target) = direct.first().map(|o| o.config.clone()) else {
            return Err(ShardsError::NoShardOf {
                figure: name.to_string(),
            });
        };
        for (path, f) in others {
            let seen = project(&f.outcome, &target).map_err(|source| ShardsError::Project {
                path: path.clone(),
                figure: f.figure.clone(),
                target: name.to_string(),
                source,
            })?;
            note(&format!(
                "{}: {} realizations of the {} run count toward {name}",
                path.display(),
                seen.records.len(),
                f.figure
            ));
            direct.push(seen);
        }
    }
    let mut o = merge(direct)?;
    if partial {
        let first = o.records.len();
        if let Some(gap) = (first == 0)
            .then_some(0)
            .or_else(|| o.records.iter().enumerate().position(|(k, r)| r.index != k))
        {
            return Err(ShardsError::Gap(gap));
        }
        if first < o.config.realizations {
            note(&format!(
                "partial merge: the first {first} of {} realizations (the figure of \
                 --realizations {first})",
                o.config.realizations
            ));
        }
        o.config.realizations = first;
    }
    if !o.is_complete() {
        let have: Vec<usize> = o.records.iter().map(|r| r.index).collect();
        let missing = (0..o.config.realizations)
            .filter(|k| !have.contains(k))
            .count();
        return Err(ShardsError::Missing {
            missing,
            total: o.config.realizations,
            count: count.unwrap_or(0),
        });
    }
    Ok((figure.unwrap_or_default(), o))
}

/// [`combine`]s the shard files (with `only`, onto that figure's run) and writes the figure(s)
/// they are shards of into `out`, as the unsharded run would have; the files written are noted
/// to `note`.
pub fn merge_into(
    files: &[PathBuf],
    partial: bool,
    only: Option<&str>,
    out: &Path,
    note: &dyn Fn(&str),
) -> Result<Produced, ShardsError> {
    let (figure, o) = combine(files, partial, only, note)?;
    let names: Vec<&str> = if figure == "all" {
        NAMES.to_vec()
    } else {
        NAMES
            .iter()
            .chain(&BEYOND_NAMES)
            .copied()
            .filter(|n| *n == figure)
            .collect()
    };
    if names.is_empty() {
        return Err(ShardsError::UnknownFigure { figure });
    }
    Ok(Produced::Figures(write_figures(&names, &o, out, note)?))
}
