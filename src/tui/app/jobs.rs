//! The explorer's background work besides the session's own command: a session being rebuilt
//! beside the one on screen (a tour state, an opened scenario, a new sample), the goal of a
//! rewind the session is working on, an export being written, and the counters a running step
//! started from (to say afterwards what it did).

use std::path::PathBuf;

use super::messages::Before;
use crate::scenario::Scenario;
use crate::session::{Rebuild, Session};
use crate::tui::export::ExportJob;

/// What a rewind in progress is for.
#[derive(Debug, Clone, PartialEq)]
pub struct Goal {
    /// Said when it arrives, e.g. "back to the end of cycle 12".
    pub what: String,
    /// The tour position it returns to, for tour navigation.
    pub tour_pos: Option<usize>,
}

/// The session as it was before the rewinds since the last own step: a forward jump goes back
/// into it instead of simulating again, and Esc during a rewind returns to it.
#[derive(Debug, Clone)]
pub(super) struct Future {
    /// The session before the rewinds.
    pub(super) session: Session,
    /// The explorer's edit count when the last rewind arrived ([`Future::PENDING`] while one
    /// runs): the copy is the session's future only while nothing else changed it.
    pub(super) edits: u64,
}

impl Future {
    /// The edit count of a future whose rewind is still running.
    pub(super) const PENDING: u64 = u64::MAX;
}

/// The background work in progress.
#[derive(Debug, Default)]
pub struct Jobs {
    /// A session being built in time slices.
    pub(super) rebuild: Option<Rebuild>,
    /// Said when the rebuild arrives.
    pub(super) rebuild_note: String,
    /// The scenario being opened (and its file): it becomes the tour when its glass is ready.
    pub(super) opening: Option<(Scenario, Option<PathBuf>)>,
    /// A rewind the session is working on: what it is for.
    pub(super) rewinding: Option<Goal>,
    /// What the session was before the last rewinds.
    pub(super) future: Option<Future>,
    /// An export being written on its thread.
    pub(super) export: Option<ExportJob>,
    /// The session's counters when the running step started.
    pub(super) before: Option<Before>,
}

impl Jobs {
    /// The rebuild in progress.
    pub fn rebuild(&self) -> Option<&Rebuild> {
        self.rebuild.as_ref()
    }

    /// The rewind in progress and what it is for.
    pub fn rewinding(&self) -> Option<&Goal> {
        self.rewinding.as_ref()
    }

    /// Whether a rebuild or a rewind is in progress.
    pub fn going_back(&self) -> bool {
        self.rebuild.is_some() || self.rewinding.is_some()
    }

    /// Whether an export is being written.
    pub fn exporting(&self) -> bool {
        self.export.is_some()
    }
}
