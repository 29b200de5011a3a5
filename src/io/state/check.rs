//! The schema checks of a state file that need no lattice: parameter ranges, array lengths,
//! value ranges and the agreement of every float with its exact integer; and the errors of those
//! checks and of the rebuild ([`StateError`]).

use super::{StateFile, Units};
use crate::io::diag::num;
use crate::model::{ModelError, config_hash};

/// Why the contents of a state file cannot be used: a schema check ([`validate`]) or the
/// rebuilt lattice disagreeing with the file (`restore`).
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
    st.params.runnable().map_err(StateError::Params)?;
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
