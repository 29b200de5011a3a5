//! Release-mode benchmarks: what `qmep bench` measures. Nothing here is used by the physics.

pub mod accuracy;
pub mod compare;
pub mod engine;
pub mod explorer;
