//! The key help popup, generated from the keymap.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Modifier, Style, Stylize};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Widget};

use crate::tui::app::App;

pub(super) fn draw(app: &App, area: Rect, buf: &mut Buffer) {
    let w = area.width.saturating_sub(4).min(120);
    let h = area.height.saturating_sub(2);
    let r = Rect::new(area.x + (area.width - w) / 2, area.y + 1, w, h);
    Clear.render(r, buf);
    let help = app.keymap.help();
    let mut lines: Vec<Line> = Vec::new();
    let mut last = "";
    for (g, keys, desc) in &help {
        if *g != last {
            lines.push(Line::from(Span::styled(
                g.to_string(),
                Style::default().add_modifier(Modifier::BOLD | Modifier::UNDERLINED),
            )));
            last = g;
        }
        lines.push(Line::from(vec![
            Span::styled(format!("  {keys:<16}"), app.theme.key()),
            Span::raw(desc.to_string()),
        ]));
    }
    let notes = [
        "Mouse: click a cell to inspect it; with the mouse on, hold Shift to select text.",
        "Rebind keys in the [keys] table of the config (qmep.sample.toml).",
    ];
    // Two columns when the list is taller than the popup.
    let inner_h = h.saturating_sub(2) as usize;
    let block = Block::bordered().title(" keys (? or esc closes) ");
    let inner = block.inner(r);
    block.render(r, buf);
    let [inner, foot] = Layout::vertical([Constraint::Min(1), Constraint::Length(2)]).areas(inner);
    Paragraph::new(notes.map(Line::from).to_vec())
        .dim()
        .render(foot, buf);
    let inner_h = inner_h.saturating_sub(2);
    if lines.len() > inner_h && inner.width > 60 {
        let half = lines.len().div_ceil(2);
        let right = lines.split_off(half);
        let [a, b] = Layout::horizontal([Constraint::Percentage(50), Constraint::Percentage(50)])
            .areas(inner);
        Paragraph::new(lines).render(a, buf);
        Paragraph::new(right).render(b, buf);
    } else {
        Paragraph::new(lines).render(inner, buf);
    }
}
