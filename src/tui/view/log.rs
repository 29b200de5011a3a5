//! The avalanche log, newest first.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Rect};
use ratatui::style::Stylize;
use ratatui::widgets::{Cell, Row, Table, Widget};

use super::panel;
use crate::tui::app::App;

pub(super) fn draw(app: &App, area: Rect, buf: &mut Buffer) {
    let av = app.session().avalanches();
    // The session keeps the most recent avalanches only; number them among all.
    let all = app.session().avalanche_count();
    let first = all - av.len() as u64 + 1;
    let rows_fit = area.height.saturating_sub(3) as usize;
    // For clicks: the rows sit under the border and the header, the newest first.
    app.targets().set_log_rows(Rect {
        x: area.x + 1,
        y: area.y + 2,
        width: area.width.saturating_sub(2),
        height: rows_fit.min(av.len()) as u16,
    });
    let rows: Vec<Row> = av
        .iter()
        .enumerate()
        .rev()
        .take(rows_fit)
        .map(|(k, a)| {
            let n = app.session().lattice().size();
            Row::new(vec![
                Cell::from(format!("{}", first + k as u64)),
                Cell::from(format!("{}", a.cycle)),
                Cell::from(format!("{:+.5}", a.strain)),
                Cell::from(format!("{}", a.size)),
                Cell::from(format!("({}, {})", a.trigger % n, a.trigger / n)),
                Cell::from(format!("{:+.5}", a.stress_after - a.stress_before)),
            ])
        })
        .collect();
    Table::new(
        rows,
        [
            Constraint::Length(7),
            Constraint::Length(6),
            Constraint::Length(10),
            Constraint::Length(6),
            Constraint::Length(10),
            Constraint::Length(10),
        ],
    )
    .header(Row::new(vec!["#", "cycle", "ε", "size", "trigger", "ΔΣ"]).bold())
    .block(panel(app, format!(" avalanches ({all}) "), false))
    .render(area, buf);
}
