//! Colours: palettes for the lattice fields, the colour mode (truecolor, a 256-colour fallback,
//! monochrome for NO_COLOR) and the chrome styles.

use ratatui::style::{Color, Modifier, Style};

/// A colour map for ordinal fields (diverging fields always use red-blue).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Palette {
    /// Perceptually uniform, the default.
    Viridis,
    /// Colour-blind safe.
    Cividis,
    /// Dark to bright.
    Magma,
    /// Grey ramp.
    Grey,
}

impl Palette {
    /// Config names.
    pub const NAMES: [&'static str; 4] = ["viridis", "cividis", "magma", "grey"];

    /// Parses a config name.
    pub fn parse(s: &str) -> Option<Palette> {
        Some(match s {
            "viridis" => Palette::Viridis,
            "cividis" => Palette::Cividis,
            "magma" => Palette::Magma,
            "grey" | "gray" => Palette::Grey,
            _ => return None,
        })
    }

    /// The next one (the `c` key).
    pub fn next(self) -> Palette {
        match self {
            Palette::Viridis => Palette::Cividis,
            Palette::Cividis => Palette::Magma,
            Palette::Magma => Palette::Grey,
            Palette::Grey => Palette::Viridis,
        }
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        Palette::NAMES[self as usize]
    }
}

/// A colour map for signed fields, centred on 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Diverging {
    /// Red (positive) to blue (negative), the default.
    RedBlue,
    /// Orange (positive) to purple (negative): colour-blind safe.
    PurpleOrange,
    /// Brown (positive) to green (negative).
    BrownGreen,
}

impl Diverging {
    /// The next one (`c` on a signed field).
    pub fn next(self) -> Diverging {
        match self {
            Diverging::RedBlue => Diverging::PurpleOrange,
            Diverging::PurpleOrange => Diverging::BrownGreen,
            Diverging::BrownGreen => Diverging::RedBlue,
        }
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Diverging::RedBlue => "red–blue",
            Diverging::PurpleOrange => "purple–orange (colour-blind safe)",
            Diverging::BrownGreen => "brown–green",
        }
    }
}

/// How colours reach the terminal.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColorMode {
    /// 24-bit RGB.
    TrueColor,
    /// The xterm 256-colour cube.
    Indexed,
    /// No colour: shades and modifiers only.
    Mono,
}

impl ColorMode {
    /// NO_COLOR → mono; COLORTERM=truecolor|24bit → truecolor; else 256 colours.
    pub fn detect() -> ColorMode {
        if std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty()) {
            ColorMode::Mono
        } else if matches!(
            std::env::var("COLORTERM").as_deref(),
            Ok("truecolor" | "24bit")
        ) {
            ColorMode::TrueColor
        } else {
            ColorMode::Indexed
        }
    }
}

/// Palette + mode: turns values into terminal colours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Theme {
    /// The ordinal colour map.
    pub palette: Palette,
    /// The colour mode.
    pub mode: ColorMode,
    /// The map of signed fields.
    pub diverging: Diverging,
}

impl Default for Theme {
    fn default() -> Self {
        Theme {
            palette: Palette::Viridis,
            mode: ColorMode::TrueColor,
            diverging: Diverging::RedBlue,
        }
    }
}

/// The shade ramp of the monochrome map, light to dense.
pub const SHADES: [char; 5] = [' ', '░', '▒', '▓', '█'];

impl Theme {
    fn emit(&self, c: colorous::Color) -> Color {
        match self.mode {
            ColorMode::TrueColor => Color::Rgb(c.r, c.g, c.b),
            ColorMode::Indexed => rgb_to_indexed(c.r, c.g, c.b),
            ColorMode::Mono => Color::Reset,
        }
    }

    /// Sequential colour for t in [0, 1].
    pub fn seq(&self, t: f64) -> Color {
        let t = if t.is_finite() {
            t.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let g = match self.palette {
            Palette::Viridis => colorous::VIRIDIS,
            Palette::Cividis => colorous::CIVIDIS,
            Palette::Magma => colorous::MAGMA,
            Palette::Grey => colorous::GREYS,
        };
        let t = if self.palette == Palette::Grey {
            1.0 - t
        } else {
            t
        };
        self.emit(g.eval_continuous(t))
    }

    /// Diverging colour for t in [−1, 1] (0 is white-ish, positive warm).
    pub fn div(&self, t: f64) -> Color {
        let t = if t.is_finite() {
            t.clamp(-1.0, 1.0)
        } else {
            0.0
        };
        let g = match self.diverging {
            Diverging::RedBlue => colorous::RED_BLUE,
            Diverging::PurpleOrange => colorous::PURPLE_ORANGE,
            Diverging::BrownGreen => colorous::BROWN_GREEN,
        };
        // Positive values take the warm end: red and brown sit at 0 of their gradients,
        // orange at 1 of PURPLE_ORANGE.
        let u = match self.diverging {
            Diverging::RedBlue | Diverging::BrownGreen => 0.5 - 0.5 * t,
            Diverging::PurpleOrange => 0.5 + 0.5 * t,
        };
        self.emit(g.eval_continuous(u))
    }

    /// A distinct colour for series k (curves, markers).
    pub fn series(&self, k: usize) -> Color {
        if self.mode == ColorMode::Mono {
            return Color::Reset;
        }
        let c = colorous::TABLEAU10[k % 10];
        self.emit(c)
    }

    /// Series k's colour dimmed: mixed two parts in three with dark grey, so the series still
    /// has its hue but gives way to a highlighted one (mono: no colour; the plot drops its line).
    pub fn series_dim(&self, k: usize) -> Color {
        if self.mode == ColorMode::Mono {
            return Color::Reset;
        }
        let c = colorous::TABLEAU10[k % 10];
        let mix = |v: u8| ((v as u16 + 2 * 70) / 3) as u8;
        self.emit(colorous::Color {
            r: mix(c.r),
            g: mix(c.g),
            b: mix(c.b),
        })
    }

    /// Borders of the focused panel.
    pub fn focus(&self) -> Style {
        match self.mode {
            ColorMode::Mono => Style::default().add_modifier(Modifier::BOLD),
            _ => Style::default().fg(Color::Yellow),
        }
    }

    /// The caption bar.
    pub fn caption(&self) -> Style {
        match self.mode {
            ColorMode::Mono => Style::default().add_modifier(Modifier::REVERSED),
            _ => Style::default().fg(Color::Black).bg(Color::LightYellow),
        }
    }

    /// Key names in hints.
    pub fn key(&self) -> Style {
        match self.mode {
            ColorMode::Mono => Style::default().add_modifier(Modifier::BOLD),
            _ => Style::default()
                .fg(Color::Cyan)
                .add_modifier(Modifier::BOLD),
        }
    }

    /// Errors and warnings.
    pub fn warn(&self) -> Style {
        match self.mode {
            ColorMode::Mono => Style::default().add_modifier(Modifier::BOLD | Modifier::UNDERLINED),
            _ => Style::default()
                .fg(Color::LightRed)
                .add_modifier(Modifier::BOLD),
        }
    }

    /// Faded data (earlier cycles).
    pub fn faded(&self) -> Color {
        match self.mode {
            ColorMode::Mono => Color::Reset,
            _ => Color::DarkGray,
        }
    }
}

/// Nearest xterm-256 colour (6×6×6 cube or 24-step grey ramp).
pub fn rgb_to_indexed(r: u8, g: u8, b: u8) -> Color {
    const STEPS: [u8; 6] = [0, 95, 135, 175, 215, 255];
    let q = |v: u8| {
        let mut best = 0;
        for (i, s) in STEPS.iter().enumerate() {
            if (*s as i32 - v as i32).abs() < (STEPS[best] as i32 - v as i32).abs() {
                best = i;
            }
        }
        best as u8
    };
    let (qr, qg, qb) = (q(r), q(g), q(b));
    let cube = 16 + 36 * qr + 6 * qg + qb;
    let (cr, cg, cb) = (STEPS[qr as usize], STEPS[qg as usize], STEPS[qb as usize]);
    let grey_i = (((r as u16 + g as u16 + b as u16) / 3).saturating_sub(8) / 10).min(23) as u8;
    let gv = 8 + 10 * grey_i;
    let d = |a: u8, b: u8| (a as i32 - b as i32).pow(2);
    let dc = d(r, cr) + d(g, cg) + d(b, cb);
    let dg = d(r, gv) + d(g, gv) + d(b, gv);
    Color::Indexed(if dg < dc { 232 + grey_i } else { cube })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indexed_fallback() {
        assert_eq!(rgb_to_indexed(0, 0, 0), Color::Indexed(16));
        assert_eq!(rgb_to_indexed(255, 255, 255), Color::Indexed(231));
        assert_eq!(rgb_to_indexed(128, 128, 128), Color::Indexed(244));
        assert_eq!(rgb_to_indexed(255, 0, 0), Color::Indexed(196));
    }

    #[test]
    fn modes_and_ends() {
        let t = Theme::default();
        assert_eq!(t.seq(0.0), Color::Rgb(68, 1, 84));
        assert_eq!(t.seq(2.0), t.seq(1.0));
        let m = Theme {
            mode: ColorMode::Mono,
            ..t
        };
        assert_eq!(m.seq(0.3), Color::Reset);
        assert_ne!(t.div(1.0), t.div(-1.0));
        assert_eq!(
            Palette::parse("cividis").map(Palette::name),
            Some("cividis")
        );
    }
}
