//! The numbers behind the panels, shared by the drawing code and the export: lattice fields,
//! histograms and curve decimation. Nothing here draws.

use super::app::{App, Field};
use super::heatmap::FieldData;
use crate::model::Lattice;
use crate::session::Session;

/// The values of a lattice field for the current state.
pub(super) fn field_data(app: &App, field: Field) -> FieldData {
    field_data_of(app, app.session(), app.stress_mark(), field)
}

/// The values of a lattice field of session `s` (Δσ against `mark`): the other glass of compare
/// mode. The what-if map is computed for the session the keys drive only; another glass shows
/// its branches instead.
pub(super) fn field_data_of(app: &App, s: &Session, mark: &[f64], field: Field) -> FieldData {
    let own = std::ptr::eq(s, app.session());
    let field = if field == Field::WhatIf && !own {
        Field::Branch
    } else {
        field
    };
    let lat = s.lattice();
    let n = lat.size();
    let n2 = n * n;
    let v: Vec<f64> = match field {
        Field::Branch => lat.configuration().iter().map(|&l| l as f64).collect(),
        Field::Delta => {
            let r = s.reference();
            lat.configuration()
                .iter()
                .zip(r)
                .map(|(a, b)| (a - b) as f64)
                .collect()
        }
        Field::Stress => (0..n2).map(|i| lat.stress(i)).collect(),
        Field::DeltaStress => delta_stress(lat, mark),
        Field::XPlus => (0..n2).map(|i| lat.x_plus(i)).collect(),
        Field::XMinus => (0..n2).map(|i| lat.x_minus(i)).collect(),
        Field::Footprint => s.footprint().iter().map(|&c| c as f64).collect(),
        Field::Slips => s.slips_per_cell().iter().map(|&c| c as f64).collect(),
        Field::WhatIf => super::graph_panel::what_if_field(app),
    };
    let mut d = FieldData::new(n, v, field.signed());
    if field == Field::DeltaStress {
        // Scale by the cells that did not slip: the slipped ones saturate, and the far smaller
        // Eshelby redistribution around them shows.
        let fp = s.footprint();
        let m = d
            .values
            .iter()
            .zip(fp)
            .filter(|(_, c)| **c == 0)
            .fold(0.0f64, |m, (v, _)| m.max(v.abs()));
        if m > 0.0 {
            d.lo = -m;
            d.hi = m;
        }
    }
    d
}

/// σ now minus σ before the last step (`mark`), per cell (zeros when the lattice size changed).
fn delta_stress(lat: &Lattice, mark: &[f64]) -> Vec<f64> {
    let n2 = lat.cells();
    if mark.len() != n2 {
        return vec![0.0; n2];
    }
    (0..n2).map(|i| lat.stress(i) - mark[i]).collect()
}

/// Bins of the threshold and strength histograms.
pub(super) const HIST_BINS: usize = 24;

/// Upper ends of the histogram panel's two x ranges: thresholds up to 3λ, strengths x± up to
/// their largest value, between 3λ and 6λ.
pub(super) fn hist_tops(lambda: f64, x_plus: &[f64], x_minus: &[f64]) -> (f64, f64) {
    let top = lambda * 3.0;
    let xtop = x_plus
        .iter()
        .chain(x_minus)
        .fold(top, |a, &b| a.max(b))
        .min(top * 2.0);
    (top, xtop)
}

/// Normalised histogram (density) as a step line: points at bin edges (the one histogram,
/// [`crate::observe::Histogram`]).
pub(super) fn histogram(v: &[f64], lo: f64, hi: f64, bins: usize) -> Vec<(f64, f64)> {
    crate::observe::Histogram::of(v, lo, hi, bins).density_steps()
}

/// Keeps at most about `max` points, evenly strided, always including the last.
pub(super) fn decimate(it: impl Iterator<Item = (f64, f64)>, max: usize) -> Vec<(f64, f64)> {
    let v: Vec<(f64, f64)> = it.collect();
    if v.len() <= max {
        return v;
    }
    let stride = v.len().div_ceil(max);
    let mut out: Vec<(f64, f64)> = v.iter().step_by(stride).copied().collect();
    if let Some(l) = v.last() {
        out.push(*l);
    }
    out
}
