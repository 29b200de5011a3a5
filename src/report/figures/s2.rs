//! Fig. S2: sequential read-outs in and out of phase from T and from T′.

use std::path::Path;

use serde_json::{Value, json};

use super::fig5::PAPER_BC;
use super::readouts::{SEQ_T_IN, SEQ_T_OUT, SEQ_TP_IN, SEQ_TP_OUT, minima_json, readout_panel};
use super::{Figure, Outcome, WriteError, directional};
use crate::ensemble::experiment::Needs;
use crate::report::plot::draw_grid_png;
use crate::report::write_panel;

/// The figure.
pub(super) const FIGURE: Figure = Figure {
    name: "s2",
    needs,
    amps: directional,
    write,
};

fn needs() -> Needs {
    Needs {
        readouts: vec![SEQ_T_IN, SEQ_T_OUT, SEQ_TP_IN, SEQ_TP_OUT],
        ..Default::default()
    }
}

fn write(o: &Outcome, dir: &Path) -> Result<Value, WriteError> {
    let a = readout_panel(
        o,
        "s2_from_T",
        "Sequential read-outs from T",
        &[(SEQ_T_IN, false), (SEQ_T_OUT, true)],
        false,
        &PAPER_BC,
    );
    let b = readout_panel(
        o,
        "s2_from_Tprime",
        "Sequential read-outs from T′",
        &[(SEQ_TP_IN, false), (SEQ_TP_OUT, true)],
        false,
        &PAPER_BC,
    );
    write_panel(dir, &a)?;
    write_panel(dir, &b)?;
    draw_grid_png(
        &dir.join("s2.png"),
        "Fig. S2: sequential read-outs from T and T′ (solid: in phase, dashed: out of phase)",
        &[&a, &b],
        1,
    )?;
    Ok(json!({"readout_minima": minima_json(o, &[SEQ_T_IN, SEQ_T_OUT, SEQ_TP_IN, SEQ_TP_OUT])}))
}
