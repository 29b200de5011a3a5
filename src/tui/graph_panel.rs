//! The transition-graph panel and the what-if preview (issue 5).
//!
//! The panel shows the graph around the current state: its stability interval, the U and D
//! transitions (trigger cell, avalanche size, whether the reverse transition comes straight back),
//! the strongly connected component, and the limit cycle that training at the session's ε_T would
//! follow from here. The what-if preview shows the avalanche that triggering the cursor cell would
//! set off, without changing the state; the "what if" map field paints it. Both are computed on
//! replicas by `graph::local` and `graph::preview`, and cached until the state, ε_T or the cursor
//! change (the neighbourhood is refreshed only while nothing is running).

use std::cell::RefCell;

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Stylize;
use ratatui::text::Line;
use ratatui::widgets::{Block, Paragraph, Widget, Wrap};

use super::app::App;
use crate::graph::{Neighbourhood, Preview, Step, What, neighbourhood, preview};

/// States explored around the current one, breadth first.
pub const NEIGHBOURHOOD_NODES: usize = 3000;
/// States the walk of the training cycle may visit first.
pub const WALK_NODES: usize = 30_000;

/// What the panel has computed, and for which state.
#[derive(Debug, Default)]
pub struct GraphPanelCache {
    nb_key: Option<(u64, i64, u64)>,
    nb: Option<Result<Neighbourhood, String>>,
    wi_key: Option<(u64, i64, usize)>,
    wi: Option<Result<Preview, String>>,
}

/// The cache as the explorer holds it (rendering takes `&App`).
pub type PanelCell = RefCell<GraphPanelCache>;

fn cursor_cell(app: &App) -> usize {
    let n = app.session.lattice().size();
    let (x, y) = app.cursor;
    y * n + x
}

/// The preview of triggering the cursor cell (in its weaker direction), cached.
pub fn what_if(app: &App) -> Result<Preview, String> {
    let lat = app.session.lattice();
    let cell = cursor_cell(app);
    let key = (lat.hash(), lat.strain_fixed(), cell);
    let mut c = app.graph_panel.borrow_mut();
    if c.wi_key != Some(key) || c.wi.is_none() {
        c.wi = Some(preview(lat, What::Trigger { cell, dir: 0 }).map_err(|e| e.to_string()));
        c.wi_key = Some(key);
    }
    c.wi.clone().expect("just computed")
}

/// Slips per cell in the what-if preview (zeros if it failed): the "what if" map field.
pub fn what_if_field(app: &App) -> Vec<f64> {
    let mut v = vec![0.0; app.session.lattice().cells()];
    if let Ok(p) = what_if(app) {
        for s in &p.slips {
            v[s.cell] += 1.0;
        }
    }
    v
}

fn neighbourhood_cached(app: &App) -> (Option<Result<Neighbourhood, String>>, bool) {
    let lat = app.session.lattice();
    let amp = app.session.protocol().amplitude;
    let key = (lat.hash(), lat.strain_fixed(), amp.to_bits());
    let mut c = app.graph_panel.borrow_mut();
    let fresh = c.nb_key == Some(key);
    if !fresh && !app.session.busy() && !app.playing {
        let r = if app.session.mid_avalanche() || !lat.is_stable() {
            Err("mid-avalanche: finish it to see the graph".to_string())
        } else {
            neighbourhood(lat, Some(amp), NEIGHBOURHOOD_NODES, WALK_NODES)
                .map_err(|e| e.to_string())
        };
        c.nb = Some(r);
        c.nb_key = Some(key);
        return (c.nb.clone(), true);
    }
    (c.nb.clone(), fresh)
}

fn xy(cell: usize, n: usize) -> String {
    format!("({}, {})", cell % n, cell / n)
}

fn step_line(name: &str, s: &Option<Step>, n: usize) -> Line<'static> {
    match s {
        None => Line::from(format!("{name}: outside the window, or it never settles")).dim(),
        Some(s) => Line::from(format!(
            "{name} at ε = {:+.5}: cell {} → {} slips over {} cells → [{:+.5}, {:+.5}] {}",
            s.strain,
            xy(s.trigger as usize, n),
            s.slips,
            s.cells.len(),
            s.next_interval.0,
            s.next_interval.1,
            if s.reversible {
                "↩ reversible"
            } else {
                "one-way"
            }
        )),
    }
}

/// Draws the panel.
pub fn draw(app: &App, area: Rect, buf: &mut Buffer) {
    let lat = app.session.lattice();
    let n = lat.size();
    let (nb, fresh) = neighbourhood_cached(app);
    let mut lines: Vec<Line> = Vec::new();
    match &nb {
        None => lines.push(Line::from("the graph appears when the explorer is idle").dim()),
        Some(Err(e)) => lines.push(Line::from(e.clone()).dim()),
        Some(Ok(nb)) => {
            lines.push(Line::from(format!(
                "state [{:+.5}, {:+.5}]  ε = {:+.5}{}",
                nb.interval.0,
                nb.interval.1,
                lat.strain(),
                if fresh {
                    ""
                } else {
                    "  (stale: updates when paused)"
                }
            )));
            lines.push(step_line("U", &nb.up, n));
            lines.push(step_line("D", &nb.down, n));
            lines.push(Line::from(format!(
                "component: {} states, ε ∈ [{:+.5}, {:+.5}]  ({} states explored{})",
                nb.component.0,
                nb.component.1,
                nb.component.2,
                nb.nodes,
                if nb.truncated {
                    ", cut by the budget"
                } else {
                    ""
                }
            )));
            match (&nb.cycle, &nb.cycle_note) {
                (Some(c), _) => {
                    let rpm = c.rpm.map_or(String::new(), |(x, y)| {
                        format!("; d(X,X′) = {x:.3}, d(Y,Y′) = {y:.3}")
                    });
                    lines.push(Line::from(format!(
                        "cycle at ε_T = {}: period {}, transient {}, {} states, here {}{rpm}",
                        c.amplitude,
                        c.period,
                        c.transient,
                        c.states,
                        if c.here_on_cycle { "on it" } else { "off it" }
                    )));
                }
                (None, Some(note)) => lines.push(Line::from(format!("cycle: {note}")).dim()),
                (None, None) => {}
            }
        }
    }
    let cell = cursor_cell(app);
    match what_if(app) {
        Ok(p) => {
            let dir = p
                .slips
                .first()
                .map_or("", |s| if s.dir > 0 { "forward" } else { "backward" });
            let mut changed: Vec<String> = p.changed.iter().take(8).map(|c| xy(c.0, n)).collect();
            if p.changed.len() > 8 {
                changed.push("…".into());
            }
            lines.push(
                Line::from(format!(
                    "what if {} slips {dir}: {} slips, {} cells end on another branch {}{}",
                    xy(cell, n),
                    p.slips.len(),
                    p.changed.len(),
                    changed.join(" "),
                    if p.error.is_some() {
                        " (never settles)"
                    } else {
                        ""
                    }
                ))
                .bold(),
            );
        }
        Err(e) => lines.push(Line::from(format!("what if {}: {e}", xy(cell, n))).dim()),
    }
    Paragraph::new(lines)
        .wrap(Wrap { trim: true })
        .block(Block::bordered().title(" transition graph · what if (f: what-if map) "))
        .render(area, buf);
}

#[cfg(test)]
mod tests {
    use ratatui::Terminal;
    use ratatui::backend::TestBackend;

    use super::*;
    use crate::model::{ModelParams, Preparation};
    use crate::scenario::{Protocol, Session, Setup};
    use crate::tui::app::{Field, View};
    use crate::tui::{Keymap, theme::Theme};

    fn app() -> App {
        let session = Session::new(Setup {
            params: ModelParams::with_size(8),
            seed: 3,
            preparation: Preparation::POORLY_AGED,
            protocol: Protocol::default(),
        })
        .unwrap();
        App::new(session, Keymap::default(), Theme::default())
    }

    #[test]
    fn panel_shows_the_graph_and_leaves_the_state_alone() {
        let mut app = app();
        app.view = View::Graph;
        let before = (
            app.session.lattice().hash(),
            app.session.lattice().strain_fixed(),
        );
        let mut term = Terminal::new(TestBackend::new(120, 40)).unwrap();
        term.draw(|f| f.render_widget(&app, f.area())).unwrap();
        let text: String = term
            .backend()
            .buffer()
            .content()
            .iter()
            .map(|c| c.symbol())
            .collect();
        assert!(text.contains("transition graph"), "{text}");
        assert!(text.contains("component:"), "{text}");
        assert!(text.contains("what if"), "{text}");
        let after = (
            app.session.lattice().hash(),
            app.session.lattice().strain_fixed(),
        );
        assert_eq!(before, after);
        // The what-if map counts the preview's slips on the cursor cell and its avalanche.
        app.field = Field::WhatIf;
        let v = what_if_field(&app);
        let p = what_if(&app).unwrap();
        assert_eq!(v.iter().sum::<f64>() as usize, p.slips.len());
        assert!(v[cursor_cell(&app)] >= 1.0);
    }
}
