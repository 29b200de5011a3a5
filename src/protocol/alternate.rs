//! Training that alternates two amplitudes, for multiple memories (beyond the paper: the
//! protocol of Keim and Nagel's and Fiocco, Foffi and Sastry's multiple-memory experiments, on
//! this model). A *round* is one full cycle at ε₁ followed by one at ε₂:
//! 0 → ε₁ → 0 → −ε₁ → 0 → ε₂ → 0 → −ε₂ → 0. Rounds repeat until the state at the end of a round
//! repeats (a limit cycle of rounds, found exactly as for one amplitude, [`super::limit`]) or the
//! budget of rounds is spent. T is the state at the end of a round, after the ε₂ cycle.
//!
//! Under return-point memory both amplitudes are stored: a read-out from T retraces the ε₂ loop
//! for ε_R ≤ ε₂ and returns to the state after the ε₁ cycle at ε_R = ε₁, so the read-out curve
//! can dip at both (docs/model.md §9.3).

use super::cycle::{Phase, quarter_cycle};
use super::limit::LimitSearch;
use super::train::outcome_of;
use super::trained::{TState, Trained, keep};
use crate::model::{Lattice, ModelError, Observer};

/// One round: a full cycle at `first`, then one at `second` (engine units), calling `at_minus`
/// at the −ε₂ turning point.
fn round<O: Observer>(
    lat: &mut Lattice,
    first: i64,
    second: i64,
    obs: &mut O,
    at_minus: &mut impl FnMut(&Lattice),
) -> Result<(), ModelError> {
    for a in [first, second] {
        lat.drive_to_fixed(a, obs)?;
        lat.drive_to_fixed(0, obs)?;
        lat.drive_to_fixed(-a, obs)?;
        if a == second {
            at_minus(lat);
        }
        lat.drive_to_fixed(0, obs)?;
    }
    Ok(())
}

/// Trains `lat` in rounds of one cycle at `first` (ε₁) and one at `second` (ε₂), both in engine
/// units and in phase, for at most `max_rounds` rounds. The outcome counts rounds where a single
/// training counts cycles (`cycles_run`, `max_cycles`, the transient and period of the limit
/// cycle, `cycle_slips` per round); its `amp` is ε₁. `x_before` is the −ε₂ state of the last
/// round. With [`TState::Budget`] a lattice on a limit cycle of rounds is advanced to the phase
/// the whole budget reaches. A lattice away from ε = 0 is first driven there.
pub fn train_alternating<O: Observer>(
    lat: &mut Lattice,
    first: i64,
    second: i64,
    max_rounds: usize,
    which: TState,
    obs: &mut O,
) -> Result<Trained, ModelError> {
    if lat.strain_fixed() != 0 {
        lat.drive_to_fixed(0, obs)?;
    }
    let mut x: Option<Vec<i32>> = None;
    let mut keep = |l: &Lattice| keep(&mut x, l);
    let mut search = LimitSearch::start(lat);
    while search.found().is_none() && search.cycles() < max_rounds {
        round(lat, first, second, obs, &mut keep)?;
        search.cycle_end(lat);
    }
    let mut outcome = outcome_of(&search, first, max_rounds, lat);
    if which == TState::Budget && outcome.limit.class.is_cycle() {
        let extra = (max_rounds - outcome.cycles_run) % outcome.limit.period;
        for _ in 0..extra {
            round(lat, first, second, obs, &mut keep)?;
        }
        outcome.cycles_run += extra;
        outcome.stress_t = lat.macro_stress();
    }
    Ok(Trained {
        outcome,
        x_before: x,
    })
}

/// One round from the current state (at ε = 0), cycle by cycle through the quarter-cycle
/// protocol: what [`train_alternating`] repeats, for tests and for callers that step rounds
/// themselves.
pub fn alternating_round<O: Observer>(
    lat: &mut Lattice,
    first: i64,
    second: i64,
    obs: &mut O,
) -> Result<(), ModelError> {
    for a in [first, second] {
        quarter_cycle(lat, a, Phase::In, obs)?;
        lat.drive_to_fixed(0, obs)?;
        quarter_cycle(lat, a, Phase::Out, obs)?;
        lat.drive_to_fixed(0, obs)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ModelParams, NoObserver, Preparation, build};
    use crate::protocol::{CycleClass, full_cycle, train_to};

    fn glass(seed: u64) -> Lattice {
        build(ModelParams::with_size(8), seed, Preparation::POORLY_AGED)
            .unwrap()
            .0
    }

    #[test]
    fn a_found_cycle_of_rounds_really_repeats() {
        let mut found = 0;
        for seed in 0..6 {
            let mut lat = glass(seed);
            let (e1, e2) = (
                lat.strain_target(0.05).unwrap(),
                lat.strain_target(0.03).unwrap(),
            );
            let o = train_alternating(&mut lat, e1, e2, 500, TState::Entry, &mut NoObserver)
                .unwrap()
                .outcome;
            if !o.limit.class.is_cycle() {
                continue;
            }
            found += 1;
            let t = lat.configuration().to_vec();
            for _ in 0..o.limit.period {
                alternating_round(&mut lat, e1, e2, &mut NoObserver).unwrap();
            }
            assert_eq!(lat.configuration(), &t[..], "seed {seed}");
            assert_eq!(o.cycles_run, o.limit.transient + o.limit.period);
            assert_eq!(o.cycle_slips.len(), o.cycles_run);
        }
        assert!(found > 0, "no glass reached a limit cycle of rounds");
    }

    #[test]
    fn rounds_are_the_two_cycles_one_after_the_other() {
        // Replaying with full cycles gives the same T, the same slips and the same X₋.
        for seed in [1, 4] {
            let mut a = glass(seed);
            let (e1, e2) = (
                a.strain_target(0.045).unwrap(),
                a.strain_target(0.02).unwrap(),
            );
            let mut b = a.clone();
            let got =
                train_alternating(&mut a, e1, e2, 300, TState::Entry, &mut NoObserver).unwrap();
            let mut x = None;
            let mut slips = Vec::new();
            for _ in 0..got.outcome.cycles_run {
                let s0 = b.slips();
                full_cycle(&mut b, e1, Phase::In, &mut NoObserver).unwrap();
                quarter_cycle(&mut b, e2, Phase::In, &mut NoObserver).unwrap();
                b.drive_to_fixed(0, &mut NoObserver).unwrap();
                quarter_cycle(&mut b, e2, Phase::Out, &mut NoObserver).unwrap();
                x = Some(b.configuration().to_vec());
                b.drive_to_fixed(0, &mut NoObserver).unwrap();
                slips.push(b.slips() - s0);
            }
            assert_eq!(a.configuration(), b.configuration(), "seed {seed}");
            assert_eq!(got.x_before, x);
            assert_eq!(got.outcome.cycle_slips, slips);
            assert!((got.outcome.amp - 0.045).abs() < 1e-7);
        }
    }

    #[test]
    fn alternating_an_amplitude_with_itself_is_training_at_it() {
        // Two cycles at ε per round: on a period-1 cycle the same T as plain training.
        let mut seen = 0;
        for seed in 0..4 {
            let mut a = glass(seed);
            let e = a.strain_target(0.03).unwrap();
            let mut b = a.clone();
            let one = train_to(&mut a, e, 400, TState::Entry, &mut NoObserver).unwrap();
            let two = train_alternating(&mut b, e, e, 200, TState::Entry, &mut NoObserver).unwrap();
            if one.outcome.limit.class == CycleClass::Elastic
                || one.outcome.limit.period == 1 && one.outcome.limit.class.is_cycle()
            {
                assert_eq!(a.configuration(), b.configuration(), "seed {seed}");
                assert_eq!(two.outcome.limit.period, 1);
                seen += 1;
            }
        }
        assert!(seen > 0, "no period-1 glass among the seeds");
    }

    #[test]
    fn budget_reaches_the_state_of_the_whole_budget() {
        let mut seen = 0;
        for seed in 0..6 {
            let mut a = glass(seed);
            let (e1, e2) = (
                a.strain_target(0.06).unwrap(),
                a.strain_target(0.03).unwrap(),
            );
            let max = 60;
            let got =
                train_alternating(&mut a, e1, e2, max, TState::Budget, &mut NoObserver).unwrap();
            let mut d = glass(seed);
            for _ in 0..max {
                alternating_round(&mut d, e1, e2, &mut NoObserver).unwrap();
            }
            if got.outcome.limit.class.is_cycle() {
                assert_eq!(d.configuration(), a.configuration(), "seed {seed}");
                assert_eq!((max - got.outcome.cycles_run) % got.outcome.limit.period, 0);
                seen += 1;
            }
        }
        assert!(seen > 0, "no glass reached a limit cycle of rounds");
    }
}
