//! Compare mode's screen: the two glasses' maps side by side (A left, B right, each titled with
//! its ε_T and cycle, the one the keys drive marked), their stress–strain loops overlaid in one
//! plot and their last read-outs' distances overlaid in another. The glasses differ by colour
//! and by marker (A ● ◆, B ■ ◇), so a NO_COLOR terminal tells them apart.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::widgets::Widget;

use super::plot::{Series, vline};
use super::{distances, fitting, inspector, loop_plot, map, panel};
use crate::tui::app::{App, Glass, GlassView, View, readout_tag};
use crate::tui::data::{decimate, field_data_of};

/// Markers of a glass: (loop and d_st, d_m, now / Preisach).
fn marks(g: Glass) -> (char, char, char) {
    match g {
        Glass::A => ('●', '○', '◆'),
        Glass::B => ('■', '□', '◇'),
    }
}

/// Colour index of a glass's series.
fn tint(g: Glass) -> usize {
    match g {
        Glass::A => 0,
        Glass::B => 1,
    }
}

/// The compare layout: both maps (and the inspector of the driven glass when there is room)
/// on the left, the overlaid loop and the lower panel on the right.
pub(super) fn panels(app: &App, gs: &[GlassView; 2], main: Rect, buf: &mut Buffer) {
    // Two plots at every size: `v` picks the lower one.
    app.look().set_one_plot(false);
    let insp_h = if main.height >= 30 { 8 } else { 0 };
    let half = (main.width as usize * 31 / 100).max(20);
    let h = main.height.saturating_sub(insp_h) as usize;
    // Each glass at the zoom that fits it (a saved B may have another size).
    let zoom_of = |g: &GlassView| map::fit_n(app, g.session.lattice().size(), half, h);
    let ((za, wa), (zb, wb)) = (zoom_of(&gs[0]), zoom_of(&gs[1]));
    let left_w = (2 * wa.max(wb) as u16).max(40).min(main.width * 62 / 100);
    let [left, right] =
        Layout::horizontal([Constraint::Length(left_w), Constraint::Min(20)]).areas(main);
    let [maps, insp] =
        Layout::vertical([Constraint::Min(5), Constraint::Length(insp_h)]).areas(left);
    let [ma, mb] =
        Layout::horizontal([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(maps);
    glass_map(app, &gs[0], ma, za, buf);
    glass_map(app, &gs[1], mb, zb, buf);
    if insp_h > 0 {
        inspector::draw(app, insp, buf);
    }
    let [top, lower] =
        Layout::vertical([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(right);
    loops(app, gs, top, buf);
    match app.look().view() {
        View::Distances => distances_both(app, gs, lower, buf),
        v => app.lower(v, lower, buf),
    }
}

/// One glass's map: the chosen field, its ε_T and cycle in the title, "keys" under the one the
/// keys drive (with the highlighted border).
fn glass_map(app: &App, g: &GlassView, area: Rect, zoom: i32, buf: &mut Buffer) {
    let field = app.look().field();
    let data = field_data_of(app, g.session, g.stress_mark, field);
    let n = data.n;
    let (l, amp, cyc) = (
        g.glass.label(),
        g.session.protocol().amplitude,
        g.session.cycle(),
    );
    let w = area.width as usize;
    let title = fitting(
        &[
            format!(" {l} · ε_T {amp:.4} · {} ", field.title()),
            format!(" {l} · ε_T {amp:.4} "),
            format!(" {l} {amp:.3} "),
        ],
        w,
    );
    let keys = if g.focused { " · keys" } else { "" };
    let bottom = fitting(
        &[
            format!(" cycle {cyc}{keys} "),
            format!(" c{cyc}{keys} "),
            format!(" c{cyc} "),
        ],
        w,
    );
    let block = panel(app, title, g.focused).title_bottom(bottom);
    let inner = block.inner(area);
    block.render(area, buf);
    let cursor = app.look().cursor();
    map::MapView {
        session: g.session,
        data: &data,
        zoom,
        cursor: (cursor.0.min(n - 1), cursor.1.min(n - 1)),
        drives: g.focused,
    }
    .draw(app, inner, buf);
}

/// The stress–strain loops of both glasses: each one's current and previous cycle, and where
/// each is now.
fn loops(app: &App, gs: &[GlassView; 2], area: Rect, buf: &mut Buffer) {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, -0.01f64, 0.01f64);
    let mut series = Vec::new();
    let mut nows = Vec::new();
    for g in gs {
        let s = g.session;
        let cyc = s.cycle();
        // The current cycle and the one before it.
        let pts = decimate(
            s.curve()
                .iter()
                .filter(|p| p.cycle + 1 >= cyc)
                .map(|p| (p.strain, p.stress)),
            3000,
        );
        let lat = s.lattice();
        let here = (lat.strain(), lat.macro_stress());
        let a = s.protocol().amplitude;
        for &(x, y) in pts.iter().chain(std::iter::once(&here)) {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        x0 = x0.min(-a);
        x1 = x1.max(a);
        let (m, _, now) = marks(g.glass);
        let c = app.theme().series(tint(g.glass));
        let every = (pts.len() / 12).max(1);
        let l = g.glass.label();
        series.push(Series::line(l, pts, c).marked(m, every));
        nows.push(Series::points(format!("{l} now"), vec![here], c, now));
    }
    series.extend(nows);
    loop_plot::plot(
        app,
        " stress–strain loops of A and B ",
        (x0, x1, y0, y1),
        series,
        area,
        buf,
    );
}

/// The last read-out of each glass: d_st and d_m against ε_R (and the Preisach prediction when
/// it is on), with each glass's ε_T.
fn distances_both(app: &App, gs: &[GlassView; 2], area: Rect, buf: &mut Buffer) {
    // A narrow panel keeps its one-line legend whole: the four distance curves only (the ε_T
    // marks are in the maps' titles; the Preisach prediction needs the room).
    let wide = area.width >= 90;
    let mut series = Vec::new();
    let mut bounds = (0.0f64, 0.05f64);
    let mut refs = Vec::new();
    for g in gs {
        let s = g.session;
        bounds.0 = bounds.0.max(s.protocol().readout_max);
        let Some(r) = s.readouts().last() else {
            continue;
        };
        let l = g.glass.label();
        let (ms, mm, _) = marks(g.glass);
        let c = app.theme().series(tint(g.glass));
        refs.push(format!("{l} #{} {}", s.readouts().len(), readout_tag(r)));
        let (dst, dm) = distances::curves(r, &mut bounds);
        series.push(Series::line(format!("{l} d_st"), dst, c).marked(ms, 1));
        series.push(Series::line(format!("{l} d_m"), dm, c).marked(mm, 1));
        if app.look().preisach() && wide {
            distances::preisach_bounds(r, &mut bounds);
            series.push(Series::points(
                format!("{l} Preisach"),
                r.preisach.clone(),
                c,
                if g.glass == Glass::A { '×' } else { '+' },
            ));
        }
    }
    let (a, b) = (
        gs[0].session.protocol().amplitude,
        gs[1].session.protocol().amplitude,
    );
    let name = |s: &str| if wide { s.to_string() } else { String::new() };
    if a == b {
        series.push(vline(name("ε_T"), a, 0.0, bounds.1, app.theme().faded()));
    } else {
        series.push(vline(name("ε_T A"), a, 0.0, bounds.1, app.theme().faded()));
        series.push(vline(name("ε_T B"), b, 0.0, bounds.1, app.theme().faded()));
    }
    let title = if refs.is_empty() {
        " distances d_st, d_m vs ε_R of A and B ".to_string()
    } else {
        format!(" d_st, d_m vs ε_R: {} ", refs.join(", "))
    };
    let note = refs.is_empty().then(|| {
        format!(
            "no read-out yet: {} runs one on the driven glass ({} lockstep: both)",
            app.keymap().key_of("readout"),
            app.keymap().key_of("lockstep")
        )
    });
    distances::plot(app, title, series, bounds, note, area, buf);
}
