//! The state file: everything about one realization at one moment, in JSON or RON, with the
//! exact fixed-point integers next to every float. The schema is documented in README.md
//! ("State file schema").
//!
//! A state is rebuilt from (params, seed, preparation), which fix the quenched landscape and the
//! residual stress, then moved to the saved configuration ℓ and strain. Everything else in the
//! file (stresses, branches, hash) is redundant and is checked against the rebuilt lattice bit
//! for bit, so an edited, truncated or foreign file is refused instead of silently giving a
//! different sample.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::atomic::{WriteError, write_atomic_with};
use super::diag::{Diagnostic, Format, line_col, num, parse, read_text};
use crate::model::fixed::{KERNEL_BITS, STRAIN_INC_BITS, STRESS_BITS};
use crate::model::{
    Lattice, ModelError, ModelParams, Observer, Physics, PrepReport, Preparation, SlipEvent,
    config_hash, prepare,
};

/// The value of the `format` field.
pub const FORMAT_NAME: &str = "qmep-state";
/// The schema version written by this build (and the newest it reads).
pub const VERSION: u32 = 1;
/// Largest state file read (bytes): an N = 1024 state is a few hundred MB.
pub const MAX_STATE_BYTES: u64 = 4 << 30;

/// The training applied after preparation: `cycles` cycles 0 → A → −A → 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Training {
    /// Strain amplitude A (≥ 0).
    pub amplitude: f64,
    /// Number of cycles (0: none).
    pub cycles: u64,
}

/// The fixed-point units of the `*_fixed` fields (relative to λ, see `model::fixed`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Units {
    /// One stress unit (and one unit of 2μ ε) is λ·2^−stress_bits.
    pub stress_bits: i32,
    /// One kernel unit is 2^−kernel_bits.
    pub kernel_bits: i32,
    /// One plastic-strain-increment unit is λ·2^−increment_bits.
    pub increment_bits: i32,
}

impl Units {
    /// The units of this build.
    pub const CURRENT: Units = Units {
        stress_bits: STRESS_BITS,
        kernel_bits: KERNEL_BITS,
        increment_bits: STRAIN_INC_BITS,
    };
}

/// The branches one cell has visited, `first ..= first + len − 1` (always including ℓ = 0 and
/// the current branch). `increment[k]` is Δε from branch first+k to the one above.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CellBranches {
    /// The lowest branch visited.
    pub first: i32,
    /// Forward thresholds σ⁺.
    pub sigma_plus: Vec<f64>,
    /// Backward thresholds σ⁻ (positive magnitudes).
    pub sigma_minus: Vec<f64>,
    /// Plastic-strain increments Δε to the branch above.
    pub increment: Vec<f64>,
    /// σ⁺ in stress units.
    pub sigma_plus_fixed: Vec<i64>,
    /// σ⁻ in stress units.
    pub sigma_minus_fixed: Vec<i64>,
    /// Δε in increment units.
    pub increment_fixed: Vec<i64>,
}

/// A saved state (schema version 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StateFile {
    /// Always "qmep-state".
    pub format: String,
    /// Schema version.
    pub version: u32,
    /// The model parameters.
    pub params: ModelParams,
    /// The landscape seed.
    pub seed: u64,
    /// How the glass was prepared.
    pub preparation: Preparation,
    /// The training applied after preparation.
    pub training: Training,
    /// Fixed-point units of the `*_fixed` fields.
    pub units: Units,
    /// What preparation produced.
    pub prep_report: PrepReport,
    /// Applied strain ε.
    pub strain: f64,
    /// Applied strain in stress units (2μ ε).
    pub strain_fixed: i64,
    /// Macroscopic stress Σ.
    pub macro_stress: f64,
    /// Configuration hash of ℓ.
    pub hash: u64,
    /// Slips since preparation.
    pub slips: u64,
    /// The branch index ℓ of every cell (row-major, index y·N + x).
    pub ell: Vec<i32>,
    /// Local stress σ_i.
    pub stress: Vec<f64>,
    /// σ_i in stress units.
    pub stress_fixed: Vec<i64>,
    /// Frozen residual stress s⁰_i of the prepared glass.
    pub residual_stress: Vec<f64>,
    /// s⁰_i in stress units.
    pub residual_stress_fixed: Vec<i64>,
    /// The visited branches of every cell.
    pub landscape: Vec<CellBranches>,
}

/// Tracks, per cell, the lowest and highest branch visited (an [`Observer`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Visited {
    /// Lowest branch per cell.
    pub lo: Vec<i32>,
    /// Highest branch per cell.
    pub hi: Vec<i32>,
}

impl Visited {
    /// Starts from the lattice's current configuration (and ℓ = 0, where every cell began).
    pub fn new(lat: &Lattice) -> Visited {
        let ell = lat.configuration();
        Visited {
            lo: ell.iter().map(|&l| l.min(0)).collect(),
            hi: ell.iter().map(|&l| l.max(0)).collect(),
        }
    }
}

impl Observer for Visited {
    fn slip(&mut self, e: &SlipEvent) {
        let c = e.cell;
        self.lo[c] = self.lo[c].min(e.ell_after);
        self.hi[c] = self.hi[c].max(e.ell_after);
    }
}

/// Takes a snapshot of `lat`. `visited` must come from tracking the lattice since preparation.
pub fn capture(
    lat: &mut Lattice,
    seed: u64,
    preparation: Preparation,
    training: Training,
    prep_report: PrepReport,
    visited: &Visited,
) -> Result<StateFile, ModelError> {
    let n2 = lat.cells();
    assert_eq!(visited.lo.len(), n2, "visited ranges of another lattice");
    let sc = lat.scale();
    let mut landscape = Vec::with_capacity(n2);
    for i in 0..n2 {
        let (lo, hi) = (visited.lo[i], visited.hi[i]);
        let len = (hi - lo + 1) as usize;
        let mut cb = CellBranches {
            first: lo,
            sigma_plus: Vec::with_capacity(len),
            sigma_minus: Vec::with_capacity(len),
            increment: Vec::with_capacity(len),
            sigma_plus_fixed: Vec::with_capacity(len),
            sigma_minus_fixed: Vec::with_capacity(len),
            increment_fixed: Vec::with_capacity(len),
        };
        for l in lo..=hi {
            let b = lat.landscape_mut().get(i, l)?;
            cb.sigma_plus.push(sc.stress_of(b.sp));
            cb.sigma_minus.push(sc.stress_of(b.sm));
            cb.increment.push(sc.inc_of(b.de));
            cb.sigma_plus_fixed.push(b.sp);
            cb.sigma_minus_fixed.push(b.sm);
            cb.increment_fixed.push(b.de);
        }
        landscape.push(cb);
    }
    let stress_fixed: Vec<i64> = (0..n2).map(|i| lat.stress_fixed(i)).collect();
    let residual_stress_fixed = lat.residual_stress_fixed().to_vec();
    Ok(StateFile {
        format: FORMAT_NAME.into(),
        version: VERSION,
        params: *lat.params(),
        seed,
        preparation,
        training,
        units: Units::CURRENT,
        prep_report,
        strain: lat.strain(),
        strain_fixed: lat.strain_fixed(),
        macro_stress: lat.macro_stress(),
        hash: lat.hash(),
        slips: lat.slips(),
        ell: lat.configuration().to_vec(),
        stress: stress_fixed.iter().map(|&v| sc.stress_of(v)).collect(),
        stress_fixed,
        residual_stress: residual_stress_fixed
            .iter()
            .map(|&v| sc.stress_of(v))
            .collect(),
        residual_stress_fixed,
        landscape,
    })
}

/// Writes `state` in `format` (JSON or RON) to a writer, compact.
pub fn write<W: std::io::Write>(w: W, state: &StateFile, format: Format) -> std::io::Result<()> {
    write_with(w, state, format, false)
}

/// Writes `state` in `format`, indented one value per line when `pretty` (for reading and
/// editing by hand; compact files are about three times smaller).
pub fn write_with<W: std::io::Write>(
    w: W,
    state: &StateFile,
    format: Format,
    pretty: bool,
) -> std::io::Result<()> {
    match (format, pretty) {
        (Format::Json, false) => serde_json::to_writer(w, state).map_err(std::io::Error::from),
        (Format::Json, true) => {
            serde_json::to_writer_pretty(w, state).map_err(std::io::Error::from)
        }
        (Format::Ron, false) => ron::Options::default()
            .to_io_writer(w, state)
            .map_err(std::io::Error::other),
        (Format::Ron, true) => ron::Options::default()
            .to_io_writer_pretty(w, state, ron::ser::PrettyConfig::default())
            .map_err(std::io::Error::other),
        (Format::Toml, _) => Err(std::io::Error::other(
            "state files are JSON or RON, not TOML",
        )),
    }
}

/// The state as text.
pub fn to_string(state: &StateFile, format: Format) -> std::io::Result<String> {
    let mut buf = Vec::new();
    write(&mut buf, state, format)?;
    String::from_utf8(buf).map_err(std::io::Error::other)
}

/// Saves `state` to `path` atomically (temporary file + rename): an interrupted save leaves the
/// previous file intact.
pub fn save(path: &Path, state: &StateFile, format: Format) -> Result<(), WriteError> {
    save_with(path, state, format, false)
}

/// As [`save`], optionally indented (see [`write_with`]).
pub fn save_with(
    path: &Path,
    state: &StateFile,
    format: Format,
    pretty: bool,
) -> Result<(), WriteError> {
    write_atomic_with(path, |w| write_with(w, state, format, pretty))
}

/// Just the fields that say what a file is, read before the full schema so that a newer
/// version is reported as such rather than as unknown fields.
#[derive(Deserialize)]
struct Header {
    format: Option<String>,
    version: Option<u32>,
}

/// Parses state text and checks its schema (format, version, sizes, ranges, internal
/// consistency). Does not rebuild the lattice; see [`restore`].
pub fn parse_state(
    src: &str,
    format: Format,
    file: Option<&Path>,
) -> Result<StateFile, Diagnostic> {
    if format == Format::Toml {
        return Err(Diagnostic::new("state files are JSON or RON, not TOML")
            .in_file(file)
            .expecting("a .json or .ron file written by `qmep state`"));
    }
    let start = src.len() - src.trim_start().len();
    if start == src.len() {
        return Err(Diagnostic::new("the file is empty")
            .in_file(file)
            .expecting("a state file written by `qmep state`"));
    }
    if format == Format::Json && !src[start..].starts_with('{') {
        let (l, c) = line_col(src, start);
        return Err(
            Diagnostic::new("this is not a qmep state file: it does not start with `{`")
                .in_file(file)
                .expecting("a JSON object written by `qmep state`")
                .at(src, l, c),
        );
    }
    // The header check tolerates any other content, so only a readable header is looked at here.
    let header = match format {
        // `version: 2` must read as Some(2) here, as it does in JSON.
        Format::Ron => ron::Options::default()
            .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
            .from_str::<Header>(src)
            .ok(),
        _ => parse::<Header>(format, src, file).ok(),
    };
    if let Some(h) = header {
        check_header(h.format.as_deref(), h.version, file)?;
    }
    let st: StateFile = parse(format, src, file)?;
    check_header(Some(&st.format), Some(st.version), file)?;
    validate(&st).map_err(|e| Diagnostic::new(e.to_string()).in_file(file))?;
    Ok(st)
}

fn check_header(
    format: Option<&str>,
    version: Option<u32>,
    file: Option<&Path>,
) -> Result<(), Diagnostic> {
    match format {
        Some(FORMAT_NAME) => {}
        Some(other) => {
            return Err(Diagnostic::new(format!(
                "this is not a qmep state file (format = \"{other}\")"
            ))
            .in_file(file)
            .expecting(format!("format = \"{FORMAT_NAME}\"")));
        }
        None => {
            return Err(
                Diagnostic::new("this is not a qmep state file (no `format` field)")
                    .in_file(file)
                    .expecting(format!("format = \"{FORMAT_NAME}\"")),
            );
        }
    }
    match version {
        Some(VERSION) => Ok(()),
        Some(v) if v > VERSION => Err(Diagnostic::new(format!(
            "state file version {v} is newer than this qmep reads (version {VERSION}); \
             upgrade qmep or re-export the state"
        ))
        .in_file(file)
        .expecting(format!("version = {VERSION}"))),
        Some(v) => Err(
            Diagnostic::new(format!("unsupported state file version {v}"))
                .in_file(file)
                .expecting(format!("version = {VERSION}")),
        ),
        None => Err(Diagnostic::new("the state file has no `version` field")
            .in_file(file)
            .expecting(format!("version = {VERSION}"))),
    }
}

/// Why the contents of a state file cannot be used: a schema check ([`validate`]) or the
/// rebuilt lattice disagreeing with the file ([`restore`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StateError {
    /// Invalid model parameters.
    #[error("params: {0}")]
    Params(ModelError),
    /// An invalid preparation.
    #[error("preparation: {0}")]
    Preparation(ModelError),
    /// Units of another engine.
    #[error(
        "units {found:?} differ from this build's {expected:?}: the file was written by an \
         incompatible engine"
    )]
    Units {
        /// The file's.
        found: Units,
        /// This build's.
        expected: Units,
    },
    /// A training amplitude that is not a finite number ≥ 0.
    #[error("training.amplitude = {0}: expected a finite number ≥ 0")]
    TrainingAmplitude(f64),
    /// A per-cell list of the wrong length.
    #[error("`{field}` has {got} entries, expected {want} (size² for size = {size})")]
    Length {
        /// The list.
        field: &'static str,
        /// Its length.
        got: usize,
        /// size².
        want: usize,
        /// The lattice side.
        size: usize,
    },
    /// A strain the engine cannot represent.
    #[error(
        "`strain` = {} is outside the range the engine represents at λ = {}: |ε| < {}",
        num(*.strain),
        num(*.lambda),
        num(*.max)
    )]
    StrainRange {
        /// The strain.
        strain: f64,
        /// The threshold scale.
        lambda: f64,
        /// The largest representable strain.
        max: f64,
    },
    /// A float that is not the value of its exact integer.
    #[error(
        "`{name}` = {} disagrees with its exact value in `{fixed_name}` ({}): the file was \
         edited or damaged",
        num(*.float),
        num(*.from_fixed)
    )]
    Disagrees {
        /// The float's field.
        name: String,
        /// Its value.
        float: f64,
        /// The integer's field.
        fixed_name: &'static str,
        /// The integer's value as a float.
        from_fixed: f64,
    },
    /// A hash that is not the configuration's.
    #[error("`hash` = {found} does not match the configuration `ell` (its hash is {computed})")]
    Hash {
        /// The file's.
        found: u64,
        /// The configuration's.
        computed: u64,
    },
    /// The lists of one cell's landscape differ in length.
    #[error(
        "`{field}` has {got} entries but `sigma_plus` has {want}: every list of a cell covers \
         the same branches"
    )]
    BranchLists {
        /// The list.
        field: String,
        /// Its length.
        got: usize,
        /// The length of `sigma_plus`.
        want: usize,
    },
    /// A cell listing no branch or absurdly many.
    #[error("`{field}` lists {count} branches: expected from 1 to {MAX_BRANCHES_PER_CELL}")]
    BranchCount {
        /// The list.
        field: String,
        /// Its length.
        count: usize,
    },
    /// Branch indices out of range.
    #[error("`{field}` = {first}: the branches {first}..={last} are out of range")]
    BranchRange {
        /// The field.
        field: String,
        /// First branch listed.
        first: i64,
        /// Last branch listed.
        last: i64,
    },
    /// Listed branches that miss ℓ = 0 or the current branch.
    #[error(
        "`{field}` covers branches {first}..={last}, which must include ℓ = 0 and the current \
         branch ell[{cell}] = {ell}"
    )]
    BranchCover {
        /// The field.
        field: String,
        /// First branch listed.
        first: i64,
        /// Last branch listed.
        last: i64,
        /// The cell.
        cell: usize,
        /// Its current branch.
        ell: i64,
    },
    /// More branches than the cap.
    #[error(
        "the landscape lists {total} branches, over the branch cap of {cap}; raise \
         params.branch_cap"
    )]
    BranchCap {
        /// Branches listed.
        total: i64,
        /// The cap.
        cap: u64,
    },
    /// The glass could not be prepared.
    #[error("cannot prepare the glass: {0}")]
    Prepare(ModelError),
    /// The prepared glass is not the file's.
    #[error(
        "the residual stress of cell {cell} differs from the glass prepared from (params, seed \
         = {seed}, preparation): the seed or parameters were edited, or the file was written by \
         an incompatible engine"
    )]
    ResidualStress {
        /// The first differing cell.
        cell: usize,
        /// The seed.
        seed: u64,
    },
    /// The preparation report is not the file's.
    #[error(
        "`prep_report` differs from the glass prepared from (params, seed = {0}, preparation): \
         the seed or parameters were edited, or the file was written by an incompatible engine"
    )]
    PrepReport(u64),
    /// A listed branch could not be drawn.
    #[error("drawing branch {branch} of cell {cell}: {error}")]
    Draw {
        /// The cell.
        cell: usize,
        /// The branch.
        branch: i32,
        /// Why.
        error: ModelError,
    },
    /// A listed branch is not the landscape's.
    #[error(
        "branch ℓ = {branch} of cell {cell} in the file differs from the landscape of seed \
         {seed}: the file was edited or written by an incompatible engine"
    )]
    Branch {
        /// The cell.
        cell: usize,
        /// The branch.
        branch: i32,
        /// The seed.
        seed: u64,
    },
    /// The configuration could not be set.
    #[error("cannot set the configuration: {0}")]
    Configuration(ModelError),
    /// The strain could not be set.
    #[error(transparent)]
    Strain(ModelError),
    /// A local stress is not the one the configuration gives.
    #[error(
        "the stress of cell {0} in the file differs from the one the configuration gives: the \
         file was edited or written by an incompatible engine"
    )]
    Stress(usize),
    /// The macroscopic stress is not the configuration's.
    #[error("`macro_stress` = {file} differs from the configuration's {rebuilt}")]
    MacroStress {
        /// The file's.
        file: f64,
        /// The rebuilt lattice's.
        rebuilt: f64,
    },
    /// The rebuilt configuration's hash is not the file's.
    #[error("`hash` differs from the rebuilt configuration's")]
    RebuiltHash,
}

/// Largest number of visited branches a single cell may list (a bound against absurd files).
const MAX_BRANCHES_PER_CELL: i64 = 1 << 24;

/// Schema checks that need no lattice: parameter ranges, array lengths, value ranges and the
/// agreement of every float with its exact integer.
pub fn validate(st: &StateFile) -> Result<(), StateError> {
    st.params.validate().map_err(StateError::Params)?;
    st.preparation.validate().map_err(StateError::Preparation)?;
    if st.units != Units::CURRENT {
        return Err(StateError::Units {
            found: st.units,
            expected: Units::CURRENT,
        });
    }
    let t = st.training;
    if !(t.amplitude.is_finite() && t.amplitude >= 0.0) {
        return Err(StateError::TrainingAmplitude(t.amplitude));
    }
    let n2 = st.params.cells();
    let sc = st.params.scale();
    let len = |field: &'static str, got: usize| {
        if got == n2 {
            Ok(())
        } else {
            Err(StateError::Length {
                field,
                got,
                want: n2,
                size: st.params.size,
            })
        }
    };
    len("ell", st.ell.len())?;
    len("stress", st.stress.len())?;
    len("stress_fixed", st.stress_fixed.len())?;
    len("residual_stress", st.residual_stress.len())?;
    len("residual_stress_fixed", st.residual_stress_fixed.len())?;
    len("landscape", st.landscape.len())?;
    if st.params.check_strain("strain", st.strain).is_err() {
        return Err(StateError::StrainRange {
            strain: st.strain,
            lambda: st.params.lambda,
            max: sc.max_strain(),
        });
    }
    same(
        "strain",
        st.strain,
        sc.strain_of(st.strain_fixed),
        "strain_fixed",
    )?;
    if config_hash(&st.ell) != st.hash {
        return Err(StateError::Hash {
            found: st.hash,
            computed: config_hash(&st.ell),
        });
    }
    for i in 0..n2 {
        same(
            &format!("stress[{i}]"),
            st.stress[i],
            sc.stress_of(st.stress_fixed[i]),
            "stress_fixed",
        )?;
        same(
            &format!("residual_stress[{i}]"),
            st.residual_stress[i],
            sc.stress_of(st.residual_stress_fixed[i]),
            "residual_stress_fixed",
        )?;
    }
    let mut total: i64 = 0;
    for (i, cb) in st.landscape.iter().enumerate() {
        let k = cb.sigma_plus.len();
        let where_ = |f: &str| format!("landscape[{i}].{f}");
        for (name, got) in [
            ("sigma_minus", cb.sigma_minus.len()),
            ("increment", cb.increment.len()),
            ("sigma_plus_fixed", cb.sigma_plus_fixed.len()),
            ("sigma_minus_fixed", cb.sigma_minus_fixed.len()),
            ("increment_fixed", cb.increment_fixed.len()),
        ] {
            if got != k {
                return Err(StateError::BranchLists {
                    field: where_(name),
                    got,
                    want: k,
                });
            }
        }
        if k == 0 || k as i64 > MAX_BRANCHES_PER_CELL {
            return Err(StateError::BranchCount {
                field: where_("sigma_plus"),
                count: k,
            });
        }
        let first = cb.first as i64;
        let last = first + k as i64 - 1;
        if last > i32::MAX as i64 - 2 || first < i32::MIN as i64 + 2 {
            return Err(StateError::BranchRange {
                field: where_("first"),
                first,
                last,
            });
        }
        let ell = st.ell[i] as i64;
        if !(first <= ell && ell <= last && first <= 0 && 0 <= last) {
            return Err(StateError::BranchCover {
                field: where_("first"),
                first,
                last,
                cell: i,
                ell,
            });
        }
        total += k as i64;
        for j in 0..k {
            same(
                &where_(&format!("sigma_plus[{j}]")),
                cb.sigma_plus[j],
                sc.stress_of(cb.sigma_plus_fixed[j]),
                "sigma_plus_fixed",
            )?;
            same(
                &where_(&format!("sigma_minus[{j}]")),
                cb.sigma_minus[j],
                sc.stress_of(cb.sigma_minus_fixed[j]),
                "sigma_minus_fixed",
            )?;
            same(
                &where_(&format!("increment[{j}]")),
                cb.increment[j],
                sc.inc_of(cb.increment_fixed[j]),
                "increment_fixed",
            )?;
        }
    }
    let cap = st.params.effective_branch_cap();
    if total as u64 > cap {
        return Err(StateError::BranchCap { total, cap });
    }
    Ok(())
}

/// Checks a float against the value of its exact integer, bit for bit.
fn same(
    name: &str,
    float: f64,
    from_fixed: f64,
    fixed_name: &'static str,
) -> Result<(), StateError> {
    if float.to_bits() == from_fixed.to_bits() {
        Ok(())
    } else {
        Err(StateError::Disagrees {
            name: name.to_string(),
            float,
            fixed_name,
            from_fixed,
        })
    }
}

/// Rebuilds the lattice of a (validated) state: prepares the glass from (params, seed,
/// preparation), draws the listed branches, moves to ℓ and the strain, and checks that the
/// branches, stresses, residual stress, macroscopic stress and hash all equal the file's, bit
/// for bit.
pub fn restore(st: &StateFile) -> Result<Lattice, StateError> {
    let phys = Physics::new(st.params).map_err(StateError::Params)?;
    let (mut lat, report) = prepare(&phys, st.seed, st.preparation).map_err(StateError::Prepare)?;
    let n2 = lat.cells();
    if lat.residual_stress_fixed() != st.residual_stress_fixed.as_slice() {
        let i = (0..n2)
            .find(|&i| lat.residual_stress_fixed()[i] != st.residual_stress_fixed[i])
            .unwrap_or(0);
        return Err(StateError::ResidualStress {
            cell: i,
            seed: st.seed,
        });
    }
    if report != st.prep_report {
        return Err(StateError::PrepReport(st.seed));
    }
    for (i, cb) in st.landscape.iter().enumerate() {
        for j in 0..cb.sigma_plus.len() {
            let l = cb.first + j as i32;
            let b = lat
                .landscape_mut()
                .get(i, l)
                .map_err(|error| StateError::Draw {
                    cell: i,
                    branch: l,
                    error,
                })?;
            if (b.sp, b.sm, b.de)
                != (
                    cb.sigma_plus_fixed[j],
                    cb.sigma_minus_fixed[j],
                    cb.increment_fixed[j],
                )
            {
                return Err(StateError::Branch {
                    cell: i,
                    branch: l,
                    seed: st.seed,
                });
            }
        }
    }
    lat.set_configuration(&st.ell)
        .map_err(StateError::Configuration)?;
    lat.set_strain_fixed(st.strain_fixed)
        .map_err(StateError::Strain)?;
    if let Some(i) = (0..n2).find(|&i| lat.stress_fixed(i) != st.stress_fixed[i]) {
        return Err(StateError::Stress(i));
    }
    if lat.macro_stress().to_bits() != st.macro_stress.to_bits() {
        return Err(StateError::MacroStress {
            file: st.macro_stress,
            rebuilt: lat.macro_stress(),
        });
    }
    if lat.hash() != st.hash {
        return Err(StateError::RebuiltHash);
    }
    Ok(lat)
}

/// A loaded state: the file's contents and the rebuilt lattice.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// What the file says.
    pub state: StateFile,
    /// The lattice it describes, identical to the one saved (same hash, same stresses).
    pub lattice: Lattice,
}

/// Loads a state from text: parse, validate, rebuild.
pub fn load_str(src: &str, format: Format, file: Option<&Path>) -> Result<Loaded, Diagnostic> {
    let state = parse_state(src, format, file)?;
    let lattice = restore(&state).map_err(|e| Diagnostic::new(e.to_string()).in_file(file))?;
    Ok(Loaded { state, lattice })
}

/// Loads a state file (`.json` or `.ron`; other names are read as JSON if they start with `{`,
/// otherwise as RON).
pub fn load(path: &Path) -> Result<Loaded, Diagnostic> {
    let src = read_text(path, MAX_STATE_BYTES)?;
    let format = Format::from_path(path).unwrap_or_else(|| {
        if src.trim_start().starts_with('{') {
            Format::Json
        } else {
            Format::Ron
        }
    });
    load_str(&src, format, Some(path))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{NoObserver, build};

    fn small(prep: Preparation, amp: f64, cycles: u64) -> StateFile {
        let (mut lat, rep) = build(ModelParams::with_size(8), 5, prep).unwrap();
        let mut vis = Visited::new(&lat);
        for _ in 0..cycles {
            for e in [amp, -amp, 0.0] {
                lat.drive_to(e, &mut vis).unwrap();
            }
        }
        let tr = Training {
            amplitude: amp,
            cycles,
        };
        capture(&mut lat, 5, prep, tr, rep, &vis).unwrap()
    }

    #[test]
    fn round_trips_in_both_formats() {
        let st = small(Preparation::Fresh, 0.08, 2);
        assert!(st.slips > 0, "training should make cells slip");
        for (f, pretty) in [
            (Format::Json, false),
            (Format::Ron, false),
            (Format::Json, true),
            (Format::Ron, true),
        ] {
            let mut buf = Vec::new();
            write_with(&mut buf, &st, f, pretty).unwrap();
            let text = String::from_utf8(buf).unwrap();
            let back = load_str(&text, f, None).unwrap();
            assert_eq!(back.state, st);
            assert_eq!(back.lattice.hash(), st.hash);
            for i in 0..st.ell.len() {
                assert_eq!(back.lattice.stress_fixed(i), st.stress_fixed[i]);
                assert_eq!(back.lattice.stress(i).to_bits(), st.stress[i].to_bits());
            }
        }
    }

    #[test]
    fn restored_lattice_continues_identically() {
        let (mut lat, rep) = build(ModelParams::with_size(8), 9, Preparation::Fresh).unwrap();
        let mut vis = Visited::new(&lat);
        lat.drive_to(0.07, &mut vis).unwrap();
        let st = capture(
            &mut lat,
            9,
            Preparation::Fresh,
            Training::default(),
            rep,
            &vis,
        )
        .unwrap();
        let mut back = load_str(&to_string(&st, Format::Json).unwrap(), Format::Json, None)
            .unwrap()
            .lattice;
        lat.drive_to(-0.07, &mut NoObserver).unwrap();
        back.drive_to(-0.07, &mut NoObserver).unwrap();
        assert_eq!(lat.configuration(), back.configuration());
        assert_eq!(lat.macro_stress().to_bits(), back.macro_stress().to_bits());
    }

    #[test]
    fn edits_are_detected() {
        let st = small(Preparation::Fresh, 0.08, 1);
        let mut bad = st.clone();
        bad.ell[3] += 1;
        assert!(validate(&bad).unwrap_err().to_string().contains("hash"));
        let mut bad = st.clone();
        bad.stress[2] += 1e-3;
        assert!(
            validate(&bad)
                .unwrap_err()
                .to_string()
                .contains("stress[2]")
        );
        let mut bad = st.clone();
        bad.seed += 1;
        assert!(restore(&bad).is_err());
        let mut bad = st.clone();
        bad.ell.pop();
        assert!(validate(&bad).unwrap_err().to_string().contains("64"));
    }

    #[test]
    fn newer_version_is_named() {
        let st = small(Preparation::Fresh, 0.0, 0);
        let mut text = to_string(&st, Format::Json).unwrap();
        text = text.replacen("\"version\":1", "\"version\":7,\"extra\":[1]", 1);
        let d = parse_state(&text, Format::Json, None).unwrap_err();
        assert!(d.message.contains("newer"), "{d}");
        let mut text = to_string(&st, Format::Ron).unwrap();
        text = text.replacen("version:1", "version:7,extra:(a:fresh)", 1);
        let d = parse_state(&text, Format::Ron, None).unwrap_err();
        assert!(d.message.contains("newer"), "{d}");
    }
}
