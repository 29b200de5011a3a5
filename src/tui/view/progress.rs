//! The message line: a progress bar while something runs (cycle k of the budget, read-out point
//! k of n, tour steps replayed), then the last message.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget, Wrap};

use crate::session::Step;
use crate::tui::app::App;

/// (label, fraction done) of what is running, if anything.
pub fn progress(app: &App) -> Option<(String, Option<f64>)> {
    if let Some(r) = app.jobs().rebuild() {
        if r.preparing() {
            return Some((
                format!(
                    "preparing the glass: {}",
                    crate::tui::app::sample_words(&r.setup)
                ),
                None,
            ));
        }
        let (k, n) = r.progress();
        return Some((
            format!("rewinding: tour step {k} of {n} replayed"),
            Some(if n == 0 { 1.0 } else { k as f64 / n as f64 }),
        ));
    }
    let s = app.session();
    if let (Some(g), Some((k, n))) = (app.jobs().rewinding(), s.rewind_progress()) {
        return Some((
            format!("{}: re-simulating", g.what),
            Some(if n == 0 { 1.0 } else { k as f64 / n as f64 }),
        ));
    }
    // Play by cycles: where the cycle is (its commands are only a pace's worth of cycles).
    if app.plays_cycles() {
        let a = 4.0 * s.protocol().amplitude;
        let within = crate::tui::app::cycle_path(s) - s.cycle() as f64 * a;
        return Some((
            format!(
                "cycle {}, quarter {} · {} pauses",
                s.cycle() + 1,
                s.quarter() + 1,
                app.keymap().key_of("play")
            ),
            Some(if a > 0.0 { within / a } else { 0.0 }),
        ));
    }
    let step = s.current()?;
    let (k, total) = s.progress()?;
    Some(match (step, total) {
        (Step::UntilLimitCycle, Some(b)) => (
            format!("training: cycle {k} of at most {b}"),
            Some(k as f64 / b.max(1) as f64),
        ),
        (Step::Readout, Some(n)) => (
            format!(
                "read-out: point {} of {n} at {} ({}/{} pace)",
                (k + 1).min(n),
                if app.play().paces_readouts() {
                    app.speed_label()
                } else {
                    "max".into()
                },
                app.keymap().key_of("faster"),
                app.keymap().key_of("slower")
            ),
            Some(k as f64 / n.max(1) as f64),
        ),
        (Step::Cycles(_), Some(n)) => (
            format!("cycle {} of {n}", (k + 1).min(n)),
            Some(k as f64 / n.max(1) as f64),
        ),
        (other, _) => (
            format!("{} · ε = {:+.4}", other.label(), s.lattice().strain()),
            None,
        ),
    })
}

/// The message line's pieces: the progress bar and label, a divergence warning, the message.
fn spans(app: &App) -> Vec<Span<'static>> {
    let mut spans = Vec::new();
    if let Some((label, frac)) = progress(app) {
        if let Some(f) = frac {
            let w = 16usize;
            let full = ((f.clamp(0.0, 1.0) * w as f64).round() as usize).min(w);
            spans.push(Span::styled(
                format!(" {}{} ", "█".repeat(full), "░".repeat(w - full)),
                app.theme().key(),
            ));
        }
        spans.push(Span::styled(
            format!(" {label} · {} cancels │", app.keymap().key_of("cancel")),
            app.theme().key(),
        ));
    }
    if let Some(k) = app.tour().and_then(|t| t.diverged) {
        spans.push(Span::styled(
            format!(" the tour diverged from its recording at step {k}! "),
            app.theme().warn(),
        ));
    }
    spans.push(Span::raw(format!(" {}", app.status())));
    spans
}

/// Lines the message needs at `width` (it wraps, never cut), at most `max`: counted by the
/// paragraph the message line draws, so that its leading space and doubled spaces count too.
pub fn height(app: &App, width: u16, max: u16) -> u16 {
    let rows = paragraph(app).line_count(width.max(1));
    u16::try_from(rows).unwrap_or(u16::MAX).clamp(1, max.max(1))
}

pub(super) fn draw(app: &App, area: Rect, buf: &mut Buffer) {
    paragraph(app).render(area, buf);
}

fn paragraph(app: &App) -> Paragraph<'_> {
    Paragraph::new(Line::from(spans(app))).wrap(Wrap { trim: false })
}

#[cfg(test)]
mod tests {
    use ratatui::buffer::Buffer;
    use ratatui::layout::Rect;

    use super::{draw, height};
    use crate::tui::testing::app;

    /// At every width the rows `height` gives show the whole message: no word is lost, also
    /// where the message's leading space is what overflows a row.
    #[test]
    fn the_message_gets_the_rows_its_words_need_at_every_width() {
        let app = app();
        let words: Vec<&str> = app.status().split_whitespace().collect();
        let len = app.status().chars().count() as u16;
        // From the width of the longest word (a longer word is cut over rows by design).
        let longest = words.iter().map(|w| w.chars().count()).max().unwrap_or(1) as u16;
        for w in longest + 1..=len + 4 {
            let h = height(&app, w, 100);
            let area = Rect::new(0, 0, w, h);
            let mut buf = Buffer::empty(area);
            draw(&app, area, &mut buf);
            let shown: String = (0..h)
                .map(|y| (0..w).map(|x| buf[(x, y)].symbol()).collect::<String>() + " ")
                .collect();
            let got: Vec<&str> = shown.split_whitespace().collect();
            assert_eq!(got, words, "at width {w}, {h} rows");
        }
    }
}
