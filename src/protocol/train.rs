//! Training: cycles 0 → ε_T → 0 → −ε_T → 0 until the T-state repeats or the cycle budget is
//! spent, driven by the one cycle driver (`drive.rs`) and resumable after any tick.

use serde::{Deserialize, Serialize};

use super::ProtocolError;
use super::amplitude::check_amplitude;
use super::budget::{Meter, Status, TrainProgress};
use super::cycle::Phase;
use super::drive::{CycleDriver, LightTick, Tick};
use super::limit::{LimitCycle, LimitSearch};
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

/// A training run that can stop after any tick and resume: cycles 0 → ε_T → 0 → −ε_T → 0 from
/// T_0 (the state it starts from) until the T-state repeats or the cycle budget is spent. It is
/// [`train_fixed`] taken apart, so the explorer can slice it into frames and the CLI can stop it
/// on Ctrl-C; [`TrainingRun::run`] with an unlimited [`Meter`] is [`train_fixed`].
#[derive(Debug, Clone)]
pub struct TrainingRun {
    driver: CycleDriver,
    search: LimitSearch,
    max_cycles: usize,
}

impl TrainingRun {
    /// Starts training `lat` at amplitude `amp` (engine units) for at most `max_cycles` cycles.
    /// A lattice away from ε = 0 is first driven there (in one go); its state at ε = 0 is T_0.
    pub fn new<O: Observer>(
        lat: &mut Lattice,
        amp: i64,
        max_cycles: usize,
        obs: &mut O,
    ) -> Result<TrainingRun, ModelError> {
        if lat.strain_fixed() != 0 {
            lat.drive_to_fixed(0, obs)?;
        }
        Ok(TrainingRun {
            driver: CycleDriver::new(lat, amp, Phase::In),
            search: LimitSearch::start(lat),
            max_cycles,
        })
    }

    /// Whether training is over: a limit cycle was found or the budget is spent.
    pub fn is_done(&self) -> bool {
        self.search.found().is_some() || self.search.cycles() >= self.max_cycles
    }

    /// Cycles run so far.
    pub fn cycles(&self) -> usize {
        self.search.cycles()
    }

    /// The cycle budget 𝒩_T.
    pub fn max_cycles(&self) -> usize {
        self.max_cycles
    }

    /// The driver (quarter, ticks, …).
    pub fn driver(&self) -> &CycleDriver {
        &self.driver
    }

    /// One tick (see [`CycleDriver::tick`]); at a cycle end the T-state is recorded. Returns
    /// `None` once training is over.
    pub fn tick<O: Observer>(
        &mut self,
        lat: &mut Lattice,
        obs: &mut O,
    ) -> Result<Option<Tick>, ModelError> {
        if self.is_done() {
            return Ok(None);
        }
        let t = self.driver.tick(lat, obs)?;
        if t.ends_cycle() {
            self.search.cycle_end(lat);
        }
        Ok(Some(t))
    }

    /// One light tick (see [`CycleDriver::step`]: the same dynamics as [`TrainingRun::tick`],
    /// without Σ); at a cycle end the T-state is recorded. Returns `None` once training is over.
    #[inline]
    pub fn step<O: Observer>(
        &mut self,
        lat: &mut Lattice,
        obs: &mut O,
    ) -> Result<Option<LightTick>, ModelError> {
        if self.is_done() {
            return Ok(None);
        }
        let s = self.driver.step(lat, obs)?;
        if s.ends_cycle() {
            self.search.cycle_end(lat);
        }
        Ok(Some(s))
    }

    /// Trains until done or until `meter` runs out, reporting every finished cycle to
    /// `progress`. It takes light ticks ([`TrainingRun::step`]): nothing here reads Σ.
    pub fn run<O: Observer, P: TrainProgress + ?Sized>(
        &mut self,
        lat: &mut Lattice,
        obs: &mut O,
        meter: &mut Meter,
        progress: &mut P,
    ) -> Result<Status, ModelError> {
        while !self.is_done() {
            if !meter.allow() {
                return Ok(Status::Paused);
            }
            if self.step(lat, obs)?.is_some_and(LightTick::ends_cycle) {
                progress.cycles(self.cycles(), self.max_cycles);
            }
        }
        Ok(Status::Done)
    }

    /// What training found so far (`lat` is the lattice trained, at its current T-state).
    pub fn outcome(&self, lat: &Lattice) -> TrainOutcome {
        outcome_of(&self.search, self.driver.amplitude(), self.max_cycles, lat)
    }
}

/// The outcome of a training at amplitude `amp` (engine units) whose search is `search`.
pub(super) fn outcome_of(
    search: &LimitSearch,
    amp: i64,
    max_cycles: usize,
    lat: &Lattice,
) -> TrainOutcome {
    let cycle_slips = search.cycle_slips().to_vec();
    let cycles_run = search.cycles();
    TrainOutcome {
        amp: lat.scale().strain_of(amp),
        cycles_run,
        max_cycles,
        limit: search
            .found()
            .unwrap_or_else(|| LimitCycle::none(cycles_run)),
        total_slips: cycle_slips.iter().sum(),
        cycle_slips,
        stress_t: lat.macro_stress(),
    }
}

/// Trains `lat` at amplitude `amp` (a strain, checked by [`check_amplitude`]) for at most
/// `max_cycles` cycles. The lattice must be at ε = 0 (its current state is T_0). On return it sits
/// at the last T-state, which is on the limit cycle when one was found.
pub fn train<O: Observer>(
    lat: &mut Lattice,
    amp: f64,
    max_cycles: usize,
    obs: &mut O,
) -> Result<TrainOutcome, ProtocolError> {
    check_amplitude("amplitude", amp, lat.scale())?;
    let a = lat.scale().strain_to_fixed(amp);
    let mut o = train_fixed(lat, a, max_cycles, obs)?;
    o.amp = amp;
    Ok(o)
}

/// [`train`] with the amplitude in engine units, run to the end. The same training as
/// [`TrainingRun::run`] with an unlimited meter, driven a whole leg at a time by the engine's own
/// loop ([`Lattice::drive_to_fixed`], which makes the same engine calls as the cycle driver's
/// ticks and runs the same loop detectors) rather than one tick at a time: the headless path of
/// ensembles, figures and `qmep train`, where nothing stops a run between ticks.
pub fn train_fixed<O: Observer>(
    lat: &mut Lattice,
    amp: i64,
    max_cycles: usize,
    obs: &mut O,
) -> Result<TrainOutcome, ModelError> {
    train_legs(lat, amp, max_cycles, obs, |_| {})
}

/// [`train_fixed`], calling `at_minus` with the lattice at every −ε_T turning point (the end of
/// quarter 2 of each cycle, where [`TrainingRun::step`] reports `LightTick::LegEnd { quarter: 2 }`).
pub(crate) fn train_legs<O: Observer>(
    lat: &mut Lattice,
    amp: i64,
    max_cycles: usize,
    obs: &mut O,
    mut at_minus: impl FnMut(&Lattice),
) -> Result<TrainOutcome, ModelError> {
    if lat.strain_fixed() != 0 {
        lat.drive_to_fixed(0, obs)?;
    }
    let mut search = LimitSearch::start(lat);
    while search.found().is_none() && search.cycles() < max_cycles {
        lat.drive_to_fixed(amp, obs)?;
        lat.drive_to_fixed(0, obs)?;
        lat.drive_to_fixed(-amp, obs)?;
        at_minus(lat);
        lat.drive_to_fixed(0, obs)?;
        search.cycle_end(lat);
    }
    Ok(outcome_of(&search, amp, max_cycles, lat))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ModelParams, NoObserver, Preparation, build};
    use crate::protocol::{Budget, CycleClass, full_cycle};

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

    #[test]
    fn training_sliced_into_frames_equals_one_run() {
        for (seed, eps) in [(2, 0.04), (6, 0.06), (8, 0.09)] {
            let mut a = lattice(seed);
            let mut b = a.clone();
            let amp = a.strain_target(eps).unwrap();
            let whole = train_fixed(&mut a, amp, 300, &mut NoObserver).unwrap();
            let mut t = TrainingRun::new(&mut b, amp, 300, &mut NoObserver).unwrap();
            let mut seen = Vec::new();
            let mut slices = 0;
            loop {
                slices += 1;
                let mut m = Meter::new(Budget::Ticks(7));
                let mut report = |c: usize, n: usize| seen.push((c, n));
                if t.run(&mut b, &mut NoObserver, &mut m, &mut report).unwrap() == Status::Done {
                    break;
                }
            }
            assert!(slices > 1);
            assert_eq!(t.outcome(&b), whole, "seed {seed}");
            assert_eq!(a.configuration(), b.configuration());
            let want: Vec<(usize, usize)> = (1..=whole.cycles_run).map(|c| (c, 300)).collect();
            assert_eq!(seen, want, "progress after every cycle");
        }
    }
}
