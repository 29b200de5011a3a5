//! The tour editor popup: the draft's title and description, its steps with the captions before
//! them (the position marked), the caption at the position in full with what it watches, and
//! the keys.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Modifier, Style, Stylize};
use ratatui::text::Line;
use ratatui::widgets::{Block, Clear, Paragraph, Widget, Wrap};

use crate::scenario::Watch;
use crate::tui::app::{App, Author, Editing};

/// A watch quantity's short name in the editor.
fn short(w: Watch) -> &'static str {
    match w {
        Watch::Strain => "ε",
        Watch::Stress => "Σ",
        Watch::Cycle => "cycle",
        Watch::Slips => "slips",
        Watch::Avalanche => "last aval.",
        Watch::Avalanches => "avalanches",
        Watch::LimitCycle => "limit cycle",
        Watch::Amplitude => "ε_T",
        Watch::Distance => "d_st min",
        Watch::Cell => "cell",
    }
}

/// Draws the editor over the panels while it is open.
pub(super) fn draw(app: &App, area: Rect, buf: &mut Buffer) {
    let a = app.author();
    let (true, Some(d)) = (a.is_open(), a.draft()) else {
        return;
    };
    let w = area.width.saturating_sub(4).min(100);
    let h = area.height.saturating_sub(1);
    if w < 40 || h < 12 {
        return;
    }
    let r = Rect::new(area.x + (area.width - w) / 2, area.y + 1, w, h);
    Clear.render(r, buf);
    let saved = if a.saving() {
        "saving…"
    } else if a.unsaved() {
        "not saved"
    } else if a.written() {
        "saved"
    } else {
        "no edits yet"
    };
    let block = Block::bordered().title(format!(
        " writing a tour · {} steps · {saved} · esc closes (the draft stays) ",
        d.actions.len()
    ));
    let inner = block.inner(r);
    block.render(r, buf);
    let keys = if a.typing() {
        "typing: enter starts a new line of a caption (ends a title), ctrl+u clears, esc is done"
    } else {
        "↑↓ position · c caption · p pause or play on · 1…0 watch · d delete step · K J move \
         step · u undo · t title · D description · r take the session's steps · s save"
    };
    let keys_h = super::wrapped_height(keys, inner.width);
    let lines = detail_lines(a);
    let detail_h: u16 = lines
        .iter()
        .map(|l| super::wrapped_height(&l.to_string(), inner.width))
        .sum::<u16>()
        + 1;
    let [head, list, detail, foot] = Layout::vertical([
        Constraint::Length(2),
        Constraint::Min(3),
        Constraint::Length(detail_h.clamp(4, (inner.height / 2).max(4))),
        Constraint::Length(keys_h),
    ])
    .areas(inner);
    Paragraph::new(keys)
        .wrap(Wrap { trim: false })
        .style(app.theme().key())
        .render(foot, buf);
    let none = |s: &str, what: &str| {
        if s.is_empty() {
            format!("(none: {what} sets it)")
        } else {
            s.to_string()
        }
    };
    let (title, desc) = match a.editing() {
        Some(Editing::Title(t)) => (format!("{t}▏"), d.description.clone()),
        Some(Editing::Description(t)) => (d.name.clone(), format!("{t}▏")),
        _ => (none(&d.name, "t"), none(&d.description, "D")),
    };
    Paragraph::new(vec![
        Line::from(format!("title: {title}")).bold(),
        Line::from(format!("description: {desc}")).dim(),
    ])
    .render(head, buf);
    // Rows: for each position k, its caption (if any), then step k + 1.
    let mut rows: Vec<(usize, Line)> = Vec::new();
    for k in 0..=d.actions.len() {
        let here = k == a.pos();
        if let Some(c) = d.captions.iter().find(|c| c.at == k) {
            let first = c.text.lines().next().unwrap_or("");
            let mark = if c.pause { "⏸" } else { "▶" };
            rows.push((k, Line::from(format!("   {mark} “{first}”")).dim()));
        }
        let text = match d.actions.get(k) {
            Some(s) => format!(
                "{} step {}: {}{}",
                if here { "▶" } else { " " },
                k + 1,
                s.step.label(),
                s.units
                    .map_or(String::new(), |u| format!(" (partial, {u} units)"))
            ),
            None => format!("{} the end", if here { "▶" } else { " " }),
        };
        let mut l = Line::from(text);
        if here {
            l = l.style(Style::default().add_modifier(Modifier::REVERSED));
        }
        rows.push((k, l));
    }
    let cap = list.height as usize;
    let at = rows.iter().position(|(k, _)| *k == a.pos()).unwrap_or(0);
    let first = at
        .saturating_sub(cap / 2)
        .min(rows.len().saturating_sub(cap));
    Paragraph::new(
        rows.into_iter()
            .skip(first)
            .take(cap)
            .map(|(_, l)| l)
            .collect::<Vec<_>>(),
    )
    .render(list, buf);
    Paragraph::new(lines)
        .wrap(Wrap { trim: false })
        .block(Block::default().borders(ratatui::widgets::Borders::TOP))
        .render(detail, buf);
}

/// The caption at the position in full (or the text being typed) and what it watches.
fn detail_lines(a: &Author) -> Vec<Line<'static>> {
    let len = a.draft().map_or(0, |d| d.actions.len());
    let at = if a.pos() >= len {
        "at the end".to_string()
    } else {
        format!("before step {}", a.pos() + 1)
    };
    let mut lines: Vec<Line> = Vec::new();
    match (a.editing(), a.caption()) {
        (Some(Editing::Caption(t)), _) => {
            lines.push(
                Line::from(format!(
                    "caption {at} · enter: new line · esc: done (empty removes it)"
                ))
                .bold(),
            );
            let mut text: Vec<Line> = t.split('\n').map(|l| Line::from(l.to_string())).collect();
            if let Some(last) = text.last_mut() {
                last.push_span("▏");
            }
            lines.extend(text);
        }
        (_, Some(c)) => {
            lines.push(
                Line::from(format!(
                    "caption {at} · {}",
                    if c.pause { "pauses" } else { "plays on" }
                ))
                .bold(),
            );
            lines.extend(c.text.split('\n').map(|l| Line::from(l.to_string())));
        }
        (_, None) => lines.push(Line::from(format!("no caption {at}: c writes one")).dim()),
    }
    let watching = a.caption().map(|c| c.watch.clone()).unwrap_or_default();
    let toggles: Vec<String> = Watch::ALL
        .iter()
        .enumerate()
        .map(|(i, w)| {
            let on = if watching.contains(w) { "■" } else { "□" };
            format!("{} {on} {}", (i + 1) % 10, short(*w))
        })
        .collect();
    lines.push(Line::from(format!("watch: {}", toggles.join("  "))));
    lines
}
