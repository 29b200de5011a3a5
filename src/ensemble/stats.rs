//! Ensemble statistics: mean, variance and standard error of a curve, 50 % crossings of a
//! fraction with bootstrap confidence intervals, and the local minimum of a read-out curve.

use serde::{Deserialize, Serialize};

use crate::model::rng::mix64;

/// Mean, sample variance (n − 1) and standard error of the mean.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Moments {
    /// Number of values.
    pub n: usize,
    /// Mean.
    pub mean: f64,
    /// Sample variance (0 for fewer than two values).
    pub var: f64,
    /// Standard error of the mean.
    pub sem: f64,
}

impl Moments {
    /// The moments of `xs` (NaN mean when empty).
    pub fn of(xs: &[f64]) -> Moments {
        let n = xs.len();
        if n == 0 {
            return Moments {
                n,
                mean: f64::NAN,
                var: f64::NAN,
                sem: f64::NAN,
            };
        }
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = if n > 1 {
            xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64
        } else {
            0.0
        };
        Moments {
            n,
            mean,
            var,
            sem: (var / n as f64).sqrt(),
        }
    }
}

/// The first amplitude at which `frac` (sampled at increasing `x`) falls through `level`,
/// by linear interpolation between the two grid points around the crossing. None if the curve
/// never goes from ≥ level to < level.
pub fn crossing_down(x: &[f64], frac: &[f64], level: f64) -> Option<f64> {
    assert_eq!(x.len(), frac.len());
    for i in 1..x.len() {
        let (f0, f1) = (frac[i - 1], frac[i]);
        if f0 >= level && f1 < level {
            if f0 == f1 {
                return Some(x[i - 1]);
            }
            return Some(x[i - 1] + (f0 - level) / (f0 - f1) * (x[i] - x[i - 1]));
        }
    }
    None
}

/// A 50 % crossing with its bootstrap confidence interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Crossing {
    /// The crossing of the ensemble fraction (None if the fraction never falls through 50 %).
    pub value: Option<f64>,
    /// Lower end of the 95 % bootstrap interval.
    pub lo: Option<f64>,
    /// Upper end.
    pub hi: Option<f64>,
    /// Bootstrap resamples.
    pub resamples: usize,
    /// Resamples in which there was no crossing inside the grid.
    pub no_crossing: usize,
}

/// The 50 % crossing of the fraction of realizations with `hit[r][a]` true, along the amplitude
/// grid `x`, with a 95 % percentile bootstrap over realizations (`resamples` draws, seeded).
/// Realizations are resampled as a whole, so correlations across amplitudes are kept.
pub fn crossing_with_ci(x: &[f64], hit: &[Vec<bool>], resamples: usize, seed: u64) -> Crossing {
    let n = hit.len();
    let frac_of = |idx: &mut dyn Iterator<Item = usize>| -> Vec<f64> {
        let mut counts = vec![0usize; x.len()];
        let mut m = 0;
        for r in idx {
            m += 1;
            for (c, &h) in counts.iter_mut().zip(&hit[r]) {
                *c += h as usize;
            }
        }
        counts.iter().map(|&c| c as f64 / m.max(1) as f64).collect()
    };
    let value = if n == 0 {
        None
    } else {
        crossing_down(x, &frac_of(&mut (0..n)), 0.5)
    };
    let mut boots = Vec::with_capacity(resamples);
    let mut none = 0;
    if n > 0 {
        for b in 0..resamples {
            let base = mix64(seed ^ mix64(b as u64));
            let mut it = (0..n).map(|k| (mix64(base.wrapping_add(k as u64)) % n as u64) as usize);
            match crossing_down(x, &frac_of(&mut it), 0.5) {
                Some(v) => boots.push(v),
                None => none += 1,
            }
        }
    }
    boots.sort_by(f64::total_cmp);
    let q = |p: f64| -> Option<f64> {
        if boots.is_empty() || none * 20 > resamples {
            // More than 5 % of resamples have no crossing: the interval is open-ended.
            return None;
        }
        let i = ((p * (boots.len() - 1) as f64).round() as usize).min(boots.len() - 1);
        Some(boots[i])
    };
    Crossing {
        value,
        lo: q(0.025),
        hi: q(0.975),
        resamples,
        no_crossing: none,
    }
}

/// The memory minimum of a read-out curve d(ε_R): the lowest local minimum that follows a rise
/// (the curve was higher somewhere before it and is higher right after it). If there is none and
/// the curve starts at zero (read-outs that leave the state unchanged, as for elastic glasses),
/// the end of that zero stretch. A curve that rises from its first point on has no memory
/// minimum: `None` (its first point is not a minimum of memory, only the smallest read-out, and
/// drawing it there put ε_R^min at the grid's first amplitude for glasses beyond ε_irr).
/// Returns (ε_R^min, d^min).
pub fn readout_minimum(x: &[f64], d: &[f64]) -> Option<(f64, f64)> {
    let n = x.len();
    if n == 0 {
        return None;
    }
    let mut best: Option<usize> = None;
    let mut max_before = d[0];
    for i in 1..n.saturating_sub(1) {
        let is_min = d[i] <= d[i - 1] && d[i] < d[i + 1] && max_before > d[i];
        if is_min && best.is_none_or(|b| d[i] < d[b]) {
            best = Some(i);
        }
        max_before = max_before.max(d[i]);
    }
    if let Some(i) = best {
        return Some((x[i], d[i]));
    }
    if d[0] != 0.0 {
        return None;
    }
    let mut j = 0;
    while j + 1 < n && d[j + 1] == 0.0 {
        j += 1;
    }
    Some((x[j], d[j]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moments_of_a_known_sample() {
        let m = Moments::of(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(m.mean, 2.5);
        assert!((m.var - 5.0 / 3.0).abs() < 1e-12);
        assert!((m.sem - (5.0f64 / 12.0).sqrt()).abs() < 1e-12);
        assert!(Moments::of(&[]).mean.is_nan());
    }

    #[test]
    fn crossing_interpolates() {
        let x = [0.01, 0.02, 0.03];
        assert_eq!(crossing_down(&x, &[1.0, 0.75, 0.25], 0.5), Some(0.025));
        assert_eq!(crossing_down(&x, &[1.0, 0.9, 0.8], 0.5), None);
    }

    #[test]
    fn bootstrap_interval_brackets_a_sharp_step() {
        // 40 realizations that switch from hit to miss at random grid points around index 5.
        let x: Vec<f64> = (0..10).map(|i| i as f64 * 0.01).collect();
        let hit: Vec<Vec<bool>> = (0..40)
            .map(|r| (0..10).map(|a| a < 4 + r % 3).collect())
            .collect();
        let c = crossing_with_ci(&x, &hit, 500, 1);
        let v = c.value.unwrap();
        assert!(v > 0.03 && v < 0.06, "{v}");
        let (lo, hi) = (c.lo.unwrap(), c.hi.unwrap());
        assert!(lo <= v && v <= hi && hi - lo < 0.03, "{lo} {v} {hi}");
        assert_eq!(c, crossing_with_ci(&x, &hit, 500, 1), "deterministic");
    }

    #[test]
    fn readout_minimum_finds_the_dip() {
        let x = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let d = [0.0, 0.1, 0.2, 0.05, 0.3, 0.5];
        assert_eq!(readout_minimum(&x, &d), Some((4.0, 0.05)));
        let rising = [0.0, 0.0, 0.0, 0.1, 0.2, 0.3];
        assert_eq!(readout_minimum(&x, &rising), Some((3.0, 0.0)));
        // A curve that rises from its first point on has no memory minimum.
        let from_start = [0.03, 0.05, 0.1, 0.2, 0.3, 0.4];
        assert_eq!(readout_minimum(&x, &from_start), None);
        // A dip anywhere wins over the zero stretch only if it follows a rise.
        let zero_then_dip = [0.0, 0.0, 0.1, 0.0, 0.2, 0.3];
        assert_eq!(readout_minimum(&x, &zero_then_dip), Some((4.0, 0.0)));
    }
}
