//! Settings from TOML: key bindings, theme and defaults for new sessions. Every field is
//! optional; unknown keys are errors that name the key (and suggest the closest one).

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;

use crate::model::{Preparation, Preset};
use crate::scenario::{Protocol, Setup};
use crate::tui::keymap::Keymap;
use crate::tui::theme::{ColorMode, Palette};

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
    /// "aged:SWEEPS:RELAX" (RELAX: the fraction of aging steps without slip).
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
}

impl Default for UiConfig {
    fn default() -> Self {
        UiConfig {
            fps: 30,
            mouse: true,
            amplitude_step: 0.005,
            output_dir: ".".into(),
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

impl Config {
    /// Parses TOML text; `origin` names the file in messages.
    pub fn parse(text: &str, origin: &str) -> Result<Config, String> {
        let cfg: Config = crate::io::diag::parse_toml(text, Some(Path::new(origin)))
            .map_err(|d| d.to_string())?;
        cfg.keymap().map_err(|e| format!("{origin}: {e}"))?;
        cfg.palette().map_err(|e| format!("{origin}: {e}"))?;
        cfg.color_mode(false)
            .map_err(|e| format!("{origin}: {e}"))?;
        cfg.setup().map_err(|e| format!("{origin}: {e}"))?;
        if !(1..=60).contains(&cfg.ui.fps) {
            return Err(format!(
                "{origin}: ui.fps = {}: expected 1 to 60",
                cfg.ui.fps
            ));
        }
        if !(cfg.ui.amplitude_step.is_finite() && cfg.ui.amplitude_step > 0.0) {
            return Err(format!(
                "{origin}: ui.amplitude_step = {}: expected a positive strain",
                cfg.ui.amplitude_step
            ));
        }
        Ok(cfg)
    }

    /// Reads a config file.
    pub fn load(path: &Path) -> Result<Config, String> {
        // Refuses binary junk and oversized files with a position, not a panic or a hang.
        let text = crate::io::diag::read_text(path, 1 << 20)
            .map_err(|d| format!("cannot read config: {d}"))?;
        Config::parse(&text, &path.display().to_string())
    }

    /// The keymap: defaults with the `[keys]` overrides; duplicates are errors.
    pub fn keymap(&self) -> Result<Keymap, String> {
        let mut km = Keymap::default();
        for (name, keys) in &self.keys {
            let list = match keys {
                Keys::One(k) => vec![k.clone()],
                Keys::Many(v) => v.clone(),
            };
            km.rebind(name, &list)?;
        }
        km.check_duplicates()?;
        Ok(km)
    }

    /// The colour map.
    pub fn palette(&self) -> Result<Palette, String> {
        match self.theme.palette.as_deref() {
            None => Ok(Palette::Viridis),
            Some(p) => Palette::parse(p).ok_or_else(|| {
                format!(
                    "theme.palette = \"{p}\": unknown palette{}",
                    did_you_mean(p, &Palette::NAMES)
                )
            }),
        }
    }

    /// The colour mode; "auto" looks at NO_COLOR and COLORTERM (`detect`).
    pub fn color_mode(&self, detect: bool) -> Result<ColorMode, String> {
        match self.theme.colors.as_deref().unwrap_or("auto") {
            "auto" => Ok(if detect {
                ColorMode::detect()
            } else {
                ColorMode::TrueColor
            }),
            "truecolor" | "24bit" => Ok(ColorMode::TrueColor),
            "256" => Ok(ColorMode::Indexed),
            "mono" | "none" => Ok(ColorMode::Mono),
            other => Err(format!(
                "theme.colors = \"{other}\": expected auto, truecolor, 256 or mono"
            )),
        }
    }

    /// The default session setup.
    pub fn setup(&self) -> Result<Setup, String> {
        let d = &self.defaults;
        let preset = match d.preset.as_deref() {
            None => Preset::default(),
            Some(name) => Preset::parse(name).ok_or_else(|| {
                let names: Vec<&str> = Preset::ALL.iter().map(|p| p.name()).collect();
                format!(
                    "defaults.preset = \"{name}\": unknown preset{}",
                    did_you_mean(name, &names)
                )
            })?,
        };
        let preparation = match d.preparation.as_deref().map(str::trim) {
            // "pa" names the poorly aged glass of the preset in force.
            None | Some("pa") => preset.preparation(),
            Some(text) => {
                let p = Preparation::parse(text).ok_or_else(|| {
                    format!(
                        "defaults.preparation = \"{text}\": expected \"pa\", \"fresh\", \
                         \"aged:SWEEPS\" or \"aged:SWEEPS:RELAX\""
                    )
                })?;
                p.validate()
                    .map_err(|e| format!("defaults.preparation = \"{text}\": {e}"))?;
                p
            }
        };
        let params = preset.params(d.size);
        params.validate().map_err(|e| format!("defaults: {e}"))?;
        let protocol = Protocol {
            amplitude: d.amplitude,
            readout_max: d.readout_max,
            readout_points: d.readout_points,
            max_cycles: d.max_cycles,
            ..Protocol::default()
        };
        protocol
            .validate("defaults.", params.scale())
            .map_err(|e| e.to_string())?;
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

    #[test]
    fn sample_parses_and_matches_defaults() {
        let c = Config::parse(SAMPLE, "qmep.sample.toml").unwrap();
        assert_eq!(c.keymap().unwrap(), Keymap::default());
        assert_eq!(c.setup().unwrap(), Config::default().setup().unwrap());
    }

    #[test]
    fn errors_name_the_key() {
        let e = Config::parse("[theme]\npalete = \"cividis\"\n", "c.toml").unwrap_err();
        assert!(e.starts_with("c.toml:2:1"), "{e}");
        assert!(e.contains("palete"), "{e}");
        let e = Config::parse("[theme]\npalette = \"viridi\"\n", "c.toml").unwrap_err();
        assert!(e.contains("did you mean \"viridis\""), "{e}");
        let e = Config::parse("[keys]\nsave = \"a\"\n", "c.toml").unwrap_err();
        assert!(e.contains("bound to both"), "{e}");
        let e = Config::parse("[defaults]\nsize = 2\n", "c.toml").unwrap_err();
        assert!(e.contains("size"), "{e}");
        let e = Config::parse("[ui]\nfps = \"fast\"\n", "c.toml").unwrap_err();
        assert!(e.contains("c.toml:2:7"), "{e}");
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
