//! Fig. S3: parallel read-outs in and out of phase from T̃ (T after an out-of-phase half
//! cycle).

use std::path::Path;

use serde_json::{Value, json};

use super::fig5::PAPER_BC;
use super::readouts::{PAR_TT_IN, PAR_TT_OUT, minima_json, readout_panel};
use super::{Figure, Outcome, WriteError, directional};
use crate::ensemble::experiment::Needs;
use crate::report::write_panel;

/// The figure.
pub(super) const FIGURE: Figure = Figure {
    name: "s3",
    needs,
    amps: directional,
    write,
};

fn needs() -> Needs {
    Needs {
        readouts: vec![PAR_TT_IN, PAR_TT_OUT],
        ..Default::default()
    }
}

fn write(o: &Outcome, dir: &Path) -> Result<Value, WriteError> {
    write_panel(
        dir,
        &readout_panel(
            o,
            "s3_from_Ttilde",
            "Fig. S3: parallel read-outs from T~ (solid: in phase, dashed: out of phase)",
            &[(PAR_TT_IN, false), (PAR_TT_OUT, true)],
            false,
            &PAPER_BC,
        ),
    )?;
    Ok(json!({"readout_minima": minima_json(o, &[PAR_TT_IN, PAR_TT_OUT])}))
}
