//! Why a session could not be built or a command could not start.

use std::fmt;

use super::super::step::SettingsError;
use crate::model::ModelError;
use crate::protocol::AmplitudeError;

/// A refused session or command. The message says what is wrong; it names no key or button (the
/// explorer adds those).
#[derive(Debug, Clone, PartialEq)]
pub enum SessionError {
    /// The parameters or the preparation are invalid, or preparing the glass failed.
    Model(ModelError),
    /// The protocol settings are invalid.
    Protocol(SettingsError),
    /// An amplitude setting is not a driving amplitude.
    Amplitude(AmplitudeError),
    /// A read-out sweep of this many points (1 to 1000 are allowed).
    ReadoutPoints(u32),
    /// A command is already running.
    Busy,
    /// A read-out needs a zero-strain state at rest.
    NotAtZeroStrain,
}

impl fmt::Display for SessionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SessionError::Model(e) => e.fmt(f),
            SessionError::Protocol(e) => e.fmt(f),
            SessionError::Amplitude(e) => e.fmt(f),
            SessionError::ReadoutPoints(n) => {
                write!(f, "a read-out of {n} points: expected 1 to 1000 points")
            }
            SessionError::Busy => write!(
                f,
                "a command is already running: cancel it or let it finish first"
            ),
            SessionError::NotAtZeroStrain => write!(
                f,
                "a read-out starts from a zero-strain state: finish the half or full cycle first"
            ),
        }
    }
}

impl std::error::Error for SessionError {}

impl From<ModelError> for SessionError {
    fn from(e: ModelError) -> Self {
        SessionError::Model(e)
    }
}

impl From<SettingsError> for SessionError {
    fn from(e: SettingsError) -> Self {
        SessionError::Protocol(e)
    }
}

impl From<AmplitudeError> for SessionError {
    fn from(e: AmplitudeError) -> Self {
        SessionError::Amplitude(e)
    }
}
