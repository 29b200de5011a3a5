//! The σ± and x± histograms, with the Weibull prior and a marker at 2ε_T.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Style;
use ratatui::symbols::Marker;
use ratatui::text::Span;
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Widget};

use super::panel;
use crate::tui::app::App;
use crate::tui::data::histogram;

/// A histogram series: name, points, colour index.
type Series<'a> = (&'a str, Vec<(f64, f64)>, usize);

pub(super) fn draw(app: &App, area: Rect, buf: &mut Buffer) {
    let lat = app.session.lattice();
    let n2 = lat.cells();
    let p = lat.params();
    let [l, r] =
        Layout::horizontal([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(area);
    let sp: Vec<f64> = (0..n2).map(|i| lat.sigma_plus(i)).collect();
    let sm: Vec<f64> = (0..n2).map(|i| lat.sigma_minus(i)).collect();
    let top = p.lambda * 3.0;
    let bins = 24;
    let hp = histogram(&sp, 0.0, top, bins);
    let hm = histogram(&sm, 0.0, top, bins);
    let (k, lam) = (p.kappa, p.lambda);
    let prior: Vec<(f64, f64)> = (0..=60)
        .map(|j| {
            let s = top * j as f64 / 60.0;
            let u = s / lam;
            (s, k / lam * u.powf(k - 1.0) * (-u.powf(k)).exp())
        })
        .collect();
    let ymax = hp
        .iter()
        .chain(&hm)
        .chain(&prior)
        .map(|p| p.1)
        .fold(1e-9, f64::max);
    hist_chart(
        app,
        " σ⁺ σ⁻ and the Weibull prior ",
        vec![("σ⁺", hp, 0), ("σ⁻", hm, 1), ("prior", prior, 2)],
        (0.0, top),
        ymax,
        None,
        l,
        buf,
    );
    let xp: Vec<f64> = (0..n2).map(|i| lat.x_plus(i)).collect();
    let xm: Vec<f64> = (0..n2).map(|i| lat.x_minus(i)).collect();
    let xtop = xp
        .iter()
        .chain(&xm)
        .fold(top, |a, &b| a.max(b))
        .min(top * 2.0);
    let hxp = histogram(&xp, 0.0, xtop, bins);
    let hxm = histogram(&xm, 0.0, xtop, bins);
    let ymax = hxp.iter().chain(&hxm).map(|p| p.1).fold(1e-9, f64::max);
    let mark = 2.0 * app.session.protocol().amplitude;
    hist_chart(
        app,
        " x⁺ x⁻, marker at 2ε_T ",
        vec![("x⁺", hxp, 0), ("x⁻", hxm, 1)],
        (0.0, xtop),
        ymax,
        Some(mark),
        r,
        buf,
    );
}

#[allow(clippy::too_many_arguments)]
fn hist_chart(
    app: &App,
    title: &str,
    series: Vec<Series>,
    xr: (f64, f64),
    ymax: f64,
    mark: Option<f64>,
    area: Rect,
    buf: &mut Buffer,
) {
    let markline: Vec<(f64, f64)> = mark
        .map(|m| (0..=20).map(|j| (m, ymax * j as f64 / 20.0)).collect())
        .unwrap_or_default();
    let mut ds: Vec<Dataset> = series
        .iter()
        .map(|(name, d, k)| {
            Dataset::default()
                .name(*name)
                .marker(if *k == 2 {
                    Marker::Dot
                } else {
                    Marker::Braille
                })
                .graph_type(GraphType::Line)
                .style(Style::default().fg(app.theme.series(*k)))
                .data(d)
        })
        .collect();
    if mark.is_some() {
        ds.push(
            Dataset::default()
                .name("2ε_T")
                .marker(Marker::Braille)
                .graph_type(GraphType::Line)
                .style(Style::default().fg(app.theme.series(3)))
                .data(&markline),
        );
    }
    let lbl = |v: f64| Span::raw(format!("{v:.2}"));
    Chart::new(ds)
        .block(panel(app, title.into(), false))
        .x_axis(
            Axis::default()
                .bounds([xr.0, xr.1])
                .labels([lbl(xr.0), lbl(xr.1)]),
        )
        .y_axis(Axis::default().bounds([0.0, ymax * 1.05]))
        .legend_position(Some(ratatui::widgets::LegendPosition::TopRight))
        .hidden_legend_constraints((Constraint::Ratio(2, 3), Constraint::Ratio(2, 3)))
        .render(area, buf);
}
