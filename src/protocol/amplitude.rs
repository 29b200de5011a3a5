//! The one check on a driving amplitude (training ε_T or read-out ε_R), wherever it comes from:
//! a command-line flag, a scenario or config file, an explorer prompt or a library call. Every
//! caller names the value the way its user wrote it (`--amp`, `protocol.amplitude`, `ε_T`), and
//! the message is the same.

use crate::model::fixed::Scale;

/// Why an amplitude is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AmplitudeError {
    /// NaN, infinite, zero or negative.
    #[error("invalid {what} {value}: expected a positive strain amplitude, e.g. 0.05")]
    NotPositive {
        /// How the caller's user named the value (`--amp`, `protocol.amplitude`, …).
        what: String,
        /// The value given.
        value: f64,
    },
    /// Larger than the fixed-point strain range of the engine at this λ.
    #[error(
        "invalid {what} {value}: the largest strain the engine represents at λ = {lambda} is \
         {max:e} (a few thousand λ); lower the amplitude or raise λ"
    )]
    TooLarge {
        /// How the caller's user named the value.
        what: String,
        /// The value given.
        value: f64,
        /// The threshold scale λ that sets the range.
        lambda: f64,
        /// The largest representable strain.
        max: f64,
    },
}

/// Checks a driving amplitude: a finite, positive strain the engine can represent at the threshold
/// scale of `scale` (`params.scale()`, `lattice.scale()`). Returns the amplitude unchanged.
pub fn check_amplitude(what: &str, value: f64, scale: Scale) -> Result<f64, AmplitudeError> {
    if !(value.is_finite() && value > 0.0) {
        return Err(AmplitudeError::NotPositive {
            what: what.to_string(),
            value,
        });
    }
    if !scale.strain_in_range(value) {
        return Err(AmplitudeError::TooLarge {
            what: what.to_string(),
            value,
            lambda: scale.lambda(),
            max: scale.max_strain(),
        });
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_rule_one_wording() {
        let p = crate::model::ModelParams::default().scale();
        assert_eq!(check_amplitude("--amp", 0.05, p), Ok(0.05));
        for bad in [0.0, -0.05, f64::NAN, f64::INFINITY] {
            let e = check_amplitude("--amp", bad, p).unwrap_err();
            assert!(matches!(e, AmplitudeError::NotPositive { .. }), "{bad}");
            assert_eq!(
                e.to_string(),
                format!("invalid --amp {bad}: expected a positive strain amplitude, e.g. 0.05")
            );
        }
        let e = check_amplitude("ε_T", 1e9, p).unwrap_err();
        assert!(matches!(e, AmplitudeError::TooLarge { .. }));
        assert!(
            e.to_string()
                .starts_with("invalid ε_T 1000000000: the largest"),
            "{e}"
        );
    }
}
