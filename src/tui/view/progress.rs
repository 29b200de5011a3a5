//! The message line: a progress bar while something runs (cycle k of the budget, read-out point
//! k of n, tour steps replayed), then the last message.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

use crate::scenario::{CycleState, Step};
use crate::tui::app::App;

/// (label, fraction done) of what is running, if anything.
pub fn progress(app: &App) -> Option<(String, Option<f64>)> {
    if let Some(r) = &app.rebuild {
        let (k, n) = r.progress();
        return Some((
            format!("rewinding: tour step {k} of {n}"),
            Some(if n == 0 { 1.0 } else { k as f64 / n as f64 }),
        ));
    }
    let s = &app.session;
    let step = s.current()?;
    Some(match step {
        Step::UntilLimitCycle => {
            let c = match s.cycle_state() {
                CycleState::Training(c) | CycleState::NoLimit(c) => c,
                CycleState::Limit { .. } => s.protocol().max_cycles as u64,
            };
            let b = s.protocol().max_cycles as u64;
            (
                format!("training: cycle {c} of at most {b}"),
                Some(c as f64 / b.max(1) as f64),
            )
        }
        Step::Readout => {
            let (k, n) = s
                .readouts()
                .last()
                .map(|r| (r.points.len(), r.preisach.len()))
                .unwrap_or((0, 0));
            (
                format!("read-out: point {k} of {n}"),
                Some(k as f64 / n.max(1) as f64),
            )
        }
        Step::Cycles(n) => match app.running_from_cycle() {
            Some(c0) => {
                let k = s.cycle() - c0;
                (
                    format!("cycle {k} of {n}"),
                    Some(k as f64 / n.max(1) as f64),
                )
            }
            None => (format!("{n} cycles"), None),
        },
        other => (
            format!("{} · ε = {:+.4}", other.label(), s.lattice().strain()),
            None,
        ),
    })
}

pub(super) fn draw(app: &App, area: Rect, buf: &mut Buffer) {
    let mut spans = Vec::new();
    if let Some((label, frac)) = progress(app) {
        if let Some(f) = frac {
            let w = 16usize;
            let full = ((f.clamp(0.0, 1.0) * w as f64).round() as usize).min(w);
            spans.push(Span::styled(
                format!(" {}{} ", "█".repeat(full), "░".repeat(w - full)),
                app.theme.key(),
            ));
        }
        spans.push(Span::styled(
            format!(" {label} · {} cancels │", app.keymap.key_of("cancel")),
            app.theme.key(),
        ));
    }
    if let Some(k) = app.tour.as_ref().and_then(|t| t.diverged) {
        spans.push(Span::styled(
            format!(" the tour diverged from its recording at step {k}! "),
            app.theme.warn(),
        ));
    }
    spans.push(Span::raw(format!(" {}", app.status)));
    Line::from(spans).render(area, buf);
}
