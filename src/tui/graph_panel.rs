//! The transition-graph panel and the what-if preview (issue 5).
//!
//! The panel shows the graph around the current state: its stability interval, the U and D
//! transitions (trigger cell, avalanche size, whether the reverse transition comes straight back),
//! the strongly connected component, and the limit cycle that training at the session's ε_T would
//! follow from here. The what-if preview shows the avalanche that triggering the cursor cell would
//! set off, without changing the state; the "what if" map field paints it. Both are computed on
//! replicas by `graph::local` and `graph::preview`.
//!
//! Neither runs inside a draw or the event loop: the neighbourhood takes seconds at 128×128 (it
//! explores thousands of states and trains a replica), so each runs on a helper thread on a copy
//! of the lattice, started by `refresh` when the panel (or the what-if map) is on screen and the
//! state, ε_T or cursor changed while nothing runs; the panel says "computing…" meanwhile and
//! keeps the last result, marked as old. The graph explorer has no stop flag, so Esc abandons a
//! computation (its thread finishes and its answer is dropped) and at most one abandoned thread
//! may still be finishing before a new one starts: the explorer never holds more than two
//! helper threads per panel.

use std::sync::mpsc::{Receiver, TryRecvError, channel};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Stylize;
use ratatui::text::Line;
use ratatui::widgets::{Block, Paragraph, Widget, Wrap};

use super::app::{App, Field, Look};
use crate::graph::local::NoCycle;
use crate::graph::{GraphError, Neighbourhood, Preview, Transition, What, neighbourhood, preview};
use crate::model::{Lattice, ModelError};
use crate::session::Session;
use crate::text::plural;

/// States explored around the current one, breadth first.
pub(super) const NEIGHBOURHOOD_NODES: usize = 3000;
/// States the walk of the training cycle may visit first.
pub(super) const WALK_NODES: usize = 30_000;

/// Why the panel has no graph for the current state.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub(super) enum PanelError {
    /// The state is between two stable states.
    #[error("mid-avalanche: finish it to see the graph")]
    MidAvalanche,
    /// The graph explorer failed.
    #[error(transparent)]
    Graph(#[from] GraphError),
    /// The preview failed.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// Esc abandoned the computation.
    #[error("stopped (esc); it is computed again when the state changes")]
    Stopped,
    /// The helper thread ended without an answer (it panicked).
    #[error("the computation failed on its thread")]
    Lost,
}

/// Which state a neighbourhood is for: lattice hash, strain, ε_T bits.
type NbKey = (u64, i64, u64);
/// Which preview: lattice hash, strain, cursor cell.
type WiKey = (u64, i64, usize);

/// One computation on its helper thread.
#[derive(Debug)]
struct Worker<K, T> {
    key: K,
    rx: Receiver<Result<T, PanelError>>,
    handle: JoinHandle<()>,
    started: Instant,
}

/// A result kept for a key, the computation running for the newest key, and an abandoned one
/// that may still be finishing.
#[derive(Debug)]
struct Slot<K, T> {
    done: Option<(K, Result<T, PanelError>)>,
    worker: Option<Worker<K, T>>,
    abandoned: Option<JoinHandle<()>>,
}

impl<K, T> Default for Slot<K, T> {
    fn default() -> Self {
        Slot {
            done: None,
            worker: None,
            abandoned: None,
        }
    }
}

impl<K: Copy + PartialEq + Send + 'static, T: Send + 'static> Slot<K, T> {
    /// Takes a finished answer; true if one arrived.
    fn poll(&mut self) -> bool {
        let Some(w) = &self.worker else { return false };
        let r = match w.rx.try_recv() {
            Ok(r) => r,
            Err(TryRecvError::Empty) => return false,
            Err(TryRecvError::Disconnected) => Err(PanelError::Lost),
        };
        let w = self.worker.take().expect("checked");
        let _ = w.handle.join();
        self.done = Some((w.key, r));
        true
    }

    /// The result for `key`, if it is there.
    fn fresh(&self, key: K) -> bool {
        self.done.as_ref().is_some_and(|(k, _)| *k == key)
    }

    /// Whether a computation for `key` should start now: not done, not running, and no other
    /// thread of this slot still running (an older state's, or an abandoned one).
    fn wants(&mut self, key: K) -> bool {
        if self.fresh(key) || self.worker.is_some() {
            return false;
        }
        if let Some(h) = &self.abandoned {
            if !h.is_finished() {
                return false;
            }
            let _ = self.abandoned.take().map(|h| h.join());
        }
        true
    }

    /// Starts computing `key` on a helper thread.
    fn start(&mut self, key: K, job: impl FnOnce() -> Result<T, PanelError> + Send + 'static) {
        let (tx, rx) = channel();
        let handle = std::thread::spawn(move || {
            let _ = tx.send(job());
        });
        self.worker = Some(Worker {
            key,
            rx,
            handle,
            started: Instant::now(),
        });
    }

    /// Abandons the running computation; true if there was one.
    fn stop(&mut self) -> bool {
        let Some(w) = self.worker.take() else {
            return false;
        };
        self.abandoned = Some(w.handle);
        self.done = Some((w.key, Err(PanelError::Stopped)));
        true
    }

    /// How long the running computation has run, if one does.
    fn running_for(&self) -> Option<Duration> {
        self.worker.as_ref().map(|w| w.started.elapsed())
    }

    /// Waits for the running computation (tests, headless use).
    fn wait(&mut self) {
        while self.worker.is_some() {
            if !self.poll() {
                std::thread::sleep(Duration::from_millis(1));
            }
        }
    }
}

/// What the panel has computed and is computing.
#[derive(Debug, Default)]
pub struct GraphPanel {
    nb: Slot<NbKey, Neighbourhood>,
    wi: Slot<WiKey, Preview>,
}

impl GraphPanel {
    /// Whether a helper thread is computing something the screen waits for.
    pub fn pending(&self) -> bool {
        self.nb.worker.is_some() || self.wi.worker.is_some()
    }

    /// Abandons the computations in progress (Esc); true if there were any.
    pub fn stop(&mut self) -> bool {
        let a = self.nb.stop();
        let b = self.wi.stop();
        a || b
    }

    /// Waits for the computations in progress (tests, headless use).
    pub fn wait(&mut self) {
        self.nb.wait();
        self.wi.wait();
    }
}

fn cursor_cell(s: &Session, look: &Look) -> usize {
    let n = s.lattice().size();
    let (x, y) = look.cursor();
    y * n + x
}

fn nb_key(s: &Session) -> NbKey {
    let lat = s.lattice();
    let amp = s.protocol().amplitude;
    (lat.hash(), lat.strain_fixed(), amp.to_bits())
}

fn wi_key(s: &Session, look: &Look) -> WiKey {
    let lat = s.lattice();
    (lat.hash(), lat.strain_fixed(), cursor_cell(s, look))
}

impl GraphPanel {
    /// Collects finished computations and starts the ones the screen needs (only while the
    /// session is `idle`: a running step changes the state every frame). Returns whether
    /// anything changed on screen. Called by the event loop every turn; cheap when nothing is to
    /// do.
    pub fn refresh(&mut self, s: &Session, look: &Look, idle: bool) -> bool {
        let mut changed = self.nb.poll();
        changed |= self.wi.poll();
        if !idle {
            return changed;
        }
        let graph = look.graph_shown();
        let key = wi_key(s, look);
        if (graph || look.field() == Field::WhatIf) && self.wi.wants(key) {
            // The copy is made only when a computation starts (a 128×128 lattice is not free).
            let lat = s.lattice().clone();
            let cell = key.2;
            self.wi.start(key, move || {
                Ok(preview(&lat, What::Trigger { cell, dir: 0 })?)
            });
            changed = true;
        }
        let key = nb_key(s);
        if graph && self.nb.wants(key) {
            if s.mid_avalanche() || !s.lattice().is_stable() {
                self.nb.done = Some((key, Err(PanelError::MidAvalanche)));
            } else {
                let lat: Lattice = s.lattice().clone();
                let amp = s.protocol().amplitude;
                self.nb.start(key, move || {
                    Ok(neighbourhood(
                        &lat,
                        Some(amp),
                        NEIGHBOURHOOD_NODES,
                        WALK_NODES,
                    )?)
                });
            }
            changed = true;
        }
        changed
    }
}

/// The preview of triggering the cursor cell (in its weaker direction), if it has been computed
/// for the current state and cursor.
pub(super) fn what_if(app: &App) -> Option<&Result<Preview, PanelError>> {
    let key = wi_key(app.session(), app.look());
    match &app.graph().wi.done {
        Some((k, r)) if *k == key => Some(r),
        _ => None,
    }
}

/// Slips per cell in the what-if preview (zeros while it is computed or if it failed): the
/// "what if" map field.
pub(super) fn what_if_field(app: &App) -> Vec<f64> {
    let mut v = vec![0.0; app.session().lattice().cells()];
    if let Some(Ok(p)) = what_if(app) {
        for s in &p.slips {
            v[s.cell] += 1.0;
        }
    }
    v
}

/// Whether the what-if map is still waiting for its preview.
pub(super) fn what_if_pending(app: &App) -> bool {
    what_if(app).is_none()
}

fn xy(cell: usize, n: usize) -> String {
    format!("({}, {})", cell % n, cell / n)
}

fn step_line(name: &str, s: &Option<Transition>, n: usize) -> Line<'static> {
    match s {
        None => Line::from(format!("{name}: outside the window, or it never settles")).dim(),
        Some(s) => Line::from(format!(
            "{name} at ε = {:+.5}: cell {} → {} over {} → [{:+.5}, {:+.5}] {}",
            s.strain,
            xy(s.trigger as usize, n),
            plural(s.slips, "slip"),
            plural(s.cells.len() as u64, "cell"),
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

fn neighbourhood_lines(nb: &Neighbourhood, lat: &Lattice, fresh: bool) -> Vec<Line<'static>> {
    let n = lat.size();
    let mut lines = vec![Line::from(format!(
        "state [{:+.5}, {:+.5}]  ε = {:+.5}{}",
        nb.interval.0,
        nb.interval.1,
        lat.strain(),
        if fresh { "" } else { "  (of an earlier state)" }
    ))];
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
    match (&nb.cycle, &nb.no_cycle) {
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
        // In the explorer's words: the walk's own error names the flags of `qmep graph`.
        (None, Some(NoCycle::NotWithin(n))) => {
            lines.push(Line::from(format!("cycle: no limit cycle within {n} cycles")).dim())
        }
        (None, Some(NoCycle::Failed(GraphError::Unexplored { why, .. }))) => lines.push(
            Line::from(format!(
                "cycle: the training cycle leaves the states explored around this one ({why})"
            ))
            .dim(),
        ),
        (None, Some(NoCycle::Failed(e))) => lines.push(Line::from(format!("cycle: {e}")).dim()),
        (None, None) => {}
    }
    lines
}

/// Draws the panel from what the helper threads have computed (nothing is computed here).
pub(super) fn draw(app: &App, area: Rect, buf: &mut Buffer) {
    let lat = app.session().lattice();
    let n = lat.size();
    let slot = &app.graph().nb;
    let fresh = slot.fresh(nb_key(app.session()));
    let mut lines: Vec<Line> = Vec::new();
    if let Some(t) = slot.running_for() {
        lines.push(
            Line::from(format!(
                "computing the graph around this state… {:.1} s (esc stops)",
                t.as_secs_f64()
            ))
            .bold(),
        );
    }
    match &slot.done {
        Some((_, Ok(nb))) => lines.extend(neighbourhood_lines(nb, lat, fresh)),
        Some((_, Err(e))) if fresh => lines.push(Line::from(e.to_string()).dim()),
        _ if slot.worker.is_none() => {
            lines.push(Line::from("the graph is computed when the explorer is idle").dim())
        }
        _ => {}
    }
    let cell = cursor_cell(app.session(), app.look());
    match what_if(app) {
        Some(Ok(p)) => {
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
                    "what if {} slips {dir}: {}, {} on another branch {}{}",
                    xy(cell, n),
                    plural(p.slips.len() as u64, "slip"),
                    match p.changed.len() {
                        1 => "1 cell ends".to_string(),
                        k => format!("{k} cells end"),
                    },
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
        Some(Err(e)) => lines.push(Line::from(format!("what if {}: {e}", xy(cell, n))).dim()),
        None => lines.push(Line::from(format!("what if {}: computing…", xy(cell, n))).dim()),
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
    use crate::tui::testing::app;

    fn to_graph(app: &mut App) {
        while app.look().view() != crate::tui::View::Graph {
            app.update(crate::tui::Action::NextView);
        }
    }

    fn screen(app: &App) -> String {
        let mut term = Terminal::new(TestBackend::new(120, 40)).unwrap();
        term.draw(|f| f.render_widget(app, f.area())).unwrap();
        term.backend()
            .buffer()
            .content()
            .iter()
            .map(|c| c.symbol())
            .collect()
    }

    #[test]
    fn panel_is_computed_off_the_draw_and_leaves_the_state_alone() {
        let mut app = app();
        to_graph(&mut app);
        let before = (
            app.session().lattice().hash(),
            app.session().lattice().strain_fixed(),
        );
        // A draw computes nothing: before the helper threads are started there is no graph.
        let text = screen(&app);
        assert!(
            text.contains("computed when the explorer is idle"),
            "{text}"
        );
        assert!(
            app.refresh_panels(),
            "starting the helpers changes the screen"
        );
        assert!(app.graph().pending());
        app.settle();
        let text = screen(&app);
        assert!(text.contains("transition graph"), "{text}");
        assert!(text.contains("component:"), "{text}");
        assert!(text.contains("what if"), "{text}");
        assert!(!text.contains("computing"), "{text}");
        let after = (
            app.session().lattice().hash(),
            app.session().lattice().strain_fixed(),
        );
        assert_eq!(before, after);
        // Nothing new to compute for the same state.
        assert!(!app.refresh_panels());
        assert!(!app.graph().pending());
        // The what-if map counts the preview's slips on the cursor cell and its avalanche.
        app.update(crate::tui::Action::PrevField);
        assert_eq!(app.look().field(), Field::WhatIf);
        let v = what_if_field(&app);
        let Some(Ok(p)) = what_if(&app) else {
            panic!("no preview")
        };
        assert_eq!(v.iter().sum::<f64>() as usize, p.slips.len());
        assert!(v[cursor_cell(app.session(), app.look())] >= 1.0);
        // A cursor move asks for a new preview only; until it is there the map waits for it.
        app.update(crate::tui::Action::Move(1, 0));
        assert!(what_if_pending(&app));
        app.refresh_panels();
        app.settle();
        assert!(!what_if_pending(&app));
    }

    #[test]
    fn esc_abandons_a_computation_and_says_so() {
        let mut app = app();
        to_graph(&mut app);
        app.refresh_panels();
        assert!(app.graph().pending());
        app.update(crate::tui::Action::Cancel);
        assert!(!app.graph().pending());
        let text = screen(&app);
        assert!(text.contains("stopped (esc)"), "{text}");
        // The same state is not computed again on its own.
        app.refresh_panels();
        assert!(!app.graph().pending());
    }
}
