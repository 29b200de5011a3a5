//! Going to a place of the history by pointing at it: a click on a row of the avalanche log goes
//! to the end of that avalanche, a click on a point of the stress–strain loop to the tick the
//! point was recorded at. The draws say where they put what a click can point at ([`Targets`],
//! render feedback as the map's area is); the move itself is the rewind of `u` (or, forward,
//! the jump of `g` through what a rewind left), so a save records the cut history as it does
//! after `u`, and a replay checks it the same way.

use std::cell::Cell;

use ratatui::layout::Rect;

use super::{App, Effect};
use crate::session::LoopPoint;
use crate::text::plural;
use crate::tui::action::Action;
use crate::tui::keymap::Context;

/// How far from a loop point a click may land and still mean it, in terminal columns (a row
/// counts as two: a cell is about twice as tall as wide).
const LOOP_REACH: f64 = 4.0;

/// Where the loop plot put its data: the plot's cells (inside the axes), the (ε, Σ) they span
/// and the earliest cycle drawn.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LoopArea {
    /// The plot's cells.
    pub area: Rect,
    /// ε at the left and the right edge.
    pub x: (f64, f64),
    /// Σ at the bottom and the top edge.
    pub y: (f64, f64),
    /// The earliest cycle drawn.
    pub from_cycle: u64,
}

/// Where the last frame drew what a click can point at, each stamped with the frame that drew
/// it: a panel the last frame did not draw is no target.
#[derive(Debug, Default)]
pub struct Targets {
    /// Frames drawn so far.
    frame: Cell<u64>,
    /// The rows of the avalanche log (the newest on the first).
    log: Cell<(Rect, u64)>,
    /// The loop's data.
    stress_strain: Cell<(LoopArea, u64)>,
}

impl Targets {
    /// The log's draw says where its rows are, the newest avalanche on the first row (render
    /// feedback, not state).
    pub fn set_log_rows(&self, rows: Rect) {
        self.log.set((rows, self.frame.get()));
    }

    /// The loop's draw says where its data went (render feedback, not state).
    pub fn set_loop(&self, a: LoopArea) {
        self.stress_strain.set((a, self.frame.get()));
    }

    /// A frame was drawn whole: what it drew is what clicks point at, until the next one.
    pub(super) fn frame_done(&self) {
        self.frame.set(self.frame.get() + 1);
    }

    fn fresh<T: Copy>(&self, c: &Cell<(T, u64)>) -> Option<T> {
        let (t, f) = c.get();
        (f + 1 == self.frame.get()).then_some(t)
    }

    /// The log's rows, if the last frame drew them.
    pub fn log_rows(&self) -> Option<Rect> {
        self.fresh(&self.log)
            .filter(|r| r.width > 0 && r.height > 0)
    }

    /// The loop's data, if the last frame drew it.
    pub fn loop_area(&self) -> Option<LoopArea> {
        self.fresh(&self.stress_strain)
            .filter(|a| a.area.width > 0 && a.area.height > 0)
    }
}

fn inside(r: Rect, col: u16, row: u16) -> bool {
    col >= r.x && col < r.right() && row >= r.y && row < r.bottom()
}

/// The point of `points` nearest to the centre of cell (`col`, `row`) of the loop drawn in
/// `l`, if one is within reach (four columns); the later of two as near (it is drawn on top).
pub fn nearest_loop_point(
    l: &LoopArea,
    points: &[LoopPoint],
    col: u16,
    row: u16,
) -> Option<LoopPoint> {
    let (w, h) = (l.area.width as f64, l.area.height as f64);
    let (dx, dy) = (l.x.1 - l.x.0, l.y.1 - l.y.0);
    if dx <= 0.0 || dy <= 0.0 {
        return None;
    }
    let cx = (col.saturating_sub(l.area.x)) as f64 + 0.5;
    let cy = (row.saturating_sub(l.area.y)) as f64 + 0.5;
    let mut best: Option<(f64, LoopPoint)> = None;
    for p in points.iter().filter(|p| p.cycle >= l.from_cycle) {
        let px = (p.strain - l.x.0) / dx * w;
        let py = (l.y.1 - p.stress) / dy * h;
        let d = (px - cx).powi(2) + (2.0 * (py - cy)).powi(2);
        if d <= LOOP_REACH * LOOP_REACH && best.is_none_or(|(b, _)| d <= b) {
            best = Some((d, *p));
        }
    }
    best.map(|(_, p)| p)
}

impl App {
    /// Where the last frame drew the log's rows and the loop.
    pub fn targets(&self) -> &Targets {
        &self.targets
    }

    /// A click: on a row of the log or a point of the loop it goes there; elsewhere it is the
    /// map's (the cell under it is inspected).
    pub(super) fn click(&mut self, col: u16, row: u16) -> Option<Effect> {
        if self.context() == Context::Main {
            if let Some(r) = self.targets.log_rows().filter(|r| inside(*r, col, row)) {
                return self.click_log((row - r.y) as usize);
            }
            if let Some(l) = self
                .targets
                .loop_area()
                .filter(|l| inside(l.area, col, row))
            {
                return self.click_loop(&l, col, row);
            }
        }
        let n = self.session.lattice().size();
        self.look
            .handle(Action::Click(col, row), n, &mut self.theme, &self.keymap)
    }

    /// The `k`-th row of the log (0: the newest avalanche): to the end of that avalanche.
    fn click_log(&mut self, k: usize) -> Option<Effect> {
        let av = self.session.avalanches();
        let i = av.len().checked_sub(k + 1)?;
        let a = av[i];
        let number = self.session.avalanche_count() - av.len() as u64 + 1 + i as u64;
        let what = format!("the end of avalanche #{number}, {}", plural(a.size, "slip"));
        self.seek(a.tick, &what)
    }

    /// A click in the loop's plot: to the point under it, if there is one.
    fn click_loop(&mut self, l: &LoopArea, col: u16, row: u16) -> Option<Effect> {
        let lat = self.session.lattice();
        let now = LoopPoint {
            strain: lat.strain(),
            stress: lat.macro_stress(),
            cycle: self.session.cycle(),
            tick: self.session.ticks(),
        };
        let mut points = self.session.curve().to_vec();
        points.push(now);
        let Some(p) = nearest_loop_point(l, &points, col, row) else {
            return Some(Effect::Say(
                "no point of the loop there: click on the curve (a point of the last five \
                 cycles) to go to it"
                    .into(),
            ));
        };
        let what = format!("ε = {:+.4}, Σ = {:+.4} of the loop", p.strain, p.stress);
        self.seek(p.tick, &what)
    }

    /// Goes to the state right after tick `t`: back by the rewind `u` uses, forward through
    /// the history a rewind left (as `g` does); `what` names the place.
    pub(super) fn seek(&mut self, t: u64, what: &str) -> Option<Effect> {
        if self.refuse_while_busy() {
            return None;
        }
        let now = self.session.ticks();
        if t == now {
            return Some(Effect::Say(format!("already at {what}")));
        }
        if t < now {
            self.rewind(t, &format!("back to {what}"));
        } else if self.future().is_some_and(|f| f.ticks() >= t) {
            self.forward(t, format!("forward to {what}"));
        } else {
            return Some(Effect::Say(format!(
                "{what} is no longer in the history: a step since changed it"
            )));
        }
        None
    }
}
