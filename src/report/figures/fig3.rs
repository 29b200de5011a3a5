//! Fig. 3: the variance V(ε_R) of d_st over the realizations, parallel in-phase read-out from T,
//! one curve per ε_T in the colour of its regime (as the paper's Fig. 3 colours its lines like
//! the backgrounds of Fig. 2), V at ε_R = ε_T marked, and where it peaks.

use std::path::Path;

use serde_json::{Value, json};

use super::readouts::{PAR_T_IN, readout_stats};
use super::summary::{REGIMES, amp_label, regime_bands, regime_rgb};
use super::{Figure, Outcome, WriteError, full_range};
use crate::ensemble::experiment::Needs;
use crate::report::{Panel, Series, write_panel};

/// The figure.
pub(super) const FIGURE: Figure = Figure {
    name: "fig3",
    needs,
    amps: full_range,
    write,
};

fn needs() -> Needs {
    Needs {
        readouts: vec![PAR_T_IN],
        ..Default::default()
    }
}

fn write(o: &Outcome, dir: &Path) -> Result<Value, WriteError> {
    let v = variance(o);
    let bands = regime_bands(o);
    let mut series: Vec<Series> = v
        .iter()
        .enumerate()
        .map(|(a, y)| {
            let et = o.config.amps[a];
            let er = o.config.readout_grid(a);
            let mut s = Series::line(amp_label(et), er.clone(), y.clone())
                .rgb(regime_rgb(&bands, et))
                .unlabelled();
            if let Some(j) = er.iter().position(|&e| (e - et).abs() < 1e-9) {
                s = s.mark(et, y[j]);
            }
            s
        })
        .collect();
    // One legend key per regime present (no data, so no CSV rows).
    for (name, rgb) in REGIMES {
        if series.iter().any(|s| s.rgb == Some(rgb)) {
            series.push(Series::line(name, Vec::new(), Vec::new()).rgb(rgb));
        }
    }
    write_panel(
        dir,
        &Panel {
            name: "fig3_variance".into(),
            title: "Fig. 3: sample-to-sample variance of the parallel in-phase read-out".into(),
            xlabel: "eps_R".into(),
            ylabel: "V".into(),
            x_axis: "ε_R".into(),
            y_axis: "V(ε_T, ε_R)".into(),
            series,
            ..Default::default()
        },
    )?;
    let (mut best, mut at) = (f64::NEG_INFINITY, (0.0, 0.0));
    for (a, y) in v.iter().enumerate() {
        for (j, &val) in y.iter().enumerate() {
            if val > best {
                best = val;
                at = (o.config.amps[a], o.config.readout_grid(a)[j]);
            }
        }
    }
    Ok(json!({"global_max_variance": best, "at_eps_T": at.0, "at_eps_R": at.1}))
}

/// The variance of d_st per ε_T (rows) and ε_R (columns, the grid of that ε_T), parallel in-phase
/// read-out from T.
pub(super) fn variance(o: &Outcome) -> Vec<Vec<f64>> {
    readout_stats(o, &PAR_T_IN)
        .map(|st| {
            st.iter()
                .map(|(d, _)| d.iter().map(|m| m.var).collect())
                .collect()
        })
        .unwrap_or_default()
}
