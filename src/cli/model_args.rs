//! The model flags, one set for every subcommand that builds a lattice (`state`, `train`,
//! `figure`, `graph`): lattice size, threshold distribution, interaction, kernel, avalanche rule,
//! engine caps and preparation, on top of a named preset (`--preset`, docs/model.md §13). The
//! words are the model's own (`FromStr` of each type, the same as in scenario and state files),
//! `--help` lists them (each flag's value parser carries the type's [`Words::CHOICES`]), and
//! the model is put together by [`ModelSpec::resolve`], as the settings file and the explorer do.
//! Every failure is a [`CliError::input`] (exit code 2) that names the flag, the value and what
//! is allowed.

use std::ffi::OsStr;
use std::str::FromStr;

use clap::Args;
use clap::builder::{PossibleValue, StringValueParser, TypedValueParser};

use super::CliError;
use crate::io::did_you_mean;
use crate::model::params::MAX_SIZE;
use crate::model::{
    AvalancheRule, Bulk, Choice, Discretization, ModelError, ModelParams, ModelSpec, Overrides,
    PrepChoice, Preparation, Preset, Strength, WordError, Words,
};

/// A value parser that takes the text as it is (the model's own `FromStr` reads it, with its
/// message) and lists the choices of `T` in `--help`.
#[derive(Clone, Copy)]
struct Listed(&'static [Choice]);

/// The value parser of a flag that takes a `T`.
fn listed<T: Words>() -> Listed {
    Listed(T::CHOICES)
}

impl TypedValueParser for Listed {
    type Value = String;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &OsStr,
    ) -> Result<String, clap::Error> {
        StringValueParser::new().parse_ref(cmd, arg, value)
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        Some(Box::new(
            self.0
                .iter()
                .map(|c| PossibleValue::new(c.word).help(c.means)),
        ))
    }
}

/// The model and preparation flags.
#[derive(Debug, Clone, Args)]
pub struct ModelArgs {
    /// Model preset (docs/model.md §13): the kernel strength and the preparation together;
    /// --strength and --prep override them.
    #[arg(long, value_parser = listed::<Preset>())]
    pub preset: Option<String>,
    /// Lattice side N (N×N cells), 4 to 1024.
    #[arg(long, short = 'n', default_value_t = 16, allow_hyphen_values = true)]
    pub size: i64,
    /// Weibull shape κ of the thresholds.
    #[arg(long, default_value_t = 2.0, allow_hyphen_values = true)]
    pub kappa: f64,
    /// Weibull scale λ of the thresholds.
    #[arg(long, default_value_t = 0.1, allow_hyphen_values = true)]
    pub lambda: f64,
    /// Interaction strength η.
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub eta: f64,
    /// Kernel strength, the factor a on the q ≠ 0 part of the kernel (default: the preset's;
    /// docs/model.md §3.4).
    #[arg(long, value_parser = listed::<Strength>())]
    pub strength: Option<String>,
    /// Kernel discretization (docs/model.md §3.3).
    #[arg(long, value_parser = listed::<Discretization>())]
    pub discretization: Option<String>,
    /// Compressibility: the 2D bulk modulus K/μ (docs/model.md §3.5).
    #[arg(long, value_parser = listed::<Bulk>())]
    pub bulk: Option<String>,
    /// Avalanche rule (docs/model.md §6.2).
    #[arg(long, value_parser = listed::<AvalancheRule>())]
    pub rule: Option<String>,
    /// Stop an avalanche after this many slips (0: the default, 100·N² + 10⁵).
    #[arg(long, default_value_t = 0)]
    pub avalanche_cap: u64,
    /// Stop when the landscape holds this many branches (0: the default, 5·10⁷ ≈ 1.2 GB).
    #[arg(long, default_value_t = 0)]
    pub branch_cap: u64,
    /// Preparation of the glass (docs/model.md §5).
    #[arg(long, value_parser = listed::<PrepChoice>())]
    pub prep: Option<String>,
}

impl Default for ModelArgs {
    fn default() -> Self {
        let p = ModelParams::default();
        ModelArgs {
            preset: None,
            size: p.size as i64,
            kappa: p.kappa,
            lambda: p.lambda,
            eta: p.eta,
            strength: None,
            discretization: None,
            bulk: None,
            rule: None,
            avalanche_cap: 0,
            branch_cap: 0,
            prep: None,
        }
    }
}

/// Maps a parameter error to the flag that carries it.
fn flag_of(field: &str) -> &str {
    match field {
        "size" => "--size",
        "kappa" => "--kappa",
        "lambda" => "--lambda",
        "eta" => "--eta",
        "kernel.strength" => "--strength",
        "kernel.bulk" => "--bulk",
        other => other,
    }
}

/// "invalid FLAG VALUE: expected WHAT".
fn invalid(flag: &str, value: &str, expected: &str) -> CliError {
    CliError::input(format!("invalid {flag} {value}: expected {expected}"))
}

/// Reads flag `flag`'s text as a `T`, in the model's words; a misspelt word gets the nearest
/// one suggested.
fn word<T: FromStr<Err = WordError>>(
    flag: &str,
    text: Option<&str>,
) -> Result<Option<T>, CliError> {
    let Some(text) = text else {
        return Ok(None);
    };
    text.parse().map(Some).map_err(|e: WordError| {
        let hint = did_you_mean(&e.given, e.words)
            .map(|m| format!("; did you mean `{m}`?"))
            .unwrap_or_default();
        CliError::input(format!("invalid {flag} {text}: {e}{hint}"))
    })
}

impl ModelArgs {
    /// The preset in force (the default one unless --preset names another).
    pub fn preset(&self) -> Result<Preset, CliError> {
        Ok(word("--preset", self.preset.as_deref())?.unwrap_or_default())
    }

    /// The preparation as a user would write it: the flag, or the preset's.
    pub fn prep_label(&self) -> String {
        match (&self.prep, self.preset()) {
            (Some(p), _) => p.clone(),
            (None, Ok(ps)) => ps.preparation().to_string(),
            (None, Err(_)) => String::new(),
        }
    }

    /// The model: the preset with the flags on top ([`ModelSpec::resolve`]), every value
    /// checked, and a kernel the engine can run.
    pub fn spec(&self) -> Result<ModelSpec, CliError> {
        if !(4..=MAX_SIZE as i64).contains(&self.size) {
            return Err(invalid(
                "--size",
                &self.size.to_string(),
                &format!("an integer from 4 to {MAX_SIZE} (memory grows as N²)"),
            ));
        }
        let preset = self.preset()?;
        let overrides = Overrides {
            size: Some(self.size as usize),
            kappa: Some(self.kappa),
            lambda: Some(self.lambda),
            eta: Some(self.eta),
            strength: word("--strength", self.strength.as_deref())?,
            rule: word("--rule", self.rule.as_deref())?,
            discretization: word("--discretization", self.discretization.as_deref())?,
            bulk: word("--bulk", self.bulk.as_deref())?,
            avalanche_cap: Some(self.avalanche_cap),
            branch_cap: Some(self.branch_cap),
            preparation: word("--prep", self.prep.as_deref())?,
        };
        ModelSpec::resolve(preset, &overrides).map_err(|e| match e {
            ModelError::InvalidParameter {
                field,
                value,
                expected,
            } if field.starts_with("preparation.") => CliError::input(format!(
                "invalid --prep {}: {} = {value}, expected {expected}",
                self.prep.as_deref().unwrap_or("pa"),
                field.trim_start_matches("preparation.")
            )),
            ModelError::InvalidParameter {
                field,
                value,
                expected,
            } => invalid(flag_of(field), &value, expected),
            other => CliError::input(other.to_string()),
        })
    }

    /// The validated parameters ([`ModelArgs::spec`]).
    pub fn params(&self) -> Result<ModelParams, CliError> {
        self.spec().map(|s| s.params)
    }

    /// The validated preparation: --prep, else the preset's ([`ModelArgs::spec`]).
    pub fn preparation(&self) -> Result<Preparation, CliError> {
        self.spec().map(|s| s.preparation)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn msg(r: Result<impl std::fmt::Debug, CliError>) -> String {
        let e = r.unwrap_err();
        assert_eq!(e.code, 2, "{}", e.message);
        e.message
    }

    #[test]
    fn bad_model_flags_name_the_flag() {
        let base = ModelArgs::default();
        assert_eq!(base.params().unwrap(), ModelParams::default());
        let cases: [(ModelArgs, &str); 11] = [
            (
                ModelArgs {
                    size: 3,
                    ..base.clone()
                },
                "invalid --size 3",
            ),
            (
                ModelArgs {
                    size: -5,
                    ..base.clone()
                },
                "invalid --size -5",
            ),
            (
                ModelArgs {
                    size: 100_000,
                    ..base.clone()
                },
                "1024",
            ),
            (
                ModelArgs {
                    lambda: 0.0,
                    ..base.clone()
                },
                "invalid --lambda 0",
            ),
            (
                ModelArgs {
                    kappa: -1.0,
                    ..base.clone()
                },
                "invalid --kappa -1",
            ),
            (
                ModelArgs {
                    eta: -0.5,
                    ..base.clone()
                },
                "invalid --eta -0.5",
            ),
            (
                ModelArgs {
                    lambda: f64::NAN,
                    ..base.clone()
                },
                "NaN",
            ),
            (
                ModelArgs {
                    strength: Some("strong".into()),
                    ..base.clone()
                },
                "invalid --strength strong",
            ),
            (
                ModelArgs {
                    strength: Some("11".into()),
                    ..base.clone()
                },
                "invalid --strength 11",
            ),
            (
                ModelArgs {
                    rule: Some("async".into()),
                    ..base.clone()
                },
                "invalid --rule async",
            ),
            (
                ModelArgs {
                    bulk: Some("-2".into()),
                    ..base.clone()
                },
                "invalid --bulk -2",
            ),
        ];
        for (args, want) in cases {
            let m = msg(args.params());
            assert!(m.contains(want), "{m} lacks {want}");
        }
    }

    #[test]
    fn kernel_flags_reach_the_parameters() {
        let p = ModelArgs {
            strength: Some("1.5".into()),
            rule: Some("synchronous".into()),
            discretization: Some("sin".into()),
            bulk: Some("incompressible".into()),
            ..ModelArgs::default()
        }
        .params()
        .unwrap();
        assert_eq!(p.kernel.strength, Strength::Factor(1.5));
        assert_eq!(p.rule, AvalancheRule::Synchronous);
        assert_eq!(p.kernel.discretization, Discretization::Sin);
        assert_eq!(p.kernel.bulk, Bulk::Incompressible);
    }

    #[test]
    fn preparations() {
        let prep = |s: &str| {
            ModelArgs {
                prep: Some(s.into()),
                ..ModelArgs::default()
            }
            .preparation()
        };
        assert_eq!(prep("fresh").unwrap(), Preparation::Fresh);
        assert_eq!(prep("pa").unwrap(), Preparation::default());
        let m = msg(prep("frsh"));
        assert!(m.contains("did you mean `fresh`"), "{m}");
        let m = msg(prep("aged:-1"));
        assert!(m.starts_with("invalid --prep aged:-1: sweeps = -1"), "{m}");
        msg(prep("aged:1e9"));
        let m = msg(prep("aged:1.5:half"));
        assert!(m.contains("`half` must be a number"), "{m}");
    }

    #[test]
    fn the_words_are_the_models_and_misspelt_ones_get_a_suggestion() {
        let m = msg(ModelArgs {
            rule: Some("sequentail".into()),
            ..ModelArgs::default()
        }
        .params());
        assert!(
            m.contains("expected sequential, synchronous or hybrid")
                && m.contains("did you mean `sequential`"),
            "{m}"
        );
        // `inf` was the command line's own word for incompressible; the word is the files'.
        let m = msg(ModelArgs {
            bulk: Some("incompresible".into()),
            ..ModelArgs::default()
        }
        .params());
        assert!(m.contains("did you mean `incompressible`"), "{m}");
        for rule in AvalancheRule::CHOICES {
            let p = ModelArgs {
                rule: Some(rule.word.into()),
                ..ModelArgs::default()
            }
            .params()
            .unwrap();
            assert_eq!(p.rule.to_string(), rule.word);
        }
    }

    #[test]
    fn a_kernel_the_engine_cannot_run_is_refused() {
        let m = msg(ModelArgs {
            discretization: Some("sin".into()),
            ..ModelArgs::default()
        }
        .params());
        assert!(
            m.contains("self term") && m.contains("at most 1.577"),
            "{m}"
        );
        ModelArgs {
            discretization: Some("sin".into()),
            preset: Some("physical".into()),
            ..ModelArgs::default()
        }
        .params()
        .unwrap();
    }

    #[test]
    fn help_lists_the_choices_of_every_model_flag() {
        use clap::CommandFactory;
        #[derive(clap::Parser)]
        struct Flags {
            #[command(flatten)]
            model: ModelArgs,
        }
        let help = Flags::command().render_long_help().to_string();
        let lists: [&[Choice]; 6] = [
            Preset::CHOICES,
            Strength::CHOICES,
            Discretization::CHOICES,
            Bulk::CHOICES,
            AvalancheRule::CHOICES,
            PrepChoice::CHOICES,
        ];
        for c in lists.iter().flat_map(|l| l.iter()) {
            assert!(help.contains(c.word), "--help lacks {}:\n{help}", c.word);
        }
    }

    #[test]
    fn a_preset_sets_strength_and_preparation_and_flags_override_it() {
        for preset in Preset::ALL {
            let m = ModelArgs {
                preset: Some(preset.to_string()),
                ..ModelArgs::default()
            };
            assert_eq!(m.params().unwrap(), preset.params(16));
            assert_eq!(m.preparation().unwrap(), preset.preparation());
            // "pa" is the poorly aged glass of the preset in force.
            let pa = ModelArgs {
                prep: Some("pa".into()),
                ..m.clone()
            };
            assert_eq!(pa.preparation().unwrap(), preset.preparation());
            let own = ModelArgs {
                strength: Some("1.3".into()),
                prep: Some("aged:2".into()),
                ..m
            };
            assert_eq!(own.params().unwrap().kernel.strength, Strength::Factor(1.3));
            assert_eq!(own.preparation().unwrap(), Preparation::aged(2.0, 0.0));
        }
        let d = ModelArgs::default();
        assert_eq!(d.params().unwrap(), Preset::default().params(16));
        assert_eq!(d.preparation().unwrap(), Preset::default().preparation());
        let m = msg(ModelArgs {
            preset: Some("papr".into()),
            ..ModelArgs::default()
        }
        .params());
        assert!(
            m.contains("--preset papr") && m.contains("did you mean `paper`"),
            "{m}"
        );
    }
}
