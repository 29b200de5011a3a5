//! Fig. 5: directional memory. Parallel read-outs in and out of phase from T (B) and from T′ (C),
//! the return-point-memory distances between the named states (D), and the mid-cycle distance
//! d_m of the out-of-phase read-out from T beside its final distance d_st (E). It trains the
//! amplitudes of B and C and those of E (0.046, 0.064, 0.07, 0.074 as well).

use std::path::Path;

use serde_json::{Value, json};

use super::readouts::{
    PAR_T_IN, PAR_T_OUT, PAR_TP_IN, PAR_TP_OUT, dm_below, minima_json, readout_panel,
};
use super::summary::regime_bands;
use super::{Figure, Outcome, WriteError};
use crate::ensemble::experiment::Needs;
use crate::ensemble::stats::Moments;
use crate::report::plot::draw_grid_png;
use crate::report::{Panel, Series, write_panel};

/// The figure.
pub(super) const FIGURE: Figure = Figure {
    name: "fig5",
    needs,
    amps,
    write,
};

/// The amplitudes of panels B and C, and of E.
pub(super) fn amps(_quick: bool) -> Vec<f64> {
    let mut v: Vec<f64> = PAPER_BC.iter().chain(&PAPER_E).copied().collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

fn needs() -> Needs {
    Needs {
        readouts: vec![PAR_T_IN, PAR_T_OUT, PAR_TP_IN, PAR_TP_OUT],
        rpm: true,
        ..Default::default()
    }
}

/// The training amplitudes of the paper's Fig. 5B and C.
pub(super) const PAPER_BC: [f64; 5] = [0.02, 0.03, 0.04, 0.05, 0.06];
/// Those of its Fig. 5E.
pub(super) const PAPER_E: [f64; 7] = [0.02, 0.03, 0.046, 0.06, 0.064, 0.07, 0.074];

/// Panel E: the out-of-phase read-out from T, its mid-cycle distance d_m(T, M) (solid, marked at
/// ε_R = ε_T) beside its final distance d_st(R, T) (dashed), which carries no memory.
fn mid_cycle_panel(o: &Outcome) -> Panel {
    let mut e = readout_panel(
        o,
        "fig5E_d_m",
        "E: out of phase from T, mid-cycle and final distances",
        &[(PAR_T_OUT, false)],
        true,
        &PAPER_E,
    );
    let st = readout_panel(o, "", "", &[(PAR_T_OUT, true)], false, &PAPER_E);
    e.series.extend(st.series.into_iter().map(|mut s| {
        s.name = s.name.replace(" out", " d_st");
        s
    }));
    e.ylabel = "distance".into();
    e.y_axis = "d_m(T, M), d_st(R, T)".into();
    e.styles = vec![("d_m(T, M)".into(), false), ("d_st(R, T)".into(), true)];
    e
}

fn write(o: &Outcome, dir: &Path) -> Result<Value, WriteError> {
    let b = readout_panel(
        o,
        "fig5B_from_T",
        "B: parallel read-outs from T",
        &[(PAR_T_IN, false), (PAR_T_OUT, true)],
        false,
        &PAPER_BC,
    );
    let c = readout_panel(
        o,
        "fig5C_from_Tprime",
        "C: parallel read-outs from T′",
        &[(PAR_TP_IN, false), (PAR_TP_OUT, true)],
        false,
        &PAPER_BC,
    );
    let e = mid_cycle_panel(o);
    write_panel(dir, &b)?;
    write_panel(dir, &c)?;
    write_panel(dir, &e)?;
    let x = o.config.amps.clone();
    let na = x.len();
    type Get = fn(&crate::protocol::RpmDistances) -> f64;
    let getters: [(&str, Get); 6] = [
        ("d(T,T')", |d| d.t_tp),
        ("d(X,Y)", |d| d.x_y),
        ("d(X,X')", |d| d.x_xp),
        ("d(Y,Y')", |d| d.y_yp),
        ("d(X,T'')", |d| d.x_tpp),
        ("d(Y,T')", |d| d.y_tp),
    ];
    let mut series = Vec::new();
    let mut js = serde_json::Map::new();
    for (k, (name, g)) in getters.iter().enumerate() {
        let m: Vec<Moments> = (0..na)
            .map(|a| {
                Moments::of(
                    &o.records
                        .iter()
                        .filter_map(|r| r.amps[a].rpm.as_ref().map(g))
                        .collect::<Vec<_>>(),
                )
            })
            .collect();
        js.insert(
            (*name).into(),
            json!(m.iter().map(|m| m.mean).collect::<Vec<_>>()),
        );
        series.push(
            Series::line(*name, x.clone(), m.iter().map(|m| m.mean).collect())
                .with_err(m.iter().map(|m| m.sem).collect())
                .points()
                .colour(k),
        );
    }
    let d = Panel {
        name: "fig5D_rpm".into(),
        title: "D: cycle widths, heights and return-point memory".into(),
        xlabel: "eps_T".into(),
        ylabel: "distance".into(),
        x_axis: "ε_T".into(),
        y_axis: "d".into(),
        series,
        bands: regime_bands(o),
        ..Default::default()
    };
    write_panel(dir, &d)?;
    draw_grid_png(
        &dir.join("fig5.png"),
        "Fig. 5: directional memory and return-point memory (solid: in phase, dashed: out of phase)",
        &[&b, &c, &d, &e],
        2,
    )?;
    Ok(
        json!({"rpm": js, "eps_T": x, "d_m_below_eps_T": dm_below(o, &PAR_T_OUT),
              "readout_minima": minima_json(o, &[PAR_T_IN, PAR_T_OUT, PAR_TP_IN, PAR_TP_OUT])}),
    )
}
