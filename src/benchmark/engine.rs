//! Slips per second of the bare engine, under monotonic loading and under cycling.
//!
//! Each measurement runs whole units of work (a monotonic ramp of a fresh realization, or one
//! shear cycle) until a time budget is spent, and counts slips. Preparation is excluded: it is
//! not part of the slip loop. Single thread.

use std::time::{Duration, Instant};

use serde::Serialize;

use crate::model::Isa;
use crate::model::{ModelError, NoObserver, Physics, Preparation, prepare};

/// The loading protocol of one measurement.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Protocol {
    /// Monotonic loading of a poorly aged glass from ε = 0 to ε = 2.
    Monotonic,
    /// Cycles 0 → 0.05 → −0.05 → 0 of a poorly aged glass.
    Cycling,
}

impl Protocol {
    /// Name as printed.
    pub fn name(self) -> &'static str {
        match self {
            Protocol::Monotonic => "monotonic",
            Protocol::Cycling => "cycling",
        }
    }
}

/// One row of the benchmark.
#[derive(Debug, Clone, Serialize)]
pub struct EngineRow {
    /// Lattice side N.
    pub size: usize,
    /// Loading protocol.
    pub protocol: Protocol,
    /// Slips per second, one thread: the fastest trial.
    pub slips_per_sec: f64,
    /// Slips per second over all trials (lower when the machine is busy).
    pub mean_slips_per_sec: f64,
    /// Slips counted.
    pub slips: u64,
    /// Wall time of the counted work, seconds.
    pub seconds: f64,
    /// Nanoseconds per slip in the fastest trial.
    pub ns_per_slip: f64,
    /// Compiled variant of the slip pass.
    pub isa: &'static str,
    /// Whether the trailing minimum was kept lazily (the engine's default).
    pub lazy_trail: bool,
}

/// Strain reached by one monotonic ramp.
pub const MONOTONIC_STRAIN: f64 = 2.0;
/// Amplitude of the cycling protocol.
pub const CYCLE_AMPLITUDE: f64 = 0.05;

/// Measures one (size, protocol) point for at least `budget` of wall time.
pub fn measure(
    size: usize,
    protocol: Protocol,
    budget: Duration,
    isa: Isa,
    lazy_trail: bool,
) -> Result<EngineRow, ModelError> {
    // The `physical` preset (with its Preparation::POORLY_AGED below), the model every speed in
    // docs/performance.md was measured on, whatever the default.
    let params = crate::model::Preset::Physical.params(size);
    let phys = Physics::with_pass(params, isa, lazy_trail)?;
    // Machines are shared: the work is cut into trials and the fastest trial is reported (the
    // totals are kept too), as with the bare-pass benchmark.
    let mut slips = 0u64;
    let mut spent = Duration::ZERO;
    let mut best = 0.0f64;
    let mut seed = 1u64;
    match protocol {
        Protocol::Monotonic => {
            while spent < budget {
                let (mut lat, _) = prepare(&phys, seed, Preparation::POORLY_AGED)?;
                seed += 1;
                let target = lat.strain_target(MONOTONIC_STRAIN)?;
                let t = Instant::now();
                lat.drive_to_fixed(target, &mut NoObserver)?;
                let dt = t.elapsed();
                spent += dt;
                slips += lat.slips();
                best = best.max(lat.slips() as f64 / dt.as_secs_f64());
            }
        }
        Protocol::Cycling => {
            let (mut lat, _) = prepare(&phys, seed, Preparation::POORLY_AGED)?;
            let amp = lat.strain_target(CYCLE_AMPLITUDE)?;
            // Short trials, so that some run undisturbed on a busy machine.
            let trial = Duration::from_millis(5);
            while spent < budget {
                let t = Instant::now();
                let s0 = lat.slips();
                while t.elapsed() < trial {
                    lat.drive_to_fixed(amp, &mut NoObserver)?;
                    lat.drive_to_fixed(-amp, &mut NoObserver)?;
                    lat.drive_to_fixed(0, &mut NoObserver)?;
                }
                let dt = t.elapsed();
                spent += dt;
                best = best.max((lat.slips() - s0) as f64 / dt.as_secs_f64());
            }
            slips = lat.slips();
        }
    }
    let secs = spent.as_secs_f64();
    Ok(EngineRow {
        size,
        protocol,
        slips_per_sec: best,
        mean_slips_per_sec: slips as f64 / secs,
        slips,
        seconds: secs,
        ns_per_slip: 1e9 / best,
        isa: phys.isa().name(),
        lazy_trail,
    })
}

/// The processor model, from /proc/cpuinfo where available.
pub fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown".into())
}

/// Nanoseconds per bare pass (stress update plus both minima) at size N: the best of several
/// repeats of `reps` passes on synthetic data, so that noise from other processes is filtered.
///
/// Each pass's source cell comes from the previous pass's located minima, as in the engine, so
/// a pass waits for the one before it. The harness adds as little as it can to that chain: the
/// lanes are aligned as the engine's, the next cell costs a multiplication and a shift (not a
/// division), and the block minima go to scratch kept across passes. Until 2026-12-24 it had a
/// division on the chain, unaligned lanes and a scratch cleared per call, and read 59 ns at
/// N = 16 on the AMD EPYC guest where it now reads 48 ns.
pub fn pass_ns(size: usize, isa: Isa, reps: usize) -> f64 {
    use crate::model::aligned::Aligned;
    use crate::model::kernel::{Kernel, KernelParams};
    use crate::model::pass::KernelLayout;
    let k = Kernel::new(size, &KernelParams::default());
    let layout = KernelLayout::for_size(size, k.table32());
    let n2 = size * size;
    let lanes: Vec<i32> = (0..n2)
        .map(|i| (i as i32 * 7919) % 1000 + (1 << 20))
        .collect();
    let mut a = Aligned::from_slice(&lanes);
    // Branch widths w = σ⁺ + σ⁻ (b = w − a).
    let w = Aligned::from_slice(&lanes.iter().map(|&x| 2 * x).collect::<Vec<_>>());
    // A cell from 32 mixed bits, by a multiplication and a shift (Lemire's range reduction).
    let cell = |x: u32| ((x as u64 * n2 as u64) >> 32) as usize;
    let mut scratch = [0i64; crate::model::pass::MAX_BLOCKS];
    let mut best = f64::INFINITY;
    let mut sink = 0u32;
    for _ in 0..7 {
        let t = Instant::now();
        for r in 0..reps as u32 {
            let j = cell(r.wrapping_mul(0x9E37_79B9) ^ sink);
            let d = if r % 2 == 0 { 1000.0 } else { -1000.0 };
            // As the engine calls it: every block flagged, the block minima into scratch kept
            // by the caller (`KernelLayout::apply` clears a fresh one per call).
            let m = layout.pass(isa, &mut a, &w, j, d, u64::MAX, i64::MAX, &mut scratch);
            sink = sink
                .wrapping_add((m.lead_idx ^ m.trail_idx) as u32)
                .wrapping_mul(0x85EB_CA6B);
        }
        best = best.min(t.elapsed().as_secs_f64() * 1e9 / reps as f64);
    }
    std::hint::black_box(sink);
    best
}
