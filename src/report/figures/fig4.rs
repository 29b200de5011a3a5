//! Fig. 4: what training does to the glass. The stress–strain loop from T (A), the mean
//! thresholds, strengths and residual stress at T (B), hardening and polarization (C), the
//! distributions of σ⁺ (D, σ⁻ in the inset), x⁺ (E) and x⁻ (F) at T and T′, and the avalanche
//! sizes over one cycle.

use std::path::Path;

use serde_json::{Value, json};

use super::summary::{amp_label, pick, regime_bands};
use super::{Figure, Outcome, WriteError, full_range};
use crate::ensemble::experiment::{Needs, Pool};
use crate::ensemble::stats::Moments;
use crate::observe::{BranchMeans, Histogram, StateHistograms};
use crate::report::plot::draw_grid_png;
use crate::report::{Panel, Series, write_panel};

/// The figure.
pub(super) const FIGURE: Figure = Figure {
    name: "fig4",
    needs,
    amps: full_range,
    write,
};

fn needs() -> Needs {
    Needs {
        means: true,
        histograms: true,
        avalanches: true,
        loop_trace: true,
        ..Default::default()
    }
}

/// The training amplitudes of the paper's Fig. 4D (its distributions; E and F draw the same).
const PAPER_D: [f64; 5] = [0.03, 0.04, 0.05, 0.06, 0.08];

fn write(o: &Outcome, dir: &Path) -> Result<Value, WriteError> {
    let c = Cells::of(o);
    let shown = pick(&o.config.amps, &PAPER_D, 0.0015);
    let b = means_panel(o, &c);
    let cp = polarization_panel(o, &c);
    let (d, d_in) = threshold_panels(o, &shown);
    let e = strength_panel(o, &shown, Which::T, true);
    let e_in = strength_panel(o, &shown, Which::T, false);
    let f = strength_panel(o, &shown, Which::TPrime, false);
    let f_in = strength_panel(o, &shown, Which::TPrime, true);
    let aval = avalanche_panel(o, &shown);
    for p in [&b, &cp, &d, &d_in, &e, &e_in, &f, &f_in, &aval] {
        write_panel(dir, p)?;
    }
    let mut grid: Vec<&Panel> = Vec::new();
    let a = loop_panel(o, &shown);
    if let Some(a) = &a {
        write_panel(dir, a)?;
        grid.push(a);
    } else {
        grid.push(&aval);
    }
    grid.extend([&b, &cp, &d, &e, &f, &d_in, &e_in, &f_in]);
    draw_grid_png(
        &dir.join("fig4.png"),
        "Fig. 4: training-induced anisotropy and parity (insets in the bottom row)",
        &grid,
        3,
    )?;
    Ok(summary(o, &c))
}

/// Cell averages over the glasses at T, per ε_T.
struct Cells {
    sigma_ini: f64,
    sigma_plus: Vec<Moments>,
    sigma_minus: Vec<Moments>,
    x_plus: Vec<Moments>,
    x_minus: Vec<Moments>,
    stress: Vec<Moments>,
    hardening: Vec<Moments>,
    delta_sigma: Vec<Moments>,
    delta_x: Vec<Moments>,
}

impl Cells {
    fn of(o: &Outcome) -> Cells {
        let m = |f: &dyn Fn(&BranchMeans) -> f64| -> Vec<Moments> {
            (0..o.config.amps.len())
                .map(|a| {
                    Moments::of(
                        &o.records
                            .iter()
                            .filter_map(|r| r.amps[a].means_t.as_ref().map(f))
                            .collect::<Vec<_>>(),
                    )
                })
                .collect()
        };
        let sigma_ini =
            Moments::of(&o.records.iter().map(|r| r.sigma_ini).collect::<Vec<_>>()).mean;
        Cells {
            sigma_ini,
            sigma_plus: m(&|b| b.sigma_plus),
            sigma_minus: m(&|b| b.sigma_minus),
            x_plus: m(&|b| b.x_plus),
            x_minus: m(&|b| b.x_minus),
            stress: m(&|b| b.stress),
            hardening: m(&|b| b.sigma_mean() - sigma_ini),
            delta_sigma: m(&|b| b.delta_sigma()),
            delta_x: m(&|b| b.delta_x()),
        }
    }
}

/// A series of means against ε_T with their standard errors.
fn means_series(o: &Outcome, name: &str, v: &[Moments], k: usize) -> Series {
    Series::line(
        name,
        o.config.amps.clone(),
        v.iter().map(|m| m.mean).collect(),
    )
    .with_err(v.iter().map(|m| m.sem).collect())
    .points()
    .colour(k)
}

/// Panel B: the mean thresholds, strengths and residual stress at T.
fn means_panel(o: &Outcome, c: &Cells) -> Panel {
    Panel {
        name: "fig4B_means".into(),
        title: "B: mean thresholds, strengths and residual stress at T".into(),
        xlabel: "eps_T".into(),
        ylabel: "stress".into(),
        x_axis: "ε_T".into(),
        y_axis: "stress (units of μ)".into(),
        series: vec![
            means_series(o, "⟨σ⁺⟩", &c.sigma_plus, 0),
            means_series(o, "⟨σ⁻⟩", &c.sigma_minus, 1),
            means_series(o, "⟨x⁺⟩", &c.x_plus, 2),
            means_series(o, "⟨x⁻⟩", &c.x_minus, 3),
            means_series(o, "Σ_T", &c.stress, 4),
        ],
        bands: regime_bands(o),
        ..Default::default()
    }
}

/// Panel C: hardening and polarization at T, with Σ_T as the reference scale.
fn polarization_panel(o: &Outcome, c: &Cells) -> Panel {
    Panel {
        name: "fig4C_polarization".into(),
        title: "C: hardening and polarization at T".into(),
        xlabel: "eps_T".into(),
        ylabel: "stress".into(),
        x_axis: "ε_T".into(),
        y_axis: "stress (units of μ)".into(),
        series: vec![
            means_series(o, "⟨σ±⟩ − σ_ini", &c.hardening, 0),
            means_series(o, "⟨δσ±⟩", &c.delta_sigma, 1),
            means_series(o, "⟨δx±⟩", &c.delta_x, 2),
            means_series(o, "Σ_T", &c.stress, 4),
        ],
        bands: regime_bands(o),
        ..Default::default()
    }
}

/// The pooled histograms `f` of the drawn amplitudes, coloured by ε_T.
fn histograms(
    o: &Outcome,
    shown: &[usize],
    tag: &str,
    f: &dyn Fn(&Pool) -> Option<Histogram>,
) -> Vec<Series> {
    shown
        .iter()
        .filter_map(|&a| {
            f(&o.pools[a]).map(|h| {
                let e = o.config.amps[a];
                Series::line(format!("{} {tag}", amp_label(e)), h.centres(), h.density()).value(e)
            })
        })
        .collect()
}

/// A distribution panel on the ε_T colour scale.
fn distribution(name: &str, title: &str, col: &str, axis: &str, series: Vec<Series>) -> Panel {
    Panel {
        name: name.into(),
        title: title.into(),
        xlabel: col.into(),
        ylabel: "density".into(),
        x_axis: axis.into(),
        y_axis: "density".into(),
        series,
        scale: Some("ε_T".into()),
        ..Default::default()
    }
}

/// Panel D and its inset: the thresholds σ⁺ and σ⁻ at T, over the a priori Weibull law of the
/// thresholds and the distribution of the prepared, untrained glass (its ℓ = 0 thresholds, the
/// paper's σ_ini their mean) as references.
fn threshold_panels(o: &Outcome, shown: &[usize]) -> (Panel, Panel) {
    let (kappa, lambda) = (o.config.params.kappa, o.config.params.lambda);
    let xs: Vec<f64> = (0..=200).map(|k| k as f64 * 0.003).collect();
    let ys = xs
        .iter()
        .map(|&v| {
            let u = v / lambda;
            kappa / lambda * u.powf(kappa - 1.0) * (-u.powf(kappa)).exp()
        })
        .collect();
    let weibull = Series::line("Weibull", xs, ys)
        .rgb((110, 110, 110))
        .dashed();
    let untrained = |f: fn(&StateHistograms) -> &Histogram| {
        o.pools.first().and_then(|p| p.hist_ini.as_ref()).map(|h| {
            let h = f(h);
            Series::line("untrained", h.centres(), h.density()).rgb((0, 0, 0))
        })
    };
    let styles = |with_ini: bool| {
        let mut s = vec![("a priori Weibull (grey, dashed)".to_string(), true)];
        if with_ini {
            s.push(("untrained glass (black)".to_string(), false));
        }
        s
    };
    let mut panels = Vec::new();
    for (name, title, col, axis, hist, ini) in [
        (
            "fig4D_sigma_plus",
            "D: forward thresholds σ⁺ at T",
            "sigma+",
            "σ⁺",
            (|p: &Pool| p.hist_t.as_ref().map(|h| h.sigma_plus.clone()))
                as fn(&Pool) -> Option<Histogram>,
            (|h: &StateHistograms| &h.sigma_plus) as fn(&StateHistograms) -> &Histogram,
        ),
        (
            "fig4D_inset_sigma_minus",
            "D inset: backward thresholds σ⁻ at T",
            "sigma-",
            "σ⁻",
            |p: &Pool| p.hist_t.as_ref().map(|h| h.sigma_minus.clone()),
            |h: &StateHistograms| &h.sigma_minus,
        ),
    ] {
        let mut series = vec![weibull.clone()];
        let u = untrained(ini);
        let with_ini = u.is_some();
        series.extend(u);
        series.extend(histograms(o, shown, "T", &hist));
        let mut p = distribution(name, title, col, axis, series);
        p.styles = styles(with_ini);
        panels.push(p);
    }
    let d_in = panels.pop().expect("two panels");
    let d = panels.pop().expect("two panels");
    (d, d_in)
}

/// At T or at T′.
#[derive(Clone, Copy, PartialEq)]
enum Which {
    T,
    TPrime,
}

/// Panels E (x⁺ at T, inset x⁻ at T) and F (x⁻ at T′, inset x⁺ at T′), with a dashed line at
/// x_T = 2ε_T per drawn amplitude.
fn strength_panel(o: &Outcome, shown: &[usize], at: Which, plus: bool) -> Panel {
    let (name, title, col, axis) = match (at, plus) {
        (Which::T, true) => ("fig4E_x_plus", "E: forward strengths x⁺ at T", "x+", "x⁺"),
        (Which::T, false) => (
            "fig4E_inset_x_minus",
            "E inset: backward strengths x⁻ at T",
            "x-",
            "x⁻",
        ),
        (Which::TPrime, false) => (
            "fig4F_x_minus_Tprime",
            "F: backward strengths x⁻ at T′",
            "x-",
            "x⁻",
        ),
        (Which::TPrime, true) => (
            "fig4F_inset_x_plus_Tprime",
            "F inset: forward strengths x⁺ at T′",
            "x+",
            "x⁺",
        ),
    };
    let hist = move |p: &Pool| {
        let h = match at {
            Which::T => p.hist_t.as_ref(),
            Which::TPrime => p.hist_tp.as_ref(),
        }?;
        Some(if plus {
            h.x_plus.clone()
        } else {
            h.x_minus.clone()
        })
    };
    let tag = if at == Which::T { "T" } else { "T'" };
    let mut series = histograms(o, shown, tag, &hist);
    let top = series
        .iter()
        .flat_map(|s| s.y.iter().copied())
        .filter(|y| y.is_finite())
        .fold(0.0, f64::max);
    series.extend(shown.iter().map(|&a| {
        let e = o.config.amps[a];
        Series::line("", vec![2.0 * e, 2.0 * e], vec![0.0, top])
            .dashed()
            .value(e)
    }));
    let mut p = distribution(name, title, col, axis, series);
    let state = if at == Which::T { "at T" } else { "at T′" };
    p.styles = vec![(state.into(), false), ("x_T = 2ε_T".into(), true)];
    p
}

/// The avalanche sizes over one cycle at T.
fn avalanche_panel(o: &Outcome, shown: &[usize]) -> Panel {
    Panel {
        name: "fig4_avalanches".into(),
        title: "Avalanche sizes over one cycle at T".into(),
        xlabel: "log10 size".into(),
        ylabel: "P(size)".into(),
        x_axis: "log₁₀ avalanche size (slips)".into(),
        y_axis: "P(size)".into(),
        series: shown
            .iter()
            .filter_map(|&a| {
                o.pools[a].avalanches.as_ref().map(|s| {
                    let d = s.density();
                    Series::line(
                        amp_label(o.config.amps[a]),
                        d.iter().map(|p| p.0.log10()).collect(),
                        d.iter().map(|p| p.1).collect(),
                    )
                    .points()
                    .value(o.config.amps[a])
                })
            })
            .collect(),
        log_y: true,
        scale: Some("ε_T".into()),
        ..Default::default()
    }
}

/// Panel A: the stress–strain loop from T of realization 0, when it was recorded.
fn loop_panel(o: &Outcome, shown: &[usize]) -> Option<Panel> {
    let loops = o.records.first()?.loops.as_ref()?;
    Some(Panel {
        name: "fig4A_loop".into(),
        title: "A: stress–strain loop from T (realization 0)".into(),
        xlabel: "strain".into(),
        ylabel: "Sigma".into(),
        x_axis: "ε".into(),
        y_axis: "Σ".into(),
        series: shown
            .iter()
            .filter_map(|&k| loops.get(k).map(|l| (k, l)))
            .map(|(k, l)| {
                Series::line(
                    amp_label(o.config.amps[k]),
                    l.points.iter().map(|p| p.0).collect(),
                    l.points.iter().map(|p| p.1).collect(),
                )
                .value(o.config.amps[k])
            })
            .collect(),
        scale: Some("ε_T".into()),
        ..Default::default()
    })
}

/// The figure's summary entries: σ_ini, the hardening peak, the gap in x⁻[T] below
/// x_T = 2ε_T and the parity x±[T] ~ x∓[T′], Σ_T.
fn summary(o: &Outcome, c: &Cells) -> Value {
    let x = &o.config.amps;
    let gaps: Vec<Value> = o.pools.iter().enumerate().filter_map(|(a, p)| {
        let (t, tp) = (p.hist_t.as_ref()?, p.hist_tp.as_ref()?);
        Some(json!({"eps_T": x[a], "P_xminus_T_below_2epsT": t.x_minus.cdf(2.0 * x[a]),
                    "P_xplus_T_below_2epsT": t.x_plus.cdf(2.0 * x[a]),
                    "P_xplus_Tprime_below_2epsT": tp.x_plus.cdf(2.0 * x[a]),
                    "parity_mean_gap": (mean_of(&t.x_plus) - mean_of(&tp.x_minus)).abs() + (mean_of(&t.x_minus) - mean_of(&tp.x_plus)).abs()}))
    }).collect();
    let kpeak = (0..x.len()).max_by(|&a, &b| c.hardening[a].mean.total_cmp(&c.hardening[b].mean));
    json!({"sigma_ini_mean": c.sigma_ini, "hardening_peak_eps_T": kpeak.map(|k| x[k]),
           "gap": gaps, "Sigma_T": c.stress.iter().map(|m| m.mean).collect::<Vec<_>>()})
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
