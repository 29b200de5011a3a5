//! The lattice map panel: the heat map of the chosen field, its colour bar and the zoom.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Style, Stylize};
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

use super::panel;
use crate::session::Session;
use crate::tui::app::App;
use crate::tui::data::field_data;
use crate::tui::heatmap::{FieldData, HeatMap, extent, fit_zoom};
use crate::tui::theme::{ColorMode, SHADES};

/// The zoom the map takes in a panel of at most `max_w × max_h` (borders and colour bar
/// included), and the panel width it needs there.
pub(super) fn fit(app: &App, max_w: usize, max_h: usize) -> (i32, usize) {
    fit_n(app, app.session().lattice().size(), max_w, max_h)
}

/// [`fit`] for an `n × n` lattice (compare mode's glasses may differ in size).
pub(super) fn fit_n(app: &App, n: usize, max_w: usize, max_h: usize) -> (i32, usize) {
    let (w, h) = (max_w.saturating_sub(2), max_h.saturating_sub(3));
    let zoom = if app.look().zoom() == 0 {
        fit_zoom(n, w, h)
    } else {
        app.look().zoom()
    };
    let (cw, _) = extent(n, zoom);
    (zoom, (cw + 2).min(max_w))
}

/// Draws the map at `zoom`; `cell_in_title` puts the cursor cell's value in the title (when
/// there is no room for the inspector).
pub(super) fn draw(app: &App, area: Rect, zoom: i32, cell_in_title: bool, buf: &mut Buffer) {
    let data = field_data(app, app.look().field());
    let n = data.n;
    let (x, y) = app.look().cursor();
    let title = format!(" {} ({n}×{n}) ", app.look().field().title());
    let mut block = panel(app, title, true);
    if cell_in_title {
        block = block.title_bottom(format!(" ({x}, {y}) = {} ", number(data.at(x, y))));
    }
    let inner = block.inner(area);
    block.render(area, buf);
    let view = MapView {
        session: app.session(),
        data: &data,
        zoom,
        cursor: app.look().cursor(),
        drives: true,
    };
    view.draw(app, inner, buf);
}

/// One session's map inside a panel: what is drawn and where the view stands. The main map and
/// both of compare mode's maps draw through it.
pub(super) struct MapView<'a> {
    /// The session whose avalanche footprint marks the stress maps.
    pub session: &'a Session,
    /// The field's values.
    pub data: &'a FieldData,
    /// Columns a cell (≥ 1) or cells a column (≤ −1).
    pub zoom: i32,
    /// The cursor cell, kept in view when the map is larger than the panel.
    pub cursor: (usize, usize),
    /// The map the keys drive: clicks and the cursor keys go by its area.
    pub drives: bool,
}

impl MapView<'_> {
    /// Draws the map and its colour bar in `inner` (the panel without its border), panned so
    /// the cursor stays visible.
    pub(super) fn draw(&self, app: &App, inner: Rect, buf: &mut Buffer) {
        if inner.height < 2 {
            return;
        }
        let [mapr, bar] =
            Layout::vertical([Constraint::Min(1), Constraint::Length(1)]).areas(inner);
        let (n, zoom, cursor) = (self.data.n, self.zoom, self.cursor);
        let (cw, ch) = extent(n, zoom);
        let per_col = if zoom >= 1 {
            1.0 / zoom as f64
        } else {
            (-zoom) as f64
        };
        // Two lattice rows a line, in every colour mode.
        let vis_x = ((mapr.width as f64) * per_col).floor() as usize;
        let vis_y = ((mapr.height as f64) * per_col * 2.0).floor() as usize;
        let pan = |c: usize, vis: usize| {
            if vis >= n || vis == 0 {
                0
            } else {
                c.saturating_sub(vis / 2).min(n - vis)
            }
        };
        let origin = if cw as u16 > mapr.width || ch as u16 > mapr.height {
            (pan(cursor.0, vis_x), pan(cursor.1, vis_y))
        } else {
            (0, 0)
        };
        let origin = if zoom <= -2 {
            let f = (-zoom) as usize;
            (origin.0 / f * f, origin.1 / f * f)
        } else {
            origin
        };
        let w = (cw as u16).min(mapr.width);
        let h = (ch as u16).min(mapr.height);
        let mr = Rect::new(mapr.x, mapr.y, w, h);
        // The last avalanche's cells, marked on the stress maps: the slips behind the
        // redistribution.
        let marks: Option<Vec<bool>> = app
            .look()
            .field()
            .marks_avalanche()
            .then(|| self.session.footprint().iter().map(|&c| c > 0).collect());
        if self.drives {
            app.look().set_map_area((mr, zoom, origin.0, origin.1));
        }
        HeatMap {
            data: self.data,
            theme: app.theme(),
            zoom,
            origin,
            cursor: Some(cursor),
            marks: marks.as_deref(),
        }
        .render(mr, buf);
        colorbar(app, self.data, zoom, bar, buf);
    }
}

/// A value as it is: integers without decimals, others with four significant decimals.
pub(super) fn number(v: f64) -> String {
    let v = v + 0.0;
    if v.fract() == 0.0 && v.abs() < 1e6 {
        format!("{v:.0}")
    } else {
        format!("{v:+.4}")
    }
}

/// The colour bar under a map: low end, the colours, high end, the zoom.
pub(super) fn colorbar(app: &App, d: &FieldData, zoom: i32, area: Rect, buf: &mut Buffer) {
    let fmt = |v: f64| {
        let v = v + 0.0;
        if v.fract() == 0.0 && v.abs() < 1e6 {
            format!("{v:.0}")
        } else {
            format!("{v:.3}")
        }
    };
    let lo = fmt(d.lo);
    let hi = fmt(d.hi);
    let mut zoom_s = match zoom {
        z if z >= 1 => format!(" ×{z}"),
        z => format!(" 1/{}", -z),
    };
    // The monochrome levels go by rank (tui/heatmap.rs): the bar shows them evenly.
    let mono = app.theme().mode == ColorMode::Mono;
    if mono {
        zoom_s.push_str(" ranked");
    }
    let room = (area.width as usize).saturating_sub(lo.len() + hi.len() + zoom_s.len() + 2);
    let mut spans = vec![Span::raw(format!("{lo} "))];
    for k in 0..room {
        let t = if room > 1 {
            k as f64 / (room - 1) as f64
        } else {
            0.0
        };
        let (c, ch) = match app.theme().mode {
            ColorMode::Mono => {
                let i = ((t * 5.0) as usize).min(4);
                (ratatui::style::Color::Reset, SHADES[i])
            }
            _ => (
                if d.signed {
                    app.theme().div(2.0 * t - 1.0)
                } else {
                    app.theme().seq(t)
                },
                '█',
            ),
        };
        spans.push(Span::styled(ch.to_string(), Style::default().fg(c)));
    }
    spans.push(Span::raw(format!(" {hi}")));
    spans.push(Span::raw(zoom_s).dim());
    Line::from(spans).render(area, buf);
}
