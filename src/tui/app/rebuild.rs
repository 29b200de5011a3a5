//! Rebuilding a session from its setup and a list of recorded steps, in time slices, beside the
//! session on screen: how the explorer returns to a tour's state (after a detour, one step back,
//! a restart) without freezing the screen. The steps run through the same `start_limited` and
//! `work` as everywhere else, so the rebuilt state is the replayed one, bit for bit.

use std::time::{Duration, Instant};

use crate::scenario::{Budget, Done, Session, Setup};

/// A rebuild in progress.
#[derive(Debug)]
pub struct Rebuild {
    session: Session,
    steps: Vec<Done>,
    next: usize,
    /// The tour position the rebuilt state stands for.
    pub tour_pos: usize,
}

impl Rebuild {
    /// Prepares the glass of `setup`; the steps run under [`Rebuild::work`].
    pub fn new(setup: Setup, steps: Vec<Done>, tour_pos: usize) -> Result<Rebuild, String> {
        Ok(Rebuild {
            session: Session::new(setup).map_err(|e| e.to_string())?,
            steps,
            next: 0,
            tour_pos,
        })
    }

    /// (steps done, steps in all), for the progress bar.
    pub fn progress(&self) -> (usize, usize) {
        (self.next, self.steps.len())
    }

    /// Works for about `budget`; `Ok(true)` when every step has run.
    pub fn work(&mut self, budget: Duration) -> Result<bool, String> {
        let t0 = Instant::now();
        loop {
            let left = budget.saturating_sub(t0.elapsed());
            if self.session.busy() {
                if !self.session.work(Budget::Time(left)) {
                    return Ok(false);
                }
                // The step ended; an engine error ends the rebuild with its message.
                if let Some(m) = self.session.take_message()
                    && m.contains(" stopped: ")
                {
                    return Err(m);
                }
                self.next += 1;
            } else if self.next < self.steps.len() {
                let d = self.steps[self.next];
                self.session
                    .start_limited(d.step, d.units)
                    .map_err(|e| format!("step {} ({}): {e}", self.next + 1, d.step.label()))?;
                if !self.session.busy() {
                    self.next += 1;
                }
            } else {
                return Ok(true);
            }
            if t0.elapsed() >= budget {
                return Ok(self.next >= self.steps.len() && !self.session.busy());
            }
        }
    }

    /// The rebuilt session (call when [`Rebuild::work`] said it is done).
    pub fn into_session(mut self) -> Session {
        let _ = self.session.take_message();
        self.session
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ModelParams, Preparation};
    use crate::scenario::{Protocol, Step};

    #[test]
    fn a_sliced_rebuild_equals_the_session_it_copies() {
        let setup = Setup {
            params: ModelParams::with_size(8),
            seed: 5,
            preparation: Preparation::POORLY_AGED,
            protocol: Protocol::default(),
        };
        let mut s = Session::new(setup).unwrap();
        for st in [Step::Avalanche, Step::SetAmplitude(0.05), Step::Cycles(3)] {
            s.run(st).unwrap();
        }
        s.start(Step::Cycle).unwrap();
        s.work(Budget::Ticks(7));
        s.cancel();
        let mut r = Rebuild::new(setup, s.log().to_vec(), 4).unwrap();
        let mut slices = 0;
        while !r.work(Duration::ZERO).unwrap() {
            slices += 1;
        }
        assert!(slices > 1, "the rebuild ran in slices");
        assert_eq!(r.progress(), (4, 4));
        let t = r.into_session();
        assert_eq!(t.state_hash(), s.state_hash());
        assert_eq!(t.hashes(), s.hashes());
    }
}
