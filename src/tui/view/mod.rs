//! Drawing: `impl Widget for &App` lays the screen out and hands each region to its panel, one
//! file per panel. Each panel computes only the observables it shows, and only when it is on
//! screen; the numbers shared with the export live in `tui/data.rs`.
//!
//! Layout, top to bottom: a header (title and sample), the panels, the tour caption, the status
//! bar, the message line (with progress) and the hint bar. The map's column is as wide as the
//! map at the largest zoom that fits; the presentation layout (`z`) gives the map and one plot
//! the whole screen.

mod author;
mod caption;
mod compare;
mod confirm;
mod distances;
mod help;
mod hints;
mod histograms;
mod inspector;
mod log;
mod loop_plot;
mod map;
mod picker;
mod plot;
pub mod progress;
mod prompt;
mod status;
mod sweep;
mod watch;

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Style;
use ratatui::widgets::{Block, Widget};

pub use caption::sample_text;
pub use hints::hints;
pub use status::{fields as status_fields, fit as fit_status};

use super::app::{App, View};

/// The least height of a plot panel (borders, legend, axis and labels included; it leaves seven
/// rows of plot under a one-line legend): below two of them the right column shows one plot.
pub const MIN_PLOT: u16 = 12;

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
        } else {
            self.screen(area, buf);
        }
        // What was drawn, for exports.
        self.keep_screen(buf);
    }
}

impl App {
    /// The whole screen at a usable size.
    fn screen(&self, area: Rect, buf: &mut Buffer) {
        // The caption may take a third of the height (8 lines at 24 rows, 10 at 32, 12 from 36);
        // below 32 rows it drops its border.
        let compact = area.height < 32;
        // Large captions (for a projector) may take half the height, leaving the panels ten rows.
        let cap_max = if self.look().large_caption() {
            (area.height / 2).min(area.height.saturating_sub(4 + 10))
        } else {
            (area.height / 3).clamp(5, 12)
        };
        // The message wraps over up to three lines rather than being cut.
        let message_h = progress::height(self, area.width, 3);
        let body = Rect {
            height: area.height.saturating_sub(3 + message_h),
            y: area.y + 1,
            ..area
        };
        // On a short screen the caption goes over the plots, beside the map, so the map keeps
        // the whole height (a 32×32 map at ×1 at 80×24), when it fits there over a plot.
        let side = self.side_caption(body, compact);
        let caption_h = if side.is_some() {
            0
        } else {
            caption::caption_height(self, area.width, cap_max, compact)
        };
        let [head, main, cap, status, message, hints] = Layout::vertical([
            Constraint::Length(1),
            Constraint::Min(10),
            Constraint::Length(caption_h),
            Constraint::Length(1),
            Constraint::Length(message_h),
            Constraint::Length(1),
        ])
        .areas(area);
        caption::header(self, head, buf);
        if let Some(gs) = self.glasses() {
            compare::panels(self, &gs, main, buf);
        } else if self.look().present() {
            self.present_panels(main, side, buf);
        } else {
            self.panels(main, side, buf);
        }
        if side.is_none() {
            caption::caption(self, cap, compact, buf);
        }
        status::draw(self, status, buf);
        progress::draw(self, message, buf);
        hints::draw(self, hints, buf);
        prompt::draw(self, area, buf);
        picker::draw(self, area, buf);
        // The editor leaves the message line and the hints in sight: they answer its keys.
        author::draw(
            self,
            area.intersection(Rect {
                height: message.y - area.y,
                ..area
            }),
            buf,
        );
        if self.help().is_open() {
            help::draw(self, area, buf);
        }
        confirm::draw(self, area, buf);
    }

    /// The map column's layout in `main`: the inspector's height, the zoom and the column's
    /// width. The inspector shrinks before the map does, and goes below 24 rows (80×24 leaves
    /// 20); the presentation layout has none.
    fn map_column(&self, main: Rect) -> (u16, i32, u16) {
        let (insp_h, share, most) = if self.look().present() {
            (0, 60, 65)
        } else {
            let h = match main.height {
                h if h >= 30 => 8,
                h if h >= 24 => 4,
                _ => 0,
            };
            (h, 55, 60)
        };
        let max_w = (main.width as usize * share / 100).max(32);
        let (zoom, map_w) = map::fit(self, max_w, main.height.saturating_sub(insp_h) as usize);
        let left_w = (map_w as u16).max(32).min(main.width * most / 100);
        (insp_h, zoom, left_w)
    }

    /// The caption's height in the right column of `body` on a short screen, if it goes there:
    /// a tour caption, not large, that leaves a plot of at least eight rows under it.
    fn side_caption(&self, body: Rect, compact: bool) -> Option<u16> {
        if !compact
            || self.look().large_caption()
            || self.caption().is_none()
            || self.glasses().is_some()
        {
            return None;
        }
        let (_, _, left_w) = self.map_column(body);
        let right_w = body.width.saturating_sub(left_w);
        let h = caption::caption_height(self, right_w, body.height, true);
        (h > 0 && h + 8 <= body.height).then_some(h)
    }

    /// The right column: the caption on top when it goes there (`side`), the rest for the
    /// plots.
    fn right_column(&self, right: Rect, side: Option<u16>, buf: &mut Buffer) -> Rect {
        let Some(h) = side else { return right };
        let [cap, rest] =
            Layout::vertical([Constraint::Length(h), Constraint::Min(1)]).areas(right);
        caption::caption(self, cap, true, buf);
        rest
    }

    /// The normal layout: map and inspector on the left, the loop and a lower panel on the right.
    /// Short screens give way in this order: the inspector goes first (the cursor cell's value
    /// moves into the map's title), then the two plots become one of at least
    /// [`MIN_PLOT`] rows, the one `v` picks as in the presentation layout.
    fn panels(&self, main: Rect, side: Option<u16>, buf: &mut Buffer) {
        let (insp_h, zoom, left_w) = self.map_column(main);
        let [left, right] =
            Layout::horizontal([Constraint::Length(left_w), Constraint::Min(20)]).areas(main);
        let [map_area, insp] =
            Layout::vertical([Constraint::Min(5), Constraint::Length(insp_h)]).areas(left);
        map::draw(self, map_area, zoom, insp_h == 0, buf);
        if insp_h > 0 {
            inspector::draw(self, insp, buf);
        }
        let right = self.right_column(right, side, buf);
        let one = right.height < 2 * MIN_PLOT;
        self.look().set_one_plot(one);
        if one {
            self.chosen_plot(right, buf);
            return;
        }
        let [loop_area, lower] =
            Layout::vertical([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(right);
        loop_plot::draw(self, loop_area, buf);
        self.lower(self.look().view(), lower, buf);
    }

    /// The one plot `v` picks (the presentation's and the short screen's): the loop, then each
    /// lower panel.
    fn chosen_plot(&self, area: Rect, buf: &mut Buffer) {
        match self.look().present_view() {
            None => loop_plot::draw(self, area, buf),
            Some(v) => self.lower(v, area, buf),
        }
    }

    /// The presentation layout: the map and one plot, nothing else.
    fn present_panels(&self, main: Rect, side: Option<u16>, buf: &mut Buffer) {
        let (_, zoom, left_w) = self.map_column(main);
        let [left, right] =
            Layout::horizontal([Constraint::Length(left_w), Constraint::Min(20)]).areas(main);
        map::draw(self, left, zoom, true, buf);
        let right = self.right_column(right, side, buf);
        self.chosen_plot(right, buf);
    }

    fn lower(&self, v: View, area: Rect, buf: &mut Buffer) {
        match v {
            View::Histograms => histograms::draw(self, area, buf),
            View::Distances => distances::draw(self, area, buf),
            View::Log => log::draw(self, area, buf),
            View::Graph => crate::tui::graph_panel::draw(self, area, buf),
            View::Sweep => sweep::draw(self, area, buf),
        }
    }
}

fn too_small(area: Rect, buf: &mut Buffer) {
    // Short lines, the size first: they survive even a 20-column terminal.
    let need = format!("need {}×{}", MIN_SIZE.0, MIN_SIZE.1);
    let have = format!("have {}×{}", area.width, area.height);
    let lines = [
        "Terminal too small",
        need.as_str(),
        have.as_str(),
        "enlarge it or press q",
    ];
    let y0 = area.y + area.height.saturating_sub(lines.len() as u16) / 2;
    for (k, l) in lines.iter().enumerate() {
        let yy = y0 + k as u16;
        if yy >= area.bottom() {
            break;
        }
        let w = l.chars().count() as u16;
        let x = area.x + area.width.saturating_sub(w) / 2;
        buf.set_stringn(x, yy, l, area.width as usize, Style::default());
    }
}

/// The first title of `options` (longest first) that fits a bordered panel `w` columns wide,
/// the last one otherwise: a title drops detail whole rather than being cut mid-number (a cut
/// "𝒩_T 2000" reads as 200).
pub(super) fn fitting(options: &[String], w: usize) -> String {
    options
        .iter()
        .find(|t| t.chars().count() + 2 <= w)
        .or(options.last())
        .cloned()
        .unwrap_or_default()
}

/// Lines `text` takes when word-wrapped at `width` columns (as ratatui's `Wrap` breaks it:
/// at spaces, a word longer than the line on its own lines).
pub fn wrapped_height(text: &str, width: u16) -> u16 {
    let w = width.max(1) as usize;
    let mut lines = 0u16;
    for para in text.split('\n') {
        let mut col = 0usize;
        lines += 1;
        for word in para.split_whitespace() {
            let n = word.chars().count();
            if col > 0 && col + 1 + n > w {
                lines += 1;
                col = 0;
            }
            if col > 0 {
                col += 1;
            }
            col += n;
            while col > w {
                lines += 1;
                col -= w;
            }
        }
    }
    lines
}

/// `text` word-wrapped at `width` columns, line by line (as [`wrapped_height`] counts them: at
/// spaces, a word longer than the line cut over several).
pub(super) fn wrap(text: &str, width: u16) -> Vec<String> {
    let w = width.max(1) as usize;
    let mut out = Vec::new();
    for para in text.split('\n') {
        let mut line = String::new();
        let mut col = 0usize;
        for word in para.split_whitespace() {
            let n = word.chars().count();
            if col > 0 && col + 1 + n > w {
                out.push(std::mem::take(&mut line));
                col = 0;
            }
            if col > 0 {
                line.push(' ');
                col += 1;
            }
            for ch in word.chars() {
                if col == w {
                    out.push(std::mem::take(&mut line));
                    col = 0;
                }
                line.push(ch);
                col += 1;
            }
        }
        out.push(line);
    }
    out
}

/// A bordered panel, highlighted when it has the focus.
fn panel<'a>(app: &App, title: String, focus: bool) -> Block<'a> {
    let b = Block::bordered().title(title);
    if focus {
        b.border_style(app.theme().focus())
    } else {
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_title_drops_detail_whole_rather_than_cut_a_number() {
        let t = [
            " d_st^min · 24 glasses 16×16, 𝒩_T 2000 ".to_string(),
            " d_st^min · 𝒩_T 2000 ".to_string(),
            " d_st^min ".to_string(),
        ];
        assert_eq!(fitting(&t, 80), " d_st^min · 24 glasses 16×16, 𝒩_T 2000 ");
        // 38 columns leave 36 inside the borders: the long one (39 characters) would be cut.
        assert_eq!(fitting(&t, 38), " d_st^min · 𝒩_T 2000 ");
        assert_eq!(fitting(&t, 12), " d_st^min ");
        assert_eq!(
            fitting(&t, 5),
            " d_st^min ",
            "the shortest, cut by the panel"
        );
    }

    #[test]
    fn wrap_breaks_as_wrapped_height_counts() {
        let texts = [
            "",
            "one",
            "a caption of several words that wraps over lines",
            "averyveryverylongwordthatgoesonandon then short",
            "two\nparagraphs here",
        ];
        for t in texts {
            for w in [1u16, 4, 7, 12, 30] {
                let rows = wrap(t, w);
                assert_eq!(rows.len() as u16, wrapped_height(t, w), "{t:?} at {w}");
                assert!(
                    rows.iter().all(|r| r.chars().count() <= w as usize),
                    "{rows:?}"
                );
                let words: Vec<&str> = t.split_whitespace().collect();
                assert_eq!(
                    rows.concat().replace(' ', ""),
                    words.concat(),
                    "{t:?} at {w}"
                );
            }
        }
    }
}
