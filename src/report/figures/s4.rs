//! Fig. S4: the sequential out-of-phase read-out from T, its final (d_st) and mid-cycle (d_m)
//! distances.

use std::path::Path;

use serde_json::{Value, json};

use super::readouts::{SEQ_T_OUT, dm_below, readout_panel};
use super::{Figure, Outcome, WriteError, directional};
use crate::ensemble::experiment::Needs;
use crate::report::write_panel;

/// The figure.
pub(super) const FIGURE: Figure = Figure {
    name: "s4",
    needs,
    amps: directional,
    write,
};

fn needs() -> Needs {
    Needs {
        readouts: vec![SEQ_T_OUT],
        ..Default::default()
    }
}

fn write(o: &Outcome, dir: &Path) -> Result<Value, WriteError> {
    write_panel(
        dir,
        &readout_panel(
            o,
            "s4_d_st",
            "Sequential out-of-phase read-out from T: d_st(T,R)",
            &[(SEQ_T_OUT, false)],
            false,
        ),
    )?;
    write_panel(
        dir,
        &readout_panel(
            o,
            "s4_d_m",
            "Sequential out-of-phase read-out from T: d_m(T,M)",
            &[(SEQ_T_OUT, false)],
            true,
        ),
    )?;
    Ok(json!({"d_m_below_eps_T": dm_below(o, &SEQ_T_OUT)}))
}
