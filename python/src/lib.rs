//! `qmep._qmep`: the compiled half of the `qmep` Python package (python/qmep/ is the rest).
//!
//! A thin layer, like the command line: every rule (parameters and their checks, preparation,
//! driving, training, read-outs, ensembles, journals, figures) is the `qmep` library's, and
//! where the command line has a function for a job (`qmep train`'s summary, `qmep figure`'s run)
//! this calls the same one, so a Python call and the command with the same arguments give the
//! same result, bit for bit, with the same error messages.
//!
//! Errors: bad input (what the command line rejects with exit code 2) is a `ValueError`, a wrong
//! type or an unknown keyword a `TypeError`, a failed run a `RuntimeError`, Ctrl-C during a
//! figure a `KeyboardInterrupt`.

mod args;
mod events;
mod figure;
mod glass;
mod run;

use pyo3::prelude::*;
use pyo3::types::PyDict;

use qmep::model::{
    AvalancheRule, Bulk, Choice, Discretization, PrepChoice, Preset, Strength, Words,
};

/// The words each worded keyword takes, from the library's own lists ([`Words::CHOICES`], the
/// ones `qmep train --help` prints): keyword → [(word, what it means)].
fn choices<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let lists: [(&str, &[Choice]); 6] = [
        ("preset", Preset::CHOICES),
        ("prep", PrepChoice::CHOICES),
        ("strength", Strength::CHOICES),
        ("discretization", Discretization::CHOICES),
        ("bulk", Bulk::CHOICES),
        ("rule", AvalancheRule::CHOICES),
    ];
    for (key, list) in lists {
        let words: Vec<(&str, &str)> = list.iter().map(|c| (c.word, c.means)).collect();
        d.set_item(key, words)?;
    }
    Ok(d)
}

/// The compiled module.
#[pymodule]
fn _qmep(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<glass::Glass>()?;
    m.add_class::<events::Events>()?;
    m.add_function(wrap_pyfunction!(run::train, m)?)?;
    m.add_function(wrap_pyfunction!(run::readout, m)?)?;
    m.add_function(wrap_pyfunction!(run::readout_minimum, m)?)?;
    m.add_function(wrap_pyfunction!(figure::figure, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // The paper's figures (what "all" runs), then those beyond the paper (run by name).
    let figures = qmep::report::figures::NAMES
        .iter()
        .chain(&qmep::report::figures::BEYOND_NAMES)
        .copied()
        .collect::<Vec<_>>();
    m.add("FIGURES", figures)?;
    m.add("CHOICES", choices(m.py())?)?;
    Ok(())
}
