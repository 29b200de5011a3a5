//! Undo of what discards a session: a new sample (S, L, G), an opened scenario (O and the
//! picker), a return to the tour that drops a detour. The session put aside is kept whole, with
//! its history, so an undo gives it back exactly; a few are kept, the oldest go first.

use std::path::PathBuf;

use super::tour::Tour;
use crate::session::Session;

/// Sessions kept for undo (each holds its history and checkpoints).
pub(super) const KEEP: usize = 4;

/// A session put aside, with what went with it on screen.
#[derive(Debug)]
pub struct Kept {
    /// The session, history and all.
    pub session: Session,
    /// The tour it was on, if any.
    pub tour: Option<Tour>,
    /// Whether it followed the tour (else it was a detour).
    pub on_tour: bool,
    /// The title shown.
    pub title: String,
    /// The scenario file it came from.
    pub source: Option<PathBuf>,
    /// What it was, in words ("32×32, seed 7, poorly aged glass after 12 steps").
    pub what: String,
}

/// The undo and redo stacks.
#[derive(Debug, Default)]
pub struct Undo {
    back: Vec<Kept>,
    forth: Vec<Kept>,
}

impl Undo {
    /// Keeps a session that is being replaced; a new discard forgets what was undone.
    pub fn keep(&mut self, k: Kept) {
        self.forth.clear();
        push(&mut self.back, k);
    }

    /// Takes the last session put aside (undo) or undone (redo).
    pub fn take(&mut self, redo: bool) -> Option<Kept> {
        if redo {
            self.forth.pop()
        } else {
            self.back.pop()
        }
    }

    /// Keeps the session an undo (or a redo) replaced, for the way back.
    pub fn give(&mut self, redo: bool, k: Kept) {
        push(
            if redo {
                &mut self.back
            } else {
                &mut self.forth
            },
            k,
        );
    }

    /// How many undos (and redos) are possible.
    pub fn depth(&self) -> (usize, usize) {
        (self.back.len(), self.forth.len())
    }
}

fn push(v: &mut Vec<Kept>, k: Kept) {
    if v.len() >= KEEP {
        v.remove(0);
    }
    v.push(k);
}

/// A session in words, for the undo messages.
pub(super) fn describe(s: &Session) -> String {
    format!(
        "{} after {}",
        super::sample_words(s.setup()),
        crate::text::plural(s.log().len() as u64, "step")
    )
}

impl super::App {
    /// `U` (or `ctrl+r`, `redo`): the session put aside last comes back whole, and the one on
    /// screen is kept for the way back.
    pub(super) fn undo_redo(&mut self, redo: bool) {
        if self.refuse_while_busy() {
            return;
        }
        let Some(k) = self.undo.take(redo) else {
            self.status = if redo {
                "nothing to redo".into()
            } else {
                format!(
                    "nothing to undo: {} undoes a new sample, an opened scenario or a return to \
                     the tour",
                    self.keymap.key_of("undo")
                )
            };
            return;
        };
        let what = k.what.clone();
        let now = self.swap_in(k);
        self.undo.give(redo, now);
        self.status = format!(
            "{}: back to {what} ({} undoes further, {} redoes)",
            if redo { "redone" } else { "undone" },
            self.keymap.key_of("undo"),
            self.keymap.key_of("redo")
        );
    }

    /// Puts a kept session (with its tour, title and file) on screen; returns the one it replaces.
    fn swap_in(&mut self, k: Kept) -> Kept {
        self.play.stop();
        let on_tour = self.on_tour();
        let what = describe(&self.session);
        let session = self.replace_session(k.session);
        let old = Kept {
            session,
            tour: std::mem::replace(&mut self.tour, k.tour),
            on_tour,
            title: std::mem::replace(&mut self.title, k.title),
            source: std::mem::replace(&mut self.source, k.source),
            what,
        };
        // A state of its own for the tour: on it again if it was on it when it was put aside.
        self.edits += 1;
        if k.on_tour
            && let Some(t) = &mut self.tour
        {
            t.edits_at = self.edits;
        }
        old
    }
}
