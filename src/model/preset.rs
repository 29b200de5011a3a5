//! Named model presets: a kernel strength and a preparation chosen together (docs/model.md §13).
//!
//! The paper does not give its kernel normalisation or its preparation protocol, so both are
//! choices, and they only make sense together: the strength sets ε_irr, the preparation sets
//! σ_ini and, with the aging steps without slip, ε_hys (docs/calibration.md). A preset names one
//! such pair so that "the paper's model" is one word on every entry point. Everything else (κ,
//! λ, η, the `cont` discretization, incompressibility, the sequential rule) is the same in every
//! preset.

use serde::{Deserialize, Serialize};

use super::kernel::{KernelParams, Strength};
use super::params::ModelParams;
use super::prepare::Preparation;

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

    /// Its name on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Paper => "paper",
            Preset::Physical => "physical",
        }
    }

    /// The preset with this name.
    pub fn parse(s: &str) -> Option<Preset> {
        Preset::ALL.into_iter().find(|p| p.name() == s)
    }

    /// Its kernel strength.
    pub fn strength(self) -> Strength {
        match self {
            Preset::Paper => Strength::Factor(1.65),
            Preset::Physical => Strength::Physical,
        }
    }

    /// Its preparation.
    pub fn preparation(self) -> Preparation {
        match self {
            Preset::Paper => Preparation::aged(1.5, 0.5),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for p in Preset::ALL {
            assert_eq!(Preset::parse(p.name()), Some(p));
        }
        assert_eq!(Preset::parse("Paper"), None);
    }

    #[test]
    fn the_defaults_are_the_default_presets() {
        let d = Preset::default();
        assert_eq!(ModelParams::default(), d.params(16));
        assert_eq!(Preparation::default(), d.preparation());
        assert_eq!(Preparation::parse("pa"), Some(d.preparation()));
    }

    #[test]
    fn presets_are_valid_and_distinct() {
        for p in Preset::ALL {
            p.params(16).validate().unwrap();
            p.preparation().validate().unwrap();
            assert_eq!(Preset::matching(&p.params(16), &p.preparation()), Some(p));
        }
        assert_ne!(Preset::Paper.params(16), Preset::Physical.params(16));
    }
}
