//! What an ensemble experiment is: the model, the preparation, the seeds, the training budget and
//! amplitudes, and what to measure at each trained state ([`Needs`]). Everything that determines
//! its result is in [`ExperimentSpec`], which the journal keys its file by.

use serde::{Deserialize, Serialize};

use crate::model::{ModelParams, Preparation};
use crate::protocol::{Phase, ReadoutKind, TState};

/// Where a read-out starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Start {
    /// The trained state T.
    T,
    /// T′: T after an in-phase half cycle.
    TPrime,
    /// T̃: T after an out-of-phase half cycle.
    TTilde,
}

impl Start {
    /// Short name.
    pub fn name(self) -> &'static str {
        match self {
            Start::T => "T",
            Start::TPrime => "T'",
            Start::TTilde => "T~",
        }
    }
}

/// One read-out protocol.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ReadoutSpec {
    /// Starting state.
    pub from: Start,
    /// Sequential or parallel.
    pub kind: ReadoutKind,
    /// Phase of the read-out cycles.
    pub phase: Phase,
}

/// What to measure at each trained state.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Needs {
    /// Read-outs, in this order in the records.
    pub readouts: Vec<ReadoutSpec>,
    /// The named states and their RPM distances.
    pub rpm: bool,
    /// Cell averages at T and T′.
    pub means: bool,
    /// Pooled histograms of σ±, x± at T and T′.
    pub histograms: bool,
    /// Pooled avalanche sizes over one cycle at T.
    pub avalanches: bool,
    /// The stress–strain loop of realization 0 (one cycle from T).
    pub loop_trace: bool,
    /// Per realization, the fractions of cells at T with x∓ below x_T = 2ε_T (Fig. 4E's gap).
    /// Left out of the serialized form when false (it did not exist before).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub weak_sites: bool,
}

impl Needs {
    /// The union of two sets of needs (read-outs deduplicated, order kept).
    pub fn union(&self, o: &Needs) -> Needs {
        let mut r = self.readouts.clone();
        for s in &o.readouts {
            if !r.contains(s) {
                r.push(*s);
            }
        }
        Needs {
            readouts: r,
            rpm: self.rpm || o.rpm,
            means: self.means || o.means,
            histograms: self.histograms || o.histograms,
            avalanches: self.avalanches || o.avalanches,
            loop_trace: self.loop_trace || o.loop_trace,
            weak_sites: self.weak_sites || o.weak_sites,
        }
    }

    /// Index of a read-out in the records.
    pub fn readout_index(&self, s: &ReadoutSpec) -> Option<usize> {
        self.readouts.iter().position(|x| x == s)
    }
}

/// Everything that determines an experiment's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExperimentSpec {
    /// Model parameters.
    pub params: ModelParams,
    /// Preparation.
    pub prep: Preparation,
    /// Master seed; realization k uses [`super::realization_seed`]`(seed, k)`.
    pub seed: u64,
    /// Realizations in the whole ensemble.
    pub realizations: usize,
    /// Training budget 𝒩_T.
    pub cycles: usize,
    /// Which state of a limit cycle is T (docs/model.md §7.2). Left out of the serialized form
    /// when it is `entry`, the only choice before the option existed, so older journals and
    /// shard files keep their meaning and their names.
    #[serde(default, skip_serializing_if = "TState::is_entry")]
    pub t_state: TState,
    /// Training amplitudes ε_T, increasing.
    pub amps: Vec<f64>,
    /// Read-out amplitudes ε_R, increasing.
    pub readout_amps: Vec<f64>,
    /// Whether every ε_T is also read out at ε_R = ε_T: the read-out grid of ε_T is
    /// `readout_amps` with ε_T inserted in order when it is not on it ([`ExperimentSpec::readout_grid`]).
    /// Left out of the serialized form when false, the only behaviour before the option existed.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub readout_at_eps_t: bool,
    /// ε₂ of multiple-memory training: when set, every ε_T of `amps` (ε₁) trains in rounds of
    /// one cycle at ε₁ and one at ε₂ ([`crate::protocol::train_alternating`]), `cycles` counts
    /// rounds, and T is the state after a round. Left out of the serialized form when unset, the
    /// only training before the option existed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alternate: Option<f64>,
    /// Measurements.
    pub needs: Needs,
}

impl ExperimentSpec {
    /// The read-out amplitudes of training amplitude `a` (an index into `amps`): `readout_amps`,
    /// with `amps[a]` inserted in order when [`ExperimentSpec::readout_at_eps_t`] is set and it is not on
    /// the grid already (to 10⁻⁹); so is ε₂ of multiple-memory training ([`ExperimentSpec::alternate`]).
    pub fn readout_grid(&self, a: usize) -> Vec<f64> {
        let mut g = self.readout_amps.clone();
        if self.readout_at_eps_t {
            for e in std::iter::once(self.amps[a]).chain(self.alternate) {
                if !g.iter().any(|&x| (x - e).abs() < 1e-9) {
                    let at = g.partition_point(|&x| x < e);
                    g.insert(at, e);
                }
            }
        }
        g
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ModelParams;

    fn cfg(at: bool) -> ExperimentSpec {
        ExperimentSpec {
            params: ModelParams::with_size(8),
            prep: Preparation::POORLY_AGED,
            seed: 1,
            realizations: 1,
            cycles: 1,
            t_state: TState::Entry,
            amps: vec![0.01, 0.015, 0.03],
            readout_amps: vec![0.01, 0.02, 0.03],
            readout_at_eps_t: at,
            alternate: None,
            needs: Needs::default(),
        }
    }

    #[test]
    fn the_grid_of_an_off_grid_amplitude_holds_it() {
        let c = cfg(true);
        assert_eq!(c.readout_grid(0), vec![0.01, 0.02, 0.03]);
        assert_eq!(c.readout_grid(1), vec![0.01, 0.015, 0.02, 0.03]);
        assert_eq!(c.readout_grid(2), vec![0.01, 0.02, 0.03]);
        assert_eq!(cfg(false).readout_grid(1), vec![0.01, 0.02, 0.03]);
        let mut two = cfg(true);
        two.alternate = Some(0.025);
        assert_eq!(two.readout_grid(1), vec![0.01, 0.015, 0.02, 0.025, 0.03]);
        two.readout_at_eps_t = false;
        assert_eq!(two.readout_grid(1), vec![0.01, 0.02, 0.03]);
    }

    #[test]
    fn the_options_leave_older_configurations_unchanged() {
        // At their old values the new fields are not written, and a configuration written
        // before they existed reads back with them.
        let c = cfg(false);
        let txt = serde_json::to_string(&c).unwrap();
        assert!(
            !txt.contains("t_state")
                && !txt.contains("readout_at_eps_t")
                && !txt.contains("alternate"),
            "{txt}"
        );
        assert_eq!(serde_json::from_str::<ExperimentSpec>(&txt).unwrap(), c);
        let mut d = cfg(true);
        d.t_state = TState::Budget;
        let txt = serde_json::to_string(&d).unwrap();
        assert!(
            txt.contains("\"t_state\":\"budget\"") && txt.contains("\"readout_at_eps_t\":true")
        );
        assert_eq!(serde_json::from_str::<ExperimentSpec>(&txt).unwrap(), d);
    }
}
