//! Read-out distances d_st and d_m against ε_R, with the Preisach-like prediction.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Rect};
use ratatui::style::Style;
use ratatui::symbols::Marker;
use ratatui::text::Span;
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Widget};

use super::panel;
use crate::tui::app::App;

/// How a distance curve is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Look {
    /// A line (simulated d_st).
    Line,
    /// Dots joined by a line (simulated d_m).
    Dots,
    /// Points only (the Preisach prediction).
    Blocks,
}

/// A distance curve: name, points, colour index, look.
type Curve = (String, Vec<(f64, f64)>, usize, Look);

pub(super) fn draw(app: &App, area: Rect, buf: &mut Buffer) {
    let ros = app.session.readouts();
    let shown: Vec<_> = ros.iter().enumerate().rev().take(3).collect();
    let mut data: Vec<Curve> = Vec::new();
    let mut xmax = app.session.protocol().readout_max;
    let mut ymax = 0.05f64;
    for (k, r) in shown.iter().rev() {
        let tag = format!(
            "#{} {}{}",
            k + 1,
            if r.antipode { "T′" } else { "T" },
            if r.phase > 0 { "+" } else { "−" }
        );
        let dst: Vec<(f64, f64)> = r.points.iter().map(|p| (p.0, p.1)).collect();
        let dm: Vec<(f64, f64)> = r.points.iter().map(|p| (p.0, p.2)).collect();
        for p in &r.points {
            xmax = xmax.max(p.0);
            ymax = ymax.max(p.1).max(p.2);
        }
        data.push((format!("d_st {tag}"), dst, *k, Look::Line));
        data.push((format!("d_m {tag}"), dm, *k, Look::Dots));
        if app.preisach {
            for p in &r.preisach {
                xmax = xmax.max(p.0);
                ymax = ymax.max(p.1);
            }
            let rms = r
                .preisach_rms()
                .map(|e| format!(" rms {e:.3}"))
                .unwrap_or_default();
            data.push((
                format!("Preisach {tag}{rms}"),
                r.preisach.clone(),
                *k,
                Look::Blocks,
            ));
        }
    }
    let a = app.session.protocol().amplitude;
    let mark: Vec<(f64, f64)> = (0..=20).map(|j| (a, ymax * j as f64 / 20.0)).collect();
    let mut ds: Vec<Dataset> = data
        .iter()
        .map(|(name, d, k, look)| {
            Dataset::default()
                .name(name.clone())
                .marker(match look {
                    Look::Line => Marker::Braille,
                    Look::Dots => Marker::Dot,
                    Look::Blocks => Marker::HalfBlock,
                })
                .graph_type(if *look == Look::Blocks {
                    GraphType::Scatter
                } else {
                    GraphType::Line
                })
                .style(Style::default().fg(app.theme.series(*k)))
                .data(d)
        })
        .collect();
    ds.push(
        Dataset::default()
            .name("ε_T")
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(Style::default().fg(app.theme.faded()))
            .data(&mark),
    );
    let title = if ros.is_empty() {
        " distances d_st, d_m vs ε_R: press r for a read-out ".to_string()
    } else {
        if app.preisach {
            " distances to T: d_st line, d_m dots, Preisach ▄ (o) vs ε_R ".to_string()
        } else {
            " distances to T: d_st (line), d_m (dots) vs ε_R ".to_string()
        }
    };
    let lbl = |v: f64| Span::raw(format!("{v:.3}"));
    Chart::new(ds)
        .block(panel(app, title, false))
        .x_axis(Axis::default().title("ε_R").bounds([0.0, xmax]).labels([
            lbl(0.0),
            lbl(xmax / 2.0),
            lbl(xmax),
        ]))
        .y_axis(
            Axis::default()
                .bounds([0.0, ymax * 1.05])
                .labels([lbl(0.0), lbl(ymax)]),
        )
        .legend_position(Some(ratatui::widgets::LegendPosition::TopLeft))
        .hidden_legend_constraints((Constraint::Ratio(2, 3), Constraint::Ratio(2, 3)))
        .render(area, buf);
}
