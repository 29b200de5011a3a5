//! Scenarios: a prepared glass, a protocol and a recorded list of commands, with state hashes to
//! check a replay against, and optional captions for guided tours. Headless; the explorer and
//! `qmep replay` both drive a [`Session`].

pub mod file;
pub mod replay;
pub mod session;
pub mod step;

pub use file::{Caption, Checkpoint, FORMAT_VERSION, Scenario};
pub use replay::{ReplayReport, replay};
pub use session::{Budget, CycleState, Done, Session, SessionError, Setup, StateSummary};
pub use step::{Protocol, Step};
