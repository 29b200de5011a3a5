//! Read-outs of a trained state (paper, Figs. 2, 5 and the SI): one cycle
//! 0 → ε·ε_R → 0 → −ε·ε_R → 0 per read-out amplitude, with phase ε = ±1, and the distances of the
//! mid-cycle state M and the final state R to the reference state (T, T′ or T̃: whichever state
//! the read-out starts from).
//!
//! * sequential: one sample, cycles at increasing ε_R one after the other, each compared with the
//!   reference;
//! * parallel: an independent replica of the reference per ε_R.

use serde::{Deserialize, Serialize};

use super::budget::{Meter, Status};
use super::cycle::Phase;
use super::drive::{CycleDriver, LightTick};
use crate::model::{Lattice, ModelError, NoObserver, distance};

/// Sequential or parallel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ReadoutKind {
    /// Cycles of increasing amplitude on one sample.
    Sequential,
    /// One cycle per amplitude on a fresh replica.
    Parallel,
}

/// One read-out cycle.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ReadoutPoint {
    /// Read-out amplitude ε_R.
    pub amp: f64,
    /// d_st = d(reference, R), R the state after the full cycle.
    pub d_st: f64,
    /// d_m = d(reference, M), M the state after the first half cycle.
    pub d_m: f64,
    /// Slips during the read-out cycle.
    pub slips: u64,
}

/// One read-out cycle 0 → ε·ε_R → 0 → −ε·ε_R → 0 of a replica, resumable after any tick
/// (through the one cycle driver, [`CycleDriver`]): the explorer draws a read-out point by point
/// without a frame ever waiting for a whole replica cycle.
#[derive(Debug, Clone)]
pub struct ReadoutCycle {
    lat: Lattice,
    driver: CycleDriver,
    d_m: f64,
    slips0: u64,
}

impl ReadoutCycle {
    /// A read-out cycle of `replica` (at ε = 0) at amplitude `amp` (engine units, ≥ 0).
    pub fn new(replica: Lattice, amp: i64, phase: Phase) -> ReadoutCycle {
        let driver = CycleDriver::new(&replica, amp, phase);
        ReadoutCycle {
            slips0: replica.slips(),
            lat: replica,
            driver,
            d_m: 0.0,
        }
    }

    /// Drives the cycle on within `meter`; returns the point once the cycle is complete, with
    /// the distances to `reference`.
    pub fn run(
        &mut self,
        reference: &[i32],
        meter: &mut Meter,
    ) -> Result<Option<ReadoutPoint>, ModelError> {
        let d_m = &mut self.d_m;
        let status =
            self.driver
                .run_steps_until(&mut self.lat, &mut NoObserver, meter, |_, lat, s| {
                    match s {
                        LightTick::LegEnd { quarter: 1 } => {
                            *d_m = distance(reference, lat.configuration())
                        }
                        LightTick::LegEnd { quarter: 3 } => return true,
                        _ => {}
                    }
                    false
                })?;
        Ok((status == Status::Done).then(|| ReadoutPoint {
            amp: self.lat.scale().strain_of(self.driver.amplitude()),
            d_st: distance(reference, self.lat.configuration()),
            d_m: self.d_m,
            slips: self.lat.slips() - self.slips0,
        }))
    }

    /// Ticks done on the replica.
    pub fn ticks(&self) -> u64 {
        self.driver.ticks()
    }

    /// The replica, as far as it was driven.
    pub fn into_lattice(self) -> Lattice {
        self.lat
    }
}

fn one_cycle(
    lat: Lattice,
    reference: &[i32],
    amp: i64,
    phase: Phase,
) -> Result<(ReadoutPoint, Lattice), ModelError> {
    let mut c = ReadoutCycle::new(lat, amp, phase);
    let p = c
        .run(reference, &mut Meter::unlimited())?
        .expect("an unlimited run completes");
    Ok((p, c.into_lattice()))
}

/// Parallel read-out of the current state of `lat` (at ε = 0) at each amplitude (engine units,
/// ≥ 0). `lat` is left untouched.
pub fn parallel_readout(
    lat: &Lattice,
    amps: &[i64],
    phase: Phase,
) -> Result<Vec<ReadoutPoint>, ModelError> {
    let reference = lat.configuration().to_vec();
    amps.iter()
        .map(|&a| one_cycle(lat.clone(), &reference, a, phase).map(|(p, _)| p))
        .collect()
}

/// Sequential read-out: the amplitudes are applied in the order given (normally increasing) to
/// one replica of `lat`. `lat` is left untouched.
pub fn sequential_readout(
    lat: &Lattice,
    amps: &[i64],
    phase: Phase,
) -> Result<Vec<ReadoutPoint>, ModelError> {
    let reference = lat.configuration().to_vec();
    let mut r = lat.clone();
    let mut out = Vec::with_capacity(amps.len());
    for &a in amps {
        let (p, next) = one_cycle(r, &reference, a, phase)?;
        out.push(p);
        r = next;
    }
    Ok(out)
}

/// Either read-out.
pub fn readout(
    lat: &Lattice,
    amps: &[i64],
    phase: Phase,
    kind: ReadoutKind,
) -> Result<Vec<ReadoutPoint>, ModelError> {
    match kind {
        ReadoutKind::Sequential => sequential_readout(lat, amps, phase),
        ReadoutKind::Parallel => parallel_readout(lat, amps, phase),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ModelParams, Preparation, build};
    use crate::protocol::train;

    fn trained(seed: u64, amp: f64) -> Lattice {
        let (mut lat, _) =
            build(ModelParams::with_size(8), seed, Preparation::POORLY_AGED).unwrap();
        train(&mut lat, amp, 1000, &mut NoObserver).unwrap();
        lat
    }

    #[test]
    fn first_points_of_both_kinds_agree() {
        let lat = trained(3, 0.03);
        let amps: Vec<i64> = [0.01, 0.02, 0.04]
            .iter()
            .map(|&e| lat.strain_target(e).unwrap())
            .collect();
        let p = parallel_readout(&lat, &amps, Phase::In).unwrap();
        let s = sequential_readout(&lat, &amps, Phase::In).unwrap();
        assert_eq!(p[0], s[0]);
        assert_eq!(p.len(), 3);
        // Amplitudes go through the engine's strain unit, λ·2⁻²¹ (5·10⁻⁸ at λ = 0.1).
        assert!((p[2].amp - 0.04).abs() < 1e-7);
    }

    #[test]
    fn reading_at_the_training_amplitude_of_a_period_one_cycle_gives_zero() {
        let mut n = 0;
        for seed in 0..6 {
            let (mut lat, _) =
                build(ModelParams::with_size(8), seed, Preparation::POORLY_AGED).unwrap();
            let o = train(&mut lat, 0.035, 1000, &mut NoObserver).unwrap();
            if o.limit.period != 1 {
                continue;
            }
            let a = lat.strain_target(0.035).unwrap();
            let p = parallel_readout(&lat, &[a], Phase::In).unwrap();
            assert_eq!(p[0].d_st, 0.0, "seed {seed}");
            n += 1;
        }
        assert!(n > 0);
    }

    #[test]
    fn tiny_readout_is_elastic() {
        let lat = trained(1, 0.03);
        let a = lat.strain_target(1e-5).unwrap();
        let p = parallel_readout(&lat, &[a], Phase::Out).unwrap();
        assert_eq!((p[0].d_st, p[0].d_m, p[0].slips), (0.0, 0.0, 0));
    }
}
