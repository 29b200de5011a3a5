//! Transition graphs of mesostates (docs/model.md §11) and what-if previews for the explorer.
//!
//! Nodes are stable configurations ℓ with their stability interval; each has one U and one D
//! transition. [`Graph::build`] explores them breadth first, [`Explorer`] on demand (a protocol
//! walk first, then breadth first); `scc` finds the strongly connected
//! components; `analyse` reads training cycles and return-point-memory tests off the graph and
//! checks them against direct simulation; [`export`] writes DOT and JSON; [`preview`](mod@preview) shows what
//! an avalanche would do without changing the state.

mod analyse;
mod build;
mod cursor;
mod error;
pub mod export;
pub mod local;
mod nodes;
pub mod preview;
mod scc;
mod store;

pub use analyse::{
    ComponentInfo, CycleStates, Fixed, GraphCycle, RpmCheck, SimCycle, SubLoop, Walk,
    component_info, cycle, cycle_agrees, cycle_on, drive, drive_on, rpm_check, rpm_check_on,
    simulate_training, subloops, subloops_on, training_cycle, training_cycle_on,
};
pub use build::{BuildOptions, Explorer};
pub use error::GraphError;
pub use local::{LocalCycle, Neighbourhood, Transition, neighbourhood};
pub use nodes::{Dir, Edge, Graph, GraphStats, Node, Target};
pub use preview::{Preview, What, preview};
pub use scc::{Components, components};
