//! Limit-cycle detection at the stroboscopic point T.
//!
//! The T-state of every cycle is recorded: its 64-bit configuration hash goes into an index
//! (hash → cycle numbers), and the configuration itself into a compact [`StateHistory`]. A hash
//! hit is confirmed by a full comparison with the stored configuration, so a hash collision can
//! never fake a limit cycle. Because the dynamics is a deterministic function of ℓ, the first
//! exact repeat T_n = T_m (m < n) proves a limit cycle with transient m and period n − m
//! (docs/model.md §8.1). Every earlier T-state is kept, not only the last few, so long periods
//! are found.

use std::collections::HashMap;

use serde::{Deserialize, Serialize};

use crate::model::Lattice;

/// Every stored configuration, compactly: a full keyframe every [`StateHistory::KEYFRAME`]
/// states and, in between, the cells that changed since the previous state. Near a limit cycle
/// few cells change per cycle, so memory stays far below one full copy per cycle.
#[derive(Debug, Clone, Default)]
pub struct StateHistory {
    cells: usize,
    keyframes: Vec<Vec<i32>>,
    /// For state k: the (cell, ℓ) changes from state k − 1 (empty at keyframes).
    diffs: Vec<Vec<(u32, i32)>>,
    last: Vec<i32>,
}

impl StateHistory {
    /// A full copy is kept every this many states.
    pub const KEYFRAME: usize = 64;

    /// An empty history for configurations of `cells` cells.
    pub fn new(cells: usize) -> Self {
        StateHistory {
            cells,
            ..Default::default()
        }
    }

    /// Number of stored states.
    pub fn len(&self) -> usize {
        self.diffs.len()
    }

    /// Whether nothing is stored.
    pub fn is_empty(&self) -> bool {
        self.diffs.is_empty()
    }

    /// Appends a configuration; returns its index.
    pub fn push(&mut self, ell: &[i32]) -> usize {
        assert_eq!(ell.len(), self.cells, "configuration has the wrong size");
        let k = self.diffs.len();
        if k.is_multiple_of(Self::KEYFRAME) {
            self.keyframes.push(ell.to_vec());
            self.diffs.push(Vec::new());
        } else {
            let d: Vec<(u32, i32)> = ell
                .iter()
                .zip(&self.last)
                .enumerate()
                .filter(|(_, (a, b))| a != b)
                .map(|(i, (&a, _))| (i as u32, a))
                .collect();
            self.diffs.push(d);
        }
        self.last.clear();
        self.last.extend_from_slice(ell);
        k
    }

    /// Rebuilds state k.
    pub fn get(&self, k: usize) -> Vec<i32> {
        assert!(k < self.len(), "state {k} not stored");
        let key = k / Self::KEYFRAME;
        let mut s = self.keyframes[key].clone();
        for d in &self.diffs[key * Self::KEYFRAME + 1..=k] {
            for &(i, l) in d {
                s[i as usize] = l;
            }
        }
        s
    }

    /// Whether state k equals `ell`, without building a copy when the keyframe already differs
    /// in cells that never change afterwards.
    pub fn equals(&self, k: usize, ell: &[i32]) -> bool {
        self.get(k) == ell
    }

    /// Approximate memory held, in bytes.
    pub fn bytes(&self) -> usize {
        self.keyframes.len() * self.cells * 4
            + self.diffs.iter().map(|d| d.len() * 8 + 24).sum::<usize>()
    }
}

/// The kind of cyclic response found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CycleClass {
    /// Period 1 and no slip at all during the cycle.
    Elastic,
    /// Period 1 with plastic activity (the same slips back and forth every cycle).
    Plastic1,
    /// Period p > 1 (multiperiodic).
    Multi(usize),
    /// No repeat of the T-state within the cycles run.
    None,
}

impl CycleClass {
    /// Whether a limit cycle was found.
    pub fn is_cycle(self) -> bool {
        !matches!(self, CycleClass::None)
    }

    /// A short name: "elastic", "plastic1", "multi" or "none".
    pub fn name(self) -> &'static str {
        match self {
            CycleClass::Elastic => "elastic",
            CycleClass::Plastic1 => "plastic1",
            CycleClass::Multi(_) => "multi",
            CycleClass::None => "none",
        }
    }
}

/// The limit cycle of a training run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LimitCycle {
    /// Cycles before the first T-state on the limit cycle (the index m of T_m = T_{m+p}); when
    /// no cycle was found, the number of cycles run.
    pub transient: usize,
    /// The period p in cycles (0 when no cycle was found).
    pub period: usize,
    /// Slips over one period of the limit cycle, divided by the period (0 when none).
    pub slips_per_cycle: f64,
    /// Slips over one full period.
    pub slips_per_period: u64,
    /// The class.
    pub class: CycleClass,
}

impl LimitCycle {
    /// The outcome "no limit cycle within `cycles` cycles".
    pub fn none(cycles: usize) -> Self {
        LimitCycle {
            transient: cycles,
            period: 0,
            slips_per_cycle: 0.0,
            slips_per_period: 0,
            class: CycleClass::None,
        }
    }

    /// Classifies a repeat with transient m, period p and the slips of the p cycles.
    pub fn found(transient: usize, period: usize, slips_per_period: u64) -> Self {
        let class = match (period, slips_per_period) {
            (1, 0) => CycleClass::Elastic,
            (1, _) => CycleClass::Plastic1,
            (p, _) => CycleClass::Multi(p),
        };
        LimitCycle {
            transient,
            period,
            slips_per_cycle: slips_per_period as f64 / period as f64,
            slips_per_period,
            class,
        }
    }
}

/// Records T-states and reports the first exact repeat.
#[derive(Debug, Clone)]
pub struct CycleDetector {
    index: HashMap<u64, Vec<u32>>,
    history: StateHistory,
    /// Slips of cycle k (the cycle from T_k to T_{k+1}).
    slips: Vec<u64>,
    collisions: u64,
}

impl CycleDetector {
    /// A detector for configurations of `cells` cells.
    pub fn new(cells: usize) -> Self {
        CycleDetector {
            index: HashMap::new(),
            history: StateHistory::new(cells),
            slips: Vec::new(),
            collisions: 0,
        }
    }

    /// Records T_k (k = number of states recorded so far) with its hash. Before the next state,
    /// call [`CycleDetector::cycle_done`] with the slips of the cycle in between. Returns the
    /// limit cycle if T_k repeats an earlier state.
    pub fn record(&mut self, ell: &[i32], hash: u64) -> Option<LimitCycle> {
        let k = self.history.len();
        assert_eq!(
            self.slips.len(),
            k,
            "cycle_done was not called between states"
        );
        let mut hit = None;
        if let Some(earlier) = self.index.get(&hash) {
            for &m in earlier {
                if self.history.equals(m as usize, ell) {
                    hit = Some(m as usize);
                    break;
                }
                self.collisions += 1;
            }
        }
        if let Some(m) = hit {
            let period = k - m;
            let slips: u64 = self.slips[m..k].iter().sum();
            return Some(LimitCycle::found(m, period, slips));
        }
        self.history.push(ell);
        self.index.entry(hash).or_default().push(k as u32);
        None
    }

    /// Reports the slips of the cycle that followed the last recorded state.
    pub fn cycle_done(&mut self, slips: u64) {
        self.slips.push(slips);
    }

    /// States recorded.
    pub fn states(&self) -> usize {
        self.history.len()
    }

    /// Hash hits that the full comparison rejected.
    pub fn collisions(&self) -> u64 {
        self.collisions
    }

    /// The stored history (T_0, T_1, ...).
    pub fn history(&self) -> &StateHistory {
        &self.history
    }

    /// Slips of every cycle reported, in order (cycle k leads from T_k to T_{k+1}).
    pub fn cycle_slips(&self) -> &[u64] {
        &self.slips
    }
}

/// The search for a limit cycle over the stroboscopic states of one training epoch (one
/// amplitude and phase): T_0, then the state at the end of every cycle, until one repeats. It
/// reads the lattice at cycle ends only; the driving is the caller's ([`super::CycleDriver`]).
#[derive(Debug, Clone)]
pub struct LimitSearch {
    detector: CycleDetector,
    /// `lat.slips()` at the last recorded T-state.
    slips_at_t: u64,
    found: Option<LimitCycle>,
}

impl LimitSearch {
    /// A search with T_0 = the current state of `lat` (at a cycle boundary, ε = 0).
    pub fn start(lat: &Lattice) -> LimitSearch {
        let mut s = LimitSearch::pending(lat.cells());
        s.record(lat);
        s
    }

    /// A search whose T_0 is the state at the next cycle end (an epoch that began mid-cycle).
    pub fn pending(cells: usize) -> LimitSearch {
        LimitSearch {
            detector: CycleDetector::new(cells),
            slips_at_t: 0,
            found: None,
        }
    }

    fn record(&mut self, lat: &Lattice) -> Option<LimitCycle> {
        self.slips_at_t = lat.slips();
        self.found = self.detector.record(lat.configuration(), lat.hash());
        self.found
    }

    /// A cycle ended at the current state of `lat`: records it as the next T-state. Returns the
    /// limit cycle when it repeats an earlier one. Once a limit cycle is found the search is over
    /// (the state is periodic) and further cycle ends are not recorded.
    pub fn cycle_end(&mut self, lat: &Lattice) -> Option<LimitCycle> {
        if self.found.is_some() {
            return self.found;
        }
        if self.detector.states() > 0 {
            self.detector.cycle_done(lat.slips() - self.slips_at_t);
        }
        self.record(lat)
    }

    /// Cycles since T_0 (0 while T_0 is pending).
    pub fn cycles(&self) -> usize {
        self.detector.states().saturating_sub(1) + usize::from(self.found.is_some())
    }

    /// The limit cycle, once found.
    pub fn found(&self) -> Option<LimitCycle> {
        self.found
    }

    /// Slips of every cycle since T_0.
    pub fn cycle_slips(&self) -> &[u64] {
        self.detector.cycle_slips()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn history_round_trips_across_keyframes() {
        let mut h = StateHistory::new(5);
        let mut states = Vec::new();
        for k in 0..200i32 {
            let s: Vec<i32> = (0..5).map(|i| (k / (i + 1)) % 3 - 1).collect();
            h.push(&s);
            states.push(s);
        }
        for (k, s) in states.iter().enumerate() {
            assert_eq!(&h.get(k), s, "state {k}");
        }
    }

    #[test]
    fn detects_transient_and_period() {
        // T_0, T_1, then a 3-cycle A B C A ...
        let seq: [[i32; 2]; 6] = [[0, 0], [1, 0], [2, 0], [2, 1], [2, 2], [2, 0]];
        let mut d = CycleDetector::new(2);
        let mut found = None;
        for (k, s) in seq.iter().enumerate() {
            if k > 0 {
                d.cycle_done(k as u64);
            }
            if let Some(lc) = d.record(s, crate::model::config_hash(s)) {
                found = Some(lc);
                break;
            }
        }
        let lc = found.expect("the sequence repeats");
        assert_eq!((lc.transient, lc.period), (2, 3));
        assert_eq!(lc.class, CycleClass::Multi(3));
        // Slips of cycles 2, 3 and 4 (reported as 3, 4, 5).
        assert_eq!(lc.slips_per_period, 3 + 4 + 5);
    }

    #[test]
    fn a_colliding_hash_is_not_a_cycle() {
        let mut d = CycleDetector::new(2);
        assert!(d.record(&[0, 0], 7).is_none());
        d.cycle_done(1);
        // Same hash, different configuration.
        assert!(d.record(&[1, 0], 7).is_none());
        assert_eq!(d.collisions(), 1);
        d.cycle_done(0);
        let lc = d.record(&[1, 0], 7).unwrap();
        assert_eq!((lc.transient, lc.period), (1, 1));
        assert_eq!(lc.class, CycleClass::Elastic);
    }

    #[test]
    fn classes() {
        assert_eq!(LimitCycle::found(0, 1, 0).class, CycleClass::Elastic);
        assert_eq!(LimitCycle::found(3, 1, 8).class, CycleClass::Plastic1);
        assert_eq!(LimitCycle::found(3, 4, 8).slips_per_cycle, 2.0);
        assert!(!LimitCycle::none(10).class.is_cycle());
    }
}
