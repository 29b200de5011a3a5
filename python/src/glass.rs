//! `qmep.Glass`: one prepared realization, stepped slip by slip, avalanche by avalanche, or
//! driven and cycled, with its fields as numpy arrays.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use qmep::io::Format;
use qmep::io::state::{self, Training, Visited};
use qmep::model::{Advance, Lattice, ModelError, Physics, PrepReport, Preparation, prepare};
use qmep::protocol::{CycleDriver, LightTick, Phase, check_amplitude, train};

use crate::args::{Seed, lib_err, model_args, py_err};
use crate::events::{Events, Parts, Watch};

/// One prepared realization of the QMEP lattice (an N × N glass), to step, drive and read.
///
/// ``Glass(size=16, seed=1, preset=None, prep=None, **model)`` prepares the glass exactly as
/// ``qmep state --size SIZE --seed SEED ...`` does. The keywords are the command line's model
/// flags without their dashes, with the same defaults: ``preset`` (None: the command line's
/// default, ``paper``), ``prep`` (None or ``"pa"``: the preset's poorly aged glass; ``"fresh"``,
/// ``"aged:SWEEPS[:RELAX]"``, ``"law:AGE[:SWEEPS[:RELAX]]"``, ``"cut:CUT[:SWEEPS[:RELAX]]"``,
/// ``"thermal:T:PREP"``), and in ``model``: ``kappa``, ``lambda_`` (or ``"lambda"``), ``eta``,
/// ``strength`` (``"physical"``, ``"full-release"`` or a number), ``discretization``
/// (``"cont"``, ``"sin"``), ``bulk`` (``"incompressible"`` or a finite K/μ > 0;
/// ``float("inf")`` is refused, as ``--bulk inf`` is), ``rule`` (``"sequential"``,
/// ``"synchronous"``, ``"hybrid"``), ``avalanche_cap``, ``branch_cap``. ``qmep.CHOICES`` lists
/// the words. The model is resolved by the library's ``ModelSpec::resolve``, as the command
/// line resolves it. A bad value raises ValueError with the command line's message, an unknown
/// keyword TypeError.
///
/// The fields (``ell``, ``stress``, ``sigma_plus``, ``sigma_minus``, ``x_plus``, ``x_minus``)
/// are read-only (N, N) numpy arrays, row y, column x: snapshots of the glass when read.
/// The steps (``slip``, ``avalanche``, ``drive_to``, ``cycle``) return an ``Events``.
#[pyclass(module = "qmep")]
#[derive(Clone)]
pub struct Glass {
    lat: Lattice,
    visited: Visited,
    seed: u64,
    prep: Preparation,
    report: PrepReport,
    training: Training,
    /// The avalanche a `slip` left open: the slip count when it began and its trigger cell.
    open: Option<(u64, usize)>,
}

/// ±1 from a Python direction.
fn direction(d: i64) -> PyResult<i8> {
    match d {
        1 => Ok(1),
        -1 => Ok(-1),
        _ => Err(PyValueError::new_err(format!(
            "invalid direction {d}: expected +1 (strain rising) or -1 (strain falling)"
        ))),
    }
}

/// A read-only (N, N) array of `v`.
fn grid<'py, T: numpy::Element>(
    py: Python<'py>,
    n: usize,
    v: Vec<T>,
) -> PyResult<Bound<'py, PyArray2<T>>> {
    let a = Array2::from_shape_vec((n, n), v)
        .map_err(|e| PyValueError::new_err(e.to_string()))?
        .into_pyarray(py);
    a.readwrite().make_nonwriteable();
    Ok(a)
}

/// Parses JSON text into Python objects (with Python's own parser, so every float round-trips).
pub fn json_value<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

impl Glass {
    /// The strain the engine may drive to in direction `dir` when no limit is given: just inside
    /// its range (an avalanche always comes long before).
    fn far(&self, dir: i8) -> i64 {
        let sc = self.lat.scale();
        sc.strain_to_fixed(dir as f64 * 0.999 * sc.max_strain())
    }

    /// The strain an avalanche in direction `dir` may go to: `limit` if given (checked), else
    /// [`Glass::far`].
    fn avalanche_target(&self, dir: i8, direction: i64, limit: Option<f64>) -> PyResult<i64> {
        let Some(eps) = limit else {
            return Ok(self.far(dir));
        };
        self.lat
            .params()
            .check_strain("limit", eps)
            .map_err(lib_err)?;
        let s = self.lat.strain();
        if (dir > 0 && eps < s) || (dir < 0 && eps > s) {
            return Err(PyValueError::new_err(format!(
                "invalid limit {eps}: the strain is {s} and direction={direction:+} moves it {} \
                 (give a limit on that side, or the other direction)",
                if dir > 0 { "up" } else { "down" }
            )));
        }
        Ok(self.lat.scale().strain_to_fixed(eps))
    }

    /// One avalanche toward `target` (engine units), or the end of the one a `slip` left open:
    /// what was watched, and the trigger cell (None when the target came first).
    #[inline]
    fn one_avalanche(&mut self, target: i64) -> PyResult<(Parts, Option<usize>)> {
        let slips0 = self.lat.slips();
        let mut w = Watch::new(&mut self.visited);
        if let Some((start, trig)) = self.open {
            self.lat.relax(&mut w).map_err(lib_err)?;
            w.sizes.push(self.lat.slips() - start);
            self.open = None;
            return Ok((w.into_parts(), Some(trig)));
        }
        match self.lat.advance(target, &mut w).map_err(lib_err)? {
            Advance::Reached => Ok((w.into_parts(), None)),
            Advance::Triggered(j) => {
                if let Err(e) = self.lat.relax(&mut w) {
                    self.open = (!self.lat.is_stable()).then_some((slips0, j));
                    return Err(lib_err(e));
                }
                w.sizes.push(self.lat.slips() - slips0);
                Ok((w.into_parts(), Some(j)))
            }
        }
    }

    /// Ends an avalanche a `slip` left open (relaxes it), adding its size to `w`.
    fn close_open(
        &mut self,
        sizes: &mut Vec<u64>,
        cells: &mut Watch<'_>,
    ) -> Result<(), ModelError> {
        if let Some((start, _)) = self.open {
            self.lat.relax(cells)?;
            sizes.push(self.lat.slips() - start);
            self.open = None;
        }
        Ok(())
    }
}

/// The Events of a step of `lat` that began at slip count `slips0`.
fn events(
    lat: &Lattice,
    settled: bool,
    parts: Parts,
    slips0: u64,
    trigger: Option<usize>,
) -> Events {
    let (cells, dirs, sizes) = parts;
    Events {
        slips: lat.slips() - slips0,
        sizes,
        cells,
        dirs,
        trigger,
        strain: lat.strain(),
        settled,
    }
}

#[pymethods]
impl Glass {
    #[new]
    #[pyo3(
        signature = (size=16, seed=Seed(1), *, preset=None, prep=None, **model),
        text_signature = "(size=16, seed=1, *, preset=None, prep=None, **model)"
    )]
    fn new(
        py: Python<'_>,
        size: i64,
        seed: Seed,
        preset: Option<String>,
        prep: Option<String>,
        model: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Glass> {
        let seed = seed.0;
        let m = model_args("Glass", size, preset, prep, model, &[])?;
        let params = m.params().map_err(py_err)?;
        let prep = m.preparation().map_err(py_err)?;
        let (lat, report) = py
            .detach(|| Physics::new(params).and_then(|phys| prepare(&phys, seed, prep)))
            .map_err(lib_err)?;
        let visited = Visited::new(&lat);
        Ok(Glass {
            lat,
            visited,
            seed,
            prep,
            report,
            training: Training::default(),
            open: None,
        })
    }

    /// Lattice side N.
    #[getter]
    fn size(&self) -> usize {
        self.lat.size()
    }

    /// Landscape seed.
    #[getter]
    fn seed(&self) -> u64 {
        self.seed
    }

    /// Branch index ℓ of every cell: int32, (N, N).
    #[getter]
    fn ell<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i32>>> {
        grid(py, self.lat.size(), self.lat.configuration().to_vec())
    }

    /// Local stress σ_i at the current strain: float64, (N, N).
    #[getter]
    fn stress<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        grid(py, self.lat.size(), self.lat.stresses())
    }

    /// Forward threshold σ⁺ of each cell's current branch: float64, (N, N).
    #[getter]
    fn sigma_plus<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let v = (0..self.lat.cells())
            .map(|i| self.lat.sigma_plus(i))
            .collect();
        grid(py, self.lat.size(), v)
    }

    /// Backward threshold σ⁻ (a magnitude) of each cell's current branch: float64, (N, N).
    #[getter]
    fn sigma_minus<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let v = (0..self.lat.cells())
            .map(|i| self.lat.sigma_minus(i))
            .collect();
        grid(py, self.lat.size(), v)
    }

    /// Forward plastic strength x⁺ = σ⁺ − σ: float64, (N, N).
    #[getter]
    fn x_plus<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let v = (0..self.lat.cells()).map(|i| self.lat.x_plus(i)).collect();
        grid(py, self.lat.size(), v)
    }

    /// Backward plastic strength x⁻ = σ⁻ + σ: float64, (N, N).
    #[getter]
    fn x_minus<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let v = (0..self.lat.cells()).map(|i| self.lat.x_minus(i)).collect();
        grid(py, self.lat.size(), v)
    }

    /// Applied strain ε.
    #[getter]
    fn strain(&self) -> f64 {
        self.lat.strain()
    }

    /// Macroscopic stress Σ, the mean of the local stresses.
    #[getter]
    fn macro_stress(&self) -> f64 {
        self.lat.macro_stress()
    }

    /// Slips since preparation.
    #[getter]
    fn slips(&self) -> u64 {
        self.lat.slips()
    }

    /// Configuration hash of ℓ (an int; `f"{h:016x}"` is the `hash` of `qmep train --json`).
    #[getter]
    fn state_hash(&self) -> u64 {
        self.lat.hash()
    }

    /// Whether every cell is within its thresholds (False while a `slip` left an avalanche open).
    #[getter]
    fn is_stable(&self) -> bool {
        self.lat.is_stable()
    }

    /// The strain interval (ε⁻, ε⁺) within which the current configuration is stable.
    #[getter]
    fn stability_interval(&self) -> (f64, f64) {
        self.lat.stability_interval()
    }

    /// The model parameters in force, as in the `params` of a state document (a dict).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = serde_json::to_string(self.lat.params())
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        json_value(py, &text)
    }

    /// One slip. If an avalanche is open (a previous `slip` left the glass unstable), its next
    /// relaxation step (one slip under the sequential rule, one sweep under the synchronous);
    /// otherwise the strain moves in `direction` (+1 up, −1 down) to the next instability and
    /// the trigger cell slips. Returns an Events; `settled` says whether the avalanche is over.
    #[pyo3(signature = (direction=1))]
    fn slip(&mut self, direction: i64) -> PyResult<Events> {
        let dir = self::direction(direction)?;
        let slips0 = self.lat.slips();
        let far = self.far(dir);
        let mut w = Watch::new(&mut self.visited);
        let trigger = match self.open {
            Some((start, trig)) => {
                self.lat.relax_step(&mut w).map_err(lib_err)?;
                if self.lat.is_stable() {
                    w.sizes.push(self.lat.slips() - start);
                    self.open = None;
                }
                Some(trig)
            }
            None => match self.lat.advance(far, &mut w).map_err(lib_err)? {
                Advance::Reached => None,
                Advance::Triggered(j) => {
                    if self.lat.is_stable() {
                        w.sizes.push(1);
                    } else {
                        self.open = Some((slips0, j));
                    }
                    Some(j)
                }
            },
        };
        Ok(events(
            &self.lat,
            self.open.is_none(),
            w.into_parts(),
            slips0,
            trigger,
        ))
    }

    /// One avalanche: the strain moves in `direction` (+1 up, −1 down) to the next instability,
    /// not beyond `limit` if given, and the avalanche it triggers relaxes at that strain. If a
    /// `slip` left an avalanche open, that one is finished instead. With no instability before
    /// `limit`, the strain stops at `limit` and no slip happens (``events.slips == 0``).
    #[pyo3(signature = (direction=1, limit=None))]
    fn avalanche(&mut self, direction: i64, limit: Option<f64>) -> PyResult<Events> {
        let dir = self::direction(direction)?;
        let target = self.avalanche_target(dir, direction, limit)?;
        let slips0 = self.lat.slips();
        let (parts, trigger) = self.one_avalanche(target)?;
        Ok(events(
            &self.lat,
            self.open.is_none(),
            parts,
            slips0,
            trigger,
        ))
    }

    /// `avalanche(direction, limit)` repeated in Rust until one makes no slip; returns the
    /// avalanches and slips made. The same work as a Python loop over `avalanche` without the
    /// calls and their Events: what that loop costs beyond the engine is measured against it
    /// (scripts/python-speed.py).
    #[pyo3(signature = (direction=1, limit=None))]
    fn _avalanches(&mut self, direction: i64, limit: Option<f64>) -> PyResult<(u64, u64)> {
        let dir = self::direction(direction)?;
        let target = self.avalanche_target(dir, direction, limit)?;
        let (slips0, mut n) = (self.lat.slips(), 0);
        loop {
            let before = self.lat.slips();
            self.one_avalanche(target)?;
            if self.lat.slips() == before {
                return Ok((n, self.lat.slips() - slips0));
            }
            n += 1;
        }
    }

    /// Drives the strain monotonically to `eps`, relaxing every avalanche on the way (an
    /// avalanche a `slip` left open is finished first). Releases the GIL while it runs.
    fn drive_to(&mut self, py: Python<'_>, eps: f64) -> PyResult<Events> {
        let target = self.lat.strain_target(eps).map_err(lib_err)?;
        let slips0 = self.lat.slips();
        let trigger = self.open.map(|o| o.1);
        let mut visited = std::mem::replace(
            &mut self.visited,
            Visited {
                lo: vec![],
                hi: vec![],
            },
        );
        let r = py.detach(|| {
            let mut w = Watch::new(&mut visited);
            let mut sizes = Vec::new();
            self.close_open(&mut sizes, &mut w)?;
            self.lat.drive_to_fixed(target, &mut w)?;
            sizes.append(&mut w.sizes);
            w.sizes = sizes;
            Ok::<_, ModelError>((w.cells, w.dirs, w.sizes))
        });
        self.visited = visited;
        let (cells, dirs, sizes) = r.map_err(lib_err)?;
        Ok(Events {
            slips: self.lat.slips() - slips0,
            sizes,
            cells,
            dirs,
            trigger,
            strain: self.lat.strain(),
            settled: true,
        })
    }

    /// One cycle 0 → ±amp → 0 → ∓amp → 0 (phase "in": up first, as in training; "out": down
    /// first), through the same cycle driver as ``qmep state --amp AMP --cycles 1``, so the
    /// state after k cycles is the command's with ``--cycles k``. It is counted in the
    /// `training` of `export_state` (the number of cycles and the last amplitude). Releases the
    /// GIL while it runs.
    #[pyo3(signature = (amp, phase="in"))]
    fn cycle(&mut self, py: Python<'_>, amp: f64, phase: &str) -> PyResult<Events> {
        let ph = parse_phase(phase)?;
        check_amplitude("amp", amp, self.lat.scale())
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let a = self.lat.scale().strain_to_fixed(amp);
        let slips0 = self.lat.slips();
        let mut visited = std::mem::replace(
            &mut self.visited,
            Visited {
                lo: vec![],
                hi: vec![],
            },
        );
        let r = py.detach(|| {
            let mut w = Watch::new(&mut visited);
            let mut sizes = Vec::new();
            self.close_open(&mut sizes, &mut w)?;
            let mut driver = CycleDriver::new(&self.lat, a, ph);
            let mut start = self.lat.slips();
            loop {
                let before = self.lat.slips();
                let was_open = driver.mid_avalanche();
                match driver.step(&mut self.lat, &mut w)? {
                    LightTick::LegEnd { quarter: 3 } => break,
                    LightTick::LegEnd { .. } => {}
                    LightTick::Avalanche { settled } => {
                        if !was_open {
                            start = before;
                        }
                        if settled {
                            sizes.push(self.lat.slips() - start);
                        }
                    }
                }
            }
            Ok::<_, ModelError>((w.cells, w.dirs, sizes))
        });
        self.visited = visited;
        let (cells, dirs, sizes) = r.map_err(lib_err)?;
        self.training = Training {
            amplitude: amp,
            cycles: self.training.cycles + 1,
        };
        Ok(Events {
            slips: self.lat.slips() - slips0,
            sizes,
            cells,
            dirs,
            trigger: None,
            strain: self.lat.strain(),
            settled: true,
        })
    }

    /// Trains the glass in place: cycles 0 → amp → 0 → −amp → 0 until its T-state repeats or
    /// `cycles` cycles are spent (as ``qmep.train`` and ``qmep train`` do; a glass away from
    /// strain 0 is first driven there). Returns the limit cycle: a dict with amp, max_cycles,
    /// cycles_run, class ("elastic", "plastic1", "multi" or "none"), transient, period,
    /// slips_per_cycle, slips_per_period, total_slips, stress_t and hash, the values
    /// ``qmep.train`` reports for a fresh glass. The cycles count in the `training` of
    /// `export_state`. Releases the GIL while it runs.
    #[pyo3(signature = (amp, cycles=10_000))]
    fn train<'py>(
        &mut self,
        py: Python<'py>,
        amp: f64,
        cycles: i64,
    ) -> PyResult<Bound<'py, PyAny>> {
        check_amplitude("amp", amp, self.lat.scale())
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let cycles = qmep::cli::validate::cycles("cycles", cycles).map_err(py_err)? as usize;
        let mut visited = std::mem::replace(
            &mut self.visited,
            Visited {
                lo: vec![],
                hi: vec![],
            },
        );
        let r = py.detach(|| {
            let mut sizes = Vec::new();
            let mut w = Watch::new(&mut visited);
            self.close_open(&mut sizes, &mut w)?;
            drop(w);
            train(&mut self.lat, amp, cycles, &mut visited)
        });
        self.visited = visited;
        let o = r.map_err(lib_err)?;
        self.training = Training {
            amplitude: amp,
            cycles: self.training.cycles + o.cycles_run as u64,
        };
        let d = PyDict::new(py);
        d.set_item("amp", amp)?;
        d.set_item("max_cycles", cycles)?;
        d.set_item("cycles_run", o.cycles_run)?;
        d.set_item("class", o.limit.class.name())?;
        d.set_item("transient", o.limit.transient)?;
        d.set_item("period", o.limit.period)?;
        d.set_item("slips_per_cycle", o.limit.slips_per_cycle)?;
        d.set_item("slips_per_period", o.limit.slips_per_period)?;
        d.set_item("total_slips", o.total_slips)?;
        d.set_item("stress_t", o.stress_t)?;
        d.set_item("hash", format!("{:016x}", self.lat.hash()))?;
        Ok(d.into_any())
    }

    /// An independent copy (its own state; the landscape is shared only where it is immutable).
    fn copy(&self) -> Glass {
        self.clone()
    }

    fn __copy__(&self) -> Glass {
        self.clone()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Glass {
        self.clone()
    }

    /// The state document of `qmep state`: with no `format`, as a dict (the JSON document
    /// parsed); with ``format="json"`` or ``"ron"``, as the text ``qmep state --format FORMAT``
    /// prints (``pretty=True``: as with ``--pretty``). For a glass only cycled, ``Glass(...)``
    /// with k ``cycle(A)`` calls gives the document of ``qmep state ... --amp A --cycles k``.
    #[pyo3(signature = (format=None, pretty=false))]
    fn export_state<'py>(
        &mut self,
        py: Python<'py>,
        format: Option<&str>,
        pretty: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let fmt = match format {
            None => None,
            Some(f) => Some(match f.to_ascii_lowercase().as_str() {
                "json" => Format::Json,
                "ron" => Format::Ron,
                _ => {
                    return Err(PyValueError::new_err(format!(
                        "unknown format `{f}`: expected json or ron"
                    )));
                }
            }),
        };
        let st = state::capture(
            &mut self.lat,
            self.seed,
            self.prep,
            self.training,
            self.report,
            &self.visited,
        )
        .map_err(lib_err)?;
        let mut buf = Vec::new();
        state::write_with(&mut buf, &st, fmt.unwrap_or(Format::Json), pretty)
            .map_err(|e| PyValueError::new_err(format!("cannot write the state: {e}")))?;
        let text = String::from_utf8(buf).map_err(|e| PyValueError::new_err(e.to_string()))?;
        match fmt {
            None => json_value(py, &text),
            Some(_) => Ok(pyo3::types::PyString::new(py, &text).into_any()),
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "Glass(size={}, seed={}, strain={}, slips={}, state_hash={:016x})",
            self.lat.size(),
            self.seed,
            self.lat.strain(),
            self.lat.slips(),
            self.lat.hash()
        )
    }
}

impl Glass {
    /// The lattice, for the read-outs.
    pub fn lattice(&self) -> &Lattice {
        &self.lat
    }

    /// Whether a `slip` left an avalanche open.
    pub fn mid_avalanche(&self) -> bool {
        self.open.is_some()
    }
}

/// A cycle phase: "in" or "out".
pub fn parse_phase(phase: &str) -> PyResult<Phase> {
    Phase::parse(phase).ok_or_else(|| {
        PyValueError::new_err(format!(
            "invalid phase {phase:?}: expected \"in\" (up first) or \"out\" (down first)"
        ))
    })
}
