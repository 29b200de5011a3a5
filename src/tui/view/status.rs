//! The status bar: mode and play speed, strain, stress, cycle, slips, training state and
//! protocol. It fits any width from 80 columns up: the least important fields go first.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

use super::watch;
use crate::scenario::Watch;
use crate::tui::app::{App, cycle_state_short};
use crate::tui::theme::ColorMode;

/// The fields, in display order, with a rank (0: always shown; higher: dropped first).
pub fn fields(app: &App) -> Vec<(u8, String)> {
    let s = app.session();
    let lat = s.lattice();
    let p = s.protocol();
    // Play by cycles shows its rate (and what it achieves) while its commands run.
    let by_cycles = app.play().strain_rate().is_some() && !app.on_tour();
    let pace = if by_cycles {
        app.play().label_at(p.amplitude)
    } else {
        app.speed_label()
    };
    let mode = if app.jobs().rebuild().is_some_and(|r| r.preparing()) {
        "PREPARING".to_string()
    } else if app.jobs().rebuild().is_some() || app.jobs().rewinding().is_some() {
        "REWINDING".to_string()
    } else if by_cycles && app.play().playing() {
        format!("PLAYING {pace}")
    } else if s.busy() {
        format!(
            "RUNNING {}",
            s.current().map(|c| c.label()).unwrap_or_default()
        )
    } else if let Some((_, (done, all))) = app.compare().loading() {
        format!("BUILDING B {done}/{all}")
    } else if let Some(o) = app.compare().parked().filter(|o| o.busy()) {
        let g = app.compare().focus().map_or("", |g| g.other().label());
        format!(
            "RUNNING {g}: {}",
            o.current().map(|c| c.label()).unwrap_or_default()
        )
    } else if app.play().playing() {
        format!("PLAYING {pace}")
    } else {
        format!("PAUSED · play {pace}")
    };
    let q = ["↗", "↘", "↙", "↖"][s.quarter() as usize % 4];
    let sign = |v: i8| if v > 0 { "+" } else { "−" };
    let last = s.avalanches().last().map(|a| a.size).unwrap_or(0);
    // What the caption on screen talks about is never dropped.
    let watched = watch::watched(app);
    let rank = |r: u8, w: Watch| if watched.contains(&w) { 0 } else { r };
    let mut v = vec![(0, mode)];
    // Compare mode: which glass the keys drive, and lockstep.
    v.extend(app.compare().status_field().map(|f| (0, f)));
    v.extend([
        (0, format!("ε {}", watch::signed(lat.strain(), 4))),
        (
            rank(1, Watch::Stress),
            format!("Σ {}", watch::signed(lat.macro_stress(), 4)),
        ),
        (0, format!("cycle {} {q}", s.cycle())),
        (rank(3, Watch::Slips), format!("slips {}", lat.slips())),
        (rank(4, Watch::Avalanche), format!("last avalanche {last}")),
        (
            rank(2, Watch::LimitCycle),
            cycle_state_short(s.cycle_state()),
        ),
        (
            rank(1, Watch::Amplitude),
            format!("ε_T {:.4}{}", p.amplitude, sign(p.phase)),
        ),
        (
            5,
            format!(
                "ε_R ≤ {:.3} ×{}{}",
                p.readout_max,
                p.readout_points,
                sign(p.readout_phase)
            ),
        ),
        (6, format!("budget {}", p.max_cycles)),
    ]);
    v
}

/// The fields that fit in `width` columns, joined.
pub fn fit(fields: &[(u8, String)], width: usize) -> String {
    let join = |keep: u8| {
        let parts: Vec<&str> = fields
            .iter()
            .filter(|f| f.0 <= keep)
            .map(|f| f.1.as_str())
            .collect();
        format!(" {} ", parts.join(" │ "))
    };
    let top = fields.iter().map(|f| f.0).max().unwrap_or(0);
    for keep in (0..=top).rev() {
        let s = join(keep);
        if s.chars().count() <= width {
            return s;
        }
    }
    // The fields that must stay do not fit: their short forms (the mode without the play
    // speed, "limit" for "limit cycle:"), cut only if even those are too long.
    let parts: Vec<String> = fields
        .iter()
        .filter(|f| f.0 == 0)
        .map(|f| compact(&f.1))
        .collect();
    format!(" {} ", parts.join(" │ "))
        .chars()
        .take(width)
        .collect()
}

/// A field's short form, for a status bar too narrow for the fields that must stay.
fn compact(field: &str) -> String {
    let mode = field.split(" · ").next().unwrap_or(field);
    mode.replacen("limit cycle: ", "limit ", 1)
}

pub(super) fn draw(app: &App, area: Rect, buf: &mut Buffer) {
    let text = fit(&fields(app), area.width as usize);
    let style = match app.theme().mode {
        ColorMode::Mono => Style::default().add_modifier(Modifier::REVERSED),
        _ => Style::default().fg(Color::Black).bg(Color::Gray),
    };
    buf.set_style(area, style);
    Line::from(Span::styled(text, style)).render(area, buf);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fields_that_must_stay_shorten_before_they_are_cut() {
        let f = |r: u8, s: &str| (r, s.to_string());
        let fields = [
            f(0, "PAUSED · play 10/s"),
            f(0, "ε +0.0000"),
            f(0, "cycle 2 ↗"),
            f(0, "slips 8"),
            f(0, "limit cycle: elastic, period 1, after 1"),
            f(1, "ε_T 0.0240+"),
        ];
        let s = fit(&fields, 80);
        assert_eq!(
            s,
            " PAUSED │ ε +0.0000 │ cycle 2 ↗ │ slips 8 │ limit elastic, period 1, after 1 "
        );
        let wide = fit(&fields, 120);
        assert!(
            wide.contains("PAUSED · play 10/s") && wide.contains("ε_T"),
            "{wide}"
        );
    }
}
