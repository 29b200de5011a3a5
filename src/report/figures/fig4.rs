//! Fig. 4: what training does to the glass. The stress–strain loop from T (A), the mean
//! thresholds, strengths and residual stress at T (B), hardening and polarization (C), the
//! distributions of σ⁺ (D, σ⁻ in the inset), x⁺ (E) and x⁻ (F) at T and T′, and the avalanche
//! sizes over one cycle.

use std::path::Path;

use serde_json::{Value, json};

use super::summary::amp_label;
use super::{Figure, Outcome, WriteError, full_range};
use crate::ensemble::experiment::Needs;
use crate::ensemble::stats::Moments;
use crate::observe::Histogram;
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

fn write(o: &Outcome, dir: &Path) -> Result<Value, WriteError> {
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

fn hist_series(name: String, h: &Histogram, k: usize, dashed: bool) -> Series {
    let s = Series::line(name, h.centres(), h.density()).colour(k);
    if dashed { s.dashed() } else { s }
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
