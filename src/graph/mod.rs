//! Transition graphs of mesostates (spec §9) and what-if previews for the explorer.
//!
//! Nodes are stable configurations ℓ with their stability interval; each has one U and one D
//! transition. [`Graph::build`] explores them breadth first; [`scc`] finds the strongly connected
//! components; [`analyse`] reads training cycles and return-point-memory tests off the graph and
//! checks them against direct simulation; [`export`] writes DOT and JSON; [`preview`] shows what
//! an avalanche would do without changing the state.

pub mod analyse;
pub mod build;
mod cursor;
pub mod export;
pub mod preview;
pub mod scc;
pub mod store;

pub use analyse::{
    ComponentInfo, CycleStates, GraphCycle, RpmCheck, SimCycle, SubLoop, component_info,
    cycle_agrees, drive, rpm_check, simulate_training, subloops, training_cycle,
};
pub use build::{BuildOptions, Dir, Edge, Graph, GraphError, GraphStats, Node, Target};
pub use preview::{Preview, What, preview};
pub use scc::{Components, components};
