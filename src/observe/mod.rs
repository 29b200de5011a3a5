//! Observables of a state and of a drive: local thresholds and plastic strengths (means and
//! histograms), avalanche sizes, and the macroscopic stress–strain loop.

use serde::{Deserialize, Serialize};

use crate::model::{Avalanche, Lattice, Observer};

/// Cell averages at one state (the paper's Fig. 4 B): σ̄⁺, σ̄⁻, x̄⁺, x̄⁻ and Σ.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct BranchMeans {
    /// Mean forward threshold σ̄⁺.
    pub sigma_plus: f64,
    /// Mean backward threshold σ̄⁻.
    pub sigma_minus: f64,
    /// Mean forward plastic strength x̄⁺.
    pub x_plus: f64,
    /// Mean backward plastic strength x̄⁻.
    pub x_minus: f64,
    /// Macroscopic stress Σ.
    pub stress: f64,
}

impl BranchMeans {
    /// The averages over the cells of `lat` in its current state.
    pub fn of(lat: &Lattice) -> BranchMeans {
        let n = lat.cells();
        let (mut sp, mut sm, mut xp, mut xm) = (0.0, 0.0, 0.0, 0.0);
        for i in 0..n {
            sp += lat.sigma_plus(i);
            sm += lat.sigma_minus(i);
            xp += lat.x_plus(i);
            xm += lat.x_minus(i);
        }
        let k = n as f64;
        BranchMeans {
            sigma_plus: sp / k,
            sigma_minus: sm / k,
            x_plus: xp / k,
            x_minus: xm / k,
            stress: lat.macro_stress(),
        }
    }

    /// Mean threshold (σ̄⁺ + σ̄⁻)/2.
    pub fn sigma_mean(&self) -> f64 {
        0.5 * (self.sigma_plus + self.sigma_minus)
    }

    /// Threshold polarization δσ = (σ̄⁺ − σ̄⁻)/2.
    pub fn delta_sigma(&self) -> f64 {
        0.5 * (self.sigma_plus - self.sigma_minus)
    }

    /// Strength polarization δx = (x̄⁺ − x̄⁻)/2.
    pub fn delta_x(&self) -> f64 {
        0.5 * (self.x_plus - self.x_minus)
    }
}

/// The fractions of the cells of one state whose plastic strengths lie below a level x (the
/// paper's gap at T: P(x⁻\[T\] < x_T) with x_T = 2ε_T, Fig. 4E and the section on return-point
/// memory), per glass so that an ensemble can give them an error.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct WeakSites {
    /// The level x.
    pub level: f64,
    /// Fraction of cells with x⁻ < x.
    pub x_minus: f64,
    /// Fraction of cells with x⁺ < x.
    pub x_plus: f64,
}

impl WeakSites {
    /// The fractions below `level` over the cells of `lat` in its current state.
    pub fn of(lat: &Lattice, level: f64) -> WeakSites {
        let n = lat.cells();
        let (mut m, mut p) = (0usize, 0usize);
        for i in 0..n {
            m += usize::from(lat.x_minus(i) < level);
            p += usize::from(lat.x_plus(i) < level);
        }
        WeakSites {
            level,
            x_minus: m as f64 / n as f64,
            x_plus: p as f64 / n as f64,
        }
    }
}

/// A histogram on fixed bins [lo + k·width, lo + (k+1)·width); values outside go to the end
/// bins' `below`/`above` counters. Integer counts, so histograms add exactly across shards.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Histogram {
    /// Left edge of the first bin.
    pub lo: f64,
    /// Bin width.
    pub width: f64,
    /// Counts per bin.
    pub counts: Vec<u64>,
    /// Values below `lo`.
    pub below: u64,
    /// Values at or above the last edge.
    pub above: u64,
}

impl Histogram {
    /// An empty histogram of `bins` bins.
    pub fn new(lo: f64, width: f64, bins: usize) -> Histogram {
        Histogram {
            lo,
            width,
            counts: vec![0; bins],
            below: 0,
            above: 0,
        }
    }

    /// The histogram used for thresholds and strengths: 0 ≤ x < 0.4 in bins of 0.002.
    pub fn for_stresses() -> Histogram {
        Histogram::new(0.0, 0.002, 200)
    }

    /// `bins` equal bins spanning [lo, hi), holding `values`.
    pub fn of(values: &[f64], lo: f64, hi: f64, bins: usize) -> Histogram {
        let mut h = Histogram::new(lo, (hi - lo) / bins as f64, bins);
        for &x in values {
            h.add(x);
        }
        h
    }

    /// Adds one value (NaN counts with the values above the last edge: it is in no bin).
    pub fn add(&mut self, x: f64) {
        let k = ((x - self.lo) / self.width).floor();
        if k < 0.0 {
            self.below += 1;
        } else if k.is_nan() || k as usize >= self.counts.len() {
            self.above += 1;
        } else {
            self.counts[k as usize] += 1;
        }
    }

    /// Adds another histogram with the same bins.
    pub fn merge(&mut self, o: &Histogram) {
        assert_eq!(self.counts.len(), o.counts.len(), "histogram bins differ");
        for (a, b) in self.counts.iter_mut().zip(&o.counts) {
            *a += b;
        }
        self.below += o.below;
        self.above += o.above;
    }

    /// Total count.
    pub fn total(&self) -> u64 {
        self.counts.iter().sum::<u64>() + self.below + self.above
    }

    /// Bin centres.
    pub fn centres(&self) -> Vec<f64> {
        (0..self.counts.len())
            .map(|k| self.lo + (k as f64 + 0.5) * self.width)
            .collect()
    }

    /// Probability density per bin (counts / (total · width)).
    pub fn density(&self) -> Vec<f64> {
        let t = self.total().max(1) as f64;
        self.counts
            .iter()
            .map(|&c| c as f64 / (t * self.width))
            .collect()
    }

    /// The density as a step line: each bin's density at both of its edges.
    pub fn density_steps(&self) -> Vec<(f64, f64)> {
        let mut out = Vec::with_capacity(2 * self.counts.len());
        for (k, d) in self.density().into_iter().enumerate() {
            out.push((self.lo + k as f64 * self.width, d));
            out.push((self.lo + (k + 1) as f64 * self.width, d));
        }
        out
    }

    /// P(X ≤ x), exact at bin edges and linear inside a bin.
    pub fn cdf(&self, x: f64) -> f64 {
        let t = self.total();
        if t == 0 {
            return f64::NAN;
        }
        let pos = (x - self.lo) / self.width;
        let mut acc = self.below as f64;
        if pos < 0.0 {
            return acc / t as f64;
        }
        let full = (pos.floor() as usize).min(self.counts.len());
        acc += self.counts[..full].iter().sum::<u64>() as f64;
        // Values above the range lie beyond every x the bins cover: none of them counts.
        if full < self.counts.len() {
            acc += self.counts[full] as f64 * (pos - full as f64);
        }
        acc / t as f64
    }
}

/// Histograms of σ⁺, σ⁻, x⁺, x⁻ over the cells of one state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StateHistograms {
    /// Forward thresholds.
    pub sigma_plus: Histogram,
    /// Backward thresholds.
    pub sigma_minus: Histogram,
    /// Forward plastic strengths.
    pub x_plus: Histogram,
    /// Backward plastic strengths.
    pub x_minus: Histogram,
}

impl StateHistograms {
    /// Empty histograms.
    pub fn new() -> Self {
        StateHistograms {
            sigma_plus: Histogram::for_stresses(),
            sigma_minus: Histogram::for_stresses(),
            x_plus: Histogram::for_stresses(),
            x_minus: Histogram::for_stresses(),
        }
    }

    /// Adds every cell of `lat`.
    pub fn add(&mut self, lat: &Lattice) {
        for i in 0..lat.cells() {
            self.sigma_plus.add(lat.sigma_plus(i));
            self.sigma_minus.add(lat.sigma_minus(i));
            self.x_plus.add(lat.x_plus(i));
            self.x_minus.add(lat.x_minus(i));
        }
    }

    /// Adds another set.
    pub fn merge(&mut self, o: &StateHistograms) {
        self.sigma_plus.merge(&o.sigma_plus);
        self.sigma_minus.merge(&o.sigma_minus);
        self.x_plus.merge(&o.x_plus);
        self.x_minus.merge(&o.x_minus);
    }
}

impl Default for StateHistograms {
    fn default() -> Self {
        Self::new()
    }
}

/// Counts avalanche sizes in logarithmic bins: bin k holds sizes in [2^k, 2^(k+1)).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct AvalancheSizes {
    /// Counts per octave.
    pub counts: Vec<u64>,
}

impl AvalancheSizes {
    /// Adds one size (≥ 1).
    pub fn add(&mut self, size: u64) {
        let k = 63 - size.max(1).leading_zeros() as usize;
        if self.counts.len() <= k {
            self.counts.resize(k + 1, 0);
        }
        self.counts[k] += 1;
    }

    /// Adds another set.
    pub fn merge(&mut self, o: &AvalancheSizes) {
        if self.counts.len() < o.counts.len() {
            self.counts.resize(o.counts.len(), 0);
        }
        for (a, b) in self.counts.iter_mut().zip(&o.counts) {
            *a += b;
        }
    }

    /// P(S) per unit size in each octave, at the octave's geometric centre: (size, density).
    pub fn density(&self) -> Vec<(f64, f64)> {
        let t: u64 = self.counts.iter().sum();
        self.counts
            .iter()
            .enumerate()
            .filter(|(_, c)| **c > 0)
            .map(|(k, &c)| {
                let lo = (1u64 << k) as f64;
                (lo * std::f64::consts::SQRT_2, c as f64 / (t as f64 * lo))
            })
            .collect()
    }
}

impl Observer for AvalancheSizes {
    fn avalanche(&mut self, a: &Avalanche) {
        self.add(a.slips);
    }
}

/// Records the stress–strain loop: the stress just before and just after every avalanche.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct LoopTrace {
    /// (strain, macroscopic stress) in driving order.
    pub points: Vec<(f64, f64)>,
}

impl LoopTrace {
    /// Adds the current state of `lat` as a point (e.g. at a turning point).
    pub fn mark(&mut self, lat: &Lattice) {
        self.points.push((lat.strain(), lat.macro_stress()));
    }
}

impl Observer for LoopTrace {
    fn avalanche(&mut self, a: &Avalanche) {
        self.points.push((a.strain, a.stress_before));
        self.points.push((a.strain, a.stress_after));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ModelParams, Preparation, build};

    #[test]
    fn means_obey_the_papers_identity() {
        // x̄± = σ̄± ∓ Σ at any state (docs/model.md §4.1).
        let (mut lat, _) = build(ModelParams::with_size(8), 1, Preparation::POORLY_AGED).unwrap();
        lat.drive_to(0.03, &mut crate::model::NoObserver).unwrap();
        let m = BranchMeans::of(&lat);
        assert!((m.x_plus - (m.sigma_plus - m.stress)).abs() < 1e-9, "{m:?}");
        assert!(
            (m.x_minus - (m.sigma_minus + m.stress)).abs() < 1e-9,
            "{m:?}"
        );
    }

    #[test]
    fn histogram_counts_and_cdf() {
        let mut h = Histogram::new(0.0, 0.1, 10);
        for x in [0.05, 0.15, 0.15, 0.95, 2.0, -1.0] {
            h.add(x);
        }
        assert_eq!(h.total(), 6);
        assert_eq!((h.below, h.above), (1, 1));
        assert!((h.cdf(0.1) - 2.0 / 6.0).abs() < 1e-12);
        assert!((h.cdf(0.2) - 4.0 / 6.0).abs() < 1e-12);
        let mut g = h.clone();
        g.merge(&h);
        assert_eq!(g.total(), 12);
    }

    #[test]
    fn density_steps_integrate_to_the_fraction_in_range() {
        let v = [0.05, 0.15, 0.15, 0.35, 0.4, f64::NAN, -0.2, 7.0];
        let h = Histogram::of(&v, 0.0, 0.4, 4);
        assert_eq!(h.counts, vec![1, 2, 0, 1]);
        assert_eq!((h.below, h.above), (1, 3), "0.4 and 7 above, NaN in no bin");
        let steps = h.density_steps();
        assert_eq!(steps.len(), 8);
        assert_eq!(
            (steps[2].0, steps[3].0),
            (h.lo + h.width, h.lo + 2.0 * h.width)
        );
        let area: f64 = steps.chunks(2).map(|p| p[0].1 * (p[1].0 - p[0].0)).sum();
        assert!((area - 4.0 / 8.0).abs() < 1e-12, "{area}");
    }

    #[test]
    fn avalanche_octaves() {
        let mut a = AvalancheSizes::default();
        for s in [1, 2, 3, 4, 7, 8] {
            a.add(s);
        }
        assert_eq!(a.counts, vec![1, 2, 2, 1]);
    }

    #[test]
    fn loop_trace_records_drops() {
        let (mut lat, _) = build(ModelParams::with_size(8), 2, Preparation::POORLY_AGED).unwrap();
        let mut t = LoopTrace::default();
        let st = lat.drive_to(0.06, &mut t).unwrap();
        assert_eq!(t.points.len() as u64, 2 * st.avalanches);
        assert!(st.avalanches > 0);
        // Each avalanche happens at one strain, and the strain only grows on a forward drive.
        for w in t.points.chunks(2) {
            assert_eq!(w[0].0, w[1].0);
        }
        for w in t.points.windows(2) {
            assert!(w[1].0 >= w[0].0);
        }
        t.mark(&lat);
        assert_eq!(
            *t.points.last().unwrap(),
            (lat.strain(), lat.macro_stress())
        );
    }
}
