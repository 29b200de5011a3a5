//! One sample prepared, trained and summarized: what `qmep train` prints and the Python
//! package's `qmep.train` returns, from the same function.

use std::time::Instant;

use serde::Serialize;

use super::ProtocolError;
use super::train::train;
use crate::model::{ModelParams, NoObserver, Physics, PrepReport, Preparation, prepare};

/// The summary of one trained sample (the document of `qmep train --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrainSummary {
    /// Lattice side.
    pub size: usize,
    /// Seed.
    pub seed: u64,
    /// Preparation as given.
    pub prep: String,
    /// What preparation produced.
    pub preparation: PrepReport,
    /// Training amplitude.
    pub amp: f64,
    /// Cycle budget.
    pub max_cycles: usize,
    /// Cycles run.
    pub cycles_run: usize,
    /// Class name: elastic, plastic1, multi, none.
    pub class: &'static str,
    /// Transient (cycles before the limit cycle).
    pub transient: usize,
    /// Period (0 when none).
    pub period: usize,
    /// Slips per cycle on the limit cycle.
    pub slips_per_cycle: f64,
    /// Slips over one period.
    pub slips_per_period: u64,
    /// Slips during training.
    pub total_slips: u64,
    /// Σ at the final T-state.
    pub stress_t: f64,
    /// Configuration hash of the final T-state, 16 hex digits (the explorer shows the same
    /// state after `t` on the same sample).
    pub hash: String,
    /// Wall time of the training, seconds.
    pub seconds: f64,
}

/// Prepares sample `seed` of the model `params` with `prep`, trains it at amplitude `amp` for
/// at most `max_cycles` cycles and summarizes it; `prep_label` is the preparation as its user
/// wrote it (it is reported, not parsed). The amplitude is checked; the parameters and the
/// preparation are validated by [`Physics::new`] and [`prepare`](fn@prepare).
pub fn train_sample(
    params: ModelParams,
    seed: u64,
    prep: Preparation,
    prep_label: String,
    amp: f64,
    max_cycles: usize,
) -> Result<TrainSummary, ProtocolError> {
    let phys = Physics::new(params)?;
    let (mut lat, rep) = prepare(&phys, seed, prep)?;
    let t0 = Instant::now();
    let o = train(&mut lat, amp, max_cycles, &mut NoObserver)?;
    Ok(TrainSummary {
        size: params.size,
        seed,
        prep: prep_label,
        preparation: rep,
        amp,
        max_cycles,
        cycles_run: o.cycles_run,
        class: o.limit.class.name(),
        transient: o.limit.transient,
        period: o.limit.period,
        slips_per_cycle: o.limit.slips_per_cycle,
        slips_per_period: o.limit.slips_per_period,
        total_slips: o.total_slips,
        stress_t: o.stress_t,
        hash: format!("{:016x}", lat.hash()),
        seconds: t0.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_summary_is_the_training_of_the_prepared_sample() {
        let p = ModelParams::with_size(8);
        let prep = Preparation::POORLY_AGED;
        let s = train_sample(p, 3, prep, "x".into(), 0.04, 500).unwrap();
        let (mut lat, rep) = crate::model::build(p, 3, prep).unwrap();
        let o = train(&mut lat, 0.04, 500, &mut NoObserver).unwrap();
        assert_eq!(s.preparation, rep);
        assert_eq!((s.cycles_run, s.total_slips), (o.cycles_run, o.total_slips));
        assert_eq!(s.hash, format!("{:016x}", lat.hash()));
        assert_eq!((s.prep.as_str(), s.max_cycles), ("x", 500));
        assert!(train_sample(p, 3, prep, "x".into(), 0.0, 500).is_err());
    }
}
