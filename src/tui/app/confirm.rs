//! Questions before what cannot be taken back or takes long: quitting, and requests that are
//! valid but absurd (a run of days, an amplitude far beyond the physical range). A component: it
//! owns the question and, while it is open, the keys (the keymap's confirm context: y or Enter
//! says yes, n or Esc says no).

use super::{App, Effect, Glass};
use crate::session::Session;
use crate::text::plural;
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

/// What no save holds of a glass.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Unsaved {
    /// Steps run since the save its history starts with (all of them if never saved).
    Steps(u64),
    /// The history no longer starts with the saved one (rewound or changed since); this many
    /// steps now.
    Changed(u64),
}

impl Unsaved {
    /// What no save holds of `s`, against the log length and state hash at its last save
    /// (`None`: never saved); `None` when nothing is unsaved (or there is nothing to lose).
    pub(super) fn of(s: &Session, mark: Option<(usize, u64)>) -> Option<Unsaved> {
        let len = s.log().len();
        if len == 0 {
            return None;
        }
        match mark {
            Some(m) if m == (len, s.state_hash()) => None,
            Some((m, h)) if m > 0 && m < len && s.hashes()[m - 1] == h => {
                Some(Unsaved::Steps((len - m) as u64))
            }
            Some((m, _)) if m > 0 => Some(Unsaved::Changed(len as u64)),
            _ => Some(Unsaved::Steps(len as u64)),
        }
    }

    /// The sentence's predicate: "has 2 steps no save holds".
    pub(super) fn predicate(self) -> String {
        match self {
            Unsaved::Steps(k) => format!("has {} no save holds", plural(k, "step")),
            Unsaved::Changed(k) => {
                format!(
                    "has changed since its last save ({} now)",
                    plural(k, "step")
                )
            }
        }
    }

    /// The pronoun for what is lost.
    pub(super) fn pronoun(self) -> &'static str {
        match self {
            Unsaved::Steps(k) if k > 1 => "they",
            _ => "it",
        }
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
        let text = self.quit_question();
        self.confirm.ask(text, Action::QuitNow);
        None
    }

    /// The quit question: what a quit loses of glass A (the session), of glass B in compare
    /// mode, of the tour being written and of a running sweep; or that nothing is lost.
    fn quit_question(&self) -> String {
        let save = self.keymap.key_of("save");
        let a = Unsaved::of(self.glass(Glass::A), self.saved);
        let b = self.b_unsaved_steps();
        let steps = if !self.compare.is_open() {
            match a {
                None => "the session has no unsaved steps.".to_string(),
                Some(u) => format!(
                    "The session {}: {} will be lost (n, then {save} saves it).",
                    u.predicate(),
                    u.pronoun()
                ),
            }
        } else {
            match (a, b) {
                (None, None) => "glasses A and B have no unsaved steps.".to_string(),
                (Some(u), None) => format!(
                    "Glass A {}: {} will be lost (n, then {save} saves both); glass B (compare \
                     mode) has no unsaved steps.",
                    u.predicate(),
                    u.pronoun()
                ),
                (None, Some(u)) => format!(
                    "Glass A has no unsaved steps; glass B (compare mode) {}: {} will be lost \
                     (n, then {save} saves both).",
                    u.predicate(),
                    u.pronoun()
                ),
                (Some(ua), Some(ub)) => format!(
                    "Glass A {}; glass B (compare mode) {}: they will be lost (n, then {save} \
                     saves both).",
                    ua.predicate(),
                    ub.predicate()
                ),
            }
        };
        let draft = self.author.unsaved().then(|| {
            format!(
                " The tour being written is not saved: it will be lost ({}, then s saves it).",
                self.keymap.key_of("write-tour")
            )
        });
        let sweep = self
            .sweep
            .running()
            .then_some(" The sweep running stops (its points are not kept).");
        if a.is_none() && b.is_none() && draft.is_none() && sweep.is_none() {
            return format!("Quit qmep? Nothing is lost: {steps}");
        }
        let mut steps = steps;
        if let Some(c) = steps.get(..1) {
            steps = c.to_uppercase() + &steps[1..];
        }
        format!(
            "Quit qmep? {steps}{}{}",
            draft.unwrap_or_default(),
            sweep.unwrap_or_default()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::session::{Protocol, Step};

    fn app(dir: &std::path::Path) -> App {
        crate::tui::testing::app_with(Protocol {
            amplitude: 0.03,
            max_cycles: 200,
            ..Protocol::default()
        })
        .with_options(super::super::Options {
            out_dir: dir.to_path_buf(),
            ..Default::default()
        })
    }

    fn question(a: &mut App) -> String {
        a.update(Action::Quit);
        let q = a.question().expect("q asks").text.clone();
        a.update(Action::Cancel);
        assert!(a.question().is_none() && !a.quitting());
        q
    }

    fn run(a: &mut App, step: Step) {
        a.update(Action::Sim(step));
        a.settle();
    }

    #[test]
    fn the_quit_question_says_what_each_glass_loses() {
        let dir = tempfile::tempdir().unwrap();
        let mut a = app(dir.path());
        assert_eq!(
            question(&mut a),
            "Quit qmep? Nothing is lost: the session has no unsaved steps."
        );
        run(&mut a, Step::Cycle);
        assert_eq!(
            question(&mut a),
            "Quit qmep? The session has 1 step no save holds: it will be lost (n, then s saves \
             it)."
        );
        a.update(Action::Save);
        run(&mut a, Step::Cycle);
        run(&mut a, Step::Cycle);
        assert!(
            question(&mut a).contains("The session has 2 steps no save holds: they will be lost"),
            "the steps since the save"
        );
        a.update(Action::RewindStart);
        a.settle();
        run(&mut a, Step::Half);
        assert!(
            question(&mut a).contains("The session has changed since its last save (1 step now)"),
            "a history that no longer starts with the saved one"
        );
        // Compare mode, both saved: nothing lost.
        a.update(Action::Save);
        a.update(Action::Compare);
        assert_eq!(
            question(&mut a),
            "Quit qmep? Nothing is lost: glasses A and B have no unsaved steps."
        );
        // B only.
        a.update(Action::CompareFocus);
        run(&mut a, Step::Cycle);
        assert_eq!(
            question(&mut a),
            "Quit qmep? Glass A has no unsaved steps; glass B (compare mode) has 1 step no save \
             holds: it will be lost (n, then s saves both)."
        );
        // Both.
        a.update(Action::CompareFocus);
        run(&mut a, Step::Cycle);
        run(&mut a, Step::Cycle);
        assert_eq!(
            question(&mut a),
            "Quit qmep? Glass A has 2 steps no save holds; glass B (compare mode) has 1 step no \
             save holds: they will be lost (n, then s saves both)."
        );
        // A only: the save records both, then A moves on.
        a.update(Action::Save);
        run(&mut a, Step::Cycle);
        assert_eq!(
            question(&mut a),
            "Quit qmep? Glass A has 1 step no save holds: it will be lost (n, then s saves \
             both); glass B (compare mode) has no unsaved steps."
        );
        // The leave question says the same of B, and nothing when B is saved.
        a.update(Action::Compare);
        assert!(a.question().is_none() && !a.compare().is_open(), "B saved");
        a.update(Action::Compare);
        a.update(Action::CompareFocus);
        run(&mut a, Step::Cycle);
        a.update(Action::Compare);
        assert_eq!(
            a.question().unwrap().text,
            "Leave compare mode? Glass B (cycle 4) has 1 step no save holds: it will be lost (n, \
             then s saves both). Glass A stays."
        );
    }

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
