//! The explorer's side of the settings file: its keymap (`[keys]`) and theme (`[theme]`), built
//! from a [`Config`] and checked when the file is loaded. The settings module knows nothing of the
//! explorer; the explorer reads the settings (the arrow points one way).

use std::path::Path;

use super::app::check_strain_rate;
use super::keymap::Keymap;
use super::theme::{ColorMode, Palette};
use crate::config::{Config, ConfigError, ConfigProblem, did_you_mean};

/// Parses a settings file's text for the explorer: [`Config::parse`], then the key bindings and
/// the theme. `origin` names the file in messages.
pub fn parse(text: &str, origin: &str) -> Result<Config, ConfigError> {
    let cfg = Config::parse(text, origin)?;
    keymap(&cfg).map_err(|e| e.at(origin))?;
    palette(&cfg).map_err(|e| e.at(origin))?;
    color_mode(&cfg, false).map_err(|e| e.at(origin))?;
    strain_rate(&cfg).map_err(|e| e.at(origin))?;
    Ok(cfg)
}

/// Reads a settings file for the explorer ([`parse`]).
pub fn load(path: &Path) -> Result<Config, ConfigError> {
    parse(&Config::read(path)?, &path.display().to_string())
}

/// The keymap: defaults with the `[keys]` overrides; duplicates are errors.
pub fn keymap(cfg: &Config) -> Result<Keymap, ConfigProblem> {
    let mut km = Keymap::default();
    for (name, keys) in cfg.bindings() {
        km.rebind(name, &keys)
            .map_err(|e| ConfigProblem::Keys(e.to_string()))?;
    }
    km.check_duplicates()
        .map_err(|e| ConfigProblem::Keys(e.to_string()))?;
    Ok(km)
}

/// The colour map.
pub fn palette(cfg: &Config) -> Result<Palette, ConfigProblem> {
    match cfg.theme.palette.as_deref() {
        None => Ok(Palette::Viridis),
        Some(p) => Palette::parse(p).ok_or_else(|| {
            ConfigProblem::Theme(format!(
                "theme.palette = \"{p}\": unknown palette{}",
                did_you_mean(p, &Palette::NAMES)
            ))
        }),
    }
}

/// The strain rate of play by cycles (`[ui] play_strain_rate`), if set.
pub fn strain_rate(cfg: &Config) -> Result<Option<f64>, ConfigProblem> {
    match cfg.ui.play_strain_rate {
        None => Ok(None),
        Some(r) => check_strain_rate(r).map(|()| Some(r)).map_err(|e| {
            ConfigProblem::Play(format!(
                "ui.play_strain_rate = {r}: {e}; leave it out to play avalanches"
            ))
        }),
    }
}

/// The colour mode; "auto" looks at NO_COLOR and COLORTERM (`detect`).
pub fn color_mode(cfg: &Config, detect: bool) -> Result<ColorMode, ConfigProblem> {
    match cfg.theme.colors.as_deref().unwrap_or("auto") {
        "auto" => Ok(if detect {
            ColorMode::detect()
        } else {
            ColorMode::TrueColor
        }),
        "truecolor" | "24bit" => Ok(ColorMode::TrueColor),
        "256" => Ok(ColorMode::Indexed),
        "mono" | "none" => Ok(ColorMode::Mono),
        other => Err(ConfigProblem::Theme(format!(
            "theme.colors = \"{other}\": expected auto, truecolor, 256 or mono"
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::SAMPLE;

    #[test]
    fn the_sample_gives_the_default_keymap() {
        let c = parse(SAMPLE, "qmep.sample.toml").unwrap();
        assert_eq!(keymap(&c).unwrap(), Keymap::default());
    }

    #[test]
    fn errors_name_the_key() {
        let e = |text: &str| parse(text, "c.toml").unwrap_err().to_string();
        let m = e("[theme]\npalette = \"viridi\"\n");
        assert!(m.contains("did you mean \"viridis\""), "{m}");
        let m = e("[keys]\nsave = \"a\"\n");
        assert!(
            m.starts_with("c.toml: ") && m.contains("bound to both"),
            "{m}"
        );
        let m = e("[theme]\ncolors = \"16\"\n");
        assert!(m.contains("theme.colors"), "{m}");
        let m = e("[ui]\nplay_strain_rate = 1e6\n");
        assert!(
            m.starts_with("c.toml: ui.play_strain_rate = 1000000: the strain rate"),
            "{m}"
        );
        let c = parse("[ui]\nplay_strain_rate = 0.12\n", "c.toml").unwrap();
        assert_eq!(strain_rate(&c), Ok(Some(0.12)));
    }
}
