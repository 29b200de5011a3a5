//! The journal of a long ensemble run: one line per finished realization, appended and flushed to
//! disk as soon as it finishes, so a run stopped by Ctrl-C, a kill or a crash resumes where it
//! stopped instead of starting over.
//!
//! Why a journal and not one file per realization: a single append-only file keeps the output
//! directory readable, and a line is the natural unit of an interrupted append. The only damage a
//! kill can do is a truncated last line, which [`Journal::open`] recognizes (no final newline)
//! and drops; every line before it was flushed with `fsync` and is kept.
//!
//! The format is JSON lines. The first line is a header naming the experiment (its label, shard
//! and full [`ExperimentSpec`]); each further line holds one realization's [`Record`] and its pooled
//! counts. A journal is only resumed by the experiment it was written for: its file name carries a
//! hash of the header, and the header itself is compared in full.

use std::collections::BTreeMap;
use std::fmt;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use super::Shard;
use super::record::{Pool, Record};
use super::spec::ExperimentSpec;

/// Version of the journal format.
pub const JOURNAL_VERSION: u32 = 1;

/// The first line of a journal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Header {
    qmep_journal: u32,
    label: String,
    shard: Shard,
    config: ExperimentSpec,
}

/// One finished realization.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Entry {
    /// Its record.
    pub record: Record,
    /// Its pooled counts, one per training amplitude.
    pub pools: Vec<Pool>,
}

/// A journal that cannot be used.
#[derive(Debug)]
pub enum JournalError {
    /// The file could not be read, created or written.
    Io {
        /// The journal.
        path: PathBuf,
        /// What was being done.
        what: &'static str,
        /// Why it failed.
        source: std::io::Error,
    },
    /// A complete line that is not what a journal holds.
    Corrupt {
        /// The journal.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong with it.
        reason: String,
    },
}

impl fmt::Display for JournalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            JournalError::Io { path, what, source } => {
                write!(f, "{}: {what} failed: {source}", path.display())
            }
            JournalError::Corrupt { path, line, reason } => write!(
                f,
                "{}:{line}: {reason}; this journal of finished realizations cannot be resumed: \
                 delete it (or pass --fresh) to start the run over",
                path.display()
            ),
        }
    }
}

impl std::error::Error for JournalError {}

/// An open journal, safe to append to from several threads.
#[derive(Debug)]
pub struct Journal {
    path: PathBuf,
    file: Mutex<File>,
}

/// The file name of the journal of an experiment: `partial-LABEL-K-of-N-HASH.jsonl`, where the
/// hash covers the label, the shard and the whole configuration, so different experiments sharing
/// an output directory never pick up each other's work.
pub fn journal_name(label: &str, cfg: &ExperimentSpec, shard: Shard) -> String {
    let header = header_line(label, cfg, shard);
    let safe: String = label
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    format!(
        "partial-{safe}-{}-of-{}-{:016x}.jsonl",
        shard.index,
        shard.count,
        fnv1a(header.as_bytes())
    )
}

/// Whether `path` is named like a journal ([`journal_name`]), of whatever experiment.
pub fn is_journal_file(path: &Path) -> bool {
    path.file_name()
        .map(|n| n.to_string_lossy())
        .is_some_and(|n| n.starts_with("partial-") && n.ends_with(".jsonl"))
}

fn header_line(label: &str, cfg: &ExperimentSpec, shard: Shard) -> String {
    let h = Header {
        qmep_journal: JOURNAL_VERSION,
        label: label.to_string(),
        shard,
        config: cfg.clone(),
    };
    serde_json::to_string(&h).expect("a config always serializes")
}

/// 64-bit FNV-1a: a stable hash (unlike `std`'s, which may change between releases).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

impl Journal {
    /// Opens the journal at `path` for the experiment (`label`, `cfg`, `shard`), creating it if
    /// it does not exist, and returns it with the realizations it already holds (by index).
    /// A truncated last line (an append cut short by a kill) is dropped and cut off the file.
    pub fn open(
        path: &Path,
        label: &str,
        cfg: &ExperimentSpec,
        shard: Shard,
    ) -> Result<(Journal, BTreeMap<usize, Entry>), JournalError> {
        let io = |what: &'static str| {
            let path = path.to_path_buf();
            move |source| JournalError::Io { path, what, source }
        };
        let header = header_line(label, cfg, shard);
        let mut done = BTreeMap::new();
        let text = match std::fs::read(path) {
            Ok(bytes) => Some(bytes),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(e) => return Err(io("reading the journal")(e)),
        };
        let file = match text {
            None => {
                let mut f = OpenOptions::new()
                    .create_new(true)
                    .append(true)
                    .open(path)
                    .map_err(io("creating the journal"))?;
                f.write_all(format!("{header}\n").as_bytes())
                    .and_then(|_| f.sync_data())
                    .map_err(io("writing the journal header"))?;
                f
            }
            Some(bytes) => {
                let keep = parse(path, &bytes, &header, cfg, shard, &mut done)?;
                let f = OpenOptions::new()
                    .append(true)
                    .open(path)
                    .map_err(io("opening the journal"))?;
                if keep < bytes.len() {
                    f.set_len(keep as u64)
                        .and_then(|_| f.sync_data())
                        .map_err(io("cutting off a truncated line"))?;
                }
                if keep == 0 {
                    let mut f = &f;
                    f.write_all(format!("{header}\n").as_bytes())
                        .and_then(|_| f.sync_data())
                        .map_err(io("writing the journal header"))?;
                }
                f
            }
        };
        Ok((
            Journal {
                path: path.to_path_buf(),
                file: Mutex::new(file),
            },
            done,
        ))
    }

    /// Where the journal lives.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Appends one finished realization and flushes it to disk before returning.
    pub fn append(&self, entry: &Entry) -> Result<(), JournalError> {
        let mut line = serde_json::to_string(entry).expect("a record always serializes");
        line.push('\n');
        let f = self.file.lock().unwrap_or_else(|p| p.into_inner());
        let mut f: &File = &f;
        f.write_all(line.as_bytes())
            .and_then(|_| f.sync_data())
            .map_err(|source| JournalError::Io {
                path: self.path.clone(),
                what: "appending a finished realization",
                source,
            })
    }

    /// Deletes the journal once its results are safely written elsewhere.
    pub fn remove(self) -> Result<(), JournalError> {
        let Journal { path, file } = self;
        drop(file);
        std::fs::remove_file(&path).map_err(|source| JournalError::Io {
            path,
            what: "removing the finished journal",
            source,
        })
    }
}

/// Reads the lines of an existing journal into `done`; returns how many bytes are sound (the
/// rest is a truncated last line).
fn parse(
    path: &Path,
    bytes: &[u8],
    header: &str,
    cfg: &ExperimentSpec,
    shard: Shard,
    done: &mut BTreeMap<usize, Entry>,
) -> Result<usize, JournalError> {
    let corrupt = |line: usize, reason: String| JournalError::Corrupt {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let range = shard.range(cfg.realizations);
    let mut pos = 0;
    let mut line_no = 0;
    while pos < bytes.len() {
        let Some(len) = bytes[pos..].iter().position(|&b| b == b'\n') else {
            // No newline: the append of this line was cut short. Drop it.
            break;
        };
        line_no += 1;
        let line = std::str::from_utf8(&bytes[pos..pos + len])
            .map_err(|_| corrupt(line_no, "not UTF-8 text".into()))?;
        if line_no == 1 {
            if line != header {
                let what = match serde_json::from_str::<serde_json::Value>(line) {
                    Ok(v) if v.get("qmep_journal").is_some() => {
                        "the journal belongs to a different experiment"
                    }
                    _ => "the first line is not a qmep journal header",
                };
                return Err(corrupt(line_no, what.into()));
            }
        } else {
            let e: Entry = serde_json::from_str(line).map_err(|e| {
                corrupt(
                    line_no,
                    format!(
                        "expected a finished realization (column {}): {e}",
                        e.column()
                    ),
                )
            })?;
            let k = e.record.index;
            if !range.contains(&k) || e.pools.len() != cfg.amps.len() {
                return Err(corrupt(
                    line_no,
                    format!("realization {k} does not belong to this run"),
                ));
            }
            if done.insert(k, e).is_some() {
                return Err(corrupt(line_no, format!("realization {k} appears twice")));
            }
        }
        pos += len + 1;
    }
    Ok(pos)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv_is_stable() {
        // Pinned: journal names must not change between builds.
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
    }
}
