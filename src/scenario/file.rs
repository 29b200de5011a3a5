//! The scenario file: RON with a format version, read with clear errors and written atomically.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::io::{Diagnostic, WriteError, write_atomic};
use crate::model::{ModelError, ModelParams, Preparation};
use crate::session::{Done, Protocol, Session, SettingsError, Setup, StateSummary};

/// The format version this build writes and reads.
pub const FORMAT_VERSION: u32 = 1;

/// Largest scenario file read (bytes).
pub const MAX_SCENARIO_BYTES: u64 = 64 << 20;

/// Just the version, read before the full schema (other fields are ignored).
#[derive(Deserialize)]
struct VersionOnly {
    #[serde(default)]
    format_version: u32,
}

/// A scenario file that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read as text.
    #[error("cannot read scenario: {0}")]
    Read(Diagnostic),
    /// The text is not a scenario (syntax, unknown field, wrong type), with its position.
    #[error("{0}\n  (see scenarios/*.ron for the format)")]
    Syntax(Diagnostic),
    /// A well-formed scenario with a value that cannot be used.
    #[error("{origin}: {problem}")]
    Invalid {
        /// The file.
        origin: String,
        /// What is wrong.
        problem: Problem,
    },
}

/// What is wrong with a well-formed scenario.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Problem {
    /// Written by a newer qmep.
    #[error(
        "format_version {0} is newer than this qmep reads (version {FORMAT_VERSION}); upgrade qmep"
    )]
    Newer(u32),
    /// Not the version this build reads.
    #[error("format_version {0} is not supported; this qmep reads version {FORMAT_VERSION}")]
    Version(u32),
    /// Invalid model parameters.
    #[error("params: {0}")]
    Params(ModelError),
    /// An invalid preparation.
    #[error("preparation: {0}")]
    Preparation(ModelError),
    /// Invalid protocol settings.
    #[error(transparent)]
    Protocol(SettingsError),
    /// A caption past the last step.
    #[error("a caption is at step {at}, but there are only {actions} actions")]
    Caption {
        /// Its step.
        at: usize,
        /// Steps in the scenario.
        actions: usize,
    },
    /// A checkpoint outside the steps.
    #[error("checkpoint after step {after} is outside 0..={actions}")]
    CheckpointStep {
        /// Its step.
        after: usize,
        /// Steps in the scenario.
        actions: usize,
    },
    /// A cell digest of the wrong length or with a character that is not a hex digit.
    #[error("checkpoint after step {after}: cells must be {cells} hex digits, one per cell")]
    CheckpointCells {
        /// Its step.
        after: usize,
        /// Cells of the lattice.
        cells: usize,
    },
    /// A compare glass that has a compare glass of its own.
    #[error("compare: the second glass cannot have a compare glass of its own")]
    NestedCompare,
    /// A checkpoint hash that is not 16 hex digits.
    #[error("checkpoint after step {after}: hash {hash:?} is not 16 hex digits")]
    CheckpointHash {
        /// Its step.
        after: usize,
        /// The hash as written.
        hash: String,
    },
}

/// A caption of a guided tour, shown when the replay reaches a step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Caption {
    /// Shown before the step with this index runs (the number of steps done); `actions.len()`
    /// shows it at the end.
    pub at: usize,
    /// The text: what to watch, why it happens, which figure of the paper it is.
    pub text: String,
    /// Stop the tour here until the user continues.
    #[serde(default)]
    pub pause: bool,
    /// The quantities the text talks about: the explorer keeps them on screen while the caption
    /// is shown, whatever the width.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub watch: Vec<Watch>,
}

/// A quantity a caption can point to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Watch {
    /// Applied strain ε.
    Strain,
    /// Macroscopic stress Σ.
    Stress,
    /// Completed cycles.
    Cycle,
    /// Slips since preparation.
    Slips,
    /// Size of the last avalanche.
    Avalanche,
    /// Avalanches since preparation.
    Avalanches,
    /// The training state: training, or the limit cycle found (class, period, transient).
    LimitCycle,
    /// The training amplitude ε_T and its phase.
    Amplitude,
    /// The smallest d_st of the last read-out, and where.
    Distance,
    /// The cell under the cursor: ℓ, Δℓ, σ and its slips.
    Cell,
}

impl Watch {
    /// Every quantity, in the order the explorer shows them.
    pub const ALL: [Watch; 10] = [
        Watch::Strain,
        Watch::Stress,
        Watch::Cycle,
        Watch::Slips,
        Watch::Avalanche,
        Watch::Avalanches,
        Watch::LimitCycle,
        Watch::Amplitude,
        Watch::Distance,
        Watch::Cell,
    ];

    /// Its name in a scenario file.
    pub fn name(self) -> &'static str {
        match self {
            Watch::Strain => "strain",
            Watch::Stress => "stress",
            Watch::Cycle => "cycle",
            Watch::Slips => "slips",
            Watch::Avalanche => "avalanche",
            Watch::Avalanches => "avalanches",
            Watch::LimitCycle => "limit_cycle",
            Watch::Amplitude => "amplitude",
            Watch::Distance => "distance",
            Watch::Cell => "cell",
        }
    }
}

/// A state hash after a step, with what to compare when it differs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Checkpoint {
    /// Number of steps done (0: the prepared glass, 1: after the first step).
    pub after: usize,
    /// The session's state hash, 16 hex digits.
    pub hash: String,
    /// Applied strain ε (see [`StateSummary`]; absent in older files).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strain: Option<f64>,
    /// Slips since preparation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slips: Option<u64>,
    /// Completed cycles.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cycle: Option<u64>,
    /// The training state, in words.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub state: Option<String>,
    /// The per-cell digest, one hex digit per cell, row by row.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cells: Option<String>,
}

impl Checkpoint {
    /// A checkpoint with the hash only.
    pub fn hash_only(after: usize, hash: u64) -> Checkpoint {
        Checkpoint {
            after,
            hash: format!("{hash:016x}"),
            strain: None,
            slips: None,
            cycle: None,
            state: None,
            cells: None,
        }
    }

    /// A checkpoint with the hash and everything a replay compares when it differs.
    pub fn full(after: usize, hash: u64, s: &StateSummary) -> Checkpoint {
        Checkpoint {
            strain: Some(s.strain),
            slips: Some(s.slips),
            cycle: Some(s.cycle),
            state: Some(s.state.clone()),
            cells: Some(s.cells.clone()),
            ..Checkpoint::hash_only(after, hash)
        }
    }
}

/// A saved scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// File format version ([`FORMAT_VERSION`]).
    pub format_version: u32,
    /// Title.
    #[serde(default)]
    pub name: String,
    /// What the scenario shows.
    #[serde(default)]
    pub description: String,
    /// Model parameters (defaults: the paper's).
    #[serde(default)]
    pub params: ModelParams,
    /// Landscape seed.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Preparation of the glass.
    #[serde(default)]
    pub preparation: Preparation,
    /// Initial protocol settings.
    #[serde(default)]
    pub protocol: Protocol,
    /// The recorded commands.
    #[serde(default)]
    pub actions: Vec<Done>,
    /// State hashes after steps.
    #[serde(default)]
    pub checkpoints: Vec<Checkpoint>,
    /// Tour captions.
    #[serde(default)]
    pub captions: Vec<Caption>,
    /// The second glass of a compare-mode save (glass B; the file's own glass is A): its
    /// setup, recorded steps and checkpoints, replayed and checked like the first.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compare: Option<Box<Scenario>>,
}

fn default_seed() -> u64 {
    1
}

impl Scenario {
    /// A new empty scenario on a setup.
    pub fn new(setup: Setup) -> Scenario {
        Scenario {
            format_version: FORMAT_VERSION,
            name: String::new(),
            description: String::new(),
            params: setup.params,
            seed: setup.seed,
            preparation: setup.preparation,
            protocol: setup.protocol,
            actions: Vec::new(),
            checkpoints: Vec::new(),
            captions: Vec::new(),
            compare: None,
        }
    }

    /// The setup the session starts from.
    pub fn setup(&self) -> Setup {
        Setup {
            params: self.params,
            seed: self.seed,
            preparation: self.preparation,
            protocol: self.protocol,
        }
    }

    /// Parses RON text; `origin` names the file in messages.
    pub fn parse(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
        let at = |problem| ScenarioError::Invalid {
            origin: origin.to_string(),
            problem,
        };
        // A newer file may have fields this build does not know: name the version, not a field.
        if let Ok(h) = crate::io::diag::parse_ron::<VersionOnly>(text, None)
            && h.format_version > FORMAT_VERSION
        {
            return Err(at(Problem::Newer(h.format_version)));
        }
        let sc: Scenario = crate::io::diag::parse_ron(text, Some(Path::new(origin)))
            .map_err(ScenarioError::Syntax)?;
        sc.check(origin)?;
        if let Some(b) = &sc.compare {
            if b.compare.is_some() {
                return Err(at(Problem::NestedCompare));
            }
            b.check(&format!("{origin} (compare glass B)"))?;
        }
        Ok(sc)
    }

    /// The checks of a parsed scenario's values.
    fn check(&self, origin: &str) -> Result<(), ScenarioError> {
        let at = |problem| ScenarioError::Invalid {
            origin: origin.to_string(),
            problem,
        };
        let sc = self;
        if sc.format_version != FORMAT_VERSION {
            return Err(at(Problem::Version(sc.format_version)));
        }
        sc.params.runnable().map_err(|e| at(Problem::Params(e)))?;
        sc.preparation
            .validate()
            .map_err(|e| at(Problem::Preparation(e)))?;
        sc.protocol
            .validate("protocol.", sc.params.scale())
            .map_err(|e| at(Problem::Protocol(e)))?;
        let actions = sc.actions.len();
        if let Some(c) = sc.captions.iter().find(|c| c.at > actions) {
            return Err(at(Problem::Caption { at: c.at, actions }));
        }
        for c in &sc.checkpoints {
            if c.after > actions {
                return Err(at(Problem::CheckpointStep {
                    after: c.after,
                    actions,
                }));
            }
            if u64::from_str_radix(&c.hash, 16).is_err() || c.hash.len() != 16 {
                return Err(at(Problem::CheckpointHash {
                    after: c.after,
                    hash: c.hash.clone(),
                }));
            }
            if let Some(cells) = &c.cells
                && (cells.chars().count() != sc.params.cells()
                    || !cells.chars().all(|ch| ch.is_ascii_hexdigit()))
            {
                return Err(at(Problem::CheckpointCells {
                    after: c.after,
                    cells: sc.params.cells(),
                }));
            }
        }
        Ok(())
    }

    /// Reads a scenario file.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        // Refuses binary junk and oversized files with a position, not a panic or a hang.
        let text =
            crate::io::diag::read_text(path, MAX_SCENARIO_BYTES).map_err(ScenarioError::Read)?;
        Scenario::parse(&text, &path.display().to_string())
    }

    /// Pretty RON text.
    pub fn to_ron(&self) -> String {
        let cfg = ron::ser::PrettyConfig::default()
            .depth_limit(3)
            .struct_names(false);
        ron::ser::to_string_pretty(self, cfg).expect("a scenario always serializes")
    }

    /// Writes the scenario to `path` atomically (temp file, then rename).
    pub fn save(&self, path: &Path) -> Result<(), WriteError> {
        write_atomic(path, self.to_ron().as_bytes())
    }

    /// A scenario recording `session`'s history: checkpoint 0 (the prepared glass) and the last
    /// with everything a replay compares, a hash after every other step (`qmep replay --update`
    /// records everything at every step).
    pub fn record(
        session: &Session,
        name: &str,
        description: &str,
        captions: Vec<Caption>,
    ) -> Scenario {
        let mut sc = Scenario::new(*session.setup());
        sc.name = name.into();
        sc.description = description.into();
        sc.actions = session.log().to_vec();
        let n = session.hashes().len();
        sc.checkpoints = std::iter::once(Checkpoint::full(
            0,
            session.initial_hash(),
            session.initial_summary(),
        ))
        .chain(session.hashes().iter().enumerate().map(|(i, &h)| {
            if i + 1 == n && !session.busy() {
                Checkpoint::full(n, h, &session.summary())
            } else {
                Checkpoint::hash_only(i + 1, h)
            }
        }))
        .collect();
        sc.captions = captions
            .into_iter()
            .filter(|c| c.at <= sc.actions.len())
            .collect();
        sc
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::session::Step;

    #[test]
    fn round_trip_and_errors() {
        let mut sc = Scenario::new(Setup {
            params: ModelParams::with_size(8),
            seed: 3,
            preparation: Preparation::Fresh,
            protocol: Protocol::default(),
        });
        sc.actions.push(Done {
            step: Step::SetAmplitude(0.0312345678901),
            units: None,
        });
        sc.actions.push(Done {
            step: Step::Cycle,
            units: Some(17),
        });
        let back = Scenario::parse(&sc.to_ron(), "x.ron").unwrap();
        assert_eq!(back, sc);
        let err = Scenario::parse("(format_version: 1, sed: 3)", "bad.ron")
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("bad.ron:1:"), "{err}");
        assert!(err.contains("sed"), "{err}");
        let err = Scenario::parse("(format_version: 9)", "v.ron")
            .unwrap_err()
            .to_string();
        assert!(err.contains("format_version 9"), "{err}");
    }
}
