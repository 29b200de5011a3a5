//! Checks on command-line values shared by the subcommands: model parameters, preparation,
//! training amplitude and cycle count. Every failure is a [`CliError::input`] (exit code 2) that
//! names the flag, the value and what is allowed.

use clap::Args;

use super::CliError;
use crate::io::did_you_mean;
use crate::model::{ModelError, ModelParams, Preparation};

/// The model flags common to the subcommands that build a lattice.
#[derive(Debug, Clone, Args)]
pub struct ModelArgs {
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
    /// Landscape seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Preparation: fresh, pa (poorly aged), aged:SWEEPS or aged:SWEEPS:RELAX (RELAX: the
    /// fraction of aging steps that renew the weakest cell without a slip).
    #[arg(long, default_value = "pa")]
    pub prep: String,
    /// Stop an avalanche after this many slips (0: the default, 100·N² + 10⁵).
    #[arg(long, default_value_t = 0)]
    pub avalanche_cap: u64,
    /// Stop when the landscape holds this many branches (0: the default, 5·10⁷ ≈ 1.2 GB).
    #[arg(long, default_value_t = 0)]
    pub branch_cap: u64,
}

impl Default for ModelArgs {
    fn default() -> Self {
        let p = ModelParams::default();
        ModelArgs {
            size: p.size as i64,
            kappa: p.kappa,
            lambda: p.lambda,
            eta: p.eta,
            seed: 1,
            prep: "pa".into(),
            avalanche_cap: 0,
            branch_cap: 0,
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
        other => other,
    }
}

impl ModelArgs {
    /// The validated parameters.
    pub fn params(&self) -> Result<ModelParams, CliError> {
        if !(4..=crate::model::params::MAX_SIZE as i64).contains(&self.size) {
            return Err(CliError::input(format!(
                "invalid --size {}: expected an integer from 4 to {} (memory grows as N²)",
                self.size,
                crate::model::params::MAX_SIZE
            )));
        }
        let p = ModelParams {
            size: self.size as usize,
            kappa: self.kappa,
            lambda: self.lambda,
            eta: self.eta,
            avalanche_cap: self.avalanche_cap,
            branch_cap: self.branch_cap,
            ..ModelParams::default()
        };
        p.validate().map_err(|e| match e {
            ModelError::InvalidParameter {
                field,
                value,
                expected,
            } => CliError::input(format!(
                "invalid {} {value}: expected {expected}",
                flag_of(field)
            )),
            other => CliError::input(other.to_string()),
        })?;
        Ok(p)
    }

    /// The validated preparation.
    pub fn preparation(&self) -> Result<Preparation, CliError> {
        parse_preparation(&self.prep)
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
            "unknown preparation `{s}`: expected fresh, pa, aged:SWEEPS or aged:SWEEPS:RELAX \
             (SWEEPS a number ≥ 0, RELAX the fraction of aging steps without slip){hint}"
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

/// Checks a training amplitude: finite, positive and representable at this λ.
pub fn amplitude(flag: &str, a: f64, params: &ModelParams) -> Result<f64, CliError> {
    if !a.is_finite() || a <= 0.0 {
        return Err(CliError::input(format!(
            "invalid {flag} {a}: expected a positive strain amplitude, e.g. 0.05"
        )));
    }
    if params.check_strain("amplitude", a).is_err() {
        return Err(CliError::input(format!(
            "invalid {flag} {a}: the largest strain the engine represents at λ = {} is {:e} \
             (a few thousand λ); lower the amplitude or raise --lambda",
            params.lambda,
            params.scale().max_strain()
        )));
    }
    Ok(a)
}

/// Checks a cycle count: at least one.
pub fn cycles(flag: &str, c: i64) -> Result<u64, CliError> {
    if c < 1 {
        return Err(CliError::input(format!(
            "invalid {flag} {c}: expected at least 1 cycle"
        )));
    }
    Ok(c as u64)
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
        base.params().unwrap();
        let m = msg(ModelArgs {
            size: 3,
            ..base.clone()
        }
        .params());
        assert!(m.contains("--size 3"), "{m}");
        let m = msg(ModelArgs {
            size: -5,
            ..base.clone()
        }
        .params());
        assert!(m.contains("--size -5"), "{m}");
        let m = msg(ModelArgs {
            size: 100_000,
            ..base.clone()
        }
        .params());
        assert!(m.contains("1024"), "{m}");
        let m = msg(ModelArgs {
            lambda: 0.0,
            ..base.clone()
        }
        .params());
        assert!(m.contains("--lambda 0"), "{m}");
        let m = msg(ModelArgs {
            kappa: -1.0,
            ..base.clone()
        }
        .params());
        assert!(m.contains("--kappa -1"), "{m}");
        let m = msg(ModelArgs {
            eta: -0.5,
            ..base.clone()
        }
        .params());
        assert!(m.contains("--eta -0.5"), "{m}");
        let m = msg(ModelArgs {
            lambda: f64::NAN,
            ..base
        }
        .params());
        assert!(m.contains("NaN"), "{m}");
    }

    #[test]
    fn preparations() {
        assert_eq!(parse_preparation("fresh").unwrap(), Preparation::Fresh);
        assert_eq!(parse_preparation("pa").unwrap(), Preparation::POORLY_AGED);
        let m = msg(parse_preparation("frsh"));
        assert!(m.contains("did you mean `fresh`"), "{m}");
        msg(parse_preparation("aged:-1"));
        msg(parse_preparation("aged:1e9"));
    }

    #[test]
    fn amplitudes_and_cycles() {
        let p = ModelParams::default();
        assert_eq!(amplitude("--amp", 0.05, &p).unwrap(), 0.05);
        for a in [f64::NAN, -0.1, 0.0, f64::INFINITY, 1e6] {
            let m = msg(amplitude("--amp", a, &p));
            assert!(m.contains("--amp"), "{m}");
        }
        assert_eq!(cycles("--cycles", 3).unwrap(), 3);
        msg(cycles("--cycles", 0));
        msg(cycles("--cycles", -2));
    }
}
