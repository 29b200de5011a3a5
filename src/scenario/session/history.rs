//! What a session remembers: the commands done (the log a save records, with a state hash and
//! the ticks of each), the records the explorer draws (avalanches, the stress–strain loop, the
//! stroboscopic states, read-outs) and the checkpoints rewinds restore.

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::core::Core;
use super::readout::Readout;
use crate::scenario::Step;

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
}

/// A stroboscopic sample: the state at the end of a cycle.
#[derive(Debug, Clone)]
pub(super) struct Strobe {
    pub(super) conf: Arc<Vec<i32>>,
    pub(super) tick: u64,
}

/// How long each record list was at a checkpoint.
#[derive(Debug, Clone, Copy)]
struct Lens {
    avalanches: usize,
    curve: usize,
    strobo: usize,
    readouts: usize,
}

/// The state after `log_len` commands.
#[derive(Debug, Clone)]
pub(super) struct Checkpoint {
    pub(super) log_len: usize,
    pub(super) core: Core,
    lens: Lens,
}

/// Most checkpoints kept; past it every other one is dropped (rewinds re-simulate further).
const MAX_CHECKPOINTS: usize = 192;

/// The history of a session.
#[derive(Debug)]
pub(super) struct History {
    pub(super) log: Vec<Done>,
    /// The state hash after each command.
    pub(super) hashes: Vec<u64>,
    /// The session ticks before and after each command.
    pub(super) log_ticks: Vec<(u64, u64)>,
    pub(super) avalanches: Vec<AvalancheRecord>,
    pub(super) curve: Vec<LoopPoint>,
    pub(super) strobo: Vec<Strobe>,
    pub(super) readouts: Vec<Readout>,
    checkpoints: Vec<Checkpoint>,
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
            curve: vec![LoopPoint {
                strain: 0.0,
                stress,
                cycle: 0,
            }],
            strobo: vec![Strobe {
                conf: initial,
                tick: 0,
            }],
            readouts: Vec::new(),
            checkpoints: Vec::new(),
        }
    }

    fn lens(&self) -> Lens {
        Lens {
            avalanches: self.avalanches.len(),
            curve: self.curve.len(),
            strobo: self.strobo.len(),
            readouts: self.readouts.len(),
        }
    }

    /// Records a command done, with the state hash after it and the ticks it spanned.
    pub(super) fn push(&mut self, d: Done, hash: u64, ticks: (u64, u64)) {
        self.log.push(d);
        self.hashes.push(hash);
        self.log_ticks.push(ticks);
    }

    /// Keeps a copy of `core` as the state after the current log (replacing one taken at the same
    /// log length).
    pub(super) fn checkpoint(&mut self, core: &Core) {
        if self
            .checkpoints
            .last()
            .is_some_and(|c| c.log_len == self.log.len())
        {
            self.checkpoints.pop();
        }
        let cp = Checkpoint {
            log_len: self.log.len(),
            core: core.clone(),
            lens: self.lens(),
        };
        self.checkpoints.push(cp);
        if self.checkpoints.len() > MAX_CHECKPOINTS {
            // Keep the first and thin the rest: rewinds stay exact, just re-simulate more.
            let last = self.checkpoints.len() - 1;
            let mut k = 0;
            self.checkpoints.retain(|_| {
                k += 1;
                k == 1 || k % 2 == 1 || k == last + 1
            });
        }
    }

    /// Goes back to the latest checkpoint taken at most `keep` commands in: drops the later
    /// checkpoints, records and commands, and returns the checkpoint's state.
    pub(super) fn restore(&mut self, keep: usize) -> Core {
        let idx = self
            .checkpoints
            .iter()
            .rposition(|c| c.log_len <= keep)
            .unwrap_or(0);
        self.checkpoints.truncate(idx + 1);
        let cp = &self.checkpoints[idx];
        self.avalanches.truncate(cp.lens.avalanches);
        self.curve.truncate(cp.lens.curve);
        self.strobo.truncate(cp.lens.strobo);
        self.readouts.truncate(cp.lens.readouts);
        self.log.truncate(cp.log_len);
        self.hashes.truncate(cp.log_len);
        self.log_ticks.truncate(cp.log_len);
        cp.core.clone()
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
