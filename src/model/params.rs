//! Model parameters, their defaults and their validation; docs/model.md gives each one's status
//! (from the paper, inferred, or our choice) and why.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::error::ModelError;
use super::fixed::Scale;
use super::kernel::{KernelParams, Strength};
use super::words::{Choice, WordError, Words, word_of};

/// How an avalanche at fixed strain is relaxed (docs/model.md §6.2, our choice).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum AvalancheRule {
    /// One slip at a time, the most unstable cell (most negative plastic strength) first; ties go
    /// to the lowest index. Default: it terminates with the strong kernels the paper's numbers
    /// need, where synchronous sweeps can oscillate forever (docs/model.md §6.2).
    #[default]
    Sequential,
    /// Every unstable cell slips at once, then the stresses are updated (TBGLPV's rule). Known to
    /// oscillate forever with a strong kernel; the loop detector reports it.
    Synchronous,
    /// Synchronous sweeps, as [`AvalancheRule::Synchronous`], except that an avalanche whose
    /// sweeps come back to a configuration (a proven oscillation, which synchronous sweeps would
    /// repeat forever) is finished one slip at a time, most unstable first, as
    /// [`AvalancheRule::Sequential`] (docs/model.md §6.2). Where synchronous sweeps end, the two
    /// rules are the same.
    Hybrid,
}

impl fmt::Display for AvalancheRule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            AvalancheRule::Sequential => "sequential",
            AvalancheRule::Synchronous => "synchronous",
            AvalancheRule::Hybrid => "hybrid",
        })
    }
}

impl FromStr for AvalancheRule {
    type Err = WordError;
    fn from_str(s: &str) -> Result<AvalancheRule, WordError> {
        word_of(
            s,
            &[
                ("sequential", AvalancheRule::Sequential),
                ("synchronous", AvalancheRule::Synchronous),
                ("hybrid", AvalancheRule::Hybrid),
            ],
            "sequential, synchronous or hybrid",
            &["sequential", "synchronous", "hybrid"],
        )
    }
}

impl Words for AvalancheRule {
    const CHOICES: &'static [Choice] = &[
        Choice {
            word: "sequential",
            means: "one slip at a time, the most unstable cell first (default)",
        },
        Choice {
            word: "synchronous",
            means: "every unstable cell at once, then the stresses",
        },
        Choice {
            word: "hybrid",
            means: "synchronous; an avalanche whose sweeps oscillate is finished sequentially",
        },
    ];
}

/// The physical and numerical parameters of one QMEP lattice.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ModelParams {
    /// Lattice side N (N×N cells, bi-periodic), N ≥ 4.
    pub size: usize,
    /// Weibull shape κ of the thresholds (paper: 2).
    pub kappa: f64,
    /// Weibull scale λ of the thresholds (paper: 0.1, in units of μ).
    pub lambda: f64,
    /// Interaction strength η: Δε ~ U[0, η(σ⁺_ℓ + σ⁻_{ℓ+1})/2] (paper: 1).
    pub eta: f64,
    /// The Eshelby propagator.
    pub kernel: KernelParams,
    /// Avalanche update rule.
    pub rule: AvalancheRule,
    /// Largest number of slips one avalanche may take before it is stopped with an error
    /// (0 means the default, 100·N² + 10⁵).
    pub avalanche_cap: u64,
    /// Largest number of landscape branches held in memory before the run stops (0: default 5·10⁷,
    /// about 1.2 GB).
    pub branch_cap: u64,
}

impl Default for ModelParams {
    fn default() -> Self {
        ModelParams {
            size: 16,
            kappa: 2.0,
            lambda: 0.1,
            eta: 1.0,
            kernel: KernelParams::default(),
            rule: AvalancheRule::default(),
            avalanche_cap: 0,
            branch_cap: 0,
        }
    }
}

/// Largest lattice side accepted: 1024² cells already need ~100 MB of state and ~4 MB of kernel.
pub const MAX_SIZE: usize = 1024;

impl ModelParams {
    /// Parameters for an N×N lattice, everything else at its default.
    pub fn with_size(size: usize) -> Self {
        ModelParams {
            size,
            ..Default::default()
        }
    }

    /// Checks every field; the error says which one and what is allowed.
    pub fn validate(&self) -> Result<(), ModelError> {
        let bad = |field: &'static str, value: String, expected: &'static str| {
            Err(ModelError::InvalidParameter {
                field,
                value,
                expected,
            })
        };
        if self.size < 4 || self.size > MAX_SIZE {
            return bad("size", self.size.to_string(), "an integer from 4 to 1024");
        }
        if !(self.kappa.is_finite() && (0.5..=50.0).contains(&self.kappa)) {
            return bad("kappa", self.kappa.to_string(), "a number from 0.5 to 50");
        }
        if !(self.lambda.is_finite() && self.lambda > 0.0 && self.lambda < 1e6) {
            return bad("lambda", self.lambda.to_string(), "a positive number");
        }
        if !(self.eta.is_finite() && (0.0..=100.0).contains(&self.eta)) {
            return bad("eta", self.eta.to_string(), "a number from 0 to 100");
        }
        match self.kernel.bulk {
            super::kernel::Bulk::Ratio(k) if !(k.is_finite() && k > 0.0) => {
                return bad("kernel.bulk", k.to_string(), "a positive K/μ ratio");
            }
            _ => {}
        }
        if let super::kernel::Strength::Factor(a) = self.kernel.strength
            && !(a.is_finite() && a > 0.0 && a <= 10.0)
        {
            return bad("kernel.strength", a.to_string(), "a factor in (0, 10]");
        }
        if let Some(rc) = self.kernel.cutoff
            && !(rc.is_finite() && rc >= 1.0)
        {
            return bad(
                "kernel.cutoff",
                rc.to_string(),
                "a radius of at least 1 cell",
            );
        }
        Ok(())
    }

    /// [`ModelParams::validate`], and a kernel the engine can run: c = η·|G(0,0)|/2 ≤ 1
    /// (docs/model.md §2.3). Beyond it a slipping cell can slip straight back off its own
    /// redistribution and the avalanche never ends, as every run of `sin` with the `paper`
    /// strength did. Every entry point (command line, settings, scenario and state files, the
    /// explorer) checks this before anything runs; the engine itself accepts such kernels, so
    /// that its tests can drive it into the loops it reports.
    pub fn runnable(&self) -> Result<(), ModelError> {
        self.validate()?;
        let g = self.kernel.self_term(self.size).abs();
        // Full release at η = 1 is c = 1 exactly, up to rounding: it runs (the marginal case).
        if self.eta * g <= 2.0 * (1.0 + 1e-9) {
            return Ok(());
        }
        let n2 = self.cells() as f64;
        let unit = KernelParams {
            strength: Strength::Physical,
            ..self.kernel
        }
        .self_term(self.size)
        .abs();
        Err(ModelError::SelfTerm {
            self_term: self.eta * g,
            max_strength: (2.0 / self.eta - 2.0 / n2) / (unit - 2.0 / n2),
        })
    }

    /// Number of cells N².
    pub fn cells(&self) -> usize {
        self.size * self.size
    }

    /// The fixed-point scale for this λ.
    pub fn scale(&self) -> Scale {
        Scale::new(self.lambda)
    }

    /// The avalanche cap in force.
    pub fn effective_avalanche_cap(&self) -> u64 {
        if self.avalanche_cap == 0 {
            100 * self.cells() as u64 + 100_000
        } else {
            self.avalanche_cap
        }
    }

    /// The branch cap in force.
    pub fn effective_branch_cap(&self) -> u64 {
        if self.branch_cap == 0 {
            50_000_000
        } else {
            self.branch_cap
        }
    }

    /// Checks that a strain can be represented; the error names the limit.
    pub fn check_strain(&self, what: &'static str, eps: f64) -> Result<(), ModelError> {
        let scale = self.scale();
        if scale.strain_in_range(eps) {
            Ok(())
        } else {
            Err(ModelError::StrainOutOfRange {
                what,
                value: eps,
                max: scale.max_strain(),
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_papers() {
        let p = ModelParams::default();
        assert_eq!((p.size, p.kappa, p.lambda, p.eta), (16, 2.0, 0.1, 1.0));
        p.validate().unwrap();
    }

    #[test]
    fn rejects_out_of_range() {
        for p in [
            ModelParams::with_size(3),
            ModelParams {
                lambda: 0.0,
                ..Default::default()
            },
            ModelParams {
                kappa: -1.0,
                ..Default::default()
            },
            ModelParams {
                eta: -0.1,
                ..Default::default()
            },
            ModelParams {
                lambda: f64::NAN,
                ..Default::default()
            },
        ] {
            let e = p.validate().unwrap_err();
            assert!(matches!(e, ModelError::InvalidParameter { .. }), "{e}");
        }
    }

    #[test]
    fn strain_limit_is_reported() {
        let p = ModelParams {
            lambda: 1e-6,
            ..Default::default()
        };
        let e = p.check_strain("amplitude", 1.0).unwrap_err();
        assert!(e.to_string().contains("amplitude"), "{e}");
        p.check_strain("amplitude", 1e-3).unwrap();
    }
}
