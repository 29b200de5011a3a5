//! The errors of the protocol layer: the engine's, and a refused amplitude.

use super::amplitude::AmplitudeError;
use crate::model::ModelError;

/// Why a protocol did not run to its end.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProtocolError {
    /// The engine stopped (an endless avalanche, a full landscape, …).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The amplitude asked for is not a driving amplitude.
    #[error(transparent)]
    Amplitude(#[from] AmplitudeError),
}
