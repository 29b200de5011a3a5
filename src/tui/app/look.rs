//! What the screen shows and where it looks: the map's field, the lower panel, the presentation
//! layout, the cell cursor and the zoom. A component: it owns this state and the view keys.

use std::cell::Cell;

use ratatui::layout::Rect;

use super::Effect;
use crate::session::{Readout, Step};
use crate::tui::action::Action;
use crate::tui::keymap::Keymap;
use crate::tui::theme::Theme;

/// What the lattice map shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// Branch index ℓ.
    Branch,
    /// ℓ − ℓ_ref against the reference (T, or a pinned state).
    Delta,
    /// Local stress σ.
    Stress,
    /// σ now minus σ before the last step: the Eshelby redistribution of its slips.
    DeltaStress,
    /// Forward plastic strength x⁺.
    XPlus,
    /// Backward plastic strength x⁻.
    XMinus,
    /// Slips per cell in the last avalanche.
    Footprint,
    /// Slips per cell since preparation.
    Slips,
    /// Slips per cell if the cursor cell were triggered now (a preview; the state is untouched).
    WhatIf,
}

impl Field {
    /// In `f` order.
    pub const ALL: [Field; 9] = [
        Field::Branch,
        Field::Delta,
        Field::Stress,
        Field::DeltaStress,
        Field::XPlus,
        Field::XMinus,
        Field::Footprint,
        Field::Slips,
        Field::WhatIf,
    ];

    /// Panel title.
    pub fn title(self) -> &'static str {
        match self {
            Field::Branch => "branch ℓ",
            Field::Delta => "Δℓ vs reference",
            Field::Stress => "local stress σ",
            Field::DeltaStress => "Δσ since the last step",
            Field::XPlus => "x⁺ = σ⁺ − σ",
            Field::XMinus => "x⁻ = σ⁻ + σ",
            Field::Footprint => "last avalanche",
            Field::Slips => "slips per cell",
            Field::WhatIf => "what if the cursor cell slips",
        }
    }

    /// Column name in exports.
    pub fn column(self) -> &'static str {
        match self {
            Field::Branch => "branch",
            Field::Delta => "delta_branch",
            Field::Stress => "stress",
            Field::DeltaStress => "delta_stress",
            Field::XPlus => "x_plus",
            Field::XMinus => "x_minus",
            Field::Footprint => "footprint",
            Field::Slips => "slips",
            Field::WhatIf => "what_if",
        }
    }

    /// Signed fields use a diverging map.
    pub fn signed(self) -> bool {
        matches!(
            self,
            Field::Branch | Field::Delta | Field::Stress | Field::DeltaStress
        )
    }

    /// Whether the cells of the last avalanche are marked on the map.
    pub fn marks_avalanche(self) -> bool {
        matches!(self, Field::DeltaStress | Field::Stress)
    }

    fn step(self, d: i32) -> Field {
        let i = Field::ALL.iter().position(|f| *f == self).unwrap_or(0) as i32;
        Field::ALL[(i + d).rem_euclid(Field::ALL.len() as i32) as usize]
    }
}

/// The lower-right panel. New views are added here and in the view's match; `v` cycles through
/// all of them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum View {
    /// σ± and x± histograms.
    Histograms,
    /// d_st and d_m against ε_R.
    Distances,
    /// The avalanche log.
    Log,
    /// The transition graph around the current state and the what-if preview.
    Graph,
    /// The in-app ε_T sweep: Fig. 2's limit-cycle fractions and d_st^min.
    Sweep,
}

impl View {
    /// In `v` order.
    pub const ALL: [View; 5] = [
        View::Histograms,
        View::Distances,
        View::Log,
        View::Graph,
        View::Sweep,
    ];
}

/// How many read-outs the distance panel shows at most (the latest ones), each with its own
/// marker shape.
pub const READOUTS_SHOWN: usize = 6;

/// "T+", "T′−": a read-out's start state (T at a cycle end, T′ half a cycle later) and its
/// direction.
pub fn readout_tag(r: &Readout) -> String {
    format!(
        "{}{}",
        if r.antipode { "T′" } else { "T" },
        if r.phase > 0 { "+" } else { "−" }
    )
}

/// Where the lattice was drawn last: area, zoom and the lattice cell at its top left.
pub type MapArea = (Rect, i32, usize, usize);

/// The view state.
#[derive(Debug)]
pub struct Look {
    field: Field,
    view: View,
    preisach: bool,
    cursor: (usize, usize),
    zoom: i32,
    present: bool,
    present_view: Option<View>,
    /// The read-out that stands out on the distances, counted back from the latest (0); None:
    /// none stands out.
    highlight: Option<usize>,
    /// Only the highlighted read-out is drawn.
    solo: bool,
    /// Large captions (for a projector).
    large_caption: bool,
    /// Written by the map's draw, read by clicks.
    map_area: Cell<MapArea>,
    /// Written by the draw: the screen had room for one plot only (`v` then picks it).
    one_plot: Cell<bool>,
}

impl Look {
    /// Whether `a` is one of the view keys this component handles.
    pub fn owns(a: Action) -> bool {
        matches!(
            a,
            Action::NextField
                | Action::PrevField
                | Action::TogglePreisach
                | Action::ToggleSolo
                | Action::ToggleLargeCaption
                | Action::NextView
                | Action::TogglePresent
                | Action::Move(..)
                | Action::ZoomIn
                | Action::ZoomOut
                | Action::ZoomFit
                | Action::NextPalette
                | Action::Click(..)
        )
    }

    /// The default view of an N×N lattice: branch map, histograms, cursor in the middle.
    pub fn new(n: usize) -> Look {
        Look {
            field: Field::Branch,
            view: View::Histograms,
            preisach: true,
            cursor: (n / 2, n / 2),
            zoom: 0,
            present: false,
            present_view: None,
            highlight: Some(0),
            solo: false,
            large_caption: false,
            map_area: Cell::new((Rect::default(), 1, 0, 0)),
            one_plot: Cell::new(false),
        }
    }

    /// The map's field.
    pub fn field(&self) -> Field {
        self.field
    }

    /// The lower panel.
    pub fn view(&self) -> View {
        self.view
    }

    /// Whether the Preisach prediction is drawn on the distance curves.
    pub fn preisach(&self) -> bool {
        self.preisach
    }

    /// The read-out that stands out on the distances, counted back from the latest (0: the
    /// latest); None: every one is drawn alike.
    pub fn highlight(&self) -> Option<usize> {
        self.highlight
    }

    /// Whether only the highlighted read-out is drawn on the distances.
    pub fn solo(&self) -> bool {
        self.solo && self.highlight.is_some()
    }

    /// Whether captions are drawn large (for a projector).
    pub fn large_caption(&self) -> bool {
        self.large_caption
    }

    /// `i`: the next read-out stands out (latest first, then earlier ones; after the oldest
    /// shown, none); `ros` are the session's read-outs, oldest first.
    pub(super) fn next_highlight(&mut self, ros: &[Readout]) -> Effect {
        let shown = ros.len().min(READOUTS_SHOWN);
        self.highlight = match self.highlight {
            _ if shown == 0 => Some(0),
            None => Some(0),
            Some(k) if k + 1 < shown => Some(k + 1),
            Some(_) => None,
        };
        Effect::Say(match self.highlight {
            _ if shown == 0 => "no read-out yet to highlight".into(),
            None => format!("every read-out drawn alike ({shown} shown)"),
            Some(k) => format!(
                "read-out #{} {} stands out{}",
                ros.len() - k,
                readout_tag(&ros[ros.len() - 1 - k]),
                if self.solo {
                    " (only it is drawn)"
                } else {
                    "; the others dim"
                }
            ),
        })
    }

    /// The cell cursor (x, y).
    pub fn cursor(&self) -> (usize, usize) {
        self.cursor
    }

    /// Zoom: ≥ 1 magnifies (screen cells per lattice cell), ≤ −2 shrinks; 0 fits.
    pub fn zoom(&self) -> i32 {
        self.zoom
    }

    /// The presentation layout: the map and one plot fill the screen.
    pub fn present(&self) -> bool {
        self.present
    }

    /// The plot of the presentation layout (None: the stress–strain loop).
    pub fn present_view(&self) -> Option<View> {
        self.present_view
    }

    /// Whether the screen shows one plot, picked by `v`: the presentation layout, or a screen
    /// too short for two (the draw says so).
    pub fn one_plot(&self) -> bool {
        self.present || self.one_plot.get()
    }

    /// The draw says whether it had room for one plot only (render feedback, not state).
    pub fn set_one_plot(&self, one: bool) {
        self.one_plot.set(one);
    }

    /// Whether the graph panel is on screen.
    pub fn graph_shown(&self) -> bool {
        if self.one_plot() {
            self.present_view == Some(View::Graph)
        } else {
            self.view == View::Graph
        }
    }

    /// Shows `v`: as the lower panel, or as the presentation's plot.
    pub(super) fn show(&mut self, v: View) {
        if self.one_plot() {
            self.present_view = Some(v);
        } else {
            self.view = v;
        }
    }

    /// What a step fills comes on screen as it starts: a read-out's distance curves (the lower
    /// panel, or the one plot of a short screen), a pinned reference's Δℓ map, so that a caption
    /// or a teacher pointing at them never talks about a panel that is not shown.
    pub(super) fn follow(&mut self, step: Step) {
        match step {
            Step::Readout => self.show(View::Distances),
            Step::PinReference => self.field = Field::Delta,
            _ => {}
        }
    }

    /// Shows `v` as the lower panel, whatever the last draw's layout: compare mode's screen
    /// always has one.
    pub(super) fn show_lower(&mut self, v: View) {
        self.view = v;
    }

    /// Where the map was drawn last (for clicks).
    pub fn map_area(&self) -> MapArea {
        self.map_area.get()
    }

    /// The map's draw says where it drew (render feedback, not state).
    pub fn set_map_area(&self, a: MapArea) {
        self.map_area.set(a);
    }

    /// A new lattice of side `n`: the cursor goes to its middle if the side changed, and the
    /// zoom fits again.
    pub(super) fn resized(&mut self, n: usize, old: usize) {
        if n != old {
            self.cursor = (n / 2, n / 2);
            self.zoom = 0;
        }
    }

    /// Back to the branch map at the fitting zoom (a scenario opened).
    pub(super) fn reset_map(&mut self) {
        self.field = Field::Branch;
        self.zoom = 0;
    }

    /// Handles a view key (see [`Look::owns`]); `n` is the lattice side.
    pub(super) fn handle(
        &mut self,
        a: Action,
        n: usize,
        theme: &mut Theme,
        keymap: &Keymap,
    ) -> Option<Effect> {
        let say = |s: String| Some(Effect::Say(s));
        match a {
            Action::NextField => self.field = self.field.step(1),
            Action::PrevField => self.field = self.field.step(-1),
            Action::TogglePreisach => {
                self.preisach = !self.preisach;
                return say(if self.preisach {
                    "Preisach prediction shown on the distance curves".into()
                } else {
                    "Preisach prediction hidden".into()
                });
            }
            Action::ToggleSolo => {
                self.solo = !self.solo;
                return say(match (self.solo, self.highlight) {
                    (true, None) => "only the highlighted read-out: none is highlighted now \
                                     (i highlights one)"
                        .into(),
                    (true, Some(_)) => "only the highlighted read-out is drawn".into(),
                    (false, _) => "every read-out is drawn".into(),
                });
            }
            Action::ToggleLargeCaption => {
                self.large_caption = !self.large_caption;
                return say(if self.large_caption {
                    "large captions: bold and spaced, for a projector".into()
                } else {
                    "normal captions".into()
                });
            }
            Action::NextView => self.next_view(),
            Action::TogglePresent => {
                self.present = !self.present;
                return say(if self.present {
                    format!(
                        "presentation: map and one plot ({} picks the plot, {} goes back)",
                        keymap.key_of("next-view"),
                        keymap.key_of("present")
                    )
                } else {
                    "all panels".into()
                });
            }
            Action::Move(dx, dy) => {
                let n = n as i64;
                let x = (self.cursor.0 as i64 + dx as i64).rem_euclid(n);
                let y = (self.cursor.1 as i64 + dy as i64).rem_euclid(n);
                self.cursor = (x as usize, y as usize);
            }
            Action::ZoomIn | Action::ZoomOut => {
                let now = if self.zoom == 0 {
                    self.map_area.get().1
                } else {
                    self.zoom
                };
                self.zoom = zoom_step(now, if a == Action::ZoomIn { 1 } else { -1 });
            }
            Action::ZoomFit => self.zoom = 0,
            Action::NextPalette => {
                return say(if self.field.signed() {
                    theme.diverging = theme.diverging.next();
                    format!("diverging colour map {}", theme.diverging.name())
                } else {
                    theme.palette = theme.palette.next();
                    format!("colour map {}", theme.palette.name())
                });
            }
            Action::Click(col, row) => self.click(col, row, n),
            _ => debug_assert!(false, "{a:?} is not a view key"),
        }
        None
    }

    fn next_view(&mut self) {
        if self.one_plot() {
            // The presentation's one plot: the loop, then each lower panel.
            self.present_view = match self.present_view {
                None => Some(View::ALL[0]),
                Some(v) => {
                    let i = View::ALL.iter().position(|x| *x == v).unwrap_or(0);
                    View::ALL.get(i + 1).copied()
                }
            };
        } else {
            let i = View::ALL.iter().position(|v| *v == self.view).unwrap_or(0);
            self.view = View::ALL[(i + 1) % View::ALL.len()];
        }
    }

    fn click(&mut self, col: u16, row: u16, n: usize) {
        let (area, z, x0, y0) = self.map_area.get();
        if area.width == 0
            || col < area.x
            || row < area.y
            || col >= area.right()
            || row >= area.bottom()
        {
            return;
        }
        // Two lattice rows a line, in every colour mode.
        let dx = (col - area.x) as i64;
        let dy = 2 * (row - area.y) as i64;
        let (x, y, lower) = if z >= 1 {
            let z = z as i64;
            let (x, y) = (dx / z, dy / z);
            // At zoom 1 one terminal cell holds two lattice rows: a second click on the same
            // cell reaches the lower one.
            (x, y, z == 1)
        } else {
            let f = (-z).max(1) as i64;
            (dx * f, dy * f, false)
        };
        let n = n as i64;
        let (x, mut y) = (x + x0 as i64, y + y0 as i64);
        if lower && self.cursor == (x as usize, y as usize) && y + 1 < n {
            y += 1;
        }
        if x < n && y < n {
            self.cursor = (x as usize, y as usize);
        }
    }
}

/// The zoom levels in order: 1/16 … 1/2 (block means), then ×1 … ×8.
pub fn zoom_step(z: i32, d: i32) -> i32 {
    let levels: Vec<i32> = (-16..=-2).chain(1..=8).collect();
    let i = levels
        .iter()
        .position(|&l| l >= z.max(-16))
        .unwrap_or(levels.len() - 1) as i32;
    levels[(i + d).clamp(0, levels.len() as i32 - 1) as usize]
}
