//! Settings from TOML: key bindings, theme and defaults for new sessions. Every field is
//! optional; unknown keys are errors that name the key (and suggest the closest one).
//!
//! This module reads the file and checks what needs no explorer (the defaults of a new session,
//! the frame cap); the explorer turns `[keys]` and `[theme]` into its keymap and theme and checks
//! them (`src/tui/settings.rs`), so the arrow points one way: the explorer uses the settings,
//! the settings know nothing of the explorer.

use std::collections::BTreeMap;
use std::path::Path;
use std::str::FromStr;

use serde::Deserialize;

use crate::io::Diagnostic;
use crate::model::{ModelError, ModelSpec, Overrides, PrepChoice, Preset, WordError};
use crate::session::SettingsError;
use crate::session::{Protocol, Setup};

/// The whole config file.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct Config {
    /// `[keys]`: binding name → key or list of keys.
    pub keys: BTreeMap<String, Keys>,
    /// `[theme]`.
    pub theme: ThemeConfig,
    /// `[defaults]`: the session `qmep` opens without a scenario.
    pub defaults: Defaults,
    /// `[ui]`.
    pub ui: UiConfig,
}

/// One key or several.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum Keys {
    /// `quit = "q"`.
    One(String),
    /// `quit = ["q", "ctrl+c"]`.
    Many(Vec<String>),
}

/// `[theme]`.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct ThemeConfig {
    /// "viridis" (default), "cividis", "magma", "grey".
    pub palette: Option<String>,
    /// "auto" (default), "truecolor", "256", "mono".
    pub colors: Option<String>,
}

/// `[defaults]`.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct Defaults {
    /// Lattice side N.
    pub size: usize,
    /// Landscape seed.
    pub seed: u64,
    /// Model preset, "paper" or "physical" (docs/model.md §13); absent: the default preset.
    pub preset: Option<String>,
    /// "pa" (the preset's poorly aged glass, the default), "fresh", "aged:SWEEPS" or
    /// "aged:SWEEPS:RELAX" (RELAX: the fraction of aging steps without slip), "law:AGE",
    /// "law:AGE:SWEEPS\[:RELAX\]" (an aged threshold law), "cut:CUT\[:SWEEPS\[:RELAX\]\]" (the law cut
    /// below CUT·λ), each optionally after "thermal:T:"
    /// (docs/model.md §5).
    pub preparation: Option<String>,
    /// Training amplitude ε_T.
    pub amplitude: f64,
    /// Largest read-out amplitude.
    pub readout_max: f64,
    /// Number of read-out amplitudes.
    pub readout_points: u32,
    /// Training budget of "until limit cycle".
    pub max_cycles: u32,
}

impl Default for Defaults {
    fn default() -> Self {
        let p = Protocol::default();
        Defaults {
            size: 32,
            seed: 1,
            preset: None,
            preparation: None,
            amplitude: p.amplitude,
            readout_max: p.readout_max,
            readout_points: p.readout_points,
            max_cycles: p.max_cycles,
        }
    }
}

/// `[ui]`.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct UiConfig {
    /// Frame cap (1 to 60; default 30).
    pub fps: u32,
    /// Capture the mouse (default true; `m` toggles).
    pub mouse: bool,
    /// Step of `[` and `]` on ε_T.
    pub amplitude_step: f64,
    /// Folder for exports and saves (default: the current directory).
    pub output_dir: String,
    /// Play (space) by whole cycles at this strain rate, strain a second of wall time
    /// (default: none, play goes by avalanches; the explorer checks the range).
    pub play_strain_rate: Option<f64>,
}

impl Default for UiConfig {
    fn default() -> Self {
        UiConfig {
            fps: 30,
            mouse: true,
            amplitude_step: 0.005,
            output_dir: ".".into(),
            play_strain_rate: None,
        }
    }
}

/// The commented sample config, shipped as `qmep.sample.toml`.
pub const SAMPLE: &str = include_str!("../qmep.sample.toml");

/// " (did you mean \"x\"?)" for the closest candidate, or the list of known names.
pub fn did_you_mean(word: &str, candidates: &[&str]) -> String {
    match crate::io::did_you_mean(word, candidates.iter().copied()) {
        Some(c) => format!(" (did you mean \"{c}\"?)"),
        None => format!(" (known: {})", candidates.join(", ")),
    }
}

/// Reads `[defaults]` key `key` in the model's words; a misspelt word gets the nearest one.
fn word<T: FromStr<Err = WordError>>(
    key: &'static str,
    text: Option<&str>,
) -> Result<Option<T>, ConfigProblem> {
    let Some(text) = text else {
        return Ok(None);
    };
    text.parse()
        .map(Some)
        .map_err(|error: WordError| ConfigProblem::Word {
            key,
            hint: if error.words.is_empty() {
                String::new()
            } else {
                did_you_mean(&error.given, error.words)
            },
            error: Box::new(error),
        })
}

/// A settings file that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// The file could not be read as text.
    #[error("cannot read config: {0}")]
    Read(Diagnostic),
    /// The text is not a settings file (TOML syntax, unknown key, wrong type), with its position.
    #[error("{0}")]
    Syntax(Diagnostic),
    /// A well-formed file with a value that cannot be used.
    #[error("{origin}: {problem}")]
    Invalid {
        /// The file.
        origin: String,
        /// What is wrong.
        problem: ConfigProblem,
    },
}

/// What is wrong with a well-formed settings file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigProblem {
    /// A key binding the explorer refuses (its message).
    #[error("{0}")]
    Keys(String),
    /// A theme setting the explorer refuses (its message).
    #[error("{0}")]
    Theme(String),
    /// A setting of play the explorer refuses (its message).
    #[error("{0}")]
    Play(String),
    /// A value of `[defaults]` that is none of the model's words (a preset, a preparation).
    #[error("defaults.{key} = \"{}\": {error}{hint}", error.given)]
    Word {
        /// The key.
        key: &'static str,
        /// What the model's words say about the value (which it holds, trimmed).
        error: Box<WordError>,
        /// The nearest word, when it is a misspelt one.
        hint: String,
    },
    /// A preparation out of range.
    #[error("defaults.preparation = \"{text}\": {error}")]
    Preparation {
        /// As written.
        text: String,
        /// Why.
        error: ModelError,
    },
    /// Invalid model parameters.
    #[error("defaults: {0}")]
    Params(ModelError),
    /// Invalid protocol settings.
    #[error(transparent)]
    Protocol(#[from] SettingsError),
    /// A frame cap outside 1 to 60.
    #[error("ui.fps = {0}: expected 1 to 60")]
    Fps(u32),
    /// A step of `[` and `]` that is not a positive strain.
    #[error("ui.amplitude_step = {0}: expected a positive strain")]
    AmplitudeStep(f64),
}

impl ConfigProblem {
    /// The problem, located in `origin`.
    pub fn at(self, origin: &str) -> ConfigError {
        ConfigError::Invalid {
            origin: origin.to_string(),
            problem: self,
        }
    }
}

impl Config {
    /// Parses TOML text and checks the settings this module knows (defaults and ui); `origin`
    /// names the file in messages. The explorer checks its own (key bindings and theme) in
    /// `src/tui/settings.rs`, which is what loading a settings file for the explorer uses.
    pub fn parse(text: &str, origin: &str) -> Result<Config, ConfigError> {
        let cfg: Config = crate::io::diag::parse_toml(text, Some(Path::new(origin)))
            .map_err(ConfigError::Syntax)?;
        cfg.setup().map_err(|e| e.at(origin))?;
        if !(1..=60).contains(&cfg.ui.fps) {
            return Err(ConfigProblem::Fps(cfg.ui.fps).at(origin));
        }
        if !(cfg.ui.amplitude_step.is_finite() && cfg.ui.amplitude_step > 0.0) {
            return Err(ConfigProblem::AmplitudeStep(cfg.ui.amplitude_step).at(origin));
        }
        Ok(cfg)
    }

    /// Reads the text of a settings file (at most 1 MiB, refusing binary junk with a position).
    pub fn read(path: &Path) -> Result<String, ConfigError> {
        crate::io::diag::read_text(path, 1 << 20).map_err(ConfigError::Read)
    }

    /// Reads and parses a settings file ([`Config::parse`]).
    pub fn load(path: &Path) -> Result<Config, ConfigError> {
        Config::parse(&Config::read(path)?, &path.display().to_string())
    }

    /// The key bindings of `[keys]`, each as a list of key names.
    pub fn bindings(&self) -> impl Iterator<Item = (&str, Vec<String>)> {
        self.keys.iter().map(|(name, keys)| {
            let list = match keys {
                Keys::One(k) => vec![k.clone()],
                Keys::Many(v) => v.clone(),
            };
            (name.as_str(), list)
        })
    }

    /// The preset of `[defaults]` (the default one when absent): the model of a new session,
    /// and the glass that `pa` names in the explorer's prompts.
    pub fn preset(&self) -> Result<Preset, ConfigProblem> {
        word("preset", self.defaults.preset.as_deref()).map(Option::unwrap_or_default)
    }

    /// The default session setup: the preset with the size and preparation of `[defaults]` on
    /// top ([`ModelSpec::resolve`], as on the command line).
    pub fn setup(&self) -> Result<Setup, ConfigProblem> {
        let d = &self.defaults;
        let overrides = Overrides {
            size: Some(d.size),
            preparation: word::<PrepChoice>("preparation", d.preparation.as_deref())?,
            ..Overrides::default()
        };
        let ModelSpec {
            params,
            preparation,
        } = ModelSpec::resolve(self.preset()?, &overrides).map_err(|error| match error {
            ModelError::InvalidParameter { field, .. } if field.starts_with("preparation.") => {
                ConfigProblem::Preparation {
                    text: d.preparation.clone().unwrap_or_default(),
                    error,
                }
            }
            other => ConfigProblem::Params(other),
        })?;
        let protocol = Protocol {
            amplitude: d.amplitude,
            readout_max: d.readout_max,
            readout_points: d.readout_points,
            max_cycles: d.max_cycles,
            ..Protocol::default()
        };
        protocol.validate("defaults.", params.scale())?;
        Ok(Setup {
            params,
            seed: d.seed,
            preparation,
            protocol,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Preparation;

    #[test]
    fn sample_parses_and_matches_defaults() {
        let c = Config::parse(SAMPLE, "qmep.sample.toml").unwrap();
        assert_eq!(c.setup().unwrap(), Config::default().setup().unwrap());
    }

    #[test]
    fn errors_name_the_key() {
        let e = |text: &str| Config::parse(text, "c.toml").unwrap_err().to_string();
        let m = e("[theme]\npalete = \"cividis\"\n");
        assert!(m.starts_with("c.toml:2:1") && m.contains("palete"), "{m}");
        let m = e("[defaults]\nsize = 2\n");
        assert!(m.contains("size"), "{m}");
        let m = e("[ui]\nfps = \"fast\"\n");
        assert!(m.contains("c.toml:2:7"), "{m}");
        let m = e("[ui]\nfps = 0\n");
        assert_eq!(m, "c.toml: ui.fps = 0: expected 1 to 60");
    }

    #[test]
    fn the_preset_sets_the_model_and_pa_follows_it() {
        for preset in Preset::ALL {
            for prep in ["", "preparation = \"pa\"\n"] {
                let text = format!("[defaults]\npreset = \"{}\"\n{prep}", preset.name());
                let s = Config::parse(&text, "c.toml").unwrap().setup().unwrap();
                assert_eq!(s.params, preset.params(32), "{text}");
                assert_eq!(s.preparation, preset.preparation(), "{text}");
            }
        }
        let s = Config::default().setup().unwrap();
        assert_eq!(s.params, Preset::default().params(32));
        assert_eq!(s.preparation, Preset::default().preparation());
        let text = "[defaults]\npreset = \"paper\"\npreparation = \"aged:2:0.25\"\n";
        let s = Config::parse(text, "c.toml").unwrap().setup().unwrap();
        assert_eq!(s.preparation, Preparation::aged(2.0, 0.25));
    }
}
