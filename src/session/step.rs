//! The simulation commands a scenario records, and the protocol settings they act on.
//!
//! Only these mutate a [`super::Session`]; the explorer turns keys into them and a replay feeds
//! them back, so both follow one code path.

use serde::{Deserialize, Serialize};

use crate::model::fixed::Scale;
use crate::protocol::{AmplitudeError, check_amplitude};
use crate::text::plural;

/// One recordable simulation command.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Step {
    /// One plastic slip (the next one, driving the strain along the cycle if needed).
    Slip,
    /// Finish the current avalanche, or drive to the next one and relax it.
    Avalanche,
    /// Drive to the next quarter-cycle boundary (ε = ±ε_T or 0).
    Quarter,
    /// Drive to the next half-cycle boundary (ε = 0).
    Half,
    /// Drive to the end of the current cycle (ε = 0, about to rise again).
    Cycle,
    /// Several whole cycles.
    Cycles(u32),
    /// Full cycles until the stroboscopic state repeats (a limit cycle) or the training budget
    /// runs out.
    UntilLimitCycle,
    /// A parallel read-out sweep from the current zero-strain state: one replica per ε_R.
    Readout,
    /// Set the training amplitude ε_T (starts a new training epoch).
    SetAmplitude(f64),
    /// Set the direction of the first quarter of each cycle: +1 (0 → +ε_T first) or −1.
    SetPhase(i8),
    /// Set the read-out sweep: largest ε_R and number of amplitudes.
    SetReadout {
        /// Largest read-out amplitude.
        max: f64,
        /// Number of read-out amplitudes, evenly spaced in (0, max].
        points: u32,
    },
    /// Set the read-out direction: +1 in phase (0 → +ε_R first), −1 out of phase.
    SetReadoutPhase(i8),
    /// Pin the current configuration as the reference of the Δℓ map.
    PinReference,
    /// Set the training budget of [`Step::UntilLimitCycle`] (cycles).
    SetMaxCycles(u32),
}

impl Step {
    /// A short name for the status bar and error messages.
    pub fn label(&self) -> String {
        match self {
            Step::Slip => "one slip".into(),
            Step::Avalanche => "one avalanche".into(),
            Step::Quarter => "quarter cycle".into(),
            Step::Half => "half cycle".into(),
            Step::Cycle => "full cycle".into(),
            Step::Cycles(n) => plural(u64::from(*n), "cycle"),
            Step::UntilLimitCycle => "train to a limit cycle".into(),
            Step::Readout => "read-out sweep".into(),
            Step::SetAmplitude(a) => format!("amplitude ε_T = {a}"),
            Step::SetPhase(p) => format!("cycle phase {}", sign(*p)),
            Step::SetReadout { max, points } => format!("read-out {points} × up to {max}"),
            Step::SetReadoutPhase(p) => format!("read-out phase {}", sign(*p)),
            Step::PinReference => "pin reference".into(),
            Step::SetMaxCycles(n) => format!("training budget {}", plural(u64::from(*n), "cycle")),
        }
    }

    /// Whether the command drives the main lattice (its units are engine ticks).
    pub fn drives(&self) -> bool {
        matches!(
            self,
            Step::Slip
                | Step::Avalanche
                | Step::Quarter
                | Step::Half
                | Step::Cycle
                | Step::Cycles(_)
                | Step::UntilLimitCycle
        )
    }
}

fn sign(p: i8) -> &'static str {
    if p < 0 { "−" } else { "+" }
}

/// A protocol setting out of range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SettingsError {
    /// An amplitude that is not a driving amplitude.
    #[error(transparent)]
    Amplitude(#[from] AmplitudeError),
    /// A phase other than +1 or −1.
    #[error("{field} = {value}: expected 1 or -1")]
    Phase {
        /// The field, as the file names it.
        field: String,
        /// The value given.
        value: i8,
    },
    /// A count outside 1 to `max`.
    #[error("{field} = {value}: expected 1 to {max}")]
    Count {
        /// The field, as the file names it.
        field: String,
        /// The value given.
        value: u32,
        /// The largest allowed.
        max: u32,
    },
}

/// The driving protocol: what the cycle and read-out commands do.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Protocol {
    /// Training amplitude ε_T.
    pub amplitude: f64,
    /// +1: cycles go 0 → +ε_T → 0 → −ε_T → 0; −1: the mirror image.
    pub phase: i8,
    /// Largest read-out amplitude.
    pub readout_max: f64,
    /// Number of read-out amplitudes.
    pub readout_points: u32,
    /// Read-out direction relative to +ε: +1 or −1.
    pub readout_phase: i8,
    /// Training budget of "until limit cycle", in cycles.
    pub max_cycles: u32,
}

impl Default for Protocol {
    fn default() -> Self {
        Protocol {
            // Between ε_hys and ε_irr of the default model at the explorer's 32 × 32, so that
            // training finds a plastic limit cycle (at 0.04 none is found within 2000 cycles).
            amplitude: 0.03,
            phase: 1,
            readout_max: 0.08,
            readout_points: 16,
            readout_phase: 1,
            max_cycles: 300,
        }
    }
}

impl Protocol {
    /// Checks every field; the error names the field (as `{prefix}amplitude`, …) and what is
    /// allowed. Amplitudes follow the one amplitude rule ([`check_amplitude`]) at the threshold
    /// scale `scale`.
    pub fn validate(&self, prefix: &str, scale: Scale) -> Result<(), SettingsError> {
        let field = |name: &str| format!("{prefix}{name}");
        check_amplitude(&field("amplitude"), self.amplitude, scale)?;
        for (name, v) in [("phase", self.phase), ("readout_phase", self.readout_phase)] {
            if v != 1 && v != -1 {
                return Err(SettingsError::Phase {
                    field: field(name),
                    value: v,
                });
            }
        }
        check_amplitude(&field("readout_max"), self.readout_max, scale)?;
        if !(1..=1000).contains(&self.readout_points) {
            return Err(SettingsError::Count {
                field: field("readout_points"),
                value: self.readout_points,
                max: 1000,
            });
        }
        if !(1..=1_000_000).contains(&self.max_cycles) {
            return Err(SettingsError::Count {
                field: field("max_cycles"),
                value: self.max_cycles,
                max: 1_000_000,
            });
        }
        Ok(())
    }

    /// The read-out amplitudes ε_R, evenly spaced in (0, readout_max].
    pub fn readout_amplitudes(&self) -> Vec<f64> {
        let n = self.readout_points.max(1);
        (1..=n)
            .map(|k| self.readout_max * k as f64 / n as f64)
            .collect()
    }
}
