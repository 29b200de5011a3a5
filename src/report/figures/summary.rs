//! What every figure's summary carries (the headline numbers: ε_hys and ε_irr with bootstrap
//! intervals, σ_ini, the experiment), and the class fractions per ε_T that the regime panels and
//! the calibration tables use.

use serde_json::{Value, json};

use crate::ensemble::experiment::Outcome;
use crate::ensemble::stats::{Crossing, Moments, crossing_with_ci};
use crate::protocol::CycleClass;

/// The legend label of training amplitude `e`.
pub(super) fn amp_label(e: f64) -> String {
    format!("εT={e}")
}

/// The indices of the training amplitudes nearest to each of `wanted` (within `tol`; each
/// amplitude once, in grid order). Empty `wanted`, or none of them on the grid: every amplitude.
pub(super) fn pick(amps: &[f64], wanted: &[f64], tol: f64) -> Vec<usize> {
    if wanted.is_empty() {
        return (0..amps.len()).collect();
    }
    let mut out: Vec<usize> = wanted
        .iter()
        .filter_map(|&w| {
            (0..amps.len())
                .filter(|&a| (amps[a] - w).abs() <= tol + 1e-12)
                .min_by(|&a, &b| (amps[a] - w).abs().total_cmp(&(amps[b] - w).abs()))
        })
        .collect();
    out.sort_unstable();
    out.dedup();
    if out.is_empty() {
        // None of the paper's amplitudes is on this grid (a quick or custom one): draw them all
        // rather than an empty panel.
        return (0..amps.len()).collect();
    }
    out
}

/// The paper's background colours of the regimes along ε_T (Fig. 2): dark green while every
/// realization locks into a monoperiodic cycle, light green while every one finds a cycle, orange
/// up to ε_irr, grey beyond. Boundaries sit halfway between grid amplitudes.
pub(super) fn regime_bands(o: &Outcome) -> Vec<crate::report::plot::Band> {
    use crate::report::plot::Band;
    let x = &o.config.amps;
    if x.is_empty() {
        return Vec::new();
    }
    let r = regimes(o);
    let run = |ok: &dyn Fn(usize) -> bool| (0..x.len()).take_while(|&a| ok(a)).last();
    let edge = |k: Option<usize>| -> f64 {
        match k {
            None => x[0],
            Some(k) if k + 1 < x.len() => 0.5 * (x[k] + x[k + 1]),
            Some(k) => x[k],
        }
    };
    let mono = edge(run(&|a| r.period1[a] == 1.0));
    let cyclic = edge(run(&|a| r.cycle[a] == 1.0)).max(mono);
    let irr = transitions(o).1.value.unwrap_or(x[x.len() - 1]).max(cyclic);
    let (lo, hi) = (x[0] - 1.0, x[x.len() - 1] + 1.0);
    vec![
        Band {
            from: lo,
            to: mono,
            rgb: (0, 110, 40),
        },
        Band {
            from: mono,
            to: cyclic,
            rgb: (120, 200, 80),
        },
        Band {
            from: cyclic,
            to: irr,
            rgb: (245, 150, 20),
        },
        Band {
            from: irr,
            to: hi,
            rgb: (140, 140, 140),
        },
    ]
}

/// The regimes of the paper's Fig. 2 backgrounds, with the full colour of each (for lines; the
/// bands draw them light).
pub(super) const REGIMES: [(&str, (u8, u8, u8)); 4] = [
    ("all monoperiodic", (0, 110, 40)),
    ("some multiperiodic", (120, 200, 80)),
    ("some without a cycle", (245, 150, 20)),
    ("beyond ε_irr", (140, 140, 140)),
];

/// The regime colour of training amplitude `e` (the band of [`regime_bands`] it lies in).
pub(super) fn regime_rgb(bands: &[crate::report::plot::Band], e: f64) -> (u8, u8, u8) {
    bands
        .iter()
        .find(|b| e >= b.from && e < b.to)
        .or(bands.last())
        .map_or((0, 0, 0), |b| b.rgb)
}

/// Fractions of realizations per class at each amplitude.
pub(in crate::report) struct Regimes {
    pub(in crate::report) elastic: Vec<f64>,
    pub(in crate::report) period1: Vec<f64>,
    pub(in crate::report) multi: Vec<f64>,
    pub(in crate::report) cycle: Vec<f64>,
    pub(in crate::report) none: Vec<f64>,
    pub(super) transient: Vec<Moments>,
    pub(super) max_period: Vec<usize>,
}

/// The class fractions, transients and longest periods per ε_T.
pub(in crate::report) fn regimes(o: &Outcome) -> Regimes {
    let na = o.config.amps.len();
    let n = o.records.len().max(1) as f64;
    let mut r = Regimes {
        elastic: vec![0.0; na],
        period1: vec![0.0; na],
        multi: vec![0.0; na],
        cycle: vec![0.0; na],
        none: vec![0.0; na],
        transient: Vec::new(),
        max_period: vec![0; na],
    };
    for a in 0..na {
        let mut tr = Vec::new();
        for rec in &o.records {
            let x = &rec.amps[a];
            match x.class {
                CycleClass::Elastic => {
                    r.elastic[a] += 1.0;
                    r.period1[a] += 1.0;
                }
                CycleClass::Plastic1 => r.period1[a] += 1.0,
                CycleClass::Multi(_) => r.multi[a] += 1.0,
                CycleClass::None => r.none[a] += 1.0,
            }
            if x.class.is_cycle() {
                r.cycle[a] += 1.0;
                tr.push(x.transient as f64);
                r.max_period[a] = r.max_period[a].max(x.period);
            }
        }
        for v in [
            &mut r.elastic,
            &mut r.period1,
            &mut r.multi,
            &mut r.cycle,
            &mut r.none,
        ] {
            v[a] /= n;
        }
        r.transient.push(Moments::of(&tr));
    }
    r
}

/// Binomial standard errors of fractions `p` of `n`.
pub(super) fn binom_err(p: &[f64], n: usize) -> Vec<f64> {
    p.iter()
        .map(|&p| (p * (1.0 - p) / n.max(1) as f64).sqrt())
        .collect()
}

fn crossing_json(c: &Crossing) -> Value {
    json!({"value": c.value, "ci95": [c.lo, c.hi], "resamples": c.resamples,
           "resamples_without_crossing": c.no_crossing})
}

/// ε_hys and ε_irr with bootstrap intervals.
pub fn transitions(o: &Outcome) -> (Crossing, Crossing) {
    let x = &o.config.amps;
    let hit = |f: fn(CycleClass) -> bool| -> Vec<Vec<bool>> {
        o.records
            .iter()
            .map(|r| r.amps.iter().map(|a| f(a.class)).collect())
            .collect()
    };
    let seed = o.config.seed;
    (
        crossing_with_ci(x, &hit(|c| c == CycleClass::Elastic), 2000, seed ^ 1),
        crossing_with_ci(x, &hit(|c| c.is_cycle()), 2000, seed ^ 2),
    )
}

/// The headline numbers every summary carries.
pub fn headline(o: &Outcome) -> Value {
    let (hys, irr) = transitions(o);
    let s: Vec<f64> = o.records.iter().map(|r| r.sigma_ini).collect();
    let m = Moments::of(&s);
    let p = &o.config.params;
    json!({
        "size": p.size,
        "realizations": o.records.len(),
        "cycles": o.config.cycles,
        "seed": o.config.seed,
        "params": p,
        "preparation": o.config.prep,
        "preset": crate::model::Preset::matching(p, &o.config.prep).map(|p| p.name()),
        "amps": o.config.amps,
        "eps_hys": crossing_json(&hys),
        "eps_irr": crossing_json(&irr),
        "sigma_ini": {"mean": m.mean, "sem": m.sem, "ci95": [m.mean - 1.96 * m.sem, m.mean + 1.96 * m.sem]},
        "wall_seconds": o.seconds,
    })
}

/// Class fractions per amplitude (for tables): elastic, period 1, multiperiodic, any cycle, none.
pub fn class_fractions(o: &Outcome) -> Value {
    let r = regimes(o);
    json!({"eps_T": o.config.amps, "elastic": r.elastic, "period1": r.period1, "multi": r.multi,
           "limit_cycle": r.cycle, "none": r.none,
           "mean_transient": r.transient.iter().map(|m| m.mean).collect::<Vec<_>>()})
}
