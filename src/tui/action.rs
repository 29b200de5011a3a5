//! Everything the explorer can be asked to do. Keys map to these (see [`Keymap`](super::Keymap)); only
//! [`super::App::update`] acts on them. Simulation commands are wrapped [`Step`]s, which is what a
//! scenario records.

use crate::model::Preparation;
use crate::session::{Setup, Step};

/// One change of the sample: the explorer prepares a new glass with it (the protocol settings
/// carry over) and the session, and the scenario it saves, start from that glass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SampleChange {
    /// Another landscape seed.
    Seed(u64),
    /// Another lattice side N (N×N cells).
    Size(usize),
    /// Another preparation of the glass.
    Preparation(Preparation),
}

impl SampleChange {
    /// In words, for the prompt and the status line.
    pub fn label(&self) -> String {
        match self {
            SampleChange::Seed(s) => format!("a new sample with seed {s}"),
            SampleChange::Size(n) => format!("a new {n}×{n} sample"),
            SampleChange::Preparation(p) => {
                format!("a new sample, {}", super::app::preparation_words(*p))
            }
        }
    }

    /// The setup with this change.
    pub fn apply(&self, mut setup: Setup) -> Setup {
        match *self {
            SampleChange::Seed(s) => setup.seed = s,
            SampleChange::Size(n) => setup.params.size = n,
            SampleChange::Preparation(p) => setup.preparation = p,
        }
        setup
    }
}

/// A key typed into an open prompt.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Typed {
    /// A character.
    Char(char),
    /// Enter: carry out the request.
    Enter,
    /// Delete the last character.
    Backspace,
    /// Ctrl+U: delete the whole text.
    Clear,
    /// A key that types nothing (arrows, function keys…).
    Other,
}

/// A key of the tour editor (`W`; see [`super::app::Author`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AuthorKey {
    /// Open the editor on the tour or the session (`W`).
    Open,
    /// The position one step up.
    Up,
    /// The position one step down.
    Down,
    /// Write or edit the caption at the position.
    Caption,
    /// Set the title.
    Title,
    /// Set the description.
    Description,
    /// Whether the caption at the position pauses the tour.
    Pause,
    /// Watch (or stop watching) this quantity of [`crate::scenario::Watch::ALL`].
    Watch(u8),
    /// Delete the step after the position.
    DeleteStep,
    /// Move the step after the position one up.
    MoveUp,
    /// Move it one down.
    MoveDown,
    /// Take back the last edit of the draft.
    Undo,
    /// Replace the draft's steps by the session's (title, description, captions kept).
    Retake,
    /// Save the draft as a tour file.
    Save,
}

/// An explorer command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    /// A simulation command (recorded in the scenario).
    Sim(Step),
    /// Go back to the end of the previous avalanche.
    StepBack,
    /// Go back to the prepared glass.
    RewindStart,
    /// Go to the end of cycle n (back by re-simulation, forward by running cycles).
    JumpToCycle(u64),
    /// Ask for a cycle number to jump to.
    PromptJump,
    /// Ask for an exact training amplitude.
    PromptAmplitude,
    /// Ask for the read-out range ("max points").
    PromptReadout,
    /// Start or stop continuous stepping (or the tour, when one is loaded).
    TogglePlay,
    /// Step faster while playing.
    Faster,
    /// Step slower while playing.
    Slower,
    /// Ask for the strain rate of play by whole cycles (0: play avalanches again).
    PromptPlayRate,
    /// Cancel the running command; close a popup.
    Cancel,
    /// Continue the guided tour by one step (after a detour: go back to the tour's state).
    TourNext,
    /// Go back one step of the guided tour.
    TourBack,
    /// Open the scenario picker (the shipped tours and the saved sessions).
    OpenPicker,
    /// Scroll the help or move in the picker by this many lines.
    Scroll(i32),
    /// Open the scenario chosen in the picker.
    Confirm,
    /// Map and one plot on the whole screen, or back to all panels.
    TogglePresent,
    /// Ask for the training budget of "until limit cycle" (cycles).
    PromptBudget,
    /// Ask for a new landscape seed.
    PromptSeed,
    /// Ask for a new lattice size.
    PromptSize,
    /// Ask for a new preparation of the glass.
    PromptPreparation,
    /// Ask what to find in the history: the largest avalanche, the cycle with the most slips,
    /// the limit cycle, or words of a log row.
    PromptSearch,
    /// Go to the next (1) or previous (−1) match of the last search.
    NextMatch(i32),
    /// Prepare a new sample (in the background; Esc stops it).
    NewSample(SampleChange),
    /// ε_T up by the amplitude increment.
    AmplitudeUp,
    /// ε_T down by the amplitude increment.
    AmplitudeDown,
    /// Flip the cycle phase (0 → −ε_T first).
    FlipPhase,
    /// Flip the read-out phase (in phase / out of phase).
    FlipReadoutPhase,
    /// Largest read-out amplitude up.
    ReadoutUp,
    /// Largest read-out amplitude down.
    ReadoutDown,
    /// Next field of the lattice map.
    NextField,
    /// Previous field of the lattice map.
    PrevField,
    /// Move the cell cursor.
    Move(i32, i32),
    /// Zoom the map in (more screen cells per lattice cell).
    ZoomIn,
    /// Zoom out.
    ZoomOut,
    /// Fit the lattice to the panel.
    ZoomFit,
    /// Switch the lower-right panel (histograms, distances, avalanche log, …).
    NextView,
    /// Show or hide the Preisach-like prediction on the distance panel.
    TogglePreisach,
    /// Highlight the next read-out on the distance panel, latest first (the others dim);
    /// after the oldest one shown, none is highlighted and none dims.
    NextHighlight,
    /// Show only the highlighted read-out on the distance panel, or every one again.
    ToggleSolo,
    /// Large captions for a projector (bold, spaced, up to half the screen), or normal ones.
    ToggleLargeCaption,
    /// Next colour map (a diverging one when the field is signed).
    NextPalette,
    /// Export the visible panels' data and a text capture of the screen.
    Export,
    /// Save the session as a scenario.
    Save,
    /// Show or hide the key help.
    ToggleHelp,
    /// Turn mouse capture on or off.
    ToggleMouse,
    /// Quit (asks first).
    Quit,
    /// Quit at once, without asking (Ctrl+C).
    QuitNow,
    /// Yes to the open question.
    Yes,
    /// Bring back the session the last new sample, opened scenario or return to a tour put
    /// aside, with its whole history.
    Undo,
    /// Redo what the last undo undid.
    Redo,
    /// A mouse click at a terminal position.
    Click(u16, u16),
    /// A key typed into the open prompt (or the tour editor's text).
    Type(Typed),
    /// A key of the tour editor.
    Author(AuthorKey),
    /// Start the in-app ε_T sweep of a small ensemble (or go on with a stopped one).
    Sweep,
    /// Open compare mode (glass B starts as a copy of the session), or leave it (asks first
    /// when B has steps no save holds).
    Compare,
    /// Leave compare mode at once: glass B is discarded, A stays.
    LeaveCompare,
    /// In compare mode: the step keys drive the other glass (A ↔ B).
    CompareFocus,
    /// In compare mode: lockstep on or off (every step drives both glasses).
    CompareLockstep,
}
