//! Fig. 4: what training does to the glass. The stress–strain loop from T (A), the mean
//! thresholds, strengths and residual stress at T (B), hardening and polarization (C), the
//! distributions of σ⁺ (D, σ⁻ in the inset), x⁺ (E) and x⁻ (F) at T and T′, and the avalanche
//! sizes over one cycle.

use std::path::Path;

use serde_json::{Value, json};

use super::summary::{amp_label, pick, regime_bands};
use super::{Figure, Outcome, WriteError, full_range};
use crate::ensemble::experiment::Needs;
use crate::ensemble::stats::Moments;
use crate::observe::Histogram;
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
    let x = o.config.amps.clone();
    let na = x.len();
    let bands = regime_bands(o);
    let shown = pick(&x, &PAPER_D, 0.0015);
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
    let b = Panel {
        name: "fig4B_means".into(),
        title: "B: mean thresholds, strengths and residual stress at T".into(),
        xlabel: "eps_T".into(),
        ylabel: "stress".into(),
        x_axis: "ε_T".into(),
        y_axis: "stress (units of μ)".into(),
        series: vec![
            ser("⟨σ⁺⟩", &sp, 0),
            ser("⟨σ⁻⟩", &sm, 1),
            ser("⟨x⁺⟩", &xp, 2),
            ser("⟨x⁻⟩", &xm, 3),
            ser("Σ_T", &st, 4),
        ],
        bands: bands.clone(),
        ..Default::default()
    };
    let hard = m(&|a| a.means_t.map(|b| b.sigma_mean() - sigma_ini));
    let ds = m(&|a| a.means_t.map(|b| b.delta_sigma()));
    let dx = m(&|a| a.means_t.map(|b| b.delta_x()));
    let c = Panel {
        name: "fig4C_polarization".into(),
        title: "C: hardening and polarization at T".into(),
        xlabel: "eps_T".into(),
        ylabel: "stress".into(),
        x_axis: "ε_T".into(),
        y_axis: "stress (units of μ)".into(),
        series: vec![
            ser("⟨σ±⟩ − σ_ini", &hard, 0),
            ser("⟨δσ±⟩", &ds, 2),
            ser("⟨δx±⟩", &dx, 3),
            ser("Σ_T", &st, 4),
        ],
        bands,
        ..Default::default()
    };
    // Distributions: the paper's amplitudes, coloured by ε_T.
    let hs = |f: &dyn Fn(&crate::ensemble::experiment::Pool) -> Option<Histogram>,
              tag: &str|
     -> Vec<Series> {
        shown
            .iter()
            .filter_map(|&a| {
                f(&o.pools[a]).map(|h| {
                    Series::line(
                        format!("{} {tag}", amp_label(x[a])),
                        h.centres(),
                        h.density(),
                    )
                    .value(x[a])
                })
            })
            .collect()
    };
    // Vertical dashed lines at x_T = 2ε_T, one per drawn amplitude (E and F).
    let fronts = |series: &[Series]| -> Vec<Series> {
        let top = series
            .iter()
            .flat_map(|s| s.y.iter().copied())
            .filter(|y| y.is_finite())
            .fold(0.0, f64::max);
        shown
            .iter()
            .map(|&a| {
                let xt = 2.0 * x[a];
                Series::line("", vec![xt, xt], vec![0.0, top])
                    .dashed()
                    .value(x[a])
            })
            .collect()
    };
    let dist =
        |name: &str, title: &str, col: &str, axis: &str, mut series: Vec<Series>, front: bool| {
            if front {
                let f = fronts(&series);
                series.extend(f);
            }
            Panel {
                name: name.into(),
                title: title.into(),
                xlabel: col.into(),
                ylabel: "density".into(),
                x_axis: axis.into(),
                y_axis: "density".into(),
                series,
                scale: Some("ε_T".into()),
                styles: if front {
                    vec![("at T".into(), false), ("x_T = 2ε_T".into(), true)]
                } else {
                    Vec::new()
                },
                ..Default::default()
            }
        };
    // The a priori Weibull law of the thresholds, drawn under the σ⁺ distributions as in the
    // paper.
    let (kappa, lambda) = (o.config.params.kappa, o.config.params.lambda);
    let weibull = {
        let xs: Vec<f64> = (0..=200).map(|k| k as f64 * 0.003).collect();
        let ys = xs
            .iter()
            .map(|&v| {
                let u = v / lambda;
                kappa / lambda * u.powf(kappa - 1.0) * (-u.powf(kappa)).exp()
            })
            .collect();
        Series::line("Weibull", xs, ys).colour(0).dashed()
    };
    let mut d_series = vec![weibull.clone()];
    d_series.extend(hs(
        &|p| p.hist_t.as_ref().map(|h| h.sigma_plus.clone()),
        "T",
    ));
    let mut d = dist(
        "fig4D_sigma_plus",
        "D: forward thresholds σ⁺ at T",
        "sigma+",
        "σ⁺",
        d_series,
        false,
    );
    d.styles = vec![("a priori Weibull (dashed)".into(), true)];
    let mut di_series = vec![weibull];
    di_series.extend(hs(
        &|p| p.hist_t.as_ref().map(|h| h.sigma_minus.clone()),
        "T",
    ));
    let mut d_in = dist(
        "fig4D_inset_sigma_minus",
        "D inset: backward thresholds σ⁻ at T",
        "sigma-",
        "σ⁻",
        di_series,
        false,
    );
    d_in.styles = d.styles.clone();
    let e = dist(
        "fig4E_x_plus",
        "E: forward strengths x⁺ at T",
        "x+",
        "x⁺",
        hs(&|p| p.hist_t.as_ref().map(|h| h.x_plus.clone()), "T"),
        true,
    );
    let e_in = dist(
        "fig4E_inset_x_minus",
        "E inset: backward strengths x⁻ at T",
        "x-",
        "x⁻",
        hs(&|p| p.hist_t.as_ref().map(|h| h.x_minus.clone()), "T"),
        true,
    );
    let mut f = dist(
        "fig4F_x_minus_Tprime",
        "F: backward strengths x⁻ at T′",
        "x-",
        "x⁻",
        hs(&|p| p.hist_tp.as_ref().map(|h| h.x_minus.clone()), "T'"),
        true,
    );
    let mut f_in = dist(
        "fig4F_inset_x_plus_Tprime",
        "F inset: forward strengths x⁺ at T′",
        "x+",
        "x⁺",
        hs(&|p| p.hist_tp.as_ref().map(|h| h.x_plus.clone()), "T'"),
        true,
    );
    for p in [&mut f, &mut f_in] {
        p.styles[0].0 = "at T′".into();
    }
    let aval = Panel {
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
                        amp_label(x[a]),
                        d.iter().map(|p| p.0.log10()).collect(),
                        d.iter().map(|p| p.1).collect(),
                    )
                    .points()
                    .value(x[a])
                })
            })
            .collect(),
        log_y: true,
        scale: Some("ε_T".into()),
        ..Default::default()
    };
    let a = o
        .records
        .first()
        .and_then(|r| r.loops.as_ref())
        .map(|loops| Panel {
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
                        amp_label(x[k]),
                        l.points.iter().map(|p| p.0).collect(),
                        l.points.iter().map(|p| p.1).collect(),
                    )
                    .value(x[k])
                })
                .collect(),
            scale: Some("ε_T".into()),
            ..Default::default()
        });
    for p in [&b, &c, &d, &d_in, &e, &e_in, &f, &f_in, &aval] {
        write_panel(dir, p)?;
    }
    let mut grid: Vec<&Panel> = Vec::new();
    if let Some(a) = &a {
        write_panel(dir, a)?;
        grid.push(a);
    } else {
        grid.push(&aval);
    }
    grid.extend([&b, &c, &d, &e, &f, &d_in, &e_in, &f_in]);
    draw_grid_png(
        &dir.join("fig4.png"),
        "Fig. 4: training-induced anisotropy and parity (insets in the bottom row)",
        &grid,
        3,
    )?;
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
