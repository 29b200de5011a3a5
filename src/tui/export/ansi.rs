//! A terminal buffer as text with ANSI colour codes (SGR), for `cat screen.ans` or a slide tool
//! that reads ANSI art.

use std::fmt::Write as _;

use ratatui::buffer::Buffer;
use ratatui::style::{Color, Modifier};

fn colour(c: Color, fg: bool) -> Option<String> {
    let base = if fg { 30 } else { 40 };
    Some(match c {
        Color::Reset => return None,
        Color::Black => format!("{}", base),
        Color::Red => format!("{}", base + 1),
        Color::Green => format!("{}", base + 2),
        Color::Yellow => format!("{}", base + 3),
        Color::Blue => format!("{}", base + 4),
        Color::Magenta => format!("{}", base + 5),
        Color::Cyan => format!("{}", base + 6),
        Color::Gray => format!("{}", base + 7),
        Color::DarkGray => format!("{}", base + 60),
        Color::LightRed => format!("{}", base + 61),
        Color::LightGreen => format!("{}", base + 62),
        Color::LightYellow => format!("{}", base + 63),
        Color::LightBlue => format!("{}", base + 64),
        Color::LightMagenta => format!("{}", base + 65),
        Color::LightCyan => format!("{}", base + 66),
        Color::White => format!("{}", base + 67),
        Color::Indexed(i) => format!("{};5;{i}", base + 8),
        Color::Rgb(r, g, b) => format!("{};2;{r};{g};{b}", base + 8),
    })
}

/// The buffer, one line per row, each cell's colours and weight as SGR codes; every line ends
/// with a reset.
pub(crate) fn ansi_text(b: &Buffer) -> String {
    let mut out = String::new();
    for y in 0..b.area.height {
        let mut last: Option<(Color, Color, Modifier)> = None;
        for x in 0..b.area.width {
            let c = &b[(b.area.x + x, b.area.y + y)];
            let style = (c.fg, c.bg, c.modifier);
            if last != Some(style) {
                let mut codes = vec!["0".to_string()];
                if c.modifier.contains(Modifier::BOLD) {
                    codes.push("1".into());
                }
                if c.modifier.contains(Modifier::DIM) {
                    codes.push("2".into());
                }
                if c.modifier.contains(Modifier::UNDERLINED) {
                    codes.push("4".into());
                }
                if c.modifier.contains(Modifier::REVERSED) {
                    codes.push("7".into());
                }
                codes.extend(colour(c.fg, true));
                codes.extend(colour(c.bg, false));
                let _ = write!(out, "\x1b[{}m", codes.join(";"));
                last = Some(style);
            }
            out.push_str(c.symbol());
        }
        out.push_str("\x1b[0m\n");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use ratatui::layout::Rect;
    use ratatui::style::Style;

    #[test]
    fn colours_become_sgr_codes() {
        let mut b = Buffer::empty(Rect::new(0, 0, 3, 1));
        b.set_string(0, 0, "ab", Style::default().fg(Color::Rgb(1, 2, 3)));
        b.set_string(2, 0, "c", Style::default().bg(Color::Indexed(200)).bold());
        let s = ansi_text(&b);
        assert_eq!(s, "\x1b[0;38;2;1;2;3mab\x1b[0;1;48;5;200mc\x1b[0m\n");
    }
}
