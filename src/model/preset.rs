//! Named model presets, and the one way a model named by a user becomes parameters:
//! [`ModelSpec::resolve`] puts the choices a user made ([`Overrides`]) on top of a [`Preset`]
//! and checks that the engine can run the result. The command line, the settings file and the
//! explorer's prompts all go through it; it is the only place that reads `pa`, "the preset's
//! poorly aged glass" (docs/model.md §13).
//!
//! The paper does not give its kernel normalisation or its preparation protocol, so both are
//! choices, and they only make sense together: the strength sets ε_irr, the preparation sets
//! σ_ini and, with the aging steps without slip, ε_hys (docs/calibration.md). A preset names one
//! such pair so that "the paper's model" is one word on every entry point. Everything else (κ,
//! λ, η, the `cont` discretization, incompressibility, the sequential rule) is the same in every
//! preset.
//!
//! This file sits above the rest of the engine: it imports the kernel, the parameters and the
//! preparation, and none of them imports it.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::error::ModelError;
use super::kernel::{Bulk, Discretization, KernelParams, Strength};
use super::params::{AvalancheRule, ModelParams};
use super::prepare::Preparation;
use super::words::{Choice, WordError, Words, word_of};

/// A named complete model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Preset {
    /// Calibrated jointly on the paper's three numbers (σ_ini, ε_hys, ε_irr at 16 × 16,
    /// 𝒩_T = 10⁴; docs/calibration.md): kernel strength a = 1.65 and 1.5 aging sweeps of which
    /// half make no slip. The default: it is the model whose σ_ini, ε_hys and ε_irr are the
    /// paper's (docs/calibration.md, 200 realizations).
    #[default]
    Paper,
    /// The physical kernel (a = 1) and 1.2 aging sweeps, all of them slips: close to the paper's
    /// σ_ini and ε_hys but reversible far beyond its ε_irr (ε_irr ≈ 0.11 against 0.0689).
    /// The default before the paper preset was calibrated.
    Physical,
}

impl Preset {
    /// Every preset.
    pub const ALL: [Preset; 2] = [Preset::Paper, Preset::Physical];

    /// Its name on the command line and in files (its `Display`).
    pub fn name(self) -> &'static str {
        match self {
            Preset::Paper => "paper",
            Preset::Physical => "physical",
        }
    }

    /// Its kernel strength.
    pub fn strength(self) -> Strength {
        match self {
            Preset::Paper => Strength::PAPER,
            Preset::Physical => Strength::Physical,
        }
    }

    /// Its preparation.
    pub fn preparation(self) -> Preparation {
        match self {
            Preset::Paper => Preparation::PAPER,
            Preset::Physical => Preparation::POORLY_AGED,
        }
    }

    /// Its kernel (the strength on top of the default discretization and compressibility).
    pub fn kernel(self) -> KernelParams {
        KernelParams {
            strength: self.strength(),
            ..KernelParams::default()
        }
    }

    /// The model parameters of an N × N lattice under this preset.
    pub fn params(self, size: usize) -> ModelParams {
        ModelParams {
            kernel: self.kernel(),
            ..ModelParams::with_size(size)
        }
    }

    /// The preset whose kernel strength and preparation these are, if any.
    pub fn matching(params: &ModelParams, prep: &Preparation) -> Option<Preset> {
        Preset::ALL.into_iter().find(|p| {
            params.kernel.strength == p.strength()
                && prep == &p.preparation()
                && params.kernel.discretization == KernelParams::default().discretization
                && params.kernel.bulk == KernelParams::default().bulk
        })
    }
}

impl fmt::Display for Preset {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Preset {
    type Err = WordError;
    fn from_str(s: &str) -> Result<Preset, WordError> {
        word_of(
            s,
            &[("paper", Preset::Paper), ("physical", Preset::Physical)],
            "paper or physical",
            &["paper", "physical"],
        )
    }
}

impl Words for Preset {
    const CHOICES: &'static [Choice] = &[
        Choice {
            word: "paper",
            means: "strength 1.65, aged:1.5:0.5: the paper's three numbers (default)",
        },
        Choice {
            word: "physical",
            means: "the physical kernel (a = 1), aged:1.2",
        },
    ];
}

/// A preparation as a user names it: the preset's poorly aged glass (`pa`), or one in full.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PrepChoice {
    /// `pa`: the preparation of the preset in force.
    Preset,
    /// A preparation of its own (`fresh`, `aged:1.5`, …).
    Given(Preparation),
}

impl fmt::Display for PrepChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PrepChoice::Preset => f.write_str("pa"),
            PrepChoice::Given(p) => p.fmt(f),
        }
    }
}

impl FromStr for PrepChoice {
    type Err = WordError;
    fn from_str(s: &str) -> Result<PrepChoice, WordError> {
        if s.trim() == "pa" {
            return Ok(PrepChoice::Preset);
        }
        s.parse().map(PrepChoice::Given).map_err(|e: WordError| {
            if e.words.is_empty() {
                e
            } else {
                WordError::unknown(s, &Preparation::forms(true), PREP_WORDS)
            }
        })
    }
}

/// The words a preparation can start with, to suggest the nearest one.
const PREP_WORDS: &[&str] = &["fresh", "pa", "aged", "law", "cut", "thermal"];

impl Words for PrepChoice {
    /// `pa`, then the forms of [`Preparation`], taken from its own list so the two cannot drift.
    const CHOICES: &'static [Choice] = &[
        Choice {
            word: "pa",
            means: "the preset's poorly aged glass (default)",
        },
        <Preparation as Words>::CHOICES[0],
        <Preparation as Words>::CHOICES[1],
        <Preparation as Words>::CHOICES[2],
        <Preparation as Words>::CHOICES[3],
        <Preparation as Words>::CHOICES[4],
    ];
}

/// What a user may choose on top of a preset; `None` keeps the preset's value.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Overrides {
    /// Lattice side N (default 16).
    pub size: Option<usize>,
    /// Weibull shape κ.
    pub kappa: Option<f64>,
    /// Weibull scale λ.
    pub lambda: Option<f64>,
    /// Interaction strength η.
    pub eta: Option<f64>,
    /// Kernel strength.
    pub strength: Option<Strength>,
    /// Kernel discretization.
    pub discretization: Option<Discretization>,
    /// Compressibility.
    pub bulk: Option<Bulk>,
    /// Avalanche rule.
    pub rule: Option<AvalancheRule>,
    /// Avalanche cap (0: the default).
    pub avalanche_cap: Option<u64>,
    /// Branch cap (0: the default).
    pub branch_cap: Option<u64>,
    /// The preparation.
    pub preparation: Option<PrepChoice>,
}

/// A model the engine can run: its parameters and the preparation of its glasses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelSpec {
    /// The parameters, valid and runnable ([`ModelParams::runnable`]).
    pub params: ModelParams,
    /// The preparation, valid.
    pub preparation: Preparation,
}

impl ModelSpec {
    /// `preset` with `overrides` on top: every value in range, the preparation valid, and a
    /// kernel the engine can run (refused otherwise with a message that says why and what to
    /// change). `pa`, or no preparation given, is `preset`'s preparation.
    pub fn resolve(preset: Preset, overrides: &Overrides) -> Result<ModelSpec, ModelError> {
        let o = overrides;
        let base = preset.params(o.size.unwrap_or(ModelParams::default().size));
        let params = ModelParams {
            kappa: o.kappa.unwrap_or(base.kappa),
            lambda: o.lambda.unwrap_or(base.lambda),
            eta: o.eta.unwrap_or(base.eta),
            kernel: KernelParams {
                strength: o.strength.unwrap_or(base.kernel.strength),
                discretization: o.discretization.unwrap_or(base.kernel.discretization),
                bulk: o.bulk.unwrap_or(base.kernel.bulk),
                ..base.kernel
            },
            rule: o.rule.unwrap_or(base.rule),
            avalanche_cap: o.avalanche_cap.unwrap_or(base.avalanche_cap),
            branch_cap: o.branch_cap.unwrap_or(base.branch_cap),
            ..base
        };
        params.runnable()?;
        let preparation = match o.preparation {
            None | Some(PrepChoice::Preset) => preset.preparation(),
            Some(PrepChoice::Given(p)) => p,
        };
        preparation.validate()?;
        Ok(ModelSpec {
            params,
            preparation,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prep_choices_are_pa_then_every_preparation_form() {
        assert_eq!(PrepChoice::CHOICES[0].word, "pa");
        assert_eq!(
            &PrepChoice::CHOICES[1..],
            <Preparation as Words>::CHOICES,
            "a new Preparation form must be listed in PrepChoice::CHOICES too"
        );
    }

    #[test]
    fn names_round_trip() {
        for p in Preset::ALL {
            assert_eq!(p.to_string().parse::<Preset>(), Ok(p));
        }
        let e = "Paper".parse::<Preset>().unwrap_err();
        assert_eq!(e.to_string(), "expected paper or physical");
        assert_eq!(e.words, ["paper", "physical"]);
    }

    #[test]
    fn the_defaults_are_the_default_presets() {
        let d = Preset::default();
        assert_eq!(ModelParams::default(), d.params(16));
        assert_eq!(Preparation::default(), d.preparation());
        assert_eq!(
            ModelSpec::resolve(d, &Overrides::default()),
            Ok(ModelSpec {
                params: d.params(16),
                preparation: d.preparation()
            })
        );
    }

    #[test]
    fn presets_are_valid_and_distinct() {
        for p in Preset::ALL {
            p.params(16).runnable().unwrap();
            p.preparation().validate().unwrap();
            assert_eq!(Preset::matching(&p.params(16), &p.preparation()), Some(p));
        }
        assert_ne!(Preset::Paper.params(16), Preset::Physical.params(16));
    }

    #[test]
    fn pa_is_the_glass_of_the_preset_in_force() {
        for preset in Preset::ALL {
            let pa = Overrides {
                preparation: Some("pa".parse().unwrap()),
                ..Overrides::default()
            };
            let spec = ModelSpec::resolve(preset, &pa).unwrap();
            assert_eq!(spec.preparation, preset.preparation());
        }
        // The physical preset's `pa` is 1.2 sweeps, not the paper preset's 1.5:0.5.
        let pa = Overrides {
            preparation: Some(PrepChoice::Preset),
            ..Overrides::default()
        };
        assert_eq!(
            ModelSpec::resolve(Preset::Physical, &pa)
                .unwrap()
                .preparation
                .to_string(),
            "aged:1.2"
        );
    }

    #[test]
    fn overrides_replace_the_presets_values_and_are_checked() {
        let o = Overrides {
            size: Some(32),
            strength: Some(Strength::Factor(1.3)),
            rule: Some(AvalancheRule::Hybrid),
            preparation: Some(PrepChoice::Given(Preparation::aged(2.0, 0.0))),
            ..Overrides::default()
        };
        let s = ModelSpec::resolve(Preset::Paper, &o).unwrap();
        assert_eq!(s.params.size, 32);
        assert_eq!(s.params.kernel.strength, Strength::Factor(1.3));
        assert_eq!(s.params.rule, AvalancheRule::Hybrid);
        assert_eq!(s.preparation, Preparation::aged(2.0, 0.0));
        let bad = Overrides {
            kappa: Some(-1.0),
            ..Overrides::default()
        };
        assert!(matches!(
            ModelSpec::resolve(Preset::Paper, &bad),
            Err(ModelError::InvalidParameter { field: "kappa", .. })
        ));
        let bad = Overrides {
            preparation: Some("aged:1.5:2".parse().unwrap()),
            ..Overrides::default()
        };
        assert!(matches!(
            ModelSpec::resolve(Preset::Paper, &bad),
            Err(ModelError::InvalidParameter {
                field: "preparation.relax",
                ..
            })
        ));
    }

    #[test]
    fn a_kernel_that_cannot_run_is_refused_before_anything_runs() {
        // The paper preset's strength with the `sin` discretization: η|G(0,0)| ≈ 2.09 > 2.
        let sin = Overrides {
            discretization: Some(Discretization::Sin),
            ..Overrides::default()
        };
        let e = ModelSpec::resolve(Preset::Paper, &sin).unwrap_err();
        let ModelError::SelfTerm { max_strength, .. } = e else {
            panic!("{e:?}");
        };
        assert!((max_strength - 1.5774).abs() < 1e-3, "{max_strength}");
        let m = e.to_string();
        assert!(m.contains("2.09") && m.contains("1.577"), "{m}");
        // Below that strength it runs, and so does the physical preset with `sin`.
        let ok = Overrides {
            strength: Some(Strength::Factor(1.55)),
            ..sin
        };
        ModelSpec::resolve(Preset::Paper, &ok).unwrap();
        ModelSpec::resolve(Preset::Physical, &sin).unwrap();
        // Full release is the marginal case, c = 1 exactly: allowed at η = 1, not above.
        let full = Overrides {
            strength: Some(Strength::FullRelease),
            ..Overrides::default()
        };
        ModelSpec::resolve(Preset::Paper, &full).unwrap();
        let e = ModelSpec::resolve(
            Preset::Paper,
            &Overrides {
                eta: Some(1.2),
                ..full
            },
        )
        .unwrap_err();
        assert!(matches!(e, ModelError::SelfTerm { .. }), "{e:?}");
    }
}
