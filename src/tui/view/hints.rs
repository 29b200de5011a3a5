//! The hint bar: the keys worth knowing now.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

use crate::tui::app::App;

pub(super) fn draw(app: &App, area: Rect, buf: &mut Buffer) {
    let mut spans = Vec::new();
    for (k, d) in app.keymap.hints() {
        spans.push(Span::styled(k, app.theme.key()));
        spans.push(Span::raw(format!(" {d}  ")));
    }
    Line::from(spans).render(area, buf);
}
