//! The trained state T of an ensemble experiment, with the switch-back state X the training
//! passed through just before it (the −ε_T turning point of the last training cycle), which is
//! what X′ = T + (0 → −ε_T) returns to under return-point memory (paper, Fig. 5A and D).
//!
//! Which state of a limit cycle is T is a definition ([`TState`], docs/model.md §7.2): the state
//! where training first closes the cycle (its entry state, where the search stops), or the state
//! after the whole budget of 𝒩_T cycles, which the paper's protocol ("a sequence of 𝒩_T shear
//! cycles") applies. The two differ only on multiperiodic cycles, where the second is the entry
//! state advanced by (𝒩_T − cycles run) mod p more cycles.

use serde::{Deserialize, Serialize};

use super::cycle::{Phase, quarter_cycle};
use super::train::{TrainOutcome, train_legs};
use crate::model::{Lattice, ModelError, Observer};

/// Which state of the limit cycle training hands on as T.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TState {
    /// The state at which the cycle was first closed (training stops there): T_m of
    /// T_m = T_{m+p}.
    #[default]
    Entry,
    /// The state after the full budget of 𝒩_T cycles: on a limit cycle, the entry state advanced
    /// by (𝒩_T − m − p) mod p cycles; without one, the state after 𝒩_T cycles (as `entry`).
    Budget,
}

impl TState {
    /// Parses "entry" or "budget".
    pub fn parse(s: &str) -> Option<TState> {
        match s {
            "entry" => Some(TState::Entry),
            "budget" => Some(TState::Budget),
            _ => None,
        }
    }

    /// The name [`TState::parse`] reads.
    pub fn name(self) -> &'static str {
        match self {
            TState::Entry => "entry",
            TState::Budget => "budget",
        }
    }

    /// Whether this is the default (serde skips it then, so configurations written before the
    /// option existed keep their form).
    pub fn is_entry(&self) -> bool {
        *self == TState::Entry
    }
}

/// A trained lattice's training outcome and the switch-back state X it was reached from.
#[derive(Debug, Clone, PartialEq)]
pub struct Trained {
    /// The training outcome (`cycles_run` counts every training cycle, the advance to T of
    /// [`TState::Budget`] included; `stress_t` is Σ at T).
    pub outcome: TrainOutcome,
    /// The configuration at −ε_T on the last cycle before T; None when no cycle was run (a budget
    /// of 0: every other training runs at least one cycle, even an elastic glass).
    pub x_before: Option<Vec<i32>>,
}

/// Trains `lat` at `amp` (engine units) for at most `max_cycles` cycles, as
/// [`super::train_fixed`] does (bit for bit the same dynamics and outcome for [`TState::Entry`]),
/// and keeps the −ε_T state of the last cycle. With [`TState::Budget`] a lattice on a limit cycle
/// is then advanced to the phase of the cycle that the full budget would reach.
pub fn train_to<O: Observer>(
    lat: &mut Lattice,
    amp: i64,
    max_cycles: usize,
    which: TState,
    obs: &mut O,
) -> Result<Trained, ModelError> {
    let mut x: Option<Vec<i32>> = None;
    // Whole legs with the engine's loop, as `train_fixed` (the same dynamics as ticks).
    let mut outcome = train_legs(lat, amp, max_cycles, obs, |l| keep(&mut x, l))?;
    if which == TState::Budget && outcome.limit.class.is_cycle() {
        let p = outcome.limit.period;
        let extra = (max_cycles - outcome.cycles_run) % p;
        for _ in 0..extra {
            quarter_cycle(lat, amp, Phase::In, obs)?;
            lat.drive_to_fixed(0, obs)?;
            quarter_cycle(lat, amp, Phase::Out, obs)?;
            keep(&mut x, lat);
            lat.drive_to_fixed(0, obs)?;
        }
        outcome.cycles_run += extra;
        outcome.stress_t = lat.macro_stress();
    }
    Ok(Trained {
        outcome,
        x_before: x,
    })
}

/// Keeps the configuration of `lat` in `x` (the switch-back state X), reusing its buffer.
pub(super) fn keep(x: &mut Option<Vec<i32>>, lat: &Lattice) {
    match x {
        Some(v) => v.copy_from_slice(lat.configuration()),
        None => *x = Some(lat.configuration().to_vec()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ModelParams, NoObserver, Preparation, build};
    use crate::protocol::{CycleClass, full_cycle, train_fixed};

    fn glass(seed: u64) -> Lattice {
        build(ModelParams::with_size(8), seed, Preparation::POORLY_AGED)
            .unwrap()
            .0
    }

    #[test]
    fn entry_equals_train_fixed_and_x_before_is_the_last_turning_point() {
        for (seed, eps) in [(1, 0.03), (2, 0.05), (3, 0.07)] {
            let mut a = glass(seed);
            let amp = a.strain_target(eps).unwrap();
            let mut b = a.clone();
            let want = train_fixed(&mut a, amp, 400, &mut NoObserver).unwrap();
            let got = train_to(&mut b, amp, 400, TState::Entry, &mut NoObserver).unwrap();
            assert_eq!(got.outcome, want, "seed {seed}");
            assert_eq!(a.configuration(), b.configuration());
            // Replaying the training with full cycles: X is the −ε_T state of the last one.
            let mut c = glass(seed);
            let mut x = None;
            for _ in 0..want.cycles_run {
                quarter_cycle(&mut c, amp, Phase::In, &mut NoObserver).unwrap();
                c.drive_to_fixed(0, &mut NoObserver).unwrap();
                quarter_cycle(&mut c, amp, Phase::Out, &mut NoObserver).unwrap();
                x = Some(c.configuration().to_vec());
                c.drive_to_fixed(0, &mut NoObserver).unwrap();
            }
            assert_eq!(c.configuration(), b.configuration());
            assert_eq!(got.x_before, x, "seed {seed}");
        }
    }

    #[test]
    fn budget_advances_a_multiperiodic_cycle_to_the_budgets_phase() {
        let mut seen = 0;
        for seed in 0..40 {
            let mut a = glass(seed);
            let amp = a.strain_target(0.05).unwrap();
            let max = 500;
            let entry = train_to(&mut a.clone(), amp, max, TState::Entry, &mut NoObserver).unwrap();
            if !matches!(entry.outcome.limit.class, CycleClass::Multi(_)) {
                continue;
            }
            let p = entry.outcome.limit.period;
            let got = train_to(&mut a, amp, max, TState::Budget, &mut NoObserver).unwrap();
            assert_eq!(got.outcome.limit, entry.outcome.limit);
            // Cycles run so far ≡ the budget modulo the period: the state of cycle 𝒩_T.
            assert_eq!((max - got.outcome.cycles_run) % p, 0, "seed {seed}");
            assert!(got.outcome.cycles_run <= max);
            // Direct simulation of all 𝒩_T cycles reaches the same state.
            let mut d = glass(seed);
            for _ in 0..max {
                full_cycle(&mut d, amp, Phase::In, &mut NoObserver).unwrap();
            }
            assert_eq!(d.configuration(), a.configuration(), "seed {seed}");
            seen += 1;
            if seen == 2 {
                break;
            }
        }
        assert!(seen > 0, "no multiperiodic glass among the seeds");
    }

    #[test]
    fn names_round_trip() {
        for t in [TState::Entry, TState::Budget] {
            assert_eq!(TState::parse(t.name()), Some(t));
        }
        assert_eq!(TState::parse("x"), None);
    }
}
