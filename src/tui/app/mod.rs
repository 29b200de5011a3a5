//! The explorer's state and its one mutator, [`App::update`].
//!
//! The state is split into components that own their part and their keys, as gitui's are:
//! [`Look`] (field, panel, cursor, zoom), [`Help`], [`Input`] (the prompt), the
//! `Picker`, the [`Tour`] and the tour editor ([`Author`]), [`Play`], the background
//! [`Jobs`] and the ε_T [`Sweep`]. `update` is a dispatcher: it
//! hands each action to the component it belongs to, and a component answers with an
//! [`Effect`] (a message to show, a follow-up action, a prompt to submit) instead of calling back
//! into `update`. What drives the session lives in `drive.rs`, files (save, open, export) in
//! `files.rs`, the tour's navigation in `tour.rs`.

mod author;
mod compare;
mod confirm;
mod drive;
mod estimate;
mod files;
mod help;
mod input;
mod jobs;
mod look;
mod messages;
mod play;
mod prompt;
mod search;
mod seek;
mod sweep;
mod tour;
mod undo;

use std::cell::RefCell;
use std::path::{Path, PathBuf};

use ratatui::buffer::Buffer;

pub use author::{Author, Editing};
pub use compare::{Compare, Glass, GlassView};
pub use confirm::{Confirm, Question};
pub use help::Help;
pub use input::Input;
pub use jobs::{Goal, Jobs};
pub use look::{Field, Look, MapArea, READOUTS_SHOWN, View, readout_tag, zoom_step};
pub use messages::{
    Before, class_text, cycle_state_short, cycle_state_text, event_text, preparation_words,
    sample_words,
};
pub use play::{Play, SPEEDS, STRAIN_RATES, check_strain_rate, path as cycle_path};
pub use prompt::{InputError, MAX_PROMPT, Prompt, PromptKind, Request};
pub use search::{Hit, Query, Search};
pub use seek::{LoopArea, Targets, nearest_loop_point};
pub use sweep::{Sweep, SweepPlan};
pub use tour::Tour;
pub use undo::{Kept, Undo};

use super::action::Action;
use super::graph_panel::GraphPanel;
use super::keymap::{Context, Keymap};
use super::picker::Picker;
use super::theme::Theme;
use crate::scenario::{Caption, Scenario};
use crate::session::{Session, SessionError, Step};

/// What a component asks of the app after an action: components change only their own state
/// and say what else should happen, instead of calling back into [`App::update`].
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    /// Say this on the message line.
    Say(String),
    /// Go on with this action.
    Then(Action),
    /// Carry out the open prompt's request.
    Submit,
}

/// Settings the explorer starts with (from the config and the command line).
#[derive(Debug, Clone)]
pub struct Options {
    /// Mouse capture wanted.
    pub mouse: bool,
    /// Where saves and exports go.
    pub out_dir: PathBuf,
    /// Step of `[`/`]` on ε_T.
    pub amplitude_step: f64,
    /// The preset in force (`[defaults] preset` of the settings): `pa` in the preparation
    /// prompt is its glass.
    pub preset: crate::model::Preset,
    /// What the sweep (`E`) trains.
    pub sweep: SweepPlan,
    /// Play by whole cycles at this strain rate (`[ui] play_strain_rate`); None: by
    /// avalanches.
    pub strain_rate: Option<f64>,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            mouse: true,
            out_dir: PathBuf::from("."),
            amplitude_step: 0.005,
            preset: crate::model::Preset::default(),
            sweep: SweepPlan::default(),
            strain_rate: None,
        }
    }
}

/// The explorer.
pub struct App {
    session: Session,
    keymap: Keymap,
    theme: Theme,
    opts: Options,
    look: Look,
    help: Help,
    input: Input,
    confirm: Confirm,
    undo: Undo,
    /// The engine's speed as measured here (for estimates).
    speed: estimate::Speed,
    /// The log length and state hash at the last save.
    saved: Option<(usize, u64)>,
    picker: Option<Picker>,
    tour: Option<Tour>,
    author: Author,
    play: Play,
    jobs: Jobs,
    sweep: Sweep,
    compare: Compare,
    graph: GraphPanel,
    /// Where the last frame drew the log's rows and the loop (for clicks).
    targets: Targets,
    /// The last search of the log and its matches.
    search: Search,
    /// The last message for the message line.
    status: String,
    quit: bool,
    /// Title (scenario name).
    title: String,
    /// Scenario file it was opened from.
    source: Option<PathBuf>,
    /// Local stresses before the last step (the Δσ field).
    stress_mark: Vec<f64>,
    /// Counts own changes of the session (steps, rewinds): a tour compares it with its own.
    edits: u64,
    /// The last drawn screen (for exports), kept by the draw.
    last_screen: RefCell<Option<Buffer>>,
}

impl App {
    /// An explorer on a fresh session.
    pub fn new(session: Session, keymap: Keymap, theme: Theme) -> App {
        let n = session.lattice().size();
        let stress_mark = session.lattice().stresses();
        App {
            session,
            keymap,
            theme,
            opts: Options::default(),
            look: Look::new(n),
            help: Help::default(),
            input: Input::default(),
            confirm: Confirm::default(),
            undo: Undo::default(),
            speed: estimate::Speed::default(),
            saved: None,
            picker: None,
            tour: None,
            author: Author::default(),
            play: Play::default(),
            jobs: Jobs::default(),
            sweep: Sweep::default(),
            compare: Compare::default(),
            graph: GraphPanel::default(),
            targets: Targets::default(),
            search: Search::default(),
            status: "welcome: ? lists the keys, a runs an avalanche, t trains".into(),
            quit: false,
            title: "qmep".into(),
            source: None,
            stress_mark,
            edits: 0,
            last_screen: RefCell::new(None),
        }
    }

    /// An explorer on a scenario: the glass is prepared and its steps wait as a tour.
    pub fn with_scenario(
        scenario: Scenario,
        keymap: Keymap,
        theme: Theme,
    ) -> Result<App, SessionError> {
        let session = Session::new(scenario.setup())?;
        let mut app = App::new(session, keymap, theme);
        app.set_tour(scenario);
        Ok(app)
    }

    /// The same explorer with these start settings.
    pub fn with_options(mut self, opts: Options) -> App {
        // Checked with the settings (config.rs); one out of range plays avalanches.
        let _ = self.play.set_strain_rate(opts.strain_rate);
        self.opts = opts;
        self
    }

    /// The same explorer in other colours.
    pub fn with_theme(mut self, theme: Theme) -> App {
        self.theme = theme;
        self
    }

    /// The same explorer, remembering the scenario file it was opened from (saves are named
    /// after it).
    pub fn with_source(mut self, path: PathBuf) -> App {
        self.source = Some(path);
        self
    }

    /// The simulation.
    pub fn session(&self) -> &Session {
        &self.session
    }

    /// Key bindings.
    pub fn keymap(&self) -> &Keymap {
        &self.keymap
    }

    /// Colours.
    pub fn theme(&self) -> &Theme {
        &self.theme
    }

    /// The start settings.
    pub fn options(&self) -> &Options {
        &self.opts
    }

    /// Where saves and exports go.
    pub fn out_dir(&self) -> &Path {
        &self.opts.out_dir
    }

    /// What the screen shows.
    pub fn look(&self) -> &Look {
        &self.look
    }

    /// The help popup.
    pub fn help(&self) -> &Help {
        &self.help
    }

    /// The open question.
    pub fn question(&self) -> Option<&Question> {
        self.confirm.question()
    }

    /// Undos and redos possible.
    pub fn undo_depth(&self) -> (usize, usize) {
        self.undo.depth()
    }

    /// Whether the session has steps a save has not recorded.
    pub fn unsaved(&self) -> bool {
        // In compare mode a save records A (with B beside it).
        let s = self.glass(Glass::A);
        !s.log().is_empty() && self.saved != Some((s.log().len(), s.state_hash()))
    }

    /// The open prompt.
    pub fn prompt(&self) -> Option<&Prompt> {
        self.input.prompt()
    }

    /// The scenario picker, when open.
    pub fn picker(&self) -> Option<&Picker> {
        self.picker.as_ref()
    }

    /// The guided tour, if a scenario was opened.
    pub fn tour(&self) -> Option<&Tour> {
        self.tour.as_ref()
    }

    /// The tour editor and its draft.
    pub fn author(&self) -> &Author {
        &self.author
    }

    /// Play and its pace.
    pub fn play(&self) -> &Play {
        &self.play
    }

    /// The background work: a rebuild, a rewind, an export.
    pub fn jobs(&self) -> &Jobs {
        &self.jobs
    }

    /// The in-app ε_T sweep.
    pub fn sweep(&self) -> &Sweep {
        &self.sweep
    }

    /// The graph panel's results and helper threads.
    pub fn graph(&self) -> &GraphPanel {
        &self.graph
    }

    /// The last message.
    pub fn status(&self) -> &str {
        &self.status
    }

    /// Whether the explorer should end.
    pub fn quitting(&self) -> bool {
        self.quit
    }

    /// Title (scenario name).
    pub fn title(&self) -> &str {
        &self.title
    }

    /// Local stresses before the last step (the Δσ field's reference).
    pub fn stress_mark(&self) -> &[f64] {
        &self.stress_mark
    }

    /// Mouse capture wanted.
    pub fn mouse(&self) -> bool {
        self.opts.mouse
    }

    /// The last drawn screen.
    pub fn last_screen(&self) -> Option<Buffer> {
        self.last_screen.borrow().clone()
    }

    /// The draw keeps what it drew, for exports (render feedback, not state).
    pub fn keep_screen(&self, b: &Buffer) {
        *self.last_screen.borrow_mut() = Some(b.clone());
        self.targets.frame_done();
    }

    /// The caption to show, if any (none while comparing: the tour waits, and the plots need
    /// the room).
    pub fn caption(&self) -> Option<&Caption> {
        let comparing = self.compare.is_open();
        self.tour
            .as_ref()
            .filter(|_| !comparing)
            .and_then(|t| t.caption())
    }

    /// The play speed as text.
    pub fn speed_label(&self) -> String {
        self.play.label()
    }

    /// The keymap context.
    pub fn context(&self) -> Context {
        if self.confirm.is_open() {
            Context::Confirm
        } else if self.input.is_open() {
            Context::Prompt
        } else if self.author.typing() {
            Context::AuthorText
        } else if self.author.is_open() {
            Context::Author
        } else if self.help.is_open() {
            Context::Help
        } else if self.picker.is_some() {
            Context::Picker
        } else {
            Context::Main
        }
    }

    /// Whether work is pending: the loop then polls with a frame timeout instead of blocking.
    pub fn running(&self) -> bool {
        self.session.busy()
            || self.play.playing()
            || self.jobs.rebuild.is_some()
            || self.jobs.export.is_some()
            || self.graph.pending()
            || self.author.saving()
            || self.sweep.running()
            || self.compare.parked_busy()
            || self.compare.loading().is_some()
    }

    /// Collects what the helper threads computed and starts what the screen needs (the graph
    /// panel and the what-if map); whether the screen changed. The event loop calls it every
    /// turn, before drawing.
    pub fn refresh_panels(&mut self) -> bool {
        let idle = !(self.session.busy() || self.play.playing() || self.jobs.rebuild.is_some());
        self.graph.refresh(&self.session, &self.look, idle)
    }

    /// The only place that changes the explorer's state: hands `a` to the component it belongs
    /// to and carries out the effects it answers with.
    pub fn update(&mut self, a: Action) {
        let mut next = Some(a);
        while let Some(a) = next.take() {
            match self.dispatch(a) {
                Some(Effect::Say(s)) => self.status = s,
                Some(Effect::Then(a)) => next = Some(a),
                Some(Effect::Submit) => self.submit(),
                None => {}
            }
        }
        // A yes lets through the one request it answered, nothing later.
        self.confirm.take_grant();
    }

    fn dispatch(&mut self, a: Action) -> Option<Effect> {
        let n = self.session.lattice().size();
        if let Some(e) = self.refused_in_compare(a) {
            return Some(e);
        }
        match a {
            Action::Quit => return self.ask_quit(),
            Action::QuitNow => self.quit = true,
            Action::Yes => return self.confirm.yes(),
            Action::Undo => self.undo_redo(false),
            Action::Redo => self.undo_redo(true),
            Action::ToggleHelp => self.help.toggle(),
            Action::Scroll(d) if self.help.is_open() => self.help.scroll_by(d),
            Action::Scroll(d) => self.picker.as_mut().map_or((), |p| p.step(d)),
            Action::Type(t) if self.author.typing() => return self.author.typed(t),
            Action::Type(t) => return self.input.key(t),
            Action::Author(k) => return self.author_key(k),
            Action::OpenPicker => self.toggle_picker(),
            Action::Confirm => self.confirm_picker(),
            Action::Cancel if self.author.is_open() && !self.confirm.is_open() => {
                return self.author.cancel();
            }
            Action::Cancel => self.cancel(),
            Action::Sim(step) => self.sim(step),
            Action::TogglePlay => self.toggle_play(),
            Action::TourNext => self.tour_next(),
            Action::TourBack => self.tour_back(),
            Action::Faster => return self.play.faster(1, self.session.protocol().amplitude),
            Action::Slower => return self.play.faster(-1, self.session.protocol().amplitude),
            Action::PromptPlayRate => self.input.open(PromptKind::PlayRate),
            Action::StepBack => self.step_back(),
            Action::RewindStart => self.rewind_start(),
            Action::JumpToCycle(n) if !self.refuse_while_busy() => self.jump(n),
            Action::JumpToCycle(_) => {}
            Action::PromptJump => self.input.open(PromptKind::Jump),
            Action::PromptAmplitude => self.input.open(PromptKind::Amplitude),
            Action::PromptReadout => self.input.open(PromptKind::Readout),
            Action::PromptBudget => self.input.open(PromptKind::Budget),
            Action::PromptSeed => self.input.open(PromptKind::Seed),
            Action::PromptSize => self.input.open(PromptKind::Size),
            Action::PromptPreparation => self.input.open(PromptKind::Preparation),
            Action::PromptSearch => self.input.open(PromptKind::Search),
            Action::NextMatch(d) => return self.next_match(d),
            Action::NewSample(c) => return self.new_sample(c).err().map(|e| say(e.to_string())),
            Action::AmplitudeUp => return self.nudge_amplitude(1.0),
            Action::AmplitudeDown => return self.nudge_amplitude(-1.0),
            Action::FlipPhase => {
                let ph = -self.session.protocol().phase;
                return Some(Effect::Then(Action::Sim(Step::SetPhase(ph))));
            }
            Action::FlipReadoutPhase => {
                let ph = -self.session.protocol().readout_phase;
                return Some(Effect::Then(Action::Sim(Step::SetReadoutPhase(ph))));
            }
            Action::ReadoutUp => return self.nudge_readout(1.0),
            Action::ReadoutDown => return self.nudge_readout(-1.0),
            Action::NextHighlight => {
                return Some(self.look.next_highlight(self.session.readouts()));
            }
            Action::Click(col, row) => return self.click(col, row),
            a if Look::owns(a) => return self.look.handle(a, n, &mut self.theme, &self.keymap),
            Action::ToggleMouse => return Some(self.toggle_mouse()),
            Action::Export => self.start_export(),
            Action::Sweep => return Some(self.start_sweep()),
            Action::Save => self.save(),
            Action::Compare
            | Action::LeaveCompare
            | Action::CompareFocus
            | Action::CompareLockstep => return self.compare_key(a),
            // Every view key is handled above.
            _ => {}
        }
        None
    }

    /// `]` and `[`: ε_T by one increment, rounded to the increment's grid.
    fn nudge_amplitude(&self, d: f64) -> Option<Effect> {
        let step = self.opts.amplitude_step;
        let v = ((self.session.protocol().amplitude + d * step) / step).round() * step;
        Some(Effect::Then(Action::Sim(Step::SetAmplitude(v.max(0.0)))))
    }

    /// `}` and `{`: the largest ε_R by one increment.
    fn nudge_readout(&self, d: f64) -> Option<Effect> {
        let p = self.session.protocol();
        let step = self.opts.amplitude_step;
        let v = ((p.readout_max + d * step) / step).round() * step;
        Some(if v > 0.0 {
            Effect::Then(Action::Sim(Step::SetReadout {
                max: v,
                points: p.readout_points,
            }))
        } else {
            say("the read-out range cannot go below one step".into())
        })
    }

    /// `E`: the sweep of the session's model and preparation, on its panel.
    fn start_sweep(&mut self) -> Effect {
        let cfg = self.opts.sweep.config(self.session.setup());
        let e = self.sweep.start(cfg, &self.keymap.key_of("cancel"));
        self.look.show(View::Sweep);
        e
    }

    fn toggle_mouse(&mut self) -> Effect {
        self.opts.mouse = !self.opts.mouse;
        say(if self.opts.mouse {
            "mouse on: click a cell to inspect it, a log row or a loop point to go there, the \
             wheel zooms"
                .into()
        } else {
            "mouse off: drag to select text".into()
        })
    }

    /// Enter in the prompt: carries out its request, or says in the prompt why not.
    fn submit(&mut self) {
        let Some(p) = self.input.prompt() else { return };
        let points = self.session.protocol().readout_points;
        let r = prompt::parse(p.kind, &p.text, points, self.opts.preset).and_then(|req| {
            // The rate of play changes while it plays.
            if let Request::PlayRate(r) = req {
                return self.set_play_rate(r).map(|()| {
                    self.input.close();
                });
            }
            if self.session.busy() || self.jobs.rebuild.is_some() {
                return Err(InputError::Busy);
            }
            match req {
                Request::Jump(n) => {
                    self.input.close();
                    self.jump(n);
                    Ok(())
                }
                // The session checks the range; a refusal stays in the prompt.
                Request::Sim(step) => self.start_own(step).map(|()| {
                    self.input.close();
                }),
                Request::Sample(c) => self.new_sample(c).map(|()| {
                    self.input.close();
                }),
                Request::PlayRate(_) => Ok(()),
                Request::Search(q) => self.start_search(q).map(|e| {
                    self.input.close();
                    if let Some(Effect::Say(s)) = e {
                        self.status = s;
                    }
                }),
            }
        });
        if let Err(e) = r {
            self.input.refuse(e.to_string());
        }
    }
}

/// An effect that says `s`.
fn say(s: String) -> Effect {
    Effect::Say(s)
}

/// What the open prompt's text would do on Enter (shown under it while typing).
pub fn prompt_preview(app: &App) -> Result<Request, InputError> {
    match app.prompt() {
        Some(p) => prompt::parse(
            p.kind,
            &p.text,
            app.session.protocol().readout_points,
            app.opts.preset,
        )
        .and_then(|r| match &r {
            // A search that finds nothing says so before Enter.
            Request::Search(q) => search::find(q, app.searched()).map(|_| r),
            _ => Ok(r),
        }),
        None => Err(InputError::NoPrompt),
    }
}
