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
pub struct FieldData {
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
    pub fn new(n: usize, values: Vec<f64>, signed: bool) -> FieldData {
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
    pub fn at(&self, x: usize, y: usize) -> f64 {
        self.values[y * self.n + x]
    }

    /// Position of v on the scale: [−1, 1] for signed, [0, 1] otherwise.
    pub fn unit(&self, v: f64) -> f64 {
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
pub struct HeatMap<'a> {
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
                    let cell = &mut buf[pos];
                    cell.set_char(if self.in_cursor(c) { '@' } else { SHADES[k] });
                    continue;
                }
                let top = self.cell(tx as usize, 2 * ty as usize);
                let bot = self.cell(tx as usize, 2 * ty as usize + 1);
                let Some(t) = top else { continue };
                let cell = &mut buf[pos];
                cell.set_char('▀').set_fg(self.color(self.value(t)));
                cell.set_bg(match bot {
                    Some(b) => self.color(self.value(b)),
                    None => Color::Reset,
                });
                if self.in_cursor(t) || bot.is_some_and(|b| self.in_cursor(b)) {
                    // The cursor: a contrasting glyph on the cell's colours.
                    let glyph = if self.in_cursor(t) { '▔' } else { '▁' };
                    cell.set_char(glyph).set_fg(Color::White);
                    cell.modifier.insert(Modifier::BOLD);
                }
            }
        }
    }
}

/// Half-block rows needed for the lattice at a zoom: (columns, terminal rows).
pub fn extent(n: usize, zoom: i32, mono: bool) -> (usize, usize) {
    let cells = if zoom >= 1 {
        n * zoom as usize
    } else {
        n.div_ceil((-zoom).max(1) as usize)
    };
    (cells, if mono { cells } else { cells.div_ceil(2) })
}

/// The largest zoom at which the lattice fits `w × h` terminal cells (negative: shrink).
pub fn fit_zoom(n: usize, w: usize, h: usize, mono: bool) -> i32 {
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
        }
        .render(buf.area, &mut buf);
        let c0 = &buf[(0, 0)];
        assert_eq!(c0.symbol(), "▀");
        assert_eq!(c0.fg, theme.seq(0.0));
        assert_eq!(c0.bg, theme.seq(1.0));
        assert_eq!(buf[(1, 0)].fg, theme.seq(1.0));
    }

    #[test]
    fn fit_and_shrink() {
        assert_eq!(fit_zoom(32, 70, 40, false), 2);
        assert_eq!(fit_zoom(128, 40, 20, false), -4);
        assert_eq!(extent(5, -2, false), (3, 2));
    }
}
