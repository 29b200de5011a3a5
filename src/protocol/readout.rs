//! Read-outs of a trained state (paper, Figs. 2, 5 and the SI): one cycle
//! 0 → ε·ε_R → 0 → −ε·ε_R → 0 per read-out amplitude, with phase ε = ±1, and the distances of the
//! mid-cycle state M and the final state R to the reference state (T, T′ or T̃: whichever state
//! the read-out starts from).
//!
//! * sequential: one sample, cycles at increasing ε_R one after the other, each compared with the
//!   reference;
//! * parallel: an independent replica of the reference per ε_R.

use serde::{Deserialize, Serialize};

use super::cycle::{Phase, half_cycle};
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

fn one_cycle(
    lat: &mut Lattice,
    reference: &[i32],
    amp: i64,
    phase: Phase,
) -> Result<ReadoutPoint, ModelError> {
    let o = &mut NoObserver;
    let [a, b] = half_cycle(lat, amp, phase, o)?;
    let d_m = distance(reference, lat.configuration());
    let [c, d] = half_cycle(lat, amp, phase.flip(), o)?;
    Ok(ReadoutPoint {
        amp: lat.scale().strain_of(amp),
        d_st: distance(reference, lat.configuration()),
        d_m,
        slips: a.slips + b.slips + c.slips + d.slips,
    })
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
        .map(|&a| one_cycle(&mut lat.clone(), &reference, a, phase))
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
    amps.iter()
        .map(|&a| one_cycle(&mut r, &reference, a, phase))
        .collect()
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
