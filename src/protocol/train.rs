//! Training: cycles 0 → ε_T → −ε_T → 0 until the T-state repeats or the cycle budget is spent.

use serde::{Deserialize, Serialize};

use super::cycle::{Phase, full_cycle};
use super::limit::{CycleDetector, LimitCycle};
use crate::model::{Lattice, ModelError, Observer};

/// The result of [`train`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainOutcome {
    /// Training amplitude ε_T.
    pub amp: f64,
    /// Cycles actually run (training stops as soon as the limit cycle is proven).
    pub cycles_run: usize,
    /// The cycle budget 𝒩_T.
    pub max_cycles: usize,
    /// The limit cycle, or class `None`.
    pub limit: LimitCycle,
    /// Slips during the whole training.
    pub total_slips: u64,
    /// Slips of every cycle run, in order.
    pub cycle_slips: Vec<u64>,
    /// Macroscopic stress Σ at the final T-state.
    pub stress_t: f64,
}

/// Trains `lat` at amplitude `amp` (a strain, > 0) for at most `max_cycles` cycles. The lattice
/// must be at ε = 0 (its current state is T_0). On return it sits at the last T-state, which is
/// on the limit cycle when one was found.
pub fn train<O: Observer>(
    lat: &mut Lattice,
    amp: f64,
    max_cycles: usize,
    obs: &mut O,
) -> Result<TrainOutcome, ModelError> {
    if !(amp.is_finite() && amp > 0.0) {
        return Err(ModelError::InvalidParameter {
            field: "amplitude",
            value: amp.to_string(),
            expected: "a positive strain",
        });
    }
    let a = lat.strain_target(amp)?;
    train_fixed(lat, a, max_cycles, obs).map(|mut o| {
        o.amp = amp;
        o
    })
}

/// [`train`] with the amplitude in engine units.
pub fn train_fixed<O: Observer>(
    lat: &mut Lattice,
    amp: i64,
    max_cycles: usize,
    obs: &mut O,
) -> Result<TrainOutcome, ModelError> {
    if lat.strain_fixed() != 0 {
        lat.drive_to_fixed(0, obs)?;
    }
    let mut det = CycleDetector::new(lat.cells());
    let mut cycle_slips = Vec::new();
    let mut limit = None;
    det.record(lat.configuration(), lat.hash());
    for _ in 0..max_cycles {
        let c = full_cycle(lat, amp, Phase::In, obs)?;
        cycle_slips.push(c.slips());
        det.cycle_done(c.slips());
        if let Some(lc) = det.record(lat.configuration(), lat.hash()) {
            limit = Some(lc);
            break;
        }
    }
    let cycles_run = cycle_slips.len();
    Ok(TrainOutcome {
        amp: lat.scale().strain_of(amp),
        cycles_run,
        max_cycles,
        limit: limit.unwrap_or_else(|| LimitCycle::none(cycles_run)),
        total_slips: cycle_slips.iter().sum(),
        cycle_slips,
        stress_t: lat.macro_stress(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ModelParams, NoObserver, Preparation, build};
    use crate::protocol::CycleClass;

    fn lattice(seed: u64) -> Lattice {
        build(ModelParams::with_size(8), seed, Preparation::POORLY_AGED)
            .unwrap()
            .0
    }

    #[test]
    fn small_amplitude_gives_an_elastic_cycle_at_once() {
        let mut lat = lattice(5);
        let o = train(&mut lat, 1e-4, 100, &mut NoObserver).unwrap();
        assert_eq!(o.limit.class, CycleClass::Elastic);
        assert_eq!((o.limit.transient, o.limit.period, o.cycles_run), (0, 1, 1));
    }

    #[test]
    fn a_found_cycle_really_repeats() {
        for seed in 0..4 {
            let mut lat = lattice(seed);
            let o = train(&mut lat, 0.05, 2000, &mut NoObserver).unwrap();
            if !o.limit.class.is_cycle() {
                continue;
            }
            let amp = lat.strain_target(0.05).unwrap();
            let t = lat.configuration().to_vec();
            let mut slips = 0;
            for _ in 0..o.limit.period {
                slips += full_cycle(&mut lat, amp, Phase::In, &mut NoObserver)
                    .unwrap()
                    .slips();
            }
            assert_eq!(lat.configuration(), &t[..], "seed {seed}");
            assert_eq!(slips, o.limit.slips_per_period);
            assert_eq!(o.cycles_run, o.limit.transient + o.limit.period);
        }
    }

    #[test]
    fn training_is_deterministic() {
        let run = || {
            let mut lat = lattice(9);
            let o = train(&mut lat, 0.06, 500, &mut NoObserver).unwrap();
            (o, lat.configuration().to_vec())
        };
        assert_eq!(run(), run());
    }

    #[test]
    fn bad_amplitude_is_an_error() {
        let mut lat = lattice(1);
        assert!(train(&mut lat, -0.1, 10, &mut NoObserver).is_err());
        assert!(train(&mut lat, f64::NAN, 10, &mut NoObserver).is_err());
    }
}
