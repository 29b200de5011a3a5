//! The scenario picker: the shipped tours (compiled in, so the explorer finds them from any
//! folder) and the scenarios saved in the output folder.

use std::path::{Path, PathBuf};

use crate::scenario::Scenario;
use crate::scenario::file::ScenarioError;

/// The shipped teaching scenarios: (file name, RON text).
pub(super) const SHIPPED: &[(&str, &str)] = &[
    (
        "01-first-plastic-event.ron",
        include_str!("../../scenarios/01-first-plastic-event.ron"),
    ),
    (
        "02-elastic-limit-cycle.ron",
        include_str!("../../scenarios/02-elastic-limit-cycle.ron"),
    ),
    (
        "03-reversible-plasticity.ron",
        include_str!("../../scenarios/03-reversible-plasticity.ron"),
    ),
    (
        "04-multiperiodic-cycle.ron",
        include_str!("../../scenarios/04-multiperiodic-cycle.ron"),
    ),
    (
        "05-irreversibility.ron",
        include_str!("../../scenarios/05-irreversibility.ron"),
    ),
    (
        "06-amplitude-memory.ron",
        include_str!("../../scenarios/06-amplitude-memory.ron"),
    ),
    (
        "07-directional-memory.ron",
        include_str!("../../scenarios/07-directional-memory.ron"),
    ),
    (
        "08-multiple-memories.ron",
        include_str!("../../scenarios/08-multiple-memories.ron"),
    ),
    (
        "09-memory-lost.ron",
        include_str!("../../scenarios/09-memory-lost.ron"),
    ),
];

/// Most saved files listed.
const MAX_SAVED: usize = 200;

/// One line of the picker.
#[derive(Debug, Clone)]
pub struct Entry {
    /// File name (shipped) or path (saved).
    pub file: String,
    /// Where a saved one lives (None: shipped).
    pub path: Option<PathBuf>,
    /// The parsed scenario, or why it cannot be opened.
    pub scenario: Result<Scenario, ScenarioError>,
}

impl Entry {
    /// "title (N steps)" or the file name and its error.
    pub fn label(&self) -> String {
        match &self.scenario {
            Ok(sc) => format!(
                "{} · {} ({} steps)",
                self.file,
                if sc.name.is_empty() {
                    "untitled"
                } else {
                    sc.name.as_str()
                },
                sc.actions.len()
            ),
            Err(_) => format!("{} · cannot be opened", self.file),
        }
    }
}

/// The picker's state.
#[derive(Debug, Clone)]
pub struct Picker {
    /// Shipped first, then saved, by name.
    pub entries: Vec<Entry>,
    /// The highlighted line.
    pub selected: usize,
}

impl Picker {
    /// Lists the shipped scenarios and the `*.ron` files in `dir`.
    pub fn new(dir: &Path) -> Picker {
        let mut entries: Vec<Entry> = SHIPPED
            .iter()
            .map(|(f, text)| Entry {
                file: f.to_string(),
                path: None,
                scenario: Scenario::parse(text, f),
            })
            .collect();
        let mut saved: Vec<PathBuf> = std::fs::read_dir(dir)
            .map(|rd| {
                rd.filter_map(|e| e.ok().map(|e| e.path()))
                    .filter(|p| p.extension().is_some_and(|x| x == "ron") && p.is_file())
                    .collect()
            })
            .unwrap_or_default();
        saved.sort();
        entries.extend(saved.into_iter().take(MAX_SAVED).map(|p| Entry {
            file: p.display().to_string(),
            scenario: Scenario::load(&p),
            path: Some(p),
        }));
        Picker {
            entries,
            selected: 0,
        }
    }

    /// Moves the highlight by `d` lines: one line wraps around, a page (or Home, End) stops at
    /// the first or the last entry.
    pub fn step(&mut self, d: i32) {
        let n = self.entries.len().max(1) as i64;
        let to = self.selected as i64 + d as i64;
        self.selected = if d.abs() == 1 {
            to.rem_euclid(n)
        } else {
            to.clamp(0, n - 1)
        } as usize;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_scenarios_parse_and_saved_ones_are_listed() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().to_path_buf();
        std::fs::write(dir.join("mine.run.ron"), "(format_version: 1)").unwrap();
        std::fs::write(dir.join("broken.ron"), "(").unwrap();
        let p = Picker::new(&dir);
        assert_eq!(p.entries.len(), SHIPPED.len() + 2);
        for e in &p.entries[..SHIPPED.len()] {
            assert!(e.scenario.is_ok(), "{}: {:?}", e.file, e.scenario);
        }
        let broken = p
            .entries
            .iter()
            .find(|e| e.file.contains("broken"))
            .unwrap();
        assert!(broken.scenario.is_err());
        assert!(broken.label().contains("cannot be opened"));
    }

    #[test]
    fn a_line_wraps_and_end_and_home_stop_at_the_ends() {
        let tmp = tempfile::tempdir().unwrap();
        let mut p = Picker::new(tmp.path());
        let last = p.entries.len() - 1;
        p.step(-1);
        assert_eq!(p.selected, last, "up from the first wraps to the last");
        p.step(1);
        assert_eq!(p.selected, 0);
        p.step(10_000);
        assert_eq!(p.selected, last, "End (it used to wrap to 10000 mod n)");
        p.step(-10);
        assert_eq!(p.selected, 0);
    }
}
