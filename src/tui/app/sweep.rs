//! The in-app sweep (`E`): a small ensemble of the session's model and preparation trained over a
//! grid of ε_T on a helper thread ([`crate::report::live`]), one amplitude after the other, so
//! the sweep panel fills point by point with Fig. 2's limit-cycle fractions and d_st^min, and
//! ε_hys and ε_irr appear once the ensemble crosses them. `esc` stops it; `E` again goes on from
//! the last finished amplitude (the same seed gives the same sweep, at any thread count).
//!
//! A sweep is a view: it reads the model, it changes nothing of the session, and scenarios do
//! not record it.

use std::sync::Arc;
use std::sync::mpsc::{Receiver, TryRecvError, channel};
use std::time::{Duration, Instant};

use super::Effect;
use crate::ensemble::experiment::{ExperimentSpec, Outcome};
use crate::io::Interrupt;
use crate::report::live::{self, Counter, Reading};
use crate::session::Setup;

/// What the sweep trains: the lattice side, the glasses per amplitude, the training budget and
/// the amplitudes. The model, the preparation and the master seed are the session's.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPlan {
    /// Lattice side N (the paper's 16: ε_irr ≈ 0.069 there for the `paper` model).
    pub size: usize,
    /// Glasses per amplitude.
    pub glasses: usize,
    /// Training budget 𝒩_T of every glass.
    pub cycles: usize,
    /// The training amplitudes, increasing.
    pub amps: Vec<f64>,
}

impl Default for SweepPlan {
    /// 24 glasses of 16×16, 𝒩_T = 2000, at 16 amplitudes from the elastic regime to beyond
    /// ε_irr: about 40 CPU seconds (GUIDE.md "The sweep" gives measured times).
    fn default() -> SweepPlan {
        SweepPlan {
            size: 16,
            glasses: 24,
            cycles: 2000,
            amps: vec![
                0.015, 0.02, 0.025, 0.03, 0.035, 0.04, 0.045, 0.05, 0.055, 0.06, 0.065, 0.07,
                0.075, 0.08, 0.09, 0.1,
            ],
        }
    }
}

impl SweepPlan {
    /// The experiment for a session: its model at this side, its preparation, its seed as the
    /// master seed.
    pub fn config(&self, setup: &Setup) -> ExperimentSpec {
        let mut params = setup.params;
        params.size = self.size;
        live::config(
            params,
            setup.preparation,
            setup.seed,
            self.glasses,
            self.cycles,
            self.amps.clone(),
        )
    }
}

/// What the helper thread sends.
enum Msg {
    /// An amplitude finished: its part and the reading of all so far.
    Point(Box<Outcome>, Box<Reading>),
    /// The sweep failed.
    Failed(String),
}

/// The helper thread at work.
struct Running {
    rx: Receiver<Msg>,
    stop: Interrupt,
    counter: Arc<Counter>,
    started: Instant,
}

/// The sweep: its experiment, the amplitudes done, their reading, the thread at work.
#[derive(Default)]
pub struct Sweep {
    cfg: Option<ExperimentSpec>,
    parts: Vec<Outcome>,
    reading: Option<Reading>,
    running: Option<Running>,
    /// Time from the start to the first point and to the last one (of this run of the thread).
    first: Option<Duration>,
    last: Option<Duration>,
}

impl std::fmt::Debug for Sweep {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Sweep")
            .field("points", &self.parts.len())
            .field("running", &self.running.is_some())
            .finish()
    }
}

impl Sweep {
    /// The experiment of the sweep on screen (None before the first).
    pub fn config(&self) -> Option<&ExperimentSpec> {
        self.cfg.as_ref()
    }

    /// Fig. 2's numbers of the amplitudes done so far.
    pub fn reading(&self) -> Option<&Reading> {
        self.reading.as_ref()
    }

    /// Amplitudes done, of how many.
    pub fn points(&self) -> (usize, usize) {
        (
            self.parts.len(),
            self.cfg.as_ref().map_or(0, |c| c.amps.len()),
        )
    }

    /// Whether the helper thread is at work.
    pub fn running(&self) -> bool {
        self.running.is_some()
    }

    /// Whether every amplitude is done.
    pub fn complete(&self) -> bool {
        let (d, n) = self.points();
        n > 0 && d == n
    }

    /// The glasses finished of the amplitude at work, of how many, and the time since the start.
    pub fn progress(&self) -> Option<(u64, u64, Duration)> {
        let r = self.running.as_ref()?;
        let (d, n) = r.counter.get();
        Some((d, n, r.started.elapsed()))
    }

    /// Time from the start to the first and the last point of the latest run.
    pub fn times(&self) -> (Option<Duration>, Option<Duration>) {
        (self.first, self.last)
    }

    /// `E`: starts the sweep of `cfg`, or goes on with it where it stopped.
    pub(super) fn start(&mut self, cfg: ExperimentSpec, stop_key: &str) -> Effect {
        if self.running.is_some() {
            return Effect::Say(format!(
                "the sweep is running ({stop_key} stops it); the sweep panel shows it"
            ));
        }
        let resume = self.cfg.as_ref() == Some(&cfg) && !self.complete();
        if !resume {
            self.parts.clear();
            self.reading = None;
        }
        let done = self.parts.clone();
        let from = done.len();
        let (tx, rx) = channel();
        let stop = Interrupt::detached();
        let counter = Arc::new(Counter::default());
        let (t_stop, t_counter, t_cfg) = (stop.clone(), counter.clone(), cfg.clone());
        let spawned = std::thread::Builder::new()
            .name("qmep-sweep".into())
            .spawn(move || {
                let mut send = |j: &Outcome, p: &Outcome| {
                    let r = live::reading(j);
                    let _ = tx.send(Msg::Point(Box::new(p.clone()), Box::new(r)));
                };
                match live::run_by_amplitude(&t_cfg, done, &*t_counter, &t_stop, &mut send) {
                    Ok(_) => {}
                    Err((_, crate::ensemble::experiment::RunError::Interrupted { .. })) => {}
                    Err((_, e)) => {
                        let _ = tx.send(Msg::Failed(e.to_string()));
                    }
                }
            });
        if let Err(e) = spawned {
            return Effect::Say(format!("the sweep could not start: {e}"));
        }
        let n = cfg.amps.len();
        let side = cfg.params.size;
        let words = format!(
            "{} glasses of {side}×{side}, 𝒩_T = {}",
            cfg.realizations, cfg.cycles
        );
        self.cfg = Some(cfg);
        self.running = Some(Running {
            rx,
            stop,
            counter,
            started: Instant::now(),
        });
        self.first = None;
        self.last = None;
        Effect::Say(if from > 0 {
            format!(
                "sweep goes on from point {} of {n} ({words}); {stop_key} stops it",
                from + 1
            )
        } else {
            format!("sweep over {n} values of ε_T started ({words}); {stop_key} stops it")
        })
    }

    /// `esc`: stops the sweep (the points done stay); None when none runs.
    pub(super) fn stop(&mut self, start_key: &str) -> Option<String> {
        let r = self.running.take()?;
        // The glasses in training finish on the thread and are dropped: nothing waits for them.
        r.stop.trigger();
        let (d, n) = self.points();
        Some(format!(
            "sweep stopped at {d} of {n} points; {start_key} goes on from there"
        ))
    }

    /// Takes what the thread sent; what to say when the sweep ended.
    pub(super) fn poll(&mut self) -> Option<Effect> {
        let r = self.running.as_ref()?;
        let mut say = None;
        loop {
            match r.rx.try_recv() {
                Ok(Msg::Point(p, reading)) => {
                    self.parts.push(*p);
                    self.reading = Some(*reading);
                    let t = r.started.elapsed();
                    self.first.get_or_insert(t);
                    self.last = Some(t);
                }
                Ok(Msg::Failed(e)) => say = Some(format!("the sweep failed: {e}")),
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => {
                    if say.is_none() {
                        say = Some(self.finished_words());
                    }
                    self.running = None;
                    break;
                }
            }
        }
        say.map(Effect::Say)
    }

    fn finished_words(&self) -> String {
        let (d, n) = self.points();
        if d < n {
            return format!("the sweep ended at {d} of {n} points");
        }
        let at = |c: &crate::ensemble::stats::Crossing| {
            c.value
                .map_or("beyond the grid".to_string(), |v| format!("≈ {v:.4}"))
        };
        match &self.reading {
            Some(r) => format!(
                "sweep done in {:.0} s, first point after {:.1} s: ε_hys {}, ε_irr {} ({} \
                 glasses per ε_T)",
                self.last.unwrap_or_default().as_secs_f64(),
                self.first.unwrap_or_default().as_secs_f64(),
                at(&r.eps_hys),
                at(&r.eps_irr),
                r.glasses
            ),
            None => "sweep done".into(),
        }
    }

    /// Waits for the thread to end (tests, headless use).
    pub(super) fn wait(&mut self) -> Option<Effect> {
        let mut said = None;
        while self.running.is_some() {
            if let Some(e) = self.poll() {
                said = Some(e);
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        said
    }
}
