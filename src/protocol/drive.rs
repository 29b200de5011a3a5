//! The one resumable cycle driver: oscillatory driving 0 → ±ε → 0 → ∓ε → 0, one *tick* at a
//! time, under a budget the caller chooses. Training (`qmep train`, the ensembles), read-outs, the
//! explorer's session and the graph's check against direct simulation all drive through it.
//!
//! A tick is the finest unit of the quasi-static dynamics: either the strain moves along the
//! current leg up to the next instability, whose trigger cell slips ([`Lattice::advance`]), or
//! up to the end of the leg; or the open avalanche takes one relaxation step
//! ([`Lattice::relax_step`]: one slip, or one synchronous sweep). The sequence of engine calls is
//! exactly the one [`Lattice::drive_to_fixed`] makes for the same legs, so results are bit for bit
//! those of [`super::full_cycle`]; and the same two loop detectors run (Brent's, on the
//! configuration hash, inside an avalanche and across avalanches at one strain), so an endless
//! avalanche is reported with the same error.
//!
//! Because a tick is small (one slip), a caller can stop after any tick and resume later: the
//! explorer gives each frame a few milliseconds (`Budget::Time`), a replay an exact tick count
//! (`Budget::Ticks`), a headless run no limit; a [`Meter`] spends the budget and also watches a
//! stop flag (Ctrl-C), see [`super::budget`]. Where a run stops never changes what it computes.

use super::budget::{Meter, Status};
use super::cycle::Phase;
use crate::model::{Advance, Brent, Lattice, ModelError, Observer};

/// How an avalanche began.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AvalancheStart {
    /// The cell that reached its threshold first and slipped.
    pub trigger: usize,
    /// Applied strain at the trigger.
    pub strain: f64,
    /// Macroscopic stress at the trigger strain, just before the trigger slipped.
    pub stress_before: f64,
    /// Direction of the driving: +1 forward, −1 backward.
    pub drive_dir: i8,
}

/// A settled avalanche.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AvalancheEnd {
    /// How it began.
    pub start: AvalancheStart,
    /// Slips, the trigger's included.
    pub slips: u64,
    /// Macroscopic stress once it settled.
    pub stress_after: f64,
}

/// What one tick did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tick {
    /// The strain reached the end of quarter `quarter` of the cycle (0: at +phase·ε, 1: back at
    /// 0, 2: at −phase·ε, 3: back at 0, which completes the cycle).
    LegEnd {
        /// The quarter just completed.
        quarter: u8,
    },
    /// A cell reached its threshold and slipped: an avalanche began (and settled at once when
    /// `settled` is set).
    Triggered {
        /// How it began.
        start: AvalancheStart,
        /// The avalanche, when the trigger slip left the lattice stable.
        settled: Option<AvalancheEnd>,
    },
    /// One relaxation step of the open avalanche.
    Relaxed {
        /// Slips in the step (1 under the sequential rule).
        slips: u64,
        /// The avalanche, when this step settled it.
        settled: Option<AvalancheEnd>,
    },
}

impl Tick {
    /// The avalanche this tick settled, if any.
    pub fn settled(&self) -> Option<AvalancheEnd> {
        match *self {
            Tick::LegEnd { .. } => None,
            Tick::Triggered { settled, .. } | Tick::Relaxed { settled, .. } => settled,
        }
    }

    /// Whether this tick completed a whole cycle.
    pub fn ends_cycle(&self) -> bool {
        matches!(self, Tick::LegEnd { quarter: 3 })
    }
}

/// What a light tick ([`CycleDriver::step`]) did: a [`Tick`] without the avalanche's details.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LightTick {
    /// The strain reached the end of quarter `quarter` (as [`Tick::LegEnd`]).
    LegEnd {
        /// The quarter just completed.
        quarter: u8,
    },
    /// A slip or a relaxation step: an avalanche began or went on ([`Tick::Triggered`],
    /// [`Tick::Relaxed`]).
    Avalanche {
        /// Whether the lattice is stable again: the avalanche ended.
        settled: bool,
    },
}

impl LightTick {
    /// Whether this step completed a whole cycle.
    pub fn ends_cycle(self) -> bool {
        self == LightTick::LegEnd { quarter: 3 }
    }
}

/// An avalanche being relaxed.
#[derive(Debug, Clone, Copy)]
struct Open {
    start: AvalancheStart,
    /// Slips after the trigger (the count the avalanche cap applies to).
    relax_slips: u64,
    loops: Brent,
}

/// Drives a lattice around cycles of amplitude ε and a phase, tick by tick. It holds no lattice:
/// each call is given the one it drives, which must be the one it started with (or a faithful
/// copy). See the module docs.
#[derive(Debug, Clone)]
pub struct CycleDriver {
    amp: i64,
    phase: Phase,
    quarter: u8,
    cycles: u64,
    ticks: u64,
    open: Option<Open>,
    /// Avalanches that follow each other at one strain can return to a configuration already
    /// seen (a cell left exactly at threshold): then the drive would never advance.
    at_strain: i64,
    drive_loops: Brent,
}

impl CycleDriver {
    /// A driver at the start of a cycle of amplitude `amp` (engine units, ≥ 0; see
    /// [`Lattice::strain_target`]) for `lat` in its current (stable) state. The first leg goes
    /// from the current strain to phase·amp.
    pub fn new(lat: &Lattice, amp: i64, phase: Phase) -> CycleDriver {
        CycleDriver {
            amp,
            phase,
            quarter: 0,
            cycles: 0,
            ticks: 0,
            open: None,
            at_strain: lat.strain_fixed(),
            drive_loops: Brent::new(lat.hash()),
        }
    }

    /// The amplitude (engine units).
    pub fn amplitude(&self) -> i64 {
        self.amp
    }

    /// Changes the amplitude; the leg in progress heads for the new turning point.
    pub fn set_amplitude(&mut self, amp: i64) {
        self.amp = amp;
    }

    /// The phase of the cycles.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// Changes the phase; the leg in progress heads for the new turning point.
    pub fn set_phase(&mut self, phase: Phase) {
        self.phase = phase;
    }

    /// The quarter being driven (0: toward +phase·ε, 1: back to 0, 2: toward −phase·ε, 3: back
    /// to 0).
    pub fn quarter(&self) -> u8 {
        self.quarter
    }

    /// Completed cycles.
    pub fn cycles(&self) -> u64 {
        self.cycles
    }

    /// Ticks done.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// Whether an avalanche is being relaxed (the lattice is unstable between ticks).
    pub fn mid_avalanche(&self) -> bool {
        self.open.is_some()
    }

    /// Whether the driver stands at a cycle boundary: at the start of quarter 0, no avalanche
    /// open. (The strain is then 0 once a cycle has been driven.)
    pub fn at_cycle_start(&self) -> bool {
        self.quarter == 0 && self.open.is_none()
    }

    /// The strain (engine units) the leg in progress heads for.
    pub fn target(&self) -> i64 {
        let a = self.phase.sign() * self.amp;
        match self.quarter {
            0 => a,
            2 => -a,
            _ => 0,
        }
    }

    /// One tick on `lat`; every slip is reported to `obs`. The avalanches it reports carry the
    /// macroscopic stress Σ before and after (an O(N²) sum each); a caller that never reads Σ
    /// takes the same tick lighter with [`CycleDriver::step`].
    pub fn tick<O: Observer>(
        &mut self,
        lat: &mut Lattice,
        obs: &mut O,
    ) -> Result<Tick, ModelError> {
        self.tick_as::<O, true>(lat, obs)
    }

    /// One tick on `lat`, exactly as [`CycleDriver::tick`] (the same engine calls, so the same
    /// lattice afterwards), but without measuring Σ: it says only whether a leg ended. This is
    /// the tick of headless training, read-outs and the other drives that never show a stress;
    /// Σ is an O(N²) sum, and reading it twice per avalanche was a quarter of the cost of a
    /// training at N = 16. An avalanche that a `step` opened and a `tick` closes reports
    /// NaN as its `stress_before`.
    #[inline]
    pub fn step<O: Observer>(
        &mut self,
        lat: &mut Lattice,
        obs: &mut O,
    ) -> Result<LightTick, ModelError> {
        Ok(match self.tick_as::<O, false>(lat, obs)? {
            Tick::LegEnd { quarter } => LightTick::LegEnd { quarter },
            Tick::Triggered { settled, .. } | Tick::Relaxed { settled, .. } => {
                LightTick::Avalanche {
                    settled: settled.is_some(),
                }
            }
        })
    }

    /// The one tick, measuring Σ when `MEASURE` (else its fields are NaN). Inlined into both
    /// callers, so that `step` never builds the stresses nor copies a full [`Tick`] around.
    #[inline(always)]
    fn tick_as<O: Observer, const MEASURE: bool>(
        &mut self,
        lat: &mut Lattice,
        obs: &mut O,
    ) -> Result<Tick, ModelError> {
        self.ticks += 1;
        if let Some(open) = &mut self.open {
            let slips = lat.relax_step(obs)?;
            open.relax_slips += slips;
            if let Some(period) = open.loops.step(lat.hash()) {
                open.relax_slips += lat.confirm_loop(period, obs)?;
            }
            if open.relax_slips > lat.params().effective_avalanche_cap() {
                return Err(lat.cap_error(open.relax_slips, obs));
            }
            let settled = if lat.is_stable() {
                Some(self.close::<O, MEASURE>(lat, obs)?)
            } else {
                None
            };
            return Ok(Tick::Relaxed { slips, settled });
        }
        let target = self.target();
        let (strain0, stress0) = if MEASURE {
            (lat.strain(), lat.macro_stress())
        } else {
            (0.0, f64::NAN)
        };
        let drive_dir = if target >= lat.strain_fixed() { 1 } else { -1 };
        match lat.advance(target, obs)? {
            Advance::Reached => {
                let quarter = self.quarter;
                self.quarter = (quarter + 1) % 4;
                if self.quarter == 0 {
                    self.cycles += 1;
                }
                // A new leg is a new drive: its own loop detector.
                self.at_strain = lat.strain_fixed();
                self.drive_loops = Brent::new(lat.hash());
                Ok(Tick::LegEnd { quarter })
            }
            Advance::Triggered(trigger) => {
                let strain = lat.strain();
                let start = AvalancheStart {
                    trigger,
                    strain,
                    stress_before: if MEASURE {
                        stress0 + 2.0 * (strain - strain0)
                    } else {
                        f64::NAN
                    },
                    drive_dir,
                };
                self.open = Some(Open {
                    start,
                    relax_slips: 0,
                    loops: Brent::new(lat.hash()),
                });
                let settled = if lat.is_stable() {
                    Some(self.close::<O, MEASURE>(lat, obs)?)
                } else {
                    None
                };
                Ok(Tick::Triggered { start, settled })
            }
        }
    }

    /// Closes the settled avalanche and watches for avalanches that loop at one strain; Σ after
    /// it when `MEASURE` (else NaN).
    #[inline(always)]
    fn close<O: Observer, const MEASURE: bool>(
        &mut self,
        lat: &mut Lattice,
        obs: &mut O,
    ) -> Result<AvalancheEnd, ModelError> {
        let open = self.open.take().expect("an avalanche is open");
        let end = AvalancheEnd {
            start: open.start,
            slips: 1 + open.relax_slips,
            stress_after: if MEASURE {
                lat.macro_stress()
            } else {
                f64::NAN
            },
        };
        if lat.strain_fixed() != self.at_strain {
            self.at_strain = lat.strain_fixed();
            self.drive_loops = Brent::new(lat.hash());
        } else if let Some(period) = self.drive_loops.step(lat.hash()) {
            // The repeat's avalanches reach `obs` (slips and all) but are not ticks of their own.
            lat.confirm_drive_loop(period, self.target(), obs)?;
        }
        Ok(end)
    }

    /// Steps (light ticks, [`CycleDriver::step`]) until `done` says a step completed the work,
    /// or the meter runs out. Returns [`Status::Done`] with the work complete.
    pub fn run_steps_until<O: Observer>(
        &mut self,
        lat: &mut Lattice,
        obs: &mut O,
        meter: &mut Meter,
        mut done: impl FnMut(&CycleDriver, &Lattice, LightTick) -> bool,
    ) -> Result<Status, ModelError> {
        while meter.allow() {
            let s = self.step(lat, obs)?;
            if done(self, lat, s) {
                return Ok(Status::Done);
            }
        }
        Ok(Status::Paused)
    }

    /// Ticks until `done` says a tick completed the work, or the meter runs out. Returns
    /// [`Status::Done`] with the work complete.
    pub fn run_until<O: Observer>(
        &mut self,
        lat: &mut Lattice,
        obs: &mut O,
        meter: &mut Meter,
        mut done: impl FnMut(&CycleDriver, &Lattice, &Tick) -> bool,
    ) -> Result<Status, ModelError> {
        while meter.allow() {
            let t = self.tick(lat, obs)?;
            if done(self, lat, &t) {
                return Ok(Status::Done);
            }
        }
        Ok(Status::Paused)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ModelParams, NoObserver, Preparation, Recorder, build};
    use crate::protocol::Budget;
    use crate::protocol::full_cycle;

    fn lattice(seed: u64) -> Lattice {
        build(ModelParams::with_size(8), seed, Preparation::POORLY_AGED)
            .unwrap()
            .0
    }

    /// Drives `cycles` whole cycles tick by tick.
    fn drive(lat: &mut Lattice, amp: i64, phase: Phase, cycles: u64, obs: &mut Recorder) {
        let mut d = CycleDriver::new(lat, amp, phase);
        let mut m = Meter::unlimited();
        let s = d
            .run_until(lat, obs, &mut m, |d, _, _| d.cycles() == cycles)
            .unwrap();
        assert_eq!(s, Status::Done);
    }

    #[test]
    fn ticks_give_exactly_the_engines_cycles() {
        for (seed, eps, phase) in [
            (1, 0.05, Phase::In),
            (2, 0.08, Phase::Out),
            (3, 0.03, Phase::In),
        ] {
            let mut a = lattice(seed);
            let mut b = a.clone();
            let amp = a.strain_target(eps).unwrap();
            let (mut ra, mut rb) = (Recorder::default(), Recorder::default());
            for _ in 0..5 {
                full_cycle(&mut a, amp, phase, &mut ra).unwrap();
            }
            drive(&mut b, amp, phase, 5, &mut rb);
            assert_eq!(a.configuration(), b.configuration(), "seed {seed}");
            assert_eq!((a.hash(), a.strain_fixed()), (b.hash(), b.strain_fixed()));
            assert_eq!(ra.slips, rb.slips, "the same slips in the same order");
        }
    }

    #[test]
    fn avalanches_and_legs_are_reported() {
        let mut lat = lattice(4);
        let amp = lat.strain_target(0.06).unwrap();
        let mut d = CycleDriver::new(&lat, amp, Phase::In);
        let (mut legs, mut slips, mut avalanches) = (Vec::new(), 0, 0);
        while d.cycles() < 1 {
            let t = d.tick(&mut lat, &mut NoObserver).unwrap();
            if let Tick::LegEnd { quarter } = t {
                legs.push((quarter, lat.strain_fixed()));
            }
            if let Some(a) = t.settled() {
                slips += a.slips;
                avalanches += 1;
                assert!(a.start.drive_dir == 1 || a.start.drive_dir == -1);
            }
        }
        assert_eq!(legs, vec![(0, amp), (1, 0), (2, -amp), (3, 0)]);
        assert_eq!(slips, lat.slips());
        assert!(avalanches > 0);
        assert!(d.at_cycle_start() && !d.mid_avalanche());
    }

    #[test]
    fn steps_are_ticks_without_the_stress() {
        for (seed, eps) in [(6, 0.05), (7, 0.09)] {
            let mut a = lattice(seed);
            let mut b = a.clone();
            let amp = a.strain_target(eps).unwrap();
            let mut da = CycleDriver::new(&a, amp, Phase::In);
            let mut db = da.clone();
            let (mut ra, mut rb) = (Recorder::default(), Recorder::default());
            let mut settled = 0;
            while da.cycles() < 3 {
                let t = da.tick(&mut a, &mut ra).unwrap();
                let s = db.step(&mut b, &mut rb).unwrap();
                let want = match t {
                    Tick::LegEnd { quarter } => LightTick::LegEnd { quarter },
                    Tick::Triggered { settled, .. } | Tick::Relaxed { settled, .. } => {
                        LightTick::Avalanche {
                            settled: settled.is_some(),
                        }
                    }
                };
                assert_eq!(s, want, "seed {seed}, tick {}", da.ticks());
                assert_eq!(s.ends_cycle(), t.ends_cycle());
                if let Some(end) = t.settled() {
                    settled += 1;
                    // The measured tick's Σ is the lattice's, read where the avalanche ended.
                    assert_eq!(end.stress_after.to_bits(), a.macro_stress().to_bits());
                }
                assert_eq!((a.hash(), a.strain_fixed()), (b.hash(), b.strain_fixed()));
            }
            assert!(settled > 0, "seed {seed}: no avalanche, nothing compared");
            assert_eq!((da.ticks(), da.quarter()), (db.ticks(), db.quarter()));
            assert_eq!(ra.slips, rb.slips, "the same slips in the same order");
            assert_eq!(a.configuration(), b.configuration());
        }
    }

    #[test]
    fn a_run_sliced_into_single_ticks_equals_one_run() {
        let mut a = lattice(5);
        let mut b = a.clone();
        let amp = a.strain_target(0.05).unwrap();
        let mut da = CycleDriver::new(&a, amp, Phase::In);
        da.run_until(
            &mut a,
            &mut NoObserver,
            &mut Meter::unlimited(),
            |d, _, _| d.cycles() == 3,
        )
        .unwrap();
        let mut db = CycleDriver::new(&b, amp, Phase::In);
        let mut calls = 0u64;
        loop {
            calls += 1;
            let mut m = Meter::new(Budget::Ticks(1));
            let s = db
                .run_until(&mut b, &mut NoObserver, &mut m, |d, _, _| d.cycles() == 3)
                .unwrap();
            if s == Status::Done {
                break;
            }
        }
        assert_eq!(
            calls,
            da.ticks(),
            "one tick per call, the last one finishes"
        );
        assert_eq!(a.configuration(), b.configuration());
        assert_eq!(da.ticks(), db.ticks());
    }

    #[test]
    fn an_endless_avalanche_is_reported_like_the_engines() {
        // A kernel strong enough that synchronous sweeps oscillate (see AvalancheRule).
        let mut p = ModelParams::with_size(8);
        p.rule = crate::model::AvalancheRule::Synchronous;
        p.kernel.strength = crate::model::Strength::Factor(3.0);
        p.avalanche_cap = 5_000;
        let mut errors = 0;
        for seed in 0..20 {
            let Ok((lat, _)) = build(p, seed, Preparation::Fresh) else {
                continue;
            };
            let amp = lat.strain_target(0.3).unwrap();
            let mut a = lat.clone();
            let engine = full_cycle(&mut a, amp, Phase::In, &mut NoObserver).err();
            let mut b = lat.clone();
            let mut d = CycleDriver::new(&b, amp, Phase::In);
            let ours = d
                .run_until(
                    &mut b,
                    &mut NoObserver,
                    &mut Meter::unlimited(),
                    |d, _, _| d.cycles() == 1,
                )
                .err();
            assert_eq!(ours, engine, "seed {seed}");
            errors += usize::from(engine.is_some());
        }
        assert!(errors > 0, "no seed looped: the test would check nothing");
    }
}
