//! The read-outs the figures draw: their specifications, the ensemble statistics of a read-out
//! curve, its panels and minima.

use serde_json::{Value, json};

use super::summary::{amp_label, pick};
use crate::ensemble::experiment::{Outcome, ReadoutSpec, Start};
use crate::ensemble::stats::{MINIMUM_SIGMAS, Moments, ReadoutMinimum, readout_minimum};
use crate::protocol::{Phase, ReadoutKind};
use crate::report::{Panel, Series};

const fn ro(from: Start, kind: ReadoutKind, phase: Phase) -> ReadoutSpec {
    ReadoutSpec { from, kind, phase }
}
pub(in crate::report) const PAR_T_IN: ReadoutSpec = ro(Start::T, ReadoutKind::Parallel, Phase::In);
pub(super) const PAR_T_OUT: ReadoutSpec = ro(Start::T, ReadoutKind::Parallel, Phase::Out);
pub(in crate::report) const SEQ_T_IN: ReadoutSpec =
    ro(Start::T, ReadoutKind::Sequential, Phase::In);
pub(super) const SEQ_T_OUT: ReadoutSpec = ro(Start::T, ReadoutKind::Sequential, Phase::Out);
pub(super) const PAR_TP_IN: ReadoutSpec = ro(Start::TPrime, ReadoutKind::Parallel, Phase::In);
pub(super) const PAR_TP_OUT: ReadoutSpec = ro(Start::TPrime, ReadoutKind::Parallel, Phase::Out);
pub(super) const SEQ_TP_IN: ReadoutSpec = ro(Start::TPrime, ReadoutKind::Sequential, Phase::In);
pub(super) const SEQ_TP_OUT: ReadoutSpec = ro(Start::TPrime, ReadoutKind::Sequential, Phase::Out);
pub(super) const PAR_TT_IN: ReadoutSpec = ro(Start::TTilde, ReadoutKind::Parallel, Phase::In);
pub(super) const PAR_TT_OUT: ReadoutSpec = ro(Start::TTilde, ReadoutKind::Parallel, Phase::Out);

/// Mean and variance curves of one read-out, per training amplitude: (d_st, d_m) moments per ε_R
/// of that amplitude's grid ([`crate::ensemble::experiment::ExperimentSpec::readout_grid`]).
pub(super) fn readout_stats(
    o: &Outcome,
    spec: &ReadoutSpec,
) -> Option<Vec<(Vec<Moments>, Vec<Moments>)>> {
    let idx = o.config.needs.readout_index(spec)?;
    Some(
        (0..o.config.amps.len())
            .map(|a| {
                let nr = o.config.readout_grid(a).len();
                let col = |f: fn(&crate::protocol::ReadoutPoint) -> f64| -> Vec<Moments> {
                    (0..nr)
                        .map(|j| {
                            let v: Vec<f64> = o
                                .records
                                .iter()
                                .map(|r| f(&r.amps[a].readouts[idx][j]))
                                .collect();
                            Moments::of(&v)
                        })
                        .collect()
                };
                (col(|p| p.d_st), col(|p| p.d_m))
            })
            .collect(),
    )
}

/// One panel of read-out curves: d_st (or d_m when `mid`) against ε_R, one series per ε_T of
/// `only` (every ε_T when empty) and read-out (dashed when asked), coloured on an ε_T scale with
/// the point ε_R = ε_T marked on the curves that carry the memory, as in the paper's Fig. 2: the
/// in-phase read-outs from T and T̃, the out-of-phase ones from T′ (the last shear direction at
/// T′ is reversed, Fig. 5C). The distance axis names the state read out from.
pub(super) fn readout_panel(
    o: &Outcome,
    name: &str,
    title: &str,
    specs: &[(ReadoutSpec, bool)],
    mid: bool,
    only: &[f64],
) -> Panel {
    let keep = pick(&o.config.amps, only, 0.0015);
    let mut series = Vec::new();
    let mut styles = Vec::new();
    for (spec, dashed) in specs {
        let Some(st) = readout_stats(o, spec) else {
            continue;
        };
        let tag = match (spec.phase, mid) {
            (_, true) => "d_m",
            (Phase::In, _) => "in",
            (Phase::Out, _) => "out",
        };
        let style = match spec.phase {
            Phase::In => "in phase",
            Phase::Out => "out of phase",
        };
        if !styles.iter().any(|(l, _): &(String, bool)| l == style) {
            styles.push((style.to_string(), *dashed));
        }
        for &a in &keep {
            let (dst, dm) = &st[a];
            let m = if mid { dm } else { dst };
            let et = o.config.amps[a];
            let er = o.config.readout_grid(a);
            let y: Vec<f64> = m.iter().map(|x| x.mean).collect();
            let mut s = Series::line(format!("{} {tag}", amp_label(et)), er.clone(), y.clone())
                .with_err(m.iter().map(|x| x.sem).collect())
                .value(et);
            if *dashed {
                s = s.dashed();
            }
            // The mid-cycle distance d_m marks ε_T in either phase (Fig. 5E).
            if (mid || carries_memory(spec))
                && let Some(j) = er.iter().position(|&e| (e - et).abs() < 1e-9)
            {
                s = s.mark(et, y[j]);
            }
            series.push(s);
        }
    }
    if styles.len() < 2 {
        styles.clear();
    }
    Panel {
        name: name.into(),
        title: title.into(),
        xlabel: "eps_R".into(),
        ylabel: if mid { "d_m" } else { "d_st" }.into(),
        x_axis: "ε_R".into(),
        y_axis: distance_axis(specs.first().map_or(Start::T, |(s, _)| s.from), mid).into(),
        series,
        scale: Some("ε_T".into()),
        styles,
        ..Default::default()
    }
}

/// Whether a read-out is in phase with the last shear direction of its start (where the paper
/// finds the memory minimum): in phase from T and T̃, out of phase from T′.
fn carries_memory(spec: &ReadoutSpec) -> bool {
    match spec.from {
        Start::T | Start::TTilde => spec.phase == Phase::In,
        Start::TPrime => spec.phase == Phase::Out,
    }
}

/// The distance axis of a read-out panel, naming the state the read-out starts from.
fn distance_axis(from: Start, mid: bool) -> &'static str {
    match (from, mid) {
        (Start::T, false) => "d_st(R, T)",
        (Start::TPrime, false) => "d_st(R, T′)",
        (Start::TTilde, false) => "d_st(R, T̃)",
        (Start::T, true) => "d_m(T, M)",
        (Start::TPrime, true) => "d_m(T′, M)",
        (Start::TTilde, true) => "d_m(T̃, M)",
    }
}

/// The memory minimum of the mean d_st curve per ε_T (None where the curve has none: no dip
/// [`MINIMUM_SIGMAS`] standard errors deep, docs/model.md §9.2).
pub(in crate::report) fn minima(o: &Outcome, spec: &ReadoutSpec) -> Vec<Option<ReadoutMinimum>> {
    let Some(idx) = o.config.needs.readout_index(spec) else {
        return Vec::new();
    };
    (0..o.config.amps.len())
        .map(|a| {
            readout_minimum(
                &o.config.readout_grid(a),
                &d_st_curves(o, idx, a),
                MINIMUM_SIGMAS,
            )
        })
        .collect()
}

/// The d_st curve of read-out `idx` (an index into the records' read-outs) at training
/// amplitude `a`, one row per glass.
pub(super) fn d_st_curves(o: &Outcome, idx: usize, a: usize) -> Vec<Vec<f64>> {
    o.records
        .iter()
        .map(|r| r.amps[a].readouts[idx].iter().map(|p| p.d_st).collect())
        .collect()
}

/// [`minima`] of several read-outs, as JSON (null where a curve has no memory minimum).
pub(super) fn minima_json(o: &Outcome, specs: &[ReadoutSpec]) -> Value {
    let v: Vec<Value> = specs
        .iter()
        .map(|s| {
            let m = minima(o, s);
            let col = |f: fn(&ReadoutMinimum) -> f64| -> Vec<Option<f64>> {
                m.iter().map(|x| x.as_ref().map(f)).collect()
            };
            json!({"from": s.from.name(), "kind": s.kind, "phase": s.phase,
                   "eps_T": o.config.amps, "eps_R_min": col(|p| p.eps), "d_min": col(|p| p.d),
                   "depth": col(|p| p.depth),
                   "depth_sigmas": col(|p| if p.sigmas.is_finite() { p.sigmas } else { -1.0 }),
                   "criterion_sigmas": MINIMUM_SIGMAS})
        })
        .collect();
    json!(v)
}

/// Mean d_m over ε_R ≤ ε_T, per ε_T (≈ 0 under RPM).
pub(super) fn dm_below(o: &Outcome, spec: &ReadoutSpec) -> Value {
    let Some(st) = readout_stats(o, spec) else {
        return Value::Null;
    };
    let v: Vec<Value> = st
        .iter()
        .enumerate()
        .map(|(a, (_, dm))| {
            let et = o.config.amps[a];
            let er = o.config.readout_grid(a);
            let xs: Vec<f64> = er
                .iter()
                .zip(dm)
                .filter(|(e, _)| **e <= et + 1e-12)
                .map(|(_, m)| m.mean)
                .collect();
            let above: Vec<f64> = er
                .iter()
                .zip(dm)
                .filter(|(e, _)| **e > et + 1e-12)
                .map(|(_, m)| m.mean)
                .collect();
            json!({"eps_T": et, "mean_d_m_below": Moments::of(&xs).mean,
                   "mean_d_m_above": Moments::of(&above).mean})
        })
        .collect();
    json!(v)
}
