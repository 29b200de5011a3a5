//! Brent's cycle detector on a sequence of configuration hashes: O(1) per step and no memory of
//! the states seen. The engine's relaxation loops and the protocol's step-at-a-time drivers all
//! watch for a configuration that repeats with it, so a loop is found after the same step
//! everywhere.

/// The detector: a saved hash that moves on after 1, 2, 4, 8… steps, and the steps since.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Brent {
    saved: u64,
    power: u64,
    lam: u64,
}

impl Brent {
    /// A detector whose first saved state has `hash`.
    #[inline]
    pub fn new(hash: u64) -> Brent {
        Brent {
            saved: hash,
            power: 1,
            lam: 0,
        }
    }

    /// One step to a state with `hash`: `Some(period)` when it equals the saved state, a loop
    /// of that period to be confirmed. [`Brent::advance`] ends the step.
    #[inline(always)]
    pub fn hit(&mut self, hash: u64) -> Option<u64> {
        self.lam += 1;
        (hash == self.saved).then_some(self.lam)
    }

    /// Ends a step at the state with `hash` (after a confirmation that found no loop, the state
    /// it left): once a power of two steps went by, that state is the saved one.
    #[inline(always)]
    pub fn advance(&mut self, hash: u64) {
        if self.lam == self.power {
            self.saved = hash;
            self.power *= 2;
            self.lam = 0;
        }
    }

    /// [`Brent::hit`] and [`Brent::advance`] at the same state, for drivers that confirm a hit
    /// later.
    #[inline]
    pub fn step(&mut self, hash: u64) -> Option<u64> {
        let hit = self.hit(hash);
        self.advance(hash);
        hit
    }
}

#[cfg(test)]
mod tests {
    use super::Brent;

    #[test]
    fn a_sequence_that_enters_a_cycle_is_caught_with_its_period() {
        // 0, 1, 2, then 3 4 5 6 7 3 4 5 …: a cycle of period 5 after a tail of 3.
        let seq = |k: u64| if k < 3 { k } else { 3 + (k - 3) % 5 };
        let mut b = Brent::new(seq(0));
        let found = (1..100).find_map(|k| b.step(seq(k)).map(|p| (k, p)));
        let (at, period) = found.expect("a cycle");
        assert_eq!(period, 5);
        assert_eq!(
            seq(at),
            seq(at - period),
            "the state repeats after the period"
        );
        // A sequence without repeats is never caught.
        let mut b = Brent::new(0);
        assert!((1..1000).all(|k| b.step(k).is_none()));
    }
}
