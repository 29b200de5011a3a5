//! Tours written in the app. A component: the draft tour (a scenario: title, description, the
//! glass, its steps and captions), the position in it, the text being typed, and the keys while
//! the editor is open (`W` opens it). At any position a caption can be written (several lines),
//! told what to watch and whether to pause; steps can be deleted or moved; the title and the
//! description set. Saving replays the draft headless on a helper thread, writes its
//! checkpoints, and the file plays back like the shipped tours (and `qmep replay` verifies it).

use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, TryRecvError, channel};

use super::Effect;
use crate::scenario::replay::record_checkpoints;
use crate::scenario::{Caption, Scenario, Watch};
use crate::text::plural;
use crate::tui::action::{AuthorKey, Typed};

/// Longest caption text.
pub(super) const MAX_CAPTION: usize = 2000;
/// Longest title or description.
pub(super) const MAX_LINE: usize = 200;

/// What is being typed.
#[derive(Debug, Clone, PartialEq)]
pub enum Editing {
    /// The caption at the position (several lines: Enter starts a new one).
    Caption(String),
    /// The title.
    Title(String),
    /// The description.
    Description(String),
}

/// What a save's thread answers: the file, its steps and captions, or why not.
type SaveResult = Result<(PathBuf, usize, usize), String>;

/// A tour being saved on its helper thread.
#[derive(Debug)]
struct Saving {
    rx: Receiver<SaveResult>,
    /// The draft's edit count when the save began.
    edits: u64,
}

/// Edits of the draft `u` can take back.
const UNDO_DEPTH: usize = 50;

/// The tour editor.
#[derive(Debug, Default)]
pub struct Author {
    draft: Option<Scenario>,
    open: bool,
    pos: usize,
    editing: Option<Editing>,
    saving: Option<Saving>,
    /// The draft has changes no save has written.
    dirty: bool,
    /// The draft before each edit, newest last (`u` in the editor).
    before: Vec<Scenario>,
    /// Counts the draft's edits (a save clears `dirty` only if none came while it ran).
    edits: u64,
    /// Where the draft was last saved, and under which title's file name.
    saved_to: Option<(String, PathBuf)>,
}

impl Author {
    /// Whether the editor is open.
    pub fn is_open(&self) -> bool {
        self.open
    }

    /// Whether text is being typed (the keys then type).
    pub fn typing(&self) -> bool {
        self.open && self.editing.is_some()
    }

    /// The draft.
    pub fn draft(&self) -> Option<&Scenario> {
        self.draft.as_ref()
    }

    /// The position: captions at it are shown before step `pos + 1` runs.
    pub fn pos(&self) -> usize {
        self.pos
    }

    /// What is being typed.
    pub fn editing(&self) -> Option<&Editing> {
        self.editing.as_ref()
    }

    /// Whether a save is being written.
    pub fn saving(&self) -> bool {
        self.saving.is_some()
    }

    /// Whether the draft has changes no save has written.
    pub fn unsaved(&self) -> bool {
        self.dirty && self.draft.is_some()
    }

    /// Whether the draft was written to a file (by this session's last save).
    pub fn written(&self) -> bool {
        self.saved_to.is_some()
    }

    /// Edits `u` can take back.
    pub fn undo_depth(&self) -> usize {
        self.before.len()
    }

    /// Keeps the draft as it is before an edit, for `u`.
    fn remember(&mut self) {
        if let Some(d) = &self.draft {
            if self.before.len() == UNDO_DEPTH {
                self.before.remove(0);
            }
            self.before.push(d.clone());
        }
        self.touch();
    }

    /// Marks the draft changed.
    fn touch(&mut self) {
        self.dirty = true;
        self.edits += 1;
    }

    /// The caption at the position.
    pub fn caption(&self) -> Option<&Caption> {
        let d = self.draft.as_ref()?;
        d.captions.iter().find(|c| c.at == self.pos)
    }

    /// Opens the editor at `pos` on the draft, made from `from` (the tour or the session) when
    /// there is none. A draft on the same glass follows the session: steps the session has done
    /// beyond the draft's are added to it; a draft whose steps the session left is kept (`r`
    /// takes the session's). Says what it did.
    pub(super) fn open(&mut self, from: Scenario, pos: usize) -> Option<Effect> {
        self.open = true;
        self.editing = None;
        let say = match &mut self.draft {
            None => {
                self.draft = Some(from);
                None
            }
            Some(d) if d.setup() != from.setup() && self.dirty => Some(
                "the draft is of another glass and not saved: s saves it, r replaces its steps \
                 by this session's"
                    .to_string(),
            ),
            Some(d) if d.setup() != from.setup() => {
                *d = from;
                self.before.clear();
                self.saved_to = None;
                None
            }
            Some(d) if from.actions.starts_with(&d.actions) => {
                let added = from.actions.len() - d.actions.len();
                if added > 0 {
                    d.actions = from.actions;
                    d.checkpoints.clear();
                    self.dirty = true;
                    self.edits += 1;
                    Some(format!(
                        "the draft gained the session's {} since",
                        plural(added as u64, "new step")
                    ))
                } else {
                    None
                }
            }
            Some(d) if d.actions.starts_with(&from.actions) => None,
            Some(_) => Some(
                "the session has left the draft's steps: r takes the session's steps instead"
                    .to_string(),
            ),
        };
        let len = self.draft.as_ref().map_or(0, |d| d.actions.len());
        self.pos = pos.min(len);
        say.map(Effect::Say)
    }

    /// Takes new steps for the draft (the session's), keeping title, description and the
    /// captions that still have a step to stand before.
    pub(super) fn retake(&mut self, from: Scenario) -> Option<Effect> {
        self.draft.as_ref()?;
        self.remember();
        let d = self.draft.as_mut()?;
        let n = from.actions.len();
        d.params = from.params;
        d.seed = from.seed;
        d.preparation = from.preparation;
        d.protocol = from.protocol;
        d.actions = from.actions;
        d.checkpoints.clear();
        d.captions.retain(|c| c.at <= n);
        self.pos = self.pos.min(n);
        Some(Effect::Say(format!(
            "the draft now has the session's {n} steps"
        )))
    }

    /// Esc: finishes the text being typed (see [`Author::finish`]), or closes the editor (the
    /// draft stays for the next `W`).
    pub(super) fn cancel(&mut self) -> Option<Effect> {
        if self.editing.is_some() {
            return self.finish();
        }
        self.open = false;
        Some(Effect::Say(if self.unsaved() {
            "the draft is kept, not yet saved: W goes back to it".into()
        } else {
            "the draft is kept: W goes back to it".into()
        }))
    }

    /// A key typed while editing text: Enter starts a new caption line (in a title or
    /// description it finishes), Esc finishes (see [`Author::finish`]).
    pub(super) fn typed(&mut self, t: Typed) -> Option<Effect> {
        let e = self.editing.as_mut()?;
        let (text, max, multi) = match e {
            Editing::Caption(s) => (s, MAX_CAPTION, true),
            Editing::Title(s) | Editing::Description(s) => (s, MAX_LINE, false),
        };
        match t {
            Typed::Char(c) if c.is_control() => {}
            Typed::Char(_) if text.chars().count() >= max => {
                return Some(Effect::Say(format!("at most {max} characters")));
            }
            Typed::Char(c) => text.push(c),
            Typed::Backspace => {
                text.pop();
            }
            Typed::Clear => text.clear(),
            Typed::Enter if multi => text.push('\n'),
            Typed::Enter => return self.finish(),
            Typed::Other => {}
        }
        None
    }

    /// Esc while typing: the text is kept (an empty caption removes it).
    pub(super) fn finish(&mut self) -> Option<Effect> {
        let e = self.editing.take()?;
        let unchanged = match (&e, self.draft.as_ref()) {
            (Editing::Caption(t), Some(_)) => {
                self.caption().map(|c| c.text.as_str()) == Some(t.trim_end())
            }
            (Editing::Title(t), Some(d)) => d.name == t.trim(),
            (Editing::Description(t), Some(d)) => d.description == t.trim(),
            (_, None) => true,
        };
        if !unchanged {
            self.remember();
        }
        let pos = self.pos;
        let d = self.draft.as_mut()?;
        let say = match e {
            Editing::Caption(text) => {
                let text = text.trim_end().to_string();
                let old = d.captions.iter().position(|c| c.at == pos);
                match (old, text.is_empty()) {
                    (Some(i), true) => {
                        d.captions.remove(i);
                        format!("caption at step {pos} removed")
                    }
                    (None, true) => "no caption written".into(),
                    (Some(i), false) => {
                        d.captions[i].text = text;
                        format!("caption at step {pos} kept")
                    }
                    (None, false) => {
                        d.captions.push(Caption {
                            at: pos,
                            text,
                            pause: true,
                            watch: Vec::new(),
                        });
                        d.captions.sort_by_key(|c| c.at);
                        format!("caption at step {pos} written (it pauses the tour; p toggles)")
                    }
                }
            }
            Editing::Title(t) => {
                d.name = t.trim().to_string();
                format!("title: {}", d.name)
            }
            Editing::Description(t) => {
                d.description = t.trim().to_string();
                "description set".into()
            }
        };
        Some(Effect::Say(say))
    }

    /// The editor's keys.
    pub(super) fn key(&mut self, k: AuthorKey, out_dir: &Path) -> Option<Effect> {
        let len = self.draft.as_ref()?.actions.len();
        let has_caption = self.caption().is_some();
        match k {
            AuthorKey::Pause | AuthorKey::Watch(_) if has_caption => self.remember(),
            AuthorKey::DeleteStep if self.pos < len => self.remember(),
            AuthorKey::MoveUp if self.pos < len && self.pos > 0 => self.remember(),
            AuthorKey::MoveDown if self.pos + 1 < len => self.remember(),
            AuthorKey::Undo => {
                let Some(d) = self.before.pop() else {
                    return Some(Effect::Say("nothing to undo in the draft".into()));
                };
                self.draft = Some(d);
                self.touch();
                let len = self.draft.as_ref().map_or(0, |d| d.actions.len());
                self.pos = self.pos.min(len);
                return Some(Effect::Say(format!(
                    "undone ({} more possible)",
                    self.before.len()
                )));
            }
            _ => {}
        }
        let d = self.draft.as_mut()?;
        let say = |s: String| Some(Effect::Say(s));
        match k {
            AuthorKey::Open => {}
            AuthorKey::Up => self.pos = self.pos.saturating_sub(1),
            AuthorKey::Down => self.pos = (self.pos + 1).min(len),
            AuthorKey::Caption => {
                let text = self.caption().map(|c| c.text.clone()).unwrap_or_default();
                self.editing = Some(Editing::Caption(text));
            }
            AuthorKey::Title => self.editing = Some(Editing::Title(d.name.clone())),
            AuthorKey::Description => {
                self.editing = Some(Editing::Description(d.description.clone()))
            }
            AuthorKey::Pause => {
                let pos = self.pos;
                let Some(c) = d.captions.iter_mut().find(|c| c.at == pos) else {
                    return say("write a caption here first (c)".into());
                };
                c.pause = !c.pause;
                return say(if c.pause {
                    "the tour pauses at this caption".into()
                } else {
                    "the tour plays on past this caption (after its reading time)".into()
                });
            }
            AuthorKey::Watch(i) => {
                let pos = self.pos;
                let w = Watch::ALL.get(i as usize).copied()?;
                let Some(c) = d.captions.iter_mut().find(|c| c.at == pos) else {
                    return say("write a caption here first (c)".into());
                };
                return say(if let Some(j) = c.watch.iter().position(|x| *x == w) {
                    c.watch.remove(j);
                    format!("the caption no longer watches {}", w.name())
                } else {
                    c.watch.push(w);
                    c.watch
                        .sort_by_key(|x| Watch::ALL.iter().position(|y| y == x));
                    format!(
                        "the caption watches {}: the screen keeps it shown",
                        w.name()
                    )
                });
            }
            AuthorKey::DeleteStep => {
                if self.pos >= len {
                    return say("no step after the last position".into());
                }
                let gone = d.actions.remove(self.pos);
                d.checkpoints.clear();
                // Captions after the step move up with the steps they stand before; two that
                // meet keep the earlier one's place and join their texts.
                let pos = self.pos;
                for c in &mut d.captions {
                    if c.at > pos {
                        c.at -= 1;
                    }
                }
                merge_same_position(&mut d.captions);
                return say(format!("step {} ({}) deleted", pos + 1, gone.step.label()));
            }
            AuthorKey::MoveUp | AuthorKey::MoveDown => {
                let up = k == AuthorKey::MoveUp;
                let i = self.pos;
                if i >= len || (up && i == 0) || (!up && i + 1 >= len) {
                    return say("no step to swap it with".into());
                }
                let j = if up { i - 1 } else { i + 1 };
                d.actions.swap(i, j);
                d.checkpoints.clear();
                // A caption stands before its step and moves with it.
                for c in &mut d.captions {
                    if c.at == i {
                        c.at = j;
                    } else if c.at == j {
                        c.at = i;
                    }
                }
                d.captions.sort_by_key(|c| c.at);
                self.pos = j;
                return say(format!("step moved to {}", j + 1));
            }
            AuthorKey::Save => return self.save(out_dir),
            AuthorKey::Retake | AuthorKey::Undo => {}
        }
        None
    }

    /// Saves the draft as `<title>.tour.ron` in `out_dir` (the next free name; a draft saved
    /// before under the same title overwrites its file): replayed on a helper thread for its
    /// checkpoints, then written (temporary file, then rename).
    fn save(&mut self, out_dir: &Path) -> Option<Effect> {
        if self.saving.is_some() {
            return Some(Effect::Say("the tour is being saved already".into()));
        }
        let mut sc = self.draft.clone()?;
        if sc.name.trim().is_empty() {
            sc.name = "my tour".into();
        }
        let stem = slug(&sc.name);
        let again = self
            .saved_to
            .as_ref()
            .filter(|(s, p)| *s == stem && p.parent() == Some(out_dir))
            .map(|(_, p)| p.clone());
        let path = again.or_else(|| {
            (0..10_000)
                .map(|k| match k {
                    0 => out_dir.join(format!("{stem}.tour.ron")),
                    k => out_dir.join(format!("{stem}-{k:03}.tour.ron")),
                })
                .find(|p| !p.exists())
        })?;
        self.saved_to = Some((stem, path.clone()));
        let (tx, rx) = channel();
        let shown = path.clone();
        std::thread::spawn(move || {
            let r = record_checkpoints(&sc)
                .map_err(|e| e.to_string())
                .and_then(|(cps, _)| {
                    sc.checkpoints = cps;
                    sc.save(&path).map_err(|e| e.to_string())?;
                    Ok((path, sc.actions.len(), sc.captions.len()))
                });
            let _ = tx.send(r);
        });
        self.saving = Some(Saving {
            rx,
            edits: self.edits,
        });
        Some(Effect::Say(format!(
            "saving the tour to {} (replaying it for its checkpoints)…",
            shown.display()
        )))
    }

    /// The save's result, once its thread is done.
    pub(super) fn poll(&mut self) -> Option<Effect> {
        let r = match self.saving.as_ref()?.rx.try_recv() {
            Ok(r) => r,
            Err(TryRecvError::Empty) => return None,
            Err(TryRecvError::Disconnected) => Err("the save failed on its thread".into()),
        };
        Some(self.saved(r))
    }

    /// Waits for a save in progress (tests, headless use).
    pub fn wait(&mut self) -> Option<Effect> {
        let r = self.saving.as_ref()?.rx.recv();
        Some(self.saved(r.unwrap_or_else(|_| Err("the save failed on its thread".into()))))
    }

    fn saved(&mut self, r: SaveResult) -> Effect {
        let Some(s) = self.saving.take() else {
            return Effect::Say(String::new());
        };
        Effect::Say(match r {
            Ok((p, steps, caps)) => {
                // Edits made while it was written are still to be saved.
                if s.edits == self.edits {
                    self.dirty = false;
                }
                format!(
                    "saved the tour to {}: {}, {} (O opens it, qmep replay verifies it)",
                    p.display(),
                    plural(steps as u64, "step"),
                    plural(caps as u64, "caption"),
                )
            }
            Err(e) => {
                self.saved_to = None;
                format!("the tour could not be saved: {e}")
            }
        })
    }
}

/// Captions at one position become one (texts joined, pause if either paused, watches merged).
fn merge_same_position(captions: &mut Vec<Caption>) {
    captions.sort_by_key(|c| c.at);
    let mut out: Vec<Caption> = Vec::new();
    for c in captions.drain(..) {
        match out.last_mut() {
            Some(last) if last.at == c.at => {
                last.text = format!("{}\n{}", last.text, c.text);
                last.pause |= c.pause;
                for w in c.watch {
                    if !last.watch.contains(&w) {
                        last.watch.push(w);
                    }
                }
            }
            _ => out.push(c),
        }
    }
    *captions = out;
}

/// A file name from a title: letters and digits, dashes between words.
fn slug(title: &str) -> String {
    let s: String = title
        .chars()
        .map(|c| {
            if c.is_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect();
    let s = s
        .split('-')
        .filter(|p| !p.is_empty())
        .collect::<Vec<_>>()
        .join("-");
    if s.is_empty() {
        "tour".into()
    } else {
        s.chars().take(60).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slugs_and_merges() {
        assert_eq!(slug("My first tour: ε_T!"), "my-first-tour-ε-t");
        assert_eq!(slug("  "), "tour");
        let c = |at, t: &str| Caption {
            at,
            text: t.into(),
            pause: false,
            watch: vec![],
        };
        let mut v = vec![c(2, "b"), c(1, "a"), c(2, "c")];
        merge_same_position(&mut v);
        assert_eq!(v.len(), 2);
        assert_eq!(v[1].text, "b\nc");
    }
}
