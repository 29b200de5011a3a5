//! Fig. 6: the Preisach-like prediction of d_st from the forward strengths at T against
//! simulation, out of phase (A) and in phase (B), and its RMS error per ε_T.

use std::path::Path;

use serde_json::{Value, json};

use super::readouts::{PAR_T_IN, PAR_T_OUT, readout_stats};
use super::summary::{amp_label, pick};
use super::{Figure, Outcome, WriteError};
use crate::ensemble::experiment::Needs;
use crate::preisach::{Preisach, compare};
use crate::protocol::Phase;
use crate::report::plot::draw_grid_png;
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

/// The training amplitudes the paper draws in Fig. 6A (out of phase) and 6B (in phase).
const PAPER_A: [f64; 6] = [0.028, 0.03, 0.038, 0.044, 0.054, 0.064];
const PAPER_B: [f64; 5] = [0.028, 0.03, 0.038, 0.044, 0.05];

fn write(o: &Outcome, dir: &Path) -> Result<Value, WriteError> {
    let mut errors = Vec::new();
    let mut panels = Vec::new();
    for (spec, tag, title, shown) in [
        (PAR_T_OUT, "A_out", "A: out-of-phase read-out", &PAPER_A[..]),
        (PAR_T_IN, "B_in", "B: in-phase read-out", &PAPER_B[..]),
    ] {
        let Some(st) = readout_stats(o, &spec) else {
            continue;
        };
        let drawn = pick(&o.config.amps, shown, 0.0015);
        let mut series = Vec::new();
        for (a, (d, _)) in st.iter().enumerate() {
            let Some(h) = o.pools[a].hist_t.as_ref() else {
                continue;
            };
            let et = o.config.amps[a];
            let er = o.config.readout_grid(a);
            let p = Preisach::new(&h.x_plus, et);
            let pred: Vec<f64> = er.iter().map(|&e| p.d_st(e, spec.phase)).collect();
            let sim: Vec<f64> = d.iter().map(|m| m.mean).collect();
            errors.push(compare(et, spec.phase, &er, &sim, &pred));
            if !drawn.contains(&a) {
                continue;
            }
            let mut s = Series::line(format!("{} sim", amp_label(et)), er.clone(), sim.clone())
                .with_err(d.iter().map(|m| m.sem).collect())
                .value(et);
            if let Some(j) = er.iter().position(|&e| (e - et).abs() < 1e-9) {
                s = s.mark(et, sim[j]);
            }
            series.push(s);
            series.push(
                Series::line(format!("{} Preisach", amp_label(et)), er.clone(), pred)
                    .dashed()
                    .value(et),
            );
        }
        let p = Panel {
            name: format!("fig6{tag}"),
            title: title.into(),
            xlabel: "eps_R".into(),
            ylabel: "d_st".into(),
            x_axis: "ε_R".into(),
            y_axis: "d_st(R, T)".into(),
            series,
            scale: Some("ε_T".into()),
            styles: vec![
                ("simulation".into(), false),
                ("Preisach prediction".into(), true),
            ],
            ..Default::default()
        };
        write_panel(dir, &p)?;
        panels.push(p);
    }
    let refs: Vec<&Panel> = panels.iter().collect();
    draw_grid_png(
        &dir.join("fig6.png"),
        "Fig. 6: Preisach-like prediction from x⁺[T] against simulation (parallel read-outs)",
        &refs,
        2,
    )?;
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
            x_axis: "ε_T".into(),
            y_axis: "RMS error of the prediction".into(),
            series: vec![
                Series::line("out, all ε_R", x.clone(), by(Phase::Out, false))
                    .points()
                    .colour(0),
                Series::line("out, ε_R ≤ ε_T", x.clone(), by(Phase::Out, true))
                    .points()
                    .dashed()
                    .colour(0),
                Series::line("in, all ε_R", x.clone(), by(Phase::In, false))
                    .points()
                    .colour(3),
                Series::line("in, ε_R ≤ ε_T", x.clone(), by(Phase::In, true))
                    .points()
                    .dashed()
                    .colour(3),
            ],
            log_y: false,
            ..Default::default()
        },
    )?;
    Ok(json!({"preisach_error": errors}))
}

/// The paper's training amplitudes of Fig. 6.
fn amps(_quick: bool) -> Vec<f64> {
    vec![0.028, 0.03, 0.038, 0.044, 0.05, 0.054, 0.064]
}
