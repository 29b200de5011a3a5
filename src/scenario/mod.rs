//! Scenarios: a prepared glass, a protocol and a recorded list of commands, with state hashes to
//! check a replay against, and optional captions for guided tours. Headless; the explorer and
//! `qmep replay` both drive a [`crate::session::Session`] with them.

pub mod file;
pub mod replay;

pub use file::{Caption, Checkpoint, FORMAT_VERSION, Scenario, Watch};
pub use replay::{ReplayReport, replay};
