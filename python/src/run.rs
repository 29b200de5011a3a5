//! `qmep.train` and `qmep.readout`.

use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use qmep::cli::validate::{amplitude as check_amp, cycles as check_cycles};
use qmep::ensemble::stats::{MINIMUM_SIGMAS, readout_minimum as readout_minimum_of};
use qmep::io::did_you_mean;
use qmep::protocol::readout::readout as run_readout;
use qmep::protocol::train_sample;
use qmep::protocol::{ReadoutKind, check_amplitude};

use crate::args::{Seed, lib_err, model_args, py_err};
use crate::glass::{Glass, json_value, parse_phase};

/// Trains one sample and returns its limit cycle: the dict ``qmep train --json`` prints, with
/// the same keys and values, less ``seconds``.
///
/// ``qmep.train(size=16, seed=1, amp=…, cycles=10000, preset=None, prep=None, **model)`` is
/// ``qmep train --size SIZE --seed SEED --amp AMP --cycles CYCLES …``: the sample is prepared,
/// cycled 0 → amp → 0 → −amp → 0 until its T-state repeats or `cycles` cycles are spent.
/// Keys: size, seed, prep, preparation (sigma_ini, residual_std, aging_slips, settle_slips),
/// amp, max_cycles, cycles_run, class ("elastic", "plastic1", "multi" or "none"), transient,
/// period, slips_per_cycle, slips_per_period, total_slips, stress_t, hash (16 hex digits).
/// Releases the GIL while it runs.
#[pyfunction]
#[pyo3(
    signature = (*, amp, size=16, seed=Seed(1), cycles=10_000, preset=None, prep=None, **model),
    text_signature = "(*, amp, size=16, seed=1, cycles=10000, preset=None, prep=None, **model)"
)]
#[allow(clippy::too_many_arguments)]
pub fn train<'py>(
    py: Python<'py>,
    amp: f64,
    size: i64,
    seed: Seed,
    cycles: i64,
    preset: Option<String>,
    prep: Option<String>,
    model: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let seed = seed.0;
    let model = model_args("train", size, preset, prep, model, &["amp", "cycles"])?;
    // The checks of `qmep train`, in its order and words.
    let params = model.params().map_err(py_err)?;
    let preparation = model.preparation().map_err(py_err)?;
    check_amp("--amp", amp, &params).map_err(py_err)?;
    check_cycles("--cycles", cycles).map_err(py_err)?;
    let label = model.prep_label();
    let s = py
        .detach(|| train_sample(params, seed, preparation, label, amp, cycles as usize))
        .map_err(lib_err)?;
    let text = serde_json::to_string(&s).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let d = json_value(py, &text)?;
    d.del_item("seconds")?;
    Ok(d)
}

/// A read-out of a (trained) glass at the strain amplitudes `amps` (increasing for the
/// sequential read-out): one cycle 0 → ±ε_R → 0 → ∓ε_R → 0 per amplitude, on one replica one
/// after the other (``kind="sequential"``) or each on a fresh replica (``"parallel"``), up first
/// (``phase="in"``) or down first (``"out"``). The glass itself is not changed; it must be at
/// strain 0. Returns a dict of numpy arrays, one entry per amplitude: ``amps``, ``d_st`` (the
/// distance of the state after the cycle to the glass's), ``d_m`` (of the state after the first
/// half cycle) and ``slips``. Releases the GIL while it runs.
#[pyfunction]
#[pyo3(signature = (glass, amps, kind="sequential", phase="in"))]
pub fn readout<'py>(
    py: Python<'py>,
    glass: &Glass,
    amps: Vec<f64>,
    kind: &str,
    phase: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let kind = match kind {
        "sequential" => ReadoutKind::Sequential,
        "parallel" => ReadoutKind::Parallel,
        other => {
            let hint = did_you_mean(other, &["sequential", "parallel"])
                .map(|m| format!("; did you mean `{m}`?"))
                .unwrap_or_default();
            return Err(PyValueError::new_err(format!(
                "invalid kind {other:?}: expected \"sequential\" or \"parallel\"{hint}"
            )));
        }
    };
    let phase = parse_phase(phase)?;
    let lat = glass.lattice();
    if glass.mid_avalanche() || lat.strain_fixed() != 0 {
        return Err(PyValueError::new_err(format!(
            "a read-out starts from a stable glass at strain 0, and this one is at strain {}{}: \
             call glass.drive_to(0) first",
            lat.strain(),
            if glass.mid_avalanche() {
                " in the middle of an avalanche"
            } else {
                ""
            }
        )));
    }
    if amps.is_empty() {
        return Err(PyValueError::new_err(
            "amps: give at least one read-out amplitude",
        ));
    }
    let sc = lat.scale();
    let mut fixed = Vec::with_capacity(amps.len());
    for &a in &amps {
        check_amplitude("read-out amplitude", a, sc)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        fixed.push(sc.strain_to_fixed(a));
    }
    let pts = py
        .detach(|| run_readout(lat, &fixed, phase, kind))
        .map_err(lib_err)?;
    let d = PyDict::new(py);
    d.set_item("amps", PyArray1::from_iter(py, pts.iter().map(|p| p.amp)))?;
    d.set_item("d_st", PyArray1::from_iter(py, pts.iter().map(|p| p.d_st)))?;
    d.set_item("d_m", PyArray1::from_iter(py, pts.iter().map(|p| p.d_m)))?;
    d.set_item(
        "slips",
        PyArray1::from_iter(py, pts.iter().map(|p| p.slips as i64)),
    )?;
    Ok(d)
}

/// The memory minimum of read-out curves by the rule of the figures (`qmep figure`'s d_min and
/// ε_R^min): `curves` holds one d_st curve per glass (a 2-D array, glasses × amplitudes, or one
/// curve), sampled at the increasing amplitudes `amps`; a local minimum of their mean is a memory
/// minimum when it lies at least `sigmas` standard errors (over the glasses) below the chord of
/// its neighbours, and the deepest such is returned; a mean that starts at exactly 0 has its
/// minimum at the end of that zero stretch; otherwise None. Returns
/// ``(eps_R_min, d_min)`` or None. `sigmas` defaults to the figures' threshold.
#[pyfunction]
#[pyo3(signature = (amps, curves, sigmas=MINIMUM_SIGMAS))]
pub fn readout_minimum(
    amps: Vec<f64>,
    curves: &Bound<'_, PyAny>,
    sigmas: f64,
) -> PyResult<Option<(f64, f64)>> {
    let rows: Vec<Vec<f64>> = match curves.extract::<Vec<Vec<f64>>>() {
        Ok(r) => r,
        Err(_) => vec![curves.extract::<Vec<f64>>().map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err(
                "curves: expected one curve or a list of curves (sequences of numbers)",
            )
        })?],
    };
    if let Some(r) = rows.iter().find(|r| r.len() != amps.len()) {
        return Err(PyValueError::new_err(format!(
            "amps and a curve differ in length ({} and {})",
            amps.len(),
            r.len()
        )));
    }
    Ok(readout_minimum_of(&amps, &rows, sigmas).map(|m| (m.eps, m.d)))
}
