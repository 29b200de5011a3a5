//! The status bar: mode, strain, stress, cycle, slips, training state and protocol.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

use crate::scenario::CycleState;
use crate::tui::app::App;
use crate::tui::theme::ColorMode;

pub(super) fn draw(app: &App, area: Rect, buf: &mut Buffer) {
    let s = &app.session;
    let lat = s.lattice();
    let p = s.protocol();
    let lc = match s.cycle_state() {
        CycleState::Training(c) => format!("training ({c})"),
        CycleState::Limit {
            transient,
            period,
            class,
        } => format!(
            "LIMIT CYCLE {} period {period} (after {transient})",
            class.name()
        ),
        CycleState::NoLimit(c) => format!("no limit cycle in {c}"),
    };
    let last = s.avalanches().last().map(|a| a.size).unwrap_or(0);
    let mode = if s.busy() {
        format!(
            "RUNNING {}",
            s.current().map(|c| c.label()).unwrap_or_default()
        )
    } else if app.playing {
        "PLAYING".into()
    } else {
        "PAUSED".into()
    };
    let q = ["↗", "↘", "↙", "↖"][s.quarter() as usize % 4];
    let left = format!(
        " {mode} │ ε={:+.4} Σ={:+.4} cycle {} {q} slips {} last {} │ {lc} │ ε_T={:.3}{} R≤{:.3}/{}{} ",
        lat.strain(),
        lat.macro_stress(),
        s.cycle(),
        lat.slips(),
        last,
        p.amplitude,
        if p.phase > 0 { "+" } else { "−" },
        p.readout_max,
        p.readout_points,
        if p.readout_phase > 0 { "+" } else { "−" },
    );
    let left: String = left.chars().take(area.width as usize).collect();
    let style = match app.theme.mode {
        ColorMode::Mono => Style::default().add_modifier(Modifier::REVERSED),
        _ => Style::default()
            .fg(ratatui::style::Color::Black)
            .bg(ratatui::style::Color::Gray),
    };
    Line::from(Span::styled(left, style)).render(area, buf);
}
