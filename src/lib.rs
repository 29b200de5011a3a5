//! qmep: memory formation under cyclic shear in the quenched mesoscopic elasto-plastic model.
//!
//! Layers, arrows pointing one way: [`model`] is the physics core and uses nothing of ours;
//! protocols and observables sit on it; [`cli`] (and the explorer) are thin layers over both.

// The surface is deliberate: every public item is documented, and an item `pub` in a module
// that is not reachable from here is `pub(crate)` instead.
#![warn(missing_docs, unreachable_pub)]

pub mod benchmark;
pub mod cli;
pub mod config;
pub mod ensemble;
pub mod graph;
pub mod io;
pub mod model;
pub mod observe;
pub mod preisach;
pub mod protocol;
pub mod report;
pub mod scenario;
pub mod session;
pub mod text;
pub mod tui;
