//! Questions before what cannot be taken back or takes long: quitting, and requests that are
//! valid but absurd (a run of days, an amplitude far beyond the physical range). A component: it
//! owns the question and, while it is open, the keys (the keymap's confirm context: y or Enter
//! says yes, n or Esc says no).

use super::messages::plural;
use super::{App, Effect, Glass};
use crate::tui::action::Action;

/// An open question and what a yes does.
#[derive(Debug, Clone, PartialEq)]
pub struct Question {
    /// The question, one or more sentences.
    pub text: String,
    /// What yes does.
    pub then: Action,
}

/// The question box.
#[derive(Debug, Default)]
pub struct Confirm {
    open: Option<Question>,
    /// The next check of an absurd request lets it through (the user said yes to it).
    granted: bool,
}

impl Confirm {
    /// The open question.
    pub fn question(&self) -> Option<&Question> {
        self.open.as_ref()
    }

    /// Whether a question is open.
    pub fn is_open(&self) -> bool {
        self.open.is_some()
    }

    /// Asks `text`; a yes does `then`.
    pub(super) fn ask(&mut self, text: String, then: Action) {
        self.open = Some(Question { text, then });
    }

    /// Yes: the question closes and its action follows, let through the checks once.
    pub(super) fn yes(&mut self) -> Option<Effect> {
        let q = self.open.take()?;
        self.granted = true;
        Some(Effect::Then(q.then))
    }

    /// No: the question closes; false if none was open.
    pub(super) fn no(&mut self) -> bool {
        self.open.take().is_some()
    }

    /// Whether the request being checked was confirmed (once: the grant is used up).
    pub(super) fn take_grant(&mut self) -> bool {
        std::mem::replace(&mut self.granted, false)
    }
}

impl App {
    /// `q`: asks first, saying what would be lost; `q` again (or y) quits.
    pub(super) fn ask_quit(&mut self) -> Option<Effect> {
        if self
            .confirm
            .question()
            .is_some_and(|q| q.then == Action::QuitNow)
        {
            return self.confirm.yes();
        }
        let draft = if self.author.unsaved() {
            format!(
                " The tour being written is not saved ({}, then s saves it).",
                self.keymap.key_of("write-tour")
            )
        } else {
            String::new()
        };
        let lost = if self.unsaved() {
            let n = self.glass(Glass::A).log().len() as u64;
            format!(
                "{} of this session {} not saved (n, then {} saves).",
                plural(n, "step"),
                if n == 1 { "is" } else { "are" },
                self.keymap.key_of("save")
            )
        } else {
            "Nothing is lost: the session has no unsaved steps.".into()
        };
        let sweep = if self.sweep.running() {
            " The sweep running stops (its points are not kept)."
        } else {
            ""
        };
        let b = if self.b_unsaved() {
            format!(
                " Glass B of compare mode has {} no save recorded.",
                plural(self.glass(Glass::B).log().len() as u64, "step")
            )
        } else {
            String::new()
        };
        self.confirm.ask(
            format!("Quit qmep? {lost}{b}{draft}{sweep}"),
            Action::QuitNow,
        );
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_yes_does_the_action_once_and_a_no_nothing() {
        let mut c = Confirm::default();
        assert!(!c.is_open() && c.yes().is_none());
        c.ask("quit?".into(), Action::Quit);
        assert_eq!(c.question().unwrap().text, "quit?");
        assert_eq!(c.yes(), Some(Effect::Then(Action::Quit)));
        assert!(!c.is_open());
        assert!(c.take_grant(), "the action it does passes its check");
        assert!(!c.take_grant(), "once");
        c.ask("run for days?".into(), Action::Quit);
        assert!(c.no());
        assert!(!c.is_open() && !c.take_grant());
    }
}
