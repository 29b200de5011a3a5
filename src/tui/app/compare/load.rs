//! Glass B from a saved scenario: `O` in compare mode, or `C` on a tour saved in compare mode.
//! Its steps are replayed in time slices beside the screen (as a tour's state is rebuilt), so a
//! long one does not freeze it; `esc` stops the build. The glass arrives at its last step, and
//! the message says whether it matches the file's last checkpoint.

use std::time::Duration;

use super::super::{App, Effect, View};
use super::{Compare, Glass, Pair, Parked};
use crate::scenario::Scenario;
use crate::session::{Rebuild, Session};
use crate::text::plural;

/// Glass B being built from a saved scenario, in time slices beside the screen.
#[derive(Debug)]
pub(super) struct Loading {
    rebuild: Rebuild,
    /// The scenario's title.
    name: String,
    /// The state hash the file records after its last step, if it does.
    end_hash: Option<String>,
}

impl Compare {
    /// Glass B being built from a saved scenario: its title and (steps done, steps in all).
    pub fn loading(&self) -> Option<(&str, (usize, usize))> {
        self.loading
            .as_ref()
            .map(|l| (l.name.as_str(), l.rebuild.progress()))
    }
}

impl App {
    /// Builds glass B from a saved scenario (its steps replayed in time slices, `esc` stops
    /// it): beside the session when compare mode is closed, in place of B when it is open.
    pub(in crate::tui::app) fn load_b(&mut self, sc: Scenario, name: String) -> Effect {
        if let Some(e) = self.compare_busy() {
            return e;
        }
        if self.compare.focus() == Some(Glass::B) {
            self.swap_glasses();
        }
        self.play.stop();
        let n = sc.actions.len();
        let end_hash = sc
            .checkpoints
            .iter()
            .find(|c| c.after == n)
            .map(|c| c.hash.to_lowercase());
        let say = format!(
            "building {name} ({}) beside the session… {} stops",
            plural(n as u64, "step"),
            self.keymap.key_of("cancel")
        );
        self.compare.loading = Some(Loading {
            rebuild: Rebuild::new(sc.setup(), sc.actions, None),
            name,
            end_hash,
        });
        Effect::Say(say)
    }

    /// Works on glass B's build; what to say when it ended.
    pub(in crate::tui::app) fn work_loading(&mut self, budget: Duration) -> Option<String> {
        let l = self.compare.loading.as_mut()?;
        match l.rebuild.work(budget) {
            Ok(false) => None,
            Ok(true) => {
                let l = self.compare.loading.take()?;
                let b = l.rebuild.into_session()?;
                let check = match &l.end_hash {
                    Some(h) if *h == format!("{:016x}", b.state_hash()) => {
                        " (it matches the file's last checkpoint)"
                    }
                    Some(_) => {
                        " (it does NOT match the file's last checkpoint: qmep replay says more)"
                    }
                    None => "",
                };
                let say = format!(
                    "glass B is {} at cycle {}{check}; the keys drive A, {} drives B",
                    l.name,
                    b.cycle(),
                    self.keymap.key_of("compare-focus")
                );
                self.install_b(b);
                Some(say)
            }
            Err(e) => {
                let l = self.compare.loading.take()?;
                Some(format!("cannot build {}: {e}", l.name))
            }
        }
    }

    /// Esc while glass B is being built: stops it; what to say, if it was.
    pub(in crate::tui::app) fn cancel_loading(&mut self) -> Option<String> {
        let l = self.compare.loading.take()?;
        Some(format!(
            "stopped building {}; {}",
            l.name,
            if self.compare.is_open() {
                "glass B is as it was"
            } else {
                "not comparing"
            }
        ))
    }

    /// Puts `b` in as glass B (parked: the keys drive A), opening compare mode if it is closed.
    fn install_b(&mut self, b: Session) {
        let b_mark = (b.log().len(), b.state_hash());
        let parked = Parked {
            stress_mark: b.lattice().stresses(),
            session: b,
            future: None,
            before: None,
        };
        match &mut self.compare.pair {
            Some(p) => {
                p.parked = parked;
                p.b_mark = b_mark;
            }
            None => {
                self.play.stop();
                self.compare.pair = Some(Pair {
                    parked,
                    focus: Glass::A,
                    lockstep: false,
                    b_mark,
                });
                self.edits += 1;
                self.look.show_lower(View::Distances);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::app;
    use super::*;
    use crate::session::Step;
    use crate::tui::action::Action;

    #[test]
    fn a_saved_scenario_becomes_glass_b_at_its_last_step_and_esc_stops_the_build() {
        let mut a = app();
        // The saved one: the same glass trained at 0.05, recorded with its checkpoints.
        let mut other = Session::new(*a.session().setup()).unwrap();
        other.run(Step::SetAmplitude(0.05)).unwrap();
        other.run(Step::Cycles(4)).unwrap();
        let sc = Scenario::record(&other, "trained at 0.05", "", Vec::new());
        a.update(Action::Compare);
        let e = a.load_b(sc.clone(), "\"trained at 0.05\"".into());
        assert!(
            matches!(&e, Effect::Say(s) if s.contains("building")),
            "{e:?}"
        );
        assert!(a.running() && a.compare().loading().is_some());
        // Nothing swaps while it builds.
        a.update(Action::CompareFocus);
        assert_eq!(a.compare().focus(), Some(Glass::A));
        a.settle();
        assert!(a.compare().loading().is_none());
        assert_eq!(a.glass(Glass::B).state_hash(), other.state_hash());
        assert_eq!(a.glass(Glass::B).cycle(), 4);
        assert!(
            a.status().contains("matches the file's last checkpoint"),
            "{}",
            a.status()
        );
        assert!(!a.b_unsaved(), "B is what the file has");
        // Esc stops a build, and B stays as it was.
        let _ = a.load_b(Scenario::new(*a.session().setup()), "empty".into());
        a.update(Action::Cancel);
        assert!(a.compare().loading().is_none(), "{}", a.status());
        assert!(a.status().contains("stopped building"), "{}", a.status());
        assert_eq!(a.glass(Glass::B).cycle(), 4);
    }
}
