//! The question popup: what the explorer asks before quitting or before an absurd request, and
//! the two answers.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Stylize;
use ratatui::text::Line;
use ratatui::widgets::{Block, Clear, Paragraph, Widget, Wrap};

use super::wrapped_height;
use crate::tui::app::App;

pub(super) fn draw(app: &App, area: Rect, buf: &mut Buffer) {
    let Some(q) = app.question() else { return };
    let w = area.width.saturating_sub(4).min(72);
    if w < 20 {
        return;
    }
    let text_h = wrapped_height(&q.text, w.saturating_sub(2));
    let h = (text_h + 4).min(area.height.saturating_sub(2));
    let r = Rect::new(
        area.x + (area.width - w) / 2,
        area.y + area.height.saturating_sub(h) / 2,
        w,
        h,
    );
    Clear.render(r, buf);
    let lines = vec![
        Line::from(q.text.as_str()),
        Line::from(""),
        Line::from("y or enter: yes · n or esc: no").bold(),
    ];
    Paragraph::new(lines)
        .wrap(Wrap { trim: true })
        .block(
            Block::bordered()
                .title(" a question ")
                .border_style(app.theme().warn()),
        )
        .render(r, buf);
}
