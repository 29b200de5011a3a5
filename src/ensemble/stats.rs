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

/// How deep a dip of a mean read-out curve must be, in standard errors, to count as a memory
/// minimum ([`readout_minimum`], docs/model.md §9.2).
pub const MINIMUM_SIGMAS: f64 = 3.0;

/// The memory minimum of a read-out curve ([`readout_minimum`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ReadoutMinimum {
    /// ε_R^min.
    pub eps: f64,
    /// d^min, the mean curve's value there.
    pub d: f64,
    /// Its depth below the chord of its neighbours (0 for the end of a zero stretch).
    pub depth: f64,
    /// The depth in standard errors (infinite for one glass, whose error is 0; NaN for the end of
    /// a zero stretch).
    pub sigmas: f64,
}

/// The memory minimum of the mean of read-out curves `curves` (one row per glass, each sampled at
/// the increasing amplitudes `x`), or None when it has none.
///
/// Every local minimum i of the mean curve d (d\[i\] ≤ d\[i − 1\] and d\[i\] < d\[i + 1\]) gets a depth
/// below the chord of its neighbours h grid steps away, ½(d\[i − h\] + d\[i + h\]) − d\[i\], for h = 1
/// and 2, and the standard error of that depth over the glasses (computed per glass, so the
/// correlation of one glass's points is kept). Its significance is the larger of depth / error
/// over the two stencils (the deeper on a tie), and that stencil's depth is its depth. A dip is a memory minimum when it
/// is at least `k` standard errors deep; of those, the deepest is returned. A curve with no such
/// dip has a minimum only if its mean starts at exactly 0 (read-outs that leave every glass
/// unchanged): the end of that zero stretch. Otherwise None: a flat or rising curve, or one whose
/// dips are within its noise, has no memory minimum.
pub fn readout_minimum(x: &[f64], curves: &[Vec<f64>], k: f64) -> Option<ReadoutMinimum> {
    let n = x.len();
    if n == 0 || curves.is_empty() {
        return None;
    }
    let d = mean_curve(curves, n);
    // The deepest; of equally deep ones, the first.
    let best = dips_of(x, curves, &d, k)
        .into_iter()
        .fold(None, |b: Option<ReadoutMinimum>, m| match b {
            Some(b) if m.depth <= b.depth => Some(b),
            _ => Some(m),
        });
    if best.is_some() || d[0] != 0.0 {
        return best;
    }
    let mut j = 0;
    while j + 1 < n && d[j + 1] == 0.0 {
        j += 1;
    }
    Some(ReadoutMinimum {
        eps: x[j],
        d: d[j],
        depth: 0.0,
        sigmas: f64::NAN,
    })
}

/// Every memory minimum of the mean of read-out curves `curves` (one row per glass, sampled at
/// the increasing amplitudes `x`), in the order of `x`: each local minimum at least `k` standard
/// errors deep, by the rule of [`readout_minimum`] (which returns the deepest of them). A curve
/// trained at two amplitudes can have two (multiple memories, docs/model.md §9.3).
pub fn readout_minima(x: &[f64], curves: &[Vec<f64>], k: f64) -> Vec<ReadoutMinimum> {
    let n = x.len();
    if n == 0 || curves.is_empty() {
        return Vec::new();
    }
    dips_of(x, curves, &mean_curve(curves, n), k)
}

/// The mean over the glasses of curves of `n` points each (one per amplitude).
fn mean_curve(curves: &[Vec<f64>], n: usize) -> Vec<f64> {
    assert!(
        curves.iter().all(|c| c.len() == n),
        "one value per amplitude"
    );
    let g = curves.len() as f64;
    (0..n)
        .map(|j| curves.iter().map(|c| c[j]).sum::<f64>() / g)
        .collect()
}

/// The memory minima of the mean curve `d` of `curves` (see [`readout_minima`]).
fn dips_of(x: &[f64], curves: &[Vec<f64>], d: &[f64], k: f64) -> Vec<ReadoutMinimum> {
    let n = x.len();
    let mut out = Vec::new();
    for i in 1..n.saturating_sub(1) {
        if !(d[i] <= d[i - 1] && d[i] < d[i + 1]) {
            continue;
        }
        let mut cand: Option<(f64, f64)> = None;
        for h in 1..=2 {
            if i < h || i + h >= n {
                continue;
            }
            let per: Vec<f64> = curves
                .iter()
                .map(|c| 0.5 * (c[i - h] + c[i + h]) - c[i])
                .collect();
            let m = Moments::of(&per);
            let z = if m.sem > 0.0 {
                m.mean / m.sem
            } else if m.mean > 0.0 {
                f64::INFINITY
            } else {
                0.0
            };
            // The more significant stencil; of two equally significant (one glass: both
            // infinite), the deeper.
            if cand.is_none_or(|(bd, bz)| z > bz || (z == bz && m.mean > bd)) {
                cand = Some((m.mean, z));
            }
        }
        let Some((depth, sigmas)) = cand else {
            continue;
        };
        if depth > 0.0 && sigmas >= k {
            out.push(ReadoutMinimum {
                eps: x[i],
                d: d[i],
                depth,
                sigmas,
            });
        }
    }
    out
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

    fn min_at(x: &[f64], d: &[f64]) -> Option<(f64, f64)> {
        readout_minimum(x, &[d.to_vec()], MINIMUM_SIGMAS).map(|m| (m.eps, m.d))
    }

    /// `n` (even) glasses that follow `d` up to ±`noise`: a pseudo-random sign per pair of glasses
    /// and point, opposite within each pair, so the mean curve is `d` exactly.
    fn glasses(d: &[f64], noise: f64, n: usize) -> Vec<Vec<f64>> {
        (0..n)
            .map(|g| {
                d.iter()
                    .enumerate()
                    .map(|(j, &y)| {
                        let up = mix64(((g / 2) * 1000 + j) as u64) & 1 == 0;
                        let s = if up == (g % 2 == 0) { 1.0 } else { -1.0 };
                        y + s * noise
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn readout_minima_lists_every_dip_and_the_minimum_is_the_deepest() {
        let x = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0];
        // Two dips: at 2 (depth ½(0.1 + 0.3) − 0 = 0.2 on the one-step chord) and at 6.
        let d = [0.1, 0.0, 0.3, 0.4, 0.5, 0.3, 0.7, 0.8];
        let all = readout_minima(&x, &[d.to_vec()], MINIMUM_SIGMAS);
        let at: Vec<f64> = all.iter().map(|m| m.eps).collect();
        assert_eq!(at, vec![2.0, 6.0]);
        let deepest = all.iter().fold(0.0, |b: f64, m| b.max(m.depth));
        let m = readout_minimum(&x, &[d.to_vec()], MINIMUM_SIGMAS).unwrap();
        assert_eq!(m.depth, deepest);
        // Noisy glasses: a dip within its noise is not listed, a deep one is.
        let g = glasses(&d, 0.05, 40);
        assert_eq!(readout_minima(&x, &g, MINIMUM_SIGMAS).len(), 2);
        let g = glasses(&d, 2.0, 4);
        assert!(readout_minima(&x, &g, MINIMUM_SIGMAS).is_empty());
        assert!(readout_minima(&[], &[], MINIMUM_SIGMAS).is_empty());
    }

    #[test]
    fn readout_minimum_finds_the_dip() {
        let x = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let d = [0.0, 0.1, 0.2, 0.05, 0.3, 0.5];
        assert_eq!(min_at(&x, &d), Some((4.0, 0.05)));
        let m = readout_minimum(&x, &[d.to_vec()], 3.0).unwrap();
        // The steeper of the two chords: ½(0.1 + 0.5) − 0.05 = 0.25 against ½(0.2 + 0.3) − 0.05.
        assert!(
            (m.depth - 0.25).abs() < 1e-12 && m.sigmas.is_infinite(),
            "{m:?}"
        );
        let rising = [0.0, 0.0, 0.0, 0.1, 0.2, 0.3];
        assert_eq!(min_at(&x, &rising), Some((3.0, 0.0)));
        // A curve that rises from its first point on has no memory minimum.
        let from_start = [0.03, 0.05, 0.1, 0.2, 0.3, 0.4];
        assert_eq!(min_at(&x, &from_start), None);
        // A dip anywhere wins over the zero stretch only if it follows a rise.
        let zero_then_dip = [0.0, 0.0, 0.1, 0.0, 0.2, 0.3];
        assert_eq!(min_at(&x, &zero_then_dip), Some((4.0, 0.0)));
    }

    #[test]
    fn a_dip_within_the_noise_is_no_minimum() {
        let x = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        // A plateau with a dip of 0.01 below its neighbours.
        let plateau = [0.3, 0.6, 0.61, 0.60, 0.61, 0.62];
        // Glasses scattered by ±0.05 around it: the dip is ≈ 1 standard error of 10 glasses.
        let noisy = glasses(&plateau, 0.05, 10);
        assert_eq!(readout_minimum(&x, &noisy, MINIMUM_SIGMAS), None);
        // Scattered by ±0.001: many standard errors deep.
        let quiet = glasses(&plateau, 0.001, 10);
        let m = readout_minimum(&x, &quiet, MINIMUM_SIGMAS).unwrap();
        assert_eq!(m.eps, 4.0);
        assert!((m.d - 0.60).abs() < 1e-12 && m.sigmas > 3.0, "{m:?}");
    }

    #[test]
    fn the_deepest_significant_dip_wins_over_a_lower_shallow_one() {
        // A shallow dip low on the rising flank and the memory dip higher up: the lowest local
        // minimum is the first, the memory minimum the second.
        let x = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0];
        let d = [0.1, 0.40, 0.39, 0.45, 0.50, 0.45, 0.52, 0.55];
        assert_eq!(min_at(&x, &d), Some((6.0, 0.45)));
        assert_eq!(
            readout_minimum(&x, &glasses(&d, 0.002, 20), MINIMUM_SIGMAS).map(|m| m.eps),
            Some(6.0)
        );
    }

    #[test]
    fn a_dip_on_a_rising_curve_counts_below_its_chord() {
        // The memory mark of a glass beyond ε_irr: a local minimum only just below its left
        // neighbour, but well below the chord of its neighbours two steps away.
        let x = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0];
        let d = [0.30, 0.33, 0.345, 0.36, 0.355, 0.39, 0.40];
        let m = readout_minimum(&x, &glasses(&d, 0.003, 40), MINIMUM_SIGMAS).unwrap();
        assert_eq!(m.eps, 5.0);
        let chords = [0.5 * (0.36 + 0.39) - 0.355, 0.5 * (0.345 + 0.40) - 0.355];
        assert!(chords.iter().any(|c| (m.depth - c).abs() < 1e-9), "{m:?}");
        assert!(m.sigmas >= MINIMUM_SIGMAS);
    }
}
