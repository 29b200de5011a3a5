//! The figures of the paper as data, one file per figure (as `cli/` has one per subcommand): for
//! each, what an ensemble must measure, its default amplitudes, and how its panels (CSV + PNG) and
//! `summary.json` are built from an [`Outcome`]. `summary` holds what every summary carries,
//! `readouts` the read-out statistics and panels several figures share.
//!
//! Names follow the paper: fig2 (memory of the training amplitude: regimes, sequential and
//! parallel read-outs, d_min, ε_R^min), fig3 (read-out variance), fig4 (polarization, threshold
//! and strength distributions, the loop), fig5 (directional memory, RPM distances, mid-cycle
//! read-out), fig6 (Preisach prediction against simulation), s1 (V_max), s2 (sequential in/out
//! from T and T′), s3 (parallel from T̃), s4 (sequential mid-cycle read-out).

mod fig2;
mod fig3;
mod fig4;
mod fig5;
mod fig6;
mod memories;
mod readouts;
mod s1;
mod s2;
mod s3;
mod s4;
pub mod scorecard;
mod summary;

use std::path::Path;

use serde_json::{Value, json};

use super::{WriteError, write_json};
use crate::ensemble::experiment::{Needs, Outcome};

pub use summary::{class_fractions, headline, transitions};
// For the point-by-point reading of Fig. 2 (`report::live`).
pub(in crate::report) use readouts::{PAR_T_IN, SEQ_T_IN, minima};
pub(in crate::report) use summary::regimes;

/// One figure: its name, what it needs measured, its default training amplitudes (`quick` thins
/// them) and the writer of its panels, which returns the figure's own summary entries.
struct Figure {
    name: &'static str,
    needs: fn() -> Needs,
    amps: fn(bool) -> Vec<f64>,
    write: fn(&Outcome, &Path) -> Result<Value, WriteError>,
}

/// Every figure; [`NAMES`] lists their names in this order.
const FIGURES: [Figure; 9] = [
    fig2::FIGURE,
    fig3::FIGURE,
    fig4::FIGURE,
    fig5::FIGURE,
    fig6::FIGURE,
    s1::FIGURE,
    s2::FIGURE,
    s3::FIGURE,
    s4::FIGURE,
];

/// The figures beyond the paper: run by name, never by `all` (which is the paper's figures).
const BEYOND: [Figure; 1] = [memories::FIGURE];

/// The names of the figures beyond the paper, run by name and never by `all`.
pub const BEYOND_NAMES: [&str; BEYOND.len()] = [BEYOND[0].name];

/// The default second training amplitude ε₂ of the multiple-memory figure.
pub const MEMORIES_SECOND: f64 = memories::SECOND;

/// Every figure name of the paper, read off the table of figures (a figure added there is named
/// here by itself).
pub const NAMES: [&str; FIGURES.len()] = {
    let mut names = [""; FIGURES.len()];
    let mut k = 0;
    while k < FIGURES.len() {
        names[k] = FIGURES[k].name;
        k += 1;
    }
    names
};

fn figure(name: &str) -> Option<&'static Figure> {
    FIGURES.iter().chain(&BEYOND).find(|f| f.name == name)
}

/// The training amplitudes of the figures against ε_T: the paper's grid (`quick`: a coarser one).
fn full_range(quick: bool) -> Vec<f64> {
    if quick {
        vec![
            0.015, 0.02, 0.025, 0.03, 0.04, 0.05, 0.06, 0.065, 0.07, 0.075, 0.08, 0.09, 0.1, 0.11,
            0.12,
        ]
    } else {
        vec![
            0.015, 0.0175, 0.02, 0.0225, 0.025, 0.0275, 0.03, 0.035, 0.04, 0.045, 0.05, 0.055,
            0.06, 0.0625, 0.065, 0.0675, 0.07, 0.0725, 0.075, 0.08, 0.085, 0.09, 0.1, 0.11, 0.12,
        ]
    }
}

/// The training amplitudes of the directional-memory figures (Fig. 5, S2 to S4).
fn directional(_quick: bool) -> Vec<f64> {
    vec![0.02, 0.03, 0.04, 0.05, 0.06]
}

/// What figure `name` needs measured; None for an unknown name.
pub fn needs(name: &str) -> Option<Needs> {
    figure(name).map(|f| (f.needs)())
}

/// Default training amplitudes of figure `name` (the paper's; `quick` thins them; none for an
/// unknown name).
pub fn default_amps(name: &str, quick: bool) -> Vec<f64> {
    figure(name).map(|f| (f.amps)(quick)).unwrap_or_default()
}

/// Default read-out amplitudes ε_R.
pub fn default_readout_amps(quick: bool) -> Vec<f64> {
    let (step, n) = if quick { (0.005, 24) } else { (0.0025, 48) };
    (1..=n)
        .map(|k| (k as f64 * step * 1e6).round() / 1e6)
        .collect()
}

/// Writes figure `name` from `o` into `dir`; returns the summary (also written as summary.json).
pub fn write_figure(name: &str, o: &Outcome, dir: &Path) -> Result<Value, WriteError> {
    let Some(f) = figure(name) else {
        return Err(WriteError {
            path: dir.to_path_buf(),
            stage: "choosing the figure",
            source: std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!("unknown figure {name}"),
            ),
        });
    };
    let mut summary = headline(o);
    let extra = (f.write)(o, dir)?;
    if let (Value::Object(m), Value::Object(e)) = (&mut summary, extra) {
        m.insert("figure".into(), json!(name));
        m.extend(e);
    }
    write_json(&dir.join("summary.json"), &summary)?;
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ensemble::Shard;
    use crate::ensemble::experiment::{ExperimentSpec, run_experiment};
    use crate::model::{ModelParams, Preparation};

    #[test]
    fn every_figure_writes_its_panels_and_summary() {
        let mut needs = Needs::default();
        for n in NAMES {
            needs = needs.union(&super::needs(n).unwrap());
        }
        let cfg = ExperimentSpec {
            params: ModelParams::with_size(8),
            prep: Preparation::POORLY_AGED,
            seed: 5,
            realizations: 4,
            cycles: 100,
            amps: vec![0.02, 0.04],
            readout_amps: vec![0.01, 0.02, 0.03, 0.04, 0.05],
            readout_at_eps_t: false,
            alternate: None,
            t_state: crate::protocol::TState::Entry,
            needs,
        };
        let o = run_experiment(&cfg, Shard::WHOLE, &()).unwrap();
        let d = tempfile::tempdir().unwrap();
        for n in NAMES {
            let dir = d.path().join(n);
            std::fs::create_dir_all(&dir).unwrap();
            let s = write_figure(n, &o, &dir).unwrap();
            assert!(s["eps_hys"].get("value").is_some() && s["sigma_ini"]["mean"].is_number());
            let files: Vec<String> = std::fs::read_dir(&dir)
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect();
            // Every panel is a CSV with its PNG; the composite `{n}.png` (the paper's layout)
            // has no CSV of its own.
            let csv = files.iter().filter(|f| f.ends_with(".csv")).count();
            let png = files.iter().filter(|f| f.ends_with(".png")).count();
            let composite = files.contains(&format!("{n}.png")) as usize;
            assert!(csv >= 1 && csv + composite == png, "{n}: {files:?}");
            for f in files.iter().filter(|f| f.ends_with(".csv")) {
                let png = f.replace(".csv", ".png");
                assert!(files.contains(&png), "{n}: {f} has no {png}");
            }
            assert!(files.contains(&"summary.json".to_string()));
            for f in files.iter().filter(|f| f.ends_with(".csv")) {
                let txt = std::fs::read_to_string(dir.join(f)).unwrap();
                assert!(txt.lines().count() > 1, "{n}/{f} has no data");
            }
        }
        assert!(write_figure("fig9", &o, d.path()).is_err());
    }

    #[test]
    fn the_multiple_memory_figure_writes_its_panels_and_verdicts() {
        let cfg = ExperimentSpec {
            params: ModelParams::with_size(8),
            prep: Preparation::POORLY_AGED,
            seed: 5,
            realizations: 4,
            cycles: 100,
            amps: vec![0.02, 0.04],
            readout_amps: vec![0.01, 0.02, 0.03, 0.04, 0.05],
            readout_at_eps_t: true,
            alternate: Some(0.015),
            t_state: crate::protocol::TState::Budget,
            needs: needs("memories").unwrap(),
        };
        let o = run_experiment(&cfg, Shard::WHOLE, &()).unwrap();
        // ε₂ is read out on every curve, though it is not on the grid.
        assert!(
            o.records[0].amps[1].readouts[0]
                .iter()
                .any(|p| (p.amp - 0.015).abs() < 1e-7)
        );
        let d = tempfile::tempdir().unwrap();
        let s = write_figure("memories", &o, d.path()).unwrap();
        assert_eq!(s["eps_2"], 0.015);
        for k in ["sequential", "parallel"] {
            let v = s[k].as_array().unwrap();
            assert_eq!(v.len(), 2, "{k}");
            assert!(v.iter().all(|e| e["verdict"].is_string()), "{k}");
        }
        for f in [
            "memories.png",
            "memoriesA_sequential.csv",
            "memoriesC_dips.png",
        ] {
            assert!(d.path().join(f).exists(), "{f}");
        }
        assert!(!NAMES.contains(&"memories"), "`all` is the paper's figures");
        assert_eq!(BEYOND_NAMES, ["memories"]);
    }

    #[test]
    fn every_figure_has_a_name_of_its_own() {
        let mut names = NAMES.to_vec();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), FIGURES.len());
        assert_eq!(NAMES[0], "fig2");
    }

    #[test]
    fn readout_grid_and_needs() {
        let g = default_readout_amps(true);
        assert_eq!((g[0], *g.last().unwrap()), (0.005, 0.12));
        assert!(needs("fig5").unwrap().rpm);
        assert!(needs("nope").is_none());
    }
}
