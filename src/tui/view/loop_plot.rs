//! The stress–strain loop Σ(ε): the current cycle in colour, the four before it faded.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Rect};
use ratatui::style::{Modifier, Style};
use ratatui::symbols::Marker;
use ratatui::text::Span;
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Widget};

use super::panel;
use crate::tui::app::App;
use crate::tui::data::decimate;

pub(super) fn draw(app: &App, area: Rect, buf: &mut Buffer) {
    let curve = app.session.curve();
    let cyc = app.session.cycle();
    // The current cycle in colour, the four before it faded; older ones are not drawn.
    let old: Vec<(f64, f64)> = decimate(
        curve
            .iter()
            .filter(|p| p.cycle + 4 >= cyc && p.cycle < cyc)
            .map(|p| (p.strain, p.stress)),
        4000,
    );
    let cur: Vec<(f64, f64)> = decimate(
        curve
            .iter()
            .filter(|p| p.cycle == cyc)
            .map(|p| (p.strain, p.stress)),
        4000,
    );
    let lat = app.session.lattice();
    let here = [(lat.strain(), lat.macro_stress())];
    let all = curve.iter().filter(|p| p.cycle + 4 >= cyc);
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for p in all {
        x0 = x0.min(p.strain);
        x1 = x1.max(p.strain);
        y0 = y0.min(p.stress);
        y1 = y1.max(p.stress);
    }
    let a = app.session.protocol().amplitude;
    x0 = x0.min(-a);
    x1 = x1.max(a);
    y0 = y0.min(here[0].1).min(-0.01);
    y1 = y1.max(here[0].1).max(0.01);
    let pad = |a: f64, b: f64| ((b - a) * 0.05).max(1e-4);
    let (px, py) = (pad(x0, x1), pad(y0, y1));
    let cur_style = Style::default().fg(app.theme.series(0));
    let ds = vec![
        Dataset::default()
            .name("earlier")
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(Style::default().fg(app.theme.faded()))
            .data(&old),
        Dataset::default()
            .name(format!("cycle {cyc}"))
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(cur_style)
            .data(&cur),
        Dataset::default()
            .name("now")
            .marker(Marker::Block)
            .graph_type(GraphType::Scatter)
            .style(
                Style::default()
                    .fg(app.theme.series(1))
                    .add_modifier(Modifier::BOLD),
            )
            .data(&here),
    ];
    let lbl = |v: f64| Span::raw(format!("{v:+.3}"));
    Chart::new(ds)
        .block(panel(app, " stress–strain loop Σ(ε) ".into(), false))
        .x_axis(
            Axis::default()
                .title("ε")
                .bounds([x0 - px, x1 + px])
                .labels([lbl(x0), lbl(0.0), lbl(x1)]),
        )
        .y_axis(
            Axis::default()
                .title("Σ")
                .bounds([y0 - py, y1 + py])
                .labels([lbl(y0), lbl(y1)]),
        )
        .legend_position(Some(ratatui::widgets::LegendPosition::TopLeft))
        .hidden_legend_constraints((Constraint::Ratio(2, 3), Constraint::Ratio(2, 3)))
        .render(area, buf);
}
