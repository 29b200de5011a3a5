//! Guided tours that hold: only quitting leaves one. An own step during a tour is a detour the
//! tour survives; `n` then rebuilds the tour's state (in time slices, see [`super::rebuild`]),
//! `N` goes one tour step back and Home restarts the tour.

use super::App;
use super::jobs::Goal;
use super::messages::Before;
use super::undo::Kept;
use crate::scenario::{Caption, Scenario};
use crate::session::Rebuild;
use crate::text::plural;

/// A guided tour: a scenario's recorded steps, played on demand, with captions.
#[derive(Debug, Clone)]
pub struct Tour {
    /// The scenario.
    pub scenario: Scenario,
    /// Steps done.
    pub pos: usize,
    /// A step of the tour is running.
    pub inflight: bool,
    /// First checkpoint mismatch seen while playing, if any.
    pub diverged: Option<usize>,
    /// The explorer's edit count when the session last matched the tour; any own step since
    /// makes the session a detour.
    pub edits_at: u64,
    /// The session's state hash after each tour step done: a rewind within the session can
    /// return to step k only while its history still starts with these.
    pub hashes: Vec<u64>,
}

impl Tour {
    /// A tour at its start.
    pub fn new(scenario: Scenario, edits: u64) -> Tour {
        Tour {
            scenario,
            pos: 0,
            inflight: false,
            diverged: None,
            edits_at: edits,
            hashes: Vec::new(),
        }
    }

    /// The caption in force at the current position.
    pub fn caption(&self) -> Option<&Caption> {
        self.scenario
            .captions
            .iter()
            .filter(|c| c.at <= self.pos)
            .max_by_key(|c| c.at)
    }

    /// Whether all steps have run.
    pub fn finished(&self) -> bool {
        self.pos >= self.scenario.actions.len()
    }

    /// Number of steps.
    pub fn len(&self) -> usize {
        self.scenario.actions.len()
    }

    /// Whether the tour has no steps.
    pub fn is_empty(&self) -> bool {
        self.scenario.actions.is_empty()
    }
}

impl App {
    /// Whether the session has left the tour's script (own steps, a rewind, a cancelled tour
    /// step); the tour waits and `n` returns to it.
    pub fn detoured(&self) -> bool {
        self.tour.as_ref().is_some_and(|t| t.edits_at != self.edits)
    }

    /// A tour is open and the session follows it.
    pub fn on_tour(&self) -> bool {
        self.tour.is_some() && !self.detoured()
    }

    /// `n`: the next tour step, or back to the tour after a detour.
    pub(super) fn tour_next(&mut self) {
        let Some(t) = &self.tour else {
            self.status = format!(
                "no tour is open: {} lists the scenarios",
                self.keymap.key_of("open")
            );
            return;
        };
        if self.jobs.going_back() {
            self.status = "rewinding already (esc stops it)".into();
            return;
        }
        // n pauses play: the caption it reached stays until n is pressed again.
        if self.play.playing() {
            self.play.stop();
            if !self.detoured() {
                self.status = format!(
                    "paused: {} runs the next step",
                    self.keymap.key_of("tour-next")
                );
                return;
            }
        }
        if self.detoured() {
            if self.session.busy() {
                self.session.cancel();
                let _ = self.session.take_event();
            }
            let pos = t.pos;
            self.start_rebuild(pos, "back to the tour");
            return;
        }
        if t.finished() {
            self.status = format!(
                "the tour is over: {} restarts it, {} opens another",
                self.keymap.key_of("rewind"),
                self.keymap.key_of("open")
            );
            return;
        }
        if !self.session.busy() {
            self.start_tour_step();
        } else {
            self.status = "a tour step is running (esc stops it)".into();
        }
    }

    /// `N`: one tour step back.
    pub(super) fn tour_back(&mut self) {
        let Some(t) = &self.tour else {
            self.status = "no tour is open".into();
            return;
        };
        // From a detour, "back" means the tour's current state; on the tour, the one before.
        let target = if self.detoured() || t.inflight {
            t.pos
        } else {
            t.pos.saturating_sub(1)
        };
        if target == t.pos && !self.detoured() && !t.inflight {
            self.status = "at the start of the tour".into();
            return;
        }
        self.stop_running();
        self.start_rebuild(target, "one tour step back");
    }

    /// Home during a tour: back to its start.
    pub(super) fn tour_restart(&mut self) {
        self.stop_running();
        self.start_rebuild(0, "tour restarted");
    }

    /// Stops playback and any running step, without a message.
    fn stop_running(&mut self) {
        self.play.stop();
        self.jobs.rewinding = None;
        if self.session.busy() {
            self.session.cancel();
            let _ = self.session.take_event();
            self.edits += 1;
        }
        if let Some(t) = &mut self.tour {
            t.inflight = false;
        }
        self.jobs.before = None;
    }

    /// Goes to the state after `pos` tour steps: by a rewind of the session when its history
    /// still starts with the tour's first `pos` steps, else by rebuilding it from the scenario
    /// beside the current one. Both run in time slices.
    fn start_rebuild(&mut self, pos: usize, what: &str) {
        let Some(t) = &self.tour else { return };
        let h = self.session.hashes();
        // The same glass (a new sample is another one) and the same first steps.
        let intact = *self.session.setup() == t.scenario.setup()
            && h.len() >= pos
            && t.hashes.len() >= pos
            && h[..pos] == t.hashes[..pos];
        if intact {
            self.session.start_rewind_to_log(pos);
            self.jobs.rewinding = Some(Goal {
                what: what.to_string(),
                tour_pos: Some(pos),
            });
            self.status = format!("{what}…");
            if !self.session.busy() {
                self.finish_rewind();
            }
            return;
        }
        let steps = t.scenario.actions[..pos].to_vec();
        let r = Rebuild::new(t.scenario.setup(), steps, Some(pos));
        self.jobs.rebuild_note = what.to_string();
        self.status = format!("{what}: replaying {}…", plural(pos as u64, "tour step"));
        self.jobs.rebuild = Some(r);
    }

    /// The session now holds the state after `pos` tour steps.
    pub(super) fn arrive_on_tour(&mut self, pos: usize, what: &str) {
        let edits = self.edits;
        let hashes = self.session.hashes().to_vec();
        if let Some(t) = &mut self.tour {
            t.pos = pos;
            t.inflight = false;
            t.edits_at = edits;
            t.hashes = hashes[..pos.min(hashes.len())].to_vec();
            self.status = format!("{what}: at tour step {pos} of {}", t.len());
        }
    }

    /// Works on a pending rebuild; swaps the rebuilt session in when it is done.
    pub(super) fn work_rebuild(&mut self, budget: std::time::Duration) {
        let Some(r) = &mut self.jobs.rebuild else {
            return;
        };
        match r.work(budget) {
            Ok(false) => {}
            Ok(true) => {
                let r = self.jobs.rebuild.take().expect("a rebuild is pending");
                let (pos, setup) = (r.tour_pos, r.setup);
                let Some(session) = r.into_session() else {
                    return;
                };
                let was_on_tour = self.on_tour();
                let (tour, title, source) =
                    (self.tour.clone(), self.title.clone(), self.source.clone());
                let old = self.replace_session(session);
                // What it replaces can come back (U).
                self.undo.keep(Kept {
                    what: super::undo::describe(&old),
                    session: old,
                    tour,
                    on_tour: was_on_tour,
                    title,
                    source,
                });
                if let Some((sc, src)) = self.jobs.opening.take() {
                    self.source = src;
                    self.set_tour(sc);
                }
                match (pos, &mut self.tour) {
                    (Some(pos), Some(t)) => {
                        t.pos = pos;
                        t.inflight = false;
                        t.edits_at = self.edits;
                        self.status = format!(
                            "{}: at tour step {} of {}",
                            self.jobs.rebuild_note,
                            pos,
                            t.len()
                        );
                    }
                    _ => {
                        // A new sample: a state of its own, so a detour from a tour.
                        self.edits += 1;
                        self.status = format!("new sample: {}", super::sample_words(&setup));
                        if was_on_tour {
                            self.status = format!(
                                "{} · a detour from the tour: {} goes back to it",
                                self.status,
                                self.keymap.key_of("tour-next")
                            );
                        }
                    }
                }
            }
            Err(e) => {
                let what = if self.jobs.opening.is_some() {
                    "cannot open the scenario"
                } else if r.tour_pos.is_some() {
                    "cannot rebuild the tour"
                } else {
                    "cannot prepare the new sample"
                };
                self.jobs.rebuild = None;
                self.jobs.opening = None;
                self.status = format!("{what}: {e}");
            }
        }
    }

    pub(super) fn start_tour_step(&mut self) {
        let Some(t) = &mut self.tour else { return };
        let d = t.scenario.actions[t.pos];
        t.inflight = true;
        let n = t.pos + 1;
        self.stress_mark = self.session.lattice().stresses();
        self.jobs.before = Some(Before::of(d.step, &self.session));
        match self.session.start_limited(d.step, d.units) {
            Ok(()) => {
                self.look.follow(d.step);
                self.status = format!("tour step {n}: {}…", d.step.label());
            }
            Err(e) => {
                self.status = format!("tour step {n} cannot run: {e}");
                if let Some(t) = &mut self.tour {
                    t.inflight = false;
                }
                self.play.stop();
                self.jobs.before = None;
            }
        }
        if !self.session.busy() && self.jobs.before.is_some() {
            self.after_step();
        }
    }

    /// Tour bookkeeping after a finished tour step: position, checkpoint, pauses.
    pub(super) fn tour_step_done(&mut self) {
        let hash = self.session.hashes().last().copied();
        let edits = self.edits;
        let Some(t) = &mut self.tour else { return };
        if !t.inflight {
            return;
        }
        t.inflight = false;
        t.pos += 1;
        t.edits_at = edits;
        t.hashes.truncate(t.pos - 1);
        t.hashes.extend(hash);
        let want = t.scenario.checkpoints.iter().find(|c| c.after == t.pos);
        if let (Some(w), Some(h)) = (want, hash)
            && !w.hash.eq_ignore_ascii_case(&format!("{h:016x}"))
            && t.diverged.is_none()
        {
            t.diverged = Some(t.pos);
        }
        if t.finished() {
            self.play.stop();
        }
        // A caption that does not pause stays on screen long enough to be read.
        if let Some(c) = t
            .scenario
            .captions
            .iter()
            .find(|c| c.at == t.pos && !c.pause)
        {
            let words = c.text.split_whitespace().count() as f64;
            let read = std::time::Duration::from_secs_f64((words / 3.0).clamp(3.0, 20.0));
            self.play.hold(std::time::Instant::now() + read);
        }
        if let Some(c) = t.scenario.captions.iter().find(|c| c.at == t.pos)
            && c.pause
        {
            self.play.stop();
        }
    }
}
