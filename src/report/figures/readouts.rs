//! The read-outs the figures draw: their specifications, the ensemble statistics of a read-out
//! curve, its panels and minima.

use serde_json::{Value, json};

use super::summary::amp_label;
use crate::ensemble::experiment::{Outcome, ReadoutSpec, Start};
use crate::ensemble::stats::{Moments, readout_minimum};
use crate::protocol::{Phase, ReadoutKind};
use crate::report::{Panel, Series};

const fn ro(from: Start, kind: ReadoutKind, phase: Phase) -> ReadoutSpec {
    ReadoutSpec { from, kind, phase }
}
pub(super) const PAR_T_IN: ReadoutSpec = ro(Start::T, ReadoutKind::Parallel, Phase::In);
pub(super) const PAR_T_OUT: ReadoutSpec = ro(Start::T, ReadoutKind::Parallel, Phase::Out);
pub(super) const SEQ_T_IN: ReadoutSpec = ro(Start::T, ReadoutKind::Sequential, Phase::In);
pub(super) const SEQ_T_OUT: ReadoutSpec = ro(Start::T, ReadoutKind::Sequential, Phase::Out);
pub(super) const PAR_TP_IN: ReadoutSpec = ro(Start::TPrime, ReadoutKind::Parallel, Phase::In);
pub(super) const PAR_TP_OUT: ReadoutSpec = ro(Start::TPrime, ReadoutKind::Parallel, Phase::Out);
pub(super) const SEQ_TP_IN: ReadoutSpec = ro(Start::TPrime, ReadoutKind::Sequential, Phase::In);
pub(super) const SEQ_TP_OUT: ReadoutSpec = ro(Start::TPrime, ReadoutKind::Sequential, Phase::Out);
pub(super) const PAR_TT_IN: ReadoutSpec = ro(Start::TTilde, ReadoutKind::Parallel, Phase::In);
pub(super) const PAR_TT_OUT: ReadoutSpec = ro(Start::TTilde, ReadoutKind::Parallel, Phase::Out);

/// Mean and variance curves of one read-out, per training amplitude: (d_st, d_m) moments per ε_R.
pub(super) fn readout_stats(
    o: &Outcome,
    spec: &ReadoutSpec,
) -> Option<Vec<(Vec<Moments>, Vec<Moments>)>> {
    let idx = o.config.needs.readout_index(spec)?;
    let nr = o.config.readout_amps.len();
    Some(
        (0..o.config.amps.len())
            .map(|a| {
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

/// One panel of read-out curves: d_st (or d_m when `mid`) against ε_R, one series per ε_T and
/// read-out (dashed when asked).
pub(super) fn readout_panel(
    o: &Outcome,
    name: &str,
    title: &str,
    specs: &[(ReadoutSpec, bool)],
    mid: bool,
) -> Panel {
    let er = o.config.readout_amps.clone();
    let mut series = Vec::new();
    for (spec, dashed) in specs {
        let Some(st) = readout_stats(o, spec) else {
            continue;
        };
        for (a, (dst, dm)) in st.iter().enumerate() {
            let m = if mid { dm } else { dst };
            let tag = match (spec.phase, mid) {
                (_, true) => "d_m",
                (Phase::In, _) => "in",
                (Phase::Out, _) => "out",
            };
            let mut s = Series::line(
                format!("{} {tag}", amp_label(o.config.amps[a])),
                er.clone(),
                m.iter().map(|x| x.mean).collect(),
            )
            .with_err(m.iter().map(|x| x.sem).collect())
            .colour(a);
            if *dashed {
                s = s.dashed();
            }
            series.push(s);
        }
    }
    Panel {
        name: name.into(),
        title: title.into(),
        xlabel: "eps_R".into(),
        ylabel: if mid { "d_m" } else { "d_st" }.into(),
        series,
        log_y: false,
    }
}

/// The minimum (ε_R^min, d_min) of the mean d_st curve per ε_T.
pub(super) fn minima(o: &Outcome, spec: &ReadoutSpec) -> Vec<Option<(f64, f64)>> {
    readout_stats(o, spec)
        .map(|st| {
            st.iter()
                .map(|(d, _)| {
                    let y: Vec<f64> = d.iter().map(|m| m.mean).collect();
                    readout_minimum(&o.config.readout_amps, &y)
                })
                .collect()
        })
        .unwrap_or_default()
}

/// [`minima`] of several read-outs, as JSON.
pub(super) fn minima_json(o: &Outcome, specs: &[ReadoutSpec]) -> Value {
    let v: Vec<Value> = specs
        .iter()
        .map(|s| {
            let m = minima(o, s);
            json!({"from": s.from.name(), "kind": s.kind, "phase": s.phase,
                   "eps_T": o.config.amps, "eps_R_min": m.iter().map(|x| x.map(|p| p.0)).collect::<Vec<_>>(),
                   "d_min": m.iter().map(|x| x.map(|p| p.1)).collect::<Vec<_>>()})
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
            let xs: Vec<f64> = o
                .config
                .readout_amps
                .iter()
                .zip(dm)
                .filter(|(e, _)| **e <= et + 1e-12)
                .map(|(_, m)| m.mean)
                .collect();
            let above: Vec<f64> = o
                .config
                .readout_amps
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
