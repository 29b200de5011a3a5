//! Speed against error: every approximation a user can choose, timed and compared with the exact
//! method on the same work (same seeds, same amplitudes).
//!
//! The reference is the exact engine: full propagator, every realization, the full cycle cap,
//! simulated read-outs. Each variant changes one knob. For each we report the wall time, the
//! error of the mean d_st read-out curves (parallel, out of phase, from T) over the whole
//! (ε_T, ε_R) grid, and the shifts of ε_hys and ε_irr. Statistical error is kept apart from bias:
//! `stat` is the standard error of the reference curves, the scale below which a difference is
//! noise; a variant whose largest difference is several `stat` is biased.

use std::time::Instant;

use serde::Serialize;

use crate::ensemble::Progress;
use crate::ensemble::Shard;
use crate::ensemble::experiment::{
    ExperimentSpec, Needs, Outcome, ReadoutSpec, RunError, Start, run_experiment,
};
use crate::ensemble::stats::{Crossing, crossing_with_ci};
use crate::model::{ModelParams, Preparation};
use crate::preisach::Preisach;
use crate::protocol::{CycleClass, Phase, ReadoutKind};

/// The shared work of every row.
#[derive(Debug, Clone, Serialize)]
pub struct AccuracySpec {
    /// Lattice side.
    pub size: usize,
    /// Realizations of the reference.
    pub realizations: usize,
    /// Cycle cap 𝒩_T of the reference.
    pub cycles: usize,
    /// Training amplitudes.
    pub amps: Vec<f64>,
    /// Read-out amplitudes.
    pub readout_amps: Vec<f64>,
    /// Master seed.
    pub seed: u64,
}

/// One knob turned.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "knob", content = "value", rename_all = "kebab-case")]
pub enum Variant {
    /// The exact method.
    Exact,
    /// Propagator truncated at radius r_c (cells).
    Cutoff(f64),
    /// A fraction of the realizations (the first ones, same seeds).
    Realizations(usize),
    /// A lower cycle cap.
    Cycles(usize),
    /// The Preisach predictor from x⁺\[T\] in place of read-out runs.
    Preisach,
}

impl Variant {
    /// A short label.
    pub fn label(&self) -> String {
        match self {
            Variant::Exact => "exact".into(),
            Variant::Cutoff(r) => format!("cutoff r_c={r}"),
            Variant::Realizations(n) => format!("realizations={n}"),
            Variant::Cycles(c) => format!("cycles N_T={c}"),
            Variant::Preisach => "preisach (no read-outs)".into(),
        }
    }
}

/// A 50 % crossing compared with the reference's.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Shift {
    /// This variant's crossing.
    pub value: Option<f64>,
    /// Minus the reference crossing.
    pub diff: Option<f64>,
    /// Whether it lies inside the reference's 95 % bootstrap interval.
    pub inside_ci: Option<bool>,
}

/// One row of the report.
#[derive(Debug, Clone, Serialize)]
pub struct AccuracyRow {
    /// The knob.
    pub variant: Variant,
    /// Label.
    pub label: String,
    /// Wall time, seconds (all cores).
    pub seconds: f64,
    /// Reference time / this time.
    pub speedup: f64,
    /// Largest |Δ mean d_st| over the grid.
    pub dst_max_abs: f64,
    /// Mean |Δ mean d_st| over the grid.
    pub dst_mean_abs: f64,
    /// Largest difference in units of the reference's standard error (bias if ≫ 2).
    pub dst_max_in_sem: f64,
    /// ε_hys (50 % elastic limit cycles).
    pub eps_hys: Shift,
    /// ε_irr (50 % reaching a limit cycle).
    pub eps_irr: Shift,
    /// Error, if the variant failed (an unstable approximation).
    pub error: Option<String>,
}

/// The whole report.
#[derive(Debug, Clone, Serialize)]
pub struct AccuracyReport {
    /// The work.
    pub spec: AccuracySpec,
    /// Mean standard error of the reference mean d_st over the grid (statistical scale).
    pub reference_sem: f64,
    /// Reference ε_hys and ε_irr with their intervals.
    pub reference_hys: Crossing,
    /// Reference ε_irr.
    pub reference_irr: Crossing,
    /// Rows, reference first.
    pub rows: Vec<AccuracyRow>,
}

fn config(
    spec: &AccuracySpec,
    params: ModelParams,
    realizations: usize,
    cycles: usize,
    readouts: bool,
) -> ExperimentSpec {
    ExperimentSpec {
        params,
        prep: Preparation::POORLY_AGED,
        seed: spec.seed,
        realizations,
        cycles,
        amps: spec.amps.clone(),
        readout_amps: spec.readout_amps.clone(),
        readout_at_eps_t: false,
        alternate: None,
        t_state: crate::protocol::TState::Entry,
        needs: Needs {
            readouts: if readouts {
                vec![ReadoutSpec {
                    from: Start::T,
                    kind: ReadoutKind::Parallel,
                    phase: Phase::Out,
                }]
            } else {
                Vec::new()
            },
            histograms: !readouts,
            ..Needs::default()
        },
    }
}

/// Mean d_st and its standard error per (ε_T, ε_R), from the first read-out of each record.
fn curves(o: &Outcome) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let na = o.config.amps.len();
    let nr = o.config.readout_amps.len();
    let mut mean = vec![vec![0.0; nr]; na];
    let mut sem = vec![vec![0.0; nr]; na];
    for a in 0..na {
        for r in 0..nr {
            let xs: Vec<f64> = o
                .records
                .iter()
                .map(|rec| rec.amps[a].readouts[0][r].d_st)
                .collect();
            let n = xs.len() as f64;
            let m = xs.iter().sum::<f64>() / n;
            let v = xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0).max(1.0);
            mean[a][r] = m;
            sem[a][r] = (v / n).sqrt();
        }
    }
    (mean, sem)
}

fn crossings(o: &Outcome, seed: u64) -> (Crossing, Crossing) {
    let hys: Vec<Vec<bool>> = o
        .records
        .iter()
        .map(|r| {
            r.amps
                .iter()
                .map(|a| a.class == CycleClass::Elastic)
                .collect()
        })
        .collect();
    let irr: Vec<Vec<bool>> = o
        .records
        .iter()
        .map(|r| r.amps.iter().map(|a| a.class.is_cycle()).collect())
        .collect();
    (
        crossing_with_ci(&o.config.amps, &hys, 1000, seed),
        crossing_with_ci(&o.config.amps, &irr, 1000, seed ^ 1),
    )
}

fn shift(v: &Crossing, reference: &Crossing) -> Shift {
    let diff = match (v.value, reference.value) {
        (Some(a), Some(b)) => Some(a - b),
        _ => None,
    };
    let inside = match (v.value, reference.lo, reference.hi) {
        (Some(x), Some(lo), Some(hi)) => Some(lo <= x && x <= hi),
        _ => None,
    };
    Shift {
        value: v.value,
        diff,
        inside_ci: inside,
    }
}

/// Runs the reference and every variant.
pub fn run(
    spec: &AccuracySpec,
    variants: &[Variant],
    progress: &dyn Progress,
) -> Result<AccuracyReport, RunError> {
    // The model docs/accuracy.md's tables were measured on (with Preparation::POORLY_AGED below): the
    // `physical` preset, whatever the default, so the published numbers stay reproducible.
    let base = crate::model::Preset::Physical.params(spec.size);
    let t = Instant::now();
    let reference = run_experiment(
        &config(spec, base, spec.realizations, spec.cycles, true),
        Shard::WHOLE,
        progress,
    )?;
    let ref_secs = t.elapsed().as_secs_f64();
    let (ref_mean, ref_sem) = curves(&reference);
    let (ref_hys, ref_irr) = crossings(&reference, spec.seed);
    let cells = (spec.amps.len() * spec.readout_amps.len()) as f64;
    let reference_sem = ref_sem.iter().flatten().sum::<f64>() / cells;
    let mut rows = Vec::new();
    for &v in variants {
        let (cfg, preisach) = match v {
            Variant::Exact => (
                config(spec, base, spec.realizations, spec.cycles, true),
                false,
            ),
            Variant::Cutoff(rc) => {
                let mut p = base;
                p.kernel.cutoff = Some(rc);
                (config(spec, p, spec.realizations, spec.cycles, true), false)
            }
            Variant::Realizations(n) => (
                config(spec, base, n.min(spec.realizations), spec.cycles, true),
                false,
            ),
            Variant::Cycles(c) => (config(spec, base, spec.realizations, c, true), false),
            Variant::Preisach => (
                config(spec, base, spec.realizations, spec.cycles, false),
                true,
            ),
        };
        let t = Instant::now();
        let out = if v == Variant::Exact {
            Ok(reference.clone())
        } else {
            run_experiment(&cfg, Shard::WHOLE, progress)
        };
        let secs = if v == Variant::Exact {
            ref_secs
        } else {
            t.elapsed().as_secs_f64()
        };
        let out = match out {
            Ok(o) => o,
            Err(e) => {
                rows.push(AccuracyRow {
                    variant: v,
                    label: v.label(),
                    seconds: secs,
                    speedup: ref_secs / secs,
                    dst_max_abs: f64::NAN,
                    dst_mean_abs: f64::NAN,
                    dst_max_in_sem: f64::NAN,
                    eps_hys: Shift {
                        value: None,
                        diff: None,
                        inside_ci: None,
                    },
                    eps_irr: Shift {
                        value: None,
                        diff: None,
                        inside_ci: None,
                    },
                    error: Some(e.to_string()),
                });
                continue;
            }
        };
        let mean = if preisach {
            out.config
                .amps
                .iter()
                .zip(&out.pools)
                .map(|(&et, pool)| {
                    let h = &pool
                        .hist_t
                        .as_ref()
                        .expect("histograms were asked for")
                        .x_plus;
                    let p = Preisach::new(h, et);
                    spec.readout_amps
                        .iter()
                        .map(|&er| p.d_st(er, Phase::Out))
                        .collect()
                })
                .collect()
        } else {
            curves(&out).0
        };
        let (mut max_abs, mut sum_abs, mut max_sem) = (0.0f64, 0.0, 0.0f64);
        for a in 0..mean.len() {
            for r in 0..spec.readout_amps.len() {
                let d = (mean[a][r] - ref_mean[a][r]).abs();
                max_abs = max_abs.max(d);
                sum_abs += d;
                if ref_sem[a][r] > 0.0 {
                    max_sem = max_sem.max(d / ref_sem[a][r]);
                }
            }
        }
        let (hys, irr) = crossings(&out, spec.seed);
        rows.push(AccuracyRow {
            variant: v,
            label: v.label(),
            seconds: secs,
            speedup: ref_secs / secs,
            dst_max_abs: max_abs,
            dst_mean_abs: sum_abs / cells,
            dst_max_in_sem: max_sem,
            eps_hys: shift(&hys, &ref_hys),
            eps_irr: shift(&irr, &ref_irr),
            error: None,
        });
    }
    Ok(AccuracyReport {
        spec: spec.clone(),
        reference_sem,
        reference_hys: ref_hys,
        reference_irr: ref_irr,
        rows,
    })
}
