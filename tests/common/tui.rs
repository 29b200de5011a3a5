//! The explorer without a terminal: a test app on the model the snapshots were written for, and
//! keys pressed as the keymap maps them.

use ratatui::crossterm::event::{KeyCode, KeyEvent};

use qmep::model::{Preparation, Preset};
use qmep::session::{Protocol, Session, Setup};
use qmep::tui::app::Options;
use qmep::tui::theme::Theme;
use qmep::tui::{App, Keymap};

/// A `size`² glass of the physical preset (the model these tests were written for,
/// docs/model.md §13.1), seed 7, poorly aged, trained at 0.03 with read-outs of
/// `readout_points` points.
pub fn setup(size: usize, readout_points: u32) -> Setup {
    Setup {
        params: Preset::Physical.params(size),
        seed: 7,
        preparation: Preparation::POORLY_AGED,
        protocol: Protocol {
            amplitude: 0.03,
            readout_points,
            max_cycles: 100,
            ..Protocol::default()
        },
    }
}

/// The explorer on [`setup`], with the default keys and theme.
pub fn app(size: usize, readout_points: u32) -> App {
    App::new(
        Session::new(setup(size, readout_points)).unwrap(),
        Keymap::default(),
        Theme::default(),
    )
}

/// Options that save into `dir`.
pub fn in_dir(dir: &std::path::Path) -> Options {
    Options {
        out_dir: dir.to_path_buf(),
        ..Options::default()
    }
}

/// Presses `k` as the keymap maps it in the app's context and lets the work settle; a key that
/// does nothing there fails the test.
pub fn press(app: &mut App, k: KeyEvent) {
    let a = app
        .keymap()
        .lookup(app.context(), k)
        .unwrap_or_else(|| panic!("{k:?} does nothing in {:?}", app.context()));
    app.update(a);
    app.settle();
}

/// Presses the character key `c` ([`press`]).
pub fn key(app: &mut App, c: char) {
    press(app, KeyEvent::from(KeyCode::Char(c)));
}

/// Presses the key `c` ([`press`]).
pub fn code(app: &mut App, c: KeyCode) {
    press(app, KeyEvent::from(c));
}
