//! The header line (scenario title and description, or the sample) and the tour's caption box,
//! whose title says where the tour stands: step k of n, running, paused, or on a detour.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style, Stylize};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph, Widget, Wrap};

use super::wrapped_height;
use crate::tui::app::App;

/// "32×32, seed 1, poorly aged glass".
pub fn sample_text(app: &App) -> String {
    crate::tui::app::sample_words(app.session().setup())
}

/// The one-line header.
pub(super) fn header(app: &App, area: Rect, buf: &mut Buffer) {
    let (title, rest) = match app.tour() {
        Some(t) => (
            format!(" {} ", app.title()),
            format!(
                "— {} ({})",
                if t.scenario.description.is_empty() {
                    "a guided tour".to_string()
                } else {
                    t.scenario.description.clone()
                },
                sample_text(app)
            ),
        ),
        None => (
            " qmep explorer ".to_string(),
            format!("— {}", sample_text(app)),
        ),
    };
    let w = area.width as usize;
    let title: String = title.chars().take(w).collect();
    let left = w.saturating_sub(title.chars().count());
    let mut rest: String = rest.chars().collect();
    if rest.chars().count() > left {
        rest = rest
            .chars()
            .take(left.saturating_sub(1))
            .collect::<String>()
            + "…";
    }
    Line::from(vec![
        Span::styled(title, Style::default().add_modifier(Modifier::BOLD)),
        Span::raw(rest).dim(),
    ])
    .render(area, buf);
}

/// The caption's lines (state line when `compact`, the detour notice, the text paragraph by
/// paragraph, the watched quantities), each with whether it is dimmed or bold.
fn lines(app: &App, compact: bool) -> Vec<(String, Mode)> {
    let (Some(c), Some(t)) = (app.caption(), app.tour()) else {
        return Vec::new();
    };
    let k = |n: &str| app.keymap().key_of(n);
    let mut out = Vec::new();
    if compact {
        out.push((state(app), Mode::Bold));
    }
    let text_mode = if app.detoured() {
        out.push((
            format!(
                "You left the tour at step {}; it waits. {} returns to it, {} saves your own steps first.",
                t.pos,
                k("tour-next"),
                k("save")
            ),
            Mode::Bold,
        ));
        Mode::Dim
    } else {
        Mode::Plain
    };
    for para in c.text.split('\n') {
        out.push((para.to_string(), text_mode));
    }
    if let Some(w) = super::watch::line(app) {
        out.push((w, Mode::Key));
    }
    out
}

/// How a caption line is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    Plain,
    Dim,
    Bold,
    Key,
}

/// Lines the caption needs at `width`, at most `max`: borders and text, or, `compact`, a
/// state line over the text with no border. Counted as the wrap will break them, so no line
/// is cut.
pub(super) fn caption_height(app: &App, width: u16, max: u16, compact: bool) -> u16 {
    let inner = if compact {
        width
    } else {
        width.saturating_sub(2)
    };
    let ls = lines(app, compact);
    if ls.is_empty() {
        return 0;
    }
    let text: u16 = ls.iter().map(|(l, _)| wrapped_height(l, inner)).sum();
    let chrome = if compact { 0 } else { 2 };
    (text + chrome).min(max)
}

/// Where the tour stands, in words.
fn state(app: &App) -> String {
    let Some(t) = app.tour() else {
        return String::new();
    };
    let k = |n: &str| app.keymap().key_of(n);
    let s = if app.jobs().rebuild().is_some() || app.jobs().rewinding().is_some() {
        "rewinding…".to_string()
    } else if app.detoured() {
        format!("detour · {} goes back to the tour", k("tour-next"))
    } else if t.inflight {
        match app.session().current() {
            Some(s) => format!("running: {}", s.label()),
            None => "running".into(),
        }
    } else if t.finished() {
        format!("finished · {} restarts", k("rewind"))
    } else if app.play().playing() {
        format!("playing · {} pauses", k("play"))
    } else {
        format!("paused · {} next step", k("tour-next"))
    };
    format!("tour step {}/{} · {s}", t.pos, t.len())
}

/// The caption.
pub(super) fn caption(app: &App, area: Rect, compact: bool, buf: &mut Buffer) {
    let ls = lines(app, compact);
    if ls.is_empty() {
        return;
    }
    let lines: Vec<Line> = ls
        .into_iter()
        .map(|(l, m)| match m {
            Mode::Plain => Line::from(l),
            Mode::Dim => Line::from(l).dim(),
            Mode::Bold => Line::from(l).bold(),
            Mode::Key => Line::from(l).style(app.theme().key()),
        })
        .collect();
    let mut p = Paragraph::new(lines)
        .wrap(Wrap { trim: true })
        .style(app.theme().caption());
    if !compact {
        p = p.block(Block::bordered().title(format!(" {} ", state(app))));
    }
    p.render(area, buf);
}
