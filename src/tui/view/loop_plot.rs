//! The stress–strain loop Σ(ε): the current cycle in colour, the four before it faded (dotted in
//! monochrome), and the current point.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::widgets::Widget;

use super::panel;
use super::plot::{Axis, Plot, Series};
use crate::tui::app::{App, LoopArea};
use crate::tui::data::decimate;
use crate::tui::theme::ColorMode;

pub(super) fn draw(app: &App, area: Rect, buf: &mut Buffer) {
    let curve = app.session().curve();
    let cyc = app.session().cycle();
    let mono = app.theme().mode == ColorMode::Mono;
    // Only the last five cycles are drawn: find where they start from the end.
    let start = curve
        .iter()
        .rposition(|p| p.cycle + 4 < cyc)
        .map_or(0, |i| i + 1);
    let recent = &curve[start..];
    let old = decimate(
        recent
            .iter()
            .filter(|p| p.cycle < cyc)
            .map(|p| (p.strain, p.stress)),
        4000,
    );
    let cur = decimate(
        recent
            .iter()
            .filter(|p| p.cycle == cyc)
            .map(|p| (p.strain, p.stress)),
        4000,
    );
    let lat = app.session().lattice();
    let here = (lat.strain(), lat.macro_stress());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for p in recent {
        x0 = x0.min(p.strain);
        x1 = x1.max(p.strain);
        y0 = y0.min(p.stress);
        y1 = y1.max(p.stress);
    }
    let a = app.session().protocol().amplitude;
    x0 = x0.min(-a).min(here.0);
    x1 = x1.max(a).max(here.0);
    y0 = y0.min(here.1).min(-0.01);
    y1 = y1.max(here.1).max(0.01);
    let mut series = Vec::new();
    if !old.is_empty() {
        let every = (old.len() / 60).max(1);
        series.push(if mono {
            Series::points("earlier cycles", old, app.theme().faded(), '·').marked('·', every)
        } else {
            Series::line("earlier cycles", old, app.theme().faded())
        });
    }
    series.push(Series::line(
        format!("cycle {cyc}"),
        cur,
        app.theme().series(0),
    ));
    series.push(Series::points(
        "now",
        vec![here],
        app.theme().series(1),
        '◆',
    ));
    let drawn = plot(
        app,
        " stress–strain loop ",
        (x0, x1, y0, y1),
        series,
        area,
        buf,
    );
    // For clicks: where the points of the last five cycles are drawn.
    if let Some(l) = drawn {
        app.targets().set_loop(LoopArea {
            from_cycle: cyc.saturating_sub(4),
            ..l
        });
    }
}

/// The loop plot: `series` in Σ against ε over `(x0, x1, y0, y1)`, padded by a twentieth.
/// Returns where the data went and the (ε, Σ) it spans (None: too small to plot).
pub(super) fn plot(
    app: &App,
    title: &str,
    (x0, x1, y0, y1): (f64, f64, f64, f64),
    series: Vec<Series>,
    area: Rect,
    buf: &mut Buffer,
) -> Option<LoopArea> {
    let pad = |a: f64, b: f64| ((b - a) * 0.05).max(1e-4);
    let (px, py) = (pad(x0, x1), pad(y0, y1));
    let lbl = |v: f64| format!("{v:+.3}");
    let (xb, yb) = ((x0 - px, x1 + px), (y0 - py, y1 + py));
    let plot = Plot {
        block: panel(app, title.into(), false),
        x: Axis::new("ε (strain)", xb, 3, lbl),
        y: Axis::new("Σ", yb, 3, lbl),
        series,
        note: None,
    };
    let data = plot.data_area(area.intersection(buf.area));
    plot.render(area, buf);
    data.map(|area| LoopArea {
        area,
        x: xb,
        y: yb,
        from_cycle: 0,
    })
}
