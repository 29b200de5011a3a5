//! `qmep tui [FILE.ron]`, also what `qmep` alone runs: the terminal explorer.

use std::path::PathBuf;

use clap::Args;

use super::CliError;
use crate::config::Config;
use crate::scenario::Scenario;
use crate::session::Session;
use crate::tui::App;
use crate::tui::app::Options;
use crate::tui::settings;
use crate::tui::theme::Theme;

/// Arguments of `qmep tui`.
#[derive(Debug, Args, Default)]
pub struct TuiArgs {
    /// A scenario to open as a guided tour (e.g. scenarios/01-first-plastic-event.ron).
    pub scenario: Option<PathBuf>,
    /// Settings file (TOML; see qmep.sample.toml). Default: ~/.config/qmep/config.toml if it
    /// exists.
    #[arg(long, short)]
    pub config: Option<PathBuf>,
    /// Start with mouse capture off (text can be selected; `m` toggles).
    #[arg(long)]
    pub no_mouse: bool,
    /// Colours: auto, truecolor, 256 or mono (overrides the config).
    #[arg(long)]
    pub colors: Option<String>,
    /// Frames per second cap (1 to 60; default 30).
    #[arg(long)]
    pub fps: Option<u32>,
}

fn load_config(path: Option<&PathBuf>) -> Result<Config, CliError> {
    match path {
        Some(p) => settings::load(p).map_err(CliError::input),
        None => {
            let home = std::env::var_os("XDG_CONFIG_HOME")
                .map(PathBuf::from)
                .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".config")));
            match home.map(|h| h.join("qmep").join("config.toml")) {
                Some(p) if p.exists() => settings::load(&p).map_err(CliError::input),
                _ => Ok(Config::default()),
            }
        }
    }
}

/// Builds the explorer from the arguments (everything but the terminal).
pub(super) fn build_app(args: &TuiArgs) -> Result<(App, u32), CliError> {
    let mut cfg = load_config(args.config.as_ref())?;
    if let Some(c) = &args.colors {
        cfg.theme.colors = Some(c.clone());
    }
    let keymap = settings::keymap(&cfg).map_err(CliError::input)?;
    let theme = Theme {
        palette: settings::palette(&cfg).map_err(CliError::input)?,
        mode: settings::color_mode(&cfg, true)
            .map_err(|e| CliError::input(format!("--colors: {e}")))?,
        ..Theme::default()
    };
    let fps = args.fps.unwrap_or(cfg.ui.fps);
    if !(1..=60).contains(&fps) {
        return Err(CliError::input(format!("--fps {fps}: expected 1 to 60")));
    }
    let app = match &args.scenario {
        Some(p) => {
            let sc = Scenario::load(p).map_err(CliError::input)?;
            App::with_scenario(sc, keymap, theme)
                .map_err(CliError::input)?
                .with_source(p.clone())
        }
        None => {
            let setup = cfg.setup().map_err(CliError::input)?;
            let session = Session::new(setup).map_err(|e| CliError::input(e.to_string()))?;
            App::new(session, keymap, theme)
        }
    };
    let app = app.with_options(Options {
        mouse: cfg.ui.mouse && !args.no_mouse,
        out_dir: PathBuf::from(&cfg.ui.output_dir),
        amplitude_step: cfg.ui.amplitude_step,
        preset: cfg.preset().map_err(CliError::input)?,
        strain_rate: settings::strain_rate(&cfg).map_err(|e| CliError::input(e.to_string()))?,
        ..Options::default()
    });
    Ok((app, fps))
}

/// Runs `qmep tui`.
pub(super) fn run(args: TuiArgs) -> Result<(), CliError> {
    // Settings and scenario errors come first (they are the user's to fix, terminal or not).
    let (mut app, fps) = build_app(&args)?;
    if !crate::tui::run::have_terminal() {
        return Err(CliError::input(
            "the explorer needs a terminal, and stdin/stdout are not one. Run qmep in a terminal, \
             or use `qmep replay FILE.ron` to re-run a scenario headless (`qmep --help` lists all commands)",
        ));
    }
    crate::tui::run(&mut app, fps).map_err(CliError::run)
}
