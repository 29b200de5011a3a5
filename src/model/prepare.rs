//! Sample preparation: the ℓ = 0 branch and residual stress of the untrained glass (spec §5).
//!
//! "fresh": stress free, ℓ = 0 thresholds straight from the Weibull law.
//! "aged" (the paper's poorly aged glass, default 1.2 sweeps): renewal extremal aging at zero
//! strain *before* the stack is frozen. Repeatedly the weakest cell slips in its weak direction,
//! draws fresh thresholds, and the avalanche it causes is relaxed (with renewal, sequential
//! most-unstable-first). The final thresholds become branch ℓ = 0 and the final stresses the
//! frozen residual stress s⁰, optionally shifted to zero mean so Σ = 0 at ε = 0. If that shift
//! leaves a few cells beyond threshold, the glass is relaxed once in its quenched landscape;
//! the report says how many slips that took.

use std::sync::Arc;

use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::dynamics::NoObserver;
use super::error::ModelError;
use super::fixed::KERNEL_BITS;
use super::landscape::Landscape;
use super::lattice::{Lattice, Physics};
use super::pass::scan;
use super::rng::{Domain, Draw, keyed_rng, threshold_units};

/// How the untrained glass is made.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum Preparation {
    /// Stress free, raw Weibull thresholds at ℓ = 0.
    Fresh,
    /// Renewal extremal aging: `sweeps` forced slips per cell (the age knob; 1.2 gives the
    /// paper's poorly aged glass), and whether the residual stress is shifted to zero mean.
    Aged {
        /// Forced extremal slips per cell.
        sweeps: f64,
        /// Shift s⁰ to zero mean (default true).
        zero_mean: bool,
    },
}

impl Preparation {
    /// The paper's poorly aged (PA) glass, as calibrated in spec §5.
    pub const POORLY_AGED: Preparation = Preparation::Aged {
        sweeps: 1.2,
        zero_mean: true,
    };

    /// Parses "fresh" or "pa" (also "aged:SWEEPS").
    pub fn parse(s: &str) -> Option<Preparation> {
        match s {
            "fresh" => Some(Preparation::Fresh),
            "pa" | "aged" => Some(Preparation::POORLY_AGED),
            _ => {
                let v: f64 = s.strip_prefix("aged:")?.parse().ok()?;
                (v.is_finite() && v >= 0.0).then_some(Preparation::Aged {
                    sweeps: v,
                    zero_mean: true,
                })
            }
        }
    }

    /// Checks the knobs.
    pub fn validate(&self) -> Result<(), ModelError> {
        if let Preparation::Aged { sweeps, .. } = *self
            && !(sweeps.is_finite() && (0.0..=1000.0).contains(&sweeps))
        {
            return Err(ModelError::InvalidParameter {
                field: "preparation.sweeps",
                value: sweeps.to_string(),
                expected: "a number of sweeps from 0 to 1000",
            });
        }
        Ok(())
    }
}

impl Default for Preparation {
    fn default() -> Self {
        Preparation::POORLY_AGED
    }
}

/// What preparation produced, for reports.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PrepReport {
    /// Mean ℓ = 0 threshold (σ⁺ + σ⁻)/2 over cells: the paper's σ_ini.
    pub sigma_ini: f64,
    /// Standard deviation of the residual stress s⁰.
    pub residual_std: f64,
    /// Slips during aging (forced and avalanches).
    pub aging_slips: u64,
    /// Slips needed to settle the frozen glass after the zero-mean shift.
    pub settle_slips: u64,
}

/// Builds a prepared lattice: landscape, residual stress, ℓ = 0, ε = 0, stable.
pub fn prepare(
    phys: &Arc<Physics>,
    seed: u64,
    prep: Preparation,
) -> Result<(Lattice, PrepReport), ModelError> {
    prep.validate()?;
    let p = *phys.params();
    let n2 = p.cells();
    let mut land = Landscape::new(seed, n2, p.kappa, p.eta, p.effective_branch_cap());
    let mut report = PrepReport::default();
    let s0 = match prep {
        Preparation::Fresh => vec![0i64; n2],
        Preparation::Aged { sweeps, zero_mean } => {
            let Aged {
                thresholds: thr,
                stress: mut s,
                slips,
            } = age(phys, seed, sweeps)?;
            report.aging_slips = slips;
            if zero_mean {
                let mean = (s.iter().map(|&v| v as i128).sum::<i128>() / n2 as i128) as i64;
                for v in &mut s {
                    *v -= mean;
                }
            }
            land.set_aged_ground(thr);
            s
        }
    };
    let mut lat = Lattice::from_parts(phys.clone(), land, Arc::new(s0))?;
    let before = lat.slips();
    lat.relax(&mut NoObserver)?;
    report.settle_slips = lat.slips() - before;
    lat.slips = 0;
    lat.forward_slips = 0;
    let sc = p.scale();
    let mut sum = 0.0;
    for i in 0..n2 {
        let b = lat.landscape_mut().get(i, 0)?;
        sum += 0.5 * (sc.stress_of(b.sp) + sc.stress_of(b.sm));
    }
    report.sigma_ini = sum / n2 as f64;
    let r = lat.residual_stress();
    let m = r.iter().sum::<f64>() / n2 as f64;
    report.residual_std = (r.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / n2 as f64).sqrt();
    Ok((lat, report))
}

/// What aging leaves behind: the final (σ⁺, σ⁻) per cell, the stress field, the slip count.
struct Aged {
    thresholds: Vec<(i64, i64)>,
    stress: Vec<i64>,
    slips: u64,
}

/// The cell with the smallest plastic strength at ε = 0 and its weak direction (forward when
/// x⁺ ≤ x⁻; lowest index among ties).
fn weakest(min: &super::pass::Minima) -> (usize, i8) {
    if min.a < min.b || (min.a == min.b && min.a_idx <= min.b_idx) {
        (min.a_idx, 1)
    } else {
        (min.b_idx, -1)
    }
}

/// Renewal extremal aging.
fn age(phys: &Arc<Physics>, seed: u64, sweeps: f64) -> Result<Aged, ModelError> {
    let p = *phys.params();
    let n2 = p.cells();
    let mut rng = keyed_rng(seed, Domain::Preparation);
    let draw = |rng: &mut ChaCha8Rng| threshold_units(rng.open01(), p.kappa);
    let mut thr: Vec<(i64, i64)> = (0..n2).map(|_| (draw(&mut rng), draw(&mut rng))).collect();
    // At ε = 0 and s = 0: a = σ⁺, and w = σ⁺ + σ⁻ (b = w − a = σ⁻).
    let mut a: Vec<i64> = thr.iter().map(|t| t.0).collect();
    let mut w: Vec<i64> = thr.iter().map(|t| t.0 + t.1).collect();
    let mut min = scan(&a, &w);
    let steps = (sweeps * n2 as f64).round() as u64;
    let cap = p.effective_avalanche_cap();
    let mut slips = 0u64;
    let layout = phys.layout();
    let isa = phys.isa();
    let renew_slip = |j: usize,
                      dir: i8,
                      rng: &mut ChaCha8Rng,
                      a: &mut Vec<i64>,
                      w: &mut Vec<i64>,
                      thr: &mut Vec<(i64, i64)>| {
        let (sp, sm) = (draw(rng), draw(rng));
        let (old_sp, old_sm) = thr[j];
        // Δε ~ U[0, η(σ^d_old + σ^{−d}_new)/2].
        let pair = if dir > 0 { old_sp + sm } else { old_sm + sp };
        let u = rng.open01();
        let de = (u * 0.5 * p.eta * pair as f64 * (-(KERNEL_BITS as f64)).exp2()).round() as i64;
        let d = if dir > 0 { de } else { -de };
        a[j] += sp - old_sp;
        w[j] = sp + sm;
        thr[j] = (sp, sm);
        layout.apply_wide(isa, a, w, j, d)
    };
    for _ in 0..steps {
        // The weakest cell overall slips in its weak direction.
        let (j, dir) = weakest(&min);
        min = renew_slip(j, dir, &mut rng, &mut a, &mut w, &mut thr);
        slips += 1;
        let mut aval = 0u64;
        while min.a < 0 || min.b < 0 {
            let (j, dir) = weakest(&min);
            min = renew_slip(j, dir, &mut rng, &mut a, &mut w, &mut thr);
            slips += 1;
            aval += 1;
            if aval > cap {
                return Err(ModelError::AvalancheCap {
                    strain: 0.0,
                    slips: aval,
                    cells: vec![j],
                });
            }
        }
    }
    let stress: Vec<i64> = (0..n2).map(|i| thr[i].0 - a[i]).collect();
    Ok(Aged {
        thresholds: thr,
        stress,
        slips,
    })
}
