//! Portable random numbers: seeded ChaCha8 streams and our own samplers.
//!
//! `rand`'s distribution code is allowed to change values between releases, so every draw that
//! ends up in a result goes through the samplers here, built on the raw words alone. The maths
//! is our own logarithm ([`ln`]), IEEE `sqrt` and, for shapes other than κ = 1, 2, the pure-Rust
//! `libm` crate, so that a threshold has the same bits on every machine.

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};

use super::pass::{Isa, IsaKind};

/// SplitMix64 finaliser: a cheap bijective mixer used to derive keys and hash configurations.
#[inline]
pub(crate) fn mix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Purposes that get independent ChaCha keys from one user seed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Domain {
    /// The quenched branch stacks.
    Landscape = 1,
    /// The renewal draws of sample preparation.
    Preparation = 2,
}

/// A ChaCha8 generator keyed by (seed, domain), positioned at the start of stream 0.
pub(crate) fn keyed_rng(seed: u64, domain: Domain) -> ChaCha8Rng {
    let mut key = [0u8; 32];
    let mut z = seed ^ ((domain as u64) << 56);
    for chunk in key.chunks_exact_mut(8) {
        z = mix64(z);
        chunk.copy_from_slice(&z.to_le_bytes());
    }
    ChaCha8Rng::from_seed(key)
}

/// Draws from a generator through samplers whose values are fixed by this crate.
pub(crate) trait Draw {
    /// The next raw 64-bit word.
    fn word(&mut self) -> u64;
    /// A uniform number in the open interval (0, 1), with 52 random bits.
    fn open01(&mut self) -> f64 {
        open01(self.word())
    }
}

impl Draw for ChaCha8Rng {
    #[inline]
    fn word(&mut self) -> u64 {
        self.next_u64()
    }
}

/// Maps a raw word to (0, 1): the midpoint of one of 2^52 equal bins, never 0 or 1 (every
/// midpoint is exactly representable, so none rounds up to 1).
#[inline]
pub(crate) fn open01(w: u64) -> f64 {
    ((w >> 12) as f64 + 0.5) * (1.0 / (1u64 << 52) as f64)
}

/// Maps a raw 32-bit word to (0, 1): the midpoint of one of 2³² equal bins (exact in f64).
/// A branch of the landscape takes three such words; 32 bits resolve the Weibull law down to a
/// tail probability of 10⁻¹⁰ (κ = 2: thresholds up to 4.8 λ), far beyond what any run visits.
#[inline]
pub(crate) fn open01_u32(w: u32) -> f64 {
    (w as f64 + 0.5) * (1.0 / (1u64 << 32) as f64)
}

/// The natural logarithm of a positive normal `f64`, by our own fixed recipe, so that it gives
/// the same bits everywhere and is cheap: x = m·2^k with m in [√½, √2), then
/// ln m = 2 atanh(s), s = (m − 1)/(m + 1), as an odd series to s¹⁷ (|s| ≤ 0.172, so the first
/// omitted term is below 10⁻¹⁵ of ln m). Plain IEEE operations in a fixed order, no fused
/// multiply-add (Rust never contracts), so every machine computes the same value.
#[inline(always)]
pub(crate) fn ln(x: f64) -> f64 {
    const SQRT2: f64 = std::f64::consts::SQRT_2;
    let bits = x.to_bits();
    // The exponent as i32 (exactly the same value as f64) so that the conversion vectorizes.
    let mut k = ((bits >> 52) & 0x7FF) as i32 - 1023;
    let mut m = f64::from_bits((bits & 0x000F_FFFF_FFFF_FFFF) | 0x3FF0_0000_0000_0000);
    if m > SQRT2 {
        m *= 0.5;
        k += 1;
    }
    let f = m - 1.0;
    let s = f / (2.0 + f);
    let z = s * s;
    let tail = 1.0 / 11.0 + z * (1.0 / 13.0 + z * (1.0 / 15.0 + z * (1.0 / 17.0)));
    let poly =
        1.0 + z * (1.0 / 3.0 + z * (1.0 / 5.0 + z * (1.0 / 7.0 + z * (1.0 / 9.0 + z * tail))));
    k as f64 * std::f64::consts::LN_2 + 2.0 * s * poly
}

/// A Weibull(κ, 1) variate from a uniform u in (0,1), by inversion: (−ln u)^{1/κ}.
///
/// The logarithm is [`ln`]; κ = 2 (the paper's value) then uses `sqrt`, which IEEE 754 rounds
/// correctly; other shapes use `libm::pow`, which is portable because it is plain Rust.
#[inline]
pub(crate) fn weibull_unit(u: f64, kappa: f64) -> f64 {
    let t = -ln(u);
    if kappa == 2.0 {
        t.sqrt()
    } else if kappa == 1.0 {
        t
    } else {
        libm::pow(t, 1.0 / kappa)
    }
}

/// A threshold in engine stress units from a uniform u: Weibull(κ, λ) rounded to nearest,
/// clamped at [`MAX_THRESHOLD`](super::fixed::MAX_THRESHOLD).
#[inline]
pub(crate) fn threshold_units(u: f64, kappa: f64) -> i64 {
    units_of(weibull_unit(u, kappa))
}

/// [`threshold_units`] for a Weibull law of scale `scale`·λ conditioned on σ ≥ `cut`·λ (the
/// aged laws of docs/model.md §5.7), by inversion: with w = (−ln U)^{1/κ}, the variate in units
/// of λ is scale·(w^κ + (cut/scale)^κ)^{1/κ} (the plain scaled variate when `cut` is 0).
pub(crate) fn scaled_threshold_units(u: f64, kappa: f64, scale: f64, cut: f64) -> i64 {
    let w = weibull_unit(u, kappa);
    if cut == 0.0 {
        return units_of(scale * w);
    }
    let c = cut / scale;
    let t = if kappa == 2.0 {
        (w * w + c * c).sqrt()
    } else {
        libm::pow(libm::pow(w, kappa) + libm::pow(c, kappa), 1.0 / kappa)
    };
    units_of(scale * t)
}

/// A threshold (in units of λ, ≥ 0) in engine stress units: rounded to nearest by adding ½ and
/// truncating (no libm call), clamped at `MAX_THRESHOLD`. Clamping before the conversion gives
/// the same integer as after it and lets the conversion go through 32 bits, which vectorizes.
#[inline(always)]
fn units_of(v: f64) -> i64 {
    let scale = (super::fixed::STRESS_BITS as f64).exp2();
    let x = (v * scale + 0.5).min(super::fixed::MAX_THRESHOLD as f64);
    if !(0.0..=super::fixed::MAX_THRESHOLD as f64).contains(&x) {
        // Not reached (a Weibull variate is finite and ≥ 0); keeps the conversion below sound.
        return 0;
    }
    // SAFETY: 0 ≤ x ≤ 2²⁷ (checked above), so x truncates to a representable i32.
    unsafe { x.to_int_unchecked::<i32>() as i64 }
}

/// [`threshold_units`] of `open01_u32(w)` for every word, in a form the compiler vectorizes
/// (the values are those of the one-at-a-time function, bit for bit: the same IEEE operations
/// on each element, which no instruction set changes). The κ = 2 law runs in the instruction set
/// [`weibull2_variant`] picks for `isa` (the Physics' one, so `--isa portable` reaches it).
pub(crate) fn thresholds_u32(isa: Isa, words: &[u32], kappa: f64, out: &mut [i64]) {
    assert_eq!(words.len(), out.len());
    if kappa != 2.0 {
        for (o, &w) in out.iter_mut().zip(words) {
            *o = threshold_units(open01_u32(w), kappa);
        }
        return;
    }
    match weibull2_variant(isa) {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: weibull2_variant gives Avx512 only if the processor has AVX-512 F and DQ.
        IsaKind::Avx512 => unsafe { weibull2_avx512(words, out) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: weibull2_variant gives Avx2 only if the processor has AVX2.
        IsaKind::Avx2 => unsafe { weibull2_avx2(words, out) },
        _ => weibull2(words, out),
    }
}

/// The instruction set the κ = 2 thresholds of `thresholds_u32` (the landscape's sampler) run
/// in for `isa`: the same, except that AVX-512 also needs DQ (for the conversions) and falls
/// back to AVX2 without it. The portable variant stays portable.
pub fn weibull2_variant(isa: Isa) -> IsaKind {
    match isa.kind() {
        IsaKind::Portable => IsaKind::Portable,
        #[cfg(target_arch = "x86_64")]
        IsaKind::Avx512 if std::is_x86_feature_detected!("avx512dq") => IsaKind::Avx512,
        #[cfg(target_arch = "x86_64")]
        IsaKind::Avx512 | IsaKind::Avx2 if std::is_x86_feature_detected!("avx2") => IsaKind::Avx2,
        _ => IsaKind::Portable,
    }
}

/// The κ = 2 thresholds of [`thresholds_u32`].
#[inline(always)]
fn weibull2(words: &[u32], out: &mut [i64]) {
    for (o, &w) in out.iter_mut().zip(words) {
        *o = units_of((-ln(open01_u32(w))).sqrt());
    }
}

/// [`weibull2`] compiled for AVX2 (4 values per vector).
///
/// # Safety
/// The processor must support AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn weibull2_avx2(words: &[u32], out: &mut [i64]) {
    weibull2(words, out)
}

/// [`weibull2`] compiled for AVX-512 (8 values per vector).
///
/// # Safety
/// The processor must support AVX-512 F and DQ.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq")]
unsafe fn weibull2_avx512(words: &[u32], out: &mut [i64]) {
    weibull2(words, out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_words_do_not_change() {
        // If a dependency update changes the stream, every stored scenario would diverge: pin it.
        let mut r = keyed_rng(42, Domain::Landscape);
        let w: Vec<u64> = (0..3).map(|_| r.word()).collect();
        let mut again = keyed_rng(42, Domain::Landscape);
        assert_eq!(w, (0..3).map(|_| again.word()).collect::<Vec<_>>());
        let other = keyed_rng(42, Domain::Preparation).word();
        assert_ne!(w[0], other);
        assert_eq!(w, GOLDEN);
    }

    const GOLDEN: [u64; 3] = [
        2708124816067944616,
        1771791208911124472,
        14895920340560311448,
    ];

    #[test]
    fn open01_is_open() {
        assert!(open01(0) > 0.0);
        assert!(open01(u64::MAX) < 1.0);
    }

    #[test]
    fn ln_is_accurate_over_the_unit_interval() {
        let mut worst = 0.0f64;
        for k in 0..100_000u64 {
            let w = (k.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 32) as u32;
            for x in [open01_u32(w), open01(k.wrapping_mul(0xD1B5_4A32_D192_ED03))] {
                let err = (ln(x) - libm::log(x)).abs() / libm::log(x).abs().max(1e-300);
                worst = worst.max(err);
            }
        }
        assert!(worst < 1e-13, "relative error {worst}");
        assert_eq!(ln(1.0), 0.0);
        assert!((ln(2.0) - std::f64::consts::LN_2).abs() < 1e-16);
        assert!((ln(1e-300) - libm::log(1e-300)).abs() < 1e-12);
    }

    #[test]
    fn the_batch_sampler_equals_the_single_one() {
        let words: Vec<u32> = (0..10_000u64)
            .map(|k| (k.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 29) as u32)
            .chain([0, 1, u32::MAX, u32::MAX - 1])
            .collect();
        for isa in Isa::all_supported() {
            for kappa in [2.0, 1.0, 0.5, 3.7] {
                let mut out = vec![0i64; words.len()];
                thresholds_u32(isa, &words, kappa, &mut out);
                for (&w, &o) in words.iter().zip(&out) {
                    assert_eq!(
                        o,
                        threshold_units(open01_u32(w), kappa),
                        "{} κ={kappa} w={w}",
                        isa.name()
                    );
                }
            }
        }
        // The clamp: κ = 0.5 reaches 128 λ in the far tail.
        let mut out = [0i64; 1];
        thresholds_u32(Isa::PORTABLE, &[0], 0.5, &mut out);
        assert_eq!(out[0], crate::model::fixed::MAX_THRESHOLD);
    }

    #[test]
    fn the_thresholds_run_in_the_instruction_set_they_are_given() {
        // `--isa portable` reaches the sampler: the portable variant is the one taken, and the
        // native one (the best this processor has) gives the same thresholds, bit for bit.
        assert_eq!(weibull2_variant(Isa::PORTABLE), IsaKind::Portable);
        let native = Isa::detect();
        let picked = weibull2_variant(native);
        assert!(picked.supported());
        if native.kind() == IsaKind::Avx2 {
            assert_eq!(picked, IsaKind::Avx2);
        }
        let words: Vec<u32> = (0..4096u64)
            .map(|k| (k.wrapping_mul(0xD1B5_4A32_D192_ED03) >> 32) as u32)
            .collect();
        let (mut portable, mut fast) = (vec![0i64; words.len()], vec![0i64; words.len()]);
        thresholds_u32(Isa::PORTABLE, &words, 2.0, &mut portable);
        thresholds_u32(native, &words, 2.0, &mut fast);
        assert_eq!(portable, fast, "{} against portable", native.name());
    }

    #[test]
    fn weibull_moments_match_theory() {
        // Mean of Weibull(2, 1) is Γ(3/2) = √π/2.
        let mut r = keyed_rng(7, Domain::Landscape);
        let n = 200_000;
        let m: f64 = (0..n).map(|_| weibull_unit(r.open01(), 2.0)).sum::<f64>() / n as f64;
        assert!((m - 0.886_226_925).abs() < 0.005, "mean {m}");
        let m1: f64 = (0..n).map(|_| weibull_unit(r.open01(), 1.0)).sum::<f64>() / n as f64;
        assert!((m1 - 1.0).abs() < 0.01, "mean {m1}");
        // κ = 0.5 goes through pow: mean Γ(3) = 2.
        let m5: f64 = (0..n).map(|_| weibull_unit(r.open01(), 0.5)).sum::<f64>() / n as f64;
        assert!((m5 - 2.0).abs() < 0.1, "mean {m5}");
    }
}
