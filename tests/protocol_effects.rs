//! The paper's effects, as tests on small ensembles (issue 3, item 9). Each runs the real
//! protocols on 16×16 poorly aged glasses of the `physical` preset, the model they were written
//! for, with few realizations and a short training budget, so tolerances are loose but every
//! assertion is a physical statement. The paper preset's versions of these effects are the
//! figures compared in docs/paper-comparison.md.

use qmep::ensemble::Shard;
use qmep::ensemble::experiment::{
    ExperimentSpec, Needs, Outcome, ReadoutSpec, Start, run_experiment,
};
use qmep::ensemble::stats::{MINIMUM_SIGMAS, Moments, readout_minimum};
use qmep::model::{Preparation, Preset};
use qmep::protocol::{Phase, ReadoutKind};

fn spec(from: Start, phase: Phase) -> ReadoutSpec {
    ReadoutSpec {
        from,
        kind: ReadoutKind::Parallel,
        phase,
    }
}

fn experiment(amps: Vec<f64>, realizations: usize, cycles: usize, needs: Needs) -> Outcome {
    let cfg = ExperimentSpec {
        params: Preset::Physical.params(16), // the model these were written for (docs/model.md §13.1)
        prep: Preparation::POORLY_AGED,
        seed: 99,
        realizations,
        cycles,
        amps,
        readout_amps: (1..=16).map(|k| k as f64 * 0.005).collect(),
        readout_at_eps_t: false,
        alternate: None,
        t_state: qmep::protocol::TState::Entry,
        needs,
    };
    run_experiment(&cfg, Shard::WHOLE, &()).unwrap()
}

/// Mean d_st (or d_m) curve of read-out `idx` at amplitude index `a`.
fn mean_curve(o: &Outcome, a: usize, idx: usize, mid: bool) -> Vec<f64> {
    (0..o.config.readout_amps.len())
        .map(|j| {
            let v: Vec<f64> = o
                .records
                .iter()
                .map(|r| {
                    let p = &r.amps[a].readouts[idx][j];
                    if mid { p.d_m } else { p.d_st }
                })
                .collect();
            Moments::of(&v).mean
        })
        .collect()
}

/// The d_st curves of read-out `idx` at amplitude index `a`, one per glass.
fn glass_curves(o: &Outcome, a: usize, idx: usize) -> Vec<Vec<f64>> {
    o.records
        .iter()
        .map(|r| r.amps[a].readouts[idx].iter().map(|p| p.d_st).collect())
        .collect()
}

fn at(o: &Outcome, eps: f64) -> usize {
    o.config
        .readout_amps
        .iter()
        .position(|&e| (e - eps).abs() < 1e-9)
        .unwrap()
}

#[test]
fn readout_memory_directional_memory_and_mid_cycle_distance() {
    let needs = Needs {
        readouts: vec![
            spec(Start::T, Phase::In),
            spec(Start::T, Phase::Out),
            spec(Start::TPrime, Phase::In),
            spec(Start::TPrime, Phase::Out),
        ],
        ..Default::default()
    };
    let o = experiment(vec![0.03, 0.04], 16, 1000, needs);
    for (a, &et) in o.config.amps.iter().enumerate() {
        let er = &o.config.readout_amps;
        let k = at(&o, et);
        // The d_st minimum of the in-phase read-out from T sits at ε_R ≈ ε_T.
        let d_in = mean_curve(&o, a, 0, false);
        let m = readout_minimum(er, &glass_curves(&o, a, 0), MINIMUM_SIGMAS).unwrap();
        let (emin, dmin) = (m.eps, m.d);
        assert!((emin - et).abs() <= 0.0051, "ε_T={et}: minimum at {emin}");
        assert!(dmin < d_in[k + 2], "ε_T={et}: no rise after the minimum");
        // In-phase beats out-of-phase from T; the reverse from T′ (parity).
        let d_out = mean_curve(&o, a, 1, false);
        assert!(
            d_in[k] < d_out[k],
            "from T at ε_T={et}: in {} out {}",
            d_in[k],
            d_out[k]
        );
        let dp_in = mean_curve(&o, a, 2, false);
        let dp_out = mean_curve(&o, a, 3, false);
        assert!(
            dp_out[k] < dp_in[k],
            "from T' at ε_T={et}: in {} out {}",
            dp_in[k],
            dp_out[k]
        );
        // d_m ≈ 0 for ε_R ≤ ε_T in the out-of-phase read-out from T, and it rises above.
        let dm = mean_curve(&o, a, 1, true);
        for j in 0..=k {
            assert!(dm[j] < 0.02, "ε_T={et}, ε_R={}: d_m = {}", er[j], dm[j]);
        }
        assert!(
            dm[k + 2] > 0.05,
            "ε_T={et}: d_m does not rise above ε_T ({})",
            dm[k + 2]
        );
    }
}

#[test]
fn gap_in_backward_strengths_and_parity_of_t_and_t_prime() {
    let needs = Needs {
        histograms: true,
        means: true,
        ..Default::default()
    };
    let o = experiment(vec![0.03, 0.045], 12, 1000, needs);
    for (a, &et) in o.config.amps.iter().enumerate() {
        let p = &o.pools[a];
        let (t, tp) = (p.hist_t.as_ref().unwrap(), p.hist_tp.as_ref().unwrap());
        let xt = 2.0 * et;
        // The gap: almost no backward strength at T below x_T, unlike the forward ones.
        let gap = t.x_minus.cdf(xt);
        let fwd = t.x_plus.cdf(xt);
        assert!(gap < 0.08, "ε_T={et}: P(x⁻[T] < 2ε_T) = {gap}");
        assert!(
            fwd > 3.0 * gap + 0.05,
            "ε_T={et}: P(x⁻[T] < 2ε_T) = {gap}, P(x⁺[T] < 2ε_T) = {fwd}"
        );
        // Parity: x⁺[T] is distributed like x⁻[T′] (and the reverse).
        assert!(
            (t.x_plus.cdf(xt) - tp.x_minus.cdf(xt)).abs() < 0.05,
            "ε_T={et}"
        );
        assert!(
            (t.x_minus.cdf(xt) - tp.x_plus.cdf(xt)).abs() < 0.05,
            "ε_T={et}"
        );
        // Polarization: forward-softer at T, backward-softer at T′.
        let dx_t = Moments::of(
            &o.records
                .iter()
                .map(|r| r.amps[a].means_t.unwrap().delta_x())
                .collect::<Vec<_>>(),
        )
        .mean;
        let dx_tp = Moments::of(
            &o.records
                .iter()
                .map(|r| r.amps[a].means_tp.unwrap().delta_x())
                .collect::<Vec<_>>(),
        )
        .mean;
        assert!(
            dx_t < 0.0 && dx_tp > 0.0,
            "ε_T={et}: δx[T]={dx_t}, δx[T']={dx_tp}"
        );
    }
}

#[test]
fn variance_peaks_near_the_irreversibility_transition() {
    let needs = Needs {
        readouts: vec![spec(Start::T, Phase::In)],
        ..Default::default()
    };
    let amps = vec![0.03, 0.045, 0.06, 0.07, 0.08, 0.09, 0.1, 0.12];
    let o = experiment(amps.clone(), 16, 150, needs);
    let (_, irr) = qmep::report::figures::transitions(&o);
    let irr = irr
        .value
        .expect("the fraction of cycles falls through 50% within the grid");
    let vmax: Vec<f64> = (0..amps.len())
        .map(|a| {
            (0..o.config.readout_amps.len())
                .map(|j| {
                    let v: Vec<f64> = o
                        .records
                        .iter()
                        .map(|r| r.amps[a].readouts[0][j].d_st)
                        .collect();
                    Moments::of(&v).var
                })
                .fold(0.0, f64::max)
        })
        .collect();
    let k = (0..amps.len())
        .max_by(|&a, &b| vmax[a].total_cmp(&vmax[b]))
        .unwrap();
    assert!(
        (amps[k] - irr).abs() <= 0.021,
        "V_max peaks at ε_T={} but ε_irr={irr} (V_max {vmax:?})",
        amps[k]
    );
    assert!(vmax[k] > 2.0 * vmax[0], "no peak: {vmax:?}");
}
