//! A live simulation session: one prepared lattice driven by [`Step`] commands, with the history
//! the explorer draws (loop, avalanches, stroboscopic states, read-outs) and exact rewind.
//!
//! Every command is a resumable job made of *ticks*: one tick moves the strain to the next
//! instability (or to the end of the current quarter cycle) or performs one relaxation step. The
//! caller gives each job a [`Budget`]: the explorer a few milliseconds per frame, a headless replay
//! no limit. Where a job stops never depends on the budget, only on its tick count, so a recorded
//! session replays bit for bit. Rewinding restores the nearest earlier checkpoint (a clone of the
//! lattice) and re-runs the recorded commands up to the wanted tick.

use std::sync::Arc;
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use super::step::{Protocol, Step};
use crate::model::{
    self, Lattice, ModelError, ModelParams, NoObserver, Observer, Physics, Preparation, SlipEvent,
};
use crate::preisach::{compare, predict_state};
use crate::protocol::{CycleClass, CycleDetector, Phase, check_amplitude, parallel_readout};

/// How much work a job may do before returning.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Budget {
    /// Run to completion.
    Unlimited,
    /// Stop after this wall-clock time (the explorer's frame slice).
    Time(Duration),
    /// Stop after exactly this many units (ticks, or read-out points): replays of cancelled jobs.
    Units(u64),
}

/// What a session is built from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Setup {
    /// Model parameters.
    pub params: ModelParams,
    /// Landscape seed.
    pub seed: u64,
    /// How the glass is prepared.
    pub preparation: Preparation,
    /// The initial protocol settings.
    pub protocol: Protocol,
}

/// One command of the history, as done.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Done {
    /// The command.
    pub step: Step,
    /// Units done when it was cancelled (or cut by a rewind); `None` when it ran to its end.
    pub units: Option<u64>,
}

/// One finished avalanche, for the log and the loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AvalancheRecord {
    /// Cycle number (completed cycles before it).
    pub cycle: u64,
    /// Applied strain.
    pub strain: f64,
    /// Number of slips.
    pub size: u64,
    /// The first cell to slip.
    pub trigger: usize,
    /// Σ before and after.
    pub stress_before: f64,
    /// Σ after relaxation.
    pub stress_after: f64,
    /// Session tick at which it ended.
    pub tick: u64,
}

/// One point of the stress-strain loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopPoint {
    /// Applied strain ε.
    pub strain: f64,
    /// Macroscopic stress Σ.
    pub stress: f64,
    /// Cycle it belongs to.
    pub cycle: u64,
}

/// Where training stands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CycleState {
    /// No repeat yet, after this many cycles of the current epoch.
    Training(u64),
    /// The stroboscopic state repeats: first reached after `transient` cycles of the epoch, with
    /// this period (in cycles).
    Limit {
        /// Cycles of the epoch before the cycle was entered.
        transient: u64,
        /// Period in driving cycles (1: monoperiodic).
        period: u64,
        /// Elastic, plastic monoperiodic or multiperiodic.
        class: CycleClass,
    },
    /// "Until limit cycle" ran out of budget.
    NoLimit(u64),
}

/// A read-out curve: distances to the start state T after one cycle at each ε_R.
#[derive(Debug, Clone, PartialEq)]
pub struct Readout {
    /// Cycle count of the start state.
    pub from_cycle: u64,
    /// Training amplitude at the time.
    pub amplitude: f64,
    /// Read-out direction.
    pub phase: i8,
    /// Whether it started at a mid-cycle zero (T′) rather than a cycle end (T).
    pub antipode: bool,
    /// (ε_R, d_st(T,R), d_m(T,M)), filled point by point.
    pub points: Vec<(f64, f64, f64)>,
    /// The Preisach-like prediction of d_st from the start state's forward plastic strengths,
    /// (ε_R, predicted d_st) on the whole read-out grid (see [`crate::preisach::predict_state`]).
    pub preisach: Vec<(f64, f64)>,
}

impl Readout {
    /// Root-mean-square difference between the simulated and the predicted d_st over the points
    /// measured so far (`None` before the first point).
    pub fn preisach_rms(&self) -> Option<f64> {
        if self.points.is_empty() {
            return None;
        }
        let n = self.points.len().min(self.preisach.len());
        let eps: Vec<f64> = self.points[..n].iter().map(|p| p.0).collect();
        let sim: Vec<f64> = self.points[..n].iter().map(|p| p.1).collect();
        let pred: Vec<f64> = self.preisach[..n].iter().map(|q| q.1).collect();
        let phase = if self.phase < 0 {
            Phase::Out
        } else {
            Phase::In
        };
        Some(compare(self.amplitude, phase, &eps, &sim, &pred).rms)
    }
}

/// A stroboscopic sample: the state at the end of a cycle.
#[derive(Debug, Clone)]
struct Strobe {
    conf: Arc<Vec<i32>>,
    tick: u64,
}

/// The part of the state a checkpoint clones.
#[derive(Debug, Clone)]
struct Core {
    lat: Lattice,
    proto: Protocol,
    quarter: u8,
    cycle: u64,
    ticks: u64,
    slips_per_cell: Vec<u32>,
    footprint: Vec<u32>,
    visited: Vec<(i32, i32)>,
    avalanche: Option<Open>,
    reference: Option<Arc<Vec<i32>>>,
    state: CycleState,
    detector: CycleDetector,
    epoch_cycles: u64,
    cycle_slips0: u64,
}

/// An avalanche in progress.
#[derive(Debug, Clone, Copy)]
struct Open {
    trigger: usize,
    strain: f64,
    before: f64,
    size: u64,
}

#[derive(Debug, Clone)]
struct Checkpoint {
    log_len: usize,
    core: Core,
    lens: Lens,
}

#[derive(Debug, Clone, Copy)]
struct Lens {
    avalanches: usize,
    curve: usize,
    strobo: usize,
    readouts: usize,
}

/// What one tick did.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Tick {
    Slip,
    AvalancheEnd,
    SegmentEnd,
}

#[derive(Debug, Clone)]
struct Job {
    step: Step,
    units: u64,
    segments: u64,
    cycles: u64,
    slipped: bool,
    start_events: usize,
    start_ticks: u64,
    limit: Option<u64>,
}

/// A running session. See the module docs.
#[derive(Debug)]
pub struct Session {
    setup: Setup,
    core: Core,
    log: Vec<Done>,
    hashes: Vec<u64>,
    log_ticks: Vec<(u64, u64)>,
    avalanches: Vec<AvalancheRecord>,
    curve: Vec<LoopPoint>,
    strobo: Vec<Strobe>,
    readouts: Vec<Readout>,
    checkpoints: Vec<Checkpoint>,
    job: Option<Job>,
    message: Option<String>,
    initial: Arc<Vec<i32>>,
}

/// Most checkpoints kept; past it every other one is dropped (rewinds re-simulate further).
const MAX_CHECKPOINTS: usize = 192;

struct Counter<'a> {
    per_cell: &'a mut [u32],
    footprint: &'a mut [u32],
    visited: &'a mut [(i32, i32)],
}

impl Observer for Counter<'_> {
    fn slip(&mut self, e: &SlipEvent) {
        let v = &mut self.visited[e.cell];
        *v = (v.0.min(e.ell_after), v.1.max(e.ell_after));
        self.per_cell[e.cell] = self.per_cell[e.cell].saturating_add(1);
        self.footprint[e.cell] = self.footprint[e.cell].saturating_add(1);
    }
}

impl Session {
    /// Prepares the glass and an empty history.
    pub fn new(setup: Setup) -> Result<Session, String> {
        setup.params.validate().map_err(|e| e.to_string())?;
        setup.preparation.validate().map_err(|e| e.to_string())?;
        setup.protocol.validate("protocol.", setup.params.scale())?;
        let phys = Physics::new(setup.params).map_err(|e| e.to_string())?;
        let (lat, _) =
            model::prepare(&phys, setup.seed, setup.preparation).map_err(|e| e.to_string())?;
        let n2 = lat.cells();
        let initial = Arc::new(lat.configuration().to_vec());
        let stress = lat.macro_stress();
        let core = Core {
            lat,
            proto: setup.protocol,
            quarter: 0,
            cycle: 0,
            ticks: 0,
            slips_per_cell: vec![0; n2],
            footprint: vec![0; n2],
            visited: vec![(0, 0); n2],
            avalanche: None,
            reference: None,
            state: CycleState::Training(0),
            detector: CycleDetector::new(n2),
            epoch_cycles: 0,
            cycle_slips0: 0,
        };
        let mut s = Session {
            setup,
            core,
            log: Vec::new(),
            hashes: Vec::new(),
            log_ticks: Vec::new(),
            avalanches: Vec::new(),
            curve: vec![LoopPoint {
                strain: 0.0,
                stress,
                cycle: 0,
            }],
            strobo: vec![Strobe {
                conf: initial.clone(),
                tick: 0,
            }],
            readouts: Vec::new(),
            checkpoints: Vec::new(),
            job: None,
            message: None,
            initial,
        };
        s.new_epoch();
        s.checkpoint();
        Ok(s)
    }

    /// What the session was built from.
    pub fn setup(&self) -> &Setup {
        &self.setup
    }

    /// The lattice (read only).
    pub fn lattice(&self) -> &Lattice {
        &self.core.lat
    }

    /// The lattice, for drawing landscape branches to inspect (does not change the state).
    pub fn lattice_mut(&mut self) -> &mut Lattice {
        &mut self.core.lat
    }

    /// Current protocol settings.
    pub fn protocol(&self) -> &Protocol {
        &self.core.proto
    }

    /// Completed cycles.
    pub fn cycle(&self) -> u64 {
        self.core.cycle
    }

    /// Quarter of the cycle being driven (0: rising to +ε_T for phase +1, …).
    pub fn quarter(&self) -> u8 {
        self.core.quarter
    }

    /// Ticks done on the main lattice since preparation.
    pub fn ticks(&self) -> u64 {
        self.core.ticks
    }

    /// The training state.
    pub fn cycle_state(&self) -> CycleState {
        self.core.state
    }

    /// Slips per cell since preparation.
    pub fn slips_per_cell(&self) -> &[u32] {
        &self.core.slips_per_cell
    }

    /// Slips per cell in the last (or current) avalanche.
    pub fn footprint(&self) -> &[u32] {
        &self.core.footprint
    }

    /// The lowest and highest branch each cell has been on.
    pub fn visited(&self) -> &[(i32, i32)] {
        &self.core.visited
    }

    /// Finished avalanches.
    pub fn avalanches(&self) -> &[AvalancheRecord] {
        &self.avalanches
    }

    /// The stress-strain curve.
    pub fn curve(&self) -> &[LoopPoint] {
        &self.curve
    }

    /// Read-out curves, oldest first.
    pub fn readouts(&self) -> &[Readout] {
        &self.readouts
    }

    /// The history of commands.
    pub fn log(&self) -> &[Done] {
        &self.log
    }

    /// The state hash after each command of the history.
    pub fn hashes(&self) -> &[u64] {
        &self.hashes
    }

    /// Whether a command is in progress.
    pub fn busy(&self) -> bool {
        self.job.is_some()
    }

    /// The command in progress.
    pub fn current(&self) -> Option<Step> {
        self.job.as_ref().map(|j| j.step)
    }

    /// Whether the current avalanche is still relaxing.
    pub fn mid_avalanche(&self) -> bool {
        self.core.avalanche.is_some()
    }

    /// Takes the last message (a finished command's note or an error).
    pub fn take_message(&mut self) -> Option<String> {
        self.message.take()
    }

    /// The reference of the Δℓ map: the pinned state, else the last stroboscopic state T.
    pub fn reference(&self) -> &[i32] {
        match &self.core.reference {
            Some(r) => r,
            None => self
                .strobo
                .last()
                .map(|s| s.conf.as_slice())
                .unwrap_or(&self.initial),
        }
    }

    /// Whether the reference was pinned by hand.
    pub fn reference_pinned(&self) -> bool {
        self.core.reference.is_some()
    }

    /// A 64-bit hash of everything a command can change: configuration, strain, cycle position,
    /// protocol and read-out results.
    pub fn state_hash(&self) -> u64 {
        let c = &self.core;
        let mut h = c.lat.hash();
        let mut mix = |v: u64| h = model::rng::mix64(h ^ v);
        mix(c.lat.strain_fixed() as u64);
        mix(c.quarter as u64);
        mix(c.cycle);
        mix(c.ticks);
        mix(c.proto.amplitude.to_bits());
        mix(c.proto.phase as u64);
        mix(c.proto.readout_max.to_bits());
        mix(c.proto.readout_points as u64);
        mix(c.proto.readout_phase as u64);
        mix(c.proto.max_cycles as u64);
        mix(c
            .reference
            .as_ref()
            .map(|r| model::config_hash(r))
            .unwrap_or(1));
        for r in &self.readouts {
            for p in &r.points {
                mix(p.0.to_bits());
                mix(p.1.to_bits());
                mix(p.2.to_bits());
            }
        }
        h
    }

    fn lens(&self) -> Lens {
        Lens {
            avalanches: self.avalanches.len(),
            curve: self.curve.len(),
            strobo: self.strobo.len(),
            readouts: self.readouts.len(),
        }
    }

    fn checkpoint(&mut self) {
        if self
            .checkpoints
            .last()
            .is_some_and(|c| c.log_len == self.log.len())
        {
            self.checkpoints.pop();
        }
        let cp = Checkpoint {
            log_len: self.log.len(),
            core: self.core.clone(),
            lens: self.lens(),
        };
        self.checkpoints.push(cp);
        if self.checkpoints.len() > MAX_CHECKPOINTS {
            // Keep the first and thin the rest: rewinds stay exact, just re-simulate more.
            let last = self.checkpoints.len() - 1;
            let mut k = 0;
            self.checkpoints.retain(|_| {
                k += 1;
                k == 1 || k % 2 == 1 || k == last + 1
            });
        }
    }

    /// Starts a command. Settings apply at once; driving commands run under [`Session::work`].
    pub fn start(&mut self, step: Step) -> Result<(), String> {
        self.start_limited(step, None)
    }

    /// Starts a command that stops after `limit` units if given (a recorded partial step).
    pub fn start_limited(&mut self, step: Step, limit: Option<u64>) -> Result<(), String> {
        if self.job.is_some() {
            return Err("a command is already running (Esc cancels it)".into());
        }
        self.checkpoint();
        let p = &mut self.core.proto;
        let scale = self.core.lat.scale();
        let check = |what: &str, v: f64| {
            check_amplitude(what, v, scale)
                .map(|_| ())
                .map_err(|e| e.to_string())
        };
        match step {
            Step::SetAmplitude(a) => {
                check("ε_T", a)?;
                p.amplitude = a;
                self.new_epoch();
                self.finish_instant(step);
                return Ok(());
            }
            Step::SetPhase(ph) => {
                p.phase = if ph < 0 { -1 } else { 1 };
                self.new_epoch();
                self.finish_instant(step);
                return Ok(());
            }
            Step::SetReadout { max, points } => {
                check("ε_R", max)?;
                if !(1..=1000).contains(&points) {
                    return Err(format!(
                        "read-out of {points} points: expected 1 to 1000 points"
                    ));
                }
                p.readout_max = max;
                p.readout_points = points;
                self.finish_instant(step);
                return Ok(());
            }
            Step::SetReadoutPhase(ph) => {
                p.readout_phase = if ph < 0 { -1 } else { 1 };
                self.finish_instant(step);
                return Ok(());
            }
            Step::SetMaxCycles(n) => {
                p.max_cycles = n.max(1);
                self.finish_instant(step);
                return Ok(());
            }
            Step::PinReference => {
                self.core.reference = Some(Arc::new(self.core.lat.configuration().to_vec()));
                self.finish_instant(step);
                return Ok(());
            }
            Step::Readout => {
                if self.core.avalanche.is_some() || self.core.lat.strain_fixed() != 0 {
                    return Err(
                        "a read-out starts from a zero-strain state: finish the half or full cycle first"
                            .into(),
                    );
                }
                let antipode = self.core.quarter == 2;
                let p = &self.core.proto;
                let grid = p.readout_amplitudes();
                let (forward, first) = (
                    if antipode { Phase::Out } else { Phase::In },
                    if p.readout_phase < 0 {
                        Phase::Out
                    } else {
                        Phase::In
                    },
                );
                let pred = predict_state(&self.core.lat, p.amplitude, forward, first, &grid);
                self.readouts.push(Readout {
                    from_cycle: self.core.cycle,
                    amplitude: p.amplitude,
                    phase: p.readout_phase,
                    antipode,
                    points: Vec::new(),
                    preisach: grid.into_iter().zip(pred).collect(),
                });
            }
            _ => {}
        }
        self.job = Some(Job {
            step,
            units: 0,
            segments: 0,
            cycles: 0,
            slipped: false,
            start_events: self.avalanches.len(),
            start_ticks: self.core.ticks,
            limit,
        });
        Ok(())
    }

    fn finish_instant(&mut self, step: Step) {
        let t = self.core.ticks;
        self.push_log(Done { step, units: None }, t);
    }

    fn push_log(&mut self, d: Done, ticks_before: u64) {
        self.log.push(d);
        self.hashes.push(self.state_hash());
        self.log_ticks.push((ticks_before, self.core.ticks));
    }

    /// A new training epoch (new amplitude or phase): the limit-cycle search starts over, with
    /// the current state as T_0 when it is at a cycle boundary.
    fn new_epoch(&mut self) {
        let c = &mut self.core;
        c.state = CycleState::Training(0);
        c.epoch_cycles = 0;
        c.detector = CycleDetector::new(c.lat.cells());
        if c.quarter == 0 && c.avalanche.is_none() && c.lat.strain_fixed() == 0 {
            let h = c.lat.hash();
            c.detector.record(c.lat.configuration(), h);
            c.cycle_slips0 = c.lat.slips();
        }
    }

    /// Cancels the running command; what it did so far stays, and is recorded as a partial step.
    pub fn cancel(&mut self) {
        if let Some(job) = self.job.take() {
            self.message = Some(format!(
                "{} cancelled after {} engine steps (read-out: points)",
                job.step.label(),
                job.units
            ));
            self.push_log(
                Done {
                    step: job.step,
                    units: Some(job.units),
                },
                job.start_ticks,
            );
        }
    }

    /// Works on the running command within `budget`. Returns true when it has finished (or there
    /// was none). An engine error ends the command and is reported by [`Session::take_message`].
    pub fn work(&mut self, budget: Budget) -> bool {
        let Some(mut job) = self.job.take() else {
            return true;
        };
        let t0 = Instant::now();
        let mut k = 0u64;
        let done = loop {
            let cap = match (budget, job.limit) {
                (Budget::Units(n), Some(l)) => Some(n.min(l)),
                (Budget::Units(n), None) => Some(n),
                (_, l) => l,
            };
            if let Some(n) = cap
                && job.units >= n
            {
                break Ok(Some(Done {
                    step: job.step,
                    units: Some(job.units),
                }));
            }
            if let Budget::Time(d) = budget
                && k % 16 == 15
                && t0.elapsed() >= d
            {
                break Ok(None);
            }
            k += 1;
            match self.unit(&mut job) {
                Ok(true) => {
                    break Ok(Some(Done {
                        step: job.step,
                        units: match (budget, job.limit) {
                            (Budget::Units(_), _) | (_, Some(_)) => Some(job.units),
                            _ => None,
                        },
                    }));
                }
                Ok(false) => {}
                Err(e) => break Err(e),
            }
        };
        match done {
            Ok(None) => {
                self.job = Some(job);
                false
            }
            Ok(Some(d)) => {
                self.push_log(d, job.start_ticks);
                true
            }
            Err(e) => {
                self.message = Some(format!("{} stopped: {e}", job.step.label()));
                self.push_log(
                    Done {
                        step: job.step,
                        units: Some(job.units),
                    },
                    job.start_ticks,
                );
                true
            }
        }
    }

    /// One unit of a job; true when the job is complete.
    fn unit(&mut self, job: &mut Job) -> Result<bool, String> {
        if job.step == Step::Readout {
            return self.readout_point(job);
        }
        let t = self.tick().map_err(|e| e.to_string())?;
        job.units += 1;
        match t {
            Tick::Slip => job.slipped = true,
            Tick::AvalancheEnd => job.slipped = true,
            Tick::SegmentEnd => {
                job.segments += 1;
                if self.core.quarter == 0 {
                    job.cycles += 1;
                }
            }
        }
        let q = self.core.quarter;
        let seg_end = t == Tick::SegmentEnd;
        let finished = match job.step {
            Step::Slip => job.slipped,
            Step::Avalanche => t == Tick::AvalancheEnd,
            Step::Quarter => seg_end,
            Step::Half => seg_end && q.is_multiple_of(2),
            Step::Cycle => seg_end && q == 0,
            Step::Cycles(n) => seg_end && q == 0 && job.cycles >= n as u64,
            Step::UntilLimitCycle => {
                if seg_end && q == 0 {
                    match self.core.state {
                        CycleState::Limit { .. } => true,
                        CycleState::Training(c) if c >= self.core.proto.max_cycles as u64 => {
                            self.core.state = CycleState::NoLimit(c);
                            true
                        }
                        _ => false,
                    }
                } else {
                    false
                }
            }
            _ => true,
        };
        if !finished
            && matches!(job.step, Step::Slip | Step::Avalanche)
            && job.segments >= 4
            && !job.slipped
        {
            self.message =
                Some("no plastic event in a whole cycle: the response is elastic".into());
            return Ok(true);
        }
        if finished
            && matches!(job.step, Step::Avalanche | Step::Slip)
            && self.avalanches.len() > job.start_events
        {
            let a = self.avalanches.last().copied();
            if let Some(a) = a {
                self.message = Some(format!(
                    "avalanche of {} slips at ε = {:.5}",
                    a.size, a.strain
                ));
            }
        }
        if finished && job.step == Step::UntilLimitCycle {
            self.message = Some(match self.core.state {
                CycleState::Limit {
                    transient,
                    period,
                    class,
                } => {
                    format!(
                        "limit cycle ({}) of period {period} after {transient} transient cycles",
                        class.name()
                    )
                }
                CycleState::NoLimit(c) => format!("no limit cycle within {c} cycles"),
                CycleState::Training(c) => format!("{c} cycles"),
            });
        }
        Ok(finished)
    }

    /// One engine tick on the main lattice.
    fn tick(&mut self) -> Result<Tick, ModelError> {
        let c = &mut self.core;
        c.ticks += 1;
        let mut obs = Counter {
            per_cell: &mut c.slips_per_cell,
            footprint: &mut c.footprint,
            visited: &mut c.visited,
        };
        if let Some(mut open) = c.avalanche {
            let k = c.lat.relax_step(&mut obs)?;
            open.size += k;
            let cap = c.lat.params().effective_avalanche_cap();
            if open.size > cap {
                return Err(ModelError::AvalancheCap {
                    strain: c.lat.strain(),
                    slips: open.size,
                    cells: Vec::new(),
                });
            }
            c.avalanche = Some(open);
            if c.lat.is_stable() {
                self.close_avalanche();
                return Ok(Tick::AvalancheEnd);
            }
            return Ok(Tick::Slip);
        }
        let target = {
            let a = c.lat.scale().strain_to_fixed(c.proto.amplitude) * c.proto.phase as i64;
            match c.quarter {
                0 => a,
                2 => -a,
                _ => 0,
            }
        };
        let before = c.lat.macro_stress();
        let strain_before = c.lat.strain();
        match c.lat.advance(target, &mut NoObserver)? {
            model::Advance::Reached => {
                c.quarter = (c.quarter + 1) % 4;
                let (strain, stress) = (c.lat.strain(), c.lat.macro_stress());
                let cycle = c.cycle;
                self.curve.push(LoopPoint {
                    strain,
                    stress,
                    cycle,
                });
                if self.core.quarter == 0 {
                    self.end_cycle();
                }
                Ok(Tick::SegmentEnd)
            }
            model::Advance::Triggered(j) => {
                // `advance` slipped j without reporting to our counter: count it here.
                c.footprint.iter_mut().for_each(|f| *f = 0);
                c.footprint[j] = 1;
                let l = c.lat.configuration()[j];
                c.visited[j] = (c.visited[j].0.min(l), c.visited[j].1.max(l));
                c.slips_per_cell[j] = c.slips_per_cell[j].saturating_add(1);
                let strain = c.lat.strain();
                let before_at = before + 2.0 * (strain - strain_before);
                c.avalanche = Some(Open {
                    trigger: j,
                    strain,
                    before: before_at,
                    size: 1,
                });
                let cycle = c.cycle;
                self.curve.push(LoopPoint {
                    strain,
                    stress: before_at,
                    cycle,
                });
                if self.core.lat.is_stable() {
                    self.close_avalanche();
                    return Ok(Tick::AvalancheEnd);
                }
                Ok(Tick::Slip)
            }
        }
    }

    fn close_avalanche(&mut self) {
        let c = &mut self.core;
        let Some(open) = c.avalanche.take() else {
            return;
        };
        let rec = AvalancheRecord {
            cycle: c.cycle,
            strain: open.strain,
            size: open.size,
            trigger: open.trigger,
            stress_before: open.before,
            stress_after: c.lat.macro_stress(),
            tick: c.ticks,
        };
        self.curve.push(LoopPoint {
            strain: rec.strain,
            stress: rec.stress_after,
            cycle: rec.cycle,
        });
        self.avalanches.push(rec);
    }

    fn end_cycle(&mut self) {
        let c = &mut self.core;
        c.cycle += 1;
        let conf = Arc::new(c.lat.configuration().to_vec());
        let h = c.lat.hash();
        c.epoch_cycles += 1;
        // Once a cycle is found the detector has done its job (the state is periodic).
        if !matches!(c.state, CycleState::Limit { .. }) {
            if c.detector.states() > 0 {
                c.detector.cycle_done(c.lat.slips() - c.cycle_slips0);
            } else {
                c.epoch_cycles = 0;
            }
            c.cycle_slips0 = c.lat.slips();
            let found = c.detector.record(&conf, h);
            c.state = match found {
                Some(lc) => CycleState::Limit {
                    transient: lc.transient as u64,
                    period: lc.period as u64,
                    class: lc.class,
                },
                None => CycleState::Training(c.epoch_cycles),
            };
        }
        let tick = c.ticks;
        self.strobo.push(Strobe { conf, tick });
    }

    fn readout_point(&mut self, job: &mut Job) -> Result<bool, String> {
        let amps = self.core.proto.readout_amplitudes();
        let k = job.units as usize;
        if k >= amps.len() {
            return Ok(true);
        }
        let lat = &self.core.lat;
        let amp = lat.scale().strain_to_fixed(amps[k]);
        let phase = if self.core.proto.readout_phase < 0 {
            Phase::Out
        } else {
            Phase::In
        };
        let pts = parallel_readout(lat, &[amp], phase).map_err(|e| e.to_string())?;
        if let (Some(r), Some(p)) = (self.readouts.last_mut(), pts.first()) {
            r.points.push((amps[k], p.d_st, p.d_m));
        }
        job.units += 1;
        let finished = job.units as usize >= amps.len();
        if finished && let Some(r) = self.readouts.last() {
            let best = r
                .points
                .iter()
                .skip(1)
                .fold(None::<(f64, f64)>, |b, p| match b {
                    Some(bb) if bb.1 <= p.1 => Some(bb),
                    _ => Some((p.0, p.1)),
                });
            self.message = Some(match best {
                Some((e, d)) => format!("read-out done: smallest d_st = {d:.4} at ε_R = {e:.4}"),
                None => "read-out done".into(),
            });
        }
        Ok(finished)
    }

    /// Runs a command to completion (headless use).
    pub fn run(&mut self, step: Step) -> Result<(), String> {
        self.start(step)?;
        self.work(Budget::Unlimited);
        Ok(())
    }

    /// Re-applies a recorded command exactly (partial ones stop at their unit count).
    pub fn apply(&mut self, d: Done) -> Result<(), String> {
        self.start_limited(d.step, d.units)?;
        self.work(Budget::Unlimited);
        if let Some(last) = self.log.last_mut() {
            last.units = d.units;
        }
        Ok(())
    }

    /// The tick of the previous event (the end of the last avalanche before now, or 0): the
    /// target of "step back".
    pub fn previous_event_tick(&self) -> u64 {
        let now = self.core.ticks;
        self.avalanches
            .iter()
            .rev()
            .map(|a| a.tick)
            .find(|&t| t < now)
            .unwrap_or(0)
    }

    /// The tick at which cycle `n` ended (0: the start), if it has been run.
    pub fn cycle_tick(&self, n: u64) -> Option<u64> {
        self.strobo.get(n as usize).map(|s| s.tick)
    }

    /// Goes back to the state right after tick `t` (a finished or cancelled command is cut at
    /// that tick), by restoring the nearest earlier checkpoint and re-running the history. The
    /// cut history is what a save records.
    pub fn rewind_to_tick(&mut self, t: u64) -> Result<(), String> {
        if self.job.is_some() {
            self.cancel();
        }
        if t >= self.core.ticks {
            return Ok(());
        }
        let keep = self.log_ticks.iter().take_while(|x| x.1 <= t).count();
        let partial = (keep < self.log.len() && self.log_ticks[keep].0 < t)
            .then(|| (self.log[keep].step, t - self.log_ticks[keep].0));
        let old = self.log.clone();
        let idx = self
            .checkpoints
            .iter()
            .rposition(|c| c.log_len <= keep)
            .unwrap_or(0);
        self.checkpoints.truncate(idx + 1);
        let cp = self.checkpoints[idx].clone();
        self.core = cp.core;
        self.avalanches.truncate(cp.lens.avalanches);
        self.curve.truncate(cp.lens.curve);
        self.strobo.truncate(cp.lens.strobo);
        self.readouts.truncate(cp.lens.readouts);
        self.log.truncate(cp.log_len);
        self.hashes.truncate(cp.log_len);
        self.log_ticks.truncate(cp.log_len);
        for d in &old[cp.log_len..keep] {
            self.apply(*d)?;
        }
        if let Some((step, n)) = partial {
            self.apply(Done {
                step,
                units: Some(n),
            })?;
        }
        self.message = None;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup(amplitude: f64) -> Setup {
        Setup {
            params: ModelParams::with_size(8),
            seed: 7,
            preparation: Preparation::POORLY_AGED,
            protocol: Protocol {
                amplitude,
                readout_points: 4,
                max_cycles: 200,
                ..Protocol::default()
            },
        }
    }

    #[test]
    fn cycles_train_to_a_limit_cycle_and_replay_exactly() {
        let mut s = Session::new(setup(0.03)).unwrap();
        s.run(Step::Avalanche).unwrap();
        assert_eq!(s.avalanches().len(), 1);
        assert!(s.avalanches()[0].size >= 1);
        s.run(Step::Quarter).unwrap();
        s.run(Step::UntilLimitCycle).unwrap();
        assert!(
            matches!(s.cycle_state(), CycleState::Limit { .. }),
            "{:?}",
            s.cycle_state()
        );
        assert_eq!(s.quarter(), 0);
        assert_eq!(s.lattice().strain_fixed(), 0);
        s.run(Step::Readout).unwrap();
        let r = &s.readouts()[0];
        assert_eq!(r.points.len(), 4);
        // In a monoperiodic limit cycle, a read-out at ε_R = ε_T returns exactly to T.
        let hash = s.state_hash();
        // Replaying the log gives the same hashes, step by step.
        let mut t = Session::new(setup(0.03)).unwrap();
        for d in s.log().to_vec() {
            t.apply(d).unwrap();
        }
        assert_eq!(t.hashes(), s.hashes());
        assert_eq!(t.state_hash(), hash);
    }

    #[test]
    fn rewind_restores_the_exact_state() {
        let mut s = Session::new(setup(0.05)).unwrap();
        s.run(Step::Cycle).unwrap();
        let after_one = (s.state_hash(), s.avalanches().len(), s.curve().len());
        let t1 = s.ticks();
        s.run(Step::Cycles(2)).unwrap();
        s.run(Step::Avalanche).unwrap();
        // Step back one avalanche, then go back to the end of cycle 1.
        let back = s.previous_event_tick();
        s.rewind_to_tick(back).unwrap();
        assert_eq!(s.ticks(), back);
        assert_eq!(s.cycle_tick(1), Some(t1));
        s.rewind_to_tick(t1).unwrap();
        assert_eq!(
            (s.state_hash(), s.avalanches().len(), s.curve().len()),
            after_one
        );
        // The cut history replays to the same state.
        let mut t = Session::new(setup(0.05)).unwrap();
        for d in s.log().to_vec() {
            t.apply(d).unwrap();
        }
        assert_eq!(t.state_hash(), s.state_hash());
    }

    #[test]
    fn a_time_sliced_run_equals_an_unlimited_one() {
        let mut a = Session::new(setup(0.05)).unwrap();
        a.run(Step::Cycles(2)).unwrap();
        let mut b = Session::new(setup(0.05)).unwrap();
        b.start(Step::Cycles(2)).unwrap();
        // Budget::Units counts the job's total units: raise it step by step like frames would.
        let mut slices = 0u64;
        while !b.work(Budget::Time(std::time::Duration::ZERO)) {
            slices += 1;
        }
        assert!(slices > 1);
        assert_eq!(a.state_hash(), b.state_hash());
        // Cancelling mid-way records a partial step that replays to the same state.
        let mut c = Session::new(setup(0.05)).unwrap();
        c.start(Step::Cycle).unwrap();
        c.work(Budget::Units(5));
        c.cancel();
        assert!(c.log()[0].units.is_some());
        let mut d = Session::new(setup(0.05)).unwrap();
        d.apply(c.log()[0]).unwrap();
        assert_eq!(d.state_hash(), c.state_hash());
    }

    #[test]
    fn bad_commands_are_refused_with_a_reason() {
        let mut s = Session::new(setup(0.05)).unwrap();
        s.run(Step::Quarter).unwrap();
        let e = s.start(Step::Readout).unwrap_err();
        assert!(e.contains("zero-strain"), "{e}");
        let e = s.start(Step::SetAmplitude(1e9)).unwrap_err();
        assert!(e.contains("amplitude"), "{e}");
    }
}
