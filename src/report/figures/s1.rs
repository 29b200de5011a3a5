//! Fig. S1: the largest read-out variance V_max(ε_T) of Fig. 3, and where it peaks.

use std::path::Path;

use serde_json::{Value, json};

use super::fig3::variance;
use super::readouts::PAR_T_IN;
use super::summary::regime_bands;
use super::{Figure, Outcome, WriteError, full_range};
use crate::ensemble::experiment::Needs;
use crate::report::{Panel, Series, write_panel};

/// The figure.
pub(super) const FIGURE: Figure = Figure {
    name: "s1",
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
    let vmax: Vec<f64> = v
        .iter()
        .map(|y| y.iter().cloned().fold(f64::NEG_INFINITY, f64::max))
        .collect();
    write_panel(
        dir,
        &Panel {
            name: "s1_vmax".into(),
            title: "Fig. S1: maximum read-out variance".into(),
            xlabel: "eps_T".into(),
            ylabel: "V_max".into(),
            x_axis: "ε_T".into(),
            y_axis: "V_max(ε_T)".into(),
            series: vec![Series::line("", o.config.amps.clone(), vmax.clone()).points()],
            bands: regime_bands(o),
            ..Default::default()
        },
    )?;
    let k = (0..vmax.len()).max_by(|&a, &b| vmax[a].total_cmp(&vmax[b]));
    Ok(
        json!({"v_max": vmax, "eps_T_at_peak": k.map(|k| o.config.amps[k]), "peak": k.map(|k| vmax[k])}),
    )
}
