//! What an ensemble experiment produces: a [`Record`] per realization (its class, transient and
//! period, read-out curves and state averages at every training amplitude), integer counts pooled
//! per amplitude ([`Pool`]), and the whole [`Outcome`].

use serde::{Deserialize, Serialize};

use super::spec::ExperimentSpec;
use crate::observe::{AvalancheSizes, BranchMeans, LoopTrace, StateHistograms, WeakSites};
use crate::protocol::{CycleClass, ReadoutPoint, RpmDistances};

/// The result of one realization at one amplitude.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AmpRecord {
    /// Limit-cycle class.
    pub class: CycleClass,
    /// Transient (cycles).
    pub transient: usize,
    /// Period (0 if none).
    pub period: usize,
    /// Slips per cycle on the limit cycle.
    pub slips_per_cycle: f64,
    /// Cycles run.
    pub cycles_run: usize,
    /// Read-out curves, in the order of `Needs::readouts`.
    pub readouts: Vec<Vec<ReadoutPoint>>,
    /// RPM distances.
    pub rpm: Option<RpmDistances>,
    /// Averages at T.
    pub means_t: Option<BranchMeans>,
    /// Averages at T′.
    pub means_tp: Option<BranchMeans>,
    /// Fractions of weak sites at T, below x_T = 2ε_T (left out when not measured).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weak_t: Option<WeakSites>,
}

/// One realization.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// Realization index.
    pub index: usize,
    /// Its landscape seed.
    pub seed: u64,
    /// σ_ini of the prepared glass.
    pub sigma_ini: f64,
    /// Per training amplitude.
    pub amps: Vec<AmpRecord>,
    /// Stress–strain loops (one per amplitude; realization 0 only, when asked).
    pub loops: Option<Vec<LoopTrace>>,
}

/// Pooled integer counts per amplitude.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Pool {
    /// Histograms at T.
    pub hist_t: Option<StateHistograms>,
    /// Histograms at T′.
    pub hist_tp: Option<StateHistograms>,
    /// Avalanche sizes over one cycle at T.
    pub avalanches: Option<AvalancheSizes>,
    /// Histograms of the prepared, untrained glass (with `histograms`). They do not depend on
    /// ε_T, so only the first amplitude's pool holds them. Left out when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hist_ini: Option<StateHistograms>,
}

impl Pool {
    /// Adds another realization's (or shard's) counts.
    pub(super) fn merge(&mut self, o: &Pool) {
        fn m<T: Clone>(a: &mut Option<T>, b: &Option<T>, f: impl Fn(&mut T, &T)) {
            match (a.as_mut(), b) {
                (Some(x), Some(y)) => f(x, y),
                (None, Some(y)) => *a = Some(y.clone()),
                _ => {}
            }
        }
        m(&mut self.hist_t, &o.hist_t, |x, y| x.merge(y));
        m(&mut self.hist_tp, &o.hist_tp, |x, y| x.merge(y));
        m(&mut self.avalanches, &o.avalanches, |x, y| x.merge(y));
        m(&mut self.hist_ini, &o.hist_ini, |x, y| x.merge(y));
    }
}

/// The result of an experiment or of one shard of it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// The experiment.
    pub config: ExperimentSpec,
    /// Records, in realization order.
    pub records: Vec<Record>,
    /// Pooled counts per amplitude.
    pub pools: Vec<Pool>,
    /// Wall time in seconds (summed over shards; not part of the comparison in tests).
    pub seconds: f64,
}

impl Outcome {
    /// Whether every realization is present.
    pub fn is_complete(&self) -> bool {
        self.records.len() == self.config.realizations
            && self.records.iter().enumerate().all(|(k, r)| r.index == k)
    }
}
