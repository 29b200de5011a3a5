//! The explorer's state and its one mutator, [`App::update`].

use std::cell::Cell;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use ratatui::layout::Rect;

use super::action::Action;
use super::keymap::{Context, Keymap};
use super::theme::Theme;
use crate::scenario::{Budget, Caption, Scenario, Session, Step};

/// What the lattice map shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// Branch index ℓ.
    Branch,
    /// ℓ − ℓ_ref against the reference (T, or a pinned state).
    Delta,
    /// Local stress σ.
    Stress,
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
    pub const ALL: [Field; 8] = [
        Field::Branch,
        Field::Delta,
        Field::Stress,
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
            Field::XPlus => "x⁺ = σ⁺ − σ",
            Field::XMinus => "x⁻ = σ⁻ + σ",
            Field::Footprint => "last avalanche",
            Field::Slips => "slips per cell",
            Field::WhatIf => "what if the cursor cell slips",
        }
    }

    /// Signed fields use the diverging map.
    pub fn signed(self) -> bool {
        matches!(self, Field::Branch | Field::Delta | Field::Stress)
    }

    fn step(self, d: i32) -> Field {
        let i = Field::ALL.iter().position(|f| *f == self).unwrap_or(0) as i32;
        Field::ALL[(i + d).rem_euclid(Field::ALL.len() as i32) as usize]
    }
}

/// The lower-right panel. New views (the graph engineer's transition-graph panel) are added
/// here and in [`super::view`]'s match; `v` cycles through all of them.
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
}

impl View {
    /// In `v` order.
    pub const ALL: [View; 4] = [View::Histograms, View::Distances, View::Log, View::Graph];
}

/// What a prompt asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PromptKind {
    /// A cycle number.
    Jump,
    /// ε_T.
    Amplitude,
    /// "max points".
    Readout,
}

/// A one-line text prompt.
#[derive(Debug, Clone, PartialEq)]
pub struct Prompt {
    /// What it is for.
    pub kind: PromptKind,
    /// Typed so far.
    pub text: String,
}

/// A guided tour: a scenario's recorded steps, played on demand, with captions.
#[derive(Debug, Clone)]
pub struct Tour {
    /// The scenario.
    pub scenario: Scenario,
    /// Steps done.
    pub pos: usize,
    /// A step of the tour is running.
    pub inflight: bool,
    /// First checkpoint mismatch seen while playing, if any.
    pub diverged: Option<usize>,
}

impl Tour {
    /// The caption in force at the current position.
    pub fn caption(&self) -> Option<&Caption> {
        self.scenario
            .captions
            .iter()
            .filter(|c| c.at <= self.pos)
            .max_by_key(|c| c.at)
    }

    /// Whether all steps have run.
    pub fn finished(&self) -> bool {
        self.pos >= self.scenario.actions.len()
    }
}

/// Play speeds: avalanches per second (0 = as fast as possible).
pub const SPEEDS: [u32; 8] = [1, 2, 5, 10, 20, 50, 100, 0];

/// The explorer.
pub struct App {
    /// The simulation.
    pub session: Session,
    /// Key bindings.
    pub keymap: Keymap,
    /// Colours.
    pub theme: Theme,
    /// Lattice field on the map.
    pub field: Field,
    /// Lower-right panel.
    pub view: View,
    /// Overlay the Preisach-like prediction on the distance curves.
    pub preisach: bool,
    /// Cell cursor (x, y).
    pub cursor: (usize, usize),
    /// Zoom: ≥ 1 magnifies (screen cells per lattice cell), ≤ −2 shrinks; 0 fits.
    pub zoom: i32,
    /// The help popup is open.
    pub help: bool,
    /// An open prompt.
    pub prompt: Option<Prompt>,
    /// Continuous stepping (or tour playback) is on.
    pub playing: bool,
    /// Index into [`SPEEDS`].
    pub speed: usize,
    /// The guided tour, if a scenario was opened.
    pub tour: Option<Tour>,
    /// The last message for the status bar.
    pub status: String,
    /// Set by `q`.
    pub quit: bool,
    /// Mouse capture wanted.
    pub mouse: bool,
    /// Title (scenario name).
    pub title: String,
    /// Where saves and exports go.
    pub out_dir: PathBuf,
    /// Scenario file it was opened from.
    pub source: Option<PathBuf>,
    /// Text of the last drawn screen (for exports).
    pub last_screen: String,
    /// Step of `[`/`]` on ε_T.
    pub amplitude_step: f64,
    /// Where the lattice was drawn last (for mouse clicks): area and cells per lattice cell.
    pub map_area: Cell<(Rect, i32, usize, usize)>,
    /// The graph panel's cache (see `graph_panel`).
    pub graph_panel: super::graph_panel::PanelCell,
    next_play: Option<Instant>,
}

impl App {
    /// An explorer on a fresh session.
    pub fn new(session: Session, keymap: Keymap, theme: Theme) -> App {
        let n = session.lattice().size();
        App {
            session,
            keymap,
            theme,
            field: Field::Branch,
            view: View::Histograms,
            preisach: true,
            cursor: (n / 2, n / 2),
            zoom: 0,
            help: false,
            prompt: None,
            playing: false,
            speed: 3,
            tour: None,
            status: "welcome: press ? for the keys, a for an avalanche, t to train".into(),
            quit: false,
            mouse: true,
            title: "qmep".into(),
            out_dir: PathBuf::from("."),
            source: None,
            last_screen: String::new(),
            amplitude_step: 0.005,
            map_area: Cell::new((Rect::default(), 1, 0, 0)),
            graph_panel: Default::default(),
            next_play: None,
        }
    }

    /// An explorer on a scenario: the glass is prepared and its steps wait as a tour.
    pub fn with_scenario(scenario: Scenario, keymap: Keymap, theme: Theme) -> Result<App, String> {
        let session = Session::new(scenario.setup()).map_err(|e| e.to_string())?;
        let mut app = App::new(session, keymap, theme);
        app.title = if scenario.name.is_empty() {
            "scenario".into()
        } else {
            scenario.name.clone()
        };
        app.status = format!(
            "tour: {} steps; space plays, n steps, ? for keys",
            scenario.actions.len()
        );
        app.tour = Some(Tour {
            scenario,
            pos: 0,
            inflight: false,
            diverged: None,
        });
        Ok(app)
    }

    /// The keymap context.
    pub fn context(&self) -> Context {
        if self.help {
            Context::Help
        } else {
            Context::Main
        }
    }

    /// Whether work is pending: the loop then polls with a frame timeout instead of blocking.
    pub fn running(&self) -> bool {
        self.session.busy() || self.playing
    }

    /// The caption to show, if any.
    pub fn caption(&self) -> Option<&Caption> {
        self.tour.as_ref().and_then(|t| t.caption())
    }

    /// The only place that changes the explorer's state.
    pub fn update(&mut self, a: Action) {
        match a {
            Action::Quit => self.quit = true,
            Action::ToggleHelp => self.help = !self.help,
            Action::Cancel => {
                if self.help {
                    self.help = false;
                } else if self.prompt.is_some() {
                    self.prompt = None;
                } else if self.session.busy() || self.playing {
                    self.playing = false;
                    self.session.cancel();
                    if let Some(t) = &mut self.tour
                        && t.inflight
                    {
                        // A cancelled tour step no longer matches the script.
                        self.tour = None;
                    }
                    self.collect_message();
                }
            }
            Action::Sim(step) => {
                self.leave_tour();
                self.sim(step);
            }
            Action::TogglePlay => {
                self.playing = !self.playing;
                self.next_play = None;
                self.status = if self.playing {
                    match &self.tour {
                        Some(t) if !t.finished() => "playing the tour (space pauses)".into(),
                        _ => format!(
                            "playing avalanches at {} (space pauses)",
                            self.speed_label()
                        ),
                    }
                } else {
                    "paused".into()
                };
            }
            Action::TourNext => match &self.tour {
                Some(t) if !t.finished() => {
                    if !self.session.busy() {
                        self.start_tour_step();
                    }
                }
                _ => {
                    self.status = "no tour step left: open a scenario with qmep tui FILE.ron".into()
                }
            },
            Action::Faster => {
                self.speed = (self.speed + 1).min(SPEEDS.len() - 1);
                self.status = format!("speed {}", self.speed_label());
            }
            Action::Slower => {
                self.speed = self.speed.saturating_sub(1);
                self.status = format!("speed {}", self.speed_label());
            }
            Action::StepBack => {
                self.leave_tour();
                let t = self.session.previous_event_tick();
                self.rewind(t, "back to the end of the previous avalanche");
            }
            Action::RewindStart => {
                self.leave_tour();
                self.rewind(0, "back to the prepared glass");
            }
            Action::JumpToCycle(n) => {
                self.leave_tour();
                self.jump(n);
            }
            Action::PromptJump => self.open_prompt(PromptKind::Jump),
            Action::PromptAmplitude => self.open_prompt(PromptKind::Amplitude),
            Action::PromptReadout => self.open_prompt(PromptKind::Readout),
            Action::AmplitudeUp | Action::AmplitudeDown => {
                let p = self.session.protocol();
                let d = if a == Action::AmplitudeUp { 1.0 } else { -1.0 };
                let v = ((p.amplitude + d * self.amplitude_step) / self.amplitude_step).round()
                    * self.amplitude_step;
                self.update(Action::Sim(Step::SetAmplitude(v.max(0.0))));
            }
            Action::FlipPhase => {
                let ph = -self.session.protocol().phase;
                self.update(Action::Sim(Step::SetPhase(ph)));
            }
            Action::FlipReadoutPhase => {
                let ph = -self.session.protocol().readout_phase;
                self.update(Action::Sim(Step::SetReadoutPhase(ph)));
            }
            Action::ReadoutUp | Action::ReadoutDown => {
                let p = *self.session.protocol();
                let d = if a == Action::ReadoutUp { 1.0 } else { -1.0 };
                let v = ((p.readout_max + d * self.amplitude_step) / self.amplitude_step).round()
                    * self.amplitude_step;
                if v > 0.0 {
                    self.update(Action::Sim(Step::SetReadout {
                        max: v,
                        points: p.readout_points,
                    }));
                }
            }
            Action::NextField => self.field = self.field.step(1),
            Action::PrevField => self.field = self.field.step(-1),
            Action::TogglePreisach => {
                self.preisach = !self.preisach;
                self.status = if self.preisach {
                    "Preisach prediction shown on the distance curves (o hides it)".into()
                } else {
                    "Preisach prediction hidden".into()
                };
            }
            Action::NextView => {
                let i = View::ALL.iter().position(|v| *v == self.view).unwrap_or(0);
                self.view = View::ALL[(i + 1) % View::ALL.len()];
            }
            Action::Move(dx, dy) => {
                let n = self.session.lattice().size() as i64;
                let x = (self.cursor.0 as i64 + dx as i64).rem_euclid(n);
                let y = (self.cursor.1 as i64 + dy as i64).rem_euclid(n);
                self.cursor = (x as usize, y as usize);
            }
            Action::ZoomIn => {
                self.zoom = match self.zoom {
                    z if z <= -3 => z + 1,
                    -2 => 1,
                    0 => 2,
                    z => (z + 1).min(8),
                }
            }
            Action::ZoomOut => {
                self.zoom = match self.zoom {
                    z if z >= 2 => z - 1,
                    1 | 0 => -2,
                    z => (z - 1).max(-16),
                }
            }
            Action::ZoomFit => self.zoom = 0,
            Action::NextPalette => {
                self.theme.palette = self.theme.palette.next();
                self.status = format!("palette {}", self.theme.palette.name());
            }
            Action::ToggleMouse => {
                self.mouse = !self.mouse;
                self.status = if self.mouse {
                    "mouse on: click a cell to inspect it".into()
                } else {
                    "mouse off: drag to select text".into()
                };
            }
            Action::Export => match super::export::export(self) {
                Ok(dir) => self.status = format!("exported to {}", dir.display()),
                Err(e) => self.status = format!("export failed: {e}"),
            },
            Action::Save => self.save(),
            Action::Click(col, row) => self.click(col, row),
        }
    }

    /// Handles a typed character or Enter/Backspace while a prompt is open; returns false when
    /// no prompt is open.
    pub fn prompt_key(&mut self, c: Option<char>, enter: bool, backspace: bool) -> bool {
        let Some(p) = &mut self.prompt else {
            return false;
        };
        if backspace {
            p.text.pop();
        } else if let Some(c) = c
            && p.text.len() < 32
            && (c.is_ascii_digit() || c == '.' || c == ' ')
        {
            p.text.push(c);
        }
        if enter {
            let p = self.prompt.take().expect("prompt is open");
            self.submit(p);
        }
        true
    }

    fn submit(&mut self, p: Prompt) {
        let t = p.text.trim();
        match p.kind {
            PromptKind::Jump => match t.parse::<u64>() {
                Ok(n) => self.update(Action::JumpToCycle(n)),
                Err(_) => self.status = format!("\"{t}\" is not a cycle number"),
            },
            PromptKind::Amplitude => match t.parse::<f64>() {
                Ok(v) if v.is_finite() && v >= 0.0 => {
                    self.update(Action::Sim(Step::SetAmplitude(v)))
                }
                _ => self.status = format!("\"{t}\" is not a strain ≥ 0"),
            },
            PromptKind::Readout => {
                let mut it = t.split_whitespace();
                let max = it.next().and_then(|s| s.parse::<f64>().ok());
                let pts = it
                    .next()
                    .map(|s| s.parse::<u32>().ok())
                    .unwrap_or(Some(self.session.protocol().readout_points));
                match (max, pts) {
                    (Some(max), Some(points)) => {
                        self.update(Action::Sim(Step::SetReadout { max, points }))
                    }
                    _ => {
                        self.status = format!(
                            "\"{t}\": type the largest ε_R and the number of points, e.g. 0.08 16"
                        )
                    }
                }
            }
        }
    }

    fn open_prompt(&mut self, kind: PromptKind) {
        self.prompt = Some(Prompt {
            kind,
            text: String::new(),
        });
    }

    fn speed_label(&self) -> String {
        match SPEEDS[self.speed] {
            0 => "max".into(),
            s => format!("{s}/s"),
        }
    }

    fn leave_tour(&mut self) {
        if let Some(t) = &self.tour
            && !t.finished()
        {
            self.status = "left the tour: your own steps from here".into();
            self.tour = None;
            self.playing = false;
        }
    }

    fn sim(&mut self, step: Step) {
        if self.session.busy() {
            self.status = "busy: Esc cancels the running step".into();
            return;
        }
        match self.session.start(step) {
            Ok(()) => {
                if self.session.busy() {
                    self.status = format!("running: {}…", step.label());
                } else {
                    self.status = format!("set {}", step.label());
                }
            }
            Err(e) => self.status = e.to_string(),
        }
    }

    fn rewind(&mut self, tick: u64, what: &str) {
        self.playing = false;
        match self.session.rewind_to_tick(tick) {
            Ok(()) => self.status = format!("{what} (cycle {})", self.session.cycle()),
            Err(e) => self.status = format!("rewind failed: {e}"),
        }
    }

    fn jump(&mut self, n: u64) {
        let now = self.session.cycle();
        if n < now || (n == now && self.session.quarter() != 0) {
            match self.session.cycle_tick(n) {
                Some(t) => self.rewind(t, &format!("back to the end of cycle {n}")),
                None => self.status = format!("cycle {n} is not in the history"),
            }
        } else if n > now {
            self.sim(Step::Cycles((n - now).min(u32::MAX as u64) as u32));
        }
    }

    fn start_tour_step(&mut self) {
        let Some(t) = &mut self.tour else { return };
        let d = t.scenario.actions[t.pos];
        t.inflight = true;
        match self.session.start_limited(d.step, d.units) {
            Ok(()) => self.status = format!("tour step {}: {}", t.pos + 1, d.step.label()),
            Err(e) => {
                self.status = format!("tour step {} cannot run: {e}", t.pos + 1);
                t.inflight = false;
                self.playing = false;
            }
        }
        if !self.session.busy() {
            self.after_step();
        }
    }

    fn after_step(&mut self) {
        let done = self.session.log().len();
        let hash = self.session.hashes().last().copied();
        if let Some(t) = &mut self.tour
            && t.inflight
        {
            t.inflight = false;
            t.pos += 1;
            let want = t.scenario.checkpoints.iter().find(|c| c.after == t.pos);
            if let (Some(w), Some(h)) = (want, hash)
                && w.hash != format!("{h:016x}")
                && t.diverged.is_none()
            {
                t.diverged = Some(t.pos);
            }
            if t.finished() {
                self.playing = false;
            }
            if let Some(c) = t.scenario.captions.iter().find(|c| c.at == t.pos)
                && c.pause
            {
                self.playing = false;
            }
        }
        let _ = done;
        self.collect_message();
    }

    fn collect_message(&mut self) {
        if let Some(m) = self.session.take_message() {
            self.status = m;
        }
    }

    /// Does up to `budget` of pending work (a running step, the next played step).
    pub fn tick(&mut self, budget: Duration, now: Instant) {
        if self.session.busy() {
            if self.session.work(Budget::Time(budget)) {
                self.after_step();
                if !self.playing && self.tour.is_none() {
                    self.status = match self.session.log().last() {
                        Some(d) if self.status.starts_with("running") => {
                            format!("done: {}", d.step.label())
                        }
                        _ => self.status.clone(),
                    };
                }
            }
            return;
        }
        if !self.playing {
            return;
        }
        if let Some(t) = self.next_play
            && now < t
        {
            return;
        }
        let gap = match SPEEDS[self.speed] {
            0 => Duration::ZERO,
            s => Duration::from_secs_f64(1.0 / s as f64),
        };
        self.next_play = Some(now + gap);
        match &self.tour {
            Some(t) if !t.finished() => self.start_tour_step(),
            _ => {
                if let Err(e) = self.session.start(Step::Avalanche) {
                    self.status = e.to_string();
                    self.playing = false;
                }
            }
        }
    }

    /// How long the loop may sleep before [`App::tick`] has something to do.
    pub fn wait(&self, now: Instant) -> Option<Duration> {
        if self.session.busy() {
            return Some(Duration::ZERO);
        }
        if self.playing {
            return Some(
                self.next_play
                    .map(|t| t.saturating_duration_since(now))
                    .unwrap_or_default(),
            );
        }
        None
    }

    /// Runs everything pending to completion (tests, headless use).
    pub fn settle(&mut self) {
        let mut guard = 0;
        while self.session.busy() && guard < 1_000_000 {
            self.tick(Duration::from_secs(3600), Instant::now());
            guard += 1;
        }
    }

    fn save(&mut self) {
        let captions = match &self.tour {
            Some(t) if t.pos == self.session.log().len() => t.scenario.captions.clone(),
            _ => Vec::new(),
        };
        let desc = match &self.tour {
            Some(t) => t.scenario.description.clone(),
            None => "recorded in the qmep explorer".into(),
        };
        let sc = Scenario::record(&self.session, &self.title, &desc, captions);
        let stem = self
            .source
            .as_ref()
            .and_then(|p| p.file_stem())
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "session".into());
        let path = (1..10_000)
            .map(|k| self.out_dir.join(format!("{stem}-{k:03}.run.ron")))
            .find(|p| !p.exists())
            .unwrap_or_else(|| self.out_dir.join(format!("{stem}.run.ron")));
        match sc.save(&path) {
            Ok(()) => {
                self.status = format!(
                    "saved {} steps to {} (qmep replay checks it)",
                    sc.actions.len(),
                    path.display()
                )
            }
            Err(e) => self.status = format!("save failed: {e}"),
        }
    }

    fn click(&mut self, col: u16, row: u16) {
        let (area, z, x0, y0) = self.map_area.get();
        if area.width == 0
            || col < area.x
            || row < area.y
            || col >= area.right()
            || row >= area.bottom()
        {
            return;
        }
        let dx = (col - area.x) as i64;
        let dy = 2 * (row - area.y) as i64;
        let (x, y) = if z >= 1 {
            (dx / z as i64, dy / z as i64)
        } else {
            let f = (-z).max(1) as i64;
            (dx * f, dy * f)
        };
        let n = self.session.lattice().size() as i64;
        let (x, y) = (x + x0 as i64, y + y0 as i64);
        if x < n && y < n {
            self.cursor = (x as usize, y as usize);
        }
    }
}
