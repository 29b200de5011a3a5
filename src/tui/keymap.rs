//! The data-driven keymap: every binding has a name (for the TOML config), keys, a description
//! (for the `?` help and the hint bar) and a group. Nothing else decides what a key does.

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

use super::action::Action;
use crate::scenario::Step;

/// Where a key is pressed: the main screen or the help popup.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Context {
    /// The panels.
    Main,
    /// The help popup is open.
    Help,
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
    /// Shown in the hint bar.
    pub hint: bool,
}

/// The default table, one binding a row: config name, action, keys, help group, description,
/// and whether the hint bar shows it.
type Row = (
    &'static str,
    Action,
    &'static [&'static str],
    &'static str,
    &'static str,
    bool,
);

use Action as A;
use Step as S;

#[rustfmt::skip]
const DEFAULTS: &[Row] = &[
    ("slip",              A::Sim(S::Slip),            &["e", "."],         "step",     "one plastic event (slip)", false),
    ("avalanche",         A::Sim(S::Avalanche),       &["a", "enter"],     "step",     "one whole avalanche", true),
    ("quarter",           A::Sim(S::Quarter),         &["1"],              "step",     "quarter cycle (to ±ε_T or 0)", false),
    ("half",              A::Sim(S::Half),            &["2"],              "step",     "half cycle", false),
    ("cycle",             A::Sim(S::Cycle),           &["3"],              "step",     "full cycle", true),
    ("until-limit-cycle", A::Sim(S::UntilLimitCycle), &["t"],              "step",     "train until a limit cycle", true),
    ("readout",           A::Sim(S::Readout),         &["r"],              "step",     "parallel read-out from here", true),
    ("play",              A::TogglePlay,              &["space"],          "step",     "play / pause (a tour, if open)", true),
    ("tour-next",         A::TourNext,                &["n"],              "step",     "next step of the guided tour", false),
    ("faster",            A::Faster,                  &[">"],              "step",     "play faster", false),
    ("slower",            A::Slower,                  &["<"],              "step",     "play slower", false),
    ("cancel",            A::Cancel,                  &["esc"],            "step",     "cancel a running step, close popup", false),
    ("step-back",         A::StepBack,                &["backspace", "u"], "time",     "step back one avalanche", true),
    ("rewind",            A::RewindStart,             &["home"],           "time",     "rewind to the prepared glass", false),
    ("jump",              A::PromptJump,              &["g"],              "time",     "jump to cycle number…", false),
    ("amplitude-up",      A::AmplitudeUp,             &["]"],              "protocol", "training amplitude ε_T up", false),
    ("amplitude-down",    A::AmplitudeDown,           &["["],              "protocol", "training amplitude ε_T down", false),
    ("amplitude",         A::PromptAmplitude,         &["A"],              "protocol", "set ε_T exactly…", false),
    ("phase",             A::FlipPhase,               &["p"],              "protocol", "flip cycle phase (±ε_T first)", false),
    ("readout-up",        A::ReadoutUp,               &["}"],              "protocol", "read-out range up", false),
    ("readout-down",      A::ReadoutDown,             &["{"],              "protocol", "read-out range down", false),
    ("readout-range",     A::PromptReadout,           &["R"],              "protocol", "set read-out range: max points…", false),
    ("readout-phase",     A::FlipReadoutPhase,        &["P"],              "protocol", "flip read-out phase (in/out)", false),
    ("pin",               A::Sim(S::PinReference),    &["b"],              "protocol", "pin this state as Δℓ reference", false),
    ("next-field",        A::NextField,               &["f", "tab"],       "view",     "next lattice field", true),
    ("prev-field",        A::PrevField,               &["F", "backtab"],   "view",     "previous lattice field", false),
    ("next-view",         A::NextView,                &["v"],              "view",     "lower panel: hist / distances / log", true),
    ("preisach",          A::TogglePreisach,          &["o"],              "view",     "Preisach prediction on the distances on/off", false),
    ("left",              A::Move(-1, 0),             &["left", "h"],      "view",     "cursor left", false),
    ("right",             A::Move(1, 0),              &["right", "l"],     "view",     "cursor right", false),
    ("up",                A::Move(0, -1),             &["up", "k"],        "view",     "cursor up", false),
    ("down",              A::Move(0, 1),              &["down", "j"],      "view",     "cursor down", false),
    ("zoom-in",           A::ZoomIn,                  &["+", "="],         "view",     "zoom in", false),
    ("zoom-out",          A::ZoomOut,                 &["-"],              "view",     "zoom out", false),
    ("zoom-fit",          A::ZoomFit,                 &["0"],              "view",     "zoom to fit", false),
    ("palette",           A::NextPalette,             &["c"],              "view",     "next colour map", false),
    ("mouse",             A::ToggleMouse,             &["m"],              "view",     "mouse on/off (off: select text)", false),
    ("export",            A::Export,                  &["x"],              "file",     "export panels (CSV) + screen text", true),
    ("save",              A::Save,                    &["s"],              "file",     "save the session as a scenario", true),
    ("help",              A::ToggleHelp,              &["?", "f1"],        "app",      "this help", true),
    ("quit",              A::Quit,                    &["q", "ctrl+c"],    "app",      "quit", true),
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
            .map(|&(name, action, keys, group, desc, hint)| Binding {
                name,
                action,
                keys: keys
                    .iter()
                    .map(|k| parse_key(k).expect("default keys parse"))
                    .collect(),
                desc,
                group,
                hint,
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
    pub fn rebind(&mut self, name: &str, keys: &[String]) -> Result<(), String> {
        let parsed = keys
            .iter()
            .map(|k| parse_key(k).map_err(|e| format!("keys.{name}: {e}")))
            .collect::<Result<Vec<_>, _>>()?;
        let b = self
            .bindings
            .iter_mut()
            .find(|b| b.name == name)
            .ok_or_else(|| {
                let hint = crate::config::did_you_mean(name, &Keymap::names());
                format!("keys.{name}: there is no such action{hint}")
            })?;
        b.keys = parsed;
        Ok(())
    }

    /// Checks that no key is bound twice.
    pub fn check_duplicates(&self) -> Result<(), String> {
        for (i, a) in self.bindings.iter().enumerate() {
            for b in &self.bindings[i + 1..] {
                for k in &a.keys {
                    if b.keys.iter().any(|x| same_key(x, k)) {
                        return Err(format!(
                            "keys: \"{}\" is bound to both {} and {}",
                            key_name(k),
                            a.name,
                            b.name
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// The action for a key in a context.
    pub fn lookup(&self, ctx: Context, k: KeyEvent) -> Option<Action> {
        let a = self
            .bindings
            .iter()
            .find(|b| b.keys.iter().any(|x| same_key(x, &k)))?
            .action;
        match ctx {
            Context::Main => Some(a),
            // In the help only closing, quitting and scrolling mean something.
            Context::Help => match a {
                Action::ToggleHelp | Action::Cancel | Action::Quit => Some(a),
                _ => Some(Action::ToggleHelp),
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

    /// The hint-bar entries: (keys, description) of the bindings marked as hints.
    pub fn hints(&self) -> Vec<(String, &'static str)> {
        self.bindings
            .iter()
            .filter(|b| b.hint && !b.keys.is_empty())
            .map(|b| (key_name(&b.keys[0]), short(b.name)))
            .collect()
    }

    /// The help lines, grouped: (group, keys, description).
    pub fn help(&self) -> Vec<(&'static str, String, &'static str)> {
        let mut out = Vec::new();
        for g in ["step", "time", "protocol", "view", "file", "app"] {
            for b in self.bindings.iter().filter(|b| b.group == g) {
                let keys: Vec<String> = b.keys.iter().map(key_name).collect();
                out.push((g, keys.join(" "), b.desc));
            }
        }
        out
    }
}

fn short(name: &'static str) -> &'static str {
    match name {
        "until-limit-cycle" => "train",
        "next-field" => "field",
        "next-view" => "panel",
        "step-back" => "back",
        other => other,
    }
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
pub fn parse_key(s: &str) -> Result<KeyEvent, String> {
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
                return Err(format!("\"{s}\": function keys go from f1 to f12"));
            }
            KeyCode::F(n)
        }
        _ => {
            let mut ch = rest.chars();
            match (ch.next(), ch.next()) {
                (Some(c), None) => KeyCode::Char(c),
                _ => {
                    return Err(format!(
                        "\"{s}\" is not a key: write a single character, a name (enter, space, esc, tab, backspace, left, f1…) or a chord like ctrl+x"
                    ));
                }
            }
        }
    };
    Ok(KeyEvent::new(code, mods))
}

/// The text form of a key, the inverse of [`parse_key`].
pub fn key_name(k: &KeyEvent) -> String {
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
        assert_eq!(km.lookup(Context::Main, ctrl_c), Some(Action::Quit));
        // Shift on a typed capital is ignored.
        let cap = KeyEvent::new(KeyCode::Char('A'), KeyModifiers::SHIFT);
        assert_eq!(km.lookup(Context::Main, cap), Some(Action::PromptAmplitude));
        assert_eq!(
            km.lookup(Context::Main, KeyEvent::from(KeyCode::Char('Z'))),
            None
        );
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
        assert!(e.contains("did you mean \"avalanche\""), "{e}");
        let e = km.rebind("quit", &["ctrl+".into()]).unwrap_err();
        assert!(e.contains("keys.quit"), "{e}");
        km.rebind("save", &["w".into()]).unwrap();
        let e = km.check_duplicates().unwrap_err();
        assert!(e.contains("avalanche") && e.contains("save"), "{e}");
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
