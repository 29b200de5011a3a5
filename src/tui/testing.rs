//! The explorer the unit tests of `src/tui` drive: an 8×8 poorly aged glass, seed 3, with the
//! default keys and colours (integration tests have their own, `tests/common/tui.rs`).

use crate::model::{ModelParams, Preparation};
use crate::session::{Protocol, Session, Setup};
use crate::tui::app::App;
use crate::tui::{Keymap, theme::Theme};

/// An explorer on the glass of `setup` (a test that needs another size or seed).
pub(crate) fn app_of(setup: Setup) -> App {
    let session = Session::new(setup).expect("the test glass prepares");
    App::new(session, Keymap::default(), Theme::default())
}

/// The test glass under `protocol`.
pub(crate) fn app_with(protocol: Protocol) -> App {
    app_of(Setup {
        params: ModelParams::with_size(8),
        seed: 3,
        preparation: Preparation::POORLY_AGED,
        protocol,
    })
}

/// The test glass under the default protocol.
pub(crate) fn app() -> App {
    app_with(Protocol::default())
}
