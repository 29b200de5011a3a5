//! Oscillatory driving at amplitude ε: quarter, half and full cycles with a phase.
//!
//! A cycle of phase ±1 is 0 → ±ε → 0 → ∓ε → 0 (paper, Fig. 5: in-phase is +1, out-of-phase −1).
//! Each monotonic leg is reported separately, so callers see what happened between the
//! stroboscopic and the turning points. Amplitudes are taken in engine units (see
//! [`crate::model::Lattice::strain_target`]) so that long loops convert them once.

use serde::{Deserialize, Serialize};

use crate::model::{DriveStats, Lattice, ModelError, Observer};

/// The sense of the first quarter of a cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Phase {
    /// 0 → +ε first (the sense of training): ε = +1 in the paper.
    #[default]
    In,
    /// 0 → −ε first: ε = −1 in the paper.
    Out,
}

impl Phase {
    /// +1 for in-phase, −1 for out-of-phase.
    pub fn sign(self) -> i64 {
        match self {
            Phase::In => 1,
            Phase::Out => -1,
        }
    }

    /// The other phase.
    pub fn flip(self) -> Phase {
        match self {
            Phase::In => Phase::Out,
            Phase::Out => Phase::In,
        }
    }

    /// Parses "in" or "out".
    pub fn parse(s: &str) -> Option<Phase> {
        match s {
            "in" | "+" | "+1" => Some(Phase::In),
            "out" | "-" | "-1" => Some(Phase::Out),
            _ => None,
        }
    }
}

/// What one monotonic leg of driving did.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct LegStats {
    /// Strain at the start of the leg.
    pub from: f64,
    /// Strain at its end.
    pub to: f64,
    /// Avalanches on the leg.
    pub avalanches: u64,
    /// Slips on the leg.
    pub slips: u64,
    /// The largest avalanche (slips).
    pub largest: u64,
    /// Macroscopic stress at the end of the leg.
    pub stress_end: f64,
}

impl LegStats {
    fn from_drive(lat: &Lattice, from: f64, d: DriveStats) -> Self {
        LegStats {
            from,
            to: lat.strain(),
            avalanches: d.avalanches,
            slips: d.slips,
            largest: d.largest,
            stress_end: lat.macro_stress(),
        }
    }
}

/// One leg: drive monotonically to `target` (engine units).
pub(super) fn leg<O: Observer>(
    lat: &mut Lattice,
    target: i64,
    obs: &mut O,
) -> Result<LegStats, ModelError> {
    let from = lat.strain();
    let d = lat.drive_to_fixed(target, obs)?;
    Ok(LegStats::from_drive(lat, from, d))
}

/// A quarter cycle from the current strain to phase·amp (engine units, amp ≥ 0).
pub fn quarter_cycle<O: Observer>(
    lat: &mut Lattice,
    amp: i64,
    phase: Phase,
    obs: &mut O,
) -> Result<LegStats, ModelError> {
    leg(lat, phase.sign() * amp, obs)
}

/// A half cycle 0 → phase·amp → 0: two legs.
pub fn half_cycle<O: Observer>(
    lat: &mut Lattice,
    amp: i64,
    phase: Phase,
    obs: &mut O,
) -> Result<[LegStats; 2], ModelError> {
    let a = quarter_cycle(lat, amp, phase, obs)?;
    let b = leg(lat, 0, obs)?;
    Ok([a, b])
}

/// Totals of a full cycle, with its four legs (0 → ±ε, ±ε → 0, 0 → ∓ε, ∓ε → 0).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct CycleStats {
    /// The four quarter legs in order.
    pub legs: [LegStats; 4],
}

impl CycleStats {
    /// Slips over the whole cycle.
    pub fn slips(&self) -> u64 {
        self.legs.iter().map(|l| l.slips).sum()
    }

    /// Avalanches over the whole cycle.
    pub fn avalanches(&self) -> u64 {
        self.legs.iter().map(|l| l.avalanches).sum()
    }

    /// The largest avalanche of the cycle.
    pub fn largest(&self) -> u64 {
        self.legs.iter().map(|l| l.largest).max().unwrap_or(0)
    }
}

/// A full cycle 0 → phase·amp → 0 → −phase·amp → 0 (engine units). Starts from any strain; the
/// first leg goes from there to phase·amp.
pub fn full_cycle<O: Observer>(
    lat: &mut Lattice,
    amp: i64,
    phase: Phase,
    obs: &mut O,
) -> Result<CycleStats, ModelError> {
    let [a, b] = half_cycle(lat, amp, phase, obs)?;
    let [c, d] = half_cycle(lat, amp, phase.flip(), obs)?;
    Ok(CycleStats { legs: [a, b, c, d] })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ModelParams, NoObserver, Preparation, Recorder, build};

    fn lattice(seed: u64) -> Lattice {
        build(ModelParams::with_size(8), seed, Preparation::POORLY_AGED)
            .unwrap()
            .0
    }

    #[test]
    fn cycle_visits_the_turning_points_and_ends_at_zero() {
        let mut lat = lattice(1);
        let amp = lat.strain_target(0.05).unwrap();
        let c = full_cycle(&mut lat, amp, Phase::In, &mut NoObserver).unwrap();
        assert_eq!(lat.strain_fixed(), 0);
        let ends: Vec<f64> = c.legs.iter().map(|l| l.to).collect();
        assert!((ends[0] - 0.05).abs() < 1e-9 && ends[1] == 0.0);
        assert!((ends[2] + 0.05).abs() < 1e-9 && ends[3] == 0.0);
        assert!(c.slips() > 0, "a 0.05 cycle of a fresh glass is plastic");
        assert!(lat.is_stable());
    }

    #[test]
    fn out_of_phase_goes_negative_first() {
        let mut lat = lattice(2);
        let amp = lat.strain_target(0.03).unwrap();
        let c = full_cycle(&mut lat, amp, Phase::Out, &mut NoObserver).unwrap();
        assert!(c.legs[0].to < 0.0 && c.legs[2].to > 0.0);
    }

    #[test]
    fn leg_slip_counts_match_a_recorder() {
        let mut lat = lattice(3);
        let amp = lat.strain_target(0.06).unwrap();
        let mut rec = Recorder::default();
        let c = full_cycle(&mut lat, amp, Phase::In, &mut rec).unwrap();
        assert_eq!(c.slips(), rec.slips.len() as u64);
        assert_eq!(c.avalanches(), rec.avalanches.len() as u64);
    }

    #[test]
    fn tiny_cycle_is_elastic() {
        let mut lat = lattice(4);
        let amp = lat.strain_target(1e-5).unwrap();
        let before = lat.configuration().to_vec();
        let c = full_cycle(&mut lat, amp, Phase::In, &mut NoObserver).unwrap();
        assert_eq!(c.slips(), 0);
        assert_eq!(lat.configuration(), &before[..]);
    }

    #[test]
    fn phase_parses() {
        assert_eq!(Phase::parse("in"), Some(Phase::In));
        assert_eq!(Phase::parse("out"), Some(Phase::Out));
        assert_eq!(Phase::parse("x"), None);
        assert_eq!(Phase::In.flip(), Phase::Out);
    }
}
