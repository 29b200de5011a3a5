//! "Export what you see", for slides: every panel's data as CSV (the ε_T sweep's too, once one
//! ran), a PNG of the current view drawn with plotters, and the screen as plain text and as ANSI
//! colour, in a new numbered folder.
//!
//! The explorer takes a [`Snapshot`] of what it needs (quick: copies of a few vectors) and
//! writes the files on a helper thread, so the screen does not wait for the PNG encoder.

mod ansi;
mod csv;
mod png;

use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, TryRecvError, channel};

use ratatui::buffer::Buffer;

use super::app::{App, Field, View};
use super::data::field_data;
use super::heatmap::FieldData;
use super::theme::Theme;
use crate::graph::{Preview, What, preview};
use crate::model::Lattice;
use crate::report::live::Reading;
use crate::session::{AvalancheRecord, LoopPoint, Readout};

pub(super) use ansi::ansi_text;

/// Why an export failed.
#[derive(Debug, thiserror::Error)]
pub(super) enum ExportError {
    /// Its folder could not be made.
    #[error("cannot create {}: {source}", path.display())]
    Create {
        /// The folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A file could not be written.
    #[error(transparent)]
    Write(#[from] crate::io::WriteError),
    /// Every export-NNN name is taken.
    #[error("no free export-NNN folder name in {}", .0.display())]
    NoFreeName(PathBuf),
    /// The writing thread could not start.
    #[error("cannot start the export: {0}")]
    Thread(std::io::Error),
    /// The writing thread ended without an answer (it panicked).
    #[error("the export thread stopped")]
    Stopped,
}

/// Everything an export writes, copied out of the explorer.
#[derive(Debug, Clone)]
pub(super) struct Snapshot {
    /// The folder to create.
    pub dir: PathBuf,
    /// Lattice side.
    pub n: usize,
    /// Every map field.
    pub fields: Vec<(Field, FieldData)>,
    /// The field on screen.
    pub shown: Field,
    /// Colours of the map.
    pub theme: Theme,
    /// The lower panel on screen.
    pub view: View,
    /// Title of the session (scenario name).
    pub title: String,
    /// The sample, in words.
    pub sample: String,
    /// The stress–strain curve.
    pub curve: Vec<LoopPoint>,
    /// Completed cycles.
    pub cycle: u64,
    /// ε_T.
    pub amplitude: f64,
    /// σ⁺, σ⁻, x⁺, x⁻ per cell.
    pub thresholds: [Vec<f64>; 4],
    /// Weibull (κ, λ).
    pub weibull: (f64, f64),
    /// Read-outs.
    pub readouts: Vec<Readout>,
    /// Finished avalanches.
    pub avalanches: Vec<AvalancheRecord>,
    /// The what-if preview of the cursor cell, if it could be computed.
    pub what_if: Option<Preview>,
    /// The lattice and cursor cell of a what-if preview the panel had not computed yet: the
    /// export thread computes it ([`Snapshot::complete`]), not the event loop.
    pub what_if_todo: Option<(Lattice, usize)>,
    /// What the ε_T sweep (`E`) has found, if one ran.
    pub sweep: Option<Reading>,
    /// The last drawn screen.
    pub screen: Option<Buffer>,
}

impl Snapshot {
    /// Copies what the export needs from the explorer.
    pub(super) fn of(app: &App, dir: PathBuf) -> Snapshot {
        let s = app.session();
        let lat = s.lattice();
        let n2 = lat.cells();
        let p = lat.params();
        Snapshot {
            dir,
            n: lat.size(),
            fields: Field::ALL
                .iter()
                .map(|f| (*f, field_data(app, *f)))
                .collect(),
            shown: app.look().field(),
            theme: *app.theme(),
            // The plot on screen: on a one-plot screen, the one `v` picked.
            view: match (app.look().one_plot(), app.look().present_view()) {
                (true, Some(v)) => v,
                _ => app.look().view(),
            },
            title: app.title().to_string(),
            sample: super::view::sample_text(app),
            curve: s.curve().to_vec(),
            cycle: s.cycle(),
            amplitude: s.protocol().amplitude,
            thresholds: [
                (0..n2).map(|i| lat.sigma_plus(i)).collect(),
                (0..n2).map(|i| lat.sigma_minus(i)).collect(),
                (0..n2).map(|i| lat.x_plus(i)).collect(),
                (0..n2).map(|i| lat.x_minus(i)).collect(),
            ],
            weibull: (p.kappa, p.lambda),
            readouts: s.readouts().to_vec(),
            avalanches: s.avalanches().to_vec(),
            what_if: super::graph_panel::what_if(app)
                .and_then(|r| r.as_ref().ok())
                .cloned(),
            what_if_todo: super::graph_panel::what_if_pending(app).then(|| {
                let (x, y) = app.look().cursor();
                (lat.clone(), y * lat.size() + x)
            }),
            sweep: app.sweep().reading().cloned(),
            screen: app.last_screen(),
        }
    }

    /// Computes what the explorer left to the export thread: the what-if preview and its map.
    pub(super) fn complete(mut self) -> Snapshot {
        if let Some((lat, cell)) = self.what_if_todo.take()
            && let Ok(p) = preview(&lat, What::Trigger { cell, dir: 0 })
        {
            let mut v = vec![0.0; lat.cells()];
            for s in &p.slips {
                v[s.cell] += 1.0;
            }
            for (f, d) in &mut self.fields {
                if *f == Field::WhatIf {
                    *d = FieldData::new(self.n, std::mem::take(&mut v), f.signed());
                }
            }
            self.what_if = Some(p);
        }
        self
    }

    /// Writes every file into `self.dir` (which must not exist yet); returns the folder.
    pub(super) fn write(&self) -> Result<PathBuf, ExportError> {
        std::fs::create_dir_all(&self.dir).map_err(|source| ExportError::Create {
            path: self.dir.clone(),
            source,
        })?;
        let put =
            |name: &str, text: &str| crate::io::write_atomic(&self.dir.join(name), text.as_bytes());
        put("lattice.csv", &csv::lattice(self))?;
        put("loop.csv", &csv::curve(self))?;
        put("histograms.csv", &csv::histograms(self))?;
        put("distances.csv", &csv::distances(self))?;
        put("avalanches.csv", &csv::avalanches(self))?;
        put("what_if.csv", &csv::what_if(self))?;
        if self.sweep.is_some() {
            put("sweep.csv", &csv::sweep(self))?;
            put("sweep_transitions.csv", &csv::sweep_transitions(self))?;
        }
        if let Some(b) = &self.screen {
            put("screen.txt", &super::run::buffer_text(b))?;
            put("screen.ans", &ansi_text(b))?;
        }
        png::draw(self, &self.dir.join("view.png"))?;
        Ok(self.dir.clone())
    }
}

/// The next free `export-NNN` folder under `out`.
pub(super) fn next_dir(out: &Path) -> Result<PathBuf, ExportError> {
    (1..10_000)
        .map(|k| out.join(format!("export-{k:03}")))
        .find(|p| !p.exists())
        .ok_or_else(|| ExportError::NoFreeName(out.to_path_buf()))
}

/// An export being written on a helper thread.
#[derive(Debug)]
pub(super) struct ExportJob {
    rx: Receiver<Result<PathBuf, ExportError>>,
    /// Where it writes.
    pub dir: PathBuf,
}

impl ExportJob {
    /// Takes the snapshot now and writes it on a thread.
    pub(super) fn start(app: &App) -> Result<ExportJob, ExportError> {
        let dir = next_dir(app.out_dir())?;
        // Reserve the name at once, so a second export does not pick it too.
        std::fs::create_dir_all(&dir).map_err(|source| ExportError::Create {
            path: dir.clone(),
            source,
        })?;
        let snap = Snapshot::of(app, dir.clone());
        let (tx, rx) = channel();
        std::thread::Builder::new()
            .name("qmep-export".into())
            .spawn(move || {
                let _ = tx.send(snap.complete().write());
            })
            .map_err(ExportError::Thread)?;
        Ok(ExportJob { rx, dir })
    }

    /// The result, once the thread has finished.
    pub(super) fn poll(&self) -> Option<Result<PathBuf, ExportError>> {
        match self.rx.try_recv() {
            Ok(r) => Some(r),
            Err(TryRecvError::Empty) => None,
            Err(TryRecvError::Disconnected) => Some(Err(ExportError::Stopped)),
        }
    }

    /// Waits for the result (tests, quitting).
    pub(super) fn wait(self) -> Result<PathBuf, ExportError> {
        self.rx.recv().unwrap_or(Err(ExportError::Stopped))
    }
}
