//! Files: opening a scenario (from the picker or the command line) as a tour, saving the session
//! as a scenario, and exports written on a helper thread.

use std::path::PathBuf;

use super::tour::Tour;
use super::{App, Effect, Glass};
use crate::scenario::Scenario;
use crate::session::{Rebuild, SessionError};
use crate::text::plural;
use crate::tui::action::AuthorKey;
use crate::tui::export::ExportJob;
use crate::tui::picker::Picker;

impl App {
    pub(super) fn set_tour(&mut self, scenario: Scenario) {
        self.title = if scenario.name.is_empty() {
            "scenario".into()
        } else {
            scenario.name.clone()
        };
        self.status = format!(
            "tour of {}: {} next step, {} plays, {} lists the keys",
            plural(scenario.actions.len() as u64, "step"),
            self.keymap.key_of("tour-next"),
            self.keymap.key_of("play"),
            self.keymap.key_of("help")
        );
        if scenario.compare.is_some() {
            self.status = format!(
                "{} · saved in compare mode: {} puts its glass B beside",
                self.status,
                self.keymap.key_of("compare")
            );
        }
        self.tour = Some(Tour::new(scenario, self.edits));
    }

    /// Opens a scenario as a tour in place of the current session. Its glass is prepared on a
    /// helper thread (see [`Rebuild`]), so a large one does not freeze the screen; settings out
    /// of range are refused at once.
    pub(super) fn open_scenario(&mut self, scenario: Scenario, source: Option<PathBuf>) {
        let setup = scenario.setup();
        let checked = setup
            .params
            .runnable()
            .and_then(|()| setup.preparation.validate())
            .map_err(SessionError::from)
            .and_then(|()| {
                setup
                    .protocol
                    .validate("protocol.", setup.params.scale())
                    .map_err(SessionError::from)
            });
        if let Err(e) = checked {
            self.status = format!("cannot open the scenario: {e}");
            return;
        }
        self.stop_everything();
        self.look.reset_map();
        // It becomes the tour when its glass is ready; until then (and if Esc stops it) the
        // session and tour on screen stay as they are.
        let name = if scenario.name.is_empty() {
            "scenario"
        } else {
            scenario.name.as_str()
        };
        self.jobs.rebuild_note = format!("opened \"{name}\"");
        self.status = format!("opening \"{name}\"…");
        self.jobs.opening = Some((scenario, source));
        self.jobs.rebuild = Some(Rebuild::new(setup, Vec::new(), Some(0)));
    }

    /// `O`: opens the picker, or closes it.
    pub(super) fn toggle_picker(&mut self) {
        self.picker = match self.picker {
            Some(_) => None,
            None => Some(Picker::new(&self.opts.out_dir)),
        };
        if self.picker.is_some() && self.compare.is_open() {
            self.status = "choose the scenario for glass B: enter builds it at its last step, \
                           in place of B"
                .into();
        }
    }

    /// Enter in the picker: opens the chosen scenario.
    pub(super) fn confirm_picker(&mut self) {
        let Some(p) = self.picker.take() else { return };
        let Some(e) = p.entries.get(p.selected) else {
            return;
        };
        match &e.scenario {
            // In compare mode the chosen scenario becomes glass B, at its last step.
            Ok(sc) if self.compare.is_open() => {
                let name = format!("\"{}\"", sc.name);
                if let Effect::Say(s) = self.load_b(sc.clone(), name) {
                    self.status = s;
                }
            }
            Ok(sc) => self.open_scenario(sc.clone(), e.path.clone()),
            Err(err) => {
                self.status = format!("cannot open {}: {err}", e.file);
                self.picker = Some(p);
            }
        }
    }

    /// The tour editor's keys that need more than the editor: `W` opens it on the tour (when
    /// the session follows one) or on the session, `r` takes the session's steps.
    pub(super) fn author_key(&mut self, k: AuthorKey) -> Option<Effect> {
        match k {
            AuthorKey::Open => {
                let (from, pos) = match &self.tour {
                    Some(t) if self.on_tour() => (t.scenario.clone(), t.pos),
                    _ => {
                        let sc = self.session_draft();
                        let n = sc.actions.len();
                        (sc, n)
                    }
                };
                self.author.open(from, pos).or_else(|| {
                    Some(Effect::Say(
                        "writing a tour: c writes the caption at the position, s saves; esc \
                         closes (the draft stays)"
                            .into(),
                    ))
                })
            }
            AuthorKey::Retake => {
                let from = self.session_draft();
                self.author.retake(from)
            }
            k => self.author.key(k, &self.opts.out_dir),
        }
    }

    /// The session as a draft tour: its glass and steps, no captions, no checkpoints (a save
    /// records them).
    fn session_draft(&self) -> Scenario {
        let mut sc = Scenario::record(&self.session, "", "", Vec::new());
        sc.checkpoints.clear();
        sc
    }

    /// `x`: starts writing an export on a helper thread.
    pub(super) fn start_export(&mut self) {
        if self.jobs.export.is_some() {
            self.status = "an export is being written already".into();
            return;
        }
        match ExportJob::start(self) {
            Ok(j) => {
                self.status = format!("exporting to {}…", j.dir.display());
                self.jobs.export = Some(j);
            }
            Err(e) => self.status = format!("export failed: {e}"),
        }
    }

    /// Says where a finished export went.
    pub(super) fn poll_export(&mut self) {
        if let Some(r) = self.jobs.export.as_ref().and_then(|j| j.poll()) {
            self.jobs.export = None;
            self.status = match r {
                Ok(dir) => format!(
                    "exported to {}: CSV of every panel, view.png, screen.txt and screen.ans",
                    dir.display()
                ),
                Err(e) => format!("export failed: {e}"),
            };
        }
    }

    /// `s`: saves the session as a scenario beside the others (`NAME-001.run.ron`, …).
    pub(super) fn save(&mut self) {
        // A tour being written for these steps lends its captions, title and description.
        // In compare mode the file's glass is A, and B goes beside it.
        let a = self.glass(Glass::A);
        let draft = self
            .author
            .draft()
            .filter(|d| d.setup() == *a.setup() && a.log().starts_with(&d.actions));
        let mut title = self.title.clone();
        let (captions, desc) = match (&self.tour, draft) {
            (_, Some(d)) => {
                if !d.name.is_empty() {
                    title = d.name.clone();
                }
                (d.captions.clone(), d.description.clone())
            }
            (Some(t), None) if self.on_tour() => {
                (t.scenario.captions.clone(), t.scenario.description.clone())
            }
            (Some(t), None) => (
                Vec::new(),
                format!("a detour from the tour \"{}\"", t.scenario.name),
            ),
            (None, None) => (Vec::new(), "recorded in the qmep explorer".into()),
        };
        let mut sc = Scenario::record(a, &title, &desc, captions);
        if self.compare.is_open() {
            let b = self.glass(Glass::B);
            let what = format!("glass B, compared with \"{title}\" in the qmep explorer");
            sc.compare = Some(Box::new(Scenario::record(b, "glass B", &what, Vec::new())));
        }
        let saved = (a.log().len(), a.state_hash());
        let stem = self
            .source
            .as_ref()
            .and_then(|p| p.file_stem())
            .map(|s| s.to_string_lossy().trim_end_matches(".run").to_string())
            .unwrap_or_else(|| "session".into());
        let out = &self.opts.out_dir;
        let path = (1..10_000)
            .map(|k| out.join(format!("{stem}-{k:03}.run.ron")))
            .find(|p| !p.exists())
            .unwrap_or_else(|| out.join(format!("{stem}.run.ron")));
        match sc.save(&path) {
            Ok(()) => {
                self.saved = Some(saved);
                self.compare_saved();
                let b = sc
                    .compare
                    .as_ref()
                    .map(|b| format!(" and glass B's {}", plural(b.actions.len() as u64, "step")))
                    .unwrap_or_default();
                self.status = format!(
                    "saved {}{b} to {} (qmep replay checks it)",
                    plural(sc.actions.len() as u64, "step"),
                    path.display()
                )
            }
            Err(e) => self.status = format!("save failed: {e}"),
        }
    }
}
