//! A live simulation session: one prepared lattice driven by [`Step`] commands, with the history
//! the explorer draws (loop, avalanches, stroboscopic states, read-outs) and exact rewind.
//!
//! Every command is a resumable job made of *ticks* of the one cycle driver
//! ([`crate::protocol::CycleDriver`]): one tick moves the strain to the next instability (or to the
//! end of the current quarter cycle) or performs one relaxation step. A read-out is made of
//! points, each one replica cycle driven tick by tick. The caller gives each stretch of work a
//! [`Budget`]: the explorer a few milliseconds per frame, a headless replay no limit. Where a job
//! stops never depends on the budget, only on its unit count, so a recorded session replays bit for
//! bit. Rewinding restores the nearest earlier checkpoint (a copy of the driven state) and
//! re-runs the recorded commands up to the wanted tick, itself as resumable work.
//!
//! One idea per file: `step.rs` the commands and the protocol settings they act on, `driven.rs` the
//! driven state and what a tick records, `job.rs` what each command does and when it is complete,
//! `history.rs` what the session remembers, `readout.rs` the read-out sweep, `rebuild.rs` building
//! a session beside another one in time slices; this file ties them into the [`Session`].
//!
//! A session knows nothing of files or terminals: scenarios ([`crate::scenario`]) record and
//! replay its commands, and the explorer ([`crate::tui`]) draws it.

mod driven;
mod error;
mod event;
mod history;
mod job;
mod readout;
mod rebuild;
mod step;

use std::collections::VecDeque;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use self::driven::{Driven, phase_of};
use self::history::History;
use self::job::{Job, Outcome};
use crate::model::{self, Lattice, ModelParams, Physics, Preparation};
use crate::preisach::predict_state;
use crate::protocol::{Meter, Phase, check_amplitude};

pub use self::driven::CycleState;
pub use self::error::SessionError;
pub use self::event::Event;
pub use self::history::{AvalancheRecord, Done, LoopPoint};
pub use self::readout::Readout;
pub use self::rebuild::{Rebuild, RebuildError};
pub use self::step::{Protocol, SettingsError, Step};
pub use crate::protocol::Budget;

/// What a session is built from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Setup {
    /// Model parameters.
    pub params: ModelParams,
    /// Landscape seed.
    pub seed: u64,
    /// How the glass is prepared.
    pub preparation: Preparation,
    /// The initial protocol settings.
    pub protocol: Protocol,
}

/// What a replay compares besides the state hash, to say what differs when the hash does.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSummary {
    /// Applied strain ε.
    pub strain: f64,
    /// Slips since preparation.
    pub slips: u64,
    /// Completed cycles.
    pub cycle: u64,
    /// The training state, in words.
    pub state: String,
    /// One hexadecimal digit per cell (row by row): a digest of its branch ℓ and its two
    /// thresholds, so differing cells can be named (two different cells share a digit once in
    /// sixteen).
    pub cells: String,
}

/// The per-cell digest of [`StateSummary::cells`].
fn cell_digest(lat: &Lattice) -> String {
    let ell = lat.configuration();
    (0..lat.cells())
        .map(|i| {
            let mut h = model::rng::mix64(ell[i] as i64 as u64);
            h = model::rng::mix64(h ^ lat.sigma_plus(i).to_bits());
            h = model::rng::mix64(h ^ lat.sigma_minus(i).to_bits());
            char::from_digit((h >> 60) as u32, 16).expect("a nibble is a hex digit")
        })
        .collect()
}

/// A rewind in progress: the commands still to re-apply and how far the re-simulation is.
#[derive(Debug, Clone)]
struct Rewind {
    queue: VecDeque<Done>,
    /// Main-lattice ticks at the restored checkpoint and at the rewind's target.
    from: u64,
    to: u64,
}

/// A running session. See the module docs. A clone is a second session with the same history
/// (its checkpoints are shared, not copied).
#[derive(Debug, Clone)]
pub struct Session {
    setup: Setup,
    driven: Driven,
    hist: History,
    job: Option<Job>,
    rewind: Option<Rewind>,
    /// Why the last rewind stopped short, if it did.
    rewind_error: Option<SessionError>,
    event: Option<Event>,
    initial_hash: u64,
    initial_summary: StateSummary,
}

impl Session {
    /// Prepares the glass and an empty history.
    pub fn new(setup: Setup) -> Result<Session, SessionError> {
        setup.params.runnable()?;
        setup.preparation.validate()?;
        setup.protocol.validate("protocol.", setup.params.scale())?;
        let phys = Physics::new(setup.params)?;
        let (lat, _) = model::prepare(&phys, setup.seed, setup.preparation)?;
        let initial = Arc::new(lat.configuration().to_vec());
        let hist = History::new(initial, lat.macro_stress());
        let mut s = Session {
            setup,
            driven: Driven::new(lat, setup.protocol),
            hist,
            job: None,
            rewind: None,
            rewind_error: None,
            event: None,
            initial_hash: 0,
            initial_summary: StateSummary {
                strain: 0.0,
                slips: 0,
                cycle: 0,
                state: String::new(),
                cells: String::new(),
            },
        };
        s.hist.checkpoint(&s.driven);
        // The state hash covers the configuration, not the landscape: at ℓ = 0 everywhere a
        // changed seed, κ or preparation would not show. Checkpoint 0 adds every cell's
        // thresholds (which the seed, κ and the residual stresses set).
        let mut h = s.state_hash();
        for i in 0..s.driven.lat.cells() {
            h = model::rng::mix64(h ^ s.driven.lat.sigma_plus(i).to_bits());
            h = model::rng::mix64(h ^ s.driven.lat.sigma_minus(i).to_bits());
        }
        s.initial_hash = h;
        s.initial_summary = s.summary();
        Ok(s)
    }

    /// What the session was built from.
    pub fn setup(&self) -> &Setup {
        &self.setup
    }

    /// The lattice (read only).
    pub fn lattice(&self) -> &Lattice {
        &self.driven.lat
    }

    /// Current protocol settings.
    pub fn protocol(&self) -> &Protocol {
        &self.driven.proto
    }

    /// Completed cycles.
    pub fn cycle(&self) -> u64 {
        self.driven.driver.cycles()
    }

    /// Quarter of the cycle being driven (0: rising to +ε_T for phase +1, …).
    pub fn quarter(&self) -> u8 {
        self.driven.driver.quarter()
    }

    /// Ticks done on the main lattice since preparation.
    pub fn ticks(&self) -> u64 {
        self.driven.driver.ticks()
    }

    /// The training state.
    pub fn cycle_state(&self) -> CycleState {
        self.driven.state
    }

    /// Where the limit cycle of the current training epoch lies, once found: the cycle at whose
    /// end it begins (its first state T), the cycle at whose end it was found (T repeated) and
    /// its period.
    pub fn limit_cycles(&self) -> Option<(u64, u64, u64)> {
        match self.driven.state {
            CycleState::Limit {
                transient, period, ..
            } => {
                let begins = self.driven.t0_cycle + transient;
                Some((begins, begins + period, period))
            }
            _ => None,
        }
    }

    /// Slips per cell since preparation.
    pub fn slips_per_cell(&self) -> &[u32] {
        &self.driven.slips_per_cell
    }

    /// Slips per cell in the last (or current) avalanche.
    pub fn footprint(&self) -> &[u32] {
        &self.driven.footprint
    }

    /// The lowest and highest branch each cell has been on.
    pub fn visited(&self) -> &[(i32, i32)] {
        &self.driven.visited
    }

    /// The most recent finished avalanches, oldest first (a bounded list: see
    /// [`Session::avalanche_count`] for how many there were in all).
    pub fn avalanches(&self) -> &[AvalancheRecord] {
        &self.hist.avalanches
    }

    /// Avalanches finished since preparation (the last of [`Session::avalanches`] is number
    /// `avalanche_count()`).
    pub fn avalanche_count(&self) -> u64 {
        self.hist.avalanche_total
    }

    /// The stress-strain curve, oldest first: the last few cycles exactly (the current one and
    /// the four before it), older ones decimated to a bounded number of points.
    pub fn curve(&self) -> &[LoopPoint] {
        &self.hist.curve
    }

    /// Read-out curves, oldest first.
    pub fn readouts(&self) -> &[Readout] {
        &self.hist.readouts
    }

    /// The history of commands.
    pub fn log(&self) -> &[Done] {
        &self.hist.log
    }

    /// The state hash after each command of the history.
    pub fn hashes(&self) -> &[u64] {
        &self.hist.hashes
    }

    /// The hash of the prepared glass, before any command (what a replay checks first): the
    /// state hash with every cell's thresholds mixed in.
    pub fn initial_hash(&self) -> u64 {
        self.initial_hash
    }

    /// What the prepared glass looked like, before any command (see [`Session::summary`]).
    pub fn initial_summary(&self) -> &StateSummary {
        &self.initial_summary
    }

    /// Strain, slips, cycles, training state and a per-cell digest of the current state: what a
    /// replay names when a hash differs.
    pub fn summary(&self) -> StateSummary {
        let lat = &self.driven.lat;
        StateSummary {
            strain: lat.strain(),
            slips: lat.slips(),
            cycle: self.driven.driver.cycles(),
            state: self.driven.state.to_string(),
            cells: cell_digest(lat),
        }
    }

    /// Whether a command (or a rewind) is in progress.
    pub fn busy(&self) -> bool {
        self.job.is_some() || self.rewind.is_some()
    }

    /// The command in progress.
    pub fn current(&self) -> Option<Step> {
        self.job.as_ref().map(|j| j.step)
    }

    /// How far the command in progress is: units done and, when known, units in all (read-out
    /// points, training cycles against the budget, cycles of `Cycles(n)`; ticks otherwise).
    pub fn progress(&self) -> Option<(u64, Option<u64>)> {
        self.job.as_ref().map(|j| j.progress(&self.driven))
    }

    /// Ticks done on the replica of the read-out point in progress (0 when none).
    pub fn replica_ticks(&self) -> u64 {
        self.job.as_ref().map_or(0, |j| j.replica_ticks())
    }

    /// How far a rewind in progress is: main-lattice ticks re-simulated and to re-simulate in
    /// all.
    pub fn rewind_progress(&self) -> Option<(u64, u64)> {
        self.rewind.as_ref().map(|r| {
            let done = self.driven.driver.ticks().saturating_sub(r.from);
            (done.min(r.to - r.from), r.to - r.from)
        })
    }

    /// Whether the current avalanche is still relaxing.
    pub fn mid_avalanche(&self) -> bool {
        self.driven.driver.mid_avalanche()
    }

    /// Takes what the last command had to tell (its outcome, or why it stopped).
    pub fn take_event(&mut self) -> Option<Event> {
        self.event.take()
    }

    /// The reference of the Δℓ map: the pinned state, else the last stroboscopic state T.
    pub fn reference(&self) -> &[i32] {
        match &self.driven.reference {
            Some(r) => r,
            None => &self.hist.last_strobe,
        }
    }

    /// Whether the reference was pinned by hand.
    pub fn reference_pinned(&self) -> bool {
        self.driven.reference.is_some()
    }

    /// A 64-bit hash of everything a command can change: configuration, strain, cycle position,
    /// protocol and read-out results.
    pub fn state_hash(&self) -> u64 {
        let c = &self.driven;
        let mut h = c.lat.hash();
        let mut mix = |v: u64| h = model::rng::mix64(h ^ v);
        mix(c.lat.strain_fixed() as u64);
        mix(c.driver.quarter() as u64);
        mix(c.driver.cycles());
        mix(c.driver.ticks());
        mix(c.proto.amplitude.to_bits());
        mix(c.proto.phase as u64);
        mix(c.proto.readout_max.to_bits());
        mix(c.proto.readout_points as u64);
        mix(c.proto.readout_phase as u64);
        mix(c.proto.max_cycles as u64);
        mix(c
            .reference
            .as_ref()
            .map(|r| model::config_hash(r))
            .unwrap_or(1));
        for r in &self.hist.readouts {
            for p in &r.points {
                mix(p.0.to_bits());
                mix(p.1.to_bits());
                mix(p.2.to_bits());
            }
        }
        h
    }

    /// Starts a command. Settings apply at once; driving commands run under [`Session::work`].
    pub fn start(&mut self, step: Step) -> Result<(), SessionError> {
        self.start_limited(step, None)
    }

    /// Starts a command that stops after `limit` units if given (a recorded partial step).
    pub fn start_limited(&mut self, step: Step, limit: Option<u64>) -> Result<(), SessionError> {
        if self.busy() {
            return Err(SessionError::Busy);
        }
        self.begin(step, limit)
    }

    fn begin(&mut self, step: Step, limit: Option<u64>) -> Result<(), SessionError> {
        self.hist.checkpoint(&self.driven);
        let scale = self.driven.lat.scale();
        let p = &mut self.driven.proto;
        // Settings apply at once; driving steps and read-outs become a job.
        let instant = !step.drives() && step != Step::Readout;
        match step {
            Step::SetAmplitude(a) => {
                check_amplitude("ε_T", a, scale)?;
                p.amplitude = a;
                self.driven.retune();
            }
            Step::SetPhase(ph) => {
                p.phase = if ph < 0 { -1 } else { 1 };
                self.driven.retune();
            }
            Step::SetReadout { max, points } => {
                check_amplitude("ε_R", max, scale)?;
                if !(1..=1000).contains(&points) {
                    return Err(SessionError::ReadoutPoints(points));
                }
                p.readout_max = max;
                p.readout_points = points;
            }
            Step::SetReadoutPhase(ph) => {
                p.readout_phase = if ph < 0 { -1 } else { 1 };
            }
            Step::SetMaxCycles(n) => {
                p.max_cycles = n.max(1);
            }
            Step::PinReference => {
                self.driven.reference = Some(Arc::new(self.driven.lat.configuration().to_vec()));
            }
            Step::Readout => {
                if self.driven.driver.mid_avalanche() || self.driven.lat.strain_fixed() != 0 {
                    return Err(SessionError::NotAtZeroStrain);
                }
                let antipode = self.driven.driver.quarter() == 2;
                let p = &self.driven.proto;
                let grid = p.readout_amplitudes();
                let forward = if antipode { Phase::Out } else { Phase::In };
                let first = phase_of(p.readout_phase);
                let pred = predict_state(&self.driven.lat, p.amplitude, forward, first, &grid);
                self.hist.readouts.push(Readout {
                    from_cycle: self.driven.driver.cycles(),
                    amplitude: p.amplitude,
                    phase: p.readout_phase,
                    antipode,
                    points: Vec::new(),
                    preisach: grid.into_iter().zip(pred).collect(),
                });
            }
            _ => {}
        }
        if instant {
            self.finish_instant(step);
        } else {
            self.job = Some(Job::new(step, limit, &self.driven, &self.hist));
        }
        Ok(())
    }

    fn finish_instant(&mut self, step: Step) {
        let t = self.driven.driver.ticks();
        self.push_log(Done { step, units: None }, t);
    }

    fn push_log(&mut self, d: Done, ticks_before: u64) {
        let hash = self.state_hash();
        let after = self.driven.driver.ticks();
        self.hist.push(d, hash, (ticks_before, after));
    }

    /// Cancels the running command (and a rewind in progress); what it did so far stays, and is
    /// recorded as a partial step.
    pub fn cancel(&mut self) {
        self.rewind = None;
        if let Some(job) = self.job.take() {
            self.event = Some(if job.step == Step::Readout {
                Event::ReadoutCancelled {
                    done: job.units,
                    of: self.driven.proto.readout_points,
                }
            } else {
                Event::Cancelled {
                    step: job.step,
                    cycle: self.driven.driver.cycles(),
                    strain: self.driven.lat.strain(),
                }
            });
            let units = job.record.unwrap_or(Some(job.units));
            self.push_log(
                Done {
                    step: job.step,
                    units,
                },
                job.start_ticks,
            );
        }
    }

    /// Works on the running command (or rewind) within `budget`. Returns true when it has
    /// finished (or there was none). An engine error ends the command and is reported by
    /// [`Session::take_event`].
    pub fn work(&mut self, budget: Budget) -> bool {
        let mut meter = Meter::new(budget);
        loop {
            if self.job.is_none() && !self.next_replayed() {
                return true;
            }
            let Some(mut job) = self.job.take() else {
                continue;
            };
            let r = job.work(
                &mut self.driven,
                &mut self.hist,
                &mut meter,
                &mut self.event,
            );
            let units = match r {
                Ok(Outcome::Paused) => {
                    self.job = Some(job);
                    return false;
                }
                Ok(Outcome::Checkpoint) => {
                    self.hist.checkpoint_in(&self.driven, &job);
                    self.job = Some(job);
                    continue;
                }
                Ok(Outcome::Done) => job.limit.map(|_| job.units),
                Ok(Outcome::Limited) => Some(job.units),
                Err(e) => {
                    if self.rewind.take().is_some() {
                        self.rewind_error = Some(SessionError::Model(e.clone()));
                    }
                    self.event = Some(Event::Stopped {
                        step: job.step,
                        error: e,
                    });
                    Some(job.units)
                }
            };
            self.push_log(
                Done {
                    step: job.step,
                    units: job.record.unwrap_or(units),
                },
                job.start_ticks,
            );
            if self.rewind.is_some() {
                // A rewind shows where it arrives, not the notes of the steps it re-runs.
                self.event = None;
            }
        }
    }

    /// Starts the next command a rewind re-applies; false when there is none left.
    fn next_replayed(&mut self) -> bool {
        let Some(rw) = &mut self.rewind else {
            return false;
        };
        let Some(d) = rw.queue.pop_front() else {
            self.rewind = None;
            return false;
        };
        match self.begin(d.step, d.units) {
            Ok(()) => self.record_as(d.units),
            Err(e) => {
                self.event = Some(Event::RewindStopped {
                    step: d.step,
                    error: e.clone(),
                });
                self.rewind = None;
                self.rewind_error = Some(e);
                return false;
            }
        }
        true
    }

    /// The command just started (or just done, for a setting) is recorded with `units`.
    fn record_as(&mut self, units: Option<u64>) {
        match &mut self.job {
            Some(j) => j.record = Some(units),
            None => {
                if let Some(last) = self.hist.log.last_mut() {
                    last.units = units;
                }
            }
        }
    }

    /// Runs a command to completion (headless use).
    pub fn run(&mut self, step: Step) -> Result<(), SessionError> {
        self.start(step)?;
        self.work(Budget::Unlimited);
        Ok(())
    }

    /// Re-applies a recorded command exactly (partial ones stop at their unit count).
    pub fn apply(&mut self, d: Done) -> Result<(), SessionError> {
        self.start_limited(d.step, d.units)?;
        self.record_as(d.units);
        self.work(Budget::Unlimited);
        Ok(())
    }

    /// The tick of the previous event (the end of the last avalanche before now, or 0): the
    /// target of "step back". When that avalanche is older than the bounded list remembers,
    /// the end of the last cycle before now.
    pub fn previous_event_tick(&self) -> u64 {
        let now = self.driven.driver.ticks();
        let kept = self.hist.avalanches.len() as u64;
        let all_kept = kept == self.hist.avalanche_total;
        let avalanche = self
            .hist
            .avalanches
            .iter()
            .rev()
            .map(|a| a.tick)
            .find(|&t| t < now);
        let cycle = || {
            let ticks = &self.hist.strobo_ticks;
            ticks[..ticks.partition_point(|&t| t < now)]
                .last()
                .copied()
                .unwrap_or(0)
        };
        match avalanche {
            Some(t) => t,
            None if all_kept => 0,
            None => cycle(),
        }
    }

    /// The tick at which cycle `n` ended (0: the start), if it has been run.
    pub fn cycle_tick(&self, n: u64) -> Option<u64> {
        self.hist.strobo_ticks.get(n as usize).copied()
    }

    /// Starts going back to the state right after tick `t` (a finished or cancelled command is
    /// cut at that tick): the nearest earlier checkpoint is restored at once and the history up
    /// to `t` is re-run by [`Session::work`], in slices like any command ([`Session::busy`] and
    /// [`Session::rewind_progress`] say how far it is; [`Session::cancel`] stops it where it is).
    /// The cut history is what a save records.
    pub fn start_rewind_to_tick(&mut self, t: u64) {
        if self.busy() {
            self.cancel();
        }
        if t >= self.driven.driver.ticks() {
            return;
        }
        let (keep, partial) = self.hist.cut_at_tick(t);
        self.restore(keep, partial, t);
    }

    /// Starts going back to the state after the first `n` commands of the history (settings
    /// included, which a tick cannot tell apart), like [`Session::start_rewind_to_tick`].
    pub fn start_rewind_to_log(&mut self, n: usize) {
        if self.busy() {
            self.cancel();
        }
        if n >= self.hist.log.len() {
            return;
        }
        let to = if n == 0 {
            0
        } else {
            self.hist.log_ticks[n - 1].1
        };
        self.restore(n, None, to);
    }

    fn restore(&mut self, keep: usize, partial: Option<(Step, u64)>, to: u64) {
        let old = self.hist.log.clone();
        let (at, driven, job) = self.hist.restore(keep, to);
        self.driven = driven;
        let mut queue: VecDeque<Done> = old[at..keep].iter().copied().collect();
        if let Some((step, n)) = partial {
            queue.push_back(Done {
                step,
                units: Some(n),
            });
        }
        if let Some(mut job) = job {
            // A checkpoint inside command `at`: resume its job where it was, to the units it was
            // recorded with (or to where the rewind cuts it).
            let d = queue
                .pop_front()
                .expect("a checkpoint inside a command has that command to resume");
            job.limit = d.units;
            job.record = Some(d.units);
            self.job = Some(job);
        }
        self.event = None;
        self.rewind_error = None;
        let from = self.driven.driver.ticks();
        self.rewind = Some(Rewind {
            queue,
            from,
            to: to.max(from),
        });
    }

    /// Goes back to the state right after tick `t` at once (see
    /// [`Session::start_rewind_to_tick`]).
    pub fn rewind_to_tick(&mut self, t: u64) -> Result<(), SessionError> {
        self.start_rewind_to_tick(t);
        self.finish_rewind()
    }

    /// Goes back to the state after the first `n` commands at once (see
    /// [`Session::start_rewind_to_log`]).
    pub fn rewind_to_log(&mut self, n: usize) -> Result<(), SessionError> {
        self.start_rewind_to_log(n);
        self.finish_rewind()
    }

    fn finish_rewind(&mut self) -> Result<(), SessionError> {
        self.work(Budget::Unlimited);
        self.event = None;
        match self.rewind_error.take() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup(amplitude: f64) -> Setup {
        Setup {
            params: ModelParams::with_size(8),
            seed: 7,
            preparation: Preparation::POORLY_AGED,
            protocol: Protocol {
                amplitude,
                readout_points: 4,
                max_cycles: 200,
                ..Protocol::default()
            },
        }
    }

    #[test]
    fn the_limit_cycle_begins_where_its_state_first_repeats() {
        let mut s = Session::new(setup(0.03)).unwrap();
        assert_eq!(s.limit_cycles(), None);
        s.run(Step::UntilLimitCycle).unwrap();
        let (begins, found, period) = s.limit_cycles().expect("a limit cycle");
        assert_eq!(found, s.cycle(), "training stops where it finds it");
        assert_eq!(found - begins, period);
        let at = |n: u64| {
            let mut r = s.clone();
            r.rewind_to_tick(s.cycle_tick(n).unwrap()).unwrap();
            r.lattice().configuration().to_vec()
        };
        assert_eq!(at(begins), s.lattice().configuration(), "T repeats");
        if begins > 0 {
            assert_ne!(at(begins - 1), at(found - 1), "and not a cycle earlier");
        }
        // A new amplitude starts a new epoch, counted from where it starts.
        s.run(Step::SetAmplitude(0.02)).unwrap();
        assert_eq!(s.limit_cycles(), None);
        s.run(Step::UntilLimitCycle).unwrap();
        let (b2, f2, p2) = s.limit_cycles().expect("a limit cycle at 0.02");
        assert!(b2 >= found, "{b2} {found}");
        assert_eq!((f2, f2 - b2), (s.cycle(), p2));
    }

    #[test]
    fn cycles_train_to_a_limit_cycle_and_replay_exactly() {
        let mut s = Session::new(setup(0.03)).unwrap();
        s.run(Step::Avalanche).unwrap();
        assert_eq!(s.avalanches().len(), 1);
        assert!(s.avalanches()[0].size >= 1);
        s.run(Step::Quarter).unwrap();
        s.run(Step::UntilLimitCycle).unwrap();
        assert!(
            matches!(s.cycle_state(), CycleState::Limit { .. }),
            "{:?}",
            s.cycle_state()
        );
        assert_eq!(s.quarter(), 0);
        assert_eq!(s.lattice().strain_fixed(), 0);
        s.run(Step::Readout).unwrap();
        let r = &s.readouts()[0];
        assert_eq!(r.points.len(), 4);
        // In a monoperiodic limit cycle, a read-out at ε_R = ε_T returns exactly to T.
        let hash = s.state_hash();
        // Replaying the log gives the same hashes, step by step.
        let mut t = Session::new(setup(0.03)).unwrap();
        for d in s.log().to_vec() {
            t.apply(d).unwrap();
        }
        assert_eq!(t.hashes(), s.hashes());
        assert_eq!(t.state_hash(), hash);
    }

    #[test]
    fn rewind_restores_the_exact_state() {
        let mut s = Session::new(setup(0.05)).unwrap();
        s.run(Step::Cycle).unwrap();
        let after_one = (s.state_hash(), s.avalanches().len(), s.curve().len());
        let t1 = s.ticks();
        s.run(Step::Cycles(2)).unwrap();
        s.run(Step::Avalanche).unwrap();
        // Step back one avalanche, then go back to the end of cycle 1.
        let back = s.previous_event_tick();
        s.rewind_to_tick(back).unwrap();
        assert_eq!(s.ticks(), back);
        assert_eq!(s.cycle_tick(1), Some(t1));
        s.rewind_to_tick(t1).unwrap();
        assert_eq!(
            (s.state_hash(), s.avalanches().len(), s.curve().len()),
            after_one
        );
        // The cut history replays to the same state.
        let mut t = Session::new(setup(0.05)).unwrap();
        for d in s.log().to_vec() {
            t.apply(d).unwrap();
        }
        assert_eq!(t.state_hash(), s.state_hash());
    }

    #[test]
    fn a_time_sliced_run_equals_an_unlimited_one() {
        let mut a = Session::new(setup(0.05)).unwrap();
        a.run(Step::Cycles(2)).unwrap();
        let mut b = Session::new(setup(0.05)).unwrap();
        b.start(Step::Cycles(2)).unwrap();
        let mut slices = 0u64;
        while !b.work(Budget::Time(std::time::Duration::ZERO)) {
            slices += 1;
        }
        assert!(slices > 1);
        assert_eq!(a.state_hash(), b.state_hash());
        // Cancelling mid-way records a partial step that replays to the same state.
        let mut c = Session::new(setup(0.05)).unwrap();
        c.start(Step::Cycle).unwrap();
        c.work(Budget::Ticks(5));
        c.cancel();
        assert!(c.log()[0].units.is_some());
        let mut d = Session::new(setup(0.05)).unwrap();
        d.apply(c.log()[0]).unwrap();
        assert_eq!(d.state_hash(), c.state_hash());
    }

    #[test]
    fn long_runs_keep_bounded_records_and_rewind_exactly() {
        use self::history::{EXACT_CYCLES, KEEP_AVALANCHES, MAX_CHECKPOINTS, OLD_POINTS};
        let n = 3000;
        let mut s = Session::new(setup(0.05)).unwrap();
        s.run(Step::Cycles(n)).unwrap();
        let cycles = s.cycle();
        let exact = |c: &[LoopPoint], cycles: u64| -> Vec<LoopPoint> {
            c.iter()
                .filter(|p| p.cycle + EXACT_CYCLES > cycles)
                .copied()
                .collect()
        };
        let recent = exact(s.curve(), cycles);
        assert!(
            s.avalanche_count() > 2 * KEEP_AVALANCHES as u64,
            "long enough"
        );
        assert!(s.avalanches().len() <= 2 * KEEP_AVALANCHES);
        assert!(s.curve().len() <= 2 * OLD_POINTS + 1 + recent.len());
        assert!(s.hist.checkpoints_len() > 2);
        assert!(s.hist.checkpoints_len() <= s.hist.checkpoint_cap());
        assert!(s.hist.checkpoint_cap() <= MAX_CHECKPOINTS);
        assert!(
            !matches!(s.cycle_state(), CycleState::Training(c) if c > 200),
            "the search stops at the training budget"
        );
        // Rewinds land on the state a fresh run cut at the same tick has, loop included.
        let end = s.ticks();
        for t in [end / 3, end - 7, end / 2, 5] {
            s.rewind_to_tick(t).unwrap();
            let mut f = Session::new(setup(0.05)).unwrap();
            f.apply(Done {
                step: Step::Cycles(n),
                units: Some(t),
            })
            .unwrap();
            assert_eq!(s.ticks(), t);
            assert_eq!(s.state_hash(), f.state_hash(), "rewind to tick {t}");
            assert_eq!(exact(s.curve(), s.cycle()), exact(f.curve(), f.cycle()));
            assert_eq!(s.avalanches().last(), f.avalanches().last());
            assert_eq!(s.avalanche_count(), f.avalanche_count());
            assert_eq!(s.log(), f.log());
            s.rewind_to_log(0).unwrap();
            s.run(Step::Cycles(n)).unwrap();
        }
        assert_eq!(exact(s.curve(), s.cycle()), recent);
    }

    #[test]
    fn commands_report_typed_events() {
        // Training ends with what it found, a one-event step with its avalanche.
        let mut s = Session::new(setup(0.03)).unwrap();
        s.run(Step::Avalanche).unwrap();
        let a = *s.avalanches().last().unwrap();
        assert_eq!(
            s.take_event(),
            Some(Event::Avalanche {
                size: a.size,
                strain: a.strain
            })
        );
        assert_eq!(s.take_event(), None, "taken once");
        s.run(Step::UntilLimitCycle).unwrap();
        let CycleState::Limit {
            transient,
            period,
            class,
        } = s.cycle_state()
        else {
            panic!("{:?}", s.cycle_state())
        };
        assert_eq!(
            s.take_event(),
            Some(Event::LimitFound {
                transient,
                period,
                class
            })
        );
        // A trained glass at a small amplitude: a slip step finds none in a whole cycle.
        s.run(Step::SetAmplitude(1e-4)).unwrap();
        s.run(Step::Slip).unwrap();
        assert_eq!(s.take_event(), Some(Event::Elastic));
        // Cancelling says where it stopped.
        s.run(Step::SetAmplitude(0.05)).unwrap();
        s.start(Step::Cycles(3)).unwrap();
        s.work(Budget::Ticks(3));
        s.cancel();
        assert!(
            matches!(s.take_event(), Some(Event::Cancelled { step: Step::Cycles(3), cycle, .. }) if cycle == s.cycle()),
        );
        // An engine error stops the command, typed: an avalanche cap of one slip.
        let mut capped = setup(0.05);
        capped.params.avalanche_cap = 1;
        capped.preparation = Preparation::Fresh;
        let mut c = Session::new(capped).unwrap();
        c.run(Step::Cycles(5)).unwrap();
        let e = c.take_event().expect("the cap stops the cycles");
        assert!(e.is_error(), "{e:?}");
        assert!(
            matches!(
                &e,
                Event::Stopped {
                    step: Step::Cycles(5),
                    error: crate::model::ModelError::AvalancheCap { .. }
                }
            ),
            "{e:?}"
        );
        assert!(!c.busy());
    }

    #[test]
    fn bad_commands_are_refused_with_a_reason() {
        let mut s = Session::new(setup(0.05)).unwrap();
        s.run(Step::Quarter).unwrap();
        let e = s.start(Step::Readout).unwrap_err().to_string();
        assert!(e.contains("zero-strain"), "{e}");
        let e = s.start(Step::SetAmplitude(1e9)).unwrap_err().to_string();
        assert!(e.contains("amplitude"), "{e}");
    }
}
