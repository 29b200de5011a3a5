//! What a session remembers: the commands done (the log a save records, with a state hash and
//! the ticks of each), the records the explorer draws (avalanches, the stress–strain loop, the
//! stroboscopic states, read-outs) and the checkpoints rewinds restore.
//!
//! Memory stays flat however long the session runs: the log grows per command (not per cycle),
//! the loop curve keeps the last [`EXACT_CYCLES`] cycles exactly and at most
//! 2 × [`OLD_POINTS`] decimated points of older ones, the avalanche list the most recent
//! [`KEEP_AVALANCHES`] to 2 × that, the stroboscopic states one configuration (the last) and one
//! tick per cycle, and at most [`MAX_CHECKPOINTS`] checkpoints (fewer on large lattices), spaced
//! out in time as the session grows. A rewind restores a checkpoint at least [`EXACT_CYCLES`] cycles before its target and
//! re-simulates from there, so what the explorer draws at the target is exact again.

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::driven::Driven;
use super::job::Job;
use super::readout::Readout;
use super::step::Step;

/// One command of the history, as done.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Done {
    /// The command.
    pub step: Step,
    /// Units done when it was cancelled (or cut by a rewind); `None` when it ran to its end.
    pub units: Option<u64>,
}

/// One finished avalanche, for the log and the loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AvalancheRecord {
    /// Cycle number (completed cycles before it).
    pub cycle: u64,
    /// Applied strain.
    pub strain: f64,
    /// Number of slips.
    pub size: u64,
    /// The first cell to slip.
    pub trigger: usize,
    /// Σ before and after.
    pub stress_before: f64,
    /// Σ after relaxation.
    pub stress_after: f64,
    /// Session tick at which it ended.
    pub tick: u64,
}

/// One point of the stress-strain loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopPoint {
    /// Applied strain ε.
    pub strain: f64,
    /// Macroscopic stress Σ.
    pub stress: f64,
    /// Cycle it belongs to.
    pub cycle: u64,
    /// Session tick after which it was recorded.
    pub tick: u64,
}

/// Cycles of the loop curve kept exactly: the current one and the ones before it (what the
/// explorer draws).
pub(super) const EXACT_CYCLES: u64 = 5;

/// Points of older cycles kept: when there are twice as many, every other one is dropped.
pub(super) const OLD_POINTS: usize = 2048;

/// Avalanches kept: when there are twice as many, the older half is dropped.
pub(super) const KEEP_AVALANCHES: usize = 4096;

/// Most checkpoints kept; past it every other one is dropped (rewinds re-simulate further).
pub(super) const MAX_CHECKPOINTS: usize = 96;

/// Fewest checkpoints kept however large the lattice.
const MIN_CHECKPOINTS: usize = 8;

/// What the checkpoints may hold in all, roughly: one is a whole driven state, measured at about
/// [`CHECKPOINT_BYTES_PER_CELL`] bytes per cell (lattice, landscape drawn so far, limit-cycle
/// search), so large lattices keep fewer (96 at 32×32, 10 at 128×128).
const CHECKPOINT_BYTES: usize = 256 << 20;

/// See [`CHECKPOINT_BYTES`] (≈ 125 MB for 96 checkpoints at 32×32 in `qmep bench explorer`).
const CHECKPOINT_BYTES_PER_CELL: usize = 1536;

/// How many checkpoints a lattice of `cells` cells keeps.
fn checkpoint_cap(cells: usize) -> usize {
    (CHECKPOINT_BYTES / (cells.max(1) * CHECKPOINT_BYTES_PER_CELL))
        .clamp(MIN_CHECKPOINTS, MAX_CHECKPOINTS)
}

/// Fewest ticks between two checkpoints taken inside a command.
const MIN_GAP_TICKS: u64 = 4096;

/// The state at a checkpoint: after `log_len` commands, or inside command `log_len` when `job`
/// is its job in progress.
#[derive(Debug, Clone)]
pub(super) struct Checkpoint {
    pub(super) log_len: usize,
    pub(super) driven: Driven,
    pub(super) job: Option<Job>,
    readouts: usize,
    avalanche_total: u64,
    last_strobe: Arc<Vec<i32>>,
}

impl Checkpoint {
    fn ticks(&self) -> u64 {
        self.driven.driver.ticks()
    }
}

/// The history of a session.
#[derive(Debug, Clone)]
pub(super) struct History {
    pub(super) log: Vec<Done>,
    /// The state hash after each command.
    pub(super) hashes: Vec<u64>,
    /// The session ticks before and after each command.
    pub(super) log_ticks: Vec<(u64, u64)>,
    /// The most recent avalanches (see [`KEEP_AVALANCHES`]).
    pub(super) avalanches: Vec<AvalancheRecord>,
    /// Avalanches finished since preparation.
    pub(super) avalanche_total: u64,
    /// The loop curve: decimated older cycles, then the last [`EXACT_CYCLES`] exactly.
    pub(super) curve: Vec<LoopPoint>,
    /// The points of cycles from this one on are exact (none older has been dropped).
    exact_from: u64,
    /// The tick at which each cycle ended (entry 0: the prepared glass, tick 0).
    pub(super) strobo_ticks: Vec<u64>,
    /// The last stroboscopic configuration.
    pub(super) last_strobe: Arc<Vec<i32>>,
    pub(super) readouts: Vec<Readout>,
    /// Shared, so a copy of the session (the explorer keeps one to go forward again after a
    /// rewind) does not copy every checkpoint's lattice.
    checkpoints: Vec<Arc<Checkpoint>>,
    /// Most checkpoints kept (see [`checkpoint_cap`]).
    cap: usize,
}

impl History {
    /// The history of a prepared glass: its stroboscopic state T_0 and the first point of the
    /// loop.
    pub(super) fn new(initial: Arc<Vec<i32>>, stress: f64) -> History {
        History {
            log: Vec::new(),
            hashes: Vec::new(),
            log_ticks: Vec::new(),
            avalanches: Vec::new(),
            avalanche_total: 0,
            curve: vec![LoopPoint {
                strain: 0.0,
                stress,
                cycle: 0,
                tick: 0,
            }],
            exact_from: 0,
            strobo_ticks: vec![0],
            last_strobe: initial.clone(),
            readouts: Vec::new(),
            checkpoints: Vec::new(),
            cap: checkpoint_cap(initial.len()),
        }
    }

    /// Records a finished avalanche, dropping the older half of the list when it is full.
    pub(super) fn push_avalanche(&mut self, a: AvalancheRecord) {
        if self.avalanches.len() >= 2 * KEEP_AVALANCHES {
            self.avalanches.drain(..KEEP_AVALANCHES);
        }
        self.avalanches.push(a);
        self.avalanche_total += 1;
    }

    /// Records a cycle end at tick `tick` with stroboscopic configuration `conf`; `cycles` is the
    /// number of completed cycles. Thins the part of the loop curve that is no longer exact.
    pub(super) fn end_cycle(&mut self, conf: Arc<Vec<i32>>, tick: u64, cycles: u64) {
        self.strobo_ticks.push(tick);
        self.last_strobe = conf;
        let split = self
            .curve
            .partition_point(|p| p.cycle + EXACT_CYCLES <= cycles);
        if split > 2 * OLD_POINTS {
            // Keep every other older point (the first always): amortised O(1) per point.
            let mut k = 0;
            let mut kept = 0;
            while k < split {
                self.curve[kept] = self.curve[k];
                kept += 1;
                k += 2;
            }
            self.curve.drain(kept..split);
            self.exact_from = self.exact_from.max(cycles + 1 - EXACT_CYCLES);
        }
    }

    /// Records a command done, with the state hash after it and the ticks it spanned.
    pub(super) fn push(&mut self, d: Done, hash: u64, ticks: (u64, u64)) {
        self.log.push(d);
        self.hashes.push(hash);
        self.log_ticks.push(ticks);
    }

    fn take(&self, driven: &Driven, job: Option<&Job>) -> Checkpoint {
        Checkpoint {
            log_len: self.log.len(),
            driven: driven.clone(),
            job: job.cloned(),
            readouts: self.readouts.len(),
            avalanche_total: self.avalanche_total,
            last_strobe: self.last_strobe.clone(),
        }
    }

    /// Keeps a copy of `driven` as the state after the current log (replacing one taken at the same
    /// log length between commands).
    pub(super) fn checkpoint(&mut self, driven: &Driven) {
        if self
            .checkpoints
            .last()
            .is_some_and(|c| c.log_len == self.log.len() && c.job.is_none())
        {
            self.checkpoints.pop();
        }
        let cp = self.take(driven, None);
        self.keep(cp);
    }

    /// Whether a command running at `ticks` should leave a checkpoint now: the gap since the
    /// last one grows with the session, so their number stays bounded as it runs.
    pub(super) fn checkpoint_due(&self, ticks: u64) -> bool {
        let last = self.checkpoints.last().map_or(0, |c| c.ticks());
        let gap = MIN_GAP_TICKS.max(ticks / (self.cap as u64 / 2));
        ticks >= last + gap
    }

    /// Keeps a copy of `driven` inside the command in progress, with its `job`.
    pub(super) fn checkpoint_in(&mut self, driven: &Driven, job: &Job) {
        let cp = self.take(driven, Some(job));
        self.keep(cp);
    }

    fn keep(&mut self, cp: Checkpoint) {
        self.checkpoints.push(Arc::new(cp));
        if self.checkpoints.len() > self.cap {
            // Keep the first and thin the rest: rewinds stay exact, just re-simulate more.
            let last = self.checkpoints.len() - 1;
            let mut k = 0;
            self.checkpoints.retain(|_| {
                k += 1;
                k == 1 || k % 2 == 1 || k == last + 1
            });
        }
    }

    /// Checkpoints kept (for tests of the bound).
    #[cfg(test)]
    pub(super) fn checkpoints_len(&self) -> usize {
        self.checkpoints.len()
    }

    /// Most checkpoints kept (for tests of the bound).
    #[cfg(test)]
    pub(super) fn checkpoint_cap(&self) -> usize {
        self.cap
    }

    /// Completed cycles at tick `t` (as far as the history knows).
    fn cycles_at(&self, t: u64) -> u64 {
        (self.strobo_ticks.partition_point(|&x| x <= t) as u64).saturating_sub(1)
    }

    /// Goes back to a checkpoint for a rewind to tick `to` after at most `keep` commands: the
    /// latest one at or before it from which the loop curve at `to` comes out exact (the cycles
    /// the explorer draws are still exact in the kept curve, or the checkpoint is
    /// [`EXACT_CYCLES`] cycles before `to` so the re-simulation redraws them), else the first. Drops the later checkpoints, records
    /// and commands, and returns the checkpoint's state (with its job when it was taken inside a
    /// command: command `log_len` of the old log, to be resumed).
    pub(super) fn restore(&mut self, keep: usize, to: u64) -> (usize, Driven, Option<Job>) {
        let target_cycles = self.cycles_at(to);
        let idx = self
            .checkpoints
            .iter()
            .rposition(|c| {
                let cycles = c.driven.driver.cycles();
                c.log_len <= keep
                    && c.ticks() <= to
                    && (cycles + EXACT_CYCLES <= target_cycles
                        || self.exact_from + EXACT_CYCLES <= target_cycles + 1)
            })
            .unwrap_or(0);
        self.checkpoints.truncate(idx + 1);
        let cp = &self.checkpoints[idx];
        let t = cp.ticks();
        let n = self.avalanches.partition_point(|a| a.tick <= t);
        self.avalanches.truncate(n);
        self.avalanche_total = cp.avalanche_total;
        let n = self.curve.partition_point(|p| p.tick <= t);
        self.curve.truncate(n.max(1));
        self.strobo_ticks
            .truncate(cp.driven.driver.cycles() as usize + 1);
        self.last_strobe = cp.last_strobe.clone();
        self.readouts.truncate(cp.readouts);
        self.log.truncate(cp.log_len);
        self.hashes.truncate(cp.log_len);
        self.log_ticks.truncate(cp.log_len);
        (cp.log_len, cp.driven.clone(), cp.job.clone())
    }

    /// How many commands had ended by tick `t`, and the command running at `t` with the ticks it
    /// had done by then (a command that spans `t`).
    pub(super) fn cut_at_tick(&self, t: u64) -> (usize, Option<(Step, u64)>) {
        let keep = self.log_ticks.iter().take_while(|x| x.1 <= t).count();
        let partial = (keep < self.log.len() && self.log_ticks[keep].0 < t)
            .then(|| (self.log[keep].step, t - self.log_ticks[keep].0));
        (keep, partial)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn large_lattices_keep_fewer_checkpoints() {
        assert_eq!(checkpoint_cap(32 * 32), MAX_CHECKPOINTS);
        assert_eq!(checkpoint_cap(128 * 128), 10);
        assert_eq!(checkpoint_cap(1024 * 1024), MIN_CHECKPOINTS);
    }
}
