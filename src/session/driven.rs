//! The part of a session that a checkpoint copies: the lattice, the protocol settings, the cycle
//! driver and the limit-cycle search of the current training epoch, and the per-cell counters the
//! explorer maps. A tick here is one tick of the one cycle driver ([`CycleDriver`]); what it did
//! is written into the [`History`].

use std::sync::Arc;

use super::history::{AvalancheRecord, History, LoopPoint};
use super::step::Protocol;
use crate::model::{Lattice, ModelError, Observer, SlipEvent};
use crate::protocol::{CycleClass, CycleDriver, LimitSearch, Phase, Tick};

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
    /// No repeat within the training budget (this many cycles of the epoch); the search has
    /// stopped (a later repeat is not looked for until the amplitude or phase changes).
    NoLimit(u64),
}

impl std::fmt::Display for CycleState {
    /// Plain English, as a replay summary prints it.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let cycles = |n: u64| {
            if n == 1 {
                "1 cycle".to_string()
            } else {
                format!("{n} cycles")
            }
        };
        match *self {
            CycleState::Training(c) => write!(f, "training, no repeat in {}", cycles(c)),
            CycleState::Limit {
                transient,
                period,
                class,
            } => {
                let kind = match class {
                    CycleClass::Elastic => "elastic",
                    CycleClass::Plastic1 => "plastic",
                    CycleClass::Multi(_) => "multiperiodic",
                    CycleClass::None => "unclassified",
                };
                write!(
                    f,
                    "{kind} limit cycle of period {period}, reached after {} of transient",
                    cycles(transient)
                )
            }
            CycleState::NoLimit(c) => write!(f, "no limit cycle within {}", cycles(c)),
        }
    }
}

/// The phase of a protocol's ±1.
pub(super) fn phase_of(sign: i8) -> Phase {
    if sign < 0 { Phase::Out } else { Phase::In }
}

/// The state a checkpoint clones.
#[derive(Debug, Clone)]
pub(super) struct Driven {
    pub(super) lat: Lattice,
    pub(super) proto: Protocol,
    pub(super) driver: CycleDriver,
    search: LimitSearch,
    pub(super) state: CycleState,
    pub(super) slips_per_cell: Vec<u32>,
    pub(super) footprint: Vec<u32>,
    pub(super) visited: Vec<(i32, i32)>,
    pub(super) reference: Option<Arc<Vec<i32>>>,
    /// The cycle at whose end the epoch's limit-cycle search took its T_0.
    pub(super) t0_cycle: u64,
}

/// Counts every slip per cell; the first slip of a new avalanche clears the footprint.
struct Counter<'a> {
    per_cell: &'a mut [u32],
    footprint: &'a mut [u32],
    visited: &'a mut [(i32, i32)],
    new_avalanche: bool,
}

impl Observer for Counter<'_> {
    fn slip(&mut self, e: &SlipEvent) {
        if self.new_avalanche {
            self.footprint.fill(0);
            self.new_avalanche = false;
        }
        let v = &mut self.visited[e.cell];
        *v = (v.0.min(e.ell_after), v.1.max(e.ell_after));
        self.per_cell[e.cell] = self.per_cell[e.cell].saturating_add(1);
        self.footprint[e.cell] = self.footprint[e.cell].saturating_add(1);
    }
}

impl Driven {
    /// The state of a prepared glass under `proto`, at the start of a cycle and of an epoch.
    pub(super) fn new(lat: Lattice, proto: Protocol) -> Driven {
        let n2 = lat.cells();
        let amp = lat.scale().strain_to_fixed(proto.amplitude);
        let driver = CycleDriver::new(&lat, amp, phase_of(proto.phase));
        let mut c = Driven {
            search: LimitSearch::pending(n2),
            lat,
            proto,
            driver,
            state: CycleState::Training(0),
            slips_per_cell: vec![0; n2],
            footprint: vec![0; n2],
            visited: vec![(0, 0); n2],
            reference: None,
            t0_cycle: 0,
        };
        c.new_epoch();
        c
    }

    /// Sets the training amplitude and phase from the protocol and starts a new training epoch.
    pub(super) fn retune(&mut self) {
        let amp = self.lat.scale().strain_to_fixed(self.proto.amplitude);
        self.driver.set_amplitude(amp);
        self.driver.set_phase(phase_of(self.proto.phase));
        self.new_epoch();
    }

    /// A new training epoch (new amplitude or phase): the limit-cycle search starts over, with
    /// the current state as T_0 when it is at a cycle boundary, else with the next cycle end.
    fn new_epoch(&mut self) {
        self.state = CycleState::Training(0);
        let now = self.driver.at_cycle_start() && self.lat.strain_fixed() == 0;
        self.t0_cycle = self.driver.cycles() + u64::from(!now);
        self.search = if now {
            LimitSearch::start(&self.lat)
        } else {
            LimitSearch::pending(self.lat.cells())
        };
    }

    /// One tick of the driver on the lattice; what it did goes into `h`.
    pub(super) fn tick(&mut self, h: &mut History) -> Result<Tick, ModelError> {
        let cycle = self.driver.cycles();
        let mut counter = Counter {
            per_cell: &mut self.slips_per_cell,
            footprint: &mut self.footprint,
            visited: &mut self.visited,
            new_avalanche: !self.driver.mid_avalanche(),
        };
        let t = self.driver.tick(&mut self.lat, &mut counter)?;
        let tick = self.driver.ticks();
        if let Tick::Triggered { start, .. } = t {
            h.curve.push(LoopPoint {
                strain: start.strain,
                stress: start.stress_before,
                cycle,
                tick,
            });
        }
        if let Some(a) = t.settled() {
            h.curve.push(LoopPoint {
                strain: a.start.strain,
                stress: a.stress_after,
                cycle,
                tick,
            });
            h.push_avalanche(AvalancheRecord {
                cycle,
                strain: a.start.strain,
                size: a.slips,
                trigger: a.start.trigger,
                stress_before: a.start.stress_before,
                stress_after: a.stress_after,
                tick,
            });
        }
        if let Tick::LegEnd { quarter } = t {
            h.curve.push(LoopPoint {
                strain: self.lat.strain(),
                stress: self.lat.macro_stress(),
                cycle,
                tick,
            });
            if quarter == 3 {
                self.end_cycle(h);
            }
        }
        Ok(t)
    }

    /// A cycle ended: the stroboscopic state is recorded and the limit-cycle search goes on
    /// (once a cycle is found it has done its job: the state is periodic).
    fn end_cycle(&mut self, h: &mut History) {
        let conf = Arc::new(self.lat.configuration().to_vec());
        if let CycleState::Training(_) = self.state {
            self.state = match self.search.cycle_end(&self.lat) {
                Some(lc) => CycleState::Limit {
                    transient: lc.transient as u64,
                    period: lc.period as u64,
                    class: lc.class,
                },
                None => {
                    let c = self.search.cycles() as u64;
                    if c >= self.proto.max_cycles as u64 {
                        // The search covers the training budget 𝒩_T, as `qmep train` does; past
                        // it the states it keeps would grow without bound on a long run.
                        self.search = LimitSearch::pending(0);
                        CycleState::NoLimit(c)
                    } else {
                        CycleState::Training(c)
                    }
                }
            };
        }
        h.end_cycle(conf, self.driver.ticks(), self.driver.cycles());
    }
}
