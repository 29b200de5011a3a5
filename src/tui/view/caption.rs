//! The header line (scenario title and description, or the sample) and the tour's caption box,
//! whose title says where the tour stands: step k of n, running, paused, or on a detour.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style, Stylize};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Padding, Paragraph, Widget, Wrap};

use super::{wrap, wrapped_height};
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
    // Large captions: bold text.
    let text_mode = if app.look().large_caption() && text_mode == Mode::Plain {
        Mode::Bold
    } else {
        text_mode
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
    let inner = width.saturating_sub(pad(app, compact));
    let ls = lines(app, compact);
    if ls.is_empty() {
        return 0;
    }
    let chrome = if compact { 0 } else { 2 };
    let text: u16 = if app.look().large_caption() {
        large_rows(ls, inner, max.saturating_sub(chrome)).len() as u16
    } else {
        ls.iter().map(|(l, _)| wrapped_height(l, inner)).sum()
    };
    (text + chrome).min(max)
}

/// A large caption's rows: the lines wrapped at `width`, double-spaced when that fits in
/// `max` rows (a projected screen reads better so), single-spaced otherwise.
fn large_rows(ls: Vec<(String, Mode)>, width: u16, max: u16) -> Vec<(String, Mode)> {
    let rows: Vec<(String, Mode)> = ls
        .into_iter()
        .flat_map(|(l, m)| wrap(&l, width).into_iter().map(move |r| (r, m)))
        .collect();
    if rows.len() * 2 - 1 > max as usize {
        return rows;
    }
    let mut out = Vec::with_capacity(rows.len() * 2);
    for (k, r) in rows.into_iter().enumerate() {
        if k > 0 {
            out.push((String::new(), Mode::Plain));
        }
        out.push(r);
    }
    out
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
    let mut ls = lines(app, compact);
    if ls.is_empty() {
        return;
    }
    let large = app.look().large_caption();
    if large {
        let chrome = if compact { 0 } else { 2 };
        let inner = area.width.saturating_sub(pad(app, compact));
        ls = large_rows(ls, inner, area.height.saturating_sub(chrome));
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
    let mut p = Paragraph::new(lines).style(app.theme().caption());
    if !large {
        p = p.wrap(Wrap { trim: true });
    }
    let side = if large { 1 } else { 0 };
    if !compact {
        p = p.block(
            Block::bordered()
                .title(format!(" {} ", state(app)))
                .padding(Padding::horizontal(side)),
        );
    } else if large {
        p = p.block(Block::new().padding(Padding::horizontal(side)));
    }
    p.render(area, buf);
}

/// Columns the caption's frame takes from its width: the border (unless `compact`), and a
/// margin on each side for large captions.
fn pad(app: &App, compact: bool) -> u16 {
    let border = if compact { 0 } else { 2 };
    let margin = if app.look().large_caption() { 2 } else { 0 };
    border + margin
}
