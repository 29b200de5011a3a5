//! The lattice Eshelby propagator G(r), computed once per lattice and kept as a real-space table.
//!
//! In Fourier space (docs/model.md §3.2), Ĝ(q ≠ 0) = −8 a μ* q_x² q_y² / q⁴ with
//! μ* = μK/(K+μ), and Ĝ(0) = −2μ (strain control: one slip of δe lowers the mean stress by
//! 2μ δe/N²). `a` is the kernel-strength factor of docs/model.md §3.4. The table is inverted with
//! rustfft's scalar planner, whose output does not depend on which SIMD unit the machine has.

use std::fmt;
use std::str::FromStr;

use rustfft::FftPlannerScalar;
use rustfft::num_complex::Complex64;
use serde::{Deserialize, Serialize};

use super::fixed::kernel_to_f32;
use super::words::{Choice, WordError, Words, word_of};

/// How the continuum wave vector is put on the lattice (docs/model.md §3.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Discretization {
    /// The continuum formula at the FFT wave vectors q = 2πk/N (default).
    #[default]
    Cont,
    /// The finite-difference symbol q → 2 sin(q/2).
    Sin,
}

/// Elastic compressibility: the 2D bulk modulus K in units of μ.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Bulk {
    /// K → ∞ (default): μ* = μ.
    #[default]
    Incompressible,
    /// A finite K/μ > 0: μ* = μ K/(K+μ).
    Ratio(f64),
}

/// The factor on the q ≠ 0 part of the kernel (docs/model.md §3.4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Strength {
    /// a = 1: the physical lattice kernel, self term ≈ −1.14.
    Physical,
    /// a chosen so that G(0,0) = −2μ exactly: a slipping cell releases its own plastic stress.
    FullRelease,
    /// Any factor a > 0.
    Factor(f64),
}

impl Strength {
    /// The `paper` preset's strength, a = 1.65 (docs/model.md §13), the default.
    pub const PAPER: Strength = Strength::Factor(1.65);
}

/// The default preset's strength (docs/model.md §13), so that a file that leaves the strength
/// out gets the same model as every other entry point.
impl Default for Strength {
    fn default() -> Self {
        Strength::PAPER
    }
}

impl fmt::Display for Discretization {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Discretization::Cont => "cont",
            Discretization::Sin => "sin",
        })
    }
}

impl FromStr for Discretization {
    type Err = WordError;
    fn from_str(s: &str) -> Result<Discretization, WordError> {
        word_of(
            s,
            &[("cont", Discretization::Cont), ("sin", Discretization::Sin)],
            "cont or sin",
            &["cont", "sin"],
        )
    }
}

impl Words for Discretization {
    const CHOICES: &'static [Choice] = &[
        Choice {
            word: "cont",
            means: "the continuum formula at the FFT wave vectors (default)",
        },
        Choice {
            word: "sin",
            means: "the finite-difference symbol, q → 2 sin(q/2)",
        },
    ];
}

impl fmt::Display for Bulk {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Bulk::Incompressible => f.write_str("incompressible"),
            Bulk::Ratio(k) => write!(f, "{k}"),
        }
    }
}

impl FromStr for Bulk {
    type Err = WordError;
    fn from_str(s: &str) -> Result<Bulk, WordError> {
        let t = s.trim();
        if t == "incompressible" {
            return Ok(Bulk::Incompressible);
        }
        // A number that is not finite (`inf`) is no ratio; incompressible is written as such.
        t.parse::<f64>()
            .ok()
            .filter(|k| k.is_finite())
            .map(Bulk::Ratio)
            .ok_or_else(|| {
                WordError::unknown(
                    t,
                    "incompressible or a positive K/μ such as 3",
                    &["incompressible"],
                )
            })
    }
}

impl Words for Bulk {
    const CHOICES: &'static [Choice] = &[
        Choice {
            word: "incompressible",
            means: "K → ∞, μ* = μ (default)",
        },
        Choice {
            word: "K",
            means: "a number: the 2D bulk modulus K/μ > 0",
        },
    ];
}

impl fmt::Display for Strength {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Strength::Physical => f.write_str("physical"),
            Strength::FullRelease => f.write_str("full-release"),
            Strength::Factor(a) => write!(f, "{a}"),
        }
    }
}

impl FromStr for Strength {
    type Err = WordError;
    fn from_str(s: &str) -> Result<Strength, WordError> {
        let t = s.trim();
        match t {
            "physical" => Ok(Strength::Physical),
            "full-release" => Ok(Strength::FullRelease),
            _ => t.parse().map(Strength::Factor).map_err(|_| {
                WordError::unknown(
                    t,
                    "physical, full-release or a number such as 1.5",
                    &["physical", "full-release"],
                )
            }),
        }
    }
}

impl Words for Strength {
    const CHOICES: &'static [Choice] = &[
        Choice {
            word: "physical",
            means: "a = 1: the lattice kernel as elasticity gives it",
        },
        Choice {
            word: "full-release",
            means: "a such that G(0,0) = −2μ: a slip releases its own stress",
        },
        Choice {
            word: "A",
            means: "a number: the factor a on the q ≠ 0 part, 0 < a ≤ 10 (paper preset: 1.65)",
        },
    ];
}

/// Everything that determines the propagator of an N×N lattice.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct KernelParams {
    /// Lattice discretization of the wave vector.
    pub discretization: Discretization,
    /// Compressibility.
    pub bulk: Bulk,
    /// Strength of the q ≠ 0 part.
    pub strength: Strength,
    /// An approximation: keep G(r) only for |r| ≤ cutoff (in cells, minimal periodic image) and
    /// spread the rest as a uniform term, so the sum rule (the macroscopic stress drop) stays
    /// exact. A slip then costs O(cutoff·N) instead of O(N²). None (default): the exact kernel.
    pub cutoff: Option<f64>,
}

/// The propagator of one lattice, in real space, in `f64` and as the `f32` values the engine
/// applies (see `fixed::term`).
#[derive(Debug, Clone)]
pub struct Kernel {
    n: usize,
    factor: f64,
    /// G(dx, dy) at index dy·N + dx, μ = 1, q = 0 term included.
    real: Vec<f64>,
    /// The same table as the engine applies it (see `fixed`).
    table32: Vec<f32>,
}

/// The pieces of the propagator's spectrum: μ*, the unit-strength symbol at every q, its sum
/// over q ≠ 0 times μ* (which the full-release normalization needs) and the strength factor a.
struct Symbol {
    mu_star: f64,
    shape: Vec<f64>,
    sum: f64,
    factor: f64,
}

impl Symbol {
    fn of(n: usize, p: &KernelParams) -> Symbol {
        let mu_star = match p.bulk {
            Bulk::Incompressible => 1.0,
            Bulk::Ratio(k) => k / (k + 1.0),
        };
        let shape = shape_table(n, p.discretization);
        // Σ_{q≠0} of the unit-strength symbol, needed by the full-release normalization.
        let sum: f64 = shape.iter().sum::<f64>() * mu_star;
        let factor = match p.strength {
            Strength::Physical => 1.0,
            Strength::Factor(a) => a,
            Strength::FullRelease => (2.0 - 2.0 * (n * n) as f64) / sum,
        };
        Symbol {
            mu_star,
            shape,
            sum,
            factor,
        }
    }
}

impl KernelParams {
    /// The self term G(0,0) of the exact N×N propagator (μ = 1): the mean of its spectrum,
    /// (−2 + a·Σ_{q≠0} Ĝ₁(q))/N², without building the table. A slipping cell's own stress
    /// drops by |G(0,0)| times its plastic strain (docs/model.md §2.3).
    pub fn self_term(&self, n: usize) -> f64 {
        let s = Symbol::of(n, self);
        (-2.0 + s.factor * s.sum) / (n * n) as f64
    }
}

impl Kernel {
    /// Computes the propagator of an N×N bi-periodic lattice (N ≥ 2).
    pub fn new(n: usize, p: &KernelParams) -> Kernel {
        let Symbol {
            mu_star,
            shape,
            factor,
            ..
        } = Symbol::of(n, p);
        let mut spec: Vec<Complex64> = shape
            .iter()
            .map(|&v| Complex64::new(factor * mu_star * v, 0.0))
            .collect();
        spec[0] = Complex64::new(-2.0, 0.0);
        fft_2d(&mut spec, n, true);
        let norm = 1.0 / (n * n) as f64;
        let real: Vec<f64> = spec.iter().map(|c| c.re * norm).collect();
        let table32: Vec<f32> = real.iter().map(|&g| kernel_to_f32(g)).collect();
        Kernel {
            n,
            factor,
            real,
            table32,
        }
    }

    /// Lattice side N.
    pub fn n(&self) -> usize {
        self.n
    }

    /// The strength factor a actually used (1 for the physical kernel).
    pub fn factor(&self) -> f64 {
        self.factor
    }

    /// G at separation (dx, dy), any integers (periodic).
    pub fn at(&self, dx: i64, dy: i64) -> f64 {
        let n = self.n as i64;
        self.real[(dy.rem_euclid(n) * n + dx.rem_euclid(n)) as usize]
    }

    /// The self term G(0, 0): the stress change of a cell per unit of its own plastic strain.
    pub fn self_term(&self) -> f64 {
        self.real[0]
    }

    /// The real-space table, index dy·N + dx.
    pub fn table(&self) -> &[f64] {
        &self.real
    }

    /// The table as the engine applies it (`f32`, index dy·N + dx).
    pub fn table32(&self) -> &[f32] {
        &self.table32
    }

    /// Whether separation (dx, dy) lies within radius `rc` (minimal periodic image).
    pub fn within(&self, dx: usize, dy: usize, rc: f64) -> bool {
        let n = self.n as i64;
        let m = |v: usize| {
            let v = v as i64;
            v.min(n - v)
        };
        let (x, y) = (m(dx), m(dy));
        ((x * x + y * y) as f64) <= rc * rc
    }

    /// The truncated table of a cutoff `rc`: entries outside the radius set to 0, and the
    /// uniform term that restores the sum rule, both as the engine applies them (`f32`).
    ///
    /// A sharp cutoff gives the kernel positive Fourier modes (up to +0.2 at r_c = 4, largest
    /// near the lines q_x = 0 and q_y = 0 where the exact Ĝ vanishes): plastic strain in such a
    /// mode would raise the stress that drives it, and avalanches run away. The truncation is
    /// therefore stabilized: the self term is lowered by the largest positive mode, so that no
    /// q ≠ 0 mode amplifies itself, and the uniform term absorbs the change.
    pub fn truncated(&self, rc: f64) -> (Vec<f32>, f32) {
        let n = self.n;
        let mut win = vec![0.0f64; n * n];
        for dy in 0..n {
            for dx in 0..n {
                if self.within(dx, dy, rc) {
                    win[dy * n + dx] = self.real[dy * n + dx];
                }
            }
        }
        let mut spec: Vec<Complex64> = win.iter().map(|&g| Complex64::new(g, 0.0)).collect();
        fft_2d(&mut spec, n, false);
        let worst = spec[1..].iter().map(|c| c.re).fold(0.0f64, f64::max);
        win[0] -= worst;
        let kept: f64 = win.iter().sum();
        let uniform = kernel_to_f32((-2.0 - kept) / (n * n) as f64);
        (win.iter().map(|&g| kernel_to_f32(g)).collect(), uniform)
    }

    /// The largest |value| of the applied table (it sets the piece limit, `fixed::piece_limit`).
    pub fn max_abs(&self) -> f32 {
        self.table32.iter().fold(0.0f32, |m, g| m.max(g.abs()))
    }
}

/// The unit-strength, incompressible symbol −8 q_x² q_y²/q⁴ at every q, with 0 at q = 0.
fn shape_table(n: usize, disc: Discretization) -> Vec<f64> {
    let wave = |k: usize| -> f64 {
        // FFT index k stands for k or k − N; the symbol is even, so the sign does not matter.
        let signed = if k <= n / 2 {
            k as f64
        } else {
            k as f64 - n as f64
        };
        let q = 2.0 * std::f64::consts::PI * signed / n as f64;
        match disc {
            Discretization::Cont => q,
            Discretization::Sin => 2.0 * (q / 2.0).sin(),
        }
    };
    let mut out = vec![0.0; n * n];
    for ky in 0..n {
        let qy = wave(ky);
        for kx in 0..n {
            if kx == 0 && ky == 0 {
                continue;
            }
            let qx = wave(kx);
            let q2 = qx * qx + qy * qy;
            out[ky * n + kx] = -8.0 * qx * qx * qy * qy / (q2 * q2);
        }
    }
    out
}

/// In-place unnormalized 2D DFT (inverse or forward) of a row-major N×N array.
fn fft_2d(data: &mut [Complex64], n: usize, inverse: bool) {
    let mut planner = FftPlannerScalar::<f64>::new();
    let fft = if inverse {
        planner.plan_fft_inverse(n)
    } else {
        planner.plan_fft_forward(n)
    };
    for row in data.chunks_exact_mut(n) {
        fft.process(row);
    }
    let mut col = vec![Complex64::new(0.0, 0.0); n];
    for x in 0..n {
        for y in 0..n {
            col[y] = data[y * n + x];
        }
        fft.process(&mut col);
        for y in 0..n {
            data[y * n + x] = col[y];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The physical (a = 1) continuum kernel the tabulated values are of, whatever the default
    /// preset's strength.
    fn physical() -> KernelParams {
        KernelParams {
            strength: Strength::Physical,
            ..Default::default()
        }
    }

    fn cont(n: usize) -> Kernel {
        Kernel::new(n, &physical())
    }

    #[test]
    fn spec_table_values() {
        // docs/model.md §3.3, computed independently.
        let rows: [(usize, Discretization, f64, f64, f64); 6] = [
            (16, Discretization::Cont, -1.13703, 0.15904, -0.20849),
            (32, Discretization::Cont, -1.14045, 0.15829, -0.21018),
            (64, Discretization::Cont, -1.14131, 0.15808, -0.21064),
            (16, Discretization::Sin, -1.27078, 0.18264, -0.17803),
            (32, Discretization::Sin, -1.27265, 0.18087, -0.17970),
            (64, Discretization::Sin, -1.27309, 0.18043, -0.18014),
        ];
        for (n, d, g00, g10, g11) in rows {
            let k = Kernel::new(
                n,
                &KernelParams {
                    discretization: d,
                    ..physical()
                },
            );
            assert!(
                (k.at(0, 0) - g00).abs() < 1e-5,
                "N={n} {d:?} G00={}",
                k.at(0, 0)
            );
            assert!(
                (k.at(1, 0) - g10).abs() < 1e-5,
                "N={n} {d:?} G10={}",
                k.at(1, 0)
            );
            assert!(
                (k.at(1, 1) - g11).abs() < 1e-5,
                "N={n} {d:?} G11={}",
                k.at(1, 1)
            );
        }
    }

    #[test]
    fn sum_rule_is_strain_control() {
        for n in [4, 5, 16, 17, 32, 64, 128] {
            let k = cont(n);
            let s: f64 = k.table().iter().sum();
            assert!((s + 2.0).abs() < 1e-10, "N={n} ΣG={s}");
            // The f32 table keeps the rule up to the rounding of each entry.
            let fs: f64 = k.table32().iter().map(|&g| g as f64).sum();
            assert!((fs + 2.0).abs() <= (n * n) as f64 * 2f64.powi(-24) * k.max_abs() as f64);
        }
    }

    #[test]
    fn lattice_symmetries() {
        for n in [8, 15, 16, 32] {
            let k = cont(n);
            let ni = n as i64;
            for dy in 0..ni {
                for dx in 0..ni {
                    let g = k.at(dx, dy);
                    let tol = 1e-12;
                    assert!((g - k.at(-dx, dy)).abs() < tol, "mirror x");
                    assert!((g - k.at(dx, -dy)).abs() < tol, "mirror y");
                    assert!((g - k.at(dy, dx)).abs() < tol, "diagonal");
                }
            }
            // Quadrupolar sign: facilitation along the axes, screening along the diagonals.
            assert!(k.at(1, 0) > 0.0 && k.at(0, 1) > 0.0 && k.at(1, 1) < 0.0);
        }
    }

    #[test]
    fn q_zero_term_is_minus_two() {
        // The mean of G over the lattice is Ĝ(0)/N² = −2/N².
        let k = cont(16);
        let mean = k.table().iter().sum::<f64>() / 256.0;
        assert!((mean * 256.0 + 2.0).abs() < 1e-12);
    }

    #[test]
    fn full_release_drops_own_stress_by_two_mu() {
        for n in [4, 16, 33, 64] {
            let k = Kernel::new(
                n,
                &KernelParams {
                    strength: Strength::FullRelease,
                    ..Default::default()
                },
            );
            assert!((k.self_term() + 2.0).abs() < 1e-12, "N={n}");
            let s: f64 = k.table().iter().sum();
            assert!((s + 2.0).abs() < 1e-10);
        }
        let k = Kernel::new(
            16,
            &KernelParams {
                strength: Strength::FullRelease,
                ..Default::default()
            },
        );
        assert!((k.factor() - 1.764).abs() < 0.01, "a = {}", k.factor());
    }

    #[test]
    fn compressibility_scales_only_q_nonzero() {
        let inc = cont(16);
        let k1 = Kernel::new(
            16,
            &KernelParams {
                bulk: Bulk::Ratio(1.0),
                ..physical()
            },
        );
        // q ≠ 0 part halves at K = μ; the q = 0 part (−2/N² everywhere) stays.
        let q0 = -2.0 / 256.0;
        for i in 0..256 {
            let expect = q0 + 0.5 * (inc.table()[i] - q0);
            assert!((k1.table()[i] - expect).abs() < 1e-12);
        }
    }

    #[test]
    fn truncation_is_stabilized() {
        let k = cont(32);
        let (win, uniform) = k.truncated(4.0);
        // No q ≠ 0 mode of the truncated kernel (uniform term included) is positive.
        let mut spec: Vec<Complex64> = win
            .iter()
            .map(|&g| Complex64::new(g as f64 + uniform as f64, 0.0))
            .collect();
        fft_2d(&mut spec, 32, false);
        let worst = spec[1..].iter().map(|c| c.re).fold(f64::MIN, f64::max);
        assert!(worst < 1e-6, "largest mode {worst}");
        // The self term got stronger, the neighbours are the exact ones, the sum rule holds.
        assert!((win[0] as f64) < k.self_term() - 0.1);
        assert_eq!(win[1], k.table32()[1]);
        let total: f64 = win.iter().map(|&g| g as f64).sum::<f64>() + 1024.0 * uniform as f64;
        assert!((total + 2.0).abs() < 1e-5, "sum {total}");
    }

    #[test]
    fn factor_scales_linearly() {
        let base = cont(16);
        let k = Kernel::new(
            16,
            &KernelParams {
                strength: Strength::Factor(1.5),
                ..Default::default()
            },
        );
        let q0 = -2.0 / 256.0;
        assert!((k.self_term() - (q0 + 1.5 * (base.self_term() - q0))).abs() < 1e-12);
    }

    /// The self term read off the spectrum, without a table, is the table's G(0,0).
    #[test]
    fn self_term_without_a_table_is_the_tables() {
        for n in [4, 5, 16, 33] {
            for discretization in [Discretization::Cont, Discretization::Sin] {
                for strength in [
                    Strength::Physical,
                    Strength::FullRelease,
                    Strength::Factor(1.65),
                ] {
                    for bulk in [Bulk::Incompressible, Bulk::Ratio(3.0)] {
                        let p = KernelParams {
                            discretization,
                            strength,
                            bulk,
                            ..KernelParams::default()
                        };
                        let (a, b) = (p.self_term(n), Kernel::new(n, &p).self_term());
                        assert!((a - b).abs() < 1e-12, "N={n} {p:?}: {a} vs {b}");
                    }
                }
            }
        }
    }
}
