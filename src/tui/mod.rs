//! The terminal explorer: Elm-style. [`App`] holds the state, [`App::update`] is the only place
//! that changes it, rendering is `impl Widget for &App`, and the keymap turns keys into
//! [`Action`]s. The event loop in [`run()`] is synchronous: long commands run in time slices so
//! `Esc` can cancel them and the screen stays live.

pub mod action;
pub mod keymap;
pub mod theme;

pub use action::Action;
pub use keymap::{Context, Keymap};
pub mod app;
pub mod bench;
pub mod data;
pub mod export;
pub mod glossary;
pub mod graph_panel;
pub mod heatmap;
pub mod picker;
pub mod run;
pub mod settings;
pub mod view;

pub use app::{App, Field, View};
pub use run::run;
