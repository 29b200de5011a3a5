//! Keyword arguments to the command line's argument structs, and the command line's errors to
//! Python exceptions.
//!
//! The model keywords are the flags of `qmep train`/`state`/`figure` without their dashes
//! (`--avalanche-cap` is `avalanche_cap`; `--lambda` is `lambda_`, `lambda` being a Python
//! keyword, or `lambda` through `**{"lambda": …}`), with the same defaults: they fill a
//! [`ModelArgs`], and [`ModelArgs::spec`] reads the words with each type's `FromStr` and puts
//! the model together with `ModelSpec::resolve` (the preset, then the keywords on top), as the
//! command line does: the same words (`rule="synchronous"`, `strength="full-release"`,
//! `bulk="incompressible"`), the same checks, the same messages. A number for `strength` or
//! `bulk` is written as Rust writes it and read by the same `FromStr`, so `bulk=float("inf")` is
//! refused as `--bulk inf` is ("expected incompressible or a positive K/μ such as 3").

use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use qmep::cli::CliError;
use qmep::cli::model_args::ModelArgs;
use qmep::io::did_you_mean;
use qmep::io::interrupt::EXIT_INTERRUPTED;

/// The model keywords every entry point takes (besides `size`, `preset` and `prep`).
pub const MODEL_KEYS: [&str; 10] = [
    "kappa",
    "lambda_",
    "lambda",
    "eta",
    "strength",
    "discretization",
    "bulk",
    "rule",
    "avalanche_cap",
    "branch_cap",
];

/// A command-line error as the Python exception of its kind: bad input (exit code 2) is a
/// `ValueError`, an interrupted run a `KeyboardInterrupt`, any other failure a `RuntimeError`.
pub fn py_err(e: CliError) -> PyErr {
    match e.code {
        2 => PyValueError::new_err(e.message),
        EXIT_INTERRUPTED => PyKeyboardInterrupt::new_err(e.message),
        _ => PyRuntimeError::new_err(e.message),
    }
}

/// A library error through the command line's classification ([`CliError`]'s conversions).
pub fn lib_err<E>(e: E) -> PyErr
where
    CliError: From<E>,
{
    py_err(CliError::from(e))
}

/// A value that the command line takes as text (a kernel strength, a bulk modulus): a string, or
/// a number written the way Rust writes it (1.5 → "1.5", infinity → "inf"), for the model's own
/// `FromStr` to read or refuse.
fn text_or_number(key: &str, v: &Bound<'_, PyAny>) -> PyResult<String> {
    if v.is_instance_of::<PyString>() {
        return v.extract::<String>();
    }
    if v.is_instance_of::<pyo3::types::PyBool>() {
        return Err(PyTypeError::new_err(format!(
            "{key}: expected a string or a number, not a bool"
        )));
    }
    match v.extract::<f64>() {
        Ok(x) => Ok(format!("{x}")),
        Err(_) => Err(PyTypeError::new_err(format!(
            "{key}: expected a string or a number, not {}",
            v.get_type().name()?
        ))),
    }
}

/// A typed keyword value, with the keyword and the expected type named when the type is wrong.
fn typed<'py, T: pyo3::conversion::FromPyObjectOwned<'py>>(
    key: &str,
    what: &str,
    v: &Bound<'py, PyAny>,
) -> PyResult<T> {
    v.extract::<T>().map_err(|_| {
        let got = v
            .get_type()
            .name()
            .map(|n| n.to_string())
            .unwrap_or_default();
        PyTypeError::new_err(format!("{key}: expected {what}, not {got}"))
    })
}

/// The [`ModelArgs`] of `size`, `preset`, `prep` and the model keywords in `model`. `function`
/// names the caller in the message about an unknown keyword; `also` lists the caller's other
/// keywords, for its suggestions.
pub fn model_args(
    function: &str,
    size: i64,
    preset: Option<String>,
    prep: Option<String>,
    model: Option<&Bound<'_, PyDict>>,
    also: &[&str],
) -> PyResult<ModelArgs> {
    let mut m = ModelArgs {
        size,
        preset,
        prep,
        ..ModelArgs::default()
    };
    let Some(model) = model else {
        return Ok(m);
    };
    for (k, v) in model.iter() {
        let key: String = k.extract()?;
        if v.is_none() {
            continue;
        }
        match key.as_str() {
            "kappa" => m.kappa = typed("kappa", "a number", &v)?,
            "lambda" | "lambda_" => m.lambda = typed("lambda", "a number", &v)?,
            "eta" => m.eta = typed("eta", "a number", &v)?,
            "strength" => m.strength = Some(text_or_number("strength", &v)?),
            "bulk" => m.bulk = Some(text_or_number("bulk", &v)?),
            "discretization" => m.discretization = Some(typed("discretization", "a string", &v)?),
            "rule" => m.rule = Some(typed("rule", "a string", &v)?),
            "avalanche_cap" => {
                m.avalanche_cap = typed("avalanche_cap", "a non-negative integer", &v)?
            }
            "branch_cap" => m.branch_cap = typed("branch_cap", "a non-negative integer", &v)?,
            other => {
                let mut known: Vec<&str> = MODEL_KEYS.to_vec();
                known.extend(["size", "seed", "preset", "prep"]);
                known.extend(also);
                let hint = did_you_mean(other, &known)
                    .map(|s| format!("; did you mean `{s}`?"))
                    .unwrap_or_default();
                return Err(PyTypeError::new_err(format!(
                    "{function}() got an unexpected keyword argument '{other}'{hint}"
                )));
            }
        }
    }
    Ok(m)
}

/// A landscape seed: an integer from 0 to 2⁶⁴ − 1 (a negative or too large one is a ValueError
/// that says so, not an OverflowError).
pub struct Seed(pub u64);

impl<'a, 'py> FromPyObject<'a, 'py> for Seed {
    type Error = PyErr;

    fn extract(obj: pyo3::Borrowed<'a, 'py, PyAny>) -> PyResult<Seed> {
        let wide: i128 = obj.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "expected an integer, not {}",
                obj.get_type()
                    .name()
                    .map(|n| n.to_string())
                    .unwrap_or_default()
            ))
        })?;
        u64::try_from(wide).map(Seed).map_err(|_| {
            PyValueError::new_err(format!(
                "invalid seed {wide}: expected an integer from 0 to {}",
                u64::MAX
            ))
        })
    }
}
