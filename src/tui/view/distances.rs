//! Read-out distances d_st and d_m against ε_R, with the Preisach-like prediction. Each read-out
//! is measured against the state it started from (T at a cycle end, T′ half a cycle later); the
//! title names them. Read-outs are told apart by marker shape, d_st from d_m by filled and
//! hollow markers. The latest read-out stands out (bold) and the others dim (`i` picks another
//! or none, `I` draws it alone); under NO_COLOR the dimmed ones keep only their markers.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Modifier;
use ratatui::widgets::Widget;

use super::panel;
use super::plot::{Axis, Plot, Series, vline};
use crate::session::Readout;
use crate::tui::app::{App, READOUTS_SHOWN, readout_tag};
use crate::tui::theme::ColorMode;

/// Markers of the read-outs shown, oldest first: (d_st, d_m, Preisach). Each read-out has its
/// own shapes, so they stay apart without colour.
const MARKS: [(char, char, char); READOUTS_SHOWN] = [
    ('●', '○', '×'),
    ('■', '□', '+'),
    ('▲', '△', '*'),
    ('◆', '◇', 'x'),
    ('▼', '▽', '#'),
    ('★', '☆', '%'),
];

/// Which of `len` read-outs are shown (the latest [`READOUTS_SHOWN`]) and which one stands out
/// (an index into the session's read-outs), as `look` says.
pub(super) fn shown(len: usize, highlight: Option<usize>) -> (usize, Option<usize>) {
    let first = len.saturating_sub(READOUTS_SHOWN);
    let hi = highlight
        .filter(|_| len > 0)
        .map(|k| len - 1 - k.min(len - first - 1));
    (first, hi)
}

pub(super) fn draw(app: &App, area: Rect, buf: &mut Buffer) {
    let ros = app.session().readouts();
    let (first, hi) = shown(ros.len(), app.look().highlight());
    let solo = app.look().solo();
    let mono = app.theme().mode == ColorMode::Mono;
    let mut series = Vec::new();
    let mut bounds = (app.session().protocol().readout_max, 0.05f64);
    let mut refs = Vec::new();
    // The highlighted read-out first: its markers are drawn on top and it leads the legend.
    let mut order: Vec<usize> = (first..ros.len()).filter(|&k| Some(k) != hi).collect();
    if let Some(h) = hi {
        order.insert(0, h);
    }
    for k in (first..ros.len()).filter(|&k| !solo || Some(k) == hi) {
        refs.push(format!(
            "#{} {}",
            k + 1,
            if ros[k].antipode { "T′" } else { "T" }
        ));
    }
    for k in order {
        let r = &ros[k];
        let dim = hi.is_some_and(|h| h != k);
        if dim && solo {
            continue;
        }
        let (ms, mm, mp) = MARKS[(k - first) % READOUTS_SHOWN];
        let (c, modifier) = if dim {
            (app.theme().series_dim(k - first), Modifier::DIM)
        } else if hi.is_some() {
            (app.theme().series(k - first), Modifier::BOLD)
        } else {
            (app.theme().series(k - first), Modifier::empty())
        };
        let tag = format!("#{} {}", k + 1, readout_tag(r));
        let (dst, dm) = curves(r, &mut bounds);
        // A dimmed read-out has one legend entry (both markers and its name); in mono it
        // drops its lines, so the highlighted one is the only line drawn.
        let (n_st, n_m, n_p) = if dim {
            (format!("{mm} {tag}"), String::new(), String::new())
        } else {
            (
                format!("d_st {tag}"),
                format!("d_m {tag}"),
                format!("Preisach {tag}"),
            )
        };
        let line = |name: String, pts, m| {
            let mut s = Series::line(name, pts, c).marked(m, 1).styled(modifier);
            s.line = !(dim && mono);
            s
        };
        series.push(line(n_st, dst, ms));
        series.push(line(n_m, dm, mm));
        if app.look().preisach() {
            preisach_bounds(r, &mut bounds);
            let rms = if dim {
                String::new()
            } else {
                r.preisach_rms()
                    .map(|e| format!(" rms {e:.3}"))
                    .unwrap_or_default()
            };
            let name = if n_p.is_empty() { n_p } else { n_p + &rms };
            series.push(Series::points(name, r.preisach.clone(), c, mp).styled(modifier));
        }
    }
    let a = app.session().protocol().amplitude;
    series.push(vline("ε_T", a, 0.0, bounds.1, app.theme().faded()));
    let title = if ros.is_empty() {
        " read-out distances d_st, d_m vs ε_R ".to_string()
    } else {
        let of = if first > 0 {
            format!(", the last {} of {}", ros.len() - first, ros.len())
        } else {
            String::new()
        };
        let full = format!(
            " distances to the start state ({}{of}) vs ε_R ",
            refs.join(", ")
        );
        // Narrow panels drop the list first (the legend names every read-out).
        if full.chars().count() + 2 <= area.width as usize {
            full
        } else if first > 0 {
            format!(
                " distances to the start state (the last {} of {}) vs ε_R ",
                ros.len() - first,
                ros.len()
            )
        } else {
            " distances to the start state vs ε_R ".to_string()
        }
    };
    let note = ros.is_empty().then(|| {
        format!(
            "no read-out yet: {} runs one from a zero-strain state",
            app.keymap().key_of("readout")
        )
    });
    plot(app, title, series, bounds, note, area, buf);
}

/// Points of a curve, (x, y).
pub(super) type Curve = Vec<(f64, f64)>;

/// A read-out's d_st and d_m curves against ε_R, widening `bounds` (ε_R, d) to hold them.
pub(super) fn curves(r: &Readout, bounds: &mut (f64, f64)) -> (Curve, Curve) {
    for p in &r.points {
        bounds.0 = bounds.0.max(p.0);
        bounds.1 = bounds.1.max(p.1).max(p.2);
    }
    let dst = r.points.iter().map(|p| (p.0, p.1)).collect();
    let dm = r.points.iter().map(|p| (p.0, p.2)).collect();
    (dst, dm)
}

/// Widens `bounds` (ε_R, d) to hold a read-out's Preisach prediction.
pub(super) fn preisach_bounds(r: &Readout, bounds: &mut (f64, f64)) {
    for p in &r.preisach {
        bounds.0 = bounds.0.max(p.0);
        bounds.1 = bounds.1.max(p.1);
    }
}

/// The distances plot: `series` against ε_R from 0 to `bounds.0`, d from 0 to a little above
/// `bounds.1`, with `note` under the legend.
pub(super) fn plot(
    app: &App,
    title: String,
    series: Vec<Series>,
    bounds: (f64, f64),
    note: Option<String>,
    area: Rect,
    buf: &mut Buffer,
) {
    let lbl = |v: f64| format!("{v:.3}");
    Plot {
        block: panel(app, title, false),
        x: Axis::new("ε_R", (0.0, bounds.0), 3, lbl),
        y: Axis::new("d", (0.0, bounds.1 * 1.05), 2, lbl),
        series,
        note,
    }
    .render(area, buf);
}
