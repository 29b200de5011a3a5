//! What a step of a `Glass` did: its slips, the avalanches it settled and the cells that slipped,
//! and the [`Observer`] that collects them while the engine runs.

use numpy::PyArray1;
use pyo3::prelude::*;

use qmep::io::state::Visited;
use qmep::model::{Avalanche, Observer, SlipEvent};

/// What one step of a Glass did (`slip`, `avalanche`, `drive_to`, `cycle`).
///
/// Attributes:
///     slips: slips made by the step.
///     avalanches: sizes (slips) of the avalanches the step settled, in order (int64 array).
///     cells: the cell of every slip, in order (int64 array of indices y·N + x; a cell that
///         slipped k times appears k times; `numpy.unique(events.cells)` are the cells involved).
///     directions: the direction of every slip, +1 forward or −1 backward (int8 array).
///     trigger: the cell that started the avalanche (`slip`, `avalanche`), or None.
///     strain: the applied strain after the step.
///     settled: whether the glass is stable after the step (False only after a `slip` that left
///         an avalanche open).
#[pyclass(module = "qmep", frozen)]
pub struct Events {
    pub slips: u64,
    pub sizes: Vec<u64>,
    pub cells: Vec<u32>,
    pub dirs: Vec<i8>,
    pub trigger: Option<usize>,
    pub strain: f64,
    pub settled: bool,
}

#[pymethods]
impl Events {
    /// Slips made by the step.
    #[getter]
    fn slips(&self) -> u64 {
        self.slips
    }

    /// Sizes of the avalanches the step settled, in order.
    #[getter]
    fn avalanches<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_iter(py, self.sizes.iter().map(|&s| s as i64))
    }

    /// The cell (y·N + x) of every slip, in order.
    #[getter]
    fn cells<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_iter(py, self.cells.iter().map(|&c| c as i64))
    }

    /// The direction of every slip (+1 forward, −1 backward), in order.
    #[getter]
    fn directions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i8>> {
        PyArray1::from_slice(py, &self.dirs)
    }

    /// The cell that started the avalanche, or None.
    #[getter]
    fn trigger(&self) -> Option<usize> {
        self.trigger
    }

    /// The applied strain after the step.
    #[getter]
    fn strain(&self) -> f64 {
        self.strain
    }

    /// Whether the glass is stable after the step.
    #[getter]
    fn settled(&self) -> bool {
        self.settled
    }

    fn __repr__(&self) -> String {
        let trig = self
            .trigger
            .map(|t| format!(", trigger={t}"))
            .unwrap_or_default();
        format!(
            "Events(slips={}, avalanches={}{trig}, strain={}, settled={})",
            self.slips,
            self.sizes.len(),
            self.strain,
            if self.settled { "True" } else { "False" }
        )
    }
}

/// Watches the engine for a Glass: the branches visited (for its state document) and, for the
/// step in progress, the cells that slipped and the avalanches that settled.
pub struct Watch<'a> {
    pub visited: &'a mut Visited,
    pub cells: Vec<u32>,
    pub dirs: Vec<i8>,
    pub sizes: Vec<u64>,
}

impl<'a> Watch<'a> {
    /// A watch that adds to `visited`.
    pub fn new(visited: &'a mut Visited) -> Watch<'a> {
        Watch {
            visited,
            cells: Vec::new(),
            dirs: Vec::new(),
            sizes: Vec::new(),
        }
    }
}

/// What a [`Watch`] collected: the cell and direction of every slip, the avalanche sizes.
pub type Parts = (Vec<u32>, Vec<i8>, Vec<u64>);

impl Watch<'_> {
    /// What was collected (ending the borrow of the visited branches).
    pub fn into_parts(self) -> Parts {
        (self.cells, self.dirs, self.sizes)
    }
}

impl Observer for Watch<'_> {
    #[inline]
    fn slip(&mut self, e: &SlipEvent) {
        self.visited.slip(e);
        self.cells.push(e.cell as u32);
        self.dirs.push(e.dir);
    }

    fn avalanche(&mut self, a: &Avalanche) {
        self.sizes.push(a.slips);
    }
}
