//! The paper's Preisach-like prediction of read-out distances from the distribution of forward
//! plastic strengths x⁺\[T\] at the trained state (Eqs. for d_st^out, d_st^in), with x_R = 2ε_R and
//! x_T = 2ε_T (strains map to stresses with 2μ, μ = 1):
//!
//! * out of phase: d_out = P(x⁺\[T\] ≤ x_R);
//! * in phase, ε_R ≤ ε_T: d_in = P(x⁺\[T\] ≤ x_R) · P(x_R < x⁺\[T\] ≤ x_T | x⁺\[T\] ≤ x_T);
//! * in phase, ε_R > ε_T: d_in = P(x_T < x⁺\[T\] ≤ x_R).

use serde::{Deserialize, Serialize};

use crate::model::Lattice;
use crate::observe::Histogram;
use crate::protocol::Phase;

/// A predictor built on the cumulative distribution of x⁺\[T\].
#[derive(Debug, Clone)]
pub struct Preisach<'a> {
    xplus: &'a Histogram,
    eps_t: f64,
}

impl<'a> Preisach<'a> {
    /// The predictor for training amplitude `eps_t`, from the (pooled) histogram of x⁺\[T\].
    pub fn new(xplus: &'a Histogram, eps_t: f64) -> Self {
        Preisach { xplus, eps_t }
    }

    /// F(x) = P(x⁺[T] ≤ x).
    fn f(&self, x: f64) -> f64 {
        self.xplus.cdf(x)
    }

    /// The predicted d_st for a read-out at `eps_r` of the given phase.
    pub fn d_st(&self, eps_r: f64, phase: Phase) -> f64 {
        let (xr, xt) = (2.0 * eps_r, 2.0 * self.eps_t);
        match phase {
            Phase::Out => self.f(xr),
            Phase::In if eps_r <= self.eps_t => {
                let ft = self.f(xt);
                if ft <= 0.0 {
                    return 0.0;
                }
                self.f(xr) * (ft - self.f(xr)) / ft
            }
            Phase::In => self.f(xr) - self.f(xt),
        }
    }
}

/// The prediction for one sample: read-outs of `state` at each of `eps_r` whose first drive is
/// `first` (+ or −), trained at `eps_t`. `forward` is the direction the training drove first
/// from `state`: + at T, − at T′ (the mid-cycle zero after the + half). By the parity x±\[T\] ↔
/// x∓[T′] the predictor then uses the strengths in the forward direction (x⁺ at T, x⁻ at T′)
/// and calls a read-out in phase when its first drive is forward.
pub fn predict_state(
    state: &Lattice,
    eps_t: f64,
    forward: Phase,
    first: Phase,
    eps_r: &[f64],
) -> Vec<f64> {
    let mut h = Histogram::for_stresses();
    for i in 0..state.cells() {
        h.add(match forward {
            Phase::In => state.x_plus(i),
            Phase::Out => state.x_minus(i),
        });
    }
    let phase = if first == forward {
        Phase::In
    } else {
        Phase::Out
    };
    let p = Preisach::new(&h, eps_t);
    eps_r.iter().map(|&e| p.d_st(e, phase)).collect()
}

/// How well the prediction matches a simulated curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PredictionError {
    /// Training amplitude.
    pub eps_t: f64,
    /// Read-out phase.
    pub phase: Phase,
    /// Root-mean-square difference over all read-out amplitudes.
    pub rms: f64,
    /// The same over ε_R ≤ ε_T only (where the paper finds the prediction good).
    pub rms_below: f64,
    /// Largest absolute difference.
    pub max_abs: f64,
}

/// Compares a predicted and a simulated curve on the same ε_R grid.
pub fn compare(
    eps_t: f64,
    phase: Phase,
    eps_r: &[f64],
    sim: &[f64],
    pred: &[f64],
) -> PredictionError {
    let mut s = 0.0;
    let mut sb = 0.0;
    let mut nb = 0;
    let mut mx: f64 = 0.0;
    for ((&e, &a), &b) in eps_r.iter().zip(sim).zip(pred) {
        let d = a - b;
        s += d * d;
        mx = mx.max(d.abs());
        if e <= eps_t {
            sb += d * d;
            nb += 1;
        }
    }
    PredictionError {
        eps_t,
        phase,
        rms: (s / eps_r.len().max(1) as f64).sqrt(),
        rms_below: if nb > 0 {
            (sb / nb as f64).sqrt()
        } else {
            f64::NAN
        },
        max_abs: mx,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn uniform() -> Histogram {
        // x⁺ uniform on [0, 0.2).
        let mut h = Histogram::new(0.0, 0.002, 200);
        for k in 0..100 {
            h.add(0.001 + 0.002 * k as f64);
        }
        h
    }

    #[test]
    fn formulas_on_a_uniform_distribution() {
        let h = uniform();
        let p = Preisach::new(&h, 0.05); // x_T = 0.1, F(x_T) = 0.5
        assert!((p.d_st(0.025, Phase::Out) - 0.25).abs() < 1e-9);
        // ε_R = ε_T/2: F(x_R) = 0.25, conditional = (0.5 − 0.25)/0.5 = 0.5.
        assert!((p.d_st(0.025, Phase::In) - 0.125).abs() < 1e-9);
        assert!(p.d_st(0.05, Phase::In).abs() < 1e-12, "zero at ε_R = ε_T");
        assert!((p.d_st(0.075, Phase::In) - 0.25).abs() < 1e-9);
    }

    #[test]
    fn a_sample_prediction_uses_the_forward_strengths_of_its_state() {
        use crate::model::{ModelParams, Preparation, build};
        let (lat, _) = build(ModelParams::with_size(8), 5, Preparation::POORLY_AGED).unwrap();
        let grid = [0.01, 0.03, 0.06];
        let at_t = predict_state(&lat, 0.03, Phase::In, Phase::Out, &grid);
        let mut h = Histogram::for_stresses();
        for i in 0..lat.cells() {
            h.add(lat.x_plus(i));
        }
        let p = Preisach::new(&h, 0.03);
        let want: Vec<f64> = grid.iter().map(|&e| p.d_st(e, Phase::Out)).collect();
        assert_eq!(at_t, want);
        // From T′ the roles of + and − swap: a − first read-out is the in-phase one.
        let at_tp = predict_state(&lat, 0.03, Phase::Out, Phase::Out, &grid);
        let mut h = Histogram::for_stresses();
        for i in 0..lat.cells() {
            h.add(lat.x_minus(i));
        }
        let p = Preisach::new(&h, 0.03);
        let want: Vec<f64> = grid.iter().map(|&e| p.d_st(e, Phase::In)).collect();
        assert_eq!(at_tp, want);
        assert!(at_tp[1].abs() < 1e-12, "in phase: zero at ε_R = ε_T");
    }

    #[test]
    fn comparison_of_identical_curves_is_zero() {
        let e = compare(0.03, Phase::In, &[0.01, 0.02], &[0.1, 0.2], &[0.1, 0.2]);
        assert_eq!((e.rms, e.max_abs), (0.0, 0.0));
    }
}
