//! The budget of a resumable run: how much work it may do before it returns to its caller
//! (unlimited, a wall-clock slice, an exact number of ticks), spent tick by tick by a [`Meter`]
//! that also watches a stop flag; and the progress reports of a run.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// How much work a resumable run may do before it returns to its caller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Budget {
    /// Run to completion.
    Unlimited,
    /// Stop once this wall-clock time has passed (the explorer's frame slice). The clock is read
    /// every [`Meter::CLOCK_EVERY`] ticks.
    Time(Duration),
    /// Stop after exactly this many ticks.
    Ticks(u64),
}

/// A [`Budget`] being spent, tick by tick, and an optional stop flag (set by a Ctrl-C handler or
/// another thread) that ends the run at the next tick.
#[derive(Debug)]
pub struct Meter<'a> {
    budget: Budget,
    start: Instant,
    ticks: u64,
    stop: Option<&'a AtomicBool>,
    spent: bool,
}

impl Meter<'static> {
    /// A meter for `budget`, its clock starting now.
    pub fn new(budget: Budget) -> Meter<'static> {
        Meter {
            budget,
            start: Instant::now(),
            ticks: 0,
            stop: None,
            spent: false,
        }
    }

    /// A meter that never runs out.
    pub fn unlimited() -> Meter<'static> {
        Meter::new(Budget::Unlimited)
    }
}

impl<'a> Meter<'a> {
    /// The clock of a [`Budget::Time`] is read once per this many ticks (a tick is one slip, a
    /// few ns to a few µs; reading the clock costs about 20 ns).
    pub const CLOCK_EVERY: u64 = 16;

    /// Also stop as soon as `stop` is set.
    pub fn with_stop<'b>(self, stop: &'b AtomicBool) -> Meter<'b> {
        Meter {
            budget: self.budget,
            start: self.start,
            ticks: self.ticks,
            stop: Some(stop),
            spent: self.spent,
        }
    }

    /// Whether one more tick may run; if so it is counted. Once it has said no it keeps saying
    /// no.
    #[inline]
    pub fn allow(&mut self) -> bool {
        if self.spent {
            return false;
        }
        let over = match self.budget {
            Budget::Unlimited => false,
            Budget::Ticks(n) => self.ticks >= n,
            Budget::Time(d) => {
                self.ticks > 0
                    && self.ticks.is_multiple_of(Self::CLOCK_EVERY)
                    && self.start.elapsed() >= d
            }
        };
        if over || self.stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
            self.spent = true;
            return false;
        }
        self.ticks += 1;
        true
    }

    /// Whether a costly unit of work (much more than a tick: copying a lattice for a read-out
    /// replica) may start: like [`Meter::allow`], but the clock of a [`Budget::Time`] is read
    /// now rather than every [`Meter::CLOCK_EVERY`] ticks.
    pub fn allow_costly(&mut self) -> bool {
        if !self.spent
            && let Budget::Time(d) = self.budget
            && self.ticks > 0
            && self.start.elapsed() >= d
        {
            self.spent = true;
        }
        self.allow()
    }

    /// Ticks allowed so far.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// Whether the stop flag ended the run (rather than the budget).
    pub fn stopped(&self) -> bool {
        self.stop.is_some_and(|s| s.load(Ordering::Relaxed))
    }
}

/// Where a resumable run stands when it returns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// The work is complete.
    Done,
    /// The budget ran out (or the stop flag was set) first; call again to resume.
    Paused,
}

/// Receives a training run's progress (the CLI draws a bar, the explorer a counter).
pub trait TrainProgress {
    /// `cycles` of at most `budget` training cycles are done.
    fn cycles(&mut self, _cycles: usize, _budget: usize) {}
}

/// No progress report.
impl TrainProgress for () {}

/// A closure `|cycles, budget|` is a progress report.
impl<F: FnMut(usize, usize)> TrainProgress for F {
    fn cycles(&mut self, cycles: usize, budget: usize) {
        self(cycles, budget)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn meters_stop_on_ticks_time_and_flag() {
        let mut m = Meter::new(Budget::Ticks(3));
        assert!(m.allow() && m.allow() && m.allow());
        assert!(!m.allow() && !m.allow());
        assert_eq!(m.ticks(), 3);
        let mut t = Meter::new(Budget::Time(Duration::ZERO));
        let n = (0..100).take_while(|_| t.allow()).count() as u64;
        assert_eq!(n, Meter::CLOCK_EVERY);
        let flag = AtomicBool::new(false);
        let mut f = Meter::unlimited().with_stop(&flag);
        assert!(f.allow());
        flag.store(true, Ordering::Relaxed);
        assert!(!f.allow() && f.stopped());
        let mut c = Meter::new(Budget::Time(Duration::ZERO));
        assert!(c.allow_costly(), "the first unit always runs");
        assert!(
            !c.allow_costly() && !c.allow(),
            "then the clock is read at once"
        );
    }
}
