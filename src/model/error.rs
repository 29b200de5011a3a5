//! Errors of the physics core: typed, so callers can react, and worded for the person reading them.

use std::fmt;

/// What can stop the engine.
#[derive(Debug, Clone, PartialEq)]
pub enum ModelError {
    /// A parameter outside its allowed range.
    InvalidParameter {
        /// Field name as written in files and flags.
        field: &'static str,
        /// The offending value.
        value: String,
        /// What is allowed.
        expected: &'static str,
    },
    /// A strain too large for the fixed-point range at this λ.
    StrainOutOfRange {
        /// What the strain was (amplitude, target…).
        what: &'static str,
        /// The value given.
        value: f64,
        /// The largest accepted |ε|.
        max: f64,
    },
    /// An avalanche at fixed strain came back to a configuration it had already visited: with a
    /// deterministic rule it would cycle forever.
    AvalancheLoop {
        /// Applied strain.
        strain: f64,
        /// Slips per repetition.
        period: u64,
        /// Cells that slip within one repetition, ascending.
        cells: Vec<usize>,
    },
    /// An avalanche passed the slip cap without settling.
    AvalancheCap {
        /// Applied strain.
        strain: f64,
        /// Slips taken.
        slips: u64,
        /// The cells that slipped most often, most active first (at most 16).
        cells: Vec<usize>,
    },
    /// The landscape would hold more branches than the cap allows.
    LandscapeFull {
        /// Branches held.
        branches: u64,
        /// The cap.
        cap: u64,
        /// The cell whose stack was growing.
        cell: usize,
    },
    /// A cell went more than 256 λ beyond one of its thresholds (a runaway excursion), the
    /// limit of the engine's 32-bit stress passes.
    StressOutOfRange {
        /// The cell.
        cell: usize,
    },
    /// An operation that needs a stable configuration was called mid-avalanche.
    Unstable,
    /// A kernel too strong for its self term: c = η·|G(0,0)|/2 > 1, so a slipping cell can slip
    /// straight back and its avalanche never ends (docs/model.md §2.3). Refused before a run.
    SelfTerm {
        /// η·|G(0,0)|, above 2.
        self_term: f64,
        /// The largest kernel-strength factor that runs with this lattice, discretization,
        /// bulk modulus and η (≤ 0: none, η itself is too large).
        max_strength: f64,
    },
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::InvalidParameter {
                field,
                value,
                expected,
            } => write!(f, "invalid {field} = {value}: expected {expected}"),
            ModelError::StrainOutOfRange { what, value, max } => write!(
                f,
                "{what} {value} is outside the representable range |ε| < {} \
                 (the engine's fixed-point range is a few thousand λ); lower it or raise λ",
                if *max >= 0.01 {
                    format!("{max:.4}")
                } else {
                    format!("{max:.3e}")
                }
            ),
            ModelError::AvalancheLoop {
                strain,
                period,
                cells,
            } => write!(
                f,
                "avalanche at strain {strain:.6} loops forever: the configuration repeats every \
                 {period} slips, cells {cells:?}; weaken the kernel or η (synchronous sweeps loop sooner than the sequential rule)"
            ),
            ModelError::AvalancheCap {
                strain,
                slips,
                cells,
            } => write!(
                f,
                "avalanche at strain {strain:.6} passed the cap of {slips} slips without \
                 settling; most active cells {cells:?}; raise avalanche_cap or weaken η"
            ),
            ModelError::LandscapeFull {
                branches,
                cap,
                cell,
            } => write!(
                f,
                "landscape holds {branches} branches, over the cap of {cap} (cell {cell} keeps \
                 slipping); lower the amplitude or raise branch_cap"
            ),
            ModelError::StressOutOfRange { cell } => write!(
                f,
                "cell {cell} went more than 256 λ beyond its threshold (a runaway excursion, \
                 outside the engine's fixed-point range); weaken the kernel or η"
            ),
            ModelError::Unstable => write!(
                f,
                "the configuration is mid-avalanche; relax it before driving the strain"
            ),
            ModelError::SelfTerm {
                self_term,
                max_strength,
            } => {
                write!(
                    f,
                    "the kernel's self term η·|G(0,0)| = {self_term:.2} is above 2, so a slipping \
                     cell can slip straight back and its avalanche never ends (docs/model.md \
                     §2.3); "
                )?;
                if *max_strength > 0.0 {
                    // Rounded down, so that the strength named runs.
                    let a = (max_strength * 1000.0).floor() / 1000.0;
                    write!(
                        f,
                        "with this lattice, discretization, bulk modulus and η the kernel \
                         strength can be at most {a}: lower it, or lower η"
                    )
                } else {
                    write!(f, "lower η")
                }
            }
        }
    }
}

impl std::error::Error for ModelError {}
