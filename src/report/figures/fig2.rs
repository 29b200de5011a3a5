//! Fig. 2: memory of the training amplitude. The regimes (fractions of elastic, period-1,
//! multiperiodic and no limit cycles against ε_T, and the mean transient), the sequential (A) and
//! parallel (B) in-phase read-outs from T, and the depth d_min (C) and position ε_R^min (D) of
//! their minimum.

use std::path::Path;

use serde_json::{Value, json};

use super::readouts::{PAR_T_IN, SEQ_T_IN, minima, minima_json, readout_panel};
use super::summary::{Regimes, binom_err, regime_bands, regimes};
use super::{Figure, Outcome, WriteError, full_range};
use crate::ensemble::experiment::{Needs, ReadoutSpec};
use crate::ensemble::stats::ReadoutMinimum;
use crate::report::plot::draw_grid_png;
use crate::report::{Panel, Series, write_panel};

/// The figure.
pub(super) const FIGURE: Figure = Figure {
    name: "fig2",
    needs,
    amps: full_range,
    write,
};

fn needs() -> Needs {
    Needs {
        readouts: vec![SEQ_T_IN, PAR_T_IN],
        ..Default::default()
    }
}

/// The paper's Fig. 2A and B show the read-outs of ε_T = 0.02 to 0.085.
const PAPER_RANGE: (f64, f64) = (0.02, 0.085);

fn write(o: &Outcome, dir: &Path) -> Result<Value, WriteError> {
    let r = regimes(o);
    write_panel(dir, &regimes_panel(o, &r))?;
    write_panel(dir, &transient_panel(o, &r))?;
    let a = readouts_panel(o, SEQ_T_IN, "fig2A_sequential", "A: sequential read-out");
    let b = readouts_panel(o, PAR_T_IN, "fig2B_parallel", "B: parallel read-out");
    let ms = minima(o, &SEQ_T_IN);
    let mp = minima(o, &PAR_T_IN);
    let c = dmin_panel(o, &ms, &mp);
    let d = eps_min_panel(o, &ms, &mp);
    for p in [&a, &b, &c, &d] {
        write_panel(dir, p)?;
    }
    draw_grid_png(
        &dir.join("fig2.png"),
        "Fig. 2: memory of the training amplitude (read-outs from T, in phase)",
        &[&a, &b, &c, &d],
        2,
    )?;
    Ok(summary(o, &r))
}

/// The class fractions against ε_T, with binomial errors, on the regime bands.
fn regimes_panel(o: &Outcome, r: &Regimes) -> Panel {
    let x = o.config.amps.clone();
    let n = o.records.len();
    let frac = |name: &str, v: &[f64], k: usize| {
        Series::line(name, x.clone(), v.to_vec())
            .with_err(binom_err(v, n))
            .points()
            .colour(k)
    };
    Panel {
        name: "fig2_regimes".into(),
        title: format!(
            "Limit cycles within {} cycles ({} realizations)",
            o.config.cycles, n
        ),
        xlabel: "eps_T".into(),
        ylabel: "fraction".into(),
        x_axis: "ε_T".into(),
        y_axis: "fraction of realizations".into(),
        series: vec![
            frac("elastic", &r.elastic, 0),
            frac("period 1", &r.period1, 1),
            frac("multiperiodic", &r.multi, 2),
            frac("any limit cycle", &r.cycle, 3),
            frac("none", &r.none, 4),
        ],
        bands: regime_bands(o),
        ..Default::default()
    }
}

/// The mean transient of the glasses that reach a cycle (log scale).
fn transient_panel(o: &Outcome, r: &Regimes) -> Panel {
    Panel {
        name: "fig2_transient".into(),
        title: "Mean transient of the realizations that reach a limit cycle".into(),
        xlabel: "eps_T".into(),
        ylabel: "cycles".into(),
        x_axis: "ε_T".into(),
        y_axis: "transient (cycles)".into(),
        series: vec![
            Series::line(
                "transient",
                o.config.amps.clone(),
                r.transient.iter().map(|m| m.mean.max(0.5)).collect(),
            )
            .points(),
        ],
        log_y: true,
        bands: regime_bands(o),
        ..Default::default()
    }
}

/// Panel A or B: the in-phase read-outs from T of the paper's range of ε_T.
fn readouts_panel(o: &Outcome, spec: ReadoutSpec, name: &str, title: &str) -> Panel {
    let shown: Vec<f64> = o
        .config
        .amps
        .iter()
        .copied()
        .filter(|&e| e >= PAPER_RANGE.0 - 1e-9 && e <= PAPER_RANGE.1 + 1e-9)
        .collect();
    readout_panel(o, name, title, &[(spec, false)], false, &shown)
}

/// ε_R^min (k = 0) or d^min (k = 1) per ε_T; NaN where a curve has no memory minimum
/// (docs/model.md §9.2), so nothing is drawn there.
fn column(m: &[Option<ReadoutMinimum>], k: usize) -> Vec<f64> {
    m.iter()
        .map(|p| {
            p.map(|p| if k == 0 { p.eps } else { p.d })
                .unwrap_or(f64::NAN)
        })
        .collect()
}

/// Panel C: the depth d_st^min of the memory minimum.
fn dmin_panel(o: &Outcome, ms: &[Option<ReadoutMinimum>], mp: &[Option<ReadoutMinimum>]) -> Panel {
    let x = o.config.amps.clone();
    Panel {
        name: "fig2C_dmin".into(),
        title: "C: depth of the read-out minimum".into(),
        xlabel: "eps_T".into(),
        ylabel: "d_min".into(),
        x_axis: "ε_T".into(),
        y_axis: "d_st^min".into(),
        series: vec![
            Series::line("sequential", x.clone(), column(ms, 1))
                .points()
                .colour(0),
            Series::line("parallel", x, column(mp, 1))
                .points()
                .colour(1),
        ],
        bands: regime_bands(o),
        ..Default::default()
    }
}

/// Panel D: where the memory minimum lies, against the guide ε_R^min = ε_T.
fn eps_min_panel(
    o: &Outcome,
    ms: &[Option<ReadoutMinimum>],
    mp: &[Option<ReadoutMinimum>],
) -> Panel {
    let x = o.config.amps.clone();
    Panel {
        name: "fig2D_eps_min".into(),
        title: "D: read-out amplitude at the minimum".into(),
        xlabel: "eps_T".into(),
        ylabel: "eps_R_min".into(),
        x_axis: "ε_T".into(),
        y_axis: "ε_R^min".into(),
        series: vec![
            Series::line("sequential", x.clone(), column(ms, 0))
                .points()
                .colour(0),
            Series::line("parallel", x.clone(), column(mp, 0))
                .points()
                .colour(1),
            Series::line("ε_R^min = ε_T", x.clone(), x)
                .dashed()
                .colour(6),
        ],
        bands: regime_bands(o),
        ..Default::default()
    }
}

/// The figure's summary entries: the fractions, the regime boundaries as in the paper's
/// background colours, and the minima.
fn summary(o: &Outcome, r: &Regimes) -> Value {
    let x = &o.config.amps;
    let last = |f: &dyn Fn(usize) -> bool| {
        x.iter()
            .enumerate()
            .filter(|(a, _)| f(*a))
            .map(|(_, e)| *e)
            .next_back()
    };
    let all_mono = last(&|a| r.period1[a] == 1.0 && (0..=a).all(|b| r.period1[b] == 1.0));
    let all_cycle = last(&|a| (0..=a).all(|b| r.cycle[b] == 1.0));
    json!({
        "fractions": {"eps_T": x, "elastic": r.elastic, "period1": r.period1, "multi": r.multi,
                      "limit_cycle": r.cycle, "none": r.none, "max_period": r.max_period,
                      "mean_transient": r.transient.iter().map(|m| m.mean).collect::<Vec<_>>()},
        "largest_eps_T_all_monoperiodic": all_mono,
        "largest_eps_T_all_cyclic": all_cycle,
        "readout_minima": minima_json(o, &[SEQ_T_IN, PAR_T_IN]),
    })
}
