//! Compare mode: two glasses side by side. Glass B starts as a copy of the session (same
//! glass, same history), and the teacher then drives the two differently: one trained below
//! ε_irr and one above, T against T′, another ε_T. A component: it owns the glass the keys do
//! not drive at the moment (parked with what belongs to it: its Δσ reference, the future a
//! rewind left, the counters of its running step), which glass that is, and lockstep.
//!
//! The keys always drive `App::session`; `d` swaps the parked glass in, so every key (steps,
//! rewinds, jumps, prompts, read-outs) works on B exactly as on A. With lockstep on, a step
//! started on the focused glass starts on the parked one too, and both run in the explorer's
//! time slices. A save records A as the scenario and B as its `compare` glass; `qmep replay`
//! checks both.

use std::time::Duration;

mod load;

use super::confirm::Unsaved;
use super::jobs::Future;
use super::messages::{self, Before};
use super::{App, Effect, View};
use crate::session::{Budget, Session, SessionError, Step};
use crate::tui::action::Action;

/// One of the two glasses of compare mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Glass {
    /// The glass the session had when compare mode opened (left map).
    A,
    /// The second glass (right map).
    B,
}

impl Glass {
    /// "A" or "B".
    pub fn label(self) -> &'static str {
        match self {
            Glass::A => "A",
            Glass::B => "B",
        }
    }

    /// The other one.
    pub fn other(self) -> Glass {
        match self {
            Glass::A => Glass::B,
            Glass::B => Glass::A,
        }
    }
}

/// A glass the keys do not drive now, with what belongs to it.
#[derive(Debug)]
pub(super) struct Parked {
    pub(super) session: Session,
    /// Local stresses before its last step (its Δσ field).
    pub(super) stress_mark: Vec<f64>,
    /// What a rewind of it left behind.
    pub(super) future: Option<Future>,
    /// Its counters when its running step (a lockstep one) started.
    pub(super) before: Option<Before>,
}

/// What the screen draws of one glass in compare mode.
#[derive(Debug, Clone, Copy)]
pub struct GlassView<'a> {
    /// Which one.
    pub glass: Glass,
    /// Its session.
    pub session: &'a Session,
    /// Its Δσ reference.
    pub stress_mark: &'a [f64],
    /// Whether the keys drive it.
    pub focused: bool,
}

#[derive(Debug)]
struct Pair {
    parked: Parked,
    /// The glass in `App::session`.
    focus: Glass,
    lockstep: bool,
    /// B's log length and state hash when it was made or last saved.
    b_mark: (usize, u64),
}

/// Compare mode: closed, or the parked glass and the settings.
#[derive(Debug, Default)]
pub struct Compare {
    pair: Option<Pair>,
    /// What the parked glass's lockstep step did, when it ended before the focused one's.
    pub(super) note: Option<String>,
    /// The cycle a forward jump (`g`) goes to: in lockstep each glass goes there.
    pub(super) jump: Option<u64>,
    /// Glass B being built from a saved scenario.
    loading: Option<load::Loading>,
}

impl Compare {
    /// Whether compare mode is open.
    pub fn is_open(&self) -> bool {
        self.pair.is_some()
    }

    /// The glass the keys drive (None: compare mode is closed).
    pub fn focus(&self) -> Option<Glass> {
        self.pair.as_ref().map(|p| p.focus)
    }

    /// Whether every step drives both glasses.
    pub fn lockstep(&self) -> bool {
        self.pair.as_ref().is_some_and(|p| p.lockstep)
    }

    /// The glass the keys do not drive now.
    pub fn parked(&self) -> Option<&Session> {
        self.pair.as_ref().map(|p| &p.parked.session)
    }

    /// Whether the parked glass is running a step.
    pub fn parked_busy(&self) -> bool {
        self.pair.as_ref().is_some_and(|p| p.parked.session.busy())
    }

    /// The status bar's field: which glass the keys drive, and lockstep.
    pub fn status_field(&self) -> Option<String> {
        let p = self.pair.as_ref()?;
        Some(format!(
            "glass {}, lockstep {}",
            p.focus.label(),
            if p.lockstep { "on" } else { "off" }
        ))
    }

    /// Works on the parked glass's step within `budget`; what it did, when it finished.
    pub(super) fn work_parked(&mut self, budget: Duration) -> Option<String> {
        let p = self.pair.as_mut()?;
        let g = p.focus.other();
        let s = &mut p.parked.session;
        if !s.busy() || !s.work(Budget::Time(budget)) {
            return None;
        }
        Some(p.parked.finished(g))
    }

    /// Esc: stops the parked glass's step (what ran stays, recorded as a partial step); what it
    /// did, if one ran.
    pub(super) fn cancel_parked(&mut self) -> Option<String> {
        let p = self.pair.as_mut()?;
        if !p.parked.session.busy() {
            return None;
        }
        p.parked.session.cancel();
        let _ = p.parked.session.take_event();
        let b = p.parked.before.take()?;
        Some(format!(
            "{}: {}",
            p.focus.other().label(),
            messages::cancelled(&b, &p.parked.session)
        ))
    }
}

impl Parked {
    /// Says what its finished step did.
    fn finished(&mut self, g: Glass) -> String {
        let e = self.session.take_event();
        let text = match (self.before.take(), e) {
            (Some(b), e) => messages::finished(&b, &self.session, e),
            (None, Some(e)) => messages::event_text(&e),
            (None, None) => "done".into(),
        };
        format!("{}: {text}", g.label())
    }
}

impl App {
    /// Compare mode.
    pub fn compare(&self) -> &Compare {
        &self.compare
    }

    /// The two glasses of compare mode, A then B (None when it is closed).
    pub fn glasses(&self) -> Option<[GlassView<'_>; 2]> {
        let p = self.compare.pair.as_ref()?;
        let here = GlassView {
            glass: p.focus,
            session: &self.session,
            stress_mark: &self.stress_mark,
            focused: true,
        };
        let there = GlassView {
            glass: p.focus.other(),
            session: &p.parked.session,
            stress_mark: &p.parked.stress_mark,
            focused: false,
        };
        Some(match p.focus {
            Glass::A => [here, there],
            Glass::B => [there, here],
        })
    }

    /// The session of glass `g` in compare mode (the session itself when it is closed).
    pub fn glass(&self, g: Glass) -> &Session {
        match &self.compare.pair {
            Some(p) if p.focus != g => &p.parked.session,
            _ => &self.session,
        }
    }

    /// Whether glass B has steps no save holds (false when compare mode is closed).
    pub fn b_unsaved(&self) -> bool {
        self.b_unsaved_steps().is_some()
    }

    /// What no save holds of glass B (since the last save, or since it was copied or loaded).
    pub(super) fn b_unsaved_steps(&self) -> Option<Unsaved> {
        let p = self.compare.pair.as_ref()?;
        Unsaved::of(self.glass(Glass::B), Some(p.b_mark))
    }

    /// Notes that a save recorded both glasses as they are.
    pub(super) fn compare_saved(&mut self) {
        let b = self.glass(Glass::B);
        let mark = (b.log().len(), b.state_hash());
        if let Some(p) = &mut self.compare.pair {
            p.b_mark = mark;
        }
    }

    /// The compare actions: open or leave (`C`), switch the driven glass (`d`), lockstep (`D`).
    pub(super) fn compare_key(&mut self, a: Action) -> Option<Effect> {
        match a {
            Action::Compare if self.compare.is_open() => self.ask_leave_compare(),
            Action::Compare => self.open_compare(),
            Action::LeaveCompare => self.leave_compare(),
            Action::CompareFocus => self.switch_glass(),
            Action::CompareLockstep => {
                let Some(p) = &mut self.compare.pair else {
                    return Some(self.not_comparing());
                };
                p.lockstep = !p.lockstep;
                Some(Effect::Say(if p.lockstep {
                    "lockstep on: every step drives both glasses (rewinds and jumps back move \
                     only the glass the keys drive)"
                        .into()
                } else {
                    format!(
                        "lockstep off: the keys drive glass {} only",
                        p.focus.label()
                    )
                }))
            }
            _ => None,
        }
    }

    /// What compare mode does not allow, and why: the tour waits, and what would replace a
    /// glass (a new sample, a scenario, an undo, the tour editor) waits for compare to close.
    pub(super) fn refused_in_compare(&self, a: Action) -> Option<Effect> {
        let p = self.compare.pair.as_ref()?;
        let leave = self.keymap.key_of("compare");
        let what = match a {
            Action::TourNext | Action::TourBack => {
                return Some(Effect::Say(format!(
                    "the tour waits while comparing: {leave} leaves compare mode, then {} goes \
                     back to it",
                    self.keymap.key_of("tour-next")
                )));
            }
            Action::OpenPicker if self.b_unsaved() => {
                return Some(Effect::Say(format!(
                    "glass B has steps no save holds: {} saves both, then {} puts a saved \
                     scenario in its place",
                    self.keymap.key_of("save"),
                    self.keymap.key_of("open")
                )));
            }
            Action::NewSample(_)
            | Action::PromptSeed
            | Action::PromptSize
            | Action::PromptPreparation => "a new sample",
            Action::Undo | Action::Redo => "an undo",
            Action::Author(crate::tui::action::AuthorKey::Open) => "writing a tour",
            _ => return None,
        };
        Some(Effect::Say(format!(
            "{what} would replace glass {}: {leave} leaves compare mode first",
            p.focus.label()
        )))
    }

    fn not_comparing(&self) -> Effect {
        Effect::Say(format!(
            "not comparing: {} opens compare mode (glass B starts as a copy of this one)",
            self.keymap.key_of("compare")
        ))
    }

    /// Why nothing that swaps or drops a glass can happen now, if something runs.
    fn compare_busy(&self) -> Option<Effect> {
        let busy = self.session.busy()
            || self.compare.parked_busy()
            || self.compare.loading.is_some()
            || self.jobs.going_back();
        busy.then(|| {
            Effect::Say(format!(
                "a step is running: {} stops it first",
                self.keymap.key_of("cancel")
            ))
        })
    }

    fn open_compare(&mut self) -> Option<Effect> {
        if let Some(e) = self.compare_busy() {
            return Some(e);
        }
        // On a tour saved in compare mode, B is the file's glass B.
        if let Some(t) = self.tour.as_ref().filter(|_| self.on_tour())
            && let Some(b) = t.scenario.compare.clone()
        {
            let name = format!("glass B of \"{}\"", t.scenario.name);
            return Some(self.load_b(*b, name));
        }
        self.play.stop();
        let b = self.session.clone();
        let b_mark = (b.log().len(), b.state_hash());
        self.compare.pair = Some(Pair {
            parked: Parked {
                session: b,
                stress_mark: self.stress_mark.clone(),
                future: None,
                before: None,
            },
            focus: Glass::A,
            lockstep: false,
            b_mark,
        });
        // The glass on screen is no longer the tour's alone: a detour.
        self.edits += 1;
        self.look.show_lower(View::Distances);
        let k = |n: &str| self.keymap.key_of(n);
        Some(Effect::Say(format!(
            "compare: B is a copy of A at cycle {}; the keys drive A, {} drives B, {} lockstep, \
             {} leaves",
            self.session.cycle(),
            k("compare-focus"),
            k("lockstep"),
            k("compare")
        )))
    }

    fn ask_leave_compare(&mut self) -> Option<Effect> {
        if let Some(e) = self.compare_busy() {
            return Some(e);
        }
        let Some(u) = self.b_unsaved_steps() else {
            return self.leave_compare();
        };
        self.confirm.ask(
            format!(
                "Leave compare mode? Glass B (cycle {}) {}: {} will be lost (n, then {} saves \
                 both). Glass A stays.",
                self.glass(Glass::B).cycle(),
                u.predicate(),
                u.pronoun(),
                self.keymap.key_of("save")
            ),
            Action::LeaveCompare,
        );
        None
    }

    fn leave_compare(&mut self) -> Option<Effect> {
        if !self.compare.is_open() {
            return None;
        }
        if let Some(e) = self.compare_busy() {
            return Some(e);
        }
        if self.compare.focus() == Some(Glass::B) {
            self.swap_glasses();
        }
        self.compare.pair = None;
        self.compare.note = None;
        self.edits += 1;
        Some(Effect::Say(format!(
            "left compare mode: glass B is gone, glass A stays (cycle {})",
            self.session.cycle()
        )))
    }

    fn switch_glass(&mut self) -> Option<Effect> {
        if !self.compare.is_open() {
            return Some(self.not_comparing());
        }
        if let Some(e) = self.compare_busy() {
            return Some(e);
        }
        self.play.stop();
        self.swap_glasses();
        let g = self.compare.focus().unwrap_or(Glass::A);
        let p = self.session.protocol();
        Some(Effect::Say(format!(
            "the keys drive glass {} (ε_T {:.4}, cycle {}); {} goes back to {}",
            g.label(),
            p.amplitude,
            self.session.cycle(),
            self.keymap.key_of("compare-focus"),
            g.other().label()
        )))
    }

    /// Puts the parked glass on screen for the keys and parks the other.
    fn swap_glasses(&mut self) {
        let Some(p) = &mut self.compare.pair else {
            return;
        };
        std::mem::swap(&mut self.session, &mut p.parked.session);
        std::mem::swap(&mut self.stress_mark, &mut p.parked.stress_mark);
        std::mem::swap(&mut self.jobs.future, &mut p.parked.future);
        p.focus = p.focus.other();
        let n = self.session.lattice().size();
        let old = p.parked.session.lattice().size();
        self.look.resized(n, old);
        self.edits += 1;
    }

    /// With lockstep on, starts `step` on the parked glass too (after it started on the
    /// focused one); what to add to the message when it was refused.
    pub(super) fn lockstep_start(&mut self, step: Step) -> Option<String> {
        let jump = self.compare.jump.take();
        let p = self.compare.pair.as_mut().filter(|p| p.lockstep)?;
        let g = p.focus.other();
        let s = &mut p.parked.session;
        // A jump goes to the same cycle on both, not by the same number of cycles.
        let step = match (jump, step) {
            (Some(n), Step::Cycles(_)) if n <= s.cycle() => {
                return Some(format!("{}: already past cycle {n}", g.label()));
            }
            (Some(n), Step::Cycles(_)) => Step::Cycles((n - s.cycle()).min(u32::MAX as u64) as u32),
            _ => step,
        };
        let mark = step.drives().then(|| s.lattice().stresses());
        let before = Before::of(step, s);
        match s.start(step) {
            Ok(()) => {
                if let Some(m) = mark {
                    p.parked.stress_mark = m;
                }
                p.parked.future = None;
                p.parked.before = Some(before);
                if s.busy() {
                    None
                } else {
                    Some(p.parked.finished(g))
                }
            }
            Err(e) => Some(format!("{}: {}", g.label(), refusal(&e))),
        }
    }
}

fn refusal(e: &SessionError) -> String {
    format!("not started ({e})")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::session::Protocol;

    pub(super) fn app() -> App {
        crate::tui::testing::app_with(Protocol {
            amplitude: 0.03,
            readout_points: 3,
            max_cycles: 200,
            ..Protocol::default()
        })
    }

    #[test]
    fn the_keys_drive_the_focused_glass_and_lockstep_drives_both() {
        let mut a = app();
        a.update(Action::Sim(Step::Cycle));
        a.settle();
        a.update(Action::Compare);
        assert_eq!(a.compare().focus(), Some(Glass::A));
        let copy = a.glass(Glass::B).state_hash();
        assert_eq!(copy, a.glass(Glass::A).state_hash(), "B starts as a copy");
        // One at a time: B at another ε_T, A untouched.
        a.update(Action::CompareFocus);
        assert_eq!(a.compare().focus(), Some(Glass::B));
        a.update(Action::Sim(Step::SetAmplitude(0.08)));
        a.update(Action::Sim(Step::Cycles(2)));
        a.settle();
        assert_eq!(a.glass(Glass::B).cycle(), 3);
        assert_eq!(a.glass(Glass::A).cycle(), 1);
        assert_eq!(a.glass(Glass::A).state_hash(), copy);
        // Lockstep: one key, both glasses.
        a.update(Action::CompareLockstep);
        assert!(a.compare().lockstep());
        a.update(Action::Sim(Step::Cycles(3)));
        a.settle();
        assert_eq!(
            (a.glass(Glass::A).cycle(), a.glass(Glass::B).cycle()),
            (4, 6)
        );
        assert!(a.status().contains("A:"), "{}", a.status());
        // Each glass replays from its own log.
        for g in [Glass::A, Glass::B] {
            let s = a.glass(g);
            let mut r = Session::new(*s.setup()).unwrap();
            for d in s.log().to_vec() {
                r.apply(d).unwrap();
            }
            assert_eq!(r.state_hash(), s.state_hash(), "glass {}", g.label());
        }
    }

    #[test]
    fn leaving_asks_when_b_would_be_lost_and_keeps_a() {
        let mut a = app();
        a.update(Action::Compare);
        // An unchanged copy goes without a question.
        a.update(Action::Compare);
        assert!(!a.compare().is_open() && a.question().is_none());
        a.update(Action::Compare);
        a.update(Action::CompareFocus);
        a.update(Action::Sim(Step::Cycle));
        a.settle();
        a.update(Action::Compare);
        assert!(a.question().is_some(), "B has a step no save holds");
        a.update(Action::Cancel);
        assert!(a.compare().is_open(), "no keeps both");
        a.update(Action::Compare);
        a.update(Action::Yes);
        assert!(!a.compare().is_open());
        assert_eq!(a.session().cycle(), 0, "A stays, though B had the keys");
        // Keys of compare mode outside it say how to open it.
        a.update(Action::CompareFocus);
        assert!(a.status().contains("not comparing"), "{}", a.status());
    }

    #[test]
    fn nothing_swaps_while_a_step_runs_and_esc_stops_both() {
        let mut a = app();
        a.update(Action::Compare);
        a.update(Action::CompareLockstep);
        a.update(Action::Sim(Step::Cycles(50)));
        a.tick(Duration::ZERO, std::time::Instant::now());
        assert!(a.compare().parked_busy() || a.session().busy());
        a.update(Action::CompareFocus);
        assert_eq!(a.compare().focus(), Some(Glass::A), "{}", a.status());
        a.update(Action::Cancel);
        assert!(!a.session().busy() && !a.compare().parked_busy());
        assert!(!a.running());
    }
}
