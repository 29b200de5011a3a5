//! Checks on command-line values shared by the subcommands: driving amplitudes and cycle counts
//! (the model flags are in [`super::model_args`]). Every failure is a [`CliError::input`] (exit
//! code 2) that names the flag, the value and what is allowed.

use super::CliError;
use crate::model::ModelParams;
use crate::protocol::check_amplitude;

/// Checks a driving amplitude flag with the one amplitude rule
/// ([`crate::protocol::check_amplitude`]).
pub fn amplitude(flag: &str, a: f64, params: &ModelParams) -> Result<f64, CliError> {
    check_amplitude(flag, a, params.scale()).map_err(CliError::input)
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
