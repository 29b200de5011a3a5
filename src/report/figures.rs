//! The figures of the paper as data: for each, what an ensemble must measure ([`needs`]), its
//! default amplitudes, and how its panels (CSV + PNG) and `summary.json` are built from an
//! [`Outcome`].
//!
//! Names follow the paper: fig2 (memory of the training amplitude: regimes, sequential and
//! parallel read-outs, d_min, ε_R^min), fig3 (read-out variance), fig4 (polarization, threshold
//! and strength distributions, the loop), fig5 (directional memory, RPM distances, mid-cycle
//! read-out), fig6 (Preisach prediction against simulation), s1 (V_max), s2 (sequential in/out
//! from T and T′), s3 (parallel from T̃), s4 (sequential mid-cycle read-out).

use std::path::Path;

use serde_json::{Value, json};

use super::{Panel, Series, WriteError, write_json, write_panel};
use crate::ensemble::experiment::{Needs, Outcome, ReadoutSpec, Start};
use crate::ensemble::stats::{Crossing, Moments, crossing_with_ci, readout_minimum};
use crate::observe::Histogram;
use crate::preisach::{Preisach, compare};
use crate::protocol::{CycleClass, Phase, ReadoutKind};

/// Every figure name.
pub const NAMES: [&str; 9] = [
    "fig2", "fig3", "fig4", "fig5", "fig6", "s1", "s2", "s3", "s4",
];

const fn ro(from: Start, kind: ReadoutKind, phase: Phase) -> ReadoutSpec {
    ReadoutSpec { from, kind, phase }
}
const PAR_T_IN: ReadoutSpec = ro(Start::T, ReadoutKind::Parallel, Phase::In);
const PAR_T_OUT: ReadoutSpec = ro(Start::T, ReadoutKind::Parallel, Phase::Out);
const SEQ_T_IN: ReadoutSpec = ro(Start::T, ReadoutKind::Sequential, Phase::In);
const SEQ_T_OUT: ReadoutSpec = ro(Start::T, ReadoutKind::Sequential, Phase::Out);
const PAR_TP_IN: ReadoutSpec = ro(Start::TPrime, ReadoutKind::Parallel, Phase::In);
const PAR_TP_OUT: ReadoutSpec = ro(Start::TPrime, ReadoutKind::Parallel, Phase::Out);
const SEQ_TP_IN: ReadoutSpec = ro(Start::TPrime, ReadoutKind::Sequential, Phase::In);
const SEQ_TP_OUT: ReadoutSpec = ro(Start::TPrime, ReadoutKind::Sequential, Phase::Out);
const PAR_TT_IN: ReadoutSpec = ro(Start::TTilde, ReadoutKind::Parallel, Phase::In);
const PAR_TT_OUT: ReadoutSpec = ro(Start::TTilde, ReadoutKind::Parallel, Phase::Out);

/// What figure `name` needs measured; None for an unknown name.
pub fn needs(name: &str) -> Option<Needs> {
    let n = |readouts: Vec<ReadoutSpec>| Needs {
        readouts,
        ..Default::default()
    };
    Some(match name {
        "fig2" => n(vec![SEQ_T_IN, PAR_T_IN]),
        "fig3" | "s1" => n(vec![PAR_T_IN]),
        "fig4" => Needs {
            means: true,
            histograms: true,
            avalanches: true,
            loop_trace: true,
            ..Default::default()
        },
        "fig5" => Needs {
            rpm: true,
            ..n(vec![PAR_T_IN, PAR_T_OUT, PAR_TP_IN, PAR_TP_OUT])
        },
        "fig6" => Needs {
            histograms: true,
            ..n(vec![PAR_T_IN, PAR_T_OUT])
        },
        "s2" => n(vec![SEQ_T_IN, SEQ_T_OUT, SEQ_TP_IN, SEQ_TP_OUT]),
        "s3" => n(vec![PAR_TT_IN, PAR_TT_OUT]),
        "s4" => n(vec![SEQ_T_OUT]),
        _ => return None,
    })
}

/// Default training amplitudes of figure `name` (the paper's; `quick` thins them).
pub fn default_amps(name: &str, quick: bool) -> Vec<f64> {
    match (name, quick) {
        ("fig6", _) => vec![0.028, 0.03, 0.038, 0.044, 0.05, 0.054, 0.064],
        ("fig5" | "s2" | "s3" | "s4", _) => vec![0.02, 0.03, 0.04, 0.05, 0.06],
        (_, false) => vec![
            0.015, 0.0175, 0.02, 0.0225, 0.025, 0.0275, 0.03, 0.035, 0.04, 0.045, 0.05, 0.055,
            0.06, 0.0625, 0.065, 0.0675, 0.07, 0.0725, 0.075, 0.08, 0.085, 0.09, 0.1, 0.11, 0.12,
        ],
        (_, true) => vec![
            0.015, 0.02, 0.025, 0.03, 0.04, 0.05, 0.06, 0.065, 0.07, 0.075, 0.08, 0.09, 0.1, 0.11,
            0.12,
        ],
    }
}

/// Default read-out amplitudes ε_R.
pub fn default_readout_amps(quick: bool) -> Vec<f64> {
    let (step, n) = if quick { (0.005, 24) } else { (0.0025, 48) };
    (1..=n)
        .map(|k| (k as f64 * step * 1e6).round() / 1e6)
        .collect()
}

fn amp_label(e: f64) -> String {
    format!("εT={e}")
}

/// Fractions of realizations per class at each amplitude.
struct Regimes {
    elastic: Vec<f64>,
    period1: Vec<f64>,
    multi: Vec<f64>,
    cycle: Vec<f64>,
    none: Vec<f64>,
    transient: Vec<Moments>,
    max_period: Vec<usize>,
}

fn regimes(o: &Outcome) -> Regimes {
    let na = o.config.amps.len();
    let n = o.records.len().max(1) as f64;
    let mut r = Regimes {
        elastic: vec![0.0; na],
        period1: vec![0.0; na],
        multi: vec![0.0; na],
        cycle: vec![0.0; na],
        none: vec![0.0; na],
        transient: Vec::new(),
        max_period: vec![0; na],
    };
    for a in 0..na {
        let mut tr = Vec::new();
        for rec in &o.records {
            let x = &rec.amps[a];
            match x.class {
                CycleClass::Elastic => {
                    r.elastic[a] += 1.0;
                    r.period1[a] += 1.0;
                }
                CycleClass::Plastic1 => r.period1[a] += 1.0,
                CycleClass::Multi(_) => r.multi[a] += 1.0,
                CycleClass::None => r.none[a] += 1.0,
            }
            if x.class.is_cycle() {
                r.cycle[a] += 1.0;
                tr.push(x.transient as f64);
                r.max_period[a] = r.max_period[a].max(x.period);
            }
        }
        for v in [
            &mut r.elastic,
            &mut r.period1,
            &mut r.multi,
            &mut r.cycle,
            &mut r.none,
        ] {
            v[a] /= n;
        }
        r.transient.push(Moments::of(&tr));
    }
    r
}

fn binom_err(p: &[f64], n: usize) -> Vec<f64> {
    p.iter()
        .map(|&p| (p * (1.0 - p) / n.max(1) as f64).sqrt())
        .collect()
}

fn crossing_json(c: &Crossing) -> Value {
    json!({"value": c.value, "ci95": [c.lo, c.hi], "resamples": c.resamples,
           "resamples_without_crossing": c.no_crossing})
}

/// ε_hys and ε_irr with bootstrap intervals.
pub fn transitions(o: &Outcome) -> (Crossing, Crossing) {
    let x = &o.config.amps;
    let hit = |f: fn(CycleClass) -> bool| -> Vec<Vec<bool>> {
        o.records
            .iter()
            .map(|r| r.amps.iter().map(|a| f(a.class)).collect())
            .collect()
    };
    let seed = o.config.seed;
    (
        crossing_with_ci(x, &hit(|c| c == CycleClass::Elastic), 2000, seed ^ 1),
        crossing_with_ci(x, &hit(|c| c.is_cycle()), 2000, seed ^ 2),
    )
}

/// The headline numbers every summary carries.
pub fn headline(o: &Outcome) -> Value {
    let (hys, irr) = transitions(o);
    let s: Vec<f64> = o.records.iter().map(|r| r.sigma_ini).collect();
    let m = Moments::of(&s);
    let p = &o.config.params;
    json!({
        "size": p.size,
        "realizations": o.records.len(),
        "cycles": o.config.cycles,
        "seed": o.config.seed,
        "params": p,
        "preparation": o.config.prep,
        "preset": crate::model::Preset::matching(p, &o.config.prep).map(|p| p.name()),
        "amps": o.config.amps,
        "eps_hys": crossing_json(&hys),
        "eps_irr": crossing_json(&irr),
        "sigma_ini": {"mean": m.mean, "sem": m.sem, "ci95": [m.mean - 1.96 * m.sem, m.mean + 1.96 * m.sem]},
        "wall_seconds": o.seconds,
    })
}

/// Mean and variance curves of one read-out, per training amplitude: (d_st, d_m) moments per ε_R.
fn readout_stats(o: &Outcome, spec: &ReadoutSpec) -> Option<Vec<(Vec<Moments>, Vec<Moments>)>> {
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

fn readout_panel(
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

/// Writes figure `name` from `o` into `dir`; returns the summary (also written as summary.json).
pub fn write_figure(name: &str, o: &Outcome, dir: &Path) -> Result<Value, WriteError> {
    let mut summary = headline(o);
    let extra = match name {
        "fig2" => fig2(o, dir)?,
        "fig3" => fig3(o, dir)?,
        "s1" => s1(o, dir)?,
        "fig4" => fig4(o, dir)?,
        "fig5" => fig5(o, dir)?,
        "fig6" => fig6(o, dir)?,
        "s2" => {
            write_panel(
                dir,
                &readout_panel(
                    o,
                    "s2_from_T",
                    "Sequential read-outs from T (in: solid, out: dashed)",
                    &[(SEQ_T_IN, false), (SEQ_T_OUT, true)],
                    false,
                ),
            )?;
            write_panel(
                dir,
                &readout_panel(
                    o,
                    "s2_from_Tprime",
                    "Sequential read-outs from T' (in: solid, out: dashed)",
                    &[(SEQ_TP_IN, false), (SEQ_TP_OUT, true)],
                    false,
                ),
            )?;
            json!({"readout_minima": minima_json(o, &[SEQ_T_IN, SEQ_T_OUT, SEQ_TP_IN, SEQ_TP_OUT])})
        }
        "s3" => {
            write_panel(
                dir,
                &readout_panel(
                    o,
                    "s3_from_Ttilde",
                    "Parallel read-outs from T~ (in: solid, out: dashed)",
                    &[(PAR_TT_IN, false), (PAR_TT_OUT, true)],
                    false,
                ),
            )?;
            json!({"readout_minima": minima_json(o, &[PAR_TT_IN, PAR_TT_OUT])})
        }
        "s4" => {
            write_panel(
                dir,
                &readout_panel(
                    o,
                    "s4_d_st",
                    "Sequential out-of-phase read-out from T: d_st(T,R)",
                    &[(SEQ_T_OUT, false)],
                    false,
                ),
            )?;
            write_panel(
                dir,
                &readout_panel(
                    o,
                    "s4_d_m",
                    "Sequential out-of-phase read-out from T: d_m(T,M)",
                    &[(SEQ_T_OUT, false)],
                    true,
                ),
            )?;
            json!({"d_m_below_eps_T": dm_below(o, &SEQ_T_OUT)})
        }
        _ => {
            return Err(WriteError {
                path: dir.to_path_buf(),
                stage: "choosing the figure",
                source: std::io::Error::new(
                    std::io::ErrorKind::InvalidInput,
                    format!("unknown figure {name}"),
                ),
            });
        }
    };
    if let (Value::Object(m), Value::Object(e)) = (&mut summary, extra) {
        m.insert("figure".into(), json!(name));
        m.extend(e);
    }
    write_json(&dir.join("summary.json"), &summary)?;
    Ok(summary)
}

fn minima(o: &Outcome, spec: &ReadoutSpec) -> Vec<Option<(f64, f64)>> {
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

fn minima_json(o: &Outcome, specs: &[ReadoutSpec]) -> Value {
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
fn dm_below(o: &Outcome, spec: &ReadoutSpec) -> Value {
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

fn fig2(o: &Outcome, dir: &Path) -> Result<Value, WriteError> {
    let x = o.config.amps.clone();
    let n = o.records.len();
    let r = regimes(o);
    let frac = |name: &str, v: &[f64], k: usize| {
        Series::line(name, x.clone(), v.to_vec())
            .with_err(binom_err(v, n))
            .points()
            .colour(k)
    };
    write_panel(
        dir,
        &Panel {
            name: "fig2_regimes".into(),
            title: format!(
                "Limit cycles within {} cycles ({} realizations)",
                o.config.cycles, n
            ),
            xlabel: "eps_T".into(),
            ylabel: "fraction".into(),
            series: vec![
                frac("elastic", &r.elastic, 0),
                frac("period 1", &r.period1, 1),
                frac("multiperiodic", &r.multi, 2),
                frac("any limit cycle", &r.cycle, 3),
                frac("none", &r.none, 4),
            ],
            log_y: false,
        },
    )?;
    write_panel(
        dir,
        &Panel {
            name: "fig2_transient".into(),
            title: "Mean transient of the realizations that reach a limit cycle".into(),
            xlabel: "eps_T".into(),
            ylabel: "cycles".into(),
            series: vec![
                Series::line(
                    "transient",
                    x.clone(),
                    r.transient.iter().map(|m| m.mean.max(0.5)).collect(),
                )
                .points(),
            ],
            log_y: true,
        },
    )?;
    write_panel(
        dir,
        &readout_panel(
            o,
            "fig2A_sequential",
            "A: sequential in-phase read-out from T",
            &[(SEQ_T_IN, false)],
            false,
        ),
    )?;
    write_panel(
        dir,
        &readout_panel(
            o,
            "fig2B_parallel",
            "B: parallel in-phase read-out from T",
            &[(PAR_T_IN, false)],
            false,
        ),
    )?;
    let ms = minima(o, &SEQ_T_IN);
    let mp = minima(o, &PAR_T_IN);
    let col = |m: &[Option<(f64, f64)>], k: usize| -> Vec<f64> {
        m.iter()
            .map(|p| {
                p.map(|p| if k == 0 { p.0 } else { p.1 })
                    .unwrap_or(f64::NAN)
            })
            .collect()
    };
    write_panel(
        dir,
        &Panel {
            name: "fig2C_dmin".into(),
            title: "C: minimum stroboscopic distance".into(),
            xlabel: "eps_T".into(),
            ylabel: "d_min".into(),
            series: vec![
                Series::line("sequential", x.clone(), col(&ms, 1))
                    .points()
                    .colour(0),
                Series::line("parallel", x.clone(), col(&mp, 1))
                    .points()
                    .colour(2),
            ],
            log_y: false,
        },
    )?;
    write_panel(
        dir,
        &Panel {
            name: "fig2D_eps_min".into(),
            title: "D: read-out amplitude at the minimum".into(),
            xlabel: "eps_T".into(),
            ylabel: "eps_R_min".into(),
            series: vec![
                Series::line("sequential", x.clone(), col(&ms, 0))
                    .points()
                    .colour(0),
                Series::line("parallel", x.clone(), col(&mp, 0))
                    .points()
                    .colour(2),
                Series::line("eps_R = eps_T", x.clone(), x.clone())
                    .dashed()
                    .colour(4),
            ],
            log_y: false,
        },
    )?;
    // Regime boundaries as in the paper's background colours.
    let last = |f: &dyn Fn(usize) -> bool| {
        x.iter()
            .enumerate()
            .filter(|(a, _)| f(*a))
            .map(|(_, e)| *e)
            .next_back()
    };
    let all_mono = last(&|a| r.period1[a] == 1.0 && (0..=a).all(|b| r.period1[b] == 1.0));
    let all_cycle = last(&|a| (0..=a).all(|b| r.cycle[b] == 1.0));
    Ok(json!({
        "fractions": {"eps_T": x, "elastic": r.elastic, "period1": r.period1, "multi": r.multi,
                      "limit_cycle": r.cycle, "none": r.none, "max_period": r.max_period,
                      "mean_transient": r.transient.iter().map(|m| m.mean).collect::<Vec<_>>()},
        "largest_eps_T_all_monoperiodic": all_mono,
        "largest_eps_T_all_cyclic": all_cycle,
        "readout_minima": minima_json(o, &[SEQ_T_IN, PAR_T_IN]),
    }))
}

fn variance(o: &Outcome) -> Vec<Vec<f64>> {
    readout_stats(o, &PAR_T_IN)
        .map(|st| {
            st.iter()
                .map(|(d, _)| d.iter().map(|m| m.var).collect())
                .collect()
        })
        .unwrap_or_default()
}

fn fig3(o: &Outcome, dir: &Path) -> Result<Value, WriteError> {
    let v = variance(o);
    let series = v
        .iter()
        .enumerate()
        .map(|(a, y)| {
            Series::line(
                amp_label(o.config.amps[a]),
                o.config.readout_amps.clone(),
                y.clone(),
            )
            .colour(a)
        })
        .collect();
    write_panel(
        dir,
        &Panel {
            name: "fig3_variance".into(),
            title: "Variance of d_st(R,T), parallel in-phase read-out".into(),
            xlabel: "eps_R".into(),
            ylabel: "V".into(),
            series,
            log_y: false,
        },
    )?;
    let (mut best, mut at) = (f64::NEG_INFINITY, (0.0, 0.0));
    for (a, y) in v.iter().enumerate() {
        for (j, &val) in y.iter().enumerate() {
            if val > best {
                best = val;
                at = (o.config.amps[a], o.config.readout_amps[j]);
            }
        }
    }
    Ok(json!({"global_max_variance": best, "at_eps_T": at.0, "at_eps_R": at.1}))
}

fn s1(o: &Outcome, dir: &Path) -> Result<Value, WriteError> {
    let v = variance(o);
    let vmax: Vec<f64> = v
        .iter()
        .map(|y| y.iter().cloned().fold(f64::NEG_INFINITY, f64::max))
        .collect();
    write_panel(
        dir,
        &Panel {
            name: "s1_vmax".into(),
            title: "S1: maximum read-out variance V_max(eps_T)".into(),
            xlabel: "eps_T".into(),
            ylabel: "V_max".into(),
            series: vec![Series::line("V_max", o.config.amps.clone(), vmax.clone()).points()],
            log_y: false,
        },
    )?;
    let k = (0..vmax.len()).max_by(|&a, &b| vmax[a].total_cmp(&vmax[b]));
    Ok(
        json!({"v_max": vmax, "eps_T_at_peak": k.map(|k| o.config.amps[k]), "peak": k.map(|k| vmax[k])}),
    )
}

fn hist_series(name: String, h: &Histogram, k: usize, dashed: bool) -> Series {
    let s = Series::line(name, h.centres(), h.density()).colour(k);
    if dashed { s.dashed() } else { s }
}

fn fig4(o: &Outcome, dir: &Path) -> Result<Value, WriteError> {
    let x = o.config.amps.clone();
    let na = x.len();
    let sigma_ini = Moments::of(&o.records.iter().map(|r| r.sigma_ini).collect::<Vec<_>>()).mean;
    let m = |f: &dyn Fn(&crate::ensemble::experiment::AmpRecord) -> Option<f64>| -> Vec<Moments> {
        (0..na)
            .map(|a| {
                Moments::of(
                    &o.records
                        .iter()
                        .filter_map(|r| f(&r.amps[a]))
                        .collect::<Vec<_>>(),
                )
            })
            .collect()
    };
    let ser = |name: &str, v: &[Moments], k: usize| {
        Series::line(name, x.clone(), v.iter().map(|m| m.mean).collect())
            .with_err(v.iter().map(|m| m.sem).collect())
            .points()
            .colour(k)
    };
    let sp = m(&|a| a.means_t.map(|b| b.sigma_plus));
    let sm = m(&|a| a.means_t.map(|b| b.sigma_minus));
    let xp = m(&|a| a.means_t.map(|b| b.x_plus));
    let xm = m(&|a| a.means_t.map(|b| b.x_minus));
    let st = m(&|a| a.means_t.map(|b| b.stress));
    write_panel(
        dir,
        &Panel {
            name: "fig4B_means".into(),
            title: "B: mean thresholds, strengths and residual stress at T".into(),
            xlabel: "eps_T".into(),
            ylabel: "stress".into(),
            series: vec![
                ser("sigma+", &sp, 0),
                ser("sigma-", &sm, 1),
                ser("x+", &xp, 2),
                ser("x-", &xm, 3),
                ser("Sigma_T", &st, 4),
            ],
            log_y: false,
        },
    )?;
    let hard = m(&|a| a.means_t.map(|b| b.sigma_mean() - sigma_ini));
    let ds = m(&|a| a.means_t.map(|b| b.delta_sigma()));
    let dx = m(&|a| a.means_t.map(|b| b.delta_x()));
    write_panel(
        dir,
        &Panel {
            name: "fig4C_polarization".into(),
            title: "C: hardening and polarization at T".into(),
            xlabel: "eps_T".into(),
            ylabel: "stress".into(),
            series: vec![
                ser("mean sigma - sigma_ini", &hard, 0),
                ser("delta sigma", &ds, 2),
                ser("delta x", &dx, 4),
            ],
            log_y: false,
        },
    )?;
    let hs = |f: &dyn Fn(&crate::ensemble::experiment::Pool) -> Option<Histogram>,
              dashed: bool,
              tag: &str|
     -> Vec<Series> {
        o.pools
            .iter()
            .enumerate()
            .filter_map(|(a, p)| {
                f(p).map(|h| hist_series(format!("{} {tag}", amp_label(x[a])), &h, a, dashed))
            })
            .collect()
    };
    let panels: [(&str, &str, &str, Vec<Series>); 5] = [
        (
            "fig4D_sigma_plus",
            "D: forward thresholds at T",
            "sigma+",
            hs(
                &|p| p.hist_t.as_ref().map(|h| h.sigma_plus.clone()),
                false,
                "T",
            ),
        ),
        (
            "fig4D_inset_sigma_minus",
            "D inset: backward thresholds at T",
            "sigma-",
            hs(
                &|p| p.hist_t.as_ref().map(|h| h.sigma_minus.clone()),
                false,
                "T",
            ),
        ),
        (
            "fig4E_x_plus",
            "E: forward strengths at T (solid) and T' (dashed)",
            "x+",
            [
                hs(&|p| p.hist_t.as_ref().map(|h| h.x_plus.clone()), false, "T"),
                hs(
                    &|p| p.hist_tp.as_ref().map(|h| h.x_plus.clone()),
                    true,
                    "T'",
                ),
            ]
            .concat(),
        ),
        (
            "fig4F_x_minus",
            "F: backward strengths at T (solid) and T' (dashed)",
            "x-",
            [
                hs(
                    &|p| p.hist_t.as_ref().map(|h| h.x_minus.clone()),
                    false,
                    "T",
                ),
                hs(
                    &|p| p.hist_tp.as_ref().map(|h| h.x_minus.clone()),
                    true,
                    "T'",
                ),
            ]
            .concat(),
        ),
        (
            "fig4_avalanches",
            "Avalanche sizes over one cycle at T",
            "size",
            o.pools
                .iter()
                .enumerate()
                .filter_map(|(a, p)| {
                    p.avalanches.as_ref().map(|s| {
                        let d = s.density();
                        Series::line(
                            amp_label(x[a]),
                            d.iter().map(|p| p.0.log10()).collect(),
                            d.iter().map(|p| p.1).collect(),
                        )
                        .points()
                        .colour(a)
                    })
                })
                .collect(),
        ),
    ];
    for (name, title, xl, series) in panels {
        let log_y = name == "fig4_avalanches";
        write_panel(
            dir,
            &Panel {
                name: name.into(),
                title: title.into(),
                xlabel: if log_y {
                    "log10 size".into()
                } else {
                    xl.into()
                },
                ylabel: if log_y {
                    "P(size)".into()
                } else {
                    "density".into()
                },
                series,
                log_y,
            },
        )?;
    }
    if let Some(loops) = o.records.first().and_then(|r| r.loops.as_ref()) {
        let series = loops
            .iter()
            .enumerate()
            .map(|(a, l)| {
                Series::line(
                    amp_label(x[a]),
                    l.points.iter().map(|p| p.0).collect(),
                    l.points.iter().map(|p| p.1).collect(),
                )
                .colour(a)
            })
            .collect();
        write_panel(
            dir,
            &Panel {
                name: "fig4A_loop".into(),
                title: "A: stress-strain loop from T (realization 0)".into(),
                xlabel: "strain".into(),
                ylabel: "Sigma".into(),
                series,
                log_y: false,
            },
        )?;
    }
    // The gap in x-[T] below x_T = 2 eps_T, and the parity x±[T] ~ x∓[T'].
    let gaps: Vec<Value> = o.pools.iter().enumerate().filter_map(|(a, p)| {
        let (t, tp) = (p.hist_t.as_ref()?, p.hist_tp.as_ref()?);
        Some(json!({"eps_T": x[a], "P_xminus_T_below_2epsT": t.x_minus.cdf(2.0 * x[a]),
                    "P_xplus_T_below_2epsT": t.x_plus.cdf(2.0 * x[a]),
                    "P_xplus_Tprime_below_2epsT": tp.x_plus.cdf(2.0 * x[a]),
                    "parity_mean_gap": (mean_of(&t.x_plus) - mean_of(&tp.x_minus)).abs() + (mean_of(&t.x_minus) - mean_of(&tp.x_plus)).abs()}))
    }).collect();
    let kpeak = (0..na).max_by(|&a, &b| hard[a].mean.total_cmp(&hard[b].mean));
    Ok(
        json!({"sigma_ini_mean": sigma_ini, "hardening_peak_eps_T": kpeak.map(|k| x[k]),
              "gap": gaps, "Sigma_T": st.iter().map(|m| m.mean).collect::<Vec<_>>()}),
    )
}

fn mean_of(h: &Histogram) -> f64 {
    let c = h.centres();
    let t = h.counts.iter().sum::<u64>().max(1) as f64;
    h.counts
        .iter()
        .zip(&c)
        .map(|(&n, &x)| n as f64 * x)
        .sum::<f64>()
        / t
}

fn fig5(o: &Outcome, dir: &Path) -> Result<Value, WriteError> {
    write_panel(
        dir,
        &readout_panel(
            o,
            "fig5B_from_T",
            "B: parallel read-outs from T (in: solid, out: dashed)",
            &[(PAR_T_IN, false), (PAR_T_OUT, true)],
            false,
        ),
    )?;
    write_panel(
        dir,
        &readout_panel(
            o,
            "fig5C_from_Tprime",
            "C: parallel read-outs from T' (in: solid, out: dashed)",
            &[(PAR_TP_IN, false), (PAR_TP_OUT, true)],
            false,
        ),
    )?;
    write_panel(
        dir,
        &readout_panel(
            o,
            "fig5E_d_m",
            "E: out-of-phase read-out from T, mid-cycle distance d_m(T,M)",
            &[(PAR_T_OUT, false)],
            true,
        ),
    )?;
    let x = o.config.amps.clone();
    let na = x.len();
    type Get = fn(&crate::protocol::RpmDistances) -> f64;
    let getters: [(&str, Get); 6] = [
        ("d(T,T')", |d| d.t_tp),
        ("d(X,Y)", |d| d.x_y),
        ("d(X,X')", |d| d.x_xp),
        ("d(Y,Y')", |d| d.y_yp),
        ("d(X,T'')", |d| d.x_tpp),
        ("d(Y,T')", |d| d.y_tp),
    ];
    let mut series = Vec::new();
    let mut js = serde_json::Map::new();
    for (k, (name, g)) in getters.iter().enumerate() {
        let m: Vec<Moments> = (0..na)
            .map(|a| {
                Moments::of(
                    &o.records
                        .iter()
                        .filter_map(|r| r.amps[a].rpm.as_ref().map(g))
                        .collect::<Vec<_>>(),
                )
            })
            .collect();
        js.insert(
            (*name).into(),
            json!(m.iter().map(|m| m.mean).collect::<Vec<_>>()),
        );
        series.push(
            Series::line(*name, x.clone(), m.iter().map(|m| m.mean).collect())
                .with_err(m.iter().map(|m| m.sem).collect())
                .points()
                .colour(k),
        );
    }
    write_panel(
        dir,
        &Panel {
            name: "fig5D_rpm".into(),
            title: "D: cycle widths, heights and return-point memory".into(),
            xlabel: "eps_T".into(),
            ylabel: "distance".into(),
            series,
            log_y: false,
        },
    )?;
    Ok(
        json!({"rpm": js, "eps_T": x, "d_m_below_eps_T": dm_below(o, &PAR_T_OUT),
              "readout_minima": minima_json(o, &[PAR_T_IN, PAR_T_OUT, PAR_TP_IN, PAR_TP_OUT])}),
    )
}

fn fig6(o: &Outcome, dir: &Path) -> Result<Value, WriteError> {
    let er = o.config.readout_amps.clone();
    let mut errors = Vec::new();
    for (spec, tag, title) in [
        (
            PAR_T_OUT,
            "A_out",
            "A: out-of-phase read-out: simulation (solid), Preisach prediction (dashed)",
        ),
        (
            PAR_T_IN,
            "B_in",
            "B: in-phase read-out: simulation (solid), Preisach prediction (dashed)",
        ),
    ] {
        let Some(st) = readout_stats(o, &spec) else {
            continue;
        };
        let mut series = Vec::new();
        for (a, (d, _)) in st.iter().enumerate() {
            let Some(h) = o.pools[a].hist_t.as_ref() else {
                continue;
            };
            let et = o.config.amps[a];
            let p = Preisach::new(&h.x_plus, et);
            let pred: Vec<f64> = er.iter().map(|&e| p.d_st(e, spec.phase)).collect();
            let sim: Vec<f64> = d.iter().map(|m| m.mean).collect();
            errors.push(compare(et, spec.phase, &er, &sim, &pred));
            series.push(
                Series::line(format!("{} sim", amp_label(et)), er.clone(), sim)
                    .with_err(d.iter().map(|m| m.sem).collect())
                    .colour(a),
            );
            series.push(
                Series::line(format!("{} Preisach", amp_label(et)), er.clone(), pred)
                    .dashed()
                    .colour(a),
            );
        }
        write_panel(
            dir,
            &Panel {
                name: format!("fig6{tag}"),
                title: title.into(),
                xlabel: "eps_R".into(),
                ylabel: "d_st".into(),
                series,
                log_y: false,
            },
        )?;
    }
    let by = |ph: Phase, below: bool| -> Vec<f64> {
        errors
            .iter()
            .filter(|e| e.phase == ph)
            .map(|e| if below { e.rms_below } else { e.rms })
            .collect()
    };
    let x: Vec<f64> = errors
        .iter()
        .filter(|e| e.phase == Phase::Out)
        .map(|e| e.eps_t)
        .collect();
    write_panel(
        dir,
        &Panel {
            name: "fig6_error".into(),
            title: "RMS error of the Preisach prediction".into(),
            xlabel: "eps_T".into(),
            ylabel: "rms error".into(),
            series: vec![
                Series::line("out, all eps_R", x.clone(), by(Phase::Out, false))
                    .points()
                    .colour(0),
                Series::line("out, eps_R <= eps_T", x.clone(), by(Phase::Out, true))
                    .points()
                    .dashed()
                    .colour(0),
                Series::line("in, all eps_R", x.clone(), by(Phase::In, false))
                    .points()
                    .colour(3),
                Series::line("in, eps_R <= eps_T", x.clone(), by(Phase::In, true))
                    .points()
                    .dashed()
                    .colour(3),
            ],
            log_y: false,
        },
    )?;
    Ok(json!({"preisach_error": errors}))
}

/// Class fractions per amplitude (for tables): elastic, period 1, multiperiodic, any cycle, none.
pub fn class_fractions(o: &Outcome) -> Value {
    let r = regimes(o);
    json!({"eps_T": o.config.amps, "elastic": r.elastic, "period1": r.period1, "multi": r.multi,
           "limit_cycle": r.cycle, "none": r.none,
           "mean_transient": r.transient.iter().map(|m| m.mean).collect::<Vec<_>>()})
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ensemble::Shard;
    use crate::ensemble::experiment::{Config, run_experiment};
    use crate::model::{ModelParams, Preparation};

    #[test]
    fn every_figure_writes_its_panels_and_summary() {
        let mut needs = Needs::default();
        for n in NAMES {
            needs = needs.union(&super::needs(n).unwrap());
        }
        let cfg = Config {
            params: ModelParams::with_size(8),
            prep: Preparation::POORLY_AGED,
            seed: 5,
            realizations: 4,
            cycles: 100,
            amps: vec![0.02, 0.04],
            readout_amps: vec![0.01, 0.02, 0.03, 0.04, 0.05],
            needs,
        };
        let o = run_experiment(&cfg, Shard::WHOLE, false).unwrap();
        let d = tempfile::tempdir().unwrap();
        for n in NAMES {
            let dir = d.path().join(n);
            std::fs::create_dir_all(&dir).unwrap();
            let s = write_figure(n, &o, &dir).unwrap();
            assert!(s["eps_hys"].get("value").is_some() && s["sigma_ini"]["mean"].is_number());
            let files: Vec<String> = std::fs::read_dir(&dir)
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect();
            let csv = files.iter().filter(|f| f.ends_with(".csv")).count();
            let png = files.iter().filter(|f| f.ends_with(".png")).count();
            assert!(csv >= 1 && csv == png, "{n}: {files:?}");
            assert!(files.contains(&"summary.json".to_string()));
            for f in files.iter().filter(|f| f.ends_with(".csv")) {
                let txt = std::fs::read_to_string(dir.join(f)).unwrap();
                assert!(txt.lines().count() > 1, "{n}/{f} has no data");
            }
        }
        assert!(write_figure("fig9", &o, d.path()).is_err());
    }

    #[test]
    fn readout_grid_and_needs() {
        let g = default_readout_amps(true);
        assert_eq!((g[0], *g.last().unwrap()), (0.005, 0.12));
        assert!(needs("fig5").unwrap().rpm);
        assert!(needs("nope").is_none());
    }
}
