//! Why a graph could not be built or read.

use super::Dir;
use crate::model::ModelError;
use crate::protocol::AmplitudeError;

/// Why a graph could not be built or read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GraphError {
    /// The engine stopped (landscape full, stress out of range, …).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The start state is mid-avalanche.
    #[error("the start state is mid-avalanche; relax it before building its graph")]
    StartUnstable,
    /// A bad option.
    #[error("invalid {what} = {value}: expected {expected}")]
    Invalid {
        /// Which option.
        what: &'static str,
        /// The value given.
        value: String,
        /// What is allowed.
        expected: &'static str,
    },
    /// A bad driving amplitude.
    #[error(transparent)]
    Amplitude(#[from] AmplitudeError),
    /// A walk on the graph needed an edge that was not explored.
    #[error(
        "the walk needs the {} edge of node {node} (strain {strain:.6}), which is {why}; widen \
         --window or raise --max-nodes",
        .dir.letter()
    )]
    Unexplored {
        /// The node the walk was at.
        node: u32,
        /// The edge it needed.
        dir: Dir,
        /// The edge's trigger strain.
        strain: f64,
        /// Why it is missing: "outside the window", "past the node budget", or the avalanche error.
        why: String,
    },
    /// A walk went round a cycle of transitions at one strain (the drive would never end).
    #[error(
        "transitions cycle forever at one strain through node {node}; the drive would never settle"
    )]
    Runaway {
        /// A node on the cycle.
        node: u32,
    },
}
