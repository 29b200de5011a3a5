//! The cycling row of `qmep bench engine` alone, for comparing builds of one change at a time
//! (`scripts/ab-cycling.sh` alternates such builds):
//! `cargo run --release --example cycling_only [N] [seconds] [stats]`.
//!
//! Prints the best-trial slips per second of `benchmark::engine::measure` (the same glass, loop
//! and trials as the benchmark). With `stats` it also drives 2000 cycles of the benchmark's
//! glass and prints the avalanches and slips of each leg (0 → ε, ε → −ε, −ε → 0).

use std::time::Duration;

use qmep::benchmark::engine::{CYCLE_AMPLITUDE, Protocol, measure};
use qmep::model::Isa;
use qmep::model::{NoObserver, Physics, Preparation, Preset, prepare};

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(16);
    let secs: f64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1.0);
    let stats = args.next().as_deref() == Some("stats");
    let row = measure(
        n,
        Protocol::Cycling,
        Duration::from_secs_f64(secs),
        Isa::detect(),
        true,
    )
    .expect("the benchmark's glass runs");
    println!(
        "{n} {:.3} M/s {:.1} ns {}",
        row.slips_per_sec / 1e6,
        row.ns_per_slip,
        row.isa
    );
    if stats {
        let phys = Physics::with_pass(Preset::Physical.params(n), Isa::detect(), true)
            .expect("valid parameters");
        let (mut lat, _) = prepare(&phys, 1, Preparation::POORLY_AGED).expect("prepared");
        let amp = lat.strain_target(CYCLE_AMPLITUDE).expect("in range");
        let (mut avalanches, mut slips) = ([0u64; 3], [0u64; 3]);
        for _ in 0..2000 {
            for (leg, target) in [amp, -amp, 0].into_iter().enumerate() {
                let st = lat.drive_to_fixed(target, &mut NoObserver).expect("drives");
                avalanches[leg] += st.avalanches;
                slips[leg] += st.slips;
            }
        }
        println!("avalanches per leg {avalanches:?}, slips per leg {slips:?}");
    }
}
