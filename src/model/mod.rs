//! The physics core: the QMEP lattice, its quenched landscape, the Eshelby interaction and
//! quasi-static dynamics. No terminal, no files, no threads.

pub(crate) mod aligned;
mod brent;
mod dynamics;
mod error;
pub mod fixed;
mod fused;
pub mod kernel;
pub mod landscape;
mod lattice;
mod local;
pub mod params;
pub(crate) mod pass;
pub mod prepare;
mod preset;
pub(crate) mod rng;
mod trail;
mod words;

pub use brent::Brent;
pub use dynamics::{Advance, Avalanche, DriveStats, NoObserver, Observer, Recorder, SlipEvent};
pub use error::ModelError;
pub use kernel::{Bulk, Discretization, Kernel, KernelParams, Strength};
pub use lattice::{Lattice, Physics, config_hash};
pub use params::{AvalancheRule, ModelParams};
pub use pass::{Isa, IsaKind};
pub use prepare::{PrepReport, Preparation, prepare};
pub use preset::{ModelSpec, Overrides, PrepChoice, Preset};
pub use words::{Choice, WordError, Words};

/// What the benchmarks, the examples and the engine's integration tests reach inside the engine
/// for: not part of the library's surface, and free to change with the engine.
#[doc(hidden)]
pub mod internals {
    pub use super::rng::weibull2_variant;
}

/// The stroboscopic (Hamming) distance between two configurations: the fraction of cells on
/// different branches (the paper's Eq. 1).
pub fn distance(a: &[i32], b: &[i32]) -> f64 {
    assert_eq!(a.len(), b.len());
    let diff = a.iter().zip(b).filter(|(x, y)| x != y).count();
    diff as f64 / a.len() as f64
}

/// Builds the physics for `params` and a prepared realization with landscape seed `seed`.
pub fn build(
    params: ModelParams,
    seed: u64,
    prep: Preparation,
) -> Result<(Lattice, PrepReport), ModelError> {
    let phys = Physics::new(params)?;
    prepare(&phys, seed, prep)
}
