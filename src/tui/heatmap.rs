//! The lattice map: half blocks (`▀`, foreground = upper row, background = lower row), so one
//! terminal cell shows two lattice rows and cells look square. Zoom magnifies; a negative zoom
//! averages blocks of cells. In monochrome mode the map keeps that geometry: five shades where a
//! terminal cell is one lattice cell, quadrant blocks (three levels a row) where it holds two;
//! the levels go by rank, each holding about the same share of the cells.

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

/// The 16 quadrant blocks, indexed by their filled quadrants (upper left 1, upper right 2,
/// lower left 4, lower right 8).
const QUADRANTS: [char; 16] = [
    ' ', '▘', '▝', '▀', '▖', '▌', '▞', '▛', '▗', '▚', '▐', '▜', '▄', '▙', '▟', '█',
];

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

    /// The monochrome level (0 to `levels` − 1) of cell `c`'s value: by its rank among the
    /// lattice's values (`sorted`), so each level holds about the same share of the cells and a
    /// few shades still tell structure riding on an offset (Δσ of a slip: the Eshelby
    /// quadrupole on the uniform reload of the drive). Ties take their middle rank, so a value
    /// most cells share sits in the middle level.
    fn mono_level(&self, c: (usize, usize), sorted: &[f64], levels: usize) -> usize {
        let v = self.value(c);
        let below = sorted.partition_point(|&x| x < v);
        let upto = sorted.partition_point(|&x| x <= v);
        let u = (below + upto) as f64 / (2 * sorted.len().max(1)) as f64;
        ((u * levels as f64) as usize).min(levels - 1)
    }

    /// The monochrome glyph of a terminal cell holding lattice cells `t` (upper half) and `b`
    /// (lower half): the cursor `@`, a slipped cell `*`, one of five shades from zoom 2 on,
    /// else (zoom 1 and the shrunk zooms) quadrant blocks, each half in three levels (none, one
    /// quadrant, both), so every lattice row keeps its own half line and the map its full
    /// resolution.
    fn mono_glyph(&self, t: (usize, usize), b: Option<(usize, usize)>, sorted: &[f64]) -> char {
        if self.in_cursor(t) || b.is_some_and(|b| self.in_cursor(b)) {
            return '@';
        }
        if self.marked(t) || b.is_some_and(|b| self.marked(b)) {
            return '*';
        }
        // From zoom 2 a terminal cell is (at odd zooms, half of it is) one lattice cell: its
        // shade, the upper half's where a cell boundary crosses it.
        if self.zoom >= 2 {
            return SHADES[self.mono_level(t, sorted, SHADES.len())];
        }
        // Quadrant bits: upper left 1, upper right 2, lower left 4, lower right 8.
        let upper = [0, 1, 3][self.mono_level(t, sorted, 3)];
        let lower = b.map_or(0, |b| [0, 8, 12][self.mono_level(b, sorted, 3)]);
        QUADRANTS[upper | lower]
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
        // The monochrome levels go by rank: the finite values, sorted once a frame.
        let sorted: Vec<f64> = if mono {
            let mut v: Vec<f64> = self
                .data
                .values
                .iter()
                .copied()
                .filter(|v| v.is_finite())
                .collect();
            v.sort_by(f64::total_cmp);
            v
        } else {
            Vec::new()
        };
        for ty in 0..area.height {
            for tx in 0..area.width {
                let pos = Position::new(area.x + tx, area.y + ty);
                let top = self.cell(tx as usize, 2 * ty as usize);
                let bot = self.cell(tx as usize, 2 * ty as usize + 1);
                if mono {
                    if let Some(t) = top {
                        buf[pos].set_char(self.mono_glyph(t, bot, &sorted));
                    }
                    continue;
                }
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

/// Half-block rows needed for the lattice at a zoom, in every colour mode: (columns, terminal
/// rows).
pub(super) fn extent(n: usize, zoom: i32) -> (usize, usize) {
    let cells = if zoom >= 1 {
        n * zoom as usize
    } else {
        n.div_ceil((-zoom).max(1) as usize)
    };
    (cells, cells.div_ceil(2))
}

/// The largest zoom at which the lattice fits `w × h` terminal cells (negative: shrink).
pub(super) fn fit_zoom(n: usize, w: usize, h: usize) -> i32 {
    for z in (1..=8).rev() {
        let (cw, ch) = extent(n, z);
        if cw <= w && ch <= h {
            return z;
        }
    }
    for f in 2..=64 {
        let (cw, ch) = extent(n, -f);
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
        assert_eq!(fit_zoom(32, 70, 40), 2);
        assert_eq!(fit_zoom(128, 40, 20), -4);
        assert_eq!(extent(5, -2), (3, 2));
    }

    fn mono_render(d: &FieldData, zoom: i32, w: u16, h: u16) -> Vec<String> {
        let theme = Theme {
            mode: ColorMode::Mono,
            ..Theme::default()
        };
        let mut buf = Buffer::empty(Rect::new(0, 0, w, h));
        HeatMap {
            data: d,
            theme: &theme,
            zoom,
            origin: (0, 0),
            cursor: None,
            marks: None,
        }
        .render(buf.area, &mut buf);
        (0..h)
            .map(|y| (0..w).map(|x| buf[(x, y)].symbol().to_string()).collect())
            .collect()
    }

    #[test]
    fn mono_keeps_every_lattice_row_at_zoom_one() {
        // Rows 0 and 1 of a 2×2 lattice share a terminal line: low over high, high over low.
        let d = FieldData::new(2, vec![0.0, 1.0, 1.0, 0.0], false);
        assert_eq!(mono_render(&d, 1, 2, 1), ["▄▀"]);
        // The middle of the scale fills one quadrant of its half: a checker for two of them.
        let d = FieldData::new(2, vec![0.0, 0.5, 1.0, 0.5], false);
        assert_eq!(mono_render(&d, 1, 2, 1), ["▄▚"]);
        // At zoom 2 a terminal cell is one lattice cell: five shades, by rank.
        let d = FieldData::new(2, vec![0.0, 0.25, 0.5, 1.0], false);
        assert_eq!(mono_render(&d, 2, 4, 2), ["  ░░", "▓▓██"]);
        // At zoom 3 a line crossing a cell boundary takes its upper cell's shade.
        assert_eq!(mono_render(&d, 3, 6, 3), ["   ░░░", "   ░░░", "▓▓▓███"]);
    }

    #[test]
    fn mono_shows_a_weak_quadrupole_on_an_offset() {
        // The drive reloaded every cell by 0.5, a slip took 2.5 off one cell, and the kernel
        // moved its neighbours by ±0.1: on a linear ramp all but the slipped cell would share
        // one shade; by rank the lobes stand apart.
        let mut v = vec![0.5; 16];
        v[5] = -2.0;
        v[6] = 0.6;
        v[9] = 0.6;
        v[4] = 0.4;
        v[1] = 0.4;
        let d = FieldData::new(4, v, true);
        let rows = mono_render(&d, 2, 8, 4);
        assert_eq!(rows[0], "▒▒  ▒▒▒▒", "{rows:?}");
        assert_eq!(rows[1], "    ██▒▒", "{rows:?}");
        assert_eq!(rows[2], "▒▒██▒▒▒▒", "{rows:?}");
        // A field most cells share at one value keeps that value in the middle.
        let d = FieldData::new(2, vec![0.0; 4], true);
        assert_eq!(mono_render(&d, 2, 4, 2), ["▒▒▒▒", "▒▒▒▒"]);
    }
}
