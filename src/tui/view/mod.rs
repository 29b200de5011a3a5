//! Drawing: `impl Widget for &App` lays the screen out and hands each region to its panel, one
//! file per panel. Each panel computes only the observables it shows, and only when it is on
//! screen; the numbers shared with the export live in [`super::data`].

mod distances;
mod help;
mod hints;
mod histograms;
mod inspector;
mod log;
mod loop_plot;
mod map;
mod status;

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Widget, Wrap};

use super::app::{App, PromptKind, View};
use super::heatmap::extent;
use super::theme::ColorMode;

/// Below this size only a notice is drawn.
pub const MIN_SIZE: (u16, u16) = (80, 24);

impl Widget for &App {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let area = area.intersection(buf.area);
        if area.width == 0 || area.height == 0 {
            return;
        }
        if area.width < MIN_SIZE.0 || area.height < MIN_SIZE.1 {
            too_small(area, buf);
            return;
        }
        // The caption box grows with its text (word wrap needs a little slack), up to 8 lines.
        let caption_h = match self.caption() {
            Some(c) => {
                let w = area.width.saturating_sub(2).max(1) as usize;
                (c.text.chars().count() * 11 / 10 / w + 3).min(8) as u16
            }
            None => 0,
        };
        let [main, cap, status, message, hints] = Layout::vertical([
            Constraint::Min(10),
            Constraint::Length(caption_h),
            Constraint::Length(1),
            Constraint::Length(1),
            Constraint::Length(1),
        ])
        .areas(area);
        let n = self.session.lattice().size();
        let mono = self.theme.mode == ColorMode::Mono;
        let left_w = {
            let (w, _) = extent(n, 2, mono);
            (w + 2).min(main.width as usize * 45 / 100).max(30) as u16
        };
        let [left, right] =
            Layout::horizontal([Constraint::Length(left_w), Constraint::Min(20)]).areas(main);
        let [map, inspector] =
            Layout::vertical([Constraint::Min(6), Constraint::Length(9)]).areas(left);
        let [loop_area, lower] =
            Layout::vertical([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(right);
        map::draw(self, map, buf);
        inspector::draw(self, inspector, buf);
        loop_plot::draw(self, loop_area, buf);
        match self.view {
            View::Histograms => histograms::draw(self, lower, buf),
            View::Distances => distances::draw(self, lower, buf),
            View::Log => log::draw(self, lower, buf),
            View::Graph => crate::tui::graph_panel::draw(self, lower, buf),
        }
        if let Some(c) = self.caption() {
            let title = match &self.tour {
                Some(t) => format!(
                    " tour {}/{}{} ",
                    t.pos,
                    t.scenario.actions.len(),
                    if c.pause && !self.playing {
                        " · paused: space or n continues"
                    } else {
                        ""
                    }
                ),
                None => " caption ".into(),
            };
            Paragraph::new(c.text.as_str())
                .wrap(Wrap { trim: true })
                .style(self.theme.caption())
                .block(Block::bordered().title(title))
                .render(cap, buf);
        }
        status::draw(self, status, buf);
        let mut msg = vec![Span::raw(format!(" {}", self.status))];
        if let Some(k) = self.tour.as_ref().and_then(|t| t.diverged) {
            msg.insert(
                0,
                Span::styled(format!(" tour diverged at step {k}! "), self.theme.warn()),
            );
        }
        Line::from(msg).render(message, buf);
        hints::draw(self, hints, buf);
        if let Some(p) = &self.prompt {
            let what = match p.kind {
                PromptKind::Jump => "jump to cycle",
                PromptKind::Amplitude => "training amplitude ε_T",
                PromptKind::Readout => "read-out: largest ε_R and points",
            };
            let r = Rect::new(
                area.x + 2,
                area.bottom().saturating_sub(6),
                50.min(area.width - 4),
                3,
            );
            Clear.render(r, buf);
            Paragraph::new(format!("{}▏", p.text))
                .block(Block::bordered().title(format!(" {what} (enter / esc) ")))
                .render(r, buf);
        }
        if self.help {
            help::draw(self, area, buf);
        }
    }
}

fn too_small(area: Rect, buf: &mut Buffer) {
    let msg = format!(
        "Terminal too small: {}×{}, need at least {}×{}",
        area.width, area.height, MIN_SIZE.0, MIN_SIZE.1
    );
    let y = area.y + area.height / 2;
    let lines = [msg.as_str(), "enlarge the window, or q to quit"];
    for (k, l) in lines.iter().enumerate() {
        let yy = y + k as u16;
        if yy >= area.bottom() {
            break;
        }
        let w = l.chars().count() as u16;
        let x = area.x + area.width.saturating_sub(w) / 2;
        buf.set_stringn(x, yy, l, area.width as usize, Style::default());
    }
}

/// A bordered panel, highlighted when it has the focus.
fn panel<'a>(app: &App, title: String, focus: bool) -> Block<'a> {
    let b = Block::bordered().title(title);
    if focus {
        b.border_style(app.theme.focus())
    } else {
        b
    }
}
