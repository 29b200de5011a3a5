//! The terminal explorer: Elm-style. [`App`] holds the state, [`App::update`] is the only place
//! that changes it, rendering is `impl Widget for &App`, and the keymap turns keys into
//! [`Action`]s. The event loop in [`run()`] is synchronous: long commands run in time slices so
//! `Esc` can cancel them and the screen stays live.

pub mod action;
mod keymap;
pub mod theme;

pub use action::Action;
pub use keymap::{Context, Keymap};
pub mod app;
pub mod bench;
mod data;
mod export;
mod glossary;
mod graph_panel;
mod heatmap;
mod picker;
pub mod run;
pub mod settings;
#[cfg(test)]
mod testing;
pub mod view;

pub use app::{App, Field, View};
pub use run::run;
