//! `qmep.figure`: a figure of the paper, run exactly as `qmep figure` runs it (the same
//! [`FigureRun`](qmep::report::run::FigureRun) from the same flags, journal and resume
//! included), on every core with the GIL released.
//!
//! The run goes on in a thread of its own (its realizations on rayon's pool, one thread per
//! core); the calling thread waits with the GIL released, and every 20 ms takes it
//! back to report progress to the callback and to look for KeyboardInterrupt. On Ctrl-C (or an
//! exception from the callback) the stop flag is set: the running realizations finish and are
//! journaled, no new one starts, and the exception is raised; the next call with the same
//! arguments resumes from the journal.

use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Duration;

use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use qmep::cli::CliError;
use qmep::cli::figure::{FigureArgs, figure_error, figure_run};
use qmep::io::Interrupt;
use qmep::io::interrupt::EXIT_INTERRUPTED;
use qmep::protocol::TState;
use qmep::report::run::Produced;

use crate::args::{Seed, model_args, py_err};
use crate::glass::json_value;

/// Progress counts, written by the run's threads and read by the waiting one.
#[derive(Default)]
struct Counts {
    total: AtomicU64,
    done: AtomicU64,
}

impl qmep::ensemble::Progress for Counts {
    fn start(&self, total: u64, done: u64) {
        self.total.store(total, Ordering::Relaxed);
        self.done.store(done, Ordering::Relaxed);
    }

    fn finished_one(&self) {
        self.done.fetch_add(1, Ordering::Relaxed);
    }
}

/// Writes the run's notes (a resumed journal, the files written) to Python's `sys.stderr`, where
/// a notebook shows them.
fn tell(py: Python<'_>, notes: &Mutex<Vec<String>>) {
    let lines = std::mem::take(&mut *notes.lock().unwrap_or_else(|p| p.into_inner()));
    if lines.is_empty() {
        return;
    }
    if let Ok(err) = py.import("sys").and_then(|s| s.getattr("stderr")) {
        for l in lines {
            let _ = err.call_method1("write", (format!("{l}\n"),));
        }
    }
}

/// The command line's advice on resuming, in Python's words.
fn python_words(message: String) -> String {
    message.replace(
        "run the same command again to resume (--fresh starts over)",
        "call figure() again with the same arguments to resume (fresh=True starts over)",
    )
}

/// Runs figure `name` (see `qmep.figure` in python/qmep/__init__.py, which documents it and
/// chooses `out`); returns the summary of each figure written, or the path of the shard file.
#[pyfunction]
#[pyo3(name = "_figure", signature = (
    name, *, out, realizations=None, shard=None, progress=None, quick=false, cycles=None,
    amps=None, readout_amps=None, alternate=None, seed=Seed(2024), fresh=false, t_state=None,
    size=16, preset=None, prep=None, **model
))]
#[allow(clippy::too_many_arguments)]
pub fn figure<'py>(
    py: Python<'py>,
    name: String,
    out: PathBuf,
    realizations: Option<i64>,
    shard: Option<String>,
    progress: Option<Bound<'py, PyAny>>,
    quick: bool,
    cycles: Option<i64>,
    amps: Option<Vec<f64>>,
    readout_amps: Option<Vec<f64>>,
    alternate: Option<f64>,
    seed: Seed,
    fresh: bool,
    t_state: Option<String>,
    size: i64,
    preset: Option<String>,
    prep: Option<String>,
    model: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    if name == "calibration" {
        return Err(pyo3::exceptions::PyValueError::new_err(
            "figure(\"calibration\") is not available from Python: run `qmep figure calibration`",
        ));
    }
    let also = [
        "name",
        "out",
        "realizations",
        "shard",
        "progress",
        "quick",
        "cycles",
        "amps",
        "readout_amps",
        "alternate",
        "fresh",
        "t_state",
    ];
    let model = model_args("figure", size, preset, prep, model, &also)?;
    let count = |flag: &str, v: Option<i64>| -> PyResult<Option<usize>> {
        match v {
            Some(k) if k < 1 => Err(py_err(CliError::input(format!(
                "--{flag} must be at least 1"
            )))),
            Some(k) => Ok(Some(k as usize)),
            None => Ok(None),
        }
    };
    let args = FigureArgs {
        name,
        out,
        quick,
        model,
        realizations: count("realizations", realizations)?,
        cycles: count("cycles", cycles)?,
        amps,
        readout_amps,
        alternate,
        seed: seed.0,
        shard,
        variants: None,
        t_state: match t_state.as_deref() {
            None => TState::default(),
            Some(t) => TState::parse(t).ok_or_else(|| {
                py_err(CliError::input(format!(
                    "invalid --t-state {t}: expected entry or budget"
                )))
            })?,
        },
        no_progress: true,
        fresh,
    };
    let run = figure_run(&args).map_err(py_err)?;
    let counts = Counts::default();
    let notes = Mutex::new(Vec::<String>::new());
    let stop = Interrupt::detached();
    let finished = AtomicBool::new(false);
    let mut raised: Option<PyErr> = None;
    let result = std::thread::scope(|s| {
        let worker = s.spawn(|| {
            let note = |m: &str| {
                notes
                    .lock()
                    .unwrap_or_else(|p| p.into_inner())
                    .push(m.into())
            };
            let r = run.run(&counts, &stop, &note).map_err(figure_error);
            finished.store(true, Ordering::Release);
            r
        });
        let mut shown = (u64::MAX, u64::MAX);
        loop {
            // Up to 20 ms without the GIL, then a report and a look for Ctrl-C.
            py.detach(|| {
                for _ in 0..5 {
                    if finished.load(Ordering::Acquire) {
                        break;
                    }
                    std::thread::sleep(Duration::from_millis(4));
                }
            });
            // Whether the run had ended, read before the counts: when it had, these counts are
            // its last, and the report below is the final one (read after, a run that ended
            // between the two reads would leave its last realizations unreported).
            let ended = finished.load(Ordering::Acquire);
            let now = (
                counts.done.load(Ordering::Relaxed),
                counts.total.load(Ordering::Relaxed),
            );
            tell(py, &notes);
            if raised.is_none() && now != shown && now.1 > 0 {
                shown = now;
                if let Some(cb) = &progress
                    && let Err(e) = cb.call1(now)
                {
                    raised = Some(e);
                    stop.trigger();
                }
            }
            if raised.is_none()
                && let Err(e) = py.check_signals()
            {
                raised = Some(e);
                stop.trigger();
            }
            if ended {
                break;
            }
        }
        // The worker has returned (or is about to): joining does not wait on the GIL.
        py.detach(|| worker.join())
    });
    tell(py, &notes);
    let result = match result {
        Ok(r) => r,
        Err(panic) => std::panic::resume_unwind(panic),
    };
    if let Some(e) = raised {
        // Interrupted: say what the journal kept, in the exception raised.
        if e.is_instance_of::<PyKeyboardInterrupt>(py) {
            let what = match &result {
                Err(c) if c.code == EXIT_INTERRUPTED => python_words(c.message.clone()),
                Err(c) => c.message.clone(),
                Ok(_) => format!(
                    "interrupted after the run completed; its results are in {}",
                    args.out.display()
                ),
            };
            return Err(PyKeyboardInterrupt::new_err(what));
        }
        return Err(e);
    }
    match result.map_err(|e| {
        py_err(CliError {
            message: python_words(e.message),
            code: e.code,
        })
    })? {
        Produced::Shard(path) => {
            let d = PyDict::new(py);
            d.set_item("shard", args.shard.clone())?;
            d.set_item("path", path.display().to_string())?;
            Ok(d.into_any())
        }
        Produced::Figures(list) => {
            let d = PyDict::new(py);
            for (n, v) in list {
                d.set_item(n, json_value(py, &v.to_string())?)?;
            }
            Ok(d.into_any())
        }
    }
}
