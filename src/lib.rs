//! qmep: memory formation under cyclic shear in the quenched mesoscopic elasto-plastic model.
//!
//! Layers, arrows pointing one way: [`model`] is the physics core and uses nothing of ours;
//! protocols and observables sit on it; [`cli`] (and the explorer) are thin layers over both.

pub mod benchmark;
pub mod cli;
pub mod config;
pub mod io;
pub mod model;
pub mod protocol;
pub mod scenario;
pub mod tui;
