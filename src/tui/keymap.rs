//! The data-driven keymap: every binding has a name (for the TOML config), keys, a description
//! (for the `?` help and the hint bar) and a group. Nothing else decides what a key does.

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

use super::action::{Action, AuthorKey, Typed};
use crate::session::Step;

/// A key name that is not a key.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KeyError {
    /// f0, f13, …
    #[error("\"{0}\": function keys go from f1 to f12")]
    FunctionKey(String),
    /// Neither a character, a name nor a chord.
    #[error(
        "\"{0}\" is not a key: write a single character, a name (enter, space, esc, tab, \
         backspace, left, f1…) or a chord like ctrl+x"
    )]
    NotAKey(String),
}

/// A key binding the explorer refuses.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KeymapError {
    /// A key of a binding is not a key.
    #[error("keys.{binding}: {source}")]
    Key {
        /// The binding.
        binding: String,
        /// What is wrong with the key.
        source: KeyError,
    },
    /// No binding has this name.
    #[error("keys.{name}: there is no such action{hint}")]
    NoSuchAction {
        /// The name given.
        name: String,
        /// "; did you mean …?" or nothing.
        hint: String,
    },
    /// One key for two bindings.
    #[error("keys: \"{key}\" is bound to both {first} and {second}")]
    Duplicate {
        /// The key, as text.
        key: String,
        /// The bindings.
        first: &'static str,
        /// The bindings.
        second: &'static str,
    },
}

/// Where a key is pressed: the main screen, a prompt, the help popup or the scenario picker.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Context {
    /// The panels.
    Main,
    /// A prompt is open: keys type into it.
    Prompt,
    /// A question is open: y or Enter says yes, n or Esc says no.
    Confirm,
    /// The help popup is open.
    Help,
    /// The scenario picker is open.
    Picker,
    /// The tour editor is open (its keys are fixed: see `author_key`).
    Author,
    /// Text is typed in the tour editor: keys type, Esc finishes.
    AuthorText,
}

/// One binding.
#[derive(Debug, Clone, PartialEq)]
pub struct Binding {
    /// Config name, e.g. "avalanche".
    pub name: &'static str,
    /// What it does.
    pub action: Action,
    /// Keys, as parsed key events.
    pub keys: Vec<KeyEvent>,
    /// One line for the help.
    pub desc: &'static str,
    /// Help group.
    pub group: &'static str,
}

/// The default table, one binding a row: config name, action, keys, help group, description.
type Row = (
    &'static str,
    Action,
    &'static [&'static str],
    &'static str,
    &'static str,
);

use Action as A;
use Step as S;

#[rustfmt::skip]
const DEFAULTS: &[Row] = &[
    ("slip",              A::Sim(S::Slip),            &["e", "."],         "step",     "one plastic event (slip)"),
    ("avalanche",         A::Sim(S::Avalanche),       &["a", "enter"],     "step",     "one whole avalanche"),
    ("quarter",           A::Sim(S::Quarter),         &["1"],              "step",     "quarter cycle (to ±ε_T or 0)"),
    ("half",              A::Sim(S::Half),            &["2"],              "step",     "half cycle: on to the next ε = 0"),
    ("cycle",             A::Sim(S::Cycle),           &["3"],              "step",     "full cycle"),
    ("until-limit-cycle", A::Sim(S::UntilLimitCycle), &["t"],              "step",     "train until a limit cycle"),
    ("readout",           A::Sim(S::Readout),         &["r"],              "step",     "parallel read-out from here"),
    ("play",              A::TogglePlay,              &["space"],          "step",     "play / pause (a tour, if open)"),
    ("play-rate",         A::PromptPlayRate,          &["y"],              "step",     "play whole cycles at a strain rate ε̇… (0: avalanches again)"),
    ("sweep",             A::Sweep,                   &["E"],              "step",     "sweep 24 glasses of 16×16 over ε_T: Fig. 2's regimes, d_st^min, ε_hys, ε_irr"),
    ("compare",           A::Compare,                 &["C"],              "compare",  "compare two glasses side by side: B starts as a copy of this one; again: leave"),
    ("compare-focus",     A::CompareFocus,            &["d"],              "compare",  "compare: the keys drive the other glass (A ↔ B)"),
    ("lockstep",          A::CompareLockstep,         &["D"],              "compare",  "compare: lockstep on/off (every step drives both glasses)"),
    ("tour-next",         A::TourNext,                &["n"],              "tour",     "next tour step (after a detour: back to the tour)"),
    ("tour-back",         A::TourBack,                &["N"],              "tour",     "previous tour step"),
    ("open",              A::OpenPicker,              &["O"],              "tour",     "open a scenario: the tours and your saves…"),
    ("write-tour",        A::Author(AuthorKey::Open), &["W"],              "tour",     "write a tour here: captions, what to watch, steps, title; s saves it"),
    ("faster",            A::Faster,                  &[">"],              "step",     "faster: play, read-out points"),
    ("slower",            A::Slower,                  &["<"],              "step",     "slower: play, read-out points"),
    ("cancel",            A::Cancel,                  &["esc"],            "step",     "cancel a running step, stop the sweep, close popup"),
    ("step-back",         A::StepBack,                &["backspace", "u"], "time",     "step back one avalanche"),
    ("rewind",            A::RewindStart,             &["home"],           "time",     "rewind to the prepared glass (in a tour: restart it)"),
    ("jump",              A::PromptJump,              &["g"],              "time",     "jump to cycle number…"),
    ("search",            A::PromptSearch,            &["/"],              "time",     "search the log: largest avalanche, most slips, limit, cycle 3…"),
    ("search-next",       A::NextMatch(1),            &[";"],              "time",     "next match of the search"),
    ("search-previous",   A::NextMatch(-1),           &[","],              "time",     "previous match of the search"),
    ("amplitude-up",      A::AmplitudeUp,             &["]"],              "protocol", "training amplitude ε_T up"),
    ("amplitude-down",    A::AmplitudeDown,           &["["],              "protocol", "training amplitude ε_T down"),
    ("amplitude",         A::PromptAmplitude,         &["A"],              "protocol", "set ε_T exactly…"),
    ("phase",             A::FlipPhase,               &["p"],              "protocol", "flip cycle phase (±ε_T first)"),
    ("readout-up",        A::ReadoutUp,               &["}"],              "protocol", "read-out range up"),
    ("readout-down",      A::ReadoutDown,             &["{"],              "protocol", "read-out range down"),
    ("readout-range",     A::PromptReadout,           &["R"],              "protocol", "set read-out range: max points…"),
    ("readout-phase",     A::FlipReadoutPhase,        &["P"],              "protocol", "flip read-out phase (in/out)"),
    ("budget",            A::PromptBudget,            &["B"],              "protocol", "set the training budget of t (cycles)…"),
    ("pin",               A::Sim(S::PinReference),    &["b"],              "protocol", "pin this state as Δℓ reference"),
    ("seed",              A::PromptSeed,              &["S"],              "sample",   "new sample: another seed…"),
    ("size",              A::PromptSize,              &["L"],              "sample",   "new sample: another lattice size N…"),
    ("preparation",       A::PromptPreparation,       &["G"],              "sample",   "new sample: another glass preparation…"),
    ("next-field",        A::NextField,               &["f", "tab"],       "view",     "next lattice field"),
    ("prev-field",        A::PrevField,               &["F", "backtab"],   "view",     "previous lattice field"),
    ("next-view",         A::NextView,                &["v"],              "view",     "next lower panel: histograms, distances, log, graph, sweep"),
    ("present",           A::TogglePresent,           &["z"],              "view",     "presentation: the map and one plot, full screen"),
    ("preisach",          A::TogglePreisach,          &["o"],              "view",     "Preisach prediction on the distances on/off"),
    ("highlight",         A::NextHighlight,           &["i"],              "view",     "distances: the next read-out stands out, the others dim"),
    ("solo",              A::ToggleSolo,              &["I"],              "view",     "distances: the highlighted read-out alone, or all"),
    ("large-caption",     A::ToggleLargeCaption,      &["Z"],              "view",     "large captions for a projector: bold, double-spaced"),
    ("left",              A::Move(-1, 0),             &["left", "h"],      "view",     "cursor left"),
    ("right",             A::Move(1, 0),              &["right", "l"],     "view",     "cursor right"),
    ("up",                A::Move(0, -1),             &["up", "k"],        "view",     "cursor up"),
    ("down",              A::Move(0, 1),              &["down", "j"],      "view",     "cursor down"),
    ("zoom-in",           A::ZoomIn,                  &["+", "="],         "view",     "zoom in"),
    ("zoom-out",          A::ZoomOut,                 &["-"],              "view",     "zoom out"),
    ("zoom-fit",          A::ZoomFit,                 &["0"],              "view",     "zoom to fit"),
    ("palette",           A::NextPalette,             &["c"],              "view",     "next colour map (diverging ones on signed fields)"),
    ("mouse",             A::ToggleMouse,             &["m"],              "view",     "mouse on/off (off: select text)"),
    ("export",            A::Export,                  &["x"],              "file",     "export: every panel's data, a PNG, the screen"),
    ("save",              A::Save,                    &["s"],              "file",     "save the session as a scenario"),
    ("help",              A::ToggleHelp,              &["?", "f1"],        "app",      "this help"),
    ("undo",              A::Undo,                    &["U"],              "time",     "undo a new sample or an opened scenario: the session comes back whole"),
    ("redo",              A::Redo,                    &["ctrl+r"],         "time",     "redo what U undid"),
    ("quit",              A::Quit,                    &["q"],              "app",      "quit (asks first)"),
    ("quit-now",          A::QuitNow,                 &["ctrl+c"],         "app",      "quit at once, without asking"),
];

/// The help groups, in order.
pub(super) const GROUPS: [&str; 9] = [
    "step", "compare", "tour", "time", "protocol", "sample", "view", "file", "app",
];

/// The bindings in force.
#[derive(Debug, Clone, PartialEq)]
pub struct Keymap {
    bindings: Vec<Binding>,
}

impl Default for Keymap {
    fn default() -> Self {
        let bindings = DEFAULTS
            .iter()
            .map(|&(name, action, keys, group, desc)| Binding {
                name,
                action,
                keys: keys
                    .iter()
                    .map(|k| parse_key(k).expect("default keys parse"))
                    .collect(),
                desc,
                group,
            })
            .collect();
        Keymap { bindings }
    }
}

impl Keymap {
    /// All binding names (for config validation and suggestions).
    pub fn names() -> Vec<&'static str> {
        DEFAULTS.iter().map(|r| r.0).collect()
    }

    /// The bindings, in help order.
    pub fn bindings(&self) -> &[Binding] {
        &self.bindings
    }

    /// Replaces the keys of binding `name`. Errors name the binding or the key.
    pub fn rebind(&mut self, name: &str, keys: &[String]) -> Result<(), KeymapError> {
        let parsed = keys
            .iter()
            .map(|k| {
                parse_key(k).map_err(|source| KeymapError::Key {
                    binding: name.to_string(),
                    source,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let b = self
            .bindings
            .iter_mut()
            .find(|b| b.name == name)
            .ok_or_else(|| KeymapError::NoSuchAction {
                name: name.to_string(),
                hint: crate::config::did_you_mean(name, &Keymap::names()),
            })?;
        b.keys = parsed;
        Ok(())
    }

    /// Checks that no key is bound twice.
    pub fn check_duplicates(&self) -> Result<(), KeymapError> {
        for (i, a) in self.bindings.iter().enumerate() {
            for b in &self.bindings[i + 1..] {
                for k in &a.keys {
                    if b.keys.iter().any(|x| same_key(x, k)) {
                        return Err(KeymapError::Duplicate {
                            key: key_name(k),
                            first: a.name,
                            second: b.name,
                        });
                    }
                }
            }
        }
        Ok(())
    }

    /// Whether a binding has this key.
    pub fn is_bound(&self, k: KeyEvent) -> bool {
        self.bindings
            .iter()
            .any(|b| b.keys.iter().any(|x| same_key(x, &k)))
    }

    /// The action for a key in a context.
    pub fn lookup(&self, ctx: Context, k: KeyEvent) -> Option<Action> {
        // Paging keys are fixed in the popups (they scroll; there is nothing to rebind).
        let page = match k.code {
            KeyCode::PageUp => Some(Action::Scroll(-10)),
            KeyCode::PageDown => Some(Action::Scroll(10)),
            KeyCode::Home => Some(Action::Scroll(-10_000)),
            KeyCode::End => Some(Action::Scroll(10_000)),
            _ => None,
        };
        let bound = self
            .bindings
            .iter()
            .find(|b| b.keys.iter().any(|x| same_key(x, &k)))
            .map(|b| b.action);
        match ctx {
            Context::Main => bound,
            Context::Author => author_key(k),
            // In a prompt every key types, but Esc cancels and Ctrl+C quits.
            Context::Prompt | Context::AuthorText => {
                let ctrl = k.modifiers.contains(KeyModifiers::CONTROL);
                Some(match k.code {
                    KeyCode::Esc => Action::Cancel,
                    KeyCode::Enter => Action::Type(Typed::Enter),
                    KeyCode::Backspace => Action::Type(Typed::Backspace),
                    KeyCode::Char('c') if ctrl => Action::QuitNow,
                    KeyCode::Char('u') if ctrl => Action::Type(Typed::Clear),
                    KeyCode::Char(c) => Action::Type(Typed::Char(c)),
                    _ => Action::Type(Typed::Other),
                })
            }
            // A question takes y and n (and Enter, Esc); quit again confirms a quit.
            Context::Confirm => match k.code {
                KeyCode::Char('y' | 'Y') | KeyCode::Enter => Some(Action::Yes),
                KeyCode::Char('n' | 'N') | KeyCode::Esc => Some(Action::Cancel),
                _ => match bound {
                    Some(a @ (Action::Quit | Action::QuitNow | Action::ToggleHelp)) => Some(a),
                    _ => None,
                },
            },
            // In the help only closing, quitting and scrolling mean something; any other key
            // closes it.
            Context::Help => match (page, bound) {
                (Some(p), _) => Some(p),
                (_, Some(Action::Move(0, d))) => Some(Action::Scroll(d)),
                (
                    _,
                    Some(
                        a @ (Action::ToggleHelp | Action::Cancel | Action::Quit | Action::QuitNow),
                    ),
                ) => Some(a),
                _ => Some(Action::ToggleHelp),
            },
            Context::Picker => match (page, bound) {
                _ if k.code == KeyCode::Enter => Some(Action::Confirm),
                (Some(p), _) => Some(p),
                (_, Some(Action::Move(0, d))) => Some(Action::Scroll(d)),
                (
                    _,
                    Some(
                        a @ (Action::OpenPicker
                        | Action::Cancel
                        | Action::Quit
                        | Action::QuitNow
                        | Action::ToggleHelp),
                    ),
                ) => Some(a),
                _ => None,
            },
        }
    }

    /// The first key of a binding, as text (for hints).
    pub fn key_of(&self, name: &str) -> String {
        self.bindings
            .iter()
            .find(|b| b.name == name)
            .and_then(|b| b.keys.first())
            .map(key_name)
            .unwrap_or_else(|| "unbound".into())
    }

    /// The help lines, grouped: (group, keys, description).
    pub fn help(&self) -> Vec<(&'static str, String, &'static str)> {
        let mut out = Vec::new();
        for g in GROUPS {
            for b in self.bindings.iter().filter(|b| b.group == g) {
                let keys: Vec<String> = b.keys.iter().map(key_name).collect();
                out.push((g, keys.join(" "), b.desc));
            }
        }
        out
    }
}

/// The tour editor's keys (fixed, as the prompt's are; the editor lists them): ↑↓ or k j move
/// the position, c or Enter writes the caption, p pauses, 1…9 and 0 toggle what it watches, d
/// deletes a step, K J move it, u undoes, t and D set title and description, r retakes the
/// session's steps, s saves, Esc (or W) closes; q and Ctrl+C quit as everywhere.
pub(super) fn author_key(k: KeyEvent) -> Option<Action> {
    use AuthorKey as K;
    let ctrl = k.modifiers.contains(KeyModifiers::CONTROL);
    let key = match k.code {
        KeyCode::Char('c') if ctrl => return Some(Action::QuitNow),
        KeyCode::Esc | KeyCode::Char('W') => return Some(Action::Cancel),
        KeyCode::Char('q') => return Some(Action::Quit),
        KeyCode::Up | KeyCode::Char('k') => K::Up,
        KeyCode::Down | KeyCode::Char('j') => K::Down,
        KeyCode::Enter | KeyCode::Char('c') => K::Caption,
        KeyCode::Char('p') => K::Pause,
        KeyCode::Char(d @ '0'..='9') => K::Watch((d as u8 - b'0' + 9) % 10),
        KeyCode::Char('d') | KeyCode::Delete => K::DeleteStep,
        KeyCode::Char('K') => K::MoveUp,
        KeyCode::Char('J') => K::MoveDown,
        KeyCode::Char('u') => K::Undo,
        KeyCode::Char('t') => K::Title,
        KeyCode::Char('D') => K::Description,
        KeyCode::Char('r') => K::Retake,
        KeyCode::Char('s') => K::Save,
        _ => return None,
    };
    Some(Action::Author(key))
}

fn same_key(a: &KeyEvent, b: &KeyEvent) -> bool {
    let strip = |k: &KeyEvent| {
        let mut m = k.modifiers & (KeyModifiers::CONTROL | KeyModifiers::ALT | KeyModifiers::SHIFT);
        // A typed character already carries its case; Shift is noise there.
        if matches!(k.code, KeyCode::Char(_)) {
            m.remove(KeyModifiers::SHIFT);
        }
        let code = k.code;
        (code, m)
    };
    strip(a) == strip(b)
}

/// Parses "a", "A", "?", "enter", "space", "ctrl+c", "f1", "left", …
pub(super) fn parse_key(s: &str) -> Result<KeyEvent, KeyError> {
    let mut mods = KeyModifiers::NONE;
    let mut rest = s;
    loop {
        let lower = rest.to_ascii_lowercase();
        if rest.len() > 1 && (lower.starts_with("ctrl+") || lower.starts_with("ctrl-")) {
            mods |= KeyModifiers::CONTROL;
            rest = &rest[5..];
        } else if rest.len() > 1 && (lower.starts_with("alt+") || lower.starts_with("alt-")) {
            mods |= KeyModifiers::ALT;
            rest = &rest[4..];
        } else {
            break;
        }
    }
    let lower = rest.to_ascii_lowercase();
    let code = match lower.as_str() {
        "enter" | "return" => KeyCode::Enter,
        "space" => KeyCode::Char(' '),
        "esc" | "escape" => KeyCode::Esc,
        "tab" => KeyCode::Tab,
        "backtab" | "shift+tab" => KeyCode::BackTab,
        "backspace" => KeyCode::Backspace,
        "left" => KeyCode::Left,
        "right" => KeyCode::Right,
        "up" => KeyCode::Up,
        "down" => KeyCode::Down,
        "home" => KeyCode::Home,
        "end" => KeyCode::End,
        "pgup" | "pageup" => KeyCode::PageUp,
        "pgdn" | "pagedown" => KeyCode::PageDown,
        "delete" | "del" => KeyCode::Delete,
        f if f.len() >= 2 && f.starts_with('f') && f[1..].parse::<u8>().is_ok() => {
            let n: u8 = f[1..].parse().unwrap_or(0);
            if !(1..=12).contains(&n) {
                return Err(KeyError::FunctionKey(s.to_string()));
            }
            KeyCode::F(n)
        }
        _ => {
            let mut ch = rest.chars();
            match (ch.next(), ch.next()) {
                (Some(c), None) => KeyCode::Char(c),
                _ => return Err(KeyError::NotAKey(s.to_string())),
            }
        }
    };
    Ok(KeyEvent::new(code, mods))
}

/// The text form of a key, the inverse of [`parse_key`].
pub(super) fn key_name(k: &KeyEvent) -> String {
    let base = match k.code {
        KeyCode::Enter => "enter".to_string(),
        KeyCode::Char(' ') => "space".into(),
        KeyCode::Esc => "esc".into(),
        KeyCode::Tab => "tab".into(),
        KeyCode::BackTab => "backtab".into(),
        KeyCode::Backspace => "backspace".into(),
        KeyCode::Left => "←".into(),
        KeyCode::Right => "→".into(),
        KeyCode::Up => "↑".into(),
        KeyCode::Down => "↓".into(),
        KeyCode::Home => "home".into(),
        KeyCode::End => "end".into(),
        KeyCode::PageUp => "pgup".into(),
        KeyCode::PageDown => "pgdn".into(),
        KeyCode::Delete => "del".into(),
        KeyCode::F(n) => format!("f{n}"),
        KeyCode::Char(c) => c.to_string(),
        _ => "?".into(),
    };
    let mut s = String::new();
    if k.modifiers.contains(KeyModifiers::CONTROL) {
        s.push_str("ctrl+");
    }
    if k.modifiers.contains(KeyModifiers::ALT) {
        s.push_str("alt+");
    }
    s + &base
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_unique_and_parse() {
        let km = Keymap::default();
        km.check_duplicates().unwrap();
        assert_eq!(
            km.lookup(Context::Main, KeyEvent::from(KeyCode::Char('a'))),
            Some(Action::Sim(Step::Avalanche))
        );
        let ctrl_c = KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL);
        assert_eq!(km.lookup(Context::Main, ctrl_c), Some(Action::QuitNow));
        // Shift on a typed capital is ignored.
        let cap = KeyEvent::new(KeyCode::Char('A'), KeyModifiers::SHIFT);
        assert_eq!(km.lookup(Context::Main, cap), Some(Action::PromptAmplitude));
        assert_eq!(
            km.lookup(Context::Main, KeyEvent::from(KeyCode::Char('Q'))),
            None
        );
    }

    #[test]
    fn in_a_prompt_every_key_types_but_esc_and_ctrl_c() {
        let km = Keymap::default();
        let k = |code| km.lookup(Context::Prompt, KeyEvent::from(code));
        // Keys bound on the main screen type themselves in a prompt.
        assert_eq!(k(KeyCode::Char('q')), Some(Action::Type(Typed::Char('q'))));
        assert_eq!(k(KeyCode::Char('?')), Some(Action::Type(Typed::Char('?'))));
        assert_eq!(k(KeyCode::Enter), Some(Action::Type(Typed::Enter)));
        assert_eq!(k(KeyCode::Backspace), Some(Action::Type(Typed::Backspace)));
        assert_eq!(k(KeyCode::Left), Some(Action::Type(Typed::Other)));
        assert_eq!(k(KeyCode::Esc), Some(Action::Cancel));
        let ctrl = |c| {
            km.lookup(
                Context::Prompt,
                KeyEvent::new(KeyCode::Char(c), KeyModifiers::CONTROL),
            )
        };
        assert_eq!(ctrl('c'), Some(Action::QuitNow));
        assert_eq!(ctrl('u'), Some(Action::Type(Typed::Clear)));
    }

    #[test]
    fn rebinding_and_errors() {
        let mut km = Keymap::default();
        km.rebind("avalanche", &["w".into()]).unwrap();
        assert_eq!(
            km.lookup(Context::Main, KeyEvent::from(KeyCode::Char('w'))),
            Some(Action::Sim(Step::Avalanche))
        );
        let e = km.rebind("avalanch", &["w".into()]).unwrap_err();
        assert!(matches!(e, KeymapError::NoSuchAction { .. }), "{e:?}");
        assert!(e.to_string().contains("did you mean \"avalanche\""), "{e}");
        let e = km.rebind("quit", &["ctrl+".into()]).unwrap_err();
        assert!(
            matches!(&e, KeymapError::Key { binding, source: KeyError::NotAKey(_) } if binding == "quit"),
            "{e:?}"
        );
        assert!(
            e.to_string()
                .starts_with("keys.quit: \"ctrl+\" is not a key"),
            "{e}"
        );
        assert_eq!(parse_key("f13"), Err(KeyError::FunctionKey("f13".into())));
        km.rebind("save", &["w".into()]).unwrap();
        let e = km.check_duplicates().unwrap_err();
        assert_eq!(
            e,
            KeymapError::Duplicate {
                key: "w".into(),
                first: "avalanche",
                second: "save"
            }
        );
        assert_eq!(
            e.to_string(),
            "keys: \"w\" is bound to both avalanche and save"
        );
    }

    #[test]
    fn key_names_round_trip() {
        for s in [
            "a",
            "A",
            "?",
            "enter",
            "space",
            "ctrl+c",
            "f1",
            "backspace",
            "home",
            "tab",
        ] {
            let k = parse_key(s).unwrap();
            assert_eq!(
                parse_key(&key_name(&k)).map(|x| same_key(&x, &k)),
                Ok(true),
                "{s}"
            );
        }
    }
}
