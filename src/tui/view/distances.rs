//! Read-out distances d_st and d_m against ε_R, with the Preisach-like prediction. Each read-out
//! is measured against the state it started from (T at a cycle end, T′ half a cycle later); the
//! title names them. Read-outs are told apart by marker shape, d_st from d_m by filled and
//! hollow markers.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::widgets::Widget;

use super::panel;
use super::plot::{Axis, Plot, Series, vline};
use crate::session::Readout;
use crate::tui::app::App;

/// Markers of the last three read-outs: (d_st, d_m, Preisach).
const MARKS: [(char, char, char); 3] = [('●', '○', '×'), ('■', '□', '+'), ('▲', '△', '*')];

/// "T+", "T′−": the start state and the read-out's direction.
pub(super) fn tag(r: &Readout) -> String {
    format!(
        "{}{}",
        if r.antipode { "T′" } else { "T" },
        if r.phase > 0 { "+" } else { "−" }
    )
}

pub(super) fn draw(app: &App, area: Rect, buf: &mut Buffer) {
    let ros = app.session().readouts();
    let first = ros.len().saturating_sub(3);
    let mut series = Vec::new();
    let mut xmax = app.session().protocol().readout_max;
    let mut ymax = 0.05f64;
    let mut refs = Vec::new();
    for (k, r) in ros.iter().enumerate().skip(first) {
        let (ms, mm, mp) = MARKS[(k - first) % 3];
        let c = app.theme().series(k - first);
        let tag = format!("#{} {}", k + 1, tag(r));
        refs.push(format!(
            "#{} {}",
            k + 1,
            if r.antipode { "T′" } else { "T" }
        ));
        for p in &r.points {
            xmax = xmax.max(p.0);
            ymax = ymax.max(p.1).max(p.2);
        }
        let dst: Vec<(f64, f64)> = r.points.iter().map(|p| (p.0, p.1)).collect();
        let dm: Vec<(f64, f64)> = r.points.iter().map(|p| (p.0, p.2)).collect();
        series.push(Series::line(format!("d_st {tag}"), dst, c).marked(ms, 1));
        series.push(Series::line(format!("d_m {tag}"), dm, c).marked(mm, 1));
        if app.look().preisach() {
            for p in &r.preisach {
                xmax = xmax.max(p.0);
                ymax = ymax.max(p.1);
            }
            let rms = r
                .preisach_rms()
                .map(|e| format!(" rms {e:.3}"))
                .unwrap_or_default();
            series.push(Series::points(
                format!("Preisach {tag}{rms}"),
                r.preisach.clone(),
                c,
                mp,
            ));
        }
    }
    let a = app.session().protocol().amplitude;
    series.push(vline("ε_T", a, 0.0, ymax, app.theme().faded()));
    let title = if ros.is_empty() {
        " read-out distances d_st, d_m vs ε_R ".to_string()
    } else {
        format!(
            " distances to the start state ({}) vs ε_R ",
            refs.join(", ")
        )
    };
    let note = ros.is_empty().then(|| {
        format!(
            "no read-out yet: {} runs one from a zero-strain state",
            app.keymap().key_of("readout")
        )
    });
    let lbl = |v: f64| format!("{v:.3}");
    Plot {
        block: panel(app, title, false),
        x: Axis::new("ε_R", (0.0, xmax), 3, lbl),
        y: Axis::new("d", (0.0, ymax * 1.05), 2, lbl),
        series,
        note,
    }
    .render(area, buf);
}
