//! One chart widget for every plot panel: axis titles with their symbols, a legend strip that
//! never vanishes (it sits above the plot area and wraps), and series told apart by a marker
//! glyph as well as by colour, so a NO_COLOR terminal can still tell them apart.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Line as Segment};
use ratatui::widgets::{Block, Widget};

/// One curve or set of points.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Series {
    /// Legend text.
    pub name: String,
    /// Points, in plot coordinates.
    pub points: Vec<(f64, f64)>,
    /// Colour (Reset in monochrome).
    pub color: Color,
    /// Join the points with a line.
    pub line: bool,
    /// A glyph drawn at the points (every `every`-th), shown in the legend too.
    pub marker: Option<char>,
    /// Marker stride (1: every point).
    pub every: usize,
    /// Where the markers go when not on the points (a histogram's bin centres).
    pub marker_at: Vec<(f64, f64)>,
    /// Modifiers of the markers and the legend entry (bold for a highlighted series, dim for
    /// the ones that give way).
    pub modifier: Modifier,
}

impl Series {
    /// A line, with an optional marker at every point.
    pub(super) fn line(name: impl Into<String>, points: Vec<(f64, f64)>, color: Color) -> Series {
        Series {
            name: name.into(),
            points,
            color,
            line: true,
            marker: None,
            every: 1,
            marker_at: Vec::new(),
            modifier: Modifier::empty(),
        }
    }

    /// Points only.
    pub(super) fn points(
        name: impl Into<String>,
        points: Vec<(f64, f64)>,
        color: Color,
        marker: char,
    ) -> Series {
        Series {
            name: name.into(),
            points,
            color,
            line: false,
            marker: Some(marker),
            every: 1,
            marker_at: Vec::new(),
            modifier: Modifier::empty(),
        }
    }

    /// Adds a marker glyph every `every` points.
    pub(super) fn marked(mut self, marker: char, every: usize) -> Series {
        self.marker = Some(marker);
        self.every = every.max(1);
        self
    }

    /// Draws the markers and the legend entry with these modifiers.
    pub(super) fn styled(mut self, m: Modifier) -> Series {
        self.modifier = m;
        self
    }

    /// Adds a marker glyph at the given places instead of at the points.
    pub(super) fn marked_at(mut self, marker: char, at: Vec<(f64, f64)>) -> Series {
        self.marker = Some(marker);
        self.marker_at = at;
        self
    }

    /// The legend's glyph: the marker, or a dash for a plain line.
    fn glyph(&self) -> char {
        self.marker.unwrap_or('─')
    }
}

/// An axis: title (with its symbol), bounds and tick labels (spread evenly).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Axis {
    /// e.g. "ε" or "density".
    pub title: String,
    /// (low, high).
    pub bounds: (f64, f64),
    /// Tick labels, low to high.
    pub labels: Vec<String>,
}

impl Axis {
    /// An axis with `ticks` evenly spaced labels written by `fmt`.
    pub(super) fn new(
        title: impl Into<String>,
        bounds: (f64, f64),
        ticks: usize,
        fmt: impl Fn(f64) -> String,
    ) -> Axis {
        let ticks = ticks.max(2);
        let labels = (0..ticks)
            .map(|k| fmt(bounds.0 + (bounds.1 - bounds.0) * k as f64 / (ticks - 1) as f64))
            .collect();
        Axis {
            title: title.into(),
            bounds,
            labels,
        }
    }
}

/// The chart.
#[derive(Debug, Clone)]
pub(super) struct Plot<'a> {
    /// The frame (title, border style).
    pub block: Block<'a>,
    /// Abscissa.
    pub x: Axis,
    /// Ordinate.
    pub y: Axis,
    /// The series, drawn in order (later on top).
    pub series: Vec<Series>,
    /// A note under the legend (such as "press r for a read-out"), wrapped to the panel.
    pub note: Option<String>,
}

/// The legend laid out in at most `max_lines` lines of `width` columns: names are cut (never
/// dropped) until it fits.
pub(super) fn legend_lines(
    series: &[Series],
    width: usize,
    max_lines: usize,
) -> Vec<Vec<(String, Style)>> {
    let longest = series
        .iter()
        .map(|s| s.name.chars().count())
        .max()
        .unwrap_or(0);
    let mut cut = longest;
    loop {
        let l = legend_cut(series, width, cut);
        if l.len() <= max_lines.max(1) || cut <= 3 {
            return l;
        }
        cut -= 1;
    }
}

fn legend_cut(series: &[Series], width: usize, cut: usize) -> Vec<Vec<(String, Style)>> {
    let mut lines: Vec<Vec<(String, Style)>> = vec![Vec::new()];
    let mut used = 0usize;
    for s in series.iter().filter(|s| !s.name.is_empty()) {
        let name: String = if s.name.chars().count() > cut {
            s.name
                .chars()
                .take(cut.saturating_sub(1))
                .collect::<String>()
                + "…"
        } else {
            s.name.clone()
        };
        let text = format!("{} {name}", s.glyph());
        let w = text.chars().count().min(width.max(1));
        let text: String = text.chars().take(w).collect();
        let gap = if used == 0 { 0 } else { 2 };
        if used > 0 && used + gap + w > width {
            lines.push(Vec::new());
            used = 0;
        }
        let gap = if used == 0 { 0 } else { 2 };
        used += gap + w;
        let style = Style::default().fg(s.color).add_modifier(s.modifier);
        lines.last_mut().expect("one line").push((text, style));
    }
    if lines.last().is_some_and(|l| l.is_empty()) {
        lines.pop();
    }
    lines
}

/// Where [`Plot::render`] puts each part inside its block: one layout for the drawing and for
/// [`Plot::data_area`], so that a click maps to the cell the data was drawn in.
struct Layout {
    /// The legend's lines (text and style of each entry), drawn from the top.
    legend: Vec<Vec<(String, Style)>>,
    /// The note's lines, under the legend.
    note: Vec<String>,
    /// The width of the y labels and title, left of the axis.
    ylw: u16,
    /// The data's cells, inside the axes (None: too small to plot).
    plot: Option<Rect>,
}

impl Plot<'_> {
    /// The layout in `inner`, the block's inside (None: too small for anything).
    fn layout(&self, inner: Rect) -> Option<Layout> {
        if inner.width < 12 || inner.height < 4 {
            return None;
        }
        // Legend strip on top: every entry stays visible, on as many lines as it needs (up to
        // half the panel); only the names are cut when a line is narrower than one entry.
        // Small panels get a one-line legend (shortened names); larger ones up to half the height.
        let max_lines = if inner.height < 9 {
            1
        } else {
            inner.height / 2
        };
        let mut legend = legend_lines(&self.series, inner.width as usize, max_lines as usize);
        legend.truncate(max_lines as usize);
        let legend_h = legend.len() as u16;
        // The note wraps rather than being cut, on the rows the plot can spare (it keeps
        // three); a note that needs more ends in "…".
        let room = inner.height.saturating_sub(legend_h + 5) as usize;
        let mut note = Vec::new();
        if let Some(n) = &self.note
            && room > 0
        {
            note = super::wrap(n, inner.width);
            if note.len() > room {
                note.truncate(room);
                let last = note.last_mut().expect("room > 0");
                let keep = (inner.width as usize).saturating_sub(1);
                *last = last.chars().take(keep).collect::<String>() + "…";
            }
        }
        let top = inner.y + legend_h + note.len() as u16;
        // Left: the y labels and the y title; bottom: the x labels and the x title.
        let ylw = self
            .y
            .labels
            .iter()
            .map(|l| l.chars().count())
            .chain([self.y.title.chars().count()])
            .max()
            .unwrap_or(1)
            .min(inner.width as usize / 3) as u16;
        let rows = inner.bottom().saturating_sub(top);
        let plot = (rows >= 3)
            .then(|| {
                Rect::new(
                    inner.x + ylw + 1,
                    top,
                    inner.width.saturating_sub(ylw + 1),
                    // One row for the axis line, one for the x labels.
                    rows - 2,
                )
            })
            .filter(|p| p.width >= 4 && p.height >= 1);
        Some(Layout {
            legend,
            note,
            ylw,
            plot,
        })
    }

    /// The cells [`Plot::render`] puts the data in, inside the axes, when drawn in `area`
    /// (None: too small to plot). For clicks: a cell maps to (x, y) through the axes' bounds.
    pub(super) fn data_area(&self, area: Rect) -> Option<Rect> {
        self.layout(self.block.inner(area))?.plot
    }
}

impl Widget for Plot<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let area = area.intersection(buf.area);
        let inner = self.block.inner(area);
        let layout = self.layout(inner);
        self.block.render(area, buf);
        let Some(Layout {
            legend,
            note,
            ylw,
            plot,
        }) = layout
        else {
            return;
        };
        for (k, l) in legend.iter().enumerate() {
            let mut spans = Vec::new();
            for (j, (text, c)) in l.iter().enumerate() {
                if j > 0 {
                    spans.push(Span::raw("  "));
                }
                spans.push(Span::styled(text.clone(), *c));
            }
            Line::from(spans).render(Rect::new(inner.x, inner.y + k as u16, inner.width, 1), buf);
        }
        let note_top = inner.y + legend.len() as u16;
        for (k, l) in note.iter().enumerate() {
            let y = note_top + k as u16;
            buf.set_stringn(inner.x, y, l, inner.width as usize, Style::default());
        }
        let Some(plot) = plot else {
            return;
        };
        // The axes.
        for y in plot.top()..plot.bottom() {
            buf[(plot.x - 1, y)].set_char('│');
        }
        buf[(plot.x - 1, plot.bottom())].set_char('└');
        for x in plot.left()..plot.right() {
            buf[(x, plot.bottom())].set_char('─');
        }
        // y title on the top row, tick labels spread from the bottom row up.
        buf.set_stringn(
            inner.x,
            plot.top(),
            &self.y.title,
            ylw as usize,
            Style::default(),
        );
        let ny = self.y.labels.len();
        for (k, l) in self.y.labels.iter().enumerate() {
            let row = if ny > 1 {
                plot.bottom() - 1 - ((plot.height - 1) as usize * k / (ny - 1)) as u16
            } else {
                plot.bottom() - 1
            };
            if row == plot.top() && ny > 1 && k + 1 == ny && self.y.title.chars().count() > 0 {
                // The title holds the top row; the top label goes one below.
                if plot.height > 2 {
                    let w = l.chars().count() as u16;
                    buf.set_stringn(
                        inner.x + ylw.saturating_sub(w),
                        row + 1,
                        l,
                        ylw as usize,
                        Style::default(),
                    );
                }
                continue;
            }
            let w = l.chars().count() as u16;
            buf.set_stringn(
                inner.x + ylw.saturating_sub(w),
                row,
                l,
                ylw as usize,
                Style::default(),
            );
        }
        // x labels under the axis: first left-aligned, last right-aligned before the title.
        let xrow = plot.bottom() + 1;
        if xrow < inner.bottom() {
            let title = format!(" {}", self.x.title);
            let tw = title.chars().count() as u16;
            let right = plot.right().saturating_sub(tw);
            let nx = self.x.labels.len();
            for (k, l) in self.x.labels.iter().enumerate() {
                let w = l.chars().count() as u16;
                let centre = plot.x as usize
                    + if nx > 1 {
                        (right.saturating_sub(plot.x) as usize) * k / (nx - 1)
                    } else {
                        0
                    };
                let x = if k == 0 {
                    plot.x
                } else if k + 1 == nx {
                    right.saturating_sub(w)
                } else {
                    (centre as u16).saturating_sub(w / 2)
                };
                if x + w <= right {
                    buf.set_stringn(x, xrow, l, w as usize, Style::default());
                }
            }
            buf.set_stringn(right, xrow, &title, tw as usize, Style::default());
        }
        let (x0, x1) = self.x.bounds;
        let (y0, y1) = self.y.bounds;
        let series = &self.series;
        Canvas::default()
            .marker(Marker::Braille)
            .x_bounds([x0, x1])
            .y_bounds([y0, y1])
            .paint(|ctx| {
                for s in series.iter().filter(|s| s.line) {
                    for w in s.points.windows(2) {
                        ctx.draw(&Segment {
                            x1: w[0].0,
                            y1: w[0].1,
                            x2: w[1].0,
                            y2: w[1].1,
                            color: s.color,
                        });
                    }
                    if s.points.len() == 1 {
                        let p = s.points[0];
                        ctx.draw(&Segment {
                            x1: p.0,
                            y1: p.1,
                            x2: p.0,
                            y2: p.1,
                            color: s.color,
                        });
                    }
                }
                // Markers last to first: where points coincide, the earlier series (the legend's
                // first, the main curves) stay on top.
                for s in series.iter().rev() {
                    let Some(m) = s.marker else { continue };
                    let at = if s.marker_at.is_empty() {
                        &s.points
                    } else {
                        &s.marker_at
                    };
                    let n = at.len();
                    for (k, p) in at.iter().enumerate() {
                        // Every `every`-th point, and always the last.
                        if k % s.every != 0 && k + 1 != n {
                            continue;
                        }
                        let inside = p.0 >= x0 && p.0 <= x1 && p.1 >= y0 && p.1 <= y1;
                        if inside {
                            ctx.print(
                                p.0,
                                p.1,
                                Span::styled(
                                    m.to_string(),
                                    Style::default().fg(s.color).add_modifier(s.modifier),
                                ),
                            );
                        }
                    }
                }
            })
            .render(plot, buf);
    }
}

/// A vertical line at `x` from `y0` to `y1` (markers such as ε_T), as a series whose legend
/// glyph and end marks are `┆`.
pub(super) fn vline(name: impl Into<String>, x: f64, y0: f64, y1: f64, color: Color) -> Series {
    Series::line(name, vec![(x, y0), (x, y1)], color).marked_at('┆', vec![(x, y1)])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(buf: &Buffer) -> String {
        let mut s = String::new();
        for y in 0..buf.area.height {
            for x in 0..buf.area.width {
                s.push_str(buf[(x, y)].symbol());
            }
            s.push('\n');
        }
        s
    }

    #[test]
    fn the_data_area_is_where_render_puts_the_axes() {
        for (w, h, note) in [
            (60u16, 20u16, None),
            (40, 12, Some("a note")),
            // A note that wraps onto three rows (the empty panels' notes do at 80 columns).
            (
                30,
                16,
                Some("no read-out yet: r runs one on the driven glass, D lockstep: both"),
            ),
            (30, 9, None),
        ] {
            let plot = Plot {
                block: Block::bordered().title(" t "),
                x: Axis::new("ε", (-1.0, 1.0), 3, |v| format!("{v:+.3}")),
                y: Axis::new("Σ", (-1.0, 1.0), 3, |v| format!("{v:+.3}")),
                series: vec![Series::line(
                    "cycle 3",
                    vec![(-1.0, -1.0), (1.0, 1.0)],
                    Color::Reset,
                )],
                note: note.map(String::from),
            };
            let area = Rect::new(0, 0, w, h);
            let d = plot.data_area(area).expect("room to plot");
            let mut buf = Buffer::empty(area);
            plot.render(area, &mut buf);
            // The y axis runs down the column left of the data, the x axis under it.
            assert_eq!(buf[(d.x - 1, d.bottom())].symbol(), "└", "{w}×{h}");
            assert_eq!(buf[(d.x - 1, d.y)].symbol(), "│", "{w}×{h}");
            assert_eq!(buf[(d.right() - 1, d.bottom())].symbol(), "─", "{w}×{h}");
            if d.y > 1 {
                assert_ne!(buf[(d.x - 1, d.y - 1)].symbol(), "│", "{w}×{h}: the top");
            }
        }
    }

    #[test]
    fn every_legend_entry_shows_with_its_marker_and_the_axis_titles() {
        let series: Vec<Series> = (0..9)
            .map(|k| {
                Series::line(
                    format!("curve number {k}"),
                    vec![(0.0, k as f64), (1.0, 1.0)],
                    Color::Reset,
                )
                .marked(['●', '○', '×', '■', '□', '+', '▲', '△', '*'][k], 1)
            })
            .collect();
        let plot = Plot {
            block: Block::bordered().title(" test "),
            x: Axis::new("ε_R", (0.0, 1.0), 3, |v| format!("{v:.1}")),
            y: Axis::new("d", (0.0, 9.0), 2, |v| format!("{v:.0}")),
            series,
            note: None,
        };
        let mut buf = Buffer::empty(Rect::new(0, 0, 60, 20));
        plot.render(buf.area, &mut buf);
        let t = text(&buf);
        for k in 0..9 {
            assert!(t.contains(&format!("curve number {k}")), "{t}");
        }
        for m in ['●', '○', '×', '■', '□', '+', '▲', '△', '*'] {
            assert!(t.matches(m).count() >= 2, "{m} in legend and plot:\n{t}");
        }
        assert!(t.contains("ε_R") && t.contains('d'), "{t}");
    }
}
