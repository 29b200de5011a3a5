//! The model flags, one set for every subcommand that builds a lattice (`state`, `train`,
//! `figure`, `graph`): lattice size, threshold distribution, interaction, kernel, avalanche rule,
//! engine caps and preparation, on top of a named preset (`--preset`, docs/model.md §13) that
//! sets the kernel strength and the preparation together. Every failure is a
//! [`CliError::input`] (exit code 2) that names the flag, the value and what is allowed.

use clap::Args;

use super::CliError;
use crate::io::did_you_mean;
use crate::model::params::MAX_SIZE;
use crate::model::{
    AvalancheRule, Bulk, Discretization, ModelError, ModelParams, Preparation, Preset, Strength,
};

/// The model and preparation flags.
#[derive(Debug, Clone, Args)]
pub struct ModelArgs {
    /// Model preset: paper (the default) or physical (docs/model.md §13). It sets the kernel
    /// strength and the preparation; --strength and --prep override them.
    #[arg(long)]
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
    /// Kernel strength: physical, full-release, or a factor a on the q ≠ 0 part (default: the
    /// preset's).
    #[arg(long)]
    pub strength: Option<String>,
    /// Kernel discretization: cont (default) or sin.
    #[arg(long)]
    pub discretization: Option<String>,
    /// Bulk modulus K/μ (a positive number, or inf for incompressible).
    #[arg(long)]
    pub bulk: Option<String>,
    /// Avalanche rule: sequential (default), synchronous, or hybrid (synchronous sweeps; an
    /// avalanche whose sweeps oscillate is finished sequentially).
    #[arg(long)]
    pub rule: Option<String>,
    /// Stop an avalanche after this many slips (0: the default, 100·N² + 10⁵).
    #[arg(long, default_value_t = 0)]
    pub avalanche_cap: u64,
    /// Stop when the landscape holds this many branches (0: the default, 5·10⁷ ≈ 1.2 GB).
    #[arg(long, default_value_t = 0)]
    pub branch_cap: u64,
    /// Preparation: fresh, pa (the preset's poorly aged glass, the default), aged:SWEEPS or
    /// aged:SWEEPS:RELAX (RELAX: the fraction of aging steps that renew the weakest cell without
    /// a slip), law:AGE[:SWEEPS[:RELAX]] (thresholds of the aged law, Weibull scale AGE·λ, then
    /// SWEEPS aging sweeps renewing from it), cut:CUT[:SWEEPS[:RELAX]] (the law cut below CUT·λ),
    /// any of them after thermal:T: (T randomizing sweeps first); docs/model.md §5.
    #[arg(long)]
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

/// Parses a kernel strength: "physical", "full-release" or a number.
pub fn parse_strength(s: &str) -> Result<Strength, CliError> {
    match s {
        "physical" => Ok(Strength::Physical),
        "full-release" | "full" => Ok(Strength::FullRelease),
        _ => s.parse::<f64>().map(Strength::Factor).map_err(|_| {
            invalid(
                "--strength",
                s,
                "physical, full-release or a number such as 1.5",
            )
        }),
    }
}

fn parse_rule(r: &str) -> Result<AvalancheRule, CliError> {
    match r {
        "sequential" | "seq" => Ok(AvalancheRule::Sequential),
        "synchronous" | "sync" => Ok(AvalancheRule::Synchronous),
        "hybrid" => Ok(AvalancheRule::Hybrid),
        _ => Err(invalid("--rule", r, "sequential, synchronous or hybrid")),
    }
}

fn parse_discretization(d: &str) -> Result<Discretization, CliError> {
    match d {
        "cont" => Ok(Discretization::Cont),
        "sin" => Ok(Discretization::Sin),
        _ => Err(invalid("--discretization", d, "cont or sin")),
    }
}

fn parse_bulk(b: &str) -> Result<Bulk, CliError> {
    match b {
        "inf" | "incompressible" => Ok(Bulk::Incompressible),
        _ => b
            .parse()
            .map(Bulk::Ratio)
            .map_err(|_| invalid("--bulk", b, "a positive K/μ or inf")),
    }
}

/// Parses a preset name, suggesting the nearest one.
pub fn parse_preset(s: &str) -> Result<Preset, CliError> {
    Preset::parse(s.trim()).ok_or_else(|| {
        let names: Vec<&str> = Preset::ALL.iter().map(|p| p.name()).collect();
        let hint = did_you_mean(s, &names)
            .map(|m| format!("; did you mean `{m}`?"))
            .unwrap_or_default();
        invalid("--preset", s, &format!("{}{hint}", names.join(" or ")))
    })
}

impl ModelArgs {
    /// The preset in force (the default one unless --preset names another).
    pub fn preset(&self) -> Result<Preset, CliError> {
        self.preset
            .as_deref()
            .map(parse_preset)
            .unwrap_or(Ok(Preset::default()))
    }

    /// The preparation as a user would write it: the flag, or the preset's.
    pub fn prep_label(&self) -> String {
        match (&self.prep, self.preset()) {
            (Some(p), _) => p.clone(),
            (None, Ok(ps)) => ps.preparation().label().unwrap_or_else(|| ps.name().into()),
            (None, Err(_)) => String::new(),
        }
    }

    /// The validated parameters.
    pub fn params(&self) -> Result<ModelParams, CliError> {
        if !(4..=MAX_SIZE as i64).contains(&self.size) {
            return Err(invalid(
                "--size",
                &self.size.to_string(),
                &format!("an integer from 4 to {MAX_SIZE} (memory grows as N²)"),
            ));
        }
        let mut p = ModelParams {
            size: self.size as usize,
            kappa: self.kappa,
            lambda: self.lambda,
            eta: self.eta,
            avalanche_cap: self.avalanche_cap,
            branch_cap: self.branch_cap,
            ..self.preset()?.params(16)
        };
        if let Some(s) = &self.strength {
            p.kernel.strength = parse_strength(s)?;
        }
        if let Some(r) = &self.rule {
            p.rule = parse_rule(r)?;
        }
        if let Some(d) = &self.discretization {
            p.kernel.discretization = parse_discretization(d)?;
        }
        if let Some(b) = &self.bulk {
            p.kernel.bulk = parse_bulk(b)?;
        }
        p.validate().map_err(|e| match e {
            ModelError::InvalidParameter {
                field,
                value,
                expected,
            } => invalid(flag_of(field), &value, expected),
            other => CliError::input(other.to_string()),
        })?;
        Ok(p)
    }

    /// The validated preparation: --prep, else the preset's.
    pub fn preparation(&self) -> Result<Preparation, CliError> {
        match self.prep.as_deref().map(str::trim) {
            // "pa" names the poorly aged glass of the preset in force.
            None | Some("pa") => Ok(self.preset()?.preparation()),
            Some(s) => parse_preparation(s),
        }
    }
}

/// Parses and validates a preparation name, suggesting the nearest valid one.
pub fn parse_preparation(s: &str) -> Result<Preparation, CliError> {
    if let Some(rest) = s.trim().strip_prefix("aged:")
        && Preparation::parse(s.trim()).is_none()
    {
        let (sweeps, relax) = rest.split_once(':').unwrap_or((rest, "0"));
        let what = if sweeps.parse::<f64>().is_err() {
            format!("the number of sweeps `{sweeps}` must be a number from 0 to 1000")
        } else if relax.parse::<f64>().is_err() {
            format!(
                "the fraction of aging steps without slip `{relax}` must be a number from 0 to 1"
            )
        } else {
            "expected aged:SWEEPS or aged:SWEEPS:RELAX (e.g. aged:1.5:0.5)".to_string()
        };
        return Err(CliError::input(format!("invalid --prep {s}: {what}")));
    }
    let Some(p) = Preparation::parse(s.trim()) else {
        let hint = did_you_mean(s, &["fresh", "pa", "aged"])
            .map(|m| format!("; did you mean `{m}`?"))
            .unwrap_or_default();
        return Err(CliError::input(format!(
            "invalid --prep {s}: expected fresh, pa, aged:SWEEPS[:RELAX], law:AGE[:SWEEPS[:RELAX]] \
             or cut:CUT[:SWEEPS[:RELAX]], optionally after thermal:T: (SWEEPS a number ≥ 0, RELAX \
             the fraction of aging steps without slip, AGE the scale of the aged threshold law and \
             CUT its lower cut, in units of λ, T thermal sweeps before the aging){hint}"
        )));
    };
    p.validate().map_err(|e| match e {
        ModelError::InvalidParameter {
            field,
            value,
            expected,
        } => CliError::input(format!(
            "invalid --prep {s}: {} = {value}, expected {expected}",
            field.trim_start_matches("preparation.")
        )),
        other => CliError::input(format!("invalid --prep {s}: {other}")),
    })?;
    Ok(p)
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
            rule: Some("sync".into()),
            discretization: Some("sin".into()),
            bulk: Some("inf".into()),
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
        assert_eq!(parse_preparation("fresh").unwrap(), Preparation::Fresh);
        assert_eq!(parse_preparation("pa").unwrap(), Preparation::default());
        let m = msg(parse_preparation("frsh"));
        assert!(m.contains("did you mean `fresh`"), "{m}");
        msg(parse_preparation("aged:-1"));
        msg(parse_preparation("aged:1e9"));
    }

    #[test]
    fn a_preset_sets_strength_and_preparation_and_flags_override_it() {
        for preset in Preset::ALL {
            let m = ModelArgs {
                preset: Some(preset.name().into()),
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
