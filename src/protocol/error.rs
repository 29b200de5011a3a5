//! The errors of the protocol layer: the engine's, and a refused amplitude.

use std::fmt;

use super::amplitude::AmplitudeError;
use crate::model::ModelError;

/// Why a protocol did not run to its end.
#[derive(Debug, Clone, PartialEq)]
pub enum ProtocolError {
    /// The engine stopped (an endless avalanche, a full landscape, …).
    Model(ModelError),
    /// The amplitude asked for is not a driving amplitude.
    Amplitude(AmplitudeError),
}

impl fmt::Display for ProtocolError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ProtocolError::Model(e) => e.fmt(f),
            ProtocolError::Amplitude(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for ProtocolError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ProtocolError::Model(e) => Some(e),
            ProtocolError::Amplitude(e) => Some(e),
        }
    }
}

impl From<ModelError> for ProtocolError {
    fn from(e: ModelError) -> Self {
        ProtocolError::Model(e)
    }
}

impl From<AmplitudeError> for ProtocolError {
    fn from(e: AmplitudeError) -> Self {
        ProtocolError::Amplitude(e)
    }
}
