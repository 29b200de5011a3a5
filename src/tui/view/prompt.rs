//! The prompt popup: what is asked, the text typed so far, and either what it will do or why
//! Enter refused it.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Stylize;
use ratatui::text::Line;
use ratatui::widgets::{Block, Clear, Paragraph, Widget, Wrap};

use crate::tui::app::{App, Request, prompt_preview};

pub(super) fn draw(app: &App, area: Rect, buf: &mut Buffer) {
    let Some(p) = app.prompt() else { return };
    let w = 76.min(area.width.saturating_sub(4));
    if w < 20 {
        return;
    }
    let second = match &p.error {
        Some(e) => Line::from(e.clone()).style(app.theme().warn()),
        None if p.text.trim().is_empty() => Line::from(p.kind.example()).dim(),
        None => match prompt_preview(app) {
            Ok(Request::Jump(n)) => Line::from(format!("enter: go to the end of cycle {n}")).dim(),
            Ok(Request::Sim(s)) => Line::from(format!("enter: {}", s.label())).dim(),
            Ok(Request::Sample(c)) => Line::from(format!("enter: {}", c.label())).dim(),
            Ok(Request::PlayRate(None)) => Line::from("enter: play avalanches again").dim(),
            Ok(Request::PlayRate(Some(r))) => {
                let amp = app.session().protocol().amplitude;
                let c = if amp > 0.0 {
                    format!(", {:.3} cycles/s at ε_T {amp}", r / (4.0 * amp))
                } else {
                    String::new()
                };
                Line::from(format!("enter: play whole cycles at ε̇ = {r}/s{c}")).dim()
            }
            Ok(Request::Search(q)) => Line::from(format!(
                "enter: {}",
                app.search_preview(&q).unwrap_or_default()
            ))
            .dim(),
            Err(e) => Line::from(e.to_string()).dim(),
        },
    };
    // The second line wraps (an error is never cut); the popup grows to hold it.
    let second_h = super::wrapped_height(&second.to_string(), w - 2);
    let h = (3 + second_h).min(area.height.saturating_sub(4));
    let r = Rect::new(area.x + 2, area.bottom().saturating_sub(h + 3), w, h);
    Clear.render(r, buf);
    Paragraph::new(vec![Line::from(format!("{}▏", p.text)), second])
        .wrap(Wrap { trim: true })
        .block(Block::bordered().title(format!(" {} · enter sets, esc cancels ", p.kind.title())))
        .render(r, buf);
}
