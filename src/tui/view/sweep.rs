//! The sweep panel: what the in-app ε_T sweep (`E`) has found so far, as the paper's Fig. 2B
//! and C. Above, the fractions of glasses in an elastic, a period-1 or a multiperiodic limit
//! cycle, or in none, against ε_T; below, the depth d_st^min of the memory minimum of the mean
//! parallel and sequential read-outs. ε_hys and ε_irr are drawn once the fractions cross one half.
//! Points appear as amplitudes finish; nothing is computed here.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::widgets::Widget;

use super::plot::{Axis, Plot, Series, vline};
use super::{fitting, panel};
use crate::report::live::Reading;
use crate::tui::app::App;

/// Markers of the four classes: elastic, period 1, multiperiodic, none.
const CLASS_MARKS: [char; 4] = ['●', '■', '▲', '×'];

/// The largest ε_T of the axis: the sweep's last amplitude, rounded up to 0.01.
fn x_max(app: &App) -> f64 {
    let top = match app.sweep().config() {
        Some(c) => c.amps.last().copied(),
        None => app.options().sweep.amps.last().copied(),
    };
    (top.unwrap_or(0.1) * 100.0).ceil() / 100.0
}

/// The fractions' title: how far the sweep is.
fn progress_title(app: &App, width: u16) -> String {
    let s = app.sweep();
    let (done, n) = s.points();
    let titles = match s.progress() {
        Some((g, total, t)) => vec![
            format!(
                " limit cycles · {done}/{n} ε_T · {g}/{total} glasses · {:.0} s ",
                t.as_secs_f64()
            ),
            format!(" limit cycles · {done}/{n} ε_T · {:.0} s ", t.as_secs_f64()),
            format!(" {done}/{n} ε_T · {:.0} s ", t.as_secs_f64()),
        ],
        None if n > 0 && done < n => vec![
            format!(" limit cycles · stopped at {done}/{n} ε_T "),
            format!(" stopped at {done}/{n} ε_T "),
        ],
        None if n > 0 => vec![
            format!(" limit cycles · {n} ε_T, done "),
            format!(" {n} ε_T, done "),
        ],
        None => vec![" limit cycles vs ε_T ".into(), " limit cycles ".into()],
    };
    fitting(&titles, width as usize)
}

/// The minima's title: the experiment.
fn experiment_title(app: &App, width: u16) -> String {
    let (side, glasses, cycles) = match app.sweep().config() {
        Some(c) => (c.params.size, c.realizations, c.cycles),
        None => {
            let p = &app.options().sweep;
            (p.size, p.glasses, p.cycles)
        }
    };
    fitting(
        &[
            format!(" d_st^min · {glasses} glasses {side}×{side}, 𝒩_T {cycles} "),
            format!(" d_st^min · {glasses} × {side}×{side}, 𝒩_T {cycles} "),
            format!(" d_st^min · 𝒩_T {cycles} "),
            " d_st^min ".into(),
        ],
        width as usize,
    )
}

/// The vertical marks of ε_hys and ε_irr, once found.
fn transitions(r: &Reading, y1: f64, app: &App) -> Vec<Series> {
    let mut v = Vec::new();
    for (name, c, k) in [("ε_hys", &r.eps_hys, 5), ("ε_irr", &r.eps_irr, 6)] {
        if let Some(x) = c.value {
            v.push(vline(
                format!("{name} {x:.3}"),
                x,
                0.0,
                y1,
                app.theme().series(k),
            ));
        }
    }
    v
}

/// The class fractions against ε_T (Fig. 2B), the sweep's progress in the title.
fn fractions(app: &App, r: Option<&Reading>, area: Rect, buf: &mut Buffer) {
    let mut series = Vec::new();
    if let Some(r) = r {
        let cols: [(&str, &Vec<f64>); 4] = [
            ("elastic", &r.elastic),
            ("period 1", &r.period1),
            ("multiperiodic", &r.multi),
            ("none", &r.none),
        ];
        for (k, (name, v)) in cols.iter().enumerate() {
            let pts: Vec<(f64, f64)> = r.amps.iter().copied().zip(v.iter().copied()).collect();
            series.push(Series::line(*name, pts, app.theme().series(k)).marked(CLASS_MARKS[k], 1));
        }
        series.extend(transitions(r, 1.0, app));
    }
    let note = r.is_none().then(|| {
        let p = &app.options().sweep;
        format!(
            "no sweep yet: {} trains {} glasses of {2}×{2} at {3} values of ε_T",
            app.keymap().key_of("sweep"),
            p.glasses,
            p.size,
            p.amps.len()
        )
    });
    Plot {
        block: panel(app, progress_title(app, area.width), false),
        x: Axis::new(
            "ε_T",
            (0.0, x_max(app)),
            ticks(area.width.saturating_sub(10)),
            |v| format!("{v:.3}"),
        ),
        y: Axis::new("fraction", (0.0, 1.0), 3, |v| format!("{v:.1}")),
        series,
        note,
    }
    .render(area, buf);
}

/// d_st^min of the mean read-outs against ε_T (Fig. 2C); gaps where a curve has no minimum.
fn minima(app: &App, r: Option<&Reading>, area: Rect, buf: &mut Buffer) {
    let mut series = Vec::new();
    let mut ymax = 0.1f64;
    if let Some(r) = r {
        for (k, (name, mins, mark)) in [
            ("parallel", &r.min_parallel, '●'),
            ("sequential", &r.min_sequential, '○'),
        ]
        .into_iter()
        .enumerate()
        {
            let c = app.theme().series(k);
            let pts: Vec<Option<(f64, f64)>> = r
                .amps
                .iter()
                .zip(mins)
                .map(|(&e, m)| m.map(|m| (e, m.d)))
                .collect();
            for p in pts.iter().flatten() {
                ymax = ymax.max(p.1);
            }
            // Lines only between neighbours that both have a minimum.
            for w in pts.windows(2) {
                if let [Some(a), Some(b)] = w {
                    series.push(Series::line("", vec![*a, *b], c));
                }
            }
            series.push(Series::points(
                name,
                pts.into_iter().flatten().collect(),
                c,
                mark,
            ));
        }
        series.extend(transitions(r, ymax * 1.05, app));
    }
    Plot {
        block: panel(app, experiment_title(app, area.width), false),
        x: Axis::new(
            "ε_T",
            (0.0, x_max(app)),
            ticks(area.width.saturating_sub(10)),
            |v| format!("{v:.3}"),
        ),
        y: Axis::new("d_st^min", (0.0, ymax * 1.05), 2, |v| format!("{v:.2}")),
        series,
        note: None,
    }
    .render(area, buf);
}

/// Tick labels that fit a plot `width` columns wide (labels are five characters).
fn ticks(width: u16) -> usize {
    match width {
        w if w >= 50 => 5,
        w if w >= 30 => 3,
        _ => 2,
    }
}

pub(super) fn draw(app: &App, area: Rect, buf: &mut Buffer) {
    let r = app.sweep().reading();
    // Stacked when there is height for two plots, side by side when there is width; in a small
    // panel (80×24) the fractions alone, and the presentation layout (`z`) shows both.
    if area.height >= 16 {
        let [a, b] =
            Layout::vertical([Constraint::Percentage(55), Constraint::Percentage(45)]).areas(area);
        fractions(app, r, a, buf);
        minima(app, r, b, buf);
    } else if area.width >= 72 {
        let [a, b] = Layout::horizontal([Constraint::Percentage(55), Constraint::Percentage(45)])
            .areas(area);
        fractions(app, r, a, buf);
        minima(app, r, b, buf);
    } else {
        fractions(app, r, area, buf);
    }
}
