//! Fig. 6: the Preisach-like prediction of d_st from the forward strengths at T against
//! simulation, out of phase (A) and in phase (B), and its RMS error per ε_T.

use std::path::Path;

use serde_json::{Value, json};

use super::readouts::{PAR_T_IN, PAR_T_OUT, readout_stats};
use super::summary::amp_label;
use super::{Figure, Outcome, WriteError};
use crate::ensemble::experiment::Needs;
use crate::preisach::{Preisach, compare};
use crate::protocol::Phase;
use crate::report::{Panel, Series, write_panel};

/// The figure.
pub(super) const FIGURE: Figure = Figure {
    name: "fig6",
    needs,
    amps,
    write,
};

fn needs() -> Needs {
    Needs {
        readouts: vec![PAR_T_IN, PAR_T_OUT],
        histograms: true,
        ..Default::default()
    }
}

fn write(o: &Outcome, dir: &Path) -> Result<Value, WriteError> {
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

/// The paper's training amplitudes of Fig. 6.
fn amps(_quick: bool) -> Vec<f64> {
    vec![0.028, 0.03, 0.038, 0.044, 0.05, 0.054, 0.064]
}
