//! The key help popup, generated from the keymap. It uses two columns when the terminal is wide
//! enough and scrolls (↑↓, PgUp/PgDn) when it does not fit, so every group can be read at 80×24.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style, Stylize};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Widget};

use crate::tui::app::App;

/// Notes under the key list.
const NOTES: [&str; 3] = [
    "Mouse: click a cell to inspect it (click again for the lower of two rows); click a row of \
     the avalanche log or a point of the loop to go back there; the wheel zooms; with the mouse \
     on, hold Shift to select text.",
    "A step of your own during a tour is a detour: the tour waits, and its next-step key goes back to it.",
    "Rebind keys in the [keys] table of the config (qmep.sample.toml).",
];

/// The key lines; a description longer than the column goes on under itself, never cut.
fn lines(app: &App, key_w: usize, col_w: usize) -> Vec<Line<'static>> {
    // One column is left free, so a description never touches the next column's text.
    let room = col_w.saturating_sub(key_w + 4).max(12);
    let mut out: Vec<Line> = Vec::new();
    let mut last = "";
    for (g, keys, desc) in app.keymap().help() {
        if g != last {
            out.push(Line::from(Span::styled(
                g.to_string(),
                Style::default().add_modifier(Modifier::BOLD | Modifier::UNDERLINED),
            )));
            last = g;
        }
        let mut parts = wrap(desc, room).into_iter();
        out.push(Line::from(vec![
            Span::styled(format!("  {keys:<key_w$} "), app.theme().key()),
            Span::raw(parts.next().unwrap_or_default()),
        ]));
        for more in parts {
            out.push(Line::from(format!("  {:<key_w$} {more}", "")));
        }
    }
    out
}

/// `text` broken at spaces into lines of at most `width` characters (a longer word is split).
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut out = Vec::new();
    let mut line = String::new();
    for w in text.split_whitespace() {
        let n = line.chars().count();
        if n > 0 && n + 1 + w.chars().count() > width {
            out.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(w);
        while line.chars().count() > width {
            let head: String = line.chars().take(width).collect();
            line = line.chars().skip(width).collect();
            out.push(head);
        }
    }
    if !line.is_empty() || out.is_empty() {
        out.push(line);
    }
    out
}

/// The notes, wrapped to `width` by words (they scroll with the keys).
fn notes(width: usize) -> Vec<Line<'static>> {
    let mut out = vec![Line::from(Span::styled(
        "notes",
        Style::default().add_modifier(Modifier::BOLD | Modifier::UNDERLINED),
    ))];
    for n in NOTES {
        let mut line = String::from(" ");
        for w in n.split_whitespace() {
            if line.chars().count() + 1 + w.chars().count() > width && line.len() > 1 {
                out.push(Line::from(std::mem::take(&mut line)).dim());
                line = String::from("   ");
            }
            line.push(' ');
            line.push_str(w);
        }
        out.push(Line::from(line).dim());
    }
    out
}

/// The glossary, wrapped to `width`: the terms of what the screen shows now, then the others.
fn glossary(app: &App, width: usize) -> Vec<Line<'static>> {
    let (here, rest) = crate::tui::glossary::for_screen(app.look().field(), app.look().view());
    let mut out = Vec::new();
    for (title, terms) in [("on the screen now", here), ("more terms", rest)] {
        out.push(Line::from(Span::styled(
            title,
            Style::default().add_modifier(Modifier::BOLD | Modifier::UNDERLINED),
        )));
        for t in terms {
            let mut parts = wrap(&format!("{}: {}", t.name, t.text), width.saturating_sub(3));
            let first = parts.remove(0);
            // The name leads the first line (a name longer than the line is drawn whole there).
            let cut = first
                .char_indices()
                .nth(t.name.chars().count())
                .map_or(first.len(), |(i, _)| i);
            let (name, rest_of) = first.split_at(cut);
            out.push(Line::from(vec![
                Span::raw("  "),
                Span::styled(name.to_string(), app.theme().key()),
                Span::raw(rest_of.to_string()),
            ]));
            for p in parts {
                out.push(Line::from(format!("   {p}")));
            }
        }
    }
    out
}

pub(super) fn draw(app: &App, area: Rect, buf: &mut Buffer) {
    let w = area.width.saturating_sub(2).min(160);
    let h = area.height.saturating_sub(2);
    if w < 20 || h < 6 {
        return;
    }
    let r = Rect::new(area.x + (area.width - w) / 2, area.y + 1, w, h);
    Clear.render(r, buf);
    let two = w >= 100;
    let col_w = if two { (w - 2) / 2 } else { w - 2 } as usize;
    let key_w = if col_w >= 60 { 16 } else { 12 };
    let mut keys = lines(app, key_w, col_w);
    keys.extend(notes(col_w.saturating_sub(1)));
    let block =
        Block::bordered().title(" keys, then a glossary · ↑↓ pgup pgdn scroll · esc closes ");
    let list = block.inner(r);
    let cap = list.height as usize;
    // The keys in two columns when wide enough, side by side on each row; the glossary below
    // them at the full width.
    let mut all: Vec<Line> = if two {
        let half = keys.len().div_ceil(2);
        let right = keys.split_off(half);
        let left_w = (list.width / 2) as usize;
        let mut rows = Vec::with_capacity(half);
        let mut right = right.into_iter();
        for l in keys {
            let pad = left_w.saturating_sub(l.width());
            let mut spans = l.spans;
            spans.push(Span::raw(" ".repeat(pad)));
            if let Some(r) = right.next() {
                spans.extend(r.spans);
            }
            rows.push(Line::from(spans));
        }
        rows
    } else {
        keys
    };
    all.push(Line::default());
    all.extend(glossary(app, (list.width as usize).saturating_sub(1)));
    let longest = all.len();
    let max_scroll = longest.saturating_sub(cap) as u16;
    app.help().set_max_scroll(max_scroll);
    let scroll = app.help().scroll().min(max_scroll);
    let title_bottom = if max_scroll == 0 {
        String::new()
    } else if scroll >= max_scroll {
        format!(" end of the list · ↑ scrolls back ({} lines) ", longest)
    } else {
        format!(
            " lines {}–{} of {} · ↓ for more ",
            scroll + 1,
            scroll as usize + cap,
            longest
        )
    };
    block
        .title_bottom(Line::from(title_bottom).right_aligned())
        .render(r, buf);
    Paragraph::new(all).scroll((scroll, 0)).render(list, buf);
}
