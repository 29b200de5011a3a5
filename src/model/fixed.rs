//! Fixed-point units: why the engine counts in integers.
//!
//! A stress is a function of the configuration ℓ alone. With floating point, a slip and its
//! reverse do not cancel, so after a million slips the stresses depend on the path taken and a
//! limit cycle need not repeat bit for bit. Integers add associatively (even when they wrap), so
//! the stresses held by the engine are exactly `s0 + Σ_j G(r_i − r_j) ε^p_j` however the
//! configuration was reached.
//!
//! All units are relative to the threshold scale λ, so the resolution does not depend on λ:
//! - stress (and 2μ × strain):  1 unit = λ · 2⁻⁵⁰;
//! - kernel entries:            1 unit = 2⁻²⁸;
//! - plastic-strain increments: 1 unit = λ · 2⁻²²,
//!
//! so that kernel × increment lands in stress units. The stress range is ±2¹³ λ, which bounds the
//! applied strain to a few thousand λ (checked on input).

/// log2 of the stress resolution, relative to λ.
pub const STRESS_BITS: i32 = 50;
/// log2 of the kernel resolution.
pub const KERNEL_BITS: i32 = 28;
/// log2 of the plastic-strain-increment resolution, relative to λ.
pub const STRAIN_INC_BITS: i32 = STRESS_BITS - KERNEL_BITS;
/// Largest |stress| / λ the representation supports with margin for intermediate sums.
pub const MAX_STRESS_OVER_LAMBDA: f64 = 4096.0;

/// Conversions between physical values and the engine's integers for one threshold scale λ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scale {
    lambda: f64,
}

impl Scale {
    /// The scale for threshold parameter λ (> 0).
    pub fn new(lambda: f64) -> Self {
        Scale { lambda }
    }

    /// λ.
    pub fn lambda(&self) -> f64 {
        self.lambda
    }

    /// A stress (μ = 1) in engine units, rounded to nearest.
    pub fn stress_to_fixed(&self, s: f64) -> i64 {
        (s / self.lambda * (STRESS_BITS as f64).exp2()).round() as i64
    }

    /// Engine stress units back to a stress.
    pub fn stress_of(&self, v: i64) -> f64 {
        v as f64 * (-STRESS_BITS as f64).exp2() * self.lambda
    }

    /// Same as [`Scale::stress_of`] for a 128-bit sum.
    pub fn stress_of_wide(&self, v: i128) -> f64 {
        v as f64 * (-STRESS_BITS as f64).exp2() * self.lambda
    }

    /// An applied strain ε in engine units of 2μ ε (the uniform elastic stress it adds).
    pub fn strain_to_fixed(&self, eps: f64) -> i64 {
        self.stress_to_fixed(2.0 * eps)
    }

    /// Engine units of 2μ ε back to the strain ε.
    pub fn strain_of(&self, v: i64) -> f64 {
        0.5 * self.stress_of(v)
    }

    /// A plastic-strain increment in engine units.
    pub fn inc_to_fixed(&self, de: f64) -> i64 {
        (de / self.lambda * (STRAIN_INC_BITS as f64).exp2()).round() as i64
    }

    /// Engine increment units back to a plastic strain.
    pub fn inc_of(&self, v: i64) -> f64 {
        v as f64 * (-STRAIN_INC_BITS as f64).exp2() * self.lambda
    }

    /// Whether |ε| can be represented with room for the stresses it induces.
    pub fn strain_in_range(&self, eps: f64) -> bool {
        eps.is_finite() && 2.0 * eps.abs() / self.lambda < MAX_STRESS_OVER_LAMBDA
    }

    /// The largest strain amplitude accepted for this λ.
    pub fn max_strain(&self) -> f64 {
        0.5 * MAX_STRESS_OVER_LAMBDA * self.lambda
    }
}

/// A kernel entry in engine units.
pub fn kernel_to_fixed(g: f64) -> i32 {
    (g * (KERNEL_BITS as f64).exp2()).round() as i32
}

/// Engine kernel units back to a value.
pub fn kernel_of(v: i32) -> f64 {
    v as f64 * (-KERNEL_BITS as f64).exp2()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_within_resolution() {
        let s = Scale::new(0.1);
        for &x in &[0.0, 0.0123, -0.5, 3.25] {
            assert!((s.stress_of(s.stress_to_fixed(x)) - x).abs() < 1e-15);
            assert!((s.strain_of(s.strain_to_fixed(x)) - x).abs() < 1e-15);
            assert!((s.inc_of(s.inc_to_fixed(x)) - x).abs() < 1e-7);
        }
        assert_eq!(kernel_of(kernel_to_fixed(-1.0)), -1.0);
    }

    #[test]
    fn units_compose() {
        // kernel × increment is a stress: G = 1, Δε = λ gives a stress λ (μ = 1, σ = G Δε).
        let s = Scale::new(0.1);
        let prod = kernel_to_fixed(1.0) as i64 * s.inc_to_fixed(0.1);
        assert!((s.stress_of(prod) - 0.1).abs() < 1e-15);
    }

    #[test]
    fn strain_range_is_relative_to_lambda() {
        assert!(Scale::new(0.1).strain_in_range(1.0));
        assert!(!Scale::new(1e-6).strain_in_range(1.0));
        assert!(!Scale::new(0.1).strain_in_range(f64::NAN));
    }
}
