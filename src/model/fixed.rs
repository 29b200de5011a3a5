//! Fixed-point units: why the engine counts in integers, and the one rounding rule it uses.
//!
//! A stress is a function of the configuration ℓ alone. With floating point, a slip and its
//! reverse do not cancel, so after a million slips the stresses depend on the path taken and a
//! limit cycle need not repeat bit for bit. The engine therefore keeps stresses as integers,
//! which add associatively, and adds to them only integer terms that depend on nothing but the
//! slip: the slip of cell j from branch k to k + 1 adds to cell i the term
//! t = [`term`](G(r_i − r_j), Δε_{j,k}), its reverse subtracts the same t, so the stress held
//! by the engine is exactly `s0_i + Σ_j Σ_{branches k crossed by j} ±t` however ℓ was reached.
//!
//! The term is the kernel value and the increment as `f32`, multiplied in `f32` (IEEE 754,
//! correctly rounded on every machine) and rounded half to even to an integer. Every slip pass
//! (portable, AVX2, AVX-512) computes exactly this, so all agree bit for bit; in exchange for
//! the rounding (at most half a unit plus 2⁻²⁴ relative per term, about 10⁻⁶ λ) a pass needs only
//! 32-bit lanes.
//!
//! All units are relative to the threshold scale λ, so the resolution does not depend on λ:
//! stresses, 2μ × strain and plastic-strain increments share one unit, λ · 2⁻²⁰ (μ = 1, so a
//! kernel value times an increment is a stress in the same unit).
//!
//! Range: the applied stress 2μ ε is limited to ±4096 λ (checked on input); thresholds are
//! clamped at [`MAX_THRESHOLD`] (128 λ, reached only in the far tail of Weibull shapes κ < 1),
//! an increment is applied in pieces of at most [`piece_limit`] so that no term exceeds
//! [`MAX_TERM`], and a plastic strength below −[`MAX_EXCURSION`] (−256 λ, a runaway excursion)
//! stops the run with a clear error. Within these bounds every quantity a slip pass touches
//! stays within ±2³⁰ units of the applied stress, so it fits 32-bit lanes around a 64-bit base.

/// log2 of the stress (and increment) resolution, relative to λ.
pub const STRESS_BITS: i32 = 20;
/// log2 of the kernel resolution: the kernel is applied as `f32` values, so it has no fixed
/// unit; kernel × increment lands in stress units directly.
pub const KERNEL_BITS: i32 = 0;
/// log2 of the plastic-strain-increment resolution, relative to λ (the stress unit).
pub const STRAIN_INC_BITS: i32 = STRESS_BITS - KERNEL_BITS;
/// Largest |stress| / λ of the applied strain the engine accepts.
pub const MAX_STRESS_OVER_LAMBDA: f64 = 4096.0;
/// Largest threshold, in stress units (2²⁷ = 128 λ): draws beyond it are clamped.
pub const MAX_THRESHOLD: i64 = 1 << 27;
/// Largest |term| one piece of a slip may add to a cell (2²⁸ units = 256 λ).
pub const MAX_TERM: i64 = 1 << 28;
/// Largest excursion beyond threshold (2²⁸ units = 256 λ): a plastic strength below its
/// negative stops the run with `ModelError::StressOutOfRange`.
pub const MAX_EXCURSION: i64 = 1 << 28;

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

/// A kernel value as the engine applies it.
pub fn kernel_to_f32(g: f64) -> f32 {
    g as f32
}

/// Rounds half to even, for any finite `f32` (the rule of `vcvtps2dq` in the default rounding
/// mode, written with plain arithmetic so that it vectorizes on every target): below 2²³ in
/// magnitude, adding ±2²³ (the sign of x) lands where the spacing of `f32` is exactly 1, so the
/// FPU rounds half to even there and subtracting it again is exact; from 2²³ on every `f32` is
/// an integer already.
#[inline(always)]
pub fn round_half_even(x: f32) -> f32 {
    const TWO23: f32 = 8_388_608.0;
    if x.abs() < TWO23 {
        let m = TWO23.copysign(x);
        // Two separate IEEE operations (Rust never fuses them).
        (x + m) - m
    } else {
        x
    }
}

/// The integer stress term of a slip of amplitude `d` (increment units, as `f32`) at a kernel
/// value `g`: `g · d` in `f32`, rounded half to even. The engine keeps |g · d| below
/// [`MAX_TERM`]; beyond 2³¹ − 128 the term is clamped (the explicit passes give other values
/// there, so the range rule matters).
#[inline(always)]
#[allow(
    clippy::manual_clamp,
    reason = "clamp would pass a NaN through; max/min map it into range"
)]
pub fn term(g: f32, d: f32) -> i32 {
    // `max` and `min` return the other operand for a NaN, so `c` is finite, integral and in
    // range; clamping first keeps the conversion a plain (vectorizable) truncation.
    let c = round_half_even(g * d)
        .max(-2_147_483_648.0)
        .min(2_147_483_520.0);
    // SAFETY: −2³¹ ≤ c ≤ 2³¹ − 128 and c is not NaN, so it truncates to a representable i32.
    unsafe { c.to_int_unchecked::<i32>() }
}

/// The largest increment one piece of a slip may carry for a kernel whose largest |value| is
/// `max_abs_g`: every term stays below [`MAX_TERM`] and the increment is exact in `f32` (at most
/// 2²⁴).
pub fn piece_limit(max_abs_g: f32) -> i64 {
    let by_term = (MAX_TERM as f64 / (max_abs_g as f64).max(1.0)).floor() as i64;
    by_term.clamp(1, 1 << 24)
}

/// Splits an increment into the pieces a slip applies, in order: full pieces of `limit` with
/// the sign of `d`, then the rest. A slip and its reverse get the same pieces with opposite
/// signs, so their terms cancel.
#[inline]
pub fn pieces(d: i64, limit: i64) -> impl Iterator<Item = f32> {
    let mut rest = d;
    std::iter::from_fn(move || {
        if rest == 0 {
            return None;
        }
        let p = rest.clamp(-limit, limit);
        rest -= p;
        Some(p as f32)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_within_resolution() {
        let s = Scale::new(0.1);
        for &x in &[0.0, 0.0123, -0.5, 3.25] {
            assert!((s.stress_of(s.stress_to_fixed(x)) - x).abs() < 1e-7);
            assert!((s.strain_of(s.strain_to_fixed(x)) - x).abs() < 1e-7);
            assert!((s.inc_of(s.inc_to_fixed(x)) - x).abs() < 1e-7);
        }
    }

    #[test]
    fn units_compose() {
        // kernel × increment is a stress: G = 1, Δε = λ gives a stress λ (μ = 1, σ = G Δε).
        let s = Scale::new(0.1);
        let t = term(1.0, s.inc_to_fixed(0.1) as f32);
        assert!((s.stress_of(t as i64) - 0.1).abs() < 1e-15);
    }

    #[test]
    fn strain_range_is_relative_to_lambda() {
        assert!(Scale::new(0.1).strain_in_range(1.0));
        assert!(!Scale::new(1e-6).strain_in_range(1.0));
        assert!(!Scale::new(0.1).strain_in_range(f64::NAN));
    }

    #[test]
    fn rounding_is_half_to_even_everywhere() {
        let mut s = 7u64;
        for k in 0..200_000 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            // Values of every magnitude up to 2³⁰, half-integers included.
            let x = if k % 4 == 0 {
                ((s >> 40) as i64 - (1 << 23)) as f32 + 0.5
            } else {
                f32::from_bits(((s >> 33) as u32 % 0x4E80_0000) | ((s as u32 & 1) << 31))
            };
            assert_eq!(round_half_even(x), x.round_ties_even(), "{x}");
        }
        assert_eq!(round_half_even(2.5), 2.0);
        assert_eq!(round_half_even(-3.5), -4.0);
        assert_eq!(round_half_even(8_388_607.5), 8_388_608.0);
    }

    #[test]
    fn a_term_and_its_reverse_cancel() {
        for (g, d) in [(0.159_04_f32, 12345.0f32), (-1.137, 999_999.0), (3e-5, 1.0)] {
            assert_eq!(term(g, d), -term(g, -d));
        }
    }

    #[test]
    fn pieces_are_symmetric_and_sum_to_the_increment() {
        for d in [0i64, 5, -5, 100, -100, 1 << 30] {
            let p: Vec<f32> = pieces(d, 7).collect();
            let q: Vec<f32> = pieces(-d, 7).collect();
            assert_eq!(p.iter().map(|&x| x as i64).sum::<i64>(), d);
            assert!(p.iter().zip(&q).all(|(a, b)| *a == -*b));
        }
        assert_eq!(piece_limit(1.14), 1 << 24);
        assert_eq!(piece_limit(100.0), (MAX_TERM as f64 / 100.0) as i64);
    }
}
