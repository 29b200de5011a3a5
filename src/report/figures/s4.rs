//! Fig. S4: the sequential out-of-phase read-out from T, its final (d_st) and mid-cycle (d_m)
//! distances.

use std::path::Path;

use serde_json::{Value, json};

use super::fig5::PAPER_E;
use super::readouts::{SEQ_T_OUT, dm_below, readout_panel};
use super::{Figure, Outcome, WriteError};
use crate::ensemble::experiment::Needs;
use crate::report::plot::draw_grid_png;
use crate::report::write_panel;

/// The figure.
pub(super) const FIGURE: Figure = Figure {
    name: "s4",
    needs,
    amps: super::fig5::amps,
    write,
};

fn needs() -> Needs {
    Needs {
        readouts: vec![SEQ_T_OUT],
        ..Default::default()
    }
}

fn write(o: &Outcome, dir: &Path) -> Result<Value, WriteError> {
    let a = readout_panel(
        o,
        "s4_d_st",
        "End of the cycle: d_st(T, R)",
        &[(SEQ_T_OUT, false)],
        false,
        &PAPER_E,
    );
    let b = readout_panel(
        o,
        "s4_d_m",
        "Mid-cycle: d_m(T, M)",
        &[(SEQ_T_OUT, false)],
        true,
        &PAPER_E,
    );
    write_panel(dir, &a)?;
    write_panel(dir, &b)?;
    draw_grid_png(
        &dir.join("s4.png"),
        "Fig. S4: sequential out-of-phase read-out from T with the mid-cycle state M",
        &[&a, &b],
        2,
    )?;
    Ok(json!({"d_m_below_eps_T": dm_below(o, &SEQ_T_OUT)}))
}
