//! Multiple memories (beyond the paper, issue 23 item 7): glasses trained in rounds of one cycle
//! at ε₁ (the figure's ε_T grid) and one at ε₂ ([`crate::protocol::train_alternating`]), read out
//! from T (after the ε₂ cycle) sequentially (A) and in parallel (B), in phase. Every memory
//! minimum of each mean curve is found by the rule of docs/model.md §9.2 (C), and each ε₁ gets a
//! verdict: a dip at both amplitudes (two memories), at one (the other is lost or the two merge),
//! or none.

use std::path::Path;

use serde_json::{Value, json};

use super::readouts::{PAR_T_IN, SEQ_T_IN, d_st_curves, readout_panel, readout_stats};
use super::summary::{Regimes, binom_err, regimes};
use super::{Figure, Outcome, WriteError};
use crate::ensemble::experiment::{Needs, ReadoutSpec};
use crate::ensemble::stats::{MINIMUM_SIGMAS, ReadoutMinimum, readout_minima};
use crate::report::plot::draw_grid_png;
use crate::report::{Panel, Series, write_panel};

/// The figure.
pub(super) const FIGURE: Figure = Figure {
    name: "memories",
    needs,
    amps,
    write,
};

/// The default ε₂: in the band where every glass of the default model reaches a period-1 cycle
/// and holds its memory (d_m ≈ 0 for ε_R ≤ ε_T), below ε_hys.
pub(super) const SECOND: f64 = 0.025;

/// How far a dip may sit from an amplitude and still be its memory: one step of the default
/// read-out grid (and a little for rounding).
const NEAR: f64 = 0.0026;

fn needs() -> Needs {
    Needs {
        readouts: vec![SEQ_T_IN, PAR_T_IN],
        ..Default::default()
    }
}

/// ε₁ from ε₂ itself (one memory, the reference) up to 0.065, below ε_irr.
fn amps(quick: bool) -> Vec<f64> {
    if quick {
        vec![0.025, 0.035, 0.045, 0.055, 0.065]
    } else {
        vec![0.025, 0.03, 0.035, 0.04, 0.045, 0.05, 0.055, 0.06, 0.065]
    }
}

fn write(o: &Outcome, dir: &Path) -> Result<Value, WriteError> {
    let e2 = o.config.alternate.unwrap_or(f64::NAN);
    let r = regimes(o);
    let a = curves_panel(
        o,
        SEQ_T_IN,
        "memoriesA_sequential",
        "A: sequential read-out",
        e2,
    );
    let b = curves_panel(
        o,
        PAR_T_IN,
        "memoriesB_parallel",
        "B: parallel read-out",
        e2,
    );
    let ds = dips(o, &SEQ_T_IN);
    let dp = dips(o, &PAR_T_IN);
    let c = dips_panel(o, &ds, &dp, e2);
    let d = cycles_panel(o, &r);
    for p in [&a, &b, &c, &d] {
        write_panel(dir, p)?;
    }
    draw_grid_png(
        &dir.join("memories.png"),
        &format!("Multiple memories: rounds of one cycle at ε₁ and one at ε₂ = {e2}"),
        &[&a, &b, &c, &d],
        2,
    )?;
    Ok(summary(o, &ds, &dp, e2))
}

/// The read-out curves, ε₁ marked on each (by [`readout_panel`]) and ε₂ as a dashed line.
fn curves_panel(o: &Outcome, spec: ReadoutSpec, name: &str, title: &str, e2: f64) -> Panel {
    let mut p = readout_panel(o, name, title, &[(spec, false)], false, &[]);
    let top = readout_stats(o, &spec)
        .into_iter()
        .flatten()
        .flat_map(|(d, _)| d.into_iter().map(|m| m.mean + m.sem))
        .fold(0.0, f64::max);
    p.series.push(
        Series::line("ε_R = ε₂", vec![e2, e2], vec![0.0, top])
            .dashed()
            .colour(6),
    );
    p.title = format!("{title} from T (ε₁ marked)");
    p
}

/// Every memory minimum of the mean d_st curve, per ε₁.
fn dips(o: &Outcome, spec: &ReadoutSpec) -> Vec<Vec<ReadoutMinimum>> {
    let Some(idx) = o.config.needs.readout_index(spec) else {
        return Vec::new();
    };
    (0..o.config.amps.len())
        .map(|a| {
            readout_minima(
                &o.config.readout_grid(a),
                &d_st_curves(o, idx, a),
                MINIMUM_SIGMAS,
            )
        })
        .collect()
}

/// How much steeper a mean read-out curve must rise after ε₁ than before it for ε₁ to count as
/// stored in a kink ([`slope_ratio`]): a choice (docs/model.md §9.3).
const KINK: f64 = 2.0;

/// The kink of the mean curve `d` (sampled at `x`) at amplitude `e`: its slope over the two grid
/// steps after `e` over its slope over the two steps before. None when `e` is not on the grid or
/// too near an end, or the slope before is not positive.
fn slope_ratio(x: &[f64], d: &[f64], e: f64) -> Option<f64> {
    let i = x.iter().position(|&v| (v - e).abs() < 1e-9)?;
    if i < 2 || i + 2 >= x.len() {
        return None;
    }
    let before = (d[i] - d[i - 2]) / (x[i] - x[i - 2]);
    let after = (d[i + 2] - d[i]) / (x[i + 2] - x[i]);
    (before > 0.0).then(|| after / before)
}

/// What one curve says of ε₁ and ε₂: a memory is a dip within [`NEAR`] of the amplitude or, for
/// ε₁, a kink of slope ratio at least [`KINK`]. When the two amplitudes are within 2·[`NEAR`] of
/// each other one dip holds both.
fn verdict(e1: f64, e2: f64, d: &[ReadoutMinimum], kink: Option<f64>) -> String {
    let near = |e: f64| d.iter().any(|m| (m.eps - e).abs() <= NEAR);
    if (e1 - e2).abs() <= 2.0 * NEAR {
        return if near(e1) || near(e2) {
            "one dip (ε₁ and ε₂ on top of each other)".into()
        } else {
            "no dip".into()
        };
    }
    let second = near(e2);
    let first = if near(e1) {
        Some("dip at ε₁".to_string())
    } else {
        kink.filter(|&r| r >= KINK)
            .map(|r| format!("kink at ε₁ (slope ×{r:.1})"))
    };
    match (second, first) {
        (true, Some(f)) => format!("two memories: dip at ε₂, {f}"),
        (true, None) => "only ε₂ (dip at ε₂, nothing at ε₁)".into(),
        (false, Some(f)) => format!("only ε₁ ({f}, no dip at ε₂)"),
        (false, None) => "no memory".into(),
    }
}

/// The slope ratio at ε₁ of each mean d_st curve of `spec`.
fn kinks(o: &Outcome, spec: &ReadoutSpec) -> Vec<Option<f64>> {
    let Some(st) = readout_stats(o, spec) else {
        return Vec::new();
    };
    st.iter()
        .enumerate()
        .map(|(a, (dst, _))| {
            let d: Vec<f64> = dst.iter().map(|m| m.mean).collect();
            slope_ratio(&o.config.readout_grid(a), &d, o.config.amps[a])
        })
        .collect()
}

/// Panel C: where the dips lie, against ε₁, with the guides ε_R = ε₁ and ε_R = ε₂. A curve with
/// two dips puts two points on one ε₁.
fn dips_panel(
    o: &Outcome,
    ds: &[Vec<ReadoutMinimum>],
    dp: &[Vec<ReadoutMinimum>],
    e2: f64,
) -> Panel {
    let x = o.config.amps.clone();
    let scatter = |name: &str, d: &[Vec<ReadoutMinimum>], k: usize| {
        let (xs, ys): (Vec<f64>, Vec<f64>) = d
            .iter()
            .zip(&x)
            .flat_map(|(m, &e1)| m.iter().map(move |m| (e1, m.eps)))
            .unzip();
        Series::line(name, xs, ys).scatter().colour(k)
    };
    // Points, not a polyline through two branches.
    let seq = scatter("sequential", ds, 0);
    let par = scatter("parallel", dp, 1);
    Panel {
        name: "memoriesC_dips".into(),
        title: "C: read-out amplitudes of the memory dips".into(),
        xlabel: "eps_1".into(),
        ylabel: "eps_R_dip".into(),
        x_axis: "ε₁".into(),
        y_axis: "ε_R of a dip".into(),
        series: vec![
            seq,
            par,
            Series::line("ε_R = ε₁", x.clone(), x.clone())
                .dashed()
                .colour(6),
            Series::line("ε_R = ε₂", x.clone(), vec![e2; x.len()])
                .dashed()
                .colour(7),
        ],
        ..Default::default()
    }
}

/// Panel D: the fraction of glasses whose rounds reach a limit cycle, and of those on a
/// period-one cycle of rounds.
fn cycles_panel(o: &Outcome, r: &Regimes) -> Panel {
    let x = o.config.amps.clone();
    let n = o.records.len();
    let frac = |name: &str, v: &[f64], k: usize| {
        Series::line(name, x.clone(), v.to_vec())
            .with_err(binom_err(v, n))
            .points()
            .colour(k)
    };
    Panel {
        name: "memoriesD_cycles".into(),
        title: format!(
            "D: limit cycles of rounds within {} rounds ({n} glasses)",
            o.config.cycles
        ),
        xlabel: "eps_1".into(),
        ylabel: "fraction".into(),
        x_axis: "ε₁".into(),
        y_axis: "fraction of glasses".into(),
        series: vec![
            frac("limit cycle", &r.cycle, 0),
            frac("period 1", &r.period1, 1),
        ],
        ..Default::default()
    }
}

fn summary(o: &Outcome, ds: &[Vec<ReadoutMinimum>], dp: &[Vec<ReadoutMinimum>], e2: f64) -> Value {
    let x = &o.config.amps;
    let per = |d: &[Vec<ReadoutMinimum>], k: &[Option<f64>]| -> Vec<Value> {
        d.iter()
            .zip(x)
            .zip(k)
            .map(|((m, &e1), &k)| {
                json!({"eps_1": e1, "verdict": verdict(e1, e2, m, k),
                       "slope_ratio_at_eps_1": k,
                       "dips": m.iter().map(|m| json!({"eps_R": m.eps, "d": m.d,
                           "depth": m.depth, "depth_sigmas":
                           if m.sigmas.is_finite() { m.sigmas } else { -1.0 }}))
                           .collect::<Vec<_>>()})
            })
            .collect()
    };
    let r = regimes(o);
    json!({
        "training": format!("rounds of one cycle at eps_1 (the eps_T grid) and one at \
            eps_2 = {e2}, at most {} rounds; T is the state after a round. The headline \
            eps_hys and eps_irr above are crossings of these rounds, not the paper's.",
            o.config.cycles),
        "eps_2": e2,
        "criterion_sigmas": MINIMUM_SIGMAS,
        "near": NEAR,
        "kink_ratio": KINK,
        "sequential": per(ds, &kinks(o, &SEQ_T_IN)),
        "parallel": per(dp, &kinks(o, &PAR_T_IN)),
        "fractions": {"eps_1": x, "limit_cycle": r.cycle, "period1": r.period1},
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dip(eps: f64) -> ReadoutMinimum {
        ReadoutMinimum {
            eps,
            d: 0.0,
            depth: 0.1,
            sigmas: 5.0,
        }
    }

    #[test]
    fn verdicts_name_what_the_dips_and_kinks_show() {
        let two = verdict(0.05, 0.025, &[dip(0.025), dip(0.05)], None);
        assert_eq!(two, "two memories: dip at ε₂, dip at ε₁");
        let kink = verdict(0.05, 0.025, &[dip(0.025)], Some(2.5));
        assert_eq!(kink, "two memories: dip at ε₂, kink at ε₁ (slope ×2.5)");
        let flat = verdict(0.05, 0.025, &[dip(0.025)], Some(1.2));
        assert_eq!(flat, "only ε₂ (dip at ε₂, nothing at ε₁)");
        let first = verdict(0.05, 0.025, &[dip(0.0525)], None);
        assert_eq!(first, "only ε₁ (dip at ε₁, no dip at ε₂)");
        assert_eq!(verdict(0.05, 0.025, &[dip(0.04)], None), "no memory");
        let close = verdict(0.0275, 0.025, &[dip(0.0275)], None);
        assert_eq!(close, "one dip (ε₁ and ε₂ on top of each other)");
        assert_eq!(verdict(0.025, 0.025, &[], Some(9.0)), "no dip");
    }

    #[test]
    fn the_slope_ratio_reads_a_kink() {
        let x = [0.01, 0.02, 0.03, 0.04, 0.05];
        // Slope 1 before 0.03, 3 after.
        let d = [0.0, 0.01, 0.02, 0.05, 0.08];
        let r = slope_ratio(&x, &d, 0.03).unwrap();
        assert!((r - 3.0).abs() < 1e-9, "{r}");
        assert_eq!(slope_ratio(&x, &d, 0.02), None, "too near the start");
        assert_eq!(slope_ratio(&x, &d, 0.035), None, "not on the grid");
        assert_eq!(slope_ratio(&x, &[0.0; 5], 0.03), None, "flat before");
    }
}
