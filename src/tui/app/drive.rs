//! Driving the session: own steps, rewinds, jumps, new samples, cancelling, play, and the time
//! slices the event loop gives the work ([`App::tick`]).

use std::time::{Duration, Instant};

use super::App;
use super::jobs::{Future, Goal};
use super::messages::{self, Before};
use super::prompt::InputError;
use crate::session::{Budget, Rebuild, Session, Step};
use crate::tui::action::SampleChange;

/// Ticks between looks at a paced read-out's point count: one, so no slice finishes two points.
const READOUT_CHUNK: u64 = 1;

impl App {
    /// Says why nothing can start now, if something runs; true then.
    pub(super) fn refuse_while_busy(&mut self) -> bool {
        if self.jobs.going_back() {
            self.status = "rewinding (esc stops it)".into();
            true
        } else if self.session.busy() {
            self.status = "a step is running: esc stops it first".into();
            true
        } else if self.compare.parked_busy() {
            self.status = "the other glass is still running its step: esc stops it".into();
            true
        } else {
            false
        }
    }

    pub(super) fn sim(&mut self, step: Step) {
        if self.refuse_while_busy() {
            return;
        }
        if let Err(e) = self.start_own(step) {
            self.status = e.to_string();
        }
    }

    /// Starts an own step (not the tour's): it makes a detour from a tour. An absurd one asks
    /// first (see [`App::absurd`]); the yes starts it.
    pub(super) fn start_own(&mut self, step: Step) -> Result<(), InputError> {
        if self.session.busy() || self.compare.parked_busy() {
            return Err(InputError::Busy);
        }
        if let Some(why) = self.absurd(step)
            && !self.confirm.take_grant()
        {
            self.confirm.ask(
                format!("{why} Start {}?", step.label()),
                crate::tui::action::Action::Sim(step),
            );
            return Ok(());
        }
        let mark = step.drives().then(|| self.session.lattice().stresses());
        let before = Before::of(step, &self.session);
        self.session.start(step)?;
        self.look.follow(step);
        let other = self.lockstep_start(step);
        let was_on_tour = self.on_tour();
        self.edits += 1;
        if let Some(m) = mark {
            self.stress_mark = m;
        }
        self.jobs.before = Some(before);
        if self.session.busy() {
            self.status = format!("running: {}…", step.label());
        } else {
            self.after_step();
        }
        if let Some(g) = self.compare.focus()
            && self.session.busy()
        {
            self.status = format!("{}: {}", g.label(), self.status);
        }
        if let Some(o) = other {
            self.status = format!("{} · {o}", self.status);
        }
        if was_on_tour {
            self.status = format!(
                "{} · a detour from the tour: {} goes back to it",
                self.status,
                self.keymap.key_of("tour-next")
            );
        }
        Ok(())
    }

    /// Starts preparing a new sample: the current setup with `c` changed and the current
    /// protocol settings, built beside the screen (see [`Rebuild`]). Refused at once, with the
    /// reason, when the setting is out of range.
    pub(super) fn new_sample(&mut self, c: SampleChange) -> Result<(), InputError> {
        if self.jobs.going_back() {
            return Err(InputError::Rewinding);
        }
        if self.session.busy() {
            return Err(InputError::Busy);
        }
        let mut setup = c.apply(*self.session.setup());
        setup.protocol = *self.session.protocol();
        setup
            .params
            .runnable()
            .and_then(|()| setup.preparation.validate())?;
        self.play.stop();
        self.status = format!("preparing {}…", c.label());
        self.jobs.rebuild = Some(Rebuild::new(setup, Vec::new(), None));
        Ok(())
    }

    /// `u`: back to the end of the previous avalanche (or the prepared glass).
    pub(super) fn step_back(&mut self) {
        if self.refuse_while_busy() {
            return;
        }
        if self.session.ticks() == 0 {
            let undo = self.keymap.key_of("undo");
            let hint = (self.undo.depth().0 > 0)
                .then(|| format!(" ({undo} brings back the session before the new sample)"));
            self.status = format!(
                "already at the prepared glass: nothing to step back to{}",
                hint.unwrap_or_default()
            );
            return;
        }
        let t = self.session.previous_event_tick();
        let what = if t == 0 {
            "back to the prepared glass"
        } else if self.session.avalanches().iter().any(|a| a.tick == t) {
            "back to the end of the previous avalanche"
        } else {
            "back to the end of the previous cycle"
        };
        self.rewind(t, what);
    }

    /// Home: back to the prepared glass (in a tour: the tour's start).
    pub(super) fn rewind_start(&mut self) {
        if self.tour.is_some() && !self.compare.is_open() {
            self.tour_restart();
        } else if !self.refuse_while_busy() {
            self.rewind(0, "back to the prepared glass");
        }
    }

    /// The session before the rewinds since the last own change, if it still is the future of
    /// the session on screen.
    pub(super) fn future(&self) -> Option<&Session> {
        self.jobs
            .future
            .as_ref()
            .filter(|f| f.edits == self.edits)
            .map(|f| &f.session)
    }

    /// Starts a rewind to tick `tick`; the session re-simulates in slices under [`App::tick`].
    /// What it leaves behind is kept, for a forward jump and for Esc.
    pub(super) fn rewind(&mut self, tick: u64, what: &str) {
        self.play.stop();
        if self.future().is_some() {
            // Rewinding further within the same future: it stays.
            if let Some(f) = &mut self.jobs.future {
                f.edits = Future::PENDING;
            }
        } else if tick < self.session.ticks() {
            self.jobs.future = Some(Future {
                session: self.session.clone(),
                edits: Future::PENDING,
            });
        }
        self.session.start_rewind_to_tick(tick);
        self.edits += 1;
        self.jobs.rewinding = Some(Goal {
            what: what.into(),
            tour_pos: None,
        });
        self.status = format!("{what}…");
        if !self.session.busy() {
            self.finish_rewind();
        }
    }

    /// A rewind has arrived: say where, and move the tour if it was tour navigation.
    pub(super) fn finish_rewind(&mut self) {
        let Some(g) = self.jobs.rewinding.take() else {
            return;
        };
        let _ = self.session.take_event();
        self.stress_mark = self.session.lattice().stresses();
        self.status = format!("{} (cycle {})", g.what, self.session.cycle());
        if let Some(f) = &mut self.jobs.future
            && f.edits == Future::PENDING
        {
            f.edits = self.edits;
        }
        if let Some(pos) = g.tour_pos {
            self.arrive_on_tour(pos, &g.what);
        }
    }

    pub(super) fn jump(&mut self, n: u64) {
        let now = self.session.cycle();
        if n < now || (n == now && self.session.quarter() != 0) {
            match self.session.cycle_tick(n) {
                Some(t) => self.rewind(t, &format!("back to the end of cycle {n}")),
                None => self.status = format!("cycle {n} is not in the history"),
            }
        } else if n > now
            && let Some(t) = self
                .future()
                .filter(|f| f.cycle() >= n)
                .map(|f| f.cycle_tick(n).unwrap_or_else(|| f.ticks()))
        {
            self.forward(t, format!("forward to the end of cycle {n}"));
        } else if n > now {
            self.compare.jump = Some(n);
            self.sim(Step::Cycles((n - now).min(u32::MAX as u64) as u32));
            self.compare.jump = None;
        } else {
            self.status = format!("already at the end of cycle {n}");
        }
    }

    /// Forward to the state right after tick `t` through the history a rewind left: from its
    /// nearest checkpoint, not from here (which would simulate every step again).
    pub(super) fn forward(&mut self, t: u64, what: String) {
        let Some(s) = self.future().cloned() else {
            return;
        };
        let kept = self.jobs.future.take();
        self.replace_session(s);
        self.jobs.future = kept.map(|f| Future {
            edits: Future::PENDING,
            ..f
        });
        self.session.start_rewind_to_tick(t);
        self.edits += 1;
        self.status = format!("{what}…");
        self.jobs.rewinding = Some(Goal {
            what,
            tour_pos: None,
        });
        if !self.session.busy() {
            self.finish_rewind();
        }
    }

    /// Says what the finished step did, and moves the tour on if it was a tour step.
    pub(super) fn after_step(&mut self) {
        let event = self.session.take_event();
        if let Some(b) = self.jobs.before.take() {
            self.status = messages::finished(&b, &self.session, event);
        } else if let Some(e) = event {
            self.status = messages::event_text(&e);
        }
        if let Some(g) = self.compare.focus() {
            self.status = format!("{}: {}", g.label(), self.status);
        }
        if let Some(o) = self.compare.note.take() {
            self.status = format!("{} · {o}", self.status);
        }
        self.tour_step_done();
    }

    /// Esc: closes the innermost popup, else stops what runs (a rebuild, a rewind, a step,
    /// play, the graph panel's computation).
    pub(super) fn cancel(&mut self) {
        if self.confirm.no() {
            self.status = "not done".into();
            return;
        }
        if self.help.close() || self.picker.take().is_some() || self.input.close() {
            return;
        }
        if let Some(r) = self.jobs.rebuild.take() {
            self.status = if self.jobs.opening.take().is_some() {
                "stopped opening the scenario; the screen shows where you were".into()
            } else if r.tour_pos.is_some() {
                "stopped returning to the tour; the screen shows where you were".into()
            } else {
                "stopped preparing the new sample; the screen shows the one you had".into()
            };
        } else if let Some(g) = self.jobs.rewinding.take() {
            self.session.cancel();
            let _ = self.session.take_event();
            self.edits += 1;
            // Back to where the rewind started, not an intermediate state on the way.
            let back = self
                .jobs
                .future
                .take()
                .filter(|f| f.edits == Future::PENDING && g.tour_pos.is_none());
            match back {
                Some(f) => {
                    let _ = self.replace_session(f.session);
                    self.status = format!(
                        "stopped ({}): back where it started, cycle {}, ε = {:+.4}",
                        g.what,
                        self.session.cycle(),
                        self.session.lattice().strain()
                    );
                }
                None => {
                    self.status = format!(
                        "rewind stopped on the way ({}), at cycle {}, ε = {:+.4}",
                        g.what,
                        self.session.cycle(),
                        self.session.lattice().strain()
                    );
                }
            }
            self.stress_mark = self.session.lattice().stresses();
        } else if let Some(s) = self.cancel_loading() {
            self.status = s;
        } else if self.compare.parked_busy() && !self.session.busy() {
            self.play.stop();
            self.status = self.compare.cancel_parked().unwrap_or_default();
        } else if self.session.busy() {
            self.play.stop();
            self.play.clear_point();
            self.session.cancel();
            let _ = self.session.take_event();
            self.status = match &self.jobs.before {
                Some(b) => messages::cancelled(b, &self.session),
                None => "cancelled".into(),
            };
            if let Some(g) = self.compare.focus() {
                self.status = format!("{}: {}", g.label(), self.status);
            }
            if let Some(o) = self.compare.cancel_parked() {
                self.status = format!("{} · {o}", self.status);
            }
            self.jobs.before = None;
            // What ran of the step stays (and is recorded as a partial step): a detour.
            self.edits += 1;
            if let Some(t) = &mut self.tour
                && t.inflight
            {
                t.inflight = false;
                self.status = format!(
                    "{}; {} returns to the tour",
                    self.status,
                    self.keymap.key_of("tour-next")
                );
            }
        } else if self.play.playing() {
            self.play.stop();
            self.status = "paused".into();
        } else if let Some(s) = self.sweep.stop(&self.keymap.key_of("sweep")) {
            self.status = s;
        } else if self.graph.stop() {
            self.status = "stopped computing the graph".into();
        }
    }

    pub(super) fn toggle_play(&mut self) {
        if self.jobs.rebuild.is_some() {
            self.status = "returning to the tour (esc stops it)".into();
            return;
        }
        // At the end of a tour there is nothing to play: playing avalanches would leave it.
        if !self.play.playing()
            && self.on_tour()
            && self.tour.as_ref().is_some_and(|t| t.finished())
        {
            self.status = format!(
                "the tour is over: {} restarts it, {} opens another",
                self.keymap.key_of("rewind"),
                self.keymap.key_of("open")
            );
            return;
        }
        // Play by cycles pauses at once: its command stops where it is (and is recorded so).
        let cycles = self.plays_cycles();
        self.status = if self.play.toggle() {
            match &self.tour {
                Some(t) if !t.finished() && self.on_tour() => {
                    "playing the tour to its next pause (space pauses)".into()
                }
                _ if self.by_cycles() => format!(
                    "playing cycles at {} (space pauses)",
                    self.play.label_at(self.session.protocol().amplitude)
                ),
                _ => format!("playing avalanches at {} (space pauses)", self.play.label()),
            }
        } else if cycles {
            self.cancel();
            format!(
                "paused at cycle {}, ε = {:+.4} ({} plays on)",
                self.session.cycle(),
                self.session.lattice().strain(),
                self.keymap.key_of("play")
            )
        } else {
            "paused".into()
        };
    }

    /// Stops play, any rebuild or rewind and the running step, without a message.
    pub(super) fn stop_everything(&mut self) {
        self.play.stop();
        self.jobs.rebuild = None;
        self.jobs.opening = None;
        self.jobs.rewinding = None;
        self.jobs.before = None;
        self.play.clear_point();
        if self.session.busy() {
            self.session.cancel();
        }
        let _ = self.session.take_event();
    }

    /// Puts a new session in place (a rebuilt tour state, an opened scenario, a new sample) and
    /// returns the one it replaces.
    pub(super) fn replace_session(&mut self, s: Session) -> Session {
        let (n, old) = (s.lattice().size(), self.session.lattice().size());
        self.look.resized(n, old);
        self.stress_mark = s.lattice().stresses();
        // What a rewind left behind belonged to the old session.
        self.jobs.future = None;
        std::mem::replace(&mut self.session, s)
    }

    /// Does up to `budget` of pending work (a rebuild, a running step, the next played step).
    pub fn tick(&mut self, budget: Duration, now: Instant) {
        self.poll_export();
        if let Some(super::Effect::Say(s)) = self.sweep.poll() {
            self.status = s;
        }
        if let Some(super::Effect::Say(s)) = self.author.poll() {
            self.status = s;
        }
        if self.jobs.rebuild.is_some() {
            self.work_rebuild(budget);
            return;
        }
        if let Some(s) = self.work_loading(budget) {
            self.status = s;
        }
        // Lockstep: the parked glass works in the same slice (half of it while both run).
        let parked = self.compare.parked_busy();
        let budget = if parked && self.session.busy() {
            budget / 2
        } else {
            budget
        };
        if parked && let Some(o) = self.compare.work_parked(budget) {
            if self.session.busy() {
                // Said when the focused glass's step ends too.
                self.compare.note = Some(o);
            } else {
                self.status = format!("{} · {o}", self.status);
            }
        }
        if parked && !self.session.busy() {
            return;
        }
        if self.session.busy() {
            let paced = self.play.paces_readouts()
                && self.jobs.rewinding.is_none()
                && self.session.current() == Some(Step::Readout)
                && self.play.rate() != 0;
            let done = if paced {
                self.paced_readout(budget, now)
            } else if self.plays_cycles() {
                self.paced_cycles(budget, now)
            } else {
                let (t0, ticks) = (Instant::now(), self.session.ticks());
                let done = self.session.work(Budget::Time(budget));
                // The engine's speed, for estimates (main-lattice ticks: a read-out, which works
                // on replicas, books none).
                let did = self.session.ticks().saturating_sub(ticks);
                if did > 0 {
                    let cells = self.session.lattice().cells();
                    self.speed.book(did, t0.elapsed().as_secs_f64(), cells);
                }
                done
            };
            if done {
                self.play.clear_point();
                if self.jobs.rewinding.is_some() {
                    self.finish_rewind();
                } else {
                    self.after_step();
                }
            }
            return;
        }
        if self.play.playing() && self.by_cycles() {
            self.play_cycles(now);
            return;
        }
        if !self.play.playing() || !self.play.due(now) {
            return;
        }
        match &self.tour {
            Some(t) if !t.finished() && self.on_tour() => self.start_tour_step(),
            _ => {
                if let Err(e) = self.start_own(Step::Avalanche) {
                    self.status = e.to_string();
                    self.play.stop();
                }
            }
        }
    }

    /// Works on a read-out at the play speed: at most one point per `1/speed` seconds, so the
    /// curve grows visibly point by point even where a point takes a millisecond (16×16). The
    /// work goes in small tick counts, which never changes where the sweep stops, only when.
    fn paced_readout(&mut self, budget: Duration, now: Instant) -> bool {
        if !self.play.point_due(now) {
            return false;
        }
        let start = Instant::now();
        let points = |s: &Session| s.progress().map_or(0, |p| p.0);
        let before = points(&self.session);
        loop {
            if self.session.work(Budget::Ticks(READOUT_CHUNK)) {
                return true;
            }
            if points(&self.session) > before {
                self.play.point_done(now);
                return false;
            }
            if start.elapsed() >= budget {
                return false;
            }
        }
    }

    /// How long the loop may sleep before [`App::tick`] has something to do.
    pub fn wait(&self, now: Instant) -> Option<Duration> {
        if let Some(w) = self.cycles_wait(now) {
            return Some(w);
        }
        if let Some(t) = self.play.next_point()
            && self.session.busy()
            && self.jobs.rewinding.is_none()
        {
            return Some(t.saturating_duration_since(now));
        }
        if self.session.busy()
            || self.jobs.rebuild.is_some()
            || self.compare.parked_busy()
            || self.compare.loading().is_some()
        {
            return Some(Duration::ZERO);
        }
        if self.jobs.export.is_some() || self.graph.pending() || self.sweep.running() {
            return Some(Duration::from_millis(20));
        }
        if self.play.playing() {
            return Some(
                self.play
                    .next_play()
                    .map(|t| t.saturating_duration_since(now))
                    .unwrap_or_default(),
            );
        }
        None
    }

    /// Runs everything pending to completion (tests, headless use).
    pub fn settle(&mut self) {
        let mut guard = 0;
        let pace = self.play.set_pace_readouts(false);
        while (self.session.busy()
            || self.jobs.rebuild.is_some()
            || self.compare.parked_busy()
            || self.compare.loading().is_some())
            && guard < 1_000_000
        {
            self.tick(Duration::from_secs(3600), Instant::now());
            guard += 1;
        }
        self.play.set_pace_readouts(pace);
        self.refresh_panels();
        self.graph.wait();
        if let Some(j) = self.jobs.export.take() {
            self.status = match j.wait() {
                Ok(dir) => format!("exported to {}", dir.display()),
                Err(e) => format!("export failed: {e}"),
            };
        }
        if let Some(super::Effect::Say(s)) = self.author.wait() {
            self.status = s;
        }
        if let Some(super::Effect::Say(s)) = self.sweep.wait() {
            self.status = s;
        }
    }
}
