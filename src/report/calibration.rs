//! A calibration sweep (`qmep figure calibration`): every model variant trained at every
//! amplitude of a grid, each through its own journal, and ε_hys, ε_irr and σ_ini tabulated per
//! variant in `calibration.md`, `calibration.csv` and `summary.json`. The three files are
//! rewritten after every variant, so a long sweep leaves its finished rows behind; a variant's
//! journal is removed once its row is written.

use std::path::PathBuf;

use serde_json::{Value, json};

use super::figures::{class_fractions, headline};
use super::run::{FigureError, sweep};
use super::{write_atomic, write_csv, write_json};
use crate::ensemble::Progress;
use crate::ensemble::experiment::ExperimentSpec;
use crate::io::Interrupt;

/// The training amplitudes of a sweep when none are given: both transitions of the default
/// model at 16 × 16, finer around them.
pub const DEFAULT_AMPS: [f64; 18] = [
    0.0175, 0.02, 0.0225, 0.025, 0.0275, 0.03, 0.055, 0.06, 0.0625, 0.065, 0.0675, 0.07, 0.0725,
    0.075, 0.08, 0.09, 0.1, 0.11,
];

/// The variants a sweep runs when none are given (the first sweep of docs/calibration.md).
pub const DEFAULT_VARIANTS: &str =
    "strength=physical;strength=1.3;strength=1.5;strength=1.5,prep=aged:1.5";

/// The header of `calibration.csv`.
const CSV_HEADER: [&str; 8] = [
    "variant",
    "sigma_ini",
    "eps_hys",
    "eps_hys_lo",
    "eps_hys_hi",
    "eps_irr",
    "eps_irr_lo",
    "eps_irr_hi",
];

/// One sweep: its variants, resolved before anything runs, and where its files go.
#[derive(Debug, Clone)]
pub struct Calibration {
    /// Each variant as the user wrote it (its row's label) with its experiment, which trains
    /// only (no read-outs).
    pub variants: Vec<(String, ExperimentSpec)>,
    /// The output directory (created if needed): the three tables and the journals.
    pub out: PathBuf,
    /// Discard the journals of earlier, interrupted runs of the same variants first.
    pub fresh: bool,
}

/// The tables of a sweep so far.
#[derive(Debug, Default)]
struct Tables {
    rows: Vec<Vec<String>>,
    variants: Vec<Value>,
    md: String,
}

/// A number to four decimals, or "—" when there is none (a crossing outside the grid).
fn four(v: &Value) -> String {
    v.as_f64()
        .map(|x| format!("{x:.4}"))
        .unwrap_or_else(|| "—".into())
}

impl Calibration {
    /// Runs every variant in turn through [`sweep`], reporting to `progress` and stopping at
    /// `stop` as a figure run does (a rerun resumes from the journals), and notes each variant
    /// and the run's notes to `note`. Returns the Markdown table of every variant.
    pub fn run(
        &self,
        progress: &dyn Progress,
        stop: &Interrupt,
        note: &dyn Fn(&str),
    ) -> Result<String, FigureError> {
        let mut t = Tables {
            md: "| variant | σ_ini | ε_hys [95% CI] | ε_irr [95% CI] | wall s |\n\
                 |---|---|---|---|---|\n"
                .into(),
            ..Tables::default()
        };
        sweep(
            "calibration",
            &self.variants,
            &self.out,
            self.fresh,
            progress,
            stop,
            note,
            &|spec, c| {
                note(&format!(
                    "calibration variant {spec}: {} realizations, {} cycles",
                    c.realizations, c.cycles
                ))
            },
            |spec, o| {
                let h = headline(&o);
                let ci = |k: &str| {
                    format!(
                        "{} [{}, {}]",
                        four(&h[k]["value"]),
                        four(&h[k]["ci95"][0]),
                        four(&h[k]["ci95"][1])
                    )
                };
                t.md.push_str(&format!(
                    "| {spec} | {:.4} ± {:.4} | {} | {} | {:.0} |\n",
                    h["sigma_ini"]["mean"].as_f64().unwrap_or(f64::NAN),
                    h["sigma_ini"]["sem"].as_f64().unwrap_or(f64::NAN),
                    ci("eps_hys"),
                    ci("eps_irr"),
                    o.seconds
                ));
                t.rows.push(vec![
                    spec.to_string(),
                    four(&h["sigma_ini"]["mean"]),
                    four(&h["eps_hys"]["value"]),
                    four(&h["eps_hys"]["ci95"][0]),
                    four(&h["eps_hys"]["ci95"][1]),
                    four(&h["eps_irr"]["value"]),
                    four(&h["eps_irr"]["ci95"][0]),
                    four(&h["eps_irr"]["ci95"][1]),
                ]);
                t.variants.push(
                    json!({"variant": spec, "headline": h, "fractions": class_fractions(&o)}),
                );
                self.write(&t)
            },
        )?;
        Ok(t.md)
    }

    /// Writes the three tables of the variants done so far.
    fn write(&self, t: &Tables) -> Result<(), FigureError> {
        let out = &self.out;
        write_csv(&out.join("calibration.csv"), &CSV_HEADER, &t.rows)
            .map_err(FigureError::Write)?;
        write_json(
            &out.join("summary.json"),
            &json!({"paper": {"eps_hys": 0.025, "eps_irr": 0.0689, "sigma_ini": 0.112},
                    "variants": t.variants}),
        )
        .map_err(FigureError::Write)?;
        write_atomic(&out.join("calibration.md"), t.md.as_bytes()).map_err(FigureError::Write)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ensemble::experiment::Needs;
    use crate::model::{ModelParams, Preparation, Strength};

    fn config(strength: Strength) -> ExperimentSpec {
        let mut params = ModelParams::with_size(8);
        params.kernel.strength = strength;
        ExperimentSpec {
            params,
            prep: Preparation::POORLY_AGED,
            seed: 3,
            realizations: 3,
            cycles: 50,
            amps: vec![0.02, 0.05],
            readout_amps: Vec::new(),
            readout_at_eps_t: false,
            alternate: None,
            t_state: crate::protocol::TState::Entry,
            needs: Needs::default(),
        }
    }

    #[test]
    fn a_sweep_writes_a_row_per_variant_and_leaves_no_journal() {
        let d = tempfile::tempdir().unwrap();
        let sweep = Calibration {
            variants: vec![
                ("strength=physical".into(), config(Strength::Physical)),
                ("strength=1.3".into(), config(Strength::Factor(1.3))),
            ],
            out: d.path().to_path_buf(),
            fresh: false,
        };
        let notes = std::cell::RefCell::new(Vec::new());
        let md = sweep
            .run(&(), &Interrupt::detached(), &|m| {
                notes.borrow_mut().push(m.to_string())
            })
            .unwrap();
        assert_eq!(md.lines().count(), 4, "{md}");
        assert!(md.contains("| strength=1.3 | 0."), "{md}");
        let csv = std::fs::read_to_string(d.path().join("calibration.csv")).unwrap();
        assert_eq!(csv.lines().count(), 3, "{csv}");
        let summary: Value =
            serde_json::from_str(&std::fs::read_to_string(d.path().join("summary.json")).unwrap())
                .unwrap();
        assert_eq!(summary["variants"].as_array().unwrap().len(), 2);
        assert_eq!(
            std::fs::read_to_string(d.path().join("calibration.md")).unwrap(),
            md
        );
        let left: Vec<_> = std::fs::read_dir(d.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".jsonl"))
            .collect();
        assert!(left.is_empty(), "journals left: {left:?}");
        assert!(notes.borrow()[0].starts_with("calibration variant strength=physical"));
    }
}
