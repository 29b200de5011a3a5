//! The lattice map: half blocks (`▀`, foreground = upper row, background = lower row), so one
//! terminal cell shows two lattice rows and cells look square. Zoom magnifies; a negative zoom
//! averages blocks of cells. In monochrome mode the map is a shade ramp, one row per line.

use ratatui::buffer::Buffer;
use ratatui::layout::{Position, Rect};
use ratatui::style::{Color, Modifier};
use ratatui::widgets::Widget;

use super::theme::{ColorMode, SHADES, Theme};

/// A scalar field on an N×N lattice, ready to draw.
#[derive(Debug, Clone)]
pub(super) struct FieldData {
    /// Side N.
    pub n: usize,
    /// Values, row-major (y·N + x).
    pub values: Vec<f64>,
    /// Colour scale: signed fields map [−range, range], others [lo, hi].
    pub lo: f64,
    /// Upper end of the scale.
    pub hi: f64,
    /// Diverging (signed) or sequential.
    pub signed: bool,
}

impl FieldData {
    /// Builds the data and its scale (signed: symmetric about 0).
    pub(super) fn new(n: usize, values: Vec<f64>, signed: bool) -> FieldData {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for &v in &values {
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        if !lo.is_finite() {
            lo = 0.0;
            hi = 0.0;
        }
        if signed {
            let m = lo.abs().max(hi.abs());
            lo = -m;
            hi = m;
        }
        FieldData {
            n,
            values,
            lo,
            hi,
            signed,
        }
    }

    /// Value at lattice cell (x, y).
    pub(super) fn at(&self, x: usize, y: usize) -> f64 {
        self.values[y * self.n + x]
    }

    /// Position of v on the scale: [−1, 1] for signed, [0, 1] otherwise.
    pub(super) fn unit(&self, v: f64) -> f64 {
        if self.signed {
            if self.hi > 0.0 { v / self.hi } else { 0.0 }
        } else if self.hi > self.lo {
            (v - self.lo) / (self.hi - self.lo)
        } else {
            0.0
        }
    }

    fn block_mean(&self, x: usize, y: usize, f: usize) -> f64 {
        let mut s = 0.0;
        let mut k = 0.0;
        for yy in y..(y + f).min(self.n) {
            for xx in x..(x + f).min(self.n) {
                s += self.at(xx, yy);
                k += 1.0;
            }
        }
        if k > 0.0 { s / k } else { 0.0 }
    }
}

/// The heat-map widget.
pub(super) struct HeatMap<'a> {
    /// The field.
    pub data: &'a FieldData,
    /// Colours.
    pub theme: &'a Theme,
    /// ≥ 1: terminal columns per lattice cell; ≤ −2: lattice cells per column (block mean).
    pub zoom: i32,
    /// First lattice cell shown (pan).
    pub origin: (usize, usize),
    /// Cursor cell, drawn highlighted.
    pub cursor: Option<(usize, usize)>,
    /// Cells to mark with a dot (the last avalanche), row-major.
    pub marks: Option<&'a [bool]>,
}

/// Relative luminance (0 dark, 1 light) of a terminal colour; unknown colours count as dark.
pub(super) fn luma(c: Color) -> f64 {
    let (r, g, b) = match c {
        Color::Rgb(r, g, b) => (r, g, b),
        Color::Indexed(i) if (16..232).contains(&i) => {
            const STEPS: [u8; 6] = [0, 95, 135, 175, 215, 255];
            let k = i - 16;
            (
                STEPS[(k / 36) as usize],
                STEPS[(k / 6 % 6) as usize],
                STEPS[(k % 6) as usize],
            )
        }
        Color::Indexed(i) if i >= 232 => {
            let v = 8 + 10 * (i - 232);
            (v, v, v)
        }
        Color::White | Color::Gray | Color::LightYellow | Color::LightCyan => (230, 230, 230),
        _ => (0, 0, 0),
    };
    (0.2126 * r as f64 + 0.7152 * g as f64 + 0.0722 * b as f64) / 255.0
}

/// Black on light colours, white on dark ones.
pub(super) fn contrast(c: Color) -> Color {
    if luma(c) > 0.5 {
        Color::Black
    } else {
        Color::White
    }
}

impl HeatMap<'_> {
    /// Lattice cell for a (column, sub-row) offset, if inside.
    fn cell(&self, col: usize, sub: usize) -> Option<(usize, usize)> {
        let (x, y) = if self.zoom >= 1 {
            let z = self.zoom as usize;
            (col / z, sub / z)
        } else {
            let f = (-self.zoom).max(1) as usize;
            (col * f, sub * f)
        };
        let (x, y) = (x + self.origin.0, y + self.origin.1);
        (x < self.data.n && y < self.data.n).then_some((x, y))
    }

    fn value(&self, c: (usize, usize)) -> f64 {
        if self.zoom <= -2 {
            self.data.block_mean(c.0, c.1, (-self.zoom) as usize)
        } else {
            self.data.at(c.0, c.1)
        }
    }

    fn color(&self, v: f64) -> Color {
        let u = self.data.unit(v);
        if self.data.signed {
            self.theme.div(u)
        } else {
            self.theme.seq(u)
        }
    }

    fn in_cursor(&self, c: (usize, usize)) -> bool {
        match self.cursor {
            None => false,
            Some(k) if self.zoom <= -2 => {
                let f = (-self.zoom) as usize;
                k.0 >= c.0 && k.0 < c.0 + f && k.1 >= c.1 && k.1 < c.1 + f
            }
            Some(k) => k == c,
        }
    }

    fn marked(&self, c: (usize, usize)) -> bool {
        let Some(m) = self.marks else { return false };
        if self.zoom <= -2 {
            let f = (-self.zoom) as usize;
            (c.1..(c.1 + f).min(self.data.n))
                .any(|y| (c.0..(c.0 + f).min(self.data.n)).any(|x| m[y * self.data.n + x]))
        } else {
            m.get(c.1 * self.data.n + c.0).copied().unwrap_or(false)
        }
    }
}

impl Widget for HeatMap<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let area = area.intersection(buf.area);
        let mono = self.theme.mode == ColorMode::Mono;
        for ty in 0..area.height {
            for tx in 0..area.width {
                let pos = Position::new(area.x + tx, area.y + ty);
                if mono {
                    let Some(c) = self.cell(tx as usize, ty as usize) else {
                        continue;
                    };
                    let u = self.data.unit(self.value(c));
                    let u = if self.data.signed { 0.5 + 0.5 * u } else { u };
                    let k = ((u * 4.0).round() as usize).min(4);
                    let ch = if self.in_cursor(c) {
                        '@'
                    } else if self.marked(c) {
                        '*'
                    } else {
                        SHADES[k]
                    };
                    buf[pos].set_char(ch);
                    continue;
                }
                let top = self.cell(tx as usize, 2 * ty as usize);
                let bot = self.cell(tx as usize, 2 * ty as usize + 1);
                let Some(t) = top else { continue };
                let mut fg = self.color(self.value(t));
                let mut bg = match bot {
                    Some(b) => self.color(self.value(b)),
                    None => Color::Reset,
                };
                let mut ch = '▀';
                let mark_t = self.marked(t);
                let mark_b = bot.is_some_and(|b| self.marked(b));
                if mark_t || mark_b {
                    // A dot on the marked half's colour (the other half's colour gives way).
                    let base = if mark_t { fg } else { bg };
                    ch = if mark_t && !mark_b {
                        '˙'
                    } else if mark_b && !mark_t {
                        '.'
                    } else {
                        ':'
                    };
                    bg = base;
                    fg = contrast(base);
                }
                // The cursor: its half painted in the colour that contrasts most with the cell,
                // so it shows on light (ℓ = 0 on the diverging map) and dark cells alike.
                if self.in_cursor(t) {
                    let c = contrast(fg);
                    if ch == '▀' {
                        fg = c;
                    } else {
                        ch = '▀';
                        fg = contrast(bg);
                    }
                }
                if bot.is_some_and(|b| self.in_cursor(b)) {
                    if ch != '▀' {
                        ch = '▀';
                        fg = bg;
                    }
                    bg = contrast(bg);
                }
                let cell = &mut buf[pos];
                cell.set_char(ch).set_fg(fg).set_bg(bg);
                if ch != '▀' {
                    cell.modifier.insert(Modifier::BOLD);
                }
            }
        }
    }
}

/// Half-block rows needed for the lattice at a zoom: (columns, terminal rows).
pub(super) fn extent(n: usize, zoom: i32, mono: bool) -> (usize, usize) {
    let cells = if zoom >= 1 {
        n * zoom as usize
    } else {
        n.div_ceil((-zoom).max(1) as usize)
    };
    (cells, if mono { cells } else { cells.div_ceil(2) })
}

/// The largest zoom at which the lattice fits `w × h` terminal cells (negative: shrink).
pub(super) fn fit_zoom(n: usize, w: usize, h: usize, mono: bool) -> i32 {
    for z in (1..=8).rev() {
        let (cw, ch) = extent(n, z, mono);
        if cw <= w && ch <= h {
            return z;
        }
    }
    for f in 2..=64 {
        let (cw, ch) = extent(n, -f, mono);
        if cw <= w && ch <= h {
            return -f;
        }
    }
    -64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_rows_per_cell_and_colours() {
        let d = FieldData::new(2, vec![0.0, 4.0, 4.0, 0.0], false);
        let theme = Theme::default();
        let mut buf = Buffer::empty(Rect::new(0, 0, 2, 1));
        HeatMap {
            data: &d,
            theme: &theme,
            zoom: 1,
            origin: (0, 0),
            cursor: None,
            marks: None,
        }
        .render(buf.area, &mut buf);
        let c0 = &buf[(0, 0)];
        assert_eq!(c0.symbol(), "▀");
        assert_eq!(c0.fg, theme.seq(0.0));
        assert_eq!(c0.bg, theme.seq(1.0));
        assert_eq!(buf[(1, 0)].fg, theme.seq(1.0));
    }

    #[test]
    fn the_cursor_contrasts_with_light_and_dark_cells() {
        // A white (0 on the diverging map) and a dark cell, cursor on each in turn.
        let d = FieldData::new(2, vec![0.0, 0.0, -1.0, -1.0], true);
        let theme = Theme::default();
        for (cursor, want_dark) in [((0, 0), true), ((0, 1), false)] {
            let mut buf = Buffer::empty(Rect::new(0, 0, 2, 1));
            HeatMap {
                data: &d,
                theme: &theme,
                zoom: 1,
                origin: (0, 0),
                cursor: Some(cursor),
                marks: None,
            }
            .render(buf.area, &mut buf);
            let c = &buf[(0, 0)];
            let shown = if cursor.1 == 0 { c.fg } else { c.bg };
            let under = if cursor.1 == 0 {
                theme.div(0.0)
            } else {
                theme.div(-1.0)
            };
            assert!(
                (luma(shown) - luma(under)).abs() > 0.4,
                "{shown:?} on {under:?}"
            );
            assert_eq!(luma(shown) < 0.5, want_dark);
        }
    }

    #[test]
    fn marked_cells_get_a_dot() {
        let d = FieldData::new(2, vec![0.0, 1.0, 2.0, 3.0], false);
        let theme = Theme::default();
        let marks = [false, true, false, false];
        let mut buf = Buffer::empty(Rect::new(0, 0, 2, 1));
        HeatMap {
            data: &d,
            theme: &theme,
            zoom: 1,
            origin: (0, 0),
            cursor: None,
            marks: Some(&marks),
        }
        .render(buf.area, &mut buf);
        assert_eq!(buf[(0, 0)].symbol(), "▀");
        assert_eq!(buf[(1, 0)].symbol(), "˙");
    }

    #[test]
    fn fit_and_shrink() {
        assert_eq!(fit_zoom(32, 70, 40, false), 2);
        assert_eq!(fit_zoom(128, 40, 20, false), -4);
        assert_eq!(extent(5, -2, false), (3, 2));
    }
}
