//! Protocols on top of the physics core: oscillatory driving, limit-cycle detection, training,
//! the named states of the paper's cycle (T, Y, T′, X, X′, Y′, T″, T̃) and read-outs.
//!
//! Everything here drives a [`crate::model::Lattice`] through its public API; nothing knows about
//! terminals or files.

mod alternate;
mod amplitude;
mod budget;
mod cycle;
mod drive;
mod error;
mod limit;
pub mod readout;
mod sample;
mod states;
pub mod train;
mod trained;

pub use alternate::{alternating_round, train_alternating};
pub use amplitude::{AmplitudeError, check_amplitude};
pub use budget::{Budget, Meter, Status, TrainProgress};
pub use cycle::{CycleStats, LegStats, Phase, full_cycle, half_cycle, quarter_cycle};
pub use drive::{AvalancheEnd, AvalancheStart, CycleDriver, LightTick, Tick};
pub use error::ProtocolError;
pub use limit::{CycleClass, CycleDetector, LimitCycle, LimitSearch, StateHistory};
pub use readout::{ReadoutCycle, ReadoutKind, ReadoutPoint, parallel_readout, sequential_readout};
pub use sample::{TrainSummary, train_sample};
pub use states::{NamedStates, RpmDistances, named_states};
pub use train::{TrainOutcome, TrainingRun, train, train_fixed};
pub use trained::{TState, Trained, train_to};
